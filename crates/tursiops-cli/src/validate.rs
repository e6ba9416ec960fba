//! `tursiops validate`.

use std::path::Path;
use std::process::ExitCode;

use anyhow::bail;
use serde_json::json;
use tursiops_calibrate::{Reference, Setup, check_points, validate as check};

use crate::args::ValidateArgs;
use crate::output::finite;

pub fn load_reference(path: Option<&Path>) -> anyhow::Result<Reference> {
    Ok(match path {
        Some(p) => Reference::load(p)?,
        None => Reference::paper()?,
    })
}

pub fn validate(a: ValidateArgs) -> anyhow::Result<ExitCode> {
    let reference = load_reference(a.reference.as_deref())?;
    if reference.series.is_empty() {
        bail!(
            "{}: no [[series]] to validate against",
            a.reference
                .as_ref()
                .map_or("reference".into(), |p| p.display().to_string())
        );
    }
    if let Some(x) = a.max_rel_error
        && !(x.is_finite() && x > 0.0)
    {
        bail!("--max-rel-error {x}: must be a finite positive number");
    }
    let data = match &a.data {
        Some(p) => {
            let d = Reference::load(p)?;
            if d.point.is_empty() {
                bail!(
                    "{}: no [[point]] to score (--data takes measured points)",
                    p.display()
                );
            }
            Some(d)
        }
        None => None,
    };
    let (robot, spec) = a.setup.load()?;
    let mut setup = Setup::new(robot, &spec);
    // Each case stops once its metrics have settled, unless --full-duration.
    setup.full_duration = a.full_duration;
    let checks = check(&setup, &reference)?;
    let (rms, worst, n) = summary(checks.iter().flat_map(|c| c.relative_errors()));
    let points = match &data {
        Some(d) => check_points(&setup, d)?,
        None => Vec::new(),
    };
    let (point_rms, point_worst, point_n) =
        summary(points.iter().flat_map(|p| p.relative_errors()));
    // Straight swimming kicked into a slow turn: does the model hold a turn on its own?
    const KICK_RAD_S: f64 = 0.05;
    let kicked = setup.straight_line_kick(KICK_RAD_S)?;
    let self_turn = kicked.yaw_rate_rad_s.abs() > 0.1 * KICK_RAD_S;
    // No knife-edges: the turn over fine steps of the fin posture and the head offset.
    let continuity = tursiops_calibrate::checks::continuity(&setup)?;
    // The paper's statements about Pattern IV (held-out numbers are not used).
    let iv = tursiops_calibrate::checks::pattern_iv_statements(&setup)?;
    // Pattern I against II at the same frequencies: faster and tighter.
    let by_name = |n: &str| checks.iter().find(|c| c.name == n);
    let i_beats_ii = match (by_name("I"), by_name("II")) {
        (Some(i), Some(ii)) if i.cases.len() == ii.cases.len() => {
            Some(i.cases.iter().zip(&ii.cases).all(|((_, a), (_, b))| {
                a.yaw_rate_rad_s > b.yaw_rate_rad_s && a.radius_m < b.radius_m
            }))
        }
        _ => None,
    };
    if a.json {
        let series: Vec<_> = checks
            .iter()
            .map(|c| {
                let e = c.relative_errors();
                json!({
                    "name": c.name, "pattern": c.pattern, "sweep": c.sweep,
                    "cases": c.cases.iter().map(|(v, m)| json!({"value": v, "yaw_rate_rad_s": m.yaw_rate_rad_s, "radius_m": finite(m.radius_m), "speed_m_s": m.speed_m_s, "settled": m.settled})).collect::<Vec<_>>(),
                    "yaw_rate_rad_s": {"reported": [c.yaw_reported.0, c.yaw_reported.1], "simulated": [c.yaw_simulated.0, c.yaw_simulated.1], "relative_error": [e[0], e[1]]},
                    "radius_m": {"reported": [c.radius_reported.0, c.radius_reported.1], "simulated": [finite(c.radius_simulated.0), finite(c.radius_simulated.1)], "relative_error": [e[2], e[3]]},
                    "trend_holds": c.trend_holds,
                })
            })
            .collect();
        outln!(
            "{}",
            serde_json::to_string_pretty(
                &json!({"model": spec.name, "series": series, "rms_relative_error": rms, "worst_relative_error": worst,
                "points": points.iter().map(|p| json!({"pattern": p.point.pattern, "pectoral_frequency_hz": p.point.pectoral_frequency_hz, "head_offset_deg": p.point.head_offset_deg,
                    "yaw_rate_rad_s": {"measured": p.point.yaw_rate_rad_s, "simulated": p.simulated.yaw_rate_rad_s, "relative_error": p.yaw_rate_relative_error},
                    "radius_m": {"measured": p.point.radius_m, "simulated": finite(p.simulated.radius_m), "relative_error": p.radius_relative_error.map(finite)},
                    "speed_m_s": p.simulated.speed_m_s, "settled": p.simulated.settled})).collect::<Vec<_>>(),
                "points_rms_relative_error": if points.is_empty() { None } else { Some(point_rms) },
                "points_worst_relative_error": if points.is_empty() { None } else { Some(point_worst) }, "pattern_i_faster_and_tighter_than_ii": i_beats_ii,
                "straight_kick": {"kick_rad_s": KICK_RAD_S, "yaw_rate_rad_s": kicked.yaw_rate_rad_s, "settled": kicked.settled, "sustains_a_turn": self_turn},
                "continuity": continuity.iter().map(|c| json!({"name": c.name, "setting": c.setting, "values": c.values, "yaw_rate_rad_s": c.yaw_rates, "worst_relative_step": c.worst_relative_step, "holds": c.holds})).collect::<Vec<_>>(),
                "pattern_iv": {
                    "iv": {"yaw_rate_rad_s": iv.iv.yaw_rate_rad_s, "radius_m": finite(iv.iv.radius_m)},
                    "iii_head_30": {"yaw_rate_rad_s": iv.iii.yaw_rate_rad_s, "radius_m": finite(iv.iii.radius_m)},
                    "i_1_hz": {"yaw_rate_rad_s": iv.i.yaw_rate_rad_s, "radius_m": finite(iv.i.radius_m)},
                    "iv_a": iv.iv_a.iter().map(|(h, m)| json!({"head_offset_deg": h, "yaw_rate_rad_s": m.yaw_rate_rad_s, "radius_m": finite(m.radius_m)})).collect::<Vec<_>>(),
                    "iv_b": iv.iv_b.iter().map(|(f, m)| json!({"pectoral_frequency_hz": f, "yaw_rate_rad_s": m.yaw_rate_rad_s, "radius_m": finite(m.radius_m)})).collect::<Vec<_>>(),
                    "faster_than_single_patterns": iv.faster_than_single_patterns,
                    "tighter_than_single_patterns": iv.tighter_than_single_patterns,
                    "head_moves_radius_more": iv.head_moves_radius_more,
                    "frequency_moves_yaw_rate_more": iv.frequency_moves_yaw_rate_more,
                }})
            )?
        );
    } else {
        outln!(
            "model {} against {}",
            spec.name,
            a.reference
                .as_ref()
                .map_or("the paper's reported results (embedded)".into(), |p| p
                    .display()
                    .to_string())
        );
        outln!(
            "{:<6} {:<10} {:>10} {:>10} {:>8}   {:>10} {:>10} {:>8}   trend",
            "series",
            "quantity",
            "reported",
            "simulated",
            "rel_err",
            "reported",
            "simulated",
            "rel_err"
        );
        for c in &checks {
            let e = c.relative_errors();
            outln!(
                "{:<6} {:<10} {:>10.4} {:>10.4} {:>+8.3}   {:>10.4} {:>10.4} {:>+8.3}   {}",
                c.name,
                "yaw rate",
                c.yaw_reported.0,
                c.yaw_simulated.0,
                e[0],
                c.yaw_reported.1,
                c.yaw_simulated.1,
                e[1],
                if c.trend_holds { "holds" } else { "BROKEN" }
            );
            outln!(
                "{:<6} {:<10} {:>10.4} {:>10.4} {:>+8.3}   {:>10.4} {:>10.4} {:>+8.3}",
                "",
                "radius",
                c.radius_reported.0,
                c.radius_simulated.0,
                e[2],
                c.radius_reported.1,
                c.radius_simulated.1,
                e[3]
            );
        }
        outln!("(min columns, then max columns; yaw rate in rad/s, radius in m)");
        outln!(
            "RMS relative error {:.3}, worst {:.3} over {n} numbers",
            rms,
            worst
        );
        if let (Some(d), false) = (&a.data, points.is_empty()) {
            outln!("measured points ({}):", d.display());
            outln!(
                "{:<8} {:<18} {:>10} {:>10} {:>8}   {:>8} {:>9} {:>8}",
                "pattern",
                "setting",
                "yaw meas",
                "yaw sim",
                "rel_err",
                "R meas",
                "R sim",
                "rel_err"
            );
            let num = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
            let err = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:+.3}"));
            for p in &points {
                // The settings the point's pattern uses (check_points parsed it).
                let pattern: Option<tursiops::gait::Pattern> = p.point.pattern.parse().ok();
                let mut parts = Vec::new();
                if pattern.is_some_and(|q| q.uses_fins()) {
                    parts.push(format!("{} Hz", p.point.pectoral_frequency_hz));
                }
                if pattern.is_some_and(|q| q.uses_head()) {
                    parts.push(format!("head {} deg", p.point.head_offset_deg));
                }
                let setting = parts.join(", ");
                outln!(
                    "{:<8} {:<18} {:>10} {:>10.4} {:>8}   {:>8} {:>9.4} {:>8}",
                    p.point.pattern,
                    setting,
                    num(p.point.yaw_rate_rad_s, 4),
                    p.simulated.yaw_rate_rad_s,
                    err(p.yaw_rate_relative_error),
                    num(p.point.radius_m, 4),
                    p.simulated.radius_m,
                    err(p.radius_relative_error)
                );
            }
            outln!(
                "RMS relative error {point_rms:.3}, worst {point_worst:.3} over {point_n} measured numbers"
            );
        }
        if let Some(b) = i_beats_ii {
            outln!(
                "Pattern I faster and tighter than Pattern II at every frequency: {}",
                if b { "yes" } else { "NO" }
            );
        }
        outln!(
            "straight swimming kicked at {KICK_RAD_S} rad/s ends at {:.4} rad/s{}: {}",
            kicked.yaw_rate_rad_s,
            if kicked.settled { "" } else { " (not settled)" },
            if self_turn {
                "the model sustains a turn on its own (directionally unstable: `tursiops stability`, docs/MODEL.md)"
            } else {
                "directionally stable"
            }
        );
        outln!("continuity (neighbouring yaw rates within 10% of their mean, same sign):");
        for c in &continuity {
            let list: Vec<String> = c.yaw_rates.iter().map(|w| format!("{w:.3}")).collect();
            outln!(
                "  {:<24} {} {:>3}..{:<3}: {} (worst step {:.1}%): {}",
                c.name,
                c.setting,
                c.values.first().copied().unwrap_or(0.0),
                c.values.last().copied().unwrap_or(0.0),
                list.join(" "),
                100.0 * c.worst_relative_step,
                if c.holds { "holds" } else { "BROKEN" }
            );
        }
        let yn = |b: bool| if b { "yes" } else { "NO" };
        outln!(
            "Pattern IV (head 30 deg, 1 Hz) {:.4} rad/s, {:.3} m; III (30 deg) {:.4} rad/s, {:.3} m; I (1 Hz) {:.4} rad/s, {:.3} m",
            iv.iv.yaw_rate_rad_s,
            iv.iv.radius_m,
            iv.iii.yaw_rate_rad_s,
            iv.iii.radius_m,
            iv.i.yaw_rate_rad_s,
            iv.i.radius_m
        );
        outln!(
            "  the paper's statements: IV faster than III and I: {}; on a smaller circle: {}; \
             the head moves the radius more than the frequency (IV-a vs IV-b): {}; \
             the frequency moves the yaw rate more: {}",
            yn(iv.faster_than_single_patterns),
            yn(iv.tighter_than_single_patterns),
            yn(iv.head_moves_radius_more),
            yn(iv.frequency_moves_yaw_rate_more)
        );
    }
    let worst = worst.max(point_worst);
    if let Some(x) = a.max_rel_error
        && worst > x
    {
        eprintln!(
            "tursiops: validation failed: worst relative error {worst:.4} exceeds --max-rel-error {x}"
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// The RMS, the largest magnitude and the count of `errors` (RMS 0 for none).
fn summary(errors: impl Iterator<Item = f64>) -> (f64, f64, usize) {
    let (mut worst, mut sum2, mut n) = (0.0f64, 0.0, 0usize);
    for e in errors {
        worst = worst.max(e.abs());
        sum2 += e * e;
        n += 1;
    }
    ((sum2 / n.max(1) as f64).sqrt(), worst, n)
}
