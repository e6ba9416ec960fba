//! Fuzzing of the file loaders (issue #8) with proptest: arbitrary text and random
//! mutations of the shipped files (deleted ranges, inserted bytes, swapped characters,
//! truncation) must load or fail with an error, never panic. CI runs the default 256 cases
//! per loader; a longer run: `PROPTEST_CASES=20000 cargo test --release --test fuzz_loaders`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use proptest::prelude::*;
use tursiops::gait::{GaitSpec, PatternGait};
use tursiops::hydro::ModelSpec;
use tursiops::reference::Reference;
use tursiops::robot::{DOLPHIN_HYDRO, DOLPHIN_URDF, Robot};

const MODEL: &str = include_str!("../models/paper-quasi-steady.toml");
const RESISTIVE: &str = include_str!("../models/resistive.toml");
const LIGHTHILL: &str = include_str!("../models/lighthill.toml");
const REFERENCE: &str = include_str!("../reference/paper-turning.toml");
const GAIT: &str = "pattern = \"IV\"\ndirection = \"right\"\npectoral_frequency_hz = 1.5\nhead_offset_deg = 30.0\ncaudal_amplitude_deg = 12.0\n[joints]\ncaudal = \"caudal\"\n";

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize, usize),
    Insert(usize, String),
    Replace(usize, char),
    Truncate(usize),
    DuplicateLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (
            any::<usize>(),
            prop_oneof![
                Just("nan".to_string()),
                Just("-1e308".to_string()),
                Just("\"".to_string()),
                Just("]".to_string()),
                Just("<".to_string()),
                Just("1e999".to_string()),
                "\\PC{0,12}"
            ]
        )
            .prop_map(|(a, s)| Mutation::Insert(a, s)),
        (any::<usize>(), any::<char>()).prop_map(|(a, c)| Mutation::Replace(a, c)),
        any::<usize>().prop_map(Mutation::Truncate),
        any::<usize>().prop_map(Mutation::DuplicateLine),
    ]
}

fn apply(text: &str, muts: &[Mutation]) -> String {
    let mut s: Vec<char> = text.chars().collect();
    for m in muts {
        let n = s.len().max(1);
        match m {
            Mutation::Delete(a, k) => {
                let a = a % n;
                let b = (a + k).min(s.len());
                if a < b {
                    s.drain(a..b);
                }
            }
            Mutation::Insert(a, t) => {
                let a = a % (s.len() + 1);
                for (i, c) in t.chars().enumerate() {
                    s.insert(a + i, c);
                }
            }
            Mutation::Replace(a, c) => {
                if !s.is_empty() {
                    let a = a % s.len();
                    s[a] = *c;
                }
            }
            Mutation::Truncate(a) => s.truncate(a % n),
            Mutation::DuplicateLine(a) => {
                let text: String = s.iter().collect();
                let lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let k = a % lines.len();
                    let mut out: Vec<&str> = lines.clone();
                    out.insert(k, lines[k]);
                    s = out.join("\n").chars().collect();
                }
            }
        }
    }
    s.into_iter().collect()
}

fn load_robot(urdf: &str, hydro: &str) {
    if let Ok(r) = Robot::from_strs(
        urdf,
        Path::new("f.urdf"),
        hydro,
        Path::new("f.hydro.toml"),
        "fuzz",
    ) {
        let _ = r.rigid_body();
        let _ = r.geometry();
    }
}

fn load_model(text: &str) {
    let robot = Robot::dolphin().unwrap();
    if let Ok(spec) = ModelSpec::from_toml(text, Path::new("m.toml")) {
        let _ = spec.build(&robot);
    }
}

proptest! {
    #[test]
    fn robot_loader_never_panics_on_mutated_urdf(m in prop::collection::vec(mutation(), 1..4)) {
        load_robot(&apply(DOLPHIN_URDF, &m), DOLPHIN_HYDRO);
    }

    #[test]
    fn robot_loader_never_panics_on_mutated_hydro(m in prop::collection::vec(mutation(), 1..4)) {
        load_robot(DOLPHIN_URDF, &apply(DOLPHIN_HYDRO, &m));
    }

    #[test]
    fn model_loader_never_panics(m in prop::collection::vec(mutation(), 1..4), which in 0usize..3) {
        load_model(&apply([MODEL, RESISTIVE, LIGHTHILL][which], &m));
    }

    #[test]
    fn gait_loader_never_panics(m in prop::collection::vec(mutation(), 1..4)) {
        let robot = Robot::dolphin().unwrap();
        if let Ok(spec) = GaitSpec::from_toml(&apply(GAIT, &m), Path::new("g.toml")) {
            let _ = PatternGait::with_joints(&robot, spec.params, &spec.joints);
        }
    }

    #[test]
    fn reference_loader_never_panics(m in prop::collection::vec(mutation(), 1..4)) {
        if let Ok(r) = Reference::from_toml(&apply(REFERENCE, &m), Path::new("r.toml")) {
            for s in &r.series {
                let _ = s.cases();
            }
        }
    }

    #[test]
    fn loaders_never_panic_on_arbitrary_text(s in "\\PC{0,400}") {
        load_robot(&s, DOLPHIN_HYDRO);
        load_robot(DOLPHIN_URDF, &s);
        load_model(&s);
        let _ = GaitSpec::from_toml(&s, Path::new("g.toml"));
        let _ = Reference::from_toml(&s, Path::new("r.toml"));
    }
}
