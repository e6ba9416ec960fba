//! The circle fit and the turning metrics on paths with known answers.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops_metrics::{MetricsOptions, Path2, fit_circle, turning_metrics};

/// Deterministic pseudo-random noise in [-1, 1].
fn noise(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn fit_recovers_an_exact_circle() {
    let (cx, cy, r) = (1.5, -0.7, 0.83);
    let th: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let x: Vec<f64> = th.iter().map(|t| cx + r * t.cos()).collect();
    let y: Vec<f64> = th.iter().map(|t| cy + r * t.sin()).collect();
    let c = fit_circle(&x, &y).unwrap();
    assert!(
        (c.radius - r).abs() < 1e-10 && (c.cx - cx).abs() < 1e-10 && (c.cy - cy).abs() < 1e-10,
        "{c:?}"
    );
}

/// A 90 degree arc with 1 mm uniform noise on a 0.8 m radius: radius within 1%.
#[test]
fn fit_recovers_a_noisy_quarter_arc() {
    let r = 0.8;
    let mut seed = 7;
    let n = 500;
    let th: Vec<f64> = (0..n)
        .map(|i| i as f64 / (n - 1) as f64 * std::f64::consts::FRAC_PI_2)
        .collect();
    let x: Vec<f64> = th
        .iter()
        .map(|t| r * t.cos() + 1e-3 * noise(&mut seed))
        .collect();
    let y: Vec<f64> = th
        .iter()
        .map(|t| r * t.sin() + 1e-3 * noise(&mut seed))
        .collect();
    let c = fit_circle(&x, &y).unwrap();
    assert!((c.radius - r).abs() / r < 0.01, "{c:?}");
}

#[test]
fn collinear_points_have_no_finite_circle() {
    let x = [0.0, 1.0, 2.0, 3.0];
    let y = [0.0, 1.0, 2.0, 3.0];
    assert!(!fit_circle(&x, &y).unwrap().radius.is_finite());
}

#[test]
fn a_path_that_keeps_accelerating_its_turn_is_not_settled() {
    // Yaw rate ramps linearly: never steady.
    let t: Vec<f64> = (0..3000).map(|i| i as f64 * 0.01).collect();
    let yaw: Vec<f64> = t.iter().map(|t| 0.01 * t * t).collect();
    let mut x = vec![0.0; t.len()];
    let mut y = vec![0.0; t.len()];
    for i in 1..t.len() {
        x[i] = x[i - 1] + 0.003 * yaw[i].cos();
        y[i] = y[i - 1] + 0.003 * yaw[i].sin();
    }
    let m = turning_metrics(
        &Path2 {
            t: &t,
            x: &x,
            y: &y,
            yaw: Some(&yaw),
        },
        &MetricsOptions::new(1.0, 1.0),
    )
    .unwrap();
    assert!(!m.settled);
}

#[test]
fn a_straight_path_has_infinite_radius() {
    let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
    let x: Vec<f64> = t.iter().map(|t| 0.3 * t).collect();
    let y = vec![0.0; t.len()];
    let m = turning_metrics(
        &Path2 {
            t: &t,
            x: &x,
            y: &y,
            yaw: None,
        },
        &MetricsOptions::new(1.0, 1.0),
    )
    .unwrap();
    assert!(m.settled && m.radius_m.is_infinite() && m.yaw_rate_rad_s == 0.0);
    assert!((m.speed_m_s - 0.3).abs() < 1e-9);
}

#[test]
fn heading_from_the_path_when_no_yaw_column() {
    let t: Vec<f64> = (0..6000).map(|i| i as f64 * 0.01).collect();
    let x: Vec<f64> = t.iter().map(|t| 0.8 * (0.3 * t).sin()).collect();
    let y: Vec<f64> = t.iter().map(|t| 0.8 - 0.8 * (0.3 * t).cos()).collect();
    let m = turning_metrics(
        &Path2 {
            t: &t,
            x: &x,
            y: &y,
            yaw: None,
        },
        &MetricsOptions::new(1.0, 1.011),
    )
    .unwrap();
    assert!(
        (m.yaw_rate_rad_s - 0.3).abs() < 1e-6 && (m.radius_m - 0.8).abs() < 1e-6,
        "{m:?}"
    );
    assert!((m.radius_bl - 0.8 / 1.011).abs() < 1e-6);
}

#[test]
fn bad_input_is_an_error() {
    let t = [0.0, 1.0, 1.0, 2.0];
    let x = [0.0; 4];
    assert!(
        turning_metrics(
            &Path2 {
                t: &t,
                x: &x,
                y: &x,
                yaw: None
            },
            &MetricsOptions::new(0.5, 1.0)
        )
        .is_err()
    );
    let t = [0.0, 1.0];
    assert!(
        turning_metrics(
            &Path2 {
                t: &t,
                x: &x[..2],
                y: &x[..2],
                yaw: None
            },
            &MetricsOptions::new(0.5, 1.0)
        )
        .is_err()
    );
}

/// A robot facing +x that drifts tail first at 0.2 m/s: the speed is 0.2, the surge -0.2.
/// Facing the way it goes, both are 0.2; on a circle, the surge is the tangential speed.
#[test]
fn surge_is_signed_and_speed_is_not() {
    let t: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.01).collect();
    let opts = MetricsOptions::new(1.0, 1.0);
    let metrics = |x: &[f64], y: &[f64], yaw: &[f64]| {
        turning_metrics(
            &Path2 {
                t: &t,
                x,
                y,
                yaw: Some(yaw),
            },
            &opts,
        )
        .unwrap()
    };
    let back: Vec<f64> = t.iter().map(|t| -0.2 * t).collect();
    let zeros = vec![0.0; t.len()];
    let m = metrics(&back, &zeros, &zeros);
    assert!((m.speed_m_s - 0.2).abs() < 1e-9, "{}", m.speed_m_s);
    assert!((m.surge_m_s + 0.2).abs() < 1e-9, "{}", m.surge_m_s);
    let facing = vec![std::f64::consts::PI; t.len()];
    let m = metrics(&back, &zeros, &facing);
    assert!((m.surge_m_s - 0.2).abs() < 1e-9, "{}", m.surge_m_s);
    // A circle of radius 0.5 m at 0.4 rad/s, heading along the path.
    let (x, y): (Vec<f64>, Vec<f64>) = t
        .iter()
        .map(|t| (0.5 * (0.4 * t).sin(), 0.5 - 0.5 * (0.4 * t).cos()))
        .unzip();
    let yaw: Vec<f64> = t.iter().map(|t| 0.4 * t).collect();
    let m = metrics(&x, &y, &yaw);
    assert!((m.surge_m_s - 0.2).abs() < 1e-4, "{}", m.surge_m_s);
}
