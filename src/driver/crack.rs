//! Crack length of each cohesive ply boundary at a state, measured two ways.
//!
//! The generators put initial cracks along x and fracture specimens (DCB, ENF, MMB) grow them
//! towards +x, so a crack is described by positions along x (for a crack from x = 0, as in
//! the specimens, they are its length):
//!
//! ```text
//! tip        = max x of the released points (pre-cracked ones included): the released front
//! a₀         = max x of the initially released points (the pre-crack tip; 0 if none)
//! equivalent = a₀ + D / (G_c b)
//! ```
//!
//! with D the energy the boundary's points have dissipated by fracture (and viscous
//! regularisation), b the width and G_c the Benzeggagh–Kenane toughness at the boundary's
//! mode ratio B = G_II/G (the mean over its damaged, not yet released points, weighted by
//! their area and damage; over its released points when none is damaged). The equivalent
//! length counts the process zone's dissipation as crack: it runs ahead of the released front
//! by about half the process zone while a crack grows steadily, and the two agree where a
//! crack has stopped with its process zone released.

use serde::Serialize;

use crate::interface::law::{CohesiveParameters, InterfaceLaw, PointState};
use crate::model::Model;

/// The crack of one ply boundary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crack {
    /// Ply boundary (0 = above the lowest body).
    pub boundary: usize,
    /// a₀: the largest x of the initially released points (mm); 0 without an initial crack.
    pub initial: f64,
    /// The released front: the largest x of the released points (mm); `initial` if none.
    pub tip: f64,
    /// a₀ + D/(G_c b) (mm).
    pub equivalent: f64,
    /// D: energy dissipated by fracture and viscous regularisation on the boundary (N·mm).
    pub dissipated: f64,
    /// G_c at the boundary's mode ratio (N/mm).
    pub toughness: f64,
    /// The mode ratio B = G_II/G used for G_c.
    pub mode_ratio: f64,
}

/// Mode ratio B = G_II/G of an opening under the law's penalties (⟨δ_n⟩: compression adds
/// no mode I); `None` for a closed, unsheared point.
fn mode_ratio(p: &CohesiveParameters, opening: [f64; 2]) -> Option<f64> {
    let g_i = p.penalty_normal * opening[0].max(0.0).powi(2);
    let g_ii = p.penalty_shear * opening[1].powi(2);
    (g_i + g_ii > 0.0).then(|| g_ii / (g_i + g_ii))
}

/// The cracks of every ply boundary with cohesive points, in boundary order, from the trial
/// history (`trial = true`: the state just evaluated) or the committed one.
pub fn cracks(model: &Model, trial: bool) -> Vec<Crack> {
    struct Sums {
        initial: f64,
        tip: f64,
        dissipated: f64,
        damaged: (f64, f64),
        released: (f64, f64),
        law: Option<CohesiveParameters>,
    }
    let mut by_boundary: std::collections::BTreeMap<usize, Sums> = Default::default();
    for (i, e) in model.interfaces.iter().enumerate() {
        let InterfaceLaw::Cohesive(p) = e.law() else {
            continue;
        };
        let cell = &model.mesh.interfaces[i];
        let o = model.history_offsets[i];
        let s = by_boundary.entry(cell.boundary).or_insert(Sums {
            initial: 0.0,
            tip: f64::NEG_INFINITY,
            dissipated: 0.0,
            damaged: (0.0, 0.0),
            released: (0.0, 0.0),
            law: None,
        });
        s.law.get_or_insert_with(|| p.clone());
        for (k, area) in e.point_areas().iter().enumerate() {
            let range = o + k * PointState::LEN..o + (k + 1) * PointState::LEN;
            let h = if trial {
                model.history.trial(range)
            } else {
                model.history.committed(range)
            };
            let state = PointState::read(h);
            let x = model.mesh.nodes[cell.bottom[k]][0];
            s.dissipated += area * (state.dissipated_fracture + state.dissipated_viscous);
            if state.released() {
                s.tip = s.tip.max(x);
                if cell.pre_released && state.dissipated_fracture == 0.0 {
                    s.initial = s.initial.max(x);
                }
            }
            if let Some(b) = mode_ratio(p, state.opening) {
                let w = area * state.damage;
                if state.released() {
                    if state.dissipated_fracture > 0.0 {
                        s.released.0 += area * b;
                        s.released.1 += area;
                    }
                } else if w > 0.0 {
                    s.damaged.0 += w * b;
                    s.damaged.1 += w;
                }
            }
        }
    }
    by_boundary
        .into_iter()
        .filter_map(|(boundary, s)| {
            let p = s.law?;
            let mode_ratio = if s.damaged.1 > 0.0 {
                s.damaged.0 / s.damaged.1
            } else if s.released.1 > 0.0 {
                s.released.0 / s.released.1
            } else {
                0.0
            };
            let toughness = p.mixed_mode_toughness(mode_ratio);
            Some(Crack {
                boundary,
                initial: s.initial,
                tip: s.tip.max(s.initial),
                equivalent: s.initial + s.dissipated / (toughness * model.width),
                dissipated: s.dissipated,
                toughness,
                mode_ratio,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// B = G_II/G = α_t δ_t² / (α_n⟨δ_n⟩² + α_t δ_t²): pure opening, pure shear, an equal
    /// split, and compression that adds no mode I.
    #[test]
    fn mode_ratio_of_openings() {
        let p = CohesiveParameters::example(0.0, 0.0);
        let (an, at) = (p.penalty_normal, p.penalty_shear);
        assert_eq!(mode_ratio(&p, [1e-3, 0.0]), Some(0.0));
        assert_eq!(mode_ratio(&p, [0.0, 1e-3]), Some(1.0));
        let d = 1e-3;
        let half = mode_ratio(&p, [d * (at / an).sqrt(), d]).unwrap();
        assert!((half - 0.5).abs() < 1e-12);
        assert_eq!(mode_ratio(&p, [-1e-3, 1e-3]), Some(1.0));
        assert_eq!(mode_ratio(&p, [-1e-3, 0.0]), None);
    }
}
