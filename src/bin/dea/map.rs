//! `dea map QUERY --x KEY:FROM:TO:N --y KEY:FROM:TO:N
//! [--out theta_deg|limit_kV|field_over_breakdown] [--jobs N]`: a design
//! map as CSV, columns `KEYX,KEYY,<out>,status`, row-major (y outer, x
//! inner), each cell a single solve (`dea::design::map::cell`). Rows are
//! computed on `--jobs` threads and written in order; the output does not
//! depend on `--jobs`.
//!
//! Without `--x` and `--y`, a query (a page link) with `map=` gives the
//! axes, `map_n` their N and `map_out` the output (unless `--out`): the
//! link on the first line of the page's map CSV reproduces its cells.

use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

use dea::design::map::{row, Axis, CellStatus, MapOut};
use serde_json::Value;

use super::cli::{emit_invalid, finish_output, invalid, jobs_flag, read_query, Flags};

pub fn run(args: &[String]) -> ExitCode {
    match parse(args) {
        Ok(a) => go(a),
        Err(v) => emit_invalid(v),
    }
}

struct Args {
    query: Option<String>,
    /// From the flags; None: from the query's `map`.
    axes: Option<(Axis, Axis)>,
    out: Option<MapOut>,
    jobs: usize,
}

fn parse(args: &[String]) -> Result<Args, Value> {
    let f = Flags::parse(args, &["--x", "--y", "--out", "--jobs"], &[])?;
    let axis = |flag: &str| -> Result<Axis, Value> {
        let v = f.required(
            flag,
            &format!("{flag} KEY:FROM:TO:N (or a query with map=)"),
        )?;
        Axis::parse(v).map_err(|m| invalid(flag, &format!("{flag} {m}")))
    };
    // Both flags, or neither (then the query's `map`).
    let axes = if f.has("--x") || f.has("--y") {
        let (x, y) = (axis("--x")?, axis("--y")?);
        if x.spec.key == y.spec.key {
            return Err(invalid(
                "--y",
                &format!("--x and --y are both `{}`", x.spec.key),
            ));
        }
        Some((x, y))
    } else {
        None
    };
    let out = f.value("--out", |v| {
        MapOut::parse(v)
            .ok_or_else(|| "must be theta_deg, limit_kV or field_over_breakdown".to_string())
    })?;
    let (query, jobs) = (f.query.cloned(), jobs_flag(&f)?);
    Ok(Args {
        query,
        axes,
        out,
        jobs,
    })
}

struct Map {
    x: Axis,
    y: Axis,
    out: MapOut,
    jobs: usize,
}

fn go(a: Args) -> ExitCode {
    let state = match read_query(a.query.as_ref()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let (x, y) =
        match a.axes {
            Some(xy) => xy,
            None => match &state.view.map {
                Some([mx, my]) => {
                    let ax = |m: &dea::share::MapAxis| Axis {
                        spec: dea::model::params::spec(m.key).expect("a decoded map key"),
                        from: m.from,
                        to: m.to,
                        n: state.view.map_n,
                    };
                    (ax(mx), ax(my))
                }
                None => return emit_invalid(invalid(
                    "--x",
                    "--x KEY:FROM:TO:N and --y KEY:FROM:TO:N are required (or a query with map=)",
                )),
            },
        };
    let a = Map {
        x,
        y,
        out: a.out.unwrap_or(state.view.map_out),
        jobs: a.jobs,
    };
    for ax in [&a.x, &a.y] {
        if !state.params.uses(ax.spec) {
            eprintln!(
                "dea: warning: {} is not used by this design's model: the map is flat along it",
                ax.spec.key
            );
        }
    }
    let opts = state.solver_options();
    let (p, scene) = (state.params, state.scene);
    let mut w = BufWriter::with_capacity(1 << 16, io::stdout().lock());
    let (mut ok, mut invalid_cells) = (0usize, 0usize);
    let header = dea::export::map_header(a.x.spec.key, a.y.spec.key, a.out);
    let written = w.write_all(header.as_bytes()).and_then(|_| {
        dea::parallel::ordered_map(
            0..a.y.n,
            a.jobs,
            |_, j| {
                let mut csv = String::with_capacity(a.x.n * 48);
                let cells = row(&p, scene, a.out, &a.x, &a.y, j, &opts);
                let (mut ok, mut bad) = (0, 0);
                for c in &cells {
                    dea::export::push_map_row(&mut csv, c);
                    match c.status {
                        CellStatus::Ok => ok += 1,
                        CellStatus::Invalid(_) => bad += 1,
                        _ => {}
                    }
                }
                (csv, ok, bad)
            },
            |(csv, o, b)| {
                ok += o;
                invalid_cells += b;
                w.write_all(csv.as_bytes())
            },
        )?;
        w.flush()
    });
    let n = a.x.n * a.y.n;
    finish_output(written, || {
        format!(
            "dea: {n} cells ({} × {}), {ok} ok, {invalid_cells} invalid",
            a.x.n, a.y.n
        )
    })
}
