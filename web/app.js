// The pitted-surface BRDF explorer. A classic script (no ES modules), so that the page also works
// opened from disk (file://). The model runs in WebAssembly (pkg/, built from crates/pitted-wasm
// with wasm-bindgen --target no-modules); this file only wires the controls and draws.
'use strict';

(function () {
  // wasm-bindgen's no-modules glue declares a global `let wasm_bindgen` (not a property of self)
  const W = wasm_bindgen; // eslint-disable-line no-undef
  const DEG = Math.PI / 180;
  const PREC = 8; // significant digits of the read-outs

  // Resolutions of the views ("default resolution" for the timing in the browser test).
  const RES = {
    curve: 181,        // points per meridional curve (1° steps)
    hemiR: 21,         // hemisphere map: radii sin θo = j/20
    hemiPhi: 37,       // ... by relative azimuths Δφ = 5° k
    hemiSize: 220,     // map diameter, px
    sphere: 200,       // sphere diameter, px
    sphereGrid: 25,    // BRDF lattice over the sphere (interpolated in between)
    texton: 120,       // texton pixels per side (shown at 2×)
    textonSamples: 4,  // stratified samples per texton pixel
    textonMargin: 0.3, // plane around the orifice, orifice radii
    bins: 48,          // histogram bins
  };
  const SPHERE_SCALE = 2.0; // display radiance × this, then sRGB

  const api = {
    ready: false, frames: 0, timings: [], lastMs: NaN, loadedVia: null, error: null,
    state: null, values: {}, res: RES,
  };
  self.pitted = api;

  const $ = (id) => document.getElementById(id);
  const status = $('status');

  // ---------- controls ----------
  const SLIDERS = ['theta_i', 'phi_i', 'theta_o', 'phi_o', 'aperture', 'albedo', 'coverage', 'sigma', 'meridian',
    'specular', 'roughness', 'ior'];

  function readState() {
    const v = (id) => parseFloat($(id + '-num').value);
    return {
      ti: v('theta_i'), pi: v('phi_i'), to: v('theta_o'), po: v('phi_o'),
      psi: v('aperture'), rho: v('albedo'), cov: v('coverage'), sigma: v('sigma'),
      meridian: v('meridian'), cmp: $('cmp').value,
      spec: v('specular'), alpha: v('roughness'), eta: v('ior'),
    };
  }

  function clampInput(el) {
    const x = parseFloat(el.value);
    if (!Number.isFinite(x)) return null;
    const lo = parseFloat(el.min), hi = parseFloat(el.max);
    return Math.min(hi, Math.max(lo, x));
  }

  function wire() {
    for (const id of SLIDERS) {
      const range = $(id), num = $(id + '-num');
      range.addEventListener('input', () => { num.value = range.value; schedule(); });
      num.addEventListener('input', () => {
        const x = clampInput(num);
        if (x === null) return;
        range.value = String(x);
        schedule();
      });
      num.addEventListener('change', () => {
        const x = clampInput(num);
        if (x !== null && String(x) !== num.value) { num.value = String(x); schedule(); }
      });
    }
    const cmpChanged = () => {
      const lambert = $('cmp').value === 'lambert';
      $('sigma').disabled = lambert; $('sigma-num').disabled = lambert;
      schedule();
    };
    $('cmp').addEventListener('change', cmpChanged);
    $('cmp').addEventListener('input', cmpChanged);
    const hemi = $('hemi');
    hemi.addEventListener('mousemove', (ev) => hemiCursor(ev, false));
    hemi.addEventListener('click', (ev) => hemiCursor(ev, true));
    hemi.addEventListener('mouseleave', () => { $('hemi-cursor').textContent = 'move the cursor over the map'; });
    // measured data
    const drop = $('drop');
    drop.addEventListener('dragover', (ev) => { ev.preventDefault(); drop.classList.add('over'); });
    drop.addEventListener('dragleave', () => drop.classList.remove('over'));
    drop.addEventListener('drop', (ev) => {
      ev.preventDefault(); drop.classList.remove('over');
      const f = ev.dataTransfer && ev.dataTransfer.files[0];
      if (f) readCsvFile(f);
    });
    $('csv-file').addEventListener('change', (ev) => { const f = ev.target.files[0]; if (f) readCsvFile(f); });
  }

  let pending = false;
  function schedule() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; redraw(); });
  }

  // ---------- formatting ----------
  const fmt = (x) => (Number.isFinite(x) ? x.toPrecision(PREC) : '–');
  const deg = (x) => (Math.round(x * 10) / 10).toFixed(1) + '°';

  // ---------- models (rebuilt only when their parameters change) ----------
  let cache = { key: null, pitted: null, cmp: null, lambert: null };
  function models(s) {
    const key = [s.rho, s.psi, s.cov, s.cmp, s.sigma, s.spec, s.alpha, s.eta].join(',');
    if (cache.key !== key) {
      for (const m of [cache.pitted, cache.readout, cache.cmp, cache.lambert]) if (m) m.free();
      const glossy = s.spec > 0;
      cache = {
        key,
        // glossy walls: the fits' fixed cubature (and patterned closure) for the curves and maps,
        // the core's default model (tolerance 1e-10, two-lobe closure; its first evaluation builds
        // the three-bounce patterns) for the read-outs
        pitted: glossy
          ? W.Model.pitted_glossy(s.rho, s.psi, s.cov, s.spec, s.alpha, s.eta, true)
          : W.Model.pitted(s.rho, s.psi, s.cov),
        readout: glossy
          ? W.Model.pitted_glossy(s.rho, s.psi, s.cov, s.spec, s.alpha, s.eta, false)
          : null,
        cmp: s.cmp === 'lambert' ? W.Model.lambert(s.rho) : W.Model.oren_nayar(s.rho, s.sigma),
        lambert: W.Model.lambert(s.rho),
      };
    }
    return cache;
  }
  const cmpLabel = (s) => (s.cmp === 'lambert' ? 'Lambert' : 'Oren–Nayar σ = ' + s.sigma + '°');

  // Each view's computation is kept while its inputs do not change (the model is isotropic, so
  // φi moves nothing but the spheres and the markers); every view is still redrawn every time.
  const memo = {};
  function cached(name, key, compute) {
    const m = memo[name];
    if (m && m.key === key) return m.value;
    const value = compute();
    memo[name] = { key, value };
    return value;
  }
  api.memo = memo;
  api.clearMemo = () => { for (const k of Object.keys(memo)) delete memo[k]; };

  // ---------- drawing helpers ----------
  const COL = { pit: '#1f5fbf', mult: '#7aa6e8', cmp: '#c0392b', lam: '#555', grid: '#e3e6eb', axis: '#333', data: '#e67e22' };

  function ctx2d(id) {
    const c = $(id);
    const g = c.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.clearRect(0, 0, c.width, c.height);
    g.font = '11px system-ui, "DejaVu Sans", sans-serif';
    g.lineJoin = 'round';
    return [c, g];
  }

  function niceMax(v) {
    if (!(v > 0)) return 1;
    const p = Math.pow(10, Math.floor(Math.log10(v)));
    for (const m of [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * p >= v) return m * p;
    return 10 * p;
  }
  function ticks(max, n) {
    const raw = max / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
    let step = p;
    for (const m of [1, 2, 2.5, 5, 10]) { if (m * p >= raw) { step = m * p; break; } }
    const out = [];
    for (let t = 0; t <= max * 1.0001; t += step) out.push(t);
    return out;
  }
  const maxFinite = (arr) => { let m = 0; for (const x of arr) if (Number.isFinite(x) && x > m) m = x; return m; };

  // A line plot of series over the signed co-elevation −90..90.
  function curvePlot(id, title, series, opts) {
    const [c, g] = ctx2d(id);
    const L = 52, R = 10, T = 20, B = 32;
    const w = c.width - L - R, h = c.height - T - B;
    const ymax = opts.ymax;
    const X = (deg) => L + (deg + 90) / 180 * w;
    const Y = (v) => T + h - v / ymax * h;
    g.strokeStyle = COL.grid; g.lineWidth = 1; g.fillStyle = COL.axis;
    g.textAlign = 'center'; g.textBaseline = 'top';
    for (let d = -90; d <= 90; d += 30) {
      g.beginPath(); g.moveTo(X(d), T); g.lineTo(X(d), T + h); g.stroke();
      g.fillText(String(d), X(d), T + h + 3);
    }
    g.textAlign = 'right'; g.textBaseline = 'middle';
    for (const t of ticks(ymax, 4)) {
      g.beginPath(); g.moveTo(L, Y(t)); g.lineTo(L + w, Y(t)); g.stroke();
      g.fillText(t.toPrecision(2).replace(/\.?0+$/, '') || '0', L - 4, Y(t));
    }
    g.strokeStyle = COL.axis; g.strokeRect(L, T, w, h);
    g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText(opts.xlabel, L + w / 2, c.height - 1);
    g.save(); g.translate(11, T + h / 2); g.rotate(-Math.PI / 2); g.textBaseline = 'middle';
    g.fillText('BRDF (sr⁻¹)', 0, 0); g.restore();
    g.textAlign = 'left'; g.textBaseline = 'top'; g.font = 'bold 12px system-ui, "DejaVu Sans", sans-serif';
    g.fillText(title, L, 3);
    g.font = '11px system-ui, "DejaVu Sans", sans-serif';
    g.save(); g.beginPath(); g.rect(L, T, w, h); g.clip();
    for (const v of opts.vlines || []) {
      g.strokeStyle = v.color; g.setLineDash([3, 3]); g.lineWidth = 1;
      g.beginPath(); g.moveTo(X(v.x), T); g.lineTo(X(v.x), T + h); g.stroke();
    }
    g.setLineDash([]);
    for (const s of series) {
      g.strokeStyle = s.color; g.lineWidth = s.width || 1.5; g.setLineDash(s.dash || []);
      g.beginPath();
      let pen = false;
      const n = s.y.length;
      for (let k = 0; k < n; k++) {
        const y = s.y[k];
        if (!Number.isFinite(y)) { pen = false; continue; }
        const x = -90 + 180 * k / (n - 1);
        const py = Y(Math.min(y, ymax * 2));
        if (pen) g.lineTo(X(x), py); else { g.moveTo(X(x), py); pen = true; }
      }
      g.stroke();
    }
    g.setLineDash([]);
    for (const p of opts.points || []) {
      g.fillStyle = COL.data; g.beginPath(); g.arc(X(p[0]), Y(p[1]), 3, 0, 2 * Math.PI); g.fill();
    }
    for (const p of opts.markers || []) {
      g.fillStyle = p.color; g.beginPath(); g.arc(X(p.x), Y(p.y), 4, 0, 2 * Math.PI); g.fill();
    }
    g.restore();
    // legend
    let lx = L + 6, ly = T + 6;
    g.textAlign = 'left'; g.textBaseline = 'middle';
    for (const s of series) {
      if (!s.label) continue;
      g.strokeStyle = s.color; g.lineWidth = s.width || 1.5; g.setLineDash(s.dash || []);
      g.beginPath(); g.moveTo(lx, ly); g.lineTo(lx + 18, ly); g.stroke(); g.setLineDash([]);
      g.fillStyle = COL.axis; g.fillText(s.label, lx + 22, ly);
      ly += 13;
    }
  }

  // Polar plot of radiance over signed co-elevation, the normal up, backward to the right.
  function polarPlot(id, radiance, cmpRad, lamRad, s) {
    const [c, g] = ctx2d(id);
    const cx = c.width / 2, cy = c.height - 24, R = Math.min(cx - 20, cy - 22);
    const rmax = niceMax(Math.max(maxFinite(radiance), lamRad) * 1.05);
    const P = (sdeg, r) => {
      const a = sdeg * DEG, k = Math.min(r, rmax * 1.15) / rmax * R;
      return [cx + k * Math.sin(a), cy - k * Math.cos(a)];
    };
    g.strokeStyle = COL.grid; g.lineWidth = 1; g.fillStyle = COL.axis;
    for (const t of ticks(rmax, 3)) {
      if (t === 0) continue;
      g.beginPath(); g.arc(cx, cy, t / rmax * R, Math.PI, 2 * Math.PI); g.stroke();
      g.textAlign = 'center'; g.textBaseline = 'top'; g.fillText(t.toPrecision(2), cx + t / rmax * R, cy + 2);
    }
    for (let d = -90; d <= 90; d += 30) {
      const [x, y] = P(d, rmax);
      g.beginPath(); g.moveTo(cx, cy); g.lineTo(x, y); g.stroke();
    }
    g.strokeStyle = COL.axis;
    g.beginPath(); g.moveTo(cx - R - 10, cy); g.lineTo(cx + R + 10, cy); g.stroke();
    g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText('forward', cx - R * 0.75, cy + 18); g.fillText('backward', cx + R * 0.75, cy + 18);
    g.textAlign = 'left'; g.textBaseline = 'top'; g.font = 'bold 12px system-ui, "DejaVu Sans", sans-serif';
    g.fillText('Remitted radiance, θi = ' + s.ti + '°', 6, 3);
    g.font = '11px system-ui, "DejaVu Sans", sans-serif';
    // Lambert: a semicircle
    g.strokeStyle = COL.lam; g.setLineDash([5, 4]);
    g.beginPath(); g.arc(cx, cy, Math.min(lamRad / rmax, 1.3) * R, Math.PI, 2 * Math.PI); g.stroke();
    const line = (arr, color, dash, width) => {
      g.strokeStyle = color; g.setLineDash(dash); g.lineWidth = width;
      g.beginPath(); let pen = false;
      for (let k = 0; k < arr.length; k++) {
        if (!Number.isFinite(arr[k])) { pen = false; continue; }
        const [x, y] = P(-90 + 180 * k / (arr.length - 1), arr[k]);
        if (pen) g.lineTo(x, y); else { g.moveTo(x, y); pen = true; }
      }
      g.stroke();
    };
    g.save(); g.beginPath(); g.rect(0, 0, c.width, cy + 1); g.clip();
    line(cmpRad, COL.cmp, [6, 3], 1.3);
    line(radiance, COL.pit, [], 2);
    g.restore();
    g.setLineDash([]);
    // the source
    const [sx, sy] = P(s.ti, rmax * 1.12);
    g.strokeStyle = '#d4a017'; g.lineWidth = 2;
    g.beginPath(); g.moveTo(sx, sy); g.lineTo(cx + (sx - cx) * 0.8, cy + (sy - cy) * 0.8); g.stroke();
    g.fillStyle = '#d4a017'; g.beginPath(); g.arc(sx, sy, 4, 0, 2 * Math.PI); g.fill();
    g.fillStyle = COL.axis; g.textAlign = 'right'; g.textBaseline = 'top';
    g.fillText('pitted —', c.width - 6, 4);
    g.fillStyle = COL.cmp; g.fillText(cmpLabel(s) + ' - -', c.width - 6, 17);
    g.fillStyle = COL.lam; g.fillText('Lambert - -', c.width - 6, 30);
  }

  function putImage(g, rgba, size, x, y, scale) {
    const img = new ImageData(new Uint8ClampedArray(rgba.buffer, rgba.byteOffset, rgba.length), size, size);
    if (!scale || scale === 1) { g.putImageData(img, x, y); return; }
    const off = putImage.off || (putImage.off = document.createElement('canvas'));
    off.width = size; off.height = size;
    off.getContext('2d').putImageData(img, 0, 0);
    g.imageSmoothingEnabled = false;
    g.drawImage(off, x, y, size * scale, size * scale);
  }

  // ---------- the hemisphere map ----------
  const HEMI = { x0: 14, y0: 24 };
  let hemiScale = { vmax: 1 };
  function drawHemisphere(m, s, data) {
    const [c, g] = ctx2d('hemi');
    const D = RES.hemiSize, { x0, y0 } = HEMI;
    const { vmax, rgba } = cached('hemisphere', m.key + '|' + s.ti, () => {
      const grid = m.pitted.hemisphere(s.ti, RES.hemiR, RES.hemiPhi);
      const vmax = niceMax(maxFinite(grid));
      return { vmax, rgba: W.hemisphere_rgba(grid, RES.hemiR, RES.hemiPhi, D, 0, vmax) };
    });
    hemiScale = { vmax };
    putImage(g, rgba, D, x0, y0, 1);
    const cx = x0 + D / 2, cy = y0 + D / 2, R = D / 2;
    // rings at 30° and 60°, the plane of incidence
    g.strokeStyle = 'rgba(255,255,255,0.45)'; g.lineWidth = 1;
    for (const t of [30, 60]) { g.beginPath(); g.arc(cx, cy, Math.sin(t * DEG) * R, 0, 2 * Math.PI); g.stroke(); }
    g.beginPath(); g.moveTo(cx - R, cy); g.lineTo(cx + R, cy); g.stroke();
    g.strokeStyle = COL.axis; g.beginPath(); g.arc(cx, cy, R, 0, 2 * Math.PI); g.stroke();
    // measured points near θi, coloured on the same scale
    for (const p of data) {
      const r = Math.sin(p.to * DEG) * R, a = (p.po - p.pi) * DEG;
      const col = W.colormap(p.f / vmax);
      g.fillStyle = `rgb(${col[0]},${col[1]},${col[2]})`; g.strokeStyle = '#fff';
      g.beginPath(); g.arc(cx + r * Math.cos(a), cy - r * Math.sin(a), 3.5, 0, 2 * Math.PI); g.fill(); g.stroke();
    }
    // the source (star) and the viewer (ring)
    const sr = Math.sin(s.ti * DEG) * R;
    g.fillStyle = '#ffd21f'; g.strokeStyle = '#000';
    g.beginPath(); g.arc(cx + sr, cy, 5, 0, 2 * Math.PI); g.fill(); g.stroke();
    const vr = Math.sin(s.to * DEG) * R, va = (s.po - s.pi) * DEG;
    g.strokeStyle = '#fff'; g.lineWidth = 2;
    g.beginPath(); g.arc(cx + vr * Math.cos(va), cy - vr * Math.sin(va), 6, 0, 2 * Math.PI); g.stroke();
    g.lineWidth = 1;
    // labels and colour bar
    g.fillStyle = COL.axis; g.textAlign = 'left'; g.textBaseline = 'top';
    g.font = 'bold 12px system-ui, "DejaVu Sans", sans-serif';
    g.fillText('BRDF over the exit hemisphere, θi = ' + s.ti + '°', 6, 3);
    g.font = '11px system-ui, "DejaVu Sans", sans-serif';
    const bx = x0 + D + 40, by = y0, bh = D, bw = 14;
    g.drawImage(colorbar(bw, bh), bx, by);
    g.strokeStyle = COL.axis; g.strokeRect(bx, by, bw, bh);
    g.fillStyle = COL.axis; g.textBaseline = 'middle';
    for (const t of ticks(vmax, 4)) g.fillText(t.toPrecision(2), bx + bw + 4, by + bh - t / vmax * bh);
    g.fillText('sr⁻¹', bx - 2, by + bh + 10);
    g.textAlign = 'center';
    g.fillText('backscatter →', cx + R * 0.55, y0 + D + 11);
    g.fillText('θo 30°, 60°', cx - R * 0.55, y0 + D + 11);
  }

  function colorbar(w, h) {
    const key = w + 'x' + h;
    if (colorbar.key === key) return colorbar.canvas;
    const c = document.createElement('canvas');
    c.width = w; c.height = h;
    const g = c.getContext('2d');
    for (let k = 0; k < h; k++) {
      const col = W.colormap(1 - k / (h - 1));
      g.fillStyle = `rgb(${col[0]},${col[1]},${col[2]})`; g.fillRect(0, k, w, 1);
    }
    colorbar.key = key; colorbar.canvas = c;
    return c;
  }

  function hemiCursor(ev, set) {
    if (!api.ready) return;
    const c = $('hemi'), rect = c.getBoundingClientRect();
    const px = (ev.clientX - rect.left) * c.width / rect.width, py = (ev.clientY - rect.top) * c.height / rect.height;
    const R = RES.hemiSize / 2, x = (px - HEMI.x0 - R) / R, y = (HEMI.y0 + R - py) / R;
    const r = Math.hypot(x, y), out = $('hemi-cursor');
    if (r > 1) { out.textContent = 'outside the hemisphere'; return; }
    const s = readState();
    const to = Math.asin(r) / DEG, dphi = Math.atan2(y, x) / DEG;
    const po = ((s.pi + dphi) % 360 + 360) % 360;
    const v = models(s).pitted.eval(s.ti, s.pi, Math.min(to, 89.999), po);
    out.textContent = `θo ${to.toFixed(1)}°, φo ${po.toFixed(1)}° (Δφ ${dphi.toFixed(1)}°): f = ${fmt(v[0])} sr⁻¹`;
    api.values.cursor = { to, po, f: v[0] };
    if (set) {
      setControl('theta_o', Math.round(Math.min(to, 89) * 10) / 10);
      setControl('phi_o', Math.round(po * 10) / 10);
      schedule();
    }
  }
  function setControl(id, x) { $(id + '-num').value = String(x); $(id).value = String(x); }

  // ---------- texton and histogram ----------
  function drawTexton(s) {
    const dphi = ((s.po - s.pi) % 360 + 360) % 360;
    const tx = cached('texton', [s.psi, s.rho, s.ti, s.to, dphi, s.spec, s.alpha, s.eta].join(','), () => {
      // the texton depends on φo − φi only up to a rotation of the scene: render with φi = 0
      const t = s.spec > 0
        ? W.Texton.glossy(s.rho, s.psi, s.ti, 0, s.to, dphi, RES.texton, RES.textonSamples, RES.textonMargin,
          s.spec, s.alpha, s.eta, 1)
        : new W.Texton(s.rho, s.psi, s.ti, 0, s.to, dphi, RES.texton, RES.textonSamples, RES.textonMargin);
      try {
        const plane = t.plane_radiance();
        const hi = Math.max(t.max_cavity_radiance(), plane) * 1.0001 || 1; // 1 where all is black (ρ = 0)
        return { rgba: t.rgba(), hist: t.histogram(RES.bins, hi), max: hi, plane, mean: t.pit_mean() };
      } finally {
        t.free();
      }
    });
    const [c, g] = ctx2d('texton');
    const size = RES.texton, scale = Math.max(1, Math.floor(Math.min(c.width, c.height - 22) / size));
    putImage(g, tx.rgba, size, (c.width - size * scale) / 2, 20, scale);
    g.fillStyle = COL.axis; g.textAlign = 'left'; g.textBaseline = 'top';
    g.font = 'bold 12px system-ui, "DejaVu Sans", sans-serif';
    const gloss = s.spec > 0 ? `, s ${s.spec}, α ${s.alpha}, η ${s.eta}` : '';
    g.fillText(`Texton: Ψ ${s.psi}°, θi ${s.ti}°, θo ${s.to}°, Δφ ${Math.round(dphi)}°${gloss}`, 4, 2);
    drawHistogram(tx.hist, tx.max, tx.plane, tx.mean);
    api.values.texton = { max: tx.max, plane: tx.plane, mean: tx.mean };
  }

  function drawHistogram(hist, hi, plane, mean) {
    const [c, g] = ctx2d('hist');
    const L = 46, R = 10, T = 20, B = 32, w = c.width - L - R, h = c.height - T - B;
    const ymax = niceMax(maxFinite(hist) * 1.05);
    const X = (v) => L + v / (hi || 1) * w, Y = (v) => T + h - v / ymax * h;
    g.strokeStyle = COL.grid; g.fillStyle = COL.axis; g.textAlign = 'right'; g.textBaseline = 'middle';
    for (const t of ticks(ymax, 4)) {
      g.beginPath(); g.moveTo(L, Y(t)); g.lineTo(L + w, Y(t)); g.stroke();
      g.fillText(t.toPrecision(2), L - 4, Y(t));
    }
    g.textAlign = 'center'; g.textBaseline = 'top';
    for (const t of ticks(hi, 4)) g.fillText(t.toPrecision(2), X(t), T + h + 3);
    g.textBaseline = 'bottom'; g.fillText('radiance (per unit normal irradiance)', L + w / 2, c.height - 1);
    const bw = w / hist.length;
    g.fillStyle = COL.pit;
    for (let k = 0; k < hist.length; k++) if (hist[k] > 0) g.fillRect(L + k * bw + 0.5, Y(hist[k]), Math.max(bw - 1, 1), T + h - Y(hist[k]));
    g.strokeStyle = COL.axis; g.strokeRect(L, T, w, h);
    const vline = (x, color, dash, label, dy) => {
      g.strokeStyle = color; g.setLineDash(dash); g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(X(x), T); g.lineTo(X(x), T + h); g.stroke(); g.setLineDash([]);
      g.fillStyle = color; g.textAlign = X(x) > L + w * 0.7 ? 'right' : 'left'; g.textBaseline = 'top';
      g.fillText(label, X(x) + (g.textAlign === 'left' ? 3 : -3), T + 3 + dy);
    };
    vline(plane, COL.lam, [4, 3], 'plane', 0);
    vline(mean, COL.cmp, [], 'mean = f·cos θi', 13);
    g.fillStyle = COL.axis; g.textAlign = 'left'; g.textBaseline = 'top';
    g.font = 'bold 12px system-ui, "DejaVu Sans", sans-serif';
    g.fillText('Radiance histogram of the pit (fraction of the orifice)', 4, 2);
  }

  // ---------- spheres ----------
  function drawSpheres(m, s) {
    const [c, g] = ctx2d('spheres');
    const D = RES.sphere, gap = (c.width - 2 * D) / 3;
    const { a, b } = cached('spheres', [m.key, s.ti, s.pi].join('|'), () => ({
      a: m.pitted.sphere(D, s.ti, s.pi, SPHERE_SCALE, RES.sphereGrid),
      b: m.cmp.sphere(D, s.ti, s.pi, SPHERE_SCALE, RES.sphereGrid),
    }));
    putImage(g, a, D, gap, 4, 1);
    putImage(g, b, D, 2 * gap + D, 4, 1);
    g.fillStyle = COL.axis; g.textAlign = 'center'; g.textBaseline = 'top';
    g.fillText(`pitted (Ψ ${s.psi}°, ρ ${s.rho}, cover ${s.cov})`, gap + D / 2, D + 8);
    g.fillText(cmpLabel(s) + `, ρ ${s.rho}`, 2 * gap + 1.5 * D, D + 8);
  }

  // ---------- measured data ----------
  let measured = [];
  // The fitting's CSV (theta_i,phi_i,theta_o,phi_o,brdf[,weight], degrees), read by the core's
  // parser (pitted::measured::generic, through the wasm): the same files as `pitted fit --data`,
  // and the same errors, naming the file, the line and the column.
  function parseCsv(text, name) {
    const v = W.parse_fitting_csv(text, name);
    const out = [];
    for (let k = 0; k + 4 < v.length; k += 5) out.push({ ti: v[k], pi: v[k + 1], to: v[k + 2], po: v[k + 3], f: v[k + 4] });
    return out;
  }
  function readCsvFile(file) {
    file.text().then((text) => {
      try { measured = parseCsv(text, file.name); $('csv-info').textContent = `${file.name}: ${measured.length} points`; }
      catch (e) { measured = []; $('csv-info').textContent = e.message; } // the core's message names the file
      api.measuredCount = measured.length;
      schedule();
    });
  }
  api.loadCsvText = (text, name) => { measured = parseCsv(text, name || 'data'); api.measuredCount = measured.length; $('csv-info').textContent = `${name || 'data'}: ${measured.length} points`; schedule(); };

  // Points with θi within 2.5° of the source, projected onto a meridional plane (within 5°).
  function pointsInPlane(s, azimuth) {
    const out = [];
    for (const p of measured) {
      if (Math.abs(p.ti - s.ti) > 2.5) continue;
      const d = ((p.po - p.pi - azimuth) % 360 + 360) % 360;
      if (d <= 5 || d >= 355) out.push([p.to, p.f]);
      else if (Math.abs(d - 180) <= 5) out.push([-p.to, p.f]);
    }
    return out;
  }

  // ---------- one redraw of every view ----------
  function redraw() {
    if (!api.ready) return;
    const t0 = performance.now();
    const s = readState();
    try {
      const m = models(s);
      // read-outs
      const v = (m.readout || m.pitted).eval(s.ti, s.pi, s.to, s.po);
      const vc = m.cmp.eval(s.ti, s.pi, s.to, s.po);
      const alb = m.pitted.directional_albedo();
      $('out-brdf').textContent = fmt(v[0]);
      $('out-single').textContent = fmt(v[1]);
      $('out-multiple').textContent = fmt(v[2]);
      $('out-albedo').textContent = fmt(alb);
      $('out-cmp-name').textContent = cmpLabel(s);
      $('out-cmp').textContent = fmt(vc[0]);
      $('out-lambert').textContent = fmt(s.rho / Math.PI);
      $('out-radiance').textContent = fmt(v[0] * Math.cos(s.ti * DEG));
      api.values.brdf = v[0]; api.values.single = v[1]; api.values.multiple = v[2];
      api.values.albedo = alb; api.values.cmp = vc[0];

      // curves (fig. 4, 9, 5)
      const n = RES.curve;
      const { pi, ci } = cached('incidence', m.key + '|' + s.ti, () => ({
        pi: m.pitted.plane(s.ti, 0, 0, n), ci: m.cmp.plane(s.ti, 0, 0, n),
      }));
      const { pm, cm } = cached('meridian', [m.key, s.ti, s.meridian].join('|'), () => ({
        pm: m.pitted.plane(s.ti, 0, s.meridian, n), cm: m.cmp.plane(s.ti, 0, s.meridian, n),
      }));
      const lam = s.rho / Math.PI, mult = m.pitted.multiple();
      const flat = (x) => new Float64Array(n).fill(x);
      const ymax = niceMax(Math.max(maxFinite(pi), maxFinite(pm), lam) * 1.08);
      const dphi = ((s.po - s.pi) % 360 + 360) % 360;
      const inPlane = (az) => {
        const d = ((dphi - az) % 360 + 360) % 360;
        if (d < 0.05 || d > 359.95) return s.to;
        if (Math.abs(d - 180) < 0.05) return -s.to;
        return null;
      };
      const marker = (az) => { const x = inPlane(az); return x === null ? [] : [{ x, y: v[0], color: '#111' }]; };
      curvePlot('plane', `Plane of incidence, θi = ${s.ti}°`, [
        { y: pi, color: COL.pit, width: 2, label: 'pitted' },
        { y: flat(mult), color: COL.mult, width: 1, dash: [2, 2], label: 'multiple part' },
        { y: ci, color: COL.cmp, dash: [6, 3], label: cmpLabel(s) },
        { y: flat(lam), color: COL.lam, dash: [4, 4], width: 1, label: 'Lambert ρ/π' },
      ], { ymax, xlabel: 'view co-elevation θo (°): forward < 0 < backward', vlines: [{ x: s.ti, color: '#d4a017' }], points: pointsInPlane(s, 0), markers: marker(0) });
      curvePlot('meridian-plot', `Meridional plane Δφ = ${s.meridian}°, θi = ${s.ti}°`, [
        { y: pi, color: '#bbb', width: 1, label: 'plane of incidence' },
        { y: pm, color: COL.pit, width: 2, label: 'pitted' },
        { y: cm, color: COL.cmp, dash: [6, 3], label: cmpLabel(s) },
        { y: flat(lam), color: COL.lam, dash: [4, 4], width: 1, label: 'Lambert ρ/π' },
      ], { ymax, xlabel: `θo (°): Δφ = ${s.meridian + 180}° < 0 < Δφ = ${s.meridian}°`, points: pointsInPlane(s, s.meridian), markers: marker(s.meridian) });
      const ct = Math.cos(s.ti * DEG);
      polarPlot('polar', pi.map((x) => x * ct), ci.map((x) => x * ct), lam * ct, s);

      const t1 = performance.now();
      // fig. 10, 13–14, spheres
      drawHemisphere(m, s, measured.filter((p) => Math.abs(p.ti - s.ti) <= 2.5));
      const t2 = performance.now();
      drawTexton(s);
      const t3 = performance.now();
      drawSpheres(m, s);
      const t4 = performance.now();
      api.viewMs = { curves: t1 - t0, hemisphere: t2 - t1, texton: t3 - t2, spheres: t4 - t3 };
      api.error = null;
      status.classList.remove('error');
    } catch (e) {
      api.error = String(e && e.message || e);
      status.textContent = 'error: ' + api.error;
      status.classList.add('error');
      console.error(e);
    }
    const ms = performance.now() - t0;
    api.lastMs = ms; api.timings.push(ms); if (api.timings.length > 1000) api.timings.shift();
    api.state = s; api.frames++;
    if (!api.error) status.textContent = `pitted-wasm ${W.version()} (loaded by ${api.loadedVia}) · last redraw of every view ${ms.toFixed(1)} ms`;
  }
  api.redraw = redraw;

  // ---------- start ----------
  function loadScript(src) {
    return new Promise((resolve, reject) => {
      const el = document.createElement('script');
      el.src = src; el.onload = resolve; el.onerror = () => reject(new Error('cannot load ' + src));
      document.head.appendChild(el);
    });
  }
  async function loadWasm() {
    if (location.protocol === 'http:' || location.protocol === 'https:') {
      try {
        await W({ module_or_path: fetch('pkg/pitted_wasm_bg.wasm') });
        return 'fetch';
      } catch (e) {
        console.warn('fetching the wasm failed, using the embedded copy:', e);
      }
    }
    // file:// (Chromium refuses fetch there): the same bytes, base64 in a classic script
    await loadScript('pkg/pitted_wasm_bg.wasm.js');
    const bin = atob(self.PITTED_WASM_BASE64);
    const bytes = new Uint8Array(bin.length);
    for (let k = 0; k < bin.length; k++) bytes[k] = bin.charCodeAt(k);
    await W({ module_or_path: bytes });
    return 'embedded base64';
  }

  wire();
  loadWasm().then((via) => {
    api.loadedVia = via; api.ready = true;
    redraw();
  }).catch((e) => {
    api.error = String(e && e.message || e);
    status.textContent = 'cannot load the WebAssembly model: ' + api.error;
    status.classList.add('error');
  });
})();
