//! Scene files (`assets/scenes/*.toml`): what to sample and which views to draw. A scene
//! names only what it uses; everything else takes its default.

mod builtin;
mod file;
mod spans;

pub use builtin::{BUILTIN_SCENES, DEFAULT_SCENE};
pub use file::{MAX_FILE_BYTES, read_text};
pub use spans::{line_column, toml_error};

use crate::integrate::integrands::Integrand;
use crate::integrate::method::Method;
use crate::sampling::Sampler;
use crate::warp::Warp;
use crate::warp::{Discrete, Tabulated};
use serde::Deserialize;
use thiserror::Error;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// Samples as points: (x, xi) for 1D warps, (x, y) for 2D, projected for 3D.
    Points,
    /// Histogram of a 1D warp's samples with the analytic pdf over it.
    Histogram,
    /// The lecture's comparison: histograms of xi, a standard-library sampler, the warp.
    Histograms,
    /// A regular grid of xi warped, cells shaded by the area change 1/p.
    Grid,
    /// An integration scene's 1D integrand with samples marked at (x, f(x)), coloured by
    /// their weight 1/p: the rationale behind dividing by p.
    Weights,
    /// A typed density's hand-derived inverse CDF against the numerical one, checked.
    Inverse,
    /// The stability ladder of the warp's formula: each of its forms in f32 against f64,
    /// near xi = 0 and near xi = 1.
    Stability,
    /// A hemisphere integrand seen from above, shaded by L cos(theta), with the samples.
    Radiance,
    /// The curse of dimensionality: error against dimension at a fixed budget for a grid,
    /// Monte Carlo and quasi-Monte Carlo (product-cos integrands).
    Dimensions,
    /// The area under a 1D integrand by n = N rectangles (the midpoint rule), and F(b) - F(a).
    Rectangles,
    /// The same area by trapezoids.
    Trapezoids,
    /// P(a <= X <= b) = P(b) - P(a): the pdf shaded over the scene's interval, the CDF
    /// beside it, and the share of samples that fell there.
    Probability,
    /// The expected value and variance of the warp's distribution against the sample mean
    /// and variance of its samples, live.
    Moments,
    /// The estimator as a random variable: histograms of F_N over many seeds at three N,
    /// centred on the integral and narrowing like sqrt(Var[f/p] / N).
    Estimator,
    /// Segments of width 0.01: how many samples of p fall in each (N p dx), and the weight
    /// 1/p that turns their count back into the segment's width.
    Segments,
    /// The lecture's motivation: a ground plane under a sky, a sun and a ball, each pixel
    /// the hemisphere estimator of its irradiance from n directions, uniform and by the
    /// scene's warp, beside each pixel's error against directions a pixel.
    Image,
    /// Many repeated runs' 95% intervals stacked, those that miss the integral marked, the
    /// share that covers it, for each Monte Carlo method.
    Intervals,
    /// Each chi-square cell's residual (O - E) / sqrt(E) as a diverging map: where a wrong
    /// warp is wrong.
    Residuals,
}

impl View {
    /// Whether this view can draw a scene's warp (and its integration), or why not.
    pub fn fits(self, warp: &Warp, integration: Option<&IntegrationSpec>) -> Result<(), String> {
        match self {
            View::Histogram | View::Histograms if !warp.is_1d() => Err(format!(
                "the {} view needs a 1D warp, and {} is {}D",
                self.name(),
                warp.name(),
                warp.dims()
            )),
            View::Weights => {
                let one_d_integrand = integration.is_some_and(|i| {
                    matches!(
                        i.integrand.domain(),
                        crate::integrate::integrands::IntegrationDomain::Interval { .. }
                    )
                });
                if one_d_integrand && warp.is_1d() {
                    Ok(())
                } else {
                    Err("the weights view needs an [integrate] section with a 1D integrand and pdf".into())
                }
            }
            View::Grid if warp.dims() == 3 => {
                Err(format!("the grid view draws 1D and 2D warps, not {}", warp.name()))
            }
            View::Inverse
                if !matches!(
                    warp,
                    Warp::Tabulated(Tabulated { density: crate::warp::Density::Typed(_), .. })
                ) =>
            {
                Err("the inverse view needs a typed warp (distribution = \"typed\")".into())
            }
            View::Radiance
                if !integration.is_some_and(|i| {
                    i.integrand.domain() == crate::integrate::integrands::IntegrationDomain::Hemisphere
                }) =>
            {
                Err("the radiance view needs an [integrate] section over the hemisphere".into())
            }
            View::Dimensions
                if !integration.is_some_and(|i| {
                    matches!(i.integrand, crate::integrate::integrands::Integrand::ProductCos { .. })
                }) =>
            {
                Err("the dimensions view needs an [integrate] section with integrand = \"product-cos\""
                    .into())
            }
            View::Rectangles | View::Trapezoids
                if !integration.is_some_and(|i| {
                    matches!(
                        i.integrand.domain(),
                        crate::integrate::integrands::IntegrationDomain::Interval { .. }
                    )
                }) =>
            {
                Err(format!("the {} view needs an [integrate] section with a 1D integrand", self.name()))
            }
            View::Estimator if integration.is_none() => {
                Err("the estimator view needs an [integrate] section".into())
            }
            View::Intervals
                if !integration.is_some_and(|i| i.methods.iter().any(|m| !m.estimator.is_quadrature())) =>
            {
                Err("the intervals view needs an [integrate] section with a Monte Carlo method".into())
            }
            View::Probability | View::Moments | View::Segments
                if !warp.is_1d()
                    || matches!(warp, Warp::Discrete(Discrete { .. })) && self != View::Moments =>
            {
                Err(format!("the {} view needs a 1D warp", self.name()))
            }
            View::Residuals
                if !matches!(
                    warp.domain(),
                    crate::warp::Domain::Disk
                        | crate::warp::Domain::Sphere
                        | crate::warp::Domain::Hemisphere
                        | crate::warp::Domain::Rect(..)
                ) =>
            {
                Err(format!(
                    "the residuals view maps the cells of a 2D or spherical warp, not {}",
                    warp.name()
                ))
            }
            View::Image if warp.domain() != crate::warp::Domain::Hemisphere => {
                Err(format!("the image view draws directions over the hemisphere, not {}", warp.name()))
            }
            View::Stability if crate::stability::ladder_for(warp).is_none() => Err(format!(
                "the stability view has ladders for {}, not {}",
                crate::stability::LADDER_WARPS.join(", "),
                warp.describe()
            )),
            _ => Ok(()),
        }
    }

    pub const ALL: [View; 18] = [
        View::Points,
        View::Histogram,
        View::Histograms,
        View::Grid,
        View::Weights,
        View::Inverse,
        View::Stability,
        View::Radiance,
        View::Dimensions,
        View::Rectangles,
        View::Trapezoids,
        View::Probability,
        View::Moments,
        View::Estimator,
        View::Segments,
        View::Image,
        View::Intervals,
        View::Residuals,
    ];

    pub fn name(self) -> &'static str {
        match self {
            View::Points => "points",
            View::Histogram => "histogram",
            View::Histograms => "histograms",
            View::Grid => "grid",
            View::Weights => "weights",
            View::Inverse => "inverse",
            View::Stability => "stability",
            View::Radiance => "radiance",
            View::Dimensions => "dimensions",
            View::Rectangles => "rectangles",
            View::Trapezoids => "trapezoids",
            View::Probability => "probability",
            View::Moments => "moments",
            View::Estimator => "estimator",
            View::Segments => "segments",
            View::Image => "image",
            View::Intervals => "intervals",
            View::Residuals => "residuals",
        }
    }
}

/// The integration a scene sets up: one integrand, the methods compared on it.
#[derive(Clone, Debug)]
pub struct IntegrationSpec {
    pub integrand: Integrand,
    /// Largest N: `integrate` uses it, convergence charts go up to it.
    pub samples: u64,
    /// Independent seeds behind each point of a convergence chart.
    pub seeds: u32,
    pub methods: Vec<Method>,
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub title: String,
    pub caption: String,
    pub n: u64,
    pub seed: u32,
    pub sampler: Sampler,
    pub views: Vec<View>,
    pub warp: Warp,
    /// A hand-derived inverse CDF of a typed warp (WGSL), checked by the inverse view.
    pub inverse: Option<String>,
    /// The range [a, b] the probability view shades, the segments view reports on and the
    /// rectangles and trapezoids views draw.
    pub interval: Option<(f64, f64)>,
    pub integration: Option<IntegrationSpec>,
    /// Where the scene was read from, for the errors that running it can raise.
    pub origin: Origin,
}

/// A scene's file and the places in it that realising the scene can find fault with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Origin {
    pub path: String,
    /// (line, column) of the warp's typed f (else its [warp] table), the typed integrand's f,
    /// and each method.
    pub warp: (usize, usize),
    pub integrand: (usize, usize),
    pub methods: Vec<(usize, usize)>,
    /// The title was made from the warp (it then says c once the density is tabulated).
    pub derived_title: bool,
}

#[derive(Debug, Error)]
pub enum SceneError {
    #[error("{path}:{line}:{column}: {message}")]
    Parse { path: String, line: usize, column: usize, message: String },
    #[error("cannot read scene {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("no built-in scene '{name}'; built-in scenes: {valid}")]
    UnknownBuiltin { name: String, valid: String },
    #[error("{path}:{line}:{column}: {context}{source}")]
    Realise {
        path: String,
        line: usize,
        column: usize,
        context: String,
        source: Box<crate::typed::TypedError>,
    },
    #[error("{0}")]
    Gpu(#[from] crate::gpu::GpuError),
}

/// Most samples a scene may draw at once.
pub const MAX_SCENE_SAMPLES: u64 = 1 << 24;

impl IntegrationSpec {
    /// Every method's sampler can index `samples` samples.
    pub fn check_samples(&self) -> Result<(), String> {
        match self
            .methods
            .iter()
            .find(|m| !m.estimator.is_quadrature() && self.samples > m.sampler.max_count())
        {
            Some(m) => Err(format!(
                "samples = {}: the {} sampler indexes 32-bit, at most {}",
                self.samples,
                m.sampler.name(),
                m.sampler.max_count()
            )),
            None => Ok(()),
        }
    }
}

impl Scene {
    /// Runs what the scene's typed functions need on `gpu`: a typed density tabulated, a
    /// typed integrand scanned, each checked there (f finite, >= 0 for a density, not all
    /// zero, loops that end). Parsing does no GPU work; everything that samples, draws or
    /// integrates a scene takes it realised. Repeated calls cost nothing.
    pub fn realise(&mut self, gpu: &crate::gpu::Gpu) -> Result<(), SceneError> {
        *self = gpu.block_on(self.realised_async(gpu))?;
        Ok(())
    }

    /// [`Scene::realised`] as a future, ready once every typed function's run has been
    /// read back (a browser's window drives it a frame at a time).
    pub async fn realised_async(&self, gpu: &crate::gpu::Gpu) -> Result<Scene, SceneError> {
        let mut scene = self.clone();
        let origin = &self.origin;
        let failed = |(line, column): (usize, usize), context: String| {
            let path = origin.path.clone();
            move |source| SceneError::Realise { path, line, column, context, source: Box::new(source) }
        };
        let warp = crate::typed::pdf::tabulated_async(gpu, &self.warp)
            .await
            .map_err(failed(origin.warp, "typed: ".into()))?;
        let integration = match &self.integration {
            None => None,
            Some(spec) => {
                let integrand =
                    spec.integrand.realised(gpu).await.map_err(failed(origin.integrand, String::new()))?;
                let mut methods = Vec::new();
                for (k, m) in spec.methods.iter().enumerate() {
                    let at = origin.methods.get(k).copied().unwrap_or(origin.integrand);
                    let method = m.realised(gpu).await;
                    methods.push(method.map_err(failed(at, format!("method {}: typed: ", k + 1)))?);
                }
                Some(IntegrationSpec { integrand, methods, ..spec.clone() })
            }
        };
        if self.origin.derived_title {
            scene.title = warp.describe();
        }
        scene.warp = warp;
        scene.integration = integration;
        Ok(scene)
    }

    /// [`Scene::realise`] on a copy.
    pub fn realised(&self, gpu: &crate::gpu::Gpu) -> Result<Scene, SceneError> {
        let mut scene = self.clone();
        scene.realise(gpu)?;
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_scene_parses() {
        // Typed scenes too: parsing runs no WGSL (Scene::realise does, on a GPU).
        for (name, _) in BUILTIN_SCENES {
            Scene::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn errors_point_at_the_line() {
        let err = Scene::parse("s.toml", "n = 10\n[warp]\ndistribution = \"exponential\"\nlambda = -1\n")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("s.toml:4:1:"), "{err}");
        assert!(err.contains("lambda"), "{err}");
        let err = Scene::parse("s.toml", "n = 10\nbogus = 1\n[warp]\ndistribution = \"uniform\"\n")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("s.toml:2:1:"), "{err}");
        let big = "[integrate]\nintegrand = \"cos\"\nsamples = 8589934592\n[[integrate.methods]]\nestimator = \"uniform\"\nsampler = \"sobol\"\n";
        let err = Scene::parse("s.toml", big).unwrap_err().to_string();
        assert!(err.contains("32-bit"), "{err}");
        let err = Scene::parse("s.toml", "n = [\n").unwrap_err().to_string();
        assert!(err.starts_with("s.toml:"), "{err}");
        // A string opened as `"""` by mistake runs to the end of the file: its opening is named.
        let unclosed =
            "title = \"t\"\ncaption = \"\"\"\" runs\"\nn = 10\n[warp]\ndistribution = \"uniform\"\n";
        let err = Scene::parse("s.toml", unclosed).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:2:11:") && err.contains("never closed"), "{err}");
    }
}
