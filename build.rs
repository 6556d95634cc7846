//! Build script: records the git commit the program is built from (`SHELLCRACK_GIT_COMMIT`,
//! with `-dirty` when the tree had uncommitted changes), for the provenance of every run.

use std::process::Command;

fn main() {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = match git(&["rev-parse", "HEAD"]) {
        Some(c) => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
            if dirty { format!("{c}-dirty") } else { c }
        }
        None => "unknown".to_string(),
    };
    println!("cargo:rustc-env=SHELLCRACK_GIT_COMMIT={commit}");
    // A new commit moves HEAD or the branch it names.
    for p in [".git/HEAD", ".git/refs/heads", ".git/packed-refs", ".git/index"] {
        println!("cargo:rerun-if-changed={p}");
    }
}
