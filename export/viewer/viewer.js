// The graspscope viewer: the index of runs, sessions (grasps on the depth image coloured by E,
// CEM iterations, the grasp function as a layer), datasets (binning, class pages of crops,
// filters) and confusions (cells and their samples). Served by `graspscope serve`, it asks the
// API; inside a report.html it reads the answers embedded in the page and works offline.
"use strict";

const embedded = JSON.parse(document.getElementById("graspscope-data").textContent);
const main = document.getElementById("main");
const tooltip = document.getElementById("tooltip");
const SVG = "http://www.w3.org/2000/svg";

// ---- where answers come from -----------------------------------------------------------------

const source = embedded
  ? {
      offline: true,
      get(path) {
        if (path in embedded.answers) return Promise.resolve(embedded.answers[path]);
        return Promise.reject(new Error("this report holds no " + path + " (open it in graspscope serve)"));
      },
      url() { return null; },
    }
  : {
      offline: false,
      async get(path) {
        const response = await fetch("api/" + path, { credentials: "same-origin" });
        const body = await response.json().catch(() => ({ error: response.statusText }));
        if (!response.ok) throw new Error(body.error || response.statusText);
        return body;
      },
      url(path) { return "api/" + path; },
    };

// ---- small helpers -----------------------------------------------------------------------------

function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === "class") node.className = v;
    else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else if (v !== null && v !== undefined && v !== false) node.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return node;
}

function svg(tag, attributes = {}, ...children) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes)) node.setAttribute(k, v);
  for (const c of children.flat()) node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return node;
}

function fixed(v, digits = 3) {
  return v === null || v === undefined || Number.isNaN(v) ? "–" : Number(v).toFixed(digits);
}

function short(v) {
  if (v === null || v === undefined) return "–";
  const a = Math.abs(v);
  return a !== 0 && (a < 1e-3 || a >= 1e4) ? Number(v).toExponential(2) : Number(v).toPrecision(3);
}

function query(params) {
  return Object.entries(params)
    .filter(([, v]) => v !== "" && v !== null && v !== undefined)
    .map(([k, v]) => encodeURIComponent(k) + "=" + encodeURIComponent(v))
    .join("&");
}

function showError(error) {
  main.replaceChildren(el("p", { class: "error", id: "error" }, String(error.message || error)));
}

function crumbs(...parts) {
  const bar = document.getElementById("crumbs");
  bar.replaceChildren(...parts.map((p) => el("span", {}, " / ", p)));
}

function colorOf(table, t) {
  const i = Math.max(0, Math.min(255, Math.floor((Number.isFinite(t) ? t : 0) * 256)));
  return table[i];
}

// ---- labelling ---------------------------------------------------------------------------------

// The labels of one run (a session's grasps or a dataset's datapoints), as the server keeps them:
// key ("index" for a datapoint, "part/grasp" for a grasp) -> [{user, value, note, tags, time}].
// Keys 0-9 give a class, g/b/u good/bad/unsure, z undoes; the answer comes once the label is
// saved in the store.
const labelKeys = { g: "good", b: "bad", u: "unsure" };

async function loadLabels(runId) {
  const book = { runId, user: null, items: new Map(), available: !source.offline, problem: "" };
  if (source.offline) return book;
  try {
    const answer = await source.get("runs/" + runId + "/labels");
    book.user = answer.user;
    book.problem = answer.problem;
    for (const item of answer.labels) book.items.set(item.index !== undefined ? String(item.index) : item.part + "/" + item.grasp, item.labels);
  } catch (error) {
    book.available = false;
    book.problem = error.message;
  }
  return book;
}

function labelValueOf(e) {
  if (/^[0-9]$/.test(e.key)) return e.key;
  return labelKeys[e.key] || null;
}

function banner(text) {
  let node = document.getElementById("label-error");
  if (!node) {
    node = el("div", { id: "label-error", class: "error" });
    document.getElementById("bar").after(node);
  }
  node.textContent = text;
  node.hidden = !text;
}

// target: {index} or {part, grasp}; returns the target's labels after the change.
async function postLabel(book, target, value) {
  const body = Object.assign({ run: book.runId }, target, value === null ? {} : { value });
  const response = await fetch(value === null ? "api/labels/undo" : "api/labels", {
    method: "POST", credentials: "same-origin", headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body) });
  const answer = await response.json().catch(() => ({ error: response.statusText }));
  if (!response.ok) {
    banner("Not saved: " + (answer.error || response.statusText));
    throw new Error(answer.error);
  }
  banner("");
  const key = target.index !== undefined ? String(target.index) : target.part + "/" + target.grasp;
  book.items.set(key, answer.labels);
  return answer.labels;
}

function labelSummary(book, labels) {
  if (!labels || !labels.length) return "unlabelled";
  const mine = labels.find((l) => l.user === book.user);
  const values = new Set(labels.map((l) => l.value));
  return (mine ? "you: " + mine.value : "") + (labels.length > (mine ? 1 : 0) ? (mine ? " · " : "") + labels.length + " label" + (labels.length > 1 ? "s" : "") : "") +
    (values.size > 1 ? " · disagree" : "");
}

// Keys each view listens to; replaced when the view changes.
let viewKeys = () => false;
let stopView = () => {};

// ---- the index ---------------------------------------------------------------------------------

const runColumns = [
  ["kind", (r) => r.kind],
  ["name", (r) => r.name],
  ["modified", (r) => r.modified],
  ["seed", (r) => r.summary.seed ?? null],
  ["best E", (r) => r.summary.best_E ?? r.summary.accuracy ?? null],
  ["count", (r) => r.summary.candidates ?? r.summary.count ?? r.summary.samples ?? r.summary.shards ?? null],
  ["warnings", (r) => (typeof r.summary.warnings === "number" ? r.summary.warnings : r.summary.damaged ?? null)],
];

function describe(r) {
  const s = r.summary;
  if (r.kind === "session") return s.scorer + (s.compared ? " vs " + s.compared : "") + ", " + s.iterations + " iterations";
  if (r.kind === "dataset") return s.shards + " shards: " + (s.fields || []).join(", ");
  if (r.kind === "audit") return s.count + " datapoints of " + s.dataset;
  if (r.kind === "confusion") return s.samples + " samples" + (s.qwk !== undefined ? ", QWK " + fixed(s.qwk) : "");
  if (r.kind === "batch") return s.items + " items: " + s.done + " done, " + s.failed + " failed, " + s.missing + " not run";
  if (r.kind === "broken") return s.error;
  return "";
}

async function showIndex() {
  crumbs();
  const answer = await source.get("runs");
  let sortKey = "name", ascending = true, filter = "", selected = 0;
  const input = el("input", { type: "search", id: "filter", placeholder: "filter: kind or name (/)", size: 40 });
  const table = el("table", { class: "runs", id: "runs" });
  const count = el("span", { class: "note" });
  main.replaceChildren(
    el("h2", {}, "Runs"),
    el("div", { class: "toolbar" }, input, count, el("button", { onclick: () => route() }, "Reload")),
    table,
  );
  const open = (r) => { location.hash = "#/" + (["session", "dataset", "audit", "confusion"].includes(r.kind) ? r.kind : "run") + "/" + r.id; };
  function draw() {
    const getter = runColumns.find(([n]) => n === sortKey)[1];
    const rows = answer.runs
      .filter((r) => (r.kind + " " + r.name + " " + describe(r)).toLowerCase().includes(filter.toLowerCase()))
      .sort((a, b) => {
        const x = getter(a), y = getter(b);
        const order = x === y ? 0 : x === null ? 1 : y === null ? -1 : x < y ? -1 : 1;
        return ascending ? order : -order;
      });
    selected = Math.min(selected, Math.max(0, rows.length - 1));
    count.textContent = rows.length + " of " + answer.runs.length + " runs";
    const head = el("tr", {}, runColumns.map(([name]) =>
      el("th", { onclick: () => { ascending = sortKey === name ? !ascending : true; sortKey = name; draw(); } },
        name + (sortKey === name ? (ascending ? " ▲" : " ▼") : ""))), el("th", {}, "about"));
    table.replaceChildren(head, ...rows.map((r, i) => {
      const s = r.summary;
      const tr = el("tr", { class: i === selected ? "selected" : "", "data-id": r.id, "data-kind": r.kind },
        el("td", {}, r.kind),
        el("td", {}, el("a", { href: "#/" + (["session", "dataset", "audit", "confusion"].includes(r.kind) ? r.kind : "run") + "/" + r.id }, r.name)),
        el("td", {}, r.modified ? new Date(r.modified * 1000).toLocaleString() : "–"),
        el("td", { class: "num" }, s.seed ?? "–"),
        el("td", { class: "num" }, fixed(s.best_E ?? s.accuracy)),
        el("td", { class: "num" }, s.candidates ?? s.count ?? s.samples ?? s.shards ?? "–"),
        el("td", { class: "num" }, (typeof s.warnings === "number" ? s.warnings : s.damaged) ?? "–"),
        el("td", {}, describe(r)));
      tr.addEventListener("click", () => { selected = i; draw(); });
      tr.addEventListener("dblclick", () => open(r));
      return tr;
    }));
    table.rows_ = rows;
  }
  input.addEventListener("input", () => { filter = input.value; selected = 0; draw(); });
  viewKeys = (e) => {
    const rows = table.rows_ || [];
    if (e.key === "/") { input.focus(); return true; }
    if (e.key === "j" || e.key === "ArrowDown") { selected = Math.min(rows.length - 1, selected + 1); draw(); return true; }
    if (e.key === "k" || e.key === "ArrowUp") { selected = Math.max(0, selected - 1); draw(); return true; }
    if (e.key === "Enter" && rows[selected]) { open(rows[selected]); return true; }
    return false;
  };
  draw();
}

// ---- a session ---------------------------------------------------------------------------------

function jawEnds(c) {
  const dx = Math.cos(c.angle) * c.width_px / 2, dy = Math.sin(c.angle) * c.width_px / 2;
  return [c.x - dx, c.y - dy, c.x + dx, c.y + dy];
}

// The grasp's pose in the world: its centre deprojected at its depth, then T_camera_to_world.
function worldPose(view, c) {
  const k = view.camera;
  const p = [(c.x - k.cx) * c.depth / k.fx, (c.y - k.cy) * c.depth / k.fy, c.depth, 1];
  const T = k.pose_camera_to_world;
  const w = [0, 1, 2].map((r) => T[r][0] * p[0] + T[r][1] * p[1] + T[r][2] * p[2] + T[r][3]);
  const axis = [Math.cos(c.angle), Math.sin(c.angle), 0];
  const a = [0, 1, 2].map((r) => T[r][0] * axis[0] + T[r][1] * axis[1] + T[r][2] * axis[2]);
  return { position: w, axis: a };
}

function distributionBars(p, classValues) {
  const width = 150, height = 40, bar = width / p.length;
  return svg("svg", { width, height: height + 12, class: "bars" },
    p.map((v, i) => svg("rect", { x: i * bar + 1, y: height - v * height, width: bar - 2, height: Math.max(0.5, v * height) })),
    p.map((_, i) => svg("text", { x: i * bar + bar / 2, y: height + 11, "text-anchor": "middle", "font-size": 9 }, classValues ? fixed(classValues[i], 1) : i)));
}

function heatmapImage(f, which) {
  const grid = f[which];
  const canvas = document.createElement("canvas");
  canvas.width = f.cols;
  canvas.height = f.rows;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(f.cols, f.rows);
  return { canvas, ctx, image, grid };
}

function drawHeatmap(layer, f, which, table) {
  const { canvas, ctx, image, grid } = heatmapImage(f, which);
  for (let r = 0; r < f.rows; ++r)
    for (let c = 0; c < f.cols; ++c) {
      const v = grid[r][c], o = 4 * (r * f.cols + c);
      if (v === null) { image.data[o + 3] = 0; continue; }
      const hex = colorOf(table, v);
      image.data[o] = parseInt(hex.slice(1, 3), 16);
      image.data[o + 1] = parseInt(hex.slice(3, 5), 16);
      image.data[o + 2] = parseInt(hex.slice(5, 7), 16);
      image.data[o + 3] = 255;
    }
  ctx.putImageData(image, 0, 0);
  layer.setAttribute("href", canvas.toDataURL());
  layer.setAttribute("x", f.origin[0] - f.step / 2);
  layer.setAttribute("y", f.origin[1] - f.step / 2);
  layer.setAttribute("width", f.cols * f.step);
  layer.setAttribute("height", f.rows * f.step);
}

function colorBar(table, label) {
  const stops = [0, 0.25, 0.5, 0.75, 1];
  const id = "cbar" + Math.random().toString(36).slice(2, 8);
  return svg("svg", { width: 400, height: 34, id: "colorbar" },
    svg("defs", {}, svg("linearGradient", { id }, table.filter((_, i) => i % 16 === 0 || i === 255).map((c, i, all) =>
      svg("stop", { offset: (i / (all.length - 1)) * 100 + "%", "stop-color": c })))),
    svg("rect", { x: 10, y: 2, width: 240, height: 12, fill: "url(#" + id + ")", stroke: "#999" }),
    stops.map((s) => svg("text", { x: 10 + s * 240, y: 28, "text-anchor": "middle", "font-size": 10 }, s.toFixed(2))),
    svg("text", { x: 260, y: 12, "font-size": 11 }, label));
}

// A figure as drawn for a paper: shown at its page size (CSS inches) where the page is known,
// enlarged to its full resolution on a click.
function figureList(figures) {
  return (figures || []).map((fig, i) => {
    const img = el("img", { src: fig.src, alt: fig.caption, loading: "lazy", title: "click to enlarge",
      class: "enlargeable", style: fig.width_in ? "width: " + fig.width_in.toFixed(3) + "in" : null });
    img.addEventListener("click", () => enlarge(fig));
    return el("figure", { class: "artifacts", id: "figure-" + i }, img, el("figcaption", {}, fig.caption + " (" + fig.file + ")"));
  });
}

const lightbox = el("div", { id: "lightbox", hidden: true, title: "click or Esc to close" });
document.body.append(lightbox);
lightbox.addEventListener("click", () => { lightbox.hidden = true; });
function enlarge(fig) {
  lightbox.replaceChildren(el("img", { src: fig.src, alt: fig.caption }), el("p", {}, fig.caption + " (" + fig.file + "), full resolution; click or Esc to close"));
  lightbox.hidden = false;
}

// Where the most likely class and E say different things: the class nearest E is two or more
// classes from the most likely one (E 0.41 with class 0: p split between bins far apart).
function valuesOf(view, p) {
  return view.class_values && view.class_values.length === p.length ? view.class_values : p.map((_, k) => k / Math.max(1, p.length - 1));
}
function classNote(c, values) {
  let nearest = 0;
  values.forEach((v, k) => { if (Math.abs(v - c.E) < Math.abs(values[nearest] - c.E)) nearest = k; });
  if (Math.abs(nearest - c.class) < 2) return "";
  const rest = 1 - c.p[c.class];
  return "E " + fixed(c.E) + " is nearest class " + nearest + " (" + fixed(values[nearest], 1) + "); the likeliest class " + c.class +
    " holds p " + fixed(c.p[c.class], 2) + ", the other " + fixed(rest, 2) + " lies " + (nearest > c.class ? "above" : "below") + " it.";
}

// Every grasp of a run's final iteration, best first: id, E, most likely class, distribution,
// and a note where class and E disagree.
function finalGraspsTable(view, run, r) {
  const last = run.iterations[run.iterations.length - 1];
  const best = run.best.iteration === last.index ? run.best.id : null;
  let notes = 0;
  const rows = [...last.candidates].sort((a, b) => b.E - a.E || a.id - b.id).map((c) => {
    const values = valuesOf(view, c.p);
    const note = classNote(c, values);
    notes += note ? 1 : 0;
    const bars = svg("svg", { width: 6 * c.p.length, height: 14, class: "bars" },
      c.p.map((v, k) => svg("rect", { x: k * 6, y: 14 - v * 14, width: 5, height: Math.max(0.5, v * 14) })));
    return el("tr", { "data-id": c.id, class: note ? "disagree" : null },
      el("td", { class: "num" }, "#" + c.id + (c.id === best ? " (best)" : "")),
      el("td", { class: "num" }, fixed(c.E)),
      el("td", { class: "num" }, c.class + " (" + fixed(values[c.class], 1) + ")"),
      el("td", {}, bars, " ", el("span", { class: "p" }, c.p.map((v) => fixed(v, 2)).join(" "))),
      el("td", { class: "note" }, note));
  });
  return el("div", { class: "final", id: "final-" + r },
    el("h4", {}, run.name + ": " + (last.index === 0 ? "the seeds" : "iteration " + last.index) + ", " + last.candidates.length + " grasps, best first" +
      (notes ? "; " + notes + " where class and E disagree" : "")),
    el("table", { class: "plain grasps-table", "data-run": r },
      el("tr", {}, ["grasp", "E", "class (value)", "distribution p over the classes", "note"].map((h) => el("th", {}, h))), rows));
}

// What a session's report has always said, below the interactive panels: each run's progress
// per iteration, the diagnostics, the figures as drawn for papers, and the session as run.
function sessionDetails(view) {
  const rows = view.runs.flatMap((run) => run.iterations.map((it) => {
    const e = it.candidates.map((c) => c.E);
    return el("tr", {}, el("td", {}, run.name), el("td", {}, it.index === 0 ? "seeds" : "iteration " + it.index),
      el("td", {}, it.candidates.length), el("td", {}, it.candidates.filter((c) => c.elite).length),
      el("td", {}, it.candidates.filter((c) => c.outlier).length), el("td", {}, fixed(e.length ? Math.max(...e) : NaN)),
      el("td", {}, fixed(e.length ? e.reduce((a, b) => a + b, 0) / e.length : NaN)), el("td", {}, it.components || "–"),
      el("td", {}, it.rejected_draws));
  }));
  const f = view.grasp_function;
  const values = (view.class_values || []).map((v) => fixed(v, 2)).join(", ");
  return el("section", { id: "details" },
    el("h3", { id: "final-grasps" }, "The final iteration's grasps"),
    el("p", { class: "note", id: "e-and-class" }, "E is the expected quality: the mean of the class values (" + values +
      ") weighted by the grasp's distribution p. The class is the most likely single bin, the largest p. They agree when p is peaked; " +
      "where the class nearest E is two or more classes from the most likely one (a spread p, as E 0.54 with class 0), a note says so: neither is wrong, they answer different questions."),
    view.runs.map((run, r) => finalGraspsTable(view, run, r)),
    view.runs.length > 1 ? el("p", { class: "note" }, "Each scorer ran its own CEM from the same seeds, so its final grasps are its own.") : [],
    el("h3", { id: "cem" }, "Cross-entropy method"),
    el("table", { class: "plain", id: "cem-table" }, el("tr", {}, ["scorer", "iteration", "candidates", "elites", "outliers dropped",
      "best E", "mean E", "mixture components", "draws off the mask"].map((h) => el("th", {}, h))), rows),
    el("h3", { id: "diagnostics" }, "Diagnostics"),
    el("p", {}, view.objects.length + " objects: " + view.objects.map((o) => o.name).join(", ") + "."),
    view.sampler_summary ? el("p", {}, "Sampler: " + view.sampler_summary) : [],
    f ? el("p", {}, "Grasp function: " + f.rows + " × " + f.cols + " cells of " + f.step + " px, " + f.grasps_scored +
      " grasps scored; kernel σ " + fixed(f.sigma_px, 2) + " px at " + fixed(f.grasp_depth, 3) + " m; raw peak E " +
      fixed(f.raw_peak_E) + ", smoothed peak E " + fixed(f.smoothed_peak_E) + ".") : [],
    view.warnings && view.warnings.length ? [el("h3", { id: "warnings" }, "Warnings"), el("ul", { id: "warning-list" }, view.warnings.map((w) => el("li", {}, w)))] : [],
    view.figures.length ? el("h3", { id: "figures" }, "Figures") : [],
    view.figures.length ? el("p", { class: "note" }, "At their size on a page; click one to see it at full resolution.") : [],
    figureList(view.figures),
    view.session_yaml ? [el("h3", { id: "session-as-run" }, "The session as run"), el("pre", { id: "session-yaml" }, view.session_yaml)] : []);
}

// Links to the session's sections, each scrolling to it (the address keeps the view's route).
function sessionContents(view) {
  const link = (target, text) => el("a", { href: "#", "data-target": target, onclick: (e) => {
    e.preventDefault();
    document.getElementById(target).scrollIntoView();
  } }, text);
  const items = [link("session-top", "Grasps on the image"),
    [link("final-grasps", "The final iteration's grasps"), el("ul", {}, view.runs.map((run, r) => el("li", {}, link("final-" + r, run.name))))],
    link("cem", "Cross-entropy method"), link("diagnostics", "Diagnostics"),
    view.warnings && view.warnings.length ? link("warnings", "Warnings (" + view.warnings.length + ")") : null,
    view.figures.length ? [link("figures", "Figures"), el("ul", {}, view.figures.map((fig, i) => el("li", {}, link("figure-" + i, fig.file))))] : null,
    view.session_yaml ? link("session-as-run", "The session as run") : null];
  return el("nav", { id: "toc" }, el("h3", {}, "Contents"), el("ul", {}, items.filter(Boolean).map((i) => el("li", {}, i))));
}

async function showSession(id) {
  const view = await source.get("runs/" + id + "/session");
  const book = await loadLabels(id);
  crumbs(view.name || view.title);
  const table = view.colormap.table;
  const runs = view.runs;
  const iterations = runs[0].iterations.length;
  const state = { iteration: iterations - 1, elites: true, outliers: true, heat: false, heatWhich: "smoothed",
                  opacity: 0.6, image: "depth", pinned: null, hover: null, playing: null, zoom: 1, cx: view.width / 2, cy: view.height / 2 };
  const slider = el("input", { type: "range", id: "iteration", min: 0, max: iterations - 1, step: 1, value: state.iteration });
  const sliderLabel = el("span", { id: "iteration-label" });
  const play = el("button", { id: "play" }, "▶ play");
  const check = (key, label, idName) => {
    const box = el("input", { type: "checkbox", id: idName, checked: state[key] });
    box.addEventListener("change", () => { state[key] = box.checked; redraw(); });
    return [box, el("label", { for: idName }, label)];
  };
  const heatBox = check("heat", "heatmap", "heatmap");
  const heatWhich = el("select", { id: "heatmap-which" }, el("option", { value: "smoothed" }, "smoothed"), el("option", { value: "raw" }, "raw"));
  const opacity = el("input", { type: "range", id: "heatmap-opacity", min: 0, max: 1, step: 0.05, value: state.opacity });
  const imageSelect = el("select", { id: "image" }, el("option", { value: "depth" }, "depth"),
    view.images.color ? el("option", { value: "color" }, "colour") : []);
  const toolbar = el("div", { class: "toolbar" },
    el("label", {}, "iteration", slider, sliderLabel), play,
    el("span", {}, check("elites", "elites", "elites")), el("span", {}, check("outliers", "outliers", "outliers")),
    view.grasp_function ? el("span", {}, heatBox, heatWhich, el("label", {}, "opacity", opacity)) : [],
    el("label", {}, "image", imageSelect),
    el("button", { onclick: () => zoomBy(1 / state.zoom) }, "reset zoom"));
  const panels = el("div", { class: "panels" });
  const side = el("div", { class: "side", id: "side" });
  main.replaceChildren(el("h2", { id: "session-top" }, "Session ", view.title), sessionContents(view), toolbar,
    el("div", { class: "layout" }, el("div", { class: "stage" }, panels, colorBar(table, "expected quality E")), side),
    sessionDetails(view));

  // One panel per run of the CEM, sharing the slider, the zoom and the pin.
  const panelViews = runs.map((run, r) => {
    const image = svg("image", { x: 0, y: 0, width: view.width, height: view.height, href: view.images.depth, preserveAspectRatio: "none" });
    const heat = svg("image", { preserveAspectRatio: "none", class: "heat", visibility: "hidden" });
    const grasps = svg("g", { class: "grasps" });
    const root = svg("svg", { viewBox: "0 0 " + view.width + " " + view.height, "data-run": r, id: "panel-" + r }, image, heat, grasps);
    panels.append(el("div", { class: "panel" }, el("h3", {}, run.name), root));
    return { run, root, image, heat, grasps };
  });

  function zoomBy(factor, x, y) {
    const z = Math.min(16, Math.max(1, state.zoom * factor));
    if (x !== undefined) {  // keep the point under the cursor where it is
      state.cx = x + (state.cx - x) * (state.zoom / z);
      state.cy = y + (state.cy - y) * (state.zoom / z);
    }
    state.zoom = z;
    if (z === 1) { state.cx = view.width / 2; state.cy = view.height / 2; }
    applyZoom();
  }
  function applyZoom() {
    const w = view.width / state.zoom, h = view.height / state.zoom;
    state.cx = Math.min(view.width - w / 2, Math.max(w / 2, state.cx));
    state.cy = Math.min(view.height - h / 2, Math.max(h / 2, state.cy));
    for (const p of panelViews) p.root.setAttribute("viewBox", [state.cx - w / 2, state.cy - h / 2, w, h].join(" "));
  }
  for (const p of panelViews) {
    p.root.addEventListener("wheel", (e) => {
      e.preventDefault();
      const pt = toImage(p.root, e);
      zoomBy(e.deltaY < 0 ? 1.25 : 0.8, pt.x, pt.y);
    }, { passive: false });
    let drag = null;
    p.root.addEventListener("pointerdown", (e) => { if (!e.target.closest(".grasp")) drag = { x: e.clientX, y: e.clientY, cx: state.cx, cy: state.cy }; });
    window.addEventListener("pointerup", () => { drag = null; });
    p.root.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const scale = view.width / state.zoom / p.root.clientWidth;
      state.cx = drag.cx - (e.clientX - drag.x) * scale;
      state.cy = drag.cy - (e.clientY - drag.y) * scale;
      applyZoom();
    });
  }
  function toImage(root, e) {
    const box = root.viewBox.baseVal, rect = root.getBoundingClientRect();
    return { x: box.x + (e.clientX - rect.left) / rect.width * box.width, y: box.y + (e.clientY - rect.top) / rect.height * box.height };
  }

  // A grasp as SVG markup: the jaw axis, the two jaws and the centre in one path and a dot, with
  // the elite's underline, the outlier's cross and the label's ring. Markup, not DOM calls, and
  // one set of listeners a panel (below): a thousand grasps redraw in a few milliseconds.
  const f1 = (v) => v.toFixed(1);
  function glyphMarkup(c, r, best) {
    const [x1, y1, x2, y2] = jawEnds(c);
    const color = colorOf(table, c.E);
    const nx = -Math.sin(c.angle) * 5, ny = Math.cos(c.angle) * 5;
    const pinned = state.pinned && state.pinned.id === c.id;
    const labels = book.items.get(r + "/" + c.id);
    const axis = `M${f1(x1)},${f1(y1)}L${f1(x2)},${f1(y2)}`;
    const jaws = `M${f1(x1 - nx)},${f1(y1 - ny)}L${f1(x1 + nx)},${f1(y1 + ny)}M${f1(x2 - nx)},${f1(y2 - ny)}L${f1(x2 + nx)},${f1(y2 + ny)}`;
    let out = `<g class="grasp${labels && labels.length ? " labelled" : ""}" data-id="${c.id}" data-run="${r}" data-e="${c.E}">`;
    if (c.elite && state.elites) out += `<path d="${axis}" stroke="#fff" stroke-width="4" stroke-linecap="round"/>`;
    const width = best || pinned ? 3 : c.elite && state.elites ? 2.2 : 1.3;
    out += `<path d="${axis}" stroke="${pinned ? "#ff00ff" : best ? "#d62728" : color}" stroke-width="${width}" stroke-linecap="round"/>`;
    out += `<path d="${jaws}" stroke="${color}" stroke-width="1.6" stroke-linecap="round"/>`;
    out += `<circle cx="${f1(c.x)}" cy="${f1(c.y)}" r="${best ? 3 : 1.8}" fill="${best ? "#d62728" : color}"/>`;
    if (labels && labels.length) {
      const mine = labels.find((l) => l.user === book.user) || labels[labels.length - 1];
      const ring = { good: "#2ca02c", bad: "#d62728", unsure: "#7f7f7f" }[mine.value] || "#ff7f0e";
      out += `<circle cx="${f1(c.x)}" cy="${f1(c.y)}" r="6" fill="none" stroke="${ring}" stroke-width="2" class="label-mark"/>`;
    }
    if (c.outlier && state.outliers)
      out += `<path d="M${f1(c.x - 5)},${f1(c.y - 5)}L${f1(c.x + 5)},${f1(c.y + 5)}M${f1(c.x - 5)},${f1(c.y + 5)}L${f1(c.x + 5)},${f1(c.y - 5)}" stroke="#000" stroke-width="1.5"/>`;
    return out + "</g>";
  }
  // The candidates drawn in a panel, by id, for its listeners.
  const drawn = runs.map(() => new Map());
  panelViews.forEach((p, r) => {
    const candidate = (e) => {
      const g = e.target.closest(".grasp");
      return g ? drawn[r].get(Number(g.dataset.id)) : null;
    };
    p.grasps.addEventListener("mouseover", (e) => {
      const c = candidate(e);
      if (c && !(state.hover && state.hover.id === c.id && state.hover.run === r)) {
        state.hover = { id: c.id, run: r };
        showTooltip(e, c, r);
      }
    });
    p.grasps.addEventListener("mousemove", (e) => { if (state.hover) moveTooltip(e); });
    p.grasps.addEventListener("mouseout", (e) => {
      if (!e.relatedTarget || !e.relatedTarget.closest || e.relatedTarget.closest(".grasp") !== e.target.closest(".grasp")) {
        state.hover = null;
        tooltip.hidden = true;
      }
    });
    p.grasps.addEventListener("click", (e) => {
      const c = candidate(e);
      if (!c) return;
      state.pinned = state.pinned && state.pinned.id === c.id ? null : { id: c.id, run: r };
      redraw();
    });
  });

  function showTooltip(e, c, r) {
    const pose = worldPose(view, c);
    const cropUrl = source.url("runs/" + id + "/crop.png?" + query({ run: r, iteration: state.iteration, grasp: c.id }));
    const crop = [];
    if (cropUrl) {
      // The crop turns the jaw axis onto +x: the jaws sit at the centre -/+ width_px / 2, scaled
      // by the crop's 32 / 96 and shown 3x.
      const half = c.width_px / 2 * (32 / 96) * 3, mid = 48;
      crop.push(el("div", { class: "crop" }, el("img", { src: cropUrl, alt: "aligned crop" }),
        svg("svg", { width: 96, height: 96 },
          svg("line", { x1: mid - half, y1: mid - 8, x2: mid - half, y2: mid + 8, stroke: "#d62728", "stroke-width": 2 }),
          svg("line", { x1: mid + half, y1: mid - 8, x2: mid + half, y2: mid + 8, stroke: "#d62728", "stroke-width": 2 }))));
    }
    tooltip.replaceChildren(...crop,
      el("div", { id: "tooltip-id" }, "grasp #" + c.id + (c.elite ? " (elite)" : "") + (c.outlier ? " (outlier)" : "")),
      el("div", { id: "tooltip-e" }, "E = " + fixed(c.E) + ", most likely class " + c.class),
      distributionBars(c.p, view.class_values),
      el("div", {}, "centre (" + fixed(c.x, 1) + ", " + fixed(c.y, 1) + ") px, angle " + fixed(c.angle * 180 / Math.PI, 1) + "°, depth " + fixed(c.depth, 3) + " m"),
      el("div", {}, "world (" + pose.position.map((v) => fixed(v, 3)).join(", ") + ") m"),
      el("div", {}, "jaw axis (" + pose.axis.map((v) => fixed(v, 2)).join(", ") + ")"),
      book.available ? el("div", { id: "tooltip-labels" }, labelSummary(book, book.items.get(r + "/" + c.id))) : []);
    tooltip.hidden = false;
    moveTooltip(e);
  }
  function moveTooltip(e) {
    const w = tooltip.offsetWidth, h = tooltip.offsetHeight;
    tooltip.style.left = Math.min(window.innerWidth - w - 8, e.clientX + 14) + "px";
    tooltip.style.top = Math.min(window.innerHeight - h - 8, e.clientY + 14) + "px";
  }

  function redraw() {
    const it = state.iteration;
    slider.value = it;
    sliderLabel.textContent = it === 0 ? "0 (seeds)" : it + " of " + (iterations - 1);
    for (const [r, p] of panelViews.entries()) {
      p.image.setAttribute("href", state.image === "color" && view.images.color ? view.images.color : view.images.depth);
      if (view.grasp_function) {
        p.heat.setAttribute("visibility", state.heat ? "visible" : "hidden");
        p.heat.setAttribute("opacity", state.opacity);
      }
      const candidates = p.run.iterations[Math.min(it, p.run.iterations.length - 1)].candidates;
      const best = p.run.best.iteration === it ? p.run.best.id : null;
      // Drawn worst first, so the best sit on top.
      const order = [...candidates].sort((a, b) => a.E - b.E);
      drawn[r] = new Map(order.map((c) => [c.id, c]));
      p.grasps.innerHTML = order.map((c) => glyphMarkup(c, r, c.id === best)).join("");
    }
    drawSide();
  }
  let heatDrawn = null;
  function redrawHeat() {
    if (!view.grasp_function || heatDrawn === state.heatWhich) return;
    for (const p of panelViews) drawHeatmap(p.heat, view.grasp_function, state.heatWhich, table);
    heatDrawn = state.heatWhich;
  }

  function drawSide() {
    const best = runs.map((run) => run.iterations[run.best.iteration].candidates.find((c) => c.id === run.best.id));
    const items = [["seed", view.seed ?? "–"], ["image", view.width + " × " + view.height + " px"]];
    runs.forEach((run, r) => items.push([run.name, "best E " + fixed(best[r].E) + " (#" + best[r].id + ", iteration " + run.best.iteration + ")"]));
    runs.forEach((run) => items.push(["drawn", run.iterations[Math.min(state.iteration, run.iterations.length - 1)].candidates.length + " candidates of " + run.name]));
    const children = [el("h3", {}, "Summary"), el("dl", {}, items.flatMap(([k, v]) => [el("dt", {}, k), el("dd", {}, v)]))];
    if (book.available) {
      const labelled = [...book.items.values()].filter((l) => l.length).length;
      children.push(el("h3", {}, "Labels"), el("div", { class: "note", id: "label-help" },
        labelled + " grasps labelled; labelling as " + book.user + ". Hover or pin a grasp, then 0-9 (class), g / b / u (good, bad, unsure), z undoes; n / p walk this iteration's candidates best first."));
    } else if (book.problem) {
      children.push(el("h3", {}, "Labels"), el("div", { class: "note" }, book.problem));
    }
    if (state.pinned) {
      const pinnedLabels = book.items.get(state.pinned.run + "/" + state.pinned.id);
      const where = runs.map((run, r) => run.iterations.filter((it) => it.candidates.some((c) => c.id === state.pinned.id)).map((it) => it.index))
        .map((list, r) => runs[r].name + ": " + (list.length ? list.join(", ") : "none"));
      children.push(el("h3", {}, "Pinned"), el("div", { id: "pinned" }, "grasp #" + state.pinned.id), el("div", { class: "note" }, "in iterations — " + where.join("; ")),
        book.available ? el("div", { id: "pinned-labels" }, labelSummary(book, pinnedLabels)) : []);
    }
    if (view.warnings && view.warnings.length) children.push(el("h3", {}, "Warnings"), el("ul", {}, view.warnings.map((w) => el("li", {}, w))));
    side.replaceChildren(...children);
  }

  slider.addEventListener("input", () => { state.iteration = Number(slider.value); redraw(); });
  const togglePlay = () => {
    if (state.playing) { clearInterval(state.playing); state.playing = null; play.textContent = "▶ play"; return; }
    play.textContent = "❚❚ pause";
    state.playing = setInterval(() => { state.iteration = (state.iteration + 1) % iterations; redraw(); }, 900);
  };
  play.addEventListener("click", togglePlay);
  heatBox[0].addEventListener("change", redrawHeat);
  heatWhich.addEventListener("change", () => { state.heatWhich = heatWhich.value; redrawHeat(); redraw(); });
  opacity.addEventListener("input", () => { state.opacity = Number(opacity.value); redraw(); });
  imageSelect.addEventListener("change", () => { state.image = imageSelect.value; redraw(); });
  stopView = () => { if (state.playing) clearInterval(state.playing); tooltip.hidden = true; };
  viewKeys = (e) => {
    const set = (key, box) => { state[key] = !state[key]; box.checked = state[key]; if (key === "heat") redrawHeat(); redraw(); };
    if (e.key === "ArrowRight") { state.iteration = Math.min(iterations - 1, state.iteration + 1); redraw(); return true; }
    if (e.key === "ArrowLeft") { state.iteration = Math.max(0, state.iteration - 1); redraw(); return true; }
    if (e.key === " ") { togglePlay(); return true; }
    if (e.key === "h" && view.grasp_function) { set("heat", heatBox[0]); return true; }
    if (e.key === "e") { set("elites", document.getElementById("elites")); return true; }
    if (e.key === "o") { set("outliers", document.getElementById("outliers")); return true; }
    if (e.key === "+" || e.key === "=") { zoomBy(1.25); return true; }
    if (e.key === "-") { zoomBy(0.8); return true; }
    if (e.key === "r") { zoomBy(1 / state.zoom); return true; }
    if (e.key === "Escape") { state.pinned = null; redraw(); return true; }
    const current = state.hover || state.pinned;
    const value = labelValueOf(e);
    if (book.available && (value || e.key === "z") && current) {
      postLabel(book, { part: current.run, grasp: current.id }, e.key === "z" ? null : value).then(() => redraw()).catch(() => {});
      return true;
    }
    if (e.key === "n" || e.key === "p") {  // the queue: this iteration's candidates, best first
      const run = runs[state.pinned ? state.pinned.run : 0];
      const list = [...run.iterations[Math.min(state.iteration, run.iterations.length - 1)].candidates].sort((a, b) => b.E - a.E);
      const at = state.pinned ? list.findIndex((c) => c.id === state.pinned.id) : -1;
      const next = list[Math.max(0, Math.min(list.length - 1, at + (e.key === "n" ? 1 : -1)))];
      if (next) { state.pinned = { id: next.id, run: state.pinned ? state.pinned.run : 0 }; redraw(); }
      return true;
    }
    return false;
  };
  redraw();
}

// ---- a dataset ---------------------------------------------------------------------------------

function histogramSvg(answer) {
  const h = answer.histogram, width = 640, height = 200, left = 44, bottom = 28;
  const max = Math.max(1, ...h.counts);
  const span = h.hi > h.lo ? h.hi - h.lo : 1;
  const xOf = (v) => left + (v - h.lo) / span * (width - left - 10);
  const bar = (width - left - 10) / h.counts.length;
  const edges = answer.binning.edges || [];
  return svg("svg", { width, height, id: "histogram", viewBox: `0 0 ${width} ${height}` },
    h.counts.map((c, i) => svg("rect", { x: left + i * bar, y: height - bottom - c / max * (height - bottom - 10), width: Math.max(0.5, bar - 1),
      height: c / max * (height - bottom - 10), fill: "#8ab4f8" })),
    edges.map((e) => svg("line", { x1: xOf(e), x2: xOf(e), y1: 6, y2: height - bottom, stroke: "#d62728", "stroke-width": 1.5, class: "edge" })),
    svg("line", { x1: left, x2: width - 10, y1: height - bottom, y2: height - bottom, stroke: "#333" }),
    [0, 0.5, 1].map((t) => svg("text", { x: left + t * (width - left - 10), y: height - 10, "text-anchor": ["start", "middle", "end"][2 * t], "font-size": 11 }, short(h.lo + t * span))),
    svg("text", { x: 4, y: 14, "font-size": 11 }, max),
    svg("text", { x: width - 10, y: height - bottom - 4, "text-anchor": "end", "font-size": 11 }, answer.metric + " (classes ≥ 1; edges red)"));
}

// A page of a dataset's datapoints as crops, with a cursor that labels: arrows or n / p move it
// (past either end they turn the page through turn(step)), 0-9 / g / b / u label the datapoint
// under it and move on (one key a label), z undoes the last label given here.
function cropGrid(container, datasetId, book, turn) {
  const grid = { items: [], cursor: 0, last: null };
  grid.draw = (items, cursor) => {
    grid.items = items;
    grid.cursor = Math.max(0, Math.min(items.length - 1, cursor));
    container.replaceChildren(...items.map((d, i) => {
      const figure = el("figure", { "data-index": d.index, class: i === grid.cursor && book.available ? "cursor" : "" },
        el("img", { src: source.url("runs/" + datasetId + "/datapoint.png?index=" + d.index), alt: "datapoint " + d.index, loading: "lazy" }),
        el("figcaption", {}, d.caption, el("br"), d.detail,
          book.available ? [el("br"), el("span", { class: "label-summary" }, labelSummary(book, book.items.get(String(d.index))))] : []));
      figure.addEventListener("click", () => { grid.cursor = i; grid.draw(grid.items, i); });
      return figure;
    }));
  };
  const move = (step) => {
    const next = grid.cursor + step;
    if (next < 0 || next >= grid.items.length) { turn(step, step > 0 ? 0 : Infinity); return; }
    grid.draw(grid.items, next);
  };
  grid.keys = (e) => {
    if (e.key === "ArrowRight" || e.key === "n") { move(1); return true; }
    if (e.key === "ArrowLeft" || e.key === "p") { move(-1); return true; }
    const value = labelValueOf(e);
    if (!book.available || !grid.items.length || !(value || e.key === "z")) return false;
    if (e.key === "z") {
      const at = grid.last !== null ? grid.last : grid.cursor;
      const d = grid.items[at];
      if (d) postLabel(book, { index: d.index }, null).then(() => grid.draw(grid.items, at)).catch(() => {});
      grid.last = null;
      return true;
    }
    const at = grid.cursor, d = grid.items[at];
    postLabel(book, { index: d.index }, value).then(() => {
      grid.last = at;
      if (grid.items[at] === d) grid.draw(grid.items, at + 1 < grid.items.length ? at + 1 : at);
    }).catch(() => {});
    return true;
  };
  return grid;
}

async function showDataset(id) {
  const info = await source.get("runs/" + id + "/dataset");
  const book = await loadLabels(id);
  crumbs(info.name);
  const scalarGuess = info.fields.filter((f) => /ferrari|epsilon|metric|quality|grasp_q/i.test(f));
  const state = { metric: scalarGuess.includes("robust_ferrari_canny") ? "robust_ferrari_canny" : scalarGuess[0] || info.fields[0],
                  method: "jenks-normalised", classes: 6, threshold: 0.002, cls: 1, order: "index", seed: 0, filter: "", page: 0, pages: 1, cursor: 0 };
  const metric = el("select", { id: "metric" }, info.fields.map((f) => el("option", { value: f, selected: f === state.metric }, f)));
  const method = el("select", { id: "method" }, info.methods.map((m) => el("option", { value: m, selected: m === state.method }, m)));
  const classes = el("input", { type: "number", id: "classes", min: 2, max: 64, value: state.classes, style: "width:4rem" });
  const threshold = el("input", { type: "number", id: "threshold", step: "any", value: state.threshold, style: "width:6rem" });
  const filter = el("input", { type: "text", id: "filter-expression", size: 50, placeholder: "robust_ferrari_canny > 0.002 and collision_free == 1" });
  const order = el("select", { id: "order" }, el("option", { value: "index" }, "index order"), el("option", { value: "edge" }, "nearest an edge first"),
    el("option", { value: "random" }, "a random sample"));
  const seed = el("input", { type: "number", id: "seed", min: 0, value: 0, style: "width:4rem", title: "the random sample's seed" });
  const summary = el("div", { id: "bins-summary" });
  const chips = el("div", { class: "chips", id: "classes-chips" });
  const crops = el("div", { class: "crops", id: "crops" });
  const pager = el("div", { class: "toolbar" });
  main.replaceChildren(el("h2", {}, "Dataset ", info.name, el("span", { class: "note" }, " — " + info.shards + " shards")),
    el("div", { class: "toolbar" }, el("label", {}, "metric", metric), el("label", {}, "method", method),
      el("label", {}, "classes", classes), el("label", {}, "threshold", threshold)),
    summary, el("h3", {}, "Datapoints"),
    el("div", { class: "toolbar" }, chips, order, el("label", {}, "seed", seed), el("label", {}, "filter", filter), el("button", { id: "apply-filter", onclick: () => { state.filter = filter.value; state.page = 0; drawPage(); } }, "apply")),
    pager, crops,
    book.available ? el("p", { class: "note", id: "label-help" }, "Labelling as " + book.user + ": arrows or n / p move the cursor, 0-9 a class, g / b / u good, bad, unsure (then on to the next), z undoes.")
                   : el("p", { class: "note" }, book.problem || "Labelling needs graspscope serve."));
  const grid = cropGrid(crops, id, book, (step, cursor) => { if (turn(step)) state.cursor = cursor; });
  const binQuery = () => query({ metric: state.metric, method: state.method, classes: state.classes, threshold: state.threshold });
  let binning = null;
  async function drawBins() {
    summary.replaceChildren(el("p", { class: "note" }, "binning…"));
    try {
      const answer = await source.get("runs/" + id + "/bins?" + binQuery());
      binning = answer.binning;
      const b = answer.binning, s = answer.stability;
      summary.replaceChildren(histogramSvg(answer),
        el("table", { class: "plain", id: "bins-table" },
          el("tr", {}, el("th", {}, "class"), b.counts.map((_, k) => el("th", {}, k))),
          el("tr", {}, el("td", {}, "count"), b.counts.map((c) => el("td", {}, c))),
          el("tr", {}, el("td", {}, "mean"), b.means.map((m) => el("td", {}, short(m)))),
          el("tr", {}, el("td", {}, "edge above"), b.counts.map((_, k) => el("td", {}, k >= 1 && k - 1 < b.edges.length ? short(b.edges[k - 1]) : "")))),
        el("p", {}, "GVF " + fixed(b.gvf) + "; " + fixed(100 * s.share_near_edges, 1) + " % of values near an edge; labels changing on resampling: mean " +
          fixed(100 * s.label_change, 1) + " %, max " + fixed(100 * s.label_change_max, 1) + " %" +
          (answer.damaged_shards ? "; " + answer.damaged_shards + " damaged shards left out" : "")),
        ...(b.warnings.length ? [el("p", { class: "error" }, b.warnings.join("; "))] : []));
      chips.replaceChildren(el("button", { class: state.cls === -1 ? "on" : "", onclick: () => { state.cls = -1; state.page = 0; drawPage(); } }, "all"),
        ...b.counts.map((c, k) => el("button", { class: state.cls === k ? "on" : "", "data-class": k, onclick: () => { state.cls = k; state.page = 0; drawPage(); } }, "class " + k + " (" + c + ")")));
      drawPage();
    } catch (error) {
      summary.replaceChildren(el("p", { class: "error" }, error.message));
    }
  }
  async function drawPage() {
    for (const b of chips.children) b.className = (b.dataset.class === undefined ? state.cls === -1 : Number(b.dataset.class) === state.cls) ? "on" : "";
    try {
      const answer = await source.get("runs/" + id + "/datapoints?" + binQuery() + "&" + query({ class: state.cls, order: state.order, seed: state.order === "random" ? state.seed : "", filter: state.filter, page: state.page, per_page: 60 }));
      state.pages = Math.max(1, Math.ceil(answer.total / 60));
      const pages = Math.max(1, Math.ceil(answer.total / 60));
      pager.replaceChildren(el("button", { onclick: () => turn(-1), disabled: state.page === 0 }, "◀ previous"),
        el("span", { id: "page-label" }, "page " + (state.page + 1) + " of " + pages + " (" + answer.total + " datapoints)"),
        el("button", { onclick: () => turn(1), disabled: state.page + 1 >= pages }, "next ▶"));
      grid.draw(answer.items.map((d) => Object.assign(d, { caption: "#" + d.index + " · class " + d.class, detail: short(d.metric) })),
        state.cursor === Infinity ? answer.items.length - 1 : state.cursor);
      state.cursor = 0;
    } catch (error) {
      crops.replaceChildren(el("p", { class: "error", id: "datapoints-error" }, error.message));
    }
  }
  // Turns the page; false at either end.
  function turn(step) {
    const page = Math.max(0, Math.min((state.pages || 1) - 1, state.page + step));
    if (page === state.page) return false;
    state.page = page;
    drawPage();
    return true;
  }
  for (const [input, key] of [[metric, "metric"], [method, "method"], [classes, "classes"], [threshold, "threshold"]])
    input.addEventListener("change", () => { state[key] = input.value; state.page = 0; drawBins(); });
  order.addEventListener("change", () => { state.order = order.value; state.page = 0; drawPage(); });
  seed.addEventListener("change", () => { state.seed = seed.value; state.page = 0; drawPage(); });
  filter.addEventListener("keydown", (e) => { if (e.key === "Enter") { state.filter = filter.value; state.page = 0; drawPage(); } });
  viewKeys = (e) => grid.keys(e);
  await drawBins();
}

async function showAudit(id) {
  const answer = await source.get("runs/" + id + "/audit");
  crumbs(answer.name);
  const a = answer.audit;
  const methods = Object.values(a.methods || {});
  const shuffle = a.shuffle || {};
  main.replaceChildren(el("h2", {}, "Audit ", answer.name),
    el("p", {}, a.count + " datapoints in " + a.shards + " shards of " + a.dataset + "; " + a.collisions + " collisions (" + a.collisions_from + "), " +
      a.positives + " positives (" + a.metric + " > " + a.threshold + "), " + a.nonfinite + " non-finite"),
    answer.dataset_id ? el("p", {}, el("a", { href: "#/dataset/" + answer.dataset_id, id: "open-dataset" }, "Open the dataset: change the method, class count or threshold, see each class's crops"))
                      : el("p", { class: "note" }, source.offline ? "Serve the dataset with graspscope serve to browse its datapoints." : "The dataset is not under the served folders: serve it too to browse its datapoints."),
    ...((a.damaged || []).length ? [el("h3", { class: "error" }, a.damaged.length + " damaged shards, skipped"),
      el("table", { class: "plain", id: "damaged" }, el("tr", {}, el("th", {}, "shard"), el("th", {}, "file"), el("th", {}, "reason")),
        a.damaged.map((d) => el("tr", {}, el("td", {}, d.shard), el("td", {}, d.file), el("td", {}, d.reason))))] : []),
    el("h3", {}, "Binning methods"),
    el("table", { class: "plain", id: "methods" },
      el("tr", {}, el("th", {}, "method"), el("th", {}, "edges"), el("th", {}, "counts"), el("th", {}, "GVF"), el("th", {}, "near an edge"), el("th", {}, "labels changing")),
      methods.map((m) => el("tr", {}, el("td", {}, m.method), el("td", {}, (m.edges || []).map(short).join(", ")), el("td", {}, (m.counts || []).join(", ")),
        el("td", {}, fixed(m.gvf)), el("td", {}, m.stability ? fixed(100 * m.stability.share_near_edges, 1) + " %" : "–"),
        el("td", {}, m.stability ? fixed(100 * m.stability.label_change, 1) + " %" : "–")))),
    el("h3", {}, "Shuffle check"),
    el("p", { id: "shuffle" }, shuffle.measured ? "consecutive images differ by " + short(shuffle.consecutive) + " m on average, random pairs by " + short(shuffle.random) +
      " m: ratio " + fixed(shuffle.ratio) + (shuffle.flagged ? " — consecutive images are alike: the data look unshuffled" : " (no sign of unshuffled data)")
      : "not measured (no " + shuffle.image_field + " field)"),
    ...((answer.figures || []).length ? [el("h3", {}, "Figures")] : []), ...figureList(answer.figures));
}

// ---- a confusion -------------------------------------------------------------------------------

async function showConfusion(id) {
  const answer = await source.get("runs/" + id + "/confusion");
  crumbs(answer.name);
  const samples = el("div", { id: "cell-samples" });
  const models = el("div", { class: "models" });
  main.replaceChildren(el("h2", {}, "Confusion ", answer.name), models, samples,
    ...((answer.figures || []).length ? [el("h3", {}, "Figures")] : []), ...figureList(answer.figures));
  answer.models.forEach((m, model) => {
    const k = m.matrix.length;
    const rowMax = m.matrix.map((row) => Math.max(1, ...row));
    const table = el("table", { class: "matrix", "data-model": model },
      el("tr", {}, el("th", {}, "true \\ pred"), m.matrix.map((_, c) => el("th", {}, c))),
      m.matrix.map((row, t) => el("tr", {}, el("th", {}, t), row.map((count, p) => {
        const shade = count / rowMax[t];
        const td = el("td", { "data-truth": t, "data-pred": p, style: `background: rgba(26,115,232,${(0.08 + 0.8 * shade).toFixed(3)}); color: ${shade > 0.55 ? "#fff" : "#000"}` }, count);
        td.addEventListener("click", () => openCell(model, t, p, td));
        return td;
      }))));
    models.append(el("div", {}, el("h3", {}, m.name || "model", " — accuracy " + fixed(m.accuracy) + ", QWK " + fixed(m.qwk) + ", MAE " + fixed(m.mae) + " bins"), table));
    void k;
  });
  const book = answer.dataset_id ? await loadLabels(answer.dataset_id) : { available: false, items: new Map() };
  let grid = null;
  viewKeys = (e) => (grid ? grid.keys(e) : false);
  async function openCell(model, t, p, td) {
    for (const c of document.querySelectorAll("table.matrix td.on")) c.classList.remove("on");
    td.classList.add("on");
    if (!answer.has_samples) { samples.replaceChildren(el("p", { class: "note" }, "This confusion folder has no samples.npz: run confusion again to list a cell's samples.")); return; }
    try {
      const cell = await source.get("runs/" + id + "/cell?" + query({ model, truth: t, pred: p, per_page: 60 }));
      const crops = el("div", { class: "crops" });
      samples.replaceChildren(el("h3", {}, "true " + t + ", predicted " + p + ": " + cell.total + " samples"), crops,
        ...(cell.montage && !answer.dataset_id ? [el("img", { src: cell.montage, alt: "the cell's samples", id: "cell-montage", class: "montage" })] : []));
      const describe = (s) => "true " + s.truth + ", pred " + s.pred + (s.E !== undefined ? ", E " + fixed(s.E, 2) : "");
      if (answer.dataset_id && cell.items.every((s) => s.id !== undefined)) {
        grid = cropGrid(crops, answer.dataset_id, book, () => {});
        grid.draw(cell.items.map((s) => ({ index: s.id, sample: s.sample, caption: "sample " + s.sample + " · #" + s.id, detail: describe(s) })), 0);
        for (const [i, f] of [...crops.children].entries()) {
          f.dataset.sample = cell.items[i].sample;
          if (cell.items[i].p) f.append(distributionBars(cell.items[i].p, null));
        }
      } else {
        grid = null;
        crops.replaceChildren(...cell.items.map((s) => el("figure", { "data-sample": s.sample },
          el("figcaption", {}, "sample " + s.sample, el("br"), describe(s)), s.p ? distributionBars(s.p, null) : [])));
      }
    } catch (error) {
      samples.replaceChildren(el("p", { class: "error" }, error.message));
    }
  }
}

// ---- any other run: its files --------------------------------------------------------------------

async function showRun(id) {
  const run = await source.get("runs/" + id);
  crumbs(run.name);
  main.replaceChildren(el("h2", {}, run.kind + " ", run.name),
    el("pre", {}, JSON.stringify(run.summary, null, 2)),
    el("div", { class: "artifacts" }, run.artifacts.filter((a) => !a.path.endsWith("/")).map((a) => el("div", {},
      el("h3", {}, el("a", { href: source.url("runs/" + id + "/files/" + a.path), target: "_blank" }, a.path),
        el("span", { class: "note" }, " — " + a.kind)),
      a.path.endsWith(".png") ? el("img", { src: source.url("runs/" + id + "/files/" + a.path), alt: a.kind, loading: "lazy" }) : []))));
}

// ---- routing and keys ----------------------------------------------------------------------------

const views = { session: showSession, dataset: showDataset, audit: showAudit, confusion: showConfusion, run: showRun };

async function route() {
  delete document.body.dataset.ready;  // set again once the view is drawn (tests wait for it)
  stopView();
  stopView = () => {};
  viewKeys = () => false;
  tooltip.hidden = true;
  const hash = location.hash.replace(/^#\/?/, "") || (embedded ? embedded.start : "");
  const [kind, id] = hash.split("/");
  try {
    if (!kind) {
      if (source.offline) { location.hash = "#/" + embedded.start; return; }
      await showIndex();
    } else if (views[kind] && /^[0-9a-f]{16}$/.test(id || "")) {
      await views[kind](id);
    } else {
      throw new Error("no such view: #/" + hash);
    }
  } catch (error) {
    showError(error);
  }
  document.body.dataset.ready = hash || "index";
}

document.getElementById("mode").textContent = embedded ? "report (read-only, offline)" : "served";
if (embedded) document.getElementById("home").setAttribute("href", "#/" + embedded.start);
if (!embedded && location.search.includes("token=")) history.replaceState(null, "", location.pathname + location.hash);
document.getElementById("keys").addEventListener("click", () => { const h = document.getElementById("help"); h.hidden = !h.hidden; });
window.addEventListener("hashchange", route);
window.addEventListener("keydown", (e) => {
  if (e.target.matches("input[type=text], input[type=search], input[type=number], select")) {
    if (e.key === "Escape") e.target.blur();
    return;
  }
  if (e.key === "Escape" && !lightbox.hidden) { lightbox.hidden = true; e.preventDefault(); return; }
  if (e.key === "?") { const h = document.getElementById("help"); h.hidden = !h.hidden; e.preventDefault(); return; }
  if (e.key === "Backspace" && !embedded) { location.hash = "#/"; e.preventDefault(); return; }
  if (viewKeys(e)) e.preventDefault();
});
route();
