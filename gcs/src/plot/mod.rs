//! Figures of flight logs (`cyb log plot`), drawn with plotters into memory and written as PNG
//! or SVG by the output's extension:
//!
//! - [`track_figure`]: the paper's Fig. 4 for one log: the planned path dashed and the executed
//!   path coloured by speed, seen from above (x east, y north) and from the south (x east, z up),
//!   with a colour bar in m/s; beneath, the tracking error over time with its mean.
//! - [`envelope_figure`]: Fig. 5a over several logs: average speed against RMS tracking error.
//! - [`colour_map`], [`ranges`], [`fonts`]: the speed colours, the axes' ranges (equal aspect
//!   for paths), the embedded font.
//!
//! Every figure reports where its panels are in pixels and what their axes span ([`Figure`]), so
//! a reader of the image (the interop test) can find a value's pixel without guessing.

pub mod colour_map;
pub mod envelope_figure;
pub mod fonts;
pub mod ranges;
pub mod track_figure;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The planned path's colour: a grey with a touch of blue, so no anti-aliased black text or
/// grid line is ever this exact colour.
pub const PLAN_COLOUR: RGBColor = RGBColor(105, 105, 120);
/// The tracking-error trace.
pub const ERROR_COLOUR: RGBColor = RGBColor(31, 119, 180);
/// The mean lines.
pub const MEAN_COLOUR: RGBColor = RGBColor(214, 39, 40);

/// An output format, from the output file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.png`: a bitmap.
    Png,
    /// `.svg`: vectors, text as text.
    Svg,
}

impl Format {
    /// The format of `path` by its extension (case-insensitive).
    pub fn of(path: &Path) -> Result<Self, PlotError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => Err(PlotError::Format { path: path.to_path_buf() }),
        }
    }
}

/// Why a figure was not written.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The output's extension is neither `.png` nor `.svg`.
    #[error("{path}: the output's extension must be .png or .svg")]
    Format {
        /// The output.
        path: PathBuf,
    },
    /// Drawing failed (plotters' message).
    #[error("drawing the figure: {0}")]
    Draw(String),
    /// The output could not be written.
    #[error("{path}: {why}")]
    Write {
        /// The output.
        path: PathBuf,
        /// Why.
        why: String,
    },
}

/// A drawing error of any backend as a [`PlotError`].
pub fn draw_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Draws the series' legend of `chart` at `position`: white, framed, the figures' font at 16 px.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((fonts::FAMILY, 16).into_font())
        .draw()
        .map_err(draw_error)
}

/// One panel of a figure: its plotting area [px, from the image's top left, end exclusive] and
/// its axes' ranges [the axes' units].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Panel {
    /// `xy`, `xz`, `speed_bar`, `error`, `envelope`.
    pub name: &'static str,
    /// Columns of the plotting area.
    pub x_px: [i32; 2],
    /// Rows of the plotting area.
    pub y_px: [i32; 2],
    /// What the left and right edges stand for.
    pub x_range: [f64; 2],
    /// What the bottom and top edges stand for.
    pub y_range: [f64; 2],
}

impl Panel {
    /// The panel of a chart's plotting area.
    pub fn of<DB: DrawingBackend>(
        name: &'static str,
        chart: &ChartContext<
            '_,
            DB,
            Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
        >,
    ) -> Self {
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let (x, y) = (chart.x_range(), chart.y_range());
        Self {
            name,
            x_px: [xs.start, xs.end],
            y_px: [ys.start, ys.end],
            x_range: [x.start, x.end],
            y_range: [y.start, y.end],
        }
    }
}

/// What was drawn: the image's size and its panels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    /// Width [px].
    pub width_px: u32,
    /// Height [px].
    pub height_px: u32,
    /// The panels.
    pub panels: Vec<Panel>,
}

/// Writes a figure to `path` in the format of its extension: `png` draws it as a bitmap of
/// `size` [px], `svg` as vectors (the same drawing, given once per backend since plotters'
/// backends are types).
pub fn save<T>(
    path: &Path,
    size: (u32, u32),
    png: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<T, PlotError>,
    svg: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<T, PlotError>,
) -> Result<T, PlotError> {
    match Format::of(path)? {
        Format::Png => {
            let (rgb, out) = draw_bitmap(size, png)?;
            let bytes =
                encode_png(&rgb, size).map_err(|why| PlotError::Write { path: path.to_path_buf(), why })?;
            write_file(path, &bytes)?;
            Ok(out)
        }
        Format::Svg => {
            let (doc, out) = draw_svg(size, svg)?;
            write_file(path, doc.as_bytes())?;
            Ok(out)
        }
    }
}

/// Draws `draw` into an RGB buffer of `size` [px] (row-major, 3 bytes a pixel).
pub fn draw_bitmap<T>(
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<T, PlotError>,
) -> Result<(Vec<u8>, T), PlotError> {
    fonts::ensure_registered().map_err(PlotError::Draw)?;
    let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
    let out = {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        let out = draw(root.clone())?;
        root.present().map_err(draw_error)?;
        out
    };
    Ok((buf, out))
}

/// Draws `draw` as an SVG document of `size` [px].
pub fn draw_svg<T>(
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<T, PlotError>,
) -> Result<(String, T), PlotError> {
    fonts::ensure_registered().map_err(PlotError::Draw)?;
    let mut svg = String::new();
    let out = {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let out = draw(root.clone())?;
        root.present().map_err(draw_error)?;
        out
    };
    Ok((svg, out))
}

/// The RGB buffer `rgb` of `size` [px] as a PNG file's bytes.
pub fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, w, h);
    e.set_color(png::ColorType::Rgb);
    e.set_depth(png::BitDepth::Eight);
    // Figures are mostly flat colour: the best deflate with adaptive filters makes them a
    // fraction of the default's size for a few milliseconds more.
    e.set_compression(png::Compression::Best);
    e.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = e.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes `bytes` to `path`, naming it in the error.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    std::fs::write(path, bytes).map_err(|e| PlotError::Write { path: path.to_path_buf(), why: e.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_is_the_extension() {
        assert_eq!(Format::of(Path::new("a/fig.png")).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("FIG.SVG")).unwrap(), Format::Svg);
        for bad in ["fig.jpg", "fig", "fig.png.txt"] {
            let e = Format::of(Path::new(bad)).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains(".png or .svg"), "{e}");
        }
    }

    #[test]
    fn a_png_decodes_to_the_drawn_pixels() {
        let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| (i * 7) as u8).collect();
        let bytes = encode_png(&rgb, (4, 3)).unwrap();
        let mut r = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut out = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut out).unwrap();
        assert_eq!((info.width, info.height, info.color_type), (4, 3, png::ColorType::Rgb));
        assert_eq!(&out[..info.buffer_size()], &rgb[..]);
    }
}
