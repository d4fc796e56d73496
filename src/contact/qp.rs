//! One Newton iteration with contact as a convex QP, solved with clarabel (DESIGN.md §2,
//! "Quasi-static driver").
//!
//! On the free equations, with the tangent K (symmetric positive definite), the residual
//! r = f_int(u) − f_ext *without* contact forces, and the gap rows (g, G_n, ξ₀, G_t):
//!
//! ```text
//! minimise   ½ Δuᵀ K Δu + rᵀ Δu  (+ Σ_i F_i |ξ₀ᵢ + G_tᵢ Δu|   Tresca friction)
//! subject to g + G_n Δu ≥ 0,   E Δu = e                          (equalities, e.g. control)
//! KKT        K Δu + r = G_nᵀ λ_n + G_tᵀ λ_t + Eᵀ ν,
//!            0 ≤ λ_n ⟂ g + G_n Δu ≥ 0,  friction law on (λ_n, λ_t, ξ = ξ₀ + G_t Δu)
//! ```
//!
//! The multipliers are *total* contact forces (N), not increments: the residual never holds
//! contact forces, so at convergence (Δu → 0) f_int = f_ext + G_nᵀλ_n + G_tᵀλ_t.
//!
//! **Friction.** Coulomb friction, |λ_t| ≤ μ λ_n with λ_t opposing the slip ξ, is not the
//! optimality condition of any convex problem, so each QP solves a convex neighbour and the
//! Newton iteration (or an inner loop at fixed K) iterates to the Coulomb fixed point. Two are
//! offered ([`Friction`]):
//!
//! * **Tresca** (fixed bound F_i ≥ 0, the "box" form): |λ_t| ≤ F_i exactly, with maximum
//!   dissipation λ_t ξ = −F_i |ξ|. Exact non-penetration in every iterate. Coulomb is the fixed
//!   point F_i = μ_i λ_n,i (Panagiotopoulos 1975; Haslinger, Hlaváček & Nečas 1996, a
//!   contraction for small μ), updated from the previous QP's λ_n.
//! * **Coulomb cone** (SecondOrderCone(2) on (μλ_n, λ_t), De Saxcé & Feng 1991, Acary & Cadoux
//!   2013): the forces of every iterate lie in the Coulomb cone; the primal constraint is the
//!   dual cone g + μ|ξ̂| + G_nΔu ≥ μ |ξ₀ + G_tΔu|, where ξ̂ is an estimate of the slip (the
//!   previous QP's). At the fixed point ξ̂ = ξ it gives exactly g ≥ 0 and Coulomb's law;
//!   before it, a slipping point may penetrate by up to μ(|ξ| − |ξ̂|).
//!
//! **Formulations.** [`solve_full`] gives clarabel the full problem in Δu (P = K: sparse, the
//! reference path). [`super::condense::CondensedSystem`] condenses onto the contact rows (the
//! production path: one factorization of K, one solve per row, a small dense QP, polished to
//! an exact active-set solution).
//!
//! **Equalities.** An [`EqualityRow`] E Δu = e enters with a free multiplier ν (ZeroCone in the
//! full form): displacement control is one, provided the reference load is proportional to its
//! row, F_ref = ρ Eᵀ (then Δλ = ν/ρ). A control row not proportional to F_ref makes the bordered
//! system unsymmetric: no longer a QP (see docs/contact.md).
//!
//! **Status.** Solved and AlmostSolved are accepted; any other status is an
//! [`Error::Computation`] that names the formulation and the status, and, if
//! [`QpSettings::dump_on_failure`] is set, the path of the problem written as clarabel JSON
//! ([`save_problem_json`], loadable with `DefaultSolver::load_from_file`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverJSONReadWrite, SolverStatus, SupportedConeT,
};
use faer::sparse::SparseColMatRef;

use super::gap::{EqualityRow, GapRow};
use crate::{Error, Result};

/// The data of one contact Newton iteration, on the free equations.
#[derive(Debug, Clone, Copy)]
pub struct ContactProblem<'a> {
    /// Free-DOF tangent K (symmetric positive definite, full storage).
    pub stiffness: SparseColMatRef<'a, usize, f64>,
    /// Residual r = f_int − f_ext on the free equations, without contact forces (N).
    pub residual: &'a [f64],
    /// Equation of each global DOF (`None`: prescribed).
    pub equation: &'a [Option<usize>],
    /// Contact rows in global DOF numbering.
    pub rows: &'a [GapRow],
    /// Linear equalities E Δu = e (e.g. displacement control); may be empty.
    pub equalities: &'a [EqualityRow],
}

/// The friction model of a QP (see the module notes).
#[derive(Debug, Clone, PartialEq)]
pub enum Friction {
    /// No tangential forces: the rows' tangents and μ are not used.
    Frictionless,
    /// Tresca: |λ_t,i| ≤ bound_i (N), one bound per row; rows with μ = 0, no tangent or a
    /// zero bound carry no tangential force.
    Tresca(Vec<f64>),
    /// Coulomb cone |λ_t,i| ≤ μ_i λ_n,i with the De Saxcé correction μ_i |ξ̂_i|; one slip
    /// estimate ξ̂ (mm) per row (zeros for the first QP of a step).
    Coulomb(Vec<f64>),
}

impl Friction {
    /// Tresca bounds μ_i λ_n,i from normal forces (those of the previous QP).
    pub fn tresca_from(rows: &[GapRow], normal_force: &[f64]) -> Self {
        Friction::Tresca(
            rows.iter()
                .zip(normal_force)
                .map(|(r, l)| r.friction * l.max(0.0))
                .collect(),
        )
    }

    pub(crate) fn check(&self, rows: usize) -> Result<()> {
        let (name, v) = match self {
            Friction::Frictionless => return Ok(()),
            Friction::Tresca(v) => ("Tresca bounds", v),
            Friction::Coulomb(v) => ("Coulomb slip estimates", v),
        };
        if v.len() != rows {
            return Err(Error::invalid(
                format!("contact QP: {name}"),
                format!("{} values", v.len()),
                format!("one per contact row ({rows})"),
            ));
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::invalid(
                format!("contact QP: {name}[{i}]"),
                x,
                "a finite number",
            ));
        }
        if let Friction::Tresca(v) = self {
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| **x < 0.0) {
                return Err(Error::invalid(
                    format!("contact QP: Tresca bounds[{i}]"),
                    x,
                    "a bound ≥ 0 (N)",
                ));
            }
        }
        Ok(())
    }

    /// How row `i` enters the QP.
    pub(crate) fn kind(&self, i: usize, row: &GapRow, has_tangent: bool) -> RowKind {
        if !(row.friction > 0.0 && has_tangent) {
            return RowKind::Normal;
        }
        match self {
            Friction::Frictionless => RowKind::Normal,
            Friction::Tresca(b) if b[i] > 0.0 => RowKind::Tresca(b[i]),
            Friction::Tresca(_) => RowKind::Normal,
            Friction::Coulomb(s) => RowKind::Coulomb(row.friction, s[i].abs()),
        }
    }
}

/// How one contact row enters the QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RowKind {
    /// Normal constraint only.
    Normal,
    /// Normal constraint and the Tresca box |λ_t| ≤ bound.
    Tresca(f64),
    /// The Coulomb cone with μ and the slip estimate |ξ̂|.
    Coulomb(f64, f64),
}

/// Solver settings of the contact QP.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// clarabel's absolute and relative duality-gap and feasibility tolerances.
    pub tolerance: f64,
    /// Iteration limit of the interior-point method.
    pub max_iterations: u32,
    /// Print clarabel's iteration log.
    pub verbose: bool,
    /// Where to write the problem (clarabel JSON) if the status is not Solved/AlmostSolved.
    pub dump_on_failure: Option<PathBuf>,
    /// Condensed path: refine the interior-point solution by one exact active-set solve,
    /// kept only if it satisfies every KKT condition (see `CondensedSystem`).
    pub polish: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 200,
            verbose: false,
            dump_on_failure: None,
            polish: true,
        }
    }
}

impl QpSettings {
    pub(crate) fn clarabel(&self) -> DefaultSettings<f64> {
        let t = self.tolerance;
        DefaultSettings {
            tol_gap_abs: t,
            tol_gap_rel: t,
            tol_feas: t,
            tol_ktratio: t.max(1e-8),
            reduced_tol_gap_abs: (1e3 * t).max(t),
            reduced_tol_gap_rel: (1e3 * t).max(t),
            reduced_tol_feas: (1e3 * t).max(t),
            max_iter: self.max_iterations,
            verbose: self.verbose,
            ..DefaultSettings::default()
        }
    }
}

/// What a contact QP produced.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSolution {
    /// Increment Δu on the free equations (mm).
    pub displacement: Vec<f64>,
    /// Normal contact force λ_n ≥ 0 per row (N).
    pub normal_force: Vec<f64>,
    /// Tangential force λ_t per row (N), on the top face along t̂; 0 without friction.
    pub tangential_force: Vec<f64>,
    /// Multiplier ν of each equality (N).
    pub equality_force: Vec<f64>,
    /// Linearised gap g + G_n Δu per row after the increment (mm).
    pub gap: Vec<f64>,
    /// Linearised slip ξ₀ + G_t Δu per row after the increment (mm).
    pub slip: Vec<f64>,
    /// clarabel's status (Solved or AlmostSolved), or `ActiveSet` when a warm start's exact
    /// active-set solve was accepted and clarabel was not called.
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of the whole call (s): condensation and recovery included.
    pub wall_time_s: f64,
    /// True if the condensed path's active-set polish replaced the interior-point solution.
    pub polished: bool,
}

impl ContactSolution {
    /// Rows whose normal force exceeds `threshold` (N): the active set.
    pub fn active_rows(&self, threshold: f64) -> Vec<usize> {
        (0..self.normal_force.len())
            .filter(|&i| self.normal_force[i] > threshold)
            .collect()
    }
}

/// A conic program in clarabel's standard form:
/// minimise ½xᵀPx + qᵀx subject to Ax + s = b, s ∈ cones.
#[derive(Debug, Clone)]
pub struct ConicProblem {
    /// P, upper triangle.
    pub p: CscMatrix<f64>,
    /// q.
    pub q: Vec<f64>,
    /// A.
    pub a: CscMatrix<f64>,
    /// b.
    pub b: Vec<f64>,
    /// The cones of s, in row order.
    pub cones: Vec<SupportedConeT<f64>>,
}

/// Clarabel's own solution vectors of a [`ConicProblem`].
#[derive(Debug, Clone)]
pub(crate) struct ConicSolution {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub status: SolverStatus,
    pub iterations: u32,
}

impl ConicProblem {
    fn solver(&self, settings: &QpSettings) -> Result<DefaultSolver<f64>> {
        DefaultSolver::new(
            &self.p,
            &self.q,
            &self.a,
            &self.b,
            &self.cones,
            settings.clarabel(),
        )
        .map_err(|e| Error::Computation(format!("contact QP: clarabel rejected the problem: {e}")))
    }

    /// Solve; a status other than Solved/AlmostSolved is an error naming `what` and the
    /// status (after writing the problem to `settings.dump_on_failure`, if set).
    pub(crate) fn solve(&self, what: &str, settings: &QpSettings) -> Result<ConicSolution> {
        let mut solver = self.solver(settings)?;
        solver.solve();
        let s = &solver.solution;
        let status = s.status;
        if matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            && s.x.iter().chain(&s.z).all(|v| v.is_finite())
        {
            return Ok(ConicSolution {
                x: s.x.clone(),
                z: s.z.clone(),
                status,
                iterations: s.iterations,
            });
        }
        let hint = match status {
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
                if what.starts_with("full") =>
            {
                ": the contact constraints cannot all be met (penetration with no free DOF to remove it?)"
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible
                if what.starts_with("condensed") =>
            {
                ": the condensed QP is the dual, so the contact constraints cannot all be met (penetration with no free DOF to remove it?)"
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                ": the objective is unbounded (K not positive definite?)"
            }
            _ => "",
        };
        let mut message = format!(
            "contact QP ({what}) failed: clarabel status {status:?} after {} iterations{hint}",
            s.iterations
        );
        if let Some(path) = &settings.dump_on_failure {
            match write_solver_json(path, &solver) {
                Ok(()) => message.push_str(&format!("; problem written to {}", path.display())),
                Err(e) => message.push_str(&format!("; writing the problem failed too: {e}")),
            }
        }
        Err(Error::Computation(message))
    }
}

fn write_solver_json(path: &Path, solver: &DefaultSolver<f64>) -> Result<()> {
    let io = |e: std::io::Error| Error::File {
        file: path.display().to_string(),
        message: format!("writing the contact QP as JSON: {e}"),
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    crate::output::atomic::write_with(path, |tmp| {
        let mut file = std::fs::File::create(tmp).map_err(io)?;
        solver.save_to_file(&mut file).map_err(io)
    })
}

/// Write a conic problem as clarabel JSON (P, q, A, b, cones and the settings), the format of
/// clarabel's `save_to_file`/`load_from_file` (its default "serde" feature), so that the
/// problem can be reloaded and re-solved in Rust, Python or Julia.
pub fn save_problem_json(path: &Path, problem: &ConicProblem, settings: &QpSettings) -> Result<()> {
    write_solver_json(path, &problem.solver(settings)?)
}

/// Free-equation sparse rows of a problem, split by kind.
#[derive(Debug, Clone)]
pub(crate) struct FreeRows {
    pub normal: Vec<Vec<(usize, f64)>>,
    pub tangent: Vec<Vec<(usize, f64)>>,
    pub equality: Vec<Vec<(usize, f64)>>,
}

/// Map a global-DOF row onto the free equations (prescribed DOFs dropped, repeats summed).
fn free_row(
    row: &[(usize, f64)],
    equation: &[Option<usize>],
    what: &str,
) -> Result<Vec<(usize, f64)>> {
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(row.len());
    for &(d, c) in row {
        let e = equation.get(d).ok_or_else(|| {
            Error::invalid(
                format!("{what}: DOF"),
                d,
                format!("a DOF below {}", equation.len()),
            )
        })?;
        if let Some(e) = e {
            out.push((*e, c));
        }
    }
    out.sort_unstable_by_key(|p| p.0);
    let mut merged: Vec<(usize, f64)> = Vec::with_capacity(out.len());
    for (e, c) in out {
        match merged.last_mut() {
            Some(last) if last.0 == e => last.1 += c,
            _ => merged.push((e, c)),
        }
    }
    merged.retain(|p| p.1 != 0.0);
    Ok(merged)
}

impl ContactProblem<'_> {
    /// Check dimensions and values; map the rows onto the free equations.
    pub(crate) fn free_rows(&self, friction: &Friction) -> Result<FreeRows> {
        let n = self.stiffness.nrows();
        if self.stiffness.ncols() != n || self.residual.len() != n {
            return Err(Error::invalid(
                "contact QP: dimensions",
                format!(
                    "K {}×{}, residual {}",
                    n,
                    self.stiffness.ncols(),
                    self.residual.len()
                ),
                "a square K and one residual entry per free equation",
            ));
        }
        let free = self.equation.iter().flatten().count();
        if free != n || self.equation.iter().flatten().any(|&e| e >= n) {
            return Err(Error::invalid(
                "contact QP: equation map",
                format!("{free} free DOFs"),
                format!("a map onto the {n} free equations of K"),
            ));
        }
        if let Some(i) = self.residual.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                format!("contact QP: residual[{i}]"),
                self.residual[i],
                "a finite force",
            ));
        }
        friction.check(self.rows.len())?;
        let mut out = FreeRows {
            normal: Vec::with_capacity(self.rows.len()),
            tangent: Vec::with_capacity(self.rows.len()),
            equality: Vec::with_capacity(self.equalities.len()),
        };
        for (i, r) in self.rows.iter().enumerate() {
            r.validate(i)?;
            out.normal.push(free_row(
                &r.normal,
                self.equation,
                &format!("contact row {i}"),
            )?);
            out.tangent.push(free_row(
                &r.tangent,
                self.equation,
                &format!("contact row {i}"),
            )?);
        }
        for (i, r) in self.equalities.iter().enumerate() {
            if !r.value.is_finite() {
                return Err(Error::invalid(
                    format!("equality {i}: value"),
                    r.value,
                    "a finite number",
                ));
            }
            let row = free_row(&r.coefficients, self.equation, &format!("equality {i}"))?;
            if row.is_empty() {
                return Err(Error::invalid(
                    format!("equality {i}: coefficients"),
                    "no free DOF",
                    "at least one free DOF",
                ));
            }
            out.equality.push(row);
        }
        Ok(out)
    }

    /// Per row, how it enters the QP.
    pub(crate) fn kinds(&self, friction: &Friction, rows: &FreeRows) -> Vec<RowKind> {
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| friction.kind(i, r, !rows.tangent[i].is_empty()))
            .collect()
    }

    /// Assemble the solution from Δu and the multipliers.
    pub(crate) fn solution(
        &self,
        rows: &FreeRows,
        displacement: Vec<f64>,
        (normal_force, tangential_force, equality_force): (Vec<f64>, Vec<f64>, Vec<f64>),
        conic: &ConicSolution,
        start: Instant,
    ) -> ContactSolution {
        let dot = |row: &[(usize, f64)]| row.iter().map(|&(e, c)| c * displacement[e]).sum::<f64>();
        let gap = self
            .rows
            .iter()
            .zip(&rows.normal)
            .map(|(r, g)| r.gap + dot(g))
            .collect();
        let slip = self
            .rows
            .iter()
            .zip(&rows.tangent)
            .map(|(r, t)| r.slip_increment + dot(t))
            .collect();
        ContactSolution {
            displacement,
            normal_force,
            tangential_force,
            equality_force,
            gap,
            slip,
            status: format!("{:?}", conic.status),
            iterations: conic.iterations,
            wall_time_s: start.elapsed().as_secs_f64(),
            polished: false,
        }
    }
}

/// Build a CSC matrix from (row, col, value) triplets (summed), for clarabel.
pub(crate) fn csc(m: usize, n: usize, mut t: Vec<(usize, usize, f64)>) -> CscMatrix<f64> {
    t.sort_unstable_by_key(|&(r, c, _)| (c, r));
    let mut colptr = vec![0usize; n + 1];
    let mut rowval = Vec::with_capacity(t.len());
    let mut nzval: Vec<f64> = Vec::with_capacity(t.len());
    let mut last: Option<(usize, usize)> = None;
    for (r, c, v) in t {
        if last == Some((r, c)) {
            *nzval.last_mut().expect("an entry") += v;
            continue;
        }
        rowval.push(r);
        nzval.push(v);
        colptr[c + 1] += 1;
        last = Some((r, c));
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

/// The full (uncondensed) problem in x = (Δu, e), e the Tresca slip magnitudes:
///
/// ```text
/// P = [K 0; 0 0],  q = (r, F)
/// normal      s = g + G_n Δu ≥ 0                              z = λ_n
/// Tresca      s₊ = e − ξ₀ − G_t Δu ≥ 0, s₋ = e + ξ₀ + G_t Δu ≥ 0   λ_t = z₋ − z₊, z₊ + z₋ = F
/// Coulomb     (g + μ|ξ̂| + G_n Δu, μ(ξ₀ + G_t Δu)) ∈ SOC(2)        λ_n = z₀, λ_t = μ z₁
/// equality    s = E Δu − e = 0 (ZeroCone)                      ν = z
/// ```
pub fn full_problem(problem: &ContactProblem, friction: &Friction) -> Result<ConicProblem> {
    let rows = problem.free_rows(friction)?;
    Ok(full_problem_with(problem, &rows, &problem.kinds(friction, &rows)).0)
}

/// Index of each row's constraint entries in z: (normal, tangent) positions.
type Layout = Vec<(usize, Option<usize>, Option<usize>)>;

fn full_problem_with(
    problem: &ContactProblem,
    rows: &FreeRows,
    kinds: &[RowKind],
) -> (ConicProblem, Layout, usize) {
    let n = problem.stiffness.nrows();
    let k = problem.stiffness;
    let tresca: Vec<usize> = (0..kinds.len())
        .filter(|&i| matches!(kinds[i], RowKind::Tresca(_)))
        .collect();
    let nx = n + tresca.len();
    let mut p = Vec::with_capacity(k.val().len() / 2 + n);
    for j in 0..n {
        let range = k.symbolic().col_range(j);
        for (&i, &v) in k.symbolic().row_idx()[range.clone()]
            .iter()
            .zip(&k.val()[range])
        {
            if i <= j {
                p.push((i, j, v));
            }
        }
    }
    let mut q = problem.residual.to_vec();
    q.extend(tresca.iter().map(|&i| match kinds[i] {
        RowKind::Tresca(f) => f,
        _ => unreachable!("Tresca rows only"),
    }));
    let mut a = Vec::new();
    let mut b = Vec::new();
    let mut layout: Layout = vec![(usize::MAX, None, None); kinds.len()];
    let mut cones = Vec::new();
    // Equalities first (ZeroCone), then every nonnegative row, then the SOC(2) pairs.
    for (e, row) in rows.equality.iter().enumerate() {
        for &(j, c) in row {
            a.push((b.len(), j, -c));
        }
        b.push(-problem.equalities[e].value);
    }
    if !rows.equality.is_empty() {
        cones.push(SupportedConeT::ZeroConeT(rows.equality.len()));
    }
    let nonneg_start = b.len();
    let mut tresca_column = n;
    for (i, kind) in kinds.iter().enumerate() {
        if matches!(kind, RowKind::Coulomb(..)) {
            continue;
        }
        let r = &problem.rows[i];
        layout[i].0 = b.len();
        for &(j, c) in &rows.normal[i] {
            a.push((b.len(), j, -c));
        }
        b.push(r.gap);
        if let RowKind::Tresca(_) = kind {
            layout[i].1 = Some(b.len());
            for &(j, c) in &rows.tangent[i] {
                a.push((b.len(), j, c));
            }
            a.push((b.len(), tresca_column, -1.0));
            b.push(-r.slip_increment);
            layout[i].2 = Some(b.len());
            for &(j, c) in &rows.tangent[i] {
                a.push((b.len(), j, -c));
            }
            a.push((b.len(), tresca_column, -1.0));
            b.push(r.slip_increment);
            tresca_column += 1;
        }
    }
    if b.len() > nonneg_start {
        cones.push(SupportedConeT::NonnegativeConeT(b.len() - nonneg_start));
    }
    for (i, kind) in kinds.iter().enumerate() {
        if let RowKind::Coulomb(mu, slip_estimate) = *kind {
            let r = &problem.rows[i];
            layout[i].0 = b.len();
            for &(j, c) in &rows.normal[i] {
                a.push((b.len(), j, -c));
            }
            b.push(r.gap + mu * slip_estimate);
            layout[i].1 = Some(b.len());
            for &(j, c) in &rows.tangent[i] {
                a.push((b.len(), j, -mu * c));
            }
            b.push(mu * r.slip_increment);
            cones.push(SupportedConeT::SecondOrderConeT(2));
        }
    }
    let m = b.len();
    (
        ConicProblem {
            p: csc(nx, nx, p),
            q,
            a: csc(m, nx, a),
            b,
            cones,
        },
        layout,
        rows.equality.len(),
    )
}

/// Solve one contact iteration on the full problem (P = K, clarabel's sparse KKT solver): the
/// reference path, and the fallback when no factorization of K is at hand.
pub fn solve_full(
    problem: &ContactProblem,
    friction: &Friction,
    settings: &QpSettings,
) -> Result<ContactSolution> {
    let start = Instant::now();
    let rows = problem.free_rows(friction)?;
    let kinds = problem.kinds(friction, &rows);
    let (conic, layout, n_eq) = full_problem_with(problem, &rows, &kinds);
    let sol = conic.solve("full KKT", settings)?;
    let n = problem.stiffness.nrows();
    let displacement = sol.x[..n].to_vec();
    let mut lambda_n = vec![0.0; kinds.len()];
    let mut lambda_t = vec![0.0; kinds.len()];
    for (i, kind) in kinds.iter().enumerate() {
        let (jn, jt, jm) = layout[i];
        lambda_n[i] = sol.z[jn];
        match *kind {
            RowKind::Normal => {}
            RowKind::Tresca(_) => {
                lambda_t[i] = sol.z[jm.expect("Tresca layout")] - sol.z[jt.expect("Tresca layout")]
            }
            RowKind::Coulomb(mu, _) => lambda_t[i] = mu * sol.z[jt.expect("Coulomb layout")],
        }
    }
    let nu = sol.z[..n_eq].to_vec();
    Ok(problem.solution(&rows, displacement, (lambda_n, lambda_t, nu), &sol, start))
}

#[cfg(test)]
#[path = "qp_tests.rs"]
mod tests;
