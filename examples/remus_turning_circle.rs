//! The REMUS 100 AUV from its files (`robots/remus100.urdf`, `robots/remus100.hydro.toml`
//! and the model they name, `models/remus100.toml`), turning circles at a held rudder of
//! 5, 10 and 15 deg with the propeller at 1525 rpm, beside the numbers of Fossen's Python
//! Vehicle Simulator (`reference/remus100-fossen.toml`).
//!
//! ```text
//! cargo run --release --example remus_turning_circle
//! ```

use tursiops::{DynamicsOptions, JointHold, ModelSpec, Record, Robot, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Robot::load("robots/remus100.urdf")?;
    let model_file = robot
        .model_path()
        .ok_or("robots/remus100.hydro.toml names no model")?
        .to_path_buf();
    let model = ModelSpec::load(&model_file)?;
    let rudder = robot.joint_id("rudder")?;
    println!("rudder  yaw rate   radius   speed   pitch   time to 90   tactical diameter");
    for deg in [5.0_f64, 10.0, 15.0] {
        let sim = Simulation::new(robot.clone(), Box::new(model.build(&robot)?))
            .hold(rudder, JointHold::Angle(deg.to_radians()))
            .dynamics(DynamicsOptions {
                planar: false,
                ..DynamicsOptions::default()
            })
            .record(Record {
                attitude: true,
                ..Record::default()
            })
            .dt_s(0.005)
            .duration_s(300.0);
        let result = sim.run()?;
        let m = &result.metrics;
        // Pitch nose up, as Fossen reports it: REP-103's pitch is positive nose down.
        let tail = result.trajectory.pitch_rad.len() * 4 / 5;
        let pitch = &result.trajectory.pitch_rad[tail..];
        let pitch_up_deg =
            -pitch.iter().sum::<f64>() / pitch.len() as f64 * 180.0 / std::f64::consts::PI;
        println!(
            "{deg:4.0} deg  {:+.5} rad/s  {:6.2} m  {:.4} m/s  {:+.3} deg  {:6.2} s  {:6.2} m",
            m.yaw_rate_rad_s,
            m.radius_m,
            m.speed_m_s,
            pitch_up_deg,
            m.time_to_90_deg_s.unwrap_or(f64::NAN),
            m.tactical_diameter_m.unwrap_or(f64::NAN),
        );
    }
    Ok(())
}
