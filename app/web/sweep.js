// valo figures --sweep's page (docs/figures.md): each claim's measure against the triangle count,
// with its criterion's bound. common.js, inlined before this script, holds the data and helpers.

const sweep = data;
document.getElementById('subtitle').textContent = `${sweep.command}: ${sweep.claims.length} claims`;
const verdictColour = {'supports': '#1a7f37', 'contradicts': '#cf222e', 'not distinguishable': '#bf8700',
                       'not applicable': '#57606a'};

function plot(claim, k) {
  const canvas = el('canvas', {id: `plot-${k}`});
  const chartBox = el('div', {class: 'chart'});
  chartBox.append(canvas);
  const figure = el('figure');
  figure.append(el('figcaption', {}, `${claim.claim} — ${claim.measure}, bound ${fmt(claim.bound)}`), chartBox);
  document.getElementById('plots').append(figure);
  const points = claim.points.filter((p) => Number.isFinite(num(p.value)))
                     .map((p) => ({x: p.triangles, y: num(p.value), verdict: p.verdict, n: p.tessellation}));
  const xs = points.map((p) => p.x);
  charts[`claim-${k}`] = new Chart(canvas, {
    type: 'scatter',
    data: {datasets: [
      {label: 'measured', data: points, showLine: true, borderColor: '#0969da',
       pointBackgroundColor: points.map((p) => verdictColour[p.verdict] || '#0969da'), pointRadius: 5},
      {label: 'criterion bound', data: xs.length ? [{x: Math.min(...xs), y: claim.bound}, {x: Math.max(...xs), y: claim.bound}] : [],
       showLine: true, borderColor: '#1f2328', borderDash: [4, 3], pointRadius: 0},
    ]},
    options: {
      scales: {x: {type: 'logarithmic', title: {display: true, text: 'triangles'}},
               y: {title: {display: true, text: claim.measure}}},
      plugins: {tooltip: {callbacks: {label: (t) => t.raw.n === undefined ? `bound ${fmt(t.raw.y)}`
                                                  : `${t.raw.n} segments, ${t.raw.x} triangles: ${fmt(t.raw.y)} (${t.raw.verdict})`}}},
    },
  });
}

function render() {
  sweep.claims.forEach(plot);
  const t = document.getElementById('points');
  const head = el('tr');
  for (const h of ['claim', 'segments', 'triangles', 'measure', 'bound', 'verdict', 'folder']) head.append(el('th', {}, h));
  t.append(head);
  for (const c of sweep.claims)
    for (const p of c.points) {
      const r = el('tr');
      for (const v of [c.claim, p.tessellation, p.triangles, fmt(p.value), fmt(c.bound), p.verdict, p.folder])
        r.append(el('td', {}, String(v)));
      t.append(r);
    }
  document.documentElement.dataset.charts = JSON.stringify(paintedPixels());
}

try {
  render();
} catch (e) {
  noteError(String(e && e.stack || e));
}
document.getElementById('footer').textContent = `sweep.json schema ${sweep.schema}`;
