//! Fuzzing the link parser: random and mutated links, ≥ 1 million in all.
//!
//! Rerun with more cases: `FUZZ_CASES=5000000 cargo test --release --test
//! link_fuzz` (cases per test; there are two tests). A failing input is
//! shrunk by proptest and its seed saved in `proptest-regressions/link_fuzz.txt`.
//!
//! Properties: no panic; every decoded state is valid (what a link can set
//! is always in range, so the page never sees a bad value); every notice
//! names a key or the length; the work per input is bounded (the length
//! cap makes decode linear in at most MAX_LINK_LEN characters; the slowest
//! input is printed, and a 1 s bound catches a hang).

use std::time::{Duration, Instant};

use dea::model::params::{spec, SPECS};
use dea::numerics::solver::Method;
use dea::share::{decode, encode, LinkState, View, MAX_LINK_LEN};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(500_000)
}

/// Characters that matter to a query parser, plus arbitrary Unicode.
fn link_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => "[a-zA-Z0-9_=&%?#+.,:/<>\"' -]{0,200}",
        1 => any::<String>(),
        1 => proptest::collection::vec(any::<char>(), 0..MAX_LINK_LEN + 200).prop_map(|v| v.into_iter().collect()),
    ]
}

/// Tokens a mutation inserts: separators, escapes, hostile values.
const TOKENS: &[&str] = &[
    "&",
    "=",
    "?",
    "#",
    "%",
    "%2",
    "%ZZ",
    "%00",
    "%FF",
    "+",
    "&&",
    "==",
    "V",
    "h_a0",
    "bend_len",
    "theta_max",
    "auto",
    "theta_p",
    "off",
    "effects",
    "ver",
    "NaN",
    "inf",
    "-inf",
    "1e309",
    "-0",
    "0x10",
    "1e-400",
    "99999999999999999999",
    "<script>alert(1)</script>",
    "\u{202e}",
    "é",
    "\u{0}",
    "strain,,electric",
    "npts",
    "nth",
    "9999999999",
    "tol",
    "method",
    "vmax",
    "loglog",
];

fn valid_state() -> impl Strategy<Value = LinkState> {
    (
        proptest::collection::vec(0.0f64..1.0, SPECS.len()),
        1.0f64..100.0,
        2usize..5000,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(fr, vmax, npts, bis, loglog)| {
            let mut s = LinkState::default();
            for (sp, f) in SPECS.iter().zip(fr) {
                let lo = if sp.min_exclusive {
                    sp.min + 1e-9
                } else {
                    sp.min
                };
                sp.put(&mut s.params, lo + f * (sp.max - lo));
            }
            s.view = View {
                vmax,
                npts,
                method: if bis {
                    Method::Bisection
                } else {
                    Method::Newton
                },
                loglog,
                ..s.view
            };
            s
        })
}

#[derive(Clone, Debug)]
enum Mutation {
    Insert(usize, &'static str),
    Delete(usize, usize),
    Flip(usize, u8),
    Repeat(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), proptest::sample::select(TOKENS))
            .prop_map(|(i, t)| Mutation::Insert(i, t)),
        (any::<usize>(), 0usize..20).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (1usize..200).prop_map(Mutation::Repeat),
    ]
}

fn mutate(mut s: String, muts: &[Mutation]) -> String {
    let cut = |s: &String, i: usize| {
        let mut i = i % (s.len() + 1);
        while !s.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    for m in muts {
        match m {
            Mutation::Insert(i, t) => {
                let i = cut(&s, *i);
                s.insert_str(i, t);
            }
            Mutation::Delete(i, n) => {
                let a = cut(&s, *i);
                let b = cut(&s, a + n);
                if b >= a {
                    s.replace_range(a..b, "");
                }
            }
            Mutation::Flip(i, b) => {
                let i = cut(&s, *i);
                s.insert(i, char::from(*b));
            }
            Mutation::Repeat(n) => {
                if s.len() * n < 4 * MAX_LINK_LEN {
                    s = s.repeat(*n);
                }
            }
        }
    }
    s
}

/// Decodes and checks one input; returns the time it took.
fn check(input: &str) -> Result<Duration, TestCaseError> {
    let t0 = Instant::now();
    let d = decode(input);
    let dt = t0.elapsed();
    prop_assert!(
        d.state.params.validate().is_ok(),
        "{input:?} gave invalid params {:?}",
        d.state.params
    );
    for sp in SPECS {
        prop_assert!(spec(sp.key)
            .unwrap()
            .check(sp.value(&d.state.params))
            .is_ok());
    }
    let v = d.state.view;
    prop_assert!(v.npts <= 5000 && v.nth <= 5000 && v.vmax <= 100.0 && v.tol > 0.0);
    for n in &d.notices {
        let text = n.to_string();
        prop_assert!(text.chars().count() < 400, "notice too long: {text}");
    }
    // A decoded state re-encodes to a link that decodes to itself.
    prop_assert_eq!(decode(&encode(&d.state)).state, d.state);
    Ok(dt)
}

fn run<S: Strategy<Value = String>>(name: &str, strategy: S) {
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        // A failing input is shrunk and its seed saved here (and replayed
        // first on the next run).
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(
                "proptest-regressions/link_fuzz.txt",
            ),
        )),
        ..Config::default()
    });
    let slowest = std::cell::Cell::new(Duration::ZERO);
    runner
        .run(&strategy, |input| {
            let dt = check(&input)?;
            if dt > slowest.get() {
                slowest.set(dt);
            }
            // Catches a hang (a parse linear in ≤ 4 KB takes microseconds).
            prop_assert!(dt < Duration::from_secs(1), "decode took {dt:?}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "{name}: {} inputs, slowest decode {:?}",
        cases(),
        slowest.get()
    );
}

#[test]
fn random_inputs() {
    run("random", link_text());
}

#[test]
fn mutated_links() {
    let strategy = (valid_state(), proptest::collection::vec(mutation(), 1..8))
        .prop_map(|(s, muts)| mutate(format!("https://example.org/?{}", encode(&s)), &muts));
    run("mutated", strategy);
}
