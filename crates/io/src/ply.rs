//! PLY reader: the header through `ply-rs`, the vertex body with our own fast code.

use crate::attributes::{Attrs, Ty};
use crate::cloud::Cloud;
use crate::error::{Fail, PResult};
use crate::text::{num, show};
use crate::Format;
use ply_rs::ply::{Encoding, PropertyType, ScalarType};
use std::io::{BufRead, Seek};

fn ty_of(s: &ScalarType) -> Ty {
    match s {
        ScalarType::Char => Ty::I8,
        ScalarType::UChar => Ty::U8,
        ScalarType::Short => Ty::I16,
        ScalarType::UShort => Ty::U16,
        ScalarType::Int => Ty::I32,
        ScalarType::UInt => Ty::U32,
        ScalarType::Float => Ty::F32,
        ScalarType::Double => Ty::F64,
    }
}

#[derive(Clone, Copy)]
enum Prop {
    Scalar(Ty),
    List(Ty, Ty),
}

#[derive(Clone)]
struct Elem {
    name: String,
    count: usize,
    props: Vec<(String, Prop)>,
}

/// Decodes one value of type `ty` at the start of `b` (which holds at least `ty.size()` bytes).
#[inline]
fn get(ty: Ty, be: bool, b: &[u8]) -> f64 {
    if be {
        let s = ty.size();
        let mut t = [0u8; 8];
        if let Some(src) = b.get(..s) {
            t[..s].copy_from_slice(src);
        }
        t[..s].reverse();
        ty.get_le(&t)
    } else {
        ty.get_le(b)
    }
}

fn header_fail(e: std::io::Error) -> Fail {
    let msg = e.to_string();
    // ply-rs says "Line N: message\n\tString: 'line'\n\tError: ...".
    let line = msg
        .strip_prefix("Line ")
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.trim().parse::<usize>().ok());
    let first = msg.split('\n').next().unwrap_or("");
    let what = first.split_once(": ").map_or("", |(_, w)| w);
    let text = msg.split("String: '").nth(1).map(|r| {
        r.split("'\n")
            .next()
            .unwrap_or(r)
            .trim_end_matches('\'')
            .trim()
            .to_string()
    });
    match (line, text) {
        (Some(n), Some(t)) if t.is_empty() => {
            Fail::at_line(n, "bad PLY header: the file ends before end_header")
        }
        (Some(n), Some(t)) => Fail::at_line(
            n,
            format!(
                "bad PLY header: {} (found '{}')",
                what.trim_end_matches('.'),
                show(t.as_bytes())
            ),
        ),
        _ if e.kind() == std::io::ErrorKind::InvalidData => {
            Fail::bad("not a PLY file: the header is not text")
        }
        _ => Fail::bad(format!(
            "bad PLY header: {}",
            msg.split_whitespace().collect::<Vec<_>>().join(" ")
        )),
    }
}

/// What the header says about the points.
struct Layout {
    elems: Vec<Elem>,
    vi: usize,
    xyz: [usize; 3],
    attrs: Attrs,
    pos_ty: Ty,
    grid: Option<(usize, usize)>,
    be: bool,
    ascii: bool,
}

fn layout(header: &ply_rs::ply::Header) -> PResult<Layout> {
    let elems: Vec<Elem> = header
        .elements
        .iter()
        .map(|(_, e)| Elem {
            name: e.name.clone(),
            count: e.count,
            props: e
                .properties
                .iter()
                .map(|(_, p)| {
                    let pt = match &p.data_type {
                        PropertyType::Scalar(s) => Prop::Scalar(ty_of(s)),
                        PropertyType::List(c, v) => Prop::List(ty_of(c), ty_of(v)),
                    };
                    (p.name.clone(), pt)
                })
                .collect(),
        })
        .collect();
    let has = |e: &Elem, n: &str| e.props.iter().any(|(p, _)| p == n);
    let vi = elems
        .iter()
        .position(|e| e.name == "vertex")
        .or_else(|| elems.iter().position(|e| has(e, "x")))
        .ok_or_else(|| {
            let names: Vec<&str> = elems.iter().map(|e| e.name.as_str()).collect();
            if names.is_empty() {
                Fail::bad("PLY file has no vertex element (no element at all)")
            } else {
                Fail::bad(format!(
                    "PLY file has no vertex element (elements: {})",
                    names.join(", ")
                ))
            }
        })?;
    let v = &elems[vi];
    let mut xyz = [0usize; 3];
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        xyz[k] = v.props.iter().position(|(p, _)| p == c).ok_or_else(|| {
            let names: Vec<&str> = v.props.iter().map(|(p, _)| p.as_str()).collect();
            Fail::bad(format!(
                "PLY element '{}' has no {c} property (properties: {})",
                v.name,
                names.join(" ")
            ))
        })?;
        if let Prop::List(..) = v.props[xyz[k]].1 {
            return Err(Fail::bad(format!("PLY property {c} is a list")));
        }
    }
    let sty = |i: usize| match v.props[i].1 {
        Prop::Scalar(t) => t,
        Prop::List(_, t) => t,
    };
    let xyz_ty = [sty(xyz[0]), sty(xyz[1]), sty(xyz[2])];
    let pos_ty = if xyz_ty[0] == xyz_ty[1] && xyz_ty[1] == xyz_ty[2] {
        xyz_ty[0]
    } else {
        Ty::F64
    };
    // Attributes: every scalar vertex property other than x, y, z (lists are skipped).
    let mut attrs = Attrs::default();
    for (i, (name, p)) in v.props.iter().enumerate() {
        if let Prop::Scalar(t) = p {
            if !xyz.contains(&i) {
                attrs.push_field(name.clone(), *t);
            }
        }
    }
    // Stanford range images: `obj_info num_cols W` / `num_rows H` with a range_grid element.
    let mut grid = None;
    if elems.iter().any(|e| e.name == "range_grid") {
        let info = |key: &str| {
            header.obj_infos.iter().find_map(|o| {
                let mut it = o.split_whitespace();
                (it.next() == Some(key)).then(|| it.next()?.parse::<usize>().ok())?
            })
        };
        if let (Some(w), Some(h)) = (info("num_cols"), info("num_rows")) {
            grid = Some((w, h));
        }
    }
    Ok(Layout {
        elems,
        vi,
        xyz,
        attrs,
        pos_ty,
        grid,
        be: matches!(header.encoding, Encoding::BinaryBigEndian),
        ascii: matches!(header.encoding, Encoding::Ascii),
    })
}

fn finish(lay: Layout, positions: Vec<[f64; 3]>, data: Vec<u8>) -> Cloud {
    let mut attrs = lay.attrs;
    attrs.data = data;
    let mut cloud = Cloud::new(Format::Ply, positions, attrs, lay.pos_ty);
    cloud.grid = lay.grid;
    cloud
}

/// Rejects header numbers that ply-rs 0.1.3 would panic on (it unwraps integer parses). Its
/// grammar parses an integer as the longest run of digits where one may start (the version
/// numbers of the `format` line, the count of an `element` line) and unwraps `u64` parsing
/// before it checks what follows, so `format ascii 1.000000000000000000001x` panics as well:
/// the leading digit run of every `.`-separated part of every token of the `format` and
/// `element` lines must fit in a u64. `header` is the file's beginning (the header and possibly
/// more); scanning stops at `end_header`. Stricter than ply-rs (it may reject a line ply-rs
/// would have rejected anyway for another reason), never more lenient.
fn precheck_header(header: &[u8]) -> PResult<()> {
    for (i, line) in header.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(line);
        let line = line.trim();
        if line == "end_header" {
            break;
        }
        if !(line.starts_with("element") || line.starts_with("format")) {
            continue;
        }
        for tok in line.split_whitespace().skip(1) {
            for part in tok.split('.') {
                let digits = part.bytes().take_while(u8::is_ascii_digit).count();
                if digits > 0 && part[..digits].parse::<u64>().is_err() {
                    return Err(Fail::at_line(
                        i + 1,
                        format!("PLY header number {tok} is out of range"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `ply-rs`'s `read_header`, behind [`precheck_header`] and, for what the check may not foresee
/// (or a header longer than the part of a stream it sees), a `catch_unwind`.
fn read_header<R: BufRead>(r: &mut R) -> PResult<ply_rs::ply::Header> {
    let parser = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new();
    crate::guarded("PLY header", || parser.read_header(r).map_err(header_fail))
}

/// Reads a PLY file held in memory (ASCII, binary little or big endian).
pub(crate) fn read_ply(bytes: &[u8]) -> PResult<Cloud> {
    // The whole file is in memory: the check runs up to `end_header`, however far that is.
    precheck_header(bytes)?;
    let mut cursor: &[u8] = bytes;
    let header = read_header(&mut cursor)?;
    let body_start = bytes.len() - cursor.len();
    let header_lines = bytes[..body_start].iter().filter(|&&b| b == b'\n').count();
    let lay = layout(&header)?;
    let body = &bytes[body_start..];
    let (positions, data) = if lay.ascii {
        read_ascii(body, header_lines + 1, &lay.elems, lay.vi, lay.xyz, &lay.attrs)?
    } else {
        let (mut positions, mut data) = (Vec::new(), Vec::new());
        let (elems, attrs) = (&lay.elems, &lay.attrs);
        read_binary_into(
            body,
            body_start,
            elems,
            lay.vi,
            lay.xyz,
            attrs,
            lay.be,
            &mut positions,
            &mut data,
        )?;
        (positions, data)
    };
    Ok(finish(lay, positions, data))
}

/// Streams a binary PLY whose elements up to the vertex one have fixed-size records, without
/// holding the file in memory. `Ok(None)` when the file needs the in-memory reader (ASCII, list
/// properties before or in the vertex element).
pub(crate) fn read_ply_stream<R: BufRead + Seek>(r: &mut R, file_len: u64) -> PResult<Option<Cloud>> {
    {
        use std::io::Read;
        let start = r
            .stream_position()
            .map_err(|e| Fail::bad(format!("cannot read: {e}")))?;
        // The header's lines, up to the first MiB (a longer header is left to `read_header`'s
        // catch_unwind).
        let mut head = Vec::new();
        let mut limited = (&mut *r).take(1 << 20);
        loop {
            let from = head.len();
            let got = limited
                .read_until(b'\n', &mut head)
                .map_err(|e| Fail::bad(format!("cannot read: {e}")))?;
            if got == 0 || head[from..].trim_ascii() == b"end_header" {
                break;
            }
        }
        precheck_header(&head)?;
        r.seek(std::io::SeekFrom::Start(start))
            .map_err(|e| Fail::bad(format!("cannot read: {e}")))?;
    }
    let header = read_header(r)?;
    let lay = layout(&header)?;
    if lay.ascii {
        return Ok(None);
    }
    let v = &lay.elems[lay.vi];
    let Some(stride) = fixed_stride(&v.props) else {
        return Ok(None);
    };
    let io = |e: std::io::Error| Fail::bad(format!("cannot read: {e}"));
    let body_start = r.stream_position().map_err(io)?;
    let mut skip = 0u64;
    for e in &lay.elems[..lay.vi] {
        let Some(s) = fixed_stride(&e.props) else {
            return Ok(None);
        };
        skip = (e.count as u64)
            .checked_mul(s as u64)
            .and_then(|b| b.checked_add(skip))
            .unwrap_or(u64::MAX);
    }
    let start = body_start.saturating_add(skip);
    if start > file_len {
        return Err(Fail::at_offset(
            file_len as usize,
            format!("binary PLY data is truncated (in the elements before {})", v.name),
        ));
    }
    let avail = file_len - start;
    let n = v.count;
    let need = (n as u64).checked_mul(stride as u64);
    if need.is_none_or(|b| b > avail) {
        let have = avail / stride as u64;
        return Err(Fail::at_offset(
            (start + have * stride as u64) as usize,
            format!(
                "binary PLY data is truncated: header says {n} vertices ({stride} bytes each) but only {have} complete vertices follow"
            ),
        ));
    }
    r.seek(std::io::SeekFrom::Start(start)).map_err(io)?;
    let mut positions = Vec::with_capacity(n);
    let mut data = Vec::with_capacity(n.saturating_mul(lay.attrs.stride));
    let chunk = ((1usize << 20) / stride).max(1);
    let mut buf = vec![0u8; chunk.min(n.max(1)) * stride];
    let mut done = 0usize;
    while done < n {
        let k = chunk.min(n - done);
        let b = &mut buf[..k * stride];
        r.read_exact(b).map_err(io)?;
        let e = Elem {
            name: v.name.clone(),
            count: k,
            props: v.props.clone(),
        };
        let off = (start as usize).saturating_add(done * stride);
        read_binary_into(
            b,
            off,
            &[e],
            0,
            lay.xyz,
            &lay.attrs,
            lay.be,
            &mut positions,
            &mut data,
        )?;
        done += k;
    }
    Ok(Some(finish(lay, positions, data)))
}

/// Whitespace tokenizer that counts lines.
struct Tokens<'a> {
    b: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        while let Some(&c) = self.b.get(self.pos) {
            if c == b'\n' {
                self.line += 1;
            } else if !c.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
        let s = self.pos;
        while let Some(&c) = self.b.get(self.pos) {
            if c.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
        (self.pos > s).then(|| &self.b[s..self.pos])
    }

    fn value(&mut self, what: &str) -> PResult<f64> {
        let line = self.line;
        let t = self
            .next()
            .ok_or_else(|| Fail::at_line(line, format!("data ends early (in {what})")))?;
        num(t).ok_or_else(|| Fail::at_line(self.line, format!("'{}' is not a number", show(t))))
    }

    fn count(&mut self, what: &str) -> PResult<usize> {
        let v = self.value(what)?;
        if v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 {
            Ok(v as usize)
        } else {
            Err(Fail::at_line(self.line, format!("bad list length {v} in {what}")))
        }
    }
}

type Body = (Vec<[f64; 3]>, Vec<u8>);

fn read_ascii(
    body: &[u8],
    first_line: usize,
    elems: &[Elem],
    vi: usize,
    xyz: [usize; 3],
    attrs: &Attrs,
) -> PResult<Body> {
    let mut t = Tokens {
        b: body,
        pos: 0,
        line: first_line,
    };
    for e in elems[..vi].iter().filter(|e| !e.props.is_empty()) {
        for _ in 0..e.count {
            for (_, p) in &e.props {
                match p {
                    Prop::Scalar(_) => {
                        t.value(&e.name)?;
                    }
                    Prop::List(..) => {
                        let n = t.count(&e.name)?;
                        for _ in 0..n {
                            t.value(&e.name)?;
                        }
                    }
                }
            }
        }
    }
    let v = &elems[vi];
    let cap = v.count.min(body.len() / 6 + 1);
    let mut positions = Vec::with_capacity(cap);
    let mut data = Vec::with_capacity(cap.saturating_mul(attrs.stride));
    for k in 0..v.count {
        let mut p = [0.0f64; 3];
        let mut fi = 0;
        for (i, (_, pr)) in v.props.iter().enumerate() {
            match pr {
                Prop::Scalar(ty) => {
                    let line = t.line;
                    let Some(tok) = t.next() else {
                        return Err(Fail::at_line(
                            line,
                            format!("header says {} vertices but the data ends after {k}", v.count),
                        ));
                    };
                    let x = num(tok)
                        .ok_or_else(|| Fail::at_line(t.line, format!("'{}' is not a number", show(tok))))?;
                    if let Some(c) = xyz.iter().position(|&j| j == i) {
                        p[c] = ty.round(x);
                    } else {
                        let f = &attrs.fields[fi];
                        f.ty.put_le(x, &mut data);
                        fi += 1;
                    }
                }
                Prop::List(..) => {
                    let n = t.count(&v.name)?;
                    for _ in 0..n {
                        t.value(&v.name)?;
                    }
                }
            }
        }
        positions.push(p);
    }
    Ok((positions, data))
}

/// Size of one record of an element with list properties starting at `b`, or an error.
fn list_record_size(b: &[u8], props: &[(String, Prop)], be: bool) -> Option<usize> {
    let mut o = 0usize;
    for (_, p) in props {
        match p {
            Prop::Scalar(t) => o = o.checked_add(t.size())?,
            Prop::List(c, t) => {
                let cb = b.get(o..o.checked_add(c.size())?)?;
                let n = get(*c, be, cb);
                if !(0.0..=u32::MAX as f64).contains(&n) {
                    return None;
                }
                o = o
                    .checked_add(c.size())?
                    .checked_add((n as usize).checked_mul(t.size())?)?;
            }
        }
        if o > b.len() {
            return None;
        }
    }
    Some(o)
}

fn fixed_stride(props: &[(String, Prop)]) -> Option<usize> {
    props.iter().try_fold(0usize, |acc, (_, p)| match p {
        Prop::Scalar(t) => Some(acc + t.size()),
        Prop::List(..) => None,
    })
}

/// Decodes the binary body's vertex element, appending to `positions` and `data` (the
/// streaming reader's chunks go straight into the cloud's arrays).
#[allow(clippy::too_many_arguments)]
fn read_binary_into(
    body: &[u8],
    body_start: usize,
    elems: &[Elem],
    vi: usize,
    xyz: [usize; 3],
    attrs: &Attrs,
    be: bool,
    positions: &mut Vec<[f64; 3]>,
    data: &mut Vec<u8>,
) -> PResult<()> {
    let truncated = |pos: usize, what: &str| {
        Fail::at_offset(
            body_start + pos,
            format!("binary PLY data is truncated (in element {what})"),
        )
    };
    let mut pos = 0usize;
    for e in &elems[..vi] {
        if let Some(stride) = fixed_stride(&e.props) {
            let need = e
                .count
                .checked_mul(stride)
                .filter(|&n| n <= body.len() - pos)
                .ok_or_else(|| truncated(pos, &e.name))?;
            pos += need;
        } else {
            for _ in 0..e.count {
                let n =
                    list_record_size(&body[pos..], &e.props, be).ok_or_else(|| truncated(pos, &e.name))?;
                pos += n;
            }
        }
    }
    let v = &elems[vi];
    // Offsets of every scalar property inside a record (fixed-stride case).
    let mut offs = Vec::with_capacity(v.props.len());
    let mut o = 0usize;
    for (_, p) in &v.props {
        offs.push(o);
        if let Prop::Scalar(t) = p {
            o += t.size();
        }
    }
    let tys: Vec<Ty> = v
        .props
        .iter()
        .map(|(_, p)| match p {
            Prop::Scalar(t) => *t,
            Prop::List(_, t) => *t,
        })
        .collect();
    let xt = [tys[xyz[0]], tys[xyz[1]], tys[xyz[2]]];
    if let Some(stride) = fixed_stride(&v.props) {
        let avail = body.len() - pos;
        let need = v.count.checked_mul(stride);
        if need.is_none_or(|n| n > avail) {
            let have = avail.checked_div(stride).unwrap_or(0);
            return Err(Fail::at_offset(
                body_start + pos + have * stride,
                format!(
                    "binary PLY data is truncated: header says {} vertices ({} bytes each) but only {} complete vertices follow",
                    v.count, stride, have
                ),
            ));
        }
        let n = v.count;
        let data_bytes = &body[pos..pos + n * stride];
        positions.reserve(n);
        let xo = [offs[xyz[0]], offs[xyz[1]], offs[xyz[2]]];
        if stride == 0 {
            positions.resize(positions.len() + n, [0.0; 3]);
        } else if !be && xt == [Ty::F32; 3] && xo == [0, 4, 8] {
            for rec in data_bytes.chunks_exact(stride) {
                let f = |k: usize| f32::from_le_bytes([rec[k], rec[k + 1], rec[k + 2], rec[k + 3]]) as f64;
                positions.push([f(0), f(4), f(8)]);
            }
        } else if !be && xt == [Ty::F64; 3] && xo == [0, 8, 16] {
            for rec in data_bytes.chunks_exact(stride) {
                let f = |k: usize| {
                    let mut a = [0u8; 8];
                    a.copy_from_slice(&rec[k..k + 8]);
                    f64::from_le_bytes(a)
                };
                positions.push([f(0), f(8), f(16)]);
            }
        } else {
            for rec in data_bytes.chunks_exact(stride) {
                positions.push([
                    get(xt[0], be, &rec[xo[0]..]),
                    get(xt[1], be, &rec[xo[1]..]),
                    get(xt[2], be, &rec[xo[2]..]),
                ]);
            }
        }
        // Attribute bytes: copy runs of adjacent non-xyz properties (little endian) or swap
        // each value (big endian).
        data.reserve(n * attrs.stride);
        if attrs.stride > 0 {
            let mut segs: Vec<(usize, usize)> = Vec::new();
            let mut swaps: Vec<(usize, usize)> = Vec::new();
            for (i, t) in tys.iter().enumerate() {
                if xyz.contains(&i) {
                    continue;
                }
                swaps.push((offs[i], t.size()));
                match segs.last_mut() {
                    Some((s, l)) if *s + *l == offs[i] => *l += t.size(),
                    _ => segs.push((offs[i], t.size())),
                }
            }
            if be {
                for rec in data_bytes.chunks_exact(stride) {
                    for &(s, l) in &swaps {
                        let at = data.len();
                        data.extend_from_slice(&rec[s..s + l]);
                        data[at..].reverse();
                    }
                }
            } else if let [(s, l)] = segs[..] {
                for rec in data_bytes.chunks_exact(stride) {
                    data.extend_from_slice(&rec[s..s + l]);
                }
            } else {
                for rec in data_bytes.chunks_exact(stride) {
                    for &(s, l) in &segs {
                        data.extend_from_slice(&rec[s..s + l]);
                    }
                }
            }
        }
        Ok(())
    } else {
        // Vertex element with list properties: walk every record.
        let cap = v.count.min((body.len() - pos) / 4 + 1);
        positions.reserve(cap);
        data.reserve(cap.saturating_mul(attrs.stride));
        for _ in 0..v.count {
            let rec = &body[pos..];
            let size = list_record_size(rec, &v.props, be).ok_or_else(|| truncated(pos, &v.name))?;
            let mut o = 0usize;
            let mut p = [0.0; 3];
            for (i, (_, pr)) in v.props.iter().enumerate() {
                match pr {
                    Prop::Scalar(t) => {
                        let x = get(*t, be, &rec[o..]);
                        if let Some(c) = xyz.iter().position(|&j| j == i) {
                            p[c] = x;
                        } else {
                            let at = data.len();
                            data.extend_from_slice(&rec[o..o + t.size()]);
                            if be {
                                data[at..].reverse();
                            }
                        }
                        o += t.size();
                    }
                    Prop::List(c, t) => {
                        let len = get(*c, be, &rec[o..]) as usize;
                        o += c.size() + len * t.size();
                    }
                }
            }
            positions.push(p);
            pos += size;
        }
        Ok(())
    }
}
