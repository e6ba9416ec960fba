//! An accuracy target instead of a step (`Simulation::tolerance`): the step chosen by
//! step halving and the run stopped once settled give the fixed 1 ms, full-duration
//! metrics to well within 1e-3, at a fraction of the steps; a fixed step over the whole
//! duration is the simulation as it always was, bit for bit.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{GaitParams, Pattern, Simulation};

fn gait(pattern: Pattern, head_deg: f64) -> GaitParams {
    GaitParams {
        pattern,
        head_offset_rad: head_deg.to_radians(),
        ..GaitParams::default()
    }
}

#[test]
fn the_tolerance_meets_the_fine_fixed_run_for_less_work() {
    for (pattern, head) in [(Pattern::HeadOffset, 20.0), (Pattern::HeadAndFins, 30.0)] {
        let reference = Simulation::dolphin()
            .unwrap()
            .gait(gait(pattern, head))
            .run()
            .unwrap();
        let fast = Simulation::dolphin()
            .unwrap()
            .gait(gait(pattern, head))
            .tolerance(1e-4)
            .run()
            .unwrap();
        let (a, b) = (&reference.metrics, &fast.metrics);
        let rel = |x: f64, y: f64| (x - y).abs() / x.abs();
        for (what, x, y) in [
            ("yaw rate", a.yaw_rate_rad_s, b.yaw_rate_rad_s),
            ("radius", a.radius_m, b.radius_m),
            ("speed", a.speed_m_s, b.speed_m_s),
            ("surge", a.surge_m_s, b.surge_m_s),
            (
                "time to 90",
                a.time_to_90_deg_s.unwrap(),
                b.time_to_90_deg_s.unwrap(),
            ),
            (
                "tactical",
                a.tactical_diameter_m.unwrap(),
                b.tactical_diameter_m.unwrap(),
            ),
        ] {
            assert!(rel(x, y) < 3e-4, "{pattern:?} {what}: {x} against {y}");
        }
        let error = fast.estimated_error.unwrap();
        assert!(error > 0.0 && error <= 1e-4, "{error}");
        assert!(
            fast.step_s >= 0.005 && fast.duration_s < 120.0,
            "{} {}",
            fast.step_s,
            fast.duration_s
        );
        assert!(
            fast.evaluations * 10 < reference.evaluations,
            "{} {}",
            fast.evaluations,
            reference.evaluations
        );
        assert!(b.settled);
        assert_eq!(reference.estimated_error, None);
        assert_eq!((reference.step_s, reference.duration_s), (1e-3, 300.0));
    }
}

#[test]
fn the_whole_duration_at_a_fixed_step_is_the_simulation_as_it_was() {
    let plain = Simulation::dolphin()
        .unwrap()
        .gait(gait(Pattern::HeadOffset, 20.0))
        .duration_s(60.0)
        .run()
        .unwrap();
    let spelled_out = Simulation::dolphin()
        .unwrap()
        .gait(gait(Pattern::HeadOffset, 20.0))
        .duration_s(60.0)
        .tolerance(1e-4)
        .dt_s(1e-3)
        .full_duration(true)
        .run()
        .unwrap();
    assert_eq!(plain.trajectory, spelled_out.trajectory);
    assert_eq!(plain.metrics, spelled_out.metrics);
    // The tolerance's step over the whole duration: no stop.
    let full = Simulation::dolphin()
        .unwrap()
        .gait(gait(Pattern::HeadOffset, 20.0))
        .duration_s(60.0)
        .tolerance(1e-4)
        .full_duration(true)
        .run()
        .unwrap();
    assert_eq!(full.duration_s, 60.0);
}

#[test]
fn a_tolerance_outside_zero_and_one_is_refused() {
    for tol in [0.0, 1.0, f64::NAN, -1e-3] {
        let e = Simulation::dolphin()
            .unwrap()
            .tolerance(tol)
            .run()
            .unwrap_err();
        assert!(e.to_string().contains("tolerance"), "{e}");
    }
}
