//! Sessions: a window's session shows its first figure before its views' GPU work is
//! done, and once settled draws what `render`'s session draws.

use crate::common::gpu;
use warpscope::scene::Scene;
use warpscope::session::{Ladders, Pace, Session};

/// Steps a window's session (paced as a frame, never waiting) until it settles.
fn settle(gpu: &warpscope::gpu::Gpu, session: &mut Session) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while session.step(gpu, Pace::frame(1 << 14, 64.0)).expect("steps") {
        assert!(std::time::Instant::now() < deadline, "{}: did not settle", session.scene().name);
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
}

/// The scenes whose views prepare work on the GPU (the ladder, the dimensions chart, the
/// estimator's runs, the check of an inverse): a window's session starts without waiting
/// for it, says what it is waiting for, and settles on the figure `render` draws.
#[test]
fn a_windows_session_starts_before_its_views_gpu_work_and_settles_on_renders_figure() {
    let Some(gpu) = gpu() else { return };
    let ladders = Ladders::default();
    for (name, waiting) in [
        ("stability", "measuring the stability ladder"),
        ("curse", "running the dimensions chart"),
        ("estimator", "running the estimator's seeds"),
        ("derive-inverse", "checking the inverse"),
    ] {
        let scene = Scene::builtin(name).unwrap().realised(gpu).expect("realises");
        let mut session = Session::new(gpu, scene.clone(), &ladders, true).expect("starts");
        assert!(session.is_preparing(), "{name}: prepared before its first frame");
        let footer = &session.figure().footer;
        assert!(footer.starts_with(&format!("{waiting} on the GPU...")), "{name}: {footer}");
        settle(gpu, &mut session);
        let settled = Session::settled(gpu, scene).expect("settles");
        let (shown, rendered) = (session.figure(), settled.figure());
        assert_eq!(shown.footer, rendered.footer, "{name}");
        assert_eq!(shown.warnings, rendered.warnings, "{name}");
        // Integration charts are compared by the lecture tests (their batches differ).
        let panels = |f: &warpscope::figure::Figure| -> Vec<String> {
            f.panels
                .iter()
                .filter(|p| !matches!(p, warpscope::figure::Panel::Lines(l) if l.x_label == "N"))
                .map(|p| format!("{p:?}"))
                .collect()
        };
        assert_eq!(panels(shown), panels(rendered), "{name}");
    }
}
