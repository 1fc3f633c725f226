// api.js — the page's only way to the server: the routes of /openapi.json, with RFC 9457
// problem+json errors turned into ApiError.

/** An error answer from the API, or a network failure (status 0). */
export class ApiError extends Error {
  constructor({ status = 0, title = 'Network error', detail = '', field = null, type = 'about:blank' }) {
    super(detail ? `${title}: ${detail}` : title);
    this.status = status;
    this.title = title;
    this.detail = detail;
    this.field = field;
    this.type = type;
  }

  /** One line for people: what failed and, when the API names it, which field; for a write
   * the server refused, what would let it through. */
  describe() {
    const code = this.status ? `${this.status} ` : '';
    const field = this.field ? ` (field ${this.field})` : '';
    const fix =
      this.status === 401
        ? token
          ? ' — the admin token given is not this server’s (Admin token, at the top)'
          : ' — enter the server’s admin token under Admin token, at the top'
        : this.status === 403
          ? ' — this server has no admin token, so it takes writes only from its own machine'
          : '';
    return `${code}${this.title}${this.detail ? ' — ' + this.detail : ''}${field}${fix}`;
  }
}

// the admin token this tab sends (sessionStorage: it goes with the tab, not to other sites or
// into files)
const TOKEN_KEY = 'hplsv-admin-token';
let token = '';
try {
  token = sessionStorage.getItem(TOKEN_KEY) || '';
} catch {
  token = '';
}

/** Sets (or, with '', forgets) the admin token sent as `Authorization: Bearer`. */
export function setToken(t) {
  token = t.trim();
  try {
    if (token) sessionStorage.setItem(TOKEN_KEY, token);
    else sessionStorage.removeItem(TOKEN_KEY);
  } catch {
    // storage refused (a private window): the token lasts until the page is left
  }
}

/** Whether an admin token is set. */
export const hasToken = () => token !== '';

async function request(method, path, body, signal, onLine = null) {
  const init = { method, signal, headers: { accept: onLine ? 'application/x-ndjson, application/problem+json' : 'application/json, application/problem+json' } };
  if (token) init.headers.authorization = `Bearer ${token}`;
  if (body instanceof FormData) {
    // the browser writes the multipart boundary into the content type
    init.body = body;
  } else if (typeof body === 'string') {
    // JSON serialised by the caller (a plan whose grid was serialised once for all planners)
    init.headers['content-type'] = 'application/json';
    init.body = body;
  } else if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    if (e && e.name === 'AbortError') throw new ApiError({ status: -1, title: 'Superseded', type: 'aborted' });
    throw new ApiError({ title: 'Cannot reach the server', detail: String(e.message || e) });
  }
  if (onLine && res.ok) {
    // a stream of JSON lines: each handed over as soon as it is whole
    const reader = res.body.getReader();
    const decoder = new TextDecoder();
    let buf = '';
    try {
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buf += decoder.decode(value, { stream: true });
        let nl;
        while ((nl = buf.indexOf('\n')) >= 0) {
          const line = buf.slice(0, nl);
          buf = buf.slice(nl + 1);
          if (line.trim()) onLine(JSON.parse(line));
        }
      }
    } catch (e) {
      if (e && e.name === 'AbortError') throw new ApiError({ status: -1, title: 'Superseded', type: 'aborted' });
      throw new ApiError({ title: 'Cannot reach the server', detail: String(e.message || e) });
    }
    return { data: null, headers: res.headers, status: res.status };
  }
  const text = await res.text();
  let data = null;
  if (text) {
    try {
      data = JSON.parse(text);
    } catch {
      data = null;
    }
  }
  if (!res.ok) {
    if (data && typeof data === 'object' && data.title) {
      throw new ApiError({ status: res.status, ...data });
    }
    const e = new ApiError({ status: res.status, title: res.statusText || 'Error', detail: text.slice(0, 200) });
    // a body that is not a problem (a degraded /readyz's) stays readable
    e.body = data;
    throw e;
  }
  return { data, headers: res.headers, status: res.status };
}

export const api = {
  /** The server's readiness: a degraded server answers 503 with the same body, which says what is missing. */
  ready: async () => {
    try {
      return (await request('GET', '/readyz')).data;
    } catch (e) {
      if (e instanceof ApiError && e.status === 503 && e.body && e.body.status) return e.body;
      throw e;
    }
  },
  scenes: async () => (await request('GET', '/v1/scenes')).data.scenes,
  scenarios: async () => (await request('GET', '/v1/scenarios')).data.scenarios,
  /** The plan knobs as the server declares them, and its named sets of values. */
  params: async () => (await request('GET', '/v1/params')).data,
  planners: async () => (await request('GET', '/v1/planners')).data,
  scene: async (name) => (await request('GET', `/v1/scenes/${encodeURIComponent(name)}`)).data,
  /** A plan (a request object, or its JSON); `signal` aborts it (a newer edit supersedes it),
   * rejecting with type `aborted`. */
  plan: async (req, signal) => (await request('POST', '/v1/plan', req, signal)).data,
  /** A batch of plans on one scene (a request object, or its JSON): its items, in order, each
   * `{planner, plan}` or `{planner, problem}`; `signal` aborts it as for `plan`. */
  planBatch: async (req, signal) => (await request('POST', '/v1/plan/batch', req, signal)).data.plans,
  /** The same batch streamed (`application/x-ndjson`): `onItem({index, planner, plan | problem})`
   * as each plan ends, fast planners first; resolves when the last has come. */
  planStream: async (req, signal, onItem) => {
    await request('POST', '/v1/plan/batch', req, signal, onItem);
  },
  models: async () => (await request('GET', '/v1/models')).data,
  /** The stored maps' summaries. */
  maps: async () => (await request('GET', '/v1/maps')).data.maps,
  /** A stored map's occupancy grid (a scene's `map`). */
  mapGrid: async (name) => (await request('GET', `/v1/maps/${encodeURIComponent(name)}/grid`)).data,
  model: async (id) => (await request('GET', `/v1/models/${encodeURIComponent(id)}`)).data,
  /** Stores a map_server map (a FormData of `yaml` and `image`) as `name`; its summary. */
  putMap: async (name, form) => (await request('PUT', `/v1/maps/${encodeURIComponent(name)}`, form)).data,
  /** Deletes a stored map (authorised, as every write is). */
  deleteMap: async (name) => {
    await request('DELETE', `/v1/maps/${encodeURIComponent(name)}`);
  },
  /** The training jobs (authorised as writes are: where the page may not train, it gets 401/403). */
  jobs: async () => (await request('GET', '/v1/train')).data.jobs,
  startTraining: async (body) => {
    const r = await request('POST', '/v1/train', body);
    return { job: r.data, location: r.headers.get('location') };
  },
  job: async (id) => (await request('GET', `/v1/train/${encodeURIComponent(id)}`)).data,
  cancelJob: async (id) => (await request('DELETE', `/v1/train/${encodeURIComponent(id)}`)).data,

  /**
   * Follows a job's Server-Sent Events; calls onProgress(job) for every `progress` event and
   * onEnd(job) once the job is no longer running. Returns a function that stops following.
   */
  follow(id, onProgress, onEnd, onError) {
    const es = new EventSource(`/v1/train/${encodeURIComponent(id)}/events`);
    let last = null;
    let ended = false;
    const end = (job) => {
      if (ended) return;
      ended = true;
      es.close();
      onEnd(job);
    };
    es.addEventListener('progress', (ev) => {
      last = JSON.parse(ev.data);
      onProgress(last);
      if (last.state !== 'running') end(last);
    });
    es.onerror = async () => {
      // the stream ends after the final state; anything else is a lost connection
      if (ended) return;
      es.close();
      try {
        const job = await api.job(id);
        if (job.state !== 'running') {
          onProgress(job);
          end(job);
          return;
        }
        onError(new ApiError({ title: 'Lost the progress stream', detail: 'the job is still running; reload to follow it again' }));
      } catch (e) {
        onError(e);
      }
    };
    return () => {
      ended = true;
      es.close();
    };
  },
};
