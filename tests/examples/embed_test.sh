#!/bin/sh
# Installs the current build into a temporary prefix, builds examples/embed against it with
# find_package(blockrun), and runs it (the embedding API of blockrun.hpp).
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
