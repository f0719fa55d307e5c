"""Writes an animated SVG of a morph: two SVG files (default: the bundled cat and dog), or,
with --ring, a ring (a shapely polygon with a hole) into a square.

    python crates/python/examples/animated_svg.py [SRC.svg TGT.svg] [-o OUT.svg] [--ring]
"""

import argparse
import pathlib

import shapemorph

SHAPES = pathlib.Path(__file__).resolve().parents[3] / "examples" / "shapes"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("src", nargs="?", type=pathlib.Path, default=SHAPES / "cat.svg")
    ap.add_argument("tgt", nargs="?", type=pathlib.Path, default=SHAPES / "dog.svg")
    ap.add_argument("-o", "--out", type=pathlib.Path, default=pathlib.Path("morph.svg"))
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--ring", action="store_true", help="a shapely ring into a square")
    args = ap.parse_args()

    if args.ring:
        import shapely

        ring = shapely.Point(0, 0).buffer(10).difference(shapely.Point(0, 0).buffer(4))
        source, target = shapemorph.Shape(ring), shapemorph.Shape(shapely.box(-8, -8, 8, 8))
    else:
        source, target = shapemorph.read_svg(args.src), shapemorph.read_svg(args.tgt)
    morph = shapemorph.morph(source, target)
    # SMIL animation of the path's d, source to target and back, eased; curves within 1e-3
    # of the frames' diagonal, as `shapemorph morph` writes it.
    morph.write(args.out, format="svg", frames=args.frames, ease="ease-in-out", duration=1.5)
    pairs = ", ".join(f"{s}->{t}" for s, t, _ in morph.contour_pairs)
    print(f"{args.out}: {morph.contour_count} contours ({pairs}), {sum(morph.vertex_counts)} vertices")


if __name__ == "__main__":
    main()
