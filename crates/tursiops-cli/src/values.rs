//! Typed values of the command line's flags, parsed by clap: a number list's items, a
//! twist, a tank, a force model, a pattern. Each parser refuses a malformed value with
//! one line that clap prefixes with the flag and the value.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use tursiops::gait::Pattern;

/// One finite number (an item of a comma list: empty items are refused).
pub fn number(s: &str) -> Result<f64, String> {
    let t = s.trim();
    if t.is_empty() {
        return Err("an empty item (two commas, or a comma at an end)".into());
    }
    t.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{t}` is not a finite number"))
}

/// `NAME=VALUE`, a joint's name and a finite number (an item of a comma list).
pub fn named(s: &str) -> Result<(String, f64), String> {
    if s.trim().is_empty() {
        return Err("an empty item (two commas, or a comma at an end)".into());
    }
    let (name, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{}` is not NAME=VALUE", s.trim()))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("`{}` has no joint name", s.trim()));
    }
    Ok((name.to_string(), number(v)?))
}

/// `n` comma-separated finite numbers; `names` spells them out in the error.
fn numbers<const N: usize>(s: &str, names: &str) -> Result<[f64; N], String> {
    let v: Vec<f64> = s.split(',').map(number).collect::<Result<_, _>>()?;
    v.try_into()
        .map_err(|_| format!("expected {N} comma-separated numbers {names}"))
}

/// A body-frame twist or state: six numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Six(pub [f64; 6]);

/// `vx,vy,vz,wx,wy,wz`.
pub fn twist(s: &str) -> Result<Six, String> {
    numbers::<6>(s, "vx,vy,vz,wx,wy,wz").map(Six)
}

/// `u,v,w,p,q,r`.
pub fn state(s: &str) -> Result<Six, String> {
    numbers::<6>(s, "u,v,w,p,q,r").map(Six)
}

/// What `--out` records beside the path (`--record`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RecordArg(pub tursiops::Record);

/// `attitude,joints,forces`, any of them, each once (an empty flag value: none).
pub fn record(s: &str) -> Result<RecordArg, String> {
    let mut r = tursiops::Record::default();
    if s.trim().is_empty() {
        return Ok(RecordArg(r));
    }
    let mut seen: Vec<&str> = Vec::new();
    for item in s.split(',').map(str::trim) {
        if item.is_empty() {
            return Err(format!(
                "`{s}`: an empty item; expected a comma list of attitude, joints, forces"
            ));
        }
        if seen.contains(&item) {
            return Err(format!("`{item}` is given twice"));
        }
        seen.push(item);
        match item {
            "attitude" => r.attitude = true,
            "joints" => r.joints = true,
            "forces" => r.forces = true,
            other => {
                return Err(format!(
                    "`{other}`: expected a comma list of attitude, joints, forces"
                ));
            }
        }
    }
    Ok(RecordArg(r))
}

/// A course of waypoints, world x, y in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Course(pub Vec<[f64; 2]>);

/// `x,y;x,y;...`: at least one waypoint, at most 10^4, none empty (a trailing `;` aside).
pub fn waypoints(s: &str) -> Result<Course, String> {
    let trimmed = s.trim();
    let trimmed = trimmed.strip_suffix(';').unwrap_or(trimmed);
    let parts: Vec<&str> = trimmed.split(';').map(str::trim).collect();
    if trimmed.is_empty() {
        return Err("expected waypoints x,y;x,y;... in metres".into());
    }
    if let Some(i) = parts.iter().position(|p| p.is_empty()) {
        return Err(format!(
            "waypoint {} is empty; expected waypoints x,y;x,y;... in metres",
            i + 1
        ));
    }
    if parts.len() > 10_000 {
        return Err(format!("{} waypoints; at most 10000", parts.len()));
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| numbers::<2>(p, "x,y").map_err(|e| format!("waypoint {} `{p}`: {e}", i + 1)))
        .collect::<Result<_, _>>()
        .map(Course)
}

/// The tank of `--tank`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TankArg {
    /// The paper's 6.0 x 4.0 x 1.5 m tank.
    Paper,
    /// A tank of this inner size, m.
    Size([f64; 3]),
}

/// `paper` or `LX,LY,LZ`, three positive lengths in metres.
pub fn tank(s: &str) -> Result<TankArg, String> {
    if s.trim() == "paper" {
        return Ok(TankArg::Paper);
    }
    let bad = "expected `paper` or three positive lengths LX,LY,LZ in metres";
    let v = numbers::<3>(s, "LX,LY,LZ").map_err(|e| format!("{e}; {bad}"))?;
    if v.iter().any(|x| *x <= 0.0) {
        return Err(bad.into());
    }
    Ok(TankArg::Size(v))
}

/// `--model`: the library's [`ModelSource`](tursiops::spec::ModelSource).
pub type ModelArg = tursiops::spec::ModelSource;

/// `paper` (or `default`), `none`, or the path of an existing model file.
pub fn model(s: &str) -> Result<ModelArg, String> {
    match s.trim() {
        "" => Err("an empty item; use a path, `paper` or `none`".into()),
        "paper" | "default" => Ok(ModelArg::Paper),
        "none" => Ok(ModelArg::None),
        path => {
            let p = PathBuf::from(path);
            if p.exists() {
                Ok(ModelArg::File(p))
            } else {
                Err("no such model file (use a path, `paper` or `none`)".into())
            }
        }
    }
}

/// The patterns' labels, listed by `--help`.
pub fn pattern() -> impl TypedValueParser<Value = Pattern> {
    PossibleValuesParser::new(["straight", "I", "II", "III", "IV"])
        .try_map(|s| s.parse::<Pattern>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_refuse_empty_items_and_wrong_lengths() {
        assert!(number("").is_err());
        assert!(number(" 1.5 ").is_ok_and(|v| v == 1.5));
        assert!(number("nan").is_err() && number("inf").is_err() && number("x").is_err());
        assert!(twist("0,,0,0,0,0,0").is_err());
        assert!(twist("1,2,3").is_err());
        assert_eq!(
            twist("0.3,0,0,0,0,-0.2"),
            Ok(Six([0.3, 0.0, 0.0, 0.0, 0.0, -0.2]))
        );
        assert_eq!(tank("paper"), Ok(TankArg::Paper));
        assert!(tank("6,-4,1.5").is_err() && tank("6,4").is_err() && tank("6,,4").is_err());
        assert_eq!(tank("6,4,1.5"), Ok(TankArg::Size([6.0, 4.0, 1.5])));
        assert_eq!(model("paper"), Ok(ModelArg::Paper));
        assert!(model("").is_err() && model("no/such/file.toml").is_err());
        assert_eq!(named("caudal=-10"), Ok(("caudal".into(), -10.0)));
        assert!(named("caudal").is_err() && named("=3").is_err() && named("caudal=").is_err());
        assert!(named("").is_err());
    }
}

/// `NAME=DEG,...` or `NAME=RPMrpm`: joints held from the start, at an angle in degrees
/// or (with the suffix `rpm`) turning at a rate; each joint once.
pub fn holds(s: &str) -> Result<Holds, String> {
    let mut out: Vec<tursiops::spec::HoldSpec> = Vec::new();
    for item in s.split(',').map(str::trim) {
        let Some((name, value)) = item.split_once('=') else {
            return Err(format!(
                "`{}`: expected NAME=DEG or NAME=RPMrpm (for example rudder=10,propeller=1200rpm)",
                tursiops::robot::shown_text(item)
            ));
        };
        let (name, value) = (name.trim(), value.trim());
        if name.is_empty() {
            return Err(format!(
                "`{}`: no joint name before `=`",
                tursiops::robot::shown_text(item)
            ));
        }
        if out.iter().any(|h| h.joint == name) {
            return Err(format!(
                "joint `{}` is held twice",
                tursiops::robot::shown_text(name)
            ));
        }
        let (number, rpm) = match value.strip_suffix("rpm") {
            Some(n) => (n.trim(), true),
            None => (value, false),
        };
        let v: f64 = number.parse().map_err(|_| {
            format!(
                "`{}`: `{}` is not a number{}",
                tursiops::robot::shown_text(item),
                tursiops::robot::shown_text(number),
                if rpm { " of rpm" } else { " of degrees" }
            )
        })?;
        out.push(tursiops::spec::HoldSpec {
            joint: name.to_string(),
            angle_deg: (!rpm).then_some(v),
            rate_rpm: rpm.then_some(v),
        });
    }
    Ok(Holds(out))
}

/// What `--hold` holds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Holds(pub Vec<tursiops::spec::HoldSpec>);
