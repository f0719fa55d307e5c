// The whole process with flubber, as `shapemorph morph A B --format json --frames N -o OUT`
// does it: reads two JSON point lists, makes N frames at evenly spaced t (flubber's
// interpolate, point arrays, its default resampling), and writes them as
// {"frames": [{"t": t, "contours": [[[x, y], ...]]}, ...]}.
// usage: node whole-flubber.js A.json B.json N OUT.json
const fs = require("fs");
const flubber = require("flubber");
const [a, b, n, out] = process.argv.slice(2);
const src = JSON.parse(fs.readFileSync(a, "utf8"));
const tgt = JSON.parse(fs.readFileSync(b, "utf8"));
const count = Number(n);
const interp = flubber.interpolate(src, tgt, { string: false });
const frames = [];
for (let k = 0; k < count; k++) {
  const t = k / (count - 1);
  frames.push(JSON.stringify({ t, contours: [interp(t)] }));
}
fs.writeFileSync(out, '{"frames": [\n' + frames.join(",\n") + "\n]}\n");
