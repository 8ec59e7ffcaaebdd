//! The panel's integration section: the integrand (named, or typed as WGSL with its range
//! and an optional exact value) and the methods compared on it (estimator, the pdf as a
//! scene file writes it, sampler). Plain state, validated into an [`IntegrationSpec`].

use crate::integrate::integrands::{Integrand, IntegrandError, MAX_DIM};
use crate::integrate::method::{Estimator, Method};
use crate::sampling::Sampler;
use crate::scene::IntegrationSpec;
use crate::warp::Warp;
use serde::{Deserialize, Serialize};

/// One method as the panel edits it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodControls {
    pub estimator: Estimator,
    /// The pdf as in a scene file: a name (`cosine-hemisphere`) or an inline table
    /// (`{ distribution = "linear", a = 0.0, b = 1.0 }`); empty for none.
    pub pdf: String,
    pub sampler: Sampler,
    pub pdf_scale: f64,
}

/// The integration a scene sets up, as the panel edits it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntegrationControls {
    /// A named integrand or `typed`.
    pub integrand: String,
    pub dim: u32,
    /// A typed integrand: WGSL, range `a,b`, and an exact value (may be empty).
    pub f: String,
    pub range: String,
    pub exact: String,
    pub samples: u64,
    pub seeds: u32,
    pub methods: Vec<MethodControls>,
}

/// The pdf text for a method's warp: its name when it has no parameters, else the inline
/// table a scene file holds.
fn pdf_text(warp: &Warp) -> String {
    let mut table = warp.to_table();
    table.remove("distribution");
    if table.is_empty() {
        return warp.name().to_string();
    }
    let params: Vec<String> = table.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    format!("{{ distribution = \"{}\", {} }}", warp.name(), params.join(", "))
}

impl IntegrationControls {
    pub fn from_spec(spec: &IntegrationSpec) -> IntegrationControls {
        let (f, range, exact) = match &spec.integrand {
            Integrand::Typed(t) => (
                t.f.source.clone(),
                format!("{},{}", t.a, t.b),
                t.exact.map(|e| e.to_string()).unwrap_or_default(),
            ),
            _ => (String::new(), String::new(), String::new()),
        };
        IntegrationControls {
            integrand: spec.integrand.name().to_string(),
            dim: match spec.integrand {
                Integrand::ProductCos { dim } => dim,
                _ => 2,
            },
            f,
            range,
            exact,
            samples: spec.samples,
            seeds: spec.seeds,
            methods: spec
                .methods
                .iter()
                .map(|m| MethodControls {
                    estimator: m.estimator,
                    pdf: match (&m.pdf, m.estimator) {
                        (Some(w), Estimator::Importance | Estimator::Naive) => pdf_text(w),
                        _ => String::new(),
                    },
                    sampler: m.sampler,
                    pdf_scale: m.pdf_scale,
                })
                .collect(),
        }
    }

    pub fn integrand(&self) -> Result<Integrand, String> {
        if self.integrand != "typed" {
            let dim = matches!(self.integrand.as_str(), "product-cos").then_some(self.dim);
            return Integrand::from_name(&self.integrand, dim).map_err(|e| match e {
                IntegrandError::Dimensions(_) => format!("dimensions {e}"),
                e => e.to_string(),
            });
        }
        let (a, b) = self
            .range
            .split_once(',')
            .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
            .ok_or_else(|| format!("range '{}': write it as a,b", self.range))?;
        let exact = match self.exact.trim() {
            "" => None,
            e => Some(e.parse::<f64>().map_err(|_| format!("exact '{e}' is not a number"))?),
        };
        let typed = crate::typed::TypedIntegrand::declare(&self.f, a, b, exact).map_err(|e| e.to_string())?;
        Ok(Integrand::Typed(std::sync::Arc::new(typed)))
    }

    /// The methods, each checked against the integrand; errors name the method.
    pub fn spec(&self) -> Result<IntegrationSpec, String> {
        let integrand = self.integrand()?;
        if self.methods.is_empty() {
            return Err("add at least one method".into());
        }
        let mut methods = Vec::new();
        for (i, m) in self.methods.iter().enumerate() {
            let pdf = parse_pdf(&m.pdf).map_err(|e| format!("method {}: {e}", i + 1))?;
            let method = Method::new(integrand.clone(), m.estimator, pdf, m.sampler, m.pdf_scale)
                .map_err(|e| format!("method {}: {e}", i + 1))?;
            methods.push(method);
        }
        let spec = IntegrationSpec { integrand, samples: self.samples, seeds: self.seeds, methods };
        spec.check_samples()?;
        Ok(spec)
    }
}

/// A pdf as a scene file writes it: a name or an inline table.
fn parse_pdf(text: &str) -> Result<Option<Warp>, String> {
    let text = text.trim();
    if text.is_empty() {
        return Ok(None);
    }
    if !text.starts_with('{') {
        return Warp::from_params(text, &toml::Table::new()).map(Some).map_err(|e| e.to_string());
    }
    let doc: toml::Table =
        format!("pdf = {text}").parse().map_err(|e: toml::de::Error| e.message().to_string())?;
    let Some(toml::Value::Table(mut table)) = doc.get("pdf").cloned() else {
        return Err("the pdf must be a name or { distribution = \"...\", ... }".into());
    };
    let Some(toml::Value::String(d)) = table.remove("distribution") else {
        return Err("the pdf needs distribution = \"NAME\"".into());
    };
    Warp::from_params(&d, &table).map(Some).map_err(|e| e.to_string())
}

/// The integration section of the panel; returns whether it changed into a valid one.
pub fn integration_ui(ui: &mut egui::Ui, c: &mut IntegrationControls) -> bool {
    let before = c.clone();
    ui.label("integration");
    egui::ComboBox::from_label("integrand").selected_text(&c.integrand).show_ui(ui, |ui| {
        for i in Integrand::NAMED {
            ui.selectable_value(&mut c.integrand, i.name().to_string(), i.name()).on_hover_text(i.formula());
        }
        ui.selectable_value(&mut c.integrand, "typed".to_string(), "typed")
            .on_hover_text("your own f as WGSL");
    });
    if c.integrand == "product-cos" {
        ui.horizontal(|ui| {
            let label = ui.label("dimensions");
            ui.add(egui::DragValue::new(&mut c.dim).range(1..=MAX_DIM)).labelled_by(label.id);
        });
    }
    if c.integrand == "typed" {
        let label = ui.label("integrand f");
        ui.add(
            egui::TextEdit::multiline(&mut c.f)
                .code_editor()
                .desired_rows(2)
                .desired_width(f32::INFINITY)
                .hint_text("fn f(x: f32) -> f32 { ... }"),
        )
        .labelled_by(label.id);
        for (name, text, hint) in
            [("integrand range", &mut c.range, "0,1"), ("exact value", &mut c.exact, "optional")]
        {
            ui.horizontal(|ui| {
                let label = ui.label(name);
                ui.add(egui::TextEdit::singleline(text).hint_text(hint).desired_width(110.0))
                    .labelled_by(label.id);
            });
        }
    }
    let mut remove = None;
    for (i, m) in c.methods.iter_mut().enumerate() {
        ui.push_id(("method", i), |ui| {
            ui.horizontal(|ui| {
                egui::ComboBox::from_label(format!("method {}", i + 1))
                    .selected_text(m.estimator.name())
                    .show_ui(ui, |ui| {
                        for e in [
                            Estimator::Uniform,
                            Estimator::Importance,
                            Estimator::Naive,
                            Estimator::Left,
                            Estimator::Midpoint,
                            Estimator::Trapezoid,
                        ] {
                            ui.selectable_value(&mut m.estimator, e, e.name());
                        }
                    });
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
            if matches!(m.estimator, Estimator::Importance | Estimator::Naive) {
                ui.horizontal(|ui| {
                    let label = ui.label("pdf");
                    ui.add(
                        egui::TextEdit::singleline(&mut m.pdf)
                            .hint_text("cosine-hemisphere, or { distribution = \"linear\" }")
                            .desired_width(170.0),
                    )
                    .labelled_by(label.id);
                });
                ui.horizontal(|ui| {
                    let label = ui.label("divide by the pdf times");
                    ui.add(egui::DragValue::new(&mut m.pdf_scale).range(0.01..=100.0).speed(0.01))
                        .labelled_by(label.id)
                        .on_hover_text("1 is right; 2 is the unnormalised-pdf mistake");
                });
            }
            if !m.estimator.is_quadrature() {
                egui::ComboBox::from_label("sampler").selected_text(m.sampler.name()).show_ui(ui, |ui| {
                    for s in Sampler::ALL {
                        ui.selectable_value(&mut m.sampler, s, s.name());
                    }
                });
            }
        });
    }
    if let Some(i) = remove {
        c.methods.remove(i);
    }
    if ui.button("add method").clicked() {
        c.methods.push(MethodControls {
            estimator: Estimator::Uniform,
            pdf: String::new(),
            sampler: Sampler::Independent,
            pdf_scale: 1.0,
        });
    }
    let valid = c.spec();
    if let Err(reason) = &valid {
        super::controls::invalid_label(ui, reason);
    }
    *c != before && valid.is_ok()
}
