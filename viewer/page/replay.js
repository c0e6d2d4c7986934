// dds-swarm replay page: plain JavaScript, no library, nothing fetched. The run's data is the
// JSON of <script id="swarm-data"> (written by viewer/replay.cpp, format in docs/viewer.md).
// Live mode (the data has "live"; served by `swarm watch` / `swarm run --view`, see
// viewer/live_run.hpp): the page polls live.json on its own origin for new frames and events.
// window.swarmReplay is a small read-only hook for tests: state(), setFrame(f), frameCount.
(function () {
  'use strict';
  const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2',
    '#17becf', '#bcbd22', '#393b79', '#ad494a', '#637939'];
  const CENTROID_COLOUR = '#7f7f7f';
  const EVENT_COLOURS = { lost: '#d62728', rejoined: '#2ca02c', fault_min_altitude: '#ff7f0e',
    fault_diverged: '#9467bd', failsafe_entered: '#e377c2', failsafe_left: '#17becf' };
  const PER_UAV = 5;

  function fail(message) {
    document.body.innerHTML = '';
    const div = document.createElement('div');
    div.className = 'error';
    div.textContent = 'dds-swarm replay: ' + message;
    document.body.appendChild(div);
    throw new Error(message);
  }

  function decodeInt32(b64) {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Int32Array(bytes.buffer);
  }

  let D;
  try {
    D = JSON.parse(document.getElementById('swarm-data').textContent);
  } catch (e) {
    fail('the page holds no readable run data (' + e.message + ')');
  }
  if (D.format !== 1) fail('unknown data format ' + D.format);

  const LIVE = D.live || null;
  const N = D.uavs.length;
  const T = D.targets.length;
  const tEnd = D.t_end;  // the charts' time axis: the whole run, also while it is live
  const trailStride = D.decimation.trail_stride;

  // ---- frames (appendable: the live view adds them as they come) ----
  let F = 0, cap = 0;
  let pos = new Int32Array(0), tpos = new Int32Array(0), assigned = new Int32Array(0);
  const frameT = [], frameTicks = [], minSep = [];
  // World extents so far (bodies, footprints, targets, D).
  const ext = { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity, z1: 1 };
  let centre = [0, 0, 0], span = 1;

  function grow(need) {
    if (need <= cap) return;
    cap = Math.max(need, cap * 2, 16);
    const p = new Int32Array(cap * N * PER_UAV); p.set(pos); pos = p;
    const t = new Int32Array(cap * (T + 1) * 2); t.set(tpos); tpos = t;
    const a = new Int32Array(cap * N); a.set(assigned); assigned = a;
  }
  // Assignment per frame per UAV from [uav index, frame, target id] triples (every UAV at
  // frame 0 of the chunk, then the changes; -1 = centroid).
  function decodeAssign(a, frames) {
    const out = new Int32Array(frames * N);
    const changes = [];
    for (let c = 0; c < a.length; c += 3) changes.push([a[c], a[c + 1], a[c + 2]]);
    changes.sort((p, q) => p[1] - q[1]);
    const now = new Int32Array(N).fill(-1);
    let c = 0;
    for (let f = 0; f < frames; f++) {
      while (c < changes.length && changes[c][1] === f) { now[changes[c][0]] = changes[c][2]; c++; }
      out.set(now, f * N);
    }
    return out;
  }
  function extend(f) {
    for (let i = 0; i < N; i++) {
      const o = (f * N + i) * PER_UAV;
      const x = pos[o] / 100, y = pos[o + 1] / 100, z = pos[o + 2] / 100;
      if (x < ext.x0) ext.x0 = x; if (x > ext.x1) ext.x1 = x;
      if (y < ext.y0) ext.y0 = y; if (y > ext.y1) ext.y1 = y;
      if (z > ext.z1) ext.z1 = z;
    }
    for (let j = 0; j <= T; j++) {
      const x = tpos[(f * (T + 1) + j) * 2] / 100, y = tpos[(f * (T + 1) + j) * 2 + 1] / 100;
      const hl = j === T ? D.area.l / 2 : 0, hw = j === T ? D.area.w / 2 : 0;
      ext.x0 = Math.min(ext.x0, x - hl); ext.x1 = Math.max(ext.x1, x + hl);
      ext.y0 = Math.min(ext.y0, y - hw); ext.y1 = Math.max(ext.y1, y + hw);
    }
    centre = [(ext.x0 + ext.x1) / 2, (ext.y0 + ext.y1) / 2, 0];
    span = Math.max(ext.x1 - ext.x0, ext.y1 - ext.y0, 1);
  }
  // Keeps every second frame (the first included): the live view's bound on frames.
  function compact() {
    let g = 0;
    for (let f = 0; f < F; f += 2, g++) {
      pos.copyWithin(g * N * PER_UAV, f * N * PER_UAV, (f + 1) * N * PER_UAV);
      tpos.copyWithin(g * (T + 1) * 2, f * (T + 1) * 2, (f + 1) * (T + 1) * 2);
      assigned.copyWithin(g * N, f * N, (f + 1) * N);
      frameT[g] = frameT[f]; frameTicks[g] = frameTicks[f]; minSep[g] = minSep[f];
    }
    frameT.length = frameTicks.length = minSep.length = g;
    F = g;
  }
  function appendFrames(fr) {
    const k = fr.frame_ticks.length;
    if (!k) return 0;
    const p = decodeInt32(fr.positions), tp = decodeInt32(fr.target_positions);
    if (p.length !== k * N * PER_UAV || tp.length !== k * (T + 1) * 2 || fr.min_sep.length !== k) fail('inconsistent run data');
    const a = decodeAssign(fr.assign, k);
    const maxFrames = LIVE ? LIVE.max_frames : Infinity;
    for (let c = 0; c < k; c++) {
      if (F >= maxFrames) compact();
      grow(F + 1);
      pos.set(p.subarray(c * N * PER_UAV, (c + 1) * N * PER_UAV), F * N * PER_UAV);
      tpos.set(tp.subarray(c * (T + 1) * 2, (c + 1) * (T + 1) * 2), F * (T + 1) * 2);
      assigned.set(a.subarray(c * N, (c + 1) * N), F * N);
      frameTicks.push(fr.frame_ticks[c]); frameT.push(fr.frame_ticks[c] * D.dt); minSep.push(fr.min_sep[c]);
      extend(F);
      F++;
    }
    return k;
  }
  appendFrames(D);
  if (!LIVE && F === 0) fail('the run data holds no frame');
  const targetIndex = new Map(D.targets.map((t, j) => [t.id, j]));
  function colourOf(targetId) {
    const j = targetIndex.get(targetId);
    return j === undefined ? CENTROID_COLOUR : PALETTE[j % PALETTE.length];
  }
  const events = D.events.slice();

  function frameAt(t) {  // the last frame at or before t
    let lo = 0, hi = F - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (frameT[mid] <= t + 1e-9) lo = mid; else hi = mid - 1; }
    return lo;
  }

  // ---- state ----
  let cur = 0;          // fractional frame position
  let playing = false;
  let lastWall = 0;
  const drawn = { uavs: 0, targets: 0 };
  const topCam = { zoom: 1, px: 0, py: 0 };
  const orbit = { yaw: -0.6, pitch: 0.75, dist: 1.6 };

  // Interpolated sample of UAV i at the current position.
  function uavAt(i, fpos) {
    const f0 = Math.floor(fpos), f1 = Math.min(F - 1, f0 + 1), w = fpos - f0;
    const a = (f0 * N + i) * PER_UAV, b = (f1 * N + i) * PER_UAV;
    const v = [];
    for (let c = 0; c < PER_UAV; c++) v.push((pos[a + c] * (1 - w) + pos[b + c] * w) / 100);
    return { x: v[0], y: v[1], z: v[2], gx: v[3], gy: v[4], assigned: assigned[f0 * N + i] };
  }
  function targetAt(j, fpos) {  // j = T: the centroid
    const f0 = Math.floor(fpos), f1 = Math.min(F - 1, f0 + 1), w = fpos - f0;
    const a = (f0 * (T + 1) + j) * 2, b = (f1 * (T + 1) + j) * 2;
    return { x: (tpos[a] * (1 - w) + tpos[b] * w) / 100, y: (tpos[a + 1] * (1 - w) + tpos[b + 1] * w) / 100 };
  }

  // ---- canvases ----
  function fit(canvas) {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(10, Math.round(r.width * dpr)), h = Math.max(10, Math.round(r.height * dpr));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx, w: r.width, h: r.height };
  }

  const topCanvas = document.getElementById('top');
  const perspCanvas = document.getElementById('persp');
  const timeline = document.getElementById('timeline');
  const sepChart = document.getElementById('sepchart');
  const assignChart = document.getElementById('assignchart');
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const clock = document.getElementById('clock');

  function topTransform(w, h) {
    const s = Math.min(w, h) / (span * 1.08) * topCam.zoom;
    return {
      s,
      X: (x) => w / 2 + (x - centre[0]) * s + topCam.px,
      Y: (y) => h / 2 - (y - centre[1]) * s + topCam.py,
    };
  }

  function heading(u, i, fpos) {
    let dx = u.gx - u.x, dy = u.gy - u.y;
    if (Math.hypot(dx, dy) < 1e-6 && fpos >= 1) {
      const p = uavAt(i, fpos - 1);
      dx = u.x - p.x; dy = u.y - p.y;
    }
    return Math.atan2(dy, dx);
  }

  // Obstacles (MODEL.md §12), moved with their motion to the frame's time.
  const OBSTACLES = D.obstacles || [];
  function obstacleAt(o, t) {
    const m = o.motion;
    if (m.type === 'constant_velocity') return { x: o.x + m.vx * t, y: o.y + m.vy * t };
    if (m.type === 'circle') {
      const a = m.omega * t + m.phase_deg * Math.PI / 180;
      return { x: o.x + m.radius * Math.cos(a), y: o.y + m.radius * Math.sin(a) };
    }
    return { x: o.x, y: o.y };
  }
  function drawObstaclesTop(ctx, tr) {
    const t = frameT[Math.floor(cur)];
    for (const o of OBSTACLES) {
      const c = obstacleAt(o, t);
      ctx.fillStyle = 'rgba(90, 96, 110, 0.35)'; ctx.strokeStyle = '#5a606e'; ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(tr.X(c.x), tr.Y(c.y), o.radius * tr.s, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      ctx.setLineDash([3, 3]);
      ctx.beginPath(); ctx.arc(tr.X(c.x), tr.Y(c.y), (o.radius + o.clearance) * tr.s, 0, 2 * Math.PI); ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = '#5a606e'; ctx.font = '10px sans-serif';
      ctx.fillText('O' + o.id, tr.X(c.x) + 3, tr.Y(c.y) - 3);
    }
  }
  function drawObstaclesPersp(ctx, P) {
    const t = frameT[Math.floor(cur)];
    ctx.strokeStyle = '#5a606e'; ctx.lineWidth = 1.2;
    for (const o of OBSTACLES) {
      const c = obstacleAt(o, t);
      const rings = o.shape === 'sphere'
        ? [[o.z, o.radius], [o.z - o.radius * 0.7, o.radius * 0.71], [o.z + o.radius * 0.7, o.radius * 0.71]]
        : [[0, o.radius], [o.height, o.radius]];
      for (const [z, r] of rings) {
        ctx.beginPath();
        for (let k = 0; k <= 24; k++) {
          const a = 2 * Math.PI * k / 24;
          const p = P(c.x + r * Math.cos(a), c.y + r * Math.sin(a), z);
          if (!p) continue;
          if (k === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]);
        }
        ctx.stroke();
      }
      if (o.shape !== 'sphere') {
        ctx.beginPath();
        for (let k = 0; k < 4; k++) {
          const a = Math.PI * k / 2;
          line3(ctx, P, [c.x + o.radius * Math.cos(a), c.y + o.radius * Math.sin(a), 0],
                [c.x + o.radius * Math.cos(a), c.y + o.radius * Math.sin(a), o.height]);
        }
        ctx.stroke();
      }
    }
  }

  function drawTop() {
    const { ctx, w, h } = fit(topCanvas);
    const tr = topTransform(w, h);
    ctx.clearRect(0, 0, w, h);
    // grid
    const stepM = Math.pow(10, Math.floor(Math.log10(span / 4)));
    ctx.strokeStyle = '#eceef2'; ctx.lineWidth = 1;
    ctx.beginPath();
    for (let gx = Math.floor((ext.x0 - span) / stepM) * stepM; gx <= ext.x1 + span; gx += stepM) { ctx.moveTo(tr.X(gx), 0); ctx.lineTo(tr.X(gx), h); }
    for (let gy = Math.floor((ext.y0 - span) / stepM) * stepM; gy <= ext.y1 + span; gy += stepM) { ctx.moveTo(0, tr.Y(gy)); ctx.lineTo(w, tr.Y(gy)); }
    ctx.stroke();
    ctx.fillStyle = '#8a909c'; ctx.font = '11px sans-serif';
    ctx.fillText('grid ' + stepM + ' m', 6, h - 6);
    // search area D, centred on the centroid
    const c = targetAt(T, cur);
    ctx.strokeStyle = '#9aa3b5'; ctx.setLineDash([6, 4]);
    ctx.strokeRect(tr.X(c.x - D.area.l / 2), tr.Y(c.y + D.area.w / 2), D.area.l * tr.s, D.area.w * tr.s);
    ctx.setLineDash([]);
    ctx.fillStyle = CENTROID_COLOUR;
    ctx.fillRect(tr.X(c.x) - 3, tr.Y(c.y) - 3, 6, 6);
    // trails
    const f0 = Math.floor(cur);
    const trailStep = Math.max(1, Math.ceil((f0 + 1) * Math.ceil(N / trailStride) / 400000));
    ctx.lineWidth = 1.2; ctx.globalAlpha = 0.55;
    for (let i = 0; i < N; i += trailStride) {
      ctx.strokeStyle = colourOf(assigned[f0 * N + i]);
      ctx.beginPath();
      for (let f = 0; f <= f0; f += trailStep) {
        const o = (f * N + i) * PER_UAV;
        const X = tr.X(pos[o] / 100), Y = tr.Y(pos[o + 1] / 100);
        if (f === 0) ctx.moveTo(X, Y); else ctx.lineTo(X, Y);
      }
      const u = uavAt(i, cur);
      ctx.lineTo(tr.X(u.x), tr.Y(u.y));
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    drawObstaclesTop(ctx, tr);
    // targets
    drawn.targets = 0;
    for (let j = 0; j < T; j++) {
      const p = targetAt(j, cur);
      const X = tr.X(p.x), Y = tr.Y(p.y);
      ctx.strokeStyle = PALETTE[j % PALETTE.length]; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(X, Y, 7, 0, 2 * Math.PI); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(X - 10, Y); ctx.lineTo(X + 10, Y); ctx.moveTo(X, Y - 10); ctx.lineTo(X, Y + 10); ctx.stroke();
      ctx.fillStyle = PALETTE[j % PALETTE.length]; ctx.font = 'bold 11px sans-serif';
      ctx.fillText('T' + D.targets[j].id, X + 9, Y - 9);
      drawn.targets++;
    }
    // footprints and bodies
    drawn.uavs = 0;
    const size = N > 2000 ? 2 : N > 200 ? 3.5 : 6;
    for (let i = 0; i < N; i++) {
      const u = uavAt(i, cur);
      const X = tr.X(u.x), Y = tr.Y(u.y);
      const col = colourOf(u.assigned);
      if (N <= 2000) {
        ctx.strokeStyle = col; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(X, Y); ctx.lineTo(tr.X(u.gx), tr.Y(u.gy)); ctx.stroke();
        ctx.beginPath(); ctx.arc(tr.X(u.gx), tr.Y(u.gy), Math.max(1.5, size / 2.5), 0, 2 * Math.PI); ctx.stroke();
      }
      const a = heading(u, i, cur);
      ctx.fillStyle = col;
      ctx.beginPath();
      ctx.moveTo(X + Math.cos(a) * size * 1.6, Y - Math.sin(a) * size * 1.6);
      ctx.lineTo(X + Math.cos(a + 2.5) * size, Y - Math.sin(a + 2.5) * size);
      ctx.lineTo(X + Math.cos(a - 2.5) * size, Y - Math.sin(a - 2.5) * size);
      ctx.closePath(); ctx.fill();
      if (N <= 60) { ctx.fillStyle = '#1d2330'; ctx.font = '10px sans-serif'; ctx.fillText(String(D.uavs[i]), X + 7, Y + 12); }
      drawn.uavs++;
    }
  }

  // ---- 3-D: orbit camera around the run's centre, perspective projection ----
  function projector(w, h) {
    const cy = Math.cos(orbit.yaw), sy = Math.sin(orbit.yaw), cp = Math.cos(orbit.pitch), sp = Math.sin(orbit.pitch);
    const dist = span * orbit.dist, f = Math.min(w, h) * 1.1;
    return (x, y, z) => {
      const dx = x - centre[0], dy = y - centre[1], dz = z - centre[2];
      const xr = cy * dx - sy * dy, yr = sy * dx + cy * dy;  // yaw about z
      const depth = cp * yr + sp * dz;                       // pitch: camera looks down
      const up = -sp * yr + cp * dz;
      const zc = dist + depth;
      if (zc <= span * 0.02) return null;
      return [w / 2 + f * xr / zc, h / 2 - f * up / zc, zc];
    };
  }

  function line3(ctx, P, a, b) {
    const p = P(...a), q = P(...b);
    if (!p || !q) return;
    ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]);
  }

  function drawPersp() {
    const { ctx, w, h } = fit(perspCanvas);
    const P = projector(w, h);
    ctx.clearRect(0, 0, w, h);
    const stepM = Math.pow(10, Math.floor(Math.log10(span / 4)));
    const gx0 = Math.floor(ext.x0 / stepM) * stepM, gx1 = Math.ceil(ext.x1 / stepM) * stepM;
    const gy0 = Math.floor(ext.y0 / stepM) * stepM, gy1 = Math.ceil(ext.y1 / stepM) * stepM;
    ctx.strokeStyle = '#e3e6eb'; ctx.lineWidth = 1; ctx.beginPath();
    for (let x = gx0; x <= gx1 + 1e-9; x += stepM) line3(ctx, P, [x, gy0, 0], [x, gy1, 0]);
    for (let y = gy0; y <= gy1 + 1e-9; y += stepM) line3(ctx, P, [gx0, y, 0], [gx1, y, 0]);
    ctx.stroke();
    // axes
    const axisLen = stepM;
    [['x', [axisLen, 0, 0], '#d62728'], ['y', [0, axisLen, 0], '#2ca02c'], ['z', [0, 0, axisLen], '#1f77b4']].forEach(([name, v, col]) => {
      ctx.strokeStyle = col; ctx.lineWidth = 2; ctx.beginPath();
      line3(ctx, P, [gx0, gy0, 0], [gx0 + v[0], gy0 + v[1], v[2]]); ctx.stroke();
      const p = P(gx0 + v[0] * 1.15, gy0 + v[1] * 1.15, v[2] * 1.15);
      if (p) { ctx.fillStyle = col; ctx.font = '11px sans-serif'; ctx.fillText(name, p[0], p[1]); }
    });
    // search area D on the ground
    const c = targetAt(T, cur);
    ctx.strokeStyle = '#9aa3b5'; ctx.setLineDash([6, 4]); ctx.lineWidth = 1; ctx.beginPath();
    const hl = D.area.l / 2, hw = D.area.w / 2;
    const corners = [[c.x - hl, c.y - hw, 0], [c.x + hl, c.y - hw, 0], [c.x + hl, c.y + hw, 0], [c.x - hl, c.y + hw, 0]];
    for (let k = 0; k < 4; k++) line3(ctx, P, corners[k], corners[(k + 1) % 4]);
    ctx.stroke(); ctx.setLineDash([]);
    drawObstaclesPersp(ctx, P);
    // targets
    for (let j = 0; j < T; j++) {
      const t = targetAt(j, cur);
      const z = D.targets[j].z;
      const p = P(t.x, t.y, z);
      if (!p) continue;
      ctx.strokeStyle = PALETTE[j % PALETTE.length]; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(p[0], p[1], 6, 0, 2 * Math.PI); ctx.stroke();
      ctx.fillStyle = PALETTE[j % PALETTE.length]; ctx.font = 'bold 11px sans-serif';
      ctx.fillText('T' + D.targets[j].id, p[0] + 8, p[1] - 8);
    }
    // trails
    const f0 = Math.floor(cur);
    const trailStep = Math.max(1, Math.ceil((f0 + 1) * Math.ceil(N / trailStride) / 200000));
    ctx.lineWidth = 1.2; ctx.globalAlpha = 0.55;
    for (let i = 0; i < N; i += trailStride) {
      ctx.strokeStyle = colourOf(assigned[f0 * N + i]);
      ctx.beginPath();
      let started = false;
      for (let f = 0; f <= f0; f += trailStep) {
        const o = (f * N + i) * PER_UAV;
        const p = P(pos[o] / 100, pos[o + 1] / 100, pos[o + 2] / 100);
        if (!p) { started = false; continue; }
        if (!started) { ctx.moveTo(p[0], p[1]); started = true; } else ctx.lineTo(p[0], p[1]);
      }
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    // bodies (far first), a drop line to the footprint on the ground
    const order = [];
    for (let i = 0; i < N; i++) {
      const u = uavAt(i, cur);
      const p = P(u.x, u.y, u.z);
      if (p) order.push([p[2], i, u, p]);
    }
    order.sort((a, b) => b[0] - a[0]);
    const size = N > 2000 ? 1.5 : N > 200 ? 2.5 : 4.5;
    for (const [, i, u, p] of order) {
      const col = colourOf(u.assigned);
      if (N <= 2000) {
        const g = P(u.gx, u.gy, 0);
        if (g) {
          ctx.strokeStyle = col; ctx.globalAlpha = 0.35; ctx.setLineDash([3, 3]); ctx.lineWidth = 1;
          ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(g[0], g[1]); ctx.stroke();
          ctx.setLineDash([]); ctx.globalAlpha = 1;
          ctx.beginPath(); ctx.arc(g[0], g[1], 2, 0, 2 * Math.PI); ctx.stroke();
        }
      }
      ctx.fillStyle = col;
      ctx.beginPath(); ctx.arc(p[0], p[1], size, 0, 2 * Math.PI); ctx.fill();
      if (N <= 60) { ctx.fillStyle = '#1d2330'; ctx.font = '10px sans-serif'; ctx.fillText(String(D.uavs[i]), p[0] + 6, p[1] - 6); }
    }
  }

  // ---- charts (x axis: time 0 .. tEnd) ----
  const PAD = { l: 42, r: 16, t: 8, b: 20 };
  function chartX(t, w) { return PAD.l + (w - PAD.l - PAD.r) * (tEnd > 0 ? t / tEnd : 0); }
  function chartT(x, w) { return Math.max(0, Math.min(tEnd, (x - PAD.l) / (w - PAD.l - PAD.r) * tEnd)); }
  function timeAxis(ctx, w, h) {
    ctx.strokeStyle = '#c3c8d1'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(PAD.l, h - PAD.b); ctx.lineTo(w - PAD.r, h - PAD.b); ctx.stroke();
    ctx.fillStyle = '#6b7280'; ctx.font = '10px sans-serif';
    const step = niceStep(tEnd / 6);
    for (let t = 0; t <= tEnd + 1e-9; t += step) {
      const x = chartX(t, w);
      ctx.fillText(String(+t.toFixed(3)), x - 6, h - 6);
    }
    ctx.fillText('t [s]', w - PAD.r - 22, h - PAD.b - 3);
  }
  function niceStep(raw) {
    if (!(raw > 0)) return 1;
    const e = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / e;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
  }
  function cursor(ctx, w, h) {
    const x = chartX(frameT[Math.floor(cur)], w);
    ctx.strokeStyle = '#1d2330'; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(x, PAD.t); ctx.lineTo(x, h - PAD.b); ctx.stroke();
  }

  function drawSepChart() {
    const { ctx, w, h } = fit(sepChart);
    ctx.clearRect(0, 0, w, h);
    // y range: up to 1.3 x the 90th percentile (the approach from far away is clipped, so
    // close passes stay readable), at least 2.5 collision radii.
    const vals = minSep.filter((v) => v !== null).sort((a, b) => a - b);
    let max = D.collision_radius * 2.5;
    if (vals.length) max = Math.max(max, Math.min(vals[vals.length - 1], 1.3 * vals[Math.floor(0.9 * (vals.length - 1))]));
    const clipped = vals.length && vals[vals.length - 1] > max;
    const Y = (v) => PAD.t + (h - PAD.t - PAD.b) * (1 - Math.min(v, max) / max);
    ctx.fillStyle = '#6b7280'; ctx.font = '10px sans-serif';
    const step = niceStep(max / 4);
    ctx.strokeStyle = '#f0f1f4';
    for (let v = 0; v <= max + 1e-9; v += step) {
      ctx.fillText(String(+v.toFixed(2)), 4, Y(v) + 3);
      ctx.beginPath(); ctx.moveTo(PAD.l, Y(v)); ctx.lineTo(w - PAD.r, Y(v)); ctx.stroke();
    }
    ctx.strokeStyle = '#d62728'; ctx.setLineDash([5, 4]);
    ctx.beginPath(); ctx.moveTo(PAD.l, Y(D.collision_radius)); ctx.lineTo(w - PAD.r, Y(D.collision_radius)); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#d62728'; ctx.fillText('collision radius ' + D.collision_radius + ' m', PAD.l + 4, Y(D.collision_radius) - 3);
    if (clipped) { ctx.fillStyle = '#6b7280'; ctx.fillText('(clipped above ' + (+max.toFixed(2)) + ' m)', w - PAD.r - 130, PAD.t + 10); }
    ctx.strokeStyle = '#1f77b4'; ctx.lineWidth = 1.5; ctx.beginPath();
    let pen = false;
    for (let f = 0; f < F; f++) {
      const v = minSep[f];
      if (v === null) { pen = false; continue; }
      const x = chartX(frameT[f], w);
      if (!pen) { ctx.moveTo(x, Y(v)); pen = true; } else ctx.lineTo(x, Y(v));
    }
    ctx.stroke();
    timeAxis(ctx, w, h);
    cursor(ctx, w, h);
  }

  const lanes = N <= 40;
  function drawAssignChart() {
    const { ctx, w, h } = fit(assignChart);
    ctx.clearRect(0, 0, w, h);
    const plotH = h - PAD.t - PAD.b;
    ctx.font = '10px sans-serif';
    if (lanes) {  // one lane per UAV, coloured by its target
      const laneH = plotH / N;
      for (let i = 0; i < N; i++) {
        const y = PAD.t + i * laneH;
        let f = 0;
        while (f < F) {
          const a = assigned[f * N + i];
          let g = f + 1;
          while (g < F && assigned[g * N + i] === a) g++;
          ctx.fillStyle = colourOf(a);
          const x0 = chartX(frameT[f], w), x1 = g < F ? chartX(frameT[g], w) : w - PAD.r;
          ctx.fillRect(x0, y + laneH * 0.12, Math.max(1, x1 - x0), laneH * 0.76);
          f = g;
        }
        if (laneH >= 8) { ctx.fillStyle = '#4a5160'; ctx.fillText('uav ' + D.uavs[i], 2, y + laneH / 2 + 3); }
      }
    } else {  // number of UAVs per target (and the centroid) over time
      const ids = D.targets.map((t) => t.id).concat([-1]);
      const counts = ids.map(() => new Int32Array(F));
      const slot = new Map(ids.map((id, s) => [id, s]));
      for (let f = 0; f < F; f++) for (let i = 0; i < N; i++) { const s = slot.get(assigned[f * N + i]); if (s !== undefined) counts[s][f]++; }
      let max = 1;
      counts.forEach((c) => c.forEach((v) => { if (v > max) max = v; }));
      const Y = (v) => PAD.t + plotH * (1 - v / max);
      ctx.fillStyle = '#6b7280'; ctx.fillText(String(max), 4, Y(max) + 8); ctx.fillText('0', 4, Y(0));
      ids.forEach((id, s) => {
        ctx.strokeStyle = colourOf(id); ctx.lineWidth = 1.5; ctx.beginPath();
        for (let f = 0; f < F; f++) { const x = chartX(frameT[f], w); if (f === 0) ctx.moveTo(x, Y(counts[s][f])); else ctx.lineTo(x, Y(counts[s][f])); }
        ctx.stroke();
      });
    }
    timeAxis(ctx, w, h);
    cursor(ctx, w, h);
  }

  function drawTimeline() {
    const { ctx, w, h } = fit(timeline);
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = '#eef0f3'; ctx.fillRect(PAD.l, 4, w - PAD.l - PAD.r, h - 8);
    for (const e of events) {
      const x = chartX(e.t, w);
      ctx.fillStyle = EVENT_COLOURS[e.event] || '#1d2330';
      ctx.fillRect(x - 1.5, 4, 3, h - 8);
    }
    ctx.fillStyle = '#6b7280'; ctx.font = '10px sans-serif';
    ctx.fillText(events.length ? events.length + ' events' : 'no events', 2, h / 2 + 3);
    const x = chartX(frameT[Math.floor(cur)], w);
    ctx.fillStyle = '#1d2330';
    ctx.beginPath(); ctx.moveTo(x - 5, 0); ctx.lineTo(x + 5, 0); ctx.lineTo(x, 7); ctx.fill();
  }

  function updateClock() {
    const f = Math.floor(cur);
    clock.textContent = 't = ' + frameT[f].toFixed(2) + ' / ' + tEnd.toFixed(2) + ' s  (tick ' + frameTicks[f] +
      ', frame ' + (f + 1) + '/' + F + ')';
  }

  function drawAll() {
    if (F === 0) {  // live, before the first sample
      for (const c of [topCanvas, perspCanvas, sepChart, assignChart, timeline]) { const { ctx, w, h } = fit(c); ctx.clearRect(0, 0, w, h); }
      clock.textContent = 'waiting for the first telemetry sample';
      return;
    }
    drawTop(); drawPersp(); drawSepChart(); drawAssignChart(); drawTimeline(); updateClock();
  }

  // follow: (live) the view stays on the newest frame as frames arrive.
  let follow = true;
  function setFrame(f) {
    cur = Math.max(0, Math.min(F - 1, f));
    follow = cur >= F - 1;
    slider.max = String(Math.max(0, F - 1));
    slider.value = String(Math.floor(cur));
    drawAll();
  }

  // ---- interaction ----
  slider.max = String(Math.max(0, F - 1));
  slider.addEventListener('input', () => { playing = false; playButton.textContent = 'Play'; setFrame(Number(slider.value)); });
  function togglePlay() {
    if (F === 0) return;
    playing = !playing;
    if (playing && cur >= F - 1) cur = 0;
    playButton.textContent = playing ? 'Pause' : 'Play';
    lastWall = performance.now();
    if (playing) requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', togglePlay);
  document.addEventListener('keydown', (e) => { if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); togglePlay(); } });
  function tick(now) {
    if (!playing) return;
    const simDt = (now - lastWall) / 1000 * Number(speedSelect.value);
    lastWall = now;
    const t = Math.min(frameT[F - 1], frameT[Math.floor(cur)] + (cur - Math.floor(cur)) * frameSpan(Math.floor(cur)) + simDt);
    const f0 = frameAt(t);
    const next = Math.min(F - 1, f0 + 1);
    const frac = next > f0 ? (t - frameT[f0]) / (frameT[next] - frameT[f0]) : 0;
    cur = f0 + Math.max(0, Math.min(1, frac));
    if (cur >= F - 1) { cur = F - 1; playing = false; playButton.textContent = 'Play'; }
    follow = cur >= F - 1;
    slider.value = String(Math.floor(cur));
    drawAll();
    if (playing) requestAnimationFrame(tick);
  }
  function frameSpan(f) { return f + 1 < F ? frameT[f + 1] - frameT[f] : 0; }

  function jumpFromChart(canvas, ev) {
    const r = canvas.getBoundingClientRect();
    playing = false; playButton.textContent = 'Play';
    if (F) setFrame(frameAt(chartT(ev.clientX - r.left, r.width)));
  }
  [sepChart, assignChart, timeline].forEach((c) => c.addEventListener('click', (ev) => jumpFromChart(c, ev)));

  function dragger(canvas, onDrag, onWheel, onReset) {
    let last = null;
    canvas.addEventListener('mousedown', (e) => { last = [e.clientX, e.clientY]; canvas.style.cursor = 'grabbing'; });
    window.addEventListener('mouseup', () => { last = null; canvas.style.cursor = 'grab'; });
    window.addEventListener('mousemove', (e) => {
      if (!last) return;
      onDrag(e.clientX - last[0], e.clientY - last[1]);
      last = [e.clientX, e.clientY];
      drawAll();
    });
    canvas.addEventListener('wheel', (e) => { e.preventDefault(); onWheel(e); drawAll(); }, { passive: false });
    canvas.addEventListener('dblclick', () => { onReset(); drawAll(); });
  }
  dragger(topCanvas, (dx, dy) => { topCam.px += dx; topCam.py += dy; }, (e) => {
    const r = topCanvas.getBoundingClientRect();
    const k = Math.exp(-e.deltaY * 0.0015);
    const mx = e.clientX - r.left - r.width / 2, my = e.clientY - r.top - r.height / 2;
    topCam.px = mx - (mx - topCam.px) * k; topCam.py = my - (my - topCam.py) * k;
    topCam.zoom *= k;
  }, () => { topCam.zoom = 1; topCam.px = 0; topCam.py = 0; });
  dragger(perspCanvas, (dx, dy) => {
    orbit.yaw -= dx * 0.008;
    orbit.pitch = Math.max(0.05, Math.min(1.55, orbit.pitch + dy * 0.006));
  }, (e) => { orbit.dist = Math.max(0.15, Math.min(8, orbit.dist * Math.exp(e.deltaY * 0.0012))); },
  () => { orbit.yaw = -0.6; orbit.pitch = 0.75; orbit.dist = 1.6; });
  window.addEventListener('resize', drawAll);

  // ---- side panel ----
  function el(tag, text, cls) { const e = document.createElement(tag); if (text !== undefined) e.textContent = text; if (cls) e.className = cls; return e; }
  document.getElementById('title').textContent = 'dds-swarm replay: ' + D.scenario.name;
  document.title = D.scenario.name + ' - dds-swarm replay';
  const S = D.summary;
  const statusLine = document.getElementById('status');
  const about = ' - ' + N + ' UAVs, ' + T + ' targets, ' + D.decimation.ticks + ' ticks of ' + D.dt + ' s';
  statusLine.textContent = (S.status || '') + (S.mode ? ' (' + S.mode + ')' : '') + about;
  const sc = document.getElementById('scenario');
  sc.appendChild(el('div', D.scenario.description));
  sc.appendChild(el('div', 'source: ' + D.scenario.source));
  const legend = document.getElementById('legend');
  D.targets.forEach((t, j) => {
    const row = el('div');
    const sw = el('span', undefined, 'swatch'); sw.style.background = PALETTE[j % PALETTE.length];
    row.appendChild(sw); row.appendChild(document.createTextNode('target ' + t.id + ' (' + t.motion + ', z = ' + t.z + ' m)'));
    legend.appendChild(row);
  });
  { const row = el('div'); const sw = el('span', undefined, 'swatch'); sw.style.background = CENTROID_COLOUR;
    row.appendChild(sw); row.appendChild(document.createTextNode('centroid (-1); dashed: search area D')); legend.appendChild(row); }
  const run = document.getElementById('run');
  if (S.min_pair_distance) {
    run.appendChild(el('div', 'min pair distance ' + (+S.min_pair_distance.value.toFixed(3)) + ' m at t = ' +
      S.min_pair_distance.t + ' s (uavs ' + S.min_pair_distance.pair.join(', ') + ')'));
  }
  if (S.collision !== undefined) run.appendChild(el('div', 'collision (< ' + S.collision_radius + ' m): ' + (S.collision ? 'YES' : 'no')));
  const ev = document.getElementById('events');
  let eventRows = 0;
  function listEvents() {  // rows for events[eventRows ..], at most 500 in all
    if (ev.dataset.none) { ev.textContent = ''; delete ev.dataset.none; }
    for (; eventRows < Math.min(events.length, 500); eventRows++) {
      const e = events[eventRows];
      const row = el('div', 't = ' + (+e.t.toFixed(6)) + ' s: uav ' + e.uav + ' ' + e.event, 'event');
      row.style.color = EVENT_COLOURS[e.event] || '#1d2330';
      row.addEventListener('click', () => { playing = false; playButton.textContent = 'Play'; if (F) setFrame(frameAt(e.t)); });
      ev.appendChild(row);
    }
    const more = document.getElementById('events-more');
    if (more) more.remove();
    if (events.length > 500) { const m = el('div', '... ' + (events.length - 500) + ' more (on the timeline)'); m.id = 'events-more'; ev.appendChild(m); }
    if (!events.length) { ev.appendChild(el('div', 'none')); ev.dataset.none = '1'; }
  }
  listEvents();
  const params = document.getElementById('params');
  D.params.forEach(([k, v, unit]) => {
    const tr = el('tr');
    tr.appendChild(el('td', k)); tr.appendChild(el('td', v + (unit ? ' ' + unit : '')));
    params.appendChild(tr);
  });
  function describeFrames(recorded) {
    document.getElementById('decimation').textContent = F + ' frames of ' + recorded +
      (LIVE ? ' samples received: ' : ' recorded ticks: ') + D.decimation.rule + '.';
  }
  describeFrames(D.decimation.recorded_ticks);
  if (lanes) document.getElementById('assign-label').firstChild.textContent = 'Assignment per UAV (colour = target) ';
  else document.getElementById('assign-label').firstChild.textContent = 'UAVs per target ';

  // ---- live: poll live.json (same origin) for frames and events ----
  const live = LIVE ? { status: LIVE, seq: LIVE.seq, connected: true, polls: 0, failures: 0, done: false } : null;
  function showLive() {
    const st = live.status;
    const where = st.tick >= 0 ? 'tick ' + st.tick + ' / ' + (st.ticks - 1) : 'no sample yet';
    const what = { gathering: 'waiting for the agents', running: 'running', finished: 'finished', sim_gone: 'the sim has gone' }[st.phase] || st.phase;
    statusLine.textContent = 'LIVE (' + st.mode + ', domain ' + st.domain + ', run ' + st.run_id + '): ' + what + ', ' +
      where + (live.connected ? '' : ' - the live server has stopped; this is the last state received') + about;
  }
  function liveUpdate(j) {
    if (j.status.run_id !== LIVE.run_id) { location.reload(); return; }
    live.status = j.status;
    const wasLast = follow || F === 0;
    appendFrames(j.frames);
    if (j.frames.seqs.length) live.seq = j.frames.seqs[j.frames.seqs.length - 1];
    for (const e of j.events) events.push(e);
    listEvents();
    describeFrames(j.status.samples);
    if (wasLast && !playing) setFrame(F - 1); else { slider.max = String(Math.max(0, F - 1)); drawAll(); }
    live.done = (j.status.phase === 'finished' && j.status.tick === j.status.ticks - 1) || j.status.phase === 'sim_gone';
  }
  async function poll() {
    try {
      const r = await fetch('live.json?after=' + live.seq + '&events=' + events.length, { cache: 'no-store' });
      if (!r.ok) throw new Error('HTTP ' + r.status);
      liveUpdate(await r.json());
      live.connected = true;
      live.polls++;
    } catch (e) {
      live.connected = false;
      live.failures++;
    }
    showLive();
    // Done: the final state is here (the page keeps it); nothing more to ask for.
    if (!live.done) setTimeout(poll, live.connected ? 100 : 2000);
  }

  // ---- test hook (read-only) ----
  window.swarmReplay = Object.freeze({
    get frameCount() { return F; },
    state() {
      if (F === 0) return { frame: -1, tick: -1, t: NaN, playing, uavs: [], targets: [], drawn: { uavs: 0, targets: 0 }, live: liveState() };
      const f = Math.floor(cur);
      const uavs = [];
      for (let i = 0; i < N; i++) uavs.push({ id: D.uavs[i], ...uavAt(i, cur) });
      const targets = [];
      for (let j = 0; j < T; j++) targets.push({ id: D.targets[j].id, ...targetAt(j, cur) });
      return { frame: f, tick: frameTicks[f], t: frameT[f], playing, uavs, targets,
        drawn: { uavs: drawn.uavs, targets: drawn.targets }, live: liveState() };
    },
    setFrame(f) { playing = false; playButton.textContent = 'Play'; setFrame(f); },
  });
  function liveState() {
    return live ? { phase: live.status.phase, tick: live.status.tick, samples: live.status.samples, connected: live.connected,
      polls: live.polls, failures: live.failures, done: live.done, follow } : null;
  }
  if (live) { document.title = D.scenario.name + ' - dds-swarm live'; document.getElementById('title').textContent = 'dds-swarm live: ' + D.scenario.name;
    setFrame(F - 1); showLive(); poll(); } else setFrame(0);
})();
