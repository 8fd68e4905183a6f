//! A small JSON writer for run summaries and benchmark records (no serde).
//!
//! [`JsonObject`] keeps its keys in insertion order and pretty-prints with two-space indentation.
//! Numbers are written as the shortest decimal that parses back to the same `f64` (integers given as
//! integers stay integers). **NaN and ±∞, which JSON cannot represent, are written as `null`**, so a
//! quantity that a run could not measure reads as `null`. Strings are escaped per RFC 8259.
//!
//! [`PipelineSummary`] is the `summary.json` of the three-stage pipeline (issue 5's keys); other
//! summaries (the BEM `bubble` example's, benchmark records) are built directly as a [`JsonObject`]:
//!
//! ```no_run
//! # use undex::driver::output::JsonObject;
//! # fn main() -> Result<(), undex::driver::output::OutputError> {
//! JsonObject::new()
//!     .with("r_max_m", 0.2698)
//!     .with("t_r_max_ms", 21.1)
//!     .with("t_jet_ms", 43.5)
//!     .with("jet_speed_mps", f64::NAN) // written as null
//!     .write("output/bubble/near_wall/summary.json")?;
//! # Ok(()) }
//! ```

use super::{fmt_f64, write_atomic, OutputResult};
use std::io::Write;
use std::path::Path;
use std::prelude::rust_2021::*;

/// A JSON value.
#[derive(Debug, Clone, PartialEq)]
pub enum Json {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number; NaN and ±∞ are written as `null`.
    Number(f64),
    /// An integer, written exactly.
    Int(i64),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Json>),
    /// An object with keys in insertion order.
    Object(JsonObject),
}

/// A JSON object whose keys keep their insertion order.
///
/// ```
/// # use undex::driver::output::JsonObject;
/// let o = JsonObject::new()
///     .with("case", "near_wall")
///     .with("r_max_m", 0.2711)
///     .with("jet_toward_wall", true)
///     .with("t_ms", vec![0.0, 0.5, f64::NAN])
///     .with("handoff", JsonObject::new().with("v0_m3", 1.2e-5));
/// assert_eq!(o.to_compact_string(),
///     r#"{"case":"near_wall","r_max_m":0.2711,"jet_toward_wall":true,"t_ms":[0,0.5,null],"handoff":{"v0_m3":1.2e-5}}"#);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JsonObject {
    entries: Vec<(String, Json)>,
}

impl JsonObject {
    /// An empty object.
    pub fn new() -> Self {
        Self::default()
    }

    /// Builder form of [`insert`](Self::insert).
    pub fn with(mut self, key: &str, value: impl Into<Json>) -> Self {
        self.insert(key, value);
        self
    }

    /// Sets `key` to `value`: a new key goes last, an existing key keeps its place and gets the new value.
    pub fn insert(&mut self, key: &str, value: impl Into<Json>) {
        let value = value.into();
        match self.entries.iter_mut().find(|(k, _)| k == key) {
            Some(e) => e.1 = value,
            None => self.entries.push((key.to_string(), value)),
        }
    }

    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&Json> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// The entries in order.
    pub fn entries(&self) -> &[(String, Json)] {
        &self.entries
    }

    /// The number of keys.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the object has no keys.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Pretty-printed text (two-space indent, trailing newline).
    pub fn to_pretty_string(&self) -> String {
        let mut s = String::new();
        write_value(&mut s, &Json::Object(self.clone()), Some(0));
        s.push('\n');
        s
    }

    /// Text on one line, without spaces.
    pub fn to_compact_string(&self) -> String {
        let mut s = String::new();
        write_value(&mut s, &Json::Object(self.clone()), None);
        s
    }

    /// Writes the pretty-printed object to `path` atomically (creating the directory).
    pub fn write(&self, path: impl AsRef<Path>) -> OutputResult<()> {
        let text = self.to_pretty_string();
        write_atomic(path.as_ref(), |w| w.write_all(text.as_bytes()))
    }
}

impl Json {
    /// Pretty-printed text of this value (two-space indent, no trailing newline).
    pub fn to_pretty_string(&self) -> String {
        let mut s = String::new();
        write_value(&mut s, self, Some(0));
        s
    }

    /// Writes the pretty-printed value to `path` atomically, e.g. an array of benchmark records.
    pub fn write(&self, path: impl AsRef<Path>) -> OutputResult<()> {
        let mut text = self.to_pretty_string();
        text.push('\n');
        write_atomic(path.as_ref(), |w| w.write_all(text.as_bytes()))
    }
}

fn indent(out: &mut String, level: usize) {
    for _ in 0..level {
        out.push_str("  ");
    }
}

/// `pretty`: `Some(level)` for indented output at nesting `level`, `None` for compact.
fn write_value(out: &mut String, v: &Json, pretty: Option<usize>) {
    match v {
        Json::Null => out.push_str("null"),
        Json::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Json::Number(x) if !x.is_finite() => out.push_str("null"),
        Json::Number(x) => out.push_str(&fmt_f64(*x)),
        Json::Int(i) => out.push_str(&std::format!("{i}")),
        Json::String(s) => write_string(out, s),
        Json::Array(a) => {
            // Arrays of scalars stay on one line; arrays with containers get one element per line.
            let flat = a.iter().all(|e| !matches!(e, Json::Array(_) | Json::Object(_)));
            out.push('[');
            for (i, e) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                    if pretty.is_some() && flat {
                        out.push(' ');
                    }
                }
                match pretty {
                    Some(l) if !flat => {
                        out.push('\n');
                        indent(out, l + 1);
                        write_value(out, e, Some(l + 1));
                    }
                    _ => write_value(out, e, pretty),
                }
            }
            if let (Some(l), false, false) = (pretty, flat, a.is_empty()) {
                out.push('\n');
                indent(out, l);
            }
            out.push(']');
        }
        Json::Object(o) => {
            out.push('{');
            for (i, (k, e)) in o.entries.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                if let Some(l) = pretty {
                    out.push('\n');
                    indent(out, l + 1);
                }
                write_string(out, k);
                out.push(':');
                if pretty.is_some() {
                    out.push(' ');
                }
                write_value(out, e, pretty.map(|l| l + 1));
            }
            if let (Some(l), false) = (pretty, o.entries.is_empty()) {
                out.push('\n');
                indent(out, l);
            }
            out.push('}');
        }
    }
}

fn write_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&std::format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
}

impl From<f64> for Json {
    fn from(x: f64) -> Self {
        Json::Number(x)
    }
}

impl From<f32> for Json {
    fn from(x: f32) -> Self {
        Json::Number(f64::from(x))
    }
}

macro_rules! json_from_int {
    ($($t:ty),*) => {$(
        impl From<$t> for Json {
            fn from(i: $t) -> Self {
                match i64::try_from(i) {
                    Ok(i) => Json::Int(i),
                    Err(_) => Json::Number(i as f64),
                }
            }
        }
    )*};
}
json_from_int!(i32, i64, u32, u64, usize);

impl From<bool> for Json {
    fn from(b: bool) -> Self {
        Json::Bool(b)
    }
}

impl From<&str> for Json {
    fn from(s: &str) -> Self {
        Json::String(s.to_string())
    }
}

impl From<&String> for Json {
    fn from(s: &String) -> Self {
        Json::String(s.clone())
    }
}

impl From<String> for Json {
    fn from(s: String) -> Self {
        Json::String(s)
    }
}

impl From<JsonObject> for Json {
    fn from(o: JsonObject) -> Self {
        Json::Object(o)
    }
}

impl<T: Into<Json>> From<Vec<T>> for Json {
    fn from(v: Vec<T>) -> Self {
        Json::Array(v.into_iter().map(Into::into).collect())
    }
}

impl<T: Into<Json> + Clone> From<&[T]> for Json {
    fn from(v: &[T]) -> Self {
        Json::Array(v.iter().cloned().map(Into::into).collect())
    }
}

/// `None` is written as `null`.
impl<T: Into<Json>> From<Option<T>> for Json {
    fn from(v: Option<T>) -> Self {
        v.map_or(Json::Null, Into::into)
    }
}

/// The state handed from one stage to the next, as written in `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handoff {
    /// Hand-off time [ms].
    pub t_ms: f64,
    /// Bubble (gas) volume at the hand-off [m³]: V0 for SPH → BEM, V_g for BEM → SPH.
    pub volume_m3: f64,
    /// Gas pressure at the hand-off [Pa]: P0 for SPH → BEM, P_g (seed eq. 15) for BEM → SPH.
    pub pressure_pa: f64,
}

impl Handoff {
    /// A hand-off not (yet) reached: every field NaN, written as `null`.
    pub const MISSING: Handoff = Handoff {
        t_ms: f64::NAN,
        volume_m3: f64::NAN,
        pressure_pa: f64::NAN,
    };

    fn to_json(self, volume_key: &str, pressure_key: &str) -> JsonObject {
        JsonObject::new()
            .with("t_ms", self.t_ms)
            .with(volume_key, self.volume_m3)
            .with(pressure_key, self.pressure_pa)
    }
}

/// The pipeline's `summary.json` (issue 5): fill the fields (NaN for a value the run did not reach,
/// written as `null`), add anything else to [`extra`](Self::extra), and [`write`](Self::write).
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineSummary {
    /// Case name, e.g. `near_wall`.
    pub case: String,
    /// Maximum equivalent bubble radius [m].
    pub r_max_m: f64,
    /// Time of the maximum radius [ms].
    pub t_r_max_ms: f64,
    /// Jet formation time (the BEM jet detector) [ms].
    pub t_jet_ms: f64,
    /// Peak wall-centre pressure [MPa].
    pub peak_wall_pressure_mpa: f64,
    /// Peak speed of a bubble pole [m/s].
    pub peak_pole_speed_mps: f64,
    /// Jet tip speed [m/s].
    pub jet_speed_mps: f64,
    /// SPH → BEM hand-off: written as `{t_ms, v0_m3, p0_pa}`.
    pub handoff_sph_to_bem: Handoff,
    /// BEM → SPH hand-off: written as `{t_ms, vg_m3, pg_pa}`.
    pub handoff_bem_to_sph: Handoff,
    /// Wall-clock time of the run [s].
    pub wall_time_s: f64,
    /// Further keys, written after the fixed ones in their order (e.g. the experimental targets and
    /// whether each was met).
    pub extra: JsonObject,
}

impl PipelineSummary {
    /// A summary of case `case` with every number NaN (`null`) and no extra keys.
    pub fn new(case: &str) -> Self {
        PipelineSummary {
            case: case.to_string(),
            r_max_m: f64::NAN,
            t_r_max_ms: f64::NAN,
            t_jet_ms: f64::NAN,
            peak_wall_pressure_mpa: f64::NAN,
            peak_pole_speed_mps: f64::NAN,
            jet_speed_mps: f64::NAN,
            handoff_sph_to_bem: Handoff::MISSING,
            handoff_bem_to_sph: Handoff::MISSING,
            wall_time_s: f64::NAN,
            extra: JsonObject::new(),
        }
    }

    /// The summary as a JSON object, keys in the order of issue 5, then the extra keys.
    pub fn to_json(&self) -> JsonObject {
        let mut o = JsonObject::new()
            .with("case", self.case.as_str())
            .with("r_max_m", self.r_max_m)
            .with("t_r_max_ms", self.t_r_max_ms)
            .with("t_jet_ms", self.t_jet_ms)
            .with("peak_wall_pressure_mpa", self.peak_wall_pressure_mpa)
            .with("peak_pole_speed_mps", self.peak_pole_speed_mps)
            .with("jet_speed_mps", self.jet_speed_mps)
            .with("handoff_sph_to_bem", self.handoff_sph_to_bem.to_json("v0_m3", "p0_pa"))
            .with("handoff_bem_to_sph", self.handoff_bem_to_sph.to_json("vg_m3", "pg_pa"))
            .with("wall_time_s", self.wall_time_s);
        for (k, v) in &self.extra.entries {
            o.insert(k, v.clone());
        }
        o
    }

    /// Writes the summary, pretty-printed, to `path` (normally `output/<case>/summary.json`).
    pub fn write(&self, path: impl AsRef<Path>) -> OutputResult<()> {
        self.to_json().write(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pretty_layout_and_escapes() {
        let o = JsonObject::new()
            .with("a", 1)
            .with("s", "q\"\\\n\u{1}")
            .with("v", vec![1.5, f64::INFINITY])
            .with("empty", JsonObject::new())
            .with("list", vec![JsonObject::new().with("x", 1)])
            .with("a", 2);
        let s = o.to_pretty_string();
        std::println!("{s}");
        assert_eq!(
            s,
            "{\n  \"a\": 2,\n  \"s\": \"q\\\"\\\\\\n\\u0001\",\n  \"v\": [1.5, null],\n  \"empty\": {},\n  \
             \"list\": [\n    {\n      \"x\": 1\n    }\n  ]\n}\n"
        );
    }

    #[test]
    fn summary_keys_in_order() {
        let mut s = PipelineSummary::new("near_wall");
        s.r_max_m = 0.27;
        s.extra.insert("note", "coarse");
        let o = s.to_json();
        let keys: Vec<&str> = o.entries().iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                "case",
                "r_max_m",
                "t_r_max_ms",
                "t_jet_ms",
                "peak_wall_pressure_mpa",
                "peak_pole_speed_mps",
                "jet_speed_mps",
                "handoff_sph_to_bem",
                "handoff_bem_to_sph",
                "wall_time_s",
                "note"
            ]
        );
        assert!(o
            .to_compact_string()
            .contains(r#""handoff_sph_to_bem":{"t_ms":null,"v0_m3":null,"p0_pa":null}"#));
    }
}
