//! `warpscope sample`: samples of a distribution or a scene, written as .npy or .csv.

use super::eta::Eta;
use super::{TypedArgs, parse_count};
use crate::export::SampleWriter;
use crate::gpu::Gpu;
use crate::gpu::sampling::SampleKernel;
use crate::gpu::sampling::SamplePipeline;
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::warp::Warp;
use anyhow::{Context, bail};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct SampleArgs {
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
    #[arg(long = "samples", short = 'n', alias = "n", value_parser = parse_count)]
    n: Option<u64>,
    #[arg(long, allow_negative_numbers = true)]
    seed: Option<u32>,
    #[arg(long, value_enum)]
    sampler: Option<Sampler>,
    /// Output file: .npy or .csv.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Write a file larger than 1 GB (refused without it).
    #[arg(long)]
    force: bool,
}

pub(super) fn sample(args: SampleArgs) -> anyhow::Result<ExitCode> {
    let typed = args.typed.warp()?;
    // What the warp is, parsed; its typed density (if any) runs once the device is open.
    let (source, n, seed, sampler) = match (&args.scene, &args.distribution) {
        _ if typed.is_some() => {
            if args.scene.is_some() || args.distribution.is_some() {
                bail!("--expr is the distribution: drop the distribution name or --scene");
            }
            (
                WarpSource::Flags(typed.expect("checked"), "--expr, --range: typed"),
                100_000,
                0,
                Sampler::Independent,
            )
        }
        (Some(path), _) => {
            if !args.params.is_empty() {
                bail!("--param sets a named distribution's parameters; a scene names its own in [warp]");
            }
            let scene = Scene::load(path)?;
            let (n, seed, sampler) = (scene.n, scene.seed, scene.sampler);
            (WarpSource::Scene(Box::new(scene)), n, seed, sampler)
        }
        (None, Some(distribution)) => (
            WarpSource::Flags(Warp::from_cli(distribution, &args.params)?, "typed"),
            100_000,
            0,
            Sampler::Independent,
        ),
        (None, None) => bail!("name a distribution or a --scene (see `warpscope list`)"),
    };
    let n = args.n.unwrap_or(n);
    let seed = args.seed.unwrap_or(seed);
    let sampler = args.sampler.unwrap_or(sampler);
    write_samples(&source, sampler, n, seed, &args.out, args.force)?;
    Ok(ExitCode::SUCCESS)
}

/// The most samples `sample` writes to one file.
pub(super) const MAX_EXPORT_SAMPLES: u64 = 1 << 32;

/// A file larger than this is written only with `--force`.
pub(super) const LARGE_FILE_BYTES: u64 = 1_000_000_000;

/// The size of `n` samples of `dims` coordinates as `format`: exact for .npy (f32 and a
/// header), about this for .csv (a value of f32's shortest round-trip text, 0.12345678, is
/// some ten characters with its separator).
fn file_bytes(format: crate::export::Format, n: u64, dims: u64) -> u64 {
    match format {
        crate::export::Format::Npy => 128 + n.saturating_mul(dims * 4),
        crate::export::Format::Csv => n.saturating_mul(dims * 10),
    }
}

/// The warp `sample` draws: from flags (with the flags to name in an error) or a scene.
pub(super) enum WarpSource {
    Flags(Warp, &'static str),
    Scene(Box<Scene>),
}

impl WarpSource {
    fn warp(&self) -> &Warp {
        match self {
            WarpSource::Flags(w, _) => w,
            WarpSource::Scene(s) => &s.warp,
        }
    }

    /// The warp with its typed density tabulated on `gpu`.
    fn realised(&self, gpu: &Gpu) -> anyhow::Result<Warp> {
        Ok(match self {
            WarpSource::Flags(w, flags) => crate::typed::pdf::tabulated(gpu, w).context(*flags)?,
            WarpSource::Scene(s) => s.realised(gpu)?.warp,
        })
    }
}

pub(super) fn write_samples(
    source: &WarpSource,
    sampler: Sampler,
    n: u64,
    seed: u32,
    out: &std::path::Path,
    force: bool,
) -> anyhow::Result<()> {
    let warp = source.warp();
    if n == 0 {
        bail!("-n/--samples must be at least 1");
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
    let format = crate::export::Format::from_path(out)?;
    let bytes = file_bytes(format, n, warp.dims() as u64);
    if bytes > LARGE_FILE_BYTES && !force {
        bail!(
            "-n {n}: {} would be {}{} (past 1 GB): add --force to write it, or take fewer samples",
            out.display(),
            if format == crate::export::Format::Csv { "about " } else { "" },
            super::eta::human_bytes(bytes)
        );
    }
    let gpu = Gpu::new()?;
    let warp = &source.realised(&gpu)?;
    // The export keeps the warp's coordinates only: the views' layout holds them.
    let pipeline = SamplePipeline::new(&gpu, SampleKernel::for_views(warp, sampler))?;
    let mut writer = SampleWriter::create(out, n, warp.dims() as usize)?;
    let what = format!("writing {n} samples ({}) to {}", super::eta::human_bytes(bytes), out.display());
    let mut eta = Eta::new(what, n, "samples");
    pipeline.generate_all(&gpu, n, seed, |first, batch| -> anyhow::Result<()> {
        writer.write(batch)?;
        eta.update(first + batch.len() as u64);
        Ok(())
    })?;
    eta.finish();
    writer.finish()?;
    eprintln!(
        "wrote {n} samples of {} ({} sampler, seed {seed}) to {}",
        warp.describe(),
        sampler.name(),
        out.display()
    );
    Ok(())
}
