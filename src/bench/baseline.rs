//! The CPU baseline: each warp's distribution drawn as a Rust user would write it, with
//! rand, rand_distr and rayon, into records of the GPU's layout. Apart from the warps'
//! WGSL and their CPU twin on purpose: it is what the GPU is measured against.

use super::timing::best_run;
use crate::warp::Warp;
use crate::warp::{
    Cosine, CosineHemisphere, Discrete, DiskConcentric, Exponential, Hemisphere, Linear, Sphere, Tabulated,
    Uniform,
};
use rand::{Rng, SeedableRng};
use rand_distr::Distribution;
use rayon::prelude::*;
use std::time::Duration;

/// The first K of a sample's (x, y, z, pdf): what the GPU stores for the same warp.
fn pack<const K: usize>(s: [f32; 4]) -> [f32; K] {
    std::array::from_fn(|i| s[i])
}

/// The same distribution drawn on the CPU with rayon into records of the GPU's layout
/// (x, y, z, pdf or x, y), each chunk with its own seeded SmallRng, through rand_distr
/// where it has the distribution.
fn cpu_fill<const K: usize>(warp: &Warp, out: &mut [[f32; K]]) {
    const CHUNK: usize = 1 << 16;
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, chunk)| {
        let mut rng = rand::rngs::SmallRng::seed_from_u64(c as u64);
        match warp {
            Warp::Uniform(Uniform { a, b }) => {
                let d = rand_distr::Uniform::new(*a as f32, *b as f32).expect("a < b");
                let p = 1.0 / (*b - *a) as f32;
                chunk.iter_mut().for_each(|s| *s = pack([d.sample(&mut rng), 0.0, 0.0, p]));
            }
            Warp::Exponential(Exponential { lambda }) => {
                let l = *lambda as f32;
                let d = rand_distr::Exp::new(l).expect("lambda > 0");
                chunk.iter_mut().for_each(|s| {
                    let x = d.sample(&mut rng);
                    *s = pack([x, 0.0, 0.0, l * (-l * x).exp()])
                });
            }
            Warp::Linear(Linear { a, b, .. }) => {
                let (a2, range) = ((a * a) as f32, (b * b - a * a) as f32);
                chunk.iter_mut().for_each(|s| {
                    let x = (a2 + rng.random::<f32>() * range).sqrt();
                    *s = pack([x, 0.0, 0.0, 2.0 * x / range])
                });
            }
            Warp::Cosine(Cosine) => chunk.iter_mut().for_each(|s| {
                let x = rng.random::<f32>().asin();
                *s = pack([x, 0.0, 0.0, x.cos()])
            }),
            Warp::Discrete(Discrete { weights, first }) => {
                let d = rand_distr::weighted::WeightedIndex::new(weights).expect("valid weights");
                let total: f64 = weights.iter().sum();
                chunk.iter_mut().for_each(|s| {
                    let k = d.sample(&mut rng);
                    *s = pack([k as f32 + *first as f32, 0.0, 0.0, (weights[k] / total) as f32])
                });
            }
            Warp::Tabulated(Tabulated { .. }) => {
                // A user would tabulate once and search: WeightedIndex over the bin masses.
                let masses = warp_masses(warp);
                let d = rand_distr::weighted::WeightedIndex::new(&masses).expect("valid table");
                let Warp::Tabulated(Tabulated { a, b, bins, .. }) = warp else { unreachable!() };
                let width = ((b - a) / *bins as f64) as f32;
                chunk.iter_mut().for_each(|s| {
                    let k = d.sample(&mut rng);
                    let x = *a as f32 + (k as f32 + rng.random::<f32>()) * width;
                    *s = pack([x, 0.0, 0.0, masses[k] as f32 / width])
                });
            }
            Warp::DiskConcentric(DiskConcentric) | Warp::DiskPolar(_) => chunk.iter_mut().for_each(|s| {
                let [x, y]: [f32; 2] = rand_distr::UnitDisc.sample(&mut rng);
                *s = pack([x, y, 0.0, std::f32::consts::FRAC_1_PI])
            }),
            Warp::Sphere(Sphere) | Warp::Hemisphere(Hemisphere) => chunk.iter_mut().for_each(|s| {
                let [x, y, z]: [f32; 3] = rand_distr::UnitSphere.sample(&mut rng);
                *s = pack([x, y, z, 0.25 * std::f32::consts::FRAC_1_PI])
            }),
            Warp::CosineHemisphere(CosineHemisphere) => chunk.iter_mut().for_each(|s| {
                let [x, y]: [f32; 2] = rand_distr::UnitDisc.sample(&mut rng);
                let z = (1.0 - x * x - y * y).max(0.0).sqrt();
                *s = pack([x, y, z, z * std::f32::consts::FRAC_1_PI])
            }),
            Warp::Product(_) => unreachable!("not benchmarked"),
        }
    });
}

fn warp_masses(warp: &Warp) -> Vec<f64> {
    match warp {
        Warp::Tabulated(Tabulated { density: crate::warp::Density::Builtin(f), a, b, bins }) => {
            crate::warp::tabulate(*f, *a, *b, *bins).expect("validated warp")
        }
        Warp::Tabulated(Tabulated { density: crate::warp::Density::Typed(t), .. }) => {
            t.tabulation.as_ref().map_or_else(Vec::new, |t| t.masses.clone())
        }
        _ => unreachable!("tables only"),
    }
}

/// The baseline's samples/s filling n records of K floats: a closure timing one turn of
/// `turn` (warmed up first).
pub(super) fn cpu_fill_turns<const K: usize>(
    warp: &Warp,
    n: usize,
    turn: Duration,
) -> impl FnMut() -> f64 + '_ {
    let mut out = vec![[0.0f32; K]; n];
    cpu_fill(warp, &mut out);
    move || {
        let seconds = best_run(turn, 1, || cpu_fill(warp, &mut out));
        std::hint::black_box(&out);
        n as f64 / seconds
    }
}
