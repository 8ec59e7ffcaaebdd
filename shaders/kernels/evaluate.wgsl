// Evaluates a typed function at a list of points: out[i] = (g(x_i), 1 if g's loops ran past
// their guard). `user_fn` is the snippet's wrapper (src/snippet.rs); the sin and cos it
// calls are trig.wgsl's.
#import trig

// Laid out as `EvaluateParams` in src/gpu/evaluate.rs (checked by src/layout.rs).
struct EvaluateParams {
    count: u32,
    row: u32,
    _pad: vec2<u32>,
}

@group(0) @binding(0) var<uniform> params: EvaluateParams;
@group(0) @binding(1) var<storage, read> inputs: array<f32>;
@group(0) @binding(2) var<storage, read_write> outputs: array<vec2<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * params.row;
    if i < params.count {
        outputs[i] = user_fn(inputs[i]);
    }
}
