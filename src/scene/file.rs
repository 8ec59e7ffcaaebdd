//! A scene file read and parsed: its sections as written (unknown keys refused), the
//! errors placed at the file's line and column, and a scene written back as TOML.

use super::spans::{KeySpans, integrate_error_offset, line_column, toml_error};
use super::{BUILTIN_SCENES, IntegrationSpec, MAX_SCENE_SAMPLES, Origin, Scene, SceneError, View};
use crate::integrate::integrands::{Integrand, IntegrandError, MAX_DIM};
use crate::integrate::method::{Estimator, Method, MethodError};
use crate::sampling::Sampler;
use crate::warp::Uniform;
use crate::warp::{Warp, WarpError};
use serde::Deserialize;
use std::path::Path;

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

impl Scene {
    /// Parses scene text; `path` names it in error messages.
    pub fn parse(path: &str, text: &str) -> Result<Scene, SceneError> {
        let error_at = |offset: usize, message: String| {
            let (line, column) = line_column(text, offset);
            SceneError::Parse { path: path.into(), line, column, message }
        };
        let file: SceneFile = toml::from_str(text).map_err(|e| {
            let (offset, message) = toml_error(text, &e);
            error_at(offset, message)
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
                            format!(
                                "inverse = \"fn inv(u: f32) -> f32 {{ ... }}\" belongs to a typed warp, and this one is distribution = \"{distribution}\""
                            ),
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
            (None, Some(spec)) => spec
                .methods
                .iter()
                .find_map(|m| m.pdf.clone())
                .unwrap_or(Warp::Uniform(Uniform { a: 0.0, b: 1.0 })),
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
                    if let Some(pdf) = m
                        .pdf
                        .as_ref()
                        .filter(|_| matches!(m.estimator, Estimator::Importance | Estimator::Naive))
                    {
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
