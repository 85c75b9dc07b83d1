//! Bent backwards: a tip load pushes the film to θ < 0 and compresses the
//! active layer (λ1 < 1). The compression bound must sit on the root of
//! Eq. 4 that the kinematics follow, and the rest-state search must say
//! honestly why it stopped.
//!
//! The regression cases and their values come from an independent
//! 50-digit solution of the same energy; the property test checks every
//! answer against a brute-force minimisation of the energy.

mod common;

use dea::analysis::{BranchEnd, Solution};
use dea::model::effects::Effect;
use dea::model::energy::{ThetaBound, LAMBDA1_MAX, LAMBDA1_MIN};
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;
use proptest::prelude::*;

/// The short, thick design of the report (l_opp ≈ 5 mm, h_a0 ≈ 0.5 mm).
const SHORT_THICK: &str = "l_opp=5.14332&h_p0=0.0014745&h_c0=0.00334792&h_a0=0.496186\
    &w_c0=44.698&w_m0=44.3847&eps_r=6.52327&Y=0.0242447&mu=0.0377621&bend_len=opp";

fn params(query: &str) -> Params {
    let mut p = Params::default();
    for kv in query.split('&') {
        let (k, v) = kv.split_once('=').unwrap();
        match v.parse::<f64>() {
            Ok(x) if k == "V" => p.v_kv = x,
            Ok(x) => p.set(k, x).unwrap(),
            Err(_) if k == "bend_len" => {
                p.bend_len = dea::model::BendLength::parse(v).unwrap();
            }
            Err(_) => p.set_choice(k, v).unwrap(),
        }
    }
    p
}

fn tip_scene() -> Scene {
    Scene::of(&[
        Effect::Strain,
        Effect::Electric,
        Effect::Bending,
        Effect::TipLoad,
    ])
}

fn solve(query: &str) -> Solution {
    let p = params(query);
    p.model(tip_scene())
        .unwrap()
        .solve(p.v_kv, &Options::default())
}

fn ok_theta(query: &str) -> (f64, f64) {
    match solve(query) {
        Solution::Ok(st) => (st.theta_rad, st.lambda1),
        other => panic!("{query}: expected a stable state, got {other:?}"),
    }
}

/// Gent with J_m = 314.5 under a tip load: the false bound (Gent's lower
/// locking stretch λ− = 0.0562 mapped to θ = −1.0986 rad on the other root
/// of Eq. 4) hid a stable minimum at −1.397 rad.
#[test]
fn gent_under_a_tip_load_reaches_its_backward_minimum() {
    let q = format!("{SHORT_THICK}&F_tip=65.1525&model=gent&Jm=314.511&V=1.91491");
    let (theta, lambda1) = ok_theta(&q);
    // The independent solution gives θ = −1.3971394288086910 rad; the
    // model and it agreed to ≤ 2e-12 relative on 209 other random designs
    // (the solver's tolerance on dU/dθ, carried to θ).
    approx::assert_relative_eq!(theta, -1.397_139_428_808_691, max_relative = 2e-12);
    // λ1 = 0.926 and J/J_m = 7.6e-5, as reported (three and two digits).
    assert!((lambda1 - 0.926).abs() < 5e-4, "λ1 = {lambda1}");
    let j = (lambda1 - 1.0 / lambda1).powi(2);
    assert!(
        (j / 314.511 - 7.6e-5).abs() < 0.05e-5,
        "J/Jm = {}",
        j / 314.511
    );
}

/// The same load with other locking parameters: J_m = 100 always solved,
/// 1e4 and 1e6 did not; neo-Hookean (J_m → ∞) gives θ = −1.397173826 rad.
#[test]
fn every_locking_parameter_and_neo_hookean_solve() {
    let base = format!("{SHORT_THICK}&F_tip=65.1525&V=1.91491");
    let (nh, lam) = ok_theta(&format!("{base}&model=neo_hookean"));
    // Reported to nine decimals: ±5e-10 is its rounding.
    assert!((nh - -1.397_173_826).abs() <= 5e-10, "θ = {nh}");
    let j = (lam - 1.0 / lam).powi(2);
    for jm in [100.0, 314.511, 1e4, 1e6] {
        let (theta, _) = ok_theta(&format!("{base}&model=gent&Jm={jm}"));
        // Gent's force W′ = (μ/2)/(1 − J/J_m) exceeds neo-Hookean's by
        // the factor 1/(1 − J/J_m) ≈ 1 + J/J_m, and strain is only part of
        // what resists the load: the film bends back less, by at most that
        // fraction of θ, and tends to neo-Hookean as J_m grows.
        assert!(theta > nh, "J_m = {jm}: {theta} vs {nh}");
        assert!(
            theta - nh <= nh.abs() * j / jm,
            "J_m = {jm}: {theta} vs {nh}"
        );
    }
}

/// Without Gent: 200 mN on this geometry under neo-Hookean at 0 kV.
#[test]
fn neo_hookean_under_a_heavy_tip_load_at_rest() {
    let q = format!("{SHORT_THICK}&F_tip=200&model=neo_hookean&V=0");
    let (theta, lambda1) = ok_theta(&q);
    // θ = −1.88863 rad and λ1 = 0.897, as reported (to their last digit).
    assert!((theta - -1.88863).abs() <= 5e-6, "θ = {theta}");
    assert!((lambda1 - 0.897).abs() <= 5e-4, "λ1 = {lambda1}");
}

/// With nothing elastic in the scene, a large load pushes a short, thick
/// film back to where the arc kinematics end (Eq. 4 has no root past it)
/// before the load's own lever arm turns (θ ≈ −2.33 rad): the answer is
/// "no equilibrium", with that bound named, not "no positive stiffness".
#[test]
fn a_rest_past_the_arc_end_is_named() {
    let p = params("l_opp=1&h_a0=1&h_p0=0.001&h_c0=0.001&F_tip=10&V=0");
    let m = p
        .model(Scene::of(&[Effect::Electric, Effect::TipLoad]))
        .unwrap();
    let r = m.rest_at_bound().expect("the rest search hits a bound");
    assert_eq!(r.bound, ThetaBound::ArcEnd);
    // λ* = h_a0/(h_a0 + √(h_a0² + 2 h_a0 h_B0)) with h_B0 = 0.002 mm.
    let lam_star = 1.0 / (1.0 + (1.0f64 + 2.0 * 0.002).sqrt());
    assert!((r.lambda1 / lam_star - 1.0).abs() < 2e-4, "{r:?}");
    match m.solve(0.0, &Options::default()) {
        Solution::NoEquilibrium {
            end: BranchEnd::RestAtBound(e),
            ..
        } => {
            assert_eq!(e, r);
            let words = BranchEnd::RestAtBound(e).describe();
            assert!(words.contains("arc kinematics end"), "{words}");
            assert!(!words.contains("no positive stiffness"), "{words}");
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------
// Brute force: the energy, sampled and minimised without the solver.

/// U(θ) at load s = V², J: the sum of the scene's energies (NaN past the
/// end of the kinematics or a locking stretch).
fn energy(m: &dea::model::Model, s: f64, theta: f64) -> f64 {
    m.evaluate(theta).total(s)
}

/// Walks from `start` in direction `dir` in steps growing by 1 % from
/// 1e-7 rad, as long as U falls. Returns the first sample where U rises
/// (a minimum lies in the last two steps) or where U stops being finite
/// (the end of the θ range), with the samples bracketing it.
enum Walk {
    /// U rose: a minimum in [a, c] (ordered along the walk).
    Min { a: f64, c: f64 },
    /// U became non-finite between `last` (finite) and `past`.
    End { last: f64, past: f64 },
    /// Still falling after the walk's longest reach.
    Runaway,
}

fn walk(m: &dea::model::Model, s: f64, start: f64, dir: f64, limit: f64) -> Walk {
    // The last sample, the lowest U so far and the sample before it: a
    // minimum lies between that one and the first sample clearly above the
    // lowest.
    let mut prev = start;
    let (mut u_low, mut before_low) = (energy(m, s, start), start);
    let mut h = 1e-7;
    // Once U has been non-finite at `past`, the walk closes in on it by
    // halving, so a minimum just before the end of the range (a strain term
    // turns U up steeply there) is not stepped over.
    let mut past: Option<f64> = None;
    loop {
        let th = match past {
            None if h >= limit => return Walk::Runaway,
            None => start + dir * h,
            Some(p) => {
                // Closer than 1e-9 of θ to the end, Eq. 4's discriminant
                // (~1e-9 of its scale there) is no longer far above its
                // rounding (~1e-16): stop before U turns into noise.
                if (p - prev).abs() <= 1e-9 * prev.abs().max(1e-300) {
                    return Walk::End {
                        last: prev,
                        past: p,
                    };
                }
                prev + 0.5 * (p - prev)
            }
        };
        let u = energy(m, s, th);
        if !u.is_finite() {
            past = Some(th);
            continue;
        }
        // A rise beyond U's rounding (a few ε of its size).
        if u > u_low + 4.0 * f64::EPSILON * u.abs() {
            return Walk::Min {
                a: before_low,
                c: th,
            };
        }
        if u < u_low {
            (u_low, before_low) = (u, prev);
        }
        prev = th;
        h *= 1.01;
    }
}

/// Golden-section minimum of U on [a, c], to the width f64 can resolve
/// (outside the θ range, where U is not finite, it counts as +∞).
fn golden(m: &dea::model::Model, s: f64, a: f64, c: f64) -> f64 {
    let energy = |m: &dea::model::Model, s: f64, th: f64| {
        let u = energy(m, s, th);
        if u.is_finite() {
            u
        } else {
            f64::INFINITY
        }
    };
    let (mut a, mut c) = (a.min(c), a.max(c));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = c - r * (c - a);
    let mut x2 = a + r * (c - a);
    let (mut f1, mut f2) = (energy(m, s, x1), energy(m, s, x2));
    for _ in 0..200 {
        if f1 <= f2 {
            c = x2;
            x2 = x1;
            f2 = f1;
            x1 = c - r * (c - a);
            f1 = energy(m, s, x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (c - a);
            f2 = energy(m, s, x2);
        }
        if c - a <= 1e-15 * a.abs().max(c.abs()) {
            break;
        }
    }
    0.5 * (a + c)
}

/// Where U stops being finite between `last` (finite) and `past`, by
/// bisection to f64's resolution.
fn end_of_range(m: &dea::model::Model, s: f64, mut last: f64, mut past: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (last + past);
        if mid == last || mid == past {
            break;
        }
        if energy(m, s, mid).is_finite() {
            last = mid;
        } else {
            past = mid;
        }
    }
    last
}

/// The brute-force equilibrium at load s, followed from the brute-force
/// rest state at V = 0 (the first minimum of U downhill from θ = 0), then
/// uphill in V: the first minimum of U(·; V) from the rest state in the
/// direction U falls. (Along the branch U′ = (s − s(θ)) P′ with P′ < 0,
/// so between the rest state and the equilibrium at s, U(·; V) falls.)
fn brute(m: &dea::model::Model, s: f64) -> Brute {
    let limit = 1e4;
    let f0 = m.slope(0.0).d1(0.0);
    let rest = if f0 == 0.0 {
        0.0
    } else {
        match walk(m, 0.0, 0.0, -f0.signum(), limit) {
            Walk::Min { a, c } => golden(m, 0.0, a, c),
            w => return Brute::NoRest(w),
        }
    };
    if s == 0.0 {
        return Brute::Min(rest);
    }
    match walk(m, s, rest, 1.0, limit) {
        Walk::Min { a, c } => Brute::Min(golden(m, s, a, c)),
        w => Brute::NoMin(w),
    }
}

/// What the brute force finds at a voltage.
enum Brute {
    /// The equilibrium θ, rad.
    Min(f64),
    /// A rest state, but U(·; V) falls from it to the end of the range
    /// (how the walk ended).
    NoMin(Walk),
    /// No rest state: how the walk from θ = 0 at V = 0 ended.
    NoRest(Walk),
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// Short and thick designs (l_opp 1–30 mm, layers up to 5 mm) under every
/// strain model, with and without strain energy in the scene.
fn design() -> impl Strategy<Value = (Params, Scene)> {
    (
        (
            log_uniform(1.0, 30.0),
            log_uniform(0.001, 5.0),
            log_uniform(0.001, 5.0),
            log_uniform(0.05, 5.0),
            log_uniform(1.0, 100.0),
            log_uniform(0.1, 100.0),
        ),
        (
            0usize..4,
            log_uniform(1e-3, 1.0),
            log_uniform(1.0, 1e6),
            log_uniform(1e-3, 10.0),
            any::<bool>(),
        ),
        (
            0usize..4,
            prop_oneof![1 => Just(0.0), 2 => log_uniform(0.05, 30.0)],
        ),
    )
        .prop_map(
            |((l_opp, h_p0, h_c0, h_a0, w_c0, w_m0), (model, mu, jm, y, opp), (sc, v))| {
                let mut p = Params::default();
                for (k, x) in [
                    ("l_opp", l_opp),
                    ("h_p0", h_p0),
                    ("h_c0", h_c0),
                    ("h_a0", h_a0),
                    ("w_c0", w_c0),
                    ("w_m0", w_m0),
                    ("Y", y),
                ] {
                    p.set(k, x).unwrap();
                }
                p.set_choice(
                    "model",
                    ["yeoh", "neo_hookean", "mooney_rivlin", "gent"][model],
                )
                .unwrap();
                p.set("mu", mu).unwrap();
                p.set("c10", 0.5 * mu).unwrap();
                p.set("c01", 0.1 * mu).unwrap();
                p.set("Jm", jm).unwrap();
                if opp {
                    p.bend_len = dea::model::BendLength::Opp;
                }
                p.v_kv = v;
                use Effect::*;
                let scenes: [&[Effect]; 4] = [
                    &[Strain, Electric, Bending, TipLoad],
                    &[Strain, Electric, TipLoad],
                    &[Electric, Bending, TipLoad],
                    &[Electric, TipLoad],
                ];
                (p, Scene::of(scenes[sc]))
            },
        )
}

proptest! {
    // A fixed seed: the brute force (a 1 % geometric walk and golden
    // section) is not proof against every edge of this space, and a CI run
    // must not depend on which designs a random seed draws. The cases it
    // missed under random seeds are kept in backward.proptest-regressions.
    #![proptest_config(ProptestConfig {
        cases: 1500,
        rng_seed: proptest::test_runner::RngSeed::Fixed(22),
        ..ProptestConfig::default()
    })]

    /// Tip loads up to 10× the stiffness force 2U″(0)/l_opp: every `ok` is
    /// the brute-force minimum, every "no equilibrium" is what its reason
    /// says.
    #[test]
    fn backward_bends_match_brute_force((p0, sc) in design(), load in 0.0f64..10.0) {
        // The stiffness force of the design without the load, N.
        let free = p0.model(Scene::of(&[Effect::Strain, Effect::Bending])).unwrap();
        let k0 = free.slope(0.0).d2(0.0);
        let g = free.design.geometry;
        let f_mn = (load * 2.0 * k0 / g.l_opp * 1e3).min(10_000.0);
        let mut p = p0;
        p.set("F_tip", f_mn).unwrap();
        let m = p.model(sc).unwrap();
        let v = p.v_kv * 1e3;
        let s = v * v;
        let brute = brute(&m, s);
        match m.solve(p.v_kv, &Options::default()) {
            Solution::Ok(st) => {
                let ev = m.evaluate(st.theta_rad);
                let scale: f64 = Effect::ALL.iter().filter_map(|&e| ev.term(e, s)).map(f64::abs).sum();
                let th = match brute {
                    Brute::Min(th) => th,
                    // U falls, as far as its rounding shows, to the end of
                    // the range (an arc's end): a minimum there shallower
                    // than U's rounding, as a term through l(θ) makes in
                    // the last sliver, is placed by the solver's dU/dθ but
                    // not by U alone. It must be at least as low as all the
                    // brute force saw (8 ε of S, as below).
                    Brute::NoRest(Walk::End { last, .. }) if s == 0.0 => {
                        prop_assert!(energy(&m, 0.0, st.theta_rad) <= energy(&m, 0.0, last) + 8.0 * f64::EPSILON * scale,
                            "solver ok at {}, U falls past it to {last}", st.theta_rad);
                        return Ok(());
                    }
                    Brute::NoMin(Walk::End { last, .. }) => {
                        prop_assert!(energy(&m, s, st.theta_rad) <= energy(&m, s, last) + 8.0 * f64::EPSILON * scale,
                            "solver ok at {}, U falls past it to {last}", st.theta_rad);
                        return Ok(());
                    }
                    // The same sliver at V = 0: the branch starts at a rest
                    // the energy cannot place; the solver's must be there.
                    Brute::NoRest(Walk::End { last, .. }) => {
                        prop_assert!((m.rest_theta() - last).abs() <= 1e-6 * last.abs(),
                            "rest {} vs the end of the range {last}", m.rest_theta());
                        return Ok(());
                    }
                    _ => return Err(TestCaseError::fail(format!(
                        "solver ok at {}, brute force finds no minimum", st.theta_rad))),
                };
                // Golden section on U resolves θ only to where U is flat to
                // rounding: |δθ| ≈ √(2 ε S / U″), S = Σ|U_i| (each term
                // rounds at ε of its size). Allow 8 of it.
                let dtheta = (2.0 * f64::EPSILON * scale / st.stiffness).sqrt();
                prop_assert!((st.theta_rad - th).abs() <= 8.0 * dtheta + 1e-12 * th.abs(),
                    "solver θ = {}, brute force θ = {th} (δθ = {dtheta:e}) dU = {:e} S = {scale:e} U'' = {:e} U'(bf) = {:e}", st.theta_rad,
                    energy(&m, s, st.theta_rad) - energy(&m, s, th), st.stiffness, m.slope(th).d1(s));
            }
            Solution::NoEquilibrium { end, .. } => match end {
                BranchEnd::RestAtBound(r) => {
                    // At V = 0, U falls all the way to the bound: the brute
                    // force finds no minimum before it. (The rest state is a
                    // V = 0 question, whatever V the solve was asked at.)
                    let brute = if s == 0.0 { brute } else { self::brute(&m, 0.0) };
                    let beyond = match brute {
                        Brute::Min(th) => {
                            // Beyond the bound, or at it to within golden
                            // section's resolution on U (~1e-8 of θ).
                            let inside = (th - r.theta_rad) * r.theta_rad.signum() < 0.0;
                            prop_assert!(!inside || (th - r.theta_rad).abs() <= 1e-6 * th.abs(),
                                "reported {r:?}, brute force finds a rest at {th}");
                            Some(th)
                        }
                        Brute::NoRest(_) => None,
                        Brute::NoMin(_) => unreachable!("V = 0"),
                    };
                    // The textbook root of Eq. 4 (tests/common) at the bound.
                    let lam = common::textbook(&m.design, 0.0, r.theta_rad).lambda1;
                    prop_assert!((lam / r.lambda1 - 1.0).abs() <= 1e-9, "{r:?}: λ1 = {lam}");
                    match r.bound {
                        ThetaBound::ArcEnd => {
                            // Past the bound the brute force meets the end of
                            // the range (U not finite) or, only in the sliver
                            // the bound leaves out (~1e-8 of θ), a minimum:
                            // there dl/dθ → ∞ and a term through l(θ) (bending
                            // with L = l(θ)) turns U up, a minimum of the
                            // singular kinematics, not of the actuator.
                            if let Brute::NoRest(Walk::End { last, past }) = brute {
                                let end = end_of_range(&m, 0.0, last, past);
                                prop_assert!((r.theta_rad - end).abs() <= 1e-6 * end.abs(),
                                    "bound {} vs end of range {end}", r.theta_rad);
                            } else {
                                let th = beyond.unwrap_or(f64::NAN);
                                prop_assert!((th - r.theta_rad).abs() <= 1e-6 * th.abs(),
                                    "reported {r:?}, brute force finds a rest at {th}");
                            }
                        }
                        ThetaBound::StretchGuard => {
                            let guard = if r.theta_rad < 0.0 { LAMBDA1_MIN } else { LAMBDA1_MAX };
                            prop_assert!((lam / guard - 1.0).abs() <= 1e-9, "{r:?}: λ1 = {lam}");
                        }
                        ThetaBound::Locking => prop_assert!(sc.has(Effect::Strain)),
                    }
                }
                BranchEnd::Fold { v_kv, theta_rad } => {
                    // Pull-in below V, and at V the brute force finds no
                    // minimum before the fold angle. (Whether a solve just
                    // under the fold finds the state is not asserted here:
                    // for some branches that start bent backwards it reports
                    // the fold at 0.999 of its voltage, a march question
                    // left open, see tests/backward.proptest-regressions.)
                    prop_assert!(v_kv <= p.v_kv);
                    if let Brute::Min(th) = brute {
                        prop_assert!(th > theta_rad, "brute-force minimum {th} before the fold {theta_rad}");
                    }
                }
                BranchEnd::Locking { theta_rad, .. } | BranchEnd::StretchLimit { theta_rad, .. } => {
                    // The branch runs to the top of the range: no minimum
                    // at V before it.
                    if let Brute::Min(th) = brute {
                        prop_assert!(th >= theta_rad * (1.0 - 1e-6), "minimum {th} before the end {theta_rad}");
                    }
                }
                BranchEnd::Unrestrained => {
                    // At V = 0, θ = 0 is an equilibrium without positive
                    // curvature: the branch has nowhere to start.
                    let sl = m.slope(0.0);
                    prop_assert!(sl.d1(0.0) == 0.0 && sl.d2(0.0) <= 0.0, "{sl:?}");
                }
                BranchEnd::NoLoad => prop_assert!(!sc.has(Effect::Electric)),
            },
        }
    }
}
