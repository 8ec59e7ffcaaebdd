//! The real window under Xvfb: it starts, draws frames, saves a screenshot that is not
//! blank, and quits cleanly; the lecture steps through every slide and times them. Without
//! xvfb-run these tests fail, unless WARPSCOPE_SKIP_WINDOW_TESTS=1 says to skip them: the
//! run then ends by saying which did not run. Each runs the binary in a process of its own.

use crate::common;

use std::ffi::OsStr;
use std::process::Command;
use std::time::Duration;

/// The variable that lets the window tests pass on a machine without Xvfb, on purpose.
const SKIP_WINDOW: &str = "WARPSCOPE_SKIP_WINDOW_TESTS";

/// xvfb-run, or None where it is missing and WARPSCOPE_SKIP_WINDOW_TESTS=1 (the test is then
/// noted as not run); a test fails where it is missing otherwise.
fn xvfb_run() -> Option<&'static str> {
    let found =
        Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success());
    if found {
        return Some("xvfb-run");
    }
    if common::opted_out(SKIP_WINDOW) {
        common::not_run(&format!("{SKIP_WINDOW}=1; no xvfb-run"), "open a window");
        return None;
    }
    panic!("xvfb-run is missing: install the xvfb package, or set {SKIP_WINDOW}=1 to skip the window tests");
}

/// `warpscope ARGS` under xvfb-run on a screen of `screen` (e.g. 1280x800), killed and
/// failed past `deadline`: whether it succeeded, and what it printed, stdout then stderr.
fn under_xvfb(xvfb: &str, screen: &str, args: &[&OsStr], deadline: Duration) -> (bool, String) {
    let mut command = Command::new(xvfb);
    command
        .args(["-a", "-s", &format!("-screen 0 {screen}x24")])
        .arg(env!("CARGO_BIN_EXE_warpscope"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir());
    let out = common::run_within(command, deadline);
    (out.status.success(), common::text(&out))
}

#[test]
fn the_window_draws_frames_and_quits_cleanly_under_xvfb() {
    let Some(xvfb) = xvfb_run() else { return };
    let shot = std::env::temp_dir().join(format!("warpscope-window-{}.png", std::process::id()));
    let args = ["window", "grid-linear", "--frames", "20", "--screenshot"].map(OsStr::new);
    let (ok, log) =
        under_xvfb(xvfb, "1280x800", &[&args[..], &[shot.as_os_str()]].concat(), Duration::from_secs(120));
    assert!(ok, "the window failed:\n{log}");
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
/// screenshot under slides/ in the target folder (slide-01.png, ...; made by the presentation)
/// once it has settled, none is blank, and the presentation quits by itself after the last.
#[test]
fn the_lecture_steps_through_every_slide_under_xvfb() {
    let Some(xvfb) = xvfb_run() else { return };
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("../slides");
    let _ = std::fs::remove_dir_all(&dir);
    // Every slide settles in seconds on llvmpipe: ten minutes is a hang.
    let args = [OsStr::new("present"), OsStr::new("--screenshots"), dir.as_os_str()];
    let (ok, log) = under_xvfb(xvfb, "1920x1080", &args, Duration::from_secs(600));
    assert!(ok, "the presentation failed:\n{log}");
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
    let args = [OsStr::new("present"), OsStr::new("--frames"), OsStr::new("6"), deck.as_os_str()];
    let (ok, log) = under_xvfb(xvfb, "1280x720", &args, Duration::from_secs(120));
    assert!(ok, "the presentation failed:\n{log}");
    let rates: Vec<&str> = log.lines().filter(|l| l.contains("frames/s")).collect();
    assert_eq!(rates.len(), 2, "one frame rate per slide:\n{log}");
    assert!(rates[0].starts_with("slide 1 (sqrt-2d): 5 frames in"), "{}", rates[0]);
    assert!(rates[1].starts_with("slide 2 (exponential): 5 frames in"), "{}", rates[1]);
    assert!(rates.iter().all(|l| l.contains("1280x720 pixels")), "{log}");
}

/// The pixels of a PNG file, as RGBA, and its size.
fn rgba_of(path: &std::path::Path) -> ((u32, u32), Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type.samples() {
        4 => buf,
        3 => buf.chunks(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect(),
        n => panic!("{}: {n} channels", path.display()),
    };
    ((info.width, info.height), rgba)
}

/// `present --handout`'s pages are the slides as the lecture projects them: each page of the
/// PDF, rasterised by poppler's pdftoppm (not by warpscope), is the slide `present
/// --screenshots` saves from the window at 1920 x 1080 under Xvfb (its own frame and settle),
/// within a pixel tolerance; and the two pages are not the same picture.
#[test]
fn the_handout_pages_are_the_slides_as_projected() {
    let Some(xvfb) = xvfb_run() else { return };
    let found =
        Command::new("sh").args(["-c", "command -v pdftoppm"]).output().is_ok_and(|o| o.status.success());
    if !found {
        if common::opted_out(SKIP_WINDOW) {
            common::not_run(&format!("{SKIP_WINDOW}=1; no pdftoppm"), "rasterise the handout");
            return;
        }
        panic!("pdftoppm is missing: install poppler-utils, or set {SKIP_WINDOW}=1 to skip the window tests");
    }
    let dir = common::temp("handout", "");
    let deck = dir.join("two.toml");
    std::fs::write(
        &deck,
        "title = \"two\"\n\
         [[slides]]\nscene = \"exponential\"\ntitle = \"a\"\ncaption = \"the first\"\n\
         [slides.aside]\ntitle = \"code\"\ntext = \"X = -ln(1 - xi) / lambda\"\n\
         [[slides]]\nscene = \"area\"\ntitle = \"b\"\ncaption = \"|error| {error:1}\"\n",
    )
    .unwrap();
    let shots = dir.join("shots");
    // The handout keeps the footer the projector hides: the window shows it too (--footer).
    let args = [
        OsStr::new("present"),
        deck.as_os_str(),
        OsStr::new("--footer"),
        OsStr::new("--screenshots"),
        shots.as_os_str(),
    ];
    let (ok, log) = under_xvfb(xvfb, "1920x1080", &args, Duration::from_secs(300));
    assert!(ok, "the presentation failed:\n{log}");
    let pdf = dir.join("two.pdf");
    let out = common::warpscope(&["present", deck.to_str().unwrap(), "--handout", pdf.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::text(&out));
    // Rasterised at the resolution that puts one of the page's image pixels on one pixel:
    // half a pixel under 1920 across its MediaBox's width in points, which poppler rounds to
    // 1920 and draws the image at without resampling (at 1920 exactly its rounding lands a
    // hair above 1:1, where it interpolates, and 1.7% of the pixels move).
    let bytes = std::fs::read(&pdf).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let media: Vec<f64> = text
        .split("/MediaBox [")
        .nth(1)
        .and_then(|rest| rest.split(']').next())
        .map(|b| b.split_whitespace().filter_map(|v| v.parse().ok()).collect())
        .unwrap_or_default();
    assert_eq!(media.len(), 4, "the page's MediaBox");
    let dpi = 72.0 * 1919.5 / (media[2] - media[0]);
    let mut pdftoppm = Command::new("pdftoppm");
    pdftoppm.args(["-png", "-r", &dpi.to_string()]).arg(&pdf).arg(dir.join("page"));
    let out = common::run_within(pdftoppm, Duration::from_secs(120));
    assert!(out.status.success(), "pdftoppm: {}", common::text(&out));
    let mut pages = Vec::new();
    for k in 1..=2 {
        let ((w, h), page) = rgba_of(&dir.join(format!("page-{k}.png")));
        let ((sw, sh), shot) = rgba_of(&shots.join(format!("slide-{k:02}.png")));
        assert_eq!(((w, h), (sw, sh)), ((1920, 1080), (1920, 1080)), "page {k} and its slide");
        // The window and the handout draw with one drawing code, each settling the scene
        // itself: an antialiased edge may blend a few levels apart, a glyph may sit a
        // subpixel off; a page that is not its slide differs in far more.
        let differing = page
            .chunks(4)
            .zip(shot.chunks(4))
            .filter(|(p, q)| p[..3].iter().zip(&q[..3]).any(|(a, b)| a.abs_diff(*b) > 48))
            .count();
        assert!(
            (differing as f64) < 0.005 * (w * h) as f64,
            "page {k}: {differing} of {} pixels differ from the projected slide ({} against {})",
            w * h,
            dir.join(format!("page-{k}.png")).display(),
            shots.join(format!("slide-{k:02}.png")).display()
        );
        pages.push(page);
    }
    assert!(pages[0] != pages[1], "the two pages are the same picture");
}
