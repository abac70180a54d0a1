#!/bin/sh
# Installs `import blockrun` (docs/python.md) into the Python that `python3` is here: the active
# virtual environment's site-packages, else for root the system's (/usr/local/lib/python3/...),
# else the user's (~/.local/lib/python3.X/site-packages). It builds the module in BUILD (default:
# build, configured as the README's commands do) and copies the package there with
# `cmake --install BUILD --component python`: no pip, no network (Debian 12 has no PyPI here, and
# pip would need a build backend). The module is built for /usr/bin/python3 (3.11): a virtual
# environment made from it works; make it with --system-site-packages for Debian's NumPy.
#
# usage: tools/install-python.sh [BUILD]
set -e
cd "$(dirname "$0")/.."
build=${1:-build}
python=$(command -v python3)
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" >/dev/null
nice -n 10 cmake --build "$build" -j2 --target blockrun_python
built=$(ls "$build"/python/blockrun/_blockrun.*.so)
suffix=$("$python" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
case "$built" in
  *"$suffix") ;;
  *) echo "install-python: $python ($("$python" --version 2>&1)) cannot load $built, built for /usr/bin/python3;" \
          "make the virtual environment with /usr/bin/python3 -m venv --system-site-packages DIR" >&2
     exit 2 ;;
esac
site=$("$python" -c '
import os, site, sys, sysconfig
if sys.prefix != sys.base_prefix or os.geteuid() == 0:
    print(sysconfig.get_path("platlib"))
else:
    print(site.getusersitepackages())')
cmake --install "$build" --component python --prefix "$site"
echo "installed blockrun into $site/blockrun for $python: $python -c 'import blockrun'"
