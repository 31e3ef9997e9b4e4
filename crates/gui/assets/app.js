// uavplan scenario GUI: design a scenario, fly it, inject events, watch the team replan.
// A plain ES module with no dependencies; it talks only to the local server's JSON API.

const NS = 'http://www.w3.org/2000/svg';
const PALETTE = ['#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf',
  '#e377c2', '#8c564b', '#bcbd22', '#393b79', '#7f7f7f'];
// Tool name -> [button id, hint shown over the map].
const TOOLS = {
  select: ['tool-select', 'Click an entity to select it; drag a vehicle or target to move it.'],
  vehicle: ['tool-vehicle', 'Click the map to add a vehicle.'],
  target: ['tool-target', 'Click the map to add a target.'],
  obstacle: ['tool-obstacle', 'Click to add vertices; double-click (or Finish polygon) to close the obstacle.'],
  sam: ['tool-sam', 'Click the map to add a SAM site (a no-fly disc: set its radius and risk in the panel).'],
  region: ['tool-region', 'Click to add vertices; double-click (or Finish polygon) to close the uncertainty region.'],
  kill: ['kill-tool', 'Click a vehicle to lose it now.'],
  'add-target': ['add-target-tool', 'Click the map to pop up a target now.'],
  'add-obstacle': ['add-obstacle-tool', 'Click vertices; double-click (or Finish polygon) to pop up the obstacle now.'],
  'remove-target': ['remove-target-tool', 'Click a target to remove it now.'],
  'remove-obstacle': ['remove-obstacle-tool', 'Click an obstacle (or a no-fly SAM site) to remove it now.'],
};
const DESIGN_TOOLS = ['vehicle', 'target', 'obstacle', 'sam', 'region'];
const POLYGON_TOOLS = ['obstacle', 'region', 'add-obstacle'];
const EVENT_TOOLS = ['kill', 'add-target', 'add-obstacle', 'remove-target', 'remove-obstacle'];
const NAMES = { vehicle: 'Vehicle', target: 'Target', obstacle: 'Obstacle', sam: 'SAM site', region: 'Uncertainty region' };

const $ = (id) => document.getElementById(id);
const svg = $('map');

const state = {
  file: null, scenario: null,
  tool: 'select', sel: null, pending: [], drag: null,
  run: null, report: null,            // last /api/run response, and its report while a run exists
  t: 0, endT: 0, playing: false, busy: false, raf: 0, last: null, speed: 20,
  runSeq: 0, rest: false, abort: null,  // the latest run asked for; its rest still coming; its fetch
  unit: 1, checkSeq: 0, note: null,
  keys: { entities: null, plan: null },
  vEls: new Map(), vpos: new Map(), tpos: new Map(),  // vehicle elements, drawn positions
  tlabelBoxes: [],  // where the target labels are, as labelBox gives them
  tmarkBoxes: [],  // where the target markers are, as boxes of the same form
};

// ---------- small helpers ----------

function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function html(tag, text, cls) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
}

const fmt = (x, d = 1) => Number(x).toFixed(d);
// `n` and the noun, plural unless `n` is 1: `1 vehicle`, `0 SAM sites` (as `uavplan` writes).
const count = (n, noun) => `${n} ${n === 1 ? noun : `${noun}s`}`;
const colour = (id) => PALETTE[(Math.max(1, id) - 1) % PALETTE.length];
const maxId = (arr) => arr.reduce((m, x) => Math.max(m, x.id), 0);

// The scenario's y grows upward; SVG's grows downward: flip inside the world rectangle.
function fy(y) { const w = state.scenario.world; return w.min[1] + w.max[1] - y; }
function pts(vs) { return vs.map((p) => `${p[0]},${fy(p[1])}`).join(' '); }

// Screen point of a mouse event to world coordinates.
function toWorld(e) {
  const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(svg.getScreenCTM().inverse());
  return [p.x, fy(p.y)];
}

// Rounds a clicked position to a sensible number of decimals for the world's size.
function roundPos(p) {
  const w = state.scenario.world;
  const span = Math.max(w.max[0] - w.min[0], w.max[1] - w.min[1]);
  const d = Math.max(0, Math.min(6, -Math.floor(Math.log10(span / 1000)))) || 0;
  return p.map((v) => Number(v.toFixed(d)));
}

// The event's variant name and payload: {"VehicleLost": 3} -> ["VehicleLost", 3].
function evKind(ev) { const k = Object.keys(ev.event)[0]; return [k, ev.event[k]]; }
function evLabel(ev) { const [k, v] = evKind(ev); return `${k}(${typeof v === 'object' ? v.id : v})`; }

// How many items of a time-sorted list have time <= t.
function countUpTo(list, t) { let n = 0; while (n < list.length && list[n].time <= t) n++; return n; }

function listOf(kind) {
  const sc = state.scenario;
  return { vehicle: sc.vehicles, target: sc.targets, obstacle: sc.obstacles, sam: sc.sam_sites,
    region: sc.uncertainty_regions }[kind];
}

// The next free id; targets and obstacles count those that events pop up too.
function nextId(kind) {
  const sc = state.scenario;
  const popped = (name) => sc.events.map((e) => e.event[name]).filter(Boolean);
  if (kind === 'vehicle') return maxId(sc.vehicles) + 1;
  if (kind === 'target') return Math.max(maxId(sc.targets), maxId(popped('PopUpTarget'))) + 1;
  if (kind === 'region') return maxId(sc.uncertainty_regions) + 1;
  // Obstacles and SAM sites share one id space (RemoveObstacle lifts a no-fly site).
  return Math.max(maxId(sc.obstacles), maxId(sc.sam_sites), maxId(popped('PopUpObstacle'))) + 1;
}

// The live targets and obstacles at time t (t < 0: the start, without any event).
// targets: id -> {target, since}, `since` the time the current instance appeared.
function liveAt(t) {
  const sc = state.scenario;
  const targets = new Map(sc.targets.map((x) => [x.id, { target: x, since: -Infinity }]));
  const obstacles = new Map(sc.obstacles.map((x) => [x.id, x]));
  const removed = new Set();
  if (t >= 0) {
    for (const ev of sc.events) {
      if (ev.time > t) break;
      const [k, v] = evKind(ev);
      if (k === 'PopUpTarget') targets.set(v.id, { target: v, since: ev.time });
      else if (k === 'RemoveTarget') targets.delete(v);
      else if (k === 'PopUpObstacle') { obstacles.set(v.id, v); removed.delete(v.id); }
      else if (k === 'RemoveObstacle') { obstacles.delete(v); removed.add(v); }
    }
  }
  return { targets, obstacles, removed };
}

function lostAt(t) {
  return new Set((state.report ? state.report.lost : []).filter((l) => l.time <= t).map((l) => l.vehicle));
}

// Linear interpolation in a trajectory's [time, [x, y]] points.
function posAt(points, t) {
  const n = points.length;
  if (!n) return null;
  if (t <= points[0][0]) return points[0][1];
  if (t >= points[n - 1][0]) return points[n - 1][1];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (points[mid][0] <= t) lo = mid; else hi = mid;
  }
  const [t0, p0] = points[lo], [t1, p1] = points[hi];
  const f = t1 > t0 ? (t - t0) / (t1 - t0) : 1;
  return [p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1])];
}

// ---------- server ----------

// The error of a failed request: the server's message and problems, or the HTTP status.
function apiError(data, res) {
  const err = new Error((data && data.error) || `HTTP ${res.status} ${res.statusText}`);
  err.problems = (data && data.problems) || [];
  return err;
}

async function api(method, url, body) {
  const opts = body === undefined ? { method }
    : { method, headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) };
  const res = await fetch(url, opts);
  const data = await res.json().catch(() => null);
  if (!res.ok) throw apiError(data, res);
  return data;
}

// Replaces the messages area with one message and an optional list of problems.
function say(kind, text, problems) {
  const box = $('messages');
  box.replaceChildren();
  if (state.note) { box.append(html('p', state.note, 'msg info')); state.note = null; }
  box.append(html('p', text, `msg ${kind}`));
  if (problems && problems.length) {
    const ul = html('ul', undefined, 'problems');
    for (const p of problems) ul.append(html('li', p));
    box.append(ul);
  }
}

async function check() {
  const seq = ++state.checkSeq;
  try {
    const r = await api('POST', '/api/check', state.scenario);
    if (seq !== state.checkSeq) return;  // a newer edit was checked meanwhile
    if (r.ok) say('ok', 'Scenario is valid.');
    else say('error', `${r.problems.length} problem(s):`, r.problems);
  } catch (e) {
    if (seq === state.checkSeq) say('error', `Check failed: ${e.message}`, e.problems);
  }
}

async function loadList(selected) {
  try {
    const r = await api('GET', '/api/scenarios');
    const sel = $('scenario-select');
    sel.replaceChildren(new Option('— open a scenario —', ''));
    // Files that do not open as a mission scenario are marked, with why as their tooltip.
    const unopenable = new Map((r.unopenable || []).map((u) => [u.file, u]));
    for (const f of r.scenarios) {
      const u = unopenable.get(f);
      const option = new Option(u ? `${f} (${u.kind === 'search' ? 'search scenario' : 'invalid'})` : f, f);
      if (u) option.title = u.error;
      sel.add(option);
    }
    sel.value = r.scenarios.includes(selected) ? selected : '';
  } catch (e) {
    say('error', `Cannot list scenarios: ${e.message}`, e.problems);
  }
}

async function openFile(file) {
  try {
    const r = await api('GET', `/api/scenarios/${encodeURIComponent(file)}`);
    setScenario(r.scenario, r.file || file);
  } catch (e) {
    say('error', `Cannot open ${file}: ${e.message}`, e.problems);
  }
}

function blankScenario() {
  return { name: 'untitled', world: { min: [0, 0], max: [100, 100] },
    vehicles: [], targets: [], obstacles: [], events: [] };
}

function setScenario(sc, file) {
  for (const k of ['vehicles', 'targets', 'obstacles', 'sam_sites', 'uncertainty_regions', 'events']) {
    if (!Array.isArray(sc[k])) sc[k] = [];
  }
  dropRun();
  Object.assign(state, { scenario: sc, file, sel: null, pending: [] });
  $('save-name').value = file || 'untitled.ron';
  $('scenario-name').value = sc.name;
  renderWorldFields();
  renderScene(); renderEditor(); renderEventList(); check();
}

// The world rectangle's corners, edited like an entity; the map is redrawn to the new world.
function renderWorldFields() {
  const box = $('world-fields'), w = state.scenario.world;
  box.replaceChildren();
  for (const [name, corner, axis] of [['world-min-x', 'min', 0], ['world-min-y', 'min', 1],
    ['world-max-x', 'max', 0], ['world-max-y', 'max', 1]]) {
    field(box, name, w[corner][axis], (v) => { w[corner][axis] = Number(v); });
  }
}

async function save() {
  let name = $('save-name').value.trim();
  if (!name) { say('error', 'Enter a file name to save as.'); return; }
  name = name.replace(/\.(ron|json)$/i, '') + '.ron';  // the server saves .ron files only
  try {
    const r = await api('PUT', `/api/scenarios/${encodeURIComponent(name)}`, state.scenario);
    state.file = (r && r.file) || name;
    $('save-name').value = state.file;
    await loadList(state.file);
    say('ok', `Saved as ${state.file}.`);
  } catch (e) {
    say('error', `Save failed: ${e.message}`, e.problems);
  }
}

// ---------- drawing ----------

// The map's font size and a vehicle marker's radius, in map units (a hundredth of the
// world's larger side).
const LABEL_EM = 2.8;
const VEHICLE_RADIUS = 1.8;

const layers = {};
for (const name of ['static', 'entities', 'plans', 'vehicles', 'tlabels', 'vlabels', 'overlay']) {
  layers[name] = el('g', { id: `layer-${name}`, class: `layer layer-${name}` }, svg);
}

// Rebuilds the whole map; used when the scenario or the report changes, never per frame.
function renderScene() {
  const sc = state.scenario, w = sc.world;
  let dx = w.max[0] - w.min[0], dy = w.max[1] - w.min[1];
  if (!(dx > 0 && dy > 0)) { dx = 100; dy = 100; }  // invalid world: the check reports it
  state.unit = Math.max(dx, dy) / 100;
  const pad = state.unit * 4;
  svg.setAttribute('viewBox', `${w.min[0] - pad} ${w.min[1] - pad} ${dx + 2 * pad} ${dy + 2 * pad}`);
  svg.setAttribute('font-size', fmt(state.unit * LABEL_EM, 3));
  layers.static.replaceChildren();
  el('rect', { id: 'world', class: 'border', x: w.min[0], y: w.min[1], width: dx, height: dy }, layers.static);
  for (const r of sc.uncertainty_regions) {
    el('polygon', { id: `region-${r.id}`, class: 'region', 'data-kind': 'region', 'data-id': r.id,
      points: pts(r.vertices) }, layers.static);
  }
  state.keys = { entities: null, plan: null };
  layers.plans.replaceChildren();
  if (!state.report) renderEntities(liveAt(-1), new Map());
  renderVehicles();
  renderOverlay();
  if (state.report) updateRun(true);
  else $('clock').textContent = 't = 0.0 s';
  highlight();
  $('stats').textContent = contents(sc);
}

// What a scenario holds, in the words of `uavplan check`: `1 vehicle, 3 targets, 0 obstacles,
// 2 SAM sites, 4 events` (SAM sites and uncertainty regions only when there are some).
function contents(sc) {
  const parts = [count(sc.vehicles.length, 'vehicle'), count(sc.targets.length, 'target'),
    count(sc.obstacles.length, 'obstacle')];
  if (sc.sam_sites.length) parts.push(count(sc.sam_sites.length, 'SAM site'));
  if (sc.uncertainty_regions.length) {
    parts.push(count(sc.uncertainty_regions.length, 'uncertainty region'));
  }
  parts.push(count(sc.events.length, 'event'));
  return parts.join(', ');
}

// SAM sites, obstacles and targets as live at some time; `visited`: target id -> visit time.
function renderEntities(live, visited) {
  const sc = state.scenario, u = state.unit, g = layers.entities;
  g.replaceChildren(); layers.tlabels.replaceChildren(); state.tpos.clear(); state.tlabelBoxes = [];
  state.tmarkBoxes = [];
  for (const s of sc.sam_sites) {
    if (live.removed.has(s.id)) continue;
    const risk = s.risk && typeof s.risk === 'object' && s.risk.Risk;
    el('circle', { id: `sam-${s.id}`, class: risk ? 'sam risk' : 'sam nofly', 'data-kind': 'sam',
      'data-id': s.id, cx: s.position[0], cy: fy(s.position[1]), r: s.radius }, g);
  }
  for (const o of live.obstacles.values()) {
    el('polygon', { id: `obstacle-${o.id}`, class: 'obstacle', 'data-kind': 'obstacle',
      'data-id': o.id, points: pts(o.vertices) }, g);
  }
  for (const { target: tg, since } of live.targets.values()) {
    const [x, y] = tg.position, Y = fy(y), r = u * 1.6;
    const done = visited.has(tg.id) && visited.get(tg.id) >= since;
    el('polygon', { id: `target-${tg.id}`, class: done ? 'target visited' : 'target',
      'data-kind': 'target', 'data-id': tg.id,
      points: `${x},${Y - r} ${x + r},${Y} ${x},${Y + r} ${x - r},${Y}` }, g);
    const lx = x + r * 1.1, ly = Y - r * 0.5, text = `T${tg.id}`;
    const label = el('text', { x: lx, y: ly, class: done ? 'label visited' : 'label' }, layers.tlabels);
    label.textContent = text;
    state.tpos.set(tg.id, tg.position);
    state.tlabelBoxes.push(labelBox(lx, ly, text.length, 'start'));
    state.tmarkBoxes.push([x - r, Y - r, x + r, Y + r]);
  }
}

function renderVehicles() {
  layers.vehicles.replaceChildren(); layers.vlabels.replaceChildren();
  state.vEls.clear(); state.vpos.clear();
  const u = state.unit, c2 = 2.2 * u;
  for (const v of state.scenario.vehicles) {
    const g = el('g', { id: `vehicle-${v.id}`, class: 'vehicle', 'data-kind': 'vehicle', 'data-id': v.id }, layers.vehicles);
    el('circle', { r: u * VEHICLE_RADIUS, style: `fill:${colour(v.id)}` }, g);
    el('path', { class: 'cross', d: `M${-c2},${-c2}L${c2},${c2}M${-c2},${c2}L${c2},${-c2}` }, g);
    const label = el('text', { class: 'label' }, layers.vlabels);
    label.textContent = `V${v.id}`;
    state.vEls.set(v.id, { g, label });
    placeVehicle(v.id, v.position);
  }
}

// Moves one vehicle marker: a few setAttribute calls and box tests, cheap enough for every
// frame. The label takes the first free place of: upper left, upper right, lower left, lower
// right of the marker, where free means over no target's label or marker and no other
// vehicle's marker or label (upper left when none is free). So a vehicle at or beside a
// target, or beside another vehicle, leaves every name readable.
function placeVehicle(id, p) {
  const e = state.vEls.get(id);
  if (!e) return;
  const x = p[0], y = fy(p[1]), u = state.unit;
  e.g.setAttribute('transform', `translate(${x.toFixed(3)},${y.toFixed(3)})`);
  state.vpos.set(id, p);
  const r = VEHICLE_RADIUS * u;
  const free = (box) => {
    if (state.tlabelBoxes.some((b) => overlap(b, box))) return false;
    if (state.tmarkBoxes.some((b) => overlap(b, box))) return false;
    for (const [other, q] of state.vpos) {
      if (other === id) continue;
      const ox = q[0], oy = fy(q[1]), placed = state.vEls.get(other);
      if (overlap([ox - r, oy - r, ox + r, oy + r], box) ||
        (placed && placed.box && overlap(placed.box, box))) return false;
    }
    return true;
  };
  const n = e.label.textContent.length, dx = 2.2 * u, above = y - 1.6 * u;
  const below = y + 1.6 * u + LABEL_EM * u;
  const spots = [[x - dx, above, 'end'], [x + dx, above, 'start'], [x - dx, below, 'end'],
    [x + dx, below, 'start']];
  const [lx, ly, anchor] = spots.find(([sx, sy, a]) => free(labelBox(sx, sy, n, a))) || spots[0];
  e.label.setAttribute('x', lx.toFixed(3));
  e.label.setAttribute('y', ly.toFixed(3));
  e.label.setAttribute('text-anchor', anchor);
  e.box = labelBox(lx, ly, n, anchor);
}

// The box [left, top, right, bottom] of a map label of `chars` characters at (x, y) (its
// baseline), estimated from the font size: the labels are short ids, and measuring them
// (getBBox) every frame would cost a layout.
function labelBox(x, y, chars, anchor) {
  const em = LABEL_EM * state.unit, w = 0.62 * em * chars;
  const l = anchor === 'end' ? x - w : x;
  return [l, y - em, l + w, y];
}

function overlap(a, b) {
  return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

// The current plan of every live vehicle: its route polyline and numbered target order.
// A target's number takes the first free place of: lower left, lower right, upper left,
// below the target, where free means over no target's name or marker and no other number
// (lower left when none is free), so numbers in a tight cluster of targets stay readable.
function renderPlans(idx, lost) {
  const g = layers.plans;
  g.replaceChildren();
  const r = state.report.replans[idx];
  if (!r) return;
  const live = liveAt(r.time), u = state.unit;
  const taken = state.tlabelBoxes.concat(state.tmarkBoxes);
  const place = (x, y, chars) => {
    const spots = [[x - 1.7 * u, y + 3 * u, 'end'], [x + 1.7 * u, y + 3 * u, 'start'],
      [x - 1.7 * u, y - 1.2 * u, 'end'], [x, y + 5 * u, 'middle']];
    const boxOf = ([sx, sy, anchor]) => anchor === 'middle'
      ? labelBox(sx - 0.31 * LABEL_EM * u * chars, sy, chars, 'start')
      : labelBox(sx, sy, chars, anchor);
    const spot = spots.find((s) => !taken.some((b) => overlap(b, boxOf(s)))) || spots[0];
    taken.push(boxOf(spot));
    return spot;
  };
  for (const route of r.routes) {
    if (lost.has(route.vehicle)) continue;
    const c = colour(route.vehicle);
    // Robust planning: the nominal paths of the same plan, dashed, under the robust ones.
    if (route.nominal_waypoints) {
      el('polyline', { id: `nominal-${route.vehicle}`, class: 'plan nominal',
        points: pts(route.nominal_waypoints), style: `stroke:${c}` }, g);
    }
    el('polyline', { id: `plan-${route.vehicle}`, class: 'plan', 'data-kind': 'plan',
      'data-id': route.vehicle, points: pts(route.waypoints), style: `stroke:${c}` }, g);
    route.targets.forEach((tid, i) => {
      const entry = live.targets.get(tid);
      if (!entry) return;
      const [x, y] = entry.target.position, text = String(i + 1);
      const [nx, ny, anchor] = place(x, fy(y), text.length);
      const n = el('text', { class: 'order', 'data-vehicle': route.vehicle, 'data-target': tid,
        x: fmt(nx, 3), y: fmt(ny, 3), 'text-anchor': anchor, style: `fill:${c}` }, g);
      n.textContent = text;
    });
  }
}

function renderOverlay() {
  const g = layers.overlay;
  g.replaceChildren();
  if (!state.pending.length || !state.scenario) return;
  el('polyline', { class: 'pending', points: pts(state.pending) }, g);
  for (const p of state.pending) el('circle', { class: 'vertex', cx: p[0], cy: fy(p[1]), r: state.unit * 0.6 }, g);
}

function highlight() {
  for (const e of svg.querySelectorAll('.selected')) e.classList.remove('selected');
  const s = state.sel;
  const e = s && document.getElementById(`${s.kind}-${s.id}`);
  if (e) e.classList.add('selected');
}

// ---------- the run ----------

// Per frame: clock and vehicle positions; entities and plans only when they change.
function updateRun(force) {
  const rep = state.report;
  if (!rep) return;
  const t = state.t;
  $('clock').textContent = `t = ${fmt(t)} s`;
  for (const tr of rep.trajectories) { const p = posAt(tr.points, t); if (p) placeVehicle(tr.vehicle, p); }
  const lost = lostAt(t);
  const key = `${countUpTo(state.scenario.events, t)}|${countUpTo(rep.visited, t)}|${lost.size}`;
  if (force || key !== state.keys.entities) {
    state.keys.entities = key;
    const visited = new Map(rep.visited.filter((v) => v.time <= t).map((v) => [v.target, v.time]));
    renderEntities(liveAt(t), visited);
    for (const [id, e] of state.vEls) e.g.classList.toggle('lost', lost.has(id));
    highlight();
  }
  let idx = -1;
  while (idx + 1 < rep.replans.length && rep.replans[idx + 1].time <= t) idx++;
  const pkey = `${idx}|${lost.size}`;
  if (force || pkey !== state.keys.plan) {
    state.keys.plan = pkey;
    renderPlans(idx, lost);
    highlightTimeline(idx);
  }
}

function renderTimeline() {
  const ol = $('timeline');
  ol.replaceChildren();
  if (!state.report) return;
  const ms = (x) => fmt((x || 0) * 1000, 1);
  state.report.replans.forEach((r, i) => {
    const li = Object.assign(html('li', undefined, 'replan'), { title: 'Click to jump to this replan' });
    li.dataset.index = i;
    const s = r.seconds || {};
    const plans = r.routes.map((rt) => `V${rt.vehicle}: ${rt.targets.map((t) => `T${t}`).join(' ') || '—'}`);
    if (r.unassigned.length) plans.push(`unassigned: ${r.unassigned.map((x) => `T${x.target}`).join(' ')}`);
    li.append(html('div', `t = ${fmt(r.time)} s — ${r.trigger}`, 'trigger'),
      html('div', plans.join(' · '), 'assignment'),
      html('div', `visibility ${ms(s.visibility)} · dijkstra ${ms(s.dijkstra)} · ` +
        `assignment ${ms(s.assignment)} · paths ${ms(s.paths)} ms`, 'phases'));
    li.addEventListener('click', () => { state.t = Math.min(r.time, state.endT); updateRun(); });
    ol.append(li);
  });
}

function highlightTimeline(idx) {
  for (const li of $('timeline').children) {
    const on = Number(li.dataset.index) === idx;
    li.classList.toggle('current', on);
    if (on) li.scrollIntoView({ block: 'nearest' });
  }
}

// The server-sent events of a streamed response, as {event, data} with data parsed as JSON.
async function* sseEvents(res) {
  const reader = res.body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = '';
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return;
    buffer += value;
    let end;
    while ((end = buffer.indexOf('\n\n')) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      let event = 'message', data = '';
      for (const line of block.split('\n')) {
        if (line.startsWith('event:')) event = line.slice(6).trim();
        else if (line.startsWith('data:')) data += line.slice(5).replace(/^ /, '');
      }
      yield { event, data: JSON.parse(data) };
    }
  }
}

// POST /api/run as a stream: the server sends the run up to `until` (the current time after
// an injected event, 0 for a new run) at once, then the run so far as it flies, and the whole
// run last; each replaces the one shown. The clock plays on up to the end of what has come.
// keepT: continue from the current time. Resolves when the first part is shown.
async function startRun(keepT, until = keepT ? state.t : 0) {
  const seq = ++state.runSeq;
  if (state.abort) state.abort.abort();  // the run still streaming is not wanted any more
  const abort = new AbortController();
  Object.assign(state, { busy: true, rest: false, abort });
  updateControls();
  const alpha = $('robust').checked ? Number($('alpha').value) : null;
  const assigner = $('assigner').value;
  const request = { scenario: state.scenario, alpha, assigner, horizon: 2, until, stream: true };
  let events, res;
  try {
    res = await fetch('/api/run', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(request), signal: abort.signal,
    });
    if (!res.ok) throw apiError(await res.json().catch(() => null), res);
    events = sseEvents(res);
    const first = await events.next();
    if (first.done) throw new Error('the server ended the run without a report');
    if (first.value.event === 'error') throw apiError(first.value.data, res);
    if (seq !== state.runSeq) return false;
    showRun(first.value.data, keepT);
    state.rest = first.value.data.report.end === 'in_flight';
  } catch (e) {
    if (e.name !== 'AbortError' && seq === state.runSeq) say('error', `Run failed: ${e.message}`, e.problems);
    return false;
  } finally {
    if (seq === state.runSeq) Object.assign(state, { busy: false, last: null });
    updateControls();
  }
  if (state.rest) {
    (async () => {
      for await (const { event, data } of events) {
        if (seq !== state.runSeq || !state.report) return;
        if (event === 'error') throw apiError(data, res);
        showRun(data, true);
      }
    })()
      .catch((e) => { if (e.name !== 'AbortError' && seq === state.runSeq) say('error', `Run failed: ${e.message}`, e.problems); })
      .finally(() => { if (seq === state.runSeq) { state.rest = false; updateControls(); } });
  }
  return true;
}

// Shows a /api/run response: the timeline, the map at the clock, the summary.
function showRun(resp, keepT) {
  const started = performance.now();
  try { drawRun(resp, keepT); } finally {
    const timings = window.uavplanTimings;
    timings.maxRedrawMs = Math.max(timings.maxRedrawMs, performance.now() - started);
  }
}

function drawRun(resp, keepT) {
  const rep = resp.report;
  Object.assign(state, { run: resp, report: rep });
  const ends = rep.trajectories.map((tr) => (tr.points.length ? tr.points[tr.points.length - 1][0] : 0));
  state.endT = Math.max(rep.end_time || 0, ...ends);
  state.t = keepT ? Math.min(state.t, state.endT) : 0;
  renderTimeline();
  renderScene();  // draws the run at state.t
  if (rep.end === 'in_flight') {
    say('info', `Run: ${count(rep.replans.length, 'replan')} to t = ${fmt(rep.end_time)} s; ` +
      'planning the rest...');
    return;
  }
  say('ok', `Run: ${rep.end} at t = ${fmt(rep.end_time)} s; ` +
    `${count(rep.replans.length, 'replan')}, ${count(rep.visited.length, 'visit')} ` +
    `(value ${fmt(rep.earned.value)}, ${fmt(rep.earned.discounted)} discounted to the start), ` +
    `${rep.lost.length} lost, ${rep.unassigned.length} unassigned.`,
    rep.unassigned.map((u) => `target ${u.target}: ${u.reason}`));
}

// Leaves run mode (the injected events stay in the scenario). The run goes too, so that
// Export run never exports a run of another scenario or of an older version of this one.
function dropRun() {
  pause();
  state.runSeq++;  // a run still being planned is forgotten
  if (state.abort) state.abort.abort();
  Object.assign(state, { run: null, report: null, t: 0, rest: false });
  $('timeline').replaceChildren();
  $('clock').textContent = 't = 0.0 s';
  layers.plans.replaceChildren();
  updateControls();
}

function play() {
  if (state.playing || !state.report) return;
  Object.assign(state, { playing: true, last: null, raf: requestAnimationFrame(frame) });
  updateControls();
}

function pause() {
  state.playing = false;
  cancelAnimationFrame(state.raf);
  updateControls();
}

// The page's own work per animation frame, and the time from an injected event to its replan
// on the map, for a person or the browser test to read (docs/gui.md).
// Each report's redraw (`showRun`) is work on the same thread: `maxRedrawMs`.
window.uavplanTimings = { frames: 0, maxFrameMs: 0, framesOver50: 0, totalFrameMs: 0, replanMs: [], maxRedrawMs: 0 };

function frame(ts) {
  if (!state.playing) return;
  const started = performance.now();
  if (state.last !== null && !state.busy) {
    const dt = Math.min(0.25, (ts - state.last) / 1000);  // a hidden tab must not jump ahead
    state.t = Math.min(state.endT, state.t + dt * state.speed);
  }
  state.last = ts;
  updateRun();
  const work = performance.now() - started, timings = window.uavplanTimings;
  Object.assign(timings, {
    frames: timings.frames + 1, maxFrameMs: Math.max(timings.maxFrameMs, work),
    framesOver50: timings.framesOver50 + (work > 50 ? 1 : 0), totalFrameMs: timings.totalFrameMs + work,
  });
  if (state.t >= state.endT && !state.busy && !state.rest) { pause(); return; }
  state.raf = requestAnimationFrame(frame);
}

// Adds an event at the current time (rounded down to 0.1 s, so that it has happened by the
// time shown) and replays the mission with it.
async function inject(event) {
  if (!state.report || state.busy) return;
  const time = Math.floor(state.t * 10) / 10;
  const evs = state.scenario.events, before = evs.slice();
  const i = evs.findIndex((ev) => ev.time > time);  // after the events of the same time
  evs.splice(i < 0 ? evs.length : i, 0, { time, event });
  const clicked = performance.now();
  const shown = await startRun(true, time);
  if (shown) window.uavplanTimings.replanMs.push(performance.now() - clicked);
  if (!shown) {
    state.scenario.events = before;  // the server refused it: forget the event
    updateRun(true);
  }
  renderEventList();
}

// ---------- design edits ----------

// After every design edit: leave run mode, redraw, check.
function afterEdit() {
  discardRun();
  renderScene(); renderEventList(); check();
}

function discardRun() {
  if (state.report) { dropRun(); state.note = 'Run discarded: the scenario was edited.'; }
}

function select(hit) { state.sel = hit; highlight(); renderEditor(); }

function deleteSelected() {
  const s = state.sel, list = s && listOf(s.kind);
  const i = list ? list.findIndex((x) => x.id === s.id) : -1;
  if (i < 0) return;
  list.splice(i, 1);
  state.sel = null;
  afterEdit(); renderEditor();
}

function addVertex(p) {
  const last = state.pending[state.pending.length - 1];
  // The second click of a double-click lands on the last vertex: ignore it.
  if (last && Math.hypot(p[0] - last[0], p[1] - last[1]) < state.unit * 0.5) return;
  state.pending.push(p);
  renderOverlay(); updateControls();
}

function finishPolygon() {
  const vs = state.pending;
  if (vs.length < 3) { say('error', 'A polygon needs at least 3 vertices.'); return; }
  state.pending = [];
  renderOverlay(); updateControls();
  if (state.tool === 'region') {
    const id = nextId('region');
    state.scenario.uncertainty_regions.push({ id, vertices: vs, sigma: 0.2 });
    state.sel = { kind: 'region', id };
    afterEdit(); renderEditor();
    return;
  }
  const id = nextId('obstacle');
  if (state.tool === 'add-obstacle') { inject({ PopUpObstacle: { id, vertices: vs } }); return; }
  state.scenario.obstacles.push({ id, vertices: vs });
  state.sel = { kind: 'obstacle', id };
  afterEdit(); renderEditor();
}

// One labelled input of the editor; apply(value) returns false when it changed nothing.
function field(box, name, value, apply, type = 'number') {
  const label = html('label', undefined, 'row');
  const input = Object.assign(document.createElement('input'), { id: `f-${name}`, type, value });
  if (type === 'number') input.step = 'any';
  input.addEventListener('change', () => { if (apply(input.value) !== false) afterEdit(); });
  label.append(html('span', name), input);
  box.append(label);
}

// The side panel's editor for the selected entity. Invalid values are kept, so that the
// check shows what is wrong with them.
function renderEditor() {
  const box = $('editor');
  box.replaceChildren();
  const s = state.sel;
  if (!s) { box.append(html('p', 'Nothing selected.', 'muted')); return; }
  box.append(html('h3', `${NAMES[s.kind] || s.kind} ${s.id}`));
  const list = listOf(s.kind);
  const ent = list && list.find((x) => x.id === s.id);
  if (!ent) { box.append(html('p', 'Added by an event: not editable here.', 'muted')); return; }
  const num = Number;
  if (ent.position) {
    field(box, 'x', ent.position[0], (v) => { ent.position[0] = num(v); });
    field(box, 'y', ent.position[1], (v) => { ent.position[1] = num(v); });
  }
  if (s.kind === 'vehicle') {
    field(box, 'speed', ent.speed, (v) => { ent.speed = num(v); });
    field(box, 'kind', ent.kind ?? 'uav', (v) => { ent.kind = v.trim(); }, 'text');
    field(box, 'available_at', ent.available_at ?? 0, (v) => { ent.available_at = num(v); });
  } else if (s.kind === 'target') {
    field(box, 'value', ent.value, (v) => { ent.value = num(v); });
    field(box, 'kinds', (ent.kinds || []).join(', '), (v) => {
      ent.kinds = v.split(',').map((k) => k.trim()).filter(Boolean);
    }, 'text');
    const win = ent.window || null;
    const setWindow = () => {
      const open = $('f-window-open').value.trim(), close = $('f-window-close').value.trim();
      if (open === '' && close === '') { ent.window = null; return true; }
      if (close === '') { say('error', 'A window needs a close time (leave both empty for none).'); return false; }
      ent.window = { open: open === '' ? 0 : num(open), close: num(close) };
      return true;
    };
    field(box, 'window-open', win ? win.open : '', setWindow);
    field(box, 'window-close', win ? win.close : '', setWindow);
    // "2+5, 3": after target 2 by at least 5 s, and after target 3.
    const afterText = (ent.after || []).map((a) => (a.gap ? `${a.target}+${a.gap}` : `${a.target}`)).join(', ');
    field(box, 'after', afterText, (v) => {
      const parts = v.split(',').map((x) => x.trim()).filter(Boolean);
      const after = parts.map((x) => x.match(/^T?(\d+)\s*(?:\+\s*([0-9.]+))?$/));
      const bad = parts.find((x, i) => !after[i]);
      if (bad !== undefined) {
        say('error', `after: "${bad}" is not a target id with an optional +gap (like 2+5).`);
        return false;
      }
      ent.after = after.map((m) => ({ target: Number(m[1]), gap: m[2] ? Number(m[2]) : 0 }));
      return true;
    }, 'text');
  } else if (s.kind === 'sam') {
    field(box, 'radius', ent.radius, (v) => { ent.radius = num(v); });
    // Empty: a no-fly disc; a number: crossing it is a risk with this sigma.
    const risk = ent.risk && ent.risk.Risk ? ent.risk.Risk.sigma : '';
    field(box, 'risk-sigma', risk, (v) => {
      ent.risk = v.trim() === '' ? 'NoFly' : { Risk: { sigma: num(v) } };
    }, 'text');
  } else if (s.kind === 'region') {
    field(box, 'sigma', ent.sigma, (v) => { ent.sigma = num(v); });
  } else if (s.kind === 'obstacle') {
    box.append(html('p', `${ent.vertices.length} vertices`, 'muted'));
  }
  box.append(Object.assign(html('button', 'Delete', 'danger'),
    { id: 'delete-entity', type: 'button', onclick: deleteSelected }));
}

function renderEventList() {
  const ol = $('events');
  ol.replaceChildren();
  state.scenario.events.forEach((ev, i) => {
    const li = html('li', `t = ${fmt(ev.time)} s — ${evLabel(ev)} `, 'event');
    li.append(Object.assign(html('button', '✕', 'small'),
      { type: 'button', title: 'Delete this event', onclick: () => removeEvent(i) }));
    ol.append(li);
  });
}

async function removeEvent(i) {
  if (state.busy) return;
  state.scenario.events.splice(i, 1);
  if (state.report) { await startRun(true); renderEventList(); } else afterEdit();
}

// ---------- tools and map input ----------

function setTool(name) {
  state.tool = name;
  state.pending = [];
  renderOverlay();
  for (const [k, [id]] of Object.entries(TOOLS)) {
    $(id).classList.toggle('active', k === name);
    $(id).setAttribute('aria-pressed', String(k === name));
  }
  $('hint').textContent = TOOLS[name][1];
  svg.dataset.tool = name;
  updateControls();
}

function updateControls() {
  const running = !!state.report, play = state.playing, busy = state.busy;
  for (const t of DESIGN_TOOLS) $(TOOLS[t][0]).disabled = play;
  for (const t of EVENT_TOOLS) $(TOOLS[t][0]).disabled = !running || busy;
  $('run').disabled = busy || play;
  $('pause').disabled = !play;
  $('step').disabled = busy;
  $('stop').disabled = !running;
  $('export-run').disabled = !state.run || state.rest;
  $('finish-polygon').disabled = state.pending.length < 3;
  // The planner's options wait for the first part of a run (their change flies it again).
  $('robust').disabled = busy;
  $('alpha').disabled = busy || !$('robust').checked;
  $('assigner').disabled = busy;
  $('editor').disabled = play;
  document.body.classList.toggle('running', running);
  document.body.classList.toggle('busy', busy);
  document.body.classList.toggle('planning', state.rest);  // the rest of a run on its way
  if ($(TOOLS[state.tool][0]).disabled && !(busy && EVENT_TOOLS.includes(state.tool))) setTool('select');
}

// The entity under a pointer event: its element, or else the nearest vehicle or target marker.
function pick(e, kinds) {
  const hit = e.target.closest ? e.target.closest('[data-kind]') : null;
  if (hit && kinds.includes(hit.dataset.kind)) return { kind: hit.dataset.kind, id: Number(hit.dataset.id) };
  const p = toWorld(e);
  let best = null, bd = 3 * state.unit;
  const near = (kind, map) => {
    if (!kinds.includes(kind)) return;
    for (const [id, q] of map) {
      const d = Math.hypot(q[0] - p[0], q[1] - p[1]);
      if (d < bd) { bd = d; best = { kind, id }; }
    }
  };
  near('vehicle', state.vpos);
  near('target', state.tpos);
  return best;
}

svg.addEventListener('pointerdown', (e) => {
  if (state.tool !== 'select' || e.button !== 0 || !state.scenario) return;
  const hit = pick(e, ['vehicle', 'target', 'obstacle', 'sam', 'region']);
  select(hit);
  if (hit && (hit.kind === 'vehicle' || hit.kind === 'target') && !state.playing) {
    state.drag = { ...hit, start: toWorld(e), moved: false };
    svg.setPointerCapture(e.pointerId);
  }
});

svg.addEventListener('pointermove', (e) => {
  const d = state.drag;
  if (!d) return;
  const p = toWorld(e);
  if (!d.moved && Math.hypot(p[0] - d.start[0], p[1] - d.start[1]) < state.unit * 0.5) return;
  const ent = listOf(d.kind).find((x) => x.id === d.id);
  if (!ent) { state.drag = null; return; }  // popped up by an event: not draggable
  if (!d.moved) {
    d.moved = true;
    if (state.report) { discardRun(); renderScene(); }
  }
  ent.position = roundPos(p);
  if (d.kind === 'vehicle') placeVehicle(d.id, ent.position);
  else { renderEntities(liveAt(-1), new Map()); highlight(); }
});

svg.addEventListener('pointerup', (e) => {
  const d = state.drag;
  if (!d) return;
  state.drag = null;
  if (svg.hasPointerCapture(e.pointerId)) svg.releasePointerCapture(e.pointerId);
  if (d.moved) { afterEdit(); renderEditor(); }
});

svg.addEventListener('click', (e) => {
  const tool = state.tool;
  if (tool === 'select' || !state.scenario || e.button !== 0) return;
  const p = roundPos(toWorld(e));
  if (tool === 'vehicle' || tool === 'target') {
    if (state.playing) return;
    const id = nextId(tool);
    if (tool === 'vehicle') state.scenario.vehicles.push({ id, position: p, speed: 1.0 });
    else state.scenario.targets.push({ id, position: p, value: 100 });
    state.sel = { kind: tool, id };
    afterEdit(); renderEditor();
  } else if (tool === 'sam') {
    if (state.playing) return;
    const w = state.scenario.world, id = nextId('sam');
    const radius = Math.round(Math.max(1e-3, (w.max[0] - w.min[0]) / 20) * 100) / 100;
    state.scenario.sam_sites.push({ id, position: p, radius });
    state.sel = { kind: 'sam', id };
    afterEdit(); renderEditor();
  } else if (POLYGON_TOOLS.includes(tool)) {
    addVertex(p);
  } else if (tool === 'kill') {
    const hit = pick(e, ['vehicle']);
    if (!hit) return;
    if (lostAt(state.t).has(hit.id)) { say('error', `Vehicle ${hit.id} is already lost.`); return; }
    inject({ VehicleLost: hit.id });
  } else if (tool === 'add-target') {
    inject({ PopUpTarget: { id: nextId('target'), position: p, value: 100 } });
  } else if (tool === 'remove-target') {
    const hit = pick(e, ['target']);
    if (!hit) return;
    const v = state.report.visited.find((x) => x.target === hit.id && x.time <= state.t);
    if (v) { say('error', `Target ${hit.id} was already visited at t = ${fmt(v.time)} s.`); return; }
    inject({ RemoveTarget: hit.id });
  } else if (tool === 'remove-obstacle') {
    const hit = pick(e, ['obstacle', 'sam']);
    if (!hit) return;
    const site = hit.kind === 'sam' && state.scenario.sam_sites.find((x) => x.id === hit.id);
    if (site && site.risk && site.risk.Risk) {
      say('error', `SAM site ${hit.id} is a risk region, not an obstacle: nothing to remove.`);
      return;
    }
    const live = liveAt(state.t);
    if (live.removed.has(hit.id) || (!site && !live.obstacles.has(hit.id))) {
      say('error', `Obstacle ${hit.id} is already gone.`);
      return;
    }
    inject({ RemoveObstacle: hit.id });
  }
});

svg.addEventListener('dblclick', (e) => {
  if (POLYGON_TOOLS.includes(state.tool)) { e.preventDefault(); finishPolygon(); }
});

document.addEventListener('keydown', (e) => {
  if (e.target.closest && e.target.closest('input, select, textarea')) return;
  if (e.key === 'Escape') { state.pending = []; renderOverlay(); updateControls(); }
  else if (e.key === 'Enter' && state.pending.length) finishPolygon();
  else if ((e.key === 'Delete' || e.key === 'Backspace') && state.sel && !state.playing) deleteSelected();
});

// ---------- export ----------

function download(name, obj) {
  const blob = new Blob([JSON.stringify(obj, null, 2)], { type: 'application/json' });
  const a = Object.assign(document.createElement('a'), { href: URL.createObjectURL(blob), download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function baseName() {
  const n = $('save-name').value.trim() || state.scenario.name || 'scenario';
  return n.replace(/\.(ron|json)$/i, '');
}

// ---------- wiring ----------

for (const [name, [id]] of Object.entries(TOOLS)) $(id).addEventListener('click', () => setTool(name));
$('finish-polygon').addEventListener('click', finishPolygon);
$('scenario-select').addEventListener('change', (e) => { if (e.target.value) openFile(e.target.value); });
$('new').addEventListener('click', () => { $('scenario-select').value = ''; setScenario(blankScenario(), null); });
$('save').addEventListener('click', save);
$('scenario-name').addEventListener('change', (e) => { state.scenario.name = e.target.value; check(); });

$('run').addEventListener('click', async () => {
  if (state.busy) return;
  if (!state.report) { if (!(await startRun(false))) return; }
  else if (state.t >= state.endT) state.t = 0;
  play();
});
$('pause').addEventListener('click', pause);
$('step').addEventListener('click', async () => {
  if (state.busy) return;
  pause();
  if (!state.report && !(await startRun(false))) return;
  state.t = Math.min(state.endT, state.t + 5);
  updateRun();
});
$('stop').addEventListener('click', () => { dropRun(); renderScene(); say('info', 'Back to design mode.'); });
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });

function alphaChanged() {
  $('alpha-value').textContent = fmt($('alpha').value);
  updateControls();
  if (state.report && !state.busy) startRun(true);  // replay the run with the new planner
}
$('alpha').addEventListener('input', () => { $('alpha-value').textContent = fmt($('alpha').value); });
$('alpha').addEventListener('change', alphaChanged);
$('robust').addEventListener('change', alphaChanged);
// Another assigner replays the run too.
$('assigner').addEventListener('change', () => { if (state.report && !state.busy) startRun(true); });

$('export-scenario').addEventListener('click', () => download(`${baseName()}.json`, state.scenario));
$('export-run').addEventListener('click', () => { if (state.run) download(`${baseName()}-run.json`, state.run); });

// Start with a blank scenario and the list of the server's scenarios.
state.speed = Number($('speed').value);
$('alpha-value').textContent = fmt($('alpha').value);
setScenario(blankScenario(), null);
setTool('select');
loadList(null);
