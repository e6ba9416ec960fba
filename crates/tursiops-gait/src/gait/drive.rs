//! The drive table: what a pattern does to each joint, and its limit check.

use tursiops_robot::JointId;

use super::PatternGait;
use crate::pattern::Pattern;

/// What the pattern does to one joint.
#[derive(Clone, Copy, Debug)]
pub(super) enum Drive {
    /// `s(t) (A sin(2 pi f t + phi_0) + b)`.
    Oscillate {
        amplitude: f64,
        bias: f64,
        frequency_hz: f64,
        phase_rad: f64,
    },
    /// `s(t) angle`: ramped to a held offset (the head).
    Offset { angle: f64 },
}

impl PatternGait {
    /// Every joint the pattern drives and how (at most six; `None` ids are unused
    /// slots). Joints not listed stay at rest. Built once, in `new`: its limit check
    /// reads it with the labels (what each entry commands, in words, for the message),
    /// and [`JointTrajectory::sample`] and [`JointTrajectory::held_from`] read the same
    /// list without them (`table`).
    pub(super) fn drives(&self) -> [(Option<JointId>, Drive, &'static str); 6] {
        let p = &self.params;
        let f = p.pectoral_frequency_hz;
        let ratio = p.outer_amplitude_ratio;
        let osc = |amplitude: f64, bias: f64, phase_rad: f64| Drive::Oscillate {
            amplitude,
            bias,
            frequency_hz: f,
            phase_rad,
        };
        let unused = (None, Drive::Offset { angle: 0.0 }, "");
        let caudal = (
            self.caudal,
            Drive::Oscillate {
                amplitude: p.caudal_amplitude_rad,
                bias: self.caudal_bias,
                frequency_hz: p.caudal_frequency_hz,
                phase_rad: 0.0,
            },
            "caudal amplitude + bias",
        );
        let head = if p.pattern.uses_head() {
            (
                self.head_yaw,
                Drive::Offset {
                    angle: self.mirror * p.head_offset_rad,
                },
                "head offset",
            )
        } else {
            unused
        };
        let posture = p.pectoral_posture_rad;
        let outer_posture = p.outer_posture_rad.unwrap_or(posture);
        let held = "pectoral posture + swing bias";
        let swung = "swing amplitude + posture + bias";
        let fins = match p.pattern {
            Pattern::Flapping | Pattern::HeadAndFins => [
                (
                    self.flap[0],
                    osc(p.flap_amplitude_rad, 0.0, 0.0),
                    "flap amplitude",
                ),
                (
                    self.flap[1],
                    osc(ratio * p.flap_amplitude_rad, 0.0, -p.pectoral_phase_rad),
                    "flap amplitude",
                ),
                (
                    self.swing[0],
                    osc(0.0, posture + p.swing_bias_rad, 0.0),
                    held,
                ),
                (self.swing[1], osc(0.0, outer_posture, 0.0), held),
            ],
            Pattern::Swinging => [
                (
                    self.swing[0],
                    osc(p.swing_amplitude_rad, posture + p.swing_bias_rad, 0.0),
                    swung,
                ),
                (
                    self.swing[1],
                    osc(
                        ratio * p.swing_amplitude_rad,
                        outer_posture,
                        -p.pectoral_phase_rad,
                    ),
                    swung,
                ),
                unused,
                unused,
            ],
            Pattern::Straight | Pattern::HeadOffset => [unused; 4],
        };
        [caudal, head, fins[0], fins[1], fins[2], fins[3]]
    }
}
