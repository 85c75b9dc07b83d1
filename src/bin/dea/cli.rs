//! What the subcommands share: reading the query, the `invalid` object,
//! the flags, the solve's JSON and writing the output. Taken out of
//! `dea.rs` so the subcommand modules import this one and not the binary's
//! root, which dispatches to them.

use super::json::{Obj, Val};
use dea::analysis::stability::NoneReason;
use dea::analysis::{Limits, Solution, State};
use dea::model::effects::Effect;
use dea::model::energy::{counts, reset_counts};
use dea::model::Model;
use dea::share::{decode, Decoded, LinkState, Notice};
use serde_json::{json, Map, Value};
use std::io::{self, Write};
use std::process::ExitCode;

/// Reads the query; prints non-fatal notices on stderr, fails on bad values.
pub(crate) fn read_query(q: Option<&String>) -> Result<LinkState, Value> {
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

pub(crate) fn emit_invalid(v: Value) -> ExitCode {
    outln!("{v}");
    ExitCode::from(2)
}

/// Prints a subcommand's output (exit code 0) or its `invalid` object
/// (exit code 2).
pub(crate) fn print_or_invalid(out: Result<String, Value>) -> ExitCode {
    match out {
        Ok(out) => {
            print!("{out}");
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
pub(crate) fn limits_json(model: &Model, l: &Limits, out: &mut impl Obj) {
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
pub(crate) fn energy_key(e: Effect) -> &'static str {
    static KEYS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    &KEYS.get_or_init(|| Effect::ALL.iter().map(|e| e.energy_key()).collect())[e as usize]
}

/// How a solve stopped, as serde writes [`dea::numerics::solver::Stop`] (a test
/// compares the two).
pub(crate) fn stop_key(s: dea::numerics::solver::Stop) -> &'static str {
    use dea::numerics::solver::Stop;
    match s {
        Stop::Converged => "converged",
        Stop::BracketCollapsed => "bracket_collapsed",
        Stop::MaxIterations => "max_iterations",
    }
}

pub(crate) fn state_json(model: &Model, s: &State, out: &mut impl Obj) {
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

    /// `--format json|csv`: true for CSV; JSON when the flag is absent.
    pub(crate) fn csv_format(&self) -> Result<bool, Value> {
        Ok(self
            .value("--format", |v| match v {
                "json" => Ok(false),
                "csv" => Ok(true),
                _ => Err("must be `json` or `csv`".to_string()),
            })?
            .unwrap_or(false))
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
pub(crate) fn count<T>(v: &str, range: &std::ops::RangeInclusive<T>) -> Result<T, String>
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

/// Most threads `--jobs` accepts: far more than any machine this runs on
/// has cores; a bound so that a typo cannot start a million threads.
pub(crate) const MAX_JOBS: usize = 256;

/// One line of an answer on stdout (the `outln!` macro): a closed pipe is
/// ignored, any other write error ends the run with exit 1.
pub(crate) fn write_line(line: std::fmt::Arguments) {
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(line).and_then(|()| out.write_all(b"\n")) {
        if e.kind() != io::ErrorKind::BrokenPipe {
            let _ = writeln!(io::stderr(), "dea: {e}");
            std::process::exit(1);
        }
    }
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
