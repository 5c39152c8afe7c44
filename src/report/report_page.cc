#include "src/report/report_page.h"

namespace synth {
namespace {

constexpr std::string_view kStyle = R"CSS(
body { font-family: Helvetica, Arial, sans-serif; margin: 0 1.5em 2em; color: #222; }
h1 { font-size: 1.5em; margin: 0.6em 0 0.2em; }
h2 { font-size: 1.2em; margin: 1.2em 0 0.4em; border-bottom: 1px solid #ccc; }
p.lead { color: #555; margin-top: 0; }
pre.task { background: #f6f6f6; padding: 0.6em; max-height: 14em; overflow: auto; }
.columns { display: flex; gap: 1.5em; align-items: flex-start; flex-wrap: wrap; }
.columns > div { flex: 1 1 30em; min-width: 0; }
.table-wrap { max-height: 34em; overflow: auto; border: 1px solid #ccc; }
table.candidates { border-collapse: collapse; font-size: 0.8em; white-space: nowrap; }
table.candidates th { position: sticky; top: 0; background: #eef2f7; cursor: pointer;
  padding: 0.3em 0.5em; border-bottom: 1px solid #999; text-align: right; }
table.candidates th.asc::after { content: " \25B2"; }
table.candidates th.desc::after { content: " \25BC"; }
table.candidates td { padding: 0.15em 0.5em; text-align: right; border-bottom: 1px solid #eee; }
table.candidates tr.selected td { background: #fff3c4; }
table.candidates tr:hover td { background: #f0f6ff; cursor: pointer; }
td.defect { color: #b00020; font-weight: bold; }
input#filter { width: 100%; box-sizing: border-box; padding: 0.3em; margin-bottom: 0.3em; }
#filter-status { font-size: 0.85em; color: #555; }
dl.legend { font-size: 0.8em; columns: 2 24em; }
dl.legend dt { font-family: monospace; font-weight: bold; }
dl.legend dd { margin: 0 0 0.4em 1em; }
.viewer h3 { margin: 0.2em 0; font-size: 1.05em; }
svg#player { width: 100%; height: auto; border: 1px solid #ccc; background: #fff; }
.controls { margin: 0.3em 0; font-size: 0.9em; }
.controls input[type=range] { width: 50%; vertical-align: middle; }
.player-legend { font-size: 0.75em; color: #555; margin: 0.2em 0; }
.notes { font-size: 0.85em; margin: 0.3em 0; padding-left: 1.2em; }
.notes li.defect { color: #b00020; }
.still svg { width: 100%; height: auto; }
.chart { max-width: 44em; }
.chart svg { width: 100%; height: auto; }
pre.task { max-height: 10em; white-space: pre-wrap; }
)CSS";

constexpr std::string_view kScript = R"JS(
(function () {
  'use strict';
  var NS = 'http://www.w3.org/2000/svg';
  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf'];
  var data = JSON.parse(document.getElementById('motion-data').textContent);
  var table = document.getElementById('candidates');
  var headers = [];
  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th) {
    headers.push(th.getAttribute('data-column'));
  });

  function make(name, attributes, parent) {
    var e = document.createElementNS(NS, name);
    Object.keys(attributes).forEach(function (k) { e.setAttribute(k, attributes[k]); });
    if (parent) parent.appendChild(e);
    return e;
  }
  function asNumber(text) {
    var t = text.trim();
    return /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t) ? parseFloat(t) : null;
  }

  // Sorting by a column: numbers numerically, the rest as text.
  function sortBy(column, th) {
    var ascending = !th.classList.contains('asc');
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (h) {
      h.classList.remove('asc', 'desc');
    });
    th.classList.add(ascending ? 'asc' : 'desc');
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = a.cells[column].textContent, y = b.cells[column].textContent;
      var nx = asNumber(x), ny = asNumber(y);
      var order = nx !== null && ny !== null ? nx - ny : x.localeCompare(y);
      return ascending ? order : -order;
    });
    rows.forEach(function (r) { body.appendChild(r); });
  }

  // Filter terms: column<op>value tests one column, other words match any cell.
  function parseTerms(text) {
    return text.split(/[\s,]+/).filter(Boolean).map(function (word) {
      var m = /^([A-Za-z_][A-Za-z0-9_]*)(<=|>=|!=|=|<|>)(.+)$/.exec(word);
      if (m && headers.indexOf(m[1]) >= 0) {
        return {column: headers.indexOf(m[1]), op: m[2], value: m[3]};
      }
      return {word: word.toLowerCase()};
    });
  }
  function test(cell, op, value) {
    var a = asNumber(cell), b = asNumber(value);
    if (a !== null && b !== null) {
      return {'<': a < b, '>': a > b, '<=': a <= b, '>=': a >= b, '=': a === b, '!=': a !== b}[op];
    }
    if (op === '=') return cell === value;
    if (op === '!=') return cell !== value;
    return false;
  }
  function applyFilter() {
    var terms = parseTerms(document.getElementById('filter').value);
    var shown = 0, rows = table.tBodies[0].rows;
    Array.prototype.forEach.call(rows, function (row) {
      var keep = terms.every(function (t) {
        if (t.word !== undefined) return row.textContent.toLowerCase().indexOf(t.word) >= 0;
        return test(row.cells[t.column].textContent.trim(), t.op, t.value);
      });
      row.hidden = !keep;
      if (keep) shown++;
    });
    document.getElementById('filter-status').textContent =
        shown + ' of ' + rows.length + ' candidates shown';
  }

  // The motion player.
  var player = {candidate: null, position: 0, playing: true, last: null, elements: null};
  var svg = document.getElementById('player');

  function viewOf(c) {
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    var tlo = [Infinity, Infinity], thi = [-Infinity, -Infinity];
    function add(x, y, l, h) {
      l[0] = Math.min(l[0], x); l[1] = Math.min(l[1], y);
      h[0] = Math.max(h[0], x); h[1] = Math.max(h[1], y);
    }
    c.tasks.forEach(function (p) { add(p[0], p[1], tlo, thi); add(p[0], p[1], lo, hi); });
    c.frames.forEach(function (f) {
      for (var k = 0; k < f.length; k += 2) add(f[k], f[k + 1], lo, hi);
    });
    c.path.forEach(function (p) { add(p[0], p[1], lo, hi); });
    var task = Math.max(thi[0] - tlo[0], thi[1] - tlo[1]);
    var size = Math.max(hi[0] - lo[0], hi[1] - lo[1]);
    if (task > 0 && size > 12 * task) {  // a huge linkage: keep the tasks readable
      for (var a = 0; a < 2; a++) {
        lo[a] = Math.max(lo[a], tlo[a] - 5.5 * task);
        hi[a] = Math.min(hi[a], thi[a] + 5.5 * task);
      }
    }
    var s = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-9), pad = 0.08 * s;
    return {x: lo[0] - pad, y: -hi[1] - pad, w: hi[0] - lo[0] + 2 * pad,
            h: hi[1] - lo[1] + 2 * pad, s: s};
  }
  function points(list) {
    return list.map(function (p) { return p[0] + ',' + (-p[1]); }).join(' ');
  }
  function build(c) {
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    var v = viewOf(c), s = v.s;
    svg.setAttribute('viewBox', [v.x, v.y, v.w, v.h].join(' '));
    var stroke = {fill: 'none', 'stroke-linejoin': 'round', 'stroke-width': 0.004 * s};
    c.other_paths.forEach(function (p) {
      make('polyline', Object.assign({points: points(p), stroke: '#8a8a8a',
          'stroke-dasharray': 0.02 * s + ',' + 0.012 * s, 'class': 'other-circuit'}, stroke), svg);
    });
    make('polyline', Object.assign({points: points(c.path), stroke: '#4a90c2'}, stroke), svg);
    var markers = c.tasks.map(function (p, k) {
      var m = make('circle', {cx: p[0], cy: -p[1], r: 0.018 * s, fill: 'none',
          stroke: '#c2185b', 'stroke-width': 0.004 * s, 'class': 'task'}, svg);
      var label = make('text', {x: p[0] + 0.022 * s, y: -p[1] - 0.022 * s,
          'font-size': 0.035 * s, fill: '#c2185b'}, svg);
      label.textContent = String(k + 1);
      return m;
    });
    var links = c.links.map(function (link, i) {
      var ground = c.ground.indexOf(link[0]) >= 0 && c.ground.indexOf(link[1]) >= 0 &&
          link.length === 2;
      var color = ground ? '#555555' : COLORS[i % COLORS.length];
      return make(link.length === 2 ? 'line' : 'polygon', {stroke: color,
          'stroke-width': (ground ? 0.0045 : 0.009) * s, fill: color, 'fill-opacity': 0.3,
          'stroke-linecap': 'round', 'stroke-dasharray': ground ? 0.02 * s + ',' + 0.012 * s : ''},
          svg);
    });
    c.task_angles.forEach(function (angle, k) {
      var p = c.tasks[k], r = 0.07 * s;
      [[angle, '#d62728'], [angle + Math.PI / 2, '#2ca02c']].forEach(function (axis) {
        make('line', {x1: p[0], y1: -p[1], x2: p[0] + r * Math.cos(axis[0]),
            y2: -p[1] - r * Math.sin(axis[0]), stroke: axis[1], 'stroke-width': 0.005 * s,
            'class': 'task-frame'}, svg);
      });
    });
    var joints = c.names.map(function () {
      return make('circle', {r: 0.012 * s, fill: '#fff', stroke: '#000',
          'stroke-width': 0.004 * s}, svg);
    });
    var labels = c.names.map(function (name) {
      var t = make('text', {'font-size': 0.032 * s, 'font-weight': 'bold', fill: '#222'}, svg);
      t.textContent = name;
      return t;
    });
    player.elements = {markers: markers, links: links, joints: joints, labels: labels, scale: s};
  }

  // Joint j at a fractional frame position (linear between frames, cyclic).
  function jointAt(c, position, j) {
    var n = c.frames.length, k = Math.floor(position) % n, u = position - Math.floor(position);
    var a = c.frames[k], b = c.frames[(k + 1) % n];
    return [a[2 * j] + u * (b[2 * j] - a[2 * j]), a[2 * j + 1] + u * (b[2 * j + 1] - a[2 * j + 1])];
  }
  function draw() {
    var c = player.candidate;
    if (!c || !player.elements) return;
    var at = c.names.map(function (name, j) { return jointAt(c, player.position, j); });
    c.links.forEach(function (link, i) {
      var e = player.elements.links[i];
      if (link.length === 2) {
        e.setAttribute('x1', at[link[0]][0]); e.setAttribute('y1', -at[link[0]][1]);
        e.setAttribute('x2', at[link[1]][0]); e.setAttribute('y2', -at[link[1]][1]);
      } else {
        e.setAttribute('points', points(link.map(function (j) { return at[j]; })));
      }
    });
    player.elements.joints.forEach(function (e, j) {
      e.setAttribute('cx', at[j][0]); e.setAttribute('cy', -at[j][1]);
    });
    var offset = 0.025 * player.elements.scale;
    player.elements.labels.forEach(function (e, j) {
      e.setAttribute('x', at[j][0] + offset); e.setAttribute('y', -at[j][1] - offset);
    });
    var n = c.frames.length, frame = Math.round(player.position) % n, passed = [];
    c.task_frames.forEach(function (f, k) {
      var gap = Math.abs(frame - f), on = f >= 0 && Math.min(gap, n - gap) <= 2;
      player.elements.markers[k].setAttribute('fill', on ? '#c2185b' : 'none');
      if (on) passed.push(k + 1);
    });
    document.getElementById('frame-info').textContent = 'frame ' + (frame + 1) + ' of ' + n +
        ', input angle ' + c.angles[frame].toFixed(1) + '\u00b0';
    document.getElementById('task-info').textContent =
        passed.length ? 'passing task ' + passed.join(', ') : '';
    document.getElementById('scrub').value = frame;
  }
  function tick(now) {
    var c = player.candidate;
    if (c && player.playing && player.last !== null) {
      player.position = (player.position + (now - player.last) / 1000 * c.frames.length /
          data.seconds_per_cycle) % c.frames.length;
      draw();
    }
    player.last = now;
    window.requestAnimationFrame(tick);
  }
  function show(id) {
    var c = data.candidates[id];
    Array.prototype.forEach.call(table.tBodies[0].rows, function (row) {
      row.classList.toggle('selected', row.getAttribute('data-candidate') === id);
    });
    Array.prototype.forEach.call(document.querySelectorAll('.still'), function (e) {
      e.hidden = e.getAttribute('data-candidate') !== id;
    });
    document.getElementById('viewer-title').textContent = c ? c.title :
        'candidate ' + id + ': not drawn (only the first ' + data.drawn + ' rows are)';
    var notes = document.getElementById('viewer-notes');
    notes.innerHTML = '';
    (c ? c.notes : []).forEach(function (text) {
      var li = document.createElement('li');
      li.textContent = text;
      if (/^defects: (?!none)/.test(text)) li.className = 'defect';
      notes.appendChild(li);
    });
    player.candidate = c || null;
    player.position = 0;
    if (c) {
      document.getElementById('scrub').max = c.frames.length - 1;
      build(c);
      draw();
    }
  }

  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, column) {
    th.addEventListener('click', function () { sortBy(column, th); });
  });
  Array.prototype.forEach.call(table.tBodies[0].rows, function (row) {
    row.addEventListener('click', function () { show(row.getAttribute('data-candidate')); });
  });
  document.getElementById('filter').addEventListener('input', applyFilter);
  document.getElementById('play').addEventListener('click', function (e) {
    player.playing = !player.playing;
    e.target.textContent = player.playing ? 'pause' : 'play';
  });
  document.getElementById('scrub').addEventListener('input', function (e) {
    player.playing = false;
    document.getElementById('play').textContent = 'play';
    player.position = parseInt(e.target.value, 10);
    draw();
  });
  applyFilter();
  var first = table.tBodies[0].rows[0];
  if (first) show(first.getAttribute('data-candidate'));
  window.requestAnimationFrame(tick);
  document.body.setAttribute('data-report-ready', 'yes');
})();
)JS";

}  // namespace

std::string_view ReportStyle() { return kStyle; }
std::string_view ReportScript() { return kScript; }

}  // namespace synth
