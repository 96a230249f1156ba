//! The search for extremals through one start: the stages in order, the record of why each
//! stopped, the classification of a failed search, and the saddle-point rule.

use serde::Serialize;

use super::branch::{Ray, HOMOTOPY};
use super::continuation::{self, AlongOptions, Family, NaturalOptions, Samples};
use super::guess::FlightPath;
use super::newton;
use super::problem::{wrap, AtTarget, Target, NX};
use super::termination::{Failed, Meter, Termination};
use super::{Extremal, Method, Shooter, SolveError};

/// Newton iterations from a guess (and after a homotopy or a branch ray).
pub(crate) const NEWTON_ITERATIONS: usize = 20;
/// Newton iterations from a warm start.
pub(crate) const WARM_ITERATIONS: usize = 12;
/// Newton iterations per step of the continuation in the target.
pub(crate) const TARGET_ITERATIONS: usize = 12;
/// The flights' continuation starts at the point this long before capture, s.
pub(crate) const ALONG_FIRST_OFFSET: f64 = 0.2;
/// The short paths of the last stage: T at most this, s (always near the sphere, so
/// feasible whenever the terminal state is).
pub(crate) const SHORT_DURATION: f64 = 1.0;

/// A stage of the search ([`Shooter::search`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "stage", rename_all = "snake_case")]
pub enum Stage {
    /// Newton from guess `guess`.
    Newton {
        /// Index of the guess.
        guess: usize,
    },
    /// Continuation along the pseudo-optimal flight that gave guess `guess`.
    Along {
        /// Index of the guess.
        guess: usize,
    },
    /// Continuation in the target from guess `guess` (one whose Newton failed from a
    /// feasible start).
    Target {
        /// Index of the guess.
        guess: usize,
    },
    /// Continuation in the target from guess `guess` with T at most 1 s.
    Short {
        /// Index of the guess.
        guess: usize,
    },
    /// The Newton homotopy from start `start` (the guesses, then their 1 s versions).
    Homotopy {
        /// Index of the start.
        start: usize,
    },
    /// Branch switching at the folds from extremal `from`, along ray `ray`.
    Branch {
        /// Index of the extremal in the list.
        from: usize,
        /// Index of the ray (direction and sign).
        ray: usize,
    },
}

/// Why one stage of the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StageReport {
    /// The stage.
    pub stage: Stage,
    /// Why it stopped.
    pub termination: Termination,
    /// Iterations it spent (of rays: of the whole branch switching from its extremal).
    pub iterations: usize,
    /// Evaluations it spent (likewise).
    pub evaluations: usize,
    /// The best residual of a failed stage (infinite when none was evaluated), or the
    /// converged one.
    pub residual: f64,
    /// Index of the extremal it added to the list, if any (not a repeat, verified).
    pub extremal: Option<usize>,
}

/// What a search did: each stage's report, in order, and the totals.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Search {
    /// The stages run.
    pub stages: Vec<StageReport>,
    /// Iterations spent (all allowances).
    pub iterations: usize,
    /// Evaluations spent.
    pub evaluations: usize,
    /// Whether the optional deadline fired (the stages after it did not run).
    pub deadline: bool,
}

/// Extremals found through one start, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The extremals, in the order found.
    pub extremals: Vec<Extremal>,
    /// The record of the search.
    pub search: Search,
}

/// The target moved along the line from the start of a guess's own path (or a solved
/// neighbour's start, in [`crate::study::envelope`]) (lambda = 0) to the given one (lambda = 1).
pub(crate) struct TargetLine<'a> {
    pub(crate) shooter: &'a Shooter,
    pub(crate) target: Target,
    pub(crate) q0: [f64; NX],
    pub(crate) dq: [f64; NX],
}

impl<'a> Family<NX> for TargetLine<'a> {
    type Problem = AtTarget<'a>;
    fn at(&self, lambda: f64) -> AtTarget<'a> {
        let mut t = self.target;
        for k in 0..NX {
            t.q[k] = self.q0[k] + lambda * self.dq[k];
        }
        self.shooter.at(&t)
    }
}

/// The states of a flight as targets; T grows one-for-one as the start moves back.
struct Flight<'a> {
    shooter: &'a Shooter,
    path: &'a FlightPath,
}

impl<'a> Samples<NX> for Flight<'a> {
    type Problem = AtTarget<'a>;
    fn points(&self) -> usize {
        self.path.len()
    }
    fn time(&self, j: usize) -> f64 {
        self.path[j].0
    }
    fn at(&self, j: usize) -> AtTarget<'a> {
        self.shooter
            .at(&Target::new(&self.path[j].1[0], &self.path[j].1[1]))
    }
    fn slope(&self) -> [f64; NX] {
        let mut s = [0.0; NX];
        s[7] = 1.0;
        s
    }
}

impl Shooter {
    /// Newton from `x0` towards `target` with `max_iterations`, as an extremal.
    pub(crate) fn newton_extremal(
        &self,
        target: &Target,
        x0: &[f64; NX],
        max_iterations: usize,
        meter: &mut Meter,
        method: Method,
    ) -> Result<Extremal, Failed> {
        let s = newton::solve(&self.at(target), x0, &self.newton(max_iterations), meter)?;
        Ok(self.extremal(s, method))
    }

    /// Continuation in the target from guess `g` ([`continuation::natural`]).
    fn continuation(
        &self,
        target: &Target,
        g: &[f64; NX],
        meter: &mut Meter,
    ) -> Result<Extremal, Failed> {
        meter.evaluations += 1;
        let ev = self
            .bvp()
            .eval(g, false, None)
            .map_err(|why| Failed::at_start(Termination::Infeasible { why }))?;
        let q0 = ev.q;
        let mut dq = [0.0; NX];
        for k in 0..NX {
            dq[k] = target.q[k] - q0[k];
        }
        dq[7] = wrap(dq[7]);
        let family = TargetLine {
            shooter: self,
            target: *target,
            q0,
            dq,
        };
        let s = continuation::natural(
            &family,
            g,
            &self.newton(TARGET_ITERATIONS),
            &NaturalOptions::default(),
            meter,
        )?;
        Ok(self.extremal(s, Method::Continuation))
    }

    /// Continuation along a flight `path` ((t, states) from the start to capture, with the
    /// unknowns `xc` of its capture state): the targets are the path's states from about
    /// [`ALONG_FIRST_OFFSET`] s before capture back to the start ([`continuation::along`]).
    fn continuation_along(
        &self,
        path: &FlightPath,
        xc: &[f64; NX],
        meter: &mut Meter,
    ) -> Result<Extremal, Failed> {
        let n = path.len();
        if n < 2 {
            return Err(Failed::at_start(Termination::Infeasible {
                why: super::Infeasible::Terminal,
            }));
        }
        let tc = path[n - 1].0;
        let j = path
            .iter()
            .rposition(|(t, _)| tc - t >= ALONG_FIRST_OFFSET)
            .unwrap_or(0);
        let mut x = *xc;
        x[7] = tc - path[j].0;
        let s = continuation::along(
            &Flight {
                shooter: self,
                path,
            },
            (j, x),
            &self.newton(NEWTON_ITERATIONS),
            &AlongOptions::default(),
            meter,
        )?;
        Ok(self.extremal(s, Method::Continuation))
    }

    /// The stages of the cold solve (module docs of [`super`]). Without `all`, stops at the
    /// first verified extremal without a fold.
    pub(crate) fn run_search(
        &self,
        target: &Target,
        meter: &mut Meter,
        all: bool,
    ) -> Result<Found, SolveError> {
        let g = self.guesses_and_path(target);
        let (guesses, ttg, paths) = (&g.guesses, g.time_to_go, &g.flights);
        let mut search = Search::default();
        let mut last: Option<Failed> = None;
        let mut last_verify: Option<SolveError> = None;
        let mut found: Vec<Extremal> = Vec::new();
        // The stages, in order: for each flight that captured, Newton from its capture
        // state and continuation along it; Newton from the vectogram guesses; continuation
        // in the target from each feasible guess and from the 1 s paths of all guesses
        // (always near the sphere, so feasible whenever the terminal state is).
        enum Plan {
            Newton(usize),
            Along(usize),
            Feasible(usize),
            Short(usize),
        }
        let mut plan = Vec::new();
        for (k, (g, _)) in paths.iter().enumerate() {
            plan.extend([Plan::Newton(*g), Plan::Along(k)]);
        }
        plan.extend((paths.len()..guesses.len()).map(Plan::Newton));
        plan.extend((0..guesses.len()).map(Plan::Feasible));
        plan.extend((0..guesses.len()).map(Plan::Short));
        let mut feasible = Vec::new();
        for step in &plan {
            if meter.exhausted().is_some() {
                break;
            }
            let (i0, e0) = (meter.iterations, meter.evaluations);
            let (stage, r) = match *step {
                Plan::Along(k) => {
                    let (g, p) = &paths[k];
                    let r = self.continuation_along(p, &guesses[*g], meter);
                    (Stage::Along { guess: *g }, r)
                }
                Plan::Newton(k) => {
                    let r = self.newton_extremal(
                        target,
                        &guesses[k],
                        NEWTON_ITERATIONS,
                        meter,
                        Method::Newton,
                    );
                    if let Err(f) = &r {
                        if f.feasible_start {
                            feasible.push(k);
                        }
                    }
                    (Stage::Newton { guess: k }, r)
                }
                Plan::Feasible(k) => match feasible.get(k) {
                    Some(&g) => (
                        Stage::Target { guess: g },
                        self.continuation(target, &guesses[g], meter),
                    ),
                    None => continue,
                },
                Plan::Short(k) => {
                    let mut short = guesses[k];
                    short[7] = short[7].min(SHORT_DURATION);
                    (
                        Stage::Short { guess: k },
                        self.continuation(target, &short, meter),
                    )
                }
            };
            let mut report = StageReport {
                stage,
                termination: Termination::Converged,
                iterations: meter.iterations - i0,
                evaluations: meter.evaluations - e0,
                residual: f64::INFINITY,
                extremal: None,
            };
            let mut stop = false;
            match r {
                Ok(e) => {
                    report.residual = e.residual;
                    if !found.iter().any(|f| same_extremal(f, &e)) {
                        match self.finish(e) {
                            Ok(e) => {
                                let regular = e.folds.is_none_or(|f| f == 0);
                                report.extremal = Some(found.len());
                                found.push(e);
                                stop = regular && !all;
                            }
                            Err(v) => last_verify = Some(v),
                        }
                    }
                }
                Err(f) => {
                    report.termination = f.termination;
                    report.residual = f.residual;
                    last = Some(f);
                }
            }
            search.stages.push(report);
            if stop {
                break;
            }
        }
        let (mut iterations, mut evaluations) = (meter.iterations, meter.evaluations);
        let mut deadline = meter.deadline_fired();
        if found.is_empty() && !deadline {
            // The Newton homotopy f(x) = lambda f(g) from each guess g (lambda from 1 to 0),
            // followed by pseudo-arclength continuation, so that it passes the folds where
            // the natural-parameter continuation in the target stops.
            let mut arcs = meter.allowance(self.options.branch_budget);
            let mut starts: Vec<[f64; NX]> = guesses.clone();
            starts.extend(guesses.iter().map(|g| {
                let mut g = *g;
                g[7] = g[7].min(SHORT_DURATION);
                g
            }));
            for (k, g) in starts.iter().enumerate() {
                if arcs.exhausted().is_some() {
                    break;
                }
                let (i0, e0) = (arcs.iterations, arcs.evaluations);
                let r = self.homotopy(target, g, &mut arcs);
                let mut report = StageReport {
                    stage: Stage::Homotopy { start: k },
                    termination: Termination::Converged,
                    iterations: arcs.iterations - i0,
                    evaluations: arcs.evaluations - e0,
                    residual: f64::INFINITY,
                    extremal: None,
                };
                let mut stop = false;
                match r {
                    Ok(e) => {
                        report.residual = e.residual;
                        match self.finish(e) {
                            Ok(e) => {
                                let regular = e.folds.is_none_or(|f| f == 0);
                                report.extremal = Some(found.len());
                                found.push(e);
                                stop = regular || !all;
                            }
                            Err(v) => last_verify = Some(v),
                        }
                    }
                    Err(t) => report.termination = t,
                }
                search.stages.push(report);
                if stop {
                    break;
                }
            }
            iterations += arcs.iterations;
            evaluations += arcs.evaluations;
            deadline |= arcs.deadline_fired();
        }
        if all && !deadline {
            // Branch switching: from every extremal found (new ones included), follow the
            // rays of the target that lead to the nearest folds ([`Shooter::branches`]),
            // with an iteration allowance of their own.
            let mut rays = meter.allowance(self.options.branch_budget);
            let mut k = 0;
            while k < found.len() && rays.exhausted().is_none() {
                let from = found[k].clone();
                let (i0, e0) = (rays.iterations, rays.evaluations);
                for (ray, (termination, e)) in self
                    .branches(target, &from, &mut rays)
                    .into_iter()
                    .enumerate()
                {
                    let mut report = StageReport {
                        stage: Stage::Branch { from: k, ray },
                        termination,
                        iterations: rays.iterations - i0,
                        evaluations: rays.evaluations - e0,
                        residual: e.as_ref().map_or(f64::INFINITY, |e| e.residual),
                        extremal: None,
                    };
                    if let Some(e) = e {
                        if !found.iter().any(|f| same_extremal(f, &e)) {
                            match self.finish(e) {
                                Ok(e) => {
                                    report.extremal = Some(found.len());
                                    found.push(e);
                                }
                                Err(v) => last_verify = Some(v),
                            }
                        }
                    }
                    search.stages.push(report);
                }
                k += 1;
            }
            iterations += rays.iterations;
            evaluations += rays.evaluations;
            deadline |= rays.deadline_fired();
        }
        search.iterations = iterations;
        search.evaluations = evaluations;
        search.deadline = deadline;
        let best = last.map(|f| f.residual).unwrap_or(f64::INFINITY);
        let iterations = meter.iterations;
        if deadline {
            return Err(SolveError::Deadline {
                iterations,
                residual: best,
                found,
                search,
            });
        }
        if !found.is_empty() {
            return Ok(Found {
                extremals: found,
                search,
            });
        }
        if let Some(v) = last_verify {
            return Err(v);
        }
        if ttg.is_none() {
            let (r, v, force_margin) = g.quartic;
            let range = crate::geom::norm(&r);
            return Err(SolveError::NoCapture {
                range,
                range_rate: crate::geom::dot(&r, &v) / range,
                force_margin,
                search,
            });
        }
        match last.map(|f| f.cause) {
            Some(Termination::Singular) => Err(SolveError::SingularJacobian {
                iterations,
                residual: best,
                search,
            }),
            Some(Termination::Infeasible {
                why: super::Infeasible::Singular,
            }) => Err(SolveError::SingularArc { search }),
            _ => Err(SolveError::NoConvergence {
                iterations,
                residual: best,
                search,
            }),
        }
    }

    /// The Newton homotopy from `g`: the curve f(x) = lambda f(g) from lambda = 1 to its
    /// crossing of lambda = 0 ([`HOMOTOPY`]), polished by Newton.
    fn homotopy(
        &self,
        target: &Target,
        g: &[f64; NX],
        meter: &mut Meter,
    ) -> Result<Extremal, Termination> {
        let problem = self.at(target);
        meter.evaluations += 1;
        let ev = self
            .bvp()
            .eval(g, false, None)
            .map_err(|why| Termination::Infeasible { why })?;
        let f0 = self.bvp().residual(&ev.q, target);
        let ray = Ray { problem, d: f0 };
        let x = ray.cross((g, 1.0), &HOMOTOPY, meter)?;
        self.newton_extremal(target, &x, NEWTON_ITERATIONS, meter, Method::Homotopy)
            .map_err(|f| f.termination)
    }
}

/// Whether two extremals are the same (S within 1e-6, T within 1e-6 s).
pub(crate) fn same_extremal(a: &Extremal, b: &Extremal) -> bool {
    same_unknowns(&a.unknowns(), &b.unknowns())
}

/// Whether two (S1..S7, T) agree within 1e-6 (S4, S7 modulo 2 pi).
pub(crate) fn same_unknowns(x: &[f64; NX], y: &[f64; NX]) -> bool {
    (0..NX).all(|k| {
        let d = if k == 3 || k == 6 {
            wrap(x[k] - y[k])
        } else {
            x[k] - y[k]
        };
        d.abs() <= 1e-6
    })
}

/// How the saddle point is chosen among extremals through one start, as printed in reports.
pub const SADDLE_RULE: &str = "Jacobi condition of the game: the saddle point is an \
    extremal whose field of extremals has no fold between capture and the start (the \
    determinant of the shooting Jacobian d(start)/d(S, t) keeps its sign), so that the \
    candidate Value is smooth along it, the local sufficient condition of Isaacs' verification; \
    an extremal past a fold is not embedded in a regular field (neighbouring extremals cross it \
    and other extremals pass through the same start) and is not taken. Among several fold-free \
    extremals the first found is taken (continuation from near-capture states along the \
    pseudo-optimal flight comes first), which these local conditions do not decide. Reported \
    beside: each player's conjugate points as a reply to the other's open-loop play (a player \
    with one can do better against an opponent who keeps to the open-loop controls; this does \
    not bear on feedback play, where the opponent answers).";

/// The index of the saddle point among `found` by [`SADDLE_RULE`]: the first verified
/// extremal without a fold, else `None`.
pub fn saddle_index(found: &[Extremal]) -> Option<usize> {
    found
        .iter()
        .position(|e| e.folds.is_none_or(|f| f == 0) && e.verification.is_none_or(|v| v.passed))
}
