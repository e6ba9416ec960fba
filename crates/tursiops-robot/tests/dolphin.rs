//! The embedded dolphin against the paper's Tables 1-2 and eqs. 3-4.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use tursiops_robot::{JointMotion, Kinematics, Robot, RobotError, Vec3};

fn dolphin() -> Robot {
    Robot::dolphin().expect("embedded dolphin loads")
}

#[test]
fn composite_mass_and_inertia_are_the_papers() {
    let rb = dolphin().rigid_body();
    assert!((rb.mass_kg - 15.020).abs() < 1e-9, "mass {}", rb.mass_kg);
    assert!(rb.com_m.norm() < 1e-9, "centre of mass {:?}", rb.com_m);
    let i = rb.inertia_kg_m2;
    // Table 2 in REP-103 axes: Ixx 0.363, Iyy 3.238 (paper Jzz), Izz 3.266 (paper Jyy).
    for (k, want) in [0.363, 3.238, 3.266].iter().enumerate() {
        assert!((i[(k, k)] - want).abs() < 1e-6, "I[{k}{k}] = {}", i[(k, k)]);
    }
    assert!(i[(0, 2)].abs() < 1e-6 && i[(0, 1)].abs() < 1e-12);
}

#[test]
fn seven_joints_with_the_head_yaw_limit() {
    let r = dolphin();
    assert_eq!(r.joints().len(), 7);
    let yaw = &r.joints()[r.joint_id("head_yaw").unwrap().0];
    let (lo, hi) = yaw.limits_rad().unwrap();
    assert!((lo.to_degrees() + 40.0).abs() < 1e-6 && (hi.to_degrees() - 40.0).abs() < 1e-6);
    for name in [
        "head_pitch",
        "pectoral_left_swing",
        "pectoral_left_flap",
        "pectoral_right_swing",
        "pectoral_right_flap",
        "caudal",
    ] {
        assert!(r.joint_id(name).is_ok(), "{name}");
    }
}

#[test]
fn fin_areas_are_the_papers() {
    let r = dolphin();
    let areas: Vec<f64> = r.surfaces.iter().map(|s| s.area_m2).collect();
    assert_eq!(areas, vec![0.083, 0.020, 0.020]);
    assert_eq!(r.head.as_ref().unwrap().area_m2, 0.171);
    assert_eq!(
        r.added_mass.diagonal,
        [1.459, 20.728, 20.728, 0.001, 0.850, 0.850]
    );
}

#[test]
fn geometry_volume_is_close_to_neutral_buoyancy() {
    let g = dolphin().geometry();
    assert!(
        (g.volume_m3 - 0.01502).abs() / 0.01502 < 0.01,
        "volume {}",
        g.volume_m3
    );
    let pec = g
        .link_areas_m2
        .iter()
        .find(|(n, _)| n == "pectoral_left_fin")
        .unwrap()
        .1;
    assert!((pec - 0.020).abs() < 1e-12);
}

/// Paper eq. 3 (first line) mapped to REP-103: the caudal centroid at angle theta is at
/// (-q_x - C_x cos theta, 0, C_x sin theta) for a rotation about +y.
#[test]
fn caudal_centroid_follows_eq3() {
    let r = dolphin();
    let c = r.joint_id("caudal").unwrap();
    let mut m = vec![JointMotion::default(); r.joints().len()];
    let theta: f64 = 0.3;
    m[c.0] = JointMotion {
        angle_rad: theta,
        rate_rad_s: 2.0,
        stroke_time_s: 0.1,
    };
    let mut k = Kinematics::new(&r);
    k.update(&r, &m);
    let p = k.surfaces[0].position_m;
    let want = Vec3::new(-0.25 - 0.225 * theta.cos(), 0.0, 0.225 * theta.sin());
    assert!((p - want).norm() < 1e-12, "{p:?} vs {want:?}");
    // Eq. 4: v_0 = C_x theta_dot (sin theta, 0, cos theta) in these axes.
    let v = k.surfaces[0].velocity_m_s;
    let want_v = Vec3::new(0.225 * 2.0 * theta.sin(), 0.0, 0.225 * 2.0 * theta.cos());
    assert!((v - want_v).norm() < 1e-12, "{v:?} vs {want_v:?}");
}

/// The relative velocity of every element is the time derivative of its position.
#[test]
fn element_velocity_is_the_derivative_of_position() {
    let r = dolphin();
    let n = r.joints().len();
    let angles = |t: f64| -> Vec<JointMotion> {
        (0..n)
            .map(|j| {
                let w = 1.0 + j as f64 * 0.37;
                JointMotion {
                    angle_rad: 0.3 * (w * t).sin(),
                    rate_rad_s: 0.3 * w * (w * t).cos(),
                    stroke_time_s: 1.0,
                }
            })
            .collect()
    };
    let (t, h) = (0.7, 1e-6);
    let mut k = Kinematics::new(&r);
    let mut kp = Kinematics::new(&r);
    let mut km = Kinematics::new(&r);
    k.update(&r, &angles(t));
    kp.update(&r, &angles(t + h));
    km.update(&r, &angles(t - h));
    for i in 0..k.surfaces.len() {
        let fd = (kp.surfaces[i].position_m - km.surfaces[i].position_m) / (2.0 * h);
        assert!(
            (fd - k.surfaces[i].velocity_m_s).norm() < 1e-7,
            "surface {i}"
        );
        let dn = (kp.surfaces[i].normal - km.surfaces[i].normal) / (2.0 * h);
        let want = k.surfaces[i]
            .angular_velocity_rad_s
            .cross(&k.surfaces[i].normal);
        assert!((dn - want).norm() < 1e-7, "normal {i}");
    }
    let (hp, hm, h0) = (kp.head.unwrap(), km.head.unwrap(), k.head.unwrap());
    assert!(((hp.position_m - hm.position_m) / (2.0 * h) - h0.velocity_m_s).norm() < 1e-7);
}

#[test]
fn hydro_file_naming_a_missing_link_is_an_error_naming_it() {
    let hydro = tursiops_robot::DOLPHIN_HYDRO.replace("link = \"head\"", "link = \"snout\"");
    let err = Robot::from_strs(
        tursiops_robot::DOLPHIN_URDF,
        Path::new("d.urdf"),
        &hydro,
        Path::new("d.hydro.toml"),
        "test",
    )
    .unwrap_err();
    assert!(matches!(err, RobotError::MissingLink { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("d.hydro.toml") && msg.contains("head.link") && msg.contains("snout"),
        "{msg}"
    );
}

#[test]
fn malformed_urdf_is_an_error_naming_the_file() {
    let err = Robot::from_strs(
        "<robot name='x'><link name=",
        Path::new("bad.urdf"),
        tursiops_robot::DOLPHIN_HYDRO,
        Path::new("d.hydro.toml"),
        "t",
    )
    .unwrap_err();
    assert!(
        err.to_string().starts_with("bad.urdf: malformed URDF"),
        "{err}"
    );
}

#[test]
fn negative_area_is_rejected_with_its_key() {
    let hydro = tursiops_robot::DOLPHIN_HYDRO.replace("area_m2 = 0.083", "area_m2 = -0.083");
    let err = Robot::from_strs(
        tursiops_robot::DOLPHIN_URDF,
        Path::new("d.urdf"),
        &hydro,
        Path::new("d.hydro.toml"),
        "t",
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("surface[0].area_m2") && err.to_string().contains("-0.083"),
        "{err}"
    );
}

#[test]
fn unknown_key_is_rejected() {
    let hydro = tursiops_robot::DOLPHIN_HYDRO.replace("[head]", "[head]\nareaa_m2 = 1.0");
    let err = Robot::from_strs(
        tursiops_robot::DOLPHIN_URDF,
        Path::new("d.urdf"),
        &hydro,
        Path::new("d.hydro.toml"),
        "t",
    )
    .unwrap_err();
    assert!(err.to_string().contains("areaa_m2"), "{err}");
}

#[test]
fn loads_from_files_on_disk() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let a = Robot::load(dir.join("dolphin.hydro.toml")).unwrap();
    let b = Robot::load(dir.join("dolphin.urdf")).unwrap();
    assert_eq!(a.rigid_body(), b.rigid_body());
    assert!(
        Robot::load(dir.join("nope.hydro.toml"))
            .unwrap_err()
            .to_string()
            .contains("nope.hydro.toml")
    );
}

/// A subset composite: over every link it is the whole robot's composite; over one link
/// at its own frame, its inertia about the centre of mass is the URDF inertial's.
#[test]
fn composite_of_links_and_inertia_about_the_centre_of_mass() {
    let r = dolphin();
    let poses = r.link_poses(&[]);
    let all = r.composite_of(
        poses
            .iter()
            .enumerate()
            .map(|(i, p)| (tursiops_robot::LinkId(i), *p)),
    );
    let whole = r.rigid_body();
    assert!((all.mass_kg - whole.mass_kg).abs() < 1e-12);
    assert!((all.inertia_kg_m2 - whole.inertia_kg_m2).abs().max() < 1e-12);
    let fin = r.link_id("pectoral_left_fin").unwrap();
    let one = r.composite_of([(fin, nalgebra::Isometry3::identity())]);
    let link = &r.links()[fin.0];
    assert!((one.com_m - link.com_m).norm() < 1e-15);
    assert!((one.inertia_about_com() - link.inertia_kg_m2).abs().max() < 1e-15);
    // About the origin it is larger by the parallel-axis term m (|c|^2 - c_z^2) about z.
    let c = link.com_m;
    let dz = one.inertia_kg_m2[(2, 2)] - link.inertia_kg_m2[(2, 2)];
    assert!((dz - link.mass_kg * (c.x * c.x + c.y * c.y)).abs() < 1e-15);
}
