//! Mirror symmetry of turns and straight swimming, over random gait parameters.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use proptest::prelude::*;
use tursiops::{Direction, GaitParams, Pattern, Simulation};

fn run(p: GaitParams) -> tursiops::TurningMetrics {
    Simulation::dolphin()
        .unwrap()
        .gait(p)
        .duration_s(30.0)
        .dt_s(2e-3)
        .run()
        .unwrap()
        .metrics
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, .. ProptestConfig::default() })]

    /// A right turn is the mirror image of the left one: the same radius, the opposite yaw
    /// rate.
    #[test]
    fn right_turn_mirrors_left_turn(
        pattern in prop::sample::select(vec![Pattern::Flapping, Pattern::Swinging, Pattern::HeadOffset, Pattern::HeadAndFins]),
        freq in 0.5f64..2.0, head_deg in 5.0f64..40.0, ratio in 0.0f64..0.8,
        phase in 0.0f64..std::f64::consts::TAU, amp in 0.2f64..0.5, caudal_amp in 0.1f64..0.3,
        // Level fins or eq. 22's upright posture; amplitudes up to 0.5 rad keep Pattern II's
        // swing about 90 deg inside the joint's 120 deg.
        posture in prop::sample::select(vec![0.0, std::f64::consts::FRAC_PI_2]),
    ) {
        let left = GaitParams {
            pattern, pectoral_frequency_hz: freq, head_offset_rad: head_deg.to_radians(), outer_amplitude_ratio: ratio,
            pectoral_phase_rad: phase, flap_amplitude_rad: amp, swing_amplitude_rad: amp, caudal_amplitude_rad: caudal_amp,
            pectoral_posture_rad: posture,
            ..GaitParams::default()
        };
        let right = GaitParams { direction: Direction::Right, ..left };
        let (l, r) = (run(left), run(right));
        prop_assert!(((l.radius_m - r.radius_m) / l.radius_m).abs() < 1e-9, "radius {} vs {}", l.radius_m, r.radius_m);
        prop_assert!((l.yaw_rate_rad_s + r.yaw_rate_rad_s).abs() <= 1e-9 * l.yaw_rate_rad_s.abs().max(1e-9), "yaw {} vs {}", l.yaw_rate_rad_s, r.yaw_rate_rad_s);
    }

    /// A symmetric straight gait does not turn.
    #[test]
    fn symmetric_straight_gait_does_not_turn(caudal_freq in 0.5f64..2.5, caudal_amp in 0.05f64..0.4) {
        let m = run(GaitParams { caudal_frequency_hz: caudal_freq, caudal_amplitude_rad: caudal_amp, ..GaitParams::default() });
        prop_assert!(m.yaw_rate_rad_s.abs() < 1e-9, "yaw rate {}", m.yaw_rate_rad_s);
        prop_assert!(m.radius_m.is_infinite());
    }
}
