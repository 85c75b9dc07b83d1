use dea::model::*;
use dea::solver::Options;
use std::time::Instant;
fn main() {
    let o = Options::default();
    let m = Params::default().model(Scene::default()).unwrap();
    let t = Instant::now();
    let sw = m.sweep(0.0, 25.0, 241, &o);
    println!(
        "sweep {:?} end {:?} it {} ev {}",
        t.elapsed(),
        sw.end,
        sw.iterations,
        sw.evaluations
    );
    let t = Instant::now();
    let s = m.solve(&o);
    println!("solve {:?}", t.elapsed());
    let st = s.state().unwrap();
    println!("{st:#?}");
    for v in [10.0, 15.0, 18.0, 19.5, 20.0] {
        let p = Params {
            v_kv: v,
            ..Params::default()
        };
        let st = p.model(Scene::default()).unwrap().solve(&o);
        println!("{v}: {:?}", st.state().map(|s| s.theta_deg));
    }
    let last = sw.points.iter().rev().find(|p| p.1.is_some()).unwrap();
    println!("last {} {}", last.0, last.1.as_ref().unwrap().theta_deg);
}
