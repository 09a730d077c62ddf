/**
 * The paper's skeletal model (section 2, Table 1, Fig. 2) as data.
 *
 * Coordinates are metres in the skeleton's own frame: y up, the skeleton faces +z, its left
 * side is +x, and the origin is on the ground under the pelvis of the standing reference pose.
 * Every rigid body has the identity rotation in the standing reference pose, and every joint's
 * two local frames coincide there, so a joint angle of 0 on every axis means "standing".
 *
 * Joint angle signs (right-hand rule about the world axes of the reference pose):
 * - x (lateral axis): positive tips a bone that points up forward (spine and neck flexion) and a
 *   bone that points down backward (knee flexion); hip and shoulder flexion are negative,
 *   elbow flexion is negative, ankle plantar flexion (toes down) is positive.
 * - y (vertical axis): twist.
 * - z (forward axis): positive moves a downward-pointing bone towards +x, i.e. abduction on the
 *   left side and adduction on the right side.
 */
import type { Quat, Vec3 } from './math';
import { add, quatFromJointAngles, quatMultiply, rotateVector, sub } from './math';

/** Bone names exactly as Table 1 writes them, in Table 1 order (index = position + 1). */
export const BONE_NAMES = [
  'Spine1',
  'Spine2',
  'Spine3',
  'L-Clavicle',
  'L-UpperArm',
  'L-LowerArm',
  'L-Hand',
  'L-Hip',
  'L-UpperLeg',
  'L-LowerLeg',
  'L-Foot',
  'R-Clavicle',
  'R-UpperArm',
  'R-LowerArm',
  'R-Hand',
  'R-Hip',
  'R-UpperLeg',
  'R-LowerLeg',
  'R-Foot',
  'Head',
] as const;
export type BoneName = (typeof BONE_NAMES)[number];

/** Joint names as Table 1 writes them. "Spine1" is the root's free joint to the world. */
export const JOINT_NAMES = [
  'Spine1',
  'Spine2',
  'Spine3',
  'Neck',
  'L-Shoulder',
  'L-Elbow',
  'L-Wrist',
  'L-Hip',
  'L-Knee',
  'L-Ankle',
  'R-Shoulder',
  'R-Elbow',
  'R-Wrist',
  'R-Hip',
  'R-Knee',
  'R-Ankle',
] as const;
export type JointName = (typeof JOINT_NAMES)[number];

export type BoneShape =
  | { readonly kind: 'capsule'; readonly radius: number; readonly from: Vec3; readonly to: Vec3 }
  | { readonly kind: 'box'; readonly center: Vec3; readonly halfExtents: Vec3 }
  | { readonly kind: 'sphere'; readonly center: Vec3; readonly radius: number };

export interface BoneDef {
  /** 1-based index of Table 1 (the paper's j in b_j). */
  readonly index: number;
  readonly name: BoneName;
  readonly parent: BoneName | null;
  /** Joint point with the parent in the standing reference pose (m). */
  readonly head: Vec3;
  /** End point towards the children (m). */
  readonly tail: Vec3;
  /** Point reported as "the bone's position": fitness, exports and `final.bones` use it (m). */
  readonly center: Vec3;
  /** kg */
  readonly mass: number;
  readonly shape: BoneShape;
  /**
   * The rigid body that carries the bone. Clavicles and hip bones are rigidly attached to the
   * chest and pelvis in the human body; simulated as light bodies on fixed joints they sag
   * (README, "Why the model is built this way"), so they are extra colliders on the Spine3 and
   * Spine1 bodies instead.
   */
  readonly body: BoneName;
  /**
   * Extra rotational inertia (kg m², on each principal axis) of the body, as physics engines'
   * "armature": a light body pressed between the ground and a heavy one (a foot under the whole
   * body) converges poorly in an iterative solver and lets the feet creep (README "Solver").
   */
  readonly armature?: number;
}

export type JointKind = 'free' | 'ball' | 'hinge';

/** [min, max] in radians, one pair per joint axis x, y, z. */
export type AxisLimits = readonly [readonly [number, number], readonly [number, number], readonly [number, number]];

/** Maximal voluntary torques (N m) of one joint axis: [towards negative angles, towards positive angles]. */
export type AxisStrength = readonly [number, number];

export interface JointDef {
  readonly name: JointName;
  readonly kind: JointKind;
  /** Bone whose body the joint moves (the child side). */
  readonly child: BoneName;
  /** Body the joint hangs from; null for the root. */
  readonly parentBody: BoneName | null;
  /** Joint centre in the standing reference pose (m). */
  readonly anchor: Vec3;
  /** Anatomical range of motion per axis (rad); a hinge uses the x entry only. */
  readonly limits: AxisLimits;
  /**
   * Maximal voluntary torque per axis x, y, z and direction (N m), from {@link JOINT_STRENGTH}:
   * the muscles' torque caps, different for flexion and extension (and so on) as in people.
   */
  readonly strength: readonly [AxisStrength, AxisStrength, AxisStrength];
  /** Passive resistance of the relaxed joint (N m): what is left when the muscles let go. */
  readonly passiveFriction: number;
  /** Stiffness of the muscle tone that drives the joint towards a target pose (N m/rad). */
  readonly toneStiffness: number;
}

/**
 * Maximal voluntary joint torques of an adult man of about 72 kg (N m), rounded: isometric peak
 * values near mid-range. Knee: Šarabon, Kozinc & Perman (2021), "Establishing reference values
 * for isometric knee extension and flexion strength", Front. Physiol. 12:767941 (adult men,
 * mid-range: extension 2.92-3.45, flexion 1.15-1.62 N m/kg). Hip, ankle: Anderson, Madigan &
 * Nussbaum (2007), "Maximum voluntary joint torque as a function of joint angle and angular
 * velocity", J. Biomech. 40:3105-3113. Hip abduction and adduction: Cahalan et al. (1989),
 * Clin. Orthop. 246:136-145. Shoulder (extension 5:4 over flexion, adduction 2:1 over abduction,
 * internal 3:2 over external rotation): Ivey et al. (1985), Arch. Phys. Med. Rehabil. 66:384-386.
 * Elbow, trunk: Chaffin, Andersson & Martin, Occupational Biomechanics (4th ed., 2006), static
 * strength tables. Neck: Vasavada, Li & Delp (2001), Spine 26:1904-1909. Wrist and ankle
 * inversion/eversion: small values of the same sources' order. Two joints carry the trunk
 * (Spine2 at the waist, Spine3 at the chest); each gets the whole trunk's strength.
 */
export const JOINT_STRENGTH = {
  trunk: { flexion: 180, extension: 250, lateralBending: 160, twist: 60 },
  neck: { flexion: 30, extension: 45, lateralBending: 35, twist: 20 },
  shoulder: { flexion: 90, extension: 110, abduction: 65, adduction: 130, internalRotation: 50, externalRotation: 35 },
  elbow: { flexion: 75, extension: 50 },
  wrist: { flexion: 12, extension: 8, deviation: 10, twist: 8 },
  hip: { flexion: 150, extension: 250, abduction: 130, adduction: 140, internalRotation: 60, externalRotation: 70 },
  knee: { flexion: 100, extension: 230 },
  ankle: { dorsiflexion: 45, plantarflexion: 150, inversion: 40, eversion: 30, twist: 20 },
} as const;

/**
 * Passive resistance of relaxed joints (N m): a few N m in mid-range (Riener & Edrich (1999),
 * "Identification of passive elastic joint moments in the lower extremities", J. Biomech.
 * 32:539-544); the end of the range is the joint limit's job.
 */
export const PASSIVE_FRICTION = { trunk: 8, neck: 2, shoulder: 2, elbow: 1, wrist: 0.5, hip: 4, knee: 3, ankle: 2 } as const;

const SIDE_X = { L: 1, R: -1 } as const;
type Side = keyof typeof SIDE_X;

function mirror(v: Vec3, side: Side): Vec3 {
  return [v[0] * SIDE_X[side], v[1], v[2]];
}

function capsule(from: Vec3, to: Vec3, radius: number): BoneShape {
  return { kind: 'capsule', from, to, radius };
}

function midpoint(a: Vec3, b: Vec3): Vec3 {
  return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
}

/** Standing reference pose landmarks (m), left side; the right side mirrors x. */
const LANDMARK = {
  pelvisBase: [0, 0.95, 0] as Vec3,
  waist: [0, 1.08, 0] as Vec3,
  chestBase: [0, 1.22, 0] as Vec3,
  neckBase: [0, 1.46, 0] as Vec3,
  headTop: [0, 1.75, 0] as Vec3,
  headCenter: [0, 1.635, 0.01] as Vec3,
  clavicleInner: [0.03, 1.43, 0] as Vec3,
  shoulder: [0.2, 1.42, 0] as Vec3,
  elbow: [0.2, 1.12, 0] as Vec3,
  wrist: [0.2, 0.86, 0] as Vec3,
  fingertip: [0.2, 0.68, 0] as Vec3,
  hipBoneInner: [0.02, 0.97, 0] as Vec3,
  hipJoint: [0.09, 0.91, 0] as Vec3,
  knee: [0.09, 0.5, 0] as Vec3,
  /** Ankle 8 cm above the sole and 7 cm ahead of the heel (README, "Skeleton"). */
  ankle: [0.09, 0.08, 0] as Vec3,
  toe: [0.09, 0.0, 0.18] as Vec3,
};

/** Foot: 25 cm long, 10 cm wide, 6 cm high, heel 7 cm behind the ankle. */
export const FOOT_SIZE = { length: 0.25, width: 0.1, height: 0.06, heelBehindAnkle: 0.07 } as const;

function footCenter(side: Side): Vec3 {
  const a = mirror(LANDMARK.ankle, side);
  return [a[0], FOOT_SIZE.height / 2, a[2] - FOOT_SIZE.heelBehindAnkle + FOOT_SIZE.length / 2];
}

function limbBones(side: Side): BoneDef[] {
  const p = (v: Vec3) => mirror(v, side);
  const n = (suffix: string) => `${side}-${suffix}` as BoneName;
  const offset = side === 'L' ? 0 : 8;
  const armOffset = side === 'L' ? 0 : 8;
  const foot = footCenter(side);
  return [
    {
      index: 4 + armOffset,
      name: n('Clavicle'),
      parent: 'Spine3',
      head: p(LANDMARK.clavicleInner),
      tail: p(LANDMARK.shoulder),
      center: midpoint(p(LANDMARK.clavicleInner), p(LANDMARK.shoulder)),
      mass: 0.6,
      shape: capsule(p(LANDMARK.clavicleInner), p([0.17, 1.43, 0]), 0.03),
      body: 'Spine3',
    },
    {
      index: 5 + armOffset,
      name: n('UpperArm'),
      parent: n('Clavicle'),
      head: p(LANDMARK.shoulder),
      tail: p(LANDMARK.elbow),
      center: midpoint(p(LANDMARK.shoulder), p(LANDMARK.elbow)),
      mass: 2.0,
      shape: capsule(p([0.2, 1.39, 0]), p([0.2, 1.14, 0]), 0.045),
      body: n('UpperArm'),
    },
    {
      index: 6 + armOffset,
      name: n('LowerArm'),
      parent: n('UpperArm'),
      head: p(LANDMARK.elbow),
      tail: p(LANDMARK.wrist),
      center: midpoint(p(LANDMARK.elbow), p(LANDMARK.wrist)),
      mass: 1.2,
      shape: capsule(p([0.2, 1.1, 0]), p([0.2, 0.88, 0]), 0.04),
      body: n('LowerArm'),
    },
    {
      index: 7 + armOffset,
      name: n('Hand'),
      parent: n('LowerArm'),
      head: p(LANDMARK.wrist),
      tail: p(LANDMARK.fingertip),
      center: midpoint(p(LANDMARK.wrist), p(LANDMARK.fingertip)),
      mass: 0.45,
      armature: 0.01,
      shape: { kind: 'box', center: p([0.2, 0.77, 0]), halfExtents: [0.015, 0.09, 0.045] },
      body: n('Hand'),
    },
    {
      index: 8 + offset,
      name: n('Hip'),
      parent: 'Spine1',
      head: p(LANDMARK.hipBoneInner),
      tail: p(LANDMARK.hipJoint),
      center: midpoint(p(LANDMARK.hipBoneInner), p(LANDMARK.hipJoint)),
      mass: 1.0,
      shape: capsule(p([0.03, 0.97, 0]), p([0.1, 0.95, 0]), 0.05),
      body: 'Spine1',
    },
    {
      index: 9 + offset,
      name: n('UpperLeg'),
      parent: n('Hip'),
      head: p(LANDMARK.hipJoint),
      tail: p(LANDMARK.knee),
      center: midpoint(p(LANDMARK.hipJoint), p(LANDMARK.knee)),
      mass: 7.0,
      shape: capsule(p([0.09, 0.86, 0]), p([0.09, 0.54, 0]), 0.065),
      body: n('UpperLeg'),
    },
    {
      index: 10 + offset,
      name: n('LowerLeg'),
      parent: n('UpperLeg'),
      head: p(LANDMARK.knee),
      tail: p(LANDMARK.ankle),
      center: midpoint(p(LANDMARK.knee), p(LANDMARK.ankle)),
      mass: 2.1,
      shape: capsule(p([0.09, 0.46, 0]), p([0.09, 0.15, 0]), 0.05),
      body: n('LowerLeg'),
    },
    {
      index: 11 + offset,
      name: n('Foot'),
      parent: n('LowerLeg'),
      head: p(LANDMARK.ankle),
      tail: p(LANDMARK.toe),
      center: foot,
      mass: 2.2,
      armature: 0.1,
      shape: {
        kind: 'box',
        center: foot,
        halfExtents: [FOOT_SIZE.width / 2, FOOT_SIZE.height / 2, FOOT_SIZE.length / 2],
      },
      body: n('Foot'),
    },
  ];
}

const TRUNK_BONES: BoneDef[] = [
  {
    index: 1,
    name: 'Spine1',
    parent: null,
    head: LANDMARK.pelvisBase,
    tail: LANDMARK.waist,
    center: midpoint(LANDMARK.pelvisBase, LANDMARK.waist),
    mass: 9.5,
    shape: { kind: 'box', center: [0, 0.99, -0.01], halfExtents: [0.14, 0.08, 0.09] },
    body: 'Spine1',
  },
  {
    index: 2,
    name: 'Spine2',
    parent: 'Spine1',
    head: LANDMARK.waist,
    tail: LANDMARK.chestBase,
    center: midpoint(LANDMARK.waist, LANDMARK.chestBase),
    mass: 10.5,
    shape: { kind: 'box', center: [0, 1.15, -0.01], halfExtents: [0.13, 0.065, 0.085] },
    body: 'Spine2',
  },
  {
    index: 3,
    name: 'Spine3',
    parent: 'Spine2',
    head: LANDMARK.chestBase,
    tail: LANDMARK.neckBase,
    center: midpoint(LANDMARK.chestBase, LANDMARK.neckBase),
    mass: 13.0,
    shape: { kind: 'box', center: [0, 1.335, -0.01], halfExtents: [0.16, 0.11, 0.1] },
    body: 'Spine3',
  },
];

const HEAD_BONE: BoneDef = {
  index: 20,
  name: 'Head',
  parent: 'Spine3',
  head: LANDMARK.neckBase,
  tail: LANDMARK.headTop,
  center: LANDMARK.headCenter,
  mass: 5.5,
  shape: { kind: 'sphere', center: LANDMARK.headCenter, radius: 0.11 },
  body: 'Head',
};

/** The 20 bones of Table 1, in Table 1 order. */
export const BONES: readonly BoneDef[] = [...TRUNK_BONES, ...limbBones('L'), ...limbBones('R'), HEAD_BONE].sort(
  (a, b) => a.index - b.index,
);

const BONE_BY_NAME = new Map<BoneName, BoneDef>(BONES.map((b) => [b.name, b]));

export function bone(name: BoneName): BoneDef {
  const found = BONE_BY_NAME.get(name);
  if (!found) throw new Error(`unknown bone ${name}`);
  return found;
}

/** Bones that own a rigid body (16: every bone but the clavicles and hip bones). */
export const BODY_BONES: readonly BoneName[] = BONES.filter((b) => b.body === b.name).map((b) => b.name);

export const TOTAL_MASS = BONES.reduce((sum, b) => sum + b.mass, 0);

/** Forward sequence φ(b): every bone below `name` in the Fig. 2 tree, `name` included. */
export function descendants(name: BoneName): BoneName[] {
  const out: BoneName[] = [name];
  for (let i = 0; i < out.length; i++) {
    for (const b of BONES) if (b.parent === out[i]) out.push(b.name);
  }
  return out;
}

/** Backward sequence ϕ(b): the bones from `name`'s parent up to the root Spine1. */
export function ancestors(name: BoneName): BoneName[] {
  const out: BoneName[] = [];
  let parent = bone(name).parent;
  while (parent) {
    out.push(parent);
    parent = bone(parent).parent;
  }
  return out;
}

/** Active bones A_B = [1..7] ∪ [12..15] (section 4): trunk and arms. */
export const ACTIVE_BONES: readonly BoneName[] = BONES.filter(
  (b) => (b.index >= 1 && b.index <= 7) || (b.index >= 12 && b.index <= 15),
).map((b) => b.name);

function limbJoints(side: Side): JointDef[] {
  const n = (s: string) => `${side}-${s}`;
  const p = (v: Vec3) => mirror(v, side);
  // z and y ranges (and strengths) are written for the left side; the right side mirrors them.
  const zr = (min: number, max: number): readonly [number, number] => (side === 'L' ? [min, max] : [-max, -min]);
  const zs = (negative: number, positive: number): AxisStrength => (side === 'L' ? [negative, positive] : [positive, negative]);
  const { shoulder, elbow, wrist, hip, knee, ankle } = JOINT_STRENGTH;
  return [
    {
      name: n('Shoulder') as JointName,
      kind: 'ball',
      child: n('UpperArm') as BoneName,
      parentBody: 'Spine3',
      anchor: p(LANDMARK.shoulder),
      limits: [[-2.8, 0.9], zr(-1.2, 1.2), zr(-0.3, 2.6)],
      // x < 0 flexes; on the left, y > 0 turns the arm outwards and z > 0 abducts.
      strength: [[shoulder.flexion, shoulder.extension], zs(shoulder.internalRotation, shoulder.externalRotation), zs(shoulder.adduction, shoulder.abduction)],
      passiveFriction: PASSIVE_FRICTION.shoulder,
      toneStiffness: 300,
    },
    {
      name: n('Elbow') as JointName,
      kind: 'hinge',
      child: n('LowerArm') as BoneName,
      parentBody: n('UpperArm') as BoneName,
      anchor: p(LANDMARK.elbow),
      limits: [[-2.5, 0], [0, 0], [0, 0]],
      strength: [[elbow.flexion, elbow.extension], [0, 0], [0, 0]],
      passiveFriction: PASSIVE_FRICTION.elbow,
      toneStiffness: 150,
    },
    {
      name: n('Wrist') as JointName,
      kind: 'ball',
      child: n('Hand') as BoneName,
      parentBody: n('LowerArm') as BoneName,
      anchor: p(LANDMARK.wrist),
      limits: [[-1.2, 1.2], zr(-0.15, 0.15), zr(-0.3, 0.5)],
      // The palm faces the thigh: x deviates the hand, z flexes (towards the palm) or extends it.
      strength: [[wrist.deviation, wrist.deviation], [wrist.twist, wrist.twist], zs(wrist.flexion, wrist.extension)],
      passiveFriction: PASSIVE_FRICTION.wrist,
      toneStiffness: 50,
    },
    {
      name: n('Hip') as JointName,
      kind: 'ball',
      child: n('UpperLeg') as BoneName,
      parentBody: 'Spine1',
      anchor: p(LANDMARK.hipJoint),
      limits: [[-2.45, 0.35], zr(-0.6, 0.6), zr(-0.4, 0.8)],
      // x < 0 flexes; on the left, y > 0 turns the leg outwards and z > 0 abducts.
      strength: [[hip.flexion, hip.extension], zs(hip.internalRotation, hip.externalRotation), zs(hip.adduction, hip.abduction)],
      passiveFriction: PASSIVE_FRICTION.hip,
      toneStiffness: 2500,
    },
    {
      name: n('Knee') as JointName,
      kind: 'hinge',
      child: n('LowerLeg') as BoneName,
      parentBody: n('UpperLeg') as BoneName,
      anchor: p(LANDMARK.knee),
      limits: [[0, 2.4], [0, 0], [0, 0]],
      strength: [[knee.extension, knee.flexion], [0, 0], [0, 0]],
      passiveFriction: PASSIVE_FRICTION.knee,
      toneStiffness: 2500,
    },
    {
      name: n('Ankle') as JointName,
      kind: 'ball',
      child: n('Foot') as BoneName,
      parentBody: n('LowerLeg') as BoneName,
      anchor: p(LANDMARK.ankle),
      limits: [[-0.55, 0.9], zr(-0.2, 0.2), zr(-0.35, 0.35)],
      // x > 0 plantar flexes; on the left, z > 0 turns the sole outwards (eversion).
      strength: [[ankle.dorsiflexion, ankle.plantarflexion], [ankle.twist, ankle.twist], zs(ankle.inversion, ankle.eversion)],
      passiveFriction: PASSIVE_FRICTION.ankle,
      toneStiffness: 1500,
    },
  ];
}

/** Strength of a trunk or neck joint: x > 0 flexes forward, y twists, z bends sideways. */
function spineStrength(s: { flexion: number; extension: number; lateralBending: number; twist: number }): JointDef['strength'] {
  return [
    [s.extension, s.flexion],
    [s.twist, s.twist],
    [s.lateralBending, s.lateralBending],
  ];
}

const TRUNK_JOINTS: JointDef[] = [
  {
    name: 'Spine1',
    kind: 'free',
    child: 'Spine1',
    parentBody: null,
    anchor: LANDMARK.pelvisBase,
    limits: [
      [-Math.PI, Math.PI],
      [-Math.PI, Math.PI],
      [-Math.PI, Math.PI],
    ],
    strength: [
      [0, 0],
      [0, 0],
      [0, 0],
    ],
    passiveFriction: 0,
    toneStiffness: 0,
  },
  {
    name: 'Spine2',
    kind: 'ball',
    child: 'Spine2',
    parentBody: 'Spine1',
    anchor: LANDMARK.waist,
    limits: [
      [-0.35, 0.7],
      [-0.35, 0.35],
      [-0.35, 0.35],
    ],
    strength: spineStrength(JOINT_STRENGTH.trunk),
    passiveFriction: PASSIVE_FRICTION.trunk,
    toneStiffness: 3000,
  },
  {
    name: 'Spine3',
    kind: 'ball',
    child: 'Spine3',
    parentBody: 'Spine2',
    anchor: LANDMARK.chestBase,
    limits: [
      [-0.3, 0.5],
      [-0.5, 0.5],
      [-0.3, 0.3],
    ],
    strength: spineStrength(JOINT_STRENGTH.trunk),
    passiveFriction: PASSIVE_FRICTION.trunk,
    toneStiffness: 3000,
  },
  {
    name: 'Neck',
    kind: 'ball',
    child: 'Head',
    parentBody: 'Spine3',
    anchor: LANDMARK.neckBase,
    limits: [
      [-0.8, 0.9],
      [-1.2, 1.2],
      [-0.6, 0.6],
    ],
    strength: spineStrength(JOINT_STRENGTH.neck),
    passiveFriction: PASSIVE_FRICTION.neck,
    toneStiffness: 500,
  },
];

/** The 16 joints of Table 1, in Table 1 order: the root's free joint and 15 articulated joints. */
export const JOINTS: readonly JointDef[] = [...TRUNK_JOINTS, ...limbJoints('L'), ...limbJoints('R')].sort(
  (a, b) => JOINT_NAMES.indexOf(a.name) - JOINT_NAMES.indexOf(b.name),
);

/** The 15 joints between bodies (all but the root's free joint). */
export const ARTICULATED_JOINTS: readonly JointDef[] = JOINTS.filter((j) => j.kind !== 'free');

/**
 * A pose as data: the root body's position and rotation and each articulated joint's angles
 * [x, y, z] in radians (see the sign conventions at the top of this file). Missing joints are 0.
 */
export interface PoseSpec {
  readonly rootRotation: Vec3;
  readonly joints: Partial<Record<JointName, Vec3>>;
}

export const STANDING_POSE: PoseSpec = { rootRotation: [0, 0, 0], joints: {} };

/**
 * The seated start pose: where the paper's stored lying-to-seated motion ends (section 3).
 * Seated on the floor, trunk leaning back 20°, knees drawn up (hips flexed 132°, knees 109°)
 * with the feet flat on the ground, forearms reaching forward towards the knees.
 */
export const SEATED_POSE: PoseSpec = {
  rootRotation: [-0.35, 0, 0],
  joints: {
    'Spine2': [0.05, 0, 0],
    'Spine3': [0.05, 0, 0],
    'Neck': [0.15, 0, 0],
    'L-Hip': [-2.3, 0, 0.05],
    'R-Hip': [-2.3, 0, -0.05],
    'L-Knee': [1.9, 0, 0],
    'R-Knee': [1.9, 0, 0],
    'L-Ankle': [0.75, 0, -0.03],
    'R-Ankle': [0.75, 0, 0.03],
    'L-Shoulder': [-0.6, 0, 0.25],
    'R-Shoulder': [-0.6, 0, -0.25],
    'L-Elbow': [-0.5, 0, 0],
    'R-Elbow': [-0.5, 0, 0],
  },
};

/**
 * The squat the get-up reflex tucks into before it rises (joint angles only; the physics finds
 * the body's placement): hips and knees flexed, ankles dorsiflexed, trunk bent forward, which
 * keeps the centre of mass over the feet.
 */
export const SQUAT_POSE: PoseSpec = {
  rootRotation: [0, 0, 0],
  joints: {
    'Spine2': [0.35, 0, 0],
    'Spine3': [0.35, 0, 0],
    'L-Hip': [-1.5, 0, 0],
    'R-Hip': [-1.5, 0, 0],
    'L-Knee': [1.6, 0, 0],
    'R-Knee': [1.6, 0, 0],
    'L-Ankle': [-0.5, 0, 0],
    'R-Ankle': [-0.5, 0, 0],
    'L-Shoulder': [-0.8, 0, 0],
    'R-Shoulder': [-0.8, 0, 0],
  },
};

/** World transform of one rigid body. */
export interface BodyPose {
  readonly position: Vec3;
  readonly rotation: Quat;
}

/** Body origin: the head point of the bone that owns the body, in the reference pose. */
export function bodyOrigin(name: BoneName): Vec3 {
  return bone(name).head;
}

const JOINT_BY_CHILD = new Map<BoneName, JointDef>(JOINTS.map((j) => [j.child, j]));

export function jointOfBody(name: BoneName): JointDef {
  const joint = JOINT_BY_CHILD.get(name);
  if (!joint) throw new Error(`no joint moves body ${name}`);
  return joint;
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

/** Lowest point (m) of all collision shapes for the given body transforms. */
export function lowestPoint(bodies: ReadonlyMap<BoneName, BodyPose>): number {
  let lowest = Infinity;
  for (const b of BONES) {
    const body = bodies.get(b.body)!;
    const origin = bodyOrigin(b.body);
    const s = b.shape;
    if (s.kind === 'capsule') {
      for (const p of [s.from, s.to]) lowest = Math.min(lowest, transformPoint(body, origin, p)[1] - s.radius);
    } else if (s.kind === 'sphere') {
      lowest = Math.min(lowest, transformPoint(body, origin, s.center)[1] - s.radius);
    } else {
      for (const corner of boxCorners(s.center, s.halfExtents)) {
        lowest = Math.min(lowest, transformPoint(body, origin, corner)[1]);
      }
    }
  }
  return lowest;
}

export function boxCorners(center: Vec3, half: Vec3): Vec3[] {
  const out: Vec3[] = [];
  for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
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
