// Timings of the WebAssembly module under node (docs/performance.md, "WebAssembly module"):
//   NODE_PATH=/usr/share/nodejs node --no-experimental-fetch bench/web_bench.cjs build/web
'use strict';
const path = require('node:path');
const fs = require('node:fs');
const zlib = require('node:zlib');
const dir = path.resolve(process.argv[2] || 'build/web');
const createInshape = require(path.join(dir, 'inshape.js'));

function time(label, f, reps) {
  for (let i = 0; i < Math.min(reps, 20); i++) f();  // warm up
  const t0 = process.hrtime.bigint();
  for (let i = 0; i < reps; i++) f();
  const ns = Number(process.hrtime.bigint() - t0) / reps;
  const text = ns > 1e6 ? `${(ns / 1e6).toFixed(2)} ms` : ns > 1e3 ? `${(ns / 1e3).toFixed(2)} us` : `${ns.toFixed(0)} ns`;
  console.log(`${label.padEnd(58)} ${text}`);
}

createInshape().then((M) => {
  const wasm = fs.readFileSync(path.join(dir, 'inshape.wasm'));
  const js = fs.readFileSync(path.join(dir, 'inshape.js'));
  console.log(`inshape.wasm ${(wasm.length / 1024).toFixed(0)} KiB (gzip -9 ${(zlib.gzipSync(wasm, { level: 9 }).length / 1024).toFixed(0)} KiB), ` +
              `inshape.js ${(js.length / 1024).toFixed(0)} KiB (gzip -9 ${(zlib.gzipSync(js, { level: 9 }).length / 1024).toFixed(0)} KiB)`);
  const mode = { cable_length_m: 5 };
  let f = 0.2;
  // Vary the mode a little so no call can be served from a cache.
  const next = () => ({ frequency_hz: (f = f > 0.5 ? 0.2 : f + 0.001) });
  time('design("zv", mode) (closed form + report)', () => M.design('zv', next()), 200);
  time('design("zv-zo", mode) (ZV-ZO, solved)', () => M.design('zv-zo', next()), 50);
  time('design("zv-zo:fit", mode) (Table I fit)', () => M.design('zv-zo:fit', next()), 200);
  time('design("si-zo:insensitivity=0.3", mode) (map-started designer)', () => M.design('si-zo:insensitivity=0.3', next()), 10);
  const zv = M.design('zv', mode);
  time('overtravel(zv, 0.35) (one scalar call)', () => M.overtravel(zv, 0.35), 100000);
  time('residual_vibration(zv, [f], 0) (one frequency)', () => M.residual_vibration(zv, [0.22], 0), 100000);
  const freqs = Array.from({ length: 500 }, (_, i) => 0.05 + i * 0.002);
  time('residual_vibration(zv, 500 frequencies, 0)', () => M.residual_vibration(zv, freqs, 0), 2000);
  const filt = new M.OperatorFilter({ accel_spec: 'zv', decel_spec: 'zv-zo', mode, sample_time_s: 0.001 });
  let k = 0;
  time('OperatorFilter.update (Ts 1 ms, ZV/ZV-ZO)', () => filt.update((k++ % 4000) < 2000 ? 0.3 : 0), 100000);
  const crane = new M.Crane({ cable_length_m: 5 });
  time('Crane.step(v, 1/60 s) (17 RK4 steps)', () => crane.step(0.2, 1 / 60), 20000);
  filt.delete(); crane.delete();
});
