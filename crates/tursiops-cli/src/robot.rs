//! `tursiops robot`: a robot description's mass, inertia, joints and fins.

use std::process::ExitCode;

use serde_json::json;
use tursiops::robot::JointKind;

use crate::args::RobotArgs;
use crate::case::load_robot;

pub fn robot(a: RobotArgs) -> anyhow::Result<ExitCode> {
    use std::io::Write as _;
    let robot = load_robot(a.robot.as_ref())?;
    let rb = robot.rigid_body();
    let geo = robot.geometry();
    let i = rb.inertia_kg_m2;
    let links = robot.links();
    let added = robot.added_mass();
    let am = added.diagonal;
    let c = added.centre_m;
    let control: Vec<_> = robot
        .control_surfaces()
        .iter()
        .map(|s| {
            json!({
                "joint": robot.joints()[s.joint.0].name,
                "area_m2": s.area_m2,
                "lift_slope_per_rad": s.lift_slope_per_rad,
                "centre_m": [s.centre_m.x, s.centre_m.y, s.centre_m.z],
                "hinge_axis": [s.hinge_axis.x, s.hinge_axis.y, s.hinge_axis.z],
            })
        })
        .collect();
    let rpm = 60.0 / std::f64::consts::TAU;
    let propeller = robot.propeller().map(|p| {
        json!({
            "joint": robot.joints()[p.joint.0].name,
            "diameter_m": p.diameter_m,
            "rate_rpm": p.rate_rad_s * rpm,
            "max_rate_rpm": p.max_rate_rad_s * rpm,
        })
    });
    if a.json {
        let joints: Vec<_> = robot
            .joints()
            .iter()
            .map(|j| {
                let (kind, lo, hi) = match j.kind {
                    JointKind::Revolute { lower_rad, upper_rad } => ("revolute", Some(lower_rad.to_degrees()), Some(upper_rad.to_degrees())),
                    JointKind::Continuous => ("continuous", None, None),
                    JointKind::Fixed => ("fixed", None, None),
                };
                json!({
                    "name": j.name, "type": kind,
                    "parent": links[j.parent.0].name, "child": links[j.child.0].name,
                    "axis": [j.axis.x, j.axis.y, j.axis.z],
                    "origin_m": [j.origin.translation.x, j.origin.translation.y, j.origin.translation.z],
                    "lower_deg": lo, "upper_deg": hi,
                })
            })
            .collect();
        let surfaces: Vec<_> = robot
            .surfaces()
            .iter()
            .map(|s| {
                json!({
                    "link": links[s.link.0].name,
                    "role": format!("{:?}", s.role).to_lowercase(),
                    "side": s.side.map(|x| format!("{x:?}").to_lowercase()),
                    "area_m2": s.area_m2, "chord_m": s.chord_m, "aspect_ratio": s.aspect_ratio,
                })
            })
            .collect();
        let v = json!({
            "name": robot.name(),
            "source": robot.source(),
            "mass_kg": rb.mass_kg,
            "com_m": [rb.com_m.x, rb.com_m.y, rb.com_m.z],
            "inertia_kg_m2": [[i[(0,0)], i[(0,1)], i[(0,2)]], [i[(1,0)], i[(1,1)], i[(1,2)]], [i[(2,0)], i[(2,1)], i[(2,2)]]],
            "body_length_m": robot.body().length_m,
            "wetted_area_m2": robot.body().wetted_area_m2,
            "buoyancy_volume_m3": robot.body().buoyancy_volume_m3,
            "added_mass": {"surge_kg": am[0], "sway_kg": am[1], "heave_kg": am[2], "roll_kg_m2": am[3], "pitch_kg_m2": am[4], "yaw_kg_m2": am[5], "centre_m": [c.x, c.y, c.z], "zero_munk_terms": added.zero_munk_terms},
            "control_surfaces": control,
            "propeller": propeller,
            "model": robot.model_path().map(|p| p.display().to_string()),
            "head_area_m2": robot.head().map(|h| h.area_m2),
            "joints": joints,
            "surfaces": surfaces,
            "geometry": {
                "volume_m3": geo.volume_m3,
                "centroid_m": [geo.centroid_m.x, geo.centroid_m.y, geo.centroid_m.z],
                "link_areas_m2": geo.link_areas_m2.iter().map(|(n, a)| json!({"link": n, "area_m2": a})).collect::<Vec<_>>(),
            },
        });
        // Written straight to a buffered stdout: a robot of 10^5 links is a large document.
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        serde_json::to_writer_pretty(&mut out, &v)?;
        writeln!(out)?;
        out.flush()?;
        return Ok(ExitCode::SUCCESS);
    }
    // One line per joint: buffered, not a write per line.
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    writeln!(out, "robot {} ({})", robot.name(), robot.source())?;
    writeln!(
        out,
        "  mass              {:.3} kg (composite of {} links)",
        rb.mass_kg,
        links.len()
    )?;
    writeln!(
        out,
        "  centre of mass    [{:.2e}, {:.2e}, {:.2e}] m",
        rb.com_m.x, rb.com_m.y, rb.com_m.z
    )?;
    writeln!(
        out,
        "  inertia (diag)    Ixx {:.3}  Iyy {:.3}  Izz {:.3} kg m^2",
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)]
    )?;
    writeln!(
        out,
        "  added mass        surge {:.3} sway {:.3} heave {:.3} kg; roll {:.3} pitch {:.3} yaw {:.3} kg m^2",
        am[0], am[1], am[2], am[3], am[4], am[5]
    )?;
    if c != tursiops::Vec3::zeros() || added.zero_munk_terms {
        writeln!(
            out,
            "                    about [{:.4}, {:.4}, {:.4}] m{}",
            c.x,
            c.y,
            c.z,
            if added.zero_munk_terms {
                "; Munk terms in pitch and yaw dropped (Fossen)"
            } else {
                ""
            }
        )?;
    }
    if let Some(m) = robot.model_path() {
        writeln!(out, "  model             {}", m.display())?;
    }
    writeln!(
        out,
        "  length            {:.3} m, wetted area {:.3} m^2",
        robot.body().length_m,
        robot.body().wetted_area_m2
    )?;
    writeln!(
        out,
        "  volume (geometry) {:.5} m^3 (buoyancy volume {:.5} m^3)",
        geo.volume_m3,
        robot.body().buoyancy_volume_m3
    )?;
    writeln!(out, "  joints:")?;
    for j in robot.joints() {
        match j.limits_rad() {
            Some((lo, hi)) => writeln!(
                out,
                "    {:<22} [{:>7.2}, {:>6.2}] deg",
                j.name,
                lo.to_degrees(),
                hi.to_degrees()
            )?,
            None => writeln!(out, "    {:<22} (no limits)", j.name)?,
        }
    }
    writeln!(out, "  fins:")?;
    for s in robot.surfaces() {
        writeln!(
            out,
            "    {:<22} {:?} area {:.3} m^2, chord {:.3} m, AR {:.2}",
            links[s.link.0].name, s.role, s.area_m2, s.chord_m, s.aspect_ratio
        )?;
    }
    if let Some(h) = robot.head() {
        writeln!(
            out,
            "    {:<22} head area {:.3} m^2",
            links[h.link.0].name, h.area_m2
        )?;
    }
    for s in robot.control_surfaces() {
        writeln!(
            out,
            "    {:<22} control surface area {:.4} m^2, lift slope {:.3}/rad at [{:.3}, {:.3}, {:.3}] m",
            robot.joints()[s.joint.0].name,
            s.area_m2,
            s.lift_slope_per_rad,
            s.centre_m.x,
            s.centre_m.y,
            s.centre_m.z
        )?;
    }
    if let Some(p) = robot.propeller() {
        writeln!(
            out,
            "    {:<22} propeller {:.3} m, {:.0} rpm (at most {:.0})",
            robot.joints()[p.joint.0].name,
            p.diameter_m,
            p.rate_rad_s * rpm,
            p.max_rate_rad_s * rpm
        )?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
