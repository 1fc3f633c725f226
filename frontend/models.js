// models.js — what the model picker says about each model before it is used: its role, its
// training steps and a summary of the evaluation in its card.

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

/** The picker's one line for a model: id, layers, role, steps and evaluation. */
export function optionLabel(m) {
  const role = m.default ? `default for ${m.default_for.join(', ')}` : 'candidate';
  const s = evalSummary(m.card);
  const steps = m.card.training && m.card.training.steps;
  const ev = s ? ` · breaks norms on ${pct(s.cut)} (A* ${pct(s.astarCut)})` : ' · not evaluated';
  return `${m.card.id} [${m.scenarios.join('+')}] ${m.available ? role : `${role}, unavailable`} · ${shortCount(steps)} steps${ev}`;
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
      const role = m.default ? `default: ${m.default_for.join(', ')}` : 'candidate';
      th.innerHTML = '<span class="id"></span><span class="small"></span>';
      th.firstChild.textContent = m.card.id;
      th.lastChild.textContent = `${m.scenarios.join('+')} · ${m.available ? role : `${role}, unavailable`} · ` +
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
