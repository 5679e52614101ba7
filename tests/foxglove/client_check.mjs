#!/usr/bin/env node
// End-to-end check of the server's Foxglove WebSocket endpoint with the protocol's own client
// library (@foxglove/ws-protocol) over the `ws` WebSocket implementation.
//
//   node client_check.mjs <ws-url> <http-base-url> [token]
//   node client_check.mjs ws://127.0.0.1:8765/v1/foxglove http://127.0.0.1:8765
//
// Connects, expects serverInfo, requires the /tf (foxglove.FrameTransforms), /joint_states
// (porthos.JointState), /kinect/rgb and /kinect/depth (foxglove.RawImage: rgb8 and 16UC1 mm,
// base64) channels with JSON payloads and JSON Schemas, subscribes to all, decodes the images,
// checks
// every message's shape and timestamps, and once each channel has delivered MIN_MESSAGES (over
// at least MIN_COLLECT_MS) compares the latest values with GET <http-base-url>/v1/state (the robot must be at rest).
// Then unsubscribes, checks that the messages stop, closes, and prints a one-line summary.
//
// Exit codes: 0 all checks passed; 1 a check failed (or the overall timeout hit); 2 bad usage.

import foxglove from "@foxglove/ws-protocol"; // CommonJS package: named ESM imports fail
import { WebSocket } from "ws";

const { FoxgloveClient } = foxglove;

const TIMEOUT_MS = 20_000; // the whole check
const MIN_MESSAGES = 3; // per channel before comparing with /v1/state
const MIN_COLLECT_MS = 1000; // and at least this long since the first message, for the rates
const POSITION_TOLERANCE_M = 0.02; // /tf world->base_link x,y vs state base.pose.x,y
const JOINT_TOLERANCE_RAD = 0.02; // /joint_states position vs state joints[name].position
const STAMP_TOLERANCE_NS = 1_000_000n; // /tf payload stamp vs binary header timestamp
const QUATERNION_NORM_TOLERANCE = 1e-3;
// Unsubscribing: the server handles a connection's messages in order and queues what it sends in
// order (a subscription's latest value replaces only its own unsent message), so once the first
// message of a subscription made after the unsubscribes has arrived, nothing of the old ones may
// follow. Messages before it were in flight. No wall-clock grace: a loaded machine can delay
// delivery, never reorder it.
const MARKER_TIMEOUT_MS = 5000; // for the new subscription's first message
const UNSUBSCRIBE_QUIET_MS = 300; // then none of the old ones may arrive for this long

const IMAGE_PROPERTIES = ["timestamp", "frame_id", "width", "height", "encoding", "step", "data"];
const KINECT_SIZE = [640, 480]; // px
const DEPTH_RANGE_MM = [500, 4000]; // the Kinect model's range: readings outside it are 0
const MIN_DEPTH_READINGS = 0.2; // of the pixels: the Kinect sees the floor at least

const REQUIRED = {
  "/tf": {
    schemaName: "foxglove.FrameTransforms",
    properties: ["transforms"],
    check: checkTfMessage,
  },
  "/joint_states": {
    schemaName: "porthos.JointState",
    properties: ["timestamp", "name", "position", "velocity", "effort", "target"],
    check: checkJointStateMessage,
  },
  "/kinect/rgb": {
    schemaName: "foxglove.RawImage",
    properties: IMAGE_PROPERTIES,
    check: (msg, headerNs, where) => checkImage(msg, headerNs, where, "rgb8", 3),
  },
  "/kinect/depth": {
    schemaName: "foxglove.RawImage",
    properties: IMAGE_PROPERTIES,
    check: (msg, headerNs, where) => checkImage(msg, headerNs, where, "16UC1", 2),
  },
};
const TOPICS = Object.keys(REQUIRED);

class CheckFailure extends Error {}

function fail(message) {
  throw new CheckFailure(message);
}

function usage(message) {
  if (message) console.error(`client_check: ${message}`);
  console.error("usage: node client_check.mjs <ws-url> <http-base-url> [token]");
  console.error("  e.g. node client_check.mjs ws://127.0.0.1:8765/v1/foxglove http://127.0.0.1:8765");
  process.exit(2);
}

function parseArgs(argv) {
  if (argv.includes("-h") || argv.includes("--help")) usage();
  if (argv.length < 2 || argv.length > 3) usage("expected 2 or 3 arguments");
  const [wsArg, httpArg, token] = argv;
  let wsUrl;
  let httpBase;
  try {
    wsUrl = new URL(wsArg);
  } catch {
    usage(`not a URL: ${wsArg}`);
  }
  if (wsUrl.protocol !== "ws:" && wsUrl.protocol !== "wss:") usage(`not a ws:// or wss:// URL: ${wsArg}`);
  try {
    httpBase = new URL(httpArg);
  } catch {
    usage(`not a URL: ${httpArg}`);
  }
  if (httpBase.protocol !== "http:" && httpBase.protocol !== "https:") {
    usage(`not an http:// or https:// URL: ${httpArg}`);
  }
  if (token !== undefined && token === "") usage("empty token");
  if (token !== undefined) wsUrl.searchParams.set("token", token);
  const stateUrl = new URL(httpBase.href.replace(/\/+$/, "") + "/v1/state");
  return { wsUrl, stateUrl, token };
}

// The URL as printed: never the token.
function redact(url) {
  const copy = new URL(url.href);
  if (copy.searchParams.has("token")) copy.searchParams.set("token", "***");
  return copy.href;
}

const isNumber = (v) => typeof v === "number" && Number.isFinite(v);
const isObject = (v) => typeof v === "object" && v !== null && !Array.isArray(v);
const show = (v) => {
  const s = JSON.stringify(v);
  return s.length > 400 ? `${s.slice(0, 400)}...` : s;
};

// {"sec":S,"nsec":N} -> bigint nanoseconds; `where` names the field in failure messages.
function stampNs(stamp, where) {
  if (!isObject(stamp)) fail(`${where}: expected {"sec":S,"nsec":N}, got ${show(stamp)}`);
  const { sec, nsec } = stamp;
  if (!Number.isInteger(sec) || sec < 0) fail(`${where}.sec: expected an integer >= 0, got ${show(sec)}`);
  if (!Number.isInteger(nsec) || nsec < 0 || nsec >= 1e9) {
    fail(`${where}.nsec: expected an integer in [0, 1e9), got ${show(nsec)}`);
  }
  return BigInt(sec) * 1_000_000_000n + BigInt(nsec);
}

function checkVector(v, keys, where) {
  if (!isObject(v)) fail(`${where}: expected an object with ${keys.join(",")}, got ${show(v)}`);
  for (const k of keys) if (!isNumber(v[k])) fail(`${where}.${k}: expected a finite number, got ${show(v[k])}`);
}

// Returns the payload's stamp (ns), for the monotonicity check; also checks it against the header.
function checkTfMessage(msg, headerNs, where) {
  if (!isObject(msg) || !Array.isArray(msg.transforms)) {
    fail(`${where}: expected {"transforms":[...]}, got ${show(msg)}`);
  }
  if (msg.transforms.length === 0) fail(`${where}: "transforms" is empty`);
  let stamp;
  const children = new Set();
  msg.transforms.forEach((tf, i) => {
    const w = `${where}.transforms[${i}]`;
    if (!isObject(tf)) fail(`${w}: expected an object, got ${show(tf)}`);
    const ns = stampNs(tf.timestamp, `${w}.timestamp`);
    const diff = ns > headerNs ? ns - headerNs : headerNs - ns;
    if (diff > STAMP_TOLERANCE_NS) {
      fail(`${w}.timestamp ${ns} ns differs from the binary header timestamp ${headerNs} ns by ` +
           `${Number(diff) / 1e6} ms (> ${Number(STAMP_TOLERANCE_NS) / 1e6} ms)`);
    }
    if (stamp === undefined) stamp = ns;
    else if (ns !== stamp) fail(`${w}.timestamp ${ns} ns differs from transforms[0]'s ${stamp} ns`);
    for (const k of ["parent_frame_id", "child_frame_id"]) {
      if (typeof tf[k] !== "string" || tf[k] === "") fail(`${w}.${k}: expected a non-empty string, got ${show(tf[k])}`);
    }
    if (tf.parent_frame_id === tf.child_frame_id) fail(`${w}: parent and child are both "${tf.child_frame_id}"`);
    if (children.has(tf.child_frame_id)) fail(`${w}: child_frame_id "${tf.child_frame_id}" appears twice`);
    children.add(tf.child_frame_id);
    checkVector(tf.translation, ["x", "y", "z"], `${w}.translation`);
    checkVector(tf.rotation, ["x", "y", "z", "w"], `${w}.rotation`);
    const r = tf.rotation;
    const norm = Math.hypot(r.x, r.y, r.z, r.w);
    if (Math.abs(norm - 1) > QUATERNION_NORM_TOLERANCE) fail(`${w}.rotation: norm ${norm}, expected 1`);
  });
  const base = msg.transforms.find((tf) => tf.parent_frame_id === "world" && tf.child_frame_id === "base_link");
  if (!base) {
    fail(`${where}: no world->base_link transform; frames: ` +
         msg.transforms.map((tf) => `${tf.parent_frame_id}->${tf.child_frame_id}`).join(", "));
  }
  return stamp;
}

function checkJointStateMessage(msg, _headerNs, where) {
  if (!isObject(msg)) fail(`${where}: expected an object, got ${show(msg)}`);
  const stamp = stampNs(msg.timestamp, `${where}.timestamp`);
  if (!Array.isArray(msg.name) || msg.name.length === 0) fail(`${where}.name: expected a non-empty array, got ${show(msg.name)}`);
  msg.name.forEach((n, i) => {
    if (typeof n !== "string" || n === "") fail(`${where}.name[${i}]: expected a non-empty string, got ${show(n)}`);
  });
  if (new Set(msg.name).size !== msg.name.length) fail(`${where}.name: duplicate names in ${show(msg.name)}`);
  for (const k of ["position", "velocity", "effort", "target"]) {
    const a = msg[k];
    if (!Array.isArray(a)) fail(`${where}.${k}: expected an array, got ${show(a)}`);
    if (a.length !== msg.name.length) fail(`${where}.${k}: ${a.length} values for ${msg.name.length} names`);
    a.forEach((v, i) => {
      if (!isNumber(v)) fail(`${where}.${k}[${i}] (${msg.name[i]}): expected a finite number, got ${show(v)}`);
    });
  }
  return stamp;
}

// A foxglove.RawImage of the Kinect: size, encoding, step, the base64 data's length, and pixels
// that are an image (depth: enough readings in the Kinect's range; colour: not one flat value).
function checkImage(msg, headerNs, where, encoding, bytesPerPixel) {
  if (!isObject(msg)) fail(`${where}: expected an object, got ${show(msg)}`);
  const stamp = stampNs(msg.timestamp, `${where}.timestamp`);
  if (stamp > headerNs + STAMP_TOLERANCE_NS || headerNs > stamp + STAMP_TOLERANCE_NS) {
    fail(`${where}: payload stamp ${stamp} ns differs from the header's ${headerNs} ns`);
  }
  if (msg.frame_id !== "kinect_optical") fail(`${where}.frame_id: ${show(msg.frame_id)}, expected "kinect_optical"`);
  if (msg.width !== KINECT_SIZE[0] || msg.height !== KINECT_SIZE[1]) {
    fail(`${where}: ${msg.width} x ${msg.height} px, expected ${KINECT_SIZE.join(" x ")}`);
  }
  if (msg.encoding !== encoding) fail(`${where}.encoding: ${show(msg.encoding)}, expected "${encoding}"`);
  if (msg.step !== msg.width * bytesPerPixel) fail(`${where}.step: ${msg.step}, expected ${msg.width * bytesPerPixel}`);
  if (typeof msg.data !== "string") fail(`${where}.data: expected a base64 string`);
  const bytes = Buffer.from(msg.data, "base64");
  if (bytes.length !== msg.height * msg.step) fail(`${where}.data: ${bytes.length} bytes, expected ${msg.height * msg.step}`);
  if (encoding === "16UC1") {
    let readings = 0;
    for (let k = 0; k < bytes.length; k += 2) {
      const mm = bytes.readUInt16LE(k);
      if (mm !== 0 && (mm < DEPTH_RANGE_MM[0] || mm > DEPTH_RANGE_MM[1])) fail(`${where}: a depth of ${mm} mm`);
      if (mm !== 0) readings++;
    }
    if (readings < MIN_DEPTH_READINGS * msg.width * msg.height) fail(`${where}: only ${readings} depth readings`);
  } else if (bytes.every((b) => b === bytes[0])) {
    fail(`${where}: every byte of the colour image is ${bytes[0]}`);
  }
  return stamp;
}

function checkChannel(channel) {
  const req = REQUIRED[channel.topic];
  const where = `channel ${channel.id} "${channel.topic}"`;
  if (channel.encoding !== "json") fail(`${where}: encoding ${show(channel.encoding)}, expected "json"`);
  if (channel.schemaName !== req.schemaName) fail(`${where}: schemaName ${show(channel.schemaName)}, expected "${req.schemaName}"`);
  if (channel.schemaEncoding !== "jsonschema") {
    fail(`${where}: schemaEncoding ${show(channel.schemaEncoding)}, expected "jsonschema"`);
  }
  if (typeof channel.schema !== "string") fail(`${where}: schema is ${show(channel.schema)}, expected a string`);
  let schema;
  try {
    schema = JSON.parse(channel.schema);
  } catch (e) {
    fail(`${where}: schema is not JSON (${e.message}): ${show(channel.schema)}`);
  }
  if (!isObject(schema)) fail(`${where}: schema is not a JSON object: ${show(channel.schema)}`);
  if (schema.type !== "object") fail(`${where}: schema "type" is ${show(schema.type)}, expected "object"`);
  if (!isObject(schema.properties)) fail(`${where}: schema has no "properties" object: ${show(channel.schema)}`);
  const missing = req.properties.filter((p) => !(p in schema.properties));
  if (missing.length) fail(`${where}: schema "properties" lacks ${missing.join(", ")}: ${show(Object.keys(schema.properties))}`);
}

async function fetchState(stateUrl, token) {
  const headers = { Accept: "application/json" };
  if (token !== undefined) headers.Authorization = `Bearer ${token}`;
  let res;
  try {
    res = await fetch(stateUrl, { headers, signal: AbortSignal.timeout(5000) });
  } catch (e) {
    fail(`GET ${stateUrl}: ${e.cause?.message ?? e.message}`);
  }
  const body = await res.text();
  if (res.status !== 200) fail(`GET ${stateUrl}: HTTP ${res.status}: ${body.slice(0, 300)}`);
  try {
    return JSON.parse(body);
  } catch (e) {
    fail(`GET ${stateUrl}: not JSON (${e.message}): ${body.slice(0, 300)}`);
  }
}

function compareWithState(state, latest) {
  const pose = state?.base?.pose;
  if (!isObject(pose) || !isNumber(pose.x) || !isNumber(pose.y)) fail(`/v1/state: no numeric base.pose.x/y: ${show(state?.base)}`);
  const base = latest["/tf"].payload.transforms.find((tf) => tf.parent_frame_id === "world" && tf.child_frame_id === "base_link");
  const dx = base.translation.x - pose.x;
  const dy = base.translation.y - pose.y;
  if (Math.abs(dx) > POSITION_TOLERANCE_M || Math.abs(dy) > POSITION_TOLERANCE_M) {
    fail(`/tf world->base_link translation (${base.translation.x}, ${base.translation.y}) differs from ` +
         `/v1/state base.pose (${pose.x}, ${pose.y}) by (${dx}, ${dy}) m (> ${POSITION_TOLERANCE_M} m)`);
  }

  const joints = state.joints;
  if (!isObject(joints) || Object.keys(joints).length === 0) fail(`/v1/state: no "joints" object: ${show(joints)}`);
  const js = latest["/joint_states"].payload;
  const index = new Map(js.name.map((n, i) => [n, i]));
  const missing = Object.keys(joints).filter((n) => !index.has(n));
  if (missing.length) fail(`/joint_states lacks joints of /v1/state: ${missing.join(", ")} (it has ${js.name.join(", ")})`);
  let worst = 0;
  for (const [name, j] of Object.entries(joints)) {
    if (!isNumber(j?.position)) fail(`/v1/state joints.${name}.position: not a number: ${show(j)}`);
    const pos = js.position[index.get(name)];
    const d = pos - j.position;
    if (Math.abs(d) > JOINT_TOLERANCE_RAD) {
      fail(`/joint_states ${name} position ${pos} differs from /v1/state joints.${name}.position ${j.position} ` +
           `by ${d} rad (> ${JOINT_TOLERANCE_RAD} rad)`);
    }
    worst = Math.max(worst, Math.abs(d));
  }
  const extra = js.name.filter((n) => !(n in joints));
  return {
    dxy: Math.hypot(dx, dy),
    worst,
    compared: Object.keys(joints).length,
    extra,
  };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function main() {
  const { wsUrl, stateUrl, token } = parseArgs(process.argv.slice(2));
  const started = Date.now();

  // The first failure anywhere (a handler, the timeout, the server closing) rejects `failed`;
  // every wait below races with it.
  let failWith;
  const failed = new Promise((_, reject) => {
    failWith = reject;
  });
  failed.catch(() => {});
  const until = (p) => Promise.race([p, failed]);
  const guard = (fn) => (...args) => {
    try {
      fn(...args);
    } catch (e) {
      failWith(e);
    }
  };
  let markReady;
  const ready = new Promise((resolve) => {
    markReady = resolve;
  });

  console.log(`connecting to ${redact(wsUrl)}`);
  const ws = new WebSocket(wsUrl, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });

  let serverInfo;
  const channels = new Map(); // topic -> advertised channel
  const advertisedOther = []; // topics we do not check
  const subs = new Map(); // subscription id -> per-subscription record
  let opened = false;
  let isReady = false;
  let closing = false;
  let markerId; // the subscription made after the unsubscribes
  let markerSeen = false;
  let markerArrived;

  // What we are waiting for, for the timeout and close messages.
  let step = () => {
    if (!opened) return "connecting (WebSocket handshake)";
    if (!serverInfo) return "waiting for serverInfo";
    const missing = TOPICS.filter((t) => !channels.has(t));
    if (missing.length) {
      const have = [...channels.keys(), ...advertisedOther].join(", ") || "none";
      return `waiting for channels ${missing.join(", ")} to be advertised (advertised: ${have})`;
    }
    const counts = [...subs.values()].map((s) => `${s.topic} ${s.count}`).join(", ");
    return `waiting for ${MIN_MESSAGES} messages per channel over ${MIN_COLLECT_MS / 1000} s (received: ${counts})`;
  };
  const timer = setTimeout(() => failWith(new CheckFailure(`timed out after ${TIMEOUT_MS / 1000} s while ${step()}`)),
                           TIMEOUT_MS);

  client.on("open", guard(() => {
    opened = true;
    if (ws.protocol !== FoxgloveClient.SUPPORTED_SUBPROTOCOL) {
      fail(`server chose subprotocol ${show(ws.protocol)}, expected "${FoxgloveClient.SUPPORTED_SUBPROTOCOL}"`);
    }
    console.log(`connected, subprotocol ${ws.protocol}`);
  }));

  client.on("error", (err) => {
    if (closing) return;
    failWith(new CheckFailure(`WebSocket/protocol error while ${step()}: ${err?.message ?? err}`));
  });

  client.on("close", (event) => {
    if (closing) return;
    failWith(new CheckFailure(`connection closed by the server while ${step()} ` +
                              `(code ${event?.code}${event?.reason ? `, reason "${event.reason}"` : ""})`));
  });

  client.on("serverInfo", guard((info) => {
    if (serverInfo) fail(`second serverInfo: ${show(info)}`);
    if (channels.size || advertisedOther.length) fail("advertise arrived before serverInfo");
    if (typeof info.name !== "string" || !Array.isArray(info.capabilities)) fail(`malformed serverInfo: ${show(info)}`);
    serverInfo = info;
    console.log(`serverInfo: name "${info.name}", capabilities [${info.capabilities.join(", ")}]` +
                (info.supportedEncodings ? `, supportedEncodings [${info.supportedEncodings.join(", ")}]` : "") +
                (info.sessionId ? `, sessionId ${info.sessionId}` : ""));
  }));

  client.on("status", (msg) => {
    console.log(`server status (level ${msg.level}): ${msg.message}`);
  });

  client.on("advertise", guard((list) => {
    if (!serverInfo) fail("advertise arrived before serverInfo");
    if (!Array.isArray(list)) fail(`advertise without a channels array: ${show(list)}`);
    for (const channel of list) {
      if (!isObject(channel) || !Number.isInteger(channel.id) || typeof channel.topic !== "string") {
        fail(`malformed advertised channel: ${show(channel)}`);
      }
      if (!(channel.topic in REQUIRED)) {
        advertisedOther.push(channel.topic);
        console.log(`advertised (not checked): ${channel.topic} [${channel.schemaName}, ${channel.encoding}]`);
        continue;
      }
      if (channels.has(channel.topic)) fail(`topic ${channel.topic} advertised twice: ${show(channel)}`);
      checkChannel(channel);
      channels.set(channel.topic, channel);
      const subId = client.subscribe(channel.id);
      subs.set(subId, {
        topic: channel.topic,
        count: 0,
        headerNs: undefined, // latest message's
        payloadNs: undefined,
        payload: undefined,
        firstArrival: undefined,
        lastArrival: undefined,
      });
      console.log(`advertised: ${channel.topic} (channel ${channel.id}) [${channel.schemaName}, ${channel.encoding}, ` +
                  `${channel.schemaEncoding}], subscribed as ${subId}`);
    }
  }));

  client.on("unadvertise", guard((ids) => {
    for (const ch of channels.values()) {
      if (ids.includes(ch.id) && !closing) fail(`server unadvertised ${ch.topic} (channel ${ch.id}) during the check`);
    }
  }));

  const decoder = new TextDecoder("utf-8", { fatal: true });
  client.on("message", guard(({ subscriptionId, timestamp, data }) => {
    const now = performance.now();
    if (markerId !== undefined && subscriptionId === markerId) {
      markerSeen = true;
      markerArrived();
      return;
    }
    const sub = subs.get(subscriptionId);
    if (!sub) fail(`message for unknown subscription id ${subscriptionId} (ours: ${[...subs.keys()].join(", ")})`);
    if (markerSeen) {
      fail(`${sub.topic}: a message of subscription ${subscriptionId} after the first message of ` +
           `subscription ${markerId}, made after unsubscribing it`);
    }
    const where = `${sub.topic} message #${sub.count + 1}`;
    if (typeof timestamp !== "bigint") fail(`${where}: header timestamp is not a bigint: ${timestamp}`);
    let payload;
    let text;
    try {
      text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      payload = JSON.parse(text);
    } catch (e) {
      fail(`${where}: payload is not UTF-8 JSON (${e.message}): ${show(text ?? "<invalid UTF-8>")}`);
    }
    const payloadNs = REQUIRED[sub.topic].check(payload, timestamp, where);
    if (sub.headerNs !== undefined && timestamp < sub.headerNs) {
      fail(`${where}: header timestamp ${timestamp} ns is before the previous message's ${sub.headerNs} ns`);
    }
    if (sub.payloadNs !== undefined && payloadNs < sub.payloadNs) {
      fail(`${where}: payload timestamp ${payloadNs} ns is before the previous message's ${sub.payloadNs} ns`);
    }
    if (sub.count === 0) console.log(`first ${sub.topic} message (header ${timestamp} ns): ${show(payload)}`);
    sub.count++;
    sub.headerNs = timestamp;
    sub.payloadNs = payloadNs;
    sub.payload = payload;
    sub.firstArrival ??= now;
    sub.lastArrival = now;

    if (!isReady && subs.size === TOPICS.length &&
        [...subs.values()].every((s) => s.count >= MIN_MESSAGES && now - s.firstArrival >= MIN_COLLECT_MS)) {
      isReady = true;
      markReady();
    }
  }));

  try {
    await until(ready); // serverInfo, both channels, MIN_MESSAGES on each

    // The latest messages, as they were when the state was asked for.
    const latest = {};
    for (const s of subs.values()) latest[s.topic] = { payload: s.payload, headerNs: s.headerNs };

    step = () => `fetching ${stateUrl}`;
    const state = await until(fetchState(stateUrl, token));
    const cmp = compareWithState(state, latest);
    console.log(`/v1/state agrees: base x,y within ${cmp.dxy.toExponential(2)} m, ` +
                `${cmp.compared} joints within ${cmp.worst.toExponential(2)} rad` +
                (cmp.extra.length ? ` (not in /v1/state, not compared: ${cmp.extra.join(", ")})` : "") +
                (isNumber(state.sim_time) ? `; state sim_time ${state.sim_time} s, latest /tf stamp ` +
                 `${Number(latest["/tf"].headerNs) / 1e9} s` : ""));

    // Rates over all messages received until now (the first to the last arrival).
    const summary = [...subs.values()].map((s) => {
      const span = (s.lastArrival - s.firstArrival) / 1000;
      const hz = s.count > 1 && span > 0 ? (s.count - 1) / span : 0;
      return `${s.topic} ${s.count} msgs ${hz.toFixed(1)} Hz`;
    });

    step = () => "unsubscribing: waiting for the first message of a new subscription";
    for (const id of subs.keys()) client.unsubscribe(id);
    const marker = new Promise((resolve) => { markerArrived = resolve; });
    markerId = client.subscribe(channels.get("/joint_states").id);
    await until(Promise.race([marker, sleep(MARKER_TIMEOUT_MS).then(() => {
      throw new CheckFailure(`no message of the new /joint_states subscription within ${MARKER_TIMEOUT_MS} ms`);
    })]));
    step = () => "unsubscribed: checking that the old subscriptions stay quiet";
    await until(sleep(UNSUBSCRIBE_QUIET_MS)); // a late message fails

    step = () => "closing";
    closing = true;
    const closed = new Promise((resolve) => client.on("close", resolve));
    client.close();
    await until(Promise.race([closed, sleep(2000)]));
    clearTimeout(timer);

    console.log(`foxglove client check passed in ${((Date.now() - started) / 1000).toFixed(1)} s: ${summary.join(", ")}`);
    process.exit(0);
  } catch (e) {
    clearTimeout(timer);
    closing = true;
    try {
      ws.terminate();
    } catch {
      // already gone
    }
    if (e instanceof CheckFailure) console.error(`FAIL: ${e.message}`);
    else console.error(`FAIL: unexpected error: ${e?.stack ?? e}`);
    process.exit(1);
  }
}

main();
