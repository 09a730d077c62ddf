/**
 * The motion genes: what the muscles do, evolved beside the paper's impulses (Eq. 1).
 *
 * A get-up is three key poses joined by timed transitions, after the keyframe-and-timing
 * controllers of Stelter et al. (2021) and SIMBICON (Yin, Loken & van de Panne 2007), whose
 * target poses and timings are parameters an optimiser finds:
 * - gather: from the seated start, at a time the genes give, the muscles draw the body towards
 *   a first key pose (feet in, trunk forward, arms set) while the bursts act;
 * - crouch: once the body's weight is over a foot on the ground (the one state trigger, see
 *   PHYSICS in src/physics/model.ts), the muscles take it to a second key pose, hold it for a
 *   time the genes give, and
 * - rise: blend from the crouch to the final stance over a time, with an effort and in an order
 *   the genes give (legs or trunk first, which leg first, how far the trunk leans forward on the
 *   way); the stance (each foot's place and width, knees, trunk lean, chest and head, arms) is
 *   evolved too.
 * The balance reflex (ankle and hip strategies) is feedback on top of the rise and the stance:
 * the one part of the motion that is not evolved.
 *
 * Every gene has an interval [min, max] from human ranges of motion or a stated reason; the
 * paper's σ is a fraction of it like any gene's (section 4). The gene table is data: a later
 * task (rising from lying on the back, from a box) is another table and another start pose.
 */
import type { Vec3 } from './math';
import type { JointName } from './joints';
import { JOINTS } from './joints';
import { BONES, FOOT_SIZE, TOTAL_MASS } from './bones';
import { bodyOrigin, boneWorldPoint, poseOnGround, soleCorners, transformPoint } from './kinematics';

/** The key poses of the get-up, in the order the motion reaches them. */
export const KEY_POSES = ['gather', 'crouch', 'stance'] as const;
export type KeyPoseName = (typeof KEY_POSES)[number];

/** Joint targets of one key pose (rad, joint conventions of joints.ts); missing axes are 0. */
export type JointTargets = Partial<Record<JointName, Vec3>>;

export type MotionGeneUnit = 'rad' | 's' | 'share' | 'm';

/** One motion gene: what it decides, its interval and why. */
export interface MotionGene {
  /** Unique name, e.g. 'crouch.L-Knee.x' or 'rise.seconds'. */
  readonly name: string;
  /** What a reader of the page's gene panel sees. */
  readonly label: string;
  readonly unit: MotionGeneUnit;
  readonly min: number;
  readonly max: number;
}

/** How the timing genes are named; each is one number of MotionTiming. */
export interface MotionTiming {
  /** s after the start of the evaluation at which the gather begins. */
  readonly gatherStart: number;
  /** s the gather's targets take to blend from the seated pose to the gather pose. */
  readonly gatherSeconds: number;
  /** Share of the joints' strength the gather uses (0-1). */
  readonly gatherEffort: number;
  /** s the crouch's targets take to blend from the pose at the trigger to the crouch pose. */
  readonly crouchSeconds: number;
  /** s the crouch lasts at least before the rise may start (the feet must also be flat). */
  readonly crouchHold: number;
  readonly crouchEffort: number;
  /** s the targets take to blend from the crouch to the stance (smoothstep). */
  readonly riseSeconds: number;
  readonly riseEffort: number;
  /**
   * The order of the rise, as a share of its time (−0.1 to 0.6, see riseBlends): positive, the
   * trunk (hips and spine) starts later than the legs (knees and ankles); negative, earlier.
   */
  readonly riseTrunkLag: number;
  /**
   * How much further (rad) the hips flex during the rise, at its middle: the trunk leans forward
   * over the feet as the legs extend and comes back up with the stance (see riseBlends).
   */
  readonly riseLean: number;
  /**
   * The order of the legs, as a share of their part of the rise (−0.3 to 0.3): positive, the
   * right knee and ankle extend after the left; negative, before.
   */
  readonly riseLegLag: number;
}

/** What the motion genes of one genome decide, decoded (see decodeMotion). */
export interface MotionPlan {
  readonly timing: MotionTiming;
  readonly poses: Readonly<Record<KeyPoseName, JointTargets>>;
  /** Forward tilt (rad) of the pelvis the crouch's hips are derived for (what a drawing of the crouch stands on). */
  readonly crouchPelvisTilt: number;
  /**
   * How far (m) both feet were moved ahead of the places their genes give, so that the stance's
   * centre of mass stands at most STANCE_COM_REACH ahead of the soles' middle and at most
   * STANCE_COM_BEHIND behind it (negative: moved back; 0 when the genes' stance is inside both).
   */
  readonly stanceFootShift: number;
}

type Side = 'L' | 'R';
const SIDES: readonly Side[] = ['L', 'R'];

/**
 * Joint-axis genes of a key pose: [joint (without side), axis, min, max, label]. A limb joint
 * gets one gene per side, so left and right are free to differ.
 */
type AxisGene = readonly [string, 0 | 1 | 2, number, number, string];

/**
 * The gather: drawn from the seated start (hips flexed 132°, knees 109°, ankles plantar flexed
 * 43°). Hips from 115° to the joint's limit of 140° and knees from 92° to their full flexion of
 * 132° (pulling the heels in under the seat, as people do before they rise); the ankle from 17° to
 * the seated 43°; the trunk from 6° back to 17° forward, the chest to 14°; the shoulder from
 * reaching forward (80°) to hanging, the elbow from straight to 86°. Wider ranges let the gather
 * topple the body in most genomes (measured one gene at a time on three standers: a trunk bent
 * 29° forward felled all three, arms raised 115° two of them).
 */
const GATHER_GENES: readonly AxisGene[] = [
  ['Spine2', 0, -0.1, 0.3, 'waist flexion'],
  ['Spine3', 0, -0.1, 0.25, 'chest flexion'],
  ['Hip', 0, -2.45, -2.0, 'hip flexion (negative)'],
  ['Knee', 0, 1.6, 2.3, 'knee flexion'],
  ['Ankle', 0, 0.3, 0.75, 'ankle plantar flexion'],
  ['Shoulder', 0, -1.4, 0, 'shoulder flexion (negative)'],
  ['Elbow', 0, -1.5, 0, 'elbow flexion (negative)'],
];

/**
 * The crouch the body reaches on its feet, from a squat with the knees at 86° to a deep one
 * (120°), the shanks tilted forward by 20-32° (ankle dorsiflexion, to its limit). The hips are not
 * a gene of their own: their flexion is what tilts the pelvis forward by `crouch.pelvisTilt`
 * (6-34°) over the thighs the knees and ankles give (hip flexion = knee flexion − dorsiflexion +
 * tilt), so that every crouch has its weight over the feet, as a person's has; independent hip
 * genes, shallower knees (57°) or a pelvis tilted 46° made most crouches fall (measured). The
 * trunk and chest bend forward up to 29° and 23° more.
 */
const CROUCH_GENES: readonly AxisGene[] = [
  ['Spine2', 0, 0, 0.5, 'waist flexion'],
  ['Spine3', 0, 0, 0.4, 'chest flexion'],
  ['Knee', 0, 1.5, 2.1, 'knee flexion'],
  ['Ankle', 0, -0.55, -0.35, 'ankle (dorsiflexion negative)'],
  ['Shoulder', 0, -2.2, 0.3, 'shoulder flexion (negative)'],
  ['Elbow', 0, -1.8, 0, 'elbow flexion (negative)'],
];
const CROUCH_TILT: MotionGene = { name: 'crouch.pelvisTilt', label: 'pelvis tilt forward', unit: 'rad', min: 0.1, max: 0.6 };

/** Hip flexion's limit (rad, joints.ts): a derived crouch hip stays inside it. */
const HIP_FLEXION_LIMIT = -2.45;

/**
 * The stance: standing, in the ranges a person stands in, each leg its own (a person rarely
 * stands symmetric). Each foot's place: its ankle from 15 cm behind to 10 cm ahead of its hip (in
 * quiet standing the ankle is a few cm behind the body's centre of mass, and the sole reaches
 * about 15 cm ahead of the ankle and 5 cm behind it: further ahead, the body falls backward), so
 * that one foot may stand up to 25 cm ahead of the other (a staggered stance); its width, the
 * hip's abduction (0 to 9°: up to about 13 cm out from hip width; 11° on both felled all three
 * standers tried; format 6 allowed 6°, and one block of ten seeds then stood under 5 cm apart). The straighter knee from straight to 20°, the other taking what its foot's
 * place needs (see stanceLegs); the trunk from 6° back to
 * 20° forward (the head stays in B3); the arms hanging, forward to 57° or back to 17°, abducted
 * up to 23°, elbows straight to 69°.
 */
const STANCE_LEGS: readonly MotionGene[] = SIDES.flatMap((side): MotionGene[] => [
  { name: `stance.${side}-width`, label: `${side} stance width (hip abduction)`, unit: 'rad', min: 0, max: 0.15 },
  { name: `stance.${side}-foot`, label: `${side} ankle ahead of the hip`, unit: 'm', min: -0.15, max: 0.1 },
]);
const STANCE_SHARED: readonly MotionGene[] = [
  { name: 'stance.knee', label: 'knee flexion (the straighter leg)', unit: 'rad', min: 0, max: 0.35 },
  { name: 'stance.lean', label: 'trunk lean', unit: 'rad', min: -0.1, max: 0.35 },
];
const STANCE_ARM_GENES: readonly AxisGene[] = [
  ['Shoulder', 0, -1.0, 0.3, 'shoulder flexion (negative)'],
  ['Shoulder', 2, 0, 0.4, 'shoulder abduction'],
  ['Elbow', 0, -1.2, 0, 'elbow flexion (negative)'],
];

/**
 * Timings and efforts. The gather starts 0.3-0.8 s into the bursts (the latest burst starts at
 * 0.3 s; a gather that starts earlier curls the body up before it is lifted, and it lands back on
 * its seat: a seated body scores better than a fallen one, a trap the search climbs into) and
 * takes 0.1-1 s; the crouch is reached in 0.05-0.5 s and held 0.1-1 s; the rise takes 0.8-3 s
 * (people rise from a squat in about 1-2 s). The rise's order: people rise from a squat legs
 * first (the knees extend while the trunk stays folded forward, then the hips straighten) or
 * trunk first (upright, the knees extending last), and everything between (sit-to-stand
 * strategies, Schenkman et al. 1990, "Whole-body movements during rising to standing from
 * sitting", Phys. Ther. 70:638-648). The lag shifts one group's blend by a share of the rise:
 * the trunk up to 10 % ahead of the legs, or up to 60 % behind them (a stoop: the legs straight,
 * the trunk still folded, then straightening). A trunk that straightens
 * first over knees still deeply bent carries the centre of mass behind the feet: of 92 random
 * genomes that reached the rise with lags from −0.4 to 0.4, 1 of 31 with the trunk 10-40 % ahead
 * stood, 4 of 30 with lags within 10 %, 9 of 31 with the trunk 10-40 % behind (measured). Up
 * to 50 % behind, the best standers of 20 seeds rose 14.7 cm apart, under the 15 cm the issue
 * asks; up to 60 %, 15.4 cm; up to 70 %, about 16 cm, but two of the 20 seeds needed more than
 * 50 generations (docs/figures.md, "The stance's margin").
 * Two more choices of the rise, where people differ (issue 29, diversity with margin; docs/model.md,
 * "Motion genes"): how far the trunk leans forward over the feet as the legs extend, up to 29°
 * more hip flexion at the rise's middle (people rising from sitting flex the trunk 35-60° at its
 * peak, some far less: the momentum-transfer and the stabilisation strategies of Schenkman et al.
 * 1990), and the order of the legs: one knee and ankle may extend up to 30 % of their part of the
 * rise after the other (people seldom rise symmetrically, a staggered stance's front leg leads).
 * Efforts are shares of the joints' isometric strength: the gather's 0.45-0.7 (less lets the
 * lifted body sag back onto its seat, measured: 7 of 80 random genomes seated against 4; more
 * throws the lifted body about), the crouch's and the rise's at least 0.5 (less cannot carry the body up), at most 0.9 (all of it extends the legs
 * so fast that the body jumps; docs/model.md, "Muscles").
 */
const TIMING_GENES: readonly MotionGene[] = [
  { name: 'gather.start', label: 'gather starts', unit: 's', min: 0.3, max: 0.8 },
  { name: 'gather.seconds', label: 'gather takes', unit: 's', min: 0.1, max: 1 },
  { name: 'gather.effort', label: 'gather effort', unit: 'share', min: 0.45, max: 0.7 },
  { name: 'crouch.seconds', label: 'crouch takes', unit: 's', min: 0.05, max: 0.5 },
  { name: 'crouch.hold', label: 'crouch held at least', unit: 's', min: 0.1, max: 1 },
  { name: 'crouch.effort', label: 'crouch effort', unit: 'share', min: 0.5, max: 0.9 },
  { name: 'rise.seconds', label: 'rise takes', unit: 's', min: 0.8, max: 3 },
  { name: 'rise.effort', label: 'rise effort', unit: 'share', min: 0.5, max: 0.9 },
  { name: 'rise.trunkLag', label: 'trunk rises after the legs by', unit: 'share', min: -0.1, max: 0.6 },
  { name: 'rise.lean', label: 'trunk leans further mid-rise by', unit: 'rad', min: 0, max: 0.5 },
  { name: 'rise.legLag', label: 'right leg rises after the left by', unit: 'share', min: -0.3, max: 0.3 },
];

/**
 * How the standing trunk carries the chest and the head, where people differ most when they
 * stand at ease (a slouch, an upright chest, the head bowed or held up): the chest from 9° back
 * to 23° forward, the neck from 17° back to 40° forward (looking down at the feet). Both are 0
 * in the genomes of format 5 and before, which stood with chest and neck straight. Format 6 had
 * 6° to 17° and 11° to 23°: the best standers' final poses of one block of ten seeds in ten then
 * stood under 5 cm apart (docs/figures.md, "Diversity with margin").
 */
const STANCE_CARRIAGE_GENES: readonly AxisGene[] = [
  ['Spine3', 0, -0.15, 0.4, 'chest flexion'],
  ['Neck', 0, -0.3, 0.7, 'neck flexion (looking down)'],
];

const SPINE_JOINTS = new Set(['Spine2', 'Spine3', 'Neck']);

function axisGenes(pose: KeyPoseName, table: readonly AxisGene[]): MotionGene[] {
  const out: MotionGene[] = [];
  for (const [joint, axis, min, max, label] of table) {
    const sides: readonly (Side | null)[] = SPINE_JOINTS.has(joint) ? [null] : SIDES;
    for (const side of sides) {
      const name = side ? `${side}-${joint}` : joint;
      out.push({ name: `${pose}.${name}.${'xyz'[axis]}`, label: `${side ? `${side} ` : ''}${label}`, unit: 'rad', min, max });
    }
  }
  return out;
}

/** Every motion gene, in genome order (after the impulse genes of Eq. 1). */
export const MOTION_GENES: readonly MotionGene[] = [
  ...axisGenes('gather', GATHER_GENES),
  ...axisGenes('crouch', CROUCH_GENES),
  CROUCH_TILT,
  ...STANCE_LEGS,
  ...STANCE_SHARED,
  ...axisGenes('stance', STANCE_ARM_GENES),
  ...TIMING_GENES,
  ...axisGenes('stance', STANCE_CARRIAGE_GENES),
];

const GENE_INDEX = new Map(MOTION_GENES.map((g, i) => [g.name, i]));

function geneIndex(name: string): number {
  const i = GENE_INDEX.get(name);
  if (i === undefined) throw new Error(`no motion gene ${name}`);
  return i;
}

/** The key pose a gene belongs to and the joint axis it sets, or null for a stance or timing gene. */
function axisOf(gene: MotionGene): { pose: KeyPoseName; joint: JointName; axis: number } | null {
  const [pose, joint, axis] = gene.name.split('.');
  if (axis === undefined || !KEY_POSES.includes(pose as KeyPoseName)) return null;
  return { pose: pose as KeyPoseName, joint: joint as JointName, axis: 'xyz'.indexOf(axis) };
}

function setAxis(targets: Record<string, [number, number, number]>, joint: string, axis: number, value: number): void {
  targets[joint] ??= [0, 0, 0];
  const v = targets[joint]!;
  // + 0 turns a mirrored −0 into 0: a target is an angle, and −0 would only confuse a reader.
  v[axis] = value + 0;
}

/**
 * Mirrors a left-side value of a z axis (abduction, see joints.ts) for the right side: the z
 * axis points forward for both legs, so abduction is +z on the left and -z on the right.
 */
function sideSign(joint: string, axis: number): number {
  return axis === 2 && joint.startsWith('R-') ? -1 : 1;
}

/** Thigh and shank lengths (m): hip to knee and knee to ankle in the reference pose. */
const anchorHeight = (name: JointName) => JOINTS.find((j) => j.name === name)!.anchor[1];
const THIGH = anchorHeight('L-Hip') - anchorHeight('L-Knee');
const SHANK = anchorHeight('L-Knee') - anchorHeight('L-Ankle');

/** A cosine from a law-of-cosines quotient, kept in [−1, 1] against rounding. */
const clampCos = (c: number) => Math.max(-1, Math.min(1, c));

/** One leg of the stance (rad, joint conventions of joints.ts). */
interface StanceLeg {
  readonly hipFlexion: number;
  readonly knee: number;
  readonly ankle: number;
}

/**
 * The stance's legs from each ankle's place ahead of its hip (m), each hip's abduction and the
 * knee flexion `knee` of the straighter leg, by two-link inverse kinematics in the leg's plane:
 * both ankles at one height, the one at which the leg that reaches least (the one stepping
 * furthest, or the more abducted) flexes its knee by `knee`, the other leg flexing more, so that
 * any two feet stand flat with the pelvis level;
 * each thigh tilts forward by the angle of its ankle plus the angle the knee's bend opens between
 * thigh and hip-ankle line, and each ankle dorsiflexes by its shank's tilt so that the sole lies flat.
 */
function stanceLegs(ahead: readonly [number, number], abduction: readonly [number, number], knee: number): StanceLeg[] {
  const full = THIGH + SHANK;
  // Hip to ankle with the knee flexed by `knee` (law of cosines); each leg flexed so would hold its
  // ankle this far below the hip at its place; the pelvis stands at the higher of the two.
  const hipToAnkle = Math.sqrt(THIGH * THIGH + SHANK * SHANK + 2 * THIGH * SHANK * Math.cos(knee));
  const drop = Math.min(...ahead.map((d, i) => Math.sqrt(Math.max(0, hipToAnkle * hipToAnkle - d * d)) * Math.cos(abduction[i]!)));
  return ahead.map((d, i) => {
    const inPlane = drop / Math.cos(abduction[i]!);
    const reach = Math.min(full, Math.hypot(d, inPlane));
    const flexion = Math.PI - Math.acos(clampCos((THIGH * THIGH + SHANK * SHANK - reach * reach) / (2 * THIGH * SHANK)));
    const thighForward =
      Math.atan2(d, inPlane) + Math.acos(clampCos((THIGH * THIGH + reach * reach - SHANK * SHANK) / (2 * THIGH * reach)));
    return { hipFlexion: -thighForward, knee: flexion, ankle: thighForward - flexion };
  });
}

/** How far the rise's targets have blended from the crouch to the stance (0 to 1), per group of joints. */
export interface RiseBlends {
  /** The left knee and ankle. */
  readonly leftLeg: number;
  /** The right knee and ankle. */
  readonly rightLeg: number;
  /** Hips and spine. */
  readonly trunk: number;
  /** Every other joint (the arms). */
  readonly rest: number;
  /**
   * The share of MotionTiming.riseLean the hips flex by on top of their blend: 4 w (1 − w) of the
   * trunk's blend w, none at the crouch and at the stance, all of it halfway.
   */
  readonly lean: number;
}

/** The blend of a group that moves over [start, start + span] of a rise at `progress`. */
const groupBlend = (progress: number, start: number, span: number) => smoothstep((progress - start) / span);

/**
 * The rise's blends at `progress` (0 to 1 of its time) for the trunk's lag `lag` and the legs'
 * `legLag`: the arms follow a smoothstep over the whole rise; of the legs and the trunk, the one
 * that leads blends over the first 1 − |lag| of it, the other over the last 1 − |lag| (lag > 0:
 * the trunk follows the legs); within the legs' part, the leading leg blends over its first
 * 1 − |legLag|, the other over its last (legLag > 0: the right leg follows the left).
 */
export function riseBlends(progress: number, lag: number, legLag = 0): RiseBlends {
  const span = 1 - Math.abs(lag);
  const legsStart = lag >= 0 ? 0 : Math.abs(lag);
  const trunk = groupBlend(progress, lag >= 0 ? Math.abs(lag) : 0, span);
  const legSpan = span * (1 - Math.abs(legLag));
  const later = legsStart + span * Math.abs(legLag);
  const first = groupBlend(progress, legsStart, legSpan);
  const second = groupBlend(progress, later, legSpan);
  return {
    leftLeg: legLag >= 0 ? first : second,
    rightLeg: legLag >= 0 ? second : first,
    trunk,
    rest: smoothstep(progress),
    lean: 4 * trunk * (1 - trunk),
  };
}

/** x² (3 − 2x) for x clamped to [0, 1]: a blend that starts and ends at rest. */
export function smoothstep(x: number): number {
  const c = x < 0 ? 0 : x > 1 ? 1 : x;
  return c * c * (3 - 2 * c);
}

/**
 * How far (m) the stance's centre of mass may stand ahead of the middle of the soles.
 * The genes' foot places and trunk lean, taken together, can put the weight over the toes: two
 * evolved stances with it 7.5 and 9.6 cm ahead of the soles' middle (both ankles 9-15 cm behind
 * the hips, the trunk 9° and 20° forward) fell to a 20 N s push from behind, those at 1.7-6.5 cm
 * held it (measured with the physics audit's push probe). A 20 N s push gives the body about
 * 0.3 m/s, which carries the centre of mass about 9 cm further (its velocity times √(h/g), the
 * capture point, h about 1 m); the toes are about 12 cm ahead of the soles' middle. In quiet
 * standing a person's centre of mass is a few cm ahead of the ankles (Winter 1995, "Human
 * balance and posture control during standing and walking", Gait & Posture 3:193-214), about
 * over the soles' middle.
 */
export const STANCE_COM_REACH = 0.04;
/**
 * How far (m) the stance's centre of mass may stand behind the middle of the soles: no further
 * than over the ankles (5.5 cm behind it: the heel 7 cm behind the ankle, the foot 25 cm long,
 * FOOT_SIZE). A person stands with the centre of mass a few cm ahead of the ankles (Winter 1995,
 * above), held by the calves; behind them only the far weaker shin muscles would hold it. Feet
 * placed ahead with the trunk upright or back put the weight there: the best standers of seeds 1
 * and 19 (format 7) had it 6.1 and 10.6 cm behind the soles' middle and fell to a 20 N s push
 * from the front, while the 28 others of seeds 1..30 held it; with their feet moved back to this
 * bound, both stand and hold it (measured with the physics audit's push probe). Feet under the
 * hips and the trunk upright stand 5.1 cm behind and do not move. The bound moves the feet of
 * about one random genome in twelve, the forward bound about three in ten.
 */
export const STANCE_COM_BEHIND = FOOT_SIZE.length / 2 - FOOT_SIZE.heelBehindAnkle;
/** Fixed-point steps of the stance's foot shift (see decodeMotion). */
const STANCE_COM_STEPS = 6;

/**
 * How far (m) the centre of mass of a stance (each bone's mass at its centre) stands ahead of the
 * middle of its two soles, the pose upright on the ground (what the balance reflex keeps the
 * centre of mass over, src/physics/muscles.ts).
 */
export function stanceComAhead(joints: JointTargets): number {
  const bodies = poseOnGround({ rootRotation: [0, 0, 0], joints });
  let com = 0;
  for (const b of BONES) com += b.mass * boneWorldPoint(b.name, bodies)[2];
  com /= TOTAL_MASS;
  let soles = 0;
  for (const side of SIDES) {
    const foot = `${side}-Foot` as const;
    for (const corner of soleCorners(side)) soles += transformPoint(bodies.get(foot)!, bodyOrigin(foot), corner)[2] / 8;
  }
  return com - soles;
}

/** What the motion genes (genes[offset...]) decide. */
export function decodeMotion(genes: ArrayLike<number>, offset: number): MotionPlan {
  const value = (name: string) => genes[offset + geneIndex(name)]!;
  const poses: Record<KeyPoseName, Record<string, [number, number, number]>> = { gather: {}, crouch: {}, stance: {} };
  MOTION_GENES.forEach((gene, i) => {
    const at = axisOf(gene);
    if (at) setAxis(poses[at.pose], at.joint, at.axis, sideSign(at.joint, at.axis) * genes[offset + i]!);
  });
  const tilt = value('crouch.pelvisTilt');
  for (const side of SIDES) {
    const legs = poses.crouch;
    const knee = legs[`${side}-Knee`]![0];
    const ankle = legs[`${side}-Ankle`]![0];
    setAxis(legs, `${side}-Hip`, 0, Math.max(HIP_FLEXION_LIMIT, -(knee + ankle + tilt)));
  }
  const perSide = (gene: string) => SIDES.map((side) => value(`stance.${side}-${gene}`)) as [number, number];
  const abduction = perSide('width');
  const ahead = perSide('foot');
  const setLegs = (shift: number) => {
    const legs = stanceLegs([ahead[0] + shift, ahead[1] + shift], abduction, value('stance.knee'));
    SIDES.forEach((side, i) => {
      const s = side === 'L' ? 1 : -1;
      setAxis(poses.stance, `${side}-Hip`, 0, legs[i]!.hipFlexion);
      setAxis(poses.stance, `${side}-Hip`, 2, s * abduction[i]!);
      setAxis(poses.stance, `${side}-Knee`, 0, legs[i]!.knee);
      setAxis(poses.stance, `${side}-Ankle`, 0, legs[i]!.ankle);
      setAxis(poses.stance, `${side}-Ankle`, 2, 0 - s * abduction[i]!);
    });
  };
  setAxis(poses.stance, 'Spine2', 0, value('stance.lean'));
  setLegs(0);
  // The feet move together under a centre of mass the stance's genes put over the toes or the
  // heels (forward, see STANCE_COM_REACH; back, STANCE_COM_BEHIND); the shift changes where the
  // legs' mass is, so it is found by a few fixed-point steps (each leaves about a fifth of the
  // error, measured).
  let shift = 0;
  for (let i = 0; i < STANCE_COM_STEPS; i++) {
    const comAhead = stanceComAhead(poses.stance);
    const excess = comAhead - Math.min(STANCE_COM_REACH, Math.max(-STANCE_COM_BEHIND, comAhead));
    if (excess === 0) break;
    shift += excess;
    setLegs(shift);
  }
  const timing: MotionTiming = {
    gatherStart: value('gather.start'),
    gatherSeconds: value('gather.seconds'),
    gatherEffort: value('gather.effort'),
    crouchSeconds: value('crouch.seconds'),
    crouchHold: value('crouch.hold'),
    crouchEffort: value('crouch.effort'),
    riseSeconds: value('rise.seconds'),
    riseEffort: value('rise.effort'),
    riseTrunkLag: value('rise.trunkLag'),
    riseLean: value('rise.lean'),
    riseLegLag: value('rise.legLag'),
  };
  return { timing, poses, crouchPelvisTilt: tilt, stanceFootShift: shift };
}
