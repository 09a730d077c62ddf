/**
 * One evaluation of one genome: restore the task's settled start (a world snapshot of the
 * settled pose at rest, its seat included), fire the bursts of Eq. 1, simulate until every body has been static for 5 s
 * (section 3), then score Ψ (Eqs. 2-4).
 */
import type { Rapier } from './rapier';
import type { WorldSnapshot } from './skeletonWorld';
import { SkeletonWorld } from './skeletonWorld';
import { PHYSICS } from './model';
import type { BodyPose, BoneName, Box, BurstSettings, FitnessBoxes, FitnessTerms, Genome } from '../core/body';
import type { Task } from '../core/task';
import { placedStart, seatBox } from '../core/task';
import {
  POSE_FLOATS,
  WORST_FITNESS,
  bone,
  boxesForSeat,
  burstSchedule,
  descendants,
  fitness,
  fitnessPoints,
  motionPlan,
  poseList,
} from '../core/body';
import type { EvaluationOutcome, EvaluationStatus, Propagation } from '../core/run';

export interface EvaluationResult {
  /** Ψ, or WORST_FITNESS when the skeleton never rested or blew up. */
  readonly fitness: number;
  readonly terms: FitnessTerms | null;
  readonly status: EvaluationStatus;
  readonly steps: number;
  /** Simulated seconds until rest (or the cap). */
  readonly seconds: number;
  /** Body transforms at the end of the evaluation, in BODY_BONES order. */
  readonly bodies: BodyPose[];
}

/** What the evolution loop keeps of an evaluation (drops the step count). */
export function toOutcome(r: EvaluationResult): EvaluationOutcome {
  return { fitness: r.fitness, status: r.status, seconds: r.seconds, bodies: r.bodies };
}

/** Called after every physics step with the step index, for recording or drawing. */
export type StepObserver = (step: number, world: SkeletonWorld) => void;

/** One bone's part of an impulse: `fraction` of it acts on `bone`. */
export interface ImpulseShare {
  readonly bone: BoneName;
  readonly fraction: number;
}

/**
 * How an impulse of Eq. 1 on `target` is shared out: with `bone` propagation all of it acts on
 * the target; with `subtree` (section 2: a force on a bone also acts on its forward sequence φ)
 * it is shared over φ(target), the target included, in proportion to each bone's mass. The
 * fractions sum to 1, so the total momentum changes by the impulse either way.
 */
export function impulseShares(target: BoneName, propagation: Propagation): ImpulseShare[] {
  if (propagation === 'bone') return [{ bone: target, fraction: 1 }];
  const bones = descendants(target);
  const mass = bones.reduce((sum, b) => sum + bone(b).mass, 0);
  return bones.map((b) => ({ bone: b, fraction: bone(b).mass / mass }));
}

/** Applies an upward impulse (N s) to the world, each share at its bone's reported point. */
export function applySharedImpulse(world: SkeletonWorld, shares: readonly ImpulseShare[], impulse: number): void {
  for (const share of shares) world.applyUpwardImpulse(share.bone, impulse * share.fraction);
}

/** A task's settled start state, computed once per engine and task and reused by every evaluation. */
export interface StartState {
  /** The task the start is of. */
  readonly task: Task;
  /** The body's strength (a share of every joint's and of the power peak): its brace settled the start. */
  readonly strength: number;
  /** The task's seat in the world, or null (seatBox). */
  readonly seat: Box | null;
  readonly bodies: ReadonlyMap<BoneName, BodyPose>;
  /** A world in the settled pose, at rest: every evaluation restores it instead of building one. */
  readonly snapshot: WorldSnapshot;
  readonly boxes: FitnessBoxes;
  /** Ψ of the seated start (what "not standing at all" scores). */
  readonly seatedFitness: number;
}

/**
 * The task's start for a body of `strength`: its pose placed on the ground (on its seat, if it
 * has one) and settled, braced, for PHYSICS.settleSeconds.
 */
export function settleStart(rapier: Rapier, task: Task, strength = 1): StartState {
  const seat = seatBox(task);
  const sw = SkeletonWorld.create(rapier, placedStart(task), seat, strength);
  const steps = Math.round(PHYSICS.settleSeconds / PHYSICS.dt);
  for (let i = 0; i < steps; i++) sw.step();
  const bodies = sw.readPose();
  sw.free();
  // The start is the settled pose at rest (zero velocities, no contact history): a world built
  // once in that pose is saved, and every evaluation restores it.
  const fresh = SkeletonWorld.create(rapier, bodies, seat, strength);
  const snapshot = fresh.snapshot();
  fresh.free();
  const hip = fitnessPoints(bodies).hipCenter;
  const boxes = boxesForSeat([hip[0], 0, hip[2]], task.boxes);
  return { task, strength, seat, bodies, snapshot, boxes, seatedFitness: fitness(bodies, boxes).total };
}

export interface EvaluateOptions {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  readonly observer?: StepObserver;
  /** Called with the world once the evaluation has ended, before it is freed (tests, recording). */
  readonly atEnd?: (world: SkeletonWorld) => void;
  /**
   * False: the muscles only brace, whatever the motion genes say (the seated start's own rest,
   * which the audit and the tests check with no impulse and no motion). Default true.
   */
  readonly motion?: boolean;
}

export function evaluateGenome(rapier: Rapier, start: StartState, genome: Genome, options: EvaluateOptions): EvaluationResult {
  const sw = SkeletonWorld.restore(rapier, start.snapshot);
  try {
    const result = runEvaluation(sw, start, genome, options);
    options.atEnd?.(sw);
    return result;
  } finally {
    sw.free();
  }
}

function runEvaluation(sw: SkeletonWorld, start: StartState, genome: Genome, options: EvaluateOptions): EvaluationResult {
  const sites = options.burst.sites;
  const taskSites = start.task.burstSites;
  // A genome laid out for another task's bursts would be read as this one's: refused.
  if (sites.length !== taskSites.length || sites.some((name, i) => name !== taskSites[i])) {
    throw new Error(
      `the burst's sites (${sites.join(', ') || 'none'}) are not those of task ${start.task.name} (${taskSites.join(', ') || 'none'})`,
    );
  }
  const dt = PHYSICS.dt;
  const schedule = burstSchedule(genome, options.burst).map((s) => ({
    step: Math.round(s.time / dt),
    shares: impulseShares(s.bone, options.propagation),
    impulse: s.impulse,
  }));
  const lastImpulseStep = schedule.length ? schedule[schedule.length - 1]!.step : 0;
  if (options.motion !== false) sw.perform(motionPlan(genome, options.burst), start.task.seat !== null);
  const restSteps = Math.round(PHYSICS.restDuration / dt);
  const maxSteps = Math.round(PHYSICS.maxSimulatedSeconds / dt);
  const rest = new RestWindow(sw.state.pose);

  let next = 0;
  let status: EvaluationStatus = 'timeout';
  let step = 0;
  while (step < maxSteps) {
    while (next < schedule.length && schedule[next]!.step <= step) {
      const s = schedule[next++]!;
      applySharedImpulse(sw, s.shares, s.impulse);
    }
    sw.step();
    step++;
    options.observer?.(step, sw);
    if (!rest.finite(sw.state.pose)) {
      status = 'non-finite';
      break;
    }
    // The window opens after the last impulse at the earliest.
    if (step <= lastImpulseStep || !rest.holds(sw.state.pose)) rest.open(sw.state.pose, step);
    else if (step - rest.openedAt >= restSteps) {
      status = 'rest';
      break;
    }
  }
  const bodies = sw.readPose();
  if (status !== 'rest') {
    return { fitness: WORST_FITNESS, terms: null, status, steps: step, seconds: step * dt, bodies: bodyList(bodies) };
  }
  const terms = fitness(bodies, start.boxes);
  return { fitness: terms.total, terms, status, steps: step, seconds: step * dt, bodies: bodyList(bodies) };
}

function bodyList(bodies: ReadonlyMap<BoneName, BodyPose>): BodyPose[] {
  return poseList(bodies);
}

/**
 * The rest rule (section 3, "fully static for 5 seconds"): the pose of every body when the
 * window opened, against which each step's pose is compared. Movement is measured from the
 * window's start, not step by step, so slow creep cannot add up unseen.
 */
export class RestWindow {
  private readonly anchor: Float64Array;
  openedAt = 0;
  /** cos(restAngular / 2): |q_a · q_b| below it means the body turned more than restAngular. */
  private static readonly cosHalfAngle = Math.cos(PHYSICS.restAngular / 2);

  constructor(pose: Float64Array) {
    this.anchor = Float64Array.from(pose);
  }

  open(pose: Float64Array, step: number): void {
    this.anchor.set(pose);
    this.openedAt = step;
  }

  /** Every body within restLinear (m) and restAngular (rad) of where it was when the window opened. */
  holds(pose: Float64Array): boolean {
    const a = this.anchor;
    const limit = PHYSICS.restLinear * PHYSICS.restLinear;
    for (let o = 0; o < pose.length; o += POSE_FLOATS) {
      const dx = pose[o]! - a[o]!;
      const dy = pose[o + 1]! - a[o + 1]!;
      const dz = pose[o + 2]! - a[o + 2]!;
      if (dx * dx + dy * dy + dz * dz > limit) return false;
      const dot = pose[o + 3]! * a[o + 3]! + pose[o + 4]! * a[o + 4]! + pose[o + 5]! * a[o + 5]! + pose[o + 6]! * a[o + 6]!;
      if (Math.abs(dot) < RestWindow.cosHalfAngle) return false;
    }
    return true;
  }

  finite(pose: Float64Array): boolean {
    for (let i = 0; i < pose.length; i++) if (!Number.isFinite(pose[i]!)) return false;
    return true;
  }
}
