//! Snapshots of the plots on the bundled examples: the feature plot (paper Figure 1) of every
//! example and the correspondence plot (paper Figure 5) of each pair of like shapes, with the
//! default pipeline.

mod common;

use common::*;

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path("../../../snapshots/cli");
    s.set_prepend_module_to_snapshot(false);
    s
}

#[test]
fn feature_plots() {
    let dir = TempDir::new("feature-plots");
    for shape in examples() {
        let stem = shape.file_stem().unwrap().to_string_lossy().into_owned();
        let out = dir.path(&format!("{stem}.svg"));
        ok(&run([
            "features".as_ref(),
            shape.as_os_str(),
            "--plot".as_ref(),
            out.as_os_str(),
        ]));
        let svg = std::fs::read_to_string(&out).unwrap();
        settings().bind(|| insta::assert_snapshot!(format!("features-{stem}"), svg));
    }
}

#[test]
fn correspondence_plots() {
    let dir = TempDir::new("match-plots");
    for (a, b) in [
        ("cat", "horse"),
        ("cat", "dog"),
        ("hand-open", "hand-spread"),
        ("letter-L", "letter-T"),
        ("letter-L", "letter-V"),
    ] {
        let out = dir.path(&format!("{a}-{b}.svg"));
        ok(&run([
            "match".as_ref(),
            example(&format!("{a}.svg")).as_os_str(),
            example(&format!("{b}.svg")).as_os_str(),
            "--plot".as_ref(),
            out.as_os_str(),
        ]));
        let svg = std::fs::read_to_string(&out).unwrap();
        settings().bind(|| insta::assert_snapshot!(format!("match-{a}-{b}"), svg));
    }
}
