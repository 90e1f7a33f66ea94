// The heat map: a cell per curve on the map's grid (y upwards, as JPK Data Processing and the
// SVG heat maps draw it), coloured by the chosen quantity on a linear or logarithmic viridis
// scale, failed curves grey and hatched, poor ones under a white dot, curves the filter hides
// pale; the colour bar with its unit; the positions in µm on the axes. One canvas holds the
// cells; it takes the focus and moves the selection with the arrow keys.

/** The colour scale of `values` over the curves `shown` (a linear or a log range). */
function colourScale(values, shown, wantLog) {
  let lo = Infinity;
  let hi = -Infinity;
  let positive = true;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (!shown(i) || v === null || !isFinite(v)) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
    if (v <= 0) positive = false;
  }
  const empty = !(lo <= hi);
  const log = wantLog && positive && !empty;
  const note = wantLog && !log && !empty ? 'A log scale needs values above 0: drawn linear.' : '';
  if (empty) [lo, hi] = [0, 1];
  if (hi === lo) {
    const d = Math.abs(lo) > 0 ? Math.abs(lo) * 0.01 : 1;
    [lo, hi] = log ? [lo / 1.01, hi * 1.01] : [lo - d, hi + d];
  }
  const fraction = log
    ? (v) => (Math.log(v) - Math.log(lo)) / (Math.log(hi) - Math.log(lo))
    : (v) => (v - lo) / (hi - lo);
  return { lo, hi, log, note, empty, fraction };
}

/** The CSS colour of fraction `t` of the viridis table. */
function viridisAt(table, t) {
  const k = Math.round(Math.min(1, Math.max(0, isFinite(t) ? t : 0)) * 255);
  const [r, g, b] = table[k];
  return `rgb(${r},${g},${b})`;
}

/** Ticks of a colour scale: round values (linear) or 1, 2, 5 × decades (log). */
function scaleTicks(scale) {
  if (!scale.log) return niceTicks(scale.lo, scale.hi, 6).ticks;
  const out = [];
  const decades = Math.log10(scale.hi / scale.lo);
  const steps = decades > 3 ? [1] : decades > 1.2 ? [1, 2, 5] : [1, 1.5, 2, 3, 5, 7];
  for (let e = Math.floor(Math.log10(scale.lo)); e <= Math.ceil(Math.log10(scale.hi)); e++) {
    for (const m of steps) {
      const v = m * Math.pow(10, e);
      if (v >= scale.lo * (1 - 1e-9) && v <= scale.hi * (1 + 1e-9)) out.push(v);
    }
  }
  return out.length >= 2 ? out : [scale.lo, scale.hi];
}

class HeatMap {
  /** The map of `page` on `canvas` with its colour bar on `bar`; `select(i)` on a pick. */
  constructor(canvas, bar, page, select) {
    this.canvas = canvas;
    this.bar = bar;
    this.page = page;
    this.grid = page.grid;
    this.select = select;
    const g = this.grid;
    this.m = { l: 58, r: 10, t: 10, b: 44 };
    // The cells fill the section's width less the margins and the colour bar (at most 512 px).
    const room = (canvas.parentElement.clientWidth || 620) - this.m.l - this.m.r - 96 - 8;
    this.cell = Math.max(2, Math.min(40, Math.floor(Math.min(512, room) / Math.max(g.nx, g.ny))));
    this.cellOf = new Int32Array(g.nx * g.ny).fill(-1);
    this.placed = 0;
    for (let i = 0; i < g.column.length; i++) {
      const [c, r] = [g.column[i], g.row[i]];
      if (c === null || r === null || c >= g.nx || r >= g.ny) continue;
      if (this.cellOf[r * g.nx + c] < 0) this.placed++;
      this.cellOf[r * g.nx + c] = i;
    }
    this.hatch = this.makeHatch(page.colours);
    canvas.addEventListener('click', (ev) => {
      const i = this.hit(ev.clientX, ev.clientY);
      if (i >= 0) this.select(i);
    });
    canvas.addEventListener('mousemove', (ev) => {
      const i = this.hit(ev.clientX, ev.clientY);
      canvas.title = i >= 0 ? curveName(page, i) : '';
    });
    canvas.addEventListener('keydown', (ev) => this.key(ev));
  }

  /** The fill of a failed cell: grey with dark diagonals. */
  makeHatch(colours) {
    const dpr = window.devicePixelRatio || 1;
    const s = Math.max(4, Math.round(6 * dpr));
    const t = document.createElement('canvas');
    t.width = s;
    t.height = s;
    const c = t.getContext('2d');
    c.fillStyle = colours.failed;
    c.fillRect(0, 0, s, s);
    c.strokeStyle = colours.failed_hatch;
    c.lineWidth = Math.max(1, dpr);
    c.beginPath();
    c.moveTo(0, s);
    c.lineTo(s, 0);
    c.moveTo(-s / 2, s / 2);
    c.lineTo(s / 2, -s / 2);
    c.moveTo(s / 2, 3 * s / 2);
    c.lineTo(3 * s / 2, s / 2);
    c.stroke();
    return this.canvas.getContext('2d').createPattern(t, 'repeat');
  }

  /** Canvas x, y (CSS px) of the top left corner of cell (c, r). */
  corner(c, r) {
    return [this.m.l + c * this.cell, this.m.t + (this.grid.ny - 1 - r) * this.cell];
  }

  /** The curve under the client point (x, y), or −1. */
  hit(x, y) {
    const b = this.canvas.getBoundingClientRect();
    const c = Math.floor((x - b.left - this.m.l) / this.cell);
    const r = this.grid.ny - 1 - Math.floor((y - b.top - this.m.t) / this.cell);
    if (c < 0 || r < 0 || c >= this.grid.nx || r >= this.grid.ny) return -1;
    return this.cellOf[r * this.grid.nx + c];
  }

  /** The client coordinates of curve `i`'s cell centre, or null if it has no cell. */
  centre(i) {
    const [c, r] = [this.grid.column[i], this.grid.row[i]];
    if (c === null || r === null) return null;
    const b = this.canvas.getBoundingClientRect();
    const [x, y] = this.corner(c, r);
    return { x: b.left + x + this.cell / 2, y: b.top + y + this.cell / 2 };
  }

  /** Arrow keys: the next curve in that direction (empty cells skipped); Home, End. */
  key(ev) {
    const g = this.grid;
    const i = this.current;
    const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    let next = -1;
    if (ev.key === 'Home' || ev.key === 'End') {
      const order = ev.key === 'Home' ? [...this.cellOf] : [...this.cellOf].reverse();
      next = order.find((k) => k >= 0);
    } else if (moves[ev.key]) {
      const [dc, dr] = moves[ev.key];
      let [c, r] = i >= 0 && g.column[i] !== null ? [g.column[i], g.row[i]] : [-dc, -dr];
      for (;;) {
        c += dc;
        r += dr;
        if (c < 0 || r < 0 || c >= g.nx || r >= g.ny) break;
        if (this.cellOf[r * g.nx + c] >= 0) {
          next = this.cellOf[r * g.nx + c];
          break;
        }
      }
    } else {
      return;
    }
    ev.preventDefault();
    if (next !== undefined && next >= 0) this.select(next);
  }

  /** Draws the cells: `colour(i)` of each shown curve, the marks, the selection `current`. */
  draw(view) {
    const g = this.grid;
    const [w, h] = [this.m.l + g.nx * this.cell + this.m.r, this.m.t + g.ny * this.cell + this.m.b];
    const chart = new Chart(this.canvas, w, h, {});
    const c = chart.ctx;
    this.current = view.selected;
    c.fillStyle = '#fff';
    c.fillRect(this.m.l, this.m.t, g.nx * this.cell, g.ny * this.cell);
    const verdicts = this.page.curves.verdict;
    const poor = [];
    for (let r = 0; r < g.ny; r++) {
      for (let col = 0; col < g.nx; col++) {
        const i = this.cellOf[r * g.nx + col];
        if (i < 0) continue;
        const [x, y] = this.corner(col, r);
        const v = view.values[i];
        if (!view.shown(i)) c.fillStyle = '#ececee';
        else if (verdicts[i] === 'f' || v === null || !isFinite(v)) c.fillStyle = this.hatch;
        else c.fillStyle = viridisAt(view.table, view.scale.fraction(v));
        c.fillRect(x, y, this.cell, this.cell);
        if (view.shown(i) && verdicts[i] === 'p') poor.push([x, y]);
      }
    }
    const rad = Math.max(1, this.cell / 5);
    for (const [x, y] of poor) {
      c.beginPath();
      c.arc(x + this.cell / 2, y + this.cell / 2, rad, 0, 2 * Math.PI);
      c.fillStyle = this.page.colours.poor;
      c.fill();
      if (this.cell >= 6) {
        c.strokeStyle = '#000';
        c.lineWidth = 1;
        c.stroke();
      }
    }
    this.axes(chart);
    if (view.selected >= 0 && g.column[view.selected] !== null) {
      const [x, y] = this.corner(g.column[view.selected], g.row[view.selected]);
      const s = Math.max(this.cell, 6);
      const o = (s - this.cell) / 2;
      c.lineWidth = 2;
      c.strokeStyle = '#000';
      c.strokeRect(x - o - 1, y - o - 1, s + 2, s + 2);
      c.strokeStyle = '#fff';
      c.lineWidth = 1;
      c.strokeRect(x - o + 0.5, y - o + 0.5, s - 1, s - 1);
    }
  }

  /** The positions on the axes (cell centres, in µm or the prefix the span needs). */
  axes(chart) {
    const g = this.grid;
    const x = [g.x0_m - g.pitch_x_m / 2, g.x0_m + (g.nx - 0.5) * g.pitch_x_m];
    const y = [g.y0_m - g.pitch_y_m / 2, g.y0_m + (g.ny - 0.5) * g.pitch_y_m];
    chart.m = { l: this.m.l, r: chart.w - this.m.l - g.nx * this.cell, t: this.m.t, b: chart.h - this.m.t - g.ny * this.cell };
    chart.frame(x, y, 'm', 'm');
    const span = Math.max(Math.abs(x[1] - x[0]), Math.abs(y[1] - y[0]));
    chart.px = prefixFor(span, 'm');
    chart.py = chart.px;
    const c = chart.ctx;
    c.strokeStyle = '#555';
    c.lineWidth = 1;
    c.strokeRect(chart.m.l, chart.m.t, g.nx * this.cell, g.ny * this.cell);
    c.font = '11.5px system-ui, sans-serif';
    c.fillStyle = '#333';
    const tick = (ticks, place) => {
      const t = niceTicks(ticks[0] / chart.px.factor, ticks[1] / chart.px.factor, 5);
      tickLabels(t.ticks, t.step).forEach((label, k) => place(t.ticks[k] * chart.px.factor, label));
    };
    c.textAlign = 'center';
    c.textBaseline = 'top';
    tick(x, (v, label) => {
      const px = chart.cx(v);
      c.fillRect(px, chart.h - chart.m.b, 1, 4);
      c.fillText(label, px, chart.h - chart.m.b + 5);
    });
    c.textAlign = 'right';
    c.textBaseline = 'middle';
    tick(y, (v, label) => {
      const py = chart.cy(v);
      c.fillRect(chart.m.l - 4, py, 4, 1);
      c.fillText(label, chart.m.l - 6, py);
    });
    c.font = '12px system-ui, sans-serif';
    c.fillStyle = '#222';
    c.textAlign = 'center';
    c.textBaseline = 'bottom';
    c.fillText(`x [${chart.px.symbol}m]`, chart.m.l + (g.nx * this.cell) / 2, chart.h - 3);
    c.save();
    c.translate(13, chart.m.t + (g.ny * this.cell) / 2);
    c.rotate(-Math.PI / 2);
    c.textBaseline = 'middle';
    c.fillText(`y [${chart.py.symbol}m]`, 0, 0);
    c.restore();
  }

  /** The colour bar of `scale` for the quantity `q` (label, unit), as tall as the cells. */
  drawBar(view, q) {
    const g = this.grid;
    const h = this.m.t + g.ny * this.cell + this.m.b;
    const chart = new Chart(this.bar, 96, Math.max(h, 160), {});
    const c = chart.ctx;
    const top = this.m.t;
    const len = Math.max(h, 160) - this.m.t - this.m.b;
    const x0 = 8;
    for (let k = 0; k < len; k++) {
      c.fillStyle = viridisAt(view.table, 1 - k / Math.max(1, len - 1));
      c.fillRect(x0, top + k, 16, 1);
    }
    c.strokeStyle = '#555';
    c.strokeRect(x0, top, 16, len);
    const scale = view.scale;
    if (scale.empty) return;
    const p = prefixFor(Math.max(Math.abs(scale.lo), Math.abs(scale.hi)), q.unit);
    const ticks = scaleTicks(scale);
    const step = scale.log ? 0 : niceTicks(scale.lo, scale.hi, 6).step;
    c.font = '11.5px system-ui, sans-serif';
    c.fillStyle = '#333';
    c.textAlign = 'left';
    c.textBaseline = 'middle';
    for (const t of ticks) {
      const y = top + (1 - scale.fraction(t)) * len;
      c.fillRect(x0 + 16, y, 4, 1);
      const label = scale.log ? String(parseFloat(sig(t / p.factor, 3))) : tickLabels([t / p.factor], step / p.factor)[0];
      c.fillText(label, x0 + 23, y);
    }
    c.save();
    c.translate(90, top + len / 2);
    c.rotate(-Math.PI / 2);
    c.textAlign = 'center';
    c.font = '12px system-ui, sans-serif';
    c.fillStyle = '#222';
    c.fillText(axisLabel(q.label, p.symbol, q.unit) + (scale.log ? ', log' : ''), 0, 0);
    c.restore();
  }
}
