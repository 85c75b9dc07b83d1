//! Property tests over the whole valid parameter space.
//!
//! Lengths are drawn log-uniformly across wide ranges (1 µm … 5 mm
//! thicknesses, 1 mm … 1 m lengths), and every setting of every effect in
//! the registry (`Effect::ALL`, `settings()`: moduli, loads, densities,
//! breakdown, …) and every choice anywhere in its valid range, because
//! failures hide at the extremes, not in the middle; an effect added to
//! the registry has its settings varied here without a change.
//! Case counts are bounded so the suite stays under a few seconds.

use dea::analysis::Solution;
use dea::design::map::MapOut;
use dea::model::params::{choice, spec, ChoiceSpec, ParamSpec, SPECS};
use dea::model::{BendLength, Effect, Params, Scene};
use dea::numerics::solver::{Method, Options};
use dea::share::{decode, encode, is_map_key, LinkState, MapAxis, View, MAP_SIZES};
use proptest::prelude::*;

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// A value anywhere in `sp`'s valid range, drawn where failures hide: at
/// its bounds and default, uniformly, and log-uniformly over nine decades
/// below each bound's magnitude (both signs when the range has them).
fn inside(sp: &'static ParamSpec) -> BoxedStrategy<f64> {
    let (lo, hi) = (sp.min, sp.max);
    let mut atoms = vec![sp.default_value(), hi];
    if !sp.min_exclusive {
        atoms.push(lo);
    }
    let decades = 1e-9;
    let up = if lo > 0.0 { lo } else { hi * decades };
    let mut parts: Vec<(u32, BoxedStrategy<f64>)> = vec![
        (1, proptest::sample::select(atoms).boxed()),
        (1, (lo..=hi).boxed()),
    ];
    if hi > 0.0 {
        parts.push((4, log_uniform(up, hi).boxed()));
    }
    if lo < 0.0 {
        let down = if hi < 0.0 { -hi } else { -lo * decades };
        parts.push((2, log_uniform(down, -lo).prop_map(|m| -m).boxed()));
    }
    proptest::strategy::Union::new_weighted(parts)
        .prop_filter("inside its range", move |&x| sp.check(x).is_ok())
        .boxed()
}

/// The core design (V, geometry, bend length) of [`base_params`], and
/// every setting and choice of every effect in the registry drawn inside
/// its range: a new effect's settings are varied with no change here.
fn params() -> impl Strategy<Value = Params> {
    let settings: Vec<&'static ParamSpec> = Effect::ALL
        .iter()
        .flat_map(|e| e.settings())
        .map(|s| spec(s.key).expect("an effect's setting is registered"))
        .collect();
    let choices: Vec<&'static ChoiceSpec> = Effect::ALL
        .iter()
        .flat_map(|e| e.choices())
        .map(|c| choice(c.key).expect("an effect's choice is registered"))
        .collect();
    let values: Vec<BoxedStrategy<f64>> = settings.iter().map(|&sp| inside(sp)).collect();
    let options: Vec<BoxedStrategy<usize>> = choices
        .iter()
        .map(|c| (0..c.options.len()).boxed())
        .collect();
    (base_params(), values, options).prop_map(move |(mut p, xs, os)| {
        for (sp, x) in settings.iter().zip(xs) {
            sp.put(&mut p, x);
        }
        for (c, i) in choices.iter().zip(os) {
            c.put(&mut p, i);
        }
        p
    })
}

/// V, the geometry and the bend length (everything but the effects'
/// settings, which [`params`] draws from the registry).
fn base_params() -> impl Strategy<Value = Params> {
    (
        (
            prop_oneof![1 => Just(0.0), 8 => log_uniform(1e-4, 100.0)],
            log_uniform(1.0, 1000.0),
            log_uniform(0.001, 5.0),
            log_uniform(0.001, 5.0),
            log_uniform(0.001, 5.0),
            log_uniform(0.1, 1000.0),
        ),
        prop_oneof![Just(0.0), log_uniform(0.01, 1000.0)],
        prop_oneof![Just(BendLength::Deformed), Just(BendLength::Opp)],
    )
        .prop_map(
            |((v_kv, l_opp, h_p0, h_c0, h_a0, w_c0), w_m0, bend_len)| Params {
                v_kv,
                l_opp,
                h_p0,
                h_c0,
                h_a0,
                w_c0,
                w_m0,
                bend_len,
                ..Params::default()
            },
        )
}

fn scene() -> impl Strategy<Value = Scene> {
    proptest::collection::vec(any::<bool>(), Effect::ALL.len())
        .prop_map(|on| {
            let chosen: Vec<Effect> = Effect::ALL
                .iter()
                .zip(on)
                .filter(|(_, b)| *b)
                .map(|(e, _)| *e)
                .collect();
            Scene::of(&chosen)
        })
        .boxed()
        .prop_union(prop_oneof![Just(Scene::SI), Just(Scene::LIMITS)].boxed())
}

fn options() -> impl Strategy<Value = Options> {
    (
        prop_oneof![Just(1e-12), Just(1e-6), Just(1e-3), Just(1e-14)],
        prop_oneof![3 => Just(Method::Newton), 1 => Just(Method::Bisection)],
    )
        .prop_map(|(tol, method)| Options {
            tol,
            method,
            ..Options::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, ..ProptestConfig::default() })]

    /// Never a panic, never NaN/inf; every `ok` is a strictly stable
    /// equilibrium with |dU/dθ| ≤ tol·scale; every branch end is finite.
    #[test]
    fn solve_is_total_and_stable(p in params(), sc in scene(), o in options()) {
        let m = p.model(sc).unwrap();
        match m.solve(p.v_kv, &o) {
            Solution::Ok(st) => {
                let nums = [st.theta_rad, st.theta_deg, st.lambda1, st.l_m, st.curvature_per_m,
                    st.tip_x_m, st.tip_y_m, st.tip_displacement_m, st.u_total_j, st.capacitance_f,
                    st.field_v_per_m, st.residual, st.residual_scale, st.stiffness];
                prop_assert!(nums.iter().all(|x| x.is_finite()), "{st:?}");
                for u in st.energies.into_iter().flatten() {
                    prop_assert!(u.is_finite());
                }
                for c in st.checks.into_iter().flatten() {
                    prop_assert!(c.value.is_finite() && c.value >= 0.0);
                }
                // θ < 0 only under a V-independent load pushing backwards.
                let pushed = sc.has(Effect::TipLoad) || sc.has(Effect::Weight);
                prop_assert!(pushed || (st.theta_rad >= 0.0 && st.lambda1 >= 1.0), "{st:?}");
                prop_assert!(st.lambda1 > 0.0);
                prop_assert!(st.stiffness > 0.0, "{st:?}");
                if st.stop == dea::numerics::solver::Stop::BracketCollapsed {
                    // f64 can do no better (a single term: |f| ≤ tol·|f| is
                    // out of reach); it is a minimum if dU/dθ changes sign
                    // from − to + across the state.
                    let s = (st.v_kv * 1e3).powi(2);
                    // Probes stay inside the model's bounds (a Gent lock
                    // may be closer than 1e-9·θ).
                    let d = 1e-9 * st.theta_rad.abs().max(1e-300);
                    let lo = (st.theta_rad - d).max(0.5 * (st.theta_rad + m.theta_min()));
                    let hi = (st.theta_rad + d).min(0.5 * (st.theta_rad + m.theta_max()));
                    prop_assert!(m.slope(lo).d1(s) <= 0.0 && m.slope(hi).d1(s) >= 0.0, "{st:?}");
                } else {
                    prop_assert!(st.residual.abs() <= o.tol * st.residual_scale, "{st:?}");
                }
                prop_assert!(st.radius_m.is_none_or(f64::is_finite));
            }
            Solution::NoEquilibrium { end, .. } => {
                prop_assert!(end.v_kv().is_finite() && end.v_kv() <= p.v_kv, "{end:?} at {}", p.v_kv);
                prop_assert!(end.theta_rad().is_finite());
            }
        }
    }

    /// A sweep never leaves the branch: θ rises with V, every point is
    /// stable, and points stop exactly at the branch end.
    #[test]
    fn sweeps_follow_the_branch(p in params()) {
        let m = p.model(Scene::default()).unwrap();
        let sw = m.sweep(0.0, p.v_kv.max(0.01), 25, &Options::default());
        let vend = sw.end.v_kv();
        let mut last = -1.0;
        for (v, pt) in &sw.points {
            match pt {
                Some(st) => {
                    prop_assert!(st.theta_rad > last || (st.theta_rad == 0.0 && last <= 0.0));
                    prop_assert!(st.stiffness > 0.0 && *v < vend.max(1e-300) || *v == 0.0);
                    last = st.theta_rad;
                }
                None => prop_assert!(*v >= vend || (*v == 0.0), "V={v} end={vend}"),
            }
        }
    }

    /// Every invalid value is rejected with its own key named.
    #[test]
    fn errors_name_the_key(p in params(), which in 0..SPECS.len(),
                           bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e300), Just(1e300), Just(-1e-9)]) {
        let sp = &SPECS[which];
        let mut q = p;
        sp.put(&mut q, bad);
        if sp.check(bad).is_err() {
            let e = q.validate().unwrap_err();
            prop_assert_eq!(e.key.as_str(), sp.key);
            prop_assert!(e.to_string().starts_with(sp.key));
        }
    }

    /// Links: encode → decode restores the state bit for bit.
    #[test]
    fn link_round_trip(p in params(), sc in scene(), vmax in 1.0f64..100.0, npts in 2usize..5000,
                       nth in 10usize..5000, o in options(), loglog in any::<bool>(),
                       theta_max in proptest::option::of(0.01f64..1e7),
                       tp in proptest::option::of(0..SPECS.len()),
                       map in proptest::option::of((0..SPECS.len(), 0..SPECS.len(), 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0)),
                       out in 0..3usize, n in 0..MAP_SIZES.len(),
                       zoom in proptest::option::of((-1e3f64..1e3, 1e-3f64..1e3, -1e6f64..1e6, 1e-2f64..1e6))) {
        // theta_p: any numeric design key outside the drive (V, F_tip).
        let theta_p = tp.map(|i| SPECS[i].key).filter(|k| !matches!(*k, "V" | "F_tip"));
        // map: two different map keys, each over a range inside its own
        // (FROM below TO), at any output and grid.
        let axis = |i: usize, a: f64, b: f64| {
            let sp = &SPECS[i];
            let (lo, hi) = (sp.min, sp.max.min(1e6));
            let at = |u: f64| lo + (hi - lo) * u;
            let (from, to) = (at(a.min(b)), at(a.max(b)));
            (is_map_key(sp) && sp.check(from).is_ok() && sp.check(to).is_ok() && from < to)
                .then_some(MapAxis { key: sp.key, from, to })
        };
        let map = map.and_then(|(i, j, a, b, c, d)| Some([axis(i, a, b)?, axis(j, c, d)?])).filter(|[x, y]| x.key != y.key);
        let view = View {
            vmax, npts, nth, tol: o.tol, method: o.method, loglog, theta_max, theta_p,
            map, map_out: MapOut::ALL[out], map_n: MAP_SIZES[n],
            // zoom: any window of a drawable width (FROM + width).
            zoom: zoom.map(|(v, dv, t, dt)| [v, v + dv, t, t + dt])
                .filter(|[a, b, c, d]| b - a > 1e-6 * a.abs().max(b.abs()) && d - c > 1e-6 * c.abs().max(d.abs())),
        };
        // Output and grid are written only with a map: without one, they
        // read back as the defaults.
        let view = if map.is_some() { view } else { View { map_out: MapOut::ThetaDeg, map_n: 100, ..view } };
        let state = LinkState { params: p, scene: sc, view, pinned: None };
        let link = format!("https://example.org/app/?{}", encode(&state));
        let d = decode(&link);
        prop_assert!(d.notices.is_empty(), "{:?}", d.notices);
        prop_assert_eq!(d.state, state);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, ..ProptestConfig::default() })]

    /// The limits of the `limits` scene over the whole parameter space:
    /// never a panic or NaN; breakdown, when found, has E = E_b(λ1) and
    /// lies on the branch; every hysteresis state is a stable equilibrium.
    #[test]
    fn limits_are_total_and_verified(p in params()) {
        let m = p.model(Scene::LIMITS).unwrap();
        let o = Options::default();
        let l = m.limits(&o);
        prop_assert!(l.end.v_kv().is_finite() || matches!(l.end, dea::analysis::BranchEnd::NoLoad));
        let b = l.breakdown.unwrap();
        if let (Some(v), Some(t)) = (b.v_kv, b.theta_rad) {
            prop_assert!(v.is_finite() && v > 0.0 && t.is_finite() && t >= 0.0);
            prop_assert!(v <= l.end.v_kv() * (1.0 + 1e-9), "{v} past {:?}", l.end);
            let lam = dea::model::kinematics::Kinematics::at(&m.design.geometry, t).lambda1;
            let r = dea::model::effects::breakdown::ratio(&m.design, &m.design.effects.breakdown, lam, v * 1e3);
            // φ is solved to tol in log form: the ratio is 1 to ~tol,
            // plus rounding of the logs (1e-12 here).
            prop_assert!((r - 1.0).abs() <= 1e-9, "ratio {r}");
        } else {
            prop_assert!(b.ratio_at_end < 1.0 + 1e-9, "{b:?}");
        }
        if let Some(h) = &l.hysteresis {
            for st in [h.snap.as_ref().ok(), h.ret.as_ref().ok()].into_iter().flatten() {
                prop_assert!(st.stiffness > 0.0 && st.theta_rad.is_finite(), "{st:?}");
                if st.stop == dea::numerics::solver::Stop::BracketCollapsed {
                    // f64 could not reach tol (a term cancelling inside
                    // itself, e.g. C2 = −1 MPa): it is still a minimum if
                    // dU/dθ changes sign from − to + across it.
                    let s = (st.v_kv * 1e3).powi(2);
                    // Probes stay inside the model's bounds, as above (a
                    // Gent lock, J_m up to its range's 10⁶, may be closer
                    // than 1e-9·θ).
                    let d = 1e-9 * st.theta_rad.abs();
                    let a = (st.theta_rad - d).max(0.5 * (st.theta_rad + m.theta_min()));
                    let b = (st.theta_rad + d).min(0.5 * (st.theta_rad + m.theta_max()));
                    prop_assert!(m.slope(a).d1(s) <= 0.0 && m.slope(b).d1(s) >= 0.0,
                        "{st:?}, θ range {}..{}", m.theta_min(), m.theta_max());
                } else {
                    prop_assert!(st.residual.abs() <= o.tol * st.residual_scale, "{st:?}");
                }
            }
            if let (Some((vp, _)), Ok((vr, _))) = (h.pull_in, h.release) {
                prop_assert!(vr <= vp * (1.0 + 1e-12), "release {vr} above pull-in {vp}");
            }
        }
    }
}
