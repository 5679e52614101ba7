// The live page's logic: one WebSocket for state and job events, fetch() for actions.

const token = new URLSearchParams(location.hash.slice(1)).get("token");
const headers = token ? { Authorization: `Bearer ${token}` } : {};
const ARM = ["shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll",
             "wrist_yaw", "wrist_pitch"];
const READY = { shoulder_pitch: 0.4, elbow_pitch: 0.9, wrist_pitch: 0.6 };
const COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"];
const HISTORY_S = 10;

const $ = (id) => document.getElementById(id);
const history = [];  // {t, pose, joints}
const jobs = new Map();  // id -> summary
let basePath = [];  // [{x, y}] of the last base plan
let lastPlan = null;
let running = null;

async function call(method, path, body) {
  const response = await fetch(path, {
    method,
    headers: body === undefined ? headers : { ...headers, "Content-Type": "application/json" },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const data = await response.json().catch(() => null);
  if (!response.ok) {
    $("message").textContent = `${method} ${path}: ${response.status} ${data?.error?.message ?? ""}`;
    throw new Error(data?.error?.code ?? String(response.status));
  }
  $("message").textContent = "";
  return data;
}

function connect() {
  const url = new URL("/v1/stream", location.href);
  url.protocol = url.protocol === "https:" ? "wss:" : "ws:";
  url.search = `?topics=state,jobs&rate=20${token ? `&token=${encodeURIComponent(token)}` : ""}`;
  const ws = new WebSocket(url);
  ws.onopen = () => { $("status").textContent = "live"; };
  ws.onclose = () => { $("status").textContent = "disconnected; retrying"; setTimeout(connect, 1000); };
  ws.onmessage = (event) => {
    const message = JSON.parse(event.data);
    if (message.topic === "state") onState(message.data);
    else if (message.topic === "jobs") onJob(message.data);
  };
}

function onState(state) {
  history.push({ t: state.sim_time, pose: state.base.pose, joints: state.joints });
  while (history.length && history[0].t < state.sim_time - HISTORY_S) history.shift();
  $("clock").textContent = `sim ${state.sim_time.toFixed(2)} s, rtf ${state.real_time_factor.toFixed(2)}` +
                           (state.paused ? ", paused" : "");
  document.body.dataset.simTime = state.sim_time;  // for tests
  drawMap();
  drawJoints();
}

async function onJob(event) {
  const job = event.job;
  jobs.set(job.id, job);
  const finished = ["succeeded", "failed", "canceled"].includes(job.status);
  if (job.status === "running") running = job.id;
  if (finished && running === job.id) running = null;
  if (job.kind === "plan" && job.status === "succeeded") {
    lastPlan = job.id;
    const full = await call("GET", `/v1/jobs/${job.id}`);
    if (full.group === "base") basePath = full.result?.path ?? [];
  }
  $("execute").disabled = !lastPlan;
  $("cancel").disabled = !running;
  drawJobs();
}

function drawJobs() {
  const rows = [...jobs.values()].slice(-12).reverse().map((j) => {
    const progress = j.progress?.fraction !== undefined ? ` ${(100 * j.progress.fraction).toFixed(0)} %` : "";
    return `<div class="${j.status}" data-job="${j.id}" data-status="${j.status}">${j.id} ${j.kind}` +
           ` ${j.group}: ${j.status}${progress}${j.error ? " - " + j.error : ""}</div>`;
  });
  $("jobs").innerHTML = rows.join("");
}

function drawMap() {
  const canvas = $("map");
  const g = canvas.getContext("2d");
  const scale = 60;  // px per m
  const last = history[history.length - 1];
  const cx = last ? last.pose.x : 0, cy = last ? last.pose.y : 0;
  const X = (x) => canvas.width / 2 + (x - cx) * scale;
  const Y = (y) => canvas.height / 2 - (y - cy) * scale;
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.strokeStyle = "#e4e4e4";
  for (let k = Math.floor(cx - 4); k <= cx + 4; k++) { g.beginPath(); g.moveTo(X(k), 0); g.lineTo(X(k), canvas.height); g.stroke(); }
  for (let k = Math.floor(cy - 4); k <= cy + 4; k++) { g.beginPath(); g.moveTo(0, Y(k)); g.lineTo(canvas.width, Y(k)); g.stroke(); }
  if (basePath.length) {
    g.strokeStyle = "#1565c0"; g.lineWidth = 2; g.beginPath();
    basePath.forEach((p, k) => (k ? g.lineTo(X(p.x), Y(p.y)) : g.moveTo(X(p.x), Y(p.y))));
    g.stroke();
  }
  g.strokeStyle = "#999"; g.lineWidth = 1; g.beginPath();
  history.forEach((h, k) => (k ? g.lineTo(X(h.pose.x), Y(h.pose.y)) : g.moveTo(X(h.pose.x), Y(h.pose.y))));
  g.stroke();
  if (!last) return;
  g.save();
  g.translate(X(cx), Y(cy));
  g.rotate(-last.pose.theta);
  g.fillStyle = "#c62828";
  g.fillRect(-0.27 * scale, -0.25 * scale, 0.54 * scale, 0.5 * scale);  // the P3-AT's footprint
  g.fillStyle = "#fff";
  g.beginPath(); g.moveTo(0.22 * scale, 0); g.lineTo(0.05 * scale, 0.1 * scale); g.lineTo(0.05 * scale, -0.1 * scale); g.fill();
  g.restore();
}

function drawJoints() {
  const canvas = $("joints");
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  if (history.length < 2) return;
  const t1 = history[history.length - 1].t, t0 = t1 - HISTORY_S;
  const X = (t) => ((t - t0) / HISTORY_S) * (canvas.width - 90);
  const Y = (q) => canvas.height / 2 - (q / 1.6) * (canvas.height / 2 - 10);
  g.strokeStyle = "#ddd"; g.beginPath(); g.moveTo(0, Y(0)); g.lineTo(canvas.width - 90, Y(0)); g.stroke();
  ARM.forEach((name, k) => {
    g.strokeStyle = COLORS[k];
    for (const [field, dash] of [["position", []], ["target", [4, 4]]]) {
      g.setLineDash(dash); g.beginPath();
      history.forEach((h, i) => {
        const q = h.joints[name]?.[field] ?? 0;
        i ? g.lineTo(X(h.t), Y(q)) : g.moveTo(X(h.t), Y(q));
      });
      g.stroke();
    }
    g.setLineDash([]);
    g.fillStyle = COLORS[k];
    g.fillText(name, canvas.width - 85, 14 + 14 * k);
  });
}

// The server's grey preview of the Kinect depth (near dark, 4 m white, no reading black).
async function refreshDepth() {
  try {
    const response = await fetch("/v1/render?camera=kinect&kind=depth&colormap=gray&width=320&height=240", { headers });
    if (response.ok) {
      const image = await createImageBitmap(await response.blob());
      $("depth").getContext("2d").drawImage(image, 0, 0, 320, 240);
    }
  } finally {
    setTimeout(refreshDepth, 1000);
  }
}

function on(id, action) {
  $(id).addEventListener("click", () => action().catch((error) => console.warn(error)));
}

on("drive-forward", () => call("POST", "/v1/base/velocity", { v: 0.3, omega: 0, duration: 2 }));
on("turn-left", () => call("POST", "/v1/base/velocity", { v: 0, omega: 0.5, duration: 2 }));
on("stop", () => call("POST", "/v1/base/velocity", { v: 0, omega: 0 }));
on("arm-ready", () => call("POST", "/v1/arm/joints", { positions: READY }));
on("arm-home", () => call("POST", "/v1/arm/joints", { positions: Object.fromEntries(ARM.map((j) => [j, 0])) }));
on("plan", () => call("POST", "/v1/plan", { goal: { joints: READY } }));
on("execute", () => call("POST", "/v1/execute", { plan: lastPlan }));
on("cancel", () => call("DELETE", `/v1/jobs/${running}`));
on("reset", () => call("POST", "/v1/sim/reset"));

connect();
refreshDepth();
