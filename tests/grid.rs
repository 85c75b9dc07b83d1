//! Grid voltages print as the decimals asked for:
//! the page's sweep CSV (301 rows, the export's own call) and `dea sweep`
//! (100 001 rows, and the hysteresis form). Before, 68 of 301 rows read
//! like 0.7000000000000001 or 29.799999999999997.

use std::process::Command;

use dea::share::decode;

/// `num`·10⁻ᵏ written from the integers (never through a float).
fn decimal(num: u64, k: u32) -> String {
    let p = 10u64.pow(k);
    let frac = format!("{:0w$}", num % p, w = k as usize);
    let frac = frac.trim_end_matches('0');
    if frac.is_empty() {
        format!("{}", num / p)
    } else {
        format!("{}.{frac}", num / p)
    }
}

/// The first column of each CSV row after the header (and any `#` line).
fn v_column(csv: &str) -> Vec<String> {
    csv.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect()
}

/// The double nearest `num/den`, by parsing 40 correct decimals of it
/// (the parser rounds correctly; a rational with denominator `den` is
/// further than 10⁻⁴⁰ from any midpoint between doubles of this size, so
/// the truncation cannot change the rounding).
fn nearest(num: u64, den: u64) -> f64 {
    let mut s = format!("{}.", num / den);
    let mut r = num % den;
    for _ in 0..40 {
        r *= 10;
        s.push(char::from(b'0' + (r / den) as u8));
        r %= den;
    }
    s.parse().unwrap()
}

/// The page's sweep export (src/ui/export.rs: `Model::sweep(0, vmax,
/// npts)` then `export::sweep_csv`) at the link, 0–30 kV in 301
/// rows: V_i = i/10 exactly as text. At the default view (0–25 kV, 301
/// rows, a step of 1/12 kV with no decimal form) each V is the double
/// nearest i/12, printed shortest.
#[test]
fn page_sweep_csv_prints_decimal_voltages() {
    for (link, den) in [("ver=1&vmax=30", 10u64), ("ver=1", 12)] {
        let s = decode(link).state;
        assert_eq!(s.view.npts, 301);
        let m = s.params.model(s.scene).unwrap();
        let sweep = m.sweep(0.0, s.view.vmax, s.view.npts, &s.solver_options());
        let v = v_column(&dea::export::sweep_csv(&sweep));
        assert_eq!(v.len(), 301);
        for (i, text) in v.iter().enumerate() {
            let i = i as u64;
            let want = if den == 10 {
                decimal(i, 1)
            } else {
                format!("{}", nearest(i, den))
            };
            assert_eq!(*text, want, "{link} row {i}");
        }
    }
}

/// `dea sweep` over 100 001 points from 0.1 to 30.1 kV (a step of 0.0003
/// kV, four decimals, a non-zero start): every V is its decimal; and the
/// hysteresis form, up and down, likewise.
#[test]
fn cli_sweep_prints_decimal_voltages() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_dea"))
            .args(args)
            .output()
            .expect("run dea");
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let v = v_column(&run(&[
        "sweep", "--from", "0.1", "--to", "30.1", "--steps", "100001",
    ]));
    assert_eq!(v.len(), 100_001);
    for (i, text) in v.iter().enumerate() {
        assert_eq!(*text, decimal(1000 + 3 * i as u64, 4), "row {i}");
    }
    let v = v_column(&run(&[
        "sweep",
        "--hysteresis",
        "--from",
        "0",
        "--to",
        "29.8",
        "--steps",
        "299",
    ]));
    assert_eq!(v.len(), 2 * 299);
    for (i, text) in v.iter().enumerate() {
        // Up 0, 0.1, …, 29.8, then down 29.8, …, 0.
        let j = if i < 299 { i } else { 2 * 299 - 1 - i } as u64;
        assert_eq!(*text, decimal(j, 1), "row {i}");
    }
}
