// Page 2: drive the crane (issue 15). A 2-D bridge crane (trolley, cable, payload) integrated by the
// library's nonlinear pendulum (M.Crane) at a fixed step Ts, decoupled from the frame rate, driven
// through the library's real-time OperatorFilter; the same operator command drives an unshaped
// "ghost" crane. The operator command is ramped like a drive with a finite acceleration (the seed's
// stop-now scenario, Section III: a command that ramps to zero over the ramp time), then shaped.
'use strict';

(async () => {
  const {number, errorText, el, fixed, normalizeSpec} = Inshape;
  let M;
  try {
    M = await Inshape.load(Inshape.showProgress);
  } catch (e) {
    Inshape.fatal(e);
    return;
  }
  const $ = id => document.getElementById(id);
  const query = new URLSearchParams(location.search);
  const MANUAL = query.get('clock') === 'manual';
  const TS = 0.001;                 // filter sample and integration step [s] (the CLI's default Ts)
  const HOIST_RATE = 0.5;           // [m/s]
  const CABLE_MIN = 1, CABLE_MAX = 12;
  const RETUNE_EVERY = 0.25;        // [s] of simulated time while hoisting
  const SETTLE_HOLD = 2.0;          // the payload stays in the band this long with the trolley at rest [s]
  const PRESETS = {
    'unshaped': ['unshaped', ''], 'zv/zv': ['zv', 'zv'], 'zv/zv-zo': ['zv', 'zv-zo'],
    // SI-ZO needs its insensitivity: 0.4 is EI's own (V <= 5 % over +-20 %, seed Section IV-B).
    'ei/si-zo': ['ei', 'si-zo:insensitivity=0.4'],
  };
  // The settings the URL carries (crane.html?preset=zv/zv-zo&cable=5...): preset, or accel/decel
  // for "any spec"; the page rewrites them after every new run so a link reproduces it.
  const URL_FIELDS = [['cable', 'cable'], ['zeta', 'zeta'], ['vmax', 'vmax'], ['ramp', 'ramp'], ['target', 'target'],
                      ['tol', 'tol']];

  // ---- inputs ----
  const keys = {left: false, right: false, up: false, down: false};
  const touch = {left: new Set(), right: new Set(), up: new Set(), down: new Set()};  // pointer ids held
  const held = k => keys[k] || touch[k].size > 0;
  let stopLatch = false, estopLatch = false;
  let params = null;     // validated settings of the current run
  let sim = null;        // the running simulation
  let runCount = 0;
  const results = [];
  let lastError = '';

  let presetError = '';
  for (const [k, id] of [...URL_FIELDS, ['accel', 'accel-spec'], ['decel', 'decel-spec']]) {
    if (query.has(k)) $(id).value = query.get(k);
  }
  if (query.has('accel') || query.has('decel')) $('preset').value = 'custom';
  if (query.has('preset')) {
    const want = query.get('preset').trim().toLowerCase();
    if (PRESETS[want] || want === 'custom') $('preset').value = want;
    else presetError = `preset: unknown "${query.get('preset')}" (one of ${Object.keys(PRESETS).join(', ')}, custom)`;
  }
  function syncPreset() {
    const p = PRESETS[$('preset').value];
    if (p) { $('accel-spec').value = p[0]; $('decel-spec').value = p[1]; }
  }
  if ($('preset').value !== 'custom') syncPreset();

  function writeUrl() {
    const q = new URLSearchParams(location.search);
    q.set('preset', $('preset').value);
    for (const [k, id] of URL_FIELDS) q.set(k, $(id).value.trim());
    if ($('preset').value === 'custom') {
      q.set('accel', $('accel-spec').value.trim()); q.set('decel', $('decel-spec').value.trim());
    } else { q.delete('accel'); q.delete('decel'); }
    const url = location.pathname + '?' + q.toString() + location.hash;
    if (url !== location.pathname + location.search + location.hash) history.replaceState(null, '', url);
  }

  function readParams() {
    const checks = {
      cable: number($('cable').value, 'cable length', {min: CABLE_MIN, max: CABLE_MAX, unit: 'm'}),
      zeta: number($('zeta').value, 'damping', {min: 0, max: 1, maxOpen: true}),
      vmax: number($('vmax').value, 'max speed', {min: 0, minOpen: true, max: 5, unit: 'm/s'}),
      ramp: number($('ramp').value, 'drive ramp', {min: 0, max: 10, unit: 's'}),
      target: number($('target').value, 'target', {min: -1, max: 14, unit: 'm'}),
      tol: number($('tol').value, 'tolerance', {min: 0, minOpen: true, max: 2, unit: 'm'}),
    };
    const bad = Object.values(checks).find(c => c.error);
    if (bad) return {error: bad.error};
    const p = Object.fromEntries(Object.entries(checks).map(([k, c]) => [k, c.value]));
    p.accel = normalizeSpec($('accel-spec').value);
    p.decel = normalizeSpec($('decel-spec').value);
    if (p.accel === '') return {error: 'accel spec: enter a shaper spec, e.g. zv (unshaped: "unshaped")'};
    p.preset = $('preset').value;
    return p;
  }

  function mode(L, zeta) { return {cable_length_m: L, damping: zeta}; }
  function filterConfig(accel, decel, L, zeta, policy = 'balanced') {
    const cfg = {accel_spec: accel, mode: mode(L, zeta), sample_time_s: TS, policy};
    if (decel) cfg.decel_spec = decel;
    return cfg;
  }
  // Shaper durations at the longest cable the hoist allows: the filter's capacity for live retuning.
  // A shaper's times are fixed multiples of the period at a given damping, so its duration in
  // periods is designed once per spec and damping and scaled by the period at L (a robust design
  // takes 10-100 ms: hoisting retunes four times a second and must not design it again each time).
  const periods = new Map();
  function durationAt(spec, L, zeta) {
    if (!spec) return 0;
    const key = spec + '|' + zeta;
    if (!periods.has(key)) {
      const d = M.design(spec, mode(L, zeta));
      periods.set(key, d.duration / d.period_s);
    }
    return periods.get(key) / Inshape.hzFromCableLength(L);
  }
  // How long a change stays in flight in a filter tuned at L: its longest shaper.
  function filterDelay(accel, decel, L, zeta) {
    return Math.max(durationAt(accel, L, zeta), durationAt(decel, L, zeta));
  }
  function maxDuration(accel, decel, zeta) {
    return filterDelay(accel, decel, CABLE_MAX, zeta) * 1.05 + 10 * TS;
  }

  function freeSim() {
    if (!sim) return;
    for (const o of [sim.f, sim.g, sim.c, sim.cg]) { try { o && o.delete(); } catch (e) { /* already freed */ } }
    sim = null;
  }

  // A rejected setting ends the run: the old shapers never keep running under a menu that names
  // others. The scene and the status line say why; a valid setting (or "new run") starts again.
  function stopRun(message, box) {
    freeSim();
    params = null;
    lastError = message;
    stoppedBy = message;
    box.textContent = message;
    for (const k in keys) keys[k] = false;
    for (const k in touch) touch[k].clear();
    for (const b of document.querySelectorAll('#touch-pad button')) b.classList.remove('on');
    return false;
  }
  let stoppedBy = '';
  let exp = null;        // the experiment's controller in experiment mode (js/experiment.js)

  // A new run: both cranes at rest at x = 0 with the current settings. In experiment mode only the
  // experiment starts runs, with its trial's settings (`trial`: at rest at trial.start, no hoisting).
  function newRun(trial) {
    if (exp && !trial) return false;
    if (!exp) writeUrl();
    const p = trial || (presetError ? {error: presetError} : readParams());
    const msgBox = p.error && /spec|preset/.test(p.error) ? $('shaping-msg') : $('crane-msg');
    $('shaping-msg').textContent = ''; $('crane-msg').textContent = '';
    if (p.error) return stopRun(p.error, msgBox);
    let f = null, g = null, c = null, cg = null;
    try {
      const cfg = filterConfig(p.accel, p.decel, p.cable, p.zeta, p.policy);
      // An experiment's filter is the module's default one (no hoisting, no room for retunes): the
      // filter `inshape study --human` rebuilds from the file.
      if (!p.experiment) cfg.max_shaper_duration_s = maxDuration(p.accel, p.decel, p.zeta);
      f = new M.OperatorFilter(cfg);
      g = new M.OperatorFilter(filterConfig('unshaped', '', p.cable, p.zeta));
      const crane = {cable_length_m: p.cable, damping: p.zeta, min_cable_length_m: CABLE_MIN, max_cable_length_m: CABLE_MAX};
      c = new M.Crane(crane);
      cg = new M.Crane(crane);
    } catch (e) {
      for (const o of [f, g, c, cg]) if (o) o.delete();
      return stopRun(errorText(e), $('shaping-msg'));
    }
    freeSim();
    lastError = '';
    stoppedBy = '';
    params = p;
    p.start = p.start || 0;
    const s0 = {t: 0, trolley_x: p.start, trolley_v: 0, payload_x: p.start, payload_y: -p.cable, angle: 0, cable_length_m: p.cable};
    sim = {f, g, c, cg, t: 0, u: 0, raw: 0, L: p.cable, tunedL: p.cable, hoistRate: 0, lastRetune: -1, retunePending: false,
           uChangedAt: -Infinity, inFlight: filterDelay(p.accel, p.decel, p.cable, p.zeta), rebuilt: 0,
           out: {velocity: 0, position: 0, predicted_stop: 0, status: 'ok'}, gout: {velocity: 0, position: 0, predicted_stop: 0},
           cs: {...s0}, gs: {...s0}, off: p.start, goff: p.start, pred: p.start, gpred: p.start, stopRef: null, wasMoving: false,
           rest: {since: 0, residual_sway: 0}, grest: {since: 0, residual_sway: 0}, estop: false,
           run: {n: ++runCount, t0: null, peak_sway_deg: 0, overshoot: 0, inBandSince: null, done: false,
                 estop: false, retuned: false, settle_time: null}};
    stopLatch = false; estopLatch = false;
    return true;
  }

  // ---- operator command ----
  function gamepad() {
    const pads = navigator.getGamepads ? [...navigator.getGamepads()].filter(Boolean) : [];
    if (!pads.length) return null;
    const gp = pads[0];
    const dead = x => Math.abs(x) < 0.15 ? 0 : x;
    return {x: dead(gp.axes[0] || 0), y: dead(gp.axes[1] || 0),
            stop: !!(gp.buttons[0] && gp.buttons[0].pressed), estop: !!(gp.buttons[1] && gp.buttons[1].pressed)};
  }
  let pad = null;
  function rawCommand() {
    if (estopLatch || stopLatch) return 0;
    let dir = (held('right') ? 1 : 0) - (held('left') ? 1 : 0);
    if (dir === 0 && pad && pad.x !== 0) dir = pad.x;
    return dir * params.vmax;
  }

  // The command remaining after a release: the drive ramps |u| down by du per sample, and the filter
  // has unit gain, so each of those samples adds Ts*u to where the crane comes to rest (added to the
  // filter's own predicted_stop, which assumes the command is 0 from the next sample on).
  function rampRemainder(u) {
    if (params.ramp <= 0 || u === 0) return 0;
    const du = params.vmax / params.ramp * TS;
    const a = Math.abs(u);
    const n = Math.max(0, Math.ceil(a / du - 1e-9) - 1);
    return Math.sign(u) * TS * (n * a - du * n * (n + 1) / 2);
  }

  function sway(s) { return s.payload_x - s.trolley_x; }

  // ---- one fixed step of Ts ----
  function step() {
    const s = sim;
    if (pad && pad.stop) stopLatch = true;
    if (pad && pad.estop && !estopLatch) doEstop();
    if (exp && !exp.stepping(rawCommand())) return;  // between trials, or before the trial's first move
    s.raw = rawCommand();
    const uBefore = s.u;
    // The drive's ramp (finite acceleration), seed Section III.
    if (params.ramp <= 0) s.u = s.raw;
    else {
      const du = params.vmax / params.ramp * TS;
      s.u += Math.max(-du, Math.min(du, s.raw - s.u));
      if (Math.abs(s.u - s.raw) < 1e-12) s.u = s.raw;
    }
    if (s.u !== uBefore) s.uChangedAt = s.t;
    // Hoisting: the cable winds at a constant rate (the model's 2 L' th' term), the filter is
    // retuned for the new length every RETUNE_EVERY and when the hoist stops (bumpless).
    let rate = (held('down') ? HOIST_RATE : 0) - (held('up') ? HOIST_RATE : 0) + (pad ? HOIST_RATE * pad.y : 0);
    if (exp) rate = 0;  // an experiment's trial keeps its cable length (the file has one)
    if ((rate > 0 && s.L >= CABLE_MAX) || (rate < 0 && s.L <= CABLE_MIN)) rate = 0;
    if (rate !== s.hoistRate) {
      setHoist(s, rate);
      if (rate === 0) s.retunePending = true;
    }
    if (rate !== 0) {
      if (s.manualHoist) {
        s.L = Math.max(CABLE_MIN, Math.min(CABLE_MAX, s.L + rate * TS));
        s.c.set_cable_length(s.L); s.cg.set_cable_length(s.L);
      }
      s.retunePending = true;
    }
    if (s.retunePending && (rate === 0 || s.t - s.lastRetune >= RETUNE_EVERY)) retune();

    s.out = s.f.update(s.u);
    s.gout = s.g.update(s.u);
    if (/reject/i.test(String(s.out.status)) && !/rejected/.test(lastError)) {
      lastError = `the filter rejected the retune at L = ${s.L.toFixed(2)} m (status ${s.out.status})`;
    }
    s.cs = s.c.step(s.out.velocity, TS);
    s.gs = s.cg.step(s.gout.velocity, TS);
    if (params.start) {  // the stepper starts at 0: world positions from the run's start
      for (const st of [s.cs, s.gs]) { st.trolley_x += params.start; st.payload_x += params.start; }
    }
    const L = s.cs.cable_length_m != null ? s.cs.cable_length_m : s.cs.cable_length;
    if (Number.isFinite(L)) s.L = L;
    s.t += TS;
    // Filter coordinates -> world: the crane integrates the same velocities from its own start.
    s.off = s.cs.trolley_x - s.out.position;
    s.goff = s.gs.trolley_x - s.gout.position;
    const rem = rampRemainder(s.u);
    s.pred = s.out.predicted_stop + s.off + (s.estop ? 0 : rem);  // an E-stopped filter ignores the ramp
    s.gpred = s.gout.predicted_stop + s.goff + rem;

    // Stop now: the moment the operator's command drops to zero after moving.
    const moving = s.raw !== 0;
    if (moving) s.stopRef = null;
    else if (s.wasMoving) {
      s.stopRef = {t: s.t, x: s.cs.trolley_x, ghost_x: s.gs.trolley_x, predicted_stop: s.pred,
                   ghost_predicted_stop: s.gpred, speed: s.cs.trolley_v};
    }
    s.wasMoving = moving;
    for (const [st, rest, out] of [[s.cs, s.rest, s.out], [s.gs, s.grest, s.gout]]) {
      const atRest = s.u === 0 && Math.abs(out.velocity) < 1e-12;
      if (!atRest) { rest.since = null; rest.residual_sway = 0; }
      else {
        if (rest.since == null) { rest.since = s.t; rest.residual_sway = 0; }
        rest.residual_sway = Math.max(rest.residual_sway, Math.abs(sway(st)));
      }
    }
    if (exp) exp.afterStep(s);  // records the sample; may end the trial (the experiment scores it)
    else scoreRun();
  }

  function setHoist(s, rate) {
    s.hoistRate = rate;
    if (typeof s.c.set_hoist_rate === 'function') {
      s.c.set_hoist_rate(rate); s.cg.set_hoist_rate(rate);
    } else if (typeof s.c.hoist === 'function') {
      s.c.hoist(rate); s.cg.hoist(rate);
    } else {
      s.manualHoist = true;  // only a length setter: step the length ourselves
    }
  }

  // At rest nothing is in flight (the command has not changed for longer than the longest shaper
  // the filter has held): a new filter for the new length is exact and takes effect at once, where
  // retune() would hold it behind the previous switch for a shaper's duration (issue 25: driving in
  // that window left 28 mm of sway).
  function atRest(s) {
    return !s.estop && s.u === 0 && s.out.velocity === 0 && s.t - s.uChangedAt > s.inFlight + 2 * TS;
  }
  function retune() {
    const s = sim;
    s.retunePending = false;
    s.lastRetune = s.t;
    if (atRest(s)) {
      try {
        const cfg = filterConfig(params.accel, params.decel, s.L, params.zeta);
        cfg.max_shaper_duration_s = maxDuration(params.accel, params.decel, params.zeta);
        const f = new M.OperatorFilter(cfg);
        s.f.delete();
        s.f = f;
        s.out = {velocity: 0, position: 0, predicted_stop: 0, status: 'ok'};
        s.inFlight = filterDelay(params.accel, params.decel, s.L, params.zeta);
        s.tunedL = s.L;
        s.rebuilt++;
        s.run.retuned = true;
        $('shaping-msg').textContent = '';
      } catch (e) {
        lastError = 'retune at L = ' + s.L.toFixed(2) + ' m: ' + errorText(e);
        $('shaping-msg').textContent = lastError;
      }
      return;
    }
    try {
      s.inFlight = Math.max(s.inFlight, filterDelay(params.accel, params.decel, s.L, params.zeta));
      const cfg = {accel_spec: params.accel, mode: mode(s.L, params.zeta)};
      if (params.decel) cfg.decel_spec = params.decel;
      const r = s.f.retune(cfg);
      const st = r && typeof r === 'object' ? r.status : r;
      if (typeof st === 'string' && /reject/i.test(st)) throw new Error(`the filter rejected it (${st})`);
      s.tunedL = s.L;
      s.run.retuned = true;
      $('shaping-msg').textContent = '';
    } catch (e) {
      lastError = 'retune at L = ' + s.L.toFixed(2) + ' m: ' + errorText(e);
      $('shaping-msg').textContent = lastError;
    }
  }

  function doEstop() {
    if (exp) return;  // no E-stop in an experiment: its unshaped stop is not in the recorded command
    estopLatch = true;
    if (!sim) return;
    sim.estop = true;
    sim.run.estop = true;
    if (typeof sim.f.estop === 'function') {
      try { sim.f.estop(); } catch (e) { lastError = errorText(e); }
    }
  }

  // ---- the task: bring the payload over the target and settle it ----
  function scoreRun() {
    const s = sim, r = s.run;
    if (r.done) return;
    if (r.t0 == null) { if (s.u !== 0) r.t0 = s.t - TS; else return; }
    const dir = params.target >= 0 ? 1 : -1;
    r.peak_sway_deg = Math.max(r.peak_sway_deg, Math.abs(s.cs.angle) * 180 / Math.PI);
    r.overshoot = Math.max(r.overshoot, dir * (s.cs.payload_x - params.target));
    const inBand = Math.abs(s.cs.payload_x - params.target) <= params.tol;
    if (!inBand) r.inBandSince = null;
    else if (r.inBandSince == null) r.inBandSince = s.t;
    if (inBand && s.rest.since != null && s.t - Math.max(r.inBandSince, s.rest.since) >= SETTLE_HOLD) {
      r.done = true;
      r.settle_time = r.inBandSince - r.t0;
      results.push({n: r.n, shaping: params.decel ? `${params.accel} / ${params.decel}` : params.accel,
                    cable_length_m: s.L, settle_time_s: r.settle_time, overshoot_m: Math.max(0, r.overshoot),
                    peak_sway_deg: r.peak_sway_deg, note: (r.estop ? 'E-stop ' : '') + (r.retuned ? 'hoisted' : '')});
      renderResults();
    }
  }

  function renderResults() {
    const tb = $('results').querySelector('tbody');
    tb.textContent = '';
    const best = Math.min(...results.map(r => r.settle_time_s));
    for (const r of results) {
      const tr = el('tr', {}, el('td', {text: String(r.n)}), el('td', {class: 'l mono', text: r.shaping}),
        el('td', {text: r.cable_length_m.toFixed(2)}), el('td', {text: r.settle_time_s.toFixed(2)}),
        el('td', {text: (100 * r.overshoot_m).toFixed(1)}), el('td', {text: r.peak_sway_deg.toFixed(2)}),
        el('td', {class: 'l', text: r.note}));
      if (r.settle_time_s === best && results.length > 1) tr.style.fontWeight = '600';
      tb.append(tr);
    }
    $('results-empty').hidden = results.length > 0;
  }

  // ---- input handlers ----
  const KEYMAP = {ArrowLeft: 'left', ArrowRight: 'right', ArrowUp: 'up', ArrowDown: 'down'};
  const typing = e => e.target && /^(INPUT|SELECT|TEXTAREA)$/.test(e.target.tagName);
  window.addEventListener('keydown', e => {
    if (typing(e)) return;
    if (KEYMAP[e.key]) {
      e.preventDefault();
      if (!keys[KEYMAP[e.key]] && (e.key === 'ArrowLeft' || e.key === 'ArrowRight')) {
        startDriving();                         // a new press after Space drives again
      }
      keys[KEYMAP[e.key]] = true;
    } else if (e.key === ' ' || e.code === 'Space') {
      e.preventDefault(); stopLatch = true;
    } else if (e.key === 'e' || e.key === 'E') {
      doEstop();
    } else if (e.key === 'n' || e.key === 'N') {
      newRun();
    } else if (exp && (e.key === 'Enter' || e.key === 'd' || e.key === 'D')) {
      e.preventDefault(); exp.enter();
    }
  });
  window.addEventListener('keyup', e => {
    if (KEYMAP[e.key]) { e.preventDefault(); keys[KEYMAP[e.key]] = false; }
  });
  window.addEventListener('blur', () => { for (const k in keys) keys[k] = false; });

  // Touch (and mouse, pen): hold-to-drive buttons on pointer events. Each pointer holds its own
  // button (captured until it lifts), so one finger drives while another hoists.
  function startDriving() {
    stopLatch = false;
    if (estopLatch && sim && sim.rest.since != null) recoverFromEstop();
  }
  function release(e) {
    const b = e.currentTarget, k = b.dataset.control;
    if (!touch[k] || !touch[k].delete(e.pointerId)) return;
    if (touch[k].size === 0) b.classList.remove('on');
  }
  for (const b of document.querySelectorAll('#touch-pad button')) {
    const k = b.dataset.control;
    b.addEventListener('contextmenu', e => e.preventDefault());  // a long press is a hold, not a menu
    b.addEventListener('pointerdown', e => {
      e.preventDefault();
      if (k === 'stop') { stopLatch = true; return; }
      if (k === 'estop') { doEstop(); return; }
      try { b.setPointerCapture(e.pointerId); } catch (err) { /* synthetic pointer */ }
      if ((k === 'left' || k === 'right') && !held(k)) startDriving();
      touch[k].add(e.pointerId);
      b.classList.add('on');
    });
    if (touch[k]) for (const ev of ['pointerup', 'pointercancel', 'lostpointercapture']) b.addEventListener(ev, release);
    b.addEventListener('click', e => e.preventDefault());
  }

  // After an E-stop at rest: a fresh filter (the E-stop filter has no shaped deceleration), same crane.
  function recoverFromEstop() {
    try {
      const cfg = filterConfig(params.accel, params.decel, sim.L, params.zeta);
      cfg.max_shaper_duration_s = maxDuration(params.accel, params.decel, params.zeta);
      const f = new M.OperatorFilter(cfg);
      sim.inFlight = filterDelay(params.accel, params.decel, sim.L, params.zeta);
      sim.tunedL = sim.L;
      sim.f.delete();
      sim.f = f;
      sim.out = {velocity: 0, position: 0, predicted_stop: 0, status: 'ok'};
      estopLatch = false;
      sim.estop = false;
    } catch (e) {
      lastError = errorText(e);
    }
  }

  $('preset').addEventListener('change', () => { syncPreset(); newRun(); $('scene').focus(); });
  for (const id of ['accel-spec', 'decel-spec']) {
    $(id).addEventListener('input', () => { $('preset').value = 'custom'; });
    $(id).addEventListener('change', () => newRun());
  }
  for (const id of ['cable', 'zeta', 'vmax', 'ramp', 'target', 'tol']) {
    $(id).addEventListener('change', () => newRun());
    // Enter commits the field (its change event starts the new run) and hands the keys back to the crane.
    $(id).addEventListener('keydown', e => { if (e.key === 'Enter') { e.target.blur(); $('scene').focus(); } });
  }
  $('new-run').addEventListener('click', () => { presetError = ''; newRun(); $('new-run').blur(); $('scene').focus(); });
  $('preset').addEventListener('change', () => { presetError = ''; }, true);
  const copyLink = Inshape.wireCopyLink($('copy-link'), $('copy-msg'), () => { writeUrl(); return location.href; });

  // ---- drawing ----
  const canvas = $('scene');
  const ctx = canvas.getContext('2d');
  const X0 = -1.5, X1 = 13.5;
  function resizeCanvas() {
    const w = canvas.clientWidth, h = canvas.clientHeight, d = window.devicePixelRatio || 1;
    if (canvas.width !== Math.round(w * d) || canvas.height !== Math.round(h * d)) {
      canvas.width = Math.round(w * d); canvas.height = Math.round(h * d);
    }
    return {w, h, d};
  }
  let markerX = null;
  function draw() {
    const {w, h, d} = resizeCanvas();
    ctx.setTransform(d, 0, 0, d, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const railY = 46, floorY = h - 34;
    const L = sim ? sim.L : (params ? params.cable : 5);
    const scale = Math.min(w / (X1 - X0), (floorY - railY - 40) / Math.max(L, 4));
    const px = x => (x - X0) * (w / (X1 - X0));
    // floor and ruler
    ctx.fillStyle = '#d9dee4'; ctx.fillRect(0, floorY, w, h - floorY);
    ctx.fillStyle = '#5c6773'; ctx.font = '11px sans-serif'; ctx.textAlign = 'center';
    for (let x = Math.ceil(X0); x <= X1; x++) {
      ctx.fillRect(px(x), floorY, 1, x % 5 === 0 ? 8 : 4);
      if (x % 1 === 0) ctx.fillText(String(x), px(x), floorY + 20);
    }
    // target zone
    if (params) {
      ctx.fillStyle = 'rgba(27,143,90,0.18)';
      ctx.fillRect(px(params.target - params.tol), railY + 8, px(params.target + params.tol) - px(params.target - params.tol), floorY - railY - 8);
      ctx.fillStyle = '#1b8f5a';
      ctx.fillRect(px(params.target) - 1, railY + 8, 2, floorY - railY - 8);
      ctx.fillText(`target ±${params.tol} m`, px(params.target), floorY - 8);
    }
    // bridge (rail)
    ctx.fillStyle = '#3a4654'; ctx.fillRect(0, railY - 8, w, 8);
    ctx.fillStyle = '#6b7888'; for (let x = 0; x < w; x += 24) ctx.fillRect(x, railY - 8, 2, 8);
    if (!sim) return;
    const drawCrane = (st, ghost) => {
      const tx = px(st.trolley_x);
      const ang = st.angle || Math.asin(Math.max(-1, Math.min(1, (st.payload_x - st.trolley_x) / sim.L)));
      const ppx = px(st.payload_x), ppy = railY + 10 + sim.L * scale * Math.cos(ang);
      ctx.globalAlpha = ghost ? 0.32 : 1;
      ctx.strokeStyle = ghost ? '#6b7888' : '#1d232b'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(tx, railY + 10); ctx.lineTo(ppx, ppy); ctx.stroke();
      ctx.fillStyle = ghost ? '#8a96a3' : '#1f6fd1';
      ctx.fillRect(tx - 26, railY - 2, 52, 14);
      ctx.fillStyle = ghost ? '#8a96a3' : '#f0a020';
      ctx.fillRect(ppx - 18, ppy, 36, 26);
      ctx.strokeStyle = ghost ? '#6b7888' : '#8a5a00'; ctx.lineWidth = 1; ctx.strokeRect(ppx - 18, ppy, 36, 26);
      ctx.globalAlpha = 1;
    };
    if (exp) { drawCrane(sim.cs, false); return; }  // the person sees the crane and the target only
    drawCrane(sim.gs, true);
    drawCrane(sim.cs, false);
    // predicted stops: where each crane comes to rest if the operator lets go now
    const tri = (x, color, label, size) => {
      ctx.fillStyle = color;
      ctx.beginPath(); ctx.moveTo(px(x), railY - 10); ctx.lineTo(px(x) - size, railY - 10 - 1.6 * size);
      ctx.lineTo(px(x) + size, railY - 10 - 1.6 * size); ctx.closePath(); ctx.fill();
      ctx.font = '11px sans-serif'; ctx.fillText(label, px(x), railY - 14 - 1.6 * size);
    };
    markerX = sim.pred;
    // Where each trolley was when the operator let go: overtravel is measured from there.
    if (sim.stopRef) {
      const tick = (x, color, label, up) => {
        ctx.fillStyle = color;
        ctx.fillRect(px(x) - 1, railY - 8, 2, 26);
        ctx.font = '10px sans-serif';
        ctx.fillText(label, px(x), railY + 30 + (up ? 0 : 11));
      };
      tick(sim.stopRef.ghost_x, '#8a96a3', 'ghost release', false);
      tick(sim.stopRef.x, '#1f6fd1', 'release', true);
    }
    tri(sim.gpred, '#8a96a3', Math.abs(px(sim.gpred) - px(sim.pred)) > 60 ? 'unshaped' : '', 6);
    tri(sim.pred, '#1f6fd1', 'stop', 8);
  }

  const esc = t => String(t).replace(/&/g, '&amp;').replace(/</g, '&lt;');
  // What the crane is doing now, for the status line (and the test hook).
  function phase() {
    const s = sim;
    if (!s) return 'stopped';
    if (s.run.done) return 'settled';
    if (s.estop && Math.abs(s.cs.trolley_v) > 1e-6) return 'estop';
    if (s.raw !== 0) return 'driving';
    if (Math.abs(s.cs.trolley_v) > 1e-6 || s.u !== 0) return 'stopping';
    if (s.run.t0 == null) return 'ready';
    if (s.run.inBandSince != null) return 'in_band';
    return 'at_rest';
  }
  function readouts() {
    if (exp) { $('task-line').innerHTML = exp.status(); return; }
    const s = sim;
    if (!s) {
      $('task-line').innerHTML = `<b>Stopped:</b> <span style="color:#b3261e">${esc(stoppedBy || lastError || 'no run')}</span>` +
        ' — no crane runs with this setting; correct it (or pick a preset) to start a new run.';
      $('r-status').textContent = 'stopped';
      return;
    }
    $('r-speed').textContent = fixed(s.cs.trolley_v, 3);
    const sw = sway(s.cs);
    $('r-sway').textContent = `${fixed(s.cs.angle * 180 / Math.PI, 2)} (${fixed(100 * sw, 1)})`;
    $('r-over').textContent = fixed(100 * overtravelVsUnshaped(), 1);
    $('r-cable').textContent = fixed(s.L, 2);
    $('r-stop').textContent = `${fixed(s.pred, 3)} (${fixed(s.gpred, 3)})`;
    $('r-target').textContent = fixed(s.cs.payload_x - params.target, 3);
    const r = s.run;
    $('r-time').textContent = r.t0 == null ? '0.0' : fixed(r.done ? r.settle_time : s.t - r.t0, 1);
    const st = String(s.out.status || 'ok');
    $('r-status').textContent = s.estop ? 'E-STOP' + (st !== 'estop' && st !== 'ok' ? ' ' + st : '') : st;
    const ph = phase();
    const toGo = fixed(Math.abs(s.pred - s.cs.trolley_x), 3);
    const off = fixed(s.cs.payload_x - params.target, 2);
    const line = {
      settled: `<b>Run ${r.n} settled</b> in ${fixed(r.settle_time, 2)} s — press N (or new run) for another run (change the shaping first to compare).`,
      ready: `<b>Task:</b> bring the payload over the target at ${params.target} m (±${params.tol} m) and let it settle for ${SETTLE_HOLD} s. Hold → (or ▶) to drive.`,
      driving: `<b>Driving…</b> let go when the stop triangle is on the target.`,
      estop: '<b>E-stop:</b> braking without shaping.',
      stopping: `<b>Stopping…</b> the shaped deceleration runs on, ${toGo} m to go.`,
      in_band: '<b>In the band</b> — holding still…',
      at_rest: `<b>At rest</b>, the payload ${off} m from the target — drive again.`,
    }[ph];
    let html = line;
    if (sim.stopRef && ph !== 'driving') {
      const ref = sim.stopRef;
      $('release-line').textContent =
        `Released at ${fixed(ref.x, 3)} m (ghost ${fixed(ref.ghost_x, 3)} m): the shaped trolley stops at ${fixed(s.pred, 3)} m, ` +
        `${fixed(s.pred - ref.x, 3)} m after its release; the unshaped ghost at ${fixed(s.gpred, 3)} m, ` +
        `${fixed(s.gpred - ref.ghost_x, 3)} m after its own. Overtravel beyond the unshaped stop: ${fixed(100 * overtravelVsUnshaped(), 1)} cm ` +
        `(the ${fixed(ref.ghost_x - ref.x, 3)} m between them is the ghost's lead at release).`;
    }
    if (lastError) html += ` <span style="color:#b3261e">${esc(lastError)}</span>`;
    $('task-line').innerHTML = html;
  }

  // If the operator lets go now (or since the stop was commanded): how much farther the shaped crane
  // travels than the unshaped one, each from its own stop-now position.
  function overtravelVsUnshaped() {
    const s = sim;
    const ref = s.stopRef || {x: s.cs.trolley_x, ghost_x: s.gs.trolley_x};
    return (s.pred - ref.x) - (s.gpred - ref.ghost_x);
  }

  // ---- clocks ----
  let acc = 0, lastFrame = null;
  function frame(now) {
    pad = gamepad();
    if (!MANUAL && sim && (!exp || exp.running())) {
      if (lastFrame != null) acc += Math.min(0.1, (now - lastFrame) / 1000);  // a hidden tab does not catch up
      lastFrame = now;
      try {
        while (acc >= TS) { step(); acc -= TS; }
      } catch (e) { lastError = errorText(e); }
    }
    draw();
    readouts();
    requestAnimationFrame(frame);
  }

  function snapshot(st) {
    return {t: st.t, trolley_x: st.trolley_x, trolley_v: st.trolley_v, payload_x: st.payload_x,
            payload_y: st.payload_y, angle: st.angle, sway_m: sway(st), cable_length_m: st.cable_length_m};
  }
  window.inshapeApp = {
    state() {
      const s = sim;
      return JSON.parse(JSON.stringify({
        page: 'crane', version: M.version, clock: MANUAL ? 'manual' : 'real', ts: TS, error: lastError || null,
        running: !!s, stopped_by: stoppedBy || null, phase: phase(), preset: $('preset').value, url: location.href,
        params, keys: {...keys}, touch: Object.fromEntries(Object.entries(touch).map(([k, v]) => [k, v.size])),
        stop_latch: stopLatch, estop_latch: estopLatch, filter_rebuilt_at_rest: s ? s.rebuilt : 0, load: Inshape.loadStats,
        design: params ? {accel_spec: params.accel, decel_spec: params.decel || null, mode: mode(s ? s.tunedL : params.cable, params.zeta)} : null,
        crane: s ? {t: s.t, command: s.raw, ramped_command: s.u, filter: s.out, ...snapshot(s.cs), predicted_stop: s.pred,
                    marker_x: markerX, rest: s.rest, stop_ref: s.stopRef, overtravel_vs_unshaped: overtravelVsUnshaped()} : null,
        ghost: s ? {filter: s.gout, ...snapshot(s.gs), predicted_stop: s.gpred, rest: s.grest} : null,
        run: s ? s.run : null, results, experiment: exp ? exp.state() : null,
      }));
    },
    // Experiment mode: the positions finished trial i was scored on (for the browser test).
    experimentTrace: i => (exp ? exp.trace(i) : null),
    // Manual clock (?clock=manual): run the fixed-step simulation for `seconds` now.
    copyLink: () => copyLink(),
    advance(seconds) {
      if (!sim) return false;
      const n = Math.round(seconds / TS);
      for (let k = 0; k < n && (!exp || exp.running()); k++) step();
      draw(); readouts();
      return true;
    },
  };

  if (query.get('experiment') === '1') {
    exp = InshapeExperiment.attach({
      ts: TS, $,
      baseParams: readParams,
      startRun: trial => (newRun(trial) ? true : (lastError || 'the trial could not start')),
      releaseInputs() {
        for (const k in keys) keys[k] = false;
        for (const k in touch) touch[k].clear();
        for (const b of document.querySelectorAll('#touch-pad button')) b.classList.remove('on');
        stopLatch = false;
      },
      focusScene: () => canvas.focus(),
    }, query);
  }
  document.querySelector('.loading').remove();
  $('app').hidden = false;
  newRun();
  renderResults();
  canvas.focus();
  requestAnimationFrame(frame);
})().catch(e => Inshape.fatal(e));
