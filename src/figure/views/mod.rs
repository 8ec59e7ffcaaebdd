//! The views a scene can ask for (`scene::View` names them), a file each behind one trait:
//! what a view asks the GPU for as a session starts, whether it draws the histogram the
//! session bins on the GPU, and the panels it draws from the CPU's samples. Whether a view
//! fits a scene is checked as the scene is read (`View::fits`, a layer below).

mod dimensions;
mod estimator;
mod grid;
mod histogram;
mod histograms;
mod inverse;
mod moments;
mod points;
mod probability;
mod radiance;
mod rectangles;
mod segments;
mod stability;
mod trapezoids;
mod weights;

pub use stability::Ladders;

use super::FigureError;
use super::lecture::EstimatorRuns;
use super::model::Panel;
use crate::gpu::Gpu;
use crate::scene::{Scene, View};
use crate::stability::LadderReport;
use crate::typed::inverse::InverseCheck;
use std::sync::Arc;

/// One kind of view.
pub trait FigureView: Sync {
    /// GPU work done once as a session starts, whose result [`FigureView::draw`] reads.
    fn prepare(&self, _gpu: &Gpu, _scene: &Scene, _ladders: &mut Ladders) -> Result<Prepared, FigureError> {
        Ok(Prepared::Nothing)
    }

    /// Whether it draws the histogram of the warp's own samples, which a session bins on
    /// the GPU (every sample, not only the CPU's copy).
    fn bins_samples(&self, _scene: &Scene) -> bool {
        false
    }

    /// Its panels (or why it has none) from the CPU's samples and what it prepared.
    fn draw(&self, samples: &Samples<'_>, prepared: &Prepared, out: &mut Drawn);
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
        View::Rectangles => &rectangles::Rectangles,
        View::Trapezoids => &trapezoids::Trapezoids,
        View::Probability => &probability::Probability,
        View::Moments => &moments::Moments,
        View::Estimator => &estimator::Estimator,
        View::Segments => &segments::Segments,
    }
}

/// What a view computed on the GPU as its session started.
#[derive(Clone, Debug, Default)]
pub enum Prepared {
    #[default]
    Nothing,
    /// The stability view's ladder.
    Ladder(LadderReport),
    /// The dimensions view's chart: error against dimension at the scene's budget.
    Dimensions(Panel),
    /// The estimator view's F_N over many seeds.
    Estimator(EstimatorRuns),
    /// The inverse view's check of the scene's hand-derived inverse (or why it failed).
    Inverse(Result<Arc<InverseCheck>, String>),
}

/// What every view of a scene prepared, in the scene's order.
#[derive(Clone, Debug, Default)]
pub struct GpuInputs {
    pub prepared: Vec<(View, Prepared)>,
}

impl GpuInputs {
    /// Prepares every view of `scene` (ladders from `ladders` where measured before).
    pub fn prepare(gpu: &Gpu, scene: &Scene, ladders: &mut Ladders) -> Result<GpuInputs, FigureError> {
        let mut prepared = Vec::new();
        for view in &scene.views {
            prepared.push((*view, of(*view).prepare(gpu, scene, ladders)?));
        }
        Ok(GpuInputs { prepared })
    }

    /// What `view` prepared (nothing where it was not prepared).
    pub fn of(&self, view: View) -> &Prepared {
        self.prepared.iter().find(|(v, _)| *v == view).map_or(&Prepared::Nothing, |(_, p)| p)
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
}

/// What views drew: their panels, their warnings, and what they add to the caption.
#[derive(Default)]
pub struct Drawn {
    pub panels: Vec<Panel>,
    pub warnings: Vec<String>,
    pub caption_notes: Vec<String>,
}
