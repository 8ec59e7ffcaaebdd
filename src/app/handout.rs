//! `present --handout FILE.pdf`: every slide of a deck, settled headless as `render` settles
//! a scene and dressed as the deck shows it (title, filled caption, text panel), a page of
//! one PDF, for the lecturer to share.

use super::deck::Deck;
use crate::figure::render::render_slide;
use crate::figure::{Figure, FigureError};
use crate::gpu::Gpu;
use crate::scene::{Scene, SceneError};
use crate::session::Session;
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, TextStr};
use std::path::Path;
use thiserror::Error;

/// A page's pixels: the projected size.
pub const PAGE_PIXELS: [u32; 2] = [1920, 1080];
/// A page's size in PDF points (1/72 inch): 16:9, A4's width.
const PAGE_POINTS: [f32; 2] = [842.0, 842.0 * 9.0 / 16.0];

#[derive(Debug, Error)]
pub enum HandoutError {
    #[error("slide {slide} ({scene}): {source}")]
    Scene { slide: usize, scene: String, source: Box<SceneError> },
    #[error("slide {slide} ({scene}): {source}")]
    Figure { slide: usize, scene: String, source: Box<FigureError> },
    #[error("cannot write the handout {path}: {source}")]
    Io { path: String, source: std::io::Error },
}

/// Slide `index` (from 0) settled, as the deck shows it, with the session that drew it.
pub fn slide_figure(gpu: &Gpu, deck: &Deck, index: usize) -> Result<(Figure, Session), HandoutError> {
    let slide = &deck.slides[index];
    let at = |source| HandoutError::Scene {
        slide: index + 1,
        scene: slide.scene.clone(),
        source: Box::new(source),
    };
    let scene = Scene::load(&slide.scene).map_err(at)?.realised(gpu).map_err(at)?;
    let figure_error = |source| HandoutError::Figure {
        slide: index + 1,
        scene: slide.scene.clone(),
        source: Box::new(source),
    };
    let session = Session::settled(gpu, scene).map_err(figure_error)?;
    let mut figure = session.figure().clone();
    slide.dress(&mut figure, &deck.place(index), session.fill_caption(&slide.caption));
    Ok((figure, session))
}

/// Slide `index`'s page: RGBA8 at [`PAGE_PIXELS`].
pub fn slide_pixels(gpu: &Gpu, deck: &Deck, index: usize) -> Result<Vec<u8>, HandoutError> {
    let (figure, session) = slide_figure(gpu, deck, index)?;
    let [w, h] = PAGE_PIXELS;
    render_slide(gpu, &figure, Some(session.buffer()), w, h).map_err(|source| HandoutError::Figure {
        slide: index + 1,
        scene: deck.slides[index].scene.clone(),
        source: Box::new(source),
    })
}

/// Writes every slide of `deck` as a page of the PDF at `path` (through a partial file, so
/// that a failed run leaves no half handout), calling `progress(slide, seconds)` as each is
/// drawn.
pub fn write_handout(
    gpu: &Gpu,
    deck: &Deck,
    path: &Path,
    mut progress: impl FnMut(usize, f64),
) -> Result<(), HandoutError> {
    let mut pages = Vec::with_capacity(deck.slides.len());
    for index in 0..deck.slides.len() {
        let started = web_time::Instant::now();
        pages.push(slide_pixels(gpu, deck, index)?);
        progress(index + 1, started.elapsed().as_secs_f64());
    }
    let bytes = pdf_of(&deck.title, &pages);
    let io = |source| HandoutError::Io { path: path.display().to_string(), source };
    let partial = crate::figure::render::partial_path(path);
    std::fs::write(&partial, bytes).map_err(io)?;
    std::fs::rename(&partial, path).map_err(io)
}

/// A PDF of one page per RGBA8 image of [`PAGE_PIXELS`], each filling its page.
pub fn pdf_of(title: &str, pages: &[Vec<u8>]) -> Vec<u8> {
    let [w, h] = PAGE_PIXELS;
    let [pw, ph] = PAGE_POINTS;
    let catalog = Ref::new(1);
    let tree = Ref::new(2);
    let info = Ref::new(3);
    // Three objects a page: the page, its image, its content stream.
    let ids = |k: usize| {
        let first = 4 + 3 * k as i32;
        (Ref::new(first), Ref::new(first + 1), Ref::new(first + 2))
    };
    let mut pdf = Pdf::new();
    pdf.catalog(catalog).pages(tree);
    pdf.pages(tree).kids((0..pages.len()).map(|k| ids(k).0)).count(pages.len() as i32);
    pdf.document_info(info)
        .title(TextStr(title))
        .creator(TextStr(concat!("warpscope ", env!("CARGO_PKG_VERSION"))));
    let image_name = Name(b"Slide");
    for (k, rgba) in pages.iter().enumerate() {
        let (page_id, image_id, content_id) = ids(k);
        let mut page = pdf.page(page_id);
        page.media_box(Rect::new(0.0, 0.0, pw, ph));
        page.parent(tree);
        page.contents(content_id);
        page.resources().x_objects().pair(image_name, image_id);
        page.finish();
        let rgb: Vec<u8> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        let compressed = miniz_oxide::deflate::compress_to_vec_zlib(&rgb, 6);
        let mut image = pdf.image_xobject(image_id, &compressed);
        image.filter(Filter::FlateDecode);
        image.width(w as i32);
        image.height(h as i32);
        image.color_space().device_rgb();
        image.bits_per_component(8);
        image.finish();
        let mut content = Content::new();
        content.save_state();
        content.transform([pw, 0.0, 0.0, ph, 0.0, 0.0]);
        content.x_object(image_name);
        content.restore_state();
        pdf.stream(content_id, &content.finish());
    }
    pdf.finish()
}
