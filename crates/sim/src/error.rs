//! Errors: bad input (a file, a key, a value) and I/O. A simulation that diverges is not an
//! error: it is an [`crate::executor::Outcome`].

use std::path::PathBuf;

/// Where in an input file a problem sits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file (or `<built-in NAME>` for embedded files).
    pub file: String,
    /// 1-based line and column, when known.
    pub line_col: Option<(usize, usize)>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line_col {
            Some((l, c)) => write!(f, "{}:{}:{}", self.file, l, c),
            None => write!(f, "{}", self.file),
        }
    }
}

/// Everything that can go wrong before or around a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file is not valid TOML or does not fit the schema (unknown key, wrong type, …).
    #[error("{location}: {message}{}", quoted_at(quoted))]
    Parse {
        /// Where.
        location: Location,
        /// The parser's message, with the offending key.
        message: String,
        /// The offending text as the file has it, where it is safe to quote (shown after the
        /// message as `` (at `…`) ``); `None` for generated or unquotable text.
        quoted: Option<String>,
    },
    /// A key parsed but its value is out of range.
    #[error("{location}: key `{key}` = {value}: {message}")]
    Invalid {
        /// Where.
        location: Location,
        /// Dotted key path.
        key: String,
        /// The value as written (or computed).
        value: String,
        /// What it must be.
        message: String,
    },
    /// The output directory already holds results.
    #[error("{}: already holds results ({file}); pass --force to overwrite", dir.display())]
    OutputExists {
        /// The directory.
        dir: PathBuf,
        /// The first result file found.
        file: String,
    },
    /// Another process is writing into the output directory.
    #[error(
        "{}: in use by another auvdive ({holder}); wait for it to finish or choose another --out",
        dir.display()
    )]
    Locked {
        /// The directory.
        dir: PathBuf,
        /// Who holds it, as its lock file says.
        holder: String,
    },
    /// A result directory that its writer did not finish (killed, out of space, stopped
    /// early), or whose files no longer match its manifest.
    #[error("{}: incomplete results: {reason}", dir.display())]
    Incomplete {
        /// The directory.
        dir: PathBuf,
        /// What is missing or who left it unfinished, and what to do.
        reason: String,
    },
    /// A command-line argument out of range or in conflict (the message says which and why).
    #[error("{message}")]
    Usage {
        /// What is wrong, naming the flag and its value.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// What kind of failure an [`Error`] is: the CLI's exit code and Python's exception class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Bad input: a file, key, value or argument (exit code 2, Python `auvdive.InputError`).
    Input,
    /// A file that cannot be read or written, or a directory in use (exit code 4, Python
    /// `auvdive.OutputError`).
    Output,
}

impl Error {
    /// What kind of failure this is.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Parse { .. }
            | Self::Invalid { .. }
            | Self::OutputExists { .. }
            | Self::Incomplete { .. }
            | Self::Usage { .. } => ErrorKind::Input,
            Self::Io { .. } | Self::Locked { .. } => ErrorKind::Output,
        }
    }

    /// Exit code for the CLI: 2 bad input, 4 I/O.
    pub fn exit_code(&self) -> i32 {
        match self.kind() {
            ErrorKind::Input => 2,
            ErrorKind::Output => 4,
        }
    }

    /// A bad command-line argument.
    pub fn usage(message: impl Into<String>) -> Self {
        Self::Usage {
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}

/// Result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// The `` (at `…`) `` suffix of a parse error that quotes its token.
fn quoted_at(quoted: &Option<String>) -> String {
    quoted
        .as_deref()
        .map_or_else(String::new, |t| format!(" (at `{t}`)"))
}
