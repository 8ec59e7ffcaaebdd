//! The type every figure, slide and window draws with: egui's own (Ubuntu Light, Hack),
//! then, for what they lack, the maths of DejaVu Sans (∝, ⁻, ⁱ, ᵢ, ₙ, → ...), so that the
//! lecture's notation is drawn as written: X = −ln(1 − ξ)/λ, P⁻¹(ξ), ∫₀¹ f(x) dx.

use std::sync::Arc;

/// DejaVu Sans's Greek, super- and subscripts, arrows and mathematical operators
/// (assets/fonts/README.md: the licence and how it was cut).
const MATHS: &[u8] = include_bytes!("../../assets/fonts/warpscope-math.ttf");

/// The characters of the lecture's notation, each of which the fonts must draw (a test
/// holds every text of every slide to the fonts).
pub const NOTATION: &str = "ξπθωλφμσΣΔΩ∫∑√±≤≥∝∞≈−×·⁻⁰¹²³⁴⁵⁶⁷⁸⁹ⁱⁿ₀₁₂ᵢₙ→";

/// egui's fonts with the maths after each family's first.
pub fn definitions() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::default();
    fonts.font_data.insert("warpscope-maths".into(), Arc::new(egui::FontData::from_static(MATHS)));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        let names = fonts.families.entry(family).or_default();
        names.insert(names.len().min(1), "warpscope-maths".into());
    }
    fonts
}

/// Gives `ctx` the fonts.
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}

#[cfg(test)]
mod tests {
    /// Every character of the notation is drawn by the fonts, in both families.
    #[test]
    fn the_fonts_draw_the_lectures_notation() {
        let ctx = egui::Context::default();
        super::install(&ctx);
        let _ = ctx.run_ui(egui::RawInput::default(), |_| {});
        for family in [egui::FontId::proportional(20.0), egui::FontId::monospace(20.0)] {
            let missing: String =
                super::NOTATION.chars().filter(|c| !ctx.fonts_mut(|f| f.has_glyph(&family, *c))).collect();
            assert!(missing.is_empty(), "{family:?} lacks {missing}");
        }
        // Without the maths, egui's own lack some of them (so the test can fail).
        let plain = egui::Context::default();
        let _ = plain.run_ui(egui::RawInput::default(), |_| {});
        assert!(!plain.fonts_mut(|f| f.has_glyphs(&egui::FontId::proportional(20.0), super::NOTATION)));
    }
}
