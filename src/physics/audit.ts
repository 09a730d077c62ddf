/**
 * Physical invariants of an evaluation, measured through the real engine (`npm run
 * physics-audit`): mechanical energy per step, joint separation, joint-limit overshoot, ground
 * penetration and hip height; and the long-horizon checks a stander must survive (simulated on
 * with no new impulse, chest pushes) and the seated start at rest. Each check is a probe: an
 * evaluation of a genome, exactly as the evolution runs it, with something measured during it or
 * done after it; probes run in the evaluator pool like any evaluation.
 */
import type { Rapier } from './rapier';
import type { EvaluationResult, StartState } from './evaluate';
import { RestWindow, evaluateGenome } from './evaluate';
import { SkeletonWorld } from './skeletonWorld';
import type { MusclePhase, WorldSnapshot } from './skeletonWorld';
import type { MuscleSnapshot } from './muscles';
import type { BodyPose, BoneName, BurstSettings, Genome, JointDef, Quat } from '../core/body';
import {
  ARTICULATED_JOINTS,
  BODY_BONES,
  bodyOrigin,
  bone,
  boneWorldPoint,
  burstSchedule,
  distance,
  engineLimits,
  fitness,
  fitnessPoints,
  jointAxisAngles,
  jointFrameRotation,
  poseMap,
  postureOf,
  quatConjugate,
  quatMultiply,
  sub,
  totalImpulse,
  transformPoint,
  noImpulseGenome,
  TOTAL_MASS,
} from '../core/body';
import type { Propagation } from '../core/run';
import { PHYSICS } from './model';

/** Kinetic plus potential energy (J) of every body, potential measured from y = 0. */
export function mechanicalEnergy(sw: SkeletonWorld): number {
  let energy = 0;
  for (const body of sw.bodies.values()) {
    const m = body.mass();
    const v = body.linvel();
    const w = body.angvel();
    const inertia = body.effectiveAngularInertia();
    const iw = [
      inertia.m11 * w.x + inertia.m12 * w.y + inertia.m13 * w.z,
      inertia.m12 * w.x + inertia.m22 * w.y + inertia.m23 * w.z,
      inertia.m13 * w.x + inertia.m23 * w.y + inertia.m33 * w.z,
    ];
    const com = body.worldCom();
    energy +=
      0.5 * m * (v.x * v.x + v.y * v.y + v.z * v.z) + 0.5 * (w.x * iw[0]! + w.y * iw[1]! + w.z * iw[2]!) - m * PHYSICS.gravity * com.y;
  }
  return energy;
}

/** The joint whose two anchors are furthest apart, and by how much (m). */
export interface JointSeparation {
  readonly m: number;
  readonly joint: JointDef['name'];
}

/** The largest distance (m) between the two anchors of any joint (0 when every joint holds exactly). */
export function largestJointSeparation(bodies: ReadonlyMap<BoneName, BodyPose>): JointSeparation {
  let worst: JointSeparation = { m: 0, joint: ARTICULATED_JOINTS[0]!.name };
  for (const j of ARTICULATED_JOINTS) {
    const onParent = transformPoint(bodies.get(j.parentBody!)!, bodyOrigin(j.parentBody!), j.anchor);
    const onChild = transformPoint(bodies.get(j.child)!, bodyOrigin(j.child), j.anchor);
    const m = distance(onParent, onChild);
    if (m > worst.m) worst = { m, joint: j.name };
  }
  return worst;
}

/** When and in which phase an invariant's worst value happened. */
interface WhenInEvaluation {
  readonly phase: MusclePhase;
  readonly seconds: number;
}

/**
 * A joint axis beyond its limit: by how much (rad), which joint and axis, past which end, and how
 * far the joint had turned from its zero pose then (rad, the angle of its relative rotation).
 */
export interface LimitOvershoot {
  readonly rad: number;
  readonly joint: JointDef['name'];
  readonly axis: 'x' | 'y' | 'z';
  readonly end: 'min' | 'max';
  readonly turnedRad: number;
}

/**
 * A joint turned this far from its zero pose (rad, 120°) is near enough half a turn that the
 * engine's per-axis limits no longer hold it (src/physics/limitProbe.ts; docs/model.md, "Joint
 * limits near half a turn"): the audit reports the overshoots of less turned joints apart.
 */
export const LIMIT_TURN_LARGE = (2 * Math.PI) / 3;

/**
 * How far joint `j`'s furthest axis is beyond its limit (rad 0 when all are within), given the
 * world rotations of its parent and child bodies: as the engine measures the joint, from its
 * frame (JointDef.frame), against the limits it enforces there.
 */
export function jointLimitOvershoot(j: JointDef, parentRotation: Quat, childRotation: Quat): LimitOvershoot {
  const frame = jointFrameRotation(j);
  const parentFrame = frame ? quatMultiply(parentRotation, frame) : parentRotation;
  const relative = quatMultiply(quatConjugate(parentFrame), childRotation);
  const turnedRad = 2 * Math.acos(Math.min(1, Math.abs(relative[3])));
  const angles = jointAxisAngles(relative);
  const limits = engineLimits(j);
  let worst: LimitOvershoot = { rad: 0, joint: j.name, axis: 'x', end: 'max', turnedRad };
  for (let a = 0; a < (j.kind === 'hinge' ? 1 : 3); a++) {
    const [min, max] = limits[a]!;
    const axis = (['x', 'y', 'z'] as const)[a]!;
    if (min - angles[a]! > worst.rad) worst = { rad: min - angles[a]!, joint: j.name, axis, end: 'min', turnedRad };
    if (angles[a]! - max > worst.rad) worst = { rad: angles[a]! - max, joint: j.name, axis, end: 'max', turnedRad };
  }
  return worst;
}

/** The joint axis furthest beyond its limit (rad 0 when all are within), among joints turned less than `turnedBelow` (rad). */
export function largestLimitOvershoot(bodies: ReadonlyMap<BoneName, BodyPose>, turnedBelow = Number.POSITIVE_INFINITY): LimitOvershoot {
  let worst: LimitOvershoot = { rad: 0, joint: ARTICULATED_JOINTS[0]!.name, axis: 'x', end: 'max', turnedRad: 0 };
  for (const j of ARTICULATED_JOINTS) {
    const overshoot = jointLimitOvershoot(j, bodies.get(j.parentBody!)!.rotation, bodies.get(j.child)!.rotation);
    if (overshoot.turnedRad < turnedBelow && overshoot.rad > worst.rad) worst = overshoot;
  }
  return worst;
}

export const PUSH_DIRECTIONS = {
  forward: [0, 0, 1],
  backward: [0, 0, -1],
  left: [1, 0, 0],
  right: [-1, 0, 0],
} as const;
export type PushDirection = keyof typeof PUSH_DIRECTIONS;

/** What a probe measures or does around an evaluation. */
export type Probe =
  /** The invariants at every step of the evaluation. */
  | { readonly kind: 'invariants' }
  /** After the evaluation, simulate on for `seconds` with no new impulse. */
  | { readonly kind: 'hold'; readonly seconds: number }
  /** After the evaluation, wait `settle` s, push the chest with `impulse` N s, look `after` s later. */
  | { readonly kind: 'push'; readonly impulse: number; readonly direction: PushDirection; readonly settle: number; readonly after: number }
  /** The seated start itself, no impulse at all, for `seconds` (the genome is not used). */
  | { readonly kind: 'seated'; readonly seconds: number }
  /** What the motion was like: airborne time, impulse, rise, postures, static stability (see MotionReport). */
  | { readonly kind: 'motion' };

/** What one evaluation did to the physical invariants. */
export interface InvariantsReport {
  readonly kind: 'invariants';
  readonly fitness: number;
  readonly status: string;
  /** Largest one-step gain of mechanical energy after the last impulse (J). */
  readonly maxEnergyGainJ: number;
  readonly maxJointSeparationM: number;
  /** Where and when the largest separation happened (null: every joint held exactly). */
  readonly maxJointSeparationAt: (Omit<JointSeparation, 'm'> & WhenInEvaluation) | null;
  readonly maxLimitOvershootRad: number;
  /** Where and when the largest overshoot happened (null: no axis ever passed its limit). */
  readonly maxLimitOvershootAt: (Omit<LimitOvershoot, 'rad'> & WhenInEvaluation) | null;
  /** The largest overshoot of a joint turned less than LIMIT_TURN_LARGE from its zero pose (rad). */
  readonly maxLimitOvershootTurnedLessRad: number;
  /** Deepest point of any collision shape below the ground (m, positive = inside). */
  readonly maxPenetrationM: number;
  /** Highest centre of the two hip bones (m). */
  readonly peakHipHeightM: number;
  /** Highest point of any collision shape (m): what the page's view must hold. */
  readonly peakHeightM: number;
  /**
   * How far any body's centre went from the seat (the world origin) over the motion (m): forward
   * (+z, the way the skeleton faces), back (−z) and to either side (|x|): the lane a fallen
   * skeleton needs in the page's rows.
   */
  readonly reachM: { readonly front: number; readonly back: number; readonly side: number };
  /** Whether the get-up reflex started with no sole near the ground (null: it never started). */
  readonly reflexStartedAirborne: boolean | null;
  /**
   * Largest power (W) the motors could have delivered in any step (Σ cap × shortening speed
   * after the governor): their real power is at most this.
   */
  readonly peakMotorPowerBoundW: number;
  /**
   * Largest rate (W) at which the body's mechanical energy rose over any ENERGY_RATE_WINDOW after
   * the last impulse: the motors delivered at least this (they are the only source then).
   */
  readonly peakEnergyRateW: number;
}

/** The window (s) over which the rate of energy gain is measured (a step's own rate is solver noise). */
export const ENERGY_RATE_WINDOW = 0.1;

/** A skeleton whose lowest collision point is higher than this (m) touches nothing: it is airborne. */
export const AIRBORNE_CLEARANCE = 0.01;
/**
 * The lift is aligned where the centre of the hip bones first passes this height (m): in the
 * paper's get-up that is the bursts lifting the body off its seat, at about 0.3 s, so 1.5 s from
 * there cover the lift and the crouch and at most the rise's start (the hips of 20 best standers
 * were at 0.71-0.96 m at its end, measured). The rise is aligned where the muscles begin it (the
 * phase `rise`: the crouch held, both feet flat, src/physics/muscles.ts).
 */
export const RISE_ALIGN_HEIGHT = 0.5;
/** The lift and the rise compared between motions: this long (s) from the alignment, a posture every RISE_SAMPLE_SECONDS. */
export const RISE_COMPARE_SECONDS = 1.5;
export const RISE_SAMPLE_SECONDS = 0.1;
/** The rise ends where the hip centre first comes within this (m) of its height at the end of the evaluation. */
export const RISE_END_TOLERANCE = 0.02;
/**
 * Seat-off (sit-to-stand's measure, Schenkman et al. 1990): the step at which the hip centre first
 * stands this far (m) above its height in the settled start; from a chair, the thighs then leave
 * the seat. Upright is the rise's end (RISE_END_TOLERANCE).
 */
export const SEAT_OFF_LIFT = 0.02;
/**
 * Static stability (after Tao et al. 2022): every STABILITY_SAMPLE_SECONDS from the first lift
 * (the hip centre STABILITY_LIFT m above its seated height) until the stance is reached, the muscle
 * targets are frozen; the point is statically stable if after STABILITY_HOLD_SECONDS no body has
 * moved more than STABILITY_DRIFT m and the hip centre has not dropped below the fallen height.
 */
export const STABILITY_SAMPLE_SECONDS = 0.25;
export const STABILITY_LIFT = 0.05;
export const STABILITY_HOLD_SECONDS = 3;
export const STABILITY_DRIFT = 0.05;
/**
 * The paused motion (after Tao et al.'s get-ups that "can be paused part way"): at the same points
 * the phase and its key-pose blends stop, and the muscles go on as in that phase (from the crouch
 * on, the balance reflex balancing). A body paused while it moves coasts before it stops (0.5-1.7
 * m/s mid-rise, measured), so the point counts if within STABILITY_HOLD_SECONDS the body comes to
 * rest (over the last PAUSE_REST_SECONDS no body moves or turns more than the rest rule's
 * restLinear and restAngular), its hip centre never below the fallen height and at the end at
 * most PAUSE_HIP_DROP m lower than where it was paused: not collapsed towards the floor.
 */
export const PAUSE_REST_SECONDS = 1;
export const PAUSE_HIP_DROP = 0.1;

/** What a genome's motion was like, for the experiment's motion diversity and naturalness figures. */
export interface MotionReport {
  readonly kind: 'motion';
  readonly fitness: number;
  /** Simulated time with no part of the body touching the ground (s). */
  readonly airborneSeconds: number;
  /** Sum of the impulses the body received (N s). */
  readonly totalImpulseNs: number;
  /** From the hip centre first passing RISE_ALIGN_HEIGHT to its reaching its final height (s); null: it never passed. */
  readonly riseSeconds: number | null;
  /** From seat-off (SEAT_OFF_LIFT) to the hip centre at its final height (s); null: it never left its seat. */
  readonly seatOffToUprightSeconds: number | null;
  /** The trunk's largest angle from the vertical (rad): the line from the hip centre to the base of the neck (Spine3's end). */
  readonly peakTrunkFlexionRad: number;
  /**
   * Peak joint moments from seat-off to upright (N m per kg of body mass; null: it never left
   * its seat or never got up), each averaged over MOMENT_AVERAGE_SECONDS: the larger leg's hip
   * extension, its knee extension, and the largest sum of the two in one leg at once. The
   * moments are the muscles' motors' (MuscleModel.momentAfterStep), as a sit-to-stand study's
   * net joint moments are the muscles'.
   */
  readonly peakHipExtensionNmPerKg: number | null;
  readonly peakKneeExtensionNmPerKg: number | null;
  readonly peakHipPlusKneeNmPerKg: number | null;
  /** Posture at the end of the evaluation (src/core/body/posture.ts). */
  readonly finalPosture: readonly number[];
  /** Postures every RISE_SAMPLE_SECONDS over RISE_COMPARE_SECONDS from the start of the muscles' rise (empty: it never rose). */
  readonly risePostures: readonly (readonly number[])[];
  /** The same from the hip centre first passing RISE_ALIGN_HEIGHT (empty: it never passed): the lift and the crouch. */
  readonly liftPostures: readonly (readonly number[])[];
  /** Points checked for static stability and how many of them held still. */
  readonly stabilityPoints: number;
  readonly stablePoints: number;
  /** How many of the same points came to rest with the motion paused there (from the crouch on, the reflex balancing). */
  readonly pausedStablePoints: number;
  readonly peakMotorPowerBoundW: number;
}

/** A stander held on counts as held when Ψ is still 0 and its feet moved less than this (m). */
export const HELD_FOOT_DRIFT = 0.01;

/** A stander simulated on with no new impulse. */
export interface HoldReport {
  readonly kind: 'hold';
  /** Ψ at the end of the evaluation and at the end of the hold. */
  readonly fitnessBefore: number;
  readonly fitness: number;
  /** Largest displacement of either foot over the hold (m). */
  readonly footDriftM: number;
  /** When either foot first moved HELD_FOOT_DRIFT from where it stood, in s from the hold's start; null: never. */
  readonly footDriftPastHeldAtS: number | null;
  /** Deepest sole corner below the ground at the end of the hold (m, positive = inside). */
  readonly soleDepthM: number;
}

export interface PushReport {
  readonly kind: 'push';
  readonly fitnessBefore: number;
  /** Ψ `after` s after the push. */
  readonly fitness: number;
}

export interface SeatedReport {
  readonly kind: 'seated';
  /** Largest displacement of any body from the settled seated start (m). */
  readonly driftM: number;
  /** Largest rise of the potential energy above the start's (J). */
  readonly energyGainJ: number;
}

export type ProbeReport = InvariantsReport | HoldReport | PushReport | SeatedReport | MotionReport;

export interface ProbeOptions {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
}

function feetNearGround(bodies: ReadonlyMap<BoneName, BodyPose>): boolean {
  return fitnessPoints(bodies).feet.some((p) => p[1] < PHYSICS.footContactHeight);
}

function stepFor(sw: SkeletonWorld, seconds: number, each?: () => void): void {
  const steps = Math.round(seconds / PHYSICS.dt);
  for (let i = 0; i < steps; i++) {
    sw.step();
    each?.();
  }
}

/**
 * Evaluates a genome as the evolution does, then hands the world at the end of the evaluation
 * (and Ψ there) to `probe`, which simulates on and reports.
 */
function afterEvaluation<R extends ProbeReport>(
  rapier: Rapier,
  start: StartState,
  genome: Genome,
  options: ProbeOptions,
  probe: (sw: SkeletonWorld, fitnessBefore: number) => R,
): { readonly result: EvaluationResult; readonly report: R } {
  let report: R | null = null;
  const result = evaluateGenome(rapier, start, genome, {
    ...options,
    atEnd: (sw) => {
      report = probe(sw, fitness(sw.readPose(), start.boxes).total);
    },
  });
  return { result, report: report! };
}

/** Evaluates a genome as the evolution does and runs the probe on it. */
export function runProbe(
  rapier: Rapier,
  start: StartState,
  genome: Genome,
  options: ProbeOptions,
  probe: Probe,
): { readonly result: EvaluationResult; readonly report: ProbeReport } {
  switch (probe.kind) {
    case 'invariants':
      return invariants(rapier, start, genome, options);
    case 'hold':
      return afterEvaluation(rapier, start, genome, options, (sw, fitnessBefore): HoldReport => {
        const feet = (['L-Foot', 'R-Foot'] as const).map((name) => ({ name, at: sw.bodyPose(name).position }));
        let footDriftM = 0;
        let footDriftPastHeldAtS: number | null = null;
        let step = 0;
        stepFor(sw, probe.seconds, () => {
          step++;
          for (const foot of feet) footDriftM = Math.max(footDriftM, distance(foot.at, sw.bodyPose(foot.name).position));
          if (footDriftPastHeldAtS === null && footDriftM >= HELD_FOOT_DRIFT) footDriftPastHeldAtS = step * PHYSICS.dt;
        });
        const pose = sw.readPose();
        const soleDepthM = -Math.min(...fitnessPoints(pose).feet.map((p) => p[1]));
        return { kind: 'hold', fitnessBefore, fitness: fitness(pose, start.boxes).total, footDriftM, footDriftPastHeldAtS, soleDepthM };
      });
    case 'push':
      return afterEvaluation(rapier, start, genome, options, (sw, fitnessBefore): PushReport => {
        stepFor(sw, probe.settle);
        const d = PUSH_DIRECTIONS[probe.direction];
        sw.applyImpulse('Spine3', d[0] * probe.impulse, d[1] * probe.impulse, d[2] * probe.impulse);
        stepFor(sw, probe.after);
        return { kind: 'push', fitnessBefore, fitness: fitness(sw.readPose(), start.boxes).total };
      });
    case 'seated':
      return seated(rapier, start, options, probe.seconds);
    case 'motion':
      return motion(rapier, start, genome, options);
    default: {
      const never: never = probe;
      throw new Error(`unknown probe ${JSON.stringify(never)}`);
    }
  }
}

function invariants(rapier: Rapier, start: StartState, genome: Genome, options: ProbeOptions) {
  const schedule = burstSchedule(genome, options.burst);
  const lastImpulseStep = schedule.length ? Math.round(schedule[schedule.length - 1]!.time / PHYSICS.dt) : 0;
  let maxEnergyGainJ = 0;
  let maxJointSeparationM = 0;
  let maxJointSeparationAt: InvariantsReport['maxJointSeparationAt'] = null;
  let maxLimitOvershootRad = 0;
  let maxLimitOvershootAt: InvariantsReport['maxLimitOvershootAt'] = null;
  let maxLimitOvershootTurnedLessRad = 0;
  let maxPenetrationM = 0;
  let peakHipHeightM = 0;
  let peakHeightM = 0;
  const reachM = { front: 0, back: 0, side: 0 };
  let reflexStartedAirborne: boolean | null = null;
  let peakMotorPowerBoundW = 0;
  let peakEnergyRateW = 0;
  const windowSteps = Math.round(ENERGY_RATE_WINDOW / PHYSICS.dt);
  const energies: number[] = [];
  // The muscle model decides a step from the state after the one before: so does this check.
  let footNearBefore = feetNearGround(start.bodies);
  const result = evaluateGenome(rapier, start, genome, {
    ...options,
    observer: (step, sw) => {
      const bodies = sw.readPose();
      const energy = mechanicalEnergy(sw);
      // Step `step` has just been taken; impulses fire before the step of their index.
      const previousEnergy = energies.at(-1);
      if (previousEnergy !== undefined && step > lastImpulseStep + 1) maxEnergyGainJ = Math.max(maxEnergyGainJ, energy - previousEnergy);
      energies.push(energy);
      if (step > lastImpulseStep + windowSteps) {
        peakEnergyRateW = Math.max(peakEnergyRateW, (energy - energies[energies.length - 1 - windowSteps]!) / ENERGY_RATE_WINDOW);
      }
      const separation = largestJointSeparation(bodies);
      if (separation.m > maxJointSeparationM) {
        maxJointSeparationM = separation.m;
        maxJointSeparationAt = { joint: separation.joint, phase: sw.muscles.phase, seconds: step * PHYSICS.dt };
      }
      const overshoot = largestLimitOvershoot(bodies);
      if (overshoot.rad > maxLimitOvershootRad) {
        maxLimitOvershootRad = overshoot.rad;
        const { joint, axis, end, turnedRad } = overshoot;
        maxLimitOvershootAt = { joint, axis, end, turnedRad, phase: sw.muscles.phase, seconds: step * PHYSICS.dt };
      }
      maxLimitOvershootTurnedLessRad = Math.max(maxLimitOvershootTurnedLessRad, largestLimitOvershoot(bodies, LIMIT_TURN_LARGE).rad);
      maxPenetrationM = Math.max(maxPenetrationM, -sw.state.lowestPoint());
      peakHipHeightM = Math.max(peakHipHeightM, sw.hipCenterHeight());
      peakHeightM = Math.max(peakHeightM, sw.state.highestPoint());
      for (const body of bodies.values()) {
        const [x, , z] = body.position;
        reachM.front = Math.max(reachM.front, z);
        reachM.back = Math.max(reachM.back, -z);
        reachM.side = Math.max(reachM.side, Math.abs(x));
      }
      if (reflexStartedAirborne === null && sw.muscles.reflexStarted) reflexStartedAirborne = !footNearBefore;
      footNearBefore = feetNearGround(bodies);
    },
    atEnd: (sw) => {
      peakMotorPowerBoundW = sw.muscles.peakPowerBoundW;
    },
  });
  const report: InvariantsReport = {
    kind: 'invariants',
    fitness: result.fitness,
    status: result.status,
    maxEnergyGainJ,
    maxJointSeparationM,
    maxJointSeparationAt,
    maxLimitOvershootRad,
    maxLimitOvershootAt,
    maxLimitOvershootTurnedLessRad,
    maxPenetrationM,
    peakHipHeightM,
    peakHeightM,
    reachM,
    reflexStartedAirborne,
    peakMotorPowerBoundW,
    peakEnergyRateW,
  };
  return { result, report };
}

/** The motion probe: one evaluation observed step by step, then the frozen-target checks. */
function motion(rapier: Rapier, start: StartState, genome: Genome, options: ProbeOptions) {
  const dt = PHYSICS.dt;
  const seatedHip = fitnessPoints(start.bodies).hipCenter[1];
  const sampleSteps = Math.round(STABILITY_SAMPLE_SECONDS / dt);
  const riseSampleSteps = Math.round(RISE_SAMPLE_SECONDS / dt);
  const riseSamples = Math.round(RISE_COMPARE_SECONDS / RISE_SAMPLE_SECONDS);
  let airborneSteps = 0;
  let alignedAt: number | null = null;
  let liftedAt: number | null = null;
  let stoodAt: number | null = null;
  let peakMotorPowerBoundW = 0;
  const hips: number[] = [];
  const risePostures: number[][] = [];
  const liftPostures: number[][] = [];
  let risingAt: number | null = null;
  let seatOffAt: number | null = null;
  let peakTrunkFlexionRad = 0;
  const neckBase = bone('Spine3').tail;
  // Extension moments per step (N m): hip flexion is a negative angle, knee flexion a positive one.
  const extension: { hip: number; knee: number }[][] = [[], []];
  let momentAxes: { hip: number; knee: number }[] | null = null;
  const frozen: { readonly world: WorldSnapshot; readonly muscles: MuscleSnapshot }[] = [];
  const result = evaluateGenome(rapier, start, genome, {
    ...options,
    observer: (step, sw) => {
      if (sw.state.lowestPoint() > AIRBORNE_CLEARANCE) airborneSteps++;
      const hip = sw.hipCenterHeight();
      hips.push(hip);
      if (alignedAt === null && hip > RISE_ALIGN_HEIGHT) alignedAt = step;
      if (alignedAt !== null && (step - alignedAt) % riseSampleSteps === 0 && liftPostures.length <= riseSamples) {
        liftPostures.push([...postureOf(sw.readPose())]);
      }
      if (risingAt === null && sw.musclePhase === 'rise') risingAt = step;
      if (risingAt !== null && (step - risingAt) % riseSampleSteps === 0 && risePostures.length <= riseSamples) {
        risePostures.push([...postureOf(sw.readPose())]);
      }
      if (liftedAt === null && hip > seatedHip + STABILITY_LIFT) liftedAt = step;
      if (seatOffAt === null && hip > seatedHip + SEAT_OFF_LIFT) seatOffAt = step;
      const pose = sw.readPose();
      const trunk = sub(boneWorldPoint('Spine3', pose, neckBase), fitnessPoints(pose).hipCenter);
      const flexion = Math.acos(trunk[1] / Math.hypot(trunk[0], trunk[1], trunk[2]));
      if (flexion > peakTrunkFlexionRad) peakTrunkFlexionRad = flexion;
      momentAxes ??= (['L', 'R'] as const).map((side) => ({
        hip: sw.muscles.axisIndex(`${side}-Hip`, 0),
        knee: sw.muscles.axisIndex(`${side}-Knee`, 0),
      }));
      momentAxes.forEach((axes, leg) => {
        extension[leg]!.push({ hip: sw.muscles.momentAfterStep(axes.hip), knee: -sw.muscles.momentAfterStep(axes.knee) });
      });
      if (stoodAt === null && sw.musclePhase === 'stand') stoodAt = step;
      if (liftedAt !== null && stoodAt === null && (step - liftedAt) % sampleSteps === 0) {
        frozen.push({ world: sw.snapshot(), muscles: sw.muscles.save() });
      }
    },
    atEnd: (sw) => {
      peakMotorPowerBoundW = sw.muscles.peakPowerBoundW;
    },
  });
  // From `from` (a step) to the first step, from there on, with the hips within RISE_END_TOLERANCE of their final height (s).
  const final = hips[hips.length - 1]!;
  const toFinalHeight = (from: number | null): number | null => {
    if (from === null) return null;
    const end = hips.findIndex((h, i) => i + 1 >= from && Math.abs(h - final) < RISE_END_TOLERANCE);
    return end >= 0 ? (end + 1 - from) * dt : null;
  };
  const riseSeconds = toFinalHeight(alignedAt);
  const seatOffToUprightSeconds = toFinalHeight(seatOffAt);
  const moments = peakRiseMoments(extension, seatOffAt, seatOffToUprightSeconds);
  const stablePoints = frozen.filter((point) => holdsStill(SkeletonWorld.restoreFrozen(rapier, point.world))).length;
  const pausedStablePoints = frozen.filter((point) => holdsPaused(SkeletonWorld.restorePaused(rapier, point.world, point.muscles))).length;
  const report: MotionReport = {
    kind: 'motion',
    fitness: result.fitness,
    airborneSeconds: airborneSteps * dt,
    totalImpulseNs: totalImpulse(genome, options.burst),
    riseSeconds,
    seatOffToUprightSeconds,
    peakTrunkFlexionRad,
    ...moments,
    finalPosture: [...postureOf(poseMap(result.bodies))],
    risePostures: risePostures.length > riseSamples ? risePostures : [],
    liftPostures: liftPostures.length > riseSamples ? liftPostures : [],
    stabilityPoints: frozen.length,
    stablePoints,
    pausedStablePoints,
    peakMotorPowerBoundW,
  };
  return { result, report };
}

/**
 * The span (s) the motion report's moments are averaged over before their peak is taken: the
 * motors' moments spike from one 1/60 s step to the next (a stiff position motor meeting a new
 * target), which a sit-to-stand study's inverse dynamics, low-pass filtered at about 6 Hz, would
 * not see; a 0.1 s mean passes about as much (half its power at 4.4 Hz). At seat-off in the best
 * stander of the chair's seed 3 the raw per-leg sum peaks at 3.1 N m/kg for one step, its 0.1 s
 * mean at 1.9.
 */
export const MOMENT_AVERAGE_SECONDS = 0.1;

/**
 * The motion report's peak moments (N m/kg) over the steps from seat-off (a step index) for
 * `seconds`, from each leg's extension moments per step, each averaged over
 * MOMENT_AVERAGE_SECONDS first; null when seat-off or the upright is.
 */
function peakRiseMoments(
  extension: readonly (readonly { readonly hip: number; readonly knee: number }[])[],
  seatOffAt: number | null,
  seconds: number | null,
): Pick<MotionReport, 'peakHipExtensionNmPerKg' | 'peakKneeExtensionNmPerKg' | 'peakHipPlusKneeNmPerKg'> {
  if (seatOffAt === null || seconds === null) {
    return { peakHipExtensionNmPerKg: null, peakKneeExtensionNmPerKg: null, peakHipPlusKneeNmPerKg: null };
  }
  // Observer steps count from 1, the per-step arrays from 0.
  const first = seatOffAt - 1;
  const last = first + Math.round(seconds / PHYSICS.dt);
  const span = Math.max(1, Math.min(last - first + 1, Math.round(MOMENT_AVERAGE_SECONDS / PHYSICS.dt)));
  let hip = Number.NEGATIVE_INFINITY;
  let knee = Number.NEGATIVE_INFINITY;
  let sum = Number.NEGATIVE_INFINITY;
  for (const leg of extension) {
    const steps = leg.slice(first, last + 1);
    for (let i = 0; i + span <= steps.length; i++) {
      let h = 0;
      let k = 0;
      for (let j = i; j < i + span; j++) {
        h += steps[j]!.hip / span;
        k += steps[j]!.knee / span;
      }
      hip = Math.max(hip, h);
      knee = Math.max(knee, k);
      sum = Math.max(sum, h + k);
    }
  }
  return {
    peakHipExtensionNmPerKg: hip / TOTAL_MASS,
    peakKneeExtensionNmPerKg: knee / TOTAL_MASS,
    peakHipPlusKneeNmPerKg: sum / TOTAL_MASS,
  };
}

/** Whether a restored body, its muscle targets frozen, holds still for STABILITY_HOLD_SECONDS. Frees the world. */
function holdsStill(sw: SkeletonWorld): boolean {
  try {
    const before = sw.readPose();
    const steps = Math.round(STABILITY_HOLD_SECONDS / PHYSICS.dt);
    for (let i = 0; i < steps; i++) {
      sw.stepFrozen();
      if (sw.hipCenterHeight() < PHYSICS.fallenHipHeight) return false;
    }
    const after = sw.readPose();
    return BODY_BONES.every((name) => distance(before.get(name)!.position, after.get(name)!.position) <= STABILITY_DRIFT);
  } finally {
    sw.free();
  }
}

/** Whether a body whose motion is paused comes to rest where the pause caught it (see PAUSE_REST_SECONDS). Frees the world. */
function holdsPaused(sw: SkeletonWorld): boolean {
  try {
    const pausedHip = sw.hipCenterHeight();
    const steps = Math.round(STABILITY_HOLD_SECONDS / PHYSICS.dt);
    const restFrom = steps - Math.round(PAUSE_REST_SECONDS / PHYSICS.dt);
    let rest: RestWindow | null = null;
    for (let i = 0; i < steps; i++) {
      sw.step();
      if (sw.hipCenterHeight() < PHYSICS.fallenHipHeight) return false;
      if (i + 1 === restFrom) rest = new RestWindow(sw.state.pose);
      else if (rest !== null && !rest.holds(sw.state.pose)) return false;
    }
    return pausedHip - sw.hipCenterHeight() <= PAUSE_HIP_DROP;
  } finally {
    sw.free();
  }
}

/**
 * The seated start with no impulse and no motion (the muscles brace): its evaluation (it rests seated), then
 * simulated on to `seconds` in all, measuring every step from the settled start.
 */
function seated(rapier: Rapier, start: StartState, options: ProbeOptions, seconds: number) {
  let driftM = 0;
  let energyGainJ = 0;
  const initial = SkeletonWorld.restore(rapier, start.snapshot);
  const energyAtStart = initial.state.potentialEnergy();
  initial.free();
  const measure = (sw: SkeletonWorld) => {
    const now = sw.readPose();
    for (const name of BODY_BONES) driftM = Math.max(driftM, distance(start.bodies.get(name)!.position, now.get(name)!.position));
    energyGainJ = Math.max(energyGainJ, sw.state.potentialEnergy() - energyAtStart);
  };
  const result = evaluateGenome(rapier, start, noImpulseGenome(options.burst), {
    ...options,
    motion: false,
    observer: (_step, sw) => measure(sw),
    atEnd: (sw) => stepFor(sw, Math.max(0, seconds - sw.stepCount * PHYSICS.dt), () => measure(sw)),
  });
  const report: SeatedReport = { kind: 'seated', driftM, energyGainJ };
  return { result, report };
}
