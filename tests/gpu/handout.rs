//! `present --handout FILE.pdf`: the deck as one PDF, a page a slide.

use crate::common::{gpu, text, warpscope};
use warpscope::app::deck::Deck;
use warpscope::app::handout::{PAGE_PIXELS, slide_figure};

/// The streams of a PDF's image objects, inflated.
fn images(pdf: &[u8]) -> Vec<Vec<u8>> {
    let find =
        |from: usize, what: &[u8]| pdf[from..].windows(what.len()).position(|w| w == what).map(|p| from + p);
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(image) = find(at, b"/Subtype /Image") {
        let start = find(image, b"stream\n").expect("an image's stream") + b"stream\n".len();
        let end = find(start, b"\nendstream").expect("the stream's end");
        out.push(miniz_oxide::inflate::decompress_to_vec_zlib(&pdf[start..end]).expect("a zlib stream"));
        at = end;
    }
    out
}

/// A two-slide deck's handout has two pages, each the slide as the deck shows it (its place
/// in the title, its text panel first), an image of 1920 x 1080; a handout that cannot be
/// written says why.
#[test]
fn the_handout_has_every_slide_as_a_page() {
    let Some(gpu) = gpu() else { return };
    let dir = std::env::temp_dir().join(format!("warpscope-handout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let deck_path = dir.join("two.toml");
    std::fs::write(
        &deck_path,
        "title = \"two\"\n\
         [[slides]]\nscene = \"exponential\"\ntitle = \"a\"\ncaption = \"\"\n\
         [slides.aside]\ntitle = \"code\"\ntext = \"X = -ln(1 - xi) / lambda\"\n\
         [[slides]]\nscene = \"area\"\ntitle = \"b\"\ncaption = \"|error| {error:1}\"\n",
    )
    .unwrap();
    let pdf_path = dir.join("two.pdf");
    let out = warpscope(&["present", deck_path.to_str().unwrap(), "--handout", pdf_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("(2 pages)"), "{}", text(&out));
    let pdf = std::fs::read(&pdf_path).unwrap();
    assert!(pdf.starts_with(b"%PDF-"), "not a PDF");
    let pages = pdf.windows(12).filter(|w| w.starts_with(b"/Type /Page") && w[11] != b's').count();
    assert_eq!(pages, 2, "pages in the handout");

    let deck = Deck::load(Some(deck_path.to_str().unwrap())).unwrap();
    let (first, _) = slide_figure(gpu, &deck, 0).unwrap();
    assert!(first.title.ends_with("(1/2)"), "{}", first.title);
    assert!(
        matches!(first.panels.first(), Some(warpscope::figure::Panel::Text(_))),
        "the aside is not first"
    );
    let (second, _) = slide_figure(gpu, &deck, 1).unwrap();
    assert!(second.caption.starts_with("|error| ") && !second.caption.contains('{'), "{}", second.caption);
    // Each page one image of the page's pixels (that it is the slide as projected is
    // tests/gpu/window.rs's `the_handout_pages_are_the_slides_as_projected`, by another path).
    let images = images(&pdf);
    assert_eq!(images.len(), 2);
    let [w, h] = PAGE_PIXELS;
    for (k, image) in images.iter().enumerate() {
        assert_eq!(image.len(), (w * h * 3) as usize, "page {} is not {w} x {h}", k + 1);
    }
    assert!(images[0] != images[1], "the two pages are the same picture");

    let out = warpscope(&["present", deck_path.to_str().unwrap(), "--handout", "/nonexistent/dir/x.pdf"]);
    assert!(!out.status.success());
    assert!(text(&out).contains("cannot write the handout /nonexistent/dir/x.pdf"), "{}", text(&out));
    std::fs::remove_dir_all(&dir).ok();
}
