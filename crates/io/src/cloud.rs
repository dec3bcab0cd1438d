//! The in-memory point cloud, its per-point attributes and its summary.

use crate::Format;
use std::fmt;

/// A scalar type of a per-point attribute (stored little-endian).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    /// Size in bytes.
    pub(crate) fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }

    /// The PLY type name.
    pub(crate) fn ply_name(self) -> &'static str {
        match self {
            Ty::I8 => "char",
            Ty::U8 => "uchar",
            Ty::I16 => "short",
            Ty::U16 => "ushort",
            Ty::I32 => "int",
            Ty::U32 => "uint",
            Ty::F32 => "float",
            Ty::F64 => "double",
        }
    }

    /// Whether the type is an integer.
    pub(crate) fn is_int(self) -> bool {
        !matches!(self, Ty::F32 | Ty::F64)
    }

    /// `v` as stored in this type, back as f64 (f32 rounding; integers unchanged).
    #[inline]
    pub(crate) fn round(self, v: f64) -> f64 {
        match self {
            Ty::F32 => v as f32 as f64,
            _ => v,
        }
    }

    /// Decodes a little-endian value; `b` must hold at least `size()` bytes.
    #[inline]
    pub(crate) fn get_le(self, b: &[u8]) -> f64 {
        macro_rules! g {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                if let Some(s) = b.get(..$n) {
                    a.copy_from_slice(s);
                }
                <$t>::from_le_bytes(a) as f64
            }};
        }
        match self {
            Ty::I8 => g!(i8, 1),
            Ty::U8 => g!(u8, 1),
            Ty::I16 => g!(i16, 2),
            Ty::U16 => g!(u16, 2),
            Ty::I32 => g!(i32, 4),
            Ty::U32 => g!(u32, 4),
            Ty::F32 => g!(f32, 4),
            Ty::F64 => g!(f64, 8),
        }
    }

    /// Encodes `v` little-endian (saturating for integers) and appends it.
    #[inline]
    pub(crate) fn put_le(self, v: f64, out: &mut Vec<u8>) {
        match self {
            Ty::I8 => out.extend_from_slice(&(v as i8).to_le_bytes()),
            Ty::U8 => out.extend_from_slice(&(v as u8).to_le_bytes()),
            Ty::I16 => out.extend_from_slice(&(v as i16).to_le_bytes()),
            Ty::U16 => out.extend_from_slice(&(v as u16).to_le_bytes()),
            Ty::I32 => out.extend_from_slice(&(v as i32).to_le_bytes()),
            Ty::U32 => out.extend_from_slice(&(v as u32).to_le_bytes()),
            Ty::F32 => out.extend_from_slice(&(v as f32).to_le_bytes()),
            Ty::F64 => out.extend_from_slice(&v.to_le_bytes()),
        }
    }

    /// Encodes `v` little-endian (saturating for integers) into `out` (`size()` bytes).
    #[inline]
    pub(crate) fn write_le(self, v: f64, out: &mut [u8]) {
        macro_rules! w {
            ($e:expr) => {{
                let b = $e.to_le_bytes();
                if out.len() == b.len() {
                    out.copy_from_slice(&b);
                }
            }};
        }
        match self {
            Ty::I8 => w!(v as i8),
            Ty::U8 => w!(v as u8),
            Ty::I16 => w!(v as i16),
            Ty::U16 => w!(v as u16),
            Ty::I32 => w!(v as i32),
            Ty::U32 => w!(v as u32),
            Ty::F32 => w!(v as f32),
            Ty::F64 => w!(v),
        }
    }

    /// Writes `v` as text in the shortest form that reads back to the same value of this type.
    pub(crate) fn put_text(self, v: f64, out: &mut Vec<u8>) {
        use std::io::Write;
        let _ = match self {
            Ty::F32 => write!(out, "{}", v as f32),
            Ty::F64 => write!(out, "{v}"),
            _ => write!(out, "{}", v as i64),
        };
    }
}

/// One per-point attribute inside an [`Attrs`] record.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Field {
    pub(crate) name: String,
    pub(crate) ty: Ty,
    pub(crate) offset: usize,
}

/// Per-point attributes other than x, y, z: one packed little-endian record per point.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Attrs {
    pub(crate) fields: Vec<Field>,
    pub(crate) stride: usize,
    pub(crate) data: Vec<u8>,
}

impl Attrs {
    /// Adds a field at the end of the record (only while no data is stored).
    pub(crate) fn push_field(&mut self, name: String, ty: Ty) {
        debug_assert!(self.data.is_empty());
        self.fields.push(Field {
            name,
            ty,
            offset: self.stride,
        });
        self.stride += ty.size();
    }

    /// The record of point `i`.
    #[inline]
    pub(crate) fn record(&self, i: usize) -> &[u8] {
        let s = i * self.stride;
        self.data.get(s..s + self.stride).unwrap_or(&[])
    }

    /// The value of field `f` of point `i`.
    #[inline]
    pub(crate) fn value(&self, i: usize, f: &Field) -> f64 {
        let rec = self.record(i);
        f.ty.get_le(rec.get(f.offset..).unwrap_or(&[]))
    }

    /// A copy without the fields whose names are in `names`.
    pub(crate) fn without(&self, names: &[&str]) -> Attrs {
        let keep: Vec<&Field> = self
            .fields
            .iter()
            .filter(|f| !names.contains(&f.name.as_str()))
            .collect();
        let mut a = Attrs::default();
        for f in &keep {
            a.push_field(f.name.clone(), f.ty);
        }
        let n = self.data.len().checked_div(self.stride).unwrap_or(0);
        a.data.reserve(n * a.stride);
        for i in 0..n {
            let r = self.record(i);
            for f in &keep {
                a.data.extend_from_slice(&r[f.offset..f.offset + f.ty.size()]);
            }
        }
        a
    }

    /// Index of a field by (case-insensitive) name.
    pub(crate) fn find(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name.eq_ignore_ascii_case(name))
    }

    /// Builds a table from f64 columns, choosing compact types where values allow.
    pub(crate) fn from_columns(names: Vec<String>, columns: Vec<Vec<f64>>, n: usize) -> Attrs {
        let mut a = Attrs::default();
        for (name, col) in names.iter().zip(&columns) {
            a.push_field(name.clone(), column_type(name, col));
        }
        a.data.reserve(n.saturating_mul(a.stride));
        for i in 0..n {
            for (f, col) in a.fields.iter().zip(&columns) {
                f.ty.put_le(col.get(i).copied().unwrap_or(0.0), &mut a.data);
            }
        }
        a
    }
}

/// u8 for colour columns whose values all are integers in 0..=255, f64 otherwise.
fn column_type(name: &str, col: &[f64]) -> Ty {
    let lname = name.to_ascii_lowercase();
    let colour = matches!(
        lname.as_str(),
        "red" | "green" | "blue" | "alpha" | "r" | "g" | "b" | "a"
    );
    if colour
        && col
            .iter()
            .all(|&v| v.fract() == 0.0 && (0.0..=255.0).contains(&v))
    {
        Ty::U8
    } else {
        Ty::F64
    }
}

/// The original LAS/LAZ point records, kept for LAS/LAZ output.
#[cfg(feature = "las")]
#[derive(Clone, Debug)]
pub(crate) struct LasSource {
    pub(crate) header: las::Header,
    pub(crate) record_len: usize,
    pub(crate) records: Vec<u8>,
}

/// One scan (sensor station) of a cloud: a run of consecutive records with its sensor pose.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scan {
    /// The scan's name in the file, if any.
    pub name: Option<String>,
    /// First record of the scan.
    pub start: usize,
    /// Number of records of the scan: records `[start, start + len)`.
    pub len: usize,
    /// Sensor position in the file's coordinate frame.
    pub sensor: Option<[f64; 3]>,
    /// Sensor orientation: maps sensor-local directions to the file frame
    /// (`file = rotation * local + sensor`), row-major.
    pub rotation: Option<[[f64; 3]; 3]>,
    /// Organized width x height of the scan, when it is a grid.
    pub grid: Option<(usize, usize)>,
}

/// A point cloud read from a file: positions in file order plus every per-point attribute.
#[derive(Clone)]
pub struct Cloud {
    /// The format the cloud was read from.
    pub format: Format,
    /// One position per record in file order. Records with invalid coordinates are kept as NaN
    /// (never dropped), so indices refer to file records.
    pub positions: Vec<[f64; 3]>,
    /// Organized width x height (PCD organized, PTX, E57 structured, PLY range_grid).
    pub grid: Option<(usize, usize)>,
    /// Scans with their sensor poses (the one home of a sensor the file states: E57 poses,
    /// PTX headers, PCD `VIEWPOINT`); empty when the file says nothing about sensors.
    pub scans: Vec<Scan>,
    /// Per-point attributes other than x, y, z.
    pub(crate) attrs: Attrs,
    /// The type x, y, z had in the file (used when writing PLY).
    pub(crate) pos_ty: Ty,
    /// Original LAS records.
    #[cfg(feature = "las")]
    pub(crate) las: Option<LasSource>,
}

impl fmt::Debug for Cloud {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Cloud")
            .field("format", &self.format)
            .field("points", &self.positions.len())
            .field("grid", &self.grid)
            .field("scans", &self.scans)
            .field("attributes", &self.attribute_names())
            .finish()
    }
}

impl Cloud {
    /// A cloud of bare positions (no attributes), e.g. made in memory.
    pub fn from_positions(format: Format, positions: Vec<[f64; 3]>) -> Cloud {
        Cloud::new(format, positions, Attrs::default(), Ty::F64)
    }

    pub(crate) fn new(format: Format, positions: Vec<[f64; 3]>, attrs: Attrs, pos_ty: Ty) -> Cloud {
        Cloud {
            format,
            positions,
            grid: None,
            scans: Vec::new(),
            attrs,
            pos_ty,
            #[cfg(feature = "las")]
            las: None,
        }
    }

    /// Number of records (points, including invalid ones).
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when there is no record.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Number of records whose three coordinates are finite.
    pub fn finite_count(&self) -> usize {
        self.positions.iter().filter(|p| is_finite(p)).count()
    }

    /// Axis-aligned bounds `(min, max)` of the finite points, `None` when there is none.
    pub fn bounding_box(&self) -> Option<([f64; 3], [f64; 3])> {
        let mut it = self.positions.iter().filter(|p| is_finite(p));
        let first = *it.next()?;
        let (mut lo, mut hi) = (first, first);
        for p in it {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        Some((lo, hi))
    }

    /// Names of the per-point attributes other than x, y, z, in file order.
    pub fn attribute_names(&self) -> Vec<String> {
        self.attrs.fields.iter().map(|f| f.name.clone()).collect()
    }

    /// The values of one attribute (by case-insensitive name) as f64, one per record.
    pub fn attribute_values(&self, name: &str) -> Option<Vec<f64>> {
        let f = self.attrs.find(name)?;
        Some((0..self.len()).map(|i| self.attrs.value(i, f)).collect())
    }

    /// The sensor position the file states for the whole cloud (PCD `VIEWPOINT`, an E57 or
    /// PTX file with one posed scan): the sensor of its only scan, `None` otherwise.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, Scan};
    /// let mut c = Cloud::from_positions(Format::Pcd, vec![[0.0, 0.0, 1.0]]);
    /// assert_eq!(c.viewpoint(), None);
    /// c.scans.push(Scan { len: 1, sensor: Some([0.5, 0.0, 0.0]), ..Scan::default() });
    /// assert_eq!(c.viewpoint(), Some([0.5, 0.0, 0.0]));
    /// ```
    pub fn viewpoint(&self) -> Option<[f64; 3]> {
        match self.scans.as_slice() {
            [only] => only.sensor,
            _ => None,
        }
    }

    /// Whether the scans are range data, every point measured from its scan's sensor (E57,
    /// PTX, an organized PCD): what a reduction in range mode needs. An unorganized PCD's
    /// `VIEWPOINT` only says where the cloud was acquired, so it is not range data.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, Scan};
    /// let scan = Scan { len: 1, sensor: Some([0.0; 3]), ..Scan::default() };
    /// let mut pcd = Cloud::from_positions(Format::Pcd, vec![[0.0, 0.0, 1.0]]);
    /// pcd.scans.push(scan.clone());
    /// assert!(!pcd.is_range_data());
    /// pcd.grid = Some((1, 1));
    /// assert!(pcd.is_range_data());
    /// let mut e57 = Cloud::from_positions(Format::E57, vec![[0.0, 0.0, 1.0]]);
    /// assert!(!e57.is_range_data());
    /// e57.scans.push(scan);
    /// assert!(e57.is_range_data());
    /// ```
    pub fn is_range_data(&self) -> bool {
        self.scans.iter().any(|s| s.sensor.is_some()) && !(self.format == Format::Pcd && self.grid.is_none())
    }

    /// A summary of the cloud.
    pub fn info(&self) -> Info {
        Info {
            format: self.format,
            points: self.len(),
            finite: self.finite_count(),
            bbox: self.bounding_box(),
            grid: self.grid,
            scans: self.scans.clone(),
            viewpoint: self.viewpoint(),
            up: self.up(),
            attributes: self.attribute_names(),
        }
    }
}

#[inline]
pub(crate) fn is_finite(p: &[f64; 3]) -> bool {
    p[0].is_finite() && p[1].is_finite() && p[2].is_finite()
}

/// A summary of a [`Cloud`]: `Display` gives several human-readable lines,
/// [`Info::to_json`] one JSON object.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// Format read.
    pub format: Format,
    /// Number of records.
    pub points: usize,
    /// Number of records with finite coordinates.
    pub finite: usize,
    /// Bounds of the finite points.
    pub bbox: Option<([f64; 3], [f64; 3])>,
    /// Organized width x height.
    pub grid: Option<(usize, usize)>,
    /// Scans with sensor poses.
    pub scans: Vec<Scan>,
    /// Viewpoint given by the file ([`Cloud::viewpoint`]).
    pub viewpoint: Option<[f64; 3]>,
    /// The default up axis ([`Cloud::up`]).
    pub up: crate::UpAxis,
    /// Names of the per-point attributes other than x, y, z.
    pub attributes: Vec<String>,
}

fn json_num(v: f64, out: &mut String) {
    if v.is_finite() {
        out.push_str(&format!("{v}"));
    } else {
        out.push_str("null");
    }
}

fn json_vec3(v: &[f64; 3], out: &mut String) {
    out.push('[');
    for (k, x) in v.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        json_num(*x, out);
    }
    out.push(']');
}

fn json_str(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
}

fn json_grid(g: Option<(usize, usize)>, out: &mut String) {
    match g {
        Some((w, h)) => out.push_str(&format!("{{\"width\":{w},\"height\":{h}}}")),
        None => out.push_str("null"),
    }
}

impl Info {
    /// One JSON object with the keys `format`, `points`, `finite`, `bbox` (`{"min":[..],"max":[..]}`
    /// or null), `grid` (`{"width":..,"height":..}` or null), `scans` (list of objects with `name`,
    /// `start`, `len`, `sensor`, `rotation`, `grid`), `viewpoint`, `up` (`"z"`, `"-y"`, ...) and `attributes`.
    pub fn to_json(&self) -> String {
        let mut o = String::new();
        o.push_str("{\"format\":");
        json_str(self.format.name(), &mut o);
        o.push_str(&format!(
            ",\"points\":{},\"finite\":{},\"bbox\":",
            self.points, self.finite
        ));
        match &self.bbox {
            Some((lo, hi)) => {
                o.push_str("{\"min\":");
                json_vec3(lo, &mut o);
                o.push_str(",\"max\":");
                json_vec3(hi, &mut o);
                o.push('}');
            }
            None => o.push_str("null"),
        }
        o.push_str(",\"grid\":");
        json_grid(self.grid, &mut o);
        o.push_str(",\"scans\":[");
        for (i, s) in self.scans.iter().enumerate() {
            if i > 0 {
                o.push(',');
            }
            o.push_str("{\"name\":");
            match &s.name {
                Some(n) => json_str(n, &mut o),
                None => o.push_str("null"),
            }
            o.push_str(&format!(",\"start\":{},\"len\":{},\"sensor\":", s.start, s.len));
            match &s.sensor {
                Some(v) => json_vec3(v, &mut o),
                None => o.push_str("null"),
            }
            o.push_str(",\"rotation\":");
            match &s.rotation {
                Some(r) => {
                    o.push('[');
                    for (k, row) in r.iter().enumerate() {
                        if k > 0 {
                            o.push(',');
                        }
                        json_vec3(row, &mut o);
                    }
                    o.push(']');
                }
                None => o.push_str("null"),
            }
            o.push_str(",\"grid\":");
            json_grid(s.grid, &mut o);
            o.push('}');
        }
        o.push_str("],\"viewpoint\":");
        match &self.viewpoint {
            Some(v) => json_vec3(v, &mut o),
            None => o.push_str("null"),
        }
        o.push_str(",\"up\":");
        json_str(self.up.as_str(), &mut o);
        o.push_str(",\"attributes\":[");
        for (i, a) in self.attributes.iter().enumerate() {
            if i > 0 {
                o.push(',');
            }
            json_str(a, &mut o);
        }
        o.push_str("]}");
        o
    }
}

fn fmt3(v: &[f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

impl fmt::Display for Info {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "format:     {}", self.format.name())?;
        writeln!(
            f,
            "points:     {} ({} finite, {} invalid)",
            self.points,
            self.finite,
            self.points - self.finite.min(self.points)
        )?;
        match &self.bbox {
            Some((lo, hi)) => {
                writeln!(f, "bbox min:   {}", fmt3(lo))?;
                writeln!(f, "bbox max:   {}", fmt3(hi))?;
                let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
                writeln!(f, "bbox size:  {}", fmt3(&size))?;
            }
            None => writeln!(f, "bbox:       none (no finite point)")?,
        }
        match self.grid {
            Some((w, h)) => writeln!(f, "grid:       {w} x {h}")?,
            None => writeln!(f, "grid:       none")?,
        }
        if let Some(v) = &self.viewpoint {
            writeln!(f, "viewpoint:  {}", fmt3(v))?;
        }
        writeln!(f, "up:         {}", self.up)?;
        let attrs = if self.attributes.is_empty() {
            "none".to_string()
        } else {
            self.attributes.join(", ")
        };
        writeln!(f, "attributes: {attrs}")?;
        write!(f, "scans:      {}", self.scans.len())?;
        for (i, s) in self.scans.iter().enumerate() {
            write!(f, "\n  scan {i}")?;
            if let Some(n) = &s.name {
                write!(f, " \"{n}\"")?;
            }
            write!(f, ": records {}..{}", s.start, s.start + s.len)?;
            if let Some((w, h)) = s.grid {
                write!(f, ", grid {w} x {h}")?;
            }
            match &s.sensor {
                Some(p) => write!(f, ", sensor at {}", fmt3(p))?,
                None => write!(f, ", sensor unknown")?,
            }
        }
        Ok(())
    }
}
