//! Model files: a TOML file in `models/` names its components and their coefficients.
//!
//! ```toml
//! name = "paper-quasi-steady"
//! description = "..."
//!
//! [[component]]
//! type = "quasi-steady"
//! lift_law = "thin-wing"
//! moment_damping_n_m_s2 = [0.05, 0.5, 0.5]
//!
//! [[component]]
//! type = "hydrostatics"
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;
use tursiops_robot::Vec3;

use crate::error::HydroError;
use crate::force_model::{Composite, Part};
use crate::hull::HullForces;
use crate::hydrostatics::Hydrostatics;
use crate::lighthill::{Lighthill, VirtualMass};
use crate::quasi_steady::{
    DragInflow, HeadVelocity, LiftInflow, LiftLaw, PreparedQuasiSteady, PressureLaw, QuasiSteady,
    WagnerTime,
};
use crate::resistive::Resistive;
use crate::unsteady_foil::{UnsteadyFoil, Wake};
use crate::vehicle::{
    BodyLiftDrag, ControlSurfaceForces, CrossFlowDrag, DampingTimes, LinearDamping,
    PropellerForces, StripRule,
};

/// A parsed model file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Name shown in tables.
    pub name: String,
    /// What the model is and where its numbers come from.
    #[serde(default)]
    pub description: String,
    /// Where calibrated numbers came from (written by `tursiops calibrate`).
    #[serde(default)]
    pub provenance: Option<toml::Table>,
    /// Gait parameters that the model was calibrated with (keys of a gait file); the CLI
    /// uses them as defaults under any gait file or flag.
    #[serde(default)]
    pub gait_defaults: Option<toml::Table>,
    /// The summed components.
    #[serde(default, rename = "component")]
    pub components: Vec<ComponentSpec>,
    #[serde(skip)]
    path: PathBuf,
    /// The file's text as a TOML table, for tools that edit and rewrite it.
    #[serde(skip)]
    raw: toml::Table,
}

/// One component of a model file, selected by its `type` key.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum ComponentSpec {
    /// The paper's quasi-steady hydrofoil model (eqs. 5-33).
    QuasiSteady(QuasiSteadySpec),
    /// Gravity and buoyancy (eqs. 34-39).
    Hydrostatics(HydrostaticsSpec),
    /// Taylor's resistive theory.
    Resistive(ResistiveSpec),
    /// Lighthill's large-amplitude elongated-body theory at the caudal trailing edge.
    Lighthill(LighthillSpec),
    /// Viscous relief of a fraction of the Munk moment.
    MunkRelief(MunkReliefSpec),
    /// Unsteady thin-aerofoil theory (Theodorsen, Garrick) on the caudal and/or pectoral
    /// fins.
    UnsteadyFoil(UnsteadyFoilSpec),
    /// The hull's manoeuvring forces (surge drag along the axis, cross-flow drag by strips,
    /// viscous body lift, the head offset's potential force, the tail stock's lift).
    Hull(HullSpec),
    /// Linear damping from time constants and damping ratios (Fossen 2021, sec. 8.4.2).
    LinearDamping(LinearDampingSpec),
    /// The hull's lift and drag against the angle of attack (Fossen's `forceLiftDrag`).
    BodyLiftDrag(BodyLiftDragSpec),
    /// Cross-flow drag by strips (Hoerner; Fossen's `crossFlowDrag`).
    CrossFlowDrag(CrossFlowDragSpec),
    /// The robot's control surfaces (rudders, stern planes).
    ControlSurfaces(EmptySpec),
    /// The robot's propeller.
    Propeller(EmptySpec),
}

/// Keys of a `type = "linear-damping"` component (see docs/MODEL.md, "A streamlined
/// vehicle").
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearDampingSpec {
    /// Surge time constant, s.
    pub surge_time_constant_s: f64,
    /// Sway time constant, s.
    pub sway_time_constant_s: f64,
    /// Heave time constant, s.
    pub heave_time_constant_s: f64,
    /// Roll damping ratio.
    pub roll_damping_ratio: f64,
    /// Pitch damping ratio.
    pub pitch_damping_ratio: f64,
    /// Yaw time constant, s.
    pub yaw_time_constant_s: f64,
    /// How fast the surge and sway terms fade with speed, `exp(-k U)`, s/m (0: never).
    #[serde(default)]
    pub fade_s_m: f64,
}

/// Keys of a `type = "body-lift-drag"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyLiftDragSpec {
    /// The lifting area as a fraction of length times width.
    pub planform_fraction: f64,
    /// The drag coefficient on the frontal disc at zero incidence.
    pub frontal_drag_coefficient: f64,
    /// Oswald efficiency of the induced drag.
    pub oswald_efficiency: f64,
}

/// Keys of a `type = "cross-flow-drag"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossFlowDragSpec {
    /// Hoerner's two-dimensional cross-flow drag coefficient of the hull's section.
    pub section_drag_coefficient: f64,
    /// Number of strips.
    #[serde(default = "twenty")]
    pub strips: usize,
    /// Where the strips sit: `midpoint` (the integral) or `fossen` (his `n + 1` points).
    #[serde(default = "midpoint")]
    pub rule: StripRuleSpec,
}

fn midpoint() -> StripRuleSpec {
    StripRuleSpec::Midpoint
}

/// A component without keys of its own: it reads the robot's files.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmptySpec {}

impl ComponentSpec {
    /// The component's `type` as a model file spells it.
    #[must_use]
    pub fn type_name(&self) -> &'static str {
        match self {
            ComponentSpec::QuasiSteady(_) => "quasi-steady",
            ComponentSpec::Hydrostatics(_) => "hydrostatics",
            ComponentSpec::Resistive(_) => "resistive",
            ComponentSpec::Lighthill(_) => "lighthill",
            ComponentSpec::MunkRelief(_) => "munk-relief",
            ComponentSpec::UnsteadyFoil(_) => "unsteady-foil",
            ComponentSpec::Hull(_) => "hull",
            ComponentSpec::LinearDamping(_) => "linear-damping",
            ComponentSpec::BodyLiftDrag(_) => "body-lift-drag",
            ComponentSpec::CrossFlowDrag(_) => "cross-flow-drag",
            ComponentSpec::ControlSurfaces(_) => "control-surfaces",
            ComponentSpec::Propeller(_) => "propeller",
        }
    }
}

/// Keys of a `type = "hull"` component (see `docs/MODEL.md`, "The hull").
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullSpec {
    /// Cross-flow drag coefficient of the body strips (Hoerner's cylinder 1.2 times
    /// Allen and Perkins's finite-length factor).
    pub cross_flow_coefficient: f64,
    /// Cross-flow drag coefficient of the head (default: the body's).
    #[serde(default)]
    pub head_cross_flow_coefficient: Option<f64>,
    /// Viscous body lift per radian on d^2 (Hoerner; Prestero 2001).
    pub body_lift_coefficient: f64,
    /// The body lift's centre of pressure, a fraction of the length aft of the nose.
    pub body_lift_centre: f64,
    /// Multiple of the head offset's slender-body potential force (1: the theory).
    pub head_potential_factor: f64,
    /// Multiple of the tail stock's slender-wing lift (1: Jones's theory).
    pub tail_stock_lift_factor: f64,
    /// Multiple of eq. 32's drag law along the body axis (default 1).
    #[serde(default = "one")]
    pub surge_drag_scale: f64,
    /// Number of body strips (default 20).
    #[serde(default = "twenty")]
    pub strips: usize,
}

/// Keys of a `type = "unsteady-foil"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnsteadyFoilSpec {
    /// On the caudal fin (default true).
    #[serde(default = "yes")]
    pub caudal: bool,
    /// On the pectoral fins (default false).
    #[serde(default)]
    pub pectoral: bool,
    /// Leading-edge suction efficiency, 0-1 (default 1: Garrick's full suction).
    #[serde(default = "one")]
    pub leading_edge_suction: f64,
    /// `theodorsen` (default) or `quasi-steady`.
    #[serde(default)]
    pub wake: WakeSpec,
}

/// Keys of a `type = "munk-relief"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MunkReliefSpec {
    /// Fraction of the Munk moment cancelled, in [0, 1].
    pub fraction: f64,
}

/// Keys of a `type = "resistive"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResistiveSpec {
    /// Normal drag coefficient of the fins.
    pub fin_normal_drag_coefficient: f64,
    /// Tangential drag coefficient of the fins.
    pub fin_tangential_drag_coefficient: f64,
    /// Cross-flow drag coefficient of the body strips and the head.
    pub body_cross_flow_coefficient: f64,
    /// Axial friction coefficient of the body.
    pub body_axial_friction_coefficient: f64,
    /// Number of body strips (default 20).
    #[serde(default = "twenty")]
    pub strips: usize,
    /// Resistive forces on the caudal fin (default true).
    #[serde(default = "yes")]
    pub include_caudal: bool,
    /// Resistive forces on the head (default true).
    #[serde(default = "yes")]
    pub include_head: bool,
    /// Cross-flow drag coefficient of the head (default: the body's).
    #[serde(default)]
    pub head_cross_flow_coefficient: Option<f64>,
    /// Multiple of the slender-body normal force of the inclined head (Allen and Perkins
    /// 1951; default 0: off, 1: the theory).
    #[serde(default)]
    pub head_potential_factor: f64,
}

/// Keys of a `type = "lighthill"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LighthillSpec {
    /// Multiplier of the virtual mass (default 1).
    #[serde(default = "one")]
    pub virtual_mass_scale: f64,
    /// `slender-body` (default: pi rho s^2 / 4) or `plate` (the fin's added mass as a
    /// rectangular plate of its aspect ratio, spread over its chord).
    #[serde(default)]
    pub virtual_mass: VirtualMassSpec,
    /// Include the `-d/dt int m w n ds` term along the fin, the fin's added-mass
    /// reaction (default false).
    #[serde(default)]
    pub added_mass_term: bool,
}

fn twenty() -> usize {
    20
}

fn yes() -> bool {
    true
}

/// Keys of a `type = "quasi-steady"` component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuasiSteadySpec {
    /// `plate` (default), `thin-wing`, `flat-plate` or `paper-eq5`.
    #[serde(default)]
    pub lift_law: LiftLawSpec,
    /// `chordwise` (default) or `full` (paper literal).
    #[serde(default)]
    pub lift_inflow: LiftInflowSpec,
    /// The fins' drag inflow: `full` (default, eqs. 6 and 19 as printed) or `chordwise`
    /// (the spanwise part removed, strip theory's independence principle).
    #[serde(default)]
    pub drag_inflow: DragInflowSpec,
    /// `cosine` (default), `sign` (paper literal) or `off`.
    #[serde(default)]
    pub pressure_law: PressureLawSpec,
    /// `semichords` (default), `paper`, `off` or `theodorsen`.
    #[serde(default)]
    pub wagner_time: WagnerTimeSpec,
    /// `local` (default) or `body` (paper literal).
    #[serde(default)]
    pub head_velocity: HeadVelocitySpec,
    /// K_D of eq. 33 about x, y, z, N m s^2.
    pub moment_damping_n_m_s2: [f64; 3],
    /// Multiplier of the drag law (1 = paper).
    #[serde(default = "one")]
    pub drag_scale: f64,
    /// Oswald efficiency of the fins' induced drag; 0 (default, the paper) leaves it out.
    #[serde(default)]
    pub induced_drag_efficiency: f64,
    /// Broadside normal-force coefficient of the `plate` law (default 1.17, Hoerner).
    #[serde(default = "broadside")]
    pub normal_force_coefficient: f64,
    /// Leading-edge suction efficiency of the `plate` law, 0-1 (default 1).
    #[serde(default = "one")]
    pub leading_edge_suction: f64,
    /// Rotational circulation of the `plate` law's fins (default false): the circulatory
    /// normal force sees the normal velocity at the three-quarter-chord point.
    #[serde(default)]
    pub rotational_circulation: bool,
    /// The pectoral fins' added mass (default false): the apparent-mass force and couples
    /// of a rectangular plate (DNV-RP-C205), from the fins' accelerations.
    #[serde(default)]
    pub fin_added_mass: bool,
    /// The head's and body's drag of eqs. 27-32, turned along their velocities (default
    /// true, the paper); false when a `hull` component owns the hull's forces.
    #[serde(default = "yes")]
    pub head_and_body_drag: bool,
    /// Blade elements along each fin's span, 1 to 10000 (default 1: the whole fin at its
    /// centroid, as the paper).
    #[serde(default = "single")]
    pub blade_elements: usize,
    /// Skin friction coefficient of a fin's faces against the spanwise flow (default 0).
    #[serde(default)]
    pub skin_friction_coefficient: f64,
    /// Whether the caudal fin gets these forces (default true); false when another
    /// component owns the fluke.
    #[serde(default = "yes")]
    pub include_caudal: bool,
}

fn single() -> usize {
    1
}

fn broadside() -> f64 {
    QuasiSteady::default().normal_force_coefficient
}

/// Keys of a `type = "hydrostatics"` component (none yet; the mass and volume come from
/// the robot).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticsSpec {}

fn one() -> f64 {
    1.0
}

macro_rules! choice {
    ($name:ident => $target:ident { $($key:literal => $variant:ident),+ $(,)? }) => {
        #[doc = concat!("File spelling of [`", stringify!($target), "`].")]
        #[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
        #[allow(missing_docs)]
        pub enum $name {
            #[default]
            $( #[serde(rename = $key)] $variant, )+
        }
        impl From<$name> for $target {
            fn from(s: $name) -> $target {
                match s { $( $name::$variant => $target::$variant, )+ }
            }
        }
    };
}

choice!(LiftLawSpec => LiftLaw { "plate" => Plate, "thin-wing" => ThinWing, "flat-plate" => FlatPlate, "paper-eq5" => PaperEq5 });
choice!(LiftInflowSpec => LiftInflow { "chordwise" => Chordwise, "full" => Full });
choice!(DragInflowSpec => DragInflow { "full" => Full, "chordwise" => Chordwise });
choice!(PressureLawSpec => PressureLaw { "cosine" => Cosine, "sign" => Sign, "off" => Off });
choice!(WagnerTimeSpec => WagnerTime { "semichords" => Semichords, "paper" => Paper, "off" => Off, "theodorsen" => Theodorsen });
choice!(VirtualMassSpec => VirtualMass { "slender-body" => SlenderBody, "plate" => Plate });
choice!(WakeSpec => Wake { "theodorsen" => Theodorsen, "quasi-steady" => QuasiSteady });
choice!(HeadVelocitySpec => HeadVelocity { "local" => Local, "body" => Body });
choice!(StripRuleSpec => StripRule { "midpoint" => Midpoint, "fossen" => Fossen });

impl ModelSpec {
    /// Parses a model file's text; `path` labels errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<ModelSpec, HydroError> {
        let parse_error = |e: toml::de::Error| HydroError::Parse {
            path: path.to_path_buf(),
            message: tursiops_robot::toml_message(Some(text), &e),
        };
        let raw: toml::Table = toml::from_str(text).map_err(parse_error)?;
        let mut spec: ModelSpec = toml::from_str(text).map_err(parse_error)?;
        spec.path = path.to_path_buf();
        spec.raw = raw;
        spec.check_components()?;
        Ok(spec)
    }

    /// The most components a model file may have.
    pub const MAX_COMPONENTS: usize = 32;

    /// A model file's name (printable) and components: at least one, at most [`ModelSpec::MAX_COMPONENTS`], and
    /// each type but `resistive` (which may cover different elements twice) at most once:
    /// a second one would count the same forces twice.
    fn check_components(&self) -> Result<(), HydroError> {
        // The name is printed in every result: no control character may drive the terminal.
        if self.name.is_empty() || self.name.chars().any(char::is_control) {
            return Err(self.invalid_text(
                "name",
                &format!("{:?}", self.name),
                "must be non-empty, without control characters",
            ));
        }
        let n = self.components.len();
        if n == 0 {
            return Err(self.invalid_text(
                "component",
                "none",
                "a model file needs at least one [[component]] (`--model none` runs without fluid forces)",
            ));
        }
        if n > Self::MAX_COMPONENTS {
            return Err(self.invalid_text(
                "component",
                &n.to_string(),
                &format!("at most {} components", Self::MAX_COMPONENTS),
            ));
        }
        for (j, c) in self.components.iter().enumerate() {
            let name = c.type_name();
            if name == "resistive" {
                continue;
            }
            if let Some(i) = self.components[..j]
                .iter()
                .position(|e| e.type_name() == name)
            {
                return Err(self.invalid_text(
                    &format!("component[{j}].type"),
                    name,
                    &format!("component[{i}] is already `{name}`: a second one would count its forces twice"),
                ));
            }
        }
        Ok(())
    }

    fn invalid_text(&self, key: &str, value: &str, reason: &str) -> HydroError {
        HydroError::InvalidValue {
            path: self.path.clone(),
            key: key.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    /// Reads and parses a model file.
    pub fn load(path: impl AsRef<Path>) -> Result<ModelSpec, HydroError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| HydroError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        ModelSpec::from_toml(&text, path)
    }

    /// The compiled-in paper model (`models/paper-quasi-steady.toml`).
    pub fn paper() -> Result<ModelSpec, HydroError> {
        ModelSpec::from_toml(
            crate::PAPER_MODEL,
            Path::new("models/paper-quasi-steady.toml"),
        )
    }

    /// No forces at all (`--model none`).
    #[must_use]
    pub fn none() -> ModelSpec {
        ModelSpec {
            name: "none".into(),
            description: "no fluid forces: a coasting Kirchhoff body".into(),
            provenance: None,
            gait_defaults: None,
            components: Vec::new(),
            path: PathBuf::from("none"),
            raw: toml::Table::new(),
        }
    }

    /// The file as a TOML table (what `calibrate` edits and writes back).
    #[must_use]
    pub fn table(&self) -> &toml::Table {
        &self.raw
    }

    /// Parses a model from a TOML table (as edited from [`ModelSpec::table`]).
    pub fn from_table(table: &toml::Table, path: &Path) -> Result<ModelSpec, HydroError> {
        let text = toml::to_string(table).map_err(|e| HydroError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        ModelSpec::from_toml(&text, path)
    }

    /// The file this spec came from.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The quasi-steady parameters of the first quasi-steady component, if any.
    #[must_use]
    pub fn quasi_steady(&self) -> Option<QuasiSteady> {
        self.components.iter().find_map(|c| match c {
            ComponentSpec::QuasiSteady(q) => Some(q.to_model()),
            _ => None,
        })
    }

    /// Validates every coefficient and builds the summed model for `robot` (the
    /// hydrostatic weight uses its composite mass).
    pub fn build(&self, robot: &tursiops_robot::Robot) -> Result<Composite, HydroError> {
        self.build_parts(robot.rigid_body().mass_kg, Some(robot))
    }

    /// Validates every coefficient and builds the summed model for a robot of `mass_kg`.
    pub fn build_for_mass(&self, mass_kg: f64) -> Result<Composite, HydroError> {
        self.build_parts(mass_kg, None)
    }

    fn build_parts(
        &self,
        mass_kg: f64,
        robot: Option<&tursiops_robot::Robot>,
    ) -> Result<Composite, HydroError> {
        let mut parts: Vec<Part> = Vec::with_capacity(self.components.len());
        for (i, c) in self.components.iter().enumerate() {
            match c {
                ComponentSpec::QuasiSteady(q) => {
                    for (axis, v) in ["x", "y", "z"].iter().zip(q.moment_damping_n_m_s2) {
                        if !(v.is_finite() && v >= 0.0) {
                            return Err(self.invalid(
                                &format!("component[{i}].moment_damping_n_m_s2.{axis}"),
                                v,
                                "must be finite and not negative",
                            ));
                        }
                    }
                    if !(q.drag_scale.is_finite() && q.drag_scale >= 0.0) {
                        return Err(self.invalid(
                            &format!("component[{i}].drag_scale"),
                            q.drag_scale,
                            "must be finite and not negative",
                        ));
                    }
                    if !(q.induced_drag_efficiency.is_finite() && q.induced_drag_efficiency >= 0.0)
                    {
                        return Err(self.invalid(
                            &format!("component[{i}].induced_drag_efficiency"),
                            q.induced_drag_efficiency,
                            "must be finite and not negative",
                        ));
                    }
                    if !(q.normal_force_coefficient.is_finite()
                        && q.normal_force_coefficient >= 0.0)
                    {
                        return Err(self.invalid(
                            &format!("component[{i}].normal_force_coefficient"),
                            q.normal_force_coefficient,
                            "must be finite and not negative",
                        ));
                    }
                    self.non_negative(
                        i,
                        &[("skin_friction_coefficient", q.skin_friction_coefficient)],
                    )?;
                    if q.blade_elements == 0 || q.blade_elements > 10_000 {
                        return Err(self.invalid(
                            &format!("component[{i}].blade_elements"),
                            q.blade_elements as f64,
                            "must be between 1 and 10000",
                        ));
                    }
                    if !(0.0..=1.0).contains(&q.leading_edge_suction) {
                        return Err(self.invalid(
                            &format!("component[{i}].leading_edge_suction"),
                            q.leading_edge_suction,
                            "must be between 0 and 1",
                        ));
                    }
                    let model = q.to_model();
                    parts.push(Part::QuasiSteady(match robot {
                        Some(robot) => model.prepared_for(robot),
                        None => PreparedQuasiSteady::unprepared(model),
                    }));
                }
                ComponentSpec::Resistive(r) => {
                    self.non_negative(
                        i,
                        &[
                            ("fin_normal_drag_coefficient", r.fin_normal_drag_coefficient),
                            (
                                "fin_tangential_drag_coefficient",
                                r.fin_tangential_drag_coefficient,
                            ),
                            ("body_cross_flow_coefficient", r.body_cross_flow_coefficient),
                            (
                                "body_axial_friction_coefficient",
                                r.body_axial_friction_coefficient,
                            ),
                            (
                                "head_cross_flow_coefficient",
                                r.head_cross_flow_coefficient.unwrap_or(0.0),
                            ),
                            ("head_potential_factor", r.head_potential_factor),
                        ],
                    )?;
                    self.strip_count(i, r.strips)?;
                    let mut resistive = Resistive {
                        fin_normal: r.fin_normal_drag_coefficient,
                        fin_tangential: r.fin_tangential_drag_coefficient,
                        body_cross_flow: r.body_cross_flow_coefficient,
                        body_axial: r.body_axial_friction_coefficient,
                        strips: r.strips,
                        include_caudal: r.include_caudal,
                        include_head: r.include_head,
                        head_cross_flow: r
                            .head_cross_flow_coefficient
                            .unwrap_or(r.body_cross_flow_coefficient),
                        head_potential: r.head_potential_factor,
                        strip_geometry: Vec::new(),
                        strip_moments: Vec::new(),
                    };
                    if let Some(robot) = robot {
                        resistive.prepare(robot);
                    }
                    parts.push(Part::Resistive(resistive));
                }
                ComponentSpec::Lighthill(l) => {
                    if !(l.virtual_mass_scale.is_finite() && l.virtual_mass_scale >= 0.0) {
                        return Err(self.invalid(
                            &format!("component[{i}].virtual_mass_scale"),
                            l.virtual_mass_scale,
                            "must be finite and not negative",
                        ));
                    }
                    parts.push(Part::Other(Box::new(Lighthill {
                        virtual_mass_scale: l.virtual_mass_scale,
                        virtual_mass: l.virtual_mass.into(),
                        added_mass_term: l.added_mass_term,
                    })));
                }
                ComponentSpec::MunkRelief(m) => {
                    if !(m.fraction.is_finite() && (0.0..=1.0).contains(&m.fraction)) {
                        return Err(self.invalid(
                            &format!("component[{i}].fraction"),
                            m.fraction,
                            "must be between 0 and 1",
                        ));
                    }
                    parts.push(Part::Other(Box::new(crate::munk::MunkRelief {
                        fraction: m.fraction,
                    })));
                }
                ComponentSpec::UnsteadyFoil(u) => {
                    if !(0.0..=1.0).contains(&u.leading_edge_suction) {
                        return Err(self.invalid(
                            &format!("component[{i}].leading_edge_suction"),
                            u.leading_edge_suction,
                            "must be between 0 and 1",
                        ));
                    }
                    parts.push(Part::Other(Box::new(UnsteadyFoil {
                        caudal: u.caudal,
                        pectoral: u.pectoral,
                        leading_edge_suction: u.leading_edge_suction,
                        wake: u.wake.into(),
                    })));
                }
                ComponentSpec::Hull(h) => {
                    self.non_negative(
                        i,
                        &[
                            ("cross_flow_coefficient", h.cross_flow_coefficient),
                            (
                                "head_cross_flow_coefficient",
                                h.head_cross_flow_coefficient.unwrap_or(0.0),
                            ),
                            ("body_lift_coefficient", h.body_lift_coefficient),
                            ("head_potential_factor", h.head_potential_factor),
                            ("tail_stock_lift_factor", h.tail_stock_lift_factor),
                            ("surge_drag_scale", h.surge_drag_scale),
                        ],
                    )?;
                    if !(0.0..=1.0).contains(&h.body_lift_centre) {
                        return Err(self.invalid(
                            &format!("component[{i}].body_lift_centre"),
                            h.body_lift_centre,
                            "must be between 0 (the nose) and 1 (the tail)",
                        ));
                    }
                    self.strip_count(i, h.strips)?;
                    let mut hull = HullForces {
                        head_cross_flow: h
                            .head_cross_flow_coefficient
                            .unwrap_or(h.cross_flow_coefficient),
                        body_lift: h.body_lift_coefficient,
                        body_lift_centre: h.body_lift_centre,
                        head_potential: h.head_potential_factor,
                        tail_stock_lift: h.tail_stock_lift_factor,
                        surge_drag_scale: h.surge_drag_scale,
                        strips: h.strips,
                        ..HullForces::default()
                    };
                    if let Some(robot) = robot {
                        hull.prepare(robot);
                    }
                    parts.push(Part::Hull(hull));
                }
                ComponentSpec::Hydrostatics(_) => {
                    if !(mass_kg.is_finite() && mass_kg >= 0.0) {
                        return Err(self.invalid(
                            "mass_kg",
                            mass_kg,
                            "must be finite and not negative",
                        ));
                    }
                    parts.push(Part::Hydrostatics(Hydrostatics { mass_kg }));
                }
                ComponentSpec::LinearDamping(d) => {
                    let robot = self.robot_for(i, robot)?;
                    for (key, t) in [
                        ("surge_time_constant_s", d.surge_time_constant_s),
                        ("sway_time_constant_s", d.sway_time_constant_s),
                        ("heave_time_constant_s", d.heave_time_constant_s),
                        ("yaw_time_constant_s", d.yaw_time_constant_s),
                    ] {
                        if !(t.is_finite() && t > 0.0) {
                            return Err(self.invalid(
                                &format!("component[{i}].{key}"),
                                t,
                                "must be finite and positive",
                            ));
                        }
                    }
                    self.non_negative(
                        i,
                        &[
                            ("roll_damping_ratio", d.roll_damping_ratio),
                            ("pitch_damping_ratio", d.pitch_damping_ratio),
                            ("fade_s_m", d.fade_s_m),
                        ],
                    )?;
                    let times = DampingTimes {
                        translation_s: [
                            d.surge_time_constant_s,
                            d.sway_time_constant_s,
                            d.heave_time_constant_s,
                        ],
                        roll_pitch_ratio: [d.roll_damping_ratio, d.pitch_damping_ratio],
                        yaw_s: d.yaw_time_constant_s,
                        fade_s_m: d.fade_s_m,
                    };
                    let damping = LinearDamping::for_robot(robot, times).ok_or_else(|| {
                        self.invalid(
                            &format!("component[{i}].roll_damping_ratio"),
                            d.roll_damping_ratio,
                            "roll and pitch ratios need the centre of buoyancy above the centre of mass (a restoring moment); set them to 0",
                        )
                    })?;
                    parts.push(Part::Other(Box::new(damping)));
                }
                ComponentSpec::BodyLiftDrag(b) => {
                    let robot = self.robot_for(i, robot)?;
                    self.non_negative(
                        i,
                        &[
                            ("planform_fraction", b.planform_fraction),
                            ("frontal_drag_coefficient", b.frontal_drag_coefficient),
                        ],
                    )?;
                    if b.planform_fraction <= 0.0 {
                        return Err(self.invalid(
                            &format!("component[{i}].planform_fraction"),
                            b.planform_fraction,
                            "must be positive",
                        ));
                    }
                    if !(b.oswald_efficiency.is_finite() && b.oswald_efficiency > 0.0) {
                        return Err(self.invalid(
                            &format!("component[{i}].oswald_efficiency"),
                            b.oswald_efficiency,
                            "must be finite and positive",
                        ));
                    }
                    parts.push(Part::Other(Box::new(BodyLiftDrag::for_robot(
                        robot,
                        b.planform_fraction,
                        b.frontal_drag_coefficient,
                        b.oswald_efficiency,
                    ))));
                }
                ComponentSpec::CrossFlowDrag(c) => {
                    let robot = self.robot_for(i, robot)?;
                    self.non_negative(
                        i,
                        &[("section_drag_coefficient", c.section_drag_coefficient)],
                    )?;
                    self.strip_count(i, c.strips)?;
                    let body = robot.body();
                    parts.push(Part::Other(Box::new(CrossFlowDrag {
                        length_m: body.length_m,
                        height_m: body.height_m,
                        section_drag_coefficient: c.section_drag_coefficient,
                        strips: c.strips,
                        rule: c.rule.into(),
                        centre_m: body.centre_of_buoyancy_m,
                    })));
                }
                ComponentSpec::ControlSurfaces(_) => {
                    parts.push(Part::Other(Box::new(ControlSurfaceForces)));
                }
                ComponentSpec::Propeller(_) => {
                    parts.push(Part::Other(Box::new(PropellerForces)));
                }
            }
        }
        Ok(Composite::from_parts(self.name.clone(), parts))
    }

    /// The robot a component reads its geometry from, or an error for a model built
    /// for a mass alone.
    fn robot_for<'r>(
        &self,
        i: usize,
        robot: Option<&'r tursiops_robot::Robot>,
    ) -> Result<&'r tursiops_robot::Robot, HydroError> {
        robot.ok_or_else(|| HydroError::InvalidValue {
            path: self.path.clone(),
            key: format!("component[{i}].type"),
            value: format!("{:?}", self.components[i].type_name()),
            reason: "this component reads the robot's geometry: build the model for a robot".into(),
        })
    }

    /// Each `(key, value)` of component `i` finite and not negative.
    fn non_negative(&self, i: usize, values: &[(&str, f64)]) -> Result<(), HydroError> {
        for &(key, v) in values {
            if !(v.is_finite() && v >= 0.0) {
                return Err(self.invalid(
                    &format!("component[{i}].{key}"),
                    v,
                    "must be finite and not negative",
                ));
            }
        }
        Ok(())
    }

    /// Component `i`'s number of strips, 1 to 10000.
    fn strip_count(&self, i: usize, strips: usize) -> Result<(), HydroError> {
        if strips == 0 || strips > 10_000 {
            return Err(self.invalid(
                &format!("component[{i}].strips"),
                strips as f64,
                "must be between 1 and 10000",
            ));
        }
        Ok(())
    }

    fn invalid(&self, key: &str, v: f64, reason: &str) -> HydroError {
        HydroError::InvalidValue {
            path: self.path.clone(),
            key: key.to_string(),
            value: tursiops_robot::shown_number(v),
            reason: reason.to_string(),
        }
    }
}

impl QuasiSteadySpec {
    fn to_model(&self) -> QuasiSteady {
        QuasiSteady {
            lift_law: self.lift_law.into(),
            lift_inflow: self.lift_inflow.into(),
            drag_inflow: self.drag_inflow.into(),
            pressure_law: self.pressure_law.into(),
            wagner_time: self.wagner_time.into(),
            head_velocity: self.head_velocity.into(),
            moment_damping_n_m_s2: Vec3::from(self.moment_damping_n_m_s2),
            drag_scale: self.drag_scale,
            induced_drag_efficiency: self.induced_drag_efficiency,
            normal_force_coefficient: self.normal_force_coefficient,
            leading_edge_suction: self.leading_edge_suction,
            rotational_circulation: self.rotational_circulation,
            fin_added_mass: self.fin_added_mass,
            head_and_body_drag: self.head_and_body_drag,
            blade_elements: self.blade_elements,
            skin_friction_coefficient: self.skin_friction_coefficient,
            include_caudal: self.include_caudal,
        }
    }
}
