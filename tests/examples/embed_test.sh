#!/bin/sh
# Builds examples/embed against blockrun two ways and runs it (the embedding API of blockrun.hpp):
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

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" 2>&1 || { cat "$work/install.log"; exit 1; }
test -f "$work/prefix/include/blockrun/blockrun.hpp"
test -f "$work/prefix/include/blockrun/engine/block.hpp"
test -f "$work/prefix/include/blockrun/blocks/library.hpp"

cmake -S "$source/examples/embed" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
"$work/build/embed" "$source/examples/embed/square.json"

cmake -S "$source/examples/embed" -B "$work/build_tree" -Dblockrun_DIR="$build" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure_build_tree.log" 2>&1 || { cat "$work/configure_build_tree.log"; exit 1; }
grep -qx "blockrun_DIR:[A-Z]*=$build" "$work/build_tree/CMakeCache.txt"
cmake --build "$work/build_tree" > "$work/build_tree.log" 2>&1 || { cat "$work/build_tree.log"; exit 1; }
"$work/build_tree/embed" "$source/examples/embed/square.json"
