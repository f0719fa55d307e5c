#!/usr/bin/env bash
# Builds the npm package `shapemorph` into crates/wasm/pkg: the module (index.js over
# wasm-bindgen's glue), the .wasm (size-optimized), TypeScript types, package.json.
#
# The wasm32 standard library: rustup's target where it can be added; otherwise Debian's
# rustc-web with rust-web-src (std built from source with -Zbuild-std, linked by the rustup
# toolchain's rust-lld). wasm-bindgen-cli of exactly the wasm-bindgen version in Cargo.lock,
# installed by `cargo install --version` when missing.
#
# Exit status 3: no wasm32 toolchain (or wasm-bindgen-cli) could be found or installed (CI
# says so and skips).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
target=wasm32-unknown-unknown
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target/wasm}"
# Size: opt-level z, fat LTO, one codegen unit, abort on panic (no unwinding in wasm32); wasm-bindgen drops the debug sections.
export CARGO_PROFILE_RELEASE_OPT_LEVEL=z
export CARGO_PROFILE_RELEASE_LTO=fat
export CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1
export CARGO_PROFILE_RELEASE_PANIC=abort
export CARGO_PROFILE_RELEASE_DEBUG=false

build_args=(build --release -p shapemorph-wasm --lib --target "$target")
# SHAPEMORPH_WASM_STD=debian takes Debian's path even where rustup has the target.
if [ "${SHAPEMORPH_WASM_STD:-}" != debian ] && { rustup target list --installed 2>/dev/null | grep -qx "$target" \
    || rustup target add "$target" >/dev/null 2>&1; }; then
    echo "build.sh: rustup's $target standard library"
    cargo "${build_args[@]}"
else
    web_rustc=/usr/bin/rustc
    have_web() { [ -x "$web_rustc" ] && [ -d /usr/lib/rustlib/src/rust/library ]; }
    if ! have_web && command -v apt-get >/dev/null 2>&1; then
        echo "build.sh: installing Debian's rustc-web and rust-web-src"
        (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq rustc-web rust-web-src >/dev/null) || true
    fi
    if ! have_web; then
        echo "build.sh: no $target toolchain: rustup cannot add the target and Debian's rustc-web/rust-web-src are not installed" >&2
        exit 3
    fi
    lld="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/rust-lld"
    if [ ! -x "$lld" ]; then
        echo "build.sh: no rust-lld at $lld" >&2
        exit 3
    fi
    echo "build.sh: $($web_rustc --version) with std built from rust-web-src, linked by $lld"
    RUSTC="$web_rustc" RUSTC_BOOTSTRAP=1 CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER="$lld" \
        cargo "${build_args[@]}" -Zbuild-std=std,panic_abort
fi
wasm="$CARGO_TARGET_DIR/$target/release/shapemorph_wasm.wasm"

# wasm-bindgen-cli of the crate's exact version.
version="$(awk '/^name = "wasm-bindgen"$/ {getline; gsub(/[^0-9.]/, ""); print; exit}' Cargo.lock)"
bindgen="$(command -v wasm-bindgen || true)"
if [ -z "$bindgen" ] || [ "$("$bindgen" --version | awk '{print $2}')" != "$version" ]; then
    echo "build.sh: installing wasm-bindgen-cli $version"
    # Not --locked: its lock names a webpki-roots release that a registry mirror may lack;
    # the version of the tool itself is pinned.
    if ! cargo install --quiet --version "$version" wasm-bindgen-cli; then
        echo "build.sh: cannot install wasm-bindgen-cli $version" >&2
        exit 3
    fi
    bindgen="$(command -v wasm-bindgen || echo "${CARGO_HOME:-$HOME/.cargo}/bin/wasm-bindgen")"
fi

pkg="$here/pkg"
rm -rf "$pkg"
mkdir -p "$pkg"
"$bindgen" --target web --weak-refs --out-dir "$pkg" --out-name shapemorph_wasm "$wasm"
# wasm-opt where available (npm's binaryen ships it): a few more percent off.
opt="$(command -v wasm-opt || true)"
if [ -z "$opt" ] && [ -x "$here/tests/node_modules/.bin/wasm-opt" ]; then
    opt="$here/tests/node_modules/.bin/wasm-opt"
fi
if [ -n "$opt" ]; then
    echo "build.sh: $opt -Oz"
    "$opt" -Oz --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
        --enable-mutable-globals -o "$pkg/shapemorph_wasm_bg.wasm" "$pkg/shapemorph_wasm_bg.wasm"
fi
cp "$here/js/index.js" "$here/js/index.d.ts" "$pkg/"
crate_version="$(awk -F'"' '/^version = / {print $2; exit}' "$root/Cargo.toml")"
cat >"$pkg/package.json" <<JSON
{
  "name": "shapemorph",
  "version": "$crate_version",
  "description": "Perceptually based shape morphing in WebAssembly, with flubber's interpolate",
  "license": "MIT OR Apache-2.0",
  "type": "module",
  "main": "index.js",
  "module": "index.js",
  "types": "index.d.ts",
  "exports": { ".": { "types": "./index.d.ts", "default": "./index.js" } },
  "files": ["index.js", "index.d.ts", "shapemorph_wasm.js", "shapemorph_wasm.d.ts", "shapemorph_wasm_bg.wasm", "shapemorph_wasm_bg.wasm.d.ts"],
  "sideEffects": false
}
JSON
size="$(wc -c <"$pkg/shapemorph_wasm_bg.wasm")"
gz="$(gzip -9 -c "$pkg/shapemorph_wasm_bg.wasm" | wc -c)"
echo "build.sh: $pkg: shapemorph_wasm_bg.wasm $size bytes, $gz gzipped"
