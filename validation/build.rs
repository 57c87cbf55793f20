//! Records the commit the binary is built from as `VALIDATION_GIT_COMMIT`, with `-dirty`
//! when a tracked source of the binary (`SOURCES`) differs from it, so every result names
//! the code that ran wherever the binary is started (not the commit of whatever directory it
//! runs in). Without git, or outside a repository (an unpacked source archive), it is
//! `unknown`.

use std::process::Command;

/// `git ARGS` in the package's directory, its trimmed output if it succeeded.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        // `status` must not rewrite the index: that would rerun this script at every build.
        .env("GIT_OPTIONAL_LOCKS", "0")
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// What the binary is built from or embeds, relative to this package: a change to any of
/// them reruns this script, and `-dirty` means one of them differs from the commit.
const SOURCES: [&str; 8] = [
    "build.rs",
    "Cargo.toml",
    "src",
    "cases",
    "../solver",
    "../reference-data",
    "../Cargo.toml",
    "../Cargo.lock",
];

/// Writes `$OUT_DIR/case_files.rs`: every `cases/*.toml` as (file name, text), sorted by name,
/// so the binary carries its case files and a new file is registered without code.
fn embed_case_files() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("validation/cases exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    let mut out = String::from("/// Every case file of `validation/cases/`: (file name, text).\npub const CASE_FILES: &[(&str, &str)] = &[\n");
    for n in &names {
        let path = dir.join(n);
        out.push_str(&format!(
            "    ({n:?}, include_str!({:?})),\n",
            path.display().to_string()
        ));
    }
    out.push_str("];\n");
    let target = std::path::Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("case_files.rs");
    std::fs::write(target, out).expect("OUT_DIR is writable");
}

fn main() {
    embed_case_files();
    let commit = git(&["rev-parse", "--short=12", "HEAD"]);
    let status: Vec<&str> = ["status", "--porcelain", "--untracked-files=no", "--"]
        .into_iter()
        .chain(SOURCES)
        .collect();
    let dirty = commit.is_some() && git(&status).is_some_and(|s| !s.is_empty());
    let name = match commit {
        Some(c) if dirty => format!("{c}-dirty"),
        Some(c) => c,
        None => "unknown".into(),
    };
    println!("cargo:rustc-env=VALIDATION_GIT_COMMIT={name}");
    // Again when the commit moves (HEAD, its branch's ref) or a source changes (which can
    // make it dirty or clean).
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        let head = git(&["symbolic-ref", "-q", "HEAD"]);
        // A path that does not exist would rerun the script at every build.
        for file in ["HEAD".to_string(), "packed-refs".to_string()]
            .into_iter()
            .chain(head)
        {
            let path = format!("{dir}/{file}");
            if std::path::Path::new(&path).exists() {
                println!("cargo:rerun-if-changed={path}");
            }
        }
    }
    for path in SOURCES {
        println!("cargo:rerun-if-changed={path}");
    }
}
