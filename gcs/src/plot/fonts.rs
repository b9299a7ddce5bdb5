//! The figures' font: Ubuntu Light, embedded in the binary from egui's `epaint_default_fonts`
//! crate (Ubuntu Font Licence 1.0) and drawn by plotters through `ab_glyph`, so a figure needs no
//! system fonts, fontconfig or freetype (docs/dependencies.md).

use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// The family name the figures ask for.
pub const FAMILY: &str = "sans-serif";

/// Registers the embedded font with plotters under [`FAMILY`] (once per process); an error says
/// the embedded bytes are not a font, which no input can cause.
pub fn ensure_registered() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .map_err(|_| "the embedded font (Ubuntu Light) does not parse".to_string())
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::{FontDesc, FontFamily};

    #[test]
    fn the_embedded_font_lays_out_text() {
        ensure_registered().unwrap();
        let font = FontDesc::new(FontFamily::Name(FAMILY), 20.0, FontStyle::Normal);
        let (w, h) = font.box_size("speed [m/s]").unwrap();
        assert!(w > 50 && h > 10, "{w}×{h} px");
    }
}
