// The page's data: the JSON that `tocsim view` embeds in <script id="tocsim-data">, with its
// columns decoded from base64 into typed arrays (little-endian Float64 or Float32, as written by
// src/view/page_data.cpp).

function decodeColumn(col) {
  const bin = atob(col.b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  if (col.dtype === 'f64') return new Float64Array(bytes.buffer);
  if (col.dtype === 'f32') return new Float32Array(bytes.buffer);
  throw new Error(`unknown column type ${col.dtype}`);
}

// one run folder: its columns decoded, plus the lookups every view needs
export class Run {
  constructor(raw) {
    Object.assign(this, raw);
    this.cols = {};
    for (const [name, col] of Object.entries(raw.columns)) this.cols[name] = decodeColumn(col);
    delete this.columns;
    this.t = this.cols.t;
    this.K = this.t.length;
    this.tEnd = this.t[this.K - 1];
  }

  has(name) {
    return name in this.cols;
  }

  // the index k of the last sample with t[k] <= time, and the fraction u in [0, 1) towards k + 1
  locate(time) {
    const t = this.t;
    if (!(time > t[0])) return { k: 0, u: 0 };
    if (time >= this.tEnd) return { k: this.K - 1, u: 0 };
    let lo = 0;
    let hi = this.K - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    return { k: lo, u: (time - t[lo]) / (t[lo + 1] - t[lo]) };
  }

  // robot i's value of a per-robot column at sample k
  at(name, k, i) {
    return this.cols[name][k * this.n + i];
  }

  // one robot's series of a per-robot column, as a plain array (for the plots)
  series(name, i) {
    const c = this.cols[name];
    const out = new Array(this.K);
    for (let k = 0; k < this.K; ++k) out[k] = c[k * this.n + i];
    return out;
  }
}

export function readPageData() {
  const tag = document.getElementById('tocsim-data');
  if (!tag) throw new Error('the page has no tocsim-data block');
  const data = JSON.parse(tag.textContent);
  if (data.runs) data.runs = data.runs.map((r) => new Run(r));
  return data;
}
