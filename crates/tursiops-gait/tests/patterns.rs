//! Gait kinematics: limits, ramp, mirror symmetry.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops_gait::{Direction, GaitError, GaitParams, Pattern, PatternGait, common_period_s};
use tursiops_robot::{JointMotion, JointTrajectory, Robot};

fn sample(g: &PatternGait, r: &Robot, t: f64) -> Vec<JointMotion> {
    let mut m = vec![JointMotion::default(); r.joints().len()];
    g.sample(t, &mut m);
    m
}

#[test]
fn head_offset_past_the_joint_limit_is_an_error_naming_the_limit() {
    let r = Robot::dolphin().unwrap();
    let p = GaitParams {
        pattern: Pattern::HeadOffset,
        head_offset_rad: 60f64.to_radians(),
        ..GaitParams::default()
    };
    let err = PatternGait::new(&r, p).unwrap_err();
    assert!(matches!(err, GaitError::BeyondLimit { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("head_yaw") && msg.contains("60.000") && msg.contains("[-40.000, 40.000]"),
        "{msg}"
    );
}

#[test]
fn motion_starts_smoothly_from_rest() {
    let r = Robot::dolphin().unwrap();
    let g = PatternGait::new(
        &r,
        GaitParams {
            pattern: Pattern::HeadAndFins,
            head_offset_rad: 0.5,
            ..GaitParams::default()
        },
    )
    .unwrap();
    for m in sample(&g, &r, 0.0) {
        assert_eq!((m.angle_rad, m.rate_rad_s), (0.0, 0.0));
    }
    // Rates are continuous: small steps give small changes.
    let a = sample(&g, &r, 0.01);
    for m in a {
        assert!(
            m.angle_rad.abs() < 1e-4 && m.rate_rad_s.abs() < 0.05,
            "{m:?}"
        );
    }
}

#[test]
fn rate_is_the_derivative_of_angle() {
    let r = Robot::dolphin().unwrap();
    for pattern in [Pattern::Flapping, Pattern::Swinging, Pattern::HeadAndFins] {
        let g = PatternGait::new(
            &r,
            GaitParams {
                pattern,
                head_offset_rad: 0.3,
                outer_amplitude_ratio: 0.5,
                ..GaitParams::default()
            },
        )
        .unwrap();
        for t in [0.5, 1.3, 2.7, 10.1] {
            let h = 1e-6;
            let (a, p, m) = (
                sample(&g, &r, t),
                sample(&g, &r, t + h),
                sample(&g, &r, t - h),
            );
            for j in 0..a.len() {
                let fd = (p[j].angle_rad - m[j].angle_rad) / (2.0 * h);
                assert!(
                    (fd - a[j].rate_rad_s).abs() < 1e-6,
                    "{pattern} joint {j} t {t}"
                );
            }
        }
    }
}

#[test]
fn right_turn_gait_mirrors_left() {
    let r = Robot::dolphin().unwrap();
    let id = |s: &str| r.joint_id(s).unwrap().0;
    let base = GaitParams {
        pattern: Pattern::HeadAndFins,
        head_offset_rad: 0.4,
        outer_amplitude_ratio: 0.3,
        ..GaitParams::default()
    };
    let l = PatternGait::new(&r, base).unwrap();
    let rr = PatternGait::new(
        &r,
        GaitParams {
            direction: Direction::Right,
            ..base
        },
    )
    .unwrap();
    let (a, b) = (sample(&l, &r, 3.3), sample(&rr, &r, 3.3));
    assert_eq!(a[id("head_yaw")].angle_rad, -b[id("head_yaw")].angle_rad);
    assert_eq!(a[id("pectoral_left_flap")], b[id("pectoral_right_flap")]);
    assert_eq!(a[id("pectoral_right_flap")], b[id("pectoral_left_flap")]);
    assert_eq!(a[id("caudal")], b[id("caudal")]);
}

#[test]
fn common_period_of_the_caudal_and_pectoral_beats() {
    assert!((common_period_s(&[1.0, 1.5]) - 2.0).abs() < 1e-12);
    assert!((common_period_s(&[1.0, 0.5]) - 2.0).abs() < 1e-12);
    assert!((common_period_s(&[1.0, 2.0]) - 1.0).abs() < 1e-12);
}

#[test]
fn nan_and_negative_parameters_are_rejected() {
    let r = Robot::dolphin().unwrap();
    for p in [
        GaitParams {
            caudal_frequency_hz: f64::NAN,
            ..GaitParams::default()
        },
        GaitParams {
            caudal_amplitude_rad: -0.1,
            ..GaitParams::default()
        },
        GaitParams {
            pattern: Pattern::Flapping,
            pectoral_frequency_hz: 0.0,
            ..GaitParams::default()
        },
    ] {
        assert!(PatternGait::new(&r, p).is_err());
    }
}

/// What a gait says it holds still is what it samples: for every pattern and both
/// directions, a joint with a constant angle has that angle and zero rate at every time,
/// and every joint that does move is reported as not constant.
#[test]
fn constant_angles_agree_with_the_sampled_motion() {
    let r = Robot::dolphin().unwrap();
    for pattern in [
        Pattern::Straight,
        Pattern::Flapping,
        Pattern::Swinging,
        Pattern::HeadOffset,
        Pattern::HeadAndFins,
    ] {
        for (direction, ratio) in [(Direction::Left, 0.0), (Direction::Right, 0.4)] {
            let g = PatternGait::new(
                &r,
                GaitParams {
                    pattern,
                    direction,
                    outer_amplitude_ratio: ratio,
                    head_offset_rad: 0.4,
                    ..GaitParams::default()
                },
            )
            .unwrap();
            let mut held = 0;
            for (j, joint) in r.joints().iter().enumerate() {
                let id = r.joint_id(&joint.name).unwrap();
                let constant = g.constant_angle(id);
                let mut moved = false;
                for k in 0..400 {
                    let m = sample(&g, &r, k as f64 * 0.0173);
                    if let Some(a) = constant {
                        assert_eq!(m[j].angle_rad, a, "{pattern:?} {}", joint.name);
                        assert_eq!(m[j].rate_rad_s, 0.0, "{pattern:?} {}", joint.name);
                    }
                    moved |= m[j].angle_rad != 0.0 || m[j].rate_rad_s != 0.0;
                }
                assert_eq!(constant.is_none(), moved, "{pattern:?} {}", joint.name);
                held += usize::from(constant.is_some());
                // `held_from`: constant from t = 0 when constant at all, and otherwise
                // still at its angle from its time on (a ramped offset), if it says so.
                let from = g.held_from(id);
                if let Some(a) = constant {
                    assert_eq!(from, Some((0.0, a)), "{pattern:?} {}", joint.name);
                }
                if let Some((t0, a)) = from {
                    for k in 0..200 {
                        let m = sample(&g, &r, t0 + k as f64 * 0.0173);
                        assert_eq!(m[j].angle_rad, a, "{pattern:?} {}", joint.name);
                        assert_eq!(m[j].rate_rad_s, 0.0, "{pattern:?} {}", joint.name);
                    }
                }
                // The head is ramped to its offset and then held.
                if joint.name == "head_yaw" && pattern == Pattern::HeadOffset {
                    assert_eq!(from.map(|f| f.0), Some(GaitParams::default().ramp_s));
                }
            }
            // The head pitch joint is never driven; a straight run holds all but the tail.
            assert!(held >= 1, "{pattern:?}");
            if pattern == Pattern::Straight {
                assert_eq!(held, r.joints().len() - 1);
            }
        }
    }
}

/// The pectoral posture of the paper's eq. 22 (swing 90 deg): in Pattern I both fins stand
/// upright, their normals along the body's x axis (eq. 22 at zero angles), while in
/// Pattern III they stay level whatever the posture; Pattern II oscillates about it.
#[test]
fn upright_posture_turns_the_fin_normals_forward_in_the_fin_patterns_only() {
    use tursiops_robot::Kinematics;
    let r = Robot::dolphin().unwrap();
    let posture = std::f64::consts::FRAC_PI_2;
    let normals = |pattern: Pattern, t: f64| {
        let g = PatternGait::new(
            &r,
            GaitParams {
                pattern,
                pectoral_posture_rad: posture,
                head_offset_rad: 0.3,
                ..GaitParams::default()
            },
        )
        .unwrap();
        let m = sample(&g, &r, t);
        let mut k = Kinematics::new(&r);
        k.update(&r, &m);
        let swing = |name: &str| m[r.joint_id(name).unwrap().0].angle_rad;
        let fins: Vec<_> = r
            .surfaces()
            .iter()
            .zip(&k.surfaces)
            .filter(|(s, _)| s.role == tursiops_robot::SurfaceRole::Pectoral)
            .map(|(_, e)| e.normal)
            .collect();
        (
            swing("pectoral_left_swing"),
            swing("pectoral_right_swing"),
            fins,
        )
    };
    // After the ramp, at a flap angle of zero (t = 10 s: whole cycles of 1 Hz).
    let (l, rt, fins) = normals(Pattern::Flapping, 10.0);
    assert!((l - posture).abs() < 1e-12 && (rt - posture).abs() < 1e-12);
    for n in &fins {
        assert!(n.x.abs() > 1.0 - 1e-9, "fin normal {n}");
    }
    let (l, rt, fins) = normals(Pattern::HeadOffset, 10.0);
    assert_eq!((l, rt), (0.0, 0.0));
    for n in &fins {
        assert!(n.z.abs() > 1.0 - 1e-9, "fin normal {n}");
    }
    // Pattern II: the inner (left) fin swings about the posture, a quarter period in.
    let (l, _, _) = normals(Pattern::Swinging, 10.25);
    let a = GaitParams::default().swing_amplitude_rad;
    assert!((l - (posture + a)).abs() < 1e-9, "{l}");
}

/// The outer fin's own posture: with `outer_posture_rad` set, the passive outer fin of
/// Patterns I and II holds it (after the ramp) while the inner fin keeps
/// `pectoral_posture_rad`; unset, both hold the same posture; mirrored for a right turn.
#[test]
fn the_passive_outer_fin_holds_its_own_posture() {
    let r = Robot::dolphin().unwrap();
    let id = |s: &str| r.joint_id(s).unwrap().0;
    for pattern in [Pattern::Flapping, Pattern::Swinging] {
        for (direction, inner, outer) in [
            (
                Direction::Left,
                "pectoral_left_swing",
                "pectoral_right_swing",
            ),
            (
                Direction::Right,
                "pectoral_right_swing",
                "pectoral_left_swing",
            ),
        ] {
            let base = GaitParams {
                pattern,
                direction,
                outer_amplitude_ratio: 0.0,
                ..GaitParams::default()
            };
            let level = GaitParams {
                outer_posture_rad: Some(0.0),
                ..base
            };
            let t = 10.25; // past the 2 s ramp, mid-stroke
            let a = sample(&PatternGait::new(&r, base).unwrap(), &r, t);
            let b = sample(&PatternGait::new(&r, level).unwrap(), &r, t);
            assert_eq!(a[id(outer)].angle_rad, base.pectoral_posture_rad);
            assert_eq!(b[id(outer)].angle_rad, 0.0, "{pattern:?} {direction:?}");
            assert_eq!(b[id(outer)].rate_rad_s, 0.0);
            assert_eq!(a[id(inner)], b[id(inner)], "the inner fin is unchanged");
        }
    }
}
