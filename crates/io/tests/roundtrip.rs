//! Read, write a selection, read back: same positions and attributes.

mod common;

use pitsil_io::{read, write, Cloud, ExtraColumn, Format, ReadOptions, WriteOptions};
use std::path::Path;

fn all_attrs(c: &Cloud) -> Vec<(String, Vec<f64>)> {
    c.attribute_names()
        .into_iter()
        .map(|n| {
            let v = c.attribute_values(&n).unwrap();
            (n, v)
        })
        .collect()
}

fn pick<T: Clone>(v: &[T], sel: &[u32]) -> Vec<T> {
    sel.iter().map(|&i| v[i as usize].clone()).collect()
}

/// Writes `sel` of `c` to `out` with a label column and checks the read-back cloud.
fn check_roundtrip(c: &Cloud, out: &Path, opts: &WriteOptions, sel: &[u32]) -> Cloud {
    let labels: Vec<u8> = (0..c.len()).map(|i| (i % 7) as u8).collect();
    let extra = [ExtraColumn {
        name: "visible",
        values: &labels,
    }];
    write(out, c, sel, &extra, opts).unwrap();
    let back = read(out, &ReadOptions::default()).unwrap();
    assert!(
        common::same_positions(&back.positions, &pick(&c.positions, sel)),
        "{}",
        out.display()
    );
    for (name, vals) in all_attrs(c) {
        let got = back.attribute_values(&name).unwrap_or_else(|| {
            panic!(
                "{}: attribute {name} lost ({:?})",
                out.display(),
                back.attribute_names()
            )
        });
        assert_eq!(got, pick(&vals, sel), "{}: attribute {name}", out.display());
    }
    let vis = back.attribute_values("visible").expect("extra column");
    assert_eq!(
        vis,
        pick(&labels, sel).iter().map(|&v| v as f64).collect::<Vec<_>>()
    );
    back
}

fn every_third(n: usize) -> Vec<u32> {
    (0..n as u32).step_by(3).collect()
}

#[test]
fn ply_binary_le_and_ascii() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    for f in [
        "open3d_frag_115.ply",
        "cyberware_horse.ply",
        "extra/maxplanck.ply",
    ] {
        let c = read(&dir.join(f), &ReadOptions::default()).unwrap();
        let sel = every_third(c.len());
        let b = check_roundtrip(&c, &tmp.path().join("a.ply"), &WriteOptions::default(), &sel);
        assert_eq!(b.format, Format::Ply);
        let ascii = WriteOptions {
            format: None,
            ascii: true,
        };
        check_roundtrip(&c, &tmp.path().join("b.ply"), &ascii, &sel);
        let head = std::fs::read(tmp.path().join("b.ply")).unwrap();
        assert!(head.starts_with(b"ply\nformat ascii 1.0\n"));
        let head = std::fs::read(tmp.path().join("a.ply")).unwrap();
        assert!(head.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
    }
}

/// A big-endian PLY with many property types, built here.
fn big_endian_ply() -> Vec<u8> {
    let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty short s\nproperty float x\nproperty double y\nproperty int z\nproperty uchar red\nproperty list uchar int idx\nproperty ushort u\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    for i in 0..3i32 {
        b.extend_from_slice(&(-(i as i16) * 300).to_be_bytes());
        b.extend_from_slice(&(i as f32 * 0.5).to_be_bytes());
        b.extend_from_slice(&(i as f64 * 1e-3 + 7.0).to_be_bytes());
        b.extend_from_slice(&(i * 1000 - 5).to_be_bytes());
        b.push(200 + i as u8);
        b.push(2);
        b.extend_from_slice(&i.to_be_bytes());
        b.extend_from_slice(&(i + 1).to_be_bytes());
        b.extend_from_slice(&(60000 + i as u16).to_be_bytes());
    }
    b.push(3);
    for i in 0..3i32 {
        b.extend_from_slice(&i.to_be_bytes());
    }
    b
}

#[test]
fn ply_big_endian() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("be.ply");
    std::fs::write(&p, big_endian_ply()).unwrap();
    let c = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!(c.len(), 3);
    assert_eq!(c.positions[2], [1.0, 7.002, 1995.0]);
    assert_eq!(c.attribute_names(), ["s", "red", "u"]);
    assert_eq!(c.attribute_values("s").unwrap(), [0.0, -300.0, -600.0]);
    assert_eq!(c.attribute_values("u").unwrap(), [60000.0, 60001.0, 60002.0]);
    check_roundtrip(&c, &tmp.path().join("le.ply"), &WriteOptions::default(), &[2, 0]);
    let ascii = WriteOptions {
        format: None,
        ascii: true,
    };
    check_roundtrip(&c, &tmp.path().join("as.ply"), &ascii, &[0, 1, 2]);
    // A real big-endian file.
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let c = read(&dir.join("extra/nefertiti.ply"), &ReadOptions::default()).unwrap();
    check_roundtrip(
        &c,
        &tmp.path().join("n.ply"),
        &WriteOptions::default(),
        &every_third(c.len()),
    );
}

#[test]
fn xyz_and_csv() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let c = read(&dir.join("pmp_armadillo_low.xyz"), &ReadOptions::default()).unwrap();
    assert_eq!(c.attribute_names(), ["nx", "ny", "nz"]);
    let sel = every_third(c.len());
    check_roundtrip(&c, &tmp.path().join("a.csv"), &WriteOptions::default(), &sel);
    let first = std::fs::read_to_string(tmp.path().join("a.csv")).unwrap();
    assert!(first.starts_with("x,y,z,nx,ny,nz,visible\n"), "{}", &first[..60]);
    // Plain .xyz has no header: names come back as defaults, values the same.
    write(&tmp.path().join("b.xyz"), &c, &sel, &[], &WriteOptions::default()).unwrap();
    let b = read(&tmp.path().join("b.xyz"), &ReadOptions::default()).unwrap();
    assert!(common::same_positions(&b.positions, &pick(&c.positions, &sel)));
    assert_eq!(
        b.attribute_values("nx"),
        Some(pick(&c.attribute_values("nx").unwrap(), &sel))
    );
    // PTX (f64 positions, NaN records, colour) to CSV and PLY.
    let c = read(
        &dir.join("edge_cases/pdal_complex-transform.ptx"),
        &ReadOptions::default(),
    )
    .unwrap();
    let sel: Vec<u32> = (0..c.len() as u32).collect();
    check_roundtrip(&c, &tmp.path().join("p.csv"), &WriteOptions::default(), &sel);
    check_roundtrip(&c, &tmp.path().join("p.ply"), &WriteOptions::default(), &sel);
    // Organized PCD with NaN pixels to PLY.
    let c = read(&dir.join("extra/pcl_office1.pcd"), &ReadOptions::default()).unwrap();
    let sel = every_third(c.len());
    check_roundtrip(&c, &tmp.path().join("o.ply"), &WriteOptions::default(), &sel);
}

#[cfg(feature = "las")]
#[test]
fn las_and_laz() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    for f in [
        "laspy_simple.las",
        "laspy_simple.laz",
        "extra/pdal_las_with_several_extra_byte_bloc.laz",
    ] {
        let c = read(&dir.join(f), &ReadOptions::default()).unwrap();
        let sel: Vec<u32> = (0..c.len() as u32).step_by(5).collect();
        let a = check_roundtrip(&c, &tmp.path().join("a.las"), &WriteOptions::default(), &sel);
        assert_eq!(a.format, Format::Las);
        let b = check_roundtrip(&c, &tmp.path().join("b.laz"), &WriteOptions::default(), &sel);
        assert_eq!(b.format, Format::Laz);
        // LAS to PLY keeps the LAS attributes.
        check_roundtrip(&c, &tmp.path().join("c.ply"), &WriteOptions::default(), &sel);
    }
    // From a non-LAS input: positions within the chosen scale, colour and intensity kept.
    let c = read(&dir.join("open3d_frag_115.ply"), &ReadOptions::default()).unwrap();
    let sel = every_third(c.len());
    let out = tmp.path().join("f.laz");
    write(&out, &c, &sel, &[], &WriteOptions::default()).unwrap();
    let b = read(&out, &ReadOptions::default()).unwrap();
    assert_eq!(b.len(), sel.len());
    for (p, &i) in b.positions.iter().zip(&sel) {
        let q = c.positions[i as usize];
        for k in 0..3 {
            assert!((p[k] - q[k]).abs() < 1e-6, "{p:?} {q:?}");
        }
    }
    let red = c.attribute_values("red").unwrap();
    let red_b = b.attribute_values("red").unwrap();
    for (r, &i) in red_b.iter().zip(&sel) {
        assert_eq!(*r, red[i as usize] * 257.0);
    }
}

#[test]
fn in_memory_reading() {
    let c = pitsil_io::read_bytes(
        Path::new("mem.xyz"),
        b"x y z r\n1 2 3 4\n5 6 7 8\n",
        Format::Xyz,
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [5.0, 6.0, 7.0]]);
    assert_eq!(c.attribute_names(), ["r"]);
    let c = pitsil_io::read_bytes(
        Path::new("mem.ply"),
        &big_endian_ply(),
        Format::Ply,
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(c.len(), 3);
    let e =
        pitsil_io::read_bytes(Path::new("mem.ply"), b"", Format::Ply, &ReadOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("mem.ply: empty file"));
}

#[test]
fn info_text_and_json() {
    let c = pitsil_io::read_bytes(
        Path::new("m.xyz"),
        b"1 2 3\nnan 0 0\n4 6 8\n",
        Format::Xyz,
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(c.finite_count(), 2);
    assert_eq!(c.bounding_box(), Some(([1.0, 2.0, 3.0], [4.0, 6.0, 8.0])));
    let j = c.info().to_json();
    assert!(j.contains("\"points\":3"), "{j}");
    assert!(j.contains("\"finite\":2"), "{j}");
    assert!(j.contains("\"bbox\":{\"min\":[1,2,3],\"max\":[4,6,8]}"), "{j}");
    assert!(j.contains("\"grid\":null") && j.contains("\"scans\":[]"), "{j}");
    let t = c.info().to_string();
    assert!(t.contains("3 (2 finite, 1 invalid)"), "{t}");
    assert!(t.lines().count() >= 5, "{t}");
}

#[test]
fn extra_column_replaces_same_named_attribute() {
    let tmp = tempfile::tempdir().unwrap();
    let c = pitsil_io::read_bytes(
        Path::new("m.csv"),
        b"//X,Y,Z,visible,r\n1,2,3,1,9\n4,5,6,0,8\n",
        Format::Xyz,
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(c.attribute_names(), ["visible", "r"]);
    let labels = [7u8, 5];
    let extra = [ExtraColumn {
        name: "visible",
        values: &labels,
    }];
    for out in ["a.ply", "a.csv"] {
        let out = tmp.path().join(out);
        write(&out, &c, &[1, 0], &extra, &WriteOptions::default()).unwrap();
        let b = read(&out, &ReadOptions::default()).unwrap();
        assert_eq!(b.attribute_names(), ["r", "visible"]);
        assert_eq!(b.attribute_values("visible").unwrap(), [5.0, 7.0]);
        assert_eq!(b.attribute_values("r").unwrap(), [8.0, 9.0]);
        assert_eq!(b.positions, vec![[4.0, 5.0, 6.0], [1.0, 2.0, 3.0]]);
    }
    let bad = [ExtraColumn {
        name: "x",
        values: &labels,
    }];
    let e = write(
        &tmp.path().join("b.ply"),
        &c,
        &[0],
        &bad,
        &WriteOptions::default(),
    )
    .unwrap_err();
    assert!(!e.is_bad_input(), "{e}");
}
