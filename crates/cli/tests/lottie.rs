//! The Lottie output played for real: lottie-web (from the npm registry, installed by
//! `.ci/run` into `tests/lottie/node_modules`) loads the file in headless Chromium, seeks to
//! the middle of the animation, and the path it draws is checked against the exact frame at
//! t = 0.5 (from `--format json`), both ways, and its fill against the inputs' colours.
//! Skipped, with a message, where Chromium or lottie-web is not installed.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use shapemorph::kurbo::{Affine, BezPath, Line, ParamCurveNearest, Point};

fn lottie_web() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/lottie/node_modules/lottie-web/build/player/lottie.min.js")
}

/// The paths lottie-web drew for `anim` at frame `at`: each path's `d`, already mapped to the
/// composition's coordinates, and its fill attribute.
fn drawn(dir: &TempDir, anim: &str, at: f64) -> Vec<(BezPath, String)> {
    let page = dir.path("player.html");
    let html = format!(
        r#"<!doctype html><html><body><div id="anim" style="width:400px;height:400px"></div>
<script src="file://{player}"></script>
<script>
const anim = lottie.loadAnimation({{container: document.getElementById('anim'), renderer: 'svg',
  loop: false, autoplay: false, animationData: {anim}}});
anim.addEventListener('DOMLoaded', () => {{
  anim.goToAndStop({at}, true);
  const svg = document.querySelector('#anim svg');
  const out = [];
  for (const p of svg.querySelectorAll('path')) {{
    if (p.closest('clipPath, mask, defs')) continue;
    const m = svg.getScreenCTM().inverse().multiply(p.getScreenCTM());
    out.push({{d: p.getAttribute('d'), m: [m.a, m.b, m.c, m.d, m.e, m.f], fill: p.getAttribute('fill') || ''}});
  }}
  const pre = document.createElement('pre');
  pre.id = 'drawn';
  pre.textContent = JSON.stringify({{frame: anim.currentFrame, paths: out}});
  document.body.appendChild(pre);
}});
</script></body></html>"#,
        player = lottie_web().display(),
    );
    std::fs::write(&page, html).unwrap();
    let dom = dump_dom_after(&page, "", &dir.path("profile"), Some(5000));
    let text = dom
        .split("<pre id=\"drawn\">")
        .nth(1)
        .unwrap_or_else(|| panic!("lottie-web did not draw (no #drawn in the DOM): {dom}"))
        .split("</pre>")
        .next()
        .unwrap()
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["frame"].as_f64(), Some(at), "lottie-web did not seek");
    v["paths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let d = p["d"].as_str().unwrap();
            let m: Vec<f64> = p["m"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let path = BezPath::from_svg(d.trim()).unwrap_or_else(|e| {
                panic!("lottie-web drew path data kurbo cannot read ({e}): {d}")
            });
            let m = Affine::new([m[0], m[1], m[2], m[3], m[4], m[5]]);
            (m * path, p["fill"].as_str().unwrap().to_owned())
        })
        .collect()
}

/// The largest distance from any point of `a` to the nearest segment of `b`.
fn one_way(a: &[Point], b: &[Line]) -> f64 {
    a.iter()
        .map(|p| {
            b.iter()
                .map(|l| l.nearest(*p, 1e-12).distance_sq.sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn polyline_segments(contours: &[Vec<Point>]) -> Vec<Line> {
    contours
        .iter()
        .flat_map(|c| (0..c.len()).map(move |k| Line::new(c[k], c[(k + 1) % c.len()])))
        .collect()
}

fn check(src: &str, tgt: &str, expect_fill: Option<&str>) {
    let dir = TempDir::new("lottie");
    let anim = dir.path("anim.json");
    let json = dir.path("frames.json");
    for (out, format) in [(&anim, "lottie"), (&json, "json")] {
        ok(&run([
            "morph".as_ref(),
            example(src).as_os_str(),
            example(tgt).as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
            "--format".as_ref(),
            format.as_ref(),
            "--frames".as_ref(),
            "11".as_ref(),
        ]));
    }
    let text = std::fs::read_to_string(&anim).unwrap();
    let lottie: serde_json::Value = serde_json::from_str(&text).unwrap();
    let frames: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    // The exact frame at t = 0.5: frame 5 of 11.
    let mid = &frames["frames"][5];
    assert_eq!(mid["t"], 0.5);
    let exact: Vec<Vec<Point>> = mid["contours"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            c.as_array()
                .unwrap()
                .iter()
                .map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                .collect()
        })
        .collect();
    // Composition to input units: the layer's anchor and scale.
    let ks = &lottie["layers"][0]["ks"];
    let anchor = Point::new(
        ks["a"]["k"][0].as_f64().unwrap(),
        ks["a"]["k"][1].as_f64().unwrap(),
    );
    let scale = ks["s"]["k"][0].as_f64().unwrap() / 100.0;
    let to_input = Affine::translate(anchor.to_vec2()) * Affine::scale(1.0 / scale);
    let half = lottie["op"].as_f64().unwrap() / 2.0;

    let paths = drawn(&dir, &text, half);
    assert!(!paths.is_empty(), "lottie-web drew no path");
    let filled: Vec<&(BezPath, String)> = paths.iter().filter(|(_, f)| f != "none").collect();
    let (path, fill) = filled
        .first()
        .copied()
        .unwrap_or_else(|| panic!("no filled path among {paths:?}"));
    if let Some(want) = expect_fill {
        assert_eq!(fill, want, "the fill at mid-animation");
    }
    let path = to_input * path.clone();
    assert!(
        path.elements()
            .iter()
            .any(|e| matches!(e, shapemorph::kurbo::PathEl::CurveTo(..))),
        "lottie-web drew no curve"
    );
    let subpaths = path
        .elements()
        .iter()
        .filter(|e| matches!(e, shapemorph::kurbo::PathEl::MoveTo(_)))
        .count();
    assert_eq!(subpaths, exact.len(), "one drawn subpath a contour");

    let all: Vec<Point> = exact.iter().flatten().copied().collect();
    let r = shapemorph::kurbo::Rect::from_points(all[0], all[0]);
    let bounds = all.iter().fold(r, |r, p| r.union_pt(*p));
    let diag = bounds.width().hypot(bounds.height());
    let mut flat: Vec<Vec<Point>> = Vec::new();
    shapemorph::kurbo::flatten(
        path.elements().iter().copied(),
        1e-5 * diag,
        |el| match el {
            shapemorph::kurbo::PathEl::MoveTo(p) => flat.push(vec![p]),
            shapemorph::kurbo::PathEl::LineTo(p) => flat.last_mut().unwrap().push(p),
            _ => {}
        },
    );
    let drawn_points: Vec<Point> = flat.iter().flatten().copied().collect();
    let to_exact = one_way(&drawn_points, &polyline_segments(&exact));
    let to_drawn = one_way(&all, &polyline_segments(&flat));
    // lottie-web keeps coordinates as float32: about 1e-7 of the drawing's size besides the
    // fit's tolerance (1e-3 of the diagonal).
    assert!(
        to_exact <= 2e-3 * diag && to_drawn <= 2e-3 * diag,
        "{src} -> {tgt}: drawn path {to_exact} from the exact frame, exact vertices {to_drawn} from the drawn path (diagonal {diag})"
    );
}

fn installed() -> bool {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: chromium not installed ({CHROMIUM} is absent)");
        return false;
    }
    if !lottie_web().exists() {
        println!(
            "skipped: lottie-web not installed ({} is absent; `npm ci --prefix crates/cli/tests/lottie` installs it)",
            lottie_web().display()
        );
        return false;
    }
    true
}

#[test]
fn lottie_web_draws_the_middle_frame() {
    if !installed() {
        return;
    }
    // #333333 to #8a5a2b: halfway is (94.5, 70.5, 47), which lottie-web writes rounded.
    check("cat.svg", "dog.svg", Some("rgb(94,70,47)"));
}

#[test]
fn lottie_web_draws_holes_and_parts() {
    if !installed() {
        return;
    }
    check("face.svg", "face-wink.svg", None);
    check("ring.svg", "ring-square.svg", None);
}
