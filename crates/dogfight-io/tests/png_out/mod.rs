//! PNG output: the size, the colours and the text, inked where the SVG puts them.

use dogfight_io::plot;
#[cfg(not(feature = "png"))]
use dogfight_io::plot::PlotError;
#[cfg(feature = "png")]
use dogfight_io::plot::{CsvKind, PlotOptions};

#[cfg(feature = "png")]
use super::straight;

#[cfg(feature = "png")]
struct Image {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

#[cfg(feature = "png")]
fn decode(png_bytes: &[u8]) -> Image {
    assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(png_bytes);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        rgba: buf,
    }
}

#[cfg(feature = "png")]
impl Image {
    fn count(&self, rows: std::ops::Range<u32>, f: impl Fn(&[u8]) -> bool) -> usize {
        let w = self.width as usize;
        rows.map(|y| {
            let row = &self.rgba[y as usize * w * 4..(y as usize + 1) * w * 4];
            row.chunks(4).filter(|p| f(p)).count()
        })
        .sum()
    }
}

#[cfg(feature = "png")]
fn dark(p: &[u8]) -> bool {
    (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) < 3 * 110
}

#[cfg(feature = "png")]
fn not_white(p: &[u8]) -> bool {
    p[0] < 245 || p[1] < 245 || p[2] < 245
}

#[cfg(feature = "png")]
#[test]
fn png_has_the_size_the_colours_and_the_text() {
    let traj = straight(CsvKind::Backward);
    let svg = plot::render_svg(&traj, &PlotOptions::default());
    let img = decode(&plot::render_png(&svg).unwrap());
    assert_eq!((img.width, img.height), (960, 720));
    let all = 0..img.height;
    let total = (img.width * img.height) as usize;
    let inked = img.count(all.clone(), not_white);
    assert!(inked > total / 50, "only {inked} of {total} pixels drawn");
    // Both aircraft's colours are there.
    let blue = img.count(all.clone(), |p| {
        p[2] > 150 && i32::from(p[2]) > i32::from(p[0]) + 60
    });
    let red = img.count(all.clone(), |p| {
        p[0] > 150 && i32::from(p[0]) > i32::from(p[2]) + 60
    });
    assert!(blue > 300 && red > 300, "blue {blue}, red {red}");
    // Text: the header band (XMAX ...) and the caption band are inked with dark glyphs.
    let header = img.count(0..plot::figure::HEADER_HEIGHT, dark);
    let caption = img.count(680..720, dark);
    assert!(header > 400, "header band: {header} dark pixels");
    assert!(caption > 150, "caption band: {caption} dark pixels");

    // A blank page of the same size has none of that.
    let blank = r##"<svg xmlns="http://www.w3.org/2000/svg" width="960" height="720"><rect width="960" height="720" fill="#ffffff"/></svg>"##;
    let b = decode(&plot::render_png(blank).unwrap());
    assert_eq!((b.width, b.height), (960, 720));
    assert_eq!(b.count(0..720, not_white), 0);

    // Scaled, and deterministic.
    let big = decode(&plot::render_png_scaled(&svg, 2.0).unwrap());
    assert_eq!((big.width, big.height), (1920, 1440));
    assert_eq!(
        plot::render_png(&svg).unwrap(),
        plot::render_png(&svg).unwrap()
    );
    assert!(plot::render_png("not svg").is_err());
    assert!(plot::render_png_scaled(&svg, 0.0).is_err());
}

#[cfg(not(feature = "png"))]
#[test]
fn png_needs_the_feature() {
    assert!(matches!(
        plot::render_png("<svg/>"),
        Err(PlotError::PngUnsupported)
    ));
}
