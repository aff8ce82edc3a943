// How big the cloud's points are drawn, with no three.js (tests/js/display.test.js).

/**
 * The points' world size: a fixed share of the box diagonal d for small
 * clouds (d/90 alone, d/220 over a mesh), and about their spacing for dense
 * ones, since N samples of a surface of area ~d^2 lie ~d/sqrt(N) apart. A
 * 1M-point cloud is then drawn about a pixel wide rather than 3-4, which
 * software WebGL rasterizes as some 13M fragments (docs/benchmarks.md,
 * "Browser").
 */
export function pointSize(diagonal, count, overMesh) {
  return diagonal / Math.max(overMesh ? 220 : 90, 1.5 * Math.sqrt(count));
}
