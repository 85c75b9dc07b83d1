//! The teaching panel: Eq. 4, 6, 7, 16 and 17 with the current numbers
//! substituted, so a student can follow one evaluation by hand. Every
//! result shown is the model's; the substituted inputs are the design's.

use leptos::prelude::*;

use crate::ui::erased::memo;

use super::paint::on_screen;
use super::readouts::energy_symbol;
use super::state::Derived;
use crate::analysis::{Solution, State};
use crate::model::effects::bending::Bending;
use crate::model::effects::hyperelastic::Hyperelastic;
use crate::model::kinematics::Kinematics;
use crate::model::params::{BendLength, EPS0};
use crate::model::{Effect as PhysEffect, Model};
use crate::plot::format::{eng, sig};

/// Millimetres, 4 significant figures.
fn mm(x_m: f64) -> String {
    format!("{} mm", sig(x_m * 1e3, 4))
}

fn mpa(x_pa: f64) -> String {
    format!("{} MPa", sig(x_pa * 1e-6, 4))
}

/// The equations shown: number and the formula as printed in the SI.
/// Eq. 6 and Eq. 17 depend on the design ([`formula`]).
const EQS: [(&str, &str); 5] = [
    (
        "Eq. 4",
        "l² − {l_opp + (h_p0 + h_c0) θ} l − ½ h_a0 l_0 θ = 0",
    ),
    (
        "Eq. 6",
        "U_strain = l_0 w_c0 h_a0 Σ C_i (λ1² + λ2² + λ3² − 3)^i",
    ),
    (
        "Eq. 7",
        "U_electric = −½ C V² = −½ ε0 εr l_0 w_c0 λ1² V² / h_a0",
    ),
    ("Eq. 16", "U_bend = ½ K θ² = ½ (Y I_U / L) θ²"),
    ("Eq. 17", "U_total = U_strain + U_electric + U_bend"),
];

/// Equation `i` of [`EQS`] as it holds for model `m`: Eq. 6 with the
/// chosen strain model's W, Eq. 17 summing every energy the scene has
/// (a tip load or weight adds its term), in registry order.
fn formula(i: usize, m: &Model) -> String {
    match EQS[i].0 {
        "Eq. 6" => {
            let (name, w) = m.design.effects.strain.model.formula();
            format!("U_strain = l_0 w_c0 h_a0 W(I1), {name}: {w},  I1 = λ1² + λ2² + λ3²")
        }
        "Eq. 17" => {
            let terms: Vec<&str> = m.scene.energies().map(energy_symbol).collect();
            let sum = if terms.is_empty() {
                "0".to_string()
            } else {
                terms.join(" + ")
            };
            format!("U_total = {sum}")
        }
        _ => EQS[i].1.to_string(),
    }
}

/// The substituted lines of each of [`EQS`] for model `m` at state `st`,
/// one string per equation (lines separated by newlines).
fn substitutions(m: &Model, st: &State) -> Vec<String> {
    let d = &m.design;
    let g = &d.geometry;
    let k = Kinematics::at(g, st.theta_rad);
    let th = st.theta_rad;
    let v = st.v_kv * 1e3;
    let lam = st.lambda1;
    let j = k.i1_minus_3;
    let [c1, c2, c3] = d.yeoh;
    let (big_k, bend_l) = Bending::stiffness(d, st.l_m);
    let off = |u: Option<f64>| u.map_or("off (not in the sum)".to_string(), |u| eng(u, "J", 4));
    vec![
        [
                format!(
                    "l² − {{{} + {} × {} rad}} l − ½ × {} × {} × {} rad = 0",
                    mm(g.l_opp),
                    mm(g.h_b0()),
                    sig(th, 5),
                    mm(g.h_a0),
                    mm(g.l0()),
                    sig(th, 5)
                ),
                format!(
                    "l = {},  λ1 = l / l_0 = {},  λ3 = 1/λ1 = {}",
                    mm(st.l_m),
                    sig(lam, 6),
                    sig(1.0 / lam, 6)
                ),
        ]
        .join("\n"),
        [
                format!("I1 − 3 = λ1² + 1 + λ3² − 3 = {}", sig(j, 5)),
                match d.effects.strain.model {
                    // The SI's model, with its constants substituted.
                    Hyperelastic::Yeoh => format!(
                        "U_strain = {} × {} × {} × ({} × {} + ({}) × ({})² + {} × ({})³)",
                        mm(g.l0()),
                        mm(g.w_c0),
                        mm(g.h_a0),
                        mpa(c1),
                        sig(j, 4),
                        mpa(c2),
                        sig(j, 4),
                        mpa(c3),
                        sig(j, 4)
                    ),
                    other => format!(
                        "U_strain = {} × {} × {} × W({}), W of the {} model",
                        mm(g.l0()),
                        mm(g.w_c0),
                        mm(g.h_a0),
                        sig(j, 4),
                        other.formula().0
                    ),
                },
                format!("U_strain = {}", off(st.energy(PhysEffect::Strain))),
        ]
        .join("\n"),
        [
                format!(
                    "C = {} F/m × {} × {} × {} × {}² / {} = {}",
                    sig(EPS0, 3),
                    sig(d.eps_r, 4),
                    mm(g.l0()),
                    mm(g.w_c0),
                    sig(lam, 6),
                    mm(g.h_a0),
                    eng(st.capacitance_f, "F", 4)
                ),
                format!(
                    "U_electric = −½ × {} × ({} kV)² = {}",
                    eng(st.capacitance_f, "F", 4),
                    sig(v * 1e-3, 4),
                    off(st.energy(PhysEffect::Electric))
                ),
        ]
        .join("\n"),
        [
                format!(
                    "I_U = {} mm⁴ (Eq. 8–15),  L = {} ({})",
                    sig(d.section.inertia_u * 1e12, 4),
                    mm(bend_l),
                    match d.bend_len {
                        BendLength::Deformed => "l(θ), as printed",
                        BendLength::Opp => "l_opp",
                    }
                ),
                format!(
                    "K = {} × {} mm⁴ / {} = {} N·m/rad",
                    mpa(d.y),
                    sig(d.section.inertia_u * 1e12, 4),
                    mm(bend_l),
                    sig(big_k, 4)
                ),
                format!(
                    "U_bend = ½ × {} × ({} rad)² = {}",
                    sig(big_k, 4),
                    sig(th, 5),
                    off(st.energy(PhysEffect::Bending))
                ),
        ]
        .join("\n"),
        [
                {
                    // Every energy of the scene, negative ones in
                    // parentheses: the sum shown is the sum the model makes.
                    let terms: Vec<String> = m
                        .scene
                        .energies()
                        .map(|e| {
                            let u = st.energy(e).unwrap_or(0.0);
                            let t = eng(u, "J", 4);
                            if u < 0.0 {
                                format!("({t})")
                            } else {
                                t
                            }
                        })
                        .collect();
                    let sum = if terms.is_empty() { "0".to_string() } else { terms.join(" + ") };
                    format!("U_total = {sum} = {}", eng(st.u_total_j, "J", 4))
                },
                format!(
                    "at the minimum (Eq. 18): dU/dθ = {} J/rad (scale {} J/rad), d²U/dθ² = {} J/rad² > 0",
                    sig(st.residual, 2),
                    sig(st.residual_scale, 2),
                    sig(st.stiffness, 3)
                ),
        ]
        .join("\n"),
    ]
}

/// Eq. 4, 6, 7, 16, 17 with the current numbers. The blocks are built
/// once; only their text changes as the design does (no DOM rebuilding
/// while a slider is dragged).
#[component]
pub fn TeachingPanel() -> impl IntoView {
    let derived = expect_context::<Derived>();
    let section = NodeRef::<leptos::html::Section>::new();
    let visible = on_screen(section);
    // Substituted lines, or why there are none. Off screen nothing is
    // tracked or formatted; the lines catch up when the panel scrolls in.
    let lines = memo(move |prev: Option<&Result<Vec<String>, String>>| {
        if !visible.get() {
            return prev
                .cloned()
                .unwrap_or_else(|| Ok(vec![String::new(); EQS.len()]));
        }
        let m = derived.model.get();
        derived.solution.with(|s| match (m, s) {
            (Ok(m), Ok(Solution::Ok(st))) => Ok(substitutions(&m, st)),
            (_, Ok(Solution::NoEquilibrium { end, .. })) => {
                Err(format!("No equilibrium to substitute: {}.", end.describe()))
            }
            (Err(e), _) => Err(format!("The design is invalid: {e}")),
            (_, Err(e)) => Err(format!("The design is invalid: {e}")),
        })
    });
    let blocks = EQS
        .iter()
        .enumerate()
        .map(|(i, (eq, printed))| {
            let text = move || lines.with(|l| l.as_ref().map(|l| l[i].clone()).unwrap_or_default());
            // The formula for this design (a scene's terms, a strain model).
            let shown = move || {
                derived.model.with(|m| {
                    m.as_ref()
                        .map_or_else(|_| printed.to_string(), |m| formula(i, m))
                })
            };
            view! {
                <div class="eq">
                    <h3>{*eq}</h3>
                    <p class="formula" data-testid=format!("formula-{}", &eq[4..])>{move || shown()}</p>
                    <p class="subst" data-testid=format!("eq-{}", &eq[4..])>{move || text()}</p>
                </div>
            }
        })
        .collect_view();
    let message = move || lines.with(|l| l.as_ref().err().cloned());
    // Where this design's branch ends, from the θ–V curve (V-independent,
    // so this text does not change while V is dragged).
    let snap_line = move || {
        derived.curve.with(|c| match c.as_ref().and_then(|c| c.value.end) {
            Some((v, t)) => format!(
                "This design: the stable branch ends at {} kV, θ = {}°; above that voltage there is no stable equilibrium on it.",
                sig(v, 4),
                sig(t, 4)
            ),
            None => "This design: no pull-in within the θ–V chart's range (raise V_max to look further).".to_string(),
        })
    };
    view! {
        <section class="teach" aria-labelledby="teach-h" data-testid="teaching" node_ref=section>
            <h2 id="teach-h">"The model, step by step"</h2>
            <p class="hint">
                "Supplementary Note 1 evaluated at the current equilibrium θ. "
                "Lengths in mm, moduli in MPa; results straight from the model."
            </p>
            <div class="eq snap" data-testid="teach-snap">
                <h3>"Pull-in and snap-through"</h3>
                <p>
                    "Raising V deepens the electric term's pull, and the minimum of U_total moves to a larger θ. "
                    "The film then stretches and thins, which strengthens the field further, so the restoring "
                    "terms fall behind. At the pull-in voltage the minimum merges with a maximum and vanishes: "
                    "past it the equilibrium is unstable, and the actuator snaps through to a much larger bend "
                    "(in the real device, until the layers touch or the elastomer breaks down). The θ–V chart "
                    "ends there, and the energy chart shows the total losing its dip."
                </p>
                <p data-testid="teach-snap-design">{move || snap_line()}</p>
            </div>
            <p class="status warn" hidden=move || message().is_none()>
                {move || message().unwrap_or_default()}
            </p>
            <div class="eqs" hidden=move || message().is_some()>
                {blocks}
            </div>
        </section>
    }
}
