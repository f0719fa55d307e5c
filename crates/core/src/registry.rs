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

/// Every stage type linked into the program, sorted by kind then tag: the ones described
/// with [`register_stage!`](crate::register_stage), and every other type typetag can build
/// from a spec (a `#[typetag::serde]` impl not passed to `register_stage!`), whose summary is
/// then [`UNLISTED`]. So a spec's "known types" and `shapemorph stages` always name every
/// stage that a spec can use.
///
/// ```
/// // The core alone links no stage (the `shapemorph` facade links the bundled ones).
/// assert!(shapemorph_core::stages().iter().all(|s| !s.tag.is_empty()));
/// ```
#[must_use]
pub fn stages() -> Vec<StageInfo> {
    let mut v: Vec<StageInfo> = inventory::iter::<StageInfo>.into_iter().copied().collect();
    for kind in StageKind::ALL {
        for tag in linked_tags(kind) {
            if !v.iter().any(|s| s.kind == kind && s.tag == *tag) {
                v.push(StageInfo {
                    kind,
                    tag,
                    summary: UNLISTED,
                });
            }
        }
    }
    v.sort_by(|a, b| (a.kind, a.tag).cmp(&(b.kind, b.tag)));
    v.dedup_by(|a, b| a.kind == b.kind && a.tag == b.tag);
    v
}

/// The summary [`stages`] gives a linked stage type that was not passed to
/// [`register_stage!`](crate::register_stage).
pub const UNLISTED: &str = "(no summary: not passed to register_stage!)";

/// The linked stage types that were not passed to [`register_stage!`](crate::register_stage):
/// call it in a test of a crate that adds stages, so that forgetting the summary is caught.
///
/// ```
/// assert!(shapemorph_core::unlisted_stages().is_empty());
/// ```
#[must_use]
pub fn unlisted_stages() -> Vec<StageInfo> {
    stages()
        .into_iter()
        .filter(|s| s.summary == UNLISTED)
        .collect()
}

/// The tags typetag can deserialize for `kind`, found by asking it for a tag no stage has:
/// serde's "unknown variant" error lists the registered ones. Computed once per kind.
fn linked_tags(kind: StageKind) -> &'static [&'static str] {
    use crate::assign::ContourAssigner;
    use crate::stage::{Descriptor, FeatureDetector, Matcher, PathInterpolator};
    use std::sync::OnceLock;
    static TAGS: [OnceLock<Vec<&'static str>>; 5] = [const { OnceLock::new() }; 5];
    let k = StageKind::ALL.iter().position(|&x| x == kind).unwrap_or(0);
    TAGS[k].get_or_init(|| {
        let probe = serde_json::json!({ "type": "\u{1}no stage has this tag" });
        // The error of deserializing that tag as a boxed stage of kind `T`.
        fn refusal<T: ?Sized>(probe: serde_json::Value) -> String
        where
            Box<T>: serde::de::DeserializeOwned,
        {
            serde_json::from_value::<Box<T>>(probe)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        }
        let message = match kind {
            StageKind::Detector => refusal::<dyn FeatureDetector>(probe),
            StageKind::Descriptor => refusal::<dyn Descriptor>(probe),
            StageKind::Matcher => refusal::<dyn Matcher>(probe),
            StageKind::Interpolator => refusal::<dyn PathInterpolator>(probe),
            StageKind::Assigner => refusal::<dyn ContourAssigner>(probe),
        };
        expected_variants(&message)
            .into_iter()
            .map(|t| &*Box::leak(t.into_boxed_str()))
            .collect()
    })
}

/// The backquoted names after "expected" in serde's unknown-variant message (`expected `a``,
/// `expected `a` or `b``, `expected one of `a`, `b`, `c``; none for "there are no variants").
fn expected_variants(message: &str) -> Vec<String> {
    let Some(at) = message.find(", expected ") else {
        return Vec::new();
    };
    message[at..]
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_variant_lists_are_read() {
        assert_eq!(
            expected_variants("unknown variant `x`, expected `a` or `b`"),
            ["a", "b"]
        );
        assert_eq!(
            expected_variants("unknown variant `x`, expected one of `a`, `b/c`, `d`"),
            ["a", "b/c", "d"]
        );
        assert_eq!(
            expected_variants("unknown variant `x`, expected `a`"),
            ["a"]
        );
        assert!(expected_variants("unknown variant `x`, there are no variants").is_empty());
    }
}
