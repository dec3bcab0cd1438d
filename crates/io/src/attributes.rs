//! Per-point attributes other than x, y, z: typed columns stored record by record.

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
