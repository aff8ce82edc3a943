// Flat xyz arrays for display, with no three.js: the bounding box, and the
// coordinates shifted by an origin (the box centre) in double before becoming
// float32, so scans far from (0,0,0) keep their precision on screen. The core
// worker sends both with every input, so the page frames the view and the
// renderer draws the points without another pass or copy.

/** Centre and diagonal of the bounding box of xyz (#P*3). */
export function boundsOf(positions) {
  if (positions.length === 0) return { center: [0, 0, 0], diagonal: 1 };
  // Scalars, not [min, max] arrays indexed in an inner loop: at 1M points
  // this runs cold (once per input) and the arrays cost several times more.
  let x0 = Infinity;
  let y0 = Infinity;
  let z0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  let z1 = -Infinity;
  for (let i = 0; i < positions.length; i += 3) {
    const x = positions[i];
    const y = positions[i + 1];
    const z = positions[i + 2];
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
    if (z < z0) z0 = z;
    if (z > z1) z1 = z;
  }
  const center = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2];
  const diagonal = Math.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2 + (z1 - z0) ** 2) || 1;
  return { center, diagonal };
}

/** xyz - origin as float32 (#P*3). */
export function shiftedFloat32(positions, origin) {
  const out = new Float32Array(positions.length);
  const [ox, oy, oz] = origin;
  for (let i = 0; i < positions.length; i += 3) {
    out[i] = positions[i] - ox;
    out[i + 1] = positions[i + 1] - oy;
    out[i + 2] = positions[i + 2] - oz;
  }
  return out;
}

/** {bounds, points}: the box of positions and positions shifted by its centre. */
export function displayInput(positions) {
  const bounds = boundsOf(positions);
  return { bounds, points: shiftedFloat32(positions, bounds.center) };
}
