//! `dea compare`: the CLI prints the A/B comparison of
//! `dea::analysis::compare` for the link's pinned design (A) and live
//! design (B), bit for bit (JSON: the same value as the analysis result's
//! own serialisation; CSV: every number parsed back is the same f64, every
//! text the same string), and refuses a link without a pinned design.

use std::process::Command;

use dea::analysis::compare::{compare, Comparison, Row, Value as Cell};
use dea::share::decode;
use serde_json::Value;

/// `dea compare ARGS…`: exit code and stdout.
fn dea(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .arg("compare")
        .args(args)
        .output()
        .expect("run dea");
    (
        out.status.code(),
        String::from_utf8(out.stdout).expect("UTF-8"),
    )
}

/// The analysis result for link `q`, as the page computes it.
fn want(q: &str) -> Comparison {
    let s = decode(q).state;
    let a = s.pinned.expect("the link pins A");
    compare(&a.params, a.scene, &s.params, s.scene, &s.solver_options())
}

const LINKS: [&str; 4] = [
    "ab=1&a.V=4&V=6",
    "ab=1&a.h_a0=0.4&scene=limits&tol=1e-10",
    "ab=1&a.scene=gripper&a.F_tip=2&V=5",
    // A custom scene: its name holds commas, so the CSV must quote it.
    "ab=1&scene=custom&effects=strain,electric,bending,weight",
];

#[test]
fn json_is_the_analysis_comparison() {
    for q in LINKS {
        let (code, out) = dea(&[q]);
        assert_eq!(code, Some(0), "{q}: {out}");
        let got: Value = serde_json::from_str(&out).expect("one JSON object");
        assert_eq!(got["status"], "ok", "{q}");
        let c = want(q);
        assert!(c.errors.is_empty(), "{q}: {:?}", c.errors);
        assert!(!c.differences.is_empty(), "{q}: A and B differ");
        // Both sides through the same text: the numbers are equal iff the
        // shortest round-trip digits are.
        let want: Value =
            serde_json::from_str(&serde_json::to_string(&c).unwrap()).expect("serialises");
        for (k, v) in want.as_object().expect("an object") {
            assert_eq!(&got[k], v, "{q}: field {k}");
        }
    }
}

#[test]
fn csv_rows_are_the_table_rows() {
    for q in LINKS {
        let (code, out) = dea(&[q, "--format", "csv"]);
        assert_eq!(code, Some(0), "{q}: {out}");
        let mut r = csv::Reader::from_reader(out.as_bytes());
        assert_eq!(
            r.headers().unwrap(),
            vec!["section", "key", "unit", "a", "b", "delta", "delta_pct"]
        );
        let got: Vec<csv::StringRecord> = r.records().map(|r| r.expect("a row")).collect();
        let c = want(q);
        let rows: Vec<(&str, &Row)> = c
            .differences
            .iter()
            .map(|r| ("input", r))
            .chain(c.outputs.iter().map(|r| ("output", r)))
            .collect();
        assert_eq!(got.len(), rows.len(), "{q}: rows");
        for (g, (section, w)) in got.iter().zip(rows) {
            assert_eq!((&g[0], &g[1], &g[2]), (section, w.key, w.unit), "{q}");
            // Rust's float parsing is exact and `{}` prints the shortest
            // round-trip digits: the same bits, no tolerance.
            let same = |cell: &str, v: &Cell| match v {
                Cell::Num(x) => cell.parse::<f64>().unwrap().to_bits() == x.to_bits(),
                Cell::Text(t) => cell == t,
                Cell::None => cell.is_empty(),
            };
            assert!(
                same(&g[3], &w.a) && same(&g[4], &w.b),
                "{q}: {g:?} vs {w:?}"
            );
            let opt = |cell: &str, x: Option<f64>| match x {
                Some(x) => cell.parse::<f64>().unwrap().to_bits() == x.to_bits(),
                None => cell.is_empty(),
            };
            assert!(
                opt(&g[5], w.delta) && opt(&g[6], w.delta_pct),
                "{q}: {g:?} vs {w:?}"
            );
        }
    }
    // The custom scene's name came back whole, commas and all.
    let (_, out) = dea(&[LINKS[3], "--format", "csv"]);
    assert!(
        out.contains("\"custom: strain,electric,bending,weight\""),
        "{out}"
    );
}

#[test]
fn a_link_without_a_pinned_design_or_with_a_bad_one_is_invalid() {
    let (code, out) = dea(&["V=6"]);
    assert_eq!(code, Some(2), "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!((&v["status"], &v["key"]), (&"invalid".into(), &"ab".into()));
    // A's bad value is refused under its prefixed key, as every command
    // refuses a bad value.
    let (code, out) = dea(&["ab=1&a.h_a0=-1"]);
    assert_eq!(code, Some(2), "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        (&v["status"], &v["key"]),
        (&"invalid".into(), &"a.h_a0".into())
    );
    let (code, out) = dea(&["ab=1", "--format", "xml"]);
    assert_eq!(code, Some(2), "{out}");
}
