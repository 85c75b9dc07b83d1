//! A/B links: the live design (B) keeps the plain keys,
//! the pinned design (A) is `ab=1` plus `a.`-prefixed design keys.
//!
//! Properties: `decode(encode(s)) == s` bit for bit with and without a
//! pinned design, over random designs, scenes, materials and choices for
//! both; a ver=1 link without `ab`/`a.` keys decodes exactly as before
//! (nothing pinned); a bad or unknown `a.` key gets the plain key's notice
//! under its prefixed name; encode(decode(link)) is a fixed point.

use dea::model::materials::MATERIALS;
use dea::model::params::{CHOICES, SPECS, TABLE2};
use dea::model::{Effect, Scene};
use dea::share::{decode, encode, LinkState, Notice, Pinned, V1_DEFAULTS};
use proptest::prelude::*;

/// A design with every numeric key anywhere in its valid range (the
/// ranges are the schema's own, so every value is one a link may carry),
/// any choice option and any material preset underneath.
fn design() -> impl Strategy<Value = dea::model::Params> {
    (
        0usize..MATERIALS.len(),
        proptest::collection::vec(0.0f64..1.0, SPECS.len()),
        proptest::collection::vec(0usize..8, CHOICES.len()),
        proptest::collection::vec(any::<bool>(), SPECS.len()),
    )
        .prop_map(|(m, fr, ch, keep)| {
            let mut p = TABLE2.with_material(m);
            for ((sp, f), k) in SPECS.iter().zip(fr).zip(keep) {
                // Half the keys keep the preset's value: the link must
                // then omit them, and still round-trip.
                if k {
                    continue;
                }
                let lo = if sp.min_exclusive {
                    sp.min + 1e-9
                } else {
                    sp.min
                };
                sp.put(&mut p, lo + f * (sp.max - lo));
            }
            for (c, i) in CHOICES.iter().zip(ch) {
                c.put(&mut p, i % c.options.len());
            }
            p
        })
}

fn scene() -> impl Strategy<Value = Scene> {
    prop_oneof![
        Just(Scene::SI),
        Just(Scene::LIMITS),
        proptest::collection::vec(any::<bool>(), Effect::ALL.len()).prop_map(|on| {
            let chosen: Vec<Effect> = Effect::ALL
                .iter()
                .zip(on)
                .filter(|(_, b)| *b)
                .map(|(e, _)| *e)
                .collect();
            Scene::of(&chosen)
        }),
    ]
}

fn state() -> impl Strategy<Value = LinkState> {
    (design(), scene(), proptest::option::of((design(), scene()))).prop_map(|(p, s, pin)| {
        LinkState {
            params: p,
            scene: s,
            pinned: pin.map(|(params, scene)| Pinned { params, scene }),
            ..V1_DEFAULTS
        }
    })
}

proptest! {
    // 5000 cases: each is a few µs; enough to hit every material ×
    // choice × scene kind combination many times over.
    #![proptest_config(ProptestConfig { cases: 5_000, ..ProptestConfig::default() })]

    /// encode → decode restores both designs bit for bit, without a notice.
    #[test]
    fn ab_links_round_trip(s in state()) {
        let link = encode(&s);
        let d = decode(&format!("https://example.org/dea/?{link}"));
        prop_assert!(d.notices.is_empty(), "{link}: {:?}", d.notices);
        prop_assert_eq!(d.state, s);
        // And the link is a fixed point: re-encoding gives the same text.
        prop_assert_eq!(encode(&d.state), link);
    }

    /// The live design's part of the link is exactly what it was without
    /// a pin: the plain keys keep their ver=1 meaning.
    #[test]
    fn pinning_leaves_the_plain_keys_alone(s in state()) {
        let plain = encode(&LinkState { pinned: None, ..s });
        let with = encode(&s);
        prop_assert!(with.starts_with(&plain), "{with} vs {plain}");
        let rest = &with[plain.len()..];
        if s.pinned.is_some() {
            prop_assert!(rest.starts_with("&ab=1"));
            for pair in rest.split('&').skip(2) {
                prop_assert!(pair.starts_with("a."), "{pair}");
            }
        } else {
            prop_assert_eq!(rest, "");
        }
    }
}

#[test]
fn the_pinned_design_is_written_with_a_prefix() {
    let mut s = V1_DEFAULTS;
    s.params.h_a0 = 0.4;
    s.pinned = Some(Pinned::of(&V1_DEFAULTS));
    assert_eq!(encode(&s), "ver=1&h_a0=0.4&ab=1");
    let mut a = V1_DEFAULTS;
    a.params.c1 = 0.02;
    a.scene = Scene::LIMITS;
    s.pinned = Some(Pinned::of(&a));
    assert_eq!(encode(&s), "ver=1&h_a0=0.4&ab=1&a.c1=0.02&a.scene=limits");
    assert_eq!(decode(&encode(&s)).state, s);
    // Key order does not matter; an a. key pins A without `ab=1`.
    let d = decode("a.scene=limits&a.c1=0.02&h_a0=0.4");
    assert!(d.notices.is_empty(), "{:?}", d.notices);
    assert_eq!(d.state, s);
    // `a.material` applies the preset to A before A's other keys.
    let d = decode("a.eps_r=4.2&a.material=vhb4910");
    let pin = d.state.pinned.unwrap();
    assert_eq!(pin.params.material().key, "vhb4910");
    assert_eq!(pin.params.eps_r, 4.2);
    assert_eq!(d.state.params, TABLE2);
}

#[test]
fn old_links_pin_nothing() {
    for q in [
        "",
        "ver=1&V=6.5&h_a0=0.4",
        "scene=limits&material=vhb4910",
        "ab=0&V=3",
    ] {
        let d = decode(q);
        assert_eq!(d.state.pinned, None, "{q}");
        assert!(d.notices.is_empty(), "{q}: {:?}", d.notices);
    }
}

#[test]
fn bad_prefixed_keys_get_the_plain_keys_notices() {
    let texts =
        |q: &str| -> Vec<String> { decode(q).notices.iter().map(|n| n.to_string()).collect() };
    assert_eq!(
        texts("a.h_a0=-3&h_a0=-3"),
        [
            "a.h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm; kept 0.5",
            "h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm; kept 0.5",
        ]
    );
    assert_eq!(texts("a.zzz=1"), ["unknown key `a.zzz` ignored"]);
    // View settings are shared: A has none of its own.
    assert_eq!(texts("a.vmax=10"), ["unknown key `a.vmax` ignored"]);
    assert_eq!(texts("a.ver=1"), ["unknown key `a.ver` ignored"]);
    assert_eq!(texts("a.=1"), ["unknown key `a.` ignored"]);
    assert_eq!(
        texts("a.bend_len=arc"),
        ["a.bend_len = arc: must be `deformed` or `opp`; kept deformed"]
    );
    assert_eq!(
        texts("a.scene=nowhere")[0].split(':').next(),
        Some("a.scene = nowhere")
    );
    assert_eq!(
        texts("ab=2"),
        ["ab = 2: must be `1` (a design pinned as A) or `0`; kept 0"]
    );
    assert_eq!(
        texts("a.V=3&a.V=4"),
        ["a.V given more than once; used the last value"]
    );
    // A bad a. value still pins A (at its defaults), like a bad plain
    // value keeps the default; an unknown a. key does not pin.
    assert_eq!(decode("a.h_a0=-3").state.pinned, Some(Pinned::DEFAULT));
    assert_eq!(decode("a.zzz=1").state.pinned, None);
    let d = decode("a.V=7&a.h_a0=x");
    assert_eq!(d.state.pinned.unwrap().params.v_kv, 7.0);
    assert!(matches!(&d.notices[..], [Notice::Invalid { key, .. }] if key == "a.h_a0"));
}
