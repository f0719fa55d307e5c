//! The command line on shapes of several contours: every subpath in, every contour out,
//! `--pair`, `--largest`, and the JSON outputs (snapshots).

mod common;

use common::*;
use serde_json::Value;

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path("../../../snapshots/cli");
    s.set_prepend_module_to_snapshot(false);
    s
}

/// A square ring (a square with a square hole running the other way) and a plate with two
/// round holes, as SVG; a three-contour JSON list.
const RING: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><path d="M10 10 H90 V90 H10 Z M30 30 V70 H70 V30 Z"/></svg>"#;
const PLATE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 120 100"><path fill-rule="evenodd" d="M10 20 H110 V80 H10 Z M25 50 A10 10 0 1 0 45 50 A10 10 0 1 0 25 50 Z M75 50 A12 12 0 1 0 99 50 A12 12 0 1 0 75 50 Z"/></svg>"#;
const THREE: &str = "[[[0, 0], [100, 0], [100, 60], [0, 60]], [[10, 10], [10, 30], [30, 30], [30, 10]], [[60, 10], [60, 40], [90, 40], [90, 10]]]";

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap()
}

/// The JSON with every number rounded to 4 decimals (the snapshot view).
fn rounded(v: &Value) -> String {
    fn walk(v: &Value) -> Value {
        match v {
            Value::Number(n) if n.is_f64() => {
                let x = (n.as_f64().unwrap() * 1e4).round() / 1e4;
                serde_json::json!(if x == 0.0 { 0.0 } else { x })
            }
            Value::Array(a) => Value::Array(a.iter().map(walk).collect()),
            Value::Object(o) => {
                Value::Object(o.iter().map(|(k, x)| (k.clone(), walk(x))).collect())
            }
            other => other.clone(),
        }
    }
    serde_json::to_string_pretty(&walk(v)).unwrap()
}

#[test]
fn morph_writes_every_contour_in_every_frame() {
    let dir = TempDir::new("shapes-morph");
    let a = dir.write("ring.svg", RING);
    let b = dir.write("plate.svg", PLATE);
    let out = dir.path("m.json");
    let o = run([
        "morph".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--frames".as_ref(),
        "5".as_ref(),
    ]);
    ok(&o);
    assert_eq!(stderr(&o), "", "no note about subpaths any more");
    let v = json(&std::fs::read_to_string(&out).unwrap());
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 5);
    let counts = |f: &Value| -> Vec<usize> {
        f["contours"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_array().unwrap().len())
            .collect()
    };
    // The ring's 2 contours, and one of the plate's holes that grows from a point.
    let c0 = counts(&frames[0]);
    assert_eq!(c0.len(), 3);
    for f in frames {
        assert_eq!(counts(f), c0);
    }
    // Frame 0 holds the ring's outline first, as given.
    let first = &frames[0]["contours"][0];
    assert_eq!(
        (first[0][0].as_f64(), first[0][1].as_f64()),
        (Some(10.0), Some(10.0))
    );
    // The animated SVG: every keyframe has the same commands, and the evenodd fill is not
    // the source's (the ring is nonzero).
    let svg_out = dir.path("m.svg");
    ok(&run([
        "morph".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "-o".as_ref(),
        svg_out.as_os_str(),
    ]));
    let svg = std::fs::read_to_string(&svg_out).unwrap();
    let values = svg
        .split("values=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let shapes: Vec<String> = values
        .split(';')
        .map(|d| d.chars().filter(|c| c.is_ascii_alphabetic()).collect())
        .collect();
    assert!(
        shapes.iter().all(|s| *s == shapes[0]),
        "command structure changes"
    );
    assert_eq!(shapes[0].matches('M').count(), 3);
    assert!(!svg.contains("evenodd"));
    // From the evenodd plate, the frames keep its rule.
    let back = dir.path("back.svg");
    ok(&run([
        "morph".as_ref(),
        b.as_os_str(),
        a.as_os_str(),
        "-o".as_ref(),
        back.as_os_str(),
    ]));
    assert!(std::fs::read_to_string(&back)
        .unwrap()
        .contains("fill-rule=\"evenodd\""));
}

#[test]
fn match_and_features_json_per_contour() {
    let dir = TempDir::new("shapes-json");
    let a = dir.write("ring.svg", RING);
    let b = dir.write("plate.svg", PLATE);
    let out = ok(&run([
        "match".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "--json".as_ref(),
    ]));
    let v = json(&out);
    let contours = v["contours"].as_array().unwrap();
    assert_eq!(contours.len(), 3);
    assert_eq!(contours[0]["source"], 0);
    assert_eq!(contours[0]["target"], 0);
    assert_eq!(contours[1]["source"], 1);
    assert!(contours[2]["source"].is_null());
    // The flat list is every contour pair's pairs, in order.
    let flat: Vec<&Value> = contours
        .iter()
        .flat_map(|c| c["pairs"].as_array().unwrap())
        .collect();
    assert_eq!(
        flat,
        v["pairs"].as_array().unwrap().iter().collect::<Vec<_>>()
    );
    for p in v["pairs"].as_array().unwrap() {
        assert!(p["source"]["contour"].is_u64() && p["target"]["contour"].is_u64());
    }
    settings().bind(|| insta::assert_snapshot!("shapes-match-ring-plate", rounded(&v)));
    let feats = ok(&run([
        "features".as_ref(),
        b.as_os_str(),
        "--json".as_ref(),
    ]));
    let f = json(&feats);
    let kinds: Vec<(bool, Option<u64>)> = f["contours"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["hole"].as_bool().unwrap(), c["parent"].as_u64()))
        .collect();
    assert_eq!(kinds, vec![(false, None), (true, Some(0)), (true, Some(0))]);
    let by_contour: Vec<u64> = f["features"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["contour"].as_u64().unwrap())
        .collect();
    assert!(by_contour.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(by_contour.last(), Some(&2));
    settings().bind(|| insta::assert_snapshot!("shapes-features-plate", rounded(&f)));
}

#[test]
fn json_lists_of_contours_and_pairs_override() {
    let dir = TempDir::new("shapes-pairs");
    let a = dir.write("three.json", THREE);
    let b = dir.write("ring.svg", RING);
    let m = |extra: &[&str]| {
        let mut args: Vec<std::ffi::OsString> = vec![
            "match".into(),
            a.clone().into(),
            b.clone().into(),
            "--json".into(),
        ];
        args.extend(extra.iter().map(Into::into));
        run(args)
    };
    let v = json(&ok(&m(&[])));
    let pairs: Vec<(Value, Value)> = v["contours"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["source"].clone(), c["target"].clone()))
        .collect();
    // The outlines pair; of the two holes, one pairs with the ring's hole.
    assert_eq!(pairs[0], (Value::from(0), Value::from(0)));
    assert_eq!(pairs.len(), 3);
    // Forced: the small hole pairs with the ring's hole, the large one has no partner.
    let v = json(&ok(&m(&["--pair", "1=1,2=-"])));
    let c = v["contours"].as_array().unwrap();
    assert_eq!(
        (c[1]["source"].clone(), c[1]["target"].clone()),
        (Value::from(1), Value::from(1))
    );
    assert!(c[2]["target"].is_null());
    // Bad overrides: exit 2 with a clear message.
    for (arg, needle) in [
        ("5=0", "source contour 5 does not exist"),
        ("0=0,1=0", "target contour 0 is named twice"),
        ("0=x", "is not a contour index"),
    ] {
        let o = m(&["--pair", arg]);
        assert_eq!(o.status.code(), Some(2), "{arg}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{arg}: {}", stderr(&o));
        // No spec was given: the message does not say the spec is invalid.
        assert!(
            !stderr(&o).contains("invalid spec"),
            "{arg}: {}",
            stderr(&o)
        );
    }
    // --largest: one contour each, as before.
    let v = json(&ok(&m(&["--largest"])));
    assert_eq!(v["contours"].as_array().unwrap().len(), 1);
}

#[test]
fn bad_shapes_are_exit_2_without_output() {
    let dir = TempDir::new("shapes-bad");
    let good = dir.write("ring.svg", RING);
    for (name, text, needle) in [
        (
            "degenerate.svg",
            r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M10 10 L10 10 Z M5 5 L5 5"/></svg>"#,
            "not a usable contour",
        ),
        (
            "mixed.json",
            "[[[0, 0], [9, 0], [0, 9]], [1, 2]]",
            "contour 1",
        ),
        (
            "nan.json",
            "[[[0, 0], [9, 0], [0, 9]], [[1, 1], [NaN, 3], [3, 1]]]",
            "contour 1, point 1",
        ),
        ("empty.json", "[[], []]", "empty"),
    ] {
        let src = dir.write(name, text);
        let out = dir.path("out.svg");
        let o = run([
            "morph".as_ref(),
            src.as_os_str(),
            good.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{name}: {}", stderr(&o));
        assert!(!out.exists(), "{name}: output written");
    }
    // A degenerate subpath beside a good one is left out with a note.
    let src = dir.write(
        "one-bad.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M10 10 H90 V90 H10 Z M5 5 L5 5 Z"/></svg>"#,
    );
    let o = run(["features".as_ref(), src.as_os_str()]);
    ok(&o);
    assert!(
        stderr(&o).contains("left out 1 degenerate subpath of 2"),
        "{}",
        stderr(&o)
    );
}
