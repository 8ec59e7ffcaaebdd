//! `warpscope check`: the statistical suite on every warp (or a typed density and its inverse).

use super::{TypedArgs, parse_count, read_snippet, require_png};
use crate::check::{default_cases, run_suite, table_header, table_row};
use crate::figure::render::write_png;
use crate::gpu::Gpu;
use crate::sampling::Sampler;
use crate::warp::Tabulated;
use crate::warp::Warp;
use anyhow::{Context, bail};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct CheckArgs {
    /// Check only these distributions (`warpscope list` names them); all of them by default.
    #[arg(value_name = "DISTRIBUTION", conflicts_with = "expr")]
    only: Vec<String>,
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
    #[arg(long = "samples", short = 'n', alias = "n", default_value = "1000000", value_parser = parse_count)]
    n: u64,
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    seed: u32,
    #[arg(long, value_enum, default_value = "independent")]
    sampler: Sampler,
}

pub(super) fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let n = u32::try_from(args.n)
        .ok()
        .filter(|n| *n >= 100)
        .context("-n must be from 100 to what the adapter binds in one buffer (2^23 on lavapipe)")?;
    if let Some(warp) = args.typed.warp()? {
        return check_typed(&args, warp, n);
    }
    let mut cases = default_cases();
    if !args.only.is_empty() {
        let names: Vec<&str> = cases.iter().map(|c| c.warp.name()).collect();
        if let Some(unknown) = args.only.iter().find(|d| !names.contains(&d.as_str())) {
            let mut valid = names.clone();
            valid.dedup();
            bail!("check has no case for '{unknown}': it checks {}", valid.join(", "));
        }
        cases.retain(|c| args.only.iter().any(|d| d == c.warp.name()));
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
    let mut eta =
        super::eta::Eta::new(format!("checking {} warps", cases.len()), cases.len() as u64, "warps");
    let mut done = 0;
    let rows = run_suite(&gpu, cases, args.sampler, n, args.seed, |row| {
        println!("{}", table_row(row));
        done += 1;
        eta.update(done);
    })?;
    eta.finish();
    let failed = rows.iter().filter(|r| !r.as_required()).count();
    if failed == 0 {
        println!("all {} warps behave as required", rows.len());
        Ok(ExitCode::SUCCESS)
    } else {
        println!("{failed} of {} warps failed", rows.len());
        Ok(ExitCode::FAILURE)
    }
}

/// `check` holds each warp's samples in one buffer: at most what the adapter binds.
pub(super) fn check_count(gpu: &Gpu, n: u32) -> anyhow::Result<()> {
    let max = crate::gpu::sampling::max_batch(gpu);
    if n > max {
        bail!(
            "-n {n}: check tests at most {max} samples per warp on {} (one buffer binding); use -n 100 to {max}",
            gpu.describe()
        );
    }
    Ok(())
}

/// `check --expr`: the suite on the typed density, then the derivation checker on --inverse.
pub(super) fn check_typed(args: &CheckArgs, warp: Warp, n: u32) -> anyhow::Result<ExitCode> {
    use crate::warp::Density;
    if let Some(path) = &args.figure {
        require_png("--figure", path, "figures")?;
    }
    let gpu = Gpu::new()?;
    let warp = crate::typed::pdf::tabulated(&gpu, &warp).context("--expr, --range")?;
    let Warp::Tabulated(Tabulated { density: Density::Typed(typed), a, b, bins }) = &warp else {
        unreachable!("typed")
    };
    let Some(pdf) = &typed.tabulation else { unreachable!("tabulated") };
    check_count(&gpu, n)?;
    println!("adapter: {}", gpu.describe());
    println!(
        "f on [{a}, {b}]: c = int_a^b f(x) dx = {:.9} ({bins} bins, 8 Gauss-Legendre nodes each, halved where f jumps)",
        pdf.c
    );
    for x in &pdf.jumps {
        println!(
            "f jumps (or bends sharply) near x = {x:.7}: its bin there was integrated in halves of halves, not blamed on f"
        );
    }
    println!("{}", table_header());
    let case = crate::check::Case { label: "typed f".into(), warp: warp.clone(), must_fail: false };
    let rows = run_suite(&gpu, vec![case], args.sampler, n, args.seed, |row| println!("{}", table_row(row)))?;
    let mut ok = rows.iter().all(|r| r.as_required());
    if let Some(inverse) = &args.inverse {
        let check = {
            let pdf = crate::typed::inverse::Tabulated { f: &typed.f, table: pdf, a: *a, b: *b };
            crate::typed::inverse::check_inverse(&gpu, pdf, &read_snippet(inverse)?, n as usize, args.seed)
                .context("--inverse")?
        };
        println!("\ninverse: {}", if check.passed { "correct" } else { "WRONG" });
        for finding in &check.findings {
            println!("  - {finding}");
        }
        if let Some(path) = &args.figure {
            let figure = crate::figure::reports::inverse_check_figure(&check);
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, 1600, 900)?;
            let meta = vec![("Software".to_string(), format!("warpscope {}", crate::VERSION))];
            write_png(path, 1600, 900, &rgba, &meta)?;
            eprintln!("wrote {}", path.display());
        }
        ok &= check.passed;
    }
    Ok(if ok { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
