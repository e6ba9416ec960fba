//! The dolphin with the mass properties its geometry gives (`robots/dolphin-physical.*`):
//! a quarter of eq. 51's inertia and Lamb's added mass of a spheroid of its length and
//! volume in place of Table 2's. The smaller sway added mass shrinks the destabilising
//! Munk moment, and the default model's straight path becomes directionally stable.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{ModelSpec, Robot, Simulation};

fn robots() -> (Robot, Robot) {
    (
        Robot::load("robots/dolphin.hydro.toml").unwrap(),
        Robot::load("robots/dolphin-physical.hydro.toml").unwrap(),
    )
}

#[test]
fn the_physical_variant_has_a_quarter_of_eq_51_and_lambs_added_mass() {
    let (paper, physical) = robots();
    let (a, b) = (paper.rigid_body(), physical.rigid_body());
    assert!((a.mass_kg - b.mass_kg).abs() < 1e-12 && b.com_m.norm() < 1e-9);
    for i in 0..3 {
        let (x, y) = (a.inertia_kg_m2[(i, i)], b.inertia_kg_m2[(i, i)]);
        assert!((y - x / 4.0).abs() < 1e-9, "axis {i}: {y} against {x} / 4");
    }
    let lamb = tursiops::robot::prolate_spheroid_added_mass(0.5055, 0.084223, 1000.0).unwrap();
    let m = physical.added_mass().diagonal;
    assert_eq!([m[0], m[1], m[2], m[4], m[5]], lamb);
    // Slender-body theory's bound: the sway added mass near the displaced mass, not 1.38 times.
    assert!(
        (m[1] / b.mass_kg - 0.917).abs() < 0.005,
        "{}",
        m[1] / b.mass_kg
    );
    assert!(paper.added_mass().diagonal[1] / a.mass_kg > 1.37);
}

#[test]
fn the_default_model_is_directionally_stable_on_the_physical_dolphin() {
    let (paper, physical) = robots();
    let spec = ModelSpec::paper().unwrap();
    let slowest = |robot: &Robot| {
        let s = Simulation::new(robot.clone(), Box::new(spec.build(robot).unwrap()))
            .duration_s(60.0)
            .stability()
            .unwrap();
        s.eigenvalues
            .iter()
            .map(|e| e[0])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (a, b) = (slowest(&paper), slowest(&physical));
    assert!(a > 0.05, "Table 2's: unstable ({a})");
    assert!(b < -0.02, "the geometry's: stable ({b})");
}
