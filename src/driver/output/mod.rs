//! Output writers for the std driver: VTK files for ParaView, CSV time histories, PNG plots, a JSON
//! summary, per-stage progress bars and the run log.
//!
//! Nothing here knows the physics types: every writer takes plain slices (`&[f64]`, `&[[f64; 3]]`,
//! `&[i32]`) or small structs of its own, so the SPH and BEM stages, the hand-offs and the examples
//! can all use it. Every fallible function returns [`OutputResult`]; an I/O failure is an
//! [`OutputError`] naming the file and the action, never a panic.
//!
//! # File layout of a run
//!
//! A run of case `<case>` (e.g. `near_wall`, `free_field`, `bubble/near_wall`) writes into
//! `output/<case>/` ([`CaseDir::create`]`("output", case)`):
//!
//! ```text
//! output/<case>/
//! ├── log.txt                      stage-by-stage log, appended (RunLog); one "run started" line per run
//! ├── summary.json                 key results (PipelineSummary / JsonObject), pretty-printed
//! ├── <name>.csv                   time histories (CsvWriter), e.g. bem_history.csv, wall_pressure.csv
//! ├── <name>.png                   plots of the histories with the experimental values marked (LinePlot)
//! ├── <stage>.pvd                  ParaView collection of the stage's frames (FrameSeries / PvdCollection)
//! └── <stage>/
//!     ├── frame_00000.vtu          SPH particles of frame 0 (VTK XML UnstructuredGrid)
//!     ├── frame_00001.vtu          ...
//!     └── frame_00042.vtp          or a BEM surface frame (VTK XML PolyData)
//! ```
//!
//! Suggested stage names sort in pipeline order: `1_sph_detonation`, `2_bem_pulsation`, `3_sph_jet`.
//! A stage with more than one series (say the BEM meridian and its surface of revolution) uses
//! [`FrameSeries::with_prefix`]: `2_bem_pulsation/meridian_00042.vtp` listed in
//! `2_bem_pulsation_meridian.pvd`. Open the `.pvd` files in ParaView to step through the frames.
//!
//! # Conventions
//!
//! * **Units**: SI in every file unless the column or key name says otherwise (`t_ms`,
//!   `peak_wall_pressure_mpa`). Times in `.pvd` collections and in the `TimeValue` field of each VTK
//!   file are in **seconds**.
//! * **Coordinates**: VTK points are 3-D. Axisymmetric data in the meridian plane, (r, z), and planar
//!   2-D data, (x, y), are mapped to (x, y, 0) by [`vtk::to_xyz`]; vectors alike, (u_r, u_z) → (u_x,
//!   u_y, 0). So in ParaView the **axis of symmetry is the y axis** and the vertical z (pointing up,
//!   gravity along −z, as in `docs/physics.md`) is drawn upward as y. Surfaces of revolution
//!   ([`vtk::SurfaceOfRevolution`]) turn the meridian about that y axis, (r, z, θ) → (r cos θ, z,
//!   r sin θ), so their θ = 0 line lies on the meridian and on the particles of the same run. (ParaView's
//!   *Reflect* filter about x = 0 shows the full plane of an axisymmetric particle set.)
//! * **Non-finite values**: CSV writes NaN as `nan` and ±∞ as `inf`/`-inf`; JSON writes them as `null`;
//!   VTK binary arrays keep them bit for bit (ASCII VTK writes `nan`/`inf`), but VTK point coordinates
//!   must be finite.
//! * **Crash safety**: whole-file writers (`.vtu`, `.vtp`, `.pvd`, `.json`, `.png`) write a temporary
//!   file next to the target and rename it, so a file is either the old or the new complete version. A
//!   `.pvd` collection is rewritten after every frame and lists only frames that were written
//!   completely, so a crashed run still leaves a valid collection. CSV writers flush with the first row
//!   that comes [`csv::FLUSH_INTERVAL`] or more after the previous flush, on `flush()` and when dropped
//!   (also while a panic unwinds).
//!
//! # Modules
//!
//! * [`vtk`] — [`VtuWriter`] (particles), [`VtpWriter`] (polylines, polygons), [`SurfaceOfRevolution`],
//!   [`PvdCollection`], [`FrameSeries`].
//! * [`csv`] — [`CsvWriter`], [`History`] (CSV plus in-memory columns for plots).
//! * [`json`] — [`Json`], [`JsonObject`], [`PipelineSummary`].
//! * [`plot`] — [`LinePlot`] (PNG with the vendored DejaVu Sans subset, so text works on any machine).
//! * [`progress`] — [`StageProgress`], [`RunLog`].

pub mod csv;
pub mod json;
pub mod plot;
pub mod progress;
pub mod vtk;

pub use csv::{CsvWriter, History};
pub use json::{Handoff, Json, JsonObject, PipelineSummary};
pub use plot::{LinePlot, SeriesStyle};
pub use progress::{RecentRate, RunLog, StageProgress};
pub use vtk::{FrameSeries, PvdCollection, SurfaceOfRevolution, VtkEncoding, VtpWriter, VtuWriter};

use std::fmt;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Component, Path, PathBuf};
use std::prelude::rust_2021::*;

/// Result of an output operation.
pub type OutputResult<T> = core::result::Result<T, OutputError>;

/// Why an output operation failed. The message names the file or the offending input.
#[derive(Debug)]
pub enum OutputError {
    /// An I/O operation on `path` failed.
    Io {
        /// What was being done ("create", "write", "rename", ...).
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        source: io::Error,
    },
    /// An input slice has the wrong length.
    Length {
        /// Which input (e.g. `point array "pressure"`, `CSV row 12`).
        what: String,
        /// The length that was needed.
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// An input is invalid for another reason (empty name, non-finite coordinate, bad index, ...).
    Invalid {
        /// Which input.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The plotting library failed while drawing `path`.
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
}

impl OutputError {
    /// An I/O error on `path` while doing `action`.
    pub fn io(action: &'static str, path: impl Into<PathBuf>, source: io::Error) -> Self {
        OutputError::Io {
            action,
            path: path.into(),
            source,
        }
    }

    /// An invalid input `what`, rejected because of `reason`.
    pub fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        OutputError::Invalid {
            what: what.into(),
            reason: reason.into(),
        }
    }

    /// A length mismatch of input `what`.
    pub fn length(what: impl Into<String>, expected: usize, got: usize) -> Self {
        OutputError::Length {
            what: what.into(),
            expected,
            got,
        }
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::Io { action, path, source } => {
                write!(f, "cannot {action} {}: {source}", path.display())
            }
            OutputError::Length { what, expected, got } => {
                write!(f, "{what} has {got} values, expected {expected}")
            }
            OutputError::Invalid { what, reason } => write!(f, "invalid {what}: {reason}"),
            OutputError::Plot { path, message } => write!(f, "cannot draw plot {}: {message}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OutputError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// The output directory of one case, `<base>/<case>/`, created on construction.
#[derive(Debug, Clone)]
pub struct CaseDir {
    path: PathBuf,
}

impl CaseDir {
    /// Creates (if needed) `<base>/<case>/` and returns a handle on it. `case` may contain `/` for
    /// nested cases (`bubble/near_wall`) but must be relative, non-empty and free of `..`.
    pub fn create(base: impl AsRef<Path>, case: &str) -> OutputResult<Self> {
        let rel = Path::new(case);
        let ok = !case.is_empty()
            && rel
                .components()
                .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        if !ok {
            return Err(OutputError::invalid(
                std::format!("case name {case:?}"),
                "must be a non-empty relative path without `..`",
            ));
        }
        let path = base.as_ref().join(rel);
        create_dir_all(&path)?;
        Ok(CaseDir { path })
    }

    /// The directory `<base>/<case>/`.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of file `name` inside the case directory (nothing is created).
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// A frame series for `stage`: frames `<case>/<stage>/frame_NNNNN.vtu|vtp`, collection
    /// `<case>/<stage>.pvd`.
    pub fn series(&self, stage: &str) -> OutputResult<FrameSeries> {
        FrameSeries::new(&self.path, stage)
    }

    /// The run log `<case>/log.txt` (appended).
    pub fn log(&self) -> OutputResult<RunLog> {
        RunLog::open(self.path.join("log.txt"))
    }
}

/// `fs::create_dir_all` with an [`OutputError`] naming the directory.
pub(crate) fn create_dir_all(path: &Path) -> OutputResult<()> {
    fs::create_dir_all(path).map_err(|e| OutputError::io("create directory", path, e))
}

/// Writes a whole file atomically: `body` writes into `.<name>.tmp` next to `path`, which is then
/// renamed onto `path`. The parent directory is created if needed.
pub(crate) fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> OutputResult<()> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = parent {
        create_dir_all(dir)?;
    }
    let name = path
        .file_name()
        .ok_or_else(|| OutputError::invalid(std::format!("output path {}", path.display()), "has no file name"))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(".tmp");
    let tmp = match parent {
        Some(dir) => dir.join(&tmp_name),
        None => PathBuf::from(&tmp_name),
    };
    let file = fs::File::create(&tmp).map_err(|e| OutputError::io("create", &tmp, e))?;
    let mut w = BufWriter::new(file);
    let written = body(&mut w).and_then(|_| w.flush());
    drop(w);
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(OutputError::io("write", path, e));
    }
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        OutputError::io("rename temporary file onto", path, e)
    })
}

/// Appends `x` in a compact form that parses back to the same `f64`: the shortest round-trip decimal,
/// in exponent notation (`1.5e-7`) outside 1e-4 ≤ |x| < 1e15. Non-finite values give `nan`, `inf`,
/// `-inf` (callers that need something else handle them first).
pub(crate) fn push_f64(out: &mut String, x: f64) {
    use core::fmt::Write as _;
    if x.is_nan() {
        out.push_str("nan");
    } else if x.is_infinite() {
        out.push_str(if x > 0.0 { "inf" } else { "-inf" });
    } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

/// [`push_f64`] into a new string.
pub(crate) fn fmt_f64(x: f64) -> String {
    let mut s = String::new();
    push_f64(&mut s, x);
    s
}

/// Escapes `&`, `<`, `>`, `"` and `'` for an XML attribute value or text node.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f64_formatting_round_trips() {
        for &x in &[
            0.0,
            1.0,
            -2.5,
            0.1 + 0.2,
            1e-20,
            6.02e23,
            101325.0,
            1.0e-4,
            9.99e14,
            1e15,
            f64::MIN_POSITIVE,
        ] {
            let s = fmt_f64(x);
            let back: f64 = s.parse().unwrap();
            std::println!("{x:e} -> {s}");
            assert_eq!(back, x);
        }
        assert_eq!(fmt_f64(f64::NAN), "nan");
        assert_eq!(fmt_f64(f64::NEG_INFINITY), "-inf");
        assert_eq!(fmt_f64(1e-20), "1e-20");
    }

    #[test]
    fn case_names_are_checked() {
        let base = std::env::temp_dir().join("undex_case_dir_test");
        assert!(CaseDir::create(&base, "").is_err());
        assert!(CaseDir::create(&base, "../evil").is_err());
        assert!(CaseDir::create(&base, "/abs").is_err());
        let c = CaseDir::create(&base, "bubble/near_wall").unwrap();
        assert!(c.path().is_dir());
        assert_eq!(c.file("summary.json"), base.join("bubble/near_wall/summary.json"));
    }

    #[test]
    fn xml_escaping() {
        assert_eq!(xml_escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
