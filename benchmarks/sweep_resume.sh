#!/bin/sh
# Kills a 30,000-case sweep at random moments and resumes it each time; every resumed results.csv
# must be byte-identical to the uninterrupted sweep's (docs/sweeps.md#nothing-finished-is-lost).
#
#   benchmarks/sweep_resume.sh [BLOCKRUN] [KILLS] [SIGNAL] [STEPS]
#
# BLOCKRUN defaults to build/blockrun, KILLS to 10, SIGNAL to KILL (also INT or TERM), STEPS (the
# diagram's steps after step 0, which set how long a case takes) to 4000 (5 to 10 s on two cores). Each round
# starts the sweep fresh, kills it after a random 0.1 s to 0.9 T (T: the uninterrupted sweep's
# time), resumes it and compares results.csv with cmp. Prints one line per round; exits 1 at the first difference.
set -eu
blockrun=$(realpath "${1:-build/blockrun}")
kills=${2:-10}
signal=${3:-KILL}
steps=${4:-4000}
work=$(mktemp -d /tmp/sweep_resume.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"

# A diagram of four blocks and STEPS steps swept over 30,000 gains.
cat >tiny.json <<EOF
{"blockrun": 1, "name": "tiny", "simulation": {"dt": 1, "t_final": $steps},
 "parameters": {"k": 1},
 "blocks": [{"name": "clock", "type": "Clock"}, {"name": "gain", "type": "Gain", "params": {"gain": "\$k"}},
            {"name": "delay", "type": "UnitDelay"}, {"name": "log", "type": "ToWorkspace", "params": {"labels": ["y"]}}],
 "links": [{"from": "clock", "to": "gain"}, {"from": "gain", "to": "delay"}, {"from": "delay", "to": "log"}]}
EOF
awk 'BEGIN { printf "{\"blockrun_sweep\": 1, \"diagram\": \"tiny.json\", \"grid\": {\"k\": [";
             for (i = 0; i < 30000; i++) printf "%s%.6g", (i ? ", " : ""), i / 1000.0;
             printf "]}, \"metrics\": {\"y_last\": {\"log\": \"log\", \"reduce\": \"final\"}, \"y_rms\": {\"log\": \"log\", \"reduce\": \"rms\"}}}\n" }' >sweep.json

start=$(date +%s.%N)
"$blockrun" sweep sweep.json --out whole --quiet
whole=$(echo "$(date +%s.%N) - $start" | bc)
echo "uninterrupted: $(($(wc -l <whole/results.csv) - 1)) cases in ${whole} s"

round=1
while [ "$round" -le "$kills" ]; do
  rm -rf out
  delay=$(awk -v seed="$$$round" -v t="$whole" 'BEGIN { srand(seed); printf "%.3f", 0.1 + rand() * 0.9 * t }')
  "$blockrun" sweep sweep.json --out out --quiet 2>/dev/null &
  pid=$!
  sleep "$delay"
  kill -s "$signal" "$pid" 2>/dev/null || true
  status=0
  { wait "$pid"; } 2>/dev/null || status=$?
  kept=0
  [ -f out/journal.csv ] && kept=$(($(wc -l <out/journal.csv) - 1))
  "$blockrun" sweep sweep.json --out out --resume --quiet 2>/dev/null
  if cmp -s out/results.csv whole/results.csv; then verdict="identical"; else verdict="DIFFERENT"; fi
  echo "round $round: killed (SIG$signal) after ${delay} s, exit $status, $kept cases journaled; resumed: results.csv $verdict"
  [ "$verdict" = identical ] || exit 1
  round=$((round + 1))
done
