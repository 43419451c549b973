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
  const wmax = data.xi > 0 ? data.xi : 1;  // colours saturate at xi
  // DWC (m) -> viridis-like colour, saturating at xi; a canvas at the device's pixel ratio
  const colour = (w) => garsaCommon.ramp(w / wmax), size = garsaCommon.size;

  const { toScreen, fromScreen } = garsaCommon.projection(map, view);
  function lonlat(x, y) {  // local metres -> [lon, lat] (degrees), bilinear on the page's grid
    const g = data.lonlat, n = g.n;
    const fx = (x - g.x0) / g.dx, fy = (y - g.y0) / g.dy;  // off the chart: extrapolated
    const i = Math.max(0, Math.min(Math.floor(fx), n - 1));
    const j = Math.max(0, Math.min(Math.floor(fy), n - 1));
    const tx = fx - i, ty = fy - j, k = j * (n + 1) + i;
    const out = [];
    for (const v of [g.lon, g.lat]) {
      const a = v[k], b = v[k + 1], c = v[k + n + 1], d = v[k + n + 2];
      out.push((a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty);
    }
    return out;
  }
  function mapCoords(x, y) {  // local metres -> the map's own coordinates, as text
    if (data.lonlat) {
      const [lon, lat] = lonlat(x, y);  // 6 decimals: 0.1 m
      return lat.toFixed(6) + "\u00b0, " + lon.toFixed(6) + "\u00b0";
    }
    return ((x + data.offset[0]) / 1000).toFixed(3) + " km, " +
           ((y + data.offset[1]) / 1000).toFixed(3) + " km";
  }

  // -- spatial index: points in square buckets (metres), for hover at any zoom -------------
  function bucketIndex(xs, ys) {
    const b = data.bounds, span = Math.max(b[2] - b[0], b[3] - b[1], 1);
    const size = Math.max(span / 512, 1), nx = Math.ceil((b[2] - b[0]) / size) + 1;
    const ny = Math.ceil((b[3] - b[1]) / size) + 1, buckets = new Map();
    for (let i = 0; i < xs.length; i++) {
      const key = Math.floor((ys[i] - b[1]) / size) * nx + Math.floor((xs[i] - b[0]) / size);
      let list = buckets.get(key);
      if (!list) { list = []; buckets.set(key, list); }
      list.push(i);
    }
    return { size, nx, ny, buckets, x0: b[0], y0: b[1], xs, ys };
  }
  function nearestIndexed(ix, x, y, radius) {  // nearest point within radius (m), or -1
    const r = Math.ceil(radius / ix.size);
    const ci = Math.floor((x - ix.x0) / ix.size), cj = Math.floor((y - ix.y0) / ix.size);
    let best = -1, bd = radius * radius;
    if ((2 * r + 1) ** 2 > ix.buckets.size) {  // zoomed far out: scan the filled buckets
      for (const list of ix.buckets.values()) {
        for (const k of list) {
          const d = (ix.xs[k] - x) ** 2 + (ix.ys[k] - y) ** 2;
          if (d <= bd) { bd = d; best = k; }
        }
      }
      return best;
    }
    for (let j = Math.max(0, cj - r); j <= Math.min(ix.ny - 1, cj + r); j++) {
      for (let i = Math.max(0, ci - r); i <= Math.min(ix.nx - 1, ci + r); i++) {
        const list = ix.buckets.get(j * ix.nx + i);
        if (!list) continue;
        for (const k of list) {
          const d = (ix.xs[k] - x) ** 2 + (ix.ys[k] - y) ** 2;
          if (d <= bd) { bd = d; best = k; }
        }
      }
    }
    return best;
  }
  function ringsBox(rings) {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const r of rings) {
      for (let i = 0; i < r.length; i += 2) {
        if (r[i] < x0) x0 = r[i]; if (r[i] > x1) x1 = r[i];
        if (r[i + 1] < y0) y0 = r[i + 1]; if (r[i + 1] > y1) y1 = r[i + 1];
      }
    }
    return [x0, y0, x1, y1];
  }
  const ridgeIndex = bucketIndex(data.ridge.x, data.ridge.y), routeIndex = [];
  const boxes = { water: data.water.map(ringsBox), refused: data.refused.map((a) => ringsBox(a.rings)),
                  traffic: (data.traffic || []).map((a) => ringsBox(a.rings)) };

  // -- level of detail: the ridge's segments, every 2^k-th sample (each segment the least
  // DWC it spans), grouped by colour so that one stroke draws a colour -------------------------
  const BINS = 32, levels = [];
  function ridgeLevel(k) {
    if (levels[k]) return levels[k];
    const r = data.ridge, step = 1 << k, starts = r.brk.concat([r.x.length]);
    const groups = Array.from({ length: BINS }, () => []);
    for (let p = 0; p + 1 < starts.length; p++) {
      const a = starts[p], b = starts[p + 1] - 1;
      for (let i = a; i < b; i += step) {
        const j = Math.min(i + step, b);
        let w = Infinity;
        for (let m = i; m <= j; m++) if (r.w[m] < w) w = r.w[m];
        const bin = Math.min(BINS - 1, Math.max(0, Math.floor((w / wmax) * (BINS - 1))));
        groups[bin].push(r.x[i], r.y[i], r.x[j], r.y[j]);
      }
    }
    levels[k] = groups.map((g) => Float64Array.from(g));
    return levels[k];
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
  function visible(box) {  // does a box (m) meet the view?
    const a = fromScreen(0, map.clientHeight), b = fromScreen(map.clientWidth, 0);
    return box[2] >= a[0] && box[0] <= b[0] && box[3] >= a[1] && box[1] <= b[1];
  }
  function polygon(ctx, rings) {  // flat [x0, y0, x1, y1, ...] rings, filled even-odd
    const hw = map.clientWidth / 2, hh = map.clientHeight / 2, s = view.scale;
    ctx.beginPath();
    for (const ring of rings) {
      let lx = Infinity, ly = Infinity;
      for (let i = 0; i < ring.length; i += 2) {
        const px = hw + (ring[i] - view.cx) * s, py = hh - (ring[i + 1] - view.cy) * s;
        if (i === 0) ctx.moveTo(px, py);
        else if (Math.abs(px - lx) + Math.abs(py - ly) >= 0.5 || i + 2 >= ring.length) {
          ctx.lineTo(px, py);  // vertices closer than half a pixel to the last one are skipped
        } else continue;
        lx = px; ly = py;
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
      data.water.forEach((part, k) => { if (visible(boxes.water[k])) polygon(ctx, part); });
    }
    if (state.layers.refused) {
      ctx.fillStyle = "rgba(215,48,39,0.35)"; ctx.strokeStyle = "rgba(150,20,20,0.8)";
      ctx.lineWidth = 0.6;
      data.refused.forEach((a, k) => { if (visible(boxes.refused[k])) polygon(ctx, a.rings); });
    }
    if (state.layers.traffic && data.traffic) {
      ctx.fillStyle = "rgba(77,146,33,0.22)"; ctx.strokeStyle = "rgba(39,100,25,0.9)";
      ctx.lineWidth = 0.8;
      data.traffic.forEach((a, k) => { if (visible(boxes.traffic[k])) polygon(ctx, a.rings); });
    }
    if (state.layers.ridge) {
      // the level whose segments are about 2 px long at this zoom
      const px = Math.max(data.ridge.spacing_m, 1e-3) * view.scale;
      const k = Math.max(0, Math.min(8, Math.floor(Math.log2(2 / px))));
      const hw = w / 2, hh = h / 2, s = view.scale;
      ctx.lineWidth = 2.5; ctx.lineCap = "round";
      ridgeLevel(k).forEach((seg, bin) => {
        if (!seg.length) return;
        ctx.strokeStyle = colour(((bin + 0.5) / (BINS - 1)) * wmax);
        ctx.beginPath();
        for (let i = 0; i < seg.length; i += 4) {
          const ax = hw + (seg[i] - view.cx) * s, ay = hh - (seg[i + 1] - view.cy) * s;
          const bx = hw + (seg[i + 2] - view.cx) * s, by = hh - (seg[i + 3] - view.cy) * s;
          if ((ax < 0 && bx < 0) || (ax > w && bx > w) || (ay < 0 && by < 0) ||
              (ay > h && by > h)) continue;  // off the view
          ctx.moveTo(ax, ay); ctx.lineTo(bx, by);
        }
        ctx.stroke();
      });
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
    const here = fromScreen(px, py);
    if (rt && state.layers.routes) {
      routeIndex[state.selected] = routeIndex[state.selected] || bucketIndex(rt.x, rt.y);
      const i = nearestIndexed(routeIndex[state.selected], here[0], here[1], 8 / view.scale);
      if (i >= 0) hit = ["route " + rt.rank + ": DWC " + rt.w[i].toFixed(1) + " m", rt.x[i], rt.y[i]];
    }
    if (!hit && state.layers.ridge) {
      const r = data.ridge, i = nearestIndexed(ridgeIndex, here[0], here[1], 8 / view.scale);
      if (i >= 0) hit = ["DWC " + r.w[i].toFixed(1) + " m", r.x[i], r.y[i]];
    }
    const within = (b) => here[0] >= b[0] && here[0] <= b[2] && here[1] >= b[1] && here[1] <= b[3];
    if (!hit && state.layers.traffic && data.traffic) {
      const area = data.traffic.find((a, k) => within(boxes.traffic[k]) &&
                                               inside(a.rings, here[0], here[1]));
      if (area) hit = [area.why, here[0], here[1]];
    }
    if (!hit && state.layers.refused) {
      const area = data.refused.find((a, k) => within(boxes.refused[k]) &&
                                               inside(a.rings, here[0], here[1]));
      if (area) hit = ["not navigable: " + area.why, here[0], here[1]];
    }
    if (hit) {
      showTip(hit[0] + " \u00b7 " + mapCoords(hit[1], hit[2]), px, py);
    } else {
      tip.style.display = "none";
    }
    $("cursor").textContent = mapCoords(here[0], here[1]);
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
      return;  // no hover while dragging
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
  window.garsa = { data, view, state, toScreen, fromScreen, selectRoute, redraw, hover, zoom,
                   lonlat, drawMap,
                   profileSignature: () => data.routes[state.selected].pw.reduce((a, b) => a + b, 0) };
})();
