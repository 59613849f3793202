//! `jointlab`: the native command line for researchers with many trials
//! (`docs/cli.md`). Each subcommand is a thin adapter from files
//! to the pure crates; errors are one line on standard error, exit code 1.

mod angles;
mod bench;
mod calibrate;
mod history;
mod input;
mod inspect;
mod oom;
mod simulate;
mod summary;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[global_allocator]
static ALLOCATOR: oom::OneLineOnFailure = oom::OneLineOnFailure;

/// Wrist-angle tools for JointLab recordings.
#[derive(Parser)]
#[command(name = "jointlab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Wrist flexion and deviation from a recording: `time_s,flexion_deg,deviation_deg`.
    Angles(angles::Args),
    /// Per-sensor stream statistics: packets, loss, bursts, duplicates, rate, jitter.
    Inspect(inspect::Args),
    /// Simulated sensors on the thesis's rigs or a moving wrist: a recording and its truth.
    Simulate(simulate::Args),
    /// A guided calibration (table, zero, six-face) from a recording; prints the metadata line that applies it.
    Calibrate(calibrate::Args),
    /// Every recording under a folder, on all cores, into one summary CSV.
    Summary(summary::Args),
    /// Benchmarks (accuracy of every method against a ground truth).
    #[command(subcommand)]
    Bench(bench::Bench),
}

fn main() -> ExitCode {
    restore_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Angles(args) => angles::run(&args),
        Command::Inspect(args) => inspect::run(&args),
        Command::Bench(bench) => bench::run(&bench),
        Command::Simulate(args) => simulate::run(&args),
        Command::Summary(args) => summary::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // `{:#}` joins the context chain on one line: "file: line 3: ...".
            eprintln!("jointlab: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// Rust ignores SIGPIPE, so printing to a pipe whose reader has gone
/// (`jointlab summary D | head`) panics with a backtrace. The default
/// action ends the program quietly instead, as other command-line tools do.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists;
    // SIG_DFL is a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
