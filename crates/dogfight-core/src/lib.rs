//! dogfight-core: the numerics of the three-dimensional two-aircraft pursuit-evasion
//! differential game of Williamson-Noble, *Toward a differential game solution to a practical
//! two-aircraft pursuit-evasion problem in three-dimensional space* (AFIT GA/MC/71-5, 1971).
//!
//! No I/O lives here. Data flows one way: a [`Game`] (a model of both aircraft and the
//! capture radius R) and a terminal state or a start -> a typed problem (built with defaults
//! by [`Game::backward`], [`Game::engage`], [`Game::shoot`]) -> a solver -> a plain solution
//! that keeps the problem it solved ([`Solved`]). Rendering, files and the command line live
//! in `dogfight-io` and `dogfight-cli`.
//!
//! Units inside: feet, seconds, radians. [`prelude`] imports everything the examples below
//! use; `examples/` has one small program per job.
//!
//! # Backward: the minimax path from a terminal state (Ch. IV-VI)
//!
//! From Run 1's terminal parameters S1..S7 (Appendix C) the standard model is integrated 10 s
//! backward with the transversality costates (Eqs 4-57..4-69). Along a minimax path the
//! Hamiltonian H = 1 + H_P + H_E vanishes (Eq. 4-57) and each player's part is constant
//! (Appendix A):
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! let game = Game::standard(&GameParams::default())?;
//! let path = game.backward(TerminalParams::new(THESIS_RUNS[0])).solve()?;
//! assert_eq!(path.stop, Stop::Completed);
//! assert!((path.duration - 10.0).abs() < 1e-12);
//! for s in &path.samples {
//!     assert!(s.hamiltonian().abs() < 1e-8, "H = {} at t = {}", s.hamiltonian(), s.t);
//! }
//! assert!(path.invariants.pursuer_hamiltonian_drift < 1e-8);
//! // The start is 10 s before capture, outside the capture sphere.
//! let start = path.start_flights();
//! let gap = dogfight_core::geom::sub(&start.evader.pos, &start.pursuer.pos);
//! assert!(dogfight_core::geom::norm(&gap) > game.capture_radius());
//! # Ok::<(), Error>(())
//! ```
//!
//! # Engage: two feedback laws flown forward (Ch. VII)
//!
//! Ch. VII flies the pseudo-optimal law from the state reached 10 s backward; the thesis
//! prints "Run 4  Value = 10.1 secs" ([`study::chapter7::THESIS`]):
//!
//! ```
//! use dogfight_core::prelude::*;
//! use dogfight_core::study::chapter7::{AGREEMENT_TOL, THESIS};
//!
//! let game = Game::standard(&GameParams::default())?;
//! let path = game.backward(TerminalParams::new(THESIS_RUNS[3])).solve()?;
//! let law = Pseudo::new(Variant::Pseudo);
//! let run4 = game.engage_from(&path).simulate(&mut law.clone(), &mut law.clone())?;
//! assert_eq!(run4.outcome, Outcome::Captured);
//! let (ours, thesis) = (run4.capture_time.unwrap(), THESIS.value[3].unwrap());
//! assert!((ours - thesis).abs() <= AGREEMENT_TOL, "{ours} vs {thesis}");
//! // Capture is |r_E - r_P| = R, located inside an update interval.
//! assert!((run4.min_range - game.capture_radius()).abs() < 1e-6);
//! # Ok::<(), Error>(())
//! ```
//!
//! # Shoot: the open-loop minimax trajectory through a start (boundary-value problem)
//!
//! The inverse of the backward job: given the start, find S1..S7 and the duration T. From
//! Run 1's 10 s start the solver recovers Run 1's terminal parameters and T = 10 s, an
//! independent check of both solvers:
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! let game = Game::standard(&GameParams::default())?;
//! let s = THESIS_RUNS[0];
//! let path = game.backward(TerminalParams::new(s)).record(Record::Ends).solve()?;
//! let extremal = game.shoot_states(path.start_states()).solve()?;
//! assert!((extremal.duration - 10.0).abs() < 1e-6, "T = {}", extremal.duration);
//! for (got, want) in extremal.terminal.to_array().iter().zip(s) {
//!     assert!((got - want).abs() < 1e-6, "{got} vs {want}");
//! }
//! assert!(extremal.verification.expect("verified").passed);
//! assert_eq!(extremal.folds, Some(0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Sweep: many backward paths from a seeded design
//!
//! [`sweep::Design`] draws terminal parameters on the usable part of the capture sphere
//! (closing at t_f, Eq. 4-94), row i from its own seeded stream; [`sweep::backward_summary`]
//! integrates each:
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! let params = GameParams::default();
//! let (r, ranges) = (params.capture_radius, TerminalRanges::default());
//! let design = Design::Random { n: 6, seed: 5 };
//! let mut completed = 0;
//! for i in 0..design.len() {
//!     let Draw::Usable(t) = design.draw(&ranges, i, r) else { panic!("row {i}") };
//!     assert!(t.closing_speed() > 0.0); // on the usable part (Eq. 4-97)
//!     let row = backward_summary(|_| Standard::new(&params), Draw::Usable(t), r, 4.0,
//!                                &BackwardOptions::default());
//!     if row.stop == "completed" {
//!         completed += 1;
//!         assert!(row.invariants.unwrap().hamiltonian_max_abs < 1e-8); // H = 0 (Eq. 4-57)
//!     }
//! }
//! assert!(completed > 0);
//! // The same row again gives the same draw, bit for bit.
//! assert_eq!(design.draw(&ranges, 3, r), design.draw(&ranges, 3, r));
//! ```
//!
//! # Kind: capture or escape in the vectogram game (Ch. VI)
//!
//! A start reduced to range rho, radial speed v_r and transverse speed v_t is captured iff
//! the time-to-go quartic (6-95) has a valid positive root. Head on (v_t = 0) the quartic
//! factors and the Value solves rho + v_r tau = R + D tau^2 / 2 in closed form:
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! let (r, d) = (5000.0, 10.0); // R ft, D = F_P - F_E ft/s^2
//! let p = KindParams::new(r, d)?;
//! let head_on = Reduced::new(20_000.0, -1000.0, 0.0);
//! let c = classify(&p, &head_on);
//! // Entry: d/2 tau^2 - v_r tau + (R - rho) = 0. The faster pursuer then passes through and
//! // the range reopens (exit) until it catches up again (re-entry), both where
//! // v_r tau + rho < 0: d/2 tau^2 + v_r tau + (R + rho) = 0.
//! let root = |b: f64, c: f64, sign: f64| (-b + sign * (b * b - 2.0 * d * c).sqrt()) / d;
//! let want = [root(1000.0, -15_000.0, 1.0), root(-1000.0, 25_000.0, -1.0), root(-1000.0, 25_000.0, 1.0)];
//! assert_eq!(c.class, Class::Three);
//! for (got, want) in c.roots.as_slice().iter().filter(|t| **t > 0.0).zip(want) {
//!     assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
//! }
//! assert_eq!(c.value, c.roots.as_slice().iter().copied().find(|t| *t > 0.0)); // the entry
//! // A slower pursuer (D < 0) facing an opening range never captures.
//! let p = KindParams::new(r, -10.0)?;
//! assert_eq!(classify(&p, &Reduced::new(20_000.0, 300.0, 0.0)).class, Class::Escape);
//! # Ok::<(), Error>(())
//! ```

pub mod ad;
pub mod episode;
pub mod error;
pub mod flight;
pub mod game;
pub mod geom;
pub mod kind;
pub mod linalg;
pub mod model;
pub mod ode;
pub mod pair;
pub mod params;
pub mod player;
pub mod prelude;
pub mod problem;
pub mod quartic;
pub mod registry;
pub mod rng;
pub mod solve;
pub mod strategy;
pub mod study;
pub mod sweep;

pub use error::Error;
pub use game::{TerminalParams, TerminalState};
pub use model::{Control, Flight, Kinematics, Model};
pub use pair::Pair;
pub use params::{Aircraft, GameParams};
pub use player::Player;
pub use problem::{Game, Solved};
