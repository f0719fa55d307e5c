/** A shape: SVG path data, an array of [x, y] points (one contour), or an array of them. */
export type ShapeInput = string | [number, number][] | [number, number][][];

/** A pipeline spec: the TOML spec's structure as an object, or its JSON text. */
export type Spec = Record<string, unknown> | string;

/** A stage type a spec can name. */
export interface StageInfo {
  kind: string;
  section: string;
  tag: string;
  summary: string;
}

/** Which source contour became which target contour; null for no partner. */
export interface ContourPair {
  source: number | null;
  target: number | null;
  cost: number | null;
}

/** A prepared morph: frames are cheap. */
export class Morph {
  private constructor();
  /** The vertex count of each frame contour (the same in every frame). */
  readonly vertexCounts: number[];
  /** Whether each frame contour is closed. */
  readonly closed: boolean[];
  /** The number of contours of every frame. */
  readonly contourCount: number;
  /** The frame at t in [0, 1]: one Float64Array [x0, y0, x1, y1, ...] per contour. */
  frame(t: number): Float64Array[];
  /** The frame at t as SVG path data within `tolerance` (default 1e-3 of its size). */
  framePath(t: number, tolerance?: number): string;
  /** The frame at t as SVG path data of its polygons (flubber's output; cheap). */
  framePolygons(t: number): string;
  /** Which contour became which. */
  pairs(): ContourPair[];
  /** What the library could not do as asked. */
  notes(): string[];
  /** Releases the morph's memory. */
  free(): void;
}

/** A morphing pipeline. */
export class Pipeline {
  /** The paper's pipeline, or the one of `spec` (a partial spec fills in the defaults). */
  constructor(spec?: Spec);
  /** flubber's method as a pipeline. */
  static flubber(): Pipeline;
  /** The full spec of the pipeline. */
  readonly spec: Record<string, unknown>;
  /** The morph of `from` into `to`. */
  morph(from: ShapeInput, to: ShapeInput): Morph;
  /** Releases the pipeline's memory. */
  free(): void;
}

/** The morph of `from` into `to` by the pipeline of `spec` (default: the paper's). */
export function morph(from: ShapeInput, to: ShapeInput, spec?: Spec): Morph;

/** Every stage type a spec can name. */
export function stages(): StageInfo[];

/** flubber's interpolate options, and shapemorph's. */
export interface InterpolateOptions {
  /** SVG path data (default) or [x, y] points. */
  string?: boolean;
  /** Points output: no edge longer than this (default 10); false for the morph's vertices. */
  maxSegmentLength?: number | false;
  /** "keep" (default: the shapes share a frame) or "free" (any rotation, scale, position). */
  pose?: "keep" | "free";
  /** Path data of cubic Béziers within this distance of the exact frame (default: polygons). */
  tolerance?: number;
  /** A whole pipeline spec. */
  spec?: Spec;
}

/** flubber's interpolate: t in [0, 1] to the shape between (path data by default). */
export function interpolate(
  fromShape: ShapeInput,
  toShape: ShapeInput,
  options?: InterpolateOptions & { string?: true },
): (t: number) => string;
export function interpolate(
  fromShape: ShapeInput,
  toShape: ShapeInput,
  options: InterpolateOptions & { string: false },
): (t: number) => [number, number][] | [number, number][][];
