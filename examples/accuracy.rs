//! Runs the accuracy benchmark until the `render bench accuracy` command calls it:
//! `cargo run --release --example accuracy -- [--full] [--out DIR]` (default `out/accuracy`).

use mps_wheel::bench::{accuracy, AccuracyOptions};
use std::path::PathBuf;

fn main() -> anyhow::Result<()> {
    let mut options = AccuracyOptions {
        full: false,
        out: PathBuf::from("out/accuracy"),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--full" => options.full = true,
            "--out" => {
                options.out = args
                    .next()
                    .ok_or(anyhow::anyhow!("--out needs a folder"))?
                    .into()
            }
            other => anyhow::bail!("unknown argument {other}: use [--full] [--out DIR]"),
        }
    }
    let records = accuracy(&options)?;
    for r in records.iter().filter(|r| r.pareto) {
        eprintln!(
            "Pareto: {} l0 = {:.5} {} error {:.4}",
            r.point.case.name(),
            r.point.spacing,
            r.point.variant.name,
            r.error.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
