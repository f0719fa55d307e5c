"""Pipelines and specs, stages, analyses and matchings, against the CLI's exact JSON."""

import json

import numpy as np
import pytest

import shapemorph as sm

PAIRS = [("cat", "dog"), ("letter-B", "letter-P"), ("ring", "ring-square"),
         ("hand-open", "hand-spread"), ("digit-0", "digit-8"), ("face", "face-wink")]


def test_spec_round_trip():
    default = sm.Pipeline()
    spec = default.spec()
    assert set(spec) >= {"sampling", "detector", "descriptor", "matcher", "interpolator"}
    assert spec["detector"]["type"] == "ipan"
    assert sm.Pipeline(spec).spec() == spec
    assert sm.Pipeline(default.to_toml()).spec() == spec
    assert sm.Pipeline(default.to_json()).spec() == spec
    assert sm.Pipeline(None).spec() == spec
    custom = sm.Pipeline({"sampling": {"samples": 300}, "interpolator": {"type": "linear"}})
    assert custom.spec()["sampling"]["samples"] == 300
    assert custom.spec()["interpolator"]["type"] == "linear"
    assert custom.spec()["detector"] == spec["detector"]
    toml = sm.Pipeline('[sampling]\nsamples = 300\n[interpolator]\ntype = "linear"\n')
    assert toml.spec() == custom.spec()
    assert sm.Pipeline.flubber().spec()["matcher"]["type"] == "cyclic-offset"
    assert "ipan" in repr(default)


def test_spec_file(tmp_path, cli):
    p = tmp_path / "s.toml"
    p.write_text("[sampling]\nsamples = 333\n")
    assert sm.Pipeline(p).spec()["sampling"]["samples"] == 333
    full = cli("spec", "--spec", p, "--json").stdout
    assert sm.Pipeline(p).spec() == json.loads(full)
    assert sm.Pipeline(p).to_toml() == cli("spec", "--spec", p).stdout


def test_stages_are_the_clis(cli_json):
    listed = sm.stages()
    assert [(s["kind"], s["tag"], s["summary"]) for s in listed] == [
        (s["kind"], s["tag"], s["summary"]) for s in cli_json("stages", "--json")
    ]
    tags = {s["tag"] for s in listed}
    assert {"ipan", "covariance", "skip-dp", "intrinsic", "linear", "procrustes"} <= tags


def exact(values):
    """float64 values with -0 as 0 (the CLI's JSON writes -0 as 0), as bits."""
    return (np.asarray(values, dtype=np.float64) + 0.0).view(np.int64)


@pytest.mark.parametrize("name", ["cat", "ring", "letter-B", "face"])
def test_features_equal_the_clis(name, shapes, cli_json):
    path = shapes / f"{name}.svg"
    ours = sm.analyze(sm.read_svg(path)).features
    theirs = cli_json("features", path, "--json")["features"]
    assert len(ours) == len(theirs)
    assert np.array_equal(exact(ours.points), exact([[f["x"], f["y"]] for f in theirs]))
    assert np.array_equal(exact(ours.s), exact([f["s"] for f in theirs]))
    assert np.array_equal(exact(ours.strength), exact([f["strength"] for f in theirs]))
    assert ours.kind == [f["kind"] for f in theirs]
    assert ours.contour.tolist() == [f["contour"] for f in theirs]
    assert ours.index.tolist() == [f["feature"] for f in theirs]
    assert ours.points.dtype == np.float64 and ours.contour.dtype == np.int64


@pytest.mark.parametrize("a, b", PAIRS)
def test_matching_equals_the_clis(a, b, shapes, cli_json):
    pa, pb = shapes / f"{a}.svg", shapes / f"{b}.svg"
    m = sm.match(sm.read_svg(pa), sm.read_svg(pb))
    theirs = cli_json("match", pa, pb, "--json")
    assert m.cost == theirs["cost"]
    assert m.contour_pairs == [(c["source"], c["target"], c["cost"]) for c in theirs["contours"]]
    assert m.match_costs == [c["match_cost"] for c in theirs["contours"]]
    p = m.pairs
    tp = theirs["pairs"]
    assert len(p) == len(tp)
    for side in ("source", "target"):
        assert np.array_equal(exact(getattr(p, side)),
                              exact([[q[side]["x"], q[side]["y"]] for q in tp]))
        assert np.array_equal(exact(getattr(p, f"{side}_s")), exact([q[side]["s"] for q in tp]))
        assert getattr(p, f"{side}_contour").tolist() == [q[side]["contour"] for q in tp]
        assert getattr(p, f"{side}_index").tolist() == [q[side]["feature"] for q in tp]
    assert np.array_equal(exact(p.cost), exact([q["cost"] for q in tp]))
    assert len(m.source_features) == theirs["source_features"]
    assert len(m.target_features) == theirs["target_features"]
    # Contour pair by contour pair, the same pairs.
    for k, c in enumerate(theirs["contours"]):
        assert len(m.pairs_of(k)) == len(c["pairs"])


def test_analysis_reused_gives_the_same_morph(shapes):
    a, b = sm.read_svg(shapes / "cat.svg"), sm.read_svg(shapes / "dog.svg")
    p = sm.Pipeline()
    aa, ab = p.analyze(a), p.analyze(b)
    assert len(aa) == len(a) and sum(aa.samples) > 0
    direct = p.morph(a, b).frames(np.linspace(0, 1, 5))
    reused = p.morph(aa, ab).frames(np.linspace(0, 1, 5))
    assert all(np.array_equal(x, y) for x, y in zip(direct, reused))
    assert p.match(aa, b).cost == p.match(a, b).cost
    assert aa.shape.contours[0].tolist() == a.contours[0].tolist()
