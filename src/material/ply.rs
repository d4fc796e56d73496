//! 3D orthotropic ply elasticity: engineering constants, their validation, and the
//! compliance and stiffness matrices in the ply's material axes (1, 2, 3).
//!
//! Axes: 1 = fibre, 2 = in-plane transverse, 3 = through the thickness. Voigt order
//! `[11, 22, 33, 23, 13, 12]` with *engineering* shear strains γ_ij = 2ε_ij, so that
//! σ = C ε and ε = S σ with C = S⁻¹ symmetric.
//!
//! Poisson convention: ν_ij = −ε_j / ε_i under a uniaxial stress σ_i, with the reciprocity
//! ν_ij / E_i = ν_ji / E_j (so ν21 = ν12 E2 / E1, ν31 = ν13 E3 / E1, ν32 = ν23 E3 / E2).
//!
//! Units: moduli and strengths in MPa, density in t/mm³ (1.55 Mg/m³ = 1.55e-9 t/mm³).

use nalgebra::Matrix6;
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Yc of Table 1 of the source paper, MPa. Probably a misprint: see [`YC_CLASSIC`].
pub const YC_TABLE1: f64 = 26.8;

/// Yc of the classic T300/1034-C data set, MPa (38.9 ksi). Table 1 of the source paper
/// prints 26.8 MPa, which is smaller than Yt = 66.5 MPa — unusual for a polymer matrix in
/// transverse compression — and is probably this value with a misplaced decimal point.
pub const YC_CLASSIC: f64 = 268.2;

/// Strengths of a ply, all positive magnitudes in MPa.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlyStrengths {
    /// Longitudinal (fibre) tensile strength Xt.
    pub xt: f64,
    /// Longitudinal (fibre) compressive strength Xc, as a positive magnitude.
    pub xc: f64,
    /// In-plane transverse tensile strength Yt.
    pub yt: f64,
    /// In-plane transverse compressive strength Yc, as a positive magnitude.
    pub yc: f64,
    /// In-plane shear strength S.
    pub s: f64,
    /// Interlaminar normal (tensile) strength: Y of the Chang–Springer delamination criterion.
    /// Omitted in a case file: Yt (read as NaN until the case resolves it,
    /// `src/case/defaults.rs`).
    #[serde(default = "omitted", deserialize_with = "given")]
    pub interlaminar_normal: f64,
    /// Interlaminar shear strength: S of the Chang–Springer delamination criterion.
    /// Omitted in a case file: S.
    #[serde(default = "omitted", deserialize_with = "given")]
    pub interlaminar_shear: f64,
}

/// The mark of an omitted interlaminar strength (resolved when the case is read).
fn omitted() -> f64 {
    f64::NAN
}

/// A strength written in the file: any number but NaN (which marks an omitted one).
fn given<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_nan() {
        return Err(serde::de::Error::custom(
            "nan is not a strength: a positive value in MPa, or omit the key for the default",
        ));
    }
    Ok(v)
}

impl PlyStrengths {
    /// Checks every strength is positive and finite; field names are
    /// `materials.<name>.strengths.<field>`.
    fn validate(&self, name: &str) -> Result<()> {
        let fields = [
            ("xt", self.xt),
            ("xc", self.xc),
            ("yt", self.yt),
            ("yc", self.yc),
            ("s", self.s),
            ("interlaminar_normal", self.interlaminar_normal),
            ("interlaminar_shear", self.interlaminar_shear),
        ];
        for (field, value) in fields {
            positive(&format!("materials.{name}.strengths.{field}"), value, "MPa")?;
        }
        Ok(())
    }
}

/// Elastic constants, density and strengths of an orthotropic ply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlyMaterial {
    /// Young's modulus along the fibres E1, MPa.
    pub e1: f64,
    /// In-plane transverse Young's modulus E2, MPa.
    pub e2: f64,
    /// Through-thickness Young's modulus E3, MPa.
    pub e3: f64,
    /// Shear modulus G12 (fibre / in-plane transverse), MPa.
    pub g12: f64,
    /// Shear modulus G13 (fibre / thickness), MPa.
    pub g13: f64,
    /// Shear modulus G23 (in-plane transverse / thickness), MPa. Independent: it is *not*
    /// forced to E2 / (2(1 + ν23)).
    pub g23: f64,
    /// Major Poisson ratio ν12 = −ε2/ε1 under σ1.
    pub nu12: f64,
    /// Poisson ratio ν13 = −ε3/ε1 under σ1.
    pub nu13: f64,
    /// Poisson ratio ν23 = −ε3/ε2 under σ2.
    pub nu23: f64,
    /// Mass density, t/mm³.
    pub density: f64,
    /// Strengths, MPa.
    pub strengths: PlyStrengths,
}

impl PlyMaterial {
    /// A transversely isotropic ply (isotropic in the 2–3 plane):
    /// E3 = E2, G13 = G12, ν13 = ν12, G23 = E2 / (2(1 + ν23)).
    pub fn transversely_isotropic(
        e1: f64,
        e2: f64,
        g12: f64,
        nu12: f64,
        nu23: f64,
        density: f64,
        strengths: PlyStrengths,
    ) -> Self {
        Self {
            e1,
            e2,
            e3: e2,
            g12,
            g13: g12,
            g23: e2 / (2.0 * (1.0 + nu23)),
            nu12,
            nu13: nu12,
            nu23,
            density,
            strengths,
        }
    }

    /// Minor Poisson ratios (ν21, ν31, ν32) from reciprocity ν_ij / E_i = ν_ji / E_j.
    pub fn minor_poisson_ratios(&self) -> (f64, f64, f64) {
        (
            self.nu12 * self.e2 / self.e1,
            self.nu13 * self.e3 / self.e1,
            self.nu23 * self.e3 / self.e2,
        )
    }

    /// The determinant factor Δ = 1 − ν12ν21 − ν23ν32 − ν13ν31 − 2ν21ν32ν13 (equal to
    /// E1E2E3 · det of the normal block of the compliance).
    pub fn poisson_determinant(&self) -> f64 {
        let (nu21, nu31, nu32) = self.minor_poisson_ratios();
        1.0 - self.nu12 * nu21 - self.nu23 * nu32 - self.nu13 * nu31 - 2.0 * nu21 * nu32 * self.nu13
    }

    /// Checks the constants describe a physical (positive-definite) orthotropic solid.
    ///
    /// - E1, E2, E3, G12, G13, G23, ρ and every strength are positive and finite;
    /// - ν12, ν13, ν23 are finite with |ν12| < √(E1/E2), |ν13| < √(E1/E3), |ν23| < √(E2/E3)
    ///   (equivalently ν_ij ν_ji < 1);
    /// - Δ = 1 − ν12ν21 − ν23ν32 − ν13ν31 − 2ν21ν32ν13 > 0.
    ///
    /// With positive moduli, 1 − ν12ν21 > 0 and Δ > 0 are the leading principal minors of the
    /// normal block of S (Sylvester), so together they make S, and C = S⁻¹, positive definite.
    /// Errors name the field as `materials.<name>.<field>`, e.g. `materials.T300.nu23`; the Δ
    /// condition names `materials.<name>.nu12/nu13/nu23`.
    pub fn validate(&self, name: &str) -> Result<()> {
        let moduli = [
            ("e1", self.e1),
            ("e2", self.e2),
            ("e3", self.e3),
            ("g12", self.g12),
            ("g13", self.g13),
            ("g23", self.g23),
        ];
        for (field, value) in moduli {
            positive(&format!("materials.{name}.{field}"), value, "MPa")?;
        }
        positive(&format!("materials.{name}.density"), self.density, "t/mm³")?;
        self.strengths.validate(name)?;

        let ratios = [
            ("nu12", self.nu12, "e1", self.e1, "e2", self.e2),
            ("nu13", self.nu13, "e1", self.e1, "e3", self.e3),
            ("nu23", self.nu23, "e2", self.e2, "e3", self.e3),
        ];
        for (field, nu, ei, ei_value, ej, ej_value) in ratios {
            let field = format!("materials.{name}.{field}");
            if !nu.is_finite() {
                return Err(Error::invalid(field, nu, "a finite Poisson ratio"));
            }
            let bound = (ei_value / ej_value).sqrt();
            if nu.abs() >= bound {
                return Err(Error::invalid(
                    field,
                    nu,
                    format!("|ν| < sqrt({ei}/{ej}) = {bound} for a positive-definite compliance"),
                ));
            }
        }

        let delta = self.poisson_determinant();
        if delta.is_nan() || delta <= 0.0 {
            return Err(Error::invalid(
                format!("materials.{name}.nu12/nu13/nu23"),
                format!("{}/{}/{}", self.nu12, self.nu13, self.nu23),
                format!(
                    "Δ = 1 − ν12ν21 − ν23ν32 − ν13ν31 − 2ν21ν32ν13 > 0 for a positive-definite \
                     compliance, got Δ = {delta}"
                ),
            ));
        }
        Ok(())
    }

    /// Compliance S in material axes, Voigt `[11, 22, 33, 23, 13, 12]`, engineering shear:
    ///
    /// ```text
    ///     ⎡  1/E1    −ν21/E2  −ν31/E3                     ⎤
    ///     ⎢ −ν12/E1   1/E2    −ν32/E3                     ⎥
    /// S = ⎢ −ν13/E1  −ν23/E2   1/E3                       ⎥
    ///     ⎢                           1/G23               ⎥
    ///     ⎢                                 1/G13         ⎥
    ///     ⎣                                       1/G12   ⎦
    /// ```
    ///
    /// symmetric by reciprocity (ν21/E2 = ν12/E1, ...). The upper triangle is filled from the
    /// major ratios so that S is symmetric to the last bit.
    pub fn compliance(&self) -> Matrix6<f64> {
        let s12 = -self.nu12 / self.e1;
        let s13 = -self.nu13 / self.e1;
        let s23 = -self.nu23 / self.e2;
        let mut s = Matrix6::zeros();
        s[(0, 0)] = 1.0 / self.e1;
        s[(1, 1)] = 1.0 / self.e2;
        s[(2, 2)] = 1.0 / self.e3;
        s[(0, 1)] = s12;
        s[(1, 0)] = s12;
        s[(0, 2)] = s13;
        s[(2, 0)] = s13;
        s[(1, 2)] = s23;
        s[(2, 1)] = s23;
        s[(3, 3)] = 1.0 / self.g23;
        s[(4, 4)] = 1.0 / self.g13;
        s[(5, 5)] = 1.0 / self.g12;
        s
    }

    /// Stiffness C = S⁻¹ in material axes, Voigt `[11, 22, 33, 23, 13, 12]`, engineering
    /// shear, in closed form (Δ as in [`PlyMaterial::poisson_determinant`]):
    ///
    /// ```text
    /// C11 = E1 (1 − ν23ν32) / Δ      C12 = E1 (ν21 + ν31ν23) / Δ
    /// C22 = E2 (1 − ν13ν31) / Δ      C13 = E1 (ν31 + ν21ν32) / Δ
    /// C33 = E3 (1 − ν12ν21) / Δ      C23 = E2 (ν32 + ν12ν31) / Δ
    /// C44 = G23,  C55 = G13,  C66 = G12
    /// ```
    ///
    /// Only meaningful for a material that passes [`PlyMaterial::validate`] (Δ > 0).
    pub fn stiffness(&self) -> Matrix6<f64> {
        let (nu21, nu31, nu32) = self.minor_poisson_ratios();
        let delta = self.poisson_determinant();
        let c11 = self.e1 * (1.0 - self.nu23 * nu32) / delta;
        let c22 = self.e2 * (1.0 - self.nu13 * nu31) / delta;
        let c33 = self.e3 * (1.0 - self.nu12 * nu21) / delta;
        let c12 = self.e1 * (nu21 + nu31 * self.nu23) / delta;
        let c13 = self.e1 * (nu31 + nu21 * nu32) / delta;
        let c23 = self.e2 * (nu32 + self.nu12 * nu31) / delta;
        let mut c = Matrix6::zeros();
        c[(0, 0)] = c11;
        c[(1, 1)] = c22;
        c[(2, 2)] = c33;
        c[(0, 1)] = c12;
        c[(1, 0)] = c12;
        c[(0, 2)] = c13;
        c[(2, 0)] = c13;
        c[(1, 2)] = c23;
        c[(2, 1)] = c23;
        c[(3, 3)] = self.g23;
        c[(4, 4)] = self.g13;
        c[(5, 5)] = self.g12;
        c
    }
}

/// T300/1034-C graphite/epoxy, Table 1 of the source paper (Chang & Springer's data):
///
/// E1 = 146800, E2 = E3 = 11400, G12 = G13 = 6184, G23 = 4380 MPa, ν12 = ν13 = ν23 = 0.3,
/// ρ = 1.55e-9 t/mm³ (1.55 Mg/m³), Xt = 1730, Xc = 1380, Yt = 66.5, S = 133.7 MPa.
///
/// `yc` is the caller's choice: Table 1 prints [`YC_TABLE1`] = 26.8 MPa, probably a misprint
/// for [`YC_CLASSIC`] = 268.2 MPa (38.9 ksi) of the classic data set. Keep the choice explicit
/// and report it with results.
///
/// Assumption: the paper gives no separate interlaminar strengths, so the Chang–Springer
/// delamination strengths are taken as the in-plane transverse ones: interlaminar Y = Yt =
/// 66.5 MPa and interlaminar S = S = 133.7 MPa.
///
/// G23 = 4380 MPa is the table's value (close to, but not forced to, E2/(2(1 + ν23)) ≈ 4385).
/// The result is not validated here (a bad `yc` is caught by [`PlyMaterial::validate`]).
pub fn t300_1034c(yc: f64) -> PlyMaterial {
    let yt = 66.5;
    let s = 133.7;
    PlyMaterial {
        e1: 146_800.0,
        e2: 11_400.0,
        e3: 11_400.0,
        g12: 6184.0,
        g13: 6184.0,
        g23: 4380.0,
        nu12: 0.3,
        nu13: 0.3,
        nu23: 0.3,
        density: 1.55e-9,
        strengths: PlyStrengths {
            xt: 1730.0,
            xc: 1380.0,
            yt,
            yc,
            s,
            interlaminar_normal: yt,
            interlaminar_shear: s,
        },
    }
}

/// Err unless `value` is positive and finite.
fn positive(field: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            value,
            format!("a positive, finite value in {unit}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t300() -> PlyMaterial {
        t300_1034c(YC_CLASSIC)
    }

    /// Asserts `result` is an InvalidInput whose message contains every piece of `parts`.
    fn assert_invalid(result: Result<()>, parts: &[&str]) {
        let err = result.expect_err("validation should fail");
        assert!(
            matches!(err, Error::InvalidInput { .. }),
            "wrong variant: {err:?}"
        );
        let text = err.to_string();
        for part in parts {
            assert!(text.contains(part), "`{text}` does not contain `{part}`");
        }
    }

    #[test]
    fn t300_is_valid_and_matches_table_1() {
        let m = t300();
        m.validate("T300").unwrap();
        assert_eq!(m.e1, 146_800.0);
        assert_eq!(m.g23, 4380.0);
        assert_eq!(m.strengths.yc, YC_CLASSIC);
        assert_eq!(t300_1034c(YC_TABLE1).strengths.yc, 26.8);
        t300_1034c(YC_TABLE1).validate("T300").unwrap();
        assert_eq!(m.strengths.interlaminar_normal, m.strengths.yt);
        assert_eq!(m.strengths.interlaminar_shear, m.strengths.s);
    }

    #[test]
    fn compliance_times_stiffness_is_identity() {
        // The closed-form C against the assembled S: entries of C·S are O(1) sums of terms
        // up to C11·S11 ≈ 1 with cancellation between terms of size ≈ E1/E2 ≈ 13, so 1e-12
        // leaves ~4 decades above double-precision round-off.
        for m in [
            t300(),
            PlyMaterial {
                e3: 9000.0,
                g13: 5000.0,
                nu13: 0.25,
                nu23: 0.45,
                ..t300()
            },
        ] {
            let product = m.compliance() * m.stiffness();
            let error = (product - Matrix6::identity()).abs().max();
            assert!(error < 1e-12, "C·S − I = {error:e}");
        }
    }

    #[test]
    fn stiffness_is_symmetric_positive_definite() {
        let c = t300().stiffness();
        // Symmetry is exact by construction (both triangles written from one value).
        assert_eq!(c, c.transpose());
        let eigen = c.symmetric_eigen();
        assert!(eigen.eigenvalues.iter().all(|&l| l > 0.0), "{eigen:?}");
        assert!(c.cholesky().is_some());
    }

    #[test]
    fn transversely_isotropic_fills_the_dependent_constants() {
        let m = PlyMaterial::transversely_isotropic(
            146_800.0,
            11_400.0,
            6184.0,
            0.3,
            0.3,
            1.55e-9,
            t300().strengths,
        );
        assert_eq!(m.e3, m.e2);
        assert_eq!(m.g13, m.g12);
        assert_eq!(m.nu13, m.nu12);
        // G23 = E2/(2(1+ν23)) = 11400/2.6; one division, so relative round-off ~1e-16.
        assert!((m.g23 - 11_400.0 / 2.6).abs() < 1e-12 * m.g23);
        m.validate("ti").unwrap();
    }

    #[test]
    fn validation_rejects_nu23_above_its_bound() {
        // E2 = E3, so |ν23| must be < 1.
        let m = PlyMaterial {
            nu23: 1.2,
            ..t300()
        };
        assert_invalid(
            m.validate("T300"),
            &["materials.T300.nu23", "1.2", "sqrt(e2/e3)"],
        );
    }

    #[test]
    fn validation_rejects_negative_modulus() {
        let m = PlyMaterial { e1: -1.0, ..t300() };
        assert_invalid(m.validate("T300"), &["materials.T300.e1 = -1", "positive"]);
    }

    #[test]
    fn validation_rejects_zero_density() {
        let m = PlyMaterial {
            density: 0.0,
            ..t300()
        };
        assert_invalid(m.validate("T300"), &["materials.T300.density = 0", "t/mm³"]);
    }

    #[test]
    fn validation_rejects_nu12_too_big() {
        // sqrt(E1/E2) = sqrt(146800/11400) ≈ 3.59.
        let m = PlyMaterial {
            nu12: 4.0,
            ..t300()
        };
        assert_invalid(
            m.validate("T300"),
            &["materials.T300.nu12 = 4", "sqrt(e1/e2)"],
        );
    }

    #[test]
    fn validation_rejects_non_finite_values() {
        let m = PlyMaterial {
            g23: f64::INFINITY,
            ..t300()
        };
        assert_invalid(m.validate("T300"), &["materials.T300.g23 = inf"]);
        let m = PlyMaterial {
            nu13: f64::NAN,
            ..t300()
        };
        assert_invalid(m.validate("T300"), &["materials.T300.nu13 = NaN", "finite"]);
    }

    #[test]
    fn validation_rejects_bad_strength() {
        let m = t300_1034c(-26.8);
        assert_invalid(m.validate("T300"), &["materials.T300.strengths.yc = -26.8"]);
        let mut m = t300();
        m.strengths.interlaminar_shear = 0.0;
        assert_invalid(
            m.validate("T300"),
            &["materials.T300.strengths.interlaminar_shear = 0"],
        );
    }

    #[test]
    fn validation_rejects_negative_poisson_determinant() {
        // Isotropic with ν = 0.6: each |ν| < 1 passes, but Δ = (1 + ν)²(1 − 2ν) = −0.512.
        let m = PlyMaterial {
            e1: 1000.0,
            e2: 1000.0,
            e3: 1000.0,
            nu12: 0.6,
            nu13: 0.6,
            nu23: 0.6,
            ..t300()
        };
        assert_invalid(
            m.validate("iso"),
            &["materials.iso.nu12/nu13/nu23 = 0.6/0.6/0.6", "Δ = -0.512"],
        );
    }

    #[test]
    fn serde_round_trip_and_unknown_fields_rejected() {
        let m = t300();
        let text = serde_json::to_string(&m).unwrap();
        let back: PlyMaterial = serde_json::from_str(&text).unwrap();
        assert_eq!(back, m);
        let bad = text.replacen("\"e1\"", "\"E1x\"", 1);
        assert!(serde_json::from_str::<PlyMaterial>(&bad).is_err());
    }
}
