//! CSV exports with a header row whose column names carry the units. The
//! CLI's `dea sweep` and the browser's download buttons write the same text.

use std::fmt::Write;

use crate::analysis::curves::{EnergyCurves, ForceCurve, MaterialsOverlay, ThetaVCurve};
use crate::analysis::stability::Direction;
use crate::analysis::{State, Sweep};
use crate::decimal::Out;
use crate::design::map::{Cell, MapOut};
use crate::design::sensitivity::{default_uncertainty, Sensitivity};
use crate::model::Model;
use crate::model::Scene;

/// Header of [`sweep_csv`] for the SI scene.
pub const SWEEP_HEADER: &str =
    "V_kV,theta_deg,lambda1,U_strain_J,U_electric_J,U_bending_J,U_total_J,field_V_per_m,status";

/// The sweep's columns for `scene`: V, θ, λ1, one `U_<effect>_J` per
/// enabled energy, U_total, the field, one column per enabled check
/// (`field_over_breakdown`), status.
pub fn sweep_header(scene: &Scene) -> String {
    let mut h = String::from("V_kV,theta_deg,lambda1");
    for e in scene.energies() {
        let _ = write!(h, ",{}", e.energy_key());
    }
    h.push_str(",U_total_J,field_V_per_m");
    for e in scene.effects().filter(|e| !e.check_key().is_empty()) {
        let _ = write!(h, ",{}", e.check_key());
    }
    h.push_str(",status");
    h
}

/// One CSV row (without newline) at voltage `v` (kV) for `scene`. Numbers
/// are written by [`crate::decimal::push_f64`]: the bytes of Rust's `{}`, several times
/// faster. `out` is a `String` or, in the CLI's streamed sweep, a byte
/// buffer ([`Out`]): the same bytes either way.
pub fn sweep_row<O: Out>(out: &mut O, scene: &Scene, v: f64, p: Option<&State>) {
    out.put_f64(v);
    match p {
        Some(s) => {
            out.put_str(",");
            out.put_f64(s.theta_deg);
            out.put_str(",");
            out.put_f64(s.lambda1);
            for e in scene.energies() {
                out.put_str(",");
                if let Some(u) = s.energy(e) {
                    out.put_f64(u);
                }
            }
            out.put_str(",");
            out.put_f64(s.u_total_j);
            out.put_str(",");
            out.put_f64(s.field_v_per_m);
            // A state past a limit (the field over breakdown) is an
            // equilibrium of the model the actuator does not survive: its
            // status names the limit's effect (`breakdown`), not `ok`.
            let mut status = "ok";
            for e in scene.effects().filter(|e| !e.check_key().is_empty()) {
                out.put_str(",");
                if let Some(c) = s.check(e) {
                    out.put_f64(c.value);
                    if c.exceeded() && status == "ok" {
                        status = e.key();
                    }
                }
            }
            out.put_str(",");
            out.put_str(status);
        }
        None => {
            let n = 5
                + scene.energies().count()
                + scene
                    .effects()
                    .filter(|e| !e.check_key().is_empty())
                    .count();
            for _ in 0..n {
                out.put_str(",");
            }
            out.put_str("no_equilibrium");
        }
    }
}

/// One row per voltage of a sweep. Points past the end of the branch have
/// empty values and status `no_equilibrium`; a point past a limit that an
/// effect checks has that effect's key as its status (`breakdown`: the
/// field is at or over the breakdown field), else `ok`. Numbers are in
/// shortest round-trip form.
pub fn sweep_csv(sweep: &Sweep) -> String {
    let mut out = String::with_capacity(64 + 160 * sweep.points.len());
    out.push_str(&sweep_header(&sweep.scene));
    out.push('\n');
    for (v, p) in &sweep.points {
        sweep_row(&mut out, &sweep.scene, *v, p.as_ref());
        out.push('\n');
    }
    out
}

/// A hysteresis sweep (up, then down): the sweep's columns plus a last
/// column `direction` (`up` | `down`), so readers of [`sweep_csv`] keep
/// their column positions.
pub fn hysteresis_csv(scene: &Scene, rows: &[(f64, Direction, Option<State>)]) -> String {
    let mut out = String::with_capacity(64 + 170 * rows.len());
    out.push_str(&sweep_header(scene));
    out.push_str(",direction\n");
    for (v, d, p) in rows {
        sweep_row(&mut out, scene, *v, p.as_ref());
        let _ = writeln!(out, ",{}", d.key());
    }
    out
}

/// The energy curves at one voltage: θ and each plotted series, as energy
/// differences from θ = 0 (ΔU, J), as in the chart.
pub fn energy_csv(c: &EnergyCurves) -> String {
    let mut out = String::from("theta_deg");
    for s in &c.series {
        let key = s.effect.map_or("total", |e| e.key());
        let _ = write!(out, ",dU_{key}_J");
    }
    out.push('\n');
    for (i, th) in c.theta_deg.iter().enumerate() {
        let _ = write!(out, "{th}");
        for s in &c.series {
            let _ = write!(out, ",{}", s.values_j[i]);
        }
        out.push('\n');
    }
    out
}

/// The θ–V curve as drawn: `V_kV,theta_deg`, the sweep's points and the
/// approach to the branch's end (`dea curve theta-v --format csv`).
pub fn theta_v_csv(c: &ThetaVCurve) -> String {
    let mut out = String::from("V_kV,theta_deg\n");
    for (v, t) in &c.points {
        let _ = writeln!(out, "{v},{t}");
    }
    out
}

/// The force–angle work curve: `theta_deg,F_mN` (`dea curve force`).
pub fn force_csv(c: &ForceCurve) -> String {
    let mut out = String::from("theta_deg,F_mN\n");
    for (t, f) in &c.points {
        let _ = writeln!(out, "{t},{f}");
    }
    out
}

/// Every preset's θ–V curve: `material,V_kV,theta_deg`, one row a point,
/// the presets in turn (`dea curve materials`).
pub fn materials_csv(o: &MaterialsOverlay) -> String {
    let mut out = String::from("material,V_kV,theta_deg\n");
    for c in &o.curves {
        for (v, t) in &c.points {
            let _ = writeln!(out, "{},{v},{t}", c.key);
        }
    }
    out
}

/// The sensitivities at an equilibrium (θ in degrees), as `dea
/// sensitivity` prints them and the page downloads them: ∂ln θ/∂ln p
/// (`relative`), dθ/dp in degrees per unit of each parameter, the default
/// relative uncertainties and the first-order σ_θ they give.
pub fn sensitivity_json(theta_deg: f64, sens: &[Sensitivity]) -> serde_json::Value {
    use serde_json::{json, Map, Value};
    let mut rel = Map::new();
    let mut abs = Map::new();
    let mut unc = Map::new();
    for s in sens {
        rel.insert(s.key.into(), json!(s.relative));
        abs.insert(s.key.into(), json!(s.dtheta_dp.to_degrees()));
        unc.insert(s.key.into(), json!(default_uncertainty(s.key)));
    }
    let sigma = Model::theta_sigma(sens, default_uncertainty).to_degrees();
    json!({
        "status": "ok",
        "theta_deg": theta_deg,
        "relative": Value::Object(rel),
        "dtheta_deg_per_unit": Value::Object(abs),
        "uncertainty": Value::Object(unc),
        "sigma_theta_deg": sigma,
    })
}

/// A design map's CSV header, `KEYX,KEYY,<out>,status` (`dea map` and the
/// page's map export).
pub fn map_header(x_key: &str, y_key: &str, out: MapOut) -> String {
    format!("{x_key},{y_key},{},status\n", out.key())
}

/// Appends one map cell's CSV row: the two values, the output (empty
/// unless the cell has one) and the status (`ok`, `no_equilibrium`,
/// `no_limit`, `invalid:KEY`).
pub fn push_map_row(csv: &mut String, c: &Cell) {
    let _ = write!(csv, "{},{},", c.x, c.y);
    if let Some(v) = c.value {
        let _ = write!(csv, "{v}");
    }
    let _ = writeln!(csv, ",{}", c.status.text());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Scene};
    use crate::numerics::solver::Options;

    #[test]
    fn sweep_rows_past_breakdown_say_so() {
        // The limits scene at Table 2 breaks down near 9.8 kV, before the
        // fold (20 kV): rows past it are equilibria of the model, and the
        // status must not call them `ok`.
        let m = Params::default().model(Scene::LIMITS).unwrap();
        let csv = sweep_csv(&m.sweep(0.0, 15.0, 61, &Options::default()));
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
        let (ratio, status) = (col("field_over_breakdown"), col("status"));
        let (mut ok, mut past) = (0, 0);
        for line in lines {
            let row: Vec<&str> = line.split(',').collect();
            let r: f64 = row[ratio].parse().unwrap();
            let want = if r >= 1.0 { "breakdown" } else { "ok" };
            assert_eq!(row[status], want, "{line}");
            if r >= 1.0 {
                past += 1;
            } else {
                ok += 1;
            }
        }
        assert!(ok > 0 && past > 0, "{ok} ok rows, {past} past breakdown");
    }

    #[test]
    fn map_rows_say_each_status() {
        use crate::design::map::cell;
        let base = Params {
            v_kv: 8.0,
            ..Params::default()
        };
        let o = Options::default();
        let at = |x: f64, y: f64| {
            let mut csv = String::new();
            let c = cell(
                &base,
                Scene::SI,
                MapOut::ThetaDeg,
                ("h_a0", x),
                ("h_p0", y),
                &o,
            );
            push_map_row(&mut csv, &c);
            (csv, c)
        };
        assert_eq!(
            map_header("h_a0", "h_p0", MapOut::LimitKv),
            "h_a0,h_p0,limit_kV,status\n"
        );
        // A solved cell: its value in shortest round-trip form.
        let (row, c) = at(1.0, 0.1);
        assert_eq!(row, format!("1,0.1,{},ok\n", c.value.unwrap()));
        // Past pull-in at 8 kV with so thin an active layer: no value.
        assert_eq!(at(0.1, 0.1).0, "0.1,0.1,,no_equilibrium\n");
        // Out of h_a0's range: named.
        assert_eq!(at(0.0001, 0.1).0, "0.0001,0.1,,invalid:h_a0\n");
    }

    #[test]
    fn sweep_rows_and_header() {
        let m = Params::default().model(Scene::SI).unwrap();
        let csv = sweep_csv(&m.sweep(0.0, 25.0, 6, &Options::default()));
        assert_eq!(sweep_header(&Scene::SI), SWEEP_HEADER);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], SWEEP_HEADER);
        assert_eq!(lines.len(), 7);
        assert!(lines[1].starts_with("0,0,1,0,0,0,0,0,ok"));
        assert_eq!(lines[6], "25,,,,,,,,no_equilibrium");
        assert!(lines.iter().all(|l| l.split(',').count() == 9));
    }

    #[test]
    fn energy_columns_follow_the_scene() {
        let m = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Electric,
            ]))
            .unwrap();
        let c = crate::analysis::curves::energy_curves(&m, 5.0, 1.0, 5, None);
        let csv = energy_csv(&c);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "theta_deg,dU_strain_J,dU_electric_J,dU_total_J");
        assert_eq!(lines.len(), 6);
        assert!(lines[1].starts_with("0,0,0,0"));
    }
}
