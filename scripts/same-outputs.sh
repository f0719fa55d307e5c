#!/usr/bin/env bash
# Byte-for-byte comparison of two builds of shapemorph: the acceptance test of a change that
# must not change behaviour (a refactoring).
#
#   scripts/same-outputs.sh OLD NEW [--datasets PATH] [--work DIR] [--keep]
#
# OLD and NEW are folders holding a release `shapemorph` (the CLI) and `eval` (the bench's
# evaluation harness), e.g. made with
#
#   git stash / git checkout BASE
#   cargo build --release -p shapemorph-cli -p shapemorph-bench
#   mkdir -p /tmp/old && cp target/release/shapemorph target/release/eval /tmp/old/
#
# and the same for the change. Both are run on every unordered pair of the bundled example
# shapes (examples/shapes/*.svg, the pair in file-name order), under `--pose keep` and
# `--pose free`: `match --json`, `morph --format svg` and `morph --format json` (5 frames);
# then `eval curves` on the same folder and, with --datasets PATH (the folder holding
# mpeg7/, kimia99/ and icons/), `eval accuracy --quick` and `eval multi` (Liberation
# fonts from Debian's fonts-liberation when installed). Standard output, every written file
# and the exit status of each run are compared with `cmp`; standard error is compared too,
# except for the evaluation harness (it reports times there). Prints one line a difference
# and a summary; exits 1 when anything differs, 2 on a usage error.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
    sed -n '4,5p' "$0" >&2
    exit 2
}
[ $# -ge 2 ] || usage
old="$1"
new="$2"
shift 2
datasets=""
work=""
keep=0
while [ $# -gt 0 ]; do
    case "$1" in
    --datasets) datasets="${2:?}"; shift 2 ;;
    --work) work="${2:?}"; shift 2 ;;
    --keep) keep=1; shift ;;
    *) usage ;;
    esac
done
for d in "$old" "$new"; do
    for b in shapemorph eval; do
        [ -x "$d/$b" ] || { echo "same-outputs: $d/$b is not an executable" >&2; exit 2; }
    done
done
if [ -z "$work" ]; then
    work="$(mktemp -d)"
fi
if [ "$keep" -eq 0 ]; then
    trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work/old" "$work/new"

shapes=(examples/shapes/*.svg)
runs=0

# run SIDE NAME [--stderr] -- COMMAND...: COMMAND's stdout, stderr and status under
# $work/SIDE/NAME.{out,err,rc}; COMMAND may write files under $work/SIDE/NAME.files/.
run() {
    local side="$1" name="$2"
    shift 2
    local base="$work/$side/$name"
    mkdir -p "$base.files"
    local rc=0
    "$@" >"$base.out" 2>"$base.err" || rc=$?
    echo "$rc" >"$base.rc"
}

# both NAME ARGS...: runs `BIN ARGS...` for both sides, where the word @BIN@ in ARGS is
# replaced by the side's binary and @OUT@ by the side's output folder.
both() {
    local name="$1"
    shift
    local side dir
    for side in old new; do
        if [ "$side" = old ]; then dir="$old"; else dir="$new"; fi
        local args=()
        local a
        for a in "$@"; do
            a="${a//@BIN@/$dir}"
            a="${a//@OUT@/$work/$side/$name.files}"
            args+=("$a")
        done
        run "$side" "$name" "${args[@]}"
    done
    runs=$((runs + 1))
}

for ((i = 0; i < ${#shapes[@]}; i++)); do
    for ((j = i + 1; j < ${#shapes[@]}; j++)); do
        a="${shapes[i]}"
        b="${shapes[j]}"
        pair="$(basename "$a" .svg)--$(basename "$b" .svg)"
        for pose in keep free; do
            both "match-$pair-$pose" @BIN@/shapemorph match --json --pose "$pose" "$a" "$b"
            for format in svg json; do
                both "morph-$pair-$pose-$format" @BIN@/shapemorph morph --pose "$pose" \
                    --frames 5 --format "$format" -o @OUT@/out "$a" "$b"
            done
        done
    done
done

both "eval-curves" @BIN@/eval curves --examples examples/shapes --out @OUT@
if [ -n "$datasets" ]; then
    both "eval-accuracy" @BIN@/eval accuracy --quick --datasets "$datasets" --out @OUT@
    both "eval-multi" @BIN@/eval multi --datasets "$datasets" --out @OUT@
else
    echo "same-outputs: no --datasets PATH: eval accuracy and eval multi not compared" >&2
fi

# The harness's standard error holds times: not compared.
rm -f "$work"/old/eval-*.err "$work"/new/eval-*.err
differ=0
while IFS= read -r f; do
    rel="${f#"$work/old/"}"
    if [ ! -e "$work/new/$rel" ]; then
        echo "only in old: $rel"
        differ=$((differ + 1))
    elif ! cmp -s "$f" "$work/new/$rel"; then
        echo "differs: $rel"
        differ=$((differ + 1))
    fi
done < <(find "$work/old" -type f | LC_ALL=C sort)
while IFS= read -r f; do
    rel="${f#"$work/new/"}"
    [ -e "$work/old/$rel" ] || { echo "only in new: $rel"; differ=$((differ + 1)); }
done < <(find "$work/new" -type f | LC_ALL=C sort)
files=$(find "$work/old" -type f | wc -l)
failed=$(grep -L '^0$' "$work"/old/*.rc | wc -l)
echo "same-outputs: $runs runs a side, $files files compared ($failed runs exit non-zero on the old side), $differ differ"
[ "$differ" -eq 0 ]
