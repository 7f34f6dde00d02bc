// Keyboard and Gamepad to stick input. The dead-man is Space (or the gamepad's LB, button 4): while it is held
// the page sends its input at the console's command rate and at once on every change; letting go sends one
// input with deadman false, and the console then commands a hold. Losing focus lets go of everything.
const AXES = { KeyW: ['forward', 1], KeyS: ['forward', -1], KeyD: ['right', 1], KeyA: ['right', -1],
               KeyR: ['up', 1], KeyF: ['up', -1], KeyE: ['yaw', 1], KeyQ: ['yaw', -1] };
const DEADZONE = 0.12;

function deadzone(v) { return Math.abs(v) < DEADZONE ? 0 : Math.max(-1, Math.min(1, v)); }

export class InputController {
  constructor(send, onChange) {
    this.send = send;
    this.onChange = onChange;
    this.keys = new Set();
    this.seq = 0;
    this.rateHz = 20;
    this.padHeld = false;
    this.lastSent = null;
    this.lastKeyDownMs = 0;
    addEventListener('keydown', (e) => this.key(e, true));
    addEventListener('keyup', (e) => this.key(e, false));
    addEventListener('blur', () => { this.keys.clear(); this.padHeld = false; this.emit(); });
    this.timer = setInterval(() => this.poll(), 1000 / this.rateHz);
  }

  setRate(hz) {
    clearInterval(this.timer);
    this.rateHz = hz;
    this.timer = setInterval(() => this.poll(), 1000 / hz);
  }

  key(e, down) {
    if (e.target && ['INPUT', 'TEXTAREA'].includes(e.target.tagName)) return;
    if (e.code !== 'Space' && !AXES[e.code]) return;
    e.preventDefault();
    if (e.repeat) return;
    if (down) { this.keys.add(e.code); this.lastKeyDownMs = performance.timeOrigin + performance.now(); }
    else this.keys.delete(e.code);
    this.emit();
  }

  // The stick as the keyboard and the first gamepad give it now.
  sample() {
    const s = { forward: 0, right: 0, up: 0, yaw: 0 };
    for (const k of this.keys) if (AXES[k]) s[AXES[k][0]] += AXES[k][1];
    let pad = false;
    const pads = navigator.getGamepads ? navigator.getGamepads() : [];
    for (const p of pads) {
      if (!p || !p.connected) continue;
      pad = !!(p.buttons[4] && p.buttons[4].pressed);
      if (pad) {
        s.right += deadzone(p.axes[0] || 0);
        s.forward += -deadzone(p.axes[1] || 0);  // the Gamepad API's Y is positive down
        s.yaw += deadzone(p.axes[2] || 0);
        s.up += -deadzone(p.axes[3] || 0);
      }
      break;
    }
    this.padHeld = pad;
    for (const k of Object.keys(s)) s[k] = Math.max(-1, Math.min(1, s[k]));
    return s;
  }

  deadman() { return this.keys.has('Space') || this.padHeld; }

  poll() { this.emit(); }

  // While held: the input now. On letting go: one input with deadman false. Otherwise nothing.
  emit() {
    const s = this.sample();
    const held = this.deadman();
    if (!held && !(this.lastSent && this.lastSent.deadman)) return;
    const msg = { type: 'input', seq: ++this.seq, deadman: held, ...s, t: performance.timeOrigin + performance.now() };
    this.lastSent = msg;
    this.send(msg);
    this.onChange?.(msg);
  }
}
