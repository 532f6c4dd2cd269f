// Time plots (uPlot), linked: one cursor across them (uPlot's sync), a vertical line at the
// page's current time, and a click on a plot seeks to the time under the pointer.
import uPlot from 'uplot';

const kSync = uPlot.sync('tocsim');

const kColors = {
  right: '#d62728', left: '#1f77b4', refR: '#d62728', refL: '#1f77b4', limit: '#555',
};

// one linked time plot in `parent`; series: [{label, values, stroke, dash}]
export class TimePlot {
  constructor(parent, { title, unit, t, series, log = false, width = 400, height = 150, onSeek }) {
    this.box = document.createElement('div');
    this.box.className = 'plot';
    parent.appendChild(this.box);
    const opts = {
      title, width, height,
      cursor: { sync: { key: kSync.key }, drag: { x: true, y: false } },
      scales: { x: { time: false }, y: log ? { distr: 3 } : {} },
      axes: [{ label: 't (s)', size: 32 }, {
        label: unit, size: 56,
        values: log ? (u, vals) => vals.map((v) => (v === null ? '' : v.toExponential(0))) : undefined,
      }],
      legend: { live: true },
      series: [{ label: 't' }, ...series.map((s) => ({
        label: s.label, stroke: s.stroke, width: s.width || 1.25, dash: s.dash, points: { show: false },
      }))],
    };
    this.plot = new uPlot(opts, [t, ...series.map((s) => s.values)], this.box);
    this.line = document.createElement('div');
    this.line.className = 'plot-now';
    this.plot.over.appendChild(this.line);
    this.lineX = null;
    this.plot.over.addEventListener('click', () => {
      const left = this.plot.cursor.left;
      if (left >= 0 && onSeek) onSeek(this.plot.posToVal(left, 'x'));
    });
    this.series = series;
  }

  // the current-time line, at time t (s): a transform only, no redraw of the plot and no read of
  // the layout (a read after the page's writes would force a layout every frame); the line is
  // the plot area's height by its style
  setTime(t) {
    const x = Math.round(this.plot.valToPos(t, 'x') * 4) / 4;
    if (x === this.lineX) return;
    this.lineX = x;
    this.line.style.transform = `translateX(${x}px)`;
  }

  setSize(width) {
    this.plot.setSize({ width, height: this.plot.height });
  }

  destroy() {
    this.plot.destroy();
    this.box.remove();
  }
}

// a flat line at value v over the time axis t
function level(t, v) {
  return new Array(t.length).fill(v);
}

// the plots of one robot: wheel speeds against the reference, torques with +-tau_max, slip, tilt
export function robotPlots(parent, run, i, opts) {
  const t = Array.from(run.t);
  const plots = [];
  // a heterogeneous team: the robot's own limit and, with wheels that differ, its own reference
  // wheel speeds (the team's over its r_i / r)
  const tauMax = run.summary.robot_tau_max ? run.summary.robot_tau_max[i] : run.summary.tau_max;
  const scale = run.summary.wheel_radius_scale ? run.summary.wheel_radius_scale[i] : 1;
  const refR = run.has('wR_ref') ? run.series('wR_ref', i) : Array.from(run.cols.qR, (v) => v / scale);
  const refL = run.has('wL_ref') ? run.series('wL_ref', i) : Array.from(run.cols.qL, (v) => v / scale);
  plots.push(new TimePlot(parent, {
    ...opts, title: `robot ${i}: wheel speeds`, unit: 'rad/s', t,
    series: [
      { label: 'wR', values: run.series('wR', i), stroke: kColors.right },
      { label: 'wL', values: run.series('wL', i), stroke: kColors.left },
      { label: 'wR ref', values: refR, stroke: kColors.refR, dash: [6, 4] },
      { label: 'wL ref', values: refL, stroke: kColors.refL, dash: [2, 3] },
    ],
  }));
  plots.push(new TimePlot(parent, {
    ...opts, title: `robot ${i}: torques`, unit: 'N m', t,
    series: [
      { label: 'tauR', values: run.series('tauR', i), stroke: kColors.right },
      { label: 'tauL', values: run.series('tauL', i), stroke: kColors.left },
      { label: '+tau_max', values: level(t, tauMax), stroke: kColors.limit, dash: [4, 4] },
      { label: '-tau_max', values: level(t, -tauMax), stroke: kColors.limit, dash: [4, 4] },
    ],
  }));
  if (run.has('slipR')) {
    plots.push(new TimePlot(parent, {
      ...opts, title: `robot ${i}: wheel slip`, unit: 'm/s', t,
      series: [
        { label: 'slipR', values: run.series('slipR', i), stroke: kColors.right },
        { label: 'slipL', values: run.series('slipL', i), stroke: kColors.left },
      ],
    }));
  }
  if (run.has('pitch') && run.summary.engine === 'bullet') {
    const deg = (name) => run.series(name, i).map((v) => (v * 180) / Math.PI);
    plots.push(new TimePlot(parent, {
      ...opts, title: `robot ${i}: pitch and roll`, unit: 'deg', t,
      series: [
        { label: 'pitch', values: deg('pitch'), stroke: '#9467bd' },
        { label: 'roll', values: deg('roll'), stroke: '#8c564b' },
      ],
    }));
  }
  return plots;
}

const kRunColors = ['#222', '#d62728', '#1f77b4', '#2ca02c', '#ff7f0e'];

// the team's error E(t) / E0 on a log axis with the convergence band; one line per run
export function teamPlots(parent, runs, opts) {
  const plots = [];
  const base = runs[0];
  const t = Array.from(base.t);
  // every run on the first run's time axis (a compare folder's runs share dt and the log rate;
  // a run that stopped early has no values after its end)
  const onAxis = (run, col) => {
    const out = new Array(t.length).fill(null);
    for (let k = 0; k < t.length; ++k) {
      const j = run.locate(t[k]).k;
      if (run.t[j] === t[k]) out[k] = col[j];
    }
    return out;
  };
  const positive = (v) => (v === null ? null : Math.max(v, 1e-12));
  const series = runs.map((r, j) => {
    const e0 = r.summary.E0 > 0 ? r.summary.E0 : 1;
    return { label: `E/E0 ${r.label}`, values: onAxis(r, r.cols.E).map((v) => positive(v === null ? null : v / e0)), stroke: kRunColors[j % kRunColors.length] };
  });
  series.push({ label: 'tol', values: level(t, base.summary.tol), stroke: '#888', dash: [4, 4] });
  plots.push(new TimePlot(parent, { ...opts, title: 'team error E(t) / E0', unit: 'E / E0', t, series, log: true }));
  if (base.has('F')) {
    const tol = base.formation ? base.formation.tol : 0.02;
    plots.push(new TimePlot(parent, {
      ...opts, title: 'formation error F(t)', unit: 'm', t, log: true,
      series: [
        { label: 'F', values: Array.from(base.cols.F).map(positive), stroke: '#222' },
        { label: 'tol', values: level(t, tol), stroke: '#888', dash: [4, 4] },
      ],
    }));
  }
  return plots;
}
