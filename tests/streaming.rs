//! `Stepper::stream`: the rows a streaming run hands out are the rows an in-memory run
//! records, the streamed run keeps only the path for its metrics, and a failing sink is
//! reported by `finish`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{Error, Record, Simulation};

fn simulation() -> Simulation {
    Simulation::dolphin()
        .unwrap()
        .gait(tursiops::gait::GaitParams {
            pattern: tursiops::gait::Pattern::HeadAndFins,
            ..tursiops::gait::GaitParams::default()
        })
        .duration_s(6.0)
        .record(Record {
            attitude: true,
            joints: true,
            forces: true,
        })
}

#[test]
fn streamed_rows_are_the_recorded_rows_and_the_metrics_are_the_same() {
    let sim = simulation();
    let kept = sim.run().unwrap();
    let t = &kept.trajectory;
    let mut rows = 0usize;
    let mut run = sim.start().unwrap();
    run.stream(Box::new(|row| {
        let i = rows;
        rows += 1;
        assert_eq!(row.t_s, t.t_s[i]);
        assert_eq!(row.position_m, [t.x_m[i], t.y_m[i], t.z_m[i]]);
        assert_eq!((row.yaw_rad, row.r_rad_s), (t.yaw_rad[i], t.r_rad_s[i]));
        assert_eq!(
            row.attitude,
            Some([
                t.roll_rad[i],
                t.pitch_rad[i],
                t.w_m_s[i],
                t.p_rad_s[i],
                t.q_rad_s[i]
            ])
        );
        for (j, m) in row.joints.iter().enumerate() {
            assert_eq!(
                (m.angle_rad, m.rate_rad_s),
                (t.joint_angle_rad[j][i], t.joint_rate_rad_s[j][i])
            );
        }
        assert_eq!(row.forces.len(), t.forces.len());
        for ((name, wrench), column) in row.forces.iter().zip(&t.forces) {
            assert_eq!((name, wrench), (&column.name, &column.wrench[i]));
        }
        Ok(())
    }))
    .unwrap();
    run.run(&mut ()).unwrap();
    let streamed = run.finish().unwrap();
    assert_eq!(rows, t.len());
    // The streamed run keeps the path for its metrics, not the wide columns.
    assert_eq!(streamed.trajectory.len(), t.len());
    assert!(streamed.trajectory.forces.is_empty() && streamed.trajectory.roll_rad.is_empty());
    assert_eq!(streamed.metrics.yaw_rate_rad_s, kept.metrics.yaw_rate_rad_s);
    assert_eq!(streamed.final_state.0, kept.final_state.0);
}

#[test]
fn a_failing_sink_is_reported_with_the_time_of_its_first_failure() {
    let sim = simulation();
    let mut run = sim.start().unwrap();
    let mut rows = 0;
    run.stream(Box::new(move |row| {
        rows += 1;
        if rows > 10 {
            return Err(std::io::Error::other(format!("disk full at {}", row.t_s)));
        }
        Ok(())
    }))
    .unwrap();
    run.run(&mut ()).unwrap();
    match run.finish() {
        Err(Error::Output { t_s, source }) => {
            assert!((t_s - 0.1).abs() < 1e-9, "{t_s}");
            assert!(source.to_string().contains("disk full"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn rows_stream_only_from_the_start() {
    let sim = simulation();
    let mut run = sim.start().unwrap();
    run.step().unwrap();
    assert!(run.stream(Box::new(|_| Ok(()))).is_err());
}
