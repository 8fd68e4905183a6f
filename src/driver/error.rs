//! The driver's error: a core error with the stage it happened in, or an output error.

use crate::driver::output::OutputError;
use crate::Error;
use std::fmt;

/// Why a driver run (a stage, a hand-off, the pipeline) stopped.
#[derive(Debug)]
pub enum RunError {
    /// The physics failed (bad input, a particle lost, the film closed, ...).
    Physics {
        /// Stage or hand-off name.
        stage: &'static str,
        /// The core error.
        source: Error,
    },
    /// Writing output failed.
    Output(OutputError),
}

/// Result of a driver operation.
pub type RunResult<T> = core::result::Result<T, RunError>;

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Physics { stage, source } => write!(f, "{stage}: {source}"),
            RunError::Output(e) => write!(f, "output: {e}"),
        }
    }
}

impl std::error::Error for RunError {}

impl From<OutputError> for RunError {
    fn from(e: OutputError) -> Self {
        RunError::Output(e)
    }
}

/// Attaches a stage name to core results.
pub trait InStage<T> {
    /// Maps a core error to [`RunError::Physics`] in `stage`.
    fn in_stage(self, stage: &'static str) -> RunResult<T>;
}

impl<T> InStage<T> for crate::Result<T> {
    fn in_stage(self, stage: &'static str) -> RunResult<T> {
        self.map_err(|source| RunError::Physics { stage, source })
    }
}
