import { describe, expect, it } from 'vitest';
import type { SearchSettings, GenerationRecord, PaperState } from '../src/core/search';
import type { SeatedTrapRescue } from '../src/core/search';
import {
  NEW_PROGRESS,
  NO_RESCUE,
  PaperStrategy,
  Rng,
  SIGMA_SCHEDULE,
  cloneMakeup,
  cloneMakeupOf,
  mutate,
  mutationSigma,
  parsePaperState,
  rank,
} from '../src/core/search';
import type { BurstSettings, Genome } from '../src/core/body';
import { DEFAULT_BURST, geneBounds, randomGenome } from '../src/core/body';

/** No narrowing after the first stand (stallFactor 1): σ is sigma·standingFactor from then on. */
const FLAT_SCHEDULE = { standingFactor: 0.3, stallFactor: 1, stallFloor: 1 };

const settings = (over: Partial<SearchSettings> = {}): SearchSettings => ({
  populationSize: 6,
  sigma: 0.1,
  schedule: FLAT_SCHEDULE,
  replace: 'all',
  strategy: 'paper',
  bounds: geneBounds(DEFAULT_BURST),
  ...over,
});

const { min: MIN, max: MAX } = geneBounds(DEFAULT_BURST);
const copy = (population: readonly Genome[]) => population.map((g) => [...g]);

/** Fails unless the genome has every gene, each inside its interval [α_j, β_j]. */
function expectInsideIntervals(genome: Genome, burst: BurstSettings = DEFAULT_BURST): void {
  const { min, max } = geneBounds(burst);
  expect(genome).toHaveLength(min.length);
  // One assertion per genome (not per gene): 200 cases × 121 genes stay fast.
  const outside = genome.flatMap((v, i) => (v >= min[i]! && v <= max[i]! ? [] : [`gene ${i}: ${v} outside [${min[i]}, ${max[i]}]`]));
  expect(outside).toEqual([]);
}

/** Euclidean distance between two genomes, each gene in units of its range. */
function distance(a: Genome, b: Genome): number {
  return Math.hypot(...a.map((v, i) => (v - b[i]!) / (MAX[i]! - MIN[i]!)));
}

/**
 * What a generation's mutated clones must be for a given σ: the strategy mutates the parents in
 * the order of `replaced`, with the generator as it was before the generation was told.
 */
function expectedClones(before: PaperState, record: GenerationRecord, sigma: number): number[][] {
  const rng = Rng.fromState(before.rng);
  const standing = record.fitness.map((f, i) => (f === record.fitness[record.best - 1] ? i : -1)).filter((i) => i >= 0);
  const bests = rank(record.fitness).filter((i) => standing.includes(i));
  const turn = record.generation * record.replaced.length;
  return record.replaced.map((_, k) =>
    mutate(before.population[bests[(turn + k) % bests.length]!]!, rng, sigma, geneBounds(DEFAULT_BURST)),
  );
}

describe('ranking L', () => {
  it('sorts by Ψ ascending, NaN last, ties by index', () => {
    expect(rank([3, 0, NaN, 1, 0])).toEqual([1, 4, 3, 0, 2]);
  });
});

describe('mutation ⊗', () => {
  it('keeps every gene inside its interval, returns the genome for σ = 0 and is deterministic (200 random cases)', () => {
    const cases = new Rng(2024);
    for (let n = 0; n < 200; n++) {
      // Zero forces (every interval [0, 0]) in some cases, the table's intervals in the others.
      const burst: BurstSettings = cases.next() < 0.1 ? { ...DEFAULT_BURST, impulseScale: 0, maxStart: 0 } : DEFAULT_BURST;
      const parent = randomGenome(cases, burst);
      const sigma = cases.uniform(0, 3);
      const seed = cases.nextUint32();
      const bounds = geneBounds(burst);
      const child = mutate(parent, new Rng(seed), sigma, bounds);
      expectInsideIntervals(child, burst);
      expect(mutate(parent, new Rng(seed), sigma, bounds)).toEqual(child);
      expect(mutate(parent, new Rng(seed), 0, bounds)).toEqual(parent);
      if (burst === DEFAULT_BURST && sigma > 0.01) expect(child).not.toEqual(parent);
    }
  });

  it('adds noise of σ times each gene range: the spread of unclipped genes matches σ', () => {
    // From the middle of every interval with σ 1 %, clipping never happens (50 standard deviations).
    const middle = MIN.map((lo, i) => (lo + MAX[i]!) / 2);
    const rng = new Rng(7);
    let sum = 0;
    let count = 0;
    for (let n = 0; n < 100; n++) {
      mutate(middle, rng, 0.01, geneBounds(DEFAULT_BURST)).forEach((v, i) => {
        const range = MAX[i]! - MIN[i]!;
        if (range === 0) return;
        sum += ((v - middle[i]!) / range) ** 2;
        count++;
      });
    }
    // 12,100 deviates: the sample standard deviation is within 2 % of σ.
    expect(Math.sqrt(sum / count) / 0.01).toBeGreaterThan(0.98);
    expect(Math.sqrt(sum / count) / 0.01).toBeLessThan(1.02);
  });
});

describe('the paper strategy (elitism ⊙, cloning ⋈, mutation ⊗)', () => {
  it('keeps the best unchanged and replaces every non-standing skeleton by a mutated clone of it', () => {
    const s = PaperStrategy.create(settings(), 1);
    const before = copy(s.ask());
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
    // σ is 0.1 × 0.3 = 3 % of each range once one stands: every gene of a clone is within
    // 5 σ of the best's, and a clone is nearer the best than any skeleton it replaced.
    const sigma = 0.1 * FLAT_SCHEDULE.standingFactor;
    for (const i of [0, 1, 3, 4, 5]) {
      expect(after[i]).not.toEqual(before[i]);
      after[i]!.forEach((v, k) => expect(Math.abs(v - before[2]![k]!)).toBeLessThanOrEqual(5 * sigma * (MAX[k]! - MIN[k]!)));
      const nearest = Math.min(...[0, 1, 3, 4, 5].map((j) => distance(after[i]!, before[j]!)));
      expect(distance(after[i]!, before[2]!)).toBeLessThan(nearest);
    }
  });

  it('never replaces a standing skeleton', () => {
    const s = PaperStrategy.create(settings(), 2);
    const before = copy(s.ask());
    const row = s.tell([0, 1, 0, 2, 0, 3]);
    expect(row.replaced.sort()).toEqual([2, 4, 6]);
    const after = s.ask();
    for (const i of [0, 2, 4]) expect(after[i]).toEqual(before[i]);
  });

  it('replaces only the N worst with --replace N and logs the others as passed', () => {
    const s = PaperStrategy.create(settings({ replace: 1 }), 3);
    const before = copy(s.ask());
    const row = s.tell([5, 1, 2, 9, 3, 4]);
    expect(row.best).toBe(2);
    expect(row.replaced).toEqual([4]);
    expect(row.passed).toEqual([1, 3, 5, 6]);
    const after = s.ask();
    expect(after.filter((g, i) => JSON.stringify(g) !== JSON.stringify(before[i]))).toHaveLength(1);
  });

  it('clones the standers tied as best in a turn that goes on across generations, each in turn, not always the first', () => {
    // One skeleton replaced a generation, three standing (tied at Ψ = 0): with σ 0, the replaced
    // skeleton's new genome is a copy of its parent, so each generation shows whose clone it is.
    const s = PaperStrategy.create(settings({ sigma: 0, replace: 1 }), 6);
    const standers = copy(s.ask()).slice(0, 3);
    const parents: number[] = [];
    for (let g = 0; g < 6; g++) {
      const row = s.tell([0, 0, 0, 2, 3, 4]);
      expect(row.replaced).toEqual([6]);
      parents.push(standers.findIndex((genome) => genome.every((v, k) => v === s.ask()[5]![k])) + 1);
      expect(cloneMakeup(NO_RESCUE, [row], 2)?.parents).toEqual([parents.at(-1)]);
    }
    // Generation g (1-based) clones skeleton (g mod 3) + 1: each of the three twice in six.
    expect(parents).toEqual([2, 3, 1, 2, 3, 1]);
  });

  it('tell keeps the elites, replaces the number the settings say with genomes inside their intervals, and accounts for every skeleton (200 random cases)', () => {
    const cases = new Rng(99);
    for (let n = 0; n < 200; n++) {
      const populationSize = 2 + cases.int(11);
      const replace = cases.next() < 0.5 ? ('all' as const) : 1 + cases.int(populationSize - 1);
      const config = settings({ populationSize, replace, sigma: cases.uniform(0, 1), schedule: SIGMA_SCHEDULE });
      const s = PaperStrategy.create(config, cases.nextUint32(), cases.next() < 0.2 ? 'random' : 'paper');
      // A few generations per case, so that the narrowing and ties are exercised too.
      for (let g = 0; g < 3; g++) {
        const before = copy(s.ask());
        // Standing skeletons (0), ties, the worst fitness (1000), NaN and ordinary values.
        const fitness = before.map(() => {
          const u = cases.next();
          return u < 0.25 ? 0 : u < 0.35 ? 1000 : u < 0.4 ? NaN : u < 0.5 ? 1.5 : cases.uniform(0.01, 3);
        });
        const row = s.tell(fitness);
        const after = s.ask();
        const all = before.map((_, i) => i + 1);
        const standing = all.filter((i) => fitness[i - 1] === 0);
        const ranking = rank(fitness);
        expect(row.best).toBe(ranking[0]! + 1);
        expect(row.worst).toBe(ranking[populationSize - 1]! + 1);
        expect(row.standing).toBe(standing.length);
        // passed ∪ replaced ∪ {best} is every skeleton, each once.
        expect([...row.passed, ...row.replaced, row.best].sort((a, b) => a - b)).toEqual(all);
        // The number replaced is what the settings say: every skeleton neither best nor standing, or the N worst of them.
        const candidates = all.filter((i) => i !== row.best && fitness[i - 1] !== 0).length;
        expect(row.replaced).toHaveLength(replace === 'all' ? candidates : Math.min(replace, candidates));
        // The replaced are the worst, worst first.
        const position = (i: number) => ranking.indexOf(i - 1);
        expect(row.replaced.map(position)).toEqual(row.replaced.map(position).sort((a, b) => b - a));
        for (const p of row.passed) if (fitness[p - 1] !== 0) expect(position(p)).toBeLessThan(Math.min(...row.replaced.map(position)));
        // Elites (the best, every standing skeleton) and the passed are unchanged; the replaced lie in their intervals.
        for (const i of [row.best, ...standing, ...row.passed]) expect(after[i - 1]).toEqual(before[i - 1]);
        for (const i of row.replaced) expectInsideIntervals(after[i - 1]!);
      }
    }
  });

  it('is deterministic for a seed, and fromState(state()) continues exactly (200 random cases)', () => {
    const cases = new Rng(5);
    for (let n = 0; n < 200; n++) {
      const seed = cases.nextUint32();
      const config = settings({ schedule: SIGMA_SCHEDULE, replace: cases.next() < 0.5 ? 'all' : 2 });
      const generations = Array.from({ length: 4 }, () => Array.from({ length: 6 }, () => (cases.next() < 0.3 ? 0 : cases.uniform(0, 2))));
      const a = PaperStrategy.create(config, seed);
      const b = PaperStrategy.create(config, seed);
      const stop = 1 + cases.int(3);
      for (let g = 0; g < stop; g++) expect(a.tell(generations[g]!)).toEqual(b.tell(generations[g]!));
      const resumed = PaperStrategy.fromState(config, JSON.parse(JSON.stringify(a.state())) as PaperState);
      expect(resumed.state()).toEqual(a.state());
      for (let g = stop; g < 4; g++) {
        expect(resumed.tell(generations[g]!)).toEqual(a.tell(generations[g]!));
        expect(resumed.ask()).toEqual(a.ask());
      }
    }
    expect(PaperStrategy.create(settings(), 8).ask()).not.toEqual(PaperStrategy.create(settings(), 9).ask());
  });

  it('fromState refuses a state of another population size, naming both', () => {
    const state = PaperStrategy.create(settings(), 1).state();
    expect(() => PaperStrategy.fromState(settings({ populationSize: 4 }), state)).toThrow(/6 genomes, the settings 4 skeletons/);
  });

  it('the random strategy replaces with fresh genomes instead of clones', () => {
    const s = PaperStrategy.create(settings({ sigma: 0 }), 5, 'random');
    const before = copy(s.ask());
    s.tell([1, 2, 3, 4, 5, 6]);
    const after = s.ask();
    // With σ = 0 a clone would equal the best; random genomes do not.
    for (let i = 1; i < 6; i++) expect(after[i]).not.toEqual(before[0]);
  });
});

describe('the rescue before the first stand (this project adds it; paper-strict has none)', () => {
  const rescue = (over: Partial<SeatedTrapRescue>): SeatedTrapRescue => ({ ...NO_RESCUE, ...over });
  /** How many replaced skeletons of the next generation are mutated clones (σ = 0: copies of the best) and how many fresh. */
  function split(s: PaperStrategy, best: number, replaced: readonly number[]) {
    const after = s.ask();
    const clones = replaced.filter((i) => sameGenome(after[i - 1]!, after[best - 1]!));
    return { clones: clones.length, fresh: replaced.length - clones.length };
  }
  const sameGenome = (a: Genome, b: Genome) => a.every((v, k) => v === b[k]);

  it('immigrants: while nothing stands, the share of the replaced (worst first) get fresh genomes; from the first stand none', () => {
    const s = PaperStrategy.create(settings({ sigma: 0, rescue: rescue({ immigrantShare: 0.4 }) }), 3);
    const row = s.tell([1, 2, 3, 4, 5, 6]);
    expect(split(s, row.best, row.replaced)).toEqual({ clones: 3, fresh: 2 });
    // The fresh ones are the worst two, in replacement order.
    const after = s.ask();
    for (const i of row.replaced.slice(0, 2)) expect(sameGenome(after[i - 1]!, after[0]!)).toBe(false);
    const stood = s.tell([0, 2, 3, 4, 5, 6]);
    // σ is 0 after the stand too (0 × the schedule): every replaced skeleton is a copy of the stander.
    expect(split(s, stood.best, stood.replaced)).toEqual({ clones: 5, fresh: 0 });
  });

  it('reads what a generation is made of back from Table 2: its clones, their parents and the immigrants', () => {
    const r = rescue({ immigrantShare: 0.4 });
    const s = PaperStrategy.create(settings({ sigma: 0.01, rescue: r }), 3);
    const { min, max } = geneBounds(DEFAULT_BURST);
    /** RMS distance of two genomes, each gene over its range. */
    const apart = (a: Genome, b: Genome) =>
      Math.sqrt(a.reduce((sum, v, k) => sum + ((v - b[k]!) / (max[k]! - min[k]! || 1)) ** 2, 0) / a.length);
    const history: GenerationRecord[] = [];
    const generations = [copy(s.ask())];
    // Nothing stands, then two stand (tied as best: clones of each in turn), then three.
    for (const fitness of [
      [1, 2, 3, 4, 5, 6],
      [1.5, 0, 3, 0, 5, 6],
      [0, 0, 0, 4, 5, 6],
    ]) {
      history.push(s.tell(fitness));
      generations.push(copy(s.ask()));
    }
    expect(cloneMakeup(r, history, 1)).toBeNull();
    expect(cloneMakeup(r, history, 5)).toBeNull();
    const seen = [2, 3, 4].map((g) => {
      const made = cloneMakeup(r, history, g)!;
      const before = generations[g - 2]!;
      const now = generations[g - 1]!;
      // σ 0.01: a clone lies within a few σ of its parent, its nearest genome of the generation
      // before; a fresh genome, uniform in the intervals, some 0.4 of the ranges from any.
      const parentsCopied = new Set<number>();
      let clones = 0;
      for (const i of history[g - 2]!.replaced) {
        const distances = before.map((genome) => apart(genome, now[i - 1]!));
        const nearest = distances.indexOf(Math.min(...distances));
        if (distances[nearest]! < 0.05) {
          clones++;
          parentsCopied.add(nearest + 1);
        }
      }
      expect(made.clones).toBe(clones);
      expect(made.immigrants).toBe(history[g - 2]!.replaced.length - clones);
      expect(made.parents).toEqual([...parentsCopied].sort((a, b) => a - b));
      expect(made.parentGeneration).toBe(g - 1);
      return made;
    });
    expect(seen.map((m) => [m.clones, m.immigrants, m.parents.length, m.parentsStand])).toEqual([
      [3, 2, 1, false],
      [4, 0, 2, true],
      [3, 0, 3, true],
    ]);
    // paper's share is a half: of 5 replaced, 3 (2.5 rounded) are fresh.
    expect(cloneMakeupOf('paper', history, 2)).toMatchObject({ immigrants: 3, clones: 2 });
    expect(cloneMakeupOf('paper-strict', history, 2)).toMatchObject({ immigrants: 0, clones: 5 });
    expect(cloneMakeupOf('cmaes', history, 2)).toBeNull();
  });

  it('restart: after k generations in a row without the best improving, every replaced skeleton is fresh once', () => {
    const s = PaperStrategy.create(settings({ sigma: 0, rescue: rescue({ restartAfter: 2 }) }), 4);
    const fitness = [1.5, 2, 3, 4, 5, 6];
    const counts = [1, 2, 3, 4].map(() => {
      const row = s.tell(fitness);
      return split(s, row.best, row.replaced).fresh;
    });
    // Generation 1 sets the best; 2 and 3 do not improve it (stagnation 1, 2: the restart); 4 is stagnation 3.
    expect(counts).toEqual([0, 0, 5, 0]);
    // An improvement of less than `improvement` (1 cm) is no improvement.
    const t = PaperStrategy.create(settings({ sigma: 0, rescue: rescue({ restartAfter: 1 }) }), 4);
    t.tell(fitness);
    const row = t.tell([1.495, 2, 3, 4, 5, 6]);
    expect(split(t, row.best, row.replaced).fresh).toBe(5);
    const better = t.tell([1.4, 2, 3, 4, 5, 6]);
    expect(split(t, better.best, better.replaced).fresh).toBe(0);
  });

  it("widening: σ grows by the factor per generation without improvement, up to its cap, and is the schedule's again after a stand", () => {
    const s = PaperStrategy.create(settings({ sigma: 0.1, rescue: rescue({ widening: 2, widenMax: 3 }) }), 5);
    const sigmas = [1.5, 1.5, 1.5, 1.5].map(() => s.tell([1.5, 2, 3, 4, 5, 6]).sigma);
    expect(sigmas).toEqual([0.1, 0.2, 0.30000000000000004, 0.30000000000000004]);
    expect(s.tell([0, 2, 3, 4, 5, 6]).sigma).toBeCloseTo(0.1 * FLAT_SCHEDULE.standingFactor, 15);
  });

  it('off (NO_RESCUE) is the strategy as it was: the same genomes and σ generation by generation', () => {
    const a = PaperStrategy.create(settings(), 6);
    const b = PaperStrategy.create(settings({ rescue: NO_RESCUE }), 6);
    const rng = new Rng(60);
    for (let g = 0; g < 6; g++) {
      const fitness = Array.from({ length: 6 }, () => (rng.uniform(0, 1) < 0.15 ? 0 : rng.uniform(0.5, 3)));
      expect(b.tell(fitness)).toEqual(a.tell(fitness));
      expect(b.ask()).toEqual(a.ask());
    }
  });

  it('a saved state continues the rescue exactly, and a state saved before the rescue existed reads as a fresh stagnation', () => {
    const over = { rescue: rescue({ immigrantShare: 0.5, restartAfter: 2 }) };
    const a = PaperStrategy.create(settings(over), 7);
    a.tell([1.5, 2, 3, 4, 5, 6]);
    a.tell([1.5, 2, 3, 4, 5, 6]);
    const b = PaperStrategy.fromState(settings(over), JSON.parse(JSON.stringify(a.state())));
    for (const fitness of [
      [1.5, 2, 3, 4, 5, 6],
      [1.2, 0, 3, 4, 5, 6],
    ]) {
      expect(b.tell(fitness)).toEqual(a.tell(fitness));
      expect(b.ask()).toEqual(a.ask());
    }
    const { bestSoFar: _b, stagnation: _s, ...old } = a.state();
    const shape = { populationSize: 6, genes: MIN.length, generations: 4 };
    expect(parsePaperState(JSON.parse(JSON.stringify(old)), 'state', shape, 'paper')).toMatchObject({ bestSoFar: null, stagnation: 0 });
  });
});

describe('the σ schedule', () => {
  it('mutates with σ before any stand, σ·standingFactor at the first stand, then narrows by stallFactor per generation without a new stand, down to the floor, never widening again', () => {
    const sigma = 0.3;
    const s = PaperStrategy.create(settings({ sigma, schedule: SIGMA_SCHEDULE }), 11);
    const { standingFactor, stallFactor, stallFloor } = SIGMA_SCHEDULE;
    // Per generation: Ψ of the 6 skeletons and the stall count the σ must reflect.
    const generations: { fitness: number[]; stall: number; stood: boolean }[] = [
      { fitness: [1, 2, 3, 4, 5, 6], stall: 0, stood: false },
      { fitness: [1, 0, 3, 4, 5, 6], stall: 0, stood: true }, // the first stand
      { fitness: [1, 0, 3, 4, 5, 6], stall: 1, stood: true }, // no new stand: narrower
      { fitness: [1, 0, 3, 4, 5, 6], stall: 2, stood: true },
      { fitness: [0, 0, 3, 4, 5, 6], stall: 2, stood: true }, // a new stand: as narrow as before
      { fitness: [0, 2, 3, 4, 5, 6], stall: 3, stood: true }, // fewer stand: narrower still
      ...Array.from({ length: 12 }, (_, k) => ({ fitness: [0, 2, 3, 4, 5, 6], stall: 4 + k, stood: true })),
    ];
    const used: number[] = [];
    for (const { fitness, stall, stood } of generations) {
      const before = s.state();
      const row = s.tell(fitness);
      const expected = sigma * (stood ? standingFactor * Math.max(stallFloor, stallFactor ** stall) : 1);
      expect(mutationSigma(sigma, SIGMA_SCHEDULE, { ...NEW_PROGRESS, anyStood: stood, stall, lastStanding: row.standing })).toBe(expected);
      // The clones are exactly the best mutated with that σ, and with no other.
      const clones = row.replaced.map((i) => s.ask()[i - 1]);
      expect(clones).toEqual(expectedClones(before, row, expected));
      expect(clones).not.toEqual(expectedClones(before, row, expected * 1.01));
      used.push(expected);
    }
    expect(used[1]).toBeCloseTo(0.045, 12);
    expect(used[2]).toBeCloseTo(0.045 * 0.7, 12);
    // 0.7^13 < 0.01: the floor holds from the 13th stalled generation on.
    expect(used.at(-1)).toBeCloseTo(sigma * standingFactor * stallFloor, 12);
    expect(used.at(-2)).toBe(used.at(-1));
    for (let k = 1; k < used.length; k++) expect(used[k]!).toBeLessThanOrEqual(used[k - 1]!);
  });
});
