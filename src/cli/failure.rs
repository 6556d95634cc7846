//! Why a command failed, and its exit code: decided here and nowhere else (input 2, run 3,
//! interrupted 130, anything else 1); and the small helpers every command uses to say so.

/// Why a command failed; its exit code is decided here and nowhere else.
#[derive(Debug)]
pub enum Failure {
    /// bad input: a scene, an override, an option, an input file (exit 2)
    Input(String),
    /// an I/O or output-folder problem, or another failure (exit 1)
    Other(String),
    /// the simulation blew up, or a stage could not be carried out (exit 3)
    Run(String),
    /// stopped by SIGINT or SIGTERM, its results up to then written (exit 130)
    Interrupted(String),
}

impl Failure {
    pub fn code(&self) -> u8 {
        match self {
            Failure::Other(_) => 1,
            Failure::Input(_) => 2,
            Failure::Run(_) => 3,
            Failure::Interrupted(_) => 130,
        }
    }

    pub fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Other(m) | Failure::Run(m) | Failure::Interrupted(m) => m,
        }
    }
}

/// The library's errors know whose fault they are ([`shellcrack::error::Kind`]): that
/// decides the exit code.
impl From<shellcrack::Error> for Failure {
    fn from(e: shellcrack::Error) -> Self {
        use shellcrack::error::Kind;
        let message = e.to_string();
        match e.kind() {
            Kind::Input => Failure::Input(message),
            Kind::Run => Failure::Run(message),
            Kind::Other => Failure::Other(message),
        }
    }
}

impl From<shellcrack::scene::SceneError> for Failure {
    fn from(e: shellcrack::scene::SceneError) -> Self {
        shellcrack::Error::from(e).into()
    }
}

impl From<shellcrack::memory::OverLimit> for Failure {
    fn from(e: shellcrack::memory::OverLimit) -> Self {
        shellcrack::Error::from(e).into()
    }
}

/// An output that cannot be written, as a [`Failure`].
pub fn unwritable(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Failure {
    let f = shellcrack::Error::write(path);
    move |e| f(e).into()
}

/// Bad input, as a `Result`.
pub fn bad<T>(msg: impl std::fmt::Display) -> Result<T, Failure> {
    Err(Failure::Input(msg.to_string()))
}

/// Prints a scene's warnings.
pub fn warn(loaded: &shellcrack::scene::LoadedScene) {
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
}

/// The most solver threads worth asking for: more than four per core only costs.
pub fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}
