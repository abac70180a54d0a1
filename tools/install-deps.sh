#!/bin/sh
# Installs, from Debian 12's packages, whatever blockrun needs that this machine lacks. Run as
# root; does nothing when all is there. One package a line, with what it is for.
set -e
packages="
g++ make cmake pkg-config
libeigen3-dev
nlohmann-json3-dev
libmuparser-dev
libgtest-dev libgmock-dev
libbenchmark-dev
libsundials-dev
libmatio-dev
liborocos-kdl-dev
liburdfdom-dev libtinyxml2-dev
gnuplot-nox graphviz
libfreetype-dev fonts-dejavu-core libcairo2-dev libgif-dev
imagemagick
python3 python3-jsonschema python3-scipy
clang libclang-rt-14-dev
chromium
libopenmpi-dev openmpi-bin
pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-pandas python3-venv
"
# libeigen3-dev: all linear algebra. nlohmann-json3-dev: parsing. libmuparser-dev: expressions.
# libgtest-dev, libgmock-dev: tests. libbenchmark-dev: benchmarks. libsundials-dev: the
# variable-step ODE solvers (ode45, cvode). libmatio-dev: MAT-files (levels 5, 7, 7.3 through
# HDF5). liborocos-kdl-dev: the independent kinematics and dynamics reference in tests.
# liburdfdom-dev, libtinyxml2-dev: URDF robots (the parser ROS uses; tinyxml2 for the lines).
# gnuplot-nox, graphviz: Scope pictures and --draw. libcairo2-dev, libfreetype-dev,
# fonts-dejavu-core, libgif-dev: the arm's animation, which blockrun draws itself: cairo draws
# the frames (antialiased lines, text through FreeType in DejaVu Sans) and giflib encodes them,
# in place of a rasteriser and an LZW coder of its own (measured: the same pictures, the SCARA
# run as fast). imagemagick: the picture tests.
# python3-jsonschema: the schema test. python3-scipy: the MAT-file tests read and write MAT-files
# with SciPy. clang, libclang-rt-14-dev: libFuzzer and its sanitizers (fuzz/).
# chromium: the report page's test, in a real browser, headless.
# libopenmpi-dev, openmpi-bin: parameter sweeps across machines (`mpirun -np P blockrun sweep`).
# pybind11-dev, python3-dev, python3-numpy: the Python module (import blockrun, docs/python.md),
# its logs NumPy arrays; python3-pytest: its tests; python3-matplotlib, python3-pandas: r.plot()
# and log.to_pandas(), tested too; python3-venv: installing it into a virtual environment.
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
