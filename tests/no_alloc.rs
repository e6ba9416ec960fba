//! The step loop allocates nothing: a counting global allocator around the
//! native integrators stepping the full dolphin (paper model, Pattern IV gait).

#![allow(unsafe_code)] // a global allocator needs it; this test binary only
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use tursiops::dynamics::{
    BodyDynamics, Dopri5, DynamicsOptions, Integrator, Rk4, SemiImplicitEuler, Simulator, State,
    integrate,
};
use tursiops::hydro::ModelSpec;
use tursiops::{GaitParams, Pattern, PatternGait, Robot};

struct Counting;

thread_local! {
    /// This thread's allocations: the tests run in parallel, each counts its own.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: nothing to count while the thread's locals are torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every call to the system allocator unchanged, only counting them.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn native_step_loops_allocate_nothing() {
    let robot = Robot::dolphin().unwrap();
    let model = ModelSpec::paper().unwrap().build(&robot).unwrap();
    let gait = PatternGait::new(
        &robot,
        GaitParams {
            pattern: Pattern::HeadAndFins,
            head_offset_rad: 0.5,
            ..GaitParams::default()
        },
    )
    .unwrap();
    let dynamics = BodyDynamics::from_robot(&robot, DynamicsOptions::default()).unwrap();
    let mut sim = Simulator::new(&robot, &model, &gait, dynamics);
    let mut y = State::rest().0;
    fn run<I: Integrator>(
        sim: &mut impl tursiops::dynamics::OdeSystem,
        y: &mut tursiops::dynamics::StateVector,
        mut i: I,
    ) -> usize {
        allocations_during(|| integrate(sim, &mut i, y, 0.0, 1e-3, 5_000, |_, _, _| {}).unwrap())
    }
    assert_eq!(run(&mut sim, &mut y, Rk4), 0, "RK4 allocated");
    assert_eq!(
        run(&mut sim, &mut y, SemiImplicitEuler),
        0,
        "semi-implicit Euler allocated"
    );
    let mut dopri = Dopri5::default();
    let n = allocations_during(|| {
        dopri
            .integrate(&mut sim, &mut y, 5.0, 0.01, 500, |_, _, _| {})
            .unwrap()
    });
    assert_eq!(n, 0, "Dormand-Prince allocated");
}

/// The stepping path too: a controller called at 50 Hz, its commands taken by the servos,
/// the rows recorded into the trajectory's reserved capacity.
#[test]
fn the_controlled_step_loop_allocates_nothing() {
    use tursiops::control::{HeadingController, HeadingGains};
    for kind in [
        tursiops::IntegratorKind::Rk4,
        tursiops::IntegratorKind::Euler,
        tursiops::IntegratorKind::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
        },
    ] {
        let sim = tursiops::Simulation::dolphin()
            .unwrap()
            .integrator(kind)
            .duration_s(10.0);
        let mut control =
            HeadingController::new(sim.robot(), 2.0, HeadingGains::default()).unwrap();
        let mut run = sim.start().unwrap();
        // The counter sees this thread's allocations.
        let probe = allocations_during(|| drop(std::hint::black_box(Vec::<u8>::with_capacity(8))));
        assert_eq!(probe, 1);
        let n = allocations_during(|| run.run(&mut control).unwrap());
        assert_eq!(n, 0, "{kind:?}: the controlled loop allocated");
        assert!(control.fins_turning().is_some(), "the fins took part");
    }
}

/// A vehicle from its files: the REMUS 100 with its rudder held, its propeller turning,
/// Fossen's Munk truncation and every vehicle component, 6-DOF.
#[test]
fn the_remus_step_loop_allocates_nothing() {
    let robot = Robot::load("robots/remus100.urdf").unwrap();
    let model = ModelSpec::load(robot.model_path().unwrap())
        .unwrap()
        .build(&robot)
        .unwrap();
    let rudder = robot.joint_id("rudder").unwrap();
    let sim = tursiops::Simulation::new(robot, Box::new(model))
        .hold(rudder, tursiops::JointHold::Angle(0.1))
        .dynamics(DynamicsOptions {
            planar: false,
            ..DynamicsOptions::default()
        })
        .dt_s(0.01)
        .duration_s(20.0);
    let mut run = sim.start().unwrap();
    run.step().unwrap(); // the held commands are taken at the first step
    let n = allocations_during(|| while run.step().unwrap() {});
    assert_eq!(n, 0, "the REMUS loop allocated");
    assert!(
        run.joints()[rudder.0].angle_rad > 0.099,
        "the rudder got there"
    );
}

/// Every shipped dolphin model's step loop: the hull component, the blade-element kernel,
/// Lighthill's and thin-aerofoil theory's flukes.
#[test]
fn every_shipped_models_step_loop_allocates_nothing() {
    for file in [
        "models/hull.toml",
        "models/lighthill.toml",
        "models/lighthill-slender.toml",
        "models/unsteady-foil.toml",
    ] {
        let robot = Robot::dolphin().unwrap();
        let model = ModelSpec::load(file).unwrap().build(&robot).unwrap();
        let sim = tursiops::Simulation::new(robot, Box::new(model))
            .gait(GaitParams {
                pattern: Pattern::HeadAndFins,
                head_offset_rad: 0.5,
                ..GaitParams::default()
            })
            .duration_s(5.0);
        let mut run = sim.start().unwrap();
        run.step().unwrap();
        let n = allocations_during(|| while run.step().unwrap() {});
        assert_eq!(n, 0, "{file}: the step loop allocated");
    }
}
