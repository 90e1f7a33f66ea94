// The page's data: the JSON the report embeds (`report::page::Page`) and its curves, packed
// as `report::encode` writes them (16-bit codes per curve, deflated, base64), inflated once
// when the page opens and decoded one curve at a time when it is shown.

/** The embedded page. */
function readPage() {
  return JSON.parse(document.getElementById('adhfit-data').textContent);
}

/** The bytes of a base64 string. */
function fromBase64(s) {
  const bin = atob(s);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

/** The bytes of the zlib stream `bytes`, inflated by the browser. */
async function inflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/** The sketches of `count` curves, from the packed string `b64` (see `load`). */
class Sketches {
  /** The sketches of `count` curves packed in `b64`. */
  static async load(b64, count) {
    return new Sketches(await inflate(fromBase64(b64)), count);
  }

  constructor(bytes, count) {
    this.bytes = bytes;
    this.view = new DataView(this.bytes.buffer);
    this.offsets = new Int32Array(count).fill(-1);
    let o = 0;
    for (let k = 0; k < count && o + 2 <= this.bytes.length; k++) {
      const n = this.view.getUint16(o, true);
      if (n === 0) {
        o += 2;
        continue;
      }
      this.offsets[k] = o;
      o += 6 + 36 + 6 * n + Math.ceil(n / 8);
    }
    this.cache = new Map();
  }

  /** Whether curve `k` has a sketch. */
  has(k) {
    return this.offsets[k] >= 0;
  }

  /** Curve `k`'s sketch: {x, data, model, inFit, retractStart, zoom, fitted, pullOff}, or null. */
  get(k) {
    if (!this.has(k)) return null;
    if (this.cache.has(k)) return this.cache.get(k);
    const v = this.view;
    let o = this.offsets[k];
    const n = v.getUint16(o, true);
    const retractStart = v.getUint16(o + 2, true);
    const pullAt = v.getUint16(o + 4, true);
    o += 6;
    const f = [];
    for (let j = 0; j < 9; j++) f.push(v.getFloat32(o + 4 * j, true));
    o += 36;
    const series = (lo, hi) => {
      const out = new Float64Array(n);
      for (let i = 0; i < n; i++) {
        const code = v.getUint16(o + 2 * i, true);
        out[i] = code === 65535 ? NaN : lo + (code / 65534) * (hi - lo);
      }
      o += 2 * n;
      return out;
    };
    const x = series(f[0], f[1]);
    const data = series(f[2], f[3]);
    const model = series(f[2], f[3]);
    const inFit = new Uint8Array(n);
    for (let i = 0; i < n; i++) inFit[i] = (this.bytes[o + (i >> 3)] >> (i & 7)) & 1;
    const s = {
      n,
      x,
      data,
      model,
      inFit,
      retractStart: Math.min(retractStart, n),
      zoom: [f[4], f[5]],
      fitted: isFinite(f[6]) ? [f[6], f[7]] : null,
      pullOff: pullAt === 65535 ? null : { at: pullAt, force: f[8] },
    };
    if (this.cache.size > 64) this.cache.delete(this.cache.keys().next().value);
    this.cache.set(k, s);
    return s;
  }
}

/** Curve `i`'s name. */
function curveName(page, i) {
  const c = page.curves;
  return c.prefixes[c.prefix[i]] + c.rest[i];
}

/** The viridis colours as [r, g, b] triples. */
function viridisTable(hex) {
  const out = [];
  for (let k = 0; k < 256; k++) {
    const h = hex.substr(6 * k, 6);
    out.push([parseInt(h.substr(0, 2), 16), parseInt(h.substr(2, 2), 16), parseInt(h.substr(4, 2), 16)]);
  }
  return out;
}
