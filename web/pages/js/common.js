// Shared helpers for the two pages: loading the wasm module, number parsing with clear messages,
// downloads. Plain browser JavaScript, no framework, nothing fetched but the page's own files.
'use strict';

const Inshape = (() => {
  const COLORS = ['#1f6fd1', '#d1461f', '#1b8f5a', '#8a3fc7'];
  const GRAVITY = 9.80665;  // the library's kStandardGravity (inshape/mode.hpp)

  // Load the module built by `make web` (inshape.js + inshape.wasm next to the page).
  async function load() {
    if (typeof createInshape !== 'function') {
      throw new Error('inshape.js did not load: build the web app with `make web` and serve build/web ' +
                      '(python3 -m http.server -d build/web), do not open the source folder web/pages.');
    }
    return await createInshape();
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

  function fmt(v, digits) {
    if (v == null || !Number.isFinite(v)) return '—';
    return v.toFixed(digits);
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

  // Cable length of a pendulum with the given frequency (seed Section III: f = sqrt(g/L)/(2 pi)).
  function cableLengthFromHz(f, g = GRAVITY) { return g / Math.pow(2 * Math.PI * f, 2); }
  function hzFromCableLength(L, g = GRAVITY) { return Math.sqrt(g / L) / (2 * Math.PI); }

  return {COLORS, GRAVITY, load, fatal, number, errorText, download, fmt, el, cableLengthFromHz, hzFromCableLength};
})();
