// Put at the top of a copy of a report page by browser_test.py: records every console error,
// uncaught exception and failed load from the first line on, then, once the page is built,
// measures it (canvases drawn, a block's panel, the time slider moving the arm and the plots'
// cursor) and writes the figures as JSON into a pre element, #selftest-result, for --dump-dom.
(function () {
  'use strict';
  const errors = [], warnings = [];
  const wrap = (name, list) => {
    const original = console[name];
    console[name] = function (...args) { list.push(args.map(String).join(' ')); original.apply(console, args); };
  };
  wrap('error', errors);
  wrap('warn', warnings);
  window.addEventListener('error', (e) => {
    if (e instanceof ErrorEvent) errors.push('uncaught: ' + e.message + ' at ' + e.filename + ':' + e.lineno);
    else errors.push('failed to load: ' + (e.target && (e.target.src || e.target.href || e.target.tagName)));
  }, true);
  window.addEventListener('unhandledrejection', (e) => errors.push('unhandled rejection: ' + e.reason));

  const pause = (ms) => new Promise((r) => setTimeout(r, ms));
  function pixels(canvas) {
    const c = document.createElement('canvas');
    c.width = canvas.width; c.height = canvas.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(canvas, 0, 0);
    return ctx.getImageData(0, 0, c.width, c.height).data;
  }
  // The variance of the grey levels and the number of distinct colours: a blank canvas has 0 and 1.
  function stats(canvas) {
    const d = pixels(canvas);
    let s = 0, s2 = 0, n = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const v = (d[i] + d[i + 1] + d[i + 2]) / 3;
      s += v; s2 += v * v; ++n;
      if (colours.size < 5000) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    const m = s / n;
    return { width: canvas.width, height: canvas.height, variance: s2 / n - m * m, colours: colours.size };
  }
  function changed(a, b) {
    let count = 0;
    for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ++count;
    return count;
  }

  async function run() {
    const r = { errors: errors, warnings: warnings };
    for (let i = 0; i < 100 && !(window.blockrunReport && window.blockrunReport.ready); ++i) await pause(50);
    const api = window.blockrunReport;
    r.ready = !!(api && api.ready);
    if (!r.ready) return r;
    await pause(100);
    r.plots = api.plots.map((u) => stats(u.ctx.canvas));
    // Each plot's y axis as drawn: the ticks uPlot chose and the labels written at them.
    r.plots.forEach((s, i) => {
      const u = api.plots[i], y = u.axes[1];
      const box = u.root.closest('.plot');
      s.name = box ? box.id : '';
      s.log = u.scales.y.distr === 3;
      s.ticks = (y._splits || []).map(Number);
      s.labels = (y._values || []).map(String);
    });
    r.arms = api.arms.map((a) => stats(a.canvas));
    r.nodes = document.querySelectorAll('#diagram g.node').length;
    const block = window.selftestBlock;
    if (block) {
      const node = [...document.querySelectorAll('#diagram g.node')].find((g) => g.querySelector('title').textContent === block);
      r.clicked = !!node;
      if (node) node.dispatchEvent(new MouseEvent('click', { bubbles: true }));
      await pause(50);
      const info = document.getElementById('block-info');
      r.info = info ? info.innerText : null;
    }
    const slider = document.getElementById('time-slider');
    const arm = api.arms[0], plot = api.plots[0];
    slider.value = '0';
    slider.dispatchEvent(new Event('input'));
    await pause(100);
    r.t0 = api.time;
    const arm0 = arm && pixels(arm.canvas), plot0 = plot && pixels(plot.ctx.canvas);
    r.frame0 = arm ? arm.frame() : null;
    slider.value = '500';
    slider.dispatchEvent(new Event('input'));
    await pause(100);
    r.t1 = api.time;
    r.frame1 = arm ? arm.frame() : null;
    if (arm) r.arm_pixels_changed = changed(arm0, pixels(arm.canvas));
    if (plot) r.plot_pixels_changed = changed(plot0, pixels(plot.ctx.canvas));
    return r;
  }

  window.addEventListener('load', () => {
    run().catch((e) => ({ errors: errors.concat(['selftest: ' + e]) })).then((r) => {
      const pre = document.createElement('pre');
      pre.id = 'selftest-result';
      pre.textContent = JSON.stringify(r);
      document.body.append(pre);
    });
  });
})();
