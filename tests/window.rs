//! A smoke test of the real window under Xvfb: it starts, draws frames, saves a screenshot
//! that is not blank, and quits cleanly. In CI (CI=true) a missing Xvfb fails the test.

use std::process::Command;

fn xvfb_run() -> Option<&'static str> {
    let found =
        Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success());
    if found {
        return Some("xvfb-run");
    }
    if std::env::var("CI").is_ok_and(|v| v == "true" || v == "1") {
        panic!("CI=true and xvfb-run is missing: install the xvfb package");
    }
    eprintln!("skipping the window smoke test: no xvfb-run");
    None
}

#[test]
fn the_window_draws_frames_and_quits_cleanly_under_xvfb() {
    let Some(xvfb) = xvfb_run() else { return };
    let shot = std::env::temp_dir().join(format!("warpscope-window-{}.png", std::process::id()));
    let out = Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_warpscope"))
        .args(["window", "grid-linear", "--frames", "20", "--screenshot"])
        .arg(&shot)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("xvfb-run runs");
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the window failed:\n{log}");
    assert!(log.contains("frames/s"), "{log}");
    let decoder =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).expect("a screenshot")));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let pixels = &buf[..info.buffer_size()];
    let mut colours = std::collections::HashSet::new();
    for p in pixels.chunks(4) {
        colours.insert([p[0], p[1], p[2]]);
    }
    assert!(colours.len() > 50, "the screenshot has {} colours: blank", colours.len());
    // The point cloud's blue, drawn by the wgpu callback, is on screen.
    let blue = pixels.chunks(4).filter(|p| p[2] > 120 && p[2] as i32 - p[0] as i32 > 60).count();
    assert!(blue > 1000, "{blue} point-coloured pixels");
}

/// The lecture under Xvfb at 1920 x 1080, stepped through every slide: each is saved as a
/// screenshot under target/slides (slide-01.png, ...; the folder made by the presentation)
/// once it has settled, none is blank, and the presentation quits by itself after the last.
#[test]
fn the_lecture_steps_through_every_slide_under_xvfb() {
    let Some(xvfb) = xvfb_run() else { return };
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("../slides");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 1920x1080x24"])
        .arg(env!("CARGO_BIN_EXE_warpscope"))
        .args(["present", "--screenshots"])
        .arg(&dir)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("xvfb-run runs");
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the presentation failed:\n{log}");
    let slides = warpscope::app::deck::Deck::builtin().unwrap().slides.len();
    for k in 1..=slides {
        let path = dir.join(format!("slide-{k:02}.png"));
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}\n{log}", path.display())),
        ));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1920, 1080), "slide {k} is not full screen");
        let colours: std::collections::HashSet<[u8; 3]> =
            buf[..info.buffer_size()].chunks(4).map(|p| [p[0], p[1], p[2]]).collect();
        assert!(colours.len() > 50, "slide {k} has {} colours: blank", colours.len());
    }
}

/// `present --frames N` times every slide of a deck in turn at the projected size and
/// prints one frame rate per slide, then quits.
#[test]
fn the_lecture_times_every_slide_in_turn_under_xvfb() {
    let Some(xvfb) = xvfb_run() else { return };
    let deck = std::env::temp_dir().join(format!("warpscope-timing-{}.toml", std::process::id()));
    std::fs::write(
        &deck,
        "title = \"timing\"\n[[slides]]\nscene = \"sqrt-2d\"\ntitle = \"a\"\ncaption = \"\"\n[[slides]]\nscene = \"exponential\"\ntitle = \"b\"\ncaption = \"\"\n",
    )
    .unwrap();
    let out = Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_warpscope"))
        .args(["present", "--frames", "6"])
        .arg(&deck)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("xvfb-run runs");
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the presentation failed:\n{log}");
    let rates: Vec<&str> = log.lines().filter(|l| l.contains("frames/s")).collect();
    assert_eq!(rates.len(), 2, "one frame rate per slide:\n{log}");
    assert!(rates[0].starts_with("slide 1 (sqrt-2d): 5 frames in"), "{}", rates[0]);
    assert!(rates[1].starts_with("slide 2 (exponential): 5 frames in"), "{}", rates[1]);
    assert!(rates.iter().all(|l| l.contains("1280x720 pixels")), "{log}");
}
