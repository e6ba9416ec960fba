//! The embedded dolphin against the paper's Tables 1-2 and eqs. 3-4.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use tursiops_robot::{JointMotion, Kinematics, Robot, RobotError, Vec3};

fn dolphin() -> Robot {
    Robot::dolphin().expect("embedded dolphin loads")
}

/// The dolphin's URDF with `hydro` as its hydro file (`d.urdf`, `d.hydro.toml`).
fn with_hydro(hydro: &str) -> Result<Robot, tursiops_robot::RobotError> {
    Robot::from_strs(
        tursiops_robot::DOLPHIN_URDF,
        Path::new("d.urdf"),
        hydro,
        Path::new("d.hydro.toml"),
        "t",
    )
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
    let areas: Vec<f64> = r.surfaces().iter().map(|s| s.area_m2).collect();
    assert_eq!(areas, vec![0.083, 0.020, 0.020]);
    assert_eq!(r.head().unwrap().area_m2, 0.171);
    assert_eq!(
        r.added_mass().diagonal,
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
        ..JointMotion::default()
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
                    ..JointMotion::default()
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
    let err = with_hydro(&hydro).unwrap_err();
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
fn a_urdf_nested_to_any_depth_is_refused_without_a_crash() {
    let urdf = tursiops_robot::DOLPHIN_URDF;
    let end = urdf.find("</robot>").unwrap();
    let load = |text: &str| {
        Robot::from_strs(
            text,
            Path::new("deep.urdf"),
            tursiops_robot::DOLPHIN_HYDRO,
            Path::new("d.hydro.toml"),
            "t",
        )
    };
    let limit = tursiops_robot::MAX_URDF_DEPTH;
    // Closed and unclosed, just past the limit and far past it (15,000 levels, a 105 KB
    // file, overflowed the parser's stack before the limit).
    for depth in [limit, 15_000, 100_000] {
        for closed in [true, false] {
            let close = if closed {
                "</x>".repeat(depth)
            } else {
                String::new()
            };
            let text = format!(
                "{}{}{close}{}",
                &urdf[..end],
                "<x>".repeat(depth),
                &urdf[end..]
            );
            let err = load(&text).unwrap_err().to_string();
            assert!(
                err.starts_with("deep.urdf: malformed URDF: elements nested more than 100 deep"),
                "{depth} {closed}: {err}"
            );
        }
    }
    // Within the limit the scan lets the file through to the URDF reader.
    assert!(load(urdf).is_ok());
}

#[test]
fn negative_area_is_rejected_with_its_key() {
    let hydro = tursiops_robot::DOLPHIN_HYDRO.replace("area_m2 = 0.083", "area_m2 = -0.083");
    let err = with_hydro(&hydro).unwrap_err();
    assert!(
        err.to_string().contains("surface[0].area_m2") && err.to_string().contains("-0.083"),
        "{err}"
    );
}

#[test]
fn unknown_key_is_rejected() {
    let hydro = tursiops_robot::DOLPHIN_HYDRO.replace("[head]", "[head]\nareaa_m2 = 1.0");
    let err = with_hydro(&hydro).unwrap_err();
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

/// The paper's eqs. 3, 4 and 22 for the left pectoral fin (joints 2, 3) and the right one
/// (joints 4, 5), worked by hand and mapped to REP-103 (paper y -> z, paper z -> -y), at
/// non-zero swing and flap angles and rates. tursiops' swing angle `s` is the paper's
/// `90 deg - theta_2` (0 level, 90 deg upright); its flap angle is `theta_3` on the left
/// and `-theta_5` on the right, so that equal joint angles are mirror images.
#[test]
fn pectoral_normals_and_centroids_follow_eqs_3_4_and_22_on_both_sides() {
    let r = dolphin();
    let (px, pz, ry, rz) = (0.120, 0.140, 0.100, 0.050);
    let cases: [(f64, f64, f64, f64); 5] = [
        (90.0, 0.0, 1.5, -2.0),
        (90.0, 20.0, 0.0, 3.0),
        (75.0, -30.0, 2.0, 1.0),
        (30.0, 45.0, -1.2, 0.7),
        (0.0, 10.0, 0.4, -0.9),
    ];
    for (s_deg, f_deg, s_rate, f_rate) in cases {
        let mut m = vec![JointMotion::default(); r.joints().len()];
        for side in ["left", "right"] {
            let set = |m: &mut Vec<JointMotion>, name: &str, angle: f64, rate: f64| {
                m[r.joint_id(name).unwrap().0] = JointMotion {
                    angle_rad: angle,
                    rate_rad_s: rate,
                    stroke_time_s: 0.1,
                    ..JointMotion::default()
                };
            };
            set(
                &mut m,
                &format!("pectoral_{side}_swing"),
                s_deg.to_radians(),
                s_rate,
            );
            set(
                &mut m,
                &format!("pectoral_{side}_flap"),
                f_deg.to_radians(),
                f_rate,
            );
        }
        let mut k = Kinematics::new(&r);
        k.update(&r, &m);
        // Left fin, paper joints 2 (swing) and 3 (flap).
        let (t2, t3) = ((90.0 - s_deg).to_radians(), f_deg.to_radians());
        let (d2, d3) = (-s_rate, f_rate);
        let (s2, c2, s3, c3) = (t2.sin(), t2.cos(), t3.sin(), t3.cos());
        // Eq. 22: n_2 = (c2 c3, s2 c3, -s3) in paper axes.
        let n_left = Vec3::new(c2 * c3, s3, s2 * c3);
        // Eq. 3 (first component with p_x, the erratum): r_2.
        let r_left = Vec3::new(
            px - ry * c2 * s3 + rz * s2,
            pz + ry * c3,
            -ry * s2 * s3 - rz * c2,
        );
        // Eq. 4: v_0^2.
        let v_left = Vec3::new(
            ry * d2 * s2 * s3 - ry * d3 * c2 * c3 + rz * d2 * c2,
            -(ry * d3 * s3),
            -ry * d2 * c2 * s3 - ry * d3 * s2 * c3 + rz * d2 * s2,
        );
        // Right fin, paper joints 4 (swing) and 5 (flap), theta_5 = -flap.
        let (t4, t5) = (t2, -t3);
        let (d4, d5) = (d2, -d3);
        let (s4, c4, s5, c5) = (t4.sin(), t4.cos(), t5.sin(), t5.cos());
        let n_right = Vec3::new(c4 * c5, s5, s4 * c5);
        let r_right = Vec3::new(
            px + ry * c4 * s5 + rz * s4,
            -(pz + ry * c5),
            ry * s4 * s5 - rz * c4,
        );
        // Eq. 4's v_0^3 with its second component's middle term's sign corrected (the
        // printed `- r_y theta5_dot sin theta4 cos theta5` is not the derivative of eq. 3;
        // docs/MODEL.md): the time derivative of r_3.
        let v_right = Vec3::new(
            -ry * d4 * s4 * s5 + ry * d5 * c4 * c5 + rz * d4 * c4,
            ry * d5 * s5,
            ry * d4 * c4 * s5 + ry * d5 * s4 * c5 + rz * d4 * s4,
        );
        let ctx = format!("swing {s_deg} deg, flap {f_deg} deg");
        for (i, n, p, v) in [(1, n_left, r_left, v_left), (2, n_right, r_right, v_right)] {
            let e = &k.surfaces[i];
            assert!(
                (e.normal - n).norm() < 1e-12,
                "{ctx}, surface {i}: normal {:?} vs {n:?}",
                e.normal
            );
            assert!(
                (e.position_m - p).norm() < 1e-12,
                "{ctx}, surface {i}: centroid {:?} vs {p:?}",
                e.position_m
            );
            assert!(
                (e.velocity_m_s - v).norm() < 1e-12,
                "{ctx}, surface {i}: velocity {:?} vs {v:?}",
                e.velocity_m_s
            );
        }
        // Mirror images: y negated, x and z equal.
        let mirror = Vec3::new(1.0, -1.0, 1.0);
        let (a, b) = (&k.surfaces[1], &k.surfaces[2]);
        assert!(
            (a.normal.component_mul(&mirror) - b.normal).norm() < 1e-12,
            "{ctx}"
        );
        assert!(
            (a.position_m.component_mul(&mirror) - b.position_m).norm() < 1e-12,
            "{ctx}"
        );
        assert!(
            (a.chord.component_mul(&mirror) - b.chord).norm() < 1e-12,
            "{ctx}"
        );
    }
}

/// Flapping an upright fin turns its normal (eq. 22: dn/d theta_3 != 0) and sweeps its
/// centroid front and back; flapping a level fin moves it up and down.
#[test]
fn flapping_an_upright_fin_sweeps_it_front_and_back() {
    let r = dolphin();
    let swing = r.joint_id("pectoral_left_swing").unwrap().0;
    let flap = r.joint_id("pectoral_left_flap").unwrap().0;
    let at = |s: f64, f: f64, rate: f64| {
        let mut m = vec![JointMotion::default(); r.joints().len()];
        m[swing].angle_rad = s;
        m[flap] = JointMotion {
            angle_rad: f,
            rate_rad_s: rate,
            stroke_time_s: 0.1,
            ..JointMotion::default()
        };
        let mut k = Kinematics::new(&r);
        k.update(&r, &m);
        k.surfaces[1]
    };
    let up = std::f64::consts::FRAC_PI_2;
    let (n0, n1) = (at(up, 0.0, 0.0).normal, at(up, 0.3, 0.0).normal);
    assert!((n0 - Vec3::x()).norm() < 1e-12, "{n0:?}");
    assert!(
        (n1 - n0).norm() > 0.29,
        "the normal turns with the flap angle"
    );
    let v = at(up, 0.0, 1.0).velocity_m_s;
    assert!(
        v.x.abs() > 0.09 && v.z.abs() < 1e-12,
        "front and back: {v:?}"
    );
    let v = at(0.0, 0.0, 1.0).velocity_m_s;
    assert!(
        v.z.abs() > 0.09 && v.x.abs() < 1e-12,
        "level fin flaps up and down: {v:?}"
    );
}

/// The dolphin's URDF with `n` extra fixed links, either all on the body (a star) or each
/// on the one before (a chain), every one at the body's origin so the centre of mass stays.
fn extended_urdf(n: usize, chain: bool, name: impl Fn(usize) -> String) -> String {
    let urdf = include_str!("../../../robots/dolphin.urdf");
    let (head, _) = urdf.rsplit_once("</robot>").expect("a robot element");
    let mut s = head.to_string();
    for i in 0..n {
        let parent = if chain && i > 0 {
            name(i - 1)
        } else {
            "body".to_string()
        };
        let child = name(i);
        s.push_str(&format!(
            "<link name=\"{child}\"><inertial><mass value=\"0.001\"/><inertia ixx=\"1e-9\" ixy=\"0\" ixz=\"0\" iyy=\"1e-9\" iyz=\"0\" izz=\"1e-9\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/></joint>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

fn load_text(urdf: &str) -> Result<Robot, RobotError> {
    Robot::from_strs(
        urdf,
        Path::new("big.urdf"),
        include_str!("../../../robots/dolphin.hydro.toml"),
        Path::new("big.hydro.toml"),
        "test",
    )
}

#[test]
fn large_urdfs_load_as_a_tree_whether_wide_or_deep() {
    let n = 20_000;
    for chain in [false, true] {
        let r = load_text(&extended_urdf(n, chain, |i| format!("x{i}"))).expect("loads");
        assert_eq!(r.links().len(), 8 + n);
        assert_eq!(r.joints().len(), 7 + n);
        let rb = r.rigid_body();
        assert!((rb.mass_kg - (15.020 + 0.001 * n as f64)).abs() < 1e-6);
        // Every joint joins the links its URDF names, each link after its parent.
        let index: std::collections::HashMap<&str, usize> = r
            .links()
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let link = |name: &str| index[name];
        let mut extra = 0;
        for (i, j) in r.joints().iter().enumerate() {
            // The added joints, `j<k>`, among the dolphin's own (stored in link order).
            let Some(k) = j
                .name
                .strip_prefix('j')
                .and_then(|k| k.parse::<usize>().ok())
            else {
                continue;
            };
            extra += 1;
            let parent = if chain && k > 0 {
                format!("x{}", k - 1)
            } else {
                "body".into()
            };
            assert_eq!(j.parent.0, link(&parent), "joint {i} {}", j.name);
            assert_eq!(j.child.0, link(&format!("x{k}")), "joint {i} {}", j.name);
            assert!(j.parent.0 < j.child.0);
        }
        assert_eq!(extra, n);
    }
}

#[test]
fn names_with_entities_or_repeated_are_read_and_refused_as_urdf_rs_would() {
    // Entities in names leave the one-pass reader's borrowed path: the name is unescaped.
    let r = load_text(&extended_urdf(3, false, |i| format!("x&amp;{i}"))).expect("loads");
    assert!(r.link_id("x&2").is_some());
    // A link defined twice is an error naming it.
    let e = load_text(&extended_urdf(3, false, |_| "twin".to_string()))
        .expect_err("a repeated link is refused")
        .to_string();
    assert!(e.contains("twin") && e.contains("big.urdf"), "{e}");
}

/// The dolphin's `[hull]`: seven stations from the fluke root to the head joint, the nose
/// at the head's tip, sections interpolated linearly, the tail stock at the fluke root.
#[test]
fn hull_planform_is_read_and_interpolated() {
    let robot = Robot::dolphin().unwrap();
    let hull = robot.hull().expect("the dolphin has a [hull]");
    assert_eq!(hull.stations.len(), 7);
    assert_eq!(hull.extent_m(), (-0.40, 0.21));
    assert_eq!(hull.nose_x_m, 0.48);
    let (w, h) = hull.section(-0.35);
    assert!(
        (w - 0.05).abs() < 1e-12 && (h - 0.10).abs() < 1e-12,
        "{w} {h}"
    );
    assert_eq!(hull.section(0.3), (0.0, 0.0));
    let t = hull.tail_stock.expect("a tail stock");
    assert_eq!(
        (t.trailing_edge_x_m, t.length_m, t.height_m),
        (-0.40, 0.15, 0.08)
    );
}

/// A bad `[hull]` is one error naming the file, the key and the value.
#[test]
fn bad_hull_tables_are_rejected_with_their_key() {
    let cases = [
        (
            "station_x_m = [-0.40, -0.30,",
            "station_x_m = [-0.40, -0.50,",
            "hull.station_x_m[1]",
        ),
        ("width_m     = [0.03, ", "width_m     = [", "hull.width_m"),
        (
            "height_m    = [0.08,",
            "height_m    = [-0.08,",
            "hull.height_m[0]",
        ),
        ("nose_x_m = 0.48", "nose_x_m = 0.1", "hull.nose_x_m"),
        (
            "height_m = 0.08  ",
            "height_m = 0.0  ",
            "hull.tail_stock.height_m",
        ),
    ];
    for (from, to, key) in cases {
        assert!(tursiops_robot::DOLPHIN_HYDRO.contains(from), "{from}");
        let hydro = tursiops_robot::DOLPHIN_HYDRO.replacen(from, to, 1);
        let err = with_hydro(&hydro).unwrap_err().to_string();
        assert!(
            err.contains("d.hydro.toml") && err.contains(key) && !err.contains('\n'),
            "{key}: {err}"
        );
    }
}
