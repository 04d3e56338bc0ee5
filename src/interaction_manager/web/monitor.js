// SPRING monitor page: draws the sections pushed by the monitor node (server-sent events).
// Every string from the robot's messages goes through textContent / setAttribute: never markup.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const TOKEN_KEY = "spring-monitor-token";
const view = { serverId: null, sections: {}, source: null, map: null, availableKey: null,
               runningKey: null, attempt: 0 };

// ---- small DOM helpers (text only) --------------------------------------------------------
function el(tag, attrs = {}, text = null, ns = null) {
  const e = ns ? document.createElementNS(ns, tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v !== null && v !== undefined) e.setAttribute(k, String(v));
  }
  if (text !== null && text !== undefined) e.textContent = String(text);
  return e;
}
const svg = (tag, attrs = {}, text = null) => el(tag, attrs, text, SVGNS);
const $ = (id) => document.getElementById(id);
function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); return node; }
function clock(t) {
  if (typeof t !== "number") return "";
  return new Date(t * 1000).toLocaleTimeString([], { hour12: false });
}
const f2 = (v) => (typeof v === "number" ? v.toFixed(2) : "?");
const deg = (rad) => Math.round((rad * 180) / Math.PI);

// ---- token ---------------------------------------------------------------------------------
// Reads and overrides need the token. It is kept for this tab only (sessionStorage); a link
// http://HOST:PORT/#token=TOKEN (printed by the monitor at start) hands it over: the page reads
// the fragment and removes it from the address bar and the history entry.
function token() { return sessionStorage.getItem(TOKEN_KEY) || ""; }
function setToken(t) {
  if (t) sessionStorage.setItem(TOKEN_KEY, t); else sessionStorage.removeItem(TOKEN_KEY);
}
function tokenFromHash() {
  const m = /(?:^#|&)token=([^&]+)/.exec(location.hash);
  if (m) {
    setToken(decodeURIComponent(m[1]));
    history.replaceState(null, "", location.pathname + location.search);
  }
}
function showToken(state, message) {
  // state: "ok" (signed in), "needed" (no token yet), "refused" (the monitor said no)
  document.body.dataset.token = state;
  $("token-state").textContent = message;
  $("token-state").className = state === "ok" ? "ok" : (state === "refused" ? "refused" : "muted");
  $("token-form").hidden = state === "ok";
}

// ---- live channel --------------------------------------------------------------------------
// First a JSON read with the token in its header: a 401 asks for the token (an EventSource
// cannot tell why it failed); then the stream, with the token in its query (no headers there).
async function connect() {
  const attempt = ++view.attempt; // a later call (a new token, a retry) supersedes this one
  if (view.source) { view.source.close(); view.source = null; }
  if (!token()) {
    setConnected(false, "token needed");
    showToken("needed", "enter the token (printed on the monitor's terminal at start)");
    return;
  }
  let status = 0;
  try {
    // a small section: only the status matters here
    status = (await fetch("/api/overrides", { headers: { "X-Monitor-Token": token() } })).status;
  } catch (err) {
    status = 0;
  }
  if (attempt !== view.attempt) return;
  if (status === 401) {
    setToken("");
    setConnected(false, "token needed");
    showToken("refused", "token refused: enter the one the monitor printed at start");
    return;
  }
  if (status !== 200) {
    setConnected(false);
    setTimeout(connect, 2000);
    return;
  }
  showToken("ok", "signed in");
  const source = new EventSource("/api/events?token=" + encodeURIComponent(token()));
  view.source = source;
  source.addEventListener("snapshot", (ev) => {
    const snap = JSON.parse(ev.data);
    view.availableKey = view.runningKey = null; // redraw everything from the snapshot
    view.serverId = snap.server_id;
    document.body.dataset.serverId = snap.server_id;
    view.sections = snap.sections;
    setConnected(true);
    renderAll(Object.keys(snap.sections));
  });
  source.addEventListener("update", (ev) => {
    const upd = JSON.parse(ev.data);
    Object.assign(view.sections, upd.sections);
    renderAll(Object.keys(upd.sections));
  });
  source.onerror = () => {
    setConnected(false);
    // EventSource retries by itself while CONNECTING; if it gave up (a 401 after a restart with
    // another token, a 503 with too many pages open), check the token and start a fresh one.
    if (source.readyState === EventSource.CLOSED && view.source === source) {
      view.source = null;
      setTimeout(connect, 2000);
    }
  };
}
function setConnected(up, why = "reconnecting") {
  const b = $("conn");
  b.textContent = up ? "live" : why;
  b.className = "badge " + (up ? "up" : "down");
  document.body.dataset.connected = up ? "true" : "false";
}

function renderAll(names) {
  const renderers = { map: renderMap, scene: renderScene, planner: renderPlanner,
                      conversation: renderConversation, overrides: renderOverrides,
                      ownership: renderOwnership, autonomy: renderAutonomy,
                      gaze_plan: renderGazePlan, perception: renderPerception };
  for (const n of names) if (renderers[n]) renderers[n](view.sections[n]);
  document.body.dataset.version = String(Date.now());
}

// ---- scene ---------------------------------------------------------------------------------
// World (x east, y north) to SVG (y down): (x, -y); angles turn the other way.
function renderMap(map) {
  const img = $("map-image");
  if (!map) { img.setAttribute("width", 0); return; }
  const w = map.width, h = map.height, res = map.resolution_m;
  const cells = atob(map.cells);
  const canvas = document.createElement("canvas");
  canvas.width = w; canvas.height = h;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(w, h);
  const shade = [[255, 255, 255, 255], [34, 34, 34, 255], [229, 231, 235, 255]];
  for (let row = 0; row < h; row++) {
    const top = h - 1 - row; // grid row 0 is the bottom (south) edge
    for (let col = 0; col < w; col++) {
      const c = shade[cells.charCodeAt(row * w + col)] || shade[2];
      image.data.set(c, (top * w + col) * 4);
    }
  }
  ctx.putImageData(image, 0, 0);
  const [ox, oy] = map.origin;
  img.setAttribute("href", canvas.toDataURL());
  img.setAttribute("x", ox); img.setAttribute("y", -(oy + h * res));
  img.setAttribute("width", w * res); img.setAttribute("height", h * res);
  $("scene").setAttribute("viewBox", `${ox} ${-(oy + h * res)} ${w * res} ${h * res}`);
  view.map = map;
}

function renderScene(scene) {
  if (!scene) return;
  const robotLayer = clear($("layer-robot"));
  const r = scene.robot;
  if (r) {
    const radius = r.radius_m || 0.3;
    const g = svg("g", { id: "robot", "data-x": r.x, "data-y": r.y,
                         transform: `translate(${r.x} ${-r.y}) rotate(${-deg(r.yaw)})` });
    g.append(svg("circle", { class: "robot-body", r: radius }),
             svg("line", { class: "robot-heading", x1: 0, y1: 0, x2: radius + 0.25, y2: 0 }));
    if (scene.gaze) {
      robotLayer.append(svg("line", { id: "gaze", class: "gaze", x1: r.x, y1: -r.y,
                                      x2: scene.gaze.x, y2: -scene.gaze.y }),
                        svg("circle", { class: "gaze-target", cx: scene.gaze.x,
                                        cy: -scene.gaze.y, r: 0.07 }));
    }
    robotLayer.append(g, svg("text", { class: "label", x: r.x + radius + 0.05, y: -r.y - radius },
                             "ARI"));
    $("robot-state").textContent = `at (${f2(r.x)}, ${f2(r.y)}), heading ${deg(r.yaw)}°` +
      (scene.gaze ? `, looking at (${f2(scene.gaze.x)}, ${f2(scene.gaze.y)})` : "");
  } else {
    $("robot-state").textContent = "no pose";
  }

  const byId = {};
  const peopleLayer = clear($("layer-people"));
  for (const p of scene.people) {
    byId[p.id] = p;
    const g = svg("g", { class: "person", "data-id": p.id, "data-x": p.x, "data-y": p.y,
                         transform: `translate(${p.x} ${-p.y})` });
    const body = p.posture === "sitting"
      ? svg("rect", { class: `person-body eng-${p.engagement}`, x: -0.2, y: -0.2,
                      width: 0.4, height: 0.4, rx: 0.06 })
      : svg("circle", { class: `person-body eng-${p.engagement}`, r: 0.22 });
    const a = -p.yaw;
    g.append(body, svg("line", { class: "person-heading", x1: 0, y1: 0,
                                 x2: 0.42 * Math.cos(a), y2: 0.42 * Math.sin(a) }));
    if (p.speaking) g.append(svg("circle", { class: "speaking-ring", r: 0.32 }));
    g.append(svg("text", { class: "label", x: 0.28, y: -0.26 }, p.id));
    peopleLayer.append(g);
  }

  const groupLayer = clear($("layer-groups"));
  for (const grp of scene.groups) {
    const pts = grp.members.map((m) => byId[m]).filter(Boolean);
    if (!pts.length) continue;
    const cx = pts.reduce((s, p) => s + p.x, 0) / pts.length;
    const cy = pts.reduce((s, p) => s + p.y, 0) / pts.length;
    const rad = Math.max(...pts.map((p) => Math.hypot(p.x - cx, p.y - cy))) + 0.45;
    groupLayer.append(svg("circle", { class: "group", "data-id": grp.id, cx, cy: -cy, r: rad }),
                      svg("text", { class: "label", x: cx - 0.2, y: -cy - rad - 0.08 }, grp.id));
  }

  const pathLayer = clear($("layer-path"));
  if (scene.path && scene.path.length > 1) {
    pathLayer.append(svg("polyline", { id: "nav-path", class: "nav-path",
                                       points: scene.path.map(([x, y]) => `${x},${-y}`).join(" ") }));
  }
  if (scene.goal) {
    const { x, y } = scene.goal;
    const goal = svg("g", { id: "nav-goal", "data-x": x, "data-y": y });
    goal.append(svg("line", { class: "nav-goal", x1: x - 0.15, y1: -y - 0.15, x2: x + 0.15, y2: -y + 0.15 }),
                svg("line", { class: "nav-goal", x1: x - 0.15, y1: -y + 0.15, x2: x + 0.15, y2: -y - 0.15 }));
    pathLayer.append(goal);
  }

  const body = clear($("people").tBodies[0]);
  for (const p of scene.people) {
    const tr = el("tr", { "data-id": p.id });
    for (const v of [p.id, `${f2(p.x)}, ${f2(p.y)}`, `${deg(p.yaw)}°`, p.posture, p.engagement,
                     p.speaking ? "yes" : "no", p.group || ""]) tr.append(el("td", {}, v));
    const wants = p.wants_to_interact === null || p.wants_to_interact === undefined ? ""
      : (p.wants_to_interact ? "yes" : "no");
    tr.append(el("td", { class: "reason", title: p.reason || "" },
                 wants + (p.reason ? ` (${p.reason})` : "")));
    const td = el("td");
    const btn = el("button", { type: "button", class: "interact" }, "interact");
    btn.addEventListener("click", () => override("start_interaction", { person: p.id }));
    td.append(btn);
    tr.append(td);
    body.append(tr);
  }
  const select = $("person");
  const chosen = select.value;
  const ids = scene.people.map((p) => p.id);
  if (ids.join(",") !== [...select.options].map((o) => o.value).join(",")) {
    clear(select);
    for (const id of ids) select.append(el("option", { value: id }, id));
    if (ids.includes(chosen)) select.value = chosen;
  }
  $("scene-errors").textContent = (scene.errors || []).join("; ");
}

// ---- planner -------------------------------------------------------------------------------
function argsTemplate(args) {
  return Object.entries(args || {}).map(([k, v]) => `${k}=${v === null ? "" : v}`).join(" ");
}

function renderPlanner(planner) {
  if (!planner) return;
  $("planner-state").textContent = planner.connected
    ? `${planner.running.length} running, ${planner.available.length} available`
    : "interaction manager not connected";
  const runKey = JSON.stringify(planner.running);
  if (runKey !== view.runningKey) {
    view.runningKey = runKey;
    renderRunning(planner.running);
  }
  // the available list is rebuilt only when it changed: it keeps what the user is typing
  const availKey = JSON.stringify(planner.available);
  if (availKey !== view.availableKey) {
    view.availableKey = availKey;
    renderAvailable(planner.available);
  }
  const log = clear($("explanations"));
  for (const e of planner.explanations) {
    const li = el("li");
    li.append(el("span", { class: "time" }, clock(e.time)), el("span", { class: "speaker" }, e.plan || ""),
              document.createTextNode(e.text));
    log.append(li);
  }
}

function renderRunning(plans) {
  const running = clear($("running"));
  for (const p of plans) {
    const li = el("li", { class: "plan running", "data-plan": p.name });
    const head = el("div");
    head.append(el("span", { class: "name" }, p.name), el("span", { class: "muted" },
                ` ${p.state || "running"} ${argsTemplate(p.args)}`));
    const stop = el("button", { type: "button", class: "stop", "data-plan": p.name }, "Stop");
    stop.addEventListener("click", () => override("stop_plan", { plan: p.name }));
    head.append(" ", stop);
    li.append(head);
    if (p.explanation) li.append(el("div", { class: "explanation" }, p.explanation));
    const marking = el("ul", { class: "marking" });
    const places = p.places && p.places.length ? p.places : Object.keys(p.marking || {});
    for (const place of places) {
      const n = (p.marking || {})[place] || 0;
      marking.append(el("li", { class: n ? "marked" : "", "data-place": place,
                                "data-tokens": n }, n ? `${place} ●${n > 1 ? n : ""}` : place));
    }
    li.append(marking);
    for (const t of p.tasks || []) li.append(el("div", { class: "muted" }, `${t.kind}: ${t.explanation}`));
    running.append(li);
  }
}

function renderAvailable(available) {
  const avail = clear($("available"));
  for (const p of available) {
    const li = el("li", { class: "plan", "data-plan": p.name });
    const form = el("form", { autocomplete: "off" });
    const args = p.arguments || {};
    const required = Object.keys(args).filter((k) => args[k] === null);
    const optional = Object.entries(args).filter(([, v]) => v !== null);
    const input = el("input", { class: "plan-args", name: "args",
                                value: required.map((k) => `${k}=`).join(" "),
                                placeholder: "key=value … (quote values with spaces)",
                                "aria-label": `arguments of ${p.name}` });
    const start = el("button", { type: "submit", class: "start", "data-plan": p.name }, "Start");
    form.addEventListener("submit", (ev) => {
      ev.preventDefault();
      override("start_plan", { plan: p.name, args: input.value.trim() });
    });
    form.append(input, " ", start);
    li.append(el("div", { class: "name" }, p.name), el("div", { class: "muted" }, p.description || ""));
    if (p.missing_capabilities && p.missing_capabilities.length)
      li.append(el("div", { class: "missing" }, p.missing_capabilities.join("; ")));
    li.append(form);
    if (optional.length)
      li.append(el("div", { class: "hint" }, "optional: " +
                   optional.map(([k, v]) => `${k}=${v}`).join(", ")));
    avail.append(li);
  }
}

// ---- robot: autonomy and part ownership ------------------------------------------------
function renderAutonomy(a) {
  const line = $("autonomy");
  if (!a || !a.known) {
    line.textContent = "autonomy: unknown (no interaction state yet)";
    line.dataset.autonomous = "";
  } else {
    line.textContent = a.autonomous ? "autonomous: the planner starts interactions itself"
      : "manual (autonomous:=false): interactions start from plans.py or this page only";
    line.dataset.autonomous = a.autonomous ? "true" : "false";
  }
  const hold = $("hold");
  hold.dataset.held = a && a.held ? "true" : "false";
  if (!a || !a.held) {
    hold.textContent = a && a.known ? "not held" : "";
  } else {
    const left = a.hold_remaining_s === null ? "until the goals below end"
      : `${a.hold_remaining_s} s more`;
    hold.textContent = `held ${left}: ${a.hold_reason || "no reason given"}`;
  }
  const goals = clear($("external-goals"));
  for (const g of (a && a.external_goals) || []) goals.append(el("li", {}, g));
}

function renderOwnership(o) {
  const body = clear($("ownership").tBodies[0]);
  $("ownership-error").textContent = (o && o.error) || "";
  for (const p of (o && o.parts) || []) {
    const tr = el("tr", { "data-part": p.part, "data-role": p.role });
    for (const v of [p.part, p.role || "free", p.node, p.activity,
                     (p.waiting || []).join(", ")]) tr.append(el("td", {}, v));
    if (!p.role) tr.className = "free";
    body.append(tr);
  }
}

// The conversation gaze planner (gaze_control): where it looks, why, its priorities.
function renderGazePlan(g) {
  const line = $("gaze-plan");
  line.dataset.enabled = g && g.known ? String(g.enabled) : "";
  line.dataset.target = (g && g.target) || "";
  if (!g || !g.known) {
    line.textContent = `conversation gaze: ${(g && g.error) || "no state yet"}`;
  } else {
    const mode = g.enabled ? (g.held_by ? `enabled, head held by ${g.held_by}` : "enabled")
      : "disabled (planning only)";
    line.textContent = `conversation gaze ${mode}: ${g.target || "no target"}; ${g.why}`;
  }
  const list = clear($("gaze-priorities"));
  for (const [key, value] of (g && g.priorities) || []) {
    const li = el("li", { "data-target": key }, `${key}: ${value.toFixed(2)}`);
    if (g.target === key) li.className = "current";
    list.append(li);
  }
  $("gaze-plan-errors").textContent = ((g && g.errors) || []).join("; ");
}

// ---- learned perception (social_perception's networks) -----------------------------------
// One row per tracked person: willingness (action and a bar per probability), engagement value
// and level, addressee (while the person speaks); a stale entry is greyed, an invalid one says why.
function ageText(e) { return e.stale ? `${e.age_s} s ago, stale` : `${e.age_s} s`; }

function probabilityBars(pairs, chosen) {
  const box = el("span", { class: "bars" });
  for (const [name, p] of pairs || []) {
    const item = el("span", { class: name === chosen ? "bar chosen" : "bar",
                              "data-class": name, "data-p": p, title: `${name}: ${f2(p)}` });
    item.append(el("meter", { min: 0, max: 1, value: p }), el("span", { class: "bar-label" },
                                                                `${name} ${f2(p)}`));
    box.append(item);
  }
  return box;
}

function perceptionCell(kind, e, speaking) {
  const td = el("td", { class: `learned ${kind}` });
  if (!e) {
    td.classList.add("none");
    td.textContent = kind === "addressee" ? (speaking ? "speaking, no output" : "not speaking")
      : "no output";
    return td;
  }
  td.dataset.stale = e.stale ? "true" : "false";
  td.dataset.valid = e.valid ? "true" : "false";
  if (e.stale) td.classList.add("stale");
  if (!e.valid) {
    td.classList.add("invalid");
    td.append(el("span", { class: "refused" }, `invalid: ${e.error}`), " ",
              el("span", { class: "time" }, ageText(e)));
    return td;
  }
  if (kind === "willingness") {
    td.dataset.action = e.action;
    td.append(el("span", { class: "name" }, e.action), " ", el("span", { class: "time" }, ageText(e)),
              probabilityBars(e.probabilities, e.action));
  } else if (kind === "engagement") {
    td.dataset.level = e.level || "";
    const value = e.value === null ? "?" : f2(e.value);
    td.append(el("span", { class: `swatch eng-${e.level || "unknown"}` }),
              el("span", { class: "name" }, `${value} ${e.level || ""}`), " ",
              el("span", { class: "time" }, ageText(e)));
  } else {
    td.dataset.addressee = e.addressee;
    td.append(el("span", { class: "name" }, `to ${e.addressee}`), " ",
              el("span", { class: "time" }, ageText(e)), probabilityBars(e.probabilities, e.addressee));
  }
  return td;
}

function renderPerception(lp) {
  const line = $("perception-state");
  line.dataset.running = lp && lp.running ? "true" : "false";
  line.textContent = !lp ? "no learned perception running"
    : (lp.message || `learned networks running (stale after ${lp.stale_after_s} s)`);
  line.className = lp && lp.running ? "" : "muted";
  const table = $("perception");
  const body = clear(table.tBodies[0]);
  const people = (lp && lp.people) || [];
  table.hidden = !people.length; // no learned node publishing: the line above says so
  for (const p of people) {
    const tr = el("tr", { "data-id": p.id });
    tr.append(el("td", {}, p.speaking ? `${p.id} (speaking)` : p.id),
              perceptionCell("willingness", p.willingness, p.speaking),
              perceptionCell("engagement", p.engagement, p.speaking),
              perceptionCell("addressee", p.addressee, p.speaking));
    body.append(tr);
  }
  $("perception-errors").textContent = ((lp && lp.errors) || []).join("; ");
}

// ---- conversation --------------------------------------------------------------------------
function utteranceItem(time, speaker, text) {
  const li = el("li", { class: "utterance" });
  li.append(el("span", { class: "time" }, clock(time)), el("span", { class: "speaker" }, speaker),
            el("span", { class: "text" }, text));
  return li;
}

function renderConversation(conv) {
  if (!conv) return;
  $("conversation-state").textContent = conv.connected
    ? `${conv.conversations.length} active conversation(s)` : "no dialogue state yet";
  const list = clear($("conversations"));
  for (const c of conv.conversations) {
    const li = el("li", { class: "conversation", "data-id": c.id });
    li.append(el("div", { class: "name" }, `${c.id}: ${(c.participants || []).join(", ")}`));
    const ol = el("ol", { class: "log" });
    for (const u of c.utterances || []) ol.append(utteranceItem(u.time, u.speaker, u.text));
    li.append(ol);
    list.append(li);
  }
  const robot = clear($("robot-utterances"));
  for (const u of conv.robot_utterances) robot.append(utteranceItem(u.time, u.to ? `to ${u.to}` : "ARI", u.text));
  const heard = clear($("heard"));
  for (const u of conv.heard) heard.append(utteranceItem(u.time, u.person, u.text));
}

// ---- overrides -----------------------------------------------------------------------------
function renderOverrides(log) {
  const ol = clear($("override-log"));
  for (const o of log || []) {
    const li = el("li", { class: o.ok ? "ok" : "refused", "data-action": o.action });
    li.append(el("span", { class: "time" }, clock(o.time)),
              document.createTextNode(`${o.action} ${JSON.stringify(o.args)}: ${o.message}`));
    ol.append(li);
  }
}

async function override(action, args) {
  const out = $("outcome");
  out.className = "outcome";
  out.textContent = `${action}…`;
  if (!token()) {
    out.className = "outcome refused";
    out.textContent = "Enter the token first (the monitor prints it at start).";
    return;
  }
  try {
    const resp = await fetch(`/api/override/${action}`, {
      method: "POST",
      headers: { "Content-Type": "application/json", "X-Monitor-Token": token() },
      body: JSON.stringify(args),
    });
    const body = await resp.json();
    out.className = "outcome " + (body.ok ? "ok" : "refused");
    out.textContent = `${action}: ${body.ok ? "done" : "refused"}: ${body.message}`;
  } catch (err) {
    out.className = "outcome refused";
    out.textContent = `${action}: no answer from the monitor (${err})`;
  }
  out.dataset.action = action;
}

// ---- start ---------------------------------------------------------------------------------
window.addEventListener("DOMContentLoaded", () => {
  localStorage.removeItem(TOKEN_KEY); // kept there by earlier versions: now per tab only
  tokenFromHash();
  // a #token= link opened in this tab while the page is shown changes the fragment only
  window.addEventListener("hashchange", () => {
    if (/(?:^#|&)token=/.test(location.hash)) { tokenFromHash(); connect(); }
  });
  $("token-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    setToken($("token").value.trim());
    $("token").value = "";
    connect();
  });
  $("start-interaction").addEventListener("click",
    () => override("start_interaction", { person: $("person").value }));
  $("start-conversation").addEventListener("click",
    () => override("start_conversation", { person: $("person").value }));
  connect();
});
