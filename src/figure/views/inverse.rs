//! A typed density's hand-derived inverse CDF checked against the numerical one, on the
//! GPU as the session starts.

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::gpu::GpuError;
use crate::scene::Scene;
use crate::typed::inverse::{Tabulated, check_inverse_cached};
use crate::warp::{Density, Warp};

pub(super) struct Inverse;

impl FigureView for Inverse {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("checking the inverse")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move {
            let (
                Some(inverse),
                Warp::Tabulated(crate::warp::Tabulated { density: Density::Typed(t), a, b, .. }),
            ) = (&scene.inverse, &scene.warp)
            else {
                return Ok(Prepared::Nothing);
            };
            let n = scene.n.clamp(1000, 1_000_000) as usize;
            Ok(Prepared::Inverse(match &t.tabulation {
                Some(table) => {
                    let pdf = Tabulated { f: &t.f, table, a: *a, b: *b };
                    check_inverse_cached(p.gpu, pdf, inverse, n, scene.seed).await.map_err(|e| e.to_string())
                }
                None => Err(GpuError::unrealised(&t.f).to_string()),
            }))
        })
    }

    fn draw(&self, s: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        let typed = matches!(
            s.scene.warp,
            Warp::Tabulated(crate::warp::Tabulated { density: Density::Typed(_), .. })
        );
        if s.scene.inverse.is_none() || !typed {
            out.warnings.push("the inverse view needs a typed warp with an inverse".into());
            return;
        }
        match prepared {
            Prepared::Inverse(Ok(check)) => {
                out.panels.extend(crate::figure::reports::inverse_check_figure(check).panels);
                if check.passed {
                    out.caption_notes.push("Your inverse is correct.".into());
                } else {
                    out.warnings.extend(check.findings.iter().map(|f| format!("inverse: {f}")));
                }
            }
            Prepared::Inverse(Err(e)) => out.warnings.push(format!("inverse: {e}")),
            _ => {}
        }
    }
}
