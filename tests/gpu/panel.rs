//! The panel and the deck, driven headless with egui_kittest: interactions change the
//! scene state, invalid values show their reason, presentation keys step the deck.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use warpscope::app::controls::{Controls, PanelActions, controls_ui};
use warpscope::app::deck::{Deck, DeckState};
use warpscope::scene::Scene;
use warpscope::warp::Exponential;
use warpscope::warp::Warp;

type PanelState = (Controls, Vec<PanelActions>);

/// The panel of a built-in scene, shown next to that scene realised (on the test GPU,
/// where there is one), as the window shows it.
fn panel(scene: &str) -> Harness<'static, PanelState> {
    let base = Scene::builtin(scene).unwrap();
    let controls = Controls::from_scene(&base, scene);
    let shown = crate::common::gpu().map(|gpu| base.realised(gpu).expect("the built-in scene realises"));
    // Tall enough for the longest panel (a typed warp's code boxes).
    let mut harness = Harness::builder().with_size(egui::vec2(420.0, 1200.0)).build_ui_state(
        move |ui, state: &mut PanelState| {
            let actions = controls_ui(ui, &mut state.0, shown.as_ref());
            if actions != PanelActions::default() {
                state.1.push(actions);
            }
        },
        (controls, Vec::new()),
    );
    harness.run();
    harness
}

fn replace_text(harness: &mut Harness<'static, PanelState>, label: &str, text: &str) {
    let role = if harness.query_by_role_and_label(Role::TextInput, label).is_some() {
        Role::TextInput
    } else {
        Role::MultilineTextInput
    };
    harness.get_by_role_and_label(role, label).focus();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.get_by_role_and_label(role, label).type_text(text);
    harness.run();
}

#[test]
fn typing_an_invalid_value_shows_the_reason_and_keeps_the_scene() {
    let mut harness = panel("exponential");
    replace_text(&mut harness, "lambda", "-1");
    assert_eq!(harness.state().0.params[0].1, "-1");
    harness.get_by_label_contains("must be > 0");
    assert!(harness.state().0.warp().is_err());
    assert!(harness.state().1.iter().all(|a| !a.restart), "an invalid value must not restart sampling");

    replace_text(&mut harness, "lambda", "3");
    assert_eq!(harness.state().0.warp(), Ok(Warp::Exponential(Exponential { lambda: 3.0 })));
    assert!(harness.state().1.iter().any(|a| a.restart), "a valid value restarts sampling");
    assert!(harness.query_by_label_contains("invalid").is_none());
}

#[test]
fn reset_and_exports_are_asked_of_the_app() {
    let mut harness = panel("disk");
    harness.get_by_label("reset").click();
    harness.run();
    harness.get_by_label("export PNG").click();
    harness.run();
    harness.get_by_label("export .npy").click();
    harness.run();
    let actions = &harness.state().1;
    assert!(actions.iter().any(|a| a.load.as_deref() == Some("disk")));
    assert!(actions.iter().any(|a| a.export_png));
    assert!(actions.iter().any(|a| a.export_npy));
}

#[test]
fn views_that_cannot_draw_the_warp_are_disabled() {
    let mut harness = panel("cosine-hemisphere");
    // A 3D warp has no histogram or grid: clicking them changes nothing.
    harness.get_by_label("histogram").click();
    harness.get_by_label("grid").click();
    harness.run();
    let views = &harness.state().0.views;
    assert!(!views.iter().any(|v| v == "histogram" || v == "grid"), "{views:?}");
    // Points can be switched off.
    harness.get_by_label("points").click();
    harness.run();
    assert!(!harness.state().0.views.iter().any(|v| v == "points"));
}

/// N and the seed typed into their fields, and a sampler picked from its list, each ask
/// the app to restart, and the scene the panel then describes has them.
#[test]
fn changing_n_seed_or_sampler_restarts() {
    let mut harness = panel("exponential");
    let restarts = |h: &Harness<'static, PanelState>| h.state().1.iter().filter(|a| a.restart).count();
    let mut seen = restarts(&harness);
    for (field, value) in [("N", "777"), ("seed", "31")] {
        harness.get_by_label(field).focus();
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
        harness.get_by_label(field).type_text(value);
        harness.key_press(egui::Key::Enter);
        harness.run();
        assert!(restarts(&harness) > seen, "typing {value} into {field} asked for no restart");
        seen = restarts(&harness);
    }
    harness.get_by_label("sampler").click();
    harness.run();
    harness.get_by_label("sobol").click();
    harness.run();
    assert!(restarts(&harness) > seen, "picking sobol asked for no restart");
    let scene = harness.state().0.scene(&Scene::builtin("exponential").unwrap()).unwrap();
    assert_eq!((scene.n, scene.seed, scene.sampler), (777, 31, warpscope::sampling::Sampler::Sobol));
    assert_eq!(scene.warp, Warp::Exponential(Exponential { lambda: 5.0 }));
}

fn deck_harness(len: usize) -> Harness<'static, DeckState> {
    Harness::new_ui_state(
        |ui, state: &mut DeckState| {
            ui.input(|i| state.handle_keys(i));
            ui.label(format!("slide {}", state.index + 1));
        },
        DeckState::new(len),
    )
}

#[test]
fn presentation_keys_step_through_the_deck() {
    let mut h = deck_harness(12);
    let press = |h: &mut Harness<'static, DeckState>, key| {
        h.key_press(key);
        h.run();
        h.state().index
    };
    assert_eq!(press(&mut h, egui::Key::ArrowRight), 1);
    assert_eq!(press(&mut h, egui::Key::Space), 2);
    assert_eq!(press(&mut h, egui::Key::PageDown), 3);
    assert_eq!(press(&mut h, egui::Key::PageUp), 2);
    assert_eq!(press(&mut h, egui::Key::ArrowLeft), 1);
    assert_eq!(press(&mut h, egui::Key::End), 11);
    assert_eq!(press(&mut h, egui::Key::ArrowRight), 11, "the last slide stays");
    assert_eq!(press(&mut h, egui::Key::Home), 0);
    assert_eq!(press(&mut h, egui::Key::ArrowLeft), 0, "the first slide stays");
    // Digits then Enter go to a slide, as presentation viewers do; a digit alone does not.
    assert_eq!(press(&mut h, egui::Key::Num5), 0);
    assert_eq!(press(&mut h, egui::Key::Enter), 4);
    press(&mut h, egui::Key::Num1);
    assert_eq!(press(&mut h, egui::Key::Num0), 4);
    assert_eq!(h.state().typed, "10");
    assert_eq!(press(&mut h, egui::Key::Enter), 9);
    h.get_by_label("slide 10");
    // Backspace takes back a digit before it goes back a slide; a number past the deck stays.
    press(&mut h, egui::Key::Num9);
    assert_eq!(press(&mut h, egui::Key::Backspace), 9);
    assert_eq!(h.state().typed, "");
    press(&mut h, egui::Key::Num9);
    press(&mut h, egui::Key::Num9);
    assert_eq!(press(&mut h, egui::Key::Enter), 9);
    press(&mut h, egui::Key::B);
    assert!(h.state().blank);
    press(&mut h, egui::Key::B);
    assert!(!h.state().blank);
    assert!(h.state().panel_hidden, "lecture mode starts without the panel");
    press(&mut h, egui::Key::H);
    assert!(!h.state().panel_hidden);
    press(&mut h, egui::Key::F1);
    assert!(h.state().help);
    press(&mut h, egui::Key::P);
    assert!(h.state().paused);
    press(&mut h, egui::Key::Plus);
    assert_eq!(h.state().speed, 2.0);
    // A deck of 9 lecture slides and a 3-slide appendix: End is the lecture's last, the
    // right arrow goes on into the appendix, A jumps there and back.
    let mut h = deck_harness(12);
    h.state_mut().appendix = 9;
    assert_eq!(press(&mut h, egui::Key::End), 8);
    assert_eq!(press(&mut h, egui::Key::ArrowRight), 9);
    assert_eq!(press(&mut h, egui::Key::A), 8);
    assert_eq!(press(&mut h, egui::Key::Home), 0);
    assert_eq!(press(&mut h, egui::Key::A), 9);
    assert_eq!(press(&mut h, egui::Key::A), 8);
    let mut h = deck_harness(12);
    assert_eq!(press(&mut h, egui::Key::A), 0, "no appendix: A stays");
}

/// Esc closes the help first, then asks; a second Esc (or Q) quits; any other key between
/// the two Escs takes the question back.
#[test]
fn quitting_takes_a_second_esc() {
    let mut h = Harness::new_ui_state(
        |ui, state: &mut (DeckState, bool)| {
            let keys = ui.input(|i| state.0.handle_keys(i));
            state.1 |= keys.quit;
        },
        (DeckState::new(5), false),
    );
    let press = |h: &mut Harness<'static, (DeckState, bool)>, key| {
        h.key_press(key);
        h.run();
    };
    press(&mut h, egui::Key::F1);
    press(&mut h, egui::Key::Escape);
    assert!(!h.state().0.help && !h.state().1, "the first Esc closes the help");
    press(&mut h, egui::Key::Escape);
    assert!(h.state().0.quit_armed && !h.state().1, "the next asks");
    press(&mut h, egui::Key::ArrowRight);
    assert!(!h.state().0.quit_armed, "another key takes the question back");
    press(&mut h, egui::Key::Escape);
    press(&mut h, egui::Key::Escape);
    assert!(h.state().1, "two Escs quit");
    let mut q = Harness::new_ui_state(
        |ui, state: &mut (DeckState, bool)| {
            let keys = ui.input(|i| state.0.handle_keys(i));
            state.1 |= keys.quit;
        },
        (DeckState::new(5), false),
    );
    q.key_press(egui::Key::Q);
    q.run();
    assert!(q.state().1, "Q quits");
}

#[test]
fn the_lecture_deck_follows_the_lecture_and_every_scene_loads() {
    if crate::common::gpu().is_none() {
        return;
    }
    let deck = Deck::builtin().unwrap();
    let scenes: Vec<&str> = deck.slides.iter().map(|s| s.scene.as_str()).collect();
    // Each of the lecture's slides with the slide of the lecture it shows
    // (../shared/seed: its slides 52-58 motivate Monte Carlo before uniform Monte Carlo at
    // 59; the inversion method at 28, completed at 41 after the [2,4] failure at 38).
    let lecture = [
        ("cosine-hemisphere", 2),
        ("noisy-image", 2),
        ("area", 12),
        ("quarter-circle-area", 14),
        ("fair-die", 17),
        ("canonical-uniform", 18),
        ("range-probability", 20),
        ("density-above-one", 24),
        ("dice", 25),
        ("inversion", 28),
        ("exponential", 29),
        ("asin-2d", 35),
        ("sqrt-2d", 36),
        ("range-unnormalized", 38),
        ("range-normalized", 40),
        ("grid-linear", 44),
        ("moments", 49),
        ("hard-shadow", 52),
        ("curse", 55),
        ("aliasing", 58),
        ("quarter-circle", 59),
        ("mistake", 60),
        ("importance-1d", 60),
        ("constant-weights", 61),
        ("segments", 62),
        ("estimator", 64),
        ("typed-integrand", 66),
        ("importance-sky", 68),
        ("importance", 69),
        ("pseudo-code", 71),
    ];
    let shown: Vec<&str> = scenes[..deck.lecture].to_vec();
    let expected: Vec<&str> = lecture.iter().map(|(s, _)| *s).collect();
    assert_eq!(shown, expected, "the deck's lecture is not the lecture's order");
    assert!(lecture.windows(2).all(|w| w[0].1 <= w[1].1));
    // What the lecture does not have comes after it.
    assert_eq!(scenes[deck.lecture..], ["stability", "residuals", "intervals", "derive-inverse"]);
    assert_eq!((deck.place(0), deck.place(deck.lecture)), ("1/30".to_string(), "appendix 1/4".to_string()));
    assert!(deck.slides.iter().all(|s| !s.title.is_empty() && !s.caption.is_empty()));
    let err = Deck::parse("bad.toml", "title = \"x\"\n").unwrap_err().to_string();
    assert!(err.starts_with("bad.toml:1:1:"), "{err}");
    let err = Deck::parse(
        "d.toml",
        "title = \"x\"\n[[slides]]\nscene = \"nope\"\ntitle = \"t\"\ncaption = \"c\"\n",
    )
    .unwrap_err()
    .to_string();
    assert!(err.starts_with("d.toml:2:1: slide 1: no built-in scene 'nope'"), "{err}");
}

#[test]
fn typed_snippets_are_edited_checked_and_saved() {
    // The panel shows c of the scene on screen, tabulated on the GPU.
    if crate::common::gpu().is_none() {
        return;
    }
    let mut harness = panel("derive-inverse");
    assert!(harness.state().0.inverse.contains("sqrt(3.0 * u + 1.0)"));
    harness.get_by_label_contains("c = integral of f over the range = 12.0000");

    replace_text(&mut harness, "f", "fn f(x: f32) -> f32 { return 2.0 * y; }");
    harness.get_by_label_contains("line 1, column 36");
    assert!(harness.state().0.warp().is_err());
    assert!(harness.state().1.iter().all(|a| !a.restart), "a bad snippet must not restart sampling");

    replace_text(&mut harness, "f", "fn f(x: f32) -> f32 { return x; }");
    assert!(harness.state().0.warp().is_ok());
    assert!(harness.state().1.iter().any(|a| a.restart));

    replace_text(&mut harness, "inverse (optional)", "fn inv(u: f32) -> f32 { return sqrt(u) }");
    harness.get_by_label_contains("expected `;`");
    replace_text(&mut harness, "inverse (optional)", "fn inv(u: f32) -> f32 { return sqrt(u); }");
    assert!(harness.query_by_label_contains("invalid").is_none());
    let base = Scene::builtin("derive-inverse").unwrap();
    let scene = harness.state().0.scene(&base).unwrap();
    assert_eq!(scene.inverse.as_deref(), Some("fn inv(u: f32) -> f32 { return sqrt(u); }"));

    replace_text(&mut harness, "save as", "mine.toml");
    harness.get_by_label("save scene").click();
    harness.run();
    assert!(harness.state().1.iter().any(|a| a.save.as_deref() == Some("mine.toml")));
    // What the app writes reads back with both snippets.
    let again = Scene::parse("mine.toml", &scene.to_toml()).unwrap();
    assert_eq!(again.inverse, scene.inverse);
    assert_eq!(again.warp, scene.warp);
}

#[test]
fn the_integration_section_edits_integrand_and_methods() {
    use warpscope::app::integration_panel::IntegrationControls;
    // Every built-in integration scene reads back through the panel's fields unchanged.
    for (name, _) in warpscope::scene::BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap();
        if let Some(spec) = &scene.integration {
            let again = IntegrationControls::from_spec(spec).spec().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(again.methods, spec.methods, "{name}");
        }
    }

    let mut harness = panel("importance-1d");
    let methods = |h: &Harness<'static, PanelState>| h.state().0.integration.as_ref().unwrap().methods.len();
    assert_eq!(methods(&harness), 3);
    harness.get_by_label("add method").click();
    harness.run();
    assert_eq!(methods(&harness), 4);
    assert!(harness.state().1.iter().any(|a| a.restart), "a new method restarts the integration");

    // A bad pdf names the method and the reason, and does not restart.
    let restarts = harness.state().1.iter().filter(|a| a.restart).count();
    let field = harness.query_all_by_role_and_label(Role::TextInput, "pdf").next().unwrap();
    field.focus();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness
        .query_all_by_role_and_label(Role::TextInput, "pdf")
        .next()
        .unwrap()
        .type_text("{ distribution = \"linear\", a = -1.0 }");
    harness.run();
    harness.get_by_label_contains("method 2: linear: parameter 'a' must be >= 0");
    assert_eq!(harness.state().1.iter().filter(|a| a.restart).count(), restarts);
    let base = Scene::builtin("importance-1d").unwrap();
    assert!(harness.state().0.scene(&base).is_err());

    harness.query_all_by_label("remove").next().unwrap().click();
    harness.run();
    assert_eq!(methods(&harness), 3);
}

/// The window on `scene` (a built-in name or a file), exporting into `dir`, sampled and
/// integrated to the end.
fn window(scene: &str, dir: &std::path::Path) -> Harness<'static, warpscope::app::WarpscopeApp> {
    use warpscope::app::{Options, WarpscopeApp};
    let options = Options {
        scene: scene.into(),
        deck: None,
        first_slide: 0,
        scale: 1.0,
        footer: false,
        frames: None,
        time_one_slide: false,
        n: None,
        screenshot: None,
        export_dir: Some(dir.to_path_buf()),
        screenshot_dir: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .with_pixels_per_point(0.5)
        .wgpu()
        .build_eframe(|cc| WarpscopeApp::new(cc, options).expect("the app starts"));
    settle_window(&mut h);
    h
}

fn settle_window(h: &mut Harness<'static, warpscope::app::WarpscopeApp>) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    // A key pressed before is taken in by the first step.
    h.step();
    while h.state().is_busy() && std::time::Instant::now() < deadline {
        h.step();
    }
    h.step();
    assert!(!h.state().is_busy(), "the window did not settle: {}", h.state().status());
}

/// Clicks a panel button and lets the app act on it: what the status line then says.
fn click(h: &mut Harness<'static, warpscope::app::WarpscopeApp>, label: &str) -> String {
    h.get_by_label(label).click();
    h.step();
    h.step();
    h.state().status().to_string()
}

fn wrote(status: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(
        status.strip_prefix("wrote ").unwrap_or_else(|| panic!("no file written: {status}")),
    )
}

/// The window's exports are what the command line writes: its PNG has `render`'s bytes at
/// 1600 x 900, a second and third export are named -2 and -3 rather than overwriting, its
/// .npy holds what `sample --scene` writes (all the samples of many frames' batches),
/// and a saved scene reads back as the scene shown and renders identically. A directory
/// that cannot be written says so.
#[test]
fn window_exports_are_what_render_and_sample_write() {
    let Some(gpu) = crate::common::gpu() else { return };
    let dir = crate::common::temp("exports", "window");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // As many samples as the window draws (an odd count), sampled a batch a frame: the
    // export reads them all, in order.
    let n = warpscope::app::controls::MAX_WINDOW_SAMPLES - 3;
    assert!(warpscope::app::controls::default_rate(n) < n, "more than one batch");
    let _ = gpu;
    let scene_path = dir.join("wide.toml");
    std::fs::write(
        &scene_path,
        format!("title = \"exports\"\nn = {n}\nseed = 5\nviews = [\"histogram\"]\n[warp]\ndistribution = \"exponential\"\nlambda = 2.0\n"),
    )
    .unwrap();
    let scene = scene_path.display().to_string();
    let mut h = window(&scene, &dir);
    assert_eq!(h.state().scene().unwrap().n, n);

    let png = wrote(&click(&mut h, "export PNG"));
    assert_eq!(png, dir.join("warpscope-wide-seed5.png"));
    let rendered = dir.join("render.png");
    let out = crate::common::warpscope(&[
        "render",
        &scene,
        "--out",
        rendered.to_str().unwrap(),
        "--width",
        "1600",
        "--height",
        "900",
    ]);
    assert!(out.status.success(), "{}", crate::common::text(&out));
    assert!(
        std::fs::read(&png).unwrap() == std::fs::read(&rendered).unwrap(),
        "the window's PNG is not render's"
    );
    assert_eq!(wrote(&click(&mut h, "export PNG")), dir.join("warpscope-wide-seed5-2.png"));
    assert_eq!(wrote(&click(&mut h, "export PNG")), dir.join("warpscope-wide-seed5-3.png"));
    assert_eq!(std::fs::read(&png).unwrap(), std::fs::read(dir.join("warpscope-wide-seed5-3.png")).unwrap());

    let npy = wrote(&click(&mut h, "export .npy"));
    let sampled = dir.join("sampled.npy");
    let out = crate::common::warpscope(&["sample", "--scene", &scene, "--out", sampled.to_str().unwrap()]);
    assert!(out.status.success(), "{}", crate::common::text(&out));
    let read = |p: &std::path::Path| -> (Vec<u64>, Vec<f32>) {
        let bytes = std::fs::read(p).unwrap();
        let npy = npyz::NpyFile::new(&bytes[..]).expect("a .npy");
        (npy.shape().to_vec(), npy.into_vec().unwrap())
    };
    let (window_shape, window_values) = read(&npy);
    let (sample_shape, sample_values) = read(&sampled);
    assert_eq!(window_shape, vec![n]);
    assert_eq!(window_shape, sample_shape);
    let first_difference =
        window_values.iter().zip(&sample_values).position(|(a, b)| a.to_bits() != b.to_bits());
    assert_eq!(first_difference, None, "the window's samples differ from sample's");

    // Saved, read back and rendered: the same scene and the same pixels.
    let saved_dir = dir.join("saved");
    std::fs::create_dir_all(&saved_dir).unwrap();
    let saved = saved_dir.join("wide.toml");
    h.get_by_label("save as").focus();
    h.get_by_label("save as").type_text(saved.to_str().unwrap());
    h.step();
    assert_eq!(wrote(&click(&mut h, "save scene")), saved);
    let reread = warpscope::scene::Scene::load(saved.to_str().unwrap()).expect("the saved scene loads");
    assert_eq!(reread.to_toml(), h.state().scene().unwrap().to_toml());
    let again = saved_dir.join("render.png");
    let out = crate::common::warpscope(&[
        "render",
        saved.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--width",
        "1600",
        "--height",
        "900",
    ]);
    assert!(out.status.success(), "{}", crate::common::text(&out));
    assert!(
        std::fs::read(&again).unwrap() == std::fs::read(&rendered).unwrap(),
        "the saved scene renders otherwise"
    );

    // An export directory that is a file: the status says the export failed, and why.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, "not a directory").unwrap();
    let mut h = window("exponential", &blocked);
    let status = click(&mut h, "export PNG");
    assert!(status.starts_with("export failed") && status.contains("blocked"), "{status}");
}

/// A device lost while a scene runs (destroyed here, as a driver reset or a browser that
/// reclaims its GPU takes it) is said in the window's status, which says how to start
/// again; the session stops and later frames run without touching the device.
#[test]
fn a_lost_device_is_said_and_the_window_stops_computing() {
    let Some(_) = crate::common::gpu() else { return };
    let dir = crate::common::temp("lost", "window");
    let mut h = window("exponential", &dir);
    assert!(h.state().figure().is_some() && h.state().status().is_empty(), "{}", h.state().status());
    // The harness's device is the window's own, not the tests' shared one.
    let device = h.state().gpu().device.clone();
    device.destroy();
    let _ = device.poll(wgpu::PollType::wait_indefinitely());
    for _ in 0..3 {
        h.step();
    }
    let status = h.state().status();
    assert!(status.starts_with("The GPU device was lost (destroyed"), "{status}");
    assert!(status.contains("start warpscope again"), "{status}");
    assert!(h.state().figure().is_none() && !h.state().is_busy());
}
