/**
 * The one interface every optimiser implements, ask/tell with explicit state (as evosax and
 * pycma do): the evolution loop asks for genomes, has them evaluated and tells their fitness
 * back; `tell` logs the generation as a Table 2 row. This module knows no strategy: each lives
 * in its own file and is registered by name in registry.ts.
 */
import type { GeneBounds } from './box';
import type { JsonObject } from './json';

/** A genome as the search sees it: one number per gene, inside its bounds. */
export type Genome = readonly number[];

export type ReplaceCount = number | 'all';

/**
 * What a strategy is configured with. Which field applies to which strategy: `sigma` is the
 * paper's mutation σ or, for es and the CMA-ES variants, the initial step size; `replace`
 * applies to paper and random only; random search ignores σ.
 */
export interface StrategySettings {
  /** η: skeletons per generation (λ, the offspring number, for es and the CMA-ES variants). */
  readonly populationSize: number;
  /** σ as a fraction of each gene's feasible range: the mutation σ before any skeleton stands, or the initial step size. */
  readonly sigma: number;
  /** Skeletons replaced per generation: a count, or every one not standing. */
  readonly replace: ReplaceCount;
  /** The feasible interval of every gene ([α_j, β_j] from `geneBounds` for skeletons). */
  readonly bounds: GeneBounds;
}

/** One row of Table 2 plus every skeleton's Ψ. What replaced and passed mean depends on the strategy (its description). */
export interface GenerationRecord {
  /** 1-based generation number g. */
  readonly generation: number;
  /** Index (1-based) of the best skeleton S*. */
  readonly best: number;
  /** Index (1-based) of the worst skeleton S_*. */
  readonly worst: number;
  /** Indices given a new genome for the next generation (paper: mutated clones of the best), worst first. */
  readonly replaced: number[];
  /** Indices passed on unchanged (the best excluded, as in the paper). */
  readonly passed: number[];
  /** Ψ of every skeleton in this generation, by index (position 0 is skeleton 1). */
  readonly fitness: number[];
  /** How many skeletons stand (Ψ = 0). */
  readonly standing: number;
  /**
   * The step size the next generation is sampled with, as a fraction of each gene's range: the
   * paper's mutation σ after the schedule, or σ·√(trace C / n) for es and CMA-ES (the mean
   * standard deviation per normalised coordinate). Absent for random search, which has none,
   * and in runs saved before it was recorded.
   */
  readonly sigma?: number;
}

/** The ask/tell interface the evolution loop drives: an optimiser with explicit state. */
export interface Strategy<State extends { readonly kind: string } = { readonly kind: string }> {
  /** The genomes to evaluate this generation, by skeleton index, each inside its bounds. */
  ask(): readonly Genome[];
  /** Takes every skeleton's Ψ (by index), logs the generation and builds the next population. */
  tell(fitness: readonly number[]): GenerationRecord;
  /** A copy of the state, plain JSON, named by `kind`; the strategy's `fromState` continues from it exactly. */
  state(): State;
}

/** What a strategy is and how to read its Table 2, in words for the help, the page and docs/optimisers.md. */
export interface StrategyDescription {
  /** A short name for legends and tables. */
  readonly label: string;
  /** What the page's Optimiser list calls it. */
  readonly choice: string;
  /** One sentence: what the strategy does. */
  readonly summary: string;
  /** One sentence: what "replaced" and "passed" mean in its Table 2 (the page shows it under the table). */
  readonly table2: string;
  /** What the σ setting means for it. */
  readonly sigma: string;
}

/** What a saved state must fit: the run's population, genome length and generations told. */
export interface StateShape {
  readonly populationSize: number;
  readonly genes: number;
  readonly generations: number;
}

/**
 * A strategy as the registry holds it: its words, its factories and the parser of its saved
 * state. Adding a strategy is one file that exports one of these, and one line in registry.ts.
 */
export interface StrategyEntry<State extends { readonly kind: string } = { readonly kind: string }> {
  readonly description: StrategyDescription;
  /**
   * Whether it samples a whole new population every generation (comma selection): then every
   * skeleton is replaced each generation and `replace` must be "all", and σ must be above 0.
   */
  readonly resamplesEveryone: boolean;
  /** A new run, from the run's one seed. */
  create(settings: StrategySettings, seed: number): Strategy<State>;
  /** Continues a saved state exactly, as if the run had never stopped. */
  fromState(settings: StrategySettings, state: State): Strategy<State>;
  /** Reads a saved state (its `kind` already checked) from untrusted JSON; errors name the field. */
  parseState(state: JsonObject, path: string, shape: StateShape): State;
  /** For a strategy that clones (the paper's ⋈): what generation g is made of, from Table 2 (`cloneMakeup`). */
  readonly makeup?: (history: readonly GenerationRecord[], g: number) => CloneMakeup | null;
}

/**
 * What a generation of a cloning strategy is made of, for the reader: how many of its skeletons
 * are mutated clones of the generation before's best (or, when several tie as best, as standing
 * skeletons do, of those in turn), how many are fresh random genomes, and the σ of the mutation.
 */
export interface CloneMakeup {
  /** Skeletons that are mutated clones. */
  readonly clones: number;
  /** Fresh random genomes (the rescue's immigrants, before the first stand). */
  readonly immigrants: number;
  /** The generation the parents belong to (g − 1), and their indices in it (1-based). */
  readonly parentGeneration: number;
  readonly parents: readonly number[];
  /** Whether the parents stand (Ψ = 0). */
  readonly parentsStand: boolean;
  /** The mutation σ, as a fraction of each gene's range (absent in runs saved before it was recorded). */
  readonly sigma?: number;
}

/**
 * The ranked list L: skeleton indices sorted by Ψ ascending, so L's first element is the best
 * S* and its last the worst S_*. NaN ranks worst; ties keep the lower index first. Every
 * strategy ranks with it, so only the order of Ψ counts.
 */
export function rank(fitness: readonly number[]): number[] {
  const key = (f: number) => (Number.isNaN(f) ? Infinity : f);
  return fitness.map((_, i) => i).sort((a, b) => key(fitness[a]!) - key(fitness[b]!) || a - b);
}
