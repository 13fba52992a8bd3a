// The overlay (fps, frame, sim time, Hs, altitude, cascades) and the sea-state and view panel.
const SEA_FIELDS = ['spectrum', 'wind_speed', 'wind_direction', 'fetch', 'hs', 'tp', 'depth'];

export class Overlay {
  constructor(element) {
    this.element = element;
    this.frameTimes = [];
    this.fps = 0;
  }

  tick(now) {
    this.frameTimes.push(now);
    while (this.frameTimes.length > 2 && now - this.frameTimes[0] > 2000) this.frameTimes.shift();
    const span = this.frameTimes[this.frameTimes.length - 1] - this.frameTimes[0];
    this.fps = span > 0 ? ((this.frameTimes.length - 1) * 1000) / span : 0;
  }

  show({ frame, t, hs, camera, shown, total, mode, source }) {
    const fixed = (x, digits) => (x === null || x === undefined ? '–' : x.toFixed(digits));
    this.element.textContent = [
      `fps      ${fixed(this.fps, 1)}`,
      `frame    ${frame ?? '–'}  (${source})`,
      `sim t    ${fixed(t, 2)} s`,
      `Hs       ${fixed(hs, 2)} m`,
      `altitude ${fixed(camera.position[2], 1)} m`,
      `position ${fixed(camera.position[0], 0)}, ${fixed(camera.position[1], 0)} m`,
      `${cascadeLine(shown, total)}  (${mode})`,
    ].join('\n');
  }
}

// How many of the service's cascades are drawn, and which: "cascades 2 of 3 drawn: #0 #1".
export function cascadeLine(shown, total) {
  const which = shown.length ? `: ${shown.map((c) => `#${c}`).join(' ')}` : '';
  return `cascades ${shown.length} of ${total} drawn${which}`;
}

export function showError(element, message) {
  element.hidden = !message;
  element.textContent = message || '';
}

// Fills the panel from GET /v1/sea and wires it: onSea(fields, token) for apply, onSun(el, az), onMode(m).
export function bindPanel(form, { onSea, onSun, onMode }) {
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    const fields = {};
    for (const name of SEA_FIELDS) {
      const value = form.elements[name].value.trim();
      if (value !== '') fields[name] = name === 'spectrum' ? value : Number(value);
    }
    form.elements.status.value = 'applying…';
    form.elements.status.value = await onSea(fields, form.elements.token.value.trim());
  });
  const sun = () => onSun(Number(form.elements.sun_elevation.value), Number(form.elements.sun_azimuth.value));
  form.elements.sun_elevation.addEventListener('input', sun);
  form.elements.sun_azimuth.addEventListener('input', sun);
  form.elements.mode.addEventListener('change', () => onMode(form.elements.mode.value));
}

export function fillPanel(form, sea, sun) {
  for (const name of SEA_FIELDS) {
    const value = sea[name] ?? sea[`${name}_input`];  // hs and tp are dumped as hs_input, tp_input
    form.elements[name].value = value === null || value === undefined ? '' : String(value);
  }
  form.elements.sun_elevation.value = String(sun[0]);
  form.elements.sun_azimuth.value = String(sun[1]);
}
