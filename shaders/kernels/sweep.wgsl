// Exhaustive sweep: every representable canonical xi = k 2^-24 through a 1D warp,
// counting NaN, Inf, samples outside the domain and invalid densities.
#import rng
#import warps

// Laid out as `SweepParams` in src/gpu/sweep.rs (checked by src/layout.rs).
struct SweepParams {
    domain_lo: f32,
    domain_hi: f32,
    table_len: u32,
    _pad: u32,
    warp: WarpParams,
}

// Laid out as `SweepCounts` in src/gpu/sweep.rs (checked by src/layout.rs).
struct SweepCounts {
    nan: atomic<u32>,
    inf: atomic<u32>,
    outside: atomic<u32>,
    bad_pdf: atomic<u32>,
    zero_pdf: atomic<u32>,
    // Smallest k that failed any check (0xffffffff when none did).
    first_failure: atomic<u32>,
    // Extremes of the samples as order-preserving bit patterns.
    min_key: atomic<u32>,
    max_key: atomic<u32>,
}

@group(0) @binding(0) var<uniform> params: SweepParams;
@group(0) @binding(1) var<storage, read_write> counts: SweepCounts;

const SWEEP_SIZE: u32 = 16777216u;
const XI_PER_INVOCATION: u32 = 16u;

// Maps float bits to u32 keys that order like the floats (negative below positive).
fn order_key(x: f32) -> u32 {
    let bits = bitcast<u32>(x);
    return select(bits | 0x80000000u, ~bits, (bits & 0x80000000u) != 0u);
}

fn is_nan(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u;
}
fn is_inf(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) == 0x7f800000u;
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    warp_params = params.warp;
    var lo_key = 0xffffffffu;
    var hi_key = 0u;
    for (var j = 0u; j < XI_PER_INVOCATION; j++) {
        let k = gid.x * XI_PER_INVOCATION + j;
        if k >= SWEEP_SIZE {
            break;
        }
        let u = f32(k) * XI_SCALE;
        let s = warp(vec3<f32>(u, 0.5, 0.5));
        let x = s.x;
        var failed = false;
        if is_nan(x) {
            atomicAdd(&counts.nan, 1u);
            failed = true;
        } else if is_inf(x) {
            atomicAdd(&counts.inf, 1u);
            failed = true;
        } else {
            lo_key = min(lo_key, order_key(x));
            hi_key = max(hi_key, order_key(x));
            if x < params.domain_lo || x > params.domain_hi {
                atomicAdd(&counts.outside, 1u);
                failed = true;
            }
        }
        if is_nan(s.w) || is_inf(s.w) || s.w < 0.0 {
            atomicAdd(&counts.bad_pdf, 1u);
            failed = true;
        } else if s.w == 0.0 {
            // A density of zero where a sample landed: allowed only on the domain's edge
            // (x = 0 for p = 2x), and reported.
            atomicAdd(&counts.zero_pdf, 1u);
        }
        if failed {
            atomicMin(&counts.first_failure, k);
        }
    }
    atomicMin(&counts.min_key, lo_key);
    atomicMax(&counts.max_key, hi_key);
}
