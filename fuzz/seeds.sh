#!/bin/sh
# The seeds of each fuzz target: one list, for fuzz/run.sh (the corpus a fuzz run starts from)
# and for the replays ctest runs (fuzz/CMakeLists.txt). See fuzz/README.md.
#   fuzz/seeds.sh TARGET                   # TARGET's seed files, one a line (absolute paths)
#   fuzz/seeds.sh TARGET COMMAND [ARG]...  # runs COMMAND ARG... followed by those files
# TARGET is one of:
#   diagram  the shipped diagrams (diagrams/*/*.json but the robot files) and the catalogue of
#            bad diagrams (tests/cli/bad/*.json)
#   robot    the robot files (diagrams/robots/*.json)
#   csv      the CSV files (diagrams/*/data/*.csv, tests/cli/bad/*.csv), as they are: the CSV
#            target reads an options byte first, which run.sh and the replay put in front
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)

seed_files() {  # seed_files TARGET
  case $1 in
    diagram)
      for f in "$root"/diagrams/*/*.json "$root"/tests/cli/bad/*.json; do
        case $f in "$root"/diagrams/robots/*) ;; *) [ -f "$f" ] && echo "$f" ;; esac
      done ;;
    robot)
      for f in "$root"/diagrams/robots/*.json; do [ -f "$f" ] && echo "$f"; done ;;
    csv)
      for f in "$root"/diagrams/*/data/*.csv "$root"/tests/cli/bad/*.csv; do [ -f "$f" ] && echo "$f"; done ;;
    *)
      echo "seeds.sh: no fuzz target '$1' (diagram, robot or csv)" >&2
      return 2 ;;
  esac
  return 0
}

if [ $# -lt 1 ]; then
  echo "usage: fuzz/seeds.sh diagram|robot|csv [COMMAND [ARG]...]" >&2
  exit 2
fi
target=$1
shift
files=$(seed_files "$target") || exit 2
if [ -z "$files" ]; then
  echo "seeds.sh: no seed files for '$target' under $root" >&2
  exit 1
fi
if [ $# -eq 0 ]; then
  printf '%s\n' "$files"
  exit 0
fi
while IFS= read -r f; do set -- "$@" "$f"; done <<EOF
$files
EOF
exec "$@"
