//! The list of stage types, for `shapemorph stages` and error messages.

use serde::Serialize;

/// Which trait a stage implements; also the table of the spec's stage sections.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StageKind {
    /// A [`crate::FeatureDetector`] (spec section `detector`).
    Detector,
    /// A [`crate::Descriptor`] (spec section `descriptor`).
    Descriptor,
    /// A [`crate::Matcher`] (spec section `matcher`).
    Matcher,
    /// A [`crate::PathInterpolator`] (spec section `interpolator`).
    Interpolator,
    /// A [`crate::ContourAssigner`] (spec section `assigner`).
    Assigner,
}

impl StageKind {
    /// Every kind, in spec order.
    pub const ALL: [StageKind; 5] = [
        StageKind::Detector,
        StageKind::Descriptor,
        StageKind::Matcher,
        StageKind::Interpolator,
        StageKind::Assigner,
    ];

    /// The spec section that holds this kind of stage.
    ///
    /// ```
    /// assert_eq!(shapemorph_core::StageKind::Assigner.section(), "assigner");
    /// ```
    #[must_use]
    pub fn section(self) -> &'static str {
        match self {
            StageKind::Detector => "detector",
            StageKind::Descriptor => "descriptor",
            StageKind::Matcher => "matcher",
            StageKind::Interpolator => "interpolator",
            StageKind::Assigner => "assigner",
        }
    }

    /// The type tag a spec section without `type` takes: the paper's stage (and the default
    /// contour pairing).
    #[must_use]
    pub fn default_tag(self) -> &'static str {
        match self {
            StageKind::Detector => "ipan",
            StageKind::Descriptor => "covariance",
            StageKind::Matcher => "skip-dp",
            StageKind::Interpolator => "intrinsic",
            StageKind::Assigner => "procrustes",
        }
    }

    /// The kind whose spec section is `section`.
    #[must_use]
    pub fn from_section(section: &str) -> Option<StageKind> {
        StageKind::ALL.into_iter().find(|k| k.section() == section)
    }
}

impl std::fmt::Display for StageKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.section())
    }
}

/// A stage type's entry in the list: register one with [`register_stage!`](crate::register_stage).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct StageInfo {
    /// Which trait.
    pub kind: StageKind,
    /// The type tag a spec names it by.
    pub tag: &'static str,
    /// One line on what it does.
    pub summary: &'static str,
}

inventory::collect!(StageInfo);

/// Lists a stage type for `shapemorph stages`. Registration with typetag is what makes a
/// spec able to name the stage; this only describes it.
///
/// ```ignore
/// shapemorph_core::register_stage!(Detector, "ipan", "IPAN99 corners over every sample");
/// ```
#[macro_export]
macro_rules! register_stage {
    ($kind:ident, $tag:expr, $summary:expr) => {
        $crate::inventory::submit! {
            $crate::StageInfo { kind: $crate::StageKind::$kind, tag: $tag, summary: $summary }
        }
    };
}

/// Every listed stage type, sorted by kind then tag (registration order is unspecified).
#[must_use]
pub fn stages() -> Vec<StageInfo> {
    let mut v: Vec<StageInfo> = inventory::iter::<StageInfo>.into_iter().copied().collect();
    v.sort_by(|a, b| (a.kind, a.tag).cmp(&(b.kind, b.tag)));
    v.dedup_by(|a, b| a.kind == b.kind && a.tag == b.tag);
    v
}
