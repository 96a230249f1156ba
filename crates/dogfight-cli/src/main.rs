//! `dogfight`: the command-line front end. Parse -> validate -> build the problem -> run ->
//! write. Errors are printed as one line naming the field and the reason, with exit code 2
//! for bad input and 1 for failures while running.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, ModelKind, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{self, BackwardProblem, BackwardSolution, Record};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::Flight;
use dogfight_core::{registry as strategy, strategy::open_loop::OpenLoop, strategy::Strategy};
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::acmi::Track;
use dogfight_io::initial::read_initial;
use dogfight_io::output;
use dogfight_io::scenario::{BackwardScenario, Scenario};

mod acmi_out;
mod capture_region;
mod figures;
mod plot_cmd;
mod reproduce;
mod solve_cmd;
mod sweep_cmd;

#[derive(Parser)]
#[command(
    name = "dogfight",
    version,
    about = "The three-dimensional two-aircraft pursuit-evasion differential game \
             (Williamson-Noble, AFIT 1971)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Open-loop minimax trajectory by backward integration from a terminal state.
    Backward(BackwardArgs),
    /// The thesis's Runs 1-4 (Appendix C): 10 s backward with every model.
    Runs(RunsArgs),
    /// Forward engagement of two feedback laws from an initial state.
    Simulate(SimulateArgs),
    /// The main job: Chapter VII reproduced, with the thesis's numbers beside ours.
    Reproduce(reproduce::ReproduceArgs),
    /// A figure in the style of the thesis's Appendix C (SVG or PNG) from a CSV of `backward
    /// --csv` or `simulate --csv`: the 3-D paths projected, ground tracks, extents, legend.
    Plot(plot_cmd::PlotArgs),
    /// The game of kind of the vectogram model: capture region over (rho, v_r, v_t), the
    /// barrier and jump surfaces of Eq. 6-95, pictures, and verification by play.
    CaptureRegion(capture_region::CaptureRegionArgs),
    /// The open-loop minimax trajectory (standard model) from an initial state of both
    /// aircraft: S1..S7 and T by shooting, verified, with failures classified.
    Solve(solve_cmd::SolveArgs),
    /// Many trajectories at once, one summary row each, resumable and shardable.
    #[command(subcommand)]
    Sweep(sweep_cmd::SweepCommand),
}

#[derive(clap::Args)]
struct SimulateArgs {
    /// The JSON of `dogfight backward --json` (its "start" is used), or a scenario TOML with
    /// [initial.pursuer] and [initial.evader].
    #[arg(long)]
    initial: PathBuf,
    /// The pursuer's law (pseudo, pseudo-bang, pseudo-energy, app-b, pure-pursuit, open-loop,
    /// vectogram).
    #[arg(long)]
    pursuer: Option<String>,
    /// The evader's law.
    #[arg(long)]
    evader: Option<String>,
    /// standard, zero-g or vectogram (default: the file's, else standard).
    #[arg(long)]
    model: Option<String>,
    /// Seconds between control updates.
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Longest engagement, s.
    #[arg(long, allow_hyphen_values = true)]
    max_time: Option<f64>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// Write one row per update as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    #[command(flatten)]
    acmi: acmi_out::AcmiArgs,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct BackwardArgs {
    /// standard, zero-g or vectogram.
    #[arg(long)]
    model: Option<String>,
    /// Terminal parameters S1,S2,S3,S4,S5,S6,S7 (ft/s and radians, Fig. 2 of the thesis).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',', num_args = 1)]
    terminal: Option<Vec<String>>,
    /// Seconds of backward integration.
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// Scenario TOML; the flags above override it.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Write the path as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Record the CSV every DT seconds (dense output) instead of at every integrator step.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    sample_dt: Option<f64>,
    /// Integrate on when the path passes inside the capture sphere (as the thesis's figures
    /// do) instead of stopping there; the entry time is reported either way.
    #[arg(long)]
    through_capture_sphere: bool,
    #[command(flatten)]
    acmi: acmi_out::AcmiArgs,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct RunsArgs {
    /// Directory for one CSV per run and model, and summary.json.
    #[arg(long)]
    out: Option<PathBuf>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long)]
    clmax: Option<f64>,
}

/// Bad input: exit code 2.
#[derive(Debug)]
struct Usage(String);

impl std::fmt::Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Usage {}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.to_string();
            let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            eprintln!("{first}");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Backward(a) => cmd_backward(a),
        Command::Runs(a) => cmd_runs(a),
        Command::Simulate(a) => cmd_simulate(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Plot(a) => plot_cmd::run(a),
        Command::CaptureRegion(a) => capture_region::run(a),
        Command::Solve(a) => solve_cmd::run(a),
        Command::Sweep(c) => sweep_cmd::run(c),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            if e.downcast_ref::<Usage>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

pub(crate) fn usage(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(Usage(e.to_string()))
}

fn cmd_backward(a: BackwardArgs) -> Result<()> {
    let (mut scenario, name) = match &a.scenario {
        Some(p) => (
            Scenario::from_file(p).map_err(usage)?,
            p.display().to_string(),
        ),
        None => (Scenario::default(), "command line".to_string()),
    };
    if let Some(m) = a.model {
        scenario.model = Some(m);
    }
    if let Some(t) = a.terminal {
        let mut s = Vec::with_capacity(t.len());
        for (i, v) in t.iter().enumerate() {
            s.push(v.trim().parse::<f64>().map_err(|_| {
                usage(format!(
                    "terminal.s{}: '{v}' is not a number (expected --terminal S1,...,S7)",
                    i + 1
                ))
            })?);
        }
        scenario.terminal = Some(s);
    }
    if let Some(d) = a.duration {
        scenario.duration = Some(d);
    }
    if let Some(c) = a.clmax {
        for s in [&mut scenario.pursuer, &mut scenario.evader] {
            s.get_or_insert_with(Default::default).cl_max = Some(c);
        }
    }
    let mut job = scenario.backward(&name).map_err(usage)?;
    if let Some(dt) = a.sample_dt {
        job.options.record = Record::Every(dt);
    }
    job.options.through_capture_sphere |= a.through_capture_sphere;
    a.acmi.options()?;
    let out = Outputs {
        csv: a.csv.as_deref(),
        acmi: &a.acmi,
        json: a.json,
    };
    match job.model {
        ModelKind::Standard => {
            let m = Standard::new(&job.params);
            run_backward(m, &job, &out)
        }
        ModelKind::ZeroG => {
            let t = job.terminal.terminal_state(job.params.capture_radius);
            run_backward(ZeroG::from_terminal(&job.params, &t), &job, &out)
        }
        ModelKind::Vectogram => {
            let t = job.terminal.terminal_state(job.params.capture_radius);
            run_backward(Vectogram::from_terminal(&job.params, &t), &job, &out)
        }
    }
}

struct Outputs<'a> {
    csv: Option<&'a Path>,
    acmi: &'a acmi_out::AcmiArgs,
    json: bool,
}

fn solve_job<const N: usize, M: Model<N>>(
    model: M,
    job: &BackwardScenario,
) -> Result<(BackwardProblem<M, N>, BackwardSolution<N>)> {
    let terminal = job.terminal.terminal_state(job.params.capture_radius);
    let problem = BackwardProblem::new(
        model,
        terminal,
        job.params.capture_radius,
        job.duration,
        job.options,
    )
    .map_err(usage)?;
    let sol = backward::solve(&problem);
    Ok((problem, sol))
}

fn run_backward<const N: usize, M: Model<N>>(
    model: M,
    job: &BackwardScenario,
    out: &Outputs<'_>,
) -> Result<()> {
    let (problem, sol) = solve_job(model, job)?;
    let model = problem.model();
    if let Some(path) = out.csv {
        write_csv(path, model, &sol)?;
    }
    let label = format!("{} backward", M::NAME);
    out.acmi.write(
        &[Track::from_backward(model, &label, &sol)],
        &format!("dogfight: minimax path, S = {:?}", job.terminal.to_array()),
    )?;
    if out.json {
        let v = output::backward_json(model, Some(&job.terminal), &sol);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_summary(M::NAME, &job.terminal, &sol);
    }
    Ok(())
}

fn write_csv<const N: usize, M: Model<N>>(
    path: &Path,
    model: &M,
    sol: &BackwardSolution<N>,
) -> Result<()> {
    let file = File::create(path).with_context(|| format!("--csv {}", path.display()))?;
    output::write_backward_csv(BufWriter::new(file), model, sol)
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn print_summary<const N: usize>(model: &str, t: &TerminalParams, sol: &BackwardSolution<N>) {
    println!(
        "{model:<10} S = {:?}: {} after {:.4} s backward; max|H| = {:.2e}, H_P drift {:.2e}, \
         H_E drift {:.2e} ({} steps)",
        t.to_array(),
        sol.stop,
        sol.duration,
        sol.invariants.hamiltonian_max_abs,
        sol.invariants.pursuer_hamiltonian_drift,
        sol.invariants.evader_hamiltonian_drift,
        sol.stats.n_accepted,
    );
}

fn cmd_runs(a: RunsArgs) -> Result<()> {
    let mut params = GameParams::default();
    if let Some(c) = a.clmax {
        params = params.with_cl_max(c);
    }
    params.validate().map_err(usage)?;
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    }
    let mut summary = Vec::new();
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let terminal = TerminalParams::new(*s);
        for kind in ModelKind::ALL {
            let job = BackwardScenario {
                model: kind,
                params,
                terminal,
                duration: 10.0,
                options: Default::default(),
            };
            let t = terminal.terminal_state(params.capture_radius);
            let csv = a
                .out
                .as_ref()
                .map(|d| d.join(format!("run{}_{}.csv", i + 1, kind.name())));
            let v = match kind {
                ModelKind::Standard => runs_one(Standard::new(&params), &job, csv.as_deref())?,
                ModelKind::ZeroG => {
                    runs_one(ZeroG::from_terminal(&params, &t), &job, csv.as_deref())?
                }
                ModelKind::Vectogram => {
                    runs_one(Vectogram::from_terminal(&params, &t), &job, csv.as_deref())?
                }
            };
            summary.push(serde_json::json!({ "run": i + 1, "result": v }));
        }
    }
    if let Some(dir) = &a.out {
        let path = dir.join("summary.json");
        let mut f = File::create(&path).with_context(|| path.display().to_string())?;
        writeln!(f, "{}", serde_json::to_string_pretty(&summary)?)?;
        eprintln!("wrote {} CSV files and {}", summary.len(), path.display());
    }
    Ok(())
}

fn runs_one<const N: usize, M: Model<N>>(
    model: M,
    job: &BackwardScenario,
    csv: Option<&Path>,
) -> Result<serde_json::Value> {
    let (problem, sol) = solve_job(model, job)?;
    if let Some(path) = csv {
        write_csv(path, problem.model(), &sol)?;
    }
    print_summary(M::NAME, &job.terminal, &sol);
    Ok(output::backward_json(
        problem.model(),
        Some(&job.terminal),
        &sol,
    ))
}

fn cmd_simulate(a: SimulateArgs) -> Result<()> {
    let init = read_initial(&a.initial).map_err(usage)?;
    let mut scenario = init.scenario.clone();
    if let Some(c) = a.clmax {
        for s in [&mut scenario.pursuer, &mut scenario.evader] {
            s.get_or_insert_with(Default::default).cl_max = Some(c);
        }
    }
    let params = scenario.game_params();
    params.validate().map_err(usage)?;
    let kind: ModelKind = match &a.model {
        Some(m) => m.parse().map_err(usage)?,
        None => init.model.unwrap_or(ModelKind::Standard),
    };
    let strat = scenario.strategy.clone().unwrap_or_default();
    let pursuer = a.pursuer.or(strat.pursuer).ok_or_else(|| {
        usage("pursuer: no strategy given (--pursuer NAME or [strategy] pursuer)")
    })?;
    let evader = a
        .evader
        .or(strat.evader)
        .ok_or_else(|| usage("evader: no strategy given (--evader NAME or [strategy] evader)"))?;
    strategy::check_fits(&pursuer, kind, "pursuer").map_err(usage)?;
    strategy::check_fits(&evader, kind, "evader").map_err(usage)?;
    let defaults = EngageOptions::default();
    let mut opts = EngageOptions {
        dt: a.dt.or(scenario.dt).unwrap_or(defaults.dt),
        max_time: a
            .max_time
            .or(scenario.max_time)
            .unwrap_or(defaults.max_time),
        limits: scenario.backward_options().limits,
        ..defaults
    };
    opts.ode.rtol = scenario.backward_options().ode.rtol;
    opts.ode.atol = scenario.backward_options().ode.atol;
    opts.validate().map_err(usage)?;
    a.acmi.options()?;
    let ctx = SimContext {
        flights: init.flights,
        params,
        terminal: init.terminal,
        duration: init.duration,
        opts,
        names: [pursuer, evader],
        csv: a.csv,
        acmi: a.acmi,
        json: a.json,
    };
    // The terminal speeds fix the zero-g speeds and the vectogram force when known.
    let speeds = match (&ctx.terminal, kind) {
        (Some(t), _) => {
            let ts = t.terminal_state(params.capture_radius);
            [ts.pursuer.speed, ts.evader.speed]
        }
        _ => [init.flights[0].speed, init.flights[1].speed],
    };
    match kind {
        ModelKind::Standard => simulate_with(Standard::new(&params), &ctx, strategy::standard_law),
        ModelKind::ZeroG => simulate_with(
            ZeroG::new([params.pursuer, params.evader], speeds),
            &ctx,
            strategy::zero_g_law,
        ),
        ModelKind::Vectogram => {
            let m = Vectogram::from_speeds(&params, speeds);
            simulate_with(m, &ctx, strategy::vectogram_law)
        }
    }
}

struct SimContext {
    flights: [Flight; 2],
    params: GameParams,
    terminal: Option<TerminalParams>,
    duration: Option<f64>,
    opts: EngageOptions,
    names: [String; 2],
    csv: Option<PathBuf>,
    acmi: acmi_out::AcmiArgs,
    json: bool,
}

type Law<M, const N: usize> = Box<dyn Strategy<M, N>>;

fn simulate_with<const N: usize, M: Model<N> + 'static>(
    model: M,
    ctx: &SimContext,
    law: fn(&str, &str) -> Result<Law<M, N>, dogfight_core::Error>,
) -> Result<()> {
    let r = ctx.params.capture_radius;
    let problem = EngageProblem::new(model.clone(), ctx.flights, r, ctx.opts).map_err(usage)?;
    let mut laws: Vec<Law<M, N>> = Vec::with_capacity(2);
    for (name, field) in ctx.names.iter().zip(["pursuer", "evader"]) {
        if name == "open-loop" {
            let (Some(t), Some(d)) = (ctx.terminal, ctx.duration) else {
                return Err(usage(format!(
                    "{field}: open-loop replays a backward solution: give --initial the JSON of \
                     `dogfight backward --json` (its terminal parameters and duration are used)"
                )));
            };
            let terminal = t.terminal_state(r);
            let opts = backward::BackwardOptions {
                record: Record::Every(0.01),
                through_capture_sphere: true,
                ..Default::default()
            };
            let bp = BackwardProblem::new(model.clone(), terminal, r, d, opts).map_err(usage)?;
            let sol = backward::solve(&bp);
            laws.push(Box::new(OpenLoop::new(model.clone(), &sol)));
        } else {
            laws.push(law(name, field).map_err(usage)?);
        }
    }
    let mut evader = laws.pop().expect("two laws");
    let mut pursuer = laws.pop().expect("two laws");
    let sol = engage::simulate(&problem, pursuer.as_mut(), evader.as_mut());
    if let Some(path) = &ctx.csv {
        let file = File::create(path).with_context(|| format!("--csv {}", path.display()))?;
        output::write_engage_csv(BufWriter::new(file), problem.model(), &sol)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let names = [ctx.names[0].as_str(), ctx.names[1].as_str()];
    let label = format!("{} vs {}", names[0], names[1]);
    ctx.acmi.write(
        &[Track::from_engage(problem.model(), &label, names, &sol)],
        &format!("dogfight: {label} ({} model)", M::NAME),
    )?;
    if ctx.json {
        let v = output::engage_json(&sol, M::NAME, &ctx.names[0], &ctx.names[1], ctx.opts.dt);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{} vs {} ({} model, dt {}): {} at {:.4} s; min range {:.1} ft at {:.4} s",
            ctx.names[0],
            ctx.names[1],
            M::NAME,
            ctx.opts.dt,
            sol.outcome.name(),
            sol.capture_time.unwrap_or(sol.end_time),
            sol.min_range,
            sol.min_range_time
        );
    }
    Ok(())
}
