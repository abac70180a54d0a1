#!/bin/sh
# One of 3 processes of `mpirun --enable-recovery blockrun sweep` killed with SIGKILL mid-way does
# not hang or stop the others (docs/sweeps.md#when-a-process-dies). Usage:
#   mpi_kill_test.sh BLOCKRUN MPIRUN SWEEP SCRATCH VICTIM
# VICTIM 1: process 0 and 2 finish, process 0 lists process 1's cases as missing, writes no
# results.csv and exits 1, and --resume then completes results.csv byte-identical to an
# uninterrupted sweep's. VICTIM 0: processes 1 and 2 notice within seconds and exit 1.
set -eu
blockrun=$1 mpirun=$2 sweep=$3 scratch=$4 victim=$5
rm -rf "$scratch"
mkdir -p "$scratch"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Each process's pid, output and exit status go to $scratch: under --enable-recovery mpirun itself
# exits 0 whatever its processes do.
timeout 60 "$mpirun" --enable-recovery -np 3 --oversubscribe sh -c '
  r=$OMPI_COMM_WORLD_RANK
  "$0" sweep "$1" --out "$2/out" --jobs 2 > "$2/stdout.$r" 2> "$2/stderr.$r" &
  echo $! > "$2/pid.$r"
  status=0
  wait $! || status=$?
  echo $status > "$2/status.$r"' "$blockrun" "$sweep" "$scratch" 2> "$scratch/mpirun.stderr" &
launcher=$!
while [ ! -s "$scratch/pid.$victim" ]; do sleep 0.1; done
# Mid-way: once process 0 has journaled its first finished cases (a fixed delay is too long when
# the sweep is quick: the processes then finish before the kill).
tries=0
while [ "$(cat "$scratch/out/journal.csv" 2>/dev/null | wc -l)" -lt 20 ] && [ $tries -lt 400 ]; do
  sleep 0.05
  tries=$((tries + 1))
done
kill -9 "$(cat "$scratch/pid.$victim")"
echo "killed process $victim with SIGKILL"
status=0
wait $launcher || status=$?
[ $status = 0 ] || { echo "mpirun exited $status (124: the processes hung)"; cat "$scratch"/stderr.*; exit 1; }

fail() { echo "FAILED: $*"; for f in "$scratch"/stdout.* "$scratch"/stderr.*; do echo "== $f"; cat "$f"; done; exit 1; }
expect_status() { [ "$(cat "$scratch/status.$1")" = "$2" ] || fail "process $1 exited $(cat "$scratch/status.$1"), not $2"; }
expect_status "$victim" 137
if [ "$victim" = 0 ]; then
  for p in 1 2; do
    expect_status $p 1
    grep -q "^blockrun: process $p: process 0 has said nothing for 5 s: it stopped" "$scratch/stderr.$p" ||
      fail "process $p did not say why it stopped"
  done
else
  expect_status 0 1
  expect_status 2 0
  grep -q "^blockrun: process 1 has said nothing for 5 s: it stopped; its cases (.*) will be missing" "$scratch/stderr.0" ||
    fail "process 0 did not say that process 1 stopped"
  grep -Eq "^scara_K_many: 1200 cases, [12] missing, 0 failed" "$scratch/stdout.0" || fail "no count of missing cases"
  grep -Eq "^  process 1 stopped before sending back cases? [0-9]+(, [0-9]+)?$" "$scratch/stdout.0" ||
    fail "the missing cases are not listed"
  grep -q -- "--resume --jobs 2$" "$scratch/stdout.0" || fail "no --resume command"
  [ ! -e "$scratch/out/results.csv" ] || fail "results.csv written with cases missing"
  [ -s "$scratch/out/journal.csv" ] || fail "no journal of the finished cases"
  # The command it printed completes the sweep: results.csv byte-identical to an uninterrupted run's.
  "$blockrun" sweep "$sweep" --out "$scratch/out" --resume --jobs 2 --quiet || fail "--resume failed"
  "$blockrun" sweep "$sweep" --out "$scratch/whole" --jobs 2 --quiet || fail "the uninterrupted sweep failed"
  cmp "$scratch/out/results.csv" "$scratch/whole/results.csv" || fail "the resumed results.csv differs"
fi
cat "$scratch/stdout.0" "$scratch"/stderr.*
