//! One harness over a catalogue of reference problems (cases.rs): each problem with a known
//! answer is run through every solver that applies to it, and each solver is held to the
//! answer:
//!
//! - backward integration: H = 0 along the path (Eq. 4-57), the requested duration reached,
//!   the vectogram closed form (Eqs 6-79..6-87), the thesis's C_LE at Run 2's start;
//! - shooting round trip: from the start of the backward path, the boundary-value solver
//!   recovers S1..S7 and T;
//! - the vectogram time-to-go quartic (6-95) and the game of kind: the Value is T;
//! - forward play: the vectogram closed-loop law captures at T; the pseudo-optimal law at the
//!   Values Ch. VII prints;
//! - the quartic solver on polynomials with known roots.

mod cases;

use cases::{quartics, terminals, Terminal};
use dogfight_core::geom::{norm, sub, wrap_angle};
use dogfight_core::kind::{classify, reduce, KindParams};
use dogfight_core::prelude::*;
use dogfight_core::quartic::{real_roots, time_to_go};
use dogfight_core::study::chapter7::AGREEMENT_TOL;

fn params() -> GameParams {
    GameParams::default()
}

/// The speeds at t_f, from which the zero-g model's speeds and the vectogram forces come.
fn speeds(c: &Terminal) -> Pair<f64> {
    Pair::new(c.s[0], c.s[4])
}

/// Runs `f` on the case's game, whatever its model.
macro_rules! on_game {
    ($c:expr, $g:ident => $body:expr) => {
        match $c.model {
            ModelKind::Standard => {
                let $g = Game::standard(&params()).unwrap();
                $body
            }
            ModelKind::ZeroG => {
                let $g = Game::zero_g(&params(), speeds($c)).unwrap();
                $body
            }
            ModelKind::Vectogram => {
                let $g = Game::vectogram(&params(), speeds($c)).unwrap();
                $body
            }
        }
    };
}

fn backward<const N: usize, M: Model<N>>(
    g: &Game<M>,
    c: &Terminal,
) -> Solved<BackwardProblem<M, N>, BackwardSolution<N>> {
    g.backward(TerminalParams::new(c.s))
        .duration(c.duration)
        .solve()
        .unwrap_or_else(|e| panic!("{} {}: {e}", c.model, c.name))
}

#[test]
fn backward_reaches_every_start_on_a_minimax_path() {
    for c in terminals() {
        let what = format!("{} {} ({})", c.model, c.name, c.source);
        on_game!(&c, g => {
            let path = backward(&g, &c);
            assert_eq!(path.stop, Stop::Completed, "{what}");
            assert!((path.duration - c.duration).abs() < 1e-12, "{what}");
            for s in &path.samples {
                assert!(s.hamiltonian().abs() < 1e-8, "{what}: H {} at {}", s.hamiltonian(), s.t);
            }
            let start = path.start_flights();
            assert!(norm(&sub(&start.evader.pos, &start.pursuer.pos)) > g.capture_radius(), "{what}");
        });
    }
}

#[test]
fn vectogram_paths_are_the_closed_form() {
    // Eqs 6-79..6-87: both players push along l = r(t_f)/R all the way.
    for c in terminals()
        .iter()
        .filter(|c| c.model == ModelKind::Vectogram)
    {
        let g = Game::vectogram(&params(), speeds(c)).unwrap();
        let path = backward(&g, c);
        let t = path.problem.terminal();
        let r = g.capture_radius();
        let l = t.relative_position().map(|x| x / r);
        for s in &path.samples {
            for who in Player::BOTH {
                let f = g.model().force[who.index()];
                let k = t.flight(who).kinematics();
                let x = s.state(who);
                for i in 0..3 {
                    let v = k.vel[i] + f * l[i] * s.t;
                    let p = k.pos[i] + k.vel[i] * s.t + 0.5 * f * l[i] * s.t * s.t;
                    assert!((x[3 + i] - v).abs() <= 1e-9 * 1e3, "{} {who} v{i}", c.name);
                    assert!((x[i] - p).abs() <= 1e-9 * r, "{} {who} x{i}", c.name);
                }
            }
        }
    }
}

#[test]
fn vectogram_cases_stay_outside_the_sphere_by_the_closed_form() {
    // Range at backward time s of the closed form (Eqs 6-90..6-93): r(t_f - s) =
    // r_f (1 - D s^2 / 2R) - v_f s. Sampled every 1 ms: the case is well posed.
    for c in terminals()
        .iter()
        .filter(|c| c.model == ModelKind::Vectogram)
    {
        let g = Game::vectogram(&params(), speeds(c)).unwrap();
        let t = TerminalParams::new(c.s).terminal_state(g.capture_radius());
        let (r, v) = (t.relative_position(), t.relative_velocity());
        let d = g.model().force[0] - g.model().force[1];
        let big_r = g.capture_radius();
        for k in 1..=(c.duration * 1000.0) as usize {
            let s = k as f64 * 1e-3;
            let a = 1.0 - d * s * s / (2.0 * big_r);
            let q: [f64; 3] = core::array::from_fn(|i| r[i] * a - v[i] * s);
            assert!(norm(&q) > big_r, "{} re-enters at {s} s", c.name);
        }
    }
}

#[test]
fn run_2_open_loop_evader_starts_at_the_thesis_lift() {
    for c in terminals().iter().filter(|c| c.evader_cl_start.is_some()) {
        let g = Game::standard(&params()).unwrap();
        let path = backward(&g, c);
        let Control::Lift { cl, .. } = path.start.control(Player::Evader) else {
            panic!("standard model controls are lifts")
        };
        // Ch. VII prints 0.75 (two figures): ours within half a unit of the last one.
        let want = c.evader_cl_start.unwrap();
        assert!(
            (cl.abs() - want).abs() <= 0.005,
            "{}: C_LE {cl} vs {want}",
            c.name
        );
    }
}

#[test]
fn shooting_recovers_the_terminal_state_from_the_start() {
    for c in terminals()
        .iter()
        .filter(|c| c.model == ModelKind::Standard)
    {
        let g = Game::standard(&params()).unwrap();
        let path = backward(&g, c);
        let answer: [f64; 8] = core::array::from_fn(|k| if k < 7 { c.s[k] } else { c.duration });
        let problem = g.shoot_states(path.start_states()).build().unwrap();
        // Run 3's 10 s extremal lies past a fold of the field of extremals: through the same
        // start there is also a fold-free one, which the cold solve prefers (tests/shoot.rs).
        // Started near the answer the solver must return to it.
        let e = if problem.shooter().count_folds(&answer) == Some(0) {
            problem
                .solve()
                .unwrap_or_else(|e| panic!("{}: {e}", c.name))
                .into_solution()
        } else {
            let near = answer.map(|v| v * (1.0 + 1e-3));
            problem
                .shooter()
                .solve_from(&problem.start().into_array(), &near)
                .unwrap()
        };
        let got = e.unknowns();
        for k in 0..8 {
            let d = if k == 3 || k == 6 {
                wrap_angle(got[k] - answer[k])
            } else {
                got[k] - answer[k]
            };
            assert!(
                d.abs() <= 1e-6,
                "{} x{}: {} vs {}",
                c.name,
                k + 1,
                got[k],
                answer[k]
            );
        }
        assert!(e.verification.expect("verified").passed, "{}", c.name);
    }
}

/// The start of a vectogram case's path: its game, the states, r, v and D = F_P - F_E.
struct VectogramStart {
    game: Game<Vectogram>,
    states: Pair<[f64; 6]>,
    r: [f64; 3],
    v: [f64; 3],
    d: f64,
}

fn vectogram_start(c: &Terminal) -> VectogramStart {
    let game = Game::vectogram(&params(), speeds(c)).unwrap();
    let states = backward(&game, c).start_states();
    let (p, e) = (states.pursuer, states.evader);
    VectogramStart {
        r: core::array::from_fn(|i| e[i] - p[i]),
        v: core::array::from_fn(|i| e[3 + i] - p[3 + i]),
        d: game.model().force[0] - game.model().force[1],
        game,
        states,
    }
}

#[test]
fn vectogram_time_to_go_and_value_of_the_game_of_kind_are_the_duration() {
    for c in terminals()
        .iter()
        .filter(|c| c.model == ModelKind::Vectogram)
    {
        let VectogramStart {
            game: g, r, v, d, ..
        } = vectogram_start(c);
        let tau = time_to_go(r, v, g.capture_radius(), d)
            .value
            .expect("valid root");
        assert!(
            (tau - c.duration).abs() <= 1e-8 * c.duration,
            "{}: tau {tau}",
            c.name
        );
        let k = classify(
            &KindParams::new(g.capture_radius(), d).unwrap(),
            &reduce(r, v),
        );
        assert!(k.class.captured(), "{}", c.name);
        let value = k.value.unwrap();
        assert!(
            (value - c.duration).abs() <= 1e-8 * c.duration,
            "{}: Value {value}",
            c.name
        );
    }
}

#[test]
fn forward_play_captures_at_the_known_value() {
    for c in terminals() {
        match c.model {
            ModelKind::Vectogram => {
                // The closed-loop law (6-96..6-98) reproduces the open-loop path: capture at T.
                let VectogramStart {
                    game: g, states, ..
                } = vectogram_start(&c);
                let run = g
                    .engage_states(states)
                    .simulate(&mut VectogramLaw, &mut VectogramLaw)
                    .unwrap();
                let tc = run.capture_time.expect("captured");
                assert!(
                    (tc - c.duration).abs() <= 1e-6 * c.duration,
                    "{}: {tc}",
                    c.name
                );
            }
            ModelKind::Standard if c.pseudo_value.is_some() => {
                let g = Game::standard(&params()).unwrap();
                let path = backward(&g, &c);
                let law = Pseudo::new(Variant::Pseudo);
                let run = g
                    .engage_from(&path)
                    .simulate(&mut law.clone(), &mut law.clone())
                    .unwrap();
                let (tc, want) = (run.capture_time.expect("captured"), c.pseudo_value.unwrap());
                assert!(
                    (tc - want).abs() <= AGREEMENT_TOL,
                    "{}: {tc} vs thesis {want}",
                    c.name
                );
            }
            _ => {}
        }
    }
}

#[test]
fn quartic_solver_finds_the_known_roots() {
    for q in quartics() {
        let c = q.coefficients();
        let got = real_roots(c);
        assert_eq!(got.len(), q.real.len(), "{}: {:?}", q.name, got.as_slice());
        for (a, b) in got.as_slice().iter().zip(&q.real) {
            // A root of multiplicity m moves by ~eps^(1/m) under rounding of the coefficients.
            let m = q.real.iter().filter(|r| *r == b).count() as i32;
            let tol = 8.0 * f64::EPSILON.powf(1.0 / m as f64) * b.abs().max(1.0);
            assert!(
                (a - b).abs() <= tol,
                "{}: {a} vs {b} (multiplicity {m})",
                q.name
            );
        }
    }
}
