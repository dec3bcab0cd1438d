//! Every file of the shared test data loads with the README's counts, or fails clearly.

mod common;

use pitsil_io::{read, Format, ReadOptions};

/// (path relative to the data folder, records, finite records, bin columns)
const LOADS: &[(&str, usize, usize, Option<usize>)] = &[
    ("cyberware_horse.ply", 48485, 48485, None),
    ("e57rs_tiny_spherical.e57", 360, 180, None),
    ("kitti_000008_velodyne_reduced.bin", 17238, 17238, None),
    ("laspy_simple.las", 1065, 1065, None),
    ("laspy_simple.laz", 1065, 1065, None),
    ("libe57_bunnyDouble.e57", 30571, 30571, None),
    ("libe57_pumpAVisualReferenceImage.e57", 155201, 155201, None),
    ("open3d_frag_115.ply", 64365, 64365, None),
    // README's 209280 is the number of valid pixels of the 640 x 480 organized frame.
    ("pcl_table_scene_mug_stereo_textured.pcd", 307200, 209280, None),
    ("pdal_autzen.pts", 10, 10, None),
    ("pdal_data.xyz", 400, 400, None),
    ("pdal_lone-star.laz", 518862, 518862, None),
    ("pmp_armadillo_low.xyz", 12267, 12267, None),
    ("stanford_bun000_rangegrid.ply", 40256, 40256, None),
    ("stanford_bun_zipper.ply", 35947, 35947, None),
    ("stanford_dragon_vrip_res2.ply.gz", 100250, 100250, None),
    ("extra/aim_elephant.off", 20007, 20007, None),
    ("extra/aim_igea.ply", 134345, 134345, None),
    ("extra/armadillo.ply", 14587, 14587, None),
    ("extra/elephant.ply", 20007, 20007, None),
    ("extra/igea.ply", 134345, 134345, None),
    ("extra/libe57_bunnyInt32.e57", 30571, 30571, None),
    ("extra/maxplanck.ply", 10000, 10000, None),
    ("extra/maxplanck_remeshed10k.obj", 10000, 10000, None),
    ("extra/nefertiti.obj", 49971, 49971, None),
    ("extra/nefertiti.ply", 49971, 49971, None),
    (
        "extra/nuscenes_LIDAR_TOP_1532402927647951.pcd.bin",
        34688,
        34688,
        None,
    ),
    ("extra/odedstein_armadillo_remeshed.obj", 14587, 14587, None),
    ("extra/open3d_fragment.pcd", 113662, 113662, None),
    ("extra/pcl_five_people.pcd", 307200, 239075, None),
    (
        "extra/pcl_milk_cartoon_all_small_clorox.pcd",
        307200,
        241407,
        None,
    ),
    ("extra/pcl_office1.pcd", 307200, 254456, None),
    ("extra/pcl_uwa_rs1_scene.pcd", 289541, 289541, None),
    ("extra/pcldata_isprs_CSite1_red1-utm.pcd", 522674, 522674, None),
    ("extra/pcldata_pairwise_capture0001.pcd", 307200, 249647, None),
    ("extra/pcldata_room_scan1.pcd", 112586, 112586, None),
    ("extra/pdal_1.2-with-color.ptx", 1065, 1065, None),
    ("extra/pdal_autzen_trim.laz", 110000, 110000, None),
    (
        "extra/pdal_las_with_several_extra_byte_bloc.laz",
        697721,
        697721,
        None,
    ),
    ("extra/rocker.ply", 10044, 10044, None),
    ("extra/rocker_arm.off", 10044, 10044, None),
    ("extra/stanford_bun045_rangegrid.ply", 40097, 40097, None),
    ("extra/stanford_bunny_top2_rangegrid.ply", 38298, 38298, None),
    ("extra/stanford_dragon_vrip.ply.gz", 437645, 437645, None),
    ("extra/sunrgbd_000017_depthpoints.bin", 50000, 50000, Some(6)),
    ("edge_cases/pdal_complex-transform.ptx", 12, 4, None),
    ("edge_cases/pdal_issue_2421.ply", 1, 1, None),
    ("edge_cases/pdal_mesh.ply", 4, 4, None),
    ("edge_cases/pdal_mesh_fixed.ply", 4, 4, None),
    ("edge_cases/pdal_multiple-and-transform.ptx", 8, 8, None),
    ("edge_cases/pdal_no-color.ptx", 15, 15, None),
    ("edge_cases/pdal_simple_binary.ply", 3, 3, None),
    ("edge_cases/pdal_simple_text.ply", 3, 3, None),
    ("edge_cases/pdal_site_56_8.pts", 8, 8, None),
    ("edge_cases/pdal_test.pts", 19, 19, None),
    ("edge_cases/pdal_text_extradim.ply", 1, 1, None),
    ("edge_cases/pdal_utm17_comma.pcd", 10, 10, None),
    ("edge_cases/pdal_utm17_space.pcd", 10, 10, None),
    ("edge_cases/pdal_utm17_tab.pcd", 10, 10, None),
    ("edge_cases/plyrs_empty_ok_ascii.ply", 0, 0, None),
    ("edge_cases/plyrs_greg_turk_example1_ok_ascii.ply", 8, 8, None),
    ("edge_cases/plyrs_greg_turk_example2_ok_ascii.ply", 8, 8, None),
    ("edge_cases/plyrs_house_2_ok_little_endian.ply", 5, 5, None),
];

/// (path, words the error message must contain)
const FAILS: &[(&str, &[&str])] = &[
    ("edge_cases/pdal_bunny_8.pts", &["says 8 points", "line 10"]),
    (
        "edge_cases/pdal_missingheader.pcd",
        &["not a PCD header", "line 1"],
    ),
    ("edge_cases/pdal_no_vertex.ply", &["no vertex element"]),
    ("edge_cases/pdal_sized_dims.ply", &["no z property"]),
    ("edge_cases/pdal_unsized_dims.ply", &["no z property"]),
    (
        "edge_cases/plyrs_all_atomic_types_ok_ascii.ply",
        &["no vertex element", "point"],
    ),
    (
        "edge_cases/plyrs_exponent_values_ok_ascii.ply",
        &["no z property"],
    ),
    ("edge_cases/plyrs_header_min_ok_ascii.ply", &["no vertex element"]),
    ("edge_cases/plyrs_leading_spaces_ok_ascii.ply", &["no z property"]),
];

/// Whether the reader for this file's format is compiled in.
#[allow(clippy::match_like_matches_macro)] // with all features the cfg! arms are all `true`
fn built_in(rel: &str) -> bool {
    match Format::from_path(std::path::Path::new(rel)) {
        Some(Format::Las | Format::Laz) => cfg!(feature = "las"),
        Some(Format::E57) => cfg!(feature = "e57"),
        _ => true,
    }
}

fn is_data_file(name: &str) -> bool {
    name != "README.md"
}

#[test]
fn every_file_is_listed() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let mut missing = Vec::new();
    for sub in ["", "extra", "edge_cases"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            if !e.path().is_file() {
                continue;
            }
            let name = e.file_name().to_string_lossy().into_owned();
            let rel = if sub.is_empty() {
                name.clone()
            } else {
                format!("{sub}/{name}")
            };
            let listed = LOADS.iter().any(|l| l.0 == rel) || FAILS.iter().any(|f| f.0 == rel);
            if is_data_file(&name) && !listed {
                missing.push(rel);
            }
        }
    }
    assert!(
        missing.is_empty(),
        "data files without an expectation: {missing:?}"
    );
}

#[test]
fn files_load_with_readme_counts() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let mut bad = Vec::new();
    for &(rel, points, finite, cols) in LOADS {
        let compiled = built_in(rel);
        if !compiled {
            println!("skipped {rel}: format not built in");
            continue;
        }
        let opts = ReadOptions {
            format: None,
            bin_columns: cols,
        };
        match read(&dir.join(rel), &opts) {
            Ok(c) => {
                if c.len() != points || c.finite_count() != finite {
                    bad.push(format!(
                        "{rel}: {} records ({} finite), expected {points} ({finite})",
                        c.len(),
                        c.finite_count()
                    ));
                }
                let info = c.info();
                assert_eq!(info.points, points);
                let json = info.to_json();
                for key in [
                    "\"format\"",
                    "\"points\"",
                    "\"finite\"",
                    "\"bbox\"",
                    "\"grid\"",
                    "\"scans\"",
                ] {
                    assert!(json.contains(key), "{rel}: json lacks {key}: {json}");
                }
            }
            Err(e) => bad.push(format!("{rel}: {e}")),
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn malformed_files_give_clear_errors() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    for &(rel, words) in FAILS {
        let path = dir.join(rel);
        let e = read(&path, &ReadOptions::default()).expect_err(rel);
        let msg = e.to_string();
        assert!(e.is_bad_input(), "{msg}");
        assert_eq!(e.path(), path.as_path());
        assert!(msg.contains(rel.rsplit('/').next().unwrap()), "{msg}");
        for w in words {
            assert!(msg.contains(w), "'{msg}' lacks '{w}'");
        }
    }
}

#[cfg(feature = "e57")]
#[test]
fn e57_scans() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let o = ReadOptions::default();
    let c = read(&dir.join("libe57_pumpAVisualReferenceImage.e57"), &o).unwrap();
    assert_eq!(c.scans.len(), 1);
    assert_eq!(c.scans[0].sensor, Some([0.0; 3]));
    // 345 columns (width) x 1074 rows (height).
    assert_eq!(c.grid, Some((345, 1074)));
    let names = c.attribute_names();
    for a in ["intensity", "red", "green", "blue", "row", "column"] {
        assert!(names.contains(&a.to_string()), "{names:?}");
    }
    // Ranges from the sensor match the file's sphericalBounds 1.98 .. 5.43 m.
    let r: Vec<f64> = c
        .positions
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .collect();
    let (lo, hi) = r
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        (lo - 1.9836).abs() < 1e-3 && (hi - 5.4293).abs() < 1e-3,
        "{lo} {hi}"
    );

    let c = read(&dir.join("libe57_bunnyDouble.e57"), &o).unwrap();
    assert!(c.scans.is_empty());
    let c2 = read(&dir.join("extra/libe57_bunnyInt32.e57"), &o).unwrap();
    for (p, q) in c.positions.iter().zip(&c2.positions) {
        for k in 0..3 {
            assert!((p[k] - q[k]).abs() < 1e-5, "{p:?} {q:?}");
        }
    }
    let c = read(&dir.join("e57rs_tiny_spherical.e57"), &o).unwrap();
    assert_eq!(c.scans[0].sensor, Some([0.0; 3]));
}

#[test]
fn range_scans_have_sensors_and_grids() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let o = ReadOptions::default();
    let c = read(&dir.join("pcl_table_scene_mug_stereo_textured.pcd"), &o).unwrap();
    assert_eq!(c.grid, Some((640, 480)));
    assert_eq!(c.viewpoint(), Some([0.0; 3]));
    assert_eq!(c.scans.len(), 1);
    assert_eq!(c.scans[0].sensor, Some([0.0; 3]));
    assert_eq!((c.scans[0].start, c.scans[0].len), (0, 307200));
    assert!(c.attribute_names().contains(&"red".to_string()));

    let c = read(&dir.join("stanford_bun000_rangegrid.ply"), &o).unwrap();
    assert_eq!(c.grid, Some((512, 400)));

    let c = read(&dir.join("kitti_000008_velodyne_reduced.bin"), &o).unwrap();
    assert_eq!(c.format, Format::Bin);
    assert_eq!(c.attribute_names(), vec!["intensity".to_string()]);
}

#[test]
#[allow(clippy::needless_range_loop)]
fn ptx_transforms_and_sensors() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let o = ReadOptions::default();
    let c = read(&dir.join("edge_cases/pdal_complex-transform.ptx"), &o).unwrap();
    assert_eq!(c.grid, Some((2, 6)));
    assert_eq!(c.scans.len(), 1);
    assert_eq!(c.scans[0].sensor, Some([-3.028748, -3.819741, -1.384333]));
    assert!(c.positions[0][0].is_nan());
    // Record 4 is "-0.005630 0.645218 -0.440506": row vector times the matrix.
    let (x, y, z) = (-0.005630, 0.645218, -0.440506);
    let m = [
        [0.999979, -0.003604, -0.005365],
        [0.003613, 0.999992, 0.001630],
        [0.005359, -0.001650, 0.999984],
        [-3.028748, -3.819741, -1.384333],
    ];
    for k in 0..3 {
        let e = x * m[0][k] + y * m[1][k] + z * m[2][k] + m[3][k];
        assert!((c.positions[4][k] - e).abs() < 1e-12);
    }
    // Two scans: the first's points, transformed, equal the second's (given in file frame).
    let c = read(&dir.join("edge_cases/pdal_multiple-and-transform.ptx"), &o).unwrap();
    assert_eq!(c.scans.len(), 2);
    assert_eq!((c.scans[1].start, c.scans[1].len), (4, 4));
    assert_eq!(c.scans[0].sensor, Some([600000.0, 800000.0, 400.0]));
    assert_eq!(c.scans[0].grid, Some((2, 2)));
    assert_eq!(c.grid, None);
    for i in 0..4 {
        for k in 0..3 {
            assert!((c.positions[i][k] - c.positions[i + 4][k]).abs() < 1e-6);
        }
    }
}

#[test]
fn edge_case_values() {
    let Some(dir) = pitsil_test_data::shared_data() else {
        return;
    };
    let o = ReadOptions::default();
    let c = read(&dir.join("edge_cases/pdal_issue_2421.ply"), &o).unwrap();
    assert_eq!(c.positions[0], [1.23457, 12345.6789, 1234567890.12345]);
    assert_eq!(c.attribute_values("i").unwrap(), vec![1234567890.0]);
    let c = read(&dir.join("edge_cases/pdal_text_extradim.ply"), &o).unwrap();
    assert_eq!(c.attribute_values("blue").unwrap(), vec![64.0]);
    assert_eq!(c.attribute_values("omg").unwrap(), vec![1234.0]);
    let c = read(&dir.join("edge_cases/pdal_utm17_comma.pcd"), &o).unwrap();
    assert_eq!(
        c.positions[0],
        ["289814.15", "4320978.61", "170.76"].map(|t| t.parse::<f32>().unwrap() as f64)
    );
    let c = read(&dir.join("edge_cases/pdal_test.pts"), &o).unwrap();
    assert_eq!(c.attribute_names(), ["intensity", "red", "green", "blue"]);
    assert_eq!(c.attribute_values("intensity").unwrap()[0], -1035.0);
}
