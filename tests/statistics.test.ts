import { describe, expect, it } from 'vitest';
import { ecdfSvg, linearTicks, logTicks } from '../src/cli/ecdfPlot';
import { Rng } from '../src/core/search';
import type { RunOutcome } from '../src/core/run';
import {
  DEFAULT_BOOTSTRAP,
  MIN_BOOTSTRAP_SAMPLE,
  betaQuantile,
  bootstrapInterval,
  clopperPearson,
  ecdf,
  logGamma,
  median,
  quantileOfSorted,
  regularizedIncompleteBeta,
  summarizeGenerations,
  summarizeOutcomes,
} from '../src/core/run';

describe('median, quantiles and the percentile bootstrap', () => {
  it('computes medians and interpolated quantiles', () => {
    expect(median([5, 1, 3])).toBe(3);
    expect(median([4, 1, 3, 2])).toBe(2.5);
    expect(quantileOfSorted([10, 20, 30, 40, 50], 0.25)).toBe(20);
    expect(quantileOfSorted([10, 20], 0.75)).toBe(17.5);
    expect(() => median([])).toThrow(/no values/);
  });

  it('is deterministic for its seed and gives [c, c] for a constant sample', () => {
    const rng = new Rng(1);
    const sample = Array.from({ length: 30 }, () => rng.uniform(0, 100));
    expect(bootstrapInterval(sample, median)).toEqual(bootstrapInterval(sample, median));
    // Another seed draws other resamples: the interval moves a little.
    expect(bootstrapInterval(sample, median, { ...DEFAULT_BOOTSTRAP, seed: 2 })).not.toEqual(bootstrapInterval(sample, median));
    expect(bootstrapInterval([6, 6, 6, 6], median)).toEqual({ low: 6, high: 6 });
  });

  it('covers the known median of a known sample, with the width the theory gives', () => {
    // 1..101: the sample median is 51, and the interval is near symmetric around it.
    const uniform = Array.from({ length: 101 }, (_, i) => i + 1);
    const u = bootstrapInterval(uniform, median);
    expect(u.low).toBeLessThan(51);
    expect(u.high).toBeGreaterThan(51);
    expect(Math.abs(51 - u.low - (u.high - 51))).toBeLessThan(6);
    // 401 standard normal deviates: the median's standard error is √(π/2)/√401 ≈ 0.063, so a
    // 95 % interval is about 0.25 wide and covers the population median 0.
    const rng = new Rng(8);
    const normal = Array.from({ length: 401 }, () => rng.gaussian());
    const n = bootstrapInterval(normal, median);
    expect(n.low).toBeLessThan(0);
    expect(n.high).toBeGreaterThan(0);
    expect(n.high - n.low).toBeGreaterThan(0.15);
    expect(n.high - n.low).toBeLessThan(0.35);
  });

  it("bounds a maximum from below only: the upper end is the sample's maximum", () => {
    const sample = [10, 40, 20, 90, 30];
    const interval = bootstrapInterval(sample, (s) => Math.max(...s));
    expect(interval.high).toBe(90);
    expect(interval.low).toBeLessThan(90);
  });
});

describe('the exact (Clopper-Pearson) interval of a success rate', () => {
  it('computes ln Γ and the regularised incomplete beta function against closed forms', () => {
    expect(logGamma(5)).toBeCloseTo(Math.log(24), 12);
    expect(logGamma(0.5)).toBeCloseTo(0.5 * Math.log(Math.PI), 12);
    expect(logGamma(101)).toBeCloseTo(363.73937555556347, 9);
    // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 − (1 − x)^b; I_0.5(2, 3) = 11/16 (binomial sum);
    // I_x(1/2, 1/2) = (2/π) asin √x, the arcsine distribution.
    expect(regularizedIncompleteBeta(0.37, 1, 1)).toBeCloseTo(0.37, 14);
    expect(regularizedIncompleteBeta(0.8, 4, 1)).toBeCloseTo(0.8 ** 4, 14);
    expect(regularizedIncompleteBeta(0.2, 1, 7)).toBeCloseTo(1 - 0.8 ** 7, 14);
    expect(regularizedIncompleteBeta(0.5, 2, 3)).toBeCloseTo(11 / 16, 14);
    for (const x of [0.001, 0.3, 0.5, 0.9, 0.999])
      expect(regularizedIncompleteBeta(x, 0.5, 0.5)).toBeCloseTo((2 / Math.PI) * Math.asin(Math.sqrt(x)), 12);
    // Large parameters, both sides of the switch at (a + 1)/(a + b + 2): the symmetry I_x(a, b) = 1 − I_{1−x}(b, a).
    expect(regularizedIncompleteBeta(0.3, 200, 400) + regularizedIncompleteBeta(0.7, 400, 200)).toBeCloseTo(1, 12);
    expect(regularizedIncompleteBeta(0, 2, 2)).toBe(0);
    expect(regularizedIncompleteBeta(1, 2, 2)).toBe(1);
  });

  it('inverts it: the Beta quantile by bisection', () => {
    // Beta(a, 1) has quantile p^(1/a); Beta(2, 2)'s median is 1/2.
    expect(betaQuantile(0.025, 3, 1)).toBeCloseTo(0.025 ** (1 / 3), 10);
    expect(betaQuantile(0.5, 2, 2)).toBeCloseTo(0.5, 10);
    for (const p of [0.01, 0.3, 0.9]) expect(regularizedIncompleteBeta(betaQuantile(p, 4.5, 11), 4.5, 11)).toBeCloseTo(p, 10);
  });

  it('gives the published exact intervals, and does not collapse on 3 of 3', () => {
    const percent = (i: { low: number; high: number }) => [Number((100 * i.low).toFixed(1)), Number((100 * i.high).toFixed(1))];
    // Clopper and Pearson (1934) / the standard tables: 0/10, 5/10, 1/20, 4/20, 50/100 at 95 %.
    expect(percent(clopperPearson(0, 10))).toEqual([0, 30.8]);
    expect(percent(clopperPearson(5, 10))).toEqual([18.7, 81.3]);
    expect(percent(clopperPearson(1, 20))).toEqual([0.1, 24.9]);
    expect(percent(clopperPearson(4, 20))).toEqual([5.7, 43.7]);
    expect(percent(clopperPearson(50, 100))).toEqual([39.8, 60.2]);
    // k = n: the lower end solves p^n = 0.025, so 3 of 3 gives about [29 %, 100 %], not [100 %, 100 %].
    expect(clopperPearson(3, 3).low).toBeCloseTo(0.025 ** (1 / 3), 10);
    expect(clopperPearson(3, 3).high).toBe(1);
    expect(percent(clopperPearson(3, 3))).toEqual([29.2, 100]);
    // A 99 % interval is wider.
    expect(clopperPearson(5, 10, 0.99).low).toBeLessThan(clopperPearson(5, 10).low);
    expect(() => clopperPearson(4, 3)).toThrow(/successes/);
  });
});

describe('the ECDF and the experiment summary', () => {
  it('gives the fraction of all runs solved by each number of evaluations, unsolved runs censored', () => {
    expect(ecdf([30, null, 10, 10, 50])).toEqual([
      { evaluations: 10, fraction: 0.4 },
      { evaluations: 30, fraction: 0.6 },
      { evaluations: 50, fraction: 0.8 },
    ]);
    expect(ecdf([null, null])).toEqual([]);
  });

  it('summarises runs: success rate, medians and maxima over the runs that got there', () => {
    const run = (seed: number, all: number | null, first: number | null): RunOutcome => ({
      seed,
      solved: all !== null,
      evaluationsToAllStanding: all,
      evaluationsToFirstStander: first,
      evaluations: all ?? 500,
      generations: 1,
      standingAtEnd: 0,
    });
    const s = summarizeOutcomes([run(1, 100, 20), run(2, null, 60), run(3, 300, 10), run(4, 200, 30), run(5, null, null)]);
    expect(s.runs).toBe(5);
    expect(s.successRate.value).toBeCloseTo(0.6, 12);
    expect(s.successRate.interval).toEqual(clopperPearson(3, 5));
    expect(s.allStanding.reached).toBe(3);
    expect(s.allStanding.median!.value).toBe(200);
    expect(s.allStanding.max!.value).toBe(300);
    expect(s.firstStander.reached).toBe(4);
    expect(s.firstStander.median!.value).toBe(25);
    expect(s.allStanding.ecdf.at(-1)).toEqual({ evaluations: 300, fraction: 0.6 });
    expect(summarizeOutcomes([run(1, null, null)]).allStanding.median).toBeNull();
    // 3 runs reached all standing, 4 a first stander: too few for a bootstrap interval to mean much.
    expect(MIN_BOOTSTRAP_SAMPLE).toBe(5);
    expect([s.allStanding.median!.n, s.allStanding.median!.fewValues, s.allStanding.max!.fewValues]).toEqual([3, true, true]);
    expect(s.firstStander.median!.fewValues).toBe(true);
    const many = summarizeOutcomes([1, 2, 3, 4, 5].map((k) => run(k, 100 * k, 10 * k)));
    expect([many.allStanding.median!.n, many.allStanding.median!.fewValues]).toEqual([5, false]);
    // 5 of 5 solved: the exact interval is [2.5 %^(1/5), 1], about [48 %, 100 %], where a bootstrap gave [100 %, 100 %].
    expect(many.successRate.interval.low).toBeCloseTo(0.025 ** (1 / 5), 10);
  });
});

/** A minimal well-formedness check: every tag closes in order, attributes are quoted, no stray `<` or `&`. */
function expectWellFormedXml(text: string): Map<string, number> {
  const counts = new Map<string, number>();
  const open: string[] = [];
  const tag = /<(\/?)([A-Za-z][\w:-]*)((?:\s+[\w:-]+="[^"<]*")*)\s*(\/?)>/g;
  let last = 0;
  for (let m = tag.exec(text); m; m = tag.exec(text)) {
    const between = text.slice(last, m.index);
    expect(between).not.toMatch(/[<>]/);
    expect(between).not.toMatch(/&(?!amp;|lt;|gt;|quot;)/);
    last = tag.lastIndex;
    const [, closing, name, , selfClosing] = m;
    if (closing) expect(open.pop()).toBe(name);
    else {
      counts.set(name!, (counts.get(name!) ?? 0) + 1);
      if (!selfClosing) open.push(name!);
    }
  }
  expect(text.slice(last).trim()).toBe('');
  expect(open).toEqual([]);
  return counts;
}

describe('generations to all standing', () => {
  const outcome = (seed: number, generations: number, solved: boolean): RunOutcome => ({
    seed,
    solved,
    evaluationsToAllStanding: solved ? generations * 9 : null,
    evaluationsToFirstStander: null,
    evaluations: generations * 9,
    generations,
    standingAtEnd: solved ? 10 : 3,
  });

  it('counts the solved runs within the limit and gives the median, 95th percentile, maximum and histogram of the solved only', () => {
    const outcomes = [
      outcome(1, 4, true),
      outcome(2, 12, true),
      outcome(3, 5, true),
      outcome(4, 56, true),
      outcome(5, 55, false),
      outcome(6, 1, true),
    ];
    const g = summarizeGenerations(outcomes, 50, 5);
    expect([g.runs, g.solved, g.solvedWithinLimit, g.limit]).toEqual([6, 5, 4, 50]);
    // Solved: 1, 4, 5, 12, 56.
    expect(g.median).toBe(5);
    expect(g.p95).toBeCloseTo(12 + 0.8 * (56 - 12), 12);
    expect(g.max).toBe(56);
    // Bins 1-5, 6-10, 11-15, ..., 56-60.
    expect(g.histogram).toEqual([3, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1]);
  });

  it('says nothing rather than zero when no run was solved', () => {
    const g = summarizeGenerations([outcome(1, 50, false)], 50);
    expect([g.solved, g.median, g.p95, g.max, g.histogram.length]).toEqual([0, null, null, null, 0]);
  });
});

describe('the ECDF plot', () => {
  const series = [
    { label: 'paper', points: ecdf([120, 80, null, 300]) },
    { label: 'random search', points: ecdf([null, null, null, null]) },
    { label: 'CMA-ES <full> & co', points: ecdf([50, 60, 70, 400]) },
  ];

  it.each(['linear', 'log'] as const)('is well-formed SVG with one step line and one legend entry per strategy (%s x axis)', (scale) => {
    const svg = ecdfSvg(series, { limit: 500, scale, title: 'Evaluations to all standing', xLabel: 'physics evaluations' });
    expect(svg.startsWith('<svg xmlns="http://www.w3.org/2000/svg"')).toBe(true);
    const counts = expectWellFormedXml(svg);
    expect(counts.get('polyline')).toBe(3);
    for (const label of ['paper', 'random search', 'CMA-ES &lt;full&gt; &amp; co']) expect(svg).toContain(`>${label}</text>`);
    // Each line ends at the limit at its success rate: 3/4, 0 and 1 of the height.
    const ends = [...svg.matchAll(/<polyline [^>]*points="([^"]*)"/g)].map((m) => m[1]!.split(' ').at(-1)!.split(',').map(Number));
    const [top, bottom] = [40, 440 - 56];
    expect(ends.map(([, y]) => (bottom - y!) / (bottom - top))).toEqual([expect.closeTo(0.75, 2), 0, expect.closeTo(1, 2)]);
    expect(new Set(ends.map(([x]) => x)).size).toBe(1);
  });

  it('has round ticks', () => {
    expect(linearTicks(500)).toEqual([0, 100, 200, 300, 400, 500]);
    expect(linearTicks(50)).toEqual([0, 10, 20, 30, 40, 50]);
    expect(logTicks(500)).toEqual([1, 10, 100]);
  });
});
