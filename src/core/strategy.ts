/**
 * The optimisers the evolution loop can drive, behind one ask/tell interface (`Strategy` in
 * evolution.ts): the paper's operators, random search, an isotropic evolution strategy and two
 * CMA-ES variants. Each has explicit, plain-JSON state (saved as `checkpoint.strategy` in run
 * files, discriminated by `kind`) and every one searches the same genome: 121 numbers, each in
 * its feasible interval, so the worker pool, replay and exports work with all of them.
 */
import type { GeneBounds } from './box';
import type { EvolutionSettings, PaperState, Strategy } from './evolution';
import { EvolutionStrategy, SIGMA_SCHEDULE } from './evolution';
import type { GaussianState } from './cmaes';
import { GaussianStrategy, isGaussianStrategy } from './cmaes';
import type { RunSettings } from './settings';

/** Every strategy, in the order the help and the experiment list them. */
export const STRATEGY_NAMES = ['paper', 'random', 'es', 'cmaes', 'sep-cmaes'] as const;
export type StrategyName = (typeof STRATEGY_NAMES)[number];

/** The saved state of any strategy; `kind` names it (a state saved without `kind` is the paper's). */
export type StrategyState = PaperState | GaussianState;

/** What a strategy is and how to read its Table 2, in words for the help, the page and the README. */
export interface StrategyDescription {
  /** A short name for legends and tables. */
  readonly label: string;
  /** One sentence: what the strategy does. */
  readonly summary: string;
  /** One sentence: what "replaced" and "passed" mean in its Table 2 (the page shows it under the table). */
  readonly table2: string;
  /** What the σ setting means for it. */
  readonly sigma: string;
}

const RESAMPLED_ALL =
  'Replaced lists every skeleton, worst first: each generation samples all η genomes anew from the search distribution (comma selection: no genome survives, not even the best); passed is always empty.';

export const STRATEGY_DESCRIPTIONS: Readonly<Record<StrategyName, StrategyDescription>> = {
  paper: {
    label: 'paper',
    summary:
      "The paper's operators (section 3): the best and every standing skeleton pass on unchanged (⊙), the worst of the rest are replaced by clones of the best (⋈) mutated with Gaussian noise (⊗).",
    table2:
      'Replaced: the skeletons given a mutated clone of the best (⋈ then ⊗), worst first; passed: those kept unchanged (⊙), the best excluded; a standing skeleton is never replaced.',
    sigma: 'the mutation σ before any skeleton stands (it narrows after the first stand)',
  },
  random: {
    label: 'random search',
    summary: 'Random search: the best and every standing skeleton pass on unchanged, the worst of the rest get fresh genomes uniform in the feasible intervals.',
    table2:
      'Replaced: the skeletons given a fresh random genome, uniform in the feasible intervals, worst first; passed: those kept unchanged, the best excluded; a standing skeleton is never replaced.',
    sigma: 'not used',
  },
  es: {
    label: 'ES',
    summary:
      'An isotropic (μ/μ_W, λ) evolution strategy with cumulative step-size adaptation: λ = η samples around a mean that moves to the weighted mean of the best μ = η/2, one step size σ for every gene.',
    table2: RESAMPLED_ALL,
    sigma: 'the initial step size',
  },
  cmaes: {
    label: 'CMA-ES',
    summary:
      "CMA-ES (Hansen's tutorial): as es, plus a full covariance matrix learnt by rank-one and rank-μ updates, so the search distribution stretches along the directions that pay.",
    table2: RESAMPLED_ALL,
    sigma: 'the initial step size',
  },
  'sep-cmaes': {
    label: 'sep-CMA-ES',
    summary: 'Separable CMA-ES (Ros and Hansen 2008): CMA-ES with a diagonal covariance, one variance per gene, learnt about n/3 times faster than the full matrix.',
    table2: RESAMPLED_ALL,
    sigma: 'the initial step size',
  },
};

/** Whether a strategy samples a whole new population every generation (es and the CMA-ES variants). */
export function resamplesEveryone(name: StrategyName): boolean {
  return isGaussianStrategy(name);
}

/** The strategy settings of a run: its η, σ, replacement rule and strategy, over the genome's bounds. */
export function evolutionSettings(settings: RunSettings, bounds: GeneBounds): EvolutionSettings {
  return {
    populationSize: settings.populationSize,
    sigma: settings.sigma,
    schedule: SIGMA_SCHEDULE,
    replace: settings.replace,
    strategy: settings.strategy,
    bounds,
  };
}

/** A new run of the strategy the settings name, from the run's one seed. */
export function createStrategy(settings: EvolutionSettings, seed: number): Strategy {
  return resamplesEveryone(settings.strategy) ? GaussianStrategy.create(settings, seed) : EvolutionStrategy.create(settings, seed);
}

/**
 * Continues a saved state exactly. The state must be of the strategy the settings name; a
 * state without `kind` (run files saved before there were other strategies) is the paper's
 * state shape, used by `paper` and `random`.
 */
export function strategyFromState(settings: EvolutionSettings, state: StrategyState): Strategy {
  const kind: string | undefined = (state as { kind?: string }).kind;
  if (kind === undefined && resamplesEveryone(settings.strategy)) {
    throw new Error(`strategyFromState: a state without kind is the paper's, the settings say ${settings.strategy}`);
  }
  if (kind !== undefined && kind !== settings.strategy) throw new Error(`strategyFromState: the state is of strategy ${kind}, the settings say ${settings.strategy}`);
  if (resamplesEveryone(settings.strategy)) return GaussianStrategy.fromState(settings, state as GaussianState);
  return EvolutionStrategy.fromState(settings, state as PaperState);
}
