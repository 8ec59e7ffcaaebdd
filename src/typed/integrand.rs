//! A typed integrand on [a, b]: checked by naga, scanned on the GPU (finite everywhere,
//! small enough for f32 sums), and integrated by Gauss-Legendre quadrature on the same scan
//! for a reference when the user states no exact value.

use super::pdf::{DEFAULT_BINS, bin_masses, nodes};
use super::{Recent, Role, Snippet, TypedError, check_range, evaluate, first_bad_value};
use std::sync::Arc;

/// The largest |f| accepted: the integration kernel sums 1024 values f/p in f32.
pub const MAX_ABS_VALUE: f64 = 1e30;

#[derive(Clone, Debug, PartialEq)]
pub struct TypedIntegrand {
    pub f: Snippet,
    pub a: f64,
    pub b: f64,
    /// The value the user states, if any.
    pub exact: Option<f64>,
    /// Gauss-Legendre (8 nodes in each of 4096 bins) of the GPU's f32 values.
    pub quadrature: f64,
    /// The scan: f at every node, ascending x, for drawing f and checking coverage.
    scan: Vec<(f64, f64)>,
}

impl TypedIntegrand {
    pub fn new(source: &str, a: f64, b: f64, exact: Option<f64>) -> Result<TypedIntegrand, TypedError> {
        let f = Snippet::new(Role::Integrand, source)?;
        check_range(a, b, DEFAULT_BINS)?;
        if let Some(e) = exact
            && !e.is_finite()
        {
            return Err(TypedError::Value {
                what: "the stated exact value".into(),
                x: f64::NAN,
                value: e,
                reason: "must be finite".into(),
            });
        }
        let points = nodes(a, b, DEFAULT_BINS);
        let values = evaluate(&f, &points)?;
        first_bad_value("f", &points, &values, false)?;
        if let Some((x, e)) = points.iter().zip(&values).find(|(_, e)| (e.value as f64).abs() > MAX_ABS_VALUE)
        {
            return Err(TypedError::Value {
                what: "f".into(),
                x: *x,
                value: e.value as f64,
                reason: format!(
                    "|f| above {MAX_ABS_VALUE:e} would overflow the kernel's f32 sums; rescale f and the result"
                ),
            });
        }
        let quadrature = bin_masses(&values, (b - a) / DEFAULT_BINS as f64).iter().sum();
        let scan = points.iter().zip(&values).map(|(x, e)| (*x, e.value as f64)).collect();
        Ok(TypedIntegrand { f, a, b, exact, quadrature, scan })
    }

    /// [`TypedIntegrand::new`], remembering the last few results (errors included).
    pub fn cached(
        source: &str,
        a: f64,
        b: f64,
        exact: Option<f64>,
    ) -> Result<Arc<TypedIntegrand>, TypedError> {
        type Key = (String, u64, u64, Option<u64>);
        static RECENT: Recent<Key, Result<Arc<TypedIntegrand>, TypedError>> = Recent::new(8);
        let key = (source.to_string(), a.to_bits(), b.to_bits(), exact.map(f64::to_bits));
        RECENT.get_or(key, || TypedIntegrand::new(source, a, b, exact).map(Arc::new))
    }

    /// The reference the error is measured against: the stated value, else the quadrature.
    pub fn reference(&self) -> f64 {
        self.exact.unwrap_or(self.quadrature)
    }

    /// Where the reference comes from, and whether a stated value disagrees with quadrature.
    pub fn reference_note(&self) -> String {
        match self.exact {
            None => format!("reference {:.9} by Gauss-Legendre quadrature of f on the GPU", self.quadrature),
            Some(e) => {
                let gap = (e - self.quadrature).abs();
                let scale = e.abs().max(self.quadrature.abs()).max(1e-300);
                if gap > 1e-4 * scale {
                    format!(
                        "stated exact value {e} differs from quadrature {:.9} by {:.3e}: is the stated value right?",
                        self.quadrature,
                        gap / scale
                    )
                } else {
                    format!("stated exact value {e} (quadrature agrees: {:.9})", self.quadrature)
                }
            }
        }
    }

    /// f at x, interpolated linearly between the scan's nodes (0 outside [a, b]).
    pub fn eval(&self, x: f64) -> f64 {
        if !(self.a..=self.b).contains(&x) {
            return 0.0;
        }
        let i = self.scan.partition_point(|(px, _)| *px < x);
        match (i.checked_sub(1).map(|j| self.scan[j]), self.scan.get(i)) {
            (Some((x0, y0)), Some(&(x1, y1))) => y0 + (y1 - y0) * (x - x0) / (x1 - x0),
            (None, Some(&(_, y))) | (Some((_, y)), None) => y,
            (None, None) => 0.0,
        }
    }
}
