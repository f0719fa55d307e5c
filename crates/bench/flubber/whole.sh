#!/usr/bin/env bash
# Installs flubber from the npm registry into DIR (once) and runs the whole-process script:
# usage: whole.sh DIR A.json B.json N OUT.json
set -euo pipefail
dir=$1
shift
bash "$(dirname "$0")/install.sh" "$dir"
cp "$(dirname "$0")/whole-flubber.js" "$dir/whole-flubber.js"
exec node "$dir/whole-flubber.js" "$@"
