//! A DCB of the AS4/PEEK benchmark, run with the driver's defaults, through its peak and
//! 5 mm of propagation, against corrected beam theory.
//!
//! **Reference.** Corrected beam theory for the DCB (Williams 1989; Hashemi, Kinloch &
//! Williams 1990; the root-rotation correction χh of ASTM D5528): each arm a cantilever of
//! length a + χh, so with I = b h³/12
//!
//! ```text
//! δ = 2 P (a + χh)³ / (3 E₁₁ I),   G = P² (a + χh)² / (b E₁₁ I),
//! χ = √( E₁₁/(11 G₁₃) · (3 − 2 (Γ/(1 + Γ))²) ),   Γ = 1.18 √(E₁₁ E₂₂) / G₁₃
//! ```
//!
//! and growth at G = G_Ic gives the peak P_c = √(G_Ic b E₁₁ I)/(a₀ + χh) and the propagation
//! branch P(δ) = K^{3/2} √(2/(3 E₁₁ I δ)), K = √(G_Ic b E₁₁ I).
//!
//! ```text
//!    P ↑  upper arm, 1.56 mm
//!   ══════════╗══════════════════════════════╗
//!   a₀ = 32.9 ║ cohesive, 0.5 mm elements    ║   (102 mm long, 25.4 mm wide)
//!   ══════════╝══════════════════════════════╝
//!    pinned ▲  lower arm                     ▲ roller
//! ```
//!
//! **Model.** `cases/verification/dcb-as4-peek.toml`: AS4/PEEK of Camanho & Dávila
//! (NASA/TM-2002-211737), G_Ic = 0.969 N/mm, Y = 80 MPa, penalty 1e6 N/mm³; plane strain,
//! total-Lagrangian. The driver table has only the kind and `end_crack_length = 38`: the
//! default `control = "auto"` passes the peak by itself.
//!
//! **Checked** (measured on the shipped mesh in brackets):
//! 1. The run ends where asked (`end-crack-length`), exit 0, with the tip's growth onset
//!    reported as such (no first-failure load of intact material).
//! 2. Peak within 2 % of P_c(a₀) [+0.07 %: 138.61 N against 138.51 N].
//! 3. Propagation: the mean of P/P(δ) − 1 over the states whose front has grown by more than
//!    1 mm within 2 % [+0.42 %]; each state within 6 % [worst 3.0 %: the sawtooth of
//!    the points releasing one by one, 0.25 mm apart, which the mean averages out].
//! 4. Energy: Griffith's bounds G_Ic A_released ≤ D ≤ G_Ic (A_released + process zone),
//!    and the R-curve's resistance over the growth, ΣΔD/(b ΣΔa) after its first row (which
//!    holds the process zone built before the front moved), within 2 % of G_Ic [−0.6 %: the least-squares slope of D against b·Δa; the end-point difference, +1.2 % before the landing on first failure, −2.1 % after, carries the sawtooth].
//!    D against G_Ic b Δa, Δa the growth the final compliance gives with the crack-length
//!    offset fitted to the model's elastic compliance at a₀ (ASTM D5528's modified beam
//!    theory) [−1.02 %], within 2 %. With χh as the offset it read +4.0 %: the model is 2.3 %
//!    stiffer than corrected beam theory at a₀, which the cube root turns into 0.27 mm of
//!    missing growth — a measurement offset, not energy. The −1.0 % left is the process zone:
//!    its damaged points soften the compliance more than the share of G_Ic they have
//!    dissipated (energy-equivalent length 38.57 mm against 38.63 mm from the compliance).
use std::path::Path;

use delam::analytical::beam_theory::root_rotation_chi;
use delam::case::Case;

mod common;

const CASE: &str = "cases/verification/dcb-as4-peek.toml";

#[test]
fn dcb_runs_through_its_peak_on_corrected_beam_theory() {
    let case = Case::load(Path::new(CASE)).unwrap();
    let m = &case.file.materials["AS4-PEEK"];
    let (e11, e22, g13) = (m.e1, m.e2, m.g13);
    let g_ic = case.file.interface.cohesive.g_ic;
    let b = case.file.analysis.width;
    let h: f64 = 1.56;
    let a0 = 32.9;
    let ei = e11 * b * h.powi(3) / 12.0;
    let chi = root_rotation_chi(e11, e22, g13);
    let k = (g_ic * b * ei).sqrt();
    let p_c = k / (a0 + chi * h);
    let p_of = |delta: f64| k.powf(1.5) * (2.0 / (3.0 * ei * delta)).sqrt();

    let (s, header, rows, r) = common::run_specimen(&case, "dcb-as4");

    // 1. Ends and outcomes.
    assert_eq!(s.end.as_deref(), Some("end-crack-length"));
    assert!(s.growth_onset_load.is_some() && s.first_failure_load.is_none());
    let crack = s.cracks[0];
    assert!(crack.tip >= 38.0 && crack.initial == a0, "{crack:?}");

    // 2. Peak.
    let peak = s.peak_load.unwrap();
    println!(
        "peak {peak:.3} N, CBT {p_c:.3} N ({:+.3} %)",
        100.0 * (peak / p_c - 1.0)
    );
    assert!((peak / p_c - 1.0).abs() < 0.02);

    // 3. Propagation.
    let (load, disp, tip, dissipated) = common::specimen_columns(&header);
    let deviations: Vec<f64> = rows
        .iter()
        .filter(|r| r[tip] > a0 + 1.0)
        .map(|r| r[load] / p_of(r[disp]) - 1.0)
        .collect();
    let mean = deviations.iter().sum::<f64>() / deviations.len() as f64;
    let worst = deviations.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    println!(
        "propagation: {} states, mean {:+.3} %, worst {:.3} %",
        deviations.len(),
        100.0 * mean,
        100.0 * worst
    );
    assert!(deviations.len() >= 10);
    assert!(mean.abs() < 0.02 && worst < 0.06);

    // 4. Energy.
    let last = rows.last().unwrap();
    let d = last[dissipated];
    let released = b * (crack.tip - a0);
    assert!(
        d >= g_ic * released * (1.0 - 1e-9),
        "D = {d} below G_Ic A_r"
    );
    // The process zone: the cohesive zone length, (E11 G_Ic / Y²)^(1/4) h^(3/4) = 2.9 mm,
    // twice over as a generous bound of the damaged length ahead of the front.
    assert!(
        d <= g_ic * b * (crack.tip - a0 + 5.8),
        "D = {d} above the damaged bound"
    );
    // G_R as the least-squares slope of D against b·Δa over the rows after the first (which
    // holds the process zone built before the front moved): an end-point difference would
    // carry the ±3.6 % sawtooth of the released front into the figure.
    let rows_r = &r[1..];
    let n = rows_r.len() as f64;
    let (mx, my) = (
        rows_r.iter().map(|q| b * q[2]).sum::<f64>() / n,
        rows_r.iter().map(|q| q[4]).sum::<f64>() / n,
    );
    let sxy: f64 = rows_r.iter().map(|q| (b * q[2] - mx) * (q[4] - my)).sum();
    let sxx: f64 = rows_r.iter().map(|q| (b * q[2] - mx).powi(2)).sum();
    let g_r = sxy / sxx;
    println!("R-curve resistance over the growth {g_r:.4} N/mm (G_Ic {g_ic})");
    assert!((g_r / g_ic - 1.0).abs() < 0.02);
    // The crack length of the final compliance C = 2 (a + Δ)³/(3 E₁₁ I), with the offset Δ
    // fitted to the model's own elastic compliance at a₀ (the modified beam theory of ASTM
    // D5528) rather than χh: the model is 2.3 % stiffer than corrected beam theory at a₀, and
    // with χh that offset alone reads as 0.27 mm less growth (+4.0 % on D).
    let k = 2.0 / (3.0 * ei);
    let offset = (rows[1][disp] / rows[1][load] / k).cbrt() - a0;
    let a_compliance = (last[disp] / last[load] / k).cbrt() - offset;
    let lefm = g_ic * b * (a_compliance - a0);
    println!(
        "D {d:.3} N·mm, G_Ic b Δa(compliance) {lefm:.3} N·mm ({:+.3} %), offset {offset:.3} mm (χh {:.3})",
        100.0 * (d / lefm - 1.0),
        chi * h
    );
    assert!((d / lefm - 1.0).abs() < 0.02);
}
