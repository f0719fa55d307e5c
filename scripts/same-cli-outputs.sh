#!/usr/bin/env bash
# Hashes of everything the `shapemorph` CLI writes for the bundled examples, to check a
# refactoring changes no byte of any output.
#
#   scripts/same-cli-outputs.sh BIN LIST             write the hash list of BIN's outputs to LIST
#   scripts/same-cli-outputs.sh OLD_BIN NEW_BIN      both, then compare (exit 1 on a difference)
#
# For every unordered pair of examples/shapes/*.svg (sorted by name) and `--pose keep` and
# `--pose free`: `match` (text), `match --json`, `match --plot` (the plot and the text) and
# `morph` to every format (svg, frames, html, json, lottie); then a few other options on one
# pair (--polyline, --style preview, --ease, --precision, --largest, --tolerance) and
# `features` of every example, the help texts. Each line of LIST is a case, the hash of its standard output,
# standard error, exit status and written files. PAIRS=N keeps the first N pairs only (a quick
# run); JOBS=N runs N cases at once (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

one_case() { # BIN NAME ARGS... (OUT in the arguments is replaced by a fresh output path)
    local bin="$1" name="$2"; shift 2
    local dir; dir="$(mktemp -d)"
    local args=() a
    for a in "$@"; do args+=("${a//OUT/$dir/out}"); done
    local rc=0
    "$bin" "${args[@]}" >"$dir/stdout" 2>"$dir/stderr" || rc=$?
    echo "$rc" >"$dir/rc"
    # Names of the outputs, relative to the case's directory, and their bytes.
    local h; h="$(cd "$dir" && find . -type f | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -c1-16)"
    rm -rf "$dir"
    echo "$name $h"
}
export -f one_case

cases() { # the case lines: NAME ARGS...
    local shapes=(examples/shapes/*.svg) n=${#shapes[@]} count=0 i j pose
    for ((i = 0; i < n; i++)); do
        for ((j = i + 1; j < n; j++)); do
            count=$((count + 1))
            if [ -n "${PAIRS:-}" ] && [ "$count" -gt "$PAIRS" ]; then break 2; fi
            local a="${shapes[i]}" b="${shapes[j]}"
            local tag; tag="$(basename "$a" .svg)~$(basename "$b" .svg)"
            for pose in keep free; do
                echo "match-text:$tag:$pose match $a $b --pose $pose"
                echo "match-json:$tag:$pose match $a $b --pose $pose --json"
                echo "match-plot:$tag:$pose match $a $b --pose $pose --plot OUT.svg"
                for f in svg frames html json lottie; do
                    echo "morph-$f:$tag:$pose morph $a $b --pose $pose --format $f -o OUT"
                done
            done
        done
    done
    local a=examples/shapes/cat.svg b=examples/shapes/dog.svg
    echo "morph-polyline morph $a $b --polyline -o OUT.svg"
    echo "morph-preview morph $a $b --style preview --format html -o OUT.html"
    echo "morph-ease morph $a $b --ease ease-in-out --frames 7 --format json -o OUT.json"
    echo "morph-precision morph $a $b --precision 5 --duration 3 -o OUT.svg"
    echo "morph-tolerance morph $a $b --tolerance 0.5 --format lottie -o OUT.json"
    echo "morph-largest morph examples/shapes/face.svg examples/shapes/ring.svg --largest -o OUT.svg"
    echo "morph-pair morph examples/shapes/face.svg examples/shapes/face-wink.svg --pair 0=0 --format json -o OUT.json"
    echo "morph-stdout morph $a $b --format json -o -"
    echo "match-largest match examples/shapes/face.svg examples/shapes/ring.svg --largest --json"
    echo "match-bad match $a examples/shapes/missing.svg"
    echo "morph-bad morph $a $b --format frames -o -"
    for a in examples/shapes/*.svg; do
        local s; s="$(basename "$a" .svg)"
        echo "features-text:$s features $a"
        echo "features-json:$s features $a --json --plot OUT.svg"
    done
    echo "spec spec"
    echo "spec-json spec --json"
    echo "stages stages"
    echo "stages-json stages --json"
    for c in "" morph match features spec stages; do
        echo "help:${c:-main} $c --help"
    done
    echo "bad-flag match $a $b --plot"
}

write_list() { # BIN LIST
    # Run through a link named `shapemorph`: the help texts name the binary as it was called.
    local link; link="$(mktemp -d)"
    ln -s "$(realpath "$1")" "$link/shapemorph"
    cases | xargs -P "${JOBS:-2}" -L 1 bash -c 'one_case "$0" "$@"' "$link/shapemorph" | LC_ALL=C sort >"$2"
    rm -rf "$link"
    echo "$(wc -l <"$2") cases of $1 in $2"
}

if [ "$#" -ne 2 ]; then
    sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
if [ -x "$2" ] && [ ! -d "$2" ]; then
    tmp="$(mktemp -d)"
    trap 'rm -rf "$tmp"' EXIT
    write_list "$1" "$tmp/old"
    write_list "$2" "$tmp/new"
    if diff "$tmp/old" "$tmp/new"; then
        echo "same: every case gives the same bytes"
    else
        echo "DIFFERENT: the cases above differ"
        exit 1
    fi
else
    write_list "$1" "$2"
fi
