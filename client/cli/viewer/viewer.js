// The AquaVis plan viewer: a self-contained 3D view of one plan (and optionally the plan of the
// other mode) drawn on a 2D canvas with its own perspective projection and depth sort — no
// library, no network. The data comes from the page's <script id="plan-data"> (written by
// `aquavis plan --html`, client/cli/html_viewer.cc). World frame: z up, metres.
// Camera frusta: one state's by default (the slider's; it starts at the first state that sees the
// most objectives), every state's when "every state's frusta" is ticked. The page's address can
// choose both: #state=12 picks a state, #frusta=all ticks the box (e.g. plan.html#state=3&frusta=all).
// For tests and tools: <body data-viewer="ready"> after the first frame, data-errors counts
// uncaught errors, data-states the states drawn, data-state the picked state, data-frusta how many
// states' frusta the frame drew.
(function () {
  'use strict';
  const body = document.body;
  body.dataset.errors = '0';
  window.addEventListener('error', function (e) {
    body.dataset.errors = String(Number(body.dataset.errors) + 1);
    const log = document.getElementById('errors');
    if (log) log.textContent += String(e.message) + '\n';
  });

  const D = JSON.parse(document.getElementById('plan-data').textContent);
  const SEEING = '#2ca02c', BLIND = '#d62728';
  const canvas = document.getElementById('view');
  const ctx = canvas.getContext('2d');

  // ---- vector and quaternion helpers ([x, y, z], [w, x, y, z]) ----
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => Math.sqrt(dot(a, a));
  const unit = (a) => mul(a, 1 / (norm(a) || 1));
  function rotate(q, v) {  // q v q*
    const u = [q[1], q[2], q[3]], w = q[0];
    const t = mul(cross(u, v), 2);
    return add(add(v, mul(t, w)), cross(u, t));
  }
  function qmul(a, b) {
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
      a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
      a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  }
  const transform = (p, q, v) => add(p, rotate(q, v));
  function euler(q) {  // Z-Y-X: roll, pitch, yaw in degrees
    const [w, x, y, z] = q, deg = 180 / Math.PI;
    const roll = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
    const pitch = Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x))));
    const yaw = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    return [roll * deg, pitch * deg, yaw * deg];
  }

  // ---- the scene as triangles (obstacles), once ----
  function boxTriangles(p, q, s) {
    const h = mul(s, 0.5), c = [];
    for (let i = 0; i < 8; ++i) {
      c.push(transform(p, q, [i & 1 ? h[0] : -h[0], i & 2 ? h[1] : -h[1], i & 4 ? h[2] : -h[2]]));
    }
    const faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
      [1, 5, 7, 3]];
    const t = [];
    for (const f of faces) {
      t.push([c[f[0]], c[f[1]], c[f[2]]], [c[f[0]], c[f[2]], c[f[3]]]);
    }
    return t;
  }
  function cylinderTriangles(p, q, r, len) {
    const n = 20, t = [], h = len / 2;
    for (let i = 0; i < n; ++i) {
      const a = 2 * Math.PI * i / n, b = 2 * Math.PI * (i + 1) / n;
      const a0 = transform(p, q, [r * Math.cos(a), r * Math.sin(a), -h]);
      const a1 = transform(p, q, [r * Math.cos(a), r * Math.sin(a), h]);
      const b0 = transform(p, q, [r * Math.cos(b), r * Math.sin(b), -h]);
      const b1 = transform(p, q, [r * Math.cos(b), r * Math.sin(b), h]);
      t.push([a0, b0, b1], [a0, b1, a1]);
      t.push([transform(p, q, [0, 0, h]), a1, b1], [transform(p, q, [0, 0, -h]), b0, a0]);
    }
    return t;
  }
  function sphereTriangles(p, r) {
    const nl = 10, nm = 16, t = [];
    const at = (i, j) => {
      const th = Math.PI * i / nl, ph = 2 * Math.PI * j / nm;
      return add(p, [r * Math.sin(th) * Math.cos(ph), r * Math.sin(th) * Math.sin(ph),
        r * Math.cos(th)]);
    };
    for (let i = 0; i < nl; ++i) {
      for (let j = 0; j < nm; ++j) {
        t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)], [at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
      }
    }
    return t;
  }
  const triangles = [];
  for (const o of D.obstacles) {
    let t = [];
    if (o.type === 'box') t = boxTriangles(o.p, o.q, o.size);
    else if (o.type === 'cylinder') t = cylinderTriangles(o.p, o.q, o.r, o.len);
    else if (o.type === 'sphere') t = sphereTriangles(o.p, o.r);
    else if (o.type === 'mesh') {
      for (let k = 0; k + 2 < o.t.length; k += 3) {
        t.push([o.t[k], o.t[k + 1], o.t[k + 2]].map((i) => transform(o.p, o.q, o.v[i])));
      }
    }
    for (const tri of t) triangles.push(tri);
  }

  // ---- bounds and the orbit camera ----
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (v) => { for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], v[k]); hi[k] = Math.max(hi[k], v[k]); } };
  grow(D.start); grow(D.goal);
  for (const run of D.runs) for (const s of run.states) grow(s.p);
  for (const o of D.objectives) grow(o);
  const centre = mul(add(lo, hi), 0.5);
  const extent = Math.max(4, norm(sub(hi, lo)));
  const home = { yaw: -2.2, pitch: 0.55, dist: 1.3 * extent, target: centre.slice() };
  let cam = Object.assign({}, home, { target: home.target.slice() });
  let eye, fwd, right, up, focal;
  const FOV = 50 * Math.PI / 180, NEAR = 0.05;

  function setBasis() {
    const cp = Math.cos(cam.pitch);
    eye = add(cam.target, mul([cp * Math.cos(cam.yaw), cp * Math.sin(cam.yaw), Math.sin(cam.pitch)],
      cam.dist));
    fwd = unit(sub(cam.target, eye));
    right = unit(cross(fwd, [0, 0, 1]));
    up = cross(right, fwd);
    focal = (canvas.height / 2) / Math.tan(FOV / 2);
  }
  function project(p) {
    const d = sub(p, eye), z = dot(d, fwd);
    if (z < NEAR) return null;
    return [canvas.width / 2 + focal * dot(d, right) / z, canvas.height / 2 - focal * dot(d, up) / z, z];
  }

  // ---- what to draw ----
  const layers = {};
  for (const el of document.querySelectorAll('input[data-layer]')) {
    layers[el.dataset.layer] = el;
    el.addEventListener('change', draw);
  }
  const on = (name) => !layers[name] || layers[name].checked;
  const frustumDepth = () => Number(document.getElementById('frustum-depth').value);
  const picked = () => Number(document.getElementById('state').value);

  function boxEdges(p, q, s) {
    const h = mul(s, 0.5), c = [];
    for (let i = 0; i < 8; ++i) {
      c.push(transform(p, q, [i & 1 ? h[0] : -h[0], i & 2 ? h[1] : -h[1], i & 4 ? h[2] : -h[2]]));
    }
    const e = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5],
      [2, 6], [3, 7]];
    return e.map(([a, b]) => [c[a], c[b]]);
  }
  function frustumEdges(p, q, camera, depth) {
    const cp = transform(p, q, camera.p), cq = qmul(q, camera.q);
    const d = Math.min(depth, camera.max), y = d * Math.tan(camera.hfov / 2),
      z = d * Math.tan(camera.vfov / 2);
    const c = [[d, y, z], [d, -y, z], [d, -y, -z], [d, y, -z]].map((v) => transform(cp, cq, v));
    const e = [];
    for (let k = 0; k < 4; ++k) e.push([cp, c[k]], [c[k], c[(k + 1) % 4]]);
    return e;
  }

  // Items sorted far to near: [depth, kind, ...].
  let frustaDrawn = 0;
  function collect() {
    const items = [];
    frustaDrawn = 0;
    const line = (a, b, colour, width, dash) => {
      const pa = project(a), pb = project(b);
      if (pa && pb) items.push([(pa[2] + pb[2]) / 2, 'line', pa, pb, colour, width, dash]);
    };
    if (on('grid')) {
      const z = Math.floor(lo[2]) - 1, x0 = Math.floor(lo[0]) - 2, x1 = Math.ceil(hi[0]) + 2,
        y0 = Math.floor(lo[1]) - 2, y1 = Math.ceil(hi[1]) + 2;
      for (let x = x0; x <= x1; ++x) line([x, y0, z], [x, y1, z], x === 0 ? '#999' : '#ddd', 1);
      for (let y = y0; y <= y1; ++y) line([x0, y, z], [x1, y, z], y === 0 ? '#999' : '#ddd', 1);
    }
    if (on('obstacles')) {
      const light = unit([0.4, 0.3, 0.85]);
      for (const t of triangles) {
        const p = t.map(project);
        if (!p[0] || !p[1] || !p[2]) continue;
        const n = unit(cross(sub(t[1], t[0]), sub(t[2], t[0])));
        const shade = Math.round(120 + 90 * Math.abs(dot(n, light)));
        items.push([(p[0][2] + p[1][2] + p[2][2]) / 3, 'tri', p, 'rgba(' + shade + ',' + shade + ',' +
          (shade + 10) + ',0.55)']);
      }
    }
    if (on('cloud')) {
      for (let k = 0; k + 2 < D.cloud.length; k += 3) {
        const p = project([D.cloud[k], D.cloud[k + 1], D.cloud[k + 2]]);
        if (p) items.push([p[2], 'dot', p, 1.2, '#777']);
      }
      for (let k = 0; k + 2 < D.features.length; k += 3) {
        const p = project([D.features[k], D.features[k + 1], D.features[k + 2]]);
        if (p) items.push([p[2], 'dot', p, 1.2, '#1f77b4']);
      }
    }
    if (on('objectives')) {
      for (const o of D.objectives) {
        const p = project(o);
        if (p) items.push([p[2] - 0.3, 'ball', p, Math.max(4, focal * 0.2 / p[2]), 'gold']);
      }
    }
    for (const [p, label] of [[D.start, 'start'], [D.goal, 'goal']]) {
      const q = project(p);
      if (q) items.push([q[2], 'label', q, label]);
    }
    D.runs.forEach((run, r) => {
      if (r > 0 && !on('compare')) return;
      const dash = r > 0 ? [8, 5] : null;
      run.states.forEach((s, i) => {
        const colour = s.sees ? SEEING : BLIND;
        if (i + 1 < run.states.length) line(s.p, run.states[i + 1].p, colour, r > 0 ? 2.5 : 4, dash);
        if (r > 0) return;
        const mark = i === picked();
        if (on('bodies') || mark) {
          for (const [a, b] of boxEdges(s.p, s.q, D.body)) line(a, b, colour, mark ? 2.5 : 1);
        }
        if (on('frusta') || mark) {
          ++frustaDrawn;
          for (const c of D.cameras) {
            for (const [a, b] of frustumEdges(s.p, s.q, c, frustumDepth())) {
              line(a, b, colour, mark ? 2 : 0.8);
            }
          }
        }
      });
    });
    items.sort((a, b) => b[0] - a[0]);
    return items;
  }

  function draw() {
    canvas.width = canvas.clientWidth * (window.devicePixelRatio || 1);
    canvas.height = canvas.clientHeight * (window.devicePixelRatio || 1);
    setBasis();
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    for (const it of collect()) {
      const kind = it[1];
      if (kind === 'line') {
        ctx.strokeStyle = it[4];
        ctx.lineWidth = it[5];
        ctx.setLineDash(it[6] || []);
        ctx.beginPath();
        ctx.moveTo(it[2][0], it[2][1]);
        ctx.lineTo(it[3][0], it[3][1]);
        ctx.stroke();
      } else if (kind === 'tri') {
        ctx.fillStyle = it[3];
        ctx.beginPath();
        ctx.moveTo(it[2][0][0], it[2][0][1]);
        ctx.lineTo(it[2][1][0], it[2][1][1]);
        ctx.lineTo(it[2][2][0], it[2][2][1]);
        ctx.closePath();
        ctx.fill();
      } else if (kind === 'dot') {
        ctx.fillStyle = it[4];
        ctx.fillRect(it[2][0] - it[3], it[2][1] - it[3], 2 * it[3], 2 * it[3]);
      } else if (kind === 'ball') {
        ctx.setLineDash([]);
        ctx.fillStyle = it[4];
        ctx.strokeStyle = '#000';
        ctx.lineWidth = 1;
        ctx.beginPath();
        ctx.arc(it[2][0], it[2][1], it[3], 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      } else if (kind === 'label') {
        ctx.fillStyle = '#000';
        ctx.font = (12 * (window.devicePixelRatio || 1)) + 'px sans-serif';
        ctx.fillRect(it[2][0] - 4, it[2][1] - 4, 8, 8);
        ctx.fillText(it[3], it[2][0] + 7, it[2][1] - 7);
      }
    }
    ctx.setLineDash([]);
    drawAxes();
    showState();
    body.dataset.state = String(picked());
    body.dataset.frusta = String(frustaDrawn);
    body.dataset.viewer = 'ready';
  }

  // A small x-y-z triad in the corner: which way the world axes point from here.
  function drawAxes() {
    const o = [70, canvas.height - 70], len = 45;
    [[[1, 0, 0], '#d62728', 'x'], [[0, 1, 0], '#2ca02c', 'y'], [[0, 0, 1], '#1f77b4', 'z']]
      .forEach(([v, colour, name]) => {
        const x = o[0] + len * dot(v, right), y = o[1] - len * dot(v, up);
        ctx.strokeStyle = colour;
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(o[0], o[1]);
        ctx.lineTo(x, y);
        ctx.stroke();
        ctx.fillStyle = colour;
        ctx.fillText(name, x + 3, y - 3);
      });
  }

  function showState() {
    const run = D.runs[0], i = picked(), s = run.states[i];
    const out = document.getElementById('state-info');
    if (!s) { out.textContent = 'no trajectory'; return; }
    const e = euler(s.q);
    out.textContent = 'state ' + i + ' of ' + run.states.length + ', t ' + s.t.toFixed(2) + ' s\n' +
      'position ' + s.p.map((v) => v.toFixed(2)).join(', ') + ' m\n' +
      'roll ' + e[0].toFixed(1) + '°, pitch ' + e[1].toFixed(1) + '°, yaw ' + e[2].toFixed(1) + '°\n' +
      'sees ' + s.visible + ' objective' + (s.visible === 1 ? '' : 's') + '\n' +
      'clearance ' + (s.clearance === null ? 'none (no obstacle)' : s.clearance.toFixed(3) + ' m');
  }

  // The first state that sees the most objectives (0 if none sees any).
  function firstBest(states) {
    let best = 0;
    states.forEach((s, i) => { if (s.visible > states[best].visible) best = i; });
    return best;
  }
  // #state=N and #frusta=all in the page's address.
  function fromAddress(slider) {
    for (const part of window.location.hash.replace(/^#/, '').split('&')) {
      const [key, value] = part.split('=');
      if (key === 'state' && /^[0-9]+$/.test(value || '') && Number(value) <= Number(slider.max)) {
        slider.value = value;
      } else if (key === 'state') {
        document.getElementById('errors').textContent += 'address: #state=' + value +
          ' is not a state (0 to ' + slider.max + '); showing state ' + slider.value + '\n';
      } else if (key === 'frusta' && value === 'all' && layers.frusta) {
        layers.frusta.checked = true;
      }
    }
  }

  // ---- controls: drag to orbit, shift- or right-drag to pan, wheel to zoom ----
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('mousedown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
  });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const s = cam.dist / focal * (window.devicePixelRatio || 1);
      cam.target = add(cam.target, add(mul(right, -dx * s), mul(up, dy * s)));
    } else {
      cam.yaw -= dx * 0.008;
      cam.pitch = Math.max(-1.5, Math.min(1.5, cam.pitch + dy * 0.008));
    }
    draw();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    cam.dist = Math.max(0.5, cam.dist * Math.exp(e.deltaY * 0.001));
    draw();
  }, { passive: false });
  const views = {
    home: () => Object.assign({}, home, { target: home.target.slice() }),
    top: () => ({ yaw: -Math.PI / 2, pitch: 1.5, dist: 1.3 * extent, target: centre.slice() }),
    side: () => ({ yaw: -Math.PI / 2, pitch: 0, dist: 1.3 * extent, target: centre.slice() }),
  };
  for (const el of document.querySelectorAll('button[data-view]')) {
    el.addEventListener('click', () => { cam = views[el.dataset.view](); draw(); });
  }
  const slider = document.getElementById('state');
  slider.max = String(Math.max(0, D.runs[0].states.length - 1));
  slider.value = String(firstBest(D.runs[0].states));
  fromAddress(slider);
  slider.addEventListener('input', draw);
  document.getElementById('frustum-depth').addEventListener('input', draw);
  window.addEventListener('resize', draw);
  body.dataset.states = String(D.runs[0].states.length);
  draw();
})();
