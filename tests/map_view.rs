//! The design map around a design (issue 20, item 6): the range a map
//! opens with contains the design, a point off the map is detected and
//! named in words, a clicked value is rounded to the map's resolution,
//! the optimiser stays within the map's ranges, and after "Use the
//! optimum" V is within the new design's limit.

use dea::analysis::Solution;
use dea::design::map::{off_map_note, place, range_around, round_sig, Axis, Side};
use dea::design::optimize::{voltage_within_limit, OptimizeOptions, Optimizer};
use dea::model::effects::Effect;
use dea::model::params::{spec, SPECS};
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;
use dea::share::is_map_key;

/// The design: Table 2 with h_a0 = 0.05 mm, V = 1 kV.
fn thin() -> Params {
    let mut p = Params::default();
    p.set("h_a0", 0.05).unwrap();
    p.set("V", 1.0).unwrap();
    p
}

fn axis(key: &str, p: &Params, n: usize) -> Axis {
    let sp = spec(key).unwrap();
    Axis::over(sp, range_around(sp, sp.value(p)), n)
}

#[test]
fn the_range_a_map_opens_with_contains_the_design() {
    // As before for Table 2's values (÷3…×3 on the slider's step).
    let sp = spec("h_a0").unwrap();
    assert_eq!(range_around(sp, 0.5), (0.167, 1.5));
    assert_eq!(range_around(sp, 0.3), (0.1, 0.9));
    // The 0.05 mm: around it, not around the default 0.5.
    assert_eq!(range_around(sp, 0.05), (0.017, 0.15));
    // Every map key, at values across its valid range (its ends, tiny
    // and large ones): both ends valid, from < to, the value inside.
    for sp in SPECS.iter().filter(|s| is_map_key(s)) {
        let lo = if sp.min_exclusive {
            sp.min + sp.step * 1e-3
        } else {
            sp.min
        };
        let mut vals = vec![lo, sp.max, sp.slider_min.max(lo), sp.slider_max.min(sp.max)];
        for f in [1e-3, 0.013, 0.05, 0.3, 0.77, 2.0, 31.0] {
            vals.push((sp.default_value() * f).clamp(lo, sp.max));
        }
        for v in vals.into_iter().filter(|v| *v > 0.0) {
            let (a, b) = range_around(sp, v);
            assert!(
                sp.check(a).is_ok() && sp.check(b).is_ok(),
                "{} at {v}: {a}…{b}",
                sp.key
            );
            assert!(a < b && a <= v && v <= b, "{} at {v}: {a}…{b}", sp.key);
        }
    }
}

#[test]
fn a_point_off_the_map_is_detected_and_said_in_words() {
    // The default map (h_a0 0.167…1.5 mm, 100 cells) and the issue's
    // design at 0.05 mm: off, to the left.
    let p = Params::default();
    let (ax, ay) = (axis("h_a0", &p, 100), axis("h_p0", &p, 100));
    let here = place(&ax, &ay, (0.05, 0.5));
    assert_eq!((here.x, here.y), (Side::Below, Side::On));
    assert!(!here.on_map());
    assert_eq!(
        off_map_note(&ax, &ay, (0.05, 0.5), "This design").unwrap(),
        "This design is off the map: h_a0 = 0.05 mm is below the map's 0.167–1.5 mm \
         (the arrow at the edge points to it)."
    );
    // Both axes off: both named.
    let both = off_map_note(&ax, &ay, (2.0, 0.001), "The optimum").unwrap();
    assert!(
        both.contains("h_a0 = 2 mm is above") && both.contains("h_p0 = 0.001 mm is below"),
        "{both}"
    );
    // On the map: every grid value, and the plotted half cell beyond the
    // ends (cells are drawn centred on their values); just past it, off.
    for i in 0..ax.n {
        assert!(place(&ax, &ay, (ax.value(i), ay.value(i))).on_map());
    }
    let h = 0.5 * ax.spacing();
    assert_eq!(ax.side(ax.from - 0.999 * h), Side::On);
    assert_eq!(ax.side(ax.from - 1.001 * h), Side::Below);
    assert_eq!(ax.side(ax.to + 1.001 * h), Side::Above);
    assert_eq!(off_map_note(&ax, &ay, (0.5, 0.5), "This design"), None);
    // Opened around the design, the map has it on.
    let q = thin();
    let (bx, by) = (axis("h_a0", &q, 100), axis("h_p0", &q, 100));
    assert!(place(&bx, &by, (0.05, 0.5)).on_map());
}

#[test]
fn a_clicked_value_is_rounded_to_the_maps_resolution() {
    // Grids of 25 to 200 cells over the default ranges: each cell's value
    // rounds to a few significant figures (≤ 4 here, against the 16 of
    // the raw grid value), stays within a tenth of a cell of it (a power
    // of ten ≤ spacing/5, so |error| ≤ spacing/10), and so in its cell.
    let p = Params::default();
    for n in [25, 50, 100, 200] {
        for key in ["h_a0", "h_p0", "w_c0", "l_opp"] {
            let a = axis(key, &p, n);
            let d = a.spacing();
            for i in 0..n {
                let v = a.value(i);
                let r = a.round(v);
                assert!(
                    (r - v).abs() <= 0.1 * d + 1e-15,
                    "{key} n={n} i={i}: {v} → {r}"
                );
                let digits = format!("{r:e}")
                    .split('e')
                    .next()
                    .unwrap()
                    .replace(['.', '-'], "")
                    .len();
                assert!(digits <= 4, "{key} n={n}: {v} → {r} ({digits} digits)");
                assert!(spec(key).unwrap().check(r).is_ok());
            }
        }
    }
    // The page's 100 × 100 default map: 30 % across is 0.567 mm, not
    // 0.5670707070707071.
    let a = axis("h_a0", &p, 100);
    assert_eq!(a.value(30), 0.167 + (1.5 - 0.167) * (30.0 / 99.0));
    assert_eq!(a.round(a.value(30)), 0.571);
    assert_eq!(round_sig(0.16666666, 3), 0.167);
}

#[test]
fn the_optimiser_stays_within_the_maps_ranges_and_v_within_the_new_limit() {
    // The issue: over the valid box the optimum of the thin design has
    // h_p0 at its lower bound, 0.001 mm, far off a map of 0.167…1.5 mm.
    let q = thin();
    let opts = Options::default();
    let oo = OptimizeOptions::default();
    let keys = ["h_a0", "h_p0"];
    let free = Optimizer::new(&q, Scene::SI, &keys, None, &opts, &oo)
        .unwrap()
        .run()
        .unwrap();
    let (ax, ay) = (axis("h_a0", &q, 100), axis("h_p0", &q, 100));
    assert!(
        !place(&ax, &ay, (free.values[0], free.values[1])).on_map(),
        "unconstrained, the optimum leaves the map: {:?}",
        free.values
    );
    // Within the map's ranges: the whole path, and the optimum, on it.
    let o = Optimizer::new(&q, Scene::SI, &keys, None, &opts, &oo)
        .unwrap()
        .within(&[(ax.from, ax.to), (ay.from, ay.to)])
        .unwrap()
        .run()
        .unwrap();
    for (v, _) in &o.path {
        assert!(
            ax.from <= v[0] && v[0] <= ax.to && ay.from <= v[1] && v[1] <= ay.to,
            "{v:?}"
        );
    }
    assert!(o.objective.theta_rad >= o.start.theta_rad);
    assert!(free.objective.theta_rad >= o.objective.theta_rad - 1e-12);
    // Applied at the page's V = 1 kV (each optimum, the free one too,
    // whose limit is lower): V must come down to the optimum's limit (its
    // breakdown or pull-in, from the model) when it is above it.
    for opt in [&o, &free] {
        let mut applied = opt.params;
        applied.set("V", q.v_kv).unwrap();
        let limit = applied
            .model(Scene::LIMITS)
            .unwrap()
            .limits(&opts)
            .limit()
            .expect("a limit")
            .0;
        assert_eq!(
            limit, opt.objective.limit_kv,
            "the optimum's limit is the model's"
        );
        let step = spec("V").unwrap().step;
        let (v, lowered) = voltage_within_limit(applied.v_kv, limit, step);
        assert_eq!(lowered, applied.v_kv >= limit);
        if lowered {
            // One slider step below the limit at most (the step is the V
            // slider's; 1e-12 kV: the decimal rounding of a step multiple).
            assert!(
                v < limit && v >= limit - step - 1e-12,
                "V {v} vs limit {limit}"
            );
        } else {
            assert_eq!(v, applied.v_kv, "V within the limit is kept");
        }
        applied.set("V", v).unwrap();
        // There the design holds: an equilibrium, E below E_b.
        let mut sc = Scene::SI;
        sc.set(Effect::Breakdown, true);
        match applied.model(sc).unwrap().solve(v, &opts) {
            Solution::Ok(s) => assert!(s.check(Effect::Breakdown).unwrap().value <= 1.0),
            other => panic!("no state at {v} kV: {other:?}"),
        }
    }
}

#[test]
fn v_is_kept_when_within_the_limit_and_put_one_step_below_otherwise() {
    assert_eq!(voltage_within_limit(5.0, 9.775, 0.01), (5.0, false));
    assert_eq!(voltage_within_limit(10.0, 9.775, 0.01), (9.77, true));
    // Exactly on a step: one step below (no state at a fold itself).
    assert_eq!(voltage_within_limit(10.0, 9.77, 0.01), (9.76, true));
    assert_eq!(voltage_within_limit(9.77, 9.77, 0.01), (9.76, true));
    // No limit: V as it is.
    assert_eq!(
        voltage_within_limit(10.0, f64::INFINITY, 0.01),
        (10.0, false)
    );
}
