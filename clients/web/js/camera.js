// Fly and orbit controls. The camera is {position: [x, y, z] world m, yaw, pitch (degrees), fov}; the
// controls keep the altitude within [MIN_ALTITUDE, MAX_ALTITUDE] (programs may place it anywhere).
export const MIN_ALTITUDE = 1;
export const MAX_ALTITUDE = 10000;
const clamp = (x, lo, hi) => Math.min(Math.max(x, lo), hi);
const radians = (d) => (d * Math.PI) / 180;

export class Controls {
  constructor(element, camera) {
    this.camera = camera;
    this.mode = 'fly';
    this.keys = new Set();
    this.orbit = { target: [0, 0, 0], distance: 200, azimuth: 180, elevation: 25 };
    let drag = null;
    element.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; element.setPointerCapture(e.pointerId); });
    element.addEventListener('pointerup', () => { drag = null; });
    element.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.rotate((e.clientX - drag[0]) * 0.2, (e.clientY - drag[1]) * 0.2);
      drag = [e.clientX, e.clientY];
    });
    element.addEventListener('wheel', (e) => { e.preventDefault(); this.zoom(Math.exp(e.deltaY * 0.001)); }, { passive: false });
    window.addEventListener('keydown', (e) => { if (e.target === document.body) this.keys.add(e.code); });
    window.addEventListener('keyup', (e) => this.keys.delete(e.code));
  }

  setMode(mode) {
    if (mode === 'orbit') {
      const c = this.camera;
      const distance = clamp(c.position[2] / Math.max(Math.sin(radians(-c.pitch)), 0.2), 10, 20000);
      const ahead = [Math.cos(radians(c.yaw)), Math.sin(radians(c.yaw))];
      const reach = distance * Math.cos(radians(c.pitch));
      this.orbit = { target: [c.position[0] + ahead[0] * reach, c.position[1] + ahead[1] * reach, 0], distance,
        azimuth: c.yaw + 180, elevation: clamp(-c.pitch, 2, 89) };
    }
    this.mode = mode;
  }

  rotate(dx, dy) {
    if (this.mode === 'orbit') {
      this.orbit.azimuth -= dx;
      this.orbit.elevation = clamp(this.orbit.elevation + dy, 0.5, 89);
    } else {
      this.camera.yaw -= dx;
      this.camera.pitch = clamp(this.camera.pitch - dy, -89, 89);
    }
  }

  zoom(factor) {
    if (this.mode === 'orbit') this.orbit.distance = clamp(this.orbit.distance * factor, 5, 20000);
    else this.camera.position[2] = clamp(this.camera.position[2] * factor, MIN_ALTITUDE, MAX_ALTITUDE);
  }

  // Advance by dt seconds of held keys: WASD move, Q/E down/up; speed grows with altitude.
  update(dt) {
    const c = this.camera;
    if (this.mode === 'orbit') {
      const { target, distance, azimuth, elevation } = this.orbit;
      const [a, e] = [radians(azimuth), radians(elevation)];
      c.position = [target[0] + distance * Math.cos(e) * Math.cos(a), target[1] + distance * Math.cos(e) * Math.sin(a),
        clamp(distance * Math.sin(e), MIN_ALTITUDE, MAX_ALTITUDE)];
      c.yaw = azimuth + 180;
      c.pitch = -Math.atan2(c.position[2], distance * Math.cos(e)) * (180 / Math.PI);
      return;
    }
    const speed = (5 + c.position[2]) * dt * (this.keys.has('ShiftLeft') ? 5 : 1);
    const forward = [Math.cos(radians(c.yaw)), Math.sin(radians(c.yaw))];
    const move = (this.keys.has('KeyW') ? 1 : 0) - (this.keys.has('KeyS') ? 1 : 0);
    const side = (this.keys.has('KeyD') ? 1 : 0) - (this.keys.has('KeyA') ? 1 : 0);
    const lift = (this.keys.has('KeyE') ? 1 : 0) - (this.keys.has('KeyQ') ? 1 : 0);
    if (move || side || lift) {
      c.position = [c.position[0] + speed * (move * forward[0] + side * forward[1]),
        c.position[1] + speed * (move * forward[1] - side * forward[0]),
        clamp(c.position[2] + speed * lift, MIN_ALTITUDE, MAX_ALTITUDE)];
    }
  }
}
