//! What a page's address asks for and what the page reports: `?slide=N` opens the deck at
//! slide N, `?scene=NAME` a built-in scene in the explorer, `?window` the explorer with
//! the panel at the default scene, `?frames=N` times the deck's slides as `present --frames`
//! does. The status is what a test (or a lecture's notes) reads
//! off a running page. Both are plain Rust, tested natively; the page's entry (src/web.rs) uses them.

use super::deck::Deck;
use super::{Options, WarpscopeApp};
use crate::session::Session;

/// The scene the explorer opens with when the address names none.
pub const DEFAULT_SCENE: &str = "exponential";

/// The app's options for a page whose address has the query `query` (with or without its
/// leading `?`): the lecture deck from slide 1 by default. An unknown key, a slide out of
/// range or a scene that is not built in is an error naming what is valid.
pub fn options_from_query(query: &str) -> Result<Options, String> {
    let mut slide = None;
    let mut scene = None;
    let mut window = false;
    let mut frames = None;
    for pair in query.trim_start_matches('?').split('&').filter(|p| !p.is_empty()) {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        match key {
            "slide" => {
                slide =
                    Some(value.parse::<usize>().map_err(|_| format!("?slide={value}: not a slide number"))?)
            }
            "scene" => scene = Some(value.to_string()),
            "window" => window = true,
            // Times every slide as `present --frames N` does (with ?slide=K, slide K alone);
            // the status reports each.
            "frames" => {
                frames = Some(
                    value
                        .parse::<u32>()
                        .ok()
                        .filter(|n| *n >= 2)
                        .ok_or_else(|| format!("?frames={value}: a count of frames, at least 2"))?,
                )
            }
            // A scene carried in the address (src/web.rs reads it): the explorer opens it.
            "toml" => window = true,
            // The page's offscreen check and its lost-device drill (src/web.rs), read there.
            "offscreen" | "lose-device" => {}
            _ => {
                return Err(format!(
                    "?{key}: the page takes ?slide=N, ?scene=NAME, ?toml=SCENE, ?window or ?frames=N"
                ));
            }
        }
    }
    let options = |scene: String, deck: Option<Deck>, first_slide: usize| Options {
        scene,
        deck,
        first_slide,
        scale: 1.0,
        footer: false,
        frames,
        time_one_slide: frames.is_some() && slide.is_some(),
        n: None,
        screenshot: None,
        export_dir: None,
        screenshot_dir: None,
    };
    if let Some(name) = scene {
        crate::scene::Scene::builtin(&name).map_err(|e| format!("?scene={name}: {e}"))?;
        return Ok(options(name, None, 0));
    }
    if window {
        return Ok(options(DEFAULT_SCENE.into(), None, 0));
    }
    let deck = Deck::builtin().map_err(|e| e.to_string())?;
    let first = deck.slide_index(slide.unwrap_or(1)).map_err(|e| format!("?slide: {e}"))?;
    Ok(options(deck.slides[first].scene.clone(), Some(deck), first))
}

/// What a session shows, as JSON: its scene and seed, the figure's title, footer and
/// warnings, the samples drawn, whether it has settled, and each integration's last
/// estimate and interval.
pub fn session_status(session: Option<&Session>) -> serde_json::Value {
    let integrations: Vec<serde_json::Value> = session
        .map(|s| {
            s.integrations()
                .iter()
                .map(|li| {
                    let t = &li.trace.trace;
                    let last = t.points.last();
                    serde_json::json!({
                        "label": t.label,
                        "samples": last.map_or(0, |p| p.samples),
                        "estimate": last.map(|p| p.estimate),
                        "half_width": last.map(|p| p.half_width),
                        "done": t.done,
                    })
                })
                .collect()
        })
        .unwrap_or_default();
    let figure = session.map(Session::figure);
    serde_json::json!({
        "scene": session.map(|s| s.scene().name.clone()),
        "seed": session.map(|s| s.scene().seed),
        "title": figure.map(|f| f.title.clone()),
        "footer": figure.map(|f| f.footer.clone()),
        "warnings": figure.map(|f| f.warnings.clone()).unwrap_or_default(),
        "samples": session.map_or(0, Session::count),
        "settled": session.is_some_and(|s| !s.is_busy()),
        "integrations": integrations,
    })
}

impl WarpscopeApp {
    /// What the app shows, as JSON: [`session_status`] with the slide, the title as shown,
    /// the status line, a lost device's cause, and the frame timings (`frame_reports`, and
    /// `timed` once every slide asked for is timed).
    pub fn page_status(&self) -> serde_json::Value {
        let mut status = session_status(self.session.as_ref());
        status["slide"] = serde_json::json!(self.slide().map(|i| i + 1));
        status["slides"] = serde_json::json!(self.deck.as_ref().map(|(d, _)| d.slides.len()));
        // A deck's slide shows the deck's title; a scene its figure's.
        let title = match &self.deck {
            Some((deck, state)) => Some(deck.slides[state.index].title.clone()),
            None => self.figure().map(|f| f.title.clone()),
        };
        status["title"] = serde_json::json!(title);
        status["settled"] = serde_json::json!(!self.is_busy() && self.session.is_some());
        status["status"] = serde_json::json!(self.status);
        status["device_lost"] = serde_json::json!(self.lost.why());
        let reports = &self.automation.reports;
        status["frame_reports"] = reports
            .iter()
            .map(|r| serde_json::json!({"slide": r.slide, "frames_per_second": r.frames_per_second, "text": r.text}))
            .collect();
        status["timed"] = serde_json::json!(self.automation.timed);
        status
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_address_opens_the_deck_a_slide_or_a_scene() {
        let deck = options_from_query("").expect("the deck");
        assert_eq!((deck.first_slide, deck.deck.as_ref().map(|d| d.slides.len() > 1)), (0, Some(true)));
        let third = options_from_query("?slide=3").expect("slide 3");
        let slides = third.deck.as_ref().expect("a deck").slides.clone();
        assert_eq!((third.first_slide, third.scene.as_str()), (2, slides[2].scene.as_str()));
        let scene = options_from_query("scene=dice").expect("a scene");
        assert!(scene.deck.is_none() && scene.scene == "dice");
        assert_eq!(options_from_query("?window").expect("the explorer").scene, DEFAULT_SCENE);
        // A scene in the address opens in the explorer (the page hands it over as a drop).
        let linked = options_from_query("?toml=title%20%3D%20%22x%22").expect("a linked scene");
        assert!(linked.deck.is_none() && linked.scene == DEFAULT_SCENE);
        // The deck timed a slide at a time, as `present --frames 30` times it; slide 5 alone.
        let timed = options_from_query("?frames=30").expect("a timed deck");
        assert_eq!((timed.frames, timed.first_slide, timed.time_one_slide), (Some(30), 0, false));
        let one = options_from_query("?frames=30&slide=5").expect("a timed slide");
        assert_eq!((one.frames, one.first_slide, one.time_one_slide), (Some(30), 4, true));
        for (query, says) in [
            ("?frames=1", "at least 2"),
            ("?frames=many", "a count of frames"),
            ("?slide=0", "slides 1 to"),
            (&format!("?slide={}", slides.len() + 1), "slides 1 to"),
            ("?slide=x", "not a slide number"),
            ("?scene=nope", "dice"),
            ("?colour=red", "?slide=N"),
        ] {
            let err = options_from_query(query).expect_err(query);
            assert!(err.contains(says), "{query}: {err}");
        }
    }
}
