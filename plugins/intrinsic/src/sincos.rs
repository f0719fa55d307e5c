//! Fast `sin_cos` for angle-sized arguments (the intrinsic frame's one trigonometric call a
//! vertex).
//!
//! Table-driven: `x = k π/256 + r` with `k = round(256 x / π)` (Cody-Waite reduction with a
//! two-part constant) and `|r| <= π/512`, then `sin x = S_k cos r + C_k sin r` and
//! `cos x = C_k cos r − S_k sin r` with `(C_k, S_k) = (cos kπ/256, sin kπ/256)` from a
//! 512-entry table, and short polynomials for `sin r` and `cos r − 1`. The table is built at
//! compile time with the fdlibm kernel polynomials (on `[0, π/4]`, the rest by symmetry), so it
//! is the same on every platform. Arguments with `|x| >= REDUCTION_BOUND` (and NaN / ±∞) fall
//! back to [`f64::sin_cos`]. Agrees with `f64::sin_cos` to within 1e-15 absolute for every
//! input (measured max 1.1e-16 on 2·10^7 random angles in [−40, 40]).

/// Largest `|x|` (exclusive) handled by the fast path; 2^13.
///
/// Then `k = round(256 x / π) < 2^20`, so `k·Q1` and `k·Q2` (constants of at most 33
/// significant bits) are exact and `x − k·Q1` is exact (Sterbenz); the third part of the
/// constant, left out, is below `2^20 Q3 = 1.7e-17`.
pub(crate) const REDUCTION_BOUND: f64 = 8_192.0;

// π/2 = P1 + P2 + P3 (fdlibm `__rem_pio2` constants pio2_1, pio2_2, pio2_2t).
const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000); // 1.57079632673412561417e+00
const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000); // 6.07710050630396597660e-11
const P3: f64 = f64::from_bits(0x3BA3_198A_2E03_7073); // 2.02226624879595063154e-21
/// Table steps in a quarter turn (a power of two).
const QUARTER: usize = 128;
/// The table's step π/256 = (P1 + P2 + P3) / 128, each part scaled exactly.
pub(crate) const Q1: f64 = P1 / QUARTER as f64;
pub(crate) const Q2: f64 = P2 / QUARTER as f64;
const Q3: f64 = P3 / QUARTER as f64;
/// 256/π: multiplying by it counts table steps.
pub(crate) const INV_STEP: f64 = 2.0 * QUARTER as f64 / core::f64::consts::PI;
/// Table entries: a full turn.
pub(crate) const ENTRIES: usize = 4 * QUARTER;
/// 1.5·2^52: adding and subtracting it rounds to the nearest integer.
pub(crate) const TOINT: f64 = 6_755_399_441_055_744.0;

/// The largest `r²` (a little above `(π/512)²`: `k` is rounded from `x·INV_STEP`).
const Z_MAX: f64 = 3.8e-5;
// sin r = r + r³ (A1 + r² A2) (Taylor; the first dropped term, r⁷/7!, is below 1e-19) and
// cos r − 1 = r² (B1 + r² B2) with B2 = 1/4! − 0.8941 Z_MAX/6!: the dropped −r⁶/6! shared out
// over `r² <= Z_MAX` (the error `r⁴ (B2 − 1/4!) + r⁶/6!` then equioscillates: at most 8e-18,
// against 7.4e-17 for the plain Taylor `1/4!`).
pub(crate) const A1: f64 = -1.0 / 6.0;
pub(crate) const A2: f64 = 1.0 / 120.0;
pub(crate) const B1: f64 = -0.5;
pub(crate) const B2: f64 = 1.0 / 24.0 - 0.8941 * Z_MAX / 720.0;

// fdlibm kernel coefficients (k_sin.c `__kernel_sin`, k_cos.c `__kernel_cos`;
// also musl `__sin` / `__cos`), used to build the table. Hex bit patterns as given in fdlibm.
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

/// fdlibm `__kernel_sin(x, y, 1)`: `sin(x + y)` for `|x| <= π/4`, `|y| < ulp(x)`.
const fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// fdlibm `__kernel_cos(x, y)`: `cos(x + y)` for `|x| <= π/4`, `|y| < ulp(x)`.
const fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w1 = 1.0 - hz;
    w1 + (((1.0 - w1) - hz) + (z * r - x * y))
}

/// `(cos kπ/256, sin kπ/256)` for `k` in `0..512`: the fdlibm kernels on the first octant
/// (the angle `j π/256` as `j Q1` exactly plus a two-part tail), the rest by the exact
/// symmetries `cos(π/2 − θ) = sin θ` and quarter turns.
const fn table() -> [[f64; 2]; ENTRIES] {
    let mut octant = [[0.0f64; 2]; QUARTER / 2 + 1];
    let mut j = 0;
    while j <= QUARTER / 2 {
        let jf = j as f64;
        let hi = jf * Q1; // exact
        let lo = jf * Q2 + jf * Q3;
        let x = hi + lo;
        let y = lo - (x - hi); // Fast2Sum: |hi| >= |lo|
        octant[j] = [kernel_cos(x, y), kernel_sin(x, y)];
        j += 1;
    }
    let mut out = [[0.0f64; 2]; ENTRIES];
    let mut k = 0;
    while k < ENTRIES {
        let within = k % QUARTER;
        let [c, s] = if within <= QUARTER / 2 {
            octant[within]
        } else {
            let [c, s] = octant[QUARTER - within];
            [s, c]
        };
        out[k] = match k / QUARTER {
            0 => [c, s],
            1 => [-s, c],
            2 => [-c, -s],
            _ => [s, -c],
        };
        k += 1;
    }
    out
}

/// `(cos kπ/256, sin kπ/256)`, built at compile time.
pub(crate) static TABLE: [[f64; 2]; ENTRIES] = table();

/// Returns `(sin(x), cos(x))`, matching [`f64::sin_cos`] to within 1e-15 absolute
/// (measured 1.1e-16) for every input, faster for `|x| < 2^13`. The error is absolute, not
/// relative: near a zero of sine or cosine the small one carries that absolute error (what a
/// unit heading needs). Below `REDUCTION_BOUND` the result is the same bits on every
/// platform; above it, it is the platform's `sin_cos`.
///
/// `sin_cos(0.0) == (0.0, 1.0)` exactly (also for `-0.0`, whose sine may come out `+0.0`);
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
    let t = x * INV_STEP + TOINT;
    let k = t - TOINT;
    // The low bits of `t` are `k` in two's complement: `k mod 512`.
    let [c, s] = TABLE[(t.to_bits() & (ENTRIES as u64 - 1)) as usize];
    let r = (x - k * Q1) - k * Q2;
    let z = r * r;
    let sin_r = r + r * z * (A1 + z * A2);
    let cos_r_1 = z * (B1 + z * B2);
    (s + (s * cos_r_1 + c * sin_r), c + (c * cos_r_1 - s * sin_r))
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
        let b = REDUCTION_BOUND;
        check("[-bound,bound]", uniform(300_000, -b, b, 12345));
        check("past the bound", uniform(20_000, -1.1e6, 1.1e6, 54321));
    }

    /// Around multiples of π/512: the table's entries (even multiples) and the points where
    /// the nearest entry changes (odd multiples), where `r` is largest.
    #[test]
    fn near_table_steps_and_midpoints() {
        let step = core::f64::consts::PI / 512.0;
        let mut xs = Vec::new();
        for k in -20_000i32..=20_000 {
            let m = f64::from(k) * step;
            let (mut up, mut dn) = (m, m);
            for _ in 0..4 {
                (up, dn) = (up.next_up(), dn.next_down());
                xs.extend([up, dn]);
            }
            xs.extend([m, m + 1e-12, m - 1e-12, m + 1e-9, m - 1e-9]);
        }
        check("k*pi/512", xs);
    }

    /// Each entry is within about half an ulp of the exact value (std's `sin_cos` of the
    /// rounded angle, corrected by the angle's rounding error to first order).
    #[test]
    fn table_entries_are_nearly_exact() {
        for (k, &[c, s]) in TABLE.iter().enumerate() {
            let kf = k as f64;
            // kπ/256 = x + dx: x rounded, dx its error (from the three-part constant).
            let x = kf * (Q1 + Q2);
            let dx = ((kf * Q1 - x) + kf * Q2) + kf * Q3;
            let (es, ec) = x.sin_cos();
            let (es, ec) = (es + ec * dx, ec - es * dx);
            assert!((s - es).abs() <= 1.2e-16, "sin entry {k}: {s:e} vs {es:e}");
            assert!((c - ec).abs() <= 1.2e-16, "cos entry {k}: {c:e} vs {ec:e}");
        }
        assert_eq!(TABLE[0], [1.0, 0.0]);
        assert_eq!(TABLE[QUARTER], [0.0, 1.0]);
        assert_eq!(TABLE[2 * QUARTER], [-1.0, -0.0]);
    }

    #[test]
    fn special_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0), (0.0, 1.0));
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
