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
# No wasm-opt: Debian's binaryen (108) rewrites the function table that wasm-bindgen's glue
# fills, and the page then fails as it starts (WebAssembly.Table.set: invalid argument).
cp assets/web/index.html "$out/"
raw=$(stat -c %s "$out/warpscope_bg.wasm")
gz=$(gzip -9 -c "$out/warpscope_bg.wasm" | wc -c)
echo "built $out: warpscope_bg.wasm $raw bytes ($gz gzipped); serve it with e.g. python3 -m http.server -d $out"
