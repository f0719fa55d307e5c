//! A frame's loops in SSE2 lanes, two edges at a time (SSE2 is part of every x86-64 CPU).
//!
//! Each function does the same operations in the same order as the scalar code it stands
//! for, lane by lane, so the results are the same bits on every platform; each returns how
//! far it got (nothing off x86-64), and the caller's scalar loop does the rest.

use kurbo::{Point, Vec2};

use crate::Edge;

#[cfg(test)]
std::thread_local! {
    /// Tests set this to have the lanes do nothing, so the scalar loops do everything, as on
    /// a platform without SSE2 lanes.
    pub(crate) static PLAIN: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether the lanes stand aside (only ever in tests).
fn plain() -> bool {
    #[cfg(test)]
    return PLAIN.with(std::cell::Cell::get);
    #[cfg(not(test))]
    false
}

/// The state of the second pass's two running sums (chain 0 in lane 0, chain 1 in lane 1):
/// the position reached, the sum of the positions written and the least edge length.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk {
    pub(crate) pos: [Vec2; 2],
    pub(crate) sum: [Vec2; 2],
    pub(crate) least: [f64; 2],
}

impl Default for Walk {
    fn default() -> Self {
        Walk {
            pos: [Vec2::ZERO; 2],
            sum: [Vec2::ZERO; 2],
            least: [f64::INFINITY; 2],
        }
    }
}

/// Writes `(cos, sin)` of `a_i + t b_i` into `out[i]` ([`crate::sincos::reduced`] of each);
/// returns how many it wrote, from the start. Only valid where every heading is in the fast
/// path's range.
pub(crate) fn units(a: &[f64], b: &[f64], t: f64, out: &mut [Point]) -> usize {
    if plain() {
        return 0;
    }
    #[cfg(target_arch = "x86_64")]
    return sse2::units(a, b, t, None, out).0;
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (a, b, t, out);
        0
    }
}

/// [`units`], and the closing sums of the edges written, in two lanes (even and odd edges):
/// `Σ L cos, Σ L sin, E, F, G` as in the frame's first pass.
pub(crate) fn units_and_sums(
    a: &[f64],
    b: &[f64],
    edges: &[Edge],
    t: f64,
    out: &mut [Point],
) -> (usize, [[f64; 2]; 5]) {
    if plain() {
        return (0, [[0.0; 2]; 5]);
    }
    #[cfg(target_arch = "x86_64")]
    return sse2::units(a, b, t, Some(edges), out);
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (a, b, edges, t, out);
        (0, [[0.0; 2]; 5])
    }
}

/// The second pass without pinned edges over `out[i]` (chain 0) and `out[q + i]` (chain 1)
/// side by side: each unit heading replaced by its chain's position, the position advanced by
/// the edge `L_i(t) - ½ W_i² (λ1 cos + λ2 sin)`. Returns how many steps it took (each chain
/// from its start).
pub(crate) fn walk(
    out: &mut [Point],
    edges: &[Edge],
    t: f64,
    lambda: (f64, f64),
    q: usize,
    state: &mut Walk,
) -> usize {
    if plain() {
        return 0;
    }
    #[cfg(target_arch = "x86_64")]
    return sse2::walk(out, edges, t, lambda, q, state);
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (out, edges, t, lambda, q, state);
        0
    }
}

/// The lanes: SSE2 registers, with the AVX instruction encoding where the CPU has it (three
/// operands instead of two, so far fewer register copies; the same operations, not FMA, so the
/// same bits).
#[cfg(target_arch = "x86_64")]
mod sse2 {
    use core::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_castpd_si128, _mm_cvtsd_f64, _mm_cvtsi128_si64, _mm_min_pd,
        _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_setzero_pd, _mm_sub_pd, _mm_unpackhi_epi64,
        _mm_unpackhi_pd, _mm_unpacklo_pd,
    };

    use kurbo::{Point, Vec2};

    use super::Walk;
    use crate::sincos::{A1, A2, B1, B2, ENTRIES, INV_STEP, Q1, Q2, TABLE, TOINT};
    use crate::Edge;

    /// The lanes of `v`, low first.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn lanes(v: __m128d) -> [f64; 2] {
        [_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))]
    }

    /// The point `(low, high)` of `v`.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn point(v: __m128d) -> Point {
        let [x, y] = lanes(v);
        Point::new(x, y)
    }

    /// Constants of [`crate::sincos::reduced`], one in each lane.
    #[derive(Clone, Copy)]
    struct Constants {
        inv: __m128d,
        toint: __m128d,
        q1: __m128d,
        q2: __m128d,
        a1: __m128d,
        a2: __m128d,
        b1: __m128d,
        b2: __m128d,
    }

    /// The first half of [`crate::sincos::reduced`] of both lanes of `x`: the table entries
    /// `(c, s)`, the remainder `r` and its square `z`.
    #[derive(Clone, Copy)]
    struct Reduced {
        c: __m128d,
        s: __m128d,
        r: __m128d,
        z: __m128d,
    }

    /// The headings `a + t b` of the pair at `i` (`a[i]` low, `a[i + 1]` high), reduced.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn reduce(a: &[f64], b: &[f64], i: usize, t: __m128d, k: &Constants) -> Reduced {
        let x = _mm_add_pd(
            _mm_set_pd(a[i + 1], a[i]),
            _mm_mul_pd(t, _mm_set_pd(b[i + 1], b[i])),
        );
        let steps = _mm_add_pd(_mm_mul_pd(x, k.inv), k.toint);
        let n = _mm_sub_pd(steps, k.toint);
        let bits = _mm_castpd_si128(steps);
        let mask = ENTRIES as i64 - 1;
        let [c0, s0] = TABLE[(_mm_cvtsi128_si64(bits) & mask) as usize];
        let high = _mm_cvtsi128_si64(_mm_unpackhi_epi64(bits, bits));
        let [c1, s1] = TABLE[(high & mask) as usize];
        let r = _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(n, k.q1)), _mm_mul_pd(n, k.q2));
        Reduced {
            c: _mm_set_pd(c1, c0),
            s: _mm_set_pd(s1, s0),
            r,
            z: _mm_mul_pd(r, r),
        }
    }

    /// The second half of [`crate::sincos::reduced`]: `(cos, sin)` of both lanes.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn finish(v: Reduced, k: &Constants) -> (__m128d, __m128d) {
        let Reduced { c, s, r, z } = v;
        let sin_r = _mm_add_pd(
            r,
            _mm_mul_pd(_mm_mul_pd(r, z), _mm_add_pd(k.a1, _mm_mul_pd(z, k.a2))),
        );
        let cos_r_1 = _mm_mul_pd(z, _mm_add_pd(k.b1, _mm_mul_pd(z, k.b2)));
        let sin = _mm_add_pd(s, _mm_add_pd(_mm_mul_pd(s, cos_r_1), _mm_mul_pd(c, sin_r)));
        let cos = _mm_add_pd(c, _mm_sub_pd(_mm_mul_pd(c, cos_r_1), _mm_mul_pd(s, sin_r)));
        (cos, sin)
    }

    /// The closing sums' lanes: `Σ L cos, Σ L sin, E, F, G`.
    struct Sums([__m128d; 5]);

    impl Sums {
        /// Adds edges `e0` (low lane) and `e1` (high) with unit headings `(cos, sin)`.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn add(&mut self, e0: &Edge, e1: &Edge, t: __m128d, cos: __m128d, sin: __m128d) {
            let l = _mm_add_pd(
                _mm_set_pd(e1.l, e0.l),
                _mm_mul_pd(t, _mm_set_pd(e1.dl, e0.dl)),
            );
            let w2 = _mm_set_pd(e1.w2, e0.w2);
            let (wc, ws) = (_mm_mul_pd(w2, cos), _mm_mul_pd(w2, sin));
            let acc = &mut self.0;
            acc[0] = _mm_add_pd(acc[0], _mm_mul_pd(l, cos));
            acc[1] = _mm_add_pd(acc[1], _mm_mul_pd(l, sin));
            acc[2] = _mm_add_pd(acc[2], _mm_mul_pd(wc, cos));
            acc[3] = _mm_add_pd(acc[3], _mm_mul_pd(ws, cos));
            acc[4] = _mm_add_pd(acc[4], _mm_mul_pd(ws, sin));
        }
    }

    /// The two loops, compiled for the target feature given (the helpers they call are
    /// inlined into each).
    macro_rules! loops {
        ($feature:literal, $units:ident, $walk:ident) => {
            /// The headings four at a time, with the instructions of `$feature` (two independent pairs, so that one pair's long chain of
            /// dependent steps overlaps the other's), with the closing sums when `edges` are given;
            /// returns how many it wrote (a multiple of 4) and the sums' lanes.
            #[target_feature(enable = $feature)]
            fn $units(
                a: &[f64],
                b: &[f64],
                t: f64,
                edges: Option<&[Edge]>,
                out: &mut [Point],
            ) -> (usize, [[f64; 2]; 5]) {
                let splat = _mm_set1_pd;
                let k = Constants {
                    inv: splat(INV_STEP),
                    toint: splat(TOINT),
                    q1: splat(Q1),
                    q2: splat(Q2),
                    a1: splat(A1),
                    a2: splat(A2),
                    b1: splat(B1),
                    b2: splat(B2),
                };
                let tv = splat(t);
                let mut sums = Sums([_mm_setzero_pd(); 5]);
                let n = a.len().min(b.len()).min(out.len());
                let n = edges.map_or(n, |e| e.len().min(n));
                let quads = n / 4;
                if quads == 0 {
                    return (0, [[0.0; 2]; 5]);
                }
                // Software-pipelined: each step reduces the next four headings and finishes the
                // four reduced in the step before, so that the two halves' chains of dependent
                // steps overlap (the last step reduces its own four again, unused).
                let mut pending = [reduce(a, b, 0, tv, &k), reduce(a, b, 2, tv, &k)];
                for q in 0..quads {
                    let i = 4 * q;
                    let ahead = 4 * (q + 1).min(quads - 1);
                    let next = [reduce(a, b, ahead, tv, &k), reduce(a, b, ahead + 2, tv, &k)];
                    let (cos0, sin0) = finish(pending[0], &k);
                    let (cos1, sin1) = finish(pending[1], &k);
                    let u = &mut out[i..i + 4];
                    u[0] = point(_mm_unpacklo_pd(cos0, sin0));
                    u[1] = point(_mm_unpackhi_pd(cos0, sin0));
                    u[2] = point(_mm_unpacklo_pd(cos1, sin1));
                    u[3] = point(_mm_unpackhi_pd(cos1, sin1));
                    if let Some(e) = edges {
                        let e = &e[i..i + 4];
                        sums.add(&e[0], &e[1], tv, cos0, sin0);
                        sums.add(&e[2], &e[3], tv, cos1, sin1);
                    }
                    pending = next;
                }
                let done = 4 * quads;
                (done, sums.0.map(|v| lanes(v)))
            }

            /// [`super::walk`], with the instructions of `$feature`.
            #[target_feature(enable = $feature)]
            fn $walk(
                out: &mut [Point],
                edges: &[Edge],
                t: f64,
                (lambda1, lambda2): (f64, f64),
                q: usize,
                state: &mut Walk,
            ) -> usize {
                if out.len() < 2 * q || edges.len() < 2 * q {
                    return 0;
                }
                let (o0, o1) = out.split_at_mut(q);
                let (e0, e1) = edges.split_at(q);
                let (tv, half) = (_mm_set1_pd(t), _mm_set1_pd(0.5));
                let (l1, l2) = (_mm_set1_pd(lambda1), _mm_set1_pd(lambda2));
                let [p0, p1] = state.pos;
                let [s0, s1] = state.sum;
                let (mut px, mut py) = (_mm_set_pd(p1.x, p0.x), _mm_set_pd(p1.y, p0.y));
                let (mut sx, mut sy) = (_mm_set_pd(s1.x, s0.x), _mm_set_pd(s1.y, s0.y));
                let mut least = _mm_set_pd(state.least[1], state.least[0]);
                for ((u0, u1), (f0, f1)) in o0.iter_mut().zip(&mut o1[..q]).zip(e0.iter().zip(e1)) {
                    let (c, s) = (_mm_set_pd(u1.x, u0.x), _mm_set_pd(u1.y, u0.y));
                    let base = _mm_add_pd(
                        _mm_set_pd(f1.l, f0.l),
                        _mm_mul_pd(tv, _mm_set_pd(f1.dl, f0.dl)),
                    );
                    let w = _mm_mul_pd(half, _mm_set_pd(f1.w2, f0.w2));
                    let tweak = _mm_add_pd(_mm_mul_pd(l1, c), _mm_mul_pd(l2, s));
                    let l = _mm_sub_pd(base, _mm_mul_pd(w, tweak));
                    least = _mm_min_pd(l, least);
                    *u0 = point(_mm_unpacklo_pd(px, py));
                    *u1 = point(_mm_unpackhi_pd(px, py));
                    sx = _mm_add_pd(sx, px);
                    sy = _mm_add_pd(sy, py);
                    px = _mm_add_pd(px, _mm_mul_pd(l, c));
                    py = _mm_add_pd(py, _mm_mul_pd(l, s));
                }
                let ([x0, x1], [y0, y1]) = (lanes(px), lanes(py));
                state.pos = [Vec2::new(x0, y0), Vec2::new(x1, y1)];
                let ([x0, x1], [y0, y1]) = (lanes(sx), lanes(sy));
                state.sum = [Vec2::new(x0, y0), Vec2::new(x1, y1)];
                state.least = lanes(least);
                q
            }
        };
    }

    loops!("sse2", units_sse2, walk_sse2);
    loops!("avx", units_avx, walk_avx);

    /// The SSE2 encoding gives the same bits as the AVX one (where the CPU has AVX: without
    /// it there is only the SSE2 one, which the other tests run).
    #[cfg(test)]
    #[test]
    #[allow(unsafe_code)]
    fn both_encodings_agree() {
        if !avx() {
            return;
        }
        let n = 1003;
        let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.731).sin() * 50.0).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.377).cos() * 9.0).collect();
        let edges: Vec<Edge> = (0..n)
            .map(|i| Edge {
                l: 1.0 + (i % 7) as f64,
                dl: (i % 5) as f64 - 2.0,
                w2: 1.0 / (1 + i % 11) as f64,
            })
            .collect();
        let key = |p: &[Point]| -> Vec<(u64, u64)> {
            p.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
        };
        let (mut o1, mut o2) = (vec![Point::ZERO; n], vec![Point::ZERO; n]);
        // SAFETY: SSE2 is part of the x86-64 baseline; the CPU has AVX (checked above).
        let (s1, s2) = unsafe {
            (
                units_sse2(&a, &b, 0.41, Some(&edges), &mut o1),
                units_avx(&a, &b, 0.41, Some(&edges), &mut o2),
            )
        };
        assert_eq!(key(&o1), key(&o2));
        assert_eq!(s1.0, s2.0);
        assert_eq!(
            s1.1.map(|l| l.map(f64::to_bits)),
            s2.1.map(|l| l.map(f64::to_bits))
        );
        let (mut w1, mut w2) = (Walk::default(), Walk::default());
        // SAFETY: as above.
        let (d1, d2) = unsafe {
            (
                walk_sse2(&mut o1, &edges, 0.41, (0.3, -0.2), n / 2, &mut w1),
                walk_avx(&mut o2, &edges, 0.41, (0.3, -0.2), n / 2, &mut w2),
            )
        };
        assert_eq!(d1, d2);
        assert_eq!(key(&o1), key(&o2));
        let state = |w: &Walk| {
            let v = [w.pos[0], w.pos[1], w.sum[0], w.sum[1]].map(|v| v.to_point());
            (key(&v), w.least.map(f64::to_bits))
        };
        assert_eq!(state(&w1), state(&w2));
    }

    /// Whether the CPU has AVX (std caches the answer).
    fn avx() -> bool {
        std::arch::is_x86_feature_detected!("avx")
    }

    /// [`units_sse2`], with AVX encoding where the CPU has it.
    pub(super) fn units(
        a: &[f64],
        b: &[f64],
        t: f64,
        edges: Option<&[Edge]>,
        out: &mut [Point],
    ) -> (usize, [[f64; 2]; 5]) {
        #[allow(unsafe_code)]
        if avx() {
            // SAFETY: the CPU has AVX (checked just above).
            unsafe { units_avx(a, b, t, edges, out) }
        } else {
            // SAFETY: SSE2, the one target feature `units_sse2` enables, is part of the x86-64
            // baseline: every x86-64 CPU has it, and the compiler assumes it for all x86-64 code.
            unsafe { units_sse2(a, b, t, edges, out) }
        }
    }

    /// [`walk_sse2`], with AVX encoding where the CPU has it.
    pub(super) fn walk(
        out: &mut [Point],
        edges: &[Edge],
        t: f64,
        lambda: (f64, f64),
        q: usize,
        state: &mut Walk,
    ) -> usize {
        #[allow(unsafe_code)]
        if avx() {
            // SAFETY: the CPU has AVX (checked just above).
            unsafe { walk_avx(out, edges, t, lambda, q, state) }
        } else {
            // SAFETY: SSE2 is part of the x86-64 baseline (see `units`).
            unsafe { walk_sse2(out, edges, t, lambda, q, state) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sincos;

    /// xorshift64 mapped to uniform [lo, hi).
    fn uniform(n: usize, lo: f64, hi: f64, mut st: u64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                lo + (hi - lo) * ((st >> 11) as f64 * (1.0 / (1u64 << 53) as f64))
            })
            .collect()
    }

    fn edges(n: usize, seed: u64) -> Vec<Edge> {
        let l = uniform(n, 0.0, 3.0, seed);
        let dl = uniform(n, -2.0, 2.0, seed ^ 0x55);
        let w2 = uniform(n, 1e-8, 1.0, seed ^ 0xAA);
        (0..n)
            .map(|i| Edge {
                l: l[i],
                dl: dl[i],
                w2: w2[i],
            })
            .collect()
    }

    fn bits(p: &[Point]) -> Vec<(u64, u64)> {
        p.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
    }

    /// The plain loop the lanes stand for.
    fn plain_units(a: &[f64], b: &[f64], t: f64) -> Vec<Point> {
        a.iter()
            .zip(b)
            .map(|(&a, &b)| {
                let (sin, cos) = sincos::reduced(a + t * b);
                Point::new(cos, sin)
            })
            .collect()
    }

    /// Every count from 0 to 13 (the lanes' remainders) and a long run, headings of many turns.
    #[test]
    fn units_are_the_plain_loop_bit_for_bit() {
        for n in (0..14).chain([1001]) {
            let a = uniform(n, -60.0, 60.0, 3 + n as u64);
            let b = uniform(n, -10.0, 10.0, 7 + n as u64);
            for t in [0.37, 1e-9, 0.999_999, -0.25] {
                let mut out = vec![Point::ZERO; n];
                let done = units(&a, &b, t, &mut out);
                assert!(done <= n && done.is_multiple_of(4));
                #[cfg(target_arch = "x86_64")]
                assert_eq!(done, n / 4 * 4, "the lanes did not run");
                for i in done..n {
                    let (sin, cos) = sincos::reduced(a[i] + t * b[i]);
                    out[i] = Point::new(cos, sin);
                }
                assert_eq!(
                    bits(&out),
                    bits(&plain_units(&a, &b, t)),
                    "n = {n}, t = {t}"
                );
            }
        }
    }

    /// The sums as the frame's scalar pass gathers them: even and odd edges in two lanes.
    #[test]
    fn sums_are_the_plain_lanes_bit_for_bit() {
        for n in [0, 3, 4, 8, 9, 1000] {
            let a = uniform(n, -7.0, 7.0, 11);
            let b = uniform(n, -4.0, 4.0, 13);
            let e = edges(n, 17);
            let t = 0.61;
            let mut out = vec![Point::ZERO; n];
            let (done, got) = units_and_sums(&a, &b, &e, t, &mut out);
            #[cfg(target_arch = "x86_64")]
            assert_eq!(done, n / 4 * 4, "the lanes did not run");
            let units = plain_units(&a, &b, t);
            assert_eq!(bits(&out[..done]), bits(&units[..done]));
            let mut want = [[0.0f64; 2]; 5];
            for (i, (u, e)) in units[..done].iter().zip(&e).enumerate() {
                let k = i % 2;
                let l = e.l + t * e.dl;
                let (wc, ws) = (e.w2 * u.x, e.w2 * u.y);
                want[0][k] += l * u.x;
                want[1][k] += l * u.y;
                want[2][k] += wc * u.x;
                want[3][k] += ws * u.x;
                want[4][k] += ws * u.y;
            }
            let to_bits = |s: [[f64; 2]; 5]| s.map(|l| l.map(f64::to_bits));
            assert_eq!(to_bits(got), to_bits(want), "n = {n}");
        }
    }

    /// The two runs walked in step, as the frame's scalar pass walks them.
    #[test]
    fn walk_is_the_plain_walk_bit_for_bit() {
        for m in [0, 1, 2, 5, 64, 999] {
            let q = m / 2;
            let e = edges(m, 23);
            let u = plain_units(&uniform(m, -5.0, 5.0, 29), &uniform(m, -1.0, 1.0, 31), 0.3);
            let (t, lambda) = (0.3, (0.7, -1.3));
            let mut got = u.clone();
            let mut w = Walk::default();
            let done = walk(&mut got, &e, t, lambda, q, &mut w);
            assert!(done == 0 || done == q);
            #[cfg(target_arch = "x86_64")]
            assert_eq!(done, q, "the lanes did not run");
            let mut want = u.clone();
            let mut v = Walk::default();
            for i in 0..done {
                for (c, j) in [(0, i), (1, q + i)] {
                    let (p, f) = (want[j], &e[j]);
                    let l = f.l + t * f.dl - 0.5 * f.w2 * (lambda.0 * p.x + lambda.1 * p.y);
                    v.least[c] = if l < v.least[c] { l } else { v.least[c] };
                    want[j] = v.pos[c].to_point();
                    v.sum[c] += v.pos[c];
                    v.pos[c] += Vec2::new(l * p.x, l * p.y);
                }
            }
            assert_eq!(bits(&got), bits(&want), "m = {m}");
            let state = |w: &Walk| {
                let v = [w.pos[0], w.pos[1], w.sum[0], w.sum[1]];
                (
                    v.map(|v| (v.x.to_bits(), v.y.to_bits())),
                    w.least.map(f64::to_bits),
                )
            };
            assert_eq!(state(&w), state(&v), "m = {m}");
        }
    }
}
