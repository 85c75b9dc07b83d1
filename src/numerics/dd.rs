//! Double-double numbers (~106 bits, ~32 digits) as a `num_dual` scalar,
//! so the model's generic energy code runs unchanged in high precision:
//! `Dual2<Dd, f64>` gives U, dU/dθ and d²U/dθ² each to ~1e-30 relative.
//! Used by [`crate::analysis::reference`]; knows nothing of the model.
//!
//! [`Dd`] wraps `twofloat::TwoFloat` and forwards every operation to its
//! double-double routine, with three repairs measured in the tests below:
//!
//! * **Division and reciprocal.** twofloat's dd/dd division and `recip`
//!   are accurate only to ~1e-18 relative (a dd/f64 division is better,
//!   but we treat all alike). Each quotient gets one Newton correction on
//!   the remainder, q + (a − q·b)/b, which restores ~1e-32 (as the tests'
//!   `common::div`).
//! * **Square root.** twofloat's one-step Karp square root is followed by a
//!   Newton step in dd, s + (x − s²)/(2s), so it does not rely on the f64
//!   seed's rounding.
//! * **Transcendental functions.** twofloat 0.8.4's `exp`, `exp_m1`,
//!   `ln`, `ln_1p`, `sin` and `cos` measured only 1e-12 … 1e-24 relative
//!   (exp(−2.3): 2e-12, ln(e): 9e-12, ln_1p(−0.9): 1e-12, sin: ~1e-21), so
//!   they are written here (QD-library scheme: reduction by dd ln 2 or
//!   π/2, Taylor series to below dd resolution, `ln`/`ln_1p` by Newton on
//!   `exp`/`exp_m1`) and measured against independent series in the tests
//!   below: ≤ 1e-31 relative. `sinh`, `cosh`, `tanh`, `exp2`, `log*` are
//!   built on them. The inverse trigonometric and hyperbolic functions
//!   (`asin`, `atan`, `asinh`, …) are twofloat's, unmeasured: no effect
//!   uses them.
//!
//! `re()` rounds to the nearest f64 (the high word of a normalised
//! double-double), so a branch on `theta.re()` in an effect takes the same
//! side as the f64 code does.

use std::cmp::Ordering;
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_dual::{DualNum, DualStruct};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};
use twofloat::TwoFloat;

/// A double-double number: the unevaluated sum hi + lo of two f64,
/// |lo| ≤ ½ ulp(hi).
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Dd(pub TwoFloat);

impl Dd {
    pub const ZERO: Dd = Dd(TwoFloat::from_f64(0.0));
    pub const ONE: Dd = Dd(TwoFloat::from_f64(1.0));

    /// hi + lo exactly (renormalised).
    pub fn new(hi: f64, lo: f64) -> Dd {
        Dd(TwoFloat::new_add(hi, lo))
    }
    /// The high word: the nearest f64.
    pub fn hi(self) -> f64 {
        self.0.hi()
    }
    /// The low word: self − hi, exactly.
    pub fn lo(self) -> f64 {
        self.0.lo()
    }
    /// |self|.
    pub fn abs(self) -> Dd {
        Dd(self.0.abs())
    }
    /// Whether it is ±0.
    pub fn is_zero(self) -> bool {
        self.0.hi() == 0.0 && self.0.lo() == 0.0
    }
    /// Whether both words are finite.
    pub fn is_finite(self) -> bool {
        self.0.is_valid()
    }
    /// a/b with one Newton correction on the remainder.
    fn quot(a: TwoFloat, b: TwoFloat) -> TwoFloat {
        let q = a / b;
        if !q.is_valid() {
            return q;
        }
        q + (a - q * b) / b
    }
    /// a/b for an f64 divisor, corrected the same way.
    fn quot_f(a: TwoFloat, b: f64) -> TwoFloat {
        let q = a / b;
        if !q.is_valid() {
            return q;
        }
        q + (a - q * b) / b
    }
}

impl From<f64> for Dd {
    fn from(x: f64) -> Dd {
        Dd(TwoFloat::from(x))
    }
}

impl fmt::Display for Dd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

// ---- arithmetic -------------------------------------------------------

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd(-self.0)
    }
}

macro_rules! binops {
    ($($tr:ident $m:ident $atr:ident $am:ident),*) => {$(
        impl $tr for Dd {
            type Output = Dd;
            fn $m(self, r: Dd) -> Dd { Dd(self.0.$m(r.0)) }
        }
        impl<'r> $tr<&'r Dd> for Dd {
            type Output = Dd;
            fn $m(self, r: &'r Dd) -> Dd { Dd(self.0.$m(r.0)) }
        }
        impl $tr<f64> for Dd {
            type Output = Dd;
            fn $m(self, r: f64) -> Dd { Dd(self.0.$m(r)) }
        }
        impl $atr for Dd {
            fn $am(&mut self, r: Dd) { *self = (*self).$m(r); }
        }
        impl $atr<f64> for Dd {
            fn $am(&mut self, r: f64) { *self = (*self).$m(r); }
        }
    )*};
}
binops!(Add add AddAssign add_assign, Sub sub SubAssign sub_assign,
        Mul mul MulAssign mul_assign, Rem rem RemAssign rem_assign);

impl Div for Dd {
    type Output = Dd;
    fn div(self, r: Dd) -> Dd {
        Dd(Dd::quot(self.0, r.0))
    }
}
impl<'r> Div<&'r Dd> for Dd {
    type Output = Dd;
    fn div(self, r: &'r Dd) -> Dd {
        Dd(Dd::quot(self.0, r.0))
    }
}
impl Div<f64> for Dd {
    type Output = Dd;
    fn div(self, r: f64) -> Dd {
        Dd(Dd::quot_f(self.0, r))
    }
}
impl DivAssign for Dd {
    fn div_assign(&mut self, r: Dd) {
        *self = *self / r;
    }
}
impl DivAssign<f64> for Dd {
    fn div_assign(&mut self, r: f64) {
        *self = *self / r;
    }
}

impl Inv for Dd {
    type Output = Dd;
    fn inv(self) -> Dd {
        DualNum::recip(&self)
    }
}

impl Sum for Dd {
    fn sum<I: Iterator<Item = Dd>>(it: I) -> Dd {
        it.fold(Dd::ZERO, |a, b| a + b)
    }
}
impl<'a> Sum<&'a Dd> for Dd {
    fn sum<I: Iterator<Item = &'a Dd>>(it: I) -> Dd {
        it.fold(Dd::ZERO, |a, b| a + *b)
    }
}
impl Product for Dd {
    fn product<I: Iterator<Item = Dd>>(it: I) -> Dd {
        it.fold(Dd::ONE, |a, b| a * b)
    }
}
impl<'a> Product<&'a Dd> for Dd {
    fn product<I: Iterator<Item = &'a Dd>>(it: I) -> Dd {
        it.fold(Dd::ONE, |a, b| a * *b)
    }
}

// ---- num-traits -------------------------------------------------------

impl Zero for Dd {
    fn zero() -> Dd {
        Dd::ZERO
    }
    fn is_zero(&self) -> bool {
        self.0.hi() == 0.0 && self.0.lo() == 0.0
    }
}
impl One for Dd {
    fn one() -> Dd {
        Dd::ONE
    }
}
impl Num for Dd {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    /// Parses through f64 (only for the trait; nothing here parses).
    fn from_str_radix(s: &str, radix: u32) -> Result<Dd, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Dd::from)
    }
}
impl Signed for Dd {
    fn abs(&self) -> Dd {
        Dd(self.0.abs())
    }
    fn abs_sub(&self, other: &Dd) -> Dd {
        if *self <= *other {
            Dd::ZERO
        } else {
            *self - *other
        }
    }
    fn signum(&self) -> Dd {
        Dd::from(self.0.hi().signum())
    }
    fn is_positive(&self) -> bool {
        self.0.is_sign_positive()
    }
    fn is_negative(&self) -> bool {
        self.0.is_sign_negative()
    }
}
impl FromPrimitive for Dd {
    fn from_i64(n: i64) -> Option<Dd> {
        // Exact: split into two f64-representable halves.
        let hi = (n >> 32) as f64 * 4294967296.0;
        let lo = (n & 0xffff_ffff) as f64;
        Some(Dd::new(hi, lo))
    }
    fn from_u64(n: u64) -> Option<Dd> {
        let hi = (n >> 32) as f64 * 4294967296.0;
        let lo = (n & 0xffff_ffff) as f64;
        Some(Dd::new(hi, lo))
    }
    fn from_f64(x: f64) -> Option<Dd> {
        Some(Dd::from(x))
    }
}

impl DualStruct<Dd, f64> for Dd {
    type Real = f64;
    type Lifted<D2: DualNum<f64, Inner = Dd>> = D2;
    fn real(&self) -> f64 {
        self.0.hi()
    }
    fn lift<D2: DualNum<f64, Inner = Dd>>(&self) -> D2 {
        D2::from_inner(*self)
    }
}

// ---- the scalar for num-dual ----------------------------------------------

impl DualNum<f64> for Dd {
    const NDERIV: usize = 0;
    type Inner = Dd;

    fn from_inner(inner: Dd) -> Dd {
        inner
    }
    fn re(&self) -> f64 {
        self.0.hi()
    }
    fn recip(&self) -> Dd {
        Dd::ONE / *self
    }
    fn powi(&self, n: i32) -> Dd {
        if n == 0 {
            return Dd::ONE;
        }
        let mut base = *self;
        let mut e = n.unsigned_abs();
        let mut acc = Dd::ONE;
        while e > 0 {
            if e & 1 == 1 {
                acc *= base;
            }
            base = base * base;
            e >>= 1;
        }
        if n < 0 {
            acc.recip()
        } else {
            acc
        }
    }
    fn powf(&self, n: f64) -> Dd {
        if n == 0.0 {
            return Dd::ONE;
        }
        if n.fract() == 0.0 && n.abs() < 1024.0 {
            return self.powi(n as i32);
        }
        (self.ln() * n).exp()
    }
    fn powd(&self, n: Dd) -> Dd {
        (self.ln() * n).exp()
    }
    fn sqrt(&self) -> Dd {
        let s = self.0.sqrt();
        if !s.is_valid() || s.hi() == 0.0 {
            return Dd(s);
        }
        // One Newton step in dd: s + (x − s²)/(2s).
        Dd(s + Dd::quot(self.0 - s * s, s * 2.0))
    }
    fn cbrt(&self) -> Dd {
        let c = self.0.cbrt();
        if !c.is_valid() || c.hi() == 0.0 {
            return Dd(c);
        }
        // Newton: c + (x − c³)/(3c²).
        Dd(c + Dd::quot(self.0 - c * c * c, c * c * 3.0))
    }
    fn exp(&self) -> Dd {
        exp_dd(*self)
    }
    fn exp2(&self) -> Dd {
        exp_dd(*self * LN_2())
    }
    fn exp_m1(&self) -> Dd {
        let x = self.hi();
        if x.abs() < 0.5 * std::f64::consts::LN_2 {
            expm1_small(*self)
        } else {
            exp_dd(*self) - 1.0
        }
    }
    fn ln(&self) -> Dd {
        ln_dd(*self)
    }
    fn log(&self, base: f64) -> Dd {
        ln_dd(*self) / ln_dd(Dd::from(base))
    }
    fn log2(&self) -> Dd {
        ln_dd(*self) / LN_2()
    }
    fn log10(&self) -> Dd {
        ln_dd(*self) / ln_dd(Dd::from(10.0))
    }
    fn ln_1p(&self) -> Dd {
        let x = self.hi();
        if !(x.abs() < 0.5) {
            return ln_dd(*self + 1.0);
        }
        if self.is_zero() {
            return *self;
        }
        // Newton on expm1(y) = x from f64's log1p: 1e-16 → 1e-32.
        let mut y = Dd::from(x.ln_1p());
        for _ in 0..2 {
            let e = expm1_small(y);
            y -= (e - *self) / (e + 1.0);
        }
        y
    }
    fn sin(&self) -> Dd {
        sin_cos_dd(*self).0
    }
    fn cos(&self) -> Dd {
        sin_cos_dd(*self).1
    }
    fn tan(&self) -> Dd {
        let (s, c) = sin_cos_dd(*self);
        s / c
    }
    fn sin_cos(&self) -> (Dd, Dd) {
        sin_cos_dd(*self)
    }
    fn asin(&self) -> Dd {
        Dd(self.0.asin())
    }
    fn acos(&self) -> Dd {
        Dd(self.0.acos())
    }
    fn atan(&self) -> Dd {
        Dd(self.0.atan())
    }
    fn atan2(&self, other: Dd) -> Dd {
        Dd(self.0.atan2(other.0))
    }
    fn sinh(&self) -> Dd {
        // (e − 1/e)/2 with e − 1 kept: m = expm1(x), sinh = (m + m/(m+1))/2.
        let m = DualNum::exp_m1(self);
        (m + m / (m + 1.0)) * 0.5
    }
    fn cosh(&self) -> Dd {
        let e = exp_dd(*self);
        (e + e.recip()) * 0.5
    }
    fn tanh(&self) -> Dd {
        // (e^{2x} − 1)/(e^{2x} + 1) with the numerator from expm1.
        let m = DualNum::exp_m1(&(*self * 2.0));
        m / (m + 2.0)
    }
    fn asinh(&self) -> Dd {
        Dd(self.0.asinh())
    }
    fn acosh(&self) -> Dd {
        Dd(self.0.acosh())
    }
    fn atanh(&self) -> Dd {
        Dd(self.0.atanh())
    }
    fn sph_j0(&self) -> Dd {
        if self.0.hi().abs() < 1e-16 {
            Dd::ONE - *self * *self / 6.0
        } else {
            self.sin() / *self
        }
    }
    fn sph_j1(&self) -> Dd {
        if self.0.hi().abs() < 1e-16 {
            *self / 3.0
        } else {
            let (s, c) = self.sin_cos();
            let r = self.recip();
            (s * r - c) * r
        }
    }
    fn sph_j2(&self) -> Dd {
        if self.0.hi().abs() < 1e-16 {
            *self * *self / 15.0
        } else {
            let (s, c) = self.sin_cos();
            let s2 = *self * *self;
            ((Dd::from(3.0) - s2) * s - *self * c * 3.0) / (*self * s2)
        }
    }
}

// ---- transcendental functions -------------------------------------------
//
// twofloat 0.8.4's exp, exp_m1, ln, ln_1p, sin and cos were measured at
// only 1e-12 … 1e-24 relative (exp(−2.3): 2e-12; ln(e): 9e-12;
// exp_m1(x): ~2.4e-17·x, its x²/2 coefficient is off; sin: ~1e-21), so
// these are written here: argument reduction with dd constants and Taylor
// series summed to below dd's resolution (the QD library's scheme).

/// ln 2 and π/2 to ~1e-33 (the QD library's constants: the high part is
/// the f64 nearest each, std's own constant; the low parts are QD's
/// 6.931471805599452862e-01 + 2.319046813846299558e-17 and
/// 1.570796326794896558e+00 + 6.123233995736766036e-17, written as the
/// shortest decimals of the same f64s).
#[allow(non_snake_case)]
fn LN_2() -> Dd {
    Dd::new(std::f64::consts::LN_2, 2.319_046_813_846_299_6e-17)
}
#[allow(non_snake_case)]
fn FRAC_PI_2() -> Dd {
    Dd::new(std::f64::consts::FRAC_PI_2, 6.123_233_995_736_766e-17)
}

/// e^x − 1 for |x| ≤ ln2/2: halve 2^9 times, Taylor series (|r| < 7e-4,
/// 12 terms reach 1e-36), then square back in the form m ← m(m + 2).
fn expm1_small(x: Dd) -> Dd {
    let r = x * (1.0 / 512.0);
    let mut term = r;
    let mut m = r;
    for k in 2..=14 {
        term = term * r / k as f64;
        m += term;
    }
    for _ in 0..9 {
        m = m * (m + 2.0);
    }
    m
}

/// e^x: x = k ln2 + r, |r| ≤ ln2/2, e^x = 2^k (1 + expm1(r)).
fn exp_dd(x: Dd) -> Dd {
    let h = x.hi();
    if h.is_nan() {
        return x;
    }
    if h > 709.78 {
        return Dd::from(f64::INFINITY);
    }
    if h < -745.2 {
        return Dd::ZERO;
    }
    let k = (h / std::f64::consts::LN_2).round();
    let r = x - LN_2() * k;
    let e = expm1_small(r) + 1.0;
    // Scale both words by 2^k exactly (in two steps to stay in range).
    let k = k as i32;
    let (k1, k2) = (k / 2, k - k / 2);
    let s1 = 2f64.powi(k1);
    let s2 = 2f64.powi(k2);
    Dd::new(e.hi() * s1 * s2, e.lo() * s1 * s2)
}

/// ln x: two Newton steps y ← y + x e^{−y} − 1 from f64's ln.
fn ln_dd(x: Dd) -> Dd {
    let h = x.hi();
    if !(h > 0.0) || !h.is_finite() {
        return Dd::from(h.ln());
    }
    if x == Dd::ONE {
        return Dd::ZERO;
    }
    let mut y = Dd::from(h.ln());
    for _ in 0..2 {
        y = y + x * exp_dd(-y) - 1.0;
    }
    y
}

/// sin and cos: x = k π/2 + r, |r| ≤ π/4, Taylor series of both.
fn sin_cos_dd(x: Dd) -> (Dd, Dd) {
    let h = x.hi();
    if !h.is_finite() {
        return (Dd::from(f64::NAN), Dd::from(f64::NAN));
    }
    let k = (h / std::f64::consts::FRAC_PI_2).round();
    let r = x - FRAC_PI_2() * k;
    let r2 = r * r;
    let (mut s, mut c) = (r, Dd::ONE);
    let (mut ts, mut tc) = (r, Dd::ONE);
    for n in 1..=17 {
        ts = -ts * r2 / ((2 * n) * (2 * n + 1)) as f64;
        tc = -tc * r2 / ((2 * n - 1) * (2 * n)) as f64;
        s += ts;
        c += tc;
    }
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl PartialEq<f64> for Dd {
    fn eq(&self, o: &f64) -> bool {
        self.0 == *o
    }
}
impl PartialOrd<f64> for Dd {
    fn partial_cmp(&self, o: &f64) -> Option<Ordering> {
        self.0.partial_cmp(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: Dd, b: Dd) -> f64 {
        ((a - b) / b).hi().abs()
    }

    /// A spread of mantissas and exponents, deterministic.
    fn samples() -> Vec<Dd> {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        (0..400)
            .map(|i| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let m = 1.0 + (x >> 11) as f64 / (1u64 << 53) as f64;
                let lo = m * f64::EPSILON * ((x & 0xff) as f64 / 512.0 - 0.25);
                let e = (i % 41) - 20;
                Dd::new(m * 2f64.powi(e), lo * 2f64.powi(e))
            })
            .collect()
    }

    #[test]
    fn division_and_recip_reach_dd_accuracy() {
        let xs = samples();
        let mut worst_raw: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for w in xs.windows(2) {
            let (a, b) = (w[0], w[1]);
            let q = a / b;
            // Check q·b = a, with the product exact enough in dd.
            worst = worst.max(rel(q * b, a));
            worst_raw = worst_raw.max(rel(Dd(a.0 / b.0) * b, a));
            worst = worst.max(rel(b.recip() * b, Dd::ONE));
            let qf = a / b.hi();
            worst = worst.max(rel(qf * b.hi(), a));
        }
        assert!(worst < 1e-30, "corrected division: {worst:e}");
        // Documents why the correction is there.
        assert!(worst_raw > 1e-25, "twofloat's own division: {worst_raw:e}");
    }

    #[test]
    fn sqrt_reaches_dd_accuracy() {
        for x in samples() {
            let s = x.sqrt();
            assert!(rel(s * s, x) < 1e-30, "sqrt({x}): {:e}", rel(s * s, x));
        }
    }

    /// ln(1+x) = 2 atanh(z), z = x/(2+x) = 2 Σ z^(2k+1)/(2k+1): a series
    /// written here, in dd.
    fn ln_1p_series(x: Dd) -> Dd {
        let z = x / (x + 2.0);
        let z2 = z * z;
        let (mut term, mut acc) = (z, Dd::ZERO);
        for k in 0..400 {
            let t = term / (2 * k + 1) as f64;
            acc += t;
            if t.abs().hi() < 1e-36 * acc.abs().hi() {
                break;
            }
            term *= z2;
        }
        acc * 2.0
    }

    /// sin by its Taylor series in dd (|x| ≤ 4).
    fn sin_series(x: Dd) -> Dd {
        let x2 = x * x;
        let (mut term, mut acc) = (x, Dd::ZERO);
        for k in 1..200 {
            acc += term;
            term = -term * x2 / ((2 * k) * (2 * k + 1)) as f64;
            if term.abs().hi() < 1e-40 {
                break;
            }
        }
        acc
    }

    /// cos and exp by their Taylor series in dd (|x| ≤ 4).
    fn cos_series(x: Dd) -> Dd {
        let x2 = x * x;
        let (mut term, mut acc) = (Dd::ONE, Dd::ZERO);
        for k in 1..200 {
            acc += term;
            term = -term * x2 / ((2 * k - 1) * (2 * k)) as f64;
            if term.abs().hi() < 1e-40 {
                break;
            }
        }
        acc
    }
    fn exp_series(x: Dd) -> Dd {
        let (mut term, mut acc) = (Dd::ONE, Dd::ZERO);
        for k in 1..200 {
            acc += term;
            term = term * x / k as f64;
            if term.abs().hi() < 1e-40 {
                break;
            }
        }
        acc
    }

    #[test]
    fn transcendental_functions_the_effects_use() {
        // Gent: ln_1p(−J/J_m), −J/J_m ∈ (−1, 0]; near −1 the series
        // converges slowly but still does.
        let (mut worst_ln, mut worst_raw): (f64, f64) = (0.0, 0.0);
        for &x in &[-0.9, -0.5, -0.1, -1e-3, -1e-8, -1e-14, 1e-10, 0.3, 0.9] {
            let x = Dd::from(x) + Dd::from(x) * 1e-17;
            worst_ln = worst_ln.max(rel(x.ln_1p(), ln_1p_series(x)));
            worst_raw = worst_raw.max(rel(Dd(x.0.ln_1p()), ln_1p_series(x)));
        }
        assert!(worst_ln < 1e-30, "ln_1p: {worst_ln:e}");
        // What twofloat's own ln_1p gives (why it is replaced).
        assert!(worst_raw > 1e-15, "twofloat ln_1p: {worst_raw:e}");
        // Tip load and weight: sin θ (θ ≥ 0.25 there).
        let mut worst_sin: f64 = 0.0;
        for &x in &[0.25, 0.5, 1.0, 1.7, 2.5, 3.0, 3.9, -0.7] {
            let x = Dd::from(x) + Dd::from(x) * 1e-17;
            worst_sin = worst_sin.max(rel(x.sin(), sin_series(x)));
            worst_sin = worst_sin.max(rel(x.cos(), cos_series(x)));
        }
        // exp against its series, ln as its inverse.
        let mut worst_exp: f64 = 0.0;
        for &x in &[-2.3, -0.7, -0.1, 1e-5, 0.25, 0.5, 1.0, 1.7, 2.5, 3.0] {
            let x = Dd::from(x) + Dd::from(x) * 1e-17;
            let e = exp_series(x);
            worst_exp = worst_exp.max(rel(x.exp(), e));
            // e − 1 from the series without its leading 1 (no cancellation).
            let em1 = {
                let (mut t, mut a) = (x, Dd::ZERO);
                for k in 2..60 {
                    a += t;
                    t = t * x / k as f64;
                }
                a
            };
            worst_exp = worst_exp.max(rel(x.exp_m1(), em1));
            // ln(e^x) = x: conditioned 1/|x| (e's own rounding), so only
            // away from 0.
            if x.hi().abs() > 0.05 {
                worst_exp = worst_exp.max(rel(e.ln(), x));
            }
        }
        assert!(worst_exp < 1e-30, "exp/exp_m1/ln: {worst_exp:e}");
        assert!(worst_sin < 1e-30, "sin: {worst_sin:e}");
    }

    #[test]
    fn second_derivatives_through_num_dual() {
        use num_dual::Dual2;
        // f(x) = sqrt(1 + x²)/x: f' = −1/(x² sqrt(1+x²)), at x = 3.
        let x = Dual2::<Dd, f64>::from_re(Dd::from(3.0)).derivative();
        let f = (x * x + 1.0).sqrt() / x;
        let s10 = Dd::from(10.0).sqrt();
        let d1 = -(Dd::from(9.0) * s10).recip();
        assert!(rel(f.v1, d1) < 1e-30);
        assert!(rel(f.re, s10 / 3.0) < 1e-30);
        // f'' = (3x² + 2)/(x³ (1+x²)^{3/2}) = 29/(27·10√10).
        let d2 = Dd::from(29.0) / (Dd::from(270.0) * s10);
        assert!(rel(f.v2, d2) < 1e-30, "{:e}", rel(f.v2, d2));
    }
}
