//! Criterion benchmarks: what a solve costs, and what accuracy costs.
//!
//! * `cold_solve`: one equilibrium from nothing (march + Newton).
//! * `sweep_1000`: a 1000-point continuation sweep 0–20 kV, branch-end
//!   search included; divide by 1000 for one warm equilibrium.
//! * `sweep_chunk_4096`: one 4096-point chunk of a million-step sweep, as
//!   `dea sweep` solves it; divide by 4096 for the model's cost per row.
//! * `format_row/{decimal,std}`: the eight numbers of one CSV row.
//! * `accuracy/<method>/<tol>`: the same cold solve for every method at
//!   each tolerance of the accuracy table (its errors printed first).
//! * `scene_sweep_1000/<effects>`: a 0–10 kV sweep with only those effects.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use dea::analysis::accuracy::TOLS;
use dea::analysis::Fill;
use dea::model::{Effect, Params, Scene};
use dea::numerics::solver::{Method, Options};
use std::time::Duration;

fn benches(c: &mut Criterion) {
    let m = Params::default().model(Scene::default()).unwrap();
    let o = Options::default();
    c.bench_function("cold_solve", |b| b.iter(|| black_box(&m).solve(5.0, &o)));
    c.bench_function("sweep_1000", |b| {
        b.iter(|| black_box(&m).sweep(0.0, 20.0, 1000, &o))
    });
    // One chunk of `dea sweep --steps 1000000` (4096 warm points from a
    // cold start near 10 kV), without formatting, filled as `dea sweep`
    // fills it (`Fill::Row`): the model's share of a CSV row.
    let grid = dea::analysis::Grid {
        from_kv: 0.0,
        to_kv: 20.0,
        steps: 1_000_000,
    };
    let end = m.branch_end(&o);
    c.bench_function("sweep_chunk_4096", |b| {
        b.iter(|| {
            black_box(&m).sweep_each_filled(grid, 500_000..504_096, end, &o, Fill::Row, |_, s| {
                black_box(s);
            })
        })
    });
    // The formatting's share: the eight numbers of a mid-sweep CSV row,
    // through `decimal::push_f64_bytes` and through std's `{}` (same text).
    let row = [
        9.99997,
        186.56827415109043,
        1.0669863511016144,
        0.00014212791405616773,
        -0.003881009191561448,
        0.00010797524277109944,
        -0.003630906034734181,
        21339663.002787206,
    ];
    c.bench_function("format_row/decimal", |b| {
        let mut v = Vec::with_capacity(1 << 16);
        b.iter(|| {
            v.clear();
            for x in black_box(&row) {
                dea::decimal::push_f64_bytes(&mut v, *x);
                v.push(b',');
            }
            v.len()
        })
    });
    c.bench_function("format_row/std", |b| {
        use std::io::Write;
        let mut v = Vec::with_capacity(1 << 16);
        b.iter(|| {
            v.clear();
            for x in black_box(&row) {
                let _ = write!(v, "{x},");
            }
            v.len()
        })
    });
    // The accuracy table: error against the double-double reference and
    // evaluations per method × tolerance (deterministic, printed once), then
    // criterion times each cell.
    let near = m
        .solve(5.0, &Options { tol: 1e-14, ..o })
        .state()
        .unwrap()
        .theta_rad;
    let r = m.reference(5.0, near).unwrap().theta_rad;
    eprintln!("method,tol,rel_error,evaluations");
    for row in m.accuracy_rows(5.0, r, &Method::ALL, &TOLS) {
        eprintln!(
            "{},{:e},{:e},{}",
            row.method.key(),
            row.tol,
            row.rel_error.unwrap_or(f64::NAN),
            row.evaluations
        );
    }
    let mut g = c.benchmark_group("accuracy");
    for method in Method::ALL {
        for tol in TOLS {
            let o = Options {
                tol,
                method,
                ..Options::default()
            };
            g.bench_with_input(BenchmarkId::new(method.key(), tol), &o, |b, o| {
                b.iter(|| black_box(&m).solve(5.0, o))
            });
        }
    }
    g.finish();
    // Disabled effects are never evaluated: a scene costs what it enables.
    let mut g = c.benchmark_group("scene_sweep_1000");
    for (name, effects) in [
        (
            "strain+electric+bending",
            &[Effect::Strain, Effect::Electric, Effect::Bending][..],
        ),
        ("strain+electric", &[Effect::Strain, Effect::Electric][..]),
        ("bending+electric", &[Effect::Bending, Effect::Electric][..]),
    ] {
        let m = Params::default().model(Scene::of(effects)).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| black_box(&m).sweep(0.0, 10.0, 1000, &o))
        });
    }
    g.finish();
}

criterion_group! {
    name = solve;
    config = Criterion::default()
        .sample_size(50)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500));
    targets = benches
}
criterion_main!(solve);
