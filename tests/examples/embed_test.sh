#!/bin/sh
# Builds examples/embed against blockrun two ways and runs it on its two diagrams, checking the
# rows it prints against hand-worked values (the embedding API of blockrun.hpp, and block types
# of a user's own with no state, discrete state and continuous state):
# - installed: the current build installed into a temporary prefix, found by find_package;
# - the build tree as a package: find_package with -Dblockrun_DIR=BUILD_DIR.
# (The third way, add_subdirectory, compiles blockrun again inside the example: too slow for the
# test suite; docs/embedding.md says how to try it.)
# usage: embed_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/blockrun_embed.XXXXXX")
trap 'rm -rf "$work"' EXIT

# What embed prints for examples/embed/state.json, u = 2 into both blocks, dt = 0.5:
# ExponentialAverage, a = 0.25: x_{k+1} = x_k + 0.25 (2 - x_k) from 0, so y_k = 2 (1 - 0.75^k):
#   0, 0.5, 0.875, 1.15625, 1.3671875.
# Lag, tau = 0.5: x' = (2 - x)/0.5 from 0, so y = 2 (1 - exp(-t/0.5)): at t = 0.5, 1, 1.5, 2
#   2 (1 - e^-1) = 1.264241, 2 (1 - e^-2) = 1.729329, 2 (1 - e^-3) = 1.900426, 2 (1 - e^-4) = 1.963369.
cat >"$work/state.expected" <<'EOF'
y_average t=0: 0
y_average t=0.5: 0.5
y_average t=1: 0.875
y_average t=1.5: 1.15625
y_average t=2: 1.36719
y_lag t=0: 0
y_lag t=0.5: 1.26424
y_lag t=1: 1.72933
y_lag t=1.5: 1.90043
y_lag t=2: 1.96337
EOF

fail() {
  echo "embed_test ($way): $1"
  [ -f "${2:-}" ] && cat "$2"
  exit 1
}

# check EMBED_PROGRAM: both diagrams through it.
check() {
  # square.json: u = [t, -2t] every 0.1 s to 2 s, y = u.^2 = [t^2, 4 t^2].
  "$1" "$source/examples/embed/square.json" >"$work/square.out" || fail "square.json: exit $?" "$work/square.out"
  [ "$(wc -l <"$work/square.out")" -eq 21 ] || fail "square.json: expected 21 rows" "$work/square.out"
  for row in "y t=0: 0 0" "y t=0.5: 0.25 1" "y t=1.5: 2.25 9" "y t=2: 4 16"; do
    grep -qxF "$row" "$work/square.out" || fail "square.json: no row '$row' in:" "$work/square.out"
  done
  "$1" "$source/examples/embed/state.json" >"$work/state.out" || fail "state.json: exit $?" "$work/state.out"
  diff "$work/state.expected" "$work/state.out" || fail "state.json: the rows above differ (< expected, > printed)"
}

# build_embed NAME CMAKE_ARGS...: configures and builds examples/embed in $work/NAME.
build_embed() {
  name=$1
  shift
  cmake -S "$source/examples/embed" -B "$work/$name" -DCMAKE_BUILD_TYPE=Release "$@" >"$work/$name.configure.log" 2>&1 ||
    fail "configuring failed:" "$work/$name.configure.log"
  cmake --build "$work/$name" >"$work/$name.build.log" 2>&1 || fail "building failed:" "$work/$name.build.log"
}

way=installed
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || fail "cmake --install failed:" "$work/install.log"
for header in blockrun.hpp engine/block.hpp blocks/library.hpp; do
  test -f "$work/prefix/include/blockrun/$header" || fail "include/blockrun/$header not installed"
done
build_embed installed -DCMAKE_PREFIX_PATH="$work/prefix"
check "$work/installed/embed"

way="build tree"
build_embed build_tree -Dblockrun_DIR="$build"
grep -qx "blockrun_DIR:[A-Z]*=$build" "$work/build_tree/CMakeCache.txt" || fail "blockrun_DIR was not the build tree"
check "$work/build_tree/embed"
echo "embed_test: ok (installed and build tree)"
