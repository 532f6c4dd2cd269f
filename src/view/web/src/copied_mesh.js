// n copies of one shape drawn in ONE draw call, each copy's vertices placed on the CPU, instead of
// an InstancedMesh. On the software GL headless Chromium has on a machine with no GPU
// (SwiftShader), the frame time of a 100-robot team was measured lower this way (by 10 to 20 %,
// in noisy measurements on a loaded machine), for ~300 vertices per robot placed in JavaScript
// and one buffer upload per mesh; picking is a plain raycast on the copies' triangles.
import * as THREE from 'three';

export class CopiedMesh extends THREE.Mesh {
  // shape: a BufferGeometry in its copy's own frame (scale baked in); n copies
  constructor(shape, n, material) {
    const src = shape.index ? shape : shape.clone().setIndex([...Array(shape.attributes.position.count).keys()]);
    const V = src.attributes.position.count;
    const I = src.index.count;
    const g = new THREE.BufferGeometry();
    const pos = new THREE.BufferAttribute(new Float32Array(3 * V * n), 3);
    pos.setUsage(THREE.DynamicDrawUsage);
    g.setAttribute('position', pos);
    const lit = !!src.attributes.normal && !(material instanceof THREE.MeshBasicMaterial);
    if (lit) {
      const nor = new THREE.BufferAttribute(new Float32Array(3 * V * n), 3);
      nor.setUsage(THREE.DynamicDrawUsage);
      g.setAttribute('normal', nor);
    }
    if (src.attributes.uv) {
      const uv = new Float32Array(2 * V * n);
      for (let c = 0; c < n; ++c) uv.set(src.attributes.uv.array, 2 * V * c);
      g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    }
    const index = new Uint32Array(I * n);
    const si = src.index.array;
    for (let c = 0; c < n; ++c) for (let k = 0; k < I; ++k) index[c * I + k] = si[k] + c * V;
    g.setIndex(new THREE.BufferAttribute(index, 1));
    super(g, material);
    this.copies = n;
    this.V = V;
    this.shapePos = Float32Array.from(src.attributes.position.array);
    this.shapeNor = lit ? Float32Array.from(src.attributes.normal.array) : null;
    this.frustumCulled = false;  // the copies move every frame; the bound would be stale
  }

  // copy i in the colours of `color` (a THREE.Color): the material must have vertexColors
  setColorAt(i, color) {
    let attr = this.geometry.attributes.color;
    if (!attr) {
      attr = new THREE.BufferAttribute(new Float32Array(3 * this.V * this.copies).fill(1), 3);
      this.geometry.setAttribute('color', attr);
    }
    for (let v = 0; v < this.V; ++v) attr.array.set([color.r, color.g, color.b], 3 * (i * this.V + v));
    attr.needsUpdate = true;
  }

  // copy i at the rigid transform m (a THREE.Matrix4: rotation and translation only)
  setMatrixAt(i, m) {
    const e = m.elements;
    const p = this.geometry.attributes.position.array;
    const s = this.shapePos;
    const o = 3 * this.V * i;
    for (let k = 0; k < 3 * this.V; k += 3) {
      const x = s[k], y = s[k + 1], z = s[k + 2];
      p[o + k] = e[0] * x + e[4] * y + e[8] * z + e[12];
      p[o + k + 1] = e[1] * x + e[5] * y + e[9] * z + e[13];
      p[o + k + 2] = e[2] * x + e[6] * y + e[10] * z + e[14];
    }
    if (!this.shapeNor) return;
    const q = this.geometry.attributes.normal.array;
    const t = this.shapeNor;
    for (let k = 0; k < 3 * this.V; k += 3) {
      const x = t[k], y = t[k + 1], z = t[k + 2];
      q[o + k] = e[0] * x + e[4] * y + e[8] * z;
      q[o + k + 1] = e[1] * x + e[5] * y + e[9] * z;
      q[o + k + 2] = e[2] * x + e[6] * y + e[10] * z;
    }
  }

  // copy i moved by (x, y, z), not turned
  setPositionAt(i, x, y, z) {
    const p = this.geometry.attributes.position.array;
    const s = this.shapePos;
    const o = 3 * this.V * i;
    for (let k = 0; k < 3 * this.V; k += 3) {
      p[o + k] = s[k] + x;
      p[o + k + 1] = s[k + 1] + y;
      p[o + k + 2] = s[k + 2] + z;
    }
  }

  // after the copies moved: upload, and forget the bound picking uses
  commit() {
    this.geometry.attributes.position.needsUpdate = true;
    if (this.shapeNor) this.geometry.attributes.normal.needsUpdate = true;
    this.geometry.boundingSphere = null;
    this.geometry.boundingBox = null;
  }

  // which copy a raycast hit on this mesh is
  copyOf(hit) {
    return Math.floor(hit.face.a / this.V);
  }
}
