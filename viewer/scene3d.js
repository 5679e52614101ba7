// The live page's 3-D view: the robot, the scene objects, the latest plan's path and the OctoMap's
// occupied voxels, drawn with three.js from the server's own Foxglove channels (/tf, /scene,
// /octomap on GET /v1/foxglove): the same messages Foxglove or Lichtblick would show.
// World frame z up; drag to orbit, wheel to zoom.
import * as THREE from "three";
import { OrbitControls } from "./vendor/OrbitControls.js";

const TOPICS = ["/tf", "/scene", "/octomap"];
const token = new URLSearchParams(location.hash.slice(1)).get("token");
const canvas = document.getElementById("view3d");
const status = document.getElementById("view3d-status");

const transforms = new Map();  // child frame -> {parent, position: Vector3, rotation: Quaternion}
const entities = new Map();    // entity id -> {topic, frame, group}
let frames = 0;

function webglRenderer() {
  try {
    return new THREE.WebGLRenderer({ canvas, antialias: true });
  } catch (error) {
    status.textContent = `3-D view unavailable: ${error.message ?? error}`;
    return null;
  }
}

const renderer = webglRenderer();
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf2f4f7);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(3, -2, 5);
scene.add(sun);
const grid = new THREE.GridHelper(20, 20, 0xb0b0b0, 0xd8d8d8);
grid.rotation.x = Math.PI / 2;  // three's grid lies in x-z; ours in x-y
scene.add(grid);
const camera = new THREE.PerspectiveCamera(50, canvas.width / canvas.height, 0.05, 100);
camera.up.set(0, 0, 1);
camera.position.set(-1.6, -2.2, 1.8);
const controls = renderer ? new OrbitControls(camera, canvas) : null;
controls?.target.set(0.3, 0, 0.4);
controls?.update();

const color = (c) => new THREE.Color(c.r, c.g, c.b);
const material = (c) =>
  new THREE.MeshStandardMaterial({ color: color(c), transparent: c.a < 1, opacity: c.a, roughness: 0.8 });
const place = (object, pose) => {
  object.position.set(pose.position.x, pose.position.y, pose.position.z);
  const q = pose.orientation;
  object.quaternion.set(q.x, q.y, q.z, q.w);
  return object;
};

// A frame's pose in the world, walking /tf up to "world".
function worldMatrix(frame, depth = 0) {
  const matrix = new THREE.Matrix4();
  if (frame === "world" || depth > 64) return matrix;
  const t = transforms.get(frame);
  if (!t) return null;
  const parent = worldMatrix(t.parent, depth + 1);
  if (!parent) return null;
  return matrix.compose(t.position, t.rotation, new THREE.Vector3(1, 1, 1)).premultiply(parent);
}

function onTf(message) {
  for (const t of message.transforms) {
    const p = t.translation, q = t.rotation;
    transforms.set(t.child_frame_id, {
      parent: t.parent_frame_id,
      position: new THREE.Vector3(p.x, p.y, p.z),
      rotation: new THREE.Quaternion(q.x, q.y, q.z, q.w),
    });
  }
}

// The OctoMap's voxels share one instanced mesh (thousands of cubes, one draw call).
function voxels(cubes) {
  const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(1, 1, 1), material(cubes[0].color), cubes.length);
  const m = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3(), s = new THREE.Vector3();
  cubes.forEach((c, k) => {
    p.set(c.pose.position.x, c.pose.position.y, c.pose.position.z);
    s.set(c.size.x, c.size.y, c.size.z);
    mesh.setMatrixAt(k, m.compose(p, q, s));
  });
  return mesh;
}

function entityGroup(entity) {
  const group = new THREE.Group();
  if (entity.id === "octomap") {
    if (entity.cubes.length) group.add(voxels(entity.cubes));
    return group;
  }
  for (const c of entity.cubes) {
    group.add(place(new THREE.Mesh(new THREE.BoxGeometry(c.size.x, c.size.y, c.size.z), material(c.color)), c.pose));
  }
  for (const s of entity.spheres) {
    const mesh = place(new THREE.Mesh(new THREE.SphereGeometry(0.5, 24, 16), material(s.color)), s.pose);
    mesh.scale.set(s.size.x, s.size.y, s.size.z);
    group.add(mesh);
  }
  for (const c of entity.cylinders) {
    // Foxglove's cylinders stand along z, three's along y.
    const geometry = new THREE.CylinderGeometry(0.5 * c.top_scale, 0.5 * c.bottom_scale, 1, 24).rotateX(Math.PI / 2);
    const mesh = place(new THREE.Mesh(geometry, material(c.color)), c.pose);
    mesh.scale.set(c.size.x, c.size.y, c.size.z);
    group.add(mesh);
  }
  for (const l of entity.lines) {
    const points = l.points.map((p) => new THREE.Vector3(p.x, p.y, p.z));
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
                                new THREE.LineBasicMaterial({ color: color(l.color) }));
    group.add(place(line, l.pose));
  }
  return group;
}

function dispose(group) {
  group.traverse((o) => { o.geometry?.dispose(); o.material?.dispose(); });
  scene.remove(group);
}

// Each /scene message is the whole scene (and each /octomap message the whole map): an entity it
// no longer has (an object removed, a scene reset) is dropped.
function onSceneUpdate(topic, message) {
  const present = new Set(message.entities.map((e) => e.id));
  for (const d of message.deletions ?? []) present.delete(d.id);
  for (const [id, old] of entities) {
    if (old.topic === topic && !present.has(id)) { dispose(old.group); entities.delete(id); }
  }
  for (const entity of message.entities) {
    const old = entities.get(entity.id);
    if (old) dispose(old.group);
    const group = entityGroup(entity);
    group.matrixAutoUpdate = false;
    scene.add(group);
    entities.set(entity.id, { topic, frame: entity.frame_id, group });
  }
  document.body.dataset.scene3dEntities = entities.size;  // for tests
}

function draw() {
  requestAnimationFrame(draw);
  if (!renderer) return;
  let visible = 0;
  for (const { frame, group } of entities.values()) {
    const m = worldMatrix(frame);
    group.visible = m !== null;
    if (m) { group.matrix.copy(m); visible++; }
  }
  renderer.render(scene, camera);
  document.body.dataset.frames3d = ++frames;  // for tests
  document.body.dataset.scene3dVisible = visible;  // placed by /tf
}

function connect() {
  const url = new URL("/v1/foxglove", location.href);
  url.protocol = url.protocol === "https:" ? "wss:" : "ws:";
  url.search = `?rate=30${token ? `&token=${encodeURIComponent(token)}` : ""}`;
  const ws = new WebSocket(url, "foxglove.websocket.v1");
  ws.binaryType = "arraybuffer";
  const handlers = new Map();  // subscription id -> handler
  const decoder = new TextDecoder();
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      const message = JSON.parse(event.data);
      if (message.op !== "advertise") return;
      const subscriptions = [];
      for (const channel of message.channels) {
        if (!TOPICS.includes(channel.topic)) continue;
        const id = subscriptions.length + 1;
        subscriptions.push({ id, channelId: channel.id });
        handlers.set(id, channel.topic === "/tf" ? onTf : (m) => onSceneUpdate(channel.topic, m));
      }
      ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
      status.textContent = "";
      return;
    }
    // Message Data: opcode 1, subscription id (uint32 LE), time (uint64 LE), JSON payload.
    const view = new DataView(event.data);
    if (view.getUint8(0) !== 1) return;
    const handler = handlers.get(view.getUint32(1, true));
    handler?.(JSON.parse(decoder.decode(new Uint8Array(event.data, 13))));
  };
  ws.onclose = () => {
    status.textContent = "3-D view disconnected; retrying";
    setTimeout(connect, 1000);
  };
}

if (renderer) {
  connect();
  draw();
}
