//! What runs the window unattended: frame timing (`--frames`), screenshots of the window
//! and of every slide (`--screenshot`, `--screenshots`), and the wait for full screen.
//! The window's drawing does not depend on it; `ui()` calls [`WarpscopeApp::automate`] once
//! a frame.

use super::WarpscopeApp;

/// A screenshot on its way from the renderer.
type PendingShot = std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>;

/// The state of the window's automation.
#[derive(Default)]
pub(super) struct Automation {
    frame: u32,
    started: Option<web_time::Instant>,
    /// Seconds of the timed frames spent building the UI, tessellating and recording the
    /// frame: eframe's `cpu_usage`, which leaves out acquiring, submitting and presenting.
    timed_cpu: f64,
    shot: PendingShot,
    shot_saved: bool,
    /// Whether every slide `--frames` times has been timed (a page publishes it as `timed`).
    pub(super) timed: bool,
    /// Frames the slide has been done for, and whether its screenshot is on its way
    /// (`screenshot_dir`).
    settled_frames: u32,
    shot_requested: bool,
    /// Whether the window was opened full screen: its slides are shot once it is.
    pub(super) fullscreen: bool,
    /// Frames spent waiting for full screen (shots go ahead after FULL_SCREEN_WAIT).
    waited_frames: u32,
    /// When the scene shown was asked for (a key, a click, the automation), and how long
    /// its first frame then took to begin.
    pub(super) loaded_at: Option<web_time::Instant>,
    pub(super) first_frame: Option<std::time::Duration>,
    /// The timed frames' reports, one a slide (`--frames`; a page's `?frames=N`).
    pub(super) reports: Vec<FrameReport>,
    /// When the screenshots began (`screenshot_dir`, once the window is full screen), and
    /// whether their estimate, made from the first slide's time, has been said.
    shots_started: Option<web_time::Instant>,
    shots_estimated: bool,
}

/// What `--frames N` measured of a slide (or the one scene).
pub(super) struct FrameReport {
    /// The slide timed, counted from 1 (None: the one scene of the window).
    pub slide: Option<usize>,
    pub frames_per_second: f64,
    /// The line `--frames` prints.
    pub text: String,
}

/// Frames a slide's screenshot waits for the window to reach full screen before it is
/// taken as it is.
const FULL_SCREEN_WAIT: u32 = 600;

/// Whether the viewport is full screen at its monitor's size (a window manager on a loaded
/// machine answers the request some frames late).
fn is_full_screen(v: &egui::ViewportInfo) -> bool {
    let sized = match (v.monitor_size, v.inner_rect) {
        (Some(monitor), Some(inner)) => (inner.size() - monitor).length() < 1.0,
        _ => true,
    };
    v.fullscreen == Some(true) && sized
}

impl WarpscopeApp {
    /// One frame of automation: counts and times it, takes the screenshots asked for,
    /// steps a timed or photographed deck, and closes the window when all is done.
    pub(super) fn automate(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        frame: &eframe::Frame,
    ) {
        // Frames are timed as projected: from when the window is full screen, and the
        // slide's own GPU work (its views' and the integrations' set-up) is done.
        let awaiting_full_screen = self.awaiting_full_screen(ctx);
        // (A page realises a typed scene over several frames, before its session exists.)
        let preparing = self.realising.is_some()
            || self.session.as_ref().is_some_and(crate::session::Session::is_preparing);
        if awaiting_full_screen || preparing && self.options.frames.is_some() {
            self.automation.frame = 0;
        }
        self.automation.frame += 1;
        if let Some(at) = self.automation.loaded_at
            && self.automation.first_frame.is_none()
        {
            self.automation.first_frame = Some(at.elapsed());
        }
        if self.automation.frame == 2 {
            self.automation.started = Some(web_time::Instant::now());
            self.automation.timed_cpu = 0.0;
        } else if self.automation.frame > 2 {
            self.automation.timed_cpu += f64::from(frame.info().cpu_usage.unwrap_or(0.0));
        }
        self.screenshot_step(ctx);
        self.slide_screenshots(ctx, rs, awaiting_full_screen);
        if let Some(limit) = self.options.frames
            && self.automation.frame > limit
            && !self.automation.timed
        {
            if let Some(t) = self.automation.started {
                let seconds = t.elapsed().as_secs_f64();
                let points = self.session.as_ref().map_or(0, |s| s.count());
                let size = ctx.content_rect().size() * ctx.pixels_per_point();
                let integrated: u64 = self
                    .session
                    .as_ref()
                    .map_or(0, |s| s.integrations().iter().map(|i| i.trace.samples()).sum());
                let batches: Vec<String> = self
                    .session
                    .as_ref()
                    .map(|s| s.integrations().iter().map(|i| i.batch.unwrap_or(0).to_string()).collect())
                    .unwrap_or_default();
                let integration = if integrated > 0 {
                    format!(", {integrated} integration samples merged, batches of {}", batches.join("/"))
                } else {
                    String::new()
                };
                let slide = match &self.deck {
                    Some((deck, state)) => {
                        format!("slide {} ({}): ", state.index + 1, deck.slides[state.index].scene)
                    }
                    None => String::new(),
                };
                let triangles = rs
                    .renderer
                    .read()
                    .callback_resources
                    .get::<crate::figure::meshes::MeshResources>()
                    .map_or(0, |r| r.triangles_drawn().total());
                let rate = (limit - 1) as f64 / seconds;
                let report = format!(
                    "{slide}{} frames in {seconds:.3} s: {:.1} frames/s, {:.1} ms a frame before presenting \
                     ({points} points, {triangles} triangles, {}x{} pixels{integration})",
                    limit - 1,
                    rate,
                    1e3 * self.automation.timed_cpu / f64::from(limit - 1),
                    size.x.round(),
                    size.y.round()
                );
                #[cfg(not(target_arch = "wasm32"))]
                println!("{report}");
                self.automation.reports.push(FrameReport {
                    slide: self.deck.as_ref().map(|(_, state)| state.index + 1),
                    frames_per_second: rate,
                    text: report,
                });
            }
            // A deck times every slide in turn.
            match self.deck.as_mut() {
                Some((deck, state)) if state.index + 1 < state.len && !self.options.time_one_slide => {
                    state.index += 1;
                    let scene = deck.slides[state.index].scene.clone();
                    self.load(&scene, rs);
                    self.automation.frame = 0;
                    self.automation.started = None;
                }
                _ => self.automation.timed = true,
            }
        }
        // A page has no window to close: it goes on showing the last slide timed.
        #[cfg(not(target_arch = "wasm32"))]
        if self.automation.timed && (self.options.screenshot.is_none() || self.automation.shot_saved) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// Lecture mode with a screenshot directory: once the slide has settled, asks for a
    /// screenshot, writes it, and goes on to the next slide; quits after the last.
    fn slide_screenshots(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        awaiting_full_screen: bool,
    ) {
        let Some(dir) = self.options.screenshot_dir.clone() else { return };
        let Some(index) = self.slide() else { return };
        let image = self.automation.shot.lock().expect("not poisoned").take();
        if let Some(image) = image {
            let path = dir.join(format!("slide-{:02}.png", index + 1));
            let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            let [w, h] = image.size;
            let meta = vec![("Software".to_string(), format!("warpscope {}", crate::VERSION))];
            match crate::figure::render::write_png(&path, w as u32, h as u32, &rgba, &meta) {
                Ok(()) => eprintln!("wrote {}", path.display()),
                Err(e) => eprintln!("screenshot failed: {:#}", anyhow::Error::from(e)),
            }
            self.automation.shot_requested = false;
            let Some((deck, state)) = self.deck.as_mut() else { return };
            // Long work says how long, once its first part has run: the first slide's time
            // for each of them.
            if let (false, Some(started)) = (self.automation.shots_estimated, self.automation.shots_started) {
                self.automation.shots_estimated = true;
                let estimate = started.elapsed().as_secs_f64() * state.len as f64 / (state.index + 1) as f64;
                if estimate > 10.0 && state.index + 1 < state.len {
                    eprintln!("{} slides' screenshots: about {estimate:.0} s in all at this rate", state.len);
                }
            }
            if state.index + 1 >= state.len {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                return;
            }
            state.index += 1;
            let scene = deck.slides[state.index].scene.clone();
            self.automation.settled_frames = 0;
            self.load(&scene, rs);
            return;
        }
        // As projected: not before the window is full screen.
        if awaiting_full_screen {
            self.automation.settled_frames = 0;
            return;
        }
        self.automation.shots_started.get_or_insert_with(web_time::Instant::now);
        // A few frames after the slide is done, so what was last drawn is on screen.
        if !self.is_busy() {
            self.automation.settled_frames += 1;
            if self.automation.settled_frames == 1
                && let (Some(at), Some(first)) = (self.automation.loaded_at, self.automation.first_frame)
            {
                eprintln!(
                    "slide {}: first frame {:.0} ms after it was asked for, settled after {:.2} s",
                    index + 1,
                    first.as_secs_f64() * 1e3,
                    at.elapsed().as_secs_f64()
                );
            }
        }
        if self.automation.settled_frames >= 3 && !self.automation.shot_requested {
            let pending = self.automation.shot.clone();
            ctx.request_screenshot(move |image| {
                *pending.lock().expect("not poisoned") = Some(image);
            });
            self.automation.shot_requested = true;
        }
    }

    /// Whether the window, opened full screen, is not yet at its monitor's size (for up to
    /// FULL_SCREEN_WAIT frames). Without a window manager nothing answers the full-screen
    /// request (bare Xvfb): the monitor is filled by hand.
    fn awaiting_full_screen(&mut self, ctx: &egui::Context) -> bool {
        if !self.automation.fullscreen || self.automation.waited_frames >= FULL_SCREEN_WAIT {
            return false;
        }
        // Once there, the user may leave full screen: nothing is forced again.
        if ctx.input(|i| is_full_screen(i.viewport())) {
            self.automation.waited_frames = FULL_SCREEN_WAIT;
            return false;
        }
        self.automation.waited_frames += 1;
        if let Some(monitor) = ctx.input(|i| i.viewport().monitor_size) {
            ctx.send_viewport_cmd(egui::ViewportCommand::OuterPosition(egui::Pos2::ZERO));
            ctx.send_viewport_cmd(egui::ViewportCommand::InnerSize(monitor));
        }
        ctx.request_repaint();
        true
    }

    /// Asks for a screenshot at frame 5 and writes it once it arrives.
    fn screenshot_step(&mut self, ctx: &egui::Context) {
        let Some(path) = self.options.screenshot.clone() else { return };
        if self.automation.frame == 5 {
            let pending = self.automation.shot.clone();
            ctx.request_screenshot(move |image| {
                *pending.lock().expect("not poisoned") = Some(image);
            });
        }
        let image = self.automation.shot.lock().expect("not poisoned").take();
        if let Some(image) = image {
            let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            let [w, h] = image.size;
            let meta = vec![("Software".to_string(), format!("warpscope {}", crate::VERSION))];
            self.status = match crate::figure::render::write_png(&path, w as u32, h as u32, &rgba, &meta) {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => format!("screenshot failed: {:#}", anyhow::Error::from(e)),
            };
            eprintln!("{}", self.status);
            self.automation.shot_saved = true;
        }
    }
}
