// draw.js — canvas drawing of a scene, its queue zone, a cost map and plans; world ↔ canvas
// coordinates and hit tests for the editor. Knows nothing of HTTP or page controls.

import { drawMarks } from './marks.js';

/** The server's planners, in its order (`GET /v1/planners`); filled by `setPlanners`. */
export const PLANNERS = [];

/** One colour per planner, used by paths, legend and table alike. */
// Okabe & Ito's colour-blind-safe set: told apart with any of the common colour vision
// deficiencies (red/green was astar/oracle before); the built-in planners keep theirs, and a
// planner the page does not know takes the next unused one
export const COLOURS = {
  astar: '#d55e00',
  proxemic: '#cc79a7',
  oracle: '#009e73',
  hplsv: '#0072b2',
};
const SPARE_COLOURS = ['#e69f00', '#56b4e9', '#000000', '#f0e442'];

/** Replaces the planner list with the server's names, giving each unknown one a colour. */
export function setPlanners(names) {
  PLANNERS.splice(0, PLANNERS.length, ...names);
  let spare = 0;
  for (const n of names) {
    if (!COLOURS[n]) COLOURS[n] = SPARE_COLOURS[spare++ % SPARE_COLOURS.length];
  }
}

const PERSON = '#6b4f2a';
/** Under the hatching of the cells people block, in the cost map. */
export const PERSON_CELL = '#efe7dc';
/**
 * Each scenario's zone colours (fill, edge): one line per scenario. A scenario the page does not
 * know yet is drawn in grey, so a new server-side scenario still shows.
 */
export const ZONE_STYLES = {
  queue: ['rgba(230, 80, 40, 0.28)', 'rgba(200, 60, 20, 0.9)'],
  groups: ['rgba(150, 60, 200, 0.25)', 'rgba(110, 40, 170, 0.9)'],
  walkers: ['rgba(20, 150, 160, 0.25)', 'rgba(10, 110, 120, 0.9)'],
};
const ZONE_OTHER = ['rgba(90, 90, 90, 0.22)', 'rgba(60, 60, 60, 0.9)'];
/** The fill and edge colours of a scenario's zone. */
export function zoneStyle(scenario) {
  return ZONE_STYLES[scenario] || ZONE_OTHER;
}

/** '#rrggbb' as [r, g, b, 255]. */
function rgbOf(hex) {
  return [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16)).concat(255);
}

/**
 * A one-pixel-a-cell image of a grid (cell (i, j) at column i, row height − 1 − j: the map's y
 * is up), its pixels set by `fill(k, pixels, offset)` for cell k = i + j × width; unset pixels
 * are transparent.
 */
function gridImage(width, height, fill) {
  const canvas = typeof OffscreenCanvas === 'function' ? new OffscreenCanvas(width, height) : Object.assign(document.createElement('canvas'), { width, height });
  const ctx = canvas.getContext('2d');
  const img = ctx.createImageData(width, height);
  const px = img.data;
  for (let j = 0; j < height; j++) {
    const row = (height - 1 - j) * width;
    for (let i = 0; i < width; i++) fill(i + j * width, px, (row + i) * 4);
  }
  ctx.putImageData(img, 0, 0);
  return canvas;
}

/** Occupied cells, unknown cells and cells of partial occupancy. */
export const WALL = '#1d232b';
export const UNKNOWN = '#c9d3dd';
export const PARTIAL = '#8a9099';
const UNKNOWN_RGBA = rgbOf(UNKNOWN);
const WALL_RGBA = rgbOf(WALL);
const PARTIAL_RGBA = rgbOf(PARTIAL);
/** A non-free cell's colour as [r, g, b, 255]: unknown (−1), an obstacle (≥ 65) or partial. */
function obstacleRgba(v) {
  return v < 0 ? UNKNOWN_RGBA : v >= 65 ? WALL_RGBA : PARTIAL_RGBA;
}

/**
 * The cost map's sequential scale: near-white (no cost) through yellow to orange-red (the most).
 * It ends well above the walls' luminance (contrast ≥ 3:1 against WALL, WCAG AA for graphics),
 * so a costly cell never reads as a wall; the browser tests check the ratio.
 */
const STOPS = [
  [0.0, [255, 255, 255]],
  [0.25, [254, 232, 160]],
  [0.5, [253, 174, 97]],
  [0.75, [244, 109, 67]],
  [1.0, [215, 48, 39]],
];

/** WCAG relative luminance of an sRGB colour ([r, g, b] 0–255 or '#rrggbb'). */
export function luminance(c) {
  const rgb = typeof c === 'string' ? [1, 3, 5].map((k) => parseInt(c.slice(k, k + 2), 16)) : c;
  const [r, g, b] = rgb.map((v) => {
    const x = v / 255;
    return x <= 0.03928 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4;
  });
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/** WCAG contrast ratio of two colours. */
export function contrast(a, b) {
  const [la, lb] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (la + 0.05) / (lb + 0.05);
}

export function costColour(c) {
  const v = Math.min(1, Math.max(0, c));
  for (let k = 1; k < STOPS.length; k++) {
    const [t1, c1] = STOPS[k];
    const [t0, c0] = STOPS[k - 1];
    if (v <= t1) {
      const f = (v - t0) / (t1 - t0);
      return c0.map((x, n) => Math.round(x + f * (c1[n] - x)));
    }
  }
  return STOPS[STOPS.length - 1][1];
}

/** Paints the colour scale into a small canvas, 0 on the left and 1 on the right. */
export function drawColourScale(canvas) {
  const ctx = canvas.getContext('2d');
  const { width, height } = canvas;
  for (let x = 0; x < width; x++) {
    const [r, g, b] = costColour(x / (width - 1));
    ctx.fillStyle = `rgb(${r},${g},${b})`;
    ctx.fillRect(x, 0, 1, height);
  }
  ctx.strokeStyle = '#888';
  ctx.strokeRect(0.5, 0.5, width - 1, height - 1);
}

export class Renderer {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.scale = 1; // pixels per metre
    this.pad = 8;
    // the view: a zoom over the fitted scale and a pan, in CSS pixels
    this.fitScale = 1;
    this.zoom = 1;
    this.ox = 0;
    this.oy = 0;
    // where the fitted map starts inside the canvas (it is centred in it)
    this.bx = 0;
    this.by = 0;
  }

  /** Zooms by `factor` about canvas point (px, py), which stays over the same world point. */
  zoomAt(px, py, factor) {
    const w = this.toWorld(px, py);
    this.zoom = Math.min(64, Math.max(1, this.zoom * factor));
    this.scale = this.fitScale * this.zoom;
    const c = this.toCanvas(w.x, w.y);
    this.ox += px - c.x;
    this.oy += py - c.y;
    if (this.zoom === 1) this.ox = this.oy = 0;
  }

  /** Pans the view by (dx, dy) CSS pixels. */
  panBy(dx, dy) {
    if (this.zoom === 1) return; // the whole map is in view
    this.ox += dx;
    this.oy += dy;
  }

  /** Back to the whole map. */
  resetView() {
    this.zoom = 1;
    this.ox = this.oy = 0;
    this.scale = this.fitScale;
  }

  /** The height, px, the page shows besides the map when the view is in sight: the view's own
   * parts other than the map, and what is above the view at the top of the page. */
  aroundMap() {
    const box = this.canvas.parentElement;
    const view = box.closest('.view');
    if (!view) return 170;
    const v = view.getBoundingClientRect();
    // where the view starts on the page, from its column (a sticky view's own top is where it
    // is stuck, not where it starts)
    const col = view.parentElement;
    const pad = parseFloat(getComputedStyle(col).paddingTop) || 0;
    const above = Math.max(0, col.getBoundingClientRect().top + window.scrollY + pad);
    // (the view's whole content: a view capped to the screen scrolls what is over)
    const whole = Math.max(v.height, view.scrollHeight + 2);
    return Math.ceil(whole - box.getBoundingClientRect().height + above + 12);
  }

  /** Sizes the canvas to its box and the map to the canvas. The canvas takes the box's whole
   * width and the height the rest of the view leaves (no more than the map needs at that
   * width): a tall map (Nav2's warehouse) is centred in it at Fit and a zoom uses every pixel
   * of it, instead of a strip the map's own shape would make. */
  fit(map, reset = false) {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const cw = Math.max(200, Math.floor(box.width));
    const wm = map.width * map.resolution;
    const hm = map.height * map.resolution;
    // the whole view — its bar and messages above the map, readout, legend and hint below —
    // on screen with the map: the map takes the height the rest of the view leaves
    // (one column, a phone: the page scrolls past the map anyway, so it may take most of the
    // screen's height rather than what its bar and legend leave)
    const single = window.matchMedia('(max-width: 900px)').matches;
    const maxH = Math.max(240, single ? Math.round(window.innerHeight * 0.7) : window.innerHeight - this.aroundMap());
    const byWidth = (cw - 2 * this.pad) / wm;
    const ch = Math.min(maxH, Math.ceil(hm * byWidth + 2 * this.pad));
    this.fitScale = Math.min(byWidth, (ch - 2 * this.pad) / hm);
    this.scale = this.fitScale;
    // the map centred in the canvas at Fit
    this.bx = (cw - 2 * this.pad - wm * this.fitScale) / 2;
    this.by = (ch - 2 * this.pad - hm * this.fitScale) / 2;
    this.cssWidth = cw;
    // a new map is shown whole; the same map (a window resize, a screenshot) keeps its view
    const same = this.map && this.map.width === map.width && this.map.height === map.height &&
      this.map.resolution === map.resolution && this.map.origin.x === map.origin.x && this.map.origin.y === map.origin.y;
    if (same && this.prevFit && !reset) {
      const k = this.fitScale / this.prevFit;
      this.ox *= k;
      this.oy *= k;
      this.scale = this.fitScale * this.zoom;
    } else {
      this.zoom = 1;
      this.ox = this.oy = 0;
    }
    this.prevFit = this.fitScale;
    this.canvas.style.width = `${cw}px`;
    this.canvas.style.height = `${ch}px`;
    this.canvas.width = Math.round(cw * dpr);
    this.canvas.height = Math.round(ch * dpr);
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.map = map;
    this.cssHeight = ch;
  }

  /** World (metres, y up) to canvas pixels (y down). */
  toCanvas(x, y) {
    const m = this.map;
    return {
      x: this.pad + this.bx + this.ox + (x - m.origin.x) * this.scale,
      y: this.cssHeight - this.pad - this.by + this.oy - (y - m.origin.y) * this.scale,
    };
  }

  toWorld(px, py) {
    const m = this.map;
    return {
      x: m.origin.x + (px - this.pad - this.bx - this.ox) / this.scale,
      y: m.origin.y + (this.cssHeight - this.pad - this.by + this.oy - py) / this.scale,
    };
  }

  /** Pixel rectangle of cell (i, j). */
  cellRect(i, j) {
    const m = this.map;
    const s = m.resolution * this.scale;
    const p = this.toCanvas(m.origin.x + i * m.resolution, m.origin.y + (j + 1) * m.resolution);
    return [p.x, p.y, s, s];
  }

  personRadius() {
    return Math.max(0.25 * this.scale, 5);
  }

  /** Where the rotation handle of a person is drawn. */
  handleOf(p) {
    const c = this.toCanvas(p.x, p.y);
    const len = this.personRadius() * 2.6;
    return { x: c.x + Math.cos(p.yaw) * len, y: c.y - Math.sin(p.yaw) * len };
  }

  /** What is under canvas point (px, py): the nearest person within reach, or the selected
   * person's turning handle where no other person is (in a queue 0.8 m apart, person 1's
   * handle lies on person 2, who must still be the one dragged), or nothing. */
  hit(scene, px, py, selected) {
    const r = this.personRadius();
    let best = null;
    scene.people.forEach((q, k) => {
      const c = this.toCanvas(q.x, q.y);
      const d = Math.hypot(px - c.x, py - c.y);
      if (d <= r + 3 && (!best || d < best.d)) best = { index: k, d };
    });
    if (selected != null && scene.people[selected]) {
      const h = this.handleOf(scene.people[selected]);
      const d = Math.hypot(px - h.x, py - h.y);
      const other = best && best.index !== selected;
      if (d <= Math.max(7, r * 0.6) && !other && (!best || d < best.d)) return { kind: 'handle', index: selected };
    }
    return best ? { kind: 'person', index: best.index } : null;
  }

  /**
   * Draws everything. `view`: { scene, plans: {planner: response}, zones: [{scenario,
   * zone_cells}] | null (a plan's `layers`),
   * costMap: {width, height, data} | null, showZone, showCostMap, selected }.
   */
  draw(view) {
    const { scene } = view;
    const ctx = this.ctx;
    const m = scene.map;
    const cell = m.resolution * this.scale;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.fillStyle = '#fff';
    const o = this.toCanvas(m.origin.x, m.origin.y + m.height * m.resolution);
    ctx.fillRect(o.x, o.y, m.width * cell, m.height * cell);

    if (view.showCostMap && view.costMap && view.costMap.width === m.width && view.costMap.height === m.height) {
      this.drawCostMap(view.costMap, view.costTop);
    }
    this.drawObstacles(m, view.changes);
    // over a cost map the zone is an outline only, so the map stays readable
    if (view.showZone && view.zones) {
      for (const z of view.zones) this.drawZone(z.zone_cells, m, !view.showCostMap, zoneStyle(z.scenario));
    }
    if (cell >= 6) this.drawGridLines(m, cell);
    ctx.strokeStyle = '#444';
    ctx.lineWidth = 1;
    ctx.strokeRect(o.x, o.y, m.width * cell, m.height * cell);

    // paths planned for a scene that has changed since are dimmed until the new ones arrive
    // (all of them, or one planner's whose new plan is still coming)
    for (const name of PLANNERS) {
      const p = view.plans[name];
      if (!(p && p.found && p.path.length)) continue;
      ctx.save();
      if (view.stale || (view.pending && view.pending.has(name))) ctx.globalAlpha = 0.3;
      this.drawPath(p.path, COLOURS[name], PLANNERS.indexOf(name));
      ctx.restore();
    }
    // on top of every path: each one's seconds, waits and broken norms (marks.js)
    this.marks = { ticks: 0, waits: 0, violations: 0 };
    this.labelsDrawn = [];
    for (const name of PLANNERS) {
      const p = view.plans[name];
      if (!(p && p.found && p.path.length)) continue;
      ctx.save();
      if (view.stale || (view.pending && view.pending.has(name))) ctx.globalAlpha = 0.3;
      const d = drawMarks(this, p, COLOURS[name]);
      ctx.restore();
      for (const k of Object.keys(d)) this.marks[k] += d[k];
    }
    if (view.time != null) this.drawAtTime(view.plans, view.time);
    scene.people.forEach((p, k) => this.drawPerson(p, k === view.selected));
    this.drawGoal(scene.goal);
    this.drawStart(scene.start);
    if (view.measure) this.drawMeasure(view.measure);
    if (view.cursor) this.drawCursor(view.cursor);
    this.measureScaleBar();
  }

  /** The measuring tool's line from a to b (metres), its ends ticked and its length written. */
  drawMeasure({ a, b }) {
    const ctx = this.ctx;
    const p = this.toCanvas(a.x, a.y);
    const q = this.toCanvas(b.x, b.y);
    const label = `${Math.hypot(b.x - a.x, b.y - a.y).toFixed(2)} m`;
    ctx.save();
    ctx.lineCap = 'round';
    for (const [width, style] of [[5, '#fff'], [2, '#1d232b']]) {
      ctx.strokeStyle = style;
      ctx.lineWidth = width;
      ctx.setLineDash(width === 2 ? [6, 4] : []);
      ctx.beginPath();
      ctx.moveTo(p.x, p.y);
      ctx.lineTo(q.x, q.y);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.fillStyle = '#1d232b';
    for (const c of [p, q]) {
      ctx.beginPath();
      ctx.arc(c.x, c.y, 4, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.font = 'bold 12px sans-serif';
    ctx.lineWidth = 4;
    ctx.strokeStyle = '#fff';
    ctx.strokeText(label, (p.x + q.x) / 2 + 6, (p.y + q.y) / 2 - 6);
    ctx.fillText(label, (p.x + q.x) / 2 + 6, (p.y + q.y) / 2 - 6);
    ctx.restore();
  }

  /** The keyboard's cell cursor: a dashed outline, at least 10 px, on cell (i, j). */
  drawCursor({ i, j }) {
    const ctx = this.ctx;
    const [x, y, s] = this.cellRect(i, j);
    const grow = Math.max(0, (10 - s) / 2);
    ctx.save();
    ctx.strokeStyle = '#f0a500';
    ctx.lineWidth = 2;
    ctx.setLineDash([4, 3]);
    ctx.strokeRect(x - grow, y - grow, s + 2 * grow, s + 2 * grow);
    ctx.restore();
  }

  /** The scale bar for the current zoom: 1, 2 or 5 × 10^k m, about 80 px long. The page
   * shows it above the map (app.js), where it hides no path. */
  measureScaleBar() {
    const want = 80 / this.scale;
    const p10 = 10 ** Math.floor(Math.log10(want));
    const m = [1, 2, 5, 10].map((f) => f * p10).find((v) => v >= want * 0.6) || p10;
    const len = m * this.scale;
    const label = m >= 1 ? `${+m.toPrecision(3)} m` : `${Math.round(m * 100)} cm`;
    this.scaleBar = { metres: m, pixels: len, label };
  }

  /** Draws a cost map scaled to its own range (0 to `top`), so a small cost still shows. */
  drawCostMap(cm, top) {
    const span = top > 0 ? top : 1;
    // one pixel a cell, made once per cost map and scaled on every redraw: a pan or zoom of a
    // 1.7M-cell map is one drawImage, not 1.7M fillRects
    if (this.costBitmap?.cm !== cm || this.costBitmap.span !== span) {
      this.costBitmap = {
        cm,
        span,
        image: gridImage(cm.width, cm.height, (k, px, o) => {
          const c = cm.data[k];
          if (c <= 0.004 * span) return;
          const [r, g, b] = costColour(c / span);
          px[o] = r;
          px[o + 1] = g;
          px[o + 2] = b;
          px[o + 3] = 255;
        }),
      };
    }
    this.blitGrid(this.costBitmap.image, cm.width, cm.height);
    // cells people block have no cost (the search cannot enter them): hatched in the people's
    // colour, so they read as taken, not as free of cost
    this.drawPeopleCells(cm.people_cells || [], cm.width);
  }

  /** Cells people block, hatched in the people's colour: one cached path of the cells (runs
   * of a row as one rectangle) filled and clipped, and a few diagonal lines over their bounds,
   * however many cells there are. */
  drawPeopleCells(cells, width) {
    if (!cells.length) return;
    const shape = this.shapeOf(cells, width);
    const ctx = this.ctx;
    ctx.save();
    const s = this.cellSpace();
    ctx.fillStyle = PERSON_CELL;
    ctx.globalAlpha = 1;
    ctx.fill(shape.fill);
    ctx.clip(shape.fill);
    // lines about a third of a cell apart on screen (at least 3 px), in cell units
    const step = Math.max(3, s / 3) / s;
    const [i0, j0, i1, j1] = shape.bounds;
    const h = j1 - j0;
    ctx.beginPath();
    for (let d = i0 - h; d < i1; d += step) {
      ctx.moveTo(d, j0);
      ctx.lineTo(d + h, j1);
    }
    ctx.strokeStyle = PERSON;
    ctx.lineWidth = 1 / s;
    ctx.stroke();
    ctx.restore();
  }

  /** Draws from here on in cell units: (i, j) is cell (i, j)'s lower-left corner, one cell a
   * unit; returns a cell's size in canvas pixels (for line widths). */
  cellSpace() {
    const m = this.map;
    const s = m.resolution * this.scale;
    const o = this.toCanvas(m.origin.x, m.origin.y);
    this.ctx.translate(o.x, o.y);
    this.ctx.scale(s, -s);
    return s;
  }

  /** A set of cells (`map.data` indices) as paths in cell units, made once per array the
   * server sent (a WeakMap: a new plan's cells are a new array): `fill`, each row's runs as
   * rectangles; `edge`, the cell edges between the set and the rest; `bounds`. */
  shapeOf(cells, width) {
    if (!this.shapes) this.shapes = new WeakMap();
    const known = this.shapes.get(cells);
    if (known && known.width === width) return known;
    const sorted = cells.length > 1 && cells.some((k, n) => n > 0 && k < cells[n - 1]) ? [...cells].sort((a, b) => a - b) : cells;
    const inSet = new Set(sorted);
    const fill = new Path2D();
    const edge = new Path2D();
    let [i0, j0, i1, j1] = [Infinity, Infinity, -Infinity, -Infinity];
    let run = null; // [i, j, length]
    const flush = () => run && fill.rect(run[0], run[1], run[2], 1);
    for (const k of sorted) {
      const i = k % width;
      const j = Math.floor(k / width);
      i0 = Math.min(i0, i);
      j0 = Math.min(j0, j);
      i1 = Math.max(i1, i + 1);
      j1 = Math.max(j1, j + 1);
      if (run && run[1] === j && run[0] + run[2] === i) run[2]++;
      else {
        flush();
        run = [i, j, 1];
      }
      if (!inSet.has(k - 1) || i === 0) { edge.moveTo(i, j); edge.lineTo(i, j + 1); }
      if (!inSet.has(k + 1) || i === width - 1) { edge.moveTo(i + 1, j); edge.lineTo(i + 1, j + 1); }
      if (!inSet.has(k + width)) { edge.moveTo(i, j + 1); edge.lineTo(i + 1, j + 1); }
      if (!inSet.has(k - width)) { edge.moveTo(i, j); edge.lineTo(i + 1, j); }
    }
    flush();
    const shape = { width, fill, edge, bounds: [i0, j0, i1, j1] };
    this.shapes.set(cells, shape);
    return shape;
  }

  drawObstacles(m, changes) {
    if (!m.data) return;
    const b = this.obstacleBitmap;
    // cells painted over the grid this image is of: those pixels only
    if (b && changes && b.key === changes.from) {
      const ctx = b.image.getContext('2d');
      for (const k of changes.cells) {
        const i = k % m.width;
        const y = m.height - 1 - Math.floor(k / m.width);
        const v = m.data[k];
        if (v === 0) {
          ctx.clearRect(i, y, 1, 1);
        } else {
          const c = obstacleRgba(v);
          ctx.fillStyle = `rgb(${c[0]},${c[1]},${c[2]})`;
          ctx.fillRect(i, y, 1, 1);
        }
      }
      b.key = m.data;
      b.version = m.version || 0;
    }
    // otherwise remade when the grid changed (another array: an undo, a load, a resize; or
    // a version the image has not seen): drawing is one scaled drawImage
    const key = m.data;
    if (this.obstacleBitmap?.key !== key || this.obstacleBitmap.version !== (m.version || 0)) {
      this.obstacleBitmap = {
        key,
        version: m.version || 0,
        image: gridImage(m.width, m.height, (k, px, o) => {
          const v = m.data[k];
          if (v === 0) return;
          const c = obstacleRgba(v);
          px[o] = c[0];
          px[o + 1] = c[1];
          px[o + 2] = c[2];
          px[o + 3] = c[3];
        }),
      };
    }
    this.blitGrid(this.obstacleBitmap.image, m.width, m.height);
  }

  /** Draws a one-pixel-a-cell image over the map's cells, unsmoothed. */
  blitGrid(image, width, height) {
    const ctx = this.ctx;
    const m = this.map;
    const o = this.toCanvas(m.origin.x, m.origin.y + height * m.resolution);
    const s = m.resolution * this.scale;
    ctx.save();
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(image, o.x, o.y, width * s, height * s);
    ctx.restore();
  }

  /** A zone: its cells filled (unless over a cost map) and outlined, from the cached paths of
   * its cells: a redraw (a pan, a zoom, a drag's frame) is two native calls, not a JavaScript
   * loop over every cell. */
  drawZone(cells, m, fill, [fillColour, edgeColour]) {
    if (!cells.length) return;
    const shape = this.shapeOf(cells, m.width);
    const ctx = this.ctx;
    ctx.save();
    const s = this.cellSpace();
    if (fill) {
      ctx.fillStyle = fillColour;
      ctx.fill(shape.fill);
    }
    ctx.strokeStyle = edgeColour;
    ctx.lineWidth = 1.5 / s;
    ctx.stroke(shape.edge);
    ctx.restore();
  }

  drawGridLines(m, cell) {
    const ctx = this.ctx;
    ctx.strokeStyle = 'rgba(0,0,0,0.08)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    const o = this.toCanvas(m.origin.x, m.origin.y);
    for (let i = 1; i < m.width; i++) {
      const x = Math.round(o.x + i * cell) + 0.5;
      ctx.moveTo(x, o.y);
      ctx.lineTo(x, o.y - m.height * cell);
    }
    for (let j = 1; j < m.height; j++) {
      const y = Math.round(o.y - j * cell) + 0.5;
      ctx.moveTo(o.x, y);
      ctx.lineTo(o.x + m.width * cell, y);
    }
    ctx.stroke();
  }

  drawPath(path, colour, k) {
    const ctx = this.ctx;
    // each planner's path is shifted sideways by its own few pixels, so overlapping paths
    // show as parallel lines
    const off = (k - 1.5) * 2.5;
    const pts = path.map((p) => this.toCanvas(p.x, p.y));
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2.5;
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    ctx.beginPath();
    pts.forEach((c, n) => {
      const a = pts[Math.max(0, n - 1)];
      const b = pts[Math.min(pts.length - 1, n + 1)];
      const len = Math.hypot(b.x - a.x, b.y - a.y) || 1;
      const x = c.x + (-(b.y - a.y) / len) * off;
      const y = c.y + ((b.x - a.x) / len) * off;
      if (n === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    });
    ctx.stroke();
  }

  /** At time t: each plan's robot where its pose times put it, and the people where the
   * first space-time plan predicts them (faint rings). */
  drawAtTime(plans, t) {
    const ctx = this.ctx;
    const r = this.personRadius();
    const predicted = PLANNERS.map((n) => plans[n]).find((p) => p && p.predictions && p.predictions.length);
    if (predicted) {
      for (const [k, q] of predictedAt(predicted.predictions, t).entries()) {
        if (!q) continue;
        const c = this.toCanvas(q.x, q.y);
        ctx.save();
        ctx.globalAlpha = 0.55;
        ctx.strokeStyle = PERSON;
        ctx.setLineDash([3, 2]);
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(c.x, c.y, r, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.restore();
        ctx.fillStyle = PERSON;
        ctx.font = '11px sans-serif';
        ctx.fillText(String(k + 1), c.x + r + 2, c.y - r);
      }
    }
    for (const name of PLANNERS) {
      const p = plans[name];
      if (!p || !p.found || !p.path.length || !p.times) continue;
      const at = poseAt(p.path, p.times, t);
      const c = this.toCanvas(at.x, at.y);
      ctx.fillStyle = COLOURS[name];
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(c.x, c.y, Math.max(5, r * 0.8), 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
  }

  drawArrow(c, yaw, len, colour, width) {
    const ctx = this.ctx;
    const tip = { x: c.x + Math.cos(yaw) * len, y: c.y - Math.sin(yaw) * len };
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(c.x, c.y);
    ctx.lineTo(tip.x, tip.y);
    ctx.stroke();
    const h = Math.max(5, len * 0.35);
    ctx.beginPath();
    ctx.moveTo(tip.x, tip.y);
    ctx.lineTo(tip.x - h * Math.cos(yaw - 0.5), tip.y + h * Math.sin(yaw - 0.5));
    ctx.lineTo(tip.x - h * Math.cos(yaw + 0.5), tip.y + h * Math.sin(yaw + 0.5));
    ctx.closePath();
    ctx.fill();
  }

  drawPerson(p, selected) {
    const ctx = this.ctx;
    const c = this.toCanvas(p.x, p.y);
    const r = this.personRadius();
    ctx.fillStyle = PERSON;
    ctx.beginPath();
    ctx.arc(c.x, c.y, r, 0, 2 * Math.PI);
    ctx.fill();
    this.drawArrow(c, p.yaw, r * 2, PERSON, Math.max(2, r * 0.35));
    // a walker's velocity: where they will be in 2 s, dashed
    const vx = p.vx || 0;
    const vy = p.vy || 0;
    if (Math.hypot(vx, vy) > 0.05) {
      const e = this.toCanvas(p.x + 2 * vx, p.y + 2 * vy);
      ctx.save();
      ctx.setLineDash([4, 3]);
      ctx.strokeStyle = PERSON;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(c.x, c.y);
      ctx.lineTo(e.x, e.y);
      ctx.stroke();
      ctx.restore();
      ctx.beginPath();
      ctx.arc(e.x, e.y, Math.max(2, r * 0.3), 0, 2 * Math.PI);
      ctx.fillStyle = PERSON;
      ctx.fill();
    }
    if (selected) {
      ctx.strokeStyle = '#f0a500';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(c.x, c.y, r + 3, 0, 2 * Math.PI);
      ctx.stroke();
      const h = this.handleOf(p);
      ctx.fillStyle = '#f0a500';
      ctx.beginPath();
      ctx.arc(h.x, h.y, Math.max(5, r * 0.45), 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  drawGoal(g) {
    const ctx = this.ctx;
    const c = this.toCanvas(g.x, g.y);
    const r = Math.max(6, this.scale * 0.3);
    ctx.fillStyle = '#19a974';
    ctx.strokeStyle = '#0b5e3f';
    ctx.lineWidth = 2;
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const a = -Math.PI / 2 + (k * Math.PI) / 5;
      const rr = k % 2 ? r * 0.45 : r;
      ctx.lineTo(c.x + rr * Math.cos(a), c.y + rr * Math.sin(a));
    }
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
    // a goal with a heading points it, as the start does
    if (g.yaw != null) this.drawArrow(c, g.yaw, r * 2.4, '#0b5e3f', 2.5);
  }

  drawStart(s) {
    const ctx = this.ctx;
    const c = this.toCanvas(s.x, s.y);
    const r = Math.max(6, this.scale * 0.3);
    ctx.fillStyle = '#00a6d6';
    ctx.strokeStyle = '#005f7a';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(c.x, c.y, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    this.drawArrow(c, s.yaw, r * 2.2, '#005f7a', 2.5);
  }
}

/** Where a path's robot is at time t, between the poses its times bracket (at the goal after). */
export function poseAt(path, times, t) {
  let k = 0;
  while (k < times.length && times[k] <= t) k += 1;
  if (k === 0) return path[0];
  if (k >= path.length) return path[path.length - 1];
  const a = path[k - 1];
  const b = path[k];
  const u = Math.min(1, Math.max(0, (t - times[k - 1]) / Math.max(1e-9, times[k] - times[k - 1])));
  return { x: a.x + (b.x - a.x) * u, y: a.y + (b.y - a.y) * u };
}

/** The people at time t from a plan's predictions (linear between steps, the last after it). */
export function predictedAt(predictions, t) {
  let k = 0;
  while (k + 1 < predictions.length && predictions[k + 1].t <= t) k += 1;
  const a = predictions[k];
  const b = predictions[Math.min(k + 1, predictions.length - 1)];
  const u = b.t > a.t ? Math.min(1, Math.max(0, (t - a.t) / (b.t - a.t))) : 0;
  return a.people.map((p, n) => {
    const q = b.people[n];
    if (!p || !q) return p || null;
    return { x: p.x + (q.x - p.x) * u, y: p.y + (q.y - p.y) * u };
  });
}
