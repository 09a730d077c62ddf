/**
 * How alike two postures and two motions are: the measure of motion diversity (docs/model.md,
 * "Motion genes"). A posture is the positions of the trunk's, head's and legs' joints relative
 * to the pelvis, in the pelvis's heading frame (its forward axis on the ground plane); the arms
 * are left out, so that swinging arms alone do not make two motions differ.
 */
import type { Vec3 } from './math';
import { rotateVector, sub } from './math';
import type { BoneName } from './bones';
import { bone } from './bones';
import { JOINTS } from './joints';
import type { BodyPose, PoseSpec } from './poses';
import { SEATED_POSE } from './poses';
import { bodyOrigin, poseOnGround, transformPoint } from './kinematics';
import type { KeyPoseName, MotionPlan } from './motion';

/** The joints a posture is made of: every joint of the trunk, neck and legs (not the root's free joint). */
export const POSTURE_JOINTS = JOINTS.filter((j) => j.kind !== 'free' && !/Shoulder|Elbow|Wrist/.test(j.name));

/** A posture: POSTURE_JOINTS' anchors then the head's centre, [x, y, z] each, m, flattened. */
export type Posture = readonly number[];

/** The posture of a pose (see the module's comment). */
export function postureOf(bodies: ReadonlyMap<BoneName, BodyPose>): Posture {
  const pelvis = bodies.get('Spine1')!;
  // Heading: the pelvis's forward axis (+z of its frame) on the ground plane.
  const forward = rotateVector(pelvis.rotation, [0, 0, 1]);
  const len = Math.hypot(forward[0], forward[2]) || 1;
  const fx = forward[0] / len;
  const fz = forward[2] / len;
  const out: number[] = [];
  const push = (world: Vec3) => {
    const d = sub(world, pelvis.position);
    // Into the heading frame: x to the left (up × forward), y up, z forward.
    out.push(d[0] * fz - d[2] * fx, d[1], d[0] * fx + d[2] * fz);
  };
  for (const j of POSTURE_JOINTS) push(transformPoint(bodies.get(j.parentBody!)!, bodyOrigin(j.parentBody!), j.anchor));
  push(transformPoint(bodies.get('Head')!, bodyOrigin('Head'), bone('Head').center));
  return out;
}

/** RMS distance (m) over the points of two postures. */
export function postureDistance(a: Posture, b: Posture): number {
  if (a.length !== b.length) throw new Error(`postures of ${a.length} and ${b.length} numbers`);
  let sum = 0;
  for (let i = 0; i < a.length; i++) sum += (a[i]! - b[i]!) ** 2;
  return Math.sqrt(sum / (a.length / 3));
}

/** RMS distance (m) over every point of every frame of two equally sampled motions (postures per frame). */
export function motionDistance(a: readonly Posture[], b: readonly Posture[]): number {
  const frames = Math.min(a.length, b.length);
  if (frames === 0) return NaN;
  let sum = 0;
  for (let f = 0; f < frames; f++) sum += postureDistance(a[f]!, b[f]!) ** 2;
  return Math.sqrt(sum / frames);
}

/**
 * The key poses of a motion plan as poses (what the page draws): the gather on the start's tilt
 * (its root rotation, the paper's seated start's by default), the crouch with its pelvis tilted
 * forward by its gene, the stance upright. Joints the key pose leaves out stand at 0.
 */
export function keyPoseSpecs(plan: MotionPlan, startTilt: Vec3 = SEATED_POSE.rootRotation): Record<KeyPoseName, PoseSpec> {
  return {
    gather: { rootRotation: startTilt, joints: plan.poses.gather },
    crouch: { rootRotation: [plan.crouchPelvisTilt, 0, 0], joints: plan.poses.crouch },
    stance: { rootRotation: [0, 0, 0], joints: plan.poses.stance },
  };
}

/** One bone of a stick figure: world points (m) and which side of the body it is on. */
export interface FigureSegment {
  readonly from: Vec3;
  readonly to: Vec3;
  readonly side: 'L' | 'R' | null;
  /** The body the segment belongs to (the head's ends at the head's centre). */
  readonly body: BoneName;
}

/**
 * A stick figure of a pose: one segment per bone from its joint to the next joint down the
 * skeleton (to its own reported point at a head, hand or foot), world frame, m, resting on the
 * ground.
 */
export function stickFigure(pose: PoseSpec): FigureSegment[] {
  const bodies = poseOnGround(pose);
  const anchorOf = (jointIndex: number) => {
    const j = JOINTS[jointIndex]!;
    return transformPoint(bodies.get(j.child)!, bodyOrigin(j.child), j.anchor);
  };
  const sideOf = (name: string) => (name.startsWith('L-') ? 'L' : name.startsWith('R-') ? 'R' : null);
  const segments: FigureSegment[] = [];
  JOINTS.forEach((joint, i) => {
    const from = anchorOf(i);
    const children = JOINTS.flatMap((c, k) => (c.parentBody === joint.child && k !== i ? [k] : []));
    for (const k of children) segments.push({ from, to: anchorOf(k), side: sideOf(JOINTS[k]!.name), body: joint.child });
    if (!children.length) {
      const to = transformPoint(bodies.get(joint.child)!, bodyOrigin(joint.child), bone(joint.child).center);
      segments.push({ from, to, side: sideOf(joint.name), body: joint.child });
    }
  });
  return segments;
}
