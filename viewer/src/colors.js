// Colour scales of the page: pressure (0..1, dark violet to yellow, after matplotlib's inferno) and the electrodes'
// change from rest (-1..1, blue for a drop, grey at rest, red for a rise).
const inferno = [
  [0.0, [0.10, 0.05, 0.25]], [0.25, [0.42, 0.09, 0.43]], [0.5, [0.74, 0.22, 0.33]],
  [0.75, [0.96, 0.50, 0.10]], [1.0, [0.99, 0.92, 0.35]],
];

function interpolate(stops, x) {
  const t = Math.max(0, Math.min(1, x));
  for (let i = 1; i < stops.length; ++i)
    if (t <= stops[i][0]) {
      const [t0, c0] = stops[i - 1], [t1, c1] = stops[i];
      const u = (t - t0) / (t1 - t0);
      return [c0[0] + u * (c1[0] - c0[0]), c0[1] + u * (c1[1] - c0[1]), c0[2] + u * (c1[2] - c0[2])];
    }
  return stops[stops.length - 1][1];
}

export function pressureColor(x) { return interpolate(inferno, x); }

const diverging = [[0.0, [0.15, 0.35, 0.95]], [0.5, [0.62, 0.66, 0.72]], [1.0, [0.95, 0.25, 0.2]]];
export function electrodeColor(x) { return interpolate(diverging, 0.5 + 0.5 * x); }

export function gradientCss(scale) {
  const stops = [];
  for (let i = 0; i <= 8; ++i) {
    const c = scale(i / 8).map((v) => Math.round(v * 255));
    stops.push(`rgb(${c[0]},${c[1]},${c[2]}) ${(i * 12.5).toFixed(1)}%`);
  }
  return `linear-gradient(90deg, ${stops.join(', ')})`;
}
