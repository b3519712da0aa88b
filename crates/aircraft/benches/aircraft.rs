//! Criterion benchmarks: one state-derivative evaluation and one RK4 step of Airplane A in the
//! paper's gust (fixtures built outside the timed closures).

use aircraft::{Aircraft, Wind};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let ac = Aircraft::airplane_a();
    #[allow(clippy::expect_used)]
    let trim = ac.trim_level(1500.0, 67.0).expect("trim");
    let mut wind = Wind::paper_gust();
    let mut state = trim.state;
    state.time_s = 0.6;
    wind.advance(0.55, 0.1, &state);
    let mut group = c.benchmark_group("aircraft");
    group.bench_function("derivatives", |b| b.iter(|| ac.derivatives(black_box(state.time_s), black_box(&state), black_box(&trim.controls), black_box(&wind))));
    group.bench_function("step", |b| b.iter(|| ac.step(black_box(0.01), black_box(&state), black_box(&trim.controls), black_box(&wind))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
