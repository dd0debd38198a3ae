// Experiment mode of the drive-the-crane page (issue 23, part 3): a person places the load over a
// target in a sequence of trials, each through one of the page's shaper presets in an order that is
// randomized per person and hidden from them; each trial is scored with the study's metrics and the
// whole experiment is offered as one JSON file (docs/web.md, "Experiment mode"). The question is the
// seed's: do zero-overtravel (ZO) shapers reduce the overshoot of *human-operated* systems (Vaughan &
// Singhose, Sections I and IV: a person stops the command when the load reaches the target, and a ZO
// deceleration ends where the unshaped command would)?
//
// This file holds what does not need the page: the shaper set, the seeded plan, the metrics and the
// file format (usable under node too), and the controller crane.js attaches in experiment mode.
// The metrics here are computed from the positions the page simulated; `inshape study --human`
// recomputes them in C++ from the recorded command alone, an independent implementation.
'use strict';

const InshapeExperiment = (() => {
  // The shapers of the study, as the page's presets pass them to the module (crane.js PRESETS; EI is
  // EI on both sides, as ZV is). In the file "none" is an unshaped side and "same" a single-mode
  // filter (the acceleration shaper shapes every change).
  const SHAPERS = [
    {label: 'unshaped', accel: 'unshaped', decel: ''},
    {label: 'ZV', accel: 'zv', decel: 'zv'},
    {label: 'EI', accel: 'ei', decel: 'ei'},
    {label: 'ZV/ZV-ZO', accel: 'zv', decel: 'zv-zo'},
    // SI-ZO with EI's own insensitivity 0.4 (V <= 5 % over +-20 %, seed Section IV-B), as the page's preset.
    {label: 'EI/SI-ZO', accel: 'ei', decel: 'si-zo:insensitivity=0.4'},
  ];
  function fileShaper(sh) {
    return {label: sh.label, accel: sh.accel === 'unshaped' ? 'none' : sh.accel,
            decel: sh.decel === '' ? 'same' : (sh.decel === 'unshaped' ? 'none' : sh.decel)};
  }

  const FORMAT = 'inshape-experiment', VERSION = 1;
  const TAIL_S = 10;        // each trial is scored on its command followed by this much zero command [s]
  const RESIDUAL_S = 2;     // residual sway: the largest |p - x| over the trial's last 2 s
  const MOVE_EPS = 1e-9;    // |v| above this is a moving command
  const START = [0, 12];    // the rail's two start positions [m]: trials run either way
  const PERSON = /^[A-Za-z0-9._-]{1,40}$/;

  // ---- a reproducible order: FNV-1a of the person id seeds mulberry32 ----
  function hash32(text) {
    let h = 0x811c9dc5;
    for (const ch of new TextEncoder().encode(String(text))) { h ^= ch; h = Math.imul(h, 0x01000193) >>> 0; }
    return h >>> 0;
  }
  function mulberry32(seed) {
    let a = seed >>> 0;
    return () => {
      a = (a + 0x6d2b79f5) >>> 0;
      let t = a;
      t = Math.imul(t ^ (t >>> 15), t | 1);
      t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
      return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
  }
  function shuffle(list, rand) {
    const a = list.slice();
    for (let i = a.length - 1; i > 0; i--) {
      const j = Math.floor(rand() * (i + 1));
      [a[i], a[j]] = [a[j], a[i]];
    }
    return a;
  }
  // Millimetre targets: a person sees the same number the file records.
  const mm = v => Math.round(v * 1000) / 1000;

  // The trials of one person: `practice` practice trials (a random shaper each), then blocks in
  // which every shaper runs once in a shuffled order to the same target (a paired comparison within
  // the block: same person, same target), cut to `trials`. Every draw comes from the seeded stream in
  // a fixed order, so the same id and settings give the same plan.
  function plan(person, o) {
    const rand = mulberry32(hash32('inshape-experiment:' + person));
    const target = () => {
      const d = o.dmin + (o.dmax - o.dmin) * rand();
      const from = rand() < 0.5 ? 0 : 1;
      const start = START[from];
      return {start_m: start, target_m: mm(from === 0 ? start + d : start - d)};
    };
    const out = [];
    for (let i = 0; i < o.practice; i++) {
      const t = target();
      out.push({practice: true, shaper: o.shapers[Math.floor(rand() * o.shapers.length)], ...t});
    }
    let n = 0;
    while (n < o.trials) {
      const t = target();
      for (const sh of shuffle(o.shapers, rand)) {
        if (n++ >= o.trials) break;
        out.push({practice: false, shaper: sh, ...t});
      }
    }
    return out;
  }

  // ---- the metrics (the study's definitions; docs/web.md "Experiment mode") ----
  // command: the recorded command (one per sample, from t = 0); x, p: trolley and payload positions
  // after each sample's step, for the command followed by TAIL_S of zero command (x.length >=
  // command.length); sample k is at t_k = k Ts.
  function score(command, x, p, o) {
    const N = x.length, ts = o.sample_time_s, target = o.target_m;
    const s = Math.sign(target - o.start_m) || 1;
    const cmd = k => (k < command.length ? command[k] : 0);
    // Placed: the first k from which, to the end, both are within the tolerance of the target, the
    // sway is settled and the command is zero.
    let k0 = N;
    for (let k = N - 1; k >= 0; k--) {
      const placed = Math.abs(p[k] - target) <= o.tolerance_m && Math.abs(x[k] - target) <= o.tolerance_m &&
                     Math.abs(p[k] - x[k]) <= o.settle_sway_m && Math.abs(cmd(k)) <= MOVE_EPS;
      if (!placed) break;
      k0 = k;
    }
    let overX = 0, overP = 0, dist = 0;
    for (let k = 0; k < N; k++) {
      overX = Math.max(overX, s * (x[k] - target));
      overP = Math.max(overP, s * (p[k] - target));
      if (k > 0) dist += Math.abs(x[k] - x[k - 1]);
    }
    let residual = 0;
    for (let k = Math.max(0, N - Math.round(RESIDUAL_S / ts)); k < N; k++) residual = Math.max(residual, Math.abs(p[k] - x[k]));
    return {
      time_to_place_s: k0 < N ? k0 * ts : null,
      overshoot_trolley_m: overX,
      overshoot_payload_m: overP,
      corrections: Math.max(0, moves(command) - 1),
      residual_sway_m: residual,
      distance_driven_m: dist,
      final_error_m: N ? s * (p[N - 1] - target) : null,
    };
  }
  // A move starts when the command leaves 0 and ends when it returns to 0.
  function moves(command) {
    let n = 0, moving = false;
    for (const v of command) {
      const m = Math.abs(v) > MOVE_EPS;
      if (m && !moving) n++;
      moving = m;
    }
    return n;
  }

  function fileOf(e) {
    return {
      format: FORMAT, version: VERSION, person: e.person, created: e.created,
      crane: {cable_length_m: e.crane.cable_length_m, damping_ratio: e.crane.damping_ratio, max_speed_mps: e.crane.max_speed_mps},
      filter: {sample_time_s: e.sample_time_s, policy: e.policy},
      tolerance_m: e.tolerance_m, settle_sway_m: e.settle_sway_m,
      trials: e.trials.map(t => ({trial: t.trial, practice: t.practice, shaper: fileShaper(t.shaper), start_m: t.start_m,
                                  target_m: t.target_m, command: Array.from(t.command), metrics: t.metrics})),
    };
  }

  // ---- settings from the query string (each with its range; a bad one is named on the intro) ----
  function settings(query) {
    const {number} = Inshape;
    const get = (key, def, name, range) => (query.has(key) ? number(query.get(key), name, range) : {value: def});
    let shapers = SHAPERS, error = null;
    if (query.has('shapers')) {
      const want = query.get('shapers').split(',').map(w => w.trim()).filter(Boolean);
      const bad = want.filter(w => !SHAPERS.some(sh => sh.label.toLowerCase() === w.toLowerCase()));
      if (bad.length || !want.length) {
        error = `shapers: unknown "${bad.join(', ')}" (a comma-separated list of ${SHAPERS.map(sh => sh.label).join(', ')})`;
      } else {
        shapers = SHAPERS.filter(sh => want.some(w => w.toLowerCase() === sh.label.toLowerCase()));
      }
    }
    const checks = {
      practice: get('practice', 3, 'practice trials', {min: 0, max: 20, integer: true}),
      trials: get('trials', 2 * shapers.length, 'trials', {min: 1, max: 200, integer: true}),
      limit: get('limit', 60, 'time limit', {min: 1, max: 600, unit: 's'}),
      hold: get('hold', 2, 'hold in place', {min: 0.1, max: 30, unit: 's'}),
      dmin: get('dmin', 2, 'shortest distance', {min: 0.2, max: 12, unit: 'm'}),
      dmax: get('dmax', 9, 'longest distance', {min: 0.2, max: 12, unit: 'm'}),
      tol: get('tol', 0.05, 'tolerance', {min: 0, minOpen: true, max: 1, unit: 'm'}),
      settle: get('settle', 0.05, 'settled sway', {min: 0, minOpen: true, max: 1, unit: 'm'}),
    };
    const bad = Object.values(checks).find(c => c.error);
    if (!error && bad) error = bad.error;
    const o = Object.fromEntries(Object.entries(checks).map(([k, c]) => [k, c.value]));
    if (!error && o.dmax < o.dmin) error = `longest distance: ${o.dmax} m is below the shortest, ${o.dmin} m`;
    const policy = (query.get('policy') || 'balanced').trim().toLowerCase();
    if (!error && policy !== 'balanced' && policy !== 'paper') error = `policy: unknown "${query.get('policy')}" (balanced or paper)`;
    return {...o, shapers, policy, error};
  }

  // ---- the controller (crane.js attaches it with its port in experiment mode) ----
  // port: {M, ts, baseParams(), startRun(p) -> true | error text, releaseInputs(), focusScene(), $(id)}
  function attach(port, query) {
    const $ = port.$;
    const o = settings(query);
    const ts = port.ts;
    let phase = 'intro';            // intro -> trial -> between -> trial ... -> finished
    let person = null, created = null, base = null, trials = [], done = [];
    let index = -1, cur = null, doneRequested = false, text = null, url = null, fileName = null;

    document.body.classList.add('experiment');
    $('exp-panel').hidden = false;
    $('exp-pad').hidden = false;
    const main = trialsOf => trialsOf.filter(t => !t.practice).length;
    $('exp-count').textContent = `${o.practice ? `${o.practice} practice trial${o.practice > 1 ? 's' : ''} and then ` : ''}${o.trials} trials`;
    $('exp-limit').textContent = String(o.limit);
    $('exp-hold').textContent = String(o.hold);
    if (query.has('person')) $('exp-person').value = query.get('person');
    const introError = msg => { $('exp-msg').textContent = msg; return false; };
    if (o.error) introError(o.error);

    function start() {
      if (o.error) return introError(o.error);
      const id = $('exp-person').value.trim();
      if (!PERSON.test(id)) return introError('person id: 1 to 40 letters, digits, "-", "_" or "." (a code, not a name)');
      if (!$('exp-consent').checked) return introError('consent: tick the box to take part');
      const b = port.baseParams();
      if (b.error) return introError(b.error);
      $('exp-msg').textContent = '';
      person = id; base = b; created = new Date().toISOString();
      trials = plan(person, o);
      $('exp-intro').hidden = true;
      next();
      return true;
    }

    function next() {
      if (phase === 'trial' || phase === 'finished') return false;
      index++;
      if (index >= trials.length) return finish();
      const t = trials[index];
      const p = {...base, accel: t.shaper.accel, decel: t.shaper.decel, target: t.target_m, tol: o.tol,
                 start: t.start_m, policy: o.policy, preset: 'experiment', experiment: true};
      const ok = port.startRun(p);
      if (ok !== true) { $('exp-msg').textContent = ok; return false; }
      cur = {trial: index + 1, practice: t.practice, shaper: t.shaper, start_m: t.start_m, target_m: t.target_m,
             command: [], x: [], p: [], recording: false, placedSince: null, ended: null};
      doneRequested = false;
      phase = 'trial';
      $('exp-between').hidden = true;
      $('exp-panel').hidden = true;  // the scene alone while driving (phones: nothing to scroll past)
      port.focusScene();
      return true;
    }

    // Called by crane.js before each step with the operator's command: the trial's clock starts
    // at the first sample the person moves, on a fresh filter and crane (nothing is stepped before).
    function stepping(raw) {
      if (phase !== 'trial') return false;
      if (!cur.recording && raw !== 0) cur.recording = true;
      return cur.recording;
    }

    // After each step: record the filter's input and the positions; end the trial when asked, when
    // placed and held still, or at the time limit.
    function afterStep(s) {
      cur.command.push(s.u);
      cur.x.push(s.cs.trolley_x);
      cur.p.push(s.cs.payload_x);
      const t = cur.command.length * ts;
      const x = s.cs.trolley_x, pl = s.cs.payload_x, target = cur.target_m;
      const still = s.raw === 0 && s.u === 0 && Math.abs(s.out.velocity) < 1e-12 &&
                    Math.abs(x - target) <= o.tol && Math.abs(pl - target) <= o.tol && Math.abs(pl - x) <= o.settle;
      if (!still) cur.placedSince = null;
      else if (cur.placedSince == null) cur.placedSince = t;
      if (doneRequested) end('done', s);
      else if (cur.placedSince != null && t - cur.placedSince >= o.hold - 1e-9) end('placed', s);
      else if (t >= o.limit - 1e-9) end('time limit', s);
    }

    // The trial is scored on its command and TAIL_S of zero command, run on at once, off screen.
    function end(why, s) {
      const n = Math.round(TAIL_S / ts);
      const x = cur.x, p = cur.p;
      for (let k = 0; k < n; k++) {
        const out = s.f.update(0);
        const st = s.c.step(out.velocity, ts);
        x.push(st.trolley_x + cur.start_m);
        p.push(st.payload_x + cur.start_m);
      }
      cur.ended = why;
      cur.metrics = score(cur.command, x, p, {sample_time_s: ts, start_m: cur.start_m, target_m: cur.target_m,
                                              tolerance_m: o.tol, settle_sway_m: o.settle});
      done.push(cur);
      phase = 'between';
      port.releaseInputs();
      const last = index + 1 >= trials.length;
      $('exp-between-title').textContent = `${label(cur)} done.`;
      $('exp-next').textContent = last ? 'Finish (Enter)' : 'Next trial (Enter)';
      $('exp-between').hidden = false;
      $('exp-panel').hidden = false;
      $('exp-next').focus();
    }

    // What the person sees of a trial: its place in the sequence, never its shaper.
    function label(t) {
      const before = trials.slice(0, t.trial);
      return t.practice ? `Practice ${before.filter(x => x.practice).length} of ${o.practice}`
                        : `Trial ${main(before)} of ${main(trials)}`;
    }

    function finish() {
      phase = 'finished';
      const file = fileOf({person, created, crane: {cable_length_m: base.cable, damping_ratio: base.zeta, max_speed_mps: base.vmax},
                           sample_time_s: ts, policy: o.policy, tolerance_m: o.tol, settle_sway_m: o.settle, trials: done});
      text = JSON.stringify(file);
      window.inshapeExperiment = text;
      url = URL.createObjectURL(new Blob([text], {type: 'application/json'}));
      fileName = `inshape-experiment-${person}-${created.slice(0, 10)}.json`;
      const a = $('exp-download');
      a.href = url;
      a.download = fileName;
      $('exp-between').hidden = true;
      $('exp-end').hidden = false;
      $('exp-size').textContent = `${Math.round(text.length / 1024)} KB`;
      a.focus();
      return true;
    }

    $('exp-start').addEventListener('click', start);
    $('exp-person').addEventListener('keydown', e => { if (e.key === 'Enter') start(); });
    $('exp-next').addEventListener('click', () => next());
    $('exp-done').addEventListener('click', () => requestDone());
    function requestDone() {
      if (phase === 'trial' && cur.recording) doneRequested = true;
    }
    window.addEventListener('beforeunload', e => {
      if (phase === 'trial' || phase === 'between') { e.preventDefault(); e.returnValue = ''; }
    });

    function status() {
      if (phase === 'intro') return '<b>Experiment:</b> enter your id and start.';
      if (phase === 'finished') return '<b>All trials done</b> — thank you. Download the results below.';
      const head = `<b>${label(cur)}</b>`;
      if (phase === 'between') return `${head} done — press Enter (or the button) for the next one.`;
      if (!cur.recording) return `${head}: bring the load over the green target and stop it there. Hold ◀ or ▶ to start (the clock starts when you move).`;
      const left = Math.max(0, o.limit - cur.command.length * ts);
      return `${head}: stop the load over the green target, then press Done (Enter). ${Math.ceil(left)} s left.`;
    }

    return {
      settings: o,
      running: () => phase === 'trial',
      stepping, afterStep, status, requestDone,
      // Enter: the next trial between trials, "done" during one.
      enter() { if (phase === 'between') next(); else requestDone(); },
      state() {
        return {phase, person, settings: {...o, shapers: o.shapers.map(sh => sh.label)}, index, trials: trials.length,
                plan: trials.map(t => ({practice: t.practice, shaper: t.shaper.label, start_m: t.start_m, target_m: t.target_m})),
                current: cur && {trial: cur.trial, practice: cur.practice, recording: cur.recording, samples: cur.command.length,
                                 start_m: cur.start_m, target_m: cur.target_m, ended: cur.ended},
                done: done.map(t => ({trial: t.trial, practice: t.practice, shaper: t.shaper.label, ended: t.ended,
                                      samples: t.command.length, metrics: t.metrics})),
                download: url ? {href: url, name: fileName, bytes: text.length} : null};
      },
      // The positions a finished trial was scored on (the tail included), for the browser test.
      trace(i) {
        const t = done[i];
        return t ? {command: t.command, x: t.x, p: t.p} : null;
      },
    };
  }

  return {SHAPERS, FORMAT, VERSION, TAIL_S, hash32, mulberry32, plan, score, moves, fileOf, fileShaper, settings, attach};
})();
if (typeof module === 'object' && module.exports) module.exports = InshapeExperiment;
