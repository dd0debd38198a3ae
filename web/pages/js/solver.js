// The designer's solver worker (designer.js, "numerical designs in a worker"): a second instance of
// the module, so a robust design that takes longer than a frame never blocks the page. One request
// {key, spec, mode} at a time, answered {key, result | error, wallMs}.
'use strict';
importScripts('../inshape.js');
let M = null;
createInshape({locateFile: path => '../' + path}).then(m => {
  M = m;
  postMessage({ready: true});
});
onmessage = e => {
  const {key, spec, mode} = e.data;
  const t0 = performance.now();
  let out;
  try {
    out = {key, result: M.design(spec, mode)};
  } catch (err) {
    out = {key, error: err && typeof err === 'object' && 'message' in err ? String(err.message) : String(err)};
  }
  out.wallMs = performance.now() - t0;
  postMessage(out);
};
