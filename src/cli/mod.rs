//! The `warpscope` command line: argument structs, one handler per subcommand, and
//! [`execute`], which runs a command line in process (the binary and the fuzzer call it).

use crate::check::{default_cases, run_suite, table_header, table_row};
use crate::export::SampleWriter;
use crate::figure::render::{scene_metadata, write_png};
use crate::figure::render_scene;
use crate::gpu::Gpu;
use crate::gpu::sampling::SamplePipeline;
use crate::integrate::integrand::Integrand;
use crate::integrate::method::{Estimator, Method};
use crate::sampling::Sampler;
use crate::scene::{BUILTIN_SCENES, IntegrationSpec, Scene};
use crate::warp::{Function, Warp, distribution_specs};
use anyhow::{Context, bail};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "warpscope", version, about = "See and measure Monte Carlo sampling on the GPU")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Draw samples from a distribution or a scene and write them as .npy or .csv.
    Sample(SampleArgs),
    /// Open the window on a scene: a panel steering every parameter, live GPU views.
    Window(WindowArgs),
    /// Lecture mode: a deck of scenes, full screen, stepped with the keyboard.
    Present(PresentArgs),
    /// Render a scene's figure to PNG (a scene file, or a built-in scene's name).
    Render(RenderArgs),
    /// Estimate an integral on the GPU, with its error bar and diagnostics.
    Integrate(IntegrateArgs),
    /// Run the statistical suite over every warp; exit code 0 only if all pass.
    Check(CheckArgs),
    /// Chart speed against accuracy: convergence of a scene's methods, or the curse of
    /// dimensionality. Writes a PNG and the data behind it as CSV.
    #[command(subcommand)]
    Chart(ChartCommand),
    /// Measure warp throughput (samples/s) on the GPU against a rand + rayon CPU baseline.
    Bench(BenchArgs),
    /// The stability ladder: each form of a warp's formula in f32 on the GPU, at every
    /// xi = k 2^-24, against f64: the largest error in ulps and where, NaN and Inf.
    Stability(StabilityArgs),
    /// List distributions, samplers and scenes with their parameters.
    List {
        /// Print the generated shaders/sobol_matrices.wgsl instead.
        #[arg(long, hide = true)]
        sobol_wgsl: bool,
        /// Print the generated shaders/halton_digits.wgsl instead.
        #[arg(long, hide = true)]
        halton_wgsl: bool,
    },
}

/// Your own function, typed as WGSL.
#[derive(clap::Args)]
struct TypedArgs {
    /// Your own f as WGSL, `fn f(x: f32) -> f32 { ... }` (or @FILE to read it from a file).
    #[arg(long, value_name = "WGSL")]
    expr: Option<String>,
    /// The range of --expr as A,B (e.g. 2,4 or -3,3; `pi` is understood).
    #[arg(long, value_name = "A,B", allow_hyphen_values = true, value_parser = parse_range, requires = "expr")]
    range: Option<(f64, f64)>,
    /// Bins --expr is tabulated in (a density).
    #[arg(long, requires = "expr")]
    bins: Option<u32>,
}

impl TypedArgs {
    /// The typed density as a warp, or None without --expr.
    fn warp(&self) -> anyhow::Result<Option<Warp>> {
        let Some(expr) = &self.expr else { return Ok(None) };
        let (a, b) = self.range.context("--expr needs --range A,B")?;
        let mut table = toml::Table::new();
        table.insert("f".into(), toml::Value::String(read_snippet(expr)?));
        table.insert("range".into(), toml::Value::Array(vec![a.into(), b.into()]));
        if let Some(bins) = self.bins {
            table.insert("bins".into(), toml::Value::Integer(bins as i64));
        }
        Ok(Some(Warp::from_params("typed", &table).context("--expr, --range")?))
    }
}

/// An error and its causes, each said once: a cause whose text its effect already quotes
/// (thiserror's `{0}` over a `#[from]` source) is not repeated.
fn error_chain(err: &anyhow::Error) -> String {
    let mut out = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !out.contains(&text) {
            out = format!("{out}: {text}");
        }
    }
    out
}

/// A snippet given on the command line: the text itself, or @FILE (a path without spaces,
/// so WGSL that starts with an attribute such as `@must_use fn` stays WGSL).
fn read_snippet(text: &str) -> anyhow::Result<String> {
    match text.strip_prefix('@').filter(|path| !path.is_empty() && !path.contains(char::is_whitespace)) {
        Some(path) => crate::scene::read_text(std::path::Path::new(path), crate::scene::MAX_FILE_BYTES)
            .with_context(|| format!("reading {path}")),
        None => Ok(text.to_string()),
    }
}

/// Parses A,B where each end is a number or a multiple or fraction of pi (`pi`, `pi/2`, `2pi`).
fn parse_range(text: &str) -> Result<(f64, f64), String> {
    fn end(s: &str) -> Result<f64, String> {
        let s = s.trim();
        if let Ok(x) = s.parse() {
            return Ok(x);
        }
        let bad = || format!("'{s}' is not a number (nor a multiple of pi such as 2pi or pi/2)");
        let (num, den) = match s.split_once('/') {
            Some((n, d)) => (n, d.trim().parse::<f64>().map_err(|_| bad())?),
            None => (s, 1.0),
        };
        let k = num.trim().strip_suffix("pi").ok_or_else(bad)?.trim_end_matches('*').trim();
        let k = match k {
            "" => 1.0,
            "-" => -1.0,
            k => k.parse().map_err(|_| bad())?,
        };
        Ok(k * std::f64::consts::PI / den)
    }
    let (a, b) = text.split_once(',').ok_or_else(|| format!("'{text}': write the range as A,B"))?;
    Ok((end(a)?, end(b)?))
}

#[derive(clap::Args)]
struct SampleArgs {
    /// Distribution name (see `warpscope list`).
    distribution: Option<String>,
    /// Take the distribution, N, seed and sampler from a scene (flags override it).
    #[arg(long, conflicts_with = "distribution")]
    scene: Option<String>,
    #[command(flatten)]
    typed: TypedArgs,
    /// Distribution parameter as name=value (repeatable).
    #[arg(long = "param", short = 'p', value_name = "NAME=VALUE")]
    params: Vec<String>,
    /// Number of samples (accepts 1e6).
    #[arg(long, short = 'n', value_parser = parse_count)]
    n: Option<u64>,
    #[arg(long, allow_negative_numbers = true)]
    seed: Option<u32>,
    #[arg(long, value_enum)]
    sampler: Option<Sampler>,
    /// Output file: .npy or .csv.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

#[derive(clap::Args)]
struct WindowArgs {
    /// Scene file (.toml) or built-in scene name.
    #[arg(default_value = "exponential")]
    scene: String,
    /// UI scale factor.
    #[arg(long, default_value_t = 1.0)]
    scale: f32,
    /// Quit after this many frames and print the frame rate (a timing mode).
    #[arg(long)]
    frames: Option<u32>,
    /// Samples to draw (overrides the scene).
    #[arg(long, short = 'n', value_parser = parse_count)]
    n: Option<u64>,
    /// Save a screenshot of the window to this PNG (then quit, after --frames if given).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Where exports go when the panel names no file.
    #[arg(long, value_name = "DIR")]
    export_dir: Option<PathBuf>,
}

#[derive(clap::Args)]
struct PresentArgs {
    /// Deck file (.toml); the built-in lecture deck when omitted.
    deck: Option<String>,
    /// A window instead of full screen.
    #[arg(long)]
    windowed: bool,
    /// Type scale for the projector.
    #[arg(long, default_value_t = 1.5)]
    scale: f32,
    #[arg(long)]
    frames: Option<u32>,
    /// Where exports go when the panel names no file.
    #[arg(long, value_name = "DIR")]
    export_dir: Option<PathBuf>,
    /// Step through every slide, save a screenshot of each once it has settled
    /// (DIR/slide-01.png, ...), then quit.
    #[arg(long, value_name = "DIR")]
    screenshots: Option<PathBuf>,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// Scene file (.toml) or built-in scene name (see `warpscope list`).
    scene: String,
    /// Output PNG file.
    #[arg(long, short = 'o')]
    out: PathBuf,
    #[arg(long, default_value_t = 1600)]
    width: u32,
    #[arg(long, default_value_t = 900)]
    height: u32,
    /// Override the scene's seed.
    #[arg(long, allow_negative_numbers = true)]
    seed: Option<u32>,
    /// Override the scene's sample count.
    #[arg(long, short = 'n', value_parser = parse_count)]
    n: Option<u64>,
    /// Override the scene's sampler.
    #[arg(long, value_enum)]
    sampler: Option<Sampler>,
}

#[derive(Subcommand)]
enum ChartCommand {
    /// |error| against N and time, estimate with its interval, efficiency, for every method.
    Convergence {
        /// Scene with an [integrate] section (file or built-in name).
        #[arg(long)]
        scene: String,
        #[arg(long, short = 'o')]
        out: PathBuf,
        /// Override the scene's seeds per point.
        #[arg(long, allow_negative_numbers = true)]
        seeds: Option<u32>,
        /// Override the scene's largest N.
        #[arg(long, value_parser = parse_count)]
        samples: Option<u64>,
        #[arg(long, default_value_t = 1600)]
        width: u32,
        #[arg(long, default_value_t = 900)]
        height: u32,
    },
    /// Error against dimension at a fixed budget: grid quadrature, Monte Carlo, QMC.
    Dimensions {
        #[arg(long, default_value = "product-cos")]
        integrand: String,
        #[arg(long, default_value_t = 8)]
        max_dim: u32,
        #[arg(long, default_value = "1000000", value_parser = parse_count)]
        budget: u64,
        #[arg(long, default_value_t = 8)]
        seeds: u32,
        #[arg(long, short = 'o')]
        out: PathBuf,
        #[arg(long, default_value_t = 1600)]
        width: u32,
        #[arg(long, default_value_t = 900)]
        height: u32,
    },
}

#[derive(clap::Args)]
struct IntegrateArgs {
    /// Integrand (see `warpscope list`).
    #[arg(long, required_unless_present_any = ["scene", "expr"], conflicts_with = "expr")]
    integrand: Option<String>,
    /// Your own integrand as WGSL, `fn f(x: f32) -> f32 { ... }` (or @FILE).
    #[arg(long, value_name = "WGSL", requires = "range", conflicts_with = "scene")]
    expr: Option<String>,
    /// The range of --expr as A,B.
    #[arg(long, value_name = "A,B", allow_hyphen_values = true, value_parser = parse_range, requires = "expr")]
    range: Option<(f64, f64)>,
    /// The exact value of the integral of --expr, if you know it (else quadrature is the reference).
    #[arg(long, requires = "expr", allow_hyphen_values = true)]
    exact: Option<f64>,
    /// Integrate every method of a scene's [integrate] section instead.
    #[arg(long, conflicts_with_all = ["integrand", "pdf"])]
    scene: Option<String>,
    /// Dimension of product-cos.
    #[arg(long, conflicts_with = "scene")]
    dim: Option<u32>,
    #[arg(long, value_enum, default_value = "uniform", conflicts_with = "scene")]
    estimator: Estimator,
    /// The pdf importance sampling draws from: any 1D warp for intervals, a direction warp
    /// (hemisphere, cosine-hemisphere, sphere) for the hemisphere.
    #[arg(long)]
    pdf: Option<String>,
    /// Parameter of the pdf as name=value (repeatable).
    #[arg(long = "param", short = 'p', value_name = "NAME=VALUE", conflicts_with = "scene")]
    params: Vec<String>,
    /// Divide by this multiple of the pdf: the unnormalised-pdf mistake, on purpose.
    #[arg(long, default_value_t = 1.0, conflicts_with = "scene")]
    pdf_scale: f64,
    #[arg(long, value_enum, default_value = "independent", conflicts_with = "scene")]
    sampler: Sampler,
    /// Independent randomisations for samplers whose points are not independent
    /// (stratified, latin-hypercube, halton, sobol): the error bar is their spread.
    #[arg(long, default_value_t = crate::gpu::integration::DEFAULT_REPLICATES)]
    replicates: u32,
    /// Samples (quadrature: about this many grid points). Accepts 1e8. A scene names its own.
    #[arg(long, short = 'n', default_value = "1000000", value_parser = parse_count, conflicts_with = "scene")]
    samples: u64,
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    seed: u32,
    /// Samples per GPU batch.
    #[arg(long, default_value = "16777216", value_parser = parse_count)]
    batch: u64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct BenchArgs {
    #[arg(long, value_enum, default_value = "independent")]
    sampler: Sampler,
    /// Seconds spent timing each side of each warp.
    #[arg(long, default_value_t = 1.0)]
    seconds: f64,
    /// Print the rows as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct StabilityArgs {
    /// The warp: exponential, cosine, sphere, hemisphere or linear.
    warp: String,
    /// Draw the error maps (near xi = 0 and near xi = 1) to this PNG.
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
    #[arg(long, default_value_t = 1600)]
    width: u32,
    #[arg(long, default_value_t = 900)]
    height: u32,
    /// Print the ladder as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct CheckArgs {
    /// Check your own density instead of the built-in warps.
    #[command(flatten)]
    typed: TypedArgs,
    /// Your hand-derived inverse CDF of --expr, `fn inv(u: f32) -> f32 { ... }` (or @FILE).
    #[arg(long, value_name = "WGSL", requires = "expr")]
    inverse: Option<String>,
    /// Draw the inverse against the numerical one to this PNG.
    #[arg(long, value_name = "PNG", requires = "inverse")]
    figure: Option<PathBuf>,
    /// Samples per warp: 100 up to what the adapter binds in one buffer (2^23 on lavapipe).
    #[arg(long, short = 'n', default_value = "1000000", value_parser = parse_count)]
    n: u64,
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    seed: u32,
    #[arg(long, value_enum, default_value = "independent")]
    sampler: Sampler,
}

/// Parses counts such as 1000000, 1e6 or 2^20.
fn parse_count(text: &str) -> Result<u64, String> {
    let bad = || format!("'{text}' is not a sample count (try 1000000, 1e6 or 2^20)");
    if let Some((base, exp)) = text.split_once('^') {
        let (b, e): (u64, u32) = (base.parse().map_err(|_| bad())?, exp.parse().map_err(|_| bad())?);
        return b.checked_pow(e).ok_or_else(bad);
    }
    if let Ok(n) = text.parse::<u64>() {
        return Ok(n);
    }
    let x: f64 = text.parse().map_err(|_| bad())?;
    if !(x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 1.8e19) {
        return Err(bad());
    }
    Ok(x as u64)
}

/// What running a command line came to.
pub enum Outcome {
    /// The command ran; its exit code.
    Done(ExitCode),
    /// The command line is malformed (clap's error, exit code 2; help and version too).
    Usage(clap::Error),
    /// The command failed: the error, said once per cause.
    Failed(String),
}

impl Outcome {
    /// The process exit code: 0 or the command's own, 2 for usage errors, 1 for failures.
    pub fn code(&self) -> i32 {
        match self {
            Outcome::Done(code) if *code == ExitCode::SUCCESS => 0,
            Outcome::Done(_) => 1,
            Outcome::Usage(e) => e.exit_code(),
            Outcome::Failed(_) => 1,
        }
    }
}

/// Runs `warpscope` with `args` (the program name first) in this process.
pub fn execute<I, T>(args: I) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match Cli::try_parse_from(args) {
        Err(e) => Outcome::Usage(e),
        Ok(cli) => match run(cli) {
            Ok(code) => Outcome::Done(code),
            Err(err) => Outcome::Failed(error_chain(&err)),
        },
    }
}

/// The binary: runs the process's arguments and prints what went wrong.
pub fn main() -> ExitCode {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: nothing else runs yet; this only quiets the Vulkan loader's warning.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    match execute(std::env::args_os()) {
        Outcome::Done(code) => code,
        // Usage errors exit 2 (clap's convention, as the README says); an unknown command
        // also lists the valid ones.
        Outcome::Usage(e) => {
            let _ = e.print();
            if e.kind() == clap::error::ErrorKind::InvalidSubcommand {
                use clap::CommandFactory;
                let names: Vec<String> =
                    Cli::command().get_subcommands().map(|c| c.get_name().to_string()).collect();
                eprintln!("valid commands: {}", names.join(", "));
            }
            ExitCode::from(e.exit_code() as u8)
        }
        Outcome::Failed(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        None => default_scene(),
        Some(Command::Sample(args)) => sample(args),
        Some(Command::Render(args)) => render(args),
        Some(Command::Window(args)) => window(args),
        Some(Command::Present(args)) => present(args),
        Some(Command::Check(args)) => check(args),
        Some(Command::Integrate(args)) => integrate(args),
        Some(Command::Chart(chart)) => chart_command(chart),
        Some(Command::Bench(args)) => bench(args),
        Some(Command::Stability(args)) => stability(args),
        Some(Command::List { sobol_wgsl, halton_wgsl }) => {
            if halton_wgsl {
                print!("{}", crate::sampling::halton::halton_digits_wgsl());
            } else if sobol_wgsl {
                print!("{}", crate::sampling::sobol::sobol_matrices_wgsl());
            } else {
                list();
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn sample(args: SampleArgs) -> anyhow::Result<ExitCode> {
    let typed = args.typed.warp()?;
    let (warp, n, seed, sampler) = match (&args.scene, &args.distribution) {
        _ if typed.is_some() => {
            if args.scene.is_some() || args.distribution.is_some() {
                bail!("--expr is the distribution: drop the distribution name or --scene");
            }
            (typed.expect("checked"), 100_000, 0, Sampler::Independent)
        }
        (Some(path), _) => {
            if !args.params.is_empty() {
                bail!("--param sets a named distribution's parameters; a scene names its own in [warp]");
            }
            let scene = Scene::load(path)?;
            (scene.warp, scene.n, scene.seed, scene.sampler)
        }
        (None, Some(distribution)) => {
            (Warp::from_cli(distribution, &args.params)?, 100_000, 0, Sampler::Independent)
        }
        (None, None) => bail!("name a distribution or a --scene (see `warpscope list`)"),
    };
    let n = args.n.unwrap_or(n);
    let seed = args.seed.unwrap_or(seed);
    let sampler = args.sampler.unwrap_or(sampler);
    write_samples(&warp, sampler, n, seed, &args.out)?;
    Ok(ExitCode::SUCCESS)
}

fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

fn check_scale(scale: f32) -> anyhow::Result<()> {
    if !(0.25..=8.0).contains(&scale) {
        bail!("--scale must be from 0.25 to 8");
    }
    Ok(())
}

fn window(args: WindowArgs) -> anyhow::Result<ExitCode> {
    check_scale(args.scale)?;
    check_dir("--export-dir", &args.export_dir)?;
    Scene::load(&args.scene)?;
    if !has_display() {
        bail!(
            "no display (DISPLAY and WAYLAND_DISPLAY are unset): use `warpscope render` for figures, or run under Xvfb"
        );
    }
    crate::app::run(
        crate::app::Options {
            scene: args.scene,
            deck: None,
            scale: args.scale,
            frames: args.frames.or(args.screenshot.as_ref().map(|_| 10)),
            n: args.n,
            screenshot: args.screenshot,
            export_dir: args.export_dir,
            screenshot_dir: None,
        },
        false,
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Refuses a directory option that names no directory.
fn check_dir(flag: &str, dir: &Option<PathBuf>) -> anyhow::Result<()> {
    if let Some(d) = dir
        && !d.is_dir()
    {
        bail!("{flag} {}: not a directory", d.display());
    }
    Ok(())
}

fn present(args: PresentArgs) -> anyhow::Result<ExitCode> {
    check_scale(args.scale)?;
    check_dir("--export-dir", &args.export_dir)?;
    check_dir("--screenshots", &args.screenshots)?;
    let deck = crate::app::deck::Deck::load(args.deck.as_deref()).map_err(anyhow::Error::msg)?;
    if !has_display() {
        bail!("no display (DISPLAY and WAYLAND_DISPLAY are unset): lecture mode needs a screen");
    }
    let options = crate::app::Options {
        scene: deck.slides[0].scene.clone(),
        deck: Some(deck),
        scale: args.scale,
        frames: args.frames,
        n: None,
        screenshot: None,
        export_dir: args.export_dir,
        screenshot_dir: args.screenshots,
    };
    crate::app::run(options, !args.windowed)?;
    Ok(ExitCode::SUCCESS)
}

/// With no command: the window on the default scene where there is a display; otherwise
/// render the default scene to a PNG and say where it went.
fn default_scene() -> anyhow::Result<ExitCode> {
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

fn render(args: RenderArgs) -> anyhow::Result<ExitCode> {
    let mut scene = Scene::load(&args.scene)?;
    if let Some(seed) = args.seed {
        scene.seed = seed;
    }
    if let Some(n) = args.n {
        if n == 0 || n > crate::scene::MAX_SCENE_SAMPLES {
            bail!("--n must be from 1 to {} for a figure", crate::scene::MAX_SCENE_SAMPLES);
        }
        scene.n = n;
    }
    if let Some(sampler) = args.sampler {
        scene.sampler = sampler;
    }
    require_png("--out", &args.out, "figures")?;
    let gpu = Gpu::new()?;
    let figure = render_scene(&gpu, &scene, args.width, args.height)?;
    write_png(
        &args.out,
        figure.width,
        figure.height,
        &figure.rgba,
        &scene_metadata(&scene, &gpu.describe()),
    )?;
    for warning in &figure.figure.warnings {
        eprintln!("warning: {warning}");
    }
    eprintln!(
        "wrote {} ({}x{}, scene {}, N = {}, seed {}, {} sampler)",
        args.out.display(),
        args.width,
        args.height,
        scene.name,
        scene.n,
        scene.seed,
        scene.sampler.name()
    );
    Ok(ExitCode::SUCCESS)
}

/// The most samples `sample` writes to one file.
const MAX_EXPORT_SAMPLES: u64 = 1 << 32;

fn write_samples(
    warp: &Warp,
    sampler: Sampler,
    n: u64,
    seed: u32,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    if n == 0 {
        bail!("--n must be at least 1");
    }
    if n > sampler.max_count() {
        bail!("the {} sampler indexes 32-bit: N must be at most {}", sampler.name(), sampler.max_count());
    }
    if n > MAX_EXPORT_SAMPLES {
        bail!(
            "-n {n}: an export holds at most 2^32 = {MAX_EXPORT_SAMPLES} samples ({} GiB of f32 for this warp)",
            (MAX_EXPORT_SAMPLES * 4 * warp.dims() as u64) >> 30
        );
    }
    let gpu = Gpu::new()?;
    let pipeline = SamplePipeline::new(&gpu, warp, sampler)?;
    let mut writer = SampleWriter::create(out, n, warp.dims() as usize)?;
    let loud = n >= 1 << 24;
    pipeline.generate_all(&gpu, n, seed, |first, batch| {
        writer.write(batch)?;
        if loud {
            eprint!("\r{:.0}% of {n} samples", 100.0 * (first + batch.len() as u64) as f64 / n as f64);
        }
        Ok(())
    })?;
    if loud {
        eprintln!();
    }
    writer.finish()?;
    eprintln!(
        "wrote {n} samples of {} ({} sampler, seed {seed}) to {}",
        warp.describe(),
        sampler.name(),
        out.display()
    );
    Ok(())
}

fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let n = u32::try_from(args.n)
        .ok()
        .filter(|n| *n >= 100)
        .context("-n must be from 100 to what the adapter binds in one buffer (2^23 on lavapipe)")?;
    if let Some(warp) = args.typed.warp()? {
        return check_typed(&args, warp, n);
    }
    let gpu = Gpu::new()?;
    check_count(&gpu, n)?;
    println!("adapter: {}", gpu.describe());
    println!(
        "sampler: {}, seed {}, significance 0.01 over all tests (Sidak)",
        args.sampler.name(),
        args.seed
    );
    println!("tests: {}", crate::check::what_is_tested(args.sampler));
    println!("worst ulps: each 1D warp's f32 sample at every xi = k 2^-24 against its inverse CDF in f64");
    println!("{}", table_header());
    let rows =
        run_suite(&gpu, default_cases(), args.sampler, n, args.seed, |row| println!("{}", table_row(row)))?;
    let failed = rows.iter().filter(|r| !r.as_required()).count();
    if failed == 0 {
        println!("all {} warps behave as required", rows.len());
        Ok(ExitCode::SUCCESS)
    } else {
        println!("{failed} of {} warps failed", rows.len());
        Ok(ExitCode::FAILURE)
    }
}

/// `check --expr`: the suite on the typed density, then the derivation checker on --inverse.
/// `check` holds each warp's samples in one buffer: at most what the adapter binds.
fn check_count(gpu: &Gpu, n: u32) -> anyhow::Result<()> {
    let max = crate::gpu::sampling::max_batch(gpu);
    if n > max {
        bail!(
            "-n {n}: check tests at most {max} samples per warp on {} (one buffer binding); use -n 100 to {max}",
            gpu.describe()
        );
    }
    Ok(())
}

fn check_typed(args: &CheckArgs, warp: Warp, n: u32) -> anyhow::Result<ExitCode> {
    use crate::warp::Density;
    let Warp::Tabulated { density: Density::Typed(pdf), a, b, bins } = &warp else { unreachable!("typed") };
    if let Some(path) = &args.figure {
        require_png("--figure", path, "figures")?;
    }
    let gpu = Gpu::new()?;
    check_count(&gpu, n)?;
    println!("adapter: {}", gpu.describe());
    println!(
        "f on [{a}, {b}]: c = int_a^b f(x) dx = {:.9} ({bins} bins, 8 Gauss-Legendre nodes each)",
        pdf.c
    );
    println!("{}", table_header());
    let case = crate::check::Case { label: "typed f".into(), warp: warp.clone(), must_fail: false };
    let rows = run_suite(&gpu, vec![case], args.sampler, n, args.seed, |row| println!("{}", table_row(row)))?;
    let mut ok = rows.iter().all(|r| r.as_required());
    if let Some(inverse) = &args.inverse {
        let check =
            crate::typed::inverse::check_inverse(pdf, *a, *b, &read_snippet(inverse)?, n as usize, args.seed)
                .context("--inverse")?;
        println!("\ninverse: {}", if check.passed { "correct" } else { "WRONG" });
        for finding in &check.findings {
            println!("  - {finding}");
        }
        if let Some(path) = &args.figure {
            let figure = crate::typed::inverse::figure(&check);
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, 1600, 900)?;
            let meta = vec![("Software".to_string(), format!("warpscope {}", crate::VERSION))];
            write_png(path, 1600, 900, &rgba, &meta)?;
            eprintln!("wrote {}", path.display());
        }
        ok &= check.passed;
    }
    Ok(if ok { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

fn integration_of(scene: &str) -> anyhow::Result<(Scene, IntegrationSpec)> {
    let scene = Scene::load(scene)?;
    let spec = scene
        .integration
        .clone()
        .with_context(|| format!("scene {} has no [integrate] section", scene.name))?;
    Ok((scene, spec))
}

/// Refuses an output path that is not a .png, naming the flag and what is written.
fn require_png(flag: &str, out: &std::path::Path, what: &str) -> anyhow::Result<()> {
    if out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() != Some("png") {
        bail!("{flag} {}: {what} are written as .png", out.display());
    }
    Ok(())
}

/// A chart's PNG path, checked, and the CSV written beside it.
fn check_png(out: &std::path::Path) -> anyhow::Result<PathBuf> {
    require_png("--out", out, "charts")?;
    Ok(out.with_extension("csv"))
}

fn chart_command(chart: ChartCommand) -> anyhow::Result<ExitCode> {
    let text = |kind: &str| {
        vec![
            ("Software".to_string(), format!("warpscope {}", crate::VERSION)),
            ("warpscope:chart".to_string(), kind.to_string()),
        ]
    };
    match chart {
        ChartCommand::Convergence { scene, out, seeds, samples, width, height } => {
            let csv = check_png(&out)?;
            let (scene, mut spec) = integration_of(&scene)?;
            if let Some(s) = seeds {
                if !(1..=1000).contains(&s) {
                    bail!("--seeds must be from 1 to 1000");
                }
                spec.seeds = s;
            }
            if let Some(n) = samples {
                if n < 64 {
                    bail!("--samples must be at least 64");
                }
                spec.samples = n;
                spec.check_samples().map_err(anyhow::Error::msg)?;
            }
            let gpu = Gpu::new()?;
            let runs = crate::chart::convergence_runs(&gpu, &spec, |done, total| {
                eprint!("\r{done} of {total} runs");
            })?;
            eprintln!();
            let figure = crate::chart::convergence_figure(&scene, &spec, &runs);
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, width, height)?;
            let mut meta = text("convergence");
            meta.push(("warpscope:scene".into(), scene.name.clone()));
            meta.push(("warpscope:seeds".into(), spec.seeds.to_string()));
            write_png(&out, width, height, &rgba, &meta)?;
            crate::chart::write_runs_csv(&csv, &runs)?;
            eprintln!("wrote {} and {} ({} runs)", out.display(), csv.display(), runs.len());
        }
        ChartCommand::Dimensions { integrand, max_dim, budget, seeds, out, width, height } => {
            let csv = check_png(&out)?;
            if integrand != "product-cos" {
                bail!(
                    "--integrand {integrand}: the dimension chart needs an n-dimensional integrand (product-cos)"
                );
            }
            if !(1..=8).contains(&max_dim) {
                bail!("--max-dim must be from 1 to 8");
            }
            if !(16..=1 << 32).contains(&budget) || !(1..=1000).contains(&seeds) {
                bail!("--budget must be from 16 to 2^32 and --seeds from 1 to 1000");
            }
            let gpu = Gpu::new()?;
            let runs = crate::chart::dimension_runs(
                &gpu,
                |dim| Integrand::ProductCos { dim },
                max_dim,
                budget,
                seeds,
                |d| {
                    eprint!("\rdimension {d} of {max_dim}");
                },
            )?;
            eprintln!();
            let figure =
                crate::chart::dimensions_figure(Integrand::ProductCos { dim: 2 }, budget, seeds, &runs);
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, width, height)?;
            write_png(&out, width, height, &rgba, &text("dimensions"))?;
            crate::chart::write_runs_csv(&csv, &runs)?;
            eprintln!("wrote {} and {}", out.display(), csv.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_result(r: &crate::integrate::IntegrationResult, formula: &str) {
    use crate::integrate::estimate::ErrorModel;
    println!("integrand      {} = {}", r.integrand, formula);
    println!("method         {}", r.method);
    for note in &r.notes {
        println!("points         {note}");
    }
    println!("estimate       {:.10}", r.estimate);
    println!("error model    {}", r.error_model.describe());
    println!("std error      {:.3e}", r.standard_error);
    println!("95% interval   [{:.10}, {:.10}]", r.interval_95[0], r.interval_95[1]);
    if matches!(r.error_model, ErrorModel::Replicates { .. }) {
        println!(
            "s / sqrt(N)    {:.3e} (the independent-sample formula, which these points do not obey)",
            r.independent_formula_error
        );
    }
    println!("reference      {:.10}", r.reference);
    println!("error          {:.3e} absolute, {:.3e} relative", r.absolute_error, r.relative_error);
    println!("samples        {} in {:.3} s ({:.3e} samples/s)", r.samples, r.seconds, r.samples_per_second);
    let d = &r.diagnostics;
    if let Some(inv) = d.mean_inverse_pdf {
        println!("E[1/p] in D    {inv:.6} (Vol(D) = {:.6})", d.domain_volume);
    }
    println!("largest weight {:.3e} of the sum", d.max_weight_share);
    if let Some(alpha) = d.tail_index {
        println!("tail index     {alpha:.2} (Hill, on block maxima; <= 2: infinite variance)");
    }
    if let Some(bm) = d.batch_means_error {
        println!("batch means    std error {bm:.3e}");
    }
    println!("NaN/Inf, p=0   {}, {}", d.nonfinite_weights, d.zero_pdf_samples);
    for w in &d.warnings {
        println!("warning: {w}");
    }
}

/// Refuses a replicate count outside 2 to the most the kernel takes.
fn check_replicates(replicates: u32) -> anyhow::Result<()> {
    let max = crate::gpu::integration::MAX_REPLICATES;
    if !(2..=max).contains(&replicates) {
        bail!("--replicates must be from 2 to {max}");
    }
    Ok(())
}

fn integrate(args: IntegrateArgs) -> anyhow::Result<ExitCode> {
    if let Some(scene) = &args.scene {
        let (_, spec) = integration_of(scene)?;
        check_replicates(args.replicates)?;
        let gpu = Gpu::new()?;
        let mut results = Vec::new();
        for method in &spec.methods {
            let pipeline =
                std::sync::Arc::new(crate::gpu::integration::IntegrationPipeline::new(&gpu, method)?);
            let plan = crate::gpu::integration::Plan::new(method, spec.samples, args.replicates);
            let r =
                crate::integrate::integrate_planned(&gpu, &pipeline, plan, args.seed, args.batch, |_, _| {})?;
            if !args.json {
                print_result(&r, &spec.integrand.formula());
                println!();
            }
            results.push(r);
        }
        if args.json {
            println!("{}", serde_json::to_string_pretty(&results)?);
        }
        for r in &results {
            finite_result(r)?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let integrand = match &args.expr {
        Some(expr) => {
            let (a, b) = args.range.context("--expr needs --range A,B")?;
            let typed = crate::typed::TypedIntegrand::new(&read_snippet(expr)?, a, b, args.exact)
                .context("--expr, --range, --exact")?;
            eprintln!("{}", typed.reference_note());
            Integrand::Typed(std::sync::Arc::new(typed))
        }
        None => {
            let name = args.integrand.as_deref().context("name an --integrand, an --expr or a --scene")?;
            Integrand::from_name(name, args.dim).map_err(anyhow::Error::msg)?
        }
    };
    let pdf = match &args.pdf {
        Some(name) => Some(Warp::from_cli(name, &with_integrand_range(name, &args.params, &integrand))?),
        None if !args.params.is_empty() => {
            bail!("--param sets the parameters of --pdf, and no --pdf is given")
        }
        None => None,
    };
    let method = Method::new(integrand.clone(), args.estimator, pdf, args.sampler, args.pdf_scale)
        .map_err(|e| anyhow::anyhow!("{e} (--estimator, --pdf NAME, --pdf-scale, --sampler)"))?;
    if args.samples < 2 {
        bail!("--samples must be at least 2");
    }
    if args.samples > args.sampler.max_count() && !args.estimator.is_quadrature() {
        bail!(
            "the {} sampler indexes 32-bit: --samples must be at most {}",
            args.sampler.name(),
            args.sampler.max_count()
        );
    }
    if args.batch == 0 {
        bail!("--batch must be at least 1");
    }
    check_replicates(args.replicates)?;
    let gpu = Gpu::new()?;
    let loud = !args.json && args.samples >= 1 << 28;
    let pipeline = std::sync::Arc::new(crate::gpu::integration::IntegrationPipeline::new(&gpu, &method)?);
    let plan = crate::gpu::integration::Plan::new(&method, args.samples, args.replicates);
    let r =
        crate::integrate::integrate_planned(&gpu, &pipeline, plan, args.seed, args.batch, |done, total| {
            if loud {
                eprint!("\r{:.0}% of {total} samples", 100.0 * done as f64 / total as f64);
            }
        })?;
    if loud {
        eprintln!();
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print_result(&r, &integrand.formula());
    }
    finite_result(&r)?;
    Ok(ExitCode::SUCCESS)
}

/// An estimate or error bar that f32 could not hold is a failure, not a result.
fn finite_result(r: &crate::integrate::IntegrationResult) -> anyhow::Result<()> {
    if !(r.estimate.is_finite() && r.standard_error.is_finite()) {
        bail!(
            "{}: the estimate ({}) or its standard error ({}) is not finite: f/p or its square overflowed f32 on the GPU; shrink the range (--range) or the pdf scale (--pdf-scale)",
            r.method,
            r.estimate,
            r.standard_error
        );
    }
    if r.estimate == 0.0
        && r.standard_error == 0.0
        && r.reference != 0.0
        && r.error_model != crate::integrate::estimate::ErrorModel::Deterministic
    {
        bail!(
            "{}: every sample was 0 for an integral of {}: f/p underflowed f32 on the GPU, or the pdf misses f",
            r.method,
            r.reference
        );
    }
    Ok(())
}

/// A pdf with a range (a, b) that the user left unset takes the integrand's interval.
fn with_integrand_range(distribution: &str, params: &[String], integrand: &Integrand) -> Vec<String> {
    let mut params = params.to_vec();
    let crate::integrate::integrand::IntegrationDomain::Interval { a, b } = integrand.domain() else {
        return params;
    };
    let specs = distribution_specs();
    let Some((_, _, spec)) = specs.iter().find(|(n, _, _)| *n == distribution) else { return params };
    let unset = |name: &str| !params.iter().any(|p| p.split('=').next().map(str::trim) == Some(name));
    if spec.iter().any(|p| p.name == "range") && unset("range") {
        params.push(format!("range=[{a:?},{b:?}]"));
    } else if spec.iter().any(|p| p.name == "a") && unset("a") && unset("b") {
        params.push(format!("a={a:?}"));
        params.push(format!("b={b:?}"));
    }
    params
}

fn bench(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if !(args.seconds > 0.0 && args.seconds <= 600.0) {
        bail!("--seconds must be from 0 to 600");
    }
    let gpu = Gpu::new()?;
    let budget = std::time::Duration::from_secs_f64(args.seconds);
    if !args.json {
        println!("adapter: {}", gpu.describe());
        println!(
            "batch: {} samples per dispatch; CPU baseline: rand + rand_distr on {} rayon threads",
            crate::gpu::sampling::max_batch(&gpu).min(1 << 24),
            rayon::current_num_threads()
        );
        println!("{:<20} {:>16} {:>16} {:>9}", "warp", "GPU samples/s", "CPU samples/s", "GPU/CPU");
    }
    let rows = crate::bench::run(&gpu, args.sampler, budget, |r| {
        if !args.json {
            println!(
                "{:<20} {:>16.3e} {:>16.3e} {:>8.2}x",
                r.warp, r.gpu_samples_per_s, r.cpu_samples_per_s, r.ratio
            );
        }
    })?;
    if !args.json {
        println!("\nintegration kernels (sum of f/p, nothing written per sample):");
        println!("{:<58} {:>12} {:>12} {:>9}", "integrand / method", "GPU samp/s", "CPU samp/s", "GPU/CPU");
    }
    let integration = crate::bench::run_integration(&gpu, budget, |r| {
        if !args.json {
            println!(
                "{:<58} {:>12.3e} {:>12.3e} {:>8.2}x",
                r.method, r.gpu_samples_per_s, r.cpu_samples_per_s, r.ratio
            );
        }
    })?;
    if args.json {
        let json =
            serde_json::json!({ "adapter": gpu.describe(), "warps": rows, "integration": integration });
        println!("{}", serde_json::to_string_pretty(&json)?);
    }
    Ok(ExitCode::SUCCESS)
}

fn stability(args: StabilityArgs) -> anyhow::Result<ExitCode> {
    use crate::stability::{LADDER_WARPS, ladder, ladder_figure, ladder_table, measure_ladder};
    let ladder = ladder(&args.warp).with_context(|| {
        format!("no stability ladder for '{}': the ladders are {}", args.warp, LADDER_WARPS.join(", "))
    })?;
    if let Some(out) = &args.out {
        require_png("--out", out, "figures")?;
    }
    let gpu = Gpu::new()?;
    let report = measure_ladder(&gpu, &ladder)?;
    if args.json {
        let json = serde_json::json!({ "adapter": gpu.describe(), "ladder": report });
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        println!("adapter: {}", gpu.describe());
        println!(
            "{}: every xi = k 2^-24, k < 2^24, in f32 against f64 (* marks the form warpscope uses)",
            report.title
        );
        for row in ladder_table(&report) {
            println!("{row}");
        }
    }
    if let Some(out) = &args.out {
        let figure = ladder_figure(&report);
        let rgba = crate::figure::render::render_figure(&gpu, &figure, None, args.width, args.height)?;
        let meta = vec![
            ("Software".to_string(), format!("warpscope {}", crate::VERSION)),
            ("warpscope:stability".to_string(), report.warp.clone()),
        ];
        write_png(out, args.width, args.height, &rgba, &meta)?;
        eprintln!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn list() {
    println!("distributions (warpscope sample NAME --param name=value):");
    for (name, about, params) in distribution_specs() {
        println!("  {name:<18} {about}");
        for p in params {
            println!("      {:<11} default {:<14} {}", p.name, p.default, p.range);
        }
    }
    println!("\nfunctions for `tabulated` (--param function=NAME):");
    for f in Function::ALL {
        println!("  {:<18} {}", f.name(), f.formula());
    }
    println!("\nintegrands (warpscope integrate --integrand NAME), with exact values:");
    for (name, formula, value) in crate::integrate::integrand_table() {
        println!("  {name:<18} {value:<20.15} {formula}");
    }
    println!(
        "  {:<18} {:<20} your own f: --expr 'fn f(x: f32) -> f32 {{ ... }}' --range A,B [--exact V]",
        "typed", "stated or quadrature"
    );
    println!("\nsamplers (--sampler NAME):");
    for s in Sampler::ALL {
        println!("  {:<18} {}", s.name(), s.description());
    }
    println!("\nscenes (warpscope render NAME --out FILE.png; files in assets/scenes/):");
    for (name, _) in BUILTIN_SCENES {
        match Scene::builtin(name) {
            Ok(scene) => println!("  {name:<18} {}", scene.title),
            Err(e) => println!("  {name:<18} (invalid: {e})"),
        }
    }
}
