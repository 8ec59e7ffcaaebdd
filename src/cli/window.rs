//! `warpscope window` and `present`: the interactive window and the lecture deck (and, with no command, the default scene).

use super::parse_count;
use super::render::{RenderArgs, render};
use crate::scene::Scene;
use anyhow::bail;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct WindowArgs {
    /// Scene file (.toml) or built-in scene name.
    #[arg(default_value = "exponential")]
    scene: String,
    /// UI scale factor.
    #[arg(long, default_value_t = 1.0)]
    scale: f32,
    /// Quit after this many frames and print the frame rate (a timing mode; at least 2, as
    /// the first frame is not timed).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..))]
    frames: Option<u32>,
    /// Samples to draw (overrides the scene).
    #[arg(long = "samples", short = 'n', alias = "n", value_parser = parse_count)]
    n: Option<u64>,
    /// Save a screenshot of the window to this PNG (then quit, after --frames if given).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Where exports go when the panel names no file.
    #[arg(long, value_name = "DIR")]
    export_dir: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(super) struct PresentArgs {
    /// Deck file (.toml); the built-in lecture deck when omitted.
    deck: Option<String>,
    /// A window instead of full screen.
    #[arg(long)]
    windowed: bool,
    /// The slide to open at, counted from 1.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    slide: u32,
    /// Type scale for the projector: 1 sets captions 1/22 of the screen's height (48
    /// pixels on 1080) and nothing under 1/30 (36), at any resolution; 1.2 is a fifth larger.
    #[arg(long, default_value_t = 1.0)]
    scale: f32,
    /// Show the footer (chi-square, dof, seed) from the start; key I toggles it.
    #[arg(long)]
    footer: bool,
    /// Time this many frames on every slide in turn, printing each slide's frame rate,
    /// then quit (a timing mode; at least 2, as the first frame is not timed).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..))]
    frames: Option<u32>,
    /// Where exports go when the panel names no file.
    #[arg(long, value_name = "DIR")]
    export_dir: Option<PathBuf>,
    /// Step through every slide, save a screenshot of each once it has settled
    /// (DIR/slide-01.png, ...), then quit.
    #[arg(long, value_name = "DIR")]
    screenshots: Option<PathBuf>,
    /// Write every slide, settled, as a page of one PDF (1920 x 1080 pixels a page), then
    /// quit; needs no display.
    #[arg(long, value_name = "FILE.pdf", conflicts_with_all = ["windowed", "frames", "screenshots"])]
    handout: Option<PathBuf>,
}

pub(super) fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

pub(super) fn check_scale(scale: f32) -> anyhow::Result<()> {
    if !(0.25..=8.0).contains(&scale) {
        bail!("--scale must be from 0.25 to 8");
    }
    Ok(())
}

pub(super) fn window(args: WindowArgs) -> anyhow::Result<ExitCode> {
    check_scale(args.scale)?;
    Scene::load(&args.scene)?;
    let most = crate::app::controls::MAX_WINDOW_SAMPLES;
    if let Some(n) = args.n
        && !(1..=most).contains(&n)
    {
        bail!("-n {n}: the window draws 1 to {most} samples (render draws more)");
    }
    if !has_display() {
        bail!(
            "no display (DISPLAY and WAYLAND_DISPLAY are unset): use `warpscope render` for figures, or run under Xvfb"
        );
    }
    output_dir("--export-dir", &args.export_dir)?;
    crate::app::run(
        crate::app::Options {
            scene: args.scene,
            first_slide: 0,
            deck: None,
            scale: args.scale,
            footer: false,
            frames: args.frames.or(args.screenshot.as_ref().map(|_| 10)),
            time_one_slide: false,
            n: args.n,
            screenshot: args.screenshot,
            export_dir: args.export_dir,
            screenshot_dir: None,
        },
        false,
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Makes the directory an output option names (with its parents) where it does not exist;
/// refuses one that names a file, or that cannot be made.
pub(super) fn output_dir(flag: &str, dir: &Option<PathBuf>) -> anyhow::Result<()> {
    let Some(d) = dir else { return Ok(()) };
    if d.exists() && !d.is_dir() {
        bail!("{flag} {}: not a directory", d.display());
    }
    std::fs::create_dir_all(d).map_err(|e| anyhow::anyhow!("{flag} {}: cannot make it: {e}", d.display()))?;
    Ok(())
}

pub(super) fn present(args: PresentArgs) -> anyhow::Result<ExitCode> {
    check_scale(args.scale)?;
    let deck = crate::app::deck::Deck::load(args.deck.as_deref())?;
    if let Some(path) = &args.handout {
        return handout(&deck, path);
    }
    if !has_display() {
        bail!("no display (DISPLAY and WAYLAND_DISPLAY are unset): lecture mode needs a screen");
    }
    output_dir("--export-dir", &args.export_dir)?;
    output_dir("--screenshots", &args.screenshots)?;
    let first_slide = deck.slide_index(args.slide as usize)?;
    let options = crate::app::Options {
        scene: deck.slides[first_slide].scene.clone(),
        first_slide,
        deck: Some(deck),
        scale: args.scale,
        footer: args.footer,
        frames: args.frames,
        time_one_slide: false,
        n: None,
        screenshot: None,
        export_dir: args.export_dir,
        screenshot_dir: args.screenshots,
    };
    crate::app::run(options, !args.windowed)?;
    Ok(ExitCode::SUCCESS)
}

/// `present --handout FILE.pdf`: the deck's slides, settled headless, one PDF.
fn handout(deck: &crate::app::deck::Deck, path: &std::path::Path) -> anyhow::Result<ExitCode> {
    if path.is_dir() {
        bail!("--handout {}: a directory, not a file", path.display());
    }
    let gpu = crate::gpu::Gpu::new()?;
    let len = deck.slides.len();
    let mut eta = super::eta::Eta::new(format!("the handout's {len} slides"), len as u64, "slides");
    crate::app::handout::write_handout(&gpu, deck, path, |slide, seconds| {
        eta.say(&format!("slide {slide}/{len} ({}): drawn in {seconds:.2} s", deck.slides[slide - 1].scene));
        eta.update(slide as u64);
    })?;
    eta.finish();
    println!("wrote {} ({len} pages)", path.display());
    Ok(ExitCode::SUCCESS)
}

/// With no command: the window on the default scene where there is a display; otherwise
/// render the default scene to a PNG and say where it went.
pub(super) fn default_scene() -> anyhow::Result<ExitCode> {
    if has_display() {
        return window(WindowArgs {
            scene: crate::scene::DEFAULT_SCENE.into(),
            scale: 1.0,
            frames: None,
            n: None,
            screenshot: None,
            export_dir: None,
        });
    }
    eprintln!("no display: rendering the default scene instead of opening the window");
    let out = PathBuf::from("warpscope-default.png");
    render(RenderArgs {
        scene: crate::scene::DEFAULT_SCENE.into(),
        out,
        width: 1600,
        height: 900,
        seed: None,
        n: None,
        sampler: None,
    })?;
    eprintln!("(run `warpscope --help` for every command, `warpscope list` for scenes)");
    Ok(ExitCode::SUCCESS)
}
