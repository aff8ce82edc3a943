// The default demo: the vertices of the Stanford bunny (public domain, from
// the `bunny` npm package: 1839 points of the decimated scan, whose open base
// and sparse ears give the pipeline real holes and boundaries). Bundled, so
// the page works offline and from file://.
import bunny from 'bunny';

export const kDemoName = 'Stanford bunny (demo)';

export function demoPoints() {
  const out = new Float64Array(bunny.positions.length * 3);
  bunny.positions.forEach((p, i) => out.set(p, 3 * i));
  return out;
}
