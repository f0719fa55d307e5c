//! Snapshots of every writer on small hand-made inputs (independent of any pipeline stage).

use shapemorph::kurbo::{BezPath, Point};
use shapemorph::{FeatureKind, FeaturePoint};
use shapemorph_svg::{
    animated_svg, correspondence_plot, feature_plot, frame_svgs, frames_json, html_preview, lottie,
    Color, Frames, PlotShape, WriteOptions,
};

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path("../../../snapshots/svg");
    s.set_prepend_module_to_snapshot(false);
    s
}

/// A unit square growing into a 2x1 rectangle, with a wobble that needs rounding.
fn frames() -> Frames {
    Frames::uniform_single(3, true, |t| {
        let w = 1.0 + t + 1e-7;
        vec![
            Point::new(0.0, 0.0),
            Point::new(w, -1e-9),
            Point::new(w, 1.0 / 3.0),
            Point::new(0.0, 1.0),
        ]
    })
}

#[test]
fn morph_writers() {
    let f = frames();
    let o = WriteOptions::default();
    settings().bind(|| {
        insta::assert_snapshot!("animated", animated_svg(&f, &o));
        insta::assert_snapshot!("frame-1", frame_svgs(&f, &o)[1].clone());
        insta::assert_snapshot!("frames-json", frames_json(&f, &o));
        insta::assert_snapshot!("html", html_preview(&f, "square to rectangle", &o));
        insta::assert_snapshot!("lottie", pretty(&lottie(&f, "square to rectangle", &o)));
    });
    // Two decimals: the same structure, shorter numbers. Decimals count for a drawing a few
    // hundred units across; this one is about 2 across, so it keeps two more.
    let two = WriteOptions {
        precision: 2,
        ..o.clone()
    };
    let small = animated_svg(&f, &two);
    assert!(small.contains("M0 0l1.5 0 0 .3333-1.5 .6667z"), "{small}");
    let big = Frames::uniform_single(3, true, |t| {
        let w = 100.0 * (1.0 + t);
        vec![
            Point::new(0.0, 0.0),
            Point::new(w, 0.0),
            Point::new(w, 100.0 / 3.0),
            Point::new(0.0, 100.0),
        ]
    });
    let big = animated_svg(&big, &two);
    assert!(big.contains("M0 0l150 0 0 33.33-150 66.67z"), "{big}");
    // An open polyline is not filled.
    let open = Frames {
        closed: vec![false],
        ..f.clone()
    };
    let s = animated_svg(&open, &o);
    assert!(s.contains("fill=\"none\"") && !s.contains('z'));
}

fn feature(k: usize, kind: FeatureKind, x: f64, y: f64, s: f64) -> FeaturePoint {
    FeaturePoint {
        feature: k,
        kind,
        s,
        point: Point::new(x, y),
    }
}

#[test]
fn plots() {
    // A square and a house-shaped pentagon, with a curved side on the square.
    let mut square = BezPath::new();
    square.move_to((0.0, 0.0));
    square.line_to((100.0, 0.0));
    square.curve_to((120.0, 30.0), (120.0, 70.0), (100.0, 100.0));
    square.line_to((0.0, 100.0));
    square.close_path();
    let mut house = BezPath::new();
    for (i, p) in [
        (0.0, 40.0),
        (50.0, 0.0),
        (100.0, 40.0),
        (100.0, 120.0),
        (0.0, 120.0),
    ]
    .iter()
    .enumerate()
    {
        if i == 0 {
            house.move_to(*p);
        } else {
            house.line_to(*p);
        }
    }
    house.close_path();
    let sf = [
        feature(0, FeatureKind::Corner, 0.0, 0.0, 0.0),
        feature(1, FeatureKind::Corner, 100.0, 0.0, 0.23),
        feature(2, FeatureKind::Virtual, 115.0, 50.0, 0.38),
        feature(3, FeatureKind::Corner, 100.0, 100.0, 0.52),
        feature(4, FeatureKind::Corner, 0.0, 100.0, 0.76),
    ];
    let tf = [
        feature(0, FeatureKind::Corner, 0.0, 40.0, 0.0),
        feature(1, FeatureKind::Corner, 50.0, 0.0, 0.15),
        feature(2, FeatureKind::Corner, 100.0, 40.0, 0.3),
        feature(3, FeatureKind::Corner, 100.0, 120.0, 0.55),
        feature(4, FeatureKind::Corner, 0.0, 120.0, 0.8),
    ];
    let s = PlotShape {
        path: &square,
        features: &sf,
        label: "square.svg",
    };
    let t = PlotShape {
        path: &house,
        features: &tf,
        label: "house & co.svg",
    };
    let o = WriteOptions::default();
    let fp = feature_plot(&s, &o);
    let cp = correspondence_plot(&s, &t, &[(0, 0), (1, 2), (3, 3), (4, 4)], &o);
    assert_eq!(fp.matches("class=\"corner\"").count(), 4 + 1);
    assert_eq!(fp.matches("class=\"virtual\"").count(), 1 + 1);
    // Four pairs numbered 0..3 on both sides; the square's virtual feature and the house's
    // apex are discarded (plain dots, plus the legend's).
    for k in 0..4 {
        assert_eq!(cp.matches(&format!(">{k}</text>")).count(), 2);
    }
    assert_eq!(cp.matches("class=\"discarded\"").count(), 2 + 1);
    assert!(cp.contains("house &amp; co.svg"));
    // An open shape: its endpoints are squares.
    let mut line = BezPath::new();
    line.move_to((0.0, 0.0));
    line.line_to((10.0, 5.0));
    let ends = [
        feature(0, FeatureKind::Endpoint, 0.0, 0.0, 0.0),
        feature(1, FeatureKind::Endpoint, 10.0, 5.0, 1.0),
    ];
    let lp = feature_plot(
        &PlotShape {
            path: &line,
            features: &ends,
            label: "line",
        },
        &o,
    );
    assert_eq!(lp.matches("<rect class=\"endpoint\"").count(), 2 + 1);
    settings().bind(|| {
        insta::assert_snapshot!("feature-plot", fp);
        insta::assert_snapshot!("correspondence-plot", cp);
    });
}

/// A Lottie file for review: its bytes as written, with a line break before every shape
/// item and keyframe (after checking that it is JSON).
fn pretty(json: &str) -> String {
    let _: serde_json::Value = serde_json::from_str(json).expect("the Lottie file is JSON");
    json.replace("{\"ty\":", "\n{\"ty\":")
        .replace("{\"t\":", "\n  {\"t\":")
}

/// A circle of radius 1 around the origin growing into radius 2, as 4 cubics (the usual
/// quarter-circle arms), with colours: the curve keyframes, the closing curve's tangents, and
/// the fill going from red to half-transparent blue.
#[test]
fn lottie_keyframes_curves_and_fills() {
    const K: f64 = 0.5522847498307936;
    let circle = |r: f64| {
        let mut p = BezPath::new();
        p.move_to((r, 0.0));
        p.curve_to((r, K * r), (K * r, r), (0.0, r));
        p.curve_to((-K * r, r), (-r, K * r), (-r, 0.0));
        p.curve_to((-r, -K * r), (-K * r, -r), (0.0, -r));
        p.curve_to((K * r, -r), (r, -K * r), (r, 0.0));
        p.close_path();
        p
    };
    let polygon = |r: f64| {
        (0..16)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 16.0;
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect::<Vec<_>>()
    };
    let red = Color {
        red: 255,
        green: 0,
        blue: 0,
        alpha: 255,
    };
    let blue = Color {
        red: 0,
        green: 0,
        blue: 255,
        alpha: 128,
    };
    let f = Frames::uniform_single(3, true, |t| polygon(1.0 + t))
        .with_curves(vec![circle(1.0), circle(1.5), circle(2.0)])
        .with_fills([Some(red), Some(blue)]);
    let o = WriteOptions {
        duration: 0.5,
        ..WriteOptions::default()
    };
    let text = lottie(&f, "circles", &o);
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["op"], 30);
    let keys = json["layers"][0]["shapes"][0]["it"][0]["ks"]["k"]
        .as_array()
        .unwrap();
    assert_eq!(keys.len(), 3);
    let times: Vec<f64> = keys.iter().map(|k| k["t"].as_f64().unwrap()).collect();
    assert_eq!(times, [0.0, 15.0, 30.0]);
    // The middle keyframe: 4 vertices (the closing duplicate dropped), tangents relative.
    let mid = &keys[1]["s"][0];
    let pt = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let v: Vec<[f64; 2]> = mid["v"].as_array().unwrap().iter().map(pt).collect();
    let i: Vec<[f64; 2]> = mid["i"].as_array().unwrap().iter().map(pt).collect();
    let out: Vec<[f64; 2]> = mid["o"].as_array().unwrap().iter().map(pt).collect();
    assert_eq!(v, [[1.5, 0.0], [0.0, 1.5], [-1.5, 0.0], [0.0, -1.5]]);
    assert_eq!(out[0], [0.0, K * 1.5]);
    assert_eq!(i[1], [K * 1.5, 0.0]);
    // The closing curve arrives at (1.5, 0) from (1.5, -K 1.5).
    assert_eq!(i[0], [0.0, -K * 1.5]);
    assert_eq!(mid["c"], true);
    settings().bind(|| insta::assert_snapshot!("lottie-curves", pretty(&text)));
}
