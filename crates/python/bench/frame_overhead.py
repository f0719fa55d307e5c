"""The calling overhead of the Python bindings: `Morph.frame(t)` of a 2000-vertex morph (two
1000-vertex polygons) against the Rust library's `ShapeMorph::frame_into` for the same
morph, side by side.

    python crates/python/bench/frame_overhead.py [--iters N] [--rust-bin PATH]

Builds the two polygons (closed-form, no data needed), writes them as JSON point
lists, morphs them here with the default pipeline and runs the Rust side
(`examples/frame_time.rs`, built with `cargo build --release -p shapemorph-python --example
frame_time` unless --rust-bin names it) on the same files; both time 15 rounds of N frames
at t cycling through 0.1, ..., 0.9 and report the best and the median round. The two sides
check that they built the same morph (vertex count, and the sum of the coordinates of the
frame at 0.5, bit for bit). Also times `frames` of 1000 t values in one call.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import shapemorph as sm

ROOT = pathlib.Path(__file__).resolve().parents[3]
VERTICES = 1000


def polygons(n=VERTICES):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r1 = 1 + 0.25 * np.sin(5 * a) + 0.05 * np.cos(17 * a)
    r2 = 1 + 0.3 * np.cos(3 * a + 0.4) + 0.04 * np.sin(23 * a)
    src = np.column_stack([r1 * np.cos(a), r1 * np.sin(a)]) * 100
    tgt = np.column_stack([1.3 * r2 * np.cos(a) + 20, 0.8 * r2 * np.sin(a) - 10]) * 100
    return src, tgt


def rounds(step, iters, count=15):
    """ns per call of `step(i)` in each of `count` rounds of `iters` calls, sorted."""
    out = []
    for _ in range(count):
        start = time.perf_counter_ns()
        for i in range(iters):
            step(i)
        out.append((time.perf_counter_ns() - start) / iters)
    return sorted(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--iters", type=int, default=2000, help="frames a round (default 2000)")
    ap.add_argument("--rust-bin", type=pathlib.Path, help="the frame_time example binary")
    args = ap.parse_args()

    src, tgt = polygons()
    tmp = pathlib.Path(tempfile.mkdtemp())
    a, b = tmp / "source.json", tmp / "target.json"
    # json writes the shortest repr of each float: the Rust side reads the same doubles.
    a.write_text(json.dumps(src.tolist()))
    b.write_text(json.dumps(tgt.tolist()))

    morph = sm.morph(sm.read_svg(a), sm.read_svg(b))
    ts = [k / 10 for k in range(1, 10)]
    py = rounds(lambda i: morph.frame(ts[i % 9]), args.iters)
    total = 0.0
    for contour in morph.frame(0.5):
        for x, y in contour.tolist():
            total += x + y

    many = np.linspace(0, 1, 1000)
    frames_one_call = rounds(lambda i: morph.frames(many), 1, count=7)
    frames_loop = rounds(lambda i: [morph.frame(t) for t in many], 1, count=7)

    exe = args.rust_bin
    if exe is None:
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "shapemorph-python",
                        "--example", "frame_time"], cwd=ROOT, check=True)
        exe = ROOT / "target" / "release" / "examples" / "frame_time"
    done = subprocess.run([str(exe), str(a), str(b), str(args.iters)], capture_output=True,
                          text=True, check=True)
    rust = json.loads(done.stdout)
    same = rust["vertices"] == sum(morph.vertex_counts) and rust["sum"] == total
    if not same:
        print(f"the two sides built different morphs: {rust} against "
              f"{sum(morph.vertex_counts)} vertices, sum {total}", file=sys.stderr)
        return 1

    n = sum(morph.vertex_counts)
    print(f"morph of two {VERTICES}-vertex polygons: {n} vertices, {args.iters} frames a round, 15 rounds")
    print("| side | best | median |")
    print("|---|---|---|")
    print(f"| Rust ShapeMorph::frame_into | {rust['best_ns'] / 1e3:.2f} µs | {rust['median_ns'] / 1e3:.2f} µs |")
    print(f"| Python Morph.frame(t) | {py[0] / 1e3:.2f} µs | {py[len(py) // 2] / 1e3:.2f} µs |")
    print(f"| ratio | {py[0] / rust['best_ns']:.2f}x | {py[len(py) // 2] / rust['median_ns']:.2f}x |")
    print(f"frames(1000 t) in one call: best {frames_one_call[0] / 1e6:.2f} ms, median "
          f"{frames_one_call[3] / 1e6:.2f} ms; 1000 frame(t) calls: best "
          f"{frames_loop[0] / 1e6:.2f} ms, median {frames_loop[3] / 1e6:.2f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
