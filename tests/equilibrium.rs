//! The equilibrium branch against independent checks, and the hard cases.

mod common;

use approx::assert_relative_eq;
use common::{model, reference_theta};
use dea::analysis::{BranchEnd, Solution, State};
use dea::model::{BendLength, Effect, Params, Scene};
use dea::numerics::solver::{Method, Options};

fn solve(p: Params) -> Solution {
    model(p).solve(p.v_kv, &Options::default())
}

fn ok(p: Params) -> State {
    match solve(p) {
        Solution::Ok(s) => s,
        other => panic!("expected an equilibrium for {p:?}, got {other:?}"),
    }
}

/// Local minima of U on a uniform grid over [0, theta_hi].
fn grid_minima(p: Params, theta_hi: f64, n: usize) -> Vec<f64> {
    let m = model(p);
    let s = (p.v_kv * 1e3).powi(2);
    let u: Vec<f64> = (0..=n)
        .map(|i| m.evaluate(theta_hi * i as f64 / n as f64).total(s))
        .collect();
    (1..n)
        .filter(|&i| u[i] < u[i - 1] && u[i] <= u[i + 1])
        .map(|i| theta_hi * i as f64 / n as f64)
        .collect()
}

/// The solver's θ is the first local minimum of U from θ = 0 on a fine grid
/// (tolerance: one grid step).
#[test]
fn matches_brute_force_grid() {
    for bend_len in [BendLength::Deformed, BendLength::Opp] {
        for &v in &[1.0, 5.0, 10.0, 15.0, 19.0] {
            let p = Params {
                v_kv: v,
                bend_len,
                ..Params::default()
            };
            let st = ok(p);
            let hi = 3.0 * st.theta_rad;
            let n = 200_000;
            let minima = grid_minima(p, hi, n);
            assert!(!minima.is_empty());
            assert!(
                (minima[0] - st.theta_rad).abs() <= hi / n as f64,
                "V={v}: grid {} vs {}",
                minima[0],
                st.theta_rad
            );
        }
    }
}

/// A global minimiser would be wrong: at 19 kV (below the 20.05 kV fold)
/// the default design also has a far deeper minimum at λ1 ≈ 4 that the
/// actuator, coming from θ = 0, never reaches. Past the fold only that one
/// is left, and the solver must still say "no equilibrium".
#[test]
fn ignores_the_unreachable_deeper_minimum() {
    let p = Params {
        v_kv: 19.0,
        ..Params::default()
    };
    let m = model(p);
    let s = (p.v_kv * 1e3).powi(2);
    let st = ok(p);
    let minima = grid_minima(p, 400.0, 400_000);
    assert_eq!(minima.len(), 2, "{minima:?}");
    let far = minima[1];
    assert!(m.evaluate(far).total(s) < st.u_total_j);
    assert!((minima[0] - st.theta_rad).abs() < 1e-3);

    let past = Params {
        v_kv: 21.0,
        ..Params::default()
    };
    assert_eq!(grid_minima(past, 400.0, 400_000).len(), 1);
    match solve(past) {
        Solution::NoEquilibrium {
            end: BranchEnd::Fold { v_kv, theta_rad },
            ..
        } => {
            assert!(v_kv > 20.0 && v_kv < 20.1, "{v_kv}");
            assert!(theta_rad > 50.0 && theta_rad < 60.0);
        }
        other => panic!("{other:?}"),
    }
}

/// At the fold dU/dθ = d²U/dθ² = 0 (relative to their scales), and just
/// below it the branch still exists.
#[test]
fn fold_is_a_fold() {
    let m = model(Params::default());
    let end = m.branch_end(&Options::default());
    let BranchEnd::Fold { theta_rad, v_kv } = end else {
        panic!("{end:?}")
    };
    let s = (v_kv * 1e3).powi(2);
    let sl = m.slope(theta_rad);
    assert!(sl.d1(s).abs() <= 1e-10 * sl.scale(s), "{}", sl.d1(s));
    let curv_scale = sl.fixed_d2.abs() + s * sl.per_v2_d2.abs();
    assert!(
        sl.d2(s).abs() <= 1e-8 * curv_scale,
        "{} / {curv_scale}",
        sl.d2(s)
    );
    let below = ok(Params {
        v_kv: v_kv * (1.0 - 1e-6),
        ..Params::default()
    });
    assert!(below.theta_rad < theta_rad && below.theta_rad > 0.99 * theta_rad);
    assert!(below.stiffness > 0.0);
    assert_eq!(
        end.describe(),
        "the branch ends at 20.05 kV (θ = 3100.3°): pull-in"
    );
}

/// θ at default tolerance against a double-double (≈32 digits) root of an
/// independently written dU/dθ: within 1e-10 relative (the requirement),
/// over voltages up to just below the fold (where the root is least
/// well conditioned) and active layers from 1 µm to 5 mm.
#[test]
fn accurate_against_double_double_reference() {
    let mut worst: f64 = 0.0;
    for bend_len in [BendLength::Deformed, BendLength::Opp] {
        for &h in &[0.001, 0.5, 5.0] {
            // Voltages as fractions of this design's branch end, so every
            // case has an equilibrium (from 1e-4 of it to 0.1 % below it,
            // where the root is least well conditioned).
            let end = model(Params {
                bend_len,
                h_a0: h,
                ..Params::default()
            })
            .branch_end(&Options::default())
            .v_kv()
            .min(20.0);
            for &f in &[1e-4, 0.005, 0.05, 0.15, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999] {
                let v = f * end;
                let p = Params {
                    v_kv: v,
                    bend_len,
                    h_a0: h,
                    ..Params::default()
                };
                // Every case must solve: one that does not is a failure,
                // not a skip (V ≤ 20 kV is below every fold here).
                let st = match solve(p) {
                    Solution::Ok(st) => st,
                    other => panic!("V={v} h_a0={h} {bend_len:?}: {other:?}"),
                };
                let d = p.validate().unwrap();
                let r = reference_theta(
                    &d,
                    p.v_kv * 1e3,
                    st.theta_rad * (1.0 - 1e-6),
                    st.theta_rad * (1.0 + 1e-6),
                );
                let rel = (st.theta_rad - r).abs() / r;
                worst = worst.max(rel);
                assert!(rel <= 1e-10, "V={v} h_a0={h} {bend_len:?}: {rel:e}");
            }
        }
    }
    eprintln!("worst relative θ error against double-double: {worst:e}");
}

#[test]
fn v_zero_is_exactly_flat() {
    let st = ok(Params {
        v_kv: 0.0,
        ..Params::default()
    });
    assert_eq!(st.theta_rad, 0.0);
    assert_eq!(st.lambda1, 1.0);
    assert_eq!(st.u_total_j, 0.0);
    assert_eq!(st.radius_m, None);
    assert_eq!((st.tip_displacement_m, st.iterations), (0.0, 0));
    assert!(st.stiffness > 0.0);
}

/// θ ∝ V² with no noise floor down to 1 V. The small-V limit by hand:
/// F''(0) = 8 vol C1 κ² + Y I_U/l_opp, −P'(0) = C0 κ, θ_lin = V² C0 κ/F''(0)
/// with κ = (h_B0 + h_a0/2)/l0, C0 = ε0 εr l0 w_c0/h_a0.
///
/// θ/θ_lin − 1 = c θ + O(θ²), and the test checks that c comes out the same
/// at 1 V (θ ≈ 3e-8 rad) as at 100 V. The O(θ²) term moves c by ~θ ≈ 3e-5
/// relative at 100 V; a relative noise floor η in θ would move c at 1 V by
/// η/(c θ) — so agreement to 2e-5 proves η < 3e-14.
#[test]
fn small_voltage_scaling_has_no_noise_floor() {
    for bend_len in [BendLength::Deformed, BendLength::Opp] {
        let d = Params {
            bend_len,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let g = d.geometry;
        let kappa = (g.h_b0() + 0.5 * g.h_a0) / g.l0();
        let c0 = 8.85e-12 * d.eps_r * g.l0() * g.w_c0 / g.h_a0;
        let f2 = 8.0 * g.l0() * g.w_c0 * g.h_a0 * d.yeoh[0] * kappa * kappa
            + d.y * d.section.inertia_u / g.l_opp;
        let coeff = |v_volts: f64| {
            let st = ok(Params {
                v_kv: v_volts * 1e-3,
                bend_len,
                ..Params::default()
            });
            assert!(st.lambda1 > 1.0 && st.energy(Effect::Strain).unwrap() > 0.0);
            let lin = v_volts * v_volts * c0 * kappa / f2;
            (st.theta_rad / lin - 1.0) / st.theta_rad
        };
        let c_ref = coeff(100.0);
        assert!(c_ref > 0.0);
        for &v_volts in &[1.0, 2.0, 5.0, 10.0, 30.0] {
            let c = coeff(v_volts);
            assert!(
                (c - c_ref).abs() <= 2e-5 * c_ref,
                "{v_volts} V: c = {c} vs {c_ref}"
            );
        }
    }
}

/// All combinations of 1 µm … 5 mm for the three thicknesses, at a low and
/// a high voltage: a stable state or a reported branch end, never NaN.
#[test]
fn thickness_extremes() {
    let hs = [0.001, 0.01, 0.1, 1.0, 5.0];
    for &hp in &hs {
        for &hc in &hs {
            for &ha in &hs {
                for &v in &[0.05, 5.0, 60.0] {
                    let p = Params {
                        v_kv: v,
                        h_p0: hp,
                        h_c0: hc,
                        h_a0: ha,
                        ..Params::default()
                    };
                    match solve(p) {
                        Solution::Ok(st) => {
                            assert!(st.theta_rad.is_finite() && st.theta_rad > 0.0);
                            assert!(st.residual.abs() <= 1e-12 * st.residual_scale, "{p:?}");
                            assert!(st.stiffness > 0.0);
                            let d = p.validate().unwrap();
                            let r = reference_theta(
                                &d,
                                p.v_kv * 1e3,
                                st.theta_rad * (1.0 - 1e-6),
                                st.theta_rad * (1.0 + 1e-6),
                            );
                            assert!((st.theta_rad - r).abs() <= 1e-10 * r, "{p:?}");
                        }
                        Solution::NoEquilibrium { end, .. } => {
                            assert!(end.v_kv() <= v && end.v_kv().is_finite(), "{p:?}: {end:?}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn no_bending_stiffness_and_no_margin() {
    let y0 = ok(Params {
        y: 0.0,
        ..Params::default()
    });
    assert_eq!(y0.energy(Effect::Bending), Some(0.0));
    assert!(y0.theta_deg > ok(Params::default()).theta_deg);
    let wm0 = ok(Params {
        w_m0: 0.0,
        ..Params::default()
    });
    assert!(wm0.theta_deg > ok(Params::default()).theta_deg);
    // Both: pure Yeoh restoring force, still matching the brute-force grid.
    let p = Params {
        y: 0.0,
        w_m0: 0.0,
        v_kv: 3.0,
        ..Params::default()
    };
    let st = ok(p);
    let minima = grid_minima(p, 2.0 * st.theta_rad, 100_000);
    assert!((minima[0] - st.theta_rad).abs() <= 2.0 * st.theta_rad / 100_000.0);
}

/// C2 = −0.01 MPa with C1 = 0.014 MPa: W'(J) = C1 + 2C2 J + 3C3 J² turns
/// negative near J ≈ 0.7, so the Yeoh energy is non-convex and the branch
/// folds early. Every point on it is stable and the fold is reported.
#[test]
fn non_convex_yeoh() {
    let base = Params {
        c2: -0.01,
        ..Params::default()
    };
    let m = model(base);
    let end = m.branch_end(&Options::default());
    let BranchEnd::Fold { v_kv, .. } = end else {
        panic!("{end:?}")
    };
    assert!(v_kv < 20.0);
    let sw = m.sweep(0.0, 1.2 * v_kv, 300, &Options::default());
    let mut last = -1.0;
    for (v, p) in &sw.points {
        match p {
            Some(st) => {
                assert!(*v < v_kv);
                assert!(st.theta_rad > last && st.stiffness > 0.0);
                last = st.theta_rad;
            }
            None => assert!(*v >= v_kv),
        }
    }
    let st = ok(Params {
        v_kv: 0.9 * v_kv,
        ..base
    });
    let minima = grid_minima(
        Params {
            v_kv: 0.9 * v_kv,
            ..base
        },
        2.0 * st.theta_rad,
        200_000,
    );
    assert!((minima[0] - st.theta_rad).abs() <= 2.0 * st.theta_rad / 200_000.0);
}

#[test]
fn past_the_fold_and_sweeps() {
    let m = model(Params::default());
    let sw = m.sweep(0.0, 25.0, 1001, &Options::default());
    let v_pull = sw.end.v_kv();
    assert_relative_eq!(v_pull, 20.0509, max_relative = 1e-5);
    for w in sw.points.windows(2) {
        if let (Some(a), Some(b)) = (&w[0].1, &w[1].1) {
            assert!(b.theta_rad > a.theta_rad);
        }
    }
    assert!(sw.points.iter().all(|(v, p)| p.is_some() == (*v < v_pull)));
    // Continuation agrees with cold solves, point by point.
    for (v, p) in sw.points.iter().step_by(97) {
        let cold = solve(Params {
            v_kv: *v,
            ..Params::default()
        });
        match (p, cold) {
            (Some(a), Solution::Ok(b)) => {
                assert_relative_eq!(a.theta_rad, b.theta_rad, max_relative = 1e-11)
            }
            (None, Solution::NoEquilibrium { .. }) => {}
            (a, b) => panic!("V={v}: sweep {a:?} vs cold {b:?}"),
        }
    }
    // A descending sweep gives the same branch.
    let down = m.sweep(20.0, 0.0, 201, &Options::default());
    let up = m.sweep(0.0, 20.0, 201, &Options::default());
    for (a, b) in down.points.iter().rev().zip(&up.points) {
        assert_relative_eq!(
            a.1.as_ref().unwrap().theta_rad,
            b.1.as_ref().unwrap().theta_rad,
            max_relative = 1e-11
        );
    }
    // A warm point costs a few evaluations (pinned: a regression fails here).
    assert!(up.evaluations <= 4 * 201, "{}", up.evaluations);
}

#[test]
fn no_stiffness_means_no_equilibrium() {
    let zero = Params {
        c1: 0.0,
        c2: 0.0,
        c3: 0.0,
        y: 0.0,
        ..Params::default()
    };
    for v in [0.0, 0.001, 5.0] {
        match solve(Params { v_kv: v, ..zero }) {
            Solution::NoEquilibrium {
                end: BranchEnd::Unrestrained,
                ..
            } => {}
            other => panic!("V={v}: {other:?}"),
        }
    }
    let sw = model(zero).sweep(0.0, 5.0, 11, &Options::default());
    assert!(sw.points.iter().all(|(_, p)| p.is_none()));
}

/// Angles past a full turn are reported, flagged, never clipped.
#[test]
fn coils_are_flagged_not_clipped() {
    let st = ok(Params {
        v_kv: 15.0,
        ..Params::default()
    });
    assert!(st.theta_deg > 360.0 && st.coiled);
    assert!(!ok(Params::default()).coiled);
}

/// Scenes: only enabled effects are evaluated and reported.
#[test]
fn scenes_compose_effects() {
    let p = Params::default();
    let no_bend = p
        .model(Scene::of(&[Effect::Strain, Effect::Electric]))
        .unwrap()
        .solve(p.v_kv, &Options::default());
    let st = no_bend.state().unwrap();
    assert_eq!(st.energy(Effect::Bending), None);
    assert_relative_eq!(
        st.u_total_j,
        st.energy(Effect::Strain).unwrap() + st.energy(Effect::Electric).unwrap(),
        max_relative = 1e-14
    );
    // Same as Y = 0 with bending on.
    assert_relative_eq!(
        st.theta_rad,
        ok(Params { y: 0.0, ..p }).theta_rad,
        max_relative = 1e-12
    );
    // Without the electric effect nothing moves.
    let still = p
        .model(Scene::of(&[Effect::Strain, Effect::Bending]))
        .unwrap()
        .solve(p.v_kv, &Options::default());
    assert_eq!(still.state().unwrap().theta_rad, 0.0);
}

/// The solver's options trade accuracy for work.
#[test]
fn tolerance_and_method_cost() {
    let m = model(Params {
        v_kv: 12.0,
        ..Params::default()
    });
    let run = |tol, method| {
        let st = m
            .solve(
                12.0,
                &Options {
                    tol,
                    method,
                    ..Options::default()
                },
            )
            .state()
            .cloned()
            .unwrap();
        assert!(st.residual.abs() <= tol * st.residual_scale);
        st
    };
    let exact = run(1e-14, Method::Newton);
    let loose = run(1e-3, Method::Newton);
    let bis = run(1e-12, Method::Bisection);
    assert!(loose.evaluations < exact.evaluations);
    assert!(
        bis.iterations > 3 * exact.iterations,
        "{} vs {}",
        bis.iterations,
        exact.iterations
    );
    assert_relative_eq!(bis.theta_rad, exact.theta_rad, max_relative = 1e-10);
    // Residual tolerance 1e-3 still gives θ to ~1e-3 relative.
    assert_relative_eq!(loose.theta_rad, exact.theta_rad, max_relative = 1e-2);
}
