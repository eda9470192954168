//! Writing a model's `#[export]` texts to files: `rudy::export::write(dir,
//! Name::EXPORTS)` (the C header and source, the Octave functions, the NumPy
//! module, the LaTeX and text documents).

use std::io;
use std::path::{Path, PathBuf};

/// Writes each `(file name, text)` into `dir` (created), returning the
/// paths; an error names the folder or file that could not be written.
pub fn write(dir: impl AsRef<Path>, files: &[(&str, &str)]) -> io::Result<Vec<PathBuf>> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| crate::output::at(dir, e))?;
    let mut written = Vec::with_capacity(files.len());
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| crate::output::at(&path, e))?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_unwritable_folder_is_named() {
        let file = std::env::temp_dir().join(format!("rudy-export-test-{}", std::process::id()));
        std::fs::write(&file, "not a folder").unwrap();
        let e = super::write(file.join("out"), &[("a.c", "int x;")]).unwrap_err();
        assert!(e.to_string().contains(&file.join("out").display().to_string()), "{e}");
        std::fs::remove_file(&file).unwrap();
    }
}
