"""Shapes in: numpy arrays, lists of them, shapely geometries, SVG files and path data."""

import json

import numpy as np
import pytest
import shapely

import shapemorph as sm


def star(n=5, r=10.0, inner=4.0, turn=0.0):
    a = np.arange(2 * n) * np.pi / n + turn
    rad = np.where(np.arange(2 * n) % 2 == 0, r, inner)
    return np.column_stack([rad * np.cos(a), rad * np.sin(a)])


def test_array_round_trip_is_exact():
    pts = star() + np.array([0.1, 1e-7])
    s = sm.Shape(pts)
    assert len(s) == 1
    (back,) = s.contours
    assert back.dtype == np.float64 and back.shape == pts.shape
    assert np.array_equal(back, pts)
    assert s.closed == [True] and s.holes == [False] and s.parents == [None]
    # Clockwise: the same points in the same order (the library processes it reversed).
    cw = pts[::-1]
    assert np.array_equal(sm.Shape(cw).contours[0], cw)


def test_int_arrays_lists_and_views():
    square = [[0, 0], [4, 0], [4, 4], [0, 4]]
    for given in (square, np.array(square, dtype=np.int32), np.array(square, dtype=np.float32),
                  np.asfortranarray(np.array(square, dtype=float))):
        (c,) = sm.Shape(given).contours
        assert np.array_equal(c, np.array(square, dtype=float))
    assert sm.Shape(square).area == 16.0
    # A strided view reads the points it shows.
    big = np.arange(40, dtype=float).reshape(10, 4)
    view = big[::3, 1:3]
    assert np.array_equal(sm.Shape(view, closed=False).contours[0], view)


def test_several_contours_ragged_and_stacked():
    outer = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float)
    hole = outer[::-1] * 0.4 + 3  # reversed: a hole under the non-zero rule
    tri = np.array([[20, 0], [25, 0], [22, 4]], dtype=float)
    s = sm.Shape([outer, hole, tri])
    assert len(s) == 3
    assert s.holes == [False, True, False]
    assert s.parents == [None, 0, None]
    assert s.area == pytest.approx(100 - 16 + 10)
    stacked = sm.Shape(np.stack([outer, hole]))
    assert stacked.holes == [False, True]
    # The same direction under non-zero: an island, not a hole; under even-odd a hole.
    same = outer * 0.4 + 3
    assert sm.Shape([outer, same]).holes == [False, False]
    assert sm.Shape([outer, same], fill_rule="evenodd").holes == [False, True]


def test_open_polyline_keeps_both_ends():
    line = np.array([[0, 0], [1, 1], [2, 0], [3, 1]], dtype=float)
    s = sm.Shape(line, closed=False)
    assert s.closed == [False]
    assert np.array_equal(s.contours[0], line)
    assert s.area == 0.0


def test_shapely_polygon_with_holes():
    poly = shapely.Polygon(
        [(0, 0), (20, 0), (20, 10), (0, 10)],
        [[(2, 2), (2, 8), (8, 8), (8, 2)], [(12, 2), (18, 2), (18, 8), (12, 8)]],
    )
    s = sm.Shape(poly)
    assert len(s) == 3
    assert s.holes == [False, True, True]
    assert s.parents == [None, 0, 0]
    assert s.fill_rule == "evenodd"
    assert s.area == pytest.approx(poly.area, rel=1e-15)
    # The ring's repeated closing point is dropped, the coordinates kept exactly.
    assert np.array_equal(s.contours[0], np.array(poly.exterior.coords)[:-1])
    assert s.bounds == poly.bounds


def test_shapely_multi_and_lines():
    a = shapely.Polygon([(0, 0), (4, 0), (4, 4)], [[(2.5, 1), (3.5, 1), (3.5, 2)]])
    b = shapely.Polygon([(10, 0), (14, 0), (12, 3)])
    mp = sm.Shape(shapely.MultiPolygon([a, b]))
    assert len(mp) == 3 and mp.holes == [False, True, False]
    assert mp.area == pytest.approx(a.area + b.area)
    ls = sm.Shape(shapely.LineString([(0, 0), (1, 2), (3, 1)]))
    assert ls.closed == [False] and len(ls.contours[0]) == 3
    mls = sm.Shape(shapely.MultiLineString([[(0, 0), (1, 0)], [(0, 1), (1, 2), (2, 1)]]))
    assert mls.closed == [False, False]
    ring = sm.Shape(shapely.LinearRing([(0, 0), (1, 0), (0, 1)]))
    assert ring.closed == [True] and len(ring.contours[0]) == 3


def test_geo_interface_of_any_object():
    class Thing:
        __geo_interface__ = {
            "type": "Feature",
            "geometry": {"type": "Polygon", "coordinates": [[(0, 0), (3, 0), (0, 3), (0, 0)]]},
        }

    assert sm.Shape(Thing()).area == pytest.approx(4.5, rel=1e-15)


def test_svg_path_data():
    d = "M0 0H10V10H0Z M3 3V7H7V3Z"
    s = sm.Shape.from_svg_path(d)
    assert len(s) == 2 and s.holes == [False, True] and s.area == 84.0
    # Both drawn the same way round: even-odd makes the inner one a hole.
    same = "M0 0H10V10H0Z M3 3H7V7H3Z"
    assert sm.Shape.from_svg_path(same).holes == [False, False]
    assert sm.Shape.from_svg_path(same, fill_rule="evenodd").holes == [False, True]
    curved = sm.Shape.from_svg_path("M0 0 C 5 -5 10 5 15 0 L 15 10 Q 7 15 0 10 Z")
    assert curved.closed == [True] and curved.bounds[2] == 15.0


def test_read_svg_and_point_list_files(shapes, tmp_path):
    ring = sm.read_svg(shapes / "ring.svg")
    assert len(ring) == 2 and ring.holes == [False, True]
    assert ring.file == shapes / "ring.svg"
    face = sm.read_svg(str(shapes / "face.svg"))
    assert len(face) > 1
    assert len(sm.read_svg(shapes / "face.svg", largest=True)) == 1
    # A JSON point list, as the CLI reads it; a path given to Shape reads the file too.
    p = tmp_path / "tri.json"
    p.write_text(json.dumps([[0, 0], [0.1, 0], [0, 0.3]]))
    (c,) = sm.read_svg(p).contours
    assert np.array_equal(c, [[0, 0], [0.1, 0], [0, 0.3]])
    assert sm.Shape(p).area == pytest.approx(0.015)
    assert sm.read_svg(p, open=True).closed == [False]


def test_shape_of_shape_and_repr():
    s = sm.Shape(star())
    assert sm.Shape(s).contours[0].tolist() == s.contours[0].tolist()
    assert repr(s) == "Shape(1 contour, 0 holes, fill_rule='nonzero')"


def test_geo_interface_round_trip():
    poly = shapely.Polygon(
        [(0, 0), (20, 0), (20, 10), (0, 10)],
        [[(2, 2), (2, 8), (8, 8), (8, 2)], [(12, 2), (18, 2), (18, 8), (12, 8)]],
    )
    back = shapely.geometry.shape(sm.Shape(poly))
    assert back.geom_type == "Polygon"
    assert back.equals_exact(poly, 0.0)
    # An island inside a hole is a polygon of its own.
    island = shapely.Polygon([(4, 4), (6, 4), (6, 6), (4, 6)])
    both = shapely.MultiPolygon([poly, island])
    s = sm.Shape(both)
    assert s.holes == [False, True, True, False] and s.parents == [None, 0, 0, 1]
    again = shapely.geometry.shape(s)
    assert again.geom_type == "MultiPolygon" and again.equals(both)
    assert again.area == pytest.approx(both.area)
    line = shapely.geometry.shape(sm.Shape([[0, 0], [1, 2], [3, 1]], closed=False))
    assert line.geom_type == "LineString" and list(line.coords) == [(0, 0), (1, 2), (3, 1)]
    # Curves are flattened: a circle's area within the flattening tolerance.
    circle = sm.Shape.from_svg_path("M -10 0 A 10 10 0 1 0 10 0 A 10 10 0 1 0 -10 0 Z")
    disc = shapely.geometry.shape(circle)
    assert disc.area == pytest.approx(np.pi * 100, rel=1e-3)
    # A shape of both kinds is a collection.
    given = shapely.GeometryCollection([poly, shapely.LineString([(30, 0), (31, 1)])])
    mixed = shapely.geometry.shape(sm.Shape(given))
    assert mixed.geom_type == "GeometryCollection"
    assert [g.geom_type for g in mixed.geoms] == ["Polygon", "LineString"]
    assert mixed.equals(given)
