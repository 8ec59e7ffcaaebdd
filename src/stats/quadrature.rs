//! Charts of warp domains onto the unit square (the cells the chi-square test counts in)
//! and Gauss-Legendre integration of densities over those cells.

use crate::numeric::GAUSS_LEGENDRE_8;
use crate::warp::{Domain, Warp, warps};
use std::f64::consts::PI;

/// Sub-intervals per cell and axis, so kinks and table steps inside a cell integrate well.
const SUBDIVISIONS_1D: usize = 16;
const SUBDIVISIONS_2D: usize = 4;

/// Relative slack when deciding whether a sample lies inside its (closed) domain.
const DOMAIN_SLACK: f64 = 1e-6;

/// Chart coordinate in [0, 1] of x in a 1D domain, or None outside it.
fn to_unit_1d(domain: &Domain, x: f64) -> Option<f64> {
    match domain {
        Domain::Interval { lo, hi } => {
            let slack = DOMAIN_SLACK * (hi - lo).abs().max(1.0);
            (x >= lo - slack && x <= hi + slack).then(|| ((x - lo) / (hi - lo)).clamp(0.0, 1.0))
        }
        Domain::HalfLine { lo, scale } => (x >= lo - DOMAIN_SLACK * scale).then(|| {
            let t = ((x - lo) / scale).max(0.0);
            t / (1.0 + t)
        }),
        _ => None,
    }
}

/// Point of a 1D domain at chart coordinate u, with dx/du.
fn from_unit_1d(domain: &Domain, u: f64) -> (f64, f64) {
    match domain {
        Domain::Interval { lo, hi } => (lo + u * (hi - lo), hi - lo),
        Domain::HalfLine { lo, scale } => (lo + scale * u / (1.0 - u), scale / ((1.0 - u) * (1.0 - u))),
        _ => unreachable!("1D charts only"),
    }
}

/// Chart coordinates of a sample, or None when it lies outside the domain.
pub fn to_unit(domain: &Domain, p: [f64; 3]) -> Option<[f64; 2]> {
    let angle = |p: [f64; 3]| (p[1].atan2(p[0]) / (2.0 * PI)).rem_euclid(1.0);
    match domain {
        Domain::Interval { .. } | Domain::HalfLine { .. } => Some([to_unit_1d(domain, p[0])?, 0.0]),
        Domain::Discrete { .. } => None,
        Domain::Rect(x, y) => Some([to_unit_1d(x, p[0])?, to_unit_1d(y, p[1])?]),
        Domain::Disk => {
            let r2 = p[0] * p[0] + p[1] * p[1];
            (r2 <= 1.0 + DOMAIN_SLACK).then(|| [r2.min(1.0), angle(p)])
        }
        Domain::Sphere | Domain::Hemisphere => {
            let norm = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let on_sphere = (norm - 1.0).abs() <= 1e-5;
            let hemisphere = matches!(domain, Domain::Hemisphere);
            if !on_sphere || (hemisphere && p[2] < -1e-6) {
                return None;
            }
            let u = if hemisphere { 1.0 - p[2] } else { 0.5 * (1.0 - p[2]) };
            Some([u.clamp(0.0, 1.0), angle(p)])
        }
    }
}

/// Point of the domain at chart coordinates (u, v), with the area element (Jacobian).
pub fn from_unit(domain: &Domain, u: f64, v: f64) -> ([f64; 3], f64) {
    let around = |z: f64, jacobian: f64| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * PI * v;
        ([r * phi.cos(), r * phi.sin(), z], jacobian)
    };
    match domain {
        Domain::Interval { .. } | Domain::HalfLine { .. } => {
            let (x, j) = from_unit_1d(domain, u);
            ([x, 0.0, 0.0], j)
        }
        Domain::Rect(dx, dy) => {
            let (x, jx) = from_unit_1d(dx, u);
            let (y, jy) = from_unit_1d(dy, v);
            ([x, y, 0.0], jx * jy)
        }
        // dA = r dr dphi = (1/2) d(r^2) dphi = pi du dv
        Domain::Disk => {
            let r = u.sqrt();
            let phi = 2.0 * PI * v;
            ([r * phi.cos(), r * phi.sin(), 0.0], PI)
        }
        // dA = dz dphi
        Domain::Sphere => around(1.0 - 2.0 * u, 4.0 * PI),
        Domain::Hemisphere => around(1.0 - u, 2.0 * PI),
        Domain::Discrete { .. } => unreachable!("discrete domains have no chart"),
    }
}

/// Whether the domain is charted in one or two coordinates.
pub fn chart_dims(domain: &Domain) -> usize {
    match domain {
        Domain::Interval { .. } | Domain::HalfLine { .. } | Domain::Discrete { .. } => 1,
        _ => 2,
    }
}

/// Integrals of `f` over an nx by ny grid of chart cells (ny = 1 for 1D), row-major in v.
pub fn integrate_cells(domain: &Domain, nx: usize, ny: usize, f: impl Fn([f64; 3]) -> f64) -> Vec<f64> {
    let two_d = chart_dims(domain) == 2;
    let (sub_x, sub_y) = if two_d { (SUBDIVISIONS_2D, SUBDIVISIONS_2D) } else { (SUBDIVISIONS_1D, 1) };
    let ny = if two_d { ny } else { 1 };
    let mut cells = vec![0.0; nx * ny];
    let (hu, hv) = (1.0 / (nx * sub_x) as f64, 1.0 / (ny * sub_y) as f64);
    for (j, row) in cells.chunks_mut(nx).enumerate() {
        for (i, cell) in row.iter_mut().enumerate() {
            let mut sum = 0.0;
            for si in 0..sub_x {
                let u0 = (i * sub_x + si) as f64 * hu;
                for sj in 0..sub_y {
                    let v0 = (j * sub_y + sj) as f64 * hv;
                    for (nu, wu) in GAUSS_LEGENDRE_8 {
                        let u = u0 + 0.5 * hu * (1.0 + nu);
                        if two_d {
                            for (nv, wv) in GAUSS_LEGENDRE_8 {
                                let v = v0 + 0.5 * hv * (1.0 + nv);
                                let (p, jac) = from_unit(domain, u, v);
                                sum += 0.25 * hu * hv * wu * wv * f(p) * jac;
                            }
                        } else {
                            let (p, jac) = from_unit(domain, u, 0.5);
                            sum += 0.5 * hu * wu * f(p) * jac;
                        }
                    }
                }
            }
            *cell = sum;
        }
    }
    cells
}

/// Numerically checks that the density integrates to 1 over the domain (the unnormalised
/// linear pdf on [2, 4] integrates to 12); returns the integral.
pub fn total_mass(warp: &Warp, table: &[f32]) -> f64 {
    match warp.domain() {
        Domain::Discrete { first, count } => {
            (0..count).map(|k| warps::pdf(warp, table, [first + k as f64, 0.0, 0.0])).sum()
        }
        domain => integrate_cells(&domain, 1, 1, |p| warps::pdf(warp, table, p))[0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_cover_their_domains() {
        let volume = |d: &Domain| integrate_cells(d, 8, 8, |_| 1.0).iter().sum::<f64>();
        assert!((volume(&Domain::Interval { lo: 2.0, hi: 4.0 }) - 2.0).abs() < 1e-12);
        assert!((volume(&Domain::Disk) - PI).abs() < 1e-12);
        assert!((volume(&Domain::Sphere) - 4.0 * PI).abs() < 1e-12);
        assert!((volume(&Domain::Hemisphere) - 2.0 * PI).abs() < 1e-12);
        let exp =
            integrate_cells(&Domain::HalfLine { lo: 0.0, scale: 0.5 }, 64, 1, |p| 2.0 * (-2.0 * p[0]).exp());
        assert!((exp.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn to_unit_inverts_from_unit() {
        for domain in
            [Domain::Disk, Domain::Sphere, Domain::Hemisphere, Domain::HalfLine { lo: 1.0, scale: 3.0 }]
        {
            for (u, v) in [(0.1, 0.2), (0.5, 0.7), (0.9, 0.95)] {
                let (p, _) = from_unit(&domain, u, v);
                let back = to_unit(&domain, p).expect("inside");
                assert!((back[0] - u).abs() < 1e-9, "{domain:?}");
                if chart_dims(&domain) == 2 {
                    assert!((back[1] - v).abs() < 1e-9, "{domain:?}");
                }
            }
        }
    }
}
