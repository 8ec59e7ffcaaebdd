//! The views a scene can ask for (`scene::View` names them), a file each behind one trait:
//! what a view asks the GPU for as a session starts, whether it draws the histogram the
//! session bins on the GPU, and the panels it draws from the CPU's samples. Whether a view
//! fits a scene is checked as the scene is read (`View::fits`, a layer below).

mod area;
mod dimensions;
mod estimator;
mod grid;
mod histogram;
mod histograms;
mod image;
mod intervals;
mod inverse;
mod moments;
mod points;
mod probability;
mod radiance;
mod residuals;
mod segments;
mod stability;
mod weights;

pub use image::{HALF, NoisyImage, SIDE, exact_irradiance, ground_point, noisy_image};
pub use intervals::{
    INTERVAL_N, INTERVAL_RUNS, IntervalRuns, MethodIntervals, interval_runs, intervals_chart,
};
pub use stability::Ladders;

use super::FigureError;
use super::lecture::EstimatorRuns;
use super::model::Panel;
use crate::gpu::Gpu;
use crate::scene::{Scene, View};
use crate::stability::LadderReport;
use crate::typed::inverse::InverseCheck;
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A view's GPU work as it goes on ([`FigureView::prepare`]).
pub type Preparing<'a> = Pin<Box<dyn Future<Output = Result<Prepared, FigureError>> + Send + 'a>>;

/// One kind of view.
pub trait FigureView: Sync {
    /// What its GPU work is, said while it runs (None: it has none).
    fn preparing(&self) -> Option<&'static str> {
        None
    }

    /// GPU work done once as a session starts, whose result [`FigureView::draw`] reads:
    /// a future that never waits (its reads are ready once the device has been polled), so
    /// a worker thread, a session's steps or a browser's event loop can drive it.
    fn prepare<'a>(&'a self, _scene: &'a Scene, _p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async { Ok(Prepared::Nothing) })
    }

    /// Whether it draws the histogram of the warp's own samples, which a session bins on
    /// the GPU (every sample, not only the CPU's copy).
    fn bins_samples(&self, _scene: &Scene) -> bool {
        false
    }

    /// Whether it draws the scene's samples (or what they add up to): a figure whose views
    /// draw none tests none (its footer and warnings say nothing of them).
    fn draws_samples(&self) -> bool {
        true
    }

    /// Its panels (or why it has none) from the CPU's samples and what it prepared.
    fn draw(&self, samples: &Samples<'_>, prepared: &Prepared, out: &mut Drawn);
}

/// Whether any of `scene`'s views draws its samples.
pub fn draw_samples(scene: &Scene) -> bool {
    scene.views.iter().any(|v| of(*v).draws_samples())
}

/// The view of kind `view`: the one registry of views.
pub fn of(view: View) -> &'static dyn FigureView {
    match view {
        View::Points => &points::Points,
        View::Histogram => &histogram::HistogramView,
        View::Histograms => &histograms::Histograms,
        View::Grid => &grid::Grid,
        View::Weights => &weights::Weights,
        View::Inverse => &inverse::Inverse,
        View::Stability => &stability::Stability,
        View::Radiance => &radiance::Radiance,
        View::Dimensions => &dimensions::Dimensions,
        View::Rectangles => &area::RECTANGLES,
        View::Trapezoids => &area::TRAPEZOIDS,
        View::Probability => &probability::Probability,
        View::Moments => &moments::Moments,
        View::Estimator => &estimator::Estimator,
        View::Segments => &segments::Segments,
        View::Image => &image::Image,
        View::Intervals => &intervals::Intervals,
        View::Residuals => &residuals::Residuals,
    }
}

/// What a view computed on the GPU as its session started.
#[derive(Clone, Debug, Default)]
pub enum Prepared {
    #[default]
    Nothing,
    /// On its way: the view draws nothing yet.
    Pending,
    /// The stability view's ladder.
    Ladder(LadderReport),
    /// The dimensions view's chart: error against dimension at the scene's budget.
    Dimensions(Panel),
    /// The estimator view's F_N over many seeds.
    Estimator(EstimatorRuns),
    /// The inverse view's check of the scene's hand-derived inverse (or why it failed).
    Inverse(Result<Arc<InverseCheck>, String>),
    /// The image view's noisy images and their error chart.
    Image(Arc<image::NoisyImage>),
    /// The intervals view's repeated experiments.
    Intervals(Arc<intervals::IntervalRuns>),
}

/// What every view of a scene prepared, in the scene's order.
#[derive(Clone, Debug, Default)]
pub struct GpuInputs {
    pub prepared: Vec<(View, Prepared)>,
}

impl GpuInputs {
    /// Prepares every view of `scene`: ready once the last view's GPU work is read back.
    pub async fn prepare(scene: &Scene, p: &Preparation<'_>) -> Result<GpuInputs, FigureError> {
        let mut prepared = Vec::new();
        for view in &scene.views {
            if p.is_stopped() {
                return Err(FigureError::Stopped);
            }
            prepared.push((*view, of(*view).prepare(scene, p).await?));
        }
        Ok(GpuInputs { prepared })
    }

    /// Every view of `scene` that prepares, pending.
    pub fn pending(scene: &Scene) -> GpuInputs {
        let pending = scene.views.iter().filter(|v| of(**v).preparing().is_some());
        GpuInputs { prepared: pending.map(|v| (*v, Prepared::Pending)).collect() }
    }

    /// What is being prepared, for the figure to say while it waits.
    pub fn waiting_for(&self) -> Vec<&'static str> {
        let pending = self.prepared.iter().filter(|(_, p)| matches!(p, Prepared::Pending));
        pending.filter_map(|(v, _)| of(*v).preparing()).collect()
    }

    /// What `view` prepared (nothing where it was not prepared).
    pub fn of(&self, view: View) -> &Prepared {
        self.prepared.iter().find(|(v, _)| *v == view).map_or(&Prepared::Nothing, |(_, p)| p)
    }
}

/// What the views' GPU work runs with: the device, the ladders measured so far, and
/// whether the session it is for was left (long work stops early, then).
pub struct Preparation<'a> {
    pub gpu: &'a Gpu,
    pub ladders: &'a Ladders,
    pub stop: &'a AtomicBool,
}

impl Preparation<'_> {
    pub fn is_stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// The samples a view draws from, on the CPU.
pub struct Samples<'a> {
    pub scene: &'a Scene,
    /// The warp's table (empty for warps without one).
    pub table: &'a [f32],
    /// The CPU's copy of the samples as the GPU wrote them: (x, y, z, pdf).
    pub samples: &'a [[f32; 4]],
    /// The canonical points behind them.
    pub xi: &'a [[f32; 3]],
    /// Their x.
    pub xs: &'a [f64],
    /// The statistical suite's report on them (its chi-square cells).
    pub report: &'a crate::stats::suite::Report,
}

/// What views drew: their panels, their warnings, and what they add to the caption.
#[derive(Default)]
pub struct Drawn {
    pub panels: Vec<Panel>,
    pub warnings: Vec<String>,
    pub caption_notes: Vec<String>,
}
