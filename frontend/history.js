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

// Undo/redo: the scene before each edit (a whole drag or stroke is one edit). Large maps keep
// fewer steps: a snapshot holds the whole grid.
const HISTORY_CELLS = 2_000_000;
function historyLimit() {
  const cells = store.scene ? store.map.width * store.map.height : 1;
  return Math.max(1, Math.min(50, Math.floor(HISTORY_CELLS / cells)));
}

export function recordEdit(why) {
  if (why === 'preset' || why === 'import' || why === 'load') {
    ui.undo = [];
    ui.redo = [];
    ui.snap = JSON.stringify(store.scene);
  } else if (why !== 'undo') {
    if (!ui.gestureRecorded || !ui.gesture) {
      if (ui.snap) ui.undo.push(ui.snap);
      if (ui.undo.length > historyLimit()) ui.undo.shift();
      ui.redo = [];
    }
    ui.gestureRecorded = ui.gesture;
    if (!ui.gesture) ui.snap = JSON.stringify(store.scene);
  }
  $('undo').disabled = !ui.undo.length;
  $('redo').disabled = !ui.redo.length;
}

export function undoRedo(from, to) {
  if (!from.length) return;
  to.push(JSON.stringify(store.scene));
  const scene = JSON.parse(from.pop());
  const resized = scene.map.width !== store.map.width || scene.map.height !== store.map.height || scene.map.resolution !== store.map.resolution;
  ui.snap = JSON.stringify(scene);
  store.load(scene, resized ? 'resize' : 'undo');
}
