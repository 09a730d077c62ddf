import { describe, expect, it } from 'vitest';
import { DEFAULT_SETTINGS, burstForSettings, runEvolution } from '../src/core/run';
import { STRATEGY_NAMES, resamplesEveryone } from '../src/core/search';
import { TargetEvaluator } from './targetEvaluator';
import { impulseGeneCount } from '../src/core/body';

/** The stand-in physics, 1 worse for every skeleton: Ψ never reaches 0, so nothing ever stands. */
class NeverStands extends TargetEvaluator {
  override async evaluate(requests: Parameters<TargetEvaluator['evaluate']>[0]) {
    return (await super.evaluate(requests)).map((o) => ({ ...o, fitness: o.fitness + 1 }));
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

  it('gives the same result for the same seed', async () => {
    const a = await runEvolution({ ...DEFAULT_SETTINGS, seed: 5, maxGenerations: 3 }, new TargetEvaluator());
    const b = await runEvolution({ ...DEFAULT_SETTINGS, seed: 5, maxGenerations: 3 }, new TargetEvaluator());
    expect(a).toEqual(b);
  });

  it('a run in which nothing stands stops exactly at the generation limit, with the counts of what it ran', async () => {
    const evaluator = new NeverStands();
    const result = await runEvolution({ ...DEFAULT_SETTINGS, seed: 5, maxGenerations: 4 }, evaluator);
    expect(result.solved).toBe(false);
    expect(result.generations).toBe(4);
    expect(result.history.map((r) => r.generation)).toEqual([1, 2, 3, 4]);
    expect(result.history.every((r) => r.standing === 0)).toBe(true);
    expect(result.genomes).toHaveLength(4);
    expect(evaluator.calls).toHaveLength(4);
    // All ten at first, then exactly the skeletons each generation replaced; the replacements
    // after the last generation are never simulated.
    expect(evaluator.calls[0]).toHaveLength(10);
    for (let g = 1; g < 4; g++) expect(evaluator.calls[g]).toHaveLength(result.history[g - 1]!.replaced.length);
    expect(result.evaluations).toBe(10 + result.history.slice(0, 3).reduce((sum, r) => sum + r.replaced.length, 0));
    expect(result.evaluations).toBeGreaterThan(10);
    expect(result.firstStandingGeneration).toBeNull();
    expect(result.firstStandingEvaluations).toBeNull();
  });

  it('with zero forces nothing can stand: the run stops at the limit, the motion genes still evolving', async () => {
    const evaluator = new TargetEvaluator();
    const result = await runEvolution({ ...DEFAULT_SETTINGS, zeroForces: true, maxGenerations: 3 }, evaluator);
    expect(result.solved).toBe(false);
    expect(result.generations).toBe(3);
    expect(result.history).toHaveLength(3);
    // The best is kept unchanged; the others' motion genes mutate and are simulated again.
    expect(evaluator.calls.map((c) => c.length)).toEqual([10, 9, 9]);
    expect(result.history.every((r) => r.standing === 0)).toBe(true);
  });

  it('zero forces pin every impulse to zero and leave the motion genes free', async () => {
    const settings = { ...DEFAULT_SETTINGS, zeroForces: true, maxGenerations: 2 };
    const burst = burstForSettings(settings);
    expect(burst.impulseScale).toBe(0);
    const result = await runEvolution(settings, new TargetEvaluator());
    const impulses = impulseGeneCount(burst);
    for (const generation of result.genomes) for (const g of generation) expect(g.slice(0, impulses).every((v) => v === 0)).toBe(true);
    expect(new Set(result.genomes[0]!.map((g) => g[impulses])).size).toBe(10);
  });
});

describe('the evolution loop with every strategy', () => {
  it.each(STRATEGY_NAMES)(
    '%s reaches all standing, counts the evaluations to the first stander and to all standing as the loop spends them',
    async (strategy) => {
      const evaluator = new TargetEvaluator();
      const result = await runEvolution({ ...DEFAULT_SETTINGS, seed: 4, strategy, maxGenerations: 300 }, evaluator);
      expect(result.solved).toBe(true);
      expect(result.history.at(-1)!.standing).toBe(10);
      expect(result.evaluations).toBe(evaluator.calls.flat().length);
      // The first stander: the first evaluation, in the loop's order, whose Ψ was 0.
      const g = result.firstStandingGeneration!;
      const spentBefore = evaluator.calls.slice(0, g - 1).flat().length;
      const firstInGeneration = evaluator.calls[g - 1]!.findIndex((i) => result.history[g - 1]!.fitness[i] === 0);
      expect(result.firstStandingEvaluations).toBe(spentBefore + firstInGeneration + 1);
      expect(result.history.slice(0, g - 1).every((r) => r.standing === 0)).toBe(true);
      if (resamplesEveryone(strategy)) expect(evaluator.calls.every((c) => c.length === 10)).toBe(true);
    },
  );

  it.each(STRATEGY_NAMES)('%s never spends more than the evaluation budget', async (strategy) => {
    for (const budget of [10, 25, 47]) {
      const evaluator = new TargetEvaluator();
      const result = await runEvolution({ ...DEFAULT_SETTINGS, seed: 2, strategy, maxGenerations: 1000 }, evaluator, {
        maxEvaluations: budget,
      });
      expect(result.evaluations).toBeLessThanOrEqual(budget);
      expect(result.evaluations).toBe(evaluator.calls.flat().length);
      if (resamplesEveryone(strategy) && !result.solved) expect(result.evaluations).toBe(10 * Math.floor(budget / 10));
    }
  });
});
