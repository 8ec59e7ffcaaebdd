//! The desktop window and lecture mode: an egui side panel steering the scene, the figure
//! drawn live from the GPU sample buffer, and a deck stepped with presentation keys.

mod automation;
#[cfg(target_arch = "wasm32")]
pub mod browser;
pub mod controls;
pub mod deck;
mod exports;
pub mod handout;
pub mod integration_panel;
mod overlays;
pub mod page;

use crate::figure::Figure;
use crate::figure::draw::figure_ui;
use crate::figure::model::Panel;
use crate::figure::plot::{PlotStyle, SLIDE_POINTS_HIGH};
use crate::figure::points::PointCloudResources;
use crate::gpu::Gpu;
use crate::scene::Scene;
use crate::session::{Ladders, Pace, Session};
use automation::Automation;
use controls::{Controls, PanelActions, controls_ui};
use deck::{Deck, DeckState};
pub use exports::free_path;
use overlays::deck_marks_ui;
pub use overlays::help_ui;

/// How the window was started.
#[derive(Clone, Debug)]
pub struct Options {
    pub scene: String,
    pub deck: Option<Deck>,
    /// The deck's slide to open at, counted from 0.
    pub first_slide: usize,
    /// The window's zoom; with a deck, the slide's type scale (1: the hall's sizes at any
    /// resolution, see [`lecture_zoom`]).
    pub scale: f32,
    /// With a deck, whether the footer (chi-square, dof, seed) shows from the start (key I).
    pub footer: bool,
    /// Quit after this many frames and print the frame rate (a deck: each slide's in turn).
    pub frames: Option<u32>,
    /// With `frames`, time only the slide the deck opens at (a page's `?slide=K&frames=N`).
    pub time_one_slide: bool,
    /// Override the sample count (for timing runs).
    pub n: Option<u64>,
    /// Save a screenshot of the window here (after a few frames) before quitting.
    pub screenshot: Option<std::path::PathBuf>,
    /// Where exports go when the panel names no file (the working directory otherwise).
    pub export_dir: Option<std::path::PathBuf>,
    /// Lecture mode: step through every slide, save a screenshot of each once it settles
    /// (slide-01.png, ...) into this directory, then quit.
    pub screenshot_dir: Option<std::path::PathBuf>,
}

/// The window and lecture mode: the panel's controls, the live scene, the deck, and what runs
/// them unattended.
pub struct WarpscopeApp {
    gpu: Gpu,
    controls: Controls,
    base: Scene,
    /// The scene shown, as it samples.
    session: Option<Session>,
    /// The point clouds of the session's point panels, in the renderer's resources.
    slots: Vec<usize>,
    deck: Option<(Deck, DeckState)>,
    options: Options,
    status: String,
    /// Width the deck's marks took last frame, kept free right of the title and caption.
    marks_width: f32,
    /// Azimuth and elevation of the 3D views, dragged with the pointer.
    orbit: (f32, f32),
    /// Stability ladders measured so far (they depend on the warp alone).
    ladders: Ladders,
    /// Frame timing, screenshots and the full-screen wait: what runs the window unattended.
    automation: Automation,
    /// What the panel asked for as it was drawn, for the next frame's `logic`.
    actions: PanelActions,
    /// How this frame is shown, as its `logic` found the keys.
    shown: Shown,
    /// The panel's settings of each slide left while the deck runs: a slide shown again
    /// comes back as it was left, until R resets it.
    slide_edits: std::collections::HashMap<usize, Controls>,
    /// Whether the scene shown was edited away from its file (its title and caption are
    /// then derived from what it draws).
    edited: bool,
    /// The scene to show next, its typed functions running on the GPU.
    realising: Option<Realising>,
    /// Set once the GPU device is lost.
    lost: crate::gpu::LostDevice,
    /// A page's export on its way.
    #[cfg(target_arch = "wasm32")]
    download: Option<exports::PendingDownload>,
}

/// A scene's typed functions running on the GPU ([`Scene::realised_async`]).
type Realising = std::pin::Pin<Box<dyn Future<Output = Result<Scene, crate::scene::SceneError>> + Send>>;

/// How a frame is shown: the deck's speed and pause, a blank screen, the panel hidden, help.
#[derive(Clone, Copy, Debug, Default)]
struct Shown {
    speed: f32,
    paused: bool,
    blank: bool,
    panel_hidden: bool,
    help: bool,
    footer: bool,
}

/// The zoom that makes a slide [`SLIDE_POINTS_HIGH`] points high at `scale` 1 on a screen
/// `pixels_high` physical pixels high with `native_pixels_per_point` (the display's own).
pub fn lecture_zoom(pixels_high: f32, native_pixels_per_point: f32, scale: f32) -> f32 {
    let zoom = scale * pixels_high / SLIDE_POINTS_HIGH / native_pixels_per_point.max(1e-3);
    if zoom.is_finite() { zoom.clamp(0.2, 16.0) } else { scale }
}

const STORAGE_KEY: &str = "warpscope-controls";

impl WarpscopeApp {
    pub fn new(cc: &eframe::CreationContext<'_>, options: Options) -> anyhow::Result<WarpscopeApp> {
        let rs = cc
            .wgpu_render_state
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("the window needs the wgpu renderer"))?;
        let gpu = Gpu {
            device: rs.device.clone(),
            queue: rs.queue.clone(),
            info: rs.adapter.get_info(),
            limits: rs.device.limits(),
        };
        #[cfg(not(target_arch = "wasm32"))]
        let lost = crate::gpu::LostDevice::watch(&rs.device);
        #[cfg(target_arch = "wasm32")]
        let lost = crate::gpu::LostDevice::watch_then(&rs.device, |why| {
            browser::device_lost(&device_lost_message(why))
        });
        let points = PointCloudResources::new(&gpu, rs.target_format)?;
        rs.renderer.write().callback_resources.insert(points);
        let (painter, meshes) = crate::figure::meshes::mesh_painter(&gpu, rs.target_format)?;
        rs.renderer.write().callback_resources.insert(meshes);
        cc.egui_ctx.add_plugin(painter);
        // The panel has no fill of its own (see `ui`): text fields keep a light grey to
        // stand out from the light theme's white.
        cc.egui_ctx
            .style_mut_of(egui::Theme::Light, |s| s.visuals.extreme_bg_color = egui::Color32::from_gray(234));
        crate::figure::fonts::install(&cc.egui_ctx);
        cc.egui_ctx.set_zoom_factor(options.scale);
        let deck = options.deck.clone().map(|d| {
            let mut state = DeckState::new(d.slides.len());
            state.appendix = d.lecture;
            state.index = options.first_slide.min(d.slides.len() - 1);
            state.footer = options.footer;
            // Screenshots want each slide's end state, not its build-up.
            if options.screenshot_dir.is_some() {
                state.speed = 64.0;
            }
            (d, state)
        });
        let first =
            deck.as_ref().map_or(options.scene.clone(), |(d, state)| d.slides[state.index].scene.clone());
        let base = Scene::load(&first)?;
        // The typed functions of the first scene run before the window opens, so that a
        // bad f is an error on the command line rather than a status line (a page, which
        // cannot wait, says it where the figure goes).
        #[cfg(not(target_arch = "wasm32"))]
        base.realised(&gpu)?;
        // Settings persist between runs of the window (not of a deck, which sets its own).
        let saved: Option<Controls> = if deck.is_none() {
            cc.storage.and_then(|s| eframe::get_value(s, STORAGE_KEY)).filter(|c: &Controls| c.scene == first)
        } else {
            None
        };
        let mut controls = saved.unwrap_or_else(|| Controls::from_scene(&base, &first));
        // An N on the command line is drawn at the default pace for that N.
        if let Some(n) = options.n {
            controls.n = n.min(controls::MAX_WINDOW_SAMPLES);
            controls.rate = controls::default_rate(controls.n);
        }
        let mut app = WarpscopeApp {
            gpu,
            controls,
            base,
            session: None,
            slots: Vec::new(),
            deck,
            options,
            status: String::new(),
            marks_width: 0.0,
            orbit: crate::figure::model::DEFAULT_ORBIT,
            ladders: Ladders::default(),
            automation: Automation::default(),
            actions: PanelActions::default(),
            shown: Shown { speed: 1.0, ..Default::default() },
            slide_edits: Default::default(),
            edited: false,
            realising: None,
            lost,
            #[cfg(target_arch = "wasm32")]
            download: None,
        };
        app.automation.loaded_at = Some(web_time::Instant::now());
        app.restart(rs);
        Ok(app)
    }

    /// The slide shown (lecture mode), counted from 0.
    pub fn slide(&self) -> Option<usize> {
        self.deck.as_ref().map(|(_, state)| state.index)
    }

    /// Whether the scene is still being realised, sampling, binning or integrating.
    pub fn is_busy(&self) -> bool {
        self.realising.is_some() || self.session.as_ref().is_some_and(Session::is_busy)
    }

    /// The scene shown, as the window built it.
    pub fn scene(&self) -> Option<&Scene> {
        self.session.as_ref().map(Session::scene)
    }

    /// The figure shown.
    pub fn figure(&self) -> Option<&Figure> {
        self.session.as_ref().map(Session::figure)
    }

    /// What went wrong last, if anything.
    /// The device and queue the app draws and computes with (the window's own).
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    pub fn status(&self) -> &str {
        &self.status
    }

    /// Shows slide `index` of the deck: as it was left, if it was edited, else its scene.
    fn show_slide(&mut self, index: usize, source: &str, rs: &egui_wgpu::RenderState) {
        let Some(mut edited) = self.slide_edits.get(&index).cloned() else {
            self.load(source, rs);
            return;
        };
        // The theme is the window's, not the slide's.
        edited.dark = self.controls.dark;
        match Scene::load(source) {
            // Edits that no longer make a scene (a field left half typed) are dropped: the
            // slide opens as the deck gives it, never under the last slide's figure.
            Ok(scene) if edited.scene(&scene).is_ok() => {
                self.automation.loaded_at = Some(web_time::Instant::now());
                self.automation.first_frame = None;
                self.base = scene;
                self.controls = edited;
                self.restart(rs);
            }
            _ => {
                self.slide_edits.remove(&index);
                self.load(source, rs);
            }
        }
    }

    fn load(&mut self, source: &str, rs: &egui_wgpu::RenderState) {
        self.open(source, Scene::load(source), rs);
    }

    /// Opens `scene` (as read from `source`), or says why it cannot be.
    fn open(
        &mut self,
        source: &str,
        scene: Result<Scene, crate::scene::SceneError>,
        rs: &egui_wgpu::RenderState,
    ) {
        self.automation.loaded_at = Some(web_time::Instant::now());
        self.automation.first_frame = None;
        match scene {
            Ok(scene) => {
                let dark = self.controls.dark;
                self.controls = self.fresh_controls(&scene, source);
                self.controls.dark = dark;
                self.base = scene;
                self.restart(rs);
            }
            Err(e) => self.status = format!("cannot open {source}: {e}"),
        }
    }

    /// The panel's settings for `scene` as it opens, before anything is edited: the pace
    /// kept, and the command line's N (the window's limit on N applied).
    fn fresh_controls(&self, scene: &Scene, source: &str) -> Controls {
        let mut controls = Controls::from_scene(scene, source);
        controls.rate = self.controls.rate;
        if let Some(n) = self.options.n {
            controls.n = n.min(controls::MAX_WINDOW_SAMPLES);
            controls.rate = controls::default_rate(controls.n);
        }
        controls
    }

    /// Starts sampling the scene the controls describe from sample 0.
    fn restart(&mut self, rs: &egui_wgpu::RenderState) {
        // A field being typed keeps the figure shown; the panel says what is wrong.
        let scene = match self.controls.scene(&self.base) {
            Ok(s) => s,
            Err(e) => {
                self.status = e;
                return;
            }
        };
        // Edited: other than the scene its file opens as (with the command line's N).
        let fresh = self.fresh_controls(&self.base, &self.controls.scene).scene(&self.base);
        self.edited = !fresh.is_ok_and(|fresh| scene.to_toml() == fresh.to_toml());
        // The typed functions run on the GPU first: natively waited for, in a browser (which
        // cannot wait) polled a frame at a time, the figure blank meanwhile.
        let gpu = self.gpu.clone();
        self.realising = Some(Box::pin(async move { scene.realised_async(&gpu).await }));
        self.session = None;
        self.take_in_realised(rs, cfg!(not(target_arch = "wasm32")));
    }

    /// Starts the session once the scene's typed functions have run (with `wait`, waiting
    /// for them). A scene that cannot run (its typed f fails on the GPU) shows why in place
    /// of the figure: never the previous scene's figure under this one's title.
    fn take_in_realised(&mut self, rs: &egui_wgpu::RenderState, wait: bool) {
        let Some(realising) = self.realising.as_mut() else { return };
        let realised = if wait {
            self.gpu.block_on(realising.as_mut())
        } else {
            self.gpu.poll();
            let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
            match realising.as_mut().poll(&mut cx) {
                std::task::Poll::Ready(r) => r,
                std::task::Poll::Pending => return,
            }
        };
        self.realising = None;
        let scene = match realised {
            Ok(s) => s,
            Err(e) => {
                self.status = e.to_string();
                return;
            }
        };
        match Session::new(&self.gpu, scene, &self.ladders, true) {
            Ok(session) => {
                // Each point panel draws from the session's buffer.
                let mut renderer = rs.renderer.write();
                let points =
                    renderer.callback_resources.get_mut::<PointCloudResources>().expect("inserted at start");
                points.clear_views();
                let views = session.figure().panels.iter().filter(|p| matches!(p, Panel::Points(_))).count();
                self.slots = (0..views).map(|_| points.add_cloud(session.buffer())).collect();
                self.session = Some(session);
                self.status.clear();
            }
            Err(e) => {
                self.status = format!("{e:#}");
                self.session = None;
            }
        }
    }

    /// Advances the session by a frame: this frame's samples at the panel's rate (all at
    /// once unless progressive), the integrations at `speed`; returns whether it goes on.
    fn step(&mut self, speed: f32, paused: bool) -> bool {
        let Some(session) = self.session.as_mut() else { return false };
        let n = session.scene().n as u32;
        let rate = if self.controls.progressive { (self.controls.rate as f32 * speed) as u32 } else { n };
        match session.step_paused(&self.gpu, Pace::frame(rate, speed), paused) {
            Ok(busy) => busy,
            Err(e) => {
                self.status = e.to_string();
                false
            }
        }
    }
}

/// What the app says once its GPU device is lost, and how to start again.
pub fn device_lost_message(why: &str) -> String {
    let again = if cfg!(target_arch = "wasm32") { "reload the page" } else { "start warpscope again" };
    format!(
        "The GPU device was lost ({why}): warpscope can draw and compute nothing more; {again} to start afresh."
    )
}

impl eframe::App for WarpscopeApp {
    /// Advances the window a frame before it is drawn: the automation, the keys, dropped
    /// files, what the panel asked for last frame, and a step of the session.
    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        let Some(rs) = frame.wgpu_render_state().cloned() else { return };
        // A slide is the same share of the screen at every resolution: its zoom follows
        // the screen's height (a page's too, as the browser is resized).
        if self.deck.is_some() {
            let native = ctx.pixels_per_point() / ctx.zoom_factor();
            let high = ctx.content_rect().height() * ctx.pixels_per_point();
            let zoom = lecture_zoom(high, native, self.options.scale);
            if (zoom - ctx.zoom_factor()).abs() > 1e-3 {
                ctx.set_zoom_factor(zoom);
                ctx.request_repaint();
            }
        }
        // A lost device draws and computes nothing more: say so, once, and stop.
        if let Some(why) = self.lost.why() {
            let message = device_lost_message(&why);
            if self.status != message {
                self.status = message;
                self.session = None;
                self.realising = None;
                #[cfg(not(target_arch = "wasm32"))]
                eprintln!("{}", self.status);
            }
            #[cfg(target_arch = "wasm32")]
            browser::publish(self);
            return;
        }
        self.automate(ctx, &rs, frame);
        // A focused text field takes every key: the deck and Esc act only when none has it.
        let typing = ctx.egui_wants_keyboard_input();
        let mut slide = None;
        let mut left = None;
        self.shown = match self.deck.as_mut() {
            Some((deck, state)) => {
                let keys: deck::KeyOutcome =
                    if typing { Default::default() } else { ctx.input(|i| state.handle_keys(i)) };
                if keys.quit {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                if keys.left.is_some() || keys.reset {
                    slide = Some((state.index, deck.slides[state.index].scene.clone(), keys.reset));
                    left = keys.left;
                }
                Shown {
                    speed: state.speed,
                    paused: state.paused,
                    blank: state.blank,
                    panel_hidden: state.panel_hidden,
                    help: state.help,
                    footer: state.footer,
                }
            }
            None => {
                if !typing && ctx.input(|i| i.key_pressed(egui::Key::Escape)) {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                let help = ctx.input(|i| i.key_down(egui::Key::F1));
                Shown { speed: 1.0, paused: false, blank: false, panel_hidden: false, help, footer: true }
            }
        };
        if let Some(left) = left
            && self.edited
        {
            self.slide_edits.insert(left, self.controls.clone());
        }
        if let Some((index, scene, reset)) = slide {
            if reset {
                self.slide_edits.remove(&index);
            }
            self.show_slide(index, &scene, &rs);
        }
        // A scene file dropped on the window opens (on a page it comes as its bytes).
        let dropped = ctx.input(|i| i.raw.dropped_files.first().cloned());
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = dropped.as_ref().map(|f| f.path()).filter(|p| !p.as_os_str().is_empty()) {
            self.load(&path.display().to_string(), &rs);
        }
        #[cfg(target_arch = "wasm32")]
        {
            if let Some(file) = dropped {
                browser::read_dropped(file);
            }
            if let Some((name, bytes)) = browser::take_dropped() {
                let scene = bytes
                    .and_then(|b| String::from_utf8(b).map_err(|e| e.to_string()))
                    .map_err(|e| crate::scene::SceneError::Io {
                        path: name.clone(),
                        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
                    })
                    .and_then(|text| Scene::parse(&name, &text));
                self.open(&name, scene, &rs);
            }
        }
        // What the panel asked for as it was drawn.
        let mut actions = std::mem::take(&mut self.actions);
        if let Some(source) = actions.load.take() {
            self.load(&source, &rs);
        } else if actions.restart {
            self.restart(&rs);
        }
        if actions.export_png {
            self.export(true);
        }
        if actions.export_npy {
            self.export(false);
        }
        if let Some(path) = actions.save.take() {
            self.save_scene(&path);
        }
        self.take_in_realised(&rs, false);
        #[cfg(target_arch = "wasm32")]
        {
            self.take_in_download();
            if browser::take_png_request() {
                self.start_export(true, true);
            }
        }
        let sampling =
            !self.shown.blank && (self.step(self.shown.speed, self.shown.paused) || self.realising.is_some());
        #[cfg(target_arch = "wasm32")]
        {
            browser::publish(self);
            // A page answers its script's requests (app/browser.rs) within a quarter second.
            ctx.request_repaint_after(std::time::Duration::from_millis(250));
        }
        if sampling
            || self.options.frames.is_some() && !self.automation.timed
            || self.options.screenshot.is_some()
            || self.options.screenshot_dir.is_some()
        {
            ctx.request_repaint();
        }
    }

    /// Draws the frame: the panel (whose actions the next frame's `logic` takes), the
    /// figure, and the deck's overlays.
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let Shown { blank, panel_hidden, help, .. } = self.shown;
        if blank {
            egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |_| {});
            return;
        }
        // The widgets follow the figure's theme, and the panel is drawn on the clear colour
        // like the figure: on llvmpipe filling the panel's rectangle cost a quarter of a
        // frame (asin-2d: 30 -> 40 frames/s without it).
        let theme = if self.controls.dark { egui::Theme::Dark } else { egui::Theme::Light };
        if ui.ctx().theme() != theme {
            ui.ctx().set_theme(theme);
        }
        if !panel_hidden {
            let frame = egui::Frame::NONE.inner_margin(egui::Margin::symmetric(8, 6));
            egui::Panel::left("controls").frame(frame).resizable(true).default_size(260.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.actions =
                        controls_ui(ui, &mut self.controls, self.session.as_ref().map(Session::scene));
                    if !self.status.is_empty() {
                        ui.separator();
                        ui.label(&self.status);
                    }
                });
            });
            if self.actions != PanelActions::default() {
                ctx.request_repaint();
            }
        }
        let mut style = match self.deck {
            Some(_) => PlotStyle::slide(self.controls.dark),
            None if self.controls.dark => PlotStyle::dark(),
            None => PlotStyle::light(),
        };
        style.interactive = self.options.screenshot_dir.is_none() && self.options.screenshot.is_none();
        // The title and caption wrap short of the marks drawn over the top right.
        style.header_inset = self.marks_width;
        // No fill: the background is the clear colour (see `clear_color`).
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            let rect = ui.max_rect();
            if let Some(session) = &mut self.session {
                let edited = self.edited.then(|| crate::figure::model::edited_heading(session.scene()));
                let slide_caption = self
                    .deck
                    .as_ref()
                    .map(|(deck, state)| session.fill_caption(&deck.slides[state.index].caption));
                let figure = session.figure_mut();
                let footer = std::mem::take(&mut figure.footer);
                if self.shown.footer {
                    figure.footer.clone_from(&footer);
                }
                match (&self.deck, edited) {
                    (Some((deck, state)), Some((title, caption))) => {
                        figure.title = format!("{title}   ({})", deck.place(state.index));
                        figure.caption = format!("{caption}  ·  R resets the slide");
                    }
                    (Some((deck, state)), None) => {
                        let caption = slide_caption.unwrap_or_default();
                        deck.slides[state.index].dress(figure, &deck.place(state.index), caption);
                    }
                    (None, Some((title, caption))) => (figure.title, figure.caption) = (title, caption),
                    (None, None) => {}
                }
                let orbit = self.orbit;
                for panel in &mut figure.panels {
                    if let Panel::Points(p) = panel
                        && p.dims == 3
                    {
                        p.view_from_world = Some(crate::figure::model::sphere_view_at(orbit.0, orbit.1));
                    }
                }
                let drag = figure_ui(ui, rect, figure, &style, &self.slots);
                session.figure_mut().footer = footer;
                self.orbit.0 -= drag.x * 0.01;
                self.orbit.1 = (self.orbit.1 + drag.y * 0.01).clamp(-1.5, 1.5);
            } else if self.realising.is_some() {
                ui.label("running the scene's typed functions on the GPU...");
            } else {
                ui.colored_label(style.warning, &self.status);
            }
        });
        if help {
            help_ui(&ctx);
        }
        if let Some((_, state)) = &self.deck
            && self.options.screenshot_dir.is_none()
        {
            self.marks_width = deck_marks_ui(&ctx, state);
        } else {
            self.marks_width = 0.0;
        }
    }

    fn clear_color(&self, _visuals: &egui::Visuals) -> [f32; 4] {
        let style = if self.controls.dark { PlotStyle::dark() } else { PlotStyle::light() };
        if self.deck.as_ref().is_some_and(|(_, s)| s.blank) {
            return [0.0, 0.0, 0.0, 1.0];
        }
        style.background.to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // A deck sets its own scenes; a timing or screenshot run is not a user's choice.
        let automated = self.options.frames.is_some()
            || self.options.n.is_some()
            || self.options.screenshot.is_some()
            || self.options.screenshot_dir.is_some();
        if self.deck.is_none() && !automated {
            eframe::set_value(storage, STORAGE_KEY, &self.controls);
        }
    }
}

/// A browser has no native window: the same app runs there as a page (not built yet).
#[cfg(target_arch = "wasm32")]
pub fn run(_: Options, _: bool) -> anyhow::Result<()> {
    anyhow::bail!("in a browser warpscope runs as a page, not in a native window")
}

/// Opens the window (or the full-screen presentation) and runs until it closes.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(options: Options, fullscreen: bool) -> anyhow::Result<()> {
    let title = match &options.deck {
        Some(d) => format!("warpscope: {}", d.title),
        None => "warpscope".to_string(),
    };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 720.0])
            .with_fullscreen(fullscreen),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        &title,
        native,
        Box::new(move |cc| {
            let mut app = WarpscopeApp::new(cc, options)
                .map_err(|e| -> Box<dyn std::error::Error + Send + Sync> { e.into() })?;
            app.automation.fullscreen = fullscreen;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("the window failed: {e}"))
}
