// termes grid view: the top-down picture of a workspace that both the
// offline replay page (render/src/replay.html) and the live dashboard
// (dashboard/src/dashboard.html) draw. Cells are shaded by height (blocks
// above the goal height in the ramp colour, cells below it outlined dashed),
// with the height written in when cells are large enough; robots are circles
// coloured by id, with a square on one that carries a block. Both pages
// inline this file (render::grid_view_script()), so neither loads anything.
//
// termesGridView(svg, rows, cols, target, maxH) fills the <svg> element and
// returns { drawCells(h), drawRobot(id, cell, carrying), setMaxHeight(m) }:
// h and target are flat row-major height arrays, cell a linear cell index
// (-1 = off-grid). Stable DOM: rect.cell[data-r][data-c][data-h][data-target],
// text.height-label, g.robot#robot-K[data-robot][data-cell][data-carrying].
"use strict";
function termesGridView(view, rows, cols, target, maxH) {
  const SVGNS = "http://www.w3.org/2000/svg";
  const n = rows * cols;
  const px = Math.max(4, Math.min(48, Math.floor(Math.min(960 / cols, 640 / rows))));
  view.setAttribute("width", cols * px);
  view.setAttribute("height", rows * px);
  view.setAttribute("viewBox", "0 0 " + cols * px + " " + rows * px);
  const labels = px >= 16;
  let scale = Math.max(1, maxH);
  function mix(a, b, t) {
    return "rgb(" + a.map((v, i) => Math.round(v + (b[i] - v) * t)).join(",") + ")";
  }
  function fill(hv, gv) {
    if (hv <= 0) return "#f7f5f0";
    const t = scale > 1 ? Math.min(1, (hv - 1) / (scale - 1)) : 0;
    return hv > gv ? mix([207, 232, 245], [31, 95, 139], t) : mix([243, 223, 162], [138, 90, 25], t);
  }
  const rects = [], texts = [], shown = new Int32Array(n).fill(-1);
  const cellLayer = document.createElementNS(SVGNS, "g");
  const labelLayer = document.createElementNS(SVGNS, "g");
  labelLayer.setAttribute("font-size", Math.round(0.42 * px));
  for (let r = 0; r < rows; r++)
    for (let c = 0; c < cols; c++) {
      const rect = document.createElementNS(SVGNS, "rect");
      rect.setAttribute("class", "cell");
      rect.setAttribute("data-r", r);
      rect.setAttribute("data-c", c);
      rect.setAttribute("data-target", target[r * cols + c]);
      rect.setAttribute("x", c * px);
      rect.setAttribute("y", r * px);
      rect.setAttribute("width", px);
      rect.setAttribute("height", px);
      cellLayer.appendChild(rect);
      rects.push(rect);
      if (labels) {
        const text = document.createElementNS(SVGNS, "text");
        text.setAttribute("class", "height-label");
        text.setAttribute("x", (c + 0.5) * px);
        text.setAttribute("y", (r + 0.5) * px);
        labelLayer.appendChild(text);
        texts.push(text);
      }
    }
  view.appendChild(cellLayer);
  view.appendChild(labelLayer);
  const robotLayer = document.createElementNS(SVGNS, "g");
  view.appendChild(robotLayer);
  const glyphs = new Map();  // robot id -> { g, cell, carrying }
  const rad = 0.34 * px;

  function glyph(k) {
    let e = glyphs.get(k);
    if (e) return e;
    const g = document.createElementNS(SVGNS, "g");
    g.setAttribute("class", "robot");
    g.setAttribute("id", "robot-" + k);
    g.setAttribute("data-robot", k);
    const circle = document.createElementNS(SVGNS, "circle");
    circle.setAttribute("r", rad);
    circle.setAttribute("fill", "hsl(" + ((k * 137.508) % 360) + ", 65%, 45%)");
    g.appendChild(circle);
    if (rad >= 6) {
      const text = document.createElementNS(SVGNS, "text");
      text.setAttribute("font-size", Math.round(0.9 * rad));
      text.textContent = k;
      g.appendChild(text);
    }
    const block = document.createElementNS(SVGNS, "rect");
    block.setAttribute("class", "carried");
    block.setAttribute("x", 0.45 * rad);
    block.setAttribute("y", -1.15 * rad);
    block.setAttribute("width", 0.7 * rad);
    block.setAttribute("height", 0.7 * rad);
    g.appendChild(block);
    // Keep the layer in id order, whatever order robots appear in.
    let before = null;
    for (const [id, other] of glyphs)
      if (id > k && (before === null || id < Number(before.getAttribute("data-robot"))))
        before = other.g;
    robotLayer.insertBefore(g, before);
    e = { g, cell: -2, carrying: -1 };
    glyphs.set(k, e);
    return e;
  }

  return {
    // Every cell's height, from a flat row-major array.
    drawCells(h) {
      for (let i = 0; i < n; i++) {
        if (shown[i] === h[i]) continue;
        shown[i] = h[i];
        const rect = rects[i];
        rect.setAttribute("data-h", h[i]);
        rect.setAttribute("fill", fill(h[i], target[i]));
        rect.setAttribute("class", h[i] < target[i] ? "cell unfinished" : "cell");
        if (labels) texts[i].textContent = h[i] > 0 ? h[i] : "";
      }
    },
    // One robot: on `cell`, or hidden when cell < 0.
    drawRobot(k, cell, carrying) {
      const e = glyph(k);
      const c = carrying ? 1 : 0;
      if (e.cell !== cell) {
        e.cell = cell;
        e.g.setAttribute("data-cell", cell);
        if (cell < 0) {
          e.g.setAttribute("display", "none");
        } else {
          e.g.removeAttribute("display");
          e.g.setAttribute("transform", "translate(" + ((cell % cols) + 0.5) * px + "," +
                                            (Math.floor(cell / cols) + 0.5) * px + ")");
        }
      }
      if (e.carrying !== c) {
        e.carrying = c;
        e.g.setAttribute("data-carrying", c);
        e.g.lastChild.setAttribute("display", c ? "inline" : "none");
      }
    },
    // Hides every robot not in `ids` (a Set).
    hideOthers(ids) {
      for (const [k, e] of glyphs)
        if (!ids.has(k) && e.cell !== -1) this.drawRobot(k, -1, false);
    },
    // The height at which shading is darkest; redraws when it changes.
    setMaxHeight(m) {
      m = Math.max(1, m);
      if (m === scale) return;
      scale = m;
      shown.fill(-1);
    },
  };
}
