// While the page plays, a GL that cannot draw a frame in 1/60 s (a software GL on a machine with
// no GPU: SwiftShader in headless Chromium) draws fewer pixels rather than fewer frames, as
// three.js users do with an adaptive pixel ratio: the canvas's drawing buffer is scaled down in
// steps while the mean frame interval of the last kWindow frames is over budget (a mean, so that
// one frame in four dropped counts; a median would not see it), and tried one
// step up again once frames have kept the budget for a while (a step up that misses it waits twice
// as long for the next try). The canvas keeps its size on the page. Paused, the page is drawn at
// full resolution, so what one inspects or screenshots is sharp.
const kBudgetMs = 1000 / 60;
const kWindow = 30;        // frames per decision
const kOverBudget = 1.05;  // a mean above this many budgets steps down
const kStep = 0.85;        // each step scales the buffer's width and height by this
const kMinScale = 0.5;     // never below half the width and height (a quarter of the pixels)
const kHoldMs = 5000;      // frames within budget this long before a step up
const kNotAFrameMs = 250;  // a longer interval is a hidden tab or a stall, not the frame rate

export class AdaptiveResolution {
  // renderer: a THREE.WebGLRenderer
  constructor(renderer) {
    this.renderer = renderer;
    this.base = window.devicePixelRatio || 1;
    this.scale = 1;      // in force now
    this.playScale = 1;  // what playing had reached, restored when play resumes
    this.intervals = [];
    this.since = 0;      // since when every window has kept the budget (ms)
    this.hold = kHoldMs;
    this.lastUp = -Infinity;
  }

  set(scale) {
    if (scale === this.scale) return;
    this.scale = scale;
    this.renderer.setPixelRatio(this.base * scale);
  }

  // one frame interval while playing (ms), at time `now` (ms)
  onFrame(intervalMs, now) {
    if (intervalMs > kNotAFrameMs) return;
    this.intervals.push(intervalMs);
    if (this.intervals.length < kWindow) return;
    const mean = this.intervals.reduce((a, b) => a + b, 0) / this.intervals.length;
    this.intervals = [];
    if (mean > kOverBudget * kBudgetMs && this.scale > kMinScale) {
      // a step up that did not hold: wait longer before the next try
      if (now - this.lastUp < 2 * kWindow * kBudgetMs + this.hold) this.hold = Math.min(8 * kHoldMs, 2 * this.hold);
      this.set(Math.max(kMinScale, this.scale * kStep));
      this.since = now;
    } else if (mean > kOverBudget * kBudgetMs) {
      this.since = now;  // over budget at the lowest scale: the budget was not kept
    } else if (this.scale < 1 && now - this.since >= this.hold) {
      this.set(Math.min(1, this.scale / kStep));
      this.since = now;
      this.lastUp = now;
    }
    this.playScale = this.scale;
  }

  // playing starts: the resolution playing had reached
  playing() {
    this.intervals = [];
    this.set(this.playScale);
  }

  // paused: full resolution (the caller draws the frame again)
  still() {
    this.intervals = [];
    this.set(1);
  }
}
