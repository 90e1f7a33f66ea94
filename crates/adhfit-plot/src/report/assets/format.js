'use strict';
// Numbers as the SVG figures write them: an SI prefix chosen for the magnitude (lengths in
// nm, µm or mm; other units from f to T), a fixed count of significant digits.

const VALUE_PREFIXES = [
  ['a', 1e-18], ['f', 1e-15], ['p', 1e-12], ['n', 1e-9], ['µ', 1e-6], ['m', 1e-3],
  ['', 1], ['k', 1e3], ['M', 1e6], ['G', 1e9], ['T', 1e12],
];
const LENGTH_PREFIXES = [['n', 1e-9], ['µ', 1e-6], ['m', 1e-3], ['', 1]];

/** The prefix {symbol, factor} for values of magnitude `m` in `unit` (none if dimensionless). */
function prefixFor(m, unit) {
  if (!unit) return { symbol: '', factor: 1 };
  const table = unit === 'm' ? LENGTH_PREFIXES : VALUE_PREFIXES;
  if (!(m > 0) || !isFinite(m)) return unit === 'm'
    ? { symbol: 'µ', factor: 1e-6 } : { symbol: '', factor: 1 };
  let best = table[0];
  for (const p of table) {
    if (m >= p[1] * (1 - 5e-7)) best = p;
  }
  return { symbol: best[0], factor: best[1] };
}

/** `v` with `digits` significant digits, without an exponent where it is readable. */
function sig(v, digits) {
  if (v === null || v === undefined || !isFinite(v)) return '–';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e-4 && a < 1e7) {
    const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(a) + 1e-12));
    return v.toFixed(Math.min(decimals, 20));
  }
  return v.toExponential(digits - 1);
}

/** "12.346 kPa": `v` [unit] with its prefix and `digits` significant digits. */
function formatQuantity(v, unit, digits) {
  if (v === null || v === undefined || !isFinite(v)) return '–';
  const p = prefixFor(Math.abs(v), unit);
  const u = p.symbol + (unit || '');
  return u ? `${sig(v / p.factor, digits)} ${u}` : sig(v, digits);
}

/** The standard error `se` in the prefix of the value `v`, with two significant digits. */
function formatError(v, se, unit) {
  if (se === null || se === undefined || !isFinite(se)) return '';
  const p = prefixFor(Math.abs(v !== null && isFinite(v) && v !== 0 ? v : se), unit);
  const u = p.symbol + (unit || '');
  return `± ${sig(se / p.factor, 2)}${u ? ' ' + u : ''}`;
}

/** A quantity's name with its unit and prefix for axis labels: "E_star [kPa]". */
function axisLabel(label, symbol, unit) {
  const u = symbol + (unit || '');
  return u ? `${label} [${u}]` : label;
}

/** The verdict's word for its letter. */
const VERDICTS = { g: 'good', p: 'poor', f: 'failed' };
/** The optimiser's outcome for its letter. */
const STATUSES = { c: 'converged', n: 'not converged', f: 'failed' };

/** An element `tag` with the attributes `attrs` and the children (strings or nodes). */
function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children) {
    if (c !== null && c !== undefined) e.append(c);
  }
  return e;
}
