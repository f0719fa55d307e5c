#!/usr/bin/env bash
# Installs flubber from the npm registry into DIR (once) and runs the whole-process script:
# usage: whole.sh DIR A.json B.json N OUT.json
set -euo pipefail
dir=$1
shift
command -v node >/dev/null || { echo "node is not installed" >&2; exit 1; }
command -v npm >/dev/null || { echo "npm is not installed" >&2; exit 1; }
if [ ! -d "$dir/node_modules/flubber" ]; then
    npm install --prefix "$dir" --no-audit --no-fund --silent flubber@0.4.2 >/dev/null 2>&1 \
        || { echo "npm could not install flubber" >&2; exit 1; }
fi
cp "$(dirname "$0")/whole-flubber.js" "$dir/whole-flubber.js"
exec node "$dir/whole-flubber.js" "$@"
