// layout.js — the page's columns: the side column's width (a splitter dragged or moved by the
// arrow keys, kept for the next visit) and whether it is shown at all; the map refits to
// whatever width its column is left with.

import { $ } from './dom.js';

const KEY = 'hplsv.sideWidth';
const HIDDEN = 'hplsv.panelsHidden';
const MIN = 260;
const STEP = 20;

/** The widest the side column may be: the map keeps at least 320 px of the page. */
function widest() {
  return Math.max(MIN, Math.min(900, window.innerWidth - 360));
}

function stored(key) {
  try {
    return localStorage.getItem(key);
  } catch {
    return null; // storage blocked: the layout is this visit's only
  }
}

function store(key, value) {
  try {
    if (value == null) localStorage.removeItem(key);
    else localStorage.setItem(key, String(value));
  } catch {
    /* storage blocked: nothing to keep */
  }
}

/**
 * Binds the splitter and the panels' toggle. `onResize` is called (at most once a frame)
 * whenever the map's column changes width — the splitter, the toggle, the window.
 */
export function bindLayout(onResize) {
  const main = document.querySelector('main');
  const split = $('splitter');
  const panels = $('panels');
  const toggle = $('toggle-panels');

  const width = () => Math.round(panels.getBoundingClientRect().width);
  const setWidth = (px, keep = true) => {
    if (px == null) {
      main.style.removeProperty('--side');
    } else {
      px = Math.round(Math.min(widest(), Math.max(MIN, px)));
      main.style.setProperty('--side', `${px}px`);
    }
    split.setAttribute('aria-valuemax', String(widest()));
    split.setAttribute('aria-valuenow', String(width()));
    if (keep) store(KEY, px);
  };
  const setHidden = (hidden) => {
    main.classList.toggle('panels-hidden', hidden);
    toggle.setAttribute('aria-expanded', String(!hidden));
    toggle.textContent = hidden ? '« Panels' : 'Panels »';
    toggle.setAttribute('aria-label', hidden ? 'Show panels' : 'Hide panels');
    toggle.title = hidden ? 'Show the side column (\\)' : 'Hide the side column: the map takes the page’s width (\\)';
    store(HIDDEN, hidden ? '1' : null);
  };

  const w = Number(stored(KEY));
  if (w) setWidth(w, false);
  else setWidth(null, false);
  if (stored(HIDDEN) === '1') setHidden(true);

  // dragging: the column's left edge follows the pointer
  split.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    e.preventDefault();
    split.setPointerCapture(e.pointerId);
    split.classList.add('dragging');
    // the column's width follows the pointer from where it took hold of the splitter
    const right = panels.getBoundingClientRect().right;
    const grab = right - e.clientX - width();
    const move = (ev) => setWidth(right - ev.clientX - grab);
    const up = () => {
      split.classList.remove('dragging');
      split.removeEventListener('pointermove', move);
      split.removeEventListener('pointerup', up);
      split.removeEventListener('pointercancel', up);
    };
    split.addEventListener('pointermove', move);
    split.addEventListener('pointerup', up);
    split.addEventListener('pointercancel', up);
  });
  split.addEventListener('dblclick', () => setWidth(null));
  // as a window splitter (WAI-ARIA APG): arrows move it, Home / End to its ends, Enter back
  split.addEventListener('keydown', (e) => {
    const now = width();
    const to = { ArrowLeft: now + STEP, ArrowRight: now - STEP, Home: widest(), End: MIN }[e.key];
    if (to != null) setWidth(to);
    else if (e.key === 'Enter') setWidth(null);
    else return;
    e.preventDefault();
  });
  toggle.addEventListener('click', () => setHidden(!main.classList.contains('panels-hidden')));

  // the map refits to its column's new width, whatever changed it
  let frame = 0;
  let last = 0;
  const box = document.querySelector('.canvas-box');
  new ResizeObserver(() => {
    const w = Math.round(box.getBoundingClientRect().width);
    if (w === last) return;
    last = w;
    cancelAnimationFrame(frame);
    frame = requestAnimationFrame(() => {
      split.setAttribute('aria-valuenow', String(width()));
      onResize();
    });
  }).observe(box);

  return { toggle: () => toggle.click() };
}
