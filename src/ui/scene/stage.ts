/**
 * The three.js stage: renderer, lights with soft shadows, a ground plane with a
 * 1 m grid, an orbit camera, and a follow mode that carries the orbit camera
 * along with the sternum (the user can still orbit and zoom while it follows).
 * The engine frame is right-handed with y up, as three's is: no axis swaps.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';

export type CameraMode = 'orbit' | 'follow';

const GROUND_SIZE = 400; // m
const TILE_M = 5; // one texture tile: 5 x 5 m, 1 m lines, a bolder line every 5 m

/**
 * The grid is painted into the ground's texture rather than drawn as GL lines:
 * 1-pixel lines vanish on some rasterisers and alias badly at grazing angles,
 * while a mipmapped, anisotropically filtered texture stays clean to the horizon.
 */
function gridTexture(renderer: THREE.WebGLRenderer): THREE.CanvasTexture {
  const px = 512;
  const c = document.createElement('canvas');
  c.width = c.height = px;
  const g = c.getContext('2d')!;
  g.fillStyle = '#3a4149';
  g.fillRect(0, 0, px, px);
  const cell = px / TILE_M;
  g.strokeStyle = '#58616b';
  g.lineWidth = 3;
  for (let i = 1; i < TILE_M; i++) {
    g.beginPath(); g.moveTo(i * cell, 0); g.lineTo(i * cell, px); g.moveTo(0, i * cell); g.lineTo(px, i * cell); g.stroke();
  }
  g.strokeStyle = '#7a848e';
  g.lineWidth = 6;
  g.strokeRect(0, 0, px, px);
  const t = new THREE.CanvasTexture(c);
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.repeat.set(GROUND_SIZE / TILE_M, GROUND_SIZE / TILE_M);
  t.anisotropy = renderer.capabilities.getMaxAnisotropy();
  t.colorSpace = THREE.SRGBColorSpace;
  return t;
}

/**
 * A software rasteriser (SwiftShader, llvmpipe: no GPU, or a headless test
 * browser) needs ~0.4 s per frame at full quality, which would starve the page's
 * main thread. There the stage drops MSAA and uses a smaller shadow map.
 */
export function softwareRenderer(): boolean {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return true;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software|basic render/i.test(name);
  } catch {
    return true;
  }
}

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(45, 1, 0.1, 500);
  readonly controls: OrbitControls;
  cameraMode: CameraMode = 'follow';
  private readonly sun = new THREE.DirectionalLight(0xffffff, 2.2);
  private readonly followed = new THREE.Vector3(0, 1, 0);
  private readonly delta = new THREE.Vector3();

  /** True when rendering in software at reduced quality. */
  readonly lowQuality: boolean;

  constructor(private readonly host: HTMLElement) {
    const q = new URLSearchParams(location.search).get('quality'); // ?quality=low|high overrides the guess
    this.lowQuality = q === 'low' || (q !== 'high' && softwareRenderer());
    this.renderer = new THREE.WebGLRenderer({ antialias: !this.lowQuality, powerPreference: 'high-performance' });
    this.renderer.setPixelRatio(this.lowQuality ? 0.5 : Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.toneMapping = THREE.ACESFilmicToneMapping;
    host.appendChild(this.renderer.domElement);
    this.renderer.domElement.id = 'scene';

    const bg = new THREE.Color(0x1b2027);
    this.scene.background = bg;
    this.scene.fog = new THREE.Fog(bg, 30, 90);
    if (!this.lowQuality) {
      // Reflections for the metal parts; prefiltering the room costs seconds in software, so not there.
      const pmrem = new THREE.PMREMGenerator(this.renderer);
      this.scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
      pmrem.dispose();
    }

    this.scene.add(new THREE.HemisphereLight(0xcfd8e6, 0x30343a, this.lowQuality ? 2.2 : 0.6));
    this.sun.position.set(8, 16, 6);
    this.sun.castShadow = true;
    const shadowSize = this.lowQuality ? 512 : 2048;
    this.sun.shadow.mapSize.set(shadowSize, shadowSize);
    const c = this.sun.shadow.camera;
    c.left = -10; c.right = 10; c.top = 10; c.bottom = -10; c.near = 1; c.far = 50;
    this.sun.shadow.bias = -0.0005;
    this.sun.shadow.normalBias = 0.02;
    this.scene.add(this.sun, this.sun.target);

    const ground = new THREE.Mesh(
      new THREE.PlaneGeometry(GROUND_SIZE, GROUND_SIZE),
      new THREE.MeshStandardMaterial({ map: gridTexture(this.renderer), metalness: 0, roughness: 0.95, envMapIntensity: 0.12 }),
    );
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    this.scene.add(ground);

    // Behind and above the spider, looking forward (+z) from its left-rear quarter.
    this.camera.position.set(7, 6, -10);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 1, 0);
    this.controls.enableDamping = true;
    this.controls.maxPolarAngle = Math.PI * 0.495;
    this.controls.minDistance = 2;
    this.controls.maxDistance = 80;
    this.controls.update();

    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
  }

  add(object: THREE.Object3D): void {
    this.scene.add(object);
  }

  /** Where the spider is now (sternum); the follow camera and the shadow box track it. */
  track(x: number, y: number, z: number): void {
    this.delta.set(x, y, z).sub(this.followed);
    this.followed.set(x, y, z);
    if (this.cameraMode === 'follow') {
      this.camera.position.add(this.delta);
      this.controls.target.add(this.delta);
    }
    this.sun.position.set(x + 8, 16, z + 6);
    this.sun.target.position.set(x, 0, z);
  }

  /** Jump the camera back to the spider (after a reset or a mode change). */
  recentre(): void {
    const f = this.followed;
    this.controls.target.copy(f);
    this.camera.position.set(f.x + 7, f.y + 5, f.z - 10);
  }

  render(): void {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  /**
   * Renders, then reads the canvas back in the same task (the drawing buffer is
   * not preserved): the share of pixels that differ from the background and the
   * number of distinct colours. For the tests' "canvas is not blank".
   */
  sample(): { width: number; height: number; nonBackground: number; colours: number } {
    this.render();
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth;
    const h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const colours = new Set<number>();
    let differ = 0;
    const [r0, g0, b0] = [px[0], px[1], px[2]];
    for (let i = 0; i < px.length; i += 4 * 7) {
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      if (Math.abs(px[i] - r0) + Math.abs(px[i + 1] - g0) + Math.abs(px[i + 2] - b0) > 24) differ++;
    }
    return { width: w, height: h, nonBackground: differ / (px.length / (4 * 7)), colours: colours.size };
  }

  private resize(): void {
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }
}
