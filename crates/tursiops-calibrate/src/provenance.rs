//! The calibrated model file: the setup's model with one flat `[provenance]` record of
//! the fit that produced it.

use std::path::Path;

use tursiops::Error;

use crate::calibration::Calibration;
use crate::objective::TREND_WEIGHT;
use crate::parameter::findings;
use crate::setup::{Bounds, Method, Setup};

/// The setup's model file with a `[provenance]` table recording a calibration.
pub fn calibrated_model(
    setup: &Setup,
    cal: &Calibration,
    data: &Path,
    when: &str,
) -> Result<String, Error> {
    let mut t = setup.model.clone();
    // One flat record: the fit that produced these values (an earlier fit's record is
    // replaced, not nested; its file is the `start`).
    t.remove("provenance");
    let mut prov = toml::Table::new();
    prov.insert(
        "start".into(),
        toml::Value::String(setup.model_path.display().to_string()),
    );
    prov.insert(
        "data".into(),
        toml::Value::String(data.display().to_string()),
    );
    prov.insert("when".into(), toml::Value::String(when.to_string()));
    prov.insert(
        "method".into(),
        toml::Value::String(format!(
            "{}{} on relative errors{} and trend violations (weight {TREND_WEIGHT}), metrics over the last {:.0} s of {:.0} s runs, planar, dopri5",
            match setup.method {
                Method::LevenbergMarquardt => "Levenberg-Marquardt",
                Method::NelderMead => "Nelder-Mead",
            },
            match setup.bounds {
                Bounds::Search => "",
                Bounds::Physical => " within the physical ranges",
            },
            if setup.norm_exponent == 2.0 {
                String::new()
            } else {
                format!(" in the L^{} norm", setup.norm_exponent)
            },
            setup.window_s.unwrap_or(setup.duration_s),
            setup.duration_s
        )),
    );
    prov.insert("rms_relative_error".into(), toml::Value::Float(cal.rms));
    prov.insert("worst_relative_error".into(), toml::Value::Float(cal.worst));
    let mut params = toml::Table::new();
    for ((p, v), se) in cal.parameters.iter().zip(&cal.values).zip(&cal.std_errors) {
        let mut e = toml::Table::new();
        e.insert("value".into(), toml::Value::Float(*v));
        // Not identifiable: no standard error (TOML has no NaN).
        if se.is_finite() {
            e.insert("standard_error".into(), toml::Value::Float(*se));
        }
        let [lower, upper] = setup.bounds.of(*p);
        e.insert("lower".into(), toml::Value::Float(lower));
        e.insert("upper".into(), toml::Value::Float(upper));
        e.insert(
            "physical_range".into(),
            toml::Value::Array(
                p.physical_range()
                    .iter()
                    .map(|x| toml::Value::Float(*x))
                    .collect(),
            ),
        );
        e.insert("source".into(), toml::Value::String(p.source().into()));
        let findings = findings(*p, *v, *se);
        if !findings.is_empty() {
            e.insert("finding".into(), toml::Value::String(findings.join("; ")));
        }
        params.insert(p.name().into(), toml::Value::Table(e));
    }
    prov.insert("parameters".into(), toml::Value::Table(params));
    t.insert("provenance".into(), toml::Value::Table(prov));
    toml::to_string(&t).map_err(|e| Error::InvalidValue {
        key: format!("{}: [provenance]", setup.model_path.display()),
        value: "(calibrated model)".into(),
        reason: format!("cannot be written as TOML: {e}"),
    })
}
