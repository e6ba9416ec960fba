//! The on-disk schema of a `*.hydro.toml` file. Units are in the key names; unknown keys
//! are errors.

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HydroFile {
    /// URDF path relative to the hydro file.
    pub urdf: Option<String>,
    pub fluid: FluidSpec,
    pub body: BodySpec,
    pub added_mass: AddedMassSpec,
    pub head: Option<HeadSpec>,
    pub hull: Option<HullSpec>,
    #[serde(default)]
    pub surface: Vec<SurfaceSpec>,
    #[serde(default)]
    pub servo: Vec<ServoSpec>,
    #[serde(default)]
    pub control_surface: Vec<ControlSurfaceSpec>,
    pub propeller: Option<PropellerSpec>,
    /// The model file the robot is simulated with when none is named, relative to the
    /// hydro file.
    pub model: Option<String>,
}

/// A control surface (rudder, stern plane) on a joint's link.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ControlSurfaceSpec {
    pub joint: String,
    pub area_m2: f64,
    pub lift_slope_per_rad: f64,
    pub centre_m: [f64; 3],
    #[serde(default)]
    #[allow(dead_code)]
    pub assumed: Vec<String>,
}

/// A propeller spun by a continuous joint.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PropellerSpec {
    pub joint: String,
    pub diameter_m: f64,
    pub thrust_coefficient_at_rest: f64,
    pub torque_coefficient_at_rest: f64,
    pub advance_ratio_fit: f64,
    pub thrust_coefficient_at_fit: f64,
    pub torque_coefficient_at_fit: f64,
    pub wake_fraction: f64,
    pub thrust_deduction: f64,
    #[serde(default = "one")]
    pub torque_factor: f64,
    pub rate_rpm: f64,
    pub max_rate_rpm: f64,
    #[serde(default)]
    #[allow(dead_code)]
    pub assumed: Vec<String>,
}

fn one() -> f64 {
    1.0
}

/// A joint's actuator: its first-order lag.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ServoSpec {
    pub joint: String,
    pub lag_s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FluidSpec {
    pub density_kg_m3: f64,
    pub kinematic_viscosity_m2_s: f64,
    pub gravity_m_s2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BodySpec {
    pub link: String,
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub wetted_area_m2: f64,
    pub buoyancy_volume_m3: f64,
    pub centre_of_buoyancy_m: [f64; 3],
    #[serde(default)]
    #[allow(dead_code)]
    pub assumed: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AddedMassSpec {
    /// The semi-axes `[a, b]` of a prolate spheroid whose Lamb added mass gives surge,
    /// sway, heave, pitch and yaw (which are then not given).
    pub prolate_spheroid_semi_axes_m: Option<[f64; 2]>,
    pub surge_kg: Option<f64>,
    pub sway_kg: Option<f64>,
    pub heave_kg: Option<f64>,
    pub roll_kg_m2: f64,
    pub pitch_kg_m2: Option<f64>,
    pub yaw_kg_m2: Option<f64>,
    /// The point the diagonal is about, body frame (default the origin).
    pub centre_m: Option<[f64; 3]>,
    /// Drop the added mass's Munk terms in pitch and yaw, as Fossen's REMUS model does.
    #[serde(default)]
    pub zero_munk_terms: bool,
}

/// The hull's planform: stations along the body link's x axis, and its tail stock.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HullSpec {
    pub station_x_m: Vec<f64>,
    pub width_m: Vec<f64>,
    pub height_m: Vec<f64>,
    pub nose_x_m: f64,
    pub tail_stock: Option<TailStockSpec>,
    #[serde(default)]
    #[allow(dead_code)]
    pub assumed: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TailStockSpec {
    pub trailing_edge_x_m: f64,
    pub length_m: f64,
    pub height_m: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HeadSpec {
    pub link: String,
    pub area_m2: f64,
    pub reynolds_length_m: f64,
    pub centroid_m: [f64; 3],
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum RoleSpec {
    Caudal,
    Pectoral,
    Dorsal,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum SideSpec {
    Left,
    Right,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SurfaceSpec {
    pub link: String,
    pub role: RoleSpec,
    pub side: Option<SideSpec>,
    pub area_m2: f64,
    pub centroid_m: [f64; 3],
    pub normal: [f64; 3],
    pub span_axis: [f64; 3],
    pub chord_m: f64,
    pub aspect_ratio: f64,
    pub reynolds_length_m: f64,
    #[serde(default)]
    #[allow(dead_code)]
    pub assumed: Vec<String>,
}
