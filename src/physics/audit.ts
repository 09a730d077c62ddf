/**
 * Physical invariants of an evaluation, measured through the real engine (`npm run
 * physics-audit`): mechanical energy per step, joint separation, joint-limit overshoot, ground
 * penetration and hip height; and the long-horizon checks a stander must survive (a minute of
 * simulation with no new impulse, chest pushes) and the seated start at rest.
 */
import type { Rapier } from './rapier';
import type { StartState } from './evaluate';
import { evaluateGenome } from './evaluate';
import { SkeletonWorld } from './skeletonWorld';
import type { BurstSettings, Genome } from '../core/genome';
import { burstSchedule } from '../core/genome';
import type { Propagation } from '../core/settings';
import { PHYSICS } from '../core/physicsModel';
import type { BodyPose, BoneName } from '../core/skeleton';
import { ARTICULATED_JOINTS, BODY_BONES, bodyOrigin, boneWorldPoint, transformPoint } from '../core/skeleton';
import { fitness, fitnessPoints } from '../core/fitness';
import { distance, jointAxisAngles, quatConjugate, quatMultiply } from '../core/math';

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
    energy += 0.5 * m * (v.x * v.x + v.y * v.y + v.z * v.z) + 0.5 * (w.x * iw[0]! + w.y * iw[1]! + w.z * iw[2]!) - m * PHYSICS.gravity * com.y;
  }
  return energy;
}

/** Potential energy (J) of the bodies, from y = 0. */
export function potentialEnergy(sw: SkeletonWorld): number {
  let energy = 0;
  for (const body of sw.bodies.values()) energy -= body.mass() * PHYSICS.gravity * body.worldCom().y;
  return energy;
}

/** Largest distance (m) between the two anchors of any joint (0 when every joint holds exactly). */
export function largestJointSeparation(bodies: ReadonlyMap<BoneName, BodyPose>): number {
  let worst = 0;
  for (const j of ARTICULATED_JOINTS) {
    const onParent = transformPoint(bodies.get(j.parentBody!)!, bodyOrigin(j.parentBody!), j.anchor);
    const onChild = transformPoint(bodies.get(j.child)!, bodyOrigin(j.child), j.anchor);
    worst = Math.max(worst, distance(onParent, onChild));
  }
  return worst;
}

/** Largest angle (rad) by which any joint axis is beyond its limit (0 when all are within). */
export function largestLimitOvershoot(bodies: ReadonlyMap<BoneName, BodyPose>): number {
  let worst = 0;
  for (const j of ARTICULATED_JOINTS) {
    const parent = bodies.get(j.parentBody!)!;
    const child = bodies.get(j.child)!;
    const angles = jointAxisAngles(quatMultiply(quatConjugate(parent.rotation), child.rotation));
    const axes = j.kind === 'hinge' ? 1 : 3;
    for (let a = 0; a < axes; a++) {
      const [min, max] = j.limits[a]!;
      worst = Math.max(worst, min - angles[a]!, angles[a]! - max);
    }
  }
  return worst;
}

/** What one evaluation did to the physical invariants. */
export interface EvaluationInvariants {
  readonly fitness: number;
  readonly status: string;
  readonly seconds: number;
  /** Largest one-step gain of mechanical energy after the last impulse (J). */
  readonly maxEnergyGainJ: number;
  readonly maxJointSeparationM: number;
  readonly maxLimitOvershootRad: number;
  /** Deepest point of any collision shape below the ground (m, positive = inside). */
  readonly maxPenetrationM: number;
  /** Highest centre of the two hip bones (m). */
  readonly peakHipHeightM: number;
  /** Whether the get-up reflex started while no sole corner was near the ground (null: it never started). */
  readonly reflexStartedAirborne: boolean | null;
}

export interface AuditOptions {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
}

function feetNearGround(bodies: ReadonlyMap<BoneName, BodyPose>): boolean {
  return fitnessPoints(bodies).feet.some((p) => p[1] < PHYSICS.footContactHeight);
}

/** Evaluates a genome as the evolution does, measuring the invariants at every step. */
export function auditEvaluation(
  rapier: Rapier,
  start: StartState,
  genome: Genome,
  options: AuditOptions,
  atEnd?: (sw: SkeletonWorld) => void,
): EvaluationInvariants {
  const schedule = burstSchedule(genome, options.burst);
  const lastImpulseStep = schedule.length ? Math.round(schedule[schedule.length - 1]!.time / PHYSICS.dt) : 0;
  let previousEnergy: number | null = null;
  let maxEnergyGainJ = 0;
  let maxJointSeparationM = 0;
  let maxLimitOvershootRad = 0;
  let maxPenetrationM = 0;
  let peakHipHeightM = 0;
  let reflexStartedAirborne: boolean | null = null;
  // The muscle model decides a step from the state after the one before: so does this check.
  let footNearBefore = feetNearGround(start.bodies);
  const result = evaluateGenome(rapier, start, genome, {
    ...options,
    observer: (step, sw) => {
      const bodies = sw.readPose();
      const energy = mechanicalEnergy(sw);
      // Step `step` has just been taken; impulses fire before the step of their index.
      if (previousEnergy !== null && step > lastImpulseStep + 1) maxEnergyGainJ = Math.max(maxEnergyGainJ, energy - previousEnergy);
      previousEnergy = energy;
      maxJointSeparationM = Math.max(maxJointSeparationM, largestJointSeparation(bodies));
      maxLimitOvershootRad = Math.max(maxLimitOvershootRad, largestLimitOvershoot(bodies));
      maxPenetrationM = Math.max(maxPenetrationM, -sw.state.lowestPoint());
      peakHipHeightM = Math.max(peakHipHeightM, fitnessPoints(bodies).hipCenter[1]);
      if (reflexStartedAirborne === null && sw.musclePhase !== 'brace') reflexStartedAirborne = !footNearBefore;
      footNearBefore = feetNearGround(bodies);
    },
    atEnd,
  });
  return {
    fitness: result.fitness,
    status: result.status,
    seconds: result.seconds,
    maxEnergyGainJ,
    maxJointSeparationM,
    maxLimitOvershootRad,
    maxPenetrationM,
    peakHipHeightM,
    reflexStartedAirborne,
  };
}

function feetPositions(sw: SkeletonWorld): [number, number, number][] {
  return (['L-Foot', 'R-Foot'] as const).map((n) => sw.bodyPose(n).position as [number, number, number]);
}

/** A stander simulated on with no new impulse. */
export interface HoldResult {
  readonly fitness: number;
  /** Ψ = 0 at the end of the hold. */
  readonly standing: boolean;
  /** Largest displacement of either foot over the hold (m). */
  readonly footDriftM: number;
  /** Deepest point of the soles below the ground at the end of the hold (m, positive = inside). */
  readonly soleDepthM: number;
}

function stepFor(sw: SkeletonWorld, seconds: number, each?: () => void): void {
  const steps = Math.round(seconds / PHYSICS.dt);
  for (let i = 0; i < steps; i++) {
    sw.step();
    each?.();
  }
}

/** Evaluates a genome, then simulates on for `seconds` with no new impulse. */
export function holdAfterEvaluation(rapier: Rapier, start: StartState, genome: Genome, options: AuditOptions, seconds: number): HoldResult {
  let held: HoldResult | null = null;
  evaluateGenome(rapier, start, genome, {
    ...options,
    atEnd: (sw) => {
      const feet = feetPositions(sw);
      let footDriftM = 0;
      stepFor(sw, seconds, () => {
        const now = feetPositions(sw);
        for (let k = 0; k < 2; k++) footDriftM = Math.max(footDriftM, distance(feet[k]!, now[k]!));
      });
      const pose = sw.readPose();
      const psi = fitness(pose, start.boxes).total;
      const soleDepthM = -Math.min(...fitnessPoints(pose).feet.map((p) => p[1]));
      held = { fitness: psi, standing: psi === 0, footDriftM, soleDepthM };
    },
  });
  return held!;
}

export const PUSH_DIRECTIONS = {
  forward: [0, 0, 1],
  backward: [0, 0, -1],
  left: [1, 0, 0],
  right: [-1, 0, 0],
} as const;
export type PushDirection = keyof typeof PUSH_DIRECTIONS;

/**
 * Evaluates a genome, waits `settle` seconds, pushes the chest (Spine3's centre) horizontally with
 * `impulse` N s and reports whether it still stands (Ψ = 0) `after` seconds later.
 */
export function pushAfterEvaluation(
  rapier: Rapier,
  start: StartState,
  genome: Genome,
  options: AuditOptions,
  push: { readonly impulse: number; readonly direction: PushDirection; readonly settle: number; readonly after: number },
): boolean {
  let standing = false;
  evaluateGenome(rapier, start, genome, {
    ...options,
    atEnd: (sw) => {
      stepFor(sw, push.settle);
      const chest = sw.bodies.get('Spine3')!;
      const centre = boneWorldPoint('Spine3', new Map([['Spine3', sw.bodyPose('Spine3')]]));
      const d = PUSH_DIRECTIONS[push.direction];
      chest.applyImpulseAtPoint(
        { x: d[0] * push.impulse, y: d[1] * push.impulse, z: d[2] * push.impulse },
        { x: centre[0], y: centre[1], z: centre[2] },
        true,
      );
      stepFor(sw, push.after);
      standing = fitness(sw.readPose(), start.boxes).total === 0;
    },
  });
  return standing;
}

/** The seated start with zero impulses for `seconds`: largest body displacement and potential-energy rise. */
export function seatedRest(rapier: Rapier, start: StartState, seconds: number): { driftM: number; energyGainJ: number } {
  const sw = SkeletonWorld.restore(rapier, start.snapshot);
  try {
    const e0 = potentialEnergy(sw);
    let driftM = 0;
    let energyGainJ = 0;
    stepFor(sw, seconds, () => {
      const now = sw.readPose();
      for (const name of BODY_BONES) driftM = Math.max(driftM, distance(start.bodies.get(name)!.position, now.get(name)!.position));
      energyGainJ = Math.max(energyGainJ, potentialEnergy(sw) - e0);
    });
    return { driftM, energyGainJ };
  } finally {
    sw.free();
  }
}
