//! The resumable steppers behind `fit`, `optimize` and the boundary
//! tracer (the page runs them in time slices) give the one-shot
//! results bit for bit.
//!
//! Two checks:
//! * **Against the code before the steppers.** The one-shot functions are
//!   now loops over the steppers; their results are compared, bit for
//!   bit, with digests recorded from the one-shot implementations at
//!   commit ec3e14d (before the steppers). The digest is FNV-1a of the
//!   result's `Debug` text: Rust prints every f64 as the shortest text
//!   that reads back to the same bits, so equal digests mean equal bits in
//!   every field (values, standard errors, covariance, residuals, path,
//!   curve points, counters). They are digests of this platform's libm
//!   (x86_64 Linux glibc); a deliberate change of the model changes them,
//!   and the failure prints the new digest to record. The printed designs
//!   are rewritten in the form of then ([`legacy`]).
//! * **Slicing does not matter.** Driving a stepper through arbitrary
//!   interruptions (a clone taken mid-run and finished separately) gives
//!   the same result as the one-shot function.

use dea::analysis::Solution;
use dea::design::boundary::{map_boundaries, trace_v, BoundaryTracer, Kind};
use dea::design::fit::{fit, FitOptions, Fitter, Point};
use dea::design::map::Axis;
use dea::design::optimize::{optimize, OptimizeOptions, Optimizer};
use dea::model::{Params, Scene};
use dea::numerics::solver::Options;

/// Settings and choices the registry had when the digests were recorded,
/// in registry order: the strain models' four (mu, c10, c01, Jm), F_tip,
/// rho_e, rho_opp, h_opp, E_b, E_b_exp; `model` and `medium`.
const LEGACY_SETTINGS: usize = 10;
const LEGACY_CHOICES: usize = 2;

/// `text` as the code at ec3e14d printed it: then a design's effect
/// settings were a list of numbers (`fx: […]`, users' units, registry
/// order) and its choices a list of option indices (`cx: […]`); now they
/// are typed, one struct per effect (`effects: EffectInputs { strain:
/// Input { mu: …, model: Yeoh }, … }`). Every printed `effects: {…}` is
/// rewritten as the two lists, cut to the first [`LEGACY_SETTINGS`] /
/// [`LEGACY_CHOICES`] entries: effects added since (the dynamics: inertia,
/// drag, viscoelastic, supply) come after those, at their defaults, and
/// no fit, optimisation or boundary here varies them. The numbers are
/// printed by the same `Debug` of f64 (the shortest text that reads back
/// to the same bits) in the same order, so the rewritten text is what the
/// code printed then if and only if every number is the same.
fn legacy(text: &str) -> String {
    const TAG: &str = "effects: EffectInputs { ";
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(TAG) {
        out.push_str(&rest[..i]);
        // The block's end: its closing brace at depth 0.
        let body = &rest[i + TAG.len() - 2..];
        let mut depth = 0;
        let end = body
            .char_indices()
            .find_map(|(k, c)| {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                (depth == 0).then_some(k)
            })
            .expect("a closed block");
        let (mut fx, mut cx) = (Vec::new(), Vec::new());
        for field in body[1..end].split([',', '{', '}']) {
            let Some((_, value)) = field.split_once(": ") else {
                continue;
            };
            let value = value.trim();
            if value == "Input" || value == "NoSettings" {
                // An effect's struct (its fields follow) or one with none.
            } else if value.parse::<f64>().is_ok() {
                fx.push(value.to_string());
            } else if !value.is_empty() {
                cx.push(option_index(cx.len(), value).to_string());
            }
        }
        fx.truncate(LEGACY_SETTINGS);
        cx.truncate(LEGACY_CHOICES);
        out.push_str(&format!("fx: [{}], cx: [{}]", fx.join(", "), cx.join(", ")));
        rest = &body[end + 1..];
    }
    out.push_str(rest);
    out
}

/// The option index of the `k`-th choice's variant `variant` (`NeoHookean`
/// is the option `neo_hookean`).
fn option_index(k: usize, variant: &str) -> usize {
    let mut snake = String::new();
    for (i, c) in variant.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            snake.push('_');
        }
        snake.extend(c.to_lowercase());
    }
    let c = &dea::model::params::CHOICES[k];
    c.options
        .iter()
        .position(|o| o.0 == snake)
        .unwrap_or_else(|| panic!("{}: no option {variant}", c.key))
}

fn fnv(s: &str) -> u64 {
    let s = &legacy(s);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn digest<T: std::fmt::Debug>(x: &T) -> u64 {
    fnv(&format!("{x:?}"))
}

fn axis(key: &str, from: f64, to: f64, n: usize) -> Axis {
    Axis::parse(&format!("{key}:{from}:{to}:{n}")).unwrap()
}

fn design(pairs: &[(&str, f64)]) -> Params {
    let mut p = Params::default();
    for &(k, v) in pairs {
        p.set(k, v).unwrap();
    }
    p
}

/// θ of `truth` at `vs` (deg), optionally perturbed by `noise`·sin(i) with σ.
fn synthetic(truth: &Params, vs: &[f64], noise: f64) -> Vec<Point> {
    let m = truth.model(Scene::SI).unwrap();
    vs.iter()
        .enumerate()
        .map(|(i, &v)| match m.solve(v, &Options::default()) {
            Solution::Ok(s) => Point {
                line: i + 2,
                v_kv: v,
                theta_deg: s.theta_deg + noise * (i as f64).sin(),
                sigma_deg: (noise > 0.0).then_some(noise),
            },
            _ => panic!("no equilibrium at {v} kV"),
        })
        .collect()
}

struct FitCase {
    name: &'static str,
    start: Params,
    keys: &'static [&'static str],
    data: Vec<Point>,
    fo: FitOptions,
    /// Digest of `fit(...)` (Ok or Err) at ec3e14d.
    want: u64,
}

fn fit_cases() -> Vec<FitCase> {
    let t = design(&[("c1", 0.016), ("Y", 0.3)]);
    let vs8 = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
    let t3 = design(&[("c1", 0.016), ("Y", 0.3), ("eps_r", 3.5)]);
    let vs16 = [2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0];
    // The page's long fit: a 301-point `dea sweep` of c1 = 0.016, Y = 0.3,
    // eps_r = 3 over 0.1…15 kV, three keys.
    let tl = design(&[("c1", 0.016), ("Y", 0.3), ("eps_r", 3.0)]);
    let vs301: Vec<f64> = (0..301)
        .map(|i| 0.1 + (15.0 - 0.1) * f64::from(i) / 300.0)
        .collect();
    let mut past = synthetic(&t, &vs8, 0.0);
    // Past the default design's fold: an error naming the line.
    past[7].v_kv = 40.0;
    let few = FitOptions {
        max_iter: 2,
        ..FitOptions::default()
    };
    vec![
        FitCase {
            name: "exact c1,Y",
            start: Params::default(),
            keys: &["c1", "Y"],
            data: synthetic(&t, &vs8, 0.0),
            fo: FitOptions::default(),
            want: 0x42af_14ad_3f21_ad38,
        },
        FitCase {
            name: "exact eps_r,c1,Y",
            start: Params::default(),
            keys: &["eps_r", "c1", "Y"],
            data: synthetic(&t3, &vs16, 0.0),
            fo: FitOptions::default(),
            want: 0x9a7c_12f5_a299_5558,
        },
        FitCase {
            name: "noisy c1,Y with sigma",
            start: Params::default(),
            keys: &["c1", "Y"],
            data: synthetic(&t, &vs8, 0.2),
            fo: FitOptions::default(),
            want: 0x9b9c_cbfd_98c1_ffc1,
        },
        FitCase {
            name: "301 points c1,c2,Y",
            start: Params::default(),
            keys: &["c1", "c2", "Y"],
            data: synthetic(&tl, &vs301, 0.0),
            fo: FitOptions::default(),
            want: 0xae83_67e9_b453_63cb,
        },
        FitCase {
            name: "max_iter 2",
            start: Params::default(),
            keys: &["c1", "Y"],
            data: synthetic(&t, &vs8, 0.0),
            fo: few,
            want: 0x83cb_1560_b6be_71ae,
        },
        FitCase {
            name: "a point past the fold",
            start: Params::default(),
            keys: &["c1"],
            data: past,
            fo: FitOptions::default(),
            want: 0xde78_0709_5e64_ac5a,
        },
        FitCase {
            name: "unidentifiable pair",
            start: Params::default(),
            keys: &["c1", "eps_r", "Y", "c2", "c3"],
            data: synthetic(&t, &vs8, 0.0),
            fo: FitOptions::default(),
            want: 0xba3c_5e65_edb4_adee,
        },
    ]
}

fn run_fit(c: &FitCase) -> String {
    format!(
        "{:?}",
        fit(
            &c.start,
            Scene::SI,
            c.keys,
            &c.data,
            &Options::default(),
            &c.fo
        )
    )
}

#[test]
fn fit_equals_the_one_shot_fit_before_the_stepper() {
    let mut bad = Vec::new();
    for c in fit_cases() {
        let got = fnv(&run_fit(&c));
        println!("fit {:<24} {got:#018x}", c.name);
        if got != c.want {
            bad.push(c.name);
        }
    }
    assert!(bad.is_empty(), "digests differ: {bad:?}");
}

struct OptCase {
    name: &'static str,
    start: Params,
    scene: Scene,
    keys: &'static [&'static str],
    cap: Option<f64>,
    oo: OptimizeOptions,
    want: u64,
}

fn opt_cases() -> Vec<OptCase> {
    let few = OptimizeOptions {
        max_iter: 3,
        ..OptimizeOptions::default()
    };
    vec![
        OptCase {
            name: "h_a0,h_p0 limits",
            start: Params::default(),
            scene: Scene::LIMITS,
            keys: &["h_a0", "h_p0"],
            cap: None,
            oo: OptimizeOptions::default(),
            want: 0x9548_e96b_1e93_a508,
        },
        OptCase {
            name: "h_a0,h_p0 si (the page's)",
            start: Params::default(),
            scene: Scene::SI,
            keys: &["h_a0", "h_p0"],
            cap: None,
            oo: OptimizeOptions::default(),
            want: 0x9548_e96b_1e93_a508,
        },
        OptCase {
            name: "h_a0 capped at 5 kV",
            start: Params::default(),
            scene: Scene::LIMITS,
            keys: &["h_a0"],
            cap: Some(5.0),
            oo: OptimizeOptions::default(),
            want: 0xc220_dcf3_9f44_95a1,
        },
        OptCase {
            name: "h_a0,h_p0,w_c0 max_iter 3",
            start: design(&[("h_a0", 0.3)]),
            scene: Scene::LIMITS,
            keys: &["h_a0", "h_p0", "w_c0"],
            cap: None,
            oo: few,
            want: 0x119f_8e2f_045c_555f,
        },
        OptCase {
            name: "bad key c2",
            start: Params::default(),
            scene: Scene::LIMITS,
            keys: &["c2"],
            cap: None,
            oo: OptimizeOptions::default(),
            want: 0xe69c_b8f5_ad48_fa5e,
        },
    ]
}

fn run_opt(c: &OptCase) -> String {
    format!(
        "{:?}",
        optimize(&c.start, c.scene, c.keys, c.cap, &Options::default(), &c.oo)
    )
}

#[test]
fn optimize_equals_the_one_shot_optimize_before_the_stepper() {
    let mut bad = Vec::new();
    for c in opt_cases() {
        let got = fnv(&run_opt(&c));
        println!("optimize {:<28} {got:#018x}", c.name);
        if got != c.want {
            bad.push(c.name);
        }
    }
    assert!(bad.is_empty(), "digests differ: {bad:?}");
}

struct MapCase {
    name: &'static str,
    base: Params,
    ax: Axis,
    ay: Axis,
    want: u64,
}

fn map_cases() -> Vec<MapCase> {
    let at = |v: f64, h: f64| {
        let mut p = design(&[("h_a0", h)]);
        p.v_kv = v;
        p
    };
    vec![
        MapCase {
            name: "tests/boundary.rs map",
            base: at(8.0, 0.5),
            ax: axis("h_a0", 0.1, 1.0, 16),
            ay: axis("h_p0", 0.1, 2.0, 16),
            want: 0x9876_ca79_563a_42e6,
        },
        MapCase {
            name: "map.test.mjs V=8 h_a0=0.3",
            base: at(8.0, 0.3),
            ax: axis("h_a0", 0.1, 0.9, 100),
            ay: axis("h_p0", 0.1, 1.0, 100),
            want: 0x56f3_2122_6bd1_0fa7,
        },
        MapCase {
            name: "V=4.25 h_a0=0.3",
            base: at(4.25, 0.3),
            ax: axis("h_a0", 0.1, 0.9, 100),
            ay: axis("h_p0", 0.1, 1.0, 100),
            want: 0x32e6_109b_2b0e_d92e,
        },
        MapCase {
            name: "V=5 h_a0 x Y",
            base: at(5.0, 0.5),
            ax: axis("h_a0", 0.17, 1.5, 100),
            ay: axis("Y", 0.1, 0.8, 100),
            want: 0x2097_b1fc_6370_9588,
        },
    ]
}

#[test]
fn map_boundaries_equal_the_tracer_before_the_seed_stepper() {
    let mut bad = Vec::new();
    for c in map_cases() {
        let mb = map_boundaries(&c.base, Scene::SI, &c.ax, &c.ay, &Options::default());
        let got = digest(&mb);
        println!("map {:<28} {got:#018x}", c.name);
        if got != c.want {
            bad.push(c.name);
        }
    }
    // The V(p) curves of tests/boundary.rs, both kinds, and one with no seed.
    let ax = axis("h_a0", 0.1, 1.0, 10);
    let mut texts = String::new();
    for kind in [Kind::PullIn, Kind::Breakdown] {
        let c = trace_v(
            &Params::default(),
            Scene::SI,
            kind,
            &ax,
            &Options::default(),
        );
        texts += &format!("{c:?}");
    }
    let got = fnv(&texts);
    println!("trace_v h_a0 both kinds         {got:#018x}");
    if got != TRACE_V_WANT {
        bad.push("trace_v");
    }
    assert!(bad.is_empty(), "digests differ: {bad:?}");
}

const TRACE_V_WANT: u64 = 0x5bfd_380e_0d7d_6a01;

/// Drives `step` to the end, cloning the stepper after `cut` steps and
/// finishing the clone instead: what a page that was interrupted there
/// and resumed would get.
fn resumed<S: Clone>(mut s: S, cut: usize, step: impl Fn(&mut S) -> bool) -> (S, usize) {
    let mut n = 0;
    while n < cut && step(&mut s) {
        n += 1;
    }
    let mut r = s.clone();
    drop(s);
    while step(&mut r) {
        n += 1;
    }
    (r, n)
}

#[test]
fn interrupted_steppers_finish_with_the_one_shot_result() {
    let opts = Options::default();
    for c in fit_cases().into_iter().take(3) {
        let want = run_fit(&c);
        let f = Fitter::new(&c.start, Scene::SI, c.keys, &c.data, &opts, &c.fo).unwrap();
        for cut in [0, 1, 7, 50] {
            let (mut r, n) = resumed(f.clone(), cut, Fitter::step);
            assert!(n > 0);
            assert_eq!(
                format!("{:?}", r.take_result().unwrap()),
                want,
                "{}",
                c.name
            );
        }
    }
    for c in opt_cases().into_iter().take(3) {
        let want = run_opt(&c);
        let o = Optimizer::new(&c.start, c.scene, c.keys, c.cap, &opts, &c.oo).unwrap();
        for cut in [0, 1, 5, 40] {
            let (mut r, _) = resumed(o.clone(), cut, Optimizer::step);
            assert_eq!(
                format!("{:?}", r.take_result().unwrap()),
                want,
                "{}",
                c.name
            );
        }
    }
    for c in map_cases().into_iter().take(2) {
        let want = digest(&map_boundaries(&c.base, Scene::SI, &c.ax, &c.ay, &opts));
        let t = BoundaryTracer::new(&c.base, Scene::SI, &c.ax, &c.ay, &opts);
        for cut in [0, 3, 100] {
            let (r, _) = resumed(t.clone(), cut, BoundaryTracer::step);
            assert_eq!(digest(&r.out), want, "{}", c.name);
        }
    }
}
