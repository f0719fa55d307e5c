//! The progress bar: drawn on a terminal (here a pseudo-terminal from util-linux's
//! `script`) once the work has run past the delay, never into a pipe or a file.

mod common;

use std::path::Path;
use std::process::Command;

use common::*;

const SCRIPT: &str = "/usr/bin/script";

#[test]
fn a_terminal_sees_the_bar_and_a_pipe_does_not() {
    let dir = TempDir::new("progress");
    let out = dir.path("m.svg");
    let args = |out: &Path| {
        vec![
            "morph".to_owned(),
            example("cat.svg").display().to_string(),
            example("dog.svg").display().to_string(),
            "-o".to_owned(),
            out.display().to_string(),
            "--frames".to_owned(),
            "40".to_owned(),
        ]
    };
    // Standard error is a pipe: nothing but the result, even with no delay.
    let o = Command::new(BIN)
        .args(args(&out))
        .env("SHAPEMORPH_PROGRESS_DELAY_MS", "0")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "a pipe got progress output");
    std::fs::remove_file(&out).unwrap();

    if !Path::new(SCRIPT).exists() {
        println!("skipped the terminal half: {SCRIPT} (util-linux) is absent");
        return;
    }
    // On a pseudo-terminal, with no delay, the bar is drawn and then cleared.
    let line = std::iter::once(BIN.to_owned())
        .chain(args(&out))
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ");
    let o = Command::new(SCRIPT)
        .args(["-qec", &line, "/dev/null"])
        .env("SHAPEMORPH_PROGRESS_DELAY_MS", "0")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let shown = stdout(&o);
    assert!(
        shown.contains("shapemorph [") && shown.contains("/40 frames"),
        "no bar on the terminal: {shown:?}"
    );
    assert!(out.exists());
    // With the usual delay, a quick run draws nothing.
    std::fs::remove_file(&out).unwrap();
    let o = Command::new(SCRIPT)
        .args(["-qec", &line, "/dev/null"])
        .env("SHAPEMORPH_PROGRESS_DELAY_MS", "600000")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!stdout(&o).contains("shapemorph ["), "{:?}", stdout(&o));
}
