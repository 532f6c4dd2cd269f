// The robots' trails: each robot's path over the last kTrailS simulated seconds, fading with age
// as the renderer's (alpha 0.8 at the robot, 0 kTrailS seconds back). The segments between
// samples live in a ring of slots, one slot per sample holding that sample's segment of every
// robot: playing forward writes (and uploads) only the slots of the samples it reached, and the
// fade is computed on the GPU from each vertex's time, so a frame never rebuilds the trails.
import * as THREE from 'three';

export const kTrailS = 2.0;  // trail length in simulated seconds, as the renderer's
const kAlpha = 0.8;          // alpha at the robot
const kZ = 0.002;            // height above the ground (m)
const kNever = 1e30;         // the time of an empty slot: in the future, so never drawn

// position.xy is the point, position.z its time (s); discarded when younger than zero (a slot
// ahead of the current time after a seek back) or older than the trail
const trailVs = `
attribute vec3 a_color;
uniform float u_now;
varying vec3 v_color;
varying float v_age;
void main() {
  v_color = a_color;
  v_age = u_now - position.z;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position.xy, ${kZ}, 1.0);
}`;
const trailFs = `
varying vec3 v_color;
varying float v_age;
void main() {
  float a = ${kAlpha} * (1.0 - v_age / ${kTrailS.toFixed(1)});
  if (v_age < 0.0 || a <= 0.0) discard;
  gl_FragColor = vec4(v_color, a);
  #include <colorspace_fragment>
}`;

// vertex v of `count` segments of n robots, slot-major: robot i of segment s is vertices
// 2 (s n + i) and 2 (s n + i) + 1
function segmentGeometry(segments, n, colors) {
  const g = new THREE.BufferGeometry();
  const pos = new THREE.BufferAttribute(new Float32Array(segments * n * 6).fill(kNever), 3);
  pos.setUsage(THREE.DynamicDrawUsage);
  const rgb = new Float32Array(segments * n * 6);
  for (let s = 0; s < segments; ++s) {
    for (let i = 0; i < n; ++i) {
      for (let end = 0; end < 2; ++end) rgb.set([colors[i].r, colors[i].g, colors[i].b], 6 * (s * n + i) + 3 * end);
    }
  }
  g.setAttribute('position', pos);
  g.setAttribute('a_color', new THREE.BufferAttribute(rgb, 3));
  return g;
}

export class Trails {
  // run: the primary run (its t, x and y); colors: each robot's THREE.Color (linear)
  constructor(run, colors) {
    this.run = run;
    this.n = run.n;
    const dt = run.K > 1 ? (run.tEnd - run.t[0]) / (run.K - 1) : 1;
    // segment j joins samples j - 1 and j; the slots hold the newest `slots` segments
    this.slots = Math.max(1, Math.min(run.K - 1, Math.ceil(kTrailS / dt) + 2));
    this.material = new THREE.ShaderMaterial({
      vertexShader: trailVs, fragmentShader: trailFs, transparent: true, depthWrite: false,
      uniforms: { u_now: { value: 0 } },
    });
    this.ring = new THREE.LineSegments(segmentGeometry(this.slots, this.n, colors), this.material);
    this.head = new THREE.LineSegments(segmentGeometry(1, this.n, colors), this.material);
    this.ring.frustumCulled = this.head.frustumCulled = false;
    this.group = new THREE.Group();
    this.group.add(this.ring, this.head);
    this.lo = 1;  // the segments held: lo..hi (none while hi < lo)
    this.hi = 0;
  }

  // the trails at `time`, sample k the last at or before it, poses the robots' drawn positions
  update(time, k, poses) {
    this.material.uniforms.u_now.value = time;
    const hi = k;
    const lo = Math.max(1, k - this.slots + 1);
    const pos = this.ring.geometry.attributes.position;
    if (lo > this.hi || hi < this.hi || lo < this.lo) {
      // a jump (or back): every slot again, the ones without a segment emptied
      pos.array.fill(kNever);
      this.writeSegments(lo, hi);
      pos.clearUpdateRanges();
      pos.needsUpdate = true;
    } else if (hi > this.hi) {
      // forward: only the new segments, each slot range uploaded alone
      const first = this.hi + 1;
      this.writeSegments(first, hi);
      pos.clearUpdateRanges();
      const stride = 6 * this.n;
      let s = first % this.slots;
      let left = hi - first + 1;
      while (left > 0) {
        const run = Math.min(left, this.slots - s);
        pos.addUpdateRange(s * stride, run * stride);
        left -= run;
        s = 0;
      }
      pos.needsUpdate = true;
    }
    this.lo = lo;
    this.hi = hi;
    this.updateHead(time, k, poses);
  }

  // segments first..last into their slots
  writeSegments(first, last) {
    const { run, n } = this;
    const a = this.ring.geometry.attributes.position.array;
    const x = run.cols.x, y = run.cols.y, t = run.t;
    for (let j = first; j <= last; ++j) {
      const base = 6 * n * (j % this.slots);
      for (let i = 0; i < n; ++i) {
        const v = base + 6 * i;
        a[v] = x[(j - 1) * n + i];
        a[v + 1] = y[(j - 1) * n + i];
        a[v + 2] = t[j - 1];
        a[v + 3] = x[j * n + i];
        a[v + 4] = y[j * n + i];
        a[v + 5] = t[j];
      }
    }
  }

  // each robot's segment from sample k to where it is drawn now
  updateHead(time, k, poses) {
    const { run, n } = this;
    const p = this.head.geometry.attributes.position;
    const a = p.array;
    for (let i = 0; i < n; ++i) {
      a[6 * i] = run.cols.x[k * n + i];
      a[6 * i + 1] = run.cols.y[k * n + i];
      a[6 * i + 2] = run.t[k];
      a[6 * i + 3] = poses[i].x;
      a[6 * i + 4] = poses[i].y;
      a[6 * i + 5] = time;
    }
    p.needsUpdate = true;
  }

  // the drawn trail points of robot i, oldest first, with their alpha (for the tests)
  points(i) {
    const a = this.ring.geometry.attributes.position.array;
    const now = this.material.uniforms.u_now.value;
    const out = [];
    for (let j = this.lo; j <= this.hi; ++j) {
      const v = 6 * (this.n * (j % this.slots) + i);
      out.push({ x: a[v + 3], y: a[v + 4], t: a[v + 5], alpha: kAlpha * (1 - (now - a[v + 5]) / kTrailS) });
    }
    return out;
  }
}
