// The compare view's grid, shared by the page (labels) and the renderer
// (viewports), so both place panel i in the same cell.

/**
 * Viewports in CSS pixels, row-major from the top left: one for the single
 * view (panels = 0 or 1), else a grid of `panels` cells.
 */
export function viewportsOf(width, height, panels) {
  const n = Math.max(1, panels);
  const cols = n <= 1 ? 1 : n <= 2 ? 2 : Math.ceil(Math.sqrt(n));
  const rows = Math.ceil(n / cols);
  const out = [];
  for (let i = 0; i < n; ++i) {
    const c = i % cols;
    const r = Math.floor(i / cols);
    const x0 = Math.round((c * width) / cols);
    const x1 = Math.round(((c + 1) * width) / cols);
    const y0 = Math.round((r * height) / rows);
    const y1 = Math.round(((r + 1) * height) / rows);
    out.push({ x: x0, y: y0, width: x1 - x0, height: y1 - y0 });
  }
  return out;
}

/**
 * The camera that frames a box of diagonal `diagonal` centred on the origin
 * from a three-quarter view (fov in degrees): the page's fit-to-view, and the
 * render worker's for a cloud it drew before the page knew its box, so both
 * put the camera in the same place.
 */
export function fitView(diagonal, fov) {
  const distance = diagonal / 2 / Math.sin((fov * Math.PI) / 360);
  const [x, y, z] = [0.55, 0.4, 1];
  // The box's half diagonal overestimates the bounding sphere: frame a bit tighter.
  const scale = (0.85 * distance) / Math.sqrt(x * x + y * y + z * z);
  return {
    position: [x * scale, y * scale, z * scale],
    target: [0, 0, 0],
    near: distance / 100,
    far: distance * 10,
  };
}
