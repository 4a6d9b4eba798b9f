// The operator's console page: frames and state from the WebSocket, the person's inputs back to it.
// No libraries: everything this page needs is in this file (the console has no network beyond itself).
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);
  const token = new URLSearchParams(window.location.search).get("token");
  const wsUrl = (window.location.protocol === "https:" ? "wss://" : "ws://") + window.location.host + "/ws" +
    (token ? "?token=" + encodeURIComponent(token) : "");
  // What a test (or a curious person at the JS console) can read: frames shown, distinct frames, role...
  const stats = { frames: 0, distinct: 0, role: null, phase: null, state: null, connected: false,
                  ignored: [], sent: 0 };
  window.sitrobotConsole = stats;
  const seen = new Set();
  let ws = null;
  let role = "view";
  let state = {};
  let remainingAt = null; // [remaining_s, performance.now()] of the last state with a deadline
  let shownUrl = null;

  function note(text) {
    const item = document.createElement("li");
    item.textContent = new Date().toLocaleTimeString() + "  " + text;
    const list = $("messages");
    list.insertBefore(item, list.firstChild);
    while (list.children.length > 40) list.removeChild(list.lastChild);
  }

  function send(message) {
    if (!ws || ws.readyState !== WebSocket.OPEN || role !== "control") return false;
    ws.send(JSON.stringify(message));
    stats.sent += 1;
    return true;
  }

  // FNV-1a over the JPEG's bytes: tells frames apart without decoding them.
  function checksum(bytes) {
    let hash = 2166136261;
    for (let i = 0; i < bytes.length; i += 1) { hash ^= bytes[i]; hash = Math.imul(hash, 16777619); }
    return hash >>> 0;
  }

  function showFrame(blob) {
    const url = URL.createObjectURL(blob);
    const img = $("frame");
    const previous = shownUrl;
    img.onload = () => { if (previous) URL.revokeObjectURL(previous); };
    img.src = url;
    shownUrl = url;
    stats.frames += 1;
    blob.arrayBuffer().then((buffer) => {
      const sum = checksum(new Uint8Array(buffer));
      if (!seen.has(sum)) { seen.add(sum); stats.distinct = seen.size; }
    });
  }

  function setRole(newRole) {
    role = newRole;
    stats.role = newRole;
    const badge = $("role");
    badge.textContent = newRole === "control" ? "you control this robot" : "read-only view";
    badge.className = "badge " + newRole;
    render();
  }

  function setText(id, value) { $(id).textContent = value === undefined || value === null ? "?" : String(value); }

  function renderMatrix() {
    const matrix = state.matrix;
    const played = [state.robot_action, state.operator_action];
    const actions = ["cleanup", "rescue"];
    for (let i = 0; i < 2; i += 1) {
      for (let j = 0; j < 2; j += 1) {
        const cell = $("m-" + i + "-" + j);
        cell.textContent = matrix ? String(matrix.human[i][j]) : "\u2013";
        cell.className = "";
        if (matrix && matrix.best && matrix.best[0] === i && matrix.best[1] === j) cell.classList.add("best");
        if (played[0] === actions[i] && played[1] === actions[j]) cell.classList.add("played");
      }
      $("col-" + actions[i]).className = state.operator_action === actions[i] ? "chosen" : "";
    }
  }

  function renderHud() {
    const list = $("hud-lines");
    list.textContent = "";
    const hud = state.hud || {};
    for (const key of Object.keys(hud)) {
      const term = document.createElement("dt");
      term.textContent = key;
      const value = document.createElement("dd");
      value.textContent = String(hud[key]);
      list.appendChild(term);
      list.appendChild(value);
    }
  }

  function renderCountdown() {
    const text = $("countdown");
    if (!remainingAt) { text.textContent = ""; return; }
    const left = Math.max(0, remainingAt[0] - (performance.now() - remainingAt[1]) / 1000);
    text.textContent = "If you do not choose within " + left.toFixed(0) +
      " s, your robot acts for its own best outcome (max_own).";
  }

  function render() {
    const phase = state.phase || "waiting";
    const control = role === "control";
    setText("trial", state.trial || "");
    const situation = state.situation || {};
    setText("victims", situation.victims);
    setText("hazards", situation.hazards);
    $("condition").textContent = situation.condition ? situation.condition + " condition" : "";
    const robots = state.robots || {};
    for (const who of ["yours", "autonomous"]) {
      if (robots[who]) $("swatch-" + who).style.background = robots[who];
    }
    renderMatrix();
    renderHud();
    $("decision").hidden = phase !== "decide";
    for (const id of ["cleanup", "rescue"]) $(id).disabled = !control || phase !== "decide";
    $("drive").hidden = phase !== "drive";
    for (const id of ["grasp", "place", "finish"]) $(id).disabled = !control || phase !== "drive";
    const drive = state.drive || {};
    $("drive-state").textContent = drive.status || "";
    const overlay = state.overlay;
    $("overlay").hidden = !overlay;
    if (overlay) {
      $("overlay-title").textContent = overlay.title || "";
      $("overlay-text").textContent = overlay.text || "";
      $("next").hidden = !overlay.button;
      $("next").textContent = overlay.button || "";
      $("next").disabled = !control;
    }
    for (const camera of ["overhead", "follow"]) {
      const button = $("cam-" + camera);
      button.classList.toggle("selected", state.camera === camera);
      button.disabled = !control;
    }
    renderCountdown();
  }

  function onState(message) {
    const previous = state.message;
    state = message;
    stats.state = message;
    stats.phase = message.phase;
    remainingAt = typeof message.remaining_s === "number" ? [message.remaining_s, performance.now()] : null;
    if (message.message && message.message !== previous) note(message.message);
    render();
  }

  function connect() {
    ws = new WebSocket(wsUrl);
    ws.binaryType = "blob";
    ws.onopen = () => {
      stats.connected = true;
      $("link").textContent = "live";
      $("link").className = "badge on";
    };
    ws.onmessage = (event) => {
      if (typeof event.data !== "string") { showFrame(event.data); return; }
      let message;
      try { message = JSON.parse(event.data); } catch (error) { return; }
      if (message.type === "state") onState(message);
      else if (message.type === "hello") setRole(message.role);
      else if (message.type === "ignored") { stats.ignored.push(message.reason); note("ignored: " + message.reason); }
    };
    ws.onclose = () => {
      stats.connected = false;
      $("link").textContent = "offline";
      $("link").className = "badge off";
      setRole("view");
      window.setTimeout(connect, 2000); // the console may come back (the next trial, a restarted run)
    };
  }

  // --- the person's inputs -------------------------------------------------------------------------
  const DRIVE_KEYS = {
    ArrowUp: [1, 0], KeyW: [1, 0], ArrowDown: [-1, 0], KeyS: [-1, 0],
    ArrowLeft: [0, 1], KeyA: [0, 1], ArrowRight: [0, -1], KeyD: [0, -1],
  };
  const held = new Set();
  let lastDrive = "0,0";

  function sendDrive() {
    let linear = 0;
    let angular = 0;
    for (const code of held) { linear += DRIVE_KEYS[code][0]; angular += DRIVE_KEYS[code][1]; }
    linear = Math.max(-1, Math.min(1, linear));
    angular = Math.max(-1, Math.min(1, angular));
    const key = linear + "," + angular;
    if (key === lastDrive) return;
    if (send({ type: "drive", linear: linear, angular: angular })) lastDrive = key;
  }

  function decide(action) { if (state.phase === "decide") send({ type: "decide", action: action }); }
  function skill(type) { if (state.phase === "drive") send({ type: type }); }
  function camera(name) { send({ type: "camera", camera: name }); }
  function next() { if (state.overlay && state.overlay.button) send({ type: "next" }); }

  document.addEventListener("keydown", (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    if (DRIVE_KEYS[event.code]) {
      event.preventDefault(); // arrows would scroll the page
      if (state.phase !== "drive") return;
      held.add(event.code);
      sendDrive();
      return;
    }
    if (event.repeat) return;
    const actions = {
      KeyC: () => decide("cleanup"), KeyR: () => decide("rescue"), Digit1: () => camera("overhead"),
      Digit2: () => camera("follow"), KeyG: () => skill("grasp"), KeyP: () => skill("place"),
      KeyF: () => skill("finish"), KeyN: next, Enter: next,
    };
    if (actions[event.code]) { event.preventDefault(); actions[event.code](); }
  });
  document.addEventListener("keyup", (event) => {
    if (DRIVE_KEYS[event.code] && held.delete(event.code)) sendDrive();
  });
  // A key released while the page had no focus never sends keyup: stop rather than drive on.
  window.addEventListener("blur", () => { held.clear(); sendDrive(); });

  $("cleanup").addEventListener("click", () => decide("cleanup"));
  $("rescue").addEventListener("click", () => decide("rescue"));
  $("grasp").addEventListener("click", () => skill("grasp"));
  $("place").addEventListener("click", () => skill("place"));
  $("finish").addEventListener("click", () => skill("finish"));
  $("next").addEventListener("click", next);
  $("cam-overhead").addEventListener("click", () => camera("overhead"));
  $("cam-follow").addEventListener("click", () => camera("follow"));
  window.setInterval(renderCountdown, 500);

  render();
  connect();
}());
