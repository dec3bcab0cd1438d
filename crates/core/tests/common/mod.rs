//! Shared test helpers: a seeded generator and point-set fixtures.
#![allow(dead_code)]

use pitsil_core::DVec3;

/// Seeded generator for fixtures, on the core's SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut r = pitsil_core::rng::SplitMix64(self.0);
        let v = r.next_u64();
        self.0 = r.0;
        v
    }
    pub fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.f64() * 2.0 - 1.0,
                self.f64() * 2.0 - 1.0,
                self.f64() * 2.0 - 1.0,
            );
            let l = v.length_squared();
            if l > 1e-6 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

/// Settable by environment, like kiddo's tests: `PITSIL_TEST_SEED`, `PITSIL_TEST_CASES`.
pub fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Integer points with x²+y²+z² = 25 or 50 (exactly cospherical).
pub fn cospherical_lattice() -> Vec<DVec3> {
    let mut v = Vec::new();
    for x in -7i32..=7 {
        for y in -7i32..=7 {
            for z in -7i32..=7 {
                let r = x * x + y * y + z * z;
                if r == 25 || r == 50 {
                    v.push(DVec3::new(x as f64, y as f64, z as f64));
                }
            }
        }
    }
    v
}

/// One small random configuration of a given kind (0..6), in general or special position.
pub fn small_case(rng: &mut Rng, kind: u64) -> Vec<DVec3> {
    let n = 4 + rng.below(14) as usize;
    let mut pts: Vec<DVec3> = match kind {
        // Uniform in a cube.
        0 => (0..n)
            .map(|_| DVec3::new(rng.f64(), rng.f64(), rng.f64()))
            .collect(),
        // Small integer lattice: many coplanar and collinear subsets.
        1 => (0..n)
            .map(|_| DVec3::new(rng.below(3) as f64, rng.below(3) as f64, rng.below(3) as f64))
            .collect(),
        // Cospherical integer points.
        2 => {
            let all = cospherical_lattice();
            (0..n)
                .map(|_| all[rng.below(all.len() as u64) as usize])
                .collect()
        }
        // Points on the surface of a cube (coplanar groups) with corners.
        3 => (0..n)
            .map(|_| {
                let mut p = DVec3::new(rng.below(5) as f64, rng.below(5) as f64, rng.below(5) as f64);
                let axis = rng.below(3) as usize;
                p[axis] = if rng.below(2) == 0 { 0.0 } else { 4.0 };
                p
            })
            .collect(),
        // Thin spherical shell like an HPR image.
        4 => (0..n).map(|_| rng.unit() * (1.0 - 1e-5 * rng.f64())).collect(),
        // Random points plus a coplanar subset.
        _ => (0..n)
            .map(|i| {
                if i % 2 == 0 {
                    DVec3::new(rng.below(4) as f64, rng.below(4) as f64, 0.0)
                } else {
                    DVec3::new(rng.f64() * 3.0, rng.f64() * 3.0, rng.f64() * 2.0 - 1.0)
                }
            })
            .collect(),
    };
    // Duplicates.
    if rng.below(3) == 0 {
        for _ in 0..1 + rng.below(3) {
            let k = rng.below(pts.len() as u64) as usize;
            pts.push(pts[k]);
        }
    }
    pts
}
