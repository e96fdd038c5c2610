// The console page's behaviour: the live views, the status feed, dragging a box to retarget, and
// the buttons, all through the JSON API (the token and the calls: operator.js).
"use strict";

let frame = { width: 640, height: 480 };

const rows = [
  ["loop", s => `${(s.loop_hz || 0).toFixed(1)} Hz, cycle ${s.cycle}`],
  ["lateness p50 / p99", s => s.lateness_us && `${Math.round(s.lateness_us.p50)} / ${Math.round(s.lateness_us.p99)} µs`],
  ["compute p50 / p99", s => s.compute_us && `${(s.compute_us.p50 / 1000).toFixed(2)} / ${(s.compute_us.p99 / 1000).toFixed(2)} ms`],
  ["misses / drops / unpaired", s => `${s.misses} / ${s.drops} / ${s.unpaired}`],
  ["tracker", s => s.tracker && (s.tracker.state + (s.tracker.confidence !== undefined ? `, confidence ${s.tracker.confidence.toFixed(2)}, weights V ${s.tracker.weights.visible.toFixed(2)} T ${s.tracker.weights.infrared.toFixed(2)}` : ""))],
  ["table", s => s.table && `${s.table.angle_deg.toFixed(2)}°, ${s.table.state}${s.table.homed ? "" : ", not homed"}`],
  ["held because", s => s.hold || "—"],
  ["alignment", s => s.alignment && (s.alignment.known ? `dx ${s.alignment.dx_px.toFixed(2)}, dy ${s.alignment.dy_px.toFixed(2)} px${s.alignment.drifted ? " DRIFTED" : ""}` : "not estimated yet")],
  ["recording", s => s.recording && (s.recording.active ? `${s.recording.folder}: ${s.recording.written} written, ${s.recording.dropped} dropped${s.recording.failure ? ", " + s.recording.failure : ""}` : "off") + `, ${(s.recording.disk_free_bytes / 2 ** 30).toFixed(1)} GiB free`],
  ["viewers", s => s.viewers],
];

function show(status) {
  if (status.frame) frame = status.frame;
  const body = document.querySelector("#status tbody");
  body.replaceChildren(...rows.map(([name, text]) => {
    const row = document.createElement("tr");
    const label = document.createElement("td");
    const value = document.createElement("td");
    label.textContent = name;
    value.textContent = text(status) ?? "";
    if (name === "held because" && status.hold) value.className = "held";
    row.append(label, value);
    return row;
  }));
}

function follow() {
  const events = new EventSource("/events" + query);
  events.addEventListener("status", e => {
    document.getElementById("connection").textContent = "live";
    show(JSON.parse(e.data));
  });
  events.onerror = () => { document.getElementById("connection").textContent = "reconnecting…"; };
}

// Dragging on a view draws a box; on release it becomes the target, in the frame's 1-based pixels.
function draggable(view) {
  const image = view.querySelector("img");
  const outline = view.querySelector(".drag");
  let from = null;
  const at = e => {
    const r = image.getBoundingClientRect();
    return { x: Math.min(Math.max(e.clientX - r.left, 0), r.width), y: Math.min(Math.max(e.clientY - r.top, 0), r.height), r };
  };
  view.addEventListener("mousedown", e => { from = at(e); e.preventDefault(); });
  view.addEventListener("mousemove", e => {
    if (!from) return;
    const to = at(e);
    Object.assign(outline.style, { display: "block", left: Math.min(from.x, to.x) + "px", top: Math.min(from.y, to.y) + "px",
      width: Math.abs(to.x - from.x) + "px", height: Math.abs(to.y - from.y) + "px" });
  });
  window.addEventListener("mouseup", e => {
    if (!from) return;
    const to = at(e);
    const scale = frame.width / from.r.width;
    const x = Math.min(from.x, to.x) * scale, y = Math.min(from.y, to.y) * scale;
    const w = Math.abs(to.x - from.x) * scale, h = Math.abs(to.y - from.y) * scale;
    from = null;
    outline.style.display = "none";
    if (w >= 4 && h >= 4)
      call("/api/target", { band: view.dataset.band, box: [Math.round(x) + 1, Math.round(y) + 1, Math.round(w), Math.round(h)] });
  });
}

for (const band of ["visible", "infrared"]) document.getElementById(band).src = "/stream/" + band + query;
document.querySelectorAll(".view").forEach(draggable);
document.getElementById("record-start").addEventListener("click",
  () => call("/api/record/start", { name: document.getElementById("session").value }));
document.getElementById("record-stop").addEventListener("click", () => call("/api/record/stop"));
const buttons = {
  "estop": ["/api/estop"], "estop-clear": ["/api/estop/clear"], "track-stop": ["/api/track/stop"],
  "table-stop": ["/api/table/stop"], "home": ["/api/table/home"],
};
for (const [id, [path, body]] of Object.entries(buttons))
  document.getElementById(id).addEventListener("click", () => call(path, body));

// Jog is hold-to-move: the jog is sent again every 100 ms while the button is held, and the loop
// stops the table 300 ms after the last one, so a page that closes, hides or loses its
// connection stops it too. Letting go stops it at once.
let jogging = null;
function release() {
  if (jogging === null) return;
  clearInterval(jogging);
  jogging = null;
  call("/api/table/stop");
}
function hold(direction) {
  if (jogging !== null) return;
  const jog = () => call("/api/table/jog", { direction }).then(answer => { if (!answer) release(); });
  jog();
  jogging = setInterval(jog, 100);
}
for (const [id, direction] of [["jog-left", "left"], ["jog-right", "right"]]) {
  const button = document.getElementById(id);
  button.addEventListener("pointerdown", e => { e.preventDefault(); hold(direction); });
  for (const end of ["pointerup", "pointerleave", "pointercancel"]) button.addEventListener(end, release);
}
window.addEventListener("blur", release);
document.addEventListener("visibilitychange", () => { if (document.hidden) release(); });
follow();
