//! Mirror of `shaders/rng.wgsl`: xi = hash(sample index, dimension, seed), bit for bit.

/// 2^-24: canonical numbers keep the top 24 bits of the hash.
pub const XI_SCALE: f32 = 1.0 / 16_777_216.0;
/// The largest f32 below one; every sampler clamps to it.
pub const ONE_MINUS_EPSILON: f32 = 0.999_999_94;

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

pub fn xi_from_bits(bits: u32) -> f32 {
    (bits >> 8) as f32 * XI_SCALE
}

/// The canonical number of sample `index` in dimension `dim`.
pub fn rng_xi(index: u64, dim: u32, seed: u32) -> f32 {
    xi_from_bits(hash_u32(split_index(index), dim, seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xi_is_never_one() {
        assert!(xi_from_bits(u32::MAX) < 1.0);
        assert_eq!(xi_from_bits(u32::MAX), ONE_MINUS_EPSILON);
        assert_eq!(xi_from_bits(0), 0.0);
    }

    #[test]
    fn high_index_word_changes_the_stream() {
        let low = rng_xi(5, 0, 1);
        let high = rng_xi(5 + (1 << 32), 0, 1);
        assert_ne!(low, high);
    }
}
