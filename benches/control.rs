//! The cost of closed-loop control: one 20 ms control interval (20 RK4 steps of 1 ms, the
//! default 50 Hz) of the dolphin in the standard case's Pattern IV turn, with the gait
//! driving the joints directly (`()`: no commands) against the same gait as an open-loop
//! controller commanding every joint through its servo at each tick; and, for scale, the
//! heading controller turning hard (head and Pattern IV fins through their servos over a
//! straight gait). All through the same stepping simulation.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use tursiops::control::{HeadingController, HeadingGains, OpenLoop};
use tursiops::{PatternGait, Simulation};

fn interval(c: &mut Criterion) {
    let gait = tursiops::work_precision::standard_gait();
    // Long enough that no benchmark reaches the end.
    let sim = Simulation::dolphin()
        .expect("dolphin")
        .gait(gait)
        .duration_s(50_000.0)
        .record_every(1000);
    let mut group = c.benchmark_group("control_interval_20ms");
    let mut direct = sim.start().expect("start");
    group.bench_function("gait_direct", |b| {
        b.iter(|| {
            direct.control(&mut ()).expect("control");
            black_box(direct.step().expect("step"))
        })
    });
    let mut open_loop = OpenLoop::new(
        sim.robot(),
        PatternGait::new(sim.robot(), gait).expect("gait"),
    );
    let mut commanded = sim.start().expect("start");
    group.bench_function("gait_through_servos", |b| {
        b.iter(|| {
            commanded.control(&mut open_loop).expect("control");
            black_box(commanded.step().expect("step"))
        })
    });
    // A target the robot never reaches (it keeps turning with the fins flapping): the
    // controller's whole path every tick.
    let straight = Simulation::dolphin()
        .expect("dolphin")
        .duration_s(50_000.0)
        .record_every(1000);
    let mut heading =
        HeadingController::new(sim.robot(), 0.0, HeadingGains::default()).expect("controller");
    let mut controlled = straight.start().expect("start");
    group.bench_function("heading_controller", |b| {
        b.iter(|| {
            let behind = controlled.state().yaw() + std::f64::consts::PI * 0.9;
            heading.set_target_rad(behind);
            controlled.control(&mut heading).expect("control");
            black_box(controlled.step().expect("step"))
        })
    });
    group.finish();
}

criterion_group!(benches, interval);
criterion_main!(benches);
