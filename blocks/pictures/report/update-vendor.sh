#!/bin/sh
# Fetches the report page's libraries at the versions package-lock.json pins (npm ci, integrity
# checked) and copies their minified files and licences into vendor/. Only for updating them:
# a build reads vendor/ and needs neither the network nor Node.
set -e
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp package.json package-lock.json "$tmp"
(cd "$tmp" && npm ci --ignore-scripts --no-audit --no-fund)
m="$tmp/node_modules"
cp "$m/three/build/three.min.js" vendor/
cp "$m/three/LICENSE" vendor/LICENSE.three
cp "$m/uplot/dist/uPlot.iife.min.js" "$m/uplot/dist/uPlot.min.css" vendor/
cp "$m/uplot/LICENSE" vendor/LICENSE.uplot
ls -l vendor/
