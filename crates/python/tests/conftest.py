"""Shared fixtures: the example shapes and the shapemorph CLI the frames are compared with."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SHAPES = ROOT / "examples" / "shapes"


def _cli():
    given = os.environ.get("SHAPEMORPH_CLI")
    if given:
        return pathlib.Path(given)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "shapemorph"
        if p.exists():
            return p
    found = shutil.which("shapemorph")
    return pathlib.Path(found) if found else None


@pytest.fixture(scope="session")
def cli():
    """Runs the shapemorph CLI: cli("morph", a, b, ..., check=True) -> the completed process."""
    exe = _cli()
    if exe is None or not exe.exists():
        if os.environ.get("CI"):
            pytest.fail("the shapemorph CLI is not built (set SHAPEMORPH_CLI)")
        pytest.skip("the shapemorph CLI is not built (cargo build -p shapemorph-cli)")

    def run(*args, check=True):
        done = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"shapemorph {args} failed: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """The CLI's output of `--json` commands, parsed."""
    return lambda *args: json.loads(cli(*args).stdout)


@pytest.fixture(scope="session")
def shapes():
    return SHAPES
