//! Canonical random numbers in [0,1)^d: the counter-based generator and the samplers
//! built on it. CPU mirrors of `shaders/lib/rng.wgsl` and `shaders/lib/samplers.wgsl`.

pub mod halton;
pub mod rng;
pub mod samplers;
pub mod sobol;

pub use samplers::{Sampler, SamplerConfig};
