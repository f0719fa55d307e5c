//! `shapemorph.Shape`: one or several contours, from numpy arrays, lists of them, objects
//! with `__geo_interface__` (shapely polygons with holes), SVG files, path data or JSON point
//! lists.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use numpy::{PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use shapemorph::kurbo::{Point, Shape as _};
use shapemorph::{Contour, FillRule};
use shapemorph_svg::Color;

use crate::errors::{input_error, shape_error, ShapeError};

/// A shape and where it came from: its fill colour (SVG) and its file, which the outputs use
/// (Lottie fills, titles, never overwriting an input).
#[derive(Clone, Debug)]
pub(crate) struct Source {
    pub(crate) shape: shapemorph::Shape,
    pub(crate) fill: Option<Color>,
    pub(crate) file: Option<PathBuf>,
}

/// One or several contours: separate parts, holes, open strokes.
///
/// `Shape(contours, closed=True, fill_rule="nonzero")` takes a numpy array of shape (N, 2)
/// (one contour), a list of them (several contours; (K, N, 2) arrays too), an object with
/// `__geo_interface__` (a shapely Polygon with holes, MultiPolygon, LineString, ...), another
/// Shape, or the path of an SVG file or JSON point list (a str or os.PathLike). Holes follow
/// from the nesting and the fill rule.
#[pyclass(frozen, module = "shapemorph")]
#[derive(Clone, Debug)]
pub struct Shape {
    pub(crate) inner: Arc<Source>,
}

fn fill_rule(name: &str) -> PyResult<FillRule> {
    match name {
        "nonzero" => Ok(FillRule::NonZero),
        "evenodd" => Ok(FillRule::EvenOdd),
        _ => Err(PyValueError::new_err(format!(
            "fill_rule must be 'nonzero' or 'evenodd', got {name:?}"
        ))),
    }
}

/// The points of one contour given as an (N, 2) float64 array (or anything numpy turns into
/// one), for contour `k` of the shape.
fn array_points(a: &PyReadonlyArray2<'_, f64>, k: usize) -> PyResult<Vec<Point>> {
    let shape = a.shape();
    if shape[1] != 2 {
        return Err(ShapeError::new_err(format!(
            "contour {k}: a contour is an array of shape (N, 2), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    let v = a.as_array();
    Ok(v.rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect())
}

/// The contours of `obj`: an (N, 2) array is one, a (K, N, 2) array or a list of (N, 2)
/// arrays several.
fn contour_lists(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<Point>>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f64>>() {
        return Ok(vec![array_points(&a, 0)?]);
    }
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    match np.call_method("asarray", (obj,), Some(&kwargs)) {
        Ok(arr) => {
            let ndim: usize = arr.getattr("ndim")?.extract()?;
            match ndim {
                2 => {
                    let a: PyReadonlyArray2<'_, f64> = arr.extract()?;
                    return Ok(vec![array_points(&a, 0)?]);
                }
                3 => {
                    let mut out = Vec::new();
                    for (k, c) in arr.try_iter()?.enumerate() {
                        let a: PyReadonlyArray2<'_, f64> = c?.extract()?;
                        out.push(array_points(&a, k)?);
                    }
                    return Ok(out);
                }
                1 if arr.len()? == 0 => return Ok(Vec::new()),
                _ => {}
            }
        }
        // A ragged list (contours of different lengths) does not make one array.
        Err(e) if !(obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>()) => {
            return Err(PyTypeError::new_err(format!(
                "a shape is an (N, 2) array, a list of them, a Shape, an object with __geo_interface__ or a file path; numpy could not read {}: {e}",
                obj.get_type().name()?
            )))
        }
        Err(_) => {}
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (k, c) in obj.try_iter()?.enumerate() {
            let c = c?;
            let arr = np
                .call_method("asarray", (&c,), Some(&kwargs))
                .map_err(|e| {
                    ShapeError::new_err(format!(
                        "contour {k}: not an array of shape (N, 2) of numbers: {e}"
                    ))
                })?;
            let ndim: usize = arr.getattr("ndim")?.extract()?;
            if ndim != 2 {
                return Err(ShapeError::new_err(format!(
                    "contour {k}: a contour is an array of shape (N, 2), got {} dimension{}",
                    ndim,
                    if ndim == 1 { "" } else { "s" }
                )));
            }
            let a: PyReadonlyArray2<'_, f64> = arr.extract()?;
            out.push(array_points(&a, k)?);
        }
        return Ok(out);
    }
    Err(ShapeError::new_err(
        "a shape is an array of shape (N, 2) (one contour) or (K, N, 2), or a list of (N, 2) arrays",
    ))
}

/// A shape of the point lists, each closed or not, under `rule`; a contour that is not
/// valid is an error naming it.
fn shape_of(lists: &[(Vec<Point>, bool)], rule: FillRule) -> PyResult<shapemorph::Shape> {
    let contours = lists
        .iter()
        .enumerate()
        .map(|(index, (p, closed))| {
            Contour::from_points(p, *closed)
                .map_err(|error| shape_error(shapemorph::ShapeError::Contour { index, error }))
        })
        .collect::<PyResult<Vec<_>>>()?;
    shapemorph::Shape::from_contours_with_rule(contours, rule).map_err(shape_error)
}

/// The (x, y) points of a GeoJSON coordinate list.
fn geo_points(coords: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point>> {
    let mut out = Vec::new();
    for (i, c) in coords.try_iter()?.enumerate() {
        let c: Vec<f64> = c?.extract().map_err(|_| {
            ShapeError::new_err(format!("{what}, point {i}: not a coordinate pair"))
        })?;
        if c.len() < 2 {
            return Err(ShapeError::new_err(format!(
                "{what}, point {i}: not a coordinate pair"
            )));
        }
        out.push(Point::new(c[0], c[1]));
    }
    Ok(out)
}

/// A GeoJSON ring: its closing point (the first repeated) dropped.
fn geo_ring(coords: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<Point>, bool)> {
    let mut p = geo_points(coords, what)?;
    if p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    Ok((p, true))
}

/// The contours of a `__geo_interface__` mapping.
fn geo_contours(geo: &Bound<'_, PyAny>, out: &mut Vec<(Vec<Point>, bool)>) -> PyResult<()> {
    let kind: String = geo.get_item("type")?.extract()?;
    if kind == "Feature" {
        return geo_contours(&geo.get_item("geometry")?, out);
    }
    if kind == "GeometryCollection" {
        for g in geo.get_item("geometries")?.try_iter()? {
            geo_contours(&g?, out)?;
        }
        return Ok(());
    }
    let coords = geo.get_item("coordinates")?;
    let polygon = |rings: &Bound<'_, PyAny>, out: &mut Vec<(Vec<Point>, bool)>| -> PyResult<()> {
        for r in rings.try_iter()? {
            let what = format!("{kind} ring {}", out.len());
            out.push(geo_ring(&r?, &what)?);
        }
        Ok(())
    };
    match kind.as_str() {
        "Polygon" => polygon(&coords, out)?,
        "MultiPolygon" => {
            for p in coords.try_iter()? {
                polygon(&p?, out)?;
            }
        }
        "LinearRing" => out.push(geo_ring(&coords, "LinearRing")?),
        "LineString" => out.push((geo_points(&coords, "LineString")?, false)),
        "MultiLineString" => {
            for l in coords.try_iter()? {
                let what = format!("MultiLineString line {}", out.len());
                out.push((geo_points(&l?, &what)?, false));
            }
        }
        other => {
            return Err(ShapeError::new_err(format!(
                "a {other} geometry has no contour: give a Polygon, MultiPolygon, LinearRing, LineString or MultiLineString"
            )))
        }
    }
    Ok(())
}

/// Reads a shape file as the CLI does: SVG or JSON point list by extension (`.svg`,
/// `.json`), otherwise by its first character; every subpath (degenerate ones left out), or
/// the largest alone.
pub(crate) fn read_file(path: &Path, open: bool, largest: bool) -> PyResult<Source> {
    let shown = path.display().to_string();
    let data = std::fs::read(path).map_err(|e| {
        pyo3::exceptions::PyOSError::new_err((
            e.raw_os_error().unwrap_or(0),
            format!("cannot read {shown}: {e}"),
            shown.clone(),
        ))
    })?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let kind = match ext.as_deref() {
        Some("json") => Some(shapemorph_svg::InputKind::PointList),
        Some("svg") => Some(shapemorph_svg::InputKind::Svg),
        _ => None,
    };
    let input =
        shapemorph_svg::read_shape(&data, kind, open).map_err(|e| input_error(e, Some(&shown)))?;
    let shape = if largest {
        input.contour().map(shapemorph::Shape::from)
    } else {
        input.shape()
    }
    .map_err(|e| input_error(e, Some(&shown)))?;
    Ok(Source {
        shape,
        fill: input.fill,
        file: Some(path.to_path_buf()),
    })
}

/// Converts any accepted shape object.
pub(crate) fn to_source(
    obj: &Bound<'_, PyAny>,
    closed: bool,
    rule: Option<FillRule>,
) -> PyResult<Arc<Source>> {
    let py = obj.py();
    if let Ok(s) = obj.cast::<Shape>() {
        return Ok(s.get().inner.clone());
    }
    if obj.hasattr("__geo_interface__")? {
        let mut lists = Vec::new();
        geo_contours(&obj.getattr("__geo_interface__")?, &mut lists)?;
        // GeoJSON: the interior rings of a polygon are holes whatever their direction.
        let shape = shape_of(&lists, rule.unwrap_or(FillRule::EvenOdd))?;
        return Ok(Arc::new(Source {
            shape,
            fill: None,
            file: None,
        }));
    }
    let os = py.import("os")?;
    if obj.is_instance_of::<PyString>() || obj.is_instance(&os.getattr("PathLike")?)? {
        let path: PathBuf = obj.extract()?;
        return read_file(&path, !closed, false).map(Arc::new);
    }
    let lists: Vec<(Vec<Point>, bool)> = contour_lists(py, obj)?
        .into_iter()
        .map(|p| (p, closed))
        .collect();
    let shape = shape_of(&lists, rule.unwrap_or(FillRule::NonZero))?;
    Ok(Arc::new(Source {
        shape,
        fill: None,
        file: None,
    }))
}

/// An (N, 2) float64 array of points.
pub(crate) fn points_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    let a = numpy::ndarray::Array2::from_shape_vec((points.len(), 2), flat)
        .unwrap_or_else(|_| numpy::ndarray::Array2::zeros((0, 2)));
    PyArray2::from_owned_array(py, a)
}

/// A contour as GeoJSON coordinates in the input's direction: its vertices, each curved
/// segment flattened within 1e-4 of the contour's size, a closed contour's first point
/// repeated at its end.
fn geo_coords(c: &Contour) -> Vec<(f64, f64)> {
    use shapemorph::kurbo::{ParamCurve, PathSeg};
    let tolerance = 1e-4 * c.size();
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut push = |p: Point| {
        if out.last() != Some(&(p.x, p.y)) {
            out.push((p.x, p.y));
        }
    };
    let path = c.to_bezpath();
    for seg in path.segments() {
        push(seg.start());
        if !matches!(seg, PathSeg::Line(_)) {
            let mut piece = shapemorph::kurbo::BezPath::new();
            piece.move_to(seg.start());
            piece.push(seg.as_path_el());
            shapemorph::kurbo::flatten(piece, tolerance, |el| {
                if let shapemorph::kurbo::PathEl::LineTo(p) = el {
                    push(p);
                }
            });
        }
    }
    if let Some(last) = path.segments().last() {
        push(last.end());
    }
    if c.is_closed() && out.first() != out.last() {
        if let Some(&first) = out.first() {
            out.push(first);
        }
    }
    out
}

/// The shape as a GeoJSON geometry: each outer contour a polygon with its holes, open
/// contours lines; closed contours that neither bound nor cut the filled area are left out.
fn geo_interface<'py>(py: Python<'py>, s: &shapemorph::Shape) -> PyResult<Bound<'py, PyDict>> {
    let mut polygons = Vec::new();
    let mut lines = Vec::new();
    for i in 0..s.len() {
        let c = s.contour(i);
        if !c.is_closed() {
            lines.push(geo_coords(c));
        } else if s.is_outer(i) {
            let mut rings = vec![geo_coords(c)];
            rings.extend(
                s.children(i)
                    .into_iter()
                    .filter(|&j| s.is_hole(j))
                    .map(|j| geo_coords(s.contour(j))),
            );
            polygons.push(rings);
        }
    }
    let d = PyDict::new(py);
    let geometry = |kind: &str, coords: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyDict>> {
        let g = PyDict::new(py);
        g.set_item("type", kind)?;
        g.set_item("coordinates", coords)?;
        Ok(g)
    };
    let polys = match polygons.len() {
        1 => Some(geometry(
            "Polygon",
            polygons.remove(0).into_pyobject(py)?.into_any(),
        )?),
        0 => None,
        _ => Some(geometry(
            "MultiPolygon",
            polygons.into_pyobject(py)?.into_any(),
        )?),
    };
    let strokes = match lines.len() {
        1 => Some(geometry(
            "LineString",
            lines.remove(0).into_pyobject(py)?.into_any(),
        )?),
        0 => None,
        _ => Some(geometry(
            "MultiLineString",
            lines.into_pyobject(py)?.into_any(),
        )?),
    };
    match (polys, strokes) {
        (Some(g), None) | (None, Some(g)) => Ok(g),
        (Some(a), Some(b)) => {
            d.set_item("type", "GeometryCollection")?;
            d.set_item("geometries", vec![a, b])?;
            Ok(d)
        }
        (None, None) => {
            d.set_item("type", "GeometryCollection")?;
            d.set_item("geometries", Vec::<Bound<'py, PyDict>>::new())?;
            Ok(d)
        }
    }
}

/// A contour's vertices in the input's direction: the start of every segment, and the end
/// of the last one for an open contour.
fn vertices(c: &Contour) -> Vec<Point> {
    use shapemorph::kurbo::ParamCurve;
    let path = c.to_bezpath();
    let mut v: Vec<Point> = path.segments().map(|s| s.start()).collect();
    if !c.is_closed() {
        if let Some(s) = path.segments().last() {
            v.push(s.end());
        }
    }
    v
}

#[pymethods]
impl Shape {
    #[new]
    #[pyo3(signature = (contours, *, closed = true, fill_rule = None))]
    fn new(contours: &Bound<'_, PyAny>, closed: bool, fill_rule: Option<&str>) -> PyResult<Self> {
        let rule = fill_rule.map(self::fill_rule).transpose()?;
        Ok(Shape {
            inner: to_source(contours, closed, rule)?,
        })
    }

    /// A shape from SVG path data (`"M0 0 H10 V10 Z M2 2 ..."`), every subpath a contour,
    /// read as an SVG `<path d="...">` is (arcs become curves).
    #[staticmethod]
    #[pyo3(signature = (d, *, fill_rule = "nonzero"))]
    fn from_svg_path(d: &str, fill_rule: &str) -> PyResult<Self> {
        let rule = self::fill_rule(fill_rule)?;
        let rule_attr = match rule {
            FillRule::NonZero => "nonzero",
            _ => "evenodd",
        };
        let svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\"><path fill-rule=\"{rule_attr}\" d=\"{}\"/></svg>",
            shapemorph_svg::xml_escape(d)
        );
        let input = shapemorph_svg::read_svg(svg.as_bytes()).map_err(|e| input_error(e, None))?;
        let shape = input.shape().map_err(|e| input_error(e, None))?;
        Ok(Shape {
            inner: Arc::new(Source {
                shape,
                fill: None,
                file: None,
            }),
        })
    }

    /// The number of contours.
    fn __len__(&self) -> usize {
        self.inner.shape.len()
    }

    /// Each contour's vertices as an (N, 2) float64 array (segment ends; a curve's control
    /// points are not listed).
    #[getter]
    fn contours<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.inner
            .shape
            .contours()
            .iter()
            .map(|c| points_array(py, &vertices(c)))
            .collect()
    }

    /// Whether each contour is closed.
    #[getter]
    fn closed(&self) -> Vec<bool> {
        self.inner
            .shape
            .contours()
            .iter()
            .map(Contour::is_closed)
            .collect()
    }

    /// Whether each contour is a hole (filled just outside, empty just inside).
    #[getter]
    fn holes(&self) -> Vec<bool> {
        (0..self.inner.shape.len())
            .map(|i| self.inner.shape.is_hole(i))
            .collect()
    }

    /// Each contour's parent: the smallest closed contour enclosing it, or None.
    #[getter]
    fn parents(&self) -> Vec<Option<usize>> {
        (0..self.inner.shape.len())
            .map(|i| self.inner.shape.parent(i))
            .collect()
    }

    /// The fill rule: 'nonzero' or 'evenodd'.
    #[getter]
    fn fill_rule(&self) -> String {
        self.inner.shape.fill_rule().to_string()
    }

    /// The filled area (holes subtracted; open contours enclose nothing).
    #[getter]
    fn area(&self) -> f64 {
        self.inner.shape.area()
    }

    /// The bounding box (x0, y0, x1, y1).
    #[getter]
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let b = self.inner.shape.to_bezpath().bounding_box();
        (b.x0, b.y0, b.x1, b.y1)
    }

    /// The shape as a GeoJSON geometry (`shapely.geometry.shape(s)` reads it): each outer
    /// contour a Polygon with its holes (a MultiPolygon for several), open contours
    /// LineStrings, curves flattened within 1e-4 of each contour's size.
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        geo_interface(py, &self.inner.shape)
    }

    /// The SVG or JSON file the shape was read from, or None.
    #[getter]
    fn file(&self) -> Option<PathBuf> {
        self.inner.file.clone()
    }

    fn __repr__(&self) -> String {
        let s = &self.inner.shape;
        let holes = (0..s.len()).filter(|&i| s.is_hole(i)).count();
        format!(
            "Shape({} contour{}, {} hole{}, fill_rule='{}')",
            s.len(),
            if s.len() == 1 { "" } else { "s" },
            holes,
            if holes == 1 { "" } else { "s" },
            s.fill_rule()
        )
    }
}

/// Reads an SVG file (every filled element and subpath, transforms applied, the fill rule
/// and fill colour kept) or a JSON point list (`[[x, y], ...]` or `[[[x, y], ...], ...]`,
/// by extension or first character) as the CLI does. `largest=True` keeps only the largest
/// outline; `open=True` reads a point list as open polylines.
#[pyfunction]
#[pyo3(signature = (path, *, largest = false, open = false))]
pub(crate) fn read_svg(path: PathBuf, largest: bool, open: bool) -> PyResult<Shape> {
    Ok(Shape {
        inner: Arc::new(read_file(&path, open, largest)?),
    })
}
