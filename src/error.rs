//! The library's one error type: what went wrong, and whose fault it was ([`Kind`]), from
//! which the command line takes its exit code in one place; and [`SceneError`], why a scene
//! cannot be used (the scene module's errors, kept here at the bottom of the layers).

use std::path::{Path, PathBuf};

/// Why a library call failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// a scene file or `--set` override that cannot be used
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// other bad input: an input file's content, an option, a sweep file, a size over the
    /// memory limit
    #[error("{0}")]
    Input(String),
    /// an input file that cannot be read
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// the file
        path: PathBuf,
        /// why
        source: std::io::Error,
    },
    /// an output file or folder that cannot be written (a full disk says so)
    #[error("cannot write {}: {}{source}", path.display(), if source.kind() == std::io::ErrorKind::StorageFull { "the disk is full: " } else { "" })]
    Write {
        /// the file or folder
        path: PathBuf,
        /// why
        source: std::io::Error,
    },
    /// a computation that could not be carried out: a static solve that fails, a factor that
    /// is not positive definite, a run that blew up
    #[error("{0}")]
    Run(String),
    /// anything else that is not the input's fault (an output that cannot be serialised or
    /// drawn)
    #[error("{0}")]
    Other(String),
}

/// Whose fault an [`Error`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// the input's: a scene, an override, an option, an input file
    Input,
    /// the computation's: it was carried out as asked and failed
    Run,
    /// the machine's or the program's: an output that cannot be written, a bug
    Other,
}

impl Error {
    /// Whose fault it is.
    pub fn kind(&self) -> Kind {
        match self {
            Error::Scene(_) | Error::Input(_) | Error::Read { .. } => Kind::Input,
            Error::Run(_) => Kind::Run,
            Error::Write { .. } | Error::Other(_) => Kind::Other,
        }
    }

    /// `map_err(Error::read(path))`: an input file that cannot be read.
    pub fn read(path: impl AsRef<Path>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.as_ref().to_path_buf();
        move |source| Error::Read { path, source }
    }

    /// `map_err(Error::write(path))`: an output that cannot be written.
    pub fn write(path: impl AsRef<Path>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.as_ref().to_path_buf();
        move |source| Error::Write { path, source }
    }

    /// An error of this kind with this message.
    pub fn of_kind(kind: Kind, message: String) -> Error {
        match kind {
            Kind::Input => Error::Input(message),
            Kind::Run => Error::Run(message),
            Kind::Other => Error::Other(message),
        }
    }

    /// The same error with `context: ` before its message (its kind kept).
    pub fn context(self, context: impl std::fmt::Display) -> Error {
        Error::of_kind(self.kind(), format!("{context}: {self}"))
    }
}

/// Why a scene cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// the file could not be read
    #[error("{file}: cannot read: {source}")]
    Io {
        /// file
        file: PathBuf,
        /// cause
        source: std::io::Error,
    },
    /// RON syntax error, unknown field, wrong type
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// file
        file: PathBuf,
        /// 1-based line
        line: usize,
        /// 1-based column
        column: usize,
        /// what is wrong
        message: String,
    },
    /// a version this build does not read
    #[error("{file}: version: unsupported scene version {found}; this build reads version {reads}")]
    Version {
        /// file
        file: PathBuf,
        /// the version found
        found: u32,
        /// the version this build reads
        reads: u32,
    },
    /// a value outside its physical range
    #[error("{file}{}: {field}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// file
        file: PathBuf,
        /// line of the field, when it can be found
        line: Option<usize>,
        /// field path, e.g. `material.young`
        field: String,
        /// what is wrong
        message: String,
    },
    /// a bad `--set` override
    #[error("--set {spec}: {message}")]
    Override {
        /// the override as given
        spec: String,
        /// what is wrong
        message: String,
    },
    /// a problem in a referenced file (element list) or in what the scene builds
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Data {
        /// file
        file: PathBuf,
        /// 1-based line, when the problem is on one
        line: Option<usize>,
        /// what is wrong
        message: String,
    },
}

/// A `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_error_has_the_kind_of_its_cause() {
        let io = || std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        assert_eq!(Error::read("a.csv")(io()).kind(), Kind::Input);
        assert_eq!(Error::write("out")(io()).kind(), Kind::Other);
        assert_eq!(Error::Run("not positive definite".into()).kind(), Kind::Run);
        let scene = SceneError::Override {
            spec: "x=1".into(),
            message: "no field x".into(),
        };
        assert_eq!(Error::from(scene).kind(), Kind::Input);
    }

    #[test]
    fn a_full_disk_says_so() {
        let full = std::io::Error::from(std::io::ErrorKind::StorageFull);
        let e = Error::write("out/checkpoint.bin")(full);
        assert_eq!(e.kind(), Kind::Other);
        assert!(
            e.to_string()
                .starts_with("cannot write out/checkpoint.bin: the disk is full: "),
            "{e}"
        );
    }

    #[test]
    fn context_keeps_the_kind_and_the_message() {
        let e = Error::Run("diverged".into()).context("case-003");
        assert_eq!(e.kind(), Kind::Run);
        assert_eq!(e.to_string(), "case-003: diverged");
        let e = Error::read("tests.csv")(std::io::Error::new(std::io::ErrorKind::NotFound, "gone")).context("correct");
        assert_eq!(e.kind(), Kind::Input);
        assert_eq!(e.to_string(), "correct: tests.csv: cannot read: gone");
    }
}
