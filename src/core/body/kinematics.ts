/**
 * Kinematics of the skeleton: body transforms of a pose (forward kinematics), world points of
 * bones and shapes, the sole corners (Ψ1's points) and a pose resting on the ground.
 */
import type { Vec3 } from './math';
import { add, quatFromJointAngles, quatMultiply, rotateVector, sub } from './math';
import type { BoneName, Side } from './bones';
import { BODY_BONES, BONES, bone } from './bones';
import { jointOfBody } from './joints';
import type { BodyPose, PoseSpec } from './poses';

/** Body origin: the head point of the bone that owns the body, in the reference pose. */
export function bodyOrigin(name: BoneName): Vec3 {
  return bone(name).head;
}

/** A point of the reference pose (m) in the frame of body `name` (from its origin, unrotated: the reference pose is the bodies' frame). */
export function localPoint(name: BoneName, referencePoint: Vec3): Vec3 {
  return sub(referencePoint, bodyOrigin(name));
}

/**
 * Forward kinematics: body transforms for a pose, with the root body's origin placed at
 * `rootPosition` (m). Bodies come in BODY_BONES order.
 */
export function poseBodies(pose: PoseSpec, rootPosition: Vec3): Map<BoneName, BodyPose> {
  const out = new Map<BoneName, BodyPose>();
  out.set('Spine1', { position: rootPosition, rotation: quatFromJointAngles(pose.rootRotation) });
  for (const name of BODY_BONES) {
    if (name === 'Spine1') continue;
    const joint = jointOfBody(name);
    const parent = out.get(joint.parentBody!);
    if (!parent) throw new Error(`body ${name} listed before its parent`);
    const local = quatFromJointAngles(pose.joints[joint.name] ?? [0, 0, 0]);
    const rotation = quatMultiply(parent.rotation, local);
    // The joint anchor is fixed in both bodies; the child's origin follows from it.
    const anchorWorld = transformPoint(parent, bodyOrigin(joint.parentBody!), joint.anchor);
    const originFromAnchor = sub(bodyOrigin(name), joint.anchor);
    out.set(name, { position: add(anchorWorld, rotateVector(rotation, originFromAnchor)), rotation });
  }
  return out;
}

/** Maps a reference-pose point carried by a body (origin `origin`) to world space. */
export function transformPoint(body: BodyPose, origin: Vec3, referencePoint: Vec3): Vec3 {
  return add(body.position, rotateVector(body.rotation, sub(referencePoint, origin)));
}

/** World position of a bone's reported point given its body's transform. */
export function boneWorldPoint(name: BoneName, bodies: ReadonlyMap<BoneName, BodyPose>, point?: Vec3): Vec3 {
  const b = bone(name);
  const body = bodies.get(b.body);
  if (!body) throw new Error(`missing body ${b.body}`);
  return transformPoint(body, bodyOrigin(b.body), point ?? b.center);
}

/**
 * The points of every collision shape that can be its lowest or highest (reference-pose
 * coordinates, m) with the radius the surface lies beyond them: a capsule's two end centres
 * and a sphere's centre with their radius, a box's eight corners with 0. The one list both the
 * core (lowestPoint) and the physics' state buffers use.
 */
export interface ShapePoint {
  /** The bone whose body carries the shape. */
  readonly body: BoneName;
  readonly point: Vec3;
  readonly radius: number;
}

export const SHAPE_POINTS: readonly ShapePoint[] = BONES.flatMap((b): ShapePoint[] => {
  const s = b.shape;
  if (s.kind === 'capsule') return [s.from, s.to].map((point) => ({ body: b.body, point, radius: s.radius }));
  if (s.kind === 'sphere') return [{ body: b.body, point: s.center, radius: s.radius }];
  return boxCorners(s.center, s.halfExtents).map((point) => ({ body: b.body, point, radius: 0 }));
});

/** Lowest point (m) of all collision shapes for the given body transforms. */
export function lowestPoint(bodies: ReadonlyMap<BoneName, BodyPose>): number {
  let lowest = Infinity;
  for (const { body, point, radius } of SHAPE_POINTS) {
    lowest = Math.min(lowest, transformPoint(bodies.get(body)!, bodyOrigin(body), point)[1] - radius);
  }
  return lowest;
}

export function boxCorners(center: Vec3, half: Vec3): Vec3[] {
  const out: Vec3[] = [];
  for (const sx of [-1, 1])
    for (const sy of [-1, 1])
      for (const sz of [-1, 1]) {
        out.push([center[0] + sx * half[0], center[1] + sy * half[1], center[2] + sz * half[2]]);
      }
  return out;
}

/** The four sole corners of a foot in reference-pose coordinates (Ψ1's point set, Eq. 2). */
export function soleCorners(side: Side): Vec3[] {
  const s = bone(`${side}-Foot` as BoneName).shape;
  if (s.kind !== 'box') throw new Error('foot must be a box');
  return boxCorners(s.center, s.halfExtents).filter((c) => c[1] < s.center[1]);
}

/** Body transforms of a pose resting on the ground: lowest point lifted to `clearance` (m). */
export function poseOnGround(pose: PoseSpec, clearance = 0.002): Map<BoneName, BodyPose> {
  const trial = poseBodies(pose, bodyOrigin('Spine1'));
  const lift = clearance - lowestPoint(trial);
  return poseBodies(pose, add(bodyOrigin('Spine1'), [0, lift, 0]));
}
