#!/usr/bin/env bash
# warpscope against Dr.Jit (LLVM backend) on this machine, in one run: sets Dr.Jit up in a
# virtual environment (target/peers/venv, or $DRJIT_VENV), times the same kernels in both,
# and prints samples/s with the ratio. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
venv="${DRJIT_VENV:-target/peers/venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q drjit
fi
cargo build --release --bin warpscope
ws=target/release/warpscope
drjit=$("$venv/bin/python" tests/peers/drjit_bench.py)
integrate=$("$ws" integrate --integrand quarter-circle -n 1e9 --json)
bench=$("$ws" bench --json --accuracy-seconds 0)
python3 - "$drjit" "$integrate" "$bench" <<'PY'
import json, sys
drjit, integrate, bench = (json.loads(a) for a in sys.argv[1:])
warps = {row["warp"]: row["gpu_samples_per_s"] for row in bench["warps"]}
rows = [
    ("quarter circle, MC mean", integrate["samples_per_second"], drjit["quarter_circle_mc"]),
    ("exponential, stored f32", warps["exponential"], drjit["exponential_store"]),
    ("uniform, stored f32", warps["uniform"], drjit["uniform_store"]),
]
print(f"warpscope on {bench['adapter']} ({bench['driver']}); Dr.Jit {drjit['drjit']} (LLVM backend)")
print(f"{'kernel':<26} {'warpscope':>12} {'Dr.Jit':>12} {'ratio':>7}")
for name, ours, theirs in rows:
    print(f"{name:<26} {ours:>12.3e} {theirs:>12.3e} {ours / theirs:>6.2f}x")
print("(warpscope stores 8 bytes a 1D sample, (x, xi), as its views read them; Dr.Jit 4)")
PY
