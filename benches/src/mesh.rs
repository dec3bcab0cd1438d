//! A small triangle-mesh loader for the accuracy benchmarks.
//!
//! Formats: PLY (ASCII or binary, through `ply-rs`; faces from a `face` element's
//! `vertex_indices`/`vertex_index` list or from a `tristrips` element), OBJ (`v` and `f` lines,
//! `a/b/c` references and negative indices), OFF. A trailing `.gz` is decompressed with `flate2`.
//! Polygons are fan-triangulated.
//!
//! [`Mesh::cleaned`] turns a file's mesh into the point cloud the benchmarks use: exact duplicate
//! vertices are welded into one (a point set has no use for two copies of a point, and HPR can
//! report only one of them), vertices referenced by no triangle are dropped (they are not on the
//! surface, so "visible" is undefined for them), and triangles that become degenerate after
//! welding (two equal corners) are dropped.

use pitsil_core::DVec3;
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// A triangle mesh: vertex positions and triangles as vertex-index triples.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_core::DVec3;
/// // A tetrahedron.
/// let m = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
/// };
/// assert_eq!(m.bbox(), (DVec3::ZERO, DVec3::ONE));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<DVec3>,
    /// Triangles (indices into `vertices`).
    pub triangles: Vec<[u32; 3]>,
}

/// What [`Mesh::cleaned`] removed.
///
/// ```
/// let s = pitsil_benches::mesh::CleanStats::default();
/// assert_eq!(s.welded + s.unreferenced + s.degenerate_triangles, 0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CleanStats {
    /// Vertices merged into an earlier exact duplicate.
    pub welded: usize,
    /// Vertices referenced by no triangle (after welding).
    pub unreferenced: usize,
    /// Triangles dropped because two of their corners became the same vertex.
    pub degenerate_triangles: usize,
}

impl Mesh {
    /// Axis-aligned bounding box `(min, max)` of the vertices.
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_core::DVec3;
    /// // A tetrahedron.
    /// let m = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
    ///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    /// };
    /// assert_eq!(m.bbox(), (DVec3::ZERO, DVec3::ONE));
    /// ```
    pub fn bbox(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for &v in &self.vertices {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo, hi)
    }

    /// Area-weighted vertex normals (unit length; zero for isolated vertices), oriented by the
    /// face winding and flipped as a whole when the enclosed signed volume is negative (so they
    /// point outward on a consistently wound closed mesh, whichever winding the file uses).
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_core::DVec3;
    /// // A tetrahedron.
    /// let m = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
    ///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    /// };
    /// let n = m.vertex_normals();
    /// // Outward: the corner at the origin points towards −(1, 1, 1).
    /// assert!(n[0].dot(DVec3::ONE) < 0.0 && (n[0].length() - 1.0).abs() < 1e-12);
    /// ```
    pub fn vertex_normals(&self) -> Vec<DVec3> {
        let mut n = vec![DVec3::ZERO; self.vertices.len()];
        let mut volume = 0.0;
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            let f = (b - a).cross(c - a);
            volume += a.dot(b.cross(c));
            for &i in t {
                n[i as usize] += f;
            }
        }
        let sign = if volume < 0.0 { -1.0 } else { 1.0 };
        n.iter().map(|v| v.normalize_or_zero() * sign).collect()
    }

    /// The umbrella operator at each vertex: mean of its triangle neighbours (each triangle
    /// contributes its two other corners) minus the vertex. Its component along the outward
    /// normal is negative on convex and positive on concave surface.
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_core::DVec3;
    /// // A tetrahedron.
    /// let m = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
    ///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    /// };
    /// let (u, n) = (m.umbrella(), m.vertex_normals());
    /// // Convex corners: the umbrella points inward.
    /// assert!((0..4).all(|i| u[i].dot(n[i]) < 0.0));
    /// ```
    pub fn umbrella(&self) -> Vec<DVec3> {
        let mut sum = vec![DVec3::ZERO; self.vertices.len()];
        let mut cnt = vec![0u32; self.vertices.len()];
        for t in &self.triangles {
            for k in 0..3 {
                let i = t[k] as usize;
                sum[i] += self.vertices[t[(k + 1) % 3] as usize] + self.vertices[t[(k + 2) % 3] as usize];
                cnt[i] += 2;
            }
        }
        sum.iter()
            .zip(&cnt)
            .zip(&self.vertices)
            .map(|((&s, &c), &v)| if c > 0 { s / c as f64 - v } else { DVec3::ZERO })
            .collect()
    }

    /// Welds exact duplicate vertices, drops unreferenced vertices and degenerate triangles.
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_core::DVec3;
    /// // Vertex 3 duplicates vertex 0; vertex 4 is referenced by no triangle.
    /// let m = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ZERO, DVec3::Z],
    ///     triangles: vec![[0, 1, 2], [3, 2, 1]],
    /// };
    /// let (clean, stats) = m.cleaned();
    /// assert_eq!(clean.vertices.len(), 3);
    /// assert_eq!((stats.welded, stats.unreferenced), (1, 1));
    /// ```
    pub fn cleaned(&self) -> (Mesh, CleanStats) {
        let mut stats = CleanStats::default();
        // Weld: first occurrence of each exact position (bit pattern, with -0 == 0) wins.
        let key = |v: DVec3| {
            let k = |x: f64| if x == 0.0 { 0u64 } else { x.to_bits() };
            (k(v.x), k(v.y), k(v.z))
        };
        let mut first: HashMap<(u64, u64, u64), u32> = HashMap::with_capacity(self.vertices.len());
        let mut weld = Vec::with_capacity(self.vertices.len());
        for (i, &v) in self.vertices.iter().enumerate() {
            let w = *first.entry(key(v)).or_insert(i as u32);
            if w != i as u32 {
                stats.welded += 1;
            }
            weld.push(w);
        }
        let mut tris = Vec::with_capacity(self.triangles.len());
        for t in &self.triangles {
            let t = [weld[t[0] as usize], weld[t[1] as usize], weld[t[2] as usize]];
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                stats.degenerate_triangles += 1;
            } else {
                tris.push(t);
            }
        }
        let mut used = vec![false; self.vertices.len()];
        for t in &tris {
            for &i in t {
                used[i as usize] = true;
            }
        }
        let mut remap = vec![u32::MAX; self.vertices.len()];
        let mut vertices = Vec::new();
        for (i, &v) in self.vertices.iter().enumerate() {
            if used[i] {
                remap[i] = vertices.len() as u32;
                vertices.push(v);
            } else if weld[i] == i as u32 {
                stats.unreferenced += 1;
            }
        }
        for t in &mut tris {
            for i in t.iter_mut() {
                *i = remap[*i as usize];
            }
        }
        (
            Mesh {
                vertices,
                triangles: tris,
            },
            stats,
        )
    }
}

/// Loads a mesh from `path` (format from the extension; `.gz` is decompressed first).
///
/// ```
/// let path = std::env::temp_dir().join(format!("pitsil-load-{}.off", std::process::id()));
/// std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
/// let m = pitsil_benches::mesh::load(&path).unwrap();
/// assert_eq!((m.vertices.len(), m.triangles.len()), (3, 1));
/// std::fs::remove_file(&path).unwrap();
/// assert!(pitsil_benches::mesh::load(std::path::Path::new("missing.off")).is_err());
/// ```
pub fn load(path: &Path) -> Result<Mesh, String> {
    let name = path
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (stem, reader): (&str, Box<dyn Read>) = match name.strip_suffix(".gz") {
        Some(s) => (s, Box::new(flate2::read::GzDecoder::new(file))),
        None => (name.as_str(), Box::new(file)),
    };
    let mut reader = BufReader::with_capacity(1 << 20, reader);
    let mesh = if stem.ends_with(".ply") {
        load_ply(&mut reader)
    } else if stem.ends_with(".obj") {
        load_obj(&mut reader)
    } else if stem.ends_with(".off") {
        load_off(&mut reader)
    } else {
        Err("unknown mesh format (want .ply, .obj or .off, optionally .gz)".to_string())
    }
    .map_err(|e| format!("{}: {e}", path.display()))?;
    check_indices(&mesh).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(mesh)
}

fn check_indices(mesh: &Mesh) -> Result<(), String> {
    let n = mesh.vertices.len() as u32;
    match mesh.triangles.iter().flatten().find(|&&i| i >= n) {
        Some(i) => Err(format!("face index {i} out of range ({n} vertices)")),
        None => Ok(()),
    }
}

/// Fan-triangulates a polygon onto `out`.
fn push_fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 2..poly.len() {
        out.push([poly[0], poly[k - 1], poly[k]]);
    }
}

fn scalar_f64(p: &ply_rs::ply::Property) -> Option<f64> {
    use ply_rs::ply::Property as P;
    Some(match *p {
        P::Char(x) => x as f64,
        P::UChar(x) => x as f64,
        P::Short(x) => x as f64,
        P::UShort(x) => x as f64,
        P::Int(x) => x as f64,
        P::UInt(x) => x as f64,
        P::Float(x) => x as f64,
        P::Double(x) => x,
        _ => return None,
    })
}

fn list_i64(p: &ply_rs::ply::Property) -> Option<Vec<i64>> {
    use ply_rs::ply::Property as P;
    Some(match p {
        P::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        P::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        P::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        P::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        P::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        P::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

fn load_ply(reader: &mut impl BufRead) -> Result<Mesh, String> {
    use ply_rs::parser::Parser;
    use ply_rs::ply::DefaultElement;
    let ply = Parser::<DefaultElement>::new()
        .read_ply(reader)
        .map_err(|e| format!("PLY parse error: {e}"))?;
    let verts = ply.payload.get("vertex").ok_or("PLY has no vertex element")?;
    let mut mesh = Mesh::default();
    for (i, v) in verts.iter().enumerate() {
        let c = |k: &str| v.get(k).and_then(scalar_f64);
        match (c("x"), c("y"), c("z")) {
            (Some(x), Some(y), Some(z)) => mesh.vertices.push(DVec3::new(x, y, z)),
            _ => return Err(format!("vertex {i} lacks x, y or z")),
        }
    }
    let list = |e: &DefaultElement| {
        e.get("vertex_indices")
            .or_else(|| e.get("vertex_index"))
            .and_then(list_i64)
    };
    if let Some(faces) = ply.payload.get("face") {
        for (i, f) in faces.iter().enumerate() {
            let idx = list(f).ok_or_else(|| format!("face {i} has no vertex index list"))?;
            if idx.iter().any(|&k| k < 0) {
                return Err(format!("face {i} has a negative index"));
            }
            let poly: Vec<u32> = idx.iter().map(|&k| k as u32).collect();
            push_fan(&poly, &mut mesh.triangles);
        }
    }
    if let Some(strips) = ply.payload.get("tristrips") {
        for (i, s) in strips.iter().enumerate() {
            let idx = list(s).ok_or_else(|| format!("tristrip {i} has no vertex index list"))?;
            // -1 restarts the strip; consecutive triples form triangles (winding is irrelevant here).
            for run in idx.split(|&k| k < 0) {
                for w in run.windows(3) {
                    mesh.triangles.push([w[0] as u32, w[1] as u32, w[2] as u32]);
                }
            }
        }
    }
    if mesh.triangles.is_empty() {
        return Err("PLY has no faces".into());
    }
    Ok(mesh)
}

fn parse_f64(s: Option<&str>, line: usize) -> Result<f64, String> {
    s.and_then(|t| t.parse::<f64>().ok())
        .ok_or_else(|| format!("line {line}: bad number"))
}

fn load_obj(reader: &mut impl BufRead) -> Result<Mesh, String> {
    let mut mesh = Mesh::default();
    let mut poly = Vec::new();
    for (ln, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let x = parse_f64(it.next(), ln + 1)?;
                let y = parse_f64(it.next(), ln + 1)?;
                let z = parse_f64(it.next(), ln + 1)?;
                mesh.vertices.push(DVec3::new(x, y, z));
            }
            Some("f") => {
                poly.clear();
                for tok in it {
                    let head = tok.split('/').next().unwrap_or("");
                    let k: i64 = head
                        .parse()
                        .map_err(|_| format!("line {}: bad face index {tok:?}", ln + 1))?;
                    let n = mesh.vertices.len() as i64;
                    let idx = if k < 0 { n + k } else { k - 1 };
                    if idx < 0 {
                        return Err(format!("line {}: face index {k} out of range", ln + 1));
                    }
                    poly.push(idx as u32);
                }
                push_fan(&poly, &mut mesh.triangles);
            }
            _ => {}
        }
    }
    Ok(mesh)
}

fn load_off(reader: &mut impl BufRead) -> Result<Mesh, String> {
    let mut text = String::new();
    reader.read_to_string(&mut text).map_err(|e| e.to_string())?;
    // Strip comments, then read whitespace-separated tokens.
    let mut tokens = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(|l| l.split_whitespace());
    let magic = tokens.next().ok_or("empty OFF file")?;
    let first = if magic == "OFF" {
        tokens.next()
    } else if let Some(rest) = magic.strip_prefix("OFF") {
        Some(rest)
    } else {
        return Err("not an OFF file".into());
    };
    let num = |t: Option<&str>| -> Result<usize, String> {
        t.and_then(|s| s.parse().ok())
            .ok_or_else(|| "bad OFF count".to_string())
    };
    let nv = num(first)?;
    let nf = num(tokens.next())?;
    let _ne = num(tokens.next())?;
    let mut mesh = Mesh::default();
    mesh.vertices.reserve(nv);
    let real = |t: Option<&str>| -> Result<f64, String> {
        t.and_then(|s| s.parse().ok())
            .ok_or_else(|| "bad OFF coordinate".to_string())
    };
    for _ in 0..nv {
        let x = real(tokens.next())?;
        let y = real(tokens.next())?;
        let z = real(tokens.next())?;
        mesh.vertices.push(DVec3::new(x, y, z));
    }
    let mut poly = Vec::new();
    for f in 0..nf {
        let k: usize = tokens
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| format!("bad OFF face {f}"))?;
        poly.clear();
        for _ in 0..k {
            let i: u32 = tokens
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| format!("bad OFF face {f}"))?;
            poly.push(i);
        }
        push_fan(&poly, &mut mesh.triangles);
        // Optional per-face colour values would follow on the same line; OFF files here have none.
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_and_obj_parse_and_clean() {
        let off = "OFF\n# comment\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 0\n9 9 9\n3 0 1 2\n3 3 1 2\n";
        let m = load_off(&mut off.as_bytes()).unwrap();
        assert_eq!(m.vertices.len(), 5);
        assert_eq!(m.triangles.len(), 2);
        let (c, s) = m.cleaned();
        assert_eq!(c.vertices.len(), 3);
        assert_eq!(s.welded, 1);
        assert_eq!(s.unreferenced, 1);
        assert_eq!(c.triangles, vec![[0, 1, 2], [0, 1, 2]]);

        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\nf -4 -3 -1\n";
        let m = load_obj(&mut obj.as_bytes()).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]);
    }

    #[test]
    fn ply_ascii_with_faces() {
        let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
                   property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
                   0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        let m = load_ply(&mut ply.as_bytes()).unwrap();
        assert_eq!(m.vertices.len(), 4);
        assert!(m.vertex_normals().iter().all(|n| (n.z.abs() - 1.0).abs() < 1e-12));
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }
}
