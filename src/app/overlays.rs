//! What the deck draws over a slide: its marks (paused, a slide number being typed, the
//! question before quitting) and the help listing the shortcuts.

use super::deck::{DeckState, SHORTCUTS};

/// What the deck shows over the slide: paused, a slide number being typed, the question
/// before quitting.
/// Returns the width the marks take from the right edge (0 without marks).
pub(super) fn deck_marks_ui(ctx: &egui::Context, state: &DeckState) -> f32 {
    let mut marks = Vec::new();
    if state.paused {
        marks.push("paused (P resumes)".to_string());
    }
    if state.speed != 1.0 {
        marks.push(format!("speed x{}", state.speed));
    }
    if !state.typed.is_empty() {
        marks.push(format!("go to slide {}_ (Enter)", state.typed));
    }
    if state.quit_armed {
        marks.push("press Esc again (or Q) to quit".to_string());
    }
    if marks.is_empty() {
        return 0.0;
    }
    let shown = egui::Area::new(egui::Id::unique("deck marks"))
        .anchor(egui::Align2::RIGHT_TOP, [-16.0, 12.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                // Short marks at the screen's edge: never wrapped inside a word.
                ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
                // In the hall's type, as the slide's smallest.
                for mark in marks {
                    ui.label(egui::RichText::new(mark).strong().size(crate::figure::plot::SLIDE_SMALLEST));
                }
            });
        });
    // From the right edge to the marks' left, and a gap.
    ctx.content_rect().right() - shown.response.rect.left() + 8.0
}

/// The help overlay listing the shortcuts.
pub fn help_ui(ctx: &egui::Context) {
    egui::Window::new("keyboard")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (keys, what) in SHORTCUTS {
                    ui.add(egui::Label::new(egui::RichText::new(*keys).strong()).extend());
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
}
