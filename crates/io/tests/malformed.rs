//! Malformed and unusual inputs give clear errors, never panics.

use pitsil_io::{read, read_bytes, write, Cloud, Format, ReadOptions, WriteOptions};
use std::path::Path;

mod common;

fn err_of(name: &str, bytes: &[u8]) -> pitsil_io::IoError {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    let e = read(&p, &ReadOptions::default()).expect_err(name);
    assert!(e.is_bad_input(), "{e}");
    assert_eq!(e.path(), p.as_path());
    assert!(e.to_string().starts_with(&p.display().to_string()), "{e}");
    e
}

fn binary_ply(count_in_header: usize, points: usize) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {count_in_header}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n"
    )
    .into_bytes();
    for i in 0..points {
        for k in 0..3 {
            b.extend_from_slice(&((i * 3 + k) as f32).to_le_bytes());
        }
        b.push(i as u8);
    }
    b
}

#[test]
fn truncated_binary_ply() {
    let good = binary_ply(10, 10);
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("ok.ply");
    std::fs::write(&p, &good).unwrap();
    assert_eq!(read(&p, &ReadOptions::default()).unwrap().len(), 10);
    for cut in [1, 7, 13, 50] {
        let e = err_of("t.ply", &good[..good.len() - cut]);
        assert!(e.to_string().contains("truncated"), "{e}");
        assert!(
            e.byte_offset().is_some() && e.to_string().contains("byte offset"),
            "{e}"
        );
    }
}

#[test]
fn header_count_larger_than_data() {
    let e = err_of("c.ply", &binary_ply(1_000_000_000_000, 3));
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = err_of("c.ply", &binary_ply(usize::MAX, 3));
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = err_of(
        "a.ply",
        b"ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n",
    );
    assert!(
        e.to_string()
            .contains("header says 5 vertices but the data ends after 2"),
        "{e}"
    );
    let e = err_of("a.off", b"OFF\n4 0 0\n1 2 3\n4 5 6\n");
    assert!(e.to_string().contains("says 4 vertices"), "{e}");
    let e = err_of(
        "a.pcd",
        b"VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA binary\n\0\0\0\0",
    );
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = err_of(
        "a.pcd",
        b"VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4000000000\nHEIGHT 4000000000\nDATA binary_compressed\n\x10\0\0\0\0\0\0\0",
    );
    assert!(e.is_bad_input(), "{e}");
    let e = err_of(
        "a.ptx",
        b"100000\n100000\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n",
    );
    assert!(e.to_string().contains("file ends after 1"), "{e}");
}

#[test]
fn text_where_numbers_belong() {
    let e = err_of("n.xyz", b"1 2 3\n4 5 6\n7 eight 9\n");
    assert_eq!(e.line(), Some(3));
    assert!(e.to_string().contains("'eight' is not a number (line 3)"), "{e}");
    let e = err_of("n.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 x 6\n");
    assert!(e.to_string().contains("'x' is not a number (line 9)"), "{e}");
    let e = err_of("n.obj", b"# obj\nv 1 2 3\nv 1 2 zz\n");
    assert!(e.to_string().contains("(line 3)"), "{e}");
    let e = err_of("n.pts", b"2\n1 2 3\n1 2 ?\n");
    assert!(e.to_string().contains("(line 3)"), "{e}");
    let e = err_of("n.xyz", b"1 2 3\n4 5\n");
    assert!(
        e.to_string().contains("expected 3 values, found 2 (line 2)"),
        "{e}"
    );
    let e = err_of(
        "n.pcd",
        b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 three\n",
    );
    assert!(e.to_string().contains("(line 7)"), "{e}");
}

#[test]
fn missing_coordinates() {
    let e = err_of(
        "m.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
    );
    assert!(e.to_string().contains("no z property"), "{e}");
    let e = err_of("m.csv", b"a,b,c\n1,2,3\n");
    assert!(e.to_string().contains("no x, y and z"), "{e}");
    let e = err_of("m.xyz", b"1 2\n3 4\n");
    assert!(e.to_string().contains("at least 3 columns"), "{e}");
    let e = err_of(
        "m.pcd",
        b"FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n",
    );
    assert!(e.to_string().contains("no x, y and z"), "{e}");
}

#[test]
fn not_files() {
    let tmp = tempfile::tempdir().unwrap();
    let e = read(
        tmp.path(),
        &ReadOptions {
            format: Some(Format::Ply),
            bin_columns: None,
        },
    )
    .unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("is a directory"),
        "{e}"
    );
    let e = read(&tmp.path().join("missing.ply"), &ReadOptions::default()).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().ends_with("missing.ply: no such file"),
        "{e}"
    );
    let e = err_of("x.qqq", b"1 2 3\n");
    assert!(
        e.to_string()
            .contains("unknown point-cloud format: extension '.qqq'"),
        "{e}"
    );
    let e = err_of("noext", b"1 2 3\n");
    assert!(e.to_string().contains("unknown point-cloud format"), "{e}");
    for name in ["e.ply", "e.xyz", "e.pcd", "e.las", "e.e57", "e.bin", "e.ply.gz"] {
        let e = err_of(name, b"");
        assert!(e.to_string().contains("empty file"), "{e}");
    }
}

#[test]
fn bin_size() {
    let e = err_of("k.bin", &[0u8; 20]);
    assert!(e.to_string().contains("not a multiple of 16"), "{e}");
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("k.bin");
    std::fs::write(&p, [0u8; 20]).unwrap();
    let c = read(
        &p,
        &ReadOptions {
            format: None,
            bin_columns: Some(5),
        },
    )
    .unwrap();
    assert_eq!(c.len(), 1);
}

#[test]
fn garbage_never_panics() {
    // Deterministic pseudo-random bytes and mutations of valid files, for every format.
    let mut rng = pitsil_core::rng::SplitMix64(0x2545_f491_4f6c_dd1d);
    let mut rnd = move || rng.next_u64();
    let valid: Vec<Vec<u8>> = vec![
        binary_ply(20, 20),
        b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar int l\nend_header\n1 2 3 2 5 6\n4 5 6 0\n".to_vec(),
        b"VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n000011112222333344445555666677778888".to_vec(),
        b"2\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n0 0 0 0.1\n".to_vec(),
        b"OFF\n2 0 0\n1 2 3\n4 5 6\n".to_vec(),
        b"3\n1 2 3 4\n1 2 3 4\n1 2 3 4\n".to_vec(),
    ];
    let formats = Format::ALL;
    for round in 0..3000 {
        let mut b = valid[round % valid.len()].clone();
        if round % 5 == 0 {
            b = (0..(rnd() % 200) as usize).map(|_| rnd() as u8).collect();
        } else {
            for _ in 0..1 + rnd() % 4 {
                if b.is_empty() {
                    break;
                }
                let k = (rnd() as usize) % b.len();
                match rnd() % 3 {
                    0 => b[k] = rnd() as u8,
                    1 => b.truncate(k),
                    _ => b.insert(k, b"0123456789 \n-.e"[(rnd() % 15) as usize]),
                }
            }
        }
        let f = formats[round % formats.len()];
        let r = read_bytes(Path::new("fuzz"), &b, f, &ReadOptions::default());
        if let Err(e) = r {
            assert!(e.to_string().starts_with("fuzz: "));
        }
        // Also as the format the valid file was.
        for f in [Format::Ply, Format::Pcd, Format::Ptx, Format::Off, Format::Pts] {
            let _ = read_bytes(Path::new("fuzz"), &b, f, &ReadOptions::default());
        }
    }
}

#[test]
fn write_errors_leave_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    let c = Cloud::from_positions(Format::Xyz, vec![[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]);
    let out = tmp.path().join("nodir").join("o.ply");
    let e = write(&out, &c, &[0, 1], &[], &WriteOptions::default()).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("does not exist"),
        "{e}"
    );
    let e = write(
        &tmp.path().join("o.ply"),
        &c,
        &[0, 2],
        &[],
        &WriteOptions::default(),
    )
    .unwrap_err();
    assert!(!e.is_bad_input(), "{e}");
    let e = write(&tmp.path().join("o.e57"), &c, &[0], &[], &WriteOptions::default()).unwrap_err();
    assert!(e.to_string().contains("cannot write e57"), "{e}");
    #[cfg(feature = "las")]
    {
        // Coordinates LAS cannot represent: the write fails and leaves nothing behind.
        let c = Cloud::from_positions(Format::Xyz, vec![[-1e300, 0.0, 0.0], [1e300, 1.0, 1.0]]);
        let e = write(
            &tmp.path().join("o.las"),
            &c,
            &[0, 1],
            &[],
            &WriteOptions::default(),
        );
        assert!(e.is_err());
    }
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// Mutated real LAS, LAZ and E57 files: errors, never panics (the decoders are guarded).
#[test]
fn mutated_library_formats_never_panic() {
    let Some(d) = pitsil_test_data::shared_data() else {
        return;
    };
    let files = [
        ("laspy_simple.las", Format::Las),
        ("laspy_simple.laz", Format::Laz),
        ("e57rs_tiny_spherical.e57", Format::E57),
    ];
    let mut rng = pitsil_core::rng::SplitMix64(0x9e37_79b9_7f4a_7c15);
    let mut rnd = move || rng.next_u64();
    for (f, fmt) in files {
        let good = std::fs::read(d.join(f)).unwrap_or_else(|e| panic!("{}: {e}", d.join(f).display()));
        for round in 0..60 {
            let mut b = good.clone();
            if round % 3 == 0 {
                b.truncate((rnd() as usize) % b.len());
            } else {
                for _ in 0..1 + rnd() % 8 {
                    let k = (rnd() as usize) % b.len();
                    b[k] = rnd() as u8;
                }
            }
            let _ = read_bytes(Path::new("m"), &b, fmt, &ReadOptions::default());
        }
    }
}
