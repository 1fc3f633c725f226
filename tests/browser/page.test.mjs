// End-to-end tests of the page (frontend/) in Debian's chromium, driven by playwright-core,
// against a real hplsv server started here with a copy of the shipped models.
// Screenshots of the main states go to $HPLSV_SCREENSHOTS (default: target/screenshots).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const bin = process.env.HPLSV_BIN || path.join(root, 'target/debug/hplsv');
const shots = process.env.HPLSV_SCREENSHOTS || path.join(root, 'target/screenshots');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

let server;
let base;
let browser;
let page;
let tmp;
const consoleErrors = [];

/** A server of its own on a free loopback port (its models copied, an empty map store), with
 * `args` added: `{ proc, base, dir }`. */
async function spawnServer(args = []) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'hplsv-browser-'));
  const models = path.join(dir, 'models');
  fs.mkdirSync(models);
  for (const f of fs.readdirSync(path.join(root, 'models'))) {
    if (f.endsWith('.json') || f.endsWith('.onnx') || f === 'DEFAULT') fs.copyFileSync(path.join(root, 'models', f), path.join(models, f));
  }
  const maps = path.join(dir, 'maps');
  fs.mkdirSync(maps);
  // training at normal priority: at the default (SCHED_IDLE) other work on the machine, not
  // the page, would decide whether a training run ends before the test's deadline
  const proc = spawn(bin, ['serve', '--addr', '127.0.0.1:0', '--models-dir', models, '--maps-dir', maps, '--frontend-dir', path.join(root, 'frontend'), '--training-priority', 'normal', ...args], {
    cwd: root,
    stdio: ['ignore', 'pipe', 'pipe'],
    env: { ...process.env, RUST_LOG: process.env.RUST_LOG || 'warn' },
  });
  let stderr = '';
  proc.stderr.on('data', (d) => (stderr += d));
  const base = await new Promise((resolve, reject) => {
    let out = '';
    const t = setTimeout(() => reject(new Error(`server did not start: ${stderr}`)), 30000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on (http:\/\/\S+)/);
      if (m) {
        clearTimeout(t);
        resolve(m[1]);
      }
    });
    proc.on('exit', (code) => reject(new Error(`server exited (${code}): ${stderr}`)));
  });
  return { proc, base, dir };
}

async function startServer() {
  const s = await spawnServer();
  server = s.proc;
  base = s.base;
  tmp = s.dir;
}

async function shot(name) {
  fs.mkdirSync(shots, { recursive: true });
  await page.screenshot({ path: path.join(shots, `${name}.png`), fullPage: true });
}

/** Pixels of the scene canvas close to an RGB colour. */
async function pixelsNear(hex, tol = 40) {
  return page.evaluate(
    ([hex, tol]) => {
      const c = document.getElementById('scene-canvas');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const r = parseInt(hex.slice(1, 3), 16);
      const g = parseInt(hex.slice(3, 5), 16);
      const b = parseInt(hex.slice(5, 7), 16);
      let n = 0;
      for (let k = 0; k < d.length; k += 4) {
        if (Math.abs(d[k] - r) + Math.abs(d[k + 1] - g) + Math.abs(d[k + 2] - b) < tol) n++;
      }
      return n;
    },
    [hex, tol],
  );
}

async function rows() {
  return page.$$eval('#results tbody tr', (trs) =>
    Object.fromEntries(trs.map((tr) => [tr.dataset.planner, [...tr.querySelectorAll('td')].map((td) => td.textContent)])),
  );
}

/** The plan error is on screen without scrolling. */
async function errorInView(what, sel = '#plan-error') {
  const box = await page.locator(sel).boundingBox();
  const vp = page.viewportSize();
  assert.ok(box && box.y >= 0 && box.y + box.height <= vp.height && box.x >= 0 && box.x + box.width <= vp.width,
    `${sel} is in view at ${what}: ${JSON.stringify(box)} in ${JSON.stringify(vp)}`);
}

/**
 * WCAG 2.1 AA text contrast (1.4.3) of everything on screen: each visible element with its own
 * text, and each enabled form control, against the background it is drawn on (the element's
 * and its ancestors' backgrounds composited); 4.5:1, or 3:1 for large text. Disabled controls
 * are exempt, as WCAG says. Text drawn on canvases is checked from the colours they report.
 * Returns the failures, and how many texts were checked.
 */
async function contrastFailures() {
  return page.evaluate(() => {
    const parse = (c) => {
      const m = c.match(/rgba?\(([^)]+)\)/);
      if (!m) return [0, 0, 0, 0];
      const v = m[1].split(/[,\s/]+/).filter(Boolean).map(Number);
      return [v[0], v[1], v[2], v.length > 3 ? v[3] : 1];
    };
    const over = (top, under) => {
      const a = top[3];
      return [0, 1, 2].map((k) => top[k] * a + under[k] * (1 - a)).concat(1);
    };
    const lum = ([r, g, b]) => {
      const f = (v) => ((v /= 255) <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4);
      return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
    };
    const ratio = (a, b) => {
      const [x, y] = [lum(a), lum(b)].sort((p, q) => q - p);
      return (x + 0.05) / (y + 0.05);
    };
    const background = (el) => {
      const layers = [];
      for (let e = el; e; e = e.parentElement) {
        const c = parse(getComputedStyle(e).backgroundColor);
        if (c[3] > 0) layers.push(c);
        if (c[3] >= 1) break;
      }
      return layers.reverse().reduce((under, top) => over(top, under), [255, 255, 255, 1]);
    };
    const opacity = (el) => {
      let o = 1;
      for (let e = el; e; e = e.parentElement) o *= Number(getComputedStyle(e).opacity);
      return o;
    };
    const visible = (el) => {
      const r = el.getBoundingClientRect();
      const st = getComputedStyle(el);
      return r.width > 1 && r.height > 1 && st.visibility === 'visible' && !el.closest('[hidden], details:not([open]) > :not(summary), .sr');
    };
    const failures = [];
    let checked = 0;
    for (const el of document.body.querySelectorAll('*')) {
      if (['SCRIPT', 'STYLE', 'CANVAS', 'OPTION', 'PROGRESS'].includes(el.tagName)) continue;
      const control = ['INPUT', 'SELECT', 'BUTTON', 'TEXTAREA'].includes(el.tagName) && !['radio', 'checkbox', 'range', 'file'].includes(el.type);
      const ownText = [...el.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim());
      if (!control && !ownText) continue;
      if (!visible(el) || el.closest(':disabled')) continue;
      const st = getComputedStyle(el);
      const bg = background(el);
      const fg = parse(st.color);
      const fgSeen = over([fg[0], fg[1], fg[2], fg[3] * opacity(el)], bg);
      const size = parseFloat(st.fontSize);
      const large = size >= 24 || (size >= 18.66 && Number(st.fontWeight) >= 700);
      const need = large ? 3 : 4.5;
      const r = ratio(fgSeen, bg);
      checked++;
      if (r < need) failures.push(`${el.tagName.toLowerCase()}${el.id ? '#' + el.id : ''}.${el.className} "${(el.textContent || el.value || '').trim().slice(0, 30)}" ${r.toFixed(2)} < ${need}`);
    }
    for (const c of document.querySelectorAll('canvas[data-text-colours]')) {
      if (!visible(c)) continue;
      for (const hex of c.dataset.textColours.split(',')) {
        const rgb = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
        const r = ratio(rgb, background(c));
        checked++;
        if (r < 4.5) failures.push(`canvas#${c.id} text ${hex} ${r.toFixed(2)} < 4.5`);
      }
    }
    return { failures, checked };
  });
}

async function assertContrast(what) {
  const { failures, checked } = await contrastFailures();
  assert.ok(checked > 40, `${what}: ${checked} texts checked`);
  assert.deepEqual(failures, [], `${what}: text below WCAG AA contrast`);
  console.log(`# contrast ${what}: ${checked} texts, all at WCAG AA`);
}

/** The canvas position of a world point. */
async function screenAt(x, y) {
  return page.evaluate(([x, y]) => {
    const c = window.hplsv.renderer.toCanvas(x, y);
    const r = document.getElementById('scene-canvas').getBoundingClientRect();
    return { x: r.left + c.x, y: r.top + c.y };
  }, [x, y]);
}

/** Loads a preset from the picker and waits until it is the scene on the page. */
async function loadPresetAndWait(name) {
  await page.selectOption('#preset', name);
  await page.click('#load-preset');
  // choosing it loaded it once and Load again: wait until neither is in flight
  await page.waitForFunction(() => window.hplsv.ui.sceneLoading === 0);
  await page.waitForFunction(async (name) => {
    const want = await fetch(`/v1/scenes/${name}`).then((r) => r.json());
    const s = window.hplsv.store.scene;
    return JSON.stringify(s.people) === JSON.stringify(want.people) && s.map.width === want.map.width && s.goal.x === want.goal.x;
  }, name);
}

/** Clicks Plan and waits until that plan (not an earlier one) is in the table. */
async function planAndWait() {
  const seq = await page.evaluate(() => window.hplsv.ui.planSeq);
  await page.click('#plan');
  await page.waitForFunction((seq) => window.hplsv.ui.planSeq > seq && !window.hplsv.ui.planning, seq);
  await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length === 4);
}

before(async () => {
  await startServer();
  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-quic'],
  });
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (m) => m.type() === 'error' && consoleErrors.push(m.text()));
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.kill('SIGTERM');
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

test('the page loads with the presets, the models and the first scene', async () => {
  await page.goto(base + '/');
  await page.waitForSelector('body[data-ready=true]');
  const presets = await page.$$eval('#preset option', (os) => os.map((o) => o.value));
  // every scenario's example scenes, in the server's order
  const listed = await page.evaluate(() => fetch('/v1/scenes').then((r) => r.json()));
  assert.deepEqual(presets, listed.scenes.map((p) => p.name));
  for (const name of ['demo', 'walled-room', 'group-circle', 'lobby']) assert.ok(presets.includes(name), name);
  const models = await page.$$eval('#model option', (os) => os.map((o) => o.value));
  // first "each scenario's default" (no model named), then the defaults, then candidates
  assert.ok(models.length >= 2 && models[0] === '' && models[1] !== '', `models: ${models}`);
  const pinned = fs.readFileSync(path.join(root, 'models', 'DEFAULT'), 'utf8').trim().split('\n')[0];
  assert.equal(await page.$eval('#model', (s) => s.value), '');
  assert.match(await page.$eval('#model option:checked', (o) => o.textContent), new RegExp(`each scenario's default \\(.*queue: ${pinned}`));
  assert.match(await page.$eval('#model option[value="' + pinned + '"]', (o) => o.textContent), / default for queue · /);
  assert.match(await page.$eval('#model-role', (p) => p.textContent), new RegExp(`Defaults for everyone: .*queue → ${pinned}`));
  assert.match(await page.textContent('#card'), /environment steps/);
  assert.ok((await pixelsNear('#6b4f2a')) > 20, 'people are drawn');
  assert.deepEqual(consoleErrors, [], `console errors: ${consoleErrors}`);
  await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length === 4);
  await assertContrast('loaded, 1280×800');
  await shot('01-loaded');
});

test('the planners are the server’s: each gets a checkbox, a colour and a place in the cost-map picker', async () => {
  const served = await page.evaluate(() => fetch('/v1/planners').then((r) => r.json()));
  const boxes = await page.$$eval('input[name=planner]', (es) => es.map((e) => e.value));
  assert.deepEqual(boxes, served.planners.map((p) => p.name));
  const social = served.planners.filter((p) => p.social).map((p) => p.name);
  const picker = await page.$$eval('#cost-planner option', (os) => os.map((o) => o.value));
  assert.deepEqual([...picker].sort(), [...social].sort());
  // a planner the page has never heard of, as a server with one more registered lists it
  await page.route('**/v1/planners', async (route) => {
    const r = await route.fetch();
    const body = await r.json();
    body.planners.push({ name: 'throwaway', summary: 'a test planner', social: true, learned: false });
    await route.fulfill({ response: r, json: body });
  });
  try {
    await page.reload();
    await page.waitForSelector('body[data-ready=true]');
    const after = await page.$$eval('input[name=planner]', (es) => es.map((e) => e.value));
    assert.deepEqual(after, [...served.planners.map((p) => p.name), 'throwaway']);
    assert.ok((await page.$$eval('#cost-planner option', (os) => os.map((o) => o.value))).includes('throwaway'));
    const colours = await page.evaluate(() => window.hplsv.colours.COLOURS);
    assert.ok(colours.throwaway && !Object.entries(colours).some(([k, c]) => k !== 'throwaway' && c === colours.throwaway),
      `the new planner has a colour of its own: ${JSON.stringify(colours)}`);
  } finally {
    await page.unroute('**/v1/planners');
    await page.reload();
    await page.waitForSelector('body[data-ready=true]');
  }
});

test('the model picker shows each model’s role, steps and evaluation before it is used', async () => {
  const { models } = await page.evaluate(() => fetch('/v1/models').then((r) => r.json()));
  const table = await page.$$eval('#model-table tbody tr', (trs) =>
    trs.map((tr) => ({ id: tr.dataset.model, current: tr.getAttribute('aria-current'), head: tr.querySelector('th').textContent, cells: [...tr.querySelectorAll('td')].map((t) => t.textContent) })));
  assert.equal(table.length, models.length);
  assert.ok(models.length >= 3, `${models.length} models`);
  let evaluated = 0;
  for (const m of models) {
    const row = table.find((r) => r.id === m.card.id);
    assert.ok(row, `${m.card.id} has a row`);
    // no model picked: the defaults are the ones in use
    assert.equal(row.current === 'true', m.default === true, `${m.card.id} in use`);
    const steps = m.card.training.steps;
    assert.match(row.cells[0], new RegExp(`^${steps >= 1e6 ? +(steps / 1e6).toFixed(2) + 'M' : +(steps / 1e3).toFixed(1) + 'k'}$`), m.card.id);
    // the figures are the card's: the mean cut % of hplsv and of A* over the same sets
    const rows = (m.card.evaluation && m.card.evaluation.rows) || [];
    const mine = rows.filter((r) => r.planner === 'hplsv');
    if (!mine.length) continue;
    evaluated++;
    const sets = new Set(mine.map((r) => r.set));
    const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
    const cut = mean(mine.map((r) => r.cut_pct));
    const astar = mean(rows.filter((r) => r.planner === 'astar' && sets.has(r.set)).map((r) => r.cut_pct));
    assert.ok(Math.abs(parseFloat(row.cells[1]) - cut) < 0.51, `${m.card.id} cut ${row.cells[1]} vs ${cut}`);
    assert.ok(Math.abs(parseFloat(row.cells[2]) - astar) < 0.51, `${m.card.id} A* cut ${row.cells[2]} vs ${astar}`);
    assert.match(row.head, new RegExp(` ${sets.size} sets, ${mine.reduce((a, r) => a + r.cases, 0)} cases$`));
    assert.match(await page.$eval(`#model option[value="${m.card.id}"]`, (o) => o.textContent), /steps · breaks norms on \d/);
  }
  assert.ok(evaluated >= 3, `${evaluated} evaluated models checked`);
  const fits = async () => {
    const over = await page.$eval('#model-table', (t) => t.parentElement.scrollWidth - t.parentElement.clientWidth);
    assert.ok(over <= 1, `the model table fits its panel (${over}px too wide)`);
  };
  await fits();
  // "Use" on a candidate picks it for this page's plans only
  const cand = models.find((m) => !m.default && m.available);
  assert.ok(cand, 'a candidate ships');
  const planned = page.waitForResponse((res) => res.url().endsWith('/v1/plan/batch') && res.request().postDataJSON().plans.some((o) => o.model === cand.card.id));
  await page.click(`#model-table tr[data-model="${cand.card.id}"] button`);
  await planned;
  assert.equal(await page.$eval('#model', (s) => s.value), cand.card.id);
  assert.equal(await page.$eval(`#model-table tr[data-model="${cand.card.id}"]`, (tr) => tr.getAttribute('aria-current')), 'true');
  assert.equal(await page.$eval('#card-curve', (c) => c.getAttribute('aria-label')), `Learning curve of ${cand.card.id}`);
  await fits();
  await shot('01b-models');
  await page.selectOption('#model', '');
  await page.waitForFunction(() => !window.hplsv.ui.planning);
});

test('the demo preset plans with all four planners: astar cuts the queue, oracle does not', async () => {
  await loadPresetAndWait('demo');
  await planAndWait();
  const r = await rows();
  assert.deepEqual(Object.keys(r).sort(), ['astar', 'hplsv', 'oracle', 'proxemic']);
  for (const p of Object.keys(r)) assert.equal(r[p][0], 'yes', `${p} found a path`);
  assert.ok(parseInt(r.astar[2], 10) > 0, `astar violates the queue: ${r.astar}`);
  assert.equal(parseInt(r.oracle[2], 10), 0, `oracle does not: ${r.oracle}`);
  assert.equal(parseInt(r.hplsv[2], 10), 0, `hplsv does not: ${r.hplsv}`);
  // each path is drawn in its colour
  for (const [name, colour] of [['astar', '#d55e00'], ['oracle', '#009e73'], ['hplsv', '#0072b2']]) {
    assert.ok((await pixelsNear(colour, 30)) > 30, `${name}'s path is drawn`);
  }
  assert.equal(await page.locator('#path-legend .key').count(), 4);
  assert.ok((await pixelsNear('#e6a08a', 60)) > 50, 'the queue zone is drawn');
  await shot('02-demo-plans');
});

test('a stored ROS map is picked from the list and planned on for the robot', async () => {
  // store Nav2's tb3_sandbox the way a user would (multipart yaml + image, from loopback)
  const dir = path.join(root, 'examples', 'maps', 'nav2');
  const form = new FormData();
  form.append('yaml', new Blob([fs.readFileSync(path.join(dir, 'tb3_sandbox.yaml'))]), 'tb3_sandbox.yaml');
  form.append('image', new Blob([fs.readFileSync(path.join(dir, 'tb3_sandbox.pgm'))]), 'tb3_sandbox.pgm');
  const put = await fetch(`${base}/v1/maps/tb3`, { method: 'PUT', body: form });
  assert.ok(put.status === 201 || put.status === 200, `stored: ${put.status}`);
  await page.focus('#stored-map');
  await page.waitForFunction(() => [...document.querySelectorAll('#stored-map option')].some((o) => o.value === 'tb3'));
  const label = await page.locator('#stored-map option[value=tb3]').textContent();
  assert.equal(label, 'tb3 (384×384, 0.05 m)', 'the picker says the map’s size and resolution');
  await page.selectOption('#stored-map', 'tb3');
  await page.waitForFunction(() => window.hplsv.store.scene.map.width === 384);
  assert.equal(await page.inputValue('#robot'), 'robot', 'a real map plans for the robot');
  await planAndWait();
  const r = await rows();
  assert.deepEqual(Object.keys(r).sort(), ['astar', 'hplsv', 'oracle', 'proxemic']);
  for (const p of ['astar', 'oracle']) assert.equal(r[p][0], 'yes', `${p} found a path on the stored map: ${r[p]}`);
  await shot('03-stored-map');
  await page.selectOption('#robot', 'point');
});

test('the stored maps are shown as pictures with their size, and one click on one plans on it', async () => {
  await storeNav2Map('depot', 'depot');
  await page.focus('#stored-map');
  await page.waitForSelector('#map-gallery button[data-map=depot]');
  const cards = await page.$$eval('#map-gallery button', (bs) => bs.map((b) => b.dataset.map));
  assert.ok(cards.includes('tb3') && cards.includes('depot'), `a card per stored map: ${cards}`);
  assert.equal(await page.textContent('#map-gallery button[data-map=depot] .small'), '604×307 · 0.05 m');
  // the server's thumbnail, loaded: at most 96 px on its longer side, the map's aspect
  await page.waitForFunction(() => { const i = document.querySelector('#map-gallery button[data-map=depot] img'); return i.complete && i.naturalWidth > 0; });
  const [nw, nh] = await page.$eval('#map-gallery button[data-map=depot] img', (i) => [i.naturalWidth, i.naturalHeight]);
  assert.ok(nw <= 96 && nw >= 90 && Math.abs(nw / nh - 604 / 307) < 0.1, `thumbnail ${nw}×${nh}`);
  // one click: the map loads and all four planners plan on it by name
  const sent = page.waitForRequest((r) => r.url().endsWith('/v1/plan/batch'));
  await page.click('#map-gallery button[data-map=depot]');
  assert.deepEqual((await sent).postDataJSON().map, { name: 'depot' });
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'depot' && !window.hplsv.ui.planning && document.querySelectorAll('#results tbody tr').length === 4);
  assert.equal(await page.getAttribute('#map-gallery button[data-map=depot]', 'aria-pressed'), 'true');
  assert.equal(await page.getAttribute('#map-gallery button[data-map=tb3]', 'aria-pressed'), 'false');
  assert.equal(await page.inputValue('#stored-map'), 'depot');
  assert.equal((await rows()).oracle[0], 'yes');
  await shot('03a-map-gallery');
  await page.selectOption('#robot', 'point');
});

test('the lobby preset draws every scenario zone and says which norm a path breaks', async () => {
  await loadPresetAndWait('lobby');
  await planAndWait();
  const r = await rows();
  for (const p of Object.keys(r)) assert.equal(r[p][0], 'yes', `${p} found a path`);
  // plain A* walks between the talking pair: its violations name the groups layer
  assert.ok(parseInt(r.astar[2], 10) > 0, `astar: ${r.astar}`);
  assert.match(r.astar[2], /groups/);
  assert.equal(parseInt(r.oracle[2], 10), 0, `oracle: ${r.oracle}`);
  // both zones are drawn, each in its own colour
  assert.ok((await pixelsNear('#e6a08a', 60)) > 50, 'the queue zone is drawn');
  assert.ok((await pixelsNear('#e5cef1', 20)) > 50, 'the group zone is drawn');
  const layers = await page.$$eval('#cost-layer option', (os) => os.map((o) => o.value));
  assert.deepEqual(layers.slice(0, 3), ['', 'queue', 'groups']);
  await shot('02b-lobby-layers');
  await loadPresetAndWait('demo');
});

test('every scenario the API reports has its zone drawn on its presets, in its colour, with a legend key', async () => {
  const { scenarios } = await page.evaluate(() => fetch('/v1/scenarios').then((r) => r.json()));
  assert.ok(scenarios.length >= 3, `${scenarios.length} scenarios`);
  const keys = await page.$$eval('#legend .key', (ks) => ks.map((k) => k.textContent.trim()));
  for (const sc of scenarios) {
    assert.ok(keys.includes(`${sc.name} zone`), `a legend key for ${sc.name}: ${keys}`);
    assert.ok(sc.presets.length > 0, `${sc.name} has presets`);
    for (const name of sc.presets) {
      await loadPresetAndWait(name);
      await planAndWait();
      const zone = await page.evaluate(() => (window.hplsv.ui.zones || []).map((z) => [z.scenario, z.zone_cells.length]));
      const mine = zone.find(([s]) => s === sc.name);
      assert.ok(mine && mine[1] > 0, `${name}: the plan reports a ${sc.name} zone: ${JSON.stringify(zone)}`);
      // the zone's fill over white, as drawn (the page's own style for the scenario)
      const colour = await page.evaluate(async (scenario) => {
        const { zoneStyle } = await import('/draw.js');
        const [r, g, b, a] = zoneStyle(scenario)[0].match(/[\d.]+/g).map(Number);
        const hex = (v) => Math.round(255 * (1 - a) + v * a).toString(16).padStart(2, '0');
        return `#${hex(r)}${hex(g)}${hex(b)}`;
      }, sc.name);
      const n = await pixelsNear(colour, 24);
      assert.ok(n > 40, `${name}: the ${sc.name} zone is drawn in ${colour} (${n} pixels)`);
    }
  }
  await shot('02c-lobby-rush-zones');
  // the walker's velocity is theirs to edit: standing still, they have no walkers zone
  await page.$eval('#people-details', (d) => (d.open = true));
  assert.equal(await page.inputValue('#people tbody tr:nth-child(6) input[aria-label="person 6 velocity y"]'), '-1.2');
  const walkers = () => page.evaluate(() => window.hplsv.ui.zones.find((z) => z.scenario === 'walkers').zone_cells.length);
  const before = await walkers();
  await page.fill('input[aria-label="person 6 velocity y"]', '0');
  await page.press('input[aria-label="person 6 velocity y"]', 'Enter');
  await page.waitForFunction(() => !window.hplsv.ui.planning && window.hplsv.ui.zones.find((z) => z.scenario === 'walkers').zone_cells.length === 0);
  assert.equal(await page.evaluate(() => 'vy' in window.hplsv.store.scene.people[5]), false);
  await page.fill('input[aria-label="person 6 velocity y"]', '-1.2');
  await page.press('input[aria-label="person 6 velocity y"]', 'Enter');
  await page.waitForFunction((n) => !window.hplsv.ui.planning && window.hplsv.ui.zones.find((z) => z.scenario === 'walkers').zone_cells.length === n, before);
  await page.$eval('#people-details', (d) => (d.open = false));
  await loadPresetAndWait('demo');
});

test('a space-time plan: the time slider moves each robot along its path and the walker along its prediction', async () => {
  await loadPresetAndWait('crossing');
  await planAndWait();
  assert.equal(await page.locator('#time-row').isHidden(), false, 'the slider is shown');
  const plans = await page.evaluate(() => Object.fromEntries(Object.entries(window.hplsv.ui.plans).map(([k, r]) => [k, { times: r.times.length, path: r.path.length, predictions: r.predictions ? r.predictions.length : 0, timed: r.params.time_aware }])));
  for (const [p, r] of Object.entries(plans)) {
    assert.equal(r.times, r.path, `${p}: a time per pose`);
    assert.ok(r.timed && r.predictions > 1, `${p} planned in space-time with predictions: ${JSON.stringify(r)}`);
  }
  const at = async (t) => {
    await page.locator('#time-slider').fill(String(t));
    await page.waitForFunction((t) => window.hplsv.ui.time === t, t);
    return page.evaluate(() => {
      const { ui, at } = window.hplsv;
      const r = ui.plans.oracle;
      const walker = window.hplsv.store.scene.people.findIndex((p) => Math.hypot(p.vx || 0, p.vy || 0) > 0.2);
      return { robot: at.poseAt(r.path, r.times, ui.time), person: at.predictedAt(r.predictions, ui.time)[walker], text: document.getElementById('time-value').textContent };
    });
  };
  const a = await at(0);
  const b = await at(2);
  assert.ok(Math.hypot(b.robot.x - a.robot.x, b.robot.y - a.robot.y) > 0.5, `the robot moved: ${JSON.stringify([a, b])}`);
  assert.ok(Math.hypot(b.person.x - a.person.x, b.person.y - a.person.y) > 0.5, `the walker moved: ${JSON.stringify([a, b])}`);
  assert.match(b.text, /^2\.0 s · zones and cost of time step 4 \(2\.0 s\) · arrives: /);
  // the slider sits under the map: moving it keeps the whole map on screen
  const map = await page.locator('#scene-canvas').boundingBox();
  const vp = page.viewportSize();
  assert.ok(map.y >= 0 && map.y + map.height <= vp.height, `the map stays in view beside the slider: ${JSON.stringify(map)}`);
  // the predicted walker is drawn where the slider puts them: the canvas around that point
  // changes between 0 s and 2 s
  // a box round the point as large as a person drawn at this zoom (a 0.25 m disk and its ring)
  const box = (q) => page.evaluate(({ x, y }) => {
    const { renderer } = window.hplsv;
    const c = renderer.toCanvas(x, y);
    const half = Math.max(12, Math.ceil(0.35 * renderer.scale));
    const dpr = window.devicePixelRatio || 1;
    return [...document.getElementById('scene-canvas').getContext('2d').getImageData(Math.round((c.x - half) * dpr), Math.round((c.y - half) * dpr), Math.round(2 * half * dpr), Math.round(2 * half * dpr)).data];
  }, q);
  const drawnAt2 = await box(b.person);
  await at(0);
  const drawnAt0 = await box(b.person);
  const changed = drawnAt2.filter((v, k) => v !== drawnAt0[k]).length;
  assert.ok(changed > 40, `the predicted walker is drawn at 2 s: ${changed} channel values differ`);
  await shot('03b-time-slider');
});

/** Sets the time slider and waits for the page to take it. */
async function slideTo(t) {
  await page.locator('#time-slider').fill(String(t));
  await page.waitForFunction((t) => window.hplsv.ui.time === t, t);
}

test('time made visible: the zones and cost map of the slider’s time step, a tick a second, waits and a cross where a norm breaks, the prediction settings shown and sent', async () => {
  await loadPresetAndWait('crossing');
  await page.check('#show-cost');
  await page.selectOption('#cost-planner', 'oracle');
  await planAndWait();
  // what is drawn at a time: the time step's zones and cost map, the same arrays the plan sent
  const drawn = () => page.evaluate(() => {
    const { ui, marks } = window.hplsv;
    const r = ui.plans.oracle;
    const k = marks.stepAt(r.predictions, ui.time);
    const walkers = (zs) => zs.find((z) => z.scenario === 'walkers').zone_cells;
    // the zones are the first space-time plan's (every planner reads the same)
    const z = ui.plans[ui.drawnAt.zonesOf];
    return {
      k,
      zonesOfStep: ui.drawnAt.zones === z.predictions[k].zones && walkers(z.predictions[k].zones).join() === walkers(r.predictions[k].zones).join(),
      costOfStep: k === 0 ? ui.drawnAt.costMap.data === r.cost_map.data : ui.drawnAt.costMap.data === r.predictions[k].cost_map,
      walkers: walkers(ui.drawnAt.zones).join(','),
      firstWalkers: walkers(r.layers).join(','),
      legend: document.getElementById('cost-legend-planner').textContent,
    };
  });
  const canvas = () => page.evaluate(() => {
    const c = document.getElementById('scene-canvas');
    return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
  });
  await slideTo(0);
  const a = await drawn();
  const imageA = await canvas();
  assert.equal(a.k, 0);
  assert.ok(a.zonesOfStep && a.costOfStep, `t = 0: ${JSON.stringify(a)}`);
  assert.equal(a.walkers, a.firstWalkers, 'step 0’s zones are the plan’s layers');
  await slideTo(2);
  const b = await drawn();
  assert.equal(b.k, 4, 'the server’s step at 2 s (0.5 s steps)');
  assert.ok(b.zonesOfStep && b.costOfStep, `t = 2: the step's zones and cost map are drawn: ${JSON.stringify({ ...b, walkers: undefined, firstWalkers: undefined })}`);
  assert.notEqual(b.walkers, a.walkers, 'the walker’s zone moved with them');
  assert.match(b.legend, /at 2\.0 s: time step 4/);
  // and the picture changed with it (the robot and the walker moved too, but so did the cost)
  const imageB = await canvas();
  assert.ok(imageB.some((v, k) => v !== imageA[k]));
  await shot('03c-time-step-cost');
  await page.uncheck('#show-cost');

  // marks on every path: a tick each whole second, a ring each wait, a cross each broken norm
  const marks = async () => page.evaluate(() => {
    const { ui, renderer } = window.hplsv;
    let ticks = 0;
    let waits = 0;
    let broken = 0;
    for (const r of Object.values(ui.plans)) {
      if (!r || !r.found) continue;
      ticks += Math.floor(r.times.at(-1) + 1e-9);
      for (let n = 1; n < r.path.length; n++) {
        // a wait repeats the pose (a turn on the spot changes the heading)
        const same = (a, b) => a.x === b.x && a.y === b.y && a.yaw === b.yaw;
        if (same(r.path[n - 1], r.path[n]) && !(n > 1 && same(r.path[n - 2], r.path[n - 1]))) waits++;
      }
      for (const l of r.layers) {
        if (l.violation_poses.length !== l.violations) throw new Error(`${l.scenario}: ${l.violation_poses.length} poses for ${l.violations} violations`);
        broken += l.violations;
      }
    }
    return { want: { ticks, waits, violations: broken }, drawn: renderer.marks };
  });
  let m = await marks();
  assert.ok(m.want.ticks > 0 && m.want.waits > 0, `the crossing's plans tick and wait: ${JSON.stringify(m.want)}`);
  assert.deepEqual(m.drawn, m.want, 'crossing: the marks drawn are the plans’');
  // the lobby rush: plain A* walks through the talking group, and each state that does is crossed
  await loadPresetAndWait('lobby-rush');
  await planAndWait();
  m = await marks();
  assert.ok(m.want.violations > 0, `the lobby rush breaks norms: ${JSON.stringify(m.want)}`);
  assert.deepEqual(m.drawn, m.want, 'lobby rush: the marks drawn are the plans’');
  const red = await pixelsNear('#d7191c', 30);
  assert.ok(red > 20, `the crosses are on the map: ${red} px`);
  await shot('03d-marks');

  // the prediction settings: the server's defaults shown, and what is set there is what plans use
  assert.equal(await page.inputValue('#prediction-horizon'), '6');
  assert.equal(await page.inputValue('#time-step'), '0.5');
  const used = () => page.evaluate(() => {
    const r = window.hplsv.ui.plans.oracle;
    return { time: r.params.time || null, aware: r.params.time_aware, predictions: (r.predictions || []).length, predictor: document.getElementById('predictor').textContent };
  });
  let u = await used();
  assert.equal(u.predictor, u.time.predictor);
  await page.fill('#prediction-horizon', '3');
  await page.fill('#time-step', '1');
  await planAndWait();
  u = await used();
  assert.deepEqual([u.time.prediction_horizon_s, u.time.time_step_s, u.predictions], [3, 1, 4], JSON.stringify(u));
  await page.uncheck('#time-aware');
  await planAndWait();
  u = await used();
  assert.equal(u.aware, false);
  assert.equal(u.predictions, 0, 'planned frozen: no predictions');
  await page.check('#time-aware');
  // out of the server's range: refused, by the field's name
  await page.fill('#prediction-horizon', '99');
  await planAndWait();
  assert.match(await page.textContent('#plan-error'), /prediction_horizon_s/);
  await page.fill('#prediction-horizon', '6');
  await page.fill('#time-step', '0.5');
  await planAndWait();
  assert.equal(await page.isHidden('#plan-error'), true);
});

test('the cost map can be toggled on and off', async () => {
  const darkBefore = await pixelsNear('#d73027', 30);
  const costPlan = page.waitForResponse((res) => res.url().endsWith('/v1/plan/batch') && res.request().postDataJSON().plans.some((o) => o.include_cost_map === true));
  await page.check('#show-cost');
  await costPlan;
  // the batch checking the box started is in and drawn (the page draws as it takes a result)
  await page.waitForFunction(() => !window.hplsv.ui.planning && window.hplsv.ui.costMap !== null);
  assert.ok(await page.isVisible('#cost-legend'));
  const darkOn = await pixelsNear('#d73027', 30);
  assert.ok(darkOn > darkBefore + 100, `dark cost cells appear: ${darkBefore} → ${darkOn}`);
  await assertContrast('cost map shown, 1280×800');
  await page.check('#cost-path-only');
  await shot('03-cost-map');
  assert.ok((await pixelsNear('#d55e00', 20)) < 5, 'only the hplsv path on top of its cost map');
  await page.uncheck('#cost-path-only');
  await page.uncheck('#show-cost');
  assert.ok(!(await page.isVisible('#cost-legend')));
  assert.ok((await pixelsNear('#d73027', 30)) < darkOn / 4, 'the cost map is hidden again');
});

test('moving a person re-plans', async () => {
  await page.check('input[name=tool][value=person]');
  const before = await rows();
  const from = await page.evaluate(() => {
    const { store, renderer } = window.hplsv;
    const p = store.scene.people[1];
    const c = renderer.toCanvas(p.x, p.y);
    const r = document.getElementById('scene-canvas').getBoundingClientRect();
    const to = renderer.toCanvas(p.x + 6, p.y - 2);
    return { x: r.left + c.x, y: r.top + c.y, tx: r.left + to.x, ty: r.top + to.y, px: p.x };
  });
  const replanned = page.waitForResponse((res) => res.url().endsWith('/v1/plan/batch'));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move((from.x + from.tx) / 2, (from.y + from.ty) / 2, { steps: 4 });
  await page.mouse.move(from.tx, from.ty, { steps: 4 });
  await page.mouse.up();
  await replanned;
  await page.waitForFunction((px) => Math.abs(window.hplsv.store.scene.people[1].x - px - 6) < 0.6, from.px);
  await page.waitForFunction((b) => JSON.stringify([...document.querySelectorAll('#results tbody tr')].map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent))) !== b, JSON.stringify(Object.values(before)));
  const after = await rows();
  assert.notDeepEqual(after, before, 'the table shows the new plans');
  await shot('04-person-moved');
});

test('paint never covers the start, the goal or people, and a fast stroke leaves no gaps', async () => {
  await loadPresetAndWait('demo');
  await page.check('input[name=tool][value=paint]');
  const sc = await page.evaluate(() => window.hplsv.store.scene);
  for (const p of [sc.goal, sc.start, sc.people[0]]) {
    const at = await screenAt(p.x, p.y);
    await page.mouse.click(at.x, at.y);
  }
  const covered = await page.evaluate(() => {
    const { store } = window.hplsv;
    const sc = store.scene;
    return [sc.goal, sc.start, sc.people[0]].map((p) => {
      const c = store.cellAt(p.x, p.y);
      return (sc.map.data || [])[c.i + c.j * sc.map.width] || 0;
    });
  });
  assert.deepEqual(covered, [0, 0, 0], 'the goal, the start and the person stay free');
  // one fast move from x = 3.5 to 24.5 on row y = 8.5: every cell between is painted
  const a = await screenAt(3.5, 8.5);
  const b = await screenAt(24.5, 8.5);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps: 1 });
  await page.mouse.up();
  const row = await page.evaluate(() => {
    const m = window.hplsv.store.scene.map;
    return Array.from({ length: 22 }, (_, k) => m.data[3 + k + 8 * m.width]);
  });
  assert.deepEqual(row, new Array(22).fill(100), `no gaps: ${row}`);
  await shot('04b-paint-stroke');
  await page.click('#load-preset');
  await page.waitForFunction(() => !(window.hplsv.store.scene.map.data || []).some((v) => v));
});

test('a dragged person re-plans during the drag; superseded plans are aborted; stale paths are dimmed', async () => {
  await page.check('input[name=tool][value=person]');
  await planAndWait();
  const p = await page.evaluate(() => window.hplsv.store.scene.people[1]);
  const from = await screenAt(p.x, p.y);
  const aborted = [];
  const onFail = (r) => r.url().endsWith('/v1/plan/batch') && aborted.push(r.failure());
  page.on('requestfailed', onFail);
  let answered = 0;
  const onRes = (r) => r.url().endsWith('/v1/plan/batch') && answered++;
  page.on('response', onRes);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 12; k++) {
    const to = await screenAt(p.x + k * 0.5, p.y - k * 0.2);
    await page.mouse.move(to.x, to.y);
    await page.waitForTimeout(15);
  }
  await page.waitForFunction(() => !window.hplsv.ui.planning);
  const duringDrag = answered;
  await page.mouse.up();
  page.off('requestfailed', onFail);
  page.off('response', onRes);
  assert.ok(duringDrag > 0, 'plans came back while the person was still held');
  assert.ok(aborted.every((f) => /ABORTED/.test(f.errorText)), `only aborts fail: ${JSON.stringify(aborted)}`);
  console.log(`drag: ${duringDrag} plans answered during the drag, ${aborted.length} superseded and aborted`);
  // with live planning off, an edit dims the old paths and says so until Plan
  await page.uncheck('#live');
  const hplsvBefore = await pixelsNear('#0072b2', 30);
  await page.evaluate(() => window.hplsv.store.movePerson(1, window.hplsv.store.scene.people[1].x + 1, window.hplsv.store.scene.people[1].y));
  await page.waitForSelector('#plan-status:not([hidden])');
  assert.match(await page.textContent('#plan-status'), /before your edit/);
  assert.ok((await pixelsNear('#0072b2', 30)) < hplsvBefore / 2, 'stale paths are dimmed');
  await shot('04c-stale');
  await planAndWait();
  assert.ok(await page.isHidden('#plan-status'));
  await page.check('#live');
});

// how long an edit takes to redraw is logged, not asserted: CI shares two cores (the plan
// benchmarks measure it); what is asserted is that every edit re-plans, all four planners
// find a path to the goal just set, and nothing is left stale
/** The scene's map in words: "W×H at R m". */
async function mapWords() {
  return page.evaluate(() => { const m = window.hplsv.store.scene.map; return `${m.width}×${m.height} at ${m.resolution} m`; });
}

/**
 * Moves the goal a cell back and forth 11 times, each an edit that re-plans, and returns the
 * edit → redrawn paths times, sorted; `check(k)` runs after each edit's paths are drawn.
 */
async function timeEdits(check) {
  const times = [];
  for (let k = 0; k < 11; k++) {
    const n = await page.evaluate(() => window.hplsv.ui.timings.length);
    await page.evaluate((k) => {
      const { store } = window.hplsv;
      const g = store.scene.goal;
      const r = store.scene.map.resolution;
      store.setGoal(g.x + (k % 2 ? r : -r), g.y);
    }, k);
    await page.waitForFunction((n) => window.hplsv.ui.timings.length > n && !window.hplsv.ui.planning, n, { timeout: 60000 });
    times.push(await page.evaluate(() => window.hplsv.ui.timings.at(-1)));
    await check(k);
  }
  assert.equal(times.length, 11);
  return times.sort((a, b) => a - b);
}

test('every edit re-plans and redraws the paths on the demo, the walled room and a 0.1 m room (times logged)', async () => {
  const rooms = [
    ['demo', null],
    ['walled-room', null],
    // the walled room at 0.1 m: each 0.2 m cell split in four (80×60 cells), same people and goal
    ['walled-room', (s) => {
      const { width: w, height: h, data } = s.map;
      const fine = new Array(4 * w * h);
      for (let j = 0; j < 2 * h; j++) for (let i = 0; i < 2 * w; i++) fine[i + j * 2 * w] = data[(i >> 1) + (j >> 1) * w];
      return { ...s, map: { ...s.map, width: 2 * w, height: 2 * h, resolution: s.map.resolution / 2, data: fine } };
    }],
  ];
  for (const [preset, refine] of rooms) {
    await loadPresetAndWait(preset);
    if (refine) {
      await page.evaluate((src) => {
        const f = new Function(`return (${src})`)();
        window.hplsv.store.load(f(window.hplsv.store.toJSON()), 'import');
      }, refine.toString());
      await page.waitForFunction(() => window.hplsv.store.scene.map.resolution === 0.1);
    }
    await page.waitForFunction(() => !window.hplsv.ui.planning && Object.keys(window.hplsv.ui.plans).length === 4 && !window.hplsv.ui.stale);
    const what = `${preset} (${await mapWords()})`;
    const times = await timeEdits(async (k) => {
      const { found, stale } = await page.evaluate(() => ({
        found: Object.values(window.hplsv.ui.plans).filter((r) => r.found).length,
        stale: window.hplsv.ui.stale,
      }));
      assert.equal(found, 4, `${what}, edit ${k}: every planner found a path`);
      assert.ok(!stale, `${what}, edit ${k}: the paths drawn are of the scene edited`);
    });
    const median = times[Math.floor(times.length / 2)];
    console.log(`edit → redrawn paths on ${what}: median ${median.toFixed(1)} ms, max ${times.at(-1).toFixed(1)} ms over ${times.length} edits (4 planners)`);
  }
  await loadPresetAndWait('demo');
});

test('in a cost map the cells people block are hatched, not white holes, and the readout says so', async () => {
  await loadPresetAndWait('walled-room');
  const before = await pixelsNear('#efe7dc', 6);
  await page.check('#show-cost');
  await page.waitForFunction(() => !window.hplsv.ui.planning && window.hplsv.ui.costMap && (window.hplsv.ui.costMap.people_cells || []).length > 0 && !window.hplsv.ui.stale);
  const cells = await page.evaluate(() => window.hplsv.ui.costMap.people_cells);
  const people = await page.evaluate(() => window.hplsv.store.scene.people.length);
  assert.ok(cells.length > people, `${cells.length} cells for ${people} people`);
  const after = await pixelsNear('#efe7dc', 6);
  assert.ok(after > before + 50, `hatched cells drawn: ${before} → ${after}`);
  // a blocked cell beside a person (not under the marker): the readout names it
  const at = await page.evaluate(() => {
    const { store, renderer } = window.hplsv;
    const m = store.scene.map;
    const cells = window.hplsv.ui.costMap.people_cells;
    const p = store.scene.people[0];
    // the blocked cell farthest from the person's centre, so the marker does not cover it
    let best = null;
    for (const k of cells) {
      const c = store.centre(k % m.width, Math.floor(k / m.width));
      const d = Math.hypot(c.x - p.x, c.y - p.y);
      if (d < 0.5 && (!best || d > best.d)) best = { ...c, d };
    }
    const q = renderer.toCanvas(best.x, best.y);
    const r = document.getElementById('scene-canvas').getBoundingClientRect();
    return { x: r.left + q.x, y: r.top + q.y };
  });
  await page.mouse.move(at.x, at.y);
  await page.waitForFunction(() => /blocked by a person/.test(document.getElementById('readout').textContent));
  assert.match(await page.textContent('#cost-legend'), /cells people block/);
  await page.locator('.canvas-box').screenshot({ path: path.join(shots, '03c-people-cells.png') });
  await page.uncheck('#show-cost');
  await loadPresetAndWait('demo');
});

test('colours: planners told apart by colour-blind users, costs never read as walls, costs ranged per planner', async () => {
  const c = await page.evaluate(() => {
    const { COLOURS, WALL, contrast, costColour } = window.hplsv.colours;
    return {
      colours: COLOURS,
      costVsWall: contrast(costColour(1), WALL),
      halfVsWall: contrast(costColour(0.5), WALL),
      onWhite: Object.fromEntries(Object.entries(COLOURS).map(([k, v]) => [k, contrast(v, '#ffffff')])),
    };
  });
  // Okabe & Ito's set
  assert.deepEqual(c.colours, { astar: '#d55e00', proxemic: '#cc79a7', oracle: '#009e73', hplsv: '#0072b2' });
  assert.ok(c.costVsWall >= 3 && c.halfVsWall >= 3, `cost vs wall contrast ${c.costVsWall.toFixed(2)}, ${c.halfVsWall.toFixed(2)}`);
  for (const [k, v] of Object.entries(c.onWhite)) assert.ok(v >= 3, `${k} path on white: ${v.toFixed(2)}`);
  // proxemic's map peaks far below 1: the scale runs to its own top, shown in the legend
  await page.check('#show-cost');
  await page.selectOption('#cost-planner', 'proxemic');
  await page.waitForFunction(() => !window.hplsv.ui.planning && window.hplsv.ui.costMapPlanner === 'proxemic' && window.hplsv.ui.costMap);
  const top = parseFloat(await page.textContent('#cost-top'));
  assert.ok(top > 0 && top < 0.5, `the legend shows proxemic's range: ${top}`);
  assert.ok((await pixelsNear('#d73027', 40)) > 10, "proxemic's peak is drawn in the scale's top colour");
  await shot('03b-proxemic-ranged');
  await page.uncheck('#show-cost');
  await page.selectOption('#cost-planner', 'hplsv');
});

test('a failed request re-checks the server and the header says so', async () => {
  await page.route('**/v1/plan/batch', (r) => r.abort('connectionrefused'));
  await page.route('**/readyz', (r) => r.abort('connectionrefused'));
  await page.click('#plan');
  await page.waitForFunction(() => /unreachable/.test(document.getElementById('server-status').textContent));
  await page.waitForSelector('#plan-error:not([hidden])');
  await errorInView('1280×800, server down');
  await shot('06b-server-down');
  await page.unroute('**/v1/plan/batch');
  await page.unroute('**/readyz');
  await planAndWait();
  await page.waitForFunction(() => /ready/.test(document.getElementById('server-status').textContent));
});

test('a degraded server (503 from /readyz) is said to be degraded, not unreachable', async () => {
  const real = await (await page.request.get(`${base}/readyz`)).json();
  await page.route('**/readyz', (r) =>
    r.fulfill({ status: 503, contentType: 'application/json', body: JSON.stringify({ ...real, status: 'degraded', onnx_runtime: false }) }),
  );
  await page.route('**/v1/plan/batch', (r) => r.abort('connectionrefused'));
  await page.click('#plan');
  await page
    .waitForFunction(() => document.getElementById('server-status').textContent === 'server degraded', null, { timeout: 10000 })
    .catch(async (e) => {
      throw new Error(`the header says ${await page.textContent('#server-status')}: ${e.message}`);
    });
  await page.unroute('**/v1/plan/batch');
  await page.unroute('**/readyz');
  await planAndWait();
  await page.waitForFunction(() => /ready/.test(document.getElementById('server-status').textContent));
  // the 503s this test served are the browser's console errors of its own making
  const ours = consoleErrors.filter((e) => /status of 503/.test(e));
  assert.ok(ours.length >= 1, 'the page read the 503');
  consoleErrors.splice(0, consoleErrors.length, ...consoleErrors.filter((e) => !/status of 503/.test(e)));
});

test('the plans export as nav_msgs/Path JSON and as CSV, pose for pose', async () => {
  await loadPresetAndWait('demo');
  const plans = await page.evaluate(() => window.hplsv.ui.plans);
  const found = Object.entries(plans).filter(([, r]) => r.found);
  assert.ok(found.length >= 2, 'plans to export');
  const saved = async (button) => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    const path = await download.path();
    return { name: download.suggestedFilename(), text: (await import('node:fs')).readFileSync(path, 'utf8') };
  };
  const json = await saved('#export-paths');
  assert.equal(json.name, 'paths.json');
  const paths = JSON.parse(json.text);
  assert.deepEqual(Object.keys(paths).sort(), found.map(([p]) => p).sort());
  for (const [p, r] of found) {
    const msg = paths[p];
    assert.equal(msg.header.frame_id, 'map');
    assert.equal(msg.poses.length, r.path.length, p);
    r.path.forEach((q, k) => {
      const { position, orientation } = msg.poses[k].pose;
      assert.equal(position.x, q.x);
      assert.equal(position.y, q.y);
      // a unit quaternion about z whose angle is the pose's yaw
      assert.ok(Math.abs(orientation.z ** 2 + orientation.w ** 2 - 1) < 1e-9);
      assert.ok(Math.abs(Math.atan2(Math.sin(2 * Math.atan2(orientation.z, orientation.w) - q.yaw), Math.cos(2 * Math.atan2(orientation.z, orientation.w) - q.yaw))) < 1e-9);
      const t = msg.poses[k].header.stamp.sec + msg.poses[k].header.stamp.nanosec / 1e9;
      assert.ok(Math.abs(t - r.times[k]) < 1e-6, `${p} pose ${k}: stamp ${t} vs time ${r.times[k]}`);
    });
  }
  const csv = await saved('#export-csv');
  assert.equal(csv.name, 'paths.csv');
  const rows = csv.text.trim().split('\n');
  assert.equal(rows[0], 'planner,index,x,y,yaw,t');
  assert.equal(rows.length - 1, found.reduce((n, [, r]) => n + r.path.length, 0));
  const [name, r] = found[0];
  const mine = rows.filter((l) => l.startsWith(`${name},`)).map((l) => l.split(',').map(Number));
  assert.equal(mine.length, r.path.length);
  mine.forEach((c, k) => {
    assert.equal(c[1], k);
    assert.equal(c[2], r.path[k].x);
    assert.equal(c[3], r.path[k].y);
    assert.equal(c[5], r.times[k]);
  });
});

test('zoom, pan, fit, the scale bar and the hover readout', async () => {
  await loadPresetAndWait('map-100');
  const r0 = await page.evaluate(() => ({ scale: window.hplsv.renderer.scale, bar: window.hplsv.renderer.scaleBar }));
  assert.ok(r0.bar && r0.bar.pixels > 30, `a scale bar is drawn: ${JSON.stringify(r0.bar)}`);
  // the wheel zooms about the pointer: the world point under it stays under it
  const q = await page.evaluate(() => window.hplsv.store.scene.people[0]);
  const near = await screenAt(q.x, q.y);
  const at = { x: Math.round(near.x), y: Math.round(near.y) };
  const w0 = await page.evaluate(([x, y]) => {
    const r = document.getElementById('scene-canvas').getBoundingClientRect();
    return window.hplsv.renderer.toWorld(x - r.left, y - r.top);
  }, [at.x, at.y]);
  await page.mouse.move(at.x, at.y);
  // the event: the page has taken all six wheel steps (a listener added after the page's own
  // runs after it on each one)
  await page.evaluate(() => {
    window.__wheels = 0;
    document.getElementById('scene-canvas').addEventListener('wheel', () => window.__wheels++);
  });
  for (let k = 0; k < 6; k++) await page.mouse.wheel(0, -240);
  await page.waitForFunction(() => window.__wheels === 6);
  const z = await page.evaluate(() => window.hplsv.renderer.zoom);
  assert.ok(z > 3, `zoomed in ${z}×`);
  const still = await screenAt(w0.x, w0.y);
  assert.ok(Math.hypot(still.x - at.x, still.y - at.y) < 1.5, `the point under the pointer stays: ${JSON.stringify([at, still])}`);
  // markers keep a minimum size, and grow with the zoom
  const radius = await page.evaluate(() => window.hplsv.renderer.personRadius());
  assert.ok(radius >= 5);
  // the readout names the cell, the position and the occupancy
  await page.mouse.move(still.x + 1, still.y + 1);
  const text = await page.textContent('#readout');
  assert.match(text, /cell \(\d+, \d+\) · x [\d.]+ m, y [\d.]+ m · (free|occupied|unknown)/);
  await shot('08-zoomed');
  // pan with the pan tool (V), then fit (0)
  await page.focus('#scene-canvas');
  await page.keyboard.press('v');
  assert.ok(await page.isChecked('input[name=tool][value=pan]'));
  const before = await screenAt(q.x, q.y);
  await page.mouse.move(before.x, before.y);
  await page.mouse.down();
  await page.mouse.move(before.x + 60, before.y + 30, { steps: 3 });
  await page.mouse.up();
  const moved = await screenAt(q.x, q.y);
  assert.ok(Math.abs(moved.x - before.x - 60) < 2 && Math.abs(moved.y - before.y - 30) < 2, 'panned with the drag');
  await page.keyboard.press('0');
  assert.equal(await page.evaluate(() => window.hplsv.renderer.zoom), 1);
  await page.click('#zoom-in');
  assert.ok((await page.evaluate(() => window.hplsv.renderer.zoom)) > 1);
  await page.click('#zoom-fit');
  assert.equal(await page.evaluate(() => window.hplsv.renderer.zoom), 1);
  await loadPresetAndWait('demo');
});

test('undo and redo edits, keyboard tools, and arrows move the selected person', async () => {
  await page.waitForFunction(() => document.getElementById('undo').disabled);
  const start0 = await page.evaluate(() => ({ ...window.hplsv.store.scene.start }));
  await page.focus('#scene-canvas');
  await page.keyboard.press('s');
  assert.ok(await page.isChecked('input[name=tool][value=start]'));
  const at = await screenAt(5.5, 5.5);
  await page.mouse.click(at.x, at.y);
  await page.waitForFunction(() => window.hplsv.store.scene.start.x === 5.5);
  // a paint stroke is one edit, however many cells it paints
  await page.keyboard.press('p');
  const a = await screenAt(8.5, 3.5);
  const b = await screenAt(12.5, 3.5);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps: 5 });
  await page.mouse.up();
  const painted = () => page.evaluate(() => (window.hplsv.store.scene.map.data || []).filter((v) => v).length);
  assert.equal(await painted(), 5);
  await page.keyboard.press('Control+z');
  assert.equal(await painted(), 0, 'the stroke is undone at once');
  await page.keyboard.press('Control+z');
  assert.deepEqual(await page.evaluate(() => ({ ...window.hplsv.store.scene.start })), start0, 'the start is back');
  await page.keyboard.press('Control+Shift+z');
  assert.equal(await page.evaluate(() => window.hplsv.store.scene.start.x), 5.5);
  await page.click('#redo');
  assert.equal(await painted(), 5);
  await page.click('#undo');
  await page.click('#undo');
  // M selects the tool; a click selects a person; arrows move them a cell, Shift turns them
  await page.keyboard.press('m');
  const p = await page.evaluate(() => ({ ...window.hplsv.store.scene.people[0] }));
  const pp = await screenAt(p.x, p.y);
  await page.mouse.click(pp.x, pp.y);
  await page.waitForFunction(() => window.hplsv.ui.selected === 0);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('Shift+ArrowLeft');
  const q = await page.evaluate(() => window.hplsv.store.scene.people[0]);
  assert.deepEqual([q.x, q.y], [p.x + 1, p.y + 1]);
  assert.ok(Math.abs(q.yaw - p.yaw - Math.PI / 12) < 1e-9, 'turned 15°');
  // the added person faces the goal, as the hint says
  await page.keyboard.press('a');
  const add = await screenAt(4.5, 15.5);
  await page.mouse.click(add.x, add.y);
  const added = await page.evaluate(() => window.hplsv.store.scene.people.at(-1));
  assert.ok(Math.abs(Math.cos(added.yaw) - 1) < 1e-6, `faces +x, towards the goal at x 15.5: ${added.yaw}`);
  // and so does one added by the people table's button, beside the goal
  await page.$eval('#people-details', (d) => (d.open = true));
  await page.click('#add-person');
  const beside = await page.evaluate(() => {
    const { store } = window.hplsv;
    const p = store.scene.people.at(-1);
    const g = store.scene.goal;
    return Math.cos(p.yaw - Math.atan2(g.y - p.y, g.x - p.x));
  });
  assert.ok(beside > 0.999, `the button's person faces the goal: ${beside}`);
  await page.$eval('#people-details', (d) => (d.open = false));
  await loadPresetAndWait('demo');
});

test('the last scene asked for wins: an earlier load that answers later does not replace it', async () => {
  // hold the lobby's answer until the demo, chosen after it, is on the page
  let release;
  const held = new Promise((r) => (release = r));
  let asked = 0;
  await page.route('**/v1/scenes/lobby', async (route) => {
    asked += 1;
    await held;
    await route.continue();
  });
  try {
    await page.selectOption('#preset', 'lobby');
    await page.waitForFunction(() => window.hplsv.ui.sceneLoading === 1);
    await page.selectOption('#preset', 'demo');
    await page.waitForFunction(() => window.hplsv.ui.sceneLoading === 1 && window.hplsv.store.scene.map.width === 30);
    assert.equal(asked, 1, 'the lobby was asked for');
    release();
    await page.waitForFunction(() => window.hplsv.ui.sceneLoading === 0);
    const s = await page.evaluate(() => ({ width: window.hplsv.store.scene.map.width, people: window.hplsv.store.scene.people.length }));
    assert.deepEqual(s, { width: 30, people: 2 }, 'the demo, chosen last, is the scene');
  } finally {
    release();
    await page.unroute('**/v1/scenes/lobby');
  }
});

test('form fields take any valid value, and an empty one is refused, not read as 0', async () => {
  // a 30° heading and 2,500 training steps are valid entries
  await page.fill('#start-yaw', '30');
  assert.ok(await page.$eval('#start-yaw', (e) => e.checkValidity()), '30° is valid');
  await page.fill('#train-steps', '2500');
  assert.ok(await page.$eval('#train-steps', (e) => e.checkValidity()), '2500 steps are valid');
  await page.fill('#train-steps', '20000');
  const start = await page.evaluate(() => ({ ...window.hplsv.store.scene.start }));
  await page.fill('#start-x', '');
  await page.$eval('#pose-form', (f) => f.requestSubmit());
  await page.waitForTimeout(100);
  assert.deepEqual(await page.evaluate(() => ({ ...window.hplsv.store.scene.start })), start, 'an empty Start x moves nothing');
  // set through the form: a 30° heading is kept as typed (the lattice snaps it when planning)
  await page.fill('#start-x', String(start.x));
  await page.fill('#start-yaw', '30');
  await page.$eval('#pose-form', (f) => f.requestSubmit());
  await page.waitForFunction(() => Math.abs(window.hplsv.store.scene.start.yaw - Math.PI / 6) < 1e-9);
  await page.fill('#start-yaw', '0');
  await page.$eval('#pose-form', (f) => f.requestSubmit());
  await page.waitForFunction(() => window.hplsv.store.scene.start.yaw === 0);
});

test('a tiny training job runs to the end and its model can be picked', async () => {
  await page.fill('#train-steps', '3000');
  await page.fill('#train-seed', '5');
  await page.click('#train-start');
  await page.waitForSelector('#train-status:has-text("running")', { timeout: 20000 });
  await page.waitForSelector('#train-use:not([hidden])', { timeout: 180000 });
  const status = await page.textContent('#train-status');
  assert.match(status, /succeeded/);
  assert.equal(await page.$eval('#train-progress', (p) => p.value), 1);
  const id = await page.evaluate(() => window.hplsv.ui.job.model_id);
  assert.ok((await page.$$eval('#model option', (os) => os.map((o) => o.value))).includes(id));
  const planned = page.waitForResponse((res) => res.url().endsWith('/v1/plan/batch') && res.request().postDataJSON().plans.some((o) => o.model === id));
  await page.click('#train-use');
  await planned;
  assert.equal(await page.$eval('#model', (s) => s.value), id);
  // the new model is a candidate: picking it here leaves everyone's default where it was
  assert.match(await page.$eval('#model option:checked', (o) => o.textContent), / candidate · 3k steps · /);
  assert.equal(await page.$eval(`#model-table tr[data-model="${id}"] button`, (b) => b.textContent), 'in use');
  const pinned = fs.readFileSync(path.join(root, 'models', 'DEFAULT'), 'utf8').trim().split('\n')[0];
  const list = await page.evaluate(() => fetch('/v1/models').then((r) => r.json()));
  assert.equal(list.default, pinned);
  await page.waitForFunction((id) => document.querySelector('#results tbody tr[data-planner=hplsv]')?.textContent.includes(id), id);
  // the curves have labelled ticks on both axes, a moving average, and no negative zone steps
  for (const id of ['train-curve', 'card-curve']) {
    const d = await page.$eval(`#${id}`, (c) => ({ ...c.dataset }));
    assert.ok(+d.xticks >= 3, `${id}: x ticks ${d.xticks}`);
    const y = (d.yticks || '').split(',').map(Number);
    assert.ok(y.length === 2 && y.every((n) => n >= 2), `${id}: y ticks ${d.yticks}`);
    assert.ok(+d.lo1 >= 0, `${id}: the zone-steps axis starts at ${d.lo1}`);
  }
  assert.ok(+(await page.$eval('#card-curve', (c) => c.dataset.smoothing)) >= 1);
  // a candidate's long id wraps: every figure of the table stays in view
  const over = await page.$eval('.table-box', (b) => b.scrollWidth - b.clientWidth);
  assert.ok(over <= 1, `the results table fits its column (${over}px too wide)`);
  await shot('05-trained');
});

test('a running job can be cancelled', async () => {
  await page.fill('#train-steps', '2000000');
  await page.click('#train-start');
  await page.waitForSelector('#train-status:has-text("running")', { timeout: 20000 });
  await page.click('#train-cancel');
  await page.waitForSelector('#train-status:has-text("cancelled")', { timeout: 30000 });
  assert.ok(await page.isDisabled('#train-cancel'));
  assert.ok(await page.isEnabled('#train-start'));
});

test('a scene exported as JSON imports back unchanged, and a broken file is refused in words', async () => {
  await loadPresetAndWait('walled-room');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export')]);
  const file = path.join(tmp, 'scene.json');
  await download.saveAs(file);
  const exported = JSON.parse(fs.readFileSync(file, 'utf8'));
  assert.equal(exported.map.data.length, 40 * 30);
  assert.equal(exported.people.length, 3);
  await loadPresetAndWait('demo');
  await page.setInputFiles('#import', file);
  await page.waitForFunction(() => window.hplsv.store.scene.map.width === 40);
  assert.deepEqual(await page.evaluate(() => window.hplsv.store.toJSON()), exported);
  await planAndWait();
  assert.equal((await rows()).oracle[0], 'yes');
  await page.setInputFiles('#import', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"map": {"width": 3}') });
  await page.waitForSelector('#scene-error:not([hidden])');
  assert.match(await page.textContent('#scene-error'), /broken\.json/);
  await errorInView('1280×800, beside Import', '#scene-error');
  // nothing changed
  assert.deepEqual(await page.evaluate(() => window.hplsv.store.toJSON()), exported);
  await loadPresetAndWait('demo');
});

test('API errors are shown next to what caused them', async () => {
  // steps the form can judge itself: said in words, with this server's cap, and nothing sent
  let sent = 0;
  const count = (req) => req.url().endsWith('/v1/train') && req.method() === 'POST' && sent++;
  page.on('request', count);
  await page.fill('#train-steps', '0');
  await page.click('#train-start');
  await page.waitForSelector('#train-error:not([hidden])');
  assert.match(await page.textContent('#train-error'), /Steps must be a whole number of at least 1/);
  const cap = await page.evaluate(() => fetch('/openapi.json').then((r) => r.json()).then((d) => d.components.schemas.TrainOverrides.properties.steps.maximum));
  await page.fill('#train-steps', String(cap + 1));
  await page.click('#train-start');
  await page.waitForFunction((cap) => document.getElementById('train-error').textContent.includes(`at most ${cap.toLocaleString('en')} steps`), cap);
  // a valid entry clears the stale error
  await page.fill('#train-steps', '20000');
  await page.waitForSelector('#train-error', { state: 'hidden' });
  assert.equal(await page.$eval('#train-steps', (e) => e.max), String(cap), 'the field says the server’s cap');
  // a training request only the API can refuse (422, field seed: over int64)
  await page.fill('#train-seed', '9223372036854775808');
  await page.click('#train-start');
  await page.waitForSelector('#train-error:not([hidden])');
  assert.match(await page.textContent('#train-error'), /422.*seed/s);
  assert.equal(sent, 1, 'only the request the page could not judge was sent');
  page.off('request', count);
  await errorInView('1280×800, under Start training', '#train-error');
  await page.fill('#train-seed', '1');
  // a start inside an obstacle: every plan is refused (422, field start). Paint never covers
  // the start, so a wall is painted beside it and the start typed into it.
  await page.check('input[name=tool][value=paint]');
  const at = await page.evaluate(() => {
    const { store, renderer } = window.hplsv;
    const s = store.scene.start;
    const r = document.getElementById('scene-canvas').getBoundingClientRect();
    const res = store.scene.map.resolution;
    const c = renderer.toCanvas(s.x + 3 * res, s.y);
    return { x: r.left + c.x, y: r.top + c.y, wx: s.x + 3 * res, wy: s.y };
  });
  await page.mouse.click(at.x, at.y);
  await page.fill('#start-x', String(at.wx));
  await page.fill('#start-y', String(at.wy));
  await page.click('#pose-form button[type=submit]');
  await page.waitForSelector('#plan-error:not([hidden])');
  assert.match(await page.textContent('#plan-error'), /422.*field start/s);
  await errorInView('1280×800');
  await assertContrast('errors shown, 1280×800');
  await shot('06-api-error');
});

/** Resizes the page's viewport and waits for the event that the page has fitted the map to its
 * new box (it does so a moment after a resize, and not at all when the size is unchanged). */
async function resizeTo(width, height) {
  const before = await page.evaluate(() => ({ w: window.innerWidth, h: window.innerHeight, refits: window.hplsv.ui.refits }));
  await page.setViewportSize({ width, height });
  if (before.w !== width || before.h !== height) await page.waitForFunction((n) => window.hplsv.ui.refits > n, before.refits);
}

test('the page fits a narrow screen', async () => {
  await resizeTo(390, 844);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.waitForSelector('#plan-error:not([hidden])');
  await errorInView('390×844');
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `no horizontal scrolling (${overflow}px too wide)`);
  await assertContrast('errors shown, 390×844');
  await shot('07-narrow');
  assert.deepEqual(consoleErrors.filter((e) => !/status of 422|ERR_CONNECTION_REFUSED|Failed to fetch/.test(e)), []);
});

/** A one-finger swipe on the touch screen from (x, y) by dy, sent as raw touch events so the
 * browser's own gesture handling (and the canvas's touch-action) decides what it does. */
async function swipe(p, x, y, dy) {
  const cdp = await p.context().newCDPSession(p);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
  for (let k = 1; k <= 10; k++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x, y: y + (dy * k) / 10 }] });
    await p.waitForTimeout(16);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

test('on a phone a swipe over the map scrolls the page until a tool is picked, and the results fit', async () => {
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
  const phone = await ctx.newPage();
  const errors = [];
  phone.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  phone.on('pageerror', (e) => errors.push(String(e)));
  try {
    await phone.goto(base);
    await phone.waitForSelector('body[data-ready=true]');
    await phone.waitForFunction(() => document.querySelectorAll('#results tbody tr').length === 4);
    // a touch screen starts with no tool, so the page scrolls past the map
    assert.equal(await phone.$eval('input[name=tool]:checked', (e) => e.value), 'look');
    assert.equal(await phone.$eval('#scene-canvas', (c) => getComputedStyle(c).touchAction), 'pan-x pan-y');
    const startBefore = await phone.evaluate(() => ({ ...window.hplsv.store.scene.start }));
    const box = await phone.locator('#scene-canvas').boundingBox();
    assert.ok(box.height > 200, `the map is on screen: ${JSON.stringify(box)}`);
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height * 0.75;
    await swipe(phone, cx, cy, -300);
    await phone.waitForFunction(() => window.scrollY > 100);
    const scrolled = await phone.evaluate(() => window.scrollY);
    assert.deepEqual(await phone.evaluate(() => ({ ...window.hplsv.store.scene.start })), startBefore, 'the swipe did not move the start');
    await phone.screenshot({ path: path.join(shots, '08-phone-scrolled.png') });
    // with a tool picked the canvas takes the touch: the same swipe edits and does not scroll
    await phone.evaluate(() => window.scrollTo(0, 0));
    await phone.tap('input[name=tool][value=start]');
    assert.equal(await phone.$eval('#scene-canvas', (c) => getComputedStyle(c).touchAction), 'none');
    await phone.evaluate(() => window.scrollTo(0, 0));
    await swipe(phone, cx, cy, -300);
    await phone.waitForTimeout(400);
    assert.equal(await phone.evaluate(() => window.scrollY), 0, `no scroll with a tool (before: ${scrolled})`);
    const startAfter = await phone.evaluate(() => ({ ...window.hplsv.store.scene.start }));
    assert.notDeepEqual(startAfter, startBefore, 'the touch set the start');
    await phone.waitForFunction(() => !window.hplsv.ui.planning && document.querySelectorAll('#results tbody tr').length === 4);
    // the results table is not clipped: every column is inside its box and the screen
    const fit = await phone.evaluate(() => {
      const b = document.querySelector('.table-box');
      const t = document.getElementById('results');
      return { box: b.clientWidth, table: t.scrollWidth, right: t.getBoundingClientRect().right, vw: window.innerWidth };
    });
    assert.ok(fit.table <= fit.box + 1 && fit.right <= fit.vw, `the results fit: ${JSON.stringify(fit)}`);
    // and no header is broken inside a word ("fou/nd", "cos/t"): each letter of a word is on
    // the line of the letter before it, unless a soft hyphen ("viol-ations") lies between them
    const broken = await phone.evaluate(() => {
      const out = [];
      for (const cell of document.querySelectorAll('#results thead th')) {
        const walker = document.createTreeWalker(cell, NodeFilter.SHOW_TEXT);
        for (let n = walker.nextNode(); n; n = walker.nextNode()) {
          for (const m of n.data.matchAll(/\S+/g)) {
            let line = null;
            let shy = false;
            for (let i = m.index; i < m.index + m[0].length; i++) {
              if (n.data[i] === '\u00ad') {
                shy = true;
                continue;
              }
              const r = document.createRange();
              r.setStart(n, i);
              r.setEnd(n, i + 1);
              // the last box is the letter's own (a box before it may be the drawn hyphen)
              const top = Math.round([...r.getClientRects()].at(-1).top);
              if (line !== null && top !== line && !shy) out.push(m[0].replace('\u00ad', ''));
              line = top;
              shy = false;
            }
          }
        }
      }
      return out;
    });
    assert.deepEqual(broken, [], 'headers broken inside a word at 390 px');
    await phone.locator('#results').scrollIntoViewIfNeeded();
    await phone.screenshot({ path: path.join(shots, '09-phone-results.png') });
    // two fingers spreading apart zoom the map about their midpoint (with any tool active)
    await phone.tap('input[name=tool][value=pan]');
    await phone.evaluate(() => window.scrollTo(0, 0));
    const z0 = await phone.evaluate(() => window.hplsv.renderer.zoom);
    const m = await phone.locator('#scene-canvas').boundingBox();
    const [mx, my] = [m.x + m.width / 2, m.y + m.height / 2];
    const cdp = await phone.context().newCDPSession(phone);
    const two = (d) => [{ x: mx - d, y: my, id: 1 }, { x: mx + d, y: my, id: 2 }];
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: two(20) });
    for (let d = 30; d <= 100; d += 10) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: two(d) });
      await phone.waitForTimeout(16);
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await cdp.detach();
    const z1 = await phone.evaluate(() => window.hplsv.renderer.zoom);
    assert.ok(z1 > z0 * 3, `a pinch zoomed in: ${z0} → ${z1}`);
    await phone.screenshot({ path: path.join(shots, '09b-phone-pinched.png') });
    await phone.tap('#zoom-fit');
    // an error shows under the control that caused it, in view where the finger was
    await phone.fill('#train-steps', '0');
    await phone.tap('#train-start');
    await phone.waitForSelector('#train-error:not([hidden])');
    const err = await phone.locator('#train-error').boundingBox();
    assert.ok(err.y >= 0 && err.y + err.height <= 844 && err.x >= 0 && err.x + err.width <= 390, `the training error is in view: ${JSON.stringify(err)}`);
    await phone.screenshot({ path: path.join(shots, '10-phone-train-error.png') });
    await phone.fill('#train-steps', '20000');
    assert.deepEqual(errors.filter((e) => !/status of 422/.test(e)), []);
  } finally {
    await ctx.close();
  }
});

// ---------------------------------------------------------------- real maps (issue 26)

/** Stores one of Nav2's maps under examples/maps/nav2 as `name`, as a user would. */
async function storeNav2Map(file, name) {
  const dir = path.join(root, 'examples', 'maps', 'nav2');
  const form = new FormData();
  form.append('yaml', new Blob([fs.readFileSync(path.join(dir, `${file}.yaml`))]), `${file}.yaml`);
  form.append('image', new Blob([fs.readFileSync(path.join(dir, `${file}.pgm`))]), `${file}.pgm`);
  const put = await fetch(`${base}/v1/maps/${name}`, { method: 'PUT', body: form });
  assert.ok(put.status === 201 || put.status === 200, `stored ${name}: ${put.status}`);
}

test('Look is the first tool, a preset loads when it is chosen, and New makes an empty scene', async () => {
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(base + '/');
  await page.waitForSelector('body[data-ready=true]');
  assert.ok(await page.isChecked('input[name=tool][value=look]'), 'a newcomer’s first click moves nothing');
  const lobby = await page.evaluate(() => fetch('/v1/scenes/lobby').then((r) => r.json()));
  await page.selectOption('#preset', 'lobby');
  // no Load click: choosing it loads it
  await page.waitForFunction((n) => window.hplsv.store.scene.people.length === n && window.hplsv.store.scene.map.width === 90, lobby.people.length, { timeout: 5000 });
  await page.click('#new-scene');
  await page.waitForFunction(() => window.hplsv.store.scene.people.length === 0 && window.hplsv.store.scene.map.width === 200);
  await planAndWait();
  for (const [p, r] of Object.entries(await rows())) assert.equal(r[0], 'yes', `${p} plans on the new scene`);
});

test('a smaller size keeps the start and goal on the map and clears the old grid’s zones', async () => {
  await loadPresetAndWait('demo');
  await planAndWait();
  // with live planning off, what is on screen after the resize is what the resize left
  await page.uncheck('#live');
  await page.fill('#map-width', '12');
  await page.fill('#map-height', '12');
  await page.click('#size-form button[type=submit]');
  await page.waitForFunction(() => window.hplsv.store.scene.map.width === 12);
  assert.equal(await page.evaluate(() => window.hplsv.ui.zones), null, 'the old grid’s zones went with it');
  assert.equal(await page.locator('#results tbody tr').count(), 0, 'and its plans');
  await page.check('#live');
  assert.match(await page.textContent('#scene-notice'), /left .*the goal.* off the map: moved onto it/);
  const { start, goal, map } = await page.evaluate(() => window.hplsv.store.scene);
  for (const p of [start, goal]) assert.ok(p.x < map.width * map.resolution && p.y < map.height * map.resolution, JSON.stringify(p));
  await planAndWait();
  // no zone of the old grid is left: every zone cell is a cell of the new one
  const cells = await page.evaluate(() => (window.hplsv.ui.zones || []).flatMap((z) => z.zone_cells));
  assert.ok(cells.every((k) => k < 12 * 12), `zone cells of the old grid: ${cells.filter((k) => k >= 144)}`);
  for (const [p, r] of Object.entries(await rows())) assert.notEqual(r[0], 'error', `${p} is not refused after the resize: ${r}`);
});

test('the person under the pointer is the one dragged, even on another’s turning handle', async () => {
  await loadPresetAndWait('demo');
  // a queue 0.8 m apart along x: person 0's handle (2.6 radii ahead, facing +x) lies on person 1
  await page.evaluate(() => {
    const s = window.hplsv.store.toJSON();
    s.people = [{ x: 10.5, y: 10.5, yaw: 0 }, { x: 11.3, y: 10.5, yaw: Math.PI }];
    window.hplsv.store.load(s, 'import');
  });
  await page.check('input[name=tool][value=person]');
  const p0 = await screenAt(10.5, 10.5);
  await page.mouse.click(p0.x, p0.y);
  assert.equal(await page.evaluate(() => window.hplsv.ui.selected), 0);
  const handle = await page.evaluate(() => window.hplsv.renderer.handleOf(window.hplsv.store.scene.people[0]));
  const p1 = await screenAt(11.3, 10.5);
  const box = await page.locator('#scene-canvas').boundingBox();
  assert.ok(Math.hypot(box.x + handle.x - p1.x, box.y + handle.y - p1.y) < 12, 'the handle does lie on person 1 here');
  await page.mouse.move(p1.x, p1.y);
  await page.mouse.down();
  await page.mouse.move(p1.x, p1.y + 40, { steps: 4 });
  await page.mouse.up();
  const people = await page.evaluate(() => window.hplsv.store.scene.people);
  assert.equal(people[0].yaw, 0, 'person 0 was not turned');
  assert.ok(people[1].y < 10.0, `person 1 was dragged: ${JSON.stringify(people[1])}`);
});

test('a stored map plans by name, exports by name, and paint makes an edited copy that Undo takes back', async () => {
  await storeNav2Map('tb3_sandbox', 'tb3');
  await page.focus('#stored-map');
  await page.waitForFunction(() => [...document.querySelectorAll('#stored-map option')].some((o) => o.value === 'tb3'));
  const sent = page.waitForRequest((r) => r.url().endsWith('/v1/plan/batch'));
  await page.selectOption('#stored-map', 'tb3');
  const body = (await sent).postDataJSON();
  assert.deepEqual(body.map, { name: 'tb3' }, 'the plan names the map instead of sending 147,456 cells');
  await page.waitForFunction(() => !window.hplsv.ui.planning && document.querySelectorAll('#results tbody tr').length === 4);
  assert.equal((await rows()).oracle[0], 'yes');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export')]);
  const file = path.join(tmp, 'tb3-scene.json');
  await download.saveAs(file);
  const exported = JSON.parse(fs.readFileSync(file, 'utf8'));
  assert.deepEqual(exported.map, { name: 'tb3' });
  // the exported scene imports back on its stored map
  await loadPresetAndWait('demo');
  await page.setInputFiles('#import', file);
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'tb3' && window.hplsv.store.scene.map.width === 384);
  assert.equal(await page.inputValue('#stored-map'), 'tb3');
  // paint: an edited copy, said in words, and the grid is sent from then on
  await page.check('input[name=tool][value=paint]');
  const s = await page.evaluate(() => window.hplsv.store.scene.start);
  const at = await screenAt(s.x + 0.3, s.y + 0.3);
  const painted = page.waitForRequest((r) => r.url().endsWith('/v1/plan/batch'));
  await page.mouse.click(at.x, at.y);
  const edited = (await painted).postDataJSON();
  assert.equal(edited.map.width, 384);
  assert.equal(edited.map.data.length, 384 * 384);
  assert.match(await page.textContent('#scene-notice'), /edited copy of the stored map tb3/);
  assert.equal(await page.inputValue('#stored-map'), '');
  await page.keyboard.press('Control+z');
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'tb3');
  assert.equal(await page.inputValue('#stored-map'), 'tb3');
  assert.ok(await page.isHidden('#scene-notice'), 'back on the stored map, the notice of the copy is gone');
  await page.check('input[name=tool][value=look]');
});

test('a map_server YAML and PGM picked together are stored and planned on', async () => {
  const dir = path.join(root, 'examples', 'maps', 'nav2');
  await page.setInputFiles('#import', [path.join(dir, 'depot.yaml'), path.join(dir, 'depot.pgm')]);
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'depot', null, { timeout: 20000 });
  const maps = await page.evaluate(() => fetch('/v1/maps').then((r) => r.json()));
  assert.ok(maps.maps.some((m) => m.name === 'depot'), 'the map is in the store');
  await planAndWait();
  assert.equal((await rows()).oracle[0], 'yes');
  // one file alone is refused in words, and nothing changes
  await page.setInputFiles('#import', path.join(dir, 'depot.pgm'));
  await page.waitForSelector('#scene-error:not([hidden])');
  assert.match(await page.textContent('#scene-error'), /pick its YAML and its image/);
  assert.equal(await page.evaluate(() => window.hplsv.store.scene.mapName), 'depot');
});

/** On the depot map at Fit zoom with people along its edges and corners: the start, the goal
 * and every person are under the pointer's reach (the map, not a control, is the topmost
 * element there), and a click there reaches the map. */
async function nothingSwallowsClicksOnDepot() {
  // choosing the map it shows already would load it again, over the people set below
  if ((await page.evaluate(() => window.hplsv.store.scene.mapName)) !== 'depot') await page.selectOption('#stored-map', 'depot');
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'depot' && !window.hplsv.ui.planning);
  // people along the map's edges and corners, where the old overlays sat
  await page.evaluate(() => {
    const { store } = window.hplsv;
    const m = store.map;
    const w = m.width * m.resolution;
    const h = m.height * m.resolution;
    const o = m.origin;
    const s = store.toJSON();
    s.people = [];
    for (const [fx, fy] of [[0.03, 0.97], [0.97, 0.97], [0.03, 0.03], [0.97, 0.03], [0.5, 0.97], [0.5, 0.03]]) {
      s.people.push({ x: o.x + fx * w, y: o.y + fy * h, yaw: 0 });
    }
    store.load({ ...s, map: store.map }, 'import', 'depot');
  });
  await page.click('#zoom-fit');
  const targets = await page.evaluate(() => {
    const { store } = window.hplsv;
    const sc = store.scene;
    return [sc.start, sc.goal, ...sc.people].map((p) => ({ x: p.x, y: p.y }));
  });
  assert.equal(targets.length, 8);
  let hits = 0;
  for (const t of targets) {
    const at = await screenAt(t.x, t.y);
    const top = await page.evaluate(([x, y]) => document.elementFromPoint(x, y)?.id, [at.x, at.y]);
    assert.equal(top, 'scene-canvas', `at ${JSON.stringify(t)} the pointer lands on the map, not on ${top}`);
    hits++;
  }
  assert.equal(hits, targets.length);
  // and a click there does reach the map: the Start tool moves the start onto the first person
  await page.check('input[name=tool][value=start]');
  const first = await screenAt(targets[2].x, targets[2].y);
  await page.mouse.click(first.x, first.y);
  await page.waitForFunction(([x, y]) => Math.hypot(window.hplsv.store.scene.start.x - x, window.hplsv.store.scene.start.y - y) < 0.2, [targets[2].x, targets[2].y]);
  await page.check('input[name=tool][value=look]');
}

test('on a server with an admin token, a map upload says the token is needed, and with it stores and plans', async () => {
  const token = 'browser-test-token-0123456789';
  const other = await spawnServer(['--admin-token', token]);
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await ctx.newPage();
  try {
    await p.goto(other.base);
    await p.waitForFunction(() => window.hplsv && window.hplsv.store.scene);
    const dir = path.join(root, 'examples', 'maps', 'nav2');
    const files = [path.join(dir, 'tb3_sandbox.yaml'), path.join(dir, 'tb3_sandbox.pgm')];
    await p.setInputFiles('#import', files);
    await p.waitForSelector('#scene-error:not([hidden])');
    const refused = await p.textContent('#scene-error');
    assert.match(refused, /^Cannot store the map tb3_sandbox: 401 .*enter the server’s admin token under Admin token/, refused);
    assert.equal(await p.evaluate(() => fetch('/v1/maps').then((r) => r.json()).then((l) => l.maps.length)), 0, 'nothing was stored');
    // the token, entered once for the tab, goes with the writes
    await p.click('#access summary');
    await p.fill('#admin-token', token);
    await p.press('#admin-token', 'Enter');
    await p.setInputFiles('#import', files);
    await p.waitForFunction(() => window.hplsv.store.scene.mapName === 'tb3_sandbox', null, { timeout: 20000 });
    await p.waitForFunction(() => !window.hplsv.ui.planning && document.querySelectorAll('#results tbody tr').length === 4);
    assert.equal(await p.evaluate(() => fetch('/v1/maps').then((r) => r.json()).then((l) => l.maps.map((m) => m.name).join())), 'tb3_sandbox');
    // a wrong token is said to be wrong
    await p.fill('#admin-token', 'not-the-token-0123456789');
    await p.press('#admin-token', 'Enter');
    await p.setInputFiles('#import', files);
    await p.waitForFunction(() => /not this server’s/.test(document.getElementById('scene-error').textContent));
    // Forget: the tab sends no token again
    await p.click('#admin-token-forget');
    assert.equal(await p.evaluate(() => sessionStorage.getItem('hplsv-admin-token')), null);
    // deleting the stored map is a write too: refused without the token, the map still there
    p.on('dialog', (d) => d.accept());
    await p.click('button[aria-label="Delete the stored map tb3_sandbox"]');
    await p.waitForFunction(() => /^Cannot|401/.test(document.getElementById('scene-error').textContent) && !document.getElementById('scene-error').hidden);
    assert.match(await p.textContent('#scene-error'), /admin token/);
    assert.equal(await p.evaluate(() => fetch('/v1/maps').then((r) => r.json()).then((l) => l.maps.length)), 1, 'still stored');
    // with it: gone from the server and the gallery; the scene on it keeps its grid and plans
    await p.fill('#admin-token', token);
    await p.press('#admin-token', 'Enter');
    await p.click('button[aria-label="Delete the stored map tb3_sandbox"]');
    await p.waitForFunction(() => !document.querySelector('button[aria-label="Delete the stored map tb3_sandbox"]'));
    assert.equal(await p.evaluate(() => fetch('/v1/maps').then((r) => r.json()).then((l) => l.maps.length)), 0, 'deleted');
    assert.match(await p.textContent('#scene-notice'), /Deleted the stored map tb3_sandbox\. The scene keeps its grid\./);
    assert.equal(await p.evaluate(() => window.hplsv.store.scene.mapName), null);
    const seq = await p.evaluate(() => window.hplsv.ui.planSeq);
    await p.click('#plan');
    await p.waitForFunction((seq) => window.hplsv.ui.planSeq > seq && !window.hplsv.ui.planning, seq);
    assert.equal(await p.evaluate(() => window.hplsv.ui.plans.oracle.found), true, 'the scene plans on its own grid');
  } finally {
    await ctx.close();
    other.proc.kill('SIGTERM');
    fs.rmSync(other.dir, { recursive: true, force: true });
  }
});

test('nothing over the depot map swallows a click on the start, the goal or a person at Fit zoom', async () => {
  await loadPresetAndWait('demo');
  await nothingSwallowsClicksOnDepot();
});

/** The page's layout at the viewport it has now, on the scene it shows: the view (bar,
 * messages, map, readout, legend, hint) wholly on screen, the map's share of the screen, the
 * plans' table beside the map with all its columns in its width. */
async function layoutFacts() {
  return page.evaluate(() => {
    const r = (sel) => document.querySelector(sel).getBoundingClientRect();
    const canvas = r('#scene-canvas');
    const view = r('.view');
    const table = r('#results');
    const box = document.querySelector('.results-panel .table-box');
    const vw = window.innerWidth;
    const vh = window.innerHeight;
    return {
      share: (canvas.width * canvas.height) / (vw * vh),
      canvas: [Math.round(canvas.width), Math.round(canvas.height)],
      viewBottom: view.bottom,
      vh,
      vw,
      tableBeside: table.left >= canvas.right && table.right <= vw && table.top < vh && table.bottom <= vh,
      tableOverflow: box.scrollWidth - box.clientWidth,
      columns: document.querySelectorAll('#results thead th').length,
    };
  });
}

test('at 1280×800 and 1920×1080 the map takes its column, the whole view is on screen and the plans sit beside it', async () => {
  await loadPresetAndWait('demo');
  await page.selectOption('#stored-map', 'depot');
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'depot' && !window.hplsv.ui.planning);
  const sizes = [[1280, 800], [1920, 1080]];
  for (const [w, h] of sizes) {
    await resizeTo(w, h);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.click('#zoom-fit');
    await planAndWait();
    const f = await layoutFacts();
    console.log(`layout ${w}×${h} on depot: map ${f.canvas.join('×')} px, ${(100 * f.share).toFixed(0)} % of the screen`);
    assert.ok(f.share >= 0.3, `${w}×${h}: the map takes ${(100 * f.share).toFixed(0)} % of the screen`);
    assert.ok(f.viewBottom <= f.vh + 1, `${w}×${h}: the view ends at ${f.viewBottom} px, within the ${f.vh} px screen`);
    assert.ok(f.tableBeside, `${w}×${h}: the plans' table is beside the map and on screen`);
    assert.equal(f.columns, 7);
    assert.ok(f.tableOverflow <= 1, `${w}×${h}: all seven columns in the table's width (${f.tableOverflow} px over)`);
    assert.equal((await rows()).oracle[0], 'yes');
    await shot(`11-layout-${w}x${h}`);
  }
  // and at 1920×1080 nothing over the map swallows a click either
  await nothingSwallowsClicksOnDepot();
  await resizeTo(1280, 800);
  await page.evaluate(() => window.scrollTo(0, 0));
});

test('a search stopped by a limit says which, with the limit the page set', async () => {
  await loadPresetAndWait('demo');
  await page.fill('#max-expansions', '10');
  await planAndWait();
  const r = await rows();
  for (const p of ['astar', 'oracle']) {
    assert.equal(r[p][0], 'no (expansion limit: 10 states)', `${p}: ${r[p]}`);
    assert.equal(r[p][2], '–', 'no path: no violations to count');
    assert.equal(r[p][3], '–', 'no path: no cost');
  }
  assert.equal(await page.$eval('#max-expansions', (e) => e.max), '50000000', 'the field has the schema’s bound');
  await page.fill('#max-expansions', '');
  await planAndWait();
  assert.equal((await rows()).oracle[0], 'yes');
});

test('the goal is set from the keyboard: a cell cursor moved by arrows, Enter', async () => {
  await loadPresetAndWait('demo');
  await page.focus('#scene-canvas');
  await page.keyboard.press('g');
  assert.ok(await page.isChecked('input[name=tool][value=goal]'));
  // the cursor starts on what the tool moves: the goal's own cell (it started on the start's,
  // so → then Enter put the goal next to the start)
  const before = await page.evaluate(() => window.hplsv.store.scene.goal);
  for (let k = 0; k < 3; k++) await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('Enter');
  const goal = await page.evaluate(() => window.hplsv.store.scene.goal);
  // three right, one up from the goal's cell, at the cell's centre
  const res = await page.evaluate(() => window.hplsv.store.scene.map.resolution);
  assert.ok(Math.abs(goal.x - (Math.floor(before.x / res) + 3.5) * res) < 1e-9, JSON.stringify(goal));
  assert.ok(Math.abs(goal.y - (Math.floor(before.y / res) + 1.5) * res) < 1e-9, JSON.stringify(goal));
  // N selects people in turn; the Pan tool's arrows pan
  await page.keyboard.press('n');
  assert.equal(await page.evaluate(() => window.hplsv.ui.selected), 0);
  await page.keyboard.press('n');
  assert.equal(await page.evaluate(() => window.hplsv.ui.selected), 1);
  await page.keyboard.press('Escape');
  await page.keyboard.press('+');
  await page.keyboard.press('v');
  const ox = await page.evaluate(() => window.hplsv.renderer.ox);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.evaluate(() => window.hplsv.renderer.ox), ox + 40);
  await page.keyboard.press('0');
  await page.check('input[name=tool][value=look]');
});

test('the goal’s heading by a drag or its field, the measuring tool, and the shortcut sheet (?)', async () => {
  await loadPresetAndWait('demo');
  await page.check('input[name=tool][value=goal]');
  const g0 = await page.evaluate(() => window.hplsv.store.scene.goal);
  // RViz's 2D Goal Pose: press where the goal goes, drag the way it faces
  const at = await screenAt(g0.x, g0.y);
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.move(at.x, at.y - 20, { steps: 3 });
  await page.mouse.move(at.x, at.y - 60, { steps: 3 });
  await page.mouse.up();
  let g = await page.evaluate(() => window.hplsv.store.scene.goal);
  assert.ok(Math.abs(g.yaw - Math.PI / 2) < 0.02, `dragged up: facing +y, ${JSON.stringify(g)}`);
  assert.equal(await page.inputValue('#goal-yaw'), '90');
  await planAndWait();
  const last = await page.evaluate(() => window.hplsv.ui.plans.oracle.path.at(-1));
  assert.ok(Math.abs(Math.atan2(Math.sin(last.yaw - Math.PI / 2), Math.cos(last.yaw - Math.PI / 2))) < 1e-6, `the plan ends facing it: ${JSON.stringify(last)}`);
  // the field: degrees, or empty for any heading
  await page.fill('#goal-yaw', '180');
  await page.dispatchEvent('#goal-yaw', 'change');
  g = await page.evaluate(() => window.hplsv.store.scene.goal);
  assert.ok(Math.abs(g.yaw - Math.PI) < 1e-9);
  await page.fill('#goal-yaw', '');
  await page.dispatchEvent('#goal-yaw', 'change');
  g = await page.evaluate(() => window.hplsv.store.scene.goal);
  assert.equal(g.yaw, undefined, 'any heading: no yaw sent');
  assert.equal((await page.evaluate(() => JSON.parse(window.hplsv.store.requestText({})).goal)).yaw, undefined);

  // measuring: a drag's distance in metres; it edits nothing and plans nothing
  await page.keyboard.press('Escape');
  await page.focus('#scene-canvas');
  await page.keyboard.press('r');
  assert.ok(await page.isChecked('input[name=tool][value=measure]'));
  const before = await page.evaluate(() => ({ seq: window.hplsv.ui.planSeq, undo: document.getElementById('undo').disabled, scene: JSON.stringify(window.hplsv.store.scene) }));
  const a = { x: 5, y: 5 };
  const b = { x: 8, y: 9 };
  const pa = await screenAt(a.x, a.y);
  const pb = await screenAt(b.x, b.y);
  await page.mouse.move(pa.x, pa.y);
  await page.mouse.down();
  await page.mouse.move(pb.x, pb.y, { steps: 5 });
  await page.mouse.up();
  const m = await page.evaluate(() => ({ ...window.hplsv.ui.measured, scale: window.hplsv.renderer.scale }));
  // to a pixel at this zoom: 5 m (3, 4)
  assert.ok(Math.abs(m.distance - 5) <= 2 / m.scale, JSON.stringify(m));
  assert.ok(Math.abs(m.bearing - (Math.atan2(4, 3) * 180) / Math.PI) < 1, JSON.stringify(m));
  assert.match(await page.textContent('#readout'), /^measured: 5\.0\d\d m|^measured: 4\.9\d\d m/);
  await shot('13-measure');
  const after = await page.evaluate(() => ({ seq: window.hplsv.ui.planSeq, undo: document.getElementById('undo').disabled, scene: JSON.stringify(window.hplsv.store.scene) }));
  assert.deepEqual(after, before, 'measuring changed nothing');
  // by the keyboard: Enter at one end, three cells right, Enter at the other
  await page.keyboard.press('Enter');
  for (let k = 0; k < 3; k++) await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Enter');
  const res = await page.evaluate(() => window.hplsv.store.map.resolution);
  assert.ok(Math.abs((await page.evaluate(() => window.hplsv.ui.measured.distance)) - 3 * res) < 1e-9);

  // ?: every key the page answers to, tools included; Esc closes it, and no key acts meanwhile
  await page.keyboard.press('?');
  await page.waitForSelector('#shortcuts[open]');
  const sheet = await page.$$eval('#shortcuts-body tr', (trs) => trs.map((tr) => [tr.querySelector('th').textContent, tr.querySelector('td').textContent]));
  const tools = await page.$$eval('input[name=tool]', (rs) => rs.map((r) => r.value));
  assert.ok(sheet.length >= tools.length + 8, `${sheet.length} rows`);
  for (const [key, what] of [['L', 'the Look tool'], ['R', 'the Measure tool'], ['G', 'the Goal tool'], ['?', 'this sheet'], ['\\', 'hide or show the side column']]) {
    assert.ok(sheet.some(([k, w]) => k === key && w === what), `${key}: ${what} in ${JSON.stringify(sheet)}`);
  }
  // one row a tool: each radio of the bar has its key
  assert.equal(sheet.filter(([, w]) => / tool$/.test(w)).length, tools.length);
  await page.keyboard.press('g');
  assert.ok(await page.isChecked('input[name=tool][value=measure]'), 'the sheet took the key, not the map');
  await shot('14-shortcuts');
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => !document.getElementById('shortcuts').open);
  // the header's button opens it too
  await page.click('#show-shortcuts');
  await page.waitForSelector('#shortcuts[open]');
  await page.click('#shortcuts button[type=submit]');
  await page.waitForFunction(() => !document.getElementById('shortcuts').open);
  await page.check('input[name=tool][value=look]');
});

test('a reload during training finds the job again: its progress and Cancel come back', async () => {
  const started = await page.evaluate(() =>
    fetch('/v1/train', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ scenario: 'queue', seed: 9, config: { steps: 2000000 } }) }).then((r) => r.json()));
  assert.equal(started.state, 'running');
  await page.reload();
  const t0 = Date.now();
  await page.waitForFunction((id) => document.getElementById('train-status').textContent.includes(id), started.id);
  const ms = Date.now() - t0;
  assert.ok(await page.isEnabled('#train-cancel'), 'Cancel is offered');
  await page.waitForSelector('body[data-ready=true]');
  console.log(`# reattached to ${started.id} ${ms} ms after the reload began`);
  // one job at a time: Start waits for this one
  assert.ok(await page.isDisabled('#train-start'));
  await page.click('#train-cancel');
  await page.waitForSelector('#train-status:has-text("cancelled")', { timeout: 30000 });
});

test('edits on stored maps of 200², 800² and Nav2’s depot re-plan by name (times and long tasks logged)', async () => {
  // a room with a wall across it (a door in the middle), as map_server PGM + YAML
  const room = (n) => {
    const px = Buffer.alloc(n * n, 254);
    for (let y = 0; y < n; y++) if (Math.abs(y - n / 2) > n / 10) px[y * n + Math.floor(n / 2)] = 0;
    return Buffer.concat([Buffer.from(`P5\n${n} ${n}\n255\n`), px]);
  };
  for (const n of [200, 800]) {
    const form = new FormData();
    form.append('yaml', new Blob([`image: room${n}.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n`]), `room${n}.yaml`);
    form.append('image', new Blob([room(n)]), `room${n}.pgm`);
    const put = await fetch(`${base}/v1/maps/room${n}`, { method: 'PUT', body: form });
    assert.ok(put.status === 201 || put.status === 200, `room${n}: ${put.status}`);
  }
  await storeNav2Map('depot', 'depot');
  await storeNav2Map('warehouse', 'warehouse');
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((l) => window.longTasks.push(...l.getEntries().map((e) => e.duration))).observe({ type: 'longtask' });
  });
  const names = ['room200', 'room800', 'depot', 'warehouse'];
  await page.focus('#stored-map');
  await page.waitForFunction((names) => names.every((n) => [...document.querySelectorAll('#stored-map option')].some((o) => o.value === n)), names);
  let measured = 0;
  // and the 800² room as an inline grid (an edited copy): every request carries 640,000 cells
  for (const name of [...names, 'room800 inline']) {
    const inline = name.endsWith(' inline');
    const stored = inline ? name.split(' ')[0] : name;
    if (inline) await loadPresetAndWait('demo');
    // the first load: the map picked, its grid fetched and drawn, all four planners' table
    const picked = Date.now();
    await page.selectOption('#stored-map', stored);
    await page.waitForFunction((name) => window.hplsv.store.scene.mapName === name && !window.hplsv.ui.planning && Object.keys(window.hplsv.ui.plans).length === 4, stored, { timeout: 60000 });
    if (!inline) console.log(`first load of ${name}: picked → the four planners' table in ${Date.now() - picked} ms`);
    if (inline) {
      await page.evaluate(() => {
        const { store } = window.hplsv;
        store.load({ ...store.toJSON(), map: store.map }, 'import');
      });
      await page.waitForFunction(() => !window.hplsv.store.scene.mapName && !window.hplsv.ui.planning && Object.keys(window.hplsv.ui.plans).length === 4, null, { timeout: 60000 });
    }
    const what = `${name} (${await mapWords()})`;
    await page.evaluate(() => (window.longTasks = []));
    const times = await timeEdits(async () => {
      // every request on a stored map named it: none carried the grid
      assert.equal(await page.evaluate(() => window.hplsv.store.toJSON().map.name), inline ? undefined : name);
    });
    const found = await page.evaluate(() => Object.entries(window.hplsv.ui.plans).map(([p, r]) => `${p} ${r.found ? 'found' : r.reason} ${r.timing_ms.toFixed(0)} ms`).join(', '));
    const longest = await page.evaluate(() => Math.max(0, ...window.longTasks));
    console.log(`edit → redrawn paths on ${what}: median ${times[5].toFixed(1)} ms, max ${times.at(-1).toFixed(1)} ms over 11 edits (${found}); longest main-thread task ${longest.toFixed(0)} ms`);
    if (name === 'warehouse') {
      // a person dragged across the 1.7M-cell map, re-planning all the way
      const at = await page.evaluate(() => {
        const { store } = window.hplsv;
        const s = store.scene.start;
        const g = store.scene.goal;
        return store.addPerson((s.x + g.x) / 2, (s.y + g.y) / 2, 0);
      });
      await page.check('input[name=tool][value=person]');
      const q = await page.evaluate((k) => window.hplsv.store.scene.people[k], at);
      const p0 = await screenAt(q.x, q.y);
      await page.evaluate(() => (window.longTasks = []));
      const n0 = await page.evaluate(() => window.hplsv.ui.timings.length);
      await page.mouse.move(p0.x, p0.y);
      await page.mouse.down();
      for (let k = 1; k <= 20; k++) await page.mouse.move(p0.x + 3 * k, p0.y + k);
      await page.mouse.up();
      await page.waitForFunction(() => !window.hplsv.ui.planning, null, { timeout: 60000 });
      const drag = await page.evaluate((n0) => ({ longest: Math.max(0, ...window.longTasks), tasks: window.longTasks.length, plans: window.hplsv.ui.timings.length - n0 }), n0);
      assert.ok(drag.plans >= 1, 'the drag re-planned');
      console.log(`dragging a person on ${what}: ${drag.plans} plans redrawn during 20 moves; ${drag.tasks} main-thread tasks over 50 ms, the longest ${drag.longest.toFixed(0)} ms`);
      await page.check('input[name=tool][value=look]');
    }
    measured++;
  }
  assert.equal(measured, names.length + 1);
  await loadPresetAndWait('demo');
});

test('dragging one of a queue of 5 on the warehouse: each planner is drawn as it answers, and all of them for the scene the drag ends on', async () => {
  // (the warehouse is stored by the test before this one)
  await page.selectOption('#stored-map', 'warehouse');
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'warehouse' && !window.hplsv.ui.planning && Object.keys(window.hplsv.ui.plans).length === 4, null, { timeout: 60000 });
  // a queue of five facing a counter just beyond the goal, as the issue's scene
  const first = await page.evaluate(() => {
    const { store } = window.hplsv;
    const g = store.scene.goal;
    const k0 = store.scene.people.length;
    for (let k = 0; k < 5; k++) store.addPerson(g.x + 0.6 + 0.6 * k, g.y, Math.PI);
    return k0 + 2;
  });
  await planAndWait();
  await page.check('input[name=tool][value=person]');
  const q = await page.evaluate((k) => window.hplsv.store.scene.people[k], first);
  const p0 = await screenAt(q.x, q.y);
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((l) => window.longTasks.push(...l.getEntries().map((e) => e.duration))).observe({ type: 'longtask' });
  });
  await page.mouse.move(p0.x, p0.y);
  await page.mouse.down();
  const astar = [];
  let aheadOfHplsv = 0;
  // 20 paced steps: each waits (on the event) for astar's path of that step's scene
  for (let k = 1; k <= 20; k++) {
    const before = await page.evaluate(() => window.hplsv.ui.planSeq);
    await page.mouse.move(p0.x + 2 * k, p0.y + (k % 2));
    await page.waitForFunction((before) => (window.hplsv.ui.landedSeq.astar || 0) > before, before, { timeout: 60000 });
    const step = await page.evaluate(() => ({ ms: window.hplsv.ui.answeredAt.astar, hplsvPending: window.hplsv.ui.pending.has('hplsv') }));
    astar.push(step.ms);
    if (step.hplsvPending) aheadOfHplsv++;
  }
  await page.mouse.up();
  // after the drag, every planner's plan of the last scene is drawn
  await page.waitForFunction(() => {
    const ui = window.hplsv.ui;
    return !ui.planning && ui.pending.size === 0 && ['astar', 'proxemic', 'oracle', 'hplsv'].every((p) => ui.landedSeq[p] === ui.planSeq && ui.plans[p]);
  }, null, { timeout: 60000 });
  assert.equal(astar.length, 20);
  astar.sort((a, b) => a - b);
  const tasks = await page.evaluate(() => window.longTasks);
  // what a frame of the drag costs to draw, with the zones and without (20 redraws each)
  const frame = await page.evaluate(() => {
    const { redraw } = window.hplsv;
    const zone = document.getElementById('show-zone');
    const time = () => {
      const t0 = performance.now();
      for (let k = 0; k < 20; k++) redraw();
      return (performance.now() - t0) / 20;
    };
    const was = zone.checked;
    zone.checked = true;
    const withZones = time();
    zone.checked = false;
    const without = time();
    zone.checked = was;
    const cells = (window.hplsv.ui.zones || []).reduce((n, z) => n + z.zone_cells.length, 0);
    return { withZones, without, cells };
  });
  assert.ok(frame.cells > 0, 'the queue has a zone to draw');
  console.log(`warehouse redraw: ${frame.withZones.toFixed(1)} ms with the zones (${frame.cells} cells), ${frame.without.toFixed(1)} ms without`);
  console.log(`warehouse, queue of 5, dragging one: astar's path redrawn median ${astar[10].toFixed(0)} ms after a pointer step (max ${astar.at(-1).toFixed(0)} ms, 20 paced steps); astar drawn while hplsv still searched on ${aheadOfHplsv} of 20 steps; ${tasks.length} main-thread tasks over 50 ms (longest ${Math.max(0, ...tasks).toFixed(0)} ms)`);
  await page.check('input[name=tool][value=look]');
  await loadPresetAndWait('demo');
});

/** How the map sits in the view: the canvas against the view's inner width, the fitted map
 * against the canvas, and what of the page's main controls is on screen. */
async function mapFacts() {
  return page.evaluate(() => {
    const { renderer, store } = window.hplsv;
    const r = (sel) => document.querySelector(sel).getBoundingClientRect();
    const onScreen = (sel) => {
      const b = r(sel);
      return b.width > 0 && b.top >= 0 && b.left >= 0 && b.bottom <= window.innerHeight && b.right <= window.innerWidth;
    };
    const view = document.querySelector('.view');
    const st = getComputedStyle(view);
    const inner = view.clientWidth - parseFloat(st.paddingLeft) - parseFloat(st.paddingRight);
    const c = r('#scene-canvas');
    const m = store.map;
    const a = renderer.toCanvas(m.origin.x, m.origin.y);
    const b = renderer.toCanvas(m.origin.x + m.width * m.resolution, m.origin.y + m.height * m.resolution);
    return {
      canvas: [Math.round(c.width), Math.round(c.height)],
      inner: Math.round(inner),
      map: { left: a.x, right: b.x, top: b.y, bottom: a.y },
      fill: Math.max((b.x - a.x) / (c.width - 2 * renderer.pad), (a.y - b.y) / (c.height - 2 * renderer.pad)),
      viewBottom: r('.view').bottom,
      side: Math.round(r('#panels').width),
      panelsShown: getComputedStyle(document.getElementById('panels')).display !== 'none',
      actions: ['#plan', '#live', '#show-cost', '#cost-planner', '#zoom-fit', '#tools'].filter((s) => !onScreen(s)),
      preset: Math.round(r('#preset').width),
      pageHeight: document.documentElement.scrollHeight,
      sideScrolls: (() => {
        const p = document.getElementById('panels');
        return p.scrollHeight > p.clientHeight + 1 && getComputedStyle(p).overflowY === 'auto';
      })(),
      vh: window.innerHeight,
      refits: window.hplsv.ui.refits,
    };
  });
}

test('on the warehouse the map takes the view’s width and fills it at Fit; zoom uses the whole canvas; the side column resizes, hides and scrolls on its own', async () => {
  // (the warehouse is stored by an earlier test)
  await page.selectOption('#stored-map', 'warehouse');
  await page.waitForFunction(() => window.hplsv.store.scene.mapName === 'warehouse' && !window.hplsv.ui.planning, null, { timeout: 60000 });
  for (const [w, h] of [[1280, 800], [1920, 1080]]) {
    await resizeTo(w, h);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.click('#zoom-fit');
    const f = await mapFacts();
    console.log(`layout ${w}×${h} on the warehouse: canvas ${f.canvas.join('×')} px in a ${f.inner} px view, the map fills ${(100 * f.fill).toFixed(0)} % of it at Fit, side column ${f.side} px`);
    // the canvas is the view's width, not a strip of the map's shape (was 322 of 886 px)
    assert.ok(f.canvas[0] >= f.inner - 1, `${w}×${h}: canvas ${f.canvas[0]} px of the view's ${f.inner}`);
    assert.ok(f.fill >= 0.99, `${w}×${h}: the map fills ${(100 * f.fill).toFixed(1)} % of the canvas in its tighter direction`);
    assert.ok(f.viewBottom <= f.vh + 1, `${w}×${h}: the view ends on screen (${f.viewBottom} of ${f.vh})`);
    assert.deepEqual(f.actions, [], `${w}×${h}: the plan's actions are on screen`);
    assert.ok(f.preset >= 120, `${w}×${h}: the preset picker is ${f.preset} px wide, its name readable`);
    // the page is the screen: the side column scrolls inside it, the page itself does not
    assert.ok(f.pageHeight <= f.vh + 1 && f.sideScrolls, `${w}×${h}: the page is ${f.pageHeight} px for a ${f.vh} px screen; the column scrolls on its own: ${f.sideScrolls}`);
    // Train and the model: one click on the column's table of contents, the page itself unmoved
    await page.click('.panel-nav a[href="#train-h"]');
    await page.waitForFunction(() => {
      const b = document.getElementById('train-start').getBoundingClientRect();
      return b.top >= 0 && b.bottom <= window.innerHeight;
    });
    assert.ok(await page.locator('#zoom-fit').isVisible());
    const still = await mapFacts();
    assert.deepEqual(still.actions, [], `${w}×${h}: with Train in view, the map's actions still are`);
    await page.click('.panel-nav a[href="#results-h"]');
  }
  // zoomed in, the map covers the canvas's whole width (the old canvas kept a zoom in its strip)
  await resizeTo(1280, 800);
  await page.click('#zoom-fit');
  for (let k = 0; k < 8; k++) await page.click('#zoom-in');
  let f = await mapFacts();
  assert.ok(f.map.left <= 8 && f.map.right >= f.canvas[0] - 8, `zoomed, the map spans the canvas: ${JSON.stringify(f.map)} in ${f.canvas}`);
  await page.click('#zoom-fit');

  // the splitter: arrows widen the column by 20 px a press, and the map refits to what is left
  const before = await mapFacts();
  await page.focus('#splitter');
  for (let k = 0; k < 5; k++) await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((n) => window.hplsv.ui.refits > n, before.refits);
  f = await mapFacts();
  assert.ok(Math.abs(f.side - before.side - 100) <= 2, `five presses: the column ${before.side} → ${f.side} px`);
  assert.ok(f.canvas[0] <= before.canvas[0] - 90 && f.canvas[0] >= f.inner - 1, `the map narrowed with it: ${before.canvas[0]} → ${f.canvas[0]} px (view ${f.inner})`);
  assert.equal(await page.getAttribute('#splitter', 'aria-valuenow'), String(f.side));
  assert.equal(await page.evaluate(() => localStorage.getItem('hplsv.sideWidth')), String(f.side), 'kept for the next visit');
  // dragged with the pointer: the column's edge follows it
  const sp = await page.locator('#splitter').boundingBox();
  await page.mouse.move(sp.x + sp.width / 2, sp.y + 100);
  await page.mouse.down();
  await page.mouse.move(sp.x + sp.width / 2 + 60, sp.y + 100, { steps: 4 });
  await page.mouse.up();
  await page.waitForFunction((w) => Math.abs(document.getElementById('panels').getBoundingClientRect().width - (w - 60)) <= 2, f.side);
  // a double-click puts it back to its default
  await page.dblclick('#splitter');
  await page.waitForFunction((w) => Math.abs(document.getElementById('panels').getBoundingClientRect().width - w) <= 2, before.side);
  assert.equal(await page.evaluate(() => localStorage.getItem('hplsv.sideWidth')), null);

  // hidden, the map takes the page's width; the button (or \) brings the column back
  await page.click('#toggle-panels');
  await page.waitForFunction(() => document.getElementById('scene-canvas').getBoundingClientRect().width >= document.querySelector('main').clientWidth - 60);
  f = await mapFacts();
  assert.equal(f.panelsShown, false);
  assert.equal(await page.getAttribute('#toggle-panels', 'aria-expanded'), 'false');
  const mainW = await page.evaluate(() => document.querySelector('main').clientWidth);
  assert.ok(f.canvas[0] >= mainW - 60, `panels hidden: canvas ${f.canvas[0]} px of the page's ${mainW}`);
  assert.ok(f.fill >= 0.99);
  await shot('11-warehouse-panels-hidden');
  await page.focus('#scene-canvas');
  await page.keyboard.press('\\');
  await page.waitForFunction(() => getComputedStyle(document.getElementById('panels')).display !== 'none');
  assert.equal(await page.getAttribute('#toggle-panels', 'aria-expanded'), 'true');

  // a phone: one column, the map the view's width and most of the screen's height
  await resizeTo(390, 844);
  await page.click('#zoom-fit');
  f = await mapFacts();
  assert.ok(f.canvas[0] >= f.inner - 1, `phone: canvas ${f.canvas[0]} of ${f.inner} px`);
  assert.ok(f.fill >= 0.99 && f.canvas[1] >= 0.5 * f.vh, `phone: the warehouse at ${f.canvas.join('×')} px`);
  assert.equal(await page.locator('#splitter').isVisible(), false, 'no splitter in one column');
  await shot('11-warehouse-phone');
  await resizeTo(1280, 800);
  await page.evaluate(() => window.scrollTo(0, 0));
  await loadPresetAndWait('demo');
});

test('the cost-layer filter draws that layer’s own cost, and says when a planner has none', async () => {
  await loadPresetAndWait('lobby');
  await page.selectOption('#cost-planner', 'oracle');
  const costPlan = page.waitForResponse((res) => res.url().endsWith('/v1/plan/batch') && res.request().postDataJSON().plans.some((o) => o.include_cost_map === true));
  await page.check('#show-cost');
  await costPlan;
  await page.waitForFunction(() => window.hplsv.ui.costMap && !window.hplsv.ui.planning);
  const picture = () => page.evaluate(() => {
    const c = document.getElementById('scene-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let k = 0; k < d.length; k += 4) h = (h * 31 + d[k] + 7 * d[k + 1] + 13 * d[k + 2]) % 1000000007;
    return h;
  });
  const all = await picture();
  const layers = await page.$$eval('#cost-layer option', (os) => os.map((o) => o.value).filter(Boolean));
  assert.ok(layers.length >= 3, `${layers}`);
  const seen = new Set([all]);
  for (const layer of layers) {
    await page.selectOption('#cost-layer', layer);
    // the data drawn is that layer's own cost map, as the API sent it
    const same = await page.evaluate((layer) => {
      const r = window.hplsv.ui.plans.oracle;
      const l = r.layers.find((x) => x.scenario === layer);
      return JSON.stringify(window.hplsv.ui.costMap.data) === JSON.stringify(l.cost_map) && window.hplsv.ui.costMap.layer === layer;
    }, layer);
    assert.ok(same, `${layer}: the layer's own costs are drawn`);
    assert.match(await page.textContent('#cost-legend-planner'), new RegExp(`the ${layer} layer only`));
    seen.add(await picture());
  }
  assert.equal(seen.size, layers.length + 1, 'every layer draws a picture of its own, none the whole map’s');
  // proxemic prices people, not layers: it says so rather than passing the whole off as a layer
  await page.selectOption('#cost-planner', 'proxemic');
  await page.waitForFunction(() => window.hplsv.ui.costMapPlanner === 'proxemic' && window.hplsv.ui.costMap && !window.hplsv.ui.planning);
  const text = await page.textContent('#cost-legend-planner');
  if (!(await page.evaluate(() => window.hplsv.ui.costMap.layer))) assert.match(text, /prices no layer apart/);
  await page.selectOption('#cost-layer', '');
  await page.selectOption('#cost-planner', 'hplsv');
  await page.uncheck('#show-cost');
});

test('every control is a touch target of at least 24 × 24 px, at 1280×800 and on a phone', async () => {
  const small = (p) => p.evaluate(() => {
    const out = [];
    const ids = [];
    let n = 0;
    for (const e of document.querySelectorAll('button, select, input, .button, a[href]')) {
      // a radio or checkbox is hit through its label; a hidden file input through its button
      const target = (e.type === 'radio' || e.type === 'checkbox') && e.closest('label') ? e.closest('label') : e;
      const r = target.getBoundingClientRect();
      const st = getComputedStyle(e);
      if (e.classList.contains('sr') || st.visibility === 'hidden' || st.display === 'none' || (r.width === 0 && r.height === 0)) continue;
      if (e.closest('header, table.results')) continue; // links in running text, the results' abbreviations
      n++;
      if (e.id) ids.push(e.id);
      if (r.width < 24 || r.height < 24) out.push(`${e.id || e.name || e.textContent.trim().slice(0, 20) || e.tagName} ${Math.round(r.width)}×${Math.round(r.height)}`);
    }
    return { out, n, ids };
  });
  // the page's newer controls are among those checked, at every size
  const newer = ['plan', 'toggle-panels', 'goal-yaw', 'time-aware', 'allow-wait', 'prediction-horizon', 'time-step', 'export-paths', 'export-csv'];
  for (const [w, h] of [[1920, 1080], [1280, 800]]) {
    await resizeTo(w, h);
    const wide = await small(page);
    assert.ok(wide.n > 40, `${wide.n} controls checked`);
    assert.deepEqual(wide.out, [], `controls under 24 px at ${w}×${h} (of ${wide.n})`);
    assert.deepEqual(newer.filter((id) => !wide.ids.includes(id)), [], `${w}×${h}: the newer controls are shown`);
    // the header's one button (its links are running text)
    const sc = await page.locator('#show-shortcuts').boundingBox();
    assert.ok(sc && sc.width >= 24 && sc.height >= 24, `${w}×${h}: the shortcuts button ${JSON.stringify(sc)}`);
  }
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
  try {
    const phone = await ctx.newPage();
    await phone.goto(base + '/');
    await phone.waitForSelector('body[data-ready=true]');
    const narrow = await small(phone);
    assert.deepEqual(narrow.out, [], `controls under 24 px at 390×844 (of ${narrow.n})`);
    // on a phone the side column is under the map: no toggle for it
    assert.deepEqual(newer.filter((id) => id !== 'toggle-panels' && !narrow.ids.includes(id)), [], '390×844: the newer controls are shown');
    // the shortcut sheet fits the phone's width, and closes
    await phone.tap('#show-shortcuts');
    await phone.waitForSelector('#shortcuts[open]');
    const sheet = await phone.locator('#shortcuts').boundingBox();
    assert.ok(sheet.x >= 0 && sheet.x + sheet.width <= 390, `the sheet in the phone's width: ${JSON.stringify(sheet)}`);
    await phone.tap('#shortcuts button[type=submit]');
    await phone.waitForFunction(() => !document.getElementById('shortcuts').open);
    // the tools sit right above the map: picking one scrolls nothing
    // (the tools at the screen's top, the map under them: the map takes most of a phone's height)
    await phone.evaluate(() => document.getElementById('tools').scrollIntoView({ block: 'start' }));
    const y0 = await phone.evaluate(() => window.scrollY);
    await phone.tap('label:has(input[value=goal])');
    assert.ok(await phone.isChecked('input[name=tool][value=goal]'));
    assert.equal(await phone.evaluate(() => window.scrollY), y0, 'the tool change kept the map where it was');
    const tools = await phone.locator('#tools').boundingBox();
    const map = await phone.locator('#scene-canvas').boundingBox();
    assert.ok(map.y - (tools.y + tools.height) < 80, `the tools are next to the map: ${JSON.stringify([tools, map])}`);
  } finally {
    await ctx.close();
  }
});

test('the drawn image of the grid matches the grid after paint strokes, erasing, undo and redo', async () => {
  await loadPresetAndWait('walled-room');
  const matches = () => page.evaluate(() => {
    const { store, renderer } = window.hplsv;
    const m = store.map;
    const img = renderer.obstacleBitmap.image.getContext('2d').getImageData(0, 0, m.width, m.height).data;
    let bad = 0;
    let walls = 0;
    for (let j = 0; j < m.height; j++) {
      for (let i = 0; i < m.width; i++) {
        const v = m.data ? m.data[i + j * m.width] : 0;
        const a = img[((m.height - 1 - j) * m.width + i) * 4 + 3];
        if ((v !== 0) !== (a > 0)) bad++;
        if (v !== 0) walls++;
      }
    }
    return { bad, walls };
  });
  const before = await matches();
  assert.equal(before.bad, 0);
  await page.check('input[name=tool][value=paint]');
  const stroke = async (fx0, fx1, fy) => {
    const a = await page.evaluate(([fx, fy]) => { const m = window.hplsv.store.map; return { x: m.origin.x + fx * m.width * m.resolution, y: m.origin.y + fy * m.height * m.resolution }; }, [fx0, fy]);
    const b = await page.evaluate(([fx, fy]) => { const m = window.hplsv.store.map; return { x: m.origin.x + fx * m.width * m.resolution, y: m.origin.y + fy * m.height * m.resolution }; }, [fx1, fy]);
    const p = await screenAt(a.x, a.y);
    const q = await screenAt(b.x, b.y);
    await page.mouse.move(p.x, p.y);
    await page.mouse.down();
    await page.mouse.move(q.x, q.y, { steps: 6 });
    await page.mouse.up();
  };
  await stroke(0.2, 0.8, 0.9);
  const painted = await matches();
  assert.ok(painted.walls > before.walls + 5, `the stroke painted: ${before.walls} → ${painted.walls}`);
  assert.equal(painted.bad, 0, 'after a stroke');
  await page.check('input[name=tool][value=erase]');
  await stroke(0.3, 0.5, 0.9);
  assert.equal((await matches()).bad, 0, 'after erasing');
  await page.keyboard.press('Control+z');
  assert.equal((await matches()).bad, 0, 'after undo');
  await page.keyboard.press('Control+z');
  const undone = await matches();
  assert.equal(undone.walls, before.walls, 'two undos: the preset’s walls');
  assert.equal(undone.bad, 0, 'after two undos');
  await page.keyboard.press('Control+Shift+z');
  assert.equal((await matches()).bad, 0, 'after redo');
  await page.check('input[name=tool][value=look]');
});
