// What every warp shares: constants, the parameters a kernel's uniforms hold, and the CDF
// table that discrete and tabulated warps search. Each warp's own formulas are its file in
// shaders/warps/, beside its CPU twin in src/warp/kinds/; a kernel imports the warps its
// scene draws (`Warp::wgsl_imports`). Every sample function is guarded where its method
// fails: xi near 1 (log(1 - xi)), asin near 1, sqrt near 0, and rounding past the end of
// the domain. The shared search's CPU twin is src/warp/warps.rs.
#import rng

const PI: f32 = 3.14159265358979;
const INV_PI: f32 = 0.318309886183791;
// Largest f32 below pi/2: f32(pi/2) rounds up, and cos of it is negative.
const HALF_PI_BELOW: f32 = 1.5707963;

// ---- The warps' parameters, as src/warp/gpu_params.rs lays them out ----
// A 1D warp's parameters fill slot x; a product's second warp, slot y. Each warp with
// parameters reads its slot as its own struct (in its file), by field name.
struct WarpParams {
    x: vec4<f32>,
    y: vec4<f32>,
}

// The warp's parameters (`warp` in each kernel's uniforms), copied once per invocation:
// every kernel that imports this file starts with `warp_params = params.warp;`. A uniform
// read inside a loop costs llvmpipe a masked gather per read; a private copy costs nothing.
var<private> warp_params: WarpParams;

// ---- 1D tables: discrete outcomes and tabulated pdfs, both inverted by CDF search ----
// Binding 2 of group 0 is reserved for the table in every kernel that imports this file.
@group(0) @binding(2) var<storage, read> table: array<f32>;

// `table` holds the CDF at the right edge of each entry, last entry exactly 1.
// Returns the first entry k with u < cdf[k]: a zero-weight entry repeats its
// predecessor's CDF and is never picked.
fn cdf_search(u: f32, first: u32, count: u32) -> u32 {
    var lo = 0u;
    var hi = count - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if u < table[first + mid] {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return lo;
}
fn table_cdf_before(k: u32, first: u32) -> f32 {
    return select(0.0, table[first + k - 1u], k > 0u);
}

// ---- The disks' density, shared by both maps ----
fn disk_pdf(x: vec2<f32>) -> f32 {
    return select(0.0, INV_PI, dot(x, x) <= 1.0 + 1e-6);
}
