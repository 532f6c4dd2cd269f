// A run or compare page: the scene, a timeline (play/pause, speed 0.1x-10x, scrub, step a sample),
// the camera modes, a HUD, the summary with any anomaly, the selected robot's plots and the team's
// error. Exposes a small test hook on window.tocsimView.
import { AdaptiveResolution } from './adaptive_resolution.js';
import { SceneView } from './scene.js';
import { robotPlots, teamPlots } from './plots.js';
import { robotColorBytes } from './robot_model.js';

const kSpeeds = [0.1, 0.25, 0.5, 1, 2, 5, 10];
const kMaxEdgesShown = 600;  // more edges start hidden (the graph toggle shows them)
const kTextHz = 20;         // while playing: how often the HUD, the time and the plots' lines move

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function fmt(v, digits = 4) {
  if (v === null || v === undefined) return '-';
  if (typeof v === 'string') return v;
  if (!Number.isFinite(v)) return String(v);
  if (v !== 0 && (Math.abs(v) < 1e-3 || Math.abs(v) >= 1e5)) return v.toExponential(digits - 1);
  return String(Number(v.toPrecision(digits)));
}

// summary.json's numbers a reader looks for first, with units
const kSummaryRows = [
  ['engine', 'engine', ''], ['law', 'law', ''], ['n_robots', 'robots', ''], ['dt', 'dt', 's'],
  ['duration', 'duration', 's'], ['tau_max', 'tau_max', 'N m'], ['E0', 'E0', 'rad/s'],
  ['convergence_time', 't_c', 's'], ['landing_time', 'landing', 's'], ['lower_bound', 'T*', 's'],
  ['optimality_ratio', 't_c / T*', ''], ['relay_bound', 'T_d', 's'],
  ['saturated_fraction', 'saturated', ''], ['max_abs_torque', 'max |tau|', 'N m'],
  ['final_error', 'final E', 'rad/s'], ['overshoot', 'overshoot', 'E0'],
  ['max_crossings', 'crossings', ''], ['reversals', 'reversals', ''],
];

export class RunPage {
  constructor(root, data) {
    this.data = data;
    this.runs = data.runs;
    this.primaryIndex = data.primary || 0;
    this.run = this.runs[this.primaryIndex];
    this.time = this.run.t[0];
    this.tStart = this.run.t[0];
    this.tEnd = Math.max(...this.runs.map((r) => r.tEnd));
    this.playing = false;
    this.speed = 1;
    this.plots = [];
    this.teamPlots = [];
    this.frameWork = [];
    this.frameGaps = [];
    this.build(root);
    this.scene = new SceneView(this.view, this.runs, this.primaryIndex);
    this.scene.onModeChange = (m) => { this.cameraSelect.value = m; };
    this.resolution = new AdaptiveResolution(this.scene.renderer);
    this.scene.onResize = () => this.redraw();
    // what the ground shows; a large graph's edges start hidden (a complete graph of 100 robots
    // has 4950, which cost more to draw than the robots in a software-rendered browser)
    const toggle = (label, on, set) => {
      const cb = el('input', { type: 'checkbox' });
      cb.checked = on;
      set(on);
      cb.addEventListener('change', () => { set(cb.checked); this.redraw(); });
      this.toggles.append(el('label', { title: `show ${label}` }, cb, label));
    };
    toggle('graph', this.run.edges.length <= kMaxEdgesShown, (v) => { this.scene.marks.edgeLines.visible = v; });
    toggle('trails', true, (v) => { this.scene.marks.trails.visible = v; });
    this.teamPlots = teamPlots(this.teamBox, this.runs, this.plotOptions());
    this.bindInput();
    this.seek(this.time);
    this.lastFrame = null;
    requestAnimationFrame((ts) => this.frame(ts));
  }

  plotOptions() {
    return { width: Math.max(280, this.panel.clientWidth - 24), height: 180, onSeek: (t) => this.seek(t) };
  }

  build(root) {
    const run = this.run;
    const s = run.summary;
    this.view = el('div', { class: 'view' });
    this.hud = el('pre', { class: 'hud' });
    this.view.append(this.hud);
    this.playButton = el('button', { class: 'play', title: 'play / pause (space)', onclick: () => this.toggle() }, 'play');
    this.slider = el('input', { type: 'range', min: String(this.tStart), max: String(this.tEnd), step: 'any', value: '0', class: 'scrub' });
    this.slider.addEventListener('input', () => this.seek(Number(this.slider.value)));
    this.timeLabel = el('span', { class: 'time' });
    this.speedSelect = el('select', { title: 'playback speed ([ and ])' },
      ...kSpeeds.map((v) => el('option', { value: String(v) }, `${v}x`)));
    this.speedSelect.value = '1';
    this.speedSelect.addEventListener('change', () => { this.speed = Number(this.speedSelect.value); });
    this.cameraSelect = el('select', { title: 'camera (f, t, c, o)' },
      el('option', { value: 'follow' }, 'follow'), el('option', { value: 'top' }, 'top'),
      el('option', { value: 'chase' }, 'chase'), el('option', { value: 'free' }, 'orbit'));
    this.cameraSelect.addEventListener('change', () => { this.scene.setMode(this.cameraSelect.value); this.redraw(); });
    const step = (d) => el('button', { title: d < 0 ? 'back one sample (left arrow)' : 'forward one sample (right arrow)', onclick: () => this.step(d) }, d < 0 ? '<' : '>');
    this.toggles = el('span', { class: 'toggles' });
    this.timeline = el('div', { class: 'timeline' }, this.playButton, step(-1), step(1), this.slider, this.timeLabel, this.speedSelect, this.cameraSelect, this.toggles);
    const main = el('div', { class: 'main' }, this.view, this.timeline);
    this.panel = el('div', { class: 'panel' });
    const title = el('h1', {}, `${s.world}`);
    const sub = el('div', { class: 'sub' }, this.data.kind === 'compare'
      ? `compare: ${this.runs.map((r) => r.label).join(', ')} (${run.label} solid, the others as ghosts)`
      : `${s.engine} · ${s.law} · ${s.n_robots} robots · ${run.K} samples every ${fmt(run.sample_dt)} s`);
    this.panel.append(title, sub);
    if (this.data.kind === 'compare') this.panel.append(this.ghostToggles());
    this.selectionBox = el('div', { class: 'selection' }, el('p', { class: 'hint' }, 'Click a robot to see its wheel speeds, torques, slip and pitch.'));
    this.teamBox = el('div', { class: 'team' });
    this.panel.append(this.anomalyBox(), el('h2', {}, 'selected robot'), this.selectionBox,
      el('h2', {}, 'team'), this.teamBox, el('h2', {}, 'summary'), this.summaryTable(), this.fullSummary(), this.keysHelp());
    root.append(main, this.panel);
  }

  ghostToggles() {
    const box = el('div', { class: 'ghosts' });
    this.runs.forEach((r, j) => {
      if (j === this.primaryIndex) return;
      const cb = el('input', { type: 'checkbox' });
      cb.checked = true;
      cb.addEventListener('change', () => { this.scene.setGhostVisible(j, cb.checked); this.redraw(); });
      box.append(el('label', {}, cb, ` ${r.label} (t_c ${fmt(r.summary.convergence_time)} s)`));
    });
    return box;
  }

  anomalyBox() {
    const box = el('div', { class: 'anomalies' });
    for (const r of this.runs) {
      const a = r.summary.anomaly;
      if (!a) continue;
      const jump = el('button', { onclick: () => { this.pause(); this.seek(a.t); if (a.robot !== null && a.robot !== undefined) this.select(a.robot); } }, 'jump');
      box.append(el('div', { class: 'anomaly' },
        el('b', {}, `${this.runs.length > 1 ? r.label + ': ' : 'stopped: '}${a.kind}`), ` robot ${a.robot ?? '-'} at t = ${fmt(a.t)} s `, jump,
        el('div', { class: 'detail' }, a.detail || '')));
    }
    const warnings = this.run.summary.warnings;
    if (Array.isArray(warnings)) {
      for (const w of warnings) box.append(el('div', { class: 'warning' }, typeof w === 'string' ? w : w.message || JSON.stringify(w)));
    }
    return box;
  }

  summaryTable() {
    const tbody = el('tbody');
    const cols = this.runs.length > 1;
    if (cols) tbody.append(el('tr', {}, el('th', {}, ''), ...this.runs.map((r) => el('th', {}, r.label))));
    for (const [key, label, unit] of kSummaryRows) {
      if (!this.runs.some((r) => key in r.summary)) continue;
      tbody.append(el('tr', {}, el('th', {}, label), ...this.runs.map((r) => el('td', {}, `${fmt(r.summary[key])}${unit && r.summary[key] !== null ? ' ' + unit : ''}`))));
    }
    const slip = this.runs.some((r) => r.summary.slip);
    if (slip) tbody.append(el('tr', {}, el('th', {}, 'slip max'), ...this.runs.map((r) => el('td', {}, r.summary.slip ? `${fmt(r.summary.slip.max)} m/s` : '-'))));
    const f = this.run.summary.formation;
    if (f) {
      tbody.append(el('tr', {}, el('th', {}, 't_f'), el('td', {}, `${fmt(f.settle_time)} s`)));
      tbody.append(el('tr', {}, el('th', {}, 'final F'), el('td', {}, `${fmt(f.final_error_m)} m`)));
    }
    return el('table', { class: 'summary' }, tbody);
  }

  fullSummary() {
    const d = el('details', {}, el('summary', {}, 'summary.json'));
    for (const r of this.runs) d.append(el('pre', {}, `${r.label}:\n${JSON.stringify(r.summary, null, 1)}`));
    return d;
  }

  keysHelp() {
    return el('p', { class: 'hint' },
      'Keys: space play/pause, left/right one sample (shift: ten), home/end, [ ] speed, f t c o camera. ' +
      'Drag to orbit, right-drag to pan, wheel to zoom.');
  }

  bindInput() {
    window.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLInputElement && e.target.type !== 'range') return;
      const k = e.key;
      if (k === ' ') { this.toggle(); e.preventDefault(); }
      else if (k === 'ArrowRight') { this.step(e.shiftKey ? 10 : 1); e.preventDefault(); }
      else if (k === 'ArrowLeft') { this.step(e.shiftKey ? -10 : -1); e.preventDefault(); }
      else if (k === 'Home') this.seek(this.tStart);
      else if (k === 'End') this.seek(this.tEnd);
      else if (k === '[' || k === ']') {
        const j = Math.max(0, Math.min(kSpeeds.length - 1, kSpeeds.indexOf(this.speed) + (k === ']' ? 1 : -1)));
        this.speed = kSpeeds[j];
        this.speedSelect.value = String(this.speed);
      } else if ('ftco'.includes(k) && k.length === 1) {
        this.scene.setMode({ f: 'follow', t: 'top', c: 'chase', o: 'free' }[k]);
        this.redraw();
      }
    });
    // a click that did not drag selects the robot under it
    const canvas = this.scene.renderer.domElement;
    let down = null;
    canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
    canvas.addEventListener('pointerup', (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      const r = canvas.getBoundingClientRect();
      const hit = this.scene.pick(e.clientX - r.left, e.clientY - r.top);
      if (hit >= 0) this.select(hit);
    });
    window.addEventListener('resize', () => this.resizePlots());
  }

  resizePlots() {
    const w = this.plotOptions().width;
    for (const p of [...this.plots, ...this.teamPlots]) p.setSize(w);
  }

  toggle() { if (this.playing) this.pause(); else this.play(); }

  play() {
    if (this.time >= this.tEnd) this.time = this.tStart;
    this.playing = true;
    this.playButton.textContent = 'pause';
    this.resolution?.playing();
  }

  // stops playing; the frame is drawn again at full resolution with its HUD, time and plot lines
  // current (while playing, they move at most kTextHz times a second)
  pause() {
    this.playing = false;
    this.playButton.textContent = 'play';
    if (!this.resolution) return;
    this.resolution.still();
    this.redraw();
  }

  // one sample (or d samples) of the primary run forward or back
  step(d) {
    this.pause();
    const { k, u } = this.run.locate(this.time);
    const j = d > 0 ? k + d : (u > 0 ? k + d + 1 : k + d);
    this.seek(this.run.t[Math.max(0, Math.min(this.run.K - 1, j))]);
  }

  seek(t) {
    this.time = Math.max(this.tStart, Math.min(this.tEnd, t));
    this.redraw();
  }

  select(i) {
    if (i < 0 || i >= this.run.n) return;
    this.scene.selected = i;
    for (const p of this.plots) p.destroy();
    this.selectionBox.replaceChildren();
    const [r, g, b] = robotColorBytes(i);
    this.selectionBox.append(el('div', { class: 'robot-title' }, el('span', { class: 'swatch', style: `background: rgb(${r},${g},${b})` }), ` robot ${i}`,
      this.run.pinned.includes(i) ? ' (pinned: hears the reference)' : ''));
    this.plots = robotPlots(this.selectionBox, this.run, i, this.plotOptions());
    this.redraw();
  }

  // draws the scene at this.time and updates the HUD, the slider and the plots' time lines; while
  // playing, the text and the time lines at most kTextHz times a second (each update repaints
  // them, which a software GL's compositor pays for on the CPU: 2 to 10 ms of a frame)
  redraw(ts = null) {
    const at = this.scene.update(this.time);
    this.scene.render();
    if (ts !== null && this.lastText !== undefined && ts - this.lastText < 1000 / kTextHz) return;
    this.lastText = ts === null ? undefined : ts;
    this.updateHud(at.k);
    this.slider.value = String(this.time);
    this.timeLabel.textContent = `${this.time.toFixed(3)} / ${this.tEnd.toFixed(3)} s`;
    for (const p of [...this.plots, ...this.teamPlots]) p.setTime(this.time);
  }

  updateHud(k) {
    const run = this.run;
    const s = run.summary;
    const n = run.n;
    // the busiest motor against its own robot's limit (a heterogeneous team's differ)
    let aMin = Infinity, aMax = -Infinity, tau = 0;
    for (let i = 0; i < n; ++i) {
      const a = run.cols.alpha[k * n + i];
      aMin = Math.min(aMin, a);
      aMax = Math.max(aMax, a);
      const limit = s.robot_tau_max ? s.robot_tau_max[i] : s.tau_max;
      tau = Math.max(tau, Math.abs(run.cols.tauR[k * n + i]) / limit, Math.abs(run.cols.tauL[k * n + i]) / limit);
    }
    const e = run.cols.E[k];
    const lines = [
      `${s.world}  ${s.law}  ${s.engine}`,
      `t        ${this.time.toFixed(3)} s`,
      s.E0 > 0 ? `E/E0     ${fmt(e / s.E0, 3)}` : `E        ${fmt(e, 3)} rad/s`,
      `alpha    ${fmt(aMin, 3)}${aMax !== aMin ? ' .. ' + fmt(aMax, 3) : ''}`,
      `|tau|max ${fmt(tau, 3)} tau_max`,
    ];
    if (run.has('F')) lines.push(`F        ${fmt(run.cols.F[k], 3)} m`);
    if (s.convergence_time !== null && this.time >= s.convergence_time) lines.push('converged');
    const scale = this.resolution ? this.resolution.scale : 1;
    if (scale < 1) lines.push(`drawn at ${Math.round(100 * scale)} % resolution while playing`);
    this.hud.textContent = lines.join('\n');
  }

  // one animation frame: while playing, time moves on by the wall time since the last frame
  frame(ts) {
    requestAnimationFrame((t) => this.frame(t));
    if (!this.playing) {
      this.lastFrame = null;
      return;
    }
    const t0 = performance.now();
    if (this.lastFrame !== null) {
      this.frameGaps.push(ts - this.lastFrame);
      this.resolution.onFrame(ts - this.lastFrame, ts);
      this.time += ((ts - this.lastFrame) / 1000) * this.speed;
      if (this.time >= this.tEnd) { this.time = this.tEnd; this.pause(); }
    }
    this.lastFrame = ts;
    if (this.playing) this.redraw(ts);  // else pause() has drawn it
    this.frameWork.push(performance.now() - t0);
    if (this.frameGaps.length > 4000) this.frameGaps.splice(0, 2000);
    if (this.frameWork.length > 4000) this.frameWork.splice(0, 2000);
  }

  // the test hook: seek, poses as drawn, the camera, selection, frame times
  hook() {
    const stats = (a) => {
      const s = [...a].sort((x, y) => x - y);
      const q = (f) => (s.length ? s[Math.min(s.length - 1, Math.floor(f * s.length))] : null);
      return {
        count: s.length, mean: s.length ? s.reduce((x, y) => x + y, 0) / s.length : null, p50: q(0.5), p95: q(0.95),
        max: s.length ? s[s.length - 1] : null, over_16_7: s.filter((x) => x > 1000 / 60).length,
      };
    };
    return {
      kind: this.data.kind,
      three: () => this.scene,
      seek: (t) => { this.pause(); this.seek(t); return this.time; },
      time: () => this.time,
      sampleTimes: () => Array.from(this.run.t),
      robotCount: () => this.run.n,
      // the base pose every robot's meshes are composed from, read back from its matrix
      robotPoses: (layer = this.primaryIndex) => this.scene.layers[layer].team.X_WB.map((m) => {
        const e = m.elements;
        return { x: e[12], y: e[13], z: e[14], yaw: Math.atan2(e[1], e[0]) };
      }),
      layerCount: () => this.scene.layers.length,
      setCamera: (mode) => { this.scene.setMode(mode); this.redraw(); },
      camera: () => this.scene.cameraState(),
      select: (i) => this.select(i),
      selected: () => this.scene.selected,
      plotTitles: () => this.plots.map((p) => p.plot.root.querySelector('.u-title')?.textContent || ''),
      plotData: (j) => this.plots[j].plot.data.map((s) => Array.from(s)),
      play: () => this.play(),
      pause: () => this.pause(),
      playing: () => this.playing,
      setSpeed: (s) => { this.speed = s; this.speedSelect.value = String(s); },
      resetFrameStats: () => { this.frameWork = []; this.frameGaps = []; },
      // work_ms: the page's own work per frame (a GL call that waits for the GPU included);
      // interval_ms: from one animation frame to the next while playing
      AdaptiveResolution,  // the class, for a test that drives its own
      frameStats: () => ({ work_ms: stats(this.frameWork), interval_ms: stats(this.frameGaps), resolution: this.resolution.scale }),
      trailPoints: (i) => this.scene.marks.trailLines.points(i),
    };
  }
}
