// Side by side with flubber in one Node process: `interpolate` of two 500-vertex shapes with
// its first frame, then each later frame (path data). `node bench.mjs [runs]` after
// build.sh and `npm ci`; prints the medians. Not a test: times vary with the machine's load.
import flubber from "flubber";
import { interpolate } from "../pkg/index.js";

const runs = Number(process.argv[2] ?? 20);
// Two closed 500-vertex outlines: a five-lobed flower and a wobbly ellipse.
function outline(n, f) {
  let d = "";
  for (let i = 0; i < n; i++) {
    const a = (2 * Math.PI * i) / n;
    const r = f(a);
    d += `${i === 0 ? "M" : "L"}${(100 + r * Math.cos(a)).toFixed(3)},${(100 + r * Math.sin(a)).toFixed(3)} `;
  }
  return d + "Z";
}
const a = outline(500, (t) => 60 + 25 * Math.cos(5 * t));
const b = outline(500, (t) => 70 + 8 * Math.sin(3 * t + 1));

function median(xs) {
  const s = [...xs].sort((x, y) => x - y);
  return s[Math.floor(s.length / 2)];
}
function measure(lib) {
  const first = [];
  const later = [];
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now();
    const f = lib(a, b);
    f(0.5);
    const t1 = performance.now();
    for (let i = 1; i <= 10; i++) f(i / 11);
    const t2 = performance.now();
    first.push(t1 - t0);
    later.push((t2 - t1) / 10);
  }
  return { first: median(first), later: median(later) };
}
const ours = measure(interpolate);
const theirs = measure(flubber.interpolate);
console.log(`interpolate + first frame: shapemorph ${ours.first.toFixed(2)} ms, flubber ${theirs.first.toFixed(2)} ms (${(ours.first / theirs.first).toFixed(2)}x)`);
console.log(`each later frame:          shapemorph ${ours.later.toFixed(3)} ms, flubber ${theirs.later.toFixed(3)} ms (${(ours.later / theirs.later).toFixed(2)}x)`);
