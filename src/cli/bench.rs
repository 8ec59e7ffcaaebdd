//! `warpscope bench`: GPU throughput against a CPU baseline measured in the same run.

use crate::gpu::Gpu;
use crate::sampling::Sampler;
use anyhow::bail;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct BenchArgs {
    #[arg(long, value_enum, default_value = "independent")]
    sampler: Sampler,
    /// Seconds spent timing each side of each row (GPU and CPU baseline, in turns).
    #[arg(long, default_value_t = 1.0)]
    seconds: f64,
    /// Seconds each method of the time-to-accuracy table may measure for (0 skips the
    /// table); beyond, times are extrapolated and marked ~.
    #[arg(long, default_value_t = 10.0)]
    accuracy_seconds: f64,
    /// The tables to measure, comma-separated (all by default).
    #[arg(long, value_enum, value_delimiter = ',')]
    tables: Vec<Table>,
    /// Print the rows as JSON.
    #[arg(long)]
    json: bool,
}

/// The tables of `bench`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Table {
    /// Every warp with --sampler, against rand + rayon.
    Warps,
    /// The integration kernels, against rand + rayon.
    Integration,
    /// Every sampler against the independent one.
    Samplers,
    /// Time to a relative error (as long as --accuracy-seconds allows).
    Accuracy,
}

pub(super) fn bench(args: BenchArgs) -> anyhow::Result<ExitCode> {
    // A timing shorter than the least is the clock's resolution and a dispatch's overhead,
    // not the GPU's rate; and a budget below one batch would still run a batch a row.
    if !(MIN_SECONDS..=600.0).contains(&args.seconds) {
        bail!(
            "--seconds must be from {MIN_SECONDS} to 600: a shorter timing measures the clock, not the GPU"
        );
    }
    if !(args.accuracy_seconds == 0.0 || (MIN_SECONDS..=600.0).contains(&args.accuracy_seconds)) {
        bail!("--accuracy-seconds must be 0 (no table) or from {MIN_SECONDS} to 600");
    }
    let wants = |t: Table| args.tables.is_empty() || args.tables.contains(&t);
    let gpu = Gpu::new()?;
    let budget = std::time::Duration::from_secs_f64(args.seconds);
    if !args.json {
        println!("adapter: {}", gpu.describe());
        println!(
            "batch: {} samples per dispatch; CPU baseline: rand + rand_distr on {} rayon threads",
            crate::gpu::sampling::max_batch(&gpu).min(1 << 24),
            rayon::current_num_threads()
        );
    }
    let mut rows = Vec::new();
    if wants(Table::Warps) {
        if !args.json {
            println!("\n{:<20} {:>16} {:>16} {:>9}", "warp", "GPU samples/s", "CPU samples/s", "GPU/CPU");
        }
        rows = crate::bench::run(&gpu, args.sampler, budget, |r| {
            if !args.json {
                println!(
                    "{:<20} {:>16.3e} {:>16.3e} {:>8.2}x",
                    r.warp, r.gpu_samples_per_s, r.cpu_samples_per_s, r.ratio
                );
            }
        })?;
    }
    let mut integration = Vec::new();
    if wants(Table::Integration) {
        if !args.json {
            println!("\nintegration kernels (sum of f/p, nothing written per sample):");
            println!(
                "{:<58} {:>12} {:>12} {:>9}",
                "integrand / method", "GPU samp/s", "CPU samp/s", "GPU/CPU"
            );
        }
        integration = crate::bench::run_integration(&gpu, budget, |r| {
            if !args.json {
                println!(
                    "{:<58} {:>12.3e} {:>12.3e} {:>8.2}x",
                    r.method, r.gpu_samples_per_s, r.cpu_samples_per_s, r.ratio
                );
            }
        })?;
    }
    let mut bare_loop = None;
    if wants(Table::Integration) {
        let row = crate::bench::bare_loop_row(&gpu, BARE_LOOP_SAMPLES, BARE_LOOP_TURNS)?;
        if !args.json {
            println!(
                "bare loop of the kernel's shape (a hash, a plain sum), {BARE_LOOP_TURNS} turns of {:.3e} points: {:.3e} samples/s; the quarter circle's kernel {:.3e}, {:.2} of it",
                row.samples as f64, row.bare_samples_per_s, row.kernel_samples_per_s, row.ratio
            );
        }
        bare_loop = Some(row);
    }
    let mut samplers = Vec::new();
    if wants(Table::Samplers) && !args.json {
        println!(
            "\nsamplers (samples/s of the independent sampler, the others as a ratio to it, timed in turns):"
        );
        let names: Vec<String> = Sampler::ALL.iter().map(|s| format!("{:>16}", s.name())).collect();
        println!("{:<28}{}", "workload", names.join(""));
    }
    if wants(Table::Samplers) {
        samplers = crate::bench::run_samplers(&gpu, budget, |rows| {
            if !args.json {
                let cells: Vec<String> = rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| {
                        if i == 0 {
                            format!("{:>16.3e}", r.samples_per_s)
                        } else {
                            format!("{:>15.2}x", r.ratio_to_independent)
                        }
                    })
                    .collect();
                println!("{:<28}{}", rows[0].workload, cells.join(""));
            }
        })?;
    }
    let accuracy = if args.accuracy_seconds > 0.0 && wants(Table::Accuracy) {
        if !args.json {
            print_accuracy_header(crate::bench::ACCURACY_SEEDS, args.accuracy_seconds);
        }
        let budget = std::time::Duration::from_secs_f64(args.accuracy_seconds);
        crate::bench::time_to_accuracy(&gpu, budget, |row| {
            if !args.json {
                println!("{}", accuracy_line(row));
            }
        })?
    } else {
        Vec::new()
    };
    if !args.json && !accuracy.is_empty() {
        println!(
            "(CPU baseline: plain Monte Carlo by rand + rayon, cosine-weighted on the hemisphere, its error measured at 2^22 samples and carried along N^-1/2)"
        );
    }
    if args.json {
        use crate::gpu::sampling as warp_kernel;
        use crate::integrate::kernel as integration_kernel;
        let json = serde_json::json!({
            "adapter": gpu.describe(),
            "driver": format!("{} {}", gpu.info.driver, gpu.info.driver_info),
            "warp_kernel": {
                "workgroup_size": warp_kernel::WORKGROUP_SIZE,
                "samples_per_invocation": warp_kernel::SAMPLES_PER_INVOCATION,
            },
            "integration_kernel": {
                "workgroup_size": integration_kernel::WORKGROUP_SIZE,
                "samples_per_invocation": integration_kernel::SAMPLES_PER_INVOCATION,
            },
            "warps": rows,
            "integration": integration,
            "bare_loop": bare_loop,
            "samplers": samplers,
            "time_to_accuracy": accuracy,
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
    }
    Ok(ExitCode::SUCCESS)
}

/// The shortest timing budget a row takes.
const MIN_SECONDS: f64 = 0.01;

/// Points and turns of the bare-loop comparison after the integration table.
const BARE_LOOP_SAMPLES: u32 = 1 << 27;
const BARE_LOOP_TURNS: u32 = 5;

fn print_accuracy_header(seeds: u32, seconds: f64) {
    println!(
        "\ntime to a relative error of 1e-3, 1e-4, 1e-6 (RMSE over {seeds} runs, each method measured for up to {seconds} s; ~ extrapolated along the fitted rate):"
    );
    println!(
        "{:<18} {:<40} {:>6} {:>11} {:>11} {:>11}",
        "integrand", "method", "rate", "1e-3", "1e-4", "1e-6"
    );
}

/// A duration as a table shows it: ns to hours, ~ where extrapolated, "never" where the
/// errors measured stopped falling.
fn duration_cell(t: &crate::bench::TimeToTarget) -> String {
    let Some(s) = t.seconds else { return "never".into() };
    let mark = if t.measured { "" } else { "~" };
    let text = match s {
        s if s < 1e-3 => format!("{:.0} us", s * 1e6),
        s if s < 1.0 => format!("{:.1} ms", s * 1e3),
        s if s < 120.0 => format!("{s:.2} s"),
        s if s < 7200.0 => format!("{:.1} min", s / 60.0),
        s if s < 2.0 * 86400.0 => format!("{:.1} h", s / 3600.0),
        s if s < 365.0 * 86400.0 => format!("{:.0} days", s / 86400.0),
        s if s < 1000.0 * 365.0 * 86400.0 => format!("{:.0} years", s / (365.0 * 86400.0)),
        s => format!("{:.0e} years", s / (365.0 * 86400.0)),
    };
    format!("{mark}{text}")
}

fn accuracy_line(row: &crate::bench::AccuracyRow) -> String {
    let rate = row.rate.map_or("-".to_string(), |r| format!("{r:.2}"));
    let cells: Vec<String> = row.targets.iter().map(duration_cell).collect();
    format!(
        "{:<18} {:<40} {:>6} {:>11} {:>11} {:>11}",
        row.integrand, row.method, rate, cells[0], cells[1], cells[2]
    )
}
