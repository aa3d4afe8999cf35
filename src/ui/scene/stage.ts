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

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(45, 1, 0.1, 500);
  readonly controls: OrbitControls;
  cameraMode: CameraMode = 'follow';
  private readonly sun = new THREE.DirectionalLight(0xffffff, 2.2);
  private readonly grid: THREE.GridHelper;
  private readonly followed = new THREE.Vector3(0, 1, 0);
  private readonly delta = new THREE.Vector3();

  constructor(private readonly host: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, powerPreference: 'high-performance' });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.toneMapping = THREE.ACESFilmicToneMapping;
    host.appendChild(this.renderer.domElement);
    this.renderer.domElement.id = 'scene';

    const bg = new THREE.Color(0x1b2027);
    this.scene.background = bg;
    this.scene.fog = new THREE.Fog(bg, 30, 90);
    const pmrem = new THREE.PMREMGenerator(this.renderer);
    this.scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
    pmrem.dispose();

    this.scene.add(new THREE.HemisphereLight(0xcfd8e6, 0x30343a, 0.6));
    this.sun.position.set(8, 16, 6);
    this.sun.castShadow = true;
    this.sun.shadow.mapSize.set(2048, 2048);
    const c = this.sun.shadow.camera;
    c.left = -10; c.right = 10; c.top = 10; c.bottom = -10; c.near = 1; c.far = 50;
    this.sun.shadow.bias = -0.0005;
    this.sun.shadow.normalBias = 0.02;
    this.scene.add(this.sun, this.sun.target);

    const ground = new THREE.Mesh(
      new THREE.PlaneGeometry(400, 400),
      new THREE.MeshStandardMaterial({ color: 0x3a4149, metalness: 0.0, roughness: 0.95, envMapIntensity: 0.35 }),
    );
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    this.scene.add(ground);
    this.grid = new THREE.GridHelper(400, 400, 0x8a939c, 0x5a636c);
    this.grid.position.y = 0.002; // just above the ground: no z-fighting
    (this.grid.material as THREE.Material).transparent = true;
    (this.grid.material as THREE.Material).opacity = 0.55;
    this.scene.add(this.grid);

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
