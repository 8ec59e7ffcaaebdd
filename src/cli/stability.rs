//! `warpscope stability`: the f32 error of each form of a warp's formula along xi.

use super::require_png;
use crate::figure::render::write_png;
use crate::gpu::Gpu;
use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct StabilityArgs {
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

pub(super) fn stability(args: StabilityArgs) -> anyhow::Result<ExitCode> {
    use crate::figure::reports::ladder_figure;
    use crate::stability::{LADDER_WARPS, ladder, ladder_table, measure_ladder};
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
