// Per-call cost of the WebAssembly module's scalar analysis calls under node (docs/performance.md):
// the module functions, which convert a JS shaper object {amplitudes, times} on every call, against
// a Shaper handle converted once (when the module has one).
//   NODE_PATH=/usr/share/nodejs node --no-experimental-fetch bench/web_call_cost.cjs build/web
'use strict';
const path = require('node:path');
const webDir = path.resolve(process.argv[2] || 'build/web');
const createInshape = require(path.join(webDir, 'inshape.js'));

// Median of `rounds` timings of `calls` calls, in microseconds per call.
function perCall(fn, calls = 20000, rounds = 7) {
  for (let i = 0; i < calls / 10; i++) fn(i);  // warm up (JIT, wasm tiering)
  const t = [];
  for (let r = 0; r < rounds; r++) {
    const t0 = process.hrtime.bigint();
    for (let i = 0; i < calls; i++) fn(i);
    t.push(Number(process.hrtime.bigint() - t0) / 1e3 / calls);
  }
  t.sort((a, b) => a - b);
  return t[Math.floor(rounds / 2)];
}

createInshape().then((M) => {
  const rows = [];
  let sink = 0;
  for (const spec of ['zv', 'ei', 'si-zo:insensitivity=0.3']) {
    const obj = M.design(spec, { frequency_hz: 0.7, damping: 0.02 });
    const shaper = { amplitudes: obj.amplitudes, times: obj.times };
    const n = shaper.amplitudes.length;
    const f = (i) => 0.5 + (i % 100) * 0.004;
    rows.push([spec, n, 'residual_vibration(obj, [f], z)', perCall((i) => { sink += M.residual_vibration(shaper, [f(i)], 0.02)[0]; })]);
    rows.push([spec, n, 'overtravel(obj, v)', perCall(() => { sink += M.overtravel(shaper, 0.3); })]);
    if (M.Shaper) {
      const h = new M.Shaper(shaper);
      rows.push([spec, n, 'residual_vibration(handle, [f], z)', perCall((i) => { sink += M.residual_vibration(h, [f(i)], 0.02)[0]; })]);
      rows.push([spec, n, 'handle.residual_vibration([f], z)', perCall((i) => { sink += h.residual_vibration([f(i)], 0.02)[0]; })]);
      rows.push([spec, n, 'handle.residual_vibration_at(f, z)', perCall((i) => { sink += h.residual_vibration_at(f(i), 0.02); })]);
      rows.push([spec, n, 'handle.overtravel(v)', perCall(() => { sink += h.overtravel(0.3); })]);
      const fs = Array.from({ length: 400 }, (_, i) => 0.1 + i * 0.01);
      rows.push([spec, n, 'residual_vibration(obj, 400 f, z)', perCall(() => { sink += M.residual_vibration(shaper, fs, 0.02)[0]; }, 2000)]);
      rows.push([spec, n, 'handle.residual_vibration(400 f, z)', perCall(() => { sink += h.residual_vibration(fs, 0.02)[0]; }, 2000)]);
      h.delete();
    }
  }
  for (const [spec, n, call, us] of rows) console.log(`${spec.padEnd(24)} ${String(n).padStart(2)}  ${call.padEnd(38)} ${us.toFixed(3)} us`);
  if (!Number.isFinite(sink)) console.log('(sink)', sink);
});
