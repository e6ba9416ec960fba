//! The paper's turning patterns (Section II.B) and the direction of a turn.

use std::str::FromStr;

use crate::error::GaitError;

/// The paper's turning patterns, plus straight swimming.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pattern {
    /// Caudal beat only, fins level and still, head straight.
    Straight,
    /// Pattern I, flapping-wing: the flap joints sweep the fins front and back, the swing
    /// joints stay still.
    Flapping,
    /// Pattern II, swinging-wing: the swing joints feather the fins differentially, the
    /// flap joints stay still.
    Swinging,
    /// Pattern III, head offset: fins still and level, head yawed to a fixed offset.
    HeadOffset,
    /// Pattern IV: head offset and flapping pectoral fins together.
    HeadAndFins,
}

impl Pattern {
    /// The paper's label: "straight", "I", "II", "III", "IV".
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Pattern::Straight => "straight",
            Pattern::Flapping => "I",
            Pattern::Swinging => "II",
            Pattern::HeadOffset => "III",
            Pattern::HeadAndFins => "IV",
        }
    }

    /// Whether the pectoral fins oscillate in this pattern.
    #[must_use]
    pub fn uses_fins(self) -> bool {
        matches!(
            self,
            Pattern::Flapping | Pattern::Swinging | Pattern::HeadAndFins
        )
    }

    /// Whether the head is offset in this pattern.
    #[must_use]
    pub fn uses_head(self) -> bool {
        matches!(self, Pattern::HeadOffset | Pattern::HeadAndFins)
    }
}

impl std::fmt::Display for Pattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

impl FromStr for Pattern {
    type Err = GaitError;
    /// The names the paper uses, exactly: `straight`, `I`, `II`, `III`, `IV` (the same in
    /// files and on the command line).
    fn from_str(s: &str) -> Result<Pattern, GaitError> {
        const NAMES: [(&str, Pattern); 5] = [
            ("straight", Pattern::Straight),
            ("I", Pattern::Flapping),
            ("II", Pattern::Swinging),
            ("III", Pattern::HeadOffset),
            ("IV", Pattern::HeadAndFins),
        ];
        if let Some((_, p)) = NAMES.iter().find(|(n, _)| *n == s) {
            return Ok(*p);
        }
        let hint = NAMES
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(s.trim()))
            .map_or(String::new(), |(n, _)| format!(" (written `{n}`)"));
        Err(GaitError::InvalidValue {
            key: "pattern".into(),
            value: format!("{s:?}"),
            reason: format!("expected one of straight, I, II, III, IV{hint}"),
        })
    }
}

/// Turn direction. A right turn is the mirror image of a left turn through the body's
/// x-z plane: head offset negated, left and right fins exchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Direction {
    /// Counter-clockwise seen from above (positive yaw rate).
    #[default]
    Left,
    /// Clockwise seen from above.
    Right,
}

impl FromStr for Direction {
    type Err = GaitError;
    /// `left` or `right`, exactly (as `--direction` takes them).
    fn from_str(s: &str) -> Result<Direction, GaitError> {
        match s {
            "left" => Ok(Direction::Left),
            "right" => Ok(Direction::Right),
            _ => Err(GaitError::InvalidValue {
                key: "direction".into(),
                value: format!("{s:?}"),
                reason: "expected left or right".into(),
            }),
        }
    }
}

/// Written and read by name (`"III"`, `"straight"`), as gait files and flags give it.
impl serde::Serialize for Pattern {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.label())
    }
}

impl<'de> serde::Deserialize<'de> for Pattern {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Pattern, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

impl Direction {
    /// `"left"` or `"right"`.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Direction::Left => "left",
            Direction::Right => "right",
        }
    }
}

/// Written and read by name (`"left"`, `"right"`).
impl serde::Serialize for Direction {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.label())
    }
}

impl<'de> serde::Deserialize<'de> for Direction {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Direction, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}
