//! `dea optimize`: θ at the limit voltage maximised
//! over chosen parameters in their (inset) valid ranges.

use std::process::Command;

use dea::design::optimize::{
    bounds, objective, optimize, Bound, Limiter, OptStatus, OptimizeOptions, Optimum,
};
use dea::model::params::spec;
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;

fn theta(p: &Params, cap: Option<f64>) -> Option<f64> {
    objective(p, Scene::LIMITS, cap, &Options::default()).map(|o| o.theta_rad)
}

/// KKT at the optimum, with the gradient recomputed here (central
/// differences of the objective in ln p, h = 1e-4): each coordinate's
/// ∂θ/∂ln p is ~0 (|g| ≤ 1e-4 θ) or the coordinate is at a bound and the
/// gradient points out of the box.
fn assert_kkt(o: &Optimum, cap: Option<f64>) {
    let th = o.objective.theta_rad;
    for (i, key) in o.keys.iter().enumerate() {
        let sp = spec(key).unwrap();
        let x = o.values[i];
        let at = |f: f64| {
            let mut p = o.params;
            sp.put(&mut p, x * f);
            theta(&p, cap).unwrap()
        };
        let h: f64 = 1e-4;
        let g = (at(h.exp()) - at((-h).exp())) / (2.0 * h);
        match o.at_bound[i] {
            None => assert!(g.abs() <= 1e-4 * th, "{key} = {x}: g = {g}, θ = {th}"),
            Some(Bound::Lower) => {
                assert!(g <= 1e-4 * th, "{key} at lower bound, g = {g}");
                assert_eq!(x, bounds(sp, OptimizeOptions::default().inset).0);
            }
            Some(Bound::Upper) => {
                assert!(g >= -1e-4 * th, "{key} at upper bound, g = {g}");
                assert_eq!(x, bounds(sp, OptimizeOptions::default().inset).1);
            }
        }
    }
}

fn run(keys: &[&str], cap: Option<f64>) -> Optimum {
    optimize(
        &Params::default(),
        Scene::LIMITS,
        keys,
        cap,
        &Options::default(),
        &OptimizeOptions::default(),
    )
    .unwrap()
}

#[test]
fn optimum_satisfies_kkt_and_improves_on_the_start() {
    for keys in [
        &["h_a0"][..],
        &["h_p0"],
        &["h_a0", "h_p0"],
        &["h_a0", "h_p0", "w_m0"],
    ] {
        let o = run(keys, None);
        assert_eq!(o.status, OptStatus::Ok, "{keys:?}");
        assert!(o.objective.theta_rad >= o.start.theta_rad, "{keys:?}");
        assert_kkt(&o, None);
        // The reported θ is the objective at the reported optimum.
        assert_eq!(theta(&o.params, None), Some(o.objective.theta_rad));
        // Every accepted step went up.
        assert!(o.path.windows(2).all(|w| w[1].1 >= w[0].1), "{keys:?}");
    }
}

/// 1-D: the optimum over h_a0 (Table 2, scene `limits`) against a dense
/// scan of h_a0 over 0.3..1.0 mm (701 points, step 1e-3 mm): no scanned
/// design beats it, and the best scanned one is within a step of it.
#[test]
fn one_dimensional_optimum_matches_a_dense_scan() {
    let o = run(&["h_a0"], None);
    assert_eq!(o.objective.by, Limiter::Breakdown);
    let best = (0..=700)
        .map(|i| {
            let h = 0.3 + 1e-3 * i as f64;
            let p = Params {
                h_a0: h,
                ..Params::default()
            };
            (h, theta(&p, None).unwrap())
        })
        .fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        );
    let th = o.objective.theta_rad;
    assert!(best.1 <= th * (1.0 + 1e-10), "scan {best:?} beats {th}");
    assert!(
        (best.0 - o.values[0]).abs() <= 1e-3,
        "scan argmax {} vs {}",
        best.0,
        o.values[0]
    );
    // A smooth maximum: the scan's best is within ~θ''·step² of it.
    assert!(th - best.1 <= 1e-5 * th);
}

/// With a supply cap the objective is θ(cap) while the cap binds and θ at
/// breakdown beyond it: a kink, where the optimum sits. It still improves
/// on the start and no scanned design is better by more than the kink's
/// resolution.
#[test]
fn capped_optimum_sits_at_the_kink_and_beats_a_scan() {
    let cap = Some(8.0);
    let o = run(&["h_a0"], cap);
    assert!(o.objective.theta_rad > o.start.theta_rad);
    assert_eq!(o.start.by, Limiter::Cap);
    assert!(
        (o.objective.limit_kv - 8.0).abs() < 1e-2,
        "{}",
        o.objective.limit_kv
    );
    let scan = (0..=600)
        .map(|i| {
            let p = Params {
                h_a0: 0.3 + 1e-3 * i as f64,
                ..Params::default()
            };
            theta(&p, cap).unwrap()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        scan <= o.objective.theta_rad * (1.0 + 1e-3),
        "scan {scan} vs {}",
        o.objective.theta_rad
    );
}

fn dea(args: &[&str]) -> (i32, serde_json::Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .output()
        .unwrap();
    let v = serde_json::from_slice(&out.stdout).unwrap();
    (out.status.code().unwrap(), v)
}

#[test]
fn cli_prints_the_optimum_and_names_bad_keys() {
    let (code, v) = dea(&["optimize", "V=5", "--vary", "h_a0,h_p0"]);
    assert_eq!(code, 0);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["limited_by"], "breakdown");
    assert_eq!(v["at_bound"]["h_p0"], "lower");
    for k in ["optimum", "projected_gradient", "bounds"] {
        assert!(v[k]["h_a0"].is_number() || v[k]["h_a0"].is_array(), "{k}");
    }
    assert!(v["theta_deg"].as_f64().unwrap() > v["start_theta_deg"].as_f64().unwrap());
    // A scene without breakdown is optimised in `limits`.
    let (_, si) = dea(&["optimize", "scene=si", "--vary", "h_a0"]);
    let (_, lim) = dea(&["optimize", "scene=limits", "--vary", "h_a0"]);
    assert_eq!(si["theta_deg"], lim["theta_deg"]);
    for (keys, bad) in [
        ("h_a0,foo", "foo"),
        ("c2", "c2"),
        ("V", "V"),
        ("h_a0,h_a0", "h_a0"),
        ("mu", "mu"),
    ] {
        let (code, v) = dea(&["optimize", "--vary", keys]);
        assert_eq!(code, 2, "{keys}");
        assert_eq!(v["status"], "invalid");
        assert_eq!(v["key"], bad, "{keys}: {v}");
    }
    let (code, v) = dea(&["optimize", "--vary", "h_a0", "--cap", "-1"]);
    assert_eq!((code, v["key"].as_str()), (2, Some("--cap")));
    let (code, v) = dea(&["optimize"]);
    assert_eq!((code, v["key"].as_str()), (2, Some("--vary")));
}

/// `dea table1`: the SI's nine rows, then this design's θ at its limit,
/// the same number `dea solve` reports as `limit_theta_deg`.
#[test]
fn table1_rows_and_this_design() {
    let (code, v) = dea(&["table1", "h_a0=0.6"]);
    assert_eq!(code, 0);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    assert!(rows
        .iter()
        .all(|r| r["label"].as_str().is_some_and(|l| !l.is_empty())));
    assert_eq!(rows[2]["label"], "Christianson et al. [3]");
    assert_eq!(rows[2]["bending_angle_text"], "~34.0");
    assert_eq!(rows[2]["bending_angle_estimated"], true);
    assert!(rows[1]["bending_angle_deg"].is_null()); // Cheng et al. [2]: N/A
    let me = &rows[9];
    assert_eq!(me["label"], "this design");
    let (_, s) = dea(&["solve", "h_a0=0.6&scene=limits"]);
    assert_eq!(me["bending_angle_deg"], s["limit_theta_deg"]);
    assert_eq!(me["limit_kV"], s["limit_kV"]);
}
