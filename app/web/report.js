// valo's suite report (docs/suite.md, "Report"): a page that needs no network. The results and
// every image arrive inlined (images as data: URLs, so canvases can read their pixels from a
// file:// page); common.js, inlined before this script, holds the shared helpers.

const results = data.results;
const cases = results.cases;

function stat(c, mask, channel, name) {
  const m = c.metrics && c.metrics[mask];
  if (!m) return null;
  if (name === 'ssim') return m.ssim;
  if (name === 'flip') return m.flip ? m.flip.mean : null;
  if (name === 'pixels') return m.pixels;
  return m[channel] ? m[channel][name] : null;
}

// ---- header ----------------------------------------------------------------------------------
{
  const s = results.summary;
  const ok = s.failed + s.errors === 0;
  document.getElementById('title').textContent = `valo suite “${results.suite.name}”`;
  const counts = document.getElementById('counts');
  counts.append(el('span', {class: ok ? 'pass' : 'fail'}, ok ? 'passed' : 'FAILED'));
  counts.append(` — ${s.cases} cases: ${s.passed} passed, ${s.failed} failed, ${s.errors} could not run; ` +
                `${s.unchanged} unchanged since the last run. References: ${s.references.rendered} rendered, ` +
                `${s.references.cache} from the cache, ${s.references.run} reused within the run` +
                (s.references.cache_discarded ? `; ${s.references.cache_discarded} unreadable or mismatched cache ` +
                                                `entries were discarded and rendered again.` : '.'));
  if (results.baseline) counts.append(` Baseline: ${results.baseline.file}.`);
  const shards = results.shards.map((x) => `${x.index}/${x.count}`).join(', ');
  document.getElementById('footer').textContent =
      `valo ${results.valo.version}, code ${results.valo.code.slice(0, 12)}; suite ${results.suite.file}; ` +
      `shards ${shards}; ${results.seconds.toFixed(1)} s.`;
}

// ---- the table of cases ----------------------------------------------------------------------
const metricColumns = ['pixels', 'mae', 'rmse', 'max', 'psnr', 'p99', 'p999', 'relmse', 'smape', 'ssim', 'flip'];
const hasBaseline = Boolean(results.baseline);
let sortKey = null, sortDescending = false, selected = -1;

function regressionChange(c) {
  const r = (c.regressions || []).find((x) => x.change !== undefined && x.change !== null);
  return r ? num(r.change) : null;
}

function renderTable() {
  const mask = document.getElementById('mask').value;
  const channel = document.getElementById('channel').value;
  const onlyFailed = document.getElementById('filter').value === 'fail';
  const table = document.getElementById('table');
  table.replaceChildren();
  const head = el('tr');
  const columns = ['status', 'case', 'technique', 'lighting', 'backend', 'tess.', 'size', 'against', ...metricColumns,
                   ...(hasBaseline ? ['change'] : []), 'ms', 'reference'];
  for (const name of columns) {
    const th = el('th', name === 'case' ? {class: 'id'} : {}, name);
    th.addEventListener('click', () => { sortDescending = sortKey === name ? !sortDescending : false; sortKey = name; renderTable(); });
    head.append(th);
  }
  table.append(head);
  const value = (c, name) => {
    switch (name) {
      case 'status': return c.status;
      case 'case': return c.id;
      case 'tess.': return c.tessellation;
      case 'size': return c.width * c.height;
      case 'change': return regressionChange(c);
      case 'ms': return c.realtime ? c.realtime.ms : null;
      case 'reference': return c.reference ? c.reference.source : (c.incremental ? 'unchanged' : '');
      default: return metricColumns.includes(name) ? num(stat(c, mask, channel, name)) : c[name];
    }
  };
  let order = cases.map((c, i) => i).filter((i) => !onlyFailed || cases[i].status !== 'pass');
  if (sortKey) {
    order.sort((a, b) => {
      const x = value(cases[a], sortKey), y = value(cases[b], sortKey);
      const r = typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y));
      return sortDescending ? -r : r;
    });
  }
  for (const i of order) {
    const c = cases[i];
    const tr = el('tr', {class: 'case' + (i === selected ? ' selected' : '')});
    tr.append(el('td', {class: c.status}, c.status));
    tr.append(el('td', {class: 'id'}, c.id));
    for (const k of ['technique', 'lighting', 'backend']) tr.append(el('td', {}, c[k]));
    tr.append(el('td', {}, c.tessellation ? String(c.tessellation) : 'scene'));
    tr.append(el('td', {}, `${c.width}×${c.height}`));
    tr.append(el('td', {}, c.against));
    for (const m of metricColumns) tr.append(el('td', {}, fmt(stat(c, mask, channel, m))));
    if (hasBaseline) {
      const change = regressionChange(c);
      tr.append(el('td', {class: change > 0 ? 'worse' : change < 0 ? 'better' : ''},
                   change === null ? '–' : `${change > 0 ? '+' : ''}${(100 * change).toFixed(1)}%`));
    }
    tr.append(el('td', {}, c.realtime ? c.realtime.ms.toFixed(2) : '–'));
    tr.append(el('td', {}, value(c, 'reference')));
    tr.addEventListener('click', () => {
      showCase(i).catch((e) => noteError(String(e)));
      document.getElementById('detail').scrollIntoView({behavior: 'smooth'});
    });
    table.append(tr);
  }
}

// ---- one case: images, pixel probe, gates ----------------------------------------------------
const views = {toggle: document.getElementById('view-toggle'), heatmap: document.getElementById('view-heatmap'),
               signed: document.getElementById('view-signed')};
const pixels = {};  // 'reference' | 'test' -> ImageData of the case on show
let showingTest = false;

function loadImage(path) {
  return new Promise((resolve, reject) => {
    if (!data.images[path]) { reject(new Error(`image ${path} is not in the report`)); return; }
    const img = new Image();
    img.onload = () => resolve(img);
    img.onerror = () => reject(new Error(`image ${path} could not be decoded`));
    img.src = data.images[path];
  });
}

function imageData(img) {
  const canvas = document.createElement('canvas');
  canvas.width = img.width, canvas.height = img.height;
  const g = canvas.getContext('2d', {willReadFrequently: true});
  g.drawImage(img, 0, 0);
  return g.getImageData(0, 0, img.width, img.height);
}

function paint(canvas, img) {
  canvas.width = img.width, canvas.height = img.height;
  canvas.getContext('2d').putImageData(img instanceof ImageData ? img : imageData(img), 0, 0);
}

// The first image shows the reference; while the pointer is over it, the realtime image (a
// hover flip); a click swaps which one is shown at rest.
let hovering = false;
function drawToggle() {
  const test = showingTest !== hovering;
  const which = test ? 'test' : 'reference';
  if (pixels[which]) paint(views.toggle, pixels[which]);
  document.getElementById('toggle-label').textContent =
      `${test ? 'realtime' : 'reference'} (hover: ${test ? 'reference' : 'realtime'}; click: swap)`;
}

const srgbToLinear = (v) => { v /= 255; return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };

function probe(event) {
  const canvas = event.currentTarget;
  const x = Math.floor(event.offsetX * canvas.width / canvas.clientWidth);
  const y = Math.floor(event.offsetY * canvas.height / canvas.clientHeight);
  const ref = pixels.reference, test = pixels.test;
  if (!ref || x < 0 || y < 0 || x >= ref.width || y >= ref.height) return;
  const i = 4 * (y * ref.width + x);
  const rgb = (d) => [0, 1, 2].map((k) => srgbToLinear(d.data[i + k]).toFixed(4)).join(' ');
  const srgb = (d) => [0, 1, 2].map((k) => d.data[i + k]).join(' ');
  document.getElementById('probe').textContent =
      `pixel (${x}, ${y})   reference ${rgb(ref)}   realtime ${rgb(test)}   (linear, from the 8-bit PNGs)\n` +
      `                 sRGB      ${srgb(ref)}            ${srgb(test)}      exact values: the EXRs`;
}

for (const canvas of Object.values(views)) canvas.addEventListener('mousemove', probe);
views.toggle.addEventListener('click', () => { showingTest = !showingTest; drawToggle(); });
views.toggle.addEventListener('mouseenter', () => { hovering = true; drawToggle(); });
views.toggle.addEventListener('mouseleave', () => { hovering = false; drawToggle(); });

async function showCase(i) {
  selected = i;
  const c = cases[i];
  document.getElementById('detail').hidden = false;
  document.getElementById('detail-title').textContent = c.id;
  const info = [`status ${c.status}`, `gate ${c.gate || '(none)'}`];
  if (c.reference) {
    info.push(`reference ${c.reference.name} (${c.reference.source})`);
    if (c.reference.cache_discarded) info.push(`cache entry discarded: ${c.reference.cache_discarded}`);
  }
  if (c.realtime) info.push(`realtime ${c.realtime.ms.toFixed(2)} ms per frame, ${c.realtime.drawn} triangles drawn`);
  if (c.external) {
    const e = c.external;
    const end = e.timed_out ? 'timed out' : e.exit_code === null ? `killed by signal ${e.signal}` : `exit ${e.exit_code}`;
    info.push(`external renderer ${e.renderer}: ${end} after ${e.seconds.toFixed(2)} s`);
    if (e.coverage_from_reference) info.push('its image has no A channel: the reference\'s coverage was used');
  }
  if (c.error) info.push(`error: ${c.error}`);  // a renderer's stderr keeps its lines (white-space: pre-wrap)
  document.getElementById('detail-info').textContent = info.join(' · ');

  const gates = document.getElementById('gates');
  gates.replaceChildren(el('tr'));
  gates.firstChild.append(el('th', {class: 'id'}, 'term'), el('th', {}, 'value'), el('th', {}, 'baseline'), el('th', {}, 'result'));
  for (const g of [...(c.gates || []), ...(c.regressions || [])]) {
    const tr = el('tr');
    tr.append(el('td', {class: 'id'}, g.term), el('td', {}, fmt(g.value)), el('td', {}, g.baseline === undefined ? '' : fmt(g.baseline)),
              el('td', {class: g.pass ? 'pass' : 'fail'}, g.pass ? 'pass' : `fail ${g.reason || ''}`));
    gates.append(tr);
  }
  showHistogram(c);
  renderTable();
  if (!c.reference || !c.realtime || !c.files) return;
  const [ref, test, heat, signed] = await Promise.all(
      [c.reference.png, c.realtime.png, c.files.heatmap, c.files.signed].map(loadImage));
  pixels.reference = imageData(ref);
  pixels.test = imageData(test);
  paint(views.heatmap, heat);
  paint(views.signed, signed);
  drawToggle();
  document.documentElement.dataset.shown = c.id;
}

// ---- plots -----------------------------------------------------------------------------------

function exactCases() {
  const judged = cases.filter((c) => c.metrics && c.realtime);
  const exact = judged.filter((c) => c.against === 'exact');
  return exact.length ? exact : judged;
}



function plotTime() {
  const datasets = [...groupBy(exactCases(), (c) => `${c.technique} · ${c.backend}`)].map(([label, list], k) => ({
    label,
    data: list.map((c) => ({x: c.realtime.ms, y: positive(stat(c, 'interior', 'rgb', 'rmse')), id: c.id}))
              .filter((p) => p.y !== null),
    backgroundColor: palette[k % palette.length],
  }));
  charts.time = new Chart(document.getElementById('plot-time'), {
    type: 'scatter',
    data: {datasets},
    options: {
      scales: {x: {title: {display: true, text: 'realtime frame time (ms, median)'}},
               y: {type: 'logarithmic', title: {display: true, text: 'interior RMSE'}}},
      plugins: {tooltip: {callbacks: {label: (t) => `${t.raw.id}: ${fmt(t.raw.y)} at ${t.raw.x.toFixed(2)} ms`}}},
    },
  });
}

function plotTessellation() {
  const tessellated = exactCases().filter((c) => c.tessellation > 0);
  const datasets = [...groupBy(tessellated, (c) => `${c.scene} · ${c.technique} · ${c.lighting} · ${c.backend}`)].map(
      ([label, list], k) => ({
        label,
        data: list.map((c) => ({x: c.tessellation, y: positive(stat(c, 'interior', 'rgb', 'rmse')), id: c.id}))
                  .filter((p) => p.y !== null).sort((a, b) => a.x - b.x),
        borderColor: palette[k % palette.length],
        backgroundColor: palette[k % palette.length],
        showLine: true,
      }));
  charts.tessellation = new Chart(document.getElementById('plot-tessellation'), {
    type: 'scatter',
    data: {datasets},
    options: {
      scales: {x: {type: 'logarithmic', title: {display: true, text: 'tessellation (segments)'}},
               y: {type: 'logarithmic', title: {display: true, text: 'interior RMSE'}}},
      plugins: {legend: {position: 'right', labels: {boxWidth: 10, font: {size: 10}}},
                tooltip: {callbacks: {label: (t) => `${t.raw.id}: ${fmt(t.raw.y)}`}}},
    },
  });
}

function histogramBins(h) {
  const labels = ['0'], counts = [h.zero];
  labels.push(`<1e${h.log10_min}`), counts.push(h.below);
  h.counts.forEach((n, b) => { labels.push(`1e${(h.log10_min + b / h.bins_per_decade).toFixed(2)}`); counts.push(n); });
  labels.push(`≥1e${h.log10_max}`), counts.push(h.above);
  return {labels, counts};
}

function showHistogram(c) {
  document.getElementById('histogram-case').textContent = c ? c.id : '(no case)';
  const bins = c && c.histogram ? histogramBins(c.histogram) : {labels: [], counts: []};
  if (charts.histogram) {
    charts.histogram.data.labels = bins.labels;
    charts.histogram.data.datasets[0].data = bins.counts;
    charts.histogram.update();
    return;
  }
  charts.histogram = new Chart(document.getElementById('plot-histogram'), {
    type: 'bar',
    data: {labels: bins.labels, datasets: [{label: 'pixels', data: bins.counts, backgroundColor: '#8250df'}]},
    options: {scales: {x: {title: {display: true, text: '|Δ| (bin start, max over R, G, B)'}},
                       y: {type: 'logarithmic', title: {display: true, text: 'pixels'}}},
              plugins: {legend: {display: false}}},
  });
}


for (const id of ['mask', 'channel', 'filter']) document.getElementById(id).addEventListener('change', renderTable);
try {
  renderTable();
  plotTime();
  plotTessellation();
  // The first failing case, else the first: the detail view always shows something.
  const first = Math.max(0, cases.findIndex((c) => c.status !== 'pass'));
  showHistogram(cases[first]);
  if (cases.length) showCase(first).catch((e) => noteError(String(e)));
} catch (e) {
  noteError(String(e && e.stack || e));
}
document.documentElement.dataset.charts = JSON.stringify(paintedPixels());
