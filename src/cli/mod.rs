//! The `warpscope` command line: one file per subcommand (its arguments and handler), the
//! parsers they share here (`-n 1e6`, `2^20`, ranges with `pi`, snippets and @FILE), and
//! [`execute`], which runs a command line in process (the binary and the fuzzer call it).

use crate::gpu::Gpu;
use crate::scene::{IntegrationSpec, Scene};
use crate::warp::Warp;
use anyhow::{Context, bail};
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench;
mod chart;
mod check;
mod eta;
mod integrate;
mod list;
mod render;
mod sample;
mod stability;
mod window;

use bench::{BenchArgs, bench};
use chart::{ChartCommand, chart_command};
use check::{CheckArgs, check};
use eta::progress;
use integrate::{IntegrateArgs, integrate};
use list::list;
use render::{RenderArgs, render};
use sample::{SampleArgs, sample};
use stability::{StabilityArgs, stability};
use window::{PresentArgs, WindowArgs, default_scene, present, window};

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
        /// Print the generated shaders/lib/sobol_matrices.wgsl instead.
        #[arg(long, hide = true)]
        sobol_wgsl: bool,
        /// Print the generated shaders/lib/halton_digits.wgsl instead.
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

/// The scene file `path` parsed, refused unless it has an [integrate] section (before any
/// device is opened).
fn integration_scene(path: &str) -> anyhow::Result<Scene> {
    let scene = Scene::load(path)?;
    if scene.integration.is_none() {
        bail!("scene {} has no [integrate] section", scene.name);
    }
    Ok(scene)
}

/// A parsed scene realised on `gpu`, with its [integrate] section.
fn integration_of(gpu: &Gpu, scene: Scene) -> anyhow::Result<(Scene, IntegrationSpec)> {
    let scene = scene.realised(gpu)?;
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
