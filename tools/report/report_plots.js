// smacfit HTML report: the plots of a fit's distributions, which report.js draws from the
// embedded result: a histogram per unknown of the Monte Carlo re-fits, and of the posterior
// (`posterior_draws`, cases/case-format.md, "Results") a histogram per impact speed with its
// median and 16/84 % and 5/95 % bounds, and a corner plot of the speeds (each pair's draws
// scattered, each speed's histogram on the diagonal). Plain JavaScript, no network; the same
// result draws the same plots. Loaded before report.js, which takes them from
// window.smacfitPlots; every text is placed clear of the others, and textOverlaps() measures
// that in the browser for the self-test (tests/report/browser_test.cpp).
window.smacfitPlots = (function () {
  'use strict';

  const SVG_NS = 'http://www.w3.org/2000/svg';
  const FONT = 'Helvetica, Arial, sans-serif';

  function svgEl(tag, attributes) {
    const node = document.createElementNS(SVG_NS, tag);
    for (const [key, value] of Object.entries(attributes || {})) {
      if (key === 'text') node.textContent = value;
      else node.setAttribute(key, String(value));
    }
    return node;
  }
  function chartBox(container, svg, maxWidth) {
    const box = document.createElement('div');
    box.className = 'chart';
    if (maxWidth) box.style.maxWidth = maxWidth + 'px';  // a corner plot no larger than its text needs
    box.appendChild(svg);
    container.appendChild(box);
  }
  function niceStep(raw) {
    if (!(raw > 0)) return 1;
    const base = Math.pow(10, Math.floor(Math.log10(raw)));
    const f = raw / base;
    return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * base;
  }
  // A number with `decimals` decimals, never "-0.00": a value that rounds to zero (a tick summed
  // up to -1e-17) has no sign, as core/units.h fixed_text writes it.
  function fixed(value, decimals) {
    const text = value.toFixed(decimals);
    return Number(text) === 0 ? text.replace('-', '') : text;
  }
  function tickLabel(value, step) {
    const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    return fixed(value, decimals);
  }
  // A text's advance width in px, estimated generously (DejaVu Sans averages about 0.62 em, bold
  // 10 % wider), as tools/report/label_placement.h does for the scene.
  function textWidth(text, size, bold) { return String(text).length * size * 0.62 * (bold ? 1.1 : 1); }
  // The font size, at most `size` and at least 7 px, at which `text` fits in `width` px.
  function fittedSize(text, size, width, bold) {
    return Math.max(7, Math.min(size, width / Math.max(1, textWidth(text, 1, bold))));
  }
  function known(v) { return v !== null && v !== undefined && Number.isFinite(v); }
  // The smallest and largest of `values` and of the `extra` values that are numbers; a range of
  // one unit around a single value.
  function extent(values, extra) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const v of values.concat((extra || []).filter(known))) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
    if (!Number.isFinite(lo)) return [0, 1];
    return hi - lo < 1e-9 ? [lo - 0.5, hi + 0.5] : [lo, hi];
  }
  function binCounts(values, lo, hi, bins) {
    const counts = new Array(bins).fill(0);
    for (const v of values) counts[Math.max(0, Math.min(bins - 1, Math.floor((v - lo) / (hi - lo) * bins)))] += 1;
    return counts;
  }
  function binCount(n) { return Math.max(5, Math.min(30, Math.round(Math.sqrt(n) * 2))); }

  // Places the marker labels of a histogram (percentiles and the best fit) in rows 12 px apart
  // below the top of the plot: each beside its line, right or left, in the first row where it
  // overlaps no label already placed (after ten rows, centred on its line). Deterministic.
  function placeMarkLabels(marks, X, left, right, top) {
    const placed = [];
    return marks.map(([name, v, colour]) => {
      const w = textWidth(name, 10, false);
      const x = X(v);
      for (let row = 0; row < 10; ++row) {
        for (const x0 of [x + 3, x - 3 - w]) {
          const fits = x0 >= left && x0 + w <= right;
          if (fits && placed.every((p) => p.row !== row || p.x1 + 2 <= x0 || x0 + w + 2 <= p.x0)) {
            placed.push({ x0: x0, x1: x0 + w, row: row });
            return { name: name, colour: colour, x: x0, y: top + 10 + 12 * row };
          }
        }
      }
      return { name: name, colour: colour, x: Math.max(left, x - w / 2), y: top + 10 };
    });
  }

  // Tick labels along a horizontal axis at `y`, each clear of the one before (`state.right`,
  // shared by the axes of one row of plots).
  function xTickLabels(svg, X, lo, hi, y, state, divisions) {
    const step = niceStep((hi - lo) / divisions);
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-6; v += step) {
      const label = tickLabel(v, step);
      const half = textWidth(label, 10, false) / 2;
      if (X(v) - half < state.right + 4) continue;
      state.right = X(v) + half;
      svg.appendChild(svgEl('text', { x: X(v), y: y, 'font-size': 10, 'text-anchor': 'middle', fill: '#444',
                                      text: label }));
    }
  }

  // The title lines of a plot: the name in bold (smaller when long, so that it fits), then a key.
  function titles(svg, width, name, key) {
    svg.appendChild(svgEl('text', { class: 'histogram-title', x: 8, y: 16, 'font-size': fittedSize(name, 13, width - 16, true),
                                    'font-weight': 'bold', fill: '#222', text: name }));
    svg.appendChild(svgEl('text', { class: 'histogram-key', x: 8, y: 31, 'font-size': fittedSize(key, 10.5, width - 16, false),
                                    fill: '#555', text: key }));
  }

  // A histogram of `spec.values` ({name, unit, values, what, cls, marks [[label, value, colour,
  // solid]]}), its marks drawn as vertical lines with their labels, in a plot 380 x 200 px.
  function histogram(container, spec) {
    const width = 380;
    const height = 200;
    const m = { left: 40, right: 12, top: 42, bottom: 44 };
    const unit = spec.unit ? spec.unit : '';
    const values = spec.values;
    const name = String(spec.name);
    const svg = svgEl('svg', { viewBox: '0 0 ' + width + ' ' + height, class: spec.cls, 'data-unknown': name,
                               'font-family': FONT });
    svg.appendChild(svgEl('rect', { x: 0, y: 0, width: width, height: height, fill: '#ffffff' }));
    titles(svg, width, name, (unit ? 'in ' + unit + '; ' : 'no unit; ') + values.length + ' ' + spec.what +
      '; count per bin');
    if (values.length) {
      const marks = spec.marks.filter(([, v]) => known(v));
      const [lo, hi] = extent(values, marks.map(([, v]) => v));
      const bins = binCount(values.length);
      const counts = binCounts(values, lo, hi, bins);
      const top = Math.max.apply(null, counts);
      const X = (v) => m.left + (v - lo) / (hi - lo) * (width - m.left - m.right);
      // The marks' labels take the rows below the plot's top; the tallest bar ends under the
      // lowest row used (4 px below its baseline), so that no label is drawn over a bar.
      const markLabels = placeMarkLabels(marks, X, m.left, width - m.right, m.top);
      const barsTop = Math.max.apply(null, [m.top].concat(markLabels.map((l) => l.y + 4)));
      const Y = (c) => height - m.bottom - c / top * (height - barsTop - m.bottom);
      counts.forEach((c, b) => {
        svg.appendChild(svgEl('rect', { class: 'bar', x: X(lo + b * (hi - lo) / bins) + 0.5, y: Y(c),
                                        width: Math.max(1, (width - m.left - m.right) / bins - 1),
                                        height: height - m.bottom - Y(c), fill: '#7fa7d9' }));
      });
      for (const [, v, colour, solid] of marks) {
        svg.appendChild(svgEl('line', { x1: X(v), x2: X(v), y1: m.top, y2: height - m.bottom, stroke: colour,
                                        'stroke-dasharray': solid ? '' : '4 3', 'stroke-width': 1.5 }));
      }
      for (const l of markLabels) {
        svg.appendChild(svgEl('text', { class: 'mark-label', x: l.x, y: l.y, 'font-size': 10, fill: l.colour,
                                        stroke: '#ffffff', 'stroke-width': 3, 'paint-order': 'stroke', text: l.name }));
      }
      xTickLabels(svg, X, lo, hi, height - m.bottom + 14, { right: -Infinity }, 5);
      svg.appendChild(svgEl('text', { class: 'histogram-axis', x: (m.left + width - m.right) / 2, y: height - 8,
                                      'font-size': 10.5, 'text-anchor': 'middle', fill: '#333',
                                      text: name + (unit ? ' (' + unit + ')' : '') }));
      svg.appendChild(svgEl('line', { x1: m.left, x2: width - m.right, y1: height - m.bottom,
                                      y2: height - m.bottom, stroke: '#666' }));
      svg.appendChild(svgEl('text', { x: m.left - 4, y: barsTop + 8, 'font-size': 10, 'text-anchor': 'end',
                                      fill: '#444', text: String(top) }));
    }
    chartBox(container, svg);
  }

  // The posterior's histogram of each impact speed: its median (solid), 16/84 % and 5/95 % bounds
  // (dashed), from the posterior's summary of all kept samples (`posterior.unknowns`).
  function posteriorHistograms(container, draws, summary) {
    const byName = {};
    for (const u of (summary && summary.unknowns) || []) byName[u.name] = u;
    for (const u of draws.unknowns || []) {
      const s = byName[u.name] || {};
      histogram(container, {
        name: u.name, unit: u.unit, values: u.values || [], what: 'posterior draws', cls: 'posterior-histogram',
        marks: [['median', s.median, '#111', true], ['p16', s.p16, '#1f5f99'], ['p84', s.p84, '#1f5f99'],
                ['p05', s.p05, '#777'], ['p95', s.p95, '#777']],
      });
    }
  }

  // The corner plot of the first kCornerSpeeds speeds: below the diagonal, cell (row i, column j)
  // scatters the draws with speed j across and speed i up; on the diagonal, speed i's histogram
  // under its name and unit. Tick labels under the bottom row and left of the first column.
  const kCornerSpeeds = 6;
  function corner(container, draws) {
    const speeds = (draws.unknowns || []).slice(0, kCornerSpeeds);
    const n = speeds.length;
    if (n < 2) return;
    const cell = 150;
    const gap = 16;
    const rowGap = 24;  // room for the diagonal's title above each row
    const m = { left: 48, right: 14, top: 62, bottom: 44 };
    const width = m.left + n * cell + (n - 1) * gap + m.right;
    const height = m.top + n * cell + (n - 1) * rowGap + m.bottom;
    const svg = svgEl('svg', { viewBox: '0 0 ' + width + ' ' + height, class: 'corner', 'font-family': FONT });
    svg.appendChild(svgEl('rect', { x: 0, y: 0, width: width, height: height, fill: '#ffffff' }));
    const count = speeds[0].values.length;
    titles(svg, width, 'Corner plot of the impact speeds', count + ' posterior draws, one point each');
    const ranges = speeds.map((u) => {
      const [lo, hi] = extent(u.values);
      const pad = 0.04 * (hi - lo);
      return [lo - pad, hi + pad];
    });
    const left = (j) => m.left + j * (cell + gap);
    const topOf = (i) => m.top + i * (cell + rowGap);
    const X = (j) => (v) => left(j) + (v - ranges[j][0]) / (ranges[j][1] - ranges[j][0]) * cell;
    const Y = (i) => (v) => topOf(i) + cell - (v - ranges[i][0]) / (ranges[i][1] - ranges[i][0]) * cell;
    const xState = { right: m.left - 6 };  // clear of the y tick labels, which end at m.left - 4
    speeds.forEach((u, i) => {
      const label = u.name + (u.unit ? ' (' + u.unit + ')' : '');
      svg.appendChild(svgEl('text', { class: 'corner-title', x: left(i), y: topOf(i) - 7, 'font-weight': 'bold',
                                      'font-size': fittedSize(label, 11, cell, true), fill: '#222', text: label }));
      for (let j = 0; j < i; ++j) scatter(svg, speeds[j].values, u.values, X(j), Y(i), left(j), topOf(i), cell);
      diagonal(svg, u.values, ranges[i], X(i), topOf(i), cell);
      xTickLabels(svg, X(i), ranges[i][0], ranges[i][1], topOf(n - 1) + cell + 14, xState, 4);
      svg.appendChild(svgEl('text', { class: 'corner-axis', x: left(i) + cell / 2, y: height - 8, 'text-anchor': 'middle',
                                      'font-size': fittedSize(label, 10.5, cell + gap - 6, false), fill: '#333',
                                      text: label }));
      if (i > 0) yTickLabels(svg, Y(i), ranges[i], m.left - 4);
    });
    chartBox(container, svg, Math.round(1.3 * width));
  }
  function frame(svg, x, y, size) {
    svg.appendChild(svgEl('rect', { class: 'corner-cell', x: x, y: y, width: size, height: size, fill: 'none',
                                    stroke: '#999' }));
  }
  function scatter(svg, xs, ys, X, Y, x0, y0, size) {
    const group = svgEl('g', { class: 'scatter', fill: '#1f5f99', 'fill-opacity': 0.35 });
    for (let k = 0; k < xs.length && k < ys.length; ++k) {
      group.appendChild(svgEl('circle', { class: 'draw', cx: X(xs[k]).toFixed(2), cy: Y(ys[k]).toFixed(2), r: 1.4 }));
    }
    svg.appendChild(group);
    frame(svg, x0, y0, size);
  }
  function diagonal(svg, values, range, X, y0, size) {
    const [lo, hi] = range;
    const bins = binCount(values.length);
    const counts = binCounts(values, lo, hi, bins);
    const top = Math.max(1, Math.max.apply(null, counts));
    counts.forEach((c, b) => {
      const h = c / top * (size - 6);
      svg.appendChild(svgEl('rect', { class: 'bar', x: X(lo + b * (hi - lo) / bins) + 0.5, y: y0 + size - h,
                                      width: Math.max(1, size / bins - 1), height: h, fill: '#7fa7d9' }));
    });
    frame(svg, X(lo), y0, size);
  }
  function yTickLabels(svg, Y, range, x) {
    const step = niceStep((range[1] - range[0]) / 4);
    let lastTop = Infinity;
    for (let v = Math.ceil(range[0] / step) * step; v <= range[1] + step * 1e-6; v += step) {
      if (Y(v) + 4 > lastTop - 3) continue;  // a label clear of the one below it
      lastTop = Y(v) - 8;
      svg.appendChild(svgEl('text', { x: x, y: Y(v) + 4, 'font-size': 10, 'text-anchor': 'end', fill: '#444',
                                      text: tickLabel(v, step) }));
    }
  }

  // The posterior's section body: what was sampled, the histograms, the corner plot.
  function posterior(section, draws, summary) {
    const p = document.createElement('p');
    p.className = 'key';
    const s = summary || {};
    p.textContent = 'Ensemble MCMC over every unknown (fit/fit.md, "Posterior sampling"): ' +
      (s.samples === undefined ? '' : s.samples + ' samples of ' + s.walkers + ' walkers, ') +
      (s.converged ? 'converged' : 'NOT converged' + (s.message ? ' (' + s.message + ')' : '')) + '. Drawn: ' +
      (draws.every === 1 ? 'all ' + draws.count + ' kept samples' : 'one kept sample in every ' + draws.every +
        ' (' + draws.count + ' of ' + draws.kept + ')') + '. Histograms: the median (solid line), the 16/84 % and ' +
      '5/95 % bounds (dashed) of all kept samples. Corner plot: below the diagonal, the draws with the column\'s ' +
      'speed across and the row\'s up; on the diagonal, each speed\'s histogram.';
    section.appendChild(p);
    const grid = document.createElement('div');
    grid.className = 'histograms';
    section.appendChild(grid);
    posteriorHistograms(grid, draws, summary);
    corner(section, draws);
  }

  // Pairs of text elements of one plot whose drawn boxes overlap (the self-test's check), over
  // the plots `selector` finds.
  function textOverlaps(selector) {
    const clashes = [];
    const apart = (a, c) => a.x >= c.x + c.width || c.x >= a.x + a.width || a.y >= c.y + c.height || c.y >= a.y + a.height;
    document.querySelectorAll(selector).forEach((svg) => {
      const texts = Array.from(svg.querySelectorAll('text'));
      texts.forEach((a, i) => texts.slice(i + 1).forEach((c) => {
        if (!apart(a.getBBox(), c.getBBox())) clashes.push(a.textContent + ' / ' + c.textContent);
      }));
    });
    return clashes;
  }

  // The marker labels of the histograms `selector` finds that overlap one of their bars, as
  // drawn (getBBox), each as "plot: label".
  function labelBarOverlaps(selector) {
    const clashes = [];
    const apart = (a, c) => a.x >= c.x + c.width || c.x >= a.x + a.width || a.y >= c.y + c.height || c.y >= a.y + a.height;
    document.querySelectorAll(selector).forEach((svg) => {
      const bars = Array.from(svg.querySelectorAll('rect.bar')).map((b) => b.getBBox());
      svg.querySelectorAll('text.mark-label').forEach((t) => {
        const box = t.getBBox();
        if (bars.some((b) => !apart(box, b))) clashes.push(svg.getAttribute('data-unknown') + ': ' + t.textContent);
      });
    });
    return clashes;
  }

  return { svgEl: svgEl, niceStep: niceStep, fixed: fixed, tickLabel: tickLabel, histogram: histogram, posterior: posterior,
           textOverlaps: textOverlaps, labelBarOverlaps: labelBarOverlaps };
}());
