//! What the page draws the actuator at (`Solution::drawn_at`) and its
//! active-layer thickness (`kinematics::active_thickness`) come from the
//! model: the state's own angle and stretch, or past the end of the branch
//! the end's angle with its Eq. 4 stretch.

use dea::analysis::Solution;
use dea::model::effects::Effect;
use dea::model::kinematics::{active_thickness, Kinematics};
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;

fn si() -> Scene {
    Scene::of(&[Effect::Strain, Effect::Electric, Effect::Bending])
}

#[test]
fn an_equilibrium_is_drawn_at_its_own_angle_and_stretch() {
    let p = Params::default();
    let m = p.model(si()).unwrap();
    let s = m.solve(5.0, &Options::default());
    let Solution::Ok(st) = &s else {
        panic!("5 kV solves: {s:?}")
    };
    // Exactly the state's numbers: nothing is recomputed.
    assert_eq!(s.drawn_at(&m.design.geometry), (st.theta_rad, st.lambda1));
}

#[test]
fn past_pull_in_it_is_drawn_at_the_end_of_the_branch() {
    let p = Params::default();
    let m = p.model(si()).unwrap();
    // Table 2 pulls in at 20.05 kV (README): 25 kV has no equilibrium.
    let s = m.solve(25.0, &Options::default());
    let Solution::NoEquilibrium { end, .. } = &s else {
        panic!("25 kV is past pull-in: {s:?}")
    };
    let g = &m.design.geometry;
    let (t, l) = s.drawn_at(g);
    assert_eq!(t, end.theta_rad());
    // Eq. 4's stretch at that angle, bit for bit (the same function).
    assert_eq!(l, Kinematics::at(g, t).lambda1);
    assert!(l.is_finite() && l > 1.0, "stretched at the fold: λ1 = {l}");
    // Incompressible and plane: h_a λ1 = h_a0, to rounding (1 ulp each
    // way of the division and product, 1e-15 relative).
    let h = active_thickness(g, l);
    assert!((h * l / g.h_a0 - 1.0).abs() < 1e-15);
}
