//! SVG to PNG with resvg and a bundled font (feature `png`).

use super::PlotError;

/// Renders SVG text to PNG bytes at the SVG's own size (960 x 720 for a [`super::Figure`]).
pub fn render_png(svg: &str) -> Result<Vec<u8>, PlotError> {
    render_png_scaled(svg, 1.0)
}

/// Renders SVG text to PNG bytes, `scale` times the SVG's size (0 < scale <= 8).
#[cfg(feature = "png")]
pub fn render_png_scaled(svg: &str, scale: f32) -> Result<Vec<u8>, PlotError> {
    use resvg::{tiny_skia, usvg};
    if !(scale.is_finite() && scale > 0.0 && scale <= 8.0) {
        return Err(PlotError::Png(format!("scale {scale} is not in (0, 8]")));
    }
    let opt = usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| PlotError::Png(e.to_string()))?;
    let size = tree.size().to_int_size().scale_by(scale).ok_or_else(|| {
        let (w, h) = (tree.size().width(), tree.size().height());
        PlotError::Png(format!("size {w} x {h} times {scale} is empty"))
    })?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| {
        let (w, h) = (size.width(), size.height());
        PlotError::Png(format!("cannot allocate {w} x {h} pixels"))
    })?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PlotError::Png(e.to_string()))
}

/// Without the `png` feature: always [`PlotError::PngUnsupported`].
#[cfg(not(feature = "png"))]
pub fn render_png_scaled(_svg: &str, _scale: f32) -> Result<Vec<u8>, PlotError> {
    Err(PlotError::PngUnsupported)
}

#[cfg(feature = "png")]
const FONT_FAMILY: &str = "DejaVu Sans Mono";

/// The font database: DejaVu Sans Mono (regular and bold) from the `dejavu` crate, and no
/// system fonts, so that a PNG is the same on every machine. Built once.
#[cfg(feature = "png")]
fn fonts() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    use std::sync::{Arc, OnceLock};
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans_mono::regular().to_vec());
        db.load_font_data(dejavu::sans_mono::bold().to_vec());
        db.set_monospace_family(FONT_FAMILY);
        db.set_sans_serif_family(FONT_FAMILY);
        db.set_serif_family(FONT_FAMILY);
        Arc::new(db)
    })
    .clone()
}
