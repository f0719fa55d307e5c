//! A small rounded view of a few frames, to notice any change of the numbers.

use std::fmt::Write;

use kurbo::Point;
use shapemorph_core::PathInterpolator;
use shapemorph_fixtures as fixtures;
// Linked for its typetag registration (the stage is built from its spec).
use shapemorph_intrinsic as _;

fn round(x: f64) -> f64 {
    let r = (x * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

fn view(name: &str, a: &[Point], b: &[Point], closed: bool, spec: &str) -> String {
    let stage: Box<dyn PathInterpolator> = serde_json::from_str(spec).unwrap();
    let i = stage.prepare(a, b, closed).unwrap();
    let mut s = format!("{name} ({spec})\n");
    let mut out = Vec::new();
    for t in [0.25, 0.5, 0.75] {
        i.frame_into(t, &mut out);
        let pts: Vec<String> = out
            .iter()
            .map(|p| format!("({}, {})", round(p.x), round(p.y)))
            .collect();
        writeln!(s, "t={t}: {}", pts.join(" ")).unwrap();
    }
    s
}

#[test]
fn frames_snapshot() {
    let l = fixtures::l_shape();
    let square = fixtures::subdivide_edges(&fixtures::square(60.0), 2, 1);
    assert_eq!(l.len(), square.len());
    let arc_a: Vec<Point> = (0..5)
        .map(|k| Point::new(10.0 * f64::from(k), 0.0))
        .collect();
    let arc_b: Vec<Point> = (0..5)
        .map(|k| {
            let a = 0.6 * f64::from(k);
            Point::new(20.0 * a.sin(), 20.0 - 20.0 * a.cos())
        })
        .collect();
    let mut text = String::new();
    text += &view(
        "l_shape -> square",
        &l,
        &square,
        true,
        r#"{"type": "intrinsic"}"#,
    );
    text += &view(
        "l_shape -> square",
        &l,
        &square,
        true,
        r#"{"type": "intrinsic", "anchor": "first-vertex"}"#,
    );
    text += &view(
        "line -> arc (open)",
        &arc_a,
        &arc_b,
        false,
        r#"{"type": "intrinsic"}"#,
    );
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../../snapshots/intrinsic");
    settings.bind(|| insta::assert_snapshot!("frames", text));
}
