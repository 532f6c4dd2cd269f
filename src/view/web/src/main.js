// The entry point of the page `tocsim view` writes: reads the embedded data and builds the run,
// compare or sweep page. window.tocsimView is the hook the browser tests drive.
import uplotCss from 'uplot/dist/uPlot.min.css';
import pageCss from './style.css';
import { readPageData } from './data.js';
import { RunPage } from './run_page.js';
import { SweepPage } from './sweep_page.js';

function start() {
  const style = document.createElement('style');
  style.textContent = uplotCss + '\n' + pageCss;
  document.head.append(style);
  const data = readPageData();
  const root = document.getElementById('tocsim-root');
  root.replaceChildren();
  root.className = data.kind === 'sweep' ? 'root-sweep' : 'root-run';
  const page = data.kind === 'sweep' ? new SweepPage(root, data) : new RunPage(root, data);
  window.tocsimView = { ...page.hook(), ready: true };
}

try {
  start();
} catch (e) {
  const root = document.getElementById('tocsim-root');
  if (root) root.textContent = `tocsim view: this page could not be shown: ${e.message}`;
  throw e;
}
