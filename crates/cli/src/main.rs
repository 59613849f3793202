//! `jointlab`: the native command line for researchers with many trials.
//! Each subcommand is a thin adapter from files to the pure crates.

use clap::Parser;

/// Wrist-angle tools for JointLab recordings (see `contracts.md` section 4).
#[derive(Parser)]
#[command(name = "jointlab", version, about)]
struct Cli {}

fn main() {
    let _ = Cli::parse();
}
