// history.js — undo and redo of scene edits: the scene before each edit is kept (a whole drag
// or stroke is one edit), fewer of them on large maps. Bound to the page's state by app.js.

import { $ } from './dom.js';

let ui = null;
let store = null;

/** Binds the history to the page's state and scene store. */
export function bindHistory(state, sceneStore) {
  ui = state;
  store = sceneStore;
  ui.undo = [];
  ui.redo = [];
}

// Undo/redo: the scene before each edit (a whole drag or stroke is one edit). A snapshot
// holds the grid by reference (the store copies it on the next paint), so moving people on a
// big map costs nothing; only paint strokes hold grids of their own, and large maps keep fewer
// of those.
const HISTORY_CELLS = 20_000_000;
function historyLimit() {
  const cells = store.scene ? store.map.width * store.map.height : 1;
  return Math.max(5, Math.min(50, Math.floor(HISTORY_CELLS / cells)));
}

export function recordEdit(why) {
  if (why === 'preset' || why === 'import' || why === 'load' || why === 'new') {
    ui.undo = [];
    ui.redo = [];
    ui.snap = store.snapshot();
  } else if (why !== 'undo') {
    if (!ui.gestureRecorded || !ui.gesture) {
      if (ui.snap) ui.undo.push(ui.snap);
      if (ui.undo.length > historyLimit()) ui.undo.shift();
      ui.redo = [];
    }
    ui.gestureRecorded = ui.gesture;
    if (!ui.gesture) ui.snap = store.snapshot();
  }
  $('undo').disabled = !ui.undo.length;
  $('redo').disabled = !ui.redo.length;
}

export function undoRedo(from, to) {
  if (!from.length) return;
  to.push(store.snapshot());
  const snap = from.pop();
  const m = JSON.parse(snap.json).map;
  const resized = m.width !== store.map.width || m.height !== store.map.height || m.resolution !== store.map.resolution;
  ui.snap = snap;
  store.restore(snap, resized ? 'resize' : 'undo');
}
