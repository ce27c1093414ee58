// valo bench's page (docs/bench.md): time against error for one scene, per lighting model.
// common.js, inlined before this script, holds the data and the shared helpers.

const bench = data;
const lightingSelect = document.getElementById('lighting');
for (const name of Object.keys(bench.analysis)) lightingSelect.append(el('option', {}, name));
document.getElementById('title').textContent = `valo bench: ${bench.scene}`;
document.getElementById('subtitle').textContent =
    `${bench.points.length} points, median of ${bench.frames} frames each` +
    (bench.errors.length ? `; ${bench.errors.length} could not run (${bench.errors.map((e) => e.id).join(', ')})` : '');

const pointsOf = (lighting) => bench.points.filter((p) => p.lighting === lighting && positive(p.interior_rmse) !== null);

function scatter(canvasId, name, lighting, x, y, xTitle, yTitle, frontier) {
  const datasets = [...groupBy(pointsOf(lighting), (p) => `${p.technique} · ${p.backend}`)].map(([label, list], k) => ({
    label,
    data: list.map((p) => ({x: x(p), y: y(p), id: p.id})).sort((a, b) => a.x - b.x),
    backgroundColor: palette[k % palette.length],
    borderColor: palette[k % palette.length],
    showLine: !frontier,
  }));
  if (frontier) {
    const front = pointsOf(lighting).filter((p) => p.pareto).sort((a, b) => x(a) - x(b));
    datasets.push({label: 'Pareto frontier', data: front.map((p) => ({x: x(p), y: y(p), id: p.id})), showLine: true,
                   borderColor: '#1f2328', backgroundColor: '#1f2328', pointRadius: 0, borderDash: [4, 3]});
  }
  if (charts[name]) charts[name].destroy();
  charts[name] = new Chart(document.getElementById(canvasId), {
    type: 'scatter',
    data: {datasets},
    options: {
      scales: {x: {type: 'logarithmic', title: {display: true, text: xTitle}},
               y: {type: 'logarithmic', title: {display: true, text: yTitle}}},
      plugins: {tooltip: {callbacks: {label: (t) => `${t.raw.id}: (${fmt(t.raw.x)}, ${fmt(t.raw.y)})`}}},
    },
  });
}

function table(id, head, rows) {
  const t = document.getElementById(id);
  t.replaceChildren();
  const tr = el('tr');
  head.forEach((h, i) => tr.append(el('th', i === 0 ? {class: 'id'} : {}, h)));
  t.append(tr);
  for (const row of rows) {
    const r = el('tr');
    row.forEach((v, i) => r.append(el('td', i === 0 ? {class: 'id'} : {}, typeof v === 'string' ? v : fmt(v))));
    t.append(r);
  }
}

function render() {
  const lighting = lightingSelect.value;
  const a = bench.analysis[lighting];
  scatter('plot-pareto', 'pareto', lighting, (p) => p.frame_ms, (p) => num(p.interior_rmse), 'frame time (ms, median)', 'interior RMSE', true);
  scatter('plot-error', 'error', lighting, (p) => p.triangles, (p) => num(p.interior_rmse), 'triangles', 'interior RMSE', false);
  scatter('plot-time', 'time', lighting, (p) => p.triangles, (p) => p.frame_ms, 'triangles', 'frame time (ms, median)', false);
  table('cheapest', ['interior RMSE below', 'cheapest point', 'frame ms', 'its RMSE'],
        a.cheapest_below.map((c) => [fmt(c.target), c.point || 'none reaches it', c.frame_ms ?? '–', c.interior_rmse ?? '–']));
  const techniques = [...new Set(a.equal_error.flatMap((e) => Object.keys(e.techniques)))];
  table('equal', ['interior RMSE', ...techniques.flatMap((t) => [`${t} triangles`, `${t} ms`, `${t} / phong`])],
        a.equal_error.map((e) => [fmt(e.target), ...techniques.flatMap((t) => {
          const r = e.techniques[t];
          return r && r.reached ? [Math.round(r.triangles), r.frame_ms, r.triangles_over_phong ?? '–'] : ['not reached', '–', '–'];
        })]));
  table('points', ['point', 'triangles', 'frame ms', 'vertex', 'setup', 'raster', 'shade', 'interior RMSE', 'interior max',
                   'FLIP mean', 'silhouette px', 'Pareto'],
        pointsOf(lighting).map((p) => [p.id, p.triangles, p.frame_ms, p.stages_ms.vertex, p.stages_ms.setup, p.stages_ms.raster,
                                       p.stages_ms.shade, p.interior_rmse, p.interior_max, p.flip_mean, p.silhouette_pixels,
                                       p.pareto ? 'yes' : '']));
  document.documentElement.dataset.charts = JSON.stringify(paintedPixels());
}

lightingSelect.addEventListener('change', render);
try {
  render();
} catch (e) {
  noteError(String(e && e.stack || e));
}
document.getElementById('footer').textContent = `bench.json schema ${bench.schema}`;
