/**
 * The paper's evolutionary method (section 3; the full reference is in the README), in the
 * order the paper gives it: the evaluated skeletons are ranked into the list L; selection ⊙
 * keeps the best (elitism) and every skeleton that stands; cloning ⋈ copies the best over the
 * worst of the rest; mutation ⊗ perturbs the clones with additive Gaussian noise, whose σ
 * narrows once a skeleton stands (this implementation's schedule; the paper gives no σ).
 * Last, the operators as an ask/tell strategy with explicit state, which the evolution loop
 * (run.ts) drives. Skeleton indices in the Table 2 log are 1-based, as in the paper.
 */
import type { BurstSettings, Genome } from './genome';
import { geneBounds, randomGenome } from './genome';
import { Rng } from './rng';

export type ReplaceCount = number | 'all';
/** `paper`: the operators below; `random`: random search (fresh genomes instead of mutated clones). */
export type StrategyName = 'paper' | 'random';

// ---------------------------------------------------------------------------------------------
// Ranking L

/**
 * The ranked list L: skeleton indices sorted by Ψ ascending, so L's first element is the best
 * S* and its last the worst S_*. NaN ranks worst; ties keep the lower index first.
 */
export function rank(fitness: readonly number[]): number[] {
  const key = (f: number) => (Number.isNaN(f) ? Infinity : f);
  return fitness.map((_, i) => i).sort((a, b) => key(fitness[a]!) - key(fitness[b]!) || a - b);
}

// ---------------------------------------------------------------------------------------------
// Selection ⊙

/** What selection decides for one generation; 0-based indices. */
export interface Selection {
  /** The ranked list L. */
  readonly ranking: readonly number[];
  /** S*, the best: passed on unchanged (elitism). */
  readonly best: number;
  /** S_*, the worst. */
  readonly worst: number;
  /** To be replaced by mutated clones of the best, worst first. */
  readonly replaced: readonly number[];
  /** Passed on unchanged (the best excluded, as in Table 2), in index order. */
  readonly passed: readonly number[];
  /** How many skeletons stand (Ψ = 0). */
  readonly standing: number;
}

/**
 * Selection ⊙ with elitism: the best and every standing skeleton pass on unchanged; of the
 * rest, the worst `replace` (or all of them) are to be replaced, the others pass on too.
 */
export function select(fitness: readonly number[], replace: ReplaceCount): Selection {
  const ranking = rank(fitness);
  const best = ranking[0]!;
  const worst = ranking[ranking.length - 1]!;
  const candidates = ranking.filter((i) => i !== best && fitness[i] !== 0).reverse(); // worst first
  const replaced = candidates.slice(0, replace === 'all' ? candidates.length : Math.min(replace, candidates.length));
  const replacedSet = new Set(replaced);
  const passed = ranking.filter((i) => i !== best && !replacedSet.has(i)).sort((a, b) => a - b);
  return { ranking, best, worst, replaced, passed, standing: fitness.filter((f) => f === 0).length };
}

// ---------------------------------------------------------------------------------------------
// Cloning ⋈

/**
 * Cloning ⋈: the parent of each replaced skeleton, in the order of `selection.replaced`. The
 * paper clones the best; when several tie as best (as standing skeletons do, Ψ = 0), the clones
 * are taken from them in turn, so that one fragile solution does not father every clone.
 */
export function cloneParents(selection: Selection, fitness: readonly number[]): number[] {
  const { ranking, best } = selection;
  const bests = ranking.filter((i) => i === best || fitness[i] === fitness[best]);
  return selection.replaced.map((_, k) => bests[k % bests.length]!);
}

// ---------------------------------------------------------------------------------------------
// Mutation ⊗

/**
 * Gaussian additive mutation ⊗: every gene gets N(0, (σ·range)²) noise, σ being a fraction of
 * the gene's feasible range [α_j, β_j], and the result is clipped back into the range.
 */
export function mutate(genome: Genome, rng: Rng, sigma: number, burst: BurstSettings): number[] {
  const { min, max } = geneBounds(burst);
  return genome.map((g, i) => {
    const lo = min[i]!;
    const hi = max[i]!;
    const v = g + rng.gaussian() * sigma * (hi - lo);
    return v < lo ? lo : v > hi ? hi : v;
  });
}

// ---------------------------------------------------------------------------------------------
// The σ schedule

/** How σ narrows once a skeleton stands: found solutions are fragile. */
export interface SigmaSchedule {
  /** σ is multiplied by this once any skeleton stands (fine search around a found solution). */
  readonly standingFactor: number;
  /**
   * After the first stand, every generation that adds no standing skeleton multiplies σ by
   * this once more, for good (down to stallFloor): a fragile solution is searched ever more
   * closely, until its clones stand. 1 switches the narrowing off.
   */
  readonly stallFactor: number;
  /** The smallest multiplier the narrowing reaches. */
  readonly stallFloor: number;
}

/**
 * The schedule every run uses. Noise of 1, 3 and 10 % of each gene's range kept 16, 7 and 4 of
 * 20 perturbed copies of a standing genome standing (README, "Why the model is built this way"):
 * with σ 0.3, the cut to 15 % gives 4.5 %, and the narrowing goes on towards 1 % and below.
 */
export const SIGMA_SCHEDULE: SigmaSchedule = { standingFactor: 0.15, stallFactor: 0.7, stallFloor: 0.01 };

/** Where the schedule stands: whether any skeleton has stood, and for how long nothing new has. */
export interface ScheduleProgress {
  readonly anyStood: boolean;
  /** Generations since the first stand in which the number standing did not grow. */
  readonly stall: number;
  /** How many stood in the last generation told. */
  readonly lastStanding: number;
}

/**
 * The progress after a generation in which `standing` skeletons stand. The narrowing only
 * grows: widening σ again after a stall would throw the next clones off the found solution.
 */
export function advanceSchedule(progress: ScheduleProgress, standing: number): ScheduleProgress {
  const anyStood = progress.anyStood || standing > 0;
  const stall = anyStood && standing <= progress.lastStanding ? progress.stall + 1 : progress.stall;
  return { anyStood, stall, lastStanding: standing };
}

/** The σ of the mutations made at this point of the schedule (fraction of each gene's range). */
export function mutationSigma(sigma: number, schedule: SigmaSchedule, progress: ScheduleProgress): number {
  const narrowing = Math.max(schedule.stallFloor, schedule.stallFactor ** progress.stall);
  return sigma * (progress.anyStood ? schedule.standingFactor * narrowing : 1);
}

// ---------------------------------------------------------------------------------------------
// The strategy: ask for genomes, tell their fitness

export interface EvolutionSettings {
  /** η: skeletons per generation. */
  readonly populationSize: number;
  /** Mutation σ before any skeleton stands, as a fraction of each gene's feasible range. */
  readonly sigma: number;
  readonly schedule: SigmaSchedule;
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

/** Everything a strategy needs to continue exactly where it stopped (saved in run files). */
export interface StrategyState extends ScheduleProgress {
  /** The genomes to evaluate next, by skeleton index. */
  readonly population: Genome[];
  /** Generations told so far. */
  readonly generation: number;
  readonly rng: ReturnType<Rng['state']>;
}

/** The ask/tell interface the evolution loop drives: an optimiser with explicit state. */
export interface Strategy {
  /** The genomes to evaluate this generation, by skeleton index. */
  ask(): readonly Genome[];
  /** Takes every skeleton's Ψ (by index), logs the generation and builds the next population. */
  tell(fitness: readonly number[]): GenerationRecord;
  /** A copy of the state; `fromState` continues from it exactly. */
  state(): StrategyState;
}

export class EvolutionStrategy implements Strategy {
  readonly settings: EvolutionSettings;
  private readonly rng: Rng;
  private population: Genome[];
  private generation: number;
  private progress: ScheduleProgress;

  private constructor(settings: EvolutionSettings, rng: Rng, population: Genome[], generation: number, progress: ScheduleProgress) {
    this.settings = settings;
    this.rng = rng;
    this.population = population;
    this.generation = generation;
    this.progress = progress;
  }

  /** A new run: the initial genomes uniform in [α_j, β_j] (section 4), from the run's seed. */
  static create(settings: EvolutionSettings, seed: number): EvolutionStrategy {
    const rng = new Rng(seed);
    const population = Array.from({ length: settings.populationSize }, () => randomGenome(rng, settings.burst));
    return new EvolutionStrategy(settings, rng, population, 0, { anyStood: false, stall: 0, lastStanding: 0 });
  }

  /** Continues a run from a saved state (`state()`), exactly as if it had never stopped. */
  static fromState(settings: EvolutionSettings, state: StrategyState): EvolutionStrategy {
    if (state.population.length !== settings.populationSize) {
      throw new Error(`fromState: the state has ${state.population.length} genomes, the settings ${settings.populationSize} skeletons`);
    }
    const { anyStood, stall, lastStanding } = state;
    return new EvolutionStrategy(settings, Rng.fromState(state.rng), state.population.map((g) => [...g]), state.generation, {
      anyStood,
      stall,
      lastStanding,
    });
  }

  ask(): readonly Genome[] {
    return this.population;
  }

  /**
   * Ranks the evaluated population, logs the Table 2 row and builds the next population:
   * selection ⊙ keeps the best and every standing skeleton, and the worst of the rest are
   * replaced by clones ⋈ of the best mutated by ⊗ (or, for the random strategy, by fresh genomes).
   */
  tell(fitness: readonly number[]): GenerationRecord {
    const n = this.population.length;
    if (fitness.length !== n) throw new Error(`tell: expected ${n} fitness values, got ${fitness.length}`);
    this.generation++;
    const selection = select(fitness, this.settings.replace);
    this.progress = advanceSchedule(this.progress, selection.standing);
    const sigma = mutationSigma(this.settings.sigma, this.settings.schedule, this.progress);
    const parents = cloneParents(selection, fitness).map((i) => this.population[i]!);
    selection.replaced.forEach((i, k) => {
      this.population[i] =
        this.settings.strategy === 'random' ? randomGenome(this.rng, this.settings.burst) : mutate(parents[k]!, this.rng, sigma, this.settings.burst);
    });
    return {
      generation: this.generation,
      best: selection.best + 1,
      worst: selection.worst + 1,
      replaced: selection.replaced.map((i) => i + 1),
      passed: selection.passed.map((i) => i + 1),
      fitness: [...fitness],
      standing: selection.standing,
    };
  }

  state(): StrategyState {
    return {
      population: this.population.map((g) => [...g]),
      generation: this.generation,
      anyStood: this.progress.anyStood,
      stall: this.progress.stall,
      lastStanding: this.progress.lastStanding,
      rng: this.rng.state(),
    };
  }
}
