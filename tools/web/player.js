// A player for `bubble export` sequences: every frame's .glb loaded with three.js's GLTFLoader,
// which gives the film a MeshPhysicalMaterial with iridescence (thickness from the texture),
// transmission and the file's camera; frames shown in turn at `fps`. Sets document.title to
// "ready" once the first frame is drawn (the browser test waits for it).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';

const query = new URLSearchParams(location.search);
const pattern = query.get('frames') ?? 'film_%04d.glb';
const count = Math.max(1, parseInt(query.get('count') ?? '1', 10));
const fps = parseFloat(query.get('fps') ?? '30');
const status = document.getElementById('status');

const frameUrl = (k) => pattern.replace(/%0?(\d*)d/, (_, width) => String(k).padStart(parseInt(width || '0', 10), '0'));

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.toneMapping = THREE.ACESFilmicToneMapping;
document.body.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1b2130);
scene.environment = new THREE.PMREMGenerator(renderer).fromScene(new RoomEnvironment(), 0.04).texture;
// Something behind the film for the transmission to show: a checkered floor.
const floorTexture = new THREE.DataTexture(new Uint8Array([200, 200, 200, 255, 60, 60, 70, 255, 60, 60, 70, 255, 200, 200, 200, 255]), 2, 2);
floorTexture.wrapS = floorTexture.wrapT = THREE.RepeatWrapping;
floorTexture.repeat.set(12, 12);
floorTexture.magFilter = THREE.NearestFilter;
floorTexture.needsUpdate = true;
const floor = new THREE.Mesh(new THREE.PlaneGeometry(30, 30), new THREE.MeshStandardMaterial({ map: floorTexture }));
floor.rotation.x = -Math.PI / 2;
scene.add(floor);

let camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.01, 1000);
const frames = [];

function resize() {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
}
window.addEventListener('resize', resize);

const loader = new GLTFLoader();
try {
  const loaded = await Promise.all(Array.from({ length: count }, (_, k) => loader.loadAsync(frameUrl(k))));
  for (const gltf of loaded) {
    gltf.scene.visible = false;
    scene.add(gltf.scene);
    frames.push(gltf.scene);
  }
  if (loaded[0].cameras.length > 0) camera = loaded[0].cameras[0];
  // The floor just below the film.
  const box = new THREE.Box3().setFromObject(frames[0]);
  floor.position.y = box.min.y - 0.02 * (box.max.y - box.min.y);
  resize();
  status.textContent = `${count} frame(s) from ${frameUrl(0)}`;
} catch (error) {
  status.textContent = `cannot load ${frameUrl(0)}: ${error.message ?? error}`;
  document.title = 'failed';
  throw error;
}

const start = performance.now();
let drawn = 0;
renderer.setAnimationLoop(() => {
  const k = Math.floor(((performance.now() - start) / 1000) * fps) % frames.length;
  frames.forEach((f, i) => { f.visible = i === k; });
  renderer.render(scene, camera);
  if (++drawn === 3) document.title = 'ready';
});
