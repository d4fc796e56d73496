//! Malformed case files: every one is rejected with a message that names the file, the key
//! and the bad value. The base is the shipped bend case.
use super::*;

const BASE: &str = include_str!("../../cases/chang-springer/bend-a90-rh1-out.toml");

/// Apply `(from, to)` replacements to the base text (each `from` must occur).
fn variant(edits: &[(&str, &str)]) -> String {
    let mut s = BASE.to_string();
    for (from, to) in edits {
        assert!(s.contains(from), "base case lacks {from:?}");
        s = s.replacen(from, to, 1);
    }
    s
}

/// Parse, and for cases that parse, also build the model (set references are checked there).
fn error_of(text: &str) -> String {
    let path = Path::new("bad.toml");
    match Case::parse(text, path) {
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "bad input must exit 2: {e}");
            e.to_string()
        }
        Ok(case) => match crate::model::Model::build(&case) {
            Err(e) => {
                assert_eq!(e.exit_code(), 2, "bad input must exit 2: {e}");
                e.to_string()
            }
            Ok(_) => panic!("accepted a malformed case"),
        },
    }
}

#[test]
fn the_base_case_is_valid() {
    let case = Case::parse(BASE, Path::new("base.toml")).unwrap();
    crate::model::Model::build(&case).unwrap();
}

#[test]
fn malformed_cases_are_rejected_with_named_fields() {
    // (edits, fragments the message must contain)
    type Edit<'a> = (&'a str, &'a str);
    let cases: Vec<(Vec<Edit>, Vec<&str>)> = vec![
        // 1. wrong type
        (
            vec![("e1 = 146800.0", "e1 = \"stiff\"")],
            vec!["bad.toml", "e1"],
        ),
        // 2. unknown key at the top of a table
        (
            vec![("width = 1.0", "width = 1.0\nwidht = 2.0")],
            vec!["bad.toml", "widht"],
        ),
        // 3. unknown key in a material
        (vec![("nu23 = 0.3", "nu23 = 0.3\nnu32 = 0.3")], vec!["nu32"]),
        // 4. negative ply thickness
        (
            vec![("ply_thickness = 0.125", "ply_thickness = -0.125")],
            vec!["laminate.ply_thickness", "-0.125"],
        ),
        // 5. negative modulus
        (
            vec![("e2 = 11400.0", "e2 = -11400.0")],
            vec!["materials.T300-1034C.e2", "-11400"],
        ),
        // 6. Poisson ratio making the compliance non-positive-definite
        (
            vec![("nu23 = 0.3", "nu23 = 1.2")],
            vec!["materials.T300-1034C.nu23", "1.2"],
        ),
        // 7. undefined material
        (
            vec![("material = \"T300-1034C\"", "material = \"AS4\"")],
            vec!["laminate.material", "AS4"],
        ),
        // 8. undefined set in a support
        (
            vec![("set = \"clamped\"", "set = \"root\"")],
            vec!["supports[0].set", "root"],
        ),
        // 9. undefined set in a load
        (
            vec![("set = \"load\"", "set = \"tip\"")],
            vec!["loads[0].set", "tip"],
        ),
        // 10. empty layup
        (
            vec![("layup = \"[0_8]\"", "layup = \"[]\"")],
            vec!["laminate.layup", "[]"],
        ),
        // 11. malformed layup
        (
            vec![("layup = \"[0_8]\"", "layup = \"[0_x]\"")],
            vec!["laminate.layup", "0_x"],
        ),
        // 12. zero mesh density
        (
            vec![("elements_arc = 24", "elements_arc = 0")],
            vec!["geometry.elements_arc"],
        ),
        // 13. zero elements through a body
        (
            vec![("elements_per_body = 1", "elements_per_body = 0")],
            vec!["laminate.elements_per_body"],
        ),
        // 14. bend angle out of range
        (
            vec![("angle_deg = 90.0", "angle_deg = 190.0")],
            vec!["geometry.angle_deg", "190"],
        ),
        // 15. unknown geometry kind
        (vec![("kind = \"bend\"", "kind = \"helix\"")], vec!["helix"]),
        // 16. unknown loading keyword
        (
            vec![("loading = \"outward\"", "loading = \"sideways\"")],
            vec!["sideways"],
        ),
        // 17. bad support component
        (
            vec![("fix = [\"x\", \"y\"]", "fix = [\"x\", \"z\"]")],
            vec!["supports[0].fix", "z"],
        ),
        // 18. unknown named direction
        (
            vec![("direction = \"bend-load\"", "direction = \"north\"")],
            vec!["loads[0].direction", "north"],
        ),
        // 19. zero direction vector
        (
            vec![("direction = \"bend-load\"", "direction = [0.0, 0.0]")],
            vec!["loads[0].direction"],
        ),
        // 20. non-positive width
        (
            vec![("width = 1.0", "width = 0.0")],
            vec!["analysis.width", "0"],
        ),
        // 21. zero load steps
        (vec![("steps = 40", "steps = 0")], vec!["driver.steps", "0"]),
        // 22. interface fracture energy below the elastic energy at onset (snap-back)
        (
            vec![("g_ic = 0.2", "g_ic = 1e-7")],
            vec!["interface.cohesive", "g_ic"],
        ),
        // 23. negative friction
        (
            vec![("friction = 0.3", "friction = -0.3")],
            vec!["interface.cohesive", "friction", "-0.3"],
        ),
        // 24. bad section model
        (
            vec![("section = \"plane-strain\"", "section = \"axisymmetric\"")],
            vec!["axisymmetric"],
        ),
        // 25. missing required key
        (vec![("inner_radius = 1.0\n", "")], vec!["inner_radius"]),
        // 26. zero density
        (
            vec![("density = 1.55e-9", "density = 0.0")],
            vec!["materials.T300-1034C.density", "0"],
        ),
        // 27. negative strength
        (vec![("xt = 1730.0", "xt = -1730.0")], vec!["xt", "-1730"]),
        // 28. tolerance out of range
        (
            vec![("residual_tolerance = 1e-8", "residual_tolerance = 2.0")],
            vec!["driver.residual_tolerance", "2"],
        ),
        // 29. velocity load in a quasi-static run
        (
            vec![("kind = \"force\"", "kind = \"velocity\"")],
            vec!["loads[0].kind", "velocity"],
        ),
        // 30. TOML syntax error
        (vec![("[analysis]", "[analysis")], vec!["bad.toml"]),
        // 31. dissipation control that stops at the first failure
        (
            vec![("steps = 40", "steps = 40\ncontrol = \"dissipation\"")],
            vec!["driver.stop_at_first_failure", "true"],
        ),
        // 32. a [driver.dissipation] table with control = "displacement"
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"displacement\""),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\nswitch_fraction = 0.01",
                ),
            ],
            vec!["driver.dissipation", "displacement"],
        ),
        // 33. switch fraction out of range
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"dissipation\""),
                (
                    "stop_at_first_failure = true",
                    "stop_at_first_failure = false",
                ),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\nswitch_fraction = 1.5",
                ),
            ],
            vec!["driver.dissipation.switch_fraction", "1.5"],
        ),
        // 34. zero target iterations
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"dissipation\""),
                (
                    "stop_at_first_failure = true",
                    "stop_at_first_failure = false",
                ),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\ntarget_iterations = 0",
                ),
            ],
            vec!["driver.dissipation.target_iterations", "0"],
        ),
        // 35. step bound below the switch fraction
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"dissipation\""),
                (
                    "stop_at_first_failure = true",
                    "stop_at_first_failure = false",
                ),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\nmax_step_fraction = 1e-5",
                ),
            ],
            vec!["driver.dissipation.max_step_fraction", "0.00001"],
        ),
        // 36. end load fraction out of range
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"dissipation\""),
                (
                    "stop_at_first_failure = true",
                    "stop_at_first_failure = false",
                ),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\nend_load_fraction = -0.1",
                ),
            ],
            vec!["driver.dissipation.end_load_fraction", "-0.1"],
        ),
        // 37. unknown start control
        (
            vec![
                ("steps = 40", "steps = 40\ncontrol = \"dissipation\""),
                (
                    "stop_at_first_failure = true",
                    "stop_at_first_failure = false",
                ),
                (
                    "vtu = false",
                    "vtu = false\n[driver.dissipation]\nstart = \"arc\"",
                ),
            ],
            vec!["bad.toml", "arc"],
        ),
    ];
    assert!(cases.len() >= 20);
    for (i, (edits, expect)) in cases.iter().enumerate() {
        expect_message("malformed case", i, &variant(edits), expect);
    }
}

/// The error of case text number `i` contains every fragment of `expect`.
fn expect_message(label: &str, i: usize, text: &str, expect: &[&str]) {
    let msg = error_of(text);
    eprintln!("{label} {}: {msg}", i + 1);
    for frag in expect {
        assert!(
            msg.contains(frag),
            "{label} {}: message {msg:?} lacks {frag:?}",
            i + 1
        );
    }
}

/// A crack outside the beam is rejected with the crack named.
#[test]
fn crack_outside_the_beam_is_rejected() {
    let text = variant(&[
        (
            "kind = \"bend\"\ninner_radius = 1.0\nangle_deg = 90.0\nalpha_is = \"between-legs\"\nleg_length = 4.0\nelements_arc = 24\nelements_leg = 16\ntied_legs = false\nloading = \"outward\"\nload_direction = \"parallel-to-clamped-leg\"",
            "kind = \"beam\"\nlength = 20.0\nelements = 20\ncracks = [{ interface = 0, from = 15.0, to = 25.0 }]",
        ),
        ("set = \"clamped\"", "set = \"left\""),
        ("set = \"load\"", "set = \"end\""),
        ("direction = \"bend-load\"", "direction = \"down\""),
    ]);
    let msg = error_of(&text);
    assert!(msg.contains("cracks[0]") && msg.contains("25"), "{msg}");
}

/// The explicit driver's `[impactor]`, `[[contact]]` and `[[initial_velocity]]` tables: bad
/// values and references are rejected naming the key and the value. Base: the shipped
/// rigid-impactor case.
#[test]
fn malformed_impactor_and_contact_tables_are_rejected() {
    const IMPACT: &str = include_str!("../../cases/impact/grady-beam-impactor.toml");
    let edit = |edits: &[(&str, &str)]| {
        let mut s = IMPACT.to_string();
        for (from, to) in edits {
            assert!(s.contains(from), "impactor case lacks {from:?}");
            s = s.replacen(from, to, 1);
        }
        s
    };
    let contact = |body: &str| {
        (
            "[output]".to_string(),
            format!("[[contact]]\n{body}\n\n[output]"),
        )
    };
    let elastic = "kind = \"elastic\"\nmaterial = \"T300-1034C\"\norigin = [39.0, 2.001]\n\
                   size = [2.0, 2.0]\nelements = [4, 4]\nvelocity = [0.0, -8000.0]\n\n";
    let rigid_block = |s: &str| -> String {
        let a = s.find("kind = \"rigid\"").unwrap();
        let b = s.find("[driver]").unwrap();
        s[a..b].to_string()
    };
    let base_rigid = rigid_block(IMPACT);
    type Edits = Vec<(String, String)>;
    let cases: Vec<(Edits, Vec<&str>)> = vec![
        (
            vec![("radius = 8.0".into(), "radius = -8.0".into())],
            vec!["impactor.radius", "-8"],
        ),
        (
            vec![("mass = 3.95e-5".into(), "mass = 0.0".into())],
            vec!["impactor.mass", "0"],
        ),
        (
            vec![("surface = \"top\"".into(), "surface = \"roof\"".into())],
            vec!["impactor.surface", "roof"],
        ),
        (
            vec![("penalty = 1.14e6             #".into(), "penalty = -1.0 #".into())],
            vec!["impactor.penalty", "-1"],
        ),
        (
            vec![("friction = 0.0\n\n[driver]".into(), "friction = -0.2\n\n[driver]".into())],
            vec!["impactor.friction", "-0.2"],
        ),
        (
            vec![("centre = [40.0, 10.001]".into(), "centre = [40.0, 9.9]".into())],
            vec!["impactor.centre", "9.9", "inside"],
        ),
        (
            vec![("velocity = [0.0, -8000.0]".into(), "velocity = [0.0, nan]".into())],
            vec!["impactor.velocity", "NaN"],
        ),
        (
            vec![("radius = 8.0".into(), "radius = 8.0\nradus = 8.0".into())],
            vec!["radus"],
        ),
        (
            vec![("kind = \"rigid\"".into(), "kind = \"soft\"".into())],
            vec!["soft"],
        ),
        (
            vec![(base_rigid.clone(), elastic.replace("T300-1034C", "steel"))],
            vec!["impactor.material", "steel"],
        ),
        (
            vec![(base_rigid.clone(), elastic.replace("[4, 4]", "[4, 0]"))],
            vec!["impactor.elements[1]", "0"],
        ),
        (
            vec![(base_rigid.clone(), elastic.replace("size = [2.0, 2.0]", "size = [2.0, -2.0]"))],
            vec!["impactor.size[1]", "-2"],
        ),
        (
            vec![contact("secondary = \"top\"\nmain = \"bottom\"\npenalty = 0.0")],
            vec!["contact[0].penalty", "0"],
        ),
        (
            vec![contact("secondary = \"top\"\nmain = \"bottom\"\npenalty = 1e6\nfriction = -0.1")],
            vec!["contact[0].friction", "-0.1"],
        ),
        (
            vec![contact(
                "secondary = \"top\"\nmain = \"bottom\"\npenalty = 1e6\nsearch_margin = -1.0",
            )],
            vec!["contact[0].search_margin", "-1"],
        ),
        (
            vec![contact("secondary = \"nowhere\"\nmain = \"bottom\"\npenalty = 1e6")],
            vec!["contact[0].secondary", "nowhere"],
        ),
        (
            vec![contact("secondary = \"top\"\nmain = \"impact\"\npenalty = 1e6")],
            vec!["contact[0].main", "impact", "edge"],
        ),
        (
            vec![contact("secondary = \"top\"\nmain = \"top\"\npenalty = 1e6")],
            vec!["contact[0].main", "top"],
        ),
        (
            vec![contact("secondary = \"impact\"\nmain = \"bottom\"\npenalty = 1e6")],
            vec!["contact[0].secondary", "\"impact\"", "node"],
        ),
        (
            vec![contact("secondary = \"top\"\nmain = \"bottom\"\npenalty = 1e6\nfricton = 0.1")],
            vec!["fricton"],
        ),
        (
            vec![(
                "[output]".into(),
                "[[initial_velocity]]\nset = \"attic\"\nvelocity = [0.0, 1.0]\n\n[output]".into(),
            )],
            vec!["initial_velocity[0].set", "attic"],
        ),
        (
            vec![(
                "[output]".into(),
                "[[initial_velocity]]\nset = \"top\"\nvelocity = [inf, 1.0]\n\n[output]".into(),
            )],
            vec!["initial_velocity[0].velocity", "inf"],
        ),
        (
            vec![(
                "kind = \"explicit\"\nend_time = 300.0e-6\nsafety_factor = 0.5\noutput_interval = 0.5e-6"
                    .into(),
                "kind = \"quasi-static\"\nsteps = 10".into(),
            )],
            vec!["impactor", "quasi-static"],
        ),
    ];
    for (i, (edits, expect)) in cases.iter().enumerate() {
        let edits: Vec<(&str, &str)> = edits
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect();
        expect_message("malformed impactor case", i, &edit(&edits), expect);
    }
}

/// An initial velocity on a DOF that a support prescribes is rejected by the driver, naming
/// the key, the node and the value.
#[test]
fn initial_velocity_on_a_support_is_rejected() {
    let text = include_str!("../../cases/impact/grady-beam-impactor.toml").replace(
        "[output]",
        "[[initial_velocity]]\nset = \"left\"\nvelocity = [0.0, 5.0]\n\n[output]",
    );
    let case = Case::parse(&text, Path::new("bad.toml")).unwrap();
    let Some(schema::Driver::Explicit(settings)) = &case.file.driver else {
        panic!("explicit case");
    };
    let model = crate::model::Model::build(&case).unwrap();
    let e = crate::driver::explicit::ExplicitSolver::new(model, settings).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let msg = e.to_string();
    assert!(
        msg.contains("initial_velocity") && msg.contains("5 mm/s"),
        "{msg}"
    );
}
