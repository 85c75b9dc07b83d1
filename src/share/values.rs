//! The values of a link's view keys: how each reads (`parse_*`, with the
//! ranges) and writes (`*_text`). The keys themselves are in
//! [`super::keys`].

use crate::model::params::{clip_echo as clip, fmt_num, spec, why_not_a_number, Group, ParamSpec};

/// Largest |value| a `zoom` may hold (kV or degrees).
pub const ZOOM_LIMIT: f64 = 1e7;

/// A two-part view value (`map`, `zoom`): empty or `none_word` is None,
/// else exactly two comma-separated parts, or an error giving the form.
fn two_parts<'a>(
    text: &'a str,
    none_word: &str,
    form: &str,
) -> Result<Option<[&'a str; 2]>, String> {
    let t = text.trim();
    if t.is_empty() || t == none_word {
        return Ok(None);
    }
    match t.split(',').collect::<Vec<_>>()[..] {
        [a, b] => Ok(Some([a, b])),
        _ => Err(format!("expected {form}, or `{none_word}`")),
    }
}

/// Reads a `zoom`: `V0:V1,θ0:θ1` (kV, degrees), each pair increasing and
/// of a width the chart can draw (> 1e-6 of its larger end), every value
/// within ±[`ZOOM_LIMIT`]; empty or `auto` is the automatic window.
pub fn parse_zoom(text: &str) -> Result<Option<[f64; 4]>, String> {
    let Some([v, th]) = two_parts(text, "auto", "V0:V1,θ0:θ1 (kV, degrees)")? else {
        return Ok(None);
    };
    let pair = |p: &str, what: &str, unit: &str| -> Result<(f64, f64), String> {
        let f: Vec<&str> = p.split(':').map(str::trim).collect();
        let [a, b] = f[..] else {
            return Err(format!("{what}: expected FROM:TO ({unit})"));
        };
        let num = |x: &str| {
            x.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && x.abs() <= ZOOM_LIMIT)
                .ok_or_else(|| format!("{what}: `{}` is not a number within ±1e7", clip(x)))
        };
        let (a, b) = (num(a)?, num(b)?);
        if !(b > a && (b - a) > 1e-6 * a.abs().max(b.abs())) {
            return Err(format!(
                "{what}: from {} must be below to {}",
                fmt_num(a),
                fmt_num(b)
            ));
        }
        Ok((a, b))
    };
    let ((v0, v1), (t0, t1)) = (pair(v, "V", "kV")?, pair(th, "θ", "degrees")?);
    Ok(Some([v0, v1, t0, t1]))
}

/// Whether a window can be written as a `zoom` that reads back: the chart
/// keeps its zoom and pan within this (zooming out stops at ±1e7).
pub fn zoom_ok(z: &[f64; 4]) -> bool {
    matches!(parse_zoom(&zoom_text(z)), Ok(Some(r)) if r == *z)
}

pub(super) fn zoom_text(z: &[f64; 4]) -> String {
    format!(
        "{}:{},{}:{}",
        fmt_num(z[0]),
        fmt_num(z[1]),
        fmt_num(z[2]),
        fmt_num(z[3])
    )
}

/// One axis of the design map in a link: a key and its range.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MapAxis {
    pub key: &'static str,
    pub from: f64,
    pub to: f64,
}

/// Cells per axis a link's `map_n` may ask for (the page's grid choices).
pub const MAP_SIZES: [usize; 5] = [25, 50, 100, 150, 200];

/// Whether `key` can be a design-map axis: a geometry or material
/// parameter with no negative values. (Whether the scene uses it is the
/// page's to decide.)
pub fn is_map_key(sp: &ParamSpec) -> bool {
    matches!(sp.group, Group::Geometry | Group::Material) && sp.min >= 0.0
}

/// Reads a `map`: `KEYX:FROM:TO,KEYY:FROM:TO`, two different map keys,
/// each end within its key's range and FROM below TO; empty or `off` is
/// closed (None). The error names the part at fault.
pub fn parse_map(text: &str) -> Result<Option<[MapAxis; 2]>, String> {
    let Some([a, b]) = two_parts(text, "off", "KEYX:FROM:TO,KEYY:FROM:TO")? else {
        return Ok(None);
    };
    let axis = |text: &str, which: &str| -> Result<MapAxis, String> {
        let f: Vec<&str> = text.split(':').map(str::trim).collect();
        let [key, from, to] = f[..] else {
            return Err(format!("{which}: expected KEY:FROM:TO"));
        };
        let sp = spec(key).filter(|sp| is_map_key(sp)).ok_or_else(|| {
            format!(
                "{which}: `{}` is not a geometry or material key with values ≥ 0",
                clip(key)
            )
        })?;
        let end = |s: &str, name: &str| {
            sp.parse(s).map_err(|e| {
                format!(
                    "{which} {name} ({}): `{}` {}",
                    sp.key,
                    clip(&e.value),
                    e.message
                )
            })
        };
        let (from, to) = (end(from, "from")?, end(to, "to")?);
        if !(from < to) {
            return Err(format!(
                "{which} ({}): from {} must be below to {}",
                sp.key,
                fmt_num(from),
                fmt_num(to)
            ));
        }
        Ok(MapAxis {
            key: sp.key,
            from,
            to,
        })
    };
    let (x, y) = (axis(a, "x")?, axis(b, "y")?);
    if x.key == y.key {
        return Err(format!("x and y are both {}: a map needs two keys", x.key));
    }
    Ok(Some([x, y]))
}

pub(super) fn map_text(axes: &[MapAxis; 2]) -> String {
    axes.iter()
        .map(|a| format!("{}:{}:{}", a.key, fmt_num(a.from), fmt_num(a.to)))
        .collect::<Vec<_>>()
        .join(",")
}

/// Ranges of the view settings. Caps keep a hostile link from asking for
/// a sweep that freezes the page.
pub const VMAX_RANGE: (f64, f64) = (1.0, 100.0);
pub const NPTS_RANGE: (usize, usize) = (2, 5000);
pub const NTH_RANGE: (usize, usize) = (10, 5000);
/// Range of `theta_max`, degrees (the "θ axis to" field's).
pub const THETA_MAX_RANGE: (f64, f64) = (0.01, 1e7);

/// Reads a `theta_max`: empty or `auto` is automatic (None); else degrees
/// in [`THETA_MAX_RANGE`]. The error says the range (the caller names the
/// key).
pub fn parse_theta_max(text: &str) -> Result<Option<f64>, String> {
    let t = text.trim();
    if t.is_empty() || t.eq_ignore_ascii_case("auto") {
        return Ok(None);
    }
    parse_f64_in(t, THETA_MAX_RANGE, "degrees")
        .map(Some)
        .map_err(|m| format!("{m}, or `auto`"))
}

/// Reads a `theta_p`: `off` or empty hides the chart (None); else a
/// numeric design key outside the drive (V, F_tip), which the chart holds
/// fixed. Whether the scene uses the key is the page's to decide: an
/// unused one falls back to h_a0 there.
pub fn parse_theta_p(text: &str) -> Result<Option<&'static str>, String> {
    let t = text.trim();
    if t.is_empty() || t == "off" {
        return Ok(None);
    }
    match spec(t) {
        Some(sp) if sp.group != Group::Drive => Ok(Some(sp.key)),
        Some(sp) => Err(format!(
            "{} is the drive, held fixed by the chart; give a design key or `off`",
            sp.key
        )),
        None => Err("not a numeric design key (see `dea params`), or `off`".into()),
    }
}

pub fn parse_f64_in(text: &str, (lo, hi): (f64, f64), unit: &str) -> Result<f64, String> {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let range = format!("must be ≥ {} and ≤ {}{unit}", fmt_num(lo), fmt_num(hi));
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= lo && v <= hi => Ok(v),
        Ok(_) => Err(range),
        Err(_) => Err(format!("{}; {range}", why_not_a_number(text))),
    }
}

/// Reads a whole number in `lo..=hi` (the link's rule for `npts` and
/// `nth`, shared with the page's fields). The error names the range.
pub fn parse_count(text: &str, (lo, hi): (usize, usize)) -> Result<usize, String> {
    let range = format!("must be a whole number ≥ {lo} and ≤ {hi}");
    let t = text.trim();
    match t.parse::<usize>() {
        Ok(v) if v >= lo && v <= hi => Ok(v),
        Ok(_) => Err(range),
        // Why, before the range: a fraction, or not a number at all.
        Err(_) if t.parse::<f64>().is_ok() => Err(format!("not a whole number; {range}")),
        Err(_) => Err(format!("{}; {range}", why_not_a_number(t))),
    }
}
