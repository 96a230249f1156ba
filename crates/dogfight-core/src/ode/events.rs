//! Event location on top of [`Dop853`] and a convenience driver, [`integrate`].
//!
//! The detection rules are documented on [`integrate`].

use super::dop853::Dop853;
use super::options::{OdeError, Options, Stats};
use super::{OdeState, OdeSystem};

/// Direction of a zero crossing, always with respect to **increasing time `t`**, whatever
/// the direction of integration: `Rising` means `g` goes from negative to positive as `t`
/// increases (so a backward integration meets a `Rising` event as a positive-to-negative
/// change in the order the solver visits the points).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// `g` goes from negative to positive as `t` increases.
    Rising,
    /// `g` goes from positive to negative as `t` increases.
    Falling,
    /// Both.
    Either,
}

impl Crossing {
    /// Whether a crossing that is rising in increasing time (`rising == true`) or
    /// falling (`false`) matches `self`.
    #[inline]
    pub fn matches(self, rising: bool) -> bool {
        match self {
            Crossing::Rising => rising,
            Crossing::Falling => !rising,
            Crossing::Either => true,
        }
    }
}

/// An event function `g(t, y)`; its zeros are events.
pub trait EventFn<S> {
    /// The value `g(t, y)`.
    fn value(&mut self, t: f64, y: &S) -> f64;
    /// Which crossings count (default `Either`).
    fn crossing(&self) -> Crossing {
        Crossing::Either
    }
    /// Whether the event stops [`integrate`] (default `true`).
    fn terminal(&self) -> bool {
        true
    }
}

/// Closures are terminal events with `Crossing::Either`.
impl<S, G: FnMut(f64, &S) -> f64> EventFn<S> for G {
    #[inline]
    fn value(&mut self, t: f64, y: &S) -> f64 {
        self(t, y)
    }
}

/// Why [`integrate`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// `t_end` was reached.
    Reached,
    /// The terminal event `events[index]` fired.
    Event {
        /// Index into the `events` slice.
        index: usize,
    },
}

/// Result of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<S> {
    /// Final time (`t_end` or the event time).
    pub t: f64,
    /// State at `t`.
    pub y: S,
    /// Why integration stopped.
    pub stop: StopReason,
    /// Work counters (including dense-output evaluations used for event location).
    pub stats: Stats,
}

const MAX_BRENT_ITER: usize = 200;

/// Finds a root of `g(t, solver.interpolate(t))` in the bracket `[t_a, t_b]` (any
/// order) inside the last accepted step, given `g_a = g(t_a, ·)` and `g_b = g(t_b, ·)` of
/// opposite signs. Brent's method, converged until the bracket is no wider than
/// `4 * eps * max(|t|, 1)` (or an exact zero is hit). Returns the root time and the
/// interpolated state there. The returned point is the end of the final bracket on the
/// `t_b` side (where `g` has the sign of `g_b`, or is zero).
///
/// Special cases: if `g_a == 0` returns `t_a`, else if `g_b == 0` returns `t_b`; if the
/// values do not bracket a root (same sign, `NaN`), returns the end point with the
/// smaller `|g|`.
///
/// The dense output of the last step must be prepared ([`Dop853::prepare_dense`]);
/// otherwise `interpolate` panics. Does not allocate.
pub fn locate_root<S: OdeState, G: FnMut(f64, &S) -> f64>(
    solver: &Dop853<S>,
    mut g: G,
    t_a: f64,
    g_a: f64,
    t_b: f64,
    g_b: f64,
) -> (f64, S) {
    if g_a == 0.0 {
        return (t_a, solver.interpolate(t_a));
    }
    if g_b == 0.0 {
        return (t_b, solver.interpolate(t_b));
    }
    let opposite = (g_a < 0.0 && g_b > 0.0) || (g_a > 0.0 && g_b < 0.0);
    if !opposite {
        let t = if g_a.abs() < g_b.abs() { t_a } else { t_b };
        return (t, solver.interpolate(t));
    }
    let mut phi = |t: f64| g(t, &solver.interpolate(t));
    let side_b = g_b > 0.0;

    // Brent's zeroin. b = best estimate, [b, c] = bracket, a = previous b.
    let (mut a, mut fa) = (t_a, g_a);
    let (mut b, mut fb) = (t_b, g_b);
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_BRENT_ITER {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs().max(1.0);
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(xm) };
        fb = phi(b);
    }
    let t = if fb == 0.0 || (fb > 0.0) == side_b {
        b
    } else {
        c
    };
    (t, solver.interpolate(t))
}

#[derive(Debug, Clone, Copy, Default)]
struct EvState {
    /// Value at the end of the previous step (`t_prev`).
    g_prev: f64,
    /// Sign (+1/-1) of the last nonzero value seen, 0 if none yet.
    sign: f64,
}

/// Number of events handled without any heap allocation.
const STACK_EVENTS: usize = 16;

/// Integrates from `(t0, y0)` to `t_end` (either direction) with event detection.
///
/// # Crossing directions
///
/// [`Crossing`] is always understood with respect to **increasing time `t`**, whatever
/// the direction of integration (see its docs).
///
/// # Detection rule (zeros at step end points)
///
/// Every event function is evaluated at `t0` and at the end of every accepted step. For
/// each event the sign of the last **nonzero** value seen is remembered. An event fires
/// in a step when its value at the step end is nonzero and has the opposite sign of that
/// remembered sign. Consequences:
///
/// * An event whose value is exactly `0` at `t0` does not fire at `t0`, nor when `g`
///   leaves zero: the first nonzero value only sets the reference sign. Only a later
///   genuine sign change counts.
/// * If a step ends exactly on a zero of `g`, nothing happens until the next step ends:
///   if `g` then has the opposite sign the crossing is reported at the zero (the start of
///   that step, with the exact stored state); if it has the same sign it was a touch and
///   nothing fires. A zero exactly at `t_end` is not reported.
/// * `NaN` values at step ends neither fire nor change the reference sign.
/// * Two crossings of the same event within one step cancel and are not seen (as in
///   any detector that samples at step ends); limit `Options::h_max` if this matters.
///
/// Located roots are returned on the far side of the crossing (`g` has its new sign, or
/// is zero, there), so that restarting from a located terminal event does not
/// immediately detect the same crossing again.
///
/// # Driver
///
/// * `on_step` is called once for every accepted step, after that step's events are
///   checked, with a [`StepView`] of the valid part of the step: it ends at the terminal
///   event that stops the integration, if one was located inside the step. The view
///   interpolates (preparing the dense output on first use).
/// * Every event is evaluated at `t0` and at every step end; detection follows the rule
///   above. For each detected crossing of a *terminal* event whose
///   direction matches [`EventFn::crossing`], the dense output is prepared (3 extra
///   evaluations of `f`, once per step) and the root located with [`locate_root`]; the
///   earliest one in the direction of integration stops the integration there
///   (`StopReason::Event`, ties go to the lower index).
/// * Non-terminal events are evaluated (their reference signs tracked) but otherwise
///   ignored for now: they are neither located nor reported.
///
/// Allocation-free for up to 16 events (beyond that, one small allocation per call).
pub fn integrate<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t0: f64,
    y0: S,
    t_end: f64,
    opts: &Options,
    events: &mut [&mut dyn EventFn<S>],
    on_step: &mut dyn FnMut(&mut StepView<'_, S, F>),
) -> Result<Outcome<S>, OdeError> {
    integrate_counted(sys, t0, y0, t_end, opts, events, on_step).map_err(|(e, _)| e)
}

/// [`integrate`], with the work counters of a failed integration beside its error (the
/// steps and evaluations spent before the integrator gave up).
pub fn integrate_counted<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t0: f64,
    y0: S,
    t_end: f64,
    opts: &Options,
    events: &mut [&mut dyn EventFn<S>],
    on_step: &mut dyn FnMut(&mut StepView<'_, S, F>),
) -> Result<Outcome<S>, (OdeError, Stats)> {
    let mut solver = Dop853::new(sys, t0, y0, t_end, opts).map_err(|e| (e, Stats::default()))?;
    let mut stack = [EvState::default(); STACK_EVENTS];
    let mut heap;
    let states: &mut [EvState] = if events.len() <= STACK_EVENTS {
        &mut stack[..events.len()]
    } else {
        heap = vec![EvState::default(); events.len()];
        &mut heap
    };
    for (ev, st) in events.iter_mut().zip(states.iter_mut()) {
        let g = ev.value(t0, &y0);
        *st = EvState {
            g_prev: g,
            sign: sign_of(g),
        };
    }
    let dir = solver.direction();
    loop {
        if solver.t() == solver.t_end() {
            return Ok(Outcome {
                t: solver.t(),
                y: *solver.y(),
                stop: StopReason::Reached,
                stats: solver.stats(),
            });
        }
        if let Err(e) = solver.step(sys) {
            return Err((e, solver.stats()));
        }
        let (t_a, t_b) = (solver.t_prev(), solver.t());
        let mut best: Option<(usize, f64, S)> = None;
        for (index, (ev, st)) in events.iter_mut().zip(states.iter_mut()).enumerate() {
            let g_b = ev.value(t_b, solver.y());
            let g_a = st.g_prev;
            st.g_prev = g_b;
            if g_b.is_nan() {
                continue;
            }
            let s_b = sign_of(g_b);
            if s_b == 0.0 {
                continue;
            }
            let s_ref = st.sign;
            st.sign = s_b;
            if s_ref == 0.0 || s_ref == s_b || !ev.terminal() {
                continue;
            }
            let rising = (s_b > 0.0) == (dir > 0.0);
            if !ev.crossing().matches(rising) {
                continue;
            }
            // A NaN at the previous step end: re-evaluate there to get a bracket.
            let g_a = if g_a.is_nan() {
                ev.value(t_a, solver.y_prev())
            } else {
                g_a
            };
            let (t_root, y_root) = if g_a == 0.0 {
                // The previous step ended exactly on the zero.
                (t_a, *solver.y_prev())
            } else {
                solver.prepare_dense(sys);
                locate_root(&solver, |t, y: &S| ev.value(t, y), t_a, g_a, t_b, g_b)
            };
            let earlier = match &best {
                None => true,
                Some((_, tb, _)) => (t_root - tb) * dir < 0.0,
            };
            if earlier {
                best = Some((index, t_root, y_root));
            }
        }
        let stop = best.as_ref().map(|(_, t, y)| (*t, *y));
        on_step(&mut StepView {
            solver: &mut solver,
            sys,
            stop,
        });
        if let Some((index, t, y)) = best {
            return Ok(Outcome {
                t,
                y,
                stop: StopReason::Event { index },
                stats: solver.stats(),
            });
        }
    }
}

/// What [`integrate`]'s `on_step` sees of one accepted step: the part of it up to a
/// terminal event located inside it (or the whole step), with dense output prepared on
/// first use (3 extra evaluations of `f`, once per step).
pub struct StepView<'a, S: OdeState, F> {
    solver: &'a mut Dop853<S>,
    sys: &'a mut F,
    stop: Option<(f64, S)>,
}

impl<S: OdeState, F: OdeSystem<S>> StepView<'_, S, F> {
    /// Start of the step.
    #[inline]
    pub fn t_prev(&self) -> f64 {
        self.solver.t_prev()
    }

    /// State at the start of the step.
    #[inline]
    pub fn y_prev(&self) -> &S {
        self.solver.y_prev()
    }

    /// End of the valid part of the step: the step's end, or the time of the terminal
    /// event that ends the integration inside it.
    #[inline]
    pub fn t(&self) -> f64 {
        self.stop.as_ref().map_or(self.solver.t(), |s| s.0)
    }

    /// State at [`t`](Self::t).
    #[inline]
    pub fn y(&self) -> &S {
        self.stop.as_ref().map_or(self.solver.y(), |s| &s.1)
    }

    /// Whether a terminal event ends the integration in this step.
    #[inline]
    pub fn is_last(&self) -> bool {
        self.stop.is_some() || self.solver.t() == self.solver.t_end()
    }

    /// The dense output at `t` inside the step (prepared on first use).
    pub fn interpolate(&mut self, t: f64) -> S {
        self.solver.prepare_dense(self.sys);
        self.solver.interpolate(t)
    }

    /// Root of `g(t, y(t))` bracketed by the step ends, as [`locate_root`].
    pub fn locate_root<G: FnMut(f64, &S) -> f64>(
        &mut self,
        g: G,
        t_a: f64,
        g_a: f64,
        t_b: f64,
        g_b: f64,
    ) -> (f64, S) {
        self.solver.prepare_dense(self.sys);
        locate_root(self.solver, g, t_a, g_a, t_b, g_b)
    }

    /// The underlying solver.
    #[inline]
    pub fn solver(&self) -> &Dop853<S> {
        self.solver
    }
}

#[inline]
fn sign_of(g: f64) -> f64 {
    if g > 0.0 {
        1.0
    } else if g < 0.0 {
        -1.0
    } else {
        0.0
    }
}
