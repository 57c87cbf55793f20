//! A corpus of bad case files for the harness's sections and the declared probes and checks
//! (`[harness]`, `[[variants]]`, `[[probes]]`, `[[checks]]` …), each with its error message
//! snapshotted (insta); the solver's own keys have their corpus in `solver/tests`. Every
//! message must name the file, the key path and the problem.

use validation::cases::file;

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
    (
        "unknown top-level key",
        "version = 1",
        "version = 1\ncolour = \"blue\"",
    ),
    (
        "unknown observer",
        "[time]",
        "[harness]\nsummary = \"s\"\nobserver = \"vortex\"\n[time]",
    ),
    (
        "unknown key in a variant",
        "[time]",
        "[[variants]]\nname = \"v\"\nreason = \"r\"\nsett = { \"numerics.dx\" = 0.1 }\n[time]",
    ),
    (
        "variant without a reason",
        "[time]",
        "[[variants]]\nname = \"v\"\n[time]",
    ),
    (
        "unknown profile",
        "[time]",
        "[profiles.fast]\n\"numerics.dx\" = 0.1\n[time]",
    ),
    (
        "unknown derived kind",
        "[time]",
        "[[derived]]\nname = \"d\"\nsummary = \"s\"\nkind = \"average\"\ninputs = []\n[time]",
    ),
    (
        "unknown probe kind",
        "[time]",
        "[[probes]]\nname = \"p\"\nkind = \"vorticity\"\n[time]",
    ),
    (
        "probe on an unknown phase",
        "[time]",
        "[[probes]]\nname = \"c\"\nkind = \"centroid\"\nphase = \"oil\"\n[time]",
    ),
    (
        "probe on an unknown label",
        "[time]",
        "[[probes]]\nname = \"c\"\nkind = \"area\"\nlabel = \"drop\"\n[time]",
    ),
    (
        "unknown key in a probe",
        "[time]",
        "[[probes]]\nname = \"c\"\nkind = \"area\"\nphsae = \"gas\"\n[time]",
    ),
    (
        "probe declared twice",
        "[time]",
        "[[probes]]\nname = \"c\"\nkind = \"area\"\n[[probes]]\nname = \"c\"\nkind = \"kinetic_energy\"\n[time]",
    ),
    (
        "check on an undeclared probe",
        "[time]",
        "[[probes]]\nname = \"c\"\nkind = \"centroid\"\n[[checks]]\nprobe = \"c\"\nkind = \"final\"\nreference = 0.5\ntolerance = 0.01\ntolerance_kind = \"abs\"\nsource = \"s\"\nbasis = \"b\"\n[time]",
    ),
    (
        "check without a reference",
        "[time]",
        "[[probes]]\nname = \"e\"\nkind = \"kinetic_energy\"\n[[checks]]\nprobe = \"e\"\nkind = \"max\"\ntolerance = 0.01\ntolerance_kind = \"abs\"\nsource = \"s\"\nbasis = \"b\"\n[time]",
    ),
    (
        "check without a basis",
        "[time]",
        "[[probes]]\nname = \"e\"\nkind = \"kinetic_energy\"\n[[checks]]\nprobe = \"e\"\nkind = \"max\"\nreference = 1.0\ntolerance = 0.01\ntolerance_kind = \"abs\"\nsource = \"s\"\nbasis = \"\"\n[time]",
    ),
    (
        "rms check with neither file nor curve",
        "[time]",
        "[[probes]]\nname = \"e\"\nkind = \"kinetic_energy\"\n[[checks]]\nprobe = \"e\"\nkind = \"rms_to_curve\"\ntolerance = 0.01\nsource = \"s\"\nbasis = \"b\"\n[time]",
    ),
    (
        "rms check with a bad curve",
        "[time]",
        "[[probes]]\nname = \"e\"\nkind = \"kinetic_energy\"\n[[checks]]\nprobe = \"e\"\nkind = \"rms_to_curve\"\ncurve = \"exp(-x*t)\"\ntolerance = 0.01\nsource = \"s\"\nbasis = \"b\"\n[time]",
    ),
    (
        "field probe at a non-finite point",
        "[time]",
        "[[probes]]\nname = \"u\"\nkind = \"field\"\nquantity = \"u\"\npoint = [0.5, nan]\n[time]",
    ),
];

fn error_for(text: &str) -> String {
    match file::load(text, "bad.toml", &[]) {
        Err(e) => e.to_string(),
        Ok(_) => "NO ERROR".to_string(),
    }
}

#[test]
fn the_good_file_is_good() {
    file::load(GOOD, "good.toml", &[]).unwrap();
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
