// What every valo page shares (app/web/web_page.hpp): the data, the error record, number
// formatting and the plot helpers. Chart.js is inlined before this script, the page's own after.
//
// For the browser tests and for anyone debugging a page, <html> carries data-errors (errors
// seen: uncaught exceptions and console.error calls) and data-charts (painted pixels per chart).
'use strict';

const valoErrors = [];
function noteError(message) {
  valoErrors.push(message);
  document.documentElement.dataset.errors = String(valoErrors.length);
  document.documentElement.dataset.errorMessages = valoErrors.join(' | ');
}
document.documentElement.dataset.errors = '0';
window.addEventListener('error', (e) => noteError(String(e.message)));
window.addEventListener('unhandledrejection', (e) => noteError(String(e.reason)));
const consoleError = console.error.bind(console);
console.error = (...args) => { noteError(args.map(String).join(' ')); consoleError(...args); };

const data = JSON.parse(document.getElementById('valo-data').textContent);
const charts = {};  // name -> Chart, for paintedPixels()

// Values as results.json stores them: numbers, or "nan" / "inf" / "-inf".
function num(v) {
  if (typeof v === 'number') return v;
  if (v === 'nan') return NaN;
  if (v === 'inf') return Infinity;
  if (v === '-inf') return -Infinity;
  return null;
}

function fmt(v) {
  v = num(v);
  if (v === null) return '–';
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v) && Math.abs(v) < 1e9) return String(v);
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(3))) : v.toExponential(2);
}

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== '') e.textContent = text;
  return e;
}

const palette = ['#0969da', '#cf222e', '#1a7f37', '#8250df', '#bf8700', '#57606a', '#e16f24', '#1b7c83'];
Chart.defaults.animation = false;  // drawn at once: the page's state is final when it has loaded
Chart.defaults.maintainAspectRatio = false;

function groupBy(list, key) {
  const groups = new Map();
  for (const x of list) {
    const k = key(x);
    if (!groups.has(k)) groups.set(k, []);
    groups.get(k).push(x);
  }
  return groups;
}

function positive(v) {
  v = num(v);
  return v !== null && Number.isFinite(v) && v > 0 ? v : null;
}

// Painted (non-transparent) pixels of each chart's canvas.
function paintedPixels() {
  const painted = {};
  for (const [name, chart] of Object.entries(charts)) {
    const canvas = chart.canvas;
    const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 3; i < d.length; i += 4) n += d[i] !== 0;
    painted[name] = n;
  }
  return painted;
}
