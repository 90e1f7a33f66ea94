// The page: reads the data, draws the map (or the list of curves), the filter and histogram,
// the selected curve, the run's settings; for a single fit its values and every curve.
// `window.adhfitReport` gives scripts (and the tests) the page's state.

const page = readPage();
const count = page.curves.verdict.length;
/** The curves' sketches, once inflated (`start`). */
let sketches = null;
const table = viridisTable(page.colours.viridis);
const $ = (id) => document.getElementById(id);

const state = {
  quantity: 0,
  log: false,
  show: { g: true, p: true, f: true },
  qualityMin: 0,
  qualityMax: 10,
  selected: -1,
};

const qualityColumn = page.quantities.find((q) => q.name === 'quality');

/** Whether the filter shows curve `i`: its verdict is ticked and its quality (0 if it has none) in range. */
function shown(i) {
  if (!state.show[page.curves.verdict[i]]) return false;
  const q = qualityColumn && qualityColumn.values[i] !== null ? qualityColumn.values[i] : 0;
  return q >= state.qualityMin - 1e-9 && q <= state.qualityMax + 1e-9;
}

/** What the map, the bar and the histogram draw now. */
function view() {
  const q = page.quantities[state.quantity];
  const scale = colourScale(q.values, shown, state.log);
  return { values: q.values, scale, shown, table, selected: state.selected };
}

/** The counts of each verdict. */
function verdictCounts() {
  const n = { g: 0, p: 0, f: 0 };
  for (const v of page.curves.verdict) n[v]++;
  return n;
}

/** One line on curve `i` for the screen reader and the status line. */
function describe(i) {
  const q = page.quantities[state.quantity];
  const g = page.grid;
  const at = g && g.column[i] !== null ? `column ${g.column[i]}, row ${g.row[i]}` : curveName(page, i);
  const v = formatQuantity(q.values[i], q.unit, 4);
  const hidden = shown(i) ? '' : ' (hidden by the filter)';
  return `Curve ${i + 1} at ${at}: ${q.label} ${v}, ${VERDICTS[page.curves.verdict[i]]}${hidden}.`;
}

let heatMap = null;
let panel = null;
const listButtons = [];

/** Redraws what depends on the quantity, the scale, the filter or the selection. */
function redraw() {
  if (page.kind === 'fit') return;
  const v = view();
  const q = page.quantities[state.quantity];
  if (heatMap) {
    heatMap.draw(v);
    heatMap.drawBar(v, q);
    $('map').setAttribute('aria-label', `Heat map of ${q.label}, ${page.grid.nx} by ${page.grid.ny} cells, ${heatMap.placed} curves`);
  }
  const note = $('scale-note');
  note.hidden = !v.scale.note;
  note.textContent = v.scale.note;
  $('histogram-summary').textContent = drawHistogram($('histogram'), v, q);
  let n = 0;
  for (let i = 0; i < count; i++) if (shown(i)) n++;
  $('shown').textContent = `Shown: ${n} of ${count} curves.`;
  $('shown').dataset.shown = String(n);
  listButtons.forEach((b, i) => {
    b.parentElement.hidden = !shown(i);
    b.setAttribute('aria-current', String(i === state.selected));
    b.lastChild.textContent = ` ${q.label} ${formatQuantity(q.values[i], q.unit, 4)}`;
  });
  if (state.selected >= 0) $('map-status').textContent = describe(state.selected);
}

/** Selects curve `i`: the panel shows it, the map marks it, the address names it. */
function select(i) {
  state.selected = i;
  panel.show(i);
  redraw();
  toHash();
}

/** The view in the address (`#row=N&quantity=NAME&scale=log`; N the map.csv row), so that a
 * link or a bookmark opens the same curve. */
function toHash() {
  const h = new URLSearchParams();
  if (state.selected >= 0) h.set('row', String(state.selected + 1));
  h.set('quantity', page.quantities[state.quantity].name);
  if (state.log) h.set('scale', 'log');
  history.replaceState(null, '', `#${h}`);
}

/** The view the address asks for, if any: the curve, the quantity, the scale. */
function fromHash() {
  const h = new URLSearchParams(location.hash.slice(1));
  const q = page.quantities.findIndex((c) => c.name === h.get('quantity'));
  if (q >= 0) {
    state.quantity = q;
    $('quantity').value = String(q);
  }
  if (h.get('scale') === 'log') {
    state.log = true;
    $('scale-log').checked = true;
  }
  const row = parseInt(h.get('row'), 10);
  return row >= 1 && row <= count ? row - 1 : -1;
}

/** The legend of the map's marks. */
function mapLegend() {
  const sw = (style) => el('span', { class: 'swatch', style });
  const hatch = `background: repeating-linear-gradient(135deg, ${page.colours.failed_hatch} 0 1.5px, ${page.colours.failed} 1.5px 5px)`;
  $('map-legend').replaceChildren(
    el('li', {}, sw(`background: radial-gradient(circle, ${page.colours.poor} 0 3px, #000 3px 4px, #3b528b 4px)`), 'poor (white dot)'),
    el('li', {}, sw(hatch), 'failed or no value (hatched)'),
    el('li', {}, sw('background: #ececee'), 'hidden by the filter'),
    el('li', {}, sw('background: #fff'), 'no curve'));
}

/** The quantity chooser, the scale and the filter's controls. */
function wireControls() {
  const sel = $('quantity');
  page.quantities.forEach((q, k) => {
    const unit = q.unit ? ` [${q.unit}]` : '';
    sel.append(el('option', { value: String(k), text: (q.label === q.name ? q.name : `${q.label}`) + unit }));
  });
  sel.addEventListener('change', () => {
    state.quantity = Number(sel.value);
    redraw();
    toHash();
  });
  for (const id of ['scale-linear', 'scale-log']) {
    $(id).addEventListener('change', () => {
      state.log = $('scale-log').checked;
      redraw();
      toHash();
    });
  }
  const counts = verdictCounts();
  for (const [letter, name] of [['g', 'good'], ['p', 'poor'], ['f', 'failed']]) {
    $(`count-${name}`).textContent = `(${counts[letter]})`;
    $(`show-${name}`).addEventListener('change', (ev) => {
      state.show[letter] = ev.target.checked;
      redraw();
    });
  }
  const quality = () => {
    const lo = parseFloat($('quality-min').value);
    const hi = parseFloat($('quality-max').value);
    state.qualityMin = isFinite(lo) ? lo : 0;
    state.qualityMax = isFinite(hi) ? hi : 10;
    redraw();
  };
  $('quality-min').addEventListener('input', quality);
  $('quality-max').addEventListener('input', quality);
  $('filter-reset').addEventListener('click', () => {
    for (const name of ['good', 'poor', 'failed']) $(`show-${name}`).checked = true;
    state.show = { g: true, p: true, f: true };
    $('quality-min').value = '0';
    $('quality-max').value = '10';
    quality();
  });
}

/** The list of the curves that have no cell on the map (every curve of a folder). */
function curveList(placed) {
  const items = [];
  for (let i = 0; i < count; i++) {
    if (placed(i)) continue;
    const b = el('button', { type: 'button' }, `${curveName(page, i)} · ${VERDICTS[page.curves.verdict[i]]} ·`, el('span', {}));
    b.addEventListener('click', () => select(i));
    listButtons[i] = b;
    items.push(el('li', {}, b));
  }
  if (!items.length) return;
  $('list-section').hidden = false;
  $('list-note').textContent = page.grid ? `${items.length} curves have no place on the map.` : 'The curves have no positions: a list instead of a map.';
  $('curve-list').replaceChildren(...items);
}

/** The page of a batch: map, filter, histogram and one curve at a time. */
function batchPage() {
  const placed = (i) => page.grid && page.grid.column[i] !== null;
  panel = new CurvePanel($('curves'), page, sketches);
  wireControls();
  $('filter-section').hidden = false;
  if (page.grid) {
    $('map-section').hidden = false;
    heatMap = new HeatMap($('map'), $('colour-bar'), page, select);
    mapLegend();
  } else {
    $('filter-section').before($('list-section'));
  }
  curveList(placed);
  const asked = fromHash();
  const first = [...Array(count).keys()].find(placed);
  if (count) select(asked >= 0 ? asked : first === undefined ? 0 : first);
}

/** The page of one fit: its values, then every curve. */
function fitPage() {
  const f = page.fit;
  $('fit-section').hidden = false;
  $('fit-verdict').replaceChildren(el('span', { class: `badge ${f.verdict}`, text: f.verdict }), `model ${f.model} · ${f.reason}`);
  const rows = f.parameters.map((p) => el('tr', { 'data-name': p.name },
    el('th', { scope: 'row', text: p.derived ? `${p.name} (derived)` : p.name }),
    el('td', { class: 'num value', text: formatQuantity(p.value, p.unit, 5) }),
    el('td', { class: 'num se', text: formatError(p.value, p.std_error, p.unit) })));
  $('fit-values').querySelector('tbody').replaceChildren(...rows);
  const notes = [];
  if (f.reasons.length) notes.push(el('h3', { text: 'Why the verdict is not good' }), el('ul', { class: 'reasons' }, ...f.reasons.map((r) => el('li', { text: r }))));
  if (f.warnings.length) notes.push(el('h3', { text: 'Warnings' }), el('ul', { class: 'warnings' }, ...f.warnings.map((w) => el('li', { text: w }))));
  $('fit-reasons').replaceChildren(...notes);
  for (let i = 0; i < count; i++) new CurvePanel($('curves'), page, sketches).show(i);
}

/** The header's summary and the settings. */
function header() {
  const n = verdictCounts();
  const curves = count === 1 ? '1 curve' : `${count} curves`;
  const what = page.kind === 'fit' ? `${curves} fitted${count > 1 ? ' jointly' : ''}` : `${curves}: ${n.g} good, ${n.p} poor, ${n.f} failed`;
  $('summary').textContent = `${what} · ${page.version}`;
  $('version').textContent = `Written by ${page.version}.`;
  const rows = page.settings.map((s) => el('tr', {}, el('td', { text: s.name }), el('td', { text: s.value })));
  rows.push(el('tr', {}, el('td', { text: 'version' }), el('td', { text: page.version })));
  $('settings').querySelector('tbody').replaceChildren(...rows);
}

/** Inflates the curves, then draws the page. */
async function start() {
  $('summary').textContent = `Unpacking ${count} curves…`;
  try {
    sketches = await Sketches.load(page.sketches, count);
  } catch (e) {
    $('summary').after(el('p', { class: 'error', text: `The curves could not be unpacked (${e}); this browser may lack DecompressionStream.` }));
    sketches = new Sketches(new Uint8Array(0), count);
  }
  header();
  if (page.kind === 'fit') fitPage();
  else batchPage();
  document.body.dataset.ready = 'true';
}

window.adhfitReport = {
  page,
  count,
  /** Curves with a cell on the map. */
  placed: () => (heatMap ? heatMap.placed : 0),
  /** The curve at grid cell (column, row), or −1. */
  curveAt: (c, r) => (heatMap ? heatMap.cellOf[r * page.grid.nx + c] : -1),
  /** The client coordinates of curve `i`'s cell centre. */
  centre: (i) => (heatMap ? heatMap.centre(i) : null),
  select,
  selected: () => state.selected,
  shown,
  shownCount: () => [...Array(count).keys()].filter(shown).length,
  state,
};
start();
