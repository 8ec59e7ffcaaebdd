//! Pixels that llvmpipe draws faster from a texture than from egui's tessellated shapes: a
//! field's cells and small filled discs. Both are drawn as egui meshes on egui textures, so
//! egui-wgpu and warpscope's own pipelines (src/figure/meshes.rs) draw them alike.

use super::model::FieldPanel;
use egui::{Color32, ColorImage, Pos2, Rect, Shape, pos2, vec2};
use std::hash::{Hash, Hasher};

/// Textures kept while they are drawn, by what they are and a hash of what they show:
/// egui's cache drops one that a frame did not use.
type Cache = egui::cache::FramePublisher<(&'static str, u64), egui::TextureHandle>;

fn cached(
    ctx: &egui::Context,
    key: (&'static str, u64),
    build: impl FnOnce() -> egui::TextureHandle,
) -> egui::TextureHandle {
    let found = ctx.memory_mut(|m| m.caches.cache::<Cache>().get(&key).cloned());
    let texture = found.unwrap_or_else(build);
    ctx.memory_mut(|m| m.caches.cache::<Cache>().set(key, texture.clone()));
    texture
}

/// Draws the field's cells over `rect` (row 0 at the bottom), each in the colour
/// `colour(value)` gives, and nothing where a value is not finite. They come from a texture
/// of about a texel a pixel, a cell a square of texels, so filtering keeps the cells sharp:
/// one textured rectangle, where two triangles a cell (96 x 96 of them) cost llvmpipe a
/// third of a frame. The texture is built once for each field and size.
pub fn field_cells(painter: &egui::Painter, rect: Rect, f: &FieldPanel, colour: impl Fn(f64) -> Color32) {
    let texels =
        ((rect.width() * painter.pixels_per_point() / f.resolution as f32).ceil() as usize).clamp(1, 16);
    let mut hasher = std::hash::DefaultHasher::new();
    // The palette is the closure: its type names where it was written.
    (std::any::type_name_of_val(&colour), f.resolution, texels, f.max.to_bits()).hash(&mut hasher);
    f.values.iter().for_each(|v| v.to_bits().hash(&mut hasher));
    let texture = cached(painter.ctx(), ("field", hasher.finish()), || {
        painter.ctx().load_texture("field", field_image(f, texels, colour), egui::TextureOptions::LINEAR)
    });
    painter.image(texture.id(), rect, Rect::from_min_max(Pos2::ZERO, pos2(1.0, 1.0)), Color32::WHITE);
}

/// The field's cells, `texels` x `texels` each, row 0 at the bottom.
fn field_image(f: &FieldPanel, texels: usize, colour: impl Fn(f64) -> Color32) -> ColorImage {
    let n = f.resolution;
    let side = n * texels;
    let mut image = ColorImage::filled([side, side], Color32::TRANSPARENT);
    for (j, row) in f.values.chunks(n).enumerate() {
        for (i, v) in row.iter().enumerate().filter(|(_, v)| v.is_finite()) {
            let (top, c) = ((n - 1 - j) * texels, colour(*v));
            for r in top..top + texels {
                image.pixels[r * side + i * texels..][..texels].fill(c);
            }
        }
    }
    image
}

/// Radii on the disc sheet, in pixels: 1/4 to 16 in steps of 1/4.
const DISC_STEPS: f32 = 4.0;
const DISC_RADII: usize = 64;

/// Texels around disc `k` (radius k / 4 pixels): its half side, the disc and an empty
/// border, so that filtering across a square's edge reads only empty texels.
const fn disc_half_side(k: usize) -> usize {
    k.div_ceil(DISC_STEPS as usize) + 1
}

/// Where each disc starts on the sheet, by k (and the sheet's width last).
const DISC_LEFTS: [usize; DISC_RADII + 2] = {
    let mut lefts = [0; DISC_RADII + 2];
    let mut k = 2;
    while k < lefts.len() {
        lefts[k] = lefts[k - 1] + 2 * disc_half_side(k - 1);
        k += 1;
    }
    lefts
};

fn disc_left(k: usize) -> usize {
    DISC_LEFTS[k]
}

/// Discs 1 to 64 side by side, white with the coverage of a disc of radius k / 4 pixels
/// centred in its square (premultiplied): 1 within r - 1/2 of the centre, 0 beyond
/// r + 1/2, a linear ramp between, as egui feathers a circle's edge.
fn disc_sheet() -> ColorImage {
    let width = disc_left(DISC_RADII + 1);
    let mut image = ColorImage::filled([width, 2 * disc_half_side(DISC_RADII)], Color32::TRANSPARENT);
    for k in 1..=DISC_RADII {
        let (r, h) = (k as f32 / DISC_STEPS, disc_half_side(k));
        for y in 0..2 * h {
            for x in 0..2 * h {
                let d = vec2(x as f32 + 0.5 - h as f32, y as f32 + 0.5 - h as f32).length();
                let coverage = (r + 0.5 - d).clamp(0.0, 1.0);
                image.pixels[y * width + disc_left(k) + x] =
                    Color32::from_white_alpha((255.0 * coverage).round() as u8);
            }
        }
    }
    image
}

/// Filled discs, each a textured square on the disc sheet at a texel a pixel, and filled
/// rectangles from texels inside its largest disc: all one mesh, drawn in order. Two
/// triangles a disc, where egui tessellated the slides' circles into 25 to 49. A disc
/// larger than the sheet's largest (in a big export) is egui's circle, drawn after the mesh.
pub struct Sprites {
    mesh: egui::Mesh,
    larger: Vec<Shape>,
    ppp: f32,
    sheet: [f32; 2],
}

impl Sprites {
    /// Sprites for `painter`'s pixels.
    pub fn new(painter: &egui::Painter) -> Self {
        Self::at(painter.ctx(), painter.pixels_per_point())
    }

    fn at(ctx: &egui::Context, pixels_per_point: f32) -> Self {
        let sheet = cached(ctx, ("discs", 0), || {
            ctx.load_texture("discs", disc_sheet(), egui::TextureOptions::LINEAR)
        });
        let [w, h] = sheet.size();
        Self {
            mesh: egui::Mesh::with_texture(sheet.id()),
            larger: Vec::new(),
            ppp: pixels_per_point,
            sheet: [w as f32, h as f32],
        }
    }

    fn uv(&self, left: f32, top: f32, side: f32) -> Rect {
        let [w, h] = self.sheet;
        Rect::from_min_size(pos2(left / w, top / h), vec2(side / w, side / h))
    }

    /// A disc of `radius` points (to a quarter of a pixel).
    pub fn disc(&mut self, centre: Pos2, radius: f32, colour: Color32) {
        let steps = (radius * self.ppp * DISC_STEPS).round();
        if steps > DISC_RADII as f32 {
            self.larger.push(Shape::circle_filled(centre, radius, colour));
            return;
        }
        let k = (steps as usize).max(1);
        let side = 2.0 * disc_half_side(k) as f32;
        let uv = self.uv(disc_left(k) as f32, 0.0, side);
        self.mesh.add_rect_with_uv(Rect::from_center_size(centre, vec2(side, side) / self.ppp), uv, colour);
    }

    /// A filled rectangle, its edges not anti-aliased (a thin bar covers whole pixels).
    fn rect(&mut self, rect: Rect, colour: Color32) {
        let centre = (disc_left(DISC_RADII) + disc_half_side(DISC_RADII)) as f32;
        let top = disc_half_side(DISC_RADII) as f32;
        self.mesh.add_rect_with_uv(rect, self.uv(centre - 1.0, top - 1.0, 2.0), colour);
    }

    /// A vertical stem from `top` to the height `bottom`, one pixel wide on the pixel grid.
    pub fn stem(&mut self, top: Pos2, bottom: f32, colour: Color32) {
        let left = (top.x * self.ppp - 0.5).round() / self.ppp;
        let (x, y) = (left..=left + 1.0 / self.ppp, top.y.min(bottom)..=top.y.max(bottom));
        self.rect(Rect::from_x_y_ranges(x, y), colour);
    }

    pub fn paint(self, painter: &egui::Painter) {
        if !self.mesh.is_empty() {
            painter.add(Shape::mesh(self.mesh));
        }
        painter.extend(self.larger);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_disc_on_the_sheet_covers_its_area_and_leaves_its_border_empty() {
        let sheet = disc_sheet();
        let width = sheet.width();
        let alpha = |x: usize, y: usize| sheet.pixels[y * width + x].a() as f64 / 255.0;
        for k in 1..=DISC_RADII {
            let (r, side, left) = (k as f64 / DISC_STEPS as f64, 2 * disc_half_side(k), disc_left(k));
            let square = (0..side).flat_map(|y| (0..side).map(move |x| (x, y)));
            let covered: f64 = square.clone().map(|(x, y)| alpha(left + x, y)).sum();
            // A linear ramp over one pixel covers pi (r^2 + 1/12); sampled at texel centres
            // from a radius of 1.5 pixels up (below, the texel grid is too coarse).
            let area = std::f64::consts::PI * (r * r + 1.0 / 12.0);
            if r >= 1.5 {
                assert!((covered - area).abs() <= 0.02 * area, "disc {k}: {covered} against {area}");
            }
            let (sx, sy) = square.clone().fold((0.0, 0.0), |(sx, sy), (x, y)| {
                (sx + alpha(left + x, y) * (x as f64 + 0.5), sy + alpha(left + x, y) * (y as f64 + 0.5))
            });
            let h = side as f64 / 2.0;
            assert!(
                (sx / covered - h).abs() < 1e-9 && (sy / covered - h).abs() < 1e-9,
                "disc {k} off centre"
            );
            let border = square.filter(|&(x, y)| x == 0 || y == 0 || x == side - 1 || y == side - 1);
            assert!(border.clone().all(|(x, y)| alpha(left + x, y) == 0.0), "disc {k} reaches its border");
        }
        assert_eq!(alpha(1, 2 * disc_half_side(DISC_RADII) - 1), 0.0, "under the smallest disc");
    }

    #[test]
    fn a_disc_sprite_is_its_square_on_the_sheet_at_a_texel_a_pixel() {
        let ctx = egui::Context::default();
        let sheet = disc_sheet();
        let [w, h] = [sheet.width() as f32, sheet.height() as f32];
        for ppp in [0.5, 1.0, 1.5, 2.0, 4.0] {
            for radius in [0.3, 1.0, 2.0, 2.5, 3.0, 5.5] {
                let mut sprites = Sprites::at(&ctx, ppp);
                sprites.disc(pos2(100.0, 50.0), radius, Color32::RED);
                let k = (radius * ppp * DISC_STEPS).round() as usize;
                if k > DISC_RADII {
                    assert!(sprites.mesh.is_empty() && sprites.larger.len() == 1, "{radius} at {ppp}");
                    continue;
                }
                let k = k.max(1);
                let xs = sprites.mesh.vertices.iter().map(|v| (v.pos.x, v.uv.x * w));
                let (lo, hi) = xs.fold(((f32::MAX, f32::MAX), (f32::MIN, f32::MIN)), |(lo, hi), (p, u)| {
                    ((lo.0.min(p), lo.1.min(u)), (hi.0.max(p), hi.1.max(u)))
                });
                let side = 2 * disc_half_side(k);
                assert!(
                    (lo.1 - disc_left(k) as f32).abs() < 1e-3 && (hi.1 - lo.1 - side as f32).abs() < 1e-3
                );
                assert!(
                    ((hi.0 - lo.0) * ppp - side as f32).abs() < 1e-3,
                    "{radius} at {ppp}: a texel a pixel"
                );
                assert!(((hi.0 + lo.0) / 2.0 - 100.0).abs() < 1e-4, "centred");
                let top = sprites.mesh.vertices.iter().map(|v| v.uv.y * h).fold(f32::MAX, f32::min);
                assert!(top.abs() < 1e-3);
            }
        }
        // A rectangle reads opaque texels only, whatever bilinear filtering reaches.
        let mut sprites = Sprites::at(&ctx, 1.5);
        sprites.rect(Rect::from_min_size(pos2(3.0, 4.0), vec2(1.0, 30.0)), Color32::RED);
        let us = sprites.mesh.vertices.iter().map(|v| v.uv.x * w);
        let vs = sprites.mesh.vertices.iter().map(|v| v.uv.y * h);
        let range = |it: &mut dyn Iterator<Item = f32>| {
            it.fold((f32::MAX, f32::MIN), |(a, b), x| (a.min(x), b.max(x)))
        };
        let ((u0, u1), (v0, v1)) = (range(&mut us.into_iter()), range(&mut vs.into_iter()));
        for y in (v0 - 1.0).floor() as usize..=(v1 + 1.0).ceil() as usize {
            for x in (u0 - 1.0).floor() as usize..=(u1 + 1.0).ceil() as usize {
                assert_eq!(sheet.pixels[y * sheet.width() + x].a(), 255, "texel ({x}, {y})");
            }
        }
    }

    #[test]
    fn field_cells_land_on_their_texels_with_row_zero_at_the_bottom() {
        let n = 4;
        let mut values = vec![f64::NAN; n * n];
        values[2] = 1.0; // i = 2, j = 0: the bottom row
        values[n + 3] = 0.5; // i = 3, j = 1
        let f = FieldPanel {
            title: String::new(),
            resolution: n,
            values,
            max: 1.0,
            marks: Vec::new(),
            marks_hue: crate::figure::model::Hue::Method(crate::figure::model::MethodKind::Uniform, 0),
            legend: String::new(),
            horizon: true,
            diverging: false,
            axes: None,
        };
        let image = field_image(&f, 3, |v| if v == 1.0 { Color32::RED } else { Color32::BLUE });
        assert_eq!(image.size, [12, 12]);
        for y in 0..12 {
            for x in 0..12 {
                let expected = match (x / 3, 3 - y / 3) {
                    (2, 0) => Color32::RED,
                    (3, 1) => Color32::BLUE,
                    _ => Color32::TRANSPARENT,
                };
                assert_eq!(image.pixels[y * 12 + x], expected, "texel ({x}, {y})");
            }
        }
    }
}
