//! `tursiops forces`: a force model's wrench at one state, with its breakdown.

use std::process::ExitCode;

use anyhow::bail;
use serde_json::json;
use tursiops::hydro::{BodyState, ForceInput, ForceModel};
use tursiops::robot::{JointMotion, Kinematics, Vec3};

use crate::args::ForcesArgs;
use crate::output::num;

pub fn forces(a: ForcesArgs) -> anyhow::Result<ExitCode> {
    let (robot, spec) = a.setup.load()?;
    let model = spec.build(&robot)?;
    let s = a.state.0;
    // The bounds at which a simulation counts as diverged: beyond them no model's forces
    // mean anything, and the quadratic laws overflow.
    use tursiops::dynamics::{MAX_RATE_RAD_S, MAX_SPEED_M_S};
    let names = ["u", "v", "w", "p", "q", "r"];
    for (i, v) in s.iter().enumerate() {
        let (bound, unit) = if i < 3 {
            (MAX_SPEED_M_S, "m/s")
        } else {
            (MAX_RATE_RAD_S, "rad/s")
        };
        if v.abs() > bound {
            bail!(
                "--state: {} = {} {unit} is beyond {bound} {unit}, where a simulation counts as diverged",
                names[i],
                num(*v)
            );
        }
    }
    let stroke = a.stroke_time_s.unwrap_or(f64::INFINITY);
    if stroke.is_nan() || stroke < 0.0 {
        bail!("--stroke-time {}: must not be negative", num(stroke));
    }
    let mut motions = vec![JointMotion::default(); robot.joints().len()];
    for (flag, list, is_rate) in [("--joints", &a.joints, false), ("--rates", &a.rates, true)] {
        for (k, (name, deg)) in list.iter().cloned().enumerate() {
            if list[..k].iter().any(|(other, _)| *other == name) {
                bail!("{flag}: joint `{name}` is given twice");
            }
            let id = robot.joint_id(&name).map_err(|_| {
                anyhow::anyhow!("{flag}: robot `{}` has no joint `{name}`", robot.name())
            })?;
            let joint = &robot.joints()[id.0];
            let m = &mut motions[id.0];
            if is_rate {
                m.rate_rad_s = deg.to_radians();
                m.stroke_time_s = stroke;
            } else {
                if !joint.within_limits(deg.to_radians())
                    && let Some((lo, hi)) = joint.limits_rad()
                {
                    bail!(
                        "{flag}: joint `{name}` = {deg} deg is beyond its limit [{:.3}, {:.3}] deg",
                        lo.to_degrees(),
                        hi.to_degrees()
                    );
                }
                m.angle_rad = deg.to_radians();
            }
        }
    }
    let mut kin = Kinematics::new(&robot);
    kin.update(&robot, &motions);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(s[0], s[1], s[2]),
        angular_velocity_rad_s: Vec3::new(s[3], s[4], s[5]),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &kin, &body, 0.0);
    let total = model.wrench(&input);
    let mut parts = Vec::new();
    model.for_each_component(&input, &mut |name, w| parts.push((name.to_string(), w)));
    let finite =
        |w: &tursiops::hydro::Wrench| w.force.iter().chain(w.torque.iter()).all(|v| v.is_finite());
    if !finite(&total) {
        let culprit = parts
            .iter()
            .find(|(_, w)| !finite(w))
            .map_or("the total", |(n, _)| n.as_str());
        bail!(
            "the wrench at this state is not finite (from {culprit}): check the joint rates and the model's coefficients"
        );
    }
    if a.json {
        let comp: Vec<_> = parts
            .iter()
            .map(|(n, w)| json!({"component": n, "force_n": [w.force.x, w.force.y, w.force.z], "torque_n_m": [w.torque.x, w.torque.y, w.torque.z]}))
            .collect();
        let v = json!({
            "model": spec.name,
            "state": {"u_m_s": s[0], "v_m_s": s[1], "w_m_s": s[2], "p_rad_s": s[3], "q_rad_s": s[4], "r_rad_s": s[5]},
            "force_n": [total.force.x, total.force.y, total.force.z],
            "torque_n_m": [total.torque.x, total.torque.y, total.torque.z],
            "components": comp,
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "model {} at u,v,w = {:.3},{:.3},{:.3} m/s, p,q,r = {:.3},{:.3},{:.3} rad/s (body frame)",
        spec.name,
        s[0],
        s[1],
        s[2],
        s[3],
        s[4],
        s[5]
    );
    outln!(
        "{:<26} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "component",
        "Fx_N",
        "Fy_N",
        "Fz_N",
        "Mx_Nm",
        "My_Nm",
        "Mz_Nm"
    );
    for (n, w) in parts
        .iter()
        .chain(std::iter::once(&("total".to_string(), total)))
    {
        outln!(
            "{:<26} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4}",
            n,
            w.force.x,
            w.force.y,
            w.force.z,
            w.torque.x,
            w.torque.y,
            w.torque.z
        );
    }
    Ok(ExitCode::SUCCESS)
}
