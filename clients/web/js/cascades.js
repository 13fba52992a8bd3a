// Which cascades the screen can resolve: cascade c's longest waves (2 pi / its band's lower edge, from
// /v1/info) must span MIN_PIXELS pixels at the nearest water, about the altitude away. Cascade 0 always
// stays. The viewer asks the stream for these only, and moves the others' slopes into the glint BRDF.
export const MIN_PIXELS = 4;

export function resolvable(cascades, altitude, fov, heightPixels) {
  const pixel = Math.max(Math.abs(altitude), 1) * (2 * Math.tan((fov * Math.PI) / 360)) / heightPixels;
  return cascades
    .filter((c) => c.index === 0 || (2 * Math.PI) / c.band[0] >= MIN_PIXELS * pixel)
    .map((c) => c.index);
}

export function sameSet(a, b) {
  return a.length === b.length && a.every((x, i) => x === b[i]);
}
