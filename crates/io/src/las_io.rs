//! LAS and LAZ through the `las` crate; the raw point records are kept for LAS/LAZ output.

use crate::attributes::{Attrs, Ty};
use crate::cloud::{Cloud, LasSource};
use crate::error::{Fail, PResult};
use crate::{ExtraColumn, Format};
use std::io::{Read, Seek, Write};

/// One typed column.
struct Column {
    name: String,
    ty: Ty,
    values: Vec<f64>,
}

/// An Extra Bytes VLR entry we can decode: (name, type, offset in the extra bytes, size).
fn extra_bytes_layout(header: &las::Header, extra: usize) -> Vec<(String, Option<Ty>, usize, usize)> {
    let mut out = Vec::new();
    // Some files split the description over several Extra Bytes VLRs: read them in order.
    let data: Vec<u8> = header
        .all_vlrs()
        .filter(|v| v.user_id.trim_end_matches('\0') == "LASF_Spec" && v.record_id == 4)
        .flat_map(|v| v.data.iter().copied())
        .collect();
    let mut off = 0usize;
    {
        for e in data.chunks_exact(192) {
            let dt = e[2];
            let name: String = String::from_utf8_lossy(&e[4..36])
                .trim_end_matches('\0')
                .trim()
                .to_string();
            let (ty, size) = match dt {
                0 => (None, e[3] as usize),
                1 => (Some(Ty::U8), 1),
                2 => (Some(Ty::I8), 1),
                3 => (Some(Ty::U16), 2),
                4 => (Some(Ty::I16), 2),
                5 => (Some(Ty::U32), 4),
                6 => (Some(Ty::I32), 4),
                7 | 8 => (None, 8),
                9 => (Some(Ty::F32), 4),
                10 => (Some(Ty::F64), 8),
                _ => return Vec::new(), // arrays (deprecated types 11-30): fall back to bytes
            };
            if off + size > extra {
                return Vec::new();
            }
            let name = if name.is_empty() {
                format!("extra_{off}")
            } else {
                name
            };
            out.push((name, ty, off, size));
            off += size;
        }
    }
    if off != extra {
        // No usable description: one u8 column per byte.
        out = (0..extra)
            .map(|k| (format!("extra_byte_{k}"), Some(Ty::U8), k, 1))
            .collect();
    }
    out
}

fn le_u32(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

fn le_u64(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

/// Reads `len` bytes at `at` (fewer at the end of the file).
fn read_at<R: Read + Seek>(src: &mut R, at: u64, len: usize) -> Vec<u8> {
    let mut buf = Vec::new();
    if src.seek(std::io::SeekFrom::Start(at)).is_ok() {
        let _ = src.by_ref().take(len as u64).read_to_end(&mut buf);
    }
    buf
}

/// Checks the sizes that the `las` and `laz` crates allocate from before trusting them: the LAZ
/// chunk count and the LAS 1.4 extended VLR lengths must fit in the file (found by fuzzing:
/// without this, a 606-byte file made `laz` reserve 44.7 GB and the process abort).
fn precheck_las<R: Read + Seek>(src: &mut R, file_len: u64) -> PResult<()> {
    let h = read_at(src, 0, 375);
    let result = (|| {
        let (Some(offset_to_points), Some(&point_format)) = (le_u32(&h, 96), h.get(104)) else {
            return Ok(());
        };
        if point_format & 0xC0 != 0 {
            let at = read_at(src, u64::from(offset_to_points), 8);
            if let Some(table) = le_u64(&at, 0) {
                if table > 0 && table < file_len {
                    let t = read_at(src, table, 8);
                    if let Some(chunks) = le_u32(&t, 4) {
                        if u64::from(chunks) > file_len {
                            return Err(Fail::bad(format!(
                                "LAZ chunk table says {chunks} chunks, more than a {file_len}-byte file can hold"
                            )));
                        }
                    }
                }
            }
        }
        if h.get(25).copied().unwrap_or(0) >= 4 {
            if let (Some(mut pos), Some(count)) = (le_u64(&h, 235), le_u32(&h, 243)) {
                for k in 0..count.min(10_000) {
                    if pos == 0 {
                        break;
                    }
                    let e = read_at(src, pos, 60);
                    let Some(len) = le_u64(&e, 20) else {
                        return Err(Fail::bad(format!(
                            "extended VLR {} starts beyond the end of the file",
                            k + 1
                        )));
                    };
                    let end = pos.checked_add(60).and_then(|v| v.checked_add(len));
                    if end.is_none_or(|end| end > file_len) {
                        return Err(Fail::bad(format!(
                            "extended VLR {} says {len} bytes, beyond the end of the {file_len}-byte file",
                            k + 1
                        )));
                    }
                    pos = end.unwrap_or(file_len);
                }
            }
        }
        Ok(())
    })();
    let _ = src.seek(std::io::SeekFrom::Start(0));
    result
}

/// Reads LAS or LAZ from a seekable source.
pub(crate) fn read_las<R: Read + Seek + Send + Sync + 'static>(
    mut source: R,
    file_len: u64,
    format: Format,
) -> PResult<Cloud> {
    precheck_las(&mut source, file_len)?;
    let mut reader = las::Reader::with_options(
        source,
        // LAZ chunks are decoded one after the other. The parallel decoder of laz 0.13
        // (`LazParallelism::Yes`, the `laz-parallel` feature of `las`) trusts the chunk table:
        // it allocates from the (fixed) chunk size and zero-fills a buffer of the chunks' byte
        // counts before reading them, so a 606-byte file with a chunk size near u32::MAX made
        // `pitsil info` abort on a 111.7 GB allocation, and one whose chunk table says 2e9
        // bytes for its only chunk filled 2 GB of memory before failing (fuzz finding 12,
        // regression tests `laz_absurd_chunk_size_is_not_reserved`,
        // `laz_chunk_byte_count_beyond_the_file_is_not_allocated`). The sequential decoder reads
        // the chunk data as a stream and does neither. Parallel decoding needs the chunk table
        // checked against the file first (decoding it needs the `laz` crate itself:
        // `laz::laszip::ChunkTable::read_from`).
        las::ReaderOptions::default().with_laz_parallelism(las::LazParallelism::No),
    )
    .map_err(|e| Fail::bad(format!("not a valid LAS/LAZ file: {e}")))?;
    let header = reader.header().clone();
    let pf = *header.point_format();
    let record_len = pf.len() as usize;
    let n_total = header.number_of_points();
    let bound = if pf.is_compressed { 64 } else { 1 };
    if n_total.saturating_mul(record_len as u64) > file_len.saturating_mul(bound) {
        return Err(Fail::bad(format!(
            "LAS header says {n_total} points of {record_len} bytes but the file has {file_len} bytes"
        )));
    }
    let n = n_total as usize;
    let tr = *header.transforms();
    let extra = pf.extra_bytes as usize;
    let base = record_len - extra;
    let mut records: Vec<u8> = Vec::with_capacity(n * record_len);
    let mut pd = las::PointDataBuilder::new().for_header(&header).build();
    let mut remaining = n_total;
    while remaining > 0 {
        let want = remaining.min(1 << 18);
        let got = reader
            .fill_points(want, &mut pd)
            .map_err(|e| Fail::bad(format!("cannot read LAS points: {e}")))?;
        if got == 0 {
            return Err(Fail::bad(format!(
                "LAS header says {n_total} points but the data ends after {}",
                n_total - remaining
            )));
        }
        records.extend_from_slice(pd.raw_bytes());
        remaining -= got;
    }
    let pd = las::PointDataBuilder::new()
        .for_header(&header)
        .build_from_bytes(records)
        .map_err(|e| Fail::bad(format!("cannot read LAS points: {e}")))?;
    let positions: Vec<[f64; 3]> = pd
        .x()
        .zip(pd.y())
        .zip(pd.z())
        .map(|((x, y), z)| [x, y, z])
        .collect();
    let _ = tr;
    let mut cols: Vec<Column> = Vec::new();
    let mut col = |name: &str, ty: Ty, values: Vec<f64>| {
        cols.push(Column {
            name: name.to_string(),
            ty,
            values,
        })
    };
    col("intensity", Ty::U16, pd.intensity().map(f64::from).collect());
    col(
        "return_number",
        Ty::U8,
        pd.return_number().map(f64::from).collect(),
    );
    col(
        "number_of_returns",
        Ty::U8,
        pd.number_of_returns().map(f64::from).collect(),
    );
    col(
        "classification",
        Ty::U8,
        pd.classification().map(f64::from).collect(),
    );
    col(
        "scan_angle",
        Ty::F32,
        pd.scan_angle_degrees().map(f64::from).collect(),
    );
    col("user_data", Ty::U8, pd.user_data().map(f64::from).collect());
    col(
        "point_source_id",
        Ty::U16,
        pd.point_source_id().map(f64::from).collect(),
    );
    if let Some(g) = pd.gps_time() {
        col("gps_time", Ty::F64, g.collect());
    }
    if let Some(rgb) = pd.rgb() {
        let (mut r, mut g, mut b) = (Vec::new(), Vec::new(), Vec::new());
        for (x, y, z) in rgb {
            r.push(f64::from(x));
            g.push(f64::from(y));
            b.push(f64::from(z));
        }
        col("red", Ty::U16, r);
        col("green", Ty::U16, g);
        col("blue", Ty::U16, b);
    }
    if let Some(nir) = pd.nir() {
        col("nir", Ty::U16, nir.map(f64::from).collect());
    }
    let raw = pd.raw_bytes();
    for (name, ty, off, size) in extra_bytes_layout(&header, extra) {
        let mut values = Vec::with_capacity(n);
        for r in raw.chunks_exact(record_len) {
            let b = &r[base + off..base + off + size];
            let v = match ty {
                Some(t) => t.get_le(b),
                None if size == 8 => {
                    let mut a = [0u8; 8];
                    a.copy_from_slice(b);
                    u64::from_le_bytes(a) as f64
                }
                None => b.first().copied().map_or(0.0, f64::from),
            };
            values.push(v);
        }
        col(&name, ty.unwrap_or(Ty::F64), values);
    }
    let mut attrs = Attrs::default();
    for c in &cols {
        attrs.push_field(c.name.clone(), c.ty);
    }
    let mut data = Vec::with_capacity(n * attrs.stride);
    for i in 0..n {
        for c in &cols {
            c.ty.put_le(c.values[i], &mut data);
        }
    }
    attrs.data = data;
    let records = pd.raw_bytes().to_vec();
    let mut cloud = Cloud::new(format, positions, attrs, Ty::F64);
    cloud.las = Some(LasSource {
        header,
        record_len,
        records,
    });
    Ok(cloud)
}

fn wfail(e: impl std::fmt::Display) -> Fail {
    Fail::internal(format!("cannot write LAS: {e}"))
}

/// Extra Bytes VLR entry describing one u8 column.
fn eb_entry(name: &str) -> Vec<u8> {
    let mut e = vec![0u8; 192];
    e[2] = 1; // unsigned char
    let nb = name.as_bytes();
    let k = nb.len().min(31);
    e[4..4 + k].copy_from_slice(&nb[..k]);
    let d = b"pitsil label";
    e[160..160 + d.len()].copy_from_slice(d);
    e
}

/// Writes the selected records as LAS or LAZ.
pub(crate) fn write_las<W: Write + Seek + Send + Sync + 'static>(
    out: W,
    cloud: &Cloud,
    selection: &[u32],
    extra: &[ExtraColumn],
    laz: bool,
) -> PResult<()> {
    let nx = extra.len();
    let (mut builder, bytes) = if let Some(src) = &cloud.las {
        let mut b = las::Builder::from(src.header.clone());
        b.vlrs.retain(|v| !las::laz::is_laszip_vlr(v));
        let rl = src.record_len + nx;
        let mut bytes = Vec::with_capacity(selection.len() * rl);
        for &i in selection {
            let i = i as usize;
            bytes.extend_from_slice(&src.records[i * src.record_len..(i + 1) * src.record_len]);
            for x in extra {
                bytes.push(x.values[i]);
            }
        }
        (b, bytes)
    } else {
        let mut b = las::Builder::default();
        b.version = (1, 4).into();
        let has_rgb = ["red", "green", "blue"]
            .iter()
            .all(|c| cloud.attrs.find(c).is_some());
        b.point_format = las::point::Format::new(if has_rgb { 2 } else { 0 }).map_err(wfail)?;
        // Scale: about 1e-7 of the extent (a power of ten), offset: the bounds' centre.
        let (lo, hi) = cloud.bounding_box().unwrap_or(([0.0; 3], [0.0; 3]));
        let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0f64, f64::max).max(1e-6);
        let scale = 10f64.powf((extent * 1e-7).log10().floor()).clamp(1e-9, 1.0);
        let t = |k: usize| {
            let c = 0.5 * (lo[k] + hi[k]);
            las::Transform {
                scale,
                offset: (c / scale).round() * scale,
            }
        };
        b.transforms = las::Vector {
            x: t(0),
            y: t(1),
            z: t(2),
        };
        let rl = if has_rgb { 26 } else { 20 } + nx;
        let mut bytes = Vec::with_capacity(selection.len() * rl);
        let fint = cloud
            .attrs
            .find("intensity")
            .or_else(|| cloud.attrs.find("reflectance"));
        let imax = fint.map_or(0.0, |f| {
            (0..cloud.len())
                .map(|i| cloud.attrs.value(i, f))
                .fold(0.0, f64::max)
        });
        let iscale = if fint.is_some_and(|f| !f.ty.is_int()) && imax <= 1.0 {
            65535.0
        } else {
            1.0
        };
        let colour: Vec<_> = ["red", "green", "blue"]
            .iter()
            .filter_map(|c| cloud.attrs.find(c))
            .collect();
        let cscale = match colour.first() {
            Some(f) if f.ty == Ty::U8 => 257.0,
            Some(f) if !f.ty.is_int() => {
                let cmax = (0..cloud.len())
                    .flat_map(|i| colour.iter().map(move |f| (i, f)))
                    .map(|(i, f)| cloud.attrs.value(i, f))
                    .fold(0.0, f64::max);
                if cmax <= 1.0 {
                    65535.0
                } else if cmax <= 255.0 {
                    257.0
                } else {
                    1.0
                }
            }
            _ => 1.0,
        };
        let tr = b.transforms;
        for &i in selection {
            let i = i as usize;
            let p = cloud.positions[i];
            if !crate::cloud::is_finite(&p) {
                continue; // LAS cannot hold invalid points
            }
            for (k, t) in [tr.x, tr.y, tr.z].iter().enumerate() {
                let v = t.inverse(p[k]).map_err(wfail)?;
                bytes.extend_from_slice(&v.to_le_bytes());
            }
            let inten = fint.map_or(0.0, |f| cloud.attrs.value(i, f) * iscale);
            bytes.extend_from_slice(&(inten.clamp(0.0, 65535.0) as u16).to_le_bytes());
            bytes.push(0b0000_1001); // return 1 of 1
            bytes.extend_from_slice(&[1, 0, 0, 0, 0]); // class 1 (unclassified), angle, user, source id
            if has_rgb {
                for f in &colour {
                    let c = (cloud.attrs.value(i, f) * cscale).round().clamp(0.0, 65535.0) as u16;
                    bytes.extend_from_slice(&c.to_le_bytes());
                }
            }
            for x in extra {
                bytes.push(x.values[i]);
            }
        }
        b.generating_software = "pitsil".to_string();
        (b, bytes)
    };
    if nx > 0 {
        builder.point_format.extra_bytes += nx as u16;
        let pos = builder
            .vlrs
            .iter()
            .rposition(|v| v.user_id.trim_end_matches('\0') == "LASF_Spec" && v.record_id == 4);
        let idx = match pos {
            Some(k) => k,
            None => {
                builder.vlrs.push(las::Vlr {
                    user_id: "LASF_Spec".to_string(),
                    record_id: 4,
                    description: "Extra Bytes".to_string(),
                    data: Vec::new(),
                });
                builder.vlrs.len() - 1
            }
        };
        for x in extra {
            let e = eb_entry(x.name);
            builder.vlrs[idx].data.extend_from_slice(&e);
        }
    }
    builder.point_format.is_compressed = laz;
    let format = builder.point_format;
    let transforms = builder.transforms;
    let header = builder.into_header().map_err(wfail)?;
    let pd = las::PointDataBuilder::new()
        .with_format(format)
        .with_transforms(transforms)
        .build_from_bytes(bytes)
        .map_err(wfail)?;
    let mut w = las::Writer::new(out, header).map_err(wfail)?;
    w.write_points(&pd).map_err(wfail)?;
    w.close().map_err(wfail)?;
    Ok(())
}
