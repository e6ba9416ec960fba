//! A one-pass reader for the common subset of URDF 1.0, and the description both readers
//! give the tree builder.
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
//! mutations of them, below).
//!
//! Both give a [`Description`]: the parts of urdf-rs's robot that tursiops reads, with
//! names borrowed from the text where it holds them verbatim, so that a large file costs
//! no allocation per name.

use std::borrow::Cow;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use urdf_rs as u;

/// A robot description as the tree builder needs it.
#[derive(Debug)]
pub(crate) struct Description<'a> {
    pub(crate) name: Cow<'a, str>,
    pub(crate) links: Vec<LinkDescription<'a>>,
    pub(crate) joints: Vec<JointDescription<'a>>,
}

/// A link: its name, inertia and collision shapes.
#[derive(Debug)]
pub(crate) struct LinkDescription<'a> {
    pub(crate) name: Cow<'a, str>,
    pub(crate) inertial: u::Inertial,
    pub(crate) collision: Vec<(u::Pose, u::Geometry)>,
}

/// A joint: its name, type, placement, axis, limits and the links it joins.
#[derive(Debug)]
pub(crate) struct JointDescription<'a> {
    pub(crate) name: Cow<'a, str>,
    pub(crate) joint_type: u::JointType,
    pub(crate) origin: u::Pose,
    pub(crate) parent: Cow<'a, str>,
    pub(crate) child: Cow<'a, str>,
    pub(crate) axis: u::Axis,
    pub(crate) lower: f64,
    pub(crate) upper: f64,
    pub(crate) velocity: f64,
}

impl Description<'static> {
    /// The parts of urdf-rs's robot that tursiops reads.
    pub(crate) fn from_urdf_rs(r: u::Robot) -> Self {
        Description {
            name: Cow::Owned(r.name),
            links: r
                .links
                .into_iter()
                .map(|l| LinkDescription {
                    name: Cow::Owned(l.name),
                    inertial: l.inertial,
                    collision: l
                        .collision
                        .into_iter()
                        .map(|c| (c.origin, c.geometry))
                        .collect(),
                })
                .collect(),
            joints: r
                .joints
                .into_iter()
                .map(|j| JointDescription {
                    name: Cow::Owned(j.name),
                    joint_type: j.joint_type,
                    origin: j.origin,
                    parent: Cow::Owned(j.parent.link),
                    child: Cow::Owned(j.child.link),
                    axis: j.axis,
                    lower: j.limit.lower,
                    upper: j.limit.upper,
                    velocity: j.limit.velocity,
                })
                .collect(),
        }
    }
}

/// The values of the attributes `allowed` names, in its order, or `None` when any
/// attribute is malformed, repeated or not allowed. No allocation unless a value holds an
/// entity.
fn attributes<'e, const N: usize>(
    e: &'e BytesStart<'_>,
    allowed: [&str; N],
) -> Option<[Option<Cow<'e, str>>; N]> {
    let mut out: [Option<Cow<'e, str>>; N] = std::array::from_fn(|_| None);
    // quick-xml's duplicate check keeps a vector of keys (an allocation per element);
    // `allowed` catches a repeat itself.
    for a in e.attributes().with_checks(false) {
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

/// `value` with the lifetime of `text` when it is a verbatim slice of it (an attribute of
/// a reader over `text` without entities), else a copy.
fn in_text<'a>(text: &'a str, value: Cow<'_, str>) -> Cow<'a, str> {
    if let Cow::Borrowed(v) = &value {
        let start = (v.as_ptr() as usize).wrapping_sub(text.as_ptr() as usize);
        if let Some(slice) = start
            .checked_add(v.len())
            .and_then(|end| text.get(start..end))
            .filter(|slice| slice.as_ptr() == v.as_ptr())
        {
            return Cow::Borrowed(slice);
        }
    }
    Cow::Owned(value.into_owned())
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
    /// The whole text: names are borrowed from it, and its tags size the vectors.
    text: &'a str,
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

    fn robot(&mut self) -> Option<Description<'a>> {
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
        // Room for every link and joint at once (growing the vectors would copy them over
        // and over), from a count of their tags: a hint, capped so that a text of bare
        // tags reserves no more than a few times its own size.
        let text = self.text;
        let hint = |tag: &str| {
            memchr::memmem::find_iter(text.as_bytes(), tag)
                .count()
                .min(text.len() / 64 + 16)
        };
        let mut robot = Description {
            name: in_text(text, name?),
            links: Vec::with_capacity(hint("<link")),
            joints: Vec::with_capacity(hint("<joint")),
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

    fn link(&mut self, e: &BytesStart<'a>, has_children: bool) -> Option<LinkDescription<'a>> {
        let [name] = attributes(e, ["name"])?;
        let mut link = LinkDescription {
            name: in_text(self.text, name?),
            inertial: u::Inertial::default(),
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

    fn collision(&mut self) -> Option<(u::Pose, u::Geometry)> {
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
        Some((origin.unwrap_or_default(), geometry?))
    }

    fn joint(&mut self, e: &BytesStart<'a>) -> Option<JointDescription<'a>> {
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
        let text = self.text;
        let name = in_text(text, name?);
        let (mut origin, mut parent, mut child, mut axis, mut limit) =
            (None, None, None, None, None);
        let link_name = |c: &BytesStart<'a>| -> Option<Cow<'a, str>> {
            let [link] = attributes(c, ["link"])?;
            Some(in_text(text, link?))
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
        let limit: u::JointLimit = limit.unwrap_or_default();
        Some(JointDescription {
            name,
            joint_type,
            origin: origin.unwrap_or_default(),
            parent: parent?,
            child: child?,
            axis: axis.unwrap_or_default(),
            lower: limit.lower,
            upper: limit.upper,
            velocity: limit.velocity,
        })
    }
}

/// The robot of `text` when it lies in the subset this reader takes; `None` otherwise
/// (read it with urdf-rs).
pub(crate) fn read(text: &str) -> Option<Description<'_>> {
    // Characters XML 1.0 does not allow (controls other than tab and line ends, and the
    // non-characters U+FFFE, U+FFFF): urdf-rs refuses them.
    // Bytewise: a control is one byte below 0x20, and U+FFFE and U+FFFF are EF BF BE and
    // EF BF BF in UTF-8 (a byte 0xEF starts nothing else that ends in BF BE or BF BF).
    // A branch-free scan of 64-byte blocks for either first; the exact test only where
    // one is found.
    let b = text.as_bytes();
    let suspect = |c: u8| (c < 0x20 && !matches!(c, 0x09 | 0x0a | 0x0d)) | (c == 0xef);
    let forbidden = |i: usize| match b[i] {
        0xef => b.get(i + 1) == Some(&0xbf) && matches!(b.get(i + 2), Some(0xbe | 0xbf)),
        c => suspect(c),
    };
    for (k, block) in b.chunks(64).enumerate() {
        if block.iter().fold(false, |any, &c| any | suspect(c))
            && (k * 64..k * 64 + block.len()).any(forbidden)
        {
            return None;
        }
    }
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    Parser { reader, text }.robot()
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
                Ok(slow) => {
                    format!("{fast:?}") == format!("{:?}", super::Description::from_urdf_rs(slow))
                }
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
            "<robot name=\"r\u{1}\"><link name=\"a\"/></robot>",
            "<robot name=\"r\u{fffe}\"><link name=\"a\"/></robot>",
            "<robot name=\"r\u{ffff}\"><link name=\"a\"/></robot>",
        ];
        for text in outside {
            assert!(super::read(text).is_none(), "{text}");
        }
        // Characters whose UTF-8 starts with the same byte as U+FFFE are allowed.
        for name in ["r\u{fffd}", "r\u{f000}", "r\u{effe}", "tab\there"] {
            let text = format!("<robot name=\"{name}\"><link name=\"a\"/></robot>");
            assert!(super::read(&text).is_some(), "{text}");
            assert!(agrees(&text), "{text}");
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
        #![proptest_config(crate::test_mutation::fuzz_config())]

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
