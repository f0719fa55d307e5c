// The npm package shapemorph (crates/wasm/pkg, built by crates/wasm/build.sh): its API, the
// calls of flubber's README side by side with flubber 0.4.2, and the frames against the CLI's.
// Run by `npm test` here (node --test); SHAPEMORPH_CLI names the CLI (default:
// target/{release,debug}/shapemorph), without which the CLI comparison is skipped (failed
// under CI).
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import flubber from "flubber";
import { interpolate, morph, stages, Pipeline, Morph } from "../pkg/index.js";

const root = fileURLToPath(new URL("../../..", import.meta.url));

// Shapes of flubber's README: a triangle and a pentagon as point arrays, and path data.
const triangle = [
  [1, 0],
  [2, 2],
  [0, 2],
];
const pentagon = [
  [0, 0],
  [2, 0],
  [2, 1],
  [1, 2],
  [0, 1],
];
const square = "M10,10 L90,10 L90,90 L10,90 Z";
const star =
  "M50,5 L61,38 L95,38 L68,59 L79,91 L50,71 L21,91 L32,59 L5,38 L39,38 Z";
const blob = "M20,50 C20,20 80,20 80,50 C80,80 20,80 20,50 Z";
const ring = "M0,0 L100,0 L100,100 L0,100 Z M30,30 L30,70 L70,70 L70,30 Z";

// The signed area of a flat [x0, y0, x1, y1, ...] ring.
function area(flat) {
  let a = 0;
  const n = flat.length / 2;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    a += flat[2 * i] * flat[2 * j + 1] - flat[2 * j] * flat[2 * i + 1];
  }
  return a / 2;
}

// The end points of every segment of path data of M, L, C and Z commands, one flat array
// per subpath.
function pathRings(d) {
  const rings = [];
  const re = /([MLCZ])([^MLCZ]*)/gi;
  let m;
  while ((m = re.exec(d)) !== null) {
    const nums = m[2].trim() === "" ? [] : m[2].trim().split(/[\s,]+/).map(Number);
    if (m[1] === "M") rings.push([]);
    if (m[1] === "Z") continue;
    const ring = rings[rings.length - 1];
    ring.push(nums[nums.length - 2], nums[nums.length - 1]);
  }
  return rings;
}

function pairs(flat) {
  const out = [];
  for (let i = 0; i < flat.length; i += 2) out.push([flat[i], flat[i + 1]]);
  return out;
}

test("stages lists the 13 bundled stages, however the module was used", () => {
  const tags = stages().map((s) => s.tag);
  assert.deepEqual([...tags].sort(), [
    "covariance", "cyclic-offset", "every-sample", "index", "intrinsic", "ipan", "linear",
    "position", "procrustes", "sample-dp", "simple", "skip-dp", "turning-angle",
  ]);
  for (const s of stages()) {
    assert.equal(typeof s.kind, "string");
    assert.ok(s.summary.length > 0);
  }
  // Every stage a spec names is there: each bundled interpolator morphs.
  for (const interpolator of ["intrinsic", "linear", "simple"]) {
    const m = morph(square, star, { interpolator: { type: interpolator } });
    assert.equal(m.contourCount, 1);
    m.free();
  }
});

test("morph: frames, path data, pairs", () => {
  const m = morph(square, star);
  assert.ok(m instanceof Morph);
  assert.equal(m.contourCount, 1);
  const [n] = m.vertexCounts;
  for (const t of [0, 0.3, 1]) {
    const f = m.frame(t);
    assert.equal(f.length, 1);
    assert.ok(f[0] instanceof Float64Array);
    assert.equal(f[0].length, 2 * n);
  }
  // The ends are the inputs: every corner of each is a vertex, the areas are theirs.
  const first = pairs(m.frame(0)[0]);
  for (const c of [[10, 10], [90, 10], [90, 90], [10, 90]]) {
    assert.ok(first.some((p) => Math.hypot(p[0] - c[0], p[1] - c[1]) < 1e-9), `${c}`);
  }
  assert.ok(Math.abs(Math.abs(area(m.frame(0)[0])) - 6400) < 1e-6);
  const last = pairs(m.frame(1)[0]);
  for (const c of [[50, 5], [95, 38], [21, 91]]) {
    assert.ok(last.some((p) => Math.hypot(p[0] - c[0], p[1] - c[1]) < 1e-9), `${c}`);
  }
  // The path data of a frame is within its tolerance of the frame: its area too.
  const d = m.framePath(0.5, 0.01);
  assert.match(d, /^M/);
  const r = pathRings(d);
  assert.equal(r.length, 1);
  const exact = Math.abs(area(m.frame(0.5)[0]));
  assert.ok(Math.abs(Math.abs(area(r[0])) - exact) < 0.02 * exact);
  assert.deepEqual(m.pairs(), [{ source: 0, target: 0, cost: m.pairs()[0].cost }]);
  m.free();
});

test("morph of several contours: the hole closes up, pairs say so", () => {
  const m = morph(ring, square);
  assert.equal(m.contourCount, 2);
  const p = m.pairs();
  assert.equal(p[0].source, 0);
  assert.equal(p[0].target, 0);
  assert.equal(p[1].source, 1);
  assert.equal(p[1].target, null);
  const hole = pairs(m.frame(1)[1]);
  assert.ok(hole.every((q) => q[0] === hole[0][0] && q[1] === hole[0][1]));
  assert.equal(pathRings(m.framePath(0)).length, 2);
  m.free();
});

test("shapes as points, several contours, and a pipeline reused", () => {
  const p = new Pipeline({ pose: "free" });
  assert.equal(p.spec.pose, "free");
  const m = p.morph([triangle.map(([x, y]) => [10 * x, 10 * y])], pentagon.map(([x, y]) => [10 * x, 10 * y]));
  assert.equal(m.contourCount, 1);
  assert.ok(Math.abs(Math.abs(area(m.frame(0)[0])) - 200) < 1e-9);
  assert.ok(Math.abs(Math.abs(area(m.frame(1)[0])) - 300) < 1e-9);
  m.free();
  const f = Pipeline.flubber();
  assert.equal(f.spec.matcher.type, "cyclic-offset");
  f.free();
  p.free();
});

test("errors are Errors with the library's messages, never traps", () => {
  const m = morph(square, star);
  for (const t of [-0.5, 2, NaN, Infinity]) {
    assert.throws(() => m.frame(t), (e) => e instanceof Error && /t must be a finite number in \[0, 1\]/.test(e.message));
  }
  assert.throws(() => m.framePath(0.5, -1), /tolerance must be a finite distance above 0/);
  m.free();
  assert.throws(() => m.frame(0.5), Error); // freed
  assert.throws(() => new Pipeline({ matcher: { type: "nope" } }), /`matcher.type`: unknown matcher type `nope`/);
  assert.throws(() => new Pipeline({ pose: "sideways" }), /pose/);
  assert.throws(() => new Pipeline("not json"), Error);
  assert.throws(() => new Pipeline(42), TypeError);
  assert.throws(() => morph("", star), /the path data is empty/);
  assert.throws(() => morph("M5 5", star), /draws nothing/);
  assert.throws(() => morph("M0 0 L1e300 0 L0 1 Z", star), /larger than/);
  assert.throws(() => morph("M0 0 A1e300 1e300 0 0 1 5 5 Z", star), /larger than/);
  assert.throws(() => morph([[0, 0], [1, "a"], [0, 1]], star), /contour 0, point 1/);
  assert.throws(() => morph([[0, 0], [NaN, 1], [0, 1]], star), Error);
  assert.throws(() => morph([[0, 0], [1, 1]], star), Error);
  assert.throws(() => morph(42, star), TypeError);
  assert.throws(() => interpolate(square, star, { maxSegmentLength: -1 }), /maxSegmentLength/);
  assert.throws(() => interpolate(square, star, { tolerance: 0 }), /tolerance/);
  // The module still works after every error.
  const again = morph(square, star);
  assert.equal(again.frame(0.5).length, 1);
  again.free();
});

test("flubber's README calls: interpolate path data, t => path data", () => {
  const ours = interpolate(square, star);
  const theirs = flubber.interpolate(square, star);
  for (const f of [ours, theirs]) {
    assert.equal(typeof f, "function");
    // Path data given as strings comes back as given at the ends.
    assert.equal(f(0), square);
    assert.equal(f(1), star);
    assert.equal(typeof f(0.5), "string");
    assert.match(f(0.5), /^M/);
  }
  // In between, a closed shape of an area between the two.
  const mid = Math.abs(area(pathRings(ours(0.5))[0]));
  assert.ok(mid > 1000 && mid < 8000, `${mid}`);
  // By default the frame's polygons (flubber's output): a vertex of the frame is a line's
  // end, to the path data's rounding; with a tolerance, Béziers within it.
  const m = morph(square, star);
  const poly = pathRings(ours(0.5))[0];
  const exact = m.frame(0.5)[0];
  assert.equal(poly.length, exact.length);
  assert.ok(poly.every((x, i) => Math.abs(x - exact[i]) < 1e-3), "polygon vertices");
  assert.equal(m.framePolygons(0.5), ours(0.5));
  assert.doesNotMatch(ours(0.5), /C/);
  assert.equal(interpolate(square, star, { tolerance: 0.5 })(0.5), m.framePath(0.5, 0.5));
  m.free();
  // Eases that overshoot: t is clamped, never an error.
  assert.equal(typeof ours(1.2), "string");
  assert.equal(typeof ours(-0.1), "string");
});

test("flubber's README calls: point arrays, { string: false }, maxSegmentLength", () => {
  const ours = interpolate(triangle, pentagon);
  const theirs = flubber.interpolate(triangle, pentagon);
  assert.equal(typeof ours(0.5), typeof theirs(0.5));
  const pts = interpolate(triangle, pentagon, { string: false, maxSegmentLength: 0.25 });
  const flub = flubber.interpolate(triangle, pentagon, { string: false, maxSegmentLength: 0.25 });
  for (const f of [pts, flub]) {
    const r = f(0.5);
    assert.ok(Array.isArray(r) && r.every((p) => p.length >= 2));
    for (let i = 0; i < r.length; i++) {
      const a = r[i];
      const b = r[(i + 1) % r.length];
      assert.ok(Math.hypot(b[0] - a[0], b[1] - a[1]) <= 0.25 + 1e-9);
    }
  }
  // The ends are the shapes: their areas.
  const flat = (r) => r.flat();
  assert.ok(Math.abs(Math.abs(area(flat(pts(0)))) - 2) < 1e-9);
  assert.ok(Math.abs(Math.abs(area(flat(pts(1)))) - 3) < 1e-9);
  // The same with the morph's own vertices.
  const raw = interpolate(triangle, pentagon, { string: false, maxSegmentLength: false });
  assert.equal(raw(0.5).length, morph(triangle, pentagon).vertexCounts[0]);
  // pose and tolerance are options too.
  const free = interpolate(square, star, { pose: "free", tolerance: 0.5 });
  assert.match(free(0.5), /^M/);
});

function cli() {
  const given = process.env.SHAPEMORPH_CLI;
  if (given) return given;
  for (const profile of ["release", "debug"]) {
    const p = join(root, "target", profile, "shapemorph");
    if (existsSync(p)) return p;
  }
  return null;
}

test("frames equal the CLI's within 1e-9 of the size", (t) => {
  const exe = cli();
  if (exe === null) {
    if (process.env.CI) assert.fail("the shapemorph CLI is not built (set SHAPEMORPH_CLI)");
    t.skip("the shapemorph CLI is not built (cargo build -p shapemorph-cli)");
    return;
  }
  const dir = mkdtempSync(join(tmpdir(), "shapemorph-wasm-"));
  const file = (name, d) => {
    const p = join(dir, `${name}.svg`);
    writeFileSync(p, `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><path d="${d}"/></svg>`);
    return p;
  };
  const cases = [
    ["square", square, "star", star],
    ["blob", blob, "star", star],
    ["ring", ring, "square", square],
  ];
  for (const [an, a, bn, b] of cases) {
    const out = join(dir, `${an}-${bn}.json`);
    execFileSync(exe, ["morph", file(an, a), file(bn, b), "-o", out, "--format", "json", "--frames", "5"]);
    const theirs = JSON.parse(readFileSync(out, "utf8")).frames;
    const m = morph(a, b);
    for (const f of theirs) {
      const ours = m.frame(f.t);
      assert.equal(ours.length, f.contours.length, `${an}-${bn}`);
      f.contours.forEach((c, k) => {
        assert.equal(ours[k].length, 2 * c.length, `${an}-${bn} t=${f.t} contour ${k}`);
        c.forEach(([x, y], i) => {
          const e = Math.max(Math.abs(ours[k][2 * i] - x), Math.abs(ours[k][2 * i + 1] - y));
          assert.ok(e <= 1e-9 * 100, `${an}-${bn} t=${f.t} contour ${k} vertex ${i}: off by ${e}`);
        });
      });
    }
    m.free();
  }
});
