//! Where examples and tools write their files: `<target>/rudy/<name>/`,
//! with `<target>` the cargo target directory (`CARGO_TARGET_DIR` when set,
//! otherwise the one holding the running program, otherwise `./target`), so
//! that outputs land beside the build that made them and a fresh clone's
//! `git status` stays clean.

use std::io;
use std::path::{Path, PathBuf};

/// `<target>/rudy/<name>/`, created; an error names the folder that could
/// not be made (a `CARGO_TARGET_DIR` that is a file, a read-only disk).
pub fn output_dir(name: &str) -> io::Result<PathBuf> {
    make_dir(target_dir().join("rudy").join(name))
}

fn make_dir(dir: PathBuf) -> io::Result<PathBuf> {
    std::fs::create_dir_all(&dir).map_err(|e| at(&dir, e))?;
    Ok(dir)
}

/// The cargo target directory as this process sees it.
fn target_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    // `<target>/<profile>/examples/<exe>` or `<target>/<profile>/<exe>`
    // (also `<target>/<triple>/<profile>/..`): the first ancestor that holds
    // cargo's `CACHEDIR.TAG` is the target directory.
    if let Ok(exe) = std::env::current_exe() {
        if let Some(dir) = exe.ancestors().skip(1).find(|d| d.join("CACHEDIR.TAG").is_file()) {
            return dir.to_path_buf();
        }
    }
    PathBuf::from("target")
}

/// `error` with `path` in its message, so that a failed write says where.
pub fn at(path: &Path, error: io::Error) -> io::Error {
    io::Error::new(error.kind(), format!("{}: {error}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_that_cannot_be_made_is_named() {
        let file = std::env::temp_dir().join(format!("rudy-output-test-{}", std::process::id()));
        std::fs::write(&file, "not a folder").unwrap();
        // A target directory that is a file, as a bad `CARGO_TARGET_DIR`.
        let e = make_dir(file.join("rudy").join("example")).unwrap_err();
        assert!(e.to_string().contains(&file.join("rudy").join("example").display().to_string()), "{e}");
        std::fs::remove_file(&file).unwrap();
    }

    #[test]
    fn the_target_directory_is_found_from_the_test_binary() {
        // Test binaries live in `<target>/debug/deps/`.
        let dir = target_dir();
        assert!(dir.join("CACHEDIR.TAG").is_file() || std::env::var_os("CARGO_TARGET_DIR").is_some(), "{dir:?}");
    }
}
