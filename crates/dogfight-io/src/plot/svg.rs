//! Writing SVG text by hand: fixed number formatting (deterministic, never NaN, never
//! "-0.00"), polylines, markers, and text elements whose content is escaped once, here.

use std::fmt::Write as _;

use crate::markup::escape;

/// The figures' font (bundled for PNG output; see [`super::render_png`]).
pub const FONT: &str = "DejaVu Sans Mono, monospace";

/// A page coordinate: two decimals, never "-0.00", never NaN.
pub fn px(x: f64) -> String {
    fmt_fixed(x, 2)
}

/// `x` with `decimals` decimals; "-0.0" written "0.0"; a non-finite number written "0".
pub fn fmt_fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "0".into();
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// One `<text>` element: `class`, baseline at (`x`, `y`), `attrs` (written as given, each
/// with its leading space) and the escaped `content`.
pub fn text(class: &str, x: f64, y: f64, attrs: &str, content: &str) -> String {
    format!(
        r#"<text class="{class}" x="{}" y="{}"{attrs}>{}</text>"#,
        px(x),
        px(y),
        escape(content)
    )
}

/// Appends a point "x,y" to a polyline's `points`.
pub fn push_point(out: &mut String, q: [f64; 2]) {
    if !out.is_empty() {
        out.push(' ');
    }
    let _ = write!(out, "{},{}", px(q[0]), px(q[1]));
}

/// Polyline points on the page, dropping those within `min_px` of the last kept (the last
/// point is always kept); a single point is repeated so that the polyline has two.
pub fn points(pts: impl Iterator<Item = [f64; 2]>, min_px: f64) -> String {
    let mut out = String::new();
    let mut last: Option<[f64; 2]> = None;
    let mut pending: Option<[f64; 2]> = None;
    for q in pts {
        if let Some(l) = last {
            if (q[0] - l[0]).hypot(q[1] - l[1]) < min_px {
                pending = Some(q);
                continue;
            }
        }
        push_point(&mut out, q);
        last = Some(q);
        pending = None;
    }
    if let Some(q) = pending {
        push_point(&mut out, q);
    }
    if last.is_some() && !out.contains(' ') {
        let first = out.clone();
        out.push(' ');
        out.push_str(&first);
    }
    out
}

/// ` attr="dash"`, or nothing for a solid line.
pub fn dash_attr(dash: &str, attr: &str) -> String {
    match dash {
        "" => String::new(),
        d => format!(r#" {attr}="{d}""#),
    }
}

/// A filled diamond (capture) or a hollow square (the end without capture), in colour `c`.
pub fn end_marker(captured: bool, class: &str, q: [f64; 2], c: &str) -> String {
    let (x, y) = (q[0], q[1]);
    if captured {
        let r = 7.0;
        format!(
            r#"<path class="capture {class}" d="M {} {} L {} {} L {} {} L {} {} Z" fill="{c}" stroke="{c}" stroke-width="1"/>"#,
            px(x),
            px(y - r),
            px(x + r),
            px(y),
            px(x),
            px(y + r),
            px(x - r),
            px(y)
        )
    } else {
        let r = 5.0;
        format!(
            r##"<rect class="end {class}" x="{}" y="{}" width="{}" height="{}" fill="#ffffff" stroke="{c}" stroke-width="2"/>"##,
            px(x - r),
            px(y - r),
            px(2.0 * r),
            px(2.0 * r)
        )
    }
}

/// A `<line>` from `p` to `q` with `class` and further attributes `attrs`.
pub fn line(class: &str, p: [f64; 2], q: [f64; 2], attrs: &str) -> String {
    format!(
        r#"<line class="{class}" x1="{}" y1="{}" x2="{}" y2="{}"{attrs}/>"#,
        px(p[0]),
        px(p[1]),
        px(q[0]),
        px(q[1])
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_fixed_and_never_negative_zero() {
        assert_eq!(fmt_fixed(-0.001, 2), "0.00");
        assert_eq!(fmt_fixed(-1.5, 1), "-1.5");
        assert_eq!(fmt_fixed(f64::NAN, 1), "0");
        assert_eq!(px(2.0 / 3.0), "0.67");
    }

    #[test]
    fn text_content_is_escaped() {
        assert_eq!(
            text("caption", 1.0, 2.0, "", "a<b & 'c'"),
            r#"<text class="caption" x="1.00" y="2.00">a&lt;b &amp; &apos;c&apos;</text>"#
        );
    }

    #[test]
    fn points_decimate_but_keep_the_ends() {
        let pts = [[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [5.0, 0.0], [5.1, 0.0]];
        assert_eq!(
            points(pts.into_iter(), 0.5),
            "0.00,0.00 5.00,0.00 5.10,0.00"
        );
        assert_eq!(points([[1.0, 1.0]].into_iter(), 0.5), "1.00,1.00 1.00,1.00");
    }
}
