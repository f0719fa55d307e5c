"""Type stubs of the extension module (re-exported by `shapemorph`)."""

import os
import pathlib
from typing import Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Points = npt.NDArray[np.float64]
"""An (N, 2) float64 array of points."""

ShapeLike = Union[
    "Shape",
    npt.ArrayLike,
    Sequence[npt.ArrayLike],
    str,
    "os.PathLike[str]",
    Any,  # any object with __geo_interface__ (shapely geometries)
]
"""What a shape may be given as: a Shape, an (N, 2) array, a list of them (or a (K, N, 2)
array), an object with `__geo_interface__`, or the path of an SVG file or JSON point list."""

SpecLike = Union[None, dict[str, Any], str, "os.PathLike[str]"]
"""A spec: None (the defaults), a dict, a TOML or JSON string, or a spec file's path."""

class Error(Exception):
    """The base of every shapemorph error: its message is the library's."""

class SpecError(Error):
    """A spec could not be read or holds a value no stage accepts."""

    field: str
    """The dotted path of the field at fault (`detector.d_max`), '' for the whole spec."""

class ShapeError(Error):
    """A shape or one of its contours is not usable."""

    contour: Optional[int]
    """The index of the contour at fault, or None."""

class InputError(Error):
    """An SVG document, path data or JSON point list could not be read."""

class IncompatibleError(Error):
    """Two valid shapes cannot be matched or morphed (closed against open)."""

class StageError(Error):
    """A stage failed on a valid input."""

    stage: str
    """The stage's type tag."""

class InternalError(Error):
    """A bug in shapemorph: an internal invariant did not hold (or the library panicked)."""

class Shape:
    """One or several contours: separate parts, holes, open strokes.

    Holes follow from the nesting and the fill rule ('nonzero' by default for arrays, where a
    hole runs the other way round; 'evenodd' for `__geo_interface__` objects).
    """

    def __init__(
        self,
        contours: ShapeLike,
        *,
        closed: bool = True,
        fill_rule: Optional[Literal["nonzero", "evenodd"]] = None,
    ) -> None: ...
    @staticmethod
    def from_svg_path(d: str, *, fill_rule: Literal["nonzero", "evenodd"] = "nonzero") -> Shape:
        """A shape from SVG path data, every subpath a contour (arcs become curves)."""
    def __len__(self) -> int:
        """The number of contours."""
    @property
    def contours(self) -> list[Points]:
        """Each contour's vertices (segment ends) as an (N, 2) float64 array."""
    @property
    def closed(self) -> list[bool]:
        """Whether each contour is closed."""
    @property
    def holes(self) -> list[bool]:
        """Whether each contour is a hole."""
    @property
    def parents(self) -> list[Optional[int]]:
        """Each contour's parent: the smallest closed contour enclosing it, or None."""
    @property
    def fill_rule(self) -> Literal["nonzero", "evenodd"]:
        """The fill rule."""
    @property
    def area(self) -> float:
        """The filled area (holes subtracted)."""
    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """The bounding box (x0, y0, x1, y1)."""
    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """The shape as a GeoJSON geometry (Polygon, MultiPolygon, LineString, ...)."""
    @property
    def file(self) -> Optional[pathlib.Path]:
        """The file the shape was read from, or None."""

def read_svg(path: Union[str, os.PathLike[str]], *, largest: bool = False, open: bool = False) -> Shape:
    """Reads an SVG file or JSON point list as the CLI does (every subpath, or the largest)."""

class Features:
    """Feature points as arrays, one entry per feature, in contour order."""

    points: Points
    """(F, 2) positions in the input's coordinates."""
    s: npt.NDArray[np.float64]
    """(F,) arc-length fractions from the start of each feature's contour."""
    contour: npt.NDArray[np.int64]
    """(F,) contour indices."""
    index: npt.NDArray[np.int64]
    """(F,) feature indices within their contours."""
    kind: list[Literal["corner", "endpoint", "virtual"]]
    """The kind of each feature."""
    strength: npt.NDArray[np.float64]
    """(F,) the detector's sharpness of each feature."""
    def __len__(self) -> int: ...

class FeaturePairs:
    """Matched feature pairs as arrays, one entry per pair, contour pair by contour pair."""

    source: Points
    """(P, 2) source feature positions."""
    target: Points
    """(P, 2) target feature positions."""
    source_s: npt.NDArray[np.float64]
    """(P,) arc-length fractions of the source features."""
    target_s: npt.NDArray[np.float64]
    """(P,) arc-length fractions of the target features."""
    source_contour: npt.NDArray[np.int64]
    """(P,) source contour indices."""
    target_contour: npt.NDArray[np.int64]
    """(P,) target contour indices."""
    source_index: npt.NDArray[np.int64]
    """(P,) source feature indices within their contours."""
    target_index: npt.NDArray[np.int64]
    """(P,) target feature indices within their contours."""
    cost: npt.NDArray[np.float64]
    """(P,) the matcher's cost of each pair."""
    def __len__(self) -> int: ...

class Analysis:
    """A shape's samples and feature points; pass it to match or morph to analyse once."""

    @property
    def shape(self) -> Shape:
        """The shape analysed."""
    @property
    def features(self) -> Features:
        """The feature points of every contour."""
    @property
    def samples(self) -> list[int]:
        """The number of samples of each contour."""
    def __len__(self) -> int:
        """The number of contours."""

class Matching:
    """The feature matching of two shapes: contour pairs and their feature pairs."""

    @property
    def contour_pairs(self) -> list[tuple[Optional[int], Optional[int], float]]:
        """(source, target, cost) of each contour pair; None for no partner."""
    @property
    def cost(self) -> float:
        """The total cost of the feature matchings."""
    @property
    def match_costs(self) -> list[Optional[float]]:
        """Each contour pair's matching cost (None without a partner)."""
    @property
    def pairs(self) -> FeaturePairs:
        """Every feature pair."""
    def pairs_of(self, k: int) -> FeaturePairs:
        """The feature pairs of contour pair k."""
    @property
    def source_features(self) -> Features:
        """The source's features as matched."""
    @property
    def target_features(self) -> Features:
        """The target's features as matched."""
    def __len__(self) -> int:
        """The number of contour pairs."""

class Morph:
    """A prepared morph between two shapes: frame(t) is cheap."""

    def frame(self, t: float) -> list[Points]:
        """The frame at t in [0, 1]: one (N, 2) float64 array per contour."""
    def frames(self, ts: Union[Sequence[float], npt.NDArray[np.float64]]) -> list[npt.NDArray[np.float64]]:
        """The frames at every t: one (len(ts), N, 2) array per contour."""
    def frame_path(self, t: float, tolerance: Optional[float] = None, precision: Optional[int] = None) -> str:
        """The frame at t as SVG path data of cubic Béziers within tolerance."""
    def write(
        self,
        path: Union[str, os.PathLike[str]],
        format: Optional[Literal["svg", "frames", "html", "json", "lottie"]] = None,
        *,
        frames: int = 30,
        ease: str = "linear",
        duration: float = 2.0,
        tolerance: Optional[float] = None,
        polyline: bool = False,
        precision: Optional[int] = None,
        title: Optional[str] = None,
    ) -> None:
        """Writes the morph as `shapemorph morph` does (whole or not at all)."""
    @property
    def contour_count(self) -> int:
        """The number of contours of every frame."""
    @property
    def vertex_counts(self) -> list[int]:
        """The vertex count of each contour."""
    @property
    def closed(self) -> list[bool]:
        """Whether each contour is closed."""
    @property
    def contour_pairs(self) -> list[tuple[Optional[int], Optional[int], float]]:
        """(source, target, cost) of each frame contour."""
    @property
    def fill_rule(self) -> Literal["nonzero", "evenodd"]:
        """The fill rule of the frames."""

class Pipeline:
    """A morphing pipeline: sampling, the five stages and their parameters; immutable and
    usable from many threads at once."""

    def __init__(self, spec: SpecLike = None) -> None: ...
    @staticmethod
    def flubber() -> Pipeline:
        """flubber's method as a pipeline: the baseline."""
    def spec(self) -> dict[str, Any]:
        """The whole spec as a dict, every default filled in."""
    def to_toml(self) -> str:
        """The whole spec as TOML."""
    def to_json(self) -> str:
        """The whole spec as JSON."""
    def analyze(self, shape: ShapeLike) -> Analysis:
        """Samples and feature points of a shape."""
    def match(self, source: Union[ShapeLike, Analysis], target: Union[ShapeLike, Analysis]) -> Matching:
        """The feature matching of two shapes or analyses."""
    def morph(self, source: Union[ShapeLike, Analysis], target: Union[ShapeLike, Analysis]) -> Morph:
        """The morph of two shapes or analyses."""

def stages() -> list[dict[str, str]]:
    """Every stage type a spec can name: {'kind', 'section', 'tag', 'summary'}."""

def analyze(shape: ShapeLike) -> Analysis:
    """The default pipeline's analyze."""

def match(source: Union[ShapeLike, Analysis], target: Union[ShapeLike, Analysis]) -> Matching:
    """The default pipeline's match."""

def morph(source: Union[ShapeLike, Analysis], target: Union[ShapeLike, Analysis]) -> Morph:
    """The default pipeline's morph."""
