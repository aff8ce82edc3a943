// The side panel: parameters mirroring the core's ReconstructOptions and
// FillOptions field for field (same names and defaults as crustfill.h; angles
// are shown in degrees and passed to the core in radians), the view toggles,
// the stats, the progress bar and the error line. DOM only, no three.js and
// no worker: main.js wires it.

const kDeg = Math.PI / 180;

// One entry per field of the core struct, in the header's order.
export const kReconstructFields = [
  { key: 'coconeAngle', label: 'Cocone angle', kind: 'angle', value: 22.5, min: 1, max: 80, step: 0.5,
    hint: 'Half-opening of the cocone around the plane normal to the pole vector' },
  { key: 'boundaryRatio', label: 'Boundary ratio', kind: 'number', value: 1.3, min: 0.1, max: 20, step: 0.1,
    hint: 'A cell with cocone radius > ratio x pole height is a boundary sample' },
  { key: 'boundaryNormalAngle', label: 'Boundary normal angle', kind: 'angle', value: 45, min: 1,
    max: 90, step: 1,
    hint: 'A sample whose pole line turns more than this from most of its neighbours is a boundary sample' },
  { key: 'undersampledEdgeFactor', label: 'Undersampled edge factor', kind: 'number', value: 10, min: 0,
    max: 1000, step: 1,
    hint: 'A candidate longer than this times the spacing at all its vertices spans a gap in the samples: it becomes a hole (0 = off)' },
  { key: 'filterBoundaries', label: 'Filter boundaries', kind: 'bool', value: true,
    hint: 'Keep boundary and undersampled samples from making faces' },
  { key: 'closeGaps', label: 'Close gaps', kind: 'bool', value: true,
    hint: 'Close gaps of the cocone candidates with other Delaunay facets that continue the surface' },
  { key: 'keepGenus', label: 'Keep genus', kind: 'bool', value: false,
    hint: 'The advancing front makes no handles (more holes on noisy scans)' },
];

export const kFillFields = [
  { key: 'strategy', label: 'Strategy', kind: 'select', value: 'neighbours', testid: 'strategy',
    choices: [
      ['angle', 'Angle'],
      ['length', 'Length'],
      ['neighbours', 'Neighbours'],
      ['minweight', 'Min weight'],
    ],
    hint: 'Ear order: smallest angle at v_i, shortest ear edges, smallest normal angles to the '
      + 'neighbours (paper 3.2), or Liepa\'s minimum-weight triangulation' },
  { key: 'maxHoleEdges', label: 'Max hole edges', kind: 'int', value: 50, min: 3, max: 1000000,
    step: 1, testid: 'max-hole-edges', hint: 'Longer loops are boundaries, not holes' },
  { key: 'holeAngleLimit', label: 'Hole angle limit', kind: 'angle', value: 120, min: 1, max: 180,
    step: 1, hint: 'Largest angle between an ear normal and its neighbours, in holes' },
  { key: 'boundaryAngleLimit', label: 'Boundary angle limit', kind: 'angle', value: 30, min: 1,
    max: 180, step: 1, hint: 'The same limit for shape improvement along boundaries' },
  { key: 'improveBoundaries', label: 'Improve boundaries', kind: 'bool', value: true },
  { key: 'refine', label: 'Refine patches', kind: 'bool', value: false },
  { key: 'fair', label: 'Fair patches', kind: 'bool', value: false },
  { key: 'fairWeights', label: 'Fairing weights', kind: 'select', value: 'cotangent',
    choices: [['cotangent', 'Cotangent'], ['uniform', 'Uniform']] },
  { key: 'minWeightMaxEdges', label: 'Min-weight max edges', kind: 'int', value: 200, min: 3,
    max: 100000, step: 1, hint: 'Min weight falls back to ear cutting above this' },
];

export const kStrategies = kFillFields[0].choices.map(([v]) => v);

const kViewFields = [
  { key: 'shading', label: 'Shading', kind: 'select', value: 'smooth',
    choices: [['smooth', 'Smooth'], ['flat', 'Flat']] },
  { key: 'wireframe', label: 'Wireframe', kind: 'bool', value: false },
  { key: 'points', label: 'Points over the mesh', kind: 'bool', value: false,
    hint: 'The input points are always shown until there is a mesh' },
  { key: 'loops', label: 'Boundary loops', kind: 'bool', value: true },
  { key: 'normals', label: 'Pole normals', kind: 'bool', value: false },
];

// Stats rows: data-stat name, label, and how to read it from a run's stats.
const kStatRows = [
  ['points', 'Points', (s) => s.points],
  ['triangles', 'Triangles', (s) => s.triangles],
  ['holes-found', 'Holes found', (s) => s.holesFound],
  ['holes-filled', 'Holes filled', (s) => s.holesFilled],
  ['holes-partial', 'Holes partial', (s) => s.holesPartial],
  ['holes-boundary', 'Boundaries', (s) => s.holesBoundary],
  ['boundary-samples', 'Boundary samples', (s) => s.boundarySamples],
  ['delaunay-ms', 'Delaunay ms', (s) => s.delaunayMs],
  ['poles-ms', 'Poles ms', (s) => s.polesMs],
  ['cocone-ms', 'Cocone ms', (s) => s.coconeMs],
  ['boundary-ms', 'Boundary filter ms', (s) => s.boundaryMs],
  ['manifold-ms', 'Manifold + front ms', (s) => s.manifoldMs],
  ['reconstruct-ms', 'Reconstruct ms', (s) => s.reconstructMs],
  ['fill-ms', 'Fill ms', (s) => s.fillMs],
  ['total-ms', 'Total ms', (s) => s.totalMs],
  ['threads', 'Core threads', (s) => s.threads],
  ['stages', 'Stages run', (s) => s.stagesRun.join(' ')],
];

function el(tag, attrs = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.appendChild(c);
  return e;
}

function fieldControl(field, onChange) {
  let input;
  if (field.kind === 'select') {
    input = el('select', { id: `opt-${field.key}` },
      field.choices.map(([v, label]) => el('option', { value: v, text: label })));
    input.value = field.value;
  } else if (field.kind === 'bool') {
    input = el('input', { id: `opt-${field.key}`, type: 'checkbox' });
    input.checked = field.value;
  } else {
    input = el('input', {
      id: `opt-${field.key}`, type: 'number', min: field.min, max: field.max, step: field.step,
    });
    input.value = String(field.value);
  }
  if (field.testid) input.dataset.testid = field.testid;
  input.addEventListener('change', () => onChange(field.key));
  const unit = field.kind === 'angle' ? ' (°)' : '';
  const label = el('label', { for: input.id, text: field.label + unit });
  if (field.hint) label.title = field.hint;
  const row = el('div', { class: field.kind === 'bool' ? 'row row-bool' : 'row' },
    field.kind === 'bool' ? [input, label] : [label, input]);
  return { row, input };
}

function readField(field, input) {
  if (field.kind === 'select') return input.value;
  if (field.kind === 'bool') return input.checked;
  const v = Number(input.value);
  if (input.value.trim() === '' || !Number.isFinite(v)) {
    throw new Error(`${field.label}: '${input.value}' is not a number`);
  }
  if (field.kind === 'int' && !Number.isInteger(v)) {
    throw new Error(`${field.label}: ${input.value} is not a whole number`);
  }
  if (v < field.min || v > field.max) {
    throw new Error(`${field.label}: ${v} is outside [${field.min}, ${field.max}]`);
  }
  return field.kind === 'angle' ? v * kDeg : v;
}

function section(title, children, cls = '') {
  return el('section', { class: `group ${cls}` }, [el('h2', { text: title }), ...children]);
}

/** A plain number for a stat cell: integers as they are, ms to 0.1. */
export function formatStat(value) {
  if (typeof value === 'string') return value;
  if (!Number.isFinite(value)) return '';
  return Number.isInteger(value) ? String(value) : String(Math.round(value * 10) / 10);
}

/**
 * Builds the panel into `panel` and returns its API.
 * @param handlers {onReconstructChange(key), onFillChange(key), onViewChange(options)}
 */
export function createUi(panel, handlers) {
  const inputs = {};
  const build = (fields, onChange) => fields.map((f) => {
    const { row, input } = fieldControl(f, onChange);
    inputs[f.key] = input;
    return row;
  });
  const readAll = (fields) => {
    const out = {};
    for (const f of fields) out[f.key] = readField(f, inputs[f.key]);
    return out;
  };

  const statCells = {};
  const stats = el('dl', { class: 'stats', dataset: { testid: 'stats' } });
  for (const [name, label] of kStatRows) {
    const dd = el('dd', { dataset: { stat: name }, text: '' });
    statCells[name] = dd;
    stats.appendChild(el('div', { class: 'stat' }, [el('dt', { text: label }), dd]));
  }

  panel.append(
    section('Hole filling', build(kFillFields, (k) => handlers.onFillChange(k))),
    section('Reconstruction', build(kReconstructFields, (k) => handlers.onReconstructChange(k))),
    section('View', build(kViewFields, () => handlers.onViewChange(readAll(kViewFields)))),
    section('Stats', [stats]),
  );

  return {
    reconstructOptions: () => readAll(kReconstructFields),
    fillOptions: () => readAll(kFillFields),
    viewOptions: () => readAll(kViewFields),
    /** Sets a fill field from outside (URL parameters, host pages). */
    setFillValue(key, value) {
      const f = kFillFields.find((x) => x.key === key);
      if (!f) throw new Error(`unknown fill option '${key}'`);
      if (f.kind === 'select' && !f.choices.some(([v]) => v === value)) {
        throw new Error(`${f.label}: '${value}' is not one of ${f.choices.map(([v]) => v).join(', ')}`);
      }
      inputs[key].value = String(value);
      readField(f, inputs[key]); // throws on an out-of-range value
    },
    setStats(s) {
      for (const [name, , get] of kStatRows) statCells[name].textContent = s ? formatStat(get(s)) : '';
    },
    setStat(name, value) {
      statCells[name].textContent = formatStat(value);
    },
  };
}

/**
 * The page chrome around the panel: body state, progress bar with the stage
 * name, run/cancel buttons and the message line by the drop zone.
 */
export function createChrome(doc) {
  const q = (sel) => doc.querySelector(sel);
  const bar = q('.progress .bar');
  const stage = q('.progress .stage');
  const progress = q('.progress');
  const message = q('[data-testid=error]');
  const run = q('[data-testid=run]');
  const cancel = q('[data-testid=cancel]');
  const compare = q('[data-action=compare]');
  const exports = [...doc.querySelectorAll('[data-testid^=export-]')];
  return {
    setState(state) {
      doc.body.dataset.state = state;
      // Finished runs so far (done or error): lets tests wait for the next one.
      if (state === 'done' || state === 'error') {
        doc.body.dataset.runs = String(Number(doc.body.dataset.runs || 0) + 1);
      }
      const busy = state === 'running' || state === 'loading';
      run.disabled = busy;
      compare.disabled = busy;
      cancel.disabled = state !== 'running';
      for (const b of exports) b.disabled = busy;
      if (!busy) progress.classList.remove('active');
    },
    // Touches the DOM only when what it shows changes: every change is a
    // frame to lay out and paint while the run computes.
    setProgress(stageName, fraction) {
      progress.classList.add('active');
      const width = `${Math.round(Math.max(0, Math.min(1, fraction)) * 100)}%`;
      const text = `${stageName} ${Math.round(fraction * 100)}%`;
      if (bar.style.width !== width) bar.style.width = width;
      if (stage.textContent !== text) stage.textContent = text;
    },
    showError(text) {
      message.textContent = text;
      message.classList.remove('notice');
      message.hidden = false;
    },
    showNotice(text) {
      message.textContent = text;
      message.classList.add('notice');
      message.hidden = false;
    },
    clearMessage() {
      message.textContent = '';
      message.hidden = true;
    },
  };
}
