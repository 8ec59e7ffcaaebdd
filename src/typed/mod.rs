//! Functions a user types as WGSL, evaluated on the GPU (the only place user code runs):
//! a density to tabulate and sample, an integrand to scan, and a hand-derived inverse CDF
//! to check. Parsing checks a snippet with naga (`crate::snippet`); everything here runs
//! on the device its caller passes in (`Scene::realise`, the window's restart).

pub mod integrand;
pub mod inverse;
pub mod pdf;

pub use integrand::TypedIntegrand;

use crate::gpu::Gpu;
use crate::gpu::evaluate::{Evaluation, Evaluator};
use crate::snippet::{LOOP_GUARD_LIMIT, Snippet, SnippetError};
use std::sync::Mutex;
use thiserror::Error;

#[derive(Clone, Debug, Error)]
pub enum TypedError {
    #[error("{0}")]
    Snippet(#[from] SnippetError),
    #[error("typed functions run on the GPU: {0}")]
    Gpu(#[from] std::sync::Arc<crate::gpu::GpuError>),
    #[error("the range [{a:?}, {b:?}] is {reason}")]
    Range { a: f64, b: f64, reason: String },
    #[error("{what}({x:?}) = {value:?}: {reason}")]
    Value { what: String, x: f64, value: f64, reason: String },
    #[error(
        "{what} did not finish at x = {x:?}: its loops ran past {LOOP_GUARD_LIMIT} iterations \
         (does a loop never end?)"
    )]
    Looped { what: String, x: f64 },
    #[error("f is zero everywhere on [{a:?}, {b:?}]: there is nothing to normalise")]
    AllZero { a: f64, b: f64 },
    #[error("bins must be a whole number from 1 to {max}, got {got}")]
    Bins { got: f64, max: u32 },
}

impl From<crate::gpu::GpuError> for TypedError {
    fn from(e: crate::gpu::GpuError) -> TypedError {
        TypedError::Gpu(std::sync::Arc::new(e))
    }
}

/// Checks a range a user typed: finite, a < b, and wide enough that `bins` equal bins
/// have distinct f32 edges.
pub fn check_range(a: f64, b: f64, bins: u32) -> Result<(), TypedError> {
    let bad = |reason: &str| Err(TypedError::Range { a, b, reason: reason.into() });
    if !(a.is_finite() && b.is_finite()) {
        return bad("not finite");
    }
    if b <= a {
        return bad("empty: b must be greater than a");
    }
    // The GPU holds a and b, and computes b - a, in f32: each must be zero or normal there.
    for (what, x) in [("a", a), ("b", b), ("b - a", (b as f32 - a as f32) as f64)] {
        if let Err(reason) = crate::warp::gpu_representable(x) {
            return bad(&format!("not for f32: {what} {reason}"));
        }
    }
    // Vol(D) f(x) and its square are summed in f32: (b - a)^2 must leave room for f^2.
    if a.abs().max(b.abs()) > 1e15 {
        return bad("too large for f32 sums (|a|, |b| must stay below 1e15, so that (b - a)^2 f^2 fits f32)");
    }
    let width = (b - a) / bins as f64;
    let edge_ulp = f32::EPSILON as f64 * a.abs().max(b.abs()).max(f32::MIN_POSITIVE as f64);
    if width < 4.0 * edge_ulp {
        return bad(&format!("too narrow for {bins} bins at f32 precision"));
    }
    Ok(())
}

/// Evaluates `snippet` at `points` (f64, rounded to f32) on `gpu`, probing a few points
/// first so a loop that never ends is found quickly.
pub async fn evaluate(gpu: &Gpu, snippet: &Snippet, points: &[f64]) -> Result<Vec<Evaluation>, TypedError> {
    let evaluator = Evaluator::new(gpu, snippet)?;
    let inputs: Vec<f32> = points.iter().map(|&x| x as f32).collect();
    let step = (inputs.len() / 32).max(1);
    let probe: Vec<f32> = inputs.iter().step_by(step).copied().collect();
    if let Some(i) = evaluator.run(gpu, &probe).await?.iter().position(|e| e.looped) {
        // The first looping point after the last probe that finished.
        let from = i.saturating_sub(1) * step;
        let window = &inputs[from..=i * step];
        let first =
            evaluator.run(gpu, window).await?.iter().position(|e| e.looped).unwrap_or(window.len() - 1);
        return Err(TypedError::Looped { what: snippet.role.function().into(), x: window[first] as f64 });
    }
    Ok(evaluator.run(gpu, &inputs).await?)
}

/// The first evaluation that is not a finite value (>= 0 where `non_negative`), as an error.
pub fn first_bad_value(
    what: &str,
    points: &[f64],
    values: &[Evaluation],
    non_negative: bool,
) -> Result<(), TypedError> {
    for (x, e) in points.iter().zip(values) {
        let x = *x as f32 as f64;
        if e.looped {
            return Err(TypedError::Looped { what: what.into(), x });
        }
        let v = e.value as f64;
        let reason = if v.is_nan() {
            "not a number (a square root or log of a negative number, or 0/0?)"
        } else if v.is_infinite() {
            "infinite (a division by zero, or a value past f32's 3.4e38?)"
        } else if non_negative && v < 0.0 {
            "negative, and a density must be >= 0 everywhere on the range"
        } else {
            continue;
        };
        return Err(TypedError::Value { what: what.into(), x, value: v, reason: reason.into() });
    }
    Ok(())
}

/// The last few results of a costly function, by key, newest last: a panel re-validates
/// its fields every frame and figures are rebuilt as samples arrive, and neither should
/// evaluate the same snippet twice.
pub struct Recent<K, V> {
    entries: Mutex<Vec<(K, V)>>,
    capacity: usize,
}

/// Whether a result is worth remembering: everything but a GPU failure.
pub fn not_a_gpu_failure<T>(result: &Result<T, TypedError>) -> bool {
    !matches!(result, Err(TypedError::Gpu(_)))
}

impl<K: PartialEq, V: Clone> Recent<K, V> {
    pub const fn new(capacity: usize) -> Self {
        Recent { entries: Mutex::new(Vec::new()), capacity }
    }

    /// The remembered value for `key`, else `make`'s, remembered when `keep` says so (a
    /// GPU failure is not the snippet's fault and is tried again next time).
    pub async fn get_or_keep(&self, key: K, make: impl Future<Output = V>, keep: impl Fn(&V) -> bool) -> V {
        if let Some(hit) =
            self.entries.lock().ok().and_then(|e| e.iter().find(|(k, _)| *k == key).map(|(_, v)| v.clone()))
        {
            return hit;
        }
        let value = make.await;
        if keep(&value)
            && let Ok(mut entries) = self.entries.lock()
        {
            if entries.len() >= self.capacity {
                entries.remove(0);
            }
            entries.push((key, value.clone()));
        }
        value
    }
}
