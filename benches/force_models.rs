//! One force-model evaluation per theory at a typical swimming state.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use tursiops::hydro::{BodyState, ForceInput, ForceModel, ModelSpec};
use tursiops::robot::{JointMotion, Kinematics, Robot, Vec3};

fn bench(c: &mut Criterion) {
    let robot = Robot::dolphin().expect("dolphin");
    let mut motions = vec![JointMotion::default(); robot.joints().len()];
    for (name, angle, rate) in [
        ("caudal", 0.15, 0.8),
        ("head_yaw", 0.5, 0.0),
        ("pectoral_left_flap", 0.3, 2.0),
    ] {
        let id = robot.joint_id(name).expect("joint");
        motions[id.0] = JointMotion {
            angle_rad: angle,
            rate_rad_s: rate,
            stroke_time_s: 0.2,
            ..JointMotion::default()
        };
    }
    let mut kin = Kinematics::new(&robot);
    kin.update(&robot, &motions);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.28, -0.02, 0.0),
        angular_velocity_rad_s: Vec3::new(0.0, 0.0, 0.3),
        ..BodyState::default()
    };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut group = c.benchmark_group("force_model");
    for file in [
        "paper-quasi-steady.toml",
        "lighthill.toml",
        "unsteady-foil.toml",
    ] {
        let model = ModelSpec::load(dir.join(file))
            .expect("model")
            .build(&robot)
            .expect("build");
        group.bench_function(file.trim_end_matches(".toml"), |b| {
            b.iter(|| {
                black_box(model.wrench(black_box(&ForceInput::new(&robot, &kin, &body, 0.0))))
            })
        });
    }
    // The element count's effect: models/hull.toml's fins in 1 to 16 blade elements (the
    // file's own is 8), what a finer discretisation costs a force evaluation.
    let hull = ModelSpec::load(dir.join("hull.toml")).expect("hull model");
    for n in [1_i64, 4, 8, 16] {
        let mut table = hull.table().clone();
        if let Some(components) = table.get_mut("component").and_then(|c| c.as_array_mut()) {
            for c in components.iter_mut().filter_map(|c| c.as_table_mut()) {
                if c.get("type").and_then(|t| t.as_str()) == Some("quasi-steady") {
                    c.insert("blade_elements".into(), toml::Value::Integer(n));
                }
            }
        }
        let model = ModelSpec::from_table(&table, hull.path())
            .expect("hull model")
            .build(&robot)
            .expect("build");
        group.bench_function(format!("hull_blade_elements_{n}"), |b| {
            b.iter(|| {
                black_box(model.wrench(black_box(&ForceInput::new(&robot, &kin, &body, 0.0))))
            })
        });
    }
    // The REMUS 100's model on its own robot, rudder at 10 deg and the propeller turning.
    let remus = Robot::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/remus100.urdf"))
        .expect("remus");
    let remus_model = ModelSpec::load(remus.model_path().expect("remus model"))
        .expect("remus model")
        .build(&remus)
        .expect("build");
    let mut remus_motions = vec![JointMotion::default(); remus.joints().len()];
    remus_motions[remus.joint_id("rudder").expect("rudder").0].angle_rad = 10f64.to_radians();
    remus_motions[remus.joint_id("propeller").expect("propeller").0].rate_rad_s = 160.0;
    let mut remus_kin = Kinematics::new(&remus);
    remus_kin.update(&remus, &remus_motions);
    let cruise = BodyState {
        linear_velocity_m_s: Vec3::new(2.5, 0.05, 0.01),
        angular_velocity_rad_s: Vec3::new(0.01, 0.0, -0.1),
        ..BodyState::default()
    };
    group.bench_function("remus100", |b| {
        b.iter(|| {
            black_box(remus_model.wrench(black_box(&ForceInput::new(
                &remus, &remus_kin, &cruise, 0.0,
            ))))
        })
    });
    // Every joint moving (angles nudged each call, so no link keeps its frame), and every
    // joint held (all links skipped), the two ends of what a gait costs.
    group.bench_function("kinematics_update", |b| {
        let mut moving = motions.clone();
        b.iter(|| {
            for m in moving.iter_mut() {
                m.angle_rad += 1e-9;
            }
            kin.update(black_box(&robot), black_box(&moving))
        })
    });
    group.bench_function("kinematics_update_held", |b| {
        b.iter(|| kin.update(black_box(&robot), black_box(&motions)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
