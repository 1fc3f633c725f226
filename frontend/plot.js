// plot.js — a small line plot on a canvas: learning curves (return and social penalty per
// episode against environment steps), two series on their own y axes.

function niceRange(values) {
  let lo = Math.min(...values);
  let hi = Math.max(...values);
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-9) {
    lo -= 1;
    hi += 1;
  }
  const pad = (hi - lo) * 0.08;
  return [lo - pad, hi + pad];
}

function fmt(v) {
  const a = Math.abs(v);
  if (a >= 1e6) return `${(v / 1e6).toFixed(1)}M`;
  if (a >= 1e3) return `${(v / 1e3).toFixed(0)}k`;
  if (a >= 10) return v.toFixed(0);
  return v.toFixed(1);
}

/**
 * Draws `points` (objects with `step` and the series' keys) on `canvas`.
 * `series`: [{ key, label, colour }], the first on the left axis, the second on the right.
 */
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
  const B = 20;
  const w = cssW - L - R;
  const h = cssH - T - B;
  ctx.strokeStyle = '#999';
  ctx.strokeRect(L + 0.5, T + 0.5, w, h);
  const xmax = Math.max(totalSteps || 0, ...points.map((p) => p.step), 1);
  const X = (s) => L + (s / xmax) * w;
  ctx.fillStyle = '#555';
  ctx.textAlign = 'center';
  ctx.fillText('0', L, T + h + 14);
  ctx.fillText(`${fmt(xmax)} steps`, L + w - 20, T + h + 14);
  if (!points.length) {
    ctx.fillText('no points yet', L + w / 2, T + h / 2);
    return;
  }
  series.forEach((s, n) => {
    const vals = points.map((p) => p[s.key]).filter(Number.isFinite);
    const [lo, hi] = niceRange(vals);
    const Y = (v) => T + h - ((v - lo) / (hi - lo)) * h;
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = 1.8;
    ctx.beginPath();
    points.forEach((p, k) => {
      const x = X(p.step);
      const y = Y(p[s.key]);
      if (k === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    });
    ctx.stroke();
    ctx.fillStyle = s.colour;
    ctx.textAlign = n === 0 ? 'right' : 'left';
    const ax = n === 0 ? L - 4 : L + w + 4;
    ctx.fillText(fmt(hi), ax, T + 10);
    ctx.fillText(fmt(lo), ax, T + h);
    ctx.textAlign = n === 0 ? 'left' : 'right';
    ctx.fillText(s.label, n === 0 ? L : L + w, T - 5);
  });
}
