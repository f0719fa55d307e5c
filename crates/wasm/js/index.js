// shapemorph in WebAssembly: flubber's `interpolate`, morphs and their frames, pipelines from
// specs, and the stage list. An ES module: the .wasm is loaded once, when it is imported (a
// file read in Node, a fetch in the browser).
import init, {
  initSync,
  Shape as RawShape,
  Pipeline as RawPipeline,
  stagesJson,
} from "./shapemorph_wasm.js";

const wasmUrl = new URL("./shapemorph_wasm_bg.wasm", import.meta.url);
let exports_;
if (
  typeof process !== "undefined" &&
  process.versions != null &&
  process.versions.node != null &&
  wasmUrl.protocol === "file:"
) {
  const { readFileSync } = await import("node:fs");
  exports_ = initSync({ module: readFileSync(wasmUrl) });
} else {
  exports_ = await init({ module_or_path: wasmUrl });
}
// The stage registry is filled by the module's constructors (inventory, typetag): run them
// once if the module exports them and the glue did not.
if (typeof exports_.__wasm_call_ctors === "function" && JSON.parse(stagesJson()).length === 0) {
  exports_.__wasm_call_ctors();
}

// Runs `f`; a trap of the module (a bug of the library, never an input's fault) comes out as
// an Error like every other.
function guard(f) {
  try {
    return f();
  } catch (e) {
    if (typeof WebAssembly !== "undefined" && e instanceof WebAssembly.RuntimeError) {
      throw new Error(`shapemorph: internal error (${e.message})`);
    }
    throw e;
  }
}

function checkPoint(p, where) {
  if (!Array.isArray(p) && !ArrayBuffer.isView(p)) {
    throw new TypeError(`${where}: a point is an array [x, y]`);
  }
  if (p.length < 2 || typeof p[0] !== "number" || typeof p[1] !== "number") {
    throw new TypeError(`${where}: a point is an array [x, y] of two numbers`);
  }
}

// A raw shape of `s` (the caller frees it): SVG path data, an array of [x, y] points (one
// contour), or an array of such arrays (several contours).
function rawShape(s, what) {
  if (typeof s === "string") {
    return guard(() => RawShape.fromPath(s));
  }
  if (Array.isArray(s)) {
    const several = s.length > 0 && Array.isArray(s[0]) && Array.isArray(s[0][0]);
    const contours = several ? s : [s];
    let n = 0;
    for (const c of contours) {
      if (!Array.isArray(c)) {
        throw new TypeError(`${what}: a contour is an array of [x, y] points`);
      }
      n += c.length;
    }
    const coords = new Float64Array(2 * n);
    const counts = new Uint32Array(contours.length);
    let at = 0;
    contours.forEach((c, k) => {
      counts[k] = c.length;
      c.forEach((p, i) => {
        checkPoint(p, `${what}, contour ${k}, point ${i}`);
        coords[at++] = p[0];
        coords[at++] = p[1];
      });
    });
    return guard(() => RawShape.fromPoints(coords, counts, true));
  }
  throw new TypeError(
    `${what} must be SVG path data (a string), an array of [x, y] points, or an array of them`,
  );
}

// The spec text of `spec`: undefined/null the defaults, a string (JSON) as it is, an
// object as JSON.
function specText(spec) {
  if (spec === undefined || spec === null) return undefined;
  if (typeof spec === "string") return spec;
  if (typeof spec === "object") return JSON.stringify(spec);
  throw new TypeError(`a spec is an object or its JSON text, got ${typeof spec}`);
}

/** A prepared morph between two shapes: frames are cheap. Call `free()` when done. */
export class Morph {
  #raw;
  constructor(raw) {
    this.#raw = raw;
    /** The vertex count of each frame contour (the same in every frame). */
    this.vertexCounts = Array.from(raw.vertexCounts);
    /** Whether each frame contour is closed. */
    this.closed = Array.from(raw.closed, (c) => c === 1);
  }

  /** The number of contours of every frame. */
  get contourCount() {
    return this.vertexCounts.length;
  }

  /** The frame at `t` in [0, 1]: one Float64Array [x0, y0, x1, y1, ...] per contour. */
  frame(t) {
    const flat = guard(() => this.#raw.frameFlat(t));
    const out = [];
    let at = 0;
    for (const n of this.vertexCounts) {
      out.push(flat.subarray(at, at + 2 * n));
      at += 2 * n;
    }
    return out;
  }

  /**
   * The frame at `t` as SVG path data of cubic Béziers within `tolerance` (default 1e-3 of
   * the frame's size) of the exact frame, every contour a subpath.
   */
  framePath(t, tolerance) {
    return guard(() => this.#raw.framePath(t, tolerance ?? undefined));
  }

  /** The frame at `t` as SVG path data of its polygons (flubber's output; cheap). */
  framePolygons(t) {
    return guard(() => this.#raw.framePolygons(t));
  }

  /** Which contour became which: [{source, target, cost}], null for no partner. */
  pairs() {
    return JSON.parse(guard(() => this.#raw.pairsJson()));
  }

  /** What the library could not do as asked, one sentence each. */
  notes() {
    return guard(() => this.#raw.notes());
  }

  /** Releases the morph's memory; the morph cannot be used afterwards. */
  free() {
    this.#raw.free();
  }
}

/** A morphing pipeline from a spec (an object, or its JSON text); `free()` when done. */
export class Pipeline {
  #raw;
  constructor(spec, raw) {
    this.#raw = raw ?? guard(() => new RawPipeline(specText(spec)));
  }

  /** flubber's method as a pipeline (best cyclic offset, linear blending). */
  static flubber() {
    return new Pipeline(undefined, RawPipeline.flubber());
  }

  /** The full spec of the pipeline, as an object. */
  get spec() {
    return JSON.parse(guard(() => this.#raw.specJson()));
  }

  /** The morph of `from` into `to` (SVG path data or arrays of [x, y] points). */
  morph(from, to) {
    const a = rawShape(from, "the source shape");
    let b;
    try {
      b = rawShape(to, "the target shape");
      return new Morph(guard(() => this.#raw.morph(a, b)));
    } finally {
      a.free();
      if (b !== undefined) b.free();
    }
  }

  /** Releases the pipeline's memory. */
  free() {
    this.#raw.free();
  }
}

/**
 * The morph of `from` into `to` (SVG path data, or arrays of [x, y] points) by the pipeline
 * of `spec` (default: the paper's pipeline).
 */
export function morph(from, to, spec) {
  const p = new Pipeline(spec);
  try {
    return p.morph(from, to);
  } finally {
    p.free();
  }
}

/** Every stage type a spec can name: [{kind, section, tag, summary}]. */
export function stages() {
  return JSON.parse(guard(() => stagesJson()));
}

// The points of a closed ring with extra points on every edge longer than `max`.
function densify(flat, max) {
  const out = [];
  const n = flat.length / 2;
  for (let i = 0; i < n; i++) {
    const x0 = flat[2 * i];
    const y0 = flat[2 * i + 1];
    const j = (i + 1) % n;
    const x1 = flat[2 * j];
    const y1 = flat[2 * j + 1];
    out.push([x0, y0]);
    const pieces = max ? Math.ceil(Math.hypot(x1 - x0, y1 - y0) / max) : 1;
    for (let k = 1; k < pieces; k++) {
      const u = k / pieces;
      out.push([x0 + u * (x1 - x0), y0 + u * (y1 - y0)]);
    }
  }
  return out;
}

/**
 * flubber's `interpolate`: a function of `t` in [0, 1] giving the shape between `fromShape`
 * and `toShape` (SVG path data or arrays of [x, y] points), with shapemorph's
 * correspondence. Options: `string` (default true: SVG path data; false: [x, y] points, one
 * ring or, for shapes of several contours, an array of rings), `maxSegmentLength` (points
 * output: no edge longer; false for the morph's own vertices), `pose` ("keep" or "free"),
 * `tolerance` (path data of cubic Béziers within it; by default the frame's polygons, as flubber
 * draws), `spec` (a whole pipeline spec). `t` outside
 * [0, 1] is clamped; at the ends, path data given as a string comes back as given (as
 * flubber does).
 */
export function interpolate(fromShape, toShape, options = {}) {
  const opts = options ?? {};
  const string = opts.string ?? true;
  const maxSegmentLength = opts.maxSegmentLength ?? 10;
  if (
    maxSegmentLength !== false &&
    !(typeof maxSegmentLength === "number" && Number.isFinite(maxSegmentLength) && maxSegmentLength > 0)
  ) {
    throw new TypeError(
      `maxSegmentLength must be a finite length above 0 or false, got ${maxSegmentLength}`,
    );
  }
  const tolerance = opts.tolerance;
  if (tolerance !== undefined && !(Number.isFinite(tolerance) && tolerance > 0)) {
    throw new TypeError(`tolerance must be a finite distance above 0, got ${tolerance}`);
  }
  let spec = opts.spec;
  if (opts.pose !== undefined) {
    if (typeof spec === "string") {
      throw new TypeError("give pose inside the spec when the spec is text");
    }
    spec = { ...(spec ?? {}), pose: opts.pose };
  }
  const m = morph(fromShape, toShape, spec);
  const clamp = (t) => (t < 0 ? 0 : t > 1 ? 1 : t);
  if (string) {
    return (t) => {
      if (typeof fromShape === "string" && t < 1e-4) return fromShape;
      if (typeof toShape === "string" && 1 - t < 1e-4) return toShape;
      return tolerance === undefined
        ? guard(() => m.framePolygons(clamp(t)))
        : m.framePath(clamp(t), tolerance);
    };
  }
  return (t) => {
    const rings = m.frame(clamp(t)).map((c) => densify(c, maxSegmentLength));
    return rings.length === 1 ? rings[0] : rings;
  };
}
