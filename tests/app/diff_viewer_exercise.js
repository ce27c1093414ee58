// Exercises each control of the report's diff viewer (app/web/diff_viewer.js) in headless
// Chromium, as tests/app/diff_viewer_test.cpp arranges: loaded after the report's own scripts,
// on a self-contained report (a canvas that drew an image beside a page opened from disk may not
// be read back), with `expected` (expected.js) holding what the test worked out from the run's EXR and PNG
// files. Each check's outcome goes to <html data-checks> ("ok" or why not), which the test reads
// from the dumped DOM.
'use strict';

const checks = {};
(async () => {
  const html = document.documentElement;
  const check = (name, ok, detail) => { checks[name] = ok ? 'ok' : `FAILED: ${detail}`; };
  const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
  const $ = (id) => document.getElementById(id);
  const state = () => JSON.parse(html.dataset.viewer);
  const shownCase = async (id) => {
    for (let i = 0; i < 400 && (html.dataset.shown !== id || !html.dataset.viewer); ++i) await sleep(25);
    if (html.dataset.shown !== id) throw new Error(`case ${id} was not shown (shown: ${html.dataset.shown})`);
  };
  const select = (id, value) => { $(id).value = value; $(id).dispatchEvent(new Event('change')); };
  const slide = (id, value) => { $(id).value = String(value); $(id).dispatchEvent(new Event('input')); };
  const a = $('viewport-a'), b = $('viewport-b');
  // A canvas pixel's sRGB bytes; `dx, dy` from the canvas centre. At 128× the centred pixel's
  // cell spans ±64 px; (-50, 40) is inside it and clear of the |Δ| text drawn at its centre.
  const colour = (canvas, dx = -50, dy = 40) => Array.from(
      canvas.getContext('2d').getImageData(Math.round(canvas.width / 2 + dx), Math.round(canvas.height / 2 + dy), 1, 1)
          .data.slice(0, 3));
  const near = (x, y, tolerance) => x.length === y.length && x.every((v, k) => Math.abs(v - y[k]) <= tolerance);
  const same = (name, got, want, tolerance = 1) => check(name, near(got, want, tolerance), `got ${got}, want ${want}`);
  const blend = (over, under, alpha = 0.6) => over.map((v, k) => Math.round(alpha * v + (1 - alpha) * under[k]));
  // A mouse event on a canvas at a point of its own pixels (the canvas is drawn 1:1, 1 px border).
  const mouse = (target, type, x, y, extra = {}) => {
    const r = a.getBoundingClientRect();
    const init = {bubbles: true, clientX: r.left + 1 + x, clientY: r.top + 1 + y, ...extra};
    target.dispatchEvent(type === 'wheel' ? new WheelEvent(type, init) : new MouseEvent(type, init));
  };
  const e = expected;

  await shownCase(e.case);
  let s = state();
  check('opens side by side, fitted, with values', s.mode === 'side' && s.values && s.zoom < 16 && !b.parentElement.hidden,
        JSON.stringify(s));

  // Next largest error: the worst pixel, then the next; pixels in an ignore region are last.
  $('next-error').click();
  s = state();
  check('next error: the worst pixel', near([s.pinned.x, s.pinned.y], e.worst[0], 0) && s.zoom >= 16,
        `pinned ${JSON.stringify(s.pinned)} at ${s.zoom}×, want ${e.worst[0]}`);
  $('next-error').click();
  s = state();
  check('next error: the second worst', near([s.pinned.x, s.pinned.y], e.worst[1], 0), `pinned ${JSON.stringify(s.pinned)}, want ${e.worst[1]}`);

  // A click pins the pixel under the pointer (the view stays where it is, on the second worst).
  const screen = (p) => [a.width / 2 + (p[0] + 0.5 - s.centre.x) * s.zoom, a.height / 2 + (p[1] + 0.5 - s.centre.y) * s.zoom];
  mouse(a, 'click', ...screen(e.worst[0]));
  s = state();
  check('click pins a pixel', near([s.pinned.x, s.pinned.y], e.worst[0], 0), JSON.stringify(s.pinned));
  // Its values in the probe, linear (the comparison's) to six digits.
  const probe = $('probe').textContent;
  const values = (label) => {
    const m = probe.match(new RegExp(`linear .*${label} (\\S+) (\\S+) (\\S+)`));
    return m ? m.slice(1, 4).map(Number) : [];
  };
  const close = (got, want) => got.length === 3 && got.every((v, k) => Math.abs(v - want[k]) <= 1e-5 * Math.max(1, Math.abs(want[k])));
  check('probe: reference values', close(values('reference'), e.pinned.reference), `${probe} want ${e.pinned.reference}`);
  check('probe: realtime values', close(values('realtime'), e.pinned.test), `${probe} want ${e.pinned.test}`);
  check('probe: Δ values', close(values('Δ'), e.pinned.test.map((t, k) => t - e.pinned.reference[k])), probe);

  // Zoom: the buttons to 128× and no further; the wheel about the pointer. From here the colours
  // checked are those of the pixel at the centre, the second worst.
  const centred = {x: e.worst[1][0] + 0.5, y: e.worst[1][1] + 0.5};
  for (let i = 0; i < 12; ++i) $('zoom-in').click();
  s = state();
  check('zoom in stops at 128×', s.zoom === 128, `zoom ${s.zoom}`);
  mouse(a, 'wheel', a.width / 2, a.height / 2, {deltaY: 100});
  check('wheel down halves the zoom', state().zoom === 64, `zoom ${state().zoom}`);
  mouse(a, 'wheel', a.width / 2, a.height / 2, {deltaY: -100});
  s = state();
  check('wheel up doubles it, about the pointer', s.zoom === 128 && s.centre.x === centred.x && s.centre.y === centred.y,
        JSON.stringify(s));
  $('zoom-out').click();
  check('zoom out', state().zoom === 64, `zoom ${state().zoom}`);
  // The pixel grid (from 8× up): at 64× the centred cell spans ±32 px, so x = +96 is the boundary
  // between its right neighbours, drawn in 60 % grey over the cell's colour at x = +80.
  const edge = colour(a, 96, 40), inside = colour(a, 80, 40);
  same('pixel grid', edge, blend([128, 128, 128], inside), 2);
  $('zoom-in').click();

  // Side by side: the reference left, the frame right, as the sRGB of their linear values.
  same('side by side: reference', colour(a), e.centre.display.reference);
  same('side by side: realtime', colour(b), e.centre.display.test);

  // Exposure: +2 EV is four times the linear values.
  slide('exposure', 2);
  same('exposure +2 EV: reference', colour(a), e.centre.display2.reference);
  same('exposure +2 EV: realtime', colour(b), e.centre.display2.test);
  check('exposure named in the probe', $('probe').textContent.includes('at 2 EV'), $('probe').textContent);
  slide('exposure', 0);
  same('exposure back to 0 EV', colour(a), e.centre.display.reference);

  // Swipe: the reference left of the divider, the frame right of it.
  select('view-mode', 'swipe');
  check('swipe: one viewport', b.parentElement.hidden, 'the second viewport is shown');
  slide('swipe', 1);
  same('swipe at 100 %: reference', colour(a), e.centre.display.reference);
  slide('swipe', 0);
  same('swipe at 0 %: realtime', colour(a), e.centre.display.test);
  slide('swipe', 0.5);
  same('swipe at 50 %: left of it the reference', colour(a, -30), e.centre.display.reference);
  same('swipe at 50 %: right of it the frame', colour(a, 30), e.centre.display.test);

  // Flicker: the frames alternate every second, until paused.
  select('view-mode', 'flicker');
  const first = state().flicker;
  same('flicker: the frame it names', colour(a), e.centre.display[first === 'test' ? 'test' : 'reference']);
  await sleep(1100);
  const second = state().flicker;
  check('flicker alternates after a second', second !== first, `${first} then ${second}`);
  same('flicker: the other frame', colour(a), e.centre.display[second === 'test' ? 'test' : 'reference']);
  $('flicker-pause').click();
  await sleep(2200);
  check('flicker paused', state().flicker === second, `${second} then ${state().flicker}`);
  $('flicker-pause').click();

  // One image at a time: the frame, the |Δ| heatmap.
  select('view-mode', 'test');
  same('realtime alone', colour(a), e.centre.display.test);
  select('view-mode', 'delta');
  same('|Δ| heatmap alone', colour(a), e.centre.heatmap, 3);
  select('view-mode', 'side');

  // Overlays: the heatmap at 60 %; the pixels left out (an ignore region, purple).
  select('overlay', 'heatmap');
  same('heatmap overlay', colour(a), blend(e.centre.heatmap, e.centre.display.reference), 3);
  select('overlay', 'ignored');
  // Drag the ignored pixel to the centre (pan), then look at it.
  s = state();
  const [dx, dy] = [(e.ignoredPixel[0] + 0.5 - s.centre.x) * s.zoom, (e.ignoredPixel[1] + 0.5 - s.centre.y) * s.zoom];
  mouse(a, 'mousedown', a.width / 2, a.height / 2);
  const r = a.getBoundingClientRect();
  window.dispatchEvent(new MouseEvent('mousemove', {clientX: r.left + 1 + a.width / 2 - dx, clientY: r.top + 1 + a.height / 2 - dy}));
  window.dispatchEvent(new MouseEvent('mouseup'));
  s = state();
  check('drag pans', s.centre.x === e.ignoredPixel[0] + 0.5 && s.centre.y === e.ignoredPixel[1] + 0.5, JSON.stringify(s.centre));
  same('ignored overlay', colour(a), blend([130, 80, 223], e.ignoredReference), 3);
  select('overlay', '');
  same('no overlay', colour(a), e.ignoredReference);

  $('zoom-fit').click();
  s = state();
  check('fit', s.zoom < 16 && s.centre.x === e.width / 2 && s.centre.y === e.height / 2, JSON.stringify(s));

  // A case whose values the report does not hold: its PNGs, no exposure, no ranking.
  const row = [...document.querySelectorAll('#table tr.case')].find((tr) => tr.children[1].textContent === e.passedCase);
  row.click();
  await shownCase(e.passedCase);
  check('the viewer shown for a compared case', !$('viewer').hidden, 'hidden');
  check('without values: exposure and next error off', !state().values && $('exposure').disabled && $('next-error').disabled,
        JSON.stringify(state()));
  html.dataset.checks = JSON.stringify(checks);
})().catch((error) => {
  checks.exercise = `FAILED: ${error && error.stack || error}`;
  document.documentElement.dataset.checks = JSON.stringify(checks);
});
