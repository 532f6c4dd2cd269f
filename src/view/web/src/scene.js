// The three.js scene of a run page, with the renderer's look (src/render/renderer.cpp): a light
// ground with a 1 m grid, each robot's URDF geometry with its colour on top, a shadow under it,
// the communication graph, fading trails, the pinned robots' gold rings and, with a formation,
// each robot's slot ring and the virtual leader's path. Ghost runs (a compare page's ideal model)
// are drawn translucent over the primary run.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { RobotModel, TeamMeshes, basePose, robotColor, kCoarseTeam } from './robot_model.js';
import { Trails } from './trails.js';
import { CopiedMesh } from './copied_mesh.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const kSky = new THREE.Color().setRGB(0.8, 0.85, 0.9, THREE.SRGBColorSpace);
const kFovDeg = 40;

// the renderer's ground shader: grid lines every metre, darker axes, fog towards the sky
const groundVs = `
varying vec3 v_world;
void main() {
  vec4 w = modelMatrix * vec4(position, 1.0);
  v_world = w.xyz;
  gl_Position = projectionMatrix * viewMatrix * w;
}`;
const groundFs = `
varying vec3 v_world;
uniform vec3 u_sky;
uniform vec2 u_fog;
float Lines(vec2 p, float width_px) {
  vec2 d = fwidth(p);
  vec2 g = abs(fract(p - 0.5) - 0.5) / max(d, vec2(1e-6));
  float on = 1.0 - clamp(min(g.x, g.y) - 0.5 * width_px + 0.5, 0.0, 1.0);
  return on * (1.0 - smoothstep(0.08, 0.3, max(d.x, d.y)));
}
void main() {
  vec2 p = v_world.xy;
  vec3 c = vec3(0.92, 0.92, 0.90);
  c = mix(c, vec3(0.58, 0.60, 0.63), Lines(p, 1.3));
  vec2 da = fwidth(p);
  vec2 ga = abs(p) / max(da, vec2(1e-6));
  float axis = 1.0 - clamp(min(ga.x, ga.y) - 1.0 + 0.5, 0.0, 1.0);
  c = mix(c, vec3(0.35, 0.37, 0.42), axis);
  float dist = length(v_world - cameraPosition);
  gl_FragColor = vec4(mix(c, u_sky, smoothstep(u_fog.x, u_fog.y, dist)), 1.0);
}`;

function srgb(r, g, b) {
  return new THREE.Color().setRGB(r, g, b, THREE.SRGBColorSpace);
}

function shadowTexture() {
  const c = document.createElement('canvas');
  c.width = c.height = 64;
  const g = c.getContext('2d');
  const grad = g.createRadialGradient(32, 32, 0, 32, 32, 32);
  grad.addColorStop(0, 'rgba(26,26,31,0.35)');
  grad.addColorStop(1, 'rgba(26,26,31,0)');
  g.fillStyle = grad;
  g.fillRect(0, 0, 64, 64);
  return new THREE.CanvasTexture(c);
}

// true when the browser's WebGL is drawn by the CPU (SwiftShader, llvmpipe: a machine with no GPU,
// or headless Chromium), asked of a throwaway context before the real one is made
function softwareGL() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}

// wrapped yaw interpolation: Bullet's yaw is wrapped to (-pi, pi]
function lerpAngle(a, b, u) {
  let d = b - a;
  if (d > Math.PI) d -= 2 * Math.PI;
  else if (d < -Math.PI) d += 2 * Math.PI;
  return a + u * d;
}

// one run's drawing: its team meshes and, for the primary, the ground marks
class RunLayer {
  constructor(run, model, scene, { ghost }) {
    this.run = run;
    this.ghost = ghost;
    this.model = model;
    this.team = new TeamMeshes(model, run.n, { ghost });
    scene.add(this.team.group);
    this.X = new THREE.Matrix4();
    this.poses = Array.from({ length: run.n }, () => ({ x: 0, y: 0, yaw: 0 }));
  }

  // poses at time t (linear between samples, exact at a sample)
  update(time) {
    const run = this.run;
    const { k, u } = run.locate(time);
    const k1 = Math.min(k + 1, run.K - 1);
    const c = run.cols;
    const n = run.n;
    const lerp = (name, i) => {
      const a = c[name][k * n + i];
      return u === 0 ? a : a + u * (c[name][k1 * n + i] - a);
    };
    const hasZ = run.has('z');
    for (let i = 0; i < n; ++i) {
      const x = lerp('x', i);
      const y = lerp('y', i);
      const yaw = u === 0 ? c.yaw[k * n + i] : lerpAngle(c.yaw[k * n + i], c.yaw[k1 * n + i], u);
      const z = hasZ ? lerp('z', i) : this.model.extent.baseHeight;
      const pitch = hasZ ? lerp('pitch', i) : 0;
      const roll = hasZ ? lerp('roll', i) : 0;
      basePose(this.X, x, y, z, yaw, pitch, roll);
      const right = u === 0 ? c.wheelR[k * n + i] : lerpAngle(c.wheelR[k * n + i], c.wheelR[k1 * n + i], u);
      const left = u === 0 ? c.wheelL[k * n + i] : lerpAngle(c.wheelL[k * n + i], c.wheelL[k1 * n + i], u);
      this.team.setRobot(i, this.X, right, left);
      const p = this.poses[i];
      p.x = x;
      p.y = y;
      p.yaw = yaw;
    }
    this.team.commit();
    return { k, u };
  }
}

// the ground marks of the primary run: shadows, graph edges, trails, pinned and slot rings,
// leader path, the selection ring
class Marks {
  constructor(run, model, scene) {
    this.run = run;
    const R = model.extent.radius;
    const n = run.n;
    this.n = n;
    // shadows
    const shadowMat = new THREE.MeshBasicMaterial({ map: shadowTexture(), transparent: true, depthWrite: false });
    this.shadows = new CopiedMesh(new THREE.CircleGeometry(1.25 * R, 32), n, shadowMat);
    this.shadows.position.z = 0.001;
    scene.add(this.shadows);
    // graph edges, drawn once per linked pair
    this.edges = run.edges;
    const eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(this.edges.length * 6), 3));
    this.edgeLines = new THREE.LineSegments(
      eg, new THREE.LineBasicMaterial({ color: srgb(0.22, 0.27, 0.38), transparent: true, opacity: 0.6, depthWrite: false }));
    this.edgeLines.frustumCulled = false;
    scene.add(this.edgeLines);
    // trails: the last kTrailS seconds of each robot's path, fading with age
    this.colors = Array.from({ length: n }, (_, i) => robotColor(i));
    this.trailLines = new Trails(run, this.colors);
    this.trails = this.trailLines.group;
    scene.add(this.trails);
    // pinned robots: gold rings
    const gold = srgb(1.0, 0.75, 0.05);
    this.pinned = run.pinned.filter((p) => p >= 0 && p < n);
    this.pinRings = new CopiedMesh(
      new THREE.RingGeometry(1.35 * R, 1.6 * R, 48), this.pinned.length,
      new THREE.MeshBasicMaterial({ color: gold, transparent: true, opacity: 0.95, depthWrite: false }));
    this.pinRings.position.z = 0.004;
    this.pinRings.visible = this.pinned.length > 0;
    scene.add(this.pinRings);
    // the selected robot: a dark ring outside the pinned one
    this.selRing = new THREE.Mesh(new THREE.RingGeometry(1.7 * R, 1.9 * R, 48),
      new THREE.MeshBasicMaterial({ color: srgb(0.1, 0.1, 0.12), transparent: true, opacity: 0.9, depthWrite: false }));
    this.selRing.position.z = 0.005;
    this.selRing.visible = false;
    scene.add(this.selRing);
    this.formation = run.formation && run.has('sx');
    if (this.formation) this.buildFormation(R, scene);
  }

  buildFormation(R, scene) {
    const run = this.run;
    const n = this.n;
    this.slots = new CopiedMesh(new THREE.RingGeometry(1.08 * R, 1.3 * R, 48), n, new THREE.MeshBasicMaterial({ vertexColors: true }));
    for (let i = 0; i < n; ++i) this.slots.setColorAt(i, robotColor(i));
    this.slots.position.z = 0.0035;
    this.slotXY = new Float64Array(2 * n);
    scene.add(this.slots);
    // the leader's path: solid up to now, faint ahead (one geometry, two draw ranges)
    const pts = new Float32Array(run.K * 3);
    for (let k = 0; k < run.K; ++k) {
      pts[3 * k] = run.cols.Lx[k];
      pts[3 * k + 1] = run.cols.Ly[k];
      pts[3 * k + 2] = 0.0015;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    const c = srgb(0.15, 0.17, 0.22);
    const ahead = new THREE.BufferGeometry();
    ahead.setAttribute('position', g.attributes.position);
    this.pathDone = new THREE.Line(g, new THREE.LineBasicMaterial({ color: c, transparent: true, opacity: 0.75 }));
    this.pathAhead = new THREE.Line(ahead, new THREE.LineBasicMaterial({ color: c, transparent: true, opacity: 0.22 }));
    this.pathDone.frustumCulled = this.pathAhead.frustumCulled = false;
    scene.add(this.pathDone, this.pathAhead);
    this.leaderDot = new THREE.Mesh(new THREE.CircleGeometry(0.25 * R, 24), new THREE.MeshBasicMaterial({ color: c }));
    this.leaderDot.position.z = 0.0016;
    scene.add(this.leaderDot);
  }

  update(time, layer, k, u, selected) {
    const run = this.run;
    const n = this.n;
    const poses = layer.poses;
    for (let i = 0; i < n; ++i) this.shadows.setPositionAt(i, poses[i].x, poses[i].y, 0);
    this.shadows.commit();
    if (this.edgeLines.visible) this.updateEdges(poses);
    if (this.trails.visible) this.trailLines.update(time, k, poses);
    this.pinned.forEach((p, j) => this.pinRings.setPositionAt(j, poses[p].x, poses[p].y, 0));
    this.pinRings.commit();
    this.selRing.visible = selected >= 0;
    if (selected >= 0) this.selRing.position.set(poses[selected].x, poses[selected].y, 0.005);
    if (this.formation) {
      const k1 = Math.min(k + 1, run.K - 1);
      const c = run.cols;
      for (let i = 0; i < n; ++i) {
        const sx = c.sx[k * n + i] + u * (c.sx[k1 * n + i] - c.sx[k * n + i]);
        const sy = c.sy[k * n + i] + u * (c.sy[k1 * n + i] - c.sy[k * n + i]);
        this.slots.setPositionAt(i, sx, sy, 0);
        this.slotXY[2 * i] = sx;
        this.slotXY[2 * i + 1] = sy;
      }
      this.slots.commit();
      this.pathDone.geometry.setDrawRange(0, k + 1);
      this.pathAhead.geometry.setDrawRange(k, run.K - k);
      this.leaderDot.position.set(c.Lx[k] + u * (c.Lx[k1] - c.Lx[k]), c.Ly[k] + u * (c.Ly[k1] - c.Ly[k]), 0.0016);
    }
  }

  // the graph's edges, only while shown (the toggle redraws when it shows them)
  updateEdges(poses) {
    const p = this.edgeLines.geometry.attributes.position;
    const a = p.array;
    for (let e = 0; e < this.edges.length; ++e) {
      const pa = poses[this.edges[e][0]], pb = poses[this.edges[e][1]];
      a[6 * e] = pa.x;
      a[6 * e + 1] = pa.y;
      a[6 * e + 2] = 0.003;
      a[6 * e + 3] = pb.x;
      a[6 * e + 4] = pb.y;
      a[6 * e + 5] = 0.003;
    }
    p.needsUpdate = true;
  }
}

// the scene, its camera modes and picking
export class SceneView {
  constructor(container, runs, primary) {
    this.container = container;
    this.runs = runs;
    this.primary = runs[primary];
    // multisampling (MSAA) costs a software GL about half its frame time, so a software GL draws
    // without it (and #noaa in the address turns it off anywhere)
    this.software = softwareGL();
    this.renderer = new THREE.WebGLRenderer({ antialias: !this.software && !location.hash.includes('noaa') });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = kSky;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x808080, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(-3, -4, 8);
    this.scene.add(sun);
    // the ground: a patch under the camera, moved with it (the grid is drawn in world
    // coordinates); far larger triangles lose the depth precision the marks on it need, and the
    // polygon offset keeps the marks a few millimetres above it in front of it
    this.ground = new THREE.Mesh(new THREE.PlaneGeometry(1, 1, 4, 4),
      new THREE.ShaderMaterial({
        vertexShader: groundVs, fragmentShader: groundFs,
        polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 4,
        uniforms: { u_sky: { value: new THREE.Vector3(0.8, 0.85, 0.9) }, u_fog: { value: new THREE.Vector2(40, 80) } },
      }));
    this.scene.add(this.ground);
    const detail = this.primary.n > kCoarseTeam ? 'coarse' : 'fine';
    this.model = new RobotModel(this.primary.robot, { detail });
    this.layers = runs.map((r) => new RunLayer(r, r === this.primary ? this.model : new RobotModel(r.robot, { detail }), this.scene, { ghost: r !== this.primary }));
    this.primaryLayer = this.layers[primary];
    this.marks = new Marks(this.primary, this.model, this.scene);
    this.camera = new THREE.PerspectiveCamera(kFovDeg, 1, 0.01, 1000);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('start', () => { if (this.mode !== 'free') this.setMode('free'); });
    this.mode = 'follow';
    this.onModeChange = () => {};
    this.target = new THREE.Vector3();
    this.selected = -1;
    this.raycaster = new THREE.Raycaster();
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = w + 'px';
    this.renderer.domElement.style.height = h + 'px';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.width = w;
    this.height = h;
    if (this.onResize) this.onResize();  // a resized canvas is blank until drawn again
  }

  setMode(mode) {
    this.mode = mode;
    this.onModeChange(mode);
  }

  setGhostVisible(index, visible) {
    this.layers[index].team.group.visible = visible;
  }

  // poses of every layer at `time`, then the marks and the camera; returns the primary's sample
  update(time) {
    let at = { k: 0, u: 0 };
    for (const layer of this.layers) {
      const r = layer.update(time);
      if (layer === this.primaryLayer) at = r;
    }
    this.marks.update(time, this.primaryLayer, at.k, at.u, this.selected);
    if (this.mode !== 'free') this.placeCamera();
    return at;
  }

  render() {
    // the ground patch: centred under the camera, as wide as its far plane reaches
    const c = this.camera;
    const size = Math.min(2 * c.far, 4000);
    this.ground.position.set(c.position.x, c.position.y, 0);
    this.ground.scale.set(size, size, 1);
    // the renderer's fog: from 4 h + 2 to 12 h + 8 metres, h the eye's height
    const h = Math.max(0.5, Math.abs(c.position.z));
    this.ground.material.uniforms.u_fog.value.set(4 * h + 2, 12 * h + 8);
    this.renderer.render(this.scene, this.camera);
  }

  // centre and half extents of the team (and its slots), padded by the robot size
  teamBox() {
    const poses = this.primaryLayer.poses;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const grow = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (const p of poses) grow(p.x, p.y);
    if (this.marks.formation) {
      const s = this.marks.slotXY;
      for (let i = 0; i < this.primary.n; ++i) grow(s[2 * i], s[2 * i + 1]);
    }
    const pad = 1.5 * this.model.extent.radius;
    return {
      cx: 0.5 * (x0 + x1), cy: 0.5 * (y0 + y1),
      hx: Math.max(0.6, 0.5 * (x1 - x0) + pad), hy: Math.max(0.6, 0.5 * (y1 - y0) + pad),
    };
  }

  // the renderer's framing modes (src/render/camera.cpp): follow, top and chase
  placeCamera() {
    const cam = this.camera;
    const tanV = Math.tan((kFovDeg * Math.PI) / 360);
    const tanH = tanV * cam.aspect;
    const top = this.model.extent.top;
    const b = this.teamBox();
    const target = new THREE.Vector3(b.cx, b.cy, 0);
    if (this.mode === 'top') {
      const h = Math.max(b.hx / tanH, b.hy / tanV) / 0.85 + top;
      // a hair south of straight down, so z stays the camera's up and +y points up the image
      cam.position.set(b.cx, b.cy - 1e-4 * h, h);
      cam.near = Math.max(0.02, 0.05 * h);
      cam.far = 4 * h + 50;
    } else if (this.mode === 'chase') {
      const lead = this.primary.pinned.length ? this.primary.pinned[0] : 0;
      const p = this.primaryLayer.poses[Math.min(lead, this.primary.n - 1)];
      const hx = Math.cos(p.yaw), hy = Math.sin(p.yaw);
      cam.position.set(p.x - 1.4 * hx, p.y - 1.4 * hy, 0.7);
      target.set(p.x + 0.8 * hx, p.y + 0.8 * hy, 0.05);
      cam.near = 0.05;
      cam.far = 200;
    } else {
      const dist = this.followDistance(b, top, target);
      const az = (30 * Math.PI) / 180, el = (38 * Math.PI) / 180;
      cam.position.set(b.cx - dist * Math.cos(el) * Math.cos(az), b.cy - dist * Math.cos(el) * Math.sin(az), dist * Math.sin(el));
      cam.near = Math.max(0.02, 0.02 * dist);
      cam.far = 6 * dist + 50;
    }
    cam.up.set(0, 0, 1);
    cam.lookAt(target);
    cam.updateProjectionMatrix();
    cam.updateMatrixWorld();
    this.target.copy(target);
    this.controls.target.copy(target);
  }

  // follow: the closest distance along the fixed oblique direction at which the team's box
  // (ground to robot top) fills at most 90 % of the frame, by bisection
  followDistance(b, top, target) {
    const az = (30 * Math.PI) / 180, el = (38 * Math.PI) / 180;
    const dir = new THREE.Vector3(Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), -Math.sin(el));
    if (!this.fitCamera) this.fitCamera = new THREE.PerspectiveCamera(kFovDeg, 1, 0.01, 1e4);
    const cam = this.fitCamera;
    if (cam.aspect !== this.camera.aspect) {
      cam.aspect = this.camera.aspect;
      cam.updateProjectionMatrix();
    }
    const p = new THREE.Vector3();
    const fits = (d) => {
      cam.position.copy(target).addScaledVector(dir, -d);
      cam.lookAt(target);
      cam.updateMatrixWorld();
      for (let c = 0; c < 8; ++c) {
        p.set(b.cx + (c & 1 ? b.hx : -b.hx), b.cy + (c & 2 ? b.hy : -b.hy), c & 4 ? top : 0).project(cam);
        if (Math.abs(p.x) > 0.9 || Math.abs(p.y) > 0.9 || p.z > 1 || p.z < -1) return false;
      }
      return true;
    };
    let lo = 0, hi = (2 * Math.hypot(b.hx, b.hy)) / Math.sin(Math.atan(Math.tan((kFovDeg * Math.PI) / 360))) + 1;
    while (!fits(hi)) hi *= 2;
    for (let it = 0; it < 40; ++it) {
      const mid = 0.5 * (lo + hi);
      if (fits(mid)) hi = mid; else lo = mid;
    }
    return hi;
  }

  // the robot of the primary run under a canvas pixel, or -1
  pick(px, py) {
    const ndc = new THREE.Vector2((px / this.width) * 2 - 1, 1 - (py / this.height) * 2);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hits = this.raycaster.intersectObjects(this.primaryLayer.team.pickables(), false);
    return hits.length ? hits[0].object.copyOf(hits[0]) : -1;
  }

  cameraState() {
    const c = this.camera;
    const dir = new THREE.Vector3();
    c.getWorldDirection(dir);
    return {
      eye: c.position.toArray(), dir: dir.toArray(), up: c.up.toArray(), target: this.target.toArray(),
      fov: c.fov, aspect: c.aspect, near: c.near, far: c.far, width: this.width, height: this.height,
      markerHeight: this.model.extent.top + 0.002 + 0.002, markerRadius: 0.3 * this.model.extent.radius,
    };
  }
}
