//! `dea curve`: the CLI prints the chart data of `dea::analysis::curves`,
//! bit for bit (CSV: every number parsed back is the same f64; JSON: the
//! same value as the analysis result's own serialisation), for the
//! link's design, scene and view.

use std::process::Command;

use dea::analysis::curves::{
    energy_curves, force_curve_of, materials_overlay, theta_v_curve, MATERIALS_MAX_STEPS,
};
use dea::analysis::{BranchEnd, Solution};
use dea::model::materials::MATERIALS;
use dea::share::{decode, LinkState};
use serde::Serialize;
use serde_json::Value;

/// `dea curve ARGS…`: exit code and stdout.
fn dea(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .arg("curve")
        .args(args)
        .output()
        .expect("run dea");
    (
        out.status.code(),
        String::from_utf8(out.stdout).expect("UTF-8"),
    )
}

fn state(q: &str) -> LinkState {
    decode(q).state
}

/// The CLI's JSON for `which` at `q`, checked against `want` (the analysis
/// result): every field of `want` serialises to what the CLI printed.
fn json_matches(which: &str, q: &str, want: &impl Serialize) -> Value {
    let (code, out) = dea(&[which, q]);
    assert_eq!(code, Some(0), "{which} {q}: {out}");
    let got: Value = serde_json::from_str(&out).expect("one JSON object");
    assert_eq!(got["status"], "ok");
    assert_eq!(got["curve"], which);
    // Both sides through the same text: the numbers are equal iff the
    // shortest round-trip digits are.
    let want: Value =
        serde_json::from_str(&serde_json::to_string(want).unwrap()).expect("serialises");
    for (k, v) in want.as_object().expect("an object") {
        assert_eq!(&got[k], v, "{which} {q}: field {k}");
    }
    got
}

/// The CSV's rows after the header, as cells.
fn csv_rows(which: &str, q: &str, header: &str) -> Vec<Vec<String>> {
    let (code, out) = dea(&[which, q, "--format", "csv"]);
    assert_eq!(code, Some(0), "{which} {q}: {out}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some(header), "{which} {q}");
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|e| panic!("`{s}`: {e}"))
}

fn same_points(rows: &[Vec<String>], from: usize, want: &[(f64, f64)], what: &str) {
    assert_eq!(rows.len(), want.len(), "{what}: rows");
    for (r, &(a, b)) in rows.iter().zip(want) {
        // Rust's float parsing is exact and `{}` prints the shortest
        // round-trip digits: the same bits, no tolerance.
        assert_eq!(num(&r[from]).to_bits(), a.to_bits(), "{what}: {r:?}");
        assert_eq!(num(&r[from + 1]).to_bits(), b.to_bits(), "{what}: {r:?}");
    }
}

#[test]
fn theta_v_is_the_analysis_curve_and_ends_at_the_fold() {
    for q in ["", "vmax=10&npts=51", "h_a0=0.4&vmax=40&tol=1e-10"] {
        let s = state(q);
        let m = s.params.model(s.scene).unwrap();
        let c = theta_v_curve(&m, s.view.vmax, s.view.npts, &s.solver_options());
        json_matches("theta-v", q, &c);
        let rows = csv_rows("theta-v", q, "V_kV,theta_deg");
        same_points(&rows, 0, &c.points, q);
        assert!(c.iterations > 0 && c.evaluations >= c.iterations, "{q}");
    }
    // Table 2 to 25 kV: the branch folds at 20.05 kV (pull-in), and the
    // curve's last point is the fold itself.
    let s = state("");
    let m = s.params.model(s.scene).unwrap();
    let c = theta_v_curve(&m, 25.0, s.view.npts, &s.solver_options());
    let (v_end, t_end) = c.end.expect("the fold is inside 0..25 kV");
    assert!(matches!(c.branch_end, BranchEnd::Fold { .. }));
    assert!((v_end - 20.05).abs() < 0.01, "fold at {v_end} kV");
    assert_eq!(c.points.last(), Some(&(v_end, t_end)));
}

#[test]
fn energy_is_the_analysis_curves_on_the_pages_range() {
    for q in ["V=5", "V=19&nth=101", "V=22", "scene=gripper&V=5&F_tip=2"] {
        let s = state(q);
        let m = s.params.model(s.scene).unwrap();
        let opts = s.solver_options();
        let sol = m.solve(s.params.v_kv, &opts);
        let (st, end) = match &sol {
            Solution::Ok(st) => (Some(st), BranchEnd::NoLoad),
            Solution::NoEquilibrium { end, .. } => (None, *end),
        };
        let hi = dea::plot::energy::held_range_rad(None, st, &end);
        let c = energy_curves(&m, s.params.v_kv, hi, s.view.nth, st.map(|s| s.theta_rad));
        json_matches("energy", q, &c);
        assert_eq!(
            c.series.len(),
            m.scene.energies().count() + 1,
            "{q}: one series a term and the total"
        );
        assert_eq!(c.equilibrium.is_some(), st.is_some(), "{q}");
        let (code, out) = dea(&["energy", q, "--format", "csv"]);
        assert_eq!(code, Some(0));
        assert_eq!(
            out,
            dea::export::energy_csv(&c),
            "{q}: the page's energy CSV"
        );
    }
}

#[test]
fn force_is_the_work_curve_from_the_blocked_force() {
    for q in [
        "scene=gripper&V=5",
        "scene=gripper&V=9.5",
        "scene=gripper&V=5&F_tip=6",
    ] {
        let s = state(q);
        let c = force_curve_of(&s.params, s.scene, &s.solver_options()).expect(q);
        json_matches("force", q, &c);
        let rows = csv_rows("force", q, "theta_deg,F_mN");
        same_points(&rows, 0, &c.points, q);
        // F at θ = 0 is the blocked force, exactly: the curve's θ = 0
        // point is the same formula at the same θ.
        let at0 = c.points.iter().find(|p| p.0 == 0.0).expect("θ = 0 drawn");
        let m = s.params.model(s.scene).unwrap();
        let b = m.blocked_force(s.params.v_kv).unwrap();
        assert_eq!(c.blocked_mn, b, "{q}");
        // y_tip′(0) = l/2 exactly vs. the dual-number derivative: rounding.
        assert!(
            (at0.1 - b).abs() <= 1e-12 * b.abs(),
            "{q}: F(0) = {}",
            at0.1
        );
    }
    // Without the tip load there is no force curve: an `invalid` object.
    let (code, out) = dea(&["force", "V=5"]);
    assert_eq!(code, Some(2));
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        (v["status"].as_str(), v["key"].as_str()),
        (Some("invalid"), Some("scene"))
    );
}

#[test]
fn materials_is_every_presets_curve() {
    for q in [
        "scene=materials",
        "scene=materials&vmax=12&npts=400&h_a0=0.4",
    ] {
        let s = state(q);
        let steps = s.view.npts.min(MATERIALS_MAX_STEPS);
        let o = materials_overlay(&s.params, s.scene, s.view.vmax, steps, &s.solver_options());
        assert_eq!(o.curves.len(), MATERIALS.len());
        json_matches("materials", q, &o);
        let rows = csv_rows("materials", q, "material,V_kV,theta_deg");
        for c in &o.curves {
            let mine: Vec<Vec<String>> = rows.iter().filter(|r| r[0] == c.key).cloned().collect();
            same_points(&mine, 1, &c.points, c.key);
            assert!(c.points.len() <= steps, "{q}: {} ≤ {steps} voltages", c.key);
        }
    }
}

#[test]
fn a_bad_curve_name_or_format_is_invalid() {
    for args in [&["thetav"][..], &[], &["energy", "V=5", "--format", "xml"]] {
        let (code, out) = dea(args);
        assert_eq!(code, Some(2), "{args:?}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["status"], "invalid", "{args:?}");
    }
}
