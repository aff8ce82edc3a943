// Flat xyz arrays for display, with no three.js: the bounding box, and the
// coordinates shifted by an origin (the box centre) in double before becoming
// float32, so scans far from (0,0,0) keep their precision on screen. The core
// worker sends both with every input, so the page frames the view and the
// renderer draws the points without another pass or copy.

/** Centre and diagonal of the bounding box of xyz (#P*3). */
export function boundsOf(positions) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let k = 0; k < 3; ++k) {
      const v = positions[i + k];
      if (v < min[k]) min[k] = v;
      if (v > max[k]) max[k] = v;
    }
  }
  if (positions.length === 0) return { center: [0, 0, 0], diagonal: 1 };
  const center = [0, 1, 2].map((k) => (min[k] + max[k]) / 2);
  const diagonal = Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]) || 1;
  return { center, diagonal };
}

/** xyz - origin as float32 (#P*3). */
export function shiftedFloat32(positions, origin) {
  const out = new Float32Array(positions.length);
  for (let i = 0; i < positions.length; i += 3) {
    out[i] = positions[i] - origin[0];
    out[i + 1] = positions[i + 1] - origin[1];
    out[i + 2] = positions[i + 2] - origin[2];
  }
  return out;
}

/** {bounds, points}: the box of positions and positions shifted by its centre. */
export function displayInput(positions) {
  const bounds = boundsOf(positions);
  return { bounds, points: shiftedFloat32(positions, bounds.center) };
}
