//! The 8-bit RGB image and its PNG encoding.

use std::io::{self, Write};
use std::path::Path;

/// An 8-bit RGB image, row-major, top row first.
///
/// ```
/// use pitsil::render::Image;
/// let img = Image::new_white(3, 2);
/// assert_eq!(img.rgb.len(), 3 * 2 * 3);
/// assert_eq!(img.pixel(2, 1), [255, 255, 255]);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes: red, green, blue of each pixel.
    pub rgb: Vec<u8>,
}

impl Image {
    /// A white image.
    ///
    /// ```
    /// let img = pitsil::render::Image::new_white(4, 4);
    /// assert!(img.rgb.iter().all(|&b| b == 255));
    /// ```
    pub fn new_white(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        }
    }

    /// The colour of pixel (`x`, `y`), `x` from the left and `y` from the top.
    ///
    /// # Panics
    /// If the pixel is outside the image.
    ///
    /// ```
    /// let mut img = pitsil::render::Image::new_white(2, 2);
    /// img.rgb[3..6].copy_from_slice(&[1, 2, 3]); // pixel (1, 0)
    /// assert_eq!(img.pixel(1, 0), [1, 2, 3]);
    /// ```
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        let o = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[o], self.rgb[o + 1], self.rgb[o + 2]]
    }
}

/// Encodes `img` as an 8-bit RGB PNG.
///
/// # Panics
/// If the image is empty or `rgb` does not hold `width * height * 3` bytes.
///
/// ```
/// use pitsil::render::{decode_png, encode_png, Image};
/// let img = Image::new_white(5, 3);
/// let png = encode_png(&img);
/// assert_eq!(&png[1..4], b"PNG");
/// assert_eq!(decode_png(&png).unwrap(), img);
/// ```
pub fn encode_png(img: &Image) -> Vec<u8> {
    try_encode_png(img).unwrap_or_else(|e| panic!("cannot encode the image as PNG: {e}"))
}

fn try_encode_png(img: &Image) -> io::Result<Vec<u8>> {
    let expected = img.width as usize * img.height as usize * 3;
    if img.width == 0 || img.height == 0 || img.rgb.len() != expected {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "a {}x{} image needs {expected} bytes, has {}",
                img.width,
                img.height,
                img.rgb.len()
            ),
        ));
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, img.width, img.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer.write_image_data(&img.rgb).map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

/// Encodes `frames` (all of one size) as an animated PNG (APNG) looping forever, each frame
/// shown for `delay_ms` milliseconds (1 to 65535). The first frame is also the default image,
/// so viewers without APNG support show it.
///
/// ```
/// use pitsil::render::{encode_apng, Image};
/// let frames = vec![Image::new_white(4, 4); 3];
/// let bytes = encode_apng(&frames, 100).unwrap();
/// assert!(bytes.windows(4).any(|w| w == b"acTL"));
/// assert_eq!(bytes.windows(4).filter(|w| *w == b"fcTL").count(), 3);
/// ```
pub fn encode_apng(frames: &[Image], delay_ms: u16) -> io::Result<Vec<u8>> {
    let first = frames
        .first()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "an animation needs a frame"))?;
    for f in frames {
        let expected = f.width as usize * f.height as usize * 3;
        if (f.width, f.height) != (first.width, first.height)
            || f.width == 0
            || f.height == 0
            || f.rgb.len() != expected
        {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "the frames of an animation must be non-empty and of one size",
            ));
        }
    }
    let count = u32::try_from(frames.len()).map_err(io::Error::other)?;
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, first.width, first.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_animated(count, 0).map_err(io::Error::other)?;
    encoder
        .set_frame_delay(delay_ms.max(1), 1000)
        .map_err(io::Error::other)?;
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    for f in frames {
        writer.write_image_data(&f.rgb).map_err(io::Error::other)?;
    }
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

/// Decodes every frame of an (animated) 8-bit RGB PNG written by [`encode_apng`] (or the single
/// image of a plain PNG).
///
/// ```
/// use pitsil::render::{decode_apng_frames, encode_apng, Image};
/// let mut b = Image::new_white(2, 2);
/// b.rgb[0] = 0;
/// let frames = vec![Image::new_white(2, 2), b];
/// assert_eq!(decode_apng_frames(&encode_apng(&frames, 50).unwrap()).unwrap(), frames);
/// ```
pub fn decode_apng_frames(bytes: &[u8]) -> io::Result<Vec<Image>> {
    let mut reader = png::Decoder::new(io::Cursor::new(bytes))
        .read_info()
        .map_err(io::Error::other)?;
    let count = reader.info().animation_control().map_or(1, |a| a.num_frames);
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| io::Error::other("the PNG is too large"))?;
    let mut frames = Vec::new();
    for _ in 0..count {
        let mut buf = vec![0; size];
        let info = reader.next_frame(&mut buf).map_err(io::Error::other)?;
        if (info.color_type, info.bit_depth) != (png::ColorType::Rgb, png::BitDepth::Eight) {
            return Err(io::Error::other("expected 8-bit RGB frames"));
        }
        buf.truncate(info.buffer_size());
        frames.push(Image {
            width: info.width,
            height: info.height,
            rgb: buf,
        });
    }
    Ok(frames)
}

/// Writes `img` as a PNG file at `path` through a [`pitsil_io::StagedFile`], so that a
/// failure leaves no partial file at `path`.
///
/// ```
/// use pitsil::render::{write_png, Image};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("white.png");
/// write_png(&path, &Image::new_white(8, 8)).unwrap();
/// assert!(std::fs::metadata(&path).unwrap().len() > 0);
/// ```
pub fn write_png(path: &Path, img: &Image) -> io::Result<()> {
    let bytes = try_encode_png(img)?;
    let (staged, mut file) = pitsil_io::StagedFile::create(path)?;
    file.write_all(&bytes)?;
    drop(file);
    staged.commit()
}

/// Decodes the first frame (the default image) of an 8-bit RGB or RGBA PNG (alpha is
/// dropped), for tests and tools that read back what [`encode_png`] wrote.
///
/// ```
/// use pitsil::render::{decode_png, encode_png, Image};
/// let img = Image::new_white(3, 2);
/// assert_eq!(decode_png(&encode_png(&img)).unwrap(), img);
/// assert!(decode_png(b"not a png").is_err());
/// ```
pub fn decode_png(bytes: &[u8]) -> io::Result<Image> {
    let mut reader = png::Decoder::new(io::Cursor::new(bytes))
        .read_info()
        .map_err(io::Error::other)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| io::Error::other("the PNG is too large"))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(io::Error::other)?;
    buf.truncate(info.buffer_size());
    let rgb = match (info.color_type, info.bit_depth) {
        (png::ColorType::Rgb, png::BitDepth::Eight) => buf,
        (png::ColorType::Rgba, png::BitDepth::Eight) => {
            buf.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
        }
        (c, d) => {
            return Err(io::Error::other(format!(
                "expected an 8-bit RGB or RGBA PNG, not {c:?} {d:?}"
            )))
        }
    };
    Ok(Image {
        width: info.width,
        height: info.height,
        rgb,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips() {
        let mut img = Image::new_white(7, 5);
        for (i, v) in img.rgb.iter_mut().enumerate() {
            *v = (i * 37 % 256) as u8;
        }
        let bytes = encode_png(&img);
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(decode_png(&bytes).unwrap(), img);

        let dir = std::env::temp_dir().join(format!("pitsil-render-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.png");
        write_png(&path, &img).unwrap();
        assert_eq!(decode_png(&std::fs::read(&path).unwrap()).unwrap(), img);
        // Only the final file is left in the folder.
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.png")]);
        // A broken image fails without touching the existing file.
        let broken = Image {
            width: 3,
            height: 3,
            rgb: vec![0; 5],
        };
        assert!(write_png(&path, &broken).is_err());
        assert_eq!(decode_png(&std::fs::read(&path).unwrap()).unwrap(), img);
        assert!(write_png(&dir.join("missing-folder").join("x.png"), &img).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
