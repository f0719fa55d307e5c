//! The methods compared: the paper's pipeline, the flubber-style baseline, the sample-level
//! DP baseline, and the [`centroid`] contour assigner (flubber's piece order).

pub mod centroid;

use shapemorph::Pipeline;

use crate::experiments::Res;

/// The paper's pipeline (the default one).
#[must_use]
pub fn paper() -> Pipeline {
    shapemorph::default_pipeline()
}

/// The paper's pipeline under `pose = "free"` (any rotation, scale and position), for the
/// protocols that turn their copies at random.
#[must_use]
pub fn paper_free() -> Pipeline {
    Pipeline {
        pose: shapemorph::Pose::Free,
        ..paper()
    }
}

/// The flubber-style baseline pipeline.
#[must_use]
pub fn flubber() -> Pipeline {
    shapemorph::flubber_pipeline()
}

/// The sample-level DP baseline at `samples` samples a contour.
///
/// # Errors
/// When its stages are not linked in.
pub fn sample_dp(samples: usize) -> Res<Pipeline> {
    Pipeline::from_toml(&format!(
        "[sampling]\nsamples = {samples}\n[detector]\ntype = \"every-sample\"\n\
         [descriptor]\ntype = \"turning-angle\"\n[matcher]\ntype = \"sample-dp\"\n[interpolator]\ntype = \"linear\"\n"
    ))
    .map_err(|e| format!("the sample-level DP baseline is not available: {e}"))
}
