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

export interface ExperimentProgress {
  /** Runs finished so far, and in all. */
  readonly runsDone: number;
  readonly runs: number;
  readonly seed: number;
  /** Generations done in the run in progress, and its limit. */
  readonly generation: number;
  readonly maxGenerations: number;
  readonly elapsedSeconds: number;
}

/**
 * The line: run k of n (its seed), the generation, elapsed time and an estimate of what
 * remains. The estimate counts the run in progress as the fraction of its generation limit
 * done (a run that ends early, solved, makes it pessimistic, never optimistic); none before
 * any work is done.
 */
export function formatExperimentProgress(p: ExperimentProgress): string {
  const done = p.runsDone + Math.min(1, p.generation / p.maxGenerations);
  const remaining = done > 0 ? (p.elapsedSeconds / done) * (p.runs - done) : null;
  return (
    `run ${Math.min(p.runsDone + 1, p.runs)} of ${p.runs} (seed ${p.seed}), generation ${p.generation}/${p.maxGenerations}, ` +
    `${formatDuration(p.elapsedSeconds)} elapsed${remaining === null ? '' : `, about ${formatDuration(remaining)} left at most`}`
  );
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
