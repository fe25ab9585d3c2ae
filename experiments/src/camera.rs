//! The in-hand camera's sensor model, applied to the renderer's ideal image before detection.
//!
//! The renderer draws edges one pixel sharp (no multisampling). A real camera's optics blur them
//! over a few pixels (the soft borders of the paper's Fig. 3) and its sensor adds noise. Both are
//! modelled: a Gaussian point-spread function of standard deviation `blur_sigma_px` (separable
//! convolution, clamped borders) and additive Gaussian noise of `noise_sigma` gray levels from a
//! seeded generator, so a frame is reproducible from its seed. Assumptions (no camera is
//! specified in the paper): σ_blur = 1.2 px, a sharp but not perfect lens at 640×480; noise
//! σ = 2 gray levels, a well-lit industrial sensor.

use rand::Rng;
use rand_distr::{Distribution, Normal};

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CameraModel {
    pub blur_sigma_px: f64,
    pub noise_sigma: f64,
}

impl Default for CameraModel {
    fn default() -> Self {
        CameraModel { blur_sigma_px: 1.2, noise_sigma: 2.0 }
    }
}

impl CameraModel {
    pub const IDEAL: CameraModel = CameraModel { blur_sigma_px: 0.0, noise_sigma: 0.0 };

    /// Applies blur and noise to a grayscale image in place.
    pub fn apply(&self, gray: &mut [u8], width: usize, height: usize, rng: &mut impl Rng) {
        if gray.len() != width * height || width == 0 || height == 0 {
            return;
        }
        if self.blur_sigma_px > 0.0 {
            blur(gray, width, height, self.blur_sigma_px);
        }
        if self.noise_sigma > 0.0 {
            if let Ok(normal) = Normal::new(0.0, self.noise_sigma) {
                for p in gray.iter_mut() {
                    let v = *p as f64 + normal.sample(rng);
                    *p = v.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
    }
}

/// Integer kernel (weights summing to 2^12) of a sampled Gaussian, radius ⌈3σ⌉.
fn kernel(sigma: f64) -> Vec<u32> {
    let r = (3.0 * sigma).ceil() as i64;
    let k: Vec<f64> = (-r..=r).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let s: f64 = k.iter().sum();
    let mut q: Vec<u32> = k.iter().map(|v| (v / s * 4096.0).round() as u32).collect();
    // Put the rounding remainder on the centre so the weights sum to exactly 4096.
    let total: i64 = q.iter().map(|&v| v as i64).sum();
    let c = q.len() / 2;
    q[c] = (q[c] as i64 + 4096 - total) as u32;
    q
}

/// Separable Gaussian blur in fixed point (12-bit weights), borders clamped.
fn blur(gray: &mut [u8], w: usize, h: usize, sigma: f64) {
    let k = kernel(sigma);
    let r = k.len() / 2;
    let mut tmp = vec![0u16; w * h];
    for y in 0..h {
        let row = &gray[y * w..(y + 1) * w];
        let out = &mut tmp[y * w..(y + 1) * w];
        for x in 0..w {
            let mut acc = 0u32;
            if x >= r && x + r < w {
                for (i, &kv) in k.iter().enumerate() {
                    acc += kv * row[x + i - r] as u32;
                }
            } else {
                for (i, &kv) in k.iter().enumerate() {
                    let xx = (x as i64 + i as i64 - r as i64).clamp(0, w as i64 - 1) as usize;
                    acc += kv * row[xx] as u32;
                }
            }
            // 8 extra bits of precision for the second pass.
            out[x] = ((acc + 8) >> 4) as u16;
        }
    }
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0u64;
            for (i, &kv) in k.iter().enumerate() {
                let yy = (y as i64 + i as i64 - r as i64).clamp(0, h as i64 - 1) as usize;
                acc += kv as u64 * tmp[yy * w + x] as u64;
            }
            gray[y * w + x] = ((acc + (1 << 19)) >> 20).min(255) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_a_flat_image_and_spreads_an_edge() {
        let (w, h) = (64, 48);
        let mut flat = vec![137u8; w * h];
        blur(&mut flat, w, h, 1.2);
        assert!(flat.iter().all(|&v| v == 137));
        let mut edge: Vec<u8> = (0..w * h).map(|i| if i % w < 32 { 20 } else { 220 }).collect();
        blur(&mut edge, w, h, 1.2);
        let row = &edge[10 * w..11 * w];
        assert!(row[31] > 20 && row[31] < 120 && row[32] > 120 && row[32] < 220, "{:?}", &row[28..36]);
        assert_eq!((row[0], row[63]), (20, 220));
    }
}
