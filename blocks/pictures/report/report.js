// blockrun's report page (pictures/report): reads the run's data from #blockrun-data and builds the
// diagram with clickable blocks, the logs as uPlot charts and the arms in 3-D with three.js, all
// sharing one time cursor. Plain ES2017 in one classic script: the page works from file://.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('blockrun-data').textContent);
  const app = document.getElementById('app');
  const api = { ready: false, plots: [], arms: [], time: 0 };
  window.blockrunReport = api;

  // ---------------------------------------------------------------------------------------------
  // Small helpers

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v);
    }
    for (const c of children) if (c != null) e.append(c);
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined) return '–';
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : String(+v.toPrecision(6));
    return String(v);
  }
  function valueText(v) {
    if (Array.isArray(v)) {
      if (v.length && Array.isArray(v[0])) return '[' + v.map((r) => '[' + r.map(fmt).join(', ') + ']').join(',\n ') + ']';
      return '[' + v.map(fmt).join(', ') + ']';
    }
    if (v && typeof v === 'object') return JSON.stringify(v);
    return fmt(v);
  }
  function sizeText(s) { return s ? s[0] + '×' + s[1] : '?'; }
  const palette = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#7f7f7f', '#bcbd22'];

  // The run's time range, from the plots and the arms.
  let tMin = Infinity, tMax = -Infinity;
  for (const p of data.plots || []) {
    const t = p.data.t;
    if (t.length) { tMin = Math.min(tMin, t[0]); tMax = Math.max(tMax, t[t.length - 1]); }
  }
  for (const a of data.arms || []) {
    if (a.t.length) { tMin = Math.min(tMin, a.t[0]); tMax = Math.max(tMax, a.t[a.t.length - 1]); }
  }
  if (!isFinite(tMin)) { tMin = 0; tMax = 1; }
  if (!(tMax > tMin)) tMax = tMin + 1e-9;

  // ---------------------------------------------------------------------------------------------
  // The shared time: a slider, play/pause, speed; every arm and every plot's cursor follow it.

  const listeners = [];
  let playing = false, speed = 1, lastFrame = 0;
  const slider = el('input', { type: 'range', min: 0, max: 1000, step: 1, value: 0, id: 'time-slider', 'aria-label': 'time' });
  const timeText = el('span', { class: 'time', id: 'time-text' });
  const playButton = el('button', { id: 'play', type: 'button', text: '▶ play' });
  const speedSelect = el('select', { id: 'speed', 'aria-label': 'speed' });
  for (const s of [0.1, 0.25, 0.5, 1, 2, 4, 10]) speedSelect.append(el('option', { value: s, text: s + '×' }));
  speedSelect.value = '1';

  function setTime(t, from) {
    t = Math.min(tMax, Math.max(tMin, t));
    api.time = t;
    if (from !== 'slider') slider.value = String(Math.round(((t - tMin) / (tMax - tMin)) * 1000));
    timeText.textContent = 't = ' + t.toFixed(3) + ' s';
    for (const f of listeners) f(t);
  }
  api.setTime = (t) => setTime(t);
  slider.addEventListener('input', () => setTime(tMin + (Number(slider.value) / 1000) * (tMax - tMin), 'slider'));
  speedSelect.addEventListener('change', () => { speed = Number(speedSelect.value); });
  function tick(now) {
    if (!playing) return;
    const dtReal = Math.min(0.1, (now - lastFrame) / 1000);
    lastFrame = now;
    let t = api.time + dtReal * speed;
    if (t >= tMax) { t = tMax; setPlaying(false); }
    setTime(t);
    if (playing) requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? '❚❚ pause' : '▶ play';
    if (on) {
      if (api.time >= tMax) setTime(tMin);
      lastFrame = performance.now();
      requestAnimationFrame(tick);
    }
  }
  playButton.addEventListener('click', () => setPlaying(!playing));

  // ---------------------------------------------------------------------------------------------
  // The page

  const header = el('header', {},
    el('h1', { text: data.name }),
    data.description ? el('p', { class: 'description', text: data.description }) : null);
  if (data.run) {
    const r = data.run;
    header.append(el('p', { class: 'run', text:
      (r.completed ? 'completed: ' : 'stopped: ') + r.steps_run + ' of ' + r.steps + ' steps, dt = ' + fmt(r.dt) +
      ' s, t = ' + fmt(r.t_start) + ' .. ' + fmt(r.t_final) + ' s, ' + (data.blocks || []).length + ' blocks, run in ' +
      fmt(r.seconds) + ' s' + (data.file ? ' — ' + data.file : '') }));
    if (r.failure) header.append(el('p', { class: 'failure', text: r.failure }));
  }
  app.append(header);
  const timebar = el('div', { class: 'timebar', id: 'timebar' }, playButton, slider, timeText,
    el('label', {}, 'speed ', speedSelect));
  app.append(timebar);

  // ---------------------------------------------------------------------------------------------
  // The diagram and the block panel

  const blocksByPath = new Map((data.blocks || []).map((b) => [b.path, b]));
  let selectBlock = () => {};
  if (data.kind === 'report') {
    const info = el('aside', { id: 'block-info', class: 'block-info' },
      el('p', { class: 'hint', text: 'Click a block in the diagram (or in the list below) to see its type, parameters as resolved, port sizes, sample time and log.' }));
    const picture = el('div', { class: 'diagram', id: 'diagram' });
    app.append(el('section', { class: 'diagram-section' }, el('h2', { text: 'Diagram' }), el('div', { class: 'diagram-row' }, picture, info)));
    const nodes = new Map();
    if (data.svg) {
      picture.innerHTML = data.svg;
      const svg = picture.querySelector('svg');
      if (svg) { svg.removeAttribute('width'); svg.removeAttribute('height'); }
      for (const g of picture.querySelectorAll('g.node')) {
        const title = g.querySelector('title');
        if (!title) continue;
        const path = title.textContent;
        nodes.set(path, g);
        g.classList.add('clickable');
        g.addEventListener('click', () => selectBlock(path));
      }
    } else {
      picture.append(el('p', { class: 'hint', text: 'Graphviz (dot) was not installed when this page was written: the blocks are listed below.' }));
    }

    selectBlock = function (path) {
      for (const g of nodes.values()) g.classList.remove('selected');
      if (nodes.has(path)) nodes.get(path).classList.add('selected');
      for (const tr of document.querySelectorAll('#block-list tr.selected')) tr.classList.remove('selected');
      const row = document.querySelector('#block-list tr[data-path="' + CSS.escape(path) + '"]');
      if (row) row.classList.add('selected');
      info.replaceChildren();
      const b = blocksByPath.get(path);
      if (!b) {
        info.append(el('h3', { text: path }), el('p', { text: 'A port of a subsystem (Inport or Outport): it only names a connection and has no block at run time.' }));
        return;
      }
      info.append(el('h3', {}, el('span', { class: 'path', text: b.path }), ' ', el('span', { class: 'type', text: b.type })));
      info.append(el('p', { class: 'meta', text: (b.family ? b.family + ' block' : 'block') + (b.where ? ' — ' + b.where : '') }));
      const sample = b.period === data.run.dt && !b.offset ? 'every step (dt = ' + fmt(b.period) + ' s)'
        : 'every ' + fmt(b.period) + ' s' + (b.offset ? ', offset ' + fmt(b.offset) + ' s' : '');
      info.append(el('p', { class: 'sample', text: 'sample time: ' + sample + (b.state ? '; has state' : '') }));
      if (b.params.length) {
        const t = el('table', { class: 'params' }, el('tr', {}, el('th', { text: 'parameter' }), el('th', { text: 'value (resolved)' }), el('th', { text: '' })));
        for (const p of b.params) {
          t.append(el('tr', { title: p.doc || '' }, el('td', { class: 'name', text: p.name }),
            el('td', {}, el('pre', { text: valueText(p.value) })),
            el('td', { class: 'given', text: p.given ? '' : 'default' })));
        }
        info.append(el('h4', { text: 'Parameters' }), t);
      } else {
        info.append(el('h4', { text: 'Parameters' }), el('p', { class: 'hint', text: 'none' }));
      }
      const ports = el('table', { class: 'ports' }, el('tr', {}, el('th', { text: 'port' }), el('th', { text: 'size' }), el('th', { text: 'connected to' })));
      for (const p of b.inputs) ports.append(el('tr', {}, el('td', { text: '→ ' + p.name }), el('td', { text: sizeText(p.size) }), el('td', { text: p.from ? 'from ' + p.from : '' })));
      for (const p of b.outputs) ports.append(el('tr', {}, el('td', { text: p.name + ' →' }), el('td', { text: sizeText(p.size) }), el('td', { text: '' })));
      if (b.inputs.length || b.outputs.length) info.append(el('h4', { text: 'Ports' }), ports);
      if (b.log) {
        const target = document.getElementById('plot-' + b.log);
        info.append(el('p', { class: 'log' }, 'feeds the log ', el('code', { text: b.log }), ' (' + b.log + '.csv) ',
          target ? el('a', { href: '#plot-' + b.log, text: '→ its plot' }) : null));
      }
    };
    api.selectBlock = (p) => selectBlock(p);

    // Every block as a row, too: a diagram without Graphviz, and a quick index.
    const list = el('table', { id: 'block-list', class: 'block-list' },
      el('tr', {}, el('th', { text: 'block' }), el('th', { text: 'type' }), el('th', { text: 'inputs' }), el('th', { text: 'outputs' }), el('th', { text: 'log' })));
    for (const b of data.blocks || []) {
      list.append(el('tr', { 'data-path': b.path, class: 'clickable', onclick: () => { selectBlock(b.path); info.scrollIntoView({ block: 'nearest' }); } },
        el('td', { text: b.path }), el('td', { text: b.type }),
        el('td', { text: b.inputs.map((p) => p.name + ' ' + sizeText(p.size)).join(', ') }),
        el('td', { text: b.outputs.map((p) => p.name + ' ' + sizeText(p.size)).join(', ') }),
        el('td', { text: b.log || '' })));
    }
    app.__blockList = el('details', { class: 'block-list-section' }, el('summary', { text: 'All ' + (data.blocks || []).length + ' blocks, in execution order' }), list);
  }

  // ---------------------------------------------------------------------------------------------
  // The arms in 3-D (three.js)

  function makeArm(arm, host) {
    const THREE = window.THREE;
    const width = Math.max(320, Math.min(760, (window.innerWidth || 800) - 60)), height = 520;
    const canvas = el('canvas', { class: 'arm-canvas', width: width, height: height });
    const hud = el('div', { class: 'hud' });
    const box = el('div', { class: 'arm-box' }, canvas, hud);
    const qText = el('div', { class: 'q-text' });
    host.append(box, el('div', { class: 'legend' },
      el('span', { class: 'sw links' }), 'links ', el('span', { class: 'sw joint' }), 'joints ',
      el('span', { class: 'sw trace' }), 'end-effector path ', arm.desired.length ? el('span', { class: 'sw desired' }) : null,
      arm.desired.length ? 'desired path ' : null, el('span', { class: 'hint', text: ' — drag: orbit, right-drag or shift-drag: pan, wheel: zoom, double-click: reset view' })), qText);

    const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height, false);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(2, -3, 5);
    scene.add(sun);

    // Bounds over everything drawn, the floor included.
    const lo = [Infinity, Infinity, 0], hi = [-Infinity, -Infinity, 0];
    const grow = (list) => { for (let i = 0; i + 2 < list.length; i += 3) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], list[i + k]); hi[k] = Math.max(hi[k], list[i + k]); } };
    for (const l of arm.links) grow(l);
    grow(arm.desired); grow(arm.base);
    const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    const radius = Math.max(0.25, 0.5 * Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
    const thick = radius * 0.025;

    const floorSize = 2.4 * radius;
    const grid = new THREE.GridHelper(floorSize, 12, 0xb0b0b0, 0xdddddd);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(centre.x, centre.y, 0);
    scene.add(grid);
    const axes = new THREE.AxesHelper(radius * 0.3);
    scene.add(axes);

    const v3 = (list, i) => new THREE.Vector3(list[3 * i], list[3 * i + 1], list[3 * i + 2]);
    const linkMat = new THREE.MeshLambertMaterial({ color: 0x1f4e9a });
    const baseMat = new THREE.MeshLambertMaterial({ color: 0x707070 });
    const jointMat = new THREE.MeshLambertMaterial({ color: 0x202020 });
    const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 16);
    function placeCylinder(mesh, a, b, r) {
      const d = new THREE.Vector3().subVectors(b, a);
      const len = d.length();
      mesh.visible = len > 1e-9;
      if (!mesh.visible) return;
      mesh.position.copy(a).addScaledVector(d, 0.5);
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.divideScalar(len));
      mesh.scale.set(r, len, r);
    }
    const baseMesh = new THREE.Mesh(unitCylinder, baseMat);
    placeCylinder(baseMesh, v3(arm.base, 0), v3(arm.base, 1), thick * 1.6);
    scene.add(baseMesh);
    const linkMeshes = [];
    const jointMeshes = arm.joint_types.map((type) => {
      const g = type === 'prismatic' ? new THREE.BoxGeometry(thick * 3.2, thick * 3.2, thick * 3.2) : new THREE.SphereGeometry(thick * 1.8, 20, 14);
      const m = new THREE.Mesh(g, jointMat);
      scene.add(m);
      return m;
    });
    const eeMesh = new THREE.Mesh(new THREE.SphereGeometry(thick * 1.3, 16, 12), new THREE.MeshLambertMaterial({ color: 0xd62728 }));
    scene.add(eeMesh);

    const traceGeom = new THREE.BufferGeometry();
    traceGeom.setAttribute('position', new THREE.Float32BufferAttribute(arm.ee, 3));
    const trace = new THREE.Line(traceGeom, new THREE.LineBasicMaterial({ color: 0xd62728 }));
    trace.visible = arm.trace;
    scene.add(trace);
    if (arm.desired.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(arm.desired, 3));
      const line = new THREE.Line(g, new THREE.LineDashedMaterial({ color: 0x2ca02c, dashSize: radius * 0.04, gapSize: radius * 0.03 }));
      line.computeLineDistances();
      scene.add(line);
    }

    // The camera orbits the centre: azimuth, elevation, distance (z up).
    const camera = new THREE.PerspectiveCamera(40, width / height, radius * 0.01, radius * 100);
    camera.up.set(0, 0, 1);
    const home = { az: -2.2, el: 0.55, dist: radius * 4.5, target: centre.clone() };
    const view = { az: home.az, el: home.el, dist: home.dist, target: home.target.clone() };
    function placeCamera() {
      const c = Math.cos(view.el);
      camera.position.set(view.target.x + view.dist * c * Math.cos(view.az), view.target.y + view.dist * c * Math.sin(view.az),
        view.target.z + view.dist * Math.sin(view.el));
      camera.lookAt(view.target);
    }
    let frame = 0;
    function render() { placeCamera(); renderer.render(scene, camera); }
    function showFrame(j) {
      frame = j;
      const pts = arm.links[j];
      const count = pts.length / 3;
      while (linkMeshes.length < count - 1) { const m = new THREE.Mesh(unitCylinder, linkMat); scene.add(m); linkMeshes.push(m); }
      for (let i = 0; i < linkMeshes.length; ++i) {
        if (i < count - 1) placeCylinder(linkMeshes[i], v3(pts, i), v3(pts, i + 1), thick);
        else linkMeshes[i].visible = false;
      }
      jointMeshes.forEach((m, i) => m.position.copy(v3(arm.joints[j], i)));
      eeMesh.position.copy(v3(arm.ee, j));
      traceGeom.setDrawRange(0, j + 1);
      hud.textContent = arm.name + (arm.robot ? ' (' + arm.robot + ')' : '') + '   t = ' + arm.t[j].toFixed(3) + ' s';
      qText.textContent = 'q = [' + arm.q[j].map(fmt).join(', ') + ']   (frame ' + (j + 1) + ' of ' + arm.t.length + ')';
      render();
    }
    function frameAt(t) { // the last frame at or before t
      const ts = arm.t;
      let a = 0, b = ts.length - 1;
      if (t <= ts[0]) return 0;
      while (a < b) { const m = (a + b + 1) >> 1; if (ts[m] <= t + 1e-12) a = m; else b = m - 1; }
      return a;
    }

    // Orbit, pan and zoom with the mouse.
    let drag = null;
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
        const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
        const k = view.dist * 0.0015;
        view.target.addScaledVector(right, -dx * k).addScaledVector(up, dy * k);
      } else {
        view.az -= dx * 0.008;
        view.el = Math.max(-1.5, Math.min(1.5, view.el + dy * 0.008));
      }
      render();
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      view.dist = Math.max(radius * 0.2, Math.min(radius * 40, view.dist * Math.exp(e.deltaY * 0.001)));
      render();
    }, { passive: false });
    canvas.addEventListener('dblclick', () => { view.az = home.az; view.el = home.el; view.dist = home.dist; view.target.copy(home.target); render(); });

    showFrame(0);
    listeners.push((t) => { const j = frameAt(t); if (j !== frame) showFrame(j); });
    return { canvas: canvas, frame: () => frame, render: render, view: view };
  }

  if ((data.arms || []).length) {
    const section = el('section', { class: 'arms' }, el('h2', { text: data.kind === 'arm' ? 'Arm' : 'Arms in 3-D' }));
    app.append(section);
    for (const arm of data.arms) {
      const host = el('div', { class: 'arm', id: 'arm-' + arm.name }, el('h3', { text: arm.name + (arm.block && arm.block !== arm.name ? ' (' + arm.block + ')' : '') }));
      section.append(host);
      api.arms.push(makeArm(arm, host));
    }
  }

  // ---------------------------------------------------------------------------------------------
  // The logs as uPlot charts: drag to zoom, wheel to zoom, shift-drag to pan, double-click to
  // reset; hover reads the values out; the legend turns series on and off; the cursors of all
  // charts move together, and the shared time is the red line.

  function timeLinePlugin() {
    return {
      hooks: {
        draw: [(u) => {
          const x = u.valToPos(api.time, 'x', true);
          if (!(x >= u.bbox.left && x <= u.bbox.left + u.bbox.width)) return;
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = '#e8191999';
          ctx.lineWidth = 2 * (window.devicePixelRatio || 1);
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.restore();
        }],
      },
    };
  }

  function wheelAndPan(u) {
    const over = u.over;
    const full = () => [u.data[0][0], u.data[0][u.data[0].length - 1]];
    over.addEventListener('wheel', (e) => {
      e.preventDefault();
      const [f0, f1] = full();
      const x = u.posToVal(e.offsetX, 'x');
      const min = u.scales.x.min, max = u.scales.x.max;
      const k = Math.exp(e.deltaY * 0.002);
      let a = x - (x - min) * k, b = x + (max - x) * k;
      if (b - a >= f1 - f0) { a = f0; b = f1; }
      u.setScale('x', { min: Math.max(f0, a), max: Math.min(f1, b) });
    }, { passive: false });
    // Shift-drag or middle-drag pans; caught on the way down, before uPlot's drag-to-zoom.
    u.root.addEventListener('mousedown', (e) => {
      if (!(e.shiftKey || e.button === 1) || !over.contains(e.target)) return;
      e.stopPropagation();
      e.preventDefault();
      const x0 = e.clientX, min0 = u.scales.x.min, max0 = u.scales.x.max;
      const perPx = (max0 - min0) / over.clientWidth;
      const move = (ev) => {
        const [f0, f1] = full();
        let d = -(ev.clientX - x0) * perPx;
        d = Math.max(f0 - min0, Math.min(f1 - max0, d));
        u.setScale('x', { min: min0 + d, max: max0 + d });
      };
      const up = () => { window.removeEventListener('mousemove', move); window.removeEventListener('mouseup', up); };
      window.addEventListener('mousemove', move);
      window.addEventListener('mouseup', up);
    }, true);
    // A click (no drag) sets the shared time.
    let downX = null;
    over.addEventListener('mousedown', (e) => { downX = e.clientX; });
    over.addEventListener('mouseup', (e) => {
      if (downX !== null && Math.abs(e.clientX - downX) < 3) setTime(u.posToVal(e.offsetX, 'x'));
      downX = null;
    });
  }

  // A linear axis's tick labels in the style of the PNG plots (gnuplot's %g): as many digits as it
  // takes for each label to be within a hundredth of a step of its tick, so that neighbours differ
  // ("0, 5e-08, 1e-07, 1.5e-07" for a signal of 1e-7, not uPlot's "0, 0, 0"); exponents when the
  // largest tick is below 1e-4 or from 1e6 on; a tick that is zero but for rounding is "0", never "-0".
  function tickLabels(splits, step) {
    const ticks = splits.map((v) => (v == null ? null : v));
    const given = ticks.filter((v) => v !== null && isFinite(v));
    if (!given.length) return ticks.map((v) => (v === null ? '' : String(v)));
    if (!(step > 0 && isFinite(step))) {
      step = 0;
      for (let i = 1; i < given.length; ++i) if (given[i] !== given[i - 1]) step = step ? Math.min(step, Math.abs(given[i] - given[i - 1])) : Math.abs(given[i] - given[i - 1]);
    }
    const values = ticks.map((v) => (v !== null && isFinite(v) && Math.abs(v) < step * 1e-6 ? 0 : v));
    const largest = Math.max(...given.map(Math.abs));
    const exponent = largest > 0 ? Math.floor(Math.log10(largest)) : 0;
    const scientific = largest > 0 && (exponent < -4 || exponent >= 6);
    const noZeros = (text) => (text.includes('.') ? text.replace(/0+$/, '').replace(/\.$/, '') : text);
    const write = (v, digits) => {
      if (v === null) return '';
      if (v === 0 || !isFinite(v)) return v === 0 ? '0' : String(v);
      if (!scientific) return noZeros(v.toFixed(digits));
      const [mantissa, e] = v.toExponential(digits).split('e');
      const power = Number(e);
      return noZeros(mantissa) + 'e' + (power < 0 ? '-' : '+') + String(Math.abs(power)).padStart(2, '0');
    };
    for (let digits = 0; digits <= 16; ++digits) {
      const labels = values.map((v) => write(v, digits));
      const close = values.every((v, i) => v === null || !isFinite(v) || Math.abs(Number(labels[i]) - v) <= step / 100);
      const shown = labels.filter((l) => l !== '');
      if (close && shown.every((l, i) => i === 0 || l !== shown[i - 1])) return labels;
    }
    return values.map((v) => (v === null ? '' : String(v)));
  }
  // Wide enough for the longest label.
  const measure = document.createElement('canvas').getContext('2d');
  function axisWidth(u, labels, axis) {
    if (!labels) return 70;
    measure.font = (u.axes[axis].font && u.axes[axis].font[0]) || '12px sans-serif';
    const px = window.devicePixelRatio || 1;
    const widest = Math.max(0, ...labels.map((l) => measure.measureText(l || '').width / px));
    return Math.max(70, Math.ceil(widest) + 24);
  }

  function chartWidth(host) { return Math.max(360, Math.min(1400, (host.clientWidth || 900) - 10)); }

  function makeChart(plot, columns, host, height) {
    const logScale = plot.log_scale;
    const series = [{ label: 't [s]', value: (u, v) => (v == null ? '–' : v.toFixed(4)) }];
    const values = [plot.data.t];
    for (const c of columns) {
      const label = plot.labels[c] || ('y' + (c + 1));
      series.push({ label: logScale ? '|' + label + '|' : label, stroke: palette[c % palette.length], width: 1.5,
        spanGaps: false, value: (u, v) => (v == null ? '–' : fmt(v)) });
      values.push(plot.data.y[c]);
    }
    const opts = {
      width: chartWidth(host), height: height,
      plugins: [timeLinePlugin()],
      cursor: { sync: { key: 'blockrun-time', setSeries: false }, drag: { x: true, y: false } },
      scales: { x: { time: false }, y: logScale ? { distr: 3 } : { auto: true } },
      axes: [{ label: 't [s]' }, { size: axisWidth, values: logScale ? (u, vals) => vals.map((v) => (v == null ? '' : v.toExponential(0)))
        : (u, splits, axis, space, step) => tickLabels(splits, step) }],
      series: series,
      legend: { live: true },
    };
    const u = new window.uPlot(opts, values, host);
    wheelAndPan(u);
    api.plots.push(u);
    return u;
  }

  if ((data.plots || []).length) {
    const section = el('section', { class: 'plots' }, el('h2', { text: 'Logs' }),
      el('p', { class: 'hint', text: 'Drag to zoom, wheel to zoom, shift-drag to pan, double-click to reset; click a legend entry to hide or show a series; click in a plot to move the time cursor.' }));
    app.append(section);
    for (const plot of data.plots) {
      const n = plot.labels.length;
      let overlay = plot.type !== 'Scope' || n <= 1;
      if (plot.type === 'Scope') {
        const b = blocksByPath.get(plot.block);
        const layout = b && b.params.find((p) => p.name === 'layout');
        overlay = n <= 1 || (layout && layout.value === 'overlay');
      }
      const charts = el('div', { class: 'charts' });
      const toggle = el('button', { type: 'button', class: 'layout-toggle' });
      const box = el('div', { class: 'plot', id: 'plot-' + plot.name },
        el('h3', {}, plot.title + ' ', el('span', { class: 'meta', text: '(' + plot.name + '.csv, ' + plot.rows + ' rows' +
          (plot.data.t.length < plot.rows ? ', ' + plot.data.t.length + ' drawn' : '') + (plot.log_scale ? ', |u| on a log axis' : '') + ')' }),
          n > 1 ? toggle : null), charts);
      section.append(box);
      let mine = [];
      const build = () => {
        for (const u of mine) { api.plots.splice(api.plots.indexOf(u), 1); u.destroy(); }
        mine = [];
        charts.replaceChildren();
        toggle.textContent = overlay ? 'one panel per signal' : 'all in one panel';
        if (overlay) mine.push(makeChart(plot, plot.labels.map((_, i) => i), charts, 300));
        else for (let c = 0; c < n; ++c) mine.push(makeChart(plot, [c], charts, 170));
      };
      toggle.addEventListener('click', () => { overlay = !overlay; build(); });
      build();
    }
    listeners.push(() => { for (const u of api.plots) u.redraw(false, false); });
    window.addEventListener('resize', () => { for (const u of api.plots) u.setSize({ width: chartWidth(u.root.parentNode), height: u.height }); });
  }

  if (app.__blockList) app.append(app.__blockList);

  // A time in the address (index.html#t=2.5) starts the page there.
  const m = /(?:^|[#&])t=([0-9.eE+-]+)/.exec(location.hash);
  setTime(m ? Number(m[1]) : tMin);
  api.tMin = tMin;
  api.tMax = tMax;
  api.ready = true;
  document.body.classList.add('ready');
})();
