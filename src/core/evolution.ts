/**
 * The paper's evolutionary operators (sections 3 and 4) as an ask/tell strategy with explicit
 * state: selection by elitism ⊙, cloning of the best ⋈ and Gaussian additive mutation ⊗.
 * Skeleton indices in the Table 2 log are 1-based, as in the paper.
 */
import type { BurstSettings, Genome } from './genome';
import { mutate, randomGenome } from './genome';
import { Rng } from './rng';

export type ReplaceCount = number | 'all';
export type StrategyName = 'paper' | 'random';

export interface EvolutionSettings {
  readonly populationSize: number;
  /** Mutation σ as a fraction of each gene's feasible range. */
  readonly sigma: number;
  /** σ is multiplied by this once any skeleton stands (fine search around a found solution). */
  readonly standingSigmaFactor: number;
  /**
   * After the first stand, every generation that adds no standing skeleton multiplies σ by this
   * once more, for good (down to stallSigmaFloor): a fragile solution is searched ever more
   * closely, until its clones stand. 1 disables it.
   */
  readonly stallSigmaFactor: number;
  /** Smallest multiplier the narrowing reaches. */
  readonly stallSigmaFloor: number;
  /** Skeletons replaced by mutated clones of the best per generation: a count, or every one not standing. */
  readonly replace: ReplaceCount;
  readonly strategy: StrategyName;
  readonly burst: BurstSettings;
}

/** One row of Table 2 plus every skeleton's Ψ. */
export interface GenerationRecord {
  /** 1-based generation number g. */
  readonly generation: number;
  /** Index (1-based) of the best skeleton S*. */
  readonly best: number;
  /** Index (1-based) of the worst skeleton S_*. */
  readonly worst: number;
  /** Indices replaced by mutated clones of the best, worst first. */
  readonly replaced: number[];
  /** Indices passed on unchanged (the best excluded, as in the paper). */
  readonly passed: number[];
  /** Ψ of every skeleton in this generation, by index (position 0 is skeleton 1). */
  readonly fitness: number[];
  /** How many skeletons stand (Ψ = 0). */
  readonly standing: number;
}

/** Ranking L: indices sorted by Ψ ascending; NaN ranks worst; ties keep the lower index first. */
export function rank(fitness: readonly number[]): number[] {
  const key = (f: number) => (Number.isNaN(f) ? Infinity : f);
  return fitness.map((_, i) => i).sort((a, b) => key(fitness[a]!) - key(fitness[b]!) || a - b);
}

export interface StrategyState {
  readonly population: Genome[];
  readonly generation: number;
  readonly anyStood: boolean;
  readonly stall: number;
  readonly lastStanding: number;
  readonly rng: ReturnType<Rng['state']>;
}

export class EvolutionStrategy {
  private population: Genome[];
  private generation = 0;
  private anyStood = false;
  /** Generations since the first stand in which the number of standing skeletons did not grow. */
  private stall = 0;
  private lastStanding = 0;
  private readonly rng: Rng;
  readonly settings: EvolutionSettings;

  constructor(settings: EvolutionSettings, rng: Rng, state?: StrategyState) {
    this.settings = settings;
    if (state) {
      this.rng = Rng.fromState(state.rng);
      this.population = state.population.map((g) => [...g]);
      this.generation = state.generation;
      this.anyStood = state.anyStood;
      this.stall = state.stall;
      this.lastStanding = state.lastStanding;
    } else {
      this.rng = rng;
      // Initial forces uniform in [α_j, β_j] (section 4).
      this.population = Array.from({ length: settings.populationSize }, () => randomGenome(this.rng, settings.burst));
    }
  }

  /** The genomes to evaluate this generation (the whole population, index order). */
  ask(): readonly Genome[] {
    return this.population;
  }

  /**
   * Ranks the evaluated population, logs the Table 2 row and builds the next population: the
   * best is kept unchanged (elitism), every standing skeleton is kept, and the worst of the rest
   * are replaced by mutated clones of the best (or, for the random strategy, by fresh genomes).
   */
  tell(fitness: readonly number[]): GenerationRecord {
    const n = this.population.length;
    if (fitness.length !== n) throw new Error(`tell: expected ${n} fitness values, got ${fitness.length}`);
    this.generation++;
    const ranking = rank(fitness);
    const best = ranking[0]!;
    const worst = ranking[n - 1]!;
    const standing = fitness.filter((f) => f === 0).length;
    if (standing > 0) this.anyStood = true;
    // After the first stand the narrowing only grows: a generation without a new standing
    // skeleton narrows σ for good (widening again would throw the next clones off the edge).
    if (this.anyStood && standing <= this.lastStanding) this.stall++;
    this.lastStanding = standing;

    const candidates = ranking.filter((i) => i !== best && fitness[i] !== 0).reverse(); // worst first
    const count = this.settings.replace === 'all' ? candidates.length : Math.min(this.settings.replace, candidates.length);
    const replaced = candidates.slice(0, count);
    const narrowing = Math.max(this.settings.stallSigmaFloor, this.settings.stallSigmaFactor ** this.stall);
    const sigma = this.settings.sigma * (this.anyStood ? this.settings.standingSigmaFactor * narrowing : 1);
    // Every skeleton tied with the best (several stand, Ψ = 0) is a best: clones are taken from
    // them in turn, so that one fragile solution does not father every clone.
    const bests = ranking.filter((i) => fitness[i] === fitness[best]).map((i) => this.population[i]!);
    replaced.forEach((i, k) => {
      this.population[i] =
        this.settings.strategy === 'random'
          ? randomGenome(this.rng, this.settings.burst)
          : mutate(bests[k % bests.length]!, this.rng, sigma, this.settings.burst);
    });
    const replacedSet = new Set(replaced);
    const passed = ranking.filter((i) => i !== best && !replacedSet.has(i)).sort((a, b) => a - b);
    return {
      generation: this.generation,
      best: best + 1,
      worst: worst + 1,
      replaced: replaced.map((i) => i + 1),
      passed: passed.map((i) => i + 1),
      fitness: [...fitness],
      standing,
    };
  }

  state(): StrategyState {
    return {
      population: this.population.map((g) => [...g]),
      generation: this.generation,
      anyStood: this.anyStood,
      stall: this.stall,
      lastStanding: this.lastStanding,
      rng: this.rng.state(),
    };
  }
}
