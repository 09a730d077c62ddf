/**
 * Fitness Ψ = Ψ1 + Ψ2 + Ψ3 (section 3, Eqs. 2-4). Lower is better; 0 means standing.
 *
 * The three boxes are placed relative to the skeleton's seat: the point on the ground under the
 * centre of its two hip bones in the settled seated start pose. All lengths are metres.
 */
import type { Vec3 } from './math';
import { add, centroid } from './math';
import type { BoneName } from './bones';
import { BODY_BONES, bone } from './bones';
import { POSE_FLOATS } from './poses';
import { boneWorldPoint, localPoint, soleCorners } from './kinematics';
import type { BodyPose } from './poses';

/** An axis-aligned box as [min, max] corners (m). */
export interface Box {
  readonly min: Vec3;
  readonly max: Vec3;
}

export interface FitnessBoxes {
  /** B1: the area on the ground where both feet must be (a thin slab, see FEET_CONTACT_TOLERANCE). */
  readonly feet: Box;
  /** B2: the volume where the centre of the two hip bones must be. */
  readonly hips: Box;
  /** B3: the volume where the head centre must be. */
  readonly head: Box;
}

/**
 * B1 is a 2D area on the ground; a sole point counts as on it within this height (m) above or
 * below y = 0 (contact depth and the engine's contact margin). A foot lifted higher is in the air.
 */
export const FEET_CONTACT_TOLERANCE = 0.02;

/** Where the three boxes lie relative to a point on the ground (m): each box's centre and half extents. */
export interface BoxLayout {
  readonly feetCenter: Vec3;
  readonly feetHalf: Vec3;
  readonly hipsCenter: Vec3;
  readonly hipsHalf: Vec3;
  readonly headCenter: Vec3;
  readonly headHalf: Vec3;
}

/**
 * The paper's box layout (the floor-sit task's), relative to the seat (m). A skeleton that stands up from the seated pose rises
 * over its seat, its feet coming in under the hips; the seated feet rest about 0.55 m ahead of
 * the seat, inside B1 too. Heights: the hip centre of the standing pose is at 0.94 m and the
 * head centre at 1.635 m (bones.ts); B2 and B3 allow a bent-knee or leaning stance.
 */
export const BOX_LAYOUT: BoxLayout = {
  feetCenter: [0, 0, 0.2],
  feetHalf: [0.4, FEET_CONTACT_TOLERANCE, 0.45],
  hipsCenter: [0, 0.925, 0.2],
  hipsHalf: [0.25, 0.125, 0.4],
  headCenter: [0, 1.63, 0.2],
  headHalf: [0.3, 0.13, 0.45],
};

function boxAround(center: Vec3, half: Vec3): Box {
  return {
    min: [center[0] - half[0], center[1] - half[1], center[2] - half[2]],
    max: [center[0] + half[0], center[1] + half[1], center[2] + half[2]],
  };
}

/** The three boxes of `layout` for a skeleton whose seat is at `seat` (a point on the ground; the paper's layout by default). */
export function boxesForSeat(seat: Vec3, layout: BoxLayout = BOX_LAYOUT): FitnessBoxes {
  const ground: Vec3 = [seat[0], 0, seat[2]];
  return {
    feet: boxAround(add(ground, layout.feetCenter), layout.feetHalf),
    hips: boxAround(add(ground, layout.hipsCenter), layout.hipsHalf),
    head: boxAround(add(ground, layout.headCenter), layout.headHalf),
  };
}

/** Euclidean distance from a point to a box; 0 inside or on its faces. */
export function distanceToBox(p: Vec3, box: Box): number {
  return distanceToBoxXYZ(p[0], p[1], p[2], box);
}

/** {@link distanceToBox} of the point (x, y, z). */
function distanceToBoxXYZ(x: number, y: number, z: number, box: Box): number {
  const dx = gap(x, box.min[0], box.max[0]);
  const dy = gap(y, box.min[1], box.max[1]);
  const dz = gap(z, box.min[2], box.max[2]);
  // Summed from 0 in axis order, as the paper's Euclidean distance always was here.
  return Math.sqrt(0 + dx * dx + dy * dy + dz * dz);
}

/** How far a coordinate lies outside [min, max]; 0 inside. */
function gap(value: number, min: number, max: number): number {
  const below = min - value;
  const above = value - max;
  return below > 0 ? below : above > 0 ? above : 0;
}

/**
 * Directed Hausdorff distance Θ_H(A → B) from a point set to a box: the largest distance from a
 * point of A to its nearest point of B (Eq. 2 uses it from the foot points to B1).
 */
export function hausdorffToBox(points: readonly Vec3[], box: Box): number {
  let worst = 0;
  for (const p of points) worst = Math.max(worst, distanceToBox(p, box));
  return worst;
}

export interface FitnessTerms {
  /** Ψ1 (Eq. 2): feet points to B1. */
  readonly feet: number;
  /** Ψ2 (Eq. 3): hip-bone centroid to B2. */
  readonly hips: number;
  /** Ψ3 (Eq. 4): head centre to B3. */
  readonly head: number;
  /** Ψ = Ψ1 + Ψ2 + Ψ3. */
  readonly total: number;
}

/** The points fitness looks at, in world space. */
export interface FitnessPoints {
  /** The four sole corners of each foot (8 points). */
  readonly feet: readonly Vec3[];
  /** Centroid of the L-Hip and R-Hip bone centres. */
  readonly hipCenter: Vec3;
  readonly headCenter: Vec3;
}

export function fitnessPoints(bodies: ReadonlyMap<BoneName, BodyPose>): FitnessPoints {
  const feet: Vec3[] = [];
  for (const side of ['L', 'R'] as const) {
    for (const corner of soleCorners(side)) feet.push(boneWorldPoint(`${side}-Foot`, bodies, corner));
  }
  return {
    feet,
    hipCenter: centroid([boneWorldPoint('L-Hip', bodies), boneWorldPoint('R-Hip', bodies)]),
    headCenter: boneWorldPoint('Head', bodies),
  };
}

export function fitnessFromPoints(points: FitnessPoints, boxes: FitnessBoxes): FitnessTerms {
  const feet = hausdorffToBox(points.feet, boxes.feet);
  const hips = distanceToBox(points.hipCenter, boxes.hips);
  const head = distanceToBox(points.headCenter, boxes.head);
  return { feet, hips, head, total: feet + hips + head };
}

export function fitness(bodies: ReadonlyMap<BoneName, BodyPose>, boxes: FitnessBoxes): FitnessTerms {
  return fitnessFromPoints(fitnessPoints(bodies), boxes);
}

/**
 * A point carried by a body, for {@link frameFitness}: the body's index in BODY_BONES and the
 * point relative to the body's origin, in the reference pose (what transformPoint rotates).
 */
interface CarriedPoint {
  readonly body: number;
  readonly local: Vec3;
}

function carriedPoint(name: BoneName, point?: Vec3): CarriedPoint {
  const b = bone(name);
  return { body: BODY_BONES.indexOf(b.body), local: localPoint(b.body, point ?? b.center) };
}

/** The points of {@link fitnessPoints}, in the same order: 8 sole corners, the two hip bones, the head. */
const SOLE_POINTS: readonly CarriedPoint[] = (['L', 'R'] as const).flatMap((side) =>
  soleCorners(side).map((c) => carriedPoint(`${side}-Foot`, c)),
);
const HIP_POINTS: readonly CarriedPoint[] = [carriedPoint('L-Hip'), carriedPoint('R-Hip')];
const HEAD_POINT = carriedPoint('Head');

/** Fitness terms and the head centre (world frame, m) of one pose, as {@link frameFitness} writes them. */
export interface FrameFitness {
  feet: number;
  hips: number;
  head: number;
  total: number;
  readonly headCenter: [number, number, number];
}

export function createFrameFitness(): FrameFitness {
  return { feet: 0, hips: 0, head: 0, total: 0, headCenter: [0, 0, 0] };
}

/** Scratch for one world point (module level: {@link frameFitness} allocates nothing). */
const _point: [number, number, number] = [0, 0, 0];

/**
 * A carried point in world space, into `_point`: the arithmetic of transformPoint and
 * rotateVector, step for step, so the result is the same to the last bit.
 */
function worldPoint(frame: ArrayLike<number>, p: CarriedPoint): [number, number, number] {
  const o = p.body * POSE_FLOATS;
  const qx = frame[o + 3]!;
  const qy = frame[o + 4]!;
  const qz = frame[o + 5]!;
  const qw = frame[o + 6]!;
  const vx = p.local[0];
  const vy = p.local[1];
  const vz = p.local[2];
  const tx = 2 * (qy * vz - qz * vy);
  const ty = 2 * (qz * vx - qx * vz);
  const tz = 2 * (qx * vy - qy * vx);
  _point[0] = frame[o]! + (vx + qw * tx + (qy * tz - qz * ty));
  _point[1] = frame[o + 1]! + (vy + qw * ty + (qz * tx - qx * tz));
  _point[2] = frame[o + 2]! + (vz + qw * tz + (qx * ty - qy * tx));
  return _point;
}

/**
 * The fitness of one pose given as a packed frame (each body of BODY_BONES, 7 floats: see
 * frames.ts), written into `out`, with the head centre: the same numbers as
 * `fitness(bodies, boxes)` and `fitnessPoints(bodies).headCenter`, without allocating (the page
 * colours the boxes and places the balloons with it every frame).
 */
export function frameFitness(frame: ArrayLike<number>, boxes: FitnessBoxes, out: FrameFitness): FrameFitness {
  let feet = 0;
  // Indexed loops: an iterator would be an allocation per call.
  for (let k = 0; k < SOLE_POINTS.length; k++) {
    const w = worldPoint(frame, SOLE_POINTS[k]!);
    feet = Math.max(feet, distanceToBoxXYZ(w[0], w[1], w[2], boxes.feet));
  }
  // The centroid of the two hip bones, summed in centroid's order.
  let x = 0;
  let y = 0;
  let z = 0;
  for (let k = 0; k < HIP_POINTS.length; k++) {
    const w = worldPoint(frame, HIP_POINTS[k]!);
    x += w[0];
    y += w[1];
    z += w[2];
  }
  const n = HIP_POINTS.length;
  const hips = distanceToBoxXYZ(x / n, y / n, z / n, boxes.hips);
  const head = worldPoint(frame, HEAD_POINT);
  out.headCenter[0] = head[0];
  out.headCenter[1] = head[1];
  out.headCenter[2] = head[2];
  out.feet = feet;
  out.hips = hips;
  out.head = distanceToBoxXYZ(head[0], head[1], head[2], boxes.head);
  out.total = feet + hips + out.head;
  return out;
}

/**
 * Fitness given to a skeleton whose simulation never came to rest within the time cap or whose
 * state turned non-finite (m). Larger than any Ψ a resting skeleton can reach near its boxes.
 */
export const WORST_FITNESS = 1000;
