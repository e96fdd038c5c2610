// What the operator's pages share: the token from the address's fragment (kept for the tab, never
// sent in a URL but a view's), and the JSON calls, their answer or error said on the page.
"use strict";

const token = (() => {
  const fromFragment = new URLSearchParams(location.hash.slice(1)).get("token");
  if (fromFragment) sessionStorage.setItem("rgbt-token", fromFragment);
  return sessionStorage.getItem("rgbt-token") || "";
})();
const query = token ? "?token=" + encodeURIComponent(token) : "";

function say(text) { document.getElementById("answer").textContent = text; }

// A state-changing call: its answer, or null when refused (the refusal is said on the page).
async function call(path, body) {
  const response = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json", "Authorization": "Bearer " + token },
    body: JSON.stringify(body || {}),
  });
  const answer = await response.json().catch(() => ({}));
  say(response.ok ? path.replace("/api/", "") + ": done" : answer.error || response.status);
  return response.ok ? answer : null;
}

// A read: its answer, or null when refused.
async function look(path) {
  const response = await fetch(path, { headers: { "Authorization": "Bearer " + token } });
  const answer = await response.json().catch(() => ({}));
  if (!response.ok) say(answer.error || response.status);
  return response.ok ? answer : null;
}
