//! The lecture as projected: the whole app in lecture mode, driven headless by egui_kittest
//! on wgpu. Every slide, 1280 x 720 points at every 16:9 resolution, is laid out with no
//! text over other text or a plot, none past the screen's edge, and the hall's type sizes
//! at 720, 1080 and 2160 pixels (snapshots in tests/snapshots);
//! typing into the panel never moves the deck; the window shows the figure `render` draws.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use warpscope::app::deck::Deck;
use warpscope::app::{Options, WarpscopeApp};
use warpscope::figure::draw::{FigureLayout, layout_id};
use warpscope::figure::meshes::MeshPainter;
use warpscope::figure::notation::notation;

/// The app in lecture mode on a 16:9 screen at `scale`: 1280 / scale x 720 / scale points,
/// as the deck's zoom gives a screen of any height ([`warpscope::app::lecture_zoom`]). It is
/// rendered at half a pixel a point times `scale` (snapshots 640 x 360): the layout, in
/// points, is the one the projector gets.
fn lecture(scale: f32) -> Harness<'static, WarpscopeApp> {
    let deck = Deck::builtin().expect("the lecture deck loads");
    let options = Options {
        scene: deck.slides[0].scene.clone(),
        deck: Some(deck),
        first_slide: 0,
        scale,
        footer: false,
        frames: None,
        time_one_slide: false,
        n: None,
        screenshot: None,
        export_dir: None,
        screenshot_dir: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0) / scale)
        .with_pixels_per_point(0.5)
        .wgpu()
        .build_eframe(|cc| WarpscopeApp::new(cc, options).expect("the app starts"));
    h.ctx.with_plugin(|p: &mut MeshPainter| p.keep_shapes()).expect("the app draws egui's meshes");
    // Sample and integrate 64 times faster, as a lecturer might: slides settle in a few frames.
    for _ in 0..6 {
        h.key_press(egui::Key::Plus);
        h.step();
    }
    settle(&mut h);
    h
}

/// Steps frames until the slide has drawn all its samples and finished integrating. A
/// busy machine calibrates smaller integration batches, so the bound is generous; a slide
/// that settles stops stepping at once.
fn settle(h: &mut Harness<'static, WarpscopeApp>) {
    // A slide's own GPU work runs on a worker for a few seconds (the stability ladder).
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    // A key pressed before is taken in by the first step.
    h.step();
    while h.state().is_busy() && std::time::Instant::now() < deadline {
        h.step();
    }
    h.step();
    h.step();
    assert!(!h.state().is_busy(), "slide {:?} did not settle", h.state().slide());
}

/// Where a text wraps inside a word: the two pieces, for every row that ends neither at a
/// newline nor beside a space.
fn broken_words(galley: &egui::Galley) -> Vec<String> {
    let mut out = Vec::new();
    for pair in galley.rows.windows(2) {
        let (row, next) = (&pair[0], &pair[1]);
        let last = row.row.glyphs.last().map(|g| g.chr);
        let first = next.row.glyphs.first().map(|g| g.chr);
        let at_space = last.is_none_or(char::is_whitespace) || first.is_none_or(char::is_whitespace);
        if !row.ends_with_newline && !at_space {
            let piece =
                |r: &egui::epaint::text::PlacedRow| r.row.glyphs.iter().map(|g| g.chr).collect::<String>();
            out.push(format!("'{}' / '{}'", piece(row), piece(next)));
        }
    }
    out
}

/// Every text the last frame painted, with its screen rectangle.
fn texts(h: &Harness<'static, WarpscopeApp>) -> Vec<(String, egui::Rect)> {
    texts_and_breaks(h).0
}

/// [`texts`], and where any of them wraps inside a word.
fn texts_and_breaks(h: &Harness<'static, WarpscopeApp>) -> (Vec<(String, egui::Rect)>, Vec<String>) {
    fn visit(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>, broken: &mut Vec<String>) {
        match shape {
            egui::Shape::Text(t) if !t.galley.text().trim().is_empty() => {
                broken.extend(broken_words(&t.galley));
                // A rotated text (a vertical axis name) turns about its anchor.
                let r = t.galley.rect;
                let rot = egui::emath::Rot2::from_angle(t.angle);
                let corners = [r.left_top(), r.right_top(), r.left_bottom(), r.right_bottom()]
                    .map(|c| t.pos + rot * c.to_vec2());
                out.push((t.galley.text().to_string(), egui::Rect::from_points(&corners)));
            }
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| visit(s, out, broken)),
            _ => {}
        }
    }
    // The shapes as laid out: the output holds them drawn as meshes (src/figure/meshes.rs).
    let shapes = h
        .ctx
        .with_plugin(|p: &mut MeshPainter| p.kept_shapes().to_vec())
        .expect("the app draws egui's meshes with its own pipeline");
    let (mut out, mut broken) = (Vec::new(), Vec::new());
    for clipped in &shapes {
        visit(&clipped.shape, &mut out, &mut broken);
    }
    assert!(!out.is_empty(), "slide {:?} laid out no text", h.state().slide());
    (out, broken)
}

/// The slide's texts, one a line in the order they were painted, against
/// tests/snapshots/NAME.txt, exactly: the pixel snapshot's tolerance could hide a changed
/// digit at half a pixel a point. UPDATE_SNAPSHOTS=1 writes the file (and CI refuses it).
fn text_snapshot_problem(name: &str, h: &Harness<'static, WarpscopeApp>) -> Option<String> {
    let text: String = texts(h).iter().map(|(t, _)| format!("{}\n", t.replace('\n', "\\n"))).collect();
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots").join(format!("{name}.txt"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok() {
        std::fs::write(&path, &text).expect("the text snapshot is written");
        return None;
    }
    match std::fs::read_to_string(&path) {
        Ok(want) if want == text => None,
        Ok(want) => {
            let (got, want): (Vec<&str>, Vec<&str>) = (text.lines().collect(), want.lines().collect());
            let first = (0..got.len().max(want.len())).find(|&i| got.get(i) != want.get(i)).unwrap_or(0);
            Some(format!(
                "its text differs from {} at line {}: {:?} where the snapshot has {:?}",
                path.display(),
                first + 1,
                got.get(first),
                want.get(first)
            ))
        }
        Err(e) => Some(format!("no text snapshot {} ({e}): UPDATE_SNAPSHOTS=1 writes it", path.display())),
    }
}

/// Every text the last frame painted: its words, its smallest type in points, its rows.
fn text_sizes(h: &Harness<'static, WarpscopeApp>) -> Vec<(String, f32, usize, egui::FontId)> {
    fn visit(shape: &egui::Shape, out: &mut Vec<(String, f32, usize, egui::FontId)>) {
        match shape {
            egui::Shape::Text(t) if !t.galley.text().trim().is_empty() => {
                let size =
                    t.galley.job.sections.iter().map(|s| s.format.font_id.size).fold(f32::INFINITY, f32::min);
                let font =
                    t.galley.job.sections.first().map(|s| s.format.font_id.clone()).unwrap_or_default();
                out.push((t.galley.text().to_string(), size, t.galley.rows.len(), font));
            }
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| visit(s, out)),
            _ => {}
        }
    }
    let shapes = h
        .ctx
        .with_plugin(|p: &mut MeshPainter| p.kept_shapes().to_vec())
        .expect("the app draws egui's meshes with its own pipeline");
    let mut out = Vec::new();
    for clipped in &shapes {
        visit(&clipped.shape, &mut out);
    }
    out
}

/// The projector's heights the type rules are held at, in pixels.
const RESOLUTIONS: [(f32, f32); 3] = [(1280.0, 720.0), (1920.0, 1080.0), (3840.0, 2160.0)];

/// The hall's type rules on the slide shown, at every resolution of [`RESOLUTIONS`]: the
/// caption at least 48 pixels on a 1080-pixel screen and at most two lines, nothing under
/// 36, the title larger than the caption (on 720 and 2160 pixels the same in proportion),
/// at most three panels. Pixels are the type's points times the pixels a point the deck
/// sets on that screen ([`warpscope::app::lecture_zoom`], the display's own 1 pixel a
/// point); the slide's layout in points is the same on all three.
fn type_problems(h: &Harness<'static, WarpscopeApp>, scale: f32) -> Vec<String> {
    let figure = h.state().figure().expect("a figure");
    let sizes = text_sizes(h);
    let mut problems = Vec::new();
    let find = |text: &str| sizes.iter().find(|(t, ..)| *t == notation(text));
    let caption = find(&figure.caption);
    let title = find(&figure.title);
    match (title, caption) {
        (Some((_, title, ..)), Some((_, caption, rows, _))) => {
            if title <= caption {
                problems.push(format!(
                    "the title's type ({title} pt) is not larger than the caption's ({caption} pt)"
                ));
            }
            if *rows > 2 {
                problems.push(format!("the caption takes {rows} lines (at most 2): {:?}", figure.caption));
            }
        }
        _ if figure.caption.is_empty() => problems.push("no caption".into()),
        _ => problems.push(format!("the title or caption was not drawn as one text: {:?}", figure.title)),
    }
    // The lecture's notation, every glyph of it drawn: never the ASCII a file typed, never
    // a scene file's syntax.
    for (text, _, _, font) in &sizes {
        let short: String = text.chars().take(60).collect();
        if notation(text) != *text {
            problems.push(format!(
                "{short:?} is drawn as typed, not in the lecture's notation ({:?})",
                notation(text)
            ));
        }
        if ["importance(", "(a=", "lambda="].iter().any(|s| text.contains(s)) {
            problems.push(format!("{short:?} speaks a scene file's syntax"));
        }
        let drawn: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        if !h.ctx.fonts_mut(|f| f.has_glyphs(font, &drawn)) {
            let missing: String =
                drawn.chars().filter(|c| !h.ctx.fonts_mut(|f| f.has_glyph(font, *c))).collect();
            problems.push(format!("{short:?}: the fonts lack {missing:?}"));
        }
    }
    if figure.panels.len() > 3 {
        problems.push(format!("{} panels (at most 3)", figure.panels.len()));
    }
    for (width, high) in RESOLUTIONS {
        let per_point = warpscope::app::lecture_zoom(high, 1.0, scale);
        let least = 36.0 * high / 1080.0;
        let least_caption = 48.0 * high / 1080.0;
        for (text, size, ..) in &sizes {
            let pixels = size * per_point;
            let (rule, what) = if Some(text) == caption.map(|c| &c.0) {
                (least_caption, "the caption")
            } else {
                (least, "a text")
            };
            if pixels < rule - 0.01 {
                problems.push(format!(
                    "at {width}x{high}: {what} is {pixels:.0} pixels high (at least {rule:.0}): {:?}",
                    text.chars().take(60).collect::<String>()
                ));
            }
        }
    }
    problems
}

/// What is wrong with the slide's layout: texts overlapping each other or a plot, past
/// the screen, or wrapped inside a word. Rectangles are shrunk by a point so touching
/// edges do not count.
fn layout_problems(h: &Harness<'static, WarpscopeApp>) -> Vec<String> {
    let screen = h.ctx.content_rect();
    let layout: FigureLayout = h.ctx.data(|d| d.get_temp(layout_id())).expect("a figure was drawn");
    let (texts, broken) = texts_and_breaks(h);
    let mut problems: Vec<String> = broken.into_iter().map(|b| format!("a word wraps: {b}")).collect();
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
    // Every plot tall enough to read from the back of a hall.
    for plot in &layout.plots {
        if plot.height() < screen.height() / 6.0 {
            problems.push(format!(
                "a plot is {:.0} of the screen's {:.0} points high (less than a sixth) at {plot:?}",
                plot.height(),
                screen.height()
            ));
        }
    }
    // Every numbered axis with at least three labelled ticks: numbers under the plot's
    // frame, and left of it.
    // A number as an axis labels it: 0.5, 100, 10⁻³, 2·10⁶.
    let number = |t: &str| {
        let t = t.trim();
        t.parse::<f64>().is_ok()
            || (t.starts_with("10") || t.contains('·'))
                && t.chars().all(|c| "0123456789.·⁻⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c))
    };
    for plot in &layout.with_axes {
        let below = texts
            .iter()
            .filter(|(t, r)| {
                number(t) && r.center().y > plot.bottom() && r.top() < plot.bottom() + 2.0 * r.height()
            })
            .filter(|(_, r)| r.center().x >= plot.left() - 1.0 && r.center().x <= plot.right() + 1.0)
            .count();
        // A y axis that names its marks shows each of its names.
        let named = layout.named_y.iter().find(|(r, _)| r == plot).map(|(_, n)| *n);
        let left = texts
            .iter()
            .filter(|(t, r)| {
                (named.is_some() || number(t))
                    && r.center().x < plot.left()
                    && r.right() > plot.left() - 2.0 * r.height() - r.width()
            })
            .filter(|(_, r)| r.center().y >= plot.top() - 1.0 && r.center().y <= plot.bottom() + 1.0)
            .count();
        for (axis, count) in [("x", below), ("y", left)] {
            let least = if axis == "y" { named.unwrap_or(3) } else { 3 };
            if count < least {
                problems.push(format!(
                    "the plot at {plot:?} has {count} labelled {axis} ticks, fewer than three"
                ));
            }
        }
    }
    problems
}

fn every_slide_is_laid_out_cleanly_at(scale: f32) {
    if crate::common::gpu().is_none() {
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
        for p in type_problems(&h, scale) {
            failures.push(format!("slide {} at scale {scale}: {p}", slide + 1));
        }
        let name = format!("lecture-{scale}-slide-{:02}", slide + 1);
        if let Some(p) = text_snapshot_problem(&name, &h) {
            failures.push(format!("slide {} at scale {scale}: {p}", slide + 1));
        }
        h.snapshot(name);
        h.key_press(egui::Key::ArrowRight);
        settle(&mut h);
    }
    // The deck's overlays at the same scale: paused, with the help shown.
    for key in [egui::Key::P, egui::Key::F1] {
        h.key_press(key);
        h.step();
        h.step();
    }
    for p in layout_problems(&h).into_iter().filter(|p| p.starts_with("a word wraps")) {
        failures.push(format!("the deck's overlays at scale {scale}: {p}"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_slide_is_laid_out_cleanly_in_the_halls_type() {
    every_slide_is_laid_out_cleanly_at(1.0);
}

/// With the deck running and the panel shown, every text field of every slide takes what
/// is typed into it, lecture keys included, and the slide stays.
#[test]
fn typing_into_the_panel_never_moves_the_deck() {
    if crate::common::gpu().is_none() {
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
        // The panel has fields on every slide (its file names at least): none found means
        // the panel was not shown, and nothing was typed.
        assert!(k >= 2, "slide {}: {k} text fields in the panel", slide + 1);
        h.key_press(egui::Key::ArrowRight);
        settle(&mut h);
    }
}

/// Everything a figure draws but its title and caption (a deck sets its own) and its
/// charts' measured points and intervals (compared by [`series_differences`]): every
/// panel with its data, the warnings and the footer.
fn model(figure: &warpscope::figure::Figure) -> Vec<String> {
    use warpscope::figure::Panel;
    let mut out = vec![format!("footer: {}", figure.footer)];
    out.extend(figure.warnings.iter().map(|w| format!("warning: {w}")));
    for panel in &figure.panels {
        out.push(match panel {
            Panel::Lines(l) => {
                let mut l = l.clone();
                for s in l.series.iter_mut().filter(|s| s.color.is_some()) {
                    s.points.clear();
                    s.band.clear();
                }
                format!("{l:?}")
            }
            p => format!("{p:?}"),
        });
    }
    out
}

/// Every measured series of a figure's charts (those with a colour: guides are the same
/// formulas on both sides): (chart title's start, series name, points, band).
type Measured = Vec<(String, String, Vec<[f64; 2]>, Vec<[f64; 3]>)>;

fn measured_series(figure: &warpscope::figure::Figure) -> Measured {
    use warpscope::figure::Panel;
    let mut out = Vec::new();
    for panel in &figure.panels {
        if let Panel::Lines(l) = panel {
            for s in l.series.iter().filter(|s| s.color.is_some()) {
                out.push((l.y_label.clone(), s.name.clone(), s.points.clone(), s.band.clone()));
            }
        }
    }
    out
}

/// Where two figures' measured series differ: each point's N exactly, its value and its
/// interval's ends within 1e-6 relative or 1e-10 absolute (the integrals are of order 1).
/// The window sizes its batches by time, so an invocation's 1024 values may be grouped
/// otherwise than in `render`, and its f32 partial sum round otherwise: seen here up to
/// 1e-11 in an estimate, which an error of 1e-8 shows as 6e-4 of itself.
fn series_differences(window: &Measured, render: &Measured) -> Vec<String> {
    let close = |a: f64, b: f64| a == b || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-10;
    let mut out = Vec::new();
    if window.len() != render.len() {
        out.push(format!("{} measured series in the window, {} in render", window.len(), render.len()));
    }
    for ((chart, name, points, band), (_, r_name, r_points, r_band)) in window.iter().zip(render) {
        if name != r_name || points.len() != r_points.len() || band.len() != r_band.len() {
            out.push(format!(
                "{chart}: '{name}' ({} points) against '{r_name}' ({})",
                points.len(),
                r_points.len()
            ));
            continue;
        }
        for (p, q) in points.iter().zip(r_points) {
            if p[0] != q[0] || !close(p[1], q[1]) {
                out.push(format!(
                    "{chart}: '{name}' at N = {}: {} against render's {} at N = {}",
                    p[0], p[1], q[1], q[0]
                ));
            }
        }
        for (p, q) in band.iter().zip(r_band) {
            if p[0] != q[0] || !close(p[1], q[1]) || !close(p[2], q[2]) {
                out.push(format!("{chart}: '{name}' interval at N = {}: {p:?} against render's {q:?}", p[0]));
            }
        }
    }
    out
}

/// What differs between the window's scene and figure and those `render` makes of `scene`.
fn window_against_render(
    gpu: &warpscope::gpu::Gpu,
    h: &Harness<'static, WarpscopeApp>,
    name: &str,
    slide: Option<&warpscope::app::deck::Slide>,
) -> Vec<String> {
    let scene = warpscope::scene::Scene::load(name).expect("the scene loads");
    let mut failures = Vec::new();
    let shown = h.state().scene().expect("a scene is shown").clone();
    if shown.to_toml() != scene.to_toml() {
        failures.push(format!(
            "{name}: the window's scene\n{}\ndiffers from the file's\n{}",
            shown.to_toml(),
            scene.to_toml()
        ));
    }
    let realised = scene.realised(gpu).expect("the scene realises");
    let rendered = warpscope::session::render_scene(gpu, &realised, 640, 360).expect("render draws it");
    let shown = h.state().figure().expect("a figure is shown");
    // A slide's text panel is the deck's, drawn before the scene's panels; the panels it
    // hides are left out.
    let mut expected = rendered.figure.clone();
    if let Some(slide) = slide {
        for start in &slide.hide {
            if !expected.panels.iter().any(|p| p.title().starts_with(start.as_str())) {
                failures
                    .push(format!("{name}: the slide hides '{start}...', a panel the scene does not draw"));
            }
        }
        expected.panels.retain(|p| !slide.hides(p));
        if let Some(aside) = &slide.aside {
            expected.panels.insert(0, aside.panel());
        }
    }
    let (window, render) = (model(shown), model(&expected));
    if window.len() != render.len() {
        failures.push(format!("{name}: window {window:#?}\nrender {render:#?}"));
    }
    for (w, r) in window.iter().zip(&render) {
        if w != r {
            let at = w.chars().zip(r.chars()).take_while(|(a, b)| a == b).count();
            let near = |t: &str| t.chars().skip(at.saturating_sub(80)).take(200).collect::<String>();
            failures.push(format!(
                "{name}: the window draws\n  {}\nwhere render draws\n  {}",
                near(w),
                near(r)
            ));
        }
    }
    // An integration's numbers: every estimate and interval the two charts plot.
    if scene.integration.is_some() {
        let (window, render) = (measured_series(shown), measured_series(&expected));
        assert!(!window.is_empty(), "{name}: an integration scene charts its methods");
        failures.extend(series_differences(&window, &render).into_iter().map(|d| format!("{name}: {d}")));
    }
    failures
}

/// For every slide and every built-in scene, the scene the window built from its panel is
/// the file's, and once settled the figure it shows is the one `render` draws of it: the
/// same panels (after the slide's text, if it has one) with the same data, warnings and footer (N, chi-square, sampler), and an
/// integration's charts plot the same N, estimates and intervals.
#[test]
fn the_window_shows_the_figure_render_draws() {
    let Some(gpu) = crate::common::gpu() else { return };
    let mut h = lecture(1.0);
    let deck = Deck::builtin().unwrap();
    let mut failures = Vec::new();
    for (i, slide) in deck.slides.iter().enumerate() {
        for f in window_against_render(gpu, &h, &slide.scene, Some(slide)) {
            failures.push(format!("slide {}: {f}", i + 1));
        }
        h.key_press(egui::Key::ArrowRight);
        settle(&mut h);
    }
    for (name, _) in warpscope::scene::BUILTIN_SCENES {
        if deck.slides.iter().any(|s| s.scene == *name) {
            continue;
        }
        let options = Options {
            scene: name.to_string(),
            deck: None,
            first_slide: 0,
            scale: 1.0,
            footer: false,
            frames: None,
            time_one_slide: false,
            n: None,
            screenshot: None,
            export_dir: None,
            screenshot_dir: None,
        };
        let mut h = Harness::builder()
            .with_size(egui::vec2(1280.0, 720.0))
            .with_pixels_per_point(0.5)
            .wgpu()
            .build_eframe(|cc| WarpscopeApp::new(cc, options).expect("the app starts"));
        for _ in 0..6 {
            h.key_press(egui::Key::Plus);
            h.step();
        }
        settle(&mut h);
        failures.extend(window_against_render(gpu, &h, name, None));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A slide edited in the panel keeps its edits while the deck runs: shown again, it is as
/// it was left, its title and caption derived from what it now draws (the deck's would
/// claim lambda = 5); R puts it back to the deck's scene (and the help lists the key).
#[test]
fn an_edited_slide_keeps_its_edits_until_r_resets_it() {
    use warpscope::warp::{Exponential, Warp};
    if crate::common::gpu().is_none() {
        return;
    }
    let mut h = lecture(1.0);
    let deck = Deck::builtin().unwrap();
    let slide =
        deck.slides.iter().position(|s| s.scene == "exponential").expect("the deck warps to exponential");
    let lambda = |h: &Harness<'static, WarpscopeApp>| match h.state().scene().map(|s| s.warp.clone()) {
        Some(Warp::Exponential(Exponential { lambda })) => lambda,
        other => panic!("slide {:?} shows {other:?}", h.state().slide()),
    };
    for key in format!("{}", slide + 1).chars() {
        h.key_press(egui::Key::from_name(&key.to_string()).unwrap());
    }
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    let deck_lambda = lambda(&h);
    h.key_press(egui::Key::H);
    h.step();
    let field = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "lambda");
    field.focus();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "lambda").type_text("1.5");
    h.step();
    h.key_press(egui::Key::Escape);
    settle(&mut h);
    assert_eq!(lambda(&h), 1.5, "the panel's edit took");
    // The slide's title and caption claim lambda = 5 no more: they are derived from the run.
    let figure = h.state().figure().unwrap();
    let (title, caption) = (figure.title.clone(), figure.caption.clone());
    assert!(title.starts_with("Edited: exponential(lambda=1.5)"), "{title}");
    assert!(!title.contains(&deck.slides[slide].title), "{title}");
    // The caption is the edited run's too: what the warp is, and this run's N, seed and
    // sampler; none of the deck's words, which describe the scene before the edit.
    let shown = h.state().scene().unwrap().clone();
    assert!(caption.starts_with("exponential: "), "{caption}");
    let run = format!("N = {}, seed {}, {} sampler", shown.n, shown.seed, shown.sampler.name());
    assert!(caption.contains(&run), "{caption} does not say {run}");
    let deck_words: String = deck.slides[slide].caption.chars().take(40).collect();
    assert!(!caption.contains(&deck_words), "{caption}");
    for key in [egui::Key::ArrowRight, egui::Key::ArrowLeft] {
        h.key_press(key);
        settle(&mut h);
    }
    assert_eq!(h.state().slide(), Some(slide));
    assert_eq!(lambda(&h), 1.5, "the slide came back without its edit");
    h.key_press(egui::Key::R);
    settle(&mut h);
    assert_eq!(lambda(&h), deck_lambda, "R did not reset the slide to its scene");
    let figure = h.state().figure().unwrap();
    assert!(figure.title.starts_with(&deck.slides[slide].title), "{}", figure.title);
    let deck_words: String = deck.slides[slide].caption.chars().take(40).collect();
    assert!(figure.caption.starts_with(&deck_words), "{}", figure.caption);
    assert!(warpscope::app::deck::SHORTCUTS.iter().any(|(k, what)| *k == "R" && what.contains("reset")));
}
