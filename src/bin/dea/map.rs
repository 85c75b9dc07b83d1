//! `dea map QUERY --x KEY:FROM:TO:N --y KEY:FROM:TO:N
//! [--out theta_deg|limit_kV|field_over_breakdown] [--jobs N]`: a design
//! map as CSV, columns `KEYX,KEYY,<out>,status`, row-major (y outer, x
//! inner), each cell a single solve (`dea::model::map::cell`). Rows are
//! computed on `--jobs` threads and written in order; the output does not
//! depend on `--jobs`.

use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

use dea::model::map::{row, Axis, CellStatus, MapOut};
use serde_json::Value;

use super::{emit_invalid, finish_output, invalid, jobs_flag, read_query, Flags};

pub fn run(args: &[String]) -> ExitCode {
    match parse(args) {
        Ok(a) => go(a),
        Err(v) => emit_invalid(v),
    }
}

struct Args {
    query: Option<String>,
    x: Axis,
    y: Axis,
    out: MapOut,
    jobs: usize,
}

fn parse(args: &[String]) -> Result<Args, Value> {
    let f = Flags::parse(args, &["--x", "--y", "--out", "--jobs"], &[])?;
    let axis = |flag: &str| -> Result<Axis, Value> {
        let v = f.required(flag, &format!("{flag} KEY:FROM:TO:N"))?;
        Axis::parse(v).map_err(|m| invalid(flag, &format!("{flag} {m}")))
    };
    let (x, y) = (axis("--x")?, axis("--y")?);
    let out = f
        .value("--out", |v| {
            MapOut::parse(v)
                .ok_or_else(|| "must be theta_deg, limit_kV or field_over_breakdown".to_string())
        })?
        .unwrap_or(MapOut::ThetaDeg);
    let (query, jobs) = (f.query.cloned(), jobs_flag(&f)?);
    if x.spec.key == y.spec.key {
        return Err(invalid(
            "--y",
            &format!("--x and --y are both `{}`", x.spec.key),
        ));
    }
    Ok(Args {
        query,
        x,
        y,
        out,
        jobs,
    })
}

fn go(a: Args) -> ExitCode {
    let state = match read_query(a.query.as_ref()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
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
