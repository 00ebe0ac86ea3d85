// What the path mode and the hypotheses toggle add to a frame, drawn under the arm: the path the
// target follows, a stroke being drawn, and every hypothesis of the network as a faint arm. The
// hypotheses' joint points come from wasm (`Solver.hypothesisPoints`), never from geometry here.

/**
 * Draws the overlay. `o`: `{ trace (flat x, y goals), closed, stroke ([[x, y], ...] while
 * drawing), hypotheses (heads × 6 joint coordinates), chosen (the head drawn as the arm) }`.
 */
export function drawOverlay(ctx, vp, o) {
  if (o.trace?.length) polyline(ctx, vp, o.trace, 'rgba(234,88,12,0.55)', 2, [6, 4], o.closed);
  if (o.stroke?.length > 1) polyline(ctx, vp, o.stroke.flat(), '#ea580c', 3, [], false);
  if (o.hypotheses?.length) hypotheses(ctx, vp, o.hypotheses, o.chosen);
}

function polyline(ctx, vp, flat, colour, width, dash, closed) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineJoin = 'round';
  ctx.setLineDash(dash);
  ctx.beginPath();
  ctx.moveTo(vp.x(flat[0]), vp.y(flat[1]));
  for (let k = 2; k < flat.length; k += 2) ctx.lineTo(vp.x(flat[k]), vp.y(flat[k + 1]));
  if (closed) ctx.closePath();
  ctx.stroke();
  ctx.setLineDash([]);
}

/** Each hypothesis as a thin grey arm from the base, its number at the hand. */
function hypotheses(ctx, vp, points, chosen) {
  const per = 6;
  ctx.font = '10px system-ui, sans-serif';
  ctx.textAlign = 'left';
  for (let h = 0; h * per < points.length; h++) {
    const P = points.subarray ? points.subarray(h * per, (h + 1) * per) : points.slice(h * per, (h + 1) * per);
    const alpha = h === chosen ? 0.5 : 0.3;
    ctx.strokeStyle = `rgba(71,85,105,${alpha})`;
    ctx.lineWidth = 4;
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(vp.x(0), vp.y(0));
    for (let j = 0; j < 3; j++) ctx.lineTo(vp.x(P[2 * j]), vp.y(P[2 * j + 1]));
    ctx.stroke();
    ctx.fillStyle = `rgba(71,85,105,${alpha + 0.3})`;
    for (let j = 0; j < 3; j++) {
      ctx.beginPath();
      ctx.arc(vp.x(P[2 * j]), vp.y(P[2 * j + 1]), 3, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.fillText(`${h + 1}`, vp.x(P[4]) + 6, vp.y(P[5]) - 6);
  }
}
