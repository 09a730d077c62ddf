/**
 * Every optimiser the evolution loop can drive, registered by name as data (as Rapier's testbed
 * registers its scenes): the paper's operators, random search, an isotropic evolution strategy
 * and two CMA-ES variants. The registry owns the union of their saved states, their factories
 * and the dispatch to each one's state parser; adding a strategy is its own file and one line
 * in STRATEGIES. Every one searches the same genome (each gene in its feasible interval), so the
 * worker pool, replay and the exports work with all of them.
 */
import { CMAES } from './cmaes';
import { ES } from './es';
import type { JsonObject } from './json';
import { fail } from './json';
import type { PaperSettings, PaperState } from './paper';
import { PAPER, PAPER_STRICT } from './paper';
import { RANDOM } from './random';
import { SEP_CMAES } from './sepCmaes';
import type { GaussianState } from './gaussian';
import type { CloneMakeup, GenerationRecord, StateShape, Strategy, StrategyDescription, StrategyEntry } from './strategy';

/** Every strategy, in the order the help and the experiment list them. */
export const STRATEGIES = {
  paper: PAPER,
  'paper-strict': PAPER_STRICT,
  random: RANDOM,
  es: ES,
  cmaes: CMAES,
  'sep-cmaes': SEP_CMAES,
} as const;

export type StrategyName = keyof typeof STRATEGIES;
export const STRATEGY_NAMES = Object.keys(STRATEGIES) as StrategyName[];

/** The saved state of any strategy; `kind` names it (a state saved without `kind` is the paper's shape). */
export type StrategyState = PaperState | GaussianState;

/** What each strategy is and how its Table 2 reads, by name (the page, the help and docs/optimisers.md use these words). */
export const STRATEGY_DESCRIPTIONS = Object.fromEntries(STRATEGY_NAMES.map((name) => [name, STRATEGIES[name].description])) as Readonly<
  Record<StrategyName, StrategyDescription>
>;

/** The settings a strategy is made with: the common ones, and which strategy (the paper's may carry its σ schedule). */
export interface SearchSettings extends PaperSettings {
  readonly strategy: StrategyName;
}

function entry(name: StrategyName): StrategyEntry<StrategyState> {
  return STRATEGIES[name] as unknown as StrategyEntry<StrategyState>;
}

/** What generation g of a run of this strategy is made of (its clones of the best), or null for a strategy that does not clone. */
export function cloneMakeupOf(name: StrategyName, history: readonly GenerationRecord[], g: number): CloneMakeup | null {
  return STRATEGIES[name].makeup?.(history, g) ?? null;
}

/** Whether a strategy samples a whole new population every generation (es and the CMA-ES variants). */
export function resamplesEveryone(name: StrategyName): boolean {
  return STRATEGIES[name].resamplesEveryone;
}

/** A new run of the strategy the settings name, from the run's one seed. */
export function createStrategy(settings: SearchSettings, seed: number): Strategy<StrategyState> {
  return entry(settings.strategy).create(settings, seed);
}

/**
 * The one place of the rule for states saved before there were other strategies: a state with
 * no `kind` is the paper's state shape, used by `paper` and `random` (the strategies that
 * resample everyone always saved one). Null when the state may be read as `strategy`'s.
 */
function kindProblem(kind: unknown, strategy: StrategyName): 'missing' | 'other' | null {
  if (kind === undefined) return resamplesEveryone(strategy) ? 'missing' : null;
  return kind === strategy ? null : 'other';
}

/** Continues a saved state exactly. The state must be of the strategy the settings name (see `kindProblem` for states without `kind`). */
export function strategyFromState(settings: SearchSettings, state: StrategyState): Strategy<StrategyState> {
  const kind: unknown = (state as { kind?: unknown }).kind;
  const problem = kindProblem(kind, settings.strategy);
  if (problem === 'missing')
    throw new Error(`strategyFromState: a state without kind is the paper's, the settings say ${settings.strategy}`);
  if (problem === 'other')
    throw new Error(`strategyFromState: the state is of strategy ${String(kind)}, the settings say ${settings.strategy}`);
  return entry(settings.strategy).fromState(settings, { ...state, kind: settings.strategy } as StrategyState);
}

/** Reads a saved state of the strategy `strategy` from untrusted JSON at `path`; a SchemaError names the field. */
export function parseStrategyState(state: JsonObject, path: string, strategy: StrategyName, shape: StateShape): StrategyState {
  const problem = kindProblem(state.kind, strategy);
  if (problem === 'missing') fail(`${path}.kind`, `missing (required for strategy ${strategy})`);
  if (problem === 'other') fail(`${path}.kind`, `${JSON.stringify(state.kind)} differs from settings.strategy "${strategy}"`);
  return entry(strategy).parseState(state, path, shape);
}
