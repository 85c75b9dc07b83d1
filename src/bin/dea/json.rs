//! The `dea solve` object, built once and written two ways.
//!
//! [`super::solve_into`] puts each field into an [`Obj`]. `dea solve` puts
//! them into a `serde_json::Map` and prints the `Value` (the reference:
//! serde_json's own key order and number formatting). `dea batch` puts them
//! into a [`Fast`] object, which writes the same bytes directly: keys in
//! the `Map`'s order (sorted by bytes, a later value for a key replacing
//! the earlier one), floats in zmij's shortest form as serde_json prints
//! them (`null` for NaN and infinities), integers, strings escaped as
//! serde_json does. That skips the ~30 `String` keys and the `BTreeMap`
//! per design, which were ~40 % of `dea batch`. `tests/batch.rs` checks the
//! two byte for byte over many random designs in every scene.

use serde_json::{Map, Value};

/// One field's value.
pub(crate) enum Val {
    Null,
    Bool(bool),
    /// A number; NaN and infinities are `null` (as `json!(x)`).
    F64(f64),
    U64(u64),
    Static(&'static str),
    Str(String),
    /// A nested object (keys sorted when written, as serde_json's `Map`).
    Map(Vec<(&'static str, Val)>),
    /// Anything else, already a `Value` (rare fields: reasons, `invalid`).
    Json(Value),
}

impl From<f64> for Val {
    fn from(x: f64) -> Self {
        Val::F64(x)
    }
}

impl From<Option<f64>> for Val {
    fn from(x: Option<f64>) -> Self {
        x.map_or(Val::Null, Val::F64)
    }
}

impl From<u32> for Val {
    fn from(x: u32) -> Self {
        Val::U64(u64::from(x))
    }
}

impl From<u64> for Val {
    fn from(x: u64) -> Self {
        Val::U64(x)
    }
}

impl From<bool> for Val {
    fn from(x: bool) -> Self {
        Val::Bool(x)
    }
}

impl From<&'static str> for Val {
    fn from(x: &'static str) -> Self {
        Val::Static(x)
    }
}

impl From<Option<&'static str>> for Val {
    fn from(x: Option<&'static str>) -> Self {
        x.map_or(Val::Null, Val::Static)
    }
}

impl From<String> for Val {
    fn from(x: String) -> Self {
        Val::Str(x)
    }
}

impl Val {
    /// The same value as a `serde_json::Value` (what `json!` would build).
    pub(crate) fn into_value(self) -> Value {
        match self {
            Val::Null => Value::Null,
            Val::Bool(b) => Value::Bool(b),
            Val::F64(x) => serde_json::json!(x),
            Val::U64(n) => Value::from(n),
            Val::Static(s) => Value::from(s),
            Val::Str(s) => Value::String(s),
            Val::Map(m) => Value::Object(
                m.into_iter()
                    .map(|(k, v)| (k.to_string(), v.into_value()))
                    .collect(),
            ),
            Val::Json(v) => v,
        }
    }

    /// Appends this value's JSON text.
    pub(crate) fn write(&self, out: &mut Vec<u8>) {
        match self {
            Val::Null => out.extend_from_slice(b"null"),
            Val::Bool(true) => out.extend_from_slice(b"true"),
            Val::Bool(false) => out.extend_from_slice(b"false"),
            Val::F64(x) => push_number(out, *x),
            Val::U64(n) => push_u64(out, *n),
            Val::Static(s) => push_string(out, s),
            Val::Str(s) => push_string(out, s),
            Val::Map(m) => {
                let mut order: Vec<usize> = (0..m.len()).collect();
                order.sort_by_key(|&i| m[i].0.as_bytes());
                write_object(out, m, &dedup(order, m));
            }
            Val::Json(v) => {
                // Writing to a Vec cannot fail.
                let _ = serde_json::to_writer(&mut *out, v);
            }
        }
    }
}

/// Where the fields of one object go.
pub(crate) trait Obj {
    /// Sets `key` (a later value for the same key replaces this one).
    fn put(&mut self, key: &'static str, v: Val);
}

impl Obj for Map<String, Value> {
    fn put(&mut self, key: &'static str, v: Val) {
        self.insert(key.to_string(), v.into_value());
    }
}

/// An object that writes itself without building a `Value`.
#[derive(Default)]
pub(crate) struct Fast {
    fields: Vec<(&'static str, Val)>,
}

impl Obj for Fast {
    fn put(&mut self, key: &'static str, v: Val) {
        self.fields.push((key, v));
    }
}

impl Fast {
    /// The last value put for `key`.
    pub(crate) fn get(&self, key: &str) -> Option<&Val> {
        self.fields.iter().rev().find(|f| f.0 == key).map(|f| &f.1)
    }

    /// Appends the whole object, keys in serde_json's `Map` order. The
    /// order depends only on the sequence of keys put, which repeats from
    /// design to design (same scene, same outcome), so it is sorted once
    /// per sequence and kept in `orders`.
    pub(crate) fn write(&self, out: &mut Vec<u8>, orders: &mut Orders) {
        if self.fields.is_empty() {
            out.extend_from_slice(b"{}");
            return;
        }
        for (i, prefix) in orders.plan(&self.fields) {
            dea::decimal::push_short(out, prefix);
            self.fields[*i].1.write(out);
        }
        out.push(b'}');
    }

    /// Empties the object, keeping its memory for the next one.
    pub(crate) fn clear(&mut self) {
        self.fields.clear();
    }
}

/// Key orders already worked out, by the sequence of keys they sort (keys
/// compared by address: string literals and the static key tables), each
/// as a plan: which field comes next and the text before its value
/// (`{"key":` or `,"key":`, escaped once).
#[derive(Default)]
pub(crate) struct Orders {
    known: Vec<(Vec<(usize, usize)>, Plan)>,
}

/// A remembered sequence's plan: for each field in order, its index and
/// the text before its value.
type Plan = Vec<(usize, Vec<u8>)>;

/// At most this many sequences are remembered; others are sorted afresh.
const MAX_ORDERS: usize = 64;

impl Orders {
    fn plan(&mut self, fields: &[(&'static str, Val)]) -> &[(usize, Vec<u8>)] {
        let same = |seq: &[(usize, usize)]| {
            seq.len() == fields.len()
                && seq
                    .iter()
                    .zip(fields)
                    .all(|(&(p, n), f)| p == f.0.as_ptr() as usize && n == f.0.len())
        };
        let at = match self.known.iter().position(|(seq, _)| same(seq)) {
            Some(i) => i,
            None => {
                let mut order: Vec<usize> = (0..fields.len()).collect();
                // Stable: of equal keys the later stays later (see dedup).
                order.sort_by_key(|&i| fields[i].0.as_bytes());
                let plan = dedup(order, fields)
                    .into_iter()
                    .enumerate()
                    .map(|(n, i)| {
                        let mut prefix = vec![if n == 0 { b'{' } else { b',' }];
                        push_string(&mut prefix, fields[i].0);
                        prefix.push(b':');
                        (i, prefix)
                    })
                    .collect::<Vec<_>>();
                let seq = fields
                    .iter()
                    .map(|f| (f.0.as_ptr() as usize, f.0.len()))
                    .collect();
                if self.known.len() == MAX_ORDERS {
                    self.known.remove(0);
                }
                self.known.push((seq, plan));
                self.known.len() - 1
            }
        };
        &self.known[at].1
    }
}

/// Of each run of equal keys in a stably sorted order, keeps the last
/// (the value put last, as `Map::insert` keeps).
fn dedup(order: Vec<usize>, fields: &[(&'static str, Val)]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::with_capacity(order.len());
    for i in order {
        match out.last_mut() {
            Some(last) if fields[*last].0 == fields[i].0 => *last = i,
            _ => out.push(i),
        }
    }
    out
}

fn write_object(out: &mut Vec<u8>, fields: &[(&'static str, Val)], order: &[usize]) {
    out.push(b'{');
    for (n, &i) in order.iter().enumerate() {
        if n > 0 {
            out.push(b',');
        }
        push_string(out, fields[i].0);
        out.push(b':');
        fields[i].1.write(out);
    }
    out.push(b'}');
}

/// A float as serde_json prints it: zmij's shortest round-trip text
/// (`1e-7`, `41.0`), `null` when not finite.
pub(crate) fn push_number(out: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        dea::decimal::push_shortest(out, x);
    } else {
        out.extend_from_slice(b"null");
    }
}

pub(crate) fn push_u64(out: &mut Vec<u8>, mut n: u64) {
    let mut b = [0u8; 20];
    let mut i = b.len();
    loop {
        i -= 1;
        b[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&b[i..]);
}

/// A JSON string as serde_json escapes it: `"` and `\` with a backslash,
/// \b \t \n \f \r by name, other control characters as \u00xx (lower-case
/// hex); everything else, non-ASCII included, as it is.
pub(crate) fn push_string(out: &mut Vec<u8>, s: &str) {
    const HEX: &[u8; 16] = b"0123456789abcdef";
    out.push(b'"');
    let bytes = s.as_bytes();
    let mut start = 0;
    for (i, &c) in bytes.iter().enumerate() {
        let esc: &[u8] = match c {
            b'"' => b"\\\"",
            b'\\' => b"\\\\",
            0x08 => b"\\b",
            b'\t' => b"\\t",
            b'\n' => b"\\n",
            0x0c => b"\\f",
            b'\r' => b"\\r",
            0..=0x1f => b"",
            _ => continue,
        };
        out.extend_from_slice(&bytes[start..i]);
        if esc.is_empty() {
            out.extend_from_slice(b"\\u00");
            out.push(HEX[usize::from(c >> 4)]);
            out.push(HEX[usize::from(c & 15)]);
        } else {
            out.extend_from_slice(esc);
        }
        start = i + 1;
    }
    dea::decimal::push_short(out, &bytes[start..]);
    out.push(b'"');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fast(v: &Val) -> String {
        let mut out = Vec::new();
        v.write(&mut out);
        String::from_utf8(out).unwrap()
    }

    /// Every kind of value, and strings with every escape, print as
    /// serde_json prints the same `Value`.
    #[test]
    fn values_print_as_serde_json_prints_them() {
        let strings = [
            "",
            "plain",
            "θ = 41.3°: \"quoted\" \\ back",
            "\u{0}\u{1}\u{8}\t\n\u{b}\u{c}\r\u{1f} end",
            "emoji 🙂 and \u{7f}",
        ];
        let mut vals: Vec<Val> = vec![
            Val::Null,
            Val::Bool(true),
            Val::Bool(false),
            Val::U64(0),
            Val::U64(u64::MAX),
            Val::U64(4096),
        ];
        for x in [
            0.0,
            -0.0,
            1.0,
            41.33312290878854,
            1e-7,
            4.4339517715501444e-11,
            1e300,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
        ] {
            vals.push(Val::F64(x));
        }
        for s in strings {
            vals.push(Val::Str(s.to_string()));
        }
        vals.push(Val::Map(vec![
            ("strain", Val::U64(3)),
            ("bending", Val::U64(3)),
            ("electric", Val::F64(0.5)),
        ]));
        for v in vals {
            let text = fast(&v);
            assert_eq!(text, v.into_value().to_string());
        }
    }

    /// Keys come out sorted by bytes (upper case first), a repeated key
    /// keeps its last value, and a remembered order gives the same text.
    #[test]
    fn objects_sort_their_keys_and_keep_the_last_value() {
        let build = || {
            let mut f = Fast::default();
            let mut m = Map::new();
            for (k, v) in [
                ("status", 1.0),
                ("V_kV", 2.0),
                ("pull_in_kV", 3.0),
                ("U_total_J", 4.0),
                ("pull_in_kV", 5.0),
                ("a", 6.0),
            ] {
                f.put(k, Val::F64(v));
                m.put(k, Val::F64(v));
            }
            (f, Value::Object(m).to_string())
        };
        let mut orders = Orders::default();
        for _ in 0..3 {
            let (f, want) = build();
            let mut out = Vec::new();
            f.write(&mut out, &mut orders);
            assert_eq!(String::from_utf8(out).unwrap(), want);
        }
        assert_eq!(orders.known.len(), 1);
    }
}
