//! One module a command; [`run`] dispatches a parsed command line to them.

mod features;
mod matching;
mod morph;
mod spec;
mod stages;

use shapemorph::Pose;
use shapemorph_svg::WriteOptions;

use crate::args::{Cli, Command};
use crate::Failure;

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Morph {
            src,
            tgt,
            out,
            frames,
            format,
            duration,
            tolerance,
            polyline,
            ease,
            style,
            pose,
            mut common,
        } => {
            common.pose = pose.pose.map(Pose::from);
            morph::run(
                &src,
                &tgt,
                &out,
                frames as usize,
                format,
                morph::Drawing {
                    duration,
                    tolerance,
                    polyline,
                    ease,
                    style,
                },
                &common,
            )
        }
        Command::Match {
            src,
            tgt,
            report,
            pose,
            mut common,
        } => {
            common.pose = pose.pose.map(Pose::from);
            matching::run(&src, &tgt, &report, &common)
        }
        Command::Features {
            shape,
            report,
            common,
        } => features::run(&shape, &report, &common),
        Command::Spec {
            default,
            spec,
            json,
        } => spec::run(default, spec.as_deref(), json),
        Command::Stages { json } => stages::run(json),
    }
}

/// The options of a `--plot` drawing: `precision` decimals, the rest the defaults.
fn plot_options(precision: u8) -> WriteOptions {
    WriteOptions {
        precision,
        ..WriteOptions::default()
    }
}
