// The artisan serve page: scans and regions of interest, recognition with
// progress, detections drawn as wireframes over the shaded scene mesh,
// accept / reject, nudges, ICP, cylinder fits, undo and the world model
// export. Everything goes through the JSON API under /api/.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const state = {
  scans: [], scan: null, roi: null, runs: [], run: null, detections: [], selected: null,
  models: [], meshes: new Map(),
};
// For tests and scripts that drive the page: what is drawn, and when.
window.artisan = { ready: false, drawn: [], timings: {} };

// ---- the API ---------------------------------------------------------------------------------

async function api(method, path, body) {
  const res = await fetch('/api/' + path, {
    method, headers: method === 'POST' ? { 'Content-Type': 'application/json' } : {},
    body: body ? JSON.stringify(body) : undefined,
  });
  const type = res.headers.get('Content-Type') || '';
  const data = type.includes('application/json') ? await res.json() : await res.arrayBuffer();
  if (!res.ok) throw new Error(data.error || `${method} ${path}: HTTP ${res.status}`);
  return data;
}

function showError(e) {
  $('error').textContent = e ? String(e.message || e) : '';
}

/// Mesh bytes from the API: "AMSH", vertex count, face count, float32 xyz,
/// float32 normals, uint32 indices.
function parseMesh(buf) {
  const head = new Uint32Array(buf, 0, 3);
  const nv = head[1], nf = head[2];
  const positions = new Float32Array(buf, 12, nv * 3);
  const normals = new Float32Array(buf, 12 + nv * 12, nv * 3);
  const indices = new Uint32Array(buf, 12 + nv * 24, nf * 3);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
  g.setIndex(new THREE.BufferAttribute(indices, 1));
  return g;
}

// ---- the 3-D view --------------------------------------------------------------------------

const view = (() => {
  const el = $('three');
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  el.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d1f21);
  // The sensor frame: +z forward, +x right, +y down; the camera starts at the sensor.
  const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
  camera.up.set(0, -1, 0);
  const controls = new OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.AmbientLight(0xffffff, 0.35));
  const headlight = new THREE.DirectionalLight(0xffffff, 1.6);
  camera.add(headlight);
  scene.add(camera);
  const sceneGroup = new THREE.Group(), detGroup = new THREE.Group();
  scene.add(sceneGroup, detGroup);
  function resize() {
    const w = el.clientWidth || 600, h = el.clientHeight || 400;
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', () => { resize(); render(); });
  // One frame per animation frame however many changes asked for it.
  let pending = false;
  function render() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; renderer.render(scene, camera); });
  }
  controls.addEventListener('change', render);
  resize();
  return {
    setScene(geometry) {
      sceneGroup.clear();
      const mat = new THREE.MeshLambertMaterial({ color: 0xb0b4b8, side: THREE.DoubleSide });
      sceneGroup.add(new THREE.Mesh(geometry, mat));
      geometry.computeBoundingBox();
      const c = geometry.boundingBox.getCenter(new THREE.Vector3());
      camera.position.set(0, 0, 0);
      controls.target.copy(c);
      controls.update();
      render();
    },
    setDetections(items) {
      detGroup.clear();
      for (const { geometry, pose, color } of items) {
        const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color }));
        const m = new THREE.Matrix4();
        m.set(...pose.flat());  // row-major 4 x 4
        lines.matrixAutoUpdate = false;
        lines.matrix.copy(m);
        detGroup.add(lines);
      }
      render();
    },
    render,
    /// Draws now (the page is ready when this has returned).
    renderNow() { renderer.render(scene, camera); },
  };
})();

const COLORS = { pending: 0xf0a030, accepted: 0x2e9d3e, rejected: 0xd04040, selected: 0x40b0ff };

/// Edge bytes from the API: "AEDG", segment count, float32 xyz of both ends.
function parseEdges(buf) {
  const n = new Uint32Array(buf, 4, 1)[0];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(buf, 8, n * 6), 3));
  return g;
}

async function modelGeometry(name) {
  if (!state.meshes.has(name))
    state.meshes.set(name, api('GET', `models/${encodeURIComponent(name)}/edges`).then(parseEdges)
      .catch((e) => { state.meshes.delete(name); throw e; }));
  return state.meshes.get(name);
}

async function drawDetections() {
  const items = [];
  const shown = state.detections.filter((d) => d.decision !== 'rejected' || d.id === state.selected);
  const geometries = await Promise.all(shown.map((d) => modelGeometry(d.model)));
  window.artisan.timings.model_meshes_ms = performance.now();
  shown.forEach((d, k) => items.push({
    geometry: geometries[k], pose: d.pose,
    color: d.id === state.selected ? COLORS.selected : COLORS[d.decision],
  }));
  view.setDetections(items);
  window.artisan.drawn = shown.map((d) => ({ id: d.id, model: d.model, decision: d.decision, pose: d.pose }));
}

// ---- scans and the region of interest ------------------------------------------------------

const canvases = [$('range-canvas'), $('intensity-canvas')];
const pictures = [new Image(), new Image()];

function drawImages() {
  canvases.forEach((c, k) => {
    const img = pictures[k];
    if (!img.complete || !img.naturalWidth) return;
    c.width = img.naturalWidth;
    c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    if (state.roi) {
      const r = state.roi;
      g.strokeStyle = '#40b0ff';
      g.lineWidth = Math.max(1, c.width / 256);
      g.strokeRect(r.x0 + 0.5, r.y0 + 0.5, r.x1 - r.x0 - 1, r.y1 - r.y0 - 1);
    }
  });
  $('roi-text').textContent = state.roi
    ? `region: ${state.roi.x0},${state.roi.y0} to ${state.roi.x1},${state.roi.y1}` : 'region: whole scan';
}

function pixelOf(canvas, ev) {
  const b = canvas.getBoundingClientRect();
  const x = Math.floor((ev.clientX - b.left) / b.width * canvas.width);
  const y = Math.floor((ev.clientY - b.top) / b.height * canvas.height);
  return [Math.max(0, Math.min(canvas.width, x)), Math.max(0, Math.min(canvas.height, y))];
}

for (const c of canvases) {
  let start = null;
  c.addEventListener('mousedown', (ev) => { start = pixelOf(c, ev); });
  c.addEventListener('mousemove', (ev) => {
    if (!start) return;
    const [x, y] = pixelOf(c, ev);
    state.roi = { x0: Math.min(start[0], x), y0: Math.min(start[1], y),
                  x1: Math.max(start[0], x) + 1, y1: Math.max(start[1], y) + 1 };
    state.roi.x1 = Math.min(state.roi.x1, c.width);
    state.roi.y1 = Math.min(state.roi.y1, c.height);
    drawImages();
  });
  window.addEventListener('mouseup', () => {
    if (start && state.roi && (state.roi.x1 - state.roi.x0 < 4 || state.roi.y1 - state.roi.y0 < 4))
      state.roi = null;
    start = null;
    drawImages();
  });
}
$('clear-roi').onclick = () => { state.roi = null; drawImages(); };

let scanShown = 0, runShown = 0;  // the latest request of each view wins

async function showScan(scan) {
  const ticket = ++scanShown;
  state.scan = scan;
  $('scan-select').value = String(scan.id);
  const loaded = pictures.map((img, k) => new Promise((resolve) => {
    img.onload = img.onerror = resolve;
    img.src = `/api/scans/${scan.id}/${k ? 'intensity' : 'range'}.png`;
  }));
  const mesh = api('GET', `scans/${scan.id}/mesh`).then((buf) => {
    window.artisan.timings.scan_mesh_ms = performance.now();
    if (ticket !== scanShown) return;
    view.setScene(parseMesh(buf));
    window.artisan.timings.scan_set_ms = performance.now();
  });
  await Promise.all([...loaded, mesh]);
  if (ticket !== scanShown) return;
  drawImages();
  document.body.dataset.scan = String(scan.id);  // shown (for scripts driving the page)
}

async function loadScans(selectId, scans) {
  state.scans = scans || await api('GET', 'scans');
  const sel = $('scan-select');
  sel.innerHTML = '';
  for (const s of state.scans) sel.add(new Option(`${s.id}: ${s.path} (${s.width} x ${s.height})`, s.id));
  const scan = state.scans.find((s) => s.id === selectId) || state.scans[state.scans.length - 1];
  return scan;
}

$('load-scan').onclick = async () => {
  try {
    showError(null);
    const s = await api('POST', 'scans', { path: $('file-select').value });
    const scan = await loadScans(s.id);
    state.roi = null;
    await showScan(scan);
    await loadRuns(null);
  } catch (e) { showError(e); }
};
$('scan-select').onchange = async () => {
  try {
    const scan = state.scans.find((s) => String(s.id) === $('scan-select').value);
    if (scan) { state.roi = null; await showScan(scan); await loadRuns(null); }
  } catch (e) { showError(e); }
};

// ---- recognition ---------------------------------------------------------------------------

function renderModels() {
  const list = $('model-list');
  list.innerHTML = '';
  for (const m of state.models) {
    const label = document.createElement('label');
    const cb = document.createElement('input');
    cb.type = 'checkbox';
    cb.value = m.name;
    label.append(cb, ` ${m.name} `);
    list.appendChild(label);
  }
}
$('all-models').onchange = () => {
  for (const cb of $('model-list').querySelectorAll('input')) cb.disabled = $('all-models').checked;
};

$('recognize').onclick = async () => {
  try {
    showError(null);
    if (!state.scan) throw new Error('load a scan first');
    const models = $('all-models').checked ? 'all'
      : [...$('model-list').querySelectorAll('input:checked')].map((cb) => cb.value);
    if (models !== 'all' && !models.length) throw new Error('pick at least one model, or all');
    let roi_id = null;
    if (state.roi) roi_id = (await api('POST', `scans/${state.scan.id}/rois`, state.roi)).id;
    $('recognize').disabled = true;
    const job = await api('POST', 'recognize', { scan_id: state.scan.id, roi_id, models });
    $('job-status').textContent = 'queued';
    $('job-status').dataset.state = 'running';
    for (;;) {
      await new Promise((r) => setTimeout(r, 250));
      const s = await api('GET', `jobs/${job.job_id}`);
      $('progress').value = s.fraction;
      $('job-status').textContent = `${s.stage} (${s.seconds.toFixed(1)} s)`;
      if (s.status === 'done' || s.status === 'failed') {
        $('job-status').dataset.state = s.status;
        if (s.status === 'failed') throw new Error(s.error);
        $('job-status').textContent = `done in ${s.seconds.toFixed(1)} s`;
        break;
      }
    }
    await loadRuns(job.run_id);
  } catch (e) { showError(e); }
  $('recognize').disabled = false;
};

// ---- runs, detections and decisions --------------------------------------------------------

async function loadRuns(selectId, runs) {
  state.runs = (runs || await api('GET', 'runs')).filter((r) => state.scan && r.scan_id === state.scan.id);
  const sel = $('run-select');
  sel.innerHTML = '';
  for (const r of state.runs)
    sel.add(new Option(`run ${r.id}: ${r.models === '*' ? 'all models' : r.models} (${r.status})`, r.id));
  const done = state.runs.filter((r) => r.status === 'done');
  const run = state.runs.find((r) => r.id === selectId) || done[done.length - 1];
  if (run) sel.value = String(run.id);
  await showRun(run ? run.id : null);
}
$('run-select').onchange = () => showRun(Number($('run-select').value)).catch(showError);

async function showRun(id) {
  const ticket = ++runShown;
  state.run = id;
  const detections = id ? (await api('GET', `runs/${id}`)).detections : [];
  if (ticket !== runShown) return;
  state.detections = detections;
  // The models' meshes are fetched while the table is drawn.
  for (const d of state.detections) modelGeometry(d.model);
  renderDetections();
  await drawDetections();
}

function renderDetections() {
  const body = $('detections').querySelector('tbody');
  body.innerHTML = '';
  for (const d of state.detections) {
    const tr = document.createElement('tr');
    tr.dataset.id = d.id;
    if (d.id === state.selected) tr.classList.add('selected');
    // Text only (names and labels come from the database and other clients).
    const cell = (text, cls) => {
      const td = document.createElement('td');
      td.textContent = text;
      if (cls) td.className = cls;
      tr.appendChild(td);
      return td;
    };
    cell(String(d.id));
    const model = cell(d.model);
    if (d.fit && d.fit.kind === 'cylinder') {
      const span = document.createElement('span');
      span.className = 'muted';
      span.textContent = ` r ${(d.fit.radius_m * 1000).toFixed(1)} mm, L ${d.fit.length_m.toFixed(3)} m`;
      model.appendChild(span);
    }
    cell(d.score.toFixed(3));
    cell(d.decision + (d.adjusted ? ` (${d.adjusted_how})` : ''),
         ['pending', 'accepted', 'rejected'].includes(d.decision) ? d.decision : '');
    const buttons = cell('');
    for (const [decide, label] of [['accepted', 'Accept'], ['rejected', 'Reject']]) {
      const b = document.createElement('button');
      b.dataset.decide = decide;
      b.textContent = label;
      buttons.appendChild(b);
    }
    tr.onclick = async (ev) => {
      const decision = ev.target.dataset && ev.target.dataset.decide;
      state.selected = d.id;
      if (decision) await change(`detections/${d.id}/decision`, { decision, if_version: d.version });
      else { renderDetections(); await drawDetections(); }
    };
    body.appendChild(tr);
  }
  const sel = state.detections.find((d) => d.id === state.selected);
  $('edit').textContent = sel ? `detection ${sel.id} (${sel.model}), version ${sel.version}`
                              : 'select a detection to nudge, refine or fit it';
}

/// Posts a change of a detection and shows the result.
async function change(path, body) {
  try {
    showError(null);
    const out = await api('POST', path, body);
    const det = out.detection || out;
    const k = state.detections.findIndex((d) => d.id === det.id);
    if (k >= 0) state.detections[k] = det;
    renderDetections();
    await drawDetections();
    return out;
  } catch (e) {
    showError(e);
    if (state.run) await showRun(state.run);  // a conflict: show what is stored now
  }
}

const NUDGES = {
  'x+': { translate_m: [0.005, 0, 0] }, 'x-': { translate_m: [-0.005, 0, 0] },
  'y+': { translate_m: [0, 0.005, 0] }, 'y-': { translate_m: [0, -0.005, 0] },
  'z+': { translate_m: [0, 0, 0.005] }, 'z-': { translate_m: [0, 0, -0.005] },
  'rz+': { rotate_deg: [0, 0, 2] }, 'rz-': { rotate_deg: [0, 0, -2] },
};
for (const b of document.querySelectorAll('[data-nudge]')) {
  b.onclick = () => {
    const d = state.detections.find((x) => x.id === state.selected);
    if (!d) return showError('select a detection first');
    change(`detections/${d.id}/nudge`, { ...NUDGES[b.dataset.nudge], if_version: d.version });
  };
}
$('refine').onclick = async () => {
  const d = state.detections.find((x) => x.id === state.selected);
  if (!d) return showError('select a detection first');
  const out = await change(`detections/${d.id}/refine`, { if_version: d.version });
  if (out) $('edit').textContent += ` - ICP matched ${(100 * out.matched_fraction).toFixed(1)} %, rms ${(out.rms_m * 1000).toFixed(2)} mm`;
};
$('fit').onclick = async () => {
  const d = state.detections.find((x) => x.id === state.selected);
  if (!d) return showError('select a detection first');
  await change(`detections/${d.id}/fit`, { kind: 'cylinder', if_version: d.version });
};
$('undo').onclick = async () => {
  try {
    const out = await api('POST', 'undo');
    $('undo-text').textContent = out.undone ? `undone: ${out.action} of ${out.detection.id} (${out.summary})` : 'nothing to undo';
    if (state.run) await showRun(state.run);
  } catch (e) { showError(e); }
};
$('export').onclick = async () => {
  try {
    showError(null);
    const out = await api('POST', 'export', { out: $('export-name').value });
    $('export-result').textContent = `${out.gltf}: ${out.objects.length} object(s), ${out.meshes} mesh(es)`;
    $('export-result').dataset.objects = out.objects.length;
  } catch (e) { showError(e); }
};

// ---- start ---------------------------------------------------------------------------------

async function start() {
  window.artisan.timings.script_ms = performance.now();
  try {
    const [status, files, models, scans, runs] = await Promise.all(
      ['status', 'files', 'models', 'scans', 'runs'].map((p) => api('GET', p)));
    window.artisan.timings.lists_ms = performance.now();
    $('status').textContent = `${status.workspace} - ${status.models} models in ${status.db}`;
    for (const f of files) $('file-select').add(new Option(f, f));
    state.models = models;
    renderModels();
    $('all-models').onchange();
    const scan = await loadScans(null, scans);
    if (scan) {
      state.scan = scan;
      // The scan's pictures and mesh, and its latest run's detections, at once.
      await Promise.all([showScan(scan), loadRuns(null, runs)]);
    }
    window.artisan.timings.loaded_ms = performance.now();
    view.renderNow();
  } catch (e) { showError(e); }
  window.artisan.timings.ready_ms = performance.now();
  window.artisan.ready = true;
  document.body.dataset.ready = '1';
}
start();
