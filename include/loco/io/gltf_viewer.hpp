// A self-contained HTML viewer page for a glTF 2.0 file (the ones io/gltf.hpp writes, or any with float accessors and
// TRS or matrix nodes): the JSON and the buffer are inlined (browsers do not let a file:// page read a sibling file),
// and so is the code, a small canvas renderer written here (no library, no network, no WebGL). It starts playing when
// opened: play/pause (button or space), a time slider, a perspective camera (drag to orbit, wheel to zoom) and a
// top camera, each walker's path drawn on the floor (the ground projection of its first joint), walker names above
// their heads. Offline: allocates, returns loco::result.
//
// Rendering: flat-shaded triangles drawn back to front (painter's algorithm) on a 2D canvas, static triangles longer
// than 1 m split first so that the ordering holds near long walls; materials named "floor" are drawn first, under
// everything. For tests, the page sets window.loco_viewer = {ready, error, time(), duration, walkers(): the canvas
// bounding box (CSS pixels) of each walker at the current time, set_time(t), pause(), view(name)}.
#ifndef LOCO_IO_GLTF_VIEWER_HPP
#define LOCO_IO_GLTF_VIEWER_HPP

#include <loco/core/result.hpp>
#include <loco/io/gltf.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace loco {

// A glTF asset in memory: its JSON text and its single binary buffer (empty when it has none).
struct gltf_asset {
    std::string json;
    std::vector<std::uint8_t> bin;
};

namespace detail {

inline std::string gltf_base64(const std::vector<std::uint8_t>& b) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string o;
    o.reserve((b.size() + 2) / 3 * 4 + b.size() / 57 + 1);
    for (std::size_t i = 0; i < b.size(); i += 3) {
        const std::uint32_t v = (static_cast<std::uint32_t>(b[i]) << 16) |
                                (i + 1 < b.size() ? static_cast<std::uint32_t>(b[i + 1]) << 8 : 0u) |
                                (i + 2 < b.size() ? static_cast<std::uint32_t>(b[i + 2]) : 0u);
        o += k[(v >> 18) & 63];
        o += k[(v >> 12) & 63];
        o += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
        o += i + 2 < b.size() ? k[v & 63] : '=';
        if ((i / 3) % 19 == 18) o += '\n';  // 76-character lines
    }
    return o;
}

inline std::string gltf_html_text(const std::string& s) {
    std::string o;
    for (const char c : s) {
        if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '&') o += "&amp;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

inline std::string gltf_percent_decode(const std::string& s) {
    std::string o;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size()) {
            o += static_cast<char>(std::strtol(s.substr(i + 1, 2).c_str(), nullptr, 16));
            i += 2;
        } else {
            o += s[i];
        }
    }
    return o;
}

// The page's script (split into pieces: some compilers limit the length of one string literal).
inline std::string gltf_viewer_script() {
    std::string s = R"JS(
'use strict';
(function () {
const V = window.loco_viewer = { ready: false, error: null };
function fail(e) {
  V.error = String(e && e.stack || e);
  const el = document.getElementById('info');
  el.textContent = 'cannot show this file: ' + (e && e.message || e);
  console.error('loco viewer: ' + V.error);
}
try {
const gltf = JSON.parse(document.getElementById('gltf-json').textContent);
const raw = atob(document.getElementById('gltf-bin').textContent.replace(/\s+/g, ''));
const bin = new Uint8Array(raw.length);
for (let i = 0; i < raw.length; i++) bin[i] = raw.charCodeAt(i);
const dv = new DataView(bin.buffer);
const NC = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
function accessor(i) {
  const a = gltf.accessors[i], v = gltf.bufferViews[a.bufferView], n = NC[a.type];
  const size = { 5126: 4, 5125: 4, 5123: 2, 5121: 1 }[a.componentType];
  if (!size) throw new Error('accessor ' + i + ': component type ' + a.componentType + ' not supported');
  const off = (v.byteOffset || 0) + (a.byteOffset || 0), stride = v.byteStride || size * n;
  const out = new Float64Array(a.count * n);
  for (let k = 0; k < a.count; k++)
    for (let c = 0; c < n; c++) {
      const o = off + k * stride + size * c;
      out[k * n + c] = size === 4 ? (a.componentType === 5126 ? dv.getFloat32(o, true) : dv.getUint32(o, true))
                     : size === 2 ? dv.getUint16(o, true) : dv.getUint8(o);
    }
  return out;
}
// 4x4 matrices, column-major Float64Array(16).
function mat_trs(t, r, s) {
  const [x, y, z, w] = r, m = new Float64Array(16);
  m[0] = (1 - 2 * (y * y + z * z)) * s[0]; m[1] = 2 * (x * y + z * w) * s[0]; m[2] = 2 * (x * z - y * w) * s[0];
  m[4] = 2 * (x * y - z * w) * s[1]; m[5] = (1 - 2 * (x * x + z * z)) * s[1]; m[6] = 2 * (y * z + x * w) * s[1];
  m[8] = 2 * (x * z + y * w) * s[2]; m[9] = 2 * (y * z - x * w) * s[2]; m[10] = (1 - 2 * (x * x + y * y)) * s[2];
  m[12] = t[0]; m[13] = t[1]; m[14] = t[2]; m[15] = 1;
  return m;
}
function mat_mul(a, b) {
  const m = new Float64Array(16);
  for (let c = 0; c < 4; c++)
    for (let r = 0; r < 4; r++)
      m[c * 4 + r] = a[r] * b[c * 4] + a[4 + r] * b[c * 4 + 1] + a[8 + r] * b[c * 4 + 2] + a[12 + r] * b[c * 4 + 3];
  return m;
}
function xform(m, p) {
  return [m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]];
}
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };

// Nodes, parents, scene roots.
const nodes = (gltf.nodes || []).map((n) => ({
  name: n.name || '', mesh: n.mesh === undefined ? -1 : n.mesh, children: n.children || [], matrix: n.matrix || null,
  t: n.translation || [0, 0, 0], r: n.rotation || [0, 0, 0, 1], s: n.scale || [1, 1, 1], parent: -1, animated: false,
}));
nodes.forEach((n, i) => n.children.forEach((c) => { nodes[c].parent = i; }));
const scene = (gltf.scenes || [{ nodes: nodes.map((n, i) => i).filter((i) => nodes[i].parent < 0) }])[gltf.scene || 0];
const order = [];
(function walk(list) { for (const i of list) { order.push(i); walk(nodes[i].children); } })(scene.nodes);

// Animation channels of the first animation.
const channels = [];
let duration = 0;
if (gltf.animations && gltf.animations.length) {
  const an = gltf.animations[0];
  for (const c of an.channels) {
    const sm = an.samplers[c.sampler];
    if (c.target.node === undefined || !['translation', 'rotation', 'scale'].includes(c.target.path)) continue;
    const ch = { node: c.target.node, path: c.target.path, times: accessor(sm.input), values: accessor(sm.output),
                 interp: sm.interpolation || 'LINEAR', n: c.target.path === 'rotation' ? 4 : 3 };
    channels.push(ch);
    nodes[ch.node].animated = true;
    duration = Math.max(duration, ch.times[ch.times.length - 1]);
  }
}
for (const i of order) { const p = nodes[i].parent; if (p >= 0 && nodes[p].animated) nodes[i].animated = true; }
)JS";
    s += R"JS(
function sample(ch, t) {
  const T = ch.times, n = ch.n, last = T.length - 1, cubic = ch.interp === 'CUBICSPLINE';
  const val = (k) => { const o = cubic ? (3 * k + 1) * n : k * n; return Array.from(ch.values.subarray(o, o + n)); };
  if (t <= T[0]) return val(0);
  if (t >= T[last]) return val(last);
  let lo = 0, hi = last;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (T[m] <= t) lo = m; else hi = m; }
  const a = val(lo), b = val(hi);
  if (ch.interp === 'STEP') return a;
  const u = (t - T[lo]) / (T[hi] - T[lo]);
  if (n === 3) return [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])];
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const s = d < 0 ? -1 : 1; d *= s;
  let wa = 1 - u, wb = u * s;
  if (d < 0.9995) { const th = Math.acos(d), si = Math.sin(th); wa = Math.sin((1 - u) * th) / si; wb = s * Math.sin(u * th) / si; }
  const q = [wa * a[0] + wb * b[0], wa * a[1] + wb * b[1], wa * a[2] + wb * b[2], wa * a[3] + wb * b[3]];
  const l = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
  return [q[0] / l, q[1] / l, q[2] / l, q[3] / l];
}
function world_at(t) {
  const pose = nodes.map((n) => ({ t: n.t, r: n.r, s: n.s }));
  for (const ch of channels) pose[ch.node][ch.path[0]] = sample(ch, t);
  const w = new Array(nodes.length);
  for (const i of order) {
    const n = nodes[i];
    const local = n.matrix && !n.animated ? Float64Array.from(n.matrix) : mat_trs(pose[i].t, pose[i].r, pose[i].s);
    w[i] = n.parent >= 0 ? mat_mul(w[n.parent], local) : local;
  }
  return w;
}

// Meshes as local triangles with a colour (sRGB from the linear base colour).
function srgb(c) { return Math.round(255 * Math.pow(Math.min(Math.max(c, 0), 1), 1 / 2.2)); }
const materials = (gltf.materials || []).map((m) => {
  const f = (m.pbrMetallicRoughness && m.pbrMetallicRoughness.baseColorFactor) || [0.8, 0.8, 0.8, 1];
  return { color: [f[0], f[1], f[2]], floor: /floor|ground/i.test(m.name || '') };
});
const meshes = (gltf.meshes || []).map((me) => {
  const tris = [];
  for (const p of me.primitives) {
    if (p.mode !== undefined && p.mode !== 4) continue;
    const pos = accessor(p.attributes.POSITION);
    const idx = p.indices !== undefined ? accessor(p.indices) : null;
    const count = idx ? idx.length : pos.length / 3;
    const mat = p.material !== undefined ? materials[p.material] : { color: [0.8, 0.8, 0.8], floor: false };
    const v = (k) => { const j = idx ? idx[k] : k; return [pos[3 * j], pos[3 * j + 1], pos[3 * j + 2]]; };
    for (let k = 0; k + 2 < count; k += 3) tris.push({ p: [v(k), v(k + 1), v(k + 2)], mat });
  }
  return tris;
});
// Static geometry in world space, long triangles split (midpoint of the longest edge) to at most 1 m.
const w0 = world_at(0);
const static_tris = [];
function split(p, mat, depth) {
  const e = [Math.hypot(...sub(p[1], p[0])), Math.hypot(...sub(p[2], p[1])), Math.hypot(...sub(p[0], p[2]))];
  const k = e.indexOf(Math.max(...e));
  if (e[k] <= 1.0 || depth > 14 || mat.floor) { static_tris.push({ p, mat }); return; }
  const a = p[k], b = p[(k + 1) % 3], c = p[(k + 2) % 3];
  const m = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
  split([a, m, c], mat, depth + 1); split([m, b, c], mat, depth + 1);
}
for (const i of order) {
  const n = nodes[i];
  if (n.mesh < 0 || n.animated) continue;
  for (const tr of meshes[n.mesh]) split(tr.p.map((q) => xform(w0[i], q)), tr.mat, 0);
}
// Walkers: scene roots with animated nodes under them; their path = the ground projection of the first joint.
const walkers = [];
for (const r of scene.nodes) {
  const sub_nodes = [];
  (function walk(i) { sub_nodes.push(i); nodes[i].children.forEach(walk); })(r);
  const joints = sub_nodes.filter((i) => i !== r && nodes[i].mesh < 0 && nodes[i].animated);
  if (!joints.length) continue;
  let color = [0.2, 0.4, 0.8];
  for (const i of sub_nodes) if (nodes[i].mesh >= 0 && meshes[nodes[i].mesh].length) { color = meshes[nodes[i].mesh][0].mat.color; break; }
  walkers.push({ name: nodes[r].name || ('walker ' + walkers.length), root: r, nodes: sub_nodes, joints, color, path: [] });
}
const steps = Math.min(4000, Math.max(2, Math.ceil(duration * 20)));
for (let k = 0; k <= steps; k++) {
  const w = world_at(duration * k / steps);
  for (const wk of walkers) { const m = w[wk.joints[0]]; wk.path.push([m[12], 0.004, m[14]]); }
}
// Scene bounds (static geometry and paths) for the cameras.
let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
const grow = (q) => { for (let c = 0; c < 3; c++) { lo[c] = Math.min(lo[c], q[c]); hi[c] = Math.max(hi[c], q[c]); } };
static_tris.forEach((t) => t.p.forEach(grow));
walkers.forEach((wk) => wk.path.forEach((q) => { grow(q); grow([q[0], 1.8, q[2]]); }));
if (!(hi[0] >= lo[0])) { lo = [-1, 0, -1]; hi = [1, 2, 1]; }
const floor_box = static_tris.filter((t) => t.mat.floor);
const center = [(lo[0] + hi[0]) / 2, Math.min(1, (lo[1] + hi[1]) / 2), (lo[2] + hi[2]) / 2];
const radius = Math.max(1, Math.hypot(hi[0] - lo[0], hi[2] - lo[2]) / 2);
)JS";
    s += R"JS(
// Cameras: 'persp' orbits the scene centre (yaw about +Y, pitch above the floor); 'top' looks down -Y with glTF +Z
// (loco's +x) to the right and glTF +X (loco's +y) up, as loco's own top views.
const cam = { view: 'persp', yaw: 2.3, pitch: 0.5, dist: radius * 1.1 };
const canvas = document.getElementById('view'), ctx = canvas.getContext('2d');
let W = 0, H = 0, dpr = 1;
function resize() {
  dpr = window.devicePixelRatio || 1;
  W = canvas.clientWidth; H = canvas.clientHeight;
  canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
}
function projector() {
  if (cam.view === 'top') {
    const sx = (hi[2] - lo[2]) + 1, sy = (hi[0] - lo[0]) + 1, k = Math.min(W / sx, H / sy) * 0.95;
    return { ortho: true, eye: [center[0], 100, center[2]],
             p: (q) => [W / 2 + (q[2] - center[2]) * k, H / 2 - (q[0] - center[0]) * k, 100 - q[1]] };
  }
  const eye = [center[0] + cam.dist * Math.cos(cam.pitch) * Math.sin(cam.yaw), center[1] + cam.dist * Math.sin(cam.pitch),
               center[2] + cam.dist * Math.cos(cam.pitch) * Math.cos(cam.yaw)];
  const f = norm(sub(center, eye)), r = norm(cross(f, [0, 1, 0])), u = cross(r, f);
  const k = (H / 2) / Math.tan(0.45);
  return { ortho: false, eye, p: (q) => {
    const d = sub(q, eye), z = dot(d, f);
    return z < 0.05 ? null : [W / 2 + k * dot(d, r) / z, H / 2 - k * dot(d, u) / z, z];
  } };
}
const light = norm([0.35, 1.0, 0.55]);
function shade(c, n) {
  const i = 0.45 + 0.55 * Math.max(0, dot(n, light));
  return 'rgb(' + srgb(c[0] * i) + ',' + srgb(c[1] * i) + ',' + srgb(c[2] * i) + ')';
}
// Triangles on the canvas (back faces dropped), with their depth and shade; sorted far to near when asked.
function project(list, pr, sort) {
  const out = [];
  for (const t of list) {
    const n = norm(cross(sub(t.p[1], t.p[0]), sub(t.p[2], t.p[0])));
    const toward = pr.ortho ? [0, 1, 0] : sub(pr.eye, t.p[0]);
    if (dot(n, toward) <= 0 && !t.mat.floor) continue;  // back face
    const a = pr.p(t.p[0]), b = pr.p(t.p[1]), c = pr.p(t.p[2]);
    if (!a || !b || !c) continue;
    out.push({ a, b, c, z: (a[2] + b[2] + c[2]) / 3, fill: shade(t.mat.color, n) });
  }
  if (sort) out.sort((x, y) => y.z - x.z);
  return out;
}
// Consecutive triangles of one shade go into one path (far fewer fills for the rasterizer); flush() draws it.
let batch = null;
function flush() {
  if (batch === null) return;
  ctx.fillStyle = batch; ctx.strokeStyle = batch; ctx.lineWidth = 0.6; ctx.lineJoin = 'round'; ctx.fill(); ctx.stroke();
  batch = null;
}
function fill(t) {
  if (batch !== t.fill) { flush(); batch = t.fill; ctx.beginPath(); }
  ctx.moveTo(t.a[0], t.a[1]); ctx.lineTo(t.b[0], t.b[1]); ctx.lineTo(t.c[0], t.c[1]); ctx.closePath();
}
function polyline(pts, pr, style, width) {
  ctx.beginPath();
  let on = false;
  for (const q of pts) {
    const s = pr.p(q);
    if (!s) { on = false; continue; }
    if (on) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
    on = true;
  }
  ctx.strokeStyle = style; ctx.lineWidth = width; ctx.stroke();
}
let boxes = [], cache = null;
const walls = static_tris.filter((x) => !x.mat.floor);
function render(t) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = '#dfe6ec'; ctx.fillRect(0, 0, W, H);
  const pr = projector(), w = world_at(t);
  // The static triangles projected and sorted once per camera.
  const key = [cam.view, cam.yaw, cam.pitch, cam.dist, W, H].join(',');
  if (!cache || cache.key !== key) cache = { key, floor: project(floor_box, pr, false), walls: project(walls, pr, true) };
  cache.floor.forEach(fill);
  flush();
  // 1 m grid over the floor, then the paths (whole path faint, the part walked so far strong).
  if (floor_box.length) {
    let flo = [Infinity, Infinity], fhi = [-Infinity, -Infinity];
    floor_box.forEach((tr) => tr.p.forEach((q) => { flo = [Math.min(flo[0], q[0]), Math.min(flo[1], q[2])]; fhi = [Math.max(fhi[0], q[0]), Math.max(fhi[1], q[2])]; }));
    for (let x = Math.ceil(flo[0]); x <= fhi[0]; x++) polyline([[x, 0.002, flo[1]], [x, 0.002, fhi[1]]], pr, 'rgba(0,0,0,0.12)', 1);
    for (let z = Math.ceil(flo[1]); z <= fhi[1]; z++) polyline([[flo[0], 0.002, z], [fhi[0], 0.002, z]], pr, 'rgba(0,0,0,0.12)', 1);
  }
  for (const wk of walkers) {
    const c = wk.color.map(srgb).join(',');
    polyline(wk.path, pr, 'rgba(' + c + ',0.35)', 2);
    polyline(wk.path.slice(0, Math.floor(wk.path.length * (duration > 0 ? t / duration : 1)) + 1), pr, 'rgba(' + c + ',0.9)', 3);
  }
  // The moving triangles, merged far to near with the sorted static ones.
  const tris = [];
  for (const i of order) {
    const n = nodes[i];
    if (n.mesh < 0 || !n.animated) continue;
    for (const tr of meshes[n.mesh]) tris.push({ p: tr.p.map((q) => xform(w[i], q)), mat: tr.mat });
  }
  const dyn = project(tris, pr, true), st = cache.walls;
  for (let i = 0, j = 0; i < st.length || j < dyn.length;) fill(j >= dyn.length || (i < st.length && st[i].z >= dyn[j].z) ? st[i++] : dyn[j++]);
  flush();
  // Names above the heads; each walker's bounding box on the canvas (for tests).
  boxes = [];
  ctx.font = '13px sans-serif'; ctx.textAlign = 'center';
  for (const wk of walkers) {
    let b = [Infinity, Infinity, -Infinity, -Infinity], top = null;
    for (const i of wk.nodes) {
      const q = [w[i][12], w[i][13], w[i][14]], s = pr.p(q);
      if (!s) continue;
      b = [Math.min(b[0], s[0]), Math.min(b[1], s[1]), Math.max(b[2], s[0]), Math.max(b[3], s[1])];
      if (!top || q[1] > top[1]) top = q;
    }
    if (!(b[2] >= b[0])) continue;
    boxes.push({ name: wk.name, x0: b[0], y0: b[1], x1: b[2], y1: b[3] });
    const s = top && pr.p([top[0], top[1] + 0.25, top[2]]);
    if (s) { ctx.fillStyle = '#222'; ctx.fillText(wk.name, s[0], s[1]); }
  }
}
)JS";
    s += R"JS(
// Playback.
const play = document.getElementById('play'), slider = document.getElementById('slider'), label = document.getElementById('time');
let playing = true, t = 0, last = null;
function set_time(x) { t = Math.min(Math.max(x, 0), duration); }
function frame(now) {
  if (playing && last !== null) { t += (now - last) / 1000; if (t > duration) t = duration > 0 ? t % duration : 0; }
  last = now;
  slider.value = duration > 0 ? Math.round(1000 * t / duration) : 0;
  label.textContent = t.toFixed(2) + ' / ' + duration.toFixed(2) + ' s';
  render(t);
  requestAnimationFrame(frame);
}
function toggle() { playing = !playing; play.textContent = playing ? 'Pause' : 'Play'; }
play.addEventListener('click', toggle);
window.addEventListener('keydown', (e) => { if (e.code === 'Space') { e.preventDefault(); toggle(); } });
slider.addEventListener('input', () => { set_time(duration * slider.value / 1000); });
const views = { persp: document.getElementById('persp'), top: document.getElementById('top') };
function view(name) { cam.view = name; for (const k in views) views[k].classList.toggle('on', k === name); }
views.persp.addEventListener('click', () => view('persp'));
views.top.addEventListener('click', () => view('top'));
let drag = null;
canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
canvas.addEventListener('pointerup', () => { drag = null; });
canvas.addEventListener('pointermove', (e) => {
  if (!drag || cam.view !== 'persp') return;
  cam.yaw -= (e.clientX - drag[0]) * 0.008; cam.pitch = Math.min(1.5, Math.max(0.05, cam.pitch + (e.clientY - drag[1]) * 0.008));
  drag = [e.clientX, e.clientY];
});
canvas.addEventListener('wheel', (e) => { e.preventDefault(); cam.dist *= Math.exp(e.deltaY * 0.001); }, { passive: false });
window.addEventListener('resize', resize);
resize();
view('persp');
document.getElementById('info').textContent = walkers.length + ' walker' + (walkers.length === 1 ? '' : 's') + ', ' +
  channels.length + ' animation channels, ' + duration.toFixed(2) + ' s';
Object.assign(V, { ready: true, duration, time: () => t, set_time, pause: () => { if (playing) toggle(); },
                   view, walkers: () => boxes.map((b) => Object.assign({}, b)) });
requestAnimationFrame(frame);
} catch (e) { fail(e); }
})();
)JS";
    return s;
}

}  // namespace detail

// Reads a .glb, or a .gltf with (at most) one buffer in a file beside it (a relative uri; data: uris are not
// supported).
inline result<gltf_asset> read_gltf_asset(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(error_code::io_error, "cannot open the file", path);
    const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    gltf_asset a;
    auto u32 = [&](std::size_t o) {
        return static_cast<std::uint32_t>(b[o]) | (static_cast<std::uint32_t>(b[o + 1]) << 8) |
               (static_cast<std::uint32_t>(b[o + 2]) << 16) | (static_cast<std::uint32_t>(b[o + 3]) << 24);
    };
    if (b.size() >= 4 && u32(0) == 0x46546C67u) {
        if (b.size() < 20 || u32(4) != 2 || u32(8) > b.size() || u32(16) != 0x4E4F534Au || 20 + std::size_t(u32(12)) > u32(8))
            return make_error(error_code::corrupt, "not a glTF 2.0 GLB file (bad header or JSON chunk)", path);
        const std::size_t jl = u32(12), total = u32(8);
        a.json.assign(reinterpret_cast<const char*>(b.data()) + 20, jl);
        const std::size_t off = 20 + jl;
        if (off + 8 <= total) {
            const std::size_t bl = u32(off);
            if (u32(off + 4) != 0x004E4942u || off + 8 + bl > total)
                return make_error(error_code::corrupt, "bad BIN chunk in the GLB file", path);
            a.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(off + 8), b.begin() + static_cast<std::ptrdiff_t>(off + 8 + bl));
        }
        return a;
    }
    a.json.assign(b.begin(), b.end());
    if (a.json.find("\"asset\"") == std::string::npos)
        return make_error(error_code::parse_error, "neither a GLB file nor glTF JSON (no \"asset\")", path);
    const std::size_t bufs = a.json.find("\"buffers\"");
    const std::size_t u = bufs == std::string::npos ? bufs : a.json.find("\"uri\"", bufs);
    if (u != std::string::npos) {
        const std::size_t q0 = a.json.find('"', a.json.find(':', u) + 1), q1 = a.json.find('"', q0 + 1);
        if (q0 == std::string::npos || q1 == std::string::npos)
            return make_error(error_code::parse_error, "cannot read the buffer's uri", path);
        const std::string uri = a.json.substr(q0 + 1, q1 - q0 - 1);
        if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos)
            return make_error(error_code::unsupported, "only a buffer in a file beside the .gltf is supported", path);
        const std::size_t slash = path.find_last_of('/');
        const std::string bin_path = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) +
                                     detail::gltf_percent_decode(uri);
        std::ifstream bi(bin_path, std::ios::binary);
        if (!bi) return make_error(error_code::io_error, "cannot open the buffer file '" + bin_path + "'", path);
        a.bin.assign(std::istreambuf_iterator<char>(bi), std::istreambuf_iterator<char>());
    }
    return a;
}

// The viewer page for an asset (its buffer's uri, if any, is ignored: the data is inline).
inline std::string gltf_viewer_html(const gltf_asset& a, const std::string& title) {
    std::string json;  // "</" cannot occur outside JSON strings; inside them "<\/" is the same string
    for (std::size_t i = 0; i < a.json.size(); ++i) {
        json += a.json[i];
        if (a.json[i] == '<' && i + 1 < a.json.size() && a.json[i + 1] == '/') json += '\\';
    }
    const std::string t = detail::gltf_html_text(title);
    return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + t +
           "</title>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<style>\n"
           "html,body{margin:0;height:100%;font:14px system-ui,sans-serif;background:#dfe6ec;color:#222;overflow:hidden}\n"
           "#bar{display:flex;gap:8px;align-items:center;padding:6px 10px;background:#c9d3dc;height:28px}\n"
           "#bar button{min-width:64px}#bar button.on{font-weight:bold}#slider{flex:1}#time{min-width:120px}\n"
           "#info{color:#555}#view{display:block;width:100%;height:calc(100% - 40px);touch-action:none}\n"
           "</style></head><body>\n<div id=\"bar\"><b>" + t +
           "</b><button id=\"play\">Pause</button><input id=\"slider\" type=\"range\" min=\"0\" max=\"1000\" value=\"0\">"
           "<span id=\"time\"></span><button id=\"persp\">Perspective</button><button id=\"top\">Top</button>"
           "<span id=\"info\"></span></div>\n<canvas id=\"view\"></canvas>\n"
           "<script id=\"gltf-json\" type=\"application/json\">" + json +
           "</script>\n<script id=\"gltf-bin\" type=\"application/octet-stream\">\n" + detail::gltf_base64(a.bin) +
           "</script>\n<script>" + detail::gltf_viewer_script() + "</script>\n</body></html>\n";
}

// Writes the viewer page (through a temporary file and a rename, as the glTF writer).
inline status_result write_gltf_viewer(const std::string& path, const gltf_asset& a, const std::string& title) {
    const std::string html = gltf_viewer_html(a, title);
    return detail::gltf_write_atomic(path, html.data(), html.size());
}

// The viewer page of walkers and boxes (as write_gltf_file would write them).
template <class Scalar>
status_result write_gltf_viewer(const std::string& path, const std::vector<gltf_walker<Scalar>>& walkers,
                                const gltf_options& opt, const std::string& title) {
    auto d = detail::build_gltf(walkers, opt, std::string());
    if (!d) {
        error e = d.err();
        e.file = path;
        return e;
    }
    gltf_asset a;
    a.json = std::move(d->json);
    a.bin = std::move(d->bin);
    return write_gltf_viewer(path, a, title);
}

}  // namespace loco

#endif
