// Browser tests of `tocsim view`: the pages it writes, opened from file:// in Debian's chromium
// (headless, software GL), driven through the DevTools protocol with puppeteer-core.
//   node view_test.cjs CASE --modules DIR --chromium BIN --runs DIR
// CASE: run | formation | anomaly | compare | sweep | team | measure. Oracles are the run folders' own files
// (trace.csv read here, independently of the page), the camera's projection computed here, and
// the pixels of a real screenshot. Prints "N passed, N failed" and exits non-zero on a failure.
'use strict';
const fs = require('node:fs');
const path = require('node:path');
const { createRequire } = require('node:module');

const args = process.argv.slice(2);
const testCase = args[0];
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const modules = opt('--modules');
const chromium = opt('--chromium', '/usr/bin/chromium');
const runs = opt('--runs');
const requireModule = createRequire(path.join(path.resolve(modules), 'noop.js'));
const puppeteer = requireModule('puppeteer-core');
const { PNG } = requireModule('pngjs');

// tolerances, each with its reason
const kPoseTol = 1e-6;        // m and rad: the bound; poses are Float64, so exact in fact
const kFloat32Rel = 1e-6;     // plots carry Float32: 2^-24 relative rounding, with margin
const kColorTol = 14;         // of 255 per channel: MSAA edge blending and sRGB round trips
const kViewport = { width: 1280, height: 720, deviceScaleFactor: 1 };
const kTrailS = 2.0;          // s: the page's trail length, as the renderer's
const kTrailEdge = 1e-4;      // s: the trail's end, drawn from Float32 times (2^-24 of 20 s, with margin)
const kTeamFrames = 300;      // animation frames the 100-robot page is played for
const kTeamPlayMs = 40000;    // or at most this long, on a loaded machine (then fewer frames)

let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) {
    passed += 1;
  } else {
    failed += 1;
    console.log(`FAIL: ${what}`);
  }
}

// trace.csv, parsed here: rows by time, each {robot -> row}
function readTrace(dir) {
  const lines = fs.readFileSync(path.join(dir, 'trace.csv'), 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  const byTime = new Map();
  for (let l = 1; l < lines.length; ++l) {
    const f = lines[l].split(',').map(Number);
    const row = Object.fromEntries(head.map((h, j) => [h, f[j]]));
    if (!byTime.has(row.t)) byTime.set(row.t, []);
    byTime.get(row.t)[row.robot] = row;
  }
  return byTime;
}

function angleDiff(a, b) {
  const d = a - b;
  return Math.abs(Math.atan2(Math.sin(d), Math.cos(d)));
}

async function openPage(browser, file) {
  const page = await browser.newPage();
  await page.setViewport(kViewport);
  const errors = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file://') && !r.url().startsWith('data:')) requests.push(r.url()); });
  await page.goto('file://' + path.resolve(file), { waitUntil: 'load' });
  await page.waitForFunction(() => window.tocsimView && window.tocsimView.ready, { timeout: 30000 });
  return { page, errors, requests };
}

function checkClean(p, what) {
  check(p.errors.length === 0, `${what}: no console error (got ${JSON.stringify(p.errors)})`);
  check(p.requests.length === 0, `${what}: no network request (got ${JSON.stringify(p.requests)})`);
}

// after seeking to logged times, every robot's drawn pose is the trace's
async function checkPoses(page, trace, what, layer) {
  const times = await page.evaluate(() => window.tocsimView.sampleTimes());
  const picks = [0, 1, Math.floor(times.length / 3), Math.floor(times.length / 2), times.length - 2, times.length - 1];
  let worst = 0;
  let compared = 0;
  for (const j of picks) {
    const t = times[j];
    await page.evaluate((tt) => window.tocsimView.seek(tt), t);
    const poses = await page.evaluate((l) => window.tocsimView.robotPoses(l), layer);
    const rows = trace.get(t);
    check(rows !== undefined, `${what}: sample time ${t} is a logged time of trace.csv`);
    if (!rows) continue;
    check(poses.length === rows.length, `${what}: ${rows.length} robots drawn`);
    rows.forEach((r, i) => {
      worst = Math.max(worst, Math.abs(poses[i].x - r.x), Math.abs(poses[i].y - r.y), angleDiff(poses[i].yaw, r.yaw));
      compared += 1;
    });
  }
  check(compared > 0 && worst <= kPoseTol, `${what}: poses equal the trace within ${kPoseTol} (worst ${worst} over ${compared})`);
  return worst;
}

// where the page's camera projects a world point, computed here (gluLookAt, gluPerspective)
function project(cam, p) {
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(...a); return a.map((v) => v / l); };
  const f = norm(sub(cam.target, cam.eye));
  const s = norm(cross(f, cam.up));
  const u = cross(s, f);
  const d = sub(p, cam.eye);
  const w = dot(f, d);
  const k = 1 / Math.tan((cam.fov * Math.PI) / 360);
  const nx = (k / cam.aspect) * dot(s, d) / w;
  const ny = k * dot(u, d) / w;
  return [((nx + 1) / 2) * cam.width, ((1 - ny) / 2) * cam.height];
}

const kPalette = [
  [0.89, 0.1, 0.11], [1.0, 0.5, 0.0], [0.17, 0.63, 0.17], [0.58, 0.4, 0.74], [0.09, 0.75, 0.81],
  [0.97, 0.51, 0.75], [0.74, 0.74, 0.13], [0.55, 0.34, 0.29], [0.12, 0.47, 0.71], [0.5, 0.5, 0.5],
].map((c) => c.map((v) => Math.round(v * 255)));

function pixel(png, x, y) {
  const i = (Math.round(y) * png.width + Math.round(x)) * 4;
  return [png.data[i], png.data[i + 1], png.data[i + 2]];
}

function near(a, b) {
  return Math.max(...a.map((v, j) => Math.abs(v - b[j]))) <= kColorTol;
}

// a 3x3 patch: most of its pixels are the colour
function patchIs(png, x, y, rgb) {
  let hits = 0;
  for (let dy = -1; dy <= 1; ++dy) for (let dx = -1; dx <= 1; ++dx) if (near(pixel(png, x + dx, y + dy), rgb)) hits += 1;
  return hits >= 5;
}

// the top camera at time t: each robot's colour where its marker projects; the same colour is
// not found a few marker radii beside it (so the check can fail)
async function checkScreenshot(page, trace, t, what, shotPath) {
  await page.evaluate((tt) => { window.tocsimView.setCamera('top'); window.tocsimView.seek(tt); }, t);
  const cam = await page.evaluate(() => window.tocsimView.camera());
  const box = await page.evaluate(() => { const r = document.querySelector('.view canvas').getBoundingClientRect(); return [r.left, r.top]; });
  const shot = await page.screenshot({ type: 'png' });
  if (shotPath) fs.writeFileSync(shotPath, shot);
  const png = PNG.sync.read(Buffer.from(shot));
  const rows = trace.get(t);
  const pixels = [];
  rows.forEach((r, i) => {
    const [px, py] = project(cam, [r.x, r.y, cam.markerHeight]);
    const x = px + box[0], y = py + box[1];
    pixels.push([x, y]);
    const want = kPalette[i % 10];
    check(x >= 1 && y >= 1 && x < png.width - 1 && y < png.height - 1, `${what}: robot ${i} projects inside the view`);
    check(patchIs(png, x, y, want), `${what}: robot ${i}'s colour ${want} at its projected pixel (${x.toFixed(1)}, ${y.toFixed(1)}), found ${pixel(png, x, y)}`);
    // beside it, outside the marker and the robot: not the robot's colour
    const [qx, qy] = project(cam, [r.x + 3 * cam.markerRadius / 0.3, r.y, 0]);
    const off = [qx + box[0], qy + box[1]];
    check(!patchIs(png, off[0], off[1], want), `${what}: robot ${i}'s colour is not drawn where the robot is not`);
  });
  return { cam, box, pixels };
}

async function runCase(browser) {
  const dir = path.join(runs, 'bullet');
  const trace = readTrace(dir);
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  check(await page.evaluate(() => window.tocsimView.kind) === 'run', 'run page: kind run');
  await checkPoses(page, trace, 'run page');
  // a time between two samples: each robot's drawn position lies between the two samples'
  const times = await page.evaluate(() => window.tocsimView.sampleTimes());
  const j = Math.floor(times.length / 4);
  await page.evaluate((tt) => window.tocsimView.seek(tt), 0.5 * (times[j] + times[j + 1]));
  const mid = await page.evaluate(() => window.tocsimView.robotPoses());
  const a = trace.get(times[j]), b = trace.get(times[j + 1]);
  check(mid.every((m, i) => Math.abs(m.x - 0.5 * (a[i].x + b[i].x)) <= kPoseTol && Math.abs(m.y - 0.5 * (a[i].y + b[i].y)) <= kPoseTol),
    'run page: half-way between two samples, the positions are the samples\' mean');
  const t = times[Math.floor(times.length / 2)];
  const { cam, box, pixels } = await checkScreenshot(page, trace, t, 'run page', opt('--screenshot'));
  // clicking a robot shows its plots, with its trace's values
  const pick = 3;
  await page.mouse.click(pixels[pick][0], pixels[pick][1]);
  check(await page.evaluate(() => window.tocsimView.selected()) === pick, `run page: a click on robot ${pick} selects it`);
  const titles = await page.evaluate(() => window.tocsimView.plotTitles());
  for (const want of ['wheel speeds', 'torques', 'wheel slip', 'pitch and roll']) {
    check(titles.some((s) => s === `robot ${pick}: ${want}`), `run page: robot ${pick}'s ${want} plot is shown (titles ${JSON.stringify(titles)})`);
  }
  const shown = await page.evaluate(() => Array.from(document.querySelectorAll('.selection .uplot')).filter((e) => e.offsetHeight > 50).length);
  check(shown === titles.length, `run page: the ${titles.length} plots are visible (${shown})`);
  const data = await page.evaluate(() => window.tocsimView.plotData(0));
  let worst = 0;
  data[0].forEach((tt, k) => { const r = trace.get(tt)[pick]; worst = Math.max(worst, Math.abs(data[1][k] - r.wR) / Math.max(1e-3, Math.abs(r.wR)), Math.abs(data[2][k] - r.wL) / Math.max(1e-3, Math.abs(r.wL))); });
  check(data[0].length === times.length && worst <= kFloat32Rel, `run page: the wheel-speed plot is robot ${pick}'s trace (worst relative ${worst})`);
  const torque = await page.evaluate(() => window.tocsimView.plotData(1));
  const tauMax = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8')).tau_max;
  check(torque[3].every((v) => Math.abs(v - tauMax) < 1e-12) && torque[4].every((v) => Math.abs(v + tauMax) < 1e-12), 'run page: the torque plot has the +-tau_max lines');
  // a drag does not select; a click on empty ground keeps the selection
  const [ex, ey] = project(cam, [trace.get(t)[0].x + 5, trace.get(t)[0].y + 5, 0]);
  await page.mouse.click(Math.min(box[0] + cam.width - 5, Math.max(box[0] + 5, ex + box[0])), Math.min(cam.height - 5, Math.max(5, ey + box[1])));
  check(await page.evaluate(() => window.tocsimView.selected()) === pick, 'run page: a click on empty ground keeps the selection');
  // the keyboard: right arrow steps one sample
  await page.evaluate((tt) => window.tocsimView.seek(tt), times[10]);
  await page.keyboard.press('ArrowRight');
  check(await page.evaluate(() => window.tocsimView.time()) === times[11], 'run page: the right arrow steps one sample');
  // playing moves time forward and draws frames
  // playing moves time forward and draws frames (how fast is measured, not asserted: the
  // machine may be loaded)
  await page.evaluate(() => { window.tocsimView.setCamera('follow'); window.tocsimView.seek(0); window.tocsimView.resetFrameStats(); window.tocsimView.setSpeed(0.25); window.tocsimView.play(); });
  await page.waitForFunction(() => window.tocsimView.frameStats().work_ms.count >= 3, { timeout: 60000 });
  const stats = await page.evaluate(() => window.tocsimView.frameStats());
  check(await page.evaluate(() => window.tocsimView.time()) > 0, `run page: playing moves time forward (${stats.work_ms.count} frames)`);
  await checkAdaptiveResolution(page);
  checkClean(p, 'run page');
  await page.close();
}

// the page's adaptive resolution: its own instance on a stand-in renderer, fed frame intervals by
// hand (frames over budget step the buffer down, 5 s of windows within budget step it back up, a
// window over budget restarts that wait, a stall is not a frame rate, pause gives full
// resolution, playing again the reduced one); then the page's wiring: after playing and a pause,
// the canvas is at full resolution and the HUD shows the paused time
async function checkAdaptiveResolution(page) {
  const r = await page.evaluate(() => {
    const gl = { ratio: 1, setPixelRatio(x) { this.ratio = x; } };
    const base = window.devicePixelRatio || 1;
    const a = new window.tocsimView.AdaptiveResolution(gl);
    const feed = (ms, t0) => { for (let k = 0; k < 30; ++k) a.onFrame(ms, t0 + ms * k); };
    const out = {};
    a.playing();
    feed(33.3, 1000);  // every frame dropped
    out.down = a.scale;
    out.downRatio = gl.ratio / base;
    feed(16.7, 2000);  // within budget, too soon
    out.soon = a.scale;
    feed(20.0, 4000);  // over budget again at 4 s: one more step down, and the wait starts again
    out.down2 = a.scale;
    feed(16.7, 8000);  // 4 s after that: still too soon
    out.held = a.scale;
    a.onFrame(5000, 9000);  // a stall
    feed(16.7, 9600);  // 5.6 s after the last window over budget
    out.up = a.scale;
    a.still();
    out.still = gl.ratio / base;
    a.playing();
    out.resumed = a.scale;
    return out;
  });
  const near = (x, y) => Math.abs(x - y) < 1e-12;
  check(near(r.down, 0.85) && near(r.downRatio, 0.85), `adaptive resolution: dropped frames step the buffer to 0.85 (${r.down}, pixel ratio ${r.downRatio})`);
  check(near(r.soon, 0.85), `adaptive resolution: no step up within 5 s (${r.soon})`);
  check(near(r.down2, 0.85 * 0.85) && near(r.held, 0.85 * 0.85), `adaptive resolution: a window over budget steps down and restarts the wait (${r.down2}, ${r.held})`);
  check(near(r.up, 0.85), `adaptive resolution: 5 s within budget, a stall ignored, step back up (${r.up})`);
  check(r.still === 1 && near(r.resumed, 0.85), `adaptive resolution: paused at full, playing resumes the reduced scale (${r.still}, ${r.resumed})`);
  // the page: play, pause, and the frame drawn at full resolution with its HUD current
  await page.evaluate(() => { window.tocsimView.seek(0); window.tocsimView.setSpeed(1); window.tocsimView.play(); });
  await new Promise((res) => setTimeout(res, 700));
  const w = await page.evaluate(() => {
    window.tocsimView.pause();
    return { ratio: window.tocsimView.three().renderer.getPixelRatio() / (window.devicePixelRatio || 1),
      time: window.tocsimView.time(), hud: document.querySelector('.hud').textContent };
  });
  check(w.ratio === 1, `adaptive resolution: paused, the page draws at full resolution (${w.ratio})`);
  check(w.hud.includes(`t        ${w.time.toFixed(3)} s`), `paused, the HUD shows the paused time ${w.time.toFixed(3)} (${w.hud.split('\n')[1]})`);
}

// a robot drawn from visual meshes: the page holds the body's triangles as the STL file has them,
// draws each robot where the trace puts it, and in its colour where the camera projects it
async function meshCase(browser) {
  const dir = path.join(runs, 'mesh');
  const trace = readTrace(dir);
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  await checkPoses(page, trace, 'mesh page');
  const stl = fs.readFileSync(path.join(dir, 'meshes', 'burger_base.stl'));
  const triangles = stl.readUInt32LE(80);
  const drawn = await page.evaluate(() => window.tocsimView.three().model.links[0].visuals[0].geom.attributes.position.count);
  check(drawn === 3 * triangles, `mesh page: the body is the STL's ${triangles} triangles (${drawn} vertices drawn)`);
  const times = await page.evaluate(() => window.tocsimView.sampleTimes());
  await checkScreenshot(page, trace, times[Math.floor(times.length / 2)], 'mesh page');
  checkClean(p, 'mesh page');
  await page.close();
}

async function formationCase(browser) {
  const dir = path.join(runs, 'formation');
  const p = await openPage(browser, path.join(dir, 'view.html'));
  await checkPoses(p.page, readTrace(dir), 'formation page');
  const titles = await p.page.evaluate(() => Array.from(document.querySelectorAll('.team .u-title')).map((e) => e.textContent));
  check(titles.includes('formation error F(t)'), `formation page: F(t) is plotted (${JSON.stringify(titles)})`);
  check((await p.page.evaluate(() => document.querySelector('.hud').textContent)).includes('F '), 'formation page: the HUD shows F');
  checkClean(p, 'formation page');
  await p.page.close();
}

// a run stopped by an anomaly: the page names it, and its jump button goes to that moment
async function anomalyCase(browser) {
  const dir = path.join(runs, 'wheelie');
  const a = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8')).anomaly;
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  await checkPoses(page, readTrace(dir), 'anomaly page');
  const text = await page.evaluate(() => document.querySelector('.anomaly').textContent);
  check(text.includes('wheelie') && text.includes(`robot ${a.robot}`) && text.includes(a.detail), `anomaly page: the anomaly's kind, robot and detail are shown (${text})`);
  await page.evaluate(() => window.tocsimView.seek(0));
  await page.click('.anomaly button');
  const t = await page.evaluate(() => window.tocsimView.time());
  const times = await page.evaluate(() => window.tocsimView.sampleTimes());
  check(Math.abs(t - a.t) < 1e-12 || (t === times[times.length - 1] && a.t >= t), `anomaly page: jump goes to t = ${a.t} (at ${t})`);
  check(await page.evaluate(() => window.tocsimView.selected()) === a.robot, 'anomaly page: jump selects the robot');
  checkClean(p, 'anomaly page');
  await page.close();
}

async function compareCase(browser) {
  const dir = path.join(runs, 'compare');
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  check(await page.evaluate(() => window.tocsimView.kind) === 'compare', 'compare page: kind compare');
  check(await page.evaluate(() => window.tocsimView.layerCount()) === 3, 'compare page: three engines drawn');
  // each layer is its own run's trace (the ghosts too); the primary, last, is Bullet
  const names = ['ideal', 'ideal_iw', 'bullet'];
  for (let l = 0; l < 3; ++l) await checkPoses(page, readTrace(path.join(dir, names[l])), `compare page ${names[l]}`, l);
  const legend = await page.evaluate(() => Array.from(document.querySelectorAll('.team .u-legend .u-series th')).map((e) => e.textContent));
  for (const n of names) check(legend.some((s) => s.includes(`E/E0 ${n}`)), `compare page: the error curve of ${n} (${JSON.stringify(legend)})`);
  checkClean(p, 'compare page');
  await page.close();
}

async function sweepCase(browser) {
  const dir = path.join(runs, 'sweep');
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  const csv = fs.readFileSync(path.join(dir, 'sweep.csv'), 'utf8').trim().split('\n');
  const md = fs.readFileSync(path.join(dir, 'sweep.md'), 'utf8').split('\n').filter((l) => l.startsWith('|'));
  check(await page.evaluate(() => window.tocsimView.kind) === 'sweep', 'sweep page: kind sweep');
  const runRows = await page.evaluate(() => window.tocsimView.runRows());
  check(runRows.length === csv.length - 1, `sweep page: one row per run of sweep.csv (${runRows.length})`);
  check((await page.evaluate(() => window.tocsimView.pointRows())).length === md.length - 2, 'sweep page: one row per point of sweep.md');
  const pngs = fs.readdirSync(path.join(dir, 'plots')).filter((f) => f.endsWith('.png')).length;
  check(pngs > 0 && await page.evaluate(() => window.tocsimView.plotCount()) === pngs, `sweep page: the ${pngs} t_c plots`);
  // sorting: click the run header twice: descending
  const headers = await page.$$('table.sortable:last-of-type th');
  await headers[0].click();
  await headers[0].click();
  const sorted = (await page.evaluate(() => window.tocsimView.runRows())).map((r) => Number(r[0]));
  check(sorted.every((v, k) => k === 0 || sorted[k - 1] >= v) && sorted[0] > sorted[sorted.length - 1], `sweep page: sorted by run, descending (${sorted})`);
  // each run's page is linked, and opens
  const hrefs = await page.evaluate(() => Array.from(document.querySelectorAll('table.sortable:last-of-type a')).map((a) => a.href));
  check(hrefs.length === runRows.length, `sweep page: a link to each run's page (${hrefs.length})`);
  checkClean(p, 'sweep page');
  const q = await openPage(browser, new URL(hrefs[0]).pathname);
  check(await q.page.evaluate(() => window.tocsimView.kind) === 'run', 'sweep page: a run\'s link opens its run page');
  checkClean(q, 'a sweep run\'s page');
  await page.close();
}

// the CPU time (ms) the browser's processes have used so far: chromium and its children, from
// Linux's /proc (software GL draws on the CPU, so this is a frame's whole cost, and unlike the
// frame interval it does not grow with the time other work takes the cores)
function browserCpuMs(browser) {
  const tick = 1000 / Number(require('node:child_process').execSync('getconf CLK_TCK').toString());
  const stats = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const text = fs.readFileSync(`/proc/${d}/stat`, 'utf8');
      const f = text.slice(text.lastIndexOf(')') + 2).split(' ');  // from field 3, the state
      stats.set(Number(d), { ppid: Number(f[1]), cpu: Number(f[11]) + Number(f[12]) });
    } catch {
      // a process that ended while the list was read
    }
  }
  let total = 0;
  const todo = [browser.process().pid];
  while (todo.length) {
    const pid = todo.pop();
    total += stats.get(pid)?.cpu || 0;
    for (const [c, st] of stats) if (st.ppid === pid) todo.push(c);
  }
  return total * tick;
}

// the frame-time numbers of a played page, printed (never asserted: the machine may be loaded)
function printFrameStats(what, stats, cpuMs) {
  const f = (o) => `median ${o.p50?.toFixed(1)} ms, p95 ${o.p95?.toFixed(1)} ms, max ${o.max?.toFixed(1)} ms, ${o.over_16_7} of ${o.count} over 16.7 ms`;
  console.log(`${what}: frame interval ${f(stats.interval_ms)}; page work per frame ${f(stats.work_ms)}; ` +
    `chromium's CPU time ${(cpuMs / Math.max(1, stats.interval_ms.count)).toFixed(1)} ms per frame (all its processes)`);
}

// robot i's trail as drawn: each drawn point (alpha > 0) is a sample's position (Float32) at or
// before sample k, and every sample of the last kTrailS seconds is drawn (the ends within a
// Float32 rounding of the times: kTrailEdge)
function checkTrail(points, trace, times, k, now, i, what) {
  const sampleOf = new Map(times.map((t, j) => [Math.fround(t), j]));
  const drawn = points.filter((p) => p.alpha > 0);
  let worst = 0;
  let strays = 0;
  const seen = new Set();
  for (const p of drawn) {
    const j = sampleOf.get(p.t);
    if (j === undefined || j > k || now - times[j] > kTrailS + kTrailEdge) { strays += 1; continue; }
    seen.add(j);
    const r = trace.get(times[j])[i];
    worst = Math.max(worst, Math.abs(p.x - r.x) / Math.max(1, Math.abs(r.x)), Math.abs(p.y - r.y) / Math.max(1, Math.abs(r.y)));
  }
  let missing = 0;
  for (let j = k; j >= 1 && now - times[j] <= kTrailS - kTrailEdge; --j) if (!seen.has(j)) missing += 1;
  check(strays === 0 && missing === 0 && drawn.length > 0, `${what}: robot ${i}'s trail is its last ${kTrailS} s of samples (${drawn.length} drawn, ${missing} missing, ${strays} not)`);
  check(worst <= kFloat32Rel, `${what}: robot ${i}'s trail points are its trace's positions (worst relative ${worst})`);
}

// a 100-robot page played for kTeamFrames animation frames: its frame times printed, then the
// trails, poses, a selected robot's plots and the console checked
async function teamCase(browser) {
  const dir = path.join(runs, 'team');
  const trace = readTrace(dir);
  const t0 = Date.now();
  const p = await openPage(browser, path.join(dir, 'view.html'));
  const { page } = p;
  console.log(`team page: ready ${Date.now() - t0} ms after it started loading`);
  const n = await page.evaluate(() => window.tocsimView.robotCount());
  check(n === 100, `team page: 100 robots (${n})`);
  const times = await page.evaluate(() => window.tocsimView.sampleTimes());
  const cpu0 = browserCpuMs(browser);
  await page.evaluate(() => { window.tocsimView.setCamera('follow'); window.tocsimView.seek(0); window.tocsimView.setSpeed(0.25); window.tocsimView.resetFrameStats(); window.tocsimView.play(); });
  const frames = await page.waitForFunction((m) => window.tocsimView.frameStats().interval_ms.count >= m, { timeout: kTeamPlayMs }, kTeamFrames).then(() => true, () => false);
  await page.evaluate(() => window.tocsimView.pause());
  const stats = await page.evaluate(() => window.tocsimView.frameStats());
  printFrameStats(`team page, ${frames ? kTeamFrames + ' frames' : 'the frames of ' + kTeamPlayMs / 1000 + ' s'} at 0.25x`, stats, browserCpuMs(browser) - cpu0);
  check(stats.interval_ms.count >= 3, `team page: playing draws frames (${stats.interval_ms.count})`);
  // the trails after playing (written slot by slot) and after a seek back (written whole)
  for (const back of [false, true]) {
    const now = back ? times[Math.floor(times.length / 3)] + 0.3 * (times[1] - times[0]) : await page.evaluate(() => window.tocsimView.time());
    if (back) await page.evaluate((tt) => window.tocsimView.seek(tt), now);
    let k = 0;
    while (k + 1 < times.length && times[k + 1] <= now) ++k;
    for (const i of [0, 37, 99]) {
      checkTrail(await page.evaluate((r) => window.tocsimView.trailPoints(r), i), trace, times, k, now, i, `team page ${back ? 'after a seek back' : 'after playing'}`);
    }
  }
  await checkPoses(page, trace, 'team page');
  // a robot's plots: its columns are decoded when it is selected
  await page.evaluate(() => window.tocsimView.select(42));
  const data = await page.evaluate(() => window.tocsimView.plotData(0));
  let worst = 0;
  data[0].forEach((tt, j) => { const r = trace.get(tt)[42]; worst = Math.max(worst, Math.abs(data[1][j] - r.wR) / Math.max(1e-3, Math.abs(r.wR))); });
  check(data[0].length === times.length && worst <= kFloat32Rel, `team page: robot 42's wheel-speed plot is its trace (worst relative ${worst})`);
  checkClean(p, 'team page');
  await page.close();
}

// frame times while playing at 1x (for the README): not asserted
async function measureCase(browser) {
  const t0 = Date.now();
  const p = await openPage(browser, opt('--page'));
  const { page } = p;
  console.log(`page ready in ${Date.now() - t0} ms`);
  if (opt('--camera')) await page.evaluate((m) => window.tocsimView.setCamera(m), opt('--camera'));
  const seconds = Number(opt('--seconds', '10'));
  const cpu0 = browserCpuMs(browser);
  await page.evaluate(() => { window.tocsimView.seek(0); window.tocsimView.resetFrameStats(); window.tocsimView.play(); });
  await new Promise((r) => setTimeout(r, seconds * 1000));
  const stats = await page.evaluate(() => window.tocsimView.frameStats());
  printFrameStats(`${opt('--page')}, ${seconds} s at 1x`, stats, browserCpuMs(browser) - cpu0);
  console.log(JSON.stringify(stats));
  checkClean(p, 'measured page');
  await page.close();
}

async function main() {
  const cases = { run: runCase, mesh: meshCase, formation: formationCase, anomaly: anomalyCase, compare: compareCase, sweep: sweepCase, team: teamCase, measure: measureCase };
  if (!cases[testCase]) throw new Error(`unknown case ${testCase}`);
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files', '--disable-gpu-sandbox',
      // chromium's own frame pacing (a 60 Hz grid: an animation frame once the last one was
      // drawn), so a frame interval is a frame shown; --disable-frame-rate-limit would fire
      // animation frames faster than a software GL draws them and queue the GPU work until one
      // buffer upload blocks for seconds (17 s measured on a 100-robot page)
      '--disable-background-timer-throttling', '--disable-renderer-backgrounding', '--disable-backgrounding-occluded-windows'],
  });
  try {
    await cases[testCase](browser);
  } finally {
    await browser.close();
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.log(`FAIL: ${e.stack || e}`);
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
});
