//! The A/B comparison of `analysis::compare`: each design's outputs are
//! those of solving it on its own (the same bits), Δ is B − A (the sign
//! the page shows), Δ/A is relative to |A|, the differences list exactly
//! the inputs that differ, and a design that does not validate is named
//! in an error while its values are none, never NaN.

use dea::analysis::compare::{compare, differences, output_rows, outputs, Row, Value, Which};
use dea::analysis::Solution;
use dea::model::params::TABLE2;
use dea::model::{Effect, Params, Scene};
use dea::numerics::solver::Options;

fn row<'a>(rows: &'a [Row], key: &str) -> &'a Row {
    rows.iter()
        .find(|r| r.key == key)
        .unwrap_or_else(|| panic!("no row {key} in {rows:?}"))
}

fn num(v: &Value) -> f64 {
    match v {
        Value::Num(x) => *x,
        other => panic!("not a number: {other:?}"),
    }
}

/// θ (deg) and the limits (limit, breakdown, pull-in, kV) of `p` in
/// `scene`, solved here directly, as the page did before the comparison
/// was an analysis.
fn solved_alone(p: &Params, scene: Scene, opts: &Options) -> [Option<f64>; 4] {
    let theta = match p.model(scene).unwrap().solve(p.v_kv, opts) {
        Solution::Ok(st) => Some(st.theta_deg),
        Solution::NoEquilibrium { .. } => None,
    };
    let mut with_b = scene;
    with_b.set(Effect::Breakdown, true);
    let lim = p.model(with_b).unwrap().limits(opts);
    [
        theta,
        lim.limit().map(|l| l.0),
        lim.breakdown.and_then(|b| b.v_kv),
        lim.pull_in().map(|p| p.0),
    ]
}

const OUTPUT_KEYS: [&str; 4] = ["theta_deg", "limit_kV", "V_breakdown_kV", "pull_in_kV"];

/// Every number of the comparison is finite: values, Δ and Δ/A.
fn assert_no_nan(rows: &[Row]) {
    for r in rows {
        if let Value::Num(x) = r.a {
            assert!(x.is_finite(), "{r:?}");
        }
        if let Value::Num(x) = r.b {
            assert!(x.is_finite(), "{r:?}");
        }
        assert!(r.delta.is_none_or(f64::is_finite), "{r:?}");
        assert!(r.delta_pct.is_none_or(f64::is_finite), "{r:?}");
    }
}

#[test]
fn each_side_is_its_design_solved_on_its_own() {
    let opts = Options::default();
    let a = TABLE2;
    let mut b = TABLE2;
    b.h_a0 = 0.4;
    b.v_kv = 6.0;
    for (sa, sb) in [
        (Scene::SI, Scene::SI),
        (Scene::SI, Scene::LIMITS),
        (Scene::LIMITS, Scene::of(&[Effect::TipLoad])),
    ] {
        let c = compare(&a, sa, &b, sb, &opts);
        assert!(c.errors.is_empty(), "{:?}", c.errors);
        let (wa, wb) = (solved_alone(&a, sa, &opts), solved_alone(&b, sb, &opts));
        for (i, key) in OUTPUT_KEYS.iter().enumerate() {
            let r = row(&c.outputs, key);
            // The same calls in the same order: the same bits.
            assert_eq!(r.a, Value::num(wa[i]), "{key} A in {sa:?}");
            assert_eq!(r.b, Value::num(wb[i]), "{key} B in {sb:?}");
        }
        assert_eq!(
            c.outputs.iter().map(|r| r.key).collect::<Vec<_>>(),
            OUTPUT_KEYS
        );
        // The cost is both sides' solve and limits, and there is one.
        let (oa, ob) = (
            outputs(Which::A, &a, sa, &opts).unwrap(),
            outputs(Which::B, &b, sb, &opts).unwrap(),
        );
        assert_eq!(c.iterations, oa.iterations + ob.iterations);
        assert_eq!(c.evaluations, oa.evaluations + ob.evaluations);
        assert!(oa.evaluations > 0 && ob.evaluations > 0);
        assert_no_nan(&c.outputs);
        assert_no_nan(&c.differences);
    }
}

#[test]
fn delta_is_b_minus_a_and_percent_is_relative_to_a() {
    let opts = Options::default();
    let mut a = TABLE2;
    a.v_kv = 4.0;
    let mut b = TABLE2;
    b.v_kv = 6.0;
    let c = compare(&a, Scene::SI, &b, Scene::SI, &opts);
    // More voltage bends more: θ_B > θ_A, so Δθ > 0 (B − A, not A − B).
    let t = row(&c.outputs, "theta_deg");
    let (ta, tb) = (num(&t.a), num(&t.b));
    assert!(tb > ta, "{t:?}");
    assert_eq!(t.delta, Some(tb - ta));
    assert_eq!(t.delta_pct, Some(100.0 * (tb - ta) / ta.abs()));
    // The input row: V, 4 → 6 kV, Δ = +2 exactly, +50 %.
    let v = row(&c.differences, "V");
    assert_eq!((&v.a, &v.b), (&Value::Num(4.0), &Value::Num(6.0)));
    assert_eq!(v.delta, Some(2.0));
    assert_eq!(v.delta_pct, Some(50.0));
    // Swapped, the sign flips.
    let back = compare(&b, Scene::SI, &a, Scene::SI, &opts);
    assert_eq!(row(&back.differences, "V").delta, Some(-2.0));
    assert_eq!(row(&back.outputs, "theta_deg").delta, Some(ta - tb));
    // Same design and voltage: no limit moves (the limits do not depend
    // on V), so those rows have Δ = 0.
    for key in ["limit_kV", "V_breakdown_kV", "pull_in_kV"] {
        let r = row(&c.outputs, key);
        if let (Value::Num(_), Value::Num(_)) = (&r.a, &r.b) {
            assert_eq!(r.delta, Some(0.0), "{r:?}");
        }
    }
}

#[test]
fn differences_list_exactly_what_differs() {
    let a = TABLE2;
    assert!(differences(&a, Scene::SI, &a, Scene::SI).is_empty());
    let mut b = TABLE2;
    b.h_a0 = 0.4;
    let rows = differences(&a, Scene::SI, &b, Scene::LIMITS);
    assert_eq!(
        rows.iter().map(|r| r.key).collect::<Vec<_>>(),
        ["h_a0", "scene"]
    );
    let h = row(&rows, "h_a0");
    assert_eq!(h.unit, "mm");
    assert_eq!(h.delta, Some(0.4 - 0.5));
    let s = row(&rows, "scene");
    assert_eq!(
        (&s.a, &s.b),
        (&Value::Text("si".into()), &Value::Text("limits".into()))
    );
    // Texts have no Δ.
    assert_eq!((s.delta, s.delta_pct), (None, None));
}

#[test]
fn a_design_that_does_not_validate_is_named_and_has_no_values() {
    let opts = Options::default();
    let mut bad = TABLE2;
    bad.h_a0 = -1.0;
    for (which, c) in [
        (
            Which::A,
            compare(&bad, Scene::SI, &TABLE2, Scene::SI, &opts),
        ),
        (
            Which::B,
            compare(&TABLE2, Scene::SI, &bad, Scene::SI, &opts),
        ),
    ] {
        assert_eq!(c.errors.len(), 1, "{:?}", c.errors);
        let e = &c.errors[0];
        assert_eq!(e.design, which);
        assert_eq!(e.key, "h_a0");
        assert!(
            e.message.starts_with(&format!("design {which}: h_a0 = -1")),
            "{}",
            e.message
        );
        for r in &c.outputs {
            let (failed, other) = match which {
                Which::A => (&r.a, &r.b),
                Which::B => (&r.b, &r.a),
            };
            assert_eq!(failed, &Value::None, "{r:?}");
            assert!(matches!(other, Value::Num(_) | Value::None), "{r:?}");
            assert_eq!((r.delta, r.delta_pct), (None, None), "{r:?}");
        }
        // The inputs still differ where they do, with a finite Δ.
        assert_eq!(row(&c.differences, "h_a0").delta.map(f64::abs), Some(1.5));
        assert_no_nan(&c.outputs);
        // The JSON carries the error by name (what `dea` would print).
        let json = serde_json::to_string(&c).unwrap();
        assert!(
            json.contains(&format!("\"design {which}: h_a0 = -1")),
            "{json}"
        );
    }
    let both = compare(&bad, Scene::SI, &bad, Scene::SI, &opts);
    assert_eq!(
        both.errors.iter().map(|e| e.design).collect::<Vec<_>>(),
        [Which::A, Which::B]
    );
    assert_eq!((both.iterations, both.evaluations), (0, 0));
}

#[test]
fn past_the_fold_theta_is_none_and_a_subnormal_a_has_no_percent() {
    let opts = Options::default();
    let pull_in = outputs(Which::A, &TABLE2, Scene::SI, &opts)
        .unwrap()
        .pull_in_kv
        .expect("Table 2 folds");
    let mut a = TABLE2;
    a.v_kv = pull_in * 1.5;
    let c = compare(&a, Scene::SI, &TABLE2, Scene::SI, &opts);
    let t = row(&c.outputs, "theta_deg");
    assert_eq!(t.a, Value::None);
    assert!(matches!(t.b, Value::Num(_)));
    assert_eq!((t.delta, t.delta_pct), (None, None));

    // V = 1e-320 kV: Δ = B − A is finite, Δ/|A| would overflow: none, not
    // ∞ (the page showed "—%").
    let mut tiny = TABLE2;
    tiny.v_kv = 1e-320;
    let c = compare(&tiny, Scene::SI, &TABLE2, Scene::SI, &opts);
    let v = row(&c.differences, "V");
    assert_eq!(v.delta, Some(TABLE2.v_kv - 1e-320));
    assert_eq!(v.delta_pct, None);
    // A = 0 has no percent either.
    let mut zero = TABLE2;
    zero.v_kv = 0.0;
    let c = compare(&zero, Scene::SI, &TABLE2, Scene::SI, &opts);
    assert_eq!(row(&c.differences, "V").delta_pct, None);
    assert_no_nan(&c.outputs);
}

#[test]
fn output_rows_without_a_design_are_none() {
    let opts = Options::default();
    let b = outputs(Which::B, &TABLE2, Scene::SI, &opts).unwrap();
    let rows = output_rows(None, Some(&b));
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r.a, Value::None);
        assert_eq!(r.delta, None);
    }
    assert_eq!(row(&rows, "theta_deg").b, Value::num(b.theta_deg));
}
