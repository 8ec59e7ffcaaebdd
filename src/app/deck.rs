//! Lecture decks: an ordered list of scenes with titles and captions, stepped with the
//! keys a presentation clicker sends.

use serde::Deserialize;

pub const BUILTIN_DECK: &str = include_str!("../../assets/decks/lecture.toml");

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slide {
    /// A built-in scene name or a scene file path.
    pub scene: String,
    pub title: String,
    pub caption: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deck {
    pub title: String,
    pub slides: Vec<Slide>,
}

impl Deck {
    /// Parses a deck; every slide's scene must load.
    pub fn parse(path: &str, text: &str) -> Result<Deck, String> {
        let deck: Deck = toml::from_str(text).map_err(|e| format!("{path}: {}", e.message()))?;
        if deck.slides.is_empty() {
            return Err(format!("{path}: a deck needs at least one [[slides]]"));
        }
        for (i, slide) in deck.slides.iter().enumerate() {
            crate::scene::Scene::load(&slide.scene).map_err(|e| format!("{path}: slide {}: {e}", i + 1))?;
        }
        Ok(deck)
    }

    /// The lecture deck (its typed scene needs the GPU to load).
    pub fn builtin() -> Result<Deck, String> {
        Deck::parse("assets/decks/lecture.toml", BUILTIN_DECK)
    }

    pub fn load(path: Option<&str>) -> Result<Deck, String> {
        match path {
            None => Deck::builtin(),
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read deck {p}: {e}"))?;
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
    pub blank: bool,
    pub panel_hidden: bool,
    pub help: bool,
    pub paused: bool,
    /// Multiplies the samples added per frame (keys + and -).
    pub speed: f32,
}

impl DeckState {
    pub fn new(len: usize) -> DeckState {
        DeckState { index: 0, len, blank: false, panel_hidden: true, help: false, paused: false, speed: 1.0 }
    }

    /// Applies this frame's keys; returns whether the slide changed.
    pub fn handle_keys(&mut self, input: &egui::InputState) -> bool {
        use egui::Key;
        let before = self.index;
        let pressed = |k: Key| input.key_pressed(k);
        if pressed(Key::ArrowRight)
            || pressed(Key::Space)
            || pressed(Key::PageDown)
            || pressed(Key::ArrowDown)
        {
            self.index = (self.index + 1).min(self.len - 1);
        }
        if pressed(Key::ArrowLeft) || pressed(Key::PageUp) || pressed(Key::ArrowUp) || pressed(Key::Backspace)
        {
            self.index = self.index.saturating_sub(1);
        }
        if pressed(Key::Home) {
            self.index = 0;
        }
        if pressed(Key::End) {
            self.index = self.len - 1;
        }
        let digits = [
            Key::Num1,
            Key::Num2,
            Key::Num3,
            Key::Num4,
            Key::Num5,
            Key::Num6,
            Key::Num7,
            Key::Num8,
            Key::Num9,
        ];
        for (i, k) in digits.iter().enumerate() {
            if pressed(*k) && i < self.len {
                self.index = i;
            }
        }
        if pressed(Key::Num0) && self.len >= 10 {
            self.index = 9;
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
        if pressed(Key::P) {
            self.paused = !self.paused;
        }
        if pressed(Key::Plus) || pressed(Key::Equals) {
            self.speed = (self.speed * 2.0).min(64.0);
        }
        if pressed(Key::Minus) {
            self.speed = (self.speed / 2.0).max(1.0 / 64.0);
        }
        self.index != before
    }
}

/// The keyboard shortcuts, as the help overlay lists them.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Right, Space, PageDown", "next scene"),
    ("Left, PageUp, Backspace", "previous scene"),
    ("Home / End", "first / last scene"),
    ("1 ... 9, 0", "jump to scene 1 ... 10"),
    ("B", "blank the screen"),
    ("H", "hide or show the panel"),
    ("P", "pause or resume sampling"),
    ("+ / -", "sample faster / slower"),
    ("F1 or ?", "this help"),
    ("Esc", "quit"),
];
