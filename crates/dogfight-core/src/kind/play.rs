//! Verification by play: the vectogram game flown with held controls, integrated exactly.
//!
//! Between updates (every `dt`) each player's force direction is held, so each aircraft moves
//! with constant acceleration and the relative position is the quadratic
//! r(s) = r + v s + a s^2/2 (a = F_E m - F_P l). Capture within an interval is the first root
//! of |r(s)|^2 = R^2 (a quartic in s, solved by [`crate::quartic::real_roots`]) and the least
//! range the roots of d|r|^2/ds (a cubic): no integrator, no step-size error, and no escape
//! rule: "escaped" here means only "not captured before the horizon", with the least range
//! over the whole play reported. (The project's [`crate::solve::engage`] stops an
//! engagement as escaped by the very root criterion under test; this does not.)

use super::escape::EscapeLaw;
use super::{reduce, KindParams, Reduced};
use crate::geom::{dot, norm, scale, sub, unit_or};
use crate::model::{Direction, Vectogram};
use crate::quartic::real_roots;
use crate::rng;
use crate::strategy::{pure_pursuit::PurePursuitForce, vectogram::VectogramLaw};
use crate::strategy::{Decision, Observation, Strategy};
use crate::Player;

/// How to play.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOptions {
    /// Interval between control updates, s.
    pub dt: f64,
    /// Longest play, s.
    pub horizon: f64,
}

/// How a play ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayResult {
    /// When the range reached R (None: not before the horizon).
    pub capture_time: Option<f64>,
    /// Least range, ft (R when captured).
    pub min_range: f64,
    /// When.
    pub min_range_time: f64,
    /// Updates made.
    pub updates: usize,
}

/// Plays `pursuer` against `evader` from the states `[x_P, x_E]` (`[x, y, z, vx, vy, vz]`)
/// with the model's forces `[F_P, F_E]`. Each law's direction is normalised (a zero or
/// non-finite one is replaced by the line of sight).
pub fn play(
    model: &Vectogram,
    capture_radius: f64,
    start: [[f64; 6]; 2],
    pursuer: &mut dyn Strategy<Vectogram, 6>,
    evader: &mut dyn Strategy<Vectogram, 6>,
    opts: PlayOptions,
) -> PlayResult {
    let big_r2 = capture_radius * capture_radius;
    let mut y = start;
    let mut t = 0.0;
    let (r0, _) = rel(&y);
    let mut res = PlayResult {
        capture_time: None,
        min_range: norm(&r0),
        min_range_time: 0.0,
        updates: 0,
    };
    if dot(&r0, &r0) <= big_r2 {
        res.capture_time = Some(0.0);
        return res;
    }
    let n = (opts.horizon / opts.dt).ceil().max(1.0) as usize;
    for k in 0..n {
        let h = ((k + 1) as f64 * opts.dt).min(opts.horizon) - t;
        if h <= 0.0 {
            break;
        }
        let mut acc = [[0.0; 3]; 2];
        for who in Player::BOTH {
            let i = who.index();
            let obs = Observation {
                t,
                me: who,
                own: &y[i],
                opponent: &y[1 - i],
                model,
                capture_radius,
                kinematics: None,
            };
            let law: &mut dyn Strategy<Vectogram, 6> =
                if i == 0 { &mut *pursuer } else { &mut *evader };
            let u = unit_or(&law.decide(&obs).control.0, &los(&y, who));
            let f = model.force[i];
            acc[i] = scale(f, &u);
        }
        res.updates += 1;
        let (r, v) = rel(&y);
        let a = sub(&acc[1], &acc[0]);
        // |r + v s + a s^2/2|^2 - R^2, ascending in s.
        let (rr, rv, vv, ra, va, aa) = (
            dot(&r, &r),
            dot(&r, &v),
            dot(&v, &v),
            dot(&r, &a),
            dot(&v, &a),
            dot(&a, &a),
        );
        let q = [rr - big_r2, 2.0 * rv, vv + ra, va, 0.25 * aa];
        let hit = real_roots(q)
            .as_slice()
            .iter()
            .copied()
            .find(|&s| s > 0.0 && s <= h);
        // d(|r|^2/2)/ds = r(s).(v + a s): aa/2 s^3 + 3/2 va s^2 + (vv + ra) s + rv.
        let end = hit.unwrap_or(h);
        let dq = [rv, vv + ra, 1.5 * va, 0.5 * aa, 0.0];
        let mut cands = vec![end];
        cands.extend(
            real_roots(dq)
                .as_slice()
                .iter()
                .copied()
                .filter(|&s| s > 0.0 && s < end),
        );
        for s in cands {
            let p = [
                r[0] + v[0] * s + 0.5 * a[0] * s * s,
                r[1] + v[1] * s + 0.5 * a[1] * s * s,
                r[2] + v[2] * s + 0.5 * a[2] * s * s,
            ];
            let d = norm(&p);
            if d < res.min_range {
                res.min_range = d;
                res.min_range_time = t + s;
            }
        }
        if let Some(s) = hit {
            res.capture_time = Some(t + s);
            res.min_range = capture_radius;
            res.min_range_time = t + s;
            return res;
        }
        for (i, ai) in acc.iter().enumerate() {
            for j in 0..3 {
                y[i][j] += y[i][3 + j] * h + 0.5 * ai[j] * h * h;
                y[i][3 + j] += ai[j] * h;
            }
        }
        t += h;
    }
    res
}

/// r = r_E - r_P and v = v_E - v_P of the states `[x_P, x_E]`.
fn rel(y: &[[f64; 6]; 2]) -> ([f64; 3], [f64; 3]) {
    let part = |x: &[f64; 6], k: usize| [x[k], x[k + 1], x[k + 2]];
    (
        sub(&part(&y[1], 0), &part(&y[0], 0)),
        sub(&part(&y[1], 3), &part(&y[0], 3)),
    )
}

fn los(y: &[[f64; 6]; 2], _who: Player) -> [f64; 3] {
    let (r, _) = rel(y);
    unit_or(&r, &[1.0, 0.0, 0.0])
}

/// A fixed force direction (an adversary outside the project's list).
#[derive(Debug, Clone, Copy)]
pub struct Fixed(pub [f64; 3]);

impl Strategy<Vectogram, 6> for Fixed {
    fn name(&self) -> &'static str {
        "fixed"
    }
    fn decide(&mut self, _obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        Decision::plain(Direction(self.0))
    }
}

/// A pseudo-random direction at every update, uniform on the sphere: the ChaCha8 stream
/// `index` of `seed` ([`crate::rng`]), so a play is deterministic.
#[derive(Debug, Clone)]
pub struct Jitter(rng::Rng);

impl Jitter {
    /// The adversary drawing from stream `index` of `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        Jitter(rng::stream(seed, index))
    }
}

impl Strategy<Vectogram, 6> for Jitter {
    fn name(&self) -> &'static str {
        "random"
    }
    fn decide(&mut self, _obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        Decision::plain(Direction(rng::unit_vector(&mut self.0)))
    }
}

/// The strategies played against each other: the project's vectogram-model laws
/// (`vectogram`, `pure-pursuit`; `open-loop` replays one backward path and is not a law from
/// an arbitrary start), the documented [`EscapeLaw`], and two adversaries outside the
/// list: a fixed direction (the initial line of sight, or against it for the pursuer) and
/// a seeded random direction at every update.
pub fn roster(who: Player, start: &[[f64; 6]; 2]) -> Vec<Box<dyn Strategy<Vectogram, 6>>> {
    let (r, _) = rel(start);
    let u = unit_or(&r, &[1.0, 0.0, 0.0]);
    let fixed = match who {
        // the pursuer heads where the evader is; the evader flies sideways
        Player::Pursuer => u,
        Player::Evader => super::escape::perpendicular(&u),
    };
    vec![
        Box::new(VectogramLaw),
        Box::new(PurePursuitForce),
        Box::new(EscapeLaw),
        Box::new(Fixed(fixed)),
        Box::new(Jitter::new(0x1971, who.index() as u64)),
    ]
}

/// A full start `[x_P, x_E]` with the given reduced relative state: the canonical relative
/// state rotated by the unit quaternion `q` (w, x, y, z; normalised here), the pursuer at
/// the origin with velocity `v_p` (ft/s).
pub fn start_from(s: &Reduced, q: [f64; 4], v_p: [f64; 3]) -> [[f64; 6]; 2] {
    let (r, v) = s.canonical();
    let (r, v) = (rotate(q, &r), rotate(q, &v));
    [
        [0.0, 0.0, 0.0, v_p[0], v_p[1], v_p[2]],
        [
            r[0],
            r[1],
            r[2],
            v_p[0] + v[0],
            v_p[1] + v[1],
            v_p[2] + v[2],
        ],
    ]
}

/// Rotation of `a` by the unit quaternion `q` = (w, x, y, z) (normalised here).
pub fn rotate(q: [f64; 4], a: &[f64; 3]) -> [f64; 3] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (w, x, y, z) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    let m = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    [
        m[0][0] * a[0] + m[0][1] * a[1] + m[0][2] * a[2],
        m[1][0] * a[0] + m[1][1] * a[1] + m[1][2] * a[2],
        m[2][0] * a[0] + m[2][1] * a[1] + m[2][2] * a[2],
    ]
}

/// One verification: a start just inside or just outside the first-root surface, every
/// strategy of the other side against the side's designated law.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The start (reduced).
    pub start: Reduced,
    /// The double root of the surface point it was displaced from, s.
    pub tau_surface: f64,
    /// v_t displacement from the surface, ft/s (negative: inside, for D <= 0).
    pub dv_t: f64,
    /// Capture margin G of the start, ft ([`super::capture_margin`]).
    pub margin: f64,
    /// The Value by the algebra (None: escape).
    pub value: Option<f64>,
    /// (opponent strategy, result) for each opponent.
    pub plays: Vec<(&'static str, PlayResult)>,
}

impl Check {
    /// Inside: every play captured (and by the Value, within `slack` s). Outside: none.
    pub fn passed(&self, slack: f64) -> bool {
        match self.value {
            Some(v) => self
                .plays
                .iter()
                .all(|(_, p)| p.capture_time.is_some_and(|t| t <= v + slack)),
            None => self.plays.iter().all(|(_, p)| p.capture_time.is_none()),
        }
    }

    /// Inside: the largest capture time; outside: the least of the least ranges minus R.
    pub fn worst(&self, capture_radius: f64) -> f64 {
        match self.value {
            Some(_) => self
                .plays
                .iter()
                .filter_map(|(_, p)| p.capture_time)
                .fold(0.0, f64::max),
            None => self
                .plays
                .iter()
                .map(|(_, p)| p.min_range - capture_radius)
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// Plays from `start`: inside the capture region (a valid root), the pursuer's vectogram law
/// against every evader of [`roster`]; outside, the evader's [`EscapeLaw`] against
/// every pursuer of [`roster`]. Horizon: three times the Value plus 1 s, or (escape) twice
/// sqrt(2R/|D|) (beyond which R + D tau^2/2 < 0: the evader's surplus exceeds R) plus twice
/// the time the drift takes to cover the range, at least 30 s.
pub fn check(
    forces: [f64; 2],
    capture_radius: f64,
    start: &Reduced,
    tau_surface: f64,
    dv_t: f64,
    dt: f64,
) -> Check {
    let p = KindParams {
        capture_radius,
        d: forces[0] - forces[1],
    };
    let c = super::classify(&p, start);
    let model = Vectogram::new(forces);
    let q = [0.8, 0.3, -0.4, 0.5];
    let full = start_from(start, q, [900.0, -200.0, 150.0]);
    debug_assert!({
        let (r, v) = rel(&full);
        let s = reduce(r, v);
        (s.rho - start.rho).abs() <= 1e-9 * start.rho
    });
    let vmag = start.v_r.hypot(start.v_t).max(1.0);
    let horizon = match c.value {
        Some(v) => 3.0 * v + 1.0,
        None => {
            let ts = p.valid_horizon();
            let ts = if ts.is_finite() { ts } else { 0.0 };
            (2.0 * ts + 2.0 * start.rho / vmag).max(30.0)
        }
    };
    let opts = PlayOptions { dt, horizon };
    let mut plays = Vec::new();
    if c.value.is_some() {
        for mut e in roster(Player::Evader, &full) {
            let name = e.name();
            let res = play(
                &model,
                capture_radius,
                full,
                &mut VectogramLaw,
                e.as_mut(),
                opts,
            );
            plays.push((name, res));
        }
    } else {
        for mut pu in roster(Player::Pursuer, &full) {
            let name = pu.name();
            let res = play(
                &model,
                capture_radius,
                full,
                pu.as_mut(),
                &mut EscapeLaw,
                opts,
            );
            plays.push((name, res));
        }
    }
    Check {
        start: *start,
        tau_surface,
        dv_t,
        margin: super::capture_margin(&p, start),
        value: c.value,
        plays,
    }
}
