"""The kernels `warpscope bench` times, written in Dr.Jit (Mitsuba 3's array library, LLVM
backend), timed the same way: best of several runs after a warm-up that compiles them.

Prints one JSON object: samples/s of each kernel.
  quarter_circle_mc: PCG32 xi, sqrt(1 - xi^2), the mean (nothing stored per sample)
  exponential_store: PCG32 xi, -log(1 - xi) / 2 written to an f32 array of N
  uniform_store:     PCG32 xi written to an f32 array of N
"""
import json
import sys
import time

import drjit as dr
from drjit.llvm import Float, PCG32, UInt32

N = 1 << 24
RUNS = int(sys.argv[1]) if len(sys.argv) > 1 else 5


def best(kernel):
    kernel(0)  # compiles
    times = []
    for seed in range(1, RUNS + 1):
        start = time.perf_counter()
        kernel(seed)
        times.append(time.perf_counter() - start)
    return N / min(times)


def quarter_circle(seed):
    rng = PCG32(size=N, initstate=UInt32(seed))
    x = rng.next_float32()
    estimate = dr.mean(dr.sqrt(1.0 - x * x))
    dr.eval(estimate)
    dr.sync_thread()
    return estimate


def exponential(seed):
    rng = PCG32(size=N, initstate=UInt32(seed))
    x = -dr.log(1.0 - rng.next_float32()) / 2.0
    dr.eval(x)
    dr.sync_thread()
    return x


def uniform(seed):
    rng = PCG32(size=N, initstate=UInt32(seed))
    x = Float(rng.next_float32())
    dr.eval(x)
    dr.sync_thread()
    return x


print(
    json.dumps(
        {
            "drjit": dr.__version__,
            "samples_per_run": N,
            "quarter_circle_mc": best(quarter_circle),
            "exponential_store": best(exponential),
            "uniform_store": best(uniform),
        }
    )
)
