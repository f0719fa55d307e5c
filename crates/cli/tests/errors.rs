//! Bad input: exit code 2, one clear line on stderr, and no output file left behind. Other
//! failures: exit code 1.

mod common;

use std::ffi::OsString;
use std::path::Path;

use common::*;

/// Runs `args` and checks: exit code `code`, one line on stderr (plus notes) containing
/// every `needle`, no file `out`, and no temporary files in `dir`.
fn fails(
    args: Vec<OsString>,
    code: i32,
    needles: &[&str],
    out: &Path,
    dir: &TempDir,
    before: &[String],
) {
    let o = run(&args);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{args:?}: stderr {}",
        stderr(&o)
    );
    let err = stderr(&o);
    let errors = error_lines(&err);
    assert_eq!(errors.len(), 1, "{args:?}: not one line: {err}");
    assert!(errors[0].starts_with("shapemorph: error: "), "{err}");
    for n in needles {
        assert!(
            errors[0].contains(n),
            "{args:?}: `{n}` not in `{}`",
            errors[0]
        );
    }
    assert!(!out.exists(), "{args:?}: {} was left behind", out.display());
    assert_eq!(dir.files(), before, "{args:?}: files changed");
    assert!(stdout(&o).is_empty(), "{args:?}: printed {}", stdout(&o));
}

/// The lines of `stderr` that are not notes.
fn error_lines(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| !l.starts_with("shapemorph: note:"))
        .collect()
}

fn morph(src: &Path, tgt: &Path, out: &Path, extra: &[&str]) -> Vec<OsString> {
    let mut v: Vec<OsString> = vec![
        "morph".into(),
        src.into(),
        tgt.into(),
        "-o".into(),
        out.into(),
    ];
    v.extend(extra.iter().map(OsString::from));
    v
}

#[test]
fn bad_inputs_give_exit_code_2_and_no_output() {
    let dir = TempDir::new("bad");
    let cat = example("cat.svg");
    let missing = dir.path("missing.svg");
    let not_svg = dir.write("not.svg", "this is not an SVG file\n");
    let no_shape = dir.write(
        "text.svg",
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\"><text x=\"10\" y=\"20\">only words</text></svg>",
    );
    let nan = dir.write("nan.json", "[[0, 0], [10, 0], [NaN, 10]]");
    let garbage = dir.write("shape.txt", "hello");
    let unknown_stage = dir.write("unknown.toml", "[detector]\ntype = \"no-such-detector\"\n");
    let bad_field = dir.write("field.toml", "[matcher]\nmax_skip_typo = 3\n");
    let bad_toml = dir.write("broken.toml", "[sampling\nsamples = 3\n");
    let before = dir.files();
    let out = dir.path("out.svg");
    for fmt in ["svg", "frames", "html", "json"] {
        let f = &["--format", fmt];
        fails(
            morph(&missing, &cat, &out, f),
            2,
            &["cannot read", "missing.svg", "no such file"],
            &out,
            &dir,
            &before,
        );
        fails(
            morph(&cat, &not_svg, &out, f),
            2,
            &["not.svg", "not a valid SVG file"],
            &out,
            &dir,
            &before,
        );
        fails(
            morph(&no_shape, &cat, &out, f),
            2,
            &["text.svg", "has no shape"],
            &out,
            &dir,
            &before,
        );
        fails(
            morph(&cat, &nan, &out, f),
            2,
            &["nan.json", "point 2", "x coordinate is `NaN`"],
            &out,
            &dir,
            &before,
        );
        fails(
            morph(&garbage, &cat, &out, f),
            2,
            &["shape.txt", "neither an SVG file nor a JSON point list"],
            &out,
            &dir,
            &before,
        );
        let mut spec = morph(&cat, &cat, &out, f);
        spec.extend(["--spec".into(), unknown_stage.clone().into()]);
        fails(
            spec,
            2,
            &[
                "unknown.toml",
                "unknown detector type `no-such-detector`",
                "`ipan`",
            ],
            &out,
            &dir,
            &before,
        );
        let mut spec = morph(&cat, &cat, &out, f);
        spec.extend(["--spec".into(), bad_field.clone().into()]);
        fails(
            spec,
            2,
            &["field.toml", "matcher", "max_skip_typo"],
            &out,
            &dir,
            &before,
        );
        let mut spec = morph(&cat, &cat, &out, f);
        spec.extend(["--spec".into(), bad_toml.clone().into()]);
        fails(
            spec,
            2,
            &["broken.toml", "not valid TOML"],
            &out,
            &dir,
            &before,
        );
        let mut spec = morph(&cat, &cat, &out, f);
        spec.extend(["--spec".into(), dir.path("nope.toml").into()]);
        fails(spec, 2, &["cannot read", "nope.toml"], &out, &dir, &before);
    }
    // The same through match and features, with a plot file that must not appear.
    let plot = dir.path("plot.svg");
    let m = |a: &Path, b: &Path| -> Vec<OsString> {
        vec![
            "match".into(),
            a.into(),
            b.into(),
            "--json".into(),
            "--plot".into(),
            plot.clone().into(),
        ]
    };
    fails(m(&cat, &missing), 2, &["cannot read"], &plot, &dir, &before);
    fails(
        m(&not_svg, &cat),
        2,
        &["not a valid SVG file"],
        &plot,
        &dir,
        &before,
    );
    fails(
        m(&cat, &no_shape),
        2,
        &["has no shape"],
        &plot,
        &dir,
        &before,
    );
    fails(m(&nan, &cat), 2, &["point 2"], &plot, &dir, &before);
    let f = |a: &Path| -> Vec<OsString> {
        vec![
            "features".into(),
            a.into(),
            "--plot".into(),
            plot.clone().into(),
        ]
    };
    fails(f(&missing), 2, &["cannot read"], &plot, &dir, &before);
    fails(f(&no_shape), 2, &["has no shape"], &plot, &dir, &before);
    fails(f(&nan), 2, &["NaN"], &plot, &dir, &before);
    let mut s = f(&cat);
    s.extend(["--spec".into(), unknown_stage.clone().into()]);
    fails(s, 2, &["unknown detector type"], &plot, &dir, &before);
    fails(
        vec!["spec".into(), "--spec".into(), unknown_stage.clone().into()],
        2,
        &["unknown detector type"],
        &plot,
        &dir,
        &before,
    );
}

/// A closed outline into an open polyline is no longer refused: the outline is cut open
/// where the matcher says and every frame is one open polyline.
#[test]
fn closed_into_open_morphs() {
    let dir = TempDir::new("open-closed");
    let open = dir.write("open.json", "[[0, 0], [10, 0], [10, 10]]");
    let out = dir.path("out.json");
    let o = run(morph(
        &example("cat.svg"),
        &open,
        &out,
        &["--open", "--format", "json", "--frames", "3"],
    ));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let last = v["frames"][2]["contours"].as_array().unwrap();
    assert_eq!(last.len(), 1);
    // The last frame is the polyline: it starts and ends at its ends.
    let c = last[0].as_array().unwrap();
    let end = |p: &serde_json::Value| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    let (s, e) = (end(&c[0]), end(c.last().unwrap()));
    assert!(
        [s, e].contains(&(0.0, 0.0)) && [s, e].contains(&(10.0, 10.0)),
        "{s:?} {e:?}"
    );
}

#[test]
fn output_equal_to_an_input_is_refused() {
    let dir = TempDir::new("same");
    let src = dir.write(
        "src.svg",
        &std::fs::read_to_string(example("cat.svg")).unwrap(),
    );
    let tgt = example("horse.svg");
    let original = std::fs::read(&src).unwrap();
    let before = dir.files();
    // The same file under another spelling of its path.
    let other = dir.0.join(".").join("src.svg");
    for fmt in ["svg", "html", "json"] {
        let o = run(morph(&src, &tgt, &other, &["--format", fmt]));
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("refusing to overwrite an input"),
            "{}",
            stderr(&o)
        );
        assert_eq!(std::fs::read(&src).unwrap(), original);
        assert_eq!(dir.files(), before);
    }
    let o = run(morph(&src, &tgt, &tgt, &[]));
    assert_eq!(o.status.code(), Some(2));
    let o = run([
        "match".as_ref(),
        src.as_os_str(),
        tgt.as_os_str(),
        "--plot".as_ref(),
        src.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("refusing"), "{}", stderr(&o));
    let o = run([
        "features".as_ref(),
        src.as_os_str(),
        "--plot".as_ref(),
        src.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&src).unwrap(), original);
    // A spec file is an input too.
    let spec = dir.write("spec.toml", "[sampling]\nsamples = 64\n");
    let o = run([
        "morph".as_ref(),
        src.as_os_str(),
        tgt.as_os_str(),
        "-o".as_ref(),
        spec.as_os_str(),
        "--spec".as_ref(),
        spec.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&spec).unwrap(),
        "[sampling]\nsamples = 64\n"
    );
    // --format frames into a directory that holds an input under a frame's name.
    let frames = TempDir::new("same-frames");
    let inside = frames.write(
        "frame-000.svg",
        &std::fs::read_to_string(example("cat.svg")).unwrap(),
    );
    let o = run(morph(
        &inside,
        &tgt,
        &frames.0,
        &["--format", "frames", "--frames", "3"],
    ));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(frames.files(), vec!["frame-000.svg"]);
}

#[test]
fn bad_arguments_are_exit_code_2() {
    let cat = example("cat.svg");
    for args in [
        vec!["morph".into(), cat.clone().into_os_string()],
        vec![
            "morph".into(),
            cat.clone().into(),
            cat.clone().into(),
            "-o".into(),
            "x.svg".into(),
            "--frames".into(),
            "1".into(),
        ],
        vec![
            "morph".into(),
            cat.clone().into(),
            cat.clone().into(),
            "-o".into(),
            "x.svg".into(),
            "--format".into(),
            "gif".into(),
        ],
        vec!["nonsense".into()],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!Path::new("x.svg").exists());
    }
}

#[test]
fn other_failures_are_exit_code_1() {
    let dir = TempDir::new("io");
    let out = dir.path("no-such-dir").join("out.svg");
    let o = run(morph(&example("cat.svg"), &example("horse.svg"), &out, &[]));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
    assert!(dir.files().is_empty());
}

#[test]
fn frames_output_that_is_a_file_is_refused() {
    let dir = TempDir::new("frames-file");
    let out = dir.write("frames", "a file");
    let o = run(morph(
        &example("cat.svg"),
        &example("horse.svg"),
        &out,
        &["--format", "frames"],
    ));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not a directory"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "a file");
}

/// The two inputs are read side by side, but notes and errors come as reading one after the
/// other would: the source's note before the target's, and of two bad inputs the source's
/// error, whichever side finished first.
#[test]
fn two_inputs_report_in_order() {
    let dir = TempDir::new("two-inputs");
    // Each with a degenerate subpath that is left out with a note.
    let a = dir.write(
        "a.json",
        "[[[0, 0], [10, 0], [10, 10], [0, 10]], [[5, 5], [5, 5], [5, 5]]]",
    );
    let b = dir.write(
        "b.json",
        "[[[0, 0], [20, 0], [10, 15]], [[1, 1], [1, 1], [1, 1]]]",
    );
    let small = dir.write("small.json", "[[0, 0], [1, 0], [0, 1]]");
    let bad = dir.write("bad.json", "[[0, 0], [1, 0], [0, oops]]");
    let missing = dir.path("missing.json");
    for command in ["match", "morph"] {
        let args = |s: &Path, t: &Path| -> Vec<OsString> {
            let mut v: Vec<OsString> = vec![command.into(), s.into(), t.into()];
            if command == "morph" {
                v.extend(["-o".into(), dir.path("out.json").into()]);
            }
            v
        };
        for _ in 0..5 {
            let o = run(args(&a, &b));
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let notes: Vec<String> = stderr(&o)
                .lines()
                .filter(|l| l.starts_with("shapemorph: note:"))
                .map(str::to_owned)
                .collect();
            assert_eq!(notes.len(), 2, "{notes:?}");
            assert!(
                notes[0].contains("a.json") && notes[1].contains("b.json"),
                "{notes:?}"
            );
            // Of two bad inputs the source's error is the one reported, whichever side failed
            // first; a good source and a bad target report the target.
            for (s, t, first) in [
                (&missing, &bad, "missing.json"),
                (&bad, &missing, "bad.json"),
                (&small, &bad, "bad.json"),
            ] {
                let o = run(args(s, t));
                assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
                let err = stderr(&o);
                let lines = error_lines(&err);
                assert_eq!(lines.len(), 1, "{err}");
                assert!(lines[0].contains(first), "{err}");
            }
        }
        let _ = std::fs::remove_file(dir.path("out.json"));
    }
}
