//! The stage-2 start of the SPH → BEM hand-off as a small text file, `output/<case>/sph_handoff.txt`,
//! so that stage 2 can be rerun (with the tank, the nonlinear free surface, other BEM nodes) without
//! rerunning stage 1 (`cargo run --release --example near_wall -- --stage2-only --tank`).
//!
//! # Format (version 1)
//!
//! UTF-8 text, one record per line, fields separated by blanks; lines starting with `#` are
//! comments. Numbers are written in Rust's round-trip form, so reading gives the same f64 bit for
//! bit, and the rerun starts from exactly the state the full run handed over.
//!
//! ```text
//! undex-sph-handoff 1
//! case <name>                      the case the state belongs to (checked on reading)
//! t <s>                            hand-off time [s]
//! volume <m3>                      bubble volume V0 inside the extracted interface [m³]
//! p_gas <Pa>                       the BEM gas pressure handed over (energy-consistent) [Pa]
//! products_energy <J>              internal energy of the products Σ m e [J]
//! nodes <n>                        then n lines, top pole → bottom pole, of 3 numbers:
//!   r z un                         meridian node [m, m] and outward normal wall speed [m/s]
//! ```

use std::prelude::rust_2021::*;

use std::fmt::Write as _;
use std::path::Path;

use crate::driver::bem_handoff::{malformed, numbers_or, push_row, read_parsed, write_text};
use crate::driver::error::RunResult;
use crate::driver::output::OutputError;

/// File name of the hand-off state inside the case directory.
pub const FILE_NAME: &str = "sph_handoff.txt";

const MAGIC: &str = "undex-sph-handoff 1";

/// What stage 2 starts from, as the full run handed it over.
#[derive(Debug, Clone, PartialEq)]
pub struct SphHandoffFile {
    /// Case name (`CaseConfig::name`).
    pub case: String,
    /// Hand-off time [s].
    pub t: f64,
    /// Bubble volume inside the extracted interface [m³].
    pub volume: f64,
    /// BEM gas pressure handed over [Pa].
    pub p_gas: f64,
    /// Internal energy of the products [J].
    pub products_energy: f64,
    /// Meridian nodes r [m], top pole → bottom pole.
    pub r: Vec<f64>,
    /// Meridian nodes z [m].
    pub z: Vec<f64>,
    /// Outward normal speed of the bubble wall at the nodes [m/s].
    pub un_outward: Vec<f64>,
}

fn bad(what: &str) -> OutputError {
    malformed("SPH hand-off file", "driver::sph_handoff", what)
}

/// The text of the file (see the [module docs](self)).
pub fn to_text(s: &SphHandoffFile) -> String {
    let mut o = String::new();
    o.push_str(MAGIC);
    o.push('\n');
    o.push_str("# stage-2 start at the SPH -> BEM hand-off (undex driver::sph_handoff, format in its docs)\n");
    let _ = writeln!(o, "case {}", s.case);
    push_row(&mut o, "t", &[s.t]);
    push_row(&mut o, "volume", &[s.volume]);
    push_row(&mut o, "p_gas", &[s.p_gas]);
    push_row(&mut o, "products_energy", &[s.products_energy]);
    let _ = writeln!(o, "nodes {}", s.r.len());
    for k in 0..s.r.len() {
        push_row(&mut o, "", &[s.r[k], s.z[k], s.un_outward[k]]);
    }
    o
}

/// Writes the file `path`. Refuses a state whose node columns differ in length.
pub fn write(path: &Path, s: &SphHandoffFile) -> RunResult<()> {
    if s.z.len() != s.r.len() || s.un_outward.len() != s.r.len() {
        return Err(OutputError::length(
            "SPH hand-off nodes (z, un)",
            s.r.len(),
            s.z.len().min(s.un_outward.len()),
        )
        .into());
    }
    write_text(path, &to_text(s))
}

/// Parses the text of a file (see the [module docs](self)).
pub fn from_text(text: &str) -> Result<SphHandoffFile, OutputError> {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty());
    if lines.next().map(str::trim) != Some(MAGIC) {
        return Err(bad("first line (version)"));
    }
    let case = lines
        .next()
        .and_then(|l| l.strip_prefix("case "))
        .ok_or_else(|| bad("case"))?
        .trim()
        .to_string();
    let mut one = |key: &str| numbers_or(lines.next(), key, 1, bad).map(|v| v[0]);
    let (t, volume, p_gas, products_energy) = (one("t")?, one("volume")?, one("p_gas")?, one("products_energy")?);
    if !(volume > 0.0 && p_gas > 0.0) {
        return Err(bad("volume and p_gas must be > 0"));
    }
    let n: usize = lines
        .next()
        .and_then(|l| l.strip_prefix("nodes "))
        .and_then(|w| w.trim().parse().ok())
        .filter(|&n| n >= 3)
        .ok_or_else(|| bad("nodes"))?;
    let (mut r, mut z, mut un) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        let row = numbers_or(lines.next(), "", 3, bad)?;
        r.push(row[0]);
        z.push(row[1]);
        un.push(row[2]);
    }
    if lines.next().is_some() {
        return Err(bad("trailing lines after the nodes"));
    }
    Ok(SphHandoffFile {
        case,
        t,
        volume,
        p_gas,
        products_energy,
        r,
        z,
        un_outward: un,
    })
}

/// Reads the file `path`.
pub fn read(path: &Path) -> RunResult<SphHandoffFile> {
    read_parsed(path, from_text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> SphHandoffFile {
        let n = 5;
        let th = |k: usize| core::f64::consts::PI * k as f64 / (n - 1) as f64;
        SphHandoffFile {
            case: "near_wall".into(),
            t: 2.67e-4,
            volume: 1.0 / 3.0 * 1e-4,
            p_gas: 7.6712345678901e6,
            products_energy: 2329.123456789,
            r: (0..n).map(|k| 0.03 * th(k).sin()).collect(),
            z: (0..n).map(|k| 0.03 * th(k).cos() + 0.1 / 7.0).collect(),
            un_outward: (0..n).map(|k| 40.0 + 0.1 * k as f64 / 3.0).collect(),
        }
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let s = sample();
        let back = from_text(&to_text(&s)).unwrap();
        assert_eq!(back, s);
        for (a, b) in back.z.iter().zip(&s.z) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    #[test]
    fn malformed_files_are_refused() {
        let good = to_text(&sample());
        let cases = [
            good.replace("undex-sph-handoff 1", "undex-sph-handoff 9"),
            good.replace("nodes 5", "nodes 6"),
            good.replace("nodes 5", "nodes 2"),
            good.replacen("p_gas ", "p_gas -", 1),
            good.replacen("volume ", "volume NaN ", 1),
            good.replacen("t 2.67e-4", "t inf", 1),
            format!("{good}1 2 3\n"),
            good.lines().take(8).collect::<Vec<_>>().join("\n"),
        ];
        for (k, text) in cases.iter().enumerate() {
            assert!(from_text(text).is_err(), "case {k} was accepted");
        }
    }
}
