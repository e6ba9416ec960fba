//! Waypoint following: the dolphin swims a 2 m square from rest under line-of-sight
//! guidance, the turns made with the head and, when they are sharp, the pectoral fins
//! (Pattern IV). Prints each waypoint as it is reached and writes the path as CSV, which
//! `tursiops plot --trajectory` draws.
//!
//! Run with `cargo run --release --example waypoints -- [OUT.csv]`.

use std::io::Write;

use tursiops::Simulation;
use tursiops::control::{HeadingGains, WaypointController};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let course = [[2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
    let sim = Simulation::dolphin()?.duration_s(300.0);
    let mut control =
        WaypointController::new(sim.robot(), &course, 0.3, 1.0, HeadingGains::default())?;
    let mut run = sim.start()?;
    let mut reached = 0;
    while !run.is_finished() && !control.is_done() {
        run.control(&mut control)?;
        run.step()?;
        let status = control.status();
        if status.reached > reached {
            reached = status.reached;
            let p = run.state().position();
            println!(
                "waypoint {reached} ({:.1}, {:.1}) reached at {:.1} s, at ({:.2}, {:.2})",
                course[reached - 1][0],
                course[reached - 1][1],
                run.time_s(),
                p.x,
                p.y
            );
        }
    }
    let status = control.status();
    println!(
        "{} of {} waypoints, largest cross-track error {:.2} m",
        status.reached, status.total, status.max_cross_track_m
    );
    if let Some(path) = std::env::args().nth(1) {
        let t = run.into_trajectory()?;
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
        writeln!(w, "t_s,x_m,y_m,yaw_rad")?;
        for i in 0..t.len() {
            writeln!(w, "{},{},{},{}", t.t_s[i], t.x_m[i], t.y_m[i], t.yaw_rad[i])?;
        }
        w.flush()?;
        println!("path written to {path}");
    }
    Ok(())
}
