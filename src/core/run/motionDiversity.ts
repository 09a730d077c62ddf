/**
 * Motion diversity over the best standers of many seeds (`npm run experiment`): whether two runs
 * really move differently, and how natural the motions are (time in the air, impulse received,
 * static stability). Pure: it works on what the motion probe measured (src/physics/audit.ts).
 */
import type { Posture } from '../body';
import { motionDistance, postureDistance } from '../body';
import { median } from './statistics';

/** What the motion probe measured of one stander (the fields the summary reads). */
export interface StanderMotion {
  readonly seed: number;
  readonly airborneSeconds: number;
  readonly totalImpulseNs: number;
  readonly riseSeconds: number | null;
  /** From seat-off (the hip centre 2 cm above its start) to upright (s), and the trunk's largest angle from the vertical (rad). */
  readonly seatOffToUprightSeconds: number | null;
  readonly peakTrunkFlexionRad: number;
  /** Peak extension moments from seat-off to upright (N m/kg; null: not measured): hip, knee, and the two in one leg at once. */
  readonly peakHipExtensionNmPerKg: number | null;
  readonly peakKneeExtensionNmPerKg: number | null;
  readonly peakHipPlusKneeNmPerKg: number | null;
  readonly finalPosture: Posture;
  /** Postures over the first 1.5 s of the rise (from where the muscles begin it) and of the lift (from where the hips first pass 0.5 m). */
  readonly risePostures: readonly Posture[];
  readonly liftPostures: readonly Posture[];
  readonly stabilityPoints: number;
  readonly stablePoints: number;
  /** Of the same points, how many came to rest with the motion paused there (from the crouch on, the reflex balancing). */
  readonly pausedStablePoints: number;
  readonly peakMotorPowerBoundW: number;
}

export interface MotionDiversity {
  /** Best standers compared (one per solved seed). */
  readonly standers: number;
  /** Median and largest pairwise RMS distance of the final postures (m). */
  readonly finalPoseMedianM: number | null;
  readonly finalPoseMaxM: number | null;
  /** Median pairwise RMS distance of the rises, aligned where the muscles begin the rise, over 1.5 s (m). */
  readonly riseMedianM: number | null;
  /** The same of the lifts, aligned where the hip centre first passes 0.5 m (what the rise figure was before 2026-12-24): the bursts' lift and the crouch (m). */
  readonly liftMedianM: number | null;
  /** Fastest and slowest rise (s) and the span between them. */
  readonly riseSecondsMin: number | null;
  readonly riseSecondsMax: number | null;
  readonly riseSecondsSpan: number | null;
  /** Median time from seat-off to upright (s) and median peak trunk flexion (rad): sit-to-stand's figures. */
  readonly seatOffToUprightMedianSeconds: number | null;
  readonly peakTrunkFlexionMedianRad: number | null;
  /** Medians of the standers' peak hip and knee extension moments and of their sum in one leg (N m/kg). */
  readonly peakHipExtensionMedianNmPerKg: number | null;
  readonly peakKneeExtensionMedianNmPerKg: number | null;
  readonly peakHipPlusKneeMedianNmPerKg: number | null;
  /** Median time with no part touching the ground (s) and median total impulse (N s). */
  readonly airborneMedianSeconds: number | null;
  readonly impulseMedianNs: number | null;
  /** Share of the get-up points, over all standers, at which frozen muscle targets hold the body still. */
  readonly staticStabilityShare: number | null;
  /** The share of the same points at which the paused motion (key poses held, the reflex from the crouch on) comes to rest. */
  readonly pausedStabilityShare: number | null;
  /** Highest motor power bound over the standers' evaluations (W). */
  readonly peakMotorPowerBoundW: number | null;
}

function pairwise<T>(items: readonly T[], measure: (a: T, b: T) => number): number[] {
  const out: number[] = [];
  for (let i = 0; i < items.length; i++) for (let j = i + 1; j < items.length; j++) out.push(measure(items[i]!, items[j]!));
  return out.filter((d) => Number.isFinite(d));
}

const medianOrNull = (values: readonly number[]) => (values.length ? median(values) : null);

/** The values `read` gives of the standers, leaving out those it has none of. */
const measured = (standers: readonly StanderMotion[], read: (s: StanderMotion) => number | null): number[] =>
  standers.flatMap((s) => {
    const v = read(s);
    return v === null ? [] : [v];
  });

export function motionDiversity(standers: readonly StanderMotion[]): MotionDiversity {
  const finals = pairwise(standers, (a, b) => postureDistance(a.finalPosture, b.finalPosture));
  const rising = standers.filter((s) => s.risePostures.length > 0);
  const rises = pairwise(rising, (a, b) => motionDistance(a.risePostures, b.risePostures));
  const lifted = standers.filter((s) => s.liftPostures.length > 0);
  const lifts = pairwise(lifted, (a, b) => motionDistance(a.liftPostures, b.liftPostures));
  const durations = standers.flatMap((s) => (s.riseSeconds === null ? [] : [s.riseSeconds]));
  const points = standers.reduce((sum, s) => sum + s.stabilityPoints, 0);
  const stable = standers.reduce((sum, s) => sum + s.stablePoints, 0);
  const pausedStable = standers.reduce((sum, s) => sum + s.pausedStablePoints, 0);
  return {
    standers: standers.length,
    finalPoseMedianM: medianOrNull(finals),
    finalPoseMaxM: finals.length ? Math.max(...finals) : null,
    riseMedianM: medianOrNull(rises),
    liftMedianM: medianOrNull(lifts),
    riseSecondsMin: durations.length ? Math.min(...durations) : null,
    riseSecondsMax: durations.length ? Math.max(...durations) : null,
    riseSecondsSpan: durations.length ? Math.max(...durations) - Math.min(...durations) : null,
    seatOffToUprightMedianSeconds: medianOrNull(measured(standers, (s) => s.seatOffToUprightSeconds)),
    peakTrunkFlexionMedianRad: medianOrNull(standers.map((s) => s.peakTrunkFlexionRad)),
    peakHipExtensionMedianNmPerKg: medianOrNull(measured(standers, (s) => s.peakHipExtensionNmPerKg)),
    peakKneeExtensionMedianNmPerKg: medianOrNull(measured(standers, (s) => s.peakKneeExtensionNmPerKg)),
    peakHipPlusKneeMedianNmPerKg: medianOrNull(measured(standers, (s) => s.peakHipPlusKneeNmPerKg)),
    airborneMedianSeconds: medianOrNull(standers.map((s) => s.airborneSeconds)),
    impulseMedianNs: medianOrNull(standers.map((s) => s.totalImpulseNs)),
    staticStabilityShare: points ? stable / points : null,
    pausedStabilityShare: points ? pausedStable / points : null,
    peakMotorPowerBoundW: standers.length ? Math.max(...standers.map((s) => s.peakMotorPowerBoundW)) : null,
  };
}

/** The motion diversity of one block of consecutive seeds. */
export interface BlockDiversity extends MotionDiversity {
  /** The block's first and last seed (inclusive), of the seeds the experiment ran. */
  readonly firstSeed: number;
  readonly lastSeed: number;
}

/**
 * Motion diversity per block of `blockSize` consecutive seeds of `seeds` (in the order given): a
 * floor that holds on one block only is not a property of the method, so each block is checked
 * on its own. Standers of seeds outside `seeds` are ignored.
 */
export function motionDiversityByBlock(standers: readonly StanderMotion[], seeds: readonly number[], blockSize = 10): BlockDiversity[] {
  const blocks: BlockDiversity[] = [];
  for (let start = 0; start < seeds.length; start += blockSize) {
    const block = seeds.slice(start, start + blockSize);
    const inBlock = new Set(block);
    blocks.push({
      firstSeed: block[0]!,
      lastSeed: block[block.length - 1]!,
      ...motionDiversity(standers.filter((s) => inBlock.has(s.seed))),
    });
  }
  return blocks;
}
