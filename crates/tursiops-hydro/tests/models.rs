//! Every force model: hand-computed components, zero at rest, finite
//! everywhere, mirror symmetry, no energy from drag, and Lighthill's mean thrust.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::f64::consts::{PI, TAU};
use std::path::Path;

use nalgebra::UnitQuaternion;
use proptest::prelude::*;
use tursiops_hydro::lighthill::trailing_edge_force;
use tursiops_hydro::quasi_steady::LiftLaw;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, ModelSpec, QuasiSteady, Wrench};
use tursiops_robot::{JointMotion, Kinematics, Robot, Vec3};

fn model_files() -> Vec<(String, ModelSpec)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    [
        "models/paper-quasi-steady.toml",
        "tests/fixtures/models/resistive.toml",
        "models/lighthill.toml",
        "models/lighthill-slender.toml",
        "models/unsteady-foil.toml",
    ]
    .iter()
    .map(|f| (f.to_string(), ModelSpec::load(dir.join(f)).unwrap()))
    .collect()
}

fn component(model: &dyn ForceModel, input: &ForceInput<'_>, name: &str) -> Wrench {
    let mut out = None;
    model.for_each_component(input, &mut |n, w| {
        if n == name {
            out = Some(w);
        }
    });
    out.unwrap_or_else(|| panic!("no component {name}"))
}

/// The caudal fin level and still, the body moving at V = (0.3, 0, 0.05) m/s: the fluke
/// sees V_1 = V (eq. 1), |V_1| = 0.304138 m/s, cos<n, V_1> = 0.05 / 0.304138.
#[test]
fn caudal_components_match_eqs_5_to_16_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.0, 0.05),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let qs = QuasiSteady {
        lift_law: LiftLaw::ThinWing,
        ..QuasiSteady::default()
    };
    let speed = (0.3f64 * 0.3 + 0.05 * 0.05).sqrt();
    let cos_nv = 0.05 / speed;
    // Lift (the thin-wing law): 1/2 rho S |V|^2 2 pi sin(alpha) AR / (AR + 2), AR = 3.7, S = 0.083,
    // perpendicular to V in the x-z plane on the pressure side (down, tilted forward).
    let lift = 0.5 * 1000.0 * 0.083 * speed * speed * TAU * cos_nv * 3.7 / 5.7;
    let dir = Vec3::new(0.05, 0.0, -0.3) / speed;
    let w = component(&qs, &input, "caudal_lift");
    assert!(
        (w.force - lift * dir).norm() < 1e-12,
        "{:?} vs {:?}",
        w.force,
        lift * dir
    );
    // The fluke centroid is at (-0.475, 0, 0): the moment is r x F.
    let r = Vec3::new(-0.475, 0.0, 0.0);
    assert!((w.torque - r.cross(&(lift * dir))).norm() < 1e-12);
    // Drag: C_D = 15.4 (l |V| / nu)^-0.4 with l = 0.225 m; F = -1/2 rho C_D |V| V S.
    let cd = 15.4 * (0.225 * speed / 1e-6f64).powf(-0.4);
    let drag = -0.5 * 1000.0 * cd * speed * 0.083 * Vec3::new(0.3, 0.0, 0.05);
    let w = component(&qs, &input, "caudal_drag");
    assert!((w.force - drag).norm() < 1e-12, "{:?} vs {drag:?}", w.force);
    // Pressure (cosine form of eq. 15): -1/2 rho S |V| (V . n) n = -0.5*1000*0.083*|V|*0.05 z.
    let p = -0.5 * 1000.0 * 0.083 * speed * 0.05;
    let w = component(&qs, &input, "caudal_pressure");
    assert!(
        (w.force - Vec3::new(0.0, 0.0, p)).norm() < 1e-12,
        "{:?}",
        w.force
    );
}

/// Head yawed 30 deg, body at u = 0.3 m/s: the head centroid sits at
/// r_h = (0.21 + 0.135 cos 30, 0.135 sin 30, 0) and feels eq. 27 with l = 0.27 m.
#[test]
fn head_drag_matches_eqs_27_to_30_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let mut m = vec![JointMotion::default(); robot.joints().len()];
    m[robot.joint_id("head_yaw").unwrap().0].angle_rad = 30f64.to_radians();
    let mut kin = Kinematics::new(&robot);
    kin.update(&robot, &m);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.0, 0.0),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let cd = 15.4 * (0.27 * 0.3 / 1e-6f64).powf(-0.4);
    let f = -0.5 * 1000.0 * cd * 0.09 * 0.171;
    let r = Vec3::new(
        0.21 + 0.135 * 30f64.to_radians().cos(),
        0.135 * 30f64.to_radians().sin(),
        0.0,
    );
    let w = component(&QuasiSteady::default(), &input, "head_drag");
    assert!((w.force - Vec3::new(f, 0.0, 0.0)).norm() < 1e-12);
    assert!(
        (w.torque - r.cross(&Vec3::new(f, 0.0, 0.0))).norm() < 1e-12,
        "{:?}",
        w.torque
    );
    assert!(w.torque.z > 0.0, "head to the left: a left-turning moment");
}

/// Resistive body strips in pure sway v = 0.1 m/s: the cross-flow force is
/// -1/2 rho C_cf |v| v sum(h_k dx) with an elliptic outline of height H = 0.236 m, whose
/// area tends to pi L H / 4 as the strips get finer.
#[test]
fn resistive_body_cross_flow_matches_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.0, 0.1, 0.0),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let r = tursiops_hydro::Resistive {
        strips: 2000,
        ..tursiops_hydro::Resistive::default()
    };
    let w = component(&r, &input, "body_resistive");
    let want = -0.5 * 1000.0 * 1.2 * 0.1 * 0.1 * PI * 1.011 * 0.236 / 4.0;
    assert!(
        (w.force.y - want).abs() < 1e-4 * want.abs(),
        "{} vs {want}",
        w.force.y
    );
    assert!(w.torque.z.abs() < 1e-9 && w.force.x.abs() < 1e-12);
}

/// Lighthill's reaction at the trailing edge, averaged over a cycle of a small heave
/// h = h0 sin(wt) and slope h_x = th0 sin(wt + pi/2) while swimming at U, agrees with the
/// small-amplitude mean thrust T = 1/2 m [<h_t^2> - U^2 <h_x^2>] (Lighthill 1960).
#[test]
fn lighthill_large_amplitude_thrust_averages_to_small_amplitude_thrust() {
    let (m, u, h0, th0, omega) = (241.0, 0.3, 0.01, 0.02, TAU);
    let n = 10_000;
    let mut sum = 0.0;
    for k in 0..n {
        let t = k as f64 / n as f64;
        let ht = h0 * omega * (omega * t).cos();
        let hx = th0 * (omega * t + PI / 2.0).sin();
        let norm = (1.0 + hx * hx).sqrt();
        let tangent = Vec3::new(1.0, 0.0, hx) / norm;
        let normal = Vec3::new(-hx, 0.0, 1.0) / norm;
        sum += trailing_edge_force(m, &Vec3::new(u, 0.0, ht), &tangent, &normal).x;
    }
    let mean = sum / n as f64;
    let small = 0.5 * m * ((h0 * omega).powi(2) / 2.0 - u * u * th0 * th0 / 2.0);
    assert!(small > 0.0);
    assert!(
        ((mean - small) / small).abs() < 0.05,
        "large-amplitude {mean} vs small-amplitude {small}"
    );
}

fn reflect(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, v.z)
}
fn reflect_axial(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, -v.z)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// Every model: finite output for all finite inputs (tiny speeds included), and the
    /// reflection of the state through the x-z plane reflects the wrench.
    #[test]
    fn every_model_is_finite_and_mirror_symmetric(
        u in -1.0f64..1.0, v in -0.5f64..0.5, w in -0.5f64..0.5,
        p in -1.0f64..1.0, q in -1.0f64..1.0, r in -1.0f64..1.0,
        scale in prop::sample::select(vec![1.0, 1e-6, 1e-150]),
        caudal in -0.7f64..0.7, caudal_rate in -5.0f64..5.0,
        head in -0.6f64..0.6, flap in -0.9f64..0.9, flap_rate in -5.0f64..5.0, swing in -0.9f64..0.9,
        stroke in 0.0f64..2.0, roll in -0.5f64..0.5, yaw in -3.0f64..3.0,
    ) {
        let robot = Robot::dolphin().unwrap();
        let id = |s: &str| robot.joint_id(s).unwrap().0;
        let mut m = vec![JointMotion::default(); robot.joints().len()];
        m[id("caudal")] = JointMotion { angle_rad: caudal, rate_rad_s: caudal_rate * scale, stroke_time_s: stroke, ..JointMotion::default() };
        m[id("head_yaw")].angle_rad = head;
        m[id("pectoral_left_flap")] = JointMotion { angle_rad: flap, rate_rad_s: flap_rate * scale, stroke_time_s: stroke, ..JointMotion::default() };
        m[id("pectoral_left_swing")].angle_rad = swing;
        let mut mm = m.clone();
        mm[id("head_yaw")].angle_rad = -head;
        mm.swap(id("pectoral_left_flap"), id("pectoral_right_flap"));
        mm.swap(id("pectoral_left_swing"), id("pectoral_right_swing"));
        let (mut k, mut km) = (Kinematics::new(&robot), Kinematics::new(&robot));
        k.update(&robot, &m);
        km.update(&robot, &mm);
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(u, v, w) * scale,
            angular_velocity_rad_s: Vec3::new(p, q, r) * scale,
            attitude: UnitQuaternion::from_euler_angles(roll, 0.1, yaw),
        };
        let bm = BodyState {
            linear_velocity_m_s: reflect(body.linear_velocity_m_s),
            angular_velocity_rad_s: reflect_axial(body.angular_velocity_rad_s),
            attitude: UnitQuaternion::from_euler_angles(-roll, 0.1, -yaw),
        };
        for (name, spec) in model_files() {
            let model = spec.build(&robot).unwrap();
            let a = model.wrench(&ForceInput::new(&robot, &k, &body, 0.0));
            let b = model.wrench(&ForceInput::new(&robot, &km, &bm, 0.0));
            prop_assert!(a.is_finite() && b.is_finite(), "{name}: {a:?}");
            let tol = 1e-9 * (1.0 + a.force.norm() + a.torque.norm());
            prop_assert!((reflect(a.force) - b.force).norm() < tol, "{name}: {a:?} vs {b:?}");
            prop_assert!((reflect_axial(a.torque) - b.torque).norm() < tol, "{name}: {a:?} vs {b:?}");
        }
    }

    /// Every model: zero fluid-relative velocity and still fins give exactly zero
    /// hydrodynamic wrench (the hydrostatic part is excluded: it acts at rest).
    #[test]
    fn every_model_is_zero_at_rest(caudal in -0.7f64..0.7, head in -0.6f64..0.6, flap in -0.9f64..0.9) {
        let robot = Robot::dolphin().unwrap();
        let mut m = vec![JointMotion::default(); robot.joints().len()];
        m[robot.joint_id("caudal").unwrap().0].angle_rad = caudal;
        m[robot.joint_id("head_yaw").unwrap().0].angle_rad = head;
        m[robot.joint_id("pectoral_right_flap").unwrap().0].angle_rad = flap;
        let mut k = Kinematics::new(&robot);
        k.update(&robot, &m);
        let body = BodyState::default();
        let input = ForceInput::new(&robot, &k, &body, 0.0);
        for (name, spec) in model_files() {
            let model = spec.build(&robot).unwrap();
            model.for_each_component(&input, &mut |c, w| {
                if c != "hydrostatics" {
                    assert_eq!(w, Wrench::zero(), "{name}: {c}");
                }
            });
        }
    }

    /// Drag and resistive components never put energy into the fluid-body system: the
    /// power of each, at its element's own velocity, is never positive.
    #[test]
    fn resistive_components_never_do_positive_work(
        u in -1.0f64..1.0, v in -0.5f64..0.5, w in -0.5f64..0.5, r in -1.0f64..1.0,
        caudal in -0.7f64..0.7, caudal_rate in -5.0f64..5.0, head in -0.6f64..0.6,
    ) {
        let robot = Robot::dolphin().unwrap();
        let mut m = vec![JointMotion::default(); robot.joints().len()];
        m[robot.joint_id("caudal").unwrap().0] = JointMotion { angle_rad: caudal, rate_rad_s: caudal_rate, stroke_time_s: 1.0, ..JointMotion::default() };
        m[robot.joint_id("head_yaw").unwrap().0].angle_rad = head;
        let mut k = Kinematics::new(&robot);
        k.update(&robot, &m);
        let body = BodyState { linear_velocity_m_s: Vec3::new(u, v, w), angular_velocity_rad_s: Vec3::new(0.0, 0.0, r), ..BodyState::default() };
        let input = ForceInput::new(&robot, &k, &body, 0.0);
        let resistive = tursiops_hydro::Resistive::default();
        let surfaces = k.surfaces.clone();
        let head_k = k.head.unwrap();
        resistive.for_each_component(&input, &mut |c, wr| {
            let power = match c {
                "caudal_resistive" => wr.force.dot(&body.point_velocity(&surfaces[0].position_m, &surfaces[0].velocity_m_s)),
                "pectoral_left_resistive" => wr.force.dot(&body.point_velocity(&surfaces[1].position_m, &surfaces[1].velocity_m_s)),
                "pectoral_right_resistive" => wr.force.dot(&body.point_velocity(&surfaces[2].position_m, &surfaces[2].velocity_m_s)),
                "head_resistive" => wr.force.dot(&body.point_velocity(&head_k.position_m, &head_k.velocity_m_s)),
                // Strips: the summed wrench's power at the body twist.
                _ => wr.force.dot(&body.linear_velocity_m_s) + wr.torque.dot(&body.angular_velocity_rad_s),
            };
            assert!(power <= 1e-12, "{c} does positive work {power}");
        });
    }
}

/// The left pectoral fin swung (feathered) by 0.2 rad about its span, body at u = 0.3 m/s,
/// stroke long ago (Wagner factor 1): the fin normal is (sin 0.2, 0, cos 0.2), its
/// centroid moves with the body, so V = (0.3, 0, 0) and sin(alpha) = sin 0.2.
#[test]
fn pectoral_lift_and_drag_match_eqs_18_to_25_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let mut m = vec![JointMotion::default(); robot.joints().len()];
    m[robot.joint_id("pectoral_left_swing").unwrap().0].angle_rad = 0.2;
    let mut kin = Kinematics::new(&robot);
    kin.update(&robot, &m);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.0, 0.0),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let qs = QuasiSteady {
        lift_law: LiftLaw::ThinWing,
        ..QuasiSteady::default()
    };
    // Lift: 1/2 rho S V^2 2 pi sin(0.2) AR/(AR+2), AR = 2, perpendicular to V in the x-z
    // plane; the fin moves along +x with its normal tilted forward, so lift points down.
    let lift = 0.5 * 1000.0 * 0.020 * 0.09 * TAU * 0.2f64.sin() * 2.0 / 4.0;
    let w = component(&qs, &input, "pectoral_left_lift");
    assert!(
        (w.force - Vec3::new(0.0, 0.0, -lift)).norm() < 1e-12,
        "{:?} vs {lift}",
        w.force
    );
    // Drag: C_D = 15.4 (2 r_y V / nu)^-0.4 with 2 r_y = 0.2 m.
    let cd = 15.4 * (0.2 * 0.3 / 1e-6f64).powf(-0.4);
    let drag = 0.5 * 1000.0 * cd * 0.09 * 0.020;
    let w = component(&qs, &input, "pectoral_left_drag");
    assert!(
        (w.force - Vec3::new(-drag, 0.0, 0.0)).norm() < 1e-12,
        "{:?} vs {drag}",
        w.force
    );
    // The centroid (0.12 + 0.05 sin 0.2 ... ) sits at y = +0.24: drag on the left fin yaws left.
    assert!(w.torque.z > 0.0);
}

/// Eq. 33 at omega = (0.1, -0.2, 0.3) rad/s with K_D = (0.05, 0.5, 0.5): M = -K_D omega |omega|.
#[test]
fn moment_damping_matches_eq33_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let body = BodyState {
        angular_velocity_rad_s: Vec3::new(0.1, -0.2, 0.3),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let w = component(&QuasiSteady::default(), &input, "moment_damping");
    assert!(
        (w.torque - Vec3::new(-0.05 * 0.01, 0.5 * 0.04, -0.5 * 0.09)).norm() < 1e-15,
        "{:?}",
        w.torque
    );
}

/// Eqs. 34-39 rolled by 0.3 rad: weight and buoyancy cancel (neutral), and buoyancy at
/// r_B = (0, 0, 0.005) m gives the restoring roll moment -rho g V_B 0.005 sin(0.3).
#[test]
fn hydrostatics_match_eqs_34_to_39_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let body = BodyState {
        attitude: UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let w = tursiops_hydro::Hydrostatics { mass_kg: 15.020 }.wrench(&input);
    let b = 1000.0 * 9.81 * 0.01502;
    assert!(w.force.norm() < 1e-9, "{:?}", w.force);
    assert!(
        (w.torque.x + b * 0.005 * 0.3f64.sin()).abs() < 1e-12,
        "{:?}",
        w.torque
    );
}

/// The hydrostatic wrench at any attitude is weight and buoyancy along the world's down
/// direction rotated into the body frame by nalgebra's quaternion (eqs. 34-39), at
/// attitudes mixing roll, pitch and yaw, upside down included.
#[test]
fn hydrostatics_follow_the_attitude_at_any_angle() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let (m, g) = (14.0, robot.fluid().gravity_m_s2);
    let lift = robot.fluid().density_kg_m3 * g * robot.body().buoyancy_volume_m3;
    for (roll, pitch, yaw) in [
        (0.0, 0.0, 0.0),
        (0.3, -0.7, 2.0),
        (-2.5, 1.2, -0.4),
        (std::f64::consts::PI, 0.0, 1.0),
        (0.1, 1.5, 3.0),
    ] {
        let attitude = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        let body = BodyState {
            attitude,
            ..BodyState::default()
        };
        let input = ForceInput::new(&robot, &kin, &body, 0.0);
        let w = tursiops_hydro::Hydrostatics { mass_kg: m }.wrench(&input);
        let down = attitude.inverse_transform_vector(&-Vec3::z());
        let buoyancy = -lift * down;
        assert!(
            (w.force - (m * g * down + buoyancy)).norm() < 1e-12,
            "{roll} {pitch} {yaw}"
        );
        let torque = robot.body().centre_of_buoyancy_m.cross(&buoyancy);
        assert!((w.torque - torque).norm() < 1e-12, "{roll} {pitch} {yaw}");
    }
}

/// Lighthill's trailing-edge reaction by hand: m = 241 kg/m, V = (0.3, 0, 0.1), level
/// fluke (t = x, n = z): u = 0.3, w = 0.1, F = (1/2 m w^2, 0, -m w u) = (1.205, 0, -7.23).
#[test]
fn lighthill_trailing_edge_force_by_hand() {
    let f = trailing_edge_force(241.0, &Vec3::new(0.3, 0.0, 0.1), &Vec3::x(), &Vec3::z());
    assert!((f - Vec3::new(1.205, 0.0, -7.23)).norm() < 1e-12, "{f:?}");
}

proptest! {
    /// The closed-form planar sum of the body strips (prefix sums of `h x^m`, prepared)
    /// equals the strip-by-strip sum (unprepared), wherever the sway velocity's zero
    /// crossing falls along the body, including pure sway and pure yaw.
    #[test]
    fn planar_strip_sums_in_closed_form_equal_the_strip_loop(
        u in -0.5f64..0.5,
        v in prop_oneof![Just(0.0), -0.3f64..0.3],
        r in prop_oneof![Just(0.0), -2.0f64..2.0],
        strips in 1usize..40,
    ) {
        let robot = Robot::dolphin().unwrap();
        let kin = Kinematics::new(&robot);
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(u, v, 0.0),
            angular_velocity_rad_s: Vec3::new(0.0, 0.0, r),
            ..BodyState::default()
        };
        let input = ForceInput::new(&robot, &kin, &body, 0.0);
        let loop_sum = tursiops_hydro::Resistive {
            strips,
            body_axial: 0.004,
            ..tursiops_hydro::Resistive::default()
        };
        let mut closed = loop_sum.clone();
        closed.prepare(&robot);
        prop_assert!(!closed.strip_moments.is_empty());
        let a = component(&loop_sum, &input, "body_resistive");
        let b = component(&closed, &input, "body_resistive");
        let scale = 1e-12 * (1.0 + a.force.norm() + a.torque.norm());
        prop_assert!((a.force - b.force).norm() < scale, "{:?} vs {:?}", a.force, b.force);
        prop_assert!((a.torque - b.torque).norm() < scale, "{:?} vs {:?}", a.torque, b.torque);
    }
}

/// Allen and Perkins's potential normal force on the head (resistive
/// `head_potential_factor`), by hand: the head straight, the body moving at 0.3 m/s at
/// 10 deg of sideslip. `F = -1/2 rho (pi H^2 / 2) (a.V) V_perp`, of magnitude
/// `1/2 rho |V|^2 (pi H^2 / 2) sin(alpha) cos(alpha)`, normal to the head's axis and
/// against the cross-flow; reversed with the axial flow; zero at rest.
#[test]
fn head_potential_normal_force_matches_allen_and_perkins_by_hand() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let model = tursiops_hydro::Resistive {
        fin_normal: 0.0,
        fin_tangential: 0.0,
        body_cross_flow: 0.0,
        body_axial: 0.0,
        head_cross_flow: 0.0,
        head_potential: 1.0,
        ..tursiops_hydro::Resistive::default()
    };
    let (speed, alpha) = (0.3_f64, 10.0_f64.to_radians());
    let h = 0.236;
    let magnitude = 0.5 * 1000.0 * speed * speed * (PI * h * h / 2.0) * alpha.sin() * alpha.cos();
    for (sign, label) in [(1.0, "forward"), (-1.0, "backward")] {
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(sign * speed * alpha.cos(), speed * alpha.sin(), 0.0),
            ..BodyState::default()
        };
        let input = ForceInput::new(&robot, &kin, &body, 0.0);
        let w = component(&model, &input, "head_resistive");
        // Sliding to the left (+y) while moving forward pushes the head to the right;
        // moving backward, to the left.
        let want = Vec3::new(0.0, -sign * magnitude, 0.0);
        assert!(
            (w.force - want).norm() < 1e-12,
            "{label}: {:?} vs {want:?}",
            w.force
        );
    }
    let rest = BodyState::default();
    let input = ForceInput::new(&robot, &kin, &rest, 0.0);
    assert_eq!(
        component(&model, &input, "head_resistive").force,
        Vec3::zeros()
    );
}
