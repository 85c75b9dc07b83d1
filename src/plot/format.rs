//! Number formatting shared by the charts and the readouts. Never prints
//! `NaN` or `inf`: a non-finite value becomes "—".

/// `x` to `digits` significant figures, fixed-point between 1e-3 and 1e6,
/// otherwise as `m×10ⁿ`. Works for every finite f64, subnormals included:
/// the digits come from Rust's own exponent formatting (`{:.*e}`), which
/// rounds correctly, instead of dividing by a power of ten that may
/// overflow or underflow.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    // "d.ddde±n", already rounded to `digits` significant figures, so a
    // carry (9.9996 → 1.000e1) is in the exponent.
    let e_form = format!("{:.*e}", digits - 1, x);
    let (mantissa, exp) = e_form.split_once('e').expect("exponent form has an e");
    let e: i32 = exp.parse().expect("exponent is an integer");
    if (-3..6).contains(&e) {
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        let s = format!("{x:.decimals$}");
        // A rounding carry (9.9996 → "10.000") adds a digit; trim it.
        let carried = s.trim_start_matches('-').parse::<f64>().unwrap_or(0.0) >= 10f64.powi(e + 1);
        if decimals > 0 && carried {
            let d = decimals - 1;
            return format!("{x:.d$}");
        }
        s
    } else {
        format!("{mantissa}×10{}", superscript(e))
    }
}

/// Text a user typed (or a link carried), shortened for echoing in a
/// message: at most `max` characters, with "…" where it was cut, so a
/// 309-digit number cannot widen a panel.
///
/// Control and bidirectional-formatting characters are escaped
/// ([`crate::model::params::clip_escaped`]).
pub fn clip(text: &str, max: usize) -> String {
    let t = text.trim();
    let keep = if t.chars().count() <= max {
        max
    } else {
        max.saturating_sub(1).max(1)
    };
    crate::model::params::clip_escaped(t, keep)
}

/// `x` in `unit` with an SI prefix so the mantissa lies in [1, 1000),
/// e.g. `eng(7.47e-6, "J", 4)` = "7.470 µJ".
pub fn eng(x: f64, unit: &str, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return format!("0 {unit}");
    }
    const PREFIXES: [(i32, &str); 9] = [
        (-18, "a"),
        (-15, "f"),
        (-12, "p"),
        (-9, "n"),
        (-6, "µ"),
        (-3, "m"),
        (0, ""),
        (3, "k"),
        (6, "M"),
    ];
    let e3 = ((x.abs().log10() / 3.0).floor() as i32 * 3).clamp(-18, 6);
    let (_, p) = PREFIXES.iter().find(|(e, _)| *e == e3).expect("clamped");
    format!("{} {p}{unit}", sig(x / 10f64.powi(e3), digits))
}

/// Integer exponent in Unicode superscripts.
fn superscript(e: i32) -> String {
    const D: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(D[c.to_digit(10).expect("digit") as usize]);
    }
    s
}

/// A tolerance as typed and shown: `1e-12`.
pub fn tol(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return "—".into();
    }
    let e = x.log10().round() as i32;
    if (10f64.powi(e) - x).abs() <= 1e-9 * x {
        format!("1e{e}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(41.33312, 4), "41.33");
        assert_eq!(sig(1.0149847, 5), "1.0150");
        assert_eq!(sig(-0.00864946, 3), "-0.00865");
        assert_eq!(sig(-0.000864946, 3), "-8.65×10⁻⁴");
        assert_eq!(sig(9.99996, 4), "10.00");
        assert_eq!(sig(7.4707e-6, 4), "7.471×10⁻⁶");
        assert_eq!(sig(1.2e7, 2), "1.2×10⁷");
        assert_eq!(sig(9.9999e-5, 2), "1.0×10⁻⁴");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(f64::NAN, 4), "—");
        assert_eq!(sig(f64::INFINITY, 4), "—");
        // Subnormals and the ends of the f64 range.
        assert_eq!(sig(5e-324, 4), "4.941×10⁻³²⁴");
        assert_eq!(sig(1e-310, 3), "1.00×10⁻³¹⁰");
        assert_eq!(sig(-1.7976931348623157e308, 3), "-1.80×10³⁰⁸");
        assert_eq!(sig(999_999.7, 4), "1.000×10⁶");
    }

    #[test]
    fn clipped_echo() {
        assert_eq!(clip("  1e308 ", 12), "1e308");
        let long = "1".repeat(309);
        let c = clip(&long, 12);
        assert_eq!(c.chars().count(), 12);
        assert!(c.ends_with('…'));
    }

    #[test]
    fn engineering() {
        assert_eq!(eng(7.4707e-6, "J", 4), "7.471 µJ");
        assert_eq!(eng(7.0239e-11, "F", 4), "70.24 pF");
        assert_eq!(eng(-8.6494e-4, "J", 4), "-864.9 µJ");
        assert_eq!(eng(0.0, "J", 4), "0 J");
        assert_eq!(eng(f64::NAN, "J", 4), "—");
    }

    #[test]
    fn tolerances() {
        assert_eq!(tol(1e-12), "1e-12");
        assert_eq!(tol(1e-2), "1e-2");
        assert_eq!(tol(0.0), "—");
    }
}
