//! A cloud's summary (`pitsil info`): human-readable lines and one JSON object.

use crate::{Format, Scan};
use std::fmt;

/// A summary of a [`Cloud`](crate::Cloud): `Display` gives several human-readable lines,
/// [`Info::to_json`] one JSON object.
///
/// ```
/// use pitsil_io::{Cloud, Format};
/// let info = Cloud::from_positions(Format::Xyz, vec![[0.0; 3], [1.0, 2.0, 3.0]]).info();
/// assert_eq!(info.bbox, Some(([0.0; 3], [1.0, 2.0, 3.0])));
/// assert!(info.to_string().contains("points:     2 (2 finite, 0 invalid)"), "{info}");
/// ```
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
    /// Viewpoint given by the file ([`Cloud::viewpoint`](crate::Cloud::viewpoint)).
    pub viewpoint: Option<[f64; 3]>,
    /// The default up axis ([`Cloud::up`](crate::Cloud::up)).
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
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// let json = Cloud::from_positions(Format::Ply, vec![[0.0; 3]]).info().to_json();
    /// assert!(json.starts_with("{\"format\":\"ply\",\"points\":1,"), "{json}");
    /// assert!(json.contains("\"up\":\"y\""), "{json}");
    /// ```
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
