//! The parameters a calibration can fit: each knows its name, unit, search bounds,
//! physical range (with its source) and where it lives in a model file.

use std::fmt;
use std::str::FromStr;

use tursiops::Error;
use tursiops::gait::GaitParams;

/// A free parameter of a calibration.
///
/// ```
/// use tursiops_calibrate::{Parameter, Unit};
/// let p: Parameter = "caudal_amplitude_deg".parse()?;
/// assert_eq!(p, Parameter::CaudalAmplitude);
/// assert_eq!(p.unit(), Unit::Degree);
/// let [lo, hi] = p.physical_range();
/// assert!(lo < hi);
/// # Ok::<(), tursiops::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Parameter {
    /// The caudal fin's beat frequency.
    CaudalFrequency,
    /// The caudal fin's beat amplitude.
    CaudalAmplitude,
    /// The inner pectoral fin's flap amplitude (Patterns I, IV).
    FlapAmplitude,
    /// The inner pectoral fin's swing amplitude (Pattern II).
    SwingAmplitude,
    /// The outer fin's amplitude as a fraction of the inner fin's.
    OuterAmplitudeRatio,
    /// The outer fin's phase behind the inner fin.
    PectoralPhase,
    /// The swing joint's offset about the fins' posture.
    SwingBias,
    /// The swing angle both pectoral fins hold or oscillate about.
    PectoralPosture,
    /// The quasi-steady model's quadratic yaw damping K_D (eq. 37).
    MomentDampingYaw,
    /// A factor on eq. 32's empirical fin drag law.
    DragScale,
    /// The Oswald efficiency of the fins' induced drag.
    InducedDragEfficiency,
    /// The plate law's broadside normal-force coefficient C_N90.
    NormalForceCoefficient,
    /// The fraction of thin-aerofoil leading-edge suction the fins keep.
    LeadingEdgeSuction,
    /// The body strips' cross-flow drag coefficient.
    CrossFlowCoefficient,
    /// The resistive fins' normal drag coefficient.
    FinNormalDragCoefficient,
    /// The resistive fins' tangential (skin-friction) drag coefficient.
    FinTangentialDragCoefficient,
    /// The body's axial skin-friction coefficient on its wetted area.
    BodyAxialFrictionCoefficient,
    /// The head strips' cross-flow drag coefficient.
    HeadCrossFlowCoefficient,
    /// The yawed head's potential normal force as a multiple of slender-body theory's.
    HeadPotentialFactor,
    /// The fraction of the Munk moment viscous effects relieve.
    MunkReliefFraction,
    /// The fluke wake's virtual mass as a multiple of slender-body theory's.
    VirtualMassScale,
    /// The hull's viscous body lift per radian on d^2.
    BodyLiftCoefficient,
    /// The body lift's centre of pressure, a fraction of the length from the nose.
    BodyLiftCentre,
    /// The tail stock's lift as a multiple of Jones's slender-wing theory.
    TailStockLiftFactor,
    /// The head offset's potential force as a multiple of slender-body theory's (the
    /// hull component's `head_potential_factor`).
    HeadOffsetFactor,
}

/// The unit a parameter is written in, in the model file and on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unit {
    /// Hz.
    Hertz,
    /// Degrees.
    Degree,
    /// A pure number.
    Dimensionless,
    /// N m s^2 (a quadratic moment damping).
    NewtonMetreSecondSquared,
}

impl Unit {
    /// The unit's symbol (empty for a pure number).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Hertz => "Hz",
            Unit::Degree => "deg",
            Unit::Dimensionless => "",
            Unit::NewtonMetreSecondSquared => "N m s^2",
        }
    }
}

/// A force-model component of a model file (`[[component]] type = ...`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Component {
    /// `quasi-steady`: the paper's fin hydrofoil model.
    QuasiSteady,
    /// `resistive`: Taylor's resistive strips.
    Resistive,
    /// `munk-relief`: the viscous relief of the Munk moment.
    MunkRelief,
    /// `lighthill`: Lighthill's elongated-body wake.
    Lighthill,
    /// `hull`: the hull's manoeuvring forces.
    Hull,
}

impl Component {
    /// The component's `type` in a model file.
    #[must_use]
    pub fn type_name(self) -> &'static str {
        match self {
            Component::QuasiSteady => "quasi-steady",
            Component::Resistive => "resistive",
            Component::MunkRelief => "munk-relief",
            Component::Lighthill => "lighthill",
            Component::Hull => "hull",
        }
    }
}

/// Where a parameter lives in a model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Location {
    /// A key of the model file's `[gait_defaults]` (the gait the paper leaves out).
    GaitDefault(&'static str),
    /// A key of the first component of a kind; `index` picks an element of an
    /// array-valued key.
    Component {
        /// The component.
        component: Component,
        /// The key in its table.
        key: &'static str,
        /// The element of an array-valued key.
        index: Option<usize>,
    },
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::GaitDefault(key) => write!(f, "gait_defaults.{key}"),
            Location::Component {
                component,
                key,
                index,
            } => {
                write!(f, "[[component]] {} {key}", component.type_name())?;
                match index {
                    Some(i) => write!(f, "[{i}]"),
                    None => Ok(()),
                }
            }
        }
    }
}

struct Info {
    name: &'static str,
    unit: Unit,
    location: Location,
    lower: f64,
    upper: f64,
    physical_range: [f64; 2],
    source: &'static str,
}

impl Parameter {
    /// Every parameter, in the order `calibrate --help` lists them.
    pub const ALL: [Parameter; 25] = [
        Parameter::CaudalFrequency,
        Parameter::CaudalAmplitude,
        Parameter::FlapAmplitude,
        Parameter::SwingAmplitude,
        Parameter::OuterAmplitudeRatio,
        Parameter::PectoralPhase,
        Parameter::SwingBias,
        Parameter::PectoralPosture,
        Parameter::MomentDampingYaw,
        Parameter::DragScale,
        Parameter::InducedDragEfficiency,
        Parameter::NormalForceCoefficient,
        Parameter::LeadingEdgeSuction,
        Parameter::CrossFlowCoefficient,
        Parameter::FinNormalDragCoefficient,
        Parameter::FinTangentialDragCoefficient,
        Parameter::BodyAxialFrictionCoefficient,
        Parameter::HeadCrossFlowCoefficient,
        Parameter::HeadPotentialFactor,
        Parameter::MunkReliefFraction,
        Parameter::VirtualMassScale,
        Parameter::BodyLiftCoefficient,
        Parameter::BodyLiftCentre,
        Parameter::TailStockLiftFactor,
        Parameter::HeadOffsetFactor,
    ];

    fn info(self) -> Info {
        match self {
            Parameter::CaudalFrequency => Info {
                name: "caudal_frequency_hz",
                unit: Unit::Hertz,
                location: Location::GaitDefault("caudal_frequency_hz"),
                lower: 0.1,
                upper: 5.0,
                physical_range: [0.3, 3.0],
                source: "robotic dolphins and fish beat their tails at 0.3-3 Hz; the paper gives no value",
            },
            Parameter::CaudalAmplitude => Info {
                name: "caudal_amplitude_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("caudal_amplitude_deg"),
                lower: 1.0,
                upper: 45.0,
                physical_range: [1.0, 45.0],
                source: "the caudal joint's limit in robots/dolphin.urdf (assumed +-45 deg; the paper gives no amplitude)",
            },
            Parameter::FlapAmplitude => Info {
                name: "flap_amplitude_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("flap_amplitude_deg"),
                lower: 0.0,
                upper: 60.0,
                physical_range: [0.0, 60.0],
                source: "the flap joint's limit in robots/dolphin.urdf (assumed +-60 deg; the paper gives no amplitude)",
            },
            Parameter::SwingAmplitude => Info {
                name: "swing_amplitude_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("swing_amplitude_deg"),
                lower: 0.0,
                upper: 60.0,
                physical_range: [0.0, 60.0],
                source: "the swing joint's room about the upright posture within its +-150 deg (robots/dolphin.urdf, assumed)",
            },
            Parameter::OuterAmplitudeRatio => Info {
                name: "outer_amplitude_ratio",
                unit: Unit::Dimensionless,
                location: Location::GaitDefault("outer_amplitude_ratio"),
                lower: 0.0,
                upper: 1.0,
                physical_range: [0.0, 1.0],
                source: "by definition: the outer fin beats at most as widely as the inner one",
            },
            Parameter::PectoralPhase => Info {
                name: "pectoral_phase_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("pectoral_phase_deg"),
                lower: -360.0,
                upper: 360.0,
                physical_range: [-360.0, 360.0],
                source: "one turn either way",
            },
            Parameter::SwingBias => Info {
                name: "swing_bias_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("swing_bias_deg"),
                lower: -50.0,
                upper: 50.0,
                physical_range: [-50.0, 50.0],
                source: "the swing joint's room about its posture (robots/dolphin.urdf, assumed)",
            },
            Parameter::PectoralPosture => Info {
                name: "pectoral_posture_deg",
                unit: Unit::Degree,
                location: Location::GaitDefault("pectoral_posture_deg"),
                lower: 0.0,
                upper: 90.0,
                physical_range: [0.0, 90.0],
                source: "level (0) to upright (90 deg, the paper's eq. 22)",
            },
            Parameter::MomentDampingYaw => Info {
                name: "moment_damping_yaw",
                unit: Unit::NewtonMetreSecondSquared,
                location: Location::Component {
                    component: Component::QuasiSteady,
                    key: "moment_damping_n_m_s2",
                    index: Some(2),
                },
                lower: 0.0,
                upper: 50.0,
                physical_range: [0.0, 1.6],
                source: "at most the hull strips' own quadratic yaw damping, 1/2 rho C_cf integral of h |x|^3 dx = 1.6 N m s^2 (docs/MODEL.md)",
            },
            Parameter::DragScale => Info {
                name: "drag_scale",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::QuasiSteady,
                    key: "drag_scale",
                    index: None,
                },
                lower: 0.05,
                upper: 20.0,
                physical_range: [0.5, 2.0],
                source: "a factor of two either way on eq. 32's empirical law, whose source the paper does not state",
            },
            Parameter::InducedDragEfficiency => Info {
                name: "induced_drag_efficiency",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::QuasiSteady,
                    key: "induced_drag_efficiency",
                    index: None,
                },
                lower: 0.05,
                upper: 2.0,
                physical_range: [0.5, 2.0],
                source: "Oswald efficiency: 0.5-1 for a free low-aspect-ratio wing, up to 2 for a fin on a reflection plane (lifting-line theory)",
            },
            Parameter::NormalForceCoefficient => Info {
                name: "normal_force_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::QuasiSteady,
                    key: "normal_force_coefficient",
                    index: None,
                },
                lower: 1.1,
                upper: 2.0,
                physical_range: [1.1, 2.0],
                source: "a plate broadside: 1.17-1.2 at aspect ratio 1-5, 2.0 in two dimensions (Hoerner, Fluid-Dynamic Drag, 1965, ch. 3)",
            },
            Parameter::LeadingEdgeSuction => Info {
                name: "leading_edge_suction",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::QuasiSteady,
                    key: "leading_edge_suction",
                    index: None,
                },
                lower: 0.0,
                upper: 1.0,
                physical_range: [0.0, 1.0],
                source: "by definition: 0 for a sharp edge, 1 for fully attached flow (thin-aerofoil theory)",
            },
            // Cross-flow drag coefficients of bluff sections lie within 0-2 (Hoerner 1965: a
            // circular cylinder about 1.2, a flat plate broadside 2.0); a wider bound let a fit
            // put 18.6 on the head, fitting numbers with an unphysical force.
            Parameter::CrossFlowCoefficient => Info {
                name: "cross_flow_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "body_cross_flow_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 2.0,
                physical_range: [0.6, 1.2],
                source: "a circular cylinder's 1.2 (subcritical), times Allen and Perkins's finite-length factor 0.5-1 (NACA Report 1048, 1951)",
            },
            Parameter::FinNormalDragCoefficient => Info {
                name: "fin_normal_drag_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "fin_normal_drag_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 5.0,
                physical_range: [1.1, 2.0],
                source: "a plate broadside: 1.17-1.2 at aspect ratio 1-5, 2.0 in two dimensions (Hoerner 1965)",
            },
            // Skin friction of a fin along its own plane (Hoerner 1965: a smooth plate at
            // Re ~ 1e5, 0.004-0.01 per side) and of the body along its axis, on the wetted area;
            // bounded well above turbulent friction so that a fit cannot hide a pressure drag.
            Parameter::FinTangentialDragCoefficient => Info {
                name: "fin_tangential_drag_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "fin_tangential_drag_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 0.2,
                physical_range: [0.004, 0.02],
                source: "skin friction of a smooth plate at Re ~ 1e5, 0.004-0.01 per side (Hoerner 1965)",
            },
            Parameter::BodyAxialFrictionCoefficient => Info {
                name: "body_axial_friction_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "body_axial_friction_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 0.05,
                physical_range: [0.0, 0.01],
                source: "at most the ITTC-1957 friction line at the body's Re of 2e5 (0.0069) and some",
            },
            // Cross-flow drag coefficients of bluff sections lie within 0-2 (Hoerner 1965: a
            // circular cylinder about 1.2, a flat plate broadside 2.0); a wider bound let a fit
            // put 18.6 on the head, fitting numbers with an unphysical force.
            Parameter::HeadCrossFlowCoefficient => Info {
                name: "head_cross_flow_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "head_cross_flow_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 2.0,
                physical_range: [0.6, 1.2],
                source: "as the body's: a cylinder's 1.2 times Allen and Perkins's finite-length factor (Hoerner 1965; NACA Report 1048)",
            },
            // Allen and Perkins's potential normal force of the inclined head, as a multiple of
            // slender-body theory's (1).
            Parameter::HeadPotentialFactor => Info {
                name: "head_potential_factor",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Resistive,
                    key: "head_potential_factor",
                    index: None,
                },
                lower: 0.0,
                upper: 2.0,
                physical_range: [0.5, 1.0],
                source: "the fraction of slender-body theory's potential force a real forebody keeps ((k2 - k1), Allen and Perkins 1951)",
            },
            Parameter::MunkReliefFraction => Info {
                name: "munk_relief_fraction",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::MunkRelief,
                    key: "fraction",
                    index: None,
                },
                lower: 0.0,
                upper: 1.0,
                physical_range: [0.0, 0.5],
                source: "viscous relief of the Munk moment on real hulls (Fossen 2011, sec. 6.4)",
            },
            Parameter::VirtualMassScale => Info {
                name: "virtual_mass_scale",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Lighthill,
                    key: "virtual_mass_scale",
                    index: None,
                },
                lower: 0.0,
                upper: 5.0,
                physical_range: [0.54, 1.0],
                source: "from the fluke's two-dimensional section, 2 c / s, to slender-body theory, 1 (docs/MODEL.md)",
            },
            Parameter::BodyLiftCoefficient => Info {
                name: "body_lift_coefficient",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Hull,
                    key: "body_lift_coefficient",
                    index: None,
                },
                lower: 0.0,
                upper: 3.0,
                physical_range: [0.5, 1.2],
                source: "bodies of revolution of fineness 4-10: 0.5-1.2 per radian on d^2 (Hoerner, Fluid-Dynamic Lift, 1985, ch. 19; Prestero 2001 takes 1.2 for REMUS)",
            },
            Parameter::BodyLiftCentre => Info {
                name: "body_lift_centre",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Hull,
                    key: "body_lift_centre",
                    index: None,
                },
                lower: 0.3,
                upper: 1.0,
                physical_range: [0.6, 0.8],
                source: "the body lift's centre of pressure 0.6-0.8 L aft of the nose (Hoerner 1985, ch. 19; Prestero 2001, 0.65 L)",
            },
            Parameter::TailStockLiftFactor => Info {
                name: "tail_stock_lift_factor",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Hull,
                    key: "tail_stock_lift_factor",
                    index: None,
                },
                lower: 0.0,
                upper: 4.0,
                physical_range: [0.5, 2.0],
                source: "Jones's slender-wing lift on the stock's height at the fluke root (NACA Report 835, 1946) is 1; the height itself is assumed within 0.25-0.45 of the body's (a dolphin's peduncle), a factor of 0.5-2 on h^2 either way",
            },
            Parameter::HeadOffsetFactor => Info {
                name: "head_offset_factor",
                unit: Unit::Dimensionless,
                location: Location::Component {
                    component: Component::Hull,
                    key: "head_potential_factor",
                    index: None,
                },
                lower: 0.0,
                upper: 3.0,
                physical_range: [0.5, 1.5],
                source: "the fraction of slender-body theory's potential normal force an inclined forebody keeps, (k2 - k1) 0.5-1 (Allen and Perkins, NACA Report 1048, 1951), up to 1.5 for the head's base section taller than the round section assumed",
            },
        }
    }

    /// The name `--free` and a model's `[provenance.parameters]` use.
    #[must_use]
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The unit of its value.
    #[must_use]
    pub fn unit(self) -> Unit {
        self.info().unit
    }

    /// Where it lives in a model file.
    #[must_use]
    pub fn location(self) -> Location {
        self.info().location
    }

    /// The search bounds `[lower, upper]`: a fit never leaves them.
    #[must_use]
    pub fn bounds(self) -> [f64; 2] {
        let i = self.info();
        [i.lower, i.upper]
    }

    /// The range a physical value lies in, which may be narrower than the search bounds;
    /// a fitted value outside it, or on a bound, is a finding ([`findings`]).
    #[must_use]
    pub fn physical_range(self) -> [f64; 2] {
        self.info().physical_range
    }

    /// Where the physical range comes from.
    #[must_use]
    pub fn source(self) -> &'static str {
        self.info().source
    }

    /// The value a gait holds for a parameter that lives in `[gait_defaults]`, in the
    /// parameter's unit; `None` for a force-model parameter.
    #[must_use]
    pub fn gait_value(self, g: &GaitParams) -> Option<f64> {
        Some(match self {
            Parameter::CaudalFrequency => g.caudal_frequency_hz,
            Parameter::CaudalAmplitude => g.caudal_amplitude_rad.to_degrees(),
            Parameter::FlapAmplitude => g.flap_amplitude_rad.to_degrees(),
            Parameter::SwingAmplitude => g.swing_amplitude_rad.to_degrees(),
            Parameter::OuterAmplitudeRatio => g.outer_amplitude_ratio,
            Parameter::PectoralPhase => g.pectoral_phase_rad.to_degrees(),
            Parameter::SwingBias => g.swing_bias_rad.to_degrees(),
            Parameter::PectoralPosture => g.pectoral_posture_rad.to_degrees(),
            _ => return None,
        })
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Parameter {
    type Err = Error;

    fn from_str(s: &str) -> Result<Parameter, Error> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| Error::InvalidValue {
                key: "--free".into(),
                value: s.into(),
                reason: format!(
                    "unknown parameter; known: {}",
                    Parameter::ALL.map(Parameter::name).join(", ")
                ),
            })
    }
}

/// What is wrong with a fitted value by the project's standards: outside its physical
/// range, on a search bound, or with a standard error of half its value or more.
#[must_use]
pub fn findings(p: Parameter, value: f64, standard_error: f64) -> Vec<String> {
    let mut out = Vec::new();
    let [lo, hi] = p.physical_range();
    if value < lo || value > hi {
        out.push(format!(
            "outside its physical range [{lo}, {hi}] ({})",
            p.source()
        ));
    }
    let [lower, upper] = p.bounds();
    let tol = 1e-6 * (upper - lower).abs().max(1e-12);
    if (value - lower).abs() <= tol || (value - upper).abs() <= tol {
        out.push(format!("on its search bound [{lower}, {upper}]"));
    } else if (value - lo).abs() <= tol || (value - hi).abs() <= tol {
        // A fit held to the physical range (`Bounds::Physical`) that ends on its edge:
        // the data would take it further.
        out.push(format!("on the edge of its physical range [{lo}, {hi}]"));
    }
    if !(standard_error.is_finite() && standard_error < 0.5 * value.abs()) {
        out.push(if standard_error.is_finite() {
            format!("standard error {standard_error:.3} is not below half the value")
        } else {
            "not identifiable from the data".into()
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_ranges_lie_within_the_bounds() {
        for p in Parameter::ALL {
            assert_eq!(p.name().parse::<Parameter>().ok(), Some(p));
            let [lo, hi] = p.bounds();
            let [plo, phi] = p.physical_range();
            assert!(lo < hi && plo < phi && lo <= plo && phi <= hi, "{p}");
            assert!(!p.source().is_empty());
            assert_eq!(
                matches!(p.location(), Location::GaitDefault(_)),
                p.gait_value(&GaitParams::default()).is_some(),
                "{p}"
            );
        }
        assert!("no_such_parameter".parse::<Parameter>().is_err());
    }
}
