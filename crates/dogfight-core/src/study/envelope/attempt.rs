//! The attempts at one cell: the cold solve by `solve`'s rule, the warm attempt from a
//! neighbour (Newton, then continuation in the target), the plays and the vectogram Value.

use super::{evidence_shoot, opponent_shoot, CellExtremal, CellMethod, EnvelopeProblem, Evidence};
#[cfg(doc)]
use super::{BOUNDARY_BRANCH_BUDGET, BOUNDARY_BUDGET};
use super::{WARM_BUDGET, WARM_ITERATIONS};
use crate::geom::wrap_angle;
use crate::model::{Model, Standard};
use crate::quartic::time_to_go;
use crate::registry;
use crate::solve::engage::{self, EngageOptions, EngageProblem};
use crate::solve::optimal::{ColdRetry, Optimal};
use crate::solve::shoot::continuation::{self, NaturalOptions};
use crate::solve::shoot::newton;
use crate::solve::shoot::search::TargetLine;
use crate::solve::shoot::termination::Meter;
use crate::solve::shoot::{saddle_index, Target, NX};
use crate::Player;

/// How the `optimal` law of a play is set up.
#[derive(Debug, Clone, Copy)]
pub(super) enum OptimalPlay<'a> {
    /// As the registry makes it ([`Optimal::new`]).
    Registry,
    /// For the evidence of play: re-solving with [`evidence_shoot`].
    Evidence,
    /// As the opponent of the losses and the verification's plays: the envelope's
    /// tolerances ([`opponent_shoot`]), the bounded retries of [`ColdRetry::default`] with
    /// [`evidence_shoot`], and the first update started from the cell's extremal.
    Opponent(Option<&'a CellExtremal>),
}

/// What a warm or cold attempt at one cell gave.
#[derive(Debug, Clone)]
pub(super) enum Attempt {
    Found(CellExtremal),
    Failed(String),
}

impl EnvelopeProblem {
    pub(super) fn target(&self, k: usize) -> Target {
        let s = self.states(k);
        Target::new(&s[0], &s[1])
    }

    pub(super) fn is_inside(&self, k: usize) -> bool {
        self.target(k).range() <= self.params.capture_radius
    }

    /// The cold solve at cell `k`, by the rule of [`Shooter::solve`], and the evaluations
    /// it spent: with the envelope's options, or for `method` [`CellMethod::Cold`] (the
    /// cells next to the front where continuation failed) within [`BOUNDARY_BUDGET`] and
    /// [`BOUNDARY_BRANCH_BUDGET`].
    pub(super) fn cold_at(&self, k: usize, method: CellMethod) -> (Attempt, usize) {
        let sh = match method {
            CellMethod::Cold => &self.boundary,
            _ => &self.cold,
        };
        match sh.search(&self.states(k), false) {
            Ok(found) => {
                let spent = found.search.evaluations;
                match saddle_index(&found.extremals) {
                    Some(i) => {
                        let e = &found.extremals[i];
                        let x = CellExtremal {
                            terminal: e.terminal.to_array(),
                            value: e.duration,
                            folds: e.folds.unwrap_or(0),
                            method,
                            wave: 0,
                            residual: e.residual,
                        };
                        (Attempt::Found(x), spent)
                    }
                    None => (
                        Attempt::Failed("only_extremals_with_folds".to_string()),
                        spent,
                    ),
                }
            }
            Err(e) => (
                Attempt::Failed(e.reason().to_string()),
                e.search().map_or(0, |s| s.evaluations),
            ),
        }
    }

    /// A warm attempt at cell `k` from a neighbour's extremal `from` (solved at cell `d`):
    /// Newton, then (unless `newton_only`) continuation in the target; the extremal where
    /// it is fold-free, and the evaluations spent (the fold count's included).
    pub(super) fn warm_at(
        &self,
        k: usize,
        d: usize,
        from: &CellExtremal,
        wave: usize,
        newton_only: bool,
    ) -> (Option<CellExtremal>, usize) {
        let mut meter = Meter::new(WARM_BUDGET, None);
        let found = self.warm_in(k, d, from, wave, newton_only, &mut meter);
        (
            found,
            meter.evaluations + usize::from(meter.evaluations > 0),
        )
    }

    fn warm_in(
        &self,
        k: usize,
        d: usize,
        from: &CellExtremal,
        wave: usize,
        newton_only: bool,
        meter: &mut Meter,
    ) -> Option<CellExtremal> {
        let target = self.target(k);
        let sh = &self.warm;
        let x0 = from.unknowns();
        let opts = sh.newton(WARM_ITERATIONS);
        let (s, method) = match newton::solve(&sh.at(&target), &x0, &opts, meter) {
            Ok(s) => (s, CellMethod::Warm),
            Err(_) if newton_only => return None,
            Err(_) => {
                let q0 = self.target(d).q;
                let mut dq = [0.0; NX];
                for k in 0..NX {
                    dq[k] = target.q[k] - q0[k];
                }
                dq[7] = wrap_angle(dq[7]);
                let family = TargetLine {
                    shooter: sh,
                    target,
                    q0,
                    dq,
                };
                let s =
                    continuation::natural(&family, &x0, &opts, &NaturalOptions::default(), meter)
                        .ok()?;
                (s, CellMethod::Continuation)
            }
        };
        let folds = self.cold.count_folds(&s.x)?;
        (folds == 0).then(|| CellExtremal {
            terminal: core::array::from_fn(|j| s.x[j]),
            value: s.x[7],
            folds,
            method,
            wave,
            residual: s.residual,
        })
    }

    /// The 8 neighbours of cell `k`, in a fixed order.
    pub(super) fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (nx, ny) = (self.x.n as isize, self.y.n as isize);
        let (i, j) = ((k % self.x.n) as isize, (k / self.x.n) as isize);
        const D: [(isize, isize); 8] = [
            (-1, 0),
            (1, 0),
            (0, -1),
            (0, 1),
            (-1, -1),
            (1, -1),
            (-1, 1),
            (1, 1),
        ];
        D.iter().filter_map(move |(di, dj)| {
            let (a, b) = (i + di, j + dj);
            (a >= 0 && a < nx && b >= 0 && b < ny).then_some((b * nx + a) as usize)
        })
    }

    /// The seed lattice of one axis: every `s`-th index from both ends.
    pub(super) fn lattice(n: usize, s: usize) -> Vec<usize> {
        let mut v: Vec<usize> = (0..n)
            .step_by(s)
            .chain((0..n).step_by(s).map(|i| n - 1 - i))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Plays `[pursuer, evader]` laws from cell `k` until capture or max_time, with the
    /// `optimal` law set up as `optimal` says.
    pub(super) fn play(&self, k: usize, laws: [&str; 2], optimal: OptimalPlay) -> Option<f64> {
        self.play_until(k, laws, optimal, self.max_time)
    }

    /// [`EnvelopeProblem::play`] until capture or `horizon` s.
    pub(super) fn play_until(
        &self,
        k: usize,
        laws: [&str; 2],
        optimal: OptimalPlay,
        horizon: f64,
    ) -> Option<f64> {
        let ep = self.engagement(k, horizon)?;
        let law = |name: &str, field: &str| -> Option<registry::Law<Standard, 6>> {
            match (name, optimal) {
                ("optimal", OptimalPlay::Evidence) => Some(Box::new(Optimal::with_options(
                    evidence_shoot(&self.options.shoot),
                ))),
                ("optimal", OptimalPlay::Opponent(seed)) => Some(Box::new(self.opponent(seed))),
                _ => registry::standard_law(name, field).ok(),
            }
        };
        let mut p = law(laws[0], "pursuer")?;
        let mut e = law(laws[1], "evader")?;
        engage::simulate(&ep, p.as_mut(), e.as_mut())
            .capture_time
            .filter(|t| *t <= horizon)
    }

    /// Plays `law` against the optimal opponent of [`OptimalPlay::Opponent`] from cell `k`
    /// (`law` pursuing with `as_pursuer`): the capture time within max_time and the share of
    /// the optimal side's updates that fell back.
    pub(super) fn play_optimal(
        &self,
        k: usize,
        law: &str,
        as_pursuer: bool,
        seed: Option<&CellExtremal>,
    ) -> (Option<f64>, f64) {
        let Some(ep) = self.engagement(k, self.max_time) else {
            return (None, 0.0);
        };
        let mut o = self.opponent(seed);
        let Ok(mut other) = registry::standard_law(law, "law") else {
            return (None, 0.0);
        };
        let sol = if as_pursuer {
            engage::simulate(&ep, other.as_mut(), &mut o)
        } else {
            engage::simulate(&ep, &mut o, other.as_mut())
        };
        let st = o.stats;
        let updates = st.chord + st.newton + st.fallback;
        let share = if updates == 0 {
            0.0
        } else {
            st.fallback as f64 / updates as f64
        };
        (sol.capture_time.filter(|t| *t <= self.max_time), share)
    }

    /// The engagement from cell `k` with the envelope's play options, until `horizon` s.
    fn engagement(&self, k: usize, horizon: f64) -> Option<EngageProblem<Standard, 6>> {
        let opts = EngageOptions {
            max_time: horizon,
            ..self.options.play
        };
        EngageProblem::from_states(
            self.model.clone(),
            self.states(k),
            self.params.capture_radius,
            opts,
        )
        .ok()
    }

    /// The optimal opponent of [`OptimalPlay::Opponent`].
    fn opponent(&self, seed: Option<&CellExtremal>) -> Optimal {
        let o = Optimal::with_options(opponent_shoot(&self.options.shoot)).with_retry(ColdRetry {
            options: Some(evidence_shoot(&self.options.shoot)),
            ..ColdRetry::default()
        });
        match seed {
            Some(e) => o.with_guess(e.unknowns()),
            None => o,
        }
    }

    /// The vectogram Value from cell `k` (Eq. 6-95 with F = k_D V^2 C_Lmax, Eq. 7-6).
    pub(super) fn vectogram_value(&self, k: usize) -> Option<f64> {
        let [xp, xe] = self.states(k);
        let kp = self.model.kinematics(Player::Pursuer, &xp);
        let ke = self.model.kinematics(Player::Evader, &xe);
        let r = crate::geom::sub(&ke.pos, &kp.pos);
        let v = crate::geom::sub(&ke.vel, &kp.vel);
        let d =
            self.model.max_force(Player::Pursuer, &xp) - self.model.max_force(Player::Evader, &xe);
        time_to_go(r, v, self.params.capture_radius, d).value
    }

    /// The evidence of play at cell `k`; `diagonal[l]` is the capture time of law `l` of
    /// [`EnvelopeOptions::laws`] on both sides (already played).
    pub(super) fn evidence(
        &self,
        k: usize,
        set: &[String],
        diagonal: &[Option<f64>],
    ) -> (Evidence, usize) {
        let mut plays = 0;
        let mut escapes = Vec::new();
        let mut capturing = None;
        // Evader laws, cheapest first: the pursuer's own (its play is the diagonal's, made
        // already), then the other comparison laws, then optimal.
        for p in set {
            let mut worst = 0.0f64;
            let mut escaped_by = None;
            let own = set.iter().filter(|e| *e == p);
            for e in own.chain(set.iter().filter(|e| *e != p)) {
                let t = match (p == e, self.options.laws.iter().position(|l| l == p)) {
                    (true, Some(l)) => diagonal[l],
                    _ => {
                        plays += 1;
                        self.play(k, [p, e], OptimalPlay::Evidence)
                    }
                };
                match t {
                    Some(t) => worst = worst.max(t),
                    None => {
                        escaped_by = Some(e.clone());
                        break;
                    }
                }
            }
            let captured = escaped_by.is_none();
            escapes.push((p.clone(), escaped_by));
            if captured {
                capturing = Some((p.clone(), worst));
                break;
            }
        }
        (Evidence { capturing, escapes }, plays)
    }
}
