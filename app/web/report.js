// valo's suite report (docs/suite.md, "The report"): a page that needs no network and opens at
// any size. The page's data holds one row per case (app/suite/html_report.cpp): the summary,
// filters and sorting work on those at once. Each mask's metrics and the cases' full records
// are pieces, loaded when shown: scripts in report/data/ that call valoPiece (a page opened from
// disk may load scripts but not fetch files), or inlined in a self-contained report. Images are
// the run's PNGs beside the report, or data: URLs when self-contained. common.js, inlined
// before this script, holds the shared helpers.

const results = data.results;
const cases = data.rows.map((row, index) => {
  const c = {index};
  data.columns.forEach((name, k) => { c[name] = row[k]; });
  return c;
});

// ---- pieces ----------------------------------------------------------------------------------
const pieces = new Map();  // name -> {promise, resolve}

function valoPiece(name, payload) {
  if (!pieces.has(name)) piece(name);
  pieces.get(name).resolve(payload);
}

function piece(name) {
  if (!pieces.has(name)) {
    const entry = {};
    entry.promise = new Promise((resolve, reject) => { entry.resolve = resolve; entry.reject = reject; });
    pieces.set(name, entry);
    if (data.inline) {
      if (name in data.inline) entry.resolve(data.inline[name]);
      else entry.reject(new Error(`piece ${name} is not in the report`));
    } else {
      const script = document.createElement('script');
      script.src = `data/${name}.js`;
      script.onerror = () => entry.reject(new Error(`report/data/${name}.js could not be loaded`));
      document.head.append(script);
    }
  }
  return pieces.get(name).promise;
}

const metrics = {};  // mask -> per case [pixels, ssim, flip, data.stats of each of data.channels]
async function loadMetrics(mask) {
  if (!metrics[mask]) metrics[mask] = await piece(`metrics-${mask}`);
}

async function record(i) {
  return (await piece(`cases-${Math.floor(i / data.block)}`))[i % data.block];
}

function stat(c, mask, channel, name) {
  const m = metrics[mask] && metrics[mask][c.index];
  if (!m) return null;
  if (name === 'pixels') return m[0];
  if (name === 'ssim') return m[1];
  if (name === 'flip') return m[2];
  const s = data.stats.indexOf(name);
  return s < 0 ? null : m[3 + data.channels.indexOf(channel) * data.stats.length + s];
}

function imageUrl(path) {
  if (!data.images) return `../${path}`;
  if (!data.images[path]) throw new Error(`image ${path} is not in the report`);
  return data.images[path];
}

// ---- header ----------------------------------------------------------------------------------
{
  const s = results.summary;
  const ok = s.failed + s.errors + (s.mismatches_failed || 0) === 0;
  document.getElementById('title').textContent = `valo suite “${results.suite.name}”`;
  const counts = document.getElementById('counts');
  counts.append(el('span', {class: ok ? 'pass' : 'fail'}, ok ? 'passed' : 'FAILED'));
  counts.append(` — ${s.cases} cases: ${s.passed} passed, ${s.failed} failed, ${s.errors} could not run; ` +
                `${s.unchanged} unchanged since the last run. References: ${s.references.rendered} rendered, ` +
                `${s.references.cache} from the cache, ${s.references.run} reused within the run` +
                (s.references.cache_discarded ? `; ${s.references.cache_discarded} unreadable or mismatched cache ` +
                                                `entries were discarded and rendered again.` : '.'));
  const more = [s.flaky && `${s.flaky} of the passed flaky`, s.known_failures && `${s.known_failures} known failures`,
                s.warned && `${s.warned} with warnings`, s.mismatches && `mismatch tests: ${s.mismatches_failed} of ${s.mismatches} failed`];
  if (more.some(Boolean)) counts.append(` ${more.filter(Boolean).join('; ')}.`);
  if (results.baseline) counts.append(` Baseline: ${results.baseline.file}.`);
  if (results.complete === false) counts.append(' The run has not finished: these are the cases done so far.');
  const shards = results.shards.map((x) => `${x.index}/${x.count}`).join(', ');
  document.getElementById('footer').textContent =
      `valo ${results.valo.version}, code ${results.valo.code.slice(0, 12)}; suite ${results.suite.file}; ` +
      `shards ${shards}; ${results.seconds.toFixed(1)} s.`;
}

// ---- filters ---------------------------------------------------------------------------------
// The parts of the matrix a case can be filtered and grouped by, and the failed gate term.
const dimensions = ['scene', 'technique', 'lighting', 'backend', 'against'];
const filters = {};  // dimension | 'term' -> <select>
for (const name of [...dimensions, 'term']) {
  const values = name === 'term' ? [...new Set(cases.flatMap((c) => c.failed))].sort()
                                 : [...new Set(cases.map((c) => c[name]))].sort();
  const select = el('select', {id: `filter-${name}`});
  select.append(el('option', {value: ''}, name === 'term' ? 'any' : 'all'));
  for (const v of values) select.append(el('option', {value: v}, v));
  const label = el('label', {}, name === 'term' ? 'Failed term ' : `${name[0].toUpperCase()}${name.slice(1)} `);
  label.append(select);
  document.getElementById('filters').append(label);
  filters[name] = select;
}

function matches(c) {
  const status = document.getElementById('status').value;
  const failed = c.status === 'fail' || c.status === 'error';  // flaky cases are reported, not failing
  if (status === 'failed' ? !failed : status !== 'all' && c.status !== status) return false;
  for (const name of dimensions)
    if (filters[name].value && c[name] !== filters[name].value) return false;
  if (filters.term.value && !c.failed.includes(filters.term.value)) return false;
  const search = document.getElementById('search').value.trim();
  return !search || c.id.includes(search);
}

// Shows the cases of one group (a click in the summary): that filter alone, failures only.
function showGroup(name, value) {
  for (const f of Object.values(filters)) f.value = '';
  document.getElementById('search').value = '';
  document.getElementById('status').value = 'failed';
  filters[name].value = value;
  page = 0;
  rerender();
  document.getElementById('cases').scrollIntoView({behavior: 'smooth'});
}

// ---- the summary -----------------------------------------------------------------------------
function renderSummary() {
  const groups = document.getElementById('groups');
  const table = (title, rows, name) => {
    const t = el('table');
    const head = el('tr');
    head.append(el('th', {class: 'id'}, title), el('th', {}, 'cases'), el('th', {}, 'failed'), el('th', {}, 'errors'));
    t.append(head);
    for (const r of rows) {
      const tr = el('tr', {class: 'group'});
      tr.append(el('td', {class: 'id'}, r.value), el('td', {}, String(r.cases)),
                el('td', {class: r.fail ? 'fail' : ''}, String(r.fail)), el('td', {class: r.error ? 'error' : ''}, String(r.error)));
      tr.addEventListener('click', () => showGroup(name, r.value));
      t.append(tr);
    }
    groups.append(t);
  };
  for (const name of dimensions) {
    const rows = [...groupBy(cases, (c) => c[name])].map(([value, list]) => ({
      value, cases: list.length, fail: list.filter((c) => c.status === 'fail').length,
      error: list.filter((c) => c.status === 'error').length,
    }));
    rows.sort((a, b) => b.fail + b.error - a.fail - a.error || String(a.value).localeCompare(String(b.value)));
    table(name, rows.slice(0, 12), name);
  }
  const terms = new Map();
  for (const c of cases)
    for (const t of c.failed) terms.set(t, (terms.get(t) || 0) + 1);
  const rows = [...terms].sort((a, b) => b[1] - a[1]).slice(0, 12).map(([value, n]) => {
    const holders = cases.filter((c) => c.failed.includes(value));
    return {value, cases: holders.length, fail: n, error: 0};
  });
  if (rows.length) table('failed gate term', rows, 'term');
  else groups.append(el('p', {class: 'note'}, 'No gate term failed.'));
}

// ---- the table of cases ----------------------------------------------------------------------
const metricColumns = ['pixels', 'mae', 'rmse', 'max', 'psnr', 'p99', 'p999', 'relmse', 'smape', 'ssim', 'flip'];
const hasBaseline = Boolean(results.baseline);
const pageSize = 100;
let sortKey = null, sortDescending = false, selected = -1, page = 0;

function value(c, name, mask, channel) {
  switch (name) {
    case 'case': return c.id;
    case 'tess.': return c.tessellation;
    case 'size': return c.width * c.height;
    case 'ms': return c.ms;
    default: return metricColumns.includes(name) ? num(stat(c, mask, channel, name)) : c[name];
  }
}

async function renderTable() {
  const mask = document.getElementById('mask').value;
  const channel = document.getElementById('channel').value;
  await loadMetrics(mask);
  const order = cases.filter(matches);
  if (sortKey) {
    order.sort((a, b) => {
      const x = value(a, sortKey, mask, channel), y = value(b, sortKey, mask, channel);
      const r = typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y));
      return sortDescending ? -r : r;
    });
  }
  const pages = Math.max(1, Math.ceil(order.length / pageSize));
  page = Math.min(Math.max(page, 0), pages - 1);
  document.getElementById('page-info').textContent =
      `${order.length} of ${cases.length} cases; page ${page + 1} of ${pages}`;
  const table = document.getElementById('table');
  table.replaceChildren();
  const head = el('tr');
  const columns = ['status', 'case', 'technique', 'lighting', 'backend', 'tess.', 'size', 'against', ...metricColumns,
                   ...(hasBaseline ? ['change'] : []), 'ms', 'reference'];
  for (const name of columns) {
    const th = el('th', name === 'case' ? {class: 'id'} : {}, name + (sortKey === name ? (sortDescending ? ' ▼' : ' ▲') : ''));
    th.addEventListener('click', () => {
      sortDescending = sortKey === name ? !sortDescending : false;
      sortKey = name;
      renderTable().catch((e) => noteError(String(e)));
    });
    head.append(th);
  }
  table.append(head);
  for (const c of order.slice(page * pageSize, (page + 1) * pageSize)) {
    const tr = el('tr', {class: 'case' + (c.index === selected ? ' selected' : '')});
    tr.append(el('td', {class: c.status}, c.status));
    tr.append(el('td', {class: 'id'}, c.id));
    for (const k of ['technique', 'lighting', 'backend']) tr.append(el('td', {}, c[k]));
    tr.append(el('td', {}, c.tessellation ? String(c.tessellation) : 'scene'));
    tr.append(el('td', {}, `${c.width}×${c.height}`));
    tr.append(el('td', {}, c.against));
    for (const m of metricColumns) tr.append(el('td', {}, fmt(stat(c, mask, channel, m))));
    if (hasBaseline) {
      const change = num(c.change);
      tr.append(el('td', {class: change > 0 ? 'worse' : change < 0 ? 'better' : ''},
                   change === null ? '–' : `${change > 0 ? '+' : ''}${(100 * change).toFixed(1)}%`));
    }
    tr.append(el('td', {}, c.ms === null ? '–' : num(c.ms).toFixed(2)));
    tr.append(el('td', {}, c.reference));
    tr.addEventListener('click', () => {
      showCase(c.index).catch((e) => noteError(String(e)));
      document.getElementById('detail').scrollIntoView({behavior: 'smooth'});
    });
    table.append(tr);
  }
}

const rerender = () => renderTable().catch((e) => noteError(String(e)));
const turn = (to) => () => { page = to(page); rerender(); };
document.getElementById('page-first').addEventListener('click', turn(() => 0));
document.getElementById('page-previous').addEventListener('click', turn((p) => p - 1));
document.getElementById('page-next').addEventListener('click', turn((p) => p + 1));
document.getElementById('page-last').addEventListener('click', turn(() => Infinity));
for (const e of [...Object.values(filters), ...['mask', 'channel', 'status'].map((id) => document.getElementById(id))])
  e.addEventListener('change', () => { page = 0; rerender(); });
document.getElementById('search').addEventListener('input', () => { page = 0; rerender(); });

// ---- one case: the diff viewer, the gates, the baselines ------------------------------------
const viewer = new DiffViewer();

function loadImage(path) {
  return new Promise((resolve, reject) => {
    const img = new Image();
    img.onload = () => resolve(img);
    img.onerror = () => reject(new Error(`image ${path} could not be loaded`));
    img.src = imageUrl(path);
  });
}

const withPixels = new Set(data.pixels || []);  // the cases whose float values the report holds

// The case's record against each baseline it was judged against: each approved record of a
// baseline store (its multiple positives, the one that passed first), or the baseline file.
function showHistory(c) {
  const table = document.getElementById('history');
  const note = document.getElementById('history-note');
  table.replaceChildren();
  const entries = c.baselines || (c.regressions ? [{file: results.baseline && results.baseline.file,
                                                    regressions: c.regressions, pass: c.regressions.every((r) => r.pass)}] : []);
  if (!entries.length) {
    note.textContent = 'The run had no baseline.';
    return;
  }
  note.textContent = c.baseline_status === 'new' ? 'The case is new to the baseline.' :
      'Each approved record of the case, in the order they were tried; the values are the regression terms\' metrics.';
  const terms = [...new Set(entries.flatMap((e) => e.regressions.map((r) => r.term)))];
  const head = el('tr');
  head.append(el('th', {class: 'id'}, 'baseline'), el('th', {}, 'driver'), el('th', {}, 'same pixels'),
              ...terms.map((t) => el('th', {}, t)), el('th', {}, 'result'));
  table.append(head);
  const current = new Map();
  entries.forEach((e, k) => {
    const tr = el('tr');
    tr.append(el('td', {class: 'id'}, `${e.file || ''}${entries.length > 1 ? ` #${k + 1}` : ''}`), el('td', {}, e.driver || ''),
              el('td', {}, e.same_pixels === undefined ? '' : e.same_pixels ? 'yes' : 'no'));
    for (const t of terms) {
      const r = e.regressions.find((x) => x.term === t);
      if (r) current.set(t, r.value);
      const change = r && num(r.change);
      tr.append(el('td', {class: r && !r.pass ? 'fail' : ''},
                   r ? `${fmt(r.baseline)}${change === null ? '' : ` (${change > 0 ? '+' : ''}${(100 * change).toFixed(1)}%)`}` : ''));
    }
    tr.append(el('td', {class: e.pass ? 'pass' : 'fail'}, e.pass ? 'pass' : 'fail'));
    table.append(tr);
  });
  const tr = el('tr');
  tr.append(el('td', {class: 'id'}, 'this run'), el('td', {}, c.realtime ? c.realtime.driver || '' : ''), el('td', {}, ''),
            ...terms.map((t) => el('td', {}, fmt(current.get(t)))), el('td', {class: c.status}, c.status));
  table.append(tr);
}

async function showCase(i) {
  selected = i;
  const c = await record(i);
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
  if (c.error) info.push(`error: ${c.error}`);
  if (c.attempts) info.push(`attempts: ${c.attempts.map((t) => t.status).join(', ')}`);
  for (const w of c.warnings || []) info.push(`warning: ${w}`);  // a renderer's stderr keeps its lines (white-space: pre-wrap)
  document.getElementById('detail-info').textContent = info.join(' · ');

  // A term's result: pass; fail or an unexpected pass (a range's better end), with why; or, for a
  // warn: term, the same as a warning that does not fail the case.
  const gateCell = g => {
    const outcome = g.outcome || (g.pass ? 'pass' : 'fail');
    if (outcome === 'pass') return el('td', {class: 'pass'}, 'pass');
    const text = `${outcome === 'fail' ? 'fail' : 'unexpected pass'} ${g.reason || ''}`;
    return g.warn && g.pass ? el('td', {class: 'warn'}, `warning: ${text}`) : el('td', {class: 'fail'}, text);
  };
  const gates = document.getElementById('gates');
  gates.replaceChildren(el('tr'));
  gates.firstChild.append(el('th', {class: 'id'}, 'term'), el('th', {}, 'value'), el('th', {}, 'baseline'), el('th', {}, 'result'));
  for (const g of [...(c.gates || []), ...(c.regressions || [])]) {
    const tr = el('tr');
    tr.append(el('td', {class: 'id'}, g.term), el('td', {}, fmt(g.value)), el('td', {}, g.baseline === undefined ? '' : fmt(g.baseline)),
              gateCell(g));
    gates.append(tr);
  }
  showHistogram(c);
  showHistory(c);
  rerender();
  // A case that was not compared has no images: the viewer is hidden, not left on another case's.
  const viewerPanel = document.getElementById('viewer');
  viewerPanel.hidden = !c.reference || !c.realtime || !c.files;
  document.getElementById('probe').textContent = viewerPanel.hidden ? 'This case has no images to show.'
                                                                  : 'Move the pointer over an image for the pixel values.';
  if (viewerPanel.hidden) return;
  const paths = [c.reference.png, c.realtime.png, c.files.heatmap, c.files.signed, c.files.ignored];
  const [reference, test, heatmap, signed, ignored] =
      await Promise.all(paths.map((p) => (p ? loadImage(p) : Promise.resolve(null))));
  const values = withPixels.has(i) ? await decodePixels(await piece(`pixels-${i}`)) : null;
  viewer.show({reference, test, heatmap, signed, ignored}, values);
  document.documentElement.dataset.shown = c.id;
}

// ---- plots -----------------------------------------------------------------------------------

function exactCases() {
  const judged = cases.filter((c) => metrics.interior[c.index] && c.ms !== null);
  const exact = judged.filter((c) => c.against === 'exact');
  return exact.length ? exact : judged;
}

function plotTime() {
  const datasets = [...groupBy(exactCases(), (c) => `${c.technique} · ${c.backend}`)].map(([label, list], k) => ({
    label,
    data: list.map((c) => ({x: num(c.ms), y: positive(stat(c, 'interior', 'rgb', 'rmse')), id: c.id}))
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
      // A legend of more lines than fit beside the plot hides it: the tooltips name each point.
      plugins: {legend: {display: datasets.length <= 24, position: 'right', labels: {boxWidth: 10, font: {size: 10}}},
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

// The summary first, from the rows alone; then the table, the plots and the first failing case
// (else the first), which wait for their pieces. <html> records when each was painted
// (data-summary-ms, data-ready-ms: since the page began to load) for the scale benchmark.
const painted = (name) => requestAnimationFrame(() => {
  document.documentElement.dataset[name] = performance.now().toFixed(0);
});
try {
  renderSummary();
  painted('summaryMs');
} catch (e) {
  noteError(String(e && e.stack || e));
}
(async () => {
  await renderTable();
  plotTime();
  plotTessellation();
  const first = Math.max(0, cases.findIndex((c) => c.status === 'fail' || c.status === 'error'));
  if (cases.length) await showCase(first);
  else showHistogram(null);
  document.documentElement.dataset.charts = JSON.stringify(paintedPixels());
  painted('readyMs');
})().catch((e) => noteError(String(e && e.stack || e)));
