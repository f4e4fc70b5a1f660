// The Vantage browser view. It polls the server's API once a second: the caller's sessions, the
// selected session's views and plan, and (when a scan came in) its occupied voxels.
'use strict';

const COLOURS = { occupied: 0xd9822b, frontier: 0xc62828, unknown: 0x9e9e9e };
const TAKEN = 0x555555;
const state = { selected: null, scans: -1, detail: null, timer: null, refreshing: false };

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const container = document.getElementById('scene');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
container.appendChild(renderer.domElement);
const camera = new THREE.PerspectiveCamera(50, 1, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(1.5, -1.5, 1.2);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
scene.add(new THREE.AmbientLight(0xffffff, 0.6));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(1, -2, 3);
scene.add(sun);
let voxels = null;
const frusta = new THREE.Group();
scene.add(frusta);

function resize() {
  const width = container.clientWidth, height = container.clientHeight;
  renderer.setSize(width, height);
  camera.aspect = width / Math.max(height, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);

function animate() {
  requestAnimationFrame(animate);
  controls.update();
  renderer.render(scene, camera);
}

function headers() {
  const token = document.getElementById('token').value.trim();
  sessionStorage.setItem('vantage-token', token);
  return token ? { Authorization: 'Bearer ' + token } : {};
}

// A failed answer clears what is shown and says why.
function refuse(message) {
  document.getElementById('error').textContent = message;
  document.getElementById('sessions').replaceChildren();
  document.getElementById('session-count').textContent = '0';
  showVoxels(new Float32Array(0), 0.01);
  clearFrusta();
  drawPlot([]);
  state.selected = null;
  state.scans = -1;
}

async function getJson(path) {
  const answer = await fetch(path, { headers: headers() });
  if (!answer.ok) {
    let message = answer.status + ' ' + answer.statusText;
    try { message = (await answer.json()).error || message; } catch (e) { /* not JSON */ }
    throw new Error(answer.status === 401 ? 'The token was refused: ' + message : message);
  }
  return answer.json();
}

function voxelClass() {
  return document.getElementById('voxel-class').value;
}

function showVoxels(centres, size) {
  if (voxels) {
    scene.remove(voxels);
    voxels.geometry.dispose();
    voxels.material.dispose();
  }
  const count = centres.length / 3;
  const geometry = new THREE.BoxBufferGeometry(size, size, size);
  const material = new THREE.MeshLambertMaterial({ color: COLOURS[voxelClass()] });
  voxels = new THREE.InstancedMesh(geometry, material, Math.max(count, 1));
  voxels.count = count;
  // three.js r111 culls an InstancedMesh by its one cube at the origin: draw it always.
  voxels.frustumCulled = false;
  const matrix = new THREE.Matrix4();
  for (let i = 0; i < count; ++i) {
    matrix.makeTranslation(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
    voxels.setMatrixAt(i, matrix);
  }
  voxels.instanceMatrix.needsUpdate = true;
  scene.add(voxels);
  const shown = document.getElementById('voxel-count');
  shown.textContent = count + ' ' + voxelClass() + ' voxels drawn';
  shown.dataset.count = String(count);
}

// A camera frustum at a sensor pose (optical frame: z along the view, x right, y down).
function frustum(pose, color, depth, hfov, vfov) {
  const w = depth * Math.tan(hfov * Math.PI / 360), h = depth * Math.tan(vfov * Math.PI / 360);
  const corners = [[w, h], [-w, h], [-w, -h], [w, -h]].map(([x, y]) => new THREE.Vector3(x, y, depth));
  const points = [];
  for (const corner of corners) points.push(new THREE.Vector3(0, 0, 0), corner);
  for (let i = 0; i < 4; ++i) points.push(corners[i], corners[(i + 1) % 4]);
  const geometry = new THREE.BufferGeometry().setFromPoints(points);
  const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color }));
  const [w0, x0, y0, z0] = pose.orientation;
  lines.quaternion.set(x0, y0, z0, w0);
  lines.position.set(...pose.position);
  return lines;
}

// By score: the best yellow, the worst blue.
function scoreColor(score, best, worst) {
  const t = best > worst ? (best - score) / (best - worst) : 0;
  return new THREE.Color().setHSL(0.16 + 0.5 * t, 0.9, 0.5);
}

function clearFrusta() {
  while (frusta.children.length > 0) {
    const shape = frusta.children[0];
    frusta.remove(shape);
    shape.geometry.dispose();
    shape.material.dispose();
  }
}

function showViews(detail) {
  clearFrusta();
  const [x0, y0, z0] = detail.workspace.min, [x1, y1, z1] = detail.workspace.max;
  const depth = 0.25 * Math.max(x1 - x0, y1 - y0, z1 - z0), hfov = detail.sensor.horizontal_fov_deg, vfov = detail.sensor.vertical_fov_deg;
  for (const view of detail.views_taken) frusta.add(frustum(view.pose, TAKEN, depth, hfov, vfov));
  // The order they were taken in: a line from each view to the next.
  if (detail.views_taken.length > 1) {
    const path = detail.views_taken.map((view) => new THREE.Vector3(...view.pose.position));
    frusta.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(path),
                              new THREE.LineBasicMaterial({ color: TAKEN })));
  }
  const planned = detail.plan.views;
  const scores = planned.map((view) => view.score);
  const best = Math.max(...scores), worst = Math.min(...scores);
  for (const view of planned) {
    frusta.add(frustum(view.pose, scoreColor(view.score, best, worst), depth * 1.5, hfov, vfov));
  }
  document.getElementById('scan-count').textContent = detail.scans + ' views taken';
  document.getElementById('plan-count').textContent =
      planned.length + ' views in the last plan (after scan ' + detail.plan.after_scans + ')';
}

// Occupied voxels after each scan, one point per scan.
function drawPlot(values) {
  const canvas = document.getElementById('plot');
  canvas.width = canvas.clientWidth;
  canvas.height = canvas.clientHeight;
  canvas.dataset.points = String(values.length);
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.fillStyle = '#222';
  g.fillText('occupied voxels after each scan', 40, 14);
  if (values.length === 0) return;
  const top = Math.max(...values, 1), left = 40, bottom = canvas.height - 20;
  const x = (i) => left + (values.length > 1 ? i / (values.length - 1) : 0.5) * (canvas.width - 60);
  const y = (v) => bottom - (v / top) * (bottom - 24);
  g.strokeStyle = '#d9822b';
  g.beginPath();
  values.forEach((v, i) => (i ? g.lineTo(x(i), y(v)) : g.moveTo(x(i), y(v))));
  g.stroke();
  g.fillStyle = '#d9822b';
  values.forEach((v, i) => g.fillRect(x(i) - 3, y(v) - 3, 6, 6));
  g.fillStyle = '#222';
  g.fillText(String(top), 4, y(top) + 4);
  g.fillText('0', 4, bottom + 4);
}

// The workspace and every view in sight.
function frame(detail) {
  const [x0, y0, z0] = detail.workspace.min, [x1, y1, z1] = detail.workspace.max;
  const centre = new THREE.Vector3((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
  let radius = 0.5 * Math.max(x1 - x0, y1 - y0, z1 - z0);
  for (const view of detail.views_taken.concat(detail.plan.views)) {
    radius = Math.max(radius, centre.distanceTo(new THREE.Vector3(...view.pose.position)));
  }
  controls.target.copy(centre);
  camera.position.set(centre.x + 1.1 * radius, centre.y - 1.1 * radius, centre.z + 0.8 * radius);
}

async function refreshSession(id) {
  const detail = await getJson('api/sessions/' + id);
  if (state.selected !== id) return;
  if (!state.detail || state.detail.id !== id || state.detail.views_taken.length === 0) frame(detail);
  state.detail = detail;
  showViews(detail);
  drawPlot(detail.views_taken.map((view) => view.occupied));
  if (detail.scans !== state.scans) {
    const wanted = voxelClass();
    // Big models are drawn coarser, about 300 000 cubes at most: a surface (occupied, frontier)
    // shrinks with the square of the factor, a volume (unknown) with its cube.
    const [x0, y0, z0] = detail.workspace.min, [x1, y1, z1] = detail.workspace.max;
    const cells = ((x1 - x0) * (y1 - y0) * (z1 - z0)) / detail.resolution ** 3;
    const known = wanted === 'unknown' ? (detail.scans > 0 ? detail.unknown : cells)
                                       : Math.max(detail.occupied, 1);
    const shrink = wanted === 'unknown' ? Math.cbrt : Math.sqrt;
    let coarsen = Math.min(16, Math.max(1, Math.ceil(shrink(known / 300000))));
    let answer = null;
    for (;;) {
      answer = await fetch('api/sessions/' + id + '/voxels?class=' + wanted + '&coarsen=' + coarsen,
                           { headers: headers() });
      if (answer.status !== 413 || coarsen >= 16) break;
      coarsen = Math.min(16, 2 * coarsen);  // more than the server sends at once
    }
    if (!answer.ok) throw new Error('voxels: ' + answer.status);
    const centres = new Float32Array(await answer.arrayBuffer());
    // The session or the class may have changed meanwhile: then this answer is not shown.
    if (state.selected !== id || voxelClass() !== wanted) return;
    showVoxels(centres, Number(answer.headers.get('X-Voxel-Size')));
    state.scans = detail.scans;
  }
}

function select(id) {
  state.selected = id;
  state.scans = -1;
  for (const item of document.querySelectorAll('#sessions li')) {
    item.classList.toggle('selected', item.dataset.id === id);
  }
}

async function refresh() {
  if (state.refreshing) return;  // the one before is still waiting for the server
  state.refreshing = true;
  try {
    const list = await getJson('api/sessions');
    document.getElementById('error').textContent = '';
    const items = document.getElementById('sessions');
    items.replaceChildren(...list.sessions.map((session) => {
      const item = document.createElement('li');
      item.dataset.id = session.id;
      item.textContent = session.id + ' (' + session.scans + ' scans)';
      item.classList.toggle('selected', session.id === state.selected);
      item.onclick = () => select(session.id);
      return item;
    }));
    document.getElementById('session-count').textContent = String(list.sessions.length);
    const wanted = new URLSearchParams(location.search).get('session');
    if (!state.selected && list.sessions.length > 0) {
      select(list.sessions.some((s) => s.id === wanted) ? wanted : list.sessions[0].id);
    }
    if (state.selected) await refreshSession(state.selected);
  } catch (error) {
    refuse(error.message);
  } finally {
    state.refreshing = false;
  }
  document.body.dataset.refreshed = String(Number(document.body.dataset.refreshed || 0) + 1);
}

document.getElementById('token').value = sessionStorage.getItem('vantage-token') || '';
document.getElementById('token').addEventListener('change', () => { state.selected = null; refresh(); });
document.getElementById('voxel-class').addEventListener('change', () => { state.scans = -1; refresh(); });
resize();
animate();
refresh();
state.timer = setInterval(refresh, 1000);
