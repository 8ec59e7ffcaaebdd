//! A typed integrand on [a, b]: checked by naga when declared, then scanned on a GPU
//! (finite everywhere, small enough for f32 sums) and integrated by Gauss-Legendre
//! quadrature on the same scan for a reference when the user states no exact value.

use super::pdf::{bin_masses, nodes};
use super::{Recent, TypedError, check_range, evaluate, first_bad_value};
use crate::gpu::Gpu;
use crate::snippet::{Role, Snippet};
use std::sync::Arc;

/// The largest |f| accepted: the integration kernel sums 1024 values f/p in f32.
pub const MAX_ABS_VALUE: f64 = 1e30;
/// Bins of the scan, 8 Gauss-Legendre nodes each.
pub const SCAN_BINS: u32 = 4096;

#[derive(Clone, Debug, PartialEq)]
pub struct TypedIntegrand {
    pub f: Snippet,
    pub a: f64,
    pub b: f64,
    /// The value the user states, if any.
    pub exact: Option<f64>,
    /// The GPU's scan of f, once taken ([`TypedIntegrand::scanned`]).
    pub scan: Option<Arc<Scan>>,
}

/// f at every node of the scan on the GPU, and its quadrature.
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    /// Gauss-Legendre (8 nodes in each of 4096 bins) of the GPU's f32 values.
    pub quadrature: f64,
    /// f at every node, ascending x, for drawing f and checking coverage.
    pub values: Vec<(f64, f64)>,
}

impl TypedIntegrand {
    /// Checks `source` with naga and the range and stated value, without running it.
    pub fn declare(source: &str, a: f64, b: f64, exact: Option<f64>) -> Result<TypedIntegrand, TypedError> {
        let f = Snippet::new(Role::Integrand, source)?;
        check_range(a, b, SCAN_BINS)?;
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
        Ok(TypedIntegrand { f, a, b, exact, scan: None })
    }

    /// Declared and scanned on `gpu`.
    pub fn new(
        gpu: &Gpu,
        source: &str,
        a: f64,
        b: f64,
        exact: Option<f64>,
    ) -> Result<TypedIntegrand, TypedError> {
        TypedIntegrand::declare(source, a, b, exact)?.scanned(gpu)
    }

    /// [`TypedIntegrand::scanned_async`], waiting for the GPU.
    pub fn scanned(&self, gpu: &Gpu) -> Result<TypedIntegrand, TypedError> {
        gpu.block_on(self.scanned_async(gpu))
    }

    /// This integrand with f scanned on `gpu` (remembering the last few scans, errors
    /// included): f must be finite at every node and |f| at most [`MAX_ABS_VALUE`].
    pub async fn scanned_async(&self, gpu: &Gpu) -> Result<TypedIntegrand, TypedError> {
        if self.scan.is_some() {
            return Ok(self.clone());
        }
        type Key = (String, u64, u64);
        static RECENT: Recent<Key, Result<Arc<Scan>, TypedError>> = Recent::new(8);
        let (f, a, b) = (&self.f, self.a, self.b);
        let key = (f.source.clone(), a.to_bits(), b.to_bits());
        let scan = RECENT.get_or_keep(key, async {
            let points = nodes(a, b, SCAN_BINS);
            let values = evaluate(gpu, f, &points).await?;
            first_bad_value("f", &points, &values, false)?;
            if let Some((x, e)) =
                points.iter().zip(&values).find(|(_, e)| (e.value as f64).abs() > MAX_ABS_VALUE)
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
            let masses = bin_masses(&values, (b - a) / SCAN_BINS as f64);
            // Halved where f jumps, as a density's tabulation is.
            let quadrature = super::pdf::refine(gpu, f, a, b, masses, false).await?.0.iter().sum();
            let values = points.iter().zip(&values).map(|(x, e)| (*x, e.value as f64)).collect();
            Ok(Arc::new(Scan { quadrature, values }))
        }, super::not_a_gpu_failure).await?;
        Ok(TypedIntegrand { scan: Some(scan), ..self.clone() })
    }

    /// The scan's quadrature of f (NaN before the scan).
    pub fn quadrature(&self) -> f64 {
        self.scan.as_ref().map_or(f64::NAN, |s| s.quadrature)
    }

    /// The reference the error is measured against: the stated value, else the quadrature.
    pub fn reference(&self) -> f64 {
        self.exact.unwrap_or_else(|| self.quadrature())
    }

    /// Where the reference comes from, and whether a stated value disagrees with quadrature.
    pub fn reference_note(&self) -> String {
        let quadrature = self.quadrature();
        match self.exact {
            None => format!("reference {:.9} by Gauss-Legendre quadrature of f on the GPU", quadrature),
            Some(e) => {
                let gap = (e - quadrature).abs();
                let scale = e.abs().max(quadrature.abs()).max(1e-300);
                if gap > 1e-4 * scale {
                    format!(
                        "stated exact value {e} differs from quadrature {:.9} by {:.3e}: is the stated value right?",
                        quadrature,
                        gap / scale
                    )
                } else {
                    format!("stated exact value {e} (quadrature agrees: {:.9})", quadrature)
                }
            }
        }
    }

    /// f at x, interpolated linearly between the scan's nodes (0 outside [a, b]).
    pub fn eval(&self, x: f64) -> f64 {
        if !(self.a..=self.b).contains(&x) {
            return 0.0;
        }
        let Some(scan) = &self.scan else { return 0.0 };
        let i = scan.values.partition_point(|(px, _)| *px < x);
        match (i.checked_sub(1).map(|j| scan.values[j]), scan.values.get(i)) {
            (Some((x0, y0)), Some(&(x1, y1))) => y0 + (y1 - y0) * (x - x0) / (x1 - x0),
            (None, Some(&(_, y))) | (Some((_, y)), None) => y,
            (None, None) => 0.0,
        }
    }
}
