//! The reference problems and their answers. Every answer comes from outside the code under
//! test: the thesis (the terminal parameters of Appendix C's tables and the numbers Ch. VII
//! prints, taken from the crate's own transcriptions `THESIS_RUNS` and
//! `chapter7::THESIS` so that they are written once), a closed form, or the construction of
//! the problem itself (a start reached by integrating T seconds backward is T seconds from
//! capture).

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::ModelKind;
use dogfight_core::study::chapter7::THESIS;

/// A game ending at a known terminal state: the start reached `duration` s before capture.
#[derive(Debug, Clone, Copy)]
pub struct Terminal {
    /// A short name for messages.
    pub name: &'static str,
    /// Where the problem and its answers come from.
    pub source: &'static str,
    /// The model.
    pub model: ModelKind,
    /// S1..S7.
    pub s: [f64; 7],
    /// Backward time, s: by construction the time to capture from the start (the answer of
    /// the shooting round trip and, for the vectogram model, of the quartic and of play).
    pub duration: f64,
    /// The Value Ch. VII prints for the pseudo-optimal law flown forward from this start,
    /// where our flight is claimed to agree (Runs 1 and 4, to
    /// `chapter7::AGREEMENT_TOL`).
    pub pseudo_value: Option<f64>,
    /// |C_LE| at the start of the open-loop path as Ch. VII prints it (Run 2: 0.75, at
    /// C_Lmax).
    pub evader_cl_start: Option<f64>,
}

/// The thesis's four runs for each model (Appendix C: 10 s backward from S1..S7). The
/// vectogram model's paths of Runs 1 and 2 re-enter the capture sphere less than 10 s back
/// (Run 1 after about 5.8 s, tests/backward.rs), beyond which they are no solution, so those
/// two cases stop at 5 s; the harness checks by the closed form that every vectogram case
/// stays outside the sphere over its duration.
pub fn terminals() -> Vec<Terminal> {
    let mut out = Vec::new();
    for model in ModelKind::ALL {
        for (i, s) in THESIS_RUNS.iter().enumerate() {
            let standard = model == ModelKind::Standard;
            out.push(Terminal {
                name: ["run 1", "run 2", "run 3", "run 4"][i],
                source: "Appendix C, Figs 3-30: S1..S7; 10 s backward",
                model,
                s: *s,
                duration: if model == ModelKind::Vectogram && i < 2 {
                    5.0
                } else {
                    10.0
                },
                // Ch. VII: ours agrees on Runs 1 and 4 (the study documents Runs 2 and 3).
                pseudo_value: (standard && (i == 0 || i == 3))
                    .then_some(THESIS.value[i])
                    .flatten(),
                evader_cl_start: (standard && i == 1).then_some(THESIS.run2_evader_cl_open_loop),
            });
        }
    }
    out
}

/// A polynomial of degree 4 given by its roots.
#[derive(Debug, Clone)]
pub struct Quartic {
    /// A short name.
    pub name: &'static str,
    /// Leading coefficient.
    pub lead: f64,
    /// The real roots, ascending, with multiplicity.
    pub real: Vec<f64>,
    /// Complex pairs a +- b i as (a, b).
    pub complex: Vec<(f64, f64)>,
}

impl Quartic {
    /// Ascending coefficients c0..c4 of lead * prod (x - r) * prod ((x - a)^2 + b^2),
    /// expanded exactly for the small integers used here.
    pub fn coefficients(&self) -> [f64; 5] {
        let mut c = vec![self.lead];
        let mul = |c: &Vec<f64>, f: &[f64]| {
            let mut out = vec![0.0; c.len() + f.len() - 1];
            for (i, a) in c.iter().enumerate() {
                for (j, b) in f.iter().enumerate() {
                    out[i + j] += a * b;
                }
            }
            out
        };
        for r in &self.real {
            c = mul(&c, &[-r, 1.0]);
        }
        for (a, b) in &self.complex {
            c = mul(&c, &[a * a + b * b, -2.0 * a, 1.0]);
        }
        let mut out = [0.0; 5];
        out[..c.len()].copy_from_slice(&c);
        out
    }
}

/// Quartics with known roots: distinct, double, triple, quadruple, a complex pair, none
/// real.
pub fn quartics() -> Vec<Quartic> {
    let q = |name, lead, real: &[f64], complex: &[(f64, f64)]| Quartic {
        name,
        lead,
        real: real.to_vec(),
        complex: complex.to_vec(),
    };
    vec![
        q("distinct", 1.0, &[1.0, 2.0, 3.0, 4.0], &[]),
        q("signs", -2.0, &[-3.0, -1.0, 0.5, 8.0], &[]),
        q("double", 1.0, &[-1.0, 2.0, 2.0, 5.0], &[]),
        q("two doubles", 3.0, &[-4.0, -4.0, 1.0, 1.0], &[]),
        q("triple", 1.0, &[-2.0, 3.0, 3.0, 3.0], &[]),
        q("quadruple", 1.0, &[1.5, 1.5, 1.5, 1.5], &[]),
        q("pair and complex", 1.0, &[-1.0, 6.0], &[(1.0, 2.0)]),
        q("double and complex", 0.5, &[2.0, 2.0], &[(0.0, 1.0)]),
        q("no real root", 1.0, &[], &[(1.0, 1.0), (-2.0, 0.5)]),
    ]
}
