//! Lecture decks: an ordered list of scenes with titles and captions, stepped with the
//! keys a presentation clicker sends.

use crate::scene::{MAX_FILE_BYTES, Scene, SceneError, line_column, read_text, toml_error};
use serde::Deserialize;
use thiserror::Error;

pub const BUILTIN_DECK: &str = include_str!("../../assets/decks/lecture.toml");

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slide {
    /// A built-in scene name or a scene file path.
    pub scene: String,
    pub title: String,
    /// At most two lines in the hall's type: what the slide shows.
    pub caption: String,
    /// The speaker's notes: the lecture's words for the slide and what its caption leaves
    /// out, with the same placeholders a caption fills from the run. Not projected.
    #[serde(default)]
    pub notes: String,
    /// Text drawn as a panel before the scene's: the lecture's code, a recipe, a derivation.
    #[serde(default)]
    pub aside: Option<Aside>,
    /// The scene's panels this slide leaves to the explorer, by the start of their titles
    /// (a slide shows at most three panels). A point view is always shown.
    #[serde(default)]
    pub hide: Vec<String>,
}

/// A slide's text panel, set in type of one width so that code and aligned lines read.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aside {
    pub title: String,
    pub text: String,
}

impl Aside {
    /// The figure's panel of this text.
    pub fn panel(&self) -> crate::figure::model::Panel {
        crate::figure::model::Panel::Text(crate::figure::model::TextPanel {
            title: self.title.clone(),
            text: self.text.trim_end().to_string(),
        })
    }
}

impl Slide {
    /// Whether the slide leaves `panel` out.
    pub fn hides(&self, panel: &crate::figure::model::Panel) -> bool {
        self.hide.iter().any(|start| panel.title().starts_with(start.as_str()))
    }

    /// A figure of this slide's scene as the deck shows it: the slide's title with its
    /// `place` in the deck ([`Deck::place`]), its caption (filled from the run), its text
    /// panel first, the panels it hides left out. The figure may be dressed again: the text
    /// is not doubled.
    pub fn dress(&self, figure: &mut crate::figure::Figure, place: &str, caption: String) {
        figure.title = format!("{}   ({place})", self.title);
        figure.caption = caption;
        figure.panels.retain(|p| matches!(p, crate::figure::model::Panel::Points(_)) || !self.hides(p));
        if let Some(aside) = &self.aside
            && !matches!(figure.panels.first(), Some(crate::figure::model::Panel::Text(_)))
        {
            figure.panels.insert(0, aside.panel());
        }
    }
}

#[derive(Clone, Debug)]
pub struct Deck {
    pub title: String,
    /// The lecture's slides, then the appendix's.
    pub slides: Vec<Slide>,
    /// How many of them are the lecture's: the appendix starts there.
    pub lecture: usize,
}

/// A deck as its file holds it, each slide with its place in the text: the lecture's
/// `[[slides]]`, then `[[appendix]]` slides of what the lecture does not have.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DeckFile {
    title: String,
    slides: Vec<toml::Spanned<Slide>>,
    #[serde(default)]
    appendix: Vec<toml::Spanned<Slide>>,
}

#[derive(Debug, Error)]
pub enum DeckError {
    #[error("{path}:{line}:{column}: {message}")]
    Parse { path: String, line: usize, column: usize, message: String },
    #[error("{path}: a deck needs at least one [[slides]]")]
    Empty { path: String },
    #[error("{path}:{line}:{column}: slide {slide}: {source}")]
    Slide { path: String, line: usize, column: usize, slide: usize, source: Box<SceneError> },
    #[error("cannot read deck {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("slide {slide}: the deck has slides 1 to {len}")]
    NoSlide { slide: usize, len: usize },
}

impl Deck {
    /// Parses a deck; every slide's scene must load (its typed functions run when the
    /// slide is shown, on the window's device).
    pub fn parse(path: &str, text: &str) -> Result<Deck, DeckError> {
        let at = |offset: usize, message: String| {
            let (line, column) = line_column(text, offset);
            DeckError::Parse { path: path.into(), line, column, message }
        };
        let file: DeckFile = toml::from_str(text).map_err(|e| {
            let (offset, message) = toml_error(text, &e);
            at(offset, message)
        })?;
        if file.slides.is_empty() {
            return Err(DeckError::Empty { path: path.into() });
        }
        let lecture = file.slides.len();
        let slides: Vec<toml::Spanned<Slide>> = file.slides.into_iter().chain(file.appendix).collect();
        for (i, slide) in slides.iter().enumerate() {
            Scene::load(&slide.get_ref().scene).map_err(|source| {
                let (line, column) = line_column(text, slide.span().start);
                DeckError::Slide { path: path.into(), line, column, slide: i + 1, source: Box::new(source) }
            })?;
        }
        Ok(Deck {
            title: file.title,
            slides: slides.into_iter().map(toml::Spanned::into_inner).collect(),
            lecture,
        })
    }

    /// Where slide `index` (from 0) is, as its title says: "3/31" in the lecture,
    /// "appendix 1/3" after it.
    pub fn place(&self, index: usize) -> String {
        if index < self.lecture {
            format!("{}/{}", index + 1, self.lecture)
        } else {
            format!("appendix {}/{}", index - self.lecture + 1, self.slides.len() - self.lecture)
        }
    }

    /// The index of slide `slide`, counted from 1 (as the deck shows it).
    pub fn slide_index(&self, slide: usize) -> Result<usize, DeckError> {
        let len = self.slides.len();
        if (1..=len).contains(&slide) { Ok(slide - 1) } else { Err(DeckError::NoSlide { slide, len }) }
    }

    /// The lecture deck.
    pub fn builtin() -> Result<Deck, DeckError> {
        Deck::parse("assets/decks/lecture.toml", BUILTIN_DECK)
    }

    pub fn load(path: Option<&str>) -> Result<Deck, DeckError> {
        match path {
            None => Deck::builtin(),
            Some(p) => {
                let text = read_text(std::path::Path::new(p), MAX_FILE_BYTES)
                    .map_err(|source| DeckError::Io { path: p.into(), source })?;
                Deck::parse(p, &text)
            }
        }
    }
}

/// Where a presentation is, and what is shown.
#[derive(Clone, Debug, PartialEq)]
pub struct DeckState {
    pub index: usize,
    pub len: usize,
    /// The first of the appendix's slides (`len` when the deck has none).
    pub appendix: usize,
    pub blank: bool,
    pub panel_hidden: bool,
    pub help: bool,
    /// The footer's chi-square, dof and seed shown (key I): hidden on the projector.
    pub footer: bool,
    pub paused: bool,
    /// Multiplies the samples added per frame (keys + and -).
    pub speed: f32,
    /// Digits typed toward a slide number; Enter goes there.
    pub typed: String,
    /// Esc was pressed once: a second Esc (or Q) quits.
    pub quit_armed: bool,
}

/// What a frame's keys ask of the app.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KeyOutcome {
    /// The slide left for another (`DeckState::index` is the new one).
    pub left: Option<usize>,
    /// The slide shown goes back to its scene as the deck gives it, its edits dropped.
    pub reset: bool,
    pub quit: bool,
}

const DIGITS: [egui::Key; 10] = [
    egui::Key::Num0,
    egui::Key::Num1,
    egui::Key::Num2,
    egui::Key::Num3,
    egui::Key::Num4,
    egui::Key::Num5,
    egui::Key::Num6,
    egui::Key::Num7,
    egui::Key::Num8,
    egui::Key::Num9,
];

impl DeckState {
    pub fn new(len: usize) -> DeckState {
        DeckState {
            index: 0,
            len,
            appendix: len,
            blank: false,
            panel_hidden: true,
            help: false,
            footer: false,
            paused: false,
            speed: 1.0,
            typed: String::new(),
            quit_armed: false,
        }
    }

    /// Applies this frame's keys. The app calls it only while no widget has the keyboard:
    /// a focused text field takes every key.
    pub fn handle_keys(&mut self, input: &egui::InputState) -> KeyOutcome {
        use egui::Key;
        let before = self.index;
        let mut out = KeyOutcome::default();
        let pressed = |k: Key| input.key_pressed(k);
        // Esc closes the help, then drops a slide number being typed, then asks to quit.
        if pressed(Key::Escape) {
            if self.help {
                self.help = false;
            } else if !self.typed.is_empty() {
                self.typed.clear();
            } else if self.quit_armed {
                out.quit = true;
            } else {
                self.quit_armed = true;
            }
            return out;
        }
        if pressed(Key::Q) {
            out.quit = true;
            return out;
        }
        if input.events.iter().any(|e| matches!(e, egui::Event::Key { pressed: true, .. })) {
            self.quit_armed = false;
        }
        for (digit, k) in DIGITS.iter().enumerate() {
            if pressed(*k) && self.typed.len() < 4 {
                self.typed.push(char::from(b'0' + digit as u8));
            }
        }
        if pressed(Key::Enter) && !self.typed.is_empty() {
            if let Ok(n) = self.typed.parse::<usize>()
                && (1..=self.len).contains(&n)
            {
                self.index = n - 1;
            }
            self.typed.clear();
        }
        if pressed(Key::Backspace) && !self.typed.is_empty() {
            self.typed.pop();
        } else if pressed(Key::ArrowLeft)
            || pressed(Key::PageUp)
            || pressed(Key::ArrowUp)
            || pressed(Key::Backspace)
        {
            self.index = self.index.saturating_sub(1);
        }
        if pressed(Key::ArrowRight)
            || pressed(Key::Space)
            || pressed(Key::PageDown)
            || pressed(Key::ArrowDown)
        {
            self.index = (self.index + 1).min(self.len - 1);
        }
        if pressed(Key::Home) {
            self.index = 0;
        }
        if pressed(Key::End) {
            self.index = self.appendix.min(self.len) - 1;
        }
        // A: to the appendix, and back to the lecture's last slide.
        if pressed(Key::A) && self.appendix < self.len {
            self.index = if self.index < self.appendix { self.appendix } else { self.appendix - 1 };
        }
        if pressed(Key::B) {
            self.blank = !self.blank;
        }
        if pressed(Key::H) {
            self.panel_hidden = !self.panel_hidden;
        }
        if pressed(Key::F1) || input.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "?")) {
            self.help = !self.help;
        }
        if pressed(Key::I) {
            self.footer = !self.footer;
        }
        if pressed(Key::P) {
            self.paused = !self.paused;
        }
        if pressed(Key::R) {
            out.reset = true;
        }
        if pressed(Key::Plus) || pressed(Key::Equals) {
            self.speed = (self.speed * 2.0).min(64.0);
        }
        if pressed(Key::Minus) {
            self.speed = (self.speed / 2.0).max(1.0 / 64.0);
        }
        out.left = (self.index != before).then_some(before);
        out
    }
}

/// The keyboard shortcuts, as the help overlay lists them.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Right, Space, PageDown", "next slide"),
    ("Left, PageUp, Backspace", "previous slide"),
    ("Home / End", "first / last slide of the lecture"),
    ("A", "the appendix: what warpscope adds to the lecture (A again: back)"),
    ("digits, then Enter", "go to that slide (15 Enter)"),
    ("B", "blank the screen"),
    ("H", "hide or show the panel"),
    ("P", "pause or resume sampling and integration"),
    ("I", "show or hide the footer (chi-square, dof, seed)"),
    ("R", "reset the slide to its scene (edits are kept until then)"),
    ("+ / -", "sample and integrate faster / slower"),
    ("F1 or ?", "this help (Esc closes it)"),
    ("Esc twice, or Q", "quit"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::model::fill_caption;
    use crate::integrate::trace::{Trace, TracePoint};

    /// Every number a slide's or a built-in scene's caption quotes from its run is a
    /// placeholder the run fills: none is left unfilled once each method has a point, and
    /// none names a method the scene does not have.
    #[test]
    fn every_caption_placeholder_is_filled_from_the_run() {
        let deck = Deck::builtin().unwrap();
        let captions =
            deck.slides
                .iter()
                .flat_map(|s| [(s.scene.clone(), s.caption.clone()), (s.scene.clone(), s.notes.clone())])
                .chain(crate::scene::BUILTIN_SCENES.iter().map(|(name, _)| {
                    (name.to_string(), crate::scene::Scene::builtin(name).unwrap().caption)
                }));
        for (scene, caption) in captions {
            let methods = crate::scene::Scene::builtin(&scene)
                .unwrap()
                .integration
                .map_or(0, |spec| spec.methods.len());
            let trace = |k: usize| Trace {
                label: format!("method {k}"),
                estimator: crate::integrate::method::Estimator::Uniform,
                sampler: crate::sampling::Sampler::Independent,
                pdf: None,
                pdf_scale: 1.0,
                model: crate::integrate::estimate::ErrorModel::Deterministic,
                points: vec![TracePoint {
                    samples: 1 << 20,
                    estimate: 1.0 + k as f64,
                    half_width: 0.1 * k as f64,
                }],
                warnings: Vec::new(),
                done: true,
            };
            let traces: Vec<Trace> = (1..=methods).map(trace).collect();
            let filled = fill_caption(&caption, 0.0, &traces);
            // Notes may quote code: its braces are not placeholders.
            let placeholders = ["{width:", "{error:", "{n:", "{narrower:", "{ratio:", "..."];
            assert!(!placeholders.iter().any(|p| filled.contains(p)), "{scene}: {filled}");
            assert!(caption.contains("void ") || !filled.contains('{'), "{scene}: {filled}");
            // A method the scene lacks is named as written, never filled.
            assert!(fill_caption("{error:99}", 0.0, &traces).contains('{'));
        }
    }
}
