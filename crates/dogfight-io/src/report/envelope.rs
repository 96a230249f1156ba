//! The report's engagement envelope (issue 16): one slice of starts at the speeds of the
//! thesis's Runs 1-3 (S1 = V_P and S5 = V_E of Run 1, the thesis aircraft), the evader
//! head-on, solved and verified by `dogfight_core::study::envelope`, rendered as a section
//! (classes, the verification, the Value's range, the vectogram difference and each law's
//! loss, every number from the solution) and the files under `envelope/`.

use dogfight_core::study::chapter7::Chapter7;
use dogfight_core::study::envelope::{
    verify, Axis, Class, EnvelopeOptions, EnvelopeProblem, EnvelopeSolution, EvaderStart,
    PursuerStart, Verification, LANDING_TOL, PLAY_TOL,
};
use dogfight_core::Error;

use super::markdown::{and_list, Picture, Section, Table};
use super::{png_of, File, ReportError};
use crate::envelope::{summary, write_csv, EnvelopeJob};
use crate::plot::envelope::{difference_field, figures, loss_field};

/// Starts along each axis (21 x 21 keeps `reproduce` quick).
pub const N: usize = 21;
/// Half the slice's side, ft.
pub const HALF_SIDE: f64 = 40000.0;
/// Longest engagement, s.
pub const MAX_TIME: f64 = 30.0;
/// Captured starts verified (with plays).
pub const VERIFY_SAMPLES: usize = 6;
/// Captured starts where each law plays the optimal opponent both ways.
pub const LOSS_SAMPLES: usize = 6;

/// The envelope of the report, solved and verified.
#[derive(Debug, Clone)]
pub struct EnvelopeStudy {
    /// The slice.
    pub problem: EnvelopeProblem,
    /// Its solution.
    pub solution: EnvelopeSolution,
    /// Its verification.
    pub verification: Verification,
}

/// The slice: the pursuer at Run 1's terminal speed S1, the evader at its S5 heading
/// straight at it (chi = pi), both level, the evader anywhere within [`HALF_SIDE`] ft,
/// [`N`] x [`N`] starts, max_time [`MAX_TIME`] s, the default comparison laws.
pub fn problem(ch7: &Chapter7) -> Result<EnvelopeProblem, Error> {
    let s = ch7
        .runs
        .first()
        .map(|r| r.terminal)
        .ok_or_else(|| Error::field("chapter7.runs", "no run"))?;
    let axis = Axis {
        min: -HALF_SIDE,
        max: HALF_SIDE,
        n: N,
    };
    let options = EnvelopeOptions {
        verify_samples: VERIFY_SAMPLES,
        loss_samples: LOSS_SAMPLES,
        ..EnvelopeOptions::default()
    };
    EnvelopeProblem::new(
        ch7.settings.params,
        PursuerStart {
            v: s[0],
            gamma: 0.0,
        },
        EvaderStart {
            v: s[4],
            gamma: 0.0,
            chi: core::f64::consts::PI,
            dz: 0.0,
        },
        axis,
        axis,
        MAX_TIME,
        options,
    )
}

impl EnvelopeStudy {
    /// Solves and verifies [`problem`] (on the current rayon pool).
    pub fn run(ch7: &Chapter7) -> Result<EnvelopeStudy, Error> {
        let problem = problem(ch7)?;
        let solution = problem.solve();
        let verification = verify(&problem, &solution, true);
        Ok(EnvelopeStudy {
            problem,
            solution,
            verification,
        })
    }

    fn job(&self) -> EnvelopeJob {
        EnvelopeJob {
            problem: self.problem.clone(),
            verify_plays: true,
            source: "dogfight reproduce".to_string(),
        }
    }
}

/// `v` to `digits` decimals, without a negative zero.
fn fixed(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn range(field: &[Option<f64>]) -> Option<(f64, f64, usize)> {
    let v: Vec<f64> = field.iter().flatten().copied().collect();
    if v.is_empty() {
        return None;
    }
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((lo, hi, v.len()))
}

fn mean(field: &[Option<f64>]) -> Option<f64> {
    let v: Vec<f64> = field.iter().flatten().copied().collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The section: the slice, the classes, the verification, the fields' ranges, the figures.
pub fn section(e: &EnvelopeStudy) -> Section {
    let (p, s, v) = (&e.problem, &e.solution, &e.verification);
    let mut sec = Section::new("Engagement envelope at the Runs' speeds (standard model)");
    sec.text(format!(
        "The Value of the standard model over a slice of starts (issue 16): the pursuer at the \
         origin heading +x at {} ft/s, the evader level at {} ft/s heading chi = {:.1} deg (the \
         speeds S1 and S5 of Runs 1-3), at every point of a {} x {} grid over x {}..{} ft and y \
         {}..{} ft; max_time {} s. At each start: the fold-free open-loop minimax extremal \
         through it, found by warm starts from solved neighbours or cold solves and chosen by \
         the rule `solve` uses, the comparison laws {} \
         flown by both sides, and the vectogram model's closed-form Value (Eq. 6-95 with \
         F = k_D V^2 C_Lmax at the start speeds, as the pseudo law takes it). Files: \
         `envelope/` (envelope.csv, summary.json, the figures).",
        p.pursuer().v,
        p.evader().v,
        p.evader().chi.to_degrees(),
        p.x().n,
        p.y().n,
        p.x().min,
        p.x().max,
        p.y().min,
        p.y().max,
        p.max_time(),
        and_list(&s.laws),
    ));
    let mut t = Table::new(["class", "starts", "share"]);
    for c in Class::ALL {
        t.row([
            c.name().replace('_', " "),
            s.count(c).to_string(),
            format!("{:.1} %", 100.0 * s.share(c)),
        ]);
    }
    sec.text(t.render());
    sec.text(format!(
        "`not captured` is evidence by play (no extremal, and no pursuer law of {} captures \
         within max_time against the evader's best of them), not a proof; `undetermined` is the \
         solver's own gap ({} starts). Work: {} cold solves, {} warm attempts in {} waves.",
        and_list(&s.evidence_laws),
        s.count(Class::Undetermined),
        s.work.cold_solves,
        s.work.warm_attempts,
        s.work.waves
    ));
    let n = v.checks.len();
    sec.text(format!(
        "Verification at {n} captured starts (seed {}): integrating the listed S1..S7 backward \
         for the Value lands on the start within {LANDING_TOL:e} relative at {} of {n} (largest \
         difference {:.1e}); a cold solve lists the same extremal at {} of {n}; \
         optimal-vs-optimal play captures at the Value within {PLAY_TOL} s at {} of {n}; the \
         pseudo pursuer never captures the optimal evader sooner at {} of {n}, and the optimal \
         pursuer captures the pseudo evader no later at {} of {n}.",
        v.seed,
        v.landed_within_tol,
        v.max_landing,
        v.cold_same,
        v.optimal_ok,
        v.pseudo_pursuer_ok,
        v.pseudo_evader_ok
    ));
    let values: Vec<Option<f64>> = s
        .cells
        .iter()
        .map(|c| (c.class == Class::Captured).then(|| c.value()).flatten())
        .collect();
    let mut lines = Vec::new();
    if let Some((lo, hi, k)) = range(&values) {
        lines.push(format!(
            "- **Value** at the {k} captured starts: {} to {} s.",
            fixed(lo, 2),
            fixed(hi, 2)
        ));
    }
    let d = difference_field(s);
    if let (Some((lo, hi, k)), Some(m)) = (range(&d), mean(&d)) {
        lines.push(format!(
            "- **Vectogram minus standard Value** at {k} captured starts: {} to {} s, mean {} \
             s: the pseudo law's premise (the vectogram solution standing in for the standard \
             one) holds where it is near zero.",
            fixed(lo, 2),
            fixed(hi, 2),
            fixed(m, 2)
        ));
    }
    for (l, name) in s.laws.iter().enumerate() {
        let f = loss_field(s, l);
        let captured = s.count(Class::Captured);
        let misses = s
            .cells
            .iter()
            .filter(|c| c.class == Class::Captured && c.laws[l].is_none())
            .count();
        match (range(&f), mean(&f)) {
            (Some((lo, hi, k)), Some(m)) => lines.push(format!(
                "- **{name} vs {name}** captures at {k} of the {captured} captured starts \
                 ({misses} not within max_time); its capture time minus the Value runs {} to \
                 {} s, mean {} s.",
                fixed(lo, 2),
                fixed(hi, 2),
                fixed(m, 2)
            )),
            _ => lines.push(format!(
                "- **{name} vs {name}** captures at none of the {captured} captured starts."
            )),
        }
    }
    for (l, name) in s.laws.iter().enumerate() {
        let of = |f: fn(&dogfight_core::study::envelope::LawLoss) -> Option<f64>| {
            s.law_losses(l).map(f).collect::<Vec<Option<f64>>>()
        };
        let (pl, el) = (of(|x| x.pursuer_loss), of(|x| x.evader_loss));
        if pl.is_empty() {
            continue;
        }
        let stat = |v: &[Option<f64>]| match (range(v), mean(v)) {
            (Some((lo, hi, k)), Some(m)) => format!(
                "{} to {} s (mean {} s) at the {k} that captured",
                fixed(lo, 2),
                fixed(hi, 2),
                fixed(m, 2)
            ),
            _ => "none captured".to_string(),
        };
        let fell = |side: fn(&dogfight_core::study::envelope::LawLoss) -> f64| {
            s.law_losses(l).filter(|x| side(x) > 0.0).count()
        };
        lines.push(format!(
            "- **{name} against the optimal opponent** at {} sampled captured starts: as \
             pursuer it loses t_P - Value = {}; as evader, Value - t_E = {}. The optimal \
             side fell back to the pseudo law (no extremal found from the state) in {} of \
             the plays as pursuer and {} as evader.",
            pl.len(),
            stat(&pl),
            stat(&el),
            fell(|x| x.pursuer_fallback),
            fell(|x| x.evader_fallback)
        ));
    }
    if !s.cells.iter().any(|c| c.losses.iter().any(Option::is_some)) {
        lines.push(format!(
            "- **Losses against the optimal opponent**: none sampled ({} requested, {} \
             captured starts).",
            p.options().loss_samples,
            s.count(Class::Captured)
        ));
    }
    if !lines.is_empty() {
        sec.text(lines.join("\n"));
    }
    sec.pictures(
        figures(p, s)
            .into_iter()
            .map(|f| Picture {
                id: format!("envelope-{}", f.stem),
                file: format!("envelope/{}.svg", f.stem),
                caption: f.caption.clone(),
                svg: f.svg(),
                inline: false,
            })
            .collect(),
    );
    sec
}

/// The files under `envelope/`: envelope.csv, summary.json (no timings: the same bytes from
/// run to run), the figures as SVG and, when `png`, PNG.
pub fn study_files(e: &EnvelopeStudy, png: bool) -> Result<Vec<File>, ReportError> {
    let mut out = Vec::new();
    let mut csv = Vec::new();
    write_csv(&mut csv, &e.solution)?;
    out.push(File::new("envelope/envelope.csv", csv));
    let doc = summary(&e.job(), &e.solution, &e.verification);
    let mut json = serde_json::to_vec_pretty(&doc)?;
    json.push(b'\n');
    out.push(File::new("envelope/summary.json", json));
    for f in figures(&e.problem, &e.solution) {
        let svg = f.svg();
        if png {
            if let Some(b) = png_of(&svg)? {
                out.push(File::new(format!("envelope/{}.png", f.stem), b));
            }
        }
        out.push(File::new(
            format!("envelope/{}.svg", f.stem),
            svg.into_bytes(),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::markdown::Document;

    fn small() -> EnvelopeStudy {
        let job = crate::envelope::job_from_toml(
            &include_str!("../../tests/data/envelope_small.toml")
                .replace("verify_samples = 0", "verify_samples = 2"),
            "small.toml",
        )
        .unwrap();
        let solution = job.problem.solve();
        let verification = verify(&job.problem, &solution, false);
        EnvelopeStudy {
            problem: job.problem,
            solution,
            verification,
        }
    }

    fn text(e: &EnvelopeStudy) -> String {
        Document {
            title: "t".into(),
            intro: String::new(),
            sections: vec![section(e)],
            provenance: vec![],
        }
        .to_markdown()
    }

    #[test]
    fn every_number_comes_from_the_solution() {
        let e = small();
        let md = text(&e);
        let s = &e.solution;
        let captured = s.count(Class::Captured);
        assert!(md.contains(&format!("| captured | {captured} | ")), "{md}");
        let values: Vec<f64> = s
            .cells
            .iter()
            .filter(|c| c.class == Class::Captured)
            .filter_map(|c| c.value())
            .collect();
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(md.contains(&format!("{hi:.2} s.")), "{md}");
        assert!(md.contains(&format!(
            "at {} of {}",
            e.verification.cold_same,
            e.verification.checks.len()
        )));
        // A perturbed value changes the text: a class, a Value, a law time, a check count.
        let mut f = e.clone();
        let k = f
            .solution
            .cells
            .iter()
            .position(|c| c.class == Class::Captured)
            .unwrap();
        f.solution.cells[k].class = Class::Undetermined;
        assert_ne!(text(&f), md);
        let mut f = e.clone();
        if let Some(x) = f.solution.cells[k].extremal.as_mut() {
            x.value += 0.5;
        }
        assert_ne!(text(&f), md);
        let mut f = e.clone();
        f.solution.cells[k].laws[0] = f.solution.cells[k].laws[0].map(|t| t + 3.0);
        assert_ne!(text(&f), md);
        let mut f = e.clone();
        let j = f
            .solution
            .cells
            .iter()
            .position(|c| c.losses.iter().any(Option::is_some))
            .expect("a sampled cell");
        let x = f.solution.cells[j].losses[0].as_mut().unwrap();
        x.pursuer_loss = Some(x.pursuer_loss.unwrap_or(0.0) + 1.0);
        assert_ne!(text(&f), md);
        let mut f = e.clone();
        f.verification.cold_same += 1;
        assert_ne!(text(&f), md);
        // The figures are in the section and among the files, with the CSV and summary.
        for stem in crate::plot::envelope::stems(&s.laws) {
            assert!(md.contains(&format!("envelope/{stem}.svg")), "{stem}");
        }
        let files = study_files(&e, false).unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.path.as_str()).collect();
        assert!(
            names.contains(&"envelope/envelope.csv") && names.contains(&"envelope/summary.json")
        );
        assert_eq!(names.len(), 2 + crate::plot::envelope::stems(&s.laws).len());
    }

    #[test]
    fn fixed_has_no_negative_zero() {
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(fixed(-0.01, 2), "-0.01");
        assert_eq!(fixed(1.23456, 2), "1.23");
    }
}
