// marks.js — what a plan says about time and norms, drawn on its path: a tick every second
// of the robot's time, where it waits and for how long, and each pose that breaks a norm;
// and which time step of a space-time plan the time slider is on.

/** The time step of a space-time plan that holds at time t, as the server reads it
 * (`lattice::slice_of`: the nearest step, the last one for every time after it). */
export function stepAt(predictions, t) {
  if (!predictions || !predictions.length) return null;
  const dt = predictions.length > 1 ? predictions[1].t - predictions[0].t : 1;
  return Math.min(predictions.length - 1, Math.max(0, Math.round(t / dt)));
}

/** The zones a plan read at time t: its time step's in a space-time plan, else its layers'. */
export function zonesAt(plan, t) {
  const k = t == null ? null : stepAt(plan.predictions, t);
  if (k == null || !plan.predictions[k].zones || !plan.predictions[k].zones.length) return plan.layers;
  return plan.predictions[k].zones;
}

/** The social cost a plan read at time t, when it carries one for that step (step 0's is its
 * `cost_map`): `{ data, step, t }`, or null for the plan's own first one. */
export function costAt(plan, t) {
  const k = t == null ? null : stepAt(plan.predictions, t);
  if (!k) return null;
  const c = plan.predictions[k].cost_map;
  return c ? { data: c, step: k, t: plan.predictions[k].t } : null;
}

/** Where a path waits: `[{ index, seconds }]` for each run of one pose repeated (a wait of a
 * space-time plan; a turn on the spot changes the heading, and is no wait). */
export function waitsOf(path, times) {
  const out = [];
  for (let n = 1; n < path.length; n++) {
    const a = path[n - 1];
    const b = path[n];
    if (a.x !== b.x || a.y !== b.y || a.yaw !== b.yaw) continue;
    const last = out.at(-1);
    if (last && last.end === n - 1) {
      last.seconds += times[n] - times[n - 1];
      last.end = n;
    } else {
      out.push({ index: n - 1, end: n, seconds: times[n] - times[n - 1] });
    }
  }
  return out;
}

/** Where a path is at each whole second of its time, to its end: `[{ x, y, s }]`. */
export function ticksOf(path, times) {
  const out = [];
  const end = times.at(-1) || 0;
  let n = 0;
  for (let s = 1; s <= end + 1e-9; s++) {
    while (n + 1 < times.length && times[n + 1] < s) n++;
    const a = path[n];
    const b = path[Math.min(n + 1, path.length - 1)];
    const span = times[Math.min(n + 1, times.length - 1)] - times[n];
    const f = span > 0 ? Math.min(1, Math.max(0, (s - times[n]) / span)) : 0;
    out.push({ x: a.x + (b.x - a.x) * f, y: a.y + (b.y - a.y) * f, s });
  }
  return out;
}

/** The poses of a plan that break a norm, each with its scenario: `[{ index, scenario }]`. */
export function violationsOf(plan) {
  const out = [];
  for (const l of plan.layers || []) for (const index of l.violation_poses || []) out.push({ index, scenario: l.scenario });
  return out;
}

/** Whether a label at canvas point c is clear of those drawn already in this redraw (paths
 * that run together would write "5 s" over one another): it takes the place if so. */
function roomFor(renderer, c) {
  const taken = renderer.labelsDrawn || (renderer.labelsDrawn = []);
  if (taken.some((q) => Math.abs(q.x - c.x) < 30 && Math.abs(q.y - c.y) < 14)) return false;
  taken.push({ x: c.x, y: c.y });
  return true;
}

/** The colour a broken norm is marked in: red, outlined white, on any map or cost. */
export const BROKEN = '#d7191c';

/**
 * Draws a plan's marks with `renderer` (draw.js): ticks (every 1 s, labelled every 5 s), waits
 * (a dashed ring and its seconds) and broken norms (a cross).
 * Returns what it drew, for the page's tests: `{ ticks, waits, violations }`.
 */
export function drawMarks(renderer, plan, colour) {
  const ctx = renderer.ctx;
  const drawn = { ticks: 0, waits: 0, violations: 0 };
  if (!plan.found || !plan.path.length) return drawn;
  ctx.save();
  ctx.font = '11px sans-serif';
  if (plan.times && plan.times.length === plan.path.length) {
    const ticks = ticksOf(plan.path, plan.times);
    for (const k of ticks) {
      const c = renderer.toCanvas(k.x, k.y);
      ctx.fillStyle = colour;
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(c.x, c.y, 3, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      if (k.s % 5 === 0 && roomFor(renderer, c)) {
        ctx.lineWidth = 3;
        ctx.strokeText(`${k.s} s`, c.x + 5, c.y + 12);
        ctx.fillStyle = '#1d232b';
        ctx.fillText(`${k.s} s`, c.x + 5, c.y + 12);
      }
      drawn.ticks++;
    }
    for (const w of waitsOf(plan.path, plan.times)) {
      const p = plan.path[w.index];
      const c = renderer.toCanvas(p.x, p.y);
      ctx.strokeStyle = colour;
      ctx.lineWidth = 2.5;
      ctx.setLineDash([2, 2]);
      ctx.beginPath();
      ctx.arc(c.x, c.y, 9, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
      const label = `${w.seconds.toFixed(1)} s`;
      if (roomFor(renderer, { x: c.x + 6, y: c.y - 20 })) {
        ctx.lineWidth = 3;
        ctx.strokeStyle = '#fff';
        ctx.strokeText(label, c.x + 11, c.y - 8);
        ctx.fillStyle = '#1d232b';
        ctx.fillText(label, c.x + 11, c.y - 8);
      }
      drawn.waits++;
    }
  }
  for (const v of violationsOf(plan)) {
    const p = plan.path[v.index];
    if (!p) continue;
    const c = renderer.toCanvas(p.x, p.y);
    const h = 5;
    ctx.lineCap = 'round';
    for (const [width, style] of [[5, '#fff'], [2.5, BROKEN]]) {
      ctx.strokeStyle = style;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(c.x - h, c.y - h);
      ctx.lineTo(c.x + h, c.y + h);
      ctx.moveTo(c.x + h, c.y - h);
      ctx.lineTo(c.x - h, c.y + h);
      ctx.stroke();
    }
    drawn.violations++;
  }
  ctx.restore();
  return drawn;
}
