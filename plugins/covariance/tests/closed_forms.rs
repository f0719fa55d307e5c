//! Closed-form answers: straight lines, V corners, a hairpin, convexity, feature sizes. They
//! hold for the descriptor on the raw samples (`smoothing = 0`).

mod common;

use common::*;
use shapemorph_core::kurbo::{Affine, Point};
use shapemorph_core::Descriptor;
use shapemorph_covariance::{FeatureRow, RegionOfSupport, COLUMNS};
use shapemorph_fixtures::{self as fixtures, Lcg};

/// The V corner's ratio, derived by hand.
///
/// Apex `P` at the origin, arms along the unit vectors `u± = (±sin β, cos β)` with `β = α/2`
/// half the opening angle. The region of support is arc length `h` on each arm:
/// `q(t) = t u±`, `t ∈ [0, h]`, total length `2h`. Length-weighted:
/// - mean: `x̄ = 0` (symmetry), `ȳ = (1/2h) · 2 ∫₀ʰ t cos β dt = h cos β / 2`;
/// - `C_xx = (1/2h) · 2 ∫₀ʰ t² sin² β dt = h² sin² β / 3`;
/// - `C_yy = (1/2h) · 2 ∫₀ʰ t² cos² β dt - ȳ² = h² cos² β (1/3 - 1/4) = h² cos² β / 12`;
/// - `C_xy = 0`: the two arms' `x y` integrals cancel.
///
/// The chord `B - A = (2h sin β, 0)` is along x, so `λ_T = C_xx`, `λ_N = C_yy` and
/// `r = (cos² β / 12) / (sin² β / 3 + cos² β / 12) = 1 / (1 + 4 tan² β)`.
/// So `r = 0` for a straight line (`β = 90°`), `r = 1/5` at a right angle, `r → 1` for a
/// hairpin; `λ_N > λ_T` as soon as `tan β < 1/2` (`α < 53.13°`).
fn v_ratio(alpha: f64) -> f64 {
    let t = (alpha / 2.0).tan();
    1.0 / (1.0 + 4.0 * t * t)
}

/// An isosceles triangle with apex angle `alpha` at the origin, arms of length 1,
/// counter-clockwise; returns the points and the apex.
fn triangle(alpha: f64) -> Vec<Point> {
    let (s, c) = (alpha / 2.0).sin_cos();
    vec![Point::new(0.0, 0.0), Point::new(s, c), Point::new(-s, c)]
}

#[test]
fn straight_line_has_no_variation() {
    let d = raw();
    for angle in [0.0, 0.7, 2.3] {
        let pts: Vec<Point> = [(0.0, 0.0), (3.0, 0.0), (4.5, 0.0), (10.0, 0.0)]
            .iter()
            .map(|&(x, y)| Affine::rotate(angle) * Point::new(x, y))
            .collect();
        let c = sampled_points(&pts, false, 128);
        let last = c.len() - 1;
        let idx: Vec<usize> = (0..c.len()).step_by(17).chain([last]).collect();
        let rows = d.feature_rows(&c, &features(&idx)).unwrap();
        for r in &rows {
            assert!(r.feature_variation.abs() < 1e-9, "{r:?}");
            assert!(r.left_variation < 1e-9 && r.right_variation < 1e-9, "{r:?}");
        }
    }
}

#[test]
fn v_corner_matches_the_closed_form() {
    let d = raw();
    let mut rng = Lcg(11);
    for deg in [20.0_f64, 30.0, 45.0, 60.0, 90.0, 120.0, 150.0, 170.0] {
        let alpha = deg.to_radians();
        let pts = triangle(alpha);
        // Also under a random similarity: the ratio is invariant.
        for t in [Affine::IDENTITY, fixtures::random_similarity(&mut rng)] {
            let pts: Vec<Point> = pts.iter().map(|p| t * *p).collect();
            let c = sampled_points(&pts, true, 512);
            let apex = sample_at(&c, pts[0]);
            let ros = RegionOfSupport::new(&c, apex, d.support).unwrap();
            // The perimeter is 1 in the normalised frame, so h = support.
            let (beta, h) = (alpha / 2.0, d.support);
            let (lt, ln) = ros.tangent_normal();
            let want_t = h * h * beta.sin().powi(2) / 3.0;
            let want_n = h * h * beta.cos().powi(2) / 12.0;
            assert!(
                (lt - want_t).abs() < 1e-12 && (ln - want_n).abs() < 1e-12,
                "{deg}°"
            );
            let want = v_ratio(alpha);
            assert!(
                (ros.ratio() - want).abs() < 1e-9,
                "{deg}°: {} vs {want}",
                ros.ratio()
            );
            let rows = d.feature_rows(&c, &features(&[apex])).unwrap();
            assert!(
                (rows[0].feature_variation - want).abs() < 1e-9,
                "{deg}°: convex, +r"
            );
        }
    }
    // The hand values: a right angle gives 1/5, 60° gives 3/7.
    assert!((v_ratio(90f64.to_radians()) - 0.2).abs() < 1e-15);
    assert!((v_ratio(60f64.to_radians()) - 3.0 / 7.0).abs() < 1e-15);
}

#[test]
fn hairpin_has_normal_above_tangent() {
    // A 100 x 2 strip; feature at the middle of its right end. Perimeter 204, h = 10.2: the
    // window is the whole end (length 2) plus l = 9.2 of each long side. With x' = 100 - x:
    // L = 2l + 2, ȳ = 1, x̄' = l²/L, Var x' = 2l³/(3L) - l⁴/L², Var y = (2l + 2/3)/L, no
    // covariance. The chord is vertical (across the strip), so λ_T = Var y, λ_N = Var x'.
    let pts = [
        Point::new(0.0, 0.0),
        Point::new(100.0, 0.0),
        Point::new(100.0, 1.0),
        Point::new(100.0, 2.0),
        Point::new(0.0, 2.0),
    ];
    let d = raw();
    let c = sampled_points(&pts, true, 512);
    let tip = sample_at(&c, pts[2]);
    let ros = RegionOfSupport::new(&c, tip, d.support).unwrap();
    let (lt, ln) = ros.tangent_normal();
    assert!(ln > lt, "λ_N {ln} should exceed λ_T {lt}");
    let l: f64 = 9.2;
    let big_l = 2.0 * l + 2.0;
    let var_x = 2.0 * l.powi(3) / (3.0 * big_l) - l.powi(4) / (big_l * big_l);
    let var_y = (2.0 * l + 2.0 / 3.0) / big_l;
    let want = var_x / (var_x + var_y);
    assert!(
        (ros.ratio() - want).abs() < 1e-9,
        "{} vs {want}",
        ros.ratio()
    );
    assert!(ros.ratio() > 0.5 && want > 0.89);
    // Taking the larger eigenvalue as the tangent would have said the opposite.
    let (l1, l2, _) = ros.covariance().eigen();
    assert!(l2 / (l1 + l2) < 0.5);
    let rows = d.feature_rows(&c, &features(&[tip])).unwrap();
    assert!((rows[0].feature_variation - want).abs() < 1e-9);
    // A sharp V (30°) is a hairpin too: λ_N > λ_T by the closed form.
    let tri = triangle(30f64.to_radians());
    let c = sampled_points(&tri, true, 512);
    let ros = RegionOfSupport::new(&c, sample_at(&c, tri[0]), d.support).unwrap();
    let (lt, ln) = ros.tangent_normal();
    assert!(ln > lt && ros.ratio() > 0.5);
}

#[test]
fn convex_and_concave_corners_have_opposite_variation() {
    let d = raw();
    let alpha = 60f64.to_radians();
    // Convex: the apex of an equilateral triangle.
    let tri = triangle(alpha);
    let c = sampled_points(&tri, true, 512);
    let convex = d
        .feature_rows(&c, &features(&[sample_at(&c, tri[0])]))
        .unwrap()[0];
    // Concave: a 60° notch of depth 40 cut into the top of a 100 square (counter-clockwise,
    // y up). Its arms are 46.2 long, the window 5% of 446.2 = 22.3: the same V, mirrored.
    let dx = 40.0 * (alpha / 2.0).tan();
    let notch = [
        Point::new(0.0, 0.0),
        Point::new(100.0, 0.0),
        Point::new(100.0, 100.0),
        Point::new(50.0 + dx, 100.0),
        Point::new(50.0, 60.0),
        Point::new(50.0 - dx, 100.0),
        Point::new(0.0, 100.0),
    ];
    let c = sampled_points(&notch, true, 512);
    let concave = d
        .feature_rows(&c, &features(&[sample_at(&c, notch[4])]))
        .unwrap()[0];
    let r = v_ratio(alpha);
    assert!((convex.feature_variation - r).abs() < 1e-9, "{convex:?}");
    assert!((concave.feature_variation + r).abs() < 1e-9, "{concave:?}");
    // The L's one concave vertex and the cross's four are negative, the rest positive.
    for (pts, concave_at) in [
        (fixtures::l_shape(), vec![3]),
        (fixtures::cross(), vec![2, 5, 8, 11]),
    ] {
        let c = sampled_points(&pts, true, 512);
        let rows = rows_at(&d, &c, &pts);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(
                r.feature_variation < 0.0,
                concave_at.contains(&k),
                "vertex {k}: {r:?}"
            );
            // Right angles: |σ| = 1/5 where both arms are longer than the window.
            assert!(r.feature_variation.abs() <= 0.2 + 1e-9);
        }
    }
}

#[test]
fn left_sizes_of_a_closed_contour_sum_to_one() {
    let d = raw();
    let mut rng = Lcg(3);
    let mut contours: Vec<_> = fixtures::all()
        .iter()
        .map(|(_, p)| sampled_path(p, 512))
        .collect();
    for _ in 0..10 {
        let n = rng.below(4, 15);
        contours.push(sampled_points(
            &fixtures::random_polygon(&mut rng, n, 50.0),
            true,
            300,
        ));
    }
    for c in &contours {
        for count in [1usize, 2, 3, 7, 20] {
            let idx: Vec<usize> = (0..count).map(|_| rng.below(0, c.len())).collect();
            let rows = d.feature_rows(c, &features(&idx)).unwrap();
            let left: f64 = rows.iter().map(|r| r.left_size).sum();
            let right: f64 = rows.iter().map(|r| r.right_size).sum();
            assert!(
                (left - 1.0).abs() < 1e-9 && (right - 1.0).abs() < 1e-9,
                "{left} {right}"
            );
            let k = rows.len();
            for t in 0..k {
                // ROR of one feature is ROL of the next.
                let next = &rows[(t + 1) % k];
                assert_eq!(rows[t].right_size, next.left_size);
                assert_eq!(rows[t].right_variation, next.left_variation);
                let r = &rows[t];
                assert_eq!(
                    r.side_variation,
                    0.5 * (r.left_variation + r.right_variation)
                );
                assert_eq!(r.size, 0.5 * (r.left_size + r.right_size));
            }
        }
    }
}

#[test]
fn single_feature_on_a_closed_contour_has_the_loop_on_both_sides() {
    let d = raw();
    // The square's perimeter is isotropic (its covariance is a multiple of I): r = 1/2.
    let sq = fixtures::square(10.0);
    let c = sampled_points(&sq, true, 64);
    let rows = d.feature_rows(&c, &features(&[5])).unwrap();
    let r = rows[0];
    assert!((r.left_size - 1.0).abs() < 1e-12 && (r.right_size - 1.0).abs() < 1e-12);
    assert!((r.size - 1.0).abs() < 1e-12);
    assert!((r.left_variation - 0.5).abs() < 1e-9 && (r.right_variation - 0.5).abs() < 1e-9);
    // A 4 x 1 rectangle: the loop's covariance, tangent by the larger eigenvalue (the chord is
    // zero). Perimeter 10 around the centre: C_xx = (2·∫x² over the long sides + 2·1·4)/10 with
    // ∫_{-2}^{2} x² dx = 16/3, so C_xx = (32/3 + 8)/10 = 28/15; C_yy = (2·∫_{-1/2}^{1/2} y² dy
    // + 2·4·1/4)/10 = (1/6 + 2)/10 = 13/60. r = C_yy / (C_xx + C_yy) = 13/125.
    let rect = [
        Point::new(0.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(4.0, 1.0),
        Point::new(0.0, 1.0),
    ];
    let c = sampled_points(&rect, true, 64);
    let r = d.feature_rows(&c, &features(&[0])).unwrap()[0];
    assert!((r.left_variation - 13.0 / 125.0).abs() < 1e-9, "{r:?}");
}

#[test]
fn open_contour_ends_have_one_element() {
    let d = raw();
    let pts = [
        Point::new(0.0, 0.0),
        Point::new(40.0, 0.0),
        Point::new(40.0, 30.0),
        Point::new(80.0, 30.0),
    ];
    let c = sampled_points(&pts, false, 200);
    let rows = rows_at(&d, &c, &pts);
    let (first, last) = (rows[0], rows[3]);
    assert_eq!((first.left_variation, first.left_size), (0.0, 0.0));
    assert_eq!((last.right_variation, last.right_size), (0.0, 0.0));
    // Straight elements: no variation; sizes 40/110, 30/110, 40/110.
    for (r, want_l, want_r) in [
        (rows[0], 0.0, 40.0),
        (rows[1], 40.0, 30.0),
        (rows[2], 30.0, 40.0),
        (rows[3], 40.0, 0.0),
    ] {
        assert!((r.left_size - want_l / 110.0).abs() < 1e-12);
        assert!((r.right_size - want_r / 110.0).abs() < 1e-12);
        assert!(r.left_variation < 1e-9 && r.right_variation < 1e-9);
    }
    let sum: f64 = rows.iter().map(|r| r.left_size).sum();
    assert!((sum - 1.0).abs() < 1e-12);
    // The ends of straight arms: no variation. The corners turn left then right.
    assert!(rows[0].feature_variation.abs() < 1e-9 && rows[3].feature_variation.abs() < 1e-9);
    assert!(rows[1].feature_variation > 0.1 && rows[2].feature_variation < -0.1);
}

#[test]
fn reversed_descriptors_equal_the_backwards_polyline() {
    let d = raw();
    let mut rng = Lcg(21);
    for _ in 0..20 {
        let n = rng.below(3, 10);
        let pts = fixtures::random_polygon(&mut rng, n, 50.0);
        let back: Vec<Point> = pts.iter().rev().copied().collect();
        let c = sampled_points(&pts, false, 256);
        let cb = sampled_points(&back, false, 256);
        assert!(!c.is_reversed() && !cb.is_reversed());
        let rows = rows_at(&d, &c, &pts);
        let rows_b = rows_at(&d, &cb, &pts);
        let flipped: Vec<FeatureRow> = rows.iter().map(FeatureRow::reversed).collect();
        assert_rows_close(&flipped, &rows_b, 1e-9, "backwards polyline");
        // Through the trait, with the curved ends too (features every 23 samples).
        let idx: Vec<usize> = (0..c.len()).step_by(23).chain([c.len() - 1]).collect();
        let idx_b: Vec<usize> = idx.iter().map(|k| c.len() - 1 - k).collect();
        assert_eq!(c.len(), cb.len());
        let fwd = d.describe(&c, &features(&idx)).unwrap();
        let bwd = d.describe(&cb, &features(&idx_b)).unwrap();
        let rev = d.reversed(&fwd).unwrap();
        assert_eq!(rev.names, COLUMNS);
        for (a, b) in rev.rows.iter().zip(&bwd.rows) {
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() < 1e-6, "{a:?} vs {b:?}");
            }
        }
        assert_eq!(d.reversed(&rev).unwrap(), fwd);
    }
}
