//! Loading a robot: the URDF and its hydro annotations, parsed, validated together and
//! resolved to typed handles.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::RobotError;
use crate::spec::{
    AddedMassSpec, ControlSurfaceSpec, HydroFile, PropellerSpec, RoleSpec, SideSpec,
};
use crate::{Mat3, Vec3};

use super::urdf_fast::Description;
use super::{
    AddedMass, BodyData, ControlSurface, Fluid, Head, Hull, Joint, JointId, JointKind, Link,
    LinkId, NEXT_ROBOT_ID, Propeller, Robot, Side, Surface, SurfaceRole, TailStock,
};
use crate::spec::HullSpec;

/// The deepest element nesting a URDF may have. A robot's description needs about six
/// levels (robot, link, collision, geometry, box) and simulator extensions a few more.
pub const MAX_URDF_DEPTH: usize = 100;

/// The line of the first element nested deeper than `limit` in `text`, by a streaming
/// scan that keeps only a counter (no recursion, no allocation per element); `None`
/// within the limit, or when the text is not well-formed XML (the parsers report that).
fn nesting_beyond(text: &str, limit: usize) -> Option<usize> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(_)) => {
                depth += 1;
                if depth > limit {
                    let at = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
                    let line = 1 + text.as_bytes()[..at.min(text.len())]
                        .iter()
                        .filter(|&&b| b == b'\n')
                        .count();
                    return Some(line);
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(Event::Eof) | Err(_) => return None,
            Ok(_) => {}
        }
    }
}

/// The `[hull]` table checked: at least two stations, one width and one height each, x
/// increasing, sizes finite and not negative, the nose at or ahead of the foremost station,
/// the tail stock's sizes positive.
fn hull(path: &Path, h: &HullSpec) -> Result<Hull, RobotError> {
    let n = h.station_x_m.len();
    if n < 2 {
        return Err(invalid(
            path,
            "hull.station_x_m",
            n as f64,
            "needs at least two stations (this is how many there are)",
        ));
    }
    for (key, len) in [
        ("hull.width_m", h.width_m.len()),
        ("hull.height_m", h.height_m.len()),
    ] {
        if len != n {
            return Err(invalid(
                path,
                key,
                len as f64,
                &format!("needs one value per station ({n}); this is how many there are"),
            ));
        }
    }
    let mut stations = Vec::with_capacity(n);
    for i in 0..n {
        let x = h.station_x_m[i];
        if !x.is_finite() {
            return Err(invalid(
                path,
                format!("hull.station_x_m[{i}]"),
                x,
                "must be finite",
            ));
        }
        if i > 0 && x <= h.station_x_m[i - 1] {
            return Err(invalid(
                path,
                format!("hull.station_x_m[{i}]"),
                x,
                "stations must increase in x (tail first)",
            ));
        }
        let w = non_negative(path, &format!("hull.width_m[{i}]"), h.width_m[i])?;
        let ht = non_negative(path, &format!("hull.height_m[{i}]"), h.height_m[i])?;
        stations.push([x, w, ht]);
    }
    let front = h.station_x_m[n - 1];
    if !(h.nose_x_m.is_finite() && h.nose_x_m >= front) {
        return Err(invalid(
            path,
            "hull.nose_x_m",
            h.nose_x_m,
            &format!("must be finite and at or ahead of the foremost station ({front})"),
        ));
    }
    let tail_stock = match &h.tail_stock {
        None => None,
        Some(t) => {
            if !t.trailing_edge_x_m.is_finite() {
                return Err(invalid(
                    path,
                    "hull.tail_stock.trailing_edge_x_m",
                    t.trailing_edge_x_m,
                    "must be finite",
                ));
            }
            Some(TailStock {
                trailing_edge_x_m: t.trailing_edge_x_m,
                length_m: positive(path, "hull.tail_stock.length_m", t.length_m)?,
                height_m: positive(path, "hull.tail_stock.height_m", t.height_m)?,
            })
        }
    };
    Ok(Hull {
        stations,
        nose_x_m: h.nose_x_m,
        tail_stock,
    })
}

/// The `[added_mass]` table: a diagonal given entry by entry, or Lamb's spheroid for the
/// five entries potential flow gives (roll stays explicit).
fn added_mass(hp: &Path, a: &AddedMassSpec, rho: f64) -> Result<AddedMass, RobotError> {
    let given = [
        ("surge_kg", a.surge_kg),
        ("sway_kg", a.sway_kg),
        ("heave_kg", a.heave_kg),
        ("pitch_kg_m2", a.pitch_kg_m2),
        ("yaw_kg_m2", a.yaw_kg_m2),
    ];
    let five = match a.prolate_spheroid_semi_axes_m {
        Some([sa, sb]) => {
            if let Some((key, Some(v))) = given.iter().find(|(_, v)| v.is_some()) {
                return Err(invalid(
                    hp,
                    format!("added_mass.{key}"),
                    *v,
                    "is given by added_mass.prolate_spheroid_semi_axes_m (Lamb's k-factors); give one or the other",
                ));
            }
            let key = "added_mass.prolate_spheroid_semi_axes_m";
            positive(hp, key, sa)?;
            positive(hp, key, sb)?;
            crate::prolate_spheroid_added_mass(sa, sb, rho).ok_or_else(|| {
                invalid(
                    hp,
                    key,
                    sb,
                    "the second semi-axis (the radius) must not exceed the first (half the length)",
                )
            })?
        }
        None => {
            let mut five = [0.0; 5];
            for (slot, (key, v)) in five.iter_mut().zip(given) {
                let key = format!("added_mass.{key}");
                let v = v.ok_or_else(|| RobotError::Toml {
                    path: hp.to_path_buf(),
                    message: format!(
                        "missing key `{key}` (or added_mass.prolate_spheroid_semi_axes_m)"
                    ),
                })?;
                *slot = non_negative(hp, &key, v)?;
            }
            five
        }
    };
    let [surge, sway, heave, pitch, yaw] = five;
    let roll = non_negative(hp, "added_mass.roll_kg_m2", a.roll_kg_m2)?;
    Ok(AddedMass {
        diagonal: [surge, sway, heave, roll, pitch, yaw],
        centre_m: match a.centre_m {
            Some(c) => finite3(hp, "added_mass.centre_m", c)?,
            None => Vec3::zeros(),
        },
        zero_munk_terms: a.zero_munk_terms,
    })
}

/// `path` with each `dir/..` pair removed, as written (no file system access):
/// `robots/../models/x.toml` is `models/x.toml`.
fn lexical(path: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match (c, out.last()) {
            (Component::ParentDir, Some(Component::Normal(_))) => {
                out.pop();
            }
            (Component::CurDir, Some(_)) => {}
            _ => out.push(c),
        }
    }
    if out.is_empty() {
        return std::path::PathBuf::from(".");
    }
    out.iter().collect()
}

/// A joint named by a hydro-file key, with the kind the key needs.
fn named_joint(
    hp: &Path,
    key: &str,
    name: &str,
    robot: &Robot,
    wanted: &str,
    ok: impl Fn(&JointKind) -> bool,
) -> Result<JointId, RobotError> {
    let bad = |reason: String| RobotError::InvalidValue {
        path: hp.to_path_buf(),
        key: key.to_string(),
        value: crate::shown_text(name),
        reason,
    };
    let j = robot
        .joints()
        .iter()
        .position(|j| j.name == name)
        .ok_or_else(|| bad("no such joint in the URDF".into()))?;
    if !ok(&robot.joints()[j].kind) {
        return Err(bad(format!("must be a {wanted} joint")));
    }
    Ok(JointId(j))
}

/// The `[[control_surface]]` tables, placed in the body frame of the rest pose.
fn control_surfaces(
    hp: &Path,
    specs: &[ControlSurfaceSpec],
    robot: &Robot,
) -> Result<Vec<ControlSurface>, RobotError> {
    let poses = robot.link_poses(&[]);
    let mut out = Vec::with_capacity(specs.len());
    for (i, c) in specs.iter().enumerate() {
        let k = |name: &str| format!("control_surface[{i}].{name}");
        let joint = named_joint(hp, &k("joint"), &c.joint, robot, "revolute", |kind| {
            matches!(kind, JointKind::Revolute { .. })
        })?;
        if let Some(j) = specs[..i].iter().position(|o| o.joint == c.joint) {
            return Err(RobotError::InvalidValue {
                path: hp.to_path_buf(),
                key: k("joint"),
                value: crate::shown_text(&c.joint),
                reason: format!("control_surface[{j}] is already on this joint"),
            });
        }
        let jt = &robot.joints()[joint.0];
        let pose = poses[jt.child.0];
        let centre = finite3(hp, &k("centre_m"), c.centre_m)?;
        out.push(ControlSurface {
            joint,
            hinge_axis: pose.rotation * jt.axis.into_inner(),
            centre_m: (pose * nalgebra::Point3::from(centre)).coords,
            area_m2: positive(hp, &k("area_m2"), c.area_m2)?,
            lift_slope_per_rad: non_negative(hp, &k("lift_slope_per_rad"), c.lift_slope_per_rad)?,
        });
    }
    Ok(out)
}

/// The `[propeller]` table.
fn propeller(hp: &Path, p: &PropellerSpec, robot: &Robot) -> Result<Propeller, RobotError> {
    let joint = named_joint(
        hp,
        "propeller.joint",
        &p.joint,
        robot,
        "continuous",
        |kind| matches!(kind, JointKind::Continuous),
    )?;
    let jt = &robot.joints()[joint.0];
    let pose = robot.link_poses(&[])[jt.child.0];
    let k = |name: &str| format!("propeller.{name}");
    let fraction = |name: &str, v: f64| {
        if v.is_finite() && (0.0..1.0).contains(&v) {
            Ok(v)
        } else {
            Err(invalid(hp, k(name), v, "must be at least 0 and below 1"))
        }
    };
    let rpm = std::f64::consts::TAU / 60.0;
    let max_rate = positive(hp, &k("max_rate_rpm"), p.max_rate_rpm)?;
    if !(p.rate_rpm.is_finite() && p.rate_rpm.abs() <= max_rate) {
        return Err(invalid(
            hp,
            k("rate_rpm"),
            p.rate_rpm,
            "must be finite and within propeller.max_rate_rpm",
        ));
    }
    Ok(Propeller {
        joint,
        axis: pose.rotation * jt.axis.into_inner(),
        position_m: pose.translation.vector,
        diameter_m: positive(hp, &k("diameter_m"), p.diameter_m)?,
        thrust_coefficient_at_rest: non_negative(
            hp,
            &k("thrust_coefficient_at_rest"),
            p.thrust_coefficient_at_rest,
        )?,
        torque_coefficient_at_rest: non_negative(
            hp,
            &k("torque_coefficient_at_rest"),
            p.torque_coefficient_at_rest,
        )?,
        advance_ratio_fit: positive(hp, &k("advance_ratio_fit"), p.advance_ratio_fit)?,
        thrust_coefficient_at_fit: non_negative(
            hp,
            &k("thrust_coefficient_at_fit"),
            p.thrust_coefficient_at_fit,
        )?,
        torque_coefficient_at_fit: non_negative(
            hp,
            &k("torque_coefficient_at_fit"),
            p.torque_coefficient_at_fit,
        )?,
        wake_fraction: fraction("wake_fraction", p.wake_fraction)?,
        thrust_deduction: fraction("thrust_deduction", p.thrust_deduction)?,
        torque_factor: non_negative(hp, &k("torque_factor"), p.torque_factor)?,
        rate_rad_s: p.rate_rpm * rpm,
        max_rate_rad_s: max_rate * rpm,
    })
}

fn invalid(path: &Path, key: impl Into<String>, value: f64, reason: &str) -> RobotError {
    RobotError::InvalidValue {
        path: path.to_path_buf(),
        key: key.into(),
        value: crate::shown_number(value),
        reason: reason.to_string(),
    }
}

fn positive(path: &Path, key: &str, v: f64) -> Result<f64, RobotError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(path, key, v, "must be finite and positive"))
    }
}

fn non_negative(path: &Path, key: &str, v: f64) -> Result<f64, RobotError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(invalid(path, key, v, "must be finite and not negative"))
    }
}

fn finite3(path: &Path, key: &str, v: [f64; 3]) -> Result<Vec3, RobotError> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(invalid(path, format!("{key}[{i}]"), *x, "must be finite"));
        }
    }
    Ok(Vec3::from(v))
}

fn unit3(path: &Path, key: &str, v: [f64; 3]) -> Result<Vec3, RobotError> {
    let v = finite3(path, key, v)?;
    let n = v.norm();
    if n < 1e-9 {
        return Err(invalid(path, key, n, "must be a non-zero direction"));
    }
    Ok(v / n)
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, pi, y] = p.rpy.0;
    let [x, yy, z] = p.xyz.0;
    Isometry3::from_parts(
        Translation3::new(x, yy, z),
        UnitQuaternion::from_euler_angles(r, pi, y),
    )
}

impl Robot {
    /// The robotic dolphin of the source paper, from the compiled-in description
    /// (`robots/dolphin.urdf` and `robots/dolphin.hydro.toml`).
    pub fn dolphin() -> Result<Robot, RobotError> {
        Robot::from_strs(
            crate::DOLPHIN_URDF,
            Path::new("robots/dolphin.urdf"),
            crate::DOLPHIN_HYDRO,
            Path::new("robots/dolphin.hydro.toml"),
            "embedded dolphin",
        )
    }

    /// Loads a robot from its hydro annotation file, which names its URDF with the key
    /// `urdf` (relative to the hydro file). A path ending in `.urdf` is also accepted: its
    /// annotations are then read from the sibling `NAME.hydro.toml`.
    pub fn load(path: impl AsRef<Path>) -> Result<Robot, RobotError> {
        let path = path.as_ref();
        let read = |p: &Path| {
            std::fs::read_to_string(p).map_err(|e| RobotError::Io {
                path: p.to_path_buf(),
                message: e.to_string(),
            })
        };
        let (urdf_path, hydro_path) = if path.extension().is_some_and(|e| e == "urdf") {
            let stem = path.file_stem().map(|s| s.to_string_lossy().to_string());
            let hydro = path.with_file_name(format!("{}.hydro.toml", stem.unwrap_or_default()));
            (path.to_path_buf(), hydro)
        } else {
            let text = read(path)?;
            let file: HydroFile = toml::from_str(&text).map_err(|e| RobotError::Toml {
                path: path.to_path_buf(),
                message: crate::toml_message(Some(&text), &e),
            })?;
            let urdf = file.urdf.ok_or_else(|| RobotError::Toml {
                path: path.to_path_buf(),
                message: "missing key `urdf` (the URDF file, relative to this one)".into(),
            })?;
            let base = path.parent().unwrap_or(Path::new("."));
            (base.join(urdf), path.to_path_buf())
        };
        let urdf_text = read(&urdf_path)?;
        let hydro_text = read(&hydro_path)?;
        let mut robot = Robot::from_strs(
            &urdf_text,
            &urdf_path,
            &hydro_text,
            &hydro_path,
            &hydro_path.display().to_string(),
        )?;
        robot.files = vec![hydro_path, urdf_path];
        Ok(robot)
    }

    /// Builds a robot from the texts of its URDF and hydro file; the paths only label errors.
    pub fn from_strs(
        urdf: &str,
        urdf_path: &Path,
        hydro: &str,
        hydro_path: &Path,
        source: &str,
    ) -> Result<Robot, RobotError> {
        // urdf-rs's reader recurses once per nested element: a deep enough file would
        // overflow the stack, so the nesting is bounded first, by a streaming scan.
        if let Some(line) = nesting_beyond(urdf, MAX_URDF_DEPTH) {
            return Err(RobotError::Urdf {
                path: urdf_path.to_path_buf(),
                message: format!(
                    "elements nested more than {MAX_URDF_DEPTH} deep (at line {line}); a URDF needs fewer than ten levels"
                ),
            });
        }
        // The one-pass reader takes the common subset; everything else, errors included,
        // is urdf-rs's.
        let description = match super::urdf_fast::read(urdf) {
            Some(d) => d,
            None => Description::from_urdf_rs(urdf_rs::read_from_string(urdf).map_err(|e| {
                RobotError::Urdf {
                    path: urdf_path.to_path_buf(),
                    message: e.to_string().replace('\n', " ").trim().to_string(),
                }
            })?),
        };
        let file: HydroFile = toml::from_str(hydro).map_err(|e| RobotError::Toml {
            path: hydro_path.to_path_buf(),
            message: crate::toml_message(Some(hydro), &e),
        })?;
        let robot_name = description.name.to_string();
        let (links, joints) = build_tree(description, urdf_path)?;
        let hp = hydro_path;
        let urdf_name = urdf_path.display().to_string();
        // A handful of names from the hydro file: a scan is cheaper than an index of
        // every link.
        let find = |key: &str, name: &str| {
            links
                .iter()
                .position(|l| l.name == name)
                .map(LinkId)
                .ok_or_else(|| RobotError::MissingLink {
                    path: hp.to_path_buf(),
                    key: key.to_string(),
                    link: name.to_string(),
                    urdf: urdf_name.clone(),
                })
        };
        let body_link = find("body.link", &file.body.link)?;
        if body_link != LinkId(0) {
            return Err(RobotError::Structure {
                path: hp.to_path_buf(),
                message: format!(
                    "body.link `{}` is not the root of the URDF tree (the root is `{}`)",
                    file.body.link, links[0].name
                ),
            });
        }
        let f = &file.fluid;
        let fluid = Fluid {
            density_kg_m3: positive(hp, "fluid.density_kg_m3", f.density_kg_m3)?,
            kinematic_viscosity_m2_s: positive(
                hp,
                "fluid.kinematic_viscosity_m2_s",
                f.kinematic_viscosity_m2_s,
            )?,
            gravity_m_s2: non_negative(hp, "fluid.gravity_m_s2", f.gravity_m_s2)?,
        };
        let b = &file.body;
        let body = BodyData {
            length_m: positive(hp, "body.length_m", b.length_m)?,
            width_m: positive(hp, "body.width_m", b.width_m)?,
            height_m: positive(hp, "body.height_m", b.height_m)?,
            wetted_area_m2: positive(hp, "body.wetted_area_m2", b.wetted_area_m2)?,
            buoyancy_volume_m3: non_negative(hp, "body.buoyancy_volume_m3", b.buoyancy_volume_m3)?,
            centre_of_buoyancy_m: finite3(hp, "body.centre_of_buoyancy_m", b.centre_of_buoyancy_m)?,
        };
        let added_mass = added_mass(hp, &file.added_mass, fluid.density_kg_m3)?;
        let head = match &file.head {
            None => None,
            Some(h) => Some(Head {
                link: find("head.link", &h.link)?,
                area_m2: positive(hp, "head.area_m2", h.area_m2)?,
                reynolds_length_m: positive(hp, "head.reynolds_length_m", h.reynolds_length_m)?,
                centroid_m: finite3(hp, "head.centroid_m", h.centroid_m)?,
            }),
        };
        let hull = match &file.hull {
            None => None,
            Some(h) => Some(hull(hp, h)?),
        };
        let mut surfaces = Vec::with_capacity(file.surface.len());
        for (i, s) in file.surface.iter().enumerate() {
            let k = |name: &str| format!("surface[{i}].{name}");
            let normal = unit3(hp, &k("normal"), s.normal)?;
            let span = unit3(hp, &k("span_axis"), s.span_axis)?;
            if normal.dot(&span).abs() > 1e-6 {
                return Err(invalid(
                    hp,
                    k("span_axis"),
                    normal.dot(&span),
                    "span_axis must be perpendicular to normal (this is their dot product)",
                ));
            }
            if let Some(j) = file.surface[..i].iter().position(|o| o.link == s.link) {
                return Err(RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key: k("link"),
                    value: s.link.clone(),
                    reason: format!(
                        "surface[{j}] is already on this link: one surface per link (a fin of two plates is two links)"
                    ),
                });
            }
            surfaces.push(Surface {
                link: find(&k("link"), &s.link)?,
                role: match s.role {
                    RoleSpec::Caudal => SurfaceRole::Caudal,
                    RoleSpec::Pectoral => SurfaceRole::Pectoral,
                    RoleSpec::Dorsal => SurfaceRole::Dorsal,
                },
                side: s.side.map(|x| match x {
                    SideSpec::Left => Side::Left,
                    SideSpec::Right => Side::Right,
                }),
                area_m2: positive(hp, &k("area_m2"), s.area_m2)?,
                centroid_m: finite3(hp, &k("centroid_m"), s.centroid_m)?,
                normal,
                span_axis: span,
                leading_edge_axis: leading_edge_axis(normal, span),
                chord_m: positive(hp, &k("chord_m"), s.chord_m)?,
                aspect_ratio: positive(hp, &k("aspect_ratio"), s.aspect_ratio)?,
                reynolds_length_m: positive(hp, &k("reynolds_length_m"), s.reynolds_length_m)?,
            });
        }
        // A caudal fin no joint can move would leave the robot without its propulsor.
        for (i, sf) in surfaces.iter().enumerate() {
            if sf.role != SurfaceRole::Caudal {
                continue;
            }
            let mut link = sf.link;
            let mut movable = false;
            while let Some(j) = links[link.0].parent_joint {
                movable |= joints[j.0].kind != JointKind::Fixed;
                link = joints[j.0].parent;
            }
            if !movable {
                return Err(RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key: format!("surface[{i}].link"),
                    value: file.surface[i].link.clone(),
                    reason: format!(
                        "the caudal fin's link is moved by no revolute or continuous joint in {urdf_name}: the robot could not swim"
                    ),
                });
            }
        }
        let mut servo_lag_s = vec![0.0; joints.len()];
        for (i, sv) in file.servo.iter().enumerate() {
            let key = format!("servo[{i}].joint");
            let j = joints
                .iter()
                .position(|j| j.name == sv.joint)
                .ok_or_else(|| RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key: key.clone(),
                    value: sv.joint.clone(),
                    reason: format!("no such joint in {urdf_name}"),
                })?;
            if joints[j].kind == JointKind::Fixed {
                return Err(RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key,
                    value: sv.joint.clone(),
                    reason: "a fixed joint has no servo".into(),
                });
            }
            if file.servo[..i].iter().any(|o| o.joint == sv.joint) {
                return Err(RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key,
                    value: sv.joint.clone(),
                    reason: "this joint already has a [[servo]] table".into(),
                });
            }
            servo_lag_s[j] = non_negative(hp, &format!("servo[{i}].lag_s"), sv.lag_s)?;
        }
        let model_path = match &file.model {
            None => None,
            Some(m) if m.trim().is_empty() || m.chars().any(char::is_control) => {
                return Err(RobotError::InvalidValue {
                    path: hp.to_path_buf(),
                    key: "model".into(),
                    value: crate::shown_text(m),
                    reason: "must name a model file (relative to this one)".into(),
                });
            }
            Some(m) => Some(lexical(&hp.parent().unwrap_or(Path::new(".")).join(m))),
        };
        let mut robot = Robot {
            name: robot_name,
            source: source.to_string(),
            links,
            joints,
            fluid,
            body,
            added_mass,
            head,
            hull,
            surfaces,
            control_surfaces: Vec::new(),
            propeller: None,
            model_path,
            servo_lag_s,
            files: Vec::new(),
            id: NEXT_ROBOT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        };
        robot.control_surfaces = control_surfaces(hp, &file.control_surface, &robot)?;
        robot.propeller = match &file.propeller {
            None => None,
            Some(p) => Some(propeller(hp, p, &robot)?),
        };
        // The body frame must sit at the composite centre of mass (DESIGN.md): the
        // dynamics take moments about the origin.
        let rb = robot.rigid_body();
        if rb.mass_kg.is_nan() || rb.mass_kg <= 0.0 {
            return Err(invalid(
                urdf_path,
                "total mass",
                rb.mass_kg,
                "the links must have a positive total mass",
            ));
        }
        if rb.com_m.norm() > 1e-3 * robot.body.length_m {
            return Err(RobotError::Structure {
                path: urdf_path.to_path_buf(),
                message: format!(
                    "the composite centre of mass in the rest pose is at [{:.6}, {:.6}, {:.6}] m; the root link frame must be at the centre of mass (within 0.1% of the body length)",
                    rb.com_m.x, rb.com_m.y, rb.com_m.z
                ),
            });
        }
        Ok(robot)
    }
}

/// The first size of a collision shape that is not finite and positive, or `None` (a
/// mesh's scale is the mesh's business: meshes are not used).
fn bad_size(geometry: &urdf_rs::Geometry) -> Option<(&'static str, f64)> {
    let sizes: Vec<(&'static str, f64)> = match geometry {
        urdf_rs::Geometry::Box { size } => {
            vec![
                ("box x", size.0[0]),
                ("box y", size.0[1]),
                ("box z", size.0[2]),
            ]
        }
        urdf_rs::Geometry::Sphere { radius } => vec![("sphere radius", *radius)],
        urdf_rs::Geometry::Cylinder { radius, length } => {
            vec![("cylinder radius", *radius), ("cylinder length", *length)]
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            vec![("capsule radius", *radius), ("capsule length", *length)]
        }
        urdf_rs::Geometry::Mesh { .. } => Vec::new(),
    };
    sizes
        .into_iter()
        .find(|&(_, v)| !(v.is_finite() && v > 0.0))
}

/// Why an inertia tensor no body can have is not physical, or `None`: a rigid body's
/// tensor about any point is positive semi-definite and its principal moments satisfy the
/// triangle inequalities (each at most the sum of the other two). A 1e-9 kg m^2 slack
/// lets the tiny placeholder inertias of massless joint links through.
fn unrealisable(inertia: &Mat3) -> Option<&'static str> {
    let eig = inertia.symmetric_eigenvalues();
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let slack = 1e-9 + 1e-9 * (a.abs() + b.abs() + c.abs());
    if a < -slack || b < -slack || c < -slack {
        return Some("not positive semi-definite: no mass distribution has it");
    }
    if a > b + c + slack || b > a + c + slack || c > a + b + slack {
        return Some(
            "a principal moment exceeds the sum of the other two: no mass distribution has it",
        );
    }
    None
}

fn build_tree(robot: Description<'_>, path: &Path) -> Result<(Vec<Link>, Vec<Joint>), RobotError> {
    let structure = |message: String| RobotError::Structure {
        path: path.to_path_buf(),
        message,
    };
    if robot.links.is_empty() {
        return Err(structure("the URDF has no links".into()));
    }
    // Names are printed in results and messages: none may carry a control character.
    let names = std::iter::once(("robot", robot.name.as_ref()))
        .chain(robot.links.iter().map(|l| ("link", l.name.as_ref())))
        .chain(robot.joints.iter().map(|j| ("joint", j.name.as_ref())));
    for (what, name) in names {
        let name: &str = name;
        if name.is_empty() || name.chars().any(char::is_control) {
            return Err(structure(format!(
                "{what} name {name:?} must be non-empty, without control characters"
            )));
        }
    }
    let mut name_index: HashMap<&str, usize> = HashMap::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if name_index.insert(l.name.as_ref(), i).is_some() {
            return Err(structure(format!("link `{}` is defined twice", l.name)));
        }
    }
    let mut joint_names: HashSet<&str> = HashSet::with_capacity(robot.joints.len());
    for j in &robot.joints {
        if !joint_names.insert(j.name.as_ref()) {
            return Err(structure(format!("joint `{}` is defined twice", j.name)));
        }
    }
    drop(joint_names);
    // The parent and child link of every joint (each name looked up once), and the parent
    // joint of every URDF link.
    let mut ends: Vec<(usize, usize)> = Vec::with_capacity(robot.joints.len());
    let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        let missing = |which: &str, name: &str| {
            structure(format!(
                "joint `{}` names {which} link `{name}`, which is not defined",
                j.name
            ))
        };
        let c = *name_index
            .get(j.child.as_ref())
            .ok_or_else(|| missing("child", &j.child))?;
        let p = *name_index
            .get(j.parent.as_ref())
            .ok_or_else(|| missing("parent", &j.parent))?;
        if parent_of[c].replace(ji).is_some() {
            return Err(structure(format!(
                "link `{}` has more than one parent joint",
                j.child
            )));
        }
        ends.push((p, c));
    }
    drop(name_index);
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&i| parent_of[i].is_none())
        .collect();
    if roots.len() != 1 {
        let names: Vec<&str> = roots
            .iter()
            .map(|&i| robot.links[i].name.as_ref())
            .collect();
        return Err(structure(format!(
            "the URDF must be one tree with one root link; roots found: {names:?}"
        )));
    }
    // The child links of every link, in the joints' order: one pass over the joints.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for &(p, c) in &ends {
        children[p].push(c);
    }
    // Breadth-first order from the root, each link once (linear in links and joints).
    let mut order = vec![roots[0]];
    let mut seen = vec![false; robot.links.len()];
    seen[roots[0]] = true;
    let mut k = 0;
    while k < order.len() {
        for &c in &children[order[k]] {
            if !seen[c] {
                seen[c] = true;
                order.push(c);
            }
        }
        k += 1;
    }
    drop(children);
    if order.len() != robot.links.len() {
        return Err(structure("the joints form a cycle".into()));
    }
    let Description {
        links: mut urdf_links,
        joints: mut urdf_joints,
        ..
    } = robot;
    // The position of every URDF link in the breadth-first order.
    let mut new_index = vec![0usize; order.len()];
    for (n, &o) in order.iter().enumerate() {
        new_index[o] = n;
    }
    let mut links = Vec::with_capacity(order.len());
    let mut joints = Vec::with_capacity(urdf_joints.len());
    for &o in &order {
        let l = &mut urdf_links[o];
        let key = |a: &str| format!("link `{}` {a}", l.name);
        let m = l.inertial.mass.value;
        if !(m.is_finite() && m >= 0.0) {
            return Err(invalid(
                path,
                key("mass"),
                m,
                "must be finite and not negative",
            ));
        }
        let i = &l.inertial.inertia;
        let inertia = Mat3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        for (name, v) in [("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(
                    path,
                    key(name),
                    v,
                    "must be finite and not negative",
                ));
            }
        }
        for (name, v) in [("ixy", i.ixy), ("ixz", i.ixz), ("iyz", i.iyz)] {
            if !v.is_finite() {
                return Err(invalid(path, key(name), v, "must be finite"));
            }
        }
        if let Some(reason) = unrealisable(&inertia) {
            return Err(RobotError::InvalidValue {
                path: path.to_path_buf(),
                key: key("inertia"),
                value: format!(
                    "ixx {} iyy {} izz {} ixy {} ixz {} iyz {}",
                    i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz
                ),
                reason: reason.into(),
            });
        }
        let origin = pose(&l.inertial.origin);
        for (name, v) in l.inertial.origin.xyz.0.iter().zip(["x", "y", "z"]) {
            if !name.is_finite() {
                return Err(invalid(
                    path,
                    key(&format!("inertial origin {v}")),
                    *name,
                    "must be finite",
                ));
            }
        }
        let r = origin.rotation.to_rotation_matrix();
        let inertia = r.matrix() * inertia * r.matrix().transpose();
        // Joints are stored in link order, so this link's parent joint is the next one.
        let parent_joint = parent_of[o].map(|_| JointId(joints.len()));
        if let Some(ji) = parent_of[o] {
            let j = &mut urdf_joints[ji];
            let jkey = |a: &str| format!("joint `{}` {a}", j.name);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => {
                    let (lo, hi) = (j.lower, j.upper);
                    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
                        return Err(RobotError::InvalidValue {
                            path: path.to_path_buf(),
                            key: jkey("limit"),
                            value: format!("[{lo}, {hi}]"),
                            reason: "lower and upper must be finite with lower <= upper".into(),
                        });
                    }
                    JointKind::Revolute {
                        lower_rad: lo,
                        upper_rad: hi,
                    }
                }
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => {
                    return Err(structure(format!(
                        "joint `{}` has type {other:?}; tursiops supports revolute, continuous and fixed joints",
                        j.name
                    )));
                }
            };
            let axis = Vector3::from(j.axis.xyz.0);
            if !axis.iter().all(|v| v.is_finite()) || axis.norm() < 1e-9 {
                return Err(invalid(
                    path,
                    jkey("axis"),
                    axis.norm(),
                    "must be a finite non-zero vector",
                ));
            }
            for v in j.origin.xyz.0.iter().chain(j.origin.rpy.0.iter()) {
                if !v.is_finite() {
                    return Err(invalid(path, jkey("origin"), *v, "must be finite"));
                }
            }
            let velocity_limit_rad_s = match kind {
                JointKind::Fixed => None,
                _ if j.velocity == 0.0 => None,
                _ if j.velocity.is_finite() && j.velocity > 0.0 => Some(j.velocity),
                _ => {
                    return Err(invalid(
                        path,
                        jkey("limit velocity"),
                        j.velocity,
                        "must be finite and positive (0 for no limit)",
                    ));
                }
            };
            joints.push(Joint {
                name: std::mem::take(&mut j.name).into_owned(),
                kind,
                velocity_limit_rad_s,
                parent: LinkId(new_index[ends[ji].0]),
                child: LinkId(new_index[o]),
                origin: pose(&j.origin),
                axis: Unit::new_normalize(axis),
            });
        }
        for (_, geometry) in &l.collision {
            if let Some((what, v)) = bad_size(geometry) {
                return Err(invalid(
                    path,
                    key(&format!("collision {what}")),
                    v,
                    "must be finite and positive",
                ));
            }
        }
        links.push(Link {
            name: std::mem::take(&mut l.name).into_owned(),
            mass_kg: m,
            com_m: origin.translation.vector,
            inertia_kg_m2: inertia,
            parent_joint,
            collision: std::mem::take(&mut l.collision)
                .into_iter()
                .map(|(origin, geometry)| (pose(&origin), geometry))
                .collect(),
        });
    }
    Ok((links, joints))
}

/// The chordwise unit vector from a fin's trailing edge to its leading edge in its link
/// frame: perpendicular to `normal` and `span`, pointing forward (`x >= 0`), so that mirror
/// images get mirror-image leading edges whichever way their span axes point.
fn leading_edge_axis(normal: Vec3, span: Vec3) -> Vec3 {
    let t = span.cross(&normal).normalize();
    if t.x < 0.0 { -t } else { t }
}
