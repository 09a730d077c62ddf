/**
 * A progress line for long commands: one line on stderr, rewritten in place, only on a terminal
 * (a pipe or a file gets nothing, so the output stays a clean table) and not with --quiet.
 */

/** Seconds as `1h02m`, `4m05s` or `12s`. */
export function formatDuration(seconds: number): string {
  const s = Math.max(0, Math.round(seconds));
  if (s >= 3600) return `${Math.floor(s / 3600)}h${String(Math.floor((s % 3600) / 60)).padStart(2, '0')}m`;
  if (s >= 60) return `${Math.floor(s / 60)}m${String(s % 60).padStart(2, '0')}s`;
  return `${s}s`;
}

/** What one strategy of an experiment has done so far, for the estimate of what remains. */
export interface ArmProgress {
  /** Its runs in all (one per seed), and those finished. */
  readonly runs: number;
  readonly runsDone: number;
  /** Evaluations and wall seconds of its finished runs and of its run in progress, if any. */
  readonly evaluations: number;
  readonly seconds: number;
  /** Evaluations spent by its run in progress (0 when none is). */
  readonly evaluationsInProgress: number;
}

/**
 * Seconds an experiment still needs, from each strategy's own measured cost: its wall seconds
 * per evaluation, times the evaluations it has still to spend, which are its mean evaluations
 * per finished run (a solved run stops early) for every run not finished, less those its run in
 * progress has spent. A strategy with no finished run counts each run at the evaluation limit;
 * one not measured at all is costed at the mean rate of those that are. Null before any
 * evaluation is measured. One rate for all misleads: a solved `paper` run stops after a median
 * of 22 evaluations where `es` and the CMA-ES variants spend the whole limit of 100
 * (docs/optimisers.md, "Which optimiser?"), and an estimate from the runs' count said "about 55 s left" when 4 min 21 s
 * were left.
 */
export function estimateRemainingSeconds(arms: readonly ArmProgress[], maxEvaluations: number): number | null {
  const measured = arms.filter((a) => a.evaluations > 0);
  if (!measured.length) return null;
  const meanRate = measured.reduce((sum, a) => sum + a.seconds, 0) / measured.reduce((sum, a) => sum + a.evaluations, 0);
  let remaining = 0;
  for (const arm of arms) {
    const rate = arm.evaluations > 0 ? arm.seconds / arm.evaluations : meanRate;
    const finishedEvaluations = arm.evaluations - arm.evaluationsInProgress;
    const perRun = arm.runsDone > 0 ? Math.min(maxEvaluations, finishedEvaluations / arm.runsDone) : maxEvaluations;
    const evaluationsLeft = Math.max(0, (arm.runs - arm.runsDone) * perRun - arm.evaluationsInProgress);
    remaining += evaluationsLeft * rate;
  }
  return remaining;
}

export interface ExperimentProgress {
  /** Runs finished so far, and in all. */
  readonly runsDone: number;
  readonly runs: number;
  readonly seed: number;
  /** Generations done in the run in progress, and its limit. */
  readonly generation: number;
  readonly maxGenerations: number;
  readonly elapsedSeconds: number;
  /** Seconds still needed (estimateRemainingSeconds), or null when nothing is measured yet. */
  readonly remainingSeconds: number | null;
  /** Workers serving (the local pool's threads, or those connected to the queue), or null before they are known. */
  readonly workers?: number | null;
  /** Evaluations per second lately (EvaluationRate), or null before any. */
  readonly evaluationsPerSecond?: number | null;
  /** Runs simulated at once (1 when absent): then the line counts the runs done, not "run k of n". */
  readonly concurrentRuns?: number;
}

/** Evaluations per second as `12.3` below 100, whole above. */
const perSecond = (v: number) => (v < 100 ? v.toFixed(1) : String(Math.round(v)));

/**
 * The line: run k of n (its seed), the generation, the workers and evaluations per second,
 * elapsed time and the estimate of what remains; with no worker connected it says it waits.
 */
export function formatExperimentProgress(p: ExperimentProgress): string {
  const workers =
    p.workers === 0
      ? 'waiting for workers (0 connected), '
      : p.workers === undefined || p.workers === null
        ? ''
        : `${p.workers} worker${p.workers === 1 ? '' : 's'}, `;
  const speed =
    p.evaluationsPerSecond === undefined || p.evaluationsPerSecond === null ? '' : `${perSecond(p.evaluationsPerSecond)} evaluations/s, `;
  // Several runs at once: "run 1 of 3 (seed 3)" would name the third run the first.
  const run =
    (p.concurrentRuns ?? 1) > 1
      ? `${p.runsDone} of ${p.runs} runs done, seed ${p.seed} at generation ${p.generation}/${p.maxGenerations}, `
      : `run ${Math.min(p.runsDone + 1, p.runs)} of ${p.runs} (seed ${p.seed}), generation ${p.generation}/${p.maxGenerations}, `;
  return (
    `${run}${workers}${speed}` +
    `${formatDuration(p.elapsedSeconds)} elapsed${p.remainingSeconds === null ? '' : `, about ${formatDuration(p.remainingSeconds)} left`}`
  );
}

/**
 * Evaluations per second over the last `windowSeconds` (or since `start`, when that is more
 * recent): what the workers deliver now, so a worker lost or joined shows within the window.
 * Times are seconds on one clock the caller keeps (the experiment's: seconds since it began).
 */
export class EvaluationRate {
  private readonly events: { readonly at: number; readonly count: number }[] = [];

  constructor(
    private readonly windowSeconds = 30,
    private readonly start = 0,
  ) {}

  /** `count` evaluations finished at time `at` (s). */
  add(count: number, at: number): void {
    this.events.push({ at, count });
    while (this.events.length && this.events[0]!.at <= at - this.windowSeconds) this.events.shift();
  }

  /** Evaluations per second up to `now` (s), or null before any finished. */
  perSecond(now: number): number | null {
    const span = Math.min(this.windowSeconds, now - this.start);
    if (!this.events.length || span <= 0) return null;
    return this.events.reduce((sum, e) => sum + (e.at > now - this.windowSeconds ? e.count : 0), 0) / span;
  }
}
/** Writes progress lines over each other on a terminal; does nothing when `enabled` is false. */
export class ProgressLine {
  private shown = false;

  constructor(
    private readonly enabled: boolean,
    private readonly stream: NodeJS.WriteStream = process.stderr,
  ) {}

  show(text: string): void {
    if (!this.enabled) return;
    const width = this.stream.columns ? this.stream.columns - 1 : text.length;
    this.stream.write(`\r\x1b[2K${text.slice(0, width)}`);
    this.shown = true;
  }

  /** Clears the line (before normal output is printed, and at the end). */
  clear(): void {
    if (!this.enabled || !this.shown) return;
    this.stream.write('\r\x1b[2K');
    this.shown = false;
  }
}
