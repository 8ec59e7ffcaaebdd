//! Scene files (`assets/scenes/*.toml`): what to sample and which views to draw. A scene
//! names only what it uses; everything else takes its default.

use crate::integrate::integrand::{Integrand, IntegrandError, MAX_DIM};
use crate::integrate::method::{Estimator, Method, MethodError};
use crate::sampling::Sampler;
use crate::warp::{Warp, WarpError};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

/// The scenes shipped with warpscope, embedded so they work from any directory.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    ("exponential", include_str!("../assets/scenes/exponential.toml")),
    ("inversion", include_str!("../assets/scenes/inversion.toml")),
    ("asin-2d", include_str!("../assets/scenes/asin-2d.toml")),
    ("sqrt-2d", include_str!("../assets/scenes/sqrt-2d.toml")),
    ("range-unnormalized", include_str!("../assets/scenes/range-unnormalized.toml")),
    ("range-normalized", include_str!("../assets/scenes/range-normalized.toml")),
    ("grid-linear", include_str!("../assets/scenes/grid-linear.toml")),
    ("grid-linear-2d", include_str!("../assets/scenes/grid-linear-2d.toml")),
    ("dice", include_str!("../assets/scenes/dice.toml")),
    ("disk", include_str!("../assets/scenes/disk.toml")),
    ("cosine-hemisphere", include_str!("../assets/scenes/cosine-hemisphere.toml")),
    ("quarter-circle", include_str!("../assets/scenes/quarter-circle.toml")),
    ("importance-sky", include_str!("../assets/scenes/importance-sky.toml")),
    ("importance", include_str!("../assets/scenes/importance.toml")),
    ("hard-shadow", include_str!("../assets/scenes/hard-shadow.toml")),
    ("importance-1d", include_str!("../assets/scenes/importance-1d.toml")),
    ("curse", include_str!("../assets/scenes/curse.toml")),
    ("derive-inverse", include_str!("../assets/scenes/derive-inverse.toml")),
    ("typed-integrand", include_str!("../assets/scenes/typed-integrand.toml")),
    ("stability", include_str!("../assets/scenes/stability.toml")),
    ("area", include_str!("../assets/scenes/area.toml")),
    ("range-probability", include_str!("../assets/scenes/range-probability.toml")),
    ("moments", include_str!("../assets/scenes/moments.toml")),
    ("estimator", include_str!("../assets/scenes/estimator.toml")),
    ("segments", include_str!("../assets/scenes/segments.toml")),
    ("aliasing", include_str!("../assets/scenes/aliasing.toml")),
];

/// The scene `cargo run --release` shows.
pub const DEFAULT_SCENE: &str = "exponential";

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
                        crate::integrate::integrand::IntegrationDomain::Interval { .. }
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
                if !matches!(warp, Warp::Tabulated { density: crate::warp::Density::Typed(_), .. }) =>
            {
                Err("the inverse view needs a typed warp (distribution = \"typed\")".into())
            }
            View::Radiance
                if !integration.is_some_and(|i| {
                    i.integrand.domain() == crate::integrate::integrand::IntegrationDomain::Hemisphere
                }) =>
            {
                Err("the radiance view needs an [integrate] section over the hemisphere".into())
            }
            View::Dimensions
                if !integration.is_some_and(|i| {
                    matches!(i.integrand, crate::integrate::integrand::Integrand::ProductCos { .. })
                }) =>
            {
                Err("the dimensions view needs an [integrate] section with integrand = \"product-cos\""
                    .into())
            }
            View::Rectangles | View::Trapezoids
                if !integration.is_some_and(|i| {
                    matches!(
                        i.integrand.domain(),
                        crate::integrate::integrand::IntegrationDomain::Interval { .. }
                    )
                }) =>
            {
                Err(format!("the {} view needs an [integrate] section with a 1D integrand", self.name()))
            }
            View::Estimator if integration.is_none() => {
                Err("the estimator view needs an [integrate] section".into())
            }
            View::Probability | View::Moments | View::Segments
                if !warp.is_1d() || matches!(warp, Warp::Discrete { .. }) && self != View::Moments =>
            {
                Err(format!("the {} view needs a 1D warp", self.name()))
            }
            View::Stability if crate::stability::ladder_for(warp).is_none() => Err(format!(
                "the stability view has ladders for {}, not {}",
                crate::stability::LADDER_WARPS.join(", "),
                warp.describe()
            )),
            _ => Ok(()),
        }
    }

    pub const ALL: [View; 15] = [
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
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    title: Option<String>,
    caption: Option<String>,
    n: Option<u64>,
    seed: Option<u32>,
    sampler: Option<Sampler>,
    views: Option<Vec<View>>,
    /// The range [a, b] the probability view shades, the segments view reports on and the
    /// rectangles and trapezoids views draw.
    interval: Option<[f64; 2]>,
    warp: Option<toml::Spanned<toml::Table>>,
    integrate: Option<toml::Spanned<IntegrateSection>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegrateSection {
    integrand: String,
    dim: Option<u32>,
    /// A typed integrand (integrand = "typed"): WGSL, its range, and optionally its value.
    f: Option<String>,
    range: Option<[f64; 2]>,
    exact: Option<f64>,
    samples: Option<u64>,
    seeds: Option<u32>,
    methods: Vec<MethodEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MethodEntry {
    estimator: Estimator,
    pdf: Option<toml::Table>,
    sampler: Option<Sampler>,
    pdf_scale: Option<f64>,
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
}

/// Most samples a scene may draw at once.
pub const MAX_SCENE_SAMPLES: u64 = 1 << 24;

/// The 1-based line and column of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A snippet error placed in the scene file: the snippet's line and column become the
/// file's where the snippet appears verbatim (a literal string), else its [warp] table's.
fn snippet_error(
    text: &str,
    snippet: &str,
    e: &crate::snippet::SnippetError,
    fallback: usize,
    error_at: &dyn Fn(usize, String) -> SceneError,
) -> SceneError {
    let at = match (text.find(snippet), &e.location) {
        (Some(start), Some(l)) if !snippet.is_empty() => start + l.offset,
        (Some(start), None) if !snippet.is_empty() => start,
        _ => fallback,
    };
    error_at(at, e.to_string())
}

/// Byte offset of the first `name =` at or after `from` (a parameter inside [warp]).
/// The largest scene or deck file read: far beyond any real one, so `/dev/zero` stops.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads a UTF-8 text file of at most `limit` bytes; a larger file, or one that is not
/// UTF-8, is an error that says where (line and column of the first bad byte). Only a
/// regular file is opened: a named pipe would block until something writes to it, and a
/// device or a directory holds no scene.
pub fn read_text(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::Read;
    let kind = std::fs::metadata(path)?.file_type();
    if !kind.is_file() {
        let what =
            if kind.is_dir() { "a directory" } else { "not a regular file (a pipe, socket or device?)" };
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{what}: only a regular text file is read"),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {limit} bytes: not a text file this program reads"),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|b| **b == b'\n').count() + 1;
        let column = good.iter().rev().take_while(|b| **b != b'\n').count() + 1;
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text: invalid byte at line {line}, column {column}"),
        )
    })
}

/// Where each key of a scene file is, by dotted path (`n`, `warp.y.b`,
/// `integrate.methods.2`, the second method), from toml's own spans: a name inside a WGSL
/// string is never mistaken for a key.
struct KeySpans(Vec<(String, usize)>);

impl KeySpans {
    fn new(text: &str) -> KeySpans {
        fn walk(prefix: &str, table: &toml::de::DeTable, out: &mut Vec<(String, usize)>) {
            for (key, value) in table {
                let path = if prefix.is_empty() {
                    key.get_ref().to_string()
                } else {
                    format!("{prefix}.{}", key.get_ref())
                };
                out.push((path.clone(), key.span().start));
                match value.get_ref() {
                    toml::de::DeValue::Table(t) => walk(&path, t, out),
                    toml::de::DeValue::Array(items) => {
                        for (i, item) in items.iter().enumerate() {
                            let element = format!("{path}.{}", i + 1);
                            out.push((element.clone(), item.span().start));
                            if let toml::de::DeValue::Table(t) = item.get_ref() {
                                walk(&element, t, out);
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
        let mut out = Vec::new();
        if let Ok(root) = toml::de::DeTable::parse(text) {
            walk("", root.get_ref(), &mut out);
        }
        KeySpans(out)
    }

    fn find(&self, path: &str) -> Option<usize> {
        self.0.iter().find(|(p, _)| p == path).map(|(_, at)| *at)
    }
}

/// Where in the [integrate] section starting at `at` an error points: the method it
/// numbers, or the key it names, else the section header.
fn integrate_error_offset(keys: &KeySpans, at: usize, message: &str) -> usize {
    if let Some((k, rest)) = message
        .strip_prefix("method ")
        .and_then(|m| m.split_once(": "))
        .and_then(|(k, rest)| Some((k.parse::<usize>().ok()?, rest)))
    {
        let method = format!("integrate.methods.{k}");
        // The key inside the method the message names: pdf_scale = ..., or a parameter of
        // its pdf.
        let parameter = rest.split_once("parameter '").and_then(|(_, p)| p.split('\'').next());
        let key = ["pdf_scale", "estimator", "sampler"]
            .iter()
            .find(|key| rest.starts_with(*key))
            .map(|key| format!("{method}.{key}"))
            .or_else(|| parameter.map(|p| format!("{method}.pdf.{p}")));
        return key.and_then(|key| keys.find(&key)).or(keys.find(&method)).unwrap_or(at);
    }
    ["samples", "seeds", "dim", "range", "exact", "integrand", "f"]
        .iter()
        .find(|key| message.starts_with(*key) || message.contains(&format!("{key} =")))
        .and_then(|key| keys.find(&format!("integrate.{key}")))
        .unwrap_or(at)
}

fn integration_spec(section: IntegrateSection) -> Result<IntegrationSpec, String> {
    if section.integrand == "typed" && section.dim.is_some() {
        return Err("dim applies to integrand = \"product-cos\"; a typed integrand is 1D".into());
    }
    let integrand = match (section.integrand.as_str(), &section.f) {
        ("typed", Some(f)) => {
            let [a, b] = section.range.ok_or("a typed integrand needs range = [a, b]")?;
            let typed =
                crate::typed::TypedIntegrand::declare(f, a, b, section.exact).map_err(|e| e.to_string())?;
            Integrand::Typed(std::sync::Arc::new(typed))
        }
        ("typed", None) => {
            return Err("integrand = \"typed\" needs f = \"fn f(x: f32) -> f32 { ... }\"".into());
        }
        (_, Some(_)) | (_, None)
            if section.range.is_some() || section.exact.is_some() || section.f.is_some() =>
        {
            return Err("f, range and exact belong to integrand = \"typed\"".into());
        }
        (name, _) => Integrand::from_name(name, section.dim).map_err(|e| match e {
            IntegrandError::Dimensions(d) => {
                format!("dim = {d}: product-cos takes 1 to {MAX_DIM} dimensions")
            }
            IntegrandError::NotDimensioned(_) => {
                format!("dim applies to integrand = \"product-cos\", not {name}")
            }
            e => e.to_string(),
        })?,
    };
    if section.methods.is_empty() {
        return Err("[integrate] needs at least one [[integrate.methods]]".into());
    }
    let mut methods = Vec::new();
    for (i, entry) in section.methods.into_iter().enumerate() {
        let pdf = match entry.pdf {
            None => None,
            Some(mut table) => {
                let Some(toml::Value::String(d)) = table.remove("distribution") else {
                    return Err(format!("method {}: pdf needs distribution = \"NAME\"", i + 1));
                };
                Some(Warp::from_params(&d, &table).map_err(|e| format!("method {}: {e}", i + 1))?)
            }
        };
        let sampler = entry.sampler.unwrap_or(Sampler::Independent);
        let scale = entry.pdf_scale.unwrap_or(1.0);
        let method =
            Method::new(integrand.clone(), entry.estimator, pdf, sampler, scale).map_err(|e| match e {
                MethodError::PdfScale(_) | MethodError::PdfScaleRange(_) => {
                    format!("method {}: pdf_scale = {scale}: {e}", i + 1)
                }
                e => format!("method {}: {e}", i + 1),
            })?;
        methods.push(method);
    }
    let samples = section.samples.unwrap_or(1 << 20);
    if !(64..=1 << 40).contains(&samples) {
        return Err(format!("samples = {samples}: use 64 to 2^40"));
    }
    let seeds = section.seeds.unwrap_or(16);
    if !(1..=1000).contains(&seeds) {
        return Err(format!("seeds = {seeds}: use 1 to 1000"));
    }
    let spec = IntegrationSpec { integrand, samples, seeds, methods };
    spec.check_samples()?;
    Ok(spec)
}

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
        let origin = &self.origin;
        let failed = |(line, column): (usize, usize), context: String| {
            let path = origin.path.clone();
            move |source| SceneError::Realise { path, line, column, context, source: Box::new(source) }
        };
        let warp =
            crate::typed::pdf::tabulated(gpu, &self.warp).map_err(failed(origin.warp, "typed: ".into()))?;
        let integration = match &self.integration {
            None => None,
            Some(spec) => {
                let integrand =
                    spec.integrand.realised(gpu).map_err(failed(origin.integrand, String::new()))?;
                let mut methods = Vec::new();
                for (k, m) in spec.methods.iter().enumerate() {
                    let at = origin.methods.get(k).copied().unwrap_or(origin.integrand);
                    methods.push(m.realised(gpu).map_err(failed(at, format!("method {}: typed: ", k + 1)))?);
                }
                Some(IntegrationSpec { integrand, methods, ..spec.clone() })
            }
        };
        if self.origin.derived_title {
            self.title = warp.describe();
        }
        self.warp = warp;
        self.integration = integration;
        Ok(())
    }

    /// [`Scene::realise`] on a copy.
    pub fn realised(&self, gpu: &crate::gpu::Gpu) -> Result<Scene, SceneError> {
        let mut scene = self.clone();
        scene.realise(gpu)?;
        Ok(scene)
    }

    /// Parses scene text; `path` names it in error messages.
    pub fn parse(path: &str, text: &str) -> Result<Scene, SceneError> {
        let error_at = |offset: usize, message: String| {
            let (line, column) = line_column(text, offset);
            SceneError::Parse { path: path.into(), line, column, message }
        };
        let file: SceneFile = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            error_at(offset, e.message().trim().to_string())
        })?;
        let keys = KeySpans::new(text);
        let integration = match file.integrate {
            None => None,
            Some(section) => {
                let at = section.span().start;
                Some(
                    integration_spec(section.into_inner())
                        .map_err(|e| error_at(integrate_error_offset(&keys, at, &e), e))?,
                )
            }
        };
        let mut inverse = None;
        let warp_at = file.warp.as_ref().map(|w| w.span().start);
        // Where a typed density is written: what its errors, found now or when it is
        // tabulated, point at.
        let density_at = ["warp.f", "warp.x.f", "warp.y.f"].iter().find_map(|k| keys.find(k)).or(warp_at);
        let warp = match (file.warp, &integration) {
            (Some(spanned), _) => {
                let warp_offset = spanned.span().start;
                let mut table = spanned.into_inner();
                let distribution = match table.remove("distribution") {
                    Some(toml::Value::String(d)) => d,
                    _ => return Err(error_at(warp_offset, "[warp] needs distribution = \"NAME\"".into())),
                };
                inverse = match table.remove("inverse") {
                    None => None,
                    Some(toml::Value::String(s)) if distribution == "typed" => {
                        if let Err(e) = crate::snippet::Snippet::new(crate::snippet::Role::Inverse, &s) {
                            let at = keys.find("warp.inverse").unwrap_or(warp_offset);
                            return Err(snippet_error(text, &s, &e, at, &error_at));
                        }
                        Some(s)
                    }
                    Some(_) => {
                        let at = keys.find("warp.inverse").unwrap_or(warp_offset);
                        return Err(error_at(
                            at,
                            "inverse = \"fn inv(u: f32) -> f32 { ... }\" belongs to a typed warp".into(),
                        ));
                    }
                };
                Warp::from_params(&distribution, &table).map_err(|e| match &e {
                    WarpError::Snippet(s) => {
                        snippet_error(text, &s.source_text, s, density_at.unwrap_or(warp_offset), &error_at)
                    }
                    WarpError::BadParam { name, .. } | WarpError::UnknownParam { name, .. } => {
                        error_at(keys.find(&format!("warp.{name}")).unwrap_or(warp_offset), e.to_string())
                    }
                    _ => error_at(warp_offset, e.to_string()),
                })?
            }
            // An integration scene draws the pdf of its first method that samples one.
            (None, Some(spec)) => {
                spec.methods.iter().find_map(|m| m.pdf.clone()).unwrap_or(Warp::Uniform { a: 0.0, b: 1.0 })
            }
            (None, None) => {
                // Said where the file ends: where the missing section would have gone.
                let message =
                    "a scene needs a [warp] or an [integrate] section, and the file ends without one";
                return Err(error_at(text.len(), message.into()));
            }
        };
        let sampler = file.sampler.unwrap_or(Sampler::Independent);
        let n = file.n.unwrap_or(100_000);
        if n == 0 || n > MAX_SCENE_SAMPLES {
            let at = keys.find("n").unwrap_or(0);
            return Err(error_at(at, format!("n = {n}: a scene draws 1 to {MAX_SCENE_SAMPLES} samples")));
        }
        let views =
            file.views.unwrap_or_else(|| vec![if warp.is_1d() { View::Histogram } else { View::Points }]);
        if views.is_empty() {
            return Err(error_at(
                0,
                "views is empty: name at least one of points, histogram, histograms, grid".into(),
            ));
        }
        for view in &views {
            let at = keys.find("views").unwrap_or(0);
            view.fits(&warp, integration.as_ref()).map_err(|reason| error_at(at, reason))?;
        }
        let interval = match file.interval {
            Some([a, b]) if a.is_finite() && b.is_finite() && a < b => Some((a, b)),
            Some([a, b]) => {
                let at = keys.find("interval").unwrap_or(0);
                return Err(error_at(at, format!("interval = [{a}, {b}]: it needs a < b, both finite")));
            }
            None => None,
        };
        if views.contains(&View::Probability) && interval.is_none() {
            return Err(error_at(0, "the probability view needs interval = [a, b]".into()));
        }
        let name = Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or(path).to_string();
        let at = |offset: Option<usize>| offset.map_or((1, 1), |o| line_column(text, o));
        let origin = Origin {
            path: path.into(),
            warp: at(density_at),
            integrand: at(keys.find("integrate.f").or(keys.find("integrate"))),
            methods: (1..)
                .map_while(|k| keys.find(&format!("integrate.methods.{k}")).map(|o| line_column(text, o)))
                .collect(),
            derived_title: file.title.is_none(),
        };
        Ok(Scene {
            origin,
            title: file.title.unwrap_or_else(|| warp.describe()),
            caption: file.caption.unwrap_or_default(),
            name,
            n,
            seed: file.seed.unwrap_or(0),
            sampler,
            views,
            warp,
            inverse,
            interval,
            integration,
        })
    }

    /// The scene as a scene file, typed snippets included; [`Scene::parse`] reads it back.
    pub fn to_toml(&self) -> String {
        use toml::Value;
        let mut root = toml::Table::new();
        root.insert("title".into(), Value::String(self.title.clone()));
        if !self.caption.is_empty() {
            root.insert("caption".into(), Value::String(self.caption.clone()));
        }
        root.insert("n".into(), Value::Integer(self.n as i64));
        root.insert("seed".into(), Value::Integer(self.seed as i64));
        root.insert("sampler".into(), Value::String(self.sampler.name().into()));
        let views = self.views.iter().map(|v| Value::String(v.name().into())).collect();
        root.insert("views".into(), Value::Array(views));
        if let Some((a, b)) = self.interval {
            root.insert("interval".into(), Value::Array(vec![Value::Float(a), Value::Float(b)]));
        }
        let mut warp = self.warp.to_table();
        if let Some(inverse) = &self.inverse {
            warp.insert("inverse".into(), Value::String(inverse.clone()));
        }
        root.insert("warp".into(), Value::Table(warp));
        if let Some(spec) = &self.integration {
            let mut section = toml::Table::new();
            section.insert("integrand".into(), Value::String(spec.integrand.name().into()));
            match &spec.integrand {
                Integrand::ProductCos { dim } => {
                    section.insert("dim".into(), Value::Integer(*dim as i64));
                }
                Integrand::Typed(t) => {
                    section.insert("f".into(), Value::String(t.f.source.clone()));
                    section.insert("range".into(), Value::Array(vec![Value::Float(t.a), Value::Float(t.b)]));
                    if let Some(exact) = t.exact {
                        section.insert("exact".into(), Value::Float(exact));
                    }
                }
                _ => {}
            }
            section.insert("samples".into(), Value::Integer(spec.samples as i64));
            section.insert("seeds".into(), Value::Integer(spec.seeds as i64));
            let methods = spec
                .methods
                .iter()
                .map(|m| {
                    let mut t = toml::Table::new();
                    t.insert("estimator".into(), Value::String(m.estimator.name().into()));
                    t.insert("sampler".into(), Value::String(m.sampler.name().into()));
                    if let Some(pdf) = m.pdf.as_ref().filter(|_| m.estimator == Estimator::Importance) {
                        t.insert("pdf".into(), Value::Table(pdf.to_table()));
                    }
                    if m.pdf_scale != 1.0 {
                        t.insert("pdf_scale".into(), Value::Float(m.pdf_scale));
                    }
                    Value::Table(t)
                })
                .collect();
            section.insert("methods".into(), Value::Array(methods));
            root.insert("integrate".into(), Value::Table(section));
        }
        toml::to_string_pretty(&root).unwrap_or_else(|e| format!("# could not write the scene: {e}\n"))
    }

    /// Loads a scene file, or a built-in scene by name.
    pub fn load(path_or_name: &str) -> Result<Scene, SceneError> {
        let path = Path::new(path_or_name);
        if path.exists() || path_or_name.ends_with(".toml") {
            let text = read_text(path, MAX_FILE_BYTES)
                .map_err(|source| SceneError::Io { path: path_or_name.into(), source })?;
            return Scene::parse(path_or_name, &text);
        }
        Scene::builtin(path_or_name)
    }

    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        let (_, text) = BUILTIN_SCENES.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let valid: Vec<&str> = BUILTIN_SCENES.iter().map(|(n, _)| *n).collect();
            SceneError::UnknownBuiltin { name: name.into(), valid: valid.join(", ") }
        })?;
        Scene::parse(&format!("assets/scenes/{name}.toml"), text)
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
    }
}
