//! PNG output of rendered frames.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::error::ImageError;

fn encoder_for(
    path: &Path,
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
) -> Result<png::Writer<BufWriter<File>>, ImageError> {
    let file = File::create(path).map_err(|source| ImageError::Io { path: path.to_path_buf(), source })?;
    let mut enc = png::Encoder::new(BufWriter::new(file), width, height);
    enc.set_color(color);
    enc.set_depth(depth);
    enc.write_header().map_err(|e| ImageError::Encode { path: path.to_path_buf(), message: e.to_string() })
}

fn check_len(got: usize, per_pixel: usize, width: u32, height: u32) -> Result<(), ImageError> {
    let expected = per_pixel * (width as usize) * (height as usize);
    if got != expected || expected == 0 {
        return Err(ImageError::Size { got, expected, width, height });
    }
    Ok(())
}

/// Writes an 8-bit RGB image (rows top-down).
pub fn save_png_rgb(path: impl AsRef<Path>, width: u32, height: u32, rgb: &[u8]) -> Result<(), ImageError> {
    let path = path.as_ref();
    check_len(rgb.len(), 3, width, height)?;
    let mut w = encoder_for(path, width, height, png::ColorType::Rgb, png::BitDepth::Eight)?;
    w.write_image_data(rgb).map_err(|e| ImageError::Encode { path: path.to_path_buf(), message: e.to_string() })
}

/// Writes an 8-bit grayscale image (rows top-down).
pub fn save_png_gray(path: impl AsRef<Path>, width: u32, height: u32, gray: &[u8]) -> Result<(), ImageError> {
    let path = path.as_ref();
    check_len(gray.len(), 1, width, height)?;
    let mut w = encoder_for(path, width, height, png::ColorType::Grayscale, png::BitDepth::Eight)?;
    w.write_image_data(gray).map_err(|e| ImageError::Encode { path: path.to_path_buf(), message: e.to_string() })
}

/// Writes depth as a 16-bit grayscale PNG in units of 0.1 mm (so 0–6.5535 m), saturating.
pub fn save_png_depth(path: impl AsRef<Path>, width: u32, height: u32, depth_m: &[f32]) -> Result<(), ImageError> {
    let path = path.as_ref();
    check_len(depth_m.len(), 1, width, height)?;
    let mut bytes = Vec::with_capacity(2 * depth_m.len());
    for &d in depth_m {
        let v = if d.is_finite() { (d as f64 * 1e4).round().clamp(0.0, 65535.0) as u16 } else { 0 };
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    let mut w = encoder_for(path, width, height, png::ColorType::Grayscale, png::BitDepth::Sixteen)?;
    w.write_image_data(&bytes).map_err(|e| ImageError::Encode { path: path.to_path_buf(), message: e.to_string() })
}
