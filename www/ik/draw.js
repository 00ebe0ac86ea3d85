// Drawing one frame on the canvas: the workspace, the heat map, the obstacles, the arms and the
// target. Every position goes through the viewport (viewport.js); which joint, limit or obstacle is
// violated comes from the wasm solution, never from geometry redone here.
const WEDGE_R = 0.3; // joint-limit wedge radius (m)
const GRID_STEP = 0.5; // workspace grid (m)
const COLOURS = { network: '100,116,139', ghost: '124,58,237' };

/**
 * Draws a frame. `f`: `{ reach, statics, sceneCircles (x,y,r triples), jointLimit, scene, sol,
 * netSol, ghostSol, heatImage, focused, overlay }`; `sol.obstacleHits` has one 0/1 per obstacle, static
 * ones first; `sol.crossings` 3 flags (links) per circle: static, movable, then the scene's.
 */
export function drawFrame(ctx, vp, dpr, f) {
  const size = vp.size;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, size, size);
  workspace(ctx, vp);
  if (f.heatImage) {
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(f.heatImage, vp.x(-vp.view), vp.y(vp.view), vp.px(2 * vp.view), vp.px(2 * vp.view));
  }
  reachCircle(ctx, vp, f.reach);

  const { sol, scene } = f;
  const statics = f.statics;
  const nStatic = statics.length / 3;
  // Obstacle k is red when a checked point is inside it or a link crosses it (whatever the model).
  const crossed = (k) => sol.crossings?.[3 * k] || sol.crossings?.[3 * k + 1] || sol.crossings?.[3 * k + 2];
  const hit = (k) => sol.obstacleHits[k] || crossed(k);
  const shelf = f.sceneCircles ?? [];
  if (shelf.length) {
    const first = nStatic + scene.dynamic.length;
    const any = Array.from({ length: shelf.length / 3 }, (_, k) => crossed(first + k)).some(Boolean);
    union(ctx, vp, shelf, any ? '#dc2626' : '#475569');
  }
  for (let k = 0; k < nStatic; k++) {
    const [x, y, r] = [statics[3 * k], statics[3 * k + 1], statics[3 * k + 2]];
    circle(ctx, vp.x(x), vp.y(y), vp.px(r), 'rgba(100,116,139,0.28)', hit(k) ? '#dc2626' : '#64748b', 1.5);
    label(ctx, `fixed ${k + 1}`, vp.x(x), vp.y(y) + 4, '#475569', 'center');
  }
  scene.dynamic.forEach(([x, y, r], k) => {
    const sel = scene.selected === k + 1;
    circle(ctx, vp.x(x), vp.y(y), vp.px(r), 'rgba(59,130,246,0.22)', hit(nStatic + k) ? '#dc2626' : '#2563eb', sel ? 3 : 1.5);
    label(ctx, `${k + 1}`, vp.x(x), vp.y(y) + 4, '#1d4ed8', 'center');
    if (sel && f.focused) focusRing(ctx, vp.x(x), vp.y(y), vp.px(r) + 6);
  });

  if (f.overlay) f.overlay(ctx, vp); // under the arms: a path, a stroke, faint hypotheses (ik/overlay.js)

  // Refinement step by step: every iterate up to the one shown, faint, under the main arm.
  if (f.steps) iterates(ctx, vp, f.steps, f.stepIndex);
  // The main arm, then the comparison arms over it, thin and dashed, so both stay visible.
  arm(ctx, vp, sol, null, f.jointLimit);
  if (f.netSol) arm(ctx, vp, f.netSol, COLOURS.network);
  if (f.ghostSol) arm(ctx, vp, f.ghostSol, COLOURS.ghost);
  target(ctx, vp, scene.goal, sol);
  if (scene.selected === 0 && f.focused) focusRing(ctx, vp.x(scene.goal[0]), vp.y(scene.goal[1]), 18);

  // Scale bar.
  ctx.fillStyle = '#334155';
  ctx.fillRect(14, size - 18, vp.px(1), 3);
  label(ctx, '1 m', 14, size - 24, '#334155', 'left');
}

/**
 * A non-convex obstacle made of circles (`x, y, r` triples): its outline, then one fill over all
 * circles, so only the union's boundary shows.
 */
function union(ctx, vp, circles, outline) {
  const path = new Path2D();
  for (let k = 0; 3 * k < circles.length; k++) {
    const [x, y, r] = [vp.x(circles[3 * k]), vp.y(circles[3 * k + 1]), vp.px(circles[3 * k + 2])];
    path.moveTo(x + r, y);
    path.arc(x, y, Math.max(r, 0.5), 0, 2 * Math.PI);
  }
  ctx.strokeStyle = outline;
  ctx.lineWidth = 3;
  ctx.stroke(path);
  ctx.fillStyle = '#cbd5e1';
  ctx.fill(path);
  const [cx, cy] = [circles[0], circles[1]].map((v, i) => (i ? vp.y(v) : vp.x(v)));
  label(ctx, 'shelf', cx, cy + 4, '#334155', 'center');
}

/** Iterates `0..=shown` of a refinement (`steps.points`: 6 per iterate, from wasm): faint, the shown one orange. */
function iterates(ctx, vp, steps, shown) {
  ctx.lineCap = 'round';
  for (let k = 0; k <= shown; k++) {
    const P = steps.points.subarray(6 * k, 6 * k + 6);
    const last = k === shown;
    ctx.strokeStyle = last ? 'rgba(234,88,12,0.9)' : 'rgba(100,116,139,0.28)';
    ctx.lineWidth = last ? 3 : 2;
    ctx.setLineDash(last ? [6, 4] : []);
    ctx.beginPath();
    ctx.moveTo(vp.x(0), vp.y(0));
    for (let j = 0; j < 3; j++) ctx.lineTo(vp.x(P[2 * j]), vp.y(P[2 * j + 1]));
    ctx.stroke();
  }
  ctx.setLineDash([]);
}

function label(ctx, text, x, y, colour, align) {
  ctx.fillStyle = colour;
  ctx.textAlign = align;
  ctx.fillText(text, x, y);
}

/** Grid every 0.5 m, axes with their labels. */
function workspace(ctx, vp) {
  const size = vp.size;
  const n = Math.floor(vp.view / GRID_STEP);
  ctx.lineWidth = 1;
  for (let k = -n; k <= n; k++) {
    const v = k * GRID_STEP;
    ctx.strokeStyle = k === 0 ? '#cbd5e1' : Number.isInteger(v) ? '#e2e8f0' : '#f1f5f9';
    ctx.beginPath();
    ctx.moveTo(vp.x(v), 0);
    ctx.lineTo(vp.x(v), size);
    ctx.moveTo(0, vp.y(v));
    ctx.lineTo(size, vp.y(v));
    ctx.stroke();
  }
  ctx.font = '11px system-ui, sans-serif';
  const ticks = [-3, -2, -1, 1, 2, 3].filter((v) => Math.abs(v) < vp.view);
  for (const v of ticks) label(ctx, `${v} m`, vp.x(v), vp.y(0) + 14, '#94a3b8', 'center');
  for (const v of ticks) label(ctx, `${v}`, vp.x(0) + 5, vp.y(v) + 4, '#94a3b8', 'left');
}

function reachCircle(ctx, vp, reach) {
  ctx.setLineDash([5, 5]);
  ctx.strokeStyle = '#94a3b8';
  ctx.beginPath();
  ctx.arc(vp.x(0), vp.y(0), vp.px(reach), 0, 2 * Math.PI);
  ctx.stroke();
  ctx.setLineDash([]);
  label(ctx, 'reach of the arm', vp.x(reach * Math.SQRT1_2) - 4, vp.y(reach * Math.SQRT1_2) + 4, '#94a3b8', 'right');
}

/** The target (a crosshair) and, when the hand misses it by more than 1 cm, a dashed line. */
function target(ctx, vp, goal, sol) {
  const [gx, gy] = [vp.x(goal[0]), vp.y(goal[1])];
  if (sol.error > 0.01) {
    ctx.setLineDash([3, 3]);
    ctx.strokeStyle = '#dc2626';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(vp.x(sol.points[4]), vp.y(sol.points[5]));
    ctx.lineTo(gx, gy);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  ctx.strokeStyle = '#ea580c';
  ctx.lineWidth = 2.5;
  ctx.beginPath();
  ctx.arc(gx, gy, 10, 0, 2 * Math.PI);
  for (const [dx, dy] of [[-1, 0], [1, 0], [0, -1], [0, 1]]) {
    ctx.moveTo(gx + 15 * dx, gy + 15 * dy);
    ctx.lineTo(gx + 5 * dx, gy + 5 * dy);
  }
  ctx.stroke();
}

/**
 * Draws an arm; `ghost` is an "r,g,b" colour for a dashed comparison arm, or null for the main
 * one, which also gets its joint-limit wedges (`limit`: θmax in radians, or undefined).
 */
function arm(ctx, vp, sol, ghost, limit) {
  const P = sol.points;
  const p = [[0, 0], [P[0], P[1]], [P[2], P[3]], [P[4], P[5]]].map(([x, y]) => [vp.x(x), vp.y(y)]);
  const wedge = vp.px(WEDGE_R);
  if (!ghost && limit !== undefined) {
    // The joint points are the wasm solution's; a link's direction is read from them.
    const world = [[0, 0], [P[0], P[1]], [P[2], P[3]]];
    for (let j = 0; j < 3; j++) {
      // The allowed |θj| ≤ θmax around the previous link's direction (canvas y is down: angles negate).
      const phi = j === 0 ? 0 : Math.atan2(world[j][1] - world[j - 1][1], world[j][0] - world[j - 1][0]);
      const [x, y] = p[j];
      const bad = sol.jointLimit[j];
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.arc(x, y, wedge, -(phi + limit), -(phi - limit));
      ctx.closePath();
      ctx.fillStyle = bad ? 'rgba(220,38,38,0.35)' : 'rgba(22,163,74,0.13)';
      ctx.strokeStyle = bad ? '#dc2626' : 'rgba(22,163,74,0.55)';
      ctx.lineWidth = 1;
      ctx.fill();
      ctx.stroke();
      if (j > 0) {
        // The previous link's direction, continued: θj is measured from here.
        ctx.setLineDash([2, 3]);
        ctx.strokeStyle = 'rgba(30,41,59,0.35)';
        ctx.beginPath();
        ctx.moveTo(x, y);
        ctx.lineTo(x + wedge * Math.cos(phi), y - wedge * Math.sin(phi));
        ctx.stroke();
        ctx.setLineDash([]);
      }
    }
  }
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  ctx.strokeStyle = ghost ? `rgba(${ghost},0.9)` : '#1e293b';
  ctx.lineWidth = ghost ? 3 : 8;
  if (ghost) ctx.setLineDash([9, 5]);
  ctx.beginPath();
  ctx.moveTo(...p[0]);
  for (let j = 1; j < 4; j++) ctx.lineTo(...p[j]);
  ctx.stroke();
  // A link through an obstacle (the whole-arm check, whatever the model was trained on), in red.
  ctx.strokeStyle = '#dc2626';
  for (let j = 0; j < 3; j++) {
    if (!sol.linkCollision?.[j]) continue;
    ctx.beginPath();
    ctx.moveTo(...p[j]);
    ctx.lineTo(...p[j + 1]);
    ctx.stroke();
  }
  ctx.setLineDash([]);
  if (!ghost) {
    // Base: a pedestal under the first joint.
    const [bx, by] = p[0];
    ctx.fillStyle = '#334155';
    ctx.beginPath();
    ctx.moveTo(bx - 11, by + 14);
    ctx.lineTo(bx + 11, by + 14);
    ctx.lineTo(bx + 5, by);
    ctx.lineTo(bx - 5, by);
    ctx.closePath();
    ctx.fill();
  }
  for (let j = 0; j < 4; j++) {
    const bad = j > 0 && sol.pointCollision[j - 1]; // the point itself inside an obstacle
    const limitBad = j < 3 && sol.jointLimit[j];
    const r = ghost ? 3.5 : j === 3 ? 5 : 7;
    if (bad && !ghost) circle(ctx, p[j][0], p[j][1], 13, 'rgba(220,38,38,0.25)', null, 0);
    const fill = bad || limitBad ? '#dc2626' : ghost ? '#fff' : j === 3 ? '#1e293b' : '#fff';
    const stroke = ghost ? `rgb(${ghost})` : bad || limitBad ? '#7f1d1d' : '#1e293b';
    circle(ctx, p[j][0], p[j][1], r, fill, stroke, 2);
  }
}

function circle(ctx, x, y, r, fill, stroke, width) {
  ctx.beginPath();
  ctx.arc(x, y, Math.max(r, 0.5), 0, 2 * Math.PI);
  if (fill) {
    ctx.fillStyle = fill;
    ctx.fill();
  }
  if (stroke && width) {
    ctx.strokeStyle = stroke;
    ctx.lineWidth = width;
    ctx.stroke();
  }
}

function focusRing(ctx, x, y, r) {
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = '#2563eb';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.setLineDash([]);
}
