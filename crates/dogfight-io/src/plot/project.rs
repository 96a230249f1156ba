//! The box a figure draws and the orthographic view of it: per-axis extents, the widening of
//! degenerate axes, and the projection of a point (ft) onto the page (px, y down).

use dogfight_core::geom::dot;

use super::Axes;

/// Smallest axis range, as a fraction of the largest (an axis under it is widened).
pub const MIN_RANGE_FRACTION: f64 = 0.2;

/// An axis-aligned box: per coordinate minimum and maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// x, y, z minima, ft.
    pub min: [f64; 3],
    /// x, y, z maxima, ft.
    pub max: [f64; 3],
}

impl Bounds {
    /// Nothing yet: every minimum +inf, every maximum -inf.
    pub(crate) fn empty() -> Self {
        Bounds {
            min: [f64::INFINITY; 3],
            max: [f64::NEG_INFINITY; 3],
        }
    }

    /// Grows the box to hold `p`.
    pub(crate) fn add(&mut self, p: [f64; 3]) {
        for (i, c) in p.into_iter().enumerate() {
            self.min[i] = self.min[i].min(c);
            self.max[i] = self.max[i].max(c);
        }
    }

    /// max - min along axis i.
    pub fn range(&self, i: usize) -> f64 {
        self.max[i] - self.min[i]
    }

    /// Widened so that no range is under [`MIN_RANGE_FRACTION`] of the largest, nor under
    /// 1 ft: each such axis is widened symmetrically about its middle.
    pub fn padded(&self) -> Bounds {
        let largest = (0..3).map(|i| self.range(i)).fold(1.0, f64::max);
        let least = (MIN_RANGE_FRACTION * largest).max(1.0);
        let mut b = *self;
        for i in 0..3 {
            if self.range(i) < least {
                let c = 0.5 * (self.min[i] + self.max[i]);
                b.min[i] = c - 0.5 * least;
                b.max[i] = c + 0.5 * least;
            }
        }
        b
    }

    /// The axes (0 = x, 1 = y, 2 = z) along which `self` is wider than `inner`.
    pub fn widened_from(&self, inner: &Bounds) -> Vec<usize> {
        (0..3)
            .filter(|&i| self.min[i] != inner.min[i] || self.max[i] != inner.max[i])
            .collect()
    }
}

/// Corner of the box: each flag picks the maximum (true) or minimum (false) of its axis.
pub(crate) fn corner(b: &Bounds, x: bool, y: bool, z: bool) -> [f64; 3] {
    [
        if x { b.max[0] } else { b.min[0] },
        if y { b.max[1] } else { b.min[1] },
        if z { b.max[2] } else { b.min[2] },
    ]
}

/// The orthographic view and its fit to a region of the page.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    right: [f64; 3],
    up: [f64; 3],
    /// Unit vector from the scene towards the viewer.
    pub(crate) toward: [f64; 3],
    centre: [f64; 3],
    unit: [f64; 3],
    scale: f64,
    offset: [f64; 2],
}

impl View {
    /// Seen from azimuth `az_deg` (in the x-y plane from +x toward +y) and elevation `el_deg`,
    /// the box's eight corners fitted, centred, into `fit` = (left, top, right, bottom), px.
    pub(crate) fn new(
        bounds: &Bounds,
        axes: Axes,
        az_deg: f64,
        el_deg: f64,
        fit: [f64; 4],
    ) -> View {
        let (sa, ca) = az_deg.to_radians().sin_cos();
        let (se, ce) = el_deg.to_radians().sin_cos();
        let right = [-sa, ca, 0.0];
        let up = [-se * ca, -se * sa, ce];
        let toward = [ce * ca, ce * sa, se];
        let centre: [f64; 3] = std::array::from_fn(|i| 0.5 * (bounds.min[i] + bounds.max[i]));
        let largest = (0..3).map(|i| bounds.range(i)).fold(0.0, f64::max);
        let unit: [f64; 3] = std::array::from_fn(|i| match axes {
            Axes::Equal => largest,
            Axes::Fill => bounds.range(i),
        });
        let mut v = View {
            right,
            up,
            toward,
            centre,
            unit,
            scale: 1.0,
            offset: [0.0, 0.0],
        };
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for k in 0..8 {
            let c = corner(bounds, k & 1 != 0, k & 2 != 0, k & 4 != 0);
            let q = v.raw(c);
            for j in 0..2 {
                lo[j] = lo[j].min(q[j]);
                hi[j] = hi[j].max(q[j]);
            }
        }
        let [left, top, right_px, bottom] = fit;
        let bw = (hi[0] - lo[0]).max(1e-9);
        let bh = (hi[1] - lo[1]).max(1e-9);
        v.scale = ((right_px - left) / bw).min((bottom - top) / bh);
        let (cx, cy) = (0.5 * (left + right_px), 0.5 * (top + bottom));
        v.offset = [
            cx - v.scale * 0.5 * (lo[0] + hi[0]),
            cy + v.scale * 0.5 * (lo[1] + hi[1]),
        ];
        v
    }

    /// Normalised view coordinates (right, up).
    fn raw(&self, p: [f64; 3]) -> [f64; 2] {
        let u: [f64; 3] = std::array::from_fn(|i| (p[i] - self.centre[i]) / self.unit[i]);
        [dot(&u, &self.right), dot(&u, &self.up)]
    }

    /// Page coordinates, px (y down).
    pub(crate) fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let q = self.raw(p);
        [
            self.offset[0] + self.scale * q[0],
            self.offset[1] - self.scale * q[1],
        ]
    }
}
