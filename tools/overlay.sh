#!/bin/sh
# overlay.sh: several runs' CSV logs (blockrun --out) on one figure, drawn by gnuplot.
#
#   tools/overlay.sh [options] RUN.csv[=NAME] RUN.csv[=NAME] ...
#
#   -o FILE      output picture, .png or .svg (default overlay.png); both are written when FILE
#                has no extension
#   -c COLUMNS   the columns to draw, comma separated (default: every column after t)
#   -n           draw the Euclidean norm of the chosen columns, one curve per run
#   -l           logarithmic y axis of |value| (tracking errors; zeros are left out)
#   -t TITLE     the figure's title (default: the files' names)
#   -y LABEL     the y axis label
#   -e N         draw every N-th row (long logs)
#
# Each curve is titled NAME: column, NAME defaulting to the file's folder and stem. Examples:
#   tools/overlay.sh -l -n -c ex,ey,ez -t "|e|: J^-1 against J^T" -o docs/errors.png \
#       out/ji/log_error.csv=J^-1 out/jt/log_error.csv=J^T
#   tools/overlay.sh -c w -o k0.png out/k0_0/log_w.csv=k0=0 out/k0_10/log_w.csv=k0=10
set -eu

out=overlay.png columns= norm=0 log=0 title= ylabel= every=1
usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
while getopts "o:c:nlt:y:e:h" opt; do
  case $opt in
    o) out=$OPTARG ;; c) columns=$OPTARG ;; n) norm=1 ;; l) log=1 ;;
    t) title=$OPTARG ;; y) ylabel=$OPTARG ;; e) every=$OPTARG ;; h) usage 0 ;; *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "overlay.sh: no CSV files given" >&2; usage; }
command -v gnuplot >/dev/null 2>&1 || {
  echo "overlay.sh: gnuplot is not installed: install it with \`apt-get install gnuplot-nox\`" >&2; exit 2; }

# gnuplot's single-quoted string of $1.
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/''/g")"; }

script=$(mktemp "${TMPDIR:-/tmp}/overlay-XXXXXX.gp")
trap 'rm -f "$script"' EXIT
plots= names=
for arg in "$@"; do
  file=${arg%%=*}
  if [ "$file" = "$arg" ]; then name=$(basename "$(dirname "$file")")/$(basename "$file" .csv); else name=${arg#*=}; fi
  [ -r "$file" ] || { echo "overlay.sh: cannot read '$file'" >&2; exit 2; }
  header=$(head -n 1 "$file" | tr -d '\r')
  cols=${columns:-$(printf '%s' "$header" | cut -d, -f2-)}
  # Column numbers of the chosen names.
  nums=
  for c in $(printf '%s' "$cols" | tr ',' ' '); do
    n=$(printf '%s\n' "$header" | tr ',' '\n' | grep -n -x -F -- "$c" | head -n 1 | cut -d: -f1)
    [ -n "$n" ] || { echo "overlay.sh: '$file' has no column '$c' (it has: $header)" >&2; exit 2; }
    nums="$nums $n"
  done
  if [ "$norm" = 1 ]; then
    expr=0
    for n in $nums; do expr="$expr+column($n)**2"; done
    expr="sqrt($expr)"
    [ "$log" = 1 ] && expr="(v=$expr, v > 0 ? v : NaN)"
    plots="$plots, $(q "$file") every $every using 1:($expr) with lines lw 1.5 title $(q "$name")"
  else
    for n in $nums; do
      c=$(printf '%s\n' "$header" | cut -d, -f"$n")
      expr="column($n)"
      [ "$log" = 1 ] && expr="(v=abs(column($n)), v > 0 ? v : NaN)"
      plots="$plots, $(q "$file") every $every using 1:($expr) with lines lw 1.5 title $(q "$name: $c")"
    done
  fi
  names="$names $name"
done
plots=${plots#, }
[ -n "$title" ] || title="overlay of$names"
[ -n "$ylabel" ] || { if [ "$norm" = 1 ]; then ylabel="|($(printf '%s' "${columns:-all}"))|"; elif [ "$log" = 1 ]; then ylabel="|value|"; else ylabel=value; fi; }

body() {
  cat <<GP
set datafile separator ','
set datafile columnheaders
set key outside right top box width 1
set grid lc rgb '#d8d8d8'
set title $(q "$title") font ',13'
set xlabel 't [s]'
set ylabel $(q "$ylabel")
set offsets 0, 0, graph 0.05, graph 0.05
GP
  if [ "$log" = 1 ]; then printf "set logscale y\nset format y '%%.0e'\n"; fi
  printf 'plot %s\n' "$plots"
}
draw() {  # $1 terminal, $2 file
  { printf "set terminal %s noenhanced size 1000,520 font 'DejaVu Sans,10'\nset output %s\n" "$1" "$(q "$2")"
    body; printf 'unset output\nreset\n'; } >>"$script"
}
case $out in
  *.png) draw pngcairo "$out" ;;
  *.svg) draw svg "$out" ;;
  *) draw pngcairo "$out.png"; draw svg "$out.svg" ;;
esac
gnuplot "$script" || { echo "overlay.sh: gnuplot failed on $script" >&2; trap - EXIT; exit 1; }
case $out in *.png|*.svg) echo "wrote $out" ;; *) echo "wrote $out.png $out.svg" ;; esac
