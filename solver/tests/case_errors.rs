//! A corpus of bad case files, each with its error message snapshotted (insta).
//! Every message must name the file, the key path and the problem.

use solver::case::Case;
use solver::scheme::Simulation;

const GOOD: &str = r#"
version = 1
name = "good"
domain = { min = [0.0, 0.0], max = [1.0, 1.0] }
walls = { sides = ["left", "right", "bottom", "top"] }
[[phases]]
name = "liquid"
rho0 = 1.0
mu = 1.0e-3
eos = { p_r = 1.0, gamma = 7.0, p0 = 1.0 }
[[phases]]
name = "gas"
rho0 = 0.1
mu = 1.0e-6
eos = { p_r = 1.0, gamma = 7.0, p0 = 1.5 }
[[blocks]]
phase = "liquid"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }
cut = [{ kind = "circle", center = [0.5, 0.5], radius = 0.25 }]
[[blocks]]
phase = "gas"
shape = { kind = "circle", center = [0.5, 0.5], radius = 0.25 }
label = "bubble"
[numerics]
dx = 0.05
kernel = "zhang2022"
eta = 1.3
[time]
end = 1.0
output_interval = 0.1
step = { mode = "fixed", dt = 5.0e-5 }
"#;

/// (name, edit): the edit replaces the first occurrence of `from` with `to` in GOOD.
const EDITS: &[(&str, &str, &str)] = &[
    ("syntax error", "rho0 = 1.0", "rho0 = = 1.0"),
    ("unclosed table", "[numerics]", "[numerics"),
    (
        "unknown top-level key",
        "version = 1",
        "version = 1\ncolour = \"blue\"",
    ),
    (
        "unknown key in numerics",
        "eta = 1.3",
        "eta = 1.3\nkernal = \"x\"",
    ),
    (
        "unknown kernel",
        "kernel = \"zhang2022\"",
        "kernel = \"gaussian\"",
    ),
    ("missing key dx", "dx = 0.05\n", ""),
    (
        "missing section time",
        "[time]\nend = 1.0\noutput_interval = 0.1\nstep = { mode = \"fixed\", dt = 5.0e-5 }\n",
        "",
    ),
    ("wrong type", "dx = 0.05", "dx = \"small\""),
    ("zero spacing", "dx = 0.05", "dx = 0.0"),
    ("negative spacing", "dx = 0.05", "dx = -0.05"),
    ("NaN spacing", "dx = 0.05", "dx = nan"),
    ("infinite density", "rho0 = 1.0", "rho0 = inf"),
    ("negative viscosity", "mu = 1.0e-3", "mu = -1.0e-3"),
    (
        "zero gamma",
        "gamma = 7.0, p0 = 1.0",
        "gamma = 0.0, p0 = 1.0",
    ),
    ("eta out of range", "eta = 1.3", "eta = 10.0"),
    ("future version", "version = 1", "version = 2"),
    ("empty name", "name = \"good\"", "name = \"\""),
    (
        "inverted domain",
        "max = [1.0, 1.0] }\nwalls",
        "max = [1.0, -1.0] }\nwalls",
    ),
    ("unknown wall side", "\"top\"]", "\"roof\"]"),
    (
        "block with unknown phase",
        "phase = \"gas\"",
        "phase = \"vapour\"",
    ),
    (
        "phase used by no block",
        "phase = \"gas\"\nshape = { kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }",
        "phase = \"liquid\"\nshape = { kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }",
    ),
    (
        "duplicate phase name",
        "name = \"gas\"",
        "name = \"liquid\"",
    ),
    (
        "unknown shape kind",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"ellipse\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
    ),
    (
        "negative radius",
        "radius = 0.25 }\nlabel",
        "radius = -0.25 }\nlabel",
    ),
    (
        "block outside the domain",
        "center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "center = [1.5, 0.5], radius = 0.25 }\nlabel",
    ),
    (
        "overlapping blocks",
        "cut = [{ kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }]\n",
        "",
    ),
    ("absurd particle count", "dx = 0.05", "dx = 1.0e-5"),
    ("zero end time", "end = 1.0", "end = 0.0"),
    ("step longer than the run", "dt = 5.0e-5", "dt = 5.0"),
    ("unknown step mode", "mode = \"fixed\"", "mode = \"magic\""),
    (
        "shifting without a velocity scale",
        "eta = 1.3",
        "eta = 1.3\nshifting = { max_step = 0.1 }",
    ),
    (
        "negative shifting velocity scale",
        "eta = 1.3",
        "eta = 1.3\nshifting = { velocity_scale = -1.0 }",
    ),
    (
        "unknown shifting model",
        "eta = 1.3",
        "eta = 1.3\nshifting = { model = \"lind1999\", velocity_scale = 1.0 }",
    ),
    (
        "transport velocity beside shifting",
        "eta = 1.3",
        "eta = 1.3\nshifting = { velocity_scale = 1.0 }\ntransport_velocity = {}",
    ),
    (
        "transport velocity for an unknown phase",
        "eta = 1.3",
        "eta = 1.3\ntransport_velocity = { phases = [\"oil\"] }",
    ),
    (
        "transport velocity with a negative background pressure",
        "eta = 1.3",
        "eta = 1.3\ntransport_velocity = { background_factor = -1.0 }",
    ),
    (
        "negative neighbour skin",
        "eta = 1.3",
        "eta = 1.3\nneighbour_skin = -0.1",
    ),
    (
        "neighbour skin beyond the support",
        "eta = 1.3",
        "eta = 1.3\nneighbour_skin = 2.0",
    ),
    (
        "pressure split naming no phase",
        "eta = 1.3",
        "eta = 1.3\npressure_split = { phase = \"water\", surface = 1.0 }",
    ),
    (
        "pressure split without its surface",
        "eta = 1.3",
        "eta = 1.3\npressure_split = { phase = \"liquid\" }",
    ),
    (
        "viscous transpose term with the Eq. 5 stress",
        "eta = 1.3",
        "eta = 1.3\nviscosity_transpose = true",
    ),
    (
        "unknown density diffusion form",
        "eta = 1.3",
        "eta = 1.3\ndensity_diffusion_form = \"molteni\"",
    ),
    (
        "ellipse with a negative semi-axis",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"ellipse\", center = [0.5, 0.5], semi_axes = [0.25, -0.1] }\nlabel",
    ),
    (
        "velocity field with an unknown variable",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nvelocity_field = [\"t*x\", \"0\"]\nlabel",
    ),
    (
        "velocity field that does not parse",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nvelocity_field = [\"0\", \"sin(y\"]\nlabel",
    ),
    (
        "velocity and velocity field both given",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nvelocity = [1.0, 0.0]\nvelocity_field = [\"x\", \"y\"]\nlabel",
    ),
    (
        "velocity field not finite at the block",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nlabel",
        "kind = \"circle\", center = [0.5, 0.5], radius = 0.25 }\nvelocity_field = [\"1/(x-0.5)\", \"0\"]\nlabel",
    ),
    (
        "unknown kernel correction",
        "eta = 1.3",
        "eta = 1.3\nkernel_correction = \"shepard\"",
    ),
    (
        "unknown viscosity mean",
        "eta = 1.3",
        "eta = 1.3\nviscosity_mean = \"geometric\"",
    ),
    (
        "wall guard not a boolean",
        "sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "sides = [\"left\", \"right\", \"bottom\", \"top\"], guard = \"yes\" }",
    ),
    (
        "cfl above one",
        "step = { mode = \"fixed\", dt = 5.0e-5 }",
        "step = { mode = \"adaptive\", cfl = 2.0 }",
    ),
    (
        "array of wrong length",
        "min = [0.0, 0.0], max = [1.0, 1.0] }\nwalls",
        "min = [0.0, 0.0, 0.0], max = [1.0, 1.0] }\nwalls",
    ),
    (
        "negative density band",
        "[time]",
        "[health]\ndensity_band = -1.0\n[time]",
    ),
    (
        "buoyancy on unknown phase",
        "[time]",
        "[physics]\nexplicit_buoyancy = { liquid = \"oil\" }\n[time]",
    ),
    (
        "csf model with the singular kernel",
        "[time]",
        "[physics.surface_tension]\nmodel = \"morris2000\"\nsigma = 1.0\n[time]",
    ),
    (
        "unknown surface-tension model",
        "[time]",
        "[physics.surface_tension]\nmodel = \"magic\"\nsigma = 1.0\n[time]",
    ),
    (
        "hydrostatic on unknown phase",
        "[time]",
        "[initial.hydrostatic]\nphase = \"oil\"\nsurface = 1.0\n[time]",
    ),
    (
        "projection grid finer than the particles",
        "[time]",
        "[initial.projection]\ncell = 0.5\n[time]",
    ),
    (
        "projection without passes",
        "[time]",
        "[initial.projection]\npasses = 0\n[time]",
    ),
    (
        "projection with periodic sides",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"bottom\", \"top\"] }\nboundaries = { periodic = [[\"left\", \"right\"]] }\n[initial.projection]",
    ),
    (
        "periodic sides that do not pair",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"bottom\", \"top\"] }\nboundaries = { periodic = [[\"left\", \"top\"]] }",
    ),
    (
        "periodic side that is also a wall",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }\nboundaries = { periodic = [[\"left\", \"right\"]] }",
    ),
    (
        "periodic length not a whole number of spacings",
        "max = [1.0, 1.0] }\nwalls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "max = [1.01, 1.0] }\nwalls = { sides = [\"bottom\", \"top\"] }\nboundaries = { periodic = [[\"left\", \"right\"]] }",
    ),
    (
        "periodic length under three supports",
        "max = [1.0, 1.0] }\nwalls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "max = [0.3, 1.0] }\nwalls = { sides = [\"bottom\", \"top\"] }\nboundaries = { periodic = [[\"left\", \"right\"]] }",
    ),
    (
        "unknown periodic side",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"bottom\", \"top\"] }\nboundaries = { periodic = [[\"west\", \"east\"]] }",
    ),
    (
        "wall velocity on a side without a wall",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"left\", \"right\", \"bottom\"], velocity = { top = [1.0, 0.0] } }",
    ),
    (
        "wall velocity normal to the wall",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"] }",
        "walls = { sides = [\"left\", \"right\", \"bottom\", \"top\"], velocity = { top = [1.0, 0.5] } }",
    ),
];

fn error_for(text: &str) -> String {
    match Case::from_toml_str(text, "bad.toml", &[]) {
        Err(e) => e.to_string(),
        Ok(case) => match Simulation::new_named(&case, "bad.toml") {
            Err(e) => e.to_string(),
            Ok(_) => "NO ERROR".to_string(),
        },
    }
}

#[test]
fn the_good_file_is_good() {
    let case = Case::from_toml_str(GOOD, "good.toml", &[]).unwrap();
    Simulation::new(&case).unwrap();
}

#[test]
fn every_bad_file_gets_a_message_naming_file_key_and_problem() {
    let mut out = String::new();
    for (name, from, to) in EDITS {
        assert!(GOOD.contains(from), "edit `{name}` does not apply");
        let text = GOOD.replacen(from, to, 1);
        let msg = error_for(&text);
        assert_ne!(msg, "NO ERROR", "`{name}` was accepted");
        assert!(
            msg.starts_with("bad.toml"),
            "`{name}`: message does not name the file: {msg}"
        );
        out.push_str(&format!("{name}:\n  {msg}\n"));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn bad_overrides_are_refused_with_the_key() {
    let cases: &[(&str, &str)] = &[
        ("numerics.kernel", "gaussian"),
        ("numerics.dx", "-1"),
        ("nosuch.key", "1"),
        ("blocks[9].phase", "gas"),
        ("blocks[x].phase", "gas"),
        ("numerics.dx.value", "1"),
        ("numerics.unknown", "1"),
        ("", "1"),
    ];
    let mut out = String::new();
    for (k, v) in cases {
        let err = Case::from_toml_str(GOOD, "good.toml", &[(k.to_string(), v.to_string())])
            .expect_err(&format!("{k}={v} accepted"));
        out.push_str(&format!("--set {k}={v}:\n  {err}\n"));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn overrides_apply() {
    let o = |k: &str, v: &str| (k.to_string(), v.to_string());
    let case = Case::from_toml_str(
        GOOD,
        "good.toml",
        &[
            o("numerics.kernel", "wendland_c2"),
            o("numerics.dx", "0.025"),
            o("blocks[1].label", "b1"),
        ],
    )
    .unwrap();
    assert_eq!(case.numerics.kernel, solver::kernel::KernelKind::WendlandC2);
    assert_eq!(case.numerics.dx, 0.025);
    assert_eq!(case.blocks[1].label.as_deref(), Some("b1"));
}

#[test]
fn a_case_round_trips_through_toml() {
    let case = Case::from_toml_str(GOOD, "good.toml", &[]).unwrap();
    let again = Case::from_toml_str(&case.to_toml(), "again.toml", &[]).unwrap();
    assert_eq!(case, again);
}

mod fuzz {
    use proptest::prelude::*;
    use solver::case::Case;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        /// Arbitrary text never panics the loader.
        #[test]
        fn arbitrary_text_never_panics(text in ".{0,400}") {
            let _ = Case::from_toml_str(&text, "fuzz.toml", &[]);
        }

        /// The good case with random edits (a span replaced by random TOML-ish text) never
        /// panics, and whatever it says names the file.
        #[test]
        fn mutated_cases_never_panic(start in 0usize..1200, len in 0usize..40, with in "[\\[\\]{}=,.0-9a-z\"\\- \n]{0,30}") {
            let good = super::GOOD;
            let a = start.min(good.len());
            let b = (a + len).min(good.len());
            if good.is_char_boundary(a) && good.is_char_boundary(b) {
                let text = format!("{}{}{}", &good[..a], with, &good[b..]);
                if let Err(e) = Case::from_toml_str(&text, "fuzz.toml", &[]) {
                    prop_assert!(e.to_string().starts_with("fuzz.toml"));
                }
            }
        }

        /// Random overrides never panic either.
        #[test]
        fn random_overrides_never_panic(key in "[a-z_\\[\\]0-9.]{0,30}", value in ".{0,20}") {
            let _ = Case::from_toml_str(super::GOOD, "good.toml", &[(key, value)]);
        }
    }
}
