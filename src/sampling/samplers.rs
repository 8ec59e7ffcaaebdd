//! Samplers: where canonical points come from. Mirror of `shaders/lib/samplers.wgsl`.

use super::halton::{HALTON_DIMS, halton};
use super::rng::{ONE_MINUS_EPSILON, hash_u32, rng_xi, xi_from_bits};
use super::sobol::{SOBOL_DIMS, nested_uniform_scramble, sobol_matrices};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Sampler {
    Independent,
    Grid,
    Stratified,
    LatinHypercube,
    Halton,
    Sobol,
}

impl Sampler {
    pub const ALL: [Sampler; 6] = [
        Sampler::Independent,
        Sampler::Grid,
        Sampler::Stratified,
        Sampler::LatinHypercube,
        Sampler::Halton,
        Sampler::Sobol,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Sampler::Independent => "independent",
            Sampler::Grid => "grid",
            Sampler::Stratified => "stratified",
            Sampler::LatinHypercube => "latin-hypercube",
            Sampler::Halton => "halton",
            Sampler::Sobol => "sobol",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Sampler::Independent => "independent uniform xi from the counter-based hash",
            Sampler::Grid => {
                "cell centres of a regular grid, floor(N^(1/d)) cells per axis (N rounded down to k^d)"
            }
            Sampler::Stratified => {
                "one jittered sample in each of k^d <= N cells (in a seeded random order), the rest independent"
            }
            Sampler::LatinHypercube => "one sample per 1/N slab in every dimension",
            Sampler::Halton => "Owen-scrambled radical inverses in prime bases 2, 3, 5, ... (up to 8 dims)",
            Sampler::Sobol => "Owen-scrambled Sobol, hash-based (up to 8 dims)",
        }
    }

    /// The WGSL function implementing this sampler in `shaders/lib/samplers.wgsl`.
    pub fn wgsl_fn(self) -> &'static str {
        match self {
            Sampler::Independent => "sample_independent",
            Sampler::Grid => "sample_grid",
            Sampler::Stratified => "sample_stratified",
            Sampler::LatinHypercube => "sample_latin_hypercube",
            Sampler::Halton => "sample_halton",
            Sampler::Sobol => "sample_sobol",
        }
    }

    /// Samplers that index with the low 32 bits of the sample index.
    pub fn max_count(self) -> u64 {
        match self {
            Sampler::Independent => u64::MAX,
            _ => u32::MAX as u64,
        }
    }

    pub fn max_dims(self) -> u32 {
        match self {
            Sampler::Halton => HALTON_DIMS,
            Sampler::Sobol => SOBOL_DIMS as u32,
            _ => 32,
        }
    }

    /// Whether the points are independent: only then do error bars and tests built for
    /// independent samples apply to one run.
    pub fn is_independent(self) -> bool {
        self == Sampler::Independent
    }

    /// Whether the points are the same for every seed (the grid).
    pub fn is_deterministic(self) -> bool {
        self == Sampler::Grid
    }

    /// The points this sampler draws when asked for `n` in `dims` dimensions: the grid has
    /// k^d points, k = floor(n^(1/d)); every other sampler draws n.
    pub fn points_for(self, n: u64, dims: u32) -> u64 {
        match self {
            Sampler::Grid => (cells_per_axis(n, dims) as u64).pow(dims.max(1)).min(n.max(1)),
            _ => n,
        }
    }

    /// What the sampler does with `n` points in `dims` dimensions, when that is not simply
    /// n points: None otherwise.
    pub fn count_note(self, n: u64, dims: u32) -> Option<String> {
        let k = cells_per_axis(n, dims) as u64;
        let strata = k.pow(dims.max(1));
        match self {
            Sampler::Grid if strata != n => {
                Some(format!("grid: N = {n} rounded down to {k}^{dims} = {strata} points"))
            }
            Sampler::Stratified if strata != n => Some(format!(
                "stratified: {k}^{dims} = {strata} strata, the other {} of {n} points independent",
                n - strata
            )),
            _ => None,
        }
    }
}

/// One randomisation of a point set, laid out as `SamplerConfig` in
/// shaders/lib/samplers.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SamplerConfig {
    pub seed: u32,
    /// Points in the set (Latin hypercube strata per axis).
    pub count: u32,
    /// Grid and stratified: k = floor(count^(1/dims)) cells per axis, k^dims strata.
    pub cells_per_axis: u32,
    pub strata: u32,
    /// The seeds a sampler derives from `seed`, filled on the GPU once per randomisation
    /// (`prepare_sampler`); the host leaves them 0.
    pub keys: [u32; 4],
    /// The rotations of the permutations those keys pick, filled with them; 0 here.
    pub rotations: [u32; 4],
    /// Division by cells_per_axis (0, 1) and by strata (2, 3): `Divisor::gpu_words`.
    pub divisors: [u32; 4],
}

/// Division of 32-bit integers by an invariant d as a multiply and two shifts (Granlund
/// and Montgomery, "Division by invariant integers using multiplication", 1994, figure
/// 4.1): floor(n / d) = (t + ((n - t) >> s1)) >> s2 with t = mulhi(m, n), exact for every n.
/// Mirror of `divide_invariant` in shaders/lib/samplers.wgsl.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Divisor {
    multiplier: u32,
    shift_1: u32,
    shift_2: u32,
}

impl Divisor {
    /// d >= 1 (0 is taken as 1).
    pub fn new(d: u32) -> Self {
        let d = d.max(1);
        // l = ceil(log2 d), m = floor(2^32 (2^l - d) / d) + 1.
        let l = 32 - (d - 1).leading_zeros();
        let multiplier = (((1u64 << 32) * ((1u64 << l) - d as u64)) / d as u64 + 1) as u32;
        Self { multiplier, shift_1: l.min(1), shift_2: l.saturating_sub(1) }
    }

    pub fn divide(self, n: u32) -> u32 {
        let t = ((n as u64 * self.multiplier as u64) >> 32) as u32;
        (t + ((n - t) >> self.shift_1)) >> self.shift_2
    }

    /// (multiplier, shifts) as `divide_invariant` reads them.
    pub fn gpu_words(self) -> [u32; 2] {
        [self.multiplier, self.shift_1 | (self.shift_2 << 16)]
    }
}

impl SamplerConfig {
    pub fn new(seed: u32, count: u64, dims: u32) -> Self {
        let count32 = count.min(u32::MAX as u64) as u32;
        let k = cells_per_axis(count, dims);
        let strata = (k as u64).pow(dims.max(1)).min(u32::MAX as u64) as u32;
        let strata = strata.max(1);
        let [k_multiplier, k_shifts] = Divisor::new(k).gpu_words();
        let [s_multiplier, s_shifts] = Divisor::new(strata).gpu_words();
        Self {
            seed,
            count: count32.max(1),
            cells_per_axis: k,
            strata,
            keys: [0; 4],
            rotations: [0; 4],
            divisors: [k_multiplier, k_shifts, s_multiplier, s_shifts],
        }
    }

    /// The configuration of replicate `r` of `replicates`: its own seed and count.
    pub fn replicate(self, r: u32, replicates: u32, count: u64) -> Self {
        Self {
            seed: replicate_seed(self.seed, r, replicates),
            count: count.clamp(1, u32::MAX as u64) as u32,
            ..self
        }
    }
}

/// The seed of replicate r of R, as `replicate_seed` in the shader: R = 1 keeps the seed.
pub fn replicate_seed(seed: u32, replicate: u32, replicates: u32) -> u32 {
    if replicates <= 1 {
        return seed;
    }
    hash_u32([replicate, 0x5245_5053], 0xffff_fffe, seed)
}

/// floor(N^(1/d)), exact for perfect powers, at least 1.
pub fn cells_per_axis(count: u64, dims: u32) -> u32 {
    let count = count.min(u32::MAX as u64).max(1);
    let mut n = (count as f64).powf(1.0 / dims.max(1) as f64).round() as u64;
    while n > 1 && n.pow(dims) > count {
        n -= 1;
    }
    while (n + 1).checked_pow(dims).is_some_and(|p| p <= count) {
        n += 1;
    }
    n.max(1) as u32
}

fn grid_cell(index: u32, dim: u32, cfg: &SamplerConfig) -> u32 {
    let k = Divisor::new(cfg.cells_per_axis);
    let mut cell = index;
    for _ in 0..dim {
        cell = k.divide(cell);
    }
    cell - k.divide(cell) * cfg.cells_per_axis
}

/// Kensler's permutation of [0, n), as in the shader, rotated by `rotation` = p mod n.
pub fn permute(i_in: u32, n: u32, p: u32, rotation: u32) -> u32 {
    debug_assert!(rotation < n, "rotation {rotation} of a permutation of {n}");
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    let mut i = i_in;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dcb303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e501cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    if i >= n - rotation { i.wrapping_add(rotation).wrapping_sub(n) } else { i + rotation }
}

/// Evaluates samplers on the CPU, exactly as the shaders do.
pub struct CpuSampler {
    pub sampler: Sampler,
    pub cfg: SamplerConfig,
    sobol: Vec<u32>,
}

impl CpuSampler {
    pub fn new(sampler: Sampler, cfg: SamplerConfig) -> Self {
        Self { sampler, cfg, sobol: sobol_matrices() }
    }

    /// Integer bits of the Owen-scrambled Sobol point (top 24 become xi).
    pub fn sobol_bits(&self, index: u32, dim: u32) -> u32 {
        self.sobol_bits_with(self.cfg.seed, index, dim)
    }

    fn sobol_bits_with(&self, seed: u32, index: u32, dim: u32) -> u32 {
        let shuffled = nested_uniform_scramble(index, hash_u32([0x50, 0], 0xffff_ffff, seed));
        let mut x = 0u32;
        let mut i = shuffled;
        let mut bit = 0;
        while i != 0 {
            if i & 1 != 0 {
                x ^= self.sobol[(dim * 32 + bit) as usize];
            }
            i >>= 1;
            bit += 1;
        }
        nested_uniform_scramble(x, hash_u32([0x50, 1], dim, seed))
    }

    pub fn xi(&self, index: u64, dim: u32) -> f32 {
        self.xi_with(&self.cfg, index, dim)
    }

    /// Coordinate `dim` of point `index` of the randomisation `cfg`.
    fn xi_with(&self, cfg: &SamplerConfig, index: u64, dim: u32) -> f32 {
        let low = index as u32;
        match self.sampler {
            Sampler::Independent => rng_xi(index, dim, cfg.seed),
            Sampler::Grid => {
                let cell = grid_cell(low - Divisor::new(cfg.strata).divide(low) * cfg.strata, dim, cfg);
                ((cell as f32 + 0.5) / cfg.cells_per_axis as f32).min(ONE_MINUS_EPSILON)
            }
            Sampler::Stratified => {
                let jitter = rng_xi(index, dim, cfg.seed);
                if index >= cfg.strata as u64 {
                    return jitter;
                }
                let order = hash_u32([0x5354_5241, 0], 0, cfg.seed);
                let stratum = permute(low, cfg.strata, order, order % cfg.strata);
                let cell = grid_cell(stratum, dim, cfg);
                ((cell as f32 + jitter) / cfg.cells_per_axis as f32).min(ONE_MINUS_EPSILON)
            }
            Sampler::LatinHypercube => {
                let p = hash_u32([dim, 0x4c48], 0, cfg.seed);
                let stratum = permute(low % cfg.count, cfg.count, p, p % cfg.count);
                let jitter = rng_xi(index, dim, cfg.seed);
                ((stratum as f32 + jitter) / cfg.count as f32).min(ONE_MINUS_EPSILON)
            }
            Sampler::Halton => halton(low, dim, cfg.seed),
            Sampler::Sobol => xi_from_bits(self.sobol_bits_with(cfg.seed, low, dim)),
        }
    }

    /// Sample `index` drawn as one point, chosen at random, of its own randomisation, as
    /// `picked_point_fn` in src/gpu/compose.rs.
    pub fn pick(&self, index: u64, dims: u32) -> [f32; 3] {
        let base = self.cfg;
        let cfg = SamplerConfig { seed: replicate_seed(base.seed, index as u32, u32::MAX), ..base };
        let point = hash_u32(super::rng::split_index(index), 0x5049_434b, base.seed) % base.count;
        let mut p = [0.0; 3];
        for (d, slot) in p.iter_mut().enumerate().take(dims as usize) {
            *slot = self.xi_with(&cfg, point as u64, d as u32);
        }
        p
    }

    pub fn point(&self, index: u64, dims: u32) -> [f32; 3] {
        let mut p = [0.0; 3];
        for (d, slot) in p.iter_mut().enumerate().take(dims as usize) {
            *slot = self.xi(index, d as u32);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_per_axis_is_floor_of_root() {
        assert_eq!(cells_per_axis(1_000_000, 2), 1000);
        assert_eq!(cells_per_axis(999_999, 2), 999);
        assert_eq!(cells_per_axis(1000, 3), 10);
        assert_eq!(cells_per_axis(7, 1), 7);
    }

    #[test]
    fn permute_is_a_permutation_for_every_rotation() {
        for n in [1u32, 2, 3, 7, 64, 1000, 65_537, 1_000_003] {
            let near_top =
                [u32::MAX, u32::MAX - 500, u32::MAX - n + 1, u32::MAX - n / 2, 0u32.wrapping_sub(n)];
            for p in [0, 1, 0x1234_5678].into_iter().chain(near_top) {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let j = permute(i, n, p, p % n) as usize;
                    assert!(j < n as usize && !seen[j], "n = {n}, p = {p:#x}: {j} twice or outside");
                    seen[j] = true;
                }
            }
        }
    }

    /// The old rotation (i + p) % n wrapped at 2^32: n = 1000, p = 2^32 - 501 hit 704 strata.
    #[test]
    fn the_rotation_does_not_wrap_at_two_to_the_32() {
        let n = 1000;
        let p = 0u32.wrapping_sub(501);
        let distinct: std::collections::HashSet<u32> = (0..n).map(|i| permute(i, n, p, p % n)).collect();
        assert_eq!(distinct.len(), n as usize);
    }

    /// The multiply-and-shift division equals the integer division for every divisor kind
    /// (1, powers of two and their neighbours, above 2^31) and dividends at the edges.
    #[test]
    fn division_by_invariant_integers_is_exact() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u32
        };
        let mut divisors: Vec<u32> = (1..=2000).collect();
        for b in 1..32 {
            divisors.extend([(1u32 << b) - 1, 1 << b, (1 << b) + 1]);
        }
        divisors.extend([u32::MAX, u32::MAX - 1, 0x8000_0001, 1_000_003, 65_536 * 3]);
        divisors.extend((0..2000).map(|_| next()).filter(|&d| d > 0));
        for d in divisors {
            let divisor = Divisor::new(d);
            let edges = [0, 1, d - 1, d, d.wrapping_add(1), u32::MAX, u32::MAX - 1, u32::MAX / d * d];
            for n in edges.into_iter().chain((0..200).map(|_| next())) {
                assert_eq!(divisor.divide(n), n / d, "{n} / {d}");
            }
        }
    }

    /// Stratified points past the k^d strata are independent, so none wraps into a stratum.
    #[test]
    fn stratified_points_past_the_strata_are_independent() {
        let cfg = SamplerConfig::new(4, 10, 2);
        assert_eq!((cfg.cells_per_axis, cfg.strata), (3, 9));
        let s = CpuSampler::new(Sampler::Stratified, cfg);
        assert_eq!(s.xi(9, 0), rng_xi(9, 0, 4));
        assert_eq!(Sampler::Grid.points_for(10, 2), 9);
        assert_eq!(Sampler::Stratified.points_for(10, 2), 10);
    }

    /// Each coordinate of the first 2^k scrambled Sobol points hits every 2^-k interval once.
    #[test]
    fn sobol_dimensions_are_stratified() {
        let s = CpuSampler::new(Sampler::Sobol, SamplerConfig::new(7, 1024, 8));
        for dim in 0..8 {
            let mut seen = [false; 1024];
            for i in 0..1024 {
                let cell = (s.xi(i, dim) * 1024.0) as usize;
                assert!(!seen[cell], "dim {dim}: cell {cell} twice");
                seen[cell] = true;
            }
        }
    }

    /// Dimensions 0 and 1 form a (0,2)-sequence: the first 2^m points put one point in every
    /// elementary interval of area 2^-m.
    #[test]
    fn sobol_first_two_dimensions_are_a_0_2_net() {
        let s = CpuSampler::new(Sampler::Sobol, SamplerConfig::new(3, 256, 2));
        let m = 8;
        for kx in 0..=m {
            let ky = m - kx;
            let mut seen = vec![false; 1 << m];
            for i in 0..(1u64 << m) {
                let cx = (s.xi(i, 0) * (1u32 << kx) as f32) as usize;
                let cy = (s.xi(i, 1) * (1u32 << ky) as f32) as usize;
                let cell = cx * (1 << ky) + cy;
                assert!(!seen[cell], "intervals 2^-{kx} x 2^-{ky}: cell twice");
                seen[cell] = true;
            }
        }
    }
}
