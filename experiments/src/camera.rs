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

fn kernel(sigma: f64) -> Vec<f64> {
    let r = (3.0 * sigma).ceil() as i64;
    let mut k: Vec<f64> = (-r..=r).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let s: f64 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= s);
    k
}

fn blur(gray: &mut [u8], w: usize, h: usize, sigma: f64) {
    let k = kernel(sigma);
    let r = (k.len() / 2) as i64;
    let mut tmp = vec![0.0f64; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for (i, kv) in k.iter().enumerate() {
                let xx = (x as i64 + i as i64 - r).clamp(0, w as i64 - 1) as usize;
                acc += kv * gray[y * w + xx] as f64;
            }
            tmp[y * w + x] = acc;
        }
    }
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for (i, kv) in k.iter().enumerate() {
                let yy = (y as i64 + i as i64 - r).clamp(0, h as i64 - 1) as usize;
                acc += kv * tmp[yy * w + x];
            }
            gray[y * w + x] = acc.round().clamp(0.0, 255.0) as u8;
        }
    }
}
