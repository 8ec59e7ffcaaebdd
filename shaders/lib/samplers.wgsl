// Samplers: where the canonical points xi in [0,1)^d come from.
// Mirrored by src/sampling/samplers.rs (integer outputs bit for bit, floats within ulps).
#import rng
#import sobol_matrices
#import halton_digits

// Laid out as `SamplerConfig` in src/sampling/samplers.rs (checked by src/layout.rs).
// One randomisation of a point set: replicated estimators run several, each with its own
// seed (replicate_seed) and its own count.
struct SamplerConfig {
    seed: u32,
    // Points in this randomisation (Latin hypercube strata per axis).
    count: u32,
    // Grid and stratified: k = floor(count^(1/dims)) cells per axis, and k^dims strata.
    cells_per_axis: u32,
    strata: u32,
    // The seeds the sampler derives from `seed`: dimensions 0 to 2 in x, y, z, one for
    // the whole point set in w. Filled once per randomisation by the generated
    // `prepare_sampler` (a keys_* function below) before a kernel's loop: llvmpipe does not
    // hoist a hash of the seed out of a loop, so each sample paid for them. Dimensions
    // past 2 hash their seed per sample.
    keys: vec4<u32>,
    // The rotations p mod n of the permutations (`permute`) the keys pick: Latin hypercube
    // dimensions 0 to 2 in x, y, z, the stratified order in w, filled with the keys.
    rotations: vec4<u32>,
    // Division by cells_per_axis (x, y) and by strata (z, w) as multiply and shifts
    // (`divide_invariant`), from the host (`Divisor` in src/sampling/samplers.rs): llvmpipe
    // divides by a value it cannot see one lane at a time.
    divisors: vec4<u32>,
}

// floor(n / d) for the d whose (multiplier, shifts) `divisor` holds: Granlund and
// Montgomery's round-up method ("Division by invariant integers using multiplication",
// 1994, figure 4.1), exact for every 32-bit n and d.
fn divide_invariant(n: u32, divisor: vec2<u32>) -> u32 {
    let t = mul_hi_u32(n, divisor.x);
    return (t + ((n - t) >> (divisor.y & 0xffffu))) >> (divisor.y >> 16u);
}

// The high word of the 64-bit product a b, from 16-bit halves.
fn mul_hi_u32(a: u32, b: u32) -> u32 {
    let a_lo = a & 0xffffu;
    let a_hi = a >> 16u;
    let b_lo = b & 0xffffu;
    let b_hi = b >> 16u;
    let hi_lo = a_hi * b_lo;
    let cross = ((a_lo * b_lo) >> 16u) + (hi_lo & 0xffffu) + a_lo * b_hi;
    return a_hi * b_hi + (hi_lo >> 16u) + (cross >> 16u);
}

fn keys_independent(cfg: SamplerConfig) -> SamplerConfig {
    return cfg;
}

fn keys_grid(cfg: SamplerConfig) -> SamplerConfig {
    return cfg;
}

fn keys_stratified(cfg_in: SamplerConfig) -> SamplerConfig {
    var cfg = cfg_in;
    cfg.keys.w = stratified_order_seed(cfg.seed);
    cfg.rotations.w = cfg.keys.w % cfg.strata;
    return cfg;
}

fn keys_latin_hypercube(cfg_in: SamplerConfig) -> SamplerConfig {
    var cfg = cfg_in;
    cfg.keys = vec4<u32>(latin_hypercube_seed(0u, cfg.seed), latin_hypercube_seed(1u, cfg.seed), latin_hypercube_seed(2u, cfg.seed), 0u);
    cfg.rotations = vec4<u32>(cfg.keys.x % cfg.count, cfg.keys.y % cfg.count, cfg.keys.z % cfg.count, 0u);
    return cfg;
}

fn keys_halton(cfg_in: SamplerConfig) -> SamplerConfig {
    var cfg = cfg_in;
    cfg.keys = vec4<u32>(halton_seed(0u, cfg.seed), halton_seed(1u, cfg.seed), halton_seed(2u, cfg.seed), 0u);
    return cfg;
}

fn keys_sobol(cfg_in: SamplerConfig) -> SamplerConfig {
    var cfg = cfg_in;
    cfg.keys = vec4<u32>(sobol_seed(0u, cfg.seed), sobol_seed(1u, cfg.seed), sobol_seed(2u, cfg.seed), sobol_shuffle_seed(cfg.seed));
    return cfg;
}

// Dimension `dim`'s prepared key (callers hash their own past dimension 2).
fn prepared_key(dim: u32, cfg: SamplerConfig) -> u32 {
    return cfg.keys[min(dim, 2u)];
}

fn stratified_order_seed(seed: u32) -> u32 {
    return hash_u32(vec2<u32>(0x53545241u, 0u), 0u, seed);
}

fn latin_hypercube_seed(dim: u32, seed: u32) -> u32 {
    return hash_u32(vec2<u32>(dim, 0x4c48u), 0u, seed);
}

fn halton_seed(dim: u32, seed: u32) -> u32 {
    return hash_u32(vec2<u32>(dim, 0x48414cu), 0u, seed);
}

fn sobol_seed(dim: u32, seed: u32) -> u32 {
    return hash_u32(vec2<u32>(0x50u, 1u), dim, seed);
}

fn sobol_shuffle_seed(seed: u32) -> u32 {
    return hash_u32(vec2<u32>(0x50u, 0u), 0xffffffffu, seed);
}

// The seed of replicate r of R: R = 1 keeps the seed itself.
fn replicate_seed(seed: u32, replicate: u32, replicates: u32) -> u32 {
    if replicates <= 1u {
        return seed;
    }
    return hash_u32(vec2<u32>(replicate, 0x52455053u), 0xfffffffeu, seed);
}

// Digit `dim` of the cell holding sample `index` on an axis-aligned grid, cells_per_axis^dims cells.
fn grid_cell(index: u32, dim: u32, cfg: SamplerConfig) -> u32 {
    var cell = index;
    for (var d = 0u; d < dim; d++) {
        cell = divide_invariant(cell, cfg.divisors.xy);
    }
    return cell - divide_invariant(cell, cfg.divisors.xy) * cfg.cells_per_axis;
}

// index mod strata.
fn grid_stratum(index: u32, cfg: SamplerConfig) -> u32 {
    return index - divide_invariant(index, cfg.divisors.zw) * cfg.strata;
}

fn sample_independent(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    return rng_xi(index, dim, cfg.seed);
}

// Cell centres. The grid has k^d points; callers round N down to that (the points past it
// would repeat the first ones).
fn sample_grid(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let cell = grid_cell(grid_stratum(index.x, cfg), dim, cfg);
    return min((f32(cell) + 0.5) / f32(cfg.cells_per_axis), ONE_MINUS_EPSILON);
}

// One jittered point in each of the k^d strata; the N - k^d points past them are
// independent and uniform, so the mean of all N stays unbiased for every N. The strata are
// visited in an order hashed from the seed, so the first m points are m strata drawn at
// random: a run stopped early is unbiased too.
fn sample_stratified(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    let jitter = rng_xi(index, dim, cfg.seed);
    if index.y != 0u || index.x >= cfg.strata {
        return jitter;
    }
    let stratum = permute(index.x, cfg.strata, cfg.keys.w, cfg.rotations.w);
    return stratified_coordinate(grid_cell(stratum, dim, cfg), jitter, cfg);
}

fn stratified_coordinate(cell: u32, jitter: f32, cfg: SamplerConfig) -> f32 {
    return min((f32(cell) + jitter) / f32(cfg.cells_per_axis), ONE_MINUS_EPSILON);
}

// Stratified point `index` in one or two dimensions (y is 0 in one): sample_stratified on
// each, with the stratum drawn once for the point.
fn point_stratified(index: vec2<u32>, two: bool, cfg: SamplerConfig) -> vec2<f32> {
    let jitter = vec2<f32>(rng_xi(index, 0u, cfg.seed), select(0.0, rng_xi(index, 1u, cfg.seed), two));
    if index.y != 0u || index.x >= cfg.strata {
        return jitter;
    }
    let stratum = permute(index.x, cfg.strata, cfg.keys.w, cfg.rotations.w);
    // In one dimension the stratum is the cell (k = strata).
    if !two {
        return vec2<f32>(stratified_coordinate(stratum, jitter.x, cfg), 0.0);
    }
    // The stratum's digits, its cells on the two axes.
    let above_x = divide_invariant(stratum, cfg.divisors.xy);
    let above_y = divide_invariant(above_x, cfg.divisors.xy);
    let cells = vec2<u32>(stratum, above_x) - vec2<u32>(above_x, above_y) * cfg.cells_per_axis;
    return vec2<f32>(stratified_coordinate(cells.x, jitter.x, cfg), stratified_coordinate(cells.y, jitter.y, cfg));
}

// Kensler's hash-based permutation of [0, n) ("Correlated Multi-Jittered Sampling", 2013),
// cycle-walking until the value falls inside [0, n), then rotated by rotation = p mod n
// (added modulo n without overflowing 32 bits).
fn permute(i: u32, n: u32, p: u32, rotation: u32) -> u32 {
    let w = permute_mask(n);
    var j = i;
    loop {
        j = kensler_hash(j, p, w);
        if j < n {
            break;
        }
    }
    return permute_rotate(j, n, rotation);
}

// `permute` of x and of y (each with its own key p and rotation), the walks in step: a CPU
// overlaps their chains of multiplies, where one walk after the other waited for each.
fn permute_pair(i_in: vec2<u32>, n: u32, p: vec2<u32>, rotation: vec2<u32>) -> vec2<u32> {
    let w = permute_mask(n);
    var i = i_in;
    var done = vec2<bool>(false);
    loop {
        let j = vec2<u32>(kensler_hash(i.x, p.x, w), kensler_hash(i.y, p.y, w));
        i = select(j, i, done);
        done = done | (i < vec2<u32>(n));
        if all(done) {
            break;
        }
    }
    return vec2<u32>(permute_rotate(i.x, n, rotation.x), permute_rotate(i.y, n, rotation.y));
}

// 2^m - 1 for the least 2^m >= n: the domain `kensler_hash` permutes.
fn permute_mask(n: u32) -> u32 {
    var m = n - 1u;
    m |= m >> 1u;
    m |= m >> 2u;
    m |= m >> 4u;
    m |= m >> 8u;
    m |= m >> 16u;
    return m;
}

// One trip of the walk: Kensler's permutation of [0, w] keyed by p.
fn kensler_hash(i: u32, p: u32, w: u32) -> u32 {
    var j = i ^ p;
    j *= 0xe170893du;
    j ^= p >> 16u;
    j ^= (j & w) >> 4u;
    j ^= p >> 8u;
    j *= 0x0929eb3fu;
    j ^= p >> 23u;
    j ^= (j & w) >> 1u;
    j *= 1u | (p >> 27u);
    j *= 0x6935fa69u;
    j ^= (j & w) >> 11u;
    j *= 0x74dcb303u;
    j ^= (j & w) >> 2u;
    j *= 0x9e501cc3u;
    j ^= (j & w) >> 2u;
    j *= 0xc860a3dfu;
    j &= w;
    j ^= j >> 5u;
    return j;
}

// (i + rotation) mod n for i, rotation < n, without overflowing 32 bits.
fn permute_rotate(i: u32, n: u32, rotation: u32) -> u32 {
    return select(i + rotation, i + rotation - n, i >= n - rotation);
}

fn sample_latin_hypercube(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    var key = prepared_key(dim, cfg);
    var rotation = cfg.rotations[min(dim, 2u)];
    if dim > 2u {
        key = latin_hypercube_seed(dim, cfg.seed);
        rotation = key % cfg.count;
    }
    let stratum = permute(latin_hypercube_index(index, cfg), cfg.count, key, rotation);
    return latin_hypercube_coordinate(stratum, rng_xi(index, dim, cfg.seed), cfg);
}

// Indices past count (none of the kernels draws them) start over: the branch keeps the
// division out of the common case.
fn latin_hypercube_index(index: vec2<u32>, cfg: SamplerConfig) -> u32 {
    var i = index.x;
    if i >= cfg.count {
        i %= cfg.count;
    }
    return i;
}

fn latin_hypercube_coordinate(stratum: u32, jitter: f32, cfg: SamplerConfig) -> f32 {
    return min((f32(stratum) + jitter) / f32(cfg.count), ONE_MINUS_EPSILON);
}

// Latin hypercube point `index` in one or two dimensions (y is 0 in one):
// sample_latin_hypercube on each, the two permutations walked in step.
fn point_latin_hypercube(index: vec2<u32>, two: bool, cfg: SamplerConfig) -> vec2<f32> {
    let i = latin_hypercube_index(index, cfg);
    var strata = vec2<u32>(0u);
    if two {
        strata = permute_pair(vec2<u32>(i), cfg.count, cfg.keys.xy, cfg.rotations.xy);
    } else {
        strata.x = permute(i, cfg.count, cfg.keys.x, cfg.rotations.x);
    }
    return vec2<f32>(
        latin_hypercube_coordinate(strata.x, rng_xi(index, 0u, cfg.seed), cfg),
        select(0.0, latin_hypercube_coordinate(strata.y, rng_xi(index, 1u, cfg.seed), cfg), two),
    );
}

// Scrambled Halton (src/sampling/halton.rs): base 2 is the nested uniform scramble of the
// reversed bits, as for Sobol; bases 3 to 19 permute each of their m digits with a
// permutation hashed from the seed, the digit's place and the digits above it (nested, as
// Owen's scramble), generated straight-line in halton_digits.wgsl.
fn sample_halton(index: vec2<u32>, dim: u32, cfg: SamplerConfig) -> f32 {
    var seed = prepared_key(dim, cfg);
    if dim > 2u {
        seed = halton_seed(dim, cfg.seed);
    }
    if dim == 0u {
        return xi_from_bits(nested_uniform_scramble(reverseBits(index.x), seed));
    }
    return halton_digits(index.x, dim, seed);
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
    var seed = prepared_key(dim, cfg);
    if dim > 2u {
        seed = sobol_seed(dim, cfg.seed);
    }
    let shuffled = nested_uniform_scramble(index.x, cfg.keys.w);
    let bits = nested_uniform_scramble(sobol_u32(shuffled, dim), seed);
    return xi_from_bits(bits);
}
