//! `jointlab bench ...`: benchmarks that need no test harness.

pub mod accuracy;
pub mod peers;
mod timing;
mod turned;

#[derive(clap::Subcommand)]
pub enum Bench {
    /// Every method on the simulated thesis rigs, free wrist activity and the real recordings.
    Accuracy(accuracy::Args),
}

pub fn run(bench: &Bench) -> anyhow::Result<()> {
    match bench {
        Bench::Accuracy(args) => accuracy::run(args),
    }
}
