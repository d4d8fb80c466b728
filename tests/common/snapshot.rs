//! Image snapshot comparison for tests: compare a rendered image with a reviewed golden PNG by
//! a stated metric, keep the actual and a difference image on failure, re-bless on request.
//!
//! Metric: a pixel differs when any channel differs by more than [`CHANNEL_TOLERANCE`] counts;
//! an image matches when at most [`MAX_DIFFERING_FRACTION`] of its pixels differ and the sizes
//! agree. A missing golden never passes: the actual image is written as `NAME.new.png`.

use std::path::{Path, PathBuf};

/// A channel difference above this (0..=255) makes a pixel count as different.
pub const CHANNEL_TOLERANCE: u8 = 8;
/// At most this fraction of pixels may differ (0.1 %).
pub const MAX_DIFFERING_FRACTION: f64 = 0.001;
/// Set to 1 to write the actual images as the new goldens (the same variable egui_kittest
/// reads, and the trajectory goldens: one re-bless switch for every golden).
pub const UPDATE_ENV: &str = "UPDATE_SNAPSHOTS";

/// How two images compare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    pub differing_pixels: u64,
    pub total_pixels: u64,
    /// The largest channel difference seen anywhere.
    pub max_channel_difference: u8,
}

impl Comparison {
    /// Whether the images match by the stated metric.
    pub fn passes(&self) -> bool {
        self.differing_pixels as f64 <= self.total_pixels as f64 * MAX_DIFFERING_FRACTION
    }
}

/// Compares two images of the same size; returns the metric and a difference image (differing
/// pixels in red over a faded copy of the actual image).
pub fn compare(
    expected: &image::RgbaImage,
    actual: &image::RgbaImage,
) -> (Comparison, image::RgbaImage) {
    let mut diff = image::RgbaImage::new(actual.width(), actual.height());
    let mut differing_pixels = 0;
    let mut max_channel_difference = 0;
    for ((e, a), d) in expected
        .pixels()
        .zip(actual.pixels())
        .zip(diff.pixels_mut())
    {
        let worst =
            e.0.iter()
                .zip(a.0)
                .map(|(x, y)| x.abs_diff(y))
                .max()
                .unwrap_or(0);
        max_channel_difference = max_channel_difference.max(worst);
        if worst > CHANNEL_TOLERANCE {
            differing_pixels += 1;
            *d = image::Rgba([255, 0, 0, 255]);
        } else {
            let gray = ((u16::from(a.0[0]) + u16::from(a.0[1]) + u16::from(a.0[2])) / 3) as u8;
            let faded = 200 + gray / 5;
            *d = image::Rgba([faded, faded, faded, 255]);
        }
    }
    let total_pixels = u64::from(actual.width()) * u64::from(actual.height());
    (
        Comparison {
            differing_pixels,
            total_pixels,
            max_channel_difference,
        },
        diff,
    )
}

/// Why a snapshot did not match.
#[derive(Debug, thiserror::Error)]
pub enum SnapshotError {
    #[error(
        "no golden {golden}; the actual image is in {actual} (review it, then rerun with UPDATE_SNAPSHOTS=1)"
    )]
    MissingGolden { golden: PathBuf, actual: PathBuf },
    #[error("{golden} is {expected:?} px but the actual image {actual} is {got:?} px")]
    SizeMismatch {
        golden: PathBuf,
        actual: PathBuf,
        expected: (u32, u32),
        got: (u32, u32),
    },
    #[error(
        "{golden}: {} of {} pixels differ by more than {CHANNEL_TOLERANCE} (max {}; allowed {:.3} %); \
         see {actual} and {diff}",
        .comparison.differing_pixels, .comparison.total_pixels, .comparison.max_channel_difference,
        MAX_DIFFERING_FRACTION * 100.0
    )]
    Differs {
        golden: PathBuf,
        actual: PathBuf,
        diff: PathBuf,
        comparison: Comparison,
    },
    #[error("snapshot file {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },
}

fn save(image: &image::RgbaImage, path: &Path) -> Result<(), SnapshotError> {
    image.save(path).map_err(|source| SnapshotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Checks `actual` against `dir/NAME.png`. With `UPDATE_SNAPSHOTS=1` it (re)writes the golden
/// instead. On failure writes `NAME.new.png` (and `NAME.diff.png`) beside the golden; on success
/// removes stale ones.
pub fn check(
    dir: &Path,
    name: &str,
    actual: &image::RgbaImage,
) -> Result<Comparison, SnapshotError> {
    let golden = dir.join(format!("{name}.png"));
    let new = dir.join(format!("{name}.new.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    if std::fs::create_dir_all(dir).is_err() {
        // The save below reports the problem with the path.
    }
    let update = std::env::var(UPDATE_ENV).is_ok_and(|v| v == "1" || v == "true");
    if update {
        save(actual, &golden)?;
        let _ = std::fs::remove_file(&new);
        let _ = std::fs::remove_file(&diff_path);
        let total = u64::from(actual.width()) * u64::from(actual.height());
        return Ok(Comparison {
            differing_pixels: 0,
            total_pixels: total,
            max_channel_difference: 0,
        });
    }
    if !golden.exists() {
        save(actual, &new)?;
        return Err(SnapshotError::MissingGolden {
            golden,
            actual: new,
        });
    }
    let expected = image::open(&golden)
        .map_err(|source| SnapshotError::Io {
            path: golden.clone(),
            source,
        })?
        .to_rgba8();
    if expected.dimensions() != actual.dimensions() {
        save(actual, &new)?;
        return Err(SnapshotError::SizeMismatch {
            golden,
            actual: new,
            expected: expected.dimensions(),
            got: actual.dimensions(),
        });
    }
    let (comparison, diff) = compare(&expected, actual);
    if comparison.passes() {
        let _ = std::fs::remove_file(&new);
        let _ = std::fs::remove_file(&diff_path);
        Ok(comparison)
    } else {
        save(actual, &new)?;
        save(&diff, &diff_path)?;
        Err(SnapshotError::Differs {
            golden,
            actual: new,
            diff: diff_path,
            comparison,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_metric_tolerates_small_and_rare_differences() {
        let a = image::RgbaImage::from_pixel(100, 100, image::Rgba([100, 100, 100, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, image::Rgba([108, 100, 100, 255])); // within tolerance
        b.put_pixel(1, 0, image::Rgba([200, 100, 100, 255])); // differs: 1 of 10 000 ≤ 0.1 %
        let (c, _) = compare(&a, &b);
        assert_eq!(c.differing_pixels, 1);
        assert!(c.passes());
        b.put_pixel(2, 0, image::Rgba([200, 100, 100, 255]));
        b.put_pixel(3, 0, image::Rgba([200, 100, 100, 255])); // 3 of 10 000, still ≤ 10
        let (c, diff) = compare(&a, &b);
        assert_eq!(c.differing_pixels, 3);
        assert!(c.passes());
        for x in 4..12 {
            b.put_pixel(x, 0, image::Rgba([0, 0, 0, 255]));
        }
        let (c, _) = compare(&a, &b);
        assert!(!c.passes());
        assert_eq!(diff.get_pixel(1, 0).0, [255, 0, 0, 255]);
    }
}
