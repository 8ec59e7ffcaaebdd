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

// Canonical numbers are the midpoints of 2^23 equal cells of [0, 1): the top 23 bits k of
// the hash give xi = (k + 1/2) 2^-23, the odd multiples of 2^-24. Every one is an exact f32,
// xi lies in [2^-24, 1 - 2^-24] (never 0, never 1), 1 - xi is exact and canonical too, and
// E[xi] = 1/2 exactly: the midpoint rule's O(2^-46 f'') in place of a floor's 2^-25 f'.
const XI_SCALE: f32 = 5.9604645e-8;
const ONE_MINUS_EPSILON: f32 = 0.99999994;

fn xi_from_bits(bits: u32) -> f32 {
    return f32((bits >> 8u) | 1u) * XI_SCALE;
}

// The canonical number of the cell (R + 1/2) / B falls in: the midpoint of its 2^-23 cell,
// floor((2R + 1) 2^22 / B) by long division in 4-bit steps (B <= 2^28), written out.
fn xi_from_fraction(r_in: u32, b: u32) -> f32 {
    let numerator = 2u * r_in + 1u;
    var q = numerator / b;
    var r = numerator % b;
    var t = r << 4u;
    q = (q << 4u) | (t / b);
    r = t % b;
    t = r << 4u;
    q = (q << 4u) | (t / b);
    r = t % b;
    t = r << 4u;
    q = (q << 4u) | (t / b);
    r = t % b;
    t = r << 4u;
    q = (q << 4u) | (t / b);
    r = t % b;
    t = r << 4u;
    q = (q << 4u) | (t / b);
    r = t % b;
    t = r << 2u;
    q = (q << 2u) | (t / b);
    return f32((q << 1u) | 1u) * XI_SCALE;
}

fn rng_xi(index: vec2<u32>, dim: u32, seed: u32) -> f32 {
    return xi_from_bits(hash_u32(index, dim, seed));
}

fn add_u64(a: vec2<u32>, b: u32) -> vec2<u32> {
    let lo = a.x + b;
    return vec2<u32>(lo, a.y + select(0u, 1u, lo < a.x));
}

// A 32-bit mixer (Wellons' lowbias32) for the digit permutations.
fn mix_bits(x_in: u32) -> u32 {
    var x = x_in;
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}
