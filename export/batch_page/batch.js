// The batch report: draws the items table (sortable by any column, filtered by text and state),
// the figures across items, the models' metrics and the failures from the JSON the page holds.
// Works from file:// with nothing fetched.
"use strict";

const data = JSON.parse(document.getElementById("batch-data").textContent);

function el(tag, attributes, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes || {})) {
    if (value === undefined || value === null) continue;
    node.setAttribute(key, value);
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null) continue;
    node.append(child instanceof Node ? child : String(child));
  }
  return node;
}

function fixed(value, digits) {
  return value === null || value === undefined ? "" : Number(value).toFixed(digits);
}

// Each column: its heading, the value it sorts by, and the cell it draws.
const columns = [
  { name: "", sort: null, cell: (r) => r.thumbnail
      ? el("a", { href: r.report }, el("img", { class: "thumbnail", src: r.thumbnail, alt: "grasps of " + r.object }))
      : "" },
  { name: "id", sort: (r) => r.id, cell: (r) => el("code", {}, r.id) },
  { name: "kind", sort: (r) => r.kind, cell: (r) => r.kind },
  { name: "object", sort: (r) => r.object, cell: (r) => r.report ? el("a", { href: r.report }, r.object) : r.object },
  { name: "pose", sort: (r) => r.pose, cell: (r) => r.pose ?? "", number: true },
  { name: "scorer", sort: (r) => r.scorer, cell: (r) => r.scorer },
  { name: "seed", sort: (r) => r.seed, cell: (r) => r.seed ?? "", number: true },
  { name: "best E", sort: (r) => r.best_expected, cell: (r) => fixed(r.best_expected, 3), number: true },
  { name: "class", sort: (r) => r.best_class, cell: (r) => r.best_class ?? "", number: true },
  { name: "elite E per iteration", sort: (r) => (r.elite_expected || []).at(-1),
    cell: (r) => (r.elite_expected || []).map((e) => fixed(e, 3)).join(" \u2192 ") },
  { name: "grasps sampled", sort: (r) => r.grasps_sampled, cell: (r) => r.grasps_sampled ?? "", number: true },
  { name: "warnings", sort: (r) => (r.warnings || []).length,
    cell: (r) => (r.warnings || []).length ? el("span", { title: r.warnings.join("\n") }, r.warnings.length) : "",
    number: true },
  { name: "state", sort: (r) => r.state, cell: (r) => r.state === "failed"
      ? el("span", { title: r.failure }, "failed (exit " + r.exit_code + ")") : r.state },
  { name: "seconds", sort: (r) => r.seconds, cell: (r) => fixed(r.seconds, 1), number: true },
];

function compare(a, b) {
  return typeof a === "number" && typeof b === "number" ? a - b : String(a).localeCompare(String(b));
}

function itemsSection() {
  let sortColumn = -1;
  let descending = false;
  const search = el("input", { type: "search", placeholder: "filter: object, scorer, id, message\u2026", "aria-label": "filter items" });
  const state = el("select", { "aria-label": "state" },
    ["all", "done", "failed", "missing"].map((s) => el("option", { value: s }, s)));
  const shown = el("span", { class: "shown" });
  const head = el("tr", {}, columns.map((c, i) => {
    const th = el("th", { scope: "col" }, c.name);
    if (c.sort) th.addEventListener("click", () => {
      descending = sortColumn === i ? !descending : false;
      sortColumn = i;
      draw();
    });
    return th;
  }));
  const body = el("tbody");
  function draw() {
    const words = search.value.toLowerCase().split(/\s+/).filter(Boolean);
    let rows = data.rows.filter((r) => state.value === "all" || r.state === state.value);
    rows = rows.filter((r) => {
      const text = [r.id, r.kind, r.object, r.scorer, r.state, r.failure, "pose " + r.pose, "seed " + r.seed]
        .join(" ").toLowerCase();
      return words.every((w) => text.includes(w));
    });
    if (sortColumn >= 0) {
      const key = columns[sortColumn].sort;
      const missing = (v) => v === null || v === undefined || v === "";
      // Rows without the value stay last in either direction.
      rows = rows.slice().sort((a, b) => missing(key(a)) - missing(key(b)) ||
        (descending ? -1 : 1) * compare(key(a), key(b)));
    }
    head.querySelectorAll("th").forEach((th, i) => {
      if (i === sortColumn) th.setAttribute("aria-sort", descending ? "descending" : "ascending");
      else th.removeAttribute("aria-sort");
    });
    body.replaceChildren(...rows.map((r) => el("tr", { class: r.state, "data-id": r.id },
      columns.map((c) => el("td", { class: c.number ? "number" : null }, c.cell(r))))));
    shown.textContent = rows.length + " of " + data.rows.length + " items";
  }
  search.addEventListener("input", draw);
  state.addEventListener("change", draw);
  draw();
  return el("section", { id: "items" }, el("h2", {}, "Items"),
    el("div", { class: "controls" }, search, state, shown),
    el("table", { id: "items-table" }, el("thead", {}, head), body));
}

function figuresSection() {
  if (!data.figures.length) return null;
  return el("section", { id: "figures" }, el("h2", {}, "Across items"),
    el("div", { class: "figures" }, data.figures.map((f) =>
      el("figure", {}, el("img", { src: f.src, alt: f.caption }), el("figcaption", {}, f.caption)))));
}

function modelsSection() {
  const models = data.rows.filter((r) => r.kind === "confusion");
  if (!models.length) return null;
  const table = el("table", { id: "models-table" },
    el("thead", {}, el("tr", {}, ["model", "samples", "accuracy", "MAE (bins)", "off-by-one", "QWK", "state"]
      .map((h) => el("th", { scope: "col" }, h)))),
    el("tbody", {}, models.map((r) => el("tr", { class: r.state }, [
      el("td", {}, r.report ? el("a", { href: r.report }, r.object) : r.object),
      el("td", { class: "number" }, r.samples ?? ""),
      el("td", { class: "number" }, fixed(r.accuracy, 3)),
      el("td", { class: "number" }, fixed(r.mae, 3)),
      el("td", { class: "number" }, fixed(r.off_by_one, 3)),
      el("td", { class: "number" }, fixed(r.qwk, 3)),
      el("td", {}, r.state === "failed" ? "failed: " + r.failure : r.state),
    ]))));
  const figures = el("div", { class: "figures" }, models.filter((r) => r.figure).map((r) =>
    el("figure", {}, el("img", { src: r.figure, alt: "confusion matrix of " + r.object }),
      el("figcaption", {}, r.object + ": confusion matrix (rows: true class, columns: predicted)"))));
  return el("section", { id: "models" }, el("h2", {}, "Models"), table, figures);
}

function auditsSection() {
  const audits = data.rows.filter((r) => r.kind === "audit");
  if (!audits.length) return null;
  return el("section", { id: "audits" }, el("h2", {}, "Audits"),
    el("table", {}, el("thead", {}, el("tr", {}, ["dataset", "datapoints", "damaged shards", "positives", "state"]
      .map((h) => el("th", { scope: "col" }, h)))),
    el("tbody", {}, audits.map((r) => el("tr", { class: r.state }, [
      el("td", {}, r.report ? el("a", { href: r.report }, r.object) : r.object),
      el("td", { class: "number" }, r.datapoints ?? ""),
      el("td", { class: "number" }, r.damaged_shards ?? ""),
      el("td", { class: "number" }, r.positives ?? ""),
      el("td", {}, r.state === "failed" ? "failed: " + r.failure : r.state),
    ])))));
}

function failuresSection() {
  const failed = data.rows.filter((r) => r.state === "failed");
  const section = el("section", { id: "failures" }, el("h2", {}, "Failures"));
  if (!failed.length) {
    section.append(el("p", { class: "empty" }, "No item failed."));
    return section;
  }
  section.append(el("table", { id: "failures-table" },
    el("thead", {}, el("tr", {}, ["id", "item", "exit", "message", "log"].map((h) => el("th", { scope: "col" }, h)))),
    el("tbody", {}, failed.map((r) => el("tr", {}, [
      el("td", {}, el("code", {}, r.id)),
      el("td", {}, r.description),
      el("td", { class: "number" }, r.exit_code),
      el("td", {}, r.failure),
      el("td", {}, el("a", { href: r.log }, "stderr")),
    ])))));
  return section;
}

document.getElementById("title").textContent = data.title;
document.getElementById("counts").textContent = data.counts;
const sections = [itemsSection(), figuresSection(), modelsSection(), auditsSection(), failuresSection()]
  .filter(Boolean);
document.getElementById("report").replaceChildren(...sections);
document.getElementById("contents").replaceChildren(...sections.map((s) =>
  el("a", { href: "#" + s.id }, s.querySelector("h2").textContent)));
