// library.js — where scenes come from and go: the server's presets and stored maps, import and
// export of scene files, and the scenario list that fills the layer pickers. Bound to the page's
// state by app.js (`bindLibrary`).

import { api } from './api.js';
import { $, showError } from './dom.js';
import { checkScene, isMapRef } from './scene.js';
import { zoneStyle } from './draw.js';

// the page's state and its results table, given by app.js
let ui = null;
let store = null;
let renderResults = () => {};

/** Binds the library to the page: its state, its scene store and how results are redrawn. */
export function bindLibrary(state, sceneStore, onResults) {
  ui = state;
  store = sceneStore;
  renderResults = onResults;
}


// Scene loads (a preset, a stored map, an imported file's map) fetch before they replace the
// scene, so two can be in flight at once (choosing a preset loads it, and Load loads it again).
// The last one asked for wins: an earlier one that answers later is dropped instead of wiping
// the scene, and the edits made on it, after the fact. `ui.sceneLoading` counts those in
// flight, so the page's tests wait on it rather than on a guess.
let loadSeq = 0;

/** Runs `fetchScene` as the newest scene load; what it returns is applied by `apply` only if
 * no later load was asked for meanwhile. */
async function latestLoad(fetchScene, apply) {
  const seq = ++loadSeq;
  ui.sceneLoading += 1;
  try {
    const got = await fetchScene();
    if (seq === loadSeq) apply(got);
  } finally {
    ui.sceneLoading -= 1;
  }
}

/** Swaps in a whole new scene: what was planned for the old one goes. A bad scene throws
 * before anything changes. `mapName`: the stored map the scene's grid is. */
export function replaceScene(scene, why, mapName = null) {
  checkScene(scene);
  // a scene put in place by hand (a new scene, an imported file) is newer than any load in flight
  loadSeq += 1;
  ui.selected = null;
  forgetPlans();
  store.load(scene, why, mapName);
  showError($('scene-error'), null);
  syncStoredMapPicker();
}

/** What was planned, zoned and priced for the grid on screen goes (its table emptied): the
 * grid is about to be another. */
export function forgetPlans() {
  ui.plans = {};
  ui.costMap = null;
  ui.zones = null;
  ui.peopleCells = new Set();
  ui.planErrors = {};
  renderResults();
}

/** The stored-map picker shows the scene's stored map, or nothing when the grid is the
 * scene's own (a preset, an import, an edited copy). */
export function syncStoredMapPicker() {
  const sel = $('stored-map');
  const name = store.scene && store.scene.mapName;
  if (name && ![...sel.options].some((o) => o.value === name)) sel.appendChild(new Option(name, name));
  sel.value = name || '';
  for (const b of $('map-gallery').querySelectorAll('button')) b.setAttribute('aria-pressed', String(b.dataset.map === name));
}

/** One stored map in the gallery: its thumbnail, name, size and resolution; a click loads it. */
function galleryItem(m) {
  const li = document.createElement('li');
  const b = document.createElement('button');
  b.type = 'button';
  b.dataset.map = m.name;
  const img = document.createElement('img');
  // the server's picture of the map (revalidated by its ETag, so a replaced map shows anew)
  img.src = `/v1/maps/${encodeURIComponent(m.name)}/thumbnail?size=96`;
  img.alt = '';
  img.loading = 'lazy';
  const name = document.createElement('span');
  name.className = 'name';
  name.textContent = m.name;
  const size = document.createElement('span');
  size.className = 'small';
  size.textContent = `${m.width}×${m.height} · ${m.meta.resolution} m`;
  b.append(img, name, size);
  b.setAttribute('aria-label', `Load the stored map ${m.name}, ${m.width} by ${m.height} cells at ${m.meta.resolution} m`);
  b.addEventListener('click', () => loadStoredMap(m.name));
  // deleting is a write: authorised as the server authorises writes (its admin token)
  const del = document.createElement('button');
  del.type = 'button';
  del.className = 'delete-map';
  del.textContent = 'Delete';
  del.setAttribute('aria-label', `Delete the stored map ${m.name}`);
  del.addEventListener('click', () => deleteStoredMap(m.name));
  li.append(b, del);
  return li;
}

/** Deletes a stored map (`DELETE /v1/maps/{name}`) once the user confirms; a scene on it keeps
 * its grid (sent inline from then on). A refusal (no token, the wrong one) is said in words. */
export async function deleteStoredMap(name) {
  if (!window.confirm(`Delete the stored map ${name} from the server? Plans that name it fail from then on.`)) return;
  try {
    await api.deleteMap(name);
  } catch (e) {
    showError($('scene-error'), e);
    return;
  }
  showError($('scene-error'), null);
  if (store.scene && store.scene.mapName === name) store.forgetMapName();
  const notice = $('scene-notice');
  notice.textContent = `Deleted the stored map ${name}.${store.scene && !store.scene.mapName ? ' The scene keeps its grid.' : ''}`;
  notice.hidden = false;
  await loadStoredMaps();
}

/** Fills the stored-map picker from `GET /v1/maps`. */
export async function loadStoredMaps() {
  try {
    const maps = await api.maps();
    const sel = $('stored-map');
    sel.replaceChildren(
      new Option(maps.length ? 'choose a stored map…' : '(none stored)', ''),
      ...maps.map((m) => new Option(`${m.name} (${m.width}×${m.height}, ${m.meta.resolution} m)`, m.name)),
    );
    $('map-gallery').replaceChildren(...maps.map(galleryItem));
    // the list is refreshed when the picker is focused: it keeps showing the scene's map
    syncStoredMapPicker();
  } catch (e) {
    // a server without a map store: the picker says so, nothing else is wrong
    $('stored-map').replaceChildren(new Option(`(no stored maps: ${e.status || 'unreachable'})`, ''));
    $('map-gallery').replaceChildren();
  }
}

/**
 * The centre of the cell nearest a fraction (fx, fy) of the map whose surroundings are free
 * for 0.5 m (so that a robot of the default size fits), or null when there is none.
 */
export function freeNear(map, fx, fy) {
  const { width: w, height: h, resolution: r } = map;
  const o = Array.isArray(map.origin) ? { x: map.origin[0], y: map.origin[1] } : map.origin || { x: 0, y: 0 };
  const k = Math.ceil(0.5 / r);
  const free = (i, j) => !map.data || map.data[i + j * w] === 0;
  const clear = (i, j) => {
    if (i - k < 0 || j - k < 0 || i + k >= w || j + k >= h) return false;
    for (let y = j - k; y <= j + k; y++) for (let x = i - k; x <= i + k; x++) if (!free(x, y)) return false;
    return true;
  };
  const ci = Math.floor(w * fx);
  const cj = Math.floor(h * fy);
  // rings outward from the wanted cell: the first clear cell is the nearest (in rings)
  for (let d = 0; d < Math.max(w, h); d++) {
    for (let j = cj - d; j <= cj + d; j++) {
      for (let i = ci - d; i <= ci + d; i++) {
        if (Math.max(Math.abs(i - ci), Math.abs(j - cj)) !== d) continue;
        if (clear(i, j)) return { x: o.x + (i + 0.5) * r, y: o.y + (j + 0.5) * r };
      }
    }
  }
  return null;
}

/** Loads a stored map as the scene, with no people, start and goal on free cells. */
export async function loadStoredMap(name) {
  if (!name) return;
  try {
    await latestLoad(
      () => api.mapGrid(name),
      (map) => {
        const start = freeNear(map, 0.3, 0.5);
        const goal = freeNear(map, 0.7, 0.5);
        if (!start || !goal) throw new Error(`${name} has no free cell`);
        // a real map is for a real robot
        $('robot').value = 'robot';
        replaceScene({ map, start: { ...start, yaw: 0 }, goal, people: [] }, 'import', name);
      },
    );
  } catch (e) {
    showError($('scene-error'), new Error(`Cannot load the map ${name}: ${e.message}`));
  }
}

export async function loadPreset(name) {
  try {
    await latestLoad(
      () => api.scene(name),
      (scene) => replaceScene(scene, 'preset'),
    );
  } catch (e) {
    showError($('scene-error'), e);
  }
}

/** Fills the cost-layer picker from the server's scenarios. */
export async function loadScenarios() {
  try {
    const list = await api.scenarios();
    const sel = $('cost-layer');
    const train = $('train-scenario');
    train.replaceChildren();
    // one legend key per scenario, in its zone colours
    const key = document.querySelector('.key .swatch.zone')?.parentElement;
    if (key) {
      key.replaceWith(
        ...list.map((s) => {
          const k = document.createElement('span');
          k.className = 'key';
          const [fill, edge] = zoneStyle(s.name);
          k.innerHTML = `<span class="swatch" style="background:${fill};outline:1px solid ${edge}"></span>${s.name} zone`;
          return k;
        }),
      );
    }
    for (const s of list) {
      const t = document.createElement('option');
      t.value = s.name;
      t.textContent = s.name;
      train.appendChild(t);
      const o = document.createElement('option');
      o.value = s.name;
      o.textContent = `${s.name} only`;
      sel.appendChild(o);
    }
  } catch (e) {
    showError($('scene-error'), e);
  }
}

export async function loadPresetList() {
  try {
    const list = await api.scenes();
    const sel = $('preset');
    sel.replaceChildren(
      ...list.map((p) => {
        const o = document.createElement('option');
        o.value = p.name;
        o.textContent = p.title;
        o.dataset.description = p.description;
        return o;
      }),
    );
    $('preset-about').textContent = list[0] ? list[0].description : '';
    return list;
  } catch (e) {
    showError($('scene-error'), e);
    return [];
  }
}

export function exportScene() {
  const blob = new Blob([JSON.stringify(store.toJSON(), null, 2)], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = 'scene.json';
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** A map_server file by its name: `yaml` (.yaml, .yml), `image` (.pgm, .png) or null. */
export function mapFileKind(name) {
  const ext = name.toLowerCase().split('.').pop();
  return ext === 'yaml' || ext === 'yml' ? 'yaml' : ext === 'pgm' || ext === 'png' ? 'image' : null;
}

/** A stored map's name from a file name: its stem, in the characters the store takes. */
export function mapNameOf(fileName) {
  const stem = fileName.replace(/\.[^.]*$/, '');
  const name = stem.replace(/[^A-Za-z0-9_-]+/g, '-').replace(/^[-.]+|[-.]+$/g, '').slice(0, 64);
  return name || 'map';
}

/**
 * Imports what the user picked: a scene JSON (its map inline, or `{name}` of a stored map,
 * fetched here), or a map_server YAML with its PGM/PNG image, stored with `PUT /v1/maps/{name}`
 * (authorised as the API is) and then loaded as the scene.
 */
export async function importFiles(files) {
  const list = [...files];
  const yaml = list.find((f) => mapFileKind(f.name) === 'yaml');
  const image = list.find((f) => mapFileKind(f.name) === 'image');
  if (yaml || image) {
    if (!yaml || !image) {
      const have = (yaml || image).name;
      showError($('scene-error'), new Error(`Cannot store ${have}: a map_server map is two files, pick its YAML and its image (PGM or PNG) together`));
      return;
    }
    await uploadMap(yaml, image);
    return;
  }
  if (list[0]) await importScene(list[0]);
}

async function uploadMap(yaml, image) {
  const name = mapNameOf(yaml.name);
  try {
    const form = new FormData();
    form.append('yaml', yaml, yaml.name);
    form.append('image', image, image.name);
    const info = await api.putMap(name, form);
    await loadStoredMaps();
    await loadStoredMap(info.name || name);
  } catch (e) {
    showError($('scene-error'), new Error(`Cannot store the map ${name}: ${e.describe ? e.describe() : e.message}`));
  }
}

export async function importScene(file) {
  try {
    const text = await file.text();
    let data;
    try {
      data = JSON.parse(text);
    } catch (e) {
      throw new Error(`${file.name} is not JSON (a scene file; a map_server map is its YAML and image picked together): ${e.message}`);
    }
    // a scene on a stored map names it: its grid comes from the store
    if (data && typeof data === 'object' && isMapRef(data.map)) {
      const name = data.map.name;
      await latestLoad(
        () =>
          api.mapGrid(name).catch((e) => {
            throw new Error(`its map ${name} is not stored on this server (${e.describe ? e.describe() : e.message})`);
          }),
        (grid) => replaceScene({ ...data, map: grid }, 'import', name),
      );
      return;
    }
    replaceScene(data, 'import');
  } catch (e) {
    showError($('scene-error'), new Error(`Cannot import ${file.name}: ${e.message}`));
  }
}
