//! Sine and cosine to f32 accuracy on every backend: the CPU twin of shaders/lib/trig.wgsl,
//! operation for operation in f32. WGSL promises its built-in sin and cos only to 2^-11
//! absolute (on [-pi, pi]), so the warps and integrands call these instead.

pub const QUARTER_PI: f32 = std::f32::consts::FRAC_PI_4;
const HALF_PI: f32 = std::f32::consts::FRAC_PI_2;
const TWO_OVER_PI: f32 = std::f32::consts::FRAC_2_PI;
/// pi/2 as a sum: the first part has 8 significant bits, so k times it is exact.
const HALF_PI_HI: f32 = 1.570_312_5;
const HALF_PI_LO: f32 = 0.000_483_826_8;

/// Mirror of `sincos_octant`: (cos r, sin r) for |r| <= pi/4, by Cephes' sinf and cosf.
pub fn sincos_octant(r: f32) -> [f32; 2] {
    let z = r * r;
    let s = ((-0.000_195_152_96 * z + 0.008_332_161) * z - 0.166_666_55) * z * r + r;
    let c = ((2.443_315_7e-5 * z - 0.001_388_731_6) * z + 0.041_666_646) * z * z - 0.5 * z + 1.0;
    [c, s]
}

/// Mirror of `trig_quarter_turns`: (cos, sin) of r + k pi/2 from (cos r, sin r), exactly.
fn quarter_turns([c, s]: [f32; 2], k: i32) -> [f32; 2] {
    let once = if k & 1 == 1 { [-s, c] } else { [c, s] };
    if k & 2 == 2 { [-once[0], -once[1]] } else { once }
}

/// Mirror of `sincos_turns`: (cos 2 pi t, sin 2 pi t).
pub fn sincos_turns(t: f32) -> [f32; 2] {
    let quarters = 4.0 * t;
    let k = quarters.round_ties_even();
    quarter_turns(sincos_octant((quarters - k) * HALF_PI), k as i32)
}

/// Mirror of `sincos`: (cos x, sin x) for |x| up to about 10^4.
pub fn sincos(x: f32) -> [f32; 2] {
    let k = (x * TWO_OVER_PI).round_ties_even();
    let r = (x - k * HALF_PI_HI) - k * HALF_PI_LO;
    quarter_turns(sincos_octant(r), k as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest absolute error of (cos, sin) against f64 over `points`, and where.
    fn worst(points: impl Iterator<Item = (f32, f64)>, f: impl Fn(f32) -> [f32; 2]) -> (f64, f32) {
        points
            .map(|(x, angle)| {
                let [c, s] = f(x);
                let err = (c as f64 - angle.cos()).abs().max((s as f64 - angle.sin()).abs());
                (err, x)
            })
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// Every canonical t = k 2^-20 and the last 4096 floats below 1, 0.5 and 0.25 (where
    /// the quarter turns meet): within 1.5 f32 ulps of 1 of the true direction, and on
    /// the unit circle to 3e-7.
    #[test]
    fn turns_are_accurate_to_f32_everywhere_in_the_unit_interval() {
        let grid = (0..1u32 << 20).map(|k| k as f32 / (1u32 << 20) as f32);
        let below = [1.0f32, 0.5, 0.25, 0.125].into_iter().flat_map(|edge| {
            (1..4096u32)
                .flat_map(move |k| [f32::from_bits(edge.to_bits() - k), f32::from_bits(edge.to_bits() + k)])
        });
        let points: Vec<f32> = grid.chain(below).filter(|t| (0.0..1.0).contains(t)).collect();
        let (err, at) =
            worst(points.iter().map(|&t| (t, 2.0 * std::f64::consts::PI * t as f64)), sincos_turns);
        assert!(err < 1.5 * f32::EPSILON as f64, "sincos_turns errs by {err:e} at t = {at}");
        for &t in &points {
            let [c, s] = sincos_turns(t);
            assert!(
                ((c * c + s * s) as f64 - 1.0).abs() < 3e-7,
                "|(cos, sin)| - 1 at t = {t}: {}",
                c * c + s * s
            );
        }
    }

    /// Angles in [-2 pi, 2 pi] (k 2^-16) and the floats just below pi/2 (where cos is
    /// smallest), the range the integrands and the cosine warp's pdf use.
    #[test]
    fn angles_are_accurate_to_f32_on_two_turns() {
        let grid = (-(4 << 16)..=(4 << 16)).map(|k| k as f32 * std::f32::consts::PI / (2 << 16) as f32);
        let half_pi = std::f32::consts::FRAC_PI_2;
        let edge = (0..4096u32).map(|k| f32::from_bits(half_pi.to_bits() - k));
        let (err, at) = worst(grid.chain(edge).map(|x| (x, x as f64)), sincos);
        assert!(err < 1.5 * f32::EPSILON as f64, "sincos errs by {err:e} at x = {at}");
        // cos of the largest f32 below pi/2 is its distance to pi/2, 7.5e-8, to 1%.
        let below = f32::from_bits(half_pi.to_bits() - 1);
        let c = sincos(below)[0] as f64;
        let exact = std::f64::consts::FRAC_PI_2 - below as f64;
        assert!((c - exact).abs() < 0.01 * exact, "cos({below}) = {c:e}, not {exact:e}");
    }

    /// The octant's polynomials alone, against f64 on [-pi/4, pi/4]: relative error.
    #[test]
    fn the_octant_polynomials_are_accurate_relative_to_their_size() {
        for k in -(1 << 16)..=(1 << 16) {
            let r = k as f32 * QUARTER_PI / (1 << 16) as f32;
            let [c, s] = sincos_octant(r);
            let (ec, es) = ((r as f64).cos(), (r as f64).sin());
            assert!((c as f64 - ec).abs() <= 1.5 * f32::EPSILON as f64 * ec, "cos({r}) = {c}, not {ec}");
            assert!(
                (s as f64 - es).abs() <= 2.0 * f32::EPSILON as f64 * es.abs(),
                "sin({r}) = {s}, not {es}"
            );
        }
    }
}
