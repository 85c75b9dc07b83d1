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

//!
//! The files: [`state`] (what a link describes, version 1's defaults),
//! [`values`] (how the view values read and write), [`keys`] (the table
//! of the keys other than the design parameters), [`codec`] (the query
//! string), [`json`] (the JSON file), [`notice`] (what was not applied).

pub mod codec;
pub mod json;
pub mod keys;
pub mod notice;
pub mod state;
pub mod values;

pub use codec::{decode, encode, query_of};
pub use json::{from_json, from_json_over, to_json};
pub use keys::{LinkKey, Scope, KEYS, PIN_KEY, PIN_PREFIX};
pub use notice::{Decoded, Notice};
pub use state::{LinkState, Pinned, View, FORMAT_VERSION, MAX_LINK_LEN, MAX_PAIRS, V1_DEFAULTS};
pub use values::{
    is_map_key, parse_count, parse_f64_in, parse_map, parse_theta_max, parse_theta_p, parse_zoom,
    zoom_ok, MapAxis, MAP_SIZES, NPTS_RANGE, NTH_RANGE, THETA_MAX_RANGE, VMAX_RANGE, ZOOM_LIMIT,
};

#[cfg(test)]
mod tests;
