//! Scenes and the limits a design must respect: breakdown, pull-in,
//! snap-through, release, hysteresis. Each hard case is its own test.

mod common;

use approx::assert_relative_eq;
use dea::analysis::stability::{fold_newton, Direction, NoneReason};
use dea::analysis::{LimitedBy, Solution, State};
use dea::model::effects::breakdown::ratio;
use dea::model::energy::{counts, reset_counts};
use dea::model::kinematics::Kinematics;
use dea::model::{BendLength, Effect, Model, Params, Scene};
use dea::numerics::solver::{Options, Stop};

fn with(p: Params, key: &str, v: f64) -> Params {
    let mut p = p;
    p.set(key, v).unwrap();
    p
}

fn limits_model(p: Params) -> Model {
    p.model(Scene::LIMITS).unwrap()
}

/// A verified minimum: dU/dθ within tolerance of zero (or, where f64 cannot
/// reach it, a − to + sign change across the state) and d²U/dθ² > 0,
/// re-evaluated here rather than taken from the solver's report.
fn assert_minimum(m: &Model, st: &State, what: &str) {
    let s = (st.v_kv * 1e3).powi(2);
    let sl = m.slope(st.theta_rad);
    assert!(sl.d2(s) > 0.0, "{what}: d²U/dθ² = {} at {st:?}", sl.d2(s));
    if st.stop == Stop::BracketCollapsed {
        let (a, b) = (st.theta_rad * (1.0 - 1e-9), st.theta_rad * (1.0 + 1e-9));
        assert!(m.slope(a).d1(s) <= 0.0 && m.slope(b).d1(s) >= 0.0, "{what}");
    } else {
        // The solver's own criterion (default tol 1e-12).
        assert!(sl.d1(s).abs() <= 1e-12 * sl.scale(s), "{what}: {sl:?}");
    }
}

#[test]
fn disabled_effects_cost_nothing_and_change_nothing() {
    let o = Options::default();
    for p in [
        Params::default(),
        Params {
            bend_len: BendLength::Opp,
            v_kv: 12.0,
            ..Params::default()
        },
        Params {
            c2: -0.01,
            v_kv: 3.0,
            ..Params::default()
        },
    ] {
        let gripper = Scene::named(dea::model::SceneKind::Gripper);
        for (base, off) in [Scene::LIMITS, gripper].into_iter().flat_map(|b| {
            b.effects()
                .collect::<Vec<_>>()
                .into_iter()
                .map(move |e| (b, e))
        }) {
            let mut toggled = base;
            toggled.set(off, false);
            let rest: Vec<Effect> = base.effects().filter(|&e| e != off).collect();
            let without = Scene::of(&rest);
            reset_counts();
            let a = p.model(toggled).unwrap();
            let (sa, la) = (a.solve(p.v_kv, &o), a.limits(&o));
            assert_eq!(counts()[off as usize], 0, "{off:?} was evaluated while off");
            let b = p.model(without).unwrap();
            assert_eq!(sa, b.solve(p.v_kv, &o), "{off:?}");
            assert_eq!(la, b.limits(&o), "{off:?}");
        }
        // The SI scene computes no breakdown search and no fold scan.
        reset_counts();
        let m = p.model(Scene::SI).unwrap();
        let l = m.limits(&o);
        let _ = m.solve(p.v_kv, &o);
        assert!(l.breakdown.is_none() && l.hysteresis.is_none());
        assert_eq!(counts()[Effect::Breakdown as usize], 0);
        assert_eq!(counts()[Effect::Stability as usize], 0);
        assert!(counts()[Effect::Strain as usize] > 0);
    }
}

/// With n = 1 the ratio is V/(h_a0 E_b): breakdown is the nominal field,
/// a closed form, reproduced exactly.
#[test]
fn breakdown_with_n_1_is_the_nominal_field_exactly() {
    for (h, eb) in [(0.5, 20.0), (0.1, 35.0), (2.0, 5.0), (0.5, 1e-6)] {
        let p = with(
            with(
                Params {
                    h_a0: h,
                    ..Params::default()
                },
                "E_b",
                eb,
            ),
            "E_b_exp",
            1.0,
        );
        let m = limits_model(p);
        let b = m.limits(&Options::default()).breakdown.unwrap();
        let exact = (h * 1e-3) * (eb * 1e6) * 1e-3;
        assert_eq!(b.v_kv.unwrap().to_bits(), exact.to_bits(), "h={h} E_b={eb}");
        // θ_b is the equilibrium at that voltage (solver tolerance).
        let st = m
            .solve(exact, &Options::default())
            .state()
            .cloned()
            .unwrap();
        assert_relative_eq!(b.theta_rad.unwrap(), st.theta_rad, max_relative = 1e-9);
    }
}

/// With n = 0 (constant E_b) breakdown is where V λ1(V) = h_a0 E_b on the
/// branch. Reference: bisection in V on the double-double equilibrium of
/// tests/common (written from the SI, independent of the model's solver).
#[test]
fn breakdown_with_n_0_matches_a_high_precision_solve() {
    let p = with(with(Params::default(), "E_b", 20.0), "E_b_exp", 0.0);
    let m = limits_model(p);
    let b = m.limits(&Options::default()).breakdown.unwrap();
    let d = p.validate().unwrap();
    let target = d.geometry.h_a0 * 20e6;
    let lam_at = |v: f64| {
        let guess = m
            .solve(v * 1e-3, &Options::default())
            .state()
            .unwrap()
            .theta_rad;
        let th = common::reference_theta(&d, v, guess * (1.0 - 1e-6), guess * (1.0 + 1e-6));
        Kinematics::at(&d.geometry, th).lambda1
    };
    let (mut lo, mut hi) = (1000.0, 10_000.0);
    assert!(lo * lam_at(lo) < target && hi * lam_at(hi) > target);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if mid * lam_at(mid) < target {
            lo = mid
        } else {
            hi = mid
        }
    }
    // The model solves φ to tol 1e-12 (relative in V) on a θ itself good
    // to ~1e-12: 1e-10 leaves two digits of margin.
    assert_relative_eq!(b.v_kv.unwrap() * 1e3, 0.5 * (lo + hi), max_relative = 1e-10);
}

#[test]
fn breakdown_below_one_volt() {
    // E_b = 1e-6 V/µm on a 0.5 mm layer: about half a millivolt, where
    // θ ~ 1e-14 rad, far below the march's first step.
    let p = with(Params::default(), "E_b", 1e-6);
    let m = limits_model(p);
    let l = m.limits(&Options::default());
    let b = l.breakdown.unwrap();
    let (v, t) = (b.v_kv.unwrap(), b.theta_rad.unwrap());
    assert!(v > 0.0 && v * 1e3 < 1.0 && t > 0.0 && t < 1e-10, "{b:?}");
    let r = ratio(
        &m.design,
        &m.design.effects.breakdown,
        Kinematics::at(&m.design.geometry, t).lambda1,
        v * 1e3,
    );
    assert_relative_eq!(r, 1.0, max_relative = 1e-10);
    assert_eq!(l.limit().unwrap().1, LimitedBy::Breakdown);
}

#[test]
fn breakdown_beyond_the_fold_leaves_pull_in_as_the_limit() {
    let p = with(Params::default(), "E_b", 1000.0);
    let l = limits_model(p).limits(&Options::default());
    let b = l.breakdown.unwrap();
    assert_eq!(b.v_kv, None);
    assert!(b.ratio_at_end < 1.0);
    let (v, by) = l.limit().unwrap();
    assert_eq!(by, LimitedBy::PullIn);
    assert_eq!(v, l.pull_in().unwrap().0);
}

#[test]
fn opp_without_a_fold_is_limited_by_breakdown_alone() {
    let p = Params {
        bend_len: BendLength::Opp,
        ..Params::default()
    };
    let l = limits_model(p).limits(&Options::default());
    assert!(l.pull_in().is_none(), "{:?}", l.end);
    let h = l.hysteresis.as_ref().unwrap();
    assert_eq!(h.snap, Err(NoneReason::NoFold));
    let (v, by) = l.limit().unwrap();
    assert_eq!(by, LimitedBy::Breakdown);
    assert_eq!(Some(v), l.breakdown.unwrap().v_kv);
}

/// The default design up to 21 kV and back: pull-in at the upper fold,
/// snap to the far branch, release at the lower fold, return to the first
/// branch. Each state is a verified minimum; the sweep follows the jumps.
#[test]
fn hysteresis_loop_of_the_default_design() {
    let m = limits_model(Params::default());
    let o = Options::default();
    let h = m.hysteresis(&o).unwrap();
    let (vp, tp) = h.pull_in.unwrap();
    let snap = h.snap.clone().unwrap();
    let (vr, tr) = h.release.unwrap();
    let ret = h.ret.clone().unwrap();
    assert!(vr < vp && vp < 21.0, "release {vr} pull-in {vp}");
    assert!(
        snap.theta_rad > tr && tr > tp && ret.theta_rad < tp,
        "{tp} {tr} {snap:?} {ret:?}"
    );
    assert_eq!(snap.v_kv, vp);
    assert_minimum(&m, &snap, "snap");
    assert_minimum(&m, &ret, "return");
    // Just below pull-in and just above release, the first and the snapped
    // branch hold states that are minima too.
    let below_pull_in = m
        .hysteresis_sweep(vp * (1.0 - 1e-6), vp * (1.0 - 1e-6), 1, &o)
        .unwrap();
    let st = below_pull_in[0].2.as_ref().unwrap();
    assert!(st.theta_rad < tp);
    assert_minimum(&m, st, "below pull-in");
    // Up to 21 kV and down to just above release: still on the far branch.
    let down = m.hysteresis_sweep(vr * (1.0 + 1e-6), 21.0, 50, &o).unwrap();
    let st = down.last().unwrap().2.as_ref().unwrap();
    assert!(st.theta_rad > tr, "{st:?}");
    assert_minimum(&m, st, "above release");
    // The swept loop: up rows past pull-in sit on the snapped branch, down
    // rows above release stay there, below it they are back on the first.
    let rows = m.hysteresis_sweep(0.0, 21.0, 211, &o).unwrap();
    assert_eq!(rows.len(), 422);
    for (v, dir, st) in &rows {
        let st = st.as_ref().unwrap_or_else(|| panic!("{v} {dir:?}"));
        assert_minimum(&m, st, "swept");
        let far = st.theta_rad > tp;
        match dir {
            Direction::Up => assert_eq!(far, *v > vp, "up at {v}"),
            Direction::Down => assert_eq!(far, *v >= vr, "down at {v}"),
        }
    }
}

#[test]
fn non_convex_yeoh_never_returns() {
    let p = Params {
        c2: -0.01,
        ..Params::default()
    };
    let h = limits_model(p).hysteresis(&Options::default()).unwrap();
    assert!(h.pull_in.is_some());
    assert_eq!(h.release, Err(NoneReason::NeverReturns));
    assert_eq!(h.ret, Err(NoneReason::NeverReturns));
}

/// Every fold, found by the 1-D search on V²(θ), agrees with Newton on the
/// 2×2 system dU/dθ = 0, d²U/dθ² = 0 in (θ, V²) to 1e-10 relative.
#[test]
fn folds_agree_with_the_two_by_two_newton() {
    let o = Options::default();
    let mut n = 0;
    for p in [
        Params::default(),
        Params {
            c2: -0.01,
            ..Params::default()
        },
        Params {
            h_a0: 0.1,
            ..Params::default()
        },
        Params {
            c3: 1e-5,
            ..Params::default()
        },
        Params {
            l_opp: 200.0,
            w_m0: 0.0,
            ..Params::default()
        },
        Params {
            c3: 2.429e-5,
            ..Params::default()
        },
    ] {
        let m = limits_model(p);
        for f in m.folds(&o).unwrap().folds {
            let (t, s, _) = fold_newton(&m, f.theta_rad, f.s).unwrap();
            assert_relative_eq!(t, f.theta_rad, max_relative = 1e-10);
            assert_relative_eq!(s, f.s, max_relative = 1e-10);
            n += 1;
        }
    }
    assert!(n >= 8, "only {n} folds checked");
}

/// Near the cusp (C3 = 2.429e-5 MPa) the fold pair is 2 rad wide at
/// θ ≈ 72 rad, where the march steps by 25 %: the careful march still finds
/// both folds, and the branch ends at the first.
#[test]
fn a_fold_pair_closer_than_one_march_step() {
    let p = Params {
        c3: 2.429e-5,
        ..Params::default()
    };
    let m = limits_model(p);
    let o = Options::default();
    let f = m.folds(&o).unwrap().folds;
    assert_eq!(f.len(), 2, "{f:?}");
    let (a, b) = (f[0], f[1]);
    assert!(a.upper && !b.upper);
    assert!(
        b.theta_rad - a.theta_rad < 0.25 * a.theta_rad,
        "{a:?} {b:?}"
    );
    let end = m.branch_end(&o);
    assert_relative_eq!(end.theta_rad(), a.theta_rad, max_relative = 1e-12);
    // The snap lands just past the pair; release is at the lower fold.
    let h = m.hysteresis(&o).unwrap();
    let snap = h.snap.unwrap();
    assert!(snap.theta_rad > b.theta_rad);
    assert_minimum(&m, &snap, "snap");
    assert_eq!(h.release.unwrap().1, b.theta_rad);
}

#[test]
fn field_ratio_is_reported_per_state() {
    let p = Params::default();
    let m = limits_model(p);
    let Solution::Ok(st) = m.solve(5.0, &Options::default()) else {
        panic!()
    };
    let c = st.check(Effect::Breakdown).unwrap();
    assert_eq!(c.key, "field_over_breakdown");
    // E/E_b(λ1) = V λ1^(1−n)/(h_a0 E_b), n = 0.63, E_b = 20 V/µm.
    let expect = 5e3 * st.lambda1.powf(1.0 - 0.63) / (0.5e-3 * 20e6);
    assert_relative_eq!(c.value, expect, max_relative = 1e-15);
    // Not in the SI scene.
    let si = p.model(Scene::SI).unwrap().solve(5.0, &Options::default());
    assert!(si.state().unwrap().check(Effect::Breakdown).is_none());
}

#[test]
fn bad_limit_settings_are_named() {
    for (k, v) in [
        ("E_b", 0.0),
        ("E_b", -1.0),
        ("E_b", f64::NAN),
        ("E_b_exp", 9.0),
    ] {
        let mut p = Params::default();
        let e = p.set(k, v).unwrap_err();
        assert_eq!(e.key, k);
        assert_eq!(p, Params::default(), "nothing else changed");
    }
}

/// Outside the SI scene the march always looks for fold pairs inside a
/// step, so the branch end that sweeps use and the fold a cold solve finds
/// are the same fold. (A neo-Hookean gripper under 2 mN has a first fold
/// at 20.274 kV that a plain march from θ = 0 with a coarse first step
/// stepped over, reporting 20.374 kV.)
#[test]
fn branch_end_and_cold_solves_agree_on_the_fold() {
    let mut p = Params::default();
    p.set_choice("model", "neo_hookean").unwrap();
    p.set("F_tip", 2.0).unwrap();
    let m = p
        .model(Scene::named(dea::model::SceneKind::Gripper))
        .unwrap();
    let o = Options::default();
    let end = m.branch_end(&o);
    let v = end.v_kv();
    assert!(
        matches!(m.solve(v * (1.0 - 1e-6), &o), Solution::Ok(_)),
        "{end:?}"
    );
    match m.solve(v * (1.0 + 1e-6), &o) {
        Solution::NoEquilibrium { end: e, .. } => {
            assert_relative_eq!(e.v_kv(), v, max_relative = 1e-12);
        }
        other => panic!("past {v} kV: {other:?}"),
    }
    // The fold structure (the same scene with stability) agrees too.
    let mut with_stability = Scene::named(dea::model::SceneKind::Gripper);
    with_stability.set(Effect::Stability, true);
    let f = p.model(with_stability).unwrap().folds(&o).unwrap().folds[0];
    assert_relative_eq!(f.v_kv(), v, max_relative = 1e-9);
}
