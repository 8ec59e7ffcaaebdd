// Samplers: where the canonical points xi in [0,1)^d come from.
// Mirrored by src/sampling/sampler.rs (integer outputs bit for bit, floats within ulps).
#import rng
#import sobol_matrices

// Kept in sync with `SamplerConfig` in src/sampling/sampler.rs.
struct SamplerConfig {
    seed: u32,
    // Total number of samples N (grid, stratified and Latin hypercube need it).
    count: u32,
    // Cells per axis for grid and stratified sampling: floor(N^(1/dims)).
    cells_per_axis: u32,
    dims: u32,
}

// Digit `dim` of the cell holding sample `index` on an axis-aligned grid, cells_per_axis^dims cells.
fn grid_cell(index: u32, dim: u32, cfg: SamplerConfig) -> u32 {
    var cell = index;
    for (var d = 0u; d < dim; d++) {
        cell /= cfg.cells_per_axis;
    }
    return cell % cfg.cells_per_axis;
}

fn sample_independent(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    return rng_xi(index, dim, cfg.seed);
}

fn sample_grid(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let cell = grid_cell(index.x, dim, cfg);
    return min((f32(cell) + 0.5) / f32(cfg.cells_per_axis), ONE_MINUS_EPSILON);
}

fn sample_stratified(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let cell = grid_cell(index.x, dim, cfg);
    let jitter = rng_xi(index, dim, cfg.seed);
    return min((f32(cell) + jitter) / f32(cfg.cells_per_axis), ONE_MINUS_EPSILON);
}

// Kensler's hash-based permutation of [0, n) ("Correlated Multi-Jittered Sampling", 2013),
// cycle-walking until the value falls inside [0, n).
fn permute(i_in: u32, n: u32, p: u32) -> u32 {
    var w = n - 1u;
    w |= w >> 1u;
    w |= w >> 2u;
    w |= w >> 4u;
    w |= w >> 8u;
    w |= w >> 16u;
    var i = i_in;
    loop {
        i ^= p;
        i *= 0xe170893du;
        i ^= p >> 16u;
        i ^= (i & w) >> 4u;
        i ^= p >> 8u;
        i *= 0x0929eb3fu;
        i ^= p >> 23u;
        i ^= (i & w) >> 1u;
        i *= 1u | (p >> 27u);
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11u;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2u;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2u;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5u;
        if i < n {
            break;
        }
    }
    return (i + p) % n;
}

fn sample_latin_hypercube(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let stratum = permute(index.x % cfg.count, cfg.count, hash_u32(vec2<u32>(dim, 0x4c48u), 0u, cfg.seed));
    let jitter = rng_xi(index, dim, cfg.seed);
    return min((f32(stratum) + jitter) / f32(cfg.count), ONE_MINUS_EPSILON);
}

const HALTON_BASES: array<u32, 8> = array<u32, 8>(2u, 3u, 5u, 7u, 11u, 13u, 17u, 19u);

// Radical inverse of the low 32 bits of the index in the dim-th prime base.
fn sample_halton(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let base = HALTON_BASES[dim];
    let inv_base = 1.0 / f32(base);
    var i = index.x;
    var value = 0.0;
    var scale = inv_base;
    while i != 0u {
        value += f32(i % base) * scale;
        i /= base;
        scale *= inv_base;
    }
    return min(value, ONE_MINUS_EPSILON);
}

// Owen-scrambled Sobol (Burley, "Practical Hash-based Owen Scrambling", JCGT 2020).
// sobol_u32 (Joe and Kuo's direction numbers) is generated from src/sampling/sobol.rs into
// sobol_matrices.wgsl (a test keeps the two in step).
fn laine_karras_permutation(x_in: u32, seed: u32) -> u32 {
    var x = x_in + seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

fn nested_uniform_scramble(x: u32, seed: u32) -> u32 {
    return reverseBits(laine_karras_permutation(reverseBits(x), seed));
}

fn sample_sobol(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let shuffled = nested_uniform_scramble(index.x, hash_u32(vec2<u32>(0x50u, 0u), 0xffffffffu, cfg.seed));
    let bits = nested_uniform_scramble(sobol_u32(shuffled, dim), hash_u32(vec2<u32>(0x50u, 1u), dim, cfg.seed));
    return xi_from_bits(bits);
}
