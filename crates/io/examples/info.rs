//! Prints the summary of each point-cloud file given on the command line.
//!
//! `cargo run --release -p pitsil-io --example info -- FILE... [--json] [--bin-columns N]`

use pitsil_io::{read, ReadOptions};
use std::path::Path;

fn main() {
    let mut json = false;
    let mut opts = ReadOptions::default();
    let mut args = std::env::args().skip(1);
    let mut files = Vec::new();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--json" => json = true,
            "--bin-columns" => opts.bin_columns = args.next().and_then(|s| s.parse().ok()),
            _ => files.push(a),
        }
    }
    for f in files {
        let t = std::time::Instant::now();
        match read(Path::new(&f), &opts) {
            Ok(c) => {
                let info = c.info();
                if json {
                    println!("{}", info.to_json());
                } else {
                    println!("== {f} ({:.3} s)\n{info}", t.elapsed().as_secs_f64());
                }
            }
            Err(e) => println!("ERR {e} [bad input: {}]", e.is_bad_input()),
        }
    }
}
