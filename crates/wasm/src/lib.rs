//! WebAssembly bindings of shapemorph (wasm-bindgen), the core of the npm package
//! `shapemorph`.
//!
//! The JavaScript API (`interpolate`, `morph`, `stages`, in flubber's idiom) is the package's
//! `index.js` (js/index.js here), written over the few exports of this crate: shapes from SVG
//! path data or flat point lists ([`Shape`]), pipelines from JSON specs ([`Pipeline`]),
//! morphs and their frames ([`Morph`]) and the stage list ([`stages_json`]). Every library
//! error becomes a JavaScript `Error` carrying the library's message.
//!
//! The crate also builds on the host (an `rlib`), where the same functions are plain Rust:
//!
//! ```
//! use shapemorph_wasm::{Pipeline, Shape};
//! let square = Shape::from_points(&[0.0, 0.0, 10.0, 0.0, 10.0, 10.0, 0.0, 10.0], &[4], true)?;
//! let diamond = Shape::from_path("M5 -2 L12 5 L5 12 L-2 5 Z")?;
//! let morph = Pipeline::new(None)?.morph(&square, &diamond)?;
//! assert_eq!(morph.contour_count(), 1);
//! assert!(morph.frame_path(0.5, None)?.starts_with('M'));
//! # Ok::<(), shapemorph_wasm::Error>(())
//! ```

use std::fmt;

use shapemorph::kurbo::{BezPath, PathEl, Point, Shape as _};
use shapemorph::{Contour, ShapeMorph};
use wasm_bindgen::prelude::*;

/// An error of the bindings: the library's message, thrown in JavaScript as an `Error`.
///
/// ```
/// let e = shapemorph_wasm::Shape::from_path("M0 0 L").unwrap_err();
/// assert!(!e.to_string().is_empty());
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error(String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl Error {
    fn new(message: impl Into<String>) -> Error {
        Error(message.into())
    }

    fn of(e: impl fmt::Display) -> Error {
        Error(e.to_string())
    }
}

impl From<Error> for JsValue {
    fn from(e: Error) -> JsValue {
        js_sys::Error::new(&e.0).into()
    }
}

/// Names both bundled pipelines so that every bundled stage crate is linked into the module:
/// the stage registry is filled by link-time constructors (inventory, typetag), and a module
/// that named only the spec reader would link no stage at all.
fn link_stages() {
    let _ = std::hint::black_box(shapemorph::flubber_pipeline as fn() -> shapemorph::Pipeline);
    let _ = std::hint::black_box(shapemorph::default_pipeline as fn() -> shapemorph::Pipeline);
    // The one bundled stage neither bundled pipeline uses.
    let _ = std::hint::black_box(
        <shapemorph::simple::Simple as Default>::default as fn() -> shapemorph::simple::Simple,
    );
}

/// Every stage type a spec can name, as JSON: an array of `{"kind", "section", "tag",
/// "summary"}` sorted by kind and tag (what `shapemorph stages` lists).
///
/// ```
/// let stages: serde_json::Value = serde_json::from_str(&shapemorph_wasm::stages_json()).unwrap();
/// assert!(stages.as_array().unwrap().iter().any(|s| s["tag"] == "skip-dp"));
/// ```
#[wasm_bindgen(js_name = stagesJson)]
#[must_use]
pub fn stages_json() -> String {
    link_stages();
    let list: Vec<serde_json::Value> = shapemorph::stage::stages()
        .into_iter()
        .map(|s| {
            serde_json::json!({
                "kind": s.kind.to_string(),
                "section": s.kind.section(),
                "tag": s.tag,
                "summary": s.summary,
            })
        })
        .collect();
    serde_json::Value::Array(list).to_string()
}

/// A shape of one or several contours.
///
/// ```
/// let ring = shapemorph_wasm::Shape::from_path(
///     "M0 0 H10 V10 H0 Z M3 3 V7 H7 V3 Z",
/// )?;
/// assert_eq!(ring.contour_count(), 2);
/// # Ok::<(), shapemorph_wasm::Error>(())
/// ```
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Shape {
    inner: shapemorph::Shape,
}

/// The largest coordinate or arc radius path data may hold: a drawing is far smaller, and an
/// arc of a larger radius would expand to a number of curve pieces that grows with it.
const MAX_COORDINATE: f64 = 1e12;

/// The numbers of SVG path data, as far as they can be told apart, each checked to be at
/// most [`MAX_COORDINATE`] in magnitude.
fn check_numbers(d: &str) -> Result<(), Error> {
    let bytes = d.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_digit() || c == b'.' {
            let start = i;
            // A number: digits, one '.', an exponent with its sign.
            let mut seen_dot = false;
            while i < bytes.len() {
                let b = bytes[i];
                if b.is_ascii_digit() {
                    i += 1;
                } else if b == b'.' && !seen_dot {
                    seen_dot = true;
                    i += 1;
                } else if (b == b'e' || b == b'E')
                    && bytes
                        .get(i + 1)
                        .is_some_and(|n| n.is_ascii_digit() || *n == b'-' || *n == b'+')
                {
                    i += 2;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                    break;
                } else {
                    break;
                }
            }
            let x: f64 = d[start..i].parse().unwrap_or(f64::INFINITY);
            if x.is_nan() || x > MAX_COORDINATE {
                return Err(Error::new(format!(
                    "the path data's number {} is larger than {MAX_COORDINATE:e}, the largest a coordinate or radius may be",
                    &d[start..i]
                )));
            }
        } else {
            i += 1;
        }
    }
    Ok(())
}

/// The contours of SVG path data: every subpath with a segment, closed (a filled path's
/// subpaths are closed when drawn, as flubber reads them).
fn path_contours(d: &str) -> Result<Vec<Contour>, Error> {
    if d.trim().is_empty() {
        return Err(Error::new("the path data is empty"));
    }
    check_numbers(d)?;
    let path = BezPath::from_svg(d).map_err(|e| Error::new(format!("bad path data: {e}")))?;
    let mut subpaths: Vec<BezPath> = Vec::new();
    for el in path.elements() {
        match el {
            PathEl::MoveTo(_) => subpaths.push(BezPath::new()),
            _ if subpaths.is_empty() => subpaths.push(BezPath::new()),
            _ => {}
        }
        if let Some(last) = subpaths.last_mut() {
            last.push(*el);
        }
    }
    subpaths.retain(|p| p.segments().next().is_some());
    if subpaths.is_empty() {
        return Err(Error::new("the path data draws nothing (no segment)"));
    }
    subpaths
        .iter()
        .enumerate()
        .map(|(k, p)| {
            Contour::from_bezpath_as(p, true).map_err(|e| Error::new(format!("subpath {k}: {e}")))
        })
        .collect()
}

#[wasm_bindgen]
impl Shape {
    /// The shape of SVG path data (every subpath with a segment a closed contour, as a
    /// filled `<path d="...">` draws it; holes follow from the nesting under the non-zero
    /// rule).
    ///
    /// # Errors
    /// Malformed path data, or path data without a contour that can be morphed.
    #[wasm_bindgen(js_name = fromPath)]
    pub fn from_path(d: &str) -> Result<Shape, Error> {
        let inner = shapemorph::Shape::from_contours(path_contours(d)?).map_err(Error::of)?;
        Ok(Shape { inner })
    }

    /// The shape of point lists: `coords` the `x, y` pairs of every contour one after the
    /// other, `counts` the number of points of each contour, every contour `closed` or not.
    ///
    /// # Errors
    /// Counts that do not add up to the coordinates, non-finite coordinates, or a contour
    /// that is not valid (too few distinct points).
    #[wasm_bindgen(js_name = fromPoints)]
    pub fn from_points(coords: &[f64], counts: &[u32], closed: bool) -> Result<Shape, Error> {
        let total: u64 = counts.iter().map(|&n| u64::from(n)).sum();
        if !coords.len().is_multiple_of(2) || total != coords.len() as u64 / 2 {
            return Err(Error::new(format!(
                "{} coordinates do not make the {total} points of the contours' counts",
                coords.len()
            )));
        }
        if counts.is_empty() {
            return Err(Error::new("a shape needs at least one contour"));
        }
        let mut at = 0;
        let mut contours = Vec::with_capacity(counts.len());
        for (k, &n) in counts.iter().enumerate() {
            let n = n as usize;
            let points: Vec<Point> = coords[2 * at..2 * (at + n)]
                .chunks_exact(2)
                .map(|c| Point::new(c[0], c[1]))
                .collect();
            at += n;
            let c = Contour::from_points(&points, closed)
                .map_err(|e| Error::new(format!("contour {k}: {e}")))?;
            contours.push(c);
        }
        let inner = shapemorph::Shape::from_contours(contours).map_err(Error::of)?;
        Ok(Shape { inner })
    }

    /// The number of contours.
    #[wasm_bindgen(getter, js_name = contourCount)]
    #[must_use]
    pub fn contour_count(&self) -> usize {
        self.inner.len()
    }
}

/// A morphing pipeline from a spec.
///
/// ```
/// let p = shapemorph_wasm::Pipeline::new(Some(r#"{"pose": "free"}"#.into()))?;
/// assert!(shapemorph_wasm::Pipeline::new(Some(r#"{"pose": 3}"#.into())).is_err());
/// let same = shapemorph_wasm::Pipeline::new(Some(p.spec_json()?))?;
/// assert_eq!(p.spec_json()?, same.spec_json()?);
/// # Ok::<(), shapemorph_wasm::Error>(())
/// ```
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Pipeline {
    inner: shapemorph::Pipeline,
}

#[wasm_bindgen]
impl Pipeline {
    /// The paper's pipeline with its defaults (`None`), or a spec as JSON text (the TOML
    /// spec's structure; a partial spec fills in the defaults). TOML is not read here: its
    /// parser would add a tenth to the module.
    ///
    /// # Errors
    /// A spec that is not valid, naming the field.
    #[wasm_bindgen(constructor)]
    pub fn new(spec: Option<String>) -> Result<Pipeline, Error> {
        link_stages();
        let inner = match spec {
            None => shapemorph::default_pipeline(),
            Some(s) => shapemorph::Pipeline::from_json(&s).map_err(Error::of)?,
        };
        Ok(Pipeline { inner })
    }

    /// flubber's method as a pipeline (every sample a feature, the best cyclic offset,
    /// linear blending, contour `k` with contour `k`).
    #[must_use]
    pub fn flubber() -> Pipeline {
        Pipeline {
            inner: shapemorph::flubber_pipeline(),
        }
    }

    /// The spec of the pipeline as JSON text (every field).
    ///
    /// # Errors
    /// A stage that cannot be written (one of an embedder's, without serde support).
    #[wasm_bindgen(js_name = specJson)]
    pub fn spec_json(&self) -> Result<String, Error> {
        self.inner.to_json().map_err(Error::of)
    }

    /// The morph of `source` into `target`.
    ///
    /// # Errors
    /// Shapes the pipeline cannot morph (the library's message).
    pub fn morph(&self, source: &Shape, target: &Shape) -> Result<Morph, Error> {
        let inner = self
            .inner
            .morph_shapes(&source.inner, &target.inner)
            .map_err(Error::of)?;
        Ok(Morph { inner })
    }
}

/// A prepared morph: frames are cheap.
///
/// Frame contour `k` is pair `k`: source contours first, in the source's order (each paired
/// or vanishing), then the target contours that appear. Every frame has the same contours
/// with the same vertex counts.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Morph {
    inner: ShapeMorph,
}

/// `t` if it is a finite number in `[0, 1]`.
fn check_t(t: f64) -> Result<f64, Error> {
    if t.is_finite() && (0.0..=1.0).contains(&t) {
        Ok(t)
    } else {
        Err(Error::new(format!(
            "t must be a finite number in [0, 1], got {t}"
        )))
    }
}

/// Decimals of SVG path data that keep the rounding within a tenth of `tolerance`.
fn decimals_for(tolerance: f64) -> u8 {
    let d = (5.0 / tolerance).log10().ceil();
    if d.is_finite() {
        d.clamp(0.0, 17.0) as u8
    } else {
        17
    }
}

#[wasm_bindgen]
impl Morph {
    /// The frame at `t` in `[0, 1]`: the `x, y` pairs of every contour one after the other
    /// (`vertexCounts` says where each contour starts).
    ///
    /// # Errors
    /// `t` outside `[0, 1]` or not a number.
    #[wasm_bindgen(js_name = frameFlat)]
    pub fn frame_flat(&self, t: f64) -> Result<Vec<f64>, Error> {
        let t = check_t(t)?;
        let mut frame = Vec::new();
        self.inner.frame_into(t, &mut frame);
        Ok(frame.iter().flatten().flat_map(|p| [p.x, p.y]).collect())
    }

    /// The frame at `t` as SVG path data of cubic Béziers within `tolerance` (default 1e-3
    /// of the frame's bounding-box diagonal) of the exact frame, every contour a subpath.
    ///
    /// # Errors
    /// `t` outside `[0, 1]`, or a tolerance that is not a finite distance above 0.
    #[wasm_bindgen(js_name = framePath)]
    pub fn frame_path(&self, t: f64, tolerance: Option<f64>) -> Result<String, Error> {
        let t = check_t(t)?;
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(Error::new(format!(
                    "tolerance must be a finite distance above 0, got {tol}"
                )));
            }
        }
        let tol = tolerance.unwrap_or_else(|| {
            let b = self.inner.frame_path(t).bounding_box();
            1e-3 * b.width().hypot(b.height())
        });
        // A frame of one point (every contour vanished) has no size: any tolerance fits.
        let tol = if tol > 0.0 && tol.is_finite() {
            tol
        } else {
            1e-9
        };
        let path = self.inner.frame_bezpath(t, tol);
        Ok(shapemorph::svg::bezpath_d(&path, decimals_for(tol)))
    }

    /// The frame at `t` as SVG path data of its polygons (what flubber draws: every vertex
    /// a line's end), coordinates rounded within 1e-5 of the frame's bounding-box diagonal.
    /// Much cheaper than [`Morph::frame_path`]'s curves.
    ///
    /// # Errors
    /// `t` outside `[0, 1]` or not a number.
    #[wasm_bindgen(js_name = framePolygons)]
    pub fn frame_polygons(&self, t: f64) -> Result<String, Error> {
        let t = check_t(t)?;
        let mut frame = Vec::new();
        self.inner.frame_into(t, &mut frame);
        let mut path = BezPath::new();
        for (k, contour) in frame.iter().enumerate() {
            for (i, p) in contour.iter().enumerate() {
                if i == 0 {
                    path.move_to(*p);
                } else {
                    path.line_to(*p);
                }
            }
            if self.inner.is_closed(k) && !contour.is_empty() {
                path.close_path();
            }
        }
        let b = path.bounding_box();
        let size = b.width().hypot(b.height());
        let decimals = if size > 0.0 && size.is_finite() {
            decimals_for(1e-4 * size)
        } else {
            17
        };
        Ok(shapemorph::svg::bezpath_d(&path, decimals))
    }

    /// The number of contours of every frame.
    #[wasm_bindgen(getter, js_name = contourCount)]
    #[must_use]
    pub fn contour_count(&self) -> usize {
        self.inner.contour_count()
    }

    /// The vertex count of each contour (the same in every frame).
    #[wasm_bindgen(getter, js_name = vertexCounts)]
    #[must_use]
    pub fn vertex_counts(&self) -> Vec<u32> {
        self.inner
            .vertex_counts()
            .into_iter()
            .map(|n| u32::try_from(n).unwrap_or(u32::MAX))
            .collect()
    }

    /// Whether each contour is closed (1) or open (0).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn closed(&self) -> Vec<u8> {
        (0..self.inner.contour_count())
            .map(|k| u8::from(self.inner.is_closed(k)))
            .collect()
    }

    /// Which contour became which, as JSON: an array of `{"source", "target", "cost"}`,
    /// `null` for a contour that vanishes or appears.
    #[wasm_bindgen(js_name = pairsJson)]
    #[must_use]
    pub fn pairs_json(&self) -> String {
        let list: Vec<serde_json::Value> = self
            .inner
            .pairs()
            .iter()
            .map(|p| {
                serde_json::json!({
                    "source": p.source,
                    "target": p.target,
                    "cost": if p.cost.is_finite() { serde_json::json!(p.cost) } else { serde_json::Value::Null },
                })
            })
            .collect();
        serde_json::Value::Array(list).to_string()
    }

    /// The morph's notes (what the library could not do as asked, e.g. frames left
    /// intrinsic where the ends cross), one sentence each.
    #[must_use]
    pub fn notes(&self) -> Vec<String> {
        self.inner.notes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, s: f64) -> Shape {
        Shape::from_points(&[x, 0.0, x + s, 0.0, x + s, s, x, s], &[4], true).unwrap()
    }

    #[test]
    fn path_data_is_read() {
        let s = Shape::from_path("M0 0 L10 0 L10 10 L0 10 Z m3 3 v4 h4 v-4 z").unwrap();
        assert_eq!(s.contour_count(), 2);
        // Open subpaths are closed; a lone moveto is no contour.
        let s = Shape::from_path("M50 50 M0 0 L10 0 L10 10").unwrap();
        assert_eq!(s.contour_count(), 1);
        assert!(s.inner.contour(0).is_closed());
        // Arcs.
        let s = Shape::from_path("M0 50 A50 50 0 1 1 100 50 A50 50 0 1 1 0 50 Z").unwrap();
        assert!((s.inner.area().abs() - std::f64::consts::PI * 2500.0).abs() < 25.0);
        for bad in [
            "M0 0 L",
            "M0 0 L1e13 0 L0 1 Z",
            "M0 0 A1e300 1 0 0 1 5 5 Z",
            "M 1e999 0",
            "M5 5",
            "Q",
        ] {
            assert!(Shape::from_path(bad).is_err(), "{bad}");
        }
        assert!(check_numbers("M-1e12-5.5e3.5 .5").is_ok());
        assert!(check_numbers("M1.5e13").is_err());
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(Shape::from_path("  ").is_err());
        assert!(Shape::from_points(&[0.0, 0.0, 1.0], &[1], true).is_err());
        assert!(Shape::from_points(&[], &[], true).is_err());
        assert!(Shape::from_points(&[0.0, 0.0, f64::NAN, 1.0, 1.0, 1.0], &[3], true).is_err());
        let m = Pipeline::new(None)
            .unwrap()
            .morph(&square(0.0, 10.0), &square(5.0, 20.0))
            .unwrap();
        for t in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
            assert!(m.frame_flat(t).is_err());
            assert!(m.frame_path(t, None).is_err());
        }
        assert!(m.frame_path(0.5, Some(0.0)).is_err());
        assert!(m.frame_polygons(f64::NAN).is_err());
        assert!(m.frame_polygons(0.0).unwrap().starts_with("M0 0 L"));
        assert!(m.frame_path(0.5, Some(f64::NAN)).is_err());
        let e = Pipeline::new(Some(r#"{"matcher": {"type": "nope"}}"#.into())).unwrap_err();
        assert!(e.to_string().contains("nope"), "{e}");
    }

    #[test]
    fn frames_are_the_native_frames() {
        let (a, b) = (square(0.0, 10.0), square(5.0, 20.0));
        let p = Pipeline::new(None).unwrap();
        let m = p.morph(&a, &b).unwrap();
        let native = shapemorph::default_pipeline()
            .morph_shapes(&a.inner, &b.inner)
            .unwrap();
        for t in [0.0, 0.25, 0.5, 1.0] {
            let flat = m.frame_flat(t).unwrap();
            let expected: Vec<f64> = native
                .frame(t)
                .iter()
                .flatten()
                .flat_map(|p| [p.x, p.y])
                .collect();
            assert_eq!(flat, expected);
        }
        let counts = m.vertex_counts();
        assert_eq!(
            counts.iter().sum::<u32>() as usize * 2,
            m.frame_flat(0.0).unwrap().len()
        );
        // The ends are the inputs' vertices (a square's corners among them).
        let first = m.frame_flat(0.0).unwrap();
        assert!(first
            .chunks_exact(2)
            .any(|c| (c[0] - 10.0).abs() < 1e-9 && (c[1] - 10.0).abs() < 1e-9));
        let pairs: serde_json::Value = serde_json::from_str(&m.pairs_json()).unwrap();
        assert_eq!(pairs[0]["source"], 0);
        assert_eq!(pairs[0]["target"], 0);
    }

    #[test]
    fn every_stage_is_listed() {
        let v: serde_json::Value = serde_json::from_str(&stages_json()).unwrap();
        let tags: Vec<&str> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["tag"].as_str().unwrap())
            .collect();
        // Every bundled stage: the 13 the plugins register.
        let mut all = [
            "covariance",
            "cyclic-offset",
            "every-sample",
            "index",
            "intrinsic",
            "ipan",
            "linear",
            "position",
            "procrustes",
            "sample-dp",
            "simple",
            "skip-dp",
            "turning-angle",
        ];
        let mut sorted = tags.clone();
        sorted.sort_unstable();
        all.sort_unstable();
        assert_eq!(sorted, all);
    }

    #[test]
    fn decimals_keep_a_tenth_of_the_tolerance() {
        assert_eq!(decimals_for(0.05), 2);
        assert_eq!(decimals_for(1e-3), 4);
        assert_eq!(decimals_for(1e-30), 17);
    }
}
