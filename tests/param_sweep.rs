//! θ against a design parameter (the page's `chart-theta-p`):
//! every point is a cold solve, so it is bit for bit what `dea solve`
//! prints for that design; gaps carry the reason `dea solve` gives; and
//! the cost of a 100-point sweep, the work per V input while the chart is
//! shown, is measured.

use std::process::Command;
use std::time::Instant;

use dea::design::param_sweep::{theta_over, Gap};
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;
use dea::share::decode;
use serde_json::Value;

/// `dea solve QUERY`: its JSON, and a field's number read from the text
/// with Rust's parser (which rounds correctly; serde_json's default float
/// parsing can be an ulp off).
fn solve(query: &str) -> (Value, impl Fn(&str) -> Option<f64>) {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(["solve", query])
        .output()
        .expect("run dea");
    let text = String::from_utf8(out.stdout).unwrap();
    let j = serde_json::from_str(&text).expect("dea solve prints JSON");
    let field = move |k: &str| {
        let at = text.find(&format!("\"{k}\":"))? + k.len() + 3;
        let end = text[at..].find([',', '}']).map_or(text.len(), |e| at + e);
        text[at..end].parse::<f64>().ok()
    };
    (j, field)
}

/// Each point of the sweep against `dea solve '<link>&key=value&V=v'`:
/// θ equal as printed numbers (shortest round-trip text: equal text is
/// equal bits); a pull-in gap is `no_equilibrium` there, a breakdown gap
/// an `ok` state with `field_over_breakdown` ≥ 1. `every` thins the
/// points checked (each is a process start).
fn check(link: &str, key: &str, v_kv: f64, n: usize, every: usize) -> (usize, usize) {
    let s = decode(link).state;
    let sw = theta_over(&s.params, s.scene, key, v_kv, n, &s.solver_options()).unwrap();
    assert_eq!(sw.points.len(), n);
    let (mut ok, mut gaps) = (0, 0);
    for pt in sw.points.iter().step_by(every) {
        let q = format!("{link}&{key}={}&V={v_kv}", pt.value);
        let (j, num) = solve(&q);
        match &pt.theta_deg {
            Ok(t) => {
                assert_eq!(j["status"], "ok", "{q}");
                assert_eq!(num("theta_deg"), Some(*t), "{q}");
                ok += 1;
            }
            Err(Gap::NoEquilibrium(_)) => {
                assert_eq!(j["status"], "no_equilibrium", "{q}");
                gaps += 1;
            }
            Err(Gap::Exceeded(k, v)) => {
                assert_eq!(j["status"], "ok", "{q}");
                assert_eq!(num(k), Some(*v), "{q}");
                assert!(*v >= 1.0);
                gaps += 1;
            }
            Err(Gap::Invalid(e)) => panic!("{q}: a slider value is invalid: {e}"),
        }
    }
    (ok, gaps)
}

#[test]
fn each_point_is_a_dea_solve_bit_for_bit() {
    // h_a0 (log grid) at 5 kV: thin layers are past pull-in, thick ones
    // not; every point checked.
    let (ok, gaps) = check("ver=1", "h_a0", 5.0, 61, 1);
    assert!(ok > 20 && gaps > 20, "{ok} {gaps}");
    // Linear grids (exact decimals) and the other geometry, thinned.
    for key in ["l_opp", "h_p0", "h_c0", "w_c0", "w_m0"] {
        let (ok, _) = check("ver=1", key, 5.0, 41, 4);
        assert!(ok > 0, "{key}");
    }
    // Near pull-in (20 kV) with the opp bending length, and the limits
    // scene, where breakdown makes gaps of states that exist.
    check("ver=1&bend_len=opp", "l_opp", 20.0, 41, 4);
    let (_, gaps) = check("ver=1&scene=limits", "h_a0", 12.0, 41, 2);
    assert!(gaps > 0);
}

/// Gaps come in runs with one reason each, in order, and cover exactly
/// the points without θ.
#[test]
fn gaps_cover_the_points_without_theta() {
    let sw = theta_over(
        &Params::default(),
        Scene::SI,
        "h_a0",
        20.0,
        81,
        &Options::default(),
    )
    .unwrap();
    let gaps = sw.gaps();
    let covered: usize = gaps.iter().map(|(a, b, _)| b - a + 1).sum();
    assert_eq!(covered + sw.solved(), sw.points.len());
    assert_eq!(gaps[0].0, 0, "the thinnest layer is past pull-in");
    assert_eq!(gaps[0].2.short(), "pull-in");
    assert!(gaps[0].2.describe().contains("pull-in"));
}

/// The work per V input while the chart is shown: one 100-point sweep of
/// each geometry key at 5 and 20 kV (cold solves; median and worst of 5
/// runs each, no warm-up). The bound, 20 ms per sweep natively, is far
/// above what it takes (≈ 0.1–0.5 ms here) and below a frame even on the
/// loaded 2-core machine; Chromium runs the wasm ~2–3× slower.
#[test]
fn a_hundred_point_sweep_is_cheap() {
    let p = Params::default();
    let o = Options::default();
    let mut report = Vec::new();
    for key in ["h_a0", "h_p0", "h_c0", "l_opp", "w_c0", "w_m0"] {
        for v in [5.0, 20.0] {
            let mut ms: Vec<f64> = (0..5)
                .map(|_| {
                    let t = Instant::now();
                    let sw = theta_over(&p, Scene::SI, key, v, 100, &o).unwrap();
                    assert_eq!(sw.points.len(), 100);
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            ms.sort_by(f64::total_cmp);
            let sw = theta_over(&p, Scene::SI, key, v, 100, &o).unwrap();
            report.push(format!(
                "{key} at {v} kV: median {:.3} ms, worst {:.3} ms, {} evaluations, {} with θ",
                ms[2],
                ms[4],
                sw.evaluations(),
                sw.solved()
            ));
            assert!(ms[2] < 20.0, "{}", report.last().unwrap());
        }
    }
    eprintln!("{}", report.join("\n"));
}
