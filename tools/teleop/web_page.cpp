#include "tools/teleop/web_page.h"

#include <cmath>
#include <cstdio>

namespace mimic::tools::teleop {

namespace {

// The status counts as stale (the page says NO DATA) after this many periods without one.
constexpr int kStalePeriods = 10;

// {{NAME}} placeholders are filled by OperatorPage; everything else is sent as it is.
constexpr char kPage[] = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>mimic operator</title>
<style>
  body { margin: 0; font: 15px/1.35 sans-serif; background: #15181c; color: #e8e8e8; }
  header { display: flex; align-items: center; gap: 14px; padding: 8px 14px; background: #23272e; flex-wrap: wrap; }
  h1 { font-size: 18px; margin: 0 12px 0 0; }
  .badge { padding: 4px 10px; border-radius: 4px; font-weight: bold; }
  .ok { background: #1f6f3a; } .warn { background: #a66d00; } .fault { background: #b3261e; }
  .none { background: #555; }
  button { font-size: 18px; font-weight: bold; padding: 10px 22px; border: 0; border-radius: 6px; cursor: pointer; }
  #stop { background: #d32f2f; color: #fff; font-size: 22px; padding: 12px 34px; }
  #resume { background: #3c6e3c; color: #fff; }
  #estop { font-weight: bold; }
  main { display: flex; flex-wrap: wrap; gap: 14px; padding: 14px; align-items: flex-start; }
  main > div { flex: 1 1 640px; min-width: 320px; }
  #view { width: 100%; height: auto; background: #000; border: 1px solid #333; min-height: 120px; }
  section { flex: 0 1 360px; background: #1d2126; padding: 10px 14px; border-radius: 6px; min-width: 280px; }
  h2 { font-size: 15px; margin: 4px 0 8px; color: #9ab; }
  table { border-collapse: collapse; } td { padding: 1px 10px 1px 0; vertical-align: top; }
  td:first-child { color: #9ab; }
  ol { margin: 0; padding-left: 22px; font-family: monospace; font-size: 13px; }
  .hint { color: #9ab; font-size: 13px; }
</style>
</head>
<body>
<header>
  <h1>mimic operator</h1>
  <span>health <span id="health" class="badge {{HEALTH_LEVEL}}">{{HEALTH_TEXT}}</span></span>
  <button id="stop" title="Space or Escape">STOP</button>
  <button id="resume">resume</button>
  <span id="estop">{{ESTOP_TEXT}}</span>
  <span class="hint">Space / Esc: stop</span>
</header>
<main>
  <div><img id="view" alt="operator view (camera with features; map from above with trajectory and robot)"></div>
  <section>
    <h2>estimate</h2>
    <table>
      <tr><td>frame</td><td id="frame">{{FRAME}}</td></tr>
      <tr><td>time</td><td id="time">{{TIME}}</td></tr>
      <tr><td>p_WI</td><td id="pose">{{POSE}}</td></tr>
      <tr><td>map / measured</td><td id="map">{{MAP}}</td></tr>
      <tr><td>waiting for</td><td id="missing">{{MISSING}}</td></tr>
      <tr><td>frame time</td><td id="frame_ms">{{FRAME_MS}}</td></tr>
      <tr><td>latency</td><td id="latency">{{LATENCY}}</td></tr>
      <tr><td>page feed</td><td id="feed">{{FEED}}</td></tr>
    </table>
    <h2>robot</h2>
    <table>
      <tr><td>link</td><td id="link">{{LINK}}</td></tr>
      <tr><td>position (WE)</td><td id="robot">{{ROBOT}}</td></tr>
    </table>
    <h2>last commands (newest first)</h2>
    <ol id="commands"></ol>
  </section>
</main>
<script>
"use strict";
const token = new URLSearchParams(location.search).get("token") || "";
const q = token ? "?token=" + encodeURIComponent(token) : "";
const stalePeriodsMs = {{STALE_MS}};
let lastStatusMs = 0;
const $ = (id) => document.getElementById(id);
const f = (x, d) => (typeof x === "number" ? x.toFixed(d) : "-");

function showStop(engaged) {
  $("estop").textContent = engaged ? "EMERGENCY STOP ENGAGED: robot stopped until resume" : "robot under the policy";
  $("estop").style.color = engaged ? "#ff6b6b" : "#9c9";
}

function show(s) {
  lastStatusMs = Date.now();
  showStop(s.operator_stop);
  const h = $("health");
  h.textContent = s.health_text;
  h.className = "badge " + (s.operator_stop ? "fault" : s.health_level);
  $("frame").textContent = s.frame;
  $("time").textContent = f(s.t_s, 3) + " s";
  $("pose").textContent = "(" + s.p_WI_m.map((v) => f(v, 3)).join(", ") + ") m";
  $("map").textContent = s.map_points + " / " + s.measured;
  $("missing").textContent = s.bootstrap_missing || "-";
  $("frame_ms").textContent = f(s.frame_ms, 2) + " ms";
  $("latency").textContent = "to page " + f(s.latency_to_page_ms, 2) + " ms, drawn " + f(s.latency_to_drawn_ms, 2) + " ms";
  const fd = s.feed || {};
  $("feed").textContent = fd.encoded + " sent, " + fd.dropped_queue + " dropped (busy), " + fd.skipped_clients + " skipped (slow clients)";
  $("link").textContent = s.robot_connected ? "connected" : "not connected";
  $("robot").textContent = s.robot ? "(" + f(s.robot.x_m, 2) + ", " + f(s.robot.y_m, 2) + ") m, " + s.robot.mode : "-";
  const list = $("commands");
  list.textContent = "";
  for (const c of s.recent_commands) {
    const li = document.createElement("li");
    let v = "";
    if (c.kind === "move") v = " (" + f(c.x_m, 2) + ", " + f(c.y_m, 2) + ") m @ " + f(c.max_speed_mps, 2) + " m/s";
    if (c.kind === "head") v = " pan " + f(c.pan_rad, 2) + " tilt " + f(c.tilt_rad, 2) + " rad";
    li.textContent = f(c.t_s, 2) + " s " + c.kind + v + " [" + c.reason + "]";
    list.appendChild(li);
  }
}

async function act(what) {
  try {
    const r = await fetch("/" + what + q, { method: "POST", body: "", headers: { "X-Mimic-Token": token } });
    const body = await r.json();
    if (r.ok) showStop(body.operator_stop);
    else $("estop").textContent = what + " refused: " + (body.error || r.status);
  } catch (e) {
    $("estop").textContent = what + " failed: " + e;
  }
}

$("stop").addEventListener("click", () => act("stop"));
$("resume").addEventListener("click", () => act("resume"));
document.addEventListener("keydown", (e) => {
  if (e.key === " " || e.key === "Escape") { e.preventDefault(); act("stop"); }
});

window.addEventListener("load", () => {
  $("view").src = "/stream.mjpg" + q;
  const events = new EventSource("/events" + q);
  events.onmessage = (e) => show(JSON.parse(e.data));
  setInterval(() => {
    if (Date.now() - lastStatusMs > stalePeriodsMs) {
      $("health").textContent = "NO DATA";
      $("health").className = "badge none";
    }
  }, stalePeriodsMs);
});
</script>
</body>
</html>
)HTML";

void Replace(const std::string& name, const std::string& value, std::string* page) {
  const std::string key = "{{" + name + "}}";
  for (std::size_t at = page->find(key); at != std::string::npos; at = page->find(key, at + value.size())) {
    page->replace(at, key.size(), value);
  }
}

// status[key], or null when it has none (a const json's operator[] must not be asked for a
// missing key).
nlohmann::json Get(const nlohmann::json& status, const char* key) {
  return status.is_object() && status.contains(key) ? status.at(key) : nlohmann::json();
}

std::string Fixed(const nlohmann::json& value, int decimals) {
  if (!value.is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value.get<double>());
  return text;
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string OperatorPage(const nlohmann::json& status, bool operator_stop, double status_period_s) {
  std::string page = kPage;
  const bool known = status.is_object();
  const auto text = [&](const char* key) {
    return known && status.contains(key) && status[key].is_string() ? status[key].get<std::string>()
                                                                     : std::string("-");
  };
  std::string level = known ? text("health_level") : "none";
  if (operator_stop) level = "fault";
  Replace("HEALTH_LEVEL", HtmlEscape(level), &page);
  Replace("HEALTH_TEXT", HtmlEscape(known ? text("health_text") : "NO DATA"), &page);
  Replace("ESTOP_TEXT", operator_stop ? "EMERGENCY STOP ENGAGED: robot stopped until resume"
                                      : "robot under the policy",
          &page);
  Replace("FRAME", known ? std::to_string(status.value("frame", 0)) : "-", &page);
  Replace("TIME", known ? Fixed(Get(status, "t_s"), 3) + " s" : "-", &page);
  std::string pose = "-";
  const nlohmann::json p = Get(status, "p_WI_m");
  if (p.is_array() && p.size() == 3) {
    pose = "(" + Fixed(p[0], 3) + ", " + Fixed(p[1], 3) + ", " + Fixed(p[2], 3) + ") m";
  }
  Replace("POSE", pose, &page);
  Replace("MAP",
          known ? std::to_string(status.value("map_points", 0)) + " / " +
                      std::to_string(status.value("measured", 0))
                : "-",
          &page);
  const std::string missing = text("bootstrap_missing");
  Replace("MISSING", HtmlEscape(missing.empty() ? "-" : missing), &page);
  Replace("FRAME_MS", known ? Fixed(Get(status, "frame_ms"), 2) + " ms" : "-", &page);
  Replace("LATENCY", known ? "to page " + Fixed(Get(status, "latency_to_page_ms"), 2) + " ms" : "-", &page);
  Replace("FEED", "-", &page);
  Replace("LINK", known ? (status.value("robot_connected", false) ? "connected" : "not connected") : "-",
          &page);
  Replace("ROBOT", "-", &page);
  Replace("STALE_MS", std::to_string(std::lround(1e3 * status_period_s * kStalePeriods)), &page);
  return page;
}

}  // namespace mimic::tools::teleop
