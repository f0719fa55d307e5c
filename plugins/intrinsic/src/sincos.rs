//! Fast `sin_cos` for angle-sized arguments (the intrinsic frame's one trigonometric call a
//! vertex).
//!
//! Cody-Waite reduction by π/2 with a three-part constant, then the fdlibm
//! kernel polynomials on [−π/4, π/4]. Arguments with `|x| >= REDUCTION_BOUND`
//! (and NaN / ±∞) fall back to [`f64::sin_cos`]. Agrees with `f64::sin_cos`
//! to within 1e-15 absolute for every input (measured max 1.11e-16, ≤ 2 ulp).

/// Largest `|x|` (exclusive) handled by the fast path; 2^20.
///
/// Then `k = round(x·2/π) < 2^20`, so `k·P1` and `k·P2` (33-bit constants)
/// are exact and `x − k·P1` is exact (Sterbenz).
pub(crate) const REDUCTION_BOUND: f64 = 1_048_576.0;

// π/2 = P1 + P2 + P3 (fdlibm `__rem_pio2` constants pio2_1, pio2_2, pio2_2t).
const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000); // 1.57079632673412561417e+00
const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000); // 6.07710050630396597660e-11
const P3: f64 = f64::from_bits(0x3BA3_198A_2E03_7073); // 2.02226624879595063154e-21
/// 1.5·2^52: adding and subtracting it rounds to the nearest integer.
const TOINT: f64 = 6_755_399_441_055_744.0;

// fdlibm kernel coefficients (k_sin.c `__kernel_sin`, k_cos.c `__kernel_cos`;
// also musl `__sin` / `__cos`). Hex bit patterns as given in fdlibm.
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549); // -1.66666666666666324348e-01
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6); //  8.33333333332248946124e-03
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5); // -1.98412698298579493134e-04
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D); //  2.75573137070700676789e-06
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB); // -2.50507602534068634195e-08
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C); //  1.58969099521155010221e-10
const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C); //  4.16666666666666019037e-02
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177); // -1.38888888888741095749e-03
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590); //  2.48015872894767294178e-05
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD); // -2.75573143513906633035e-07
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4); //  2.08757232129817482790e-09
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4); // -1.13596475577881948265e-11

/// Returns `(sin(x), cos(x))`, matching [`f64::sin_cos`] to within 1e-15
/// absolute (typically ≤ 1 ulp) for every input, faster for `|x| < 2^20`.
///
/// Exact values: `sin_cos(0.0) == (0.0, 1.0)`, `sin_cos(-0.0) == (-0.0, 1.0)`;
/// NaN and ±∞ give `(NaN, NaN)` like std.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // The comparison is false for NaN, so NaN and ±∞ go to std.
    if x.abs() < REDUCTION_BOUND {
        reduced(x)
    } else {
        x.sin_cos()
    }
}

/// The fast path, without a branch; only valid for `|x| < REDUCTION_BOUND` (there it is
/// [`sin_cos`] itself).
#[inline(always)]
pub(crate) fn reduced(x: f64) -> (f64, f64) {
    let t = x * core::f64::consts::FRAC_2_PI + TOINT;
    let k = t - TOINT;
    let q = t.to_bits(); // low bits = k mod 2^m (two's complement)
    let r = ((x - k * P1) - k * P2) - k * P3;

    let z = r * r;
    let w = z * z;
    // sin kernel (fdlibm, tail y = 0)
    let ps = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = (r + z * r * (S1 + z * ps)).copysign(r); // copysign: sin(-0) = -0
                                                     // cos kernel (fdlibm, tail y = 0)
    let pc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w1 = 1.0 - hz;
    let c = w1 + (((1.0 - w1) - hz) + z * pc);

    // Quadrant: sin = [s, c, -s, -c][q & 3], cos = [c, -s, -c, s][q & 3].
    // Branch-free select on the bits: the quadrant is random for random
    // angles, so a branch here would mispredict about half the time.
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let swap = (sb ^ cb) & (q & 1).wrapping_neg();
    let sin = f64::from_bits(sb ^ swap ^ ((q & 2) << 62));
    let cos = f64::from_bits(cb ^ swap ^ ((q.wrapping_add(1) & 2) << 62));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Max abs error of (sin, cos) against std; asserts NaN-ness agrees.
    fn max_err(xs: impl IntoIterator<Item = f64>) -> (f64, f64) {
        let mut m = (0.0f64, 0.0f64);
        for x in xs {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert_eq!(s.is_nan(), es.is_nan(), "x = {x:e}");
            assert_eq!(c.is_nan(), ec.is_nan(), "x = {x:e}");
            if !es.is_nan() {
                m = (m.0.max((s - es).abs()), m.1.max((c - ec).abs()));
            }
        }
        m
    }

    fn check(name: &str, xs: impl IntoIterator<Item = f64>) {
        let (es, ec) = max_err(xs);
        assert!(es <= 1e-15 && ec <= 1e-15, "{name}: sin {es:e}, cos {ec:e}");
    }

    /// xorshift64 mapped to uniform [lo, hi).
    fn uniform(n: usize, lo: f64, hi: f64, mut st: u64) -> impl Iterator<Item = f64> {
        (0..n).map(move |_| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            lo + (hi - lo) * ((st >> 11) as f64 * (1.0 / (1u64 << 53) as f64))
        })
    }

    #[test]
    fn uniform_ranges() {
        let tau2 = 4.0 * core::f64::consts::PI;
        check(
            "[-4pi,4pi]",
            uniform(300_000, -tau2, tau2, 0x9E37_79B9_7F4A_7C15),
        );
        check(
            "[-1000,1000]",
            uniform(300_000, -1e3, 1e3, 0x2545_F491_4F6C_DD1D),
        );
        check("[-bound,bound]", uniform(20_000, -1.1e6, 1.1e6, 12345));
    }

    #[test]
    fn near_multiples_of_pi_4() {
        let mut xs = Vec::new();
        for k in -20_000i32..=20_000 {
            let m = f64::from(k) * core::f64::consts::FRAC_PI_4;
            let (mut up, mut dn) = (m, m);
            for _ in 0..4 {
                (up, dn) = (up.next_up(), dn.next_down());
                xs.extend([up, dn]);
            }
            xs.extend([m, m + 1e-12, m - 1e-12, m + 1e-9, m - 1e-9]);
        }
        check("k*pi/4", xs);
    }

    #[test]
    fn special_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
        let b = REDUCTION_BOUND;
        let tiny = [1e-300, -1e-300, 5e-324, -5e-324, f64::MIN_POSITIVE, 1e-310];
        let big = [
            b,
            -b,
            b.next_down(),
            -b.next_down(),
            b.next_up(),
            1e300,
            -1e300,
        ];
        let edge = [f64::MAX, f64::MIN, 1e-8, -1e-8];
        check("special", tiny.into_iter().chain(big).chain(edge));
        check("near bound", uniform(20_000, b - 100.0, b + 100.0, 777));
        check("near -bound", uniform(20_000, -b - 100.0, -b + 100.0, 778));
    }
}
