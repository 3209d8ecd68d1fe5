// The page of `palpate view` (docs/viewer.md): the arm, the BH-280 finger and the BioTac in their poses over time,
// the object and its deformation, the skin patches coloured by pressure, the 19 electrodes by their change from
// rest, the contact force (true and estimated), plots of normal force, indentation, PDC and E17 with a cursor, and
// a timeline. Everything it shows comes from the JSON that `palpate view` inlines into the page
// (<script id="palpate-data">); nothing is fetched.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { makePlots } from './plots.js';
import { makeSkinMap } from './skinmap.js';
import { pressureColor, electrodeColor, gradientCss } from './colors.js';

const data = JSON.parse(document.getElementById('palpate-data').textContent);
const series = data.series;
const times = series.t;
const numFrames = times.length;
const summary = data.summary || null;

// ---------------------------------------------------------------- header and information
function fmtNum(v, digits) { return v === null || v === undefined || !Number.isFinite(v) ? '-' : v.toFixed(digits); }

(function describe() {
  const title = document.getElementById('title');
  const subtitle = document.getElementById('subtitle');
  if (summary) {
    const material = summary.material || summary.device || 'press';
    title.textContent = `palpate view: ${material}${summary.object ? ' (' + summary.object + ')' : ''}`;
    const parts = [];
    if (summary.tilt_deg) parts.push(`surface tilt (${summary.tilt_deg.join(', ')}) deg`);
    if (summary.offset_mm) parts.push(`offset (${summary.offset_mm.join(', ')}) mm`);
    if (summary.target_force_N !== undefined) parts.push(`target ${summary.target_force_N} N`);
    if (summary.hold && summary.hold.normal_force_true_N !== undefined)
      parts.push(`hold: ${fmtNum(summary.hold.normal_force_est_N, 2)} N estimated, ` +
                 `${fmtNum(summary.hold.normal_force_true_N, 2)} N true`);
    subtitle.textContent = parts.join('  ·  ');
  }
  subtitle.textContent += (subtitle.textContent ? '  ·  ' : '') + data.folder;
  const info = document.getElementById('info');
  let html = '';
  if (data.missing && data.missing.length) {
    html += '<h2>Not in this folder</h2><ul class="missing">' +
      data.missing.map((m) => `<li>${escapeHtml(m)}</li>`).join('') + '</ul>';
  }
  const notes = (data.notes || []).slice();
  if (data.arm) notes.push('The arm is drawn from ' + data.arm.source + '.');
  notes.push(`${numFrames} frames of ${data.trace_rows} trace rows (at most ${data.max_rate_hz} per simulated ` +
             'second); the plots and the readout show the trace\'s values at the frame under the cursor.');
  html += '<h2>Notes</h2><ul>' + notes.map((n) => `<li>${escapeHtml(n)}</li>`).join('') + '</ul>';
  if (summary) {
    const rows = [];
    const add = (label, v, unit) => { if (v !== undefined && v !== null) rows.push([label, v, unit]); };
    add('reached target', summary.reached_target, '');
    add('contact at', summary.contact_time_s, 's');
    add('time to target', summary.time_to_target_s, 's');
    add('indentation (encoders)', summary.indentation_encoder_mm, 'mm');
    add('object indentation (true)', summary.object_indentation_true_mm, 'mm');
    add('PDC rise', summary.pdc_rise_counts, 'counts');
    add('E17 drop', summary.e17_drop_counts, 'counts');
    if (summary.hold) add('facet tilt error at hold', summary.hold.facet_tilt_error_deg, 'deg');
    add('final phase', summary.final_phase, '');
    add('stop reason', summary.stop_reason, '');
    html += '<h2>Summary (summary.json)</h2><table>' + rows.map(([l, v, u]) =>
      `<tr><td>${escapeHtml(l)}</td>` +
      `<td>${escapeHtml(typeof v === 'number' ? (+v.toFixed(3)).toString() : String(v))} ${u}</td></tr>`).join('') +
      '</table>';
  }
  info.innerHTML = html;
})();

function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
}

// ---------------------------------------------------------------- the 3D scene
const canvas = document.getElementById('view3d');
// Without WebGL (a browser or machine that refuses a context) the page still works: the plots, the skin map, the
// readout and the timeline; the 3D views say why they are off.
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(0x12161c, 1);
} catch (e) {
  renderer = null;
  const note = document.createElement('div');
  note.id = 'no-webgl';
  note.textContent = 'WebGL is not available in this browser, so the 3D views are off (' + (e && e.message ? e.message : e) +
    '). The plots, the skin map and the timeline work.';
  document.getElementById('scene').appendChild(note);
}
const scene = new THREE.Scene();
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

scene.add(new THREE.HemisphereLight(0xdfe9ff, 0x30281f, 1.1));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.6, -1.0, 1.4);
scene.add(sun);
const fill = new THREE.DirectionalLight(0xbcd0ff, 0.5);
fill.position.set(-0.8, 0.6, 0.3);
scene.add(fill);

const grid = new THREE.GridHelper(1.6, 32, 0x3a4552, 0x262e38);
grid.rotation.x = Math.PI / 2;
grid.position.z = -0.6;
scene.add(grid);

const camera = new THREE.PerspectiveCamera(38, 1, 0.005, 20);
camera.position.set(1.3, -1.6, 0.38);
const controls = new OrbitControls(camera, canvas);
controls.target.set(0.3, 0.0, -0.22);
controls.enableDamping = false;
controls.update();
const closeCamera = new THREE.PerspectiveCamera(32, 1, 0.001, 2);

function poseOf(flat, offset) {
  return {
    p: new THREE.Vector3(flat[offset], flat[offset + 1], flat[offset + 2]),
    q: new THREE.Quaternion(flat[offset + 4], flat[offset + 5], flat[offset + 6], flat[offset + 3]).normalize(),
  };
}
function applyPose(obj, pose) { obj.position.copy(pose.p); obj.quaternion.copy(pose.q); }

const armMaterial = new THREE.MeshStandardMaterial({ color: 0xdfe3e8, metalness: 0.25, roughness: 0.45 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x6f7b8a, metalness: 0.4, roughness: 0.4 });
const fingerMaterial = new THREE.MeshStandardMaterial({ color: 0x3c4653, metalness: 0.3, roughness: 0.5 });

// Arm: a capsule from each DH frame's origin to the next, a joint ball at each origin, the hand, the finger.
const arm = data.arm || null;
const bodyIndex = {};
const armParts = { links: [], joints: [], bodies: {} };
if (arm) {
  arm.names.forEach((n, i) => { bodyIndex[n] = i; });
  const pedestal = new THREE.Mesh(new THREE.CylinderGeometry(0.085, 0.11, 0.6, 40), jointMaterial);
  pedestal.rotation.x = Math.PI / 2;
  pedestal.position.set(0, 0, -0.3);
  scene.add(pedestal);
  for (let i = 1; i <= 7; ++i) {
    const link = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 1, 28), armMaterial);
    link.userData.radius = i <= 3 ? 0.042 : i <= 5 ? 0.034 : 0.028;
    scene.add(link);
    armParts.links.push(link);
    const joint = new THREE.Mesh(new THREE.SphereGeometry(i <= 3 ? 0.05 : i <= 5 ? 0.04 : 0.032, 28, 18), jointMaterial);
    scene.add(joint);
    armParts.joints.push(joint);
  }
  const tool = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, 0.02, 28), jointMaterial);
  tool.rotation.x = Math.PI / 2;
  const hand = new THREE.Group();
  const palm = new THREE.Mesh(new THREE.BoxGeometry(0.085, 0.085, 0.05), fingerMaterial);
  palm.position.set(0, 0, -0.025);
  hand.add(palm);
  scene.add(hand);
  armParts.bodies.hand = hand;
  const rod = (length, radius) => {
    const g = new THREE.Group();
    const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, length, 20), fingerMaterial);
    m.rotation.z = -Math.PI / 2;
    m.position.x = length / 2;
    g.add(m);
    const ball = new THREE.Mesh(new THREE.SphereGeometry(radius * 1.15, 20, 14), jointMaterial);
    g.add(ball);
    scene.add(g);
    return g;
  };
  armParts.bodies.finger_inner = rod(data.finger.inner_length_m, 0.011);
  armParts.bodies.finger_distal = rod(data.finger.distal_length_m, 0.0095);
}

// The BioTac in its frame B: x_B along the finger, the tip's hemisphere centred at B's origin.
const bt = data.biotac;
const rOut = bt.core_radius_m + bt.skin_thickness_m;
const biotac = new THREE.Group();
scene.add(biotac);
{
  const shaftLength = bt.length_m - rOut;
  const skinMaterial = new THREE.MeshStandardMaterial({ color: 0xd8c2a8, roughness: 0.7, transparent: true,
    opacity: 0.38, depthWrite: false });
  const tip = new THREE.Mesh(new THREE.SphereGeometry(rOut, 40, 28), skinMaterial);
  biotac.add(tip);
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(rOut, rOut, shaftLength, 40, 1, true), skinMaterial);
  shaft.rotation.z = Math.PI / 2;
  shaft.position.x = -shaftLength / 2;
  biotac.add(shaft);
  const coreMaterial = new THREE.MeshStandardMaterial({ color: 0x8d7763, roughness: 0.6 });
  const core = new THREE.Mesh(new THREE.SphereGeometry(bt.core_radius_m * 0.97, 32, 22), coreMaterial);
  biotac.add(core);
  const coreShaft = new THREE.Mesh(new THREE.CylinderGeometry(bt.core_radius_m * 0.97, bt.core_radius_m * 0.97,
    shaftLength, 32), coreMaterial);
  coreShaft.rotation.z = Math.PI / 2;
  coreShaft.position.x = -shaftLength / 2;
  biotac.add(coreShaft);
  const base = new THREE.Mesh(new THREE.CylinderGeometry(rOut * 1.15, rOut * 1.15, 0.01, 32), fingerMaterial);
  base.rotation.z = Math.PI / 2;
  base.position.x = -shaftLength - 0.005;
  biotac.add(base);
}

// Electrodes: small balls just outside the skin over each electrode, coloured by the change from rest.
const electrodes = [];
{
  const ep = bt.electrode_position_B_m, en = bt.electrode_normal_B;
  for (let e = 0; e < 19; ++e) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(0.00055, 14, 10),
      new THREE.MeshStandardMaterial({ color: 0x9aa4b0, roughness: 0.4, emissive: 0x000000 }));
    const n = new THREE.Vector3(en[3 * e], en[3 * e + 1], en[3 * e + 2]);
    m.position.set(ep[3 * e], ep[3 * e + 1], ep[3 * e + 2]).addScaledVector(n, bt.skin_thickness_m + 0.0003);
    biotac.add(m);
    electrodes.push(m);
  }
}

// Skin patches: one point per patch on the undeformed outer skin, coloured by its contact pressure.
let patchColors = null, patchPoints = null, patchOuter = null;
const mesh = data.mesh || null;
if (mesh) {
  const n = mesh.patches;
  const positions = new Float32Array(3 * n);
  patchOuter = new Float64Array(3 * n);
  for (let i = 0; i < n; ++i)
    for (let k = 0; k < 3; ++k) {
      patchOuter[3 * i + k] = mesh.position_B_m[3 * i + k] + mesh.skin_offset_m * mesh.normal_B[3 * i + k];
      positions[3 * i + k] = mesh.position_B_m[3 * i + k] + (mesh.skin_offset_m + 0.00005) * mesh.normal_B[3 * i + k];
    }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  patchColors = new Float32Array(3 * n);
  g.setAttribute('color', new THREE.BufferAttribute(patchColors, 3));
  const dot = document.createElement('canvas');
  dot.width = dot.height = 32;
  const dc = dot.getContext('2d');
  dc.beginPath(); dc.arc(16, 16, 14, 0, 2 * Math.PI); dc.fillStyle = '#fff'; dc.fill();
  const sprite = new THREE.CanvasTexture(dot);
  patchPoints = new THREE.Points(g, new THREE.PointsMaterial({ size: 0.00105, vertexColors: true, map: sprite,
    alphaTest: 0.5, sizeAttenuation: true }));
  biotac.add(patchPoints);
}

// The object at X_WO (z_O its outward normal, origin on its surface), its surface displaced by the indentation.
const object = data.object || null;
let surface = null, surfaceRest = null, surfaceNormal = null, displaced = [];
const objectGroup = new THREE.Group();
scene.add(objectGroup);
if (object) {
  applyPose(objectGroup, poseOf(object.X_WO, 0));
  const rigid = object.stiffness_Pa_per_m > 1e12;
  const color = rigid ? 0xaab3bd : 0xc9774a;
  const mat = new THREE.MeshStandardMaterial({ color, metalness: rigid ? 0.75 : 0.0, roughness: rigid ? 0.35 : 0.8,
    side: THREE.DoubleSide });
  let g;
  const size = 0.14, inset = 0.04;
  if (object.kind === 'sphere') g = new THREE.SphereGeometry(object.radius_m, 160, 120);
  else if (object.kind === 'cylinder') {
    g = new THREE.CylinderGeometry(object.radius_m, object.radius_m, size, 160, 200, true);
    g.rotateZ(Math.PI / 2);
  } else {
    // A slab: a fine deformable square (0.4 mm grid) where the fingertip presses, framed by four flat pieces.
    g = new THREE.PlaneGeometry(inset, inset, 100, 100);
    const around = (w, h, x, y) => {
      const m = new THREE.Mesh(new THREE.PlaneGeometry(w, h), mat);
      m.position.set(x, y, 0);
      objectGroup.add(m);
    };
    const rim = (size - inset) / 2;
    around(size, rim, 0, (inset + rim) / 2);
    around(size, rim, 0, -(inset + rim) / 2);
    around(rim, inset, (inset + rim) / 2, 0);
    around(rim, inset, -(inset + rim) / 2, 0);
  }
  surface = new THREE.Mesh(g, mat);
  objectGroup.add(surface);
  surfaceRest = Float32Array.from(g.attributes.position.array);
  surfaceNormal = Float32Array.from(g.attributes.normal.array);
  if (object.kind === 'slab' || object.kind === 'lump' || object.kind === 'unknown') {
    const t = object.thickness_m || 0.0254;
    const side = new THREE.MeshStandardMaterial({ color, metalness: rigid ? 0.75 : 0.0, roughness: 0.8 });
    const hidden = new THREE.MeshBasicMaterial({ visible: false });
    const box = new THREE.Mesh(new THREE.BoxGeometry(size, size, t),
      [side, side, side, side, hidden, side]);  // no top: the surface above is the top
    box.position.z = -t / 2 - 0.00002;
    objectGroup.add(box);
  }
}

// Force arrows: the contact force on the fingertip (the object's reaction), true and estimated, drawn from the
// facet's contact point.
const arrowScale = 0.0015;  // m per N
function makeArrow(color) {
  const mat = new THREE.MeshBasicMaterial({ color, depthTest: false, transparent: true, opacity: 0.95 });
  const a = new THREE.Group();
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.00035, 0.00035, 1, 12), mat);
  const head = new THREE.Mesh(new THREE.ConeGeometry(0.0011, 0.003, 16), mat);
  a.add(shaft, head);
  a.userData = { shaft, head };
  a.traverse((o) => { o.renderOrder = 10; });
  a.visible = false;
  scene.add(a);
  return a;
}
const arrowTrue = makeArrow(0x2fbf71), arrowEst = makeArrow(0xff8c1a);
const X_BP = poseOf(bt.X_BP, 0);

// Colour scales over the whole run.
let maxPressure = 1;
if (data.patches) for (const f of data.patches) for (const p of f) maxPressure = Math.max(maxPressure, p[1]);
let maxDelta = 1;
const eDelta = data.electrodes ? data.electrodes.delta : null;
if (eDelta) for (const v of eDelta) maxDelta = Math.max(maxDelta, Math.abs(v));
document.getElementById('bar-pressure').style.background = gradientCss(pressureColor);
document.getElementById('pressure-range').textContent = data.patches ?
  `patch pressure 0-${maxPressure.toFixed(0)} kPa` : 'patch pressure: not recorded';
document.getElementById('bar-electrode').style.background = gradientCss((x) => electrodeColor(2 * x - 1));
document.getElementById('electrode-range').textContent = eDelta ?
  `electrode change ±${maxDelta.toFixed(0)} counts` : 'electrodes: not recorded';

const tmpA = new THREE.Vector3(), tmpB = new THREE.Vector3(), tmpC = new THREE.Color();
const upY = new THREE.Vector3(0, 1, 0);

function setArm(frame) {
  if (!arm) return;
  const nb = arm.names.length, flat = arm.poses, base = frame * nb * 7;
  const origin = (i) => new THREE.Vector3(flat[base + i * 7], flat[base + i * 7 + 1], flat[base + i * 7 + 2]);
  for (let i = 1; i <= 7; ++i) {
    const a = origin(i - 1), b = origin(i);
    const link = armParts.links[i - 1];
    const len = a.distanceTo(b);
    link.visible = len > 0.002;
    if (link.visible) {
      link.position.copy(a).add(b).multiplyScalar(0.5);
      link.quaternion.setFromUnitVectors(upY, tmpA.copy(b).sub(a).normalize());
      const r = link.userData.radius;
      link.scale.set(r, len, r);
    }
    armParts.joints[i - 1].position.copy(a);
  }
  for (const name of ['hand', 'finger_inner', 'finger_distal'])
    if (armParts.bodies[name] && bodyIndex[name] !== undefined)
      applyPose(armParts.bodies[name], poseOf(flat, base + bodyIndex[name] * 7));
  if (bodyIndex.biotac !== undefined) applyPose(biotac, poseOf(flat, base + bodyIndex.biotac * 7));
}

const rest = new THREE.Color(0xb9a896);
function setSkin(frame) {
  if (eDelta)
    for (let e = 0; e < 19; ++e) {
      const c = electrodeColor(eDelta[frame * 19 + e] / maxDelta);
      electrodes[e].material.color.setRGB(c[0], c[1], c[2]);
      electrodes[e].material.emissive.setRGB(c[0] * 0.35, c[1] * 0.35, c[2] * 0.35);
    }
  if (!patchColors) return;
  for (let i = 0; i < mesh.patches; ++i) {
    patchColors[3 * i] = rest.r; patchColors[3 * i + 1] = rest.g; patchColors[3 * i + 2] = rest.b;
  }
  const loaded = data.patches[frame] || [];
  for (const [i, kPa] of loaded) {
    const c = pressureColor(Math.min(1, kPa / maxPressure));
    patchColors[3 * i] = c[0]; patchColors[3 * i + 1] = c[1]; patchColors[3 * i + 2] = c[2];
  }
  patchPoints.geometry.attributes.color.needsUpdate = true;
}

// The surface's indentation: each loaded patch's object indentation w, spread over the surface around the patch's
// contact point by a Gaussian about a patch wide (the largest contribution wins), along the surface normal.
const spread = 0.0007;  // m
function setSurface(frame) {
  if (!surface || !data.patches) return;
  const pos = surface.geometry.attributes.position.array;
  for (const k of displaced) for (let d = 0; d < 3; ++d) pos[3 * k + d] = surfaceRest[3 * k + d];
  displaced = [];
  const loaded = (data.patches[frame] || []).filter((p) => p[2] > 0.05);
  if (loaded.length) {
    biotac.updateMatrixWorld(true);
    objectGroup.updateMatrixWorld(true);
    const toO = new THREE.Matrix4().copy(objectGroup.matrixWorld).invert();
    const pts = loaded.map(([i, , wUm]) => {
      const v = new THREE.Vector3(patchOuter[3 * i], patchOuter[3 * i + 1], patchOuter[3 * i + 2])
        .applyMatrix4(biotac.matrixWorld).applyMatrix4(toO);
      return [v.x, v.y, v.z, wUm * 1e-6];
    });
    const c = pts.reduce((s, p) => [s[0] + p[0], s[1] + p[1], s[2] + p[2]], [0, 0, 0]).map((x) => x / pts.length);
    let radius = 0;
    for (const p of pts) radius = Math.max(radius, Math.hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]));
    radius += 4 * spread + 0.003;
    const n = pos.length / 3, inv = 1 / (2 * spread * spread);
    for (let k = 0; k < n; ++k) {
      const x = surfaceRest[3 * k], y = surfaceRest[3 * k + 1], z = surfaceRest[3 * k + 2];
      if (Math.abs(x - c[0]) > radius || Math.abs(y - c[1]) > radius || Math.abs(z - c[2]) > radius) continue;
      let w = 0;
      for (const p of pts) {
        const d2 = (x - p[0]) ** 2 + (y - p[1]) ** 2 + (z - p[2]) ** 2;
        const v = p[3] * Math.exp(-d2 * inv);
        if (v > w) w = v;
      }
      if (w < 1e-7) continue;
      pos[3 * k] = x - surfaceNormal[3 * k] * w;
      pos[3 * k + 1] = y - surfaceNormal[3 * k + 1] * w;
      pos[3 * k + 2] = z - surfaceNormal[3 * k + 2] * w;
      displaced.push(k);
    }
  }
  surface.geometry.attributes.position.needsUpdate = true;
  surface.geometry.computeVertexNormals();
}

function setArrow(arrow, flat, frame) {
  if (!flat) { arrow.visible = false; return; }
  const F_P = new THREE.Vector3(flat[3 * frame], flat[3 * frame + 1], flat[3 * frame + 2]);
  const mag = F_P.length();
  if (mag < 0.05) { arrow.visible = false; return; }
  // The facet frame in W, and the contact point on the skin over the facet.
  const q_WP = biotac.quaternion.clone().multiply(X_BP.q);
  const p_WP = X_BP.p.clone().applyQuaternion(biotac.quaternion).add(biotac.position);
  const z_P = new THREE.Vector3(0, 0, 1).applyQuaternion(q_WP);
  const contact = p_WP.addScaledVector(z_P, bt.skin_thickness_m);
  const onFinger = F_P.clone().applyQuaternion(q_WP).negate();  // the object's force on the fingertip, W
  const len = Math.max(0.004, mag * arrowScale);
  arrow.position.copy(contact);
  arrow.quaternion.setFromUnitVectors(upY, onFinger.normalize());
  arrow.userData.shaft.scale.set(1, len - 0.003, 1);
  arrow.userData.shaft.position.y = (len - 0.003) / 2;
  arrow.userData.head.position.y = len - 0.0015;
  arrow.visible = true;
}

// ---------------------------------------------------------------- plots, timeline and playback
const skinMap = makeSkinMap(document.getElementById('skinmap'), data, maxPressure, maxDelta);
const plots = makePlots(document.getElementById('plots'), data, (frame) => { pause(); setFrame(frame); });
const slider = document.getElementById('timeline');
slider.max = String(Math.max(0, numFrames - 1));
const clock = document.getElementById('clock');
const phaseText = document.getElementById('phase');
const playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
let current = 0, playing = true, simTime = times[0], lastWall = null, endPause = 0;

function readout(id, value, digits) {
  const el = document.getElementById(id);
  el.dataset.value = value === null || value === undefined ? '' : String(value);
  el.textContent = fmtNum(value, digits);
}

function setFrame(frame) {
  current = Math.max(0, Math.min(numFrames - 1, frame | 0));
  simTime = times[current];
  slider.value = String(current);
  setArm(current);
  setSkin(current);
  setSurface(current);
  setArrow(arrowTrue, data.force_true_P, current);
  setArrow(arrowEst, data.force_est_P, current);
  const at = (name) => (series[name] ? series[name][current] : null);
  readout('readout-t', at('t'), 2);
  readout('readout-F_true', at('F_true'), 3);
  readout('readout-F_est', at('F_est'), 3);
  const vec = (flat) => (flat ? [0, 1, 2].map((k) => flat[3 * current + k].toFixed(2)).join(', ') : '-');
  document.getElementById('readout-FP_true').textContent = vec(data.force_true_P);
  document.getElementById('readout-FP_est').textContent = vec(data.force_est_P);
  readout('readout-indent', at('indent_enc_mm'), 2);
  readout('readout-obj', at('indent_obj_mm'), 2);
  readout('readout-PDC', at('PDC'), 0);
  readout('readout-E17', at('E17'), 0);
  phaseText.textContent = data.phase ? data.phase[current] : 'not recorded';
  phaseText.dataset.value = phaseText.textContent;
  clock.textContent = `${times[current].toFixed(2)} / ${times[numFrames - 1].toFixed(2)} s`;
  plots.setCursor(current);
  render();
}

// The canvas holds two views: the arm on the left, a close-up beside the fingertip on the right (above the skin map).
const split = 0.56;
function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (!renderer) { plots.resize(); return; }
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio()))
    renderer.setSize(w, h, false);
  camera.aspect = (w * split) / Math.max(1, h);
  camera.updateProjectionMatrix();
  plots.resize();
}

function render() {
  if (!renderer) { skinMap.draw(current); return; }
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const mw = Math.round(w * split);
  renderer.setScissorTest(true);
  renderer.setScissor(0, 0, mw, h);
  renderer.setViewport(0, 0, mw, h);
  renderer.setClearColor(0x12161c, 1);
  renderer.clear();
  renderer.render(scene, camera);
  // The close-up: a camera beside the fingertip, looking at the facet's contact along the surface.
  const iw = w - mw, ih = Math.round(h * 0.58);
  const p_WP = X_BP.p.clone().applyQuaternion(biotac.quaternion).add(biotac.position);
  closeCamera.aspect = iw / ih;
  closeCamera.position.set(p_WP.x + 0.02, p_WP.y - 0.075, p_WP.z + 0.022);
  closeCamera.up.set(0, 0, 1);
  closeCamera.lookAt(p_WP.x, p_WP.y, p_WP.z + 0.004);
  closeCamera.updateProjectionMatrix();
  renderer.setScissor(mw, h - ih, iw, ih);
  renderer.setViewport(mw, h - ih, iw, ih);
  renderer.setClearColor(0x1a2029, 1);
  renderer.clear();
  grid.visible = false;
  renderer.render(scene, closeCamera);
  grid.visible = true;
  renderer.setScissorTest(false);
  skinMap.draw(current);
}

function play() { playing = true; playButton.textContent = 'Pause'; lastWall = null; if (current >= numFrames - 1) setFrame(0); }
function pause() { playing = false; playButton.textContent = 'Play'; }
playButton.addEventListener('click', () => (playing ? pause() : play()));
window.addEventListener('keydown', (e) => {
  if (e.code !== 'Space' || e.target !== document.body) return;
  e.preventDefault();
  if (playing) pause(); else play();
});
slider.addEventListener('input', () => { pause(); setFrame(+slider.value); });
controls.addEventListener('change', render);
window.addEventListener('resize', () => { resize(); render(); });

function tick(now) {
  if (playing && numFrames > 1) {
    if (lastWall !== null) {
      // Wall time since the last tick, at most 0.25 s: a stall (the first frames' shader compilation, a background
      // tab) holds the playback instead of skipping through the press.
      const dt = Math.min(0.25, (now - lastWall) / 1000);
      if (endPause > 0) {
        endPause -= dt;
        if (endPause <= 0) setFrame(0);
      } else {
        simTime += dt * +speedSelect.value;
        let f = current;
        while (f + 1 < numFrames && times[f + 1] <= simTime) ++f;
        if (f !== current) setFrame(f);
        if (f >= numFrames - 1) endPause = 1.5;  // a moment on the last frame, then again from the start
      }
    }
    lastWall = now;
  }
  requestAnimationFrame(tick);
}

resize();
setFrame(0);
requestAnimationFrame(tick);

// For the browser test and for scripting from the console: the frames' times and a way to read the state.
window.palpateViewer = {
  ready: true,
  numFrames,
  times,
  frame: () => current,
  playing: () => playing,
  phases: data.phase || null,
};
