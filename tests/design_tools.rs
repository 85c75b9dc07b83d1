//! Inverse design and sensitivities (issue: design tools).

use dea::analysis::Solution;
use dea::design::inverse::{Refusal, Target};
use dea::design::sensitivity::theta_of;
use dea::model::kinematics::tip;
use dea::model::{Model, Params, Scene, SceneKind};
use dea::numerics::solver::Options;

fn theta(m: &Model, v: f64) -> f64 {
    match m.solve(
        v,
        &Options {
            tol: 1e-14,
            ..Options::default()
        },
    ) {
        Solution::Ok(st) => st.theta_rad,
        other => panic!("{other:?}"),
    }
}

/// The voltage from V²(θ) = −F′/P′ gives back the target θ when solved
/// forward, to the solver's tolerance (the forward solve at 1e-14 is good
/// to ~1e-15; 1e-12 leaves room for the fold's conditioning).
#[test]
fn inverse_voltage_reproduces_theta_and_refuses_past_the_fold() {
    let o = Options::default();
    for p in [
        Params::default(),
        Params {
            bend_len: dea::model::BendLength::Opp,
            ..Params::default()
        },
    ] {
        let m = p.model(Scene::SI).unwrap();
        for deg in [0.5, 10.0, 41.0, 90.0, 360.0, 1500.0] {
            let r = m.inverse(Target::ThetaDeg(deg), &o);
            assert_eq!(r.refusal, None, "{deg}°");
            let v = r.v_kv.unwrap();
            let back = theta(&m, v).to_degrees();
            assert!(
                (back - deg).abs() <= 1e-12 * deg,
                "{deg}° → {v} kV → {back}°"
            );
        }
    }
    let m = Params::default().model(Scene::SI).unwrap();
    let end = m.branch_end(&o).theta_rad().to_degrees();
    assert_eq!(
        m.inverse(Target::ThetaDeg(end * 1.001), &o).refusal,
        Some(Refusal::PullIn)
    );
    assert_eq!(
        m.inverse(Target::ThetaDeg(-1.0), &o).refusal,
        Some(Refusal::BelowRest)
    );
    assert_eq!(m.inverse(Target::ThetaDeg(0.0), &o).v_kv, Some(0.0));
    // With breakdown in the scene, a target past it is refused by name.
    let lim = Params::default().model(Scene::LIMITS).unwrap();
    let r = lim.inverse(Target::ThetaDeg(200.0), &o);
    assert_eq!(r.refusal, Some(Refusal::Breakdown));
    assert!(r.v_kv.unwrap() > lim.limits(&o).breakdown.unwrap().v_kv.unwrap());
}

#[test]
fn inverse_for_a_tip_displacement_and_a_blocked_force() {
    let o = Options::default();
    let m = Params::default().model(Scene::SI).unwrap();
    for mm in [1.0, 20.0, 60.0] {
        let r = m.inverse(Target::TipMm(mm), &o);
        let v = r.v_kv.unwrap_or_else(|| panic!("{mm} mm: {r:?}"));
        let d = tip(&m.design.geometry, theta(&m, v)).2 * 1e3;
        // The θ root is solved to 1e-12 of the target.
        assert!((d - mm).abs() <= 1e-9 * mm, "{mm} mm → {d}");
    }
    assert_eq!(
        m.inverse(Target::TipMm(1e4), &o).refusal,
        Some(Refusal::OutOfReach)
    );
    assert_eq!(
        m.inverse(Target::BlockedForceMn(1.0), &o).refusal,
        Some(Refusal::NoTipLoad)
    );
    // Gripper: the voltage whose blocked force is 2 mN holds θ = 0 under 2 mN.
    let mut p = Params::default();
    p.set("F_tip", 2.0).unwrap();
    let g = p.model(Scene::named(SceneKind::Gripper)).unwrap();
    let v = g.inverse(Target::BlockedForceMn(2.0), &o).v_kv.unwrap();
    assert!((g.blocked_force(v).unwrap() - 2.0).abs() < 1e-12);
    assert!(theta(&g, v).abs() < 1e-9);
}

/// ∂θ/∂p by the implicit function theorem against central differences of
/// θ itself (re-solved at tol 1e-14, relative step 1e-5: truncation
/// ~1e-10): agreement to 1e-6, beyond the difference's rounding (which
/// dominates for parameters that barely move θ, e.g. c3 at small J).
#[test]
fn sensitivities_equal_central_differences() {
    let o = Options {
        tol: 1e-14,
        ..Options::default()
    };
    for (p, scene) in [
        (Params::default(), Scene::SI),
        (
            Params {
                v_kv: 15.0,
                ..Params::default()
            },
            Scene::SI,
        ),
        (
            Params {
                c2: -0.01,
                v_kv: 2.0,
                ..Params::default()
            },
            Scene::SI,
        ),
        (
            {
                let mut p = Params::default();
                p.set("F_tip", 0.5).unwrap();
                p
            },
            Scene::named(SceneKind::Gripper),
        ),
    ] {
        let m = p.model(scene).unwrap();
        let th = theta(&m, p.v_kv);
        let sens = m.sensitivities(&p, p.v_kv, th);
        // How well the forward solves pin θ: the residual test at tol 1e-14
        // leaves δθ ≈ tol·scale/U″ (plus a few ulps).
        let st = match m.solve(p.v_kv, &o) {
            Solution::Ok(st) => st,
            other => panic!("{other:?}"),
        };
        let dtheta = 1e-14 * st.residual_scale / st.stiffness + 4.0 * f64::EPSILON * th.abs();
        assert!(sens.len() >= 12);
        for s in sens {
            let sp = dea::model::params::spec(s.key).unwrap();
            let h = 1e-5 * s.value.abs().max(1e-3);
            let (mut a, mut b) = (p, p);
            sp.put(&mut a, s.value + h);
            sp.put(&mut b, s.value - h);
            let (ta, tb) = (theta_of(&m, &a, a.v_kv, &o), theta_of(&m, &b, b.v_kv, &o));
            // Every case is well inside its branch: a ±1e-5 step that
            // loses the equilibrium is a failure, not a skip.
            let (Some(ta), Some(tb)) = (ta, tb) else {
                panic!("{}: no equilibrium at ±h", s.key);
            };
            let fd = (ta - tb) / (2.0 * h);
            // 1e-6 relative, plus the central difference's own noise: two
            // solves each good to δθ, divided by 2h.
            let bound = 1e-6 * fd.abs().max(s.dtheta_dp.abs()) + 2.0 * dtheta / (2.0 * h);
            assert!(
                (fd - s.dtheta_dp).abs() <= bound,
                "{}: IFT {} vs FD {fd}",
                s.key,
                s.dtheta_dp
            );
        }
    }
    // θ ∝ V² at low voltage, so ∂ln θ/∂ln V → 2; θ ∝ l_opp (same stretch
    // law in the arc), so ∂ln θ/∂ln l_opp = 1 for the SI terms.
    let p = Params {
        v_kv: 0.01,
        ..Params::default()
    };
    let m = p.model(Scene::SI).unwrap();
    let s = m.sensitivities(&p, 0.01, theta(&m, 0.01));
    let get = |k: &str| s.iter().find(|x| x.key == k).unwrap().relative;
    assert!((get("V") - 2.0).abs() < 1e-6, "{}", get("V"));
    assert!((get("l_opp") - 1.0).abs() < 1e-6, "{}", get("l_opp"));
}

/// First-order σ_θ against Monte Carlo at small uncertainties (1 % on
/// every parameter in use): 4000 samples, so the sampled σ has a relative
/// standard error 1/√(2·4000) ≈ 1.1 %; 4 of those plus 1 % for the
/// curvature of θ(p) over ±1 % bounds the difference.
#[test]
fn linear_band_matches_monte_carlo() {
    let o = Options::default();
    let p = Params::default();
    let m = p.model(Scene::SI).unwrap();
    let th = theta(&m, 5.0);
    let sens = m.sensitivities(&p, 5.0, th);
    let rel = 0.01;
    let sigma_lin = Model::theta_sigma(&sens, |_| rel);
    // xorshift64* and Box–Muller: deterministic, no extra crate.
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        ((state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut normal = move || {
        let (u1, u2) = (uniform(), uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    let n = 4000;
    let mut xs = Vec::with_capacity(n);
    for _ in 0..n {
        let mut q = p;
        for s in &sens {
            let sp = dea::model::params::spec(s.key).unwrap();
            sp.put(&mut q, s.value * (1.0 + rel * normal()));
        }
        if let Some(t) = theta_of(&m, &q, q.v_kv, &o) {
            xs.push(t);
        }
    }
    assert_eq!(xs.len(), n);
    let mean = xs.iter().sum::<f64>() / n as f64;
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let d = (sd - sigma_lin).abs() / sigma_lin;
    assert!(
        d <= 4.0 / (2.0 * n as f64).sqrt() + 0.01,
        "MC σ {sd} vs linear {sigma_lin}: {d}"
    );
}
