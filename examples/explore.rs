use dea::model::*;
use dea::solver::Options;
fn main() {
    let o = Options::default();
    for bl in [BendLength::Deformed, BendLength::Opp] {
        let p = Params {
            bend_len: bl,
            ..Params::default()
        };
        let m = p.model(Scene::default()).unwrap();
        println!(
            "{bl:?} end = {:?} thmax={}",
            m.branch_end(&o),
            m.theta_max()
        );
        for v in [0.001, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0] {
            let p = Params {
                v_kv: v,
                bend_len: bl,
                ..Params::default()
            };
            match p.model(Scene::default()).unwrap().solve(&o) {
                Solution::Ok(s) => println!(
                    "V={v} θ={:.6}° λ={:.6} it={} ev={} res={:.2e}/{:.2e} k={:.3e}",
                    s.theta_deg,
                    s.lambda1,
                    s.iterations,
                    s.evaluations,
                    s.residual,
                    s.residual_scale,
                    s.stiffness
                ),
                Solution::NoEquilibrium {
                    end,
                    iterations,
                    evaluations,
                } => println!("V={v} none {end:?} {iterations} {evaluations}"),
            }
        }
    }
}
