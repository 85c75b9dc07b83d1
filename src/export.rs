//! CSV exports with a header row whose column names carry the units. The
//! CLI's `dea sweep` and the browser's download buttons write the same text.

use std::fmt::Write;

use crate::model::Sweep;
use crate::plot::energy::EnergyCurves;

/// Header of [`sweep_csv`].
pub const SWEEP_HEADER: &str =
    "V_kV,theta_deg,lambda1,U_strain_J,U_electric_J,U_bending_J,U_total_J,field_V_per_m,status";

/// One row per voltage of a sweep. Points past the end of the branch have
/// empty values and status `no_equilibrium`; a disabled effect's column is
/// empty. Numbers are in shortest round-trip form.
pub fn sweep_csv(sweep: &Sweep) -> String {
    let mut out = String::with_capacity(64 + 160 * sweep.points.len());
    out.push_str(SWEEP_HEADER);
    out.push('\n');
    let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    for (v, p) in &sweep.points {
        // Writing to a String cannot fail.
        let _ = match p {
            Some(s) => writeln!(
                out,
                "{v},{},{},{},{},{},{},{},ok",
                s.theta_deg,
                s.lambda1,
                opt(s.u_strain_j),
                opt(s.u_electric_j),
                opt(s.u_bending_j),
                s.u_total_j,
                s.field_v_per_m
            ),
            None => writeln!(out, "{v},,,,,,,,no_equilibrium"),
        };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Scene};
    use crate::solver::Options;

    #[test]
    fn sweep_rows_and_header() {
        let m = Params::default().model(Scene::default()).unwrap();
        let csv = sweep_csv(&m.sweep(0.0, 25.0, 6, &Options::default()));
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
        let c = EnergyCurves::compute(&m, 1.0, 5, None);
        let csv = energy_csv(&c);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "theta_deg,dU_strain_J,dU_electric_J,dU_total_J");
        assert_eq!(lines.len(), 6);
        assert!(lines[1].starts_with("0,0,0,0"));
    }
}
