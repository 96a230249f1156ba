//! Text on the page: how wide a string is in the figures' font, wrapping and fitting text into
//! a width, and placing axis labels so that they overlap neither each other nor the page's
//! edge.

/// Advance of every glyph of DejaVu Sans Mono, em (1233 of 2048 font units; the font is
/// monospaced, so this is exact for every character it has).
pub const ADVANCE_EM: f64 = 1233.0 / 2048.0;
/// Ascent above the baseline that a label's box allows for, em (DejaVu's 1901 of 2048 units).
pub const ASCENT_EM: f64 = 1901.0 / 2048.0;
/// Descent below the baseline, em (483 of 2048 units).
pub const DESCENT_EM: f64 = 483.0 / 2048.0;

/// Width of `text` set at `size` px, px.
pub fn text_width(text: &str, size: f64) -> f64 {
    ADVANCE_EM * size * text.chars().count() as f64
}

/// How many characters fit in `max_px` at `size` px (at least 1).
fn chars_per_line(size: f64, max_px: f64) -> usize {
    ((max_px / (ADVANCE_EM * size)).floor() as usize).max(1)
}

/// `text` broken into lines at most `max_px` wide at `size` px: at spaces where it can, inside
/// a word longer than a line where it must. Continuation lines start with `indent` spaces.
pub fn wrap(text: &str, size: f64, max_px: f64, indent: usize) -> Vec<String> {
    let width = chars_per_line(size, max_px);
    if text.chars().count() <= width && !text.contains('\n') {
        return vec![text.to_string()];
    }
    let indent = indent.min(width.saturating_sub(1));
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    let mut len = 0; // characters in `line`
    let start = |lines: &Vec<String>| if lines.is_empty() { 0 } else { indent };
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let gap = usize::from(len > start(&lines));
            if len + gap + word.len() <= width {
                if gap == 1 {
                    line.push(' ');
                }
                line.extend(word.iter());
                len += gap + word.len();
                break;
            }
            if len > start(&lines) {
                // The word goes on the next line.
                lines.push(std::mem::take(&mut line));
            } else {
                // A word longer than a whole line: cut it.
                let room = width - len;
                line.extend(word.drain(..room));
                lines.push(std::mem::take(&mut line));
            }
            line = " ".repeat(indent);
            len = indent;
        }
    }
    if len > start(&lines) || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// The first size in `sizes` (largest first) at which `text` wraps into at most `max_lines`
/// lines of at most `max_px`, and those lines. Where none does, the smallest size, its first
/// `max_lines` lines, the last of them ending in an ellipsis.
pub fn fit(text: &str, max_px: f64, sizes: &[f64], max_lines: usize) -> (f64, Vec<String>) {
    let max_lines = max_lines.max(1);
    for &size in sizes {
        let lines = wrap(text, size, max_px, 0);
        if lines.len() <= max_lines {
            let lines = if lines.len() > 1 {
                balance(text, size, max_px, lines.len())
            } else {
                lines
            };
            return (size, lines);
        }
    }
    let size = sizes.last().copied().unwrap_or(12.0);
    let mut lines = wrap(text, size, max_px, 0);
    lines.truncate(max_lines);
    if let Some(last) = lines.last_mut() {
        let width = chars_per_line(size, max_px);
        let mut chars: Vec<char> = last.chars().collect();
        chars.truncate(width.saturating_sub(1));
        *last = chars.into_iter().collect::<String>() + "\u{2026}";
    }
    (size, lines)
}

/// `text` in `n` lines no wider than `max_px`, broken where they read best: at the ends of
/// sentences (". ") where whole sentences fit the lines, else at the spaces that make the
/// longest line shortest.
fn balance(text: &str, size: f64, max_px: f64, n: usize) -> Vec<String> {
    let width = chars_per_line(size, max_px);
    // Sentences packed greedily into lines.
    let mut sentences: Vec<String> = text.split(". ").map(str::to_string).collect();
    let last = sentences.len() - 1;
    for s in &mut sentences[..last] {
        s.push('.');
    }
    let mut lines: Vec<String> = Vec::new();
    for s in sentences {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + s.chars().count() <= width => {
                l.push(' ');
                l.push_str(&s);
            }
            _ => lines.push(s),
        }
    }
    if lines.len() <= n && lines.iter().all(|l| l.chars().count() <= width) {
        return lines;
    }
    // The narrowest width that still takes n lines.
    let (mut lo, mut hi) = (1, width);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if wrap(text, size, mid as f64 * ADVANCE_EM * size + 1e-9, 0).len() <= n {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    wrap(text, size, lo as f64 * ADVANCE_EM * size + 1e-9, 0)
}

/// A text's box on the page, px: (left, top, right, bottom).
pub type TextBox = [f64; 4];

/// The box of `text` at `size` px with its baseline at `at`, anchored `anchor` (`start`,
/// `middle` or `end`), padded by `pad` px.
pub fn text_box(at: [f64; 2], anchor: &str, text: &str, size: f64, pad: f64) -> TextBox {
    let w = text_width(text, size);
    let x0 = match anchor {
        "start" => at[0],
        "end" => at[0] - w,
        _ => at[0] - 0.5 * w,
    };
    [
        x0 - pad,
        at[1] - ASCENT_EM * size - pad,
        x0 + w + pad,
        at[1] + DESCENT_EM * size + pad,
    ]
}

/// Unit normal of segment p-q on the page, pointing away from `mid`.
pub fn outward(p: [f64; 2], q: [f64; 2], mid: [f64; 2]) -> [f64; 2] {
    let d = [q[0] - p[0], q[1] - p[1]];
    let len = d[0].hypot(d[1]);
    let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    let away = [m[0] - mid[0], m[1] - mid[1]];
    let n = if len > 1e-9 {
        [-d[1] / len, d[0] / len]
    } else {
        let l = away[0].hypot(away[1]);
        if l > 1e-9 {
            [away[0] / l, away[1] / l]
        } else {
            [-1.0, 0.0]
        }
    };
    if n[0] * away[0] + n[1] * away[1] < 0.0 {
        [-n[0], -n[1]]
    } else {
        n
    }
}

/// Where a label goes: `dist` px from `pt` along `n`, anchored on its side.
pub fn label_at(pt: [f64; 2], n: [f64; 2], dist: f64) -> (f64, f64, &'static str) {
    let anchor = if n[0] > 0.5 {
        "start"
    } else if n[0] < -0.5 {
        "end"
    } else {
        "middle"
    };
    // Centre the text on the point vertically (12 px type: about 4 px below the middle).
    (
        pt[0] + dist * n[0],
        pt[1] + dist * n[1] + 4.0 + 4.0 * n[1],
        anchor,
    )
}

/// Places labels: each moved outward from its axis until it overlaps none placed before, and
/// kept inside an area of the page.
pub struct Placer {
    placed: Vec<TextBox>,
    area: TextBox,
}

impl Placer {
    /// Labels go inside `area` = (left, top, right, bottom), px.
    pub fn new(area: TextBox) -> Self {
        Placer {
            placed: Vec::new(),
            area,
        }
    }

    /// Moves a label (baseline point `at`, anchored `anchor`) along `n` in 6 px steps until
    /// its box overlaps none placed (at most 12 steps), then shifts it inside the area;
    /// records its box and returns its baseline point.
    pub fn place(
        &mut self,
        at: [f64; 2],
        n: [f64; 2],
        anchor: &str,
        text: &str,
        size: f64,
    ) -> [f64; 2] {
        let overlaps =
            |a: &TextBox, b: &TextBox| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
        let bbox = |p: [f64; 2]| text_box(p, anchor, text, size, 1.0);
        let mut p = at;
        for _ in 0..12 {
            let b = bbox(p);
            if !self.placed.iter().any(|q| overlaps(q, &b)) {
                break;
            }
            p = [p[0] + 6.0 * n[0], p[1] + 6.0 * n[1]];
        }
        let b = bbox(p);
        let [l, t, r, btm] = self.area;
        let dx = if b[0] < l {
            l - b[0]
        } else if b[2] > r {
            (r - b[2]).max(l - b[0])
        } else {
            0.0
        };
        let dy = if b[1] < t {
            t - b[1]
        } else if b[3] > btm {
            (btm - b[3]).max(t - b[1])
        } else {
            0.0
        };
        p = [p[0] + dx, p[1] + dy];
        self.placed.push(bbox(p));
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_breaks_at_spaces_and_inside_long_words() {
        // 10 px type: 6.02 px a character, so 50 px hold 8 characters.
        assert_eq!(wrap("aaa bbb ccc", 10.0, 50.0, 0), ["aaa bbb", "ccc"]);
        assert_eq!(wrap("abcdefghijkl", 10.0, 50.0, 0), ["abcdefgh", "ijkl"]);
        assert_eq!(wrap("aaa bbbbbb", 10.0, 50.0, 2), ["aaa", "  bbbbbb"]);
        assert_eq!(wrap("", 10.0, 50.0, 0), [""]);
        for line in wrap("x ".repeat(100).trim(), 12.0, 100.0, 3) {
            assert!(text_width(&line, 12.0) <= 100.0, "{line}");
        }
    }

    #[test]
    fn fit_shrinks_then_cuts() {
        let text = "word ".repeat(40);
        let (size, lines) = fit(&text, 300.0, &[18.0, 12.0], 2);
        assert_eq!(size, 12.0);
        assert_eq!(lines.len(), 2);
        assert!(lines[1].ends_with('\u{2026}'));
        for l in &lines {
            assert!(text_width(l, size) <= 300.0, "{l}");
        }
        assert_eq!(
            fit("short", 300.0, &[18.0, 12.0], 2),
            (18.0, vec!["short".into()])
        );
    }

    #[test]
    fn placed_labels_stay_inside_the_area() {
        let mut p = Placer::new([0.0, 0.0, 100.0, 100.0]);
        let at = p.place([95.0, 50.0], [1.0, 0.0], "start", "12345", 12.0);
        let b = text_box(at, "start", "12345", 12.0, 1.0);
        assert!(b[0] >= 0.0 && b[2] <= 100.0 + 1e-9, "{b:?}");
        let at = p.place([50.0, 2.0], [0.0, -1.0], "middle", "x", 12.0);
        assert!(text_box(at, "middle", "x", 12.0, 1.0)[1] >= -1e-9);
    }
}
