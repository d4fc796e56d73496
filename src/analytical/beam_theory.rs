//! Corrected beam theory of the delamination specimens: the crack-length correction for the
//! root rotation of the arms (Williams 1989; Hashemi, Kinloch & Williams 1990; ASTM D5528),
//! shared by the DCB and ENF verification tests, and the corrected-beam-theory compliance and
//! critical load of the DCB, ENF and MMB ([`Arms`]).

/// χ of the crack-length correction a + χh of an arm of an orthotropic DCB:
///
/// ```text
/// χ = √( E₁₁/(11 G₁₃) · (3 − 2 (Γ/(1 + Γ))²) ),   Γ = 1.18 √(E₁₁ E₂₂) / G₁₃
/// ```
pub fn root_rotation_chi(e11: f64, e22: f64, g13: f64) -> f64 {
    let gamma = 1.18 * (e11 * e22).sqrt() / g13;
    (e11 / (11.0 * g13) * (3.0 - 2.0 * (gamma / (1.0 + gamma)).powi(2))).sqrt()
}

/// Two equal arms of a mid-plane delamination specimen: modulus E₁₁ (MPa), width b and arm
/// thickness h (mm), and the root-rotation offset χh (mm, [`root_rotation_chi`] × h).
///
/// With I = b h³/12 and a the crack length from the loading point (DCB) or from the support
/// (ENF, MMB; span 2L, lever length c):
///
/// ```text
/// DCB   C = 2 (a + χh)³/(3 E I),                     G/P² = (a + χh)²/(b E I)
/// ENF   C = (2L³ + 3 a_e³)/(8 E b h³),               G/P² = 9 a_e²/(16 b² E h³),   a_e = a + 0.42 χh
/// MMB   C = [4(3c − L)²(a + χh)³ + (c + L)²(3 a_e³ + 2L³)]/(8 E b h³ L²)
///       G_I/P² = 12 (3c − L)² (a + χh)²/(16 b² h³ L² E),   G_II/P² = 9 (c + L)² a_e²/(16 b² h³ L² E)
/// ```
///
/// (Williams 1989; Wang & Williams 1992; Reeder & Crews 1990, ASTM D6671 — P the lever load,
/// C its load point's compliance.) A crack grows at G = G_c: P_c(a) = √(G_c / (G/P²)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arms {
    /// E₁₁ (MPa).
    pub e11: f64,
    /// Width b (mm).
    pub b: f64,
    /// Arm thickness h (mm).
    pub h: f64,
    /// Root-rotation offset χh (mm).
    pub chi_h: f64,
}

/// The loading of a specimen, for [`Arms::compliance`] and [`Arms::release_rates`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Loading {
    /// Double cantilever beam (mode I).
    Dcb,
    /// End-notched flexure with half span L (mode II).
    Enf {
        /// Half span L (mm).
        half_span: f64,
    },
    /// Mixed-mode bending with half span L and lever length c.
    Mmb {
        /// Half span L (mm).
        half_span: f64,
        /// Lever length c (mm).
        lever: f64,
    },
}

impl Arms {
    /// Load-point compliance C(a) (mm/N).
    pub fn compliance(&self, loading: Loading, a: f64) -> f64 {
        let (e, b, h) = (self.e11, self.b, self.h);
        let ae = a + 0.42 * self.chi_h;
        match loading {
            Loading::Dcb => 2.0 * (a + self.chi_h).powi(3) / (3.0 * e * b * h.powi(3) / 12.0),
            Loading::Enf { half_span: l } => {
                (2.0 * l.powi(3) + 3.0 * ae.powi(3)) / (8.0 * e * b * h.powi(3))
            }
            Loading::Mmb {
                half_span: l,
                lever: c,
            } => {
                (4.0 * (3.0 * c - l).powi(2) * (a + self.chi_h).powi(3)
                    + (c + l).powi(2) * (3.0 * ae.powi(3) + 2.0 * l.powi(3)))
                    / (8.0 * e * b * h.powi(3) * l * l)
            }
        }
    }

    /// (G_I/P², G_II/P²) at crack length a (N/mm per N²).
    pub fn release_rates(&self, loading: Loading, a: f64) -> (f64, f64) {
        let (e, b, h) = (self.e11, self.b, self.h);
        let ae = a + 0.42 * self.chi_h;
        match loading {
            Loading::Dcb => (
                (a + self.chi_h).powi(2) / (b * e * b * h.powi(3) / 12.0),
                0.0,
            ),
            Loading::Enf { .. } => (0.0, 9.0 * ae * ae / (16.0 * b * b * e * h.powi(3))),
            Loading::Mmb {
                half_span: l,
                lever: c,
            } => {
                let d = 16.0 * b * b * h.powi(3) * l * l * e;
                (
                    12.0 * (3.0 * c - l).powi(2) * (a + self.chi_h).powi(2) / d,
                    9.0 * (c + l).powi(2) * ae * ae / d,
                )
            }
        }
    }

    /// Mode ratio β = G_II/G at crack length a.
    pub fn mode_ratio(&self, loading: Loading, a: f64) -> f64 {
        let (i, ii) = self.release_rates(loading, a);
        ii / (i + ii)
    }

    /// Critical load P_c(a) = √(G_c/(G/P²)) for a toughness `toughness(β)` of the mode ratio.
    pub fn critical_load(&self, loading: Loading, a: f64, toughness: impl Fn(f64) -> f64) -> f64 {
        let (i, ii) = self.release_rates(loading, a);
        (toughness(ii / (i + ii)) / (i + ii)).sqrt()
    }
}

/// The Benzeggagh–Kenane toughness G_Ic + (G_IIc − G_Ic) β^η at mode ratio β.
pub fn benzeggagh_kenane(g_ic: f64, g_iic: f64, eta: f64, beta: f64) -> f64 {
    g_ic + (g_iic - g_ic) * beta.powf(eta)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The MMB reduces to the DCB's mode I and the ENF's mode II parts (Reeder & Crews'
    /// superposition): at any c, G_I/P² is the DCB's at the load (3c − L)/(4L) P and G_II/P²
    /// the ENF's at (c + L)/L P; the MMB compliance at c = L/3 (no mode I) is the ENF's
    /// scaled by ((c + L)/L)².
    #[test]
    fn mmb_is_the_sum_of_its_dcb_and_enf_parts() {
        let arms = Arms {
            e11: 1.2e5,
            b: 25.0,
            h: 1.5,
            chi_h: 1.8,
        };
        let (l, c, a) = (50.0, 40.0, 33.0);
        let mmb = Loading::Mmb {
            half_span: l,
            lever: c,
        };
        let (gi, gii) = arms.release_rates(mmb, a);
        let (gd, _) = arms.release_rates(Loading::Dcb, a);
        let (_, ge) = arms.release_rates(Loading::Enf { half_span: l }, a);
        let pi = (3.0 * c - l) / (4.0 * l);
        let pii = (c + l) / l;
        assert!((gi / (gd * pi * pi) - 1.0).abs() < 1e-12);
        assert!((gii / (ge * pii * pii) - 1.0).abs() < 1e-12);
        let c3 = l / 3.0;
        let pure = Loading::Mmb {
            half_span: l,
            lever: c3,
        };
        let k = ((c3 + l) / l).powi(2);
        let enf = arms.compliance(Loading::Enf { half_span: l }, a);
        assert!((arms.compliance(pure, a) / (k * enf) - 1.0).abs() < 1e-12);
        assert!(arms.mode_ratio(pure, a) > 1.0 - 1e-12);
        // G = P²/(2b) dC/da (Irwin–Kies) for each loading, by central differences.
        for loading in [Loading::Dcb, Loading::Enf { half_span: l }, mmb] {
            let da = 1e-4;
            let dc =
                (arms.compliance(loading, a + da) - arms.compliance(loading, a - da)) / (2.0 * da);
            let (i, ii) = arms.release_rates(loading, a);
            assert!(
                ((i + ii) / (dc / (2.0 * arms.b)) - 1.0).abs() < 1e-6,
                "{loading:?}"
            );
        }
    }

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
