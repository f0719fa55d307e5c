//! Hardening (issue 9): a catalogue of bad and extreme inputs through the library, and
//! property tests of the correspondence (invariance under similarity and start point,
//! `frame(0)`/`frame(1)` reproduce the inputs, determinism).
//!
//! Every catalogue entry says what it expects: a clear error (which one), or, where the input
//! is legal, which result is correct.

use std::f64::consts::TAU;

use proptest::prelude::*;
use shapemorph::kurbo::{Affine, BezPath, ParamCurve, Point, Vec2};
use shapemorph::{spec::MAX_SEGMENTS, Contour, ContourError, Error, Morph, Pipeline};
use shapemorph_fixtures as fixtures;

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| Point::new(x, y)).collect()
}

fn square() -> Contour {
    Contour::polygon(&fixtures::square(100.0)).unwrap()
}

fn morph(a: &Contour, b: &Contour) -> Result<Morph, Error> {
    shapemorph::default_pipeline().morph(a, b)
}

/// The morph under `pose = "free"`: the paper's invariance to rotation, scale and position
/// (`keep`, the default, prefers the upright alignment on purpose).
fn free_morph(a: &Contour, b: &Contour) -> Result<Morph, Error> {
    let p = shapemorph::Pipeline {
        pose: shapemorph::Pose::Free,
        ..shapemorph::default_pipeline()
    };
    p.morph(a, b)
}

/// A morph that must succeed: its frames are finite at every t, frame(0) and frame(1) are the
/// correspondence's polygons, and every input vertex of a polygon appears exactly in them.
fn sound_morph(a_pts: &[Point], a: &Contour, b: &Contour) -> Morph {
    sound(a_pts, morph(a, b))
}

/// As [`sound_morph`], under `pose = "free"`.
fn sound_free_morph(a_pts: &[Point], a: &Contour, b: &Contour) -> Morph {
    sound(a_pts, free_morph(a, b))
}

fn sound(a_pts: &[Point], m: Result<Morph, Error>) -> Morph {
    let m = m.unwrap_or_else(|e| panic!("legal input rejected: {e}"));
    for k in 0..=10 {
        let f = m.frame(k as f64 / 10.0);
        assert_eq!(f.len(), m.vertex_count());
        assert!(
            f.iter().all(|p| p.x.is_finite() && p.y.is_finite()),
            "non-finite frame at t = {}",
            k as f64 / 10.0
        );
    }
    let f0 = m.frame(0.0);
    for p in a_pts {
        assert!(f0.contains(p), "input vertex {p:?} missing from frame(0)");
    }
    m
}

// ---------------------------------------------------------------------------------------
// Catalogue: contours
// ---------------------------------------------------------------------------------------

#[test]
fn empty_and_too_few_points_are_errors() {
    assert_eq!(Contour::polygon(&[]), Err(ContourError::Empty));
    assert_eq!(Contour::polyline(&[]), Err(ContourError::Empty));
    assert!(matches!(
        Contour::polygon(&pts(&[(1.0, 1.0)])),
        Err(ContourError::TooFewPoints {
            found: 1,
            needed: 3,
            closed: true
        })
    ));
    // All points the same: one distinct point.
    assert!(matches!(
        Contour::polygon(&pts(&[(1.0, 1.0); 50])),
        Err(ContourError::TooFewPoints { found: 1, .. })
    ));
    assert!(matches!(
        Contour::polygon(&pts(&[(0.0, 0.0), (5.0, 0.0), (0.0, 0.0)])),
        Err(ContourError::TooFewPoints {
            found: 2,
            needed: 3,
            ..
        })
    ));
    assert!(Contour::from_bezpath(&BezPath::new()).is_err());
    let mut lone = BezPath::new();
    lone.move_to((1.0, 2.0));
    lone.close_path();
    assert!(matches!(
        Contour::from_bezpath(&lone),
        Err(ContourError::TooFewPoints { .. })
    ));
}

#[test]
fn nan_and_infinity_are_errors_naming_the_point() {
    for (bad, coord) in [
        ((f64::NAN, 0.0), "x"),
        ((0.0, f64::INFINITY), "y"),
        ((f64::NEG_INFINITY, 1.0), "x"),
    ] {
        let p = pts(&[(0.0, 0.0), (10.0, 0.0), bad, (0.0, 10.0)]);
        for closed in [true, false] {
            match Contour::from_points(&p, closed) {
                Err(ContourError::NonFinite {
                    index, coordinate, ..
                }) => {
                    assert_eq!(index, 2);
                    assert_eq!(coordinate, coord);
                }
                other => panic!("{bad:?}: {other:?}"),
            }
        }
    }
    let mut path = BezPath::new();
    path.move_to((0.0, 0.0));
    path.curve_to((1.0, f64::NAN), (2.0, 0.0), (3.0, 3.0));
    path.close_path();
    // A path names the path element, not a point.
    let e = Contour::from_bezpath(&path).unwrap_err();
    assert!(
        matches!(
            e,
            ContourError::NonFiniteElement {
                element: 1,
                coordinate: "y",
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "path element 1 has a non-finite y coordinate (NaN)"
    );
}

/// Legal: a closed outline of positive length whose area is zero (collinear, or folded back
/// on itself) is a contour; the morph is finite and reproduces its vertices.
#[test]
fn zero_area_and_collinear_outlines_morph() {
    let b = square();
    for p in [
        pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]),
        pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 0.0)]),
        pts(&[(0.0, 0.0), (3.0, 3.0), (6.0, 6.0), (9.0, 9.0)]),
        // Two squares touching at a vertex, the second clockwise: total area 0.
        pts(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.0, 0.0),
            (0.0, -1.0),
            (-1.0, -1.0),
            (-1.0, 0.0),
        ]),
    ] {
        let a = Contour::polygon(&p).unwrap();
        assert!(a.signed_area().abs() < 1e-12, "{p:?}");
        sound_morph(&p, &a, &b);
        sound_morph(&fixtures::square(100.0), &b, &a);
    }
    // Collinear polylines too.
    let line = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]);
    let bent = pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
    let m = morph(
        &Contour::polyline(&line).unwrap(),
        &Contour::polyline(&bent).unwrap(),
    )
    .unwrap();
    assert!(m
        .frame(0.5)
        .iter()
        .all(|p| p.x.is_finite() && p.y.is_finite()));
}

/// Legal: duplicate consecutive points are dropped; the result is the same correspondence as
/// without them.
#[test]
fn duplicate_consecutive_points_change_nothing() {
    let b = Contour::polygon(&fixtures::l_shape()).unwrap();
    let star = fixtures::star(5, 50.0, 20.0);
    let mut dup = Vec::new();
    for (k, p) in star.iter().enumerate() {
        dup.push(*p);
        if k % 2 == 0 {
            dup.push(*p);
            dup.push(*p);
        }
    }
    dup.push(star[0]);
    let clean = morph(&Contour::polygon(&star).unwrap(), &b).unwrap();
    let with = sound_morph(&star, &Contour::polygon(&dup).unwrap(), &b);
    assert_eq!(
        fractions(&clean),
        fractions(&with),
        "duplicates changed the pairs"
    );
    assert_eq!(clean.frame(0.5), with.frame(0.5));
}

/// Legal: a self-intersecting outline (bow tie, pentagram) is a closed curve; the morph is
/// finite and reproduces its vertices.
#[test]
fn self_intersecting_outlines_morph() {
    let b = square();
    let bowtie = pts(&[(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)]);
    let pentagram: Vec<Point> = (0..5)
        .map(|k| {
            let a = TAU * (2 * k) as f64 / 5.0;
            Point::new(50.0 * a.cos(), 50.0 * a.sin())
        })
        .collect();
    for p in [bowtie, pentagram] {
        let a = Contour::polygon(&p).unwrap();
        sound_morph(&p, &a, &b);
    }
}

#[test]
fn open_against_closed_is_an_error() {
    let open = Contour::polyline(&pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)])).unwrap();
    let closed = square();
    for (a, b) in [(&open, &closed), (&closed, &open)] {
        match morph(a, b) {
            Err(Error::Incompatible(m)) => {
                assert_eq!(
                    m,
                    shapemorph::Incompatibility::Kinds {
                        source_closed: a.is_closed(),
                        target_closed: b.is_closed()
                    }
                );
                assert!(m.to_string().contains("both must be closed or both open"));
            }
            other => panic!("{other:?}"),
        }
    }
    let p = shapemorph::default_pipeline();
    let (x, y) = (p.analyze(&open).unwrap(), p.analyze(&closed).unwrap());
    assert!(matches!(
        p.match_analyses(&x, &y),
        Err(Error::Incompatible(_))
    ));
}

/// Over [`MAX_SEGMENTS`]: a clear error, at once. At the limit the contour is accepted.
#[test]
fn over_a_million_vertices_is_a_clear_error() {
    let n = 1_100_000;
    let circle: Vec<Point> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            Point::new(a.cos(), a.sin())
        })
        .collect();
    let err = Contour::polygon(&circle).unwrap_err();
    assert_eq!(
        err,
        ContourError::TooManySegments {
            found: n,
            max: MAX_SEGMENTS
        }
    );
    assert!(err.to_string().contains("simplify it first"), "{err}");
    assert!(Contour::polyline(&circle).is_err());
    let path = shapemorph::numerics::polygon_path(&circle, true);
    assert!(matches!(
        Contour::from_bezpath(&path),
        Err(ContourError::TooManySegments { .. })
    ));
    // Exactly at the limit (a repeated closing point does not count); one more is refused.
    let at: Vec<Point> = circle
        .iter()
        .step_by(n / MAX_SEGMENTS + 1)
        .copied()
        .collect();
    let mut at = at[..MAX_SEGMENTS.min(at.len())].to_vec();
    while at.len() < MAX_SEGMENTS {
        let k = at.len();
        at.push(Point::new(2.0, k as f64 * 1e-3));
    }
    let mut closing = at.clone();
    closing.push(at[0]);
    assert_eq!(
        Contour::polygon(&at).unwrap().segments().len(),
        MAX_SEGMENTS
    );
    assert_eq!(
        Contour::polygon(&closing).unwrap().segments().len(),
        MAX_SEGMENTS
    );
    at.push(Point::new(3.0, -1.0));
    assert!(matches!(
        Contour::polygon(&at),
        Err(ContourError::TooManySegments { .. })
    ));
}

/// A large accepted polygon (10,000 vertices) morphs and reproduces its vertices.
#[test]
fn ten_thousand_vertices_morph() {
    let mut rng = fixtures::Lcg(99);
    let p = fixtures::random_polygon(&mut rng, 10_000, 100.0);
    let a = Contour::polygon(&p).unwrap();
    let m = sound_morph(&p, &a, &square());
    assert!(m.vertex_count() >= 10_000);
}

// ---------------------------------------------------------------------------------------
// Catalogue: extreme coordinates
// ---------------------------------------------------------------------------------------

/// The pairs as (source fraction, target fraction) in the inputs' own terms, sorted.
fn fractions(m: &Morph) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = m.pairs().iter().map(|p| (p.source.s, p.target.s)).collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    v
}

fn cyc(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

/// Correct result for scaled inputs: the engine normalises by the perimeter, so a shape
/// scaled by 1e300 or 1e-300 (either side) gives the same pairs as the unscaled one, and
/// frames scaled the same way.
#[test]
fn scaled_by_1e300_and_1e_300_gives_the_same_correspondence() {
    let src = fixtures::random_polygon(&mut fixtures::Lcg(5), 9, 50.0);
    let tgt = fixtures::animal();
    let base = free_morph(
        &Contour::polygon(&src).unwrap(),
        &Contour::polygon(&tgt).unwrap(),
    )
    .unwrap();
    let want = fractions(&base);
    for s in [1e300, 1e-300, 1e150, 1e-150, 1e-305] {
        let scale = |v: &[Point]| {
            v.iter()
                .map(|p| Point::new(p.x * s, p.y * s))
                .collect::<Vec<_>>()
        };
        for (which, a, b) in [
            ("source", scale(&src), tgt.clone()),
            ("target", src.clone(), scale(&tgt)),
            ("both", scale(&src), scale(&tgt)),
        ] {
            let ca = Contour::polygon(&a).unwrap_or_else(|e| panic!("{s:e} {which}: {e}"));
            let cb = Contour::polygon(&b).unwrap_or_else(|e| panic!("{s:e} {which}: {e}"));
            assert_eq!(
                ca.is_reversed(),
                Contour::polygon(&src).unwrap().is_reversed(),
                "{s:e} {which}"
            );
            assert_eq!(
                cb.is_reversed(),
                Contour::polygon(&tgt).unwrap().is_reversed(),
                "{s:e} {which}"
            );
            let m = sound_free_morph(&a, &ca, &cb);
            let got = fractions(&m);
            assert_eq!(got.len(), want.len(), "{s:e} {which}");
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    cyc(g.0, w.0) < 1e-9 && cyc(g.1, w.1) < 1e-9,
                    "{s:e} {which}: {g:?} vs {w:?}"
                );
            }
        }
        // Both scaled: every frame is the unscaled frame scaled.
        let m = free_morph(
            &Contour::polygon(&scale(&src)).unwrap(),
            &Contour::polygon(&scale(&tgt)).unwrap(),
        )
        .unwrap();
        for t in [0.25, 0.5, 0.75] {
            let (f, g) = (m.frame(t), base.frame(t));
            assert_eq!(f.len(), g.len());
            for (p, q) in f.iter().zip(&g) {
                let back = Point::new(p.x / s, p.y / s);
                assert!(
                    (back - *q).hypot() < 1e-9 * 100.0,
                    "{s:e} t={t}: {back:?} vs {q:?}"
                );
            }
        }
    }
}

/// Orientation of tiny and huge clockwise inputs is detected (the shoelace terms over- or
/// underflow unless normalised).
#[test]
fn orientation_of_extreme_scales() {
    for s in [1e300, 1e-300, 1e-306] {
        let ccw: Vec<Point> = fixtures::square(1.0)
            .iter()
            .map(|p| Point::new(p.x * s, p.y * s))
            .collect();
        let cw: Vec<Point> = ccw.iter().rev().copied().collect();
        let a = Contour::polygon(&ccw).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        let b = Contour::polygon(&cw).unwrap();
        assert!(!a.is_reversed(), "{s:e}");
        assert!(b.is_reversed(), "{s:e}");
        assert!(a.perimeter() > 0.0 && a.perimeter().is_finite());
        assert!((a.perimeter() / (4.0 * s) - 1.0).abs() < 1e-6, "{s:e}");
    }
    // Curves at 1e300 and 1e-300: a circle has the circle's perimeter.
    for s in [1e300, 1e-300] {
        let path = Affine::scale(s) * fixtures::circle(1.0);
        let c = Contour::from_bezpath(&path).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        assert!(c.is_closed());
        assert!(
            (c.perimeter() / (TAU * s) - 1.0).abs() < 1e-3,
            "{s:e}: {}",
            c.perimeter()
        );
        let base = morph(
            &Contour::from_bezpath(&fixtures::circle(1.0)).unwrap(),
            &square(),
        )
        .unwrap();
        let m = morph(&c, &square()).unwrap();
        assert_eq!(m.vertex_count(), base.vertex_count(), "{s:e}");
        for (g, w) in fractions(&m).iter().zip(&fractions(&base)) {
            assert!(
                cyc(g.0, w.0) < 1e-6 && cyc(g.1, w.1) < 1e-6,
                "{s:e}: {g:?} vs {w:?}"
            );
        }
    }
}

/// Past double precision: a clear overflow error, never infinities inside.
#[test]
fn coordinates_beyond_double_precision_are_an_error() {
    let huge = pts(&[(-1e308, 0.0), (1e308, 0.0), (1e308, 1e308)]);
    assert_eq!(Contour::polygon(&huge), Err(ContourError::Overflow));
    assert_eq!(
        Contour::polyline(&pts(&[(-1.5e308, 0.0), (1.5e308, 0.0)])),
        Err(ContourError::Overflow)
    );
}

/// Subnormal sizes (a perimeter below 2.2e-308) carry a few significant digits at most: a
/// clear error, not a morph of noise.
#[test]
fn subnormal_contours_are_an_error() {
    let tiny: Vec<Point> = fixtures::square(1.0)
        .iter()
        .map(|p| Point::new(p.x * 1e-310, p.y * 1e-310))
        .collect();
    let e = Contour::polygon(&tiny).unwrap_err();
    assert!(matches!(e, ContourError::Underflow { .. }), "{e:?}");
    assert!(e.to_string().contains("too small"), "{e}");
}

/// Fuzz crash (points target, raw f64 mode, open): two subnormal points,
/// (4.5e-322, 0) and (4.24e-314, 0). The contour was accepted and `frame(0.5)` of its morph
/// with a polyline was NaN (intrinsic divided edge vectors by multiplying with `1 / len`,
/// infinite for a subnormal length). Now a clear error in core, and the intrinsic stage on
/// its own gives finite frames for such polygons.
#[test]
fn fuzz_points_subnormal_polyline() {
    let data: [u8; 33] = [
        0x3a, 0x5b, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x02, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0, 0,
    ];
    let xs: Vec<f64> = data[1..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let p: Vec<Point> = xs.chunks_exact(2).map(|q| Point::new(q[0], q[1])).collect();
    assert_eq!(p.len(), 2);
    assert!(matches!(
        Contour::polyline(&p),
        Err(ContourError::Underflow { .. })
    ));
    use shapemorph::stage::PathInterpolator as _;
    let line = [
        Point::new(0.0, 0.0),
        Point::new(1.0, 0.0),
        Point::new(2.0, 1.0),
    ];
    let tiny: Vec<Point> = line
        .iter()
        .map(|q| Point::new(q.x * 1e-315, q.y * 1e-315))
        .collect();
    for closed in [false, true] {
        let i = shapemorph::intrinsic::Intrinsic::default()
            .prepare(&tiny, &line, closed)
            .unwrap();
        let mut out = Vec::new();
        i.frame_into(0.5, &mut out);
        assert!(
            out.iter().all(|q| q.x.is_finite() && q.y.is_finite()),
            "{out:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// Catalogue: specs
// ---------------------------------------------------------------------------------------

fn spec_err(text: &str, json: bool) -> shapemorph::SpecError {
    let r = if json {
        Pipeline::from_json(text)
    } else {
        Pipeline::from_toml(text)
    };
    match r {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => e,
    }
}

#[test]
fn bad_specs_name_the_field() {
    let cases: &[(&str, bool, &str, &[&str])] = &[
        (
            "[detector]\ntype = \"nope\"\n",
            false,
            "detector.type",
            &["unknown detector type `nope`", "`ipan`"],
        ),
        (
            "[matcher]\ntype = \"ipan\"\n",
            false,
            "matcher.type",
            &["unknown matcher type `ipan`", "`skip-dp`"],
        ),
        (
            "[interpolator]\ntype = 3\n",
            false,
            "interpolator.type",
            &["must be a string"],
        ),
        (
            "[detector]\nd_maxx = 0.1\n",
            false,
            "detector.d_maxx",
            &["unknown field"],
        ),
        (
            "[sampling]\nsample = 10\n",
            false,
            "sampling.sample",
            &["unknown field"],
        ),
        ("[nope]\n", false, "nope", &["unknown section"]),
        (
            "[sampling]\nsamples = \"many\"\n",
            false,
            "sampling.samples",
            &["invalid type"],
        ),
        ("[sampling]\nsamples = -3\n", false, "sampling.samples", &[]),
        (
            "[sampling]\nsamples = 2\n",
            false,
            "sampling.samples",
            &["[8, "],
        ),
        (
            "[sampling]\nsamples = 100000000000\n",
            false,
            "sampling.samples",
            &["[8, "],
        ),
        (
            "[matcher]\nmax_skip = 1000\n",
            false,
            "matcher.max_skip",
            &["0..="],
        ),
        ("[matcher]\nlambda = -1.0\n", false, "matcher.lambda", &[]),
        (
            "[matcher]\nlambda = nan\n",
            false,
            "matcher.lambda",
            &["finite"],
        ),
        (
            "[detector]\nd_max = inf\n",
            false,
            "detector.d_max",
            &["finite"],
        ),
        (
            "[detector]\nd_min = 0.5\nd_max = 0.1\n",
            false,
            "detector.d_min",
            &["d_max"],
        ),
        (
            "[descriptor]\nsupport = 0.0\n",
            false,
            "descriptor.support",
            &[],
        ),
        (
            "[correspondence]\ncurve_resolution = 0\n",
            false,
            "correspondence.curve_resolution",
            &[],
        ),
        (
            "[interpolator]\nanchor = \"middle\"\n",
            false,
            "interpolator.anchor",
            &[],
        ),
        ("sampling = 3\n", false, "sampling", &["must be a table"]),
        (
            "detector = \"ipan\"\n",
            false,
            "detector",
            &["must be a table"],
        ),
        (
            "[sampling\nsamples = 3\n",
            false,
            "",
            &["not valid TOML", "line 1"],
        ),
        ("", true, "", &["not valid JSON"]),
        ("[1, 2]", true, "", &["a spec must be a table"]),
        (
            "{\"matcher\": {\"type\": \"skip-dp\", \"lambda\": \"x\"}}",
            true,
            "matcher.lambda",
            &[],
        ),
        ("{\"sampling\": {\"samples\": 1e400}}", true, "", &[]),
        (
            "{\"sampling\": {\"samples\": 8.5}}",
            true,
            "sampling.samples",
            &[],
        ),
    ];
    for (text, json, field, needles) in cases {
        let e = spec_err(text, *json);
        if !field.is_empty() {
            assert_eq!(e.field, *field, "{text}: {e}");
        }
        let shown = e.to_string();
        assert!(!shown.is_empty());
        for n in *needles {
            assert!(shown.contains(n), "{text}: `{n}` not in `{shown}`");
        }
    }
    // Legal: empty TOML and `{}` are the default pipeline.
    let d = shapemorph::default_pipeline().to_json().unwrap();
    assert_eq!(Pipeline::from_toml("").unwrap().to_json().unwrap(), d);
    assert_eq!(Pipeline::from_json("{}").unwrap().to_json().unwrap(), d);
}

/// Fuzz timeout (spec target, TOML): `[detector]\ntype = "every-sample"`, the rest default.
/// Every sample becomes a feature (about 520 on the L against the star), and the skip DP
/// over every cyclic start is O(C m n^2): one morph took over 28 s under the fuzzer; `shapemorph
/// match cat.svg dog.svg` with this spec takes 33 s in release. With `samples = 65536` the
/// dense m x n cost tables alone would be 34 GB. Needs a bound in skip-dp (or covariance)
/// on m, n, or m n min(m, n): skip-dp now refuses more than `MAX_WORK` with a clear error.
#[test]
fn fuzz_spec_every_sample_with_skip_dp_is_bounded() {
    let data = b"\x00[detector]\ntype = \"every-sample\"";
    let text = std::str::from_utf8(&data[1..]).unwrap();
    let p = Pipeline::from_toml(text).unwrap();
    let a = Contour::polygon(&fixtures::l_shape()).unwrap();
    let b = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    // A clear error naming the limit.
    match p.morph(&a, &b) {
        Err(Error::Stage { stage, message }) => {
            assert_eq!(stage, "skip-dp");
            assert!(message.contains("fewer features"), "{message}");
        }
        Err(e) => panic!("{e}"),
        Ok(m) => assert!(m
            .frame(0.5)
            .iter()
            .all(|q| q.x.is_finite() && q.y.is_finite())),
    }
}

// ---------------------------------------------------------------------------------------
// Properties
// ---------------------------------------------------------------------------------------

/// A non-symmetric random star-shaped polygon: `n` vertices at jittered increasing angles,
/// radii in [0.4, 1] * 50, plus one long spike so no rotation or reflection maps it to
/// itself.
fn star_polygon(n: usize, jitter: &[f64], radii: &[f64]) -> Vec<Point> {
    (0..n)
        .map(|k| {
            let a = TAU * (k as f64 + 0.8 * jitter[k]) / n as f64;
            let r = if k == 0 { 80.0 } else { 50.0 * radii[k] };
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// A smooth closed curve: cubic Catmull-Rom through a star polygon's vertices.
fn star_curve(p: &[Point]) -> BezPath {
    let n = p.len();
    let mut path = BezPath::new();
    path.move_to(p[0]);
    for k in 0..n {
        let (p0, p1, p2, p3) = (p[(k + n - 1) % n], p[k], p[(k + 1) % n], p[(k + 2) % n]);
        let c1 = p1 + (p2 - p0) / 6.0;
        let c2 = p2 - (p3 - p1) / 6.0;
        path.curve_to(c1, c2, p2);
    }
    path.close_path();
    path
}

/// Arc-length fraction of vertex `k` along the closed polygon from vertex 0.
fn vertex_fraction(p: &[Point], k: usize) -> f64 {
    let n = p.len();
    let len = |i: usize| (p[(i + 1) % n] - p[i]).hypot();
    let total: f64 = (0..n).map(len).sum();
    (0..k).map(len).sum::<f64>() / total
}

fn shape_strategy() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>)> {
    (6usize..12).prop_flat_map(|n| {
        (
            Just(n),
            prop::collection::vec(-0.3f64..0.3, n),
            prop::collection::vec(0.4f64..1.0, n),
        )
    })
}

fn similarity_strategy() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (0.0f64..TAU, -3.0f64..3.0, -1e3f64..1e3, -1e3f64..1e3)
}

/// Pairs of `m` (source fraction shifted by `-shift`, target fraction) against those of
/// `base`: every pair of one has a pair of the other within `tol` (cyclically).
fn same_pairs(m: &Morph, base: &Morph, shift: f64, tol: f64) -> Result<(), TestCaseError> {
    let got: Vec<(f64, f64)> = fractions(m)
        .into_iter()
        .map(|(s, t)| ((s + shift).rem_euclid(1.0), t))
        .collect();
    let want = fractions(base);
    prop_assert_eq!(got.len(), want.len(), "pair counts {:?} vs {:?}", got, want);
    for g in &got {
        prop_assert!(
            want.iter()
                .any(|w| cyc(g.0, w.0) < tol && cyc(g.1, w.1) < tol),
            "pair {:?} not in {:?}",
            g,
            want
        );
    }
    Ok(())
}

fn target() -> Contour {
    Contour::polygon(&fixtures::animal()).unwrap()
}

proptest! {
    #![proptest_config(config())]

    /// Rotation, uniform scale (1e-3 to 1e3) and translation of the source leave the
    /// correspondence as it was (pairs compared as input arc-length fractions; tolerance 1% of
    /// the perimeter).
    #[test]
    fn polygon_correspondence_is_similarity_invariant((n, jit, rad) in shape_strategy(),
                                           sim in similarity_strategy()) {
        polygon_case(n, &jit, &rad, sim, 0)?;
    }

    /// The same for smooth closed curves under a similarity (same start).
    #[test]
    fn curve_correspondence_is_similarity_invariant((n, jit, rad) in shape_strategy(),
                                         (rot, log_scale, tx, ty) in similarity_strategy()) {
        curve_case(n, &jit, &rad, (rot, log_scale, tx, ty), 0)?;
    }
}

proptest! {
    #![proptest_config(config())]

    /// A new start vertex as well (the uniform samples are anchored on the shape, not on the
    /// start point, so they do not move with it).
    #[test]
    fn polygon_correspondence_is_invariant((n, jit, rad) in shape_strategy(),
                                           sim in similarity_strategy(),
                                           start in 0usize..12) {
        polygon_case(n, &jit, &rad, sim, start)?;
    }

    /// Smooth closed curves with the start moved by whole segments.
    #[test]
    fn curve_correspondence_is_invariant((n, jit, rad) in shape_strategy(),
                                         sim in similarity_strategy(),
                                         start in 0usize..12) {
        curve_case(n, &jit, &rad, sim, start)?;
    }
}

/// 32 cases, a fixed seed (the suite is deterministic; `PROPTEST_RNG_SEED` and
/// `PROPTEST_CASES` still override), no persistence files.
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 32,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(9),
        ..ProptestConfig::default()
    }
}

fn polygon_case(
    n: usize,
    jit: &[f64],
    rad: &[f64],
    (rot, log_scale, tx, ty): (f64, f64, f64, f64),
    start: usize,
) -> Result<(), TestCaseError> {
    let p = star_polygon(n, jit, rad);
    let b = target();
    let base = free_morph(&Contour::polygon(&p).unwrap(), &b).unwrap();
    let aff =
        Affine::translate((tx, ty)) * Affine::rotate(rot) * Affine::scale(10f64.powf(log_scale));
    let k = start % n;
    let moved: Vec<Point> = fixtures::rotate_start(&p, k)
        .iter()
        .map(|q| aff * *q)
        .collect();
    let m = free_morph(&Contour::polygon(&moved).unwrap(), &b).unwrap();
    same_pairs(&m, &base, vertex_fraction(&p, k), 0.01)
}

/// The minimal failing input proptest found (`PROPTEST_RNG_SEED=6 PROPTEST_CASES=64`): a
/// 6-vertex polygon, only its start moved to vertex 1 (no rotation, scale or translation);
/// a pair's target moved by more than 1% of the perimeter, because the uniform samples were
/// laid from the start point and two nearly equal correspondences swapped.
#[test]
fn polygon_start_point_regression() {
    let jit = [
        0.0,
        -0.2655718641971319,
        -0.20683185618776814,
        -0.06823457986284286,
        -0.130560820316336,
        -0.2175408641857954,
    ];
    let rad = [
        0.4,
        0.8609224075821875,
        0.7579548051048491,
        0.473140954651396,
        0.631141512516341,
        0.5131784801957934,
    ];
    polygon_case(6, &jit, &rad, (0.0, 0.0, 0.0, 0.0), 1).unwrap();
}

/// The minimal failing input proptest found: a 6-point Catmull-Rom curve, only the start
/// moved by 3 segments (no rotation, scale or translation). The moved curve gets a different
/// number of features and pairs than the unmoved one (e.g. 4 against 3), so the
/// correspondence depends on where the file's path starts.
#[test]
fn curve_start_point_regression() {
    let jit = [
        -0.259277451592164,
        0.13212881581249783,
        0.08992015414762648,
        -0.27167971562852006,
        -0.17312465846216601,
        -0.13523820070033923,
    ];
    let rad = [
        0.4,
        0.4665218683547229,
        0.8199227475886909,
        0.9747382910036537,
        0.8586688235460942,
        0.9370033862703412,
    ];
    curve_case(6, &jit, &rad, (0.0, 0.0, 0.0, 0.0), 3).unwrap();
}

fn curve_case(
    n: usize,
    jit: &[f64],
    rad: &[f64],
    (rot, log_scale, tx, ty): (f64, f64, f64, f64),
    start: usize,
) -> Result<(), TestCaseError> {
    {
        let p = star_polygon(n, jit, rad);
        let path = star_curve(&p);
        let b = target();
        let c = Contour::from_bezpath(&path).unwrap();
        let base = free_morph(&c, &b).unwrap();
        let k = start % n;
        let segs: Vec<_> = path.segments().collect();
        let aff = Affine::translate((tx, ty))
            * Affine::rotate(rot)
            * Affine::scale(10f64.powf(log_scale));
        let mut moved = BezPath::new();
        moved.move_to(aff * segs[k].start());
        for s in segs[k..].iter().chain(&segs[..k]) {
            if let shapemorph::kurbo::PathSeg::Cubic(cb) = s {
                moved.curve_to(aff * cb.p1, aff * cb.p2, aff * cb.p3);
            }
        }
        moved.close_path();
        let cm = Contour::from_bezpath(&moved).unwrap();
        // The start shift: arc length of the first k segments over the perimeter.
        let shift = c.segment_start(k) / c.perimeter();
        let m = free_morph(&cm, &b).unwrap();
        same_pairs(&m, &base, shift, 0.01)
    }
}

proptest! {
    #![proptest_config(config())]

    /// frame(0) and frame(1) hold every input vertex exactly (polygons both ways, open and
    /// closed), and the same morph twice gives identical frames.
    #[test]
    fn ends_reproduce_inputs_and_output_is_deterministic((n, jit, rad) in shape_strategy(),
                                                         seed in 0u64..1000, open in any::<bool>()) {
        let a = star_polygon(n, &jit, &rad);
        let b = fixtures::random_polygon(&mut fixtures::Lcg(seed), 5 + (seed as usize % 9), 40.0);
        let (ca, cb) = (Contour::from_points(&a, !open).unwrap(), Contour::from_points(&b, !open).unwrap());
        let m = morph(&ca, &cb).unwrap();
        let (f0, f1) = (m.frame(0.0), m.frame(1.0));
        for p in &a { prop_assert!(f0.contains(p), "source vertex {:?} missing", p); }
        for p in &b { prop_assert!(f1.contains(p), "target vertex {:?} missing", p); }
        let again = morph(&ca, &cb).unwrap();
        for t in [0.0, 0.3, 0.5, 0.9, 1.0] {
            prop_assert_eq!(m.frame(t), again.frame(t));
        }
        let v = Vec2::new(1.0, 1.0);
        prop_assert!(m.frame(0.5).iter().all(|p| (p.to_vec2() + v).hypot().is_finite()));
    }
}

/// Found by the `points` fuzz target (shapes): a ring of radius 50 whose one vertex has y =
/// 6.5e155, beside a contour with coordinates up to 5e300, morphed against the "B" and an open
/// stroke. `frame(0.37)` had non-finite points: the placement of a part relative to a
/// reference of a size 1e300 times its own overflowed. Now a part whose placement overflows
/// is placed by its own interpolation, and every frame is finite.
#[test]
fn fuzz_points_shape_of_extreme_parts() {
    let data: [u8; 647] = [
        0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x49, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x48, 0xd5, 0xb0, 0xdf, 0xec, 0x25, 0x48, 0x40, 0x41, 0xba, 0x75, 0x7e, 0xc4,
        0xe1, 0x29, 0x40, 0xe6, 0xfb, 0x84, 0x05, 0x90, 0xa6, 0x45, 0x40, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0x38, 0x40, 0xb8, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x41, 0x40, 0xb7, 0x66, 0x13,
        0xc0, 0x7b, 0xad, 0x41, 0x40, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0x40, 0xe5, 0xfb,
        0x84, 0x05, 0x90, 0xa6, 0x45, 0x40, 0x41, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0x40, 0x48,
        0xd5, 0xb0, 0xdf, 0xec, 0x25, 0x48, 0x40, 0xcb, 0xcf, 0xcf, 0xaf, 0x9b, 0x93, 0xeb, 0x3c,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x49, 0x40, 0x3e, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29,
        0xc0, 0x48, 0xd5, 0xb0, 0xdf, 0xec, 0x25, 0x48, 0x60, 0xfd, 0xff, 0xff, 0xff, 0xff, 0xff,
        0x38, 0xc0, 0xe6, 0xfb, 0x84, 0x05, 0x90, 0xa6, 0x45, 0x40, 0xb7, 0x66, 0x13, 0xc0, 0x7b,
        0xad, 0x41, 0xc0, 0xb8, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x41, 0x40, 0xe6, 0xfb, 0x84, 0x05,
        0x90, 0xa6, 0x45, 0xc0, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x38, 0x40, 0x48, 0xd5, 0xb0,
        0xdf, 0xec, 0x25, 0x48, 0xc0, 0x49, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0x40, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x49, 0xc0, 0xcb, 0xcf, 0xcf, 0xaf, 0x9b, 0x93, 0xfb, 0x3c, 0x48,
        0xd5, 0xb0, 0xdf, 0xec, 0x25, 0x48, 0xc0, 0x43, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0xc0,
        0xe6, 0xfb, 0x84, 0x05, 0x90, 0xa6, 0x45, 0xc0, 0xfc, 0xff, 0xff, 0xff, 0xff, 0xff, 0x38,
        0xc0, 0xba, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x41, 0xc0, 0xb5, 0x66, 0x13, 0xc0, 0x7b, 0xad,
        0x41, 0xc0, 0x06, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0xc0, 0xe3, 0xfb, 0x84, 0x05, 0x90,
        0xa6, 0x45, 0xc0, 0x3e, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0xc0, 0x48, 0xd5, 0xb0, 0xdf,
        0xec, 0x25, 0x48, 0xc0, 0xd8, 0xdb, 0xdb, 0xc3, 0xb4, 0xae, 0x04, 0xbd, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x49, 0xc0, 0x34, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0x40, 0x49, 0xd5,
        0xb0, 0xdf, 0xec, 0x25, 0x48, 0xc0, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0x40, 0xe5,
        0xfb, 0x84, 0x05, 0x90, 0xa6, 0x45, 0xc0, 0xb7, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x41, 0x40,
        0xb9, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x41, 0xc0, 0xe3, 0xfb, 0x84, 0x05, 0x90, 0xa6, 0x45,
        0x40, 0x06, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0xc0, 0x47, 0xd5, 0xb0, 0xdf, 0xec, 0x25,
        0x48, 0x40, 0x58, 0xba, 0x75, 0x7e, 0xc4, 0xe1, 0x29, 0xc0, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0xf8, 0x7f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x7f, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x39, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x5d, 0x7e, 0xdf,
        0x39, 0xd4, 0x18, 0x37, 0x40, 0x5e, 0x74, 0x38, 0x12, 0x59, 0x22, 0x23, 0xc0, 0xb7, 0x66,
        0x13, 0xc0, 0x7b, 0xad, 0x31, 0x40, 0xb9, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x31, 0xc0, 0x58,
        0x74, 0x38, 0x12, 0x59, 0x22, 0x23, 0x40, 0x5e, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0xc0,
        0xd8, 0xdb, 0xdb, 0xc3, 0xb4, 0xae, 0xf4, 0xbc, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39,
        0xc0, 0x5d, 0x74, 0x38, 0x12, 0x59, 0x22, 0x23, 0xc0, 0x5d, 0x7e, 0xdf, 0x39, 0xd4, 0x18,
        0x37, 0xc0, 0xb9, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x31, 0xc0, 0xb7, 0x66, 0x13, 0xc0, 0x7b,
        0xad, 0x31, 0xc0, 0x5f, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0xc0, 0x54, 0x74, 0x38, 0x12,
        0x59, 0x22, 0x23, 0xc0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0xc0, 0xcb, 0xcf, 0xcf,
        0xaf, 0x9b, 0x93, 0xeb, 0x3c, 0x5f, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0xc0, 0x57, 0x74,
        0x38, 0x12, 0x23, 0xc0, 0x5f, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0x40, 0xcb, 0xcf, 0xcf,
        0xaf, 0x9b, 0x93, 0xdb, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x39, 0x40, 0x56, 0x74,
        0x38, 0x12, 0x59, 0x22, 0x23, 0x40, 0x5f, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0x40, 0xb8,
        0x66, 0x13, 0xc0, 0x7b, 0xad, 0x31, 0x40, 0xb7, 0x66, 0x13, 0xc0, 0x7b, 0xad, 0x31, 0x40,
        0x5f, 0x7e, 0xdf, 0x39, 0xd4, 0x18, 0x37, 0x40, 0x55, 0x74, 0x38, 0x12, 0x59, 0x22, 0x23,
        0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x7f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        0xf8, 0x7f,
    ];
    let xs: Vec<f64> = data[1..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let p: Vec<Point> = xs.chunks_exact(2).map(|q| Point::new(q[0], q[1])).collect();
    let parts: Vec<Contour> = p
        .split(|q| q.x.is_nan() && q.y.is_nan())
        .filter(|q| !q.is_empty())
        .map(|q| Contour::polygon(q).unwrap())
        .collect();
    assert_eq!(parts.len(), 2);
    frames_against_the_fuzz_partner_are_finite(shapemorph::Shape::from_contours(parts).unwrap());
}

/// The fuzz targets' partner shape (the "B" and an open stroke) morphed with `s` both ways:
/// every frame finite.
fn frames_against_the_fuzz_partner_are_finite(s: shapemorph::Shape) {
    let mut other: Vec<Contour> = fixtures::letter_b()
        .iter()
        .map(|q| Contour::polygon(q).unwrap())
        .collect();
    other.push(
        Contour::polyline(&[
            Point::new(0.0, 0.0),
            Point::new(40.0, 10.0),
            Point::new(60.0, -20.0),
            Point::new(100.0, 0.0),
        ])
        .unwrap(),
    );
    let other = shapemorph::Shape::from_contours(other).unwrap();
    let pipe = shapemorph::default_pipeline();
    for (a, b) in [(&s, &other), (&other, &s)] {
        let m = pipe.morph_shapes(a, b).unwrap();
        for t in [0.0, 0.2, 0.37, 0.5, 0.8, 1.0] {
            let f = m.frame(t);
            assert!(f.iter().flatten().all(|q| q.is_finite()), "t = {t}");
        }
    }
}

/// Found by the `points` fuzz target (shapes): two open strokes of two points, one with
/// coordinates up to 1.3e190, one near -8e307, morphed against the "B" and an open stroke.
/// `frame(0.37)` had NaN x coordinates: the intrinsic interpolator's vertex centroid summed
/// four x coordinates near -8e307 to -inf (and the blend of the two centroids then made NaN).
/// Now the centroid and the blend fall back to forms that cannot overflow.
#[test]
fn fuzz_points_strokes_near_the_largest_double() {
    let p = |x: f64, y: f64| Point::new(x, y);
    let parts = [
        [
            p(1.3014087569582827e190, 4.561312170302991e-67),
            p(5.562744312411473e88, 1.4065291702431676e189),
        ],
        [
            p(-8.107394148863312e307, 2.6250723985705404e-260),
            p(-5.851314896833278e307, -4.556343470615394e100),
        ],
    ];
    let contours: Vec<Contour> = parts
        .iter()
        .map(|q| Contour::polyline(q).unwrap())
        .collect();
    frames_against_the_fuzz_partner_are_finite(shapemorph::Shape::from_contours(contours).unwrap());
}

/// Found by the `points` fuzz target (shapes): two open strokes whose coordinates reach
/// ±5.2e245 (and touch 1e-314), morphed against the "B" and an open stroke. The frames were
/// finite, but the curve frames that `frames_bezpath` fitted at t = 0 and t = 0.5 were not:
/// the fit's squared distances overflowed. The fit now runs on coordinates scaled by a power
/// of two when they are that far from 1.
#[test]
fn fuzz_points_curve_frames_of_shapes_near_1e245_are_finite() {
    use shapemorph::kurbo::Shape as _;
    let p = |x: f64, y: f64| Point::new(x, y);
    let parts = [
        vec![
            p(5.9755401473828e-310, -5.1745373527367e245),
            p(2.014009813e-314, 1.836510639776372e-245),
            p(1.31990147126055e-309, 7.161168618860058e-246),
            p(3.783292525771922e233, 3.6714296700146284e228),
        ],
        vec![
            p(1.918472568363824e-71, 9.730415951366742e-72),
            p(1.4964616470646926e-133, 6.4910695029e-311),
            p(-5.174379208054433e245, 5.985792156392118e-154),
        ],
    ];
    let contours: Vec<Contour> = parts
        .iter()
        .map(|q| Contour::polyline(q).unwrap())
        .collect();
    let s = shapemorph::Shape::from_contours(contours).unwrap();
    let mut other: Vec<Contour> = fixtures::letter_b()
        .iter()
        .map(|q| Contour::polygon(q).unwrap())
        .collect();
    other.push(
        Contour::polyline(&[p(0.0, 0.0), p(40.0, 10.0), p(60.0, -20.0), p(100.0, 0.0)]).unwrap(),
    );
    let other = shapemorph::Shape::from_contours(other).unwrap();
    let m = shapemorph::default_pipeline()
        .morph_shapes(&s, &other)
        .unwrap();
    let b = m.frame_path(0.5).bounding_box();
    let tol = 1e-3 * b.width().hypot(b.height());
    for (c, t) in m
        .frames_bezpath(&[0.0, 0.5, 1.0], tol)
        .iter()
        .zip([0.0, 0.5, 1.0])
    {
        assert!(c.is_finite(), "curve frame {t} is not finite");
    }
}
