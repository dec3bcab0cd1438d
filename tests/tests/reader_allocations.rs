//! Regression tests for the reader findings of `fuzz/read_las` whose failure was an absurd
//! allocation request (findings 6, 7 and 12 in `FUZZING.md`).
//!
//! With overcommit a huge reservation can succeed untouched, and where memory is limited
//! (`ulimit -v`, wasm32, containers) it aborts the process, so each test also bounds the largest
//! single allocation request its read makes. This binary's allocator records the largest
//! request on any thread; [`largest_allocation_during`] runs one test's reading at a time (a
//! lock) with the record reset, and every test here reads only inside it, so a bound measures
//! that test's reads alone. The other fuzz regressions are in `fuzz_regressions.rs`, outside
//! this allocator.

use pitsil_io::{Format, ReadOptions};
use std::path::Path;

/// Records the largest single allocation request of this test binary.
#[allow(unsafe_code)]
mod alloc_probe {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicUsize, Ordering};

    pub static LARGEST: AtomicUsize = AtomicUsize::new(0);

    pub struct Probe;

    // SAFETY: every call is forwarded unchanged to the system allocator.
    unsafe impl GlobalAlloc for Probe {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
            System.alloc(layout)
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            System.dealloc(ptr, layout)
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
            System.alloc_zeroed(layout)
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            LARGEST.fetch_max(new_size, Ordering::Relaxed);
            System.realloc(ptr, layout, new_size)
        }
    }

    #[global_allocator]
    static GLOBAL: Probe = Probe;
}

/// The bound on a single allocation request while reading a file of a few hundred bytes.
const LIMIT: usize = 1 << 30;

/// Runs `work` alone (no other test of this binary measures meanwhile) and returns its result
/// with the largest single allocation request made while it ran.
fn largest_allocation_during<T>(work: impl FnOnce() -> T) -> (T, usize) {
    use std::sync::atomic::Ordering;
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _alone = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    alloc_probe::LARGEST.store(0, Ordering::Relaxed);
    let out = work();
    (out, alloc_probe::LARGEST.load(Ordering::Relaxed))
}

/// Bytes from lines of hexadecimal digits.
fn hex(lines: &[&str]) -> Vec<u8> {
    let s: String = lines.concat();
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
}

/// Reading `bytes` in memory as `format` (the name gives the extension) must be an error, and
/// no allocation request of the read may reach the bound.
fn assert_rejected_in_memory(bytes: &[u8], name: &str, format: Format) {
    let (r, big) = largest_allocation_during(|| {
        pitsil_io::read_bytes(Path::new(name), bytes, format, &ReadOptions::default())
            .map(|c| c.positions.len())
    });
    assert!(r.is_err(), "{name} as {format:?}: {r:?}");
    assert!(
        big < LIMIT,
        "{name} as {format:?}: a {}-byte file made a reader request {big} bytes at once",
        bytes.len()
    );
}

/// A file in the temporary folder holding `bytes`, removed when dropped.
struct ScratchFile(std::path::PathBuf);

impl ScratchFile {
    fn new(name: &str, bytes: &[u8]) -> ScratchFile {
        let path = std::env::temp_dir().join(format!("pitsil-alloc-{}-{name}", std::process::id()));
        std::fs::write(&path, bytes).unwrap();
        ScratchFile(path)
    }
}

impl Drop for ScratchFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Finding 6 (`fuzz/read_las`, artifact `crash-b0ee86fc15b9dda8ba67dcd3f307aabb4e3b6dd9`): a
/// 606-byte LAZ file (point format byte 130 = compressed point format 2) whose chunk table
/// pointer (8 bytes at `offset_to_point_data` = 475) points to byte 512, where the chunk count
/// reads 2,793,866,852. laz 0.13's `ChunkTable::read` reserves 16 bytes per chunk up front
/// (44.7 GB), and a failed allocation aborts the process. pitsil-io's `precheck_las` checks the
/// count against the file size before the `las` crate reads the file, so the read is an error
/// and no request comes near the bound.
const LAZ_HUGE_CHUNK_TABLE: [&str; 13] = [
    "4c41534600000300000000000000f5000000000000000000010400000000000000000000000000000000000000000000",
    "0000000000000000000070697473696c0000020000000000000000000000000000000000000000007700000000000001",
    "db01000001000000821a0007000000070000000000000000000000000000000000000000000000000000000000000000",
    "00000000007069740000000000000000000000000000000000000000fffffff700000000000000000000000000000000",
    "000000000000000000000000000000000000000000000000000200000000000000000000000000000000000000000000",
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000",
    "0000000000006c61737a697020656e636f6465640000bc562e0068747470733a2f2f6c61737a69702e6f726700000000",
    "0000000000000000000002000000020200000000000050c300000000000000000000000000000000006c61737a697020",
    "656e636f6465640000bc562e0068747470733a2f2f6c61737a69702e6f72670000000000000000000000000000020000",
    "00020200000000000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002510002000000",
    "000000404b4c00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000",
    "014e41ae57831d8d722e030000000000000000000000000000000000000000000000000000000000008732acf33247b8",
    "1c404500848979ffdfa7d6c116d5ffffffff000000010000003ce7000000",
];

#[test]
fn laz_absurd_chunk_count_is_an_error() {
    let bytes = hex(&LAZ_HUGE_CHUNK_TABLE);
    assert_eq!(bytes.len(), 606);
    for format in [Format::Las, Format::Laz] {
        assert_rejected_in_memory(&bytes, "x.laz", format);
    }
    // From a file, as `pitsil info x.laz` reads it.
    let file = ScratchFile::new("chunk-count.laz", &bytes);
    let (r, big) = largest_allocation_during(|| {
        pitsil_io::read(&file.0, &ReadOptions::default()).map(|c| c.positions.len())
    });
    assert!(r.is_err(), "from a file: {r:?}");
    assert!(
        big < LIMIT,
        "from a file: a 606-byte file made a reader request {big} bytes at once"
    );
}

/// Finding 7 (`fuzz/read_las`, artifact `crash-0d8b632fa231d11880fe2e14f873fa93a89f47d4`): a
/// 606-byte LAS 1.4 file with one EVLR at byte 514 whose `record_length_after_header` reads
/// 0x74f1032e728d1d (32.9 PB); las 0.11's `raw::Vlr::read_from` resizes a buffer to that length
/// before reading. `precheck_las` checks the EVLR lengths (first EVLR's offset at byte 235, the
/// count at 243, each EVLR's u64 length 20 bytes into it) against the file size first.
const LAS_HUGE_EVLR: [&str; 13] = [
    "4c4153460000000000000000000000000000000000000000010400000000000000000000000000000000000000000000",
    "0000000000000000000070697473696c0000000000000000000000000000000000000000000000000000000000007701",
    "db01000001000000821a0007000000070000000000000000000000000000000000000048afbc9af2d77a3e48afbc9af2",
    "d77a3e48afbc9af2d77a3e000000000000e03f000000000000e03f000000000000e03f0061737a697020656e636f6465",
    "640000bc562e0068747470733ad9d0939e737a69702e6f72670000000000000000000000000000020000000202000000",
    "00000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002005102000000000000404b4c",
    "00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000014e41ae5783",
    "1d8d722e03f1740000027927972c71b41e877aa982794338648ab4147d0d73516f1caa8732acf33247b91c4045697020",
    "656e636f6465640000bc562e0068747470733ad9d0939e737a69702e6f72670000000000000000000000000000020000",
    "00020200000000000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002005102000000",
    "000000404b4c00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000",
    "014e41ae57831d8d722e03f1740000027927972c71b41e877aa982794338648ab4147d0d73516f1caa8732acf33247b9",
    "1c404500848979ffdfa7303ee92a00000000000000000000000000e03f00",
];

#[test]
fn las_absurd_evlr_length_is_an_error() {
    let bytes = hex(&LAS_HUGE_EVLR);
    assert_eq!(bytes.len(), 606);
    assert_rejected_in_memory(&bytes, "x.las", Format::Las);
}

/// The LAZ seed of `fuzz/read_las` (7 points, point format 2, one chunk, fixed chunk size 50000).
fn laz_seed() -> Vec<u8> {
    std::fs::read(pitsil_tests::repo_root().join("fuzz/seeds/read_las/seed.laz")).unwrap()
}

/// Reads `bytes` from a file and in memory: both must give the points of the LAZ seed, and no
/// allocation request of the two reads may reach the bound.
fn assert_reads_like_the_seed(bytes: &[u8], what: &str) {
    let opts = ReadOptions::default();
    let seed = pitsil_io::read_bytes(Path::new("seed.laz"), &laz_seed(), Format::Laz, &opts).unwrap();
    let file = ScratchFile::new(&format!("{what}.laz"), bytes);
    let ((disk, mem), big) = largest_allocation_during(|| {
        (
            pitsil_io::read(&file.0, &opts),
            pitsil_io::read_bytes(Path::new("x.laz"), bytes, Format::Laz, &opts),
        )
    });
    for (how, r) in [("from a file", disk), ("in memory", mem)] {
        let c = r.unwrap_or_else(|e| panic!("{what}, {how}: {e}"));
        assert_eq!(c.positions, seed.positions, "{what}, {how}");
    }
    assert!(
        big < LIMIT,
        "{what}: a {}-byte file made a reader request {big} bytes at once",
        bytes.len()
    );
}

/// Finding 12 (`fuzz/read_las`, artifact `oom-dfe7ad1c208efdcbb0eb0327c0c462a6b9f6ca7f`,
/// minimized): the LAZ seed with the LASzip VLR's chunk size (bytes 441..445) changed from
/// 50000 to 0xffffc350 = 4,294,951,760. laz 0.13's parallel decoder (`las::LazParallelism::Yes`)
/// reserves the chunk size in bytes and then chunk size × point size (111 GB). pitsil-io reads
/// LAZ with the sequential decoder (`LazParallelism::No`), which streams the chunk data and
/// reads the 7 points.
#[test]
fn laz_absurd_chunk_size_is_not_reserved() {
    let mut bytes = laz_seed();
    assert_eq!(&bytes[441..445], &50000u32.to_le_bytes());
    bytes[441..445].copy_from_slice(&0xffff_c350u32.to_le_bytes());
    assert_reads_like_the_seed(&bytes, "chunk-size");
}

/// Finding 12, second input (written with laz 0.13's `ChunkTable::write_to`): the LAZ seed
/// whose chunk table (at byte 593) says 2,000,000,000 bytes for its only chunk. The parallel
/// decoder zero-fills a buffer of the chunks' byte counts before reading them (2 GB for this
/// 609-byte file); the sequential decoder does not use the byte counts to read.
#[test]
fn laz_chunk_byte_count_beyond_the_file_is_not_allocated() {
    let mut bytes = laz_seed();
    bytes.truncate(593);
    bytes.extend_from_slice(&hex(&["0000000001000000f7b5e85175000000"]));
    assert_reads_like_the_seed(&bytes, "byte-count");
}
