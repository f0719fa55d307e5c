"""Every kind of error: an exception of the shapemorph.Error family with the library's message."""

import json

import numpy as np
import pytest
import shapely

import shapemorph as sm

TRI = np.array([[0, 0], [1, 0], [0, 1]], dtype=float)


def test_hierarchy():
    for e in (sm.SpecError, sm.ShapeError, sm.InputError, sm.IncompatibleError,
              sm.StageError, sm.InternalError):
        assert issubclass(e, sm.Error)
    assert issubclass(sm.Error, Exception)
    assert sm.ShapeError.contour is None and sm.SpecError.field == "" and sm.StageError.stage == ""


@pytest.mark.parametrize(
    "points, message, contour",
    [
        ([[0, 0], [np.nan, 1], [1, 1]],
         "invalid shape: contour 0: point 1 has a non-finite x coordinate (NaN)", 0),
        ([[0, 0], [1, np.inf], [1, 1]],
         "invalid shape: contour 0: point 1 has a non-finite y coordinate (inf)", 0),
        ([[0, 0], [1, 1], [0, 0]],
         "invalid shape: contour 0: a closed contour needs at least 3 distinct points, found 2", 0),
        ([[1, 1]] * 4, "invalid shape: contour 0: a closed contour needs at least 3 distinct points, found 1", 0),
        ([], "invalid shape: the shape has no contour that draws anything", None),
    ],
)
def test_shape_errors(points, message, contour):
    with pytest.raises(sm.ShapeError) as e:
        sm.Shape(np.array(points, dtype=float).reshape(-1, 2) if points else [])
    assert str(e.value) == message
    assert e.value.contour == contour


def test_shape_error_names_the_contour():
    bad = np.array([[0, 0], [1, 0], [2, np.nan]])
    with pytest.raises(sm.ShapeError, match=r"^invalid shape: contour 1: point 2 has a non-finite y") as e:
        sm.Shape([TRI, bad, TRI])
    assert e.value.contour == 1
    with pytest.raises(sm.ShapeError, match="too small for double precision"):
        sm.Shape(TRI * 1e-310)
    with pytest.raises(sm.ShapeError, match="overflows double precision"):
        sm.Shape(TRI * 1.7e308)
    with pytest.raises(sm.ShapeError, match=r"contour 0: a contour is an array of shape \(N, 2\), got \(3, 3\)"):
        sm.Shape(np.zeros((3, 3)))
    with pytest.raises(sm.ShapeError, match="contour 1: a contour is an array of shape"):
        sm.Shape([TRI, [1, 2, 3]])
    with pytest.raises(sm.ShapeError, match="has no contour"):
        sm.Shape(shapely.Point(0, 0))
    with pytest.raises(TypeError, match="a shape is an"):
        sm.Shape(object())


def test_spec_errors():
    cases = [
        ({"detector": {"d_max": -1}}, "detector.d_max",
         "invalid spec: `detector.d_max`: must be a finite number in (0, 0.5], got -1"),
        ({"sampling": {"samples": float("nan")}}, "sampling.samples",
         "invalid spec: `sampling.samples`: must be a finite number, got NaN"),
        ({"nonsense": {}}, "nonsense", None),
        ({"matcher": {"type": "no-such-stage"}}, "matcher.type", None),
        ({"sampling": {"samples": "many"}}, "sampling", None),
        ({"sampling": {"samples": None}}, "sampling.samples", None),
    ]
    for spec, field, message in cases:
        with pytest.raises(sm.SpecError) as e:
            sm.Pipeline(spec)
        assert e.value.field.startswith(field), (spec, e.value.field)
        assert str(e.value).startswith("invalid spec: "), str(e.value)
        if message:
            assert str(e.value) == message
    with pytest.raises(sm.SpecError, match=r"^invalid spec: not valid TOML \(line 1, column"):
        sm.Pipeline("sampling = [")
    with pytest.raises(sm.SpecError, match=r"^invalid spec: not valid JSON"):
        sm.Pipeline("{nope")
    with pytest.raises(sm.SpecError, match="keys of a spec table must be strings"):
        sm.Pipeline({1: 2})
    with pytest.raises(TypeError, match="a spec is None, a dict"):
        sm.Pipeline(42)


def test_spec_error_messages_are_the_libraries(cli, tmp_path):
    """The CLI prints the same message after the spec file's name."""
    spec = tmp_path / "bad.toml"
    spec.write_text("[detector]\nd_max = 2.0\n")
    with pytest.raises(sm.SpecError) as e:
        sm.Pipeline(spec.read_text())
    done = cli("spec", "--spec", spec, check=False)
    assert done.returncode == 2
    assert f"{spec}: {e.value}" in done.stderr
    # A spec file read by the bindings names the file as the CLI does.
    with pytest.raises(sm.SpecError) as from_file:
        sm.Pipeline(spec)
    assert str(from_file.value) == f"{spec}: {e.value}"
    assert from_file.value.field == "detector.d_max"


def test_input_errors(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg><path d='M0 0")
    with pytest.raises(sm.InputError, match=r"bad.svg: not a valid SVG file"):
        sm.read_svg(bad)
    empty = tmp_path / "empty.svg"
    empty.write_text('<svg xmlns="http://www.w3.org/2000/svg"><text>hi</text></svg>')
    with pytest.raises(sm.InputError, match="the SVG has no shape to morph"):
        sm.read_svg(empty)
    points = tmp_path / "p.json"
    points.write_text("[[0, 0], [1, 0], [0, 1e999]]")
    with pytest.raises(sm.InputError, match=r"point 2: the y coordinate is `1e999`, not a finite number"):
        sm.read_svg(points)
    points.write_text(json.dumps([[0, 0], [1, 0]]) + "x")
    with pytest.raises(sm.InputError, match="point list"):
        sm.read_svg(points)
    with pytest.raises(sm.InputError, match="arc of radius"):
        sm.Shape.from_svg_path("M0 0 A 1e300 1e300 0 0 1 1 1 Z")
    with pytest.raises(FileNotFoundError, match="no-such.svg"):
        sm.read_svg(tmp_path / "no-such.svg")
    with pytest.raises(ValueError, match="fill_rule must be"):
        sm.Shape(TRI, fill_rule="odd")


def test_outline_into_stroke_morphs():
    # Once refused as incompatible: an outline into a stroke now morphs, the outline cut
    # open where the matching costs least, every frame one open stroke.
    line = sm.Shape([[0, 0], [1, 1], [2, 0]], closed=False)
    for m in (sm.morph(TRI, line), sm.morph(line, TRI)):
        assert m.contour_count == 1
        ends = m.frame(0.0), m.frame(1.0)
        assert all(f[0].shape[1] == 2 for f in ends)
    assert sm.match(TRI, line) is not None


def test_stage_error():
    # Valid polygons whose size overflows the interpolation's double precision.
    a = np.array([[0, 0], [1, 0], [0, 1]]) * 1e307
    b = np.array([[0, 0], [1, 0.2], [0.1, 1], [-0.3, 0.5]]) * 1e307
    with pytest.raises(sm.StageError) as e:
        sm.morph(a, b)
    assert e.value.stage == "intrinsic"
    assert str(e.value) == "stage `intrinsic` failed: the polygons' size overflows double precision"
    # The matching alone does not need the interpolation.
    assert len(sm.match(a, b).pairs) > 0


def test_argument_errors(tmp_path):
    m = sm.morph(TRI, TRI[::-1] + 1)
    for t in (-0.1, 1.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match=r"t must be a finite number in \[0, 1\]"):
            m.frame(t)
        with pytest.raises(ValueError, match=r"t must be a finite number in \[0, 1\]"):
            m.frames([0.0, t])
        with pytest.raises(ValueError, match=r"t must be"):
            m.frame_path(t)
    with pytest.raises(ValueError, match="tolerance must be a finite distance above 0"):
        m.frame_path(0.5, tolerance=0.0)
    out = tmp_path / "m.svg"
    cases = [
        (dict(format="gif"), "format must be"),
        (dict(frames=1), "frames must be from 2 to 10000"),
        (dict(ease="bounce"), "accepted: linear, ease"),
        (dict(duration=0.0), r"duration must be in \(0, 3600\]"),
        (dict(tolerance=-1.0), "tolerance must be"),
        (dict(tolerance=1.0, polyline=True), "do not go together"),
        (dict(precision=13), "precision must be from 0 to 12"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            m.write(out, **kwargs)
        assert not out.exists()
    with pytest.raises(ValueError, match="no format given"):
        m.write(tmp_path / "m.gif")
    with pytest.raises(IndexError):
        sm.match(TRI, TRI).pairs_of(5)


def test_never_overwrites_an_input(shapes, tmp_path):
    src = tmp_path / "cat.svg"
    src.write_bytes((shapes / "cat.svg").read_bytes())
    m = sm.morph(sm.read_svg(src), sm.read_svg(shapes / "dog.svg"))
    with pytest.raises(ValueError, match="refusing to overwrite an input"):
        m.write(src)
    assert src.read_bytes() == (shapes / "cat.svg").read_bytes()
    # Nothing half-written is left behind when the directory cannot take the file.
    with pytest.raises(FileNotFoundError):
        m.write(tmp_path / "missing" / "out.svg")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cat.svg"]


def test_bad_inputs_raise_errors_never_panics():
    """Seeded random inputs (tiny, huge, degenerate, non-finite, repeated points): every call
    either works or raises a shapemorph.Error; nothing else escapes."""
    rng = np.random.default_rng(31)
    specials = [np.nan, np.inf, -np.inf, 0.0, 1e-320, 1e308, -1e308]
    for k in range(60):
        n = int(rng.integers(1, 12))
        pts = rng.normal(size=(n, 2)) * 10.0 ** rng.integers(-300, 300)
        if k % 3 == 0:
            pts[rng.integers(0, n)] = rng.choice(specials, 2)
        if k % 5 == 0:
            pts[:] = pts[0]
        other = rng.normal(size=(int(rng.integers(3, 9)), 2))
        for call in (lambda: sm.morph(pts, other), lambda: sm.match(other, pts),
                     lambda: sm.analyze([pts, other])):
            try:
                call()
            except sm.Error as e:
                assert str(e)
