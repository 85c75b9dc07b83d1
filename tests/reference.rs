//! The double-double reference θ (`Model::reference`, src/model/reference.rs)
//! against independent double-double solves, and the f64 solver against it.

mod common;

use dea::analysis::Solution;
use dea::model::{BendLength, Model, Params, Scene, SceneKind};
use dea::numerics::dd::Dd;
use dea::numerics::solver::Options;
use twofloat::TwoFloat;

fn tf(x: f64) -> TwoFloat {
    TwoFloat::from(x)
}

/// a/b with a Newton correction (twofloat's division is ~1e-18).
fn div(a: TwoFloat, b: TwoFloat) -> TwoFloat {
    let q = a / b;
    q + (a - q * b) / b
}

fn sqrt(x: TwoFloat) -> TwoFloat {
    let s = x.sqrt();
    s + div(x - s * s, s * tf(2.0))
}

/// Root of `g` on [lo, hi] (g(lo) < 0 < g(hi)) by 200 bisections in dd:
/// the full double-double root, not only its high word.
fn bisect(g: impl Fn(TwoFloat) -> TwoFloat, lo: f64, hi: f64) -> TwoFloat {
    let (mut a, mut b) = (tf(lo), tf(hi));
    assert!(g(a) < tf(0.0) && g(b) > tf(0.0), "bracket [{lo}, {hi}]");
    for _ in 0..200 {
        let m = (a + b) * tf(0.5);
        if m <= a || m >= b {
            break;
        }
        if g(m) < tf(0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    (a + b) * tf(0.5)
}

fn rel(a: TwoFloat, b: TwoFloat) -> f64 {
    div(a - b, b).hi().abs()
}

/// dU/dθ of the SI scene in dd, written by hand from the SI (analytic chain
/// rule, no num-dual, none of the model's code), with one difference from
/// `common::dudtheta_dd`: the θ-independent parameter products are formed
/// in f64, in the order the effect code forms them, so it solves exactly
/// the equation the model's code encodes. It also uses the
/// cancellation-free strain of Eq. 4's second line, ε = (h_B0 + ½h_a0l₀/l)θ/l₀,
/// so at 1 V (ε ~ 1e-10) it keeps dd's full ~32 digits where the textbook
/// λ − 1/λ keeps ~22.
fn dudtheta_f64_constants(d: &dea::model::Design, v: f64, th: TwoFloat) -> TwoFloat {
    let g = &d.geometry;
    let l0 = g.l_opp;
    // h_B0 (as Geometry::h_b0), Eq. 4's 2h_a0l₀ and ½h_a0l₀, in f64.
    let hb = g.h_p0 + g.h_c0;
    let q_c = 2.0 * g.h_a0 * l0;
    let half_c = 0.5 * g.h_a0 * l0;
    // l² − (l_opp + h_B0θ)l − ½h_a0l₀θ = 0.
    let b = tf(l0) + th * hb;
    let root = sqrt(b * b + th * q_c);
    let l = (b + root) * tf(0.5);
    let dl = div(l * hb + tf(half_c), root);
    // ε = (½h_a0l₀/l + h_B0)θ/l₀ and its θ-derivative.
    let a = div(tf(half_c), l) + tf(hb);
    let eps = div(a * th, tf(l0));
    let da = -div(tf(half_c) * dl, l * l);
    let deps = div(a + da * th, tf(l0));
    let lam = eps + tf(1.0);
    let x = div(eps * (eps + tf(2.0)), lam); // λ − 1/λ
    let j = x * x;
    let dj = tf(2.0) * x * (tf(1.0) + div(tf(1.0), lam * lam)) * deps;
    let [c1, c2, c3] = d.yeoh.map(tf);
    let dw = c1 + tf(2.0) * c2 * j + tf(3.0) * c3 * j * j;
    let vol = g.l_opp * g.w_c0 * g.h_a0;
    let d_strain = dw * dj * vol;
    // U_e = −½V²λ²K, K = ε0εr l₀w_c0/h_a0.
    let k = 8.85e-12 * d.eps_r * l0 * g.w_c0 / g.h_a0;
    let s = tf(v) * tf(v);
    let d_electric = -(s * lam * deps * k);
    let half_yi = 0.5 * (d.y * d.section.inertia_u);
    let d_bend = match d.bend_len {
        BendLength::Deformed => (div(th * tf(2.0), l) - div(th * th * dl, l * l)) * half_yi,
        BendLength::Opp => th * tf(2.0) * (0.5 * (d.y * d.section.inertia_u) / g.l_opp),
    };
    d_strain + d_electric + d_bend
}

/// Voltages from 1 V to 0.999 of the branch end, kV (log-spaced).
fn voltages(m: &Model) -> Vec<f64> {
    let top = m.branch_end(&Options::default()).v_kv() * 0.999;
    let n = 14;
    let (a, b) = (1e-3f64.ln(), top.ln());
    let mut v: Vec<f64> = (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect();
    v[n - 1] = top;
    v
}

fn si_cases() -> Vec<Params> {
    let mut out = Vec::new();
    for bend_len in [BendLength::Deformed, BendLength::Opp] {
        for h in [0.001, 0.5, 5.0] {
            out.push(Params {
                h_a0: h,
                bend_len,
                ..Params::default()
            });
        }
    }
    out
}

fn theta_f64(m: &Model, v_kv: f64) -> f64 {
    match m.solve(v_kv, &Options::default()) {
        Solution::Ok(st) => st.theta_rad,
        other => panic!("V = {v_kv} kV: {other:?}"),
    }
}

/// (1) Against independent dd solves, SI scene, 1 V … 0.999 × the branch
/// end, h_a0 ∈ {1 µm, 0.5 mm, 5 mm}, both `bend_len`.
#[test]
fn reference_agrees_with_independent_double_double() {
    let (mut worst_same, mut worst_common) = (0.0f64, 0.0f64);
    let (mut evals, mut n) = (0u32, 0u32);
    for p in si_cases() {
        let m = common::model(p);
        let d = p.validate().unwrap();
        for v in voltages(&m) {
            let th = theta_f64(&m, v);
            let r = m.reference(v, th).expect("a reference");
            evals += r.evaluations;
            n += 1;
            let r_dd = r.theta_dd().0;
            let (lo, hi) = (th * (1.0 - 1e-6), th * (1.0 + 1e-6));
            // The same equation (f64-formed parameter products), written
            // independently: agreement to dd accuracy.
            let ind = bisect(|x| dudtheta_f64_constants(&d, v * 1e3, x), lo, hi);
            let e = rel(r_dd, ind);
            worst_same = worst_same.max(e);
            assert!(e <= 1e-25, "{p:?} V={v}: {e:e}");
            // tests/common: exact parameter products, textbook λ − 1/λ.
            // They differ by the rounding of those products (a few ulps of
            // the design) and, at small V, by the textbook form's lost
            // digits; both far below f64's resolution of θ.
            let c = common::reference_theta(&d, v * 1e3, lo, hi);
            let c_full = bisect(|x| common::dudtheta_dd(&d, v * 1e3, x), lo, hi);
            assert_eq!(c, c_full.hi());
            let e = rel(r_dd, c_full);
            worst_common = worst_common.max(e);
            // Measured worst 2.5e-15 (near the fold, where d²U/dθ² is small
            // and a relative perturbation of the design moves θ most).
            assert!(e <= 5e-15, "{p:?} V={v}: against tests/common {e:e}");
        }
    }
    eprintln!(
        "reference vs independent dd (same f64 constants): worst {worst_same:e}; \
         vs tests/common (exact products): worst {worst_common:e}; \
         {:.1} dd evaluations per reference",
        evals as f64 / n as f64
    );
}

/// (2) The model's f64 solve at the default tolerance against the reference
/// (docs/model.md, "Accuracy": 1e-10).
#[test]
fn f64_solve_within_1e10_of_reference() {
    let mut worst = 0.0f64;
    let (mut t_f64, mut t_ref) = (0.0f64, 0.0f64);
    for p in si_cases() {
        let m = common::model(p);
        for v in voltages(&m) {
            let t0 = std::time::Instant::now();
            let th = theta_f64(&m, v);
            let t1 = std::time::Instant::now();
            let r = m.reference(v, th).unwrap();
            t_f64 += (t1 - t0).as_secs_f64();
            t_ref += t1.elapsed().as_secs_f64();
            let e = ((th - r.theta_rad) - r.theta_dd_lo).abs() / r.theta_rad.abs();
            worst = worst.max(e);
            assert!(e <= 1e-10, "{p:?} V={v}: {e:e}");
        }
    }
    eprintln!(
        "f64 solve (tol 1e-12) vs reference: worst {worst:e}; \
         reference time / cold f64 solve time: {:.1}",
        t_ref / t_f64
    );
}

/// (3) Every hyperelastic model with tip load and weight on (gripper
/// scene, 2 mN): the dd residual at the reference is at dd rounding, and
/// the f64 solve is within 1e-10 of it.
#[test]
fn reference_for_every_hyperelastic_model_with_loads() {
    let (mut worst_res, mut worst_f64) = (0.0f64, 0.0f64);
    for model in ["yeoh", "neo_hookean", "mooney_rivlin", "gent"] {
        let mut p = Params::default();
        p.set_choice("model", model).unwrap();
        p.set("F_tip", 2.0).unwrap();
        let m = p.model(Scene::named(SceneKind::Gripper)).unwrap();
        let mut end = m.branch_end(&Options::default()).v_kv();
        // neo-Hookean here: V(θ) has a fold pair at 20.274 kV (θ ≈ 46 rad)
        // that the full march of `branch_end` steps over (it reports
        // 20.374 kV), while a solve's march to a finite target finds it.
        // Use the solve's end so every voltage below is on the branch.
        if let Solution::NoEquilibrium { end: e, .. } = m.solve(0.999 * end, &Options::default()) {
            end = e.v_kv();
        }
        assert!(end.is_finite() && end > 0.0, "{model}: {end}");
        for f in [0.0, 1e-4, 0.01, 0.1, 0.3, 0.6, 0.9, 0.99, 0.999] {
            let v = f * end;
            let th = match m.solve(v, &Options::default()) {
                Solution::Ok(st) => st.theta_rad,
                other => panic!("{model} V = {v} kV (branch_end {end}): {other:?}"),
            };
            let r = m
                .reference(v, th)
                .unwrap_or_else(|| panic!("{model} V={v}"));
            let sl = m.slope_dd(r.theta_dd(), v * 1e3);
            let res = (sl.d1 / sl.scale).abs().hi();
            worst_res = worst_res.max(res);
            assert!(res <= 1e-25, "{model} V={v}: residual {res:e}");
            assert!(sl.d2 > Dd::from(0.0), "{model} V={v}: not a minimum");
            let e = ((th - r.theta_rad) - r.theta_dd_lo).abs() / r.theta_rad.abs();
            worst_f64 = worst_f64.max(e);
            assert!(
                e <= 1e-10,
                "{model} V={v}: θ {th} vs {} ({e:e})",
                r.theta_rad
            );
        }
    }
    eprintln!(
        "hyperelastic × loads: worst dd residual/scale {worst_res:e}, \
         worst f64 vs reference {worst_f64:e}"
    );
}

/// The reference does not depend on its start: from itself, from 1e-7
/// away (inside the first ±1e-6 bracket) and from 1e-3 and 50% away (the
/// bracket must widen) it lands on the same dd value.
#[test]
fn reference_is_independent_of_its_start() {
    let p = Params::default();
    let m = common::model(p);
    let th = theta_f64(&m, 5.0);
    let r = m.reference(5.0, th).unwrap();
    for start in [r.theta_rad, th * (1.0 + 1e-7), th * (1.0 - 1e-3), th * 1.5] {
        let q = m.reference(5.0, start).unwrap();
        let e = rel(q.theta_dd().0, r.theta_dd().0);
        assert!(e <= 1e-28, "start {start}: {e:e}");
    }
    assert!(m.reference(5.0, f64::NAN).is_none());
}
