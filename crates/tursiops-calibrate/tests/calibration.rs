//! Calibration: known parameters are recovered from data a simulation with
//! those parameters produced, and a parameter the data cannot see is reported as such.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use tursiops::Robot;
use tursiops::gait::Pattern;
use tursiops::hydro::ModelSpec;
use tursiops_calibrate::{Bounds, Method, Parameter, Setup, calibrate, findings};
use tursiops_calibrate::{Point, Reference};

fn setup() -> Setup {
    let spec = ModelSpec::load(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/paper-quasi-steady.toml"),
    )
    .unwrap();
    let mut s = Setup::new(Robot::dolphin().unwrap(), &spec);
    s.duration_s = 50.0;
    s.window_s = Some(20.0);
    s.rtol = 1e-8;
    s
}

fn synthetic(truth: &Setup) -> Reference {
    let point = [10.0, 20.0, 30.0, 40.0]
        .iter()
        .map(|&h| {
            let m = truth.metrics(Pattern::HeadOffset, 1.0, h).unwrap();
            Point {
                pattern: "III".into(),
                pectoral_frequency_hz: 1.0,
                head_offset_deg: h,
                radius_m: Some(m.radius_m),
                yaw_rate_rad_s: Some(m.yaw_rate_rad_s),
            }
        })
        .collect();
    Reference {
        point,
        ..Reference::default()
    }
}

#[test]
fn calibrate_recovers_known_parameters() {
    recovers_known_parameters(Method::LevenbergMarquardt, 2.0, 30);
}

/// The derivative-free minimiser, on the L^4 norm, recovers them too.
#[test]
fn nelder_mead_recovers_known_parameters() {
    recovers_known_parameters(Method::NelderMead, 4.0, 120);
}

fn recovers_known_parameters(method: Method, norm: f64, iterations: usize) {
    let names = [
        Parameter::MomentDampingYaw,
        Parameter::HeadCrossFlowCoefficient,
    ];
    let mut truth = setup();
    let want: Vec<f64> = names.iter().map(|n| truth.get(*n).unwrap()).collect();
    let want: Vec<f64> = want
        .iter()
        .map(|v| if *v > 1e-6 { *v } else { 0.4 })
        .collect();
    for (n, v) in names.iter().zip(&want) {
        truth.set(*n, *v).unwrap();
    }
    let data = synthetic(&truth);
    let mut start = truth.clone();
    start.method = method;
    start.norm_exponent = norm;
    for (n, v) in names.iter().zip(&want) {
        start.set(*n, v * 1.3).unwrap();
    }
    let cal = calibrate(&mut start, &data, &names, iterations, &mut |_, _, _| {}).unwrap();
    for (k, n) in names.iter().enumerate() {
        let rel = (cal.values[k] - want[k]).abs() / want[k];
        assert!(
            rel < 0.01,
            "{n}: fitted {} vs true {} ({rel:.4})",
            cal.values[k],
            want[k]
        );
    }
    assert!(cal.rms < 1e-3, "rms {}", cal.rms);
    assert!(cal.unidentifiable.is_empty(), "{:?}", cal.unidentifiable);
}

/// Data made with a value outside the physical range: the search bounds find it (a
/// finding, outside the range); held to the physical range, the fit ends on the range's
/// edge, and says so.
#[test]
fn a_fit_held_to_the_physical_range_ends_on_its_edge() {
    let p = Parameter::HeadCrossFlowCoefficient;
    let [_, hi] = p.physical_range();
    let truth_value = 1.8;
    assert!(truth_value > hi && truth_value < p.bounds()[1]);
    let mut truth = setup();
    truth.set(p, truth_value).unwrap();
    let data = synthetic(&truth);
    for (bounds, want) in [(Bounds::Search, truth_value), (Bounds::Physical, hi)] {
        let mut start = truth.clone();
        start.set(p, 1.0).unwrap();
        start.bounds = bounds;
        let cal = calibrate(&mut start, &data, &[p], 20, &mut |_, _, _| {}).unwrap();
        assert!(
            (cal.values[0] - want).abs() < 1e-3 * want,
            "{bounds:?}: fitted {} against {want}",
            cal.values[0]
        );
        let said = findings(p, cal.values[0], cal.std_errors[0]);
        let edge = said
            .iter()
            .any(|f| f.contains("on the edge of its physical range"));
        let outside = said
            .iter()
            .any(|f| f.contains("outside its physical range"));
        assert_eq!(
            (edge, outside),
            (bounds == Bounds::Physical, bounds == Bounds::Search),
            "{said:?}"
        );
    }
}

#[test]
fn a_parameter_the_data_cannot_see_is_reported() {
    // Pattern III holds the fins still, so their phase cannot matter.
    let truth = setup();
    let data = synthetic(&truth);
    let mut start = truth.clone();
    let names = [
        Parameter::PectoralPhase,
        Parameter::HeadCrossFlowCoefficient,
    ];
    let cal = calibrate(&mut start, &data, &names, 3, &mut |_, _, _| {}).unwrap();
    assert!(
        cal.unidentifiable
            .iter()
            .any(|u| u.contains("pectoral_phase_deg")),
        "{:?}",
        cal.unidentifiable
    );
    assert!(cal.std_errors[0].is_nan());
}

#[test]
fn trend_violations_are_zero_when_the_trend_holds_and_measure_a_reversal() {
    use tursiops::metrics::TurningMetrics;
    use tursiops_calibrate::SeriesCheck;
    let m = |yaw: f64, radius: f64| TurningMetrics {
        yaw_rate_rad_s: yaw,
        radius_m: radius,
        radius_bl: radius,
        speed_m_s: yaw * radius,
        surge_m_s: yaw * radius,
        settled: true,
        transient_s: 0.0,
        cycles: 10,
        fit_rms_m: 0.0,
        centre_m: [0.0, 0.0],
        time_to_90_deg_s: None,
        tactical_diameter_m: None,
    };
    let check = |cases: Vec<(f64, TurningMetrics)>| SeriesCheck {
        name: "II".into(),
        pattern: "II".into(),
        sweep: "pectoral_frequency_hz".into(),
        cases,
        yaw_reported: (0.1, 0.2),
        yaw_simulated: (0.1, 0.2),
        radius_reported: (0.5, 1.0),
        radius_simulated: (0.5, 1.0),
        trend_holds: true,
    };
    let good = check(vec![
        (0.5, m(0.10, 1.0)),
        (1.0, m(0.15, 0.8)),
        (2.0, m(0.2, 0.5)),
    ]);
    assert!(good.trend_violations().iter().all(|v| *v == 0.0));
    // Yaw falls by 0.02 (10% of the reported maximum 0.2) and radius rises by 0.1.
    let bad = check(vec![
        (0.5, m(0.15, 0.8)),
        (1.0, m(0.13, 0.9)),
        (2.0, m(0.2, 0.5)),
    ]);
    let v = bad.trend_violations();
    assert_eq!(v.len(), 4);
    assert!(
        (v[0] - 0.1).abs() < 1e-12 && (v[1] - 0.1).abs() < 1e-12,
        "{v:?}"
    );
    assert!(v[2] == 0.0 && v[3] == 0.0, "{v:?}");
}

/// The library's `GaitParams::default()` is the embedded default model's calibrated
/// `[gait_defaults]`, so that a program using the library gets the gait the model was
/// fitted with, as the calibration's setup does.
#[test]
fn gait_defaults_of_the_library_match_the_default_model() {
    let setup = Setup::new(Robot::dolphin().unwrap(), &ModelSpec::paper().unwrap());
    let gait = setup.gait(Pattern::Straight, 1.0, 0.0).unwrap();
    assert_eq!(gait, tursiops::GaitParams::default());
    for p in [
        Parameter::CaudalAmplitude,
        Parameter::FlapAmplitude,
        Parameter::SwingAmplitude,
    ] {
        let from_file = setup.get(p).unwrap();
        let from_library = p.gait_value(&tursiops::GaitParams::default()).unwrap();
        assert!((from_file - from_library).abs() < 1e-12, "{p}");
    }
}

/// The straight-line kick measures the turn a model holds on its own (docs/MODEL.md,
/// "Hull manoeuvring forces and directional stability"): the default model holds one near
/// 0.07 rad/s; strong yaw moment damping (K_D = 50 N m s^2) shrinks it to a fifth at
/// most but does not remove it (quadratic damping against the Munk moment's linear
/// instability).
#[test]
fn straight_line_kick_measures_the_self_sustained_turn() {
    let mut s = setup();
    s.duration_s = 300.0;
    s.window_s = None;
    let default = s.straight_line_kick(0.05).unwrap();
    // Heavy yaw damping (the parameter's upper bound, a thousand times the default's)
    // shrinks the self-sustained turn: quadratic damping against a linear instability
    // cannot remove it.
    s.set(Parameter::MomentDampingYaw, 50.0).unwrap();
    let damped = s.straight_line_kick(0.05).unwrap();
    assert!(
        default.yaw_rate_rad_s > 0.05,
        "default: {}",
        default.yaw_rate_rad_s
    );
    assert!(
        damped.yaw_rate_rad_s > 0.0 && damped.yaw_rate_rad_s < 0.2 * default.yaw_rate_rad_s,
        "damped: {} against {}",
        damped.yaw_rate_rad_s,
        default.yaw_rate_rad_s
    );
}

/// The default model, run exactly as `validate` runs it (300 s cases, steady-state
/// detector), keeps every trend the paper states: yaw rate rises and radius falls along
/// every series of Patterns I-III, and Pattern I turns faster and tighter than Pattern II
/// at every frequency. (How close it comes to the paper's numbers is in
/// docs/CALIBRATION.md: with published force coefficients it turns more slowly.)
#[test]
fn the_default_model_keeps_the_papers_trends() {
    let setup = Setup::new(Robot::dolphin().unwrap(), &ModelSpec::paper().unwrap());
    let checks = tursiops_calibrate::validate(&setup, &Reference::paper().unwrap()).unwrap();
    assert_eq!(checks.len(), 3);
    for c in &checks {
        assert!(c.trend_holds, "series {}: trend broken", c.name);
    }
    let (one, two) = (&checks[0], &checks[1]);
    assert_eq!((one.pattern.as_str(), two.pattern.as_str()), ("I", "II"));
    for ((f1, m1), (f2, m2)) in one.cases.iter().zip(&two.cases) {
        assert_eq!(f1, f2);
        assert!(
            m1.yaw_rate_rad_s > m2.yaw_rate_rad_s && m1.radius_m < m2.radius_m,
            "at {f1} Hz: I {m1:?} against II {m2:?}"
        );
    }
}

/// No knife-edges: over fin postures of 86-94 deg (Patterns I, II and IV) and head offsets
/// of 18-22 deg (Pattern III), in 1-degree steps, neighbouring yaw rates of the default
/// model differ by less than 10% of their mean and never change sign.
#[test]
fn the_default_models_turns_are_continuous_in_posture_and_head_offset() {
    let mut setup = Setup::new(Robot::dolphin().unwrap(), &ModelSpec::paper().unwrap());
    setup.duration_s = 200.0;
    setup.window_s = Some(80.0);
    for c in tursiops_calibrate::checks::continuity(&setup).unwrap() {
        assert!(
            c.holds,
            "{} over {} {:?}: {:?} (worst step {:.3})",
            c.name, c.setting, c.values, c.yaw_rates, c.worst_relative_step
        );
    }
}

/// `check_points` scores measured points: each relative error is `(simulated - measured)
/// / |measured|` of the model's own turn at the point's settings, a missing number gives
/// no error, and the turn is the one `Setup::metrics` gives.
#[test]
fn measured_points_are_scored_against_the_models_turn() {
    let s = setup();
    let data = Reference::from_toml(
        "[[point]]\npattern = \"III\"\nhead_offset_deg = 20.0\nyaw_rate_rad_s = 0.3260\nradius_m = 0.8436\n\
         [[point]]\npattern = \"I\"\npectoral_frequency_hz = 0.5\nyaw_rate_rad_s = 0.1974\n",
        std::path::Path::new("tank.toml"),
    )
    .unwrap();
    let checks = tursiops_calibrate::check_points(&s, &data).unwrap();
    assert_eq!(checks.len(), 2);
    let iii = s
        .metrics(tursiops::gait::Pattern::HeadOffset, 1.0, 20.0)
        .unwrap();
    assert_eq!(checks[0].simulated, iii);
    let e = checks[0].yaw_rate_relative_error.unwrap();
    assert!((e - (iii.yaw_rate_rad_s - 0.3260) / 0.3260).abs() < 1e-15);
    let e = checks[0].radius_relative_error.unwrap();
    assert!((e - (iii.radius_m - 0.8436) / 0.8436).abs() < 1e-15);
    assert!(checks[1].radius_relative_error.is_none());
    assert_eq!(checks[1].relative_errors().len(), 1);
    assert!(iii.yaw_rate_rad_s > 0.0, "a left head turns left");
}
