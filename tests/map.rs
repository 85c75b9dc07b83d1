//! `dea map` / `model::map`: every cell equals a single solve of that
//! design, bit for bit, for each output and any `--jobs`.

use std::process::Command;

use dea::analysis::Solution;
use dea::design::map::{map, Axis, CellStatus, MapOut};
use dea::model::effects::Effect;
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;

/// The single solve of one design, built independently of `model::map`.
fn single(p: &Params, out: MapOut) -> Option<f64> {
    let opts = Options::default();
    match out {
        MapOut::ThetaDeg => p
            .model(Scene::SI)
            .ok()?
            .solve(p.v_kv, &opts)
            .state()
            .map(|s| s.theta_deg),
        MapOut::FieldOverBreakdown => {
            let mut sc = Scene::SI;
            sc.set(Effect::Breakdown, true);
            match p.model(sc).ok()?.solve(p.v_kv, &opts) {
                Solution::Ok(s) => Some(s.check(Effect::Breakdown)?.value),
                _ => None,
            }
        }
        MapOut::LimitKv => p
            .model(Scene::LIMITS)
            .ok()?
            .limits(&opts)
            .limit()
            .map(|l| l.0),
    }
}

#[test]
fn cells_equal_single_solves_bit_for_bit() {
    let mut base = Params::default();
    base.set("V", 8.0).unwrap();
    let ax = Axis::parse("h_a0:0.3:0.8:6").unwrap();
    let ay = Axis::parse("Y:0.1:0.5:5").unwrap();
    for out in MapOut::ALL {
        let cells = map(&base, Scene::SI, out, &ax, &ay, &Options::default());
        assert_eq!(cells.len(), 30);
        for (k, c) in cells.iter().enumerate() {
            let (i, j) = (k % ax.n, k / ax.n);
            assert_eq!((c.x, c.y), (ax.value(i), ay.value(j)), "row-major");
            let mut p = base;
            p.set("h_a0", c.x).unwrap();
            p.set("Y", c.y).unwrap();
            let want = single(&p, out);
            assert_eq!(
                c.value.map(f64::to_bits),
                want.map(f64::to_bits),
                "{out:?} cell {k}"
            );
            assert_eq!(c.status == CellStatus::Ok, want.is_some());
        }
    }
}

#[test]
fn past_the_fold_and_out_of_range_cells_say_so() {
    let mut base = Params::default();
    base.set("V", 22.0).unwrap();
    let ax = Axis::parse("h_a0:-0.1:0.7:3").unwrap();
    let ay = Axis::parse("Y:0.2:0.2:1").unwrap();
    let cells = map(
        &base,
        Scene::SI,
        MapOut::ThetaDeg,
        &ax,
        &ay,
        &Options::default(),
    );
    assert!(matches!(&cells[0].status, CellStatus::Invalid(e) if e.key == "h_a0"));
    assert_eq!(cells[0].status.text(), "invalid:h_a0");
    assert_eq!(cells[1].status, CellStatus::NoEquilibrium);
    assert_eq!(cells[2].status, CellStatus::Ok);
    assert!(Axis::parse("h_a0:0:1").is_err());
    assert!(Axis::parse("nope:0:1:3").is_err());
    assert!(Axis::parse("h_a0:0:1:0").is_err());
}

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
    )
}

#[test]
fn cli_matches_the_library_for_any_jobs() {
    let mut base = Params::default();
    base.set("V", 6.0).unwrap();
    let (xs, ys) = ("w_c0:10:30:7", "h_a0:0.2:0.9:9");
    let (ax, ay) = (Axis::parse(xs).unwrap(), Axis::parse(ys).unwrap());
    for out in MapOut::ALL {
        let (code, one) = run(&[
            "map",
            "V=6",
            "--x",
            xs,
            "--y",
            ys,
            "--out",
            out.key(),
            "--jobs",
            "1",
        ]);
        assert_eq!(code, 0);
        let (_, two) = run(&[
            "map",
            "V=6",
            "--x",
            xs,
            "--y",
            ys,
            "--out",
            out.key(),
            "--jobs",
            "2",
        ]);
        assert_eq!(one, two, "--jobs changes nothing");
        let mut lines = one.lines();
        assert_eq!(
            lines.next().unwrap(),
            format!("w_c0,h_a0,{},status", out.key())
        );
        let cells = map(&base, Scene::SI, out, &ax, &ay, &Options::default());
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), cells.len());
        for (r, c) in rows.iter().zip(&cells) {
            let f: Vec<&str> = r.split(',').collect();
            assert_eq!(f[0].parse::<f64>().unwrap().to_bits(), c.x.to_bits());
            assert_eq!(f[1].parse::<f64>().unwrap().to_bits(), c.y.to_bits());
            assert_eq!(
                f[2].parse::<f64>().ok().map(f64::to_bits),
                c.value.map(f64::to_bits),
                "{r}"
            );
            assert_eq!(f[3], c.status.text());
        }
    }
    let (code, out) = run(&["map", "", "--x", "h_a0:0:1:3", "--y", "h_a0:0:1:3"]);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("invalid"));
    let (code, _) = run(&[
        "map",
        "",
        "--x",
        "h_a0:0.3:1:3",
        "--y",
        "Y:0.1:1:2",
        "--out",
        "nope",
    ]);
    assert_eq!(code, 2);
}

/// A page link with `map=` (the first line of the page's map CSV) is
/// enough: its axes, `map_n` and `map_out` give the same cells as the
/// flags. Flags win over it; neither is an error naming `--x`.
#[test]
fn a_link_with_map_gives_the_axes() {
    let link = "ver=1&V=8&h_a0=0.3&map=h_a0:0.1:0.9,h_p0:0.167:1.5&map_out=limit_kV&map_n=25";
    let (code, from_link) = run(&["map", link]);
    assert_eq!(code, 0);
    let flags = [
        "map",
        "ver=1&V=8&h_a0=0.3",
        "--x",
        "h_a0:0.1:0.9:25",
        "--y",
        "h_p0:0.167:1.5:25",
        "--out",
        "limit_kV",
    ];
    let (_, from_flags) = run(&flags);
    assert_eq!(from_link, from_flags);
    assert_eq!(from_link.lines().count(), 1 + 25 * 25);
    // Flags win: the link's axes and output give way to them.
    let (_, over) = run(&[
        "map",
        link,
        "--x",
        "w_c0:10:30:3",
        "--y",
        "h_p0:0.2:1:2",
        "--out",
        "theta_deg",
    ]);
    assert!(over.starts_with("w_c0,h_p0,theta_deg,status\n"), "{over}");
    assert_eq!(over.lines().count(), 1 + 3 * 2);
    // Neither: invalid, naming --x; one flag alone: naming the other.
    let (code, out) = run(&["map", "ver=1"]);
    assert_eq!(code, 2);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["status"], "invalid");
    assert_eq!(j["key"], "--x", "{out}");
    let (code, out) = run(&["map", link, "--x", "w_c0:10:30:3"]);
    assert_eq!(code, 2);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["key"], "--y", "{out}");
}
