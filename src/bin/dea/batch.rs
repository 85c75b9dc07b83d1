//! `dea batch`: one query per line on stdin, one JSON object per line on
//! stdout, in input order: the object `dea solve` prints for that query.
//!
//! * A line that is not a valid query (a bad value, not UTF-8, too long)
//!   gives its own `invalid` object with its `line` number (1-based, of
//!   this process's input), and the run goes on. A blank line is the
//!   empty query: the default design, as `dea solve` with no argument.
//! * `--fields a,b,c` prints only those fields, in that order (`null`
//!   where a design has no such value, e.g. `theta_deg` without an
//!   equilibrium). The limits and per-effect counts are computed only if a
//!   named field needs them. `invalid` objects are always printed whole.
//! * Lines are solved in chunks on `--jobs` threads (default: the
//!   available cores) and written in order as they finish: memory stays
//!   bounded whatever the input length, and nothing is shared between
//!   lines, so the input can be split across processes or machines (GNU
//!   parallel `--pipe -k`, a Slurm array) and the outputs concatenated.
//!
//! Warnings (unknown keys) go to stderr with their line number, the first
//! [`MAX_WARNINGS`] of them; a summary line ends the run.

use std::collections::BTreeSet;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::process::ExitCode;

use dea::model::scene::SCENES;
use dea::model::Effect;
use dea::share::decode;
use serde_json::Value;

use super::cli::{
    decode_query, emit_invalid, finish_output, invalid, jobs_flag, solve_into, solve_value, Flags,
    Wanted, LIMIT_KEYS,
};
use super::json::{self, Fast, Orders};
use dea::parallel::Pool;

/// Longest input line read, bytes. Links are capped at 4096 characters
/// (`share`), so a longer line is invalid anyway; past this much of it the
/// rest is skipped unread into memory, so one endless line cannot exhaust
/// memory.
const MAX_LINE: usize = 64 * 1024;

/// Most lines per chunk handed to a thread: enough to amortise the
/// hand-over (~1 µs) over ~1 ms of solving, small enough (~0.2 MB of
/// JSON) to keep memory bounded. A chunk also ends where the input has no
/// more lines ready, so an interactive producer gets each answer at once.
const CHUNK_LINES: usize = 512;

/// Warnings shown on stderr before the rest are only counted.
const MAX_WARNINGS: usize = 20;

/// A chunk of input lines: their bytes back to back in `text`, and per
/// line its number and its span of `text`, or why it cannot be a query
/// (too long). One buffer per chunk, reused through a [`Pool`]: the
/// reader allocated a `Vec` and a `String` per line.
#[derive(Default)]
struct Lines {
    text: Vec<u8>,
    lines: Vec<(u64, Result<std::ops::Range<usize>, String>)>,
}

/// What one chunk produced: the JSON lines, the warnings, how many lines
/// and how many of them were invalid.
struct Chunk {
    json: Vec<u8>,
    warnings: Vec<String>,
    lines: u64,
    invalid: u64,
}

pub fn run(args: &[String]) -> ExitCode {
    let (wanted, jobs) = match batch_args(args) {
        Ok(a) => a,
        Err(v) => return emit_invalid(v),
    };
    let mut reader = LineReader {
        r: BufReader::with_capacity(1 << 16, io::stdin()),
        n: 0,
        error: None,
    };
    // Input chunks go back to the reader, output buffers to the workers.
    let inputs: Pool<Lines> = Pool::default();
    let outputs: Pool<Vec<u8>> = Pool::default();
    let chunks = std::iter::from_fn(|| reader.next_chunk(inputs.take().unwrap_or_default()));
    let mut out = io::stdout().lock();
    let (mut lines, mut bad, mut shown, mut hidden) = (0u64, 0u64, 0usize, 0usize);
    let written = dea::parallel::ordered_map(
        chunks,
        jobs,
        |_, chunk: Lines| {
            let c = solve_chunk(&chunk, &wanted, outputs.take().unwrap_or_default());
            inputs.give(chunk);
            c
        },
        |c: Chunk| {
            lines += c.lines;
            bad += c.invalid;
            for w in &c.warnings {
                if shown < MAX_WARNINGS {
                    let _ = writeln!(io::stderr(), "{w}");
                    shown += 1;
                } else {
                    hidden += 1;
                }
            }
            out.write_all(&c.json)?;
            outputs.give(c.json);
            out.flush()
        },
    );
    if let Some(e) = reader.error {
        let _ = writeln!(
            io::stderr(),
            "dea: reading stdin after line {}: {e}",
            reader.n
        );
        return ExitCode::FAILURE;
    }
    finish_output(written, || {
        let more = if hidden > 0 {
            format!(" ({hidden} more warnings not shown)")
        } else {
            String::new()
        };
        format!("dea: {lines} lines, {bad} invalid{more}")
    })
}

/// `[--fields a,b,c] [--jobs N]`.
fn batch_args(args: &[String]) -> Result<(Wanted, usize), Value> {
    let f = Flags::parse(args, &["--fields", "--jobs"], &[])?;
    if let Some(q) = f.query {
        return Err(invalid(
            "args",
            &format!("unexpected argument `{q}` (batch reads its queries from stdin)"),
        ));
    }
    let wanted = match f.get("--fields") {
        Some(v) => fields_value(v)?,
        None => Wanted::All,
    };
    Ok((wanted, jobs_flag(&f)?))
}

/// `--fields a,b,c`: each must be a field some `dea solve` object has.
fn fields_value(v: &str) -> Result<Wanted, Value> {
    let known = known_fields();
    let mut fields = Vec::new();
    for f in v.split(',').map(str::trim) {
        if !known.contains(f) {
            let list: Vec<&str> = known.iter().map(String::as_str).collect();
            return Err(invalid(
                "--fields",
                &format!("--fields: unknown field `{f}`; known: {}", list.join(",")),
            ));
        }
        fields.push(f.to_string());
    }
    Ok(Wanted::Only(fields))
}

/// Every field a `dea solve` object can have: what the built-in scenes
/// print at their default design, on the branch and past its end, plus the
/// fields only some designs have (every effect's energy and check, the
/// reasons of a missing hysteresis point, the `invalid` fields).
fn known_fields() -> BTreeSet<String> {
    let mut known: BTreeSet<String> = ["status", "line", "key", "message"]
        .into_iter()
        .chain(LIMIT_KEYS.iter().copied())
        .map(String::from)
        .collect();
    for e in Effect::ALL {
        if e.has_energy() {
            known.insert(e.energy_key());
        }
        if !e.check_key().is_empty() {
            known.insert(e.check_key().to_string());
        }
    }
    for scene in SCENES {
        for v in ["", "&V=100"] {
            let state = decode(&format!("scene={}{v}", scene.key)).state;
            if let Ok(Value::Object(m)) = solve_value(&state, &Wanted::All) {
                known.extend(m.keys().cloned());
            }
        }
    }
    known
}

/// Solves a chunk of lines on this thread, writing the objects into
/// `json` (emptied first; a buffer given back by an earlier chunk).
fn solve_chunk(chunk: &Lines, wanted: &Wanted, mut json: Vec<u8>) -> Chunk {
    json.clear();
    // A full object is ~0.9 KB.
    json.reserve(chunk.lines.len() * 1024);
    let mut c = Chunk {
        json,
        warnings: Vec::new(),
        lines: chunk.lines.len() as u64,
        invalid: 0,
    };
    let mut orders = Orders::default();
    // One object, emptied per line: its memory is reused.
    let mut obj = Fast::default();
    for (no, span) in &chunk.lines {
        let no = *no;
        obj.clear();
        let text = span.clone().and_then(|r| {
            std::str::from_utf8(&chunk.text[r]).map_err(|_| format!("line {no}: not valid UTF-8"))
        });
        let result = text.map_err(|why| invalid("query", &why)).and_then(|q| {
            let state = decode_query(q.trim(), |n| {
                c.warnings.push(format!("dea: line {no}: warning: {n}"))
            })?;
            solve_into(&state, wanted, &mut obj)
        });
        match result {
            Ok(()) => push_selected(&mut c.json, &obj, wanted, &mut orders),
            Err(mut v) => {
                c.invalid += 1;
                v["line"] = Value::from(no);
                // Writing to a Vec cannot fail.
                let _ = serde_json::to_writer(&mut c.json, &v);
            }
        }
        c.json.push(b'\n');
    }
    c
}

/// The object, or only the wanted fields of it in the order asked.
fn push_selected(out: &mut Vec<u8>, obj: &Fast, wanted: &Wanted, orders: &mut Orders) {
    match wanted {
        Wanted::All => obj.write(out, orders),
        Wanted::Only(fields) => {
            out.push(b'{');
            for (i, f) in fields.iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                json::push_string(out, f);
                out.push(b':');
                match obj.get(f) {
                    Some(v) => v.write(out),
                    None => out.extend_from_slice(b"null"),
                }
            }
            out.push(b'}');
        }
    }
}

/// Stdin as numbered lines, each at most [`MAX_LINE`] bytes kept.
struct LineReader<R> {
    r: BufReader<R>,
    /// Lines read so far.
    n: u64,
    /// A read error, which ends the input.
    error: Option<io::Error>,
}

impl<R: Read> LineReader<R> {
    /// Up to [`CHUNK_LINES`] lines into `chunk` (emptied first; a chunk
    /// given back for reuse), fewer where no more input is buffered (an
    /// interactive producer is answered at once); None at the end.
    fn next_chunk(&mut self, mut chunk: Lines) -> Option<Lines> {
        chunk.text.clear();
        chunk.lines.clear();
        while chunk.lines.len() < CHUNK_LINES {
            if !self.next_line(&mut chunk) {
                break;
            }
            if self.r.buffer().is_empty() {
                break;
            }
        }
        (!chunk.lines.is_empty()).then_some(chunk)
    }

    /// Appends the next line to `chunk`; false at the end of the input.
    fn next_line(&mut self, chunk: &mut Lines) -> bool {
        let buf = &mut chunk.text;
        let start = buf.len();
        let mut too_long = false;
        let mut any = false;
        loop {
            let avail = match self.r.fill_buf() {
                Ok(b) => b,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.error = Some(e);
                    buf.truncate(start);
                    return false;
                }
            };
            if avail.is_empty() {
                if !any {
                    return false;
                }
                break;
            }
            any = true;
            let (part, used, done) = match avail.iter().position(|&b| b == b'\n') {
                Some(i) => (&avail[..i], i + 1, true),
                None => (avail, avail.len(), false),
            };
            if buf.len() - start + part.len() <= MAX_LINE {
                buf.extend_from_slice(part);
            } else {
                too_long = true;
            }
            self.r.consume(used);
            if done {
                break;
            }
        }
        self.n += 1;
        let span = if too_long {
            buf.truncate(start);
            Err(format!("line {}: longer than {MAX_LINE} bytes", self.n))
        } else {
            // UTF-8 is checked by the worker that solves the line.
            Ok(start..buf.len())
        };
        chunk.lines.push((self.n, span));
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dea::model::params::{CHOICES, SPECS};

    /// Random designs in every built-in scene: every parameter (effect
    /// settings included) drawn in its slider range, every choice drawn,
    /// `bend_len` and V up to past pull-in; some are invalid, some have no
    /// equilibrium, all are solved.
    fn random_queries(n: usize, seed: u64) -> Vec<String> {
        let mut s = seed;
        let mut u = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|i| {
                let mut q = format!("scene={}", SCENES[i % SCENES.len()].key);
                for spec in SPECS {
                    // Half the keys keep their default, so most designs
                    // are near the SI's and valid.
                    if u() < 0.5 {
                        let x = spec.slider_min + (spec.slider_max - spec.slider_min) * u();
                        q.push_str(&format!("&{}={x:.5}", spec.key));
                    }
                }
                for c in CHOICES {
                    let k = (u() * c.options.len() as f64) as usize;
                    q.push_str(&format!("&{}={}", c.key, c.options[k].0));
                }
                if u() < 0.3 {
                    q.push_str("&bend_len=opp");
                }
                q
            })
            .collect()
    }

    /// `dea batch`'s direct writer prints, byte for byte, what `dea solve`
    /// prints (`outln!("{}", solve_value(..))`, serde_json's `Value`),
    /// over 3000 random designs in every scene, and `--fields` picks the
    /// same values as the `Value` holds.
    #[test]
    fn the_direct_writer_prints_what_dea_solve_prints() {
        let (mut ok, mut other) = (0, 0);
        let mut orders = Orders::default();
        for q in random_queries(3000, 42) {
            let state = decode(&q).state;
            let Ok(want) = solve_value(&state, &Wanted::All) else {
                continue;
            };
            let mut obj = Fast::default();
            solve_into(&state, &Wanted::All, &mut obj).unwrap();
            let mut got = Vec::new();
            push_selected(&mut got, &obj, &Wanted::All, &mut orders);
            assert_eq!(String::from_utf8(got).unwrap(), want.to_string(), "{q}");
            if want["status"] == "ok" {
                ok += 1;
            } else {
                other += 1;
            }
            let fields = [
                "theta_deg",
                "status",
                "limit_kV",
                "evaluations_by_effect",
                "reason",
            ];
            let wanted = Wanted::Only(fields.iter().map(|f| f.to_string()).collect());
            let mut sel = Vec::new();
            push_selected(&mut sel, &obj, &wanted, &mut orders);
            // Compared as text: serde_json's parser is not correctly
            // rounded (it can read 242.27237601417463 as …465).
            let expect: Vec<String> = fields
                .iter()
                .map(|f| format!("\"{f}\":{}", want.get(f).unwrap_or(&Value::Null)))
                .collect();
            let expect = format!("{{{}}}", expect.join(","));
            assert_eq!(String::from_utf8(sel).unwrap(), expect, "{q}");
        }
        // Both outcomes really occur (the ranges reach past pull-in).
        assert!(ok > 1000 && other > 50, "{ok} ok, {other} other");
    }
}
