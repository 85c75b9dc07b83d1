//! `dea`: the actuator model from the command line.
//!
//! ```text
//! dea solve [QUERY]                                  one equilibrium as JSON
//! dea sweep [QUERY] --from KV --to KV --steps N      branch as CSV
//!           [--jobs N] [--hysteresis]                … on N threads; up and back down
//! dea batch [--fields a,b,…] [--jobs N]              one query per stdin line → JSON lines
//! dea curve theta-v|energy|force|materials [QUERY]   a chart's data as JSON or CSV
//! dea compare 'ab=1&a.KEY=…&QUERY'                   the A/B table as JSON or CSV
//! dea params                                         keys, units, ranges, defaults
//! ```
//!
//! QUERY is a share link or its query string (`V=5&h_a0=0.5&bend_len=opp`),
//! read by the same parser as the browser. Missing keys take the defaults.
//! Exit codes: 0 ok / no equilibrium, 2 invalid input.

/// `println!` for the CLI's answers, which panics when the reader of
/// stdout has gone (`dea curve … | head`): here a closed pipe is not an
/// error (the run ends with its exit code, as the streaming commands'
/// `cli::finish_output` does) and any other write error ends the run with
/// exit 1 (docs/cli.md, "Exit codes"). Defined before the modules, so
/// that they can use it.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::write_line(format_args!($($arg)*))
    };
}

// In src/bin/dea/ so that cargo does not take it for a binary of its own.
#[path = "dea/accuracy.rs"]
mod accuracy;
#[path = "dea/batch.rs"]
mod batch;
#[path = "dea/cli.rs"]
mod cli;
#[path = "dea/compare.rs"]
mod compare;
#[path = "dea/curve.rs"]
mod curve;
#[path = "dea/dynamics.rs"]
mod dynamics;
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

use cli::{
    emit_invalid, finish_output, invalid, jobs_flag, read_query, solve_value, Flags, Wanted,
};
use dea::analysis::{Fill, Grid, SweepCost};
use dea::model::effects::Effect;
use dea::model::params::{fmt_num, SPECS};
use dea::model::scene::SCENES;
use serde_json::Value;

const USAGE: &str = "usage:
  dea solve [QUERY]                               equilibrium at the query's V, JSON on stdout
  dea sweep [QUERY] --from KV --to KV --steps N   N voltages, both ends included, CSV on stdout
            [--jobs N]                            on N threads (default: the available cores)
            [--hysteresis]                        then back down, following jumps (column `direction`)
  dea batch [--fields a,b,…] [--jobs N]           one QUERY per line on stdin, one `dea solve` object
                                                  per line on stdout, in input order
  dea accuracy [QUERY] [--format json|csv]        every solver method × tolerance: error against the
                                                  double-double reference, evaluations, ns per solve
  dea accuracy [QUERY] --dynamics [--t_end_s T]   every integrator × tolerance on the step response:
                                                  error of θ(t_end) against a tight run, ns per run
  dea fit [QUERY] --data FILE.csv --fit KEY,…      fit parameters to measured V_kV,theta_deg[,sigma_deg]
  dea map [QUERY] --x KEY:FROM:TO:N --y KEY:FROM:TO:N [--out theta_deg|limit_kV|field_over_breakdown]
                                                  [--jobs N]  a design map as CSV: KEYX,KEYY,<out>,status
                                                  (without --x/--y: the axes of a link's map=)
  dea inverse 'theta_deg=90&QUERY'                the voltage for a target θ (or tip_mm, blocked_force_mN)
  dea sensitivity [QUERY]                         ∂ln θ/∂ln p for every parameter, and σ_θ
  dea optimize [QUERY] --vary KEY,… [--cap KV]    maximise θ at the limit voltage over the keys
  dea table1 [QUERY]                              the SI's Table 1 (nine cited DEAs) and this design's θ at its limit
  dea dynamics [QUERY] [--drive step|sine|square] [--f_Hz F] [--t_end_s T] [--dt_out DT]
               [--method dopri5|rk4|sdirk2] [--tol TOL] [--dt DT] [--format json|csv]
                                                  the time response from rest (scene=dynamics)
  dea frequency [QUERY] --from F0 --to F1 --n N [--format json|csv]
                                                  unipolar sine's steady state at N log-spaced frequencies
  dea curve theta-v|energy|force|materials [QUERY] [--format json|csv]
                                                  a chart's data: θ–V to the branch's end, the energy terms
                                                  at V, the force–angle work curve, every material's θ–V
  dea compare 'ab=1&a.KEY=…&QUERY' [--format json|csv]
                                                  the A/B table: the inputs in which the pinned design A
                                                  and B differ, θ and the limits of each, Δ = B − A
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
        Some("dynamics") => dynamics::run(&args[1..]),
        Some("frequency") => dynamics::frequency(&args[1..]),
        Some("curve") => curve::run(&args[1..]),
        Some("compare") => compare::run(&args[1..]),
        Some("params") => params(),
        Some("-h" | "--help" | "help") => {
            outln!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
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
            outln!("{out}");
            ExitCode::SUCCESS
        }
        Err(v) => emit_invalid(v),
    }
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

fn params() -> ExitCode {
    outln!("key\tunit\tmin\tmax\tdefault\tlabel");
    for s in SPECS {
        let lo = if s.min_exclusive { ">" } else { "" };
        outln!(
            "{}\t{}\t{lo}{}\t{}\t{}\t{}",
            s.key,
            s.unit,
            fmt_num(s.min),
            fmt_num(s.max),
            fmt_num(s.default_value()),
            s.label
        );
    }
    outln!("bend_len\t\t\t\tdeformed\tdeformed | opp: length in K = Y·I_U/l (Eq. 16)");
    let scenes: Vec<_> = SCENES.iter().map(|d| d.key).collect();
    outln!("scene\t\t\t\tsi\t{}: built-in scene", scenes.join(" | "));
    let all: Vec<_> = Effect::ALL.iter().map(|e| e.key()).collect();
    outln!(
        "effects\t\t\t\tstrain,electric,bending\tcomma-separated subset of {} (a custom scene)",
        all.join(",")
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::cli::stop_key;
    use super::*;
    use serde_json::json;

    #[test]
    fn stop_keys_are_what_serde_writes() {
        use dea::numerics::solver::Stop;
        for s in [Stop::Converged, Stop::BracketCollapsed, Stop::MaxIterations] {
            assert_eq!(json!(s), Value::from(stop_key(s)));
        }
    }
}
