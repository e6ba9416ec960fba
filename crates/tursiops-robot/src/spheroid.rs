//! The added mass of a prolate spheroid from Lamb's k-factors: what a torpedo-shaped
//! hull (the REMUS 100, any body of revolution) carries in potential flow.

/// The added mass of a prolate spheroid of semi-axes `a` (along x, the long one) and
/// `b = c` in a fluid of density `rho`, as the diagonal `[surge, sway, heave]` in kg and
/// `[pitch, yaw]` in kg m^2 about its centre. With the displaced mass
/// `m = 4/3 pi rho a b^2` and its moment of inertia about a transverse axis
/// `I = m (a^2 + b^2) / 5`, the added mass is `k1 m` in surge, `k2 m` across and
/// `k' I` in pitch and yaw (Lamb, *Hydrodynamics*, 6th ed. 1932, sec. 373; Imlay, DTMB
/// Report 1528, 1961; Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
/// Control*, 2nd ed. 2021, sec. 8.4.2), with the eccentricity `e = sqrt(1 - (b/a)^2)` and
///
/// * `alpha_0 = 2 (1 - e^2) / e^3 (1/2 ln((1 + e)/(1 - e)) - e)`,
/// * `beta_0 = 1/e^2 - (1 - e^2) / (2 e^3) ln((1 + e)/(1 - e))`,
/// * `k1 = alpha_0 / (2 - alpha_0)`, `k2 = beta_0 / (2 - beta_0)`,
/// * `k' = e^4 (beta_0 - alpha_0) / ((2 - e^2) (2 e^2 - (2 - e^2) (beta_0 - alpha_0)))`.
///
/// Potential flow gives a spheroid no added inertia in roll; a hull's fins and
/// appendages do, and a model states it separately. Returns `None` unless
/// `a >= b > 0` and `rho > 0`, all finite. A sphere (`a = b`) gets its limit: half the
/// displaced mass in every direction, no rotational added inertia.
///
/// ```
/// use tursiops_robot::prolate_spheroid_added_mass;
/// // Lamb's table at a/b = 2: k1 0.210, k2 0.704, k' 0.240.
/// let [surge, sway, heave, pitch, yaw] = prolate_spheroid_added_mass(2.0, 1.0, 1.0).unwrap();
/// let m = 4.0 / 3.0 * std::f64::consts::PI * 2.0;
/// assert!((surge / m - 0.210).abs() < 1e-3 && (sway / m - 0.704).abs() < 1e-3);
/// assert_eq!(sway, heave);
/// assert!((yaw / m - 0.240).abs() < 1e-3 && pitch == yaw); // I = m (a^2 + b^2) / 5 = m here
/// ```
#[must_use]
pub fn prolate_spheroid_added_mass(a: f64, b: f64, rho: f64) -> Option<[f64; 5]> {
    if !(a.is_finite() && b.is_finite() && rho.is_finite() && b > 0.0 && a >= b && rho > 0.0) {
        return None;
    }
    let m = 4.0 / 3.0 * std::f64::consts::PI * rho * a * b * b;
    let inertia = m * (a * a + b * b) / 5.0;
    let e2 = 1.0 - (b / a) * (b / a);
    // Near the sphere the logarithms cancel to many digits: take the sphere's limit
    // below an eccentricity of 1e-4 (their series' first terms change k by about e^2).
    if e2 < 1e-8 {
        return Some([0.5 * m, 0.5 * m, 0.5 * m, 0.0, 0.0]);
    }
    let e = e2.sqrt();
    let log = ((1.0 + e) / (1.0 - e)).ln();
    let alpha_0 = 2.0 * (1.0 - e2) / (e2 * e) * (0.5 * log - e);
    let beta_0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e2 * e) * log;
    let k1 = alpha_0 / (2.0 - alpha_0);
    let k2 = beta_0 / (2.0 - beta_0);
    let d = beta_0 - alpha_0;
    let k_prime = e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d));
    Some([k1 * m, k2 * m, k2 * m, k_prime * inertia, k_prime * inertia])
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly by design

    use super::prolate_spheroid_added_mass;

    /// Lamb's table (Hydrodynamics, sec. 373) of k1, k2 and k' against a/b, given to three
    /// decimals at rounded ratios (2.99 for 3): agreement within 2.5e-3.
    #[test]
    fn the_k_factors_are_lambs_table() {
        for (ratio, k1, k2, kp) in [
            (1.50, 0.305, 0.621, 0.094),
            (2.00, 0.209, 0.704, 0.240),
            (2.99, 0.122, 0.803, 0.465),
            (4.99, 0.059, 0.895, 0.701),
            (8.01, 0.029, 0.945, 0.840),
            (9.97, 0.021, 0.960, 0.883),
        ] {
            let [s, w, h, p, y] = prolate_spheroid_added_mass(ratio, 1.0, 1.0).unwrap();
            let m = 4.0 / 3.0 * std::f64::consts::PI * ratio;
            let inertia = m * (ratio * ratio + 1.0) / 5.0;
            assert!((s / m - k1).abs() < 2.5e-3, "{ratio}: k1 {}", s / m);
            assert!((w / m - k2).abs() < 2.5e-3, "{ratio}: k2 {}", w / m);
            assert_eq!(w, h);
            assert!(
                (y / inertia - kp).abs() < 2e-3,
                "{ratio}: k' {}",
                y / inertia
            );
            assert_eq!(p, y);
        }
    }

    /// The REMUS 100's added mass as Fossen's simulator computes it (1.6 m by 0.19 m,
    /// sea water of 1026 kg/m^3; reference/remus100-fossen.toml's script).
    #[test]
    fn the_remus_100_gets_fossens_added_mass() {
        let [s, w, h, p, y] = prolate_spheroid_added_mass(0.8, 0.095, 1026.0).unwrap();
        let want = [
            0.838_908_593_337_765_2,
            29.437_636_615_737_27,
            3.426_210_114_723_613_5,
        ];
        for (got, want) in [
            (s, want[0]),
            (w, want[1]),
            (h, want[1]),
            (p, want[2]),
            (y, want[2]),
        ] {
            assert!((got - want).abs() <= 1e-12 * want, "{got} against {want}");
        }
    }

    /// Continuous into the sphere's limit, and refused outside its domain.
    #[test]
    fn near_the_sphere_it_tends_to_half_the_displaced_mass() {
        let m = 4.0 / 3.0 * std::f64::consts::PI;
        let [s, w, _, _, y] = prolate_spheroid_added_mass(1.0 + 1e-3, 1.0, 1.0).unwrap();
        assert!(
            (s / m - 0.5).abs() < 2e-3 && (w / m - 0.5).abs() < 2e-3,
            "{s} {w}"
        );
        assert!(y.abs() < 1e-3 * m, "{y}");
        assert_eq!(
            prolate_spheroid_added_mass(1.0, 1.0, 1.0),
            Some([0.5 * m, 0.5 * m, 0.5 * m, 0.0, 0.0])
        );
        for (a, b, rho) in [
            (1.0, 2.0, 1.0),
            (1.0, 0.0, 1.0),
            (f64::NAN, 1.0, 1.0),
            (2.0, 1.0, -1.0),
        ] {
            assert_eq!(prolate_spheroid_added_mass(a, b, rho), None);
        }
    }
}
