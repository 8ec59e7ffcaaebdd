// Counter-based canonical random numbers: xi = hash(sample index, dimension, seed).
// The sample index is 64-bit (vec2: low, high word), so sample i never depends on the
// batch or dispatch shape. Mirrored bit for bit by src/sampling/rng.rs.

// pcg4d hash (Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 2020).
fn pcg4d(input: vec4<u32>) -> vec4<u32> {
    var v = input * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> vec4<u32>(16u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

fn hash_u32(index: vec2<u32>, dim: u32, seed: u32) -> u32 {
    return pcg4d(vec4<u32>(index.x, index.y, dim, seed)).x;
}

// 2^-24: canonical numbers keep the top 24 bits, so xi <= 1 - 2^-24 and never 1.0.
const XI_SCALE: f32 = 5.9604645e-8;
const ONE_MINUS_EPSILON: f32 = 0.99999994;

fn xi_from_bits(bits: u32) -> f32 {
    return f32(bits >> 8u) * XI_SCALE;
}

fn rng_xi(index: vec2<u32>, dim: u32, seed: u32) -> f32 {
    return xi_from_bits(hash_u32(index, dim, seed));
}

fn add_u64(a: vec2<u32>, b: u32) -> vec2<u32> {
    let lo = a.x + b;
    return vec2<u32>(lo, a.y + select(0u, 1u, lo < a.x));
}
