//! `warpscope render`: a scene's figure as a PNG, headless.

use super::eta::Eta;
use super::{parse_count, require_png};
use crate::figure::render::{MeshPipeline, check_size, scene_metadata, write_png};
use crate::gpu::Gpu;
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::session::{Ladders, Session, render_session};
use anyhow::bail;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct RenderArgs {
    /// Scene file (.toml) or built-in scene name (see `warpscope list`).
    pub(super) scene: String,
    /// Output PNG file.
    #[arg(long, short = 'o')]
    pub(super) out: PathBuf,
    #[arg(long, default_value_t = 1600)]
    pub(super) width: u32,
    #[arg(long, default_value_t = 900)]
    pub(super) height: u32,
    /// Override the scene's seed.
    #[arg(long, allow_negative_numbers = true)]
    pub(super) seed: Option<u32>,
    /// Override the scene's sample count.
    #[arg(long = "samples", short = 'n', alias = "n", value_parser = parse_count)]
    pub(super) n: Option<u64>,
    /// Override the scene's sampler.
    #[arg(long, value_enum)]
    pub(super) sampler: Option<Sampler>,
}

pub(super) fn render(args: RenderArgs) -> anyhow::Result<ExitCode> {
    let mut scene = Scene::load(&args.scene)?;
    if let Some(seed) = args.seed {
        scene.seed = seed;
    }
    if let Some(n) = args.n {
        if n == 0 || n > crate::scene::MAX_SCENE_SAMPLES {
            bail!("-n/--samples must be from 1 to {} for a figure", crate::scene::MAX_SCENE_SAMPLES);
        }
        scene.n = n;
    }
    if let Some(sampler) = args.sampler {
        scene.sampler = sampler;
    }
    require_png("--out", &args.out, "figures")?;
    check_size(args.width, args.height)?;
    let gpu = Gpu::new()?;
    scene.realise(&gpu)?;
    // A scene whose integrations take billions of samples says how long it will take.
    let mut session = Session::new(&gpu, scene.clone(), &Ladders::default(), false)?;
    let mut eta = Eta::new(format!("rendering {}", scene.name), session.progress().1, "samples");
    session.settle(&gpu, |done, total| eta.update_of(done, total))?;
    eta.finish();
    let figure = render_session(&gpu, &session, args.width, args.height, MeshPipeline::Own)?;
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
