//! The REMUS 100 AUV from its files (`robots/remus100.urdf`, `robots/remus100.hydro.toml`
//! and the model they name, `models/remus100.toml`): turning circles at a held rudder of
//! 5, 10 and 15 deg with the propeller at 1525 rpm, each beside the numbers of Fossen's
//! Python Vehicle Simulator (`reference/remus100-fossen.toml`). Yaw rates are Fossen's
//! sign (positive to starboard) and pitch his (positive nose up).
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
    let reference: toml::Table =
        toml::from_str(&std::fs::read_to_string("reference/remus100-fossen.toml")?)?;
    let turns = reference
        .get("turn")
        .and_then(toml::Value::as_array)
        .ok_or("reference/remus100-fossen.toml has no [[turn]]")?;
    println!(
        "{:>6} {:>9} {:>9} {:>8} {:>8} {:>10} {:>10}",
        "rudder", "yaw rad/s", "radius m", "speed", "pitch", "t90 s", "tactical m"
    );
    for turn in turns {
        let value = |key: &str| {
            turn.get(key)
                .and_then(toml::Value::as_float)
                .unwrap_or(f64::NAN)
        };
        let deg = value("rudder_deg");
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
        // The steady pitch over the last 60 s, as Fossen averages it; REP-103's pitch is
        // positive nose down.
        let t = &result.trajectory;
        let from = t.t_s.partition_point(|&s| s < 240.0);
        let pitch = &t.pitch_rad[from..];
        let pitch_up_deg = -(pitch.iter().sum::<f64>() / pitch.len() as f64).to_degrees();
        println!(
            "{deg:>4.0}deg {:>9.5} {:>9.2} {:>8.4} {:>8.3} {:>10.2} {:>10.2}   tursiops",
            -m.yaw_rate_rad_s,
            m.radius_m,
            m.speed_m_s,
            pitch_up_deg,
            m.time_to_90_deg_s.unwrap_or(f64::NAN),
            m.tactical_diameter_m.unwrap_or(f64::NAN),
        );
        println!(
            "{:>7} {:>9.5} {:>9.2} {:>8.4} {:>8.3} {:>10.2} {:>10.2}   Fossen",
            "",
            value("yaw_rate_rad_s"),
            value("radius_m"),
            value("speed_m_s"),
            value("pitch_deg"),
            value("time_to_90_deg_s"),
            value("tactical_diameter_m"),
        );
    }
    Ok(())
}
