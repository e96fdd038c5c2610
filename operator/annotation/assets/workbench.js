// The workbench page's behaviour: stepping through both bands, drawing and moving boxes, the
// timeline, cuts, the two stages, attributes, review and export, all through the JSON API (the
// token and the calls: operator.js). The keys are listed on the page and in docs/annotation.md.
"use strict";

let source = null;        // /api/source: frames, frame size, table record, tracker boxes, cuts
let current = 1;          // the frame shown, numbered as the source numbers it
let stage = 1;            // 1: stage one in the reliable band; 2: stage two in the other
let playing = null;
let cutStart = null, cutEnd = null;
const shown = {};         // band → the box drawn on it, [x, y, w, h] 1-based, or null

const $ = id => document.getElementById(id);
const sequence = () => source && source.cuts.find(c => c.name === $("sequence").value) || null;
const inCut = (cut, frame) => cut && frame >= cut.first_frame && frame <= cut.last_frame;
const entry = (cut, frame) => cut.frames[frame - cut.first_frame];
const otherBand = band => band === "visible" ? "infrared" : "visible";

function replaceCut(state) {
  const k = source.cuts.findIndex(c => c.name === state.name);
  if (k < 0) source.cuts.push(state); else source.cuts[k] = state;
}

// The box each band shows at the current frame: the cut's where there is one, else the tracker's.
function boxesAt(frame) {
  const cut = sequence();
  if (inCut(cut, frame)) {
    const f = entry(cut, frame);
    return f.absent ? { visible: null, infrared: null } : { visible: f.visible, infrared: f.infrared };
  }
  const b = source.boxes[frame - 1];
  return { visible: b, infrared: b };
}

function show() {
  if (!source) return;
  const cut = sequence();
  const reliable = cut ? cut.reliable : "visible";
  const blendBand = stage === 2 || $("blend").checked ? otherBand(reliable) : null;
  for (const band of ["visible", "infrared"]) {
    const picture = band === blendBand ? "blend" : band;
    $(band).src = `/picture?band=${picture}&frame=${current}${token ? "&token=" + encodeURIComponent(token) : ""}`;
    $("caption-" + band).textContent = (band === "visible" ? "visible (CCD)" : "infrared (registered onto the CCD)") +
      (picture === "blend" ? ", thermal blend over the CCD" : "") +
      (cut && band === reliable ? " · reliable band (stage one)" : cut ? " · stage two band" : "");
  }
  const boxes = boxesAt(current);
  for (const band of ["visible", "infrared"]) drawBox(band, boxes[band]);
  $("scrub").value = current;
  $("frame-number").textContent = `frame ${current} of ${source.frames}`;
  $("stage-name").textContent = stage === 1 ? "stage one" : "stage two";
  $("stage").textContent = stage === 1 ? "stage two" : "stage one";
  $("cut-range").textContent = `${cutStart ?? "–"} … ${cutEnd ?? "–"}`;
  showFrameState(cut);
  showFrameAttributes(cut);
  showAttributes(cut);
  showReview(cut);
  drawTimeline();
}

function showFrameState(cut) {
  if (!inCut(cut, current)) {
    $("frame-state").textContent = cut ? "outside the sequence" : "no sequence: cut one first (tracker's box shown)";
    return;
  }
  const f = entry(cut, current);
  const flags = [f.keyframe && "keyframe", f.absent && "absent", f.adjusted && "adjusted"].filter(Boolean);
  $("frame-state").textContent = flags.length ? flags.join(", ") : "filled or as captured";
}

// This frame's own attributes: a flag on a frame marks where the sequence shows one.
function showFrameAttributes(cut) {
  const f = inCut(cut, current) ? entry(cut, current) : null;
  for (const name of source.attributes) {
    const tick = $("frame-attribute-" + name);
    tick.disabled = !f;
    tick.checked = !!f && f.attributes.includes(name);
  }
}

// The twelve checkboxes are made once and only updated, so a click never lands on one replaced.
function showAttributes(cut) {
  for (const name of source.attributes) {
    const tick = $("attribute-" + name);
    tick.disabled = !cut;
    const onFrames = !!cut && cut.frame_attributes.includes(name);  // exported whatever the tick
    tick.checked = !!cut && (cut.attributes.includes(name) || onFrames);
    const suggestion = cut && cut.suggested[name];
    tick.nextSibling.textContent = " " + name + (suggestion ? ` (suggested: ${suggestion})` : "") +
      (onFrames ? " (flagged on frames)" : "");
    tick.parentElement.className = suggestion ? "suggested" : "";
  }
}

// The sequence's twelve and the shown frame's twelve.
function makeAttributes() {
  for (const name of source.attributes) {
    for (const [where, id, path, body] of [
      ["attributes", "attribute-", "/api/attribute", () => ({})],
      ["frame-attributes", "frame-attribute-", "/api/frame-attribute", () => ({ frame: current })]]) {
      const label = document.createElement("label");
      const tick = document.createElement("input");
      tick.type = "checkbox";
      tick.id = id + name;
      tick.addEventListener("change", () => edit(path, { ...body(), attribute: name, on: tick.checked }));
      label.append(tick, " " + name);
      $(where).append(label);
    }
  }
}

function showReview(cut) {
  const list = $("review");
  list.replaceChildren();
  if (!cut) return;
  if (!cut.review.length) list.textContent = "no jumps";
  for (const frame of cut.review.slice(0, 200)) {
    const go = document.createElement("button");
    go.textContent = frame;
    go.addEventListener("click", () => goTo(frame));
    list.append(go);
  }
}

// Table angle, box size and centre and the tracker's confidence along the source, with
// keyframes, review frames and the cuts.
function drawTimeline() {
  const canvas = $("timeline");
  const g = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, n = source.frames;
  const x = frame => (frame - 1) / Math.max(n - 1, 1) * (W - 1);
  g.fillStyle = "#1d2024"; g.fillRect(0, 0, W, H);
  g.fillStyle = "#3a3f46";
  for (const c of source.cuts) g.fillRect(x(c.first_frame), 0, Math.max(x(c.last_frame) - x(c.first_frame), 2), H);
  const plot = (values, colour) => {
    const finite = values.filter(Number.isFinite);
    if (!finite.length) return;
    const lo = Math.min(...finite), hi = Math.max(...finite), span = hi - lo || 1;
    g.strokeStyle = colour; g.beginPath();
    values.forEach((v, k) => { if (Number.isFinite(v)) g.lineTo(x(k + 1), H - 6 - (v - lo) / span * (H - 12)); });
    g.stroke();
  };
  plot(source.table_deg, "#59f");
  plot(source.confidence, "#c8f");
  const along = measure => Array.from({ length: n }, (_, k) => { const b = boxesAt(k + 1).visible; return b ? measure(b) : NaN; });
  plot(along(b => Math.sqrt(b[2] * b[3])), "#6d6");
  plot(along(b => b[0] + b[2] / 2), "#e93");
  const cut = sequence();
  if (cut) {
    g.fillStyle = "#fff";
    cut.frames.forEach((f, k) => { if (f.keyframe) g.fillRect(x(cut.first_frame + k) - 1, 0, 3, 10); });
    g.fillStyle = "#f55";
    for (const frame of cut.review) g.fillRect(x(frame), H - 6, 2, 6);
    g.fillStyle = "#fc6";
    cut.frames.forEach((f, k) => { if (f.attributes.length) g.fillRect(x(cut.first_frame + k), 12, 2, 5); });
  }
  g.fillStyle = "#fc6";
  for (const mark of [cutStart, cutEnd]) if (mark) g.fillRect(x(mark), 0, 1, H);
  g.fillStyle = "#fff"; g.fillRect(x(current) - 1, 0, 2, H);
}

// One box div per band, with a corner handle: the page's pixels from the frame's 1-based ones.
function drawBox(band, box) {
  const view = $("view-" + band);
  let div = view.querySelector(".box");
  if (!div) {
    div = document.createElement("div");
    div.className = "box";
    div.innerHTML = '<div class="handle"></div>';
    view.append(div);
  }
  if (box && !(box.every(Number.isFinite) && box[2] > 0)) box = null;  // no box on this frame
  shown[band] = box;
  const scale = $(band).clientWidth / source.width;
  div.style.display = box ? "block" : "none";
  if (!box) return;
  Object.assign(div.style, { left: (box[0] - 1) * scale + "px", top: (box[1] - 1) * scale + "px",
    width: box[2] * scale + "px", height: box[3] * scale + "px" });
  div.classList.toggle("stage-two", stage === 2 && band !== (sequence() || { reliable: "visible" }).reliable);
}

// Dragging on a band: on empty ground draws a box, inside the box moves it, on the corner resizes
// it. On release the box goes to the model: a keyframe in stage one, an adjustment in stage two.
function draggable(view) {
  const band = view.dataset.band;
  let drag = null;
  const at = e => {
    const r = $(band).getBoundingClientRect();
    const scale = source.width / r.width;
    return { x: Math.min(Math.max(e.clientX - r.left, 0), r.width) * scale,
             y: Math.min(Math.max(e.clientY - r.top, 0), r.height) * scale };
  };
  view.addEventListener("mousedown", e => {
    e.preventDefault();
    const p = at(e), box = shown[band];
    const kind = e.target.classList.contains("handle") ? "resize" : e.target.classList.contains("box") ? "move" : "draw";
    drag = { kind, from: p, box: box ? box.slice() : [p.x + 1, p.y + 1, 0, 0] };
  });
  window.addEventListener("mousemove", e => {
    if (!drag) return;
    const p = at(e), dx = p.x - drag.from.x, dy = p.y - drag.from.y, b = drag.box.slice();
    if (drag.kind === "move") { b[0] += dx; b[1] += dy; }
    else if (drag.kind === "resize") { b[2] = Math.max(2, b[2] + dx); b[3] = Math.max(2, b[3] + dy); }
    else { b[0] = Math.min(drag.from.x, p.x) + 1; b[1] = Math.min(drag.from.y, p.y) + 1; b[2] = Math.abs(dx); b[3] = Math.abs(dy); }
    drag.now = b;
    drawBox(band, b);
  });
  window.addEventListener("mouseup", () => {
    if (!drag) return;
    const b = drag.now;
    drag = null;
    if (!b || b[2] < 2 || b[3] < 2) return show();
    const box = clampBox(b.map(Math.round));
    edit(stage === 1 ? "/api/keyframe" : "/api/adjust", { frame: current, box });
  });
}

// A box kept inside the frame, as the model refuses any other.
function clampBox([x, y, w, h]) {
  x = Math.max(1, x); y = Math.max(1, y);
  w = Math.min(w, source.width - x + 1); h = Math.min(h, source.height - y + 1);
  return [x, y, w, h];
}

async function edit(path, body) {
  const cut = sequence();
  if (!cut) return say("cut a sequence first");
  const state = await call(path, { sequence: cut.name, ...body });
  if (state) replaceCut(state);
  show();
  return state;
}

async function makeCut() {
  const first = cutStart ?? 1, last = cutEnd ?? source.frames;
  const reliable = $("reliable").value;  // empty: the band the tracker weighed more there
  const state = await call("/api/cut", reliable ? { first, last, reliable } : { first, last });
  if (!state) return;
  replaceCut(state);
  listSequences(state.name);
  goTo(first);
}

async function removeCut() {
  const cut = sequence();
  if (!cut || !await call("/api/cut/remove", { sequence: cut.name })) return;
  source.cuts = source.cuts.filter(c => c.name !== cut.name);
  listSequences();
  show();
}

function listSequences(select) {
  $("sequence").replaceChildren(...source.cuts.map(c => new Option(`${c.name} (${c.first_frame}–${c.last_frame})`, c.name)));
  if (select) $("sequence").value = select;
}

function goTo(frame) {
  current = Math.min(Math.max(1, frame), source.frames);
  show();
}

function play() {
  if (playing) { clearInterval(playing); playing = null; $("play").textContent = "▶ play"; return; }
  $("play").textContent = "❚❚ pause";
  playing = setInterval(() => current < source.frames ? goTo(current + 1) : play(), 100);
}

async function exportDataset() {
  const answer = await call("/api/export", { name: $("dataset").value, layout: $("layout").value });
  if (answer) say(`exported ${answer.sequences} sequence(s) to ${answer.folder}`);
}

const actions = {
  prev: () => goTo(current - 1), next: () => goTo(current + 1), play,
  "cut-start": () => { cutStart = current; show(); }, "cut-end": () => { cutEnd = current; show(); },
  cut: makeCut, "cut-remove": removeCut,
  keyframe: () => {
    const box = shown[(sequence() || { reliable: "visible" }).reliable];
    if (box) edit("/api/keyframe", { frame: current, box: clampBox(box.map(Math.round)) });
  },
  "keyframe-clear": () => edit("/api/keyframe/clear", { frame: current }),
  absent: () => { const c = sequence(); edit("/api/absent", { frame: current, absent: !(inCut(c, current) && entry(c, current).absent) }); },
  "fill-sgt": () => edit("/api/fill", { method: "sgt" }),
  "fill-interpolation": () => edit("/api/fill", { method: "interpolation" }),
  stage: () => { stage = 3 - stage; show(); },
  undo: () => edit("/api/undo", {}),
  save: () => call("/api/save"),
  export: exportDataset,
  "sheet-show": () => {
    const cut = sequence();
    if (!cut) return say("cut a sequence first");
    $("sheet").src = `/contact-sheet?sequence=${encodeURIComponent(cut.name)}${token ? "&token=" + encodeURIComponent(token) : ""}`;
    $("sheet").hidden = false;
  },
};
const keys = {
  ArrowLeft: e => goTo(current - (e.shiftKey ? 10 : 1)), ArrowRight: e => goTo(current + (e.shiftKey ? 10 : 1)),
  " ": play, k: actions.keyframe, K: actions["keyframe-clear"], a: actions.absent, f: actions["fill-sgt"],
  i: actions["fill-interpolation"], 2: actions.stage, b: () => { $("blend").checked = !$("blend").checked; show(); },
  z: actions.undo, "[": actions["cut-start"], "]": actions["cut-end"], c: actions.cut, s: actions.save,
};

async function start() {
  source = await look("/api/source");
  if (!source) return;
  $("source-name").textContent = `${source.name}: ${source.frames} frames, ${source.width}×${source.height}${source.session ? ", a capture session" : ""}`;
  $("scrub").max = source.frames;
  makeAttributes();
  listSequences(source.cuts.length ? source.cuts[0].name : undefined);
  for (const [id, act] of Object.entries(actions)) $(id).addEventListener("click", act);
  $("scrub").addEventListener("input", () => goTo(Number($("scrub").value)));
  $("sequence").addEventListener("change", show);
  // Chosen, the band gives the keys back to the frames.
  $("reliable").addEventListener("change", e => e.target.blur());
  $("blend").addEventListener("change", show);
  $("timeline").addEventListener("click", e => {
    const r = $("timeline").getBoundingClientRect();
    goTo(Math.round((e.clientX - r.left) / r.width * (source.frames - 1)) + 1);
  });
  document.querySelectorAll(".view").forEach(draggable);
  for (const band of ["visible", "infrared"]) $(band).addEventListener("load", () => drawBox(band, shown[band]));
  window.addEventListener("keydown", e => {
    if (e.target.tagName === "INPUT" && e.target.type !== "checkbox" && e.target.type !== "range") return;
    const act = (e.ctrlKey && e.key === "z") ? actions.undo : keys[e.key];
    if (act) { e.preventDefault(); act(e); }
  });
  document.body.dataset.ready = "yes";
  show();
}
start();
