//! A one-pass reader for the common subset of URDF 1.0 into urdf-rs's types.
//!
//! urdf-rs reads a file three times (a RustyXML tree, its re-serialisation, then
//! serde-xml-rs), about 200 us per link: a 100k-link description took 22 s. This reader
//! takes one pass of quick-xml over the elements tursiops uses (`robot`, `link` with
//! `inertial` and `collision` of box, cylinder or sphere, `joint` with `origin`, `parent`,
//! `child`, `axis`, `limit`) and gives up, returning `None`, on anything else: another
//! element or attribute, a `version`, text, a number it cannot read strictly, a missing
//! required value. The caller then reads the file with urdf-rs, so every file gets
//! urdf-rs's result and errors; this reader only makes the common case fast. Where it
//! accepts a file it gives what urdf-rs gives (tested on the shipped robots and on
//! mutations of them, `tests/urdf_reader.rs`).

use std::borrow::Cow;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use urdf_rs as u;

/// The values of the attributes `allowed` names, in its order, or `None` when any
/// attribute is malformed, repeated or not allowed. No allocation unless a value holds an
/// entity.
fn attributes<'e, const N: usize>(
    e: &'e BytesStart<'_>,
    allowed: [&str; N],
) -> Option<[Option<Cow<'e, str>>; N]> {
    let mut out: [Option<Cow<'e, str>>; N] = std::array::from_fn(|_| None);
    for a in e.attributes() {
        let a = a.ok()?;
        let i = allowed
            .iter()
            .position(|k| k.as_bytes() == a.key.as_ref())?;
        if out[i].is_some() {
            return None;
        }
        out[i] = Some(match a.value {
            Cow::Borrowed(b) if !b.contains(&b'&') => Cow::Borrowed(std::str::from_utf8(b).ok()?),
            _ => Cow::Owned(a.unescape_value().ok()?.into_owned()),
        });
    }
    Some(out)
}

/// A finite number, strictly.
fn number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Exactly three finite numbers separated by whitespace.
fn vec3(s: &str) -> Option<u::Vec3> {
    let mut it = s.split_whitespace().map(number);
    let v = [it.next()??, it.next()??, it.next()??];
    it.next().is_none().then_some(u::Vec3(v))
}

fn pose(e: &BytesStart<'_>) -> Option<u::Pose> {
    let [xyz, rpy] = attributes(e, ["xyz", "rpy"])?;
    Some(u::Pose {
        xyz: xyz.map_or(Some(u::Vec3([0.0; 3])), |v| vec3(&v))?,
        rpy: rpy.map_or(Some(u::Vec3([0.0; 3])), |v| vec3(&v))?,
    })
}

/// A comment as XML allows it: no `--` inside (quick-xml takes them, urdf-rs does not).
fn well_formed_comment(c: &[u8]) -> bool {
    !c.windows(2).any(|w| w == b"--") && c.last() != Some(&b'-')
}

struct Parser<'a> {
    reader: Reader<&'a [u8]>,
}

/// One element of the subset: an empty element, or a start whose children follow.
enum Node<'a> {
    Start(BytesStart<'a>),
    Empty(BytesStart<'a>),
    End,
}

impl<'a> Parser<'a> {
    /// The next element event, skipping comments and whitespace; `None` for anything
    /// this reader does not take.
    fn next(&mut self) -> Option<Node<'a>> {
        loop {
            match self.reader.read_event().ok()? {
                Event::Start(e) => return Some(Node::Start(e)),
                Event::Empty(e) => return Some(Node::Empty(e)),
                Event::End(_) => return Some(Node::End),
                Event::Comment(c) if well_formed_comment(&c) => {}
                Event::Text(t) if t.iter().all(u8::is_ascii_whitespace) => {}
                _ => return None,
            }
        }
    }

    /// Children of a started element that may only hold empty ones: each to `f`.
    fn empty_children(&mut self, mut f: impl FnMut(&BytesStart<'a>) -> Option<()>) -> Option<()> {
        loop {
            match self.next()? {
                Node::End => return Some(()),
                Node::Empty(e) => f(&e)?,
                Node::Start(_) => return None,
            }
        }
    }

    fn robot(&mut self) -> Option<u::Robot> {
        // The prologue: an XML declaration and comments.
        let start = loop {
            match self.reader.read_event().ok()? {
                Event::Decl(_) => {}
                Event::Comment(c) if well_formed_comment(&c) => {}
                Event::Text(t) if t.iter().all(u8::is_ascii_whitespace) => {}
                Event::Start(e) if e.name().as_ref() == b"robot" => break e,
                _ => return None,
            }
        };
        let [name] = attributes(&start, ["name"])?;
        let mut robot = u::Robot {
            name: name?.into_owned(),
            version: None,
            links: Vec::new(),
            joints: Vec::new(),
            materials: Vec::new(),
        };
        loop {
            match self.next()? {
                Node::End => break,
                Node::Start(e) if e.name().as_ref() == b"link" => {
                    robot.links.push(self.link(&e, true)?)
                }
                Node::Empty(e) if e.name().as_ref() == b"link" => {
                    robot.links.push(self.link(&e, false)?)
                }
                Node::Start(e) if e.name().as_ref() == b"joint" => {
                    robot.joints.push(self.joint(&e)?)
                }
                _ => return None,
            }
        }
        // Nothing but comments and whitespace after `</robot>`.
        loop {
            match self.reader.read_event().ok()? {
                Event::Eof => return Some(robot),
                Event::Comment(c) if well_formed_comment(&c) => {}
                Event::Text(t) if t.iter().all(u8::is_ascii_whitespace) => {}
                _ => return None,
            }
        }
    }

    fn link(&mut self, e: &BytesStart<'_>, has_children: bool) -> Option<u::Link> {
        let [name] = attributes(e, ["name"])?;
        let mut link = u::Link {
            name: name?.into_owned(),
            inertial: u::Inertial::default(),
            visual: Vec::new(),
            collision: Vec::new(),
        };
        if !has_children {
            return Some(link);
        }
        let mut inertial_seen = false;
        loop {
            match self.next()? {
                Node::End => return Some(link),
                Node::Start(c) if c.name().as_ref() == b"inertial" && !inertial_seen => {
                    attributes(&c, [])?;
                    inertial_seen = true;
                    link.inertial = self.inertial()?;
                }
                Node::Start(c) if c.name().as_ref() == b"collision" => {
                    attributes(&c, [])?;
                    link.collision.push(self.collision()?);
                }
                _ => return None,
            }
        }
    }

    fn inertial(&mut self) -> Option<u::Inertial> {
        let (mut origin, mut mass, mut inertia) = (None, None, None);
        self.empty_children(|c| {
            match c.name().as_ref() {
                b"origin" if origin.is_none() => origin = Some(pose(c)?),
                b"mass" if mass.is_none() => {
                    let [value] = attributes(c, ["value"])?;
                    mass = Some(u::Mass {
                        value: number(&value?)?,
                    });
                }
                b"inertia" if inertia.is_none() => {
                    let a = attributes(c, ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])?;
                    let v = |i: usize| number(a[i].as_deref()?);
                    inertia = Some(u::Inertia {
                        ixx: v(0)?,
                        ixy: v(1)?,
                        ixz: v(2)?,
                        iyy: v(3)?,
                        iyz: v(4)?,
                        izz: v(5)?,
                    });
                }
                _ => return None,
            }
            Some(())
        })?;
        Some(u::Inertial {
            origin: origin.unwrap_or_default(),
            mass: mass?,
            inertia: inertia?,
        })
    }

    fn collision(&mut self) -> Option<u::Collision> {
        let (mut origin, mut geometry) = (None, None);
        loop {
            match self.next()? {
                Node::End => break,
                Node::Empty(c) if c.name().as_ref() == b"origin" && origin.is_none() => {
                    origin = Some(pose(&c)?);
                }
                Node::Start(c) if c.name().as_ref() == b"geometry" && geometry.is_none() => {
                    attributes(&c, [])?;
                    let mut shape = None;
                    self.empty_children(|s| {
                        if shape.is_some() {
                            return None;
                        }
                        shape = Some(match s.name().as_ref() {
                            b"box" => {
                                let [size] = attributes(s, ["size"])?;
                                u::Geometry::Box {
                                    size: vec3(&size?)?,
                                }
                            }
                            b"cylinder" => {
                                let [radius, length] = attributes(s, ["radius", "length"])?;
                                u::Geometry::Cylinder {
                                    radius: number(&radius?)?,
                                    length: number(&length?)?,
                                }
                            }
                            b"sphere" => {
                                let [radius] = attributes(s, ["radius"])?;
                                u::Geometry::Sphere {
                                    radius: number(&radius?)?,
                                }
                            }
                            _ => return None,
                        });
                        Some(())
                    })?;
                    geometry = Some(shape?);
                }
                _ => return None,
            }
        }
        Some(u::Collision {
            name: None,
            origin: origin.unwrap_or_default(),
            geometry: geometry?,
        })
    }

    fn joint(&mut self, e: &BytesStart<'_>) -> Option<u::Joint> {
        let [name, kind] = attributes(e, ["name", "type"])?;
        let joint_type = match kind?.as_ref() {
            "revolute" => u::JointType::Revolute,
            "continuous" => u::JointType::Continuous,
            "prismatic" => u::JointType::Prismatic,
            "fixed" => u::JointType::Fixed,
            "floating" => u::JointType::Floating,
            "planar" => u::JointType::Planar,
            "spherical" => u::JointType::Spherical,
            _ => return None,
        };
        let name = name?.into_owned();
        let (mut origin, mut parent, mut child, mut axis, mut limit) =
            (None, None, None, None, None);
        let link_name = |c: &BytesStart<'_>| -> Option<u::LinkName> {
            let [link] = attributes(c, ["link"])?;
            Some(u::LinkName {
                link: link?.into_owned(),
            })
        };
        self.empty_children(|c| {
            match c.name().as_ref() {
                b"origin" if origin.is_none() => origin = Some(pose(c)?),
                b"parent" if parent.is_none() => parent = Some(link_name(c)?),
                b"child" if child.is_none() => child = Some(link_name(c)?),
                b"axis" if axis.is_none() => {
                    let [xyz] = attributes(c, ["xyz"])?;
                    axis = Some(u::Axis { xyz: vec3(&xyz?)? });
                }
                b"limit" if limit.is_none() => {
                    let [lower, upper, effort, velocity] =
                        attributes(c, ["lower", "upper", "effort", "velocity"])?;
                    let or_zero = |v: Option<Cow<'_, str>>| v.map_or(Some(0.0), |v| number(&v));
                    limit = Some(u::JointLimit {
                        lower: or_zero(lower)?,
                        upper: or_zero(upper)?,
                        effort: or_zero(effort)?,
                        velocity: number(&velocity?)?,
                        ..u::JointLimit::default()
                    });
                }
                _ => return None,
            }
            Some(())
        })?;
        Some(u::Joint {
            name,
            joint_type,
            origin: origin.unwrap_or_default(),
            parent: parent?,
            child: child?,
            axis: axis.unwrap_or_default(),
            limit: limit.unwrap_or_default(),
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        })
    }
}

/// The robot of `text` when it lies in the subset this reader takes; `None` otherwise
/// (read it with urdf-rs).
pub(crate) fn read(text: &str) -> Option<u::Robot> {
    // Characters XML 1.0 does not allow (controls other than tab and line ends, and the
    // non-characters U+FFFE, U+FFFF): urdf-rs refuses them.
    if text.chars().any(|c| {
        (c < ' ' && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{fffe}' | '\u{ffff}')
    }) {
        return None;
    }
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    Parser { reader }.robot()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

    use proptest::prelude::*;

    use crate::test_mutation::{apply, mutation};

    const FISH: &str = include_str!("../../../../robots/fish.urdf");

    /// Where the one-pass reader accepts a text, urdf-rs reads the same robot.
    fn agrees(text: &str) -> bool {
        match super::read(text) {
            None => true,
            Some(fast) => match urdf_rs::read_from_string(text) {
                Ok(slow) => format!("{fast:?}") == format!("{slow:?}"),
                Err(_) => false,
            },
        }
    }

    #[test]
    fn the_shipped_robots_are_read_in_one_pass_as_urdf_rs_reads_them() {
        for text in [crate::DOLPHIN_URDF, FISH] {
            assert!(
                super::read(text).is_some(),
                "the subset covers the shipped robots"
            );
            assert!(agrees(text));
        }
    }

    #[test]
    fn anything_outside_the_subset_goes_to_urdf_rs() {
        let outside = [
            "<robot name=\"r\" version=\"1.1\"><link name=\"a\"/></robot>",
            "<robot name=\"r\"><link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual></link></robot>",
            "<robot name=\"r\"><material name=\"m\"/><link name=\"a\"/></robot>",
            "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link></robot>",
            "<robot name=\"r\"><link name=\"a\"/>text</robot>",
            "<robot name=\"r\"><link name=\"a\"/></robot><robot name=\"s\"/>",
            "<robot><link name=\"a\"/></robot>",
            "<robot name=\"r\"><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint></robot>",
            "<robot name=\"r\"><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 x 1\"/></joint></robot>",
        ];
        for text in outside {
            assert!(super::read(text).is_none(), "{text}");
        }
    }

    fn number_text() -> impl Strategy<Value = String> {
        prop_oneof![
            Just("0".to_string()),
            Just("-0".to_string()),
            Just("1e-3".to_string()),
            Just(".5".to_string()),
            Just("5.".to_string()),
            Just("+2".to_string()),
            Just(" 1".to_string()),
            Just("1 ".to_string()),
            Just("1E2".to_string()),
            Just("0x10".to_string()),
            (-1e3f64..1e3).prop_map(|v| format!("{v}")),
        ]
    }

    proptest! {
        #[test]
        fn mutated_urdfs_read_in_one_pass_agree_with_urdf_rs(m in prop::collection::vec(mutation(), 1..4), fish in any::<bool>()) {
            let text = apply(if fish { FISH } else { crate::DOLPHIN_URDF }, &m);
            prop_assert!(agrees(&text), "{text}");
        }

        #[test]
        fn numbers_are_read_as_urdf_rs_reads_them(a in number_text(), b in number_text(), c in number_text(), d in number_text()) {
            let text = format!(
                "<robot name=\"r\"><link name=\"a\"><inertial><origin xyz=\"{a} {b} {c}\" rpy=\"0 0 {d}\"/><mass value=\"{a}\"/><inertia ixx=\"{b}\" ixy=\"0\" ixz=\"0\" iyy=\"{c}\" iyz=\"0\" izz=\"{d}\"/></inertial><collision><geometry><cylinder radius=\"{a}\" length=\"{b}\"/></geometry></collision></link><link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"{a} {b} {c}\"/><limit lower=\"{a}\" upper=\"{b}\" effort=\"{c}\" velocity=\"{d}\"/></joint></robot>"
            );
            prop_assert!(agrees(&text), "{text}");
        }
    }
}
