// The run viewer page (docs/viewer.md): the robot from its URDF, posed from a run's joint series,
// both hands' reference and actual paths, a time slider, play/pause, speed, and error plots.
// build.mjs bundles this file with three.js and urdf-loader into one offline HTML page and embeds
// the run, the URDF text and its meshes in <script id="eacik-run" type="application/json">.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import URDFLoader from 'urdf-loader/src/URDFLoader.js';

const BACKGROUND = 0xf2f3f5;
const HANDS = ['left', 'right'];
// Reference: a wide light line under the actual path's narrow dark one, so both stay visible
// where they coincide (they do, to the tracking error).
const PATH_STYLE = {
  left: { ref: { color: 0x8fc1ff, width: 8 }, actual: { color: 0x0b4fb3, width: 3 } },
  right: { ref: { color: 0xffb38a, width: 8 }, actual: { color: 0xb3340b, width: 3 } },
};
const PLOT_COLORS = ['#0b4fb3', '#b3340b', '#2a9d3f', '#8a3fb3', '#c28a00', '#444444', '#00898a'];

function fail(message) {
  const box = document.getElementById('message');
  box.textContent = message;
  box.style.display = 'block';
  console.error('viewer: ' + message);
  throw new Error(message);
}

function warn(message) {
  const box = document.getElementById('message');
  box.textContent += (box.textContent ? '\n' : '') + message;
  box.style.display = 'block';
  box.classList.add('warning');
  console.warn('viewer: ' + message);
}

// Checks the run's shape (docs/viewer.md); returns the number of samples.
function validate(run) {
  for (const key of ['joint_names', 't', 'q']) {
    if (!Array.isArray(run[key])) fail(`run file: "${key}" must be an array`);
  }
  const n = run.t.length;
  if (n < 1) fail('run file: "t" is empty');
  if (run.q.length !== n) fail(`run file: "q" has ${run.q.length} rows, "t" has ${n}`);
  run.q.forEach((row, i) => {
    if (!Array.isArray(row) || row.length !== run.joint_names.length) {
      fail(`run file: q[${i}] must have ${run.joint_names.length} values (one per joint_names)`);
    }
  });
  run.hands = run.hands || {};
  for (const h of HANDS) {
    for (const kind of ['ref', 'actual']) {
      const path = run.hands[h] && run.hands[h][kind];
      if (path === undefined) continue;
      if (!Array.isArray(path) || path.length !== n) {
        fail(`run file: hands.${h}.${kind} must have one [x, y, z] per sample (${n})`);
      }
    }
  }
  run.errors = run.errors || {};
  for (const [k, v] of Object.entries(run.errors)) {
    if (!Array.isArray(v) || v.length !== n) fail(`run file: errors.${k} must have ${n} values`);
  }
  return n;
}

function base64ToBytes(b64) {
  const s = atob(b64);
  const bytes = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) bytes[i] = s.charCodeAt(i);
  return bytes;
}

// Meshes come only from the page itself (build.mjs embeds them by their URDF file name).
function embeddedMeshLoader(meshes) {
  return (path, manager, material, done) => {
    const b64 = meshes[path];
    if (b64 === undefined) {
      warn(`mesh ${path} is not in the page: its link is drawn as a skeleton`);
      done(null);
      return;
    }
    const bytes = base64ToBytes(b64);
    try {
      if (/\.stl$/i.test(path)) {
        const geometry = new STLLoader(manager).parse(bytes.buffer);
        // Many STL files carry zero facet normals, which would draw the mesh black.
        const normals = geometry.getAttribute('normal');
        if (!normals || normals.count === 0 || normals.array.every((v) => v === 0)) {
          geometry.computeVertexNormals();
        }
        done(new THREE.Mesh(geometry, material || new THREE.MeshPhongMaterial()));
      } else if (/\.dae$/i.test(path)) {
        done(new ColladaLoader(manager).parse(new TextDecoder().decode(bytes), '').scene);
      } else if (/\.obj$/i.test(path)) {
        const obj = new OBJLoader(manager).parse(new TextDecoder().decode(bytes));
        if (material) obj.traverse((c) => { if (c.isMesh) c.material = material; });
        done(obj);
      } else {
        warn(`mesh ${path}: no loader for this file type; its link is drawn as a skeleton`);
        done(null);
      }
    } catch (e) {
      warn(`mesh ${path} could not be read (${e.message}); its link is drawn as a skeleton`);
      done(null);
    }
  };
}

function hasVisual(link) {
  let found = false;
  for (const c of link.children) {
    if (c.isURDFVisual) c.traverse((o) => { if (o.isMesh) found = true; });
  }
  return found;
}

// A thin cylinder along each joint-to-joint segment and a small sphere per joint, for links
// without a visual.
function addSkeleton(robot, radius) {
  const material = new THREE.MeshPhongMaterial({ color: 0x7a7f8a });
  const sphere = new THREE.SphereGeometry(1, 16, 12);
  const cylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
  let drawn = 0;
  for (const link of Object.values(robot.links)) {
    if (hasVisual(link)) continue;
    ++drawn;
    const ball = new THREE.Mesh(sphere, material);
    ball.scale.setScalar(radius * 1.8);
    link.add(ball);
    for (const child of link.children) {
      if (!child.isURDFJoint) continue;
      const d = child.position.clone();
      const length = d.length();
      if (length < 1e-6) continue;
      const rod = new THREE.Mesh(cylinder, material);
      rod.scale.set(radius, length, radius);
      rod.position.copy(d).multiplyScalar(0.5);
      rod.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
      link.add(rod);
    }
  }
  return drawn;
}

function makeLine(points, style) {
  const positions = [];
  for (const p of points) positions.push(p[0], p[1], p[2]);
  const geometry = new LineGeometry();
  geometry.setPositions(positions);
  const material = new LineMaterial({ color: style.color, linewidth: style.width });
  const line = new Line2(geometry, material);
  line.computeLineDistances();
  return line;
}

// Two log-scale panels (position [m], angle [rad]) of the run's error series with a time cursor.
class ErrorPlot {
  constructor(canvas, t, errors) {
    this.canvas = canvas;
    this.t = t;
    const position = [];
    const angle = [];
    const other = [];
    for (const key of Object.keys(errors)) {
      if (/p$/.test(key)) position.push(key);
      else if (/a$/.test(key)) angle.push(key);
      else other.push(key);
    }
    this.panels = [
      { title: 'position errors [m]', keys: position },
      { title: 'orientation errors [rad]', keys: angle },
      { title: 'other', keys: other },
    ].filter((p) => p.keys.length > 0);
    this.errors = errors;
    this.colors = {};
    Object.keys(errors).forEach((k, i) => { this.colors[k] = PLOT_COLORS[i % PLOT_COLORS.length]; });
    this.cache = document.createElement('canvas');
  }

  layout() {
    const dpr = window.devicePixelRatio || 1;
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    this.canvas.width = this.cache.width = Math.max(1, Math.round(w * dpr));
    this.canvas.height = this.cache.height = Math.max(1, Math.round(h * dpr));
    this.dpr = dpr;
    this.drawStatic();
  }

  drawStatic() {
    const ctx = this.cache.getContext('2d');
    const { dpr } = this;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const w = this.canvas.width / dpr;
    const h = this.canvas.height / dpr;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, w, h);
    const t0 = this.t[0];
    const t1 = this.t[this.t.length - 1] > t0 ? this.t[this.t.length - 1] : t0 + 1;
    this.frames = [];
    const pw = w / Math.max(1, this.panels.length);
    this.panels.forEach((panel, pi) => {
      const x0 = pi * pw + 58;
      const x1 = (pi + 1) * pw - 24;
      const y0 = 22;
      const y1 = h - 26;
      let lo = Infinity;
      let hi = -Infinity;
      for (const k of panel.keys) {
        for (const v of this.errors[k]) {
          if (v > 0 && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
        }
      }
      if (!(hi > 0)) { lo = 1e-6; hi = 1; }
      const d0 = Math.floor(Math.log10(lo));
      let d1 = Math.ceil(Math.log10(hi));
      if (d1 <= d0) d1 = d0 + 1;
      const xOf = (t) => x0 + ((t - t0) / (t1 - t0)) * (x1 - x0);
      const yOf = (v) => y1 - ((Math.log10(v) - d0) / (d1 - d0)) * (y1 - y0);
      this.frames.push({ x0, x1, y0, y1, xOf });
      ctx.strokeStyle = '#d8dbe0';
      ctx.fillStyle = '#333';
      ctx.lineWidth = 1;
      ctx.font = '11px sans-serif';
      ctx.textAlign = 'right';
      ctx.textBaseline = 'middle';
      for (let d = d0; d <= d1; ++d) {
        const y = yOf(10 ** d);
        ctx.beginPath(); ctx.moveTo(x0, y); ctx.lineTo(x1, y); ctx.stroke();
        ctx.fillText(`1e${d}`, x0 - 4, y);
      }
      ctx.textAlign = 'center';
      ctx.textBaseline = 'top';
      for (let i = 0; i <= 4; ++i) {
        const t = t0 + ((t1 - t0) * i) / 4;
        ctx.fillText(`${t.toFixed(1)} s`, xOf(t), y1 + 4);
      }
      ctx.strokeStyle = '#888';
      ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, y0, x1 - x0, y1 - y0); ctx.clip();
      for (const k of panel.keys) {
        ctx.strokeStyle = this.colors[k];
        ctx.lineWidth = 1.3;
        ctx.beginPath();
        let pen = false;
        this.errors[k].forEach((v, i) => {
          if (!(v > 0) || !Number.isFinite(v)) { pen = false; return; }
          const x = xOf(this.t[i]);
          const y = yOf(v);
          if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
          pen = true;
        });
        ctx.stroke();
      }
      ctx.restore();
      ctx.textAlign = 'left';
      ctx.textBaseline = 'alphabetic';
      ctx.font = '12px sans-serif';
      ctx.fillStyle = '#222';
      ctx.fillText(panel.title, x0, 15);
      let lx = x0 + ctx.measureText(panel.title).width + 14;
      for (const k of panel.keys) {
        ctx.fillStyle = this.colors[k];
        ctx.fillRect(lx, 8, 14, 3);
        ctx.fillStyle = '#222';
        ctx.fillText(k, lx + 17, 15);
        lx += 24 + ctx.measureText(k).width;
      }
    });
  }

  draw(time) {
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.cache, 0, 0);
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    for (const f of this.frames) {
      const x = f.xOf(time);
      ctx.beginPath(); ctx.moveTo(x, f.y0); ctx.lineTo(x, f.y1); ctx.stroke();
    }
  }
}

function main() {
  const bundle = JSON.parse(document.getElementById('eacik-run').textContent);
  const run = bundle.run;
  const n = validate(run);
  const title = bundle.title || 'run';
  document.getElementById('title').textContent =
    run.method && !title.includes(run.method) ? `${title} — ${run.method}` : title;

  const loader = new URDFLoader();
  loader.packages = (pkg) => 'package://' + pkg;  // file names stay as the URDF writes them
  loader.workingPath = '';
  loader.loadMeshCb = embeddedMeshLoader(bundle.meshes || {});
  let robot;
  try {
    robot = loader.parse(bundle.urdf);
  } catch (e) {
    fail(`the URDF could not be parsed: ${e.message}`);
  }
  if (!robot || Object.keys(robot.links).length === 0) fail('the URDF has no links');

  const joints = run.joint_names.map((name) => {
    const j = robot.joints[name];
    if (!j) fail(`joint "${name}" of the run is not in the URDF`);
    if (j.jointType === 'fixed') fail(`joint "${name}" of the run is fixed in the URDF`);
    j.ignoreLimits = true;  // show what the run commanded, even past a limit
    return j;
  });
  const base = run.base_link ? robot.links[run.base_link] : robot;
  if (!base) fail(`base_link "${run.base_link}" is not a link of the URDF`);
  const tips = {};
  for (const h of HANDS) {
    const name = run.tip_links && run.tip_links[h];
    if (name) {
      tips[h] = robot.links[name];
      if (!tips[h]) fail(`tip link "${name}" is not a link of the URDF`);
    }
  }

  // Scene, in three.js's y-up world; the robot's z-up base frame is turned into it.
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x777777, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(3, 5, 2);
  scene.add(sun);
  const world = new THREE.Group();
  world.rotation.x = -Math.PI / 2;
  scene.add(world);
  world.add(robot);

  // Skeleton size from the robot's extent at its zero pose.
  world.updateMatrixWorld(true);
  const extent = new THREE.Box3();
  for (const link of Object.values(robot.links)) {
    extent.expandByPoint(link.getWorldPosition(new THREE.Vector3()));
  }
  const size = Math.max(0.2, extent.getSize(new THREE.Vector3()).length());
  const skeletonLinks = addSkeleton(robot, 0.008 * size);

  const paths = {};
  const markers = {};
  for (const h of HANDS) {
    paths[h] = {};
    for (const kind of ['ref', 'actual']) {
      const points = run.hands[h] && run.hands[h][kind];
      if (!points) continue;
      const line = makeLine(points, PATH_STYLE[h][kind]);
      // Drawn after the robot (depth-tested against it); the reference writes no depth, so the
      // actual path, drawn last, lies on it even where it passes a little behind.
      line.renderOrder = kind === 'ref' ? 1 : 2;
      if (kind === 'ref') line.material.depthWrite = false;
      base.add(line);
      paths[h][kind] = line;
    }
    if (run.hands[h] && run.hands[h].ref) {
      const m = new THREE.Mesh(
        new THREE.SphereGeometry(0.012 * size, 20, 14),
        new THREE.MeshPhongMaterial({ color: PATH_STYLE[h].ref.color, transparent: true, opacity: 0.8 }),
      );
      base.add(m);
      markers[h] = m;
    }
  }

  let frame = 0;  // fractional sample index
  const applyFrame = () => {
    const i0 = Math.min(n - 1, Math.max(0, Math.floor(frame)));
    const i1 = Math.min(n - 1, i0 + 1);
    const a = frame - i0;
    joints.forEach((j, k) => j.setJointValue(run.q[i0][k] * (1 - a) + run.q[i1][k] * a));
    for (const h of HANDS) {
      if (!markers[h]) continue;
      const p0 = run.hands[h].ref[i0];
      const p1 = run.hands[h].ref[i1];
      markers[h].position.set(
        p0[0] * (1 - a) + p1[0] * a, p0[1] * (1 - a) + p1[1] * a, p0[2] * (1 - a) + p1[2] * a);
    }
    world.updateMatrixWorld(true);
  };
  const timeOf = (f) => {
    const i0 = Math.min(n - 1, Math.floor(f));
    const i1 = Math.min(n - 1, i0 + 1);
    return run.t[i0] + (run.t[i1] - run.t[i0]) * (f - i0);
  };

  // Camera framing the robot and the paths at the first frame, from the front-left, above.
  applyFrame();
  const box = new THREE.Box3().setFromObject(world);
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.1, box.getSize(new THREE.Vector3()).length() / 2);
  const camera = new THREE.PerspectiveCamera(35, 1, radius / 100, radius * 100);
  const direction = new THREE.Vector3(1.0, 0.42, -0.62).normalize();  // base frame (1, 0.62, 0.42)
  camera.position.copy(centre).addScaledVector(direction, (0.8 * radius) / Math.sin((35 / 2) * Math.PI / 180));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  const grid = new THREE.GridHelper(radius * 4, 20, 0xbfc3ca, 0xdadde2);
  grid.position.set(centre.x, box.min.y, centre.z);
  scene.add(grid);

  const plot = new ErrorPlot(document.getElementById('plot'), run.t, run.errors);
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  const clock = document.getElementById('clock');
  slider.max = String(n - 1);
  const tEnd = run.t[n - 1];
  const lines = Object.values(paths).flatMap((p) => Object.values(p));

  const render = () => {
    renderer.render(scene, camera);
    const t = timeOf(frame);
    plot.draw(t);
    clock.textContent = `t = ${t.toFixed(2)} s / ${tEnd.toFixed(2)} s   sample ${Math.round(frame)} / ${n - 1}`;
  };
  const resize = () => {
    const w = view.clientWidth;
    const h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    for (const l of lines) l.material.resolution.set(w, h);
    plot.layout();
    render();
  };
  window.addEventListener('resize', resize);

  let playing = false;
  let last = null;
  const setPlaying = (on) => {
    playing = on && n > 1;
    playButton.textContent = playing ? 'Pause' : 'Play';
    last = null;
  };
  const setFrame = (f) => {
    frame = Math.min(n - 1, Math.max(0, f));
    slider.value = String(Math.round(frame));
    applyFrame();
    render();
  };
  slider.addEventListener('input', () => { setPlaying(false); setFrame(Number(slider.value)); });
  playButton.addEventListener('click', () => {
    if (!playing && frame >= n - 1) setFrame(0);
    setPlaying(!playing);
  });
  controls.addEventListener('change', render);
  const sampleDt = n > 1 ? (run.t[n - 1] - run.t[0]) / (n - 1) : 1;
  renderer.setAnimationLoop((now) => {
    if (!playing) return;
    if (last !== null) {
      const f = frame + ((now - last) / 1000) * Number(speed.value) / sampleDt;
      if (f >= n - 1) { setFrame(n - 1); setPlaying(false); return; }
      setFrame(f);
    }
    last = now;
  });
  resize();

  // For tests and scripts: the viewer's state and screen projections (CSS pixels of the page).
  const toScreen = (object, local) => {
    const p = object.localToWorld(new THREE.Vector3(local[0], local[1], local[2])).project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    return [rect.left + ((p.x + 1) / 2) * rect.width, rect.top + ((1 - p.y) / 2) * rect.height];
  };
  window.__viewer = {
    ready: true,
    frameCount: n,
    background: '#' + BACKGROUND.toString(16).padStart(6, '0'),
    skeletonLinks,
    frame: () => frame,
    setFrame: (i) => { setPlaying(false); setFrame(i); },
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => playing,
    jointState: () => Object.fromEntries(joints.map((j, k) => [run.joint_names[k], j.angle])),
    // Where the run says each hand is (reference, actual) and where the posed model's tip link is.
    handScreenPositions: () => {
      const out = {};
      const i = Math.round(frame);
      for (const h of HANDS) {
        out[h] = {};
        for (const kind of ['ref', 'actual']) {
          if (run.hands[h] && run.hands[h][kind]) out[h][kind] = toScreen(base, run.hands[h][kind][i]);
        }
        if (tips[h]) out[h].tip = toScreen(tips[h], [0, 0, 0]);
      }
      return out;
    },
    // Distance between the posed model's tip link and the run's actual hand position [m].
    tipError: (h) => {
      const i = Math.round(frame);
      const p = base.worldToLocal(tips[h].getWorldPosition(new THREE.Vector3()));
      const a = run.hands[h].actual[i];
      return Math.hypot(p.x - a[0], p.y - a[1], p.z - a[2]);
    },
    pathScreenPoints: (h, kind, count) => {
      const points = run.hands[h][kind];
      const out = [];
      for (let k = 0; k < count; ++k) {
        out.push(toScreen(base, points[Math.round((k * (points.length - 1)) / Math.max(1, count - 1))]));
      }
      return out;
    },
    setPathVisible: (h, kind, visible) => { paths[h][kind].visible = visible; render(); },
    robotScreenBox: () => {
      const b = new THREE.Box3().setFromObject(robot);
      const xs = [];
      const ys = [];
      for (const x of [b.min.x, b.max.x]) for (const y of [b.min.y, b.max.y]) for (const z of [b.min.z, b.max.z]) {
        const [sx, sy] = toScreen(scene, [x, y, z]);
        xs.push(sx); ys.push(sy);
      }
      return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
    },
  };
}

main();
