//! Fuzzing of the file loaders with proptest: arbitrary text and random
//! mutations of the shipped files (deleted ranges, inserted bytes, swapped characters,
//! truncation) must load or fail with an error, never panic. Each target runs the fuzz
//! budget of `support/mutation.rs` (4096 cases in CI); a longer run:
//! `TURSIOPS_FUZZ_CASES=100000 cargo test --release --test fuzz_loaders`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use proptest::prelude::*;
use tursiops::gait::{GaitSpec, PatternGait};
use tursiops::hydro::ModelSpec;
use tursiops::robot::{DOLPHIN_HYDRO, DOLPHIN_URDF, Robot};

#[path = "support/mutation.rs"]
mod mutation;
use mutation::{apply, mutation};

const MODEL: &str = include_str!("../models/paper-quasi-steady.toml");
const RESISTIVE: &str = include_str!("fixtures/models/resistive.toml");
const LIGHTHILL: &str = include_str!("../models/lighthill.toml");
const UNSTEADY_FOIL: &str = include_str!("../models/unsteady-foil.toml");
const GAIT: &str = "pattern = \"IV\"\ndirection = \"right\"\npectoral_frequency_hz = 1.5\nhead_offset_deg = 30.0\ncaudal_amplitude_deg = 12.0\n[joints]\ncaudal = \"caudal\"\n";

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
    #![proptest_config(mutation::fuzz_config())]

    #[test]
    fn robot_loader_never_panics_on_mutated_urdf(m in prop::collection::vec(mutation(), 1..4)) {
        load_robot(&apply(DOLPHIN_URDF, &m), DOLPHIN_HYDRO);
    }

    #[test]
    fn robot_loader_never_panics_on_mutated_hydro(m in prop::collection::vec(mutation(), 1..4)) {
        load_robot(DOLPHIN_URDF, &apply(DOLPHIN_HYDRO, &m));
    }

    #[test]
    fn model_loader_never_panics(m in prop::collection::vec(mutation(), 1..4), which in 0usize..4) {
        load_model(&apply([MODEL, RESISTIVE, LIGHTHILL, UNSTEADY_FOIL][which], &m));
    }

    #[test]
    fn gait_loader_never_panics(m in prop::collection::vec(mutation(), 1..4)) {
        let robot = Robot::dolphin().unwrap();
        if let Ok(spec) = GaitSpec::from_toml(&apply(GAIT, &m), Path::new("g.toml")) {
            let _ = PatternGait::with_joints(&robot, spec.params, &spec.joints);
        }
    }

    #[test]
    fn loaders_never_panic_on_arbitrary_text(s in "\\PC{0,400}") {
        load_robot(&s, DOLPHIN_HYDRO);
        load_robot(DOLPHIN_URDF, &s);
        load_model(&s);
        let _ = GaitSpec::from_toml(&s, Path::new("g.toml"));
    }
}
