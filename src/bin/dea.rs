//! `dea`: the actuator model from the command line.
//!
//! ```text
//! dea solve [QUERY]                                  one equilibrium as JSON
//! dea sweep [QUERY] --from KV --to KV --steps N      branch as CSV
//!           [--jobs N] [--hysteresis]                … on N threads; up and back down
//! dea batch [--fields a,b,…] [--jobs N]              one query per stdin line → JSON lines
//! dea params                                         keys, units, ranges, defaults
//! ```
//!
//! QUERY is a share link or its query string (`V=5&h_a0=0.5&bend_len=opp`),
//! read by the same parser as the browser. Missing keys take the defaults.
//! Exit codes: 0 ok / no equilibrium, 2 invalid input.

// In src/bin/dea/ so that cargo does not take it for a binary of its own.
#[path = "dea/accuracy.rs"]
mod accuracy;
#[path = "dea/batch.rs"]
mod batch;
#[path = "dea/fit.rs"]
mod fit;
#[path = "dea/inverse.rs"]
mod inverse;
#[path = "dea/json.rs"]
mod json;
#[path = "dea/map.rs"]
mod map;
#[path = "dea/optimize.rs"]
mod optimize;
#[path = "dea/sensitivity.rs"]
mod sensitivity;
#[path = "dea/table1.rs"]
mod table1;

use std::io::{self, BufWriter, Write};

/// mimalloc, not glibc's malloc: `dea batch --jobs N` frees each chunk's
/// buffers on the writer thread, and glibc's arena lock made two jobs no
/// faster than one (Cargo.toml says more).
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;
use std::process::ExitCode;

use dea::analysis::stability::NoneReason;
use dea::analysis::{Fill, Grid, Limits, Solution, State, SweepCost};
use dea::model::effects::Effect;
use dea::model::energy::{counts, reset_counts};
use dea::model::params::{fmt_num, SPECS};
use dea::model::scene::SCENES;
use dea::model::Model;
use dea::share::{decode, Decoded, LinkState, Notice};
use json::{Obj, Val};
use serde_json::{json, Map, Value};

const USAGE: &str = "usage:
  dea solve [QUERY]                               equilibrium at the query's V, JSON on stdout
  dea sweep [QUERY] --from KV --to KV --steps N   N voltages, both ends included, CSV on stdout
            [--jobs N]                            on N threads (default: the available cores)
            [--hysteresis]                        then back down, following jumps (column `direction`)
  dea batch [--fields a,b,…] [--jobs N]           one QUERY per line on stdin, one `dea solve` object
                                                  per line on stdout, in input order
  dea accuracy [QUERY] [--format json|csv]        every solver method × tolerance: error against the
                                                  double-double reference, evaluations, ns per solve
  dea fit [QUERY] --data FILE.csv --fit KEY,…      fit parameters to measured V_kV,theta_deg[,sigma_deg]
  dea map [QUERY] --x KEY:FROM:TO:N --y KEY:FROM:TO:N [--out theta_deg|limit_kV|field_over_breakdown]
                                                  [--jobs N]  a design map as CSV: KEYX,KEYY,<out>,status
                                                  (without --x/--y: the axes of a link's map=)
  dea inverse 'theta_deg=90&QUERY'                the voltage for a target θ (or tip_mm, blocked_force_mN)
  dea sensitivity [QUERY]                         ∂ln θ/∂ln p for every parameter, and σ_θ
  dea optimize [QUERY] --vary KEY,… [--cap KV]    maximise θ at the limit voltage over the keys
  dea table1 [QUERY]                              the SI's Table 1 (nine cited DEAs) and this design's θ at its limit
  dea params                                      parameter keys, units, ranges and defaults

QUERY: a share link (https://…/?V=5&h_a0=0.4) or its query string (V=5&bend_len=opp).
Exit code 0 for ok and no_equilibrium, 2 for invalid input (batch: for invalid arguments;
an invalid line gives its own `invalid` object with its `line` number and the run goes on).";

/// Largest sweep the CLI runs: 10 million points is ~10 s and ~1 GB of CSV.
const MAX_STEPS: usize = 10_000_000;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("solve") => solve(&args[1..]),
        Some("sweep") => sweep(&args[1..]),
        Some("batch") => batch::run(&args[1..]),
        Some("accuracy") => accuracy::run(&args[1..]),
        Some("fit") => fit::run(&args[1..]),
        Some("map") => map::run(&args[1..]),
        Some("inverse") => inverse::run(&args[1..]),
        Some("sensitivity") => sensitivity::run(&args[1..]),
        Some("optimize") => optimize::run(&args[1..]),
        Some("table1") => table1::run(&args[1..]),
        Some("params") => params(),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// Reads the query; prints non-fatal notices on stderr, fails on bad values.
fn read_query(q: Option<&String>) -> Result<LinkState, Value> {
    decode_query(q.map(String::as_str).unwrap_or(""), |n| {
        eprintln!("dea: warning: {n}")
    })
}

/// Decodes a query: the first bad value or an over-long query is the
/// `invalid` object; other notices (unknown keys) go to `warn`.
pub(crate) fn decode_query(q: &str, mut warn: impl FnMut(&Notice)) -> Result<LinkState, Value> {
    let Decoded { state, notices } = decode(q);
    for n in &notices {
        if let Notice::Invalid {
            key,
            value,
            message,
            ..
        } = n
        {
            return Err(invalid(key, &format!("{key} = {value}: {message}")));
        }
        if let Notice::TooLong { .. } = n {
            return Err(invalid("query", &n.to_string()));
        }
        warn(n);
    }
    Ok(state)
}

pub(crate) fn invalid(key: &str, message: &str) -> Value {
    json!({ "status": "invalid", "key": key, "message": message })
}

fn emit_invalid(v: Value) -> ExitCode {
    println!("{v}");
    ExitCode::from(2)
}

fn solve(args: &[String]) -> ExitCode {
    if args.len() > 1 {
        return emit_invalid(invalid("args", "solve takes at most one QUERY argument"));
    }
    let state = match read_query(args.first()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    match solve_value(&state, &Wanted::All) {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(v) => emit_invalid(v),
    }
}

/// Which output fields a caller wants: `dea solve` all of them, `dea batch
/// --fields` a few, so groups nobody asked for are not computed.
pub(crate) enum Wanted {
    All,
    Only(Vec<String>),
}

impl Wanted {
    fn any(&self, keys: &[&str]) -> bool {
        match self {
            Wanted::All => true,
            Wanted::Only(f) => f.iter().any(|k| keys.contains(&k.as_str())),
        }
    }
}

/// The fields [`limits_json`] writes (the costly part of a limits-scene
/// solve: breakdown, pull-in, the hysteresis loop).
pub(crate) const LIMIT_KEYS: &[&str] = &[
    "V_breakdown_kV",
    "theta_breakdown_deg",
    "limit_kV",
    "limited_by",
    "limit_theta_deg",
    "pull_in_kV",
    "pull_in_theta_deg",
    "snap_theta_deg",
    "snap",
    "release_kV",
    "release_theta_deg",
    "release",
    "return_theta_deg",
    "return",
    "limits_iterations",
    "limits_evaluations",
];

/// The `dea solve` object for a decoded query (`Err`: the `invalid`
/// object), as a `Value`: what `dea solve` prints.
pub(crate) fn solve_value(state: &LinkState, wanted: &Wanted) -> Result<Value, Value> {
    let mut m = Map::new();
    solve_into(state, wanted, &mut m)?;
    Ok(Value::Object(m))
}

/// Puts the fields of the `dea solve` object for a decoded query into
/// `out` (`Err`: the `invalid` object). With [`Wanted::Only`], the limits
/// and the per-effect counts are computed only if a wanted field comes
/// from them. One function for both writers ([`json`]), so `dea batch`
/// prints what `dea solve` prints.
pub(crate) fn solve_into(
    state: &LinkState,
    wanted: &Wanted,
    out: &mut impl Obj,
) -> Result<(), Value> {
    let model = state
        .params
        .model(state.scene)
        .map_err(|e| invalid(&e.key, &e.to_string()))?;
    // Per thread: this solve runs on one thread from start to end.
    reset_counts();
    let opts = state.solver_options();
    match model.solve(state.params.v_kv, &opts) {
        Solution::Ok(s) => state_json(&model, &s, out),
        Solution::NoEquilibrium {
            end,
            iterations,
            evaluations,
        } => {
            out.put("status", "no_equilibrium".into());
            out.put("pull_in_kV", end.v_kv().into());
            out.put("reason", Val::Json(json!(end)));
            out.put("message", end.describe().into());
            out.put("iterations", iterations.into());
            out.put("evaluations", evaluations.into());
        }
    }
    // The limits, only for the scenes that call for them.
    if (model.scene.has(Effect::Breakdown) || model.scene.has(Effect::Stability))
        && wanted.any(LIMIT_KEYS)
    {
        limits_json(&model, &model.limits(&opts), out);
    }
    if wanted.any(&["evaluations_by_effect"]) {
        let by = model
            .scene
            .effects()
            .map(|e| (e.key(), Val::U64(counts()[e as usize])))
            .collect();
        out.put("evaluations_by_effect", Val::Map(by));
    }
    if let Some(f) = model.blocked_force(state.params.v_kv) {
        out.put("blocked_force_mN", f.into());
    }
    Ok(())
}

/// The limit fields of `dea solve` (issue: scenes and limits).
fn limits_json(model: &Model, l: &Limits, out: &mut impl Obj) {
    let deg = |t: Option<f64>| t.map(f64::to_degrees);
    if let Some(b) = &l.breakdown {
        out.put("V_breakdown_kV", b.v_kv.into());
        out.put("theta_breakdown_deg", deg(b.theta_rad).into());
        let limit = l.limit();
        out.put("limit_kV", limit.map(|x| x.0).into());
        out.put("limited_by", limit.map(|x| x.1.key()).into());
        out.put("limit_theta_deg", deg(l.limit_theta()).into());
    }
    if model.scene.has(Effect::Stability) {
        let p = l.pull_in();
        out.put("pull_in_kV", p.map(|x| x.0).into());
        out.put("pull_in_theta_deg", p.map(|x| x.1.to_degrees()).into());
        if let Some(h) = &l.hysteresis {
            let reason = |r: &NoneReason| Val::Json(json!({ "kind": r, "message": r.describe() }));
            match &h.snap {
                Ok(st) => out.put("snap_theta_deg", st.theta_deg.into()),
                Err(r) => {
                    out.put("snap_theta_deg", Val::Null);
                    out.put("snap", reason(r));
                }
            }
            match &h.release {
                Ok((v, t)) => {
                    out.put("release_kV", (*v).into());
                    out.put("release_theta_deg", t.to_degrees().into());
                }
                Err(r) => {
                    out.put("release_kV", Val::Null);
                    out.put("release_theta_deg", Val::Null);
                    out.put("release", reason(r));
                }
            }
            match &h.ret {
                Ok(st) => out.put("return_theta_deg", st.theta_deg.into()),
                Err(r) => {
                    out.put("return_theta_deg", Val::Null);
                    out.put("return", reason(r));
                }
            }
        }
    }
    out.put("limits_iterations", l.iterations.into());
    out.put("limits_evaluations", l.evaluations.into());
}

/// `U_<effect>_J` for every effect, made once, so that the keys can be
/// `&'static str` like the literal ones.
fn energy_key(e: Effect) -> &'static str {
    static KEYS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    &KEYS.get_or_init(|| Effect::ALL.iter().map(|e| e.energy_key()).collect())[e as usize]
}

/// How a solve stopped, as serde writes [`dea::numerics::solver::Stop`] (a test
/// compares the two).
fn stop_key(s: dea::numerics::solver::Stop) -> &'static str {
    use dea::numerics::solver::Stop;
    match s {
        Stop::Converged => "converged",
        Stop::BracketCollapsed => "bracket_collapsed",
        Stop::MaxIterations => "max_iterations",
    }
}

fn state_json(model: &Model, s: &State, out: &mut impl Obj) {
    out.put("status", "ok".into());
    out.put("V_kV", s.v_kv.into());
    out.put("theta_rad", s.theta_rad.into());
    out.put("theta_deg", s.theta_deg.into());
    out.put("coiled", s.coiled.into());
    out.put("lambda1", s.lambda1.into());
    out.put("l_m", s.l_m.into());
    out.put("radius_m", s.radius_m.into());
    out.put("curvature_per_m", s.curvature_per_m.into());
    out.put("tip_x_m", s.tip_x_m.into());
    out.put("tip_y_m", s.tip_y_m.into());
    out.put("tip_displacement_m", s.tip_displacement_m.into());
    // Every energy the model knows: null when the scene leaves it out.
    for e in Effect::ALL.into_iter().filter(|e| e.has_energy()) {
        out.put(energy_key(e), s.energy(e).into());
    }
    out.put("U_total_J", s.u_total_j.into());
    for e in model.scene.effects() {
        if let Some(c) = s.check(e) {
            out.put(c.key, c.value.into());
        }
    }
    out.put("field_V_per_m", s.field_v_per_m.into());
    out.put("capacitance_F", s.capacitance_f.into());
    out.put("residual_J_per_rad", s.residual.into());
    out.put("stiffness_J_per_rad2", s.stiffness.into());
    out.put("iterations", s.iterations.into());
    out.put("evaluations", s.evaluations.into());
    out.put("stop", stop_key(s.stop).into());
}

/// The one argument parser of the subcommands: an optional QUERY (the
/// first argument that does not start with `--`), `--flag VALUE` pairs and
/// bare `--switch`es, in any order (a repeated flag: the last one counts).
/// Every error is an `invalid` object whose `key` is the flag.
pub(crate) struct Flags<'a> {
    pub query: Option<&'a String>,
    pairs: Vec<(&'a str, &'a str)>,
}

impl<'a> Flags<'a> {
    /// `valued`: the flags that take a value; `switches`: those that don't.
    /// Anything else is an unexpected argument.
    pub(crate) fn parse(
        args: &'a [String],
        valued: &[&str],
        switches: &[&str],
    ) -> Result<Self, Value> {
        let mut f = Flags {
            query: None,
            pairs: Vec::new(),
        };
        let mut it = args.iter();
        while let Some(a) = it.next() {
            let a_str = a.as_str();
            if valued.contains(&a_str) {
                let v = it
                    .next()
                    .ok_or_else(|| invalid(a_str, &format!("{a_str} needs a value")))?;
                f.pairs.push((a_str, v.as_str()));
            } else if switches.contains(&a_str) {
                f.pairs.push((a_str, ""));
            } else if f.query.is_none() && !a_str.starts_with("--") {
                f.query = Some(a);
            } else {
                return Err(invalid("args", &format!("unexpected argument `{a}`")));
            }
        }
        Ok(f)
    }

    /// The value of `flag` (its last occurrence), if given.
    pub(crate) fn get(&self, flag: &str) -> Option<&'a str> {
        self.pairs.iter().rev().find(|p| p.0 == flag).map(|p| p.1)
    }

    /// Whether the switch `flag` was given.
    pub(crate) fn has(&self, flag: &str) -> bool {
        self.get(flag).is_some()
    }

    /// The value of a required flag; `usage` says what it looks like
    /// (`--data FILE.csv`): "`usage` is required" when it is missing.
    pub(crate) fn required(&self, flag: &str, usage: &str) -> Result<&'a str, Value> {
        self.get(flag)
            .ok_or_else(|| invalid(flag, &format!("{usage} is required")))
    }

    /// `flag`'s value parsed by `parse`, which says what is wrong with a
    /// bad one (`must be …`): None if the flag is absent.
    pub(crate) fn value<T>(
        &self,
        flag: &str,
        parse: impl FnOnce(&str) -> Result<T, String>,
    ) -> Result<Option<T>, Value> {
        self.get(flag)
            .map(|v| parse(v).map_err(|why| invalid(flag, &format!("{flag} = {v}: {why}"))))
            .transpose()
    }

    /// A whole number in `range` (a count: steps, jobs, iterations).
    pub(crate) fn count<T>(
        &self,
        flag: &str,
        range: std::ops::RangeInclusive<T>,
    ) -> Result<Option<T>, Value>
    where
        T: std::str::FromStr + PartialOrd + std::fmt::Display,
    {
        self.value(flag, |v| count(v, &range))
    }
}

/// A whole number in `range`, or what it must be.
fn count<T>(v: &str, range: &std::ops::RangeInclusive<T>) -> Result<T, String>
where
    T: std::str::FromStr + PartialOrd + std::fmt::Display,
{
    v.parse::<T>()
        .ok()
        .filter(|n| range.contains(n))
        .ok_or_else(|| {
            format!(
                "must be a whole number ≥ {} and ≤ {}",
                range.start(),
                range.end()
            )
        })
}

/// `--jobs N` (default: the available cores).
pub(crate) fn jobs_flag(f: &Flags) -> Result<usize, Value> {
    Ok(f.count("--jobs", 1..=MAX_JOBS)?
        .unwrap_or_else(dea::parallel::available_jobs))
}

/// `dea sweep`'s arguments.
struct SweepArgs<'a> {
    query: Option<&'a String>,
    from: f64,
    to: f64,
    steps: usize,
    hysteresis: bool,
    jobs: usize,
}

/// Parses `--from KV --to KV --steps N [--jobs N] [--hysteresis]` around
/// an optional QUERY.
fn sweep_args(args: &[String]) -> Result<SweepArgs<'_>, Value> {
    let f = Flags::parse(
        args,
        &["--from", "--to", "--steps", "--jobs"],
        &["--hysteresis"],
    )?;
    let kv = |flag: &str| -> Result<f64, Value> { number(flag, f.required(flag, flag)?) };
    Ok(SweepArgs {
        query: f.query,
        from: kv("--from")?,
        to: kv("--to")?,
        steps: f
            .count("--steps", 1..=MAX_STEPS)?
            .ok_or_else(|| invalid("--steps", "--steps is required"))?,
        hysteresis: f.has("--hysteresis"),
        jobs: jobs_flag(&f)?,
    })
}

/// Most threads `--jobs` accepts: far more than any machine this runs on
/// has cores; a bound so that a typo cannot start a million threads.
const MAX_JOBS: usize = 256;

/// A voltage flag: the same range as the `V` parameter.
fn number(flag: &str, text: &str) -> Result<f64, Value> {
    let spec = SPECS
        .iter()
        .find(|s| s.key == "V")
        .expect("V is a parameter");
    spec.parse(text)
        .map_err(|e| invalid(flag, &format!("{flag} = {}: {}", e.value, e.message)))
}

/// Points per chunk of a streamed sweep. Each chunk is cold-started at its
/// first point and continued serially, whatever the thread count, so the
/// output does not depend on `--jobs`; a sweep of up to this many points is
/// one chunk, the same as `Model::sweep`. 4096 rows of CSV are ~0.7 MB, so
/// the ~3 chunks per thread in flight stay far below the 16 MB budget, and
/// the cold start (~1–3 µs) costs under 1 ns per row.
const SWEEP_CHUNK: usize = 4096;

fn sweep(args: &[String]) -> ExitCode {
    let a = match sweep_args(args) {
        Ok(a) => a,
        Err(v) => return emit_invalid(v),
    };
    let state = match read_query(a.query) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let mut scene = state.scene;
    if a.hysteresis {
        // Following the jumps is what the stability effect computes.
        scene.set(Effect::Stability, true);
    }
    let model = match state.params.model(scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let opts = state.solver_options();
    if a.hysteresis {
        let rows = model
            .hysteresis_sweep(a.from, a.to, a.steps, &opts)
            .unwrap_or_default();
        let csv = dea::export::hysteresis_csv(&model.scene, &rows);
        let ok = rows.iter().filter(|r| r.2.is_some()).count();
        return write_out(&csv, || {
            format!(
                "dea: {} points up and {} down, {ok} with an equilibrium",
                a.steps, a.steps
            )
        });
    }
    let grid = Grid {
        from_kv: a.from,
        to_kv: a.to,
        steps: a.steps,
    };
    // Found once, shared by every chunk.
    let end = model.branch_end(&opts);
    let mut w = BufWriter::with_capacity(1 << 16, io::stdout().lock());
    let mut total = SweepCost::default();
    let mut header = dea::export::sweep_header(&model.scene);
    header.push('\n');
    // Written chunks' buffers, for the next chunks to reuse (a fresh
    // 0.8 MB buffer per chunk was page-faulted and zeroed by the kernel).
    let buffers: dea::parallel::Pool<Vec<u8>> = Default::default();
    let written = w.write_all(header.as_bytes()).and_then(|_| {
        dea::parallel::ordered_map(
            (0..a.steps.div_ceil(SWEEP_CHUNK)).map(|c| c * SWEEP_CHUNK),
            a.jobs,
            |_, first| {
                let mut csv = buffers.take().unwrap_or_default();
                csv.clear();
                csv.reserve(SWEEP_CHUNK * 200);
                let range = first..(first + SWEEP_CHUNK).min(a.steps);
                // Only what a row prints (no tip, no capacitance).
                let cost = model.sweep_each_filled(grid, range, end, &opts, Fill::Row, |v, st| {
                    dea::export::sweep_row(&mut csv, &model.scene, v, st);
                    csv.push(b'\n');
                });
                (csv, cost)
            },
            |(csv, cost)| {
                total.add(cost);
                w.write_all(&csv)?;
                buffers.give(csv);
                Ok::<(), io::Error>(())
            },
        )?;
        w.flush()
    });
    finish_output(written, || {
        format!(
            "dea: {} points, {} iterations, {} evaluations; {}",
            a.steps,
            total.iterations,
            total.evaluations,
            end.describe()
        )
    })
}

/// Writes `csv` to stdout (a closed pipe is not an error), then the
/// summary to stderr.
fn write_out(csv: &str, summary: impl FnOnce() -> String) -> ExitCode {
    let mut w = BufWriter::new(io::stdout().lock());
    finish_output(w.write_all(csv.as_bytes()).and_then(|_| w.flush()), summary)
}

/// The end of a command that streamed to stdout: a reader that closed the
/// pipe early (`dea sweep … | head`) is not an error; any other write
/// error is. The summary goes to stderr (ignoring a closed stderr too).
pub(crate) fn finish_output(written: io::Result<()>, summary: impl FnOnce() -> String) -> ExitCode {
    if let Err(e) = written {
        if e.kind() != io::ErrorKind::BrokenPipe {
            let _ = writeln!(io::stderr(), "dea: {e}");
            return ExitCode::FAILURE;
        }
    }
    let _ = writeln!(io::stderr(), "{}", summary());
    ExitCode::SUCCESS
}

fn params() -> ExitCode {
    println!("key\tunit\tmin\tmax\tdefault\tlabel");
    for s in SPECS {
        let lo = if s.min_exclusive { ">" } else { "" };
        println!(
            "{}\t{}\t{lo}{}\t{}\t{}\t{}",
            s.key,
            s.unit,
            fmt_num(s.min),
            fmt_num(s.max),
            fmt_num(s.default_value()),
            s.label
        );
    }
    println!("bend_len\t\t\t\tdeformed\tdeformed | opp: length in K = Y·I_U/l (Eq. 16)");
    let scenes: Vec<_> = SCENES.iter().map(|d| d.key).collect();
    println!("scene\t\t\t\tsi\t{}: built-in scene", scenes.join(" | "));
    let all: Vec<_> = Effect::ALL.iter().map(|e| e.key()).collect();
    println!(
        "effects\t\t\t\tstrain,electric,bending\tcomma-separated subset of {} (a custom scene)",
        all.join(",")
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_keys_are_what_serde_writes() {
        use dea::numerics::solver::Stop;
        for s in [Stop::Converged, Stop::BracketCollapsed, Stop::MaxIterations] {
            assert_eq!(json!(s), Value::from(stop_key(s)));
        }
    }
}
