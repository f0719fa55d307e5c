#!/usr/bin/env bash
# Installs flubber 0.4.2 from the npm registry into DIR, once; the timing scripts source it.
# usage: install.sh DIR
set -euo pipefail
command -v node >/dev/null || { echo "node is not installed" >&2; exit 1; }
command -v npm >/dev/null || { echo "npm is not installed" >&2; exit 1; }
if [ ! -d "$1/node_modules/flubber" ]; then
    npm install --prefix "$1" --no-audit --no-fund --silent flubber@0.4.2 >/dev/null 2>&1 \
        || { echo "npm could not install flubber" >&2; exit 1; }
fi
