//! Physics of the quasi-steady model at documented states.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use nalgebra::UnitQuaternion;
use tursiops_hydro::quasi_steady::{LiftLaw, drag_coefficient, wagner_factor};
use tursiops_hydro::{BodyState, ForceInput, ForceModel, ModelSpec, QuasiSteady, Wrench};
use tursiops_robot::{DOLPHIN_HYDRO, DOLPHIN_URDF, JointMotion, Kinematics, Robot, Vec3};

fn setup() -> (Robot, Kinematics) {
    let r = Robot::dolphin().unwrap();
    let k = Kinematics::new(&r);
    (r, k)
}

fn eval(model: &dyn ForceModel, robot: &Robot, kin: &Kinematics, body: &BodyState) -> Wrench {
    model.wrench(&ForceInput::new(robot, kin, body, 0.0))
}

#[test]
fn zero_velocity_and_still_fins_give_exactly_zero_wrench() {
    let (r, k) = setup();
    let w = eval(&QuasiSteady::default(), &r, &k, &BodyState::default());
    assert_eq!(w, Wrench::zero());
}

#[test]
fn drag_law_is_zero_at_zero_speed_and_finite_near_it() {
    assert_eq!(drag_coefficient(1000.0, 0.1, 0.2, 1e-6, 0.0), 0.0);
    for v in [1e-300, 1e-12, 1e-6, 1.0] {
        let c = drag_coefficient(1000.0, 0.1, 0.2, 1e-6, v);
        assert!(c.is_finite() && c >= 0.0 && (c * v).is_finite());
    }
}

/// Body drag of eqs. 31-32 at u = 0.3 m/s, by hand:
/// Re = L u / nu = 1.011 * 0.3 / 1e-6 = 303300; C_D = 15.4 Re^-0.4;
/// F = 1/2 rho C_D u^2 S = 0.5 * 1000 * C_D * 0.09 * 0.735.
#[test]
fn body_drag_matches_eq31_by_hand() {
    let (r, k) = setup();
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.0, 0.0),
        ..BodyState::default()
    };
    let mut got = None;
    QuasiSteady::default().for_each_component(
        &ForceInput::new(&r, &k, &body, 0.0),
        &mut |name, w| {
            if name == "body_drag" {
                got = Some(w);
            }
        },
    );
    let cd = 15.4 * 303300f64.powf(-0.4);
    let want = 0.5 * 1000.0 * cd * 0.09 * 0.735;
    let w = got.unwrap();
    assert!(
        (w.force.x + want).abs() < 1e-9 * want,
        "{} vs {}",
        w.force.x,
        -want
    );
    assert!(want > 3.0 && want < 3.5, "C_D {cd}, F {want}");
}

#[test]
fn wagner_factor_starts_at_half_and_tends_to_one() {
    assert!((wagner_factor(0.0) - 0.5).abs() < 1e-12);
    assert!((wagner_factor(f64::INFINITY) - 1.0).abs() < 1e-12);
    assert!(wagner_factor(10.0) > wagner_factor(1.0));
}

fn mirror_v(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, v.z)
}
fn mirror_axial(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, -v.z)
}

/// Reflecting the state through the body's x-z plane reflects the wrench: forces as
/// polar vectors, torques as axial vectors.
#[test]
fn reflected_state_gives_reflected_wrench() {
    let r = Robot::dolphin().unwrap();
    let model = ModelSpec::paper().unwrap().build(&r).unwrap();
    let n = r.joints().len();
    let id = |s: &str| r.joint_id(s).unwrap().0;
    let mut m = vec![JointMotion::default(); n];
    m[id("caudal")] = JointMotion {
        angle_rad: 0.2,
        rate_rad_s: 1.1,
        stroke_time_s: 0.2,
        ..JointMotion::default()
    };
    m[id("head_yaw")] = JointMotion {
        angle_rad: 0.3,
        rate_rad_s: 0.0,
        stroke_time_s: f64::INFINITY,
        ..JointMotion::default()
    };
    m[id("pectoral_left_flap")] = JointMotion {
        angle_rad: 0.4,
        rate_rad_s: -2.0,
        stroke_time_s: 0.1,
        ..JointMotion::default()
    };
    m[id("pectoral_left_swing")] = JointMotion {
        angle_rad: 0.1,
        rate_rad_s: 0.5,
        stroke_time_s: 0.3,
        ..JointMotion::default()
    };
    let mut mm = m.clone();
    mm[id("head_yaw")].angle_rad = -0.3;
    mm.swap(id("pectoral_left_flap"), id("pectoral_right_flap"));
    mm.swap(id("pectoral_left_swing"), id("pectoral_right_swing"));
    let mut k = Kinematics::new(&r);
    let mut km = Kinematics::new(&r);
    k.update(&r, &m);
    km.update(&r, &mm);
    let att = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let (roll, pitch, yaw) = att.euler_angles();
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.05, -0.02),
        angular_velocity_rad_s: Vec3::new(0.1, 0.2, 0.3),
        attitude: att,
    };
    let bm = BodyState {
        linear_velocity_m_s: mirror_v(body.linear_velocity_m_s),
        angular_velocity_rad_s: mirror_axial(body.angular_velocity_rad_s),
        attitude: UnitQuaternion::from_euler_angles(-roll, pitch, -yaw),
    };
    let w = eval(&model, &r, &k, &body);
    let wm = eval(&model, &r, &km, &bm);
    assert!(
        (mirror_v(w.force) - wm.force).norm() < 1e-12 * w.force.norm().max(1.0),
        "{w:?} {wm:?}"
    );
    assert!(
        (mirror_axial(w.torque) - wm.torque).norm() < 1e-12 * w.torque.norm().max(1.0),
        "{w:?} {wm:?}"
    );
}

/// Drag, pressure and damping take energy out of the fluid-body system: the power of each
/// at the element's own velocity is never positive. The thin wing's lift does no work on
/// the chordwise inflow; the plate law's force (normal force and suction together, with a
/// suction efficiency of at most 1) does none that is positive.
#[test]
fn dissipative_components_never_do_positive_work() {
    for law in [LiftLaw::Plate, LiftLaw::ThinWing] {
        dissipation_with(law);
    }
}

fn dissipation_with(law: LiftLaw) {
    let r = Robot::dolphin().unwrap();
    let model = QuasiSteady {
        lift_law: law,
        leading_edge_suction: 1.0,
        ..QuasiSteady::default()
    };
    let n = r.joints().len();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..500 {
        let m: Vec<JointMotion> = (0..n)
            .map(|_| JointMotion {
                angle_rad: 0.5 * rnd(),
                rate_rad_s: 3.0 * rnd(),
                stroke_time_s: 0.5 * (rnd() + 1.0),
                ..JointMotion::default()
            })
            .collect();
        let mut k = Kinematics::new(&r);
        k.update(&r, &m);
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(rnd(), rnd(), rnd()),
            angular_velocity_rad_s: Vec3::new(rnd(), rnd(), rnd()),
            attitude: UnitQuaternion::identity(),
        };
        let input = ForceInput::new(&r, &k, &body, 0.0);
        // Components come per surface as lift, drag (and pressure for the caudal fin).
        let mut current = 0usize;
        let mut seen = 0usize;
        model.for_each_component(&input, &mut |name, w| {
            if name.ends_with("_lift") {
                current = seen;
                seen += 1;
            }
            let power = if name == "body_drag" {
                w.force.dot(&body.linear_velocity_m_s)
            } else if name == "moment_damping" {
                w.torque.dot(&body.angular_velocity_rad_s)
            } else if name.ends_with("_drag")
                || name.ends_with("_pressure")
                || name.ends_with("_lift")
            {
                let e = if name == "head_drag" {
                    k.head.unwrap()
                } else {
                    k.surfaces[current]
                };
                let v = body.point_velocity(&e.position_m, &e.velocity_m_s);
                if name.ends_with("_lift") {
                    let inflow = v - e.span * e.span.dot(&v);
                    let p = w.force.dot(&inflow);
                    let tol = 1e-9 * (1.0 + w.force.norm() * inflow.norm());
                    if law == LiftLaw::ThinWing {
                        // Lift is perpendicular to the chordwise inflow: no work on it.
                        assert!(p.abs() < tol, "{name}");
                    }
                    if law == LiftLaw::ThinWing {
                        0.0
                    } else {
                        p - tol
                    }
                } else {
                    w.force.dot(&v)
                }
            } else {
                0.0
            };
            assert!(power <= 1e-12, "{name} does positive work {power}");
        });
    }
}

/// A swimming state with every fin moving: the test bed of the prepared-constants tests.
fn moving_fins(robot: &Robot) -> (Kinematics, BodyState) {
    let mut k = Kinematics::new(robot);
    let motions: Vec<JointMotion> = (0..robot.joints().len())
        .map(|i| JointMotion {
            angle_rad: 0.1 + 0.07 * i as f64,
            rate_rad_s: 0.9 - 0.3 * i as f64,
            stroke_time_s: 0.05 * (i + 1) as f64,
            ..JointMotion::default()
        })
        .collect();
    k.update(robot, &motions);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.31, -0.04, 0.02),
        angular_velocity_rad_s: Vec3::new(0.05, -0.03, 0.27),
        attitude: UnitQuaternion::from_euler_angles(0.1, -0.05, 0.7),
    };
    (k, body)
}

fn assert_close(a: &Wrench, b: &Wrench) {
    let scale = a.force.norm().max(a.torque.norm());
    assert!(scale > 1e-3, "a wrench worth comparing: {a:?}");
    assert!(
        (a.force - b.force).norm() <= 1e-12 * scale,
        "{a:?} vs {b:?}"
    );
    assert!(
        (a.torque - b.torque).norm() <= 1e-12 * scale,
        "{a:?} vs {b:?}"
    );
}

/// `prepare` folds the robot's constants into the model; the wrench is the one the
/// unprepared model computes element by element, to rounding, with every option that
/// uses the constants (drag scale, induced drag, lift laws, Wagner time).
#[test]
fn a_prepared_model_gives_the_unprepared_wrench() {
    use tursiops_hydro::quasi_steady::{LiftLaw, WagnerTime};
    let robot = Robot::dolphin().unwrap();
    let (k, body) = moving_fins(&robot);
    for (lift_law, wagner_time) in [
        (LiftLaw::ThinWing, WagnerTime::Semichords),
        (LiftLaw::FlatPlate, WagnerTime::Paper),
        (LiftLaw::PaperEq5, WagnerTime::Off),
    ] {
        let plain = QuasiSteady {
            lift_law,
            wagner_time,
            drag_scale: 1.3,
            induced_drag_efficiency: 0.8,
            ..QuasiSteady::default()
        };
        let prepared = plain.clone().prepared_for(&robot);
        assert_close(
            &eval(&plain, &robot, &k, &body),
            &eval(&prepared, &robot, &k, &body),
        );
    }
}

/// A model prepared for one robot and evaluated on another (a larger fin, a denser
/// fluid, a longer head) does not use the stale constants: it gives what the unprepared
/// model gives for that other robot.
#[test]
fn a_model_prepared_for_another_robot_recomputes_its_constants() {
    let dolphin = Robot::dolphin().unwrap();
    let prepared = QuasiSteady {
        induced_drag_efficiency: 1.0,
        ..QuasiSteady::default()
    }
    .prepared_for(&dolphin);
    let plain = QuasiSteady {
        induced_drag_efficiency: 1.0,
        ..QuasiSteady::default()
    };
    // The dolphin with one value of its hydro file changed: a robot of its own.
    let variant = |from: &str, to: &str| {
        assert!(DOLPHIN_HYDRO.contains(from), "{from}");
        Robot::from_strs(
            DOLPHIN_URDF,
            Path::new("robots/dolphin.urdf"),
            &DOLPHIN_HYDRO.replacen(from, to, 1),
            Path::new("robots/dolphin.hydro.toml"),
            "variant",
        )
        .unwrap()
    };
    let bigger_fin = variant("area_m2 = 0.020", "area_m2 = 0.040");
    let denser = variant("density_kg_m3 = 1000.0", "density_kg_m3 = 1025.0");
    let longer_head = variant("reynolds_length_m = 0.270", "reynolds_length_m = 0.405");
    let longer_body = variant("length_m = 1.011", "length_m = 1.213");
    // A clone is the same robot: the prepared constants serve it, bit for bit.
    let clone = dolphin.clone();
    assert_eq!(clone.id(), dolphin.id());
    let (k, body) = moving_fins(&clone);
    assert_eq!(
        eval(&prepared, &clone, &k, &body),
        eval(&prepared, &dolphin, &k, &body)
    );
    for other in [&bigger_fin, &denser, &longer_head, &longer_body] {
        let (k, body) = moving_fins(other);
        let want = eval(&plain, other, &k, &body);
        assert_close(&want, &eval(&prepared, other, &k, &body));
        // and the change matters: the dolphin's own wrench differs.
        assert_ne!(want, eval(&plain, &dolphin, &k, &body));
    }
}
