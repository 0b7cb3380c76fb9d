// The teach page: sliders and fields send what the user does to the server; the server (Python) computes
// every number and every pose and answers with a state, which this script only displays. It computes no
// kinematics. Messages: see kinematics/viewer/teach_session.py.
"use strict";
(function () {
  const config = JSON.parse(document.getElementById("teach-config").textContent);
  const viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  window.viewer = viewer; // for the browser console (and the tests)

  const $ = (selector) => document.querySelector(selector);
  const sliders = Array.from(document.querySelectorAll("input[type=range][data-joint]"));
  const boxes = Array.from(document.querySelectorAll("input[data-joint-box]"));
  const outputs = Array.from(document.querySelectorAll("output[data-joint-value]"));
  const ikFields = Array.from(document.querySelectorAll(".ik-field"));
  const status = $("#status");
  const notice = $("#notice");

  let q = config.joints.map((joint) => joint.value);
  let state = null;
  let seq = 0;
  let awaiting = 0; // the seq of the set_q in flight (one at a time), 0 when none
  let dirty = false; // sliders moved while a set_q was in flight
  const sentAt = new Map();

  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws?token=${encodeURIComponent(config.token)}`;
  const socket = new WebSocket(url);
  socket.binaryType = "arraybuffer";

  function send(message) {
    if (socket.readyState !== WebSocket.OPEN) return 0;
    seq += 1;
    message.seq = seq;
    sentAt.set(seq, performance.now());
    socket.send(JSON.stringify(message));
    return seq;
  }

  function sendQ() {
    dirty = false;
    awaiting = send({ type: "set_q", q: q.slice() });
  }

  // -- display ---------------------------------------------------------------------------------
  const fixed = (x, digits) => (Math.abs(x) < 0.5 * Math.pow(10, -digits) ? 0 : x).toFixed(digits);
  const vector = (values, digits) => values.map((x) => fixed(x, digits)).join(" ");
  const degrees = (x) => (x * 180) / Math.PI;

  function showJoint(i, value, fromServer) {
    const slider = sliders[i];
    const unit = slider.dataset.unit;
    outputs[i].textContent = unit === "rad" ? `${fixed(value, 4)} rad  ${fixed(degrees(value), 2)}°` : `${fixed(value, 4)} m`;
    if (fromServer) {
      slider.value = String(value);
      if (document.activeElement !== boxes[i]) boxes[i].value = fixed(value, 6);
    }
  }

  function showNotice(text, level) {
    notice.textContent = text || "";
    notice.dataset.level = text ? level || "info" : "";
  }

  function applyTransforms(transforms) {
    for (const [path, matrix] of Object.entries(transforms)) {
      viewer.set_transform(path.split("/").filter((key) => key.length > 0), matrix);
    }
    viewer.set_dirty();
  }

  function applyState(message) {
    state = message;
    const own = message.seq !== null && message.seq !== undefined && message.seq === awaiting;
    if (own) awaiting = 0;
    const keepSliders = awaiting !== 0 || dirty; // the user is still moving them: do not jump back
    message.ranges.forEach(([lo, hi], i) => {
      if (Number(sliders[i].min) !== lo) sliders[i].min = String(lo);
      if (Number(sliders[i].max) !== hi) sliders[i].max = String(hi);
    });
    if (!keepSliders) q = message.q.slice();
    message.q.forEach((value, i) => showJoint(i, keepSliders ? q[i] : value, !keepSliders));
    applyTransforms(message.transforms);
    for (const { path, color } of message.paint || []) {
      viewer.set_property(path.split("/").filter((key) => key.length > 0), "color", color);
    }
    if (message.collisions) {
      $("#collisions").textContent = message.collisions.length ? message.collisions.join(", ") : "none";
      $("#collisions").dataset.colliding = String(message.collisions.length > 0);
    }

    $("#ee-position").textContent = vector(message.position, 6);
    $("#ee-quaternion").textContent = `[${vector(message.quaternion, 6)}]`;
    const rpy = message.rpy;
    $("#ee-rpy").textContent = `${vector(rpy, 4)} rad   (${vector(rpy.map(degrees), 2)}°)` +
      (message.gimbal_lock ? "  gimbal lock: roll and yaw combined" : "");
    $("#ee-transform").textContent = message.transform
      .map((row) => row.map((x) => fixed(x, 4).padStart(8)).join(" ")).join("\n");
    $("#manipulability").textContent = message.manipulability.toExponential(4);
    $("#sigma-min").textContent = message.jacobian_columns === 0 ? "no joint moves this frame"
      : `${message.sigma_min.toExponential(4)}  (${message.jacobian_columns} joints move this frame)`;
    $("#singularity").hidden = !message.singular;
    $("#frame").value = message.frame;
    $("#jacobian-rows").value = message.rows;
    if (document.activeElement !== $("#q-text")) $("#q-text").value = vector(message.q, 6);

    if (message.target) {
      viewer.set_transform(["meshcat", "frames", "target"], message.target.transform);
      viewer.set_property(["meshcat", "frames", "target", "triad"], "visible", !message.target.position_only);
    }
    if (message.ik) {
      const result = $("#ik-result");
      result.textContent = `${message.ik.message} (${message.ik.iterations} iterations)`;
      result.dataset.success = String(message.ik.success);
    }
    if (message.seq !== null && message.seq !== undefined && sentAt.has(message.seq)) {
      const elapsed = performance.now() - sentAt.get(message.seq);
      sentAt.delete(message.seq);
      status.textContent = `connected · ${elapsed.toFixed(0)} ms`;
    }
    if (message.seq !== null || message.notice) showNotice(message.notice, message.level);
    document.body.dataset.ready = "true";
    document.body.dataset.states = String(Number(document.body.dataset.states || 0) + 1); // states shown so far
    if (own && dirty) sendQ();
  }

  socket.onopen = () => {
    status.textContent = "connected";
    status.dataset.state = "connected";
  };
  socket.onclose = () => {
    status.textContent = "disconnected (the server has stopped)";
    status.dataset.state = "closed";
    document.body.dataset.closed = "true";
  };
  socket.onmessage = (event) => {
    if (typeof event.data !== "string") {
      viewer.handle_command_bytearray(new Uint8Array(event.data)); // the scene, as meshcat's commands
      return;
    }
    const message = JSON.parse(event.data);
    if (message.type === "state") applyState(message);
    else if (message.type === "pong" && pings.has(message.seq)) { sentAt.delete(message.seq); pings.get(message.seq)(); }
    else if (message.type === "error") showNotice(message.notice, "error");
  };

  // teach.ping(): the round trip [ms] of a message the server answers without computing anything (a baseline)
  const pings = new Map();
  window.teach = {
    ping() {
      return new Promise((resolve) => {
        const start = performance.now();
        const id = send({ type: "ping" });
        pings.set(id, () => { pings.delete(id); resolve(performance.now() - start); });
      });
    },
  };

  // -- input -----------------------------------------------------------------------------------
  sliders.forEach((slider, i) => {
    slider.addEventListener("input", () => {
      const value = Number(slider.value);
      q[i] = value;
      showJoint(i, value, false);
      boxes[i].value = fixed(value, 6);
      if (awaiting) dirty = true;
      else sendQ();
    });
  });
  boxes.forEach((box, i) => {
    box.addEventListener("change", () => {
      if (box.value.trim() === "") box.value = fixed(q[i], 6); // emptied: keep the value
      else send({ type: "set_joint", joint: sliders[i].dataset.joint, value: box.value });
    });
  });
  $("#q-set").addEventListener("click", () => send({ type: "set_q_text", text: $("#q-text").value }));
  $("#q-copy").addEventListener("click", () => {
    const text = $("#q-text").value;
    if (navigator.clipboard) navigator.clipboard.writeText(text).then(() => showNotice("q copied", "info"));
    else { $("#q-text").select(); document.execCommand("copy"); }
  });
  $("#frame").addEventListener("change", () => send({ type: "frame", frame: $("#frame").value }));
  $("#jacobian-rows").addEventListener("change", () => send({ type: "rows", rows: $("#jacobian-rows").value }));

  function field(axis) { return $(`#ik-${axis}`); }

  function solve() {
    const position = ["x", "y", "z"].map((axis) => field(axis).value);
    const rpy = $("#ik-position-only").checked ? null : ["roll", "pitch", "yaw"].map((axis) => field(axis).value);
    showTriad("target", true);
    send({ type: "ik", position, rpy });
  }

  function fromPose() {
    if (!state) return;
    state.position.forEach((x, k) => { field(["x", "y", "z"][k]).value = fixed(x, 4); });
    state.rpy.forEach((x, k) => { field(["roll", "pitch", "yaw"][k]).value = fixed(x, 4); });
  }

  $("#ik-from-pose").addEventListener("click", fromPose);
  $("#ik-solve").addEventListener("click", solve);
  ikFields.forEach((input) => input.addEventListener("keydown", (event) => { if (event.key === "Enter") solve(); }));
  document.querySelectorAll("button.nudge").forEach((button) => {
    button.addEventListener("click", () => {
      const axis = button.dataset.nudge;
      const step = ["x", "y", "z"].includes(axis) ? config.nudge.length : config.nudge.angle;
      const value = Number(field(axis).value);
      if (!Number.isFinite(value)) { solve(); return; } // the server says what is wrong with it
      field(axis).value = fixed(value + Number(button.dataset.sign) * step, 4);
      solve();
    });
  });

  function showTriad(name, visible) {
    const box = document.querySelector(`input[data-triad=${name}]`);
    box.checked = visible;
    viewer.set_property(["meshcat", "frames", name], "visible", visible);
    viewer.set_dirty();
  }
  document.querySelectorAll("input[data-triad]").forEach((box) => {
    box.addEventListener("change", () => showTriad(box.dataset.triad, box.checked));
  });

  let firstState = true;
  const fill = () => { if (firstState && state) { firstState = false; fromPose(); } };
  socket.addEventListener("message", fill);
})();
