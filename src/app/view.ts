/**
 * The three.js view: the row of skeletons on a ground plane with soft shadows, each drawn as its
 * 20 bones with joint spheres, its three fitness boxes as wireframes (green when their condition
 * holds), numbers under the skeletons and the red (best) and blue (worst) balloons.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { FitnessBoxes } from '../core/fitness';
import { fitnessFromPoints, fitnessPoints } from '../core/fitness';
import type { BodyPose, BoneName } from '../core/skeleton';
import { ARTICULATED_JOINTS, BODY_BONES, BONES, bodyOrigin } from '../core/skeleton';
import { sub } from '../core/math';

/** Distance between neighbouring skeletons in the row (m). */
export const SPACING = 1.3;

const BONE_COLOR = 0xe8dcc6;
const JOINT_COLOR = 0x7a5c3e;
const BOX_IDLE = 0x8aa4c8;
const BOX_OK = 0x2fbf4f;
const BEST_COLOR = 0xe53935;
const WORST_COLOR = 0x1e63d6;

interface SkeletonView {
  readonly root: THREE.Group;
  readonly bodies: Map<BoneName, THREE.Group>;
  readonly boxes: { feet: THREE.LineSegments; hips: THREE.LineSegments; head: THREE.LineSegments };
  readonly offsetX: number;
}

function boneMaterial() {
  return new THREE.MeshStandardMaterial({ color: BONE_COLOR, roughness: 0.55, metalness: 0.05 });
}

/** Meshes of every bone carried by a body, in that body's local frame (origin at its joint). */
function buildBody(name: BoneName, material: THREE.Material, jointMaterial: THREE.Material): THREE.Group {
  const group = new THREE.Group();
  const origin = bodyOrigin(name);
  for (const b of BONES.filter((x) => x.body === name)) {
    const s = b.shape;
    let mesh: THREE.Mesh;
    if (s.kind === 'capsule') {
      const axis = sub(s.to, s.from);
      const length = Math.hypot(axis[0], axis[1], axis[2]);
      mesh = new THREE.Mesh(new THREE.CapsuleGeometry(s.radius * 0.8, length, 4, 10), material);
      mesh.position.set((s.from[0] + s.to[0]) / 2 - origin[0], (s.from[1] + s.to[1]) / 2 - origin[1], (s.from[2] + s.to[2]) / 2 - origin[2]);
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3(axis[0], axis[1], axis[2]).normalize());
    } else if (s.kind === 'sphere') {
      mesh = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 20, 14), material);
      mesh.position.set(s.center[0] - origin[0], s.center[1] - origin[1], s.center[2] - origin[2]);
    } else {
      const h = s.halfExtents;
      mesh = new THREE.Mesh(new THREE.BoxGeometry(h[0] * 2, h[1] * 2, h[2] * 2), material);
      mesh.position.set(s.center[0] - origin[0], s.center[1] - origin[1], s.center[2] - origin[2]);
    }
    mesh.castShadow = true;
    mesh.receiveShadow = true;
    group.add(mesh);
  }
  // Readable joints: a dark sphere at every joint this body hangs from.
  for (const j of ARTICULATED_JOINTS.filter((x) => x.child === name)) {
    const ball = new THREE.Mesh(new THREE.SphereGeometry(0.035, 12, 8), jointMaterial);
    ball.position.set(j.anchor[0] - origin[0], j.anchor[1] - origin[1], j.anchor[2] - origin[2]);
    ball.castShadow = true;
    group.add(ball);
  }
  return group;
}

function boxLines(min: readonly number[], max: readonly number[]): THREE.LineSegments {
  const size = new THREE.Vector3(max[0]! - min[0]!, Math.max(0.004, max[1]! - min[1]!), max[2]! - min[2]!);
  const geometry = new THREE.EdgesGeometry(new THREE.BoxGeometry(size.x, size.y, size.z));
  const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: BOX_IDLE, transparent: true, opacity: 0.75 }));
  lines.position.set((min[0]! + max[0]!) / 2, (min[1]! + max[1]!) / 2, (min[2]! + max[2]!) / 2);
  return lines;
}

function numberSprite(text: string): THREE.Sprite {
  const canvas = document.createElement('canvas');
  canvas.width = 128;
  canvas.height = 64;
  const ctx = canvas.getContext('2d')!;
  ctx.fillStyle = '#1d2733';
  ctx.font = 'bold 44px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 64, 34);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthWrite: false }));
  sprite.scale.set(0.5, 0.25, 1);
  return sprite;
}

function balloon(color: number): THREE.Group {
  const group = new THREE.Group();
  const ball = new THREE.Mesh(
    new THREE.SphereGeometry(0.13, 24, 16),
    new THREE.MeshStandardMaterial({ color, roughness: 0.3, metalness: 0.1, emissive: color, emissiveIntensity: 0.15 }),
  );
  ball.scale.set(1, 1.2, 1);
  ball.position.y = 0.42;
  ball.castShadow = true;
  const string = new THREE.Mesh(new THREE.CylinderGeometry(0.004, 0.004, 0.3, 4), new THREE.MeshBasicMaterial({ color: 0x555555 }));
  string.position.y = 0.15;
  group.add(ball, string);
  group.visible = false;
  return group;
}

export class StandupView {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
  readonly controls: OrbitControls;
  private skeletons: SkeletonView[] = [];
  readonly bestBalloon = balloon(BEST_COLOR);
  readonly worstBalloon = balloon(WORST_COLOR);
  private bestIndex = -1;
  private worstIndex = -1;
  private readonly material = boneMaterial();
  private readonly jointMaterial = new THREE.MeshStandardMaterial({ color: JOINT_COLOR, roughness: 0.6 });
  private boxes: FitnessBoxes | null = null;
  /** Head centre of every skeleton as last drawn (world frame), for the balloons and tests. */
  readonly heads: THREE.Vector3[] = [];

  constructor(container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFSoftShadowMap;
    container.appendChild(this.renderer.domElement);
    this.scene.background = new THREE.Color(0xdfe8f1);
    this.scene.fog = new THREE.Fog(0xdfe8f1, 25, 70);

    const hemi = new THREE.HemisphereLight(0xffffff, 0x8a8070, 1.4);
    this.scene.add(hemi);
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(-6, 12, 8);
    sun.castShadow = true;
    sun.shadow.mapSize.set(2048, 2048);
    sun.shadow.radius = 4;
    sun.shadow.camera.left = -12;
    sun.shadow.camera.right = 12;
    sun.shadow.camera.top = 10;
    sun.shadow.camera.bottom = -10;
    this.scene.add(sun);

    const ground = new THREE.Mesh(new THREE.PlaneGeometry(120, 120), new THREE.MeshStandardMaterial({ color: 0xc9c2b4, roughness: 0.95 }));
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    this.scene.add(ground);
    const grid = new THREE.GridHelper(120, 120, 0xb0a898, 0xbdb5a6);
    (grid.material as THREE.Material).opacity = 0.5;
    (grid.material as THREE.Material).transparent = true;
    grid.position.y = 0.001;
    this.scene.add(grid);
    this.scene.add(this.bestBalloon, this.worstBalloon);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    this.controls.target.set(0, 0.8, 0);
    new ResizeObserver(() => this.resize(container)).observe(container);
    this.resize(container);
  }

  private resize(container: HTMLElement): void {
    const w = Math.max(1, container.clientWidth);
    const h = Math.max(1, container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** (Re)builds the row for `count` skeletons, numbered 1..count left to right. */
  setPopulation(count: number, boxes: FitnessBoxes): void {
    for (const s of this.skeletons) this.scene.remove(s.root);
    this.skeletons = [];
    this.heads.length = 0;
    this.boxes = boxes;
    for (let i = 0; i < count; i++) {
      const offsetX = (i - (count - 1) / 2) * SPACING;
      const root = new THREE.Group();
      root.position.x = offsetX;
      const bodies = new Map<BoneName, THREE.Group>();
      for (const name of BODY_BONES) {
        const g = buildBody(name, this.material, this.jointMaterial);
        bodies.set(name, g);
        root.add(g);
      }
      const feet = boxLines(boxes.feet.min, boxes.feet.max);
      const hips = boxLines(boxes.hips.min, boxes.hips.max);
      const head = boxLines(boxes.head.min, boxes.head.max);
      const label = numberSprite(String(i + 1));
      label.position.set(boxes.feet.min[0] + 0.15, 0.15, boxes.feet.max[2] + 0.2);
      root.add(feet, hips, head, label);
      this.scene.add(root);
      this.skeletons.push({ root, bodies, boxes: { feet, hips, head }, offsetX });
      this.heads.push(new THREE.Vector3(offsetX, 1, 0));
    }
    this.frameAll();
  }

  /** Places the camera so that the whole row is in view. */
  frameAll(): void {
    const count = this.skeletons.length;
    const width = Math.max(3, count * SPACING);
    const fov = (this.camera.fov * Math.PI) / 180;
    const horizontal = 2 * Math.atan(Math.tan(fov / 2) * this.camera.aspect);
    const distance = Math.max((width / 2 + 0.8) / Math.tan(horizontal / 2), 2.2 / Math.tan(fov / 2));
    this.camera.position.set(0, 1.6 + distance * 0.28, 0.2 + distance);
    this.controls.target.set(0, 0.75, 0.2);
    this.controls.update();
  }

  /** Draws skeleton `index` in the given body transforms (BODY_BONES order). */
  setPose(index: number, bodies: readonly BodyPose[] | ReadonlyMap<BoneName, BodyPose>): void {
    const s = this.skeletons[index];
    if (!s) return;
    const map = bodies instanceof Map ? (bodies as ReadonlyMap<BoneName, BodyPose>) : new Map(BODY_BONES.map((n, i) => [n, (bodies as readonly BodyPose[])[i]!]));
    for (const [name, group] of s.bodies) {
      const p = map.get(name)!;
      group.position.set(p.position[0], p.position[1], p.position[2]);
      group.quaternion.set(p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]);
    }
    if (this.boxes) {
      const pts = fitnessPoints(map);
      const f = fitnessFromPoints(pts, this.boxes);
      (s.boxes.feet.material as THREE.LineBasicMaterial).color.setHex(f.feet === 0 ? BOX_OK : BOX_IDLE);
      (s.boxes.hips.material as THREE.LineBasicMaterial).color.setHex(f.hips === 0 ? BOX_OK : BOX_IDLE);
      (s.boxes.head.material as THREE.LineBasicMaterial).color.setHex(f.head === 0 ? BOX_OK : BOX_IDLE);
      this.heads[index]!.set(pts.headCenter[0] + s.offsetX, pts.headCenter[1], pts.headCenter[2]);
    }
  }

  /** Red balloon over the best skeleton, blue over the worst (0-based indices; -1 hides). */
  setBalloons(best: number, worst: number): void {
    this.bestIndex = best;
    this.worstIndex = worst;
  }

  /** World position of a balloon, or null when hidden (for automation). */
  balloonPosition(which: 'best' | 'worst'): THREE.Vector3 | null {
    const b = which === 'best' ? this.bestBalloon : this.worstBalloon;
    return b.visible ? b.position.clone() : null;
  }

  render(): void {
    const place = (b: THREE.Group, index: number, side: number) => {
      const head = this.heads[index];
      b.visible = !!head;
      if (head) b.position.set(head.x + side * (index === this.bestIndex && index === this.worstIndex ? 0.18 : 0), head.y + 0.12, head.z);
    };
    place(this.bestBalloon, this.bestIndex, -1);
    place(this.worstBalloon, this.worstIndex, 1);
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
