//! The side panel: every parameter of the current scene, as plain state and a `controls_ui`
//! function over it (so it runs headless in tests). Invalid values show their reason beside
//! the field and leave the last valid scene in place.

use super::integration_panel::{IntegrationControls, integration_ui};
use crate::sampling::Sampler;
use crate::scene::{BUILTIN_SCENES, Scene, View};
use crate::warp::{Density, WGSL_PARAMS, Warp, distribution_specs};
use crate::warp::{Product, Tabulated};
use serde::{Deserialize, Serialize};

/// What the user has set; saved between runs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controls {
    /// Built-in scene name or scene file path last loaded.
    pub scene: String,
    pub distribution: String,
    /// (name, typed text) for each parameter of the distribution.
    pub params: Vec<(String, String)>,
    pub sampler: Sampler,
    pub n: u64,
    pub seed: u32,
    pub views: Vec<String>,
    pub progressive: bool,
    /// Samples added per frame while progressive.
    pub rate: u64,
    pub dark: bool,
    /// A scene file path typed into the panel.
    #[serde(default)]
    pub open_path: String,
    /// A typed warp's hand-derived inverse CDF (WGSL), empty when none.
    #[serde(default)]
    pub inverse: String,
    /// Where "save scene" writes.
    #[serde(default)]
    pub save_path: String,
    /// The file exports write (empty: a name from the scene and seed); never overwritten.
    #[serde(default)]
    pub export_name: String,
    /// The scene's integration, when it has one.
    #[serde(default)]
    pub integration: Option<IntegrationControls>,
}

/// What a frame of the panel asks the app to do.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PanelActions {
    /// The sampled scene changed: restart sampling.
    pub restart: bool,
    pub export_png: bool,
    pub export_npy: bool,
    /// A scene to load (its name or path).
    pub load: Option<String>,
    /// Write the current scene, typed snippets included, to this path.
    pub save: Option<String>,
}

/// Frames progressive sampling takes to draw a scene's N at the default rate: about four
/// seconds, so the points visibly build.
pub const FRAMES_TO_FILL: u64 = 120;

/// Samples a frame adds by default: N over FRAMES_TO_FILL.
pub fn default_rate(n: u64) -> u64 {
    (n / FRAMES_TO_FILL).clamp(16, 4_000_000)
}

/// Largest N the window samples.
pub const MAX_WINDOW_SAMPLES: u64 = 1 << 22;

impl Controls {
    pub fn from_scene(scene: &Scene, source: &str) -> Controls {
        let (distribution, params) = warp_fields(&scene.warp);
        Controls {
            scene: source.to_string(),
            distribution,
            params,
            sampler: scene.sampler,
            n: scene.n.min(MAX_WINDOW_SAMPLES),
            seed: scene.seed,
            views: scene.views.iter().map(|v| v.name().to_string()).collect(),
            progressive: true,
            rate: default_rate(scene.n),
            dark: false,
            open_path: String::new(),
            inverse: scene.inverse.clone().unwrap_or_default(),
            save_path: String::new(),
            export_name: String::new(),
            integration: scene.integration.as_ref().map(IntegrationControls::from_spec),
        }
    }

    /// The warp the fields describe, or why they do not.
    pub fn warp(&self) -> Result<Warp, String> {
        let pairs: Vec<String> = self
            .params
            .iter()
            .filter(|(_, v)| !v.trim().is_empty())
            // Code goes as typed, so the scene saved is the scene loaded.
            .map(|(k, v)| if k == "f" { format!("{k}={v}") } else { format!("{k}={}", v.trim()) })
            .collect();
        Warp::from_cli(&self.distribution, &pairs).map_err(|e| e.to_string())
    }

    /// The typed inverse, checked, or why it is invalid (None when the box is empty or the
    /// warp is not typed).
    pub fn inverse(&self) -> Result<Option<String>, String> {
        if self.distribution != "typed" || self.inverse.trim().is_empty() {
            return Ok(None);
        }
        crate::snippet::Snippet::new(crate::snippet::Role::Inverse, &self.inverse)
            .map(|_| Some(self.inverse.clone()))
            .map_err(|e| e.to_string())
    }

    /// The scene these controls describe, when they are valid.
    pub fn scene(&self, base: &Scene) -> Result<Scene, String> {
        let warp = self.warp()?;
        let inverse = self.inverse()?;
        let mut scene = base.clone();
        scene.inverse = inverse;
        if let Some(integration) = &self.integration {
            scene.integration = Some(integration.spec()?);
        }
        // In the order they were chosen: the scene file's, then each one switched on.
        let views: Vec<View> = self
            .views
            .iter()
            .filter_map(|n| View::ALL.into_iter().find(|v| v.name() == n))
            .filter(|v| v.fits(&warp, scene.integration.as_ref()).is_ok())
            .collect();
        let views: Vec<View> =
            views.into_iter().filter(|v| *v != View::Inverse || scene.inverse.is_some()).collect();
        scene.views = if views.is_empty() {
            vec![if warp.is_1d() { View::Histogram } else { View::Points }]
        } else {
            views
        };
        scene.warp = warp;
        scene.sampler = self.sampler;
        scene.n = self.n.clamp(1, MAX_WINDOW_SAMPLES);
        scene.seed = self.seed;
        Ok(scene)
    }
}

/// A multi-line, monospace box for WGSL.
fn code_editor(text: &mut String) -> egui::TextEdit<'_> {
    egui::TextEdit::multiline(text).code_editor().desired_rows(3).desired_width(f32::INFINITY)
}

/// The reason a field is invalid, in red; monospace when it quotes the user's code.
pub fn invalid_label(ui: &mut egui::Ui, reason: &str) {
    let text = egui::RichText::new(format!("invalid: {reason}")).color(egui::Color32::from_rgb(200, 30, 30));
    ui.label(if reason.contains('\n') { text.monospace() } else { text });
}

/// The distribution name and typed parameter fields of a warp.
pub fn warp_fields(warp: &Warp) -> (String, Vec<(String, String)>) {
    let name = warp.name().to_string();
    let specs = distribution_specs();
    let spec = specs.iter().find(|(n, _, _)| *n == name).map(|(_, _, p)| p.clone()).unwrap_or_default();
    let value = |p: &str| warp.kind().param_text(p).unwrap_or_default();
    let mut fields = Vec::new();
    for p in &spec {
        fields.push((p.name.to_string(), value(p.name)));
        // A product's axes keep their own parameters, as dotted fields (`x.a`).
        if let (Warp::Product(Product { x, y }), "x" | "y") = (warp, p.name) {
            let axis = if p.name == "x" { x } else { y };
            let (_, axis_fields) = warp_fields(axis);
            fields.extend(axis_fields.into_iter().map(|(k, v)| (format!("{}.{k}", p.name), v)));
        }
    }
    (name, fields)
}

/// Keeps a product's dotted fields in step with its axes: when the distribution of `x` or
/// `y` is retyped, that axis's fields become the new distribution's (empty: defaults).
fn sync_product_fields(params: &mut Vec<(String, String)>) {
    for axis in ["x", "y"] {
        let Some(name) = params.iter().find(|(k, _)| k == axis).map(|(_, v)| v.trim().to_string()) else {
            continue;
        };
        let prefix = format!("{axis}.");
        let want: Vec<String> =
            default_fields(&name).into_iter().map(|(k, _)| format!("{prefix}{k}")).collect();
        let have: Vec<String> =
            params.iter().filter(|(k, _)| k.starts_with(&prefix)).map(|(k, _)| k.clone()).collect();
        if want == have {
            continue;
        }
        params.retain(|(k, _)| !k.starts_with(&prefix));
        let at = params.iter().position(|(k, _)| k == axis).map_or(params.len(), |i| i + 1);
        for (i, key) in want.into_iter().enumerate() {
            params.insert(at + i, (key, String::new()));
        }
    }
}

/// The hint of a field: its default and range; a product's dotted field takes its axis's.
fn field_hint(distribution: &str, params: &[(String, String)], name: &str) -> String {
    let (distribution, param) = match name.split_once('.') {
        Some((axis, p)) => {
            let axis_name = params.iter().find(|(k, _)| k == axis).map(|(_, v)| v.trim().to_string());
            (axis_name.unwrap_or_default(), p.to_string())
        }
        None => (distribution.to_string(), name.to_string()),
    };
    distribution_specs()
        .into_iter()
        .find(|(n, _, _)| *n == distribution)
        .and_then(|(_, _, spec)| spec.into_iter().find(|p| p.name == param))
        .map(|p| format!("{} ({})", p.default, p.range))
        .unwrap_or_default()
}

/// Fields for a newly picked distribution: its parameters, empty (defaults apply).
fn default_fields(distribution: &str) -> Vec<(String, String)> {
    distribution_specs()
        .into_iter()
        .find(|(n, _, _)| *n == distribution)
        .map(|(_, _, p)| p.iter().map(|p| (p.name.to_string(), String::new())).collect())
        .unwrap_or_default()
}

/// The side panel. Returns what the app must do.
/// The panel; `shown` is the scene on screen (realised), whose computed values it reports.
pub fn controls_ui(ui: &mut egui::Ui, c: &mut Controls, shown: Option<&Scene>) -> PanelActions {
    let mut actions = PanelActions::default();
    ui.heading("warpscope");
    ui.add_space(4.0);
    egui::ComboBox::from_label("scene").selected_text(&c.scene).show_ui(ui, |ui| {
        for (name, _) in BUILTIN_SCENES {
            if ui.selectable_label(c.scene == *name, *name).clicked() {
                actions.load = Some(name.to_string());
            }
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("file");
        ui.add(
            egui::TextEdit::singleline(&mut c.open_path)
                .hint_text("scene.toml (or drop one)")
                .desired_width(130.0),
        )
        .labelled_by(label.id);
        if ui.button("open").clicked() && !c.open_path.trim().is_empty() {
            actions.load = Some(c.open_path.trim().to_string());
        }
    });
    ui.separator();
    let before = c.warp().ok();
    let mut distribution = c.distribution.clone();
    egui::ComboBox::from_label("distribution").selected_text(&distribution).show_ui(ui, |ui| {
        for (name, about, _) in distribution_specs() {
            ui.selectable_value(&mut distribution, name.to_string(), name).on_hover_text(about);
        }
    });
    if distribution != c.distribution {
        c.distribution = distribution;
        c.params = default_fields(&c.distribution);
    }
    let hints: Vec<String> =
        c.params.iter().map(|(name, _)| field_hint(&c.distribution, &c.params, name)).collect();
    for ((name, text), hint) in c.params.iter_mut().zip(hints) {
        if WGSL_PARAMS.contains(&name.rsplit('.').next().unwrap_or(name)) {
            let label = ui.label(name.as_str());
            ui.add(code_editor(text).hint_text(hint.clone())).labelled_by(label.id);
            continue;
        }
        ui.horizontal(|ui| {
            let label = ui.label(name.as_str());
            ui.add(egui::TextEdit::singleline(text).hint_text(hint.clone()).desired_width(110.0))
                .labelled_by(label.id);
        });
    }
    if c.distribution == "product" {
        sync_product_fields(&mut c.params);
    }
    let warp = c.warp();
    if let Err(reason) = &warp {
        invalid_label(ui, reason);
    }
    let inverse_before = c.inverse.clone();
    if c.distribution == "typed" {
        let label = ui.label("inverse (optional)");
        ui.add(code_editor(&mut c.inverse).hint_text("fn inv(u: f32) -> f32 { ... }")).labelled_by(label.id);
        if let Some(Warp::Tabulated(Tabulated { density: Density::Typed(t), .. })) = shown.map(|s| &s.warp)
            && let Some(table) = &t.tabulation
            && warp.as_ref().is_ok_and(|w| w.to_table() == shown.expect("matched").warp.to_table())
        {
            ui.label(format!("c = integral of f over the range = {:.6}", table.c));
        }
    }
    let inverse = c.inverse();
    if let Err(reason) = &inverse {
        invalid_label(ui, reason);
    }
    let warp = warp.ok();
    let inverse_edited = c.inverse != inverse_before && inverse.is_ok();
    if warp.is_some() && (warp != before || inverse_edited) {
        actions.restart = true;
    }
    ui.separator();
    let sampler = c.sampler;
    egui::ComboBox::from_label("sampler").selected_text(c.sampler.name()).show_ui(ui, |ui| {
        for s in Sampler::ALL {
            ui.selectable_value(&mut c.sampler, s, s.name());
        }
    });
    let (n, seed) = (c.n, c.seed);
    ui.horizontal(|ui| {
        let label = ui.label("N");
        ui.add(egui::DragValue::new(&mut c.n).range(1..=MAX_WINDOW_SAMPLES).speed(100.0))
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        let label = ui.label("seed");
        ui.add(egui::DragValue::new(&mut c.seed)).labelled_by(label.id);
    });
    if c.sampler != sampler || c.n != n || c.seed != seed {
        actions.restart = true;
    }
    ui.checkbox(&mut c.progressive, "progressive");
    ui.horizontal(|ui| {
        let label = ui.label("samples per frame");
        ui.add(egui::DragValue::new(&mut c.rate).range(16..=4_000_000).speed(1000.0)).labelled_by(label.id);
    });
    if let Some(integration) = c.integration.as_mut() {
        ui.separator();
        actions.restart |= integration_ui(ui, integration);
    }
    ui.separator();
    ui.label("views");
    let integration = c.integration.as_ref().and_then(|i| i.spec().ok());
    // Side by side, as many to a row as fit: sixteen one under another would push the
    // exports off a laptop's screen.
    ui.horizontal_wrapped(|ui| {
        for view in View::ALL {
            let fits = warp.as_ref().is_some_and(|w| view.fits(w, integration.as_ref()).is_ok());
            let mut on = c.views.iter().any(|v| v == view.name());
            if ui.add_enabled(fits, egui::Checkbox::new(&mut on, view.name())).changed() {
                c.views.retain(|v| v != view.name());
                if on {
                    c.views.push(view.name().to_string());
                }
                actions.restart = true;
            }
        }
    });
    ui.separator();
    ui.horizontal(|ui| {
        let label = ui.label("export to");
        ui.add(
            egui::TextEdit::singleline(&mut c.export_name)
                .hint_text("file name (never overwritten)")
                .desired_width(150.0),
        )
        .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("reset").clicked() {
            actions.load = Some(c.scene.clone());
        }
        if ui.button("export PNG").clicked() {
            actions.export_png = true;
        }
        if ui.button("export .npy").clicked() {
            actions.export_npy = true;
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("save as");
        ui.add(egui::TextEdit::singleline(&mut c.save_path).hint_text("my-scene.toml").desired_width(110.0))
            .labelled_by(label.id);
        if ui.button("save scene").clicked() {
            let path = c.save_path.trim();
            actions.save = Some(if path.is_empty() { "warpscope-scene.toml".into() } else { path.into() });
        }
    });
    ui.checkbox(&mut c.dark, "dark theme");
    actions
}
