// models.js — the model panel: the picker, what it says about each model before it is used
// (its role, its training steps, a summary of its card's evaluation), the card, w and k_thresh.

import { api } from './api.js';
import { $, showError, escapeHtml } from './dom.js';
import { drawCurve, CURVE_SERIES } from './plot.js';

/**
 * The card's evaluation in a few figures: over the sets the card evaluates hplsv on, the mean
 * share of paths that break a norm (hplsv, and plain A* on the same sets), the mean length
 * against the oracle, and how many sets and cases that is. null when the card has no rows.
 */
export function evalSummary(card) {
  const rows = (card.evaluation && card.evaluation.rows) || [];
  const mine = rows.filter((r) => r.planner === 'hplsv' && typeof r.cut_pct === 'number');
  if (!mine.length) return null;
  const sets = new Set(mine.map((r) => r.set));
  const astar = rows.filter((r) => r.planner === 'astar' && sets.has(r.set) && typeof r.cut_pct === 'number');
  const mean = (xs) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : null);
  return {
    sets: sets.size,
    cases: mine.reduce((a, r) => a + (r.cases || 0), 0),
    cut: mean(mine.map((r) => r.cut_pct)),
    astarCut: mean(astar.map((r) => r.cut_pct)),
    length: mean(mine.map((r) => r.length_vs_oracle).filter((v) => typeof v === 'number')),
  };
}

/** 1200000 → "1.2M", 20000 → "20k". */
export function shortCount(n) {
  if (typeof n !== 'number') return '–';
  if (n >= 1e6) return `${+(n / 1e6).toFixed(2)}M`;
  if (n >= 1e3) return `${+(n / 1e3).toFixed(1)}k`;
  return String(n);
}

const pct = (v) => (v == null ? '–' : `${v.toFixed(v < 10 ? 1 : 0)} %`);

/** A model's role: "default for queue", "candidate", and whether it cannot run now. */
function roleOf(m) {
  const role = m.default ? `default for ${m.default_for.join(', ')}` : 'candidate';
  return m.available ? role : `${role}, unavailable`;
}

/** The picker's one line for a model: id, layers, role, steps and evaluation. */
export function optionLabel(m) {
  const s = evalSummary(m.card);
  const steps = m.card.training && m.card.training.steps;
  const ev = s ? ` · breaks norms on ${pct(s.cut)} (A* ${pct(s.astarCut)})` : ' · not evaluated';
  return `${m.card.id} [${m.scenarios.join('+')}] ${roleOf(m)} · ${shortCount(steps)} steps${ev}`;
}

/**
 * The table of every model beside the picker: one row each, the one in use marked, a button to
 * use any other. `onUse(id)` is called with the model picked.
 */
export function renderModelTable(table, models, current, onUse) {
  const body = table.querySelector('tbody');
  body.replaceChildren(
    ...models.map((m) => {
      const tr = document.createElement('tr');
      tr.dataset.model = m.card.id;
      const s = evalSummary(m.card);
      // no model picked: each scenario's default is in use
      const inUse = m.card.id === current;
      if (inUse || (!current && m.default)) tr.setAttribute('aria-current', 'true');
      const th = document.createElement('th');
      th.scope = 'row';
      th.innerHTML = '<span class="id"></span><span class="small"></span>';
      th.firstChild.textContent = m.card.id;
      th.lastChild.textContent = `${m.scenarios.join('+')} · ${roleOf(m)} · ` +
        (s ? `${s.sets} sets, ${s.cases} cases` : 'not evaluated');
      const cells = [
        shortCount(m.card.training && m.card.training.steps),
        s ? pct(s.cut).replace(' ', '') : '–',
        s ? pct(s.astarCut).replace(' ', '') : '–',
        s && s.length != null ? s.length.toFixed(3) : '–',
      ];
      tr.appendChild(th);
      for (const c of cells) {
        const td = document.createElement('td');
        td.textContent = c;
        tr.appendChild(td);
      }
      const td = document.createElement('td');
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = inUse ? 'in use' : 'Use';
      // a default in use for its layer is picked here to price every layer alone
      b.title = !current && m.default ? `price every layer with ${m.card.id} alone` : `plan with ${m.card.id}`;
      b.disabled = inUse || !m.available;
      b.setAttribute('aria-label', `use ${m.card.id}`);
      b.addEventListener('click', () => onUse(m.card.id));
      td.appendChild(b);
      tr.appendChild(td);
      return tr;
    }),
  );
}

// ---------------------------------------------------------------- the panel

// the page's state and its planner, set once by bindModels
let ctx = null;

/** Wires the model panel: `ui` is the page's state, `planSoon` re-plans after a change. */
export function bindModels(ui, planSoon) {
  ctx = { ui, planSoon };
  $('model').addEventListener('change', () => useModel($('model').value));
  $('w').addEventListener('input', () => {
    ui.params.w = Number($('w').value);
    syncParamControls();
    planSoon();
  });
  $('k-thresh').addEventListener('input', () => {
    ui.params.k_thresh = Number($('k-thresh').value);
    syncParamControls();
    planSoon();
  });
  $('reset-params').addEventListener('click', () => {
    ui.params = { w: null, k_thresh: null };
    syncParamControls();
    planSoon();
  });
}

export async function loadModels(pick) {
  try {
    const list = await api.models();
    ctx.ui.models = list.models;
    ctx.ui.firstDefault = list.default;
    const sel = $('model');
    const keep = pick || sel.value;
    // the default first, then the candidates; a candidate picked here is sent by name with
    // this page's plans only, so it changes nothing for anyone else
    const ordered = [...list.models].sort((a, b) => (b.default === true) - (a.default === true));
    const defaults = Object.entries(list.defaults || {});
    // no model named: the server prices each scenario present with that scenario's default
    const layered = document.createElement('option');
    layered.value = '';
    layered.textContent = `each scenario's default (${defaults.map(([s, id]) => `${s}: ${id}`).join(', ') || 'none set'})`;
    sel.replaceChildren(
      layered,
      ...ordered.map((m) => {
        const o = document.createElement('option');
        o.value = m.card.id;
        o.textContent = optionLabel(m);
        return o;
      }),
    );
    $('model-role').textContent = list.default
      ? `Defaults for everyone: ${defaults.map(([s, id]) => `${s} → ${id}`).join(', ')}. Picking one model (a candidate, or one default for every layer) changes only the plans of this page.`
      : 'No default model is set: pick one to plan with hplsv.';
    if (!list.models.length) {
      const o = document.createElement('option');
      o.value = '';
      o.textContent = 'no model installed';
      sel.appendChild(o);
    }
    if (keep && list.models.some((m) => m.card.id === keep)) sel.value = keep;
    ctx.ui.orderedModels = ordered;
    showError($('model-error'), null);
    await showCard();
  } catch (e) {
    showError($('model-error'), e);
  }
}

function card() {
  // with each scenario's default, the card shown is the first default's
  const id = $('model').value || ctx.ui.firstDefault;
  const m = ctx.ui.models.find((x) => x.card.id === id);
  return m ? m.card : null;
}

export function syncParamControls() {
  const c = card();
  const w = ctx.ui.params.w ?? (c ? c.w : 10);
  const k = ctx.ui.params.k_thresh ?? (c ? c.k_thresh : 0.5);
  $('w').value = w;
  $('k-thresh').value = k;
  $('w-out').textContent = `${Number(w).toFixed(1)}${ctx.ui.params.w == null ? ' (card)' : ''}`;
  // unset, a lattice plan's search reads the learned layer's per-cell floor, no h_s
  // threshold; the card's serves space-time plans only
  $('k-thresh-out').textContent =
    ctx.ui.params.k_thresh == null ? 'off (floor)' : Number(k).toFixed(2);
}

/** Picks a model for this page's plans, as the picker does. */
export async function useModel(id) {
  $('model').value = id;
  ctx.ui.params = { w: null, k_thresh: null };
  await showCard();
  ctx.planSoon();
}

export async function showCard() {
  syncParamControls();
  renderModelTable($('model-table'), ctx.ui.orderedModels || [], $('model').value, useModel);
  const el = $('card');
  const c = card();
  if (!c) {
    el.replaceChildren();
    return;
  }
  const t = c.training || {};
  const rows = (c.evaluation && c.evaluation.rows) || [];
  const fmt = (v, d = 0) => (typeof v === 'number' ? v.toLocaleString('en', { maximumFractionDigits: d }) : '–');
  el.innerHTML = `
    <p class="small">${escapeHtml(c.description || '')}</p>
    <h3>Training</h3>
    <table aria-label="Training figures"><tbody>
      <tr><th scope="row">environment steps</th><td>${fmt(t.steps)}</td></tr>
      <tr><th scope="row">episodes</th><td>${fmt(t.episodes)}</td></tr>
      <tr><th scope="row">wall time</th><td>${fmt(t.wall_time_s, 1)} s</td></tr>
      <tr><th scope="row">steps / s</th><td>${fmt(t.env_steps_per_s)}</td></tr>
      <tr><th scope="row">updates / s</th><td>${fmt(t.updates_per_s)}</td></tr>
      <tr><th scope="row">seed</th><td>${fmt(t.seed)}</td></tr>
      <tr><th scope="row">defaults</th><td>w ${c.w}, k<sub>thresh</sub> ${c.k_thresh}, k<sub>s</sub> ${c.k_s}</td></tr>
    </tbody></table>
    <canvas class="curve" id="card-curve" aria-label="Learning curve of ${escapeHtml(c.id)}"></canvas>
    <h3>Evaluation ${c.evaluation && c.evaluation.command ? `<span class="small">(${escapeHtml(c.evaluation.command)})</span>` : ''}</h3>
    ${rows.length ? `<div class="scroll"><table aria-label="Evaluation"><thead><tr><th scope="col">set</th><th scope="col">planner</th><th scope="col">cut %</th><th scope="col">length vs oracle</th><th scope="col">found %</th></tr></thead><tbody>
      ${rows.map((r) => `<tr><td>${escapeHtml(r.set)}</td><td>${escapeHtml(r.planner)}</td><td>${fmt(r.cut_pct, 1)}</td><td>${fmt(r.length_vs_oracle, 3)}</td><td>${fmt(r.found_pct, 1)}</td></tr>`).join('')}
    </tbody></table></div>` : `<p class="small">${escapeHtml((c.evaluation && (c.evaluation.skipped || c.evaluation.note)) || 'no evaluation in the card')}</p>`}`;
  drawCurve($('card-curve'), t.learning_curve || [], CURVE_SERIES, t.steps);
}
