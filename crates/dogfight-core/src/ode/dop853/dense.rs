//! Dense output of [`Dop853`]: the 7th-order interpolant of the last accepted step
//! (Hairer's `dop853.f`, `CONTD8`), prepared lazily with three extra stages.

use super::tableau::{A, C, D};
use super::{combine, Dense, Dop853};
use crate::ode::OdeState;
use crate::ode::OdeSystem;

impl<S: OdeState> Dop853<S> {
    /// Computes the dense-output coefficients of the last accepted step (3 evaluations
    /// of `f`, counted in `stats`). No-op if already done for this step, or if no step
    /// was taken since `new`/`restart`. `sys` must be the system that took the step.
    pub fn prepare_dense<F: OdeSystem<S>>(&mut self, sys: &mut F) {
        if self.dense != Dense::Pending {
            return;
        }
        let h = self.h_last;
        let t0 = self.t_prev;
        let y0 = &self.y_prev;
        let k = &self.k[self.cur];
        let f1 = &self.dy; // stage 12 (FSAL)
        let a = &A;
        let mut yt = *y0;
        let mut k13 = S::zeros();
        let mut k14 = S::zeros();
        let mut k15 = S::zeros();
        combine(
            &mut yt,
            y0,
            h,
            [
                a[13][0], a[13][6], a[13][7], a[13][8], a[13][9], a[13][10], a[13][11], a[13][12],
            ],
            [&k[0], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11], f1],
        );
        sys.rhs(t0 + C[13] * h, &yt, &mut k13);
        combine(
            &mut yt,
            y0,
            h,
            [
                a[14][0], a[14][5], a[14][6], a[14][7], a[14][10], a[14][11], a[14][12], a[14][13],
            ],
            [&k[0], &k[5], &k[6], &k[7], &k[10], &k[11], f1, &k13],
        );
        sys.rhs(t0 + C[14] * h, &yt, &mut k14);
        combine(
            &mut yt,
            y0,
            h,
            [
                a[15][0], a[15][5], a[15][6], a[15][7], a[15][8], a[15][12], a[15][13], a[15][14],
            ],
            [&k[0], &k[5], &k[6], &k[7], &k[8], f1, &k13, &k14],
        );
        sys.rhs(t0 + C[15] * h, &yt, &mut k15);
        self.stats.n_rhs += 3;

        let zero = S::zeros();
        let ks: [&S; 12] = [
            &k[0], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11], f1, &k13, &k14, &k15,
        ];
        const IDX: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];
        for (c, d) in self.cont[4..].iter_mut().zip(&D) {
            combine(c, &zero, h, IDX.map(|j| d[j]), ks);
        }
        let n = S::LEN;
        let y0 = &self.y_prev.as_slice()[..n];
        let y1 = &self.y.as_slice()[..n];
        let f0 = &k[0].as_slice()[..n];
        let f1 = &self.dy.as_slice()[..n];
        let [c0, c1, c2, c3, ..] = &mut self.cont;
        let (c0, c1) = (&mut c0.as_mut_slice()[..n], &mut c1.as_mut_slice()[..n]);
        let (c2, c3) = (&mut c2.as_mut_slice()[..n], &mut c3.as_mut_slice()[..n]);
        for i in 0..n {
            let ydiff = y1[i] - y0[i];
            let bspl = h * f0[i] - ydiff;
            c0[i] = y0[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * f1[i] - bspl;
        }
        self.dense = Dense::Ready;
    }

    /// Whether [`interpolate`](Self::interpolate) may be called (the dense output of the
    /// last step is prepared, or no step was taken since `new`/`restart`).
    pub fn dense_ready(&self) -> bool {
        self.dense != Dense::Pending
    }

    /// 7th-order dense output over the last accepted step `[t_prev(), t()]`, either
    /// direction; exact (bit for bit) at both end points. Outside the step it
    /// extrapolates (inaccurately). Before the first step / after `restart` it returns
    /// the current state.
    ///
    /// # Panics
    /// If [`prepare_dense`](Self::prepare_dense) was not called for the last step.
    #[inline]
    pub fn interpolate(&self, t: f64) -> S {
        let mut out = self.y;
        self.interpolate_into(t, &mut out);
        out
    }

    /// Like [`interpolate`](Self::interpolate), writing into `out`.
    #[inline]
    pub fn interpolate_into(&self, t: f64, out: &mut S) {
        assert!(
            self.dense != Dense::Pending,
            "Dop853::interpolate: call prepare_dense() after each step before interpolating"
        );
        if t == self.t || self.dense == Dense::Degenerate {
            *out = self.y;
            return;
        }
        if t == self.t_prev {
            *out = self.y_prev;
            return;
        }
        let s = (t - self.t_prev) / self.h_last;
        let s1 = 1.0 - s;
        let n = S::LEN;
        let c = self.cont.each_ref().map(|c| &c.as_slice()[..n]);
        let o = &mut out.as_mut_slice()[..n];
        for i in 0..n {
            let mut v = c[7][i];
            v = c[6][i] + s * v;
            v = c[5][i] + s1 * v;
            v = c[4][i] + s * v;
            v = c[3][i] + s1 * v;
            v = c[2][i] + s * v;
            v = c[1][i] + s1 * v;
            o[i] = c[0][i] + s * v;
        }
    }
}
