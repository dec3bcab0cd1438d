//! Text formats: XYZ/TXT/CSV, PTS, OBJ, OFF and PTX.

use crate::attributes::{Attrs, Ty};
use crate::cloud::{Cloud, Scan};
use crate::error::{Fail, PResult};
use crate::Format;

/// Lines of a text buffer with their 1-based numbers, `\r` stripped.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    bytes.split(|&b| b == b'\n').enumerate().map(|(i, l)| {
        let l = l.strip_suffix(b"\r").unwrap_or(l);
        (i + 1, l)
    })
}

#[inline]
fn is_sep(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b',' | b';' | b'\r' | b'\x0c' | b'\x0b')
}

/// Splits a line on whitespace, commas and semicolons into `out` (cleared first).
#[inline]
pub(crate) fn split_into<'a>(line: &'a [u8], out: &mut Vec<&'a [u8]>) {
    out.clear();
    out.extend(line.split(|&b| is_sep(b)).filter(|t| !t.is_empty()));
}

/// Parses a number token.
#[inline]
pub(crate) fn num(tok: &[u8]) -> Option<f64> {
    std::str::from_utf8(tok).ok()?.parse::<f64>().ok()
}

/// Text of a token, for messages.
pub(crate) fn show(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(tok);
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.into_owned()
    }
}

fn not_a_number(line: usize, tok: &[u8]) -> Fail {
    Fail::at_line(line, format!("'{}' is not a number", show(tok)))
}

fn trim_start(l: &[u8]) -> &[u8] {
    let k = l.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(l.len());
    &l[k..]
}

/// Default names of the non-x,y,z columns of a headerless XYZ/PTS file.
fn default_names(extra: usize, columns: &[Vec<f64>]) -> Vec<String> {
    let byte_like = |c: &Vec<f64>| c.iter().all(|v| v.fract() == 0.0 && (0.0..=255.0).contains(v));
    let named = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    match extra {
        1 => named(&["intensity"]),
        3 if columns.iter().all(byte_like) => named(&["red", "green", "blue"]),
        3 => named(&["nx", "ny", "nz"]),
        4 if columns.iter().skip(1).all(byte_like) => named(&["intensity", "red", "green", "blue"]),
        _ => (0..extra).map(|k| format!("field_{}", k + 3)).collect(),
    }
}

/// Reads XYZ/TXT/CSV (any of space, tab, comma, semicolon separators; optional header line of
/// names, also as a `#` or `//` comment line) and PTS (leading point-count line; several
/// count-prefixed blocks are accepted; a count that does not match the points is an error).
pub(crate) fn read_xyz(bytes: &[u8], pts: bool) -> PResult<Cloud> {
    let mut names: Option<Vec<String>> = None;
    let mut ncols: Option<usize> = None;
    let mut xyz_idx = [0usize, 1, 2];
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut extra_idx: Vec<usize> = Vec::new();
    let mut toks: Vec<&[u8]> = Vec::new();
    let mut vals: Vec<f64> = Vec::new();
    // PTS block bookkeeping: (count line, expected points, points read in block).
    let mut block: Option<(usize, usize, usize)> = None;
    let mut last_line = 0;
    for (ln, raw) in lines(bytes) {
        last_line = ln;
        let line = trim_start(raw);
        if line.is_empty() {
            continue;
        }
        let comment = line.strip_prefix(b"#").or_else(|| line.strip_prefix(b"//"));
        if let Some(rest) = comment {
            if ncols.is_none() && names.is_none() {
                split_into(rest, &mut toks);
                if toks.len() >= 3 && toks.iter().any(|t| num(t).is_none()) {
                    names = Some(toks.iter().map(|t| show(t)).collect());
                }
            }
            continue;
        }
        split_into(line, &mut toks);
        if toks.is_empty() {
            continue;
        }
        if pts && toks.len() == 1 {
            if let Some((cl, exp, got)) = block {
                if got != exp {
                    return Err(Fail::at_line(
                        ln,
                        format!("PTS count on line {cl} says {exp} points but {got} follow it"),
                    ));
                }
            }
            let count = std::str::from_utf8(toks[0])
                .ok()
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or_else(|| {
                    Fail::at_line(
                        ln,
                        format!("expected a PTS point count, found '{}'", show(toks[0])),
                    )
                })?;
            block = Some((ln, count, 0));
            continue;
        }
        if ncols.is_none() {
            if toks.iter().any(|t| num(t).is_none()) {
                if names.is_some() || !positions.is_empty() {
                    let bad = toks.iter().find(|t| num(t).is_none()).copied().unwrap_or(b"");
                    return Err(not_a_number(ln, bad));
                }
                names = Some(toks.iter().map(|t| show(t)).collect());
                continue;
            }
            let n = match &names {
                Some(nm) => nm.len(),
                None => toks.len(),
            };
            if n < 3 {
                return Err(Fail::at_line(
                    ln,
                    format!("need at least 3 columns (x y z), found {n}"),
                ));
            }
            if let Some(nm) = &names {
                let find = |c: &str| {
                    nm.iter().position(|s| {
                        let s = s.trim_start_matches("//").trim_start_matches('#');
                        s.eq_ignore_ascii_case(c)
                    })
                };
                match (find("x"), find("y"), find("z")) {
                    (Some(x), Some(y), Some(z)) => xyz_idx = [x, y, z],
                    _ => {
                        return Err(Fail::bad(format!(
                            "header names the columns {} but has no x, y and z",
                            nm.join(" ")
                        )))
                    }
                }
            }
            extra_idx = (0..n).filter(|k| !xyz_idx.contains(k)).collect();
            columns = vec![Vec::new(); extra_idx.len()];
            ncols = Some(n);
        }
        let n = ncols.unwrap_or(3);
        if toks.len() != n {
            return Err(Fail::at_line(
                ln,
                format!("expected {n} values, found {}", toks.len()),
            ));
        }
        vals.clear();
        for t in &toks {
            vals.push(num(t).ok_or_else(|| not_a_number(ln, t))?);
        }
        if let Some((cl, exp, got)) = &mut block {
            if *got == *exp {
                return Err(Fail::at_line(
                    ln,
                    format!(
                        "PTS count on line {cl} says {exp} points but more follow (point {} here)",
                        *exp + 1
                    ),
                ));
            }
            *got += 1;
        } else if pts {
            return Err(Fail::at_line(ln, "PTS file must start with a point count"));
        }
        positions.push([vals[xyz_idx[0]], vals[xyz_idx[1]], vals[xyz_idx[2]]]);
        for (c, &k) in columns.iter_mut().zip(&extra_idx) {
            c.push(vals[k]);
        }
    }
    if let Some((cl, exp, got)) = block {
        if got != exp {
            return Err(Fail::at_line(
                last_line,
                format!("PTS count on line {cl} says {exp} points but the file ends after {got}"),
            ));
        }
    }
    if ncols.is_none() && names.is_none() && !pts {
        return Err(Fail::bad("no point found"));
    }
    let col_names: Vec<String> = match &names {
        Some(nm) => extra_idx.iter().map(|&k| nm[k].clone()).collect(),
        None => default_names(extra_idx.len(), &columns),
    };
    let n = positions.len();
    let attrs = Attrs::from_columns(col_names, columns, n);
    let format = if pts { Format::Pts } else { Format::Xyz };
    Ok(Cloud::new(format, positions, attrs, Ty::F64))
}

/// Reads the vertices of a Wavefront OBJ (`v x y z [w]` or `v x y z r g b`).
pub(crate) fn read_obj(bytes: &[u8]) -> PResult<Cloud> {
    let mut positions = Vec::new();
    let mut colours: Vec<Vec<f64>> = vec![Vec::new(), Vec::new(), Vec::new()];
    let mut with_colour: Option<bool> = None;
    let mut toks = Vec::new();
    for (ln, raw) in lines(bytes) {
        let line = trim_start(raw);
        let Some(rest) = line.strip_prefix(b"v") else {
            continue;
        };
        if !rest.first().is_some_and(|b| b.is_ascii_whitespace()) {
            continue; // vn, vt, vp
        }
        split_into(rest, &mut toks);
        if toks.len() < 3 {
            return Err(Fail::at_line(
                ln,
                format!("vertex needs 3 coordinates, found {}", toks.len()),
            ));
        }
        let mut v = [0.0; 6];
        for (k, t) in toks.iter().take(6).enumerate() {
            v[k] = num(t).ok_or_else(|| not_a_number(ln, t))?;
        }
        let has = toks.len() >= 6;
        let wc = *with_colour.get_or_insert(has);
        if wc && !has {
            with_colour = Some(false);
            colours.iter_mut().for_each(Vec::clear);
        }
        if with_colour == Some(true) {
            for k in 0..3 {
                colours[k].push(v[3 + k]);
            }
        }
        positions.push([v[0], v[1], v[2]]);
    }
    if positions.is_empty() {
        return Err(Fail::bad("no vertex ('v' line) found"));
    }
    let n = positions.len();
    let attrs = if with_colour == Some(true) {
        let names = vec!["red".into(), "green".into(), "blue".into()];
        Attrs::from_columns(names, colours, n)
    } else {
        Attrs::default()
    };
    Ok(Cloud::new(Format::Obj, positions, attrs, Ty::F64))
}

/// Reads the vertices of an OFF file (OFF, COFF, NOFF, CNOFF, STOFF, ...; `#` comments).
pub(crate) fn read_off(bytes: &[u8]) -> PResult<Cloud> {
    let mut it = lines(bytes)
        .map(|(ln, l)| {
            let l = match l.iter().position(|&b| b == b'#') {
                Some(k) => &l[..k],
                None => l,
            };
            (ln, trim_start(l))
        })
        .filter(|(_, l)| !l.is_empty());
    let (ln, first) = it.next().ok_or_else(|| Fail::bad("empty OFF file"))?;
    let mut toks = Vec::new();
    split_into(first, &mut toks);
    let kw = show(toks.first().copied().unwrap_or(b""));
    let Some(flags) = kw.strip_suffix("OFF") else {
        return Err(Fail::at_line(
            ln,
            format!("not an OFF file: expected OFF, COFF, NOFF, ... but found '{kw}'"),
        ));
    };
    if flags.contains('4') || flags.contains('n') {
        return Err(Fail::at_line(
            ln,
            format!("{kw}: only 3D OFF files are supported"),
        ));
    }
    let has_tex = flags.contains("ST");
    let has_col = flags.contains('C');
    let has_nrm = flags.contains('N');
    let mut counts: Vec<usize> = Vec::new();
    let parse_counts = |toks: &[&[u8]], ln: usize, counts: &mut Vec<usize>| -> PResult<()> {
        for t in toks {
            let c = std::str::from_utf8(t)
                .ok()
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or_else(|| Fail::at_line(ln, format!("expected a vertex count, found '{}'", show(t))))?;
            counts.push(c);
        }
        Ok(())
    };
    parse_counts(&toks[1..], ln, &mut counts)?;
    let mut last = ln;
    while counts.is_empty() {
        let (ln, l) = it
            .next()
            .ok_or_else(|| Fail::at_line(last, "OFF header has no vertex count"))?;
        last = ln;
        split_into(l, &mut toks);
        parse_counts(&toks, ln, &mut counts)?;
    }
    let nv = counts[0];
    let mut positions = Vec::with_capacity(nv.min(bytes.len() / 6));
    let mut names: Vec<String> = Vec::new();
    if has_nrm {
        names.extend(["nx", "ny", "nz"].map(String::from));
    }
    if has_col {
        names.extend(["red", "green", "blue"].map(String::from));
    }
    let _ = has_tex;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for k in 0..nv {
        let (ln, l) = it.next().ok_or_else(|| {
            Fail::at_line(
                last,
                format!("OFF header says {nv} vertices but the file ends after {k}"),
            )
        })?;
        last = ln;
        split_into(l, &mut toks);
        if toks.len() < 3 + names.len() {
            return Err(Fail::at_line(
                ln,
                format!("vertex needs {} values, found {}", 3 + names.len(), toks.len()),
            ));
        }
        let mut p = [0.0; 3];
        for (j, t) in toks.iter().take(3).enumerate() {
            p[j] = num(t).ok_or_else(|| not_a_number(ln, t))?;
        }
        for (j, c) in columns.iter_mut().enumerate() {
            let t = toks[3 + j];
            c.push(num(t).ok_or_else(|| not_a_number(ln, t))?);
        }
        positions.push(p);
    }
    let attrs = Attrs::from_columns(names, columns, nv);
    Ok(Cloud::new(Format::Off, positions, attrs, Ty::F64))
}

/// Reads a Leica PTX file: one or more scans, each with its header (columns, rows, scanner
/// position, scanner axes, 4x4 row-vector transform) and `columns * rows` points
/// `x y z intensity [r g b]` in scanner coordinates. Points are transformed into the file frame;
/// `0 0 0` points are invalid and become NaN.
pub(crate) fn read_ptx(bytes: &[u8]) -> PResult<Cloud> {
    let mut it = lines(bytes)
        .map(|(ln, l)| (ln, trim_start(l)))
        .filter(|(_, l)| !l.is_empty());
    let mut toks = Vec::new();
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut intensity: Vec<f64> = Vec::new();
    let mut rgb: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    let mut with_rgb: Option<bool> = None;
    let mut scans: Vec<Scan> = Vec::new();
    let mut last = 0;
    while let Some((ln, l)) = it.next() {
        let si = scans.len() + 1;
        let mut header_vals =
            |want: usize, what: &str, first: Option<(usize, &[u8])>| -> PResult<(usize, Vec<f64>)> {
                let (ln, l) = match first {
                    Some(x) => x,
                    None => it.next().ok_or_else(|| {
                        Fail::at_line(last, format!("scan {si}: file ends inside the header ({what})"))
                    })?,
                };
                let mut toks: Vec<&[u8]> = Vec::new();
                split_into(l, &mut toks);
                if toks.len() < want {
                    return Err(Fail::at_line(
                        ln,
                        format!(
                            "scan {si}: expected {want} numbers ({what}), found {}",
                            toks.len()
                        ),
                    ));
                }
                let mut v = Vec::with_capacity(want);
                for t in toks.iter().take(want) {
                    v.push(num(t).ok_or_else(|| not_a_number(ln, t))?);
                }
                Ok((ln, v))
            };
        let as_count = |v: f64, ln: usize, what: &str| -> PResult<usize> {
            if v >= 0.0 && v.fract() == 0.0 && v < 1e15 {
                Ok(v as usize)
            } else {
                Err(Fail::at_line(ln, format!("scan {si}: bad {what} count {v}")))
            }
        };
        let (l1, c) = header_vals(1, "columns", Some((ln, l)))?;
        let cols = as_count(c[0], l1, "column")?;
        let (l2, r) = header_vals(1, "rows", None)?;
        let rows = as_count(r[0], l2, "row")?;
        let (_, _scanner) = header_vals(3, "scanner position", None)?;
        for _ in 0..3 {
            header_vals(3, "scanner axis", None)?;
        }
        let mut m = [[0.0f64; 4]; 4];
        let mut lm = 0;
        for row in &mut m {
            let (ln, v) = header_vals(4, "transform row", None)?;
            row.copy_from_slice(&v);
            lm = ln;
        }
        last = lm;
        let n = cols
            .checked_mul(rows)
            .ok_or_else(|| Fail::at_line(l1, format!("scan {si}: {cols} x {rows} points is too many")))?;
        let start = positions.len();
        positions.reserve(n.min(bytes.len() / 8));
        for k in 0..n {
            let (ln, l) = it.next().ok_or_else(|| {
                Fail::at_line(
                    last,
                    format!(
                        "scan {si}: header says {cols} x {rows} = {n} points but the file ends after {k}"
                    ),
                )
            })?;
            last = ln;
            split_into(l, &mut toks);
            if toks.len() < 3 {
                return Err(Fail::at_line(
                    ln,
                    format!(
                        "scan {si}: a point needs x y z [intensity [r g b]], found {} values",
                        toks.len()
                    ),
                ));
            }
            let mut v = [0.0f64; 7];
            for (j, t) in toks.iter().take(7).enumerate() {
                v[j] = num(t).ok_or_else(|| not_a_number(ln, t))?;
            }
            let wr = *with_rgb.get_or_insert(toks.len() >= 7);
            let p = if v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 {
                [f64::NAN; 3]
            } else {
                let mut q = [0.0; 3];
                for (j, qj) in q.iter_mut().enumerate() {
                    *qj = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j] + m[3][j];
                }
                q
            };
            positions.push(p);
            intensity.push(if toks.len() >= 4 { v[3] } else { 0.0 });
            if wr {
                for j in 0..3 {
                    rgb[j].push(if toks.len() >= 7 { v[4 + j] } else { 0.0 });
                }
            }
        }
        let mut rot = [[0.0; 3]; 3];
        for (i, row) in rot.iter_mut().enumerate() {
            for (j, r) in row.iter_mut().enumerate() {
                *r = m[j][i];
            }
        }
        scans.push(Scan {
            name: None,
            start,
            len: n,
            sensor: Some([m[3][0], m[3][1], m[3][2]]),
            rotation: Some(rot),
            grid: Some((cols, rows)),
        });
    }
    if scans.is_empty() {
        return Err(Fail::bad("no PTX scan found"));
    }
    let n = positions.len();
    let mut names = vec!["intensity".to_string()];
    let mut cols = vec![intensity];
    if with_rgb == Some(true) {
        names.extend(["red", "green", "blue"].map(String::from));
        cols.extend(rgb);
    }
    let attrs = Attrs::from_columns(names, cols, n);
    let mut cloud = Cloud::new(Format::Ptx, positions, attrs, Ty::F64);
    if scans.len() == 1 {
        cloud.grid = scans[0].grid;
    }
    cloud.scans = scans;
    Ok(cloud)
}
