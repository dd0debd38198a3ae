// Page 1: the shaper designer (issue 15). Every number comes from the inshape library compiled to
// WebAssembly (inshape.js, the API in web/inshape.d.ts); this file only wires inputs, plots and
// exports. Every input is solved at once (no debounce): the events of one task are coalesced into
// one update, run right after the task, so a result is never older than the inputs it shows (a
// stale one is never drawn); numerical designs (kind "design": zv-zo, si-zo, ro, si, ...) show
// their solve time. inshapeApp.latency() reports input-to-page times (issue 25).
'use strict';

(async () => {
  const {COLORS, number, errorText, el, fmt, fixed, download, normalizeSpec} = Inshape;
  let M;
  try {
    M = await Inshape.load(Inshape.showProgress);
  } catch (e) {
    Inshape.fatal(e);
    return;
  }

  // ---- the vocabulary (what `inshape design --list` prints) ----
  let vocab;
  try {
    vocab = M.vocabulary().map(v => ({
      name: v.name, title: v.title || v.summary || '', kind: v.kind || 'family',
      keys: (v.keys || []).map(k => ({
        key: k.key || k.name, help: k.help || k.summary || '',
        range: k.range || (k.flag ? '' : k.min != null && k.max != null
          ? `${k.min_open ? '(' : '['}${k.min}, ${k.max}${k.max_open ? ')' : ']'}` : ''),
        default: k.default, flag: !!k.flag || typeof k.default === 'boolean',
        integer: !!k.integer, automatic: !!k.automatic,
      })),
    }));
  } catch (e) {
    Inshape.fatal(e);
    return;
  }
  const byName = new Map(vocab.map(v => [v.name, v]));

  const MAX_SHAPERS = 4;
  const MODE_UI = {
    frequency: {label: 'frequency [Hz]', min: 0.05, max: 3, step: 0.001, def: '0.5', name: 'frequency', unit: 'Hz'},
    period: {label: 'period [s]', min: 0.3, max: 20, step: 0.01, def: '2', name: 'period', unit: 's'},
    cable: {label: 'cable length [m]', min: 0.2, max: 30, step: 0.01, def: '5', name: 'cable length', unit: 'm'},
  };
  const DEFAULTS = {by: 'cable', value: '5', damping: '0', speed: '0.35', vmax: '0.35', ramp: '1', dist: '3',
                    shapers: ['zv', 'zv-zo'], exp: '0'};

  // ---- page state (everything the URL hash holds) ----
  const state = {...DEFAULTS, shapers: DEFAULTS.shapers.slice()};
  const rows = [];            // per shaper: {spec, result, error, pending, last, wallMs}
  const cache = new Map();    // spec|mode -> {result} | {error}
  let frameQueued = false;
  let renderCount = 0;

  const $ = id => document.getElementById(id);

  // ---- spec strings: NAME[:key=value,...] ----
  function parseSpec(spec) {
    const s = normalizeSpec(spec);
    const colon = s.indexOf(':');
    const name = colon < 0 ? s : s.slice(0, colon);
    const values = {};
    if (colon >= 0) {
      for (const part of s.slice(colon + 1).split(',')) {
        if (part.trim() === '') continue;
        const eq = part.indexOf('=');
        if (eq < 0) values[part.trim()] = true;
        else values[part.slice(0, eq).trim()] = part.slice(eq + 1).trim();
      }
    }
    return {name, values};
  }
  function buildSpec(name, values) {
    const parts = [];
    for (const [k, v] of Object.entries(values)) {
      if (v === true) parts.push(k);
      else if (v !== false && v !== '' && v != null) parts.push(`${k}=${v}`);
    }
    return parts.length ? `${name}:${parts.join(',')}` : name;
  }

  // ---- the mode ----
  function readMode() {
    const ui = MODE_UI[state.by];
    const v = number(state.value, ui.name, {min: 0, minOpen: true, unit: ui.unit});
    if (v.error) return {error: v.error};
    const z = number(state.damping, 'damping', {min: 0, max: 1, maxOpen: true});
    if (z.error) return {error: z.error};
    const mode = {damping: z.value};
    if (state.by === 'frequency') mode.frequency_hz = v.value;
    else if (state.by === 'period') mode.period_s = v.value;
    else mode.cable_length_m = v.value;
    const hz = state.by === 'frequency' ? v.value : state.by === 'period' ? 1 / v.value
             : Inshape.hzFromCableLength(v.value);
    const cable = state.by === 'cable' ? v.value : Inshape.cableLengthFromHz(hz);
    return {mode, hz, cable, damping: z.value};
  }
  const modeKey = m => JSON.stringify(m.mode);

  function design(spec, m) {
    spec = normalizeSpec(spec);
    const key = spec + '|' + modeKey(m);
    if (cache.has(key)) return cache.get(key);
    let entry;
    const t0 = performance.now();
    try {
      if (spec.trim().startsWith('@')) {
        throw new Error(`"${spec}": shaper files (@FILE) cannot be read in the browser; type NAME[:key=value,...]`);
      }
      if (spec.trim() === '') throw new Error('empty spec: choose a shaper or type NAME[:key=value,...]');
      entry = {result: M.design(spec, m.mode)};
    } catch (e) {
      entry = {error: errorText(e)};
    }
    entry.wallMs = performance.now() - t0;
    if (cache.size > 400) cache.clear();
    cache.set(key, entry);
    return entry;
  }
  const isNumerical = spec => {
    const v = byName.get(parseSpec(spec).name);
    return v ? v.kind === 'design' : false;
  };

  // ---- shaper rows (UI) ----
  function shaperOptions(selected, index) {
    const sel = el('select', {'aria-label': `shaper ${index + 1}: name`});
    for (const [kind, label] of [['family', 'closed-form families'], ['design', 'numerical designs (solved, certified)']]) {
      const g = el('optgroup', {label});
      for (const v of vocab.filter(v => v.kind === kind)) {
        g.append(el('option', {value: v.name, text: v.name, title: v.title}));
      }
      if (g.children.length) sel.append(g);
    }
    sel.append(el('option', {value: '__custom', text: '(other: type a spec)'}));
    sel.value = byName.has(selected) ? selected : '__custom';
    return sel;
  }

  function buildShaperList() {
    const list = $('shaper-list');
    list.textContent = '';
    state.shapers.forEach((spec, i) => {
      const {name, values} = parseSpec(spec);
      const v = byName.get(name);
      const box = el('div', {class: 'shaper', 'data-index': i});
      box.style.borderLeftColor = COLORS[i];
      const sel = shaperOptions(name, i);
      const spin = el('span', {class: 'spinner', hidden: true, title: 'solving'});
      const remove = el('button', {text: '×', title: 'remove this shaper', 'aria-label': `remove shaper ${i + 1} (${spec.trim() || 'empty'})`});
      remove.disabled = state.shapers.length <= 1;
      box.append(el('div', {class: 'head'}, sel, spin, remove));
      const specInput = el('input', {type: 'text', class: 'spec mono', value: spec, id: `spec-${i}`,
                                     spellcheck: 'false', autocomplete: 'off'});
      box.append(el('label', {for: `spec-${i}`, text: 'spec', 'aria-label': `shaper ${i + 1}: spec string`}), specInput);
      specInput.setAttribute('aria-label', `shaper ${i + 1}: spec string`);
      const keys = el('div', {class: 'keys'});
      if (v) {
        for (const k of v.keys) {
          const id = `key-${i}-${k.key}`;
          if (k.flag) {
            const cb = el('input', {type: 'checkbox', id, 'data-key': k.key});
            cb.checked = values[k.key] === true || values[k.key] === 'true';
            cb.setAttribute('aria-label', `shaper ${i + 1}: ${k.key}`);
            keys.append(el('label', {title: k.help}, cb, `${k.key}`));
          } else {
            const inp = el('input', {type: 'text', id, 'data-key': k.key, inputmode: 'decimal',
                                     placeholder: k.default == null ? (k.automatic ? 'auto' : '') : String(k.default),
                                     value: values[k.key] == null ? '' : String(values[k.key])});
            inp.setAttribute('aria-label', `shaper ${i + 1}: ${k.key} ${k.range}`.trim());
            keys.append(el('div', {}, el('label', {for: id, title: k.help, text: `${k.key} ${k.range}`.trim()}), inp));
          }
        }
      }
      box.append(keys);
      box.append(el('div', {class: 'hint', text: v ? v.title : ''}));
      box.append(el('div', {class: 'hint solve'}));
      box.append(el('div', {class: 'msg'}));
      list.append(box);

      sel.addEventListener('change', () => {
        state.shapers[i] = sel.value === '__custom' ? specInput.value : sel.value;
        buildShaperList();
        if (sel.value === '__custom') list.children[i].querySelector('input.spec').focus();
        schedule();
      });
      specInput.addEventListener('input', e => { state.shapers[i] = specInput.value; schedule(e); });
      specInput.addEventListener('change', () => { buildShaperList(); schedule(); });
      keys.addEventListener('input', e => {
        const vals = {...parseSpec(state.shapers[i]).values};
        for (const inp of keys.querySelectorAll('[data-key]')) {
          vals[inp.dataset.key] = inp.type === 'checkbox' ? inp.checked : inp.value.trim();
        }
        state.shapers[i] = buildSpec(name, vals);
        specInput.value = state.shapers[i];
        schedule(e);
      });
      remove.addEventListener('click', () => {
        state.shapers.splice(i, 1);
        buildShaperList();
        schedule();
      });
    });
    $('add-shaper').disabled = state.shapers.length >= MAX_SHAPERS;
    const exp = $('export-which');
    exp.textContent = '';
    state.shapers.forEach((s, i) => exp.append(el('option', {value: String(i), text: `${i + 1}: ${s}`})));
    if (Number(state.exp) >= state.shapers.length) state.exp = '0';
    exp.value = state.exp;
  }

  // ---- mode UI ----
  function syncModeUI() {
    const ui = MODE_UI[state.by];
    for (const r of document.querySelectorAll('input[name=by]')) r.checked = r.value === state.by;
    $('mode-value-label').textContent = ui.label;
    $('mode-value').value = state.value;
    const s = $('mode-slider');
    s.min = ui.min; s.max = ui.max; s.step = ui.step;
    if (Number.isFinite(Number(state.value))) s.value = state.value;
    $('damping').value = state.damping;
    if (Number.isFinite(Number(state.damping))) $('damping-slider').value = state.damping;
    $('speed').value = state.speed;
    $('t-vmax').value = state.vmax; $('t-ramp').value = state.ramp; $('t-dist').value = state.dist;
  }

  function wireInputs() {
    for (const r of document.querySelectorAll('input[name=by]')) {
      r.addEventListener('change', () => {
        // Keep the same physical mode when switching what it is given by.
        const m = readMode();
        state.by = r.value;
        if (!m.error) {
          const v = state.by === 'frequency' ? m.hz : state.by === 'period' ? 1 / m.hz : m.cable;
          state.value = String(Number(v.toPrecision(6)));
        } else {
          state.value = MODE_UI[state.by].def;
        }
        syncModeUI();
        schedule();
      });
    }
    $('mode-value').addEventListener('input', e => {
      state.value = e.target.value;
      if (Number.isFinite(Number(state.value)) && state.value.trim() !== '') $('mode-slider').value = state.value;
      schedule(e);
    });
    $('mode-slider').addEventListener('input', e => { state.value = e.target.value; $('mode-value').value = state.value; schedule(e); });
    $('damping').addEventListener('input', e => {
      state.damping = e.target.value;
      if (Number.isFinite(Number(state.damping)) && state.damping.trim() !== '') $('damping-slider').value = state.damping;
      schedule(e);
    });
    $('damping-slider').addEventListener('input', e => { state.damping = e.target.value; $('damping').value = state.damping; schedule(e); });
    for (const [id, k] of [['speed', 'speed'], ['t-vmax', 'vmax'], ['t-ramp', 'ramp'], ['t-dist', 'dist']]) {
      $(id).addEventListener('input', e => { state[k] = e.target.value; schedule(e); });
    }
    $('add-shaper').addEventListener('click', () => {
      if (state.shapers.length >= MAX_SHAPERS) return;
      const next = ['zv', 'zv-zo', 'ei', 'si-zo:insensitivity=0.3'].find(s => !state.shapers.includes(s)) || 'zvd';
      state.shapers.push(next);
      buildShaperList();
      schedule();
    });
    $('export-which').addEventListener('change', e => { state.exp = e.target.value; schedule(); });
    $('dl-json').addEventListener('click', () => exportDesign('json'));
    $('dl-csv').addEventListener('click', () => exportDesign('csv'));
    copyLink = Inshape.wireCopyLink($('copy-link'), $('copy-msg'), () => { writeHash(); return location.href; });
    if (typeof M.export_filter === 'function') {
      $('filter-export').hidden = false;
      $('dl-c').addEventListener('click', () => exportFilter('c'));
      $('dl-st').addEventListener('click', () => exportFilter('st'));
    }
    window.addEventListener('hashchange', () => {
      if (location.hash !== lastHash) { readHash(); syncModeUI(); buildShaperList(); schedule(); }
    });
    window.addEventListener('resize', () => { for (const c of Object.values(charts)) c && c.u.setSize(plotSize(c.target)); });
  }

  // ---- URL hash ----
  let lastHash = '';
  let hashTimer = null;
  const HASH_IDLE_MS = 200;
  let copyLink = null;
  function readHash() {
    const p = new URLSearchParams(location.hash.replace(/^#/, ''));
    for (const k of ['by', 'value', 'damping', 'speed', 'vmax', 'ramp', 'dist', 'exp']) {
      if (p.has(k)) state[k] = p.get(k);
    }
    if (!MODE_UI[state.by]) state.by = DEFAULTS.by;
    const s = p.getAll('s').filter(x => x !== '').slice(0, MAX_SHAPERS);
    if (s.length) state.shapers = s;
  }
  function writeHash() {
    const p = new URLSearchParams();
    for (const k of ['by', 'value', 'damping', 'speed', 'vmax', 'ramp', 'dist', 'exp']) p.set(k, state[k]);
    for (const s of state.shapers) p.append('s', s);
    const h = '#' + p.toString();
    if (h !== location.hash) {
      lastHash = h;
      history.replaceState(null, '', h);
    }
  }

  // ---- the update loop ----
  // Coalesced, not delayed: the inputs of one task (a keystroke, a slider step) update the page in
  // one pass run as soon as that task ends (a message-channel task, not a timer: no 4 ms clamp, no
  // frame wait). An input that arrives while an update runs is handled by the next one, so the page
  // never shows a result older than its inputs and a slow solve is never queued behind stale ones.
  const soon = new MessageChannel();
  soon.port1.onmessage = () => { frameQueued = false; update(); };
  let inputSince = null;            // the oldest input (event time) whose designs are not all shown yet
  let solvesSince = 0;              // numerical solves done for those inputs
  let solveWallSince = 0;           // and their time in the worker
  const latencies = [];             // [{update_ms, paint_ms, solves, phases}] per input shown
  const phaseMs = {};               // where the last update's time went
  function schedule(e) {
    const t = e && e.timeStamp > 0 ? e.timeStamp : performance.now();
    if (inputSince == null || t < inputSince) inputSince = t;
    queueUpdate();
  }
  function queueUpdate() {
    if (frameQueued) return;
    frameQueued = true;
    soon.port2.postMessage(0);
  }

  // ---- numerical designs in a worker ----
  // A robust design (si-zo, ro, ...) can take 20-600 ms (docs/performance.md), far beyond a frame,
  // so numerical designs are solved by a second instance of the module in a worker (js/solver.js)
  // while the page stays live and shows the last result "updating…". One request is in flight at a
  // time; when it returns, the worker gets whatever the inputs need *now*: intermediate inputs are
  // never solved, and a result for inputs already changed is cached but never drawn as current.
  // Closed forms, cached designs, numerical designs whose family solved within INLINE_MS lately
  // (ZV-ZO: ~0.5 ms; a round trip to the worker would cost a second render) and, until the worker
  // is up (or without workers), everything else are solved inline.
  const solver = {worker: null, ready: false, inFlight: null, solved: 0, stale: 0};
  const INLINE_MS = 8;
  const recentMs = new Map();       // shaper name -> smoothed solve time [ms]
  function noteSolve(spec, ms) {
    const name = parseSpec(spec).name;
    const old = recentMs.get(name);
    recentMs.set(name, old == null ? ms : 0.6 * old + 0.4 * ms);
  }
  const inlineOk = spec => (recentMs.get(parseSpec(spec).name) ?? Infinity) < INLINE_MS;
  function startSolver() {
    if (typeof Worker !== 'function' || location.protocol === 'file:') return;
    try { solver.worker = new Worker('js/solver.js'); } catch (e) { return; }
    solver.worker.onmessage = e => {
      const msg = e.data;
      if (msg.ready) { solver.ready = true; queueUpdate(); return; }
      const entry = msg.error != null ? {error: msg.error} : {result: msg.result};
      entry.wallMs = msg.wallMs;
      noteSolve(msg.key.split('|')[0], msg.wallMs);
      if (cache.size > 400) cache.clear();
      cache.set(msg.key, entry);
      solver.inFlight = null;
      solver.solved++;
      solvesSince++;
      solveWallSince += msg.wallMs;
      if (!rows.some(r => r && r.key === msg.key)) solver.stale++;
      queueUpdate();
    };
    solver.worker.onerror = () => {  // no worker after all: solve inline from now on
      solver.worker = null; solver.ready = false; solver.inFlight = null; queueUpdate();
    };
  }
  function pump() {
    if (!solver.ready || solver.inFlight) return;
    const r = rows.find(x => x && x.pending && !cache.has(x.key));
    if (!r) return;
    solver.inFlight = r.key;
    solver.worker.postMessage({key: r.key, spec: r.norm, mode: r.mode});
  }
  // After an update: the time from the input to the page updated (DOM and canvases drawn: uPlot
  // draws in a microtask of the update, so this is read in a later one) and to the next frame.
  function recordLatency(t0, solves, workerMs) {
    queueMicrotask(() => queueMicrotask(() => {
      const sample = {update_ms: performance.now() - t0, paint_ms: null, solves, worker_ms: workerMs, phases: {...phaseMs}};
      latencies.push(sample);
      if (latencies.length > 500) latencies.shift();
      requestAnimationFrame(() => { sample.paint_ms = performance.now() - t0; });
    }));
  }

  function update() {
    const m = readMode();
    $('mode-msg').textContent = m.error || '';
    $('mode-value').classList.toggle('bad', !!m.error && /frequency|period|cable/.test(m.error));
    $('damping').classList.toggle('bad', !!m.error && m.error.startsWith('damping'));
    $('mode-derived').textContent = m.error ? '' :
      `f = ${m.hz.toPrecision(6)} Hz, T = ${(1 / m.hz).toPrecision(6)} s, L = ${m.cable.toPrecision(6)} m (pendulum), ζ = ${m.damping}`;
    rows.length = state.shapers.length;
    const t0 = inputSince;
    const tu = performance.now();
    state.shapers.forEach((spec, i) => {
      const prev = rows[i] && rows[i].spec === spec ? rows[i] : null;
      const row = {spec, result: null, error: null, pending: false, last: prev ? (prev.result || prev.last) : null, wallMs: null};
      if (m.error) {
        row.error = 'no design until the mode is valid: ' + m.error;
      } else {
        const norm = normalizeSpec(spec);
        row.key = norm + '|' + modeKey(m);
        const numerical = isNumerical(spec);
        if (numerical && !cache.has(row.key) && solver.ready && !inlineOk(norm)) {
          row.pending = true; row.norm = norm; row.mode = m.mode;
        } else {
          const solving = numerical && !cache.has(row.key);
          const e = design(spec, m);
          if (solving) { solvesSince++; noteSolve(norm, e.wallMs); }
          row.result = e.result || null; row.error = e.error || null; row.wallMs = e.wallMs;
        }
      }
      rows[i] = row;
    });
    pump();
    const tr = performance.now();
    render(m);
    phaseMs.solve = tr - tu;
    phaseMs.render = performance.now() - tr;
    // The URL follows after the frame: history.replaceState costs ~10 ms in Chromium (a round trip
    // to the browser process), too much to pay on every keystroke before the page shows the result.
    // Written once the inputs pause (HASH_IDLE_MS), so it never holds up the next keystroke either.
    clearTimeout(hashTimer);
    hashTimer = setTimeout(() => { hashTimer = null; const t = performance.now(); writeHash(); phaseMs.hash = performance.now() - t; }, HASH_IDLE_MS);
    // An input is on the page when every design it asked for is shown.
    if (t0 != null && !rows.some(r => r && r.pending)) {
      recordLatency(t0, solvesSince, solveWallSince);
      inputSince = null;
      solvesSince = 0;
      solveWallSince = 0;
    }
  }

  // ---- rendering ----
  // One Shaper handle per shown result and render: the overtravel, frequency and damping calls
  // convert the result's impulses to C++ once instead of three times. Freed when the render ends.
  let handles = null;
  function handleOf(res) {
    let h = handles.get(res);
    if (!h) { h = new M.Shaper(res); handles.set(res, h); }
    return h;
  }

  function render(m) {
    handles = new Map();
    try { renderWithHandles(m); } finally { for (const h of handles.values()) h.delete(); handles = null; }
  }

  function renderWithHandles(m) {
    renderCount++;
    const list = $('shaper-list').children;
    rows.forEach((r, i) => {
      const box = list[i];
      if (!box) return;
      box.querySelector('.spinner').hidden = !r.pending;
      box.querySelector('.msg').textContent = r.error && !m.error ? r.error : '';
      box.querySelector('input.spec').classList.toggle('bad', !!r.error && !m.error);
      const solve = box.querySelector('.solve');
      const res = r.result;
      if (r.pending) solve.textContent = 'solving…';
      else if (res && res.solve_time_s != null) {
        solve.textContent = `solved in ${(res.solve_time_s * 1000).toFixed(1)} ms (library), ${r.wallMs.toFixed(1)} ms in the browser`;
      } else solve.textContent = '';
    });
    let t = performance.now();
    const lap = k => { const n = performance.now(); phaseMs[k] = n - t; t = n; };
    renderCards(m); lap('cards');
    renderPlots(m, lap);
    renderExport(m); lap('export');
  }

  function shown(r) { return r.result || (r.pending ? r.last : null); }

  function renderCards(m) {
    const cards = $('cards');
    cards.textContent = '';
    const speed = number(state.speed, 'speed', {min: 0, unit: 'm/s'});
    rows.forEach((r, i) => {
      const card = el('div', {class: 'card', 'data-index': i});
      card.style.borderTopColor = COLORS[i];
      card.append(el('h3', {text: r.spec || '(empty)'}));
      const res = shown(r);
      if (!res) {
        card.append(el('div', {class: 'msg', text: r.error || 'solving…'}));
        cards.append(card);
        return;
      }
      card.append(el('div', {class: 'title', text: res.title + (r.pending ? ' — updating…' : '')}));
      const T = res.period_s;
      const tb = el('table', {class: 'impulses'});
      tb.append(el('tr', {}, el('th', {text: 'i'}), el('th', {text: 'amplitude'}), el('th', {text: 'time [s]'}), el('th', {text: 't/τ'})));
      res.amplitudes.forEach((a, k) => {
        tb.append(el('tr', {}, el('td', {text: String(k + 1)}), el('td', {text: a.toFixed(10)}),
                        el('td', {text: fixed(res.times[k], 10)}), el('td', {text: fixed(res.times[k] / T, 6)})));
      });
      card.append(tb);
      const kv = el('dl', {class: 'kv'});
      const add = (k, v) => kv.append(el('dt', {text: k}), el('dd', {text: v}));
      add('duration', `${fmt(res.duration, 6)} s = ${fmt(res.duration_periods, 6)} periods`);
      let ot = '—';
      if (speed.error) ot = speed.error;
      else {
        try { ot = `${fmt(handleOf(res).overtravel(speed.value), 4)} m at ${speed.value} m/s`; } catch (e) { ot = errorText(e); }
      }
      add('overtravel x̄+', `${fmt(res.normalized_overtravel, 6)} (normalized); ${ot}`);
      const ins = res.insensitivity;
      if (ins) add(`I(${(ins.vtol * 100).toFixed(3).replace(/\.?0+$/, '')} %)`,
                   `${fmt(ins.width, 6)}  [${fmt(ins.lower_hz, 6)}, ${fmt(ins.upper_hz, 6)}] Hz${ins.upper_capped ? ' (upper capped)' : ''}`);
      add('V at design', `${res.residual_vibration_at_design.toExponential(3)}`);
      if (res.certification) add('certified', res.certification.certified ? 'yes' : 'NO');
      if (res.solver) add('solver', `${res.solver.algorithm || ''} ${res.solver.path ? '(' + res.solver.path + ')' : ''}`.trim());
      card.append(kv);
      const link = driveLink(r, m);
      if (link) {
        card.append(el('a', {class: 'drive-link', href: link.href, text: 'drive it on the crane ▸',
                             'aria-label': `drive shaper ${i + 1} (${r.spec.trim()}) on the crane`,
                             title: link.hint || (link.zo ? 'ZV acceleration, this shaper decelerating' : 'this shaper accelerating and decelerating')}));
      }
      cards.append(card);
    });
  }

  // ---- plots (uPlot) ----
  const charts = {};   // name -> {u, sig, target}
  function plotSize(target) {
    return {width: Math.max(260, target.clientWidth), height: 230};
  }
  function chart(name, sig, makeOpts, data) {
    const target = $('plot-' + name);
    let c = charts[name];
    if (!c || c.sig !== sig) {
      if (c) c.u.destroy();
      target.textContent = '';
      const opts = Object.assign({...plotSize(target), scales: {x: {time: false}}, legend: {live: false}}, makeOpts());
      c = charts[name] = {u: new uPlot(opts, data, target), sig, target};
    } else {
      c.u.setData(data);
    }
    return c;
  }
  // Drawn on top of the series: extra marks that uPlot does not have (stems, bands, vtol line).
  let overlay = {impulses: [], freq: [], damping: []};

  function drawStems(u) {
    const ctx = u.ctx;
    ctx.save();
    const y0 = u.valToPos(0, 'y', true);
    ctx.strokeStyle = '#888'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(u.bbox.left, y0); ctx.lineTo(u.bbox.left + u.bbox.width, y0); ctx.stroke();
    for (let s = 1; s < u.series.length; s++) {
      if (!u.series[s].show) continue;
      ctx.strokeStyle = u.series[s]._stroke || u.series[s].stroke;
      if (typeof ctx.strokeStyle !== 'string') ctx.strokeStyle = COLORS[(s - 1) % 4];
      ctx.lineWidth = 2.5;
      const xs = u.data[0], ys = u.data[s];
      for (let k = 0; k < xs.length; k++) {
        if (ys[k] == null) continue;
        // Side by side where shapers share a time (every shaper has an impulse at t = 0).
        const x = u.valToPos(xs[k], 'x', true) + (s - (u.series.length) / 2) * 3 * devicePixelRatio;
        const y = u.valToPos(ys[k], 'y', true);
        ctx.beginPath(); ctx.moveTo(x, y0); ctx.lineTo(x, y); ctx.stroke();
        ctx.fillStyle = ctx.strokeStyle;
        ctx.beginPath(); ctx.arc(x, y, 3.5 * devicePixelRatio, 0, 2 * Math.PI); ctx.fill();
      }
    }
    ctx.restore();
  }
  function drawBands(kind) {
    return u => {
      const ctx = u.ctx;
      ctx.save();
      for (const b of overlay[kind]) {
        if (b.band) {
          const x1 = u.valToPos(b.band[0], 'x', true), x2 = u.valToPos(b.band[1], 'x', true);
          ctx.fillStyle = b.color + '22';
          ctx.fillRect(x1, u.bbox.top, x2 - x1, u.bbox.height);
        }
        if (b.vline != null) {
          const x = u.valToPos(b.vline, 'x', true);
          ctx.strokeStyle = '#555'; ctx.setLineDash([2, 3]); ctx.lineWidth = 1;
          ctx.beginPath(); ctx.moveTo(x, u.bbox.top); ctx.lineTo(x, u.bbox.top + u.bbox.height); ctx.stroke();
        }
        if (b.hline != null) {
          const y = u.valToPos(b.hline, 'y', true);
          ctx.strokeStyle = '#b3261e'; ctx.setLineDash([6, 4]); ctx.lineWidth = 1.2;
          ctx.beginPath(); ctx.moveTo(u.bbox.left, y); ctx.lineTo(u.bbox.left + u.bbox.width, y); ctx.stroke();
          ctx.setLineDash([]);
          ctx.fillStyle = '#b3261e'; ctx.font = `${11 * devicePixelRatio}px sans-serif`;
          ctx.fillText(b.label || '', u.bbox.left + 6, y - 4);
        }
      }
      ctx.restore();
    };
  }
  const plotStats = {};
  let freqHz = 1;     // the design frequency the ratio axis divides by (the chart is kept across modes)
  function renderPlots(m, lap = () => {}) {
    const msg = $('plot-msg');
    const items = rows.map((r, i) => ({r, i, res: shown(r)})).filter(x => x.res);
    const sig = items.map(x => x.i + ':' + x.r.spec).join('|');
    if (m.error || !items.length) {
      msg.textContent = m.error ? 'The plots wait for a valid mode: ' + m.error : 'No valid shaper to plot.';
      for (const [name, c] of Object.entries(charts)) { if (c) { c.u.destroy(); charts[name] = null; $('plot-' + name).textContent = ''; } }
      return;
    }
    const problems = [];
    const series = (label, i, extra = {}) => Object.assign({label, stroke: COLORS[i], width: 2}, extra);

    // Impulses: stems at each shaper's times (aligned on the union of times).
    const allT = [...new Set(items.flatMap(x => x.res.times))].sort((a, b) => a - b);
    const impData = [allT, ...items.map(x => allT.map(t => {
      const k = x.res.times.indexOf(t);
      return k < 0 ? null : x.res.amplitudes[k];
    }))];
    chart('impulses', sig, () => ({
      series: [{label: 't [s]'}, ...items.map(x => series(x.r.spec, x.i, {paths: () => null,
        points: {show: false}}))],
      axes: [{label: 'time [s]'}, {label: 'amplitude'}],
      scales: {x: {time: false, range: (u, lo, hi) => [Math.min(0, lo) - 0.05 * (hi - lo + 0.1), hi + 0.05 * (hi - lo + 0.1)]},
               y: {range: (u, lo, hi) => [Math.min(0, lo) - 0.1, Math.max(0, hi) + 0.1]}},
      hooks: {draw: [drawStems]},
    }), impData);
    plotStats.impulses = {series: items.length, points: allT.length};
    lap('impulses');

    // Sensitivity over frequency: V(f) in %, with each shaper's I(vtol) band and the vtol line.
    const N = 301, fmax = 2.5 * m.hz;
    const fs = Array.from({length: N}, (_, k) => (0.02 + k * (2.5 - 0.02) / (N - 1)) * m.hz);
    const freqY = items.map(x => {
      try { return handleOf(x.res).residual_vibration(fs, m.damping).map(v => 100 * v); }
      catch (e) { problems.push(`${x.r.spec}: ${errorText(e)}`); return fs.map(() => null); }
    });
    overlay.freq = [{vline: m.hz}];
    items.forEach(x => {
      const ins = x.res.insensitivity;
      if (ins && ins.width > 0) overlay.freq.push({band: [ins.lower_hz, Math.min(ins.upper_hz, fmax)], color: COLORS[x.i]});
    });
    const vtol = items[0].res.insensitivity ? items[0].res.insensitivity.vtol : 0.05;
    overlay.freq.push({hline: 100 * vtol, label: `Vtol ${+(100 * vtol).toFixed(3)} %`});
    freqHz = m.hz;
    chart('freq', sig, () => ({
      series: [{label: 'f [Hz]'}, ...items.map(x => series(x.r.spec, x.i))],
      // Bottom: the frequency; top: the same axis as the ratio to the design frequency f/f0 (ticks
      // at round ratios, placed at f0 times them), where the families' curves are the same at any f0.
      axes: [{label: 'frequency [Hz]'}, {label: 'V [%]'},
             {scale: 'x', side: 0, label: 'frequency ratio f / f₀', size: 40, grid: {show: false},
              splits: (u, ax, lo, hi) => {
                const out = [];
                for (let r = Math.ceil(lo / freqHz / 0.25) * 0.25; r * freqHz <= hi + 1e-12; r += 0.25) out.push(r * freqHz);
                return out;
              },
              values: (u, splits) => splits.map(v => { const r = v / freqHz; return Math.abs(r - Math.round(r * 2) / 2) < 1e-9 ? +r.toFixed(2) : ''; })}],
      scales: {x: {time: false}, y: {range: (u, lo, hi) => [0, Math.max(10, Math.min(110, hi * 1.05))]}},
      hooks: {draw: [drawBands('freq')]},
    }), [fs, ...freqY]);
    plotStats.freq = {series: items.length, x0: fs[0], x1: fs[N - 1], y_sum: freqY.flat().reduce((a, b) => a + (b || 0), 0),
                      ratio_axis: {f0_hz: m.hz, label: 'frequency ratio f / f₀'},
                      axes: charts.freq.u.axes.map(a => a.label || null)};

    // Sensitivity over damping at the design frequency.
    const zmax = Math.max(0.3, 2 * m.damping + 0.1);
    const zs = Array.from({length: 151}, (_, k) => k * zmax / 150);
    const dampY = items.map(x => {
      try { return handleOf(x.res).damping_sensitivity(m.hz, zs).map(v => 100 * v); }
      catch (e) { problems.push(`${x.r.spec}: ${errorText(e)}`); return zs.map(() => null); }
    });
    overlay.damping = [{vline: m.damping}, {hline: 100 * vtol, label: `Vtol ${+(100 * vtol).toFixed(3)} %`}];
    chart('damping', sig, () => ({
      series: [{label: 'ζ'}, ...items.map(x => series(x.r.spec, x.i))],
      axes: [{label: 'damping ζ'}, {label: 'V [%]'}],
      scales: {x: {time: false}, y: {range: (u, lo, hi) => [0, Math.max(10, Math.min(110, hi * 1.05))]}},
      hooks: {draw: [drawBands('damping')]},
    }), [zs, ...dampY]);
    plotStats.damping = {series: items.length, y_sum: dampY.flat().reduce((a, b) => a + (b || 0), 0)};
    lap('sensitivity');

    // The shaped trapezoid on the nonlinear crane.
    const vmax = number(state.vmax, 'trapezoid Vmax', {min: 0, minOpen: true, unit: 'm/s'});
    const ramp = number(state.ramp, 'ramp time', {min: 0, unit: 's'});
    const dist = number(state.dist, 'distance', {min: 0, minOpen: true, unit: 'm'});
    const bad = [vmax, ramp, dist].find(x => x.error);
    $('move-msg').textContent = bad ? bad.error : '';
    if (!bad) {
      const T = 1 / m.hz;
      const longest = Math.max(...items.map(x => x.res.duration));
      const end = ramp.value + dist.value / vmax.value + longest + 3 * T;
      const dt = Math.max(0.002, end / 800);
      const sims = [];
      for (const x of items) {
        try {
          sims.push({x, s: M.shaped_trapezoid(x.res, {max_velocity: vmax.value, ramp_time: ramp.value, distance: dist.value,
            cable_length_m: m.cable, damping: m.damping, end_time: end, dt})});
        } catch (e) { problems.push(`trapezoid, ${x.r.spec}: ${errorText(e)}`); }
      }
      if (sims.length) {
        const n = Math.min(...sims.map(s => s.s.t.length));
        const data = [sims[0].s.t.slice(0, n)];
        const ser = [{label: 't [s]'}];
        for (const {x, s} of sims) {
          data.push(s.trolley_x.slice(0, n), s.payload_x.slice(0, n));
          ser.push(series(`${x.r.spec} trolley`, x.i), series(`${x.r.spec} payload`, x.i, {dash: [6, 4], width: 1.5}));
        }
        chart('trap', sims.map(s => s.x.i + ':' + s.x.r.spec).join('|'), () => ({
          series: ser, axes: [{label: 'time [s]'}, {label: 'position [m]'}],
        }), data);
        plotStats.trap = {series: ser.length - 1, end_time: data[0][n - 1],
          final_payload: sims.map(s => s.s.payload_x[n - 1])};
      }
    }
    lap('trapezoid');
    msg.textContent = problems.join('\n');
  }

  // ---- export ----
  function cliCommand(spec) {
    const q = s => /^[\w@%+=:,./-]+$/.test(s) ? s : `'${s.replace(/'/g, `'\\''`)}'`;
    const flag = {frequency: '--frequency', period: '--period', cable: '--cable-length'}[state.by];
    let cmd = `inshape design ${q(spec.trim())} ${flag} ${q(String(state.value).trim())}`;
    if (Number(state.damping) !== 0) cmd += ` --damping ${q(String(state.damping).trim())}`;
    return cmd + ' --json';
  }
  function exportRow() {
    const i = Number(state.exp) || 0;
    return rows[i] ? rows[i] : rows[0];
  }
  // The crane page for a designed shaper: a zero-overtravel shaper (negative impulses, x+ = 0)
  // shapes the deceleration behind a ZV acceleration, as in the paper; any other both.
  const CRANE_CABLE = [1, 12];   // what the crane page takes (crane.js CABLE_MIN, CABLE_MAX)
  function driveLink(r, m) {
    if (!r || !r.result || m.error) return null;
    const zo = Math.abs(r.result.normalized_overtravel) < 1e-9 && r.result.amplitudes.some(a => a < 0);
    const spec = normalizeSpec(r.spec);
    const q = new URLSearchParams({preset: 'custom', accel: zo ? 'zv' : spec, decel: zo ? spec : '',
                                   cable: String(Number(m.cable.toPrecision(6))), zeta: String(m.damping)});
    const L = m.cable;
    const hint = L < CRANE_CABLE[0] || L > CRANE_CABLE[1]
      ? `this mode is a ${fixed(L, 3)} m pendulum: the crane page takes ${CRANE_CABLE[0]}-${CRANE_CABLE[1]} m and will say so` : '';
    return {href: 'crane.html?' + q.toString(), hint, zo};
  }
  function renderExport(m) {
    const r = exportRow();
    if (!r) return;
    $('export-spec').value = r.spec.trim();
    $('export-cli').value = cliCommand(r.spec);
    const ok = !!r.result;
    for (const id of ['dl-json', 'dl-csv', 'dl-c', 'dl-st']) $(id).disabled = !ok;
    const link = driveLink(r, m);
    const a = $('drive-link');
    a.hidden = !link;
    if (link) {
      a.href = link.href;
      a.textContent = `drive ${r.spec.trim()} on the crane ▸`;
      a.setAttribute('aria-label', `drive shaper ${Number(state.exp) + 1} (${r.spec.trim()}) on the crane`);
    }
    $('drive-hint').textContent = link ? link.hint : '';
  }
  function safeName(spec) { return spec.trim().replace(/[^\w.-]+/g, '_') || 'shaper'; }
  function exportDesign(kind) {
    const r = exportRow();
    if (!r || !r.result) { $('export-msg').textContent = 'nothing to export: the shaper has no valid design'; return; }
    $('export-msg').textContent = '';
    const res = r.result;
    if (kind === 'json') {
      download(safeName(r.spec) + '.json', JSON.stringify(res, null, 2) + '\n', 'application/json');
    } else {
      const lines = ['i,amplitude,time_s,t_over_tau'];
      res.amplitudes.forEach((a, k) => lines.push(`${k + 1},${a},${res.times[k]},${res.times[k] / res.period_s}`));
      download(safeName(r.spec) + '.csv', lines.join('\n') + '\n', 'text/csv');
    }
  }
  function exportFilter(format) {
    const r = exportRow();
    const msg = $('export-msg');
    const m = readMode();
    const ts = number($('export-ts').value, 'sample time', {min: 0, minOpen: true, unit: 's'});
    if (m.error || ts.error || !r || !r.result) { msg.textContent = m.error || ts.error || 'no valid design to export'; return; }
    const zo = Math.abs(r.result.normalized_overtravel) < 1e-9 && r.result.amplitudes.some(a => a < 0);
    const opts = {accel_spec: zo ? 'zv' : r.spec.trim(), mode: m.mode, sample_time_s: ts.value,
                  name: $('export-name').value.trim() || 'crane_filter'};
    if (zo) opts.decel_spec = r.spec.trim();
    try {
      const out = M.export_filter(format, opts);
      const files = $('export-files');
      files.textContent = '';
      for (const f of out.files) {
        const a = el('a', {href: URL.createObjectURL(new Blob([f.text], {type: 'text/plain'})), download: f.name, text: f.name});
        files.append(a);
      }
      msg.textContent = '';
      if (out.files.length === 1) files.querySelector('a').click();
    } catch (e) {
      msg.textContent = errorText(e);
    }
  }

  // ---- test hook ----
  function canvasHash(name) {
    const c = charts[name];
    if (!c) return null;
    const url = c.u.ctx.canvas.toDataURL();
    let h = 0;
    for (let k = 0; k < url.length; k++) h = (h * 31 + url.charCodeAt(k)) | 0;
    return h;
  }
  window.inshapeApp = {
    state() {
      const m = readMode();
      return JSON.parse(JSON.stringify({
        page: 'designer', version: M.version, inputs: {...state, shapers: state.shapers.slice()},
        mode: m.error ? null : m.mode, mode_error: m.error || null,
        // An input event already in `state` but not yet through update() (it runs in the next
        // animation frame) is pending work too: without it a test could read the old designs.
        pending: frameQueued || !!hashTimer || rows.some(r => r && r.pending),
        designs: rows.map(r => ({spec: r.spec, pending: r.pending, error: r.error, result: r.result})),
        plots: plotStats, plot_canvas: Object.fromEntries(Object.keys(charts).map(k => [k, canvasHash(k)])),
        render_count: renderCount, hash: location.hash, load: Inshape.loadStats,
      }));
    },
    // Input-to-page times of the last updates that followed an input (schedule() above).
    latency() { return JSON.parse(JSON.stringify(latencies)); },
    solver: () => ({worker: !!solver.worker, ready: solver.ready, solved: solver.solved, stale: solver.stale}),
    clearLatency() { latencies.length = 0; },
    copyLink: () => copyLink(),
  };

  // ---- start ----
  readHash();
  document.querySelector('.loading').remove();
  $('app').hidden = false;
  syncModeUI();
  buildShaperList();
  wireInputs();
  update();
  startSolver();
})().catch(e => Inshape.fatal(e));
