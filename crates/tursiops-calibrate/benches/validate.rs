//! The full `validate` run over the paper's reference series.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use tursiops::Robot;
use tursiops::hydro::ModelSpec;
use tursiops_calibrate::{Reference, Setup, validate};

fn bench(c: &mut Criterion) {
    let setup = Setup::new(
        Robot::dolphin().expect("dolphin"),
        &ModelSpec::paper().expect("model"),
    );
    let reference = Reference::paper().expect("reference");
    let mut group = c.benchmark_group("validate");
    group.sample_size(10);
    group.bench_function("paper_reference", |b| {
        b.iter(|| black_box(validate(&setup, &reference).expect("validate")))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
