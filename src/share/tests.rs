use super::*;
use crate::design::map::MapOut;
use crate::model::params::{fmt_num, spec, BendLength};
use crate::model::Scene;
use crate::numerics::solver::Method;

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
