// scene.js — the edited scene, in the API's own format (the fields of a /v1/plan request), with
// the edits the page makes and change notifications. No drawing and no HTTP here.

const OCCUPIED = 100;

function clone(x) {
  return JSON.parse(JSON.stringify(x));
}

/** A grid as the API takes it: its geometry, and its cells when it has any (the array itself,
 * not a copy: it is only serialised). The page's own fields (`version`) stay behind. */
function wireMap(map) {
  const m = { width: map.width, height: map.height, resolution: map.resolution, origin: { ...map.origin } };
  if (map.data) m.data = map.data;
  return m;
}

/** Whether a scene's map is a stored map named, `{name}`, rather than a grid. */
export function isMapRef(m) {
  return !!m && typeof m === 'object' && typeof m.name === 'string' && m.width === undefined;
}

/** Checks that `s` has the shape of an API scene; throws an Error naming the first bad field.
 * A map given by name (`{name}`) must have been resolved to its grid first (library.js). */
export function checkScene(s) {
  const fail = (field, msg) => {
    throw new Error(`${field}: ${msg}`);
  };
  const num = (v) => typeof v === 'number' && Number.isFinite(v);
  if (!s || typeof s !== 'object') fail('scene', 'must be a JSON object');
  const m = s.map;
  if (!m || typeof m !== 'object') fail('map', 'is missing');
  if (isMapRef(m)) fail('map', `names the stored map ${m.name}, which is not loaded`);
  if (!Number.isInteger(m.width) || m.width < 1) fail('map.width', 'must be a positive integer');
  if (!Number.isInteger(m.height) || m.height < 1) fail('map.height', 'must be a positive integer');
  if (!num(m.resolution) || m.resolution <= 0) fail('map.resolution', 'must be a positive number');
  // map_server's [x, y, yaw] is the API's other form of the origin
  if (Array.isArray(m.origin)) {
    if (!((m.origin.length === 2 || m.origin.length === 3) && m.origin.every(num))) fail('map.origin', 'needs [x, y, yaw] or {x, y}');
  } else if (m.origin !== undefined && !(m.origin && num(m.origin.x) && num(m.origin.y))) {
    fail('map.origin', 'needs numbers x and y');
  }
  if (m.data != null) {
    if (!Array.isArray(m.data) || m.data.length !== m.width * m.height) {
      fail('map.data', `must hold width × height = ${m.width * m.height} values`);
    }
  }
  for (const k of ['start', 'goal']) {
    if (!s[k] || !num(s[k].x) || !num(s[k].y)) fail(k, 'needs numbers x and y');
  }
  if (s.people !== undefined && !Array.isArray(s.people)) fail('people', 'must be a list');
  (s.people || []).forEach((p, i) => {
    if (!p || !num(p.x) || !num(p.y)) fail(`people[${i}]`, 'needs numbers x and y');
    for (const k of ['yaw', 'vx', 'vy']) if (p[k] != null && !num(p[k])) fail(`people[${i}].${k}`, 'must be a number');
  });
}

/** {x, y} (and a yaw, for the server to judge) from either form of the origin. */
function originOf(o) {
  if (!o) return { x: 0, y: 0 };
  const [x, y, yaw] = Array.isArray(o) ? o : [o.x, o.y, o.yaw];
  return yaw ? { x, y, yaw } : { x, y };
}

/** Keeps only the scene fields of a plan request or a scene, with defaults filled in.
 * `mapName`: the stored map the grid is (plans and exports then send `map: {name}`). */
export function normalise(s, mapName = null) {
  checkScene(s);
  const m = s.map;
  return {
    mapName: mapName || null,
    map: {
      width: m.width,
      height: m.height,
      resolution: m.resolution,
      origin: originOf(m.origin),
      data: m.data ? m.data.slice() : null,
    },
    start: { x: s.start.x, y: s.start.y, yaw: s.start.yaw ?? 0 },
    goal: s.goal.yaw == null ? { x: s.goal.x, y: s.goal.y } : { x: s.goal.x, y: s.goal.y, yaw: s.goal.yaw },
    // velocities are what the walkers layer reads: a person walking by keeps theirs
    people: (s.people || []).map((p) => ({
      x: p.x,
      y: p.y,
      yaw: p.yaw ?? 0,
      ...(p.vx ? { vx: p.vx } : {}),
      ...(p.vy ? { vy: p.vy } : {}),
      ...(p.id ? { id: p.id } : {}),
    })),
    allow_unknown: s.allow_unknown ?? true,
  };
}

export class SceneStore {
  constructor() {
    this.scene = null;
    this.listeners = new Set();
    // the grid is shared with undo snapshots until the next paint copies it (copy on write):
    // a snapshot of a 1.7M-cell map is then a reference, not 1.7M numbers in a string
    this.shared = false;
  }

  /** Calls fn(scene, why) after every change. */
  subscribe(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  emit(why) {
    for (const fn of this.listeners) fn(this.scene, why);
  }

  /** Loads a scene; `mapName` when its grid is that stored map's. */
  load(scene, why = 'load', mapName = null) {
    this.scene = normalise(scene, mapName);
    this.shared = false;
    this.changes = null;
    this.emit(why);
  }

  /** The scene as the API takes it: a stored map by name, any other map with its grid (the
   * grid itself, not a copy: it is only serialised). */
  toJSON() {
    const { mapName, map, ...rest } = this.scene;
    const s = clone(rest);
    s.map = mapName ? { name: mapName } : wireMap(map);
    return s;
  }

  /** The scene as JSON text, as `toJSON` gives it, with `extra` fields of the request added.
   * An inline grid is serialised once per change of the grid and the text reused: each edit
   * plans with several planners, and a 1.7M-cell grid takes far longer to write than a plan on
   * it takes to send. */
  requestText(extra) {
    const { map, mapName, ...rest } = this.scene;
    const head = JSON.stringify({ ...rest, ...extra });
    const join = (mapText) => (head === '{}' ? `{"map":${mapText}}` : `{"map":${mapText},${head.slice(1)}`);
    if (mapName) return join(JSON.stringify({ name: mapName }));
    const key = `${map.width}×${map.height}@${map.resolution}:${map.origin.x},${map.origin.y}:${map.version || 0}`;
    if (!this.mapText || this.mapText.data !== map.data || this.mapText.key !== key) {
      this.mapText = { data: map.data, key, text: JSON.stringify(wireMap(map)) };
    }
    return join(this.mapText.text);
  }

  /** The cells painted since the last call, and the grid they were painted over (see
   * `paint`), or null. */
  takeChanges() {
    const c = this.changes || null;
    this.changes = null;
    return c;
  }

  /** What undo keeps of the scene: everything but the grid as JSON, the grid by reference. */
  snapshot() {
    if (!this.scene) return null;
    const { map, ...rest } = this.scene;
    const { data, ...meta } = map;
    this.shared = true;
    return { json: JSON.stringify({ ...rest, map: meta }), data };
  }

  /** Restores a snapshot (see `snapshot`); `why` as for `load`. */
  restore(snap, why) {
    const s = JSON.parse(snap.json);
    s.map.data = snap.data;
    this.scene = s;
    this.shared = true;
    this.changes = null;
    this.emit(why);
  }
  get map() {
    return this.scene.map;
  }

  /** The cell (i, j) that holds world point (x, y), or null off the map. */
  cellAt(x, y) {
    const m = this.map;
    const i = Math.floor((x - m.origin.x) / m.resolution);
    const j = Math.floor((y - m.origin.y) / m.resolution);
    if (i < 0 || j < 0 || i >= m.width || j >= m.height) return null;
    return { i, j };
  }

  /** Paints every cell on the line from (i0, j0) to (i1, j1) (Bresenham), so a fast stroke
   * leaves no gaps; emits once. Returns how many cells changed. */
  paintLine(i0, j0, i1, j1, occupied) {
    let n = 0;
    const di = Math.abs(i1 - i0);
    const dj = -Math.abs(j1 - j0);
    const si = i0 < i1 ? 1 : -1;
    const sj = j0 < j1 ? 1 : -1;
    let err = di + dj;
    for (let i = i0, j = j0; ; ) {
      if (this.paint(i, j, occupied, false)) n++;
      if (i === i1 && j === j1) break;
      const e2 = 2 * err;
      if (e2 >= dj) {
        err += dj;
        i += si;
      }
      if (e2 <= di) {
        err += di;
        j += sj;
      }
    }
    if (n) this.emit('paint');
    return n;
  }

  /** The centre of cell (i, j) in world coordinates. */
  centre(i, j) {
    const m = this.map;
    return { x: m.origin.x + (i + 0.5) * m.resolution, y: m.origin.y + (j + 0.5) * m.resolution };
  }

  occupied(i, j) {
    const d = this.map.data;
    return d ? d[i + j * this.map.width] : 0;
  }

  setStart(x, y, yaw) {
    this.scene.start = { x, y, yaw: yaw ?? this.scene.start.yaw };
    this.emit('start');
  }

  setGoal(x, y) {
    this.scene.goal = { ...this.scene.goal, x, y };
    this.emit('goal');
  }

  /** The goal's heading, radians; null: any heading (the API's goal without a `yaw`). */
  setGoalYaw(yaw) {
    const { x, y } = this.scene.goal;
    this.scene.goal = yaw == null ? { x, y } : { x, y, yaw };
    this.emit('goal');
  }

  /** A stored map that is gone: the scene keeps its grid and sends it from now on. */
  forgetMapName() {
    if (!this.scene.mapName) return;
    this.scene.mapName = null;
    this.emit('forget');
  }

  movePerson(k, x, y) {
    Object.assign(this.scene.people[k], { x, y });
    this.emit('person');
  }

  rotatePerson(k, yaw) {
    this.scene.people[k].yaw = yaw;
    this.emit('person');
  }

  /** A person's velocity, m/s in the map frame; 0, 0 stands them still. */
  setVelocity(k, vx, vy) {
    const p = this.scene.people[k];
    delete p.vx;
    delete p.vy;
    if (vx) p.vx = vx;
    if (vy) p.vy = vy;
    this.emit('person');
  }

  addPerson(x, y, yaw = 0) {
    this.scene.people.push({ x, y, yaw });
    this.emit('person');
    return this.scene.people.length - 1;
  }

  deletePerson(k) {
    this.scene.people.splice(k, 1);
    this.emit('person');
  }

  /** Whether cell (i, j) holds the start, the goal or a person: paint never covers those. */
  isProtected(i, j) {
    const at = (p) => {
      const c = this.cellAt(p.x, p.y);
      return c && c.i === i && c.j === j;
    };
    const sc = this.scene;
    return at(sc.start) || at(sc.goal) || sc.people.some(at);
  }

  /** Sets cell (i, j) to occupied or free; returns whether anything changed. Occupying the
   * start's, the goal's or a person's cell is refused (every plan would be a 422). */
  paint(i, j, occupied, emit = true) {
    const m = this.map;
    if (occupied && this.isProtected(i, j)) return false;
    if (!m.data) {
      if (!occupied) return false;
      m.data = new Array(m.width * m.height).fill(0);
      this.shared = false;
    }
    const k = i + j * m.width;
    const v = occupied ? OCCUPIED : 0;
    if (m.data[k] === v) return false;
    // the cells painted since the drawing last looked, and the grid it drew: it patches its
    // image of the grid instead of remaking 1.7M pixels for every cell of a stroke
    if (!this.changes) this.changes = { from: m.data, cells: [] };
    if (this.shared) {
      m.data = m.data.slice();
      this.shared = false;
    }
    this.changes.cells.push(k);
    // an edited stored map is a copy: plans send the grid from now on (undo returns to it)
    if (this.scene.mapName) {
      this.copiedFrom = this.scene.mapName;
      this.scene.mapName = null;
    }
    m.data[k] = v;
    // the drawing's cached image of the grid is remade when this moves
    m.version = (m.version || 0) + 1;
    if (emit) this.emit('paint');
    return true;
  }

  /**
   * Changes the map's size and resolution, keeping obstacles at the same world positions where
   * the new grid overlaps the old, and the origin fixed.
   */
  resize(width, height, resolution) {
    const old = this.map;
    const o = old.origin;
    // the start and goal stay where they are if the new grid holds them, else they move to its
    // nearest cell; people off the new grid go (each would be a 422). Says what moved.
    const moved = [];
    const inside = (p) => p.x >= o.x && p.y >= o.y && p.x < o.x + width * resolution && p.y < o.y + height * resolution;
    const onto = (p) => ({
      ...p,
      x: o.x + (Math.min(width - 1, Math.max(0, Math.floor((p.x - o.x) / resolution))) + 0.5) * resolution,
      y: o.y + (Math.min(height - 1, Math.max(0, Math.floor((p.y - o.y) / resolution))) + 0.5) * resolution,
    });
    const sc = this.scene;
    if (!inside(sc.start)) {
      sc.start = onto(sc.start);
      moved.push('the start');
    }
    if (!inside(sc.goal)) {
      sc.goal = onto(sc.goal);
      moved.push('the goal');
    }
    const kept = sc.people.filter(inside);
    if (kept.length < sc.people.length) moved.push(`${sc.people.length - kept.length} of the people (removed)`);
    sc.people = kept;
    let data = null;
    if (old.data) {
      data = new Array(width * height).fill(0);
      for (let j = 0; j < height; j++) {
        for (let i = 0; i < width; i++) {
          const x = (i + 0.5) * resolution;
          const y = (j + 0.5) * resolution;
          const oi = Math.floor(x / old.resolution);
          const oj = Math.floor(y / old.resolution);
          if (oi < old.width && oj < old.height) data[i + j * width] = old.data[oi + oj * old.width];
        }
      }
    }
    this.scene.map = { ...old, width, height, resolution, data };
    this.scene.mapName = null;
    this.shared = false;
    this.changes = null;
    this.emit('resize');
    return moved;
  }
}
