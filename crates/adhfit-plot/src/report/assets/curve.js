// A curve's panel: where it is and its row in map.csv, its verdict, the three panels of the
// SVG figure (data and model zoomed on the contact region with the contact point, the
// fitting range and the model's pull-off; the residuals; the whole curve with the zoom
// window), its values with errors, the reasons of its verdict and its warnings.

/** The runs of consecutive points of [a, b) all inside or all outside the fit. */
function fitRuns(inFit, a, b) {
  const runs = [];
  let s = a;
  while (s < b) {
    let e = s;
    while (e < b && inFit[e] === inFit[s]) e++;
    runs.push({ from: s, to: e, fit: inFit[s] === 1 });
    s = e;
  }
  return runs;
}

/** The indices [from, to) plus the next point, so that runs join without a gap. */
function runIndices(run, end) {
  const idx = [];
  for (let i = run.from; i < Math.min(run.to + 1, end); i++) idx.push(i);
  return idx;
}

class CurvePanel {
  /** A panel for the curves of `page` in `container`. */
  constructor(container, page, sketches) {
    this.page = page;
    this.sketches = sketches;
    this.root = el('section', { class: 'curve', 'aria-live': 'polite', 'aria-atomic': 'false' });
    this.heading = el('h2', {});
    this.where = el('p', { class: 'where' });
    this.verdict = el('p', { class: 'verdict' });
    this.plots = el('div', { class: 'plots' });
    this.values = el('table', { class: 'values' });
    this.notes = el('div', {});
    this.root.append(this.heading, this.where, this.verdict, this.plots, this.values, this.notes);
    container.append(this.root);
  }

  /** Shows curve `i`. */
  show(i) {
    const page = this.page;
    const c = page.curves;
    const v = c.verdict[i];
    this.root.dataset.curve = String(i);
    this.root.dataset.verdict = VERDICTS[v];
    this.heading.textContent = page.kind === 'fit' ? curveName(page, i) : `Curve ${i + 1} of ${c.verdict.length}: ${curveName(page, i)}`;
    this.where.replaceChildren(...this.place(i));
    const quality = page.quantities.find((q) => q.name === 'quality');
    const model = c.model[i] === null ? null : c.models[c.model[i]];
    const parts = c.status[i] === 'f' ? ['not read or not fitted'] : [STATUSES[c.status[i]]];
    if (model) parts.push(`model ${model}`);
    if (quality && quality.values[i] !== null) parts.push(`quality ${sig(quality.values[i], 2)} / 10`);
    this.verdict.replaceChildren(el('span', { class: `badge ${VERDICTS[v]}`, text: VERDICTS[v] }), parts.join(' · '));
    this.drawPlots(i);
    this.fillValues(i);
    this.notes.replaceChildren(...this.reasons(c.reasons[i], c.warnings[i], v));
  }

  /** The curve's place: index in its file, position, grid cell and its row in map.csv. */
  place(i) {
    const page = this.page;
    const out = [];
    const bits = [];
    if (page.kind !== 'fit') bits.push(`index ${page.curves.index[i]} in its file`);
    const [x, y] = [page.curves.x_m[i], page.curves.y_m[i]];
    const g = page.grid;
    if (x !== null && y !== null) {
      // Both in the prefix of the map's axes (or of the larger of the two).
      const span = g ? Math.max(g.nx * g.pitch_x_m, g.ny * g.pitch_y_m) : Math.max(Math.abs(x), Math.abs(y));
      const p = prefixFor(span, 'm');
      bits.push(`x = ${(x / p.factor).toFixed(3)} ${p.symbol}m, y = ${(y / p.factor).toFixed(3)} ${p.symbol}m`);
    }
    if (g && g.column[i] !== null) bits.push(`grid column ${g.column[i]}, row ${g.row[i]}`);
    out.push(bits.join(' · '));
    if (page.map_csv) {
      out.push(' · ');
      const link = el('a', { href: page.map_csv, text: page.map_csv, class: 'csv-link' });
      out.push(link, el('span', { class: 'csv-row', 'data-row': String(i + 1), text: ` row ${i + 1} (line ${i + 2})` }));
    }
    return out;
  }

  /** The zoom, residual and whole-curve panels, or why there is no curve to draw. */
  drawPlots(i) {
    const s = this.sketches.get(i);
    if (!s) {
      this.plots.replaceChildren(el('p', { class: 'nocurve', text: 'No fitted curve to draw: the curve could not be read or fitted (see the reasons below).' }));
      return;
    }
    const canvases = [0, 1, 2].map((k) => el('canvas', { role: 'img', 'aria-label': ['Data and model around the contact point', 'Residuals, model minus data', 'The whole curve'][k] }));
    this.plots.replaceChildren(...canvases);
    const style = getComputedStyle(this.root);
    const inner = this.root.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight);
    const width = Math.min(620, Math.max(360, inner || 600));
    const col = this.page.colours;
    const segs = [
      { from: 0, to: s.retractStart, light: col.approach_data, colour: col.approach, name: 'approach' },
      { from: s.retractStart, to: s.n, light: col.retract_data, colour: col.retract, name: 'retract' },
    ].filter((g) => g.to > g.from);
    const inZoom = (k) => s.x[k] >= s.zoom[0] && s.x[k] <= s.zoom[1];
    const all = [...Array(s.n).keys()];
    const zoomed = all.filter(inZoom);
    const residual = Float64Array.from(all, (k) => s.model[k] - s.data[k]);
    // Zoom: data and model.
    const z = new Chart(canvases[0], width, 290, {});
    const modelSegs = segs.filter((g) => s.inFit.subarray(g.from, g.to).some((f) => f));
    const ys = zoomed.map((k) => s.data[k]).concat(zoomed.filter((k) => modelSegs.some((g) => k >= g.from && k < g.to)).map((k) => s.model[k]));
    z.frame(s.zoom, paddedRange(ys), 'm', 'N');
    z.axes('', 'force', 'm', 'N', 'Contact region');
    if (s.fitted) z.band(s.fitted[0], s.fitted[1], col.fitted);
    this.measured(z, s, segs, s.data, (g) => g.light);
    for (const g of modelSegs) z.line(s.x, s.model, runIndices({ from: g.from, to: g.to }, g.to), g.colour, 2);
    z.vline(0, col.contact, 1.5, [6, 4]);
    const legend = modelSegs.map((g) => ({ label: `data, ${g.name}`, colour: g.light, kind: 'line' }));
    if (s.inFit.some((f) => !f)) legend.push({ label: 'outside the fitting range', colour: col.outside, kind: 'line' });
    legend.push(...modelSegs.map((g) => ({ label: `model, ${g.name}`, colour: g.colour, kind: 'line' })));
    legend.push({ label: 'contact point', colour: col.contact, kind: 'line' });
    if (s.fitted) legend.push({ label: 'fitted overlap range', colour: col.fitted, kind: 'box' });
    if (s.pullOff) {
      z.cross(s.x[s.pullOff.at], s.model[s.pullOff.at], 5, '#000');
      legend.push({ label: `model pull-off F_A = ${formatQuantity(s.pullOff.force, 'N', 3)}`, colour: '#000', kind: 'cross' });
    }
    const shownX = [...zoomed, ...zoomed].map((k) => s.x[k]);
    const shownY = [...zoomed.map((k) => s.data[k]), ...zoomed.map((k) => s.model[k])];
    z.legend(legend, shownX, shownY);
    // Residuals over the zoom (the axis spans the fitted points' residuals).
    const r = new Chart(canvases[1], width, 150, { t: 12 });
    const fitRes = zoomed.filter((k) => s.inFit[k]).map((k) => residual[k]);
    r.frame(s.zoom, paddedRange(fitRes.length ? fitRes : zoomed.map((k) => residual[k])), 'm', 'N');
    r.axes('overlap h − c (c: the fitted contact point)', 'residual', 'm', 'N', '');
    r.hline(0, 'rgba(0,0,0,0.5)', 1);
    this.measured(r, s, segs, residual, (g) => g.colour);
    r.vline(0, col.contact, 1.5, [6, 4]);
    // The whole curve, where the zoom leaves some of it out.
    const xr = paddedRange(s.x);
    if (s.zoom[1] - s.zoom[0] >= 0.95 * (xr[1] - xr[0])) {
      canvases[2].remove();
      return;
    }
    const w = new Chart(canvases[2], width, 200, { t: 22 });
    w.frame(xr, paddedRange([...s.data, ...s.model]), 'm', 'N');
    w.axes('overlap h − c (c: the fitted contact point)', 'force', 'm', 'N', 'Whole curve');
    w.band(s.zoom[0], s.zoom[1], col.window, col.window_edge);
    this.measured(w, s, segs, s.data, (g) => g.light);
    for (const g of modelSegs) w.line(s.x, s.model, runIndices({ from: g.from, to: g.to }, g.to), g.colour, 1.2);
    w.vline(0, col.contact, 1.2, [6, 4]);
  }

  /** The series `y` of every segment: points outside the fit grey, those inside coloured. */
  measured(chart, s, segs, y, colour) {
    for (const pass of [false, true]) {
      for (const g of segs) {
        for (const run of fitRuns(s.inFit, g.from, g.to).filter((r) => r.fit === pass)) {
          const idx = runIndices(run, g.to);
          const c = pass ? colour(g) : this.page.colours.outside;
          if (idx.length === 1) chart.dots(s.x, y, idx, c, 1.8);
          else chart.line(s.x, y, idx, c, 1.2);
        }
      }
    }
  }

  /** The values table of curve `i`: every quantity with its error. */
  fillValues(i) {
    const rows = this.page.quantities.map((q) => {
      const v = q.values[i];
      const e = q.errors ? q.errors[i] : null;
      return el('tr', { 'data-name': q.name },
        el('th', { scope: 'row', text: q.label }),
        el('td', { class: 'num value', text: formatQuantity(v, q.unit, q.name === 'quality' ? 2 : 5) }),
        el('td', { class: 'num se', text: formatError(v, e, q.unit) }));
    });
    this.values.replaceChildren(
      el('caption', { text: this.page.map_csv ? `Values of this curve (as in ${this.page.map_csv})` : 'Values of this curve' }),
      el('thead', {}, el('tr', {}, el('th', { scope: 'col', text: 'quantity' }), el('th', { scope: 'col', text: 'value' }), el('th', { scope: 'col', text: 'standard error' }))),
      el('tbody', {}, ...rows));
  }

  /** The lists of reasons (verdict `v`) and warnings. */
  reasons(reasons, warnings, v) {
    const out = [];
    if (reasons.length) {
      out.push(el('h3', { text: v === 'f' ? 'Why it failed' : 'Why it is poor' }));
      out.push(el('ul', { class: 'reasons' }, ...reasons.map((r) => el('li', { text: r }))));
    }
    if (warnings.length) {
      out.push(el('h3', { text: 'Warnings' }));
      out.push(el('ul', { class: 'warnings' }, ...warnings.map((w) => el('li', { text: w }))));
    }
    if (!reasons.length && !warnings.length && this.page.kind !== 'fit') out.push(el('p', { class: 'note', text: 'No reasons or warnings: the fit is good.' }));
    return out;
  }
}
