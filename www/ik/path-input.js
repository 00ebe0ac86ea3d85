// The path mode's pointer and keys on the canvas (ik/input.js asks it first): a stroke drawn
// with the mouse or a finger becomes the drawn path, Space plays or pauses, `,` and `.` step. A
// mixin over PathMode; what it needs of it: `el`, `active`, `shape`, `result`, `playing`, `at`,
// `version`, `moves()`, `setPlaying()`, `seek()`, and the fields `stroke`, `strokeId`, `drawn`.
import { extendStroke, resample } from './path.js';

const HIT_PX = 12; // as ik/input.js: which press is on an obstacle

export const PathInput = (Base) =>
  class extends Base {
    /** A press in path mode: starts a stroke on a drawn path; returns whether it took the press. */
    pointerDown(e) {
      if (!this.active) return false;
      const vp = this.el.viewport();
      const w = vp.toWorld(e.clientX, e.clientY);
      if (this.shape === 'drawn') {
        this.stroke = [w];
        this.strokeId = e.pointerId;
        this.setPlaying(false);
        this.el.ui.canvas.setPointerCapture(e.pointerId);
        e.preventDefault();
        this.el.schedule();
        return true;
      }
      // The target follows the path; a still obstacle can be dragged as usual.
      const scene = this.el.scene;
      const hit = scene.hit(w, HIT_PX / vp.scale);
      const took = this.moves(scene) || !hit || hit.handle === 0;
      if (took && e.pointerType === 'mouse') this.el.ui.canvas.focus({ preventScroll: true }); // for Space, `,` and `.`
      return took;
    }

    pointerMove(e) {
      if (!this.stroke || e.pointerId !== this.strokeId) return false;
      if (extendStroke(this.stroke, this.el.viewport().toWorld(e.clientX, e.clientY))) this.el.schedule();
      return true;
    }

    /** A stroke cancelled (the browser took the pointer) is dropped. */
    pointerCancel(e) {
      if (this.stroke && e.pointerId === this.strokeId) this.stroke = null;
      this.el.schedule();
    }

    pointerUp(e) {
      if (!this.stroke || e.pointerId !== this.strokeId) return;
      const goals = resample(this.stroke);
      this.stroke = null;
      if (goals) {
        this.drawn = goals;
        this.version += 1;
        this.seek(0);
      }
      this.el.schedule();
    }

    /** Whether a touch on the canvas is the path's (drawing), so the page must not scroll. */
    takesTouch() {
      return this.shape === 'drawn';
    }

    /**
     * Keys on the canvas in path mode: Space plays or pauses, `,` and `.` step back and forward
     * (the slider takes arrows too); the arrows keep moving the selected obstacle.
     */
    key(e) {
      if (!this.active || !this.result) return false;
      if (e.key === ' ') this.setPlaying(!this.playing);
      else if (e.key === ',' || e.key === '.') this.seek(this.at + (e.key === ',' ? -1 : 1));
      else return false;
      return true;
    }
  };
