//! `render --scenario cross --frames 2000`: simulate and render a scenario.

use anyhow::Context;
use clap::{Parser, Subcommand};
use mps_wheel::gpu::Gpu;
use mps_wheel::run::{run, RunOptions};
use mps_wheel::studies::bench::coupling::{
    coupling, to_markdown as to_markdown_coupling, CouplingOptions,
};
use mps_wheel::studies::bench::grid::Case;
use mps_wheel::studies::bench::power::{
    power, replot, to_markdown as to_markdown_power, PowerOptions,
};
use mps_wheel::studies::bench::scaling::{scaling, to_markdown as scaling_markdown, SPACINGS};
use mps_wheel::studies::bench::speed::{default_cases, speed, to_markdown, SpeedOptions};
use mps_wheel::studies::bench::{accuracy, AccuracyOptions};
use mps_wheel::studies::stability::limits::{find_limit, Bisection, Courant, LimitCase, RunCache};
use mps_wheel::studies::stability::long_run::{from_output, from_record, long_run};
use mps_wheel::studies::stability::{stability, StabilityOptions};
use mps_wheel::sweep::{merge, parse_shard, parse_vary, sweep, Grid, Shard, SweepOptions, Vary};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Explicit-MPS simulation of water turning a water wheel, rendered on the GPU as PNG frames
/// and a video.
#[derive(Parser, Debug)]
#[command(version, args_conflicts_with_subcommands = true)]
struct Cli {
    /// A shipped scenario's name (`render scenarios` lists them) or a path to a scenario
    /// file; a path wins over a name.
    #[arg(long, default_value = "cross")]
    scenario: String,
    /// Frames to render (default: the scenario's time.frames).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    frames: Option<u32>,
    /// Write one frame only, the one at simulated time T (s), e.g. for a figure at
    /// `--set render.width=3840 --set render.height=2160`; no video.
    #[arg(long, value_name = "T", conflicts_with_all = ["frames", "resume", "no_frames"])]
    still: Option<f64>,
    /// Output folder (default: out/NAME/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scenario value by its dotted TOML key, e.g. --set particles.spacing=0.015.
    /// Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    overrides: Vec<(String, String)>,
    /// Write the frames but do not assemble video.mp4.
    #[arg(long)]
    no_video: bool,
    /// Draw no frames (no PNGs, no video): only the logs, scenario.toml and checkpoints.
    #[arg(long)]
    no_frames: bool,
    /// Replace the frames of an earlier run in the output folder.
    #[arg(long)]
    force: bool,
    /// Continue an interrupted run (Ctrl-C, kill, power loss) in the output folder from its
    /// last checkpoint, with the scenario.toml it started with; the frames come out
    /// bit-identical to an uninterrupted run's.
    #[arg(long)]
    resume: bool,
    /// Also write the particles as VTK files (particles/*.vtu, particles.pvd) every K frames.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    export_every: Option<u32>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Benchmarks; each writes a CSV (and charts) and prints a Markdown table.
    #[command(subcommand)]
    Bench(Bench),
    /// A grid of ordinary runs, one resumable folder each (OUT/run_NNNN/), indexed in
    /// OUT/sweep.csv with each run's means after --settle and a chart (docs/SWEEPS.md).
    Sweep(SweepArgs),
    /// The shipped scenarios (compiled into the binary), one line each.
    Scenarios,
}

#[derive(clap::Args, Debug)]
struct SweepArgs {
    /// A shipped scenario's name or a path to a scenario file.
    #[arg(long, default_value = "cross")]
    scenario: String,
    /// An axis of the grid: a dotted scenario key and its values, e.g.
    /// --vary wheel.load_torque=0,0.25,0.5. Repeatable; the runs are every combination,
    /// the last axis changing fastest.
    #[arg(long = "vary", value_name = "KEY=V1,V2,...", value_parser = parse_vary)]
    varies: Vec<Vary>,
    /// Override a scenario value in every run, as for a render. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    overrides: Vec<(String, String)>,
    /// Frames per run (default: the scenario's time.frames).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..))]
    frames: Option<u32>,
    /// Frames left out of each run's means at its start (default: half the frames).
    #[arg(long)]
    settle: Option<u32>,
    /// The sweep's folder: a folder per run and sweep.csv.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    /// Run only the runs whose index is K mod N (a job array's task K of N); sweep.csv is
    /// then left to --merge.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Do not run: index the finished runs of the sweep in DIR in DIR/sweep.csv.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["shard", "varies"])]
    merge: Option<PathBuf>,
    /// Draw each run's frames (PNG); by default a run writes its logs and checkpoints only.
    #[arg(long)]
    draw_frames: bool,
    /// Run again the runs that failed (else they count as finished, as complete ones do).
    #[arg(long)]
    retry_failed: bool,
    /// Frames between each run's checkpoints.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    checkpoint_every: Option<u32>,
    /// Start every run from the checkpoint of the run in DIR (its scenario.toml with the
    /// run's --set and --vary on top), e.g. a wheel already running with full buckets;
    /// --frames and --settle count from there.
    #[arg(
        long,
        value_name = "DIR",
        conflicts_with = "scenario",
        requires = "frames"
    )]
    start_from: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Bench {
    /// Particle-steps per second of each scenario, the time per pass of a step, and the
    /// time of a drawn frame in each style.
    Speed {
        /// Cases: scenario names or paths, NAME@KEY=VALUE,KEY=VALUE for overrides
        /// (default: every shipped scenario and the dam break at ~30k fluid particles).
        #[arg(long = "case")]
        cases: Vec<String>,
        /// Frames per timed run.
        #[arg(long, default_value_t = 5)]
        frames: u32,
        /// Timed runs per case; the median is reported.
        #[arg(long, default_value_t = 3)]
        repeats: u32,
        /// Frames run before timing: pipelines compiled, the flow under way (a fed wheel
        /// fills up in about 100 frames).
        #[arg(long, default_value_t = 1)]
        warm_up: u32,
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
    },
    /// The wall time per fluid-particle-step of the dam break from about 10k to 300k fluid
    /// particles (scaling.csv, scaling.png; docs/PERFORMANCE.md).
    Scaling {
        /// Spacings (m), comma-separated (default: about 10k, 30k, 100k and 300k fluid).
        #[arg(long, value_delimiter = ',')]
        spacing: Vec<f64>,
        /// Frames per timed run.
        #[arg(long, default_value_t = 2)]
        frames: u32,
        /// Timed runs per size; the median is reported.
        #[arg(long, default_value_t = 3)]
        repeats: u32,
        #[arg(long, default_value = "out/scaling")]
        out: PathBuf,
    },
    /// Run time against error: the validation cases over a grid of settings (docs/ACCURACY.md).
    Accuracy {
        /// The full grid, for a GPU (default: the reduced grid, minutes on a CPU).
        #[arg(long)]
        full: bool,
        #[arg(long, default_value = "out/accuracy")]
        out: PathBuf,
        /// Only this case's runs (dam-break, hydrostatic or wheel; repeatable; default: all).
        #[arg(long = "case", value_name = "CASE", value_parser = parse_case)]
        cases: Vec<Case>,
    },
    /// Largest stable Courant numbers, long runs, hard cases and detection (docs/STABILITY.md).
    Stability {
        /// The full plan, for a GPU (default: the reduced plan, minutes on a CPU).
        #[arg(long)]
        full: bool,
        #[arg(long, default_value = "out/stability")]
        out: PathBuf,
    },
    /// omega(t) of the four wheel patterns under the seed's impulse model and under the
    /// pressure coupling (coupling.csv, coupling.png; docs/WHEEL.md).
    Coupling {
        #[arg(long, default_value_t = 180)]
        frames: u32,
        /// Spacing as a multiple of each scenario's own (1 for the shipped spacing).
        #[arg(long, default_value_t = 1.5)]
        coarsening: f64,
        #[arg(long, default_value = "out/coupling")]
        out: PathBuf,
    },
    /// The power curve of a fed wheel: the scenario under each constant load torque, with
    /// its steady omega, shaft power and efficiency against the tip-speed ratio
    /// (power.csv, power.png; docs/WHEEL.md).
    Power {
        /// A scenario with a wheel and an inflow (name or path).
        #[arg(long, default_value = "cross")]
        scenario: String,
        /// Load torques (N m), comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "0,0.25,0.5,0.75,1.0")]
        loads: Vec<f64>,
        /// Frames per load.
        #[arg(long, default_value_t = 180)]
        frames: u32,
        /// Frames left out of the averages at the start of each run.
        #[arg(long, default_value_t = 90)]
        settle: u32,
        /// Override a scenario value, as for a render. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
        overrides: Vec<(String, String)>,
        /// Do not run: recompute the tip-speed ratio and efficiency of an earlier sweep's
        /// power.csv for the scenario, and redraw the chart.
        #[arg(long, value_name = "CSV")]
        from: Option<PathBuf>,
        #[arg(long, default_value = "out/power")]
        out: PathBuf,
    },
    /// The largest stable acoustic and flow Courant numbers of scenarios at one resolution
    /// and sound speed, by the stability plan's bisection (docs/STABILITY.md).
    Limits {
        /// Scenario names or paths.
        #[arg(long = "scenario", required = true)]
        scenarios: Vec<String>,
        /// Spacing as a multiple of each scenario's own (1 for the shipped spacing).
        #[arg(long, default_value_t = 1.0)]
        coarsening: f64,
        #[arg(long, default_value_t = 12.0)]
        sound_speed: f64,
        /// Simulated seconds per trial (longer for a fed scene, whose water arrives over
        /// the run).
        #[arg(long, default_value_t = 0.3)]
        duration: f64,
    },
    /// One scenario at its default settings for many frames: max speed, density ratio,
    /// escaped particles and wheel energy per frame, as long-run-NAME.csv and .png.
    LongRun {
        /// A scenario name (scenarios/NAME.toml) or a path to a scenario file.
        #[arg(long)]
        scenario: String,
        #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u32).range(1..))]
        frames: u32,
        /// Make the record from this render output folder instead of running (its
        /// scenario.toml, stats.csv and wheel.csv), or, given an earlier record
        /// (long-run-NAME.csv), draw its chart again.
        #[arg(long, value_name = "DIR|CSV")]
        from: Option<PathBuf>,
        #[arg(long, default_value = "out/stability")]
        out: PathBuf,
    },
}

fn parse_case(text: &str) -> Result<Case, String> {
    Case::named(text).ok_or_else(|| {
        let names: Vec<&str> = Case::ALL.iter().map(|c| c.name()).collect();
        format!("no case `{text}`: {}", names.join(", "))
    })
}

fn parse_override(text: &str) -> Result<(String, String), String> {
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not KEY=VALUE, e.g. particles.spacing=0.015"))?;
    Ok((key.trim().to_string(), value.trim().to_string()))
}

fn limits_command(
    scenarios: &[String],
    coarsening: f64,
    sound_speed: f64,
    duration: f64,
) -> anyhow::Result<String> {
    let gpu = Gpu::new()?;
    let bisection = Bisection {
        duration,
        ..mps_wheel::studies::stability::Plan::reduced().bisection
    };
    let mut cache = RunCache::default();
    let mut table = String::from(
        "| scenario | l0 (m) | fluid | c (m/s) | number | default | stable to | unstable at | margin |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for scenario in scenarios {
        for courant in [Courant::Acoustic, Courant::Flow] {
            let case = LimitCase {
                scenario: scenario.clone(),
                coarsening,
                sound_speed,
                courant,
            };
            let limit = find_limit(&gpu, &case, &bisection, &mut cache)?;
            let row = format!(
                "| {scenario} | {} | {} | {sound_speed} | {} | {} | {:.3} | {} | {:.2} |\n",
                limit.spacing,
                limit.fluid,
                courant.name(),
                limit.default,
                limit.stable,
                limit.unstable.map_or("none".into(), |u| format!("{u:.3}")),
                limit.margin()
            );
            eprint!("{row}");
            table.push_str(&row);
        }
    }
    Ok(table)
}

fn long_run_command(
    scenario: &str,
    frames: u32,
    from: Option<&Path>,
    out: &Path,
) -> anyhow::Result<String> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    if let Some(folder) = from {
        let (samples, record) = if folder.is_file() {
            from_record(folder, scenario, out)?
        } else {
            from_output(folder, scenario, out)?
        };
        return Ok(format!(
            "{scenario}: {} frames from {}; {} and {}",
            samples.len(),
            folder.display(),
            record.csv.display(),
            record.chart.display()
        ));
    }
    let gpu = Gpu::new()?;
    let record = long_run(&gpu, scenario, 1.0, frames, out)?;
    Ok(format!(
        "{}: {} of {} frames, {}; {} and {}",
        record.scenario,
        record.samples.len(),
        frames,
        if record.outcome.trouble.is_none() {
            "healthy".to_string()
        } else {
            record.outcome.health()
        },
        record.csv.display(),
        record.chart.display()
    ))
}

/// `bench speed`: the median of `repeats` timed runs of each case, as a Markdown table.
fn speed_command(mut options: SpeedOptions) -> anyhow::Result<String> {
    if options.scenarios.is_empty() {
        options.scenarios = default_cases();
    }
    options.repeats = options.repeats.max(1);
    speed(&options).map(|records| to_markdown(&records))
}

/// `bench accuracy`: the run count and where the CSV and chart went.
fn accuracy_command(full: bool, out: PathBuf, cases: Vec<Case>) -> anyhow::Result<String> {
    let folder = out.clone();
    accuracy(&AccuracyOptions { full, out, cases }).map(|records| {
        format!(
            "{} runs; accuracy.csv and accuracy.png in {}",
            records.len(),
            folder.display()
        )
    })
}

/// `bench stability`: where the report went, and its problems.
fn stability_command(full: bool, out: PathBuf) -> anyhow::Result<String> {
    stability(&StabilityOptions { full, out }).map(|report| {
        let mut text = format!(
            "stability report ({:.0} s on {}): {}",
            report.seconds,
            report.device,
            report.summary.display()
        );
        for problem in report.problems() {
            text.push_str(&format!("\nproblem: {problem}"));
        }
        text
    })
}

/// `bench coupling`: omega(t) under both couplings, as a Markdown table.
fn coupling_command(frames: u32, coarsening: f64, out: PathBuf) -> anyhow::Result<String> {
    let folder = out.clone();
    coupling(&CouplingOptions {
        frames,
        coarsening,
        out,
    })
    .map(|all| {
        format!(
            "{}coupling.csv and coupling.png in {}",
            to_markdown_coupling(&all),
            folder.display()
        )
    })
}

/// `bench power`: a load sweep, or an earlier sweep's CSV replotted, as a Markdown table.
fn power_command(options: PowerOptions, from: Option<&Path>) -> anyhow::Result<String> {
    let folder = options.out.clone();
    match from {
        Some(csv) => replot(&options, csv),
        None => power(&options),
    }
    .map(|points| {
        format!(
            "{}power.csv and power.png in {}",
            to_markdown_power(&points),
            folder.display()
        )
    })
}

/// `render sweep`: the shard's runs, and the merged table of an unsharded sweep; or, with
/// `--merge`, only the table.
fn sweep_command(args: SweepArgs) -> anyhow::Result<String> {
    if let Some(dir) = &args.merge {
        return merge(dir, args.settle).map(|merged| merged.to_string());
    }
    let frames = match args.frames {
        Some(frames) => frames,
        None => {
            mps_wheel::scenario::load(&args.scenario, &args.overrides)?
                .0
                .time
                .frames
        }
    };
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let options = SweepOptions {
        scenario: args.scenario,
        sets: args.overrides,
        grid: Grid::new(args.varies)?,
        frames,
        settle: args.settle.unwrap_or(frames / 2),
        out: args.out,
        shard,
        draw_frames: args.draw_frames,
        retry_failed: args.retry_failed,
        checkpoint_every: args.checkpoint_every,
        start_from: args.start_from,
        quiet: false,
    };
    let swept = sweep(&options)?;
    let failed = swept
        .runs
        .iter()
        .filter(|(_, d)| d.outcome().failure.is_some())
        .count();
    Ok(match swept.merged {
        Some(merged) => merged.to_string(),
        None => format!(
            "shard {}/{}: {} of the sweep's {} runs in {} ({failed} failed); index the \
             finished runs with `render sweep --merge {}`",
            shard.index,
            shard.count,
            swept.runs.len(),
            options.grid.len(),
            options.out.display(),
            options.out.display()
        ),
    })
}

/// `render scenarios`: each shipped scenario's name and the first sentence of its comment.
fn scenarios_command() -> String {
    let width = mps_wheel::scenario::SHIPPED
        .iter()
        .map(|s| s.name.len())
        .max()
        .unwrap_or(0);
    mps_wheel::scenario::SHIPPED
        .iter()
        .map(|s| format!("{:width$}  {}", s.name, s.summary()))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Run a `bench` subcommand; its report for the terminal.
fn bench_command(bench: Bench) -> anyhow::Result<String> {
    match bench {
        Bench::Speed {
            cases,
            frames,
            repeats,
            warm_up,
            out,
        } => speed_command(SpeedOptions {
            scenarios: cases,
            frames,
            repeats,
            warm_up,
            drawn: true,
            out,
        }),
        Bench::Scaling {
            spacing,
            frames,
            repeats,
            out,
        } => {
            let spacings = if spacing.is_empty() {
                SPACINGS.to_vec()
            } else {
                spacing
            };
            let options = SpeedOptions {
                scenarios: Vec::new(),
                frames,
                repeats,
                warm_up: 1,
                drawn: false,
                out,
            };
            scaling(&spacings, &options).map(|sizes| scaling_markdown(&sizes))
        }
        Bench::Accuracy { full, out, cases } => accuracy_command(full, out, cases),
        Bench::Stability { full, out } => stability_command(full, out),
        Bench::LongRun {
            scenario,
            frames,
            from,
            out,
        } => long_run_command(&scenario, frames, from.as_deref(), &out),
        Bench::Limits {
            scenarios,
            coarsening,
            sound_speed,
            duration,
        } => limits_command(&scenarios, coarsening, sound_speed, duration),
        Bench::Coupling {
            frames,
            coarsening,
            out,
        } => coupling_command(frames, coarsening, out),
        Bench::Power {
            scenario,
            loads,
            frames,
            settle,
            overrides,
            from,
            out,
        } => power_command(
            PowerOptions {
                scenario,
                overrides,
                loads,
                frames,
                settle,
                out,
            },
            from.as_deref(),
        ),
    }
}

fn main() -> ExitCode {
    mps_wheel::gpu::spread_software_threads();
    let cli = Cli::parse();
    let options = RunOptions {
        scenario: cli.scenario,
        frames: cli.frames,
        still: cli.still,
        out: cli.out,
        overrides: cli.overrides,
        no_video: cli.no_video,
        no_frames: cli.no_frames,
        force: cli.force,
        export_every: cli.export_every,
        resume: cli.resume,
        checkpoint_every: None,
        quiet: false,
    };
    let outcome = match cli.command {
        None => run(&options).map(|summary| summary.to_string()),
        Some(Command::Bench(bench)) => bench_command(bench),
        Some(Command::Sweep(args)) => sweep_command(args),
        Some(Command::Scenarios) => Ok(scenarios_command()),
    };
    match outcome {
        Ok(text) => {
            println!("{text}");
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
