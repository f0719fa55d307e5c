#!/usr/bin/env bash
# Installs flubber from the npm registry into DIR and times its interpolation of the polygon
# pairs in POLYGONS (a JSON list of [source, target] point lists). Prints a JSON list of
# nanoseconds per frame, one per pair.
# usage: time-flubber.sh DIR POLYGONS
set -euo pipefail
dir=$1
polygons=$2
command -v node >/dev/null || { echo "node is not installed" >&2; exit 1; }
command -v npm >/dev/null || { echo "npm is not installed" >&2; exit 1; }
if [ ! -d "$dir/node_modules/flubber" ]; then
    npm install --prefix "$dir" --no-audit --no-fund --silent flubber@0.4.2 >/dev/null 2>&1 \
        || { echo "npm could not install flubber" >&2; exit 1; }
fi
cp "$(dirname "$0")/time-flubber.js" "$dir/time-flubber.js"
node "$dir/time-flubber.js" "$polygons"
