// The one world ↔ pixel transform: the workspace [-VIEW, VIEW]² (metres, y up) drawn in a square
// canvas. Pure: it is given the canvas's client rectangle and answers in client pixels (pointer
// events, tests) or canvas CSS pixels (drawing, origin at the canvas's top left).
export class Viewport {
  /** `view`: half-width of the workspace (m); `rect`: `{ left, top, width }` in client pixels. */
  constructor(view, rect = { left: 0, top: 0, width: 1 }) {
    this.view = view;
    this.set(rect);
  }

  set({ left, top, width }) {
    this.left = left;
    this.top = top;
    this.size = width;
    this.scale = width / (2 * this.view); // CSS px per metre
    return this;
  }

  /** Canvas CSS x of world x (m). */
  x(x) {
    return (x + this.view) * this.scale;
  }

  /** Canvas CSS y of world y (m); y grows upwards in the world, downwards on screen. */
  y(y) {
    return (this.view - y) * this.scale;
  }

  /** A length in metres as CSS px. */
  px(m) {
    return m * this.scale;
  }

  /** Client pixels → world `[x, y]` (m). */
  toWorld(clientX, clientY) {
    return [(clientX - this.left) / this.scale - this.view, this.view - (clientY - this.top) / this.scale];
  }

  /** World (m) → client pixels `{ x, y }`. */
  toClient(x, y) {
    return { x: this.left + this.x(x), y: this.top + this.y(y) };
  }
}
