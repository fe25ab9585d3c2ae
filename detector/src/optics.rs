//! The optics of the camera model: a Gaussian point-spread function applied to a grey image,
//! on OpenCV (`GaussianBlur`, 8-bit fixed point, bit-exact whatever the thread count), with the
//! border replicated and the kernel's radius ⌈3σ⌉ (9 taps at σ = 1.2 px). Here because only this
//! crate may see OpenCV types; the camera model itself lives with the trial
//! (`trial/src/camera.rs`).

use opencv::core::{Mat, Size, BORDER_REPLICATE};
use opencv::imgproc;

use crate::DetectorError;

/// Largest σ accepted (px), as in the trial's settings: beyond it a 640×480 image is a flat grey.
pub const MAX_BLUR_SIGMA_PX: f64 = 20.0;

/// Blurs `gray` (row-major, `width` × `height`) in place with a Gaussian of `sigma_px`;
/// `scratch` is reused between calls (no allocation once sized). σ = 0 leaves the image as is.
pub fn gaussian_blur(gray: &mut [u8], width: u32, height: u32, sigma_px: f64, scratch: &mut Vec<u8>) -> Result<(), DetectorError> {
    if !(sigma_px.is_finite() && (0.0..=MAX_BLUR_SIGMA_PX).contains(&sigma_px)) {
        return Err(DetectorError::InvalidParams(format!("blur σ must be within [0, {MAX_BLUR_SIGMA_PX}] px, got {sigma_px}")));
    }
    crate::extract::validate_buffer(gray.len(), width, height)?;
    let expected = width as usize * height as usize;
    if sigma_px == 0.0 {
        return Ok(());
    }
    let radius = (3.0 * sigma_px).ceil() as i32;
    let ksize = Size::new(2 * radius + 1, 2 * radius + 1);
    scratch.resize(expected, 0);
    {
        let src = Mat::new_rows_cols_with_data(height as i32, width as i32, gray)?;
        let mut dst = Mat::new_rows_cols_with_data_mut(height as i32, width as i32, scratch.as_mut_slice())?;
        imgproc::gaussian_blur(&src, &mut dst, ksize, sigma_px, sigma_px, BORDER_REPLICATE)?;
    }
    gray.copy_from_slice(scratch);
    Ok(())
}

/// OpenCV's worker threads for this process (its parallel loops, e.g. the blur). A study with a
/// worker per core sets 1, so that workers do not contend; results do not depend on it.
pub fn set_threads(n: i32) -> Result<(), DetectorError> {
    opencv::core::set_num_threads(n)?;
    Ok(())
}
