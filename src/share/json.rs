//! The state as a JSON file (the page's export and import): the link's
//! keys, every value written, read back through the link's own rules.

use crate::model::params::{CHOICES, SPECS};
use crate::model::Scene;

use super::codec::apply;
use super::keys::{read_order, KEYS};
use super::notice::{Decoded, Notice};
use super::state::{LinkState, MAX_LINK_LEN, MAX_PAIRS, V1_DEFAULTS};

/// The full state as JSON with the link keys and a `ver` key: every value
/// written, defaults included, so the file documents itself.
pub fn to_json(state: &LinkState) -> String {
    let mut m = serde_json::Map::new();
    for sp in SPECS {
        m.insert(sp.key.into(), sp.value(&state.params).into());
    }
    for c in CHOICES {
        m.insert(c.key.into(), c.value(&state.params).into());
    }
    for k in KEYS {
        if let Some(json) = k.json {
            m.insert(k.key.into(), json(state));
        }
    }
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
    // As a link reads them (`scene`, then `material`, then the rest), but
    // `effects` (a custom set) last.
    let order = |k: &str| match k {
        "effects" => 3,
        _ => read_order(k),
    };
    let mut entries: Vec<_> = obj.iter().take(MAX_PAIRS).collect();
    crate::numerics::order::sort_by_key(&mut entries, |(k, _)| order(k));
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
