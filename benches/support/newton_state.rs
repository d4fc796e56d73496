//! The state both quasi-static benches start from: a case's model, its assembly (the
//! prescribed DOFs of its loads fixed) and a small smooth displacement field.
use std::path::Path;

use delam::case::Case;
use delam::model::Model;
use delam::model::assembly::Assembly;

/// Model, assembly and u_i = 1e-5 sin(0.01 i) (mm) of the case at `path`.
pub fn newton_state(path: &str) -> (Model, Assembly, Vec<f64>) {
    let case = Case::load(Path::new(path)).expect("a case");
    let model = Model::build(&case).expect("a model");
    let fixed: Vec<usize> = model.loads.prescribed.iter().map(|p| p.dof).collect();
    let asm = Assembly::new(&model, &fixed).expect("an assembly");
    let u = (0..model.dof_count())
        .map(|i| 1e-5 * (i as f64 * 0.01).sin())
        .collect();
    (model, asm, u)
}
