import { describe, expect, it } from 'vitest';
import type { EvaluationOutcome, EvaluationRequest, Evaluator } from '../src/core/run';
import { burstForSettings, runEvolution } from '../src/core/run';
import { DEFAULT_SETTINGS } from '../src/core/settings';
import { BODY_BONES, SEATED_POSE, poseOnGround } from '../src/core/skeleton';
import { DEFAULT_BURST, geneBounds } from '../src/core/genome';

const seated = poseOnGround(SEATED_POSE);
const bodies = BODY_BONES.map((n) => seated.get(n)!);
const { min, max } = geneBounds(DEFAULT_BURST);
/** Total impulse of a genome in the middle of every gene range. */
const TARGET = min.reduce((sum, lo, i) => sum + (lo + max[i]!) / 2, 0);

/**
 * A stand-in for physics that scores a genome by its total impulse's distance from a target:
 * it tests the loop's bookkeeping, not physics (tests/physics.test.ts does that).
 */
class TargetEvaluator implements Evaluator {
  calls: number[][] = [];
  async evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    this.calls.push(requests.map((r) => r.index));
    return requests.map((r) => {
      const total = r.genome.reduce((a, b) => a + b, 0);
      const fitness = Math.max(0, Math.abs(total - TARGET) - 40) / 1000;
      return { fitness, status: 'rest', seconds: 6, bodies };
    });
  }
}

describe('the evolution loop', () => {
  it('simulates only skeletons whose impulses changed and stops when all stand', async () => {
    const evaluator = new TargetEvaluator();
    const result = await runEvolution({ ...DEFAULT_SETTINGS, seed: 3, maxGenerations: 200 }, evaluator);
    expect(evaluator.calls[0]).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 8, 9]);
    result.history.slice(1).forEach((row, g) => {
      const prev = result.history[g]!;
      // Exactly the skeletons replaced after the previous generation are simulated again.
      expect([...evaluator.calls[g + 1]!].sort((a, b) => a - b)).toEqual(prev.replaced.map((i) => i - 1).sort((a, b) => a - b));
      expect(row.generation).toBe(g + 2);
    });
    expect(result.evaluations).toBe(evaluator.calls.flat().length);
    expect(result.solved).toBe(true);
    expect(result.history.at(-1)!.standing).toBe(10);
    expect(result.generations).toBe(result.history.length);
    expect(result.firstStandingGeneration).toBe(result.history.findIndex((r) => r.standing > 0) + 1);
    expect(result.final).toHaveLength(10);
    expect(Object.keys(result.final[0]!.bones)).toHaveLength(20);
  });

  it('gives the same result for the same seed and stops at the generation limit', async () => {
    const a = await runEvolution({ ...DEFAULT_SETTINGS, seed: 5, maxGenerations: 3 }, new TargetEvaluator());
    const b = await runEvolution({ ...DEFAULT_SETTINGS, seed: 5, maxGenerations: 3 }, new TargetEvaluator());
    expect(a).toEqual(b);
    expect(a.generations).toBeLessThanOrEqual(3);
  });

  it('zero forces pin every impulse to zero', async () => {
    const settings = { ...DEFAULT_SETTINGS, zeroForces: true, maxGenerations: 2 };
    expect(burstForSettings(settings).impulseScale).toBe(0);
    const result = await runEvolution(settings, new TargetEvaluator());
    for (const generation of result.genomes) for (const g of generation) expect(g.every((v) => v === 0)).toBe(true);
  });
});
