// garsa-ompl pages: what every page's script shares (inlined before it; no library, nothing
// fetched). garsaCommon.ramp(t): a viridis-like colour for t in [0, 1]; garsaCommon.size(canvas):
// the canvas's backing store at the device's pixel ratio, its context and CSS size;
// garsaCommon.projection(canvas, view): local metres <-> the canvas's pixels for a view
// (centre cx, cy in m; scale in pixels per metre; y up).
window.garsaCommon = (function () {
  "use strict";
  const PALETTE = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function ramp(t) {
    const x = Math.max(0, Math.min(1, t)) * (PALETTE.length - 1);
    const i = Math.min(PALETTE.length - 2, Math.floor(x)), f = x - i;
    const a = PALETTE[i], b = PALETTE[i + 1];
    return "rgb(" + a.map((v, k) => Math.round(v + f * (b[k] - v))).join(",") + ")";
  }
  function size(canvas) {
    const r = window.devicePixelRatio || 1, w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * r) || canvas.height !== Math.round(h * r)) {
      canvas.width = Math.round(w * r);
      canvas.height = Math.round(h * r);
    }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(r, 0, 0, r, 0, 0);
    return [ctx, w, h];
  }
  function projection(canvas, view) {
    return {
      toScreen: (x, y) => [canvas.clientWidth / 2 + (x - view.cx) * view.scale,
                           canvas.clientHeight / 2 - (y - view.cy) * view.scale],
      fromScreen: (px, py) => [view.cx + (px - canvas.clientWidth / 2) / view.scale,
                               view.cy - (py - canvas.clientHeight / 2) / view.scale],
    };
  }
  return { ramp, size, projection };
})();
