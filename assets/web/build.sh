#!/usr/bin/env bash
# Builds the page into web/ in the cargo target folder (target/web, or $CARGO_TARGET_DIR/web):
# index.html, the JS glue and the .wasm, from this crate for wasm32-unknown-unknown with
# wgpu's WebGPU backend. Installs what it lacks from the package registries: the wasm32
# target (rustup), wasm-bindgen-cli at the version Cargo.lock pins (cargo install, kept in
# ~/.cargo/bin), binaryen's wasm-opt (npm, kept in the target folder). A .wasm that is the
# same as one wasm-opt has already optimised is not optimised again.
set -euo pipefail
cd "$(dirname "$0")/../.."
target_dir=${CARGO_TARGET_DIR:-target}
out=$target_dir/web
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
wasm-bindgen --target web --no-typescript --out-dir "$out" "$target_dir/$target/release/warpscope.wasm"
cp assets/web/index.html "$out/"
before=$(stat -c %s "$out/warpscope_bg.wasm")
# wasm-opt -O1 from binaryen 132, the npm registry's build (WebAssembly run by Node): Debian's
# binaryen 108 rewrites the function table that wasm-bindgen's glue fills, and the page then
# fails as it starts (WebAssembly.Table.set: invalid argument). -O1, not -Oz: as gzipped for
# the wire the two are the same size (3.55 and 3.57 MB of a 12.1 MB .wasm; 10.0 and 9.2 MB
# unzipped), and -O1 takes 47 s on 2 cores where -Oz and -Os take 170. WARPSCOPE_WEB_NO_OPT=1
# skips it (a larger .wasm); so does a machine without npm. Its output is kept by the
# input's hash (the last four): the .wasm does not change when only tests or documents do.
binaryen_version=132.0.0
tools=$target_dir/web-tools
binaryen=$tools/node_modules/.bin/wasm-opt
if [ -n "${CI:-}" ] && ! command -v npm >/dev/null; then
    echo "CI is set and npm is missing: the page CI tests is the optimised one (install Node.js and npm)" >&2
    exit 1
fi
if [ -z "${WARPSCOPE_WEB_NO_OPT:-}" ] && command -v npm >/dev/null; then
    if [ "$("$binaryen" --version 2>/dev/null | grep -o 'version [0-9]*' | cut -d' ' -f2)" != "${binaryen_version%%.*}" ]; then
        echo "+ npm install binaryen@$binaryen_version"
        npm install --silent --no-audit --no-fund --prefix "$tools" "binaryen@$binaryen_version"
    fi
    flags=(-O1 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext
        --enable-mutable-globals --enable-reference-types --enable-multivalue)
    kept=$target_dir/web-opt/$({ echo "$binaryen_version ${flags[*]}"; cat "$out/warpscope_bg.wasm"; } | sha256sum | cut -c1-32).wasm
    if [ -f "$kept" ]; then
        echo "+ wasm-opt: this .wasm was optimised before ($kept)"
        touch "$kept"
    else
        echo "+ wasm-opt -O1 (about a minute)"
        mkdir -p "$(dirname "$kept")"
        "$binaryen" "${flags[@]}" "$out/warpscope_bg.wasm" -o "$kept.partial"
        mv "$kept.partial" "$kept"
        # shellcheck disable=SC2012
        ls -t "$(dirname "$kept")"/*.wasm | tail -n +5 | xargs -r rm -f
    fi
    cp "$kept" "$out/warpscope_bg.wasm"
else
    echo "no wasm-opt (WARPSCOPE_WEB_NO_OPT is set, or npm is missing): the .wasm is as wasm-bindgen left it"
fi
raw=$(stat -c %s "$out/warpscope_bg.wasm")
gz=$(gzip -9 -c "$out/warpscope_bg.wasm" | wc -c)
echo "built $out: warpscope_bg.wasm $raw bytes ($gz gzipped; $before before wasm-opt); serve it with e.g. python3 -m http.server -d $out"
