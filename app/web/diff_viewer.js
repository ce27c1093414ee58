// The report's diff viewer (docs/gating.md, "The diff viewer"): one case's reference and
// realtime frames side by side, under a swipe divider, or flickering once a second; zoomed to
// 128× with a pixel grid and each pixel's values; the next largest error a click away; an
// exposure slider for values past 1; the |Δ| heatmap, the signed map and the pixels left out of
// the metrics (coverage ambiguity, the scene's ignore regions) as overlays.
//
// Its images are the run's PNGs. Where the report holds the case's float values (a pixels piece,
// app/suite/html_report.hpp), the frames are drawn from those at the chosen exposure and every
// value shown is the one compared; otherwise from the 8-bit PNGs, whose values a page opened
// from disk may not read (a browser counts the files beside it as another origin).
//
// For the browser tests, <html> carries data-viewer: the viewer's state as JSON (mode, zoom,
// centre, pinned pixel, exposure, overlay, the frame flicker shows) after every change.
'use strict';

const kZoomMax = 128;      // screen pixels per image pixel
const kGridFrom = 8;       // the pixel grid is drawn from this zoom up
const kCellTextFrom = 64;  // ... and each pixel's |Δ| in its cell from this one
const kFlickerMs = 1000;

const linearToSrgb = (v) => (v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055);
const srgbByteToLinear = (b) => { const v = b / 255; return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };

// A zlib stream (RFC 1950) in base64, inflated by the browser (Compression Streams).
async function inflateBase64(text) {
  const bytes = Uint8Array.from(atob(text), (ch) => ch.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// A pixels piece as typed arrays: the reference's and the frame's linear RGB (float32, row by
// row from the top), and a label per pixel (0 judged, 1 in a scene's ignore region, 2 coverage
// ambiguity), in that order in one zlib stream.
async function decodePixels(piece) {
  const bytes = await inflateBase64(piece.data);
  const n = piece.width * piece.height;
  if (bytes.length !== n * 25) throw new Error(`pixels piece of ${bytes.length} bytes, not ${n * 25}`);
  return {width: piece.width, height: piece.height, reference: new Float32Array(bytes.buffer, 0, 3 * n),
          test: new Float32Array(bytes.buffer, 12 * n, 3 * n), labels: bytes.subarray(24 * n)};
}

function canvasOf(width, height) {
  const c = document.createElement('canvas');
  c.width = width, c.height = height;
  return c;
}

// Linear RGB at an exposure as an sRGB canvas; a pixel that is not a finite number is magenta.
function displayCanvas(rgb, width, height, exposure) {
  const canvas = canvasOf(width, height);
  const g = canvas.getContext('2d');
  const img = g.createImageData(width, height);
  const scale = Math.pow(2, exposure);
  for (let p = 0; p < width * height; ++p) {
    const r = rgb[3 * p], gr = rgb[3 * p + 1], b = rgb[3 * p + 2];
    const finite = Number.isFinite(r) && Number.isFinite(gr) && Number.isFinite(b);
    const px = finite ? [r, gr, b] : [1, 0, 1];
    for (let k = 0; k < 3; ++k)
      img.data[4 * p + k] = Math.round(255 * linearToSrgb(Math.min(Math.max((finite ? scale : 1) * px[k], 0), 1)));
    img.data[4 * p + 3] = 255;
  }
  g.putImageData(img, 0, 0);
  return canvas;
}

// The pixels left out of the metrics, as an overlay: ignore regions purple, ambiguous orange.
function labelCanvas(labels, width, height) {
  const canvas = canvasOf(width, height);
  const g = canvas.getContext('2d');
  const img = g.createImageData(width, height);
  const colours = [null, [130, 80, 223], [255, 140, 0]];
  labels.forEach((l, p) => {
    if (!colours[l]) return;
    img.data.set([...colours[l], 255], 4 * p);
  });
  g.putImageData(img, 0, 0);
  return canvas;
}

class DiffViewer {
  constructor() {
    const $ = (id) => document.getElementById(id);
    this.controls = {mode: $('view-mode'), swipe: $('swipe'), zoomIn: $('zoom-in'), zoomOut: $('zoom-out'),
                     zoomFit: $('zoom-fit'), zoomLevel: $('zoom-level'), exposure: $('exposure'),
                     exposureValue: $('exposure-value'), overlay: $('overlay'), nextError: $('next-error'),
                     flickerPause: $('flicker-pause')};
    this.canvases = [$('viewport-a'), $('viewport-b')];
    this.labels = [$('viewport-a-label'), $('viewport-b-label')];
    this.probeText = $('probe');
    this.state = {mode: 'side', zoom: 1, centre: {x: 0, y: 0}, pinned: null, exposure: 0, overlay: '', swipe: 0.5,
                  flickerTest: false, flickerRunning: true, errorRank: -1};
    this.bind();
  }

  bind() {
    const c = this.controls;
    c.mode.addEventListener('change', () => this.setMode(c.mode.value));
    c.swipe.addEventListener('input', () => { this.state.swipe = Number(c.swipe.value); this.draw(); });
    c.zoomIn.addEventListener('click', () => this.zoomBy(2));
    c.zoomOut.addEventListener('click', () => this.zoomBy(0.5));
    c.zoomFit.addEventListener('click', () => this.fit());
    c.exposure.addEventListener('input', () => this.setExposure(Number(c.exposure.value)));
    c.overlay.addEventListener('change', () => { this.state.overlay = c.overlay.value; this.draw(); });
    c.nextError.addEventListener('click', () => this.nextError());
    c.flickerPause.addEventListener('click', () => {
      this.state.flickerRunning = !this.state.flickerRunning;
      this.syncFlicker();
      this.draw();
    });
    for (const canvas of this.canvases) {
      canvas.addEventListener('mousemove', (e) => this.hover(e));
      canvas.addEventListener('click', (e) => { if (!this.dragged) this.pin(this.pixelAt(e)); });
      canvas.addEventListener('wheel', (e) => {
        e.preventDefault();
        this.zoomBy(e.deltaY < 0 ? 2 : 0.5, this.pixelAt(e, false));
      }, {passive: false});
      canvas.addEventListener('mousedown', (e) => {
        this.drag = {x: e.clientX, y: e.clientY, centre: {...this.state.centre}};
        this.dragged = false;
      });
    }
    window.addEventListener('mousemove', (e) => {
      if (!this.drag) return;
      const dx = e.clientX - this.drag.x, dy = e.clientY - this.drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 3) this.dragged = true;
      const s = this.state.zoom * this.canvases[0].width / this.canvases[0].clientWidth;
      this.state.centre = {x: this.drag.centre.x - dx / s, y: this.drag.centre.y - dy / s};
      this.draw();
    });
    window.addEventListener('mouseup', () => { this.drag = null; });
    window.addEventListener('resize', () => { if (this.sources) this.layout(); });
  }

  // A case to show: its images (Image elements: reference, test, heatmap, signed, and ignored
  // where the case left pixels out) and its values, or null where the report has none.
  show(images, values) {
    this.images = images;
    this.values = values;
    this.width = images.reference.width, this.height = images.reference.height;
    this.errorOrder = null;
    this.state.errorRank = -1;
    this.state.pinned = null;
    const c = this.controls;
    c.exposure.disabled = !values;
    c.exposure.title = values ? '' : 'the report holds no float values of this case (--report-pixels): its PNGs are shown';
    c.nextError.disabled = !values;
    c.nextError.title = values ? '' : c.exposure.title;
    for (const option of c.overlay.options)
      if (option.value === 'ignored') option.disabled = !images.ignored && !(values && values.labels.some((l) => l));
    if (c.overlay.selectedOptions[0].disabled) c.overlay.value = '', this.state.overlay = '';
    this.overlays = {heatmap: images.heatmap, signed: images.signed,
                     ignored: values ? labelCanvas(values.labels, this.width, this.height) : images.ignored};
    this.makeSources();
    this.layout();
    this.fit();
    this.syncFlicker();
  }

  makeSources() {
    const v = this.values;
    this.sources = v ? {reference: displayCanvas(v.reference, v.width, v.height, this.state.exposure),
                        test: displayCanvas(v.test, v.width, v.height, this.state.exposure)}
                     : {reference: this.images.reference, test: this.images.test};
    this.sources.delta = this.images.heatmap;
  }

  // Each viewport as wide as its column, as tall as the image's aspect allows (at most 70 % of the
  // window), in device pixels.
  layout() {
    const two = this.state.mode === 'side';
    this.canvases[1].parentElement.hidden = !two;
    for (const canvas of this.canvases) {
      const w = Math.max(64, Math.round(canvas.clientWidth || 480));
      const h = Math.max(48, Math.min(Math.round(w * this.height / this.width), Math.round(0.7 * window.innerHeight)));
      canvas.width = w, canvas.height = h;
    }
  }

  fitZoom() {
    const canvas = this.canvases[0];
    return Math.min(canvas.width / this.width, canvas.height / this.height);
  }

  fit() {
    this.state.zoom = this.fitZoom();
    this.state.centre = {x: this.width / 2, y: this.height / 2};
    this.draw();
  }

  // Zooms by a factor (powers of two up to kZoomMax), keeping `at` (image coordinates) where it is
  // on screen; by default the centre.
  zoomBy(factor, at = null) {
    const s = this.state;
    const zoom = Math.min(Math.max(s.zoom * factor, Math.min(this.fitZoom(), 1)), kZoomMax);
    if (at) s.centre = {x: at.x - (at.x - s.centre.x) * s.zoom / zoom, y: at.y - (at.y - s.centre.y) * s.zoom / zoom};
    s.zoom = zoom;
    this.draw();
  }

  setMode(mode) {
    this.state.mode = mode;
    this.controls.mode.value = mode;
    this.layout();
    this.syncFlicker();
    this.draw();
  }

  setExposure(ev) {
    this.state.exposure = ev;
    this.controls.exposureValue.textContent = `${ev > 0 ? '+' : ''}${ev} EV`;
    if (this.values) this.makeSources();
    if (this.state.pinned) this.describe(this.state.pinned);
    this.draw();
  }

  // Flicker alternates the two frames every kFlickerMs while it is the mode and not paused.
  syncFlicker() {
    const run = this.state.mode === 'flicker' && this.state.flickerRunning && this.sources;
    this.controls.flickerPause.hidden = this.state.mode !== 'flicker';
    this.controls.flickerPause.textContent = this.state.flickerRunning ? 'pause' : 'resume';
    if (run && !this.timer) {
      this.timer = setInterval(() => { this.state.flickerTest = !this.state.flickerTest; this.draw(); }, kFlickerMs);
    } else if (!run && this.timer) {
      clearInterval(this.timer);
      this.timer = null;
    }
  }

  // The image pixel under a pointer event; `whole` rounds down to the pixel.
  pixelAt(event, whole = true) {
    const canvas = event.currentTarget;
    const sx = event.offsetX * canvas.width / canvas.clientWidth, sy = event.offsetY * canvas.height / canvas.clientHeight;
    const s = this.state;
    const x = s.centre.x + (sx - canvas.width / 2) / s.zoom, y = s.centre.y + (sy - canvas.height / 2) / s.zoom;
    return whole ? {x: Math.floor(x), y: Math.floor(y)} : {x, y};
  }

  inside(p) { return p && p.x >= 0 && p.y >= 0 && p.x < this.width && p.y < this.height; }

  hover(event) {
    if (this.drag) return;
    const p = this.pixelAt(event);
    if (this.inside(p) && !this.state.pinned) this.describe(p);
  }

  pin(p) {
    this.state.pinned = this.inside(p) ? p : null;
    if (this.state.pinned) this.describe(p);
    this.draw();
  }

  // The pixels in order of their error, largest first (the largest channel's |Δ|, pixels left
  // out of the metrics last); each click goes to the next, pins it and zooms to at least 16×.
  nextError() {
    const v = this.values;
    if (!v) return;
    if (!this.errorOrder) {
      const n = v.width * v.height;
      this.errors = new Float64Array(n);
      for (let p = 0; p < n; ++p) {
        let e = 0;
        for (let k = 0; k < 3; ++k) {
          const d = Math.abs(v.reference[3 * p + k] - v.test[3 * p + k]);
          e = Math.max(e, Number.isNaN(d) ? Infinity : d);
        }
        this.errors[p] = v.labels[p] ? -1 : e;
      }
      this.errorOrder = Array.from({length: n}, (_, p) => p).sort((a, b) => this.errors[b] - this.errors[a] || a - b);
    }
    const s = this.state;
    s.errorRank = (s.errorRank + 1) % this.errorOrder.length;
    const p = this.errorOrder[s.errorRank];
    s.pinned = {x: p % v.width, y: Math.floor(p / v.width)};
    s.centre = {x: s.pinned.x + 0.5, y: s.pinned.y + 0.5};
    s.zoom = Math.max(s.zoom, 16);
    this.describe(s.pinned);
    this.draw();
  }

  // The probe's text: a pixel's reference, frame and Δ values, linear and as displayed.
  describe(p) {
    const v = this.values;
    const i = p.y * this.width + p.x;
    const rank = this.state.pinned && this.state.errorRank >= 0 && this.errorOrder[this.state.errorRank] === i
                     ? `   error rank ${this.state.errorRank + 1} of ${this.errorOrder.length}` : '';
    if (!v) {
      const d = this.pngPixels(p);
      this.probeText.textContent = d ? `pixel (${p.x}, ${p.y})   from the 8-bit PNGs (the report holds no float values of this case)\n` +
          `  linear   reference ${d.reference.map((b) => srgbByteToLinear(b).toFixed(4)).join(' ')}   realtime ` +
          `${d.test.map((b) => srgbByteToLinear(b).toFixed(4)).join(' ')}\n  display  reference ${d.reference.join(' ')}` +
          `   realtime ${d.test.join(' ')}` : `pixel (${p.x}, ${p.y}): a browser does not let a page opened from disk ` +
          'read the pixels of the images beside it; serve the output folder (python3 -m http.server -d OUTDIR, then ' +
          'open /report/), or write the report with --self-contained or --report-pixels all.';
      return;
    }
    const rgb = (a) => [0, 1, 2].map((k) => a[3 * i + k]);
    const ref = rgb(v.reference), test = rgb(v.test), delta = ref.map((r, k) => test[k] - r);
    const scale = Math.pow(2, this.state.exposure);
    const shown = (a) => a.map((x) => Math.round(255 * linearToSrgb(Math.min(Math.max(scale * x, 0), 1)))).join(' ');
    const lin = (a) => a.map((x) => x.toPrecision(6)).join(' ');
    const label = ['', '   left out: a scene ignore region', '   left out: coverage ambiguity'][v.labels[i]];
    this.probeText.textContent =
        `pixel (${p.x}, ${p.y})${rank}${label}\n` +
        `  linear   reference ${lin(ref)}   realtime ${lin(test)}   Δ ${lin(delta)}\n` +
        `  display  reference ${shown(ref)}   realtime ${shown(test)}   (sRGB 8-bit at ${this.state.exposure} EV)`;
  }

  // A pixel of the PNGs, where the browser lets the page read them (served, or data: URLs).
  pngPixels(p) {
    if (this.pngData === undefined) {
      const read = (img) => {
        const g = canvasOf(img.width, img.height).getContext('2d', {willReadFrequently: true});
        g.drawImage(img, 0, 0);
        try { return g.getImageData(0, 0, img.width, img.height); } catch (e) {
          if (e.name === 'SecurityError') return null;
          throw e;
        }
      };
      const ref = read(this.images.reference), test = ref && read(this.images.test);
      this.pngData = ref && test ? {reference: ref, test} : null;
    }
    if (!this.pngData) return null;
    const i = 4 * (p.y * this.width + p.x);
    const at = (d) => [0, 1, 2].map((k) => d.data[i + k]);
    return {reference: at(this.pngData.reference), test: at(this.pngData.test)};
  }

  // What each viewport shows in the current mode.
  panes() {
    const s = this.state;
    switch (s.mode) {
      case 'side': return [['reference', 'reference'], ['test', 'realtime']];
      case 'swipe': return [['swipe', `reference | realtime (divider at ${Math.round(100 * s.swipe)} %)`]];
      case 'flicker':
        return [[s.flickerTest ? 'test' : 'reference',
                 `${s.flickerTest ? 'realtime' : 'reference'} (flicker every ${kFlickerMs / 1000} s${s.flickerRunning ? '' : ', paused'})`]];
      case 'delta': return [['delta', '|Δ| heatmap']];
      default: return [[s.mode, s.mode === 'test' ? 'realtime' : 'reference']];
    }
  }

  draw() {
    if (!this.sources) return;
    const s = this.state;
    this.panes().forEach(([what, label], k) => {
      this.labels[k].textContent = label;
      this.drawPane(this.canvases[k], what);
    });
    this.controls.zoomLevel.textContent = `${s.zoom >= 1 ? Math.round(s.zoom * 100) / 100 : s.zoom.toFixed(3)}×`;
    this.controls.swipe.disabled = s.mode !== 'swipe';
    document.documentElement.dataset.viewer = JSON.stringify({
      mode: s.mode, zoom: s.zoom, centre: s.centre, pinned: s.pinned, exposure: s.exposure, overlay: s.overlay,
      swipe: s.swipe, flicker: s.mode === 'flicker' ? (s.flickerTest ? 'test' : 'reference') : null,
      errorRank: s.errorRank, values: Boolean(this.values), canvas: {width: this.canvases[0].width, height: this.canvases[0].height},
    });
  }

  drawPane(canvas, what) {
    const s = this.state, g = canvas.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.fillStyle = '#6e7781';
    g.fillRect(0, 0, canvas.width, canvas.height);
    g.imageSmoothingEnabled = false;
    const tx = canvas.width / 2 - s.centre.x * s.zoom, ty = canvas.height / 2 - s.centre.y * s.zoom;
    // The image's own pixels: the maps carry their colour bar to the right (compare/heatmap.hpp).
    const image = (source) => {
      g.setTransform(s.zoom, 0, 0, s.zoom, tx, ty);
      g.drawImage(source, 0, 0, this.width, this.height, 0, 0, this.width, this.height);
    };
    if (what === 'swipe') {
      image(this.sources.reference);
      g.save();
      g.setTransform(1, 0, 0, 1, 0, 0);
      g.beginPath();
      g.rect(s.swipe * canvas.width, 0, canvas.width, canvas.height);
      g.clip();
      image(this.sources.test);
      g.restore();
    } else {
      image(this.sources[what]);
    }
    if (s.overlay && this.overlays[s.overlay]) {
      g.globalAlpha = 0.6;
      image(this.overlays[s.overlay]);
      g.globalAlpha = 1;
    }
    g.setTransform(1, 0, 0, 1, 0, 0);
    // The pixels on screen: [x0, x1) × [y0, y1).
    const x0 = Math.max(0, Math.floor(-tx / s.zoom)), x1 = Math.min(this.width, Math.ceil((canvas.width - tx) / s.zoom));
    const y0 = Math.max(0, Math.floor(-ty / s.zoom)), y1 = Math.min(this.height, Math.ceil((canvas.height - ty) / s.zoom));
    if (s.zoom >= kGridFrom) {
      g.strokeStyle = 'rgba(128, 128, 128, 0.6)';
      g.lineWidth = 1;
      g.beginPath();
      for (let x = x0; x <= x1; ++x) g.moveTo(Math.round(tx + x * s.zoom) + 0.5, ty + y0 * s.zoom), g.lineTo(Math.round(tx + x * s.zoom) + 0.5, ty + y1 * s.zoom);
      for (let y = y0; y <= y1; ++y) g.moveTo(tx + x0 * s.zoom, Math.round(ty + y * s.zoom) + 0.5), g.lineTo(tx + x1 * s.zoom, Math.round(ty + y * s.zoom) + 0.5);
      g.stroke();
    }
    if (s.zoom >= kCellTextFrom && this.values) {
      g.font = `${Math.round(s.zoom / 8)}px ui-monospace, monospace`;
      g.textAlign = 'center';
      g.textBaseline = 'middle';
      for (let y = y0; y < y1; ++y)
        for (let x = x0; x < x1; ++x) {
          const i = y * this.width + x;
          let d = 0;
          for (let k = 0; k < 3; ++k) d = Math.max(d, Math.abs(this.values.reference[3 * i + k] - this.values.test[3 * i + k]));
          const cx = tx + (x + 0.5) * s.zoom, cy = ty + (y + 0.5) * s.zoom;
          g.fillStyle = '#000';
          g.fillText(`|Δ| ${d.toPrecision(3)}`, cx + 1, cy + 1);
          g.fillStyle = '#fff';
          g.fillText(`|Δ| ${d.toPrecision(3)}`, cx, cy);
        }
    }
    if (s.pinned) {
      g.strokeStyle = '#ffd33d';
      g.lineWidth = 2;
      g.strokeRect(tx + s.pinned.x * s.zoom - 1, ty + s.pinned.y * s.zoom - 1, s.zoom + 2, s.zoom + 2);
    }
    if (what === 'swipe') {
      g.fillStyle = '#ffd33d';
      g.fillRect(Math.round(s.swipe * canvas.width) - 1, 0, 2, canvas.height);
    }
  }
}
