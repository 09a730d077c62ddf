import { describe, expect, it } from 'vitest';
import type { EvolutionSettings } from '../src/core/evolution';
import { EvolutionStrategy, rank } from '../src/core/evolution';
import { DEFAULT_BURST } from '../src/core/genome';
import { Rng } from '../src/core/rng';

const settings = (over: Partial<EvolutionSettings> = {}): EvolutionSettings => ({
  populationSize: 6,
  sigma: 0.1,
  standingSigmaFactor: 0.3,
  stallSigmaFactor: 1,
  stallSigmaFloor: 1,
  replace: 'all',
  strategy: 'paper',
  burst: DEFAULT_BURST,
  ...over,
});

describe('ranking L', () => {
  it('sorts by Ψ ascending, NaN last, ties by index', () => {
    expect(rank([3, 0, NaN, 1, 0])).toEqual([1, 4, 3, 0, 2]);
  });
});

describe('the paper strategy (elitism ⊙, cloning ⋈, mutation ⊗)', () => {
  it('keeps the best unchanged and replaces every non-standing skeleton by a mutated clone of it', () => {
    const s = new EvolutionStrategy(settings(), new Rng(1));
    const before = s.ask().map((g) => [...g]);
    const fitness = [2, 0.5, 0, 3, 1, 4];
    const row = s.tell(fitness);
    expect(row.generation).toBe(1);
    expect(row.best).toBe(3); // skeleton 3 (index 2) has Ψ = 0
    expect(row.worst).toBe(6);
    expect(row.replaced).toEqual([6, 4, 1, 5, 2]); // worst first; the standing best is kept
    expect(row.passed).toEqual([]);
    expect(row.standing).toBe(1);
    const after = s.ask();
    expect(after[2]).toEqual(before[2]);
    for (const i of [0, 1, 3, 4, 5]) {
      expect(after[i]).not.toEqual(before[i]);
      // A clone of the best with small noise stays near it.
      const diff = after[i]!.reduce((m, v, k) => Math.max(m, Math.abs(v - before[2]![k]!)), 0);
      expect(diff).toBeGreaterThan(0);
    }
  });

  it('never replaces a standing skeleton', () => {
    const s = new EvolutionStrategy(settings(), new Rng(2));
    const before = s.ask().map((g) => [...g]);
    const row = s.tell([0, 1, 0, 2, 0, 3]);
    expect(row.replaced.sort()).toEqual([2, 4, 6]);
    const after = s.ask();
    for (const i of [0, 2, 4]) expect(after[i]).toEqual(before[i]);
  });

  it('replaces only the N worst with --replace N and logs the others as passed', () => {
    const s = new EvolutionStrategy(settings({ replace: 1 }), new Rng(3));
    const before = s.ask().map((g) => [...g]);
    const row = s.tell([5, 1, 2, 9, 3, 4]);
    expect(row.best).toBe(2);
    expect(row.replaced).toEqual([4]);
    expect(row.passed).toEqual([1, 3, 5, 6]);
    const after = s.ask();
    expect(after.filter((g, i) => JSON.stringify(g) !== JSON.stringify(before[i]))).toHaveLength(1);
  });

  it('is deterministic for a seed and resumes exactly from its state', () => {
    const run = (seed: number) => {
      const s = new EvolutionStrategy(settings(), new Rng(seed));
      const rows = [s.tell([1, 2, 3, 4, 5, 6]), s.tell([2, 1, 3, 0, 5, 6])];
      return { rows, pop: s.ask() };
    };
    expect(run(8)).toEqual(run(8));
    expect(run(8).pop).not.toEqual(run(9).pop);
    const s = new EvolutionStrategy(settings(), new Rng(4));
    s.tell([1, 2, 3, 4, 5, 6]);
    const resumed = new EvolutionStrategy(settings(), new Rng(0), s.state());
    expect(resumed.tell([3, 2, 1, 4, 5, 6])).toEqual(s.tell([3, 2, 1, 4, 5, 6]));
    expect(resumed.ask()).toEqual(s.ask());
  });

  it('the random strategy replaces with fresh genomes instead of clones', () => {
    const s = new EvolutionStrategy(settings({ strategy: 'random', sigma: 0 }), new Rng(5));
    const before = s.ask().map((g) => [...g]);
    s.tell([1, 2, 3, 4, 5, 6]);
    const after = s.ask();
    // With σ = 0 a clone would equal the best; random genomes do not.
    for (let i = 1; i < 6; i++) expect(after[i]).not.toEqual(before[0]);
  });
});
