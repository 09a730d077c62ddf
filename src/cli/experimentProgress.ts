/**
 * An experiment's progress file (`npm run experiment -- --progress FILE`, continued with
 * `--resume FILE`): the experiment's options, the runs that finished (what the tables need of
 * them) and every run in progress as a saved run after its last generation, so that a stopped
 * or killed coordinator goes on without evaluating a finished run or generation again, and the
 * tables come out as if it had never stopped.
 *
 * It is rewritten as a whole (a temporary file renamed over it, so a kill never leaves half a
 * file) when a run finishes and after generations, at most once every WRITE_INTERVAL_MS: a
 * generation lost to a kill within that second is evaluated again on resume (the queue still
 * holds its jobs' results, for a while: KEEP_COMPLETED).
 */
import { readFileSync, renameSync, writeFileSync } from 'node:fs';
import type { EngineBuild, RunOutcome, RunResult, StanderMotion } from '../core/run';
import { RunFileError, errorMessage, isEngineBuild, validateRunFile } from '../core/run';
import type { Json } from '../core/search';
import { SchemaError, arr, bool, fail, int, num, obj } from '../core/search';

export const PROGRESS_KIND = 'standup-experiment-progress';
export const PROGRESS_FORMAT = 1;
/** Least time between two writes of the file for generations (ms); a finished or failed run is written at once. */
export const WRITE_INTERVAL_MS = 1000;
/**
 * Another least time between writes (ms), from the environment: 0 writes after every generation
 * (the tests, which wait on the file's state, use it; a fast machine could otherwise finish a
 * run between two writes).
 */
export const WRITE_INTERVAL_VARIABLE = 'STANDUP_PROGRESS_WRITE_MS';

function writeInterval(): number {
  const raw = process.env[WRITE_INTERVAL_VARIABLE];
  if (raw === undefined) return WRITE_INTERVAL_MS;
  if (!/^\d+$/.test(raw)) throw new Error(`${WRITE_INTERVAL_VARIABLE}: expected a whole number of milliseconds, got "${raw}"`);
  return Number(raw);
}

/** A run of the experiment: its line of the report (the strategy's label) and its seed. */
export interface RunKey {
  readonly label: string;
  readonly seed: number;
}

/** What the experiment's tables need of a finished run. */
export interface FinishedRun extends RunKey {
  readonly outcome: RunOutcome;
  /** Wall seconds the run took (its share of the wall-time line). */
  readonly seconds: number;
  /** The motion of its best stander, or null when its last generation has none. */
  readonly motion: StanderMotion | null;
}

/** A run stopped between generations: everything needed to continue it exactly. */
export interface RunInProgress extends RunKey {
  /** Wall seconds spent on it so far. */
  readonly seconds: number;
  readonly run: RunResult;
}

export interface ExperimentProgressFile {
  readonly kind: typeof PROGRESS_KIND;
  readonly formatVersion: typeof PROGRESS_FORMAT;
  /** The experiment's options (what decides its result), as given on the command line, the build made explicit. */
  readonly arguments: readonly string[];
  readonly engine: EngineBuild;
  /** The model's fingerprint (physical constants, gene table): another version of the project would compute other runs. */
  readonly model: string;
  readonly finished: readonly FinishedRun[];
  readonly inProgress: readonly RunInProgress[];
}

export const runKeyText = (k: RunKey) => `${k.label} seed ${k.seed}`;

/** A progress file that cannot be used: the message names the file and the field. */
export class ProgressFileError extends Error {
  override readonly name = 'ProgressFileError';
}

function numberArray(v: Json, path: string): number[] {
  return arr(v, path).map((x, i) => num(x, `${path}[${i}]`));
}

const nullable = <T>(v: Json, read: (v: Json) => T): T | null => (v === null ? null : read(v));

function outcomeOf(v: Json, path: string): RunOutcome {
  const o = obj(v, path);
  const count = (key: string) => int(o[key], `${path}.${key}`, 0, 1e9);
  return {
    seed: int(o.seed, `${path}.seed`, 0, 0xffffffff),
    solved: bool(o.solved, `${path}.solved`),
    evaluationsToAllStanding: nullable(o.evaluationsToAllStanding, () => count('evaluationsToAllStanding')),
    evaluationsToFirstStander: nullable(o.evaluationsToFirstStander, () => count('evaluationsToFirstStander')),
    evaluations: count('evaluations'),
    generations: count('generations'),
    standingAtEnd: count('standingAtEnd'),
  };
}

function motionOf(v: Json, path: string): StanderMotion {
  const m = obj(v, path);
  const n = (key: string) => num(m[key], `${path}.${key}`);
  // Measured since 2026-12-25: a progress file from before has none.
  const since = (key: string) => (m[key] === undefined ? null : nullable(m[key], () => n(key)));
  // What else the probe reported stays as it was (the report's JSON shows it), in its order.
  return {
    ...(m as object),
    seed: int(m.seed, `${path}.seed`, 0, 0xffffffff),
    airborneSeconds: n('airborneSeconds'),
    totalImpulseNs: n('totalImpulseNs'),
    riseSeconds: nullable(m.riseSeconds, () => n('riseSeconds')),
    seatOffToUprightSeconds: nullable(m.seatOffToUprightSeconds, () => n('seatOffToUprightSeconds')),
    peakTrunkFlexionRad: n('peakTrunkFlexionRad'),
    peakHipExtensionNmPerKg: since('peakHipExtensionNmPerKg'),
    peakKneeExtensionNmPerKg: since('peakKneeExtensionNmPerKg'),
    peakHipPlusKneeNmPerKg: since('peakHipPlusKneeNmPerKg'),
    finalPosture: numberArray(m.finalPosture, `${path}.finalPosture`),
    risePostures: arr(m.risePostures, `${path}.risePostures`).map((p, i) => numberArray(p, `${path}.risePostures[${i}]`)),
    liftPostures: arr(m.liftPostures, `${path}.liftPostures`).map((p, i) => numberArray(p, `${path}.liftPostures[${i}]`)),
    stabilityPoints: int(m.stabilityPoints, `${path}.stabilityPoints`, 0, 1e9),
    stablePoints: int(m.stablePoints, `${path}.stablePoints`, 0, 1e9),
    pausedStablePoints: int(m.pausedStablePoints, `${path}.pausedStablePoints`, 0, 1e9),
    peakMotorPowerBoundW: n('peakMotorPowerBoundW'),
  };
}

function keyOf(o: Readonly<Record<string, Json>>, path: string): RunKey {
  if (typeof o.label !== 'string' || !o.label) fail(`${path}.label`, 'expected the name of a strategy');
  return { label: o.label, seed: int(o.seed, `${path}.seed`, 0, 0xffffffff) };
}

/** Checks a parsed progress file field by field (SchemaError naming the field). */
export function validateProgressFile(value: Json): ExperimentProgressFile {
  const o = obj(value, 'file');
  if (o.kind !== PROGRESS_KIND) fail('kind', `expected "${PROGRESS_KIND}": this is not an experiment's progress file`);
  if (o.formatVersion !== PROGRESS_FORMAT) fail('formatVersion', `expected ${PROGRESS_FORMAT}, got ${JSON.stringify(o.formatVersion)}`);
  const args = arr(o.arguments, 'arguments').map((a, i) => {
    if (typeof a !== 'string') fail(`arguments[${i}]`, 'expected a string');
    return a;
  });
  if (!isEngineBuild(o.engine)) fail('engine', `unknown engine build ${JSON.stringify(o.engine)}`);
  if (typeof o.model !== 'string') fail('model', 'expected the model fingerprint');
  const finished = arr(o.finished, 'finished').map((f, i): FinishedRun => {
    const path = `finished[${i}]`;
    const e = obj(f, path);
    const key = keyOf(e, path);
    const outcome = outcomeOf(e.outcome, `${path}.outcome`);
    if (outcome.seed !== key.seed) fail(`${path}.outcome.seed`, `differs from the run's seed ${key.seed}`);
    const seconds = num(e.seconds, `${path}.seconds`);
    return { ...key, outcome, seconds, motion: nullable(e.motion, () => motionOf(e.motion, `${path}.motion`)) };
  });
  const inProgress = arr(o.inProgress, 'inProgress').map((r, i): RunInProgress => {
    const path = `inProgress[${i}]`;
    const e = obj(r, path);
    const key = keyOf(e, path);
    let run: RunResult;
    try {
      run = validateRunFile(e.run);
    } catch (err) {
      // The run file's own message names its field: put it under this entry's path.
      if (err instanceof RunFileError) throw new SchemaError(`${path}.run.${err.message.replace(/^file: /, '')}`);
      throw err;
    }
    if (run.seed !== key.seed) fail(`${path}.run.seed`, `differs from the run's seed ${key.seed}`);
    if (run.engine !== o.engine) fail(`${path}.run.engine`, `differs from the experiment's ${o.engine}`);
    return { ...key, seconds: num(e.seconds, `${path}.seconds`), run };
  });
  return { kind: PROGRESS_KIND, formatVersion: PROGRESS_FORMAT, arguments: args, engine: o.engine, model: o.model, finished, inProgress };
}

/** Reads and checks a progress file; a ProgressFileError naming the file and what is wrong. */
export function readProgressFile(path: string): ExperimentProgressFile {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new ProgressFileError(`cannot read ${path} (${errorMessage(e)})`);
  }
  let value: Json;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new ProgressFileError(`${path} is not JSON (${errorMessage(e)}): it is not an experiment's progress file, or it was cut short`);
  }
  try {
    return validateProgressFile(value);
  } catch (e) {
    if (e instanceof SchemaError) throw new ProgressFileError(`${path} is not a usable progress file: ${e.message}`);
    throw e;
  }
}

/**
 * The experiment's progress, kept in memory as runs go and written to `path` (when there is
 * one): at once for a finished or failed run, for generations at most every WRITE_INTERVAL_MS.
 */
export class ProgressWriter {
  private readonly finished = new Map<string, FinishedRun>();
  private readonly inProgress = new Map<string, RunInProgress>();
  private lastWrite = Number.NEGATIVE_INFINITY;
  private readonly interval = writeInterval();
  private pending: ReturnType<typeof setTimeout> | null = null;
  /** The last write's failure, if it failed (the experiment goes on and says so once). */
  writeFailure: string | null = null;

  constructor(
    private path: string | null,
    private readonly header: Pick<ExperimentProgressFile, 'arguments' | 'engine' | 'model'>,
    resumed?: ExperimentProgressFile,
  ) {
    for (const f of resumed?.finished ?? []) this.finished.set(runKeyText(f), f);
    for (const r of resumed?.inProgress ?? []) this.inProgress.set(runKeyText(r), r);
  }

  get file(): string | null {
    return this.path;
  }

  /** The run's state after a generation. */
  generation(key: RunKey & { readonly seconds: number }, run: RunResult): void {
    this.inProgress.set(runKeyText(key), { label: key.label, seed: key.seed, seconds: key.seconds, run });
    this.schedule();
  }

  finish(run: FinishedRun): void {
    this.inProgress.delete(runKeyText(run));
    this.finished.set(runKeyText(run), run);
    this.writeNow();
  }

  /** A run that stopped on an error: its last generation stays in progress, to be continued by --resume. */
  failed(): void {
    this.writeNow();
  }

  /** Writes from now on to `path` (a failure with no --progress file saves the state somewhere). */
  saveTo(path: string): void {
    this.path = path;
    this.writeNow();
  }

  /** What there is to continue: the runs finished and in progress. */
  counts(): { readonly finished: number; readonly inProgress: number } {
    return { finished: this.finished.size, inProgress: this.inProgress.size };
  }

  /** Writes what is pending and stops the timer. */
  close(): void {
    if (this.pending !== null) this.writeNow();
  }

  private schedule(): void {
    if (this.path === null || this.pending !== null) return;
    const wait = this.lastWrite + this.interval - performance.now();
    if (wait <= 0) this.writeNow();
    else this.pending = setTimeout(() => this.writeNow(), wait);
  }

  private writeNow(): void {
    if (this.pending !== null) clearTimeout(this.pending);
    this.pending = null;
    if (this.path === null) return;
    this.lastWrite = performance.now();
    const file: ExperimentProgressFile = {
      kind: PROGRESS_KIND,
      formatVersion: PROGRESS_FORMAT,
      ...this.header,
      finished: [...this.finished.values()],
      inProgress: [...this.inProgress.values()],
    };
    const temporary = `${this.path}.${process.pid}.tmp`;
    try {
      writeFileSync(temporary, JSON.stringify(file));
      renameSync(temporary, this.path);
      this.writeFailure = null;
    } catch (e) {
      this.writeFailure = errorMessage(e);
    }
  }
}
