//! Integrands with exact reference values, mirrored from `shaders/lib/integrands.wgsl`.

use crate::typed::TypedIntegrand;
use std::f64::consts::PI;
use std::sync::Arc;

/// Why a named integrand does not exist as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrandError {
    #[error("unknown integrand '{name}'; valid integrands: {valid}")]
    Unknown { name: String, valid: String },
    #[error("{0}: product-cos takes 1 to {MAX_DIM} dimensions")]
    Dimensions(u32),
    #[error("a dimension applies to product-cos, not {0}")]
    NotDimensioned(String),
}

/// Sun and sky of the hemisphere integrands (kept in sync with shaders/lib/integrands.wgsl).
pub const SUN_ZENITH: f64 = 0.6;
/// cos of the sun's angular radius, 0.25 rad.
pub const SUN_COS_HALF_ANGLE: f64 = 0.968_912_42;
pub const SUN_RADIANCE: f64 = 20.0;
pub const SKY_RADIANCE: f64 = 1.0;

#[derive(Clone, Debug, PartialEq)]
pub enum Integrand {
    Constant,
    QuarterCircle,
    Linear,
    Cubic,
    Polynomial,
    Cos,
    Step,
    HighFrequency,
    InverseSqrt,
    ProductCos {
        dim: u32,
    },
    ConstantSky,
    HemisphereSun,
    HemisphereShadow,
    /// f typed by the user as WGSL, on a range they choose.
    Typed(Arc<TypedIntegrand>),
}

/// Where an integrand lives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationDomain {
    Interval {
        a: f64,
        b: f64,
    },
    /// [0, 1]^dim
    Cube {
        dim: u32,
    },
    /// Directions with z >= 0, measured in solid angle.
    Hemisphere,
}

impl IntegrationDomain {
    pub fn volume(&self) -> f64 {
        match self {
            IntegrationDomain::Interval { a, b } => b - a,
            IntegrationDomain::Cube { .. } => 1.0,
            IntegrationDomain::Hemisphere => 2.0 * PI,
        }
    }
}

/// Solid-angle integral of cos(theta) over a spherical cap of half-angle `alpha` centred at
/// zenith angle `zenith`, for caps wholly above the horizon: pi sin^2(alpha) cos(zenith).
/// (The cap's projected solid angle; by symmetry the cosine averages to that of its centre.)
pub fn cap_projected_solid_angle(cos_alpha: f64, zenith: f64) -> f64 {
    PI * (1.0 - cos_alpha * cos_alpha) * zenith.cos()
}

pub const MAX_DIM: u32 = 8;

impl Integrand {
    pub const NAMED: [Integrand; 13] = [
        Integrand::QuarterCircle,
        Integrand::Constant,
        Integrand::Linear,
        Integrand::Cubic,
        Integrand::Polynomial,
        Integrand::Cos,
        Integrand::Step,
        Integrand::HighFrequency,
        Integrand::InverseSqrt,
        Integrand::ProductCos { dim: 2 },
        Integrand::ConstantSky,
        Integrand::HemisphereSun,
        Integrand::HemisphereShadow,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Integrand::Typed(_) => "typed",
            Integrand::Constant => "constant",
            Integrand::QuarterCircle => "quarter-circle",
            Integrand::Linear => "linear",
            Integrand::Cubic => "cubic",
            Integrand::Polynomial => "polynomial",
            Integrand::Cos => "cos",
            Integrand::Step => "step",
            Integrand::HighFrequency => "high-frequency",
            Integrand::InverseSqrt => "inverse-sqrt",
            Integrand::ProductCos { .. } => "product-cos",
            Integrand::ConstantSky => "constant-sky",
            Integrand::HemisphereSun => "hemisphere-sun",
            Integrand::HemisphereShadow => "hemisphere-shadow",
        }
    }

    /// Parses a name; `dim` applies to product-cos.
    pub fn from_name(name: &str, dim: Option<u32>) -> Result<Integrand, IntegrandError> {
        let found = Self::NAMED.into_iter().find(|i| i.name() == name).ok_or_else(|| {
            let valid: Vec<&str> = Self::NAMED.iter().map(|i| i.name()).collect();
            IntegrandError::Unknown { name: name.into(), valid: valid.join(", ") }
        })?;
        match (found, dim) {
            (Integrand::ProductCos { .. }, Some(d)) if (1..=MAX_DIM).contains(&d) => {
                Ok(Integrand::ProductCos { dim: d })
            }
            (Integrand::ProductCos { .. }, Some(d)) => Err(IntegrandError::Dimensions(d)),
            (_, Some(_)) => Err(IntegrandError::NotDimensioned(name.into())),
            (i, None) => Ok(i),
        }
    }

    pub fn formula(&self) -> String {
        match self {
            Integrand::Typed(t) => {
                format!("{} on [{}, {}]", crate::snippet::one_line(&t.f.source, 70), t.a, t.b)
            }
            Integrand::Constant => "1 on [0,1]".into(),
            Integrand::QuarterCircle => "sqrt(1 - x^2) on [0,1]".into(),
            Integrand::Linear => "x on [0,1]".into(),
            Integrand::Cubic => "x^3 on [0,1]".into(),
            Integrand::Polynomial => "1 + 2x + 3x^2 on [0,1]".into(),
            Integrand::Cos => "cos x on [0, pi/2]".into(),
            Integrand::Step => "1 for x < 1/2, 1/4 above, on [0,1]".into(),
            Integrand::HighFrequency => "sin^2(128 pi x) on [0,1]".into(),
            Integrand::InverseSqrt => "1/sqrt(x) on (0,1]: infinite variance under uniform sampling".into(),
            Integrand::ProductCos { dim } => format!("prod (pi/2) cos(pi x_i / 2) on [0,1]^{dim}"),
            Integrand::ConstantSky => "L = 1 times cos(theta) over the hemisphere".into(),
            Integrand::HemisphereSun => {
                "sky L = 1 plus a sun (L = 20, radius 0.25 rad, zenith 0.6) times cos(theta)".into()
            }
            Integrand::HemisphereShadow => "hemisphere-sun with every direction y > 0 blocked".into(),
        }
    }

    pub fn domain(&self) -> IntegrationDomain {
        match self {
            Integrand::Typed(t) => IntegrationDomain::Interval { a: t.a, b: t.b },
            Integrand::Cos => IntegrationDomain::Interval { a: 0.0, b: PI / 2.0 },
            Integrand::ProductCos { dim } => IntegrationDomain::Cube { dim: *dim },
            Integrand::ConstantSky | Integrand::HemisphereSun | Integrand::HemisphereShadow => {
                IntegrationDomain::Hemisphere
            }
            _ => IntegrationDomain::Interval { a: 0.0, b: 1.0 },
        }
    }

    /// The exact value of the integral (for a typed f: the stated value, else quadrature).
    pub fn reference(&self) -> f64 {
        let sun = (SUN_RADIANCE - SKY_RADIANCE) * cap_projected_solid_angle(SUN_COS_HALF_ANGLE, SUN_ZENITH);
        match self {
            Integrand::Typed(t) => t.reference(),
            Integrand::Constant => 1.0,
            // F(x) = (x sqrt(1 - x^2) + asin x) / 2, F(1) - F(0) = pi/4 (the lecture's slide 12).
            Integrand::QuarterCircle => PI / 4.0,
            Integrand::Linear => 0.5,
            Integrand::Cubic => 0.25,
            // x + x^2 + x^3 from 0 to 1.
            Integrand::Polynomial => 3.0,
            // sin(pi/2) - sin(0).
            Integrand::Cos => 1.0,
            Integrand::Step => 0.5 + 0.5 * 0.25,
            // sin^2 averages 1/2 over whole periods.
            Integrand::HighFrequency => 0.5,
            // 2 sqrt(x) from 0 to 1.
            Integrand::InverseSqrt => 2.0,
            // Each factor integrates to sin(pi/2) = 1.
            Integrand::ProductCos { .. } => 1.0,
            // The integral of cos(theta) over the hemisphere is pi.
            Integrand::ConstantSky => PI * SKY_RADIANCE,
            Integrand::HemisphereSun => PI * SKY_RADIANCE + sun,
            // The wall at y = 0 halves the sky and, through the sun's centre, the sun.
            Integrand::HemisphereShadow => 0.5 * (PI * SKY_RADIANCE + sun),
        }
    }

    /// This integrand ready to integrate on `gpu`: a typed f scanned there (its values
    /// checked and its quadrature taken); built-in integrands as they are.
    pub async fn realised(&self, gpu: &crate::gpu::Gpu) -> Result<Integrand, crate::typed::TypedError> {
        match self {
            Integrand::Typed(t) if t.scan.is_none() => {
                Ok(Integrand::Typed(Arc::new(t.scanned_async(gpu).await?)))
            }
            other => Ok(other.clone()),
        }
    }

    /// A typed f that still waits for its scan ([`Integrand::realised`]).
    pub fn unscanned(&self) -> Option<&crate::snippet::Snippet> {
        match self {
            Integrand::Typed(t) if t.scan.is_none() => Some(&t.f),
            _ => None,
        }
    }

    /// Whether f^2 is integrable (uniform sampling has finite variance).
    pub fn finite_variance(&self) -> bool {
        !matches!(self, Integrand::InverseSqrt)
    }

    /// WGSL function evaluating f: a scalar for intervals, a factor for cubes, a direction
    /// for the hemisphere.
    pub fn wgsl_fn(&self) -> &'static str {
        match self {
            Integrand::Typed(_) => "f_typed",
            Integrand::Constant => "f_constant",
            Integrand::QuarterCircle => "f_quarter_circle",
            Integrand::Linear => "f_linear",
            Integrand::Cubic => "f_cubic",
            Integrand::Polynomial => "f_polynomial",
            Integrand::Cos => "f_cos",
            Integrand::Step => "f_step",
            Integrand::HighFrequency => "f_high_frequency",
            Integrand::InverseSqrt => "f_inverse_sqrt",
            Integrand::ProductCos { .. } => "f_product_cos_factor",
            Integrand::ConstantSky => "f_constant_sky",
            Integrand::HemisphereSun => "f_hemisphere_sun",
            Integrand::HemisphereShadow => "f_hemisphere_shadow",
        }
    }

    /// WGSL a kernel needs beyond shaders/lib/integrands.wgsl: for a typed f, the user's
    /// snippet with its loop guard and `f_typed`, which is 0 outside [a, b] and NaN (counted
    /// as a non-finite weight) where the guard tripped.
    pub fn wgsl_definitions(&self) -> String {
        let Integrand::Typed(t) = self else { return String::new() };
        format!(
            "{}var<private> ws_nan_bits: u32 = 0x7fc00000u;\n\
             fn f_typed(x: f32) -> f32 {{\n    let r = user_fn(x);\n    \
             let value = select(r.x, bitcast<f32>(ws_nan_bits), r.y != 0.0);\n    \
             return select(0.0, value, x >= f32({:?}) && x <= f32({:?}));\n}}\n",
            t.f.wgsl("user_fn"),
            t.a,
            t.b
        )
    }

    /// Whether evaluating f runs loops (a typed integrand's own).
    pub fn has_loops(&self) -> bool {
        matches!(self, Integrand::Typed(t) if t.f.has_loops())
    }

    /// f at a point (f64 mirror of the shader; cubes take p[..dim], the hemisphere p[..3]).
    pub fn eval(&self, p: &[f64]) -> f64 {
        let x = p[0];
        let unit = (0.0..=1.0).contains(&x);
        let on = |v: f64| if unit { v } else { 0.0 };
        match self {
            Integrand::Typed(t) => t.eval(x),
            Integrand::Constant => on(1.0),
            Integrand::QuarterCircle => on(((1.0 - x) * (1.0 + x)).max(0.0).sqrt()),
            Integrand::Linear => on(x),
            Integrand::Cubic => on(x * x * x),
            Integrand::Polynomial => on(1.0 + x * (2.0 + 3.0 * x)),
            Integrand::Cos => {
                if (0.0..=PI / 2.0).contains(&x) {
                    x.cos().max(0.0)
                } else {
                    0.0
                }
            }
            Integrand::Step => on(if x < 0.5 { 1.0 } else { 0.25 }),
            Integrand::HighFrequency => on((2.0 * PI * (64.0 * x).fract()).sin().powi(2)),
            Integrand::InverseSqrt => on(1.0 / x.sqrt()),
            Integrand::ProductCos { dim } => p[..*dim as usize]
                .iter()
                .map(|&x| if (0.0..=1.0).contains(&x) { 0.5 * PI * (0.5 * PI * x).cos() } else { 0.0 })
                .product(),
            Integrand::ConstantSky | Integrand::HemisphereSun | Integrand::HemisphereShadow => {
                let w = [p[0], p[1], p[2]];
                let norm2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
                if w[2] < 0.0 || (norm2 - 1.0).abs() > 1e-4 {
                    return 0.0;
                }
                if *self == Integrand::ConstantSky {
                    return SKY_RADIANCE * w[2];
                }
                if *self == Integrand::HemisphereShadow && w[1] > 0.0 {
                    return 0.0;
                }
                let sun = [SUN_ZENITH.sin(), 0.0, SUN_ZENITH.cos()];
                let cos_to_sun = w[0] * sun[0] + w[2] * sun[2];
                let radiance = if cos_to_sun >= SUN_COS_HALF_ANGLE { SUN_RADIANCE } else { SKY_RADIANCE };
                radiance * w[2]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed forms agree with brute-force quadrature of the mirror.
    #[test]
    fn reference_values_match_quadrature() {
        let midpoint_1d = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
            let n = 200_000;
            let h = (b - a) / n as f64;
            (0..n).map(|i| f(a + (i as f64 + 0.5) * h)).sum::<f64>() * h
        };
        for i in Integrand::NAMED {
            if let IntegrationDomain::Interval { a, b } = i.domain() {
                let q = midpoint_1d(&|x| i.eval(&[x]), a, b);
                let tol = if i == Integrand::InverseSqrt { 5e-3 } else { 1e-6 };
                assert!((q - i.reference()).abs() < tol, "{}: {q} vs {}", i.name(), i.reference());
            }
        }
        // Hemisphere: midpoint rule in (cos theta, phi), dw = d(cos theta) dphi.
        for i in [Integrand::ConstantSky, Integrand::HemisphereSun, Integrand::HemisphereShadow] {
            let n = 2000;
            let mut sum = 0.0;
            for a in 0..n {
                let z = (a as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                for b in 0..n {
                    let phi = 2.0 * PI * (b as f64 + 0.5) / n as f64;
                    sum += i.eval(&[r * phi.cos(), r * phi.sin(), z]);
                }
            }
            let q = sum * 2.0 * PI / (n * n) as f64;
            assert!(
                (q - i.reference()).abs() < 2e-3 * i.reference(),
                "{}: {q} vs {}",
                i.name(),
                i.reference()
            );
        }
    }

    #[test]
    fn sun_constant_matches_its_angle() {
        assert!((SUN_COS_HALF_ANGLE - 0.25f64.cos()).abs() < 1e-8);
    }
}
