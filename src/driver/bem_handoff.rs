//! The BEM state at the BEM → SPH hand-off as a small text file, `output/<case>/bem_handoff.txt`,
//! so that stage 3 can be rerun (at another resolution, with other SPH settings) without rerunning
//! stages 1 and 2 (`cargo run --release --example near_wall -- --stage3-only --sph3-dx 0.002`).
//!
//! # Format (version 3; version 2, written before the tank's side walls, is still read)
//!
//! UTF-8 text, one record per line, fields separated by blanks; lines starting with `#` are
//! comments. Numbers are written with Rust's shortest round-trip formatting, so reading gives the
//! same f64 bit for bit.
//!
//! ```text
//! undex-bem-handoff 3
//! case <name>                      the case the state belongs to (checked on reading)
//! t <s>                            hand-off time [s]
//! t_r_max <s>                      time of the bubble's maximum radius in stage 2 [s]
//! volume <m3>                      bubble volume [m³]
//! p_gas <Pa>                       gas pressure [Pa]
//! params <22 numbers>              BemParams: epsilon lambda delta z_ref v_ref wall_z dphi dt_max
//!                                  jet_distance film_gap has_wall smooth_every redistribute_every reserved
//!                                  energy_tol dt_min surface_z has_surface reserved_tank
//!                                  cylinder_radius cylinder_nodes reserved_cylinder
//!                                  (version 2: the first 19, no cylinder)
//! scaling <7 numbers>              BemScaling [SI]: length pressure density velocity time p_inf p_vapour
//! nodes <n>                        then n lines, top pole → bottom pole, of 14 numbers:
//!   r z phi dphi_dn phi_t dphi_t_dn u_r u_z   (SI: m, m, m²/s, m/s, m²/s², m/s², m/s, m/s)
//!   r' z' phi' q' phit' qt'                   (the nondimensional state the field evaluator reads)
//! cylinder <m>                     (version 3) then m lines, the side wall's ring nodes
//!   phi' phit'                     (bottom → top: φ and φ_t there, nondimensional; m =
//!                                  cylinder_nodes, 0 without side walls)
//! ```

use std::prelude::rust_2021::*;

use std::fmt::Write as _;
use std::path::Path;

use crate::bem::{BemParams, BemScaling};
use crate::driver::bem_stage::{BemFinal, NdState};
use crate::driver::error::RunResult;
use crate::driver::output::OutputError;

/// File name of the hand-off state inside the case directory.
pub const FILE_NAME: &str = "bem_handoff.txt";

/// Numbers on the `params` line (version 3; version 2 has the first [`PARAMS_V2`]).
const PARAMS: usize = 22;
const PARAMS_V2: usize = 19;

const MAGIC: &str = "undex-bem-handoff 3";
const MAGIC_V2: &str = "undex-bem-handoff 2";

/// The BEM state at the hand-off with what stage 3 needs beside it.
#[derive(Debug, Clone)]
pub struct BemHandoffFile {
    /// Case name (`CaseConfig::name`).
    pub case: String,
    /// Time of the maximum radius in stage 2 [s] (the wall-load record splits stage 2 there).
    pub t_r_max: f64,
    /// The BEM state.
    pub state: BemFinal,
}

fn params_row(p: &BemParams) -> [f64; PARAMS] {
    [
        p.epsilon,
        p.lambda,
        p.delta,
        p.z_ref,
        p.v_ref,
        p.wall_z,
        p.dphi,
        p.dt_max,
        p.jet_distance,
        p.film_gap,
        p.has_wall as f64,
        p.smooth_every as f64,
        p.redistribute_every as f64,
        p.reserved as f64,
        p.energy_tol,
        p.dt_min,
        p.surface_z,
        p.has_surface as f64,
        p.reserved_tank as f64,
        p.cylinder_radius,
        p.cylinder_nodes as f64,
        p.reserved_cylinder as f64,
    ]
}

fn scaling_row(s: &BemScaling) -> [f64; 7] {
    [s.length, s.pressure, s.density, s.velocity, s.time, s.p_inf, s.p_vapour]
}

/// Appends a line: `key` then the numbers of `v` in round-trip form (shared with
/// [`crate::driver::sph_handoff`]).
pub(crate) fn push_row(out: &mut String, key: &str, v: &[f64]) {
    out.push_str(key);
    for x in v {
        let _ = write!(out, " {x:e}");
    }
    out.push('\n');
}

/// The text of the file (see the [module docs](self)).
pub fn to_text(case: &str, t_r_max: f64, s: &BemFinal) -> String {
    let mut o = String::new();
    o.push_str(MAGIC);
    o.push('\n');
    o.push_str("# BEM state at the BEM -> SPH hand-off (undex driver::bem_handoff, format in its docs)\n");
    let _ = writeln!(o, "case {case}");
    push_row(&mut o, "t", &[s.t]);
    push_row(&mut o, "t_r_max", &[t_r_max]);
    push_row(&mut o, "volume", &[s.volume]);
    push_row(&mut o, "p_gas", &[s.p_gas]);
    push_row(&mut o, "params", &params_row(&s.params));
    push_row(&mut o, "scaling", &scaling_row(&s.scaling));
    let n = s.r.len();
    let _ = writeln!(o, "nodes {n}");
    let nd = &s.nd;
    for k in 0..n {
        let row = [
            s.r[k],
            s.z[k],
            s.phi[k],
            s.dphi_dn[k],
            s.phi_t[k],
            s.dphi_t_dn[k],
            s.velocity[k][0],
            s.velocity[k][1],
            nd.r[k],
            nd.z[k],
            nd.phi[k],
            nd.q[k],
            nd.phit[k],
            nd.qt[k],
        ];
        push_row(&mut o, "", &row);
    }
    let _ = writeln!(o, "cylinder {}", nd.phic.len());
    for (a, b) in nd.phic.iter().zip(&nd.phitc) {
        push_row(&mut o, "", &[*a, *b]);
    }
    o
}

/// Writes the file `path`.
pub fn write(path: &Path, case: &str, t_r_max: f64, s: &BemFinal) -> RunResult<()> {
    write_text(path, &to_text(case, t_r_max, s))
}

fn bad(what: &str) -> OutputError {
    malformed("BEM hand-off file", "driver::bem_handoff", what)
}

/// The error for a malformed line `what` of the text file `file` whose format module is `module`.
pub(crate) fn malformed(file: &str, module: &str, what: &str) -> OutputError {
    OutputError::invalid(format!("{file}: {what}"), format!("malformed (see {module})"))
}

/// The numbers of line `line` after its key `key`, exactly `n` of them.
fn numbers(line: Option<&str>, key: &str, n: usize) -> Result<Vec<f64>, OutputError> {
    numbers_or(line, key, n, bad)
}

/// The numbers of line `line` after its key `key`, exactly `n` finite ones, or the error `bad(key)`
/// (shared with [`crate::driver::sph_handoff`]).
pub(crate) fn numbers_or(
    line: Option<&str>,
    key: &str,
    n: usize,
    bad: fn(&str) -> OutputError,
) -> Result<Vec<f64>, OutputError> {
    let line = line.ok_or_else(|| bad(key))?;
    let mut it = line.split_whitespace();
    if !key.is_empty() && it.next() != Some(key) {
        return Err(bad(key));
    }
    let v: Vec<f64> = it
        .map(|w| w.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(key))?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(bad(key));
    }
    Ok(v)
}

/// Parses the text of a file (see the [module docs](self)).
pub fn from_text(text: &str) -> Result<BemHandoffFile, OutputError> {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty());
    let version = match lines.next().map(str::trim) {
        Some(MAGIC) => 3,
        Some(MAGIC_V2) => 2,
        _ => return Err(bad("first line (version)")),
    };
    let case = lines
        .next()
        .and_then(|l| l.strip_prefix("case "))
        .ok_or_else(|| bad("case"))?
        .trim()
        .to_string();
    let t = numbers(lines.next(), "t", 1)?[0];
    let t_r_max = numbers(lines.next(), "t_r_max", 1)?[0];
    let volume = numbers(lines.next(), "volume", 1)?[0];
    let p_gas = numbers(lines.next(), "p_gas", 1)?[0];
    let mut p = numbers(lines.next(), "params", if version == 3 { PARAMS } else { PARAMS_V2 })?;
    // version 2 had no side wall
    p.resize(PARAMS, 0.0);
    let count = |x: f64| {
        if x >= 0.0 && x.fract() == 0.0 && x <= u32::MAX as f64 {
            Ok(x as u32)
        } else {
            Err(bad("params"))
        }
    };
    let params = BemParams {
        epsilon: p[0],
        lambda: p[1],
        delta: p[2],
        z_ref: p[3],
        v_ref: p[4],
        wall_z: p[5],
        dphi: p[6],
        dt_max: p[7],
        jet_distance: p[8],
        film_gap: p[9],
        has_wall: count(p[10])?,
        smooth_every: count(p[11])?,
        redistribute_every: count(p[12])?,
        reserved: count(p[13])?,
        energy_tol: p[14],
        dt_min: p[15],
        surface_z: p[16],
        has_surface: count(p[17])?,
        reserved_tank: count(p[18])?,
        cylinder_radius: p[19],
        cylinder_nodes: count(p[20])?,
        reserved_cylinder: count(p[21])?,
    };
    let sc = numbers(lines.next(), "scaling", 7)?;
    let scaling = BemScaling {
        length: sc[0],
        pressure: sc[1],
        density: sc[2],
        velocity: sc[3],
        time: sc[4],
        p_inf: sc[5],
        p_vapour: sc[6],
    };
    let n: usize = lines
        .next()
        .and_then(|l| l.strip_prefix("nodes "))
        .and_then(|w| w.trim().parse().ok())
        .filter(|&n| n >= 3)
        .ok_or_else(|| bad("nodes"))?;
    let mut cols: Vec<Vec<f64>> = (0..14).map(|_| Vec::with_capacity(n)).collect();
    for _ in 0..n {
        let row = numbers(lines.next(), "", 14)?;
        for (c, x) in cols.iter_mut().zip(row) {
            c.push(x);
        }
    }
    let (mut phic, mut phitc) = (Vec::new(), Vec::new());
    if version == 3 {
        let m: usize = lines
            .next()
            .and_then(|l| l.strip_prefix("cylinder "))
            .and_then(|w| w.trim().parse().ok())
            .filter(|&m| m == params.cylinder_nodes as usize)
            .ok_or_else(|| bad("cylinder"))?;
        for _ in 0..m {
            let row = numbers(lines.next(), "", 2)?;
            phic.push(row[0]);
            phitc.push(row[1]);
        }
    }
    if lines.next().is_some() {
        return Err(bad("trailing lines after the nodes"));
    }
    let mut c = cols.into_iter();
    let mut next = || c.next().unwrap_or_default();
    let (r, z, phi, dphi_dn, phi_t, dphi_t_dn) = (next(), next(), next(), next(), next(), next());
    let (ur, uz) = (next(), next());
    let nd = NdState {
        r: next(),
        z: next(),
        phi: next(),
        q: next(),
        phit: next(),
        qt: next(),
        phic,
        phitc,
    };
    let state = BemFinal {
        t,
        r,
        z,
        phi,
        dphi_dn,
        phi_t,
        dphi_t_dn,
        velocity: ur.into_iter().zip(uz).map(|(a, b)| [a, b]).collect(),
        volume,
        p_gas,
        params,
        scaling,
        nd,
    };
    Ok(BemHandoffFile { case, t_r_max, state })
}

/// Reads the file `path`.
pub fn read(path: &Path) -> RunResult<BemHandoffFile> {
    read_parsed(path, from_text)
}

/// Reads the text file `path` and parses it with `parse` (the hand-off files' common reader).
pub(crate) fn read_parsed<T>(path: &Path, parse: fn(&str) -> Result<T, OutputError>) -> RunResult<T> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io("read", path, e))?;
    Ok(parse(&text)?)
}

/// Writes `text` to the file `path` (the hand-off files' common writer).
pub(crate) fn write_text(path: &Path, text: &str) -> RunResult<()> {
    std::fs::write(path, text).map_err(|e| OutputError::io("write", path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A made-up state (values need not be a BEM solution): the file carries it bit for bit.
    fn state() -> BemFinal {
        let n = 5;
        let f = |a: f64| (0..n).map(|k| a * (k as f64 + 0.1) / 3.0).collect::<Vec<_>>();
        BemFinal {
            t: 0.052_4,
            r: f(0.1),
            z: f(-0.2),
            phi: f(1.7),
            dphi_dn: f(-3.3),
            phi_t: f(1e3),
            dphi_t_dn: f(7e-9),
            velocity: f(2.0).into_iter().zip(f(-95.8)).map(|(a, b)| [a, b]).collect(),
            volume: 1.234e-4,
            p_gas: 6.4e4,
            params: BemParams::benchmark(100.0, 1.25, 0.1),
            scaling: BemScaling {
                length: 0.25,
                pressure: 1.1e5,
                density: 1000.0,
                velocity: 10.5,
                time: 0.0238,
                p_inf: 1.11e5,
                p_vapour: 2.3e3,
            },
            nd: NdState {
                r: f(0.4),
                z: f(-0.8),
                phi: f(0.6),
                q: f(1.0 / 7.0),
                phit: f(2.5),
                qt: f(f64::MIN_POSITIVE),
                phic: Vec::new(),
                phitc: Vec::new(),
            },
        }
    }

    #[test]
    fn the_file_round_trips_bit_for_bit() {
        let s = state();
        let back = from_text(&to_text("near_wall", 0.0268, &s)).unwrap();
        assert_eq!(back.case, "near_wall");
        assert_eq!(back.t_r_max, 0.0268);
        let b = &back.state;
        assert_eq!((b.t, b.volume, b.p_gas), (s.t, s.volume, s.p_gas));
        assert_eq!((b.params, b.scaling), (s.params, s.scaling));
        assert_eq!((&b.r, &b.z, &b.phi, &b.dphi_dn), (&s.r, &s.z, &s.phi, &s.dphi_dn));
        assert_eq!(
            (&b.phi_t, &b.dphi_t_dn, &b.velocity),
            (&s.phi_t, &s.dphi_t_dn, &s.velocity)
        );
        assert_eq!(b.nd, s.nd);
    }

    #[test]
    fn a_state_with_the_side_walls_round_trips_and_version_2_is_read() {
        let mut s = state();
        (s.params.cylinder_radius, s.params.cylinder_nodes) = (3.7, 3);
        s.nd.phic = vec![0.1, -0.25, 1.0 / 3.0];
        s.nd.phitc = vec![2.0, f64::MIN_POSITIVE, -7.5];
        let back = from_text(&to_text("near_wall_tank_walls", 0.0268, &s)).unwrap();
        assert_eq!(back.state.params, s.params);
        assert_eq!(back.state.nd, s.nd);
        // a cylinder count that disagrees with the parameters is refused
        let text = to_text("near_wall_tank_walls", 0.0268, &s);
        assert!(from_text(&text.replace("cylinder 3", "cylinder 2")).is_err());
        // version 2: 19 parameters, no cylinder section
        let s2 = state();
        let v3 = to_text("near_wall", 0.0268, &s2);
        let mut v2: Vec<String> = Vec::new();
        for l in v3.lines() {
            if l.starts_with("cylinder ") {
                continue;
            }
            if let Some(rest) = l.strip_prefix("params ") {
                let w: Vec<&str> = rest.split_whitespace().collect();
                v2.push(format!("params {}", w[..PARAMS_V2].join(" ")));
            } else {
                v2.push(l.replace(MAGIC, MAGIC_V2));
            }
        }
        let back = from_text(&v2.join("\n")).unwrap();
        assert_eq!((back.state.params, &back.state.nd), (s2.params, &s2.nd));
    }

    #[test]
    fn a_truncated_or_altered_file_is_refused() {
        let text = to_text("near_wall", 0.0268, &state());
        let lines: Vec<&str> = text.lines().collect();
        // drop the last node line (before the empty cylinder section)
        let cut = [&lines[..lines.len() - 2], &lines[lines.len() - 1..]]
            .concat()
            .join("\n");
        assert!(from_text(&cut).is_err());
        assert!(from_text(&text.replace("undex-bem-handoff 3", "undex-bem-handoff 1")).is_err());
        assert!(from_text(&text.replacen("volume 1.234e-4", "volume NaN", 1)).is_err());
        assert!(from_text(&format!("{text}1 2 3\n")).is_err());
    }
}
