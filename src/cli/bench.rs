//! `warpscope bench`: GPU throughput against a CPU baseline measured in the same run.

use super::*;

#[derive(clap::Args)]
pub(super) struct BenchArgs {
    #[arg(long, value_enum, default_value = "independent")]
    sampler: Sampler,
    /// Seconds spent timing each side of each warp.
    #[arg(long, default_value_t = 1.0)]
    seconds: f64,
    /// Print the rows as JSON.
    #[arg(long)]
    json: bool,
}

pub(super) fn bench(args: BenchArgs) -> anyhow::Result<ExitCode> {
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
