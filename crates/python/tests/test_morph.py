"""Morphs: frames equal to the Rust library's bit for bit (the CLI's exact JSON), the CLI's
outputs byte for byte, frames from threads with the GIL released."""

import json
import re
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import shapemorph as sm

from test_pipeline import PAIRS, exact


def geometry(data, fmt):
    """The frames' geometry in an output: every path's `d` (svg, html, frames) or every
    Lottie path vertex list, in order. The bindings draw in the preview style over the
    frames' box (their shapes carry no SVG paint), where the CLI draws the inputs' paint in
    their viewBox: the geometry is what must be the same, bit for bit as text."""
    if fmt == "lottie":
        out = []

        def walk(v):
            if isinstance(v, dict):
                for k in sorted(v):
                    if k in ("v", "i", "o") and isinstance(v[k], list):
                        out.append(json.dumps(v[k]))
                    else:
                        walk(v[k])
            elif isinstance(v, list):
                for x in v:
                    walk(x)

        walk(json.loads(data))
        return out
    text = data.decode()
    return [a or b for a, b in re.findall(r'\sd="([^"]*)"|"d":\s*"([^"]*)"', text)]


def svg(shapes, name):
    return shapes / f"{name}.svg"


@pytest.mark.parametrize("a, b", PAIRS)
def test_frames_equal_the_libraries_bit_for_bit(a, b, shapes, cli, tmp_path):
    out = tmp_path / "frames.json"
    cli("morph", svg(shapes, a), svg(shapes, b), "-o", out, "--format", "json",
        "--frames", 9, "--ease", "ease-in-out")
    theirs = json.loads(out.read_text())["frames"]
    m = sm.morph(sm.read_svg(svg(shapes, a)), sm.read_svg(svg(shapes, b)))
    ts = [f["t"] for f in theirs]
    many = m.frames(ts)
    assert m.contour_count == len(theirs[0]["contours"]) == len(many)
    for i, f in enumerate(theirs):
        one = m.frame(f["t"])
        assert [c.shape[0] for c in one] == m.vertex_counts
        for k, c in enumerate(f["contours"]):
            assert np.array_equal(exact(one[k]), exact(c)), (a, b, i, k)
            assert np.array_equal(many[k][i], one[k])
            assert one[k].dtype == np.float64 and one[k].shape[1] == 2
    # The bindings write the same bytes as the CLI.
    ours = tmp_path / "ours.json"
    m.write(ours, frames=9, ease="ease-in-out")
    assert ours.read_bytes() == out.read_bytes()


@pytest.mark.parametrize("fmt, ext, extra", [
    ("svg", "svg", []),
    ("html", "html", []),
    ("lottie", "json", []),
    ("svg", "svg", ["--polyline", "--precision", "5"]),
    ("svg", "svg", ["--tolerance", "0.5", "--ease", "ease", "--duration", "3"]),
])
def test_outputs_equal_the_clis(fmt, ext, extra, shapes, cli, tmp_path):
    a, b = svg(shapes, "cat"), svg(shapes, "horse")
    theirs = tmp_path / f"cli.{ext}"
    cli("morph", a, b, "-o", theirs, "--format", fmt, "--frames", 12, *extra)
    kwargs = {"frames": 12}
    it = iter(extra)
    for flag in it:
        key = flag.lstrip("-")
        if key == "polyline":
            kwargs["polyline"] = True
        else:
            value = next(it)
            kwargs[key] = value if key == "ease" else (int(value) if key == "precision" else float(value))
    m = sm.morph(sm.read_svg(a), sm.read_svg(b))
    ours = tmp_path / f"ours.{ext}"
    m.write(ours, format=fmt, **kwargs)
    got, want = geometry(ours.read_bytes(), fmt), geometry(theirs.read_bytes(), fmt)
    assert want and got == want


def test_frame_files_equal_the_clis(shapes, cli, tmp_path):
    a, b = svg(shapes, "letter-B"), svg(shapes, "letter-P")
    cli("morph", a, b, "-o", tmp_path / "cli", "--format", "frames", "--frames", 4)
    m = sm.morph(sm.read_svg(a), sm.read_svg(b))
    m.write(tmp_path / "ours", format="frames", frames=4)
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == ["frame-000.svg", "frame-001.svg", "frame-002.svg", "frame-003.svg"]
    assert sorted(p.name for p in (tmp_path / "ours").iterdir()) == names
    for n in names:
        got = geometry((tmp_path / "ours" / n).read_bytes(), "svg")
        want = geometry((tmp_path / "cli" / n).read_bytes(), "svg")
        assert want and got == want
    # Into an existing directory: the files are replaced.
    m.write(tmp_path / "ours", format="frames", frames=4)
    assert sorted(p.name for p in (tmp_path / "ours").iterdir()) == names


def circle(n, r=1.0, c=(0.0, 0.0)):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a)])


def test_frame_ends_and_properties():
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    m = sm.morph(circle(64), square)
    assert m.contour_count == 1 and m.closed == [True] and m.fill_rule == "nonzero"
    assert m.contour_pairs[0][:2] == (0, 0)
    (start,) = m.frame(0.0)
    # The source's own vertices are among the frame's at t = 0.
    src = {tuple(p) for p in circle(64)}
    assert src <= {tuple(p) for p in start}
    (end,) = m.frame(1.0)
    assert np.allclose(np.abs(end).max(axis=0), [1, 1], atol=1e-12)
    assert "1 contour" in repr(m)
    frames = m.frames(np.linspace(0, 1, 1000))
    assert frames[0].shape == (1000, m.vertex_counts[0], 2)


def test_holes_and_shapely_morph():
    shapely = pytest.importorskip("shapely")
    ring = shapely.Point(0, 0).buffer(10).difference(shapely.Point(0, 0).buffer(4))
    square = shapely.box(-8, -8, 8, 8)
    m = sm.morph(ring, square)
    assert m.contour_count == 2
    assert m.contour_pairs[1][1] is None  # the hole closes up
    last = m.frame(1.0)
    assert np.all(last[1] == last[1][0])  # a point: draws nothing


def test_frame_path_is_within_tolerance():
    m = sm.morph(circle(200), circle(7, 2.0))
    tol = 1e-3
    d = m.frame_path(0.4, tolerance=tol)
    assert d.startswith("M") and "C" in d
    back = sm.Shape.from_svg_path(d)
    (exact_frame,) = m.frame(0.4)
    for p in back.contours[0]:
        assert np.min(np.hypot(*(exact_frame - p).T)) <= tol
    assert m.frame_path(0.4) == m.frame_path(0.4, tolerance=None)
    assert m.frame_path(0.4, precision=2).count(".") <= d.count(".")


def test_threads_share_a_pipeline_and_a_morph(shapes):
    p = sm.Pipeline()
    names = [("cat", "dog"), ("letter-B", "letter-P"), ("ring", "ring-square"), ("hand-open", "hand-spread")]
    inputs = [(sm.read_svg(svg(shapes, a)), sm.read_svg(svg(shapes, b))) for a, b in names]
    ts = np.linspace(0, 1, 17)

    def work(pair):
        m = p.morph(*pair)
        return m, m.frames(ts)

    alone = [work(pair)[1] for pair in inputs]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(work, inputs * 2))
    for (m, frames), want in zip(together, alone * 2):
        assert all(np.array_equal(x, y) for x, y in zip(frames, want))
    # One morph, frames from several threads at once.
    m = together[0][0]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda t: m.frame(t), ts))
    for i, f in enumerate(got):
        assert all(np.array_equal(f[k], alone[0][k][i]) for k in range(len(f)))


def test_frames_release_the_gil():
    m = sm.morph(circle(2000), circle(1500, 2.0, (0.3, 0.1)) * [1.0, 0.5])
    ts = np.linspace(0, 1, 400)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        before = count[0]
        for _ in range(5):
            m.frames(ts)
        during = count[0] - before
    finally:
        stop.set()
        t.join()
    # With the GIL held by the Rust call the spinning thread could not run at all meanwhile.
    assert during > 1000, during


def test_frames_take_any_sequence_of_times():
    m = sm.morph(circle(50), circle(9, 3.0))
    want = m.frames([0.0, 0.25, 1.0])
    for ts in (np.array([0.0, 0.25, 1.0]), np.array([0.0, 0.25, 1.0], dtype=np.float32),
               (0.0, 0.25, 1.0), [np.float64(0.0), 0.25, 1]):
        got = m.frames(ts)
        assert all(np.array_equal(x, y) for x, y in zip(got, want))
    (empty,) = m.frames([])
    assert empty.shape == (0, m.vertex_counts[0], 2)
    with pytest.raises(ValueError, match="ts must be a sequence of numbers"):
        m.frames("0.5")


def test_open_polylines_morph():
    a = np.column_stack([np.linspace(0, 10, 40), np.sin(np.linspace(0, 3, 40))])
    b = np.array([[0.0, 0.0], [5.0, 4.0], [10.0, 0.0]])
    m = sm.morph(sm.Shape(a, closed=False), sm.Shape(b, closed=False))
    assert m.closed == [False]
    (start,) = m.frame(0.0)
    (end,) = m.frame(1.0)
    # The ends stay ends.
    assert np.array_equal(start[0], a[0]) and np.array_equal(start[-1], a[-1])
    assert np.allclose(end[0], b[0], atol=1e-9) and np.allclose(end[-1], b[-1], atol=1e-9)
    d = m.frame_path(0.5)
    assert not d.rstrip().endswith(("Z", "z"))
