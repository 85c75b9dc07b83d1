//! `dea sweep` streams: chunked runs agree with the serial sweep, the
//! thread count changes nothing, and a reader that stops early is fine.

use std::io::{BufRead, BufReader};
use std::process::{Command, Output, Stdio};

use dea::model::{Params, Scene};
use dea::numerics::solver::Options;

fn dea(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .output()
        .expect("run dea")
}

/// Points per chunk in `dea sweep` (src/bin/dea.rs, SWEEP_CHUNK).
const CHUNK: usize = 4096;

/// 20 000 points over 0–20 kV is five chunks, all on the branch (the fold
/// is at 20.05 kV, so the last chunks are the hard, steep part).
#[test]
fn chunked_sweep_is_the_same_for_1_and_2_jobs_and_agrees_with_the_serial_sweep() {
    let args = ["sweep", "", "--from", "0", "--to", "20", "--steps", "20000"];
    let one = dea(&[&args[..], &["--jobs", "1"]].concat());
    let two = dea(&[&args[..], &["--jobs", "2"]].concat());
    assert_eq!(one.status.code(), Some(0));
    assert_eq!(two.status.code(), Some(0));
    // Byte for byte: chunk boundaries do not depend on the thread count.
    assert!(one.stdout == two.stdout, "1 and 2 jobs differ");

    let serial =
        Params::default()
            .model(Scene::SI)
            .unwrap()
            .sweep(0.0, 20.0, 20000, &Options::default());
    let text = String::from_utf8(one.stdout).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 20000);
    let mut worst = 0f64;
    for (i, (row, (v, st))) in rows.iter().zip(&serial.points).enumerate() {
        let cols: Vec<&str> = row.split(',').collect();
        assert_eq!(cols[0].parse::<f64>().unwrap(), *v, "row {i}");
        let st = st.as_ref().expect("on the branch below the fold");
        let theta: f64 = cols[1].parse().unwrap();
        if i < CHUNK {
            // The first chunk is the serial sweep itself: same bits.
            assert_eq!(theta, st.theta_deg, "row {i}");
        } else {
            // Later chunks start cold: two roots of the same monotone
            // dU/dθ, each with |dU/dθ| ≤ 1e-12·scale (the default tol).
            // 1e-10 relative is the accuracy docs/model.md ("Accuracy")
            // promises against a double-double reference; the seams land
            // far inside it.
            let rel = (theta - st.theta_deg).abs() / st.theta_deg;
            assert!(rel <= 1e-10, "row {i}: {theta} vs {}", st.theta_deg);
            worst = worst.max(rel);
        }
    }
    // Some seam row really differs in its last digits, or the test would
    // not show that chunks are cold-started.
    assert!(
        worst > 0.0,
        "no row after a seam differs: chunks not cold-started?"
    );
}

/// Past the fold a chunk starts cold too and reports no_equilibrium, as
/// the serial sweep does; the row count and columns are unchanged.
#[test]
fn chunks_past_the_fold_report_no_equilibrium() {
    let out = dea(&[
        "sweep", "", "--from", "0", "--to", "25", "--steps", "10000", "--jobs", "2",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 10000);
    let serial =
        Params::default()
            .model(Scene::SI)
            .unwrap()
            .sweep(0.0, 25.0, 10000, &Options::default());
    for (row, (_, st)) in rows.iter().zip(&serial.points) {
        assert_eq!(row.ends_with(",ok"), st.is_some(), "{row}");
        assert_eq!(row.split(',').count(), 9);
    }
}

/// `dea sweep … | head`: the reader closes the pipe after a few lines;
/// dea stops early, exits 0, and panics nowhere.
#[test]
fn a_reader_that_closes_early_ends_the_sweep_cleanly() {
    for jobs in ["1", "2"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
            .args([
                "sweep", "", "--from", "0", "--to", "25", "--steps", "5000000", "--jobs", jobs,
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run dea");
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        for _ in 0..10 {
            let l = lines.next().unwrap().unwrap();
            assert!(l.ends_with(",ok") || l.ends_with(",status"), "{l}");
        }
        drop(lines);
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "jobs {jobs}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        // It stopped early: far fewer than 5 million points were solved.
        let iterations: u64 = err
            .split(" iterations")
            .next()
            .and_then(|s| s.rsplit(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("summary: {err}"));
        assert!(iterations < 1_000_000, "{err}");
    }
}

#[test]
fn bad_jobs_values_name_the_flag() {
    for bad in ["0", "-1", "two", "100000"] {
        let out = dea(&[
            "sweep", "", "--from", "0", "--to", "5", "--steps", "3", "--jobs", bad,
        ]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(j["key"], "--jobs");
        assert!(j["message"]
            .as_str()
            .unwrap()
            .starts_with(&format!("--jobs = {bad}")));
    }
}

/// `dea sweep` fills only what a row prints (`Fill::Row`: no tip, no
/// capacitance): a sweep of one chunk is, byte for byte, the page's CSV
/// export of `Model::sweep` (every field filled), in the SI scene and in
/// scenes with a check column and more energies, up to past the fold.
#[test]
fn cli_rows_are_the_page_export_of_the_same_sweep() {
    for q in [
        "",
        "scene=limits&h_a0=0.4",
        "scene=gripper&V=3",
        "bend_len=opp",
    ] {
        let out = dea(&["sweep", q, "--from", "0", "--to", "30", "--steps", "4000"]);
        assert_eq!(out.status.code(), Some(0), "{q}");
        let st = dea::share::decode(q).state;
        let m = st.params.model(st.scene).unwrap();
        let page = dea::export::sweep_csv(&m.sweep(0.0, 30.0, 4000, &st.solver_options()));
        // The SI design folds at 20.05 kV: rows past it are compared too.
        assert!(!q.is_empty() || page.contains("no_equilibrium"));
        assert!(
            String::from_utf8(out.stdout).unwrap() == page,
            "{q}: the CLI's CSV differs from the page's"
        );
    }
}
