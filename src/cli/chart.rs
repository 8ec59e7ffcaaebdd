//! `warpscope chart`: convergence and dimension charts (PNG and CSV).

use super::{integration_of, integration_scene, parse_count, progress, require_png};
use crate::figure::render::write_png;
use crate::gpu::Gpu;
use crate::integrate::integrands::Integrand;
use anyhow::bail;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub(super) enum ChartCommand {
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

/// A chart's PNG path, checked, and the CSV written beside it.
pub(super) fn check_png(out: &std::path::Path) -> anyhow::Result<PathBuf> {
    require_png("--out", out, "charts")?;
    Ok(out.with_extension("csv"))
}

pub(super) fn chart_command(chart: ChartCommand) -> anyhow::Result<ExitCode> {
    let text = |kind: &str| {
        vec![
            ("Software".to_string(), format!("warpscope {}", crate::VERSION)),
            ("warpscope:chart".to_string(), kind.to_string()),
        ]
    };
    match chart {
        ChartCommand::Convergence { scene, out, seeds, samples, width, height } => {
            let csv = check_png(&out)?;
            let scene = integration_scene(&scene)?;
            let gpu = Gpu::new()?;
            let (scene, mut spec) = integration_of(&gpu, scene)?;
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
            let bar = progress(0, "runs");
            let runs = crate::figure::chart::convergence_runs(&gpu, &spec, |done, total| {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            })?;
            bar.finish_and_clear();
            let figure = crate::figure::chart::convergence_figure(&scene, &spec, &runs);
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, width, height)?;
            let mut meta = text("convergence");
            meta.push(("warpscope:scene".into(), scene.name.clone()));
            meta.push(("warpscope:seeds".into(), spec.seeds.to_string()));
            write_png(&out, width, height, &rgba, &meta)?;
            crate::figure::chart::write_runs_csv(&csv, &runs)?;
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
            let bar = progress(max_dim as u64, "dimensions");
            let runs = gpu.block_on(crate::figure::chart::dimension_runs(
                &gpu,
                |dim| Integrand::ProductCos { dim },
                max_dim,
                budget,
                seeds,
                |d| {
                    bar.set_position(d as u64);
                    std::ops::ControlFlow::Continue(())
                },
            ))?;
            bar.finish_and_clear();
            let figure = crate::figure::chart::dimensions_figure(
                Integrand::ProductCos { dim: 2 },
                budget,
                seeds,
                &runs,
            );
            let rgba = crate::figure::render::render_figure(&gpu, &figure, None, width, height)?;
            write_png(&out, width, height, &rgba, &text("dimensions"))?;
            crate::figure::chart::write_runs_csv(&csv, &runs)?;
            eprintln!("wrote {} and {}", out.display(), csv.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
