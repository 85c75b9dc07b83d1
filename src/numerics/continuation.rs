//! Pseudo-arclength continuation (Keller) of a curve in 3-D, with no
//! knowledge of what the curve is: the solutions of G(z) = 0, two
//! equations in three unknowns ([`System`]).
//!
//! **Predictor–corrector.** Each step predicts along the unit tangent t
//! (the cross product of the two rows of ∂G/∂z, which spans its null
//! space: [`tangent`]), z_pred = z + h t, and corrects by Newton on the
//! bordered 3×3 system [G(z); t·(z − z_pred)] = 0 with nalgebra's LU
//! ([`correct`] with [`Extra::Arc`]). A point at an exact value of one
//! coordinate is the same Newton with the third row z_k = value instead
//! ([`Extra::Fix`]). Arclength passes the folds of every coordinate (where
//! the curve turns back in it) where stepping in that coordinate would
//! stop.
//!
//! **Steps** ([`Trace`]). h starts at [`H_START`], grows ×1.5 after a
//! corrector that converged in ≤ 3 iterations, up to [`H_MAX`], and halves
//! when Newton fails ([`NEWTON_MAX`] iterations, a step > 0.5, a point the
//! system cannot evaluate, a singular bordered matrix) or the tangent
//! turns by more than ~37° (t·t′ < 0.8), or the corrected point lies more
//! than 2h from the last, down to [`H_MIN`]. Convergence: |Δz|∞ ≤
//! [`DZ_TOL`]. A trace runs forward from its seed along the seed's
//! tangent, then backward along its opposite; each direction ends where
//! the curve leaves the box (its last point then on the edge), closes on
//! the seed, stalls (h < H_MIN) or reaches [`MAX_POINTS`].
//!
//! The coordinates z are the system's own: scale them so that a step of
//! 0.05 is small on the curve and the box is [0, 1] in each bounded one.
//!
//! Source: Keller, *Lectures on numerical methods in bifurcation
//! problems* (Tata Institute, 1987), for pseudo-arclength continuation.
//! The step rule is a plain grow-or-halve one; Allgower & Georg,
//! *Introduction to numerical continuation methods* (SIAM, 2003), ch. 6,
//! give refined ones.

use nalgebra::{Matrix3, RowVector3, Vector3};

/// The first scaled step of each direction.
pub const H_START: f64 = 0.02;
/// The largest scaled step.
pub const H_MAX: f64 = 0.05;
/// Below this step a direction has stalled and ends.
pub const H_MIN: f64 = 1e-6;
/// Newton iterations of one corrector.
pub const NEWTON_MAX: u32 = 15;
/// A corrector has converged when its Newton step is this small (|Δz|∞).
pub const DZ_TOL: f64 = 1e-10;
/// Most points per direction of one trace.
pub const MAX_POINTS: usize = 4000;

/// G and ∂G/∂z at one point, with what the system keeps of it (`data`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local<D> {
    /// G(z).
    pub g: [f64; 2],
    /// ∂G_i/∂z_j.
    pub jac: [[f64; 3]; 2],
    pub data: D,
}

/// Two equations in three unknowns, G(z) = 0: a curve.
///
/// ```
/// use dea::numerics::continuation::{Local, System, Trace, UnitBox};
/// use nalgebra::Vector3;
///
/// /// The unit circle in the plane z₂ = 0.
/// struct Circle;
///
/// impl System for Circle {
///     type Data = ();
///     fn eval(&self, z: &Vector3<f64>) -> Option<Local<()>> {
///         Some(Local {
///             g: [z.norm_squared() - 1.0, z[2]],
///             jac: [[2.0 * z[0], 2.0 * z[1], 2.0 * z[2]], [0.0, 0.0, 1.0]],
///             data: (),
///         })
///     }
/// }
///
/// let z0 = Vector3::new(1.0, 0.0, 0.0);
/// let e0 = Circle.eval(&z0).unwrap();
/// let mut trace = Trace::new(Circle, z0, e0, UnitBox(&[]), 0);
/// while trace.advance() {}
/// assert!(trace.closed());
/// ```
pub trait System {
    /// What a traced point keeps besides z (for a caller's own use).
    type Data: Clone + std::fmt::Debug;

    /// G and ∂G/∂z at z; None where the system cannot be evaluated there.
    fn eval(&self, z: &Vector3<f64>) -> Option<Local<Self::Data>>;
}

/// The third row of the bordered system.
#[derive(Clone, Copy, Debug)]
pub enum Extra {
    /// t·(z − z_pred) = 0: the hyperplane through the prediction.
    Arc {
        t: Vector3<f64>,
        z_pred: Vector3<f64>,
    },
    /// z_k = value.
    Fix { k: usize, value: f64 },
}

/// The rows of ∂G/∂z.
fn rows<D>(e: &Local<D>) -> [RowVector3<f64>; 2] {
    std::array::from_fn(|i| RowVector3::from_fn(|_, j| e.jac[i][j]))
}

/// The unit tangent at a point (the null vector of ∂G/∂z, oriented as
/// row 1 × row 2); None where the rows are parallel.
pub fn tangent<D>(e: &Local<D>) -> Option<Vector3<f64>> {
    let [r1, r2] = rows(e);
    let t = r1.transpose().cross(&r2.transpose());
    let n = t.norm();
    (n > 0.0 && n.is_finite()).then(|| t / n)
}

/// A converged corrector: the point, its evaluation, the Newton
/// iterations it took.
pub type Corrected<D> = (Vector3<f64>, Local<D>, u32);

/// Newton on [G; extra] from z0; Err(iterations spent) when it fails (see
/// the module doc).
pub fn correct<S: System>(
    sys: &S,
    z0: Vector3<f64>,
    extra: Extra,
) -> Result<Corrected<S::Data>, u32> {
    let mut z = z0;
    for it in 1..=NEWTON_MAX {
        let Some(e) = sys.eval(&z) else {
            return Err(it);
        };
        let [r1, r2] = rows(&e);
        let (r3, c) = match extra {
            Extra::Arc { t, z_pred } => (t.transpose(), t.dot(&(z - z_pred))),
            Extra::Fix { k, value } => {
                let mut r = RowVector3::zeros();
                r[k] = 1.0;
                (r, z[k] - value)
            }
        };
        let a = Matrix3::from_rows(&[r1, r2, r3]);
        let Some(dz) = a.lu().solve(&Vector3::new(e.g[0], e.g[1], c)) else {
            return Err(it);
        };
        let step = dz.amax();
        if !step.is_finite() || step > 0.5 {
            return Err(it);
        }
        z -= dz;
        if step <= DZ_TOL {
            let e = sys.eval(&z).ok_or(it)?;
            return Ok((z, e, it));
        }
    }
    Err(NEWTON_MAX)
}

/// The box a trace must stay in: coordinates `ks` in [0, 1].
#[derive(Clone, Copy, Debug)]
pub struct UnitBox(pub &'static [usize]);

impl UnitBox {
    /// The edge crossed by z, as the constraint that puts a point on it.
    fn edge(&self, z: &Vector3<f64>) -> Option<Extra> {
        self.0.iter().find_map(|&k| {
            if z[k] < 0.0 {
                Some(Extra::Fix { k, value: 0.0 })
            } else if z[k] > 1.0 {
                Some(Extra::Fix { k, value: 1.0 })
            } else {
                None
            }
        })
    }
}

/// A curve being traced, one continuation step at a time
/// ([`Trace::advance`]): forward from the seed along its tangent, then
/// backward.
#[derive(Clone, Debug)]
pub struct Trace<S: System> {
    sys: S,
    inside: UnitBox,
    /// The seed and its evaluation.
    seed: (Vector3<f64>, Local<S::Data>),
    t0: Option<Vector3<f64>>,
    fwd: Vec<(Vector3<f64>, Local<S::Data>)>,
    back: Vec<(Vector3<f64>, Local<S::Data>)>,
    /// 0: forward, 1: backward, 2: finished.
    dir: u8,
    z: Vector3<f64>,
    t: Vector3<f64>,
    h: f64,
    closed: bool,
    iterations: u32,
    steps: u32,
}

impl<S: System> Trace<S> {
    /// A trace of `sys` from the seed z0 (a point on the curve, `e0` its
    /// evaluation, found in `seed_iterations` Newton iterations), kept
    /// inside `inside`. A seed with no tangent gives a trace of the seed
    /// alone.
    pub fn new(
        sys: S,
        z0: Vector3<f64>,
        e0: Local<S::Data>,
        inside: UnitBox,
        seed_iterations: u32,
    ) -> Trace<S> {
        let t0 = tangent(&e0);
        Trace {
            sys,
            inside,
            seed: (z0, e0),
            t0,
            fwd: Vec::new(),
            back: Vec::new(),
            dir: if t0.is_some() { 0 } else { 2 },
            z: z0,
            t: t0.unwrap_or_else(Vector3::zeros),
            h: H_START,
            closed: false,
            iterations: seed_iterations,
            steps: 0,
        }
    }

    /// Ends the current direction.
    fn turn(&mut self) {
        if self.dir == 0 && !self.closed {
            self.dir = 1;
            self.z = self.seed.0;
            self.t = -self.t0.expect("a direction was followed");
            self.h = H_START;
        } else {
            self.dir = 2;
        }
    }

    /// One predictor–corrector attempt (accepted or not); false when the
    /// curve is finished.
    pub fn advance(&mut self) -> bool {
        if self.dir == 2 {
            return false;
        }
        let len = if self.dir == 0 {
            self.fwd.len()
        } else {
            self.back.len()
        };
        if self.h < H_MIN || len >= MAX_POINTS {
            self.turn();
            return self.dir != 2;
        }
        let (z, t, h) = (self.z, self.t, self.h);
        let z_pred = z + t * h;
        let (zn, en, it) = match correct(&self.sys, z_pred, Extra::Arc { t, z_pred }) {
            Ok(v) => v,
            Err(it) => {
                self.iterations += it;
                self.h *= 0.5;
                return true;
            }
        };
        self.iterations += it;
        let Some(mut tn) = tangent(&en) else {
            self.h *= 0.5;
            return true;
        };
        if tn.dot(&t) < 0.0 {
            tn = -tn;
        }
        if tn.dot(&t) < 0.8 || (zn - z).norm() > 2.0 * h {
            self.h *= 0.5;
            return true;
        }
        let out = if self.dir == 0 {
            &mut self.fwd
        } else {
            &mut self.back
        };
        if let Some(edge) = self.inside.edge(&zn) {
            // Out of the box: end on its edge, from the last point inside.
            if let Ok((ze, ee, it)) = correct(&self.sys, z, edge) {
                self.iterations += it;
                out.push((ze, ee));
            }
            self.turn();
            return self.dir != 2;
        }
        self.steps += 1;
        // Closed: back near the start, heading the same way.
        let t0 = self.t0.expect("a direction was followed");
        if self.dir == 0 && out.len() > 4 && (zn - self.seed.0).norm() < h && tn.dot(&t0) > 0.5 {
            out.push(self.seed.clone());
            self.closed = true;
            self.dir = 2;
            return false;
        }
        out.push((zn, en));
        (self.z, self.t) = (zn, tn);
        if it <= 3 {
            self.h = (1.5 * h).min(H_MAX);
        }
        true
    }

    /// The points in continuation order: the backward ones from the far
    /// end, the seed, the forward ones (a closed curve ends on its seed).
    pub fn points(&self) -> impl Iterator<Item = &(Vector3<f64>, Local<S::Data>)> {
        self.back
            .iter()
            .rev()
            .chain(std::iter::once(&self.seed))
            .chain(self.fwd.iter())
    }

    /// The system traced.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// Whether it closed on its seed.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Newton iterations of all its correctors (the seed's included).
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// Continuation steps accepted.
    pub fn steps(&self) -> u32 {
        self.steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The sphere |z|² = 4 cut by the cylinder (z₀ − ½)² + z₁² = 1, that
    /// cannot be evaluated past z₀ = `wall`. The cylinder lies inside the
    /// sphere (its farthest point from the axis is at 1.5 < 2), so the cut
    /// is two smooth closed curves, the upper one
    /// z(φ) = (½ + cos φ, sin φ, √(2.75 − cos φ)) ([`on_curve`]).
    #[derive(Clone, Debug)]
    struct SphereCylinder {
        wall: f64,
    }

    impl System for SphereCylinder {
        type Data = ();
        fn eval(&self, z: &Vector3<f64>) -> Option<Local<()>> {
            let (x, y, w) = (z[0], z[1], z[2]);
            (x <= self.wall).then_some(Local {
                g: [x * x + y * y + w * w - 4.0, (x - 0.5).powi(2) + y * y - 1.0],
                jac: [[2.0 * x, 2.0 * y, 2.0 * w], [2.0 * (x - 0.5), 2.0 * y, 0.0]],
                data: (),
            })
        }
    }

    const OPEN: SphereCylinder = SphereCylinder {
        wall: f64::INFINITY,
    };

    fn on_curve(phi: f64) -> Vector3<f64> {
        Vector3::new(0.5 + phi.cos(), phi.sin(), (2.75 - phi.cos()).sqrt())
    }

    /// The angle of a point round the cylinder's axis.
    fn phi_of(z: &Vector3<f64>) -> f64 {
        z[1].atan2(z[0] - 0.5)
    }

    /// |G|∞ of a point: its distance to the curve, to first order.
    fn residual<S: System>(sys: &S, z: &Vector3<f64>) -> f64 {
        let g = sys.eval(z).expect("evaluable").g;
        g[0].abs().max(g[1].abs())
    }

    /// A point counts as on the curve: G is rounded at a few ulps of its
    /// terms (≤ 4, ulp 8.9·10⁻¹⁶), and the corrector's last Newton step
    /// (≤ DZ_TOL) leaves, the Jacobian being exact and Newton quadratic,
    /// an error of order DZ_TOL², far below that.
    const ON_CURVE: f64 = 1e-14;

    fn seeded<S: System>(sys: S, z0: Vector3<f64>, inside: UnitBox) -> Trace<S> {
        let e0 = sys.eval(&z0).expect("a seed the system evaluates");
        Trace::new(sys, z0, e0, inside, 0)
    }

    fn run<S: System>(mut tr: Trace<S>) -> Trace<S> {
        while tr.advance() {}
        tr
    }

    #[test]
    fn the_tangent_is_the_null_vector_of_the_residuals_finite_differences() {
        let sys = OPEN;
        for phi in [0.0, 0.3, 1.0, 2.0, 3.0, 4.5] {
            let z = on_curve(phi);
            let t = tangent(&sys.eval(&z).unwrap()).unwrap();
            // Central differences of G alone (no Jacobian): G is quadratic,
            // so they have no truncation error; G's rounding (~2·10⁻¹⁵)
            // over 2ε = 2·10⁻⁶ gives ~10⁻⁹ in each entry, against entries
            // of order 1–4.
            let eps = 1e-6;
            let g = |z: Vector3<f64>| sys.eval(&z).unwrap().g;
            let col = |j: usize| {
                let dz = Vector3::from_fn(|i, _| if i == j { eps } else { 0.0 });
                let (a, b) = (g(z + dz), g(z - dz));
                [(a[0] - b[0]) / (2.0 * eps), (a[1] - b[1]) / (2.0 * eps)]
            };
            let cols = [col(0), col(1), col(2)];
            let fd = Local {
                g: g(z),
                jac: std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i])),
                data: (),
            };
            let t_fd = tangent(&fd).unwrap();
            assert!((t - t_fd).amax() < 1e-8, "φ = {phi}: {t} vs {t_fd}");
            // G does not change along t, to first order: the directional
            // central difference is ~10⁻⁹ by the same rounding.
            let (a, b) = (g(z + t * eps), g(z - t * eps));
            let dg = [(a[0] - b[0]) / (2.0 * eps), (a[1] - b[1]) / (2.0 * eps)];
            assert!(dg[0].abs() < 1e-8 && dg[1].abs() < 1e-8, "{dg:?}");
            // And it is the curve's own direction dz/dφ, normalised (rounding
            // of a normalised 3-vector: 10⁻¹⁵), oriented as row 1 × row 2:
            // towards increasing φ.
            let d = Vector3::new(-phi.sin(), phi.cos(), phi.sin() / (2.0 * z[2]));
            assert!((t - d.normalize()).amax() < 1e-15, "φ = {phi}");
        }
    }

    #[test]
    fn the_corrector_lands_on_the_curve_on_its_extra_equation() {
        let sys = OPEN;
        // Fix: z₀ = 1 from a point 0.1 off in every coordinate; the curve's
        // point there is φ = π/3: (1, √3/2, 3/2).
        let start = Vector3::new(1.1, 0.9, 1.4);
        let (z, e, it) = correct(&sys, start, Extra::Fix { k: 0, value: 1.0 }).unwrap();
        assert_eq!(z[0], 1.0);
        let exact = Vector3::new(1.0, 0.75f64.sqrt(), 1.5);
        // Newton's fixed point is the f64 solution to a few ulps (≤ 2).
        assert!((z - exact).amax() < ON_CURVE, "{z}");
        assert!(e.g[0].abs().max(e.g[1].abs()) < ON_CURVE);
        // Quadratic from 0.1: 10⁻², 10⁻⁴, 10⁻⁸, 10⁻¹⁶ and the check.
        assert!(it <= 6, "{it} iterations");

        // Arc: the prediction a step H_MAX along the tangent, corrected
        // onto the curve in the hyperplane through it normal to t.
        let z0 = on_curve(0.3);
        let t = tangent(&sys.eval(&z0).unwrap()).unwrap();
        let z_pred = z0 + t * H_MAX;
        let (z, _, _) = correct(&sys, z_pred, Extra::Arc { t, z_pred }).unwrap();
        assert!(residual(&sys, &z) < ON_CURVE);
        // t·(z − z_pred) is the third equation, solved to DZ_TOL.
        assert!(t.dot(&(z - z_pred)).abs() < DZ_TOL);
        // The corrected point lies h²κ/2 off the prediction (κ ~ 1 here).
        assert!((z - z_pred).norm() < H_MAX * H_MAX);

        // On the sphere's equator at z₁ = 0 both rows have no z₂ part and
        // are parallel to e₀: the bordered matrix is singular at once.
        let flat = Vector3::new(2.0, 0.0, 0.0);
        let r = correct(&sys, flat, Extra::Fix { k: 2, value: 0.0 });
        assert_eq!(r.err(), Some(1));
    }

    #[test]
    fn a_closed_curve_is_traced_once_round_through_the_folds_of_each_coordinate() {
        let z0 = on_curve(0.3);
        let tr = run(seeded(OPEN, z0, UnitBox(&[])));
        assert!(tr.closed());
        let pts: Vec<Vector3<f64>> = tr.points().map(|(z, _)| *z).collect();
        assert_eq!(pts.first(), Some(&z0));
        assert_eq!(pts.last(), Some(&z0));
        assert!(pts.iter().all(|z| residual(&OPEN, z) < ON_CURVE));
        // φ rises monotonically once round: stepping along arclength passes
        // the folds of z₀ (φ = 0, π) and z₁ (φ = ±π/2), where stepping in
        // that coordinate would stop.
        let mut wound = 0.0;
        for w in pts.windows(2) {
            let d = (phi_of(&w[1]) - phi_of(&w[0]) + 3.0 * PI).rem_euclid(2.0 * PI) - PI;
            assert!(d > 0.0, "φ turned back");
            wound += d;
        }
        // The sum of the wrapped differences: 2π to their rounding.
        assert!((wound - 2.0 * PI).abs() < 1e-12, "{wound}");
        // The arc is ~6.4 long; steps of up to H_MAX, after three shorter
        // ones from H_START (0.02, 0.03, 0.045), and none halved on this
        // smooth curve: between L/H_MAX and L/H_MAX + 4.
        let len: f64 = (0..100_000)
            .map(|i| {
                let f = |i: i32| on_curve(0.3 + 2.0 * PI * f64::from(i) / 1e5);
                (f(i + 1) - f(i)).norm()
            })
            .sum();
        let steps = f64::from(tr.steps());
        assert!(
            steps >= (len / H_MAX).floor() && steps <= len / H_MAX + 4.0,
            "{steps} steps over {len}"
        );
    }

    #[test]
    fn a_trace_stops_on_the_box_edge_in_each_direction() {
        // z₀ in [0, 1]: the arc φ ∈ [π/3, 2π/3] of the curve, through the
        // fold of z₁ at φ = π/2, from a seed at φ = 5π/12.
        let tr = run(seeded(OPEN, on_curve(5.0 * PI / 12.0), UnitBox(&[0])));
        assert!(!tr.closed());
        let pts: Vec<Vector3<f64>> = tr.points().map(|(z, _)| *z).collect();
        assert!(pts.iter().all(|z| (0.0..=1.0).contains(&z[0])));
        assert!(pts.iter().all(|z| residual(&OPEN, z) < ON_CURVE));
        // Backward (towards lower φ) ends at z₀ = 1, forward at z₀ = 0: the
        // curve's points there are known exactly (see ON_CURVE).
        let (first, last) = (pts[0], pts[pts.len() - 1]);
        let at_1 = Vector3::new(1.0, 0.75f64.sqrt(), 1.5);
        let at_0 = Vector3::new(0.0, 0.75f64.sqrt(), 3.25f64.sqrt());
        assert!((first - at_1).amax() < ON_CURVE, "{first}");
        assert!((last - at_0).amax() < ON_CURVE, "{last}");
        // Through z₁'s fold: up to 1 and down again. The points nearest
        // the fold are within H_MAX/2 of it in φ, so 1 − sin φ ≤ H_MAX²/8.
        let top = pts.iter().map(|z| z[1]).fold(f64::MIN, f64::max);
        assert!(top > 1.0 - H_MAX * H_MAX / 8.0 && top > first[1] + 0.1);
    }

    #[test]
    fn steps_shrink_where_the_tangent_turns_fast() {
        /// The circle of radius `r` about (½, ½, ½) in the plane z₂ = ½.
        #[derive(Clone, Debug)]
        struct Circle {
            r: f64,
        }
        impl System for Circle {
            type Data = ();
            fn eval(&self, z: &Vector3<f64>) -> Option<Local<()>> {
                let d = z - Vector3::repeat(0.5);
                Some(Local {
                    g: [d.norm_squared() - self.r * self.r, d[2]],
                    jac: [[2.0 * d[0], 2.0 * d[1], 2.0 * d[2]], [0.0, 0.0, 1.0]],
                    data: (),
                })
            }
        }
        // r = 0.01, half of H_START: the first steps overshoot the circle.
        let sys = Circle { r: 0.01 };
        let tr = run(seeded(
            sys.clone(),
            Vector3::new(0.51, 0.5, 0.5),
            UnitBox(&[0, 1]),
        ));
        assert!(tr.closed());
        let pts: Vec<Vector3<f64>> = tr.points().map(|(z, _)| *z).collect();
        // A step is refused when the tangents at its ends differ by more
        // than acos 0.8: the chord of an accepted step is at most
        // 2r sin(½ acos 0.8) = 2r √0.1 (the last, to the seed, excepted).
        let bound = 2.0 * sys.r * 0.1f64.sqrt() * (1.0 + 1e-9);
        for w in pts[..pts.len() - 1].windows(2) {
            assert!((w[1] - w[0]).norm() <= bound, "{}", (w[1] - w[0]).norm());
        }
        assert!(pts.iter().all(|z| residual(&sys, z) < ON_CURVE));
        // Once round 2πr: at least 2π / acos 0.8 ≈ 9.8 steps.
        assert!(tr.steps() >= 10);
    }

    #[test]
    fn a_direction_stalls_just_short_of_where_the_system_cannot_be_evaluated() {
        // No box; the system ends at z₀ = 1.2, which the closed curve
        // crosses twice (cos φ = 0.7): both directions creep up to it with
        // halving steps and end once h < H_MIN.
        let sys = SphereCylinder { wall: 1.2 };
        let tr = run(seeded(sys.clone(), on_curve(PI / 2.0), UnitBox(&[])));
        assert!(!tr.closed());
        let pts: Vec<Vector3<f64>> = tr.points().map(|(z, _)| *z).collect();
        assert!(pts
            .iter()
            .all(|z| z[0] <= 1.2 && residual(&sys, z) < ON_CURVE));
        // The step refused last was shorter than 2·H_MIN, and the curve
        // crosses the wall at an angle (|dz₀/ds| ≈ 0.7): each end is within
        // a few H_MIN of it.
        for end in [pts[0], pts[pts.len() - 1]] {
            assert!(1.2 - end[0] < 1e-5, "{end}");
        }
        // Ended by the stall, not by running out of points.
        assert!(pts.len() < MAX_POINTS);
    }
}
