// The page's data: the JSON that `tocsim view` embeds in <script id="tocsim-data">, with its
// columns decoded from base64 into typed arrays (little-endian Float64 or Float32, as written by
// src/view/page_data.cpp).

// base64 to bytes: the browser's own decoder where it has one (Uint8Array.fromBase64: Chrome
// 140, Firefox 133, Safari 18.2), else atob and a copy loop (several times slower on a 50 MB page)
function bytesOf(b64) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(b64);
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

// a typed array from its base64: f64, f32, or u32 (a mesh's triangle indices)
export function decodeColumn(col) {
  const bytes = bytesOf(col.b64);
  const size = col.dtype === 'f64' ? 8 : col.dtype === 'f32' || col.dtype === 'u32' ? 4 : 0;
  if (!size) throw new Error(`unknown column type ${col.dtype}`);
  if (bytes.length % size !== 0) throw new Error(`a ${col.dtype} column of ${bytes.length} bytes`);
  // fromBase64's buffer is the array's own, from offset 0
  if (size === 8) return new Float64Array(bytes.buffer, 0, bytes.length / 8);
  if (col.dtype === 'u32') return new Uint32Array(bytes.buffer, 0, bytes.length / 4);
  return new Float32Array(bytes.buffer, 0, bytes.length / 4);
}

// the columns, each decoded the first time it is read (a plot's columns only when a robot is
// selected), then kept; `name in cols` tells which the run has without decoding anything
function lazyColumns(columns) {
  const cols = {};
  for (const [name, col] of Object.entries(columns)) {
    Object.defineProperty(cols, name, {
      enumerable: true,
      configurable: true,
      get() {
        const values = decodeColumn(col);
        Object.defineProperty(cols, name, { value: values, enumerable: true });
        return values;
      },
    });
  }
  return cols;
}

// one run folder: its columns (decoded on first use), plus the lookups every view needs
export class Run {
  constructor(raw) {
    Object.assign(this, raw);
    this.cols = lazyColumns(raw.columns);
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
