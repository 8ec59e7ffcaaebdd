//! The stability ladder of the warp's formula: each of its forms in f32 against f64 near
//! xi = 0 and near xi = 1, measured on the GPU as the session starts.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::FigureError;
use crate::gpu::Gpu;
use crate::scene::Scene;
use crate::stability::{LadderReport, ladder_for, measure_ladder};
use std::collections::HashMap;

/// Stability ladders measured so far, by warp: a ladder depends on the warp alone, so a
/// window measures each once however often its slide is shown.
pub type Ladders = HashMap<&'static str, LadderReport>;

pub(super) struct Stability;

impl FigureView for Stability {
    fn prepare(&self, gpu: &Gpu, scene: &Scene, ladders: &mut Ladders) -> Result<Prepared, FigureError> {
        let Some(ladder) = ladder_for(&scene.warp) else { return Ok(Prepared::Nothing) };
        if let Some(measured) = ladders.get(ladder.warp) {
            return Ok(Prepared::Ladder(measured.clone()));
        }
        let measured = measure_ladder(gpu, &ladder)?;
        ladders.insert(ladder.warp, measured.clone());
        Ok(Prepared::Ladder(measured))
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Ladder(report) => out.panels.extend(crate::figure::reports::ladder_panels(report)),
            _ => out.warnings.push("the stability view: the ladder has not been measured".into()),
        }
    }
}
