// The report's 3D viewer: the envelope and its tendons through the ascent frames.
// Data: the JSON in #balloon-data (export/html/viewer.py). three.js comes from the
// page's import map (data: URLs of the vendored modules): nothing is fetched.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Lut } from 'three/addons/math/Lut.js';

const body = document.body;
const status = document.getElementById('viewer-status');

// base64 of zlib-deflated little-endian arrays, inflated by the browser itself.
async function decode(text, Type) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Type(await new Response(stream).arrayBuffer());
}

const data = JSON.parse(document.getElementById('balloon-data').textContent);
const nv = data.nVertices;
const ns = data.nStations;
const frames = data.frames;
const positions = await decode(data.positions, Float32Array);
const station = await decode(data.station, Uint16Array);
const scalars = {};
for (const [key, s] of Object.entries(data.scalars)) {
  const lut = new Lut(s.map === 'viridis' ? 'rainbow' : s.map, 256);
  if (s.map === 'viridis') {
    // Viridis at nine stops (matplotlib's), as the report's figures use it.
    lut.addColorMap('viridis', [[0.0, 0x440154], [0.125, 0x472d7b], [0.25, 0x3b528b],
      [0.375, 0x2c728e], [0.5, 0x21918c], [0.625, 0x28ae80], [0.75, 0x5ec962],
      [0.875, 0xaadc32], [1.0, 0xfde725]]);
    lut.setColorMap('viridis', 256);
  }
  scalars[key] = { ...s, lut, values: await decode(s.values, Float32Array) };
}

const canvas = document.getElementById('viewer-canvas');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
} catch (err) {
  status.textContent = `The 3D viewer could not start WebGL: ${err.message}`;
  body.dataset.viewer = 'error';
  throw err;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf3f4f7);

// One position buffer for the film and the tendons; each frame overwrites it.
const position = new THREE.BufferAttribute(new Float32Array(nv * 3), 3);
position.setUsage(THREE.DynamicDrawUsage);
const colour = new THREE.BufferAttribute(new Float32Array(nv * 3), 3);
colour.setUsage(THREE.DynamicDrawUsage);

const film = new THREE.BufferGeometry();
film.setAttribute('position', position);
film.setAttribute('color', colour);
film.setIndex(new THREE.BufferAttribute(await decode(data.index, Uint32Array), 1));
// Flat shading: one segment per gore, so every gore reads as its own panel.
const filmMaterial = new THREE.MeshLambertMaterial({
  vertexColors: true, flatShading: true, side: THREE.DoubleSide,
  polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
});
const envelope = new THREE.Mesh(film, filmMaterial);
envelope.frustumCulled = false;
scene.add(envelope);

const lines = new THREE.BufferGeometry();
lines.setAttribute('position', position);
lines.setIndex(new THREE.BufferAttribute(await decode(data.tendons, Uint32Array), 1));
// Half-transparent: a hundred tendons meet at the poles and must not hide the film.
const tendons = new THREE.LineSegments(lines, new THREE.LineBasicMaterial({
  color: 0x1b1b1b, transparent: true, opacity: 0.4,
}));
tendons.frustumCulled = false;
scene.add(tendons);

// Frame the tallest and widest shape of the whole ascent.
let height = 0;
let radius = 0;
for (let i = 0; i < positions.length; i += 3) {
  radius = Math.max(radius, Math.hypot(positions[i], positions[i + 1]));
  height = Math.max(height, positions[i + 2]);
}
const size = Math.max(height, 2 * radius);
const camera = new THREE.PerspectiveCamera(35, 1, size / 200, size * 50);
camera.up.set(0, 0, 1);  // the model is Z up (metres), as the USD stage
camera.position.set(1.35 * size, -0.95 * size, 0.65 * height);
scene.add(camera);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(-0.6 * size, 0.4 * size, size);
camera.add(sun);  // light from the viewer's upper left, whatever the orbit
sun.target.position.set(0, 0, height / 2);
scene.add(sun.target);

const controls = new OrbitControls(camera, canvas);
controls.target.set(0, 0, height / 2);
controls.minDistance = size / 20;
controls.maxDistance = size * 20;
controls.update();

const slider = document.getElementById('frame');
const label = document.getElementById('frame-label');
const colourBy = document.getElementById('colour-by');
const play = document.getElementById('play');
const legendBar = document.getElementById('legend-bar');
// Lut redraws the bar with getImageData each time: say so before it asks for the context.
legendBar.getContext('2d', { alpha: false, willReadFrequently: true });
const fmt = new Intl.NumberFormat('en-US', { maximumSignificantDigits: 4 });
let current = frames.length - 1;

function legend(s, f) {
  s.lut.updateCanvas(legendBar);
  document.getElementById('legend-title').textContent = `${s.label} (${s.unit})`;
  const [lo, hi] = s.ranges[f];
  document.getElementById('legend-max').textContent = fmt.format(hi);
  document.getElementById('legend-mid').textContent = fmt.format((lo + hi) / 2);
  document.getElementById('legend-min').textContent = fmt.format(lo);
}

function paint(f) {
  const s = scalars[colourBy.value];
  s.lut.setMin(s.ranges[f][0]).setMax(s.ranges[f][1]);
  legend(s, f);
  const perStation = new Float32Array(ns * 3);
  const c = new THREE.Color();
  for (let j = 0; j < ns; j++) {
    // The legend shows the map's sRGB colours; the renderer works in linear RGB.
    c.copy(s.lut.getColor(s.values[f * ns + j])).convertSRGBToLinear();
    perStation.set([c.r, c.g, c.b], 3 * j);
  }
  const out = colour.array;
  for (let v = 0; v < nv; v++) {
    const k = 3 * station[v];
    out[3 * v] = perStation[k];
    out[3 * v + 1] = perStation[k + 1];
    out[3 * v + 2] = perStation[k + 2];
  }
  colour.needsUpdate = true;
}

function render() {
  renderer.render(scene, camera);
  canvas.dataset.frame = String(current);
  canvas.dataset.colour = colourBy.value;
}

function show(f) {
  current = f;
  position.array.set(positions.subarray(3 * nv * f, 3 * nv * (f + 1)));
  position.needsUpdate = true;
  paint(f);
  const fr = frames[f];
  const kind = f === frames.length - 1 ? 'float' : f === 0 ? 'launch' : 'ascent';
  label.textContent = `${kind}: ${fmt.format(fr.altitude_m)} m, tau = ${fmt.format(fr.tau)}` +
    ` (frame ${f + 1} of ${frames.length})`;
  slider.value = String(f);
  render();
}

function resize() {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (!w || !h) return;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  render();
}

let timer = null;
function stop() {
  if (timer !== null) clearInterval(timer);
  timer = null;
  play.textContent = 'Play';
}
play.addEventListener('click', () => {
  if (timer !== null) { stop(); return; }
  if (current === frames.length - 1) show(0);
  play.textContent = 'Pause';
  timer = setInterval(() => {
    if (current >= frames.length - 1) { stop(); return; }
    show(current + 1);
  }, 250);
});
slider.max = String(frames.length - 1);
slider.addEventListener('input', () => { stop(); show(Number(slider.value)); });
colourBy.addEventListener('change', () => { paint(current); render(); });
controls.addEventListener('change', render);
new ResizeObserver(resize).observe(canvas);

show(current);
resize();
status.textContent = '';
body.dataset.viewer = 'ready';  // the hook tests and automation wait for
