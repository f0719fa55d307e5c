//! The experiments of the `eval` binary, one module each, listed in [`EXPERIMENTS`]: each
//! reads its inputs ([`crate::inputs`], the `--datasets` folder), runs the methods
//! ([`crate::methods`]) and writes its report ([`crate::report`]).

pub mod accuracy;
pub mod curves;
pub mod limits;
pub mod multi;
pub mod pose;
pub mod quality;
mod runs;
pub mod scaling;
pub mod strips;
pub mod strips_multi;
pub mod throughput;
pub mod timing;
pub mod trace;
pub mod whole;

use std::path::PathBuf;

/// An experiment's result: an error is a message for standard error.
pub type Res<T> = Result<T, String>;

/// The options of `eval`.
#[derive(Clone, Debug)]
pub struct Args {
    /// `--datasets PATH`: the folder of mpeg7/, kimia99/ and icons/.
    pub datasets: Option<PathBuf>,
    /// `--fonts DIR`: the folder of the TrueType fonts.
    pub fonts: Option<PathBuf>,
    /// `--examples DIR`: the example shapes (default `examples/shapes`).
    pub examples: Option<PathBuf>,
    /// `--out DIR`: where the reports go (default `crates/bench/results`).
    pub out: PathBuf,
    /// `--quick`: smaller settings.
    pub quick: bool,
}

impl Args {
    /// The `--examples` folder, or the repository's `examples/shapes`.
    #[must_use]
    pub fn examples(&self) -> PathBuf {
        self.examples.clone().unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes")
        })
    }
}

/// An experiment: its name on the command line, a line on what it measures, and its run.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    /// The name `eval NAME` runs it by.
    pub name: &'static str,
    /// What it measures, in one line.
    pub about: &'static str,
    /// Runs it and writes its report.
    pub run: fn(&Args) -> Res<()>,
}

/// Every experiment, in the order the usage line lists them.
pub const EXPERIMENTS: [Experiment; 13] = [
    Experiment {
        name: "accuracy",
        about: "correspondence accuracy against ground truth (mpeg7/, kimia99/)",
        run: accuracy::run,
    },
    Experiment {
        name: "timing",
        about: "the paper's Figure 8: correspondence time against the samples",
        run: timing::run,
    },
    Experiment {
        name: "throughput",
        about: "interpolation throughput, with flubber timed in the same run",
        run: throughput::run,
    },
    Experiment {
        name: "quality",
        about: "morph quality: self-intersection and area shrinkage",
        run: quality::run,
    },
    Experiment {
        name: "strips",
        about: "frame strips of a few morphs, paper pipeline against the baseline",
        run: strips::run,
    },
    Experiment {
        name: "strips-multi",
        about: "frame strips of shapes of several contours (examples/shapes)",
        run: strips_multi::run,
    },
    Experiment {
        name: "limits",
        about: "time and peak memory of the largest accepted inputs",
        run: limits::run,
    },
    Experiment {
        name: "multi",
        about: "shapes of several contours: pairing and rotation (icons/, fonts)",
        run: multi::run,
    },
    Experiment {
        name: "pose",
        about: "shapes drawn in one frame: upright, in place, at their size",
        run: pose::run,
    },
    Experiment {
        name: "curves",
        about: "curve frames: bytes and worst distance of three ways to draw them",
        run: curves::run,
    },
    Experiment {
        name: "whole",
        about: "the whole process against flubber in node",
        run: whole::run,
    },
    Experiment {
        name: "scaling",
        about: "`shapemorph match` as a process at growing vertex counts",
        run: scaling::run,
    },
    Experiment {
        name: "trace",
        about: "outlines rendered to bitmaps and traced back, then matched",
        run: trace::run,
    },
];

/// What `eval all` runs, in order.
pub const ALL: [&str; 9] = [
    "accuracy",
    "timing",
    "throughput",
    "quality",
    "strips",
    "strips-multi",
    "limits",
    "multi",
    "curves",
];

/// The experiment named `name`.
#[must_use]
pub fn find(name: &str) -> Option<&'static Experiment> {
    EXPERIMENTS.iter().find(|e| e.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_found_once_and_all_runs_listed_ones() {
        for (k, e) in EXPERIMENTS.iter().enumerate() {
            assert!(EXPERIMENTS[k + 1..].iter().all(|o| o.name != e.name));
            assert_eq!(find(e.name).map(|f| f.name), Some(e.name));
        }
        assert!(ALL.iter().all(|n| find(n).is_some()));
        assert!(find("all").is_none());
    }
}
