//! The splatting canvas: antialiased round dots composited by multiplying the
//! background's transmittance, so that overlapping dots go darker, like ink.

/// A floating-point RGB canvas holding, per pixel and channel, the fraction of the white
/// background that still shows through (1 = white, 0 = black).
pub(crate) struct Canvas {
    width: usize,
    height: usize,
    /// Row-major, 3 values per pixel.
    light: Vec<f32>,
}

impl Canvas {
    /// A white canvas.
    pub(crate) fn new(width: u32, height: u32) -> Canvas {
        let (width, height) = (width as usize, height as usize);
        Canvas {
            width,
            height,
            light: vec![1.0; width * height * 3],
        }
    }

    /// Splats a round dot of radius `r` pixels centred at the continuous position
    /// (`x`, `y`) (pixel `(i, j)` covers `[i, i+1) x [j, j+1)`).
    ///
    /// Coverage of a pixel is `clamp(r + 0.5 - d, 0, 1)`, where `d` is the distance from
    /// the pixel's centre to the dot's centre: a one-pixel-wide linear ramp across the rim,
    /// whose integral over the plane is `π (r² + 1/12)`. For small dots (`r < 2`), where
    /// sampling that ramp at pixel centres is coarse, the coverages are rescaled so that they
    /// sum to the disc's area `π r²` wherever the dot falls, which keeps the tone of a
    /// stippled area even. Each channel's transmittance is multiplied by
    /// `1 - coverage * absorb[channel]`.
    #[inline]
    pub(crate) fn splat(&mut self, x: f32, y: f32, r: f32, absorb: [f32; 3]) {
        let outer = r + 0.5;
        let inner2 = if r > 0.5 { (r - 0.5) * (r - 0.5) } else { -1.0 };
        let outer2 = outer * outer;
        let coverage = |ix: f32, iy: f32| {
            let (dx, dy) = (ix + 0.5 - x, iy + 0.5 - y);
            let d2 = dx * dx + dy * dy;
            if d2 >= outer2 {
                0.0
            } else if d2 <= inner2 {
                1.0
            } else {
                (outer - d2.sqrt()).min(1.0)
            }
        };
        // The covered pixels' centres lie in (x - outer, x + outer).
        let (ux0, ux1) = ((x - outer - 0.5).ceil(), (x + outer - 0.5).floor());
        let (uy0, uy1) = ((y - outer - 0.5).ceil(), (y + outer - 0.5).floor());
        let (w, h) = (self.width as f32, self.height as f32);
        let (x0, x1, y0, y1) = (ux0.max(0.0), ux1.min(w - 1.0), uy0.max(0.0), uy1.min(h - 1.0));
        if !(x0 <= x1 && y0 <= y1) {
            return;
        }
        let gain = if r < 2.0 {
            let mut sum = 0.0;
            let mut iy = uy0;
            while iy <= uy1 {
                let mut ix = ux0;
                while ix <= ux1 {
                    sum += coverage(ix, iy);
                    ix += 1.0;
                }
                iy += 1.0;
            }
            if sum > 0.0 {
                std::f32::consts::PI * r * r / sum
            } else {
                1.0
            }
        } else {
            1.0
        };
        let (x0, x1, y0, y1) = (x0 as usize, x1 as usize, y0 as usize, y1 as usize);
        for iy in y0..=y1 {
            let row = iy * self.width;
            for ix in x0..=x1 {
                let c = coverage(ix as f32, iy as f32);
                if c <= 0.0 {
                    continue;
                }
                let c = (c * gain).min(1.0);
                let o = (row + ix) * 3;
                let px = &mut self.light[o..o + 3];
                px[0] *= 1.0 - c * absorb[0];
                px[1] *= 1.0 - c * absorb[1];
                px[2] *= 1.0 - c * absorb[2];
            }
        }
    }

    /// Total absorbed light `Σ (1 - transmittance)` of channel 0 (for tests).
    #[cfg(test)]
    pub(crate) fn darkness(&self) -> f64 {
        self.light.chunks(3).map(|p| 1.0 - f64::from(p[0])).sum()
    }

    /// Converts to 8-bit RGB (rounding), row-major.
    pub(crate) fn to_rgb8(&self) -> Vec<u8> {
        self.light
            .iter()
            .map(|&v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` sub-pixel offsets on a regular 5 × ⌈n/5⌉ grid over the pixel (every phase of the
    /// disc against the pixel grid, without a generator of its own).
    fn offsets(n: usize) -> impl Iterator<Item = (f32, f32)> {
        let rows = n.div_ceil(5);
        (0..n).map(move |k| {
            (
                (k % 5) as f32 / 5.0 + 0.1,
                (k / 5) as f32 / rows as f32 + 0.5 / rows as f32,
            )
        })
    }

    #[test]
    fn coverage_sums_to_the_disc_area() {
        for r in [0.6f32, 1.0, 1.5, 2.0, 3.0, 7.5] {
            for (fx, fy) in offsets(20) {
                let mut c = Canvas::new(40, 40);
                c.splat(20.0 + fx, 20.0 + fy, r, [1.0, 1.0, 1.0]);
                let area = std::f64::consts::PI * f64::from(r * r);
                let got = c.darkness();
                // Below r = 2 the coverage is normalised to the disc's area; above, the linear
                // ramp's area error falls as 1/r² and 0.2/r² bounds it at every phase (the worst
                // over a 50 × 50 grid of offsets: 4.3% at r = 2, 2.0% at r = 3, 0.25% at 7.5).
                let tol = if r < 2.0 { 0.02 } else { 0.2 / f64::from(r * r) };
                assert!(
                    (got / area - 1.0).abs() < tol,
                    "r = {r}, offset ({fx}, {fy}): coverage {got} vs disc area {area}"
                );
            }
        }
    }

    #[test]
    fn dots_are_clipped_at_the_border() {
        let mut c = Canvas::new(8, 8);
        c.splat(-0.5, 4.0, 2.0, [1.0; 3]);
        c.splat(8.4, 8.4, 2.0, [1.0; 3]);
        c.splat(-100.0, 4.0, 2.0, [1.0; 3]);
        c.splat(4.0, 1e9, 2.0, [1.0; 3]);
        let d = c.darkness();
        assert!(d > 1.0 && d < 2.0 * std::f64::consts::PI * 4.0);
    }

    #[test]
    fn overlapping_dots_darken_multiplicatively() {
        let mut c = Canvas::new(9, 9);
        c.splat(4.5, 4.5, 2.0, [0.5; 3]);
        assert_eq!(c.light[(4 * 9 + 4) * 3], 0.5);
        c.splat(4.5, 4.5, 2.0, [0.5; 3]);
        assert_eq!(c.light[(4 * 9 + 4) * 3], 0.25);
        assert_eq!(c.to_rgb8()[(4 * 9 + 4) * 3], 64);
        assert_eq!(c.to_rgb8()[0], 255);
    }
}
