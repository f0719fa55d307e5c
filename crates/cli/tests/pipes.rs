//! Pipes: `-` as an input reads standard input (the format sniffed from the content), `-o -`
//! writes standard output; errors still go to standard error with exit 2.

mod common;

use std::io::Write as _;
use std::process::{Command, Output, Stdio};

use common::{example, stderr, TempDir, BIN};

fn run_with_stdin(args: &[&std::ffi::OsStr], input: &[u8]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A command that fails before reading may close its end first: that is fine.
    let _ = child.stdin.take().unwrap().write_all(input);
    child.wait_with_output().unwrap()
}

#[test]
fn a_morph_reads_standard_input_and_writes_standard_output() {
    let dir = TempDir::new("pipes");
    let cat = std::fs::read(example("cat.svg")).unwrap();
    let dog = example("dog.svg");
    let piped = run_with_stdin(
        &[
            "morph".as_ref(),
            "-".as_ref(),
            dog.as_os_str(),
            "-o".as_ref(),
            "-".as_ref(),
        ],
        &cat,
    );
    assert_eq!(piped.status.code(), Some(0), "{}", stderr(&piped));
    // The same bytes as from the files.
    let file = dir.path("m.svg");
    let direct = Command::new(BIN)
        .args([
            "morph".as_ref(),
            example("cat.svg").as_os_str(),
            dog.as_os_str(),
            "-o".as_ref(),
            file.as_os_str(),
        ])
        .output()
        .unwrap();
    assert_eq!(direct.status.code(), Some(0));
    assert_eq!(piped.stdout, std::fs::read(&file).unwrap());
    // A JSON point list on standard input is sniffed as one.
    let tri = b"[[0, 0], [10, 0], [0, 10]]";
    let o = run_with_stdin(&["features".as_ref(), "-".as_ref(), "--json".as_ref()], tri);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("\"features\""));
}

#[test]
fn pipe_misuse_is_bad_input_and_writes_nothing() {
    let dir = TempDir::new("pipes-bad");
    let cat = std::fs::read(example("cat.svg")).unwrap();
    let out = dir.path("m.svg");
    // Standard input read twice.
    let o = run_with_stdin(
        &[
            "morph".as_ref(),
            "-".as_ref(),
            "-".as_ref(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
        &cat,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("standard input can be read once"),
        "{}",
        stderr(&o)
    );
    // Frames are a directory.
    let o = run_with_stdin(
        &[
            "morph".as_ref(),
            "-".as_ref(),
            example("dog.svg").as_os_str(),
            "-o".as_ref(),
            "-".as_ref(),
            "--format".as_ref(),
            "frames".as_ref(),
        ],
        &cat,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    // Garbage on standard input names standard input.
    let o = run_with_stdin(
        &[
            "morph".as_ref(),
            "-".as_ref(),
            example("dog.svg").as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
        b"not a shape",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("shapemorph: error: standard input:"),
        "{}",
        stderr(&o)
    );
    assert!(dir.files().is_empty(), "{:?}", dir.files());
}
