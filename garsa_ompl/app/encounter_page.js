// garsa-ompl encounter page: the run animated over the water and the route network coloured
// by DWC: own ship and the targets as hulls, their wakes, predicted tracks, domains and CPA
// lines, a time slider and a play button. Written for this project; no library, nothing
// fetched. Coordinates in the data are local metres, headings radians from +x.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("garsa-data").textContent);
  const $ = (id) => document.getElementById(id);
  const map = $("map"), tip = $("tip"), slider = $("time"), timeline = $("timeline");
  const view = { cx: 0, cy: 0, scale: 1 };
  const state = { k: 0, playing: false, ridge: true, pred: true, domain: true, hover: null };
  const wmax = data.xi > 0 ? data.xi : 1;
  const n = data.t.length;
  const colour = (w) => garsaCommon.ramp(w / wmax), size = garsaCommon.size;
  const { toScreen, fromScreen } = garsaCommon.projection(map, view);
  function lonlat(x, y) {
    const g = data.lonlat, m = g.n;
    const fx = (x - g.x0) / g.dx, fy = (y - g.y0) / g.dy;
    const i = Math.max(0, Math.min(Math.floor(fx), m - 1));
    const j = Math.max(0, Math.min(Math.floor(fy), m - 1));
    const tx = fx - i, ty = fy - j, k = j * (m + 1) + i, out = [];
    for (const v of [g.lon, g.lat]) {
      const a = v[k], b = v[k + 1], c = v[k + m + 1], d = v[k + m + 2];
      out.push((a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty);
    }
    return out;
  }
  function mapCoords(x, y) {
    if (data.lonlat) {
      const [lon, lat] = lonlat(x, y);
      return lat.toFixed(6) + "\u00b0, " + lon.toFixed(6) + "\u00b0";
    }
    return ((x + data.offset[0]) / 1000).toFixed(3) + " km, " +
           ((y + data.offset[1]) / 1000).toFixed(3) + " km";
  }
  function reset() {
    const b = data.bounds, w = map.clientWidth || 600, h = map.clientHeight || 400;
    view.cx = (b[0] + b[2]) / 2; view.cy = (b[1] + b[3]) / 2;
    view.scale = 0.95 * Math.min(w / Math.max(b[2] - b[0], 1), h / Math.max(b[3] - b[1], 1));
  }
  function line(ctx, xs, ys, upto) {
    ctx.beginPath();
    let started = false;
    const last = upto == null ? xs.length - 1 : upto;
    for (let i = 0; i <= last; i++) {
      if (xs[i] == null) { started = false; continue; }
      const p = toScreen(xs[i], ys[i]);
      if (!started) { ctx.moveTo(p[0], p[1]); started = true; } else ctx.lineTo(p[0], p[1]);
    }
    ctx.stroke();
  }
  function polygon(ctx, rings) {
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
  // a hull: a length x beam rectangle with a pointed bow, at (x, y) heading h; at least a
  // few pixels long so that a ship stays visible zoomed out
  function hullPath(ctx, x, y, h, L, B, grow) {
    const s = view.scale, c = Math.cos(h), sn = Math.sin(h);
    const l = Math.max(L * s, 10) / 2 + (grow || 0) * s, b = Math.max(B * s, 4) / 2 + (grow || 0) * s;
    const p = toScreen(x, y);
    const pts = [[l, 0], [l - b, b], [-l, b], [-l, -b], [l - b, -b]];
    ctx.beginPath();
    pts.forEach(([u, v], i) => {
      const px = p[0] + u * c - v * sn, py = p[1] - (u * sn + v * c);
      if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    });
    ctx.closePath();
  }
  function domain(ctx, x, y, h, L, B, d) {  // the hull grown by d: a rounded rectangle
    const s = view.scale, p = toScreen(x, y);
    ctx.save();
    ctx.translate(p[0], p[1]); ctx.rotate(-h);
    const w = L * s + 2 * d * s, hh = B * s + 2 * d * s, r = Math.min(d * s, w / 2, hh / 2);
    ctx.beginPath();
    if (ctx.roundRect) ctx.roundRect(-w / 2, -hh / 2, w, hh, r);
    else ctx.rect(-w / 2, -hh / 2, w, hh);
    ctx.stroke();
    ctx.restore();
  }
  function broken(tg) { return tg.verdict && tg.verdict !== "ok"; }

  function drawMap() {
    const [ctx, w, h] = size(map), k = state.k;
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = "#dcebf7"; ctx.strokeStyle = "#4a6378"; ctx.lineWidth = 0.8;
    data.water.forEach((part) => polygon(ctx, part));
    if (state.ridge) {
      const r = data.ridge, starts = r.brk.concat([r.x.length]);
      ctx.lineWidth = 2.5; ctx.lineCap = "round";
      for (let p = 0; p + 1 < starts.length; p++) {
        for (let i = starts[p]; i < starts[p + 1] - 1; i++) {
          ctx.strokeStyle = colour(Math.min(r.w[i], r.w[i + 1]));
          const a = toScreen(r.x[i], r.y[i]), b = toScreen(r.x[i + 1], r.y[i + 1]);
          if ((a[0] < 0 && b[0] < 0) || (a[0] > w && b[0] > w) ||
              (a[1] < 0 && b[1] < 0) || (a[1] > h && b[1] > h)) continue;
          ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
        }
      }
    }
    ctx.strokeStyle = "rgba(30,60,120,0.45)"; ctx.lineWidth = 1.5; ctx.setLineDash([3, 3]);
    line(ctx, data.planned.x, data.planned.y);
    ctx.setLineDash([]);
    // wakes up to now
    ctx.strokeStyle = "#1f5fbf"; ctx.lineWidth = 2; line(ctx, data.own.x, data.own.y, k);
    for (const tg of data.targets) {
      ctx.strokeStyle = broken(tg) ? "#b2182b" : "#e0731e"; ctx.lineWidth = 1.6;
      line(ctx, tg.x, tg.y, k);
    }
    const t = data.t[k];
    for (const tg of data.targets) {
      if (tg.x[k] == null) continue;
      if (state.pred && tg.predictions.length) {  // the latest prediction made by now
        let best = null;
        for (const p of tg.predictions) { if (p[0] <= t) best = p; else break; }
        if (best) {
          ctx.strokeStyle = "rgba(224,115,30,0.8)"; ctx.setLineDash([6, 4]); ctx.lineWidth = 1.4;
          line(ctx, best[1], best[2]); ctx.setLineDash([]);
        }
      }
      if (state.domain) {
        ctx.strokeStyle = "rgba(178,24,43,0.5)"; ctx.lineWidth = 1;
        domain(ctx, tg.x[k], tg.y[k], tg.h[k], tg.length, tg.beam, tg.domain);
      }
      hullPath(ctx, tg.x[k], tg.y[k], tg.h[k], tg.length, tg.beam);
      ctx.fillStyle = broken(tg) ? "#b2182b" : "#e0731e"; ctx.fill();
      ctx.strokeStyle = "#402000"; ctx.lineWidth = 1; ctx.stroke();
      const p = toScreen(tg.x[k], tg.y[k]);
      ctx.fillStyle = "#111"; ctx.font = "11px sans-serif"; ctx.fillText(tg.name, p[0] + 8, p[1] - 8);
    }
    for (const tg of data.targets) {  // CPA lines: of the ships own ship met
      if (!tg.cpa_line || (tg.situation === "none" && !broken(tg))) continue;
      const c = tg.cpa_line;
      ctx.strokeStyle = broken(tg) ? "#b2182b" : "#333"; ctx.setLineDash([2, 3]); ctx.lineWidth = 1.2;
      line(ctx, [c[0], c[2]], [c[1], c[3]]); ctx.setLineDash([]);
    }
    if (data.real) {  // the real ship: its whole track, and where it was at this time
      const r = data.real;
      ctx.strokeStyle = "rgba(27,120,55,0.85)"; ctx.lineWidth = 2; ctx.setLineDash([8, 4]);
      line(ctx, r.x, r.y); ctx.setLineDash([]);
      const i = realAt(r, t);
      if (i !== null) {
        hullPath(ctx, i[0], i[1], i[2], data.own.length, data.own.beam);
        ctx.strokeStyle = "rgb(27,120,55)"; ctx.lineWidth = 2; ctx.stroke();
      }
    }
    hullPath(ctx, data.own.x[k], data.own.y[k], data.own.h[k], data.own.length, data.own.beam);
    ctx.fillStyle = "#1f5fbf"; ctx.fill(); ctx.strokeStyle = "#0b2347"; ctx.stroke();
    scaleBar(ctx, h);
  }
  // the real ship's position and heading at time t (s), interpolated; null off its track
  function realAt(r, t) {
    const n = r.t.length;
    if (!n || t < r.t[0] || t > r.t[n - 1]) return null;
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (r.t[m] <= t) lo = m; else hi = m; }
    const f = r.t[hi] > r.t[lo] ? (t - r.t[lo]) / (r.t[hi] - r.t[lo]) : 0;
    const x = r.x[lo] + f * (r.x[hi] - r.x[lo]), y = r.y[lo] + f * (r.y[hi] - r.y[lo]);
    const a = Math.min(lo, n - 2), hd = Math.atan2(r.y[a + 1] - r.y[a], r.x[a + 1] - r.x[a]);
    return [x, y, hd];
  }
  function scaleBar(ctx, h) {
    const target = 120 / view.scale, p = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((q) => q * p).filter((v) => v <= target).pop() || p;
    const px = len * view.scale, x0 = 12, y0 = h - 14;
    ctx.fillStyle = "rgba(255,255,255,0.8)"; ctx.fillRect(x0 - 6, y0 - 18, px + 12, 26);
    ctx.strokeStyle = "#111"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + px, y0); ctx.stroke();
    ctx.fillStyle = "#111"; ctx.font = "11px sans-serif";
    ctx.fillText(len >= 1000 ? len / 1000 + " km" : len + " m", x0, y0 - 5);
  }

  // least centre distance, less the half lengths, to any target at every frame
  const least = data.t.map((_, k) => {
    let d = Infinity;
    for (const tg of data.targets) {
      if (tg.x[k] == null) continue;
      d = Math.min(d, Math.hypot(tg.x[k] - data.own.x[k], tg.y[k] - data.own.y[k]) -
                       (tg.length + data.own.length) / 2);
    }
    return d;
  });
  function drawTimeline() {
    const [ctx, w, h] = size(timeline), pad = [44, 10, 10, 22];
    ctx.clearRect(0, 0, w, h);
    const t1 = Math.max(data.t[n - 1], 1);
    const finite = least.filter(Number.isFinite);
    const top = Math.max(1, ...data.own.dwc, ...(finite.length ? [Math.min(Math.max(...finite),
                         3 * data.summary.safe_distance_m)] : []));
    const X = (t) => pad[0] + (t / t1) * (w - pad[0] - pad[1]);
    const Y = (v) => h - pad[3] - (Math.min(v, top) / top) * (h - pad[2] - pad[3]);
    const series = [[data.own.dwc, "#21918c"], [least, "#e0731e"]];
    for (const [vals, col] of series) {
      ctx.strokeStyle = col; ctx.lineWidth = 1.6; ctx.beginPath();
      let on = false;
      vals.forEach((v, i) => {
        if (!Number.isFinite(v)) { on = false; return; }
        if (!on) { ctx.moveTo(X(data.t[i]), Y(v)); on = true; } else ctx.lineTo(X(data.t[i]), Y(v));
      });
      ctx.stroke();
    }
    ctx.strokeStyle = "#b2182b"; ctx.setLineDash([4, 3]); ctx.lineWidth = 1;
    const sd = data.summary.safe_distance_m;
    ctx.beginPath(); ctx.moveTo(X(0), Y(sd)); ctx.lineTo(X(t1), Y(sd)); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
    ctx.fillText("DWC", pad[0] + 4, pad[2] + 10);
    ctx.fillStyle = "#e0731e"; ctx.fillText("distance", pad[0] + 40, pad[2] + 10);
    ctx.fillStyle = "#555"; ctx.fillText(Math.round(top) + " m", 2, pad[2] + 8);
    ctx.fillText((t1 / 60).toFixed(0) + " min", w - 50, h - 6);
    ctx.strokeStyle = "#000"; ctx.beginPath();
    ctx.moveTo(X(data.t[state.k]), pad[2]); ctx.lineTo(X(data.t[state.k]), h - pad[3]); ctx.stroke();
  }
  function readout() {
    const k = state.k, t = data.t[k];
    $("clock").textContent = "t = " + Math.round(t) + " s (" + (t / 60).toFixed(1) + " min)";
    const d = least[k];
    $("readout").textContent = "own ship " + (data.own.v[k] / 0.514444).toFixed(1) + " kn, DWC " +
      data.own.dwc[k].toFixed(0) + " m" + (Number.isFinite(d) ? ", nearest target " +
      Math.max(0, d).toFixed(0) + " m" : "");
  }
  function draw() { drawMap(); drawTimeline(); readout(); }
  function setFrame(k) {
    state.k = Math.max(0, Math.min(n - 1, k)); slider.value = String(state.k); draw();
  }

  slider.addEventListener("input", () => setFrame(parseInt(slider.value, 10)));
  let last = null;
  function tick(now) {
    if (!state.playing) return;
    if (last != null) {  // one minute of the run per second of play
      const want = data.t[state.k] + ((now - last) / 1000) * 60;
      let k = state.k;
      while (k < n - 1 && data.t[k + 1] <= want) k++;
      if (k === state.k && k < n - 1) k++;
      setFrame(k);
      if (k >= n - 1) { state.playing = false; $("play").textContent = "play";
                        $("play").setAttribute("aria-pressed", "false"); }
    }
    last = now;
    requestAnimationFrame(tick);
  }
  $("play").addEventListener("click", () => {
    state.playing = !state.playing;
    $("play").textContent = state.playing ? "pause" : "play";
    $("play").setAttribute("aria-pressed", String(state.playing));
    if (state.playing) { if (state.k >= n - 1) setFrame(0); last = null; requestAnimationFrame(tick); }
  });
  for (const [id, key] of [["layer-ridge", "ridge"], ["layer-pred", "pred"], ["layer-domain", "domain"]]) {
    $(id).addEventListener("change", (e) => { state[key] = e.target.checked; drawMap(); });
  }
  $("zoom-in").addEventListener("click", () => { view.scale *= 1.5; drawMap(); });
  $("zoom-out").addEventListener("click", () => { view.scale /= 1.5; drawMap(); });
  $("zoom-reset").addEventListener("click", () => { reset(); drawMap(); });
  map.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = map.getBoundingClientRect(), at = fromScreen(e.clientX - r.left, e.clientY - r.top);
    view.scale *= e.deltaY < 0 ? 1.25 : 0.8;
    const p = toScreen(at[0], at[1]);
    view.cx += (p[0] - (e.clientX - r.left)) / view.scale;
    view.cy -= (p[1] - (e.clientY - r.top)) / view.scale;
    drawMap();
  }, { passive: false });
  let drag = null;
  map.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; });
  window.addEventListener("pointerup", () => { drag = null; });
  map.addEventListener("pointermove", (e) => {
    const r = map.getBoundingClientRect(), px = e.clientX - r.left, py = e.clientY - r.top;
    if (drag) {
      view.cx -= (e.clientX - drag[0]) / view.scale; view.cy += (e.clientY - drag[1]) / view.scale;
      drag = [e.clientX, e.clientY]; drawMap(); return;
    }
    const at = fromScreen(px, py);
    $("cursor").textContent = mapCoords(at[0], at[1]);
    const k = state.k;
    let best = null, bd = 14;  // px
    for (const tg of data.targets) {
      if (tg.x[k] == null) continue;
      const p = toScreen(tg.x[k], tg.y[k]), d = Math.hypot(p[0] - px, p[1] - py);
      if (d < bd) { bd = d; best = tg; }
    }
    if (best) {
      tip.style.display = "block"; tip.style.left = px + 14 + "px"; tip.style.top = py + 10 + "px";
      tip.textContent = best.name + ": " + (best.situation || "none") +
        (best.rule ? " (" + best.rule + ")" : "") + (best.cpa != null ? ", CPA " +
        best.cpa.toFixed(0) + " m at " + Math.round(best.t_cpa) + " s, passed on own ship's " +
        best.passing + ", crossed " + best.crossed + "; " + best.verdict : "");
    } else tip.style.display = "none";
  });
  map.addEventListener("pointerleave", () => { tip.style.display = "none"; });
  map.addEventListener("keydown", (e) => {
    const step = 60 / view.scale;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (moves[e.key]) { view.cx += moves[e.key][0]; view.cy += moves[e.key][1]; drawMap(); e.preventDefault(); }
    else if (e.key === "+") { view.scale *= 1.5; drawMap(); }
    else if (e.key === "-") { view.scale /= 1.5; drawMap(); }
    else if (e.key === " ") { $("play").click(); e.preventDefault(); }
  });
  document.querySelectorAll("#encounters tbody tr").forEach((row, i) => {
    const tg = data.targets.find((x) => x.name === data.summary.encounters[i].target);
    if (tg && broken(tg)) row.classList.add("broken");
    row.addEventListener("click", () => {  // jump to that target's CPA
      if (!tg || tg.t_cpa == null) return;
      let k = 0;
      while (k < n - 1 && data.t[k] < tg.t_cpa) k++;
      setFrame(k);
    });
  });
  window.addEventListener("resize", draw);
  reset();
  draw();
  window.__garsa = { state, setFrame, frames: n, toScreen };
})();
