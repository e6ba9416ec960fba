//! A caudal beat drives the robot forward: from rest, every pattern swims head first, and
//! a robot started tail first turns round to forward swimming (the fluke's force law
//! knows its trailing edge: docs/MODEL.md, "The fluke's wake").

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{GaitParams, Pattern, Simulation};

fn surge(gait: GaitParams, twist: [f64; 6], duration: f64) -> f64 {
    Simulation::dolphin()
        .unwrap()
        .gait(gait)
        .initial_twist(twist)
        .duration_s(duration)
        .dt_s(2e-3)
        .run()
        .unwrap()
        .metrics
        .surge_m_s
}

#[test]
fn every_pattern_swims_forward_from_rest() {
    for (pattern, head_deg) in [
        (Pattern::Straight, 0.0),
        (Pattern::Flapping, 0.0),
        (Pattern::Swinging, 0.0),
        (Pattern::HeadOffset, 30.0),
        (Pattern::HeadAndFins, 30.0),
    ] {
        let gait = GaitParams {
            pattern,
            head_offset_rad: f64::to_radians(head_deg),
            ..GaitParams::default()
        };
        let u = surge(gait, [0.0; 6], 120.0);
        assert!(u > 0.05, "{pattern:?} from rest: mean surge {u} m/s");
    }
}

#[test]
fn a_caudal_beat_never_drives_the_robot_tail_first() {
    for backwards in [-0.05, -0.2, -0.4] {
        let u = surge(
            GaitParams::default(),
            [backwards, 0.0, 0.0, 0.0, 0.0, 0.0],
            120.0,
        );
        assert!(
            u > 0.05,
            "started at {backwards} m/s: mean surge {u} m/s at the end"
        );
    }
}
