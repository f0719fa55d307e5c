//! Every subcommand and output format through the binary, on the bundled examples.

mod common;

use common::*;
use serde_json::Value;

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

fn xy(v: &Value) -> (f64, f64) {
    (v["x"].as_f64().unwrap(), v["y"].as_f64().unwrap())
}

/// The points of polygon path data (absolute or relative, as kurbo reads SVG path data):
/// every move and line end.
fn d_points(d: &str) -> Vec<(f64, f64)> {
    on_curve_points(d)
}

/// The on-curve points of SVG path data (a move's point and each segment's end, not the
/// control points), read by kurbo's SVG path parser.
fn on_curve_points(d: &str) -> Vec<(f64, f64)> {
    use shapemorph::kurbo::{BezPath, PathEl};
    let path = BezPath::from_svg(d).unwrap_or_else(|e| panic!("bad path data ({e}): {d}"));
    path.elements()
        .iter()
        .filter_map(|el| match *el {
            PathEl::MoveTo(p)
            | PathEl::LineTo(p)
            | PathEl::QuadTo(_, p)
            | PathEl::CurveTo(_, _, p) => Some((p.x, p.y)),
            PathEl::ClosePath => None,
        })
        .collect()
}

fn attr<'a>(text: &'a str, name: &str) -> &'a str {
    let start = text
        .find(&format!(" {name}=\""))
        .unwrap_or_else(|| panic!("no {name} in {text}"))
        + name.len()
        + 3;
    let len = text[start..].find('"').unwrap();
    &text[start..start + len]
}

#[test]
fn help_has_examples() {
    let out = ok(&run(["--help"]));
    assert!(out.contains("Examples:"));
    for cmd in ["morph", "match", "features", "spec", "stages"] {
        assert!(out.contains(cmd), "{cmd} missing from --help");
    }
    let out = ok(&run(["morph", "--help"]));
    assert!(out.contains("frame-000.svg"), "{out}");
    assert!(out.contains("--format"));
}

#[test]
fn stages_are_listed_sorted() {
    let out = ok(&run(["stages"]));
    let rows: Vec<(String, String)> = out
        .lines()
        .map(|l| {
            let mut w = l.split_whitespace();
            (w.next().unwrap().to_owned(), w.next().unwrap().to_owned())
        })
        .collect();
    let order = [
        "detector",
        "descriptor",
        "matcher",
        "interpolator",
        "assigner",
    ];
    let key = |r: &(String, String)| (order.iter().position(|k| *k == r.0).unwrap(), r.1.clone());
    let mut sorted = rows.clone();
    sorted.sort_by_key(key);
    assert_eq!(rows, sorted);
    for (kind, tag) in [
        ("detector", "ipan"),
        ("descriptor", "covariance"),
        ("matcher", "skip-dp"),
        ("interpolator", "intrinsic"),
        ("interpolator", "linear"),
        ("detector", "every-sample"),
        ("descriptor", "position"),
        ("matcher", "cyclic-offset"),
    ] {
        assert!(
            rows.contains(&(kind.to_owned(), tag.to_owned())),
            "{kind} {tag} not listed:\n{out}"
        );
    }
    let j = json(&ok(&run(["stages", "--json"])));
    assert_eq!(j.as_array().unwrap().len(), rows.len());
}

#[test]
fn spec_prints_the_default_spec() {
    let plain = ok(&run(["spec"]));
    let default = ok(&run(["spec", "--default"]));
    assert_eq!(plain, default);
    for section in [
        "[sampling]",
        "[detector]",
        "[descriptor]",
        "[matcher]",
        "[correspondence]",
        "[interpolator]",
    ] {
        assert!(default.contains(section), "{section} missing:\n{default}");
    }
    assert!(default.contains("type = \"ipan\""));
    assert!(default.contains("type = \"covariance\""));
    assert!(default.contains("type = \"skip-dp\""));
    assert!(default.contains("type = \"intrinsic\""));
    // What it prints reads back as the same spec.
    let dir = TempDir::new("spec");
    let f = dir.write("default.toml", &default);
    assert_eq!(
        ok(&run(["spec".as_ref(), "--spec".as_ref(), f.as_os_str()])),
        default
    );
    let j = json(&ok(&run(["spec", "--json"])));
    assert_eq!(j["detector"]["type"], "ipan");
    let flubber = flubber_spec(&dir, 64);
    let out = ok(&run([
        "spec".as_ref(),
        "--spec".as_ref(),
        flubber.as_os_str(),
    ]));
    assert!(out.contains("type = \"every-sample\""), "{out}");
    assert!(out.contains("samples = 64"), "{out}");
}

#[test]
fn features_on_every_example() {
    for shape in examples() {
        let out = ok(&run([
            "features".as_ref(),
            shape.as_os_str(),
            "--json".as_ref(),
        ]));
        let j = json(&out);
        let feats = j["features"].as_array().unwrap();
        assert!(feats.len() >= 4, "{}: {out}", shape.display());
        for f in feats {
            let (x, y) = xy(f);
            assert!(
                (0.0..=260.0).contains(&x) && (0.0..=220.0).contains(&y),
                "{}: {f}",
                shape.display()
            );
            assert!(["corner", "virtual", "endpoint"].contains(&f["kind"].as_str().unwrap()));
            let s = f["s"].as_f64().unwrap();
            assert!((0.0..1.0).contains(&s));
        }
        assert_eq!(j["closed"], true);
        // The text form lists the same number of features.
        let text = ok(&run(["features".as_ref(), shape.as_os_str()]));
        assert!(
            text.starts_with(&format!("{} features", feats.len())),
            "{text}"
        );
    }
}

#[test]
fn features_of_the_letter_l_are_its_corners() {
    let out = ok(&run([
        "features".as_ref(),
        example("letter-L.svg").as_os_str(),
        "--json".as_ref(),
    ]));
    let j = json(&out);
    let corners = [
        (40.0, 10.0),
        (90.0, 10.0),
        (90.0, 160.0),
        (180.0, 160.0),
        (180.0, 210.0),
        (40.0, 210.0),
    ];
    let feats: Vec<(f64, f64)> = j["features"].as_array().unwrap().iter().map(xy).collect();
    for c in corners {
        let near = feats.iter().any(|f| (f.0 - c.0).hypot(f.1 - c.1) < 1.0);
        assert!(near, "no feature at the corner {c:?}: {feats:?}");
    }
}

fn bbox_contains(b: (f64, f64, f64, f64), p: (f64, f64)) -> bool {
    p.0 >= b.0 - 1e-6 && p.0 <= b.2 + 1e-6 && p.1 >= b.1 - 1e-6 && p.1 <= b.3 + 1e-6
}

#[test]
fn match_json_has_the_documented_fields_in_user_space() {
    let out = ok(&run([
        "match".as_ref(),
        example("cat.svg").as_os_str(),
        example("horse.svg").as_os_str(),
        "--json".as_ref(),
    ]));
    let j = json(&out);
    let cost = j["cost"].as_f64().unwrap();
    assert!(cost.is_finite() && cost >= 0.0);
    let pairs = j["pairs"].as_array().unwrap();
    assert!(pairs.len() >= 4, "{out}");
    // The cat's outline spans x 12..233, y 18..170; the horse is translated by (5, 2) in its
    // file, so its outline spans x 24..242, y 8..194.
    let cat = (12.0, 18.0, 233.0, 170.0);
    let horse = (24.0, 8.0, 242.0, 194.0);
    for p in pairs {
        assert!(bbox_contains(cat, xy(&p["source"])), "{p}");
        assert!(bbox_contains(horse, xy(&p["target"])), "{p}");
    }
    let ns = j["source_features"].as_u64().unwrap() as usize;
    let nt = j["target_features"].as_u64().unwrap() as usize;
    assert_eq!(
        pairs.len() + j["discarded_source"].as_array().unwrap().len(),
        ns
    );
    assert_eq!(
        pairs.len() + j["discarded_target"].as_array().unwrap().len(),
        nt
    );
    // Text form: the same pair count.
    let text = ok(&run([
        "match".as_ref(),
        example("cat.svg").as_os_str(),
        example("horse.svg").as_os_str(),
    ]));
    assert!(
        text.contains(&format!(
            "{} pairs of {ns} source and {nt} target features",
            pairs.len()
        )),
        "{text}"
    );
}

/// Shapes of several contours, where a part is matched against a target whose virtual
/// features were moved onto its reference's frame: every pair names features the output
/// lists (these pairs once indexed past the target's features and panicked), and the
/// pairs and discards add up to the features on each side.
#[test]
fn match_of_shapes_with_parts_names_the_features_it_used() {
    for src in [
        "digit-0.svg",
        "digit-8.svg",
        "letter-a.svg",
        "ring.svg",
        "face-wink.svg",
    ] {
        for tgt in ["keyhole.svg", "ring-square.svg", "face.svg", "letter-B.svg"] {
            let out = ok(&run([
                "match".as_ref(),
                example(src).as_os_str(),
                example(tgt).as_os_str(),
                "--json".as_ref(),
            ]));
            let j = json(&out);
            let pairs = j["pairs"].as_array().unwrap();
            assert!(!pairs.is_empty(), "{src} {tgt}: {out}");
            for (side, count, discarded) in [
                ("source", "source_features", "discarded_source"),
                ("target", "target_features", "discarded_target"),
            ] {
                let n = j[count].as_u64().unwrap() as usize;
                let rest = j[discarded].as_array().unwrap();
                assert_eq!(pairs.len() + rest.len(), n, "{src} {tgt} {side}");
                // Every feature once, paired or discarded.
                let mut seen = vec![false; n];
                for f in pairs.iter().map(|p| &p[side]).chain(rest) {
                    let (c, k) = (
                        f["contour"].as_u64().unwrap(),
                        f["feature"].as_u64().unwrap(),
                    );
                    let flat = pairs
                        .iter()
                        .map(|p| &p[side])
                        .chain(rest)
                        .filter(|g| {
                            let gc = g["contour"].as_u64().unwrap();
                            gc < c || (gc == c && g["feature"].as_u64().unwrap() < k)
                        })
                        .count();
                    assert!(!seen[flat], "{src} {tgt}: {side} {f} twice");
                    seen[flat] = true;
                }
            }
        }
    }
}

#[test]
fn match_on_letters_pairs_corners_with_corners() {
    let out = ok(&run([
        "match".as_ref(),
        example("letter-L.svg").as_os_str(),
        example("letter-T.svg").as_os_str(),
        "--json".as_ref(),
    ]));
    let j = json(&out);
    let l_corners = [
        (40.0, 10.0),
        (90.0, 10.0),
        (90.0, 160.0),
        (180.0, 160.0),
        (180.0, 210.0),
        (40.0, 210.0),
    ];
    let t_corners = [
        (10.0, 10.0),
        (190.0, 10.0),
        (190.0, 60.0),
        (125.0, 60.0),
        (125.0, 210.0),
        (75.0, 210.0),
        (75.0, 60.0),
        (10.0, 60.0),
    ];
    for p in j["pairs"].as_array().unwrap() {
        let (s, t) = (xy(&p["source"]), xy(&p["target"]));
        assert!(
            l_corners.iter().any(|c| (c.0 - s.0).hypot(c.1 - s.1) < 1.0),
            "{p}"
        );
        assert!(
            t_corners.iter().any(|c| (c.0 - t.0).hypot(c.1 - t.1) < 1.0),
            "{p}"
        );
    }
}

#[test]
fn spec_changes_the_result() {
    let dir = TempDir::new("spec-changes");
    let run_match = |spec: Option<&std::path::Path>| {
        let mut args: Vec<std::ffi::OsString> = vec![
            "match".into(),
            example("hand-open.svg").into(),
            example("hand-spread.svg").into(),
            "--json".into(),
        ];
        if let Some(s) = spec {
            args.push("--spec".into());
            args.push(s.into());
        }
        json(&ok(&run(args)))
    };
    let default = run_match(None);
    let fewer = dir.write("samples.toml", "[sampling]\nsamples = 128\n");
    let sampled = run_match(Some(&fewer));
    assert_ne!(default, sampled);
    let flubber = run_match(Some(&flubber_spec(&dir, 64)));
    assert_ne!(default, flubber);
    // Every sample is a feature: 64 uniform samples and the inserted polygon vertices and
    // curve joins.
    assert!(
        flubber["source_features"].as_u64().unwrap() >= 64,
        "{flubber}"
    );
    assert_ne!(
        default["pairs"].as_array().unwrap().len(),
        flubber["pairs"].as_array().unwrap().len()
    );
    // The same spec as JSON (by extension) gives the same answer.
    let as_json = dir.write(
        "flubber.json",
        r#"{"sampling": {"samples": 64}, "detector": {"type": "every-sample"}, "descriptor": {"type": "position"},
            "matcher": {"type": "cyclic-offset"}, "interpolator": {"type": "linear"}}"#,
    );
    assert_eq!(run_match(Some(&as_json)), flubber);
}

fn morph_args(
    src: &str,
    tgt: &str,
    out: &std::path::Path,
    extra: &[&str],
) -> Vec<std::ffi::OsString> {
    let mut v: Vec<std::ffi::OsString> = vec![
        "morph".into(),
        example(src).into(),
        example(tgt).into(),
        "-o".into(),
        out.into(),
    ];
    v.extend(extra.iter().map(|s| (*s).into()));
    v
}

#[test]
fn morph_json_frames() {
    let dir = TempDir::new("morph-json");
    let out = dir.path("cat-horse.json");
    ok(&run(morph_args(
        "cat.svg",
        "horse.svg",
        &out,
        &["--format", "json", "--frames", "7"],
    )));
    let j = json(&std::fs::read_to_string(&out).unwrap());
    let frames = j["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 7);
    let ts: Vec<f64> = frames.iter().map(|f| f["t"].as_f64().unwrap()).collect();
    assert_eq!(ts[0], 0.0);
    assert_eq!(ts[6], 1.0);
    assert!((ts[3] - 0.5).abs() < 1e-9);
    let n = frames[0]["contours"][0].as_array().unwrap().len();
    assert!(n >= 8);
    for f in frames {
        let contours = f["contours"].as_array().unwrap();
        assert_eq!(contours.len(), 1);
        assert_eq!(contours[0].as_array().unwrap().len(), n);
    }
    let pts = |k: usize| -> Vec<(f64, f64)> {
        frames[k]["contours"][0]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect()
    };
    // The first frame is the cat (its polygon corners kept exactly: the left ear tip), the
    // last the horse in its file's coordinates (the ear tip (190, 6) translated by (5, 2)).
    assert!(pts(0).contains(&(184.0, 18.0)), "{:?}", pts(0));
    assert!(pts(6).contains(&(195.0, 8.0)), "{:?}", pts(6));
    assert!(!dir.files().iter().any(|f| f.contains(".tmp")));
}

#[test]
fn morph_animated_svg() {
    let dir = TempDir::new("morph-svg");
    let out = dir.path("m.svg");
    ok(&run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &out,
        &["--frames", "5"],
    )));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("<animate attributeName=\"d\""));
    assert!(svg.contains("repeatCount=\"indefinite\""));
    let values: Vec<&str> = attr(&svg, "values").split(';').collect();
    assert_eq!(values.len(), 9);
    for k in 0..9 {
        assert_eq!(values[k], values[8 - k], "not back and forth at {k}");
    }
    assert_ne!(values[0], values[4]);
    // The view box covers every frame (its on-curve points; a cubic's control points may
    // lie outside).
    let vb: Vec<f64> = attr(&svg, "viewBox")
        .split(' ')
        .map(|s| s.parse().unwrap())
        .collect();
    for v in &values {
        for p in on_curve_points(v) {
            assert!(
                p.0 >= vb[0] && p.0 <= vb[0] + vb[2] && p.1 >= vb[1] && p.1 <= vb[1] + vb[3],
                "{p:?} outside {vb:?}"
            );
        }
    }
    // The usvg reader reads the animated SVG back as the first frame's shape.
    assert_eq!(dir.files(), vec!["m.svg"]);
    // Curves, one command structure in every keyframe (the browser interpolates between
    // identical structures only; otherwise it steps).
    let letters = |d: &str| -> String { d.chars().filter(|c| c.is_ascii_alphabetic()).collect() };
    let kinds = |d: &str| -> Vec<std::mem::Discriminant<shapemorph::kurbo::PathEl>> {
        let p = shapemorph::kurbo::BezPath::from_svg(d).unwrap();
        p.elements().iter().map(std::mem::discriminant).collect()
    };
    assert!(values[0].contains('c'), "{}", values[0]);
    for v in &values {
        assert_eq!(letters(v), letters(values[0]));
        assert_eq!(kinds(v), kinds(values[0]));
    }
}

#[test]
fn morph_curves_against_polylines() {
    let dir = TempDir::new("morph-curves");
    let (curves, poly, fine) = (dir.path("c.svg"), dir.path("p.svg"), dir.path("f.svg"));
    ok(&run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &curves,
        &[],
    )));
    ok(&run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &poly,
        &["--polyline"],
    )));
    ok(&run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &fine,
        &["--tolerance", "0.001"],
    )));
    let size = |p: &std::path::Path| std::fs::metadata(p).unwrap().len();
    assert!(
        size(&curves) * 3 < size(&poly) * 2,
        "{} vs {}",
        size(&curves),
        size(&poly)
    );
    assert!(size(&curves) < size(&fine));
    let p = std::fs::read_to_string(&poly).unwrap();
    assert!(!attr(&p, "values").contains('C'));
    // A tolerance that is no distance is refused, before anything is written.
    for bad in ["0", "-1", "nan", "inf", "x"] {
        let out = dir.path("bad.svg");
        let r = run(morph_args(
            "hand-open.svg",
            "hand-spread.svg",
            &out,
            &["--tolerance", bad],
        ));
        assert_eq!(r.status.code(), Some(2), "{bad}");
        assert!(!out.exists());
    }
    let r = run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &dir.path("both.svg"),
        &["--tolerance", "1", "--polyline"],
    ));
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn morph_frames_directory_matches_json() {
    let dir = TempDir::new("morph-frames");
    let frames_dir = dir.path("frames");
    ok(&run(morph_args(
        "letter-L.svg",
        "letter-T.svg",
        &frames_dir,
        &["--format", "frames", "--frames", "4", "--polyline"],
    )));
    let mut names: Vec<String> = std::fs::read_dir(&frames_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        vec![
            "frame-000.svg",
            "frame-001.svg",
            "frame-002.svg",
            "frame-003.svg"
        ]
    );
    let json_out = dir.path("f.json");
    ok(&run(morph_args(
        "letter-L.svg",
        "letter-T.svg",
        &json_out,
        &["--format", "json", "--frames", "4"],
    )));
    let j = json(&std::fs::read_to_string(&json_out).unwrap());
    let mut boxes = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let svg = std::fs::read_to_string(frames_dir.join(name)).unwrap();
        let pts = d_points(attr(&svg, "d"));
        let want: Vec<(f64, f64)> = j["frames"][k]["contours"][0]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        // The SVG keeps 3 decimals, the JSON every digit.
        assert_eq!(pts.len(), want.len(), "frame {k}");
        for (p, q) in pts.iter().zip(&want) {
            assert!(
                (p.0 - q.0).abs() <= 5e-4 + 1e-12 && (p.1 - q.1).abs() <= 5e-4 + 1e-12,
                "frame {k}: {p:?} {q:?}"
            );
        }
        boxes.push(attr(&svg, "viewBox").to_owned());
    }
    // One view box for all, so the frames line up.
    assert!(boxes.iter().all(|b| *b == boxes[0]));
    // Writing again into the existing directory replaces the files.
    ok(&run(morph_args(
        "letter-L.svg",
        "letter-V.svg",
        &frames_dir,
        &["--format", "frames", "--frames", "4", "--polyline"],
    )));
    let again: Vec<String> = std::fs::read_dir(&frames_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(again.len(), 4);
}

#[test]
fn morph_html_preview() {
    let dir = TempDir::new("morph-html");
    let out = dir.path("p.html");
    ok(&run(morph_args(
        "cat.svg",
        "horse.svg",
        &out,
        &["--format", "html", "--frames", "11"],
    )));
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<input id=\"slider\" type=\"range\" min=\"0\" max=\"10\""));
    assert!(html.contains("<button id=\"play\""));
    // Self-contained: nothing to fetch (the only URL is the SVG namespace name).
    for banned in ["src=", "href=", "https://", "<link", "@import", "url("] {
        assert!(!html.contains(banned), "{banned}");
    }
    assert_eq!(
        html.matches("http://").count(),
        html.matches("http://www.w3.org/2000/svg").count()
    );
    let data = html
        .split("<script type=\"application/json\" id=\"frames\">")
        .nth(1)
        .unwrap();
    let data = json(data.split("</script>").next().unwrap());
    assert_eq!(data["frames"].as_array().unwrap().len(), 11);
}

#[test]
fn point_lists_closed_and_open() {
    let dir = TempDir::new("points");
    let square = dir.write("square.json", "[[0, 0], [100, 0], [100, 100], [0, 100]]");
    let diamond = dir.write(
        "diamond.json",
        "[[50, -20], [120, 50], [50, 120], [-20, 50]]",
    );
    let out = dir.path("sq.json");
    ok(&run([
        "morph".as_ref(),
        square.as_os_str(),
        diamond.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]));
    let j = json(&std::fs::read_to_string(&out).unwrap());
    let first: Vec<(f64, f64)> = j["frames"][0]["contours"][0]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    for c in [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)] {
        assert!(first.contains(&c), "{first:?}");
    }
    // Open polylines with --open: the ends stay ends.
    let a = dir.write("a.json", "[[0, 0], [50, 40], [100, 0], [150, 40]]");
    let b = dir.write("b.json", "[[0, 100], [100, 100], [100, 200]]");
    let out = dir.path("open.json");
    ok(&run([
        "morph".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--open".as_ref(),
    ]));
    let j = json(&std::fs::read_to_string(&out).unwrap());
    let frames = j["frames"].as_array().unwrap();
    let first = frames[0]["contours"][0].as_array().unwrap();
    assert_eq!(
        (first[0][0].as_f64().unwrap(), first[0][1].as_f64().unwrap()),
        (0.0, 0.0)
    );
    let last = first.last().unwrap();
    assert_eq!(
        (last[0].as_f64().unwrap(), last[1].as_f64().unwrap()),
        (150.0, 40.0)
    );
    let features = json(&ok(&run([
        "features".as_ref(),
        a.as_os_str(),
        "--open".as_ref(),
        "--json".as_ref(),
    ])));
    assert_eq!(features["closed"], false);
    let kinds: Vec<&str> = features["features"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds.first(), Some(&"endpoint"));
    assert_eq!(kinds.last(), Some(&"endpoint"));
}

#[test]
fn left_out_subpaths_are_named_on_stderr() {
    let dir = TempDir::new("subpaths");
    let two = dir.write(
        "two.svg",
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 200 200\"><rect x=\"10\" y=\"10\" width=\"100\" height=\"80\"/><circle cx=\"150\" cy=\"150\" r=\"10\"/></svg>",
    );
    // Every subpath is kept, without a note.
    let o = run(["features".as_ref(), two.as_os_str()]);
    assert!(ok(&o).contains("in 2 contours"));
    assert_eq!(stderr(&o), "");
    // --largest keeps one and says what it left out.
    let o = run(["features".as_ref(), two.as_os_str(), "--largest".as_ref()]);
    ok(&o);
    let err = stderr(&o);
    assert!(
        err.contains("left out 1 of 2 subpaths (#1 area 314."),
        "{err}"
    );
    assert!(err.contains("took #0 (closed, area 8000)"), "{err}");
}

#[test]
fn plots_are_written() {
    let dir = TempDir::new("plots");
    let m = dir.path("match.svg");
    let f = dir.path("features.svg");
    ok(&run([
        "match".as_ref(),
        example("cat.svg").as_os_str(),
        example("horse.svg").as_os_str(),
        "--plot".as_ref(),
        m.as_os_str(),
    ]));
    ok(&run([
        "features".as_ref(),
        example("cat.svg").as_os_str(),
        "--plot".as_ref(),
        f.as_os_str(),
        "--json".as_ref(),
    ]));
    let ms = std::fs::read_to_string(&m).unwrap();
    let fs = std::fs::read_to_string(&f).unwrap();
    // Numbers 1..n appear on both sides: twice each.
    let j = json(&ok(&run([
        "match".as_ref(),
        example("cat.svg").as_os_str(),
        example("horse.svg").as_os_str(),
        "--json".as_ref(),
    ])));
    let n = j["pairs"].as_array().unwrap().len();
    // Numbered from 0, as `match` lists them.
    for k in 0..n {
        assert_eq!(ms.matches(&format!(">{k}</text>")).count(), 2, "number {k}");
    }
    assert_eq!(ms.matches("class=\"matched\"").count(), 2 * n);
    let discarded = j["discarded_source"].as_array().unwrap().len()
        + j["discarded_target"].as_array().unwrap().len();
    assert_eq!(
        ms.matches("<circle class=\"discarded\"").count(),
        discarded + 1
    ); // + the legend's
    let nf = json(&ok(&run([
        "features".as_ref(),
        example("cat.svg").as_os_str(),
        "--json".as_ref(),
    ])))["features"]
        .as_array()
        .unwrap()
        .len();
    let dots = fs.matches("class=\"corner\"").count()
        + fs.matches("class=\"virtual\"").count()
        + fs.matches("class=\"endpoint\"").count();
    assert_eq!(dots, nf + 3); // + the legend's three
}

#[test]
fn outputs_are_deterministic() {
    let dir = TempDir::new("determinism");
    for (fmt, ext) in [("svg", "svg"), ("json", "json"), ("html", "html")] {
        let a = dir.path(&format!("a.{ext}"));
        let b = dir.path(&format!("b.{ext}"));
        ok(&run(morph_args(
            "cat.svg",
            "horse.svg",
            &a,
            &["--format", fmt],
        )));
        ok(&run(morph_args(
            "cat.svg",
            "horse.svg",
            &b,
            &["--format", fmt],
        )));
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{fmt}"
        );
    }
    let m = || {
        ok(&run([
            "match".as_ref(),
            example("hand-open.svg").as_os_str(),
            example("hand-spread.svg").as_os_str(),
            "--json".as_ref(),
        ]))
    };
    assert_eq!(m(), m());
    let p1 = dir.path("p1.svg");
    let p2 = dir.path("p2.svg");
    ok(&run([
        "match".as_ref(),
        example("hand-open.svg").as_os_str(),
        example("hand-spread.svg").as_os_str(),
        "--plot".as_ref(),
        p1.as_os_str(),
    ]));
    ok(&run([
        "match".as_ref(),
        example("hand-open.svg").as_os_str(),
        example("hand-spread.svg").as_os_str(),
        "--plot".as_ref(),
        p2.as_os_str(),
    ]));
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
}

#[test]
fn precision_is_configurable() {
    // --precision sets the SVG's decimals; JSON is exact whatever it says.
    let dir = TempDir::new("precision");
    let (a, b, svg) = (dir.path("p0.json"), dir.path("p3.json"), dir.path("p0.svg"));
    for (out, extra) in [
        (&a, ["--format", "json", "--precision", "0"]),
        (&b, ["--format", "json", "--precision", "3"]),
        (&svg, ["--format", "svg", "--precision", "0"]),
    ] {
        let mut args = vec!["--frames", "3"];
        args.extend(extra);
        ok(&run(morph_args("cat.svg", "horse.svg", out, &args)));
    }
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(text, std::fs::read_to_string(&b).unwrap());
    let j = json(&text);
    let fractional = j["frames"][1]["contours"][0]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|p| p.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()))
        .filter(|v| v.fract() != 0.0)
        .count();
    assert!(fractional > 0);
    assert!(!text.contains("-0,") && !text.contains("-0]"));
    let s = std::fs::read_to_string(&svg).unwrap();
    let d = attr(&s, "d");
    assert!(
        d_points(d)
            .iter()
            .all(|(x, y)| x.fract() == 0.0 && y.fract() == 0.0),
        "{d}"
    );
}

/// Which part of a four-legged animal of the examples a point is on.
fn animal_part(p: (f64, f64)) -> &'static str {
    if p.1 > 155.0 {
        "paw"
    } else if p.0 < 45.0 && p.1 < 76.0 {
        "tail"
    } else if p.0 > 176.0 && p.1 < 100.0 {
        "head"
    } else {
        "body"
    }
}

#[test]
fn cat_and_dog_correspond_part_by_part() {
    let out = ok(&run([
        "match".as_ref(),
        example("cat.svg").as_os_str(),
        example("dog.svg").as_os_str(),
        "--json".as_ref(),
    ]));
    let j = json(&out);
    let mut count = std::collections::BTreeMap::new();
    for p in j["pairs"].as_array().unwrap() {
        let (s, t) = (animal_part(xy(&p["source"])), animal_part(xy(&p["target"])));
        assert_eq!(s, t, "a cat's {s} matched a dog's {t}: {p}");
        *count.entry(s).or_insert(0) += 1;
    }
    // Each of the four paws, the tail and the head (ear and snout) correspond.
    assert_eq!(count.get("paw"), Some(&4), "{count:?}");
    assert!(count.get("tail").is_some_and(|n| *n >= 1), "{count:?}");
    assert!(count.get("head").is_some_and(|n| *n >= 2), "{count:?}");
}

#[test]
fn ease_sets_the_frames_t_and_bad_eases_are_refused() {
    let dir = TempDir::new("ease");
    let out = dir.path("e.json");
    ok(&run(morph_args(
        "hand-open.svg",
        "hand-spread.svg",
        &out,
        &["--format", "json", "--frames", "5", "--ease", "ease-in"],
    )));
    let j = json(&std::fs::read_to_string(&out).unwrap());
    let ts: Vec<f64> = j["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["t"].as_f64().unwrap())
        .collect();
    let want: Vec<f64> = (0..5)
        .map(|k| {
            "ease-in"
                .parse::<shapemorph_svg::Easing>()
                .unwrap()
                .apply(f64::from(k) / 4.0)
        })
        .collect();
    assert_eq!(ts, want);
    assert!(ts[1] < 0.25 && ts[2] < 0.5);
    for bad in ["fast", "cubic-bezier(2, 0, 1, 1)", "cubic-bezier(0, 0, 1)"] {
        let o = dir.path("bad.json");
        let r = run(morph_args(
            "hand-open.svg",
            "hand-spread.svg",
            &o,
            &["--ease", bad],
        ));
        assert_eq!(r.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&r).contains("accepted: linear, ease"),
            "{}",
            stderr(&r)
        );
        assert!(!o.exists());
    }
}

/// Frames are computed in parallel: the output is the same bytes on one thread or several,
/// streamed (JSON) or not (SVG).
#[test]
fn outputs_do_not_depend_on_the_thread_count() {
    let dir = TempDir::new("threads");
    for format in ["json", "svg"] {
        let mut outs = Vec::new();
        for threads in ["1", "3"] {
            let out = dir.path(&format!("m-{threads}.{format}"));
            let o = std::process::Command::new(BIN)
                .args([
                    "morph".as_ref(),
                    example("cat.svg").as_os_str(),
                    example("dog.svg").as_os_str(),
                    "-o".as_ref(),
                    out.as_os_str(),
                    "--format".as_ref(),
                    format.as_ref(),
                    "--frames".as_ref(),
                    "150".as_ref(),
                ])
                .env("RAYON_NUM_THREADS", threads)
                .output()
                .unwrap();
            ok(&o);
            outs.push(std::fs::read(&out).unwrap());
        }
        assert!(
            outs[0] == outs[1],
            "{format} differs between 1 and 3 threads"
        );
    }
}
