/**
 * Every user-facing setting in one place: default, range and validation, shared by the command
 * line, the page's URL and its settings panel. Error messages name the setting.
 */
import type { ReplaceCount, StrategyName } from '../search';
import { STRATEGY_DESCRIPTIONS, STRATEGY_NAMES, resamplesEveryone } from '../search';
import { TASKS, TASK_NAMES } from '../task';

export type Propagation = 'subtree' | 'bone';

export interface RunSettings {
  /** Seed of the run's one random generator. */
  readonly seed: number;
  /** η: skeletons per generation. */
  readonly populationSize: number;
  /** Generation limit. */
  readonly maxGenerations: number;
  /**
   * σ as a fraction of each gene's feasible range: the paper's mutation σ (before the first
   * stand), or the initial step size of es and the CMA-ES variants; random search ignores it.
   */
  readonly sigma: number;
  /** Skeletons replaced by mutated clones of the best per generation (a count, or `all`); paper and random only. */
  readonly replace: ReplaceCount;
  /** How an impulse acts: on the bone's whole forward sequence (the paper) or on that bone only. */
  readonly propagation: Propagation;
  /** Every impulse is zero (a control run: nothing may stand). */
  readonly zeroForces: boolean;
  /** The optimiser (`STRATEGY_DESCRIPTIONS` says what each does). */
  readonly strategy: StrategyName;
  /**
   * What the body gets up from, by name (src/core/task: the start, its seat, the bursts' sites,
   * the boxes): a shipped task (TASKS), or on the command line one read from a task file, whose
   * data the run carries (RunResult.task).
   */
  readonly task: string;
  /**
   * A share of every joint's strength and of the power peak (0.4 to 1): a weaker body, as Learning
   * to Get Up's weak character (Tao et al. 2022) at 0.4.
   */
  readonly strength: number;
}

export const DEFAULT_SETTINGS: RunSettings = {
  seed: 1,
  populationSize: 10,
  maxGenerations: 50,
  sigma: 0.3,
  replace: 'all',
  propagation: 'subtree',
  zeroForces: false,
  strategy: 'paper',
  task: 'floor-sit',
  strength: 1,
};

export type SettingKey = keyof RunSettings;

/** How a setting's value is written and checked: the page's field and the command line's value are derived from it. */
export type SettingValue =
  | { readonly kind: 'integer'; readonly min: number; readonly max: number }
  | { readonly kind: 'decimal'; readonly min: number; readonly max: number }
  /** A count, or the word `all`. */
  | { readonly kind: 'count-or-all'; readonly min: number; readonly max: number }
  | { readonly kind: 'choice'; readonly options: readonly { readonly value: string; readonly label: string }[] }
  /** On or off: a command-line switch (no value). */
  | { readonly kind: 'switch' };

/**
 * One user-facing setting, declared once: the command line's option and its help, the page's
 * URL parameter, its form field and its limits all come from here.
 */
export interface SettingSpec {
  readonly key: SettingKey;
  /** Command-line flag (without --) and URL parameter name. */
  readonly name: string;
  /** The page's field label, also the name its messages use there (null: not on the page). */
  readonly label: string | null;
  /** What it means, for --help. */
  readonly description: string;
  readonly value: SettingValue;
  /** A lower upper bound on the page than on the command line (the page draws every skeleton). */
  readonly pageMax?: number;
}

export class SettingError extends Error {
  /** The setting's name (its flag and URL parameter), whatever name the message used. */
  readonly setting: string;
  constructor(setting: string, message: string, shownAs = setting) {
    super(`${shownAs}: ${message}`);
    this.setting = setting;
  }
}

/** Upper population bound on the command line; the page caps it lower (it draws every skeleton). */
export const MAX_POPULATION = 1000;
/** Skeletons the page draws at most. */
export const PAGE_MAX_POPULATION = 100;

export const SETTING_SPECS: readonly SettingSpec[] = [
  {
    key: 'seed',
    name: 'seed',
    label: 'Seed',
    description: 'seed of the random generator',
    value: { kind: 'integer', min: 0, max: 0xffffffff },
  },
  {
    key: 'populationSize',
    name: 'population',
    label: 'Skeletons',
    description: 'skeletons per generation, η',
    value: { kind: 'integer', min: 2, max: MAX_POPULATION },
    pageMax: PAGE_MAX_POPULATION,
  },
  {
    key: 'maxGenerations',
    name: 'max-generations',
    label: 'Generation limit',
    description: 'generation limit',
    value: { kind: 'integer', min: 1, max: 100000 },
  },
  {
    key: 'sigma',
    name: 'sigma',
    label: 'σ (fraction of range)',
    description:
      'σ as a fraction of each gene range: the mutation σ of paper, the initial step size of es, cmaes and sep-cmaes (above 0 for those); random ignores it',
    value: { kind: 'decimal', min: 0, max: 1 },
  },
  {
    key: 'replace',
    name: 'replace',
    label: 'Replaced per generation',
    description:
      'skeletons replaced by mutated clones (paper) or fresh genomes (random) per generation: a count or "all" (every one not standing); es, cmaes and sep-cmaes resample all and take only "all"',
    value: { kind: 'count-or-all', min: 1, max: MAX_POPULATION },
  },
  {
    key: 'strategy',
    name: 'strategy',
    label: 'Optimiser',
    description:
      '"paper" (elitism, cloning, Gaussian mutation), "random" (random search), "es" (isotropic evolution strategy with step-size adaptation), "cmaes" (CMA-ES) or "sep-cmaes" (separable CMA-ES)',
    value: {
      kind: 'choice',
      options: STRATEGY_NAMES.map((name) => ({ value: name, label: STRATEGY_DESCRIPTIONS[name].choice })),
    },
  },
  {
    key: 'propagation',
    name: 'propagation',
    label: 'Force propagation',
    description: '"subtree" (the paper: an impulse acts on the bone and its forward sequence) or "bone" (that bone only)',
    value: {
      kind: 'choice',
      options: [
        { value: 'subtree', label: 'subtree (the paper)' },
        { value: 'bone', label: 'that bone only' },
      ],
    },
  },
  {
    key: 'task',
    name: 'task',
    label: 'Task',
    description: `what the body gets up from: ${TASK_NAMES.map((name) => `"${name}" (${TASKS[name].description})`).join(', ')}, or on the command line a task file, FILE.json (docs/tasks.md)`,
    value: {
      kind: 'choice',
      options: TASK_NAMES.map((name) => ({ value: name, label: TASKS[name].label })),
    },
  },
  {
    key: 'strength',
    name: 'strength',
    label: 'Strength',
    description: "share of every joint's strength and of the power peak: 1 a healthy adult's, 0.4 a weak one's",
    value: { kind: 'decimal', min: 0.4, max: 1 },
  },
  {
    key: 'zeroForces',
    name: 'zero-forces',
    label: null,
    description: 'every impulse is zero (a control: nothing may stand)',
    value: { kind: 'switch' },
  },
];

/**
 * Where a value comes from: the command line (and a run file), the page's URL or the page's
 * panel. The page's limit applies to both of the page's; the panel's messages name the field
 * by its label, the others by the setting's name.
 */
export type SettingSource = 'cli' | 'url' | 'panel';

/** Parses a setting's text from `source`; throws a SettingError naming the setting as that source does. */
export function parseSetting(spec: SettingSpec, raw: string, source: SettingSource = 'cli'): RunSettings[SettingKey] {
  const shown = source === 'panel' && spec.label ? spec.label : spec.name;
  const problem = (message: string) => new SettingError(spec.name, message, shown);
  const v = spec.value;
  const range = (min: number, max: number, x: number) => {
    if (x < min || x > max) throw problem(`must be between ${min} and ${max}, got ${x}`);
    return x;
  };
  const max = source !== 'cli' && spec.pageMax !== undefined ? spec.pageMax : 'max' in v ? v.max : 0;
  switch (v.kind) {
    case 'integer':
    case 'count-or-all': {
      if (v.kind === 'count-or-all' && raw === 'all') return 'all';
      if (!/^[+-]?\d+$/.test(raw.trim()))
        throw problem(`expected ${v.kind === 'integer' ? 'an integer' : 'an integer or "all"'}, got "${raw}"`);
      return range(v.min, max, Number(raw));
    }
    case 'decimal': {
      const t = raw.trim();
      const x = t === '' ? NaN : Number(t);
      if (!Number.isFinite(x)) throw problem(`expected a number, got "${raw}"`);
      return range(v.min, max, x);
    }
    case 'choice':
      if (!v.options.some((o) => o.value === raw))
        throw problem(`expected one of ${v.options.map((o) => o.value).join(', ')}, got "${raw}"`);
      return raw as RunSettings[SettingKey];
    case 'switch':
      if (raw !== 'true' && raw !== 'false') throw problem(`expected true or false, got "${raw}"`);
      return raw === 'true';
  }
}

/** The value type of a setting for --help (`integer 2..1000`, `paper|random|…`, `integer|all`). */
export function settingValueHelp(spec: SettingSpec): string {
  const v = spec.value;
  switch (v.kind) {
    case 'integer':
      return `integer ${v.min}..${v.max}`;
    case 'decimal':
      return `number ${v.min}..${v.max}`;
    case 'count-or-all':
      return `integer ${v.min}..${v.max}|all`;
    case 'choice':
      return v.options.map((o) => o.value).join('|');
    case 'switch':
      return '';
  }
}

/** The settings the page's run settings panel shows, in its order. */
export const PAGE_SETTING_SPECS: readonly SettingSpec[] = SETTING_SPECS.filter((s) => s.label !== null);

/** Whether two runs have the same settings, field by field (key order does not matter). */
export function sameSettings(a: RunSettings, b: RunSettings): boolean {
  return (Object.keys(DEFAULT_SETTINGS) as (keyof RunSettings)[]).every((key) => a[key] === b[key]);
}

export function specByName(name: string): SettingSpec | undefined {
  return SETTING_SPECS.find((s) => s.name === name);
}

/** Checks relations between settings; throws a SettingError naming the setting as `source` does (the panel by its label). */
export function validateSettings(s: RunSettings, source: SettingSource = 'cli'): RunSettings {
  const problem = (name: string, message: string) => {
    const label = source === 'panel' ? specByName(name)?.label : null;
    return new SettingError(name, message, label ?? name);
  };
  if (resamplesEveryone(s.strategy)) {
    if (typeof s.replace === 'number') {
      throw problem('replace', `strategy ${s.strategy} resamples every skeleton each generation; only "all" applies, got ${s.replace}`);
    }
    if (s.sigma <= 0) throw problem('sigma', `the initial step size of strategy ${s.strategy} must be above 0, got ${s.sigma}`);
  }
  if (typeof s.replace === 'number' && s.replace >= s.populationSize) {
    throw problem(
      'replace',
      `must be below ${source === 'panel' ? 'the number of skeletons' : 'the population'} (${s.populationSize}), got ${s.replace}`,
    );
  }
  return s;
}
