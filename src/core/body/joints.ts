/**
 * The joints of Table 1: the root's free joint and 15 articulated joints, each with its kind,
 * anatomical range, strength and tone.
 *
 * Every joint's two local frames coincide in the standing reference pose, so a joint angle of 0
 * on every axis means "standing". Joint angle signs (right-hand rule about the world axes of the
 * reference pose):
 * - x (lateral axis): positive tips a bone that points up forward (spine and neck flexion) and a
 *   bone that points down backward (knee flexion); hip and shoulder flexion are negative,
 *   elbow flexion is negative, ankle plantar flexion (toes down) is positive.
 * - y (vertical axis): twist.
 * - z (forward axis): positive moves a downward-pointing bone towards +x, i.e. abduction on the
 *   left side and adduction on the right side.
 */
import type { Quat, Vec3 } from './math';
import { jointAxisAngles, quatConjugate, quatFromJointAngles, quatMultiply, rotateVector } from './math';
import type { BoneName, Side } from './bones';
import { LANDMARK, mirror } from './bones';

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
  /**
   * Where the engine measures the joint from (per-axis angles, rad, as quatFromJointAngles takes
   * them), when not the zero pose: the middle of its range. The engine's per-axis limits fail
   * near half a turn from where they are measured (docs/model.md, "Joint limits near half a
   * turn"), and the shoulder's range reaches there from the hanging arm. Its limits and its
   * muscles' targets are then read in that frame (engineLimits, toJointFrame).
   */
  readonly frame?: Vec3;
}

/** The rotation of a joint's frame (its `frame`'s), or null for the zero pose. */
export function jointFrameRotation(def: JointDef): Quat | null {
  return def.frame ? quatFromJointAngles(def.frame) : null;
}

/**
 * The joint's range of motion as the engine enforces it, per axis in the joint's frame: its
 * limits shifted by the frame's angles (the same box about the middle of the range).
 */
export function engineLimits(def: JointDef): AxisLimits {
  const f = def.frame ?? [0, 0, 0];
  return [
    [def.limits[0][0] - f[0], def.limits[0][1] - f[0]],
    [def.limits[1][0] - f[1], def.limits[1][1] - f[1]],
    [def.limits[2][0] - f[2], def.limits[2][1] - f[2]],
  ];
}

/**
 * The joint's strength per axis of its frame (N m, [negative, positive] turn): a frame's axis is
 * a mix of the anatomical ones (its direction cosines c_j with them), and its cap each way is
 * Σ c_j² times the anatomical axis's cap the same way round (the positive turn about the frame's
 * axis is a positive turn about axis j where c_j > 0, a negative one where c_j < 0). The zero
 * pose's frame gives the joint's own strength.
 */
export function engineStrength(def: JointDef): readonly [AxisStrength, AxisStrength, AxisStrength] {
  const frame = jointFrameRotation(def);
  if (!frame) return def.strength;
  const unit: readonly Vec3[] = [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
  ];
  const mixed = (i: number): AxisStrength => {
    const axis = rotateVector(frame, unit[i]!);
    let negative = 0;
    let positive = 0;
    for (let j = 0; j < 3; j++) {
      const c = axis[j]!;
      const [jNegative, jPositive] = def.strength[j]!;
      negative += c * c * (c >= 0 ? jNegative : jPositive);
      positive += c * c * (c >= 0 ? jPositive : jNegative);
    }
    return [negative, positive];
  };
  return [mixed(0), mixed(1), mixed(2)];
}

/**
 * Per-axis targets given as the zero pose's per-axis angles (the rotation whose imaginary parts
 * are their half-angle sines, what the engine's motors drive to), read in the frame `frame`:
 * the same rotation, measured from the frame.
 */
export function toJointFrame(frame: Quat, angles: Vec3): Vec3 {
  const s = angles.map((a) => Math.sin(a / 2));
  const w = Math.sqrt(Math.max(0, 1 - s[0]! * s[0]! - s[1]! * s[1]! - s[2]! * s[2]!));
  const n = Math.hypot(s[0]!, s[1]!, s[2]!, w);
  return jointAxisAngles(quatMultiply(quatConjugate(frame), [s[0]! / n, s[1]! / n, s[2]! / n, w / n]));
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
      frame: [-0.95, 0, side === 'L' ? 1.15 : -1.15],
      // x < 0 flexes; on the left, y > 0 turns the arm outwards and z > 0 abducts.
      strength: [
        [shoulder.flexion, shoulder.extension],
        zs(shoulder.internalRotation, shoulder.externalRotation),
        zs(shoulder.adduction, shoulder.abduction),
      ],
      passiveFriction: PASSIVE_FRICTION.shoulder,
      toneStiffness: 300,
    },
    {
      name: n('Elbow') as JointName,
      kind: 'hinge',
      child: n('LowerArm') as BoneName,
      parentBody: n('UpperArm') as BoneName,
      anchor: p(LANDMARK.elbow),
      limits: [
        [-2.5, 0],
        [0, 0],
        [0, 0],
      ],
      strength: [
        [elbow.flexion, elbow.extension],
        [0, 0],
        [0, 0],
      ],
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
      limits: [
        [0, 2.4],
        [0, 0],
        [0, 0],
      ],
      strength: [
        [knee.extension, knee.flexion],
        [0, 0],
        [0, 0],
      ],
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

const JOINT_BY_CHILD = new Map<BoneName, JointDef>(JOINTS.map((j) => [j.child, j]));

export function jointOfBody(name: BoneName): JointDef {
  const joint = JOINT_BY_CHILD.get(name);
  if (!joint) throw new Error(`no joint moves body ${name}`);
  return joint;
}
