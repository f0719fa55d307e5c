//! The `shapemorph` command: morph two shapes, show their correspondence and their features,
//! print the default spec and list the stage types.

mod commands;
mod files;
mod style;

use std::process::ExitCode;

use clap::Parser;

use crate::commands::Cli;

/// A failure, with the exit code it gives: 2 for bad input, 1 for anything else.
#[derive(Debug)]
pub enum Failure {
    /// The input (a file, a spec, an argument) is at fault: exit code 2.
    BadInput(String),
    /// Anything else (a stage failed, a file could not be written): exit code 1.
    Other(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::BadInput(m)) => {
            eprintln!("shapemorph: error: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Other(m)) => {
            eprintln!("shapemorph: error: {m}");
            ExitCode::from(1)
        }
    }
}
