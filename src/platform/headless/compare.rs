//! Perceptual image comparison with NVIDIA's FLIP (the metric wgpu's own tests use).

use super::Rgba;

/// FLIP statistics of one comparison, plus a heat-map of where the images differ.
pub struct FlipReport {
    /// Mean FLIP error over all pixels (0 = identical, 1 = opposite).
    pub mean: f32,
    /// 99th percentile of the per-pixel error.
    pub p99: f32,
    /// Largest per-pixel error.
    pub max: f32,
    /// Error map coloured with the magma palette.
    pub diff: Rgba,
}

fn to_rgb8(image: &Rgba) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(image.width(), image.height(), &rgb)
}

/// Compares `actual` against `reference` (alpha ignored). Sizes must match.
pub fn flip_compare(reference: &Rgba, actual: &Rgba) -> Result<FlipReport, String> {
    if reference.dimensions() != actual.dimensions() {
        return Err(format!(
            "size differs: reference is {:?}, actual is {:?}",
            reference.dimensions(),
            actual.dimensions()
        ));
    }
    let error = nv_flip::flip(
        to_rgb8(reference),
        to_rgb8(actual),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mut pool = nv_flip::FlipPool::from_image(&error);
    let heat = error.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let diff: Rgba = image::ImageBuffer::from_fn(reference.width(), reference.height(), |x, y| {
        let i = 3 * (y * reference.width() + x) as usize;
        image::Rgba([heat[i], heat[i + 1], heat[i + 2], 255])
    });
    Ok(FlipReport {
        mean: pool.mean(),
        p99: pool.get_percentile(0.99, true),
        max: pool.max_value(),
        diff,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gradient(shift: u8) -> Rgba {
        image::ImageBuffer::from_fn(32, 32, |x, y| {
            image::Rgba([(x * 8) as u8, (y * 8) as u8, shift, 255])
        })
    }

    #[test]
    fn identical_images_score_zero_and_different_ones_do_not() {
        let same = flip_compare(&gradient(0), &gradient(0)).expect("same size");
        assert_eq!(same.mean, 0.0);
        let other = flip_compare(&gradient(0), &gradient(200)).expect("same size");
        assert!(other.mean > 0.05, "mean {}", other.mean);
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let small = Rgba::new(4, 4);
        assert!(flip_compare(&small, &gradient(0)).is_err());
    }
}
