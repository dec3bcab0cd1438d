//! temp experiment
use std::time::Instant;
fn main() {
    let p = std::path::Path::new("/tmp/ply_speed_io.ply");
    let c = pitsil_io::read(p, &Default::default()).unwrap();
    let sel: Vec<u32> = (0..c.len() as u32).collect();
    for k in 0..3 {
        let out = format!("/tmp/wexp_{k}.ply");
        let _ = std::fs::remove_file(&out);
        let t = Instant::now();
        pitsil_io::write(std::path::Path::new(&out), &c, &sel, &[], &Default::default()).unwrap();
        let a = t.elapsed().as_secs_f64();
        let t = Instant::now();
        pitsil_io::write(std::path::Path::new(&out), &c, &sel, &[], &Default::default()).unwrap();
        let b = t.elapsed().as_secs_f64();
        println!("fresh {a:.3} s, over existing {b:.3} s");
    }
    for k in 0..3 {
        let _ = std::fs::remove_file(format!("/tmp/wexp_{k}.ply"));
    }
}
