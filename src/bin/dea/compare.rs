//! `dea compare [QUERY] [--format json|csv]`: the page's A/B table for a
//! link with a pinned design (`ab=1` and A's keys prefixed `a.`), from the
//! same analysis the page draws ([`dea::analysis::compare`]): the inputs
//! in which A and B differ and the key outputs (θ at each design's own V,
//! the limit voltage, V_breakdown, pull-in), each with A, B, Δ = B − A and
//! Δ/|A| in %.
//!
//! JSON (the default) is the whole comparison with `status`; CSV one row
//! a row of the table: `section` (`input` or `output`), `key`, `unit`,
//! `a`, `b`, `delta`, `delta_pct`. A design that does not validate is the
//! `invalid` object naming it ("design A: …"), exit code 2.

use std::process::ExitCode;

use dea::analysis::compare::{compare, Comparison, Row, Value as Cell};
use serde_json::Value;

use super::cli::{invalid, print_or_invalid, read_query, Flags};

pub fn run(args: &[String]) -> ExitCode {
    print_or_invalid(go(args))
}

fn go(args: &[String]) -> Result<String, Value> {
    let f = Flags::parse(args, &["--format"], &[])?;
    let csv = f.csv_format()?;
    let state = read_query(f.query)?;
    let a = state.pinned.ok_or_else(|| {
        invalid(
            "ab",
            "dea compare needs a design pinned as A: ab=1 and A's keys prefixed `a.` (ab=1&a.V=4&V=6)",
        )
    })?;
    let c = compare(
        &a.params,
        a.scene,
        &state.params,
        state.scene,
        &state.solver_options(),
    );
    if let Some(e) = c.errors.first() {
        return Err(invalid(&e.key, &e.message));
    }
    Ok(if csv { to_csv(&c) } else { to_json(&c) })
}

/// `{"status":"ok", …the comparison's fields}` and a newline.
fn to_json(c: &Comparison) -> String {
    let mut v = serde_json::to_value(c).expect("the comparison serialises");
    if let Value::Object(m) = &mut v {
        m.insert("status".into(), "ok".into());
    }
    format!("{v}\n")
}

/// The table, one row a line: numbers with every digit (`{}`, the
/// shortest round-trip form), texts quoted where they hold a comma (a
/// custom scene's effects), none as an empty cell.
fn to_csv(c: &Comparison) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let cell = |v: &Cell| match v {
        Cell::Num(x) => format!("{x}"),
        Cell::Text(t) => t.clone(),
        Cell::None => String::new(),
    };
    let opt = |x: Option<f64>| x.map(|x| format!("{x}")).unwrap_or_default();
    let rows = |section: &'static str, rows: &'_ [Row]| {
        rows.iter()
            .map(|r| {
                [
                    section.to_string(),
                    r.key.to_string(),
                    r.unit.to_string(),
                    cell(&r.a),
                    cell(&r.b),
                    opt(r.delta),
                    opt(r.delta_pct),
                ]
            })
            .collect::<Vec<_>>()
    };
    w.write_record(["section", "key", "unit", "a", "b", "delta", "delta_pct"])
        .expect("write to memory");
    for r in rows("input", &c.differences)
        .into_iter()
        .chain(rows("output", &c.outputs))
    {
        w.write_record(&r).expect("write to memory");
    }
    String::from_utf8(w.into_inner().expect("flush to memory")).expect("UTF-8 cells")
}
