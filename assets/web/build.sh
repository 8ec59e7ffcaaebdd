#!/usr/bin/env bash
# Builds the page into target/web/: index.html, the JS glue and the .wasm, from this crate
# for wasm32-unknown-unknown with wgpu's WebGPU backend. Installs what it lacks from the
# package registries: the wasm32 target (rustup), wasm-bindgen-cli at the version
# Cargo.lock pins (cargo install).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=target/web
target=wasm32-unknown-unknown

if ! rustup target list --installed | grep -qx "$target"; then
    rustup target add "$target"
fi
# The CLI must be the version of the wasm-bindgen crate the build links.
version=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"$/\1/p')
if [ "$(wasm-bindgen --version 2>/dev/null | cut -d' ' -f2)" != "$version" ]; then
    # Not --locked: its lock file pins a webpki-roots release the registry no longer serves.
    echo "+ cargo install wasm-bindgen-cli --version $version"
    cargo install wasm-bindgen-cli --version "$version"
fi

echo "+ cargo build --release --target $target --bin warpscope"
cargo build --release --target "$target" --bin warpscope
rm -rf "$out" && mkdir -p "$out"
wasm-bindgen --target web --no-typescript --out-dir "$out" "target/$target/release/warpscope.wasm"
cp assets/web/index.html "$out/"
before=$(stat -c %s "$out/warpscope_bg.wasm")
# wasm-opt -Oz from binaryen 132, the npm registry's build (WebAssembly run by Node): Debian's
# binaryen 108 rewrites the function table that wasm-bindgen's glue fills, and the page then
# fails as it starts (WebAssembly.Table.set: invalid argument). WARPSCOPE_WEB_NO_OPT=1 skips
# it (a quicker build, a larger .wasm); so does a machine without npm.
binaryen=target/web-tools/node_modules/.bin/wasm-opt
if [ -z "${WARPSCOPE_WEB_NO_OPT:-}" ] && command -v npm >/dev/null; then
    if [ ! -x "$binaryen" ]; then
        echo "+ npm install binaryen@132.0.0"
        npm install --silent --no-audit --no-fund --prefix target/web-tools binaryen@132.0.0
    fi
    echo "+ wasm-opt -Oz (a few minutes)"
    "$binaryen" -Oz --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
        --enable-mutable-globals --enable-reference-types --enable-multivalue \
        "$out/warpscope_bg.wasm" -o "$out/warpscope_bg.opt.wasm"
    mv "$out/warpscope_bg.opt.wasm" "$out/warpscope_bg.wasm"
else
    echo "no wasm-opt (WARPSCOPE_WEB_NO_OPT is set, or npm is missing): the .wasm is as wasm-bindgen left it"
fi
raw=$(stat -c %s "$out/warpscope_bg.wasm")
gz=$(gzip -9 -c "$out/warpscope_bg.wasm" | wc -c)
echo "built $out: warpscope_bg.wasm $raw bytes ($gz gzipped; $before before wasm-opt); serve it with e.g. python3 -m http.server -d $out"
