//! Model checks: costate equations against finite differences of the Hamiltonian, optimal
//! controls against a dense brute-force search of H, and the terminal limit of the controls.

mod common;

use common::{rel, Rng};
use dogfight_core::model::{Direction, Lift, Model, Standard, Vectogram, ZeroG};
use dogfight_core::{Aircraft, GameParams, Player};
use std::f64::consts::FRAC_PI_2;

fn params() -> GameParams {
    // Different aircraft, so that a mix-up of the players' constants shows.
    let evader = Aircraft {
        k_t: 11.0,
        k_d: 0.00025,
        k_0: 0.035,
        k_i: 0.25,
        cl_max: 0.9,
        force: None,
    };
    GameParams {
        evader,
        ..GameParams::default()
    }
}

fn standard_state(rng: &mut Rng) -> [f64; 6] {
    [
        rng.uniform(-2e4, 2e4),
        rng.uniform(-2e4, 2e4),
        rng.uniform(-2e4, 2e4),
        rng.uniform(300.0, 1500.0),
        rng.uniform(-1.4, 1.4),
        rng.uniform(-3.1, 3.1),
    ]
}

fn costate<const N: usize>(rng: &mut Rng) -> [f64; N] {
    let mut l = [0.0; N];
    for v in l.iter_mut() {
        *v = rng.uniform(-1.0, 1.0);
    }
    l
}

fn lift(rng: &mut Rng, cl_max: f64) -> Lift {
    Lift {
        cl: rng.uniform(-cl_max, cl_max),
        mu: rng.uniform(-FRAC_PI_2, FRAC_PI_2),
    }
}

/// -dH/dx_i by a 4th-order central difference with a relative step.
fn fd_costate<const N: usize, M: Model<N>>(
    m: &M,
    who: Player,
    x: &[f64; N],
    lam: &[f64; N],
    u: &M::Control,
) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let h = 1e-4 * x[i].abs().max(1.0);
        let at = |d: f64| {
            let mut xs = *x;
            xs[i] += d;
            m.hamiltonian(who, &xs, lam, u)
        };
        out[i] = -(-at(2.0 * h) + 8.0 * at(h) - 8.0 * at(-h) + at(-2.0 * h)) / (12.0 * h);
    }
    out
}

fn check_costates<const N: usize, M: Model<N>>(
    m: &M,
    rng: &mut Rng,
    state: impl Fn(&mut Rng) -> [f64; N],
    control: impl Fn(&mut Rng, Player) -> M::Control,
) {
    for _ in 0..200 {
        for who in Player::BOTH {
            let x = state(rng);
            let lam: [f64; N] = costate(rng);
            let u = control(rng, who);
            let exact = m.costate_rate(who, &x, &lam, &u);
            let fd = fd_costate(m, who, &x, &lam, &u);
            let scale = fd.iter().fold(1.0f64, |a, b| a.max(b.abs()));
            for i in 0..N {
                assert!(
                    (exact[i] - fd[i]).abs() <= 1e-8 * scale,
                    "{} {who} costate {i}: exact {} vs finite difference {} at x={x:?}",
                    M::NAME,
                    exact[i],
                    fd[i]
                );
            }
        }
    }
}

#[test]
fn standard_costates_are_minus_dh_dx() {
    let p = params();
    let m = Standard::new(&p);
    let mut rng = Rng::new(1);
    check_costates(&m, &mut rng, standard_state, |r, who| {
        lift(r, p.aircraft(who).cl_max)
    });
}

#[test]
fn zero_g_costates_are_minus_dh_dx() {
    let p = params();
    let m = ZeroG::new([p.pursuer, p.evader], [1200.0, 1100.0]);
    let mut rng = Rng::new(2);
    check_costates(
        &m,
        &mut rng,
        |r| {
            let s = standard_state(r);
            [s[0], s[1], s[2], s[4], s[5]]
        },
        |r, who| lift(r, p.aircraft(who).cl_max),
    );
}

#[test]
fn vectogram_costates_are_minus_dh_dx() {
    let m = Vectogram::new([250.0, 180.0]);
    let mut rng = Rng::new(3);
    check_costates(
        &m,
        &mut rng,
        |r| {
            let mut x = [0.0; 6];
            for v in x.iter_mut() {
                *v = r.uniform(-3000.0, 3000.0);
            }
            x
        },
        |r, _| {
            let v = [
                r.uniform(-1.0, 1.0),
                r.uniform(-1.0, 1.0),
                r.uniform(-1.0, 1.0),
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            Direction([v[0] / n, v[1] / n, v[2] / n])
        },
    );
}

/// The optimal control's H against a dense grid over (C_L, mu): never beaten, and within the
/// grid's resolution of its best value.
fn check_lift_brute_force<const N: usize, M: Model<N, Control = Lift>>(
    m: &M,
    rng: &mut Rng,
    cl_max: [f64; 2],
    state: impl Fn(&mut Rng) -> [f64; N],
    costate_gen: impl Fn(&mut Rng) -> [f64; N],
) {
    let (ncl, nmu) = (161, 181);
    for case in 0..150 {
        for who in Player::BOTH {
            let x = state(rng);
            let lam = costate_gen(rng);
            let cm = cl_max[who.index()];
            let u = m.optimal_control(who, &x, &lam).expect("defined control");
            assert!(u.cl.abs() <= cm * (1.0 + 1e-15), "|C_L| above C_Lmax");
            assert!(u.mu.abs() <= FRAC_PI_2 + 1e-15, "mu outside [-pi/2, pi/2]");
            let h_opt = m.hamiltonian(who, &x, &lam, &u);
            let s = who.sign(); // minimise s * H
            let mut best = f64::INFINITY;
            for i in 0..ncl {
                let cl = -cm + 2.0 * cm * i as f64 / (ncl - 1) as f64;
                for j in 0..nmu {
                    let mu = -FRAC_PI_2 + std::f64::consts::PI * j as f64 / (nmu - 1) as f64;
                    let h = s * m.hamiltonian(who, &x, &lam, &Lift { cl, mu });
                    best = best.min(h);
                }
            }
            let scale = h_opt.abs().max(1.0);
            assert!(
                s * h_opt <= best + 1e-12 * scale,
                "{} case {case} {who}: grid beats the optimal control: {} < {}",
                M::NAME,
                best,
                s * h_opt
            );
            // And the grid comes close to it (the optimum is admissible and found).
            assert!(
                best - s * h_opt <= 2e-3 * scale,
                "{} case {case} {who}: optimal H {} far below the grid's best {}",
                M::NAME,
                s * h_opt,
                best
            );
        }
    }
}

#[test]
fn standard_optimal_controls_beat_brute_force() {
    let p = params();
    let m = Standard::new(&p);
    let mut rng = Rng::new(4);
    // Costates of mixed magnitudes so that both interior and saturated C_L occur.
    check_lift_brute_force(
        &m,
        &mut rng,
        [p.pursuer.cl_max, p.evader.cl_max],
        standard_state,
        |r| {
            let mut l: [f64; 6] = costate(r);
            l[3] *= 10f64.powf(r.uniform(-5.0, -1.0));
            l
        },
    );
}

#[test]
fn standard_interior_and_saturated_lift_both_occur() {
    let p = params();
    let m = Standard::new(&p);
    let mut rng = Rng::new(5);
    let (mut interior, mut saturated) = (0, 0);
    for _ in 0..2000 {
        let x = standard_state(&mut rng);
        let mut l: [f64; 6] = costate(&mut rng);
        l[3] *= 10f64.powf(rng.uniform(-5.0, -1.0));
        let u = m.optimal_control(Player::Pursuer, &x, &l).unwrap();
        if (u.cl.abs() - p.pursuer.cl_max).abs() < 1e-12 {
            saturated += 1;
        } else {
            interior += 1;
            // Interior: dH/dC_L = 0 (Eq. 4-22).
            let d = 1e-6;
            let hp = m.hamiltonian(
                Player::Pursuer,
                &x,
                &l,
                &Lift {
                    cl: u.cl + d,
                    mu: u.mu,
                },
            );
            let hm = m.hamiltonian(
                Player::Pursuer,
                &x,
                &l,
                &Lift {
                    cl: u.cl - d,
                    mu: u.mu,
                },
            );
            let h0 = m.hamiltonian(Player::Pursuer, &x, &l, &u);
            assert!(((hp - hm) / (2.0 * d)).abs() <= 1e-6 * h0.abs().max(1.0));
        }
    }
    assert!(
        interior > 100 && saturated > 100,
        "{interior} interior, {saturated} saturated"
    );
}

#[test]
fn zero_g_optimal_controls_beat_brute_force_and_are_bang_bang() {
    let p = params();
    let m = ZeroG::new([p.pursuer, p.evader], [1200.0, 1100.0]);
    let mut rng = Rng::new(6);
    let state = |r: &mut Rng| {
        let s = standard_state(r);
        [s[0], s[1], s[2], s[4], s[5]]
    };
    check_lift_brute_force(
        &m,
        &mut rng,
        [p.pursuer.cl_max, p.evader.cl_max],
        state,
        costate,
    );
    // Bang-bang: |C_L| = C_Lmax off the singular arc; sign from the switching function
    // (Eqs 5-24, 5-25): C_LP = -C_Lmax sgn S_P, C_LE = +C_Lmax sgn S_E.
    for _ in 0..500 {
        let x = state(&mut rng);
        let l: [f64; 5] = costate(&mut rng);
        for who in Player::BOTH {
            let u = m.optimal_control(who, &x, &l).unwrap();
            let cm = p.aircraft(who).cl_max;
            assert_eq!(u.cl.abs(), cm);
            let sw = m.switching_function(&x, &l, u.mu);
            assert_eq!(u.cl, -who.sign() * cm * sw.signum());
        }
    }
    // Singular arc: lambda_gamma = lambda_chi = 0 gives C_L = 0 (Eq. 5-50).
    let x = state(&mut rng);
    let u = m
        .optimal_control(Player::Pursuer, &x, &[0.1, 0.2, 0.3, 0.0, 0.0])
        .unwrap();
    assert_eq!(u.cl, 0.0);
}

#[test]
fn vectogram_optimal_direction_beats_brute_force() {
    let m = Vectogram::new([250.0, 180.0]);
    let mut rng = Rng::new(7);
    // Fibonacci sphere.
    let n = 20_000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let dirs: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let th = golden * i as f64;
            [r * th.cos(), r * th.sin(), z]
        })
        .collect();
    for _ in 0..100 {
        let x: [f64; 6] = costate(&mut rng);
        let lam: [f64; 6] = costate(&mut rng);
        for who in Player::BOTH {
            let u = m.optimal_control(who, &x, &lam).unwrap();
            let norm = u.0.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-15);
            let s = who.sign();
            let h_opt = s * m.hamiltonian(who, &x, &lam, &u);
            let best = dirs
                .iter()
                .map(|d| s * m.hamiltonian(who, &x, &lam, &Direction(*d)))
                .fold(f64::INFINITY, f64::min);
            assert!(h_opt <= best + 1e-12 * h_opt.abs().max(1.0));
            assert!(best - h_opt <= 1e-3 * h_opt.abs().max(1.0));
        }
    }
}

/// At t_f the control costates vanish; the limit control must equal the control a tiny
/// backward time later (L'Hospital, Eqs 4-98..4-101).
#[test]
fn terminal_limit_matches_controls_just_before_capture() {
    let p = GameParams::default();
    let m = Standard::new(&p);
    let mut rng = Rng::new(8);
    for _ in 0..200 {
        let x = standard_state(&mut rng);
        let mut lam = [0.0; 6];
        for v in lam.iter_mut().take(3) {
            *v = rng.uniform(-1e-3, 1e-3);
        }
        for who in Player::BOTH {
            let u0 = m.optimal_control_limit(who, &x, &lam).unwrap();
            // One explicit Euler step of the costates backward by s.
            let s = 1e-7;
            let rate = m.costate_rate(who, &x, &lam, &u0);
            let mut ls = lam;
            for i in 3..6 {
                ls[i] = lam[i] - s * rate[i];
            }
            let us = m.optimal_control(who, &x, &ls).unwrap();
            assert!(
                rel(u0.cl, us.cl, 1e-3) < 1e-5,
                "{who}: C_L limit {} vs {} ",
                u0.cl,
                us.cl
            );
            assert!(
                (u0.mu - us.mu).abs() < 1e-5,
                "{who}: mu limit {} vs {}",
                u0.mu,
                us.mu
            );
        }
    }
}

#[test]
fn hamiltonian_parts_are_lambda_dot_f() {
    let p = params();
    let m = Standard::new(&p);
    let mut rng = Rng::new(9);
    let x = standard_state(&mut rng);
    let l: [f64; 6] = costate(&mut rng);
    let u = lift(&mut rng, 0.75);
    let f = m.dynamics(Player::Pursuer, &x, &u);
    let direct: f64 = f.iter().zip(&l).map(|(a, b)| a * b).sum();
    assert_eq!(direct, m.hamiltonian(Player::Pursuer, &x, &l, &u));
    // dV/dt from Eq. (3-17) by hand.
    let a = p.pursuer;
    let vdot = a.k_t - a.k_d * (a.k_0 + a.k_i * u.cl * u.cl) * x[3] * x[3] - p.g * x[4].sin();
    assert!((f[3] - vdot).abs() < 1e-12);
}

/// The fused right-hand side of the standard model agrees with the composition of its
/// parts, on both fixed branches and on the free law.
#[test]
fn standard_fused_minimax_rates_match_composition() {
    let p = params();
    let m = Standard::new(&p);
    let mut rng = Rng::new(10);
    for _ in 0..2000 {
        let x = standard_state(&mut rng);
        let mut l: [f64; 6] = costate(&mut rng);
        l[3] *= 10f64.powf(rng.uniform(-5.0, -1.0));
        for who in Player::BOTH {
            for branch in [None, Some(true), Some(false)] {
                let u = match branch {
                    None => m.optimal_control(who, &x, &l),
                    Some(s) => m.optimal_control_on_branch(who, &x, &l, s),
                }
                .unwrap();
                let (f, r) = m.minimax_rates(who, &x, &l, branch);
                let (f0, r0) = (m.dynamics(who, &x, &u), m.costate_rate(who, &x, &l, &u));
                for i in 0..6 {
                    assert!(rel(f[i], f0[i], 1.0) < 1e-12, "{who} {branch:?} f{i}");
                    assert!(rel(r[i], r0[i], 1e-6) < 1e-11, "{who} {branch:?} lambda{i}");
                }
            }
        }
    }
}

/// `dynamics_held` (the control prepared once for an interval) gives `dynamics`'s values bit
/// for bit, for every model, so that the engagements that use it are unchanged.
#[test]
fn held_dynamics_equal_the_dynamics_bit_for_bit() {
    fn check<const N: usize, M: Model<N>>(
        m: &M,
        rng: &mut Rng,
        state: impl Fn(&mut Rng) -> [f64; N],
        control: impl Fn(&mut Rng, Player) -> M::Control,
    ) {
        for _ in 0..500 {
            for who in Player::BOTH {
                let x = state(rng);
                let u = control(rng, who);
                let (a, b) = (
                    m.dynamics(who, &x, &u),
                    m.dynamics_held(who, &x, &m.hold(&u)),
                );
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{x:?} {u:?}");
            }
        }
    }
    let p = params();
    let mut rng = Rng::new(11);
    check(&Standard::new(&p), &mut rng, standard_state, |r, who| {
        lift(r, p.aircraft(who).cl_max)
    });
    let z = ZeroG::new([p.pursuer, p.evader], [1200.0, 1100.0]);
    check(
        &z,
        &mut rng,
        |r| {
            let s = standard_state(r);
            [s[0], s[1], s[2], s[4], s[5]]
        },
        |r, who| lift(r, p.aircraft(who).cl_max),
    );
    let v = Vectogram::new([250.0, 180.0]);
    check(&v, &mut rng, standard_state, |r, _| {
        let d = [
            r.uniform(-1.0, 1.0),
            r.uniform(-1.0, 1.0),
            r.uniform(-1.0, 1.0),
        ];
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        Direction(d.map(|c| c / n))
    });
}

/// Every model's state starts with the position: `relative_position` (no kinematics) is the
/// position part of `relative`, bit for bit.
#[test]
fn relative_position_is_the_position_part_of_relative() {
    use dogfight_core::model::{relative, relative_position};
    let p = params();
    let (s, z, v) = (
        Standard::new(&p),
        ZeroG::new([p.pursuer, p.evader], [1200.0, 1100.0]),
        Vectogram::new([250.0, 180.0]),
    );
    let mut rng = Rng::new(12);
    for _ in 0..200 {
        let (a, b) = (standard_state(&mut rng), standard_state(&mut rng));
        assert_eq!(relative(&s, &a, &b).0, relative_position(&a, &b));
        assert_eq!(relative(&v, &a, &b).0, relative_position(&a, &b));
        let cut = |x: [f64; 6]| [x[0], x[1], x[2], x[4], x[5]];
        let (a, b) = (cut(a), cut(b));
        assert_eq!(relative(&z, &a, &b).0, relative_position(&a, &b));
    }
}
