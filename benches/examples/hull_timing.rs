//! Quick in-process hull timings: `cargo run --release -p pitsil-benches --example hull_timing [shell|sphere|cube]`.
//! Prints wall time and this process's CPU time (from /proc), which is steadier on a busy machine.
//! `ITERS=n` sets the number of hulls (0: only the input is made, the cost model's baseline),
//! `FRESH=1` builds each with a new workspace, `INPLACE=1` uses `build_in_place` on a copy of
//! the points (made outside the timing).
use pitsil_core::hull::HullBuilder;
use std::time::Instant;

fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = s.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks: f64 = fields.get(11).and_then(|v| v.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let mut b = HullBuilder::new();
    for (name, make) in [
        (
            "shell",
            (|| pitsil_benches::thin_shell(500_000, 1)) as fn() -> Vec<pitsil_core::DVec3>,
        ),
        ("sphere", || pitsil_benches::sphere(1_000_000, 2)),
        ("cube", || pitsil_benches::cube(1_000_000, 3)),
    ] {
        if !which.is_empty() && which != name {
            continue;
        }
        let pts = make();
        let mut times = Vec::new();
        let mut cpu = Vec::new();
        let mut nv = 0;
        let iters: usize = std::env::var("ITERS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(5);
        let in_place = std::env::var_os("INPLACE").is_some();
        for _ in 0..iters {
            let mut copy = if in_place { pts.clone() } else { Vec::new() };
            let (t, c) = (Instant::now(), cpu_seconds());
            if std::env::var_os("FRESH").is_some() {
                b = HullBuilder::new();
            }
            nv = if in_place {
                b.build_in_place(&mut copy, false).unwrap().vertices.len()
            } else {
                b.vertices(&pts).unwrap().len()
            };
            times.push(t.elapsed().as_secs_f64());
            cpu.push(cpu_seconds() - c);
        }
        if iters == 0 {
            // Nothing timed (the cost model's baseline run: input generation only).
            continue;
        }
        times.sort_by(f64::total_cmp);
        cpu.sort_by(f64::total_cmp);
        println!(
            "{name}: {nv} vertices, wall median {:.3} s (min {:.3}), cpu median {:.2} s",
            times[times.len() / 2],
            times[0],
            cpu[cpu.len() / 2]
        );
    }
}
