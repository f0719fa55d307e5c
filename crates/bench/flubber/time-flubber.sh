#!/usr/bin/env bash
# Installs flubber from the npm registry into DIR and times its interpolation of the polygon
# pairs in POLYGONS (a JSON list of [source, target] point lists). Prints a JSON list of
# nanoseconds per frame, one per pair.
# usage: time-flubber.sh DIR POLYGONS
set -euo pipefail
dir=$1
polygons=$2
bash "$(dirname "$0")/install.sh" "$dir"
cp "$(dirname "$0")/time-flubber.js" "$dir/time-flubber.js"
node "$dir/time-flubber.js" "$polygons"
