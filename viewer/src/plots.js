// The plots beside the 3D view: normal force, indentation, PDC and E17 against time, the supervisor's phases shaded,
// and a cursor at the current frame. A click or a drag on a plot moves the cursor (onScrub(frame)).
const phaseShade = { approach: 'rgba(120,140,160,0.10)', press: 'rgba(74,163,255,0.13)', hold: 'rgba(47,191,113,0.15)',
  retract: 'rgba(240,179,90,0.12)', stopped: 'rgba(255,80,80,0.15)' };

export function makePlots(container, data, onScrub) {
  const s = data.series, t = s.t, n = t.length;
  const defs = [
    { title: 'normal force (N)', lines: [
      { key: 'F_des', label: 'F_des', color: '#8b97a6', dash: [5, 4] },
      { key: 'F_model', label: 'skin model', color: '#5fd3e6', width: 1 },
      { key: 'F_true', label: 'true', color: '#2fbf71' },
      { key: 'F_est', label: 'estimated', color: '#ff8c1a' }] },
    { title: 'indentation (mm)', lines: [
      { key: 'indent_enc_mm', label: 'encoders', color: '#4aa3ff' },
      { key: 'indent_obj_mm', label: 'object (true)', color: '#e66bb0' }] },
    { title: 'PDC (counts)', lines: [{ key: 'PDC', label: 'PDC', color: '#c7a4ff' }] },
    { title: 'E17 (counts)', lines: [{ key: 'E17', label: 'E17', color: '#ffd166' }] },
  ];
  const plots = [];
  for (const def of defs) {
    const lines = def.lines.filter((l) => Array.isArray(s[l.key]));
    const div = document.createElement('div');
    div.className = 'plot';
    const canvas = document.createElement('canvas');
    div.appendChild(canvas);
    container.appendChild(div);
    let lo = Infinity, hi = -Infinity;
    for (const l of lines)
      for (const v of s[l.key])
        if (v !== null && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { hi += 0.5; lo -= 0.5; }
    const pad = 0.08 * (hi - lo);
    plots.push({ def, lines, canvas, lo: lo - pad, hi: hi + pad, background: null, id: def.title.split(' ')[0] });
    canvas.dataset.plot = def.title;
    const scrub = (e) => {
      const r = canvas.getBoundingClientRect();
      const p = plots.find((q) => q.canvas === canvas);
      const x = (e.clientX - r.left) * (window.devicePixelRatio || 1);
      const time = p.x0 !== undefined ? t[0] + ((x - p.x0) / (p.x1 - p.x0)) * (t[n - 1] - t[0]) : t[0];
      let best = 0;
      for (let i = 0; i < n; ++i) if (Math.abs(t[i] - time) < Math.abs(t[best] - time)) best = i;
      onScrub(best);
    };
    let dragging = false;
    canvas.addEventListener('pointerdown', (e) => { dragging = true; canvas.setPointerCapture(e.pointerId); scrub(e); });
    canvas.addEventListener('pointermove', (e) => { if (dragging) scrub(e); });
    canvas.addEventListener('pointerup', () => { dragging = false; });
  }
  let cursor = 0;

  function drawBackground(p) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.floor(p.canvas.clientWidth * dpr)), h = Math.max(1, Math.floor(p.canvas.clientHeight * dpr));
    p.canvas.width = w; p.canvas.height = h;
    const bg = document.createElement('canvas');
    bg.width = w; bg.height = h;
    const c = bg.getContext('2d');
    const x0 = 44 * dpr, x1 = w - 8 * dpr, y0 = 18 * dpr, y1 = h - 16 * dpr;
    Object.assign(p, { x0, x1, y0, y1, dpr });
    const X = (v) => x0 + ((v - t[0]) / Math.max(1e-9, t[n - 1] - t[0])) * (x1 - x0);
    const Y = (v) => y1 - ((v - p.lo) / (p.hi - p.lo)) * (y1 - y0);
    p.X = X; p.Y = Y;
    c.fillStyle = '#161b22'; c.fillRect(0, 0, w, h);
    if (data.phase) {
      let start = 0;
      for (let i = 1; i <= n; ++i)
        if (i === n || data.phase[i] !== data.phase[start]) {
          const shade = phaseShade[data.phase[start]];
          if (shade) { c.fillStyle = shade; c.fillRect(X(t[start]), y0, X(t[Math.min(i, n - 1)]) - X(t[start]), y1 - y0); }
          start = i;
        }
    }
    c.strokeStyle = '#2b3440'; c.lineWidth = 1; c.strokeRect(x0, y0, x1 - x0, y1 - y0);
    c.font = `${11 * dpr}px system-ui, sans-serif`; c.fillStyle = '#8b97a6';
    c.textBaseline = 'middle'; c.textAlign = 'right';
    for (let k = 0; k <= 3; ++k) {
      const v = p.lo + (k / 3) * (p.hi - p.lo);
      c.fillText(Math.abs(p.hi - p.lo) >= 30 ? v.toFixed(0) : v.toFixed(1), x0 - 4 * dpr, Y(v));
      c.strokeStyle = 'rgba(139,151,166,0.12)'; c.beginPath(); c.moveTo(x0, Y(v)); c.lineTo(x1, Y(v)); c.stroke();
    }
    c.textAlign = 'center'; c.textBaseline = 'top';
    const span = t[n - 1] - t[0], step = span > 12 ? 2 : span > 5 ? 1 : 0.5;
    for (let v = Math.ceil(t[0] / step) * step; v <= t[n - 1]; v += step)
      c.fillText(v.toFixed(step < 1 ? 1 : 0), X(v), y1 + 2 * dpr);
    c.textAlign = 'left'; c.textBaseline = 'top'; c.fillStyle = '#dfe6ee';
    c.fillText(p.def.title, x0 + 4 * dpr, 2 * dpr);
    let lx = x0 + c.measureText(p.def.title).width + 16 * dpr;
    for (const l of p.lines) {
      const values = s[l.key];
      c.strokeStyle = l.color; c.lineWidth = (l.width || 1.6) * dpr; c.setLineDash((l.dash || []).map((d) => d * dpr));
      c.beginPath();
      let pen = false;
      for (let i = 0; i < n; ++i) {
        const v = values[i];
        if (v === null || !Number.isFinite(v)) { pen = false; continue; }
        if (pen) c.lineTo(X(t[i]), Y(v)); else { c.moveTo(X(t[i]), Y(v)); pen = true; }
      }
      c.stroke(); c.setLineDash([]);
      if (p.lines.length > 1) {
        c.fillStyle = l.color; c.fillRect(lx, 7 * dpr, 10 * dpr, 3 * dpr);
        c.fillStyle = '#8b97a6'; c.fillText(l.label, lx + 13 * dpr, 2 * dpr);
        lx += c.measureText(l.label).width + 26 * dpr;
      }
    }
    if (!p.lines.length) {
      c.fillStyle = '#8b97a6'; c.textAlign = 'center'; c.textBaseline = 'middle';
      c.fillText('not recorded in this folder', (x0 + x1) / 2, (y0 + y1) / 2);
    }
    p.background = bg;
  }

  function draw(p) {
    if (!p.background) drawBackground(p);
    const c = p.canvas.getContext('2d'), dpr = p.dpr;
    c.drawImage(p.background, 0, 0);
    const x = p.X(t[cursor]);
    c.strokeStyle = '#ffffff'; c.lineWidth = 1 * dpr; c.beginPath(); c.moveTo(x, p.y0); c.lineTo(x, p.y1); c.stroke();
    const labels = [];
    for (const l of p.lines) {
      const v = s[l.key][cursor];
      if (v === null || !Number.isFinite(v)) continue;
      c.fillStyle = l.color; c.beginPath(); c.arc(x, p.Y(v), 3 * dpr, 0, 2 * Math.PI); c.fill();
      labels.push([l, v]);
    }
    c.font = `600 ${11 * dpr}px system-ui, sans-serif`; c.textAlign = 'right'; c.textBaseline = 'top';
    let boxW = 0;
    const text = (l, v) => `${l.label} ${Math.abs(v) >= 100 ? v.toFixed(0) : v.toFixed(2)}`;
    for (const [l, v] of labels) boxW = Math.max(boxW, c.measureText(text(l, v)).width);
    if (labels.length) {
      c.fillStyle = 'rgba(14,18,23,0.82)';
      c.fillRect(p.x1 - boxW - 10 * dpr, p.y0 + 2 * dpr, boxW + 8 * dpr, labels.length * 13 * dpr + 4 * dpr);
    }
    let y = p.y0 + 4 * dpr;
    for (const [l, v] of labels.reverse()) {
      c.fillStyle = l.color;
      c.fillText(text(l, v), p.x1 - 4 * dpr, y);
      y += 13 * dpr;
    }
  }

  return {
    setCursor(frame) { cursor = frame; for (const p of plots) draw(p); },
    resize() { for (const p of plots) { p.background = null; draw(p); } },
  };
}
