// Browser tests of the explorer: headless Debian Chromium driven by playwright-core.
//
// Environment:
//   PITTED_BIN   the CLI binary (default: ../../target/debug/pitted); used for `pitted brdf --json`
//                and, when PITTED_URL is not given, to start `pitted serve --port 0` here.
//   PITTED_URL   the page served by `pitted serve` (started by .ci/web.sh), e.g. http://127.0.0.1:PORT/
//   CHROMIUM     the browser (default /usr/bin/chromium)
//   OUT_DIR      screenshots and timings (default ./output)
//
// node --test prints its summary (TAP); the counts also go to OUT_DIR/results.json, from which
// .ci/web.sh prints the closing line `web: N passed, N failed`.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const BIN = process.env.PITTED_BIN || path.join(root, 'target/debug/pitted');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const OUT = process.env.OUT_DIR || path.join(here, 'output');
const PREC = 8; // the page's read-outs: significant digits
mkdirSync(OUT, { recursive: true });

let context, url, server, profile;
let registered = 0, passed = 0;
const results = {};

// A test that counts itself for the closing `N passed, N failed` line.
function check(name, fn) {
  registered++;
  test(name, async (t) => { await fn(t); passed++; });
}

function startServer() {
  return new Promise((resolve, reject) => {
    const p = spawn(BIN, ['serve', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
    let buf = '';
    const timer = setTimeout(() => reject(new Error('pitted serve printed no address')), 20000);
    p.stdout.on('data', (d) => {
      buf += d;
      const m = buf.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) { clearTimeout(timer); resolve([p, m[0]]); }
    });
    p.on('exit', (code) => reject(new Error('pitted serve exited with ' + code)));
  });
}

before(async () => {
  if (process.env.PITTED_URL) url = process.env.PITTED_URL;
  else [server, url] = await startServer();
  profile = mkdtempSync(path.join(tmpdir(), 'pitted-chromium-'));
  // a fresh, empty profile (--user-data-dir) for every run
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1500, height: 1250 },
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
  });
});

after(async () => {
  if (context) await context.close();
  if (server) server.kill();
  if (profile) rmSync(profile, { recursive: true, force: true });
  results.passed = passed;
  results.failed = registered - passed;
  writeFileSync(path.join(OUT, 'results.json'), JSON.stringify(results, null, 2));
});

// ---------- helpers ----------

function cli(args) {
  const r = spawnSync(BIN, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`pitted ${args.join(' ')}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}
const fmt = (x) => Number(x).toPrecision(PREC);

// page state keys ↔ control ids
const CONTROLS = {
  ti: 'theta_i', pi: 'phi_i', to: 'theta_o', po: 'phi_o', psi: 'aperture', rho: 'albedo',
  cov: 'coverage', sigma: 'sigma', meridian: 'meridian',
};

async function openPage(target = url) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(target);
  await page.waitForFunction(() => self.pitted && (self.pitted.ready && self.pitted.frames > 0 || self.pitted.error), null, { timeout: 20000 });
  const err = await page.evaluate(() => self.pitted.error);
  assert.equal(err, null, 'page error: ' + err);
  return [page, errors];
}

// Types each value into its number box (as a person would) and waits for the redraw.
async function setParams(page, p) {
  for (const [k, v] of Object.entries(p)) {
    if (k === 'cmp') await page.selectOption('#cmp', v);
    else await page.fill(`#${CONTROLS[k]}-num`, String(v));
  }
  await page.waitForFunction((want) => {
    const s = self.pitted.state;
    return s && Object.entries(want).every(([k, v]) => s[k] === v);
  }, p, { timeout: 10000 });
}

const readouts = (page) => page.evaluate(() => {
  const t = (id) => document.getElementById(id).textContent;
  return {
    brdf: t('out-brdf'), single: t('out-single'), multiple: t('out-multiple'),
    albedo: t('out-albedo'), cmp: t('out-cmp'), lambert: t('out-lambert'),
  };
});

// Luminance variance of every canvas (0 for a blank one).
const canvasVariance = (page) => page.evaluate(() => {
  const out = {};
  for (const c of document.querySelectorAll('canvas')) {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let s = 0, s2 = 0;
    const n = d.length / 4;
    for (let k = 0; k < d.length; k += 4) {
      // composite over white, as shown
      const a = d[k + 3] / 255;
      const y = (0.299 * d[k] + 0.587 * d[k + 1] + 0.114 * d[k + 2]) * a + 255 * (1 - a);
      s += y; s2 += y * y;
    }
    out[c.id] = s2 / n - (s / n) ** 2;
  }
  return out;
});

function brdfArgs(p) {
  return [
    '--theta-i', p.ti, '--phi-i', p.pi, '--theta-o', p.to, '--phi-o', p.po,
    '--aperture', p.psi, '--albedo', p.rho, '--coverage', p.cov,
  ].map(String);
}

// ---------- tests ----------

check('the page served by pitted serve loads the wasm with fetch and draws every view', async () => {
  const [page, errors] = await openPage();
  assert.equal(await page.evaluate(() => self.pitted.loadedVia), 'fetch');
  const v = await canvasVariance(page);
  results.defaultVariance = v;
  const ids = ['plane', 'meridian-plot', 'polar', 'hemi', 'texton', 'hist', 'spheres'];
  for (const id of ids) assert.ok(v[id] > 20, `canvas ${id} looks blank (variance ${v[id]})`);
  await page.screenshot({ path: path.join(OUT, 'explorer-default.png'), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

const CASES = [
  // MATH.md's table, then other apertures, coverages, azimuths
  { ti: 30, pi: 0, to: 20, po: 0, psi: 90, rho: 0.8, cov: 1 },
  { ti: 30, pi: 0, to: 20, po: 180, psi: 90, rho: 0.8, cov: 1 },
  { ti: 60, pi: 0, to: 70, po: 0, psi: 90, rho: 0.8, cov: 1 },
  { ti: 45, pi: 0, to: 30, po: 90, psi: 60, rho: 0.9, cov: 1 },
  { ti: 50, pi: 10, to: 50, po: 40, psi: 30, rho: 1, cov: 1 },
  { ti: 0, pi: 0, to: 0, po: 0, psi: 90, rho: 0.8, cov: 1 },
  { ti: 72.5, pi: 123, to: 33.3, po: 301, psi: 17, rho: 0.37, cov: 0.4 },
  { ti: 89, pi: 0, to: 89, po: 0, psi: 90, rho: 1, cov: 1 },
  { ti: 40, pi: 200, to: 40, po: 200, psi: 75, rho: 0.55, cov: 0.8 },
];

check('read-outs equal `pitted brdf --json` and the closed-form albedo for the same parameters', async () => {
  const [page] = await openPage();
  for (const p of CASES) {
    await setParams(page, p);
    const got = await readouts(page);
    const want = cli(['brdf', '--json', ...brdfArgs(p)]);
    assert.equal(got.brdf, fmt(want.brdf), `brdf ${JSON.stringify(p)}`);
    assert.equal(got.single, fmt(want.single), `single ${JSON.stringify(p)}`);
    assert.equal(got.multiple, fmt(want.multiple), `multiple ${JSON.stringify(p)}`);
    const alb = cli(['albedo', '--json', '--tolerance', '1e-3', '--aperture', String(p.psi), '--albedo', String(p.rho), '--coverage', String(p.cov)]);
    assert.equal(got.albedo, fmt(alb.closed_form), `albedo ${JSON.stringify(p)}`);
    const lam = cli(['brdf', '--json', '--method', 'lambert', ...brdfArgs(p)]);
    assert.equal(got.lambert, fmt(lam.brdf));
  }
  // the comparison models
  for (const [cmp, sigma] of [['oren-nayar', 40], ['oren-nayar', 10], ['lambert', 10]]) {
    const p = { ...CASES[6], sigma, cmp }; // σ first: its input is disabled under Lambert
    await setParams(page, p);
    const got = await readouts(page);
    const want = cli(['brdf', '--json', '--method', cmp, '--sigma', String(sigma), ...brdfArgs(p)]);
    assert.equal(got.cmp, fmt(want.brdf), `${cmp} σ ${sigma}`);
    assert.equal(await page.isDisabled('#sigma'), cmp === 'lambert');
  }
  await page.close();
});

check('moving every slider redraws every view; values follow; time per redraw measured', async () => {
  const [page, errors] = await openPage();
  await page.evaluate(() => { self.pitted.timings.length = 0; });
  const perSlider = {};
  for (const id of Object.values(CONTROLS)) {
    const slider = page.locator('#' + id);
    await slider.focus();
    const before = await page.evaluate(() => self.pitted.timings.length);
    // one arrow key = one slider step; away from the end the slider starts at, and back
    const atMax = await slider.evaluate((el) => Number(el.value) >= Number(el.max));
    const [there, back] = atMax ? ['ArrowLeft', 'ArrowRight'] : ['ArrowRight', 'ArrowLeft'];
    for (let k = 0; k < 12; k++) {
      const frames = await page.evaluate(() => self.pitted.frames);
      await page.keyboard.press(k < 8 ? there : back);
      await page.waitForFunction((f) => self.pitted.frames > f, frames, { timeout: 10000 });
    }
    perSlider[id] = await page.evaluate((b) => self.pitted.timings.slice(b), before);
    // the displayed value follows the slider, and the read-out is the CLI's
    const s = await page.evaluate(() => self.pitted.state);
    const num = await page.inputValue(`#${id}-num`);
    assert.equal(Number(num), Number(await slider.inputValue()), id);
    const got = await readouts(page);
    assert.equal(got.brdf, fmt(cli(['brdf', '--json', ...brdfArgs(s)]).brdf), `after moving ${id}`);
  }
  const v = await canvasVariance(page);
  for (const [id, x] of Object.entries(v)) assert.ok(x > 20, `canvas ${id} blank after slider moves`);
  const all = Object.values(perSlider).flat().sort((a, b) => a - b);
  const q = (p) => all[Math.min(all.length - 1, Math.floor(p * all.length))];
  results.redrawMs = {
    redraws: all.length, median: q(0.5), p90: q(0.9), max: all[all.length - 1],
    perSliderMedian: Object.fromEntries(Object.entries(perSlider).map(([k, t]) => [k, [...t].sort((a, b) => a - b)[Math.floor(t.length / 2)]])),
  };
  console.log(`# redraw of every view per slider move: median ${q(0.5).toFixed(2)} ms, p90 ${q(0.9).toFixed(2)} ms, max ${all[all.length - 1].toFixed(2)} ms over ${all.length} moves (target < 16 ms)`);
  // the worst case: nothing kept from the previous redraw (every view recomputed)
  const cold = await page.evaluate(() => {
    const t = [];
    for (let k = 0; k < 20; k++) {
      self.pitted.clearMemo();
      document.getElementById('theta_i-num').value = String(20 + 2 * k);
      self.pitted.redraw();
      t.push(self.pitted.lastMs);
    }
    return t.sort((a, b) => a - b);
  });
  results.redrawMs.fullRecompute = { median: cold[10], max: cold[19], parts: await page.evaluate(() => self.pitted.viewMs) };
  console.log(`# full recompute of every view (θi moved, nothing cached): median ${cold[10].toFixed(2)} ms, max ${cold[19].toFixed(2)} ms`);
  // not a tight bound: the target is 16 ms; this only catches a pathological slow-down
  assert.ok(q(0.5) < 250, `median redraw ${q(0.5)} ms`);
  assert.deepEqual(errors, []);
  await page.close();
});

check('the hemisphere map shows the cursor value and angles; a click sets the viewer', async () => {
  const [page] = await openPage();
  const p = { ti: 45, pi: 30, to: 10, po: 0, psi: 70, rho: 0.9, cov: 1 };
  await setParams(page, p);
  const box = await page.locator('#hemi').boundingBox();
  const geo = await page.evaluate(() => ({ R: self.pitted.res.hemiSize / 2, x0: 14, y0: 24 }));
  // a point at sin θo = 0.5, Δφ = 60° (up-right of the centre)
  const r = 0.5 * geo.R, a = 60 * Math.PI / 180;
  const x = box.x + geo.x0 + geo.R + r * Math.cos(a), y = box.y + geo.y0 + geo.R - r * Math.sin(a);
  await page.mouse.move(x, y);
  const text = await page.textContent('#hemi-cursor');
  const m = text.match(/θo ([\d.]+)°, φo ([\d.]+)° \(Δφ ([-\d.]+)°\): f = ([\d.]+) sr⁻¹/);
  assert.ok(m, text);
  assert.ok(Math.abs(Number(m[1]) - 30) < 1.5, text);
  assert.ok(Math.abs(Number(m[3]) - 60) < 2.5, text);
  const c = await page.evaluate(() => self.pitted.values.cursor);
  const want = cli(['brdf', '--json', ...brdfArgs({ ...p, to: c.to, po: c.po })]);
  assert.equal(m[4], fmt(want.brdf));
  await page.mouse.click(x, y);
  await page.waitForFunction(() => self.pitted.state.to !== 10);
  const s = await page.evaluate(() => self.pitted.state);
  assert.ok(Math.abs(s.to - 30) < 1.5 && Math.abs(s.po - 90) < 2.5, JSON.stringify(s));
  assert.equal((await readouts(page)).brdf, fmt(cli(['brdf', '--json', ...brdfArgs(s)]).brdf));
  await page.screenshot({ path: path.join(OUT, 'explorer-hemisphere-click.png'), fullPage: true });
  await page.close();
});

check('the texton is dark in the cast shadow and its histogram mean is the pit BRDF × cos θi', async () => {
  const [page] = await openPage();
  const p = { ti: 60, pi: 0, to: 0, po: 0, psi: 90, rho: 0.8, cov: 1 };
  await setParams(page, p);
  const t = await page.evaluate(() => self.pitted.values.texton);
  const f = cli(['brdf', '--json', ...brdfArgs(p)]).brdf;
  const want = f * Math.cos(60 * Math.PI / 180);
  assert.ok(Math.abs(t.mean - want) < 0.02 * want, `texton mean ${t.mean} vs ${want}`);
  assert.ok(Math.abs(t.plane - 0.8 / Math.PI * 0.5) < 1e-12);
  // the texton image has both very dark (shadow: diffuse light only) and white pixels
  const grey = await page.evaluate(() => {
    const c = document.getElementById('texton');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let lo = 255, hi = 0;
    for (let k = 0; k < d.length; k += 4) if (d[k + 3] === 255) { lo = Math.min(lo, d[k]); hi = Math.max(hi, d[k]); }
    return [lo, hi];
  });
  assert.ok(grey[0] < 60 && grey[1] === 255, `texton grey range ${grey}`);
  await page.screenshot({ path: path.join(OUT, 'explorer-texton-shadow.png'), fullPage: true });
  await page.close();
});

check('a measured CSV is read and overlaid', async () => {
  const [page] = await openPage();
  await setParams(page, { ti: 30, pi: 0 });
  // points made by the CLI's batch mode along the plane of incidence, θi = 30°
  const dir = mkdtempSync(path.join(tmpdir(), 'pitted-csv-'));
  const rows = ['theta_i,phi_i,theta_o,phi_o'];
  for (let t = 0; t <= 80; t += 10) { rows.push(`30,0,${t},0`); rows.push(`30,0,${t},180`); }
  writeFileSync(path.join(dir, 'in.csv'), rows.join('\n') + '\n');
  const r = spawnSync(BIN, ['brdf', '--input', path.join(dir, 'in.csv'), '--output', path.join(dir, 'points.csv'), '--albedo', '0.8'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  await page.setInputFiles('#csv-file', path.join(dir, 'points.csv'));
  await page.waitForFunction(() => self.pitted.measuredCount === 18);
  assert.match(await page.textContent('#csv-info'), /points\.csv: 18 points/);
  // the fitting's headerless form: the first five columns in order, comments skipped
  writeFileSync(path.join(dir, 'bare.csv'), '# theta_i,phi_i,theta_o,phi_o,brdf\n30,0,10,0,0.25\n30,0,40,180,0.1,2\n');
  await page.setInputFiles('#csv-file', path.join(dir, 'bare.csv'));
  await page.waitForFunction(() => self.pitted.measuredCount === 2);
  await page.screenshot({ path: path.join(OUT, 'explorer-csv.png'), fullPage: true });
  // a malformed row: the core's parser (through the wasm) names the file, the line and the column
  writeFileSync(path.join(dir, 'bad.csv'), 'theta_i,phi_i,theta_o,phi_o,brdf\n30,0,10,0,0.25\n30,0,abc,180,0.1\n');
  await page.setInputFiles('#csv-file', path.join(dir, 'bad.csv'));
  await page.waitForFunction(() => self.pitted.measuredCount === 0);
  assert.equal(await page.textContent('#csv-info'), "bad.csv line 3, column 6: theta_o 'abc' is not a number");
  rmSync(dir, { recursive: true, force: true });
  await page.close();
});

check('the same files work opened from disk (file://, wasm from the base64 copy)', async () => {
  const [page, errors] = await openPage(pathToFileURL(path.join(root, 'web/index.html')).href);
  assert.equal(await page.evaluate(() => self.pitted.loadedVia), 'embedded base64');
  const p = CASES[6];
  await setParams(page, p);
  const got = await readouts(page);
  assert.equal(got.brdf, fmt(cli(['brdf', '--json', ...brdfArgs(p)]).brdf));
  const v = await canvasVariance(page);
  for (const [id, x] of Object.entries(v)) assert.ok(x > 20, `canvas ${id} blank from file://`);
  await page.screenshot({ path: path.join(OUT, 'explorer-file.png'), fullPage: true });
  assert.deepEqual(errors.filter((e) => !/Failed to load resource/.test(e)), []);
  await page.close();
});
