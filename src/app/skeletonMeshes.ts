/**
 * The skeletons as instanced meshes at three levels of detail: for each level, one geometry per
 * body (its bones and the joint it hangs from) and one InstancedMesh per body for the whole
 * row, so the row costs 16 draw calls a level in use whatever its length. Before each render
 * every shown skeleton goes to the level its size on the screen calls for, packed at the front
 * of that level's meshes (their count is the number drawn at it), so that no vertex is
 * processed for a skeleton drawn at another level or hidden. Software WebGL (SwiftShader, the
 * page's renderer where there is no GPU) spends its frame on triangles: 2,916, 1,464 and 596 a
 * skeleton at the three levels, against 5,284 at the glTF export's detail, which every skeleton
 * had before (bench:page: 4.5 times the frames at 100 skeletons, with antialias off in software).
 */
import * as THREE from 'three';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { BoneName } from '../core/body';
import { ARTICULATED_JOINTS, BODY_BONES, BONES, POSE_FLOATS, bodyOrigin } from '../core/body';
import type { ShapeDetail } from '../export/shapeGeometry';
import { shapeGeometry } from '../export/shapeGeometry';

const BONE_COLOR = 0xe8dcc6;
const JOINT_COLOR = 0x7a5c3e;
/** The joints' dark spheres (m). */
const JOINT_RADIUS = 0.035;

/** Instance colours, multiplied with the bone material's: the picked skeleton turns warm. */
const UNPICKED_TINT = new THREE.Color(1, 1, 1);
const PICKED_TINT = new THREE.Color(1, 0.62, 0.38);

/**
 * One level of detail: drawn when a standing skeleton would be at least `fromPixels` tall on
 * the canvas; the bones' shapes, and the joints' spheres (segments around, pole to pole; null:
 * none, where a joint would be a pixel across).
 */
interface DetailLevel {
  readonly fromPixels: number;
  readonly shapes: ShapeDetail;
  readonly joint: readonly [number, number] | null;
}

/**
 * The levels, finest first. Close up (a skeleton alone in a replay is 500 px or more): capsules
 * of 8 sides, a head of 16 by 10, joints of 8 by 6. A row of 10 on a laptop (170 px): capsules
 * of 6 sides, a head of 10 by 7, joints of 6 by 4 (7 px across). Small (100 skeletons, 50 px):
 * capsules of 6 sides with one segment to a cap, a head of 8 by 6, no joint spheres (2 px
 * across, lost among the bones).
 */
const LEVELS: readonly DetailLevel[] = [
  { fromPixels: 240, shapes: { capSegments: 3, radialSegments: 8, sphereWidthSegments: 16, sphereHeightSegments: 10 }, joint: [8, 6] },
  { fromPixels: 90, shapes: { capSegments: 2, radialSegments: 6, sphereWidthSegments: 10, sphereHeightSegments: 7 }, joint: [6, 4] },
  { fromPixels: 0, shapes: { capSegments: 1, radialSegments: 6, sphereWidthSegments: 8, sphereHeightSegments: 6 }, joint: null },
];

/** The number of levels of detail (finest first). */
export const DETAIL_LEVELS = LEVELS.length;

/** A standing skeleton's height (m), for its size on the screen. */
const STANDING_HEIGHT = 1.75;
/** The height of a skeleton's middle above its seat (m): its distance to the camera is taken there. */
const MIDDLE_HEIGHT = 0.8;

/** Scratch (module level, as three.js keeps its own). */
const _matrix = new THREE.Matrix4();
const _position = new THREE.Vector3();
const _quaternion = new THREE.Quaternion();
const _scale = new THREE.Vector3(1, 1, 1);
const _middle = new THREE.Vector3();

/**
 * One geometry for everything a body carries (its bones and the joint it hangs from), in the
 * body's local frame, coloured per vertex, so that a body of every skeleton is one instance of
 * one InstancedMesh.
 */
function bodyGeometry(name: BoneName, level: DetailLevel): THREE.BufferGeometry {
  const origin = bodyOrigin(name);
  const parts: THREE.BufferGeometry[] = [];
  const paint = (g: THREE.BufferGeometry, hex: number) => {
    const c = new THREE.Color(hex);
    const n = g.getAttribute('position').count;
    const colors = new Float32Array(n * 3);
    for (let i = 0; i < n; i++) colors.set([c.r, c.g, c.b], i * 3);
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    return g;
  };
  for (const b of BONES.filter((x) => x.body === name)) {
    const g = shapeGeometry(b.shape, origin, 0.8, level.shapes);
    parts.push(paint(g, BONE_COLOR));
  }
  // Readable joints: a dark sphere at every joint this body hangs from.
  for (const j of ARTICULATED_JOINTS.filter((x) => x.child === name)) {
    if (!level.joint) break;
    const g = new THREE.SphereGeometry(JOINT_RADIUS, level.joint[0], level.joint[1]);
    g.translate(j.anchor[0] - origin[0], j.anchor[1] - origin[1], j.anchor[2] - origin[2]);
    parts.push(paint(g, JOINT_COLOR));
  }
  return mergeGeometries(parts)!;
}

/** Triangles of one skeleton at each level (finest first), for the docs and the tests. */
export function trianglesPerSkeleton(parts: SkeletonParts): number[] {
  return parts.levels.map((geometries) =>
    geometries.reduce((n, g) => n + (g.index ? g.index.count : g.getAttribute('position').count) / 3, 0),
  );
}

/** The body geometries at each level (BODY_BONES order) and the material every skeleton shares. */
export class SkeletonParts {
  readonly levels: readonly (readonly THREE.BufferGeometry[])[] = LEVELS.map((level) => BODY_BONES.map((b) => bodyGeometry(b, level)));
  readonly material = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.55, metalness: 0.05 });
}

/** A row of `count` skeletons: for each level, one InstancedMesh per body, BODY_BONES order. */
export class SkeletonMeshes {
  /** Every level's meshes, finest first (BODY_BONES order within a level). */
  readonly meshes: readonly THREE.InstancedMesh[];
  /** Each skeleton's bodies as last posed: a matrix (16 floats) a body, BODY_BONES order. */
  private readonly poses: Float32Array;
  private readonly shown: boolean[];
  /** The level each skeleton is drawn at (-1: not drawn), and its slot there. */
  private readonly levelOf: Int8Array;
  /** For each level, the skeleton in each slot (the first `drawn[level]` are in use). */
  private readonly skeletonAt: Int32Array[];
  private readonly drawn: number[];
  private highlighted: number | null = null;
  /** A pose or the highlight changed since the instances were last written. */
  private dirty = true;
  private readonly bodies = BODY_BONES.length;

  constructor(
    parts: SkeletonParts,
    private readonly count: number,
  ) {
    this.meshes = parts.levels.flatMap((geometries) =>
      geometries.map((geometry) => {
        const mesh = new THREE.InstancedMesh(geometry, parts.material, count);
        for (let i = 0; i < count; i++) mesh.setColorAt(i, UNPICKED_TINT);
        mesh.castShadow = true;
        mesh.receiveShadow = true;
        mesh.frustumCulled = false;
        mesh.count = 0;
        mesh.visible = false;
        return mesh;
      }),
    );
    this.poses = new Float32Array(count * this.bodies * 16);
    this.shown = new Array<boolean>(count).fill(false);
    this.levelOf = new Int8Array(count).fill(-1);
    this.skeletonAt = LEVELS.map(() => new Int32Array(count));
    this.drawn = LEVELS.map(() => 0);
  }

  /**
   * Poses skeleton `index` in a pose frame (BODY_BONES order, 7 floats a body) with its seat at
   * (dx, 0, dz); `shown` false leaves it out of the picture. Drawn at the next `prepare`.
   * Whether anything of it changed.
   */
  setPose(index: number, frame: ArrayLike<number>, dx: number, dz: number, shown: boolean): boolean {
    let changed = this.shown[index] !== shown;
    this.shown[index] = shown;
    for (let k = 0; k < this.bodies; k++) {
      const o = k * POSE_FLOATS;
      _position.set(frame[o]! + dx, frame[o + 1]!, frame[o + 2]! + dz);
      _quaternion.set(frame[o + 3]!, frame[o + 4]!, frame[o + 5]!, frame[o + 6]!);
      _matrix.compose(_position, _quaternion, _scale);
      // Only a pose that moves is drawn again (StandupView.render draws on change).
      const at = (index * this.bodies + k) * 16;
      const e = _matrix.elements;
      for (let i = 0; i < 16; i++) {
        if (this.poses[at + i] !== Math.fround(e[i]!)) {
          this.poses.set(e, at);
          changed = true;
          break;
        }
      }
    }
    if (changed) this.dirty = true;
    return changed;
  }

  /** Tints skeleton `index` (0-based); null: none. */
  setHighlight(index: number | null): void {
    this.highlighted = index;
    this.dirty = true;
  }

  /**
   * Before a render: every shown skeleton to the level its size on the screen calls for (its
   * standing height at its distance from `camera`, on a canvas `heightPixels` tall), and the
   * instances written when a pose, the highlight or a level changed. Whether they were.
   */
  prepare(camera: THREE.PerspectiveCamera, heightPixels: number): boolean {
    // A standing skeleton's height on the canvas (px) at a distance of 1 m; at d metres, this over d.
    const pixelsAtOne = (heightPixels * STANDING_HEIGHT * camera.zoom) / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
    let changed = this.dirty;
    for (let i = 0; i < this.count; i++) {
      let level = -1;
      if (this.shown[i]) {
        // The root body's place on the ground, lifted to a skeleton's middle.
        const pixels = pixelsAtOne / this.bodyPosition(i, 0, _middle).setY(MIDDLE_HEIGHT).distanceTo(camera.position);
        level = 0;
        while (pixels < LEVELS[level]!.fromPixels) level++;
      }
      if (level !== this.levelOf[i]) {
        this.levelOf[i] = level;
        changed = true;
      }
    }
    if (!changed) return false;
    this.dirty = false;
    this.drawn.fill(0);
    for (let i = 0; i < this.count; i++) {
      const level = this.levelOf[i]!;
      if (level < 0) continue;
      const slot = this.drawn[level]!++;
      this.skeletonAt[level]![slot] = i;
      const tint = i === this.highlighted ? PICKED_TINT : UNPICKED_TINT;
      for (let k = 0; k < this.bodies; k++) {
        const mesh = this.meshes[level * this.bodies + k]!;
        // Element by element: a subarray view a body would allocate 1,600 objects a frame at 100.
        const to = mesh.instanceMatrix.array;
        const from = (i * this.bodies + k) * 16;
        for (let e = 0; e < 16; e++) to[slot * 16 + e] = this.poses[from + e]!;
        mesh.setColorAt(slot, tint);
      }
    }
    for (const [m, mesh] of this.meshes.entries()) {
      const n = this.drawn[Math.floor(m / this.bodies)]!;
      mesh.count = n;
      mesh.visible = n > 0;
      mesh.instanceMatrix.needsUpdate = true;
      mesh.instanceColor!.needsUpdate = true;
      // The raycast tests a bounding sphere of the instances first, computed when it is missing.
      mesh.boundingSphere = null;
      mesh.boundingBox = null;
    }
    return true;
  }

  /** Where body `k` (BODY_BONES order) of skeleton `index` was last posed (its frame's origin, world m). */
  bodyPosition(index: number, k: number, target: THREE.Vector3): THREE.Vector3 {
    const at = (index * this.bodies + k) * 16;
    return target.set(this.poses[at + 12]!, this.poses[at + 13]!, this.poses[at + 14]!);
  }

  /** How many skeletons each level drew at the last `prepare` (finest first), for automation. */
  drawnPerLevel(): number[] {
    return [...this.drawn];
  }

  /** The skeleton (0-based) the ray hits first, or null (as drawn at the last `prepare`). */
  pick(ray: THREE.Raycaster): number | null {
    const hit = ray.intersectObjects(this.meshes.filter((m) => m.visible) as THREE.InstancedMesh[], false)[0];
    if (hit?.instanceId === undefined) return null;
    const level = Math.floor(this.meshes.indexOf(hit.object as THREE.InstancedMesh) / this.bodies);
    return this.skeletonAt[level]![hit.instanceId] ?? null;
  }

  /** Frees the instance buffers (the shared geometries and material stay). */
  dispose(): void {
    for (const mesh of this.meshes) mesh.dispose();
  }
}
