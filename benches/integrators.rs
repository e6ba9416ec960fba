//! One step per integrator on the full dolphin, and a 60 s simulation per integrator.
//! The standard case: Pattern IV, pectoral 1 Hz, head 30 deg, dt 1 ms.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use tursiops::dynamics::{
    BodyDynamics, Dopri5, DynamicsOptions, Integrator, IntegratorKind, Rk4, SemiImplicitEuler,
    Simulator, State,
};
use tursiops::hydro::ModelSpec;
use tursiops::{GaitParams, PatternGait, Robot, Simulation};

fn gait() -> GaitParams {
    tursiops::work_precision::standard_gait()
}

fn step(c: &mut Criterion) {
    let robot = Robot::dolphin().expect("dolphin");
    let model = ModelSpec::paper()
        .expect("model")
        .build(&robot)
        .expect("build");
    let pg = PatternGait::new(&robot, gait()).expect("gait");
    let dynamics = BodyDynamics::from_robot(
        &robot,
        DynamicsOptions {
            munk_moment: true,
            planar: true,
        },
    )
    .expect("dynamics");
    let mut sim = Simulator::new(&robot, &model, &pg, dynamics);
    let y0 = State::new(
        Default::default(),
        Default::default(),
        tursiops::Vec3::new(0.28, 0.0, 0.0),
        tursiops::Vec3::new(0.0, 0.0, 0.3),
    )
    .0;
    let mut group = c.benchmark_group("step");
    let mut t = 5.0;
    fn one<I: Integrator>(
        i: &mut I,
        sim: &mut impl tursiops::dynamics::OdeSystem,
        t: &mut f64,
        y0: &tursiops::dynamics::StateVector,
    ) {
        let mut y = *y0;
        i.step(sim, *t, &mut y, 1e-3);
        *t += 1e-3;
        black_box(y);
    }
    group.bench_function("rk4", |b| b.iter(|| one(&mut Rk4, &mut sim, &mut t, &y0)));
    group.bench_function("euler", |b| {
        b.iter(|| one(&mut SemiImplicitEuler, &mut sim, &mut t, &y0))
    });
    group.bench_function("dopri5_fixed", |b| {
        b.iter(|| one(&mut Dopri5::default(), &mut sim, &mut t, &y0))
    });
    // The rapier multibody: one step of the same case (the world keeps advancing).
    let options = tursiops::rapier::RapierOptions {
        planar: true,
        ..Default::default()
    };
    let mut rapier =
        tursiops::rapier::RapierSimulator::new(&robot, &model, &pg, options, &State(y0))
            .expect("rapier");
    group.bench_function("rapier", |b| {
        b.iter(|| {
            rapier.step().expect("step");
            black_box(rapier.time_s())
        })
    });
    group.finish();
}

fn simulation(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_60s");
    group.sample_size(10);
    for (name, kind) in [
        ("rk4", IntegratorKind::Rk4),
        ("euler", IntegratorKind::Euler),
        (
            "dopri5",
            IntegratorKind::Dopri5 {
                rtol: 1e-8,
                atol: 1e-10,
            },
        ),
        ("rapier", IntegratorKind::Rapier),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    Simulation::dolphin()
                        .expect("sim")
                        .gait(gait())
                        .integrator(kind)
                        .duration_s(60.0)
                        .run()
                        .expect("run")
                        .metrics,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, step, simulation);
criterion_main!(benches);
