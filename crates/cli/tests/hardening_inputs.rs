//! Hardening (issue 9) through the binary: bad inputs give exit code 2, one error line, no
//! output file (the output directory stays as it was) and unchanged inputs; legal extreme
//! inputs give a correct result. Also the SVG reader on the same inputs, as a library.

mod common;

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use common::*;

const SVG_HEAD: &str = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\">";

/// Input files of the catalogue and the needle expected in the error (empty: a success).
fn bad_inputs() -> Vec<(&'static str, String, &'static str)> {
    let mut million = String::from("[");
    for k in 0..1_100_000u32 {
        let a = std::f64::consts::TAU * f64::from(k) / 1.1e6;
        if k > 0 {
            million.push(',');
        }
        million.push_str(&format!("[{:.6},{:.6}]", a.cos(), a.sin()));
    }
    million.push(']');
    vec![
        ("empty.svg", String::new(), "not a valid SVG"),
        ("blank.json", "  \n\t".into(), "expected a JSON array of points"),
        ("truncated.svg", format!("{SVG_HEAD}<path d=\"M 0 0 L 10 0 L"), "not a valid SVG"),
        ("malformed.svg", "<svg><path d=\"M0 0 L10 0\"></svg>".into(), "not a valid SVG"),
        ("bad-d.svg", format!("{SVG_HEAD}<path d=\"M 0 0 L 10 zz 4\"/></svg>"), "no shape"),
        ("text.svg", format!("{SVG_HEAD}<text x=\"1\" y=\"9\">hi</text></svg>"), "no shape"),
        (
            "image.svg",
            format!("{SVG_HEAD}<image href=\"data:image/png;base64,iVBORw0KGgo=\" width=\"10\" height=\"10\"/></svg>"),
            "no shape",
        ),
        ("binary.svg", "\u{0}\u{1}<svg".into(), "not a valid SVG"),
        ("nan.json", "[[0, 0], [10, 0], [NaN, 10]]".into(), "point 2"),
        ("inf.json", "[[0, 0], [10, 0], [10, Infinity]]".into(), "point 2"),
        ("overflow.json", "[[0, 0], [1e400, 0], [0, 1]]".into(), "point 1"),
        ("truncated.json", "[[0, 0], [10, 0], [10".into(), "point list"),
        ("one.json", "[[1, 1]]".into(), "at least 3 distinct points"),
        ("same.json", "[[1, 1], [1, 1], [1, 1], [1, 1]]".into(), "at least 3 distinct points"),
        ("huge-extent.json", "[[-1e308, 0], [1e308, 0], [0, 1e308]]".into(), "overflows"),
        ("million.json", million, "more than the 1048576 accepted"),
    ]
}

fn morph_args(src: &Path, tgt: &Path, out: &Path, extra: &[&str]) -> Vec<OsString> {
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

/// Runs and checks a failure: exit 2, one error line with `needle`, nothing written, inputs
/// unchanged.
fn fails_cleanly(args: &[OsString], needle: &str, dir: &TempDir, inputs: &[PathBuf]) {
    let before_files = dir.files();
    let before: Vec<Vec<u8>> = inputs.iter().map(|p| std::fs::read(p).unwrap()).collect();
    let o = run(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| !l.starts_with("shapemorph: note:"))
        .collect();
    assert_eq!(lines.len(), 1, "{args:?}: {err}");
    assert!(lines[0].starts_with("shapemorph: error: "), "{err}");
    assert!(
        lines[0].contains(needle),
        "{args:?}: `{needle}` not in {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        dir.files(),
        before_files,
        "{args:?}: the output directory changed"
    );
    for (p, b) in inputs.iter().zip(&before) {
        assert_eq!(&std::fs::read(p).unwrap(), b, "{} changed", p.display());
    }
}

#[test]
fn bad_input_files_fail_cleanly_in_every_command() {
    let dir = TempDir::new("hard-in");
    let out_dir = TempDir::new("hard-out");
    let good = dir.write("good.json", "[[0, 0], [100, 0], [100, 100], [0, 100]]");
    for (name, text, needle) in bad_inputs() {
        let bad = dir.write(name, &text);
        let inputs = vec![bad.clone(), good.clone()];
        for fmt in ["svg", "json", "frames", "html"] {
            let out = out_dir.path(if fmt == "frames" {
                "frames"
            } else {
                "out.file"
            });
            fails_cleanly(
                &morph_args(&bad, &good, &out, &["--format", fmt]),
                needle,
                &out_dir,
                &inputs,
            );
            fails_cleanly(
                &morph_args(&good, &bad, &out, &["--format", fmt]),
                needle,
                &out_dir,
                &inputs,
            );
        }
        let plot = out_dir.path("plot.svg");
        let args: Vec<OsString> = vec![
            "match".into(),
            bad.clone().into(),
            good.clone().into(),
            "--json".into(),
            "--plot".into(),
            plot.into(),
        ];
        fails_cleanly(&args, needle, &out_dir, &inputs);
        let args: Vec<OsString> = vec!["features".into(), bad.clone().into(), "--json".into()];
        fails_cleanly(&args, needle, &out_dir, &inputs);
        assert!(out_dir.files().is_empty());
    }
}

#[test]
fn bad_specs_fail_cleanly() {
    let dir = TempDir::new("hard-spec");
    let out_dir = TempDir::new("hard-spec-out");
    let a = dir.write("a.json", "[[0, 0], [100, 0], [100, 100], [0, 100]]");
    let b = dir.write("b.json", "[[0, 0], [80, 10], [50, 90]]");
    for (name, text, needle) in [
        (
            "type.toml",
            "[detector]\ntype = \"sobel\"\n",
            "detector.type",
        ),
        (
            "field.toml",
            "[interpolator]\nanchr = \"centroid\"\n",
            "interpolator.anchr",
        ),
        (
            "wrongtype.toml",
            "[sampling]\nsamples = \"lots\"\n",
            "sampling.samples",
        ),
        (
            "range.toml",
            "[matcher]\nmax_skip = 99\n",
            "matcher.max_skip",
        ),
        ("nan.toml", "[matcher]\nlambda = nan\n", "matcher.lambda"),
        (
            "samples.toml",
            "[sampling]\nsamples = 4\n",
            "sampling.samples",
        ),
        ("section.toml", "[matching]\n", "matching"),
        ("broken.toml", "[sampling\n", "not valid TOML"),
        ("empty.json", "", "spec"),
    ] {
        let spec = dir.write(name, text);
        let inputs = vec![a.clone(), b.clone(), spec.clone()];
        let out = out_dir.path("out.svg");
        fails_cleanly(
            &morph_args(&a, &b, &out, &["--spec", spec.to_str().unwrap()]),
            needle,
            &out_dir,
            &inputs,
        );
    }
}

/// Legal inputs at the edges: each gives a correct result.
#[test]
fn legal_extreme_inputs_give_correct_results() {
    let dir = TempDir::new("hard-legal");
    let good = dir.write("good.json", "[[0, 0], [100, 0], [100, 100], [0, 100]]");
    let cases = [
        // Collinear (zero area) closed outline: morphs.
        ("collinear.json", "[[0, 0], [1, 0], [2, 0], [3, 0]]"),
        // Duplicate consecutive points: dropped.
        ("dups.json", "[[0, 0], [0, 0], [50, 0], [50, 0], [50, 40], [0, 40], [0, 0]]"),
        // Self-intersecting bow tie.
        ("bowtie.json", "[[0, 0], [10, 10], [10, 0], [0, 10]]"),
        // Huge coordinates: the same morph, scaled.
        ("huge.json", "[[0, 0], [1e300, 0], [1e300, 1e300], [0, 1e300]]"),
        // Mixed open and closed subpaths: the closed one is taken.
        ("mix.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"><path fill=\"none\" stroke=\"black\" d=\"M0 0 L500 0 L500 3\"/><path d=\"M0 0 H40 V40 H0 Z\"/></svg>"),
    ];
    for (name, text) in cases {
        let src = dir.write(name, text);
        let before = std::fs::read(&src).unwrap();
        let out = dir.path(&format!("{name}.out.json"));
        let o = run(morph_args(
            &src,
            &good,
            &out,
            &["--format", "json", "--frames", "3"],
        ));
        ok(&o);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let frames = v["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 3);
        for f in frames {
            for c in f["contours"].as_array().unwrap() {
                for p in c.as_array().unwrap() {
                    assert!(
                        p[0].as_f64().unwrap().is_finite() && p[1].as_f64().unwrap().is_finite()
                    );
                }
            }
        }
        assert_eq!(std::fs::read(&src).unwrap(), before);
    }
    // The huge square's frame 0 is the square itself (1e300 written out in full).
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("huge.json.out.json")).unwrap())
            .unwrap();
    let f0 = v["frames"][0]["contours"][0].as_array().unwrap();
    let xs: Vec<f64> = f0.iter().map(|p| p[0].as_f64().unwrap()).collect();
    assert!(xs.iter().any(|x| (x / 1e300 - 1.0).abs() < 1e-9), "{xs:?}");
    // Open point lists against each other (--open) morph.
    let l1 = dir.write("l1.json", "[[0, 0], [10, 5], [20, 0]]");
    let l2 = dir.write("l2.json", "[[0, 0], [5, 5], [10, 5], [20, 20]]");
    ok(&run(morph_args(
        &l1,
        &l2,
        &dir.path("open.svg"),
        &["--open"],
    )));
    let mix = dir.path("mix.svg");
    let out_dir = TempDir::new("hard-mix");
    let open_svg = dir.write(
        "open.svg.in",
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><path fill=\"none\" stroke=\"black\" d=\"M0 0 L50 10 L90 0\"/></svg>",
    );
    let open_svg2 = dir.path("line.svg");
    std::fs::rename(&open_svg, &open_svg2).unwrap();
    // Only the largest outline of each: an open line into a closed square, the square cut
    // open where the matcher says, every frame one open stroke.
    ok(&run(morph_args(
        &open_svg2,
        &mix,
        &out_dir.path("x.json"),
        &["--largest", "--format", "json", "--frames", "3"],
    )));
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.path("x.json")).unwrap()).unwrap();
    assert_eq!(v["frames"][0]["contours"].as_array().unwrap().len(), 1);
    // Every contour: the line pairs with the open stroke and the square grows from a point.
    let o = run(morph_args(
        &open_svg2,
        &mix,
        &out_dir.path("y.json"),
        &["--format", "json", "--frames", "3"],
    ));
    ok(&o);
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.path("y.json")).unwrap()).unwrap();
    assert_eq!(v["frames"][0]["contours"].as_array().unwrap().len(), 2);
}

/// The reader as a library on the same catalogue: errors, no panic.
#[test]
fn the_reader_rejects_the_catalogue() {
    for (name, text, _) in bad_inputs() {
        let r = shapemorph_svg::read_shape(text.as_bytes(), None, false).and_then(|s| s.contour());
        assert!(r.is_err(), "{name} accepted");
        assert!(!r.unwrap_err().to_string().is_empty());
    }
}

/// Frames times vertices is bounded (every frame is held in memory and written): past
/// 20,000,000 points a clear error and nothing written.
#[test]
fn too_many_output_points_is_a_clear_error() {
    let dir = TempDir::new("hard-points");
    let out_dir = TempDir::new("hard-points-out");
    let n = 4_000;
    let mut text = String::from("[");
    for k in 0..n {
        let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
        let r = if k % 7 == 0 { 60.0 } else { 50.0 };
        if k > 0 {
            text.push(',');
        }
        text.push_str(&format!("[{:.6},{:.6}]", r * a.cos(), r * a.sin()));
    }
    text.push(']');
    let big = dir.write("big.json", &text);
    let sq = dir.write("sq.json", "[[0, 0], [100, 0], [100, 100], [0, 100]]");
    let inputs = vec![big.clone(), sq.clone()];
    for fmt in ["json", "frames"] {
        let out = out_dir.path("out");
        fails_cleanly(
            &morph_args(&big, &sq, &out, &["--frames", "10000", "--format", fmt]),
            "more than the 20000000 written at most",
            &out_dir,
            &inputs,
        );
    }
    // Under the bound it is written.
    let out = out_dir.path("ok.json");
    ok(&run(morph_args(
        &big,
        &sq,
        &out,
        &["--frames", "3", "--format", "json"],
    )));
    assert!(out.exists());
}

/// Shapes of any size write: JSON exactly, SVG with the decimals the shape's own size needs
/// (a shape 1e-300 across is not rounded to zeros, one 1e300 across is not 300 digits a
/// number), and the SVG reads back as the same shape to 5 significant digits.
#[test]
fn shapes_of_any_size_are_written_with_their_digits() {
    let dir = TempDir::new("hard-tiny");
    for scale in [1e-300, 1e-9, 0.01, 1e12, 1e300] {
        let sq = |k: f64| {
            format!(
                "[[0, 0], [{a:e}, 0], [{a:e}, {a:e}], [0, {a:e}]]",
                a = 100.0 * scale * k
            )
        };
        let a = dir.write("a.json", &sq(1.0));
        let b = dir.write("b.json", &sq(0.5));
        let (json_out, svg_out) = (dir.path("o.json"), dir.path("o.svg"));
        ok(&run(morph_args(
            &a,
            &b,
            &json_out,
            &["--format", "json", "--frames", "3"],
        )));
        ok(&run(morph_args(
            &a,
            &b,
            &svg_out,
            &["--frames", "3", "--polyline"],
        )));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json_out).unwrap()).unwrap();
        let first = j["frames"][0]["contours"][0].as_array().unwrap().clone();
        let xs: Vec<f64> = first.iter().map(|p| p[0].as_f64().unwrap()).collect();
        assert!(xs.contains(&(100.0 * scale)), "{scale}: {xs:?}");
        let svg = std::fs::read_to_string(&svg_out).unwrap();
        let d = svg
            .split(" d=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        // Absolute or relative path data, as a reader sees it.
        let path = shapemorph::kurbo::BezPath::from_svg(d).unwrap();
        let max = path
            .elements()
            .iter()
            .filter_map(|el| el.end_point())
            .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        assert!((max / (100.0 * scale) - 1.0).abs() < 1e-4, "{scale}: {d}");
        assert!(d.len() < 400, "{scale}: {} bytes of path data", d.len());
        std::fs::remove_file(&json_out).unwrap();
        std::fs::remove_file(&svg_out).unwrap();
    }
}
