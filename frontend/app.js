// app.js — wires the page: scene controls and pointer/keyboard editing → scene store → plans
// from the API → drawing. The scene lives in scene.js, HTTP in api.js, canvas work in draw.js
// and plot.js, the model panel in models.js, the Train panel in training.js, presets, stored
// maps and files in library.js, undo and redo in history.js.

import { api, ApiError, hasToken, setToken } from './api.js';
import { download, navPaths, plansCsv } from './export.js';
import { $, showError } from './dom.js';
import { bindLayout } from './layout.js';
import { costAt, stepAt, zonesAt } from './marks.js';
import { SceneStore } from './scene.js';
import { Renderer, PLANNERS, COLOURS, setPlanners, WALL, contrast, costColour, drawColourScale, poseAt, predictedAt } from './draw.js';
import { bindModels, loadModels } from './models.js';
import { bindTraining, loadTrainingLimits, reattachTraining } from './training.js';
import { bindHistory, recordEdit, undoRedo } from './history.js';
import {
  bindLibrary,
  exportScene,
  forgetPlans,
  importFiles,
  loadPreset,
  loadPresetList,
  loadScenarios,
  loadStoredMap,
  loadStoredMaps,
  replaceScene,
  syncStoredMapPicker,
} from './library.js';

const store = new SceneStore();
const renderer = new Renderer($('scene-canvas'));

const ui = {
  plans: {}, // planner → response
  planErrors: {}, // planner → ApiError
  zones: null,
  costMap: null,
  costMapPlanner: null,
  selected: null,
  tool: 'look',
  models: [],
  cards: {},
  job: null,
  stopFollow: null,
  planSeq: 0,
  sceneLoading: 0, // scene loads in flight (library.js)
  planning: false,
  stale: false, // the scene changed since the plans on screen were made
  inflight: null, // the AbortController of the plans being made
  pending: new Set(), // planners whose plan of the current scene has not landed yet
  answeredAt: {}, // per planner: ms from the edit to its plan landing, the last time
  landedSeq: {}, // per planner: the planSeq of the plan on screen
  lastPlanAt: 0,
  timings: [], // edit → redrawn path, ms (the browser test reads them)
  refits: 0, // times the map was fitted to its box (a test waits for a resize to be applied)
  params: { w: null, k_thresh: null }, // null: the model card's
  peopleCells: new Set(), // cells people block, from the last cost map
  time: null, // the time slider's value, s (null: no plans with times yet)
};

// ---------------------------------------------------------------- drawing

function redraw() {
  if (!store.scene) return;
  const showCost = $('show-cost').checked;
  const only = $('cost-path-only').checked && showCost;
  const plans = only ? { [$('cost-planner').value]: ui.plans[$('cost-planner').value] } : ui.plans;
  // at the slider's time: the zones and the cost map of that time step of a space-time plan
  // (marks.js), else the plan's own (its first step's)
  // (every planner reads the scene's zones alike: the first space-time plan's are drawn)
  const zonesOf = ui.time != null ? PLANNERS.find((p) => ui.plans[p] && ui.plans[p].predictions && ui.plans[p].predictions.length) : null;
  const zones = zonesOf ? zonesAt(ui.plans[zonesOf], ui.time) : ui.zones;
  const costMap = showCost ? costMapAt(ui.costMap, ui.plans[ui.costMapPlanner], ui.time) : null;
  const top = costMap ? costMap.top : 0;
  ui.drawnAt = { zones, costMap, zonesOf };
  renderer.draw({
    scene: store.scene,
    plans,
    zones,
    costMap,
    costTop: top,
    showZone: $('show-zone').checked,
    showCostMap: showCost,
    selected: ui.selected,
    changes: store.takeChanges(),
    // the keyboard's cell cursor, while the map has the focus
    cursor: document.activeElement === $('scene-canvas') && ui.tool !== 'look' && ui.tool !== 'person' ? ui.cursor : null,
    stale: ui.stale,
    // the planners whose path on screen is for an earlier scene (their new plan still coming)
    pending: ui.pending,
    time: ui.time,
    measure: ui.measure,
  });
  const bar = renderer.scaleBar;
  if (bar) {
    $('scale-bar').querySelector('.bar').style.width = `${Math.round(bar.pixels)}px`;
    $('scale-bar').querySelector('.label').textContent = bar.label;
  }
  $('cost-legend').hidden = !showCost;
  // the scale runs over this planner's own range: its costs are not comparable across planners
  $('cost-top').textContent = top > 0 ? top.toFixed(top < 0.1 ? 3 : 2) : '1';
  const waiting = [...ui.pending].filter((p) => ui.plans[p]);
  $('plan-status').textContent = ui.planning
    ? waiting.length
      ? `planning… (${waiting.join(', ')}: path for the scene before your edit)`
      : 'planning…'
    : ui.stale
      ? 'paths are for the scene before your edit'
      : '';
  $('plan-status').hidden = !ui.planning && !ui.stale;
  const cm = ui.costMap;
  $('cost-legend-planner').textContent = showCost
    ? cm
      ? costMap && costMap.step
        ? `(${ui.costMapPlanner}, all layers, at ${costMap.t.toFixed(1)} s: time step ${costMap.step} of its space-time plan)`
        : cm.wanted && !cm.layer
          ? `(${ui.costMapPlanner} prices no layer apart: all layers shown, not ${cm.wanted} alone)`
          : `(${ui.costMapPlanner}${cm.layer ? `, the ${cm.layer} layer only` : ', all layers'}, max c_s over the moves into each cell)`
      : '(plan to see it)'
    : '';
  const legend = $('path-legend');
  legend.replaceChildren(
    ...PLANNERS.filter((p) => plans[p]).map((p) => {
      const s = document.createElement('span');
      s.className = 'key';
      s.innerHTML = `<span class="swatch path" style="background:${COLOURS[p]}"></span>${p}`;
      return s;
    }),
  );
}

function refit(reset = false) {
  if (!store.scene) return;
  if (reset) renderer.resetView();
  renderer.fit(store.map, reset);
  redraw();
  ui.refits++;
}

// ---------------------------------------------------------------- planning

function selectedPlanners() {
  return [...document.querySelectorAll('input[name=planner]:checked')].map((e) => e.value);
}

/**
 * The server's planners (`GET /v1/planners`): a checkbox each, and the social ones in the
 * cost-map picker (learned first, as the default was hplsv's). A server that does not answer
 * leaves the page with the built-in four, so that it still draws what it is given.
 */
/** The learned planners' names: they read the model picker and the learned knobs. */
const LEARNED = new Set(['hplsv']);

async function loadPlanners() {
  const info = await api.planners().catch(() => null);
  const list = info?.planners ?? [
    { name: 'astar', social: false, learned: false },
    { name: 'proxemic', social: true, learned: false },
    { name: 'oracle', social: true, learned: false },
    { name: 'hplsv', social: true, learned: true },
  ];
  setPlanners(list.map((p) => p.name));
  LEARNED.clear();
  for (const p of list) if (p.learned) LEARNED.add(p.name);
  const box = document.querySelector('fieldset.planners');
  for (const p of list) {
    const label = document.createElement('label');
    const input = document.createElement('input');
    Object.assign(input, { type: 'checkbox', name: 'planner', value: p.name, checked: true });
    if (p.summary) label.title = p.summary;
    const dot = document.createElement('span');
    dot.className = 'dot';
    dot.style.setProperty('--c', COLOURS[p.name]);
    label.append(input, ' ', dot, p.name);
    box.append(label);
    input.addEventListener('change', planSoon);
  }
  const picker = $('cost-planner');
  const social = list.filter((p) => p.social);
  for (const p of [...social.filter((p) => p.learned), ...social.filter((p) => !p.learned)]) {
    picker.append(new Option(p.name, p.name));
  }
}

/** The side column's controls (layout.js), bound at start-up. */
let layout = null;
/** The paper's point robot, as the server defines it (`GET /v1/params`, `profiles.point_robot`). */
let POINT_ROBOT = null;

/** The server's knobs: its point robot, and its default robot's radius in the robot picker. */
async function loadKnobs() {
  const info = await api.params().catch(() => null);
  const point = $('robot').querySelector('option[value=point]');
  if (!info?.profiles?.point_robot) {
    // without the server's definition the page cannot plan for the point robot
    point.disabled = true;
    point.title = 'the server did not say what its point robot is (GET /v1/params)';
    $('robot').value = 'robot';
    return;
  }
  loadTimeKnobs(info.knobs || []);
  POINT_ROBOT = info.profiles.point_robot;
  const radius = info.knobs.find((k) => k.name === 'robot_radius')?.default;
  if (radius != null) {
    $('robot').querySelector('option[value=robot]').textContent = `${radius} m robot, inflated (the API's default)`;
  }
}

/** The space-time knobs' fields, each a knob of `GET /v1/params`. */
const TIME_FIELDS = [['prediction-horizon', 'prediction_horizon_s'], ['time-step', 'time_step_s']];

/** The space-time knobs' defaults, bounds and descriptions from the server's declarations. */
function loadTimeKnobs(knobs) {
  const of = (name) => knobs.find((k) => k.name === name);
  for (const [id, name] of [['time-aware', 'time_aware'], ['allow-wait', 'allow_wait']]) {
    const k = of(name);
    if (!k) continue;
    $(id).checked = !!k.default;
    $(id).closest('label').title = k.description;
  }
  for (const [id, name] of TIME_FIELDS) {
    const k = of(name);
    if (!k) continue;
    const input = $(id);
    input.value = String(k.default);
    if (k.minimum != null) input.min = String(k.minimum);
    if (k.maximum != null) input.max = String(k.maximum);
    input.title = `${k.description} (${k.minimum} to ${k.maximum} ${k.unit})`;
  }
}

/** One plan's options in the batch: the planner and its knobs. */
function optionsFor(planner) {
  const req = { planner };
  const params = $('robot').value === 'point' && POINT_ROBOT ? { ...POINT_ROBOT } : {};
  // the search's limits, when the user set them (else the server's defaults)
  for (const [id, key] of [['max-expansions', 'max_expansions'], ['timeout-ms', 'timeout_ms']]) {
    const v = $(id).value.trim();
    if (v !== '' && Number.isFinite(Number(v))) params[key] = Number(v);
  }
  // what a space-time plan assumes about people walking (an empty or bad field is the
  // server's to refuse, by name)
  params.time_aware = $('time-aware').checked;
  params.allow_wait = $('allow-wait').checked;
  for (const [id, key] of TIME_FIELDS) {
    const v = $(id).value.trim();
    params[key] = v === '' ? v : Number(v);
  }
  if (LEARNED.has(planner)) {
    const model = $('model').value;
    if (model) req.model = model;
    if (ui.params.w != null) params.w = ui.params.w;
    if (ui.params.k_thresh != null) params.k_thresh = ui.params.k_thresh;
  }
  if (Object.keys(params).length) req.params = params;
  if (planner === $('cost-planner').value && $('show-cost').checked) req.include_cost_map = true;
  return req;
}

/** Every selected planner's plan of the scene, in one request that carries the scene (and an
 * inline grid) once: `[{ p, r }]` for a plan, `[{ p, e }]` for a planner that failed (all of
 * them when the request itself did). */
async function planBatch(planners, signal, onResult) {
  const got = new Map();
  try {
    // streamed: each plan is handed to `onResult` as it ends, so a fast planner's path is
    // drawn while a slow one still searches
    await api.planStream(store.requestText({ plans: planners.map(optionsFor) }), signal, (it) => {
      const p = planners[it.index];
      const one = it.plan ? { p, r: it.plan } : { p, e: new ApiError(it.problem) };
      got.set(it.index, one);
      onResult(one);
    });
    return planners.map((p, i) => got.get(i) || { p, e: new ApiError({ title: 'No answer', detail: 'the stream ended without this plan' }) });
  } catch (e) {
    // what came before the failure stands; the rest failed with it
    return planners.map((p, i) => got.get(i) || { p, e });
  }
}

/** The cost map at time t: the time step's own in a space-time plan that carries it (ranged
 * to its own top, found once per step), else `cm` as it is. */
const stepMaps = new WeakMap(); // a step's data → the cost map drawn of it (one image each)
function costMapAt(cm, plan, t) {
  if (!cm || !plan) return cm;
  const at = costAt(plan, t);
  if (!at || at.data.length !== cm.width * cm.height) return cm;
  if (!stepMaps.has(at.data)) {
    const top = at.data.reduce((a, b) => (b > a ? b : a), 0);
    stepMaps.set(at.data, { ...cm, data: at.data, top, layer: null, step: at.step, t: at.t });
  }
  return stepMaps.get(at.data);
}

/** The cost map to show: the whole one, or one layer's own (when the planner prices it apart),
 * with its top, found once here rather than on every redraw of a pan or zoom. */
function layerCostMap(r, layer) {
  const whole = r.cost_map;
  const l = layer ? (r.layers || []).find((x) => x.scenario === layer) : null;
  const own = !!(l && l.cost_map);
  const data = own ? l.cost_map : whole.data;
  const top = data.reduce((a, b) => (b > a ? b : a), 0);
  // `layer`: the layer drawn (null: all of them), `wanted`: the one asked for
  return { width: whole.width, height: whole.height, data, people_cells: whole.people_cells, top, layer: own ? layer : null, wanted: layer || null };
}

/** The plans in `ui.plans` onto the page: the zones and people cells any of them read, the
 * cost map of the planner picked, the table and the map. Called as each streamed plan lands and
 * once more when the batch ends (`done`: a cost map no plan carried is then cleared). */
function showPlans(done = false) {
  const rs = Object.values(ui.plans).filter(Boolean);
  const any = rs[0];
  if (any) ui.zones = any.layers;
  // the predictor the server says a space-time plan used
  const timedPlan = rs.find((r) => r.params && r.params.time);
  if (timedPlan) $('predictor').textContent = timedPlan.params.time.predictor;
  // the cells people block, for the readout (any planner's cost map lists the same ones)
  const withMap = rs.find((r) => r.cost_map);
  if (withMap || done) ui.peopleCells = new Set(withMap ? withMap.cost_map.people_cells || [] : []);
  const cp = $('cost-planner').value;
  if (ui.plans[cp] && ui.plans[cp].cost_map) {
    ui.costMap = layerCostMap(ui.plans[cp], $('cost-layer').value);
    ui.costMapPlanner = cp;
  } else if (done && $('show-cost').checked) {
    ui.costMap = null;
  }
  if (!done) {
    renderResults();
    redraw();
  }
}

/** Violations, with the scenarios that have any: "3 (queue 1, groups 2)". */
function violationText(r) {
  const per = (r.layers || []).filter((l) => l.violations > 0).map((l) => `${l.scenario} ${l.violations}`);
  return per.length > 1 ? `${r.violations} (${per.join(', ')})` : per.length === 1 ? `${r.violations} (${per[0].split(' ')[0]})` : String(r.violations);
}

async function planAll() {
  if (!store.scene) return;
  const seq = ++ui.planSeq;
  const planners = selectedPlanners();
  const editedAt = ui.editedAt || performance.now();
  ui.editedAt = null;
  // a newer edit supersedes the plans still on their way: abort them (the server stops too)
  if (ui.inflight) ui.inflight.abort();
  const ctl = new AbortController();
  ui.inflight = ctl;
  ui.planning = true;
  ui.lastPlanAt = performance.now();
  // until its new plan lands, a planner's path on screen is for the scene before this edit
  ui.pending = new Set(planners);
  const results = planners.length
    ? await planBatch(planners, ctl.signal, ({ p, r, e }) => {
        if (seq !== ui.planSeq) return;
        ui.pending.delete(p);
        ui.answeredAt[p] = performance.now() - editedAt;
        ui.landedSeq[p] = seq;
        if (e) return; // errors are shown together, when the batch ends
        ui.plans[p] = r;
        delete ui.planErrors[p];
        showPlans();
      })
    : [];
  if (seq !== ui.planSeq) return; // a newer plan is on its way
  ui.inflight = null;
  ui.planning = false;
  ui.stale = false;
  ui.pending = new Set();
  // a failure re-checks the server; so does the first success after one, so the header recovers
  if (results.some(({ e }) => e && (e.status === 0 || e.status >= 500))) checkHealth();
  else if (ui.healthBad && results.some(({ r }) => r)) checkHealth();
  ui.plans = {};
  ui.planErrors = {};
  for (const { p, r, e } of results) {
    if (e) ui.planErrors[p] = e;
    else ui.plans[p] = r;
    ui.landedSeq[p] = seq;
  }
  showPlans(true);
  const errs = Object.entries(ui.planErrors).map(([p, e]) => [p, e instanceof ApiError ? e.describe() : e.message]);
  const same = errs.length > 1 && errs.every(([, m]) => m === errs[0][1]);
  const text = same ? `${errs.map(([p]) => p).join(', ')}: ${errs[0][1]}` : errs.map(([p, m]) => `${p}: ${m}`).join('\n');
  showError($('plan-error'), errs.length ? new Error(text) : null);
  renderResults();
  syncTimeSlider();
  redraw();
  ui.timings.push(performance.now() - editedAt);
}

/** The time slider runs to the latest arrival of the plans on screen; it says when each
 * arrives and how often it waits. */
function syncTimeSlider() {
  const found = PLANNERS.map((p) => [p, ui.plans[p]]).filter(([, r]) => r && r.found && r.times && r.times.length);
  $('time-row').hidden = found.length === 0;
  if (!found.length) {
    ui.time = null;
    return;
  }
  const end = Math.max(...found.map(([, r]) => r.times[r.times.length - 1]));
  const slider = $('time-slider');
  slider.max = String(Math.max(0.1, Math.ceil(end * 10) / 10));
  if (ui.time == null || ui.time > end) ui.time = 0;
  slider.value = String(ui.time);
  showTime(found);
}

function showTime(found) {
  const arrivals = found
    .map(([p, r]) => `${p} ${r.times[r.times.length - 1].toFixed(1)} s${r.waits ? ` (${r.waits} wait${r.waits > 1 ? 's' : ''})` : ''}`)
    .join(', ');
  // the time step of the space-time plan that the zones and cost map are drawn for
  const timed = found.map(([, r]) => r).find((r) => r.predictions && r.predictions.length);
  const k = timed ? stepAt(timed.predictions, ui.time || 0) : null;
  const step = k == null ? '' : ` · zones and cost of time step ${k} (${timed.predictions[k].t.toFixed(1)} s)`;
  $('time-value').textContent = `${(ui.time || 0).toFixed(1)} s${step} · arrives: ${arrivals}`;
}

/** Re-reads /readyz into the header: after a failed request, the header must not say "ready". */
async function checkHealth() {
  try {
    const r = await api.ready();
    $('server-status').textContent = `server ${r.status}`;
    // a degraded server (503) is asked again after the next plan that works, as a failed one
    ui.healthBad = r.status !== 'ready';
  } catch (e) {
    ui.healthBad = true;
    $('server-status').textContent = e instanceof ApiError && e.status > 0 ? `server: ${e.describe()}` : 'server unreachable';
  }
}

// Live planning: an edit plans at once; while plans are on their way, further edits (a drag)
// plan at most every PLAN_EVERY_MS, each aborting the one before.
const PLAN_EVERY_MS = 40;
let timer = null;
function planSoon() {
  if (!ui.editedAt) ui.editedAt = performance.now();
  if (!$('live').checked) return;
  clearTimeout(timer);
  const wait = ui.planning ? Math.max(0, PLAN_EVERY_MS - (performance.now() - ui.lastPlanAt)) : 0;
  timer = setTimeout(planAll, wait);
}

/** Why a search found no path, in words: which of its limits stopped it, or no path. */
function whyNot(r) {
  if (r.reason === 'unreachable') return 'no path exists';
  if (r.reason === 'goal_occupied') return 'a person stands at the goal';
  if (r.reason !== 'limit') return r.reason;
  const used = r.params || {};
  if (used.max_expansions != null && r.expanded >= used.max_expansions) {
    return `expansion limit: ${used.max_expansions.toLocaleString('en')} states`;
  }
  return used.timeout_ms != null ? `time limit: ${used.timeout_ms.toLocaleString('en')} ms` : 'a search limit';
}

function renderResults() {
  const body = $('results').querySelector('tbody');
  body.replaceChildren(
    ...PLANNERS.filter((p) => ui.plans[p] || ui.planErrors[p]).map((p) => {
      const tr = document.createElement('tr');
      tr.dataset.planner = p;
      // its plan is for the scene before the edit until the new one lands
      tr.classList.toggle('pending', ui.pending.has(p));
      const r = ui.plans[p];
      const cells = r
        ? [
            r.found ? 'yes' : `no (${whyNot(r)})`,
            r.found ? r.length_m.toFixed(2) : '–',
            // a search that found nothing has no path to judge or price
            r.found ? violationText(r) : '–',
            r.found ? r.social_cost.toFixed(2) : '–',
            String(r.expanded),
            r.timing_ms.toFixed(2),
          ]
        : ['error', '–', '–', '–', '–', '–'];
      tr.innerHTML = `<th scope="row"><span class="dot" style="--c:${COLOURS[p]}"></span>${p}${r && r.models && r.models.length ? ` <span class="small">(${r.models.join(' + ')})</span>` : ''}</th>`;
      cells.forEach((c, k) => {
        const td = document.createElement('td');
        td.textContent = c;
        if (k === 2 && r && r.violations > 0) td.className = 'bad';
        tr.appendChild(td);
      });
      return tr;
    }),
  );
}

// ---------------------------------------------------------------- scene controls

function syncSceneControls() {
  const m = store.map;
  $('map-width').value = m.width;
  $('map-height').value = m.height;
  $('map-res').value = m.resolution;
  const { start, goal } = store.scene;
  $('start-x').value = start.x.toFixed(2);
  $('start-y').value = start.y.toFixed(2);
  $('start-yaw').value = Math.round((start.yaw * 180) / Math.PI);
  $('goal-x').value = goal.x.toFixed(2);
  $('goal-y').value = goal.y.toFixed(2);
  $('goal-yaw').value = goal.yaw == null ? '' : Math.round((goal.yaw * 180) / Math.PI);
  renderPeople();
}

function renderPeople() {
  const people = store.scene.people;
  $('people-count').textContent = people.length;
  const body = $('people').querySelector('tbody');
  body.replaceChildren(
    ...people.map((p, k) => {
      const tr = document.createElement('tr');
      const num = (v, step, label, onChange) => {
        const td = document.createElement('td');
        const input = document.createElement('input');
        input.type = 'number';
        input.step = step;
        input.value = v;
        input.setAttribute('aria-label', `person ${k + 1} ${label}`);
        input.addEventListener('change', () => {
          const x = Number(input.value);
          if (Number.isFinite(x)) onChange(x);
        });
        td.appendChild(input);
        return td;
      };
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = String(k + 1);
      const del = document.createElement('td');
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = '✕';
      b.setAttribute('aria-label', `delete person ${k + 1}`);
      b.addEventListener('click', () => {
        ui.selected = null;
        store.deletePerson(k);
      });
      del.appendChild(b);
      tr.append(
        th,
        num(p.x.toFixed(2), 'any', 'x', (x) => store.movePerson(k, x, store.scene.people[k].y)),
        num(p.y.toFixed(2), 'any', 'y', (y) => store.movePerson(k, store.scene.people[k].x, y)),
        num(Math.round((p.yaw * 180) / Math.PI), '15', 'facing', (d) => store.rotatePerson(k, (d * Math.PI) / 180)),
        num(+(p.vx || 0).toFixed(2), 'any', 'velocity x', (vx) => store.setVelocity(k, vx, store.scene.people[k].vy || 0)),
        num(+(p.vy || 0).toFixed(2), 'any', 'velocity y', (vy) => store.setVelocity(k, store.scene.people[k].vx || 0, vy)),
        del,
      );
      return tr;
    }),
  );
}

const HINTS = {
  look: 'No tool (L): point at or tap the map to read a cell; on a touch screen a swipe scrolls the page. Pick a tool to edit.',
  start: 'Tool (S): set the start. Click on the map, or move the cell cursor with the arrows and press Enter; the heading is set below.',
  goal: 'Tool (G): set the goal. Click on the map, or arrows and Enter; press and drag to point its heading (clear the heading field for any).',
  measure: 'Tool (R): drag from one point to another for the distance, Δx, Δy and bearing; or arrows and Enter at each end. Measuring edits nothing.',
  person: 'Tool (M): drag a person to move them; select one and drag the orange handle to turn them. N selects the next person; arrows move the selected person a cell, Shift+arrows turn them.',
  add: 'Tool (A): click (or arrows and Enter) to add a person, facing the goal.',
  delete: 'Tool (D): click a person (or arrows and Enter on their cell) to delete them.',
  paint: 'Tool (P): click or drag to paint obstacle cells, or arrows and Enter (never over the start, the goal or people).',
  erase: 'Tool (E): click or drag to erase obstacle cells, or arrows and Enter.',
  pan: 'Tool (V): drag, or the arrows, to pan. Wheel or pinch zooms, + − 0 too; Ctrl+Z undoes, Ctrl+Shift+Z redoes.',
};

let drag = null;

function pointer(ev) {
  const r = $('scene-canvas').getBoundingClientRect();
  const px = ev.clientX - r.left;
  const py = ev.clientY - r.top;
  return { px, py, ...renderer.toWorld(px, py) };
}

// pointers down on the canvas: two make a pinch (zoom about their midpoint)
const touches = new Map();

function onDown(ev) {
  if (!store.scene) return;
  const p = pointer(ev);
  touches.set(ev.pointerId, p);
  if (touches.size === 2) {
    const [a, b] = [...touches.values()];
    drag = { kind: 'pinch', dist: Math.hypot(a.px - b.px, a.py - b.py) };
    return;
  }
  if (ui.tool === 'look') {
    // a tap reads the cell (touch screens have no hover); a mouse drag pans. A touch swipe is
    // the browser's: it scrolls the page (touch-action), so it never edits the scene.
    showReadout(p);
    if (ev.pointerType === 'mouse') drag = { kind: 'pan', px: p.px, py: p.py };
    return;
  }
  if (ui.tool === 'pan') {
    drag = { kind: 'pan', px: p.px, py: p.py };
    return;
  }
  if (ui.tool === 'measure') {
    // measuring edits nothing: no history entry, no re-plan
    ui.measure = { a: { x: p.x, y: p.y }, b: { x: p.x, y: p.y } };
    drag = { kind: 'measure' };
    $('scene-canvas').setPointerCapture(ev.pointerId);
    showMeasure();
    return;
  }
  // one history entry for the whole gesture (a drag of a person, a paint stroke); looking and
  // panning edit nothing, so they take no snapshot of the scene
  ui.gesture = true;
  ui.gestureRecorded = false;
  const cell = store.cellAt(p.x, p.y);
  const hit = renderer.hit(store.scene, p.px, p.py, ui.selected);
  $('scene-canvas').setPointerCapture(ev.pointerId);
  switch (ui.tool) {
    case 'start':
      if (cell) {
        const c = store.centre(cell.i, cell.j);
        store.setStart(c.x, c.y);
      }
      break;
    case 'goal':
      if (cell) {
        const c = store.centre(cell.i, cell.j);
        store.setGoal(c.x, c.y);
        // a drag from here points the goal's heading (RViz's 2D Goal Pose)
        drag = { kind: 'goal-heading', px: p.px, py: p.py };
      }
      break;
    case 'person':
      if (hit) {
        ui.selected = hit.index;
        drag = hit;
        redraw();
      } else if (ui.selected != null) {
        ui.selected = null;
        redraw();
      }
      break;
    case 'add':
      if (cell) {
        const g = store.scene.goal;
        // facing the goal, as the hint says
        ui.selected = store.addPerson(p.x, p.y, Math.atan2(g.y - p.y, g.x - p.x));
      }
      break;
    case 'delete':
      if (hit && hit.kind === 'person') {
        ui.selected = null;
        store.deletePerson(hit.index);
      }
      break;
    case 'paint':
    case 'erase':
      if (cell) {
        drag = { kind: ui.tool, last: cell };
        store.paint(cell.i, cell.j, ui.tool === 'paint');
      }
      break;
  }
}

function onMove(ev) {
  if (!store.scene) return;
  const p = pointer(ev);
  if (touches.has(ev.pointerId)) touches.set(ev.pointerId, p);
  if (!drag) {
    if (ui.tool === 'measure' && ui.measure) return; // the measured line's figures stay
    showReadout(p);
    return;
  }
  if (drag.kind === 'pinch') {
    if (touches.size < 2) return;
    const [a, b] = [...touches.values()];
    const d = Math.hypot(a.px - b.px, a.py - b.py);
    renderer.zoomAt((a.px + b.px) / 2, (a.py + b.py) / 2, d / (drag.dist || d));
    drag.dist = d;
    redraw();
  } else if (drag.kind === 'pan') {
    renderer.panBy(p.px - drag.px, p.py - drag.py);
    drag.px = p.px;
    drag.py = p.py;
    redraw();
  } else if (drag.kind === 'measure') {
    ui.measure.b = { x: p.x, y: p.y };
    showMeasure();
    redraw();
  } else if (drag.kind === 'goal-heading') {
    // a few pixels of slack: a click is a click, not a heading
    if (Math.hypot(p.px - drag.px, p.py - drag.py) < 8) return;
    const g = store.scene.goal;
    store.setGoalYaw(Math.atan2(p.y - g.y, p.x - g.x));
  } else if (drag.kind === 'person') {
    store.movePerson(drag.index, p.x, p.y);
  } else if (drag.kind === 'handle') {
    const q = store.scene.people[drag.index];
    store.rotatePerson(drag.index, Math.atan2(p.y - q.y, p.x - q.x));
  } else if (drag.kind === 'paint' || drag.kind === 'erase') {
    const cell = store.cellAt(p.x, p.y);
    if (cell) {
      // every cell between the last pointer event and this one: a fast stroke has no gaps
      const from = drag.last || cell;
      store.paintLine(from.i, from.j, cell.i, cell.j, drag.kind === 'paint');
      drag.last = cell;
    }
  }
}

function onUp(ev) {
  if (ev) touches.delete(ev.pointerId);
  // a measured line is whole once the pointer lets go (the next Enter starts another)
  if (drag && drag.kind === 'measure' && ui.measure) ui.measure.done = true;
  drag = null;
  if (ui.gesture) {
    ui.gesture = false;
    ui.snap = store.snapshot();
  }
}

// ---------------------------------------------------------------- view, readout, history, keys

/** The cell, world position, occupancy and each shown cost under the pointer. */
function showReadout(p) {
  const cell = store.cellAt(p.x, p.y);
  if (!cell) {
    $('readout').textContent = 'off the map';
    return;
  }
  const m = store.map;
  const k = cell.i + cell.j * m.width;
  const v = m.data ? m.data[k] : 0;
  const byPerson = ui.peopleCells.has(k);
  const occ = v < 0 ? 'unknown' : v >= 65 ? `occupied (${v})` : byPerson ? 'blocked by a person' : v > 0 ? `occupancy ${v}` : 'free';
  const costs = [];
  for (const name of PLANNERS) {
    const r = ui.plans[name];
    if (!r || !r.cost_map) continue;
    costs.push(`${name} ${r.cost_map.data[k].toFixed(3)}`);
    for (const l of r.layers || []) if (l.cost_map) costs.push(`${name}/${l.scenario} ${l.cost_map[k].toFixed(3)}`);
  }
  $('readout').textContent = `cell (${cell.i}, ${cell.j}) · x ${p.x.toFixed(2)} m, y ${p.y.toFixed(2)} m · ${occ}` +
    (costs.length ? ` · cost ${costs.join(', ')}` : '');
}

function zoom(factor, at) {
  const c = $('scene-canvas');
  const px = at ? at.px : c.clientWidth / 2;
  const py = at ? at.py : c.clientHeight / 2;
  renderer.zoomAt(px, py, factor);
  redraw();
}

function setTool(tool) {
  const r = document.querySelector(`input[name=tool][value=${tool}]`);
  if (!r) return;
  r.checked = true;
  r.dispatchEvent(new Event('change'));
}

const TOOL_KEYS = { l: 'look', s: 'start', g: 'goal', m: 'person', a: 'add', d: 'delete', p: 'paint', e: 'erase', r: 'measure', v: 'pan' };

/** Where the keyboard's cell cursor starts for the tool: on what that tool moves (the goal
 * for Goal, so → then Enter moves the goal a cell, not next to the start), else on the start. */
function cursorHome() {
  const { start, goal } = store.scene;
  const at = ui.tool === 'goal' ? goal : start;
  return store.cellAt(at.x, at.y) || { i: 0, j: 0 };
}

/** Every key the page answers to, for the shortcut sheet: the tools from TOOL_KEYS, the
 * rest as `onKey` reads them. */
function shortcuts() {
  const tool = (v) => document.querySelector(`input[name=tool][value=${v}]`)?.closest('label')?.textContent.trim() || v;
  return [
    ...Object.entries(TOOL_KEYS).map(([k, v]) => [[k.toUpperCase()], `the ${tool(v)} tool`]),
    [['+', '−'], 'zoom in, out', ' / '],
    [['0'], 'fit the map'],
    [['←', '↑', '→', '↓'], 'move the cell cursor (Shift: 10 cells); with Pan, pan; with a person selected, move them a cell', ' '],
    [['Shift', '←'], 'turn the selected person 15°'],
    [['Enter'], 'use the tool at the cell cursor (Measure: one end, then the other)'],
    [['N'], 'select the next person (Shift+N: the one before)'],
    [['Esc'], 'deselect; close this sheet'],
    [['Ctrl', 'Z'], 'undo'],
    [['Ctrl', 'Shift', 'Z'], 'redo (Ctrl+Y too)'],
    [['\\'], 'hide or show the side column'],
    [['?'], 'this sheet'],
  ];
}

function openShortcuts() {
  $('shortcuts-body').replaceChildren(
    // keys pressed together are joined by +, alternatives by their own separator
    ...shortcuts().map(([keys, what, sep = '+']) => {
      const tr = document.createElement('tr');
      const th = document.createElement('th');
      th.scope = 'row';
      keys.forEach((k, n) => {
        if (n) th.append(sep);
        const kbd = document.createElement('kbd');
        kbd.textContent = k;
        th.append(kbd);
      });
      const td = document.createElement('td');
      td.textContent = what;
      tr.append(th, td);
      return tr;
    }),
  );
  $('shortcuts').showModal();
}

function onKey(ev) {
  // the shortcut sheet open: its own keys only (Esc closes it)
  if ($('shortcuts').open) return;
  const t = ev.target;
  if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA')) return;
  const mod = ev.ctrlKey || ev.metaKey;
  if (mod && ev.key.toLowerCase() === 'z') {
    ev.preventDefault();
    if (ev.shiftKey) undoRedo(ui.redo, ui.undo);
    else undoRedo(ui.undo, ui.redo);
    return;
  }
  if (mod && ev.key.toLowerCase() === 'y') {
    ev.preventDefault();
    undoRedo(ui.redo, ui.undo);
    return;
  }
  if (mod || ev.altKey || !store.scene) return;
  if (TOOL_KEYS[ev.key]) {
    setTool(TOOL_KEYS[ev.key]);
  } else if (ev.key === '+' || ev.key === '=') {
    zoom(1.25);
  } else if (ev.key === '-') {
    zoom(0.8);
  } else if (ev.key === '0') {
    renderer.resetView();
    redraw();
  } else if (ev.key === '\\') {
    layout.toggle();
  } else if (ev.key === '?') {
    openShortcuts();
  } else if (ev.key === 'Escape') {
    ui.selected = null;
    redraw();
  } else if (ev.key === 'n' || ev.key === 'N') {
    // cycle through the people (Shift: backwards); the selected one is moved by the arrows
    const n = store.scene.people.length;
    if (!n) return;
    const step = ev.key === 'N' ? n - 1 : 1;
    ui.selected = ui.selected == null ? (ev.key === 'N' ? n - 1 : 0) : (ui.selected + step) % n;
    if (ui.tool !== 'person') setTool('person');
    const q = store.scene.people[ui.selected];
    ui.cursor = store.cellAt(q.x, q.y);
    $('readout').textContent = `person ${ui.selected + 1} of ${n}: x ${q.x.toFixed(2)} m, y ${q.y.toFixed(2)} m, facing ${Math.round((q.yaw * 180) / Math.PI)}°`;
    redraw();
  } else if (ev.key.startsWith('Arrow') && ui.tool === 'pan') {
    const d = { ArrowLeft: [40, 0], ArrowRight: [-40, 0], ArrowUp: [0, 40], ArrowDown: [0, -40] }[ev.key];
    renderer.panBy(d[0], d[1]);
    redraw();
  } else if (ev.key.startsWith('Arrow') && ui.tool !== 'person' && ui.tool !== 'look') {
    // the cell cursor: arrows move it, Enter uses the tool there
    const m = store.map;
    const c = ui.cursor || cursorHome();
    const step = ev.shiftKey ? 10 : 1;
    const d = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[ev.key];
    ui.cursor = { i: Math.min(m.width - 1, Math.max(0, c.i + d[0])), j: Math.min(m.height - 1, Math.max(0, c.j + d[1])) };
    const w = store.centre(ui.cursor.i, ui.cursor.j);
    showReadout({ x: w.x, y: w.y });
    redraw();
  } else if (ev.key === 'Enter' && ui.tool !== 'look' && ui.tool !== 'pan' && ui.tool !== 'person') {
    // no cursor yet: it starts where the tool's own arrows would start it
    if (!ui.cursor) ui.cursor = cursorHome();
    actAt(ui.cursor);
  } else if (ev.key.startsWith('Arrow') && ui.selected != null && store.scene.people[ui.selected]) {
    // the selected person: arrows move them a cell, Shift+arrows turn them 15°
    ev.preventDefault();
    const q = store.scene.people[ui.selected];
    const r = store.map.resolution;
    if (ev.shiftKey) {
      const turn = ev.key === 'ArrowLeft' || ev.key === 'ArrowUp' ? 1 : -1;
      store.rotatePerson(ui.selected, q.yaw + (turn * Math.PI) / 12);
    } else {
      const d = { ArrowLeft: [-r, 0], ArrowRight: [r, 0], ArrowUp: [0, r], ArrowDown: [0, -r] }[ev.key];
      store.movePerson(ui.selected, q.x + d[0], q.y + d[1]);
    }
  } else {
    return;
  }
  ev.preventDefault();
}

/** The search limits' bounds and defaults from the server's schema, into their fields. */
function loadPlanLimits(doc) {
  const props = doc.components?.schemas?.PlanParams?.properties || {};
  for (const [id, key] of [['max-expansions', 'max_expansions'], ['timeout-ms', 'timeout_ms']]) {
    const p = props[key];
    if (!p) continue;
    const input = $(id);
    if (p.minimum != null) input.min = String(p.minimum);
    if (p.maximum != null) input.max = String(p.maximum);
    if (p.maximum != null) input.title = `${Number(p.minimum ?? 0).toLocaleString('en')} to ${Number(p.maximum).toLocaleString('en')}; empty: the server's default`;
  }
}

/** A line that says what the page did for the user (not an error), until the next one. */
function showNotice(text) {
  const p = $('scene-notice');
  p.textContent = text;
  p.hidden = !text;
}

/** A new, empty scene: a free 20 m × 20 m room at 0.1 m, start and goal across it. */
function newScene() {
  replaceScene(
    {
      map: { width: 200, height: 200, resolution: 0.1, origin: { x: 0, y: 0 } },
      start: { x: 2, y: 10, yaw: 0 },
      goal: { x: 18, y: 10 },
      people: [],
    },
    'new',
  );
  showNotice('');
}

/** The selected tool's action at cell `c`, as a click there would do (keyboard Enter). */
function actAt(c) {
  const w = store.centre(c.i, c.j);
  ui.gesture = false;
  switch (ui.tool) {
    case 'start':
      store.setStart(w.x, w.y);
      break;
    case 'goal':
      store.setGoal(w.x, w.y);
      break;
    case 'add': {
      const g = store.scene.goal;
      ui.selected = store.addPerson(w.x, w.y, Math.atan2(g.y - w.y, g.x - w.x));
      break;
    }
    case 'delete': {
      const k = store.scene.people.findIndex((q) => {
        const qc = store.cellAt(q.x, q.y);
        return qc && qc.i === c.i && qc.j === c.j;
      });
      if (k >= 0) {
        ui.selected = null;
        store.deletePerson(k);
      }
      break;
    }
    case 'paint':
    case 'erase':
      store.paint(c.i, c.j, ui.tool === 'paint');
      break;
    case 'measure':
      // the first Enter puts one end, the next the other
      if (!ui.measure || ui.measure.done) ui.measure = { a: w, b: w };
      else ui.measure = { ...ui.measure, b: w, done: true };
      showMeasure();
      redraw();
      break;
  }
}

/** The measured line's figures in the readout: distance, Δx, Δy and bearing from +x. */
function showMeasure() {
  const m = ui.measure;
  if (!m) return;
  const dx = m.b.x - m.a.x;
  const dy = m.b.y - m.a.y;
  const bearing = (Math.atan2(dy, dx) * 180) / Math.PI;
  ui.measured = { distance: Math.hypot(dx, dy), dx, dy, bearing };
  $('readout').textContent = `measured: ${ui.measured.distance.toFixed(3)} m (Δx ${dx.toFixed(3)} m, Δy ${dy.toFixed(3)} m, bearing ${bearing.toFixed(1)}°) from (${m.a.x.toFixed(2)}, ${m.a.y.toFixed(2)}) to (${m.b.x.toFixed(2)}, ${m.b.y.toFixed(2)})`;
}

// ---------------------------------------------------------------- start up

function bind() {
  // the admin token: set when the field changes, forgotten with its button; a running job the
  // page could not list without it is found again
  if (hasToken()) $('admin-token').placeholder = 'set for this tab; type to replace';
  $('admin-token').addEventListener('change', () => {
    setToken($('admin-token').value);
    reattachTraining();
  });
  $('admin-token-forget').addEventListener('click', () => {
    $('admin-token').value = '';
    $('admin-token').placeholder = "the server's --admin-token";
    setToken('');
  });
  $('time-slider').addEventListener('input', (ev) => {
    ui.time = Number(ev.target.value);
    showTime(PLANNERS.map((p) => [p, ui.plans[p]]).filter(([, r]) => r && r.found && r.times && r.times.length));
    redraw();
  });
  bindModels(ui, planSoon);
  bindTraining(ui);
  bindHistory(ui, store);
  bindLibrary(ui, store, renderResults);
  store.subscribe((scene, why) => {
    recordEdit(why);
    // the paths on screen are for the scene before this edit until new ones arrive
    ui.stale = Object.keys(ui.plans).length > 0;
    if (why === 'preset' || why === 'import' || why === 'resize' || why === 'load' || why === 'new') {
      // what was planned, zoned and priced for the old grid goes with it (a new scene's
      // replaceScene has done so already)
      if (why === 'resize') forgetPlans();
      refit(why !== 'resize');
    } else redraw();
    // a notice is about the edit that made it: a new scene, or Undo back to the stored map,
    // leaves nothing it speaks of
    if (why === 'preset' || why === 'import' || why === 'load' || why === 'new') showNotice('');
    else if ((why === 'undo' || why === 'redo') && store.scene.mapName) showNotice('');
    if (store.copiedFrom) {
      showNotice(`Painting made an edited copy of the stored map ${store.copiedFrom}: plans now send this grid (Undo returns to the stored map).`);
      store.copiedFrom = null;
    }
    if (why === 'undo' || why === 'resize' || why === 'paint') syncStoredMapPicker();
    syncSceneControls();
    planSoon();
  });
  const c = $('scene-canvas');
  c.addEventListener('pointerdown', onDown);
  c.addEventListener('pointermove', onMove);
  c.addEventListener('pointerup', onUp);
  c.addEventListener('pointercancel', onUp);
  c.addEventListener('pointerleave', () => {
    // a measured line's figures stay while it is shown
    if (!(ui.tool === 'measure' && ui.measure)) $('readout').textContent = '';
  });
  // the keyboard's cell cursor shows while the map has the focus
  c.addEventListener('focus', redraw);
  c.addEventListener('blur', redraw);
  c.addEventListener(
    'wheel',
    (ev) => {
      ev.preventDefault();
      zoom(Math.exp(-ev.deltaY * 0.0015), pointer(ev));
    },
    { passive: false },
  );
  $('zoom-in').addEventListener('click', () => zoom(1.25));
  $('zoom-out').addEventListener('click', () => zoom(0.8));
  $('zoom-fit').addEventListener('click', () => {
    renderer.resetView();
    redraw();
  });
  $('undo').addEventListener('click', () => undoRedo(ui.undo, ui.redo));
  $('redo').addEventListener('click', () => undoRedo(ui.redo, ui.undo));
  document.addEventListener('keydown', onKey);
  $('show-shortcuts').addEventListener('click', openShortcuts);
  for (const r of document.querySelectorAll('input[name=tool]')) {
    r.addEventListener('change', () => {
      ui.tool = r.value;
      // another tool's cursor starts on what that tool moves; a measured line goes with its tool
      ui.cursor = null;
      if (ui.tool !== 'measure' && ui.measure) {
        ui.measure = null;
        redraw();
      }
      $('hint').textContent = HINTS[ui.tool];
      c.classList.toggle('look', ui.tool === 'look');
    });
  }
  // on a touch screen no tool is active at first, so the page scrolls past the map
  if (window.matchMedia('(pointer: coarse)').matches) setTool('look');
  $('hint').textContent = HINTS[ui.tool];
  $('preset').addEventListener('change', () => {
    const o = $('preset').selectedOptions[0];
    $('preset-about').textContent = o ? o.dataset.description : '';
  });
  // a preset loads when it is chosen; the button loads it again (after edits)
  $('preset').addEventListener('change', () => loadPreset($('preset').value));
  $('load-preset').addEventListener('click', () => loadPreset($('preset').value));
  $('new-scene').addEventListener('click', newScene);
  // start and goal from the keyboard; the server says what is wrong with a bad pose
  $('pose-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    const ids = ['start-x', 'start-y', 'start-yaw', 'goal-x', 'goal-y'];
    // an empty field is not 0: Number('') would put the start at the origin
    const v = ids.map((id) => ($(id).value.trim() === '' ? NaN : Number($(id).value)));
    if (!v.every(Number.isFinite)) {
      showError($('scene-error'), new Error('start and goal need numbers'));
      return;
    }
    showError($('scene-error'), null);
    store.setStart(v[0], v[1], (v[2] * Math.PI) / 180);
    store.setGoal(v[3], v[4]);
  });
  // the goal's heading: degrees, or empty for any
  $('goal-yaw').addEventListener('change', () => {
    const v = $('goal-yaw').value.trim();
    if (v === '') store.setGoalYaw(null);
    else if (Number.isFinite(Number(v))) store.setGoalYaw((Number(v) * Math.PI) / 180);
  });
  $('start-yaw').addEventListener('change', () => {
    const d = Number($('start-yaw').value);
    if (Number.isFinite(d)) store.setStart(store.scene.start.x, store.scene.start.y, (d * Math.PI) / 180);
  });
  $('size-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    const w = Number($('map-width').value);
    const h = Number($('map-height').value);
    const r = Number($('map-res').value);
    if (!(Number.isInteger(w) && Number.isInteger(h) && w >= 2 && h >= 2 && r > 0)) {
      showError($('size-error'), new Error('width and height must be whole numbers ≥ 2 and the resolution > 0'));
      return;
    }
    showError($('size-error'), null);
    const moved = store.resize(w, h, r);
    if (moved.length) showNotice(`The new size left ${moved.join(' and ')} off the map: moved onto it.`);
  });
  $('add-person').addEventListener('click', () => {
    const g = store.scene.goal;
    const r = store.map.resolution;
    // beside the goal, facing it, like a person added on the map
    ui.selected = store.addPerson(g.x + 2 * Math.max(r, 0.5), g.y, Math.PI);
  });
  $('export').addEventListener('click', exportScene);
  $('export-paths').addEventListener('click', () => download('paths.json', `${JSON.stringify(navPaths(ui.plans), null, 2)}\n`, 'application/json'));
  $('export-csv').addEventListener('click', () => download('paths.csv', plansCsv(ui.plans), 'text/csv'));
  $('stored-map').addEventListener('change', () => loadStoredMap($('stored-map').value));
  $('robot').addEventListener('change', planSoon);
  for (const id of ['time-aware', 'allow-wait', 'prediction-horizon', 'time-step']) $(id).addEventListener('change', planSoon);
  $('stored-map').addEventListener('focus', loadStoredMaps);
  $('import').addEventListener('change', async () => {
    const files = [...$('import').files];
    $('import').value = '';
    if (files.length) await importFiles(files);
  });
  $('plan').addEventListener('click', planAll);
  for (const id of ['show-zone', 'cost-path-only']) $(id).addEventListener('change', redraw);
  $('show-cost').addEventListener('change', () => {
    redraw();
    if ($('show-cost').checked) planAll();
  });
  $('cost-layer').addEventListener('change', () => {
    const cp = $('cost-planner').value;
    if (ui.plans[cp] && ui.plans[cp].cost_map) ui.costMap = layerCostMap(ui.plans[cp], $('cost-layer').value);
    redraw();
  });
  $('cost-planner').addEventListener('change', () => {
    ui.costMap = null;
    if ($('show-cost').checked) planAll();
    else redraw();
  });
  // the map's column changes width (the splitter, the panels' toggle, the window): refit
  layout = bindLayout(() => refit());
  let resizeTimer = null;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(refit, 100);
  });
}

async function main() {
  bind();
  drawColourScale($('cost-scale'));
  api
    .ready()
    .then((r) => ($('server-status').textContent = `server ${r.status}`))
    .catch(() => checkHealth());
  await Promise.all([loadModels(), loadKnobs(), loadPlanners()]);
  // the server's own bounds for the form fields: its OpenAPI document carries them
  const doc = await fetch('/openapi.json').then((r) => r.json()).catch(() => null);
  if (doc) {
    loadTrainingLimits(doc);
    loadPlanLimits(doc);
  }
  const [presets] = await Promise.all([loadPresetList(), loadScenarios(), loadStoredMaps(), reattachTraining()]);
  if (presets.length) await loadPreset(presets[0].name);
  // for the console and the browser tests: the scene, the drawing and the page state
  window.hplsv = { store, renderer, ui, planAll, redraw, marks: { stepAt, zonesAt }, colours: { COLOURS, WALL, contrast, costColour }, at: { poseAt, predictedAt } };
  document.body.dataset.ready = 'true';
}

main();
