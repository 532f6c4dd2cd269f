// A sweep page: sweep.md's table of points and sweep.csv's table of runs, both sortable by any
// column, the sweep's t_c plots, and a link to each run's own page.

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

// numbers sort as numbers, text as text, empty cells last either way
function compareCells(a, b) {
  if (a === '' || b === '') return a === b ? 0 : a === '' ? 1 : -1;
  const x = Number(a), y = Number(b);
  if (Number.isFinite(x) && Number.isFinite(y)) return x - y;
  return String(a).localeCompare(String(b));
}

// a table whose header cells sort it (a second click reverses); `cell(row, j)` may return a node
function sortableTable(head, rows, cell = (row, j) => row[j]) {
  const table = el('table', { class: 'sortable' });
  const thead = el('thead');
  const tbody = el('tbody');
  let order = { col: -1, dir: 1 };
  const fill = () => {
    tbody.replaceChildren(...rows.map((row) => el('tr', {}, ...head.map((_, j) => el('td', {}, cell(row, j) ?? '')))));
  };
  const tr = el('tr');
  head.forEach((h, j) => {
    const th = el('th', { title: 'sort by this column' }, h);
    th.addEventListener('click', () => {
      order = { col: j, dir: order.col === j ? -order.dir : 1 };
      rows.sort((a, b) => order.dir * compareCells(a[j], b[j]));
      for (const c of tr.children) c.classList.remove('asc', 'desc');
      th.classList.add(order.dir > 0 ? 'asc' : 'desc');
      fill();
    });
    tr.append(th);
  });
  thead.append(tr);
  table.append(thead, tbody);
  fill();
  return table;
}

export class SweepPage {
  constructor(root, data) {
    const s = data.sweep;
    this.data = data;
    const page = el('div', { class: 'sweep' });
    page.append(el('h1', {}, `sweep ${s.name}`));
    if (s.intro) page.append(el('p', {}, s.intro));
    if (s.points) {
      page.append(el('h2', {}, 'points (sweep.md)'));
      this.pointsTable = sortableTable(s.points.head, s.points.rows);
      page.append(this.pointsTable);
    }
    if (s.plots.length) {
      page.append(el('h2', {}, 'convergence time plots'));
      const box = el('div', { class: 'pngs' });
      for (const p of s.plots) box.append(el('figure', {}, el('img', { src: `data:image/png;base64,${p.png}`, alt: p.name }), el('figcaption', {}, p.name)));
      page.append(box);
    }
    page.append(el('h2', {}, 'runs (sweep.csv)'));
    page.append(el('p', { class: 'hint' }, `A run's page opens from the link; one not yet written is made with \`tocsim view ${s.dir}/runs/NNNN\` (or all of them with \`tocsim view ${s.dir} --all\`).`));
    const head = [...s.runs.head, 'page'];
    const page_col = s.runs.head.length;
    const rows = s.runs.rows.map((r, i) => [...r, s.runs.pages[i]]);
    this.runsTable = sortableTable(head, rows, (row, j) => {
      if (j !== page_col) return row[j];
      const p = row[j];
      return p.written ? el('a', { href: p.href }, 'view') : el('span', { class: 'missing', title: `tocsim view ${p.folder}` }, 'not written');
    });
    page.append(this.runsTable);
    root.append(page);
  }

  hook() {
    const rowsOf = (t) => Array.from(t.querySelectorAll('tbody tr')).map((tr) => Array.from(tr.children).map((td) => td.textContent));
    return {
      kind: 'sweep',
      pointRows: () => (this.pointsTable ? rowsOf(this.pointsTable) : []),
      runRows: () => rowsOf(this.runsTable),
      plotCount: () => this.data.sweep.plots.length,
    };
  }
}
