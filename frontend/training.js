// training.js — the Train panel: start a job, follow its progress (SSE), cancel it, and use the
// model it installs.

import { api } from './api.js';
import { $, showError } from './dom.js';
import { drawCurve, CURVE_SERIES } from './plot.js';
import { loadModels, useModel } from './models.js';

// the page's state (the job followed and its curve live in it: ui.job, ui.curve)
let ui = null;

/** Wires the Train panel to the page's state `ui`. */
export function bindTraining(state) {
  ui = state;
  ui.curve = [];
  drawCurve($('train-curve'), [], CURVE_SERIES.slice(0, 1), 0);
  $('train-form').addEventListener('submit', startTraining);
  $('train-cancel').addEventListener('click', cancelTraining);
  $('train-use').addEventListener('click', () => {
    if (ui.job) useModel(ui.job.model_id);
  });
}

function renderJob(job) {
  ui.job = job;
  const p = job.progress;
  const frac = p.total_steps ? p.step / p.total_steps : 0;
  $('train-progress').value = job.state === 'succeeded' ? 1 : frac;
  const eta = job.state === 'running' ? `, ETA ${Math.ceil(p.eta_s)} s` : '';
  $('train-status').textContent =
    `Job ${job.id} (${job.model_id}): ${job.state} — step ${p.step.toLocaleString('en')} / ${p.total_steps.toLocaleString('en')}` +
    `, ${p.episodes} episodes, ε ${p.epsilon.toFixed(2)}, return ${p.mean_return.toFixed(2)}, zone steps ${p.social_penalty.toFixed(2)}, loss ${p.loss.toFixed(4)}${eta}` +
    (job.error ? ` — ${job.error}` : '');
  drawCurve($('train-curve'), ui.curve, CURVE_SERIES, p.total_steps);
  $('train-cancel').disabled = job.state !== 'running';
  $('train-start').disabled = job.state === 'running';
}

async function startTraining(ev) {
  ev.preventDefault();
  showError($('train-error'), null);
  $('train-use').hidden = true;
  const steps = Number($('train-steps').value);
  const seed = Number($('train-seed').value);
  const body = { scenario: $('train-scenario').value, seed, config: { steps } };
  try {
    const { job } = await api.startTraining(body);
    ui.curve = [...(job.curve || [])];
    renderJob(job);
    followJob(job.id);
  } catch (e) {
    showError($('train-error'), e);
  }
}

function followJob(id) {
  if (ui.stopFollow) ui.stopFollow();
  ui.stopFollow = api.follow(
    id,
    (job) => {
      for (const pt of job.curve || []) {
        if (!ui.curve.length || ui.curve[ui.curve.length - 1].step < pt.step) ui.curve.push(pt);
      }
      renderJob(job);
    },
    async (job) => {
      ui.stopFollow = null;
      renderJob(job);
      if (job.state === 'succeeded') {
        await loadModels();
        const b = $('train-use');
        b.hidden = false;
        b.textContent = `Use the new model ${job.model_id}`;
      } else if (job.state === 'failed') {
        showError($('train-error'), new Error(`training failed: ${job.error || 'unknown error'}`));
      }
    },
    (e) => showError($('train-error'), e),
  );
}

async function cancelTraining() {
  if (!ui.job) return;
  const id = ui.job.id;
  $('train-cancel').disabled = true;
  try {
    // the DELETE answers "running" (cancelling); the final state comes by the event stream,
    // possibly before this answer, so the answer must not overwrite it
    await api.cancelJob(id);
    if (ui.job.id === id && ui.job.state === 'running') {
      $('train-status').textContent += ' — cancelling…';
    }
  } catch (e) {
    showError($('train-error'), e);
    if (ui.job.state === 'running') $('train-cancel').disabled = false;
  }
}

