//! Preflight: the size of a model — nodes, DOFs, an estimate of the memory a run needs and,
//! for the explicit driver, the number of steps — computed from the case before anything large
//! is allocated, and a refusal (bad input, exit 2, with the estimate) of a model beyond the
//! machine's memory or of an absurd step count. `delam check` and `delam run` print the same
//! estimate; `--allow-large` ([`Limits::allow_large`]) lifts the refusal for a deliberate case.
//!
//! # The estimate
//!
//! A generated strip of B bodies, e elements through each body and n elements along has
//! N = B (2n + 1)(2e + 1) nodes (each body has its own nodes), B n e Q9 elements and
//! (B − 1) n interface cells; D = 2N DOFs. The memory of a run is modelled as
//! M = M₀ + m D, with m = [`QUASI_STATIC_BYTES_PER_DOF`] (the sparse tangent and its factor
//! dominate) or [`EXPLICIT_BYTES_PER_DOF`]. The constants are the upper envelope of the peak
//! resident memory of six measured runs (`/usr/bin/time -f %M`, docs/user-guide.md "Limits"):
//! quasi-static bends of 5 424 to 512 640 DOFs used 0.35–1.0 times the estimate, explicit
//! beams of 7 704 and 307 296 DOFs 0.7 and 0.6 times. It is an order of magnitude meant to stop
//! a run that cannot fit, not to budget one.

use crate::case::Case;
use crate::case::geometry::layers;
use crate::case::impactor::Impactor;
use crate::case::schema::{Driver, Geometry};
use crate::mesh::Mesh;
use crate::{Error, Result};

/// Memory of a run besides the model (the program, its libraries, buffers) (bytes).
pub const BASE_BYTES: f64 = 30e6;

/// Memory per DOF of a quasi-static run (bytes): model, tangent, factor, history.
pub const QUASI_STATIC_BYTES_PER_DOF: f64 = 11e3;

/// Memory per DOF of an explicit run (bytes): model, element batches, vectors, history.
pub const EXPLICIT_BYTES_PER_DOF: f64 = 1e3;

/// Explicit step counts above this are refused (without `--allow-large`): the shipped impact
/// cases take 10⁴–10⁵ steps, and even the smallest model takes about a microsecond a step.
pub const MAX_EXPLICIT_STEPS: f64 = 1e9;

/// Node counts above this are refused even with `--allow-large` (node numbers are 32-bit in
/// the VTU output and far beyond any 2D laminate model).
pub const MAX_NODES: f64 = 2e9;

/// What the preflight allows.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Limits {
    /// Run a model even when its estimate exceeds the machine's memory or its explicit step
    /// count is absurd (`--allow-large`).
    pub allow_large: bool,
}

/// The size of a model, as estimated before it is built (floating point, so that absurd
/// inputs cannot overflow).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Size {
    /// Nodes.
    pub nodes: f64,
    /// Q9 elements.
    pub solids: f64,
    /// Interface cells.
    pub interfaces: f64,
    /// The run is explicit (less memory per DOF: no tangent to factor).
    pub explicit: bool,
}

impl Size {
    /// A strip of `bodies` bodies, `through` elements through each and `along` along.
    pub fn strip(bodies: f64, through: f64, along: f64, explicit: bool) -> Self {
        Self {
            nodes: bodies * (2.0 * along + 1.0) * (2.0 * through + 1.0),
            solids: bodies * along * through,
            interfaces: (bodies - 1.0).max(0.0) * along,
            explicit,
        }
    }

    /// The size of a mesh that exists (a Gmsh import, or to report).
    pub fn of_mesh(mesh: &Mesh, explicit: bool) -> Self {
        Self {
            nodes: mesh.nodes.len() as f64,
            solids: mesh.solids.len() as f64,
            interfaces: mesh.interfaces.len() as f64,
            explicit,
        }
    }

    /// DOFs (two per node).
    pub fn dofs(&self) -> f64 {
        2.0 * self.nodes
    }

    /// Estimated peak memory of a run (bytes).
    pub fn memory_bytes(&self) -> f64 {
        let per_dof = if self.explicit {
            EXPLICIT_BYTES_PER_DOF
        } else {
            QUASI_STATIC_BYTES_PER_DOF
        };
        BASE_BYTES + per_dof * self.dofs()
    }

    /// One line: nodes, DOFs and the memory estimate.
    pub fn describe(&self) -> String {
        format!(
            "{:.0} nodes, {:.0} DOFs, {:.0} elements, {:.0} interface cells, about {} of memory",
            self.nodes,
            self.dofs(),
            self.solids,
            self.interfaces,
            bytes(self.memory_bytes())
        )
    }

    /// Refuse a model beyond the machine's memory (or beyond [`MAX_NODES`]).
    pub fn check(&self, limits: Limits) -> Result<()> {
        if !(self.nodes <= MAX_NODES) {
            return Err(Error::invalid(
                "model size",
                self.describe(),
                format!("at most {MAX_NODES:.0} nodes: reduce the elements or plies"),
            ));
        }
        if limits.allow_large {
            return Ok(());
        }
        if let Some(total) = machine_memory()
            && self.memory_bytes() > total
        {
            return Err(Error::invalid(
                "model size",
                self.describe(),
                format!(
                    "a model that fits this machine's {} of memory: reduce the elements or \
                     plies, or pass --allow-large if you mean it",
                    bytes(total)
                ),
            ));
        }
        Ok(())
    }
}

/// The size of the case's model from its parameters, before any mesh is generated; `None`
/// for a Gmsh mesh (its size is known once read, see [`Size::of_mesh`]). Errors are those of
/// the parameters it reads (a layup that does not parse).
pub fn estimate(case: &Case) -> Result<Option<Size>> {
    let f = &case.file;
    let along = match &f.geometry {
        Geometry::Gmsh { .. } => return Ok(None),
        Geometry::Bend {
            elements_arc,
            elements_leg,
            ..
        } => *elements_arc as f64 + 2.0 * *elements_leg as f64,
        // Straight segments get at least one element each between the stations (crack ends,
        // impact point, supports): a few more than asked.
        Geometry::Beam {
            elements, cracks, ..
        } => *elements as f64 + 2.0 * cracks.len() as f64 + 3.0,
        Geometry::Dcb(s) | Geometry::Enf(s) | Geometry::Mmb(s) => {
            let zone = s
                .refine
                .map_or(0.0, |z| ((z.to - z.from) / z.element).ceil());
            s.elements.unwrap_or(0) as f64 + zone + 6.0
        }
    };
    let Some(laminate) = f.laminate.as_ref() else {
        return Ok(None);
    };
    let bodies = layers(laminate)?.len() as f64;
    let mut size = Size::strip(
        bodies,
        laminate.elements_per_body as f64,
        along,
        is_explicit(case),
    );
    if let Some(Impactor::Elastic(block)) = &f.impactor {
        let [nx, ny] = block.elements.map(|n| n as f64);
        size.nodes += (2.0 * nx + 1.0) * (2.0 * ny + 1.0);
        size.solids += nx * ny;
    }
    Ok(Some(size))
}

/// Whether the case runs the explicit driver.
pub fn is_explicit(case: &Case) -> bool {
    matches!(case.file.driver, Some(Driver::Explicit(_)))
}

/// [`estimate`] checked against the case's limits, errors naming the case file (for callers
/// that check before [`Model::build`](crate::model::Model::build), which checks it too).
pub fn check_case(case: &Case) -> Result<Option<Size>> {
    let file = case.path.display().to_string();
    let size = estimate(case).map_err(|e| e.in_file(&file))?;
    if let Some(s) = size {
        s.check(case.limits).map_err(|e| e.in_file(&file))?;
    }
    Ok(size)
}

/// The explicit driver's step count t_end / Δt, refused when absurd ([`MAX_EXPLICIT_STEPS`])
/// unless `limits` allow it.
pub fn check_steps(steps: f64, dofs: usize, limits: Limits) -> Result<()> {
    if !(steps <= MAX_EXPLICIT_STEPS) && !limits.allow_large {
        return Err(Error::invalid(
            "driver.end_time",
            format!("{steps:.3e} explicit steps for {dofs} DOFs"),
            format!(
                "at most {MAX_EXPLICIT_STEPS:.0e} steps (end_time / time_step): shorten \
                 end_time, or pass --allow-large if you mean it"
            ),
        ));
    }
    if !(steps < usize::MAX as f64) {
        return Err(Error::invalid(
            "driver.end_time",
            format!("{steps:.3e} explicit steps"),
            "a step count that can be counted (end_time / time_step below 1.8e19)",
        ));
    }
    Ok(())
}

/// Total memory of the machine (bytes), from `/proc/meminfo` (Linux); `None` elsewhere.
pub fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Bytes in the user's units (kB, MB, GB, TB; powers of 1000).
pub fn bytes(b: f64) -> String {
    let units = [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    for (name, scale) in units {
        if b >= scale {
            return format!("{:.1} {name}", b / scale);
        }
    }
    format!("{b:.0} B")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_strip_counts_nodes_elements_and_interfaces_exactly() {
        // Two bodies, one element through, two along: each body 5 × 3 nodes.
        let s = Size::strip(2.0, 1.0, 2.0, false);
        assert_eq!((s.nodes, s.solids, s.interfaces), (30.0, 4.0, 2.0));
        assert_eq!(s.dofs(), 60.0);
    }

    #[test]
    fn absurd_sizes_and_step_counts_are_refused_with_the_estimate() {
        let huge = Size::strip(8.0, 1.0, 1e9, false);
        let e = huge.check(Limits::default()).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("nodes"), "{e}");
        let e = check_steps(1.6e17, 4000, Limits::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("1.600e17") && e.contains("--allow-large"), "{e}");
        check_steps(1.6e17, 4000, Limits { allow_large: true }).unwrap();
        assert_eq!(bytes(2.5e9), "2.5 GB");
    }
}
