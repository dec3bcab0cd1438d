//! Writers: PLY (binary little endian or ASCII), XYZ/TXT/CSV and LAS/LAZ.

use crate::attributes::{Attrs, Ty};
use crate::cloud::Cloud;
use crate::{ExtraColumn, Format, IoError, WriteOptions};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes the selected records (indices into the cloud, written in the given order) keeping
/// every per-point attribute of the input, plus `extra` as `u8` properties.
///
/// The format comes from `opts.format` or the extension: PLY (binary little endian, or ASCII
/// with `opts.ascii`), XYZ/TXT (space separated, no header), CSV (comma separated with a header
/// line of column names), LAS/LAZ (the original point records when the input was LAS/LAZ,
/// otherwise point format 0 or 2 built from x, y, z, intensity and colour, with a power-of-ten
/// scale about 1e-7 of the extent; records with invalid coordinates are left out since LAS
/// cannot hold them; extra columns become Extra Bytes). The file is written through a
/// [`StagedFile`](crate::StagedFile), so a failed write leaves no partial file.
///
/// ```
/// use pitsil_io::{read, write, Cloud, Format, ReadOptions, WriteOptions};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("kept.ply");
/// let cloud = Cloud::from_positions(Format::Xyz, vec![[0.0; 3], [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
/// // Records 2 and 1, in that order, as binary PLY.
/// write(&path, &cloud, &[2, 1], &[], &WriteOptions::default()).unwrap();
/// assert_eq!(read(&path, &ReadOptions::default()).unwrap().positions, vec![[4.0, 5.0, 6.0], [1.0, 2.0, 3.0]]);
/// // An unknown extension is bad input, and no file is left behind.
/// let bad = dir.path().join("kept.jpg");
/// assert!(write(&bad, &cloud, &[0], &[], &WriteOptions::default()).unwrap_err().is_bad_input());
/// assert!(!bad.exists());
/// ```
pub fn write(
    path: &Path,
    cloud: &Cloud,
    selection: &[u32],
    extra: &[ExtraColumn],
    opts: &WriteOptions,
) -> Result<(), IoError> {
    if path.is_dir() {
        return Err(IoError::bad(path, "is a directory"));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !parent.is_dir() {
        return Err(IoError::bad(
            path,
            format!("output folder {} does not exist", parent.display()),
        ));
    }
    output_format(path, opts)?;
    let (staged, file) = crate::StagedFile::create(path)
        .map_err(|e| IoError::internal(path, format!("cannot create file: {e}")))?;
    write_to_file(file, path, cloud, selection, extra, opts)?;
    staged
        .commit()
        .map_err(|e| IoError::internal(path, format!("cannot rename the temporary file into place: {e}")))
}

/// The format [`write()`] uses for `path`: `opts.format`, or else the one of the extension.
fn output_format(path: &Path, opts: &WriteOptions) -> Result<Format, IoError> {
    let format = opts.format.or_else(|| Format::from_path(path)).ok_or_else(|| {
        IoError::bad(
            path,
            "unknown output format: use an extension .ply, .xyz, .txt, .csv, .las or .laz",
        )
    })?;
    if !format.can_write() {
        return Err(IoError::bad(
            path,
            format!("cannot write {format}: output formats are ply, xyz/txt/csv, las and laz"),
        ));
    }
    Ok(format)
}

/// Like [`write()`], into an open `file` (for example a [`StagedFile`](crate::StagedFile)'s
/// whose renaming the caller controls); `name` gives the format when `opts.format` does not
/// (its extension, `.csv` for a header line) and the path errors name.
///
/// ```
/// use pitsil_io::{Cloud, Format, WriteOptions};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("two.xyz");
/// let cloud = Cloud::from_positions(Format::Xyz, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
/// let file = std::fs::File::create(&path).unwrap();
/// pitsil_io::write_to_file(file, &path, &cloud, &[1], &[], &WriteOptions::default()).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap().split_whitespace().next(), Some("4"));
/// ```
pub fn write_to_file(
    file: File,
    name: &Path,
    cloud: &Cloud,
    selection: &[u32],
    extra: &[ExtraColumn],
    opts: &WriteOptions,
) -> Result<(), IoError> {
    let path = name;
    let format = output_format(path, opts)?;
    let n = cloud.len();
    if let Some(&bad) = selection.iter().find(|&&i| i as usize >= n) {
        return Err(IoError::internal(
            path,
            format!("selection index {bad} is out of range for {n} records"),
        ));
    }
    for (k, x) in extra.iter().enumerate() {
        let taken = extra[..k].iter().any(|y| y.name == x.name)
            || ["x", "y", "z"].contains(&x.name)
            || x.name.is_empty()
            || x.name.contains(char::is_whitespace);
        if taken {
            return Err(IoError::internal(
                path,
                format!(
                    "extra column name '{}' is empty, repeated, x/y/z or has spaces",
                    x.name
                ),
            ));
        }
        if x.values.len() != n {
            return Err(IoError::internal(
                path,
                format!(
                    "extra column '{}' has {} values for {n} records",
                    x.name,
                    x.values.len()
                ),
            ));
        }
    }
    let csv = path.to_string_lossy().to_ascii_lowercase().ends_with(".csv");
    let f = file;
    let werr = |e: std::io::Error| IoError::internal(path, format!("cannot write: {e}"));
    match format {
        Format::Ply => {
            let mut w = BufWriter::with_capacity(1 << 20, f);
            write_ply(&mut w, cloud, selection, extra, opts.ascii).map_err(werr)?;
            w.into_inner().map_err(|e| werr(e.into_error()))?;
            Ok(())
        }
        Format::Xyz => {
            let mut w = BufWriter::with_capacity(1 << 20, f);
            write_xyz(&mut w, cloud, selection, extra, csv).map_err(werr)?;
            w.into_inner().map_err(|e| werr(e.into_error()))?;
            Ok(())
        }
        #[cfg(feature = "las")]
        Format::Las | Format::Laz => {
            crate::las_io::write_las(BufWriter::new(f), cloud, selection, extra, format == Format::Laz)
                .map_err(|e| IoError::from_fail(path, e))
        }
        _ => Err(IoError::bad(path, format!("cannot write {format}"))),
    }
}

/// The type to write x, y, z with: the input's, unless it is an integer type and a selected
/// position is not finite.
fn position_type(cloud: &Cloud, selection: &[u32]) -> Ty {
    if cloud.pos_ty.is_int()
        && selection
            .iter()
            .any(|&i| !crate::cloud::is_finite(&cloud.positions[i as usize]))
    {
        Ty::F64
    } else {
        cloud.pos_ty
    }
}

fn write_ply<W: Write>(
    w: &mut W,
    cloud: &Cloud,
    selection: &[u32],
    extra: &[ExtraColumn],
    ascii: bool,
) -> std::io::Result<()> {
    let pt = position_type(cloud, selection);
    let a = &*attrs_without_extra(cloud, extra);
    let mut h = String::new();
    h.push_str("ply\n");
    h.push_str(if ascii {
        "format ascii 1.0\n"
    } else {
        "format binary_little_endian 1.0\n"
    });
    h.push_str("comment written by pitsil-io\n");
    h.push_str(&format!("element vertex {}\n", selection.len()));
    for c in ["x", "y", "z"] {
        h.push_str(&format!("property {} {c}\n", pt.ply_name()));
    }
    for f in &a.fields {
        h.push_str(&format!("property {} {}\n", f.ty.ply_name(), f.name));
    }
    for x in extra {
        h.push_str(&format!("property uchar {}\n", x.name));
    }
    h.push_str("end_header\n");
    w.write_all(h.as_bytes())?;
    let rec = 3 * pt.size() + a.stride + extra.len();
    const CHUNK: usize = 1 << 16;
    let mut buf: Vec<u8> =
        Vec::with_capacity(CHUNK.min(selection.len().max(1)) * rec.max(1) * if ascii { 4 } else { 1 });
    for chunk in selection.chunks(CHUNK) {
        if ascii {
            buf.clear();
            for &i in chunk {
                let i = i as usize;
                let p = &cloud.positions[i];
                for (k, v) in p.iter().enumerate() {
                    if k > 0 {
                        buf.push(b' ');
                    }
                    pt.put_text(*v, &mut buf);
                }
                for f in &a.fields {
                    buf.push(b' ');
                    f.ty.put_text(a.value(i, f), &mut buf);
                }
                for x in extra {
                    buf.push(b' ');
                    Ty::U8.put_text(f64::from(x.values[i]), &mut buf);
                }
                buf.push(b'\n');
            }
        } else {
            // Fixed-size records written in place (no per-value capacity checks).
            // Every byte of a record is overwritten, so the buffer is only resized.
            buf.resize(chunk.len() * rec, 0);
            let ps = pt.size();
            let astride = a.stride;
            for (&i, out) in chunk.iter().zip(buf.chunks_exact_mut(rec)) {
                let i = i as usize;
                let p = &cloud.positions[i];
                let (xyz, rest) = out.split_at_mut(3 * ps);
                if pt == Ty::F32 {
                    xyz[0..4].copy_from_slice(&(p[0] as f32).to_le_bytes());
                    xyz[4..8].copy_from_slice(&(p[1] as f32).to_le_bytes());
                    xyz[8..12].copy_from_slice(&(p[2] as f32).to_le_bytes());
                } else {
                    for (k, v) in p.iter().enumerate() {
                        pt.write_le(*v, &mut xyz[k * ps..(k + 1) * ps]);
                    }
                }
                let (attrs, labels) = rest.split_at_mut(astride);
                let r = a.record(i);
                if r.len() == astride {
                    attrs.copy_from_slice(r);
                }
                for (l, x) in labels.iter_mut().zip(extra) {
                    *l = x.values[i];
                }
            }
        }
        w.write_all(&buf)?;
    }
    w.flush()
}

fn write_xyz<W: Write>(
    w: &mut W,
    cloud: &Cloud,
    selection: &[u32],
    extra: &[ExtraColumn],
    csv: bool,
) -> std::io::Result<()> {
    let sep = if csv { b',' } else { b' ' };
    let a = &*attrs_without_extra(cloud, extra);
    if csv {
        let mut names: Vec<&str> = vec!["x", "y", "z"];
        names.extend(a.fields.iter().map(|f| f.name.as_str()));
        names.extend(extra.iter().map(|x| x.name));
        writeln!(w, "{}", names.join(","))?;
    }
    let pt = if cloud.pos_ty == Ty::F32 { Ty::F32 } else { Ty::F64 };
    let mut buf = Vec::with_capacity(1 << 20);
    for chunk in selection.chunks(1 << 14) {
        buf.clear();
        for &i in chunk {
            let i = i as usize;
            for (k, v) in cloud.positions[i].iter().enumerate() {
                if k > 0 {
                    buf.push(sep);
                }
                pt.put_text(*v, &mut buf);
            }
            for f in &a.fields {
                buf.push(sep);
                f.ty.put_text(a.value(i, f), &mut buf);
            }
            for x in extra {
                buf.push(sep);
                Ty::U8.put_text(f64::from(x.values[i]), &mut buf);
            }
            buf.push(b'\n');
        }
        w.write_all(&buf)?;
    }
    w.flush()
}

/// The cloud's attributes without those an extra column replaces (an extra column replaces an
/// attribute of the same name); borrowed when none is replaced.
fn attrs_without_extra<'a>(cloud: &'a Cloud, extra: &[ExtraColumn]) -> std::borrow::Cow<'a, Attrs> {
    let names: Vec<&str> = extra.iter().map(|x| x.name).collect();
    if cloud
        .attrs
        .fields
        .iter()
        .any(|f| names.contains(&f.name.as_str()))
    {
        std::borrow::Cow::Owned(cloud.attrs.without(&names))
    } else {
        std::borrow::Cow::Borrowed(&cloud.attrs)
    }
}
