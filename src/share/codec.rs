//! A link's query string to a [`LinkState`] and back: [`decode`] reads
//! the pairs through [`apply`], [`encode`] writes what differs from
//! version 1's defaults. The keys are [`SPECS`], [`CHOICES`] and the table
//! [`KEYS`]; the escapes are `form_urlencoded`'s.

use std::borrow::Cow;

use crate::model::params::{choice, clip_echo as clip, fmt_num, spec, CHOICES, SPECS};

use super::keys::{link_key, read_order, LinkKey, Scope, KEYS, PIN_PREFIX};
use super::notice::{Decoded, Notice};
use super::state::{LinkState, Pinned, MAX_LINK_LEN, MAX_PAIRS, V1_DEFAULTS};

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

/// The `key=value` pairs of a query, unescaped as a form is (`%XX`, and
/// `+` as a space; an invalid escape stays literal, invalid UTF-8 becomes
/// U+FFFD), empty pairs skipped. Text without escapes (nearly every key
/// and value) comes back borrowed: allocating a `String` per key and
/// value was ~10 % of `dea batch`.
pub(super) fn pairs_of(query: &str) -> Vec<(Cow<'_, str>, Cow<'_, str>)> {
    form_urlencoded::parse(query.as_bytes()).collect()
}

/// Escapes a value for a link as a form does, but keeps the `,` and `:`
/// that separate its parts (`effects=strain,electric`,
/// `map=h_a0:0.1:1,c1:0.03:0.09`) raw, as links have always had them. The
/// values this module writes are ASCII numbers and words, which come
/// back unchanged.
pub(super) fn escape(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    for (i, list_item) in value.split(',').enumerate() {
        if i > 0 {
            out.push(',');
        }
        for (j, part) in list_item.split(':').enumerate() {
            if j > 0 {
                out.push(':');
            }
            out.extend(form_urlencoded::byte_serialize(part.as_bytes()));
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
    let mut pairs = pairs_of(query);
    if pairs.len() > MAX_PAIRS {
        notices.push(Notice::TooLong {
            len: pairs.len(),
            pairs: true,
        });
        return Decoded { state, notices };
    }
    // In the table's reading order, else in link order (A's `a.scene`
    // and `a.material` likewise, before A's other keys).
    crate::numerics::order::sort_by_key(&mut pairs, |(k, _)| {
        read_order(k.strip_prefix(PIN_PREFIX).unwrap_or(k))
    });
    let mut seen: Vec<&str> = Vec::new();
    let mut no_key = 0;
    for (key, value) in &pairs {
        // `=` or `==x`: nothing to name in a notice; counted once below.
        if key.trim().is_empty() {
            no_key += 1;
            continue;
        }
        if seen.contains(&&**key) {
            if !notices
                .iter()
                .any(|n| matches!(n, Notice::Repeated { key: r } if r == key))
            {
                notices.push(Notice::Repeated { key: clip(key) });
            }
        } else if seen.len() < MAX_PAIRS {
            seen.push(key);
        }
        if let Err(n) = apply(&mut state, key, value) {
            notices.push(n);
        }
    }
    if no_key > 0 {
        notices.push(Notice::NoKey { count: no_key });
    }
    Decoded { state, notices }
}

/// Applies one pair, or says why not (leaving the state as it was).
pub(super) fn apply(state: &mut LinkState, key: &str, value: &str) -> Result<(), Notice> {
    if let Some(bare) = key.strip_prefix(PIN_PREFIX) {
        return apply_pinned(state, key, bare, value);
    }
    if let Some(sp) = spec(key) {
        // The kept value is formatted only for a notice (formatting it for
        // every key was ~5 % of `dea batch`).
        let v = sp
            .parse(value)
            .map_err(|e| invalid(key, value, e.message, fmt_num(sp.value(&state.params))))?;
        sp.put(&mut state.params, v);
        return Ok(());
    }
    if let Some(c) = choice(key) {
        let kept = c.value(&state.params).to_string();
        let i = c
            .parse(value)
            .map_err(|e| invalid(key, value, e.message, kept))?;
        c.put(&mut state.params, i);
        return Ok(());
    }
    match link_key(key) {
        Some(k) => apply_key(state, k, key, value),
        None => Err(Notice::UnknownKey { key: clip(key) }),
    }
}

/// Applies a pair of the table [`KEYS`].
fn apply_key(state: &mut LinkState, k: &LinkKey, key: &str, value: &str) -> Result<(), Notice> {
    (k.read)(state, value).map_err(|message| match k.scope {
        Scope::Version => Notice::Version { given: clip(value) },
        _ => invalid(key, value, message, (k.text)(state)),
    })
}

/// Applies A's key (`a.` + `bare`) to A's design by the plain key's own
/// rules (pinning A if it was not); the notice names the prefixed key.
fn apply_pinned(state: &mut LinkState, key: &str, bare: &str, value: &str) -> Result<(), Notice> {
    if !super::keys::is_design_key(bare) {
        return Err(Notice::UnknownKey { key: clip(key) });
    }
    let mut a = state
        .pinned
        .unwrap_or(Pinned::DEFAULT)
        .with_view(state.view);
    let r = apply(&mut a, bare, value);
    state.pinned = Some(Pinned::of(&a));
    r.map_err(|n| match n {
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
    })
}

/// The notice for a value that does not read: the key, the value, why,
/// and the value kept.
fn invalid(key: &str, value: &str, message: String, kept: String) -> Notice {
    Notice::Invalid {
        key: clip(key),
        value: clip(value.trim()),
        message,
        kept,
    }
}

/// Encodes a state as a query string (without `?`): `ver` first, then only
/// the values that differ from the version-1 defaults.
pub fn encode(state: &LinkState) -> String {
    let mut out = Vec::new();
    write_keys(&mut out, state, Scope::Version, "");
    encode_design(&mut out, state, "");
    write_keys(&mut out, state, Scope::View, "");
    if let Some(pin) = &state.pinned {
        write_keys(&mut out, state, Scope::Pin, "");
        encode_design(&mut out, &pin.with_view(state.view), PIN_PREFIX);
    }
    out.join("&")
}

/// Appends the keys of `scope` (`prefix` before each) that a link writes.
fn write_keys(out: &mut Vec<String>, state: &LinkState, scope: Scope, prefix: &str) {
    for k in KEYS.iter().filter(|k| k.scope == scope) {
        if !(k.default)(state) {
            out.push(format!("{prefix}{}={}", k.key, escape(&(k.text)(state))));
        }
    }
}

/// Appends a design's keys (`prefix` before each) where they differ from
/// the version-1 defaults: a preset, then only what differs from it.
fn encode_design(out: &mut Vec<String>, state: &LinkState, prefix: &str) {
    let params = &state.params;
    write_keys(out, state, Scope::Preset, prefix);
    let base = match params.material as usize {
        0 => V1_DEFAULTS.params,
        m => V1_DEFAULTS.params.with_material(m),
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
    write_keys(out, state, Scope::Design, prefix);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::map::MapOut;
    use crate::model::materials::MATERIALS;
    use crate::model::Scene;
    use crate::numerics::solver::Method;

    /// The link codec before `form_urlencoded` (a hand-written percent
    /// codec), kept to show the crate reads and writes as it did.
    mod hand_written {
        /// `%XX` escapes and `+` as space; invalid escapes literal, invalid
        /// UTF-8 as U+FFFD.
        pub fn percent_decode(s: &str) -> String {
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
            String::from_utf8_lossy(&out).into_owned()
        }

        /// The pairs of a query as `decode` split them.
        pub fn pairs(query: &str) -> Vec<(String, String)> {
            query
                .split('&')
                .filter(|p| !p.is_empty())
                .map(|p| {
                    let (k, v) = p.split_once('=').unwrap_or((p, ""));
                    (percent_decode(k), percent_decode(v))
                })
                .collect()
        }

        /// Everything but ASCII letters, digits and `-._~,` escaped as `%XX`.
        pub fn percent_encode(s: &str) -> String {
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
    }

    /// The pairs of `query` as [`decode`] reads them, owned.
    fn pairs(query: &str) -> Vec<(String, String)> {
        pairs_of(query)
            .into_iter()
            .map(|(k, v)| (k.into_owned(), v.into_owned()))
            .collect()
    }

    #[test]
    fn percent_escapes() {
        let value = |s: &str| pairs(&format!("x={s}"))[0].1.clone();
        assert_eq!(value("%3Cscript%3E+x"), "<script> x");
        assert_eq!(value("%"), "%");
        assert_eq!(value("%4"), "%4");
        assert_eq!(value("%zz1"), "%zz1");
        assert_eq!(value("%C3%A9"), "é");
        assert_eq!(value("%FF"), "\u{FFFD}");
        assert_eq!(value("%2B+%2b"), "+ +");
        assert_eq!(value("%+1%2+"), "% 1%2 ");
    }

    /// `form_urlencoded` splits and unescapes every query as the hand-written
    /// codec did: every string of up to 5 characters over an alphabet of the
    /// characters that matter (escapes valid, short and not hex; `+`; the
    /// separators; a multi-byte character; bytes of a cut UTF-8 sequence),
    /// and some longer ones.
    #[test]
    fn queries_read_as_the_hand_written_codec_read_them() {
        let alphabet = [
            "%", "2", "B", "c", "+", "=", "&", "g", "é", "%C3", "%A9", "%FF",
        ];
        let mut corpus = vec![String::new()];
        let mut last = vec![String::new()];
        for _ in 0..5 {
            last = last
                .iter()
                .flat_map(|s| alphabet.iter().map(move |c| format!("{s}{c}")))
                .collect();
            corpus.extend(last.iter().cloned());
        }
        corpus.extend(
            [
                "ver=1&V=6.5&effects=strain%2Celectric&a.h_a0=0.4",
                "%E2%80%AE=1&V=5%0A%E2%81%A6x",
                "==&&=x=y&%3D=%26",
                "map=h_a0:0.1:1,c1:0.03:0.09&zoom=1:2,-3:4e5",
                "k%20ey=va+l%ue%",
            ]
            .map(String::from),
        );
        for q in &corpus {
            assert_eq!(pairs(q), hand_written::pairs(q), "{q:?}");
        }
    }

    /// The crate's form escapes differ from the hand-written ones only on
    /// characters no value of a link has (a space, `~`, `*`, and `:` inside a
    /// part), and every value the app writes comes out unchanged by both, so
    /// every link the app writes is as it was.
    #[test]
    fn links_are_escaped_as_the_hand_written_codec_escaped_them() {
        use crate::model::Effect;
        for (s, ours) in [
            ("a b", "a+b"),
            ("~", "%7E"),
            ("*", "*"),
            ("<é>", "%3C%C3%A9%3E"),
            ("a&b=c", "a%26b%3Dc"),
            ("x,y", "x,y"),
        ] {
            assert_eq!(escape(s), ours, "{s:?}");
        }
        for ch in (0u8..128).map(char::from).filter(|c| !" ~*:".contains(*c)) {
            let s = format!("a{ch}b");
            assert_eq!(escape(&s), hand_written::percent_encode(&s), "{ch:?}");
        }
        let mut words: Vec<String> = Effect::ALL.iter().map(|e| e.key().to_string()).collect();
        words.extend(
            crate::model::scene::SCENES
                .iter()
                .map(|s| s.key.to_string()),
        );
        words.extend(MATERIALS.iter().map(|m| m.key.to_string()));
        words.extend(Method::ALL.iter().map(|m| m.key().to_string()));
        words.extend(MapOut::ALL.iter().map(|m| m.key().to_string()));
        words.extend(SPECS.iter().map(|sp| sp.key.to_string()));
        words.extend(
            [
                0.0,
                -0.0,
                1e-300,
                -2.5e7,
                0.123456789,
                f64::NAN,
                f64::INFINITY,
            ]
            .map(fmt_num),
        );
        for w in &words {
            assert_eq!(escape(w), *w, "{w}");
            assert_eq!(hand_written::percent_encode(w), *w, "{w}");
        }
        // A custom scene of every effect, as the hand-written codec wrote it.
        let all = Scene::of(&Effect::ALL);
        assert_eq!(
            escape(&all.keys()),
            hand_written::percent_encode(&all.keys())
        );
    }
}
