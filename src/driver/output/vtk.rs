//! VTK XML writers for ParaView: particles as `.vtu` UnstructuredGrid, curves and surfaces as `.vtp`
//! PolyData, and `.pvd` collections of time frames.
//!
//! The files follow the VTK XML file format (Kitware, "VTK File Formats", VTK 9 user's guide), version
//! 1.0 with `header_type="UInt64"` and `byte_order="LittleEndian"`. Arrays are written inline, either
//! as ASCII text or (the default, [`VtkEncoding::Base64`]) as `format="binary"`: one base64 block of an
//! 8-byte little-endian byte count followed by the raw little-endian values (VTK's uncompressed inline
//! binary layout; `tests/output_vtk_readback.rs` reads both encodings back with VTK 9). Floating-point data are `Float64`, integer data `Int32`, cell
//! connectivity and offsets `Int64`. Each file also carries its time as a one-value `FieldData` array
//! `TimeValue` [s], which ParaView shows as the dataset's time.
//!
//! Point arrays are named freely; a name should carry its unit where that is not obvious (the
//! examples use `pressure` [Pa], `density` [kg/m³], `energy` [J/kg], `velocity` [m/s], `material`).
//! The first scalar and the first vector array are marked active (`Scalars=`, `Vectors=`), so ParaView
//! colours by them on opening.
//!
//! Coordinates: see the [module conventions](super#conventions) — 2-D and axisymmetric (r, z) data go
//! through [`to_xyz`] to (x, y, 0), and the axis of symmetry is the y axis.

use super::{create_dir_all, push_f64, write_atomic, xml_escape, OutputError, OutputResult};
use std::borrow::Cow;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::prelude::rust_2021::*;
use std::{format, vec};

/// How array data are stored in a VTK XML file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VtkEncoding {
    /// Human-readable text, shortest round-trip decimals (larger and slower; for debugging). Non-finite
    /// values are written as `nan`, `inf`, `-inf`.
    Ascii,
    /// Inline `format="binary"`: base64 of the raw little-endian values (exact, about 1.4× the raw size).
    #[default]
    Base64,
}

/// Maps D-dimensional points or vectors (D = 1, 2, 3) to VTK's 3-D ones by padding with zeros:
/// x → (x, 0, 0), (a, b) → (a, b, 0), (x, y, z) unchanged.
///
/// For axisymmetric data in the meridian plane this is the convention of the whole output layer:
/// (r, z) → (x, y, 0) and (u_r, u_z) → (u_x, u_y, 0), i.e. the axis of symmetry is VTK's y axis.
pub fn to_xyz<const D: usize>(v: &[[f64; D]]) -> Vec<[f64; 3]> {
    const { assert!(D >= 1 && D <= 3, "to_xyz needs 1, 2 or 3 components") };
    v.iter()
        .map(|p| {
            let mut q = [0.0; 3];
            q[..D].copy_from_slice(p);
            q
        })
        .collect()
}

/// Values of one point array.
#[derive(Debug, Clone)]
enum Values<'a> {
    F64(Cow<'a, [f64]>),
    Vec3(Cow<'a, [[f64; 3]]>),
    I32(Cow<'a, [i32]>),
}

impl Values<'_> {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::Vec3(v) => v.len(),
            Values::I32(v) => v.len(),
        }
    }
}

/// A named point array.
#[derive(Debug, Clone)]
struct NamedArray<'a> {
    name: String,
    values: Values<'a>,
}

/// The point arrays shared by [`VtuWriter`] and [`VtpWriter`].
#[derive(Debug, Clone, Default)]
struct PointData<'a> {
    arrays: Vec<NamedArray<'a>>,
}

impl<'a> PointData<'a> {
    fn push(&mut self, name: &str, values: Values<'a>) {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values,
        });
    }

    fn check(&self, n_points: usize) -> OutputResult<()> {
        for (i, a) in self.arrays.iter().enumerate() {
            if a.name.trim().is_empty() {
                return Err(OutputError::invalid(format!("point array #{i}"), "empty name"));
            }
            if self.arrays[..i].iter().any(|b| b.name == a.name) {
                return Err(OutputError::invalid(
                    format!("point array {:?}", a.name),
                    "name used twice",
                ));
            }
            if a.values.len() != n_points {
                return Err(OutputError::length(
                    format!("point array {:?}", a.name),
                    n_points,
                    a.values.len(),
                ));
            }
        }
        Ok(())
    }

    fn write(&self, w: &mut dyn Write, enc: VtkEncoding) -> io::Result<()> {
        let scalar = self.arrays.iter().find(|a| !matches!(a.values, Values::Vec3(_)));
        let vector = self.arrays.iter().find(|a| matches!(a.values, Values::Vec3(_)));
        write!(w, "      <PointData")?;
        if let Some(s) = scalar {
            write!(w, " Scalars=\"{}\"", xml_escape(&s.name))?;
        }
        if let Some(v) = vector {
            write!(w, " Vectors=\"{}\"", xml_escape(&v.name))?;
        }
        writeln!(w, ">")?;
        for a in &self.arrays {
            match &a.values {
                Values::F64(v) => write_f64_array(w, &a.name, 1, v, enc)?,
                Values::Vec3(v) => write_f64_array(w, &a.name, 3, v.as_flattened(), enc)?,
                Values::I32(v) => write_int_array(w, "Int32", &a.name, v, enc)?,
            }
        }
        writeln!(w, "      </PointData>")
    }
}

/// Implements the point-array builder methods for a writer with a `data: PointData` field.
macro_rules! point_array_builders {
    ($ty:ident) => {
        impl<'a> $ty<'a> {
            /// Adds a scalar point array (`Float64`, one component), e.g. `pressure` [Pa]. Borrows a
            /// slice or takes a `Vec`; its length must equal the number of points (checked on write).
            pub fn scalar(mut self, name: &str, values: impl Into<Cow<'a, [f64]>>) -> Self {
                self.data.push(name, Values::F64(values.into()));
                self
            }

            /// Adds a 3-component vector point array (`Float64`), e.g. `velocity` [m/s]. Pad 2-D or
            /// axisymmetric vectors with [`to_xyz`] first.
            pub fn vector(mut self, name: &str, values: impl Into<Cow<'a, [[f64; 3]]>>) -> Self {
                self.data.push(name, Values::Vec3(values.into()));
                self
            }

            /// Adds an integer point array (`Int32`), e.g. a material id.
            pub fn int(mut self, name: &str, values: impl Into<Cow<'a, [i32]>>) -> Self {
                self.data.push(name, Values::I32(values.into()));
                self
            }

            /// Sets the dataset time [s], written as the `TimeValue` field (default: none).
            /// [`FrameSeries`] sets it to the frame's time.
            pub fn time(mut self, t: f64) -> Self {
                self.time = Some(t);
                self
            }

            /// Chooses the array encoding (default [`VtkEncoding::Base64`]).
            pub fn encoding(mut self, encoding: VtkEncoding) -> Self {
                self.encoding = encoding;
                self
            }

            /// The number of points.
            pub fn n_points(&self) -> usize {
                self.points.len()
            }
        }
    };
}

/// Particles as a VTK XML UnstructuredGrid (`.vtu`): one `VTK_VERTEX` cell per point, with any number
/// of named scalar, vector and integer point arrays.
///
/// ```no_run
/// # use undex::driver::output::vtk::{to_xyz, VtuWriter};
/// # fn main() -> Result<(), undex::driver::output::OutputError> {
/// let rz = vec![[0.01, 0.0], [0.02, 0.005]]; // axisymmetric positions (r, z) [m]
/// let u_rz = vec![[1.0, 0.0], [0.5, 0.5]]; //    velocities (u_r, u_z) [m/s]
/// let p = vec![1.0e5, 2.0e5]; //                  pressure [Pa]
/// let mat = vec![0, 1]; //                        material id
/// VtuWriter::new(to_xyz(&rz))
///     .scalar("pressure", &p)
///     .vector("velocity", to_xyz(&u_rz))
///     .int("material", &mat)
///     .time(2.67e-4)
///     .write("output/demo/particles.vtu")?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct VtuWriter<'a> {
    points: Cow<'a, [[f64; 3]]>,
    data: PointData<'a>,
    time: Option<f64>,
    encoding: VtkEncoding,
}

point_array_builders!(VtuWriter);

impl<'a> VtuWriter<'a> {
    /// A writer for these point positions [m] (3-D; see [`to_xyz`] for 1-D, 2-D and axisymmetric).
    pub fn new(points: impl Into<Cow<'a, [[f64; 3]]>>) -> Self {
        VtuWriter {
            points: points.into(),
            data: PointData::default(),
            time: None,
            encoding: VtkEncoding::default(),
        }
    }

    /// Checks the arrays and writes the file (atomically: temporary file, then rename). Errors if an
    /// array's length differs from the number of points, a name is empty or repeated, a coordinate or
    /// the time is not finite, or the file cannot be written.
    pub fn write(&self, path: impl AsRef<Path>) -> OutputResult<()> {
        let path = path.as_ref();
        check_points(&self.points)?;
        self.data.check(self.points.len())?;
        check_time(self.time)?;
        let n = self.points.len();
        let enc = self.encoding;
        write_atomic(path, |w| {
            file_header(w, "UnstructuredGrid")?;
            writeln!(w, "  <UnstructuredGrid>")?;
            field_time(w, self.time)?;
            writeln!(w, "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">")?;
            self.data.write(w, enc)?;
            write_points(w, &self.points, enc)?;
            writeln!(w, "      <Cells>")?;
            let conn: Vec<i64> = (0..n as i64).collect();
            let offs: Vec<i64> = (1..=n as i64).collect();
            write_int_array(w, "Int64", "connectivity", &conn, enc)?;
            write_int_array(w, "Int64", "offsets", &offs, enc)?;
            write_int_array(w, "UInt8", "types", &vec![VTK_VERTEX; n], enc)?;
            writeln!(w, "      </Cells>")?;
            writeln!(w, "    </Piece>")?;
            writeln!(w, "  </UnstructuredGrid>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// VTK cell type of a single point.
const VTK_VERTEX: u8 = 1;

/// Curves and surfaces as VTK XML PolyData (`.vtp`): points, polylines (`Lines`) and polygons
/// (`Polys`, any mix of triangles and quads), with named point arrays.
///
/// The BEM bubble meridian is one open polyline from pole to pole ([`VtpWriter::polyline`]); its
/// surface of revolution comes from [`SurfaceOfRevolution::writer`].
///
/// ```no_run
/// # use undex::driver::output::vtk::{to_xyz, VtpWriter};
/// # fn main() -> Result<(), undex::driver::output::OutputError> {
/// let rz = vec![[0.0, 0.1], [0.07, 0.07], [0.1, 0.0], [0.07, -0.07], [0.0, -0.1]]; // (r, z) [m]
/// let phi = vec![-1.0; 5]; // velocity potential [m²/s]
/// VtpWriter::polyline(to_xyz(&rz)).scalar("phi", &phi).write("output/demo/meridian.vtp")?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct VtpWriter<'a> {
    points: Cow<'a, [[f64; 3]]>,
    lines: Cells,
    polys: Cells,
    data: PointData<'a>,
    time: Option<f64>,
    encoding: VtkEncoding,
}

/// Cells as VTK stores them: concatenated point indices and the end offset of each cell.
#[derive(Debug, Clone, Default)]
struct Cells {
    connectivity: Vec<i64>,
    offsets: Vec<i64>,
}

impl Cells {
    fn push(&mut self, indices: impl IntoIterator<Item = usize>) {
        self.connectivity.extend(indices.into_iter().map(|i| i as i64));
        self.offsets.push(self.connectivity.len() as i64);
    }

    fn check(&self, kind: &str, min_len: i64, n_points: usize) -> OutputResult<()> {
        let mut start = 0;
        for (c, &end) in self.offsets.iter().enumerate() {
            if end - start < min_len {
                return Err(OutputError::invalid(
                    format!("{kind} #{c}"),
                    format!("has {} points, needs at least {min_len}", end - start),
                ));
            }
            for &i in &self.connectivity[start as usize..end as usize] {
                if i as usize >= n_points {
                    return Err(OutputError::invalid(
                        format!("{kind} #{c}"),
                        format!("point index {i} out of range (there are {n_points} points)"),
                    ));
                }
            }
            start = end;
        }
        Ok(())
    }

    fn write(&self, w: &mut dyn Write, tag: &str, enc: VtkEncoding) -> io::Result<()> {
        writeln!(w, "      <{tag}>")?;
        write_int_array(w, "Int64", "connectivity", &self.connectivity, enc)?;
        write_int_array(w, "Int64", "offsets", &self.offsets, enc)?;
        writeln!(w, "      </{tag}>")
    }
}

point_array_builders!(VtpWriter);

impl<'a> VtpWriter<'a> {
    /// A writer for these points [m] with no cells yet (add them with [`line`](Self::line) and
    /// [`polygon`](Self::polygon)).
    pub fn new(points: impl Into<Cow<'a, [[f64; 3]]>>) -> Self {
        VtpWriter {
            points: points.into(),
            lines: Cells::default(),
            polys: Cells::default(),
            data: PointData::default(),
            time: None,
            encoding: VtkEncoding::default(),
        }
    }

    /// A writer with one open polyline through all points in order (at least 2 points on write).
    pub fn polyline(points: impl Into<Cow<'a, [[f64; 3]]>>) -> Self {
        let w = Self::new(points);
        let n = w.points.len();
        w.line(0..n)
    }

    /// Adds a polyline through the given point indices (at least 2). For a closed curve repeat the
    /// first index at the end.
    pub fn line(mut self, indices: impl IntoIterator<Item = usize>) -> Self {
        self.lines.push(indices);
        self
    }

    /// Adds a polygon (triangle, quad, ...) through the given point indices (at least 3), ordered
    /// counter-clockwise seen from the side its normal should point to.
    pub fn polygon(mut self, indices: impl IntoIterator<Item = usize>) -> Self {
        self.polys.push(indices);
        self
    }

    /// Checks the cells and arrays and writes the file atomically. Errors as
    /// [`VtuWriter::write`], and for a cell index out of range or a cell with too few points.
    pub fn write(&self, path: impl AsRef<Path>) -> OutputResult<()> {
        let path = path.as_ref();
        let n = self.points.len();
        check_points(&self.points)?;
        self.lines.check("polyline", 2, n)?;
        self.polys.check("polygon", 3, n)?;
        self.data.check(n)?;
        check_time(self.time)?;
        let enc = self.encoding;
        write_atomic(path, |w| {
            file_header(w, "PolyData")?;
            writeln!(w, "  <PolyData>")?;
            field_time(w, self.time)?;
            writeln!(
                w,
                "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" \
                 NumberOfPolys=\"{}\">",
                self.lines.offsets.len(),
                self.polys.offsets.len()
            )?;
            self.data.write(w, enc)?;
            write_points(w, &self.points, enc)?;
            if !self.lines.offsets.is_empty() {
                self.lines.write(w, "Lines", enc)?;
            }
            if !self.polys.offsets.is_empty() {
                self.polys.write(w, "Polys", enc)?;
            }
            writeln!(w, "    </Piece>")?;
            writeln!(w, "  </PolyData>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// The surface swept by an axisymmetric meridian curve turned about the axis, as a polygon mesh for
/// ParaView, with helpers that carry meridian point arrays onto it.
///
/// The meridian nodes (r_i, z_i), r ≥ 0, are turned into rings of `n_theta` points (r_i cos θ_k, z_i,
/// r_i sin θ_k), θ_k = 2πk/n_theta, about VTK's y axis (the [module convention](super#conventions));
/// ring k = 0 lies on the meridian as [`to_xyz`] writes it. A node on the axis (r ≤ 1e-12 × the curve's
/// extent) gives a single point, and the panels next to it are triangles; the others are quads. Ring
/// point j of node i is followed by node i+1, so point arrays are laid out node by node.
///
/// The panels are oriented so that their normals point out of the volume the meridian encloses with
/// the axis, whichever way the meridian runs (pole to pole from the top or from the bottom): the order
/// is chosen from the sign of the swept volume Σ (r_i² + r_i r_{i+1} + r_{i+1}²)(z_{i+1} − z_i).
#[derive(Debug, Clone)]
pub struct SurfaceOfRevolution {
    points: Vec<[f64; 3]>,
    /// Index of node i's first point and its number of points (1 on the axis, n_theta otherwise).
    rings: Vec<(usize, usize)>,
    /// (cos θ_k, sin θ_k).
    angles: Vec<(f64, f64)>,
    /// Whether the panels' point order is reversed (meridian running upward, z increasing).
    flip: bool,
}

impl SurfaceOfRevolution {
    /// Builds the surface of the meridian `rz` [m] (at least 2 nodes, r ≥ 0, finite) with `n_theta` ≥ 3
    /// segments around the axis.
    pub fn new(rz: &[[f64; 2]], n_theta: usize) -> OutputResult<Self> {
        if rz.len() < 2 {
            return Err(OutputError::invalid(
                "meridian",
                format!("has {} nodes, needs at least 2", rz.len()),
            ));
        }
        if n_theta < 3 {
            return Err(OutputError::invalid(
                "n_theta",
                format!("is {n_theta}, needs at least 3"),
            ));
        }
        let mut extent: f64 = 0.0;
        for (i, p) in rz.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) || p[0] < 0.0 {
                return Err(OutputError::invalid(
                    format!("meridian node {i}"),
                    format!("(r, z) = ({}, {}) must be finite with r ≥ 0", p[0], p[1]),
                ));
            }
            extent = extent.max(p[0].abs()).max(p[1].abs());
        }
        let on_axis = 1e-12 * extent.max(f64::MIN_POSITIVE);
        let angles: Vec<(f64, f64)> = (0..n_theta)
            .map(|k| {
                let th = 2.0 * core::f64::consts::PI * k as f64 / n_theta as f64;
                (th.cos(), th.sin())
            })
            .collect();
        let mut points = Vec::new();
        let mut rings = Vec::with_capacity(rz.len());
        for p in rz {
            let start = points.len();
            if p[0] <= on_axis {
                points.push([0.0, p[1], 0.0]);
            } else {
                points.extend(angles.iter().map(|&(c, s)| [p[0] * c, p[1], p[0] * s]));
            }
            rings.push((start, points.len() - start));
        }
        // π/3 × this is the volume swept by the meridian's segments, with the sign of z_{i+1} − z_i.
        let swept: f64 = rz
            .windows(2)
            .map(|w| (w[0][0] * w[0][0] + w[0][0] * w[1][0] + w[1][0] * w[1][0]) * (w[1][1] - w[0][1]))
            .sum();
        Ok(SurfaceOfRevolution {
            points,
            rings,
            angles,
            flip: swept > 0.0,
        })
    }

    /// The surface's points [m], node by node.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// Number of meridian nodes.
    pub fn n_nodes(&self) -> usize {
        self.rings.len()
    }

    fn check_len(&self, what: &str, len: usize) -> OutputResult<()> {
        if len != self.rings.len() {
            return Err(OutputError::length(
                format!("meridian array {what:?}"),
                self.rings.len(),
                len,
            ));
        }
        Ok(())
    }

    /// Carries a scalar given per meridian node onto the surface's points (constant around each ring).
    pub fn scalar(&self, values: &[f64]) -> OutputResult<Vec<f64>> {
        self.check_len("scalar", values.len())?;
        Ok(self
            .rings
            .iter()
            .zip(values)
            .flat_map(|(&(_, m), &v)| core::iter::repeat_n(v, m))
            .collect())
    }

    /// Carries an integer given per meridian node onto the surface's points.
    pub fn int(&self, values: &[i32]) -> OutputResult<Vec<i32>> {
        self.check_len("int", values.len())?;
        Ok(self
            .rings
            .iter()
            .zip(values)
            .flat_map(|(&(_, m), &v)| core::iter::repeat_n(v, m))
            .collect())
    }

    /// Carries a meridian-plane vector (v_r, v_z) per node onto the surface, turned with its ring:
    /// (v_r cos θ, v_z, v_r sin θ). On the axis the vector is written as (v_r, v_z, 0).
    pub fn vector(&self, values: &[[f64; 2]]) -> OutputResult<Vec<[f64; 3]>> {
        self.check_len("vector", values.len())?;
        let mut out = Vec::with_capacity(self.points.len());
        for (&(_, m), v) in self.rings.iter().zip(values) {
            if m == 1 {
                out.push([v[0], v[1], 0.0]);
            } else {
                out.extend(self.angles.iter().map(|&(c, s)| [v[0] * c, v[1], v[0] * s]));
            }
        }
        Ok(out)
    }

    /// A [`VtpWriter`] with the surface's points and panels (quads, triangles next to the axis); add
    /// point arrays made with [`scalar`](Self::scalar), [`vector`](Self::vector), [`int`](Self::int).
    pub fn writer(&self) -> VtpWriter<'_> {
        let n = self.angles.len();
        let mut w = VtpWriter::new(&self.points[..]);
        for pair in self.rings.windows(2) {
            let ((a, ma), (b, mb)) = (pair[0], pair[1]);
            for k in 0..n {
                let k1 = (k + 1) % n;
                // Counter-clockwise seen from outside for a meridian running downward (z decreasing).
                let (tri_top, tri_bottom, quad) =
                    ([a, b + k1, b + k], [a + k, a + k1, b], [a + k, a + k1, b + k1, b + k]);
                w = match (ma, mb, self.flip) {
                    (1, 1, _) => w,
                    (1, _, false) => w.polygon(tri_top),
                    (1, _, true) => w.polygon(tri_top.into_iter().rev()),
                    (_, 1, false) => w.polygon(tri_bottom),
                    (_, 1, true) => w.polygon(tri_bottom.into_iter().rev()),
                    (_, _, false) => w.polygon(quad),
                    (_, _, true) => w.polygon(quad.into_iter().rev()),
                };
            }
        }
        w
    }
}

/// A ParaView collection (`.pvd`) of time frames, rewritten (atomically) on every [`add`](Self::add),
/// so that a crashed run still leaves a valid collection of the frames written so far.
#[derive(Debug, Clone)]
pub struct PvdCollection {
    dir: PathBuf,
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdCollection {
    /// Creates `<dir>/<name>.pvd` (and `dir`) as an empty collection, replacing an old one.
    pub fn new(dir: impl AsRef<Path>, name: &str) -> OutputResult<Self> {
        if name.is_empty() || name.contains(['/', '\\']) {
            return Err(OutputError::invalid(
                format!("collection name {name:?}"),
                "must be a plain file name",
            ));
        }
        let dir = dir.as_ref().to_path_buf();
        create_dir_all(&dir)?;
        let path = dir.join(format!("{name}.pvd"));
        let c = PvdCollection {
            dir,
            path,
            entries: Vec::new(),
        };
        c.rewrite()?;
        Ok(c)
    }

    /// Adds a frame at time `t` [s]. `file` is the frame's path relative to the collection's directory
    /// (a path inside that directory is made relative); it should exist already, since the collection
    /// is rewritten at once.
    pub fn add(&mut self, t: f64, file: impl AsRef<Path>) -> OutputResult<()> {
        if !t.is_finite() {
            return Err(OutputError::invalid("frame time", format!("{t} is not finite")));
        }
        let file = file.as_ref();
        let rel = if file.is_absolute() || file.starts_with(&self.dir) {
            file.strip_prefix(&self.dir).map_err(|_| {
                OutputError::invalid(
                    format!("frame file {}", file.display()),
                    format!("is not inside the collection's directory {}", self.dir.display()),
                )
            })?
        } else {
            file
        };
        let parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        self.entries.push((t, parts.join("/")));
        self.rewrite()
    }

    /// The collection file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The number of frames listed.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no frame is listed yet.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn rewrite(&self) -> OutputResult<()> {
        write_atomic(&self.path, |w| {
            writeln!(w, "<?xml version=\"1.0\"?>")?;
            writeln!(
                w,
                "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
            )?;
            writeln!(w, "  <Collection>")?;
            let mut s = String::new();
            for (t, f) in &self.entries {
                s.clear();
                push_f64(&mut s, *t);
                writeln!(
                    w,
                    "    <DataSet timestep=\"{s}\" group=\"\" part=\"0\" file=\"{}\"/>",
                    xml_escape(f)
                )?;
            }
            writeln!(w, "  </Collection>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// The frames of one stage: files `<case_dir>/<stage>/<prefix>_NNNNN.vtu|vtp` (NNNNN = 00000, 00001,
/// ...) listed with their times in the collection `<case_dir>/<stage>.pvd` (prefix `frame`) or
/// `<case_dir>/<stage>_<prefix>.pvd` (other prefixes).
#[derive(Debug, Clone)]
pub struct FrameSeries {
    stage: String,
    prefix: String,
    case_dir: PathBuf,
    pvd: PvdCollection,
    extension: Option<&'static str>,
}

impl FrameSeries {
    /// A series with prefix `frame`: `<case_dir>/<stage>/frame_NNNNN.*`, collection `<stage>.pvd`.
    /// Creates the directories and an empty collection (replacing an old one).
    pub fn new(case_dir: impl AsRef<Path>, stage: &str) -> OutputResult<Self> {
        Self::with_prefix(case_dir, stage, "frame")
    }

    /// A series with its own prefix (several series in one stage): `<case_dir>/<stage>/<prefix>_NNNNN.*`,
    /// collection `<stage>_<prefix>.pvd`.
    pub fn with_prefix(case_dir: impl AsRef<Path>, stage: &str, prefix: &str) -> OutputResult<Self> {
        for (what, s) in [("stage", stage), ("prefix", prefix)] {
            if s.is_empty() || s.contains(['/', '\\']) || s == "." || s == ".." {
                return Err(OutputError::invalid(
                    format!("{what} name {s:?}"),
                    "must be a plain file name",
                ));
            }
        }
        let case_dir = case_dir.as_ref().to_path_buf();
        create_dir_all(&case_dir.join(stage))?;
        let name = if prefix == "frame" {
            stage.to_string()
        } else {
            format!("{stage}_{prefix}")
        };
        let pvd = PvdCollection::new(&case_dir, &name)?;
        Ok(FrameSeries {
            stage: stage.to_string(),
            prefix: prefix.to_string(),
            case_dir,
            pvd,
            extension: None,
        })
    }

    /// Writes particles as the next frame at time `t` [s] (setting the writer's time) and lists it.
    /// Returns the frame's path.
    pub fn write_vtu(&mut self, t: f64, writer: VtuWriter<'_>) -> OutputResult<PathBuf> {
        let path = self.next_path("vtu")?;
        writer.time(t).write(&path)?;
        self.list(t, &path)
    }

    /// Writes a surface as the next frame at time `t` [s] and lists it. Returns the frame's path.
    pub fn write_vtp(&mut self, t: f64, writer: VtpWriter<'_>) -> OutputResult<PathBuf> {
        let path = self.next_path("vtp")?;
        writer.time(t).write(&path)?;
        self.list(t, &path)
    }

    /// The number of frames written.
    pub fn len(&self) -> usize {
        self.pvd.len()
    }

    /// Whether no frame has been written.
    pub fn is_empty(&self) -> bool {
        self.pvd.is_empty()
    }

    /// The collection file's path.
    pub fn pvd_path(&self) -> &Path {
        self.pvd.path()
    }

    /// The directory holding the frames, `<case_dir>/<stage>`.
    pub fn dir(&self) -> PathBuf {
        self.case_dir.join(&self.stage)
    }

    fn next_path(&mut self, ext: &'static str) -> OutputResult<PathBuf> {
        match self.extension {
            Some(e) if e != ext => {
                return Err(OutputError::invalid(
                    format!("frame {} of series {}", self.pvd.len(), self.pvd.path().display()),
                    format!("is .{ext} but the series holds .{e} files (use another prefix)"),
                ))
            }
            _ => self.extension = Some(ext),
        }
        Ok(self.dir().join(format!("{}_{:05}.{ext}", self.prefix, self.pvd.len())))
    }

    fn list(&mut self, t: f64, path: &Path) -> OutputResult<PathBuf> {
        let rel = Path::new(&self.stage).join(path.file_name().unwrap_or_default());
        self.pvd.add(t, rel)?;
        Ok(path.to_path_buf())
    }
}

fn check_points(points: &[[f64; 3]]) -> OutputResult<()> {
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(i) => Err(OutputError::invalid(
            format!("point {i}"),
            format!("coordinates {:?} are not finite", points[i]),
        )),
        None => Ok(()),
    }
}

fn check_time(t: Option<f64>) -> OutputResult<()> {
    match t {
        Some(t) if !t.is_finite() => Err(OutputError::invalid("dataset time", format!("{t} is not finite"))),
        _ => Ok(()),
    }
}

fn file_header(w: &mut dyn Write, kind: &str) -> io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )
}

fn field_time(w: &mut dyn Write, t: Option<f64>) -> io::Result<()> {
    if let Some(t) = t {
        let mut s = String::new();
        push_f64(&mut s, t);
        writeln!(w, "    <FieldData>")?;
        writeln!(
            w,
            "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{s}</DataArray>"
        )?;
        writeln!(w, "    </FieldData>")?;
    }
    Ok(())
}

fn write_points(w: &mut dyn Write, points: &[[f64; 3]], enc: VtkEncoding) -> io::Result<()> {
    writeln!(w, "      <Points>")?;
    write_f64_array(w, "Points", 3, points.as_flattened(), enc)?;
    writeln!(w, "      </Points>")
}

fn array_open(w: &mut dyn Write, ty: &str, name: &str, ncomp: usize, enc: VtkEncoding) -> io::Result<()> {
    let format = match enc {
        VtkEncoding::Ascii => "ascii",
        VtkEncoding::Base64 => "binary",
    };
    write!(
        w,
        "        <DataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{ncomp}\" format=\"{format}\">",
        xml_escape(name)
    )
}

fn write_f64_array(w: &mut dyn Write, name: &str, ncomp: usize, v: &[f64], enc: VtkEncoding) -> io::Result<()> {
    array_open(w, "Float64", name, ncomp, enc)?;
    match enc {
        VtkEncoding::Ascii => {
            let mut s = String::new();
            for (i, &x) in v.iter().enumerate() {
                if i % (6 * ncomp) == 0 {
                    s.push_str("\n          ");
                } else {
                    s.push(' ');
                }
                push_f64(&mut s, x);
            }
            w.write_all(s.as_bytes())?;
            write!(w, "\n        ")?;
        }
        VtkEncoding::Base64 => {
            let mut bytes = Vec::with_capacity(8 + 8 * v.len());
            bytes.extend_from_slice(&((8 * v.len()) as u64).to_le_bytes());
            for x in v {
                bytes.extend_from_slice(&x.to_le_bytes());
            }
            w.write_all(base64(&bytes).as_bytes())?;
        }
    }
    writeln!(w, "</DataArray>")
}

/// Integers that VTK arrays of type Int32, Int64 or UInt8 hold.
trait VtkInt: Copy + core::fmt::Display {
    const SIZE: usize;
    fn le(self, out: &mut Vec<u8>);
}

impl VtkInt for i32 {
    const SIZE: usize = 4;
    fn le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl VtkInt for i64 {
    const SIZE: usize = 8;
    fn le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl VtkInt for u8 {
    const SIZE: usize = 1;
    fn le(self, out: &mut Vec<u8>) {
        out.push(self);
    }
}

fn write_int_array<T: VtkInt>(w: &mut dyn Write, ty: &str, name: &str, v: &[T], enc: VtkEncoding) -> io::Result<()> {
    array_open(w, ty, name, 1, enc)?;
    match enc {
        VtkEncoding::Ascii => {
            use core::fmt::Write as _;
            let mut s = String::new();
            for (i, x) in v.iter().enumerate() {
                s.push_str(if i % 12 == 0 { "\n          " } else { " " });
                let _ = write!(s, "{x}");
            }
            w.write_all(s.as_bytes())?;
            write!(w, "\n        ")?;
        }
        VtkEncoding::Base64 => {
            let mut bytes = Vec::with_capacity(8 + T::SIZE * v.len());
            bytes.extend_from_slice(&((T::SIZE * v.len()) as u64).to_le_bytes());
            for &x in v {
                x.le(&mut bytes);
            }
            w.write_all(base64(&bytes).as_bytes())?;
        }
    }
    writeln!(w, "</DataArray>")
}

/// Standard base64 (RFC 4648 §4, with `=` padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let sextets = [(n >> 18) & 63, (n >> 12) & 63, (n >> 6) & 63, n & 63];
        for (k, &s) in sextets.iter().enumerate() {
            out.push(if k <= chunk.len() {
                ALPHABET[s as usize] as char
            } else {
                '='
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10 test vectors.
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected, "base64({input:?})");
        }
    }

    #[test]
    fn to_xyz_pads_with_zeros() {
        assert_eq!(to_xyz(&[[1.0, 2.0]]), vec![[1.0, 2.0, 0.0]]);
        assert_eq!(to_xyz(&[[5.0]]), vec![[5.0, 0.0, 0.0]]);
        assert_eq!(to_xyz(&[[1.0, 2.0, 3.0]]), vec![[1.0, 2.0, 3.0]]);
    }

    #[test]
    fn revolution_mesh_counts() {
        // Pole, two rings, pole: 1 + 8 + 8 + 1 points; 8 triangles + 8 quads + 8 triangles.
        let rz = [[0.0, 1.0], [0.7, 0.5], [0.7, -0.5], [0.0, -1.0]];
        let s = SurfaceOfRevolution::new(&rz, 8).unwrap();
        assert_eq!(s.points().len(), 18);
        let w = s.writer();
        assert_eq!(w.polys.offsets.len(), 24);
        assert_eq!(w.polys.connectivity.len(), 8 * 3 + 8 * 4 + 8 * 3);
        // Every surface point is at its node's distance from the y axis.
        for (i, p) in s.points().iter().enumerate() {
            let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
            assert!(r == 0.0 || (r - 0.7).abs() < 1e-12, "point {i}: r = {r}");
        }
        let v = s.vector(&[[0.0, 1.0], [1.0, 0.0], [1.0, 0.0], [0.0, -1.0]]).unwrap();
        assert_eq!(v.len(), 18);
        assert!((v[1 + 2][0] - (2.0 * core::f64::consts::PI * 2.0 / 8.0).cos()).abs() < 1e-15);
        assert!(s.scalar(&[1.0; 3]).is_err());
        assert!(SurfaceOfRevolution::new(&rz, 2).is_err());
        assert!(SurfaceOfRevolution::new(&[[-1.0, 0.0], [1.0, 0.0]], 8).is_err());
    }

    #[test]
    fn writer_rejects_bad_input() {
        let dir = std::env::temp_dir().join("undex_vtk_unit");
        let pts = [[0.0; 3], [1.0, 0.0, 0.0]];
        let e = VtuWriter::new(&pts[..])
            .scalar("p", &[1.0][..])
            .write(dir.join("a.vtu"))
            .unwrap_err();
        std::println!("{e}");
        assert!(matches!(
            e,
            OutputError::Length {
                expected: 2,
                got: 1,
                ..
            }
        ));
        let e = VtuWriter::new(&pts[..])
            .scalar("p", &[1.0, 2.0][..])
            .int("p", &[1, 2][..]);
        assert!(e.write(dir.join("a.vtu")).is_err());
        let bad = [[0.0, f64::NAN, 0.0]];
        assert!(VtuWriter::new(&bad[..]).write(dir.join("a.vtu")).is_err());
        assert!(VtpWriter::new(&pts[..]).line([0, 2]).write(dir.join("a.vtp")).is_err());
        assert!(VtpWriter::new(&pts[..])
            .polygon([0, 1])
            .write(dir.join("a.vtp"))
            .is_err());
        let e = VtuWriter::new(&pts[..])
            .write("/proc/undex_cannot_write_here/a.vtu")
            .unwrap_err();
        std::println!("{e}");
        assert!(matches!(e, OutputError::Io { .. }));
    }
}
