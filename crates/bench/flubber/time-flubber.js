// Times flubber's frames on the polygon pairs of the JSON file given as argument: for each
// pair, flubber.interpolate (set-up, done once) then interpolator(t) for many t, as point
// arrays with no added points. Prints nanoseconds per frame for each pair, as JSON.
const fs = require("fs");
const flubber = require("flubber");
const pairs = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const out = [];
for (const [a, b] of pairs) {
  const interp = flubber.interpolate(a, b, { string: false, maxSegmentLength: false });
  let frames = 0;
  const start = process.hrtime.bigint();
  let sink = 0;
  for (;;) {
    for (let k = 0; k < 16; k++) {
      const f = interp((k + 0.5) / 16);
      sink += f.length;
    }
    frames += 16;
    if (Number(process.hrtime.bigint() - start) > 3e8) break;
  }
  const ns = Number(process.hrtime.bigint() - start) / frames;
  if (sink < 0) console.error(sink);
  out.push(ns);
}
console.log(JSON.stringify(out));
