//! Fuzzing of the reference loader with proptest: arbitrary text and random mutations of
//! the paper's reference file must load or fail with an error, never panic, for the fuzz
//! budget of `tests/support/mutation.rs` (4096 cases per target in CI).

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use proptest::prelude::*;
use tursiops_calibrate::{PAPER_REFERENCE, Reference};

#[path = "../../../tests/support/mutation.rs"]
mod mutation;
use mutation::{apply, mutation};

proptest! {
    #![proptest_config(mutation::fuzz_config())]

    #[test]
    fn reference_loader_never_panics(m in prop::collection::vec(mutation(), 1..4)) {
        if let Ok(r) = Reference::from_toml(&apply(PAPER_REFERENCE, &m), Path::new("r.toml")) {
            for s in &r.series {
                let _ = s.cases();
            }
        }
    }

    #[test]
    fn reference_loader_never_panics_on_arbitrary_text(s in "\\PC{0,400}") {
        let _ = Reference::from_toml(&s, Path::new("r.toml"));
    }

    #[test]
    fn csv_points_never_panic(m in prop::collection::vec(mutation(), 1..4)) {
        let csv = "# measured\npattern,pectoral_frequency_hz,head_offset_deg,radius_m,yaw_rate_rad_s\nIII,1,20,1.6,\nIV,1.5,30,,0.3\n";
        if let Ok(r) = Reference::from_csv(&apply(csv, &m), Path::new("p.csv")) {
            assert!(!r.point.is_empty());
        }
    }
}
