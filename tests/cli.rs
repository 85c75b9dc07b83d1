//! The `dea` binary, end to end.

use std::io::Read;
use std::process::{Command, Output, Stdio};

use dea::model::{Params, Scene};
use dea::share::decode;
use serde_json::Value;

fn dea(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .output()
        .expect("run dea")
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

#[test]
fn solve_default_prints_the_documented_keys() {
    let out = dea(&["solve"]);
    assert_eq!(out.status.code(), Some(0));
    let j = json(&out);
    for key in [
        "status",
        "theta_rad",
        "theta_deg",
        "lambda1",
        "U_strain_J",
        "U_electric_J",
        "U_bending_J",
        "U_total_J",
        "field_V_per_m",
        "capacitance_F",
        "iterations",
        "evaluations",
    ] {
        assert!(j.get(key).is_some(), "missing {key}");
    }
    assert_eq!(j["status"], "ok");
    // Same number as the library (and so as the browser) for the same input.
    let lib = Params::default()
        .model(Scene::default())
        .unwrap()
        .solve(5.0, &Default::default());
    assert_eq!(
        j["theta_deg"].as_f64().unwrap(),
        lib.state().unwrap().theta_deg
    );
}

#[test]
fn full_link_and_bare_query_agree() {
    let link = "https://dea.example/designer/?ver=1&V=6.5&h_a0=0.4&bend_len=opp";
    let a = json(&dea(&["solve", link]));
    let b = json(&dea(&["solve", "V=6.5&h_a0=0.4&bend_len=opp"]));
    assert_eq!(a, b);
    let st = decode(link).state;
    let lib = st
        .params
        .model(st.scene)
        .unwrap()
        .solve(st.params.v_kv, &st.solver_options());
    assert_eq!(
        a["theta_deg"].as_f64().unwrap(),
        lib.state().unwrap().theta_deg
    );
}

#[test]
fn past_the_fold_reports_pull_in() {
    let out = dea(&["solve", "V=25"]);
    assert_eq!(out.status.code(), Some(0));
    let j = json(&out);
    assert_eq!(j["status"], "no_equilibrium");
    let v = j["pull_in_kV"].as_f64().unwrap();
    assert!((v - 20.0509).abs() < 1e-3, "{v}");
}

#[test]
fn invalid_input_names_the_key_and_exits_2() {
    for (q, key) in [
        ("h_a0=-3", "h_a0"),
        ("V=abc", "V"),
        ("bend_len=arc", "bend_len"),
        ("c1=NaN", "c1"),
    ] {
        let out = dea(&["solve", q]);
        assert_eq!(out.status.code(), Some(2), "{q}");
        let j = json(&out);
        assert_eq!(j["status"], "invalid");
        assert_eq!(j["key"], key);
        assert!(j["message"].as_str().unwrap().starts_with(key), "{j}");
    }
    // Unknown keys warn on stderr and are otherwise ignored.
    let out = dea(&["solve", "V=5&colour=red"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown key `colour`"));
}

#[test]
fn sweep_csv() {
    let out = dea(&["sweep", "V=1", "--from", "0", "--to", "25", "--steps", "11"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "V_kV,theta_deg,lambda1,U_strain_J,U_electric_J,U_bending_J,U_total_J,field_V_per_m,status"
    );
    assert_eq!(lines.len(), 12);
    assert!(lines[1].starts_with("0,0,1,"));
    assert!(lines[11].starts_with("25,") && lines[11].ends_with("no_equilibrium"));
    // 20 kV (row 9) is on the branch, 22.5 kV (row 10) past the fold.
    assert!(lines[9].starts_with("20,") && lines[9].ends_with(",ok"));
    assert!(lines[10].ends_with("no_equilibrium"));
    for bad in [
        vec!["sweep", "--from", "0", "--to", "5"],
        vec!["sweep", "--from", "0", "--to", "5", "--steps", "0"],
        vec!["sweep", "--from", "-1", "--to", "5", "--steps", "3"],
        vec![
            "sweep", "--from", "0", "--to", "5", "--steps", "3", "--what",
        ],
    ] {
        let out = dea(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert_eq!(json(&out)["status"], "invalid");
    }
}

/// The SI scene reproduces, bit for bit, what `dea` printed before effects
/// became self-describing (tests/golden, written by commit 284d434):
/// every solve, and every sweep row except where the grid itself was
/// mended on purpose (see [`assert_sweep_as_golden`]).
#[test]
fn si_scene_is_bit_identical_to_the_golden_outputs() {
    let golden = include_str!("golden/si_solve.jsonl");
    let mut n = 0;
    for line in golden.lines() {
        let g: Value = serde_json::from_str(line).unwrap();
        let q = g["query"].as_str().unwrap();
        let now = json(&dea(&["solve", q]));
        for (k, v) in g["out"].as_object().unwrap() {
            // Numbers compare as JSON numbers printed shortest round-trip:
            // equal text is equal bits.
            assert_eq!(&now[k], v, "{q}: {k}");
        }
        // And the new scene key says the same thing.
        if !q.contains("effects=") {
            let again = json(&dea(&["solve", &format!("{q}&scene=si")]));
            assert_eq!(again, now, "{q}");
        }
        n += 1;
    }
    assert_eq!(n, 30);
    // (args, golden, V_i·100 = first + step·i, rows whose V moved)
    for (args, file, first, step, moved) in [
        (
            [
                "sweep", "ver=1", "--from", "0", "--to", "25", "--steps", "101",
            ],
            include_str!("golden/si_sweep_default.csv"),
            0,
            25,
            8,
        ),
        (
            [
                "sweep",
                "bend_len=opp&h_a0=0.3",
                "--from",
                "30",
                "--to",
                "0",
                "--steps",
                "61",
            ],
            include_str!("golden/si_sweep_opp_down.csv"),
            3000,
            -50,
            1,
        ),
    ] {
        let out = dea(&args);
        let now = String::from_utf8(out.stdout).unwrap();
        let v_text = |i: usize| hundredths(first + step * i as i64);
        assert_eq!(
            assert_sweep_as_golden(&now, file, v_text),
            moved,
            "{args:?}"
        );
    }
}

/// `n`/100 written from the integers: what a grid voltage must print as.
fn hundredths(n: i64) -> String {
    let s = format!("{}.{:02}", n / 100, n % 100);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A sweep against its golden file (made by commit 284d434 on the old
/// grid `from + (to − from)·(i/n)`, which put V one or two ulps off the
/// decimal in some rows: 1.7500000000000002, 14.499999999999998). The
/// grid is now the double nearest each decimal, so:
///
/// * every V prints as its exact decimal, `v_text(i)`;
/// * a row whose V and whose predecessor's V are unchanged is bit for bit
///   the golden row (continuation starts each point from the one before;
///   a start that moved by an ulp is wiped out by Newton's quadratic
///   convergence, which this pins);
/// * a row whose V moved, or that follows one (its warm start moved), has
///   the golden status, and θ within |dθ/dV|·|ΔV| + 1e-10·|θ|: ΔV is the
///   V's own move (0 for a follower), dθ/dV twice the larger of the
///   golden's one-sided slopes on either side (θ(V) is smooth and
///   monotone away from the fold, so that bounds the local slope), and
///   1e-10·|θ| the solver tolerance: both θ are roots with |dU/dθ| ≤
///   tol·scale (tol = 1e-12) on a bracket where dU/dθ is monotone, so they
///   differ by ≲ 2·tol·scale/U″ ~ 1e-12 relative, with room for the
///   conditioning near the fold (as in src/model/stream.rs's tests).
///
/// The golden files are kept as 284d434 wrote them (no regeneration: the
/// rule above checks them as they are). Returns how many rows' V moved.
fn assert_sweep_as_golden(now: &str, golden: &str, v_text: impl Fn(usize) -> String) -> usize {
    let now: Vec<&str> = now.lines().collect();
    let gold: Vec<&str> = golden.lines().collect();
    assert_eq!(now.len(), gold.len());
    assert_eq!(now[0], gold[0], "header");
    let cols = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let (now, gold): (Vec<_>, Vec<_>) = (
        now[1..].iter().map(|l| cols(l)).collect(),
        gold[1..].iter().map(|l| cols(l)).collect(),
    );
    let num = |r: &Vec<String>, c: usize| r[c].parse::<f64>().unwrap();
    let mut moved = 0;
    for (i, (n, g)) in now.iter().zip(&gold).enumerate() {
        assert_eq!(n[0], v_text(i), "row {i}: V printed with rounding noise");
        let same_v = |j: usize| now[j][0] == gold[j][0];
        moved += usize::from(!same_v(i));
        if same_v(i) && (i == 0 || same_v(i - 1)) {
            assert_eq!(n, g, "row {i}: not bit for bit the golden row");
            continue;
        }
        let status = n.len() - 1;
        assert_eq!(n[status], g[status], "row {i}");
        if g[status] != "ok" {
            continue;
        }
        let (v, t) = (num(g, 0), num(g, 1));
        let slope = |j: usize| (num(&gold[j], 1) - t).abs() / (num(&gold[j], 0) - v).abs();
        let mut dtdv = 0f64;
        for j in [i.wrapping_sub(1), i + 1] {
            if j < gold.len() && gold[j][status] == "ok" {
                dtdv = dtdv.max(2.0 * slope(j));
            }
        }
        let tol = dtdv * (num(n, 0) - v).abs() + 1e-10 * t.abs();
        let err = (num(n, 1) - t).abs();
        assert!(
            err <= tol,
            "row {i}: θ {} vs golden {t}: {err:e} > {tol:e}",
            n[1]
        );
    }
    moved
}

#[test]
fn limits_scene_prints_the_limits_and_costs_by_effect() {
    let j = json(&dea(&["solve", "scene=limits"]));
    assert_eq!(j["status"], "ok");
    for k in [
        "field_over_breakdown",
        "V_breakdown_kV",
        "theta_breakdown_deg",
        "limit_kV",
        "pull_in_kV",
        "pull_in_theta_deg",
        "snap_theta_deg",
        "release_kV",
        "release_theta_deg",
        "return_theta_deg",
    ] {
        assert!(j[k].as_f64().is_some_and(f64::is_finite), "{k}: {}", j[k]);
    }
    assert_eq!(j["limited_by"], "breakdown");
    assert_eq!(j["limit_kV"], j["V_breakdown_kV"]);
    let by = j["evaluations_by_effect"].as_object().unwrap();
    assert_eq!(by.len(), 5);
    assert!(by.values().all(|v| v.as_u64().unwrap() > 0), "{by:?}");
    // The SI scene: no limit fields, and only its three effects counted.
    let si = json(&dea(&["solve"]));
    assert!(si.get("V_breakdown_kV").is_none() && si.get("release_kV").is_none());
    let by = si["evaluations_by_effect"].as_object().unwrap();
    let keys: Vec<_> = by.keys().map(String::as_str).collect();
    assert_eq!(keys, ["bending", "electric", "strain"]);
    // Breakdown beyond the fold: null, and pull-in limits.
    let j = json(&dea(&["solve", "scene=limits&E_b=1000"]));
    assert_eq!(j["V_breakdown_kV"], Value::Null);
    assert_eq!(j["limited_by"], "pull_in");
    // Non-convex Yeoh: release is null with a reason.
    let j = json(&dea(&["solve", "scene=limits&c2=-0.01"]));
    assert_eq!(j["release_kV"], Value::Null);
    assert_eq!(j["release"]["kind"], "never_returns");
}

#[test]
fn bad_scene_effect_and_breakdown_values_name_their_key() {
    for (q, key) in [
        ("scene=limits&E_b=0", "E_b"),
        ("scene=limits&E_b=-3", "E_b"),
        ("scene=gripperz", "scene"),
        ("effects=strain,magic", "effects"),
        ("scene=limits&E_b_exp=abc", "E_b_exp"),
    ] {
        let out = dea(&["solve", q]);
        assert_eq!(out.status.code(), Some(2), "{q}");
        let j = json(&out);
        assert_eq!(j["status"], "invalid", "{q}");
        assert_eq!(j["key"], key, "{q}");
    }
    // In a link the bad value is reported and nothing else changes.
    let d = decode("scene=limits&E_b=0&V=7");
    assert_eq!(d.state.params.v_kv, 7.0);
    assert_eq!(d.state.params.get("E_b"), Params::default().get("E_b"));
    assert_eq!(d.state.scene, Scene::LIMITS);
}

#[test]
fn hysteresis_sweep_goes_up_and_back_down() {
    let out = dea(&[
        "sweep",
        "scene=limits",
        "--from",
        "0",
        "--to",
        "21",
        "--steps",
        "22",
        "--hysteresis",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].ends_with(",field_over_breakdown,status,direction"),
        "{}",
        lines[0]
    );
    assert_eq!(lines.len(), 1 + 44);
    assert!(lines[1..23].iter().all(|l| l.ends_with(",up")));
    assert!(lines[23..].iter().all(|l| l.ends_with(",down")));
    // 21 kV (past pull-in at 20.05) on the way up is on the snapped branch.
    let theta = |l: &str| l.split(',').nth(1).unwrap().parse::<f64>().unwrap();
    assert!(theta(lines[22]) > 3100.0, "{}", lines[22]);
    // At 18 kV, down (above release 17.74 kV) stays far; up was near.
    let at = |v: &str, dir: &str| {
        *lines
            .iter()
            .find(|l| l.starts_with(&format!("{v},")) && l.ends_with(dir))
            .unwrap()
    };
    assert!(theta(at("18", "down")) > 3100.0 && theta(at("18", "up")) < 3100.0);
}

#[test]
fn gripper_prints_load_outputs_and_bad_material_keys_are_named() {
    let j = json(&dea(&["solve", "scene=gripper&F_tip=0.5&V=5"]));
    assert_eq!(j["status"], "ok");
    for k in [
        "U_load_J",
        "U_weight_J",
        "blocked_force_mN",
        "V_breakdown_kV",
        "field_over_breakdown",
    ] {
        assert!(j[k].as_f64().is_some_and(f64::is_finite), "{k}: {}", j[k]);
    }
    // SI scene: the new energies are null, no blocked force.
    let si = json(&dea(&["solve"]));
    assert_eq!(si["U_load_J"], Value::Null);
    assert!(si.get("blocked_force_mN").is_none());
    for (q, key) in [
        ("scene=gripper&F_tip=-1", "F_tip"),
        ("model=ogden", "model"),
        ("material=vinyl", "material"),
        ("model=gent&Jm=0", "Jm"),
        ("model=gent&Jm=-5", "Jm"),
        ("medium=oil", "medium"),
    ] {
        let out = dea(&["solve", q]);
        assert_eq!(out.status.code(), Some(2), "{q}");
        let j = json(&out);
        assert_eq!(
            (j["status"].as_str(), j["key"].as_str()),
            (Some("invalid"), Some(key)),
            "{q}"
        );
    }
    // A preset with an override round-trips through a link.
    let d = decode("material=vhb4910&eps_r=4.2");
    assert_eq!(d.state.params.choice("model"), Some("gent"));
    assert_eq!(d.state.params.eps_r, 4.2);
    assert_eq!(
        dea::share::encode(&d.state),
        "ver=1&material=vhb4910&eps_r=4.2"
    );
}

#[test]
fn accuracy_prints_every_method_and_tolerance_against_the_reference() {
    let out = dea(&["accuracy", "V=5"]);
    assert_eq!(out.status.code(), Some(0));
    let j = json(&out);
    let r = &j["reference"];
    assert!(r["theta_deg"].as_f64().is_some() && r["ns"].as_f64().unwrap() > 0.0);
    assert_eq!(r["method"], "double_double_newton");
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5 * 7);
    for row in rows {
        for k in [
            "method",
            "tol",
            "theta_deg",
            "rel_error",
            "iterations",
            "evaluations",
            "ns_per_solve",
        ] {
            assert!(!row[k].is_null(), "{k} in {row}");
        }
        // rel_error is measured: recompute it from the printed angles.
        let (t, tr) = (
            row["theta_deg"].as_f64().unwrap(),
            r["theta_deg"].as_f64().unwrap(),
        );
        let e = row["rel_error"].as_f64().unwrap();
        assert!((e - (t - tr).abs() / tr).abs() <= 1e-15 + 1e-6 * e, "{row}");
    }
    let csv = String::from_utf8(dea(&["accuracy", "--format", "csv"]).stdout).unwrap();
    assert!(csv.starts_with("method,tol,theta_deg,rel_error,iterations,evaluations,ns_per_solve\n"));
    assert_eq!(csv.lines().count(), 1 + 35 + 1);
    let bad = dea(&["accuracy", "--format", "xml"]);
    assert_eq!(bad.status.code(), Some(2));
    assert_eq!(json(&bad)["key"], "--format");
    // The link's `method` takes every method.
    assert_eq!(
        json(&dea(&["solve", "method=golden&tol=1e-6"]))["status"],
        "ok"
    );
    assert_eq!(json(&dea(&["solve", "method=simplex"]))["key"], "method");
}

#[test]
fn inverse_and_sensitivity_from_the_command_line() {
    let j = json(&dea(&["inverse", "theta_deg=90"]));
    assert_eq!(j["status"], "ok");
    let v = j["V_kV"].as_f64().unwrap();
    // Forward at that voltage gives 90° back (solver tolerance).
    let back = json(&dea(&["solve", &format!("V={v}")]))["theta_deg"]
        .as_f64()
        .unwrap();
    assert!((back - 90.0).abs() < 1e-9, "{back}");
    let j = json(&dea(&["inverse", "theta_deg=5000"]));
    assert_eq!(
        (j["status"].as_str(), j["reason"].as_str()),
        (Some("impossible"), Some("pull_in"))
    );
    let j = json(&dea(&["inverse", "theta_deg=200&scene=limits"]));
    assert_eq!(j["reason"], "breakdown");
    let bad = dea(&["inverse", "theta_deg=abc"]);
    assert_eq!(
        (bad.status.code(), json(&bad)["key"].as_str()),
        (Some(2), Some("theta_deg"))
    );
    let bad = dea(&["inverse", "V=5"]);
    assert_eq!(json(&bad)["key"], "target");
    let s = json(&dea(&["sensitivity", "V=5"]));
    assert_eq!(s["status"], "ok");
    let rel = s["relative"].as_object().unwrap();
    for k in ["V", "h_a0", "c1", "Y", "eps_r", "l_opp"] {
        assert!(rel[k].as_f64().is_some_and(f64::is_finite), "{k}");
    }
    assert!((rel["l_opp"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    assert!(s["sigma_theta_deg"].as_f64().unwrap() > 0.0);
}

/// `dea sweep` writes the page's CSV: a row at or past breakdown has status
/// `breakdown`, not `ok` (the limits scene at Table 2 breaks down at
/// 9.775 kV, its fold is at 20 kV).
#[test]
fn sweep_rows_past_breakdown_have_status_breakdown() {
    let out = dea(&[
        "sweep",
        "scene=limits",
        "--from",
        "9",
        "--to",
        "11",
        "--steps",
        "21",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let ratio = header
        .iter()
        .position(|h| *h == "field_over_breakdown")
        .unwrap();
    let status = header.iter().position(|h| *h == "status").unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 21);
    for r in &rows {
        let over = r[ratio].parse::<f64>().unwrap() >= 1.0;
        assert_eq!(r[status], if over { "breakdown" } else { "ok" }, "{r:?}");
    }
    assert_eq!(rows[0][status], "ok");
    assert_eq!(rows[20][status], "breakdown");
}

/// `dea … | head -c 100`: the reader takes 100 bytes and goes. As
/// docs/cli.md says of a closed pipe, the run ends with exit 0 and no
/// panic on stderr, for the streaming commands (a long sweep) and for the
/// ones that print their answer line by line (a `curve`, `params`).
#[test]
fn a_reader_that_goes_early_ends_the_run_quietly() {
    for args in [
        &["sweep", "", "--from", "0", "--to", "8", "--steps", "200000"][..],
        &["curve", "materials", "", "--format", "csv"][..],
        &["params"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run dea");
        let mut head = [0u8; 100];
        child
            .stdout
            .take()
            .expect("stdout")
            .read_exact(&mut head)
            .expect("100 bytes of output");
        // stdout is dropped here: the pipe's reader is gone.
        let out = child.wait_with_output().expect("dea ends");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    }
}
