//! The stability ladder of the warp's formula: each of its forms in f32 against f64 near
//! xi = 0 and near xi = 1, measured on the GPU as the session starts.

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::figure::FigureError;
use crate::scene::Scene;
use crate::stability::{LadderReport, ladder_for, measure_ladder_while};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Stability ladders measured so far, by warp: a ladder depends on the warp alone, so a
/// window measures each once however often its slide is shown (a clone shares them).
#[derive(Clone, Default)]
pub struct Ladders(Arc<Mutex<HashMap<&'static str, LadderReport>>>);

impl Ladders {
    fn get(&self, warp: &str) -> Option<LadderReport> {
        self.0.lock().ok()?.get(warp).cloned()
    }

    fn insert(&self, warp: &'static str, report: LadderReport) {
        if let Ok(mut ladders) = self.0.lock() {
            ladders.insert(warp, report);
        }
    }
}

pub(super) struct Stability;

impl FigureView for Stability {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("measuring the stability ladder")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move {
            let Some(ladder) = ladder_for(&scene.warp) else { return Ok(Prepared::Nothing) };
            if let Some(measured) = p.ladders.get(ladder.warp) {
                return Ok(Prepared::Ladder(measured));
            }
            let measured = measure_ladder_while(p.gpu, &ladder, &|| !p.is_stopped())
                .await?
                .ok_or(FigureError::Stopped)?;
            p.ladders.insert(ladder.warp, measured.clone());
            Ok(Prepared::Ladder(measured))
        })
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Ladder(report) => out.panels.extend(crate::figure::reports::ladder_panels(report)),
            Prepared::Pending => {}
            _ => out.warnings.push("the stability view: the ladder has not been measured".into()),
        }
    }
}
