//! `shapemorph.Pipeline` and what it gives: analyses (features), matchings (feature pairs)
//! and morphs.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use shapemorph::{
    stage::{FeatureKind, FeaturePoint},
    ShapeAnalysis,
};
use shapemorph_svg::Color;

use crate::detached;
use crate::morph::Morph;
use crate::shape::{points_array, to_source, Shape, Source};

/// A morphing pipeline: sampling, the five stages (detector, descriptor, matcher,
/// interpolator, assigner) and their parameters.
///
/// `Pipeline(spec=None)`: the paper's pipeline with its defaults, or a spec as a dict (the
/// TOML/JSON structure, e.g. `{"sampling": {"samples": 300}}`), a TOML or JSON string, or the
/// path of a spec file. A partial spec fills in the defaults; a bad one raises `SpecError`
/// naming the field. A pipeline is immutable and may be used from many threads at once.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Clone, Debug)]
pub struct Pipeline {
    inner: shapemorph::Pipeline,
}

/// A shape's analysis: its samples and feature points (what `shapemorph features` prints).
/// Pass it to `Pipeline.match` or `Pipeline.morph` instead of the shape to analyse once and
/// morph many times; usable from many threads at once.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Clone, Debug)]
pub struct Analysis {
    pub(crate) analysis: Arc<ShapeAnalysis>,
    pub(crate) fill: Option<Color>,
    pub(crate) file: Option<PathBuf>,
}

/// Feature points as numpy arrays, one entry per feature, in contour order: `points` (F, 2)
/// float64 positions in the input's coordinates, `s` (F,) the arc-length fraction from the
/// start of the feature's contour, `contour` (F,) int64 the contour's index, `index` (F,)
/// int64 the feature's index within its contour, `kind` a list of 'corner', 'endpoint' or
/// 'virtual', and `strength` (F,) float64 the detector's sharpness.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Debug)]
pub struct Features {
    /// (F, 2) float64 positions in the input's coordinates.
    #[pyo3(get)]
    points: Py<PyArray2<f64>>,
    /// (F,) float64 arc-length fractions from the start of each feature's contour.
    #[pyo3(get)]
    s: Py<PyArray1<f64>>,
    /// (F,) int64 contour indices.
    #[pyo3(get)]
    contour: Py<PyArray1<i64>>,
    /// (F,) int64 feature indices within their contours.
    #[pyo3(get)]
    index: Py<PyArray1<i64>>,
    /// The kind of each feature: 'corner', 'endpoint' or 'virtual'.
    #[pyo3(get)]
    kind: Vec<&'static str>,
    /// (F,) float64 the detector's sharpness of each feature.
    #[pyo3(get)]
    strength: Py<PyArray1<f64>>,
}

/// Matched feature pairs as numpy arrays, one entry per pair, contour pair by contour pair:
/// `source` and `target` (P, 2) float64 positions, `source_s` and `target_s` (P,) arc-length
/// fractions, `source_contour` and `target_contour` (P,) int64 contour indices,
/// `source_index` and `target_index` (P,) int64 feature indices within their contours, and
/// `cost` (P,) float64 the matcher's cost of each pair.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Debug)]
pub struct FeaturePairs {
    /// (P, 2) float64 source feature positions.
    #[pyo3(get)]
    source: Py<PyArray2<f64>>,
    /// (P, 2) float64 target feature positions.
    #[pyo3(get)]
    target: Py<PyArray2<f64>>,
    /// (P,) float64 arc-length fractions of the source features.
    #[pyo3(get)]
    source_s: Py<PyArray1<f64>>,
    /// (P,) float64 arc-length fractions of the target features.
    #[pyo3(get)]
    target_s: Py<PyArray1<f64>>,
    /// (P,) int64 source contour indices.
    #[pyo3(get)]
    source_contour: Py<PyArray1<i64>>,
    /// (P,) int64 target contour indices.
    #[pyo3(get)]
    target_contour: Py<PyArray1<i64>>,
    /// (P,) int64 source feature indices within their contours.
    #[pyo3(get)]
    source_index: Py<PyArray1<i64>>,
    /// (P,) int64 target feature indices within their contours.
    #[pyo3(get)]
    target_index: Py<PyArray1<i64>>,
    /// (P,) float64 the matcher's cost of each pair.
    #[pyo3(get)]
    cost: Py<PyArray1<f64>>,
    len: usize,
}

/// The feature matching of two shapes (what `shapemorph match` prints): which contour
/// became which, and for each pair of contours the matched feature pairs. The same pairs as
/// the morph's, without its vertex correspondences and interpolations.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Debug)]
pub struct Matching {
    inner: Arc<shapemorph::ShapeMatching>,
}

/// Contour pairs as Python takes them: (source, target, cost), None for no partner.
pub(crate) fn pair_tuples(
    pairs: &[shapemorph::stage::ContourPair],
) -> Vec<(Option<usize>, Option<usize>, f64)> {
    pairs.iter().map(|p| (p.source, p.target, p.cost)).collect()
}

fn kind_name(k: FeatureKind) -> &'static str {
    match k {
        FeatureKind::Corner => "corner",
        FeatureKind::Endpoint => "endpoint",
        FeatureKind::Virtual => "virtual",
    }
}

fn f64s(py: Python<'_>, v: Vec<f64>) -> Py<PyArray1<f64>> {
    PyArray1::from_vec(py, v).unbind()
}

fn i64s(py: Python<'_>, v: impl IntoIterator<Item = usize>) -> Py<PyArray1<i64>> {
    let v: Vec<i64> = v
        .into_iter()
        .map(|x| i64::try_from(x).unwrap_or(i64::MAX))
        .collect();
    PyArray1::from_vec(py, v).unbind()
}

impl Features {
    /// The features (contour index, point, strength) as arrays.
    fn new(py: Python<'_>, f: &[(usize, FeaturePoint, f64)]) -> Features {
        let points: Vec<_> = f.iter().map(|(_, p, _)| p.point).collect();
        Features {
            points: points_array(py, &points).unbind(),
            s: f64s(py, f.iter().map(|(_, p, _)| p.s).collect()),
            contour: i64s(py, f.iter().map(|(k, _, _)| *k)),
            index: i64s(py, f.iter().map(|(_, p, _)| p.feature)),
            kind: f.iter().map(|(_, p, _)| kind_name(p.kind)).collect(),
            strength: f64s(py, f.iter().map(|(_, _, s)| *s).collect()),
        }
    }
}

#[pymethods]
impl Features {
    /// The number of features.
    fn __len__(&self) -> usize {
        self.kind.len()
    }

    fn __repr__(&self) -> String {
        format!("Features({} features)", self.kind.len())
    }
}

#[pymethods]
impl FeaturePairs {
    /// The number of pairs.
    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!("FeaturePairs({} pairs)", self.len)
    }
}

/// What `match` and `morph` take: an analysis, or any shape (analysed here).
enum Side {
    Analysed(Analysis),
    Shape(Arc<Source>),
}

fn side(obj: &Bound<'_, PyAny>) -> PyResult<Side> {
    if let Ok(a) = obj.cast::<Analysis>() {
        return Ok(Side::Analysed(a.get().clone()));
    }
    Ok(Side::Shape(to_source(obj, true, None)?))
}

impl Side {
    fn analyse(&self, p: &shapemorph::Pipeline) -> Result<Analysis, shapemorph::Error> {
        match self {
            Side::Analysed(a) => Ok(a.clone()),
            Side::Shape(s) => Ok(Analysis {
                analysis: Arc::new(p.analyze_shape(&s.shape)?),
                fill: s.fill,
                file: s.file.clone(),
            }),
        }
    }
}

/// Both sides analysed side by side (the source's error first, as the CLI reports them).
fn analyse_both(
    p: &shapemorph::Pipeline,
    a: &Side,
    b: &Side,
) -> Result<(Analysis, Analysis), shapemorph::Error> {
    let (x, y) = rayon::join(|| a.analyse(p), || b.analyse(p));
    Ok((x?, y?))
}

impl Pipeline {
    fn do_analyze(&self, py: Python<'_>, shape: &Bound<'_, PyAny>) -> PyResult<Analysis> {
        let s = side(shape)?;
        let p = &self.inner;
        detached(py, || s.analyse(p))
    }

    fn do_match(
        &self,
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<Matching> {
        let (a, b) = (side(source)?, side(target)?);
        let p = &self.inner;
        let m = detached(py, || {
            let (a, b) = analyse_both(p, &a, &b)?;
            p.match_shape_analyses(&a.analysis, &b.analysis)
        })?;
        Ok(Matching { inner: Arc::new(m) })
    }

    fn do_morph(
        &self,
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<Morph> {
        let (a, b) = (side(source)?, side(target)?);
        let p = &self.inner;
        let (m, a, b) = detached(py, || {
            let (a, b) = analyse_both(p, &a, &b)?;
            let m = p.morph_shape_analyses(&a.analysis, &b.analysis)?;
            Ok((m, a, b))
        })?;
        Ok(Morph::new(m, [a.fill, b.fill], [a.file, b.file]))
    }
}

#[pymethods]
impl Pipeline {
    #[new]
    #[pyo3(signature = (spec = None))]
    fn new(spec: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        Ok(Pipeline {
            inner: crate::spec::pipeline(spec)?,
        })
    }

    /// flubber's method as a pipeline (every sample a feature, the best cyclic offset,
    /// linear blending, contours paired by index): the baseline.
    #[staticmethod]
    fn flubber() -> Self {
        Pipeline {
            inner: shapemorph::flubber_pipeline(),
        }
    }

    /// The whole spec as a dict, every default filled in (`Pipeline(p.spec())` is the same
    /// pipeline).
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().map_err(crate::errors::to_py)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The whole spec as TOML text (what `shapemorph spec` prints).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml().map_err(crate::errors::to_py)
    }

    /// The whole spec as JSON text.
    fn to_json(&self) -> PyResult<String> {
        self.inner.to_json().map_err(crate::errors::to_py)
    }

    /// Samples and feature points of a shape (anything `Shape(...)` takes).
    fn analyze(&self, py: Python<'_>, shape: &Bound<'_, PyAny>) -> PyResult<Analysis> {
        self.do_analyze(py, shape)
    }

    /// The feature matching of two shapes or analyses.
    #[pyo3(name = "match")]
    fn match_(
        &self,
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<Matching> {
        self.do_match(py, source, target)
    }

    /// The morph of two shapes or analyses: `frame(t)` is then cheap.
    fn morph(
        &self,
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<Morph> {
        self.do_morph(py, source, target)
    }

    fn __repr__(&self) -> String {
        format!(
            "Pipeline(detector='{}', descriptor='{}', matcher='{}', interpolator='{}', assigner='{}')",
            shapemorph::stage::stage_tag(&*self.inner.detector),
            shapemorph::stage::stage_tag(&*self.inner.descriptor),
            shapemorph::stage::stage_tag(&*self.inner.matcher),
            shapemorph::stage::stage_tag(&*self.inner.interpolator),
            shapemorph::stage::stage_tag(&*self.inner.assigner),
        )
    }
}

#[pymethods]
impl Analysis {
    /// The shape analysed.
    #[getter]
    fn shape(&self) -> Shape {
        Shape {
            inner: Arc::new(Source {
                shape: self.analysis.shape().clone(),
                fill: self.fill,
                file: self.file.clone(),
            }),
        }
    }

    /// The feature points of every contour, in contour order.
    #[getter]
    fn features(&self, py: Python<'_>) -> Features {
        let f: Vec<_> = self
            .analysis
            .contours()
            .iter()
            .enumerate()
            .flat_map(|(k, c)| {
                c.feature_points()
                    .into_iter()
                    .map(move |p| (k, p, c.features[p.feature].strength))
            })
            .collect();
        Features::new(py, &f)
    }

    /// The number of samples of each contour.
    #[getter]
    fn samples(&self) -> Vec<usize> {
        self.analysis
            .contours()
            .iter()
            .map(|c| c.sampled.len())
            .collect()
    }

    /// The number of contours.
    fn __len__(&self) -> usize {
        self.analysis.len()
    }

    fn __repr__(&self) -> String {
        let f: usize = self
            .analysis
            .contours()
            .iter()
            .map(|c| c.features.len())
            .sum();
        format!(
            "Analysis({} contour{}, {f} features)",
            self.analysis.len(),
            if self.analysis.len() == 1 { "" } else { "s" }
        )
    }
}

/// A side of a matching.
#[derive(Clone, Copy)]
enum Which {
    Source,
    Target,
}

impl Matching {
    /// The analysis of contour `i` of one side as the matching used it (a paired contour's as
    /// its pair was matched), as `shapemorph match` reports its features.
    fn used(&self, which: Which, i: usize) -> &shapemorph::stage::Analysis {
        let m = &self.inner;
        let shape = match which {
            Which::Source => m.source(),
            Which::Target => m.target(),
        };
        m.pairs()
            .iter()
            .enumerate()
            .find_map(|(k, p)| {
                let (a, b) = m.analyses(k);
                match which {
                    Which::Source => (p.source == Some(i)).then_some(a).flatten(),
                    Which::Target => (p.target == Some(i)).then_some(b).flatten(),
                }
            })
            .unwrap_or_else(|| shape.contour(i))
    }

    fn side_features(&self, py: Python<'_>, which: Which) -> Features {
        let n = match which {
            Which::Source => self.inner.source().len(),
            Which::Target => self.inner.target().len(),
        };
        let f: Vec<_> = (0..n)
            .flat_map(|i| {
                let a = self.used(which, i);
                a.feature_points()
                    .into_iter()
                    .map(move |p| (i, p, a.features[p.feature].strength))
            })
            .collect();
        Features::new(py, &f)
    }

    /// The feature pairs of the contour pairs `ks`, in order.
    fn feature_pairs(&self, py: Python<'_>, ks: impl IntoIterator<Item = usize>) -> FeaturePairs {
        let mut rows = Vec::new();
        for k in ks {
            let (Some(p), Some(m)) = (self.inner.pairs().get(k), self.inner.matching(k)) else {
                continue;
            };
            let (Some(i), Some(j)) = (p.source, p.target) else {
                continue;
            };
            for fp in &m.pairs {
                let a = self.used(Which::Source, i).feature_point(fp.source);
                let b = self.used(Which::Target, j).feature_point(fp.target);
                rows.push((i, a, j, b, fp.cost));
            }
        }
        let source: Vec<_> = rows.iter().map(|r| r.1.point).collect();
        let target: Vec<_> = rows.iter().map(|r| r.3.point).collect();
        FeaturePairs {
            source: points_array(py, &source).unbind(),
            target: points_array(py, &target).unbind(),
            source_s: f64s(py, rows.iter().map(|r| r.1.s).collect()),
            target_s: f64s(py, rows.iter().map(|r| r.3.s).collect()),
            source_contour: i64s(py, rows.iter().map(|r| r.0)),
            target_contour: i64s(py, rows.iter().map(|r| r.2)),
            source_index: i64s(py, rows.iter().map(|r| r.1.feature)),
            target_index: i64s(py, rows.iter().map(|r| r.3.feature)),
            cost: f64s(py, rows.iter().map(|r| r.4).collect()),
            len: rows.len(),
        }
    }
}

#[pymethods]
impl Matching {
    /// Which contour became which: a list of (source, target, cost) in frame order, source
    /// or target None for a contour that vanishes or appears; cost is the assigner's.
    #[getter]
    fn contour_pairs(&self) -> Vec<(Option<usize>, Option<usize>, f64)> {
        pair_tuples(self.inner.pairs())
    }

    /// The total cost of the feature matchings of every contour pair.
    #[getter]
    fn cost(&self) -> f64 {
        (0..self.inner.contour_count())
            .filter_map(|k| self.inner.matching(k).map(|m| m.matching.cost))
            .sum()
    }

    /// The feature matching's cost of each contour pair (None without a partner).
    #[getter]
    fn match_costs(&self) -> Vec<Option<f64>> {
        (0..self.inner.contour_count())
            .map(|k| self.inner.matching(k).map(|m| m.matching.cost))
            .collect()
    }

    /// Every feature pair (paper §4's one-to-one pairs), contour pair by contour pair.
    #[getter]
    fn pairs(&self, py: Python<'_>) -> FeaturePairs {
        self.feature_pairs(py, 0..self.inner.contour_count())
    }

    /// The feature pairs of contour pair `k` alone (empty for a contour without a partner).
    fn pairs_of(&self, py: Python<'_>, k: usize) -> PyResult<FeaturePairs> {
        if k >= self.inner.contour_count() {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "contour pair {k} out of range: the matching has {}",
                self.inner.contour_count()
            )));
        }
        Ok(self.feature_pairs(py, [k]))
    }

    /// The source's features as matched, in contour order.
    #[getter]
    fn source_features(&self, py: Python<'_>) -> Features {
        self.side_features(py, Which::Source)
    }

    /// The target's features as matched, in contour order.
    #[getter]
    fn target_features(&self, py: Python<'_>) -> Features {
        self.side_features(py, Which::Target)
    }

    /// The number of contour pairs.
    fn __len__(&self) -> usize {
        self.inner.contour_count()
    }

    fn __repr__(&self) -> String {
        format!(
            "Matching({} contour pair{}, cost {})",
            self.inner.contour_count(),
            if self.inner.contour_count() == 1 {
                ""
            } else {
                "s"
            },
            self.cost()
        )
    }
}

/// The default pipeline's `analyze`.
#[pyfunction]
pub(crate) fn analyze(py: Python<'_>, shape: &Bound<'_, PyAny>) -> PyResult<Analysis> {
    default().do_analyze(py, shape)
}

/// The default pipeline's `match`.
#[pyfunction]
#[pyo3(name = "match")]
pub(crate) fn match_shapes(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    target: &Bound<'_, PyAny>,
) -> PyResult<Matching> {
    default().do_match(py, source, target)
}

/// The default pipeline's `morph`.
#[pyfunction]
pub(crate) fn morph(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    target: &Bound<'_, PyAny>,
) -> PyResult<Morph> {
    default().do_morph(py, source, target)
}

fn default() -> Pipeline {
    Pipeline {
        inner: shapemorph::default_pipeline(),
    }
}
