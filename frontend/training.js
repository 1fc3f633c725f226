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
  ui.trainCap = null;
  drawCurve($('train-curve'), [], CURVE_SERIES.slice(0, 1), 0);
  $('train-form').addEventListener('submit', startTraining);
  // a stale error goes as soon as the entry is valid again
  for (const id of ['train-steps', 'train-seed']) {
    $(id).addEventListener('input', () => {
      if (!formProblem()) showError($('train-error'), null);
    });
  }
  $('train-cancel').addEventListener('click', cancelTraining);
  $('train-use').addEventListener('click', () => {
    if (ui.job) useModel(ui.job.model_id);
  });
}

/**
 * This server's cap on training steps, from its own OpenAPI document (the served document
 * carries its `--max-train-steps`); the form's bound and its message say it.
 */
export function loadTrainingLimits(doc) {
  try {
    const steps = doc.components.schemas.TrainOverrides.properties.steps;
    ui.trainCap = { min: steps.minimum ?? 1, max: steps.maximum ?? null };
    const input = $('train-steps');
    input.min = String(ui.trainCap.min);
    if (ui.trainCap.max != null) {
      input.max = String(ui.trainCap.max);
      input.title = `${ui.trainCap.min.toLocaleString('en')} to ${ui.trainCap.max.toLocaleString('en')} steps on this server`;
      if (Number(input.value) > ui.trainCap.max) input.value = String(ui.trainCap.max);
    }
  } catch {
    // without the document the server still says what is wrong
  }
}

/** What is wrong with the form, in words, or null. */
function formProblem() {
  const steps = Number($('train-steps').value);
  const seed = Number($('train-seed').value);
  const cap = ui.trainCap && ui.trainCap.max;
  if ($('train-steps').value.trim() === '' || !Number.isInteger(steps) || steps < 1) return 'Steps must be a whole number of at least 1.';
  if (cap != null && steps > cap) return `Steps: this server trains at most ${cap.toLocaleString('en')} steps per job.`;
  if ($('train-seed').value.trim() === '' || !Number.isInteger(seed) || seed < 0) return 'Seed must be a whole number, 0 or more.';
  return null;
}

/**
 * Finds a job still running on the server (after a reload, or one started elsewhere) and
 * follows it: its progress, its stream and Cancel come back. The list of jobs is authorised:
 * where this page may not read it, it may not train either, and nothing is shown.
 */
export async function reattachTraining() {
  let jobs;
  try {
    jobs = await api.jobs();
  } catch {
    return null;
  }
  const running = jobs.filter((j) => j.state === 'running');
  const job = running[running.length - 1];
  if (!job) return null;
  ui.curve = [...(job.curve || [])];
  renderJob(job);
  followJob(job.id);
  return job;
}

function renderJob(job) {
  ui.job = job;
  const p = job.progress;
  const frac = p.total_steps ? p.step / p.total_steps : 0;
  $('train-progress').value = job.state === 'succeeded' ? 1 : frac;
  // after the last step the job evaluates its model and writes the card and the ONNX file
  const ending = job.state === 'running' && p.total_steps > 0 && p.step >= p.total_steps;
  const eta = ending ? ' — all steps done: evaluating the model and writing its card…' : job.state === 'running' ? `, ETA ${Math.ceil(p.eta_s)} s` : '';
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
  const problem = formProblem();
  if (problem) {
    showError($('train-error'), new Error(problem));
    return;
  }
  const steps = Number($('train-steps').value);
  const seed = Number($('train-seed').value);
  const body = { scenario: $('train-scenario').value, seed, config: { steps } };
  try {
    const { job } = await api.startTraining(body);
    ui.curve = [...(job.curve || [])];
    renderJob(job);
    followJob(job.id);
  } catch (e) {
    // one job at a time: the one running is followed instead
    if (e.status === 409 && (await reattachTraining())) {
      showError($('train-error'), new Error('A job is already running on this server; it is shown below. Cancel it to start another.'));
      return;
    }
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

