"""The inline script and style of the interactive front
(:class:`~dse.report.document.Interactive`, kind ``front``).

Vanilla JavaScript, no library, no network: it reads each view's JSON::

    {"workloads": [{"label": L, "points": [{"i": point_index, "p": {param: text},
                                            "v": {measure: number}, "f": feasible}]}],
     "measures": [{"key": K, "label": TEXT, "sense": "min" | "max"}],
     "params": [names], "x": K, "y": K, "filter": K}

and draws, for the chosen workload, every point as an SVG dot over two
measures, the non-dominated points among those passing the filter (the
front) in red joined by a step line, a tooltip with a point's parameters and
measures on hover, and a table of the front whose rows and dots select each
other on click.  The filter is a constraint ``measure <= value`` (or ``>=``
for a measure to maximise), plus "meeting the search's constraints only" (on
at first) when the data marks points infeasible.  The status line under the
chart says how many points pass and how many are on the front.

The rules the script follows:

* an axis is logarithmic when its values are positive and span more than a
  factor 30, with ticks at 1, 2 and 5 x 10^k; linear otherwise, 5 ticks;
* the front is computed in the browser over the two measures shown, each in
  its sense; of equal points the first is kept, as in
  :func:`dse.optimize.hypervolume.non_dominated`;
* changing the workload clears the selection and the limit.

The browser test (``tests/report/exploration/test_browser_front.py``) drives
every one of these controls."""

FRONT_CSS = """
.iv { border: 1px solid #d0d7de; border-radius: 6px; padding: 10px 12px; margin: 1em 0;
      position: relative; }
.iv .ivc { font-size: 0.9em; margin-bottom: 6px; }
.iv .ivc label { margin-right: 1em; white-space: nowrap; }
.iv .ivc input[type=number] { width: 7em; }
.iv svg { display: block; max-width: 100%; height: auto; background: #fff; }
.iv svg .dot { fill: #9aa5b1; fill-opacity: 0.55; cursor: pointer; }
.iv svg .dot.pass { fill: #3366cc; fill-opacity: 0.7; }
.iv svg .dot.front { fill: #c0392b; fill-opacity: 1; }
.iv svg .dot.sel { stroke: #111; stroke-width: 2.5; }
.iv svg .step { fill: none; stroke: #c0392b; stroke-width: 1.2; }
.iv svg .axis { stroke: #555; stroke-width: 1; }
.iv svg text { font-size: 11px; fill: #333; }
.iv .ivtip { position: absolute; pointer-events: none; background: #1b1f24; color: #fff;
             font-size: 12px; padding: 5px 8px; border-radius: 4px; display: none;
             white-space: pre; z-index: 2; }
.iv .ivstatus { font-size: 0.9em; color: #444c56; margin: 4px 0; }
.iv table tr.sel td { background: #ffe9a8; }
.iv table tbody tr { cursor: pointer; }
"""

FRONT_JS = r"""
(function () {
  "use strict";
  var NS = "http://www.w3.org/2000/svg";
  var W = 660, H = 380, L = 84, R = 16, T = 14, B = 44;
  function el(tag, attrs, parent, ns) {
    var e = ns ? document.createElementNS(NS, tag) : document.createElement(tag);
    for (var k in attrs) { if (attrs.hasOwnProperty(k)) e.setAttribute(k, attrs[k]); }
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(v) {
    if (typeof v !== "number") return String(v);
    if (v === 0 || !isFinite(v)) return String(v);
    if (Math.abs(v) >= 1e4 || Math.abs(v) < 1e-3) return v.toPrecision(4);
    return String(Number(v.toPrecision(5)));
  }
  function tick(v) {
    if (v === 0 || !isFinite(v)) return String(v);
    if (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3) return v.toPrecision(2);
    return String(Number(v.toPrecision(3)));
  }
  function scale(vals, lo, hi) {
    var mn = Math.min.apply(null, vals), mx = Math.max.apply(null, vals);
    var log = mn > 0 && mx / mn > 30;
    var f = log ? Math.log : function (x) { return x; };
    var a = f(mn), b = f(mx);
    if (a === b) { a -= 0.5; b += 0.5; }
    var pad = (b - a) * 0.04; a -= pad; b += pad;
    return { log: log, min: mn, max: mx,
             at: function (x) { return lo + (f(x) - a) / (b - a) * (hi - lo); },
             ticks: function () {
               var out = [], k;
               if (log) {
                 for (k = Math.floor(Math.log10(mn)); k <= Math.ceil(Math.log10(mx)); k++) {
                   [1, 2, 5].forEach(function (m) {
                     var t = m * Math.pow(10, k);
                     if (t >= mn * 0.999 && t <= mx * 1.001) out.push(t);
                   });
                 }
                 if (out.length < 2) out = [mn, mx];
               } else {
                 for (k = 0; k <= 4; k++) out.push(mn + (mx - mn) * k / 4);
               }
               return out;
             } };
  }
  function better(m, a, b) { return m.sense === "max" ? a > b : a < b; }
  function noWorse(m, a, b) { return m.sense === "max" ? a >= b : a <= b; }
  function frontOf(pts, mx, my) {
    var out = [];
    pts.forEach(function (p, i) {
      var x = p.v[mx.key], y = p.v[my.key];
      var dominated = pts.some(function (q, j) {
        var qx = q.v[mx.key], qy = q.v[my.key];
        if (qx === x && qy === y) return j < i;
        return noWorse(mx, qx, x) && noWorse(my, qy, y) && (better(mx, qx, x) || better(my, qy, y));
      });
      if (!dominated) out.push(p);
    });
    out.sort(function (a, b) { return a.v[mx.key] - b.v[mx.key]; });
    return out;
  }
  function view(root) {
    var data = JSON.parse(root.querySelector("script.iv-data").textContent);
    var byKey = {};
    data.measures.forEach(function (m) { byKey[m.key] = m; });
    var state = { w: 0, x: data.x, y: data.y, f: data.filter, limit: null, feasible: false,
                  sel: null };
    var controls = el("div", { "class": "ivc" }, root);
    function select(label, options, value, onchange) {
      var lab = el("label", {}, controls);
      lab.appendChild(document.createTextNode(label + " "));
      var s = el("select", {}, lab);
      options.forEach(function (o, k) {
        var opt = el("option", { value: String(o[0]) }, s);
        opt.textContent = o[1];
        if (String(o[0]) === String(value)) opt.selected = true;
      });
      s.addEventListener("change", function () { onchange(s.value); draw(); });
      return s;
    }
    var mopts = data.measures.map(function (m) { return [m.key, m.label]; });
    if (data.workloads.length > 1) {
      select("workload", data.workloads.map(function (w, k) { return [k, w.label]; }), 0,
             function (v) { state.w = Number(v); state.sel = null; state.limit = null;
                            limit.value = ""; });
    }
    select("x", mopts, state.x, function (v) { state.x = v; });
    select("y", mopts, state.y, function (v) { state.y = v; });
    var flab = el("label", {}, controls);
    flab.appendChild(document.createTextNode("keep points with "));
    var fsel = el("select", { "class": "ivf" }, flab);
    mopts.forEach(function (o) {
      var opt = el("option", { value: o[0] }, fsel); opt.textContent = o[1];
      if (o[0] === state.f) opt.selected = true;
    });
    var op = el("span", {}, flab);
    var limit = el("input", { type: "number", step: "any", "class": "ivlimit",
                              placeholder: "no limit" }, flab);
    fsel.addEventListener("change", function () { state.f = fsel.value; limit.value = "";
                                                  state.limit = null; draw(); });
    limit.addEventListener("input", function () {
      var v = parseFloat(limit.value);
      state.limit = isFinite(v) ? v : null; draw();
    });
    var anyInfeasible = data.workloads.some(function (w) {
      return w.points.some(function (p) { return p.f === false; }); });
    if (anyInfeasible) {
      var clab = el("label", {}, controls);
      var cb = el("input", { type: "checkbox", "class": "ivfeasible" }, clab);
      cb.checked = true; state.feasible = true;
      clab.appendChild(document.createTextNode(" meeting the search's constraints only"));
      cb.addEventListener("change", function () { state.feasible = cb.checked; draw(); });
    }
    var svg = el("svg", { viewBox: "0 0 " + W + " " + H, width: W, height: H,
                          role: "img" }, root, true);
    var status = el("div", { "class": "ivstatus" }, root);
    var tip = el("div", { "class": "ivtip" }, root);
    var wrap = el("div", { "class": "tablewrap" }, root);
    function describe(p) {
      var lines = ["point " + p.i];
      data.params.forEach(function (k) { if (k in p.p) lines.push(k + " = " + p.p[k]); });
      data.measures.forEach(function (m) {
        if (m.key in p.v) lines.push(m.label + ": " + fmt(p.v[m.key])); });
      if (p.f === false) lines.push("(misses a constraint of the search)");
      return lines.join("\n");
    }
    function passes(p) {
      if (state.feasible && p.f === false) return false;
      if (state.limit === null) return true;
      var m = byKey[state.f], v = p.v[state.f];
      if (typeof v !== "number") return false;
      return m.sense === "max" ? v >= state.limit : v <= state.limit;
    }
    function choose(i) {
      state.sel = (state.sel === i) ? null : i;
      svg.querySelectorAll("circle.dot").forEach(function (c) {
        c.classList.toggle("sel", Number(c.getAttribute("data-i")) === state.sel); });
      wrap.querySelectorAll("tbody tr").forEach(function (r) {
        var on = Number(r.getAttribute("data-i")) === state.sel;
        r.classList.toggle("sel", on);
        if (on && r.scrollIntoView) r.scrollIntoView({ block: "nearest" });
      });
    }
    function draw() {
      var w = data.workloads[state.w], mx = byKey[state.x], my = byKey[state.y];
      op.textContent = byKey[state.f].sense === "max" ? " \u2265 " : " \u2264 ";
      while (svg.firstChild) svg.removeChild(svg.firstChild);
      var pts = w.points.filter(function (p) {
        return typeof p.v[mx.key] === "number" && typeof p.v[my.key] === "number"; });
      var pass = pts.filter(passes);
      var front = frontOf(pass, mx, my);
      var onFront = {};
      front.forEach(function (p) { onFront[p.i] = true; });
      status.textContent = pass.length + " of " + pts.length + " points pass the filter; " +
        front.length + " on the front (" + mx.label + ", " + my.label + ").";
      if (!pts.length) { wrap.innerHTML = ""; return; }
      var sx = scale(pts.map(function (p) { return p.v[mx.key]; }), L, W - R);
      var sy = scale(pts.map(function (p) { return p.v[my.key]; }), H - B, T);
      el("line", { x1: L, y1: H - B, x2: W - R, y2: H - B, "class": "axis" }, svg, true);
      el("line", { x1: L, y1: T, x2: L, y2: H - B, "class": "axis" }, svg, true);
      sx.ticks().forEach(function (t) {
        var x = sx.at(t);
        el("line", { x1: x, y1: H - B, x2: x, y2: H - B + 4, "class": "axis" }, svg, true);
        var tx = el("text", { x: x, y: H - B + 16, "text-anchor": "middle" }, svg, true);
        tx.textContent = tick(t);
      });
      sy.ticks().forEach(function (t) {
        var y = sy.at(t);
        el("line", { x1: L - 4, y1: y, x2: L, y2: y, "class": "axis" }, svg, true);
        var ty = el("text", { x: L - 6, y: y + 4, "text-anchor": "end" }, svg, true);
        ty.textContent = tick(t);
      });
      var xl = el("text", { x: (L + W - R) / 2, y: H - 8, "text-anchor": "middle" }, svg, true);
      xl.textContent = mx.label + (sx.log ? " (log)" : "");
      var yl = el("text", { x: 14, y: (T + H - B) / 2, "text-anchor": "middle",
                            transform: "rotate(-90 14 " + (T + H - B) / 2 + ")" }, svg, true);
      yl.textContent = my.label + (sy.log ? " (log)" : "");
      if (front.length > 1) {
        var d = "", prev = null;
        front.forEach(function (p) {
          var x = sx.at(p.v[mx.key]), y = sy.at(p.v[my.key]);
          d += prev === null ? "M" + x + "," + y : " H" + x + " V" + y;
          prev = p;
        });
        el("path", { d: d, "class": "step" }, svg, true);
      }
      var order = pts.slice().sort(function (a, b) {
        return (onFront[a.i] ? 1 : 0) - (onFront[b.i] ? 1 : 0); });
      order.forEach(function (p) {
        var cls = "dot" + (passes(p) ? " pass" : "") + (onFront[p.i] ? " front" : "") +
                  (p.i === state.sel ? " sel" : "");
        var c = el("circle", { cx: sx.at(p.v[mx.key]), cy: sy.at(p.v[my.key]),
                               r: onFront[p.i] ? 5 : 3.2, "class": cls, "data-i": p.i },
                   svg, true);
        c.addEventListener("mouseenter", function () {
          tip.textContent = describe(p);
          tip.style.display = "block";
          var box = root.getBoundingClientRect(), cb = c.getBoundingClientRect();
          tip.style.left = (cb.left - box.left + 12) + "px";
          tip.style.top = (cb.top - box.top + 12) + "px";
        });
        c.addEventListener("mouseleave", function () { tip.style.display = "none"; });
        c.addEventListener("click", function () { choose(p.i); });
      });
      wrap.innerHTML = "";
      var table = el("table", { "class": "ivtable" }, wrap);
      var head = el("tr", {}, el("thead", {}, table));
      ["point"].concat(data.params, data.measures.map(function (m) { return m.label; }))
        .forEach(function (h) { el("th", {}, head).textContent = h; });
      var body = el("tbody", {}, table);
      front.forEach(function (p) {
        var tr = el("tr", { "data-i": p.i, "class": p.i === state.sel ? "sel" : "" }, body);
        el("td", {}, tr).textContent = String(p.i);
        data.params.forEach(function (k) { el("td", {}, tr).textContent =
          (k in p.p) ? p.p[k] : "\u2014"; });
        data.measures.forEach(function (m) { el("td", { "class": "r" }, tr).textContent =
          (m.key in p.v) ? fmt(p.v[m.key]) : "\u2014"; });
        tr.addEventListener("click", function () { choose(p.i); });
      });
    }
    draw();
  }
  document.querySelectorAll("div.iv-front").forEach(view);
})();
"""
