// A small chart on a canvas: a frame in data units, axes with round ticks and SI-prefixed
// labels, lines, markers, shaded spans and a legend, drawn sharp on high-density screens.

/** About `n` round ticks covering [lo, hi]: {step, ticks}. */
function niceTicks(lo, hi, n) {
  if (!(hi > lo)) return { step: 1, ticks: [lo] };
  const raw = (hi - lo) / Math.max(1, n);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= raw * 0.999) || 10 * mag;
  const ticks = [];
  for (let t = Math.ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  }
  return { step, ticks };
}

/** The tick labels of `ticks` (already in prefixed units) with the decimals `step` needs
 * (2.5 one, 0.25 two). */
function tickLabels(ticks, step) {
  let decimals = 0;
  while (decimals < 12) {
    const scaled = step * Math.pow(10, decimals);
    if (Math.abs(scaled - Math.round(scaled)) <= 1e-6 * scaled) break;
    decimals++;
  }
  return ticks.map((t) => t.toFixed(decimals));
}

/** [lo, hi] of the finite values, padded by 5 % (never empty). */
function paddedRange(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (isFinite(v)) {
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (!(lo <= hi)) return [-1, 1];
  const pad = 0.05 * Math.max(hi - lo, 1e-12 * Math.max(Math.abs(lo), Math.abs(hi)), 1e-30);
  return [lo - pad, hi + pad];
}

class Chart {
  /** A chart of `width` × `height` CSS pixels on `canvas`. */
  constructor(canvas, width, height, margin) {
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    this.ctx = canvas.getContext('2d');
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.w = width;
    this.h = height;
    this.m = Object.assign({ l: 64, r: 14, t: 22, b: 40 }, margin || {});
    this.ctx.fillStyle = '#fff';
    this.ctx.fillRect(0, 0, width, height);
  }

  /** The data ranges [x0, x1], [y0, y1] in SI units and their axes' units. */
  frame(x, y, xUnit, yUnit) {
    this.x = x;
    this.y = y;
    this.px = prefixFor(Math.max(Math.abs(x[0]), Math.abs(x[1])), xUnit);
    this.py = prefixFor(Math.max(Math.abs(y[0]), Math.abs(y[1])), yUnit);
  }

  /** Canvas x of the data value `v`. */
  cx(v) {
    return this.m.l + ((v - this.x[0]) / (this.x[1] - this.x[0])) * (this.w - this.m.l - this.m.r);
  }

  /** Canvas y of the data value `v` (upwards). */
  cy(v) {
    return this.h - this.m.b - ((v - this.y[0]) / (this.y[1] - this.y[0])) * (this.h - this.m.t - this.m.b);
  }

  /** Restricts drawing to the plot area while `draw` runs. */
  clipped(draw) {
    const c = this.ctx;
    c.save();
    c.beginPath();
    c.rect(this.m.l, this.m.t, this.w - this.m.l - this.m.r, this.h - this.m.t - this.m.b);
    c.clip();
    draw(c);
    c.restore();
  }

  /** The frame, grid lines, ticks and the axis labels (each given without its unit). */
  axes(xLabel, yLabel, xUnit, yUnit, title) {
    const c = this.ctx;
    c.font = '11.5px system-ui, sans-serif';
    c.fillStyle = '#333';
    c.strokeStyle = '#e6e6ea';
    c.lineWidth = 1;
    const xt = niceTicks(this.x[0] / this.px.factor, this.x[1] / this.px.factor, 6);
    const yt = niceTicks(this.y[0] / this.py.factor, this.y[1] / this.py.factor, 5);
    const xl = tickLabels(xt.ticks, xt.step);
    const yl = tickLabels(yt.ticks, yt.step);
    c.textAlign = 'center';
    c.textBaseline = 'top';
    xt.ticks.forEach((t, k) => {
      const x = this.cx(t * this.px.factor);
      c.beginPath();
      c.moveTo(x, this.m.t);
      c.lineTo(x, this.h - this.m.b);
      c.stroke();
      c.fillText(xl[k], x, this.h - this.m.b + 4);
    });
    c.textAlign = 'right';
    c.textBaseline = 'middle';
    yt.ticks.forEach((t, k) => {
      const y = this.cy(t * this.py.factor);
      c.beginPath();
      c.moveTo(this.m.l, y);
      c.lineTo(this.w - this.m.r, y);
      c.stroke();
      c.fillText(yl[k], this.m.l - 5, y);
    });
    c.strokeStyle = '#555';
    c.strokeRect(this.m.l, this.m.t, this.w - this.m.l - this.m.r, this.h - this.m.t - this.m.b);
    c.font = '12px system-ui, sans-serif';
    c.fillStyle = '#222';
    if (xLabel) {
      c.textAlign = 'center';
      c.textBaseline = 'bottom';
      c.fillText(axisLabel(xLabel, this.px.symbol, xUnit), (this.m.l + this.w - this.m.r) / 2, this.h - 3);
    }
    if (yLabel) {
      c.save();
      c.translate(13, (this.m.t + this.h - this.m.b) / 2);
      c.rotate(-Math.PI / 2);
      c.textAlign = 'center';
      c.textBaseline = 'middle';
      c.fillText(axisLabel(yLabel, this.py.symbol, yUnit), 0, 0);
      c.restore();
    }
    if (title) {
      c.textAlign = 'left';
      c.textBaseline = 'top';
      c.font = '600 12.5px system-ui, sans-serif';
      c.fillText(title, this.m.l, 4);
    }
  }

  /** A polyline through points `idx` of the series `xs`, `ys`. */
  line(xs, ys, idx, colour, width, dash) {
    this.clipped((c) => {
      c.strokeStyle = colour;
      c.lineWidth = width;
      c.lineJoin = 'round';
      c.setLineDash(dash || []);
      c.beginPath();
      let open = false;
      for (const i of idx) {
        if (!isFinite(xs[i]) || !isFinite(ys[i])) {
          open = false;
          continue;
        }
        const [x, y] = [this.cx(xs[i]), this.cy(ys[i])];
        if (open) c.lineTo(x, y);
        else c.moveTo(x, y);
        open = true;
      }
      c.stroke();
    });
  }

  /** Round markers of radius `r` at points `idx`. */
  dots(xs, ys, idx, colour, r) {
    this.clipped((c) => {
      c.fillStyle = colour;
      for (const i of idx) {
        if (!isFinite(xs[i]) || !isFinite(ys[i])) continue;
        c.beginPath();
        c.arc(this.cx(xs[i]), this.cy(ys[i]), r, 0, 2 * Math.PI);
        c.fill();
      }
    });
  }

  /** A shaded band between the data values x = a and x = b. */
  band(a, b, fill, edge) {
    this.clipped((c) => {
      const [x0, x1] = [this.cx(Math.min(a, b)), this.cx(Math.max(a, b))];
      c.fillStyle = fill;
      c.fillRect(x0, this.m.t, x1 - x0, this.h - this.m.t - this.m.b);
      if (edge) {
        c.strokeStyle = edge;
        c.lineWidth = 1;
        c.strokeRect(x0, this.m.t, x1 - x0, this.h - this.m.t - this.m.b);
      }
    });
  }

  /** A vertical line at x = `v`. */
  vline(v, colour, width, dash) {
    this.clipped((c) => {
      c.strokeStyle = colour;
      c.lineWidth = width;
      c.setLineDash(dash || []);
      c.beginPath();
      c.moveTo(this.cx(v), this.m.t);
      c.lineTo(this.cx(v), this.h - this.m.b);
      c.stroke();
    });
  }

  /** A horizontal line at y = `v`. */
  hline(v, colour, width) {
    this.clipped((c) => {
      c.strokeStyle = colour;
      c.lineWidth = width;
      c.beginPath();
      c.moveTo(this.m.l, this.cy(v));
      c.lineTo(this.w - this.m.r, this.cy(v));
      c.stroke();
    });
  }

  /** A cross of half-size `s` px at (x, y). */
  cross(x, y, s, colour) {
    this.clipped((c) => {
      const [px, py] = [this.cx(x), this.cy(y)];
      c.strokeStyle = colour;
      c.lineWidth = 2;
      c.beginPath();
      c.moveTo(px - s, py - s);
      c.lineTo(px + s, py + s);
      c.moveTo(px - s, py + s);
      c.lineTo(px + s, py - s);
      c.stroke();
    });
  }

  /** A legend of items {label, colour, kind: 'line'|'dot'|'box'|'cross'} in the corner of
   * the plot that covers the fewest of the points (xs[i], ys[i]). */
  legend(items, xs, ys) {
    const c = this.ctx;
    c.font = '11.5px system-ui, sans-serif';
    const w = Math.max(...items.map((it) => c.measureText(it.label).width)) + 34;
    const h = items.length * 16 + 6;
    const [left, right] = [this.m.l + 6, this.w - this.m.r - w - 6];
    const [top, bottom] = [this.m.t + 6, this.h - this.m.b - h - 6];
    const covered = ([x0, y0]) => {
      let n = 0;
      for (let i = 0; i < xs.length; i++) {
        const [x, y] = [this.cx(xs[i]), this.cy(ys[i])];
        if (x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h) n++;
      }
      return n;
    };
    const corners = [[left, top], [right, top], [left, bottom], [right, bottom]];
    const [x, y] = corners.reduce((best, k) => (covered(k) < covered(best) ? k : best));
    c.fillStyle = 'rgba(255,255,255,0.88)';
    c.fillRect(x, y, w, h);
    c.strokeStyle = '#ccc';
    c.lineWidth = 1;
    c.strokeRect(x, y, w, h);
    items.forEach((it, k) => {
      const yy = y + 11 + 16 * k;
      c.strokeStyle = it.colour;
      c.fillStyle = it.colour;
      c.lineWidth = it.kind === 'line' ? 2 : 1;
      if (it.kind === 'line') {
        c.beginPath();
        c.moveTo(x + 6, yy);
        c.lineTo(x + 24, yy);
        c.stroke();
      } else if (it.kind === 'box') {
        c.fillRect(x + 8, yy - 5, 14, 10);
        c.strokeStyle = it.edge || '#999';
        c.strokeRect(x + 8, yy - 5, 14, 10);
      } else if (it.kind === 'cross') {
        c.lineWidth = 2;
        c.beginPath();
        c.moveTo(x + 11, yy - 4);
        c.lineTo(x + 19, yy + 4);
        c.moveTo(x + 11, yy + 4);
        c.lineTo(x + 19, yy - 4);
        c.stroke();
      } else {
        c.beginPath();
        c.arc(x + 15, yy, 3, 0, 2 * Math.PI);
        c.fill();
      }
      c.fillStyle = '#222';
      c.textAlign = 'left';
      c.textBaseline = 'middle';
      c.fillText(it.label, x + 30, yy);
    });
  }
}
