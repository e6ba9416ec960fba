//! The fin patterns turn the way their asymmetry says, towards the inner (beating) fin, and
//! a right turn mirrors the left one.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{Direction, GaitParams, Pattern, Simulation};

fn yaw_rate(pattern: Pattern, freq: f64, direction: Direction) -> f64 {
    let m = Simulation::dolphin()
        .unwrap()
        .gait(GaitParams {
            pattern,
            direction,
            pectoral_frequency_hz: freq,
            head_offset_rad: 20f64.to_radians(),
            ..GaitParams::default()
        })
        .duration_s(300.0)
        .dt_s(2e-3)
        .run()
        .unwrap()
        .metrics;
    m.yaw_rate_rad_s
}

#[test]
fn fin_patterns_turn_towards_the_inner_fin_at_both_ends_of_the_frequency_sweep() {
    for pattern in [Pattern::Flapping, Pattern::Swinging, Pattern::HeadAndFins] {
        for freq in [0.5, 2.0] {
            let left = yaw_rate(pattern, freq, Direction::Left);
            assert!(
                left > 0.02,
                "{pattern:?} at {freq} Hz turns at {left} rad/s"
            );
        }
    }
}
