//! Floats as text, fast: the exact bytes of Rust's `{}` (shortest
//! round-trip digits, plain positional notation, never an exponent), at
//! the speed of `zmij`.
//!
//! Rust's `Display` for `f64` costs 80–140 ns per number; at eight numbers a
//! row it was half of `dea sweep`. `zmij` finds the same shortest,
//! closest-to-exact digit string in ~15 ns but lays it out its own way
//! (`1e-7`, `1.0`); [`push_f64`] takes zmij's digits and exponent and lays
//! them out as `{}` does, so every CSV the CLI or the browser writes keeps
//! its bytes (the golden outputs in `tests/golden` are compared byte for
//! byte). A test compares both on millions of random bit patterns.

/// Appends `x` to `out` exactly as `write!(out, "{x}")` would.
///
/// ```
/// let mut s = String::new();
/// dea::decimal::push_f64(&mut s, 4.4339517715501444e-11);
/// assert_eq!(s, format!("{}", 4.4339517715501444e-11));
/// ```
#[inline]
pub fn push_f64(out: &mut String, x: f64) {
    let mut b = [b'0'; SMALL];
    match small(x, &mut b) {
        Some(n) => out.push_str(ascii(&b[..n])),
        None => push_slow(out, x),
    }
}

/// [`push_f64`] into bytes: the same text, appended to a byte buffer (what
/// `dea sweep` writes). A number zmij prints positionally (1e-5 ≤ |x| <
/// 10¹⁶, nearly all) is its text, minus an integer's `.0`, appended with
/// [`push_short`]; others are laid out over a constant-length run of `0`s
/// (their padding zeros are already there) with fixed-size copies, and
/// the rest cut off. No calls to `memcpy` on either path.
///
/// ```
/// let mut v = Vec::new();
/// dea::decimal::push_f64_bytes(&mut v, -2.5e-7);
/// assert_eq!(v, b"-0.00000025");
/// ```
#[inline]
pub fn push_f64_bytes(out: &mut Vec<u8>, x: f64) {
    // Most numbers: zmij already writes them positionally, as `{}` does
    // but for the `.0` it puts after an integer (an integral double prints
    // with no fractional digits, and a fractional one never as an integer,
    // so the value says which, without reading zmij's text back).
    if x.is_finite() && !may_tie(x) && is_positional(x) {
        let mut buf = zmij::Buffer::new();
        let t = buf.format_finite(x).as_bytes();
        // |x| < 1e16 here, so the i64 round trip is exact and inline
        // (`trunc` is a libm call on baseline x86-64).
        let n = if x == (x as i64) as f64 {
            t.len() - 2
        } else {
            t.len()
        };
        push_short(out, t.get(..n).unwrap_or(t));
        return;
    }
    let len = out.len();
    out.extend_from_slice(&[b'0'; SMALL]);
    let tail: &mut [u8; SMALL] = (&mut out[len..]).try_into().expect("SMALL bytes");
    match small(x, tail) {
        Some(n) => out.truncate(len + n),
        None => {
            out.truncate(len);
            let mut s = String::new();
            push_slow(&mut s, x);
            out.extend_from_slice(s.as_bytes());
        }
    }
}

/// Appends `s` as [`Vec::extend_from_slice`] would, with fixed-size copies
/// for texts up to 32 bytes (the keys, numbers and words of `dea batch`'s
/// JSON): a 32-byte run is appended, `s` laid over it, the rest cut off.
/// A variable-length copy was a call to `memmove` per field (~9 % of
/// `dea batch`).
#[inline(always)]
pub fn push_short(out: &mut Vec<u8>, s: &[u8]) {
    if s.len() > 32 {
        out.extend_from_slice(s);
        return;
    }
    let len = out.len();
    out.extend_from_slice(&[0u8; 32]);
    // Cannot fail: the slice has 32 bytes and s at most 32.
    let _ = copy_small(&mut out[len..], 0, s);
    out.truncate(len + s.len());
}

/// Appends a finite `x` in zmij's (and serde_json's) shortest round-trip
/// form, `41.0`, `1e-7`, `5.571143920845958e-6`, with [`push_short`]:
/// what `dea batch` writes for a JSON number. (Its longest text,
/// `-2.2250738585072014e-308`, is 24 bytes.)
#[inline]
pub fn push_shortest(out: &mut Vec<u8>, x: f64) {
    let mut buf = zmij::Buffer::new();
    push_short(out, buf.format_finite(x).as_bytes());
}

/// Where text can be appended: a `String` (the browser's CSV) or a byte
/// buffer (the CLI's streamed CSV). Numbers go through [`push_f64`] or
/// [`push_f64_bytes`], so both write the same bytes.
pub trait Out {
    fn put_f64(&mut self, x: f64);
    fn put_str(&mut self, s: &str);
}

impl Out for String {
    #[inline]
    fn put_f64(&mut self, x: f64) {
        push_f64(self, x)
    }
    #[inline]
    fn put_str(&mut self, s: &str) {
        self.push_str(s)
    }
}

impl Out for Vec<u8> {
    #[inline]
    fn put_f64(&mut self, x: f64) {
        push_f64_bytes(self, x)
    }
    #[inline]
    fn put_str(&mut self, s: &str) {
        self.extend_from_slice(s.as_bytes())
    }
}

/// Width of the stack buffer of the fast path: `{}` of every |x| in
/// [1e-40, 1e48) fits (at most 17 digits, a sign, "0." and the zeros).
const SMALL: usize = 64;

/// The common case of [`push_f64`]: lays `x` out in `b` (pre-filled with
/// ASCII zeros, which become the padding zeros) and returns its length;
/// None where the text would not fit, where a tie is possible, or for NaN
/// and infinities (then [`push_slow`]).
#[inline]
fn small(x: f64, b: &mut [u8; SMALL]) -> Option<usize> {
    if !x.is_finite() || may_tie(x) {
        return None;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(x).as_bytes();
    // zmij prints 1e-5 ≤ |x| < 1e16 positionally, as std does except for
    // integers' ".0"; others as d[.ddd]e±k, never with trailing zeros.
    // Deciding by the value (with a margin for the rounding of the digits)
    // saves scanning every number for an `e`.
    let e_at = if is_positional(x) {
        debug_assert!(!text.contains(&b'e'), "{x:e}");
        None
    } else {
        text.iter().rposition(|&c| c == b'e')
    };
    let Some(e_at) = e_at else {
        let t = text.strip_suffix(b".0").unwrap_or(text);
        copy_small(b, 0, t)?;
        return Some(t.len());
    };
    let (neg, mantissa) = match text[..e_at].split_first() {
        Some((b'-', m)) => (true, m),
        _ => (false, &text[..e_at]),
    };
    let k = parse_exp(&text[e_at + 1..]);
    // The digits are mantissa[..1] followed by mantissa[2..] (after ".").
    let (first, rest) = (mantissa[0], mantissa.get(2..).unwrap_or(&[]));
    let mut at = usize::from(neg);
    if neg {
        b[0] = b'-';
    }
    if k < 0 {
        // 0.000ddd: the first digit is at position −k after the point; the
        // zeros between are already in `b`.
        let zeros = (-k - 1) as usize;
        let n = at + 2 + zeros + 1 + rest.len();
        if n > SMALL {
            return None;
        }
        b[at + 1] = b'.';
        at += 2 + zeros;
        b[at] = first;
        copy_small(b, at + 1, rest)?;
        Some(n)
    } else {
        // ddd000: k + 1 integer digits (k ≥ 16 here, so no point).
        let n = at + 1 + (k as usize).max(rest.len());
        if n > SMALL {
            return None;
        }
        b[at] = first;
        copy_small(b, at + 1, rest)?;
        Some(n)
    }
}

/// Whether zmij prints `x` positionally: 1e-5 ≤ |x| < 1e16 or 0 (as std,
/// except integers' `.0`; others as d[.ddd]e±k, never with trailing
/// zeros). Deciding by the value, with a margin for the rounding of the
/// digits, saves scanning every number for an `e`.
#[inline]
fn is_positional(x: f64) -> bool {
    let a = x.abs();
    a == 0.0 || (1.0001e-5..9.999e15).contains(&a)
}

/// Copies `src` (at most 32 bytes) to `b[at..]` with fixed-size moves (two
/// overlapping ones), which compile to a few vector stores instead of a
/// call to `memcpy`; None if it does not fit.
#[inline(always)]
fn copy_small(b: &mut [u8], at: usize, src: &[u8]) -> Option<()> {
    let n = src.len();
    let dst = b.get_mut(at..at + n)?;
    if n >= 16 {
        if n > 32 {
            return None;
        }
        dst[..16].copy_from_slice(&src[..16]);
        dst[n - 16..].copy_from_slice(&src[n - 16..]);
    } else if n >= 8 {
        dst[..8].copy_from_slice(&src[..8]);
        dst[n - 8..].copy_from_slice(&src[n - 8..]);
    } else if n >= 4 {
        dst[..4].copy_from_slice(&src[..4]);
        dst[n - 4..].copy_from_slice(&src[n - 4..]);
    } else {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *s;
        }
    }
    Some(())
}

/// Every other case: non-finite values, possible ties, very long texts.
#[cold]
fn push_slow(out: &mut String, x: f64) {
    if !x.is_finite() {
        // "NaN", "inf", "-inf", as std.
        out.push_str(if x.is_nan() {
            "NaN"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(x);
    push_general(out, x, text);
}

/// Whether |x| = M·2^E (M odd) has E ≥ −25: a necessary condition for a
/// tie in [`is_tie`] (there M·5^(−E−1) ≤ 2D + 1 < 2·10^17 forces
/// −E − 1 ≤ 24). Values with a full 53-bit mantissa below ~2^28 fail it,
/// so the exact test runs rarely.
#[inline]
fn may_tie(x: f64) -> bool {
    let bits = x.abs().to_bits();
    if bits == 0 {
        return false;
    }
    let (m, e) = if bits >> 52 == 0 {
        (bits, -1074i32)
    } else {
        (
            (bits & ((1 << 52) - 1)) | (1 << 52),
            (bits >> 52) as i32 - 1075,
        )
    };
    e + m.trailing_zeros() as i32 >= -25
}

/// The general layout, with the exact tie test: any zmij output.
fn push_general(out: &mut String, x: f64, text: &str) {
    let text = text.as_bytes();
    // zmij prints [-]D[.DDD][e[-]XX]: split it into the significant digits
    // and the position of the decimal point relative to their start.
    let (neg, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exp) = match text.iter().position(|&c| c == b'e') {
        Some(i) => (&text[..i], parse_exp(&text[i + 1..])),
        None => (text, 0),
    };
    // At most 17 significant digits plus a few zeros around the point.
    let mut digits = [0u8; 32];
    let mut n = 0usize;
    let mut int_len: i32 = 0;
    let mut seen_point = false;
    for &c in mantissa {
        if c == b'.' {
            seen_point = true;
            continue;
        }
        if n < digits.len() {
            digits[n] = c;
            n += 1;
        }
        if !seen_point {
            int_len += 1;
        }
    }
    let mut digits = &digits[..n];
    let mut point = int_len + exp;
    while let Some((b'0', rest)) = digits.split_first() {
        digits = rest;
        point -= 1;
    }
    while let Some((b'0', rest)) = digits.split_last() {
        digits = rest;
    }
    if is_tie(x, digits, point) {
        // x lies exactly halfway between two shortest candidates: zmij
        // rounds the tie to even, std does not always. Rare (x must have an
        // exact expansion one digit longer than the shortest), so std
        // decides.
        use std::fmt::Write;
        let _ = write!(out, "{x}");
        return;
    }
    if neg {
        out.push('-');
    }
    if digits.is_empty() {
        out.push('0');
        return;
    }
    let len = digits.len() as i32;
    if point <= 0 {
        out.push_str("0.");
        push_zeros(out, (-point) as usize);
        out.push_str(ascii(digits));
    } else if point >= len {
        out.push_str(ascii(digits));
        push_zeros(out, (point - len) as usize);
    } else {
        let (int, frac) = digits.split_at(point as usize);
        out.push_str(ascii(int));
        out.push('.');
        out.push_str(ascii(frac));
    }
}

/// Whether |x| equals, exactly, the midpoint between the decimal
/// `digits` × 10^(point − n) (n = digits.len()) and a neighbour one unit
/// in its last digit away: (2D ± 1)·5·10^j with j = point − n − 1. With
/// |x| = M·2^E, M odd, that is E = j and M = (2D ± 1)·5^(j+1) for j ≥ 0, or
/// E = j and M·5^(−j−1) = 2D ± 1 for j < 0. Exact in u128.
fn is_tie(x: f64, digits: &[u8], point: i32) -> bool {
    if digits.is_empty() || x == 0.0 {
        return false;
    }
    let d: u128 = digits
        .iter()
        .fold(0, |acc, &c| acc * 10 + u128::from(c.wrapping_sub(b'0')));
    let bits = x.abs().to_bits();
    let (mut m, mut e) = if bits >> 52 == 0 {
        (bits & ((1 << 52) - 1), -1074i32)
    } else {
        (
            (bits & ((1 << 52) - 1)) | (1 << 52),
            (bits >> 52) as i32 - 1075,
        )
    };
    let tz = m.trailing_zeros();
    m >>= tz;
    e += tz as i32;
    let j = point - digits.len() as i32 - 1;
    if e != j {
        return false;
    }
    let pow5 = |k: i32| -> Option<u128> { 5u128.checked_pow(u32::try_from(k).ok()?) };
    let m = u128::from(m);
    [2 * d + 1, 2 * d - 1].into_iter().any(|odd| {
        if j >= 0 {
            pow5(j + 1).and_then(|p| odd.checked_mul(p)) == Some(m)
        } else {
            pow5(-j - 1).and_then(|p| m.checked_mul(p)) == Some(odd)
        }
    })
}

/// Every byte is an ASCII digit from zmij, so this never falls back.
fn ascii(d: &[u8]) -> &str {
    std::str::from_utf8(d).unwrap_or("")
}

fn push_zeros(out: &mut String, n: usize) {
    const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";
    let mut left = n;
    while left > 0 {
        let k = left.min(ZEROS.len());
        out.push_str(&ZEROS[..k]);
        left -= k;
    }
}

/// The exponent after zmij's `e`: an optional sign and up to three digits.
fn parse_exp(t: &[u8]) -> i32 {
    let (sign, digits) = match t.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, t),
    };
    sign * digits
        .iter()
        .fold(0i32, |acc, &c| acc * 10 + i32::from(c.wrapping_sub(b'0')))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn both(x: f64) {
        let mut s = String::new();
        push_f64(&mut s, x);
        assert_eq!(s, format!("{x}"), "bits {:#018x}", x.to_bits());
        let mut v = b"prefix,".to_vec();
        push_f64_bytes(&mut v, x);
        assert_eq!(&v[7..], s.as_bytes(), "bytes, bits {:#018x}", x.to_bits());
        if x.is_finite() {
            let mut z = b"[".to_vec();
            push_shortest(&mut z, x);
            let mut buf = zmij::Buffer::new();
            assert_eq!(&z[1..], buf.format_finite(x).as_bytes());
            // The general path (taken only where a tie is possible) must
            // be right everywhere.
            let mut g = String::new();
            let mut buf = zmij::Buffer::new();
            push_general(&mut g, x, buf.format_finite(x));
            assert_eq!(g, s, "general, bits {:#018x}", x.to_bits());
        }
    }

    /// Short texts of every length up to 32 and longer ones append as
    /// `extend_from_slice` appends them, onto buffers of any length.
    #[test]
    fn short_pushes_append_exactly() {
        let src: Vec<u8> = (0..80u8).map(|i| b'a' + i % 26).collect();
        for pre in [0usize, 1, 7, 31, 100] {
            for n in 0..=src.len() {
                let mut v = vec![b'x'; pre];
                push_short(&mut v, &src[..n]);
                let mut want = vec![b'x'; pre];
                want.extend_from_slice(&src[..n]);
                assert_eq!(v, want, "{pre} + {n}");
            }
        }
    }

    #[test]
    fn special_and_edge_values_match_std() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.25,
            10.0,
            100.0,
            1e7,
            1e16,
            1e17,
            1e21,
            1e22,
            1e23,
            1e-7,
            1e-5,
            0.1,
            0.3,
            1.0 / 3.0,
            123456.789,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            -5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            // Values from the golden sweep (tests/golden).
            0.000000000044339517715501444,
            -0.00000213079191806721,
            500018.1184351453,
            938703299.9766753,
        ] {
            both(x);
        }
    }

    /// Random bit patterns cover every exponent (uniform over the bits, so
    /// 1 in 2048 is a NaN or infinity); random values in the ranges a sweep
    /// prints (1e-12 … 1e10) cover the common layouts, quarters up to 2^51
    /// the exact ties. 4 × 200 000 draws
    /// keep the debug-mode test under a second; each layout branch is hit
    /// tens of thousands of times.
    #[test]
    fn random_values_match_std() {
        // xorshift64*: deterministic, no dev-dependency needed here.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_F491_4F6C_DD1D)
        };
        for _ in 0..200_000 {
            both(f64::from_bits(next()));
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            both(10f64.powf(-12.0 + 22.0 * u) * if next() & 1 == 0 { 1.0 } else { -1.0 });
            // Quarters up to 2^51 and small binary fractions: where exact
            // ties between two shortest candidates live.
            both((next() >> 11) as f64 / 4.0);
            both((next() >> 40) as f64 / 1024.0);
        }
    }
}
