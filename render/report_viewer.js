// Sightline report viewer: draws the plan's scene, a binary glTF embedded in the page as base64
// (#sl-scene), with three.js (r111, inlined before this script). Orbit, pan and zoom with the
// mouse; checkboxes show or hide the path, the guards, the frusta and the unreachable surface;
// a click on a guard (or #guard=N in the address) shows its number, position and view and
// highlights the surface it sees.
// It fetches nothing: the page's Content-Security-Policy forbids every request.
// The scene's layout is written by render/viewer_scene.cpp (see its header).
(function () {
  'use strict';
  var page = document.documentElement;
  var box = document.getElementById('sl-view');
  var info = document.getElementById('sl-info');
  var BACKGROUND = 0xeef1f5, HIGHLIGHT = 0x6a4a00, SELECTED = 0xe02020;

  function status(s) { page.setAttribute('data-viewer', s); }
  function fail(e) {
    status('error');
    info.textContent = 'The 3D view could not be shown: ' + (e && e.message ? e.message : String(e));
  }
  function fixed(v, d) { return Number(v).toFixed(d); }
  function point(p) { return '(' + fixed(p[0], 3) + ', ' + fixed(p[1], 3) + ', ' + fixed(p[2], 3) + ')'; }

  function decode(text) {
    var bin = atob(text.replace(/\s+/g, ''));
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes.buffer;
  }

  function label(text) {
    var c = document.createElement('canvas');
    c.width = 64;
    c.height = 32;
    var g = c.getContext('2d');
    g.fillStyle = 'rgba(30,32,36,0.85)';
    g.fillRect(0, 0, 64, 32);
    g.fillStyle = '#ffffff';
    g.font = 'bold 22px sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText(text, 32, 17);
    var s = new THREE.Sprite(new THREE.SpriteMaterial(
        {map: new THREE.CanvasTexture(c), depthTest: false, sizeAttenuation: false}));
    s.scale.set(0.05, 0.025, 1);
    s.center.set(-0.15, -0.3);
    s.renderOrder = 10;
    return s;
  }

  function start() {
    if (!window.THREE || !THREE.GLTFLoader || !THREE.OrbitControls) throw new Error('three.js is missing');
    var renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    box.textContent = '';
    box.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(BACKGROUND);
    var camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
    scene.add(camera);
    scene.add(new THREE.AmbientLight(0xffffff, 0.5));
    var key = new THREE.DirectionalLight(0xffffff, 0.7);
    key.position.set(-0.4, 0.55, 1);
    camera.add(key);
    camera.add(key.target);
    key.target.position.set(0, 0, -1);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.screenSpacePanning = true;

    var groups = {path: [], guards: [], numbers: [], frusta: [], unreachable: []};
    var surface = null, guards = [], runs = null, selected = null;

    function draw() { renderer.render(scene, camera); }
    function resize() {
      var w = box.clientWidth || 800, h = box.clientHeight || 560;
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      draw();
    }

    function numbersOn() {
      var box = document.getElementById('sl-show-numbers');
      return !box || box.checked;
    }

    function show(name, on) {
      groups[name].forEach(function (o) { o.visible = on; });
      if (name === 'guards' && !on) select(null);
      draw();
    }

    // The guard's view: the surface dimmed, the triangles it sees drawn again over it, lit.
    var seenMesh = null;
    function highlight(guard) {
      if (seenMesh) { seenMesh.parent.remove(seenMesh); seenMesh = null; }
      if (!surface) return;
      surface.material.color.setScalar(guard ? 0.45 : 1);
      if (!guard) return;
      var index = surface.geometry.index.array, r = guard.userData.seen_runs, total = 0, q;
      for (q = r[0]; q < r[0] + r[1]; ++q) total += runs[2 * q + 1];
      var picked = new index.constructor(3 * total), at = 0;
      for (q = r[0]; q < r[0] + r[1]; ++q) {
        picked.set(index.subarray(3 * runs[2 * q], 3 * (runs[2 * q] + runs[2 * q + 1])), at);
        at += 3 * runs[2 * q + 1];
      }
      var geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', surface.geometry.attributes.position);
      geometry.setAttribute('color', surface.geometry.attributes.color);
      geometry.setIndex(new THREE.BufferAttribute(picked, 1));
      seenMesh = new THREE.Mesh(geometry, new THREE.MeshPhongMaterial({
        vertexColors: THREE.VertexColors, flatShading: true, side: THREE.DoubleSide,
        shininess: 0, specular: 0x000000, emissive: HIGHLIGHT, polygonOffset: true,
        polygonOffsetFactor: -1, polygonOffsetUnits: -1}));
      surface.parent.add(seenMesh);
    }

    var outline = null;
    function select(guard) {
      if (selected) {
        selected.scale.set(1, 1, 1);
        selected.children[0].visible = numbersOn();
      }
      if (outline) { scene.remove(outline); outline = null; }
      selected = guard;
      highlight(guard);
      if (!guard) {
        info.textContent = 'Click a guard for its number, position and view.';
        draw();
        return;
      }
      var d = guard.userData;
      guard.scale.set(2, 2, 2);
      guard.children[0].visible = true;  // its number, even with the numbers hidden
      var text = 'Guard ' + d.number + ' (plan.json guards[' + d.id + ']) at ' + point(d.position) + ' m';
      if (d.yaw_deg !== undefined) text += ', yaw ' + fixed(d.yaw_deg, 1) + '°, pitch ' + fixed(d.pitch_deg, 1) + '°';
      text += '; sees ' + fixed(d.seen_area, 3) + ' m² (' + d.seen_patches + ' patches), highlighted.';
      info.textContent = text;
      if (d.frustum) {
        var p = guard.position, c = d.frustum, pts = [];
        for (var k = 0; k < 4; ++k) {
          pts.push(p.x, p.y, p.z, c[k][0], c[k][1], c[k][2]);
          var m = c[(k + 1) % 4];
          pts.push(c[k][0], c[k][1], c[k][2], m[0], m[1], m[2]);
        }
        var geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
        outline = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({color: SELECTED}));
        guard.parent.add(outline);
        outline.matrixAutoUpdate = false;
        scene.updateMatrixWorld(true);
      }
      draw();
    }

    // A click (not a drag) picks the guard nearest the pointer, within 14 pixels.
    var down = null;
    renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
    renderer.domElement.addEventListener('pointerup', function (e) {
      if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
      if (!groups.guards.length || !groups.guards[0].visible) return;
      var rect = renderer.domElement.getBoundingClientRect(), best = null, bestD = 14 * 14;
      var v = new THREE.Vector3();
      guards.forEach(function (g) {
        g.getWorldPosition(v);
        v.project(camera);
        if (v.z > 1) return;
        var x = (v.x + 1) / 2 * rect.width + rect.left, y = (1 - v.y) / 2 * rect.height + rect.top;
        var d2 = (x - e.clientX) * (x - e.clientX) + (y - e.clientY) * (y - e.clientY);
        if (d2 < bestD) { bestD = d2; best = g; }
      });
      select(best);
    });

    var loader = new THREE.GLTFLoader();
    loader.parse(decode(document.getElementById('sl-scene').textContent), '', function (gltf) {
      var root = gltf.scene.children[0];
      var meta = (root.userData && root.userData.sightline) || {};
      scene.add(gltf.scene);
      root.traverse(function (o) {
        var name = o.userData.name || '';
        if (name === 'surface' || name === 'unreachable surface') {
          o.material = new THREE.MeshPhongMaterial({
            vertexColors: THREE.VertexColors, flatShading: true, side: THREE.DoubleSide,
            shininess: 0, specular: 0x000000, polygonOffset: true, polygonOffsetFactor: 1,
            polygonOffsetUnits: 1});
          if (name === 'surface') {
            surface = o;
          } else {
            groups.unreachable.push(o);
          }
        } else if (name === 'path') {
          o.material = new THREE.LineBasicMaterial({vertexColors: THREE.VertexColors});
          // A faded copy over everything, so stretches behind the surface stay visible.
          var hidden = new THREE.Line(o.geometry, new THREE.LineBasicMaterial(
              {vertexColors: THREE.VertexColors, transparent: true, opacity: 0.3, depthTest: false}));
          hidden.renderOrder = 5;
          o.parent.add(hidden);
          groups.path.push(o, hidden);
        } else if (name === 'frusta') {
          o.material = new THREE.LineBasicMaterial({color: 0x2846c8});
          groups.frusta.push(o);
        } else if (/^guard \d+$/.test(name)) {
          o.material = new THREE.MeshBasicMaterial({color: 0xff9614});
          var l = label(String(o.userData.number));
          o.add(l);
          groups.numbers.push(l);
          guards.push(o);
          groups.guards.push(o);
        } else if (name === 'start') {
          o.material = new THREE.MeshBasicMaterial({color: 0xffffff});
          o.add(label('S'));
          groups.guards.push(o);
        }
      });
      scene.updateMatrixWorld(true);
      runs = meta.seen_runs_view === null || meta.seen_runs_view === undefined
          ? Promise.resolve(new Uint32Array(0))
          : gltf.parser.getDependency('bufferView', meta.seen_runs_view).then(function (b) { return new Uint32Array(b); });
      runs.then(function (r) {
        runs = r;
        // The view from where the iso picture looks (plan frame, z up; glTF is y up).
        var d = meta.diagonal || 1;
        camera.near = d / 1000;
        camera.far = d * 50;
        var dir = meta.view_from || [1, -1, 1];
        camera.position.set(dir[0], dir[2], -dir[1]).normalize().multiplyScalar(1.25 * d);
        controls.target.set(0, 0, 0);
        controls.update();
        controls.addEventListener('change', draw);
        // Many guards: frusta and numbers start hidden (the tangle the pictures avoid too).
        var many = {frusta: guards.length > 12, numbers: guards.length > 40};
        ['path', 'guards', 'numbers', 'frusta', 'unreachable'].forEach(function (name) {
          var box = document.getElementById('sl-show-' + name);
          if (!box) return;
          if (many[name]) box.checked = false;
          box.disabled = groups[name].length === 0;
          box.addEventListener('change', function () { show(name, box.checked); });
          show(name, box.checked);
        });
        window.addEventListener('resize', resize);
        // report.html#guard=N opens with guard N selected (a link can point at one guard).
        var wanted = /guard=(\d+)/.exec(window.location.hash);
        select(wanted ? guards.filter(function (g) { return g.userData.number === Number(wanted[1]); })[0] || null : null);
        resize();
        status('ready');
      }).catch(fail);
    }, fail);
  }

  try {
    start();
  } catch (e) {
    fail(e);
  }
})();
