//! The `shapemorph` command: morph two shapes, show their correspondence and their features,
//! print the default spec and list the stage types.
//!
//! [`args`] is the command line, [`input`] reads the shapes and the spec, [`commands`] holds
//! one module a command, [`schema`] the JSON they print, [`files`] the file reading and
//! writing and [`style`] how `morph` paints its frames.

mod args;
mod commands;
mod files;
mod input;
mod schema;
mod style;

use std::process::ExitCode;

use clap::Parser;

use crate::args::Cli;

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
