// plot.js — a small line plot on a canvas: learning curves (return and social penalty per
// episode against environment steps), two series on their own y axes, with ticks, grid lines
// and a moving average over the raw points.

/** About `n` round tick values (1, 2 or 5 × 10^k apart) covering [lo, hi]. */
export function niceTicks(lo, hi, n = 4) {
  const span = hi - lo || 1;
  const raw = span / n;
  const p10 = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((f) => f * p10).find((v) => v >= raw) || p10 * 10;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}

/** The trailing moving average of `vals` over `k` points (fewer at the start). */
export function movingAverage(vals, k) {
  const out = [];
  let sum = 0;
  for (let i = 0; i < vals.length; i++) {
    sum += vals[i];
    if (i >= k) sum -= vals[i - k];
    out.push(sum / Math.min(i + 1, k));
  }
  return out;
}

function range(values) {
  let lo = Math.min(...values);
  let hi = Math.max(...values);
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-9) {
    lo -= 1;
    hi += 1;
  }
  const pad = (hi - lo) * 0.08;
  // a count (zone steps) never goes below 0, so neither does its axis
  return [values.every((v) => v >= 0) ? Math.max(0, lo - pad) : lo - pad, hi + pad];
}

function fmt(v) {
  const a = Math.abs(v);
  if (a >= 1e6) return `${+(v / 1e6).toFixed(1)}M`;
  if (a >= 1e3) return `${+(v / 1e3).toFixed(1)}k`;
  if (a >= 10 || Number.isInteger(v)) return v.toFixed(0);
  return v.toFixed(1);
}

/**
 * Draws `points` (objects with `step` and the series' keys) on `canvas`.
 * `series`: [{ key, label, colour }], the first on the left axis, the second on the right.
 * Each series is drawn faint as measured and strong as a moving average (the legend says over
 * how many points). What was drawn is left in `canvas.dataset` for the browser tests.
 */
/** The curves the page draws: return per episode and zone steps per episode (its labels in a
 * darker vermillion, for text contrast). */
export const CURVE_SERIES = [
  { key: 'mean_return', label: 'return / ep.', colour: '#0072b2' },
  { key: 'social_penalty', label: 'zone steps / ep.', colour: '#d55e00', text: '#a94400' },
];

export function drawCurve(canvas, points, series, totalSteps) {
  const dpr = window.devicePixelRatio || 1;
  const cssW = canvas.clientWidth || 300;
  const cssH = canvas.clientHeight || 150;
  canvas.width = Math.round(cssW * dpr);
  canvas.height = Math.round(cssH * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, cssW, cssH);
  ctx.font = '11px system-ui, sans-serif';
  const L = 40;
  const R = series.length > 1 ? 40 : 10;
  const T = 18;
  const B = 30;
  const w = cssW - L - R;
  const h = cssH - T - B;
  const xmax = Math.max(totalSteps || 0, ...points.map((p) => p.step), 1);
  const X = (s) => L + (s / xmax) * w;
  // x axis: ticks, grid lines and its name
  const xt = niceTicks(0, xmax, 4);
  ctx.strokeStyle = '#e3e7eb';
  ctx.fillStyle = '#4a5561';
  ctx.textAlign = 'center';
  for (const t of xt) {
    ctx.beginPath();
    ctx.moveTo(X(t) + 0.5, T);
    ctx.lineTo(X(t) + 0.5, T + h);
    ctx.stroke();
    ctx.fillText(fmt(t), X(t), T + h + 12);
  }
  const k0 = Math.max(1, Math.round(points.length / 8));
  ctx.fillText(k0 > 1 ? `environment steps · bold: mean of ${k0} points` : 'environment steps', L + w / 2, T + h + 25);
  ctx.strokeStyle = '#8a949e';
  ctx.strokeRect(L + 0.5, T + 0.5, w, h);
  canvas.dataset.xticks = String(xt.length);
  if (!points.length) {
    ctx.fillText('no points yet', L + w / 2, T + h / 2);
    canvas.dataset.yticks = '0';
    return;
  }
  const k = k0;
  const yticks = [];
  series.forEach((s, n) => {
    const vals = points.map((p) => p[s.key]).filter(Number.isFinite);
    const [lo, hi] = range(vals);
    const Y = (v) => T + h - ((v - lo) / (hi - lo)) * h;
    // this axis's ticks (the first series also draws grid lines)
    const ticks = niceTicks(lo, hi, 5);
    yticks.push(ticks.length);
    ctx.textAlign = n === 0 ? 'right' : 'left';
    // text in the series' hue, dark enough to read (WCAG AA, 4.5:1 on white): `text` if given
    ctx.fillStyle = s.text || s.colour;
    for (const t of ticks) {
      if (n === 0) {
        ctx.strokeStyle = '#e3e7eb';
        ctx.beginPath();
        ctx.moveTo(L, Y(t) + 0.5);
        ctx.lineTo(L + w, Y(t) + 0.5);
        ctx.stroke();
      }
      ctx.fillText(fmt(t), n === 0 ? L - 4 : L + w + 4, Y(t) + 4);
    }
    const line = (ys, width, alpha) => {
      ctx.save();
      ctx.globalAlpha = alpha;
      ctx.strokeStyle = s.colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      points.forEach((p, i) => {
        if (i === 0) ctx.moveTo(X(p.step), Y(ys[i]));
        else ctx.lineTo(X(p.step), Y(ys[i]));
      });
      ctx.stroke();
      ctx.restore();
    };
    const raw = points.map((p) => p[s.key]);
    line(raw, 1, 0.35);
    line(movingAverage(raw, k), 2.2, 1);
    ctx.fillStyle = s.text || s.colour;
    ctx.textAlign = n === 0 ? 'left' : 'right';
    ctx.fillText(s.label, n === 0 ? L : L + w, T - 5);
    canvas.dataset[`lo${n}`] = String(lo);
  });
  canvas.dataset.yticks = yticks.join(',');
  // the colours text is drawn in, for the contrast test (the canvas is white)
  canvas.dataset.textColours = ['#4a5561', ...series.map((s) => s.text || s.colour)].join(',');
  canvas.dataset.smoothing = String(k);
}
