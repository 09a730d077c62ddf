/**
 * The evolution loop, independent of where physics runs: it asks the strategy for genomes,
 * has an evaluator simulate the ones that changed, and tells the fitness back (sections 3-4).
 * The command line runs it with an in-process evaluator, the page with its physics worker.
 */
import type { BodyPose, BurstSettings, Genome, Vec3 } from '../body';
import { BONES, DEFAULT_BURST, boneWorldPoint, geneBounds, poseMap } from '../body';
import type { GeneBounds, GenerationRecord, SearchSettings, StrategyState } from '../search';
import { SIGMA_SCHEDULE, createStrategy, strategyFromState } from '../search';
import type { RunSettings } from './settings';
import type { EngineBuild } from './engine';
import { EngineUnavailableError } from './errors';
import type { Task } from '../task';
import { taskByName } from '../task';

/**
 * How an evaluation ended: at rest (scored), at the simulated-time cap still moving, or with a
 * non-finite state (both scored worst).
 */
export const EVALUATION_STATUSES = ['rest', 'timeout', 'non-finite'] as const;
export type EvaluationStatus = (typeof EVALUATION_STATUSES)[number];

/** What physics reports for one skeleton. */
export interface EvaluationOutcome {
  readonly fitness: number;
  readonly status: EvaluationStatus;
  /** Simulated seconds until rest. */
  readonly seconds: number;
  /** Final body transforms in BODY_BONES order. */
  readonly bodies: readonly BodyPose[];
}

export interface EvaluationRequest {
  /** 0-based skeleton index. */
  readonly index: number;
  readonly genome: Genome;
}

/** Simulates skeletons; results in request order. */
export interface Evaluator {
  /** The engine build that simulates (recorded in the run file: a run replays bit for bit only on it). */
  readonly engine: EngineBuild;
  evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]>;
}

/**
 * The burst settings a run uses: its task's sites (none: no impulse gene) and motion-gene
 * intervals; zero forces pin every impulse bound (and start time) to 0.
 */
export function burstForSettings(
  settings: RunSettings,
  base: BurstSettings = DEFAULT_BURST,
  task: Task = taskByName(settings.task),
): BurstSettings {
  const sites = task.burstSites;
  const own = Object.keys(task.motionIntervals).length ? { motionIntervals: task.motionIntervals } : {};
  const burst = sites === base.sites && !own.motionIntervals ? base : { ...base, sites, ...own };
  return settings.zeroForces ? { ...burst, impulseScale: 0, maxStart: 0 } : burst;
}

/** The strategy settings of a run: its η, σ, replacement rule and strategy, over the genome's bounds. */
export function evolutionSettings(settings: RunSettings, bounds: GeneBounds): SearchSettings {
  return {
    populationSize: settings.populationSize,
    sigma: settings.sigma,
    schedule: SIGMA_SCHEDULE,
    replace: settings.replace,
    strategy: settings.strategy,
    bounds,
  };
}

export interface FinalSkeleton {
  readonly fitness: number;
  readonly status: EvaluationStatus;
  /** Every bone's reported point (its centre), world frame, metres, y up. */
  readonly bones: Record<string, Vec3>;
}

export interface RunResult {
  /** 9 (format 8, without the task, is read as the floor-sit's; earlier formats are refused by parseRunFile, which says why: runFile.ts). */
  readonly formatVersion: 9;
  /** The engine build that simulated the run (LEGACY_ENGINE for a file saved before this was recorded). */
  readonly engine: EngineBuild;
  readonly seed: number;
  readonly populationSize: number;
  readonly settings: RunSettings;
  /** The task the run gets up from, as data (settings.task is its name). */
  readonly task: Task;
  readonly burst: BurstSettings;
  /** True when every skeleton stands. */
  readonly solved: boolean;
  /** The generation at which all stood, or the number of generations run. */
  readonly generations: number;
  readonly firstStandingGeneration: number | null;
  /**
   * The evaluation that produced the first standing skeleton, counted as `evaluations` counts
   * (1-based, in the order the loop sends a generation's skeletons), or null if none stood
   * (or the file was saved before this was recorded).
   */
  readonly firstStandingEvaluations: number | null;
  /** Physics evaluations performed (unchanged skeletons are not simulated again); when solved, the evaluations to all standing. */
  readonly evaluations: number;
  readonly history: GenerationRecord[];
  /** Every generation's genomes, by skeleton index, as evaluated. */
  readonly genomes: Genome[][];
  readonly final: FinalSkeleton[];
  /** Everything needed to continue the run exactly where it stopped (`--resume`). */
  readonly checkpoint: RunCheckpoint;
}

export interface RunCheckpoint {
  /** The strategy after the last generation: its state (the next population, or what it is sampled from) and the generator's. */
  readonly strategy: StrategyState;
  /** The last evaluation of every skeleton (reused for skeletons that do not change). */
  readonly outcomes: EvaluationOutcome[];
}

export function bonePositions(bodies: readonly BodyPose[]): Record<string, Vec3> {
  const map = poseMap(bodies);
  const out: Record<string, Vec3> = {};
  for (const b of BONES) out[b.name] = boneWorldPoint(b.name, map);
  return out;
}

export interface GenerationEvent {
  readonly record: GenerationRecord;
  readonly outcomes: readonly EvaluationOutcome[];
  readonly genomes: readonly Genome[];
  /** Indices simulated this generation (0-based). */
  readonly evaluated: readonly number[];
  readonly strategyState: StrategyState;
  /** The run so far as a saved run (what `--out`, the page's save and autosave write). */
  readonly result: () => RunResult;
}

export interface RunOptions {
  readonly burst?: BurstSettings;
  /** The task's data (default: the shipped task settings.task names; a resumed run's own). */
  readonly task?: Task;
  readonly onGeneration?: (event: GenerationEvent) => void;
  /** Checked before each generation; a true value stops the run where it is. */
  readonly shouldStop?: () => boolean;
  /**
   * An evaluation budget: stop before a generation whose evaluations would take the total
   * above this, so a run never spends more (the same limit for every strategy).
   */
  readonly maxEvaluations?: number;
  /** A saved run to continue from its last generation (same settings but the generation limit). */
  readonly resume?: RunResult;
}

function sameGenome(a: Genome, b: Genome): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** Runs evolution until every skeleton stands or the generation limit. */
export async function runEvolution(settings: RunSettings, evaluator: Evaluator, options: RunOptions = {}): Promise<RunResult> {
  const saved = options.resume;
  const task = options.task ?? saved?.task ?? taskByName(settings.task);
  if (task.name !== settings.task) throw new Error(`the run's task is ${settings.task}, but task ${task.name} was given`);
  const burst = burstForSettings(settings, options.burst, task);
  // Another build gives other numbers: the resumed run would not be the run it continues.
  if (saved && saved.engine !== evaluator.engine) {
    throw new EngineUnavailableError(`the run was made with ${saved.engine}; it cannot be continued with ${evaluator.engine}`);
  }
  const evolution = evolutionSettings(settings, geneBounds(burst));
  const strategy = saved ? strategyFromState(evolution, saved.checkpoint.strategy) : createStrategy(evolution, settings.seed);
  const history: GenerationRecord[] = saved ? [...saved.history] : [];
  const genomesLog: Genome[][] = saved ? [...saved.genomes] : [];
  let outcomes: (EvaluationOutcome | null)[] = saved ? [...saved.checkpoint.outcomes] : new Array(settings.populationSize).fill(null);
  let previous: Genome[] = saved ? [...saved.genomes[saved.genomes.length - 1]!] : [];
  let firstStanding: number | null = saved?.firstStandingGeneration ?? null;
  let firstStandingEvaluations: number | null = saved?.firstStandingEvaluations ?? null;
  let evaluations = saved?.evaluations ?? 0;
  let solved = saved?.solved ?? false;

  for (let g = history.length + 1; g <= settings.maxGenerations && !solved; g++) {
    if (options.shouldStop?.()) break;
    const genomes = strategy.ask().map((x) => [...x]);
    // An evaluation is deterministic: a skeleton whose impulses did not change keeps its result.
    const requests: EvaluationRequest[] = [];
    genomes.forEach((genome, index) => {
      if (!outcomes[index] || !previous[index] || !sameGenome(previous[index]!, genome)) requests.push({ index, genome });
    });
    if (options.maxEvaluations !== undefined && evaluations + requests.length > options.maxEvaluations) break;
    const results = await evaluator.evaluate(requests);
    const spentBefore = evaluations;
    evaluations += requests.length;
    outcomes = [...outcomes];
    requests.forEach((r, k) => {
      outcomes[r.index] = results[k]!;
    });
    previous = genomes;
    const current = outcomes as EvaluationOutcome[];
    const record = strategy.tell(current.map((o) => o.fitness));
    history.push(record);
    genomesLog.push(genomes);
    if (record.standing > 0 && firstStanding === null) {
      firstStanding = record.generation;
      // Nothing stood before this generation, so the first stander is among its evaluations.
      firstStandingEvaluations = spentBefore + results.findIndex((o) => o.fitness === 0) + 1;
    }
    const done = record.standing === settings.populationSize;
    options.onGeneration?.({
      record,
      outcomes: current,
      genomes,
      evaluated: requests.map((r) => r.index),
      strategyState: strategy.state(),
      result: () => snapshot(done),
    });
    if (done) {
      solved = true;
      break;
    }
  }
  return snapshot(solved);

  function snapshot(isSolved: boolean): RunResult {
    const last = outcomes as EvaluationOutcome[];
    return {
      formatVersion: 9,
      engine: evaluator.engine,
      seed: settings.seed,
      populationSize: settings.populationSize,
      settings,
      task,
      burst,
      solved: isSolved,
      generations: history.length,
      firstStandingGeneration: firstStanding,
      firstStandingEvaluations,
      evaluations,
      history: [...history],
      genomes: [...genomesLog],
      final: last.map((o) => ({ fitness: o.fitness, status: o.status, bones: bonePositions(o.bodies) })),
      checkpoint: { strategy: strategy.state(), outcomes: [...last] },
    };
  }
}
