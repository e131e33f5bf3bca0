//! `render --scenario cross --frames 2000`: simulate and render a scenario.

use clap::{Parser, Subcommand};
use mps_wheel::run::{run, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Explicit-MPS simulation of water turning a water wheel, rendered on the GPU as PNG frames
/// and a video.
#[derive(Parser, Debug)]
#[command(version, args_conflicts_with_subcommands = true)]
struct Cli {
    /// A scenario name (scenarios/NAME.toml) or a path to a scenario file.
    #[arg(long, default_value = "cross")]
    scenario: String,
    /// Frames to render (default: the scenario's time.frames).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    frames: Option<u32>,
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
    /// Replace the frames of an earlier run in the output folder.
    #[arg(long)]
    force: bool,
    /// Also write the particles as VTK files (particles/*.vtu, particles.pvd) every K frames.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    export_every: Option<u32>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {}

fn parse_override(text: &str) -> Result<(String, String), String> {
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not KEY=VALUE, e.g. particles.spacing=0.015"))?;
    Ok((key.trim().to_string(), value.trim().to_string()))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let options = RunOptions {
        scenario: cli.scenario,
        frames: cli.frames,
        out: cli.out,
        overrides: cli.overrides,
        no_video: cli.no_video,
        force: cli.force,
        export_every: cli.export_every,
        quiet: false,
    };
    match cli.command {
        None => match run(&options) {
            Ok(summary) => {
                println!("{summary}");
                ExitCode::SUCCESS
            }
            Err(error) => {
                eprintln!("error: {error:#}");
                ExitCode::FAILURE
            }
        },
    }
}
