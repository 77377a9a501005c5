// smacfit HTML report: renders the embedded result object (the same JSON as --json) into the
// page: the scene's time slider, the time histories, the tables. Plain JavaScript, no network.
// Opened with #selftest, it exercises the slider and the play button and writes the outcome
// into <pre id="selftest"> for the browser test (tests/report/browser_test.cpp).
(function () {
  'use strict';

  // The histograms and the posterior's plots (report_plots.js, loaded before this script).
  const plots = window.smacfitPlots;
  const { svgEl, niceStep, fixed, tickLabel } = plots;
  const data = JSON.parse(document.getElementById('smacfit-result').textContent);
  const isFit = data.command === 'fit';
  const scene = data.scene || {};
  const history = data.history || null;
  const outlines = data.outlines || null;
  const sceneSvg = document.getElementById('smacfit-scene');
  const unitsPerMetre = sceneSvg ? Number(sceneSvg.getAttribute('data-units-per-metre')) || 1 : 1;
  const pxPerUnit = sceneSvg ? Number(sceneSvg.getAttribute('data-px-per-unit')) || 1 : 1;
  const colours = sceneSvg ? (sceneSvg.getAttribute('data-colours') || '').split(' ') : [];

  // ---- helpers -------------------------------------------------------------------------
  function el(tag, attributes, children) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attributes || {})) {
      if (key === 'text') node.textContent = value;
      else node.setAttribute(key, value);
    }
    for (const child of children || []) node.appendChild(child);
    return node;
  }
  // A number with `digits` decimals; never "-0.00" (a value that rounds to zero has no sign,
  // report_plots.js fixed).
  function fmt(value, digits) {
    if (value === null || value === undefined || Number.isNaN(value)) return 'n/a';
    if (typeof value !== 'number') return String(value);
    return fixed(value, digits === undefined ? 2 : digits);
  }
  function cell(text, cls) {
    return el('td', { class: cls || 'num', text: text });
  }
  // A table of more than kLongTableRows rows may be taller than a printed page: it is marked
  // `long`, which print may break between rows (its heading row repeated), instead of pushing it
  // whole to the next page and leaving the page before it empty but for its title.
  const kLongTableRows = 20;
  function table(headers, rows) {
    const head = el('tr', {}, headers.map((h, i) => el('th', { class: i === 0 ? 'text' : '', text: h })));
    return el('table', rows.length > kLongTableRows ? { class: 'long' } : {},
              [el('thead', {}, [head]), el('tbody', {}, rows)]);
  }
  function section(id, title) {
    const node = el('section', { id: id }, [el('h2', { text: title })]);
    document.getElementById('report-body').appendChild(node);
    return node;
  }
  function colourOf(index) {
    return colours[index] || '#333333';
  }
  function swatch(index) {
    const s = el('span', { class: 'swatch' });
    s.style.background = colourOf(index);
    return s;
  }

  // ---- display units (cases/case-format.md, "Display units") ----------------------------
  // The page's system, the body's data-units attribute: the run's own (the case's `units`, else
  // the system it mostly writes) or `smacfit report --units`. The result stays SI; each SI unit
  // the page shows has the US customary unit it is shown in, and the factor from the SI value.
  const usUnits = document.body.getAttribute('data-units') === 'us';
  const kFoot = 0.3048;          // m
  const kInch = 0.0254;          // m
  const kPoundForce = 4.4482216152605;  // N
  const kUsUnits = {
    'm': ['ft', 1 / kFoot],
    'crush m': ['in', 1 / kInch],  // a crush depth, measured in inches
    'mm': ['in', 0.001 / kInch],
    'm/s': ['mph', 3600 / 1609.344],
    'kg': ['lb', 1 / 0.45359237],
    'N': ['lbf', 1 / kPoundForce],
    'kN': ['lbf', 1000 / kPoundForce],
    'N s': ['lbf s', 1 / kPoundForce],
    'N m s': ['lbf ft s', 1 / (kPoundForce * kFoot)],
    'N/m': ['lbf/in', kInch / kPoundForce],
    'N s/m': ['lbf s/in', kInch / kPoundForce],
    'N m/rad': ['lbf ft/rad', 1 / (kPoundForce * kFoot)],
    'N m s/rad': ['lbf ft s/rad', 1 / (kPoundForce * kFoot)],
    'J': ['ft-lb', 1 / (kPoundForce * kFoot)],
    'm/s^2': ['g', 1 / 9.80665],
    'edr m/s': ['mph', 3600 / 1609.344],  // an EDR's speed or delta-V
  };
  // In SI, an EDR's speeds and delta-V are in km/h, as its plot and the recorder's printout.
  const kSiUnits = { 'crush m': ['m', 1], 'edr m/s': ['km/h', 3.6] };
  // The unit a value of SI unit `si` is shown in ('crush m' is a crush depth in m).
  function unitOf(si) {
    if (usUnits && kUsUnits[si]) return kUsUnits[si][0];
    return kSiUnits[si] ? kSiUnits[si][0] : si;
  }
  // The factor from the SI value to the value shown.
  function factorOf(si) {
    if (usUnits && kUsUnits[si]) return kUsUnits[si][1];
    return kSiUnits[si] ? kSiUnits[si][1] : 1;
  }
  function shown(value, si) {
    return typeof value === 'number' ? value * factorOf(si) : value;
  }
  // An SI value as shown, with `digits` decimals; in US units a force in lbf has none (1 lbf is
  // 4.4 N) and a length in inches one more than in mm (1 in is 25.4 mm).
  function q(value, si, digits) {
    if (usUnits && si === 'kN') return fmt(shown(value, si), 0);
    if (usUnits && si === 'mm') return fmt(shown(value, si), digits + 1);
    return fmt(shown(value, si), digits);
  }
  // A column heading with its unit: "speed (m/s)", "speed (mph)".
  function head(label, si) {
    return label + ' (' + unitOf(si) + ')';
  }
  // The SI unit of one residual component (fit/residuals.h names them; the unit rule of
  // tools/report/quantity_text.h residual_unit): a prior's row in its unknown's unit (angles in
  // degrees), an EDR's speeds and delta-V as its plot gives them ('edr m/s': km/h, mph in US
  // units), angles in deg, the impulse error in N s, speeds in m/s, crush stations in m (in
  // inches in US units), every other component a length.
  function residualUnit(evidence, component, parameters) {
    if (evidence.startsWith('prior ')) {
      const u = parameters.find((p) => p.name === evidence.slice(6));
      return component === 'value' && u ? u.unit || '' : '';
    }
    if (evidence.startsWith('edr ')) return 'edr m/s';
    if (component === 'heading' || component === 'direction') return 'deg';
    if (component === 'yaw rate') return 'deg/s';
    if (component.startsWith('impulse error')) return 'N s';
    if (component === 'speed' || component === 'delta_v' || component === 'still moving (speed)') return 'm/s';
    if (evidence.startsWith('crush ')) return 'crush m';
    return 'm';
  }
  // The posterior's draws and summary (in their unknowns' units) as the page shows them.
  function shownDraws(draws) {
    return Object.assign({}, draws, { unknowns: (draws.unknowns || []).map((u) => Object.assign({}, u, {
      unit: unitOf(u.unit), values: (u.values || []).map((v) => shown(v, u.unit)) })) });
  }
  function shownPosterior(posterior) {
    if (!posterior) return posterior;
    const keys = ['mean', 'median', 'p05', 'p16', 'p84', 'p95'];
    return Object.assign({}, posterior, { unknowns: (posterior.unknowns || []).map((u) => {
      const out = Object.assign({}, u, { unit: unitOf(u.unit) });
      for (const k of keys) out[k] = shown(u[k], u.unit);
      return out;
    }) });
  }

  // ---- time interpolation --------------------------------------------------------------
  const times = history ? history.t : [];
  const t0 = times.length ? times[0] : 0;
  const t1 = times.length ? times[times.length - 1] : 0;
  function indexAt(t) {
    let lo = 0;
    let hi = times.length - 1;
    if (t <= times[0]) return 0;
    if (t >= times[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid;
      else hi = mid;
    }
    return lo;
  }
  function valueAt(series, t) {
    const i = indexAt(t);
    if (i >= times.length - 1 || times[i + 1] === times[i]) return series[i];
    const f = Math.min(1, Math.max(0, (t - times[i]) / (times[i + 1] - times[i])));
    return series[i] + f * (series[i + 1] - series[i]);
  }

  // ---- the scene at time t -------------------------------------------------------------
  const moving = document.getElementById('smacfit-moving');
  const vehicleIndex = {};
  (scene.vehicles || []).forEach((v, i) => { vehicleIndex[v.id] = i; });
  const outlineOf = {};
  if (outlines) for (const o of outlines.vehicles || []) outlineOf[o.id] = o;

  const movers = [];
  if (history && moving) {
    for (const hv of history.vehicles) {
      const i = vehicleIndex[hv.id];
      const geometry = (scene.vehicles || [])[i];
      if (!geometry || geometry.fixed) continue;
      const o = outlineOf[hv.id] || {};
      const states = o.states || {};
      const polygon = svgEl('polygon', {
        class: 'moving-outline', 'data-vehicle': hv.id, fill: colourOf(i), 'fill-opacity': 0.4,
        stroke: colourOf(i), 'stroke-width': 2 / pxPerUnit,
      });
      const mark = svgEl('polygon', { class: 'moving-heading', fill: '#ffffff', 'fill-opacity': 0.9 });
      const label = svgEl('text', {
        'font-size': 12 / pxPerUnit, 'text-anchor': 'middle', 'font-weight': 'bold', fill: colourOf(i),
        stroke: '#ffffff', 'stroke-width': 3 / pxPerUnit, 'paint-order': 'stroke', text: hv.id,
      });
      moving.appendChild(polygon);
      moving.appendChild(mark);
      moving.appendChild(label);
      const dvFinal = hv.delta_v.length ? hv.delta_v[hv.delta_v.length - 1] : 0;
      movers.push({
        id: hv.id, index: i, hv: hv, geometry: geometry, polygon: polygon, mark: mark, label: label,
        undeformed: o.undeformed || [], deformed: o.deformed || [],
        contactStart: states.first_contact ? states.first_contact.time : Infinity,
        dvFinal: dvFinal,
      });
      // An articulated vehicle's trailer (SMAC-87 extension): its outline and the hitch point.
      const ht = hv.trailer;
      const gt = geometry.trailer;
      if (ht && gt) {
        const ot = o.trailer || {};
        const tstates = ot.states || {};
        const tpolygon = svgEl('polygon', {
          class: 'moving-outline moving-trailer', 'data-vehicle': ht.id, fill: colourOf(i),
          'fill-opacity': 0.25, stroke: colourOf(i), 'stroke-width': 2 / pxPerUnit,
        });
        const hitch = svgEl('circle', {
          class: 'moving-hitch', 'data-vehicle': ht.id, r: 3.2 / pxPerUnit, fill: '#ffffff',
          stroke: colourOf(i), 'stroke-width': 1.4 / pxPerUnit,
        });
        moving.insertBefore(tpolygon, polygon);
        moving.appendChild(hitch);
        movers.push({
          id: ht.id, index: i, hv: ht, geometry: gt, polygon: tpolygon, hitch: hitch, trailer: true,
          undeformed: ot.undeformed || [], deformed: ot.deformed || [],
          contactStart: tstates.first_contact ? tstates.first_contact.time : Infinity,
          dvFinal: ht.delta_v.length ? ht.delta_v[ht.delta_v.length - 1] : 0,
        });
      }
    }
  }
  const articulated = movers.some((m) => m.trailer);
  function earth(x, y, c, s, p) {
    return [(x + c * p[0] - s * p[1]) * unitsPerMetre, (y + s * p[0] + c * p[1]) * unitsPerMetre];
  }
  function pointsText(list) {
    return list.map((p) => p[0].toFixed(3) + ',' + p[1].toFixed(3)).join(' ');
  }
  const readoutRows = {};
  function drawScene(t) {
    for (const m of movers) {
      const x = valueAt(m.hv.x, t);
      const y = valueAt(m.hv.y, t);
      const heading = valueAt(m.hv.heading, t) * Math.PI / 180;
      const c = Math.cos(heading);
      const s = Math.sin(heading);
      // The outline crushes as the collision impulse builds up.
      let f = 0;
      if (t >= m.contactStart && m.dvFinal > 0) f = Math.min(1, valueAt(m.hv.delta_v, t) / m.dvFinal);
      const n = m.undeformed.length === m.deformed.length ? m.undeformed.length : 0;
      const local = [];
      for (let k = 0; k < n; ++k) {
        const a = m.undeformed[k];
        const b = m.deformed[k];
        local.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
      }
      m.polygon.setAttribute('points', pointsText(local.map((p) => earth(x, y, c, s, p))));
      const g = m.geometry;
      if (m.mark) {
        const chevron = [[0.8 * g.cg_to_front, 0], [0.35 * g.cg_to_front, 0.22 * g.width],
                         [0.35 * g.cg_to_front, -0.22 * g.width]];
        m.mark.setAttribute('points', pointsText(chevron.map((p) => earth(x, y, c, s, p))));
      }
      if (m.label) {
        const centre = earth(x, y, c, s, [0, 0]);
        m.label.setAttribute('x', centre[0].toFixed(3));
        m.label.setAttribute('y', (centre[1] + 4 / pxPerUnit).toFixed(3));
      }
      if (m.hitch) {
        const h = earth(x, y, c, s, [(g.hitch || {}).trailer_x || 0, 0]);
        m.hitch.setAttribute('cx', h[0].toFixed(3));
        m.hitch.setAttribute('cy', h[1].toFixed(3));
      }
      const row = readoutRows[m.id];
      if (row) {
        row.x.textContent = q(x, 'm', 2);
        row.y.textContent = q(y, 'm', 2);
        row.heading.textContent = fmt(valueAt(m.hv.heading, t), 1);
        row.speed.textContent = q(valueAt(m.hv.speed, t), 'm/s', 2);
        row.yaw.textContent = fmt(valueAt(m.hv.yaw_rate, t), 1);
        row.force.textContent = q(valueAt(m.hv.collision_force, t) / 1000, 'kN', 1);
        row.dv.textContent = q(valueAt(m.hv.delta_v, t), 'm/s', 2);
        if (row.articulation) {
          row.articulation.textContent = m.hv.articulation ? fmt(valueAt(m.hv.articulation, t), 1) : '';
        }
      }
    }
  }

  // ---- header --------------------------------------------------------------------------
  const header = document.getElementById('report-header');
  header.appendChild(el('h1', { text: scene.name || 'smacfit result' }));
  const lead = el('p', { class: 'lead' });
  lead.appendChild(document.createTextNode(
    (isFit ? 'Automatic reconstruction (smacfit fit)' : 'Simulation (smacfit simulate)') +
    (scene.case ? ' of ' + scene.case : '') + '. '));
  if (isFit) {
    // A verdict of two words is one class ("suspiciously good" is not "good").
    const badgeClass = (word) => 'badge ' + String(word).replace(/\s+/g, '_');
    lead.appendChild(el('span', { class: badgeClass(data.status), text: 'status: ' + data.status }));
    lead.appendChild(document.createTextNode(' '));
    lead.appendChild(el('span', { class: badgeClass(data.quality), text: 'fit: ' + data.quality }));
    lead.appendChild(document.createTextNode(
      ' chi-square ' + fmt(data.cost, 3) + ' over ' + data.degrees_of_freedom + ' degrees of freedom' +
      (data.degrees_of_freedom > 0 ? ' (per dof ' + fmt(data.cost / data.degrees_of_freedom, 2) + ')' : '') +
      (typeof data.p_value === 'number' ? ', p-value ' + data.p_value.toPrecision(2) : '') +
      '. ' + (data.message || '')));
  } else {
    lead.appendChild(document.createTextNode(
      data.contact ? 'The vehicles collide.' : 'No collision.'));
  }
  header.appendChild(lead);
  if (isFit && data.quality === 'poor') {
    header.appendChild(el('p', {
      class: 'warning', text: 'Poor fit (p < 0.001): the best simulation does not match the evidence ' +
        'within its stated uncertainty, and the sd understate the error. See the residual table ' +
        'for what is not matched.',
    }));
  } else if (isFit && data.quality === 'questionable') {
    header.appendChild(el('p', {
      class: 'warning', text: 'Questionable fit (p < 0.05): the misfit is larger than the stated ' +
        'uncertainties lead one to expect. Read the residual table before relying on the sd.',
    }));
  } else if (isFit && data.quality === 'suspiciously good') {
    header.appendChild(el('p', {
      class: 'warning', text: 'Suspiciously good fit (p > 0.999): a chi-square this small happens by ' +
        'chance less than once in a thousand when the stated sigmas are right. The sigmas are likely ' +
        'too wide (or the evidence items not independent): the unknowns\' sd then overstate the ' +
        'uncertainty. Review the sigmas before relying on the sd.',
    }));
  }
  if (!history) {
    header.appendChild(el('p', {
      class: 'warning', text: 'This result has no time history (the run failed): the diagram shows the ' +
        'road and the evidence only.',
    }));
  }

  // ---- scene controls ------------------------------------------------------------------
  const slider = document.getElementById('time-slider');
  const readout = document.getElementById('time-readout');
  const playButton = document.getElementById('play-button');
  const rateSelect = document.getElementById('play-rate');
  const cursors = [];
  let playing = false;
  let lastFrame = null;
  function setTime(t) {
    readout.textContent = 't = ' + t.toFixed(3) + ' s';
    drawScene(t);
    for (const c of cursors) c.update(t);
  }
  function currentTime() {
    return Number(slider.value);
  }
  function frame(now) {
    if (!playing) return;
    if (lastFrame !== null) {
      const rate = Number(rateSelect.value) || 1;
      let t = currentTime() + (now - lastFrame) / 1000 * rate;
      if (t >= t1) {
        t = t1;
        setPlaying(false);
      }
      slider.value = String(t);
      setTime(t);
    }
    lastFrame = now;
    if (playing) window.requestAnimationFrame(frame);
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'Pause' : 'Play';
    playButton.setAttribute('aria-pressed', on ? 'true' : 'false');
    lastFrame = null;
    if (on) {
      if (currentTime() >= t1) slider.value = String(t0);
      window.requestAnimationFrame(frame);
    }
  }
  if (history && times.length > 1) {
    slider.min = String(t0);
    slider.max = String(t1);
    slider.step = 'any';
    slider.value = String(t0);
    slider.addEventListener('input', () => setTime(currentTime()));
    playButton.addEventListener('click', () => setPlaying(!playing));
    // A collision lasts a tenth of a second: play short runs slowly.
    rateSelect.value = t1 - t0 <= 3 ? '0.25' : '1';
  } else {
    document.getElementById('scene-controls').style.display = 'none';
  }

  // Vehicle state at the slider time.
  if (movers.length) {
    const rows = movers.map((m) => {
      const r = { x: cell(''), y: cell(''), heading: cell(''), speed: cell(''), yaw: cell(''),
                  force: cell(''), dv: cell('') };
      if (articulated) r.articulation = cell('');
      readoutRows[m.id] = r;
      const name = el('td', { class: 'text' }, [swatch(m.index), document.createTextNode(m.id)]);
      const cells = [name, r.x, r.y, r.heading, r.speed, r.yaw, r.force, r.dv];
      if (articulated) cells.push(r.articulation);
      return el('tr', { class: m.trailer ? 'trailer' : '' }, cells);
    });
    const box = document.getElementById('scene-readout');
    const headers = ['at the slider time', head('X', 'm'), head('Y', 'm'), 'heading (deg)',
                     head('speed', 'm/s'), 'yaw rate (deg/s)', head('collision force', 'kN'),
                     head('delta-V', 'm/s')];
    if (articulated) headers.push('articulation (deg)');
    box.appendChild(table(headers, rows));
  }

  // ---- time histories ------------------------------------------------------------------
  function chart(container, title, unit, series, scale) {
    const width = 560;
    const height = 230;
    const m = { left: 58, right: 14, top: 26, bottom: 34 };
    const svg = svgEl('svg', { viewBox: '0 0 ' + width + ' ' + height, role: 'img',
                               'aria-label': title, 'font-family': 'Helvetica, Arial, sans-serif' });
    svg.appendChild(svgEl('rect', { x: 0, y: 0, width: width, height: height, fill: '#ffffff' }));
    let ymin = Infinity;
    let ymax = -Infinity;
    for (const s of series) {
      for (const v of s.values) {
        ymin = Math.min(ymin, v * scale);
        ymax = Math.max(ymax, v * scale);
      }
    }
    if (!Number.isFinite(ymin)) { ymin = 0; ymax = 1; }
    if (ymin > 0) ymin = 0;
    if (ymax < 0) ymax = 0;
    if (ymax - ymin < 1e-9) { ymax += 1; ymin -= ymin < 0 ? 1 : 0; }
    const ystep = niceStep((ymax - ymin) / 5);
    ymin = Math.floor(ymin / ystep) * ystep;
    ymax = Math.ceil(ymax / ystep) * ystep;
    const xstep = niceStep((t1 - t0) / 8 || 0.1);
    const X = (t) => m.left + (t - t0) / ((t1 - t0) || 1) * (width - m.left - m.right);
    const Y = (v) => height - m.bottom - (v - ymin) / (ymax - ymin) * (height - m.top - m.bottom);
    // Contact bands.
    if (history.contact) {
      let start = null;
      for (let i = 0; i <= times.length; ++i) {
        const on = i < times.length && history.contact[i] === 1;
        if (on && start === null) start = times[i];
        if (!on && start !== null) {
          const end = times[Math.min(i, times.length - 1)];
          svg.appendChild(svgEl('rect', { class: 'contact-band', x: X(start), y: m.top,
                                          width: Math.max(1, X(end) - X(start)),
                                          height: height - m.top - m.bottom, fill: '#f9e1dc' }));
          start = null;
        }
      }
    }
    for (let v = ymin; v <= ymax + ystep * 1e-6; v += ystep) {
      svg.appendChild(svgEl('line', { x1: m.left, x2: width - m.right, y1: Y(v), y2: Y(v),
                                      stroke: Math.abs(v) < ystep * 1e-6 ? '#999' : '#e3e3e3' }));
      svg.appendChild(svgEl('text', { x: m.left - 5, y: Y(v) + 4, 'font-size': 11, 'text-anchor': 'end',
                                      fill: '#444', text: tickLabel(v, ystep) }));
    }
    for (let t = Math.ceil(t0 / xstep) * xstep; t <= t1 + xstep * 1e-6; t += xstep) {
      svg.appendChild(svgEl('line', { x1: X(t), x2: X(t), y1: m.top, y2: height - m.bottom, stroke: '#eeeeee' }));
      svg.appendChild(svgEl('text', { x: X(t), y: height - m.bottom + 15, 'font-size': 11,
                                      'text-anchor': 'middle', fill: '#444', text: tickLabel(t, xstep) }));
    }
    svg.appendChild(svgEl('rect', { x: m.left, y: m.top, width: width - m.left - m.right,
                                    height: height - m.top - m.bottom, fill: 'none', stroke: '#666' }));
    svg.appendChild(svgEl('text', { x: m.left, y: 16, 'font-size': 13, 'font-weight': 'bold',
                                    fill: '#222', text: title + ' (' + unit + ')' }));
    svg.appendChild(svgEl('text', { x: width - m.right, y: height - 4, 'font-size': 11,
                                    'text-anchor': 'end', fill: '#444', text: 'time (s)' }));
    let legendX = width - m.right;
    for (let k = series.length - 1; k >= 0; --k) {
      const s = series[k];
      const text = svgEl('text', { x: legendX, y: 16, 'font-size': 12, 'text-anchor': 'end',
                                   fill: s.colour, 'font-weight': 'bold', text: s.name });
      svg.appendChild(text);
      legendX -= 14 + 8 * s.name.length;
      const points = [];
      for (let i = 0; i < times.length; ++i) {
        points.push(X(times[i]).toFixed(2) + ',' + Y(s.values[i] * scale).toFixed(2));
      }
      const line = { class: 'series', 'data-vehicle': s.name, points: points.join(' '),
                     fill: 'none', stroke: s.colour, 'stroke-width': 1.6 };
      if (s.dashed) line['stroke-dasharray'] = '5 3';
      svg.appendChild(svgEl('polyline', line));
    }
    const cursor = svgEl('line', { class: 'cursor', y1: m.top, y2: height - m.bottom, stroke: '#111',
                                   'stroke-dasharray': '3 3' });
    svg.appendChild(cursor);
    cursors.push({ update: (t) => { cursor.setAttribute('x1', X(t)); cursor.setAttribute('x2', X(t)); } });
    container.appendChild(el('div', { class: 'chart' }, [svg]));
  }
  if (history && times.length > 1) {
    const histories = section('histories', 'Time histories');
    histories.appendChild(el('p', { class: 'key', text: 'Simulated; shaded: vehicles in contact; ' +
      'dashed line: the slider time. Collision force: magnitude of the force between the structures; ' +
      'delta-V: magnitude of the collision impulse so far divided by the mass.' }));
    const grid = el('div', { class: 'charts' });
    histories.appendChild(grid);
    const moversData = history.vehicles.filter((hv) => {
      const g = (scene.vehicles || [])[vehicleIndex[hv.id]];
      return g && !g.fixed;
    });
    const series = (key) => moversData.map((hv) => ({ name: hv.id, colour: colourOf(vehicleIndex[hv.id]),
                                                     values: hv[key] }));
    // Trailers (dashed, in their vehicle's colour) where a collision acts on them.
    const withTrailers = (key) => {
      const list = series(key);
      for (const hv of moversData) {
        if (!hv.trailer) continue;
        if (key !== 'speed' && key !== 'yaw_rate' && !hv.trailer.collision_force.some((f) => f > 0)) continue;
        list.push({ name: hv.trailer.id, colour: colourOf(vehicleIndex[hv.id]), values: hv.trailer[key],
                    dashed: true });
      }
      return list;
    };
    chart(grid, 'Speed of the CG', unitOf('m/s'), withTrailers('speed'), factorOf('m/s'));
    chart(grid, 'Yaw rate, + clockwise', 'deg/s', withTrailers('yaw_rate'), 1);
    // A run without a collision has no force and no delta-V: two flat plots of nothing would
    // read as missing data, so the key says so instead.
    const collided = moversData.some((hv) => (hv.collision_force || []).some((f) => f > 0) ||
                                            (hv.trailer && hv.trailer.collision_force.some((f) => f > 0)));
    if (collided) {
      chart(grid, 'Collision force', unitOf('kN'), withTrailers('collision_force'), 0.001 * factorOf('kN'));
      chart(grid, 'Delta-V build-up', unitOf('m/s'), withTrailers('delta_v'), factorOf('m/s'));
    } else {
      histories.insertBefore(el('p', { class: 'key no-collision', text: 'No collision in this run: no ' +
        'collision force and no delta-V to plot.' }), grid);
    }
    const articulations = moversData.filter((hv) => hv.trailer && hv.trailer.articulation).map((hv) => ({
      name: hv.id, colour: colourOf(vehicleIndex[hv.id]), values: hv.trailer.articulation }));
    if (articulations.length) {
      chart(grid, 'Articulation, vehicle minus trailer heading', 'deg', articulations, 1);
    }
  }

  // ---- results per vehicle -------------------------------------------------------------
  const outcome = section('vehicles', isFit ? 'Vehicles at the best fit' : 'Vehicles');
  const bodyRows = [];
  for (const v of data.vehicles || []) {
    bodyRows.push({ v: v, index: vehicleIndex[v.id] });
    if (v.trailer) bodyRows.push({ v: v.trailer, index: vehicleIndex[v.id], trailer: true });
  }
  const vehicleRows = bodyRows.map((b) => {
    const v = b.v;
    const i = b.index;
    const sep = v.separation || null;
    const cells = [el('td', { class: 'text' }, [swatch(i), document.createTextNode(v.id)])];
    if (isFit) cells.push(cell(b.trailer ? '' : q(v.impact_speed, 'm/s', 2)));
    cells.push(cell(v.delta_v === undefined ? 'no contact' : q(v.delta_v, 'm/s', 2)));
    cells.push(cell(v.pdof === undefined ? '' : fmt(v.pdof, 1)));
    cells.push(cell(sep ? fmt(sep.time, 3) : ''));
    cells.push(cell(sep ? q(sep.speed, 'm/s', 2) : ''));
    cells.push(cell(sep ? fmt(sep.direction, 1) : ''));
    cells.push(cell(sep ? fmt(sep.yaw_rate, 1) : ''));
    cells.push(cell(v.rest ? q(v.rest.x, 'm', 2) : ''));
    cells.push(cell(v.rest ? q(v.rest.y, 'm', 2) : ''));
    cells.push(cell(v.rest ? fmt(v.rest.heading, 1) : ''));
    cells.push(cell(v.at_rest === false ? 'still moving' : 'at rest', 'text'));
    return el('tr', b.trailer ? { class: 'trailer' } : {}, cells);
  });
  const headers = ['vehicle'];
  if (isFit) headers.push(head('impact speed', 'm/s'));
  headers.push(head('delta-V', 'm/s'), 'PDOF (deg)', 'primary separation t (s)',
               head('sep. speed', 'm/s'), 'sep. direction (deg)', 'sep. yaw rate (deg/s)',
               head('rest X', 'm'), head('rest Y', 'm'), 'rest heading (deg)', 'end state');
  outcome.appendChild(table(headers, vehicleRows));
  // The separation is the primary one (the end of the primary collision, which departure
  // evidence is compared with); a contact that ends later, another collision in the run-out,
  // is listed under its own name.
  const laterRows = bodyRows.filter((b) => b.v.last_contact &&
    (!b.v.separation || b.v.last_contact.time > b.v.separation.time)).map((b) => {
    const last = b.v.last_contact;
    return el('tr', { class: 'last-contact' }, [
      el('td', { class: 'text' }, [swatch(b.index), document.createTextNode(b.v.id)]),
      cell(fmt(last.time, 3)), cell(q(last.speed, 'm/s', 2)), cell(fmt(last.direction, 1)),
      cell(fmt(last.yaw_rate, 1))]);
  });
  if (laterRows.length) {
    outcome.appendChild(el('p', { text: 'Separation above: the primary separation, the end of the ' +
      'primary collision, which the departure evidence is compared with. Later contacts (another ' +
      'collision, in the run-out) end at:' }));
    outcome.appendChild(table(['vehicle', 'last contact t (s)', head('speed', 'm/s'), 'direction (deg)',
                               'yaw rate (deg/s)'], laterRows));
  }
  outcome.appendChild(el('p', { class: 'key', text: 'Headings cumulative, clockwise from +X (SAE). ' +
    'PDOF in vehicle axes, the direction the collision force comes from (0 = straight ahead, + clockwise).' }));
  if (!isFit && data.energy && data.contact) {
    const joules = (value) => q(value, 'J', 0) + ' ' + unitOf('J');
    outcome.appendChild(el('p', { text: 'Collision energy: ' + joules(data.energy.crush) +
      ' absorbed in crush, ' +
      joules(data.energy.friction) + ' by inter-vehicle friction, ' + joules(data.energy.restitution) +
      ' returned by restitution' + (data.energy.constraint === undefined ? '.' :
        ', ' + joules(data.energy.constraint) + ' absorbed by impulsive constraints.') }));
  }

  // ---- SMAC-87 extensions: trailers, free steering, impulsive constraints -------------------
  const trailerRows = (data.vehicles || []).filter((v) => v.trailer).map((v) => {
    const t = v.trailer;
    return el('tr', { class: 'trailer-result' }, [
      el('td', { class: 'text' }, [swatch(vehicleIndex[v.id]), document.createTextNode(t.id)]),
      cell(fmt(t.articulation, 1)), cell(fmt(t.max_articulation, 1)),
      cell(t.jackknifed ? 'yes, at ' + fmt(t.jackknife_time, 3) + ' s' : 'no', 'text'),
      cell(q(1000 * t.max_hitch_gap, 'mm', 2)),
    ]);
  });
  if (trailerRows.length) {
    const trailers = section('trailers', 'Trailers');
    trailers.appendChild(table(['trailer', 'final articulation (deg)', 'max |articulation| (deg)',
                                'jackknifed', head('max hitch gap', 'mm')], trailerRows));
    trailers.appendChild(el('p', { class: 'key', text: 'Articulation: the vehicle\'s heading minus the ' +
      'trailer\'s (clockwise +). Jackknifed: the articulation exceeded the trailer\'s jackknife angle. ' +
      'Hitch gap: the largest distance between the two bodies\' hitch points (numerical drift).' }));
  }
  const steeringRows = (data.vehicles || []).filter((v) => v.steering).map((v) => el('tr', {}, [
    el('td', { class: 'text' }, [swatch(vehicleIndex[v.id]), document.createTextNode(v.id)]),
    cell(v.steering.free_from === null ? 'never' : fmt(v.steering.free_from, 3)),
    cell(fmt(v.steering.final_angle, 1)),
  ]));
  if (steeringRows.length) {
    const steering = section('steering', 'Free steering');
    steering.appendChild(table(['vehicle', 'free from (s)', 'final road-wheel angle (deg)'], steeringRows));
  }
  if (data.constraints) {
    const constraints = section('constraints', 'Impulsive constraints');
    // The form and magnitudes of each constraint are assumptions of the reconstruction: every
    // presentation of its results states them.
    const part = (p, units) => p ? 'stiffness ' + q(p.stiffness, units[0], 0) + ' ' + unitOf(units[0]) +
      ', damping ' + q(p.damping, units[1], 0) + ' ' + unitOf(units[1]) + ', capacity ' +
      q(p.max_impulse, units[2], 0) + ' ' + unitOf(units[2]) : '';
    const form = (c) => {
      if (!c.between) return '';
      const start = c.start === 'contact' ? 'from the first contact' : 'from ' + fmt(c.start, 3) + ' s';
      return [c.between[0] + ' to ' + c.between[1] + ' at (' + q(c.point[0], 'm', 2) + ', ' +
              q(c.point[1], 'm', 2) + ') ' + unitOf('m') + ', ' + start + ' for ' + fmt(c.duration, 3) + ' s',
              c.linear ? 'linear: ' + part(c.linear, ['N/m', 'N s/m', 'N s']) : '',
              c.angular ? 'angular: ' + part(c.angular, ['N m/rad', 'N m s/rad', 'N m s']) : '']
        .filter((t) => t).join('; ');
    };
    constraints.appendChild(table(['constraint', 'form (assumed)', 'window (s)',
                                   head('linear impulse', 'N s'), head('angular impulse', 'N m s'),
                                   head('work', 'J'), 'released'],
      data.constraints.map((c) => el('tr', { class: 'constraint' }, [
        cell(c.name, 'text'),
        cell(form(c), 'text'),
        cell(c.opened ? fmt(c.opened_at, 3) + ' to ' + fmt(c.closed_at, 3) : 'never opened', 'text'),
        cell(q(c.linear_impulse, 'N s', 0)), cell(q(c.angular_impulse, 'N m s', 0)), cell(q(c.work, 'J', 0)),
        cell(c.released ? 'yes (capacity used up)' : 'no', 'text'),
      ]))));
  }

  // ---- fit: unknowns, residuals, CRASH3, alternatives ----------------------------------
  if (isFit) {
    const unknowns = section('unknowns', 'Unknowns with their uncertainty');
    const mc = data.monte_carlo || null;
    // The unknowns, then the default nuisance parameters: the order of the fit's parameter
    // vector, which the Monte Carlo samples and the alternatives follow.
    const parameters = (data.unknowns || []).concat(data.nuisance_parameters || []);
    // Each unknown in its unit as the result names it (m/s, deg, ...), shown in the page's.
    const unknownRows = parameters.map((u) => el('tr', {}, [
      cell(u.name, 'text'), cell(q(u.value, u.unit, 3)), cell(u.sd === null ? 'n/a' : q(u.sd, u.unit, 3)),
      cell(unitOf(u.unit || ''), 'text'), cell(q(u.min, u.unit, 2)), cell(q(u.max, u.unit, 2)),
      cell((u.nuisance ? 'nuisance parameter' : '') + (u.at_bound ? (u.nuisance ? '; ' : '') +
        'at a bound' : ''), 'text'),
      cell(u.p05 === undefined ? '' : q(u.p05, u.unit, 3)),
      cell(u.p50 === undefined ? '' : q(u.p50, u.unit, 3)),
      cell(u.p95 === undefined ? '' : q(u.p95, u.unit, 3)),
    ]));
    unknowns.appendChild(table(['unknown', 'value', 'sd', 'unit', 'min', 'max', 'note',
                                'MC 5 %', 'MC 50 %', 'MC 95 %'], unknownRows));
    unknowns.appendChild(el('p', { class: 'key', text: 'sd: the marginal sd from the covariance of ' +
      'the whole problem (priors and nuisance parameters included), widened where the profile of ' +
      'the chi-square is flatter' +
      (mc ? '; Monte Carlo: ' + mc.samples + ' re-fits with the evidence perturbed by its sigmas (' +
        mc.failed + ' failed).' : '; run with --monte-carlo N for percentiles and histograms.') }));
    if (mc && mc.unknown_values) {
      const grid = el('div', { class: 'histograms' });
      unknowns.appendChild(grid);
      parameters.forEach((u, i) => plots.histogram(grid, {
        name: u.name, unit: unitOf(u.unit), values: (mc.unknown_values[i] || []).map((v) => shown(v, u.unit)),
        what: 'Monte Carlo samples', cls: 'histogram',
        marks: [['best', shown(u.value, u.unit), '#c0392b', true], ['p50', shown(u.p50, u.unit), '#111'],
                ['p05', shown(u.p05, u.unit), '#555'], ['p95', shown(u.p95, u.unit), '#555']],
      }));
    }
    if (data.posterior_draws) {
      plots.posterior(section('posterior', 'Posterior of the impact speeds'), shownDraws(data.posterior_draws),
                      shownPosterior(data.posterior));
    }

    const residuals = section('residuals', 'Residuals: what fits and what does not');
    residuals.appendChild(el('p', { class: 'key', text: 'Normalized = (simulated - measured) / sigma. ' +
      'Colour by |normalized|: under 1, 1-2, 2-3, over 3 (a clear misfit). Each row in its unit, ' +
      'to the decimal its sigma supports (two significant digits); an EDR\'s delta-V and speeds in ' +
      (usUnits ? 'mph' : 'km/h') + ', as the EDR plot and the recorder\'s own printout give them.' }));
    // The decimals of a row: two significant digits of its sigma (tools/report/quantity_text.h,
    // decimals_for), 3 for a sigma that is not a positive number.
    const decimalsFor = (sigma) => (Number.isFinite(sigma) && Math.abs(sigma) > 0
      ? Math.min(6, Math.max(0, 1 - Math.floor(Math.log10(Math.abs(sigma))))) : 3);
    const rows = [];
    for (const block of data.residuals || []) {
      block.components.forEach((component, c) => {
        const r = block.normalized[c];
        const share = data.cost > 0 ? 100 * r * r / data.cost : 0;
        const a = Math.abs(r);
        const cls = a < 1 ? 'r0' : a < 2 ? 'r1' : a < 3 ? 'r2' : 'r3';
        const si = residualUnit(block.evidence, component, parameters);
        const d = decimalsFor(shown(block.sigma[c], si));
        rows.push(el('tr', { class: 'residual ' + cls, 'data-normalized': String(r) }, [
          cell(block.evidence, 'text'), cell(component, 'text'), cell(unitOf(si) || '-', 'text'),
          cell(fmt(shown(block.measured[c], si), d)), cell(fmt(shown(block.simulated[c], si), d)),
          cell(fmt(shown(block.sigma[c], si), d)), cell(fmt(r, 2)), cell(fmt(share, 1) + ' %'),
        ]));
      });
    }
    residuals.appendChild(table(['evidence', 'component', 'unit', 'measured', 'simulated', 'sigma',
                                 'normalized', 'share of cost'], rows));

    const crash = section('crash3', 'CRASH3 beside the fit');
    const c3 = data.crash3 || { vehicles: [] };
    crash.appendChild(el('p', { class: 'key', text: 'CRASH3 method: ' + (c3.method || 'n/a') + '.' }));
    const fitById = {};
    for (const v of data.vehicles || []) fitById[v.id] = v;
    crash.appendChild(table(['vehicle', head('CRASH3 delta-V', 'm/s'), head('fit delta-V', 'm/s'),
                             'CRASH3 PDOF (deg)', 'fit PDOF (deg)', head('CRASH3 impact speed', 'm/s'),
                             head('fit impact speed', 'm/s'), head('crush energy', 'J')],
      (c3.vehicles || []).map((c) => {
        const f = fitById[c.id] || {};
        return el('tr', {}, [cell(c.id, 'text'), cell(q(c.delta_v, 'm/s', 2)), cell(q(f.delta_v, 'm/s', 2)),
                             cell(fmt(c.pdof, 1)), cell(fmt(f.pdof, 1)), cell(q(c.impact_speed, 'm/s', 2)),
                             cell(q(f.impact_speed, 'm/s', 2)), cell(q(c.crush_energy, 'J', 0))]);
      })));
    if ((c3.warnings || []).length) {
      crash.appendChild(el('p', { class: 'warning', text: 'CRASH3 fails its own consistency checks ' +
        '(the checks of smacfit crash; their text is the JSON\'s, in SI):' }));
      crash.appendChild(el('ul', { class: 'crash3-warnings' }, c3.warnings.map((w) => el('li', { text: w }))));
    }

    const alternatives = section('alternatives', 'Alternative solutions');
    if (!(data.alternatives || []).length) {
      alternatives.appendChild(el('p', { text: 'None: no other distinct minimum came close to the best.' }));
    } else {
      const names = parameters.map((u) => u.name + (u.unit ? ' (' + unitOf(u.unit) + ')' : ''));
      alternatives.appendChild(table(['#', 'cost'].concat(names, ['origin']),
        data.alternatives.map((a, k) => el('tr', {}, [cell(String(k + 1), 'text'), cell(fmt(a.cost, 3))]
          .concat(a.unknowns.map((u, i) => cell(q(u.value, (parameters[i] || {}).unit, 3))),
                  [cell(a.origin || '', 'text')])))));
      alternatives.appendChild(el('p', { class: 'key', text: 'Their rest outlines are drawn faintly (dotted) in the scene.' }));
    }
  }

  // ---- notes, contacts and run record --------------------------------------------------
  const notes = [].concat(data.notes || [], data.warnings || []);
  if ((data.contacts || []).length) {
    for (const c of data.contacts) {
      notes.push('Contact ' + c.vehicles.join('-') + ' from ' + fmt(c.start, 3) + ' to ' + fmt(c.end, 3) + ' s.');
    }
  }
  if (notes.length) {
    const notesSection = section('notes', 'Assumptions and notes');
    notesSection.appendChild(el('ul', { class: 'notes' }, notes.map((n) => el('li', { text: n }))));
  }
  const run = section('run', 'Run record');
  const entries = [['command', data.command], ['format', data.format], ['case', scene.case],
                   ['length unit of the diagram',
                    sceneSvg ? sceneSvg.getAttribute('data-length-unit') : scene.length_unit]];
  for (const [key, value] of Object.entries(data.run || {})) entries.push([key, value]);
  run.appendChild(el('dl', { class: 'run' }, entries.flatMap(([k, v]) => [
    el('dt', { text: k }), el('dd', { text: typeof v === 'string' ? v : JSON.stringify(v) })])));

  setTime(t0);

  // ---- self-test -----------------------------------------------------------------------
  if (window.location.hash === '#selftest') {
    const result = { errors: window.smacfitErrors || [], checks: {} };
    const samples = [];
    for (const f of [0, 0.5, 1]) {
      slider.value = String(t0 + f * (t1 - t0));
      slider.dispatchEvent(new Event('input'));
      const first = moving ? moving.querySelector('polygon.moving-outline') : null;
      const trailer = moving ? moving.querySelector('polygon.moving-trailer') : null;
      samples.push({ time: currentTime(), readout: readout.textContent,
                     points: first ? first.getAttribute('points') : '',
                     trailer: trailer ? trailer.getAttribute('points') : '' });
    }
    result.checks.slider_times = samples.map((s) => s.time);
    result.checks.readouts = samples.map((s) => s.readout);
    result.checks.slider_moves_vehicles = samples[0].points !== '' && samples[0].points !== samples[2].points;
    result.checks.moving_outlines = moving ? moving.querySelectorAll('polygon.moving-outline').length : 0;
    result.checks.moving_trailers = moving ? moving.querySelectorAll('polygon.moving-trailer').length : 0;
    result.checks.slider_moves_trailers = samples[0].trailer !== '' && samples[0].trailer !== samples[2].trailer;
    result.checks.trailer_rows = document.querySelectorAll('tr.trailer-result').length;
    result.checks.constraint_rows = document.querySelectorAll('tr.constraint').length;
    const formCell = document.querySelector('tr.constraint td:nth-child(2)');
    result.checks.constraint_form = formCell ? formCell.textContent : '';
    result.checks.chart_series = document.querySelectorAll('.chart polyline.series').length;
    result.checks.history_charts = document.querySelectorAll('#histories .chart').length;
    result.checks.histograms = document.querySelectorAll('svg.histogram').length;
    result.checks.histogram_text_overlaps = plots.textOverlaps('svg.histogram, svg.posterior-histogram, svg.corner');
    result.checks.histogram_labels_over_bars = plots.labelBarOverlaps('svg.histogram, svg.posterior-histogram');
    result.checks.histogram_titles = Array.from(document.querySelectorAll('svg.histogram')).map((h) =>
      h.querySelector('.histogram-title').textContent + ' | ' + h.querySelector('.histogram-key').textContent);
    result.checks.posterior_histograms = Array.from(document.querySelectorAll('svg.posterior-histogram')).map((h) =>
      h.querySelector('.histogram-title').textContent + ' | ' + h.querySelector('.histogram-key').textContent +
      ' | ' + h.querySelectorAll('text.mark-label').length + ' marks');
    result.checks.corner_titles = Array.from(document.querySelectorAll('svg.corner text.corner-title')).map((t) => t.textContent);
    result.checks.corner_points = document.querySelectorAll('svg.corner circle.draw').length;
    result.checks.residual_rows = document.querySelectorAll('tr.residual').length;
    result.checks.badges = Array.from(document.querySelectorAll('.badge')).map((b) =>
      b.textContent + ' | ' + getComputedStyle(b).backgroundColor);
    playButton.click();
    const playingAfterClick = playing;
    frame(performance.now());
    frame(performance.now() + 40);
    playButton.click();
    result.checks.play_pause = playingAfterClick && !playing;
    result.checks.embedded_format = data.format;
    // A result without a history (a failed fit) has nothing to move: only errors count.
    const animated = movers.length > 0 && times.length > 1;
    result.checks.animated = animated;
    const ok = result.errors.length === 0 && (!animated || (result.checks.slider_moves_vehicles &&
      result.checks.moving_outlines > 0 && result.checks.history_charts >= 2 &&
      result.checks.chart_series >= result.checks.history_charts && result.checks.play_pause));
    const box = document.getElementById('selftest');
    box.setAttribute('data-status', ok ? 'pass' : 'fail');
    box.textContent = JSON.stringify(result);
  }
}());
