// garsa-ompl report page: pan/zoom map of the route network coloured by DWC, the ranked
// routes with their W(s) profiles, the planned path and its trajectory. Written for this
// project; no library, nothing fetched. Coordinates in the data are local metres.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("garsa-data").textContent);
  const $ = (id) => document.getElementById(id);
  const map = $("map"), tip = $("tip"), profile = $("profile"), speed = $("speed");
  const view = { cx: 0, cy: 0, scale: 1 };  // centre (m) and pixels per metre
  const state = { selected: 0, marker: null, layers: { water: true, ridge: true, routes: true,
                  paths: true, refused: false, traffic: true } };
  const PALETTE = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const wmax = data.xi > 0 ? data.xi : 1;  // colours saturate at xi

  function colour(w) {  // DWC (m) -> viridis-like colour, saturating at xi
    const t = Math.max(0, Math.min(1, w / wmax)) * (PALETTE.length - 1);
    const i = Math.min(PALETTE.length - 2, Math.floor(t)), f = t - i;
    const a = PALETTE[i], b = PALETTE[i + 1];
    return "rgb(" + a.map((v, k) => Math.round(v + f * (b[k] - v))).join(",") + ")";
  }

  function size(canvas) {  // backing store at the device's pixel ratio
    const r = window.devicePixelRatio || 1, w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * r) || canvas.height !== Math.round(h * r)) {
      canvas.width = Math.round(w * r);
      canvas.height = Math.round(h * r);
    }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(r, 0, 0, r, 0, 0);
    return [ctx, w, h];
  }

  function toScreen(x, y) {
    return [map.clientWidth / 2 + (x - view.cx) * view.scale,
            map.clientHeight / 2 - (y - view.cy) * view.scale];
  }
  function fromScreen(px, py) {
    return [view.cx + (px - map.clientWidth / 2) / view.scale,
            view.cy - (py - map.clientHeight / 2) / view.scale];
  }
  function mapCoords(x, y) {  // local metres -> the map's own coordinates, as text
    if (data.lonlat) {
      const a = data.lonlat;
      const lon = a[0][0] + a[0][1] * x + a[0][2] * y, lat = a[1][0] + a[1][1] * x + a[1][2] * y;
      return lat.toFixed(5) + "\u00b0, " + lon.toFixed(5) + "\u00b0";
    }
    return ((x + data.offset[0]) / 1000).toFixed(3) + " km, " +
           ((y + data.offset[1]) / 1000).toFixed(3) + " km";
  }

  function reset() {
    const b = data.bounds, w = map.clientWidth || 600, h = map.clientHeight || 400;
    view.cx = (b[0] + b[2]) / 2;
    view.cy = (b[1] + b[3]) / 2;
    view.scale = 0.95 * Math.min(w / Math.max(b[2] - b[0], 1), h / Math.max(b[3] - b[1], 1));
  }

  function polyline(ctx, xs, ys) {
    ctx.beginPath();
    for (let i = 0; i < xs.length; i++) {
      const p = toScreen(xs[i], ys[i]);
      if (i === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]);
    }
    ctx.stroke();
  }

  function arrow(ctx, at, dir) {  // a lane's traffic direction (radians from +x) at a point
    const p = toScreen(at[0], at[1]), ux = Math.cos(dir), uy = -Math.sin(dir), L = 22;
    ctx.beginPath();
    ctx.moveTo(p[0] - ux * L, p[1] - uy * L); ctx.lineTo(p[0] + ux * L, p[1] + uy * L);
    ctx.moveTo(p[0] + ux * L, p[1] + uy * L);
    ctx.lineTo(p[0] + ux * (L - 9) - uy * 7, p[1] + uy * (L - 9) + ux * 7);
    ctx.moveTo(p[0] + ux * L, p[1] + uy * L);
    ctx.lineTo(p[0] + ux * (L - 9) + uy * 7, p[1] + uy * (L - 9) - ux * 7);
    ctx.stroke();
  }
  function polygon(ctx, rings) {  // flat [x0, y0, x1, y1, ...] rings, filled even-odd
    ctx.beginPath();
    for (const ring of rings) {
      for (let i = 0; i < ring.length; i += 2) {
        const p = toScreen(ring[i], ring[i + 1]);
        if (i === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]);
      }
      ctx.closePath();
    }
    ctx.fill("evenodd"); ctx.stroke();
  }

  function scaleBar(ctx, w, h) {
    const target = 120 / view.scale;  // metres in ~120 px
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((k) => k * p).filter((v) => v <= target).pop() || p;
    const px = len * view.scale, x0 = 12, y0 = h - 14;
    ctx.fillStyle = "rgba(255,255,255,0.8)";
    ctx.fillRect(x0 - 6, y0 - 18, px + 12, 26);
    ctx.strokeStyle = "#111"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + px, y0); ctx.stroke();
    ctx.fillStyle = "#111"; ctx.font = "11px sans-serif";
    ctx.fillText(len >= 1000 ? len / 1000 + " km" : len + " m", x0, y0 - 5);
  }

  function drawMap() {
    const [ctx, w, h] = size(map);
    ctx.clearRect(0, 0, w, h);
    if (state.layers.water) {
      ctx.fillStyle = "#dcebf7"; ctx.strokeStyle = "#4a6378"; ctx.lineWidth = 0.8;
      for (const part of data.water) polygon(ctx, part);
    }
    if (state.layers.refused) {
      ctx.fillStyle = "rgba(215,48,39,0.35)"; ctx.strokeStyle = "rgba(150,20,20,0.8)";
      ctx.lineWidth = 0.6;
      for (const area of data.refused) polygon(ctx, area.rings);
    }
    if (state.layers.traffic && data.traffic) {
      ctx.fillStyle = "rgba(77,146,33,0.22)"; ctx.strokeStyle = "rgba(39,100,25,0.9)";
      ctx.lineWidth = 0.8;
      for (const area of data.traffic) polygon(ctx, area.rings);
    }
    if (state.layers.ridge) {
      const r = data.ridge, brk = new Set(r.brk);
      ctx.lineWidth = 2.5; ctx.lineCap = "round";
      for (let i = 1; i < r.x.length; i++) {
        if (brk.has(i)) continue;
        ctx.strokeStyle = colour(Math.min(r.w[i - 1], r.w[i]));
        const a = toScreen(r.x[i - 1], r.y[i - 1]), b = toScreen(r.x[i], r.y[i]);
        ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      }
    }
    if (state.layers.routes) {
      data.routes.forEach((rt, k) => {
        if (k === state.selected) return;
        ctx.strokeStyle = "rgba(90,90,90,0.55)"; ctx.lineWidth = 2;
        polyline(ctx, rt.x, rt.y);
      });
      const rt = data.routes[state.selected];
      if (rt) { ctx.strokeStyle = "#e0731e"; ctx.lineWidth = 4.5; polyline(ctx, rt.x, rt.y); }
    }
    if (state.layers.paths) {
      ctx.setLineDash([7, 4]);
      for (const path of data.paths) {
        ctx.strokeStyle = path.colour; ctx.lineWidth = 2.2; polyline(ctx, path.x, path.y);
      }
      ctx.setLineDash([]);
    }
    for (const [p, label] of [[data.start, "start"], [data.goal, "goal"]]) {
      const s = toScreen(p[0], p[1]);
      ctx.fillStyle = label === "start" ? "#1a9850" : "#d73027";
      ctx.beginPath(); ctx.arc(s[0], s[1], 6, 0, 2 * Math.PI); ctx.fill();
    }
    if (state.marker) {
      const s = toScreen(state.marker[0], state.marker[1]);
      ctx.strokeStyle = "#000"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(s[0], s[1], 8, 0, 2 * Math.PI); ctx.stroke();
    }
    if (state.layers.traffic && data.traffic) {  // lane directions, over the routes
      ctx.strokeStyle = "rgba(39,100,25,0.95)"; ctx.lineWidth = 2.5; ctx.lineCap = "round";
      for (const area of data.traffic) if (area.lane) arrow(ctx, area.c, area.d);
    }
    scaleBar(ctx, w, h);
  }

  // -- profiles ------------------------------------------------------------------------------
  const prof = { s0: 0, s1: 1, w1: 1 };
  function drawProfile() {
    const [ctx, w, h] = size(profile), rt = data.routes[state.selected];
    ctx.clearRect(0, 0, w, h);
    if (!rt) return;
    const pad = [44, 10, 10, 24];  // left, right, top, bottom
    prof.s1 = Math.max(rt.ps[rt.ps.length - 1], 1);
    prof.w1 = Math.max(data.xi * 1.2, ...rt.pw);
    const X = (s) => pad[0] + (s / prof.s1) * (w - pad[0] - pad[1]);
    const Y = (v) => h - pad[3] - (v / prof.w1) * (h - pad[2] - pad[3]);
    ctx.strokeStyle = "#999"; ctx.setLineDash([4, 3]); ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X(0), Y(data.xi)); ctx.lineTo(X(prof.s1), Y(data.xi)); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
    ctx.fillText("xi " + data.xi + " m", X(0) + 4, Y(data.xi) - 3);
    ctx.fillText("W (m)", 2, pad[2] + 8);
    ctx.fillText("0", pad[0] - 12, h - pad[3]);
    ctx.fillText(Math.round(prof.w1) + "", 2, pad[2] + 22);
    ctx.fillText((prof.s1 / 1000).toFixed(2) + " km", w - 60, h - 6);
    ctx.strokeStyle = "#e0731e"; ctx.lineWidth = 2;
    ctx.beginPath();
    rt.ps.forEach((s, i) => { if (i === 0) ctx.moveTo(X(s), Y(rt.pw[i])); else ctx.lineTo(X(s), Y(rt.pw[i])); });
    ctx.stroke();
    if (state.profileAt != null) {
      ctx.strokeStyle = "#000"; ctx.beginPath();
      ctx.moveTo(X(state.profileAt), pad[2]); ctx.lineTo(X(state.profileAt), h - pad[3]); ctx.stroke();
    }
    prof.X = X; prof.pad = pad; prof.w = w;
  }

  function drawSpeed() {
    if (!speed || !data.trajectory) return;
    const [ctx, w, h] = size(speed), tr = data.trajectory, pad = [44, 10, 10, 24];
    ctx.clearRect(0, 0, w, h);
    const t1 = Math.max(tr.t[tr.t.length - 1], 1), v1 = Math.max(...tr.v, 0.1) * 1.1;
    const X = (t) => pad[0] + (t / t1) * (w - pad[0] - pad[1]);
    const Y = (v) => h - pad[3] - (v / v1) * (h - pad[2] - pad[3]);
    ctx.strokeStyle = "#7570b3"; ctx.lineWidth = 2; ctx.beginPath();
    tr.t.forEach((t, i) => { if (i === 0) ctx.moveTo(X(t), Y(tr.v[i])); else ctx.lineTo(X(t), Y(tr.v[i])); });
    ctx.stroke();
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
    ctx.fillText("m/s", 2, pad[2] + 8);
    ctx.fillText(v1.toFixed(1), 2, pad[2] + 22);
    ctx.fillText(Math.round(t1) + " s", w - 50, h - 6);
  }

  function drawClearance() {
    const canvas = $("clearance");
    if (!canvas || !data.paths.length) return;
    const [ctx, w, h] = size(canvas), pad = [44, 10, 10, 24];
    ctx.clearRect(0, 0, w, h);
    const s1 = Math.max(...data.paths.map((p) => p.cs[p.cs.length - 1]), 1);
    const c1 = Math.max(data.xi * 1.2, ...data.paths.map((p) => Math.max(...p.cc)));
    const X = (s) => pad[0] + (s / s1) * (w - pad[0] - pad[1]);
    const Y = (v) => h - pad[3] - (Math.max(v, 0) / c1) * (h - pad[2] - pad[3]);
    ctx.strokeStyle = "#999"; ctx.setLineDash([4, 3]); ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X(0), Y(data.xi)); ctx.lineTo(X(s1), Y(data.xi)); ctx.stroke();
    ctx.setLineDash([]);
    for (const p of data.paths) {
      ctx.strokeStyle = p.colour; ctx.lineWidth = 1.8; ctx.beginPath();
      p.cs.forEach((s, i) => { if (i === 0) ctx.moveTo(X(s), Y(p.cc[i])); else ctx.lineTo(X(s), Y(p.cc[i])); });
      ctx.stroke();
    }
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
    ctx.fillText("m", 2, pad[2] + 8);
    ctx.fillText(Math.round(c1) + "", 2, pad[2] + 22);
    ctx.fillText("xi " + data.xi + " m", X(0) + 4, Y(data.xi) - 3);
    ctx.fillText((s1 / 1000).toFixed(2) + " km", w - 60, h - 6);
  }

  function pointAt(rt, s) {  // the route's point (m) at arc position s (m)
    const i = Math.max(1, rt.s.findIndex((v) => v >= s));
    const j = i === -1 || i >= rt.s.length ? rt.s.length - 1 : i;
    const a = rt.s[j - 1], b = rt.s[j], f = b > a ? (s - a) / (b - a) : 0;
    return [rt.x[j - 1] + f * (rt.x[j] - rt.x[j - 1]), rt.y[j - 1] + f * (rt.y[j] - rt.y[j - 1])];
  }

  // -- hover ---------------------------------------------------------------------------------
  function nearest(xs, ys, px, py) {
    let best = -1, bd = Infinity;
    for (let i = 0; i < xs.length; i++) {
      const p = toScreen(xs[i], ys[i]), d = (p[0] - px) ** 2 + (p[1] - py) ** 2;
      if (d < bd) { bd = d; best = i; }
    }
    return [best, Math.sqrt(bd)];
  }
  function inside(rings, x, y) {  // even-odd rule over flat [x0, y0, x1, y1, ...] rings
    let odd = false;
    for (const r of rings) {
      for (let i = 0, j = r.length - 2; i < r.length; j = i, i += 2) {
        if ((r[i + 1] > y) !== (r[j + 1] > y) &&
            x < ((r[j] - r[i]) * (y - r[i + 1])) / (r[j + 1] - r[i + 1]) + r[i]) odd = !odd;
      }
    }
    return odd;
  }
  function showTip(text, px, py) {
    tip.textContent = text;
    tip.style.display = "block";
    tip.style.left = Math.min(px + 14, map.clientWidth - 10) + "px";
    tip.style.top = (py + 14) + "px";
  }
  function hover(px, py) {
    const rt = data.routes[state.selected];
    let hit = null;
    if (rt && state.layers.routes) {
      const [i, d] = nearest(rt.x, rt.y, px, py);
      if (i >= 0 && d <= 8) hit = ["route " + rt.rank + ": DWC " + rt.w[i].toFixed(1) + " m", rt.x[i], rt.y[i]];
    }
    if (!hit && state.layers.ridge) {
      const r = data.ridge, [i, d] = nearest(r.x, r.y, px, py);
      if (i >= 0 && d <= 8) hit = ["DWC " + r.w[i].toFixed(1) + " m", r.x[i], r.y[i]];
    }
    if (!hit && state.layers.traffic && data.traffic) {
      const p = fromScreen(px, py);
      const area = data.traffic.find((a) => inside(a.rings, p[0], p[1]));
      if (area) hit = [area.why, p[0], p[1]];
    }
    if (!hit && state.layers.refused) {
      const p = fromScreen(px, py);
      const area = data.refused.find((a) => inside(a.rings, p[0], p[1]));
      if (area) hit = ["not navigable: " + area.why, p[0], p[1]];
    }
    if (hit) {
      showTip(hit[0] + " \u00b7 " + mapCoords(hit[1], hit[2]), px, py);
    } else {
      tip.style.display = "none";
    }
    const p = fromScreen(px, py);
    $("cursor").textContent = mapCoords(p[0], p[1]);
  }

  // -- interaction ---------------------------------------------------------------------------
  let drag = null;
  map.addEventListener("pointerdown", (e) => {
    drag = [e.clientX, e.clientY, view.cx, view.cy];
    map.setPointerCapture(e.pointerId);
    map.style.cursor = "grabbing";
  });
  map.addEventListener("pointermove", (e) => {
    const r = map.getBoundingClientRect();
    if (drag) {
      view.cx = drag[2] - (e.clientX - drag[0]) / view.scale;
      view.cy = drag[3] + (e.clientY - drag[1]) / view.scale;
      drawMap();
    }
    hover(e.clientX - r.left, e.clientY - r.top);
  });
  map.addEventListener("pointerup", () => { drag = null; map.style.cursor = "grab"; });
  map.addEventListener("pointerleave", () => { tip.style.display = "none"; });
  function zoom(factor, px, py) {
    const before = fromScreen(px, py);
    view.scale *= factor;
    const after = fromScreen(px, py);
    view.cx += before[0] - after[0];
    view.cy += before[1] - after[1];
    drawMap();
  }
  map.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = map.getBoundingClientRect();
    zoom(Math.exp(-e.deltaY * 0.0015), e.clientX - r.left, e.clientY - r.top);
  }, { passive: false });
  map.addEventListener("keydown", (e) => {
    const step = 60 / view.scale, keys = { ArrowLeft: [-step, 0], ArrowRight: [step, 0],
                                            ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (keys[e.key]) { view.cx += keys[e.key][0]; view.cy += keys[e.key][1]; drawMap(); }
    else if (e.key === "+" || e.key === "=") zoom(1.25, map.clientWidth / 2, map.clientHeight / 2);
    else if (e.key === "-") zoom(0.8, map.clientWidth / 2, map.clientHeight / 2);
    else return;
    e.preventDefault();
  });
  $("zoom-in").addEventListener("click", () => zoom(1.25, map.clientWidth / 2, map.clientHeight / 2));
  $("zoom-out").addEventListener("click", () => zoom(0.8, map.clientWidth / 2, map.clientHeight / 2));
  $("zoom-reset").addEventListener("click", () => { reset(); drawMap(); });
  for (const name of Object.keys(state.layers)) {
    const box = $("layer-" + name);
    if (box) box.addEventListener("change", () => { state.layers[name] = box.checked; drawMap(); });
  }

  profile.addEventListener("pointermove", (e) => {
    const rt = data.routes[state.selected];
    if (!rt || !prof.X) return;
    const r = profile.getBoundingClientRect();
    const s = Math.max(0, Math.min(prof.s1, ((e.clientX - r.left) - prof.pad[0]) /
                                   (prof.w - prof.pad[0] - prof.pad[1]) * prof.s1));
    state.profileAt = s;
    state.marker = pointAt(rt, s);
    let k = 0;
    while (k < rt.ps.length - 1 && rt.ps[k + 1] <= s) k++;
    $("profile-read").textContent = "s = " + (s / 1000).toFixed(2) + " km, W = " +
      rt.pw[k].toFixed(1) + " m";
    drawProfile(); drawMap();
  });
  profile.addEventListener("pointerleave", () => {
    state.profileAt = null; state.marker = null; drawProfile(); drawMap();
  });

  function selectRoute(k) {
    state.selected = k;
    document.querySelectorAll("#routes tbody tr").forEach((tr, i) => {
      tr.classList.toggle("selected", i === k);
      tr.querySelector("button").setAttribute("aria-pressed", i === k ? "true" : "false");
    });
    const rt = data.routes[k];
    $("profile-title").textContent = "W(s) of route " + rt.rank + " (min " + rt.min.toFixed(1) +
      " m, SPI " + rt.spi + ")";
    drawProfile(); drawMap();
  }
  document.querySelectorAll("#routes tbody button").forEach((b, i) => {
    b.addEventListener("click", () => selectRoute(i));
  });

  // legend
  (function legend() {
    const c = $("legend-bar"), [ctx, w, h] = size(c);
    for (let i = 0; i < w; i++) { ctx.fillStyle = colour((i / w) * wmax); ctx.fillRect(i, 0, 1, h); }
  })();

  function redraw() { drawMap(); drawProfile(); drawSpeed(); drawClearance(); }
  window.addEventListener("resize", redraw);
  reset();
  selectRoute(0);
  drawSpeed();
  drawClearance();
  window.garsa = { data, view, state, toScreen, fromScreen, selectRoute, redraw,
                   profileSignature: () => data.routes[state.selected].pw.reduce((a, b) => a + b, 0) };
})();
