/**
 * Saved runs of every strategy: the run file carries the strategy's state under
 * `checkpoint.strategy`, discriminated by `kind`; a resumed run equals the uninterrupted one; old
 * files (paper and random states without `kind`, no σ per generation, no evaluations to the first
 * stander) still load and resume; a malformed state is refused with a message naming the field.
 * The loop's bookkeeping is tested against a stand-in for physics (tests/targetEvaluator.ts).
 */
import { describe, expect, it } from 'vitest';
import type { RunResult, RunSettings } from '../src/core/run';
import { DEFAULT_SETTINGS, RunFileError, parseRunFile, runEvolution } from '../src/core/run';
import { STRATEGY_NAMES } from '../src/core/search';
import { DEFAULT_BURST, genomeLength } from '../src/core/body';
import { editRunFile } from './malformedRunFiles';
import { TargetEvaluator } from './targetEvaluator';

const settingsOf = (strategy: RunSettings['strategy'], maxGenerations: number): RunSettings => ({
  ...DEFAULT_SETTINGS,
  seed: 6,
  populationSize: 4,
  strategy,
  maxGenerations,
});
const plain = (r: RunResult) => JSON.parse(JSON.stringify({ ...r, settings: null }));

describe('saved runs of every strategy', () => {
  it.each(STRATEGY_NAMES)(
    '%s: the state is saved with its kind, and a run resumed from its file equals the uninterrupted run',
    async (strategy) => {
      const full = await runEvolution(settingsOf(strategy, 5), new TargetEvaluator());
      const part = await runEvolution(settingsOf(strategy, 2), new TargetEvaluator());
      const saved = parseRunFile(JSON.stringify(part));
      expect(saved.checkpoint.strategy.kind).toBe(strategy);
      expect(saved).toEqual(JSON.parse(JSON.stringify(part)));
      const resumed = await runEvolution({ ...saved.settings, maxGenerations: 5 }, new TargetEvaluator(), { resume: saved });
      expect(plain(resumed)).toEqual(plain(full));
    },
  );

  it('a file saved before the other strategies (no kind, no σ per generation, no evaluations to the first stander) loads and resumes as the paper', async () => {
    for (const strategy of ['paper', 'random'] as const) {
      const full = await runEvolution(settingsOf(strategy, 5), new TargetEvaluator());
      const part = await runEvolution(settingsOf(strategy, 2), new TargetEvaluator());
      const old = editRunFile((o) => {
        delete o.checkpoint.strategy.kind;
        delete o.firstStandingEvaluations;
        for (const row of o.history) delete row.sigma;
      })(JSON.stringify(part));
      const saved = parseRunFile(old);
      expect(saved.checkpoint.strategy.kind).toBe(strategy);
      expect(saved.firstStandingEvaluations).toBeNull();
      const resumed = await runEvolution({ ...saved.settings, maxGenerations: 5 }, new TargetEvaluator(), { resume: saved });
      expect(resumed.history.slice(2)).toEqual(full.history.slice(2));
      expect(resumed.genomes).toEqual(full.genomes);
      expect(resumed.checkpoint).toEqual(full.checkpoint);
    }
  });

  const malformed: { strategy: RunSettings['strategy']; name: string; edit: (o: Record<string, any>) => void; message: RegExp }[] = [
    {
      strategy: 'cmaes',
      name: 'a state without kind',
      edit: (o) => delete o.checkpoint.strategy.kind,
      message: /checkpoint\.strategy\.kind: missing \(required for strategy cmaes\)/,
    },
    {
      strategy: 'paper',
      name: 'a kind that is not the strategy',
      edit: (o) => (o.checkpoint.strategy.kind = 'cmaes'),
      message: /checkpoint\.strategy\.kind: "cmaes" differs from settings\.strategy "paper"/,
    },
    {
      strategy: 'es',
      name: 'σ of 0',
      edit: (o) => (o.checkpoint.strategy.sigma = 0),
      message: /checkpoint\.strategy\.sigma: expected a number above 0/,
    },
    {
      strategy: 'es',
      name: 'a short mean',
      edit: (o) => o.checkpoint.strategy.mean.pop(),
      message: new RegExp(`checkpoint\\.strategy\\.mean: expected ${genomeLength(DEFAULT_BURST)} entries`),
    },
    {
      strategy: 'cmaes',
      name: 'a missing sample',
      edit: (o) => o.checkpoint.strategy.samples.pop(),
      message: /checkpoint\.strategy\.samples: expected 4 entries/,
    },
    {
      strategy: 'cmaes',
      name: 'text in the path',
      edit: (o) => (o.checkpoint.strategy.pathC[7] = 'x'),
      message: /checkpoint\.strategy\.pathC\[7\]: expected a finite number/,
    },
    {
      strategy: 'cmaes',
      name: 'an asymmetric covariance',
      edit: (o) => (o.checkpoint.strategy.covariance[2][5] += 1e-3),
      message: /checkpoint\.strategy\.covariance\[2\]\[5\]: differs from \[5\]\[2\]/,
    },
    {
      strategy: 'cmaes',
      name: 'a covariance that is not positive definite',
      edit: (o) => (o.checkpoint.strategy.covariance[3][3] = -1),
      message: /checkpoint\.strategy\.covariance: not positive definite/,
    },
    {
      strategy: 'sep-cmaes',
      name: 'a negative variance',
      edit: (o) => (o.checkpoint.strategy.variances[0] = -2),
      message: /checkpoint\.strategy\.variances\[0\]: expected a number above 0/,
    },
    {
      strategy: 'es',
      name: 'a text σ in Table 2',
      edit: (o) => (o.history[0].sigma = 'wide'),
      message: /history\[0\]\.sigma: expected a finite number/,
    },
    {
      strategy: 'cmaes',
      name: 'a count to replace',
      edit: (o) => (o.settings.replace = 2),
      message: /settings: replace: strategy cmaes resamples every skeleton/,
    },
    {
      strategy: 'paper',
      name: 'evaluations to the first stander beyond the evaluations',
      edit: (o) => (o.firstStandingEvaluations = o.evaluations + 1),
      message: /firstStandingEvaluations: expected an integer from 1 to/,
    },
  ];
  it.each(malformed)('refuses $name ($strategy) with a message naming the field', async ({ strategy, edit, message }) => {
    const part = await runEvolution(settingsOf(strategy, 2), new TargetEvaluator());
    const text = editRunFile(edit)(JSON.stringify(part));
    expect(() => parseRunFile(text)).toThrowError(RunFileError);
    expect(() => parseRunFile(text)).toThrowError(message);
  });
});
