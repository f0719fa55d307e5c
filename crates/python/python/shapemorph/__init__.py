"""shapemorph: perceptually based planar shape morphing.

Two shapes (numpy point arrays, shapely polygons, SVG files or path data) morph so that
their perceptually important parts stay in correspondence: feature points are found by
IPAN99, described by covariance descriptors, matched by a dynamic program that may skip
small features, and interpolated intrinsically by edge lengths and turning angles.

>>> import numpy as np, shapemorph
>>> angle = np.linspace(0, 2 * np.pi, 64, endpoint=False)
>>> circle = np.column_stack([np.cos(angle), np.sin(angle)])
>>> square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
>>> morph = shapemorph.morph(circle, square)
>>> [c.shape[1] for c in morph.frame(0.5)]
[2]

The work is done by the Rust library with the GIL released; errors are raised as
`shapemorph.Error` subclasses carrying the library's messages.
"""

from ._shapemorph import (
    Analysis as Analysis,
    Error as Error,
    FeaturePairs as FeaturePairs,
    Features as Features,
    IncompatibleError as IncompatibleError,
    InputError as InputError,
    InternalError as InternalError,
    Matching as Matching,
    Morph as Morph,
    Pipeline as Pipeline,
    Shape as Shape,
    ShapeError as ShapeError,
    SpecError as SpecError,
    StageError as StageError,
    __version__ as __version__,
    analyze as analyze,
    morph as morph,
    read_svg as read_svg,
    stages as stages,
)
from ._shapemorph import match as match  # noqa: A001 (the library's name)

__all__ = [
    "Analysis",
    "Error",
    "FeaturePairs",
    "Features",
    "IncompatibleError",
    "InputError",
    "InternalError",
    "Matching",
    "Morph",
    "Pipeline",
    "Shape",
    "ShapeError",
    "SpecError",
    "StageError",
    "analyze",
    "match",
    "morph",
    "read_svg",
    "stages",
]
