//! Timing: the best of runs in a turn, and two sides timed in alternating turns.

use super::BenchError;
use std::time::{Duration, Instant};

/// Runs `f` once to warm up, then until `budget` has passed (at least twice), returning
/// the best seconds per run.
pub(super) fn best_time(budget: Duration, mut f: impl FnMut()) -> f64 {
    f();
    best_run(budget, 2, f)
}

/// Turns of the tables that time the GPU against the CPU baseline: each side is timed once
/// a turn, right after the other. A row's ratio is the median of its turns' ratios and
/// each side's rate its best turn's, so a slow spell of the machine (seconds long on a
/// shared machine) falls on both sides of a turn alike and on few turns.
pub const TURNS: u32 = 5;

/// Runs `f` (already warmed up) until `turn` has passed, at least `min_runs` times: the
/// best seconds of a run.
pub(super) fn best_run(turn: Duration, min_runs: u32, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut runs = 0;
    while runs < min_runs || start.elapsed() < turn {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    best
}

pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The rates of two sides timed in turns, `rates[turn] = [gpu, cpu]`: each side's best
/// rate and the median of the turns' ratios of the first to the second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paired {
    pub gpu: f64,
    pub cpu: f64,
    pub ratio: f64,
}

impl Paired {
    pub fn from_turns(rates: &[[f64; 2]]) -> Paired {
        Paired {
            gpu: rates.iter().map(|r| r[0]).fold(0.0, f64::max),
            cpu: rates.iter().map(|r| r[1]).fold(0.0, f64::max),
            ratio: median(rates.iter().map(|r| r[0] / r[1]).collect()),
        }
    }
}

/// Times `gpu` and `cpu` (each returning a rate) in [`TURNS`] turns, one after the other.
pub(super) fn in_turns(
    mut gpu: impl FnMut() -> Result<f64, BenchError>,
    mut cpu: impl FnMut() -> f64,
) -> Result<Paired, BenchError> {
    let rates = (0..TURNS).map(|_| Ok([gpu()?, cpu()])).collect::<Result<Vec<_>, BenchError>>()?;
    Ok(Paired::from_turns(&rates))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_turns_take_each_sides_best_and_the_median_ratio() {
        let p = Paired::from_turns(&[[2.0, 1.0], [1.0, 2.0], [4.0, 1.0]]);
        assert_eq!(p, Paired { gpu: 4.0, cpu: 2.0, ratio: 2.0 });
        // One turn whose GPU side fell on a quiet spell leaves the median ratio at 1, where
        // the ratio of the bests would read 10 / 3.
        let p = Paired::from_turns(&[[3.0, 3.0], [10.0, 3.0], [3.0, 3.0]]);
        assert_eq!((p.gpu / p.cpu, p.ratio), (10.0 / 3.0, 1.0));
    }
}
