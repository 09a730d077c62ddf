/**
 * The statistics of a many-seed experiment (`npm run experiment`): success rates with exact
 * (Clopper-Pearson) confidence intervals, medians and maxima with percentile-bootstrap intervals
 * (flagged when too few runs make them), and the empirical cumulative distribution (ECDF) of
 * the evaluations to a target, the standard way black-box optimisers are compared (COCO/BBOB:
 * the fraction of runs solved against evaluations). Pure and deterministic: the bootstrap draws
 * from the project's seeded generator.
 */
import { Rng } from '../search';

/** A confidence interval [low, high]. */
export interface Interval {
  readonly low: number;
  readonly high: number;
}

export interface BootstrapOptions {
  /** Resamples drawn (with replacement, each the size of the sample). */
  readonly resamples: number;
  /** Coverage of the interval, e.g. 0.95. */
  readonly level: number;
  /** Seed of the generator the resamples are drawn from (a fixed one: the same data give the same interval). */
  readonly seed: number;
}

export const DEFAULT_BOOTSTRAP: BootstrapOptions = { resamples: 2000, level: 0.95, seed: 95 };

/** The q-quantile (0 ≤ q ≤ 1) of sorted values by linear interpolation between order statistics (Hyndman and Fan's type 7). */
export function quantileOfSorted(sorted: readonly number[], q: number): number {
  if (!sorted.length) throw new Error('quantileOfSorted: no values');
  const position = q * (sorted.length - 1);
  const below = Math.floor(position);
  const above = Math.min(sorted.length - 1, below + 1);
  return sorted[below]! + (position - below) * (sorted[above]! - sorted[below]!);
}

/** The median (the mean of the two middle values of an even count). */
export function median(values: readonly number[]): number {
  return quantileOfSorted(
    [...values].sort((a, b) => a - b),
    0.5,
  );
}

/**
 * The percentile bootstrap interval of `statistic` over `values` (Efron and Tibshirani, An
 * Introduction to the Bootstrap, section 13.3): the statistic of many resamples drawn with
 * replacement, and the (1 − level)/2 and (1 + level)/2 quantiles of those. For a maximum the
 * upper end is always the sample's own maximum (no resample exceeds it): the interval bounds it
 * from below only.
 */
export function bootstrapInterval(
  values: readonly number[],
  statistic: (sample: readonly number[]) => number,
  options: BootstrapOptions = DEFAULT_BOOTSTRAP,
): Interval {
  if (!values.length) throw new Error('bootstrapInterval: no values');
  const rng = new Rng(options.seed);
  const sample = new Array<number>(values.length);
  const statistics: number[] = [];
  for (let b = 0; b < options.resamples; b++) {
    for (let i = 0; i < values.length; i++) sample[i] = values[rng.int(values.length)]!;
    statistics.push(statistic(sample));
  }
  statistics.sort((a, b) => a - b);
  return { low: quantileOfSorted(statistics, (1 - options.level) / 2), high: quantileOfSorted(statistics, (1 + options.level) / 2) };
}

/** ln Γ(x) for x > 0: Lanczos' approximation (g = 7, 9 terms; relative error below 1e-13), reflected below 1/2. */
export function logGamma(x: number): number {
  if (x < 0.5) return Math.log(Math.PI / Math.abs(Math.sin(Math.PI * x))) - logGamma(1 - x);
  const c = [
    0.99999999999980993, 676.5203681218851, -1259.1392167224028, 771.32342877765313, -176.61502916214059, 12.507343278686905,
    -0.13857109526572012, 9.9843695780195716e-6, 1.5056327351493116e-7,
  ];
  const z = x - 1;
  let sum = c[0]!;
  for (let i = 1; i < c.length; i++) sum += c[i]! / (z + i);
  const t = z + 7.5;
  return 0.5 * Math.log(2 * Math.PI) + (z + 0.5) * Math.log(t) - t + Math.log(sum);
}

/**
 * The continued fraction of the incomplete beta function (Abramowitz and Stegun 26.5.8),
 * evaluated by the modified Lentz method; it converges fast for x < (a + 1)/(a + b + 2).
 */
function betaContinuedFraction(a: number, b: number, x: number): number {
  const tiny = 1e-300;
  let c = 1;
  let d = 1 - ((a + b) * x) / (a + 1);
  if (Math.abs(d) < tiny) d = tiny;
  d = 1 / d;
  let h = d;
  for (let m = 1; m <= 10000; m++) {
    // The even step d_{2m} = m (b − m) x / ((a + 2m − 1)(a + 2m)), then the odd step d_{2m+1}.
    const even = (m * (b - m) * x) / ((a + 2 * m - 1) * (a + 2 * m));
    d = 1 + even * d;
    c = 1 + even / c;
    d = 1 / (Math.abs(d) < tiny ? tiny : d);
    c = Math.abs(c) < tiny ? tiny : c;
    h *= d * c;
    const odd = (-(a + m) * (a + b + m) * x) / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1 + odd * d;
    c = 1 + odd / c;
    d = 1 / (Math.abs(d) < tiny ? tiny : d);
    c = Math.abs(c) < tiny ? tiny : c;
    const step = d * c;
    h *= step;
    if (Math.abs(step - 1) < 1e-15) break;
  }
  return h;
}

/**
 * The regularised incomplete beta function I_x(a, b) = B(x; a, b) / B(a, b) (a, b > 0,
 * 0 ≤ x ≤ 1): the distribution function of a Beta(a, b) variable. Uses the continued fraction
 * directly below x = (a + 1)/(a + b + 2) and through I_x(a, b) = 1 − I_{1−x}(b, a) above it.
 */
export function regularizedIncompleteBeta(x: number, a: number, b: number): number {
  if (!(a > 0 && b > 0)) throw new Error(`regularizedIncompleteBeta: a and b must be positive, got ${a}, ${b}`);
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const front = Math.exp(logGamma(a + b) - logGamma(a) - logGamma(b) + a * Math.log(x) + b * Math.log(1 - x));
  if (x < (a + 1) / (a + b + 2)) return (front * betaContinuedFraction(a, b, x)) / a;
  return 1 - (front * betaContinuedFraction(b, a, 1 - x)) / b;
}

/**
 * The p-quantile of Beta(a, b): the x with I_x(a, b) = p, found by bisection (I_x is increasing
 * in x), to 1e-12.
 */
export function betaQuantile(p: number, a: number, b: number): number {
  if (p <= 0) return 0;
  if (p >= 1) return 1;
  let low = 0;
  let high = 1;
  while (high - low > 1e-12) {
    const mid = (low + high) / 2;
    if (regularizedIncompleteBeta(mid, a, b) < p) low = mid;
    else high = mid;
  }
  return (low + high) / 2;
}

/**
 * The exact (Clopper-Pearson) confidence interval of a binomial proportion, `successes` of
 * `trials`: the proportions p for which the observed count is not in either tail of probability
 * (1 − level)/2, i.e. [Beta quantile (1 − level)/2 of (k, n − k + 1), quantile (1 + level)/2 of
 * (k + 1, n − k)], with 0 for k = 0 and 1 for k = n. It never covers less than `level` (it is
 * conservative), and it does not collapse on a small sample: 3 of 3 gives [29 %, 100 %].
 */
export function clopperPearson(successes: number, trials: number, level = 0.95): Interval {
  if (!Number.isInteger(successes) || !Number.isInteger(trials) || trials < 1 || successes < 0 || successes > trials) {
    throw new Error(`clopperPearson: expected 0 ≤ successes ≤ trials, trials ≥ 1, got ${successes} of ${trials}`);
  }
  const tail = (1 - level) / 2;
  return {
    low: successes === 0 ? 0 : betaQuantile(tail, successes, trials - successes + 1),
    high: successes === trials ? 1 : betaQuantile(1 - tail, successes + 1, trials - successes),
  };
}

/**
 * Below this many values a percentile-bootstrap interval is reported with a warning: resampling
 * a handful of values can only recombine them, so the interval comes out too narrow (on 3 equal
 * values it is a point) and says little about the population.
 */
export const MIN_BOOTSTRAP_SAMPLE = 5;

/** A value with its confidence interval. */
export interface Estimate {
  readonly value: number;
  readonly interval: Interval;
}

/** A statistic of a sample with its bootstrap interval, the sample's size, and whether that is too small for the interval to mean much. */
export interface SampleEstimate extends Estimate {
  readonly n: number;
  /** n < MIN_BOOTSTRAP_SAMPLE: the interval is shown with a warning. */
  readonly fewValues: boolean;
}

function estimate(values: readonly number[], statistic: (sample: readonly number[]) => number, options: BootstrapOptions): SampleEstimate {
  return {
    value: statistic(values),
    interval: bootstrapInterval(values, statistic, options),
    n: values.length,
    fewValues: values.length < MIN_BOOTSTRAP_SAMPLE,
  };
}

/** One step of an ECDF: `fraction` of all runs had reached the target after `evaluations`. */
export interface EcdfPoint {
  readonly evaluations: number;
  readonly fraction: number;
}

/**
 * The ECDF of evaluations to a target over runs, one point per distinct number of evaluations
 * at which runs reached it. `null` is a run that never did: it counts in the total but never as
 * solved (censored at the evaluation limit), so the last fraction is the success rate.
 */
export function ecdf(evaluationsToTarget: readonly (number | null)[]): EcdfPoint[] {
  const reached = evaluationsToTarget.filter((e): e is number => e !== null).sort((a, b) => a - b);
  const points: EcdfPoint[] = [];
  reached.forEach((e, k) => {
    const fraction = (k + 1) / evaluationsToTarget.length;
    if (points.length && points[points.length - 1]!.evaluations === e) points[points.length - 1] = { evaluations: e, fraction };
    else points.push({ evaluations: e, fraction });
  });
  return points;
}

/** What one run of an experiment contributes: whether and when it reached all standing and its first stander. */
export interface RunOutcome {
  readonly seed: number;
  readonly solved: boolean;
  /** Evaluations to all standing (equal to the evaluations spent), or null if not solved within the limit. */
  readonly evaluationsToAllStanding: number | null;
  /** Evaluations to the first standing skeleton, or null if none stood. */
  readonly evaluationsToFirstStander: number | null;
  readonly evaluations: number;
  readonly generations: number;
  readonly standingAtEnd: number;
}

/** Median and maximum of the runs that reached a target, with intervals, or nulls if none did. */
export interface TargetSummary {
  /** Runs that reached the target. */
  readonly reached: number;
  readonly median: SampleEstimate | null;
  readonly max: SampleEstimate | null;
  readonly ecdf: EcdfPoint[];
}

/** The summary of one strategy's runs. */
export interface ExperimentSummary {
  readonly runs: number;
  /** Fraction of runs that reached all standing, with its exact (Clopper-Pearson) interval at the bootstrap's level. */
  readonly successRate: Estimate;
  readonly allStanding: TargetSummary;
  readonly firstStander: TargetSummary;
}

function targetSummary(values: readonly (number | null)[], options: BootstrapOptions): TargetSummary {
  const reached = values.filter((e): e is number => e !== null);
  const max = (sample: readonly number[]) => Math.max(...sample);
  return {
    reached: reached.length,
    median: reached.length ? estimate(reached, median, options) : null,
    max: reached.length ? estimate(reached, max, options) : null,
    ecdf: ecdf(values),
  };
}

/**
 * Success rate with its exact Clopper-Pearson interval, and the median and maximum evaluations to
 * all standing and to the first stander over the runs that got there (an unsolved run counts in
 * the success rate only; in the ECDF it is censored at the limit), each with a percentile-
 * bootstrap interval over those runs, flagged when fewer than MIN_BOOTSTRAP_SAMPLE runs got there.
 */
export function summarizeOutcomes(outcomes: readonly RunOutcome[], options: BootstrapOptions = DEFAULT_BOOTSTRAP): ExperimentSummary {
  if (!outcomes.length) throw new Error('summarizeOutcomes: no runs');
  const solved = outcomes.filter((o) => o.solved).length;
  return {
    runs: outcomes.length,
    successRate: { value: solved / outcomes.length, interval: clopperPearson(solved, outcomes.length, options.level) },
    allStanding: targetSummary(
      outcomes.map((o) => o.evaluationsToAllStanding),
      options,
    ),
    firstStander: targetSummary(
      outcomes.map((o) => o.evaluationsToFirstStander),
      options,
    ),
  };
}

/** How many generations the solved runs took: the figures the paper's claim is checked against ("all successful in less than 50 iterations"). */
export interface GenerationSummary {
  readonly runs: number;
  readonly solved: number;
  /** Solved within `limit` generations (the paper's 50). */
  readonly solvedWithinLimit: number;
  readonly limit: number;
  /** Over the solved runs (null if none): median, 95th percentile (type 7) and maximum generations to all standing. */
  readonly median: number | null;
  readonly p95: number | null;
  readonly max: number | null;
  /** Solved runs per bin of `binWidth` generations: bin k counts the runs solved at generations k·w + 1 to (k + 1)·w. */
  readonly binWidth: number;
  readonly histogram: readonly number[];
}

/** The distribution of generations to all standing over the solved runs, and how many got there within `limit`. */
export function summarizeGenerations(outcomes: readonly RunOutcome[], limit: number, binWidth = 5): GenerationSummary {
  const generations = outcomes
    .filter((o) => o.solved)
    .map((o) => o.generations)
    .sort((a, b) => a - b);
  const histogram: number[] = [];
  for (const g of generations) {
    const bin = Math.floor((g - 1) / binWidth);
    while (histogram.length <= bin) histogram.push(0);
    histogram[bin]!++;
  }
  const some = generations.length > 0;
  return {
    runs: outcomes.length,
    solved: generations.length,
    solvedWithinLimit: generations.filter((g) => g <= limit).length,
    limit,
    median: some ? quantileOfSorted(generations, 0.5) : null,
    p95: some ? quantileOfSorted(generations, 0.95) : null,
    max: some ? generations[generations.length - 1]! : null,
    binWidth,
    histogram,
  };
}
