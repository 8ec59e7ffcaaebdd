//! Mirror of `shaders/lib/rng.wgsl`: xi = hash(sample index, dimension, seed), bit for bit.

/// 2^-24: canonical numbers are odd multiples of it, (k + 1/2) 2^-23 for the top 23 bits k.
pub const XI_SCALE: f32 = 1.0 / 16_777_216.0;
/// The largest f32 below one, 1 - 2^-24: the largest canonical number; samplers clamp to it.
pub const ONE_MINUS_EPSILON: f32 = 0.999_999_94;
/// The smallest canonical number, 2^-24.
pub const XI_MIN: f32 = XI_SCALE;

/// pcg4d (Jarzynski and Olano, JCGT 2020).
pub fn pcg4d(input: [u32; 4]) -> [u32; 4] {
    let mut v = input.map(|x| x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223));
    let mix = |v: &mut [u32; 4]| {
        v[0] = v[0].wrapping_add(v[1].wrapping_mul(v[3]));
        v[1] = v[1].wrapping_add(v[2].wrapping_mul(v[0]));
        v[2] = v[2].wrapping_add(v[0].wrapping_mul(v[1]));
        v[3] = v[3].wrapping_add(v[1].wrapping_mul(v[2]));
    };
    mix(&mut v);
    v = v.map(|x| x ^ (x >> 16));
    mix(&mut v);
    v
}

/// Splits a 64-bit sample index into the (low, high) words the shaders use.
pub fn split_index(index: u64) -> [u32; 2] {
    [index as u32, (index >> 32) as u32]
}

pub fn hash_u32(index: [u32; 2], dim: u32, seed: u32) -> u32 {
    pcg4d([index[0], index[1], dim, seed])[0]
}

/// The midpoint of the 2^-23 cell that the top 23 bits select: never 0, never 1, mean 1/2.
pub fn xi_from_bits(bits: u32) -> f32 {
    ((bits >> 8) | 1) as f32 * XI_SCALE
}

/// Wellons' lowbias32, as `mix_bits`.
pub fn mix_bits(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// The canonical number of the 2^-23 cell holding (r + 1/2) / b, as `xi_from_fraction`.
pub fn xi_from_fraction(r: u32, b: u32) -> f32 {
    let q = ((2 * r as u64 + 1) << 22) / b as u64;
    (((q as u32) << 1) | 1) as f32 * XI_SCALE
}

/// The canonical number of sample `index` in dimension `dim`.
pub fn rng_xi(index: u64, dim: u32, seed: u32) -> f32 {
    xi_from_bits(hash_u32(split_index(index), dim, seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xi_is_never_zero_nor_one() {
        assert_eq!(xi_from_bits(u32::MAX), ONE_MINUS_EPSILON);
        assert_eq!(xi_from_bits(0), XI_MIN);
        assert_eq!(1.0 - ONE_MINUS_EPSILON, XI_MIN);
    }

    /// Over every top-23-bit pattern the canonical numbers are symmetric about 1/2, so their
    /// mean is exactly 1/2 (a floor of the bits would give 1/2 - 2^-25).
    #[test]
    fn canonical_numbers_are_symmetric_with_mean_one_half() {
        let mut sum = 0.0f64;
        for k in 0u32..1 << 23 {
            let xi = xi_from_bits(k << 9);
            assert_eq!(1.0 - xi, xi_from_bits(((1 << 23) - 1 - k) << 9), "k = {k}");
            sum += xi as f64;
        }
        assert_eq!(sum / (1u64 << 23) as f64, 0.5);
    }

    #[test]
    fn high_index_word_changes_the_stream() {
        let low = rng_xi(5, 0, 1);
        let high = rng_xi(5 + (1 << 32), 0, 1);
        assert_ne!(low, high);
    }

    /// (r + 1/2) / b lands in the 2^-23 cell whose midpoint is returned.
    #[test]
    fn xi_from_fraction_is_the_midpoint_of_its_cell() {
        for (r, b) in [(0u32, 3u32), (1, 3), (2, 3), (123_456, 129_140_163), (47_045_880, 47_045_881)] {
            let exact = (r as f64 + 0.5) / b as f64;
            let xi = xi_from_fraction(r, b) as f64;
            assert!((xi - exact).abs() <= 2f64.powi(-24), "({r} + 1/2) / {b}: {xi} vs {exact}");
        }
    }
}
