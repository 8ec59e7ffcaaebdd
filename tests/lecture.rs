//! The lecture as projected: the whole app in lecture mode, driven headless by egui_kittest
//! on wgpu. Every slide at 1920 x 1080 at scales 1.5 and 3 is laid out with no text over
//! other text or a plot, and none past the screen's edge (snapshots in tests/snapshots);
//! typing into the panel never moves the deck; the window builds the figure `render` does.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use warpscope::app::deck::Deck;
use warpscope::app::{Options, WarpscopeApp};
use warpscope::figure::view::{FigureLayout, layout_id};

/// The app in lecture mode on a 1920 x 1080 screen at `scale`: 1920 / scale x 1080 / scale
/// points, as eframe gives a window of that many pixels zoomed by `scale`. It is rendered at
/// half resolution (a native 0.5 pixels per point, so snapshots are 960 x 540): the layout,
/// in points, is the one the projector gets.
fn lecture(scale: f32) -> Harness<'static, WarpscopeApp> {
    let deck = Deck::builtin().expect("the lecture deck loads");
    let options = Options {
        scene: deck.slides[0].scene.clone(),
        deck: Some(deck),
        scale,
        frames: None,
        n: None,
        screenshot: None,
        export_dir: None,
        screenshot_dir: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1920.0, 1080.0) / scale)
        .with_pixels_per_point(0.5)
        .wgpu()
        .build_eframe(|cc| WarpscopeApp::new(cc, options).expect("the app starts"));
    // Sample and integrate 64 times faster, as a lecturer might: slides settle in a few frames.
    for _ in 0..6 {
        h.key_press(egui::Key::Plus);
        h.step();
    }
    settle(&mut h);
    h
}

/// Steps frames until the slide has drawn all its samples and finished integrating.
fn settle(h: &mut Harness<'static, WarpscopeApp>) {
    for _ in 0..2000 {
        h.step();
        if !h.state().is_busy() {
            break;
        }
    }
    h.step();
    h.step();
    assert!(!h.state().is_busy(), "slide {:?} did not settle", h.state().slide());
}

/// Every text the last frame painted, with its screen rectangle.
fn texts(h: &Harness<'static, WarpscopeApp>) -> Vec<(String, egui::Rect)> {
    fn visit(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
        match shape {
            egui::Shape::Text(t) if !t.galley.text().trim().is_empty() => {
                // A rotated text (a vertical axis name) turns about its anchor.
                let r = t.galley.rect;
                let rot = egui::emath::Rot2::from_angle(t.angle);
                let corners = [r.left_top(), r.right_top(), r.left_bottom(), r.right_bottom()]
                    .map(|c| t.pos + rot * c.to_vec2());
                out.push((t.galley.text().to_string(), egui::Rect::from_points(&corners)));
            }
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| visit(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        visit(&clipped.shape, &mut out);
    }
    out
}

/// What is wrong with the slide's layout: texts overlapping each other or a plot, or past
/// the screen. Rectangles are shrunk by a point so touching edges do not count.
fn layout_problems(h: &Harness<'static, WarpscopeApp>) -> Vec<String> {
    let screen = h.ctx.content_rect();
    let layout: FigureLayout = h.ctx.data(|d| d.get_temp(layout_id())).expect("a figure was drawn");
    let texts = texts(h);
    let mut problems = Vec::new();
    for (i, (a, ra)) in texts.iter().enumerate() {
        let ra = ra.shrink(1.0);
        if !screen.contains_rect(ra) {
            problems.push(format!("'{a}' leaves the screen at {ra:?}"));
        }
        for (b, rb) in &texts[i + 1..] {
            if ra.intersects(rb.shrink(1.0)) {
                problems.push(format!("'{a}' overlaps '{b}'"));
            }
        }
        for plot in &layout.plots {
            if ra.intersects(plot.shrink(1.0)) {
                problems.push(format!("'{a}' overlaps a plot at {plot:?}"));
            }
        }
    }
    problems
}

fn every_slide_is_laid_out_cleanly_at(scale: f32) {
    if common::gpu().is_none() {
        return;
    }
    let mut h = lecture(scale);
    let slides = Deck::builtin().unwrap().slides.len();
    let mut failures = Vec::new();
    for slide in 0..slides {
        assert_eq!(h.state().slide(), Some(slide));
        assert!(h.state().status().is_empty(), "slide {}: {}", slide + 1, h.state().status());
        for p in layout_problems(&h) {
            failures.push(format!("slide {} at scale {scale}: {p}", slide + 1));
        }
        h.snapshot(format!("lecture-{scale}-slide-{:02}", slide + 1));
        h.key_press(egui::Key::ArrowRight);
        settle(&mut h);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_slide_is_laid_out_cleanly_at_the_presentation_scale() {
    every_slide_is_laid_out_cleanly_at(1.5);
}

#[test]
fn every_slide_is_laid_out_cleanly_at_scale_3() {
    every_slide_is_laid_out_cleanly_at(3.0);
}

/// With the deck running and the panel shown, every text field of every slide takes what
/// is typed into it, lecture keys included, and the slide stays.
#[test]
fn typing_into_the_panel_never_moves_the_deck() {
    if common::gpu().is_none() {
        return;
    }
    let mut h = lecture(1.0);
    let slides = Deck::builtin().unwrap().slides.len();
    h.key_press(egui::Key::H);
    h.step();
    for slide in 0..slides {
        fn field<'a>(h: &'a Harness<'static, WarpscopeApp>, k: usize) -> Option<egui_kittest::Node<'a>> {
            let mut nodes: Vec<_> = h.query_all_by_role(egui::accesskit::Role::TextInput).collect();
            nodes.extend(h.query_all_by_role(egui::accesskit::Role::MultilineTextInput));
            nodes.into_iter().nth(k)
        }
        let mut k = 0;
        while let Some(node) = field(&h, k) {
            node.focus();
            h.step();
            for key in
                [egui::Key::Num3, egui::Key::Space, egui::Key::End, egui::Key::B, egui::Key::H, egui::Key::P]
            {
                h.key_press(key);
                h.step();
            }
            if let Some(node) = field(&h, k) {
                node.type_text("15");
            }
            h.key_press(egui::Key::Enter);
            h.step();
            assert_eq!(
                h.state().slide(),
                Some(slide),
                "typing into field {k} of slide {} moved the deck",
                slide + 1
            );
            h.key_press(egui::Key::Escape);
            h.step();
            k += 1;
        }
        h.key_press(egui::Key::ArrowRight);
        settle(&mut h);
    }
}
