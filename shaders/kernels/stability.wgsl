// The stability ladder: one form of a warp's formula at every u = k 2^-24, k < 2^24 (the
// canonical numbers are the odd k), written out for the CPU to compare against f64.
// `form` is generated per form (src/gpu/forms.rs, from the ladders in src/stability.rs); the
// forms warpscope's warps use call the warps' own files (those with a ladder, imported
// below), the others are below (integrands.wgsl is there for tests to evaluate an integrand
// exactly as the integration kernel does).
#import rng
#import warps
#import exponential
#import cosine
#import sphere
#import hemisphere
#import linear
#import integrands

// Laid out as `FormParams` in src/gpu/forms.rs (checked by src/layout.rs).
struct FormParams {
    // Grid points in all: 2^24.
    count: u32,
    // The warp whose generated `warp` a form may call: its table and parameters.
    table_len: u32,
    _pad0: u32,
    _pad1: u32,
    warp: WarpParams,
}

@group(0) @binding(0) var<uniform> params: FormParams;
@group(0) @binding(1) var<storage, read_write> values: array<f32>;

const FORMS_PER_INVOCATION: u32 = 16u;

// ---- Forms no warp uses: the ladder's lower rungs ----
// -log(1 - u) with the driver's log: 1 - u is exact, but log near 1 loses relative accuracy.
fn form_neg_log_one_minus(u: f32) -> f32 {
    return -log(1.0 - u);
}
// -log(u): the same distribution as -log(1 - u), mirrored, with the loss near u = 1.
fn form_neg_log(u: f32) -> f32 {
    return -log(u);
}
// The driver's asin.
fn form_asin_builtin(u: f32) -> f32 {
    return asin(u);
}
// sqrt(1 - z^2): z^2 rounds, and 1 - z^2 cancels as |z| nears 1.
fn form_sqrt_one_minus_square(z: f32) -> f32 {
    return sqrt(max(0.0, 1.0 - z * z));
}
// 2 sqrt(u (1 - u)): the sphere's sin(theta) for z = 1 - 2u, from u itself.
fn form_two_sqrt_u_one_minus_u(u: f32) -> f32 {
    return 2.0 * sqrt(u * (1.0 - u));
}
// sqrt(u (2 - u)): the hemisphere's sin(theta) for z = 1 - u, from u itself.
fn form_sqrt_u_two_minus_u(u: f32) -> f32 {
    return sqrt(u * (2.0 - u));
}
// The lecture's inverse for p proportional to x on [2, 4].
fn form_linear_lecture(u: f32) -> f32 {
    return 2.0 * sqrt(3.0 * u + 1.0);
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    warp_params = params.warp;
    for (var j = 0u; j < FORMS_PER_INVOCATION; j++) {
        let k = gid.x * FORMS_PER_INVOCATION + j;
        if k >= params.count {
            return;
        }
        values[k] = form(f32(k) * XI_SCALE);
    }
}
