#!/bin/sh
# Builds the libFuzzer targets with clang (in build-fuzz, -O1, with ASan and UBSan) and runs each
# on its seeds for RUNS inputs (default 20000; -1 for ever), with any further arguments passed to
# libFuzzer. New inputs that reach new code go to build-fuzz/corpus/<target>/; a crash is written
# to build-fuzz/crash-<target>-* and the script exits non-zero. See fuzz/README.md.
#   fuzz/run.sh                 # 20000 per target (CI runs 10000, in build-asan)
#   fuzz/run.sh -1 -max_total_time=3600 -jobs=2 -workers=2    # an hour on two cores
set -e
cd "$(dirname "$0")/.."
runs=${1:-20000}
[ $# -gt 0 ] && shift
build=${BLOCKRUN_FUZZ_BUILD:-build-fuzz}

# A build directory configured already (CI's sanitizer build, with the tests) is used as it is.
if [ ! -f "$build/CMakeCache.txt" ]; then
  CXX=clang++ cmake -S . -B "$build" -DBLOCKRUN_FUZZ=ON -DBLOCKRUN_TESTS=OFF -DBLOCKRUN_BENCHMARKS=OFF \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" >/dev/null
fi
cmake --build "$build" -j2 --target fuzzers

# The seeds, as fuzz/seeds.sh lists them (the replays in ctest use the same list); each CSV seed
# gets a zero byte in front, the CSV target's options.
seed() {  # seed TARGET FILE [prefix]
  mkdir -p "$build/corpus/$1"
  name=$(basename "$2")
  if [ -n "${3:-}" ]; then printf '\000' | cat - "$2" >"$build/corpus/$1/seed-$name"; else cp "$2" "$build/corpus/$1/seed-$name"; fi
}
for target in diagram robot csv; do
  prefix=
  [ "$target" = csv ] && prefix=prefix
  sh fuzz/seeds.sh "$target" >"$build/seeds-$target.txt"
  while IFS= read -r f; do seed "$target" "$f" $prefix; done <"$build/seeds-$target.txt"
done

status=0
for target in diagram robot csv; do
  echo "== fuzz_$target: $runs runs"
  # -max_len: the diagram seeds are up to 5 KB (circle.csv, 327 KB, is cut to its first 16 KB).
  if ! "$build/fuzz/fuzz_$target" -runs="$runs" -max_len=16384 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$build/crash-$target-" "$@" "$build/corpus/$target" "fuzz/regressions/$target" 2>"$build/fuzz_$target.log"; then
    status=1
    tail -n 60 "$build/fuzz_$target.log"
  fi
  grep -E "^(Done|stat::number_of_executed_units|stat::average_exec_per_sec)|#[0-9]+ *DONE" "$build/fuzz_$target.log" || true
done
exit $status
