//! Corrected beam theory of the delamination specimens: the crack-length correction for the
//! root rotation of the arms (Williams 1989; Hashemi, Kinloch & Williams 1990; ASTM D5528),
//! shared by the DCB and ENF verification tests.

/// χ of the crack-length correction a + χh of an arm of an orthotropic DCB:
///
/// ```text
/// χ = √( E₁₁/(11 G₁₃) · (3 − 2 (Γ/(1 + Γ))²) ),   Γ = 1.18 √(E₁₁ E₂₂) / G₁₃
/// ```
pub fn root_rotation_chi(e11: f64, e22: f64, g13: f64) -> f64 {
    let gamma = 1.18 * (e11 * e22).sqrt() / g13;
    (e11 / (11.0 * g13) * (3.0 - 2.0 * (gamma / (1.0 + gamma)).powi(2))).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An isotropic arm (E11 = E22, G = E/2.6): Γ = 1.18 · 2.6 = 3.068, and χ follows; a
    /// shear-rigid arm (G → ∞) needs no correction.
    #[test]
    fn limits() {
        let e = 1.0e5;
        let g = e / 2.6;
        let gamma: f64 = 1.18 * 2.6;
        let expected = (2.6 / 11.0 * (3.0 - 2.0 * (gamma / (1.0 + gamma)).powi(2))).sqrt();
        assert!((root_rotation_chi(e, e, g) - expected).abs() < 1e-12);
        assert!(root_rotation_chi(e, e, 1e30) < 1e-10);
    }
}
