//! Every solver method against the double-double reference: converged
//! within its tolerance on Table 2 and the hard cases, golden's documented
//! √ε floor, and pinned costs (a slowdown fails as a wrong answer does).

use dea::analysis::accuracy::{options, rel_error, TOLS};
use dea::analysis::{Solution, State};
use dea::model::{Model, Params, Scene};
use dea::numerics::solver::{Method, Stop};

fn model(p: Params) -> Model {
    p.model(Scene::SI).unwrap()
}

fn ok(m: &Model, v: f64, method: Method, tol: f64) -> State {
    match m.solve(v, &options(method, tol)) {
        Solution::Ok(st) => st,
        other => panic!("{method:?} {tol}: {other:?}"),
    }
}

/// Table 2 and the model issue's hard cases, each with a voltage that has
/// an equilibrium.
fn cases() -> Vec<(&'static str, Params)> {
    let d = Params::default();
    let fold = model(d)
        .branch_end(&dea::numerics::solver::Options::default())
        .v_kv();
    vec![
        ("Table 2, 5 kV", d),
        ("1 V", Params { v_kv: 1e-3, ..d }),
        (
            "1 µm layers",
            Params {
                h_a0: 0.001,
                h_p0: 0.001,
                h_c0: 0.001,
                v_kv: 0.01,
                ..d
            },
        ),
        (
            "5 mm layers",
            Params {
                h_a0: 5.0,
                h_p0: 5.0,
                h_c0: 5.0,
                v_kv: 30.0,
                ..d
            },
        ),
        ("Y = 0", Params { y: 0.0, ..d }),
        (
            "non-convex Yeoh",
            Params {
                c2: -0.01,
                v_kv: 2.0,
                ..d
            },
        ),
        (
            "just below the fold",
            Params {
                v_kv: fold * 0.999,
                ..d
            },
        ),
    ]
}

#[test]
fn every_method_meets_its_tolerance_on_the_hard_cases() {
    for (name, p) in cases() {
        let m = model(p);
        let near = ok(&m, p.v_kv, Method::Newton, 1e-14);
        let reference = m.reference(p.v_kv, near.theta_rad).expect(name).theta_rad;
        for method in Method::ALL {
            for tol in TOLS {
                let st = ok(&m, p.v_kv, method, tol);
                assert_ne!(st.stop, Stop::MaxIterations, "{name} {method:?} {tol}");
                let err = rel_error(st.theta_rad, reference);
                if method == Method::Golden {
                    // Golden stops on its bracket, tol·θ, down to its floor:
                    // values within ε|U| cannot be ordered, so θ is lost
                    // within δ = √(2ε|U|/U″) of the minimum (|U| includes
                    // the θ-independent −½C₀V², which at 1 V dwarfs the
                    // variation: the floor is then large). 10δ/θ allows
                    // for the last golden step.
                    let sl = m.slope(reference);
                    let s = (p.v_kv * 1e3).powi(2);
                    let floor = (2.0 * f64::EPSILON * sl.u(s).abs() / sl.d2(s)).sqrt() / reference;
                    assert!(
                        err <= (2.0 * tol).max(10.0 * floor),
                        "{name} golden {tol}: {err:e}, floor {floor:e}"
                    );
                } else if st.stop == Stop::Converged {
                    assert!(
                        st.residual.abs() <= tol * st.residual_scale,
                        "{name} {method:?} {tol}"
                    );
                } else {
                    // Bracket collapsed to adjacent floats: as good as f64.
                    assert!(err <= 1e-12, "{name} {method:?} {tol}: {err:e}");
                }
            }
        }
    }
}

/// Golden's floor is where docs/model.md ("The solver") puts it: asking
/// for 1e-14 leaves an error near 6e-8 at Table 2 (a few √ε), while
/// Newton reaches 1e-15.
#[test]
fn golden_floor_is_where_the_docs_say() {
    let m = model(Params::default());
    let near = ok(&m, 5.0, Method::Newton, 1e-14);
    let r = m.reference(5.0, near.theta_rad).unwrap().theta_rad;
    let golden = rel_error(ok(&m, 5.0, Method::Golden, 1e-14).theta_rad, r);
    assert!(golden > 1e-8 && golden < 2e-7, "golden floor {golden:e}");
    let newton = rel_error(ok(&m, 5.0, Method::Newton, 1e-14).theta_rad, r);
    assert!(newton < 1e-15, "{newton:e}");
}

/// Evaluations of a cold solve of Table 2 at 5 kV, per method and
/// tolerance (march included): pinned, so that a change in cost is seen.
#[test]
fn evaluation_counts_are_pinned() {
    let m = model(Params::default());
    let expect: [(Method, [u32; 7]); 5] = [
        (Method::Newton, [7, 8, 8, 8, 9, 9, 9]),
        (Method::Brent, [9, 10, 10, 11, 11, 11, 11]),
        (Method::Secant, [7, 9, 9, 11, 11, 12, 14]),
        (Method::Bisection, [7, 14, 18, 27, 33, 40, 46]),
        (Method::Golden, [15, 25, 34, 44, 53, 63, 72]),
    ];
    for (method, counts) in expect {
        let got: Vec<u32> = TOLS
            .iter()
            .map(|&t| ok(&m, 5.0, method, t).evaluations)
            .collect();
        assert_eq!(got, counts, "{method:?}");
    }
}
