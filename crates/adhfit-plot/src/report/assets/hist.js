// The histogram of the chosen quantity over the curves the filter shows: bins of equal width
// on the colour scale (linear, or in log v on a log scale), each bar in the colour of its
// centre, the selected curve's value marked.

/** Counts of `values` of the shown curves in `bins` bins over the scale's range. */
function binCounts(view, bins) {
  const counts = new Array(bins).fill(0);
  let total = 0;
  for (let i = 0; i < view.values.length; i++) {
    const v = view.values[i];
    if (!view.shown(i) || v === null || !isFinite(v) || (view.scale.log && v <= 0)) continue;
    const k = Math.min(bins - 1, Math.max(0, Math.floor(view.scale.fraction(v) * bins)));
    counts[k]++;
    total++;
  }
  return { counts, total };
}

/** The median of the shown finite values. */
function shownMedian(view) {
  const v = [];
  for (let i = 0; i < view.values.length; i++) {
    if (view.shown(i) && view.values[i] !== null && isFinite(view.values[i])) v.push(view.values[i]);
  }
  if (!v.length) return null;
  v.sort((a, b) => a - b);
  return v.length % 2 ? v[(v.length - 1) / 2] : 0.5 * (v[v.length / 2 - 1] + v[v.length / 2]);
}

/** Draws the histogram on `canvas` for quantity `q`; returns its text summary. */
function drawHistogram(canvas, view, q) {
  const shownCount = view.values.filter((_, i) => view.shown(i)).length;
  const bins = Math.max(8, Math.min(48, Math.round(Math.sqrt(Math.max(1, shownCount)) * 1.2)));
  const { counts, total } = binCounts(view, bins);
  const chart = new Chart(canvas, 560, 210, { l: 56, b: 42, t: 12 });
  const top = Math.max(1, ...counts);
  // The x axis in the quantity's units (log: positions in log v, labelled in v).
  chart.frame([0, 1], [0, top * 1.08], '', '');
  const c = chart.ctx;
  counts.forEach((n, k) => {
    if (!n) return;
    const [x0, x1] = [chart.cx(k / bins), chart.cx((k + 1) / bins)];
    const y = chart.cy(n);
    c.fillStyle = viridisAt(view.table, (k + 0.5) / bins);
    c.fillRect(x0 + 0.5, y, Math.max(1, x1 - x0 - 1), chart.cy(0) - y);
  });
  const yt = niceTicks(0, top * 1.08, 4);
  c.font = '11.5px system-ui, sans-serif';
  c.fillStyle = '#333';
  c.textAlign = 'right';
  c.textBaseline = 'middle';
  yt.ticks.filter((t) => Number.isInteger(t)).forEach((t) => {
    c.fillText(String(t), chart.m.l - 5, chart.cy(t));
    c.fillRect(chart.m.l - 3, chart.cy(t), 3, 1);
  });
  const p = prefixFor(Math.max(Math.abs(view.scale.lo), Math.abs(view.scale.hi)), q.unit);
  c.textAlign = 'center';
  c.textBaseline = 'top';
  const step = view.scale.log ? 0 : niceTicks(view.scale.lo, view.scale.hi, 6).step;
  for (const t of scaleTicks(view.scale)) {
    const x = chart.cx(view.scale.fraction(t));
    const label = view.scale.log ? String(parseFloat(sig(t / p.factor, 3))) : tickLabels([t / p.factor], step / p.factor)[0];
    c.fillText(label, x, chart.h - chart.m.b + 4);
    c.fillRect(x, chart.h - chart.m.b, 1, 4);
  }
  c.strokeStyle = '#555';
  c.strokeRect(chart.m.l, chart.m.t, chart.w - chart.m.l - chart.m.r, chart.h - chart.m.t - chart.m.b);
  c.font = '12px system-ui, sans-serif';
  c.fillStyle = '#222';
  c.textBaseline = 'bottom';
  c.fillText(axisLabel(q.label, p.symbol, q.unit) + (view.scale.log ? ' (log scale)' : ''), (chart.m.l + chart.w - chart.m.r) / 2, chart.h - 2);
  c.save();
  c.translate(13, (chart.m.t + chart.h - chart.m.b) / 2);
  c.rotate(-Math.PI / 2);
  c.textBaseline = 'middle';
  c.fillText('curves', 0, 0);
  c.restore();
  const sel = view.selected >= 0 ? view.values[view.selected] : null;
  if (sel !== null && sel !== undefined && isFinite(sel) && !(view.scale.log && sel <= 0)) {
    chart.vline(Math.min(1, Math.max(0, view.scale.fraction(sel))), '#d0021b', 2, [5, 3]);
  }
  const med = shownMedian(view);
  const range = `${formatQuantity(view.scale.lo, q.unit, 3)} to ${formatQuantity(view.scale.hi, q.unit, 3)}`;
  return total
    ? `${total} values of ${q.label} from ${range}, median ${formatQuantity(med, q.unit, 4)}, in ${bins} bins; the dashed line is the selected curve.`
    : `No shown curve has a value of ${q.label}.`;
}
