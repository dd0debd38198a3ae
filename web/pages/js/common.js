// Shared helpers for the two pages: loading the wasm module, number parsing with clear messages,
// downloads. Plain browser JavaScript, no framework, nothing fetched but the page's own files.
'use strict';

const Inshape = (() => {
  const COLORS = ['#1f6fd1', '#d1461f', '#1b8f5a', '#8a3fc7'];
  const GRAVITY = 9.80665;  // the library's kStandardGravity (inshape/mode.hpp)

  // Load the module built by `make web` (inshape.js + inshape.wasm next to the page). The .wasm is
  // fetched here, streamed, so the page can show how much has arrived (onProgress(loaded, total):
  // bytes as the network delivers them; total is the Content-Length, null when the server does not
  // say or when it sends the file compressed, since then the header counts other bytes).
  async function load(onProgress) {
    if (typeof createInshape !== 'function') {
      throw new Error('inshape.js did not load: build the web app with `make web` and serve build/web ' +
                      '(python3 -m http.server -d build/web), do not open the source folder web/pages.');
    }
    if (typeof fetch !== 'function' || typeof ReadableStream === 'undefined' || location.protocol === 'file:') {
      return await createInshape();
    }
    const t0 = performance.now();
    const res = await fetch('inshape.wasm');
    if (!res.ok) throw new Error(`inshape.wasm: HTTP ${res.status} (serve build/web, built by \`make web\`)`);
    const encoded = /gzip|br|deflate/.test(res.headers.get('Content-Encoding') || '');
    const total = encoded ? null : Number(res.headers.get('Content-Length')) || null;
    const reader = res.body.getReader();
    const chunks = [];
    let loaded = 0;
    for (;;) {
      const {done, value} = await reader.read();
      if (done) break;
      chunks.push(value);
      loaded += value.length;
      if (onProgress) onProgress(loaded, total);
    }
    const bytes = new Uint8Array(loaded);
    let at = 0;
    for (const c of chunks) { bytes.set(c, at); at += c.length; }
    loadStats.wasm_bytes = loaded;
    loadStats.download_ms = performance.now() - t0;
    const M = await createInshape({
      instantiateWasm(imports, done) {
        WebAssembly.instantiate(bytes, imports).then(r => done(r.instance, r.module),
                                                     e => fatal(new Error('inshape.wasm: ' + e.message)));
        return {};
      },
    });
    loadStats.ready_ms = performance.now() - t0;
    return M;
  }
  const loadStats = {wasm_bytes: null, download_ms: null, ready_ms: null};

  // The loading line of a page: "Loading the inshape module… 312 of 540 KB" and a progress bar.
  function showProgress(loaded, total) {
    const box = document.querySelector('.loading');
    if (!box) return;
    let bar = box.querySelector('progress');
    if (!bar) {
      box.textContent = '';
      box.append(el('div', {class: 'what', text: 'Loading the inshape module…'}),
                 bar = el('progress', {max: '1', 'aria-label': 'loading progress'}), el('div', {class: 'amount hint'}));
    }
    const kb = n => Math.round(n / 1024);
    if (total) { bar.max = total; bar.value = Math.min(loaded, total); }
    else bar.removeAttribute('value');
    box.querySelector('.amount').textContent = total ? `${kb(loaded)} of ${kb(total)} KB` : `${kb(loaded)} KB`;
  }

  // A page-wide message instead of a blank page when the module or the page cannot start.
  function fatal(err) {
    const box = document.getElementById('fatal') || document.body.appendChild(document.createElement('div'));
    box.id = 'fatal';
    box.className = 'panel';
    box.innerHTML = '<h2>The page could not start</h2><div class="msg"></div>';
    box.querySelector('.msg').textContent = String(err && err.message ? err.message : err);
    const loading = document.querySelector('.loading');
    if (loading) loading.remove();
  }

  // Parse a numeric input. Returns {value} or {error} naming the input and the allowed range.
  function number(text, name, {min = -Infinity, max = Infinity, minOpen = false, maxOpen = false,
                               integer = false, unit = ''} = {}) {
    const t = String(text == null ? '' : text).trim();
    const u = unit ? ' ' + unit : '';
    const range = () => {
      if (max === Infinity && min === -Infinity) return 'any number';
      if (max === Infinity) return `${minOpen ? '>' : '>='} ${min}${u}`;
      if (min === -Infinity) return `${maxOpen ? '<' : '<='} ${max}${u}`;
      return `${minOpen ? '(' : '['}${min}, ${max}${maxOpen ? ')' : ']'}${u}`;
    };
    if (t === '') return {error: `${name}: enter a number (${range()})`};
    const v = Number(t);
    if (!Number.isFinite(v)) return {error: `${name}: "${t}" is not a number (${range()})`};
    if (integer && !Number.isInteger(v)) return {error: `${name}: ${t} is not an integer`};
    if (v < min || (minOpen && v === min) || v > max || (maxOpen && v === max)) {
      return {error: `${name}: ${t} is out of range (${range()})`};
    }
    return {value: v};
  }

  function errorText(e) {
    if (e && typeof e === 'object' && 'message' in e) return String(e.message);
    if (typeof e === 'number') return 'internal error (wasm exception ' + e + ')';
    return String(e);
  }

  function download(name, text, type = 'text/plain') {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], {type}));
    a.download = name;
    document.body.appendChild(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 0);
  }

  // toFixed without negative zeros: -1e-17 is "0.0000", not "-0.0000".
  function fixed(v, digits) {
    if (typeof v !== 'number' || !Number.isFinite(v)) return '—';
    const s = v.toFixed(digits);
    return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s;
  }
  function fmt(v, digits) {
    if (v == null || !Number.isFinite(v)) return '—';
    return fixed(v, digits);
  }

  // Shaper names are case-insensitive ("ZV", "Zv-Zo:insensitivity=0.3"): the library's vocabulary is
  // lower case, so the name part (before ':') is lowered; keys and values are passed as typed.
  function normalizeSpec(spec) {
    const s = String(spec == null ? '' : spec).trim();
    if (s.startsWith('@')) return s;
    const colon = s.indexOf(':');
    return colon < 0 ? s.toLowerCase() : s.slice(0, colon).trim().toLowerCase() + s.slice(colon);
  }

  // Copy text to the clipboard: the async Clipboard API where the page may use it (a secure
  // context), else a selected textarea and execCommand('copy'). Resolves to true when copied, false
  // when neither worked (the caller then shows the text to copy by hand).
  async function copyText(text) {
    if (navigator.clipboard && window.isSecureContext) {
      try { await navigator.clipboard.writeText(text); return true; } catch (e) { /* fall back */ }
    }
    const ta = el('textarea', {readonly: true, 'aria-hidden': 'true'});
    ta.value = text;
    ta.style.cssText = 'position:fixed;top:0;left:0;width:1px;height:1px;opacity:0';
    document.body.append(ta);
    ta.select();
    let ok = false;
    try { ok = document.execCommand('copy'); } catch (e) { ok = false; }
    ta.remove();
    return ok;
  }

  function el(tag, attrs = {}, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
    }
    for (const c of children) if (c != null) e.append(c);
    return e;
  }

  // A "copy link" button: copies url(), says "copied" for a while; where no clipboard works, shows
  // the link selected in a box to copy by hand. Returns the function the click runs (for tests).
  function wireCopyLink(button, msg, url) {
    let timer = null;
    const run = async () => {
      const text = url();
      const ok = await copyText(text);
      let box = document.getElementById(button.id + '-fallback');
      if (ok) {
        if (box) box.remove();
        msg.textContent = 'copied';
        msg.dataset.copied = text;
      } else {
        msg.textContent = 'the clipboard is not available here: copy the link below by hand';
        if (!box) {
          box = el('input', {type: 'text', readonly: true, id: button.id + '-fallback', class: 'copy-fallback mono',
                             'aria-label': 'link to copy'});
          msg.after(box);
        }
        box.value = text;
        box.focus();
        box.select();
      }
      clearTimeout(timer);
      timer = setTimeout(() => { if (msg.textContent === 'copied') msg.textContent = ''; }, 2500);
      return ok;
    };
    button.addEventListener('click', run);
    return run;
  }

  // Cable length of a pendulum with the given frequency (seed Section III: f = sqrt(g/L)/(2 pi)).
  function cableLengthFromHz(f, g = GRAVITY) { return g / Math.pow(2 * Math.PI * f, 2); }
  function hzFromCableLength(L, g = GRAVITY) { return Math.sqrt(g / L) / (2 * Math.PI); }

  return {COLORS, GRAVITY, load, loadStats, showProgress, fatal, fixed, normalizeSpec, copyText, wireCopyLink, number, errorText, download, fmt, el, cableLengthFromHz, hzFromCableLength};
})();
