// The skin map: the fingertip seen from the object, along -z_P (the facet's normal), with each skin patch facing
// that way drawn as a dot coloured by its contact pressure and the 19 electrodes as labelled rings coloured by their
// change from rest. The tip is on the right (y_P), x_P up.
import * as THREE from 'three';
import { pressureColor, electrodeColor } from './colors.js';

export function makeSkinMap(canvas, data, maxPressure, maxDelta) {
  const bt = data.biotac;
  const X = bt.X_BP;
  const p_BP = new THREE.Vector3(X[0], X[1], X[2]);
  const q_PB = new THREE.Quaternion(X[4], X[5], X[6], X[3]).normalize().invert();
  const z_P_in_B = new THREE.Vector3(0, 0, 1).applyQuaternion(q_PB.clone().invert());
  const toP = (x, y, z) => new THREE.Vector3(x, y, z).sub(p_BP).applyQuaternion(q_PB);
  const patches = [];
  if (data.mesh) {
    const m = data.mesh;
    for (let i = 0; i < m.patches; ++i) {
      const n = new THREE.Vector3(m.normal_B[3 * i], m.normal_B[3 * i + 1], m.normal_B[3 * i + 2]);
      if (n.dot(z_P_in_B) < 0.2) continue;
      const p = toP(m.position_B_m[3 * i], m.position_B_m[3 * i + 1], m.position_B_m[3 * i + 2]);
      patches.push({ i, u: p.y, v: p.x });
    }
  }
  const electrodes = [];
  for (let e = 0; e < 19; ++e) {
    const ep = bt.electrode_position_B_m, en = bt.electrode_normal_B;
    const n = new THREE.Vector3(en[3 * e], en[3 * e + 1], en[3 * e + 2]);
    const p = toP(ep[3 * e], ep[3 * e + 1], ep[3 * e + 2]);
    electrodes.push({ e, u: p.y, v: p.x, facing: n.dot(z_P_in_B) });
  }
  const all = patches.concat(electrodes.filter((e) => e.facing > 0));
  let u0 = Infinity, u1 = -Infinity, v0 = Infinity, v1 = -Infinity;
  for (const p of all) { u0 = Math.min(u0, p.u); u1 = Math.max(u1, p.u); v0 = Math.min(v0, p.v); v1 = Math.max(v1, p.v); }
  const pressure = new Float32Array(data.mesh ? data.mesh.patches : 0);

  function draw(frame) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.floor(canvas.clientWidth * dpr)), h = Math.max(1, Math.floor(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    const c = canvas.getContext('2d');
    c.fillStyle = '#161b22'; c.fillRect(0, 0, w, h);
    c.font = `${11 * dpr}px system-ui, sans-serif`; c.fillStyle = '#dfe6ee'; c.textBaseline = 'top'; c.textAlign = 'left';
    c.fillText('skin seen from the object (facet frame; tip to the right)', 8 * dpr, 6 * dpr);
    if (!Number.isFinite(u0)) return;
    const pad = 22 * dpr;
    const s = Math.min((w - 2 * pad) / (u1 - u0), (h - 2 * pad - 12 * dpr) / (v1 - v0));
    const cx = w / 2 - s * (u0 + u1) / 2, cy = h / 2 + 8 * dpr + s * (v0 + v1) / 2;
    const U = (u) => cx + s * u, V = (v) => cy - s * v;
    pressure.fill(0);
    if (data.patches && data.patches[frame]) for (const [i, kPa] of data.patches[frame]) pressure[i] = kPa;
    const r = Math.max(1.5 * dpr, 0.00042 * s);
    for (const p of patches) {
      const kPa = pressure[p.i];
      if (kPa > 0) {
        const col = pressureColor(Math.min(1, kPa / maxPressure)).map((x) => Math.round(255 * x));
        c.fillStyle = `rgb(${col[0]},${col[1]},${col[2]})`;
      } else {
        c.fillStyle = '#3a3430';
      }
      c.beginPath(); c.arc(U(p.u), V(p.v), r, 0, 2 * Math.PI); c.fill();
    }
    if (!data.mesh) {
      c.fillStyle = '#8b97a6'; c.textAlign = 'center';
      c.fillText('skin pressures not recorded in this folder', w / 2, h - 16 * dpr);
    }
    const delta = data.electrodes ? data.electrodes.delta : null;
    c.textAlign = 'center'; c.textBaseline = 'middle'; c.font = `600 ${9 * dpr}px system-ui, sans-serif`;
    for (const e of electrodes) {
      if (e.facing <= 0) continue;
      const x = U(e.u), y = V(e.v);
      const d = delta ? delta[frame * 19 + e.e] : 0;
      const col = electrodeColor(d / maxDelta).map((v) => Math.round(255 * v));
      c.lineWidth = 2.5 * dpr;
      c.strokeStyle = delta ? `rgb(${col[0]},${col[1]},${col[2]})` : '#8b97a6';
      c.beginPath(); c.arc(x, y, 7 * dpr, 0, 2 * Math.PI); c.stroke();
      c.fillStyle = '#ffffff';
      c.fillText(`${e.e + 1}`, x, y);
    }
  }
  return { draw };
}
