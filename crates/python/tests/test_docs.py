"""The README's Python example and the example script run as written."""

import pathlib
import re
import subprocess
import sys
import types

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[3]


def readme_example():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("\n## Python\n"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_example_runs(monkeypatch):
    """Run with a stand-in for matplotlib.pyplot that records what is drawn."""
    calls = []

    class Axes:
        def set_aspect(self, aspect):
            calls.append(("set_aspect", aspect))

    plt = types.ModuleType("matplotlib.pyplot")
    plt.fill = lambda x, y, **kw: calls.append(("fill", np.asarray(x), np.asarray(y), kw))
    plt.gca = lambda: Axes()
    plt.legend = lambda: calls.append(("legend",))
    plt.show = lambda: calls.append(("show",))
    mpl = types.ModuleType("matplotlib")
    mpl.pyplot = plt
    monkeypatch.setitem(sys.modules, "matplotlib", mpl)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", plt)
    code = readme_example()
    assert len(code.strip().splitlines()) <= 13
    exec(compile(code, "README.md", "exec"), {})
    fills = [c for c in calls if c[0] == "fill"]
    assert [f[3]["label"] for f in fills] == ["t = 0.0", "t = 0.5", "t = 1.0"]
    for _, x, y, _ in fills:
        assert x.shape == y.shape and x.ndim == 1 and len(x) >= 120
        assert np.isfinite(x).all() and np.isfinite(y).all()
    # The last frame is the square (shifted by 6 for the plot).
    assert np.allclose([fills[2][1].min(), fills[2][1].max()], [5, 7], atol=1e-9)
    assert calls[-3:] == [("set_aspect", "equal"), ("legend",), ("show",)]


def test_example_script_writes_an_animated_svg(tmp_path):
    script = ROOT / "crates" / "python" / "examples" / "animated_svg.py"
    for extra in ([], ["--ring"]):
        out = tmp_path / f"m{len(extra)}.svg"
        done = subprocess.run([sys.executable, str(script), "-o", str(out), "--frames", "8", *extra],
                              capture_output=True, text=True, check=True)
        assert done.stdout.startswith(f"{out}: ")
        svg = out.read_text()
        assert svg.startswith("<?xml") and "<animate" in svg and svg.rstrip().endswith("</svg>")
