//! The one place that knows the link format.
//!
//! A link is a query string with the same keys and units as the CLI:
//!
//!   `?ver=1&V=6.5&h_a0=0.4&bend_len=opp&effects=strain,electric`
//!
//! * `ver`: format version (currently 1). Each version fixes its defaults,
//!   so a link keeps its meaning when the app's defaults change. A link
//!   without `ver` is read as version 1.
//! * every design key of [`crate::model::params::SPECS`] plus `bend_len`;
//! * `scene`: a built-in scene (`si`, the default, `limits`, `custom`);
//! * `effects`: a custom scene, comma-separated effect keys (ver=1 links
//!   have always meant this: `effects=` without `scene` is `custom`);
//! * view settings: `vmax` (kV, θ–V plot range), `npts` (sweep points),
//!   `nth` (energy-plot θ points), `tol` and `method` (solver), `loglog`
//!   (`1`: the θ–V chart on log–log axes; `0`, the default: linear),
//!   `theta_max` (degrees, the top of the θ–V chart's θ axis, as typed in
//!   its "θ axis to" field; absent or `auto`, the default: automatic),
//!   `theta_p` (a design key: the "θ against a design parameter" chart is
//!   shown against it; absent or `off`, the default: hidden), `map`
//!   (`KEYX:FROM:TO,KEYY:FROM:TO`, the design map's axes as `dea map
//!   --x/--y` take them, without N: the map is open over them; absent,
//!   the default: closed), with `map_out` (`theta_deg`, the default,
//!   `limit_kV`, `field_over_breakdown`) and `map_n` (cells per axis: 25,
//!   50, 100, the default, 150 or 200), written only with `map`; `zoom`
//!   (`V0:V1,θ0:θ1`, kV and degrees: the θ–V chart zoomed or panned to
//!   that window; absent, the default: the automatic window).
//!
//! * A/B comparison: `ab=1` says a design is pinned as **A**; A's design
//!   keys (the design keys above plus `scene`/`effects` and `material`) are
//!   written with the prefix `a.` (`a.h_a0=0.4`, `a.scene=limits`), against
//!   the same version-1 defaults as the plain keys. The plain keys stay
//!   the live design (**B**), so every ver=1 link keeps its meaning; the
//!   view settings are shared, there are no `a.vmax`, `a.ver`. An `a.` key
//!   of a design pins A even without `ab=1`; a bad or unknown one gets the
//!   same notice as the plain key, named with its prefix.
//!
//! Only values that differ from the version's defaults are written, in
//! shortest round-trip form, so decoding restores every digit.
//!
//! A link is untrusted input: [`decode`] never panics, caps its length and
//! the number of pairs, ignores unknown keys with a notice, and reports
//! each bad value by name while keeping the default for it.

use std::borrow::Cow;
use std::fmt;

use crate::design::map::MapOut;
use crate::model::materials::{material, MATERIALS};
use crate::model::params::{
    choice, clip_echo as clip, fmt_num, spec, why_not_a_number, BendLength, Group, Params, CHOICES,
    SPECS, TABLE2,
};
use crate::model::{Scene, SceneKind};
use crate::numerics::solver::{self, Method};

/// Current link format version.
pub const FORMAT_VERSION: u32 = 1;

/// Longest link accepted, characters. Real links are < 300.
pub const MAX_LINK_LEN: usize = 4096;

/// Most `key=value` pairs read from one link.
pub const MAX_PAIRS: usize = 64;

/// View settings that a link carries.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct View {
    /// Upper end of the θ–V plot, kV.
    pub vmax: f64,
    /// Points in the θ–V sweep.
    pub npts: usize,
    /// θ points in the energy plot.
    pub nth: usize,
    /// Solver options.
    pub tol: f64,
    pub method: Method,
    /// The θ–V chart on log–log axes (false: linear).
    pub loglog: bool,
    /// Top of the θ–V chart's θ axis, degrees (None: automatic).
    pub theta_max: Option<f64>,
    /// The parameter the θ–p chart is shown against (None: hidden).
    pub theta_p: Option<&'static str>,
    /// The design map's axes (None: the map is closed), its output and
    /// its cells per axis.
    pub map: Option<[MapAxis; 2]>,
    pub map_out: MapOut,
    pub map_n: usize,
    /// The θ–V chart's zoom/pan window, (V0, V1, θ0, θ1) in kV and
    /// degrees (None: the automatic window).
    pub zoom: Option<[f64; 4]>,
}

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

fn zoom_text(z: &[f64; 4]) -> String {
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
pub fn is_map_key(sp: &crate::model::params::ParamSpec) -> bool {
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

fn map_text(axes: &[MapAxis; 2]) -> String {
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

impl Default for View {
    fn default() -> Self {
        V1_DEFAULTS.view
    }
}

/// Everything a link describes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LinkState {
    pub params: Params,
    pub scene: Scene,
    pub view: View,
    /// The design pinned as A for an A/B comparison (the live design is
    /// B), or None.
    pub pinned: Option<Pinned>,
}

/// A design pinned as A: its parameters and scene (the view is shared
/// with the live design).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Pinned {
    pub params: Params,
    pub scene: Scene,
}

impl Pinned {
    /// The version-1 defaults' design, what `ab=1` alone pins.
    pub const DEFAULT: Pinned = Pinned {
        params: TABLE2,
        scene: Scene::SI,
    };

    /// Pins the design of `s`.
    pub fn of(s: &LinkState) -> Self {
        Pinned {
            params: s.params,
            scene: s.scene,
        }
    }
}

/// Prefix of the pinned design's (A's) keys in a link.
pub const PIN_PREFIX: &str = "a.";

/// The key that says a design is pinned (`ab=1`).
pub const PIN_KEY: &str = "ab";

/// Whether `key` (unprefixed) is a key of a design: what `a.` may prefix.
fn is_design_key(key: &str) -> bool {
    spec(key).is_some()
        || choice(key).is_some()
        || matches!(key, "material" | "bend_len" | "scene" | "effects")
}

impl Default for LinkState {
    fn default() -> Self {
        V1_DEFAULTS
    }
}

/// The defaults of format version 1. Frozen: change defaults by adding a
/// version, never by editing these.
pub const V1_DEFAULTS: LinkState = LinkState {
    params: TABLE2,
    // The SI's three terms: what "all effects" meant when ver=1 was frozen.
    scene: Scene::SI,
    view: View {
        vmax: 25.0,
        npts: 301,
        nth: 401,
        tol: 1e-12,
        method: Method::Newton,
        loglog: false,
        theta_max: None,
        theta_p: None,
        map: None,
        map_out: MapOut::ThetaDeg,
        map_n: 100,
        zoom: None,
    },
    pinned: None,
};

/// Something in a link that was not applied as given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Notice {
    /// A key the format does not know; ignored.
    UnknownKey { key: String },
    /// A value that does not parse or is out of range; the default kept.
    Invalid {
        key: String,
        value: String,
        message: String,
        kept: String,
    },
    /// A key given more than once; the last value wins.
    Repeated { key: String },
    /// A newer format version than this build knows; read as current.
    Version { given: String },
    /// The link was too long (`pairs` false: `len` characters, over
    /// [`MAX_LINK_LEN`]) or had too many pairs (`pairs` true: `len` pairs,
    /// over [`MAX_PAIRS`]).
    TooLong { len: usize, pairs: bool },
    /// Pairs with an empty key (`=`, `==x`): ignored, counted.
    NoKey { count: usize },
}

impl Notice {
    /// The key concerned, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            Notice::UnknownKey { key } | Notice::Invalid { key, .. } | Notice::Repeated { key } => {
                Some(key)
            }
            Notice::Version { .. } => Some("ver"),
            Notice::TooLong { .. } | Notice::NoKey { .. } => None,
        }
    }
}

impl fmt::Display for Notice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Notice::UnknownKey { key } => write!(f, "unknown key `{key}` ignored"),
            Notice::Invalid { key, value, message, kept } => {
                write!(f, "{key} = {value}: {message}; kept {kept}")
            }
            Notice::Repeated { key } => write!(f, "{key} given more than once; used the last value"),
            Notice::Version { given } => write!(
                f,
                "link format version `{given}` is not known to this build; read as version {FORMAT_VERSION}"
            ),
            Notice::TooLong { len, pairs: false } => write!(
                f,
                "link rejected: {len} characters exceeds the limit of {MAX_LINK_LEN} characters; defaults used"
            ),
            Notice::TooLong { len, pairs: true } => write!(
                f,
                "link rejected: {len} pairs exceeds the limit of {MAX_PAIRS} pairs; defaults used"
            ),
            Notice::NoKey { count: 1 } => write!(f, "1 pair without a key ignored"),
            Notice::NoKey { count } => write!(f, "{count} pairs without a key ignored"),
        }
    }
}

/// A decoded link: the state to apply, and what was not applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    pub state: LinkState,
    pub notices: Vec<Notice>,
}

impl Decoded {
    /// The first invalid value, for callers (the CLI) that refuse bad input.
    pub fn first_invalid(&self) -> Option<&Notice> {
        self.notices
            .iter()
            .find(|n| matches!(n, Notice::Invalid { .. } | Notice::TooLong { .. }))
    }
}

/// The query part of a full link, a `?query`, or a bare query. The fragment
/// (`#…`) is dropped.
pub fn query_of(input: &str) -> &str {
    let s = input.trim();
    // One pass over the bytes for the `#`, the first `?` and a "://"
    // (`dea batch` reads a query per line, and the three searches of
    // `split`, `find` and `contains` were ~5 % of it). All three are
    // ASCII, so every cut is at a char boundary.
    let b = s.as_bytes();
    let (mut end, mut question, mut scheme) = (b.len(), None, false);
    for (i, &c) in b.iter().enumerate() {
        match c {
            b'#' => {
                end = i;
                break;
            }
            b'?' if question.is_none() => question = Some(i),
            b':' if question.is_none() && b[i + 1..].starts_with(b"//") => scheme = true,
            _ => {}
        }
    }
    match question {
        Some(i) => &s[i + 1..end],
        // A bare URL without a query has no state; a bare query has no '/'.
        None if scheme => "",
        None => &s[..end],
    }
}

/// Decodes `%XX` escapes and `+` as space. Invalid escapes stay literal;
/// invalid UTF-8 becomes U+FFFD. Text with neither (nearly every key and
/// value) comes back borrowed: decoding a query allocated a `String` per
/// key and value, and more per pair while sorting them (~10 % of
/// `dea batch`).
fn percent_decode(s: &str) -> Cow<'_, str> {
    if !s.bytes().any(|c| c == b'+' || c == b'%') {
        return Cow::Borrowed(s);
    }
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = |c: u8| (c as char).to_digit(16);
                match (
                    b.get(i + 1).and_then(|&c| hex(c)),
                    b.get(i + 2).and_then(|&c| hex(c)),
                ) {
                    (Some(h), Some(l)) => {
                        out.push((h * 16 + l) as u8);
                        i += 3;
                        continue;
                    }
                    _ => out.push(b'%'),
                }
            }
            c => out.push(c),
        }
        i += 1;
    }
    Cow::Owned(String::from_utf8_lossy(&out).into_owned())
}

/// Escapes what must not appear raw in a query value. Keys and the values
/// this module writes are ASCII numbers and words, so this is rarely needed.
fn percent_encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.bytes() {
        if c.is_ascii_alphanumeric() || b"-._~,".contains(&c) {
            out.push(c as char);
        } else {
            out.push_str(&format!("%{c:02X}"));
        }
    }
    out
}

/// Parses a link, a `?query` or a bare query into a state and notices.
pub fn decode(input: &str) -> Decoded {
    let mut state = V1_DEFAULTS;
    let mut notices = Vec::new();
    let query = query_of(input);
    if input.len() > MAX_LINK_LEN {
        notices.push(Notice::TooLong {
            len: input.len(),
            pairs: false,
        });
        return Decoded { state, notices };
    }
    let pairs: Vec<&str> = query.split('&').filter(|p| !p.is_empty()).collect();
    if pairs.len() > MAX_PAIRS {
        notices.push(Notice::TooLong {
            len: pairs.len(),
            pairs: true,
        });
        return Decoded { state, notices };
    }
    let mut seen: Vec<Cow<str>> = Vec::new();
    let mut no_key = 0;
    // `scene` first: a link's `effects=` then makes it custom, whatever
    // the order of the two.
    // `scene` first, then `material` (a preset that later keys override),
    // then the rest in link order.
    let mut pairs = pairs;
    // (A's `a.scene` and `a.material` likewise, before A's other keys.)
    pairs.sort_by_key(|p| {
        let k = percent_decode(p.split('=').next().unwrap_or_default());
        match k.strip_prefix(PIN_PREFIX).unwrap_or(&k) {
            "scene" => 0,
            "material" => 1,
            _ => 2,
        }
    });
    for pair in pairs {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        let key = percent_decode(k);
        let value = percent_decode(v);
        // `=` or `==x`: nothing to name in a notice; counted once below.
        if key.trim().is_empty() {
            no_key += 1;
            continue;
        }
        if seen.contains(&key) {
            if !notices
                .iter()
                .any(|n| matches!(n, Notice::Repeated { key: r } if *r == key))
            {
                notices.push(Notice::Repeated { key: clip(&key) });
            }
        } else if seen.len() < MAX_PAIRS {
            seen.push(key.clone());
        }
        if let Err(n) = apply(&mut state, &key, &value) {
            notices.push(n);
        }
    }
    if no_key > 0 {
        notices.push(Notice::NoKey { count: no_key });
    }
    Decoded { state, notices }
}

/// Applies one pair, or says why not (leaving the state as it was).
fn apply(state: &mut LinkState, key: &str, value: &str) -> Result<(), Notice> {
    if key == PIN_KEY {
        return match value.trim() {
            "1" => {
                state.pinned.get_or_insert(Pinned::DEFAULT);
                Ok(())
            }
            "0" => Ok(()),
            _ => Err(Notice::Invalid {
                key: key.into(),
                value: clip(value.trim()),
                message: "must be `1` (a design pinned as A) or `0`".into(),
                kept: if state.pinned.is_some() { "1" } else { "0" }.into(),
            }),
        };
    }
    if let Some(bare) = key.strip_prefix(PIN_PREFIX) {
        if !is_design_key(bare) {
            return Err(Notice::UnknownKey { key: clip(key) });
        }
        // A's key applies to A's design by the plain key's own rules; the
        // notice names the prefixed key.
        let pin = state.pinned.unwrap_or(Pinned::DEFAULT);
        let mut a = LinkState {
            params: pin.params,
            scene: pin.scene,
            view: state.view,
            pinned: None,
        };
        let r = apply(&mut a, bare, value);
        state.pinned = Some(Pinned::of(&a));
        return r.map_err(|n| match n {
            Notice::Invalid {
                key,
                value,
                message,
                kept,
            } => Notice::Invalid {
                key: clip(&format!("{PIN_PREFIX}{key}")),
                value,
                message,
                kept,
            },
            other => other,
        });
    }
    let invalid = |message: String, kept: String| Notice::Invalid {
        key: clip(key),
        value: clip(value.trim()),
        message,
        kept,
    };
    if let Some(sp) = spec(key) {
        // The kept value is formatted only for a notice (formatting it for
        // every key was ~5 % of `dea batch`).
        let v = sp
            .parse(value)
            .map_err(|e| invalid(e.message, fmt_num(sp.value(&state.params))))?;
        sp.put(&mut state.params, v);
        return Ok(());
    }
    if let Some(c) = choice(key) {
        let kept = c.value(&state.params).to_string();
        let i = c.parse(value).map_err(|e| invalid(e.message, kept))?;
        c.put(&mut state.params, i);
        return Ok(());
    }
    if key == "material" {
        let kept = state.params.material().key.to_string();
        let i = material(value.trim()).map_err(|m| invalid(m, kept))?;
        MATERIALS[i].apply(i, &mut state.params);
        return Ok(());
    }
    match key {
        "ver" => {
            if value.trim() != FORMAT_VERSION.to_string() {
                return Err(Notice::Version { given: clip(value) });
            }
        }
        "bend_len" => {
            let kept = state.params.bend_len.key().to_string();
            state.params.bend_len =
                BendLength::parse(value.trim()).map_err(|e| invalid(e.message, kept))?;
        }
        "scene" => {
            let kept = state.scene.def().key.to_string();
            state.scene = Scene::from_key(value.trim()).map_err(|m| invalid(m, kept))?;
        }
        "effects" => {
            let kept = state.scene.keys();
            state.scene = Scene::parse(value).map_err(|m| invalid(m, kept))?;
        }
        "vmax" => {
            let kept = fmt_num(state.view.vmax);
            state.view.vmax =
                parse_f64_in(value, VMAX_RANGE, "kV").map_err(|m| invalid(m, kept))?;
        }
        "npts" => {
            let kept = state.view.npts.to_string();
            state.view.npts = parse_count(value, NPTS_RANGE).map_err(|m| invalid(m, kept))?;
        }
        "nth" => {
            let kept = state.view.nth.to_string();
            state.view.nth = parse_count(value, NTH_RANGE).map_err(|m| invalid(m, kept))?;
        }
        "tol" => {
            let kept = fmt_num(state.view.tol);
            state.view.tol = parse_f64_in(value, solver::Options::TOL_RANGE, "")
                .map_err(|m| invalid(m, kept))?;
        }
        "method" => {
            let kept = state.view.method.key().to_string();
            state.view.method =
                Method::parse(value.trim()).ok_or_else(|| invalid(Method::choices(), kept))?;
        }
        "loglog" => {
            let kept = u8::from(state.view.loglog).to_string();
            state.view.loglog = match value.trim() {
                "1" | "true" => true,
                "0" | "false" => false,
                _ => return Err(invalid("must be `0` or `1`".into(), kept)),
            };
        }
        "theta_max" => {
            let kept = state.view.theta_max.map_or("auto".into(), fmt_num);
            state.view.theta_max = parse_theta_max(value).map_err(|m| invalid(m, kept))?;
        }
        "theta_p" => {
            let kept = state.view.theta_p.unwrap_or("off").to_string();
            state.view.theta_p = parse_theta_p(value).map_err(|m| invalid(m, kept))?;
        }
        "map" => {
            let kept = state.view.map.as_ref().map_or("off".into(), map_text);
            state.view.map = parse_map(value).map_err(|m| invalid(m, kept))?;
        }
        "zoom" => {
            let kept = state.view.zoom.as_ref().map_or("auto".into(), zoom_text);
            state.view.zoom = parse_zoom(value).map_err(|m| invalid(m, kept))?;
        }
        "map_out" => {
            let kept = state.view.map_out.key().to_string();
            state.view.map_out = MapOut::parse(value.trim()).ok_or_else(|| {
                invalid(
                    "must be `theta_deg`, `limit_kV` or `field_over_breakdown`".into(),
                    kept,
                )
            })?;
        }
        "map_n" => {
            let kept = state.view.map_n.to_string();
            state.view.map_n = value
                .trim()
                .parse::<usize>()
                .ok()
                .filter(|n| MAP_SIZES.contains(n))
                .ok_or_else(|| invalid("must be 25, 50, 100, 150 or 200".into(), kept))?;
        }
        _ => return Err(Notice::UnknownKey { key: clip(key) }),
    }
    Ok(())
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

/// Encodes a state as a query string (without `?`): `ver` first, then only
/// the values that differ from the version-1 defaults.
pub fn encode(state: &LinkState) -> String {
    let d = &V1_DEFAULTS;
    let mut out = vec![format!("ver={FORMAT_VERSION}")];
    encode_design(&mut out, &state.params, state.scene, "");
    let v = &state.view;
    if v.vmax.to_bits() != d.view.vmax.to_bits() {
        out.push(format!("vmax={}", fmt_num(v.vmax)));
    }
    if v.npts != d.view.npts {
        out.push(format!("npts={}", v.npts));
    }
    if v.nth != d.view.nth {
        out.push(format!("nth={}", v.nth));
    }
    if v.tol.to_bits() != d.view.tol.to_bits() {
        out.push(format!("tol={}", fmt_num(v.tol)));
    }
    if v.method != d.view.method {
        out.push(format!("method={}", v.method.key()));
    }
    if v.loglog != d.view.loglog {
        out.push(format!("loglog={}", u8::from(v.loglog)));
    }
    if let Some(t) = v.theta_max {
        out.push(format!("theta_max={}", fmt_num(t)));
    }
    if let Some(k) = v.theta_p {
        out.push(format!("theta_p={k}"));
    }
    if let Some(z) = &v.zoom {
        out.push(format!("zoom={}", zoom_text(z)));
    }
    if let Some(axes) = &v.map {
        out.push(format!("map={}", map_text(axes)));
        if v.map_out != d.view.map_out {
            out.push(format!("map_out={}", v.map_out.key()));
        }
        if v.map_n != d.view.map_n {
            out.push(format!("map_n={}", v.map_n));
        }
    }
    if let Some(pin) = &state.pinned {
        out.push(format!("{PIN_KEY}=1"));
        encode_design(&mut out, &pin.params, pin.scene, PIN_PREFIX);
    }
    out.join("&")
}

/// Appends a design's keys (`prefix` before each) where they differ from
/// the version-1 defaults: a preset, then only what differs from it.
fn encode_design(out: &mut Vec<String>, params: &Params, scene: Scene, prefix: &str) {
    let d = &V1_DEFAULTS;
    let m = params.material as usize;
    let base = if m == 0 {
        d.params
    } else {
        out.push(format!("{prefix}material={}", MATERIALS[m].key));
        d.params.with_material(m)
    };
    for sp in SPECS {
        let v = sp.value(params);
        if v.to_bits() != sp.value(&base).to_bits() {
            out.push(format!("{prefix}{}={}", sp.key, fmt_num(v)));
        }
    }
    for c in CHOICES {
        if c.value(params) != c.value(&base) {
            out.push(format!("{prefix}{}={}", c.key, c.value(params)));
        }
    }
    if params.bend_len != d.params.bend_len {
        out.push(format!("{prefix}bend_len={}", params.bend_len.key()));
    }
    if scene != d.scene {
        match scene.kind() {
            SceneKind::Custom => {
                out.push(format!("{prefix}effects={}", percent_encode(&scene.keys())))
            }
            _ => out.push(format!("{prefix}scene={}", scene.def().key)),
        }
    }
}

/// The full state as JSON with the link keys and a `ver` key: every value
/// written, defaults included, so the file documents itself.
pub fn to_json(state: &LinkState) -> String {
    let mut m = serde_json::Map::new();
    m.insert("ver".into(), FORMAT_VERSION.into());
    for sp in SPECS {
        m.insert(sp.key.into(), sp.value(&state.params).into());
    }
    m.insert("bend_len".into(), state.params.bend_len.key().into());
    for c in CHOICES {
        m.insert(c.key.into(), c.value(&state.params).into());
    }
    m.insert("material".into(), state.params.material().key.into());
    m.insert("scene".into(), state.scene.def().key.into());
    m.insert("effects".into(), state.scene.keys().into());
    let v = &state.view;
    m.insert("vmax".into(), v.vmax.into());
    m.insert("npts".into(), v.npts.into());
    m.insert("nth".into(), v.nth.into());
    m.insert("tol".into(), v.tol.into());
    m.insert("method".into(), v.method.key().into());
    m.insert("loglog".into(), v.loglog.into());
    m.insert(
        "theta_max".into(),
        v.theta_max.map_or_else(|| "auto".into(), Into::into),
    );
    m.insert("theta_p".into(), v.theta_p.unwrap_or("off").into());
    m.insert(
        "map".into(),
        v.map.as_ref().map_or("off".into(), map_text).into(),
    );
    m.insert("map_out".into(), v.map_out.key().into());
    m.insert(
        "zoom".into(),
        v.zoom.as_ref().map_or("auto".into(), zoom_text).into(),
    );
    m.insert("map_n".into(), v.map_n.into());
    serde_json::to_string_pretty(&serde_json::Value::Object(m)).unwrap_or_default()
}

/// Reads JSON written by [`to_json`] (or by hand) through the same rules
/// as a link: each value checked by key, unknown keys and bad values
/// reported, the rest applied. Only a document that is not a JSON object
/// is an error.
pub fn from_json(text: &str) -> Result<Decoded, String> {
    from_json_over(text, &V1_DEFAULTS)
}

/// [`from_json`] over `base` instead of the defaults: a file that gives
/// only some keys changes only those, and a notice's "kept" names the
/// value of `base` (the page imports over its current state).
pub fn from_json_over(text: &str, base: &LinkState) -> Result<Decoded, String> {
    if text.len() > 64 * MAX_LINK_LEN {
        return Err(format!("file too large ({} bytes)", text.len()));
    }
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let obj = value
        .as_object()
        .ok_or("expected a JSON object of parameters")?;
    let mut state = *base;
    let mut notices = Vec::new();
    // `scene` first, then the rest, then `effects` (a custom set).
    let order = |k: &str| match k {
        "scene" => 0,
        "material" => 1,
        "effects" => 3,
        _ => 2,
    };
    let mut entries: Vec<_> = obj.iter().take(MAX_PAIRS).collect();
    entries.sort_by_key(|(k, _)| order(k));
    for (k, v) in entries {
        let text = match v {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Number(n) => n.to_string(),
            serde_json::Value::Array(a) if k == "effects" => a
                .iter()
                .map(|x| x.as_str().unwrap_or("?").to_string())
                .collect::<Vec<_>>()
                .join(","),
            other => other.to_string(),
        };
        // The export writes a built-in scene's effects too (to be read):
        // the same effects as the scene the file names keep that scene,
        // instead of making it a custom one.
        if k == "effects"
            && obj.contains_key("scene")
            && Scene::parse(&text).is_ok_and(|e| e.keys() == state.scene.keys())
        {
            continue;
        }
        if let Err(n) = apply(&mut state, k, &text) {
            notices.push(n);
        }
    }
    if obj.len() > MAX_PAIRS {
        notices.push(Notice::TooLong {
            len: obj.len(),
            pairs: true,
        });
    }
    Ok(Decoded { state, notices })
}

impl LinkState {
    /// Solver options from the view settings.
    pub fn solver_options(&self) -> solver::Options {
        solver::Options {
            tol: self.view.tol,
            method: self.view.method,
            ..solver::Options::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_links_and_bare_queries_read_the_same() {
        let a = decode("https://example.org/dea/?V=6.5&h_a0=0.4&bend_len=opp#top");
        let b = decode("V=6.5&h_a0=0.4&bend_len=opp");
        let c = decode("?V=6.5&h_a0=0.4&bend_len=opp");
        assert_eq!(a, b);
        assert_eq!(b, c);
        assert!(a.notices.is_empty(), "{:?}", a.notices);
        assert_eq!(a.state.params.v_kv, 6.5);
        assert_eq!(a.state.params.bend_len, BendLength::Opp);
        assert_eq!(decode("https://example.org/").state, V1_DEFAULTS);
    }

    /// The one-pass `query_of` cuts where `split('#')`, `find('?')` and
    /// `contains("://")` did.
    #[test]
    fn query_of_cuts_as_the_three_searches_did() {
        fn old(input: &str) -> &str {
            let s = input.trim();
            let s = s.split('#').next().unwrap_or("");
            match s.find('?') {
                Some(i) => &s[i + 1..],
                None if s.contains("://") => "",
                None => s,
            }
        }
        for q in [
            "",
            " ",
            "#",
            "?",
            "V=5",
            " V=5&h_a0=0.4 ",
            "a#b?c",
            "a?b#c",
            "x://y",
            "x:/y",
            "x:",
            "x:/",
            "?a=1#f",
            "https://h/?q=1?x=2#z",
            "https://h/#?V=1",
            "https://h/",
            "a?b://c",
            "a://b?c=1",
            "é?V=5#ü",
            "V=5#://",
            ":",
            "::///",
        ] {
            assert_eq!(query_of(q), old(q), "{q:?}");
        }
    }

    #[test]
    fn every_number_says_why_it_is_not_one() {
        // A decimal comma gets the hint that fixes it, in a design key and
        // in the view's number keys alike; a fraction where a count goes
        // says so.
        for (q, want) in [
            (
                "V=5,5",
                "V = 5,5: not a number: use a point for decimals; must be",
            ),
            (
                "vmax=5,5",
                "vmax = 5,5: not a number: use a point for decimals; must be",
            ),
            (
                "npts=5,5",
                "npts = 5,5: not a number: use a point for decimals; must be",
            ),
            (
                "tol=1,5e-6",
                "tol = 1,5e-6: not a number: use a point for decimals; must be",
            ),
            (
                "npts=2.5",
                "npts = 2.5: not a whole number; must be a whole number",
            ),
            ("V=abc", "V = abc: not a number; must be"),
        ] {
            let d = decode(&format!("ver=1&{q}"));
            let t = d.notices[0].to_string();
            assert!(t.starts_with(want), "{q}: {t}");
        }
    }

    #[test]
    fn notices_escape_control_and_bidi_characters() {
        // U+202E (right-to-left override) in a key would print the rest of
        // the notice backwards; a newline or U+2066 (isolate) in a value
        // would break or hide it.
        let d = decode("ver=1&%E2%80%AE=1&V=5%0A%E2%81%A6x");
        let texts: Vec<String> = d.notices.iter().map(|n| n.to_string()).collect();
        assert_eq!(texts[0], "unknown key `\\u{202e}` ignored");
        assert!(
            texts[1].starts_with("V = 5\\u{a}\\u{2066}x: "),
            "{}",
            texts[1]
        );
        for t in &texts {
            assert!(
                !t.chars().any(|c| c.is_control()
                    || ('\u{2066}'..='\u{2069}').contains(&c)
                    || c == '\u{202e}'),
                "{t:?}"
            );
        }
    }

    #[test]
    fn bad_values_are_named_and_the_rest_applies() {
        let d = decode("h_a0=-3&V=7&zzz=1&bend_len=arc");
        assert_eq!(d.state.params.v_kv, 7.0);
        assert_eq!(d.state.params.h_a0, 0.5);
        let texts: Vec<String> = d.notices.iter().map(|n| n.to_string()).collect();
        assert_eq!(
            texts,
            [
                "h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm; kept 0.5",
                "unknown key `zzz` ignored",
                "bend_len = arc: must be `deformed` or `opp`; kept deformed",
            ]
        );
    }

    #[test]
    fn encoding_writes_only_changes() {
        assert_eq!(encode(&V1_DEFAULTS), "ver=1");
        let mut s = V1_DEFAULTS;
        s.params.v_kv = 6.5;
        s.params.bend_len = BendLength::Opp;
        s.view.npts = 500;
        assert_eq!(encode(&s), "ver=1&V=6.5&bend_len=opp&npts=500");
        assert_eq!(decode(&encode(&s)).state, s);
        s.view.loglog = true;
        assert_eq!(encode(&s), "ver=1&V=6.5&bend_len=opp&npts=500&loglog=1");
        assert_eq!(decode(&encode(&s)).state, s);
    }

    #[test]
    fn loglog_is_a_view_flag() {
        const { assert!(!V1_DEFAULTS.view.loglog) };
        assert!(decode("loglog=1").state.view.loglog);
        assert!(!decode("loglog=0").state.view.loglog);
        assert!(decode("loglog=true").state.view.loglog);
        assert_eq!(decode("loglog=0").notices, []);
        assert_eq!(encode(&decode("loglog=0").state), "ver=1");
        for bad in ["2", "yes", "", "-1", "1.0"] {
            let d = decode(&format!("loglog={bad}&V=6"));
            assert!(!d.state.view.loglog, "{bad}");
            assert_eq!(d.state.params.v_kv, 6.0);
            let texts: Vec<String> = d.notices.iter().map(|n| n.to_string()).collect();
            assert_eq!(
                texts,
                [format!("loglog = {bad}: must be `0` or `1`; kept 0")]
            );
        }
        // A link already on log–log keeps it when a later value is bad.
        let d = decode("loglog=1&loglog=x");
        assert!(d.state.view.loglog);
        assert_eq!(d.notices.len(), 2);
    }

    #[test]
    fn json_round_trip_and_checks() {
        let mut s = V1_DEFAULTS;
        s.params.h_a0 = 0.123456789;
        s.scene = Scene::of(&[crate::model::Effect::Electric]);
        s.view.method = Method::Bisection;
        s.view.loglog = true;
        assert!(to_json(&s).contains("\"loglog\": true"));
        let d = from_json(&to_json(&s)).unwrap();
        assert!(d.notices.is_empty(), "{:?}", d.notices);
        assert_eq!(d.state, s);
        // An export of a built-in scene (which lists its effects too)
        // reads back as that scene, not as a custom one.
        for sc in [Scene::SI, Scene::from_key("limits").unwrap()] {
            let t = LinkState {
                scene: sc,
                ..V1_DEFAULTS
            };
            assert_eq!(from_json(&to_json(&t)).unwrap().state.scene, sc);
        }
        // Other effects than the named scene's make a custom one, as in links.
        let d = from_json(r#"{"scene": "si", "effects": "strain,electric"}"#).unwrap();
        assert_eq!(
            d.state.scene,
            Scene::of(&[crate::model::Effect::Strain, crate::model::Effect::Electric])
        );
        let d = from_json(r#"{"V": -2, "Y": "0.5", "x": 1}"#).unwrap();
        assert_eq!(d.state.params.y, 0.5);
        assert_eq!(d.state.params.v_kv, 5.0);
        assert_eq!(d.notices[0].key(), Some("V"));
        assert_eq!(d.notices[1], Notice::UnknownKey { key: "x".into() });
        assert!(from_json("[1,2]").is_err());
        assert!(from_json("{").is_err());
    }

    #[test]
    fn theta_max_is_written_only_when_set_and_read_back() {
        // Automatic (the ver=1 meaning of every link without the key): not
        // written; `auto` reads as automatic too.
        assert!(!encode(&V1_DEFAULTS).contains("theta_max"));
        let d = decode("theta_max=auto&V=6");
        assert!(d.notices.is_empty(), "{:?}", d.notices);
        assert_eq!(d.state.view.theta_max, None);
        let mut s = V1_DEFAULTS;
        for t in [90.0, 0.01, 1e7, 123.456789012345] {
            s.view.theta_max = Some(t);
            let q = encode(&s);
            assert!(q.contains(&format!("theta_max={}", fmt_num(t))), "{q}");
            let d = decode(&q);
            assert!(d.notices.is_empty(), "{:?}", d.notices);
            assert_eq!(d.state, s);
            let j = from_json(&to_json(&s)).unwrap();
            assert!(j.notices.is_empty(), "{:?}", j.notices);
            assert_eq!(j.state, s);
        }
        s.view.theta_max = None;
        assert!(to_json(&s).contains("\"theta_max\": \"auto\""));
        assert_eq!(from_json(&to_json(&s)).unwrap().state, s);
    }

    #[test]
    fn bad_theta_max_is_named_and_kept() {
        for bad in ["-5", "0", "1e308", "NaN", "inf", "ninety", "0.009"] {
            let d = decode(&format!("V=6&theta_max={bad}&theta_max_x=1"));
            assert_eq!(d.state.view.theta_max, None, "{bad}");
            assert_eq!(d.state.params.v_kv, 6.0, "the rest applies ({bad})");
            let n = d
                .notices
                .iter()
                .find(|n| n.key() == Some("theta_max"))
                .unwrap();
            let text = n.to_string();
            assert!(text.starts_with("theta_max = "), "{text}");
            assert!(
                text.contains("must be ≥ 0.01 and ≤ 1e7 degrees, or `auto`; kept auto"),
                "{text}"
            );
        }
        // A good value then a bad one: the notice keeps the good one.
        let d = decode("theta_max=45&theta_max=-1");
        assert_eq!(d.state.view.theta_max, Some(45.0));
        assert!(
            d.notices.iter().any(|n| n.to_string().ends_with("kept 45")),
            "{:?}",
            d.notices
        );
    }

    /// Asserts that a decode's (first) invalid-value notice names `key`,
    /// says `says` and keeps `kept`: "key = value: …says…; kept …kept".
    fn assert_named(d: &Decoded, key: &str, says: &str, kept: &str) {
        let n = d
            .notices
            .iter()
            .find(|n| matches!(n, Notice::Invalid { .. }))
            .expect("an invalid-value notice")
            .to_string();
        assert!(
            n.starts_with(&format!("{key} = "))
                && n.contains(says)
                && n.ends_with(&format!("kept {kept}")),
            "{n}"
        );
    }

    #[test]
    fn theta_p_names_a_design_key_or_off() {
        assert!(!encode(&V1_DEFAULTS).contains("theta_p"));
        let mut s = V1_DEFAULTS;
        for k in ["h_a0", "l_opp", "c1", "E_b"] {
            s.view.theta_p = Some(spec(k).unwrap().key);
            let q = encode(&s);
            assert!(q.ends_with(&format!("theta_p={k}")), "{q}");
            let d = decode(&q);
            assert!(d.notices.is_empty(), "{:?}", d.notices);
            assert_eq!(d.state, s);
            assert_eq!(from_json(&to_json(&s)).unwrap().state, s);
        }
        s.view.theta_p = None;
        assert!(to_json(&s).contains("\"theta_p\": \"off\""));
        assert_eq!(decode("theta_p=off").state.view.theta_p, None);
        for (bad, says) in [
            ("V", "V is the drive"),
            ("F_tip", "F_tip is the drive"),
            ("bend_len", "not a numeric design key"),
            ("x", "not a numeric design key"),
            ("<b>", "not a numeric design key"),
        ] {
            let d = decode(&format!("theta_p=l_opp&theta_p={bad}"));
            assert_eq!(
                d.state.view.theta_p,
                Some("l_opp"),
                "{bad}: the good value kept"
            );
            assert_named(&d, "theta_p", says, "l_opp");
        }
    }

    #[test]
    fn map_carries_the_axes_output_and_grid_and_round_trips() {
        assert!(!encode(&V1_DEFAULTS).contains("map"));
        let mut s = V1_DEFAULTS;
        // The output and grid alone are not written: the map is closed.
        s.view.map_out = MapOut::LimitKv;
        s.view.map_n = 50;
        assert!(!encode(&s).contains("map"));
        let axes = [
            MapAxis {
                key: spec("h_a0").unwrap().key,
                from: 0.05,
                to: 2.0,
            },
            MapAxis {
                key: spec("c1").unwrap().key,
                from: 0.1 / 3.0,
                to: 0.09,
            },
        ];
        s.view.map = Some(axes);
        let q = encode(&s);
        // Shortest round-trip decimals, as the CLI's --x/--y take them.
        assert!(
            q.ends_with("map=h_a0:0.05:2,c1:0.03333333333333333:0.09&map_out=limit_kV&map_n=50"),
            "{q}"
        );
        let d = decode(&q);
        assert!(d.notices.is_empty(), "{:?}", d.notices);
        assert_eq!(d.state, s);
        assert_eq!(from_json(&to_json(&s)).unwrap().state, s);
        // Defaults of output and grid are left out.
        s.view.map_out = MapOut::ThetaDeg;
        s.view.map_n = 100;
        assert!(encode(&s).ends_with("c1:0.03333333333333333:0.09"));
        assert_eq!(decode("map=off").state.view.map, None);
        assert!(to_json(&V1_DEFAULTS).contains("\"map\": \"off\""));
    }

    #[test]
    fn a_bad_map_is_named_and_the_last_good_one_kept() {
        let good = "map=h_a0:0.1:0.9,h_p0:0.2:1";
        for (bad, says) in [
            ("h_a0:0.1:0.9", "expected KEYX:FROM:TO,KEYY:FROM:TO"),
            ("h_a0:0.1,h_p0:0.2:1", "x: expected KEY:FROM:TO"),
            (
                "V:1:2,h_p0:0.2:1",
                "x: `V` is not a geometry or material key",
            ),
            (
                "h_a0:0.1:0.9,c2:-1:1",
                "y: `c2` is not a geometry or material key",
            ),
            (
                "h_a0:0:0.9,h_p0:0.2:1",
                "x from (h_a0): `0` must be ≥ 0.001",
            ),
            ("h_a0:0.1:9,h_p0:0.2:1", "x to (h_a0): `9` must be"),
            ("h_a0:0.1:0.9,h_p0:x:1", "y from (h_p0): `x` not a number"),
            (
                "h_a0:0.9:0.1,h_p0:0.2:1",
                "x (h_a0): from 0.9 must be below to 0.1",
            ),
            ("h_a0:0.1:0.9,h_a0:0.2:1", "x and y are both h_a0"),
        ] {
            let d = decode(&format!("{good}&map={bad}"));
            let v = d.state.view.map.expect("the good map kept");
            assert_eq!(
                (v[0].key, v[0].from, v[1].key, v[1].to),
                ("h_a0", 0.1, "h_p0", 1.0),
                "{bad}"
            );
            assert_named(&d, "map", says, "h_a0:0.1:0.9,h_p0:0.2:1");
        }
        for (bad, kept) in [
            ("map_out=theta", "kept theta_deg"),
            ("map_n=99", "kept 100"),
            ("map_n=1e9", "kept 100"),
        ] {
            let d = decode(&format!("{good}&{bad}"));
            let n = d
                .notices
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("; ");
            assert!(n.contains(kept), "{bad}: {n}");
        }
    }

    #[test]
    fn zoom_round_trips_and_bad_windows_are_named() {
        assert!(!encode(&V1_DEFAULTS).contains("zoom"));
        let mut s = V1_DEFAULTS;
        s.view.zoom = Some([15.5, 22.0, -3.25, 2.0e4]);
        let q = encode(&s);
        assert!(q.ends_with("zoom=15.5:22,-3.25:20000"), "{q}");
        let d = decode(&q);
        assert!(d.notices.is_empty(), "{:?}", d.notices);
        assert_eq!(d.state, s);
        assert_eq!(from_json(&to_json(&s)).unwrap().state, s);
        assert_eq!(decode("zoom=auto").state.view.zoom, None);
        // What the chart may store: only windows that read back.
        assert!(zoom_ok(&[15.5, 22.0, -3.25, 2.0e4]));
        assert!(!zoom_ok(&[0.0, 25.0, 0.0, 1.6e7]), "zoomed out past ±1e7");
        assert!(
            !zoom_ok(&[1.0, 1.0 + 1e-9, 0.0, 1.0]),
            "narrower than the chart draws"
        );
        assert!(!zoom_ok(&[f64::NAN, 1.0, 0.0, 1.0]));
        for (bad, says) in [
            ("15:22", "expected V0:V1,θ0:θ1"),
            ("15,0:100", "V: expected FROM:TO (kV)"),
            ("22:15,0:100", "V: from 22 must be below to 15"),
            ("1:2,5:5", "θ: from 5 must be below to 5"),
            ("1:2,0:nan", "θ: `nan` is not a number"),
            ("1:2,0:1e8", "θ: `1e8` is not a number within ±1e7"),
            (
                "1:1.0000000001,0:1",
                "V: from 1 must be below to 1.0000000001",
            ),
        ] {
            let d = decode(&format!("zoom=1:2,3:4&zoom={bad}"));
            assert_eq!(d.state.view.zoom, Some([1.0, 2.0, 3.0, 4.0]), "{bad}");
            assert_named(&d, "zoom", says, "1:2,3:4");
        }
    }

    #[test]
    fn percent_escapes() {
        assert_eq!(percent_decode("%3Cscript%3E+x"), "<script> x");
        assert_eq!(percent_decode("%"), "%");
        assert_eq!(percent_decode("%4"), "%4");
        assert_eq!(percent_decode("%zz1"), "%zz1");
        assert_eq!(percent_decode("%C3%A9"), "é");
        assert_eq!(percent_decode("%FF"), "\u{FFFD}");
    }

    #[test]
    fn hostile_links_are_capped() {
        let long = format!("V={}", "1".repeat(MAX_LINK_LEN));
        let d = decode(&long);
        assert_eq!(d.state, V1_DEFAULTS);
        assert!(matches!(d.notices[..], [Notice::TooLong { .. }]));
        let many = vec!["V=1"; MAX_PAIRS + 1].join("&");
        assert!(matches!(
            decode(&many).notices[..],
            [Notice::TooLong { .. }]
        ));
        // The two limits are named apart.
        let texts: Vec<String> = decode(&many)
            .notices
            .iter()
            .map(|n| n.to_string())
            .collect();
        assert_eq!(
            texts,
            ["link rejected: 65 pairs exceeds the limit of 64 pairs; defaults used"]
        );
        assert_eq!(
            d.notices[0].to_string(),
            format!(
                "link rejected: {} characters exceeds the limit of 4096 characters; defaults used",
                long.len()
            )
        );
        let d = decode("npts=100000000&vmax=1e300");
        assert_eq!(d.state.view, V1_DEFAULTS.view);
        assert_eq!(d.notices.len(), 2);
    }

    #[test]
    fn pairs_without_a_key_are_counted_not_named() {
        let d = decode("?ver=1&V=6&&&&=&==");
        assert_eq!(d.state.params.v_kv, 6.0);
        let texts: Vec<String> = d.notices.iter().map(|n| n.to_string()).collect();
        assert_eq!(texts, ["2 pairs without a key ignored"]);
        assert_eq!(
            decode("=5").notices[0].to_string(),
            "1 pair without a key ignored"
        );
    }

    #[test]
    fn json_over_a_base_keeps_what_the_file_does_not_give() {
        let mut base = V1_DEFAULTS;
        base.params.v_kv = 8.0;
        base.params.l_opp = 90.0;
        let d = from_json_over(r#"{"V": -1, "h_a0": 0.3}"#, &base).unwrap();
        assert_eq!(d.state.params.l_opp, 90.0);
        assert_eq!(d.state.params.h_a0, 0.3);
        assert_eq!(d.state.params.v_kv, 8.0);
        assert_eq!(
            d.notices[0].to_string(),
            "V = -1: must be ≥ 0 and ≤ 100 kV; kept 8"
        );
    }

    #[test]
    fn numbers_in_links_take_the_shorter_form() {
        let mut s = V1_DEFAULTS;
        s.params.v_kv = 1e-300;
        s.view.tol = 1e-15;
        assert_eq!(encode(&s), "ver=1&V=1e-300&tol=1e-15");
        assert_eq!(decode(&encode(&s)).state, s);
        s.params.v_kv = 5e-324;
        assert_eq!(decode(&encode(&s)).state, s);
        let d = decode("tol=1");
        assert_eq!(
            d.notices[0].to_string(),
            "tol = 1: must be ≥ 1e-15 and ≤ 0.1; kept 1e-12"
        );
    }
}
