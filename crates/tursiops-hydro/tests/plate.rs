//! The all-incidence plate law of the quasi-steady model (`lift_law = "plate"`): a normal
//! force `C_N = a sin(alpha) cos(alpha) + C_N90 sin^2(alpha)` and leading-edge suction,
//! on the fluke held at rest while the body moves through the water at a chosen incidence.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::sync::OnceLock;

use tursiops_hydro::quasi_steady::LiftLaw;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, QuasiSteady};
use tursiops_robot::{Kinematics, Robot, Vec3};

const RHO: f64 = 1000.0;
const AREA: f64 = 0.083; // the fluke, Table 2
const AR: f64 = 3.7;

fn slope() -> f64 {
    std::f64::consts::TAU * AR / (AR + 2.0)
}

/// The fluke's plate force (the `caudal_lift` component) when the fluke moves through
/// the water at `speed` with its chordwise velocity at `alpha` below the chord line (the
/// fluke's normal is +z, its leading edge +x): `v = speed (cos alpha, 0, -sin alpha)`.
fn plate_force(model: &QuasiSteady, alpha: f64, speed: f64) -> Vec3 {
    static ROBOT: OnceLock<(Robot, Kinematics)> = OnceLock::new();
    let (r, k) = ROBOT.get_or_init(|| {
        let r = Robot::dolphin().unwrap();
        let k = Kinematics::new(&r);
        (r, k)
    });
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(alpha.cos(), 0.0, -alpha.sin()) * speed,
        ..BodyState::default()
    };
    let mut got = Vec3::zeros();
    model.for_each_component(&ForceInput::new(r, k, &body, 0.0), &mut |name, w| {
        if name == "caudal_lift" {
            got = w.force;
        }
    });
    got
}

fn plate() -> QuasiSteady {
    QuasiSteady {
        lift_law: LiftLaw::Plate,
        ..QuasiSteady::default()
    }
}

#[test]
fn plate_lift_vanishes_at_ninety_degrees_where_the_broadside_normal_force_remains() {
    let model = plate();
    let q = 0.5 * RHO * AREA * 0.4 * 0.4;
    let f = plate_force(&model, std::f64::consts::FRAC_PI_2, 0.4);
    // Moving straight down: the force is along +z (against the motion), of C_N90 q S;
    // nothing along the chord (no lift, no suction).
    assert!(f.x.abs() < 1e-12 * q && f.y.abs() < 1e-12 * q, "{f:?}");
    let want = model.normal_force_coefficient * q;
    assert!((f.z - want).abs() < 1e-9 * want, "{} vs {want}", f.z);
}

#[test]
fn plate_with_full_suction_is_the_thin_wing_at_small_angles() {
    let model = QuasiSteady {
        leading_edge_suction: 1.0,
        ..plate()
    };
    let speed = 0.5;
    let q = 0.5 * RHO * AREA * speed * speed;
    for deg in [1.0_f64, 2.0, 4.0] {
        let alpha = deg.to_radians();
        let f = plate_force(&model, alpha, speed);
        let v_hat = Vec3::new(alpha.cos(), 0.0, -alpha.sin());
        let lift = (f - v_hat * f.dot(&v_hat)).norm();
        let drag = -f.dot(&v_hat);
        let thin = slope() * alpha.sin() * q;
        // C_N90 sin^2(alpha) and the suction's cos^2 loss differ from the thin wing at
        // order alpha: within 3 alpha of it.
        assert!(
            (lift - thin).abs() < 3.0 * alpha * thin,
            "{deg} deg: lift {lift} vs {thin}"
        );
        assert!(drag.abs() < 3.0 * alpha * thin, "{deg} deg: drag {drag}");
    }
}

#[test]
fn plate_without_suction_pushes_along_its_normal_only() {
    let model = QuasiSteady {
        leading_edge_suction: 0.0,
        ..plate()
    };
    for deg in [5.0_f64, 30.0, 60.0, 120.0] {
        let f = plate_force(&model, deg.to_radians(), 0.3);
        assert!(
            f.x.abs() < 1e-12 && f.y.abs() < 1e-12 && f.z > 0.0,
            "{deg}: {f:?}"
        );
    }
}

#[test]
fn suction_acts_only_while_the_leading_edge_meets_the_flow() {
    let model = plate();
    let alpha = 10f64.to_radians();
    // Leading edge first: suction pulls the fluke forward, towards its leading edge.
    let forward = plate_force(&model, alpha, 0.3);
    assert!(forward.x > 0.0, "{forward:?}");
    // Trailing edge first (moving backwards and down): the normal force alone.
    let backward = plate_force(&model, std::f64::consts::PI - alpha, 0.3);
    assert!(backward.x.abs() < 1e-12, "{backward:?}");
    assert!((backward.z - forward.z).abs() < 1e-12 * forward.z.abs());
}

/// No knife-edge: over every incidence the force changes by a bounded amount per degree
/// (the thin-wing law without stall jumps by its whole lift at 90 degrees).
#[test]
fn plate_force_is_continuous_in_the_angle_of_attack() {
    let model = plate();
    let speed = 0.3;
    let q = 0.5 * RHO * AREA * speed * speed;
    let step = 0.05_f64.to_radians();
    let mut prev = plate_force(&model, -std::f64::consts::PI, speed);
    let mut worst = 0.0_f64;
    let mut a = -std::f64::consts::PI;
    while a < std::f64::consts::PI {
        a += step;
        let f = plate_force(&model, a, speed);
        worst = worst.max((f - prev).norm() / (q * step));
        prev = f;
    }
    // |dC/dalpha| of a sin cos + C_N90 sin^2 plus the suction is below 2 a + 2 C_N90.
    let bound = 2.0 * slope() + 2.0 * model.normal_force_coefficient;
    assert!(
        worst < bound,
        "largest slope {worst} per radian, bound {bound}"
    );
    // The thin-wing law, for contrast, jumps at 90 degrees.
    let thin = QuasiSteady {
        lift_law: LiftLaw::ThinWing,
        ..QuasiSteady::default()
    };
    let up = std::f64::consts::FRAC_PI_2;
    let jump = (plate_force(&thin, up - 1e-6, speed) - plate_force(&thin, up + 1e-6, speed)).norm();
    assert!(jump > q, "thin-wing jump {jump}");
}

#[test]
fn plate_force_is_zero_at_zero_velocity_and_finite_near_it() {
    let model = plate();
    assert_eq!(plate_force(&model, 0.3, 0.0), Vec3::zeros());
    for speed in [1e-300, 1e-150, 1e-12, 1e3] {
        for deg in [0.0_f64, 45.0, 90.0, 179.0] {
            let f = plate_force(&model, deg.to_radians(), speed);
            assert!(f.iter().all(|x| x.is_finite()), "{speed} {deg}: {f:?}");
        }
    }
}

/// The fluke's `caudal_lift` with the body moving forward at `speed` and pitching at
/// `rate` about y, the fluke's span axis: the fluke turns about its span while it moves.
fn pitching_fluke_force(model: &QuasiSteady, speed: f64, rate: f64) -> Vec3 {
    let r = Robot::dolphin().unwrap();
    let k = Kinematics::new(&r);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(speed, 0.0, 0.0),
        angular_velocity_rad_s: Vec3::new(0.0, rate, 0.0),
        ..BodyState::default()
    };
    let mut got = Vec3::zeros();
    model.for_each_component(&ForceInput::new(&r, &k, &body, 0.0), &mut |name, w| {
        if name == "caudal_lift" {
            got = w.force;
        }
    });
    got
}

/// Rotational circulation (Sane and Dickinson 2002) through Pistolesi's three-quarter-chord
/// point: a plate turning at `omega` about its span while it moves at `U` gains
/// `C_rot rho U omega c^2 s` of normal force, `C_rot = pi (3/4 - x0) AR/(AR+2)` with
/// `x0 = 1/2` for the centroid about which the increment is taken; nothing when it does
/// not turn.
#[test]
fn rotational_circulation_adds_sane_and_dickinsons_force_and_nothing_without_rotation() {
    let on = QuasiSteady {
        rotational_circulation: true,
        ..plate()
    };
    let off = plate();
    for speed in [0.2, 0.4] {
        assert_eq!(
            pitching_fluke_force(&on, speed, 0.0),
            pitching_fluke_force(&off, speed, 0.0)
        );
    }
    let (speed, rate) = (0.4, 0.5);
    let chord = 0.15; // robots/dolphin.hydro.toml
    let span = AREA / chord;
    let delta = pitching_fluke_force(&on, speed, rate) - pitching_fluke_force(&off, speed, rate);
    let c_rot = std::f64::consts::PI * (0.75 - 0.5) * AR / (AR + 2.0);
    let want = c_rot * RHO * speed * rate * chord * chord * span;
    // Pitching about +y lifts what lies aft: the three-quarter-chord point, a quarter
    // chord behind the centroid, rises faster than it, and the circulation pushes the
    // plate down.
    assert!(delta.x.abs() < 1e-12 && delta.y.abs() < 1e-12, "{delta:?}");
    assert!(
        (delta.z + want).abs() < 1e-9 * want,
        "{} vs -{want}",
        delta.z
    );
    // Linear in the rate and in the speed, reversing with the rate.
    let back = pitching_fluke_force(&on, speed, -rate) - pitching_fluke_force(&off, speed, -rate);
    assert!((back.z - want).abs() < 1e-9 * want, "{} vs {want}", back.z);
}
