//! A user-defined force model, written outside the crates, plugged into a simulation:
//! the paper's model plus a linear yaw damper `M_z = -c r` (a stand-in for, say, a dorsal
//! fin), compared with the paper's model alone.
//!
//! Run with `cargo run --release --example custom_force_model`.

use tursiops::hydro::{Composite, ForceInput, ForceModel, ModelSpec, Wrench};
use tursiops::{GaitParams, Pattern, Robot, Simulation, Vec3};

/// Linear yaw damping, N m s.
struct YawDamper {
    coefficient_n_m_s: f64,
}

impl ForceModel for YawDamper {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let r = input.body.angular_velocity_rad_s.z;
        Wrench {
            force: Vec3::zeros(),
            torque: Vec3::new(0.0, 0.0, -self.coefficient_n_m_s * r),
        }
    }

    fn name(&self) -> &str {
        "yaw-damper"
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Robot::dolphin()?;
    let gait = GaitParams {
        pattern: Pattern::HeadOffset,
        head_offset_rad: 30f64.to_radians(),
        ..GaitParams::default()
    };
    let paper = ModelSpec::paper()?;
    for damping in [0.0, 0.5, 2.0] {
        let model = Composite::new(
            "paper + yaw damper",
            vec![
                Box::new(paper.build(&robot)?),
                Box::new(YawDamper {
                    coefficient_n_m_s: damping,
                }),
            ],
        );
        let result = Simulation::dolphin()?
            .model(Box::new(model))
            .gait(gait)
            .run()?;
        let m = result.metrics;
        println!(
            "yaw damper {damping:>4.1} N m s: yaw rate {:.4} rad/s, radius {:.3} m, speed {:.3} m/s, settled {}",
            m.yaw_rate_rad_s, m.radius_m, m.speed_m_s, m.settled
        );
    }
    Ok(())
}
