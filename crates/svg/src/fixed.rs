//! Fast, exact fixed-point formatting of `f64` (the SVG writers' number), byte-identical to
//! `format!("{:.*}", decimals, x)` followed by trimming trailing zeros and
//! the decimal point, with `-0` written as `0`.

/// Two ASCII digits for every value `0..100`.
const DIGIT_PAIRS: &[u8; 200] = b"\
    0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

/// `10^i` for `i` in `0..=20`.
const POW10: [u128; 21] = {
    let mut t = [1u128; 21];
    let mut i = 1;
    while i < 21 {
        t[i] = t[i - 1] * 10;
        i += 1;
    }
    t
};

/// Scratch buffer size; outputs are at most 1 + 16 + 1 + 20 bytes (sign,
/// integer part below 2^53, point, fraction) or 1 + 21 (integers < 1e21).
const BUF: usize = 64;

/// Appends `x` rounded to `decimals` decimals, trailing zeros (and a
/// trailing `.`) dropped, and `-0` written as `0`.
///
/// Rounding is exact: the binary value of `x` is rounded half-to-even,
/// exactly like `format!("{:.*}", decimals, x)`, of which this is a faster
/// replacement (the output is byte-identical after the trimming above).
///
/// Preconditions (checked only with `debug_assert!`): `x` is finite,
/// `x != 0`, `decimals <= 20` and `|x| < 1e21`.
///
/// (`3.14159` at 3 decimals is `3.142`, `-2.5` at 0 is `-2`: half to even, `-0.0001` at 3
/// is `0`; the tests compare it with std on over a million values.)
pub(crate) fn push_fixed(out: &mut String, x: f64, decimals: u32) {
    debug_assert!(x.is_finite() && x != 0.0 && x.abs() < 1e21 && decimals <= 20);
    let bits = x.to_bits();
    let neg = bits >> 63 != 0;
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    // x = ±m · 2^e exactly, with m < 2^53.
    let (m, e) = if biased == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), biased - 1075)
    };
    let d = decimals as usize;
    let shift = e.unsigned_abs();
    let q = if e >= 0 {
        // An integer below 1e21 < 2^70.
        u128::from(m) << e
    } else if shift <= 120 {
        // n = |x| · 10^d · 2^shift exactly; n < 2^53 · 10^20 < 2^120.
        let n = u128::from(m) * POW10[d];
        // Round half to even: add 2^(shift-1) - 1, plus 1 if n >> shift is odd.
        match u64::try_from(n) {
            // Common (e.g. |x| >= 2^-11 with d <= 3): u64 cannot overflow.
            Ok(n) if n >> 63 == 0 && shift < 64 => {
                u128::from((n + (1 << (shift - 1)) - 1 + ((n >> shift) & 1)) >> shift)
            }
            _ => (n + (1u128 << (shift - 1)) - 1 + ((n >> shift) & 1)) >> shift,
        }
    } else {
        // |x| · 10^d < 2^120 / 2^121 = 1/2: rounds to zero.
        0
    };
    if q == 0 {
        out.push('0');
        return;
    }
    // q = int · 10^d + fract; d == 0 when x is an integer (e >= 0).
    let d = if e >= 0 { 0 } else { d };
    let (int, fract) = match (u64::try_from(q), u64::try_from(POW10[d])) {
        (Ok(q), Ok(p)) => (u128::from(q / p), u128::from(q % p)),
        _ => (q / POW10[d], q % POW10[d]),
    };
    let mut buf = [b'0'; BUF];
    let (mut start, mut end) = (BUF, BUF);
    if fract != 0 {
        // The fraction, zero-padded to d digits, ends the buffer; cut its
        // trailing zeros (it has a nonzero digit, so this stops).
        write_digits(&mut buf, BUF, fract);
        while buf[end - 1] == b'0' {
            end -= 1;
        }
        start = BUF - d - 1;
        buf[start] = b'.';
    }
    start = write_digits(&mut buf, start, int);
    if neg {
        start -= 1;
        buf[start] = b'-';
    }
    // All bytes are ASCII; `& 0x7f` lets the compiler use the one-byte path
    // of `push`. (`push_str(unsafe { from_utf8_unchecked(..) })` measured
    // ~15-20% faster overall; `push_str(from_utf8(..)?)` was slower.)
    out.reserve(end - start);
    for &b in &buf[start..end] {
        out.push(char::from(b & 0x7f));
    }
}

/// Writes the decimal digits of `q` so that they end at `buf[end]`,
/// returning the index of the first digit.
#[inline(always)]
fn write_digits(buf: &mut [u8; BUF], end: usize, mut q: u128) -> usize {
    let mut pos = end;
    while q > u128::from(u64::MAX) {
        // Rare (q >= 2^64): peel off 19 digits at a time.
        const CHUNK: u128 = 10_000_000_000_000_000_000;
        let lo = (q % CHUNK) as u64;
        q /= CHUNK;
        write_u64(buf, pos, lo);
        // The buffer is pre-filled with '0', which pads `lo` to 19 digits.
        pos -= 19;
    }
    write_u64(buf, pos, q as u64)
}

/// Writes the digits of `v` so that they end at `buf[end]`; returns the start.
#[inline(always)]
fn write_u64(buf: &mut [u8; BUF], mut end: usize, mut v: u64) -> usize {
    while v >= 100 {
        let r = (v % 100) as usize * 2;
        v /= 100;
        end -= 2;
        buf[end..end + 2].copy_from_slice(&DIGIT_PAIRS[r..r + 2]);
    }
    if v >= 10 {
        let r = v as usize * 2;
        end -= 2;
        buf[end..end + 2].copy_from_slice(&DIGIT_PAIRS[r..r + 2]);
    } else {
        end -= 1;
        buf[end] = b'0' + v as u8;
    }
    end
}

#[cfg(test)]
mod tests {
    use super::push_fixed;
    use std::fmt::Write as _;

    /// The reference implementation that `push_fixed` must match exactly.
    fn push_fixed_std(out: &mut String, x: f64, decimals: usize) {
        let start = out.len();
        let _ = write!(out, "{:.*}", decimals, x);
        if out[start..].contains('.') {
            let trimmed = out[start..].trim_end_matches('0').trim_end_matches('.');
            out.truncate(start + trimmed.len());
        }
        if &out[start..] == "-0" {
            out.truncate(start);
            out.push('0');
        }
    }

    /// Hand-checked outputs (`{:.*}` agrees), also used as seeds by `run`.
    const CASES: [(f64, u32, &str); 18] = [
        (0.125, 2, "0.12"), // exact ties round half to even
        (0.375, 2, "0.38"),
        (2.5, 0, "2"),
        (0.5, 0, "0"),
        (1.5, 0, "2"),
        (-0.5, 0, "0"),
        (0.45, 1, "0.5"),   // 0.45 is really 0.450000000000000011...
        (2.675, 2, "2.67"), // 2.675 is really 2.67499999999999982...
        (1.0000000000000002, 15, "1"),
        (1.0000000000000002, 16, "1.0000000000000002"),
        (0.9995, 3, "1"),
        (9.9999999, 2, "10"),
        (-999.9996, 3, "-1000"),
        (0.005, 3, "0.005"),
        (-0.0001, 3, "0"),
        (5e-324, 20, "0"),
        (1e20, 3, "100000000000000000000"),
        (0.1 + 0.2, 17, "0.30000000000000004"),
    ];

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            // xorshift64*
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
        /// Uniform in [0, 1).
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Bit-level `next_up` (towards +inf); zero, NaN and inf give junk
    /// (NaN), which `check3` filters out.
    fn next_up(x: f64) -> f64 {
        let b = x.to_bits();
        f64::from_bits(if x > 0.0 { b + 1 } else { b.wrapping_sub(1) })
    }

    fn next_down(x: f64) -> f64 {
        -next_up(-x)
    }

    /// Compares one value (and its neighbours) at one precision; returns
    /// how many values satisfying the preconditions were checked.
    fn check3(x: f64, d: u32, a: &mut String, b: &mut String) -> u64 {
        let mut n = 0;
        for y in [x, next_up(x), next_down(x)] {
            for y in [y, -y] {
                if !(y.is_finite() && y != 0.0 && y.abs() < 1e21) {
                    continue;
                }
                a.clear();
                b.clear();
                push_fixed(a, y, d);
                push_fixed_std(b, y, d as usize);
                assert_eq!(a, b, "x = {y:e} ({:#x}), decimals = {d}", y.to_bits());
                n += 1;
            }
        }
        n
    }

    /// Runs every category `per` times for each precision 0..=20.
    fn run(per: u64, seed: u64) -> u64 {
        let (mut rng, mut a, mut b) = (Rng(seed), String::new(), String::new());
        let mut n = 0;
        let extra = [9.5, 99.95, 0.05, 0.0001, 1e21, 1e-20, 1234.5678];
        for d in 0..=20u32 {
            for x in CASES.iter().map(|c| c.0).chain(extra) {
                n += check3(x, d, &mut a, &mut b);
            }
            for p in -25..=21 {
                let t: f64 = format!("1e{p}").parse().unwrap();
                n += check3(t, d, &mut a, &mut b);
                // Just below a power of ten, so rounding may carry.
                n += check3(t - 0.5 * 10f64.powi(-(d as i32)), d, &mut a, &mut b);
            }
            for i in 1..=1000 {
                n += check3(f64::from_bits(i), d, &mut a, &mut b); // subnormals
                n += check3(f64::from_bits(1e21f64.to_bits() - i), d, &mut a, &mut b);
            }
            for _ in 0..per {
                let r = rng.next();
                // Random bit patterns (mostly rejected or tiny) ...
                n += check3(f64::from_bits(r), d, &mut a, &mut b);
                // ... and random mantissas with exponents in 2^-90..2^70.
                let e = rng.below(160) as i32 - 90;
                let x = f64::from_bits(r >> 12 | 1 << 62) * 2f64.powi(e);
                n += check3(x, d, &mut a, &mut b);
                // Typical SVG coordinates.
                n += check3(rng.unit() * 2000.0 - 1000.0, d, &mut a, &mut b);
                // Dyadic values k / 2^j, including exact halfway cases at j = d + 1.
                let j = if r & 1 == 0 {
                    d as i32 + 1
                } else {
                    rng.below(80) as i32
                };
                let k = (rng.next() >> (11 + rng.below(53))) | 1;
                n += check3(k as f64 * 2f64.powi(-j), d, &mut a, &mut b);
                // Near-halfway decimals k + 0.5 * 10^-d, and carries 10^p - tiny.
                let k = (rng.next() >> (10 + rng.below(54))) as f64;
                n += check3(k + 0.5 * 10f64.powi(-(d as i32)), d, &mut a, &mut b);
                let t = 10f64.powi(rng.below(40) as i32 - 19);
                n += check3(t - t * rng.unit() * 1e-12, d, &mut a, &mut b);
                // Integers of every size below 1e21.
                let big = (u128::from(rng.next()) << 64 | u128::from(rng.next())) % 10u128.pow(21);
                n += check3((big >> rng.below(70)) as f64, d, &mut a, &mut b);
            }
        }
        n
    }

    #[test]
    fn known_values() {
        for (x, d, want) in CASES {
            let (mut a, mut b) = (String::new(), String::new());
            push_fixed(&mut a, x, d);
            push_fixed_std(&mut b, x, d as usize);
            assert_eq!((a.as_str(), b.as_str()), (want, want), "{x:e} at {d}");
        }
    }

    #[test]
    fn matches_std() {
        // Roughly 1.1 million comparisons; about 1 s in debug builds.
        let n = run(1_000, 0x9e37_79b9_7f4a_7c15);
        assert!(n > 1_000_000, "{n}");
    }

    #[test]
    #[ignore = "big run: cargo test --release -- --ignored"]
    fn matches_std_big() {
        let n = run(50_000, 0x1234_5678_9abc_def1);
        println!("checked {n} values");
    }
}
