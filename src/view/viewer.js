// The exploded view of a disassembly plan (`ndbg view`): each step's moving
// subassembly slides along its direction as the slider passes the step. The page
// reports what it drew in #status's data attributes (for tests and scripts):
// data-state, data-parts (each part's screen centre in CSS pixels) and, with
// #probe in the address, data-colors (the flat colour each part is drawn in).
import * as THREE from "three";
import { OrbitControls } from "three/orbit";

const model = JSON.parse(document.getElementById("model").textContent);
const status = document.getElementById("status");
const slider = document.getElementById("t");
const play = document.getElementById("play");
const caption = document.getElementById("caption");
const tip = document.getElementById("tip");
const hash = new URLSearchParams(location.hash.slice(1));
const probe = hash.has("probe");

function fail(why) {
  status.textContent = why;
  status.dataset.state = "error";
}

let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: !probe, preserveDrawingBuffer: true });
} catch (e) {
  fail("WebGL is not available in this browser: " + e.message);
  throw e;
}
const view = document.getElementById("view");
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
scene.add(sun);

// Part k's colour: hues a golden angle apart, muted beside the highlight (flat and
// saturated for a probe, which tells the parts apart by exact colour).
const colour = (k) => new THREE.Color().setHSL((k * 0.618034) % 1, probe ? 0.9 : 0.35, probe ? 0.5 : 0.62);
const highlight = new THREE.Color(0xff7a00);

const meshes = model.parts.map((p, k) => {
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(p.vertices), 3));
  g.setIndex(new THREE.BufferAttribute(new Uint32Array(p.triangles), 1));
  g.computeBoundingBox();
  const material = probe
    ? new THREE.MeshBasicMaterial({ color: colour(k), side: THREE.DoubleSide })
    : new THREE.MeshStandardMaterial({
        color: colour(k), flatShading: true, side: THREE.DoubleSide, metalness: 0.05, roughness: 0.7,
      });
  const m = new THREE.Mesh(g, material);
  m.userData.name = p.name;
  scene.add(m);
  return m;
});

const index = new Map(model.parts.map((p, k) => [p.name, k]));
const steps = model.steps.map((s, k) => ({
  ...s,
  parts: s.moving.map((n) => index.get(n)),
  along: new THREE.Vector3(...s.direction).normalize(),
  leg: model.first[k],
}));

// A step's motion at fraction f of it: its reach (ndbg's view::reach) along its
// direction; a step with a first leg (a shift or a turn about a line) goes that in
// the first half, then slides from where it ends.
const translation = (v) => new THREE.Matrix4().makeTranslation(v.x, v.y, v.z);
function motion(s, k, f) {
  const [first, rest] = s.leg ? [Math.min(2 * f, 1), Math.max(2 * f - 1, 0)] : [0, f];
  const slide = translation(s.along.clone().multiplyScalar(rest * model.reach[k]));
  if (!s.leg) return slide;
  if (s.leg.shift) return slide.multiply(translation(new THREE.Vector3(...s.leg.shift).multiplyScalar(first)));
  // A turn about the line through point along axis, advancing along it by its
  // lead per radian (a screw).
  const { point, axis, angle, lead } = s.leg.turn;
  const p = new THREE.Vector3(...point);
  const a = new THREE.Vector3(...axis).normalize();
  const turn = new THREE.Matrix4().makeRotationAxis(a, angle * first);
  const advance = translation(a.clone().multiplyScalar(lead * angle * first));
  return slide.multiply(advance).multiply(translation(p)).multiply(turn).multiply(translation(p.clone().negate()));
}

// Each part's pose at slider value t: the steps it moved in, the current one in
// part, each within the pose its subassembly had (as view::Keyframes composes them).
function place(t) {
  const poses = meshes.map(() => new THREE.Matrix4());
  steps.forEach((s, k) => {
    const f = Math.min(Math.max(t - k, 0), 1);
    if (f === 0) return;
    const m = motion(s, k, f);
    s.parts.forEach((p) => poses[p].multiply(m));
  });
  meshes.forEach((m, p) => {
    poses[p].decompose(m.position, m.quaternion, m.scale);
    m.updateMatrixWorld();
  });
}

// The camera frames the assembly before and after every step.
const extent = new THREE.Box3();
meshes.forEach((m) => extent.union(m.geometry.boundingBox));
place(steps.length);
meshes.forEach((m) => extent.union(m.geometry.boundingBox.clone().applyMatrix4(m.matrixWorld)));
const sphere = extent.getBoundingSphere(new THREE.Sphere());
const camera = new THREE.PerspectiveCamera(40, 1, sphere.radius * 1e-3, sphere.radius * 100);
camera.up.set(0, 0, 1);
const eye = new THREE.Vector3(1.0, -1.4, 0.9).normalize();
camera.position.copy(sphere.center).addScaledVector(eye, sphere.radius / Math.sin(THREE.MathUtils.degToRad(20)) * 1.05);
sun.position.copy(camera.position);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(sphere.center);
controls.update();

function resize() {
  renderer.setSize(view.clientWidth, view.clientHeight);
  camera.aspect = view.clientWidth / Math.max(view.clientHeight, 1);
  camera.updateProjectionMatrix();
}

function describe(t) {
  if (steps.length === 0) {
    const stuck = model.stuck.map((s) => s.join(", ")).join("; ");
    return `No step takes this assembly apart${stuck ? ` (stuck: ${stuck})` : ""}.`;
  }
  if (t >= steps.length) {
    const stuck = model.stuck.length ? ` Stuck: ${model.stuck.map((s) => s.join(", ")).join("; ")}.` : "";
    return `All ${steps.length} steps done.${stuck}`;
  }
  const s = steps[Math.floor(t)];
  const d = s.direction.map((x) => x.toFixed(3)).join(", ");
  const named = (names) => (names.length > 6 ? `${names.length} parts` : names.join(", "));
  const rest = s.from.filter((n) => !s.moving.includes(n));
  const first = s.first
    ? `by ${s.first.distance.toPrecision(4)} along [${s.first.direction.map((x) => x.toFixed(3)).join(", ")}], then `
    : s.rotation
      ? `${s.rotation.pitch ? "screwing" : "turning"} ${((s.rotation.angle * 180) / Math.PI).toFixed(1)}° about [${s.rotation.axis.map((x) => x.toFixed(3)).join(", ")}]${s.rotation.pitch ? ` (pitch ${s.rotation.pitch.toPrecision(4)})` : ""}, then `
      : "";
  return `Step ${Math.floor(t) + 1} of ${steps.length}: ${named(s.moving)} leaves ${named(rest)} ${first}along [${d}] (${s.cell} cell)`;
}

function draw() {
  const t = Number(slider.value);
  place(t);
  const current = t < steps.length ? steps[Math.floor(t)] : null;
  if (!probe) {
    meshes.forEach((m, k) => m.material.color.copy(current?.parts.includes(k) ? highlight : colour(k)));
  }
  caption.textContent = describe(t);
  // The current step's sphere of directions, where the page carries it.
  const k = current === null ? -1 : Math.floor(t);
  if (k !== shownSphere) {
    sphereBox.innerHTML = model.spheres[k] ?? "";
    shownSphere = k;
  }
  render();
}
const sphereBox = document.getElementById("sphere");
let shownSphere = null;

// The picture from the camera as it is, and each part's screen centre.
function render() {
  sun.position.copy(camera.position);
  renderer.render(scene, camera);
  const centres = {};
  meshes.forEach((m) => {
    const c = m.geometry.boundingBox.getCenter(new THREE.Vector3()).applyMatrix4(m.matrixWorld).project(camera);
    centres[m.userData.name] = [(c.x + 1) / 2 * view.clientWidth, (1 - c.y) / 2 * view.clientHeight];
  });
  status.dataset.parts = JSON.stringify(centres);
  // How far each part is turned from its assembled pose (degrees).
  const turns = Object.fromEntries(meshes.map((m) => [m.userData.name, THREE.MathUtils.radToDeg(2 * Math.acos(Math.min(1, Math.abs(m.quaternion.w))))]));
  status.dataset.turns = JSON.stringify(turns);
}

slider.max = String(steps.length);
slider.addEventListener("input", draw);
controls.addEventListener("change", render);
window.addEventListener("resize", () => { resize(); draw(); });

let playing = null;
play.addEventListener("click", () => {
  if (playing !== null) {
    cancelAnimationFrame(playing);
    playing = null;
    play.textContent = "Play";
    return;
  }
  if (Number(slider.value) >= steps.length) slider.value = "0";
  play.textContent = "Pause";
  let last = performance.now();
  const tick = (now) => {
    slider.value = String(Math.min(Number(slider.value) + (now - last) / 1500, steps.length));
    last = now;
    draw();
    if (Number(slider.value) < steps.length) {
      playing = requestAnimationFrame(tick);
    } else {
      playing = null;
      play.textContent = "Play";
    }
  };
  playing = requestAnimationFrame(tick);
});

const ray = new THREE.Raycaster();
renderer.domElement.addEventListener("pointermove", (e) => {
  const r = renderer.domElement.getBoundingClientRect();
  const p = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
  ray.setFromCamera(p, camera);
  const hit = ray.intersectObjects(meshes)[0];
  tip.style.display = hit ? "block" : "none";
  if (hit) {
    tip.textContent = hit.object.userData.name;
    tip.style.left = `${e.clientX + 12}px`;
    tip.style.top = `${e.clientY + 12}px`;
  }
});

resize();
slider.value = hash.get("t") ?? "0";
slider.dispatchEvent(new Event("input"));
if (probe) status.dataset.colors = JSON.stringify(Object.fromEntries(meshes.map((m, k) => [m.userData.name, colour(k).getHexString()])));
const failures = model.failures.length ? ` — the plan does not replay clean: ${model.failures.join("; ")}` : "";
status.textContent = `${model.parts.length} parts, ${steps.length} steps${failures}`;
status.dataset.state = "ready";
