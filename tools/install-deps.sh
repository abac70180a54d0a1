#!/bin/sh
# Installs, from Debian 12's packages, whatever blockrun needs that this machine lacks: the
# compiler and CMake, Eigen, nlohmann-json, muparser (expressions), GoogleTest, Google Benchmark,
# Orocos KDL (the independent reference in tests), gnuplot and Graphviz (pictures), ImageMagick
# (picture tests), python3-jsonschema (schema test) and chromium (the report page's test, in a
# real browser, headless). Run as root; does nothing when all is there.
set -e
packages="g++ make cmake libeigen3-dev nlohmann-json3-dev libmuparser-dev libgtest-dev libgmock-dev
libbenchmark-dev liborocos-kdl-dev gnuplot-nox graphviz imagemagick fonts-dejavu-core python3 python3-jsonschema
chromium"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
fi
