//! Blade elements along a fin's span (`blade_elements`) and the skin friction of its faces
//! (`skin_friction_coefficient`), against values worked by hand on the dolphin's left
//! pectoral fin held level (normal +z, chord +x, span +y from the root at the body's side
//! to the tip 0.2 m outboard).

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use tursiops_hydro::quasi_steady::DragInflow;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, ModelSpec, QuasiSteady};
mod support;

use support::{component, dolphin_at_rest};
use tursiops_robot::Vec3;

const RHO: f64 = 1000.0;
const AREA: f64 = 0.02;
const SPAN: f64 = 0.2;

fn elements(n: usize) -> QuasiSteady {
    QuasiSteady {
        blade_elements: n,
        ..QuasiSteady::default()
    }
}

#[test]
fn a_translating_fin_in_strips_feels_what_the_whole_fin_feels() {
    let (robot, k, _) = dolphin_at_rest();
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.05, -0.1),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &k, &body, 0.0);
    let whole = elements(1).wrench(&input);
    for n in [2, 7, 40] {
        let strips = elements(n).wrench(&input);
        for (a, b) in [(strips.force, whole.force), (strips.torque, whole.torque)] {
            assert!(
                (a - b).norm() <= 1e-12 * (1.0 + b.norm()),
                "n {n}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn a_fin_flapping_about_its_root_has_four_thirds_the_force_three_quarters_out() {
    let (robot, mut k, left) = dolphin_at_rest();
    // The fin turns about its root's chordwise axis at omega: the normal velocity grows
    // linearly from the root (0) to the tip (omega s); the chordwise inflow is zero, so the
    // plate law leaves only the broadside term, -1/2 rho C_N dS |u_n| u_n along the normal.
    let omega = 2.0;
    let fin = &mut k.surfaces[left];
    assert_eq!(fin.span, Vec3::new(0.0, 1.0, 0.0));
    let rotation = Vec3::new(omega, 0.0, 0.0);
    fin.angular_velocity_rad_s = rotation;
    fin.velocity_m_s = rotation.cross(&(fin.span * (0.5 * SPAN)));
    let root = fin.position_m - fin.span * (0.5 * SPAN);
    let body = BodyState::default();
    let c_n = QuasiSteady::default().normal_force_coefficient;
    // At the centroid: u_n = omega s / 2.
    let whole = component(&elements(1), &robot, &k, &body, "pectoral_left_lift");
    let u = omega * 0.5 * SPAN;
    let want = -0.5 * RHO * AREA * c_n * u * u;
    assert!((whole.force.z - want).abs() < 1e-12, "{:?}", whole.force);
    for n in [5usize, 50] {
        let f = component(&elements(n), &robot, &k, &body, "pectoral_left_lift");
        let nf = n as f64;
        // Midpoint sums: sum (j + 1/2)^2 = N^3/3 - N/12, sum (j + 1/2)^3 = N^4/4 - N^2/8.
        let ratio = 4.0 * (1.0 / 3.0 - 1.0 / (12.0 * nf * nf));
        assert!(
            (f.force.z / whole.force.z - ratio).abs() < 1e-12,
            "n {n}: {} vs {ratio}",
            f.force.z / whole.force.z
        );
        assert!(f.force.x.abs() < 1e-15 && f.force.y.abs() < 1e-15);
        // The centre of the force from the root: (1/4 - 1/(8N^2)) / (1/3 - 1/(12N^2)) s.
        let about_root = f.torque - root.cross(&f.force);
        let centre = about_root.norm() / f.force.norm();
        let want = (0.25 - 1.0 / (8.0 * nf * nf)) / (1.0 / 3.0 - 1.0 / (12.0 * nf * nf)) * SPAN;
        assert!((centre - want).abs() < 1e-12, "n {n}: {centre} vs {want}");
    }
    // Tending to 4/3 of the force at 3/4 of the span.
    let f = component(&elements(400), &robot, &k, &body, "pectoral_left_lift");
    assert!((f.force.z / whole.force.z - 4.0 / 3.0).abs() < 1e-5);
}

#[test]
fn spanwise_sliding_meets_skin_friction_only() {
    let (robot, k, _) = dolphin_at_rest();
    let c_f = 0.006;
    let model = QuasiSteady {
        drag_inflow: DragInflow::Chordwise,
        skin_friction_coefficient: c_f,
        ..QuasiSteady::default()
    };
    let v = 0.2;
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.0, v, 0.0),
        ..BodyState::default()
    };
    // Both faces: -1/2 rho C_f 2 S |v| v along the span.
    let drag = component(&model, &robot, &k, &body, "pectoral_left_drag").force;
    let want = Vec3::new(0.0, -0.5 * RHO * c_f * 2.0 * AREA * v * v, 0.0);
    assert!((drag - want).norm() < 1e-15, "{drag:?} vs {want:?}");
    let lift = component(&model, &robot, &k, &body, "pectoral_left_lift").force;
    assert_eq!(lift, Vec3::zeros());
    // Without friction the spanwise slide is free.
    let frictionless = QuasiSteady {
        skin_friction_coefficient: 0.0,
        ..model.clone()
    };
    let drag = component(&frictionless, &robot, &k, &body, "pectoral_left_drag").force;
    assert_eq!(drag, Vec3::zeros());
    // And at rest nothing at all.
    let rest = model.wrench(&ForceInput::new(&robot, &k, &BodyState::default(), 0.0));
    assert_eq!(rest.force, Vec3::zeros());
}

#[test]
fn model_files_check_the_element_count_and_friction() {
    let base = |extra: &str| {
        format!(
            "name = \"t\"\ndescription = \"t\"\n[[component]]\ntype = \"quasi-steady\"\nmoment_damping_n_m_s2 = [0.05, 0.5, 0.5]\n{extra}\n"
        )
    };
    let path = Path::new("m.toml");
    let q = ModelSpec::from_toml(
        &base("blade_elements = 8\nskin_friction_coefficient = 0.005"),
        path,
    )
    .unwrap()
    .quasi_steady()
    .unwrap();
    assert_eq!((q.blade_elements, q.skin_friction_coefficient), (8, 0.005));
    for (extra, key) in [
        ("blade_elements = 0", "component[0].blade_elements"),
        (
            "skin_friction_coefficient = -0.01",
            "component[0].skin_friction_coefficient",
        ),
    ] {
        let err = ModelSpec::from_toml(&base(extra), path)
            .and_then(|s| s.build_for_mass(15.0).map(|_| ()))
            .expect_err(extra)
            .to_string();
        assert!(err.contains(key) && err.contains("m.toml"), "{err}");
    }
}

/// `include_caudal = false` leaves the fluke to another component: its lift, drag and
/// pressure are gone, and what remains is exactly the rest of the model.
#[test]
fn a_quasi_steady_component_without_the_caudal_fin_is_the_rest_of_the_model() {
    let (robot, k, _) = dolphin_at_rest();
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.05, -0.1),
        angular_velocity_rad_s: Vec3::new(0.0, 0.1, 0.2),
        ..BodyState::default()
    };
    let input = ForceInput::new(&robot, &k, &body, 0.0);
    for n in [1, 8] {
        let all = elements(n);
        let without = QuasiSteady {
            include_caudal: false,
            ..elements(n)
        };
        let mut rest = tursiops_hydro::Wrench::zero();
        let mut caudal = tursiops_hydro::Wrench::zero();
        all.for_each_component(&input, &mut |name, w| {
            if name.starts_with("caudal") {
                caudal += w;
            } else {
                rest += w;
            }
        });
        assert!(
            caudal.force.norm() > 1e-3,
            "the fluke feels something: {caudal:?}"
        );
        let mut names = Vec::new();
        without.for_each_component(&input, &mut |name, _| names.push(name.to_string()));
        assert!(names.iter().all(|n| !n.starts_with("caudal")), "{names:?}");
        let w = without.wrench(&input);
        for (a, b) in [(w.force, rest.force), (w.torque, rest.torque)] {
            assert!(
                (a - b).norm() <= 1e-12 * (1.0 + b.norm()),
                "n {n}: {a:?} vs {b:?}"
            );
        }
    }
}
