// Replay the morph-target animation of a glTF file at chosen times, independently of the exporter:
// glTF Transform reads the file (GLB or glTF, sparse accessors included); the weights are interpolated as
// the glTF 2.0 specification says for the sampler's interpolation, and the vertices are the base positions
// plus the weighted targets.
// Usage: node replay.mjs FILE TIMES.json   (TIMES.json: [t, ...])
// Prints {"times": [...], "positions": [[[x, y, z], ...] per time]} on stdout.
import { readFile } from "node:fs/promises";
import { NodeIO, Logger } from "@gltf-transform/core";

const [file, timesFile] = process.argv.slice(2);
const times = JSON.parse(await readFile(timesFile, "utf8"));
const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
const document = await io.read(file);
const root = document.getRoot();
const [animation] = root.listAnimations();
const channel = animation.listChannels().find((c) => c.getTargetPath() === "weights");
const sampler = channel.getSampler();
const node = channel.getTargetNode();
const primitive = node.getMesh().listPrimitives()[0];
const input = sampler.getInput().getArray();
const output = sampler.getOutput().getArray();
const targets = primitive.listTargets().map((t) => t.getAttribute("POSITION").getArray());
const base = primitive.getAttribute("POSITION").getArray();
const count = targets.length;

function weightsAt(t) {
  const last = input.length - 1;
  if (t <= input[0]) return output.slice(0, count);
  if (t >= input[last]) return output.slice(last * count, (last + 1) * count);
  let i = 0;
  while (input[i + 1] < t) i++;
  const a = output.slice(i * count, (i + 1) * count);
  if (sampler.getInterpolation() === "STEP") return a;
  const b = output.slice((i + 1) * count, (i + 2) * count);
  const u = (t - input[i]) / (input[i + 1] - input[i]);
  return a.map((w, j) => w + u * (b[j] - w));
}

const positions = times.map((t) => {
  const w = weightsAt(t);
  const X = Array.from(base);
  w.forEach((wj, j) => {
    if (wj === 0) return;
    const d = targets[j];
    for (let k = 0; k < X.length; k++) X[k] += wj * d[k];
  });
  const rows = [];
  for (let k = 0; k < X.length; k += 3) rows.push([X[k], X[k + 1], X[k + 2]]);
  return rows;
});
console.log(JSON.stringify({ times: Array.from(input), positions }));
