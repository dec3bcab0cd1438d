//! Timing helper (not a test): writes and reads a binary little-endian PLY of N points
//! (x, y, z float, nx, ny, nz float, red, green, blue uchar) and prints the times.
//!
//! `cargo run --release -p pitsil-io --example ply_speed -- [N] [PATH]`
//! (defaults: 10000000 points, `ply_speed.ply` in the system temp folder; the file is kept so
//! that other readers, e.g. `bench_plyfile.py`, can be timed on it).

use pitsil_io::{read, read_bytes, write, Format, ReadOptions, WriteOptions};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10_000_000);
    let path: PathBuf = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("ply_speed.ply"));
    // Build a source cloud in memory (a small PLY parsed from bytes, so it has attributes).
    let t = Instant::now();
    let mut src = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
    )
    .into_bytes();
    src.reserve(n * 27);
    let mut s = 1u32;
    for i in 0..n {
        s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let a = (i as f32) * 1e-3;
        for v in [a.sin(), a.cos(), (s >> 8) as f32 * 1e-7, 0.0, 0.0, 1.0] {
            src.extend_from_slice(&v.to_le_bytes());
        }
        src.extend_from_slice(&[(s >> 24) as u8, (s >> 16) as u8, (s >> 8) as u8]);
    }
    let cloud = read_bytes(
        std::path::Path::new("generated"),
        &src,
        Format::Ply,
        &ReadOptions::default(),
    )
    .expect("generated PLY");
    drop(src);
    println!("generated {n} points in {:.3} s", t.elapsed().as_secs_f64());
    let sel: Vec<u32> = (0..n as u32).collect();
    // Each write goes to a path where no file is (the previous one is removed untimed):
    // deleting a 270 MB file that the kernel is still flushing to disk takes the kernel up to
    // seconds on this machine, whoever deletes it. One last write over the existing file shows
    // that case.
    for run in 1..=3 {
        let _ = std::fs::remove_file(&path);
        let t = Instant::now();
        write(&path, &cloud, &sel, &[], &WriteOptions::default()).expect("write");
        let tw = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let back = read(&path, &ReadOptions::default()).expect("read");
        let tr = t.elapsed().as_secs_f64();
        assert_eq!(back.len(), n);
        drop(back);
        let mb = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
        println!(
            "run {run}: write {tw:.3} s, read {tr:.3} s ({mb:.0} MB, {})",
            path.display()
        );
    }
    let t = Instant::now();
    write(&path, &cloud, &sel, &[], &WriteOptions::default()).expect("write");
    println!(
        "write over the file just written: {:.3} s",
        t.elapsed().as_secs_f64()
    );
}
