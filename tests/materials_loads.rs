//! Hyperelastic models, material presets, the tip load (blocked force,
//! work curve, θ < 0) and weight with buoyancy.

use approx::assert_relative_eq;
use dea::analysis::{BranchEnd, Solution, State};
use dea::model::effects::hyperelastic::gent;
use dea::model::effects::weight::line_weight;
use dea::model::kinematics::Kinematics;
use dea::model::materials::MATERIALS;
use dea::model::params::EPS0;
use dea::model::{Effect, Model, Params, Scene};
use dea::numerics::solver::Options;

fn set(mut p: Params, kv: &[(&str, f64)]) -> Params {
    for &(k, v) in kv {
        p.set(k, v).unwrap();
    }
    p
}

fn with_model(p: Params, model: &str) -> Params {
    let mut p = p;
    p.set_choice("model", model).unwrap();
    p
}

fn ok(m: &Model, v: f64) -> State {
    match m.solve(v, &Options::default()) {
        Solution::Ok(s) => s,
        other => panic!("no equilibrium at {v} kV: {other:?}"),
    }
}

const SI_AND_LOAD: &[Effect] = &[
    Effect::Strain,
    Effect::Electric,
    Effect::Bending,
    Effect::TipLoad,
];

/// λ2 = 1 makes I2 = I1, so Mooney–Rivlin is neo-Hookean with
/// μ = 2(C10 + C01), and neo-Hookean is Yeoh with C1 = μ/2, C2 = C3 = 0:
/// the same energy to rounding (a few ulps), hence the same θ.
#[test]
fn neo_hookean_yeoh_and_mooney_rivlin_coincide() {
    let mu = 0.05;
    let yeoh = set(
        Params::default(),
        &[("c1", mu / 2.0), ("c2", 0.0), ("c3", 0.0)],
    );
    let nh = set(with_model(Params::default(), "neo_hookean"), &[("mu", mu)]);
    let mr = set(
        with_model(Params::default(), "mooney_rivlin"),
        &[("c10", 0.016), ("c01", 0.009)],
    );
    let [y, n, r] = [yeoh, nh, mr].map(|p| p.model(Scene::SI).unwrap());
    for theta in [-1.0, 1e-6, 0.3, 2.0, 40.0] {
        let (a, b, c) = (y.evaluate(theta), n.evaluate(theta), r.evaluate(theta));
        let term = |e: &dea::model::energy::Evaluation<f64>| e.term(Effect::Strain, 0.0).unwrap();
        // Rounding of a two-term sum (MR) against one product: 4 ulps.
        assert_relative_eq!(term(&a), term(&b), max_relative = 4.0 * f64::EPSILON);
        assert_relative_eq!(term(&b), term(&c), max_relative = 4.0 * f64::EPSILON);
    }
    let (ty, tn, tr) = (
        ok(&y, 8.0).theta_rad,
        ok(&n, 8.0).theta_rad,
        ok(&r, 8.0).theta_rad,
    );
    // θ is solved to 1e-12 of the force scale from energies equal to 4 ulps.
    assert_relative_eq!(ty, tn, max_relative = 1e-11);
    assert_relative_eq!(tn, tr, max_relative = 1e-11);
}

/// Gent → neo-Hookean as J_m → ∞: W_G − W_NH = μ J²/(4 J_m) + O(J_m⁻²),
/// so the θ difference falls like 1/J_m.
#[test]
fn gent_tends_to_neo_hookean() {
    let nh = set(
        with_model(Params::default(), "neo_hookean"),
        &[("mu", 0.03)],
    )
    .model(Scene::SI)
    .unwrap();
    let t_nh = ok(&nh, 6.0).theta_rad;
    let mut last = f64::INFINITY;
    for jm in [1e2, 1e4, 1e6] {
        let g = set(
            with_model(Params::default(), "gent"),
            &[("mu", 0.03), ("Jm", jm)],
        )
        .model(Scene::SI)
        .unwrap();
        let d = (ok(&g, 6.0).theta_rad - t_nh).abs() / t_nh;
        assert!(d < last / 50.0 || d < 1e-12, "J_m = {jm}: {d} after {last}");
        last = d;
    }
    assert!(last < 1e-6, "{last}");
}

/// Gent locks at I1 − 3 = J_m: no state, no evaluation past it, and a
/// branch still rising there ends with the reason `locking`.
#[test]
fn gent_never_passes_its_locking_stretch() {
    for jm in [0.01, 1.0, 30.0] {
        let p = set(
            with_model(Params::default(), "gent"),
            &[("mu", 0.03), ("Jm", jm)],
        );
        let m = p.model(Scene::LIMITS).unwrap();
        let o = Options::default();
        let end = m.branch_end(&o);
        assert!(
            matches!(end, BranchEnd::Locking { .. }),
            "J_m = {jm}: {end:?}"
        );
        let (lam_hi, _) = gent::locking_stretches(jm);
        assert!(
            Kinematics::at(&m.design.geometry, end.theta_rad()).lambda1 <= lam_hi * (1.0 + 1e-12)
        );
        let sw = m.sweep(0.0, end.v_kv() * 1.2, 60, &o);
        for (v, st) in &sw.points {
            if let Some(st) = st {
                let j = Kinematics::at(&m.design.geometry, st.theta_rad).i1_minus_3;
                assert!(j < jm, "J_m = {jm}, V = {v}: I1 − 3 = {j}");
                assert!(st.u_total_j.is_finite() && st.stiffness > 0.0);
            } else {
                assert!(*v >= end.v_kv());
            }
        }
        let l = m.limits(&o);
        assert!(l.hysteresis.is_some() && l.breakdown.is_some());
    }
}

/// F_b = 2 ε0 ε_r w_c0 V² (h_p0 + h_c0 + h_a0/2)/(h_a0 l_opp), the closed
/// form of the tip-load file, against the model's own derivatives.
#[test]
fn blocked_force_matches_its_closed_form() {
    for (v, h_a0, w_c0, l_opp, eps_r) in [
        (5.0, 0.5, 20.0, 60.0, 3.21),
        (1.0, 0.1, 5.0, 20.0, 4.7),
        (15.0, 2.0, 50.0, 200.0, 2.8),
    ] {
        let p = set(
            Params::default(),
            &[
                ("h_a0", h_a0),
                ("w_c0", w_c0),
                ("l_opp", l_opp),
                ("eps_r", eps_r),
            ],
        );
        let m = p.model(Scene::of(SI_AND_LOAD)).unwrap();
        let g = &m.design.geometry;
        let vv = v * 1e3;
        let exact = 2.0 * EPS0 * eps_r * g.w_c0 * vv * vv * (g.h_p0 + g.h_c0 + 0.5 * g.h_a0)
            / (g.h_a0 * g.l_opp);
        // Dual-number derivatives of the same expressions: a few ulps.
        assert_relative_eq!(
            m.blocked_force(v).unwrap(),
            exact * 1e3,
            max_relative = 1e-13
        );
        // At that force, θ = 0 is the equilibrium.
        let loaded = set(p, &[("F_tip", exact * 1e3)])
            .model(Scene::of(SI_AND_LOAD))
            .unwrap();
        let st = ok(&loaded, v);
        assert!(st.theta_rad.abs() < 1e-9, "{}", st.theta_rad);
    }
    assert_eq!(
        Params::default()
            .model(Scene::SI)
            .unwrap()
            .blocked_force(5.0),
        None
    );
}

/// A small load at V = 0 bends the actuator backwards by θ ≈ −F y′(0)/K0
/// (K0 = d²U/dθ² at 0); the relative error of that linear law is O(F).
/// As V rises θ crosses 0 exactly where the blocked force equals F.
#[test]
fn small_loads_follow_the_linear_stiffness_and_cross_zero_at_the_blocked_voltage() {
    let p = Params::default();
    let k0 = p.model(Scene::SI).unwrap().slope(0.0).d2(0.0);
    let l = 0.06;
    let mut last = f64::INFINITY;
    for f_mn in [1e-2, 1e-3, 1e-4] {
        let m = set(p, &[("F_tip", f_mn)])
            .model(Scene::of(SI_AND_LOAD))
            .unwrap();
        let st = ok(&m, 0.0);
        assert!(st.theta_rad < 0.0 && st.lambda1 < 1.0);
        let lin = -(f_mn * 1e-3) * (0.5 * l) / k0;
        let err = (st.theta_rad - lin).abs() / lin.abs();
        assert!(err < last / 5.0, "F = {f_mn}: {err} after {last}");
        last = err;
    }
    // Crossing: F = 2 mN is held at θ = 0 by V* = √(F h_a0 l / (2 ε0 ε_r w (h_B0 + h_a0/2))).
    let f = 2e-3;
    let m = set(p, &[("F_tip", 2.0)])
        .model(Scene::of(SI_AND_LOAD))
        .unwrap();
    let v_star = (f * 0.5e-3 * l / (2.0 * EPS0 * 3.21 * 0.02 * 1.25e-3)).sqrt() * 1e-3;
    assert!(ok(&m, v_star * 0.999).theta_rad < 0.0);
    assert!(ok(&m, v_star * 1.001).theta_rad > 0.0);
    assert!(ok(&m, v_star).theta_rad.abs() < 1e-9);
    // The work curve runs from the blocked force at θ = 0 to 0 at the free angle.
    let free = p.model(Scene::SI).unwrap();
    let th = ok(&free, 5.0).theta_rad;
    let curve = m.force_curve(5.0, th, 50);
    assert_relative_eq!(
        curve[0].0,
        m.blocked_force(5.0).unwrap(),
        max_relative = 1e-12
    );
    assert!(
        curve.last().unwrap().0.abs() < 1e-9 * curve[0].0,
        "{:?}",
        curve.last()
    );
    assert!(
        curve.windows(2).all(|w| w[1].0 < w[0].0),
        "F falls as θ rises"
    );
}

#[test]
fn a_load_far_above_the_blocked_force_stays_bent_backwards() {
    let m = set(Params::default(), &[("F_tip", 5000.0)])
        .model(Scene::named(dea::model::SceneKind::Gripper))
        .unwrap();
    assert!(m.blocked_force(100.0).unwrap() < 5000.0);
    for v in [0.0, 20.0, 100.0] {
        let st = ok(&m, v);
        assert!(
            st.theta_rad < 0.0 && st.theta_rad > -std::f64::consts::PI,
            "{v}: {st:?}"
        );
        assert!(st.u_total_j.is_finite());
    }
}

#[test]
fn soft_and_locking_materials_stay_finite() {
    let cases = [
        set(with_model(Params::default(), "neo_hookean"), &[("mu", 0.0)]),
        set(
            with_model(Params::default(), "gent"),
            &[("mu", 0.03), ("Jm", 0.01)],
        ),
    ];
    for p in cases {
        let m = p.model(Scene::LIMITS).unwrap();
        let o = Options::default();
        for v in [0.0, 1.0, 5.0, 20.0] {
            match m.solve(v, &o) {
                Solution::Ok(st) => assert!(st.theta_rad.is_finite() && st.stiffness > 0.0),
                Solution::NoEquilibrium { end, .. } => assert!(end.v_kv().is_finite()),
            }
        }
        let l = m.limits(&o);
        assert!(l.end.v_kv().is_finite());
    }
}

/// Elastomer and film as dense as the medium (and the chamber's water in
/// water): no net weight, exactly, so θ is bit for bit the scene without it.
#[test]
fn neutral_buoyancy_weighs_exactly_nothing() {
    let p = set(Params::default(), &[("rho_e", 997.0), ("rho_opp", 997.0)]);
    let with = p
        .model(Scene::of(&[
            Effect::Strain,
            Effect::Electric,
            Effect::Bending,
            Effect::Weight,
        ]))
        .unwrap();
    assert_eq!(line_weight(&with.design, &with.design.effects.weight), 0.0);
    let without = p.model(Scene::SI).unwrap();
    let (a, b) = (ok(&with, 5.0), ok(&without, 5.0));
    assert_eq!(a.theta_rad.to_bits(), b.theta_rad.to_bits());
    assert_eq!(a.energy(Effect::Weight), Some(0.0));
}

/// Underwater the actuator is nearly buoyant (VHB 4 % lighter than water);
/// in air its weight is 30× larger and bends it far backwards.
#[test]
fn weight_matters_in_air_much_more_than_underwater() {
    let scene = Scene::of(&[
        Effect::Strain,
        Effect::Electric,
        Effect::Bending,
        Effect::Weight,
    ]);
    let water = Params::default().model(scene).unwrap();
    let mut air = Params::default();
    air.set_choice("medium", "air").unwrap();
    let air = air.model(scene).unwrap();
    let (qw, qa) = (
        line_weight(&water.design, &water.design.effects.weight),
        line_weight(&air.design, &air.design.effects.weight),
    );
    assert!(
        qw < 0.0 && qa > 0.0 && qa.abs() > 20.0 * qw.abs(),
        "{qw} {qa}"
    );
    let free = ok(&Params::default().model(Scene::SI).unwrap(), 5.0).theta_rad;
    let (tw, ta) = (ok(&water, 5.0).theta_rad, ok(&air, 5.0).theta_rad);
    assert!(
        (tw - free).abs() < (ta - free).abs() / 5.0,
        "{free} {tw} {ta}"
    );
    assert!(ta < 0.0, "in air it droops: {ta}");
}

#[test]
fn presets_apply_and_say_when_modified() {
    for (i, mat) in MATERIALS.iter().enumerate() {
        let p = Params::default().with_material(i);
        assert_eq!(p.material().key, mat.key);
        assert_eq!(p.effects.strain.model, mat.model);
        assert_eq!(
            p.choice("model"),
            Some(dea::model::effects::Options::key(mat.model))
        );
        let m = p
            .model(Scene::named(dea::model::SceneKind::Materials))
            .unwrap();
        let l = m.limits(&Options::default());
        assert!(l.limit().is_some(), "{}: a limit", mat.key);
        assert!(!mat.modified(&p));
        let q = set(p, &[("eps_r", 9.0)]);
        assert!(mat.modified(&q));
    }
}

/// Underwater, Table 2's laminate is lighter than water (VHB 0.96 g/cm³,
/// OPP 0.905), so buoyancy lifts it: it bends with no voltage. The page's
/// weight panel (`ui::loads`) says "by about 9°". Against the linear
/// estimate θ₀ ≈ −U_weight′(0)/U″ = −q l²/(6 U″), with U_weight′(0) =
/// q l²/6 from (θ − sin θ)/θ² = θ/6 + O(θ³), and U″ the stiffness at the
/// solution: at θ₀ ≈ 0.16 rad the neglected terms are the series' θ₀²/20
/// (0.12 %) and the change of U″ over [0, θ₀] (the Yeoh and section terms
/// are near-quadratic there: 0.23 % in all when this was written), hence
/// 1 %.
#[test]
fn buoyancy_lifts_table2_about_nine_degrees_at_zero_volts() {
    let scene = Scene::of(&[
        Effect::Strain,
        Effect::Electric,
        Effect::Bending,
        Effect::Weight,
    ]);
    let m = Params::default().model(scene).unwrap();
    let st = ok(&m, 0.0);
    let q = line_weight(&m.design, &m.design.effects.weight);
    let l = m.design.geometry.l_opp;
    let estimate = -q * l * l / (6.0 * st.stiffness);
    assert!(q < 0.0, "net upward: {q}");
    assert_relative_eq!(st.theta_rad, estimate, max_relative = 0.01);
    let deg = st.theta_rad.to_degrees();
    assert!((8.5..9.5).contains(&deg), "about 9°: {deg}");
}
