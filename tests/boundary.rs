//! Boundaries by continuation (model::boundary) against the per-design
//! limits at grid values of the parameter (Model::limits: the fold scan
//! of the branch march for pull-in, the breakdown root on the branch),
//! and the map's boundary lines against the map's own cells.

use dea::design::boundary::{map_boundaries, trace_v, v_at, Curve, Kind};
use dea::design::map::{map, Axis, CellStatus, MapOut};
use dea::model::{BendLength, Params, Scene};
use dea::numerics::solver::Options;

fn axis(key: &str, from: f64, to: f64, n: usize) -> Axis {
    Axis::parse(&format!("{key}:{from}:{to}:{n}")).unwrap()
}

/// (V kV, θ rad) of the per-design limit `kind` of `p` in the limits scene.
fn grid_limit(p: &Params, kind: Kind) -> Option<(f64, f64)> {
    let l = p.model(Scene::LIMITS).ok()?.limits(&Options::default());
    match kind {
        Kind::PullIn => l.pull_in(),
        Kind::Breakdown => l.breakdown.and_then(|b| Some((b.v_kv?, b.theta_rad?))),
    }
}

/// The grid's limits are roots at the solver's tol = 1e-12 (relative
/// residual of dU/dθ, or of φ, the log field ratio: the relative error in
/// V); near a fold θ is a root of ψ, s quadratic in θ. Measured: V agrees
/// to ≤ 1e-11 relative (breakdown) and ~1e-15 (pull-in), θ to ≤ 2e-12
/// relative. Tolerances: 1e-10 on V, 1e-9 on θ.
const V_TOL: f64 = 1e-10;
const THETA_TOL: f64 = 1e-9;

#[test]
fn v_curves_match_the_grid_limits_at_every_grid_value() {
    let base = Params::default();
    let opts = Options::default();
    for (key, from, to) in [
        ("h_a0", 0.2, 1.0),
        ("Y", 0.05, 1.0),
        ("h_p0", 0.1, 2.0),
        ("w_c0", 5.0, 60.0),
        ("eps_r", 2.0, 6.0),
    ] {
        for kind in [Kind::PullIn, Kind::Breakdown] {
            let ax = axis(key, from, to, 9);
            let c = trace_v(&base, Scene::SI, kind, &ax, &opts).unwrap();
            // The curve spans the axis, edge to edge.
            let ps: Vec<f64> = c.points.iter().map(|p| p.at[1]).collect();
            assert!(ps.contains(&from) || ps.iter().any(|p| (p - from).abs() < 1e-12 * from));
            assert!(
                ps.iter().any(|p| (p - to).abs() < 1e-12 * to),
                "{key} {kind:?}"
            );
            // Newton: ≤ 4 iterations per accepted step on average (the
            // FD column in p makes it contract by ~1e-10, not quadratic).
            assert!(c.iterations <= 4 * (c.steps + 2), "{key} {kind:?}: {c:?}");
            let mut worst = (0.0f64, 0.0f64, 0u32);
            for i in 0..ax.n {
                let pv = ax.value(i);
                let mut p = base;
                p.set(key, pv).unwrap();
                let (vg, tg) = grid_limit(&p, kind).expect("the default design has both limits");
                let (v, t, it) = v_at(&c, &base, Scene::SI, &ax, pv).unwrap();
                let (ev, et) = ((v - vg).abs() / vg, (t - tg).abs() / tg);
                assert!(ev <= V_TOL, "{key}={pv} {kind:?}: V {v} vs grid {vg}");
                assert!(et <= THETA_TOL, "{key}={pv} {kind:?}: θ {t} vs grid {tg}");
                assert!(it <= 6, "{key}={pv}: {it} Newton iterations");
                worst = (worst.0.max(ev), worst.1.max(et), worst.2.max(it));
            }
            println!(
                "{key} {}: {} points, {} steps, {} Newton iterations; worst |ΔV|/V {:.1e}, |Δθ|/θ {:.1e}, {} its at a grid value",
                kind.key(),
                c.points.len(),
                c.steps,
                c.iterations,
                worst.0,
                worst.1,
                worst.2
            );
        }
    }
}

/// Where the segment a→b meets one of `curves` (in map-unit coordinates).
fn crosses(curves: &[Curve], a: (f64, f64), b: (f64, f64), ax: &Axis, ay: &Axis) -> bool {
    let u = |x: f64, y: f64| {
        (
            (x - ax.from) / (ax.to - ax.from),
            (y - ay.from) / (ay.to - ay.from),
        )
    };
    let (a, b) = (u(a.0, a.1), u(b.0, b.1));
    let cross = |o: (f64, f64), p: (f64, f64), q: (f64, f64)| {
        (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0)
    };
    curves.iter().any(|c| {
        c.points.windows(2).any(|w| {
            let (c0, c1) = (u(w[0].at[0], w[0].at[1]), u(w[1].at[0], w[1].at[1]));
            cross(a, b, c0) * cross(a, b, c1) <= 0.0 && cross(c0, c1, a) * cross(c0, c1, b) <= 0.0
        })
    })
}

#[test]
fn map_boundaries_are_the_limit_voltage_and_separate_the_cells() {
    let opts = Options::default();
    let ax = axis("h_a0", 0.1, 1.0, 16);
    let ay = axis("h_p0", 0.1, 2.0, 16);
    let base = Params {
        v_kv: 8.0,
        ..Default::default()
    };
    let mb = map_boundaries(&base, Scene::SI, &ax, &ay, &opts);
    println!(
        "map boundaries: {} seed lines, {} seeds, {} Newton iterations; pull-in {:?} points, breakdown {:?}",
        mb.lines,
        mb.seeds,
        mb.iterations,
        mb.pull_in.iter().map(|c| c.points.len()).collect::<Vec<_>>(),
        mb.breakdown.iter().map(|c| c.points.len()).collect::<Vec<_>>()
    );
    assert_eq!(mb.pull_in.len(), 1);
    assert_eq!(mb.breakdown.len(), 1);
    // Every traced point is a design whose limit is the map's V.
    for (curves, kind) in [
        (&mb.pull_in, Kind::PullIn),
        (&mb.breakdown, Kind::Breakdown),
    ] {
        for pt in curves.iter().flat_map(|c| &c.points) {
            assert!(pt.on_branch);
            assert_eq!(pt.v_kv, 8.0);
            let mut p = base;
            p.set("h_a0", pt.at[0]).unwrap();
            p.set("h_p0", pt.at[1]).unwrap();
            let (v, t) = grid_limit(&p, kind).unwrap();
            assert!(
                (v - 8.0).abs() / 8.0 <= V_TOL,
                "{kind:?} at {:?}: {v}",
                pt.at
            );
            assert!((t - pt.theta_rad).abs() / t <= THETA_TOL);
        }
    }
    // Between two neighbouring cells whose status (θ map: ok or past
    // pull-in) or breakdown ratio (< 1 or ≥ 1) differs, the curve passes.
    let th = map(&base, Scene::SI, MapOut::ThetaDeg, &ax, &ay, &opts);
    let fb = map(
        &base,
        Scene::SI,
        MapOut::FieldOverBreakdown,
        &ax,
        &ay,
        &opts,
    );
    let (mut flips_p, mut flips_b) = (0, 0);
    for j in 0..ay.n {
        for i in 0..ax.n {
            let k = j * ax.n + i;
            for (di, dj) in [(1, 0), (0, 1)] {
                if i + di >= ax.n || j + dj >= ay.n {
                    continue;
                }
                let l = (j + dj) * ax.n + i + di;
                let (a, b) = ((th[k].x, th[k].y), (th[l].x, th[l].y));
                if (th[k].status == CellStatus::Ok) != (th[l].status == CellStatus::Ok) {
                    flips_p += 1;
                    assert!(
                        crosses(&mb.pull_in, a, b, &ax, &ay),
                        "pull-in between {a:?} and {b:?}"
                    );
                } else if th[k].status == CellStatus::Ok {
                    assert!(
                        !crosses(&mb.pull_in, a, b, &ax, &ay),
                        "no pull-in between {a:?} and {b:?}"
                    );
                }
                let over = |c: &dea::design::map::Cell| c.value.is_some_and(|v| v >= 1.0);
                if fb[k].value.is_some() && fb[l].value.is_some() {
                    if over(&fb[k]) != over(&fb[l]) {
                        flips_b += 1;
                        assert!(
                            crosses(&mb.breakdown, a, b, &ax, &ay),
                            "breakdown between {a:?} and {b:?}"
                        );
                    } else {
                        assert!(
                            !crosses(&mb.breakdown, a, b, &ax, &ay),
                            "no breakdown between {a:?} and {b:?}"
                        );
                    }
                }
            }
        }
    }
    println!("cell pairs across pull-in: {flips_p}, across breakdown: {flips_b}");
    assert!(flips_p >= 10 && flips_b >= 10, "both curves cross the map");
}

#[test]
fn no_boundary_when_an_axis_is_the_voltage_or_has_no_limit() {
    let opts = Options::default();
    let base = Params::default();
    let mb = map_boundaries(
        &base,
        Scene::SI,
        &axis("V", 1.0, 10.0, 5),
        &axis("h_a0", 0.1, 1.0, 5),
        &opts,
    );
    assert!(mb.pull_in.is_empty() && mb.breakdown.is_empty());
    // bend_len=opp: no fold below 100 kV, so no pull-in seed anywhere.
    let mut p = base;
    p.bend_len = BendLength::Opp;
    let e = trace_v(
        &p,
        Scene::SI,
        Kind::PullIn,
        &axis("h_a0", 0.2, 1.0, 5),
        &opts,
    );
    assert!(e.is_err(), "{e:?}");
}
