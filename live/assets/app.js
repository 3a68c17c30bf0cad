// lightrig live: the page. Plain JavaScript, no build step.
//
// The panels are built from the server's table of keys (/api/keys), the
// document crate's own list: this file knows no key names, ranges or
// defaults of its own. Values are the document's, sent back as TOML text.
"use strict";

const $ = (id) => document.getElementById(id);
const live = (window.live = {
  frames: 0, lastMeta: null, meter: null, state: null, errors: [], keys: null,
});

// The paper's groups (section 2), in the order the panels show them.
const GROUPS = [
  ["Selection", "selection", false], ["Placement", "placement", false],
  ["Shape", "shape", true], ["Cut", "cuton / cutoff", false],
  ["Dropoff", "dropoff", false], ["Direction", "direction", false],
  ["Properties", "properties", true], ["Shadows", "shadows", false],
  ["Textures", "textures", false], ["Blockers", "blockers", false],
  ["Fog", "fog", false], ["Identity", "identity", false], ["Other", "other", false],
];
const REFS = { Shadows: ["shadows", "shadow"], Textures: ["textures", "texture"], Blockers: ["blockers", "blocker"] };

let ws = null;
let view = { layer: null, solo: [], exposure: 0 };
let outlineLight = null;
let probe = null;
let openState = {};        // which <details> are open, by path
let gesture = 0;           // slider drags: one undo step each
let inflight = 0;          // edits sent whose image has not come back
let queued = new Map();    // latest edit per key, waiting for the image
let sentAt = 0;

// ---- the table of keys, normalized ---------------------------------------

// serde's externally tagged enums: "Bool" or {"Number": {...}}.
function tagged(v) {
  if (typeof v === "string") return [v, null];
  if (v && typeof v === "object") {
    if (typeof v.type === "string") return [v.type, v];
    const k = Object.keys(v)[0];
    return [k, v[k]];
  }
  return ["Text", null];
}

// rig::keys spells groups in snake_case ("cut"); the panels' labels key
// on the capitalized name.
function capital(s) { s = String(s); return s.charAt(0).toUpperCase() + s.slice(1); }

function normKind(raw) {
  const [tag, body] = tagged(raw);
  const t = String(tag).toLowerCase();
  const k = { type: t };
  if (t === "number" || t === "integer") {
    k.min = body && body.min != null ? Number(body.min) : null;
    k.max = body && body.max != null ? Number(body.max) : null;
    k.minInclusive = body ? body.min_inclusive !== false : true;
    k.maxInclusive = body ? body.max_inclusive !== false : true;
  } else if (t === "word") {
    k.words = Array.isArray(body) ? body : (body && body.words) || [];
  } else if (t === "names") {
    k.table = body && body.table;
  }
  return k;
}

function normDefault(raw) {
  if (raw == null) return { value: null, text: "" };
  if (typeof raw !== "object" || Array.isArray(raw)) return { value: raw, text: fmtValue(raw) };
  const [tag, body] = tagged(raw);
  if (String(tag).toLowerCase() === "derived") return { value: null, text: String(body) };
  return { value: body, text: fmtValue(body) };
}

function normKeys(json) {
  const out = {};
  for (const [table, keys] of Object.entries(json)) {
    out[table] = keys.map((k) => ({
      name: k.name, group: capital(tagged(k.group)[0]), kind: normKind(k.kind),
      def: normDefault(k.default), unit: k.unit || "", doc: k.doc || "",
    }));
  }
  return out;
}

// ---- values ----------------------------------------------------------------

function num(x) {
  if (typeof x !== "number" || !isFinite(x)) return String(x);
  const s = Number(x.toPrecision(7)).toString();
  return s;
}
function fmtValue(v) {
  if (v == null) return "";
  if (typeof v === "number") return num(v);
  if (Array.isArray(v)) return "[" + v.map(fmtValue).join(", ") + "]";
  if (typeof v === "string") return v;
  return JSON.stringify(v);
}
// A number as TOML: integers stay integers, floats keep a dot.
function tomlNumber(x, integer) {
  if (integer) return String(Math.round(x));
  return num(x);
}
function tomlString(s) { return JSON.stringify(String(s)); }
function tomlList(text) {
  const parts = String(text).split(",").map((s) => s.trim()).filter((s) => s.length);
  return "[" + parts.map(tomlString).join(", ") + "]";
}

// The current value of a key in the state: {text, value, file} or null.
function current(table, name, key) {
  const list = (live.state && live.state.tables[table]) || [];
  const t = list.find((x) => x.name === name);
  return (t && t.values[key]) || null;
}
function namesOf(v) {
  if (!v) return [];
  if (Array.isArray(v.value)) return v.value.filter((x) => typeof x === "string");
  if (typeof v.value === "string") return [v.value];
  return [];
}

// ---- sending -----------------------------------------------------------------

function send(msg) {
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg));
}
let viewSentAt = 0;
function sendView() {
  viewSentAt = performance.now();
  send({ type: "view", layer: view.layer, solo: view.solo, exposure: view.exposure });
}

function edit(table, name, key, value, group) {
  const e = { table, name, key, value };
  if (inflight > 0) {
    queued.set(table + "\u0000" + name + "\u0000" + key, [e, group]);
    return;
  }
  flushEdit([[e, group]]);
}
function flushEdit(items) {
  // One message per group (the server coalesces a drag's steps).
  for (const [e, group] of items) {
    const msg = { type: "edit", edits: [e] };
    if (group) msg.group = group;
    inflight++;
    sentAt = performance.now();
    send(msg);
  }
}
function replied() {
  inflight = 0;
  if (queued.size) {
    const items = [...queued.values()];
    queued.clear();
    flushEdit(items);
  }
}

// ---- controls ------------------------------------------------------------------

function el(tag, attrs, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") e.className = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(e.dataset, v);
    else if (v !== null && v !== undefined && v !== false) e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of kids) if (c != null) e.append(c);
  return e;
}

function rangeText(k) {
  const kd = k.kind;
  if (kd.type !== "number" && kd.type !== "integer") return "";
  const lo = kd.min == null ? "" : (kd.minInclusive ? "[" : "(") + kd.min;
  const hi = kd.max == null ? "" : kd.max + (kd.maxInclusive ? "]" : ")");
  if (lo && hi) return lo + ", " + hi;
  if (lo) return (kd.minInclusive ? ">= " : "> ") + kd.min;
  if (hi) return (kd.maxInclusive ? "<= " : "< ") + kd.max;
  return "";
}

// A slider's range for a number: its bounds, or a soft range around the
// default and the current value where the key is unbounded.
function sliderRange(k, value) {
  const kd = k.kind;
  const scale = Math.max(1, Math.abs(Number(k.def.value) || 0) * 4, Math.abs(value || 0) * 2);
  const soft = Math.pow(10, Math.ceil(Math.log10(scale)));
  let lo = kd.min != null ? kd.min : -soft;
  let hi = kd.max != null ? kd.max : (kd.min != null ? kd.min + soft : soft);
  const step = kd.type === "integer" ? 1 : niceStep((hi - lo) / 1000);
  if (kd.min != null && !kd.minInclusive) lo += step;
  if (kd.max != null && !kd.maxInclusive) hi -= step;
  return [lo, hi, step];
}
function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  return [1, 2, 5, 10].map((m) => m * p).find((s) => s >= x) || x;
}

function control(table, name, k) {
  const cur = current(table, name, k.name);
  const set = !!cur;
  const value = set ? cur.value : k.def.value;
  const animated = set && (k.kind.type === "number" || k.kind.type === "vec3" || k.kind.type === "vec2" || k.kind.type === "color")
    && (typeof cur.value === "object" && cur.value !== null && !Array.isArray(cur.value)
      || Array.isArray(cur.value) && cur.value.some(Array.isArray) || (k.kind.type === "number" && Array.isArray(cur.value)));
  const data = { table, name, key: k.name };
  const title = [k.name, k.doc, k.unit && "unit: " + k.unit, rangeText(k) && "range: " + rangeText(k),
    "default: " + (k.def.text || "none"), set && "set in " + cur.file].filter(Boolean).join("\n");
  const ctl = el("div", { class: "ctl" });
  const commit = (text, group) => edit(table, name, k.name, text, group);
  const kd = k.kind;

  if (animated || kd.type === "transform") {
    const t = el("input", { class: "text", type: "text", value: set ? cur.text : "", placeholder: k.def.text, dataset: data });
    t.addEventListener("change", () => commit(t.value.trim() === "" ? null : t.value));
    ctl.append(t);
  } else if (kd.type === "number" || kd.type === "integer") {
    const [lo, hi, step] = sliderRange(k, typeof value === "number" ? value : 0);
    const shown = typeof value === "number" ? value : "";
    const r = el("input", { type: "range", min: lo, max: hi, step, value: shown === "" ? lo : shown, dataset: data });
    const n = el("input", { class: "num", type: "number", step: kd.type === "integer" ? 1 : "any", value: shown, placeholder: k.def.text, dataset: data });
    let group = null;
    r.addEventListener("pointerdown", () => { group = `${table}.${name}.${k.name}.${++gesture}`; });
    r.addEventListener("input", () => {
      if (!group) group = `${table}.${name}.${k.name}.${++gesture}`;
      n.value = num(Number(r.value));
      commit(tomlNumber(Number(r.value), kd.type === "integer"), group);
    });
    r.addEventListener("change", () => { group = null; });
    n.addEventListener("change", () => {
      if (n.value.trim() === "") return commit(null);
      const x = Number(n.value);
      if (!isFinite(x)) return;
      r.value = x;
      commit(tomlNumber(x, kd.type === "integer"));
    });
    ctl.append(r, n);
  } else if (kd.type === "bool") {
    const c = el("input", { type: "checkbox", dataset: data });
    c.checked = value === true;
    c.addEventListener("change", () => commit(c.checked ? "true" : "false"));
    ctl.append(c);
  } else if (kd.type === "word") {
    const s = el("select", { dataset: data });
    if (!set) s.append(el("option", { value: "" }, `(default${k.def.text ? ": " + k.def.text : ""})`));
    for (const w of kd.words) s.append(el("option", { value: w, selected: set && value === w }, w));
    s.addEventListener("change", () => commit(s.value === "" ? null : tomlString(s.value)));
    ctl.append(s);
  } else if (kd.type === "color" || kd.type === "vec2" || kd.type === "vec3") {
    const dims = kd.type === "vec2" ? 2 : 3;
    const v = Array.isArray(value) ? value : [];
    const fields = [];
    for (let i = 0; i < dims; i++) {
      const f = el("input", { class: "vec", type: "number", step: "any", value: v[i] != null ? num(v[i]) : "", dataset: { ...data, index: i } });
      f.addEventListener("change", () => {
        const xs = fields.map((g) => Number(g.value));
        if (xs.some((x) => !isFinite(x)) || fields.some((g) => g.value.trim() === "")) return;
        commit("[" + xs.map((x) => num(x)).join(", ") + "]");
      });
      fields.push(f);
    }
    ctl.append(...fields);
    if (kd.type === "color") {
      // A picker for the color (sRGB on screen, linear in the file);
      // values above 1 stay typed in the fields.
      const pick = el("input", { type: "color", class: "swatch", title: "pick a color", value: v.length === 3 ? hexOf(v) : "#ffffff", dataset: { ...data, role: "picker" } });
      pick.addEventListener("change", () => {
        const lin = [1, 3, 5].map((i) => toLinear(parseInt(pick.value.slice(i, i + 2), 16) / 255));
        commit("[" + lin.map((x) => num(Number(x.toPrecision(4)))).join(", ") + "]");
      });
      ctl.append(pick);
    }
    if (!v.length && k.def.text) fields[0].placeholder = k.def.text;
  } else {
    // Names, globs, text, paths.
    const list = kd.type === "names" || kd.type === "globs";
    const shown = set ? (list ? namesOf(cur).join(", ") : String(cur.value ?? cur.text)) : "";
    const hint = list && Array.isArray(k.def.value) ? (k.def.value.join(", ") || "(none)") : k.def.text;
    const t = el("input", { class: "text", type: "text", value: shown, placeholder: hint, dataset: data });
    t.addEventListener("change", () => {
      if (t.value.trim() === "" && !list) return commit(null);
      commit(list ? tomlList(t.value) : tomlString(t.value));
    });
    ctl.append(t);
  }
  if (set && cur.file && live.state && !live.state.file.endsWith(cur.file)) ctl.append(el("span", { class: "file", title: "set in " + cur.file }, cur.file));
  const reset = set && k.name !== "name"
    ? el("button", { class: "reset", title: "remove the key (back to its default)", onclick: () => commit(null) }, "↺")
    : el("span");
  return el("div", { class: "row" + (set ? "" : " unset"), title }, el("label", {}, k.name), ctl, reset);
}

// sRGB transfer curves (IEC 61966-2-1), for the color picker.
function toSrgb(c) {
  c = Math.min(Math.max(c, 0), 1);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055;
}
function toLinear(s) { return s <= 0.04045 ? s / 12.92 : Math.pow((s + 0.055) / 1.055, 2.4); }
function hexOf(rgb) {
  return "#" + rgb.map((c) => Math.round(255 * toSrgb(Number(c) || 0)).toString(16).padStart(2, "0")).join("");
}

function groupBox(path, label, defaultOpen, rows) {
  const d = el("details", { class: "group" }, el("summary", {}, label), ...rows);
  const key = path + "/" + label;
  d.open = key in openState ? openState[key] : defaultOpen;
  d.addEventListener("toggle", () => { openState[key] = d.open; });
  return d;
}

function tableRows(table, name, skip) {
  const keys = live.keys[table] || [];
  return keys.filter((k) => k.name !== "name" && !(skip && skip.includes(k.name))).map((k) => control(table, name, k));
}

function subTable(table, name, users) {
  const shared = users.length > 1 ? ` — shared by ${users.join(", ")}` : "";
  return el("div", { class: "sub" }, el("div", { class: "title" }, `[[${table}]] ${name}${shared}`), ...tableRows(table, name));
}

function usersOf(table, refKey, name) {
  return ((live.state && live.state.tables.light) || [])
    .filter((l) => namesOf(l.values[refKey]).includes(name)).map((l) => l.name);
}

function lightPanel(light) {
  const name = light.name;
  const keys = live.keys.light || [];
  const enabled = light.enabled;
  const hasLayer = live.state.layers.includes(name);
  const on = el("input", { type: "checkbox", title: "on/off (the light's enabled key)", dataset: { table: "light", name, key: "enabled", role: "enabled" } });
  on.checked = enabled;
  on.addEventListener("click", (e) => e.stopPropagation());
  on.addEventListener("change", () => edit("light", name, "enabled", on.checked ? "true" : "false"));
  const solo = el("button", { class: view.solo.includes(name) ? "on" : "", title: "solo (view only): the beauty of the soloed lights", dataset: { role: "solo", light: name } }, "S");
  solo.addEventListener("click", (e) => {
    e.preventDefault();
    view.solo = view.solo.includes(name) ? view.solo.filter((n) => n !== name) : [...view.solo, name];
    view.layer = null;
    sendView(); renderPanels();
  });
  const alone = el("button", { class: view.layer === name ? "on" : "", disabled: !hasLayer, title: "view this light's layer alone", dataset: { role: "layer", light: name } }, "Layer");
  alone.addEventListener("click", (e) => {
    e.preventDefault();
    view.layer = view.layer === name ? null : name;
    sendView(); renderPanels();
  });
  const outl = el("button", { class: outlineLight === name ? "on" : "", title: "draw where the light's outer and inner shape meet surfaces", dataset: { role: "outline", light: name } }, "Outline");
  outl.addEventListener("click", (e) => {
    e.preventDefault();
    outlineLight = outlineLight === name ? null : name;
    send({ type: "outline", light: outlineLight }); renderPanels();
  });
  const summary = el("summary", {}, on, el("span", { class: "name" }, name), solo, alone, outl);
  const d = el("details", { class: "table light" + (enabled ? "" : " disabled"), dataset: { light: name } }, summary);
  const path = "light/" + name;
  // The shot's own lights (set in the file served) start open; those that
  // only come from included files start closed.
  const own = Object.values(light.values || {}).some((v) => live.state.file.endsWith("/" + v.file) || live.state.file === v.file);
  d.open = path in openState ? openState[path] : own;
  d.addEventListener("toggle", () => { openState[path] = d.open; });
  for (const [group, label, open] of GROUPS) {
    const shapeless = (current("light", name, "shape") || {}).value === "none";
    const rows = keys
      .filter((k) => k.group === group && k.name !== "name" && k.name !== "enabled")
      // A light without a shape has no shape keys but `shape` itself.
      .filter((k) => !(shapeless && group === "Shape" && k.name !== "shape"))
      .map((k) => control("light", name, k));
    if (REFS[group]) {
      const [refKey, table] = REFS[group];
      for (const ref of namesOf(current("light", name, refKey))) {
        if ((live.state.tables[table] || []).some((t) => t.name === ref)) rows.push(subTable(table, ref, usersOf(table, refKey, ref)));
      }
    }
    if (rows.length) d.append(groupBox(path, label, open, rows));
  }
  return d;
}

let pointerDown = false;
let renderPending = false;
window.addEventListener("pointerdown", () => { pointerDown = true; }, true);
window.addEventListener("pointerup", () => {
  pointerDown = false;
  if (renderPending) setTimeout(renderPanels, 0);
}, true);
document.addEventListener("focusout", () => { if (renderPending) setTimeout(renderPanels, 0); });

function renderPanels() {
  if (!live.keys || !live.state) return;
  const focused = document.activeElement;
  const typing = focused && focused.tagName === "INPUT" && focused.type !== "range" && focused.type !== "checkbox" && focused.dataset.key;
  // Never rebuild under a slider being dragged or a field being typed in.
  if (pointerDown || typing) { renderPending = true; return; }
  renderPending = false;
  const refocus = focused && focused.dataset && focused.dataset.key
    ? `[data-table="${focused.dataset.table}"][data-name="${focused.dataset.name}"][data-key="${focused.dataset.key}"]` +
      (focused.type === "range" ? '[type="range"]' : focused.type === "checkbox" ? '[type="checkbox"]' : "")
    : null;
  const p = $("panels");
  const scroll = p.scrollTop;
  p.replaceChildren(el("h3", {}, "Lights"));
  const tables = live.state.tables.light || [];
  for (const l of live.state.lights) {
    const t = tables.find((x) => x.name === l.name) || {};
    p.append(lightPanel({ ...l, values: t.values }));
  }
  // Blockers, shadows and textures no light uses.
  for (const [group, [refKey, table]] of Object.entries(REFS)) {
    const unused = (live.state.tables[table] || []).filter((t) => usersOf(table, refKey, t.name).length === 0);
    if (!unused.length) continue;
    p.append(el("h3", {}, `${group} no light uses`));
    for (const t of unused) {
      const d = el("details", { class: "table" }, el("summary", {}, el("span", { class: "name" }, `[[${table}]] ${t.name}`)), ...tableRows(table, t.name));
      p.append(d);
    }
  }
  p.scrollTop = scroll;
  if (refocus) {
    const again = p.querySelector(refocus);
    if (again) again.focus({ preventScroll: true });
  }
}

// ---- image, meter, errors ----------------------------------------------------------

const canvas = $("image");
const ctx = canvas.getContext("2d");

function drawFrame(buf) {
  const dv = new DataView(buf);
  if (buf.byteLength < 8 || dv.getUint32(0, true) !== 0x3146524c) return; // "LRF1"
  const n = dv.getUint32(4, true);
  const meta = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 8, n)));
  const w = meta.width, h = meta.height;
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; fitCanvas(); }
  ctx.putImageData(new ImageData(new Uint8ClampedArray(buf, 8 + n, w * h * 4), w, h), 0, 0);
  live.frames++;
  live.lastMeta = meta;
  // From the message that asked for this image to the image on screen.
  const now = performance.now();
  if (meta.updated && inflight > 0) live.lastScreenMs = now - sentAt;
  else if (!meta.updated && viewSentAt) { live.lastScreenMs = now - viewSentAt; viewSentAt = 0; }
  if (!meta.coarse) {
    const shown = inflight > 0 ? ` · ${(performance.now() - sentAt).toFixed(0)} ms to screen` : "";
    const coarse = meta.coarse_ms != null ? ` (coarse ${meta.coarse_ms.toFixed(0)} ms)` : "";
    $("timing").textContent = `${meta.change} · ${meta.time_ms.toFixed(1)} ms${coarse}${shown} · ${w}×${h}`;
    if (meta.updated) clearError("render");
    if (inflight > 0 && meta.updated) replied();
  }
  $("view-label").textContent = view.layer ? `layer: ${view.layer}` : view.solo.length ? `solo: ${view.solo.join(", ")}` : "beauty";
  placeMarker();
}

// The image as large as the room beside the panels allows, its aspect
// kept (pixels stay square).
function fitCanvas() {
  const left = $("left");
  const room = left.clientWidth - 20;
  const tall = Math.max(160, window.innerHeight * 0.62);
  const scale = Math.min(room / canvas.width, tall / canvas.height);
  if (!(scale > 0)) return;
  canvas.style.width = Math.floor(canvas.width * scale) + "px";
  canvas.style.height = Math.floor(canvas.height * scale) + "px";
}

function placeMarker() {
  const m = $("marker");
  if (!probe) { m.hidden = true; return; }
  m.hidden = false;
  m.style.left = ((probe.x + 0.5) / canvas.width) * canvas.clientWidth + "px";
  m.style.top = ((probe.y + 0.5) / canvas.height) * canvas.clientHeight + "px";
}

canvas.addEventListener("click", (e) => {
  const r = canvas.getBoundingClientRect();
  const x = Math.min(canvas.width - 1, Math.max(0, Math.floor(((e.clientX - r.left) / r.width) * canvas.width)));
  const y = Math.min(canvas.height - 1, Math.max(0, Math.floor(((e.clientY - r.top) / r.height) * canvas.height)));
  probe = { x, y };
  placeMarker();
  send({ type: "probe", x, y });
});
window.addEventListener("resize", () => { fitCanvas(); placeMarker(); });

function swatch(rgb) {
  const c = rgb.map((v) => Math.round(255 * Math.pow(Math.min(Math.max(v, 0), 1), 1 / 2.2)));
  const s = el("span", { class: "sw" });
  s.style.background = `rgb(${c.join(",")})`;
  return s;
}
function cell(v, dataset) {
  let vals = Array.isArray(v) ? v : [v];
  // An [r, g, b] factor with equal channels reads as one number.
  if (vals.length === 3 && vals[0] === vals[1] && vals[1] === vals[2]) vals = [vals[0]];
  const zero = vals.every((x) => x === 0);
  const text = vals.map((x) => (typeof x === "number" ? x.toFixed(4) : String(x))).join(" ");
  return el("td", { class: zero ? "zero" : "", dataset }, text);
}

function showMeter(m) {
  live.meter = m;
  $("meter").dataset.json = JSON.stringify(m);
  const body = $("meter-body");
  if (!m.pixel) { $("meter-where").textContent = "click the image"; body.replaceChildren(); return; }
  const [x, y] = m.pixel;
  if (!m.point) {
    $("meter-where").textContent = `pixel ${x}, ${y}: no surface`;
    body.replaceChildren();
    return;
  }
  $("meter-where").textContent = `pixel ${x}, ${y} · ${m.object} · point [${m.point.map((v) => v.toFixed(3)).join(", ")}] · depth ${m.depth.toFixed(3)}`;
  const cols = ["layer", "color", "cuton", "cutoff", "shape", "blockers", "cookies", "slides", "noise", "shadow", "falloff", "beam"];
  const head = el("tr", {}, el("th", {}, "light"), ...cols.map((c) => el("th", {}, c)), el("th", {}, "selected"));
  const rows = m.lights.map((l) => {
    const f = l.factors;
    const layer = el("td", { dataset: { light: l.name, factor: "layer" } }, swatch(l.layer), l.layer.map((v) => v.toFixed(4)).join(" "));
    return el("tr", { dataset: { light: l.name } }, el("td", {}, l.name), layer,
      cell(l.color, { light: l.name, factor: "color" }),
      ...cols.slice(2).map((c) => cell(f[c], { light: l.name, factor: c })),
      el("td", {}, l.selected === false ? "no" : "yes"));
  });
  body.replaceChildren(el("table", {}, head, ...rows));
}

function showError(e) {
  live.errors.push(e);
  const box = $("error");
  const loc = [e.file, e.line, e.column].filter((x) => x != null && x !== "").join(":");
  const where = [loc, e.key].filter(Boolean).join(": ");
  const parts = [el("span", { class: "where" }, where ? where + ": " : ""), e.message || ""];
  if (e.help) parts.push(el("div", { class: "help" }, "help: " + e.help));
  box.replaceChildren(...parts);
  box.dataset.source = e.source || "";
  box.hidden = false;
  if (e.source === "message" || e.source === "edit") {
    clearTimeout(showError.timer);
    showError.timer = setTimeout(() => clearError(e.source), 12000);
  }
}
function clearError(source) {
  const box = $("error");
  if (!box.hidden && (!source || box.dataset.source === source || (source === "render" && box.dataset.source === "file"))) box.hidden = true;
}

function showState(s) {
  live.state = s;
  $("file").textContent = s.file;
  $("dirty").hidden = !s.dirty;
  $("save").disabled = !s.dirty;
  renderPanels();
}

// ---- connection ------------------------------------------------------------------------

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => {
    $("connection").textContent = "live"; $("connection").className = "on";
    sendView();
    if (outlineLight) send({ type: "outline", light: outlineLight });
    if (probe) send({ type: "probe", x: probe.x, y: probe.y });
  };
  ws.onclose = () => {
    $("connection").textContent = "disconnected — retrying"; $("connection").className = "off";
    inflight = 0;
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data !== "string") return drawFrame(ev.data);
    const m = JSON.parse(ev.data);
    switch (m.type) {
      case "hello": document.title = `lightrig live — ${m.file.split("/").pop()}`; break;
      case "state": showState(m); if (!m.failing) clearError("file"); break;
      case "meter": showMeter(m); break;
      case "error": showError(m); if (m.source !== "message" || inflight) replied(); break;
      case "saved": $("timing").textContent = "saved " + m.files.join(", "); clearError("save"); break;
      case "info": $("timing").textContent = m.message; if (/nothing to/.test(m.message)) replied(); break;
    }
  };
}

$("undo").addEventListener("click", () => send({ type: "undo" }));
$("redo").addEventListener("click", () => send({ type: "redo" }));
$("save").addEventListener("click", () => send({ type: "save" }));
$("exposure").addEventListener("input", (e) => {
  view.exposure = Number(e.target.value);
  $("exposure-value").textContent = view.exposure.toFixed(1);
  sendView();
});
window.addEventListener("keydown", (e) => {
  if (!(e.ctrlKey || e.metaKey)) return;
  const k = e.key.toLowerCase();
  if (k === "s") { e.preventDefault(); send({ type: "save" }); }
  else if (k === "z" && e.target.tagName !== "INPUT") { e.preventDefault(); send({ type: e.shiftKey ? "redo" : "undo" }); }
});

fetch("/api/keys").then((r) => r.json()).then((k) => {
  live.keys = normKeys(k);
  renderPanels();
  connect();
});
