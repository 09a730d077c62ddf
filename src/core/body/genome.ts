/**
 * The genome: for every active bone j ∈ A_B, a burst of χ vertical upward impulses ξ^κ_j (N s)
 * at times τ_j + κΔt (section 3, Eq. 1), laid out per active bone as [τ_j, ξ^1_j, …, ξ^χ_j];
 * then the motion genes (motion.ts): the key poses, stance, timings and efforts of the get-up.
 */
import type { Genome, Rng } from '../search';
import type { BoneName } from './bones';
import { ACTIVE_BONES } from './bones';
import type { MotionPlan } from './motion';
import { MOTION_GENES, decodeMotion } from './motion';

export interface BurstSettings {
  /** χ: impulses per burst. */
  readonly count: number;
  /** Δt: time between the impulses of a burst (s). */
  readonly interval: number;
  /** Latest burst start τ (s); τ_j is a gene in [0, maxStart]. */
  readonly maxStart: number;
  /** Multiplies every impulse interval (1 = the table below; 0 = zero forces). */
  readonly impulseScale: number;
  /** A_B: the bones the bursts act on, in Table 1 order (the task's; none: the muscles alone, no impulse gene). */
  readonly sites: readonly BoneName[];
  /**
   * The task's own intervals [min, max] of motion genes, by gene name, where they differ from
   * MOTION_GENES' (absent: none differ). With the sites, the burst settings say what every gene
   * of a genome is and where it may lie.
   */
  readonly motionIntervals?: MotionIntervals;
}

/** Intervals [min, max] of motion genes by name (a task's, see BurstSettings.motionIntervals). */
export type MotionIntervals = Readonly<Record<string, readonly [number, number]>>;

/**
 * χ = 10 impulses Δt = 0.1 s apart: a burst acts for about a second, long enough to lift the
 * body over its feet rather than throw it (a throw lands chaotically; see docs/model.md, "Forces").
 */
export const DEFAULT_BURST: BurstSettings = { count: 10, interval: 0.1, maxStart: 0.3, impulseScale: 1, sites: ACTIVE_BONES };

export type { Genome };

export function genesPerBone(burst: BurstSettings): number {
  return 1 + burst.count;
}

/** Genes of Eq. 1's impulses; the motion genes follow them. */
export function impulseGeneCount(burst: BurstSettings): number {
  return burst.sites.length * genesPerBone(burst);
}

export function genomeLength(burst: BurstSettings): number {
  return impulseGeneCount(burst) + MOTION_GENES.length;
}

/** What a genome's motion genes decide. */
export function motionPlan(genome: Genome, burst: BurstSettings): MotionPlan {
  return decodeMotion(genome, impulseGeneCount(burst));
}

/**
 * Feasible interval [α_j, β_j] of one impulse ξ^κ_j per active bone (N s), section 4. The trunk
 * carries the lift; the arms' intervals are small because an arm weighs 4 kg and a few N s
 * already fling it. Bursts lift, they do not throw: with every impulse at β_j at once (about
 * 830 N s in a second against the body's weight of 700 N) the hips rise to about 2.1 m, and a
 * random burst lifts them at most to standing height. The lower bounds make every burst lift
 * the seated body: a burst too weak to lift at all leaves the body seated, which scores better
 * than a lift that fails (Ψ about 1.5 against 2 to 3), a trap the search would climb into.
 */
export const IMPULSE_INTERVALS: Readonly<Partial<Record<BoneName, readonly [number, number]>>> = {
  'Spine1': [7, 11.5],
  'Spine2': [31, 50.5],
  'Spine3': [12.5, 20.5],
  'L-Clavicle': [0.42, 0.7],
  'R-Clavicle': [0.42, 0.7],
  'L-UpperArm': [0.28, 0.46],
  'R-UpperArm': [0.28, 0.46],
  'L-LowerArm': [0.2, 0.32],
  'R-LowerArm': [0.2, 0.32],
  'L-Hand': [0.08, 0.14],
  'R-Hand': [0.08, 0.14],
};

/** [α_j, β_j] (N s) for one impulse of a bone's burst, scaled by burst.impulseScale. */
export function impulseInterval(name: BoneName, burst: BurstSettings): [number, number] {
  const [alpha, beta] = IMPULSE_INTERVALS[name] ?? [0, 0];
  return [alpha * burst.impulseScale, beta * burst.impulseScale];
}

/** Feasible interval [α_j, β_j] of every gene: seconds for τ_j, N s for the impulses. */
export function geneBounds(burst: BurstSettings): { readonly min: number[]; readonly max: number[] } {
  const min: number[] = [];
  const max: number[] = [];
  for (const name of burst.sites) {
    min.push(0);
    max.push(burst.maxStart);
    const [alpha, beta] = impulseInterval(name, burst);
    for (let k = 0; k < burst.count; k++) {
      min.push(alpha);
      max.push(beta);
    }
  }
  for (const gene of MOTION_GENES) {
    const own = burst.motionIntervals?.[gene.name];
    min.push(own ? own[0] : gene.min);
    max.push(own ? own[1] : gene.max);
  }
  return { min, max };
}

/** Initial genome, uniform in the feasible intervals (section 4). */
export function randomGenome(rng: Rng, burst: BurstSettings): number[] {
  const { min, max } = geneBounds(burst);
  return min.map((lo, i) => rng.uniform(lo, max[i]!));
}

/**
 * The reference motion: the get-up script every genome ran before the motion genes (seated
 * gather that only holds the seat, SQUAT_POSE at once, a 2 s rise at 0.6 of the strength into the
 * zero pose), as gene values inside the intervals. Tests and probes that set impulses by hand
 * use it, so that what they measure does not depend on a random motion.
 */
export const REFERENCE_MOTION: Readonly<Record<string, number>> = {
  'gather.Spine2.x': 0.05,
  'gather.Spine3.x': 0.05,
  'gather.L-Hip.x': -2.3,
  'gather.R-Hip.x': -2.3,
  'gather.L-Knee.x': 1.9,
  'gather.R-Knee.x': 1.9,
  'gather.L-Ankle.x': 0.75,
  'gather.R-Ankle.x': 0.75,
  'gather.L-Shoulder.x': -0.6,
  'gather.R-Shoulder.x': -0.6,
  'gather.L-Elbow.x': -0.5,
  'gather.R-Elbow.x': -0.5,
  'crouch.Spine2.x': 0.35,
  'crouch.Spine3.x': 0.35,
  'crouch.pelvisTilt': 0.4,
  'crouch.L-Knee.x': 1.6,
  'crouch.R-Knee.x': 1.6,
  'crouch.L-Ankle.x': -0.5,
  'crouch.R-Ankle.x': -0.5,
  'crouch.L-Shoulder.x': -0.8,
  'crouch.R-Shoulder.x': -0.8,
  'crouch.L-Elbow.x': 0,
  'crouch.R-Elbow.x': 0,
  'gather.start': 0.6,
  'gather.seconds': 0.5,
  'gather.effort': 0.5,
  'crouch.seconds': 0.05,
  'crouch.hold': 0.3,
  'crouch.effort': 0.6,
  'rise.seconds': 2,
  'rise.effort': 0.6,
};

/** The motion genes of the reference motion (0 where the table has none: the standing value). */
export function referenceMotionGenes(): number[] {
  return MOTION_GENES.map((g) => REFERENCE_MOTION[g.name] ?? 0);
}

/** A genome with no impulse at all and the reference motion. */
export function noImpulseGenome(burst: BurstSettings): number[] {
  return [...new Array<number>(impulseGeneCount(burst)).fill(0), ...referenceMotionGenes()];
}

/**
 * Height (m) that no part of a skeleton reaches under any burst within the intervals
 * (IMPULSE_INTERVALS): the strongest burst lifts its highest point to about 2.9 m, a standing
 * skeleton's is 1.74 m (tests/credibility.test.ts checks both). The page frames the view up to
 * it, so a thrown skeleton never leaves the picture.
 */
export const BURST_CEILING = 3;

/**
 * The strongest burst the intervals allow: every impulse at β_j, every bone's burst at τ = 0, so
 * all of them act together. It bounds how high a skeleton can be thrown.
 */
export function strongestGenome(burst: BurstSettings): number[] {
  const { max } = geneBounds(burst);
  const impulses = max.slice(0, impulseGeneCount(burst)).map((beta, i) => (i % genesPerBone(burst) === 0 ? 0 : beta));
  return [...impulses, ...referenceMotionGenes()];
}

/** One impulse of a schedule. */
export interface ScheduledImpulse {
  /** s after the start of the evaluation */
  readonly time: number;
  readonly bone: BoneName;
  /** N s, upward */
  readonly impulse: number;
}

/** Eq. 1: the impulses of every burst, sorted by time (ties keep Table 1 order). */
export function burstSchedule(genome: Genome, burst: BurstSettings): ScheduledImpulse[] {
  if (genome.length !== genomeLength(burst)) throw new Error(`a genome has ${genomeLength(burst)} genes, got ${genome.length}`);
  const out: ScheduledImpulse[] = [];
  const per = genesPerBone(burst);
  burst.sites.forEach((name, j) => {
    const start = genome[j * per]!;
    for (let k = 1; k <= burst.count; k++) {
      const impulse = genome[j * per + k]!;
      if (impulse > 0) out.push({ time: start + k * burst.interval, bone: name, impulse });
    }
  });
  return out.sort((a, b) => a.time - b.time);
}

/** Sum of all impulses of a genome (N s). */
export function totalImpulse(genome: Genome, burst: BurstSettings): number {
  return burstSchedule(genome, burst).reduce((sum, s) => sum + s.impulse, 0);
}
