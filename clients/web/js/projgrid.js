// The projected grid (paper section 4; Johanson 2004), float64, the twin of
// service/whitecap/render/projgrid.py (tests/render/projected_grid_vectors.json holds both to the same
// numbers). Render space is world space shifted so the eye sits above the horizontal origin.
import { invert, multiply, transform, vec3 } from './mat4.js';

export const PITCH_LIMIT = 89.9;
const UNIT_SQUARE = [[0, 0], [1, 0], [0, 1], [1, 1]];
const FRUSTUM_EDGES = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
const MIN_W = 1e-9;
const PULLS = [0.0, 0.25, 0.5, 0.75, 0.9, 1.0];
const WIDEN = [[1, 1], [1, -1], [-1, 1], [-1, -1]];
const radians = (d) => (d * Math.PI) / 180;

export function clipPlanes(altitude) {
  const height = Math.max(Math.abs(altitude), 1.0);
  return [Math.min(Math.max(0.02 * height, 0.05), 50.0), Math.min(Math.max(20000.0 * height, 5000.0), 5.0e6)];
}

export function basis(yaw, pitch) {
  const psi = radians(yaw);
  const theta = radians(Math.max(-PITCH_LIMIT, Math.min(PITCH_LIMIT, pitch)));
  const forward = [Math.cos(theta) * Math.cos(psi), Math.cos(theta) * Math.sin(psi), Math.sin(theta)];
  const right = [Math.sin(psi), -Math.cos(psi), 0];
  return { forward, right, up: vec3.cross(right, forward) };
}

export function look(eye, forward, upHint) {
  const f = vec3.normalize(forward);
  const r = vec3.normalize(vec3.cross(f, upHint));
  const u = vec3.cross(r, f);
  const back = vec3.scale(f, -1);
  return Float64Array.of(
    r[0], r[1], r[2], -vec3.dot(r, eye),
    u[0], u[1], u[2], -vec3.dot(u, eye),
    back[0], back[1], back[2], -vec3.dot(back, eye),
    0, 0, 0, 1,
  );
}

export function perspective(fov, aspect, near, far) {
  const f = 1 / Math.tan(radians(fov) / 2);
  return Float64Array.of(
    f / aspect, 0, 0, 0,
    0, f, 0, 0,
    0, 0, (far + near) / (near - far), (2 * far * near) / (near - far),
    0, 0, -1, 0,
  );
}

export function unproject(inverse, ndc) {
  const h = transform(inverse, [ndc[0], ndc[1], ndc[2], 1]);
  return [h[0] / h[3], h[1] / h[3], h[2] / h[3]];
}

export function frustumCorners(inverse) {
  return Array.from({ length: 8 }, (_, i) => unproject(inverse, [(i & 1) * 2 - 1, ((i >> 1) & 1) * 2 - 1, ((i >> 2) & 1) * 2 - 1]));
}

export function boundedPoints(corners, bounds) {
  const points = corners.filter((c) => bounds.lower <= c[2] && c[2] <= bounds.upper);
  for (const [a, b] of FRUSTUM_EDGES) {
    const pa = corners[a];
    const pb = corners[b];
    const dz = pb[2] - pa[2];
    for (const level of [bounds.lower, bounds.upper]) {
      if (dz !== 0) {
        const s = (level - pa[2]) / dz;
        if (s >= 0 && s <= 1) points.push(vec3.add(pa, vec3.scale(vec3.sub(pb, pa), s)));
      }
    }
  }
  return points;
}

export function projectorEyeAndAim(eye, yaw, pitch, bounds, far) {
  const { forward } = basis(yaw, pitch);
  const ahead = [Math.cos(radians(yaw)), Math.sin(radians(yaw)), 0];
  const lift = Math.max(0.25 * (bounds.upper - bounds.lower), 1.0);
  const height = Math.max(Math.abs(eye[2]), bounds.upper + lift);
  const pEye = [eye[0], eye[1], height];
  const down = [forward[0], forward[1], -Math.abs(forward[2])];
  const along = Math.min(height / Math.max(-down[2], MIN_W), far);
  const hit = vec3.add(pEye, vec3.scale(down, along));
  const front = vec3.add(pEye, vec3.scale(ahead, 4 * height));
  const aim = vec3.mix(front, hit, Math.abs(forward[2]));
  aim[2] = 0;
  return { pEye, aim };
}

export function widened(points, reach) {
  return points.flatMap((p) => WIDEN.map(([sx, sy]) => [p[0] + reach * sx, p[1] + reach * sy, 0]));
}

export function aimedProjector(pEye, aim, yaw, points, reach, projection) {
  const ahead = [Math.cos(radians(yaw)), Math.sin(radians(yaw)), 0];
  const below = [pEye[0], pEye[1], 0];
  const flat = widened(points, reach);
  let view = null;
  for (const pull of PULLS) {
    view = look(pEye, vec3.sub(vec3.mix(aim, below, pull), pEye), ahead);
    const viewProjection = multiply(projection, view);
    if (flat.every((p) => transform(viewProjection, [p[0], p[1], p[2], 1])[3] > MIN_W)) return view;
  }
  return view;
}

export function rangeMatrix(points, projectorViewProjection, reach) {
  if (points.length === 0) return null;
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  let any = false;
  for (const p of widened(points, reach)) {
    const clip = transform(projectorViewProjection, [p[0], p[1], p[2], 1]);
    if (clip[3] <= MIN_W) continue;
    const x = clip[0] / clip[3];
    const y = clip[1] / clip[3];
    [x0, y0, x1, y1] = [Math.min(x0, x), Math.min(y0, y), Math.max(x1, x), Math.max(y1, y)];
    any = true;
  }
  if (!any) return null;
  return Float64Array.of(x1 - x0, 0, 0, x0, 0, y1 - y0, 0, y0, 0, 0, 1, 0, 0, 0, 0, 1);
}

export function basePlaneCorners(projector, level = 0) {
  return UNIT_SQUARE.map(([u, v]) => {
    const a = transform(projector, [u, v, -1, 1]);
    const b = transform(projector, [u, v, 1, 1]);
    const d = b.map((x, i) => x - a[i]);
    const t = (a[3] * level - a[2]) / (d[2] - d[3] * level);
    return a.map((x, i) => x + t * d[i]);
  });
}

// camera: {position: [x, y, z], yaw, pitch, fov, aspect}; bounds: {lower, upper, reach}.
export function projectedGrid(camera, bounds) {
  const [near, far] = clipPlanes(camera.position[2]);
  const eye = [0, 0, camera.position[2]];
  const { forward, up } = basis(camera.yaw, camera.pitch);
  const view = look(eye, forward, up);
  const projection = perspective(camera.fov, camera.aspect, near, far);
  const viewProjection = multiply(projection, view);
  const inverse = invert(viewProjection);
  const points = boundedPoints(frustumCorners(inverse), bounds);
  const { pEye, aim } = projectorEyeAndAim(eye, camera.yaw, camera.pitch, bounds, far);
  const projectorView = aimedProjector(pEye, aim, camera.yaw, points, bounds.reach, projection);
  const projectorViewProjection = multiply(projection, projectorView);
  const range = rangeMatrix(points, projectorViewProjection, bounds.reach);
  const projector = range === null ? null : multiply(invert(projectorViewProjection), range);
  const corners = projector === null ? null : basePlaneCorners(projector);
  const topLeft = unproject(inverse, [-1, 1, -1]);
  return {
    near, far, view, projection, viewProjection, projectorEye: pEye, projectorView, projectorViewProjection,
    range, projector, corners, rSafe: vec3.length(vec3.sub(topLeft, eye)),
  };
}
