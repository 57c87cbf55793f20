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

fn main() {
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
