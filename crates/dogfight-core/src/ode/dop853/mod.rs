//! DOP853: the explicit Runge-Kutta pair of order 8(5,3) of Dormand & Prince, with the
//! 7th-order dense output, following Hairer's `dop853.f` (Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., Sec. II.10).
//!
//! The documentation (design, cost accounting, dense output, step-size control) is on
//! [`Dop853`]. The coefficients and the order-condition tests that check them are in
//! `tableau.rs`; the dense output (`prepare_dense`, `interpolate`) is in `dense.rs`.

mod dense;
mod tableau;

use self::tableau::{A, B, BHH, C, E5, N_STAGES};
use super::options::{OdeError, Options, Stats};
use super::{OdeState, OdeSystem};

/// Result of [`Dop853::step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepStatus {
    /// One step accepted, `t_end` not reached yet.
    Stepped,
    /// `t() == t_end()` exactly.
    Finished,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dense {
    /// No step since `new`/`restart`: the last "step" is `[t, t]`.
    Degenerate,
    /// Stages of the last accepted step available, coefficients not yet computed.
    Pending,
    /// Coefficients of the last accepted step computed.
    Ready,
}

/// The DOP853 integrator (Hairer's `dop853.f`), generic over a fixed-size state.
///
/// # Design
///
/// * Generic over a fixed-size [`OdeState`]; every buffer is a stack array of `S`
///   (`[[S; 12]; 2]` for the stages, `[S; 8]` for the dense coefficients). Neither
///   [`Dop853::new`], [`Dop853::step`], [`Dop853::prepare_dense`] nor
///   [`Dop853::interpolate`] allocate.
/// * Works identically forwards and backwards in time: `direction() = +1` if
///   `t_end >= t0`, `-1` otherwise (a solver created with `t_end == t0` has direction `+1`).
/// * FSAL: the derivative at the end of an accepted step is reused as the first stage of
///   the next one, so an accepted step costs 12 evaluations of `f`, a rejected one 11.
///
/// # Cost accounting (`Stats::n_rhs`)
///
/// * `new`: 1 evaluation (`f(t0, y0)`), plus 1 for the initial-step heuristic when
///   `Options::h_init` and `Options::fixed_step` are both `None` and `t_end != t0`.
/// * each step attempt: 11; each accepted step: +1 (the FSAL derivative).
/// * `prepare_dense`: 3, once per accepted step, only if it is called.
/// * `restart`: 1.
///
/// # Dense output: explicit, lazy preparation
///
/// The 7th-order interpolant needs three extra evaluations of `f` per step. They are
/// done only on request: call [`Dop853::prepare_dense`] after a step (it is a no-op if
/// the coefficients for the current step already exist), then [`Dop853::interpolate`]
/// as often as needed. `interpolate` panics (in release builds too) if the current
/// step has not been prepared, because silently interpolating with the coefficients of
/// an older step would be wrong. Before the first step (and right after a
/// [`Dop853::restart`]) the "last step" is the degenerate interval `[t, t]`; it needs no
/// preparation and `interpolate` returns the current state for every `t`.
///
/// The stages of the last *accepted* step are kept in a separate buffer from the ones
/// of the attempt in progress, so a failing `step` (error returned) leaves the previous
/// step, its dense output and `prepare_dense` fully usable.
///
/// # Step-size control
///
/// Exactly as `dop853.f` with `beta = 0`: error `err` = Hairer's combined 5th/3rd-order
/// estimate in the RMS norm with weights `sc_i = atol + rtol * max(|y_i|, |ynew_i|)`;
/// `fac = clamp(err^(1/8) / safety, 1/fac_max, 1/fac_min)`, `h_new = h / fac`; after a
/// rejection the following accepted step may not increase `h`; a rejected step uses
/// `h_new = h / min(1/fac_min, err^(1/8) / safety)`; `|h| <= h_max`. The final step is
/// stretched by up to 1 % (but not beyond `h_max`) to land on `t_end`, which is then hit
/// exactly (`t() == t_end()`). The first step comes from `Options::h_init` or Hairer's
/// `HINIT` heuristic (with RMS norms, as in the book; 1 extra evaluation). A solver
/// created with `t_end == t0` and no `h_init` starts from `|h| = 1e-6` if its interval is
/// later extended with [`Dop853::set_t_end`].
///
/// A step whose error estimate, new state or FSAL derivative is not finite is rejected
/// and `h` is multiplied by `fac_min`; if the proposed `|h|` falls to `16 * eps * |t|`
/// or below, `step` returns [`OdeError::StepSizeTooSmall`]. In fixed-step mode a
/// non-finite value gives [`OdeError::NonFinite`] immediately. `Options::max_steps`
/// bounds the total number of step attempts (accepted + rejected) since `new`.
#[derive(Debug, Clone)]
pub struct Dop853<S> {
    opts: Options,
    t: f64,
    y: S,
    dy: S,
    t_prev: f64,
    y_prev: S,
    t_end: f64,
    dir: f64,
    /// Signed proposal for the next step.
    h: f64,
    /// Signed size of the last accepted step (0 if none).
    h_last: f64,
    /// Two stage buffers; `k[cur]` holds the stages of the last accepted step.
    k: [[S; N_STAGES]; 2],
    cur: usize,
    cont: [S; 8],
    dense: Dense,
    reject: bool,
    finished: bool,
    stats: Stats,
}

// ---------------------------------------------------------------------------------------
// Kernels
// ---------------------------------------------------------------------------------------

/// `out = y + h * sum_j coef[j] * ks[j]`, one pass over the components.
#[inline(always)]
fn combine<S: OdeState, const M: usize>(out: &mut S, y: &S, h: f64, coef: [f64; M], ks: [&S; M]) {
    let n = S::LEN;
    let ks = ks.map(|k| &k.as_slice()[..n]);
    let y = &y.as_slice()[..n];
    let out = &mut out.as_mut_slice()[..n];
    for i in 0..n {
        let mut acc = coef[0] * ks[0][i];
        for j in 1..M {
            acc += coef[j] * ks[j][i];
        }
        out[i] = y[i] + h * acc;
    }
}

#[inline]
fn all_finite<S: OdeState>(s: &S) -> bool {
    s.as_slice().iter().all(|v| v.is_finite())
}

/// Evaluates stages 1..=11 into `k` (`k[0]` must hold `f(t, y)`).
#[inline(always)]
fn rk_stages<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t: f64,
    t_new: f64,
    h: f64,
    y: &S,
    k: &mut [S; N_STAGES],
) {
    let a = &A;
    let mut yt = *y;
    combine(&mut yt, y, h, [a[1][0]], [&k[0]]);
    sys.rhs(t + C[1] * h, &yt, &mut k[1]);
    combine(&mut yt, y, h, [a[2][0], a[2][1]], [&k[0], &k[1]]);
    sys.rhs(t + C[2] * h, &yt, &mut k[2]);
    combine(&mut yt, y, h, [a[3][0], a[3][2]], [&k[0], &k[2]]);
    sys.rhs(t + C[3] * h, &yt, &mut k[3]);
    combine(
        &mut yt,
        y,
        h,
        [a[4][0], a[4][2], a[4][3]],
        [&k[0], &k[2], &k[3]],
    );
    sys.rhs(t + C[4] * h, &yt, &mut k[4]);
    combine(
        &mut yt,
        y,
        h,
        [a[5][0], a[5][3], a[5][4]],
        [&k[0], &k[3], &k[4]],
    );
    sys.rhs(t + C[5] * h, &yt, &mut k[5]);
    combine(
        &mut yt,
        y,
        h,
        [a[6][0], a[6][3], a[6][4], a[6][5]],
        [&k[0], &k[3], &k[4], &k[5]],
    );
    sys.rhs(t + C[6] * h, &yt, &mut k[6]);
    combine(
        &mut yt,
        y,
        h,
        [a[7][0], a[7][3], a[7][4], a[7][5], a[7][6]],
        [&k[0], &k[3], &k[4], &k[5], &k[6]],
    );
    sys.rhs(t + C[7] * h, &yt, &mut k[7]);
    combine(
        &mut yt,
        y,
        h,
        [a[8][0], a[8][3], a[8][4], a[8][5], a[8][6], a[8][7]],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7]],
    );
    sys.rhs(t + C[8] * h, &yt, &mut k[8]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[9][0], a[9][3], a[9][4], a[9][5], a[9][6], a[9][7], a[9][8],
        ],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8]],
    );
    sys.rhs(t + C[9] * h, &yt, &mut k[9]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[10][0], a[10][3], a[10][4], a[10][5], a[10][6], a[10][7], a[10][8], a[10][9],
        ],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8], &k[9]],
    );
    sys.rhs(t + C[10] * h, &yt, &mut k[10]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[11][0], a[11][3], a[11][4], a[11][5], a[11][6], a[11][7], a[11][8], a[11][9],
            a[11][10],
        ],
        [
            &k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10],
        ],
    );
    // c_11 = 1: evaluate exactly at the end of the step.
    sys.rhs(t_new, &yt, &mut k[11]);
}

/// `ynew = y + h * sum b_j k_j`; returns Hairer's error norm (`NaN` if `ynew` is not finite).
///
/// Two passes: a vectorisable component-wise pass that stores the squared scaled
/// estimates, then lane-blocked sums (a single running sum would serialise the loop).
#[inline(always)]
fn solution_and_error<S: OdeState>(
    y: &S,
    k: &[S; N_STAGES],
    h: f64,
    ynew: &mut S,
    atol: f64,
    rtol: f64,
) -> f64 {
    let n = S::LEN;
    if n == 0 {
        return 0.0;
    }
    let mut sq3 = S::zeros();
    let mut sq5 = S::zeros();
    {
        let y = &y.as_slice()[..n];
        let yn = &mut ynew.as_mut_slice()[..n];
        let q3 = &mut sq3.as_mut_slice()[..n];
        let q5 = &mut sq5.as_mut_slice()[..n];
        let k0 = &k[0].as_slice()[..n];
        let k5 = &k[5].as_slice()[..n];
        let k6 = &k[6].as_slice()[..n];
        let k7 = &k[7].as_slice()[..n];
        let k8 = &k[8].as_slice()[..n];
        let k9 = &k[9].as_slice()[..n];
        let k10 = &k[10].as_slice()[..n];
        let k11 = &k[11].as_slice()[..n];
        for i in 0..n {
            let bs = B[0] * k0[i]
                + B[5] * k5[i]
                + B[6] * k6[i]
                + B[7] * k7[i]
                + B[8] * k8[i]
                + B[9] * k9[i]
                + B[10] * k10[i]
                + B[11] * k11[i];
            let v = y[i] + h * bs;
            yn[i] = v;
            let sk = (atol + rtol * y[i].abs().max(v.abs())).max(f64::MIN_POSITIVE);
            let inv = 1.0 / sk;
            let e3 = (bs - BHH[0] * k0[i] - BHH[1] * k8[i] - BHH[2] * k11[i]) * inv;
            let e5 = (E5[0] * k0[i]
                + E5[5] * k5[i]
                + E5[6] * k6[i]
                + E5[7] * k7[i]
                + E5[8] * k8[i]
                + E5[9] * k9[i]
                + E5[10] * k10[i]
                + E5[11] * k11[i])
                * inv;
            q3[i] = e3 * e3;
            // `v * 0.0` is NaN iff `v` is not finite: poisons the estimate without a branch.
            q5[i] = e5 * e5 + v * 0.0;
        }
    }
    let err3 = lane_sum(sq3.as_slice());
    let err5 = lane_sum(sq5.as_slice());
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt()
}

/// Sum with four independent accumulators (vectorises; order differs from a plain sum).
#[inline(always)]
fn lane_sum(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..4 {
            acc[l] += c[l];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for &v in rest {
        s += v;
    }
    s
}

/// `ynew = y + h * sum b_j k_j` (fixed-step mode, no error estimate).
#[inline(always)]
fn solution_only<S: OdeState>(y: &S, k: &[S; N_STAGES], h: f64, ynew: &mut S) {
    combine(
        ynew,
        y,
        h,
        [B[0], B[5], B[6], B[7], B[8], B[9], B[10], B[11]],
        [&k[0], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11]],
    );
}

/// RMS norm of `v / sk` with `sk = atol + rtol |y|`.
fn weighted_rms<S: OdeState>(v: &S, y: &S, atol: f64, rtol: f64) -> f64 {
    if S::LEN == 0 {
        return 0.0;
    }
    let s: f64 = v
        .as_slice()
        .iter()
        .zip(y.as_slice())
        .map(|(&vi, &yi)| {
            let sk = (atol + rtol * yi.abs()).max(f64::MIN_POSITIVE);
            (vi / sk) * (vi / sk)
        })
        .sum();
    (s / S::LEN as f64).sqrt()
}

/// Hairer's `HINIT` (with RMS norms, as in the book): returns a signed initial step.
fn initial_step<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t0: f64,
    y0: &S,
    f0: &S,
    dir: f64,
    opts: &Options,
    stats: &mut Stats,
) -> f64 {
    let (atol, rtol) = (opts.atol, opts.rtol);
    let dnf = weighted_rms(f0, y0, atol, rtol);
    let dny = weighted_rms(y0, y0, atol, rtol);
    let mut h = if dnf <= 1e-5 || dny <= 1e-5 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(opts.h_max);
    let hs = dir * h;
    let mut y1 = *y0;
    for ((o, &yi), &fi) in y1
        .as_mut_slice()
        .iter_mut()
        .zip(y0.as_slice())
        .zip(f0.as_slice())
    {
        *o = yi + hs * fi;
    }
    let mut f1 = S::zeros();
    sys.rhs(t0 + hs, &y1, &mut f1);
    stats.n_rhs += 1;
    for (d, &fi) in f1.as_mut_slice().iter_mut().zip(f0.as_slice()) {
        *d -= fi;
    }
    let der2 = weighted_rms(&f1, y0, atol, rtol) / h;
    let der12 = der2.max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    let mut h = (100.0 * h).min(h1).min(opts.h_max);
    if !(h.is_finite() && h > 0.0) {
        h = 1e-6f64.min(opts.h_max);
    }
    dir * h
}

// ---------------------------------------------------------------------------------------
// The integrator
// ---------------------------------------------------------------------------------------

impl<S: OdeState> Dop853<S> {
    /// Creates the integrator at `(t0, y0)` heading for `t_end` (either direction;
    /// `t_end == t0` is allowed and gives an immediately finished solver). Evaluates
    /// `f(t0, y0)` (and once more for the initial-step heuristic, see the type docs).
    // Always inlined: returned through a `Result`, the solver (3.5 KB of stage buffers for
    // the two-aircraft state) was built in one frame and copied into the caller's, once per
    // control interval of an engagement (callgrind: -6 % instructions of a vector-env step).
    #[inline(always)]
    pub fn new<F: OdeSystem<S>>(
        sys: &mut F,
        t0: f64,
        y0: S,
        t_end: f64,
        opts: &Options,
    ) -> Result<Self, OdeError> {
        opts.validate()?;
        if !(t0.is_finite() && t_end.is_finite()) {
            return Err(OdeError::InvalidInterval {
                t0,
                t_end,
                reason: "end points must be finite",
            });
        }
        if !all_finite(&y0) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let mut stats = Stats::default();
        let mut dy = S::zeros();
        sys.rhs(t0, &y0, &mut dy);
        stats.n_rhs += 1;
        if !all_finite(&dy) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let h = if let Some(hf) = opts.fixed_step {
            dir * hf
        } else if let Some(h0) = opts.h_init {
            dir * h0.min(opts.h_max)
        } else if t_end == t0 {
            0.0
        } else {
            initial_step(sys, t0, &y0, &dy, dir, opts, &mut stats)
        };
        Ok(Self {
            opts: *opts,
            t: t0,
            y: y0,
            dy,
            t_prev: t0,
            y_prev: y0,
            t_end,
            dir,
            h,
            h_last: 0.0,
            k: [[S::zeros(); N_STAGES]; 2],
            cur: 0,
            cont: [S::zeros(); 8],
            dense: Dense::Degenerate,
            reject: false,
            finished: t_end == t0,
            stats,
        })
    }

    /// Performs one accepted step (rejected attempts are retried internally), never
    /// beyond `t_end`. Returns `Finished` once `t() == t_end()` (on the step that gets
    /// there, and without doing any work on later calls).
    pub fn step<F: OdeSystem<S>>(&mut self, sys: &mut F) -> Result<StepStatus, OdeError> {
        if self.finished {
            return Ok(StepStatus::Finished);
        }
        let w = 1 - self.cur;
        let facc1 = 1.0 / self.opts.fac_min;
        let facc2 = 1.0 / self.opts.fac_max;
        loop {
            let attempts = self.stats.n_accepted + self.stats.n_rejected;
            if attempts >= self.opts.max_steps {
                return Err(OdeError::TooManySteps {
                    t: self.t,
                    steps: attempts,
                });
            }
            let (h, last) = if let Some(hf) = self.opts.fixed_step {
                let h = self.dir * hf;
                // Absorb rounding of the accumulated time only.
                if (self.t + h * (1.0 + 1e-9) - self.t_end) * self.dir >= 0.0 {
                    (self.t_end - self.t, true)
                } else {
                    (h, false)
                }
            } else {
                let mut h = self.h;
                if h.abs() > self.opts.h_max {
                    h = self.dir * self.opts.h_max;
                }
                if h.is_nan() || h.abs() <= 16.0 * f64::EPSILON * self.t.abs() {
                    return Err(OdeError::StepSizeTooSmall { t: self.t, h });
                }
                let rest = self.t_end - self.t;
                // Stretch the final step by up to 1 % (as dop853.f), but never beyond h_max.
                if (self.t + 1.01 * h - self.t_end) * self.dir >= 0.0
                    && rest.abs() <= self.opts.h_max
                {
                    (rest, true)
                } else {
                    (h, false)
                }
            };
            let t_new = if last { self.t_end } else { self.t + h };

            let k = &mut self.k[w];
            k[0] = self.dy;
            rk_stages(sys, self.t, t_new, h, &self.y, k);
            self.stats.n_rhs += N_STAGES - 1;
            let mut ynew = self.y;

            if self.opts.fixed_step.is_some() {
                solution_only(&self.y, k, h, &mut ynew);
                if !all_finite(&ynew) {
                    return Err(OdeError::NonFinite { t: t_new });
                }
                let mut fsal = S::zeros();
                sys.rhs(t_new, &ynew, &mut fsal);
                self.stats.n_rhs += 1;
                if !all_finite(&fsal) {
                    return Err(OdeError::NonFinite { t: t_new });
                }
                let hnext = self.h;
                return Ok(self.commit(w, h, t_new, ynew, fsal, hnext, last));
            }

            let err = solution_and_error(&self.y, k, h, &mut ynew, self.opts.atol, self.opts.rtol);
            // err^(1/8) (expo1 of dop853 with beta = 0); three square roots beat powf.
            let fac11 = err.sqrt().sqrt().sqrt();
            if err <= 1.0 {
                let mut fsal = S::zeros();
                sys.rhs(t_new, &ynew, &mut fsal);
                self.stats.n_rhs += 1;
                if !all_finite(&fsal) {
                    self.stats.n_rejected += 1;
                    self.reject = true;
                    self.h = h * self.opts.fac_min;
                    continue;
                }
                let fac = (fac11 / self.opts.safety).min(facc1).max(facc2);
                let mut hnew = h / fac;
                if hnew.abs() > self.opts.h_max {
                    hnew = self.dir * self.opts.h_max;
                }
                if self.reject {
                    hnew = self.dir * hnew.abs().min(h.abs());
                }
                return Ok(self.commit(w, h, t_new, ynew, fsal, hnew, last));
            }
            // Rejected (this branch also catches a NaN error estimate: `min` ignores NaN).
            self.stats.n_rejected += 1;
            self.reject = true;
            self.h = h / facc1.min(fac11 / self.opts.safety);
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn commit(
        &mut self,
        w: usize,
        h: f64,
        t_new: f64,
        ynew: S,
        fsal: S,
        hnew: f64,
        last: bool,
    ) -> StepStatus {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.t = t_new;
        self.y = ynew;
        self.dy = fsal;
        self.h_last = h;
        self.h = hnew;
        self.cur = w;
        self.dense = Dense::Pending;
        self.reject = false;
        self.stats.n_accepted += 1;
        if last {
            self.finished = true;
            StepStatus::Finished
        } else {
            StepStatus::Stepped
        }
    }

    /// Restarts at `(t, y)` (after an event or a discontinuity of `f`): evaluates
    /// `f(t, y)` (1 evaluation), keeps `stats`, `t_end`, the direction and the proposed
    /// step size. `t` must not lie beyond `t_end`.
    pub fn restart<F: OdeSystem<S>>(&mut self, sys: &mut F, t: f64, y: S) -> Result<(), OdeError> {
        if !t.is_finite() || (self.t_end - t) * self.dir < 0.0 {
            return Err(OdeError::InvalidInterval {
                t0: t,
                t_end: self.t_end,
                reason: "restart point must be finite and not beyond t_end",
            });
        }
        if !all_finite(&y) {
            return Err(OdeError::NonFinite { t });
        }
        let mut dy = S::zeros();
        sys.rhs(t, &y, &mut dy);
        self.stats.n_rhs += 1;
        if !all_finite(&dy) {
            return Err(OdeError::NonFinite { t });
        }
        self.t = t;
        self.y = y;
        self.dy = dy;
        self.t_prev = t;
        self.y_prev = y;
        self.h_last = 0.0;
        self.dense = Dense::Degenerate;
        self.reject = false;
        self.finished = t == self.t_end;
        if self.h == 0.0 {
            // Only possible for a solver created with t_end == t0 and adaptive steps.
            self.h = self.dir * self.opts.h_init.unwrap_or(1e-6).min(self.opts.h_max);
        }
        Ok(())
    }

    /// Moves the end point. It must be finite and not behind `t()` in the direction of
    /// integration (`t_end == t()` is allowed and finishes the solver).
    pub fn set_t_end(&mut self, t_end: f64) -> Result<(), OdeError> {
        if !t_end.is_finite() || (t_end - self.t) * self.dir < 0.0 {
            return Err(OdeError::InvalidInterval {
                t0: self.t,
                t_end,
                reason: "new t_end must be finite and not behind t in the direction of integration",
            });
        }
        self.t_end = t_end;
        self.finished = self.t == t_end;
        if self.h == 0.0 && !self.finished {
            self.h = self.dir * self.opts.h_init.unwrap_or(1e-6).min(self.opts.h_max);
        }
        Ok(())
    }

    /// Current time.
    #[inline]
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state.
    #[inline]
    pub fn y(&self) -> &S {
        &self.y
    }
    /// `f(t, y)` at the current point (the FSAL derivative).
    #[inline]
    pub fn dy(&self) -> &S {
        &self.dy
    }
    /// Start of the last accepted step (`== t()` before the first step / after `restart`).
    #[inline]
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    /// State at `t_prev()`.
    #[inline]
    pub fn y_prev(&self) -> &S {
        &self.y_prev
    }
    /// Signed proposal for the next step.
    #[inline]
    pub fn h_next(&self) -> f64 {
        self.h
    }
    /// End point.
    #[inline]
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// `+1.0` or `-1.0`.
    #[inline]
    pub fn direction(&self) -> f64 {
        self.dir
    }
    /// Work counters.
    #[inline]
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// The options in use.
    #[inline]
    pub fn options(&self) -> &Options {
        &self.opts
    }
}
