// Bounding box of a flat xyz array, with no three.js: the core worker sends
// it with every input so the page frames the view before any geometry exists.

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
