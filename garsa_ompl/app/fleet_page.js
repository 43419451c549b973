// garsa-ompl fleet page: one reachability matrix per ship class and a map of its places and
// limits. Written for this project; no library, nothing fetched. Coordinates: the map's CRS.
(function () {
  "use strict";
  const doc = JSON.parse(document.getElementById("garsa-fleet").textContent);
  const $ = (id) => document.getElementById(id);
  const matrix = $("matrix"), fmap = $("fleetmap"), tip = $("tip");
  const n = doc.places.length, index = new Map(doc.places.map((p, k) => [p.name, k]));
  const state = { cls: 0, hover: null };
  // rows by class and pair: cell[i * n + j] (both halves: the table is direction-free)
  const cells = doc.classes.map((c) => {
    const grid = new Array(n * n).fill(null);
    for (const r of doc.rows) {
      if (r.ship !== c.name) continue;
      const i = index.get(r.origin), j = index.get(r.destination);
      grid[i * n + j] = r; grid[j * n + i] = r;
    }
    return grid;
  });
  const finite = doc.rows.filter((r) => typeof r.spi === "number").map((r) => r.spi);
  const spiTop = finite.reduce((a, b) => (b > a ? b : a), 1);  // no spread: rows can be millions

  function colour(r) {
    if (!r || !r.reachable) return "#c9ced4";
    return garsaCommon.ramp(r.spi === "inf" ? 1 : Math.min(1, Math.log1p(r.spi) / Math.log1p(spiTop)) * 0.9);
  }
  const size = garsaCommon.size;
  const layout = { x0: 0, y0: 0, cell: 1 };
  let painted = null;  // the class's matrix, drawn once: a hover only adds its outline
  function drawMatrix() {
    const [ctx, w, h] = size(matrix);
    const key = state.cls + ":" + matrix.width + "x" + matrix.height;
    if (painted && painted.key === key) {
      ctx.save(); ctx.setTransform(1, 0, 0, 1, 0, 0); ctx.drawImage(painted.canvas, 0, 0);
      ctx.restore();
      outline(ctx);
      return;
    }
    ctx.clearRect(0, 0, w, h);
    const label = n <= 60 ? 130 : 8;
    const cell = Math.max(0.5, Math.min((w - label - 8) / n, (h - label - 8) / n));
    Object.assign(layout, { x0: label, y0: label, cell });
    const grid = cells[state.cls];
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        if (i === j) continue;
        ctx.fillStyle = colour(grid[i * n + j]);
        ctx.fillRect(label + j * cell, label + i * cell, Math.max(cell - 1, 0.5),
                     Math.max(cell - 1, 0.5));
      }
    }
    if (n <= 60) {
      ctx.fillStyle = "#1d2733"; ctx.font = Math.min(11, Math.max(7, cell * 0.8)) + "px sans-serif";
      doc.places.forEach((p, k) => {
        const name = p.name.length > 16 ? p.name.slice(0, 15) + "\u2026" : p.name;
        ctx.textAlign = "right"; ctx.textBaseline = "middle";
        ctx.fillText(name, label - 4, label + (k + 0.5) * cell);
        ctx.save(); ctx.translate(label + (k + 0.5) * cell, label - 4); ctx.rotate(-Math.PI / 2);
        ctx.textAlign = "left"; ctx.fillText(name, 0, 0); ctx.restore();
      });
    }
    const copy = document.createElement("canvas");
    copy.width = matrix.width; copy.height = matrix.height;
    copy.getContext("2d").drawImage(matrix, 0, 0);
    painted = { key, canvas: copy };
    outline(ctx);
  }
  function outline(ctx) {
    if (!state.hover) return;
    const [i, j] = state.hover, c = layout.cell;
    ctx.strokeStyle = "#e0731e"; ctx.lineWidth = 2;
    ctx.strokeRect(layout.x0 + j * c, layout.y0 + i * c, Math.max(c - 1, 2), Math.max(c - 1, 2));
  }
  function cellAt(px, py) {
    const j = Math.floor((px - layout.x0) / layout.cell), i = Math.floor((py - layout.y0) / layout.cell);
    return i >= 0 && j >= 0 && i < n && j < n && i !== j ? [i, j] : null;
  }
  function rowText(r) {
    if (!r) return "";
    const head = r.origin + " \u2013 " + r.destination + ": ";
    const at = r.limit_lon == null ? "" : " (at " + r.limit_lat.toFixed(5) + ", " + r.limit_lon.toFixed(5) + ")";
    if (!r.reachable) return head + "not reachable: " + r.limit + at;
    const spi = typeof r.spi === "number" ? r.spi.toFixed(2) : r.spi;
    return head + "route " + r.route_rank + ", SPI " + spi + ", min DWC " + r.min_dwc_m.toFixed(1) +
      " m, " + (r.length_m / 1000).toFixed(2) + " km; limit: " + r.limit + at;
  }
  // -- the map: an equirectangular view of lon/lat (or the map's metres) --------------------
  const cosLat = doc.geographic ? Math.cos((doc.places.reduce((a, p) => a + p.y, 0) / n) * Math.PI / 180) : 1;
  function extent() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (const c of doc.classes) for (const ring of c.outline) for (const p of ring) add(p[0], p[1]);
    for (const p of doc.places) add(p.x, p.y);
    return [x0, y0, x1, y1];
  }
  const ext = extent();
  function project(w, h) {
    const sx = (ext[2] - ext[0]) * cosLat || 1, sy = ext[3] - ext[1] || 1;
    const s = 0.94 * Math.min(w / sx, h / sy);
    const ox = w / 2 - s * cosLat * (ext[0] + ext[2]) / 2, oy = h / 2 + s * (ext[1] + ext[3]) / 2;
    return (x, y) => [ox + s * cosLat * x, oy - s * y];
  }
  let mapPainted = null;  // the class's water, limits and places, drawn once a class
  function drawMap() {
    const [ctx, w, h] = size(fmap), P = project(w, h), c = doc.classes[state.cls];
    const key = state.cls + ":" + fmap.width + "x" + fmap.height;
    if (mapPainted && mapPainted.key === key) {
      ctx.save(); ctx.setTransform(1, 0, 0, 1, 0, 0); ctx.drawImage(mapPainted.canvas, 0, 0);
      ctx.restore();
      routeOf(ctx, P);
      return;
    }
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = "#dcebf7"; ctx.strokeStyle = "#4a6378"; ctx.lineWidth = 0.7;
    ctx.beginPath();
    for (const ring of c.outline) {
      ring.forEach((p, k) => { const q = P(p[0], p[1]); if (k === 0) ctx.moveTo(q[0], q[1]); else ctx.lineTo(q[0], q[1]); });
      ctx.closePath();
    }
    ctx.fill("evenodd"); ctx.stroke();
    const grid = cells[state.cls];
    const drawn = new Set();
    for (const r of grid) {  // the class's limits, each place once: red where not made
      if (!r || r.limit_lon == null) continue;
      const at = r.limit_lon + "," + r.limit_lat + "," + r.reachable;
      if (drawn.has(at)) continue;
      drawn.add(at);
      const q = P(r.limit_lon, r.limit_lat);
      ctx.strokeStyle = r.reachable ? "#e0731e" : "#c62828"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(q[0] - 4, q[1] - 4); ctx.lineTo(q[0] + 4, q[1] + 4);
      ctx.moveTo(q[0] + 4, q[1] - 4); ctx.lineTo(q[0] - 4, q[1] + 4); ctx.stroke();
    }
    ctx.font = "11px sans-serif"; ctx.textBaseline = "bottom";
    doc.places.forEach((p) => {
      const q = P(p.x, p.y);
      ctx.fillStyle = "#1a4f7a"; ctx.beginPath(); ctx.arc(q[0], q[1], 4, 0, 2 * Math.PI); ctx.fill();
      if (n <= 40) { ctx.fillStyle = "#111"; ctx.fillText(p.name, q[0] + 5, q[1] - 2); }
    });
    const copy = document.createElement("canvas");
    copy.width = fmap.width; copy.height = fmap.height;
    copy.getContext("2d").drawImage(fmap, 0, 0);
    mapPainted = { key, canvas: copy };
    routeOf(ctx, P);
  }
  function routeOf(ctx, P) {  // the hovered pair's route, over the painted map
    if (!state.hover) return;
    const r = cells[state.cls][state.hover[0] * n + state.hover[1]];
    if (!r || !r.geometry || !r.geometry.length) return;
    ctx.strokeStyle = "#7b2cbf"; ctx.lineWidth = 3; ctx.beginPath();
    r.geometry.forEach((p, k) => { const q = P(p[0], p[1]); if (k === 0) ctx.moveTo(q[0], q[1]); else ctx.lineTo(q[0], q[1]); });
    ctx.stroke();
  }
  function select(k) {
    state.cls = k; state.hover = null;
    document.querySelectorAll("#classes button").forEach((b, i) => b.setAttribute("aria-pressed", i === k ? "true" : "false"));
    $("matrix-title").textContent = "Reachability of class " + doc.classes[k].name;
    drawMatrix(); drawMap();
  }
  document.querySelectorAll("#classes button").forEach((b, k) => b.addEventListener("click", () => select(k)));
  function hover(px, py) {
    const at = cellAt(px, py);
    state.hover = at;
    if (at) {
      const r = cells[state.cls][at[0] * n + at[1]];
      tip.textContent = rowText(r);
      tip.style.display = "block";
      tip.style.left = Math.min(px + 14, matrix.clientWidth - 40) + "px";
      tip.style.top = (matrix.offsetTop + py + 14) + "px";
      $("matrix-read").textContent = rowText(r);
    } else {
      tip.style.display = "none";
    }
    drawMatrix(); drawMap();
  }
  matrix.addEventListener("pointermove", (e) => {
    const r = matrix.getBoundingClientRect();
    hover(e.clientX - r.left, e.clientY - r.top);
  });
  matrix.addEventListener("pointerleave", () => { tip.style.display = "none"; });
  window.addEventListener("resize", () => { drawMatrix(); drawMap(); });
  select(0);
  window.garsaFleet = { doc, state, select, hover, layout, cells, rowText };
})();
