// softlab's run viewer: plays a run's frames (data/run.js, written by `softlab view`) with
// three.js, colours the body by a per-point array, and plots the run's CSV under it with a
// cursor at the shown frame. window.softlabViewer is the page's interface for its browser test.
(function () {
  'use strict';
  const run = window.SOFTLAB_RUN;
  const $ = (id) => document.getElementById(id);

  // ---- data: base64 of little-endian binary arrays -------------------------------------------
  function decode(text, Type) {
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const frameCount = run.frames.length;
  const bodies = run.bodies.map((b) => ({
    name: b.name,
    points: b.points,
    triangles: decode(b.triangles, Uint32Array),
    positions: decode(b.positions, Float32Array),  // frameCount × points × 3
    arrays: Object.fromEntries(b.arrays.map((a) => [a.name, decode(a.values, a.type === 'u8' ? Uint8Array : Float32Array)])),
  }));
  // Each colour array's range over every frame and body: 1st to 99th percentile of a float array
  // (a few impact spikes would otherwise leave the body one colour), min to max of a flag.
  const colorNames = [...new Set(run.bodies.flatMap((b) => b.arrays.map((a) => a.name)))];
  const ranges = {};
  for (const name of colorNames) {
    const all = bodies.map((b) => b.arrays[name]).filter((v) => v);
    if (all[0] instanceof Uint8Array) {
      let lo = 255, hi = 0;
      for (const v of all) for (let i = 0; i < v.length; ++i) { lo = Math.min(lo, v[i]); hi = Math.max(hi, v[i]); }
      ranges[name] = [lo, hi];
      continue;
    }
    const total = all.reduce((s, v) => s + v.length, 0), stride = Math.max(1, Math.floor(total / 200000));
    const sample = [];
    for (const v of all) for (let i = 0; i < v.length; i += stride) sample.push(v[i]);
    const sorted = Float64Array.from(sample).sort();
    ranges[name] = [sorted[Math.floor(0.01 * (sorted.length - 1))], sorted[Math.ceil(0.99 * (sorted.length - 1))]];
  }

  // ---- scene ----------------------------------------------------------------------------------
  const canvas = $('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2330);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 1000);

  const bodyMeshes = bodies.map((b) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(b.points * 3), 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(b.points * 3).fill(0.8), 3));
    g.setIndex(new THREE.BufferAttribute(b.triangles, 1));
    const m = new THREE.Mesh(g, new THREE.MeshPhongMaterial({ vertexColors: true, side: THREE.DoubleSide, shininess: 40 }));
    scene.add(m);
    return m;
  });

  // Bounds of what the camera should see: every frame of every body, and the colliders other
  // than planes (a plane's square is drawn larger than the scene on purpose).
  const box = new THREE.Box3();
  for (const b of bodies) for (let i = 0; i < b.positions.length; i += 3) box.expandByPoint(new THREE.Vector3(b.positions[i], b.positions[i + 1], b.positions[i + 2]));
  if (run.colliders) {
    const c = run.colliders;
    const g = new THREE.BufferGeometry();
    const pos = decode(c.positions, Float32Array), tri = decode(c.triangles, Uint32Array), which = decode(c.which, Uint32Array);
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setIndex(new THREE.BufferAttribute(tri, 1));
    g.computeVertexNormals();
    const glass = new THREE.MeshPhongMaterial({ color: 0xa8c8e8, transparent: true, opacity: 0.22, side: THREE.DoubleSide,
      depthWrite: false, shininess: 90, specular: 0xffffff });
    scene.add(new THREE.Mesh(g, glass));
    for (let t = 0; t < tri.length / 3; ++t) {
      if (c.types[which[t]] === 'plane') continue;
      for (let k = 0; k < 3; ++k) { const i = 3 * tri[3 * t + k]; box.expandByPoint(new THREE.Vector3(pos[i], pos[i + 1], pos[i + 2])); }
    }
  }
  const target = box.getCenter(new THREE.Vector3());
  const size = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-3);

  // ---- orbit camera: drag to turn, wheel to zoom --------------------------------------------
  const orbit = { theta: 0.6, phi: 1.2, radius: 1.6 * size };
  function placeCamera() {
    const s = Math.sin(orbit.phi);
    camera.position.set(target.x + orbit.radius * s * Math.sin(orbit.theta), target.y + orbit.radius * Math.cos(orbit.phi),
      target.z + orbit.radius * s * Math.cos(orbit.theta));
    camera.lookAt(target);
    sun.position.copy(camera.position).add(new THREE.Vector3(0, size, 0));
  }
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    orbit.theta -= 0.01 * (e.clientX - drag.x);
    orbit.phi = Math.min(Math.PI - 0.05, Math.max(0.05, orbit.phi - 0.01 * (e.clientY - drag.y)));
    drag = { x: e.clientX, y: e.clientY };
    render();
  });
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); orbit.radius *= Math.exp(0.001 * e.deltaY); render(); }, { passive: false });

  // ---- colour -------------------------------------------------------------------------------
  const viridis = [[0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.129, 0.569, 0.549], [0.369, 0.788, 0.384], [0.992, 0.906, 0.145]];
  function colormap(t, out, k) {
    const x = Math.min(1, Math.max(0, t)) * (viridis.length - 1), i = Math.min(viridis.length - 2, Math.floor(x)), f = x - i;
    for (let c = 0; c < 3; ++c) out[k + c] = viridis[i][c] * (1 - f) + viridis[i + 1][c] * f;
  }
  let colorBy = '';
  const colorSelect = $('color');
  for (const name of ['', ...colorNames]) colorSelect.add(new Option(name || 'none', name));

  // ---- plot ---------------------------------------------------------------------------------
  const csv = run.csv;
  const timeColumn = csv ? csv.columns.indexOf('time') : -1;
  let plot = null, plotColumn = -1;
  const columnSelect = $('column');
  if (csv) {
    csv.columns.forEach((c, i) => { if (i !== timeColumn && c !== 'frame') columnSelect.add(new Option(c, String(i))); });
    const preferred = csv.columns.indexOf('enclosed_volume');
    if (preferred >= 0) columnSelect.value = String(preferred);
  }
  function buildPlot() {
    if (plot) plot.destroy();
    plot = null;
    if (!csv || timeColumn < 0 || !columnSelect.value) return;
    plotColumn = Number(columnSelect.value);
    const width = $('plot').clientWidth || 800;
    plot = new uPlot({ width, height: 220, scales: { x: { time: false } }, hooks: { ready: [() => placeCursor()] },
      series: [{ label: 'time (s)' }, { label: csv.columns[plotColumn], stroke: '#2a6fb0', width: 1.5 }],
      axes: [{ label: 'time (s)' }, {}] }, [csv.data[timeColumn], csv.data[plotColumn]], $('plot'));
  }
  // The CSV row of frame k: the frame column's value (the CSV has one row a frame, from frame 0).
  function csvRow(k) {
    const f = run.frames[k].frame, col = csv.columns.indexOf('frame');
    const frames = col >= 0 ? csv.data[col] : null;
    if (frames && frames[f] === f) return f;
    return frames ? frames.indexOf(f) : f;
  }
  function cursorLeft(k) {
    return plot.valToPos(csv.data[timeColumn][csvRow(k)], 'x');
  }

  // ---- frames -------------------------------------------------------------------------------
  let current = 0;
  function showFrame(k) {
    current = Math.max(0, Math.min(frameCount - 1, k));
    bodies.forEach((b, j) => {
      const g = bodyMeshes[j].geometry, n3 = b.points * 3;
      g.attributes.position.array.set(b.positions.subarray(current * n3, (current + 1) * n3));
      g.attributes.position.needsUpdate = true;
      g.computeVertexNormals();
      g.computeBoundingSphere();
      const col = g.attributes.color.array, v = b.arrays[colorBy];
      if (v) {
        const [lo, hi] = ranges[colorBy], span = hi > lo ? hi - lo : 1;
        for (let i = 0; i < b.points; ++i) colormap((v[current * b.points + i] - lo) / span, col, 3 * i);
      } else {
        for (let i = 0; i < n3; i += 3) { col[i] = 0.93; col[i + 1] = 0.55; col[i + 2] = 0.45; }
      }
      g.attributes.color.needsUpdate = true;
    });
    $('frame').value = String(current);
    const f = run.frames[current];
    $('frame-label').textContent = `frame ${f.frame} · t = ${f.time.toFixed(4)} s (${current + 1}/${frameCount})`;
    showLegend();
    placeCursor();
    render();
  }
  // Every string from a data file (array and column names, the scene's name) goes in as text,
  // never as HTML: a name like `<img onerror=…>` is shown, not run.
  function showLegend() {
    const legend = $('legend');
    legend.replaceChildren();
    if (!colorBy) return;
    const [lo, hi] = ranges[colorBy];
    const spread = bodies[0].arrays[colorBy] instanceof Uint8Array ? '' : ' (1–99 %)';
    legend.append(document.createTextNode(`${colorBy}: ${lo.toPrecision(4)} … ${hi.toPrecision(4)}${spread}`));
    const bar = document.createElement('div');
    bar.className = 'bar';
    legend.append(bar);
  }
  function placeCursor() {
    if (plot) plot.setCursor({ left: cursorLeft(current), top: plot.valToPos(csv.data[plotColumn][csvRow(current)], 'y') });
  }
  function render() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    placeCamera();
    renderer.render(scene, camera);
  }

  // ---- controls -----------------------------------------------------------------------------
  const slider = $('frame');
  slider.max = String(frameCount - 1);
  slider.addEventListener('input', () => showFrame(Number(slider.value)));
  colorSelect.addEventListener('change', () => { colorBy = colorSelect.value; showFrame(current); });
  columnSelect.addEventListener('change', () => { buildPlot(); showFrame(current); });
  let playing = false, last = 0, carry = 0;
  const framesPerSecond = 30;
  function tick(now) {
    if (!playing) return;
    carry += (now - last) / 1000 * framesPerSecond * Number($('speed').value);
    last = now;
    if (carry >= 1) { const step = Math.floor(carry); carry -= step; showFrame((current + step) % frameCount); }
    requestAnimationFrame(tick);
  }
  $('play').addEventListener('click', () => {
    playing = !playing;
    $('play').textContent = playing ? 'Pause' : 'Play';
    if (playing) { last = performance.now(); requestAnimationFrame(tick); }
  });
  window.addEventListener('resize', () => { buildPlot(); showFrame(current); });
  document.addEventListener('keydown', (e) => {
    if (e.key === ' ') { e.preventDefault(); $('play').click(); }
    if (e.key === 'ArrowRight') showFrame(current + 1);
    if (e.key === 'ArrowLeft') showFrame(current - 1);
  });

  $('title').textContent = `softlab: ${run.meta.scene}`;
  document.title = `softlab: ${run.meta.scene}`;
  $('subtitle').textContent = `${run.meta.description || ''} · ${frameCount} frames · ${bodies.reduce((s, b) => s + b.points, 0)} points`;
  // index.html#frame=K&color=NAME&column=NAME opens at frame K (0-based), coloured and plotted so.
  const hash = new URLSearchParams(location.hash.slice(1));
  if (colorNames.includes(hash.get('color'))) colorSelect.value = colorBy = hash.get('color');
  if (csv && csv.columns.includes(hash.get('column'))) columnSelect.value = String(csv.columns.indexOf(hash.get('column')));
  buildPlot();
  showFrame(Number(hash.get('frame')) || 0);

  // ---- the browser test's interface ---------------------------------------------------------
  window.softlabViewer = {
    frameCount,
    colors: colorNames,
    loadMs: performance.now(),  // from navigation start to the first frame drawn
    frame: () => current,
    setFrame: (k) => { slider.value = String(k); slider.dispatchEvent(new Event('input')); },
    setColor: (name) => { colorSelect.value = name; colorSelect.dispatchEvent(new Event('change')); },
    // The body's drawn bounding box in page pixels: its vertices through the camera.
    bodyScreenBox: () => {
      const r = canvas.getBoundingClientRect(), v = new THREE.Vector3();
      let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
      for (const m of bodyMeshes) {
        const p = m.geometry.attributes.position.array;
        for (let i = 0; i < p.length; i += 3) {
          v.set(p[i], p[i + 1], p[i + 2]).project(camera);
          const x = r.left + (v.x + 1) / 2 * r.width, y = r.top + (1 - v.y) / 2 * r.height;
          x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        }
      }
      return { x0, y0, x1, y1 };
    },
    // Where the plot's cursor is and where frame k's time lies on its axis (CSS pixels).
    plotCursor: () => (plot ? { left: plot.cursor.left, idx: plot.cursor.idx } : null),
    expectedCursorLeft: (k) => (plot ? cursorLeft(k) : null),
    csvRow: (k) => csvRow(k),
  };
  document.body.dataset.ready = '1';
})();
