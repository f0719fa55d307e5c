//! The four stage traits and the plain values that flow between them.

use std::fmt::Debug;

use kurbo::Point;
use serde::{Deserialize, Serialize};

use crate::error::{Error, SpecError};
use crate::sampling::SampledContour;

/// What kind of feature point a detector found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureKind {
    /// A corner: a sharp turn found by the detector.
    Corner,
    /// An end of an open contour (always a feature).
    Endpoint,
    /// A point added so that the polygon through the features approximates a smooth contour.
    Virtual,
}

/// A feature point: an index into the samples of a [`SampledContour`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    /// Index of the sample, in processing order.
    pub index: usize,
    /// Corner, endpoint or virtual.
    pub kind: FeatureKind,
    /// Detector-specific strength (IPAN: sharpness `π - α` in radians; 0 where meaningless).
    pub strength: f64,
}

/// Per-feature descriptor values: one row per feature, columns named.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Descriptors {
    /// Column names, in the paper's words (`feature_variation`, ...).
    pub names: Vec<String>,
    /// One row per feature, in feature order.
    pub rows: Vec<Vec<f64>>,
}

impl Descriptors {
    /// Number of features described.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether no feature is described.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Index of the column called `name`.
    #[must_use]
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// A dense row-major matrix of costs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostMatrix {
    /// Number of rows (source features).
    pub rows: usize,
    /// Number of columns (target features).
    pub cols: usize,
    /// `rows * cols` values, row-major.
    pub data: Vec<f64>,
}

impl CostMatrix {
    /// A matrix filled by `f(i, j)`.
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> f64) -> Self {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        CostMatrix { rows, cols, data }
    }

    /// The cost at row `i`, column `j`.
    #[must_use]
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.cols + j]
    }
}

/// What a matcher needs from a descriptor: the source-target similarity cost of every pair
/// and the discard cost of every feature (paper §3.1, §3.2).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostTables {
    /// `SimCost(S_i, T_j)`, `m x n`.
    pub similarity: CostMatrix,
    /// `DisCost(S_i)`, length `m`.
    pub discard_source: Vec<f64>,
    /// `DisCost(T_j)`, length `n`.
    pub discard_target: Vec<f64>,
}

impl CostTables {
    /// Checks the shapes agree and every cost is a number that is not negative.
    ///
    /// ```
    /// use shapemorph_core::{CostMatrix, CostTables, CostTablesError};
    /// let mut t = CostTables {
    ///     similarity: CostMatrix::from_fn(2, 3, |i, j| (i + j) as f64),
    ///     discard_source: vec![1.0; 2],
    ///     discard_target: vec![1.0; 3],
    /// };
    /// assert!(t.check().is_ok());
    /// t.similarity.data[4] = f64::NAN;
    /// let e = t.check().unwrap_err();
    /// assert!(matches!(e, CostTablesError::BadCost { table: "similarity", index: 4, .. }));
    /// assert_eq!(t.check().unwrap_err().to_string(), "similarity cost 4 is NaN, not a number >= 0");
    /// ```
    pub fn check(&self) -> Result<(), CostTablesError> {
        let m = self.discard_source.len();
        let n = self.discard_target.len();
        if self.similarity.rows != m
            || self.similarity.cols != n
            || self.similarity.data.len() != m.saturating_mul(n)
        {
            return Err(CostTablesError::Shape {
                rows: self.similarity.rows,
                cols: self.similarity.cols,
                values: self.similarity.data.len(),
                sources: m,
                targets: n,
            });
        }
        let tables: [(&'static str, &[f64]); 3] = [
            ("similarity", &self.similarity.data),
            ("source discard", &self.discard_source),
            ("target discard", &self.discard_target),
        ];
        for (table, costs) in tables {
            if let Some(index) = costs.iter().position(|c| c.is_nan() || *c < 0.0) {
                return Err(CostTablesError::BadCost {
                    table,
                    index,
                    value: costs[index],
                });
            }
        }
        Ok(())
    }
}

/// What is wrong with a [`CostTables`] ([`CostTables::check`]): a descriptor's output, so
/// the pipeline reports it as that descriptor's failure, naming its type tag.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum CostTablesError {
    /// The similarity matrix and the discard costs disagree in size.
    Shape {
        /// Rows of the similarity matrix.
        rows: usize,
        /// Columns of the similarity matrix.
        cols: usize,
        /// Values it holds.
        values: usize,
        /// Source discard costs.
        sources: usize,
        /// Target discard costs.
        targets: usize,
    },
    /// A cost is NaN or negative.
    BadCost {
        /// `"similarity"`, `"source discard"` or `"target discard"`.
        table: &'static str,
        /// Index of the cost in its table (row-major for the similarity matrix).
        index: usize,
        /// The cost.
        value: f64,
    },
}

impl std::fmt::Display for CostTablesError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            CostTablesError::Shape {
                rows,
                cols,
                values,
                sources,
                targets,
            } => write!(
                f,
                "cost tables disagree: similarity {rows}x{cols} ({values} values), {sources} source and {targets} target discard costs"
            ),
            CostTablesError::BadCost {
                table,
                index,
                value,
            } => write!(f, "{table} cost {index} is {value}, not a number >= 0"),
        }
    }
}

impl std::error::Error for CostTablesError {}

/// What the matcher is asked to solve.
#[derive(Clone, Copy, Debug)]
pub struct MatchProblem<'a> {
    /// Whether both contours are closed (both open otherwise).
    pub closed: bool,
    /// Costs with both contours in processing order.
    pub forward: &'a CostTables,
    /// Open contours only: costs against the target traversed backwards, whose feature `k`
    /// is the target's feature `n - 1 - k` (convexity flipped, left and right swapped).
    pub reversed: Option<&'a CostTables>,
}

/// A matched pair of features (indices into each side's feature list, in processing order).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeaturePair {
    /// Source feature index.
    pub source: usize,
    /// Target feature index (always in the target's own order, also when reversed).
    pub target: usize,
    /// `SimCost` of the pair.
    pub cost: f64,
}

/// Which alignment of the two contours the matcher chose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Alignment {
    /// Closed contours: the features the path starts from.
    Cyclic {
        /// Source feature the path starts at.
        source_start: usize,
        /// Target feature the path starts at.
        target_start: usize,
    },
    /// Open contours: whether the target was traversed backwards.
    Open {
        /// The target runs from its last feature to its first.
        reversed: bool,
    },
}

/// A matcher's answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Matching {
    /// Pairs in path order (monotone along both contours, cyclically for closed ones). A
    /// feature may appear in several pairs (one-to-many steps); the core resolves that.
    pub pairs: Vec<FeaturePair>,
    /// Source features left unmatched, ascending.
    pub discarded_source: Vec<usize>,
    /// Target features left unmatched, ascending.
    pub discarded_target: Vec<usize>,
    /// Total cost of the path.
    pub cost: f64,
    /// The winning shift or orientation.
    pub alignment: Alignment,
}

impl Matching {
    /// A matching of `pairs` between `m` source and `n` target features, with every feature
    /// that no pair names listed as discarded.
    #[must_use]
    pub fn from_pairs(
        pairs: Vec<FeaturePair>,
        m: usize,
        n: usize,
        cost: f64,
        alignment: Alignment,
    ) -> Matching {
        let mut used_s = vec![false; m];
        let mut used_t = vec![false; n];
        for p in &pairs {
            if let Some(u) = used_s.get_mut(p.source) {
                *u = true;
            }
            if let Some(u) = used_t.get_mut(p.target) {
                *u = true;
            }
        }
        Matching {
            pairs,
            discarded_source: (0..m).filter(|&i| !used_s[i]).collect(),
            discarded_target: (0..n).filter(|&j| !used_t[j]).collect(),
            cost,
            alignment,
        }
    }
}

/// Chooses feature points among the samples of a contour.
///
/// # Writing a stage
///
/// Every stage trait works the same way; this is a complete detector of a crate of one's
/// own. Its `Cargo.toml` needs the stage's serde and the type registry:
///
/// ```toml
/// [dependencies]
/// shapemorph = "0.1"
/// serde = { version = "1", features = ["derive"] }
/// typetag = "0.2"
/// ```
///
/// The parameters are the struct's fields (they are the spec section's fields), the type
/// tag is `#[typetag::serde(name = ..)]`, and [`register_stage!`](crate::register_stage)
/// gives `shapemorph stages` and spec errors a summary of it. Name third-party stages
/// `crate-name/stage-name`: two linked types with one tag make that tag unusable (the spec
/// error says so). In a test of the crate, `assert!(shapemorph::unlisted_stages().is_empty())`
/// catches a stage whose `register_stage!` was forgotten (it is still listed, without a
/// summary).
///
/// ```
/// use serde::{Deserialize, Serialize};
/// use shapemorph_core::{Error, Feature, FeatureDetector, FeatureKind, SampledContour, SpecError};
///
/// /// Every `step`-th sample is a feature (and an open contour's two ends).
/// #[derive(Debug, Serialize, Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct EveryNth {
///     step: usize,
/// }
///
/// shapemorph_core::register_stage!(Detector, "mycrate/every-nth", "every step-th sample");
///
/// #[typetag::serde(name = "mycrate/every-nth")]
/// impl FeatureDetector for EveryNth {
///     fn validate(&self) -> Result<(), SpecError> {
///         if self.step == 0 {
///             return Err(SpecError::new("step", "must be at least 1"));
///         }
///         Ok(())
///     }
///
///     fn detect(&self, c: &SampledContour) -> Result<Vec<Feature>, Error> {
///         let n = c.len();
///         let mut idx: Vec<usize> = (0..n).step_by(self.step).collect();
///         if !c.is_closed() && idx.last() != Some(&(n - 1)) {
///             idx.push(n - 1);
///         }
///         let virt = |index| Feature { index, kind: FeatureKind::Virtual, strength: 0.0 };
///         Ok(idx.into_iter().map(virt).collect())
///     }
/// }
///
/// // A spec names it by its tag: with the `shapemorph` facade (which links the bundled
/// // stages), `Pipeline::from_toml("[detector]\ntype = \"mycrate/every-nth\"\nstep = 16")`.
/// let d: Box<dyn FeatureDetector> =
///     serde_json::from_str(r#"{"type": "mycrate/every-nth", "step": 16}"#)?;
/// assert!(d.validate().is_ok());
/// assert!(shapemorph_core::stages().iter().any(|s| s.tag == "mycrate/every-nth"));
/// assert!(shapemorph_core::unlisted_stages().is_empty());
/// # Ok::<(), serde_json::Error>(())
/// ```
#[typetag::serde(tag = "type")]
pub trait FeatureDetector: Debug + Send + Sync {
    /// Checks the parameters; the error names the field (without the section).
    fn validate(&self) -> Result<(), SpecError> {
        Ok(())
    }

    /// The feature points, ascending by sample index, no index twice. Open contours must
    /// include both ends.
    fn detect(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error>;
}

/// Describes feature points and prices their correspondence.
#[typetag::serde(tag = "type")]
pub trait Descriptor: Debug + Send + Sync {
    /// Checks the parameters; the error names the field (without the section).
    fn validate(&self) -> Result<(), SpecError> {
        Ok(())
    }

    /// One descriptor row per feature.
    fn describe(
        &self,
        contour: &SampledContour,
        features: &[Feature],
    ) -> Result<Descriptors, Error>;

    /// The descriptors of the same contour traversed backwards: rows in reverse order, each
    /// as the reversed contour sees it (an open contour matched end to end the other way).
    fn reversed(&self, descriptors: &Descriptors) -> Result<Descriptors, Error>;

    /// The cost tables for matching `source` against `target`.
    fn costs(&self, source: &Descriptors, target: &Descriptors) -> Result<CostTables, Error>;
}

/// Finds the feature correspondence from cost tables.
#[typetag::serde(tag = "type")]
pub trait Matcher: Debug + Send + Sync {
    /// Checks the parameters; the error names the field (without the section).
    fn validate(&self) -> Result<(), SpecError> {
        Ok(())
    }

    /// The correspondence with the least total cost.
    fn match_features(&self, problem: &MatchProblem<'_>) -> Result<Matching, Error>;
}

/// Interpolates between two compatible polygons (vertex `i` of one corresponds to vertex `i`
/// of the other).
#[typetag::serde(tag = "type")]
pub trait PathInterpolator: Debug + Send + Sync {
    /// Checks the parameters; the error names the field (without the section).
    fn validate(&self) -> Result<(), SpecError> {
        Ok(())
    }

    /// Does everything that depends only on the two polygons, once. `source` and `target`
    /// have the same length (at least 2; at least 3 when `closed`).
    fn prepare(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
    ) -> Result<Box<dyn Interpolation>, Error>;

    /// As [`PathInterpolator::prepare`], told the turn (radians, on any branch: `+π` and
    /// `-π` differ) that the polygon as a whole should take from source to target, so that
    /// the parts of a shape turn the same way round. An interpolator that rotates takes the
    /// branch of its own rotation nearest `turn`; the default ignores it.
    fn prepare_turning(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
        turn: f64,
    ) -> Result<Box<dyn Interpolation>, Error> {
        let _ = turn;
        self.prepare(source, target, closed)
    }
}

/// A prepared interpolation: frames are cheap.
pub trait Interpolation: Debug + Send + Sync {
    /// Number of vertices of every frame.
    fn vertex_count(&self) -> usize;

    /// Writes the frame at `t` (0 = source, 1 = target; `t` is finite) into `out`, replacing
    /// its contents. Does not allocate once `out` has room for [`Interpolation::vertex_count`]
    /// points.
    fn frame_into(&self, t: f64, out: &mut Vec<Point>);

    /// Whether the interpolation keeps its frames simple (as `"simple"` does). A shape morph
    /// with such a pair keeps its whole frames valid too: holes inside their outlines, parts
    /// apart (see [`crate::simplicity`]). The default: `false`.
    fn keeps_frames_simple(&self) -> bool {
        false
    }

    /// A note on how the frames were made that a user should read (e.g. that the ends are not
    /// simple, so that frames could not be kept simple). The default: none.
    fn note(&self) -> Option<String> {
        None
    }
}

/// A stage as the spec names it: its type tag (`#[typetag::serde(name = ..)]`), read from
/// the type itself (nothing is serialized). Implemented for every stage trait object and
/// for boxes, `Arc`s and references to one; a concrete stage answers through its trait
/// object (`&stage as &dyn FeatureDetector`).
///
/// ```
/// use std::sync::Arc;
/// use shapemorph_core::{stage_tag, Descriptor, Descriptors, CostTables, Error, Feature, SampledContour, Tagged};
///
/// #[derive(Debug, serde::Serialize, serde::Deserialize)]
/// struct Flat;
///
/// #[typetag::serde(name = "mycrate/flat")]
/// impl Descriptor for Flat {
///     fn describe(&self, _: &SampledContour, f: &[Feature]) -> Result<Descriptors, Error> {
///         Ok(Descriptors { names: vec![], rows: vec![vec![]; f.len()] })
///     }
///     fn reversed(&self, d: &Descriptors) -> Result<Descriptors, Error> {
///         Ok(d.clone())
///     }
///     fn costs(&self, s: &Descriptors, t: &Descriptors) -> Result<CostTables, Error> {
///         Ok(CostTables::default())
///     }
/// }
/// shapemorph_core::register_stage!(Descriptor, "mycrate/flat", "every feature alike");
///
/// let d: Arc<dyn Descriptor> = Arc::new(Flat);
/// assert_eq!(stage_tag(&d), "mycrate/flat");
/// assert_eq!((&Flat as &dyn Descriptor).type_tag(), "mycrate/flat");
/// ```
pub trait Tagged {
    /// The type tag a spec names the stage by.
    fn type_tag(&self) -> &'static str;
}

macro_rules! tagged {
    ($($t:ident),*) => {$(
        impl Tagged for dyn $t + '_ {
            fn type_tag(&self) -> &'static str {
                self.typetag_name()
            }
        }
    )*};
}
tagged!(FeatureDetector, Descriptor, Matcher, PathInterpolator);

impl<T: Tagged + ?Sized> Tagged for Box<T> {
    fn type_tag(&self) -> &'static str {
        (**self).type_tag()
    }
}

impl<T: Tagged + ?Sized> Tagged for std::sync::Arc<T> {
    fn type_tag(&self) -> &'static str {
        (**self).type_tag()
    }
}

impl<T: Tagged + ?Sized> Tagged for &T {
    fn type_tag(&self) -> &'static str {
        (**self).type_tag()
    }
}

/// The type tag of a stage (see [`Tagged`]): what a spec names it by, and what an error of
/// the stage names.
///
/// ```
/// use shapemorph_core::{stage_tag, Error, Feature, FeatureDetector, SampledContour};
/// # #[derive(Debug, serde::Serialize, serde::Deserialize)]
/// # struct Ends;
/// # shapemorph_core::register_stage!(Detector, "mycrate/ends", "the first sample");
/// #[typetag::serde(name = "mycrate/ends")]
/// impl FeatureDetector for Ends {
///     fn detect(&self, _: &SampledContour) -> Result<Vec<Feature>, Error> {
///         Ok(vec![])
///     }
/// }
/// let d: Box<dyn FeatureDetector> = Box::new(Ends);
/// assert_eq!(stage_tag(&d), "mycrate/ends");
/// // With the `shapemorph` facade: `stage_tag(&shapemorph::default_pipeline().matcher)` is
/// // "skip-dp".
/// ```
#[must_use]
pub fn stage_tag<S: Tagged + ?Sized>(stage: &S) -> &'static str {
    stage.type_tag()
}
