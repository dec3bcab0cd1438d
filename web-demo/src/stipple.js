// Dots drawn like the CLI's `--render` (crates/cli/src/render.rs): round antialiased dots of
// one ink on white whose inks multiply where they overlap, with a radius that follows the
// screen-space density of what is drawn.
import * as THREE from 'three';

/** Opacity of one dot at full coverage (the CLI's `DOT_OPACITY`). */
const DOT_OPACITY = 0.85;
/** Automatic radius bounds and factor, in CSS pixels (the CLI's `MIN_AUTO_RADIUS`, ...). */
const MIN_RADIUS = 0.6;
const MAX_RADIUS = 3.0;
const RADIUS_FACTOR = 0.3;
/** The CLI frames a cloud with 5% margins: its extent is 0.9 of the image side. */
const FRAMED_FRACTION = 0.9;

/**
 * The CLI's automatic dot radius `clamp(0.3 * sqrt(area / n), 0.6, 3)` for `n` points on
 * `area` square pixels (3 for no point).
 */
export function autoDotRadius(area, n) {
  if (!(n > 0)) return MAX_RADIUS;
  return Math.min(MAX_RADIUS, Math.max(MIN_RADIUS, RADIUS_FACTOR * Math.sqrt(area / n)));
}

/**
 * Where a cloud lands on screen, from a fixed sample of its points (`sample`, xyz interleaved,
 * in the scene's coordinates): `area`, the image area the CLI would give a picture in which the
 * cloud had this on-screen size (the square whose side the cloud's larger projected extent,
 * clipped to the canvas, fills to 90%), and `inside`, the fraction of the sample in front of the
 * camera and on the canvas (the CLI counts only the points it draws).
 */
export function screenFootprint(camera, sample, width, height) {
  const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).elements;
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, inside = 0;
  const n = sample.length / 3;
  for (let i = 0; i < n; i++) {
    const x = sample[3 * i], y = sample[3 * i + 1], z = sample[3 * i + 2];
    const w = m[3] * x + m[7] * y + m[11] * z + m[15];
    if (!(w > 0)) continue;
    const sx = (m[0] * x + m[4] * y + m[8] * z + m[12]) / w;
    const sy = (m[1] * x + m[5] * y + m[9] * z + m[13]) / w;
    if (sx < -1 || sx > 1 || sy < -1 || sy > 1) continue;
    inside++;
    if (sx < x0) x0 = sx;
    if (sx > x1) x1 = sx;
    if (sy < y0) y0 = sy;
    if (sy > y1) y1 = sy;
  }
  if (inside === 0) return { area: width * height, inside: 0 };
  const side = Math.max(((x1 - x0) / 2) * width, ((y1 - y0) / 2) * height, 1) / FRAMED_FRACTION;
  return { area: side * side, inside: inside / n };
}

/** Every `k`-th point of `positions` (xyz interleaved), at most `max` points. */
export function strideSample(positions, max) {
  const n = positions.length / 3;
  const k = Math.max(1, Math.ceil(n / max));
  const out = new Float32Array(3 * Math.ceil(n / k));
  for (let i = 0, j = 0; i < n; i += k, j++) {
    out[3 * j] = positions[3 * i];
    out[3 * j + 1] = positions[3 * i + 1];
    out[3 * j + 2] = positions[3 * i + 2];
  }
  return out;
}

const VERTEX = `
uniform float pointSize;
void main() {
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
  gl_PointSize = pointSize;
}`;
const FRAGMENT = `
uniform float pointSize;
uniform float radius;
uniform float gain;
uniform vec3 absorb;
void main() {
  float d = length(gl_PointCoord - vec2(0.5)) * pointSize;
  float c = clamp(radius + 0.5 - d, 0.0, 1.0);
  if (c <= 0.0) discard;
  gl_FragColor = vec4(absorb * (c * gain), 1.0);
}`;

/**
 * A material drawing round dots of `color` (0xRRGGBB) that darken what is under them by the
 * CLI's rule (transmittance `1 - 0.85 (1 - ink)` per channel, multiplied); set the radius in
 * device pixels with `setDotRadius`.
 */
export function dotMaterial(color) {
  // The ink's bytes as the CLI uses them (no colour-space conversion).
  const c = { r: ((color >> 16) & 255) / 255, g: ((color >> 8) & 255) / 255, b: (color & 255) / 255 };
  const mat = new THREE.ShaderMaterial({
    uniforms: {
      pointSize: { value: 3 },
      radius: { value: 1 },
      gain: { value: 1 },
      absorb: { value: new THREE.Vector3(DOT_OPACITY * (1 - c.r), DOT_OPACITY * (1 - c.g), DOT_OPACITY * (1 - c.b)) },
    },
    vertexShader: VERTEX,
    fragmentShader: FRAGMENT,
    transparent: true,
    depthTest: false,
    depthWrite: false,
    blending: THREE.CustomBlending,
    blendEquation: THREE.AddEquation,
    blendSrc: THREE.ZeroFactor,
    blendDst: THREE.OneMinusSrcColorFactor,
    // The canvas stays opaque.
    blendSrcAlpha: THREE.ZeroFactor,
    blendDstAlpha: THREE.OneFactor,
  });
  return mat;
}

/** Sets a `dotMaterial`'s radius (device pixels); dots under half a pixel fade instead of shrinking. */
export function setDotRadius(mat, radius) {
  const r = Math.max(radius, 0.5);
  mat.uniforms.radius.value = r;
  mat.uniforms.pointSize.value = Math.ceil(2 * r + 1);
  mat.uniforms.gain.value = Math.min(1, (radius / r) ** 2);
}
