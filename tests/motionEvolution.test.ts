/**
 * The motion is evolution's result, through the real engine (issue 16): random genomes seldom
 * stand, a short run of the paper's operators brings one seed to all standing, the best standers
 * of two seeds move differently, and the evolved motion keeps the physical invariants and a
 * person's power, holds a minute and survives small pushes.
 */
import { FLOOR_SIT } from '../src/core/task';
import { beforeAll, describe, expect, it } from 'vitest';
import type { Rapier } from '../src/physics/rapier';
import type { StartState } from '../src/physics/evaluate';
import { evaluateGenome } from '../src/physics/evaluate';
import { startEngine } from '../src/physics/engine';
import { TEST_ENGINE } from './testEngine';
import type { HoldReport, InvariantsReport, MotionReport, PushDirection, PushReport } from '../src/physics/audit';
import { PUSH_DIRECTIONS, runProbe } from '../src/physics/audit';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';
import { DEFAULT_BURST, motionDistance, postureDistance, randomGenome } from '../src/core/body';
import type { Genome } from '../src/core/body';
import { DEFAULT_SETTINGS, runEvolution } from '../src/core/run';
import { Rng } from '../src/core/search';
import { PHYSICS } from '../src/physics/model';

let rapier: Rapier;
let start: StartState;
const options = { burst: DEFAULT_BURST, propagation: 'subtree' as const };

beforeAll(async () => {
  const engine = await startEngine(TEST_ENGINE);
  rapier = engine.rapier;
  start = engine.startFor(FLOOR_SIT);
});

/** The best skeleton of the last generation of a default run of `seed` (all standing if solved). */
async function bestOfRun(seed: number, maxGenerations: number): Promise<{ solved: boolean; genome: Genome; generations: number }> {
  const evaluator = await InProcessEvaluator.create(TEST_ENGINE, DEFAULT_BURST, 'subtree');
  const result = await runEvolution({ ...DEFAULT_SETTINGS, seed, maxGenerations }, evaluator);
  const last = result.history.at(-1)!;
  return { solved: result.solved, genome: result.genomes.at(-1)![last.best - 1]!, generations: result.generations };
}

describe('random genomes', () => {
  it('of 40 uniform random genomes at most 20 % stand (the audit measures 200: under 10 %), and some do not', () => {
    // Seed 7: the seed of the tests' random stander (tests/standers.ts), so that one of the 40 is known to stand.
    const rng = new Rng(7);
    const fitness = Array.from({ length: 40 }, () => evaluateGenome(rapier, start, randomGenome(rng, DEFAULT_BURST), options).fitness);
    const standing = fitness.filter((f) => f === 0).length;
    expect(standing).toBeLessThanOrEqual(8);
    expect(standing).toBeGreaterThan(0);
    expect(standing).toBeLessThan(40);
  });
});

describe('evolution shapes the get-up', () => {
  let first: Awaited<ReturnType<typeof bestOfRun>>;
  let second: Awaited<ReturnType<typeof bestOfRun>>;

  beforeAll(async () => {
    // Seeds 3 and 6. The search selects for standing at rest, not for pushes: of the best
    // standers of seeds 1..30, none falls from 20 N s (format 8, the stance's weight kept over
    // the ankles), where format 7 had two fall backward and format 6 one forward; the physics
    // audit reports its seeds' (docs/figures.md).
    first = await bestOfRun(3, 10);
    second = await bestOfRun(6, 10);
  }, 600_000);

  it('a short run of the paper operators brings seeds 3 and 6 to all standing', () => {
    expect(first.solved).toBe(true);
    expect(second.solved).toBe(true);
  });

  it('the best standers of two seeds end in different postures and rise differently', () => {
    const a = runProbe(rapier, start, first.genome, options, { kind: 'motion' }).report as MotionReport;
    const b = runProbe(rapier, start, second.genome, options, { kind: 'motion' }).report as MotionReport;
    expect(a.fitness).toBe(0);
    expect(b.fitness).toBe(0);
    // The floors are medians over 20 seeds (5 cm, 15 cm); one pair must at least show a difference of that order.
    expect(postureDistance(a.finalPosture, b.finalPosture)).toBeGreaterThan(0.02);
    expect(a.risePostures.length).toBeGreaterThan(0);
    expect(motionDistance(a.risePostures, b.risePostures)).toBeGreaterThan(0.05);
    // The lift is another window of the same motions (from the hips first passing 0.5 m), not the rise's.
    expect(a.liftPostures.length).toBe(a.risePostures.length);
    expect(motionDistance(a.liftPostures, a.risePostures)).toBeGreaterThan(0.02);
  });

  it("the evolved motion keeps the invariants, and the muscles stay within a person's power", () => {
    for (const genome of [first.genome, second.genome]) {
      const r = runProbe(rapier, start, genome, options, { kind: 'invariants' }).report as InvariantsReport;
      expect(r.fitness).toBe(0);
      expect(r.maxEnergyGainJ).toBeLessThan(100);
      expect(r.maxJointSeparationM).toBeLessThan(0.05);
      expect((r.maxLimitOvershootRad * 180) / Math.PI).toBeLessThan(5);
      expect(r.maxPenetrationM).toBeLessThan(0.02);
      expect(r.reflexStartedAirborne).toBe(false);
      expect(r.peakMotorPowerBoundW).toBeGreaterThan(0);
      expect(r.peakMotorPowerBoundW).toBeLessThanOrEqual(PHYSICS.muscle.peakPowerW + 1e-6);
      // The bound is the governor's own figure; the body's energy, read from the engine, is not:
      // after the last impulse it may rise no faster than the muscles are allowed to work.
      expect(r.peakEnergyRateW).toBeGreaterThan(0);
      expect(r.peakEnergyRateW).toBeLessThanOrEqual(PHYSICS.muscle.peakPowerW);
    }
  });

  it('the evolved standers hold 60 s with their feet within 1 cm', () => {
    for (const genome of [first.genome, second.genome]) {
      const hold = runProbe(rapier, start, genome, options, { kind: 'hold', seconds: 60 }).report as HoldReport;
      expect(hold.fitnessBefore).toBe(0);
      expect(hold.fitness).toBe(0);
      expect(hold.footDriftM).toBeLessThan(0.01);
      expect(hold.footDriftPastHeldAtS).toBeNull();
    }
  });

  it.each(Object.keys(PUSH_DIRECTIONS) as PushDirection[])('the evolved standers survive a 20 N s push on the chest, %s', (direction) => {
    for (const genome of [first.genome, second.genome]) {
      const push = runProbe(rapier, start, genome, options, { kind: 'push', impulse: 20, direction, settle: 3, after: 10 })
        .report as PushReport;
      expect(push.fitnessBefore).toBe(0);
      expect(push.fitness).toBe(0);
    }
  });
});
