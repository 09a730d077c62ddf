/**
 * `npm run experiment -- --seeds A..B [--population N] [--strategy paper|random|compare]
 *  [--replace N|all|both] [--max-generations N] [--sigma X] [--propagation subtree|bone]`
 * Runs many seeds and prints, per replacement rule, a table (seed, solved, generations) with
 * the success rate and the median and maximum generations.
 */
import { burstForSettings, runEvolution } from '../core/run';
import type { RunResult } from '../core/run';
import type { RunSettings } from '../core/settings';
import { SETTING_SPECS } from '../core/settings';
import { errorMessage } from '../core/errors';
import { createCliEvaluator, defaultWorkerCount } from './nodePool';
import type { OptionSpec } from './args';
import { UsageError, describeOptions, parseArgs, parseSeeds, parseWorkers, runMain } from './args';

const SETTINGS = ['population', 'max-generations', 'sigma', 'propagation', 'zero-forces'];
const EXTRA: OptionSpec[] = [
  {
    name: 'strategy',
    kind: 'value',
    description:
      '"paper", "random" (random search, at most population × max-generations evaluations) or "compare" (paper, then random search with the evaluations the paper run spent on the same seed)',
  },
  { name: 'seeds', kind: 'value', description: 'seed range A..B (inclusive) or a single seed (default 1..20)' },
  { name: 'replace', kind: 'value', description: 'replacement rule: a count, "all", or "both" (1 and all; the default)' },
  { name: 'workers', kind: 'value', description: 'physics worker threads (default: the number of cores; 1 = in-process)' },
];
const USAGE = `usage: npm run experiment -- [options]\n${describeOptions(SETTINGS, EXTRA)}`;

function median(values: number[]): number {
  const v = [...values].sort((x, y) => x - y);
  const mid = Math.floor(v.length / 2);
  return v.length % 2 ? v[mid]! : (v[mid - 1]! + v[mid]!) / 2;
}

export function summarize(results: RunResult[]): string {
  const solved = results.filter((r) => r.solved);
  const gens = solved.map((r) => r.generations);
  const standing = results.map((r) => r.history[r.history.length - 1]!.standing);
  const meanStanding = standing.reduce((a, b) => a + b, 0) / results.length;
  const evals = results.reduce((a, r) => a + r.evaluations, 0) / results.length;
  return [
    `success ${solved.length}/${results.length} (${((100 * solved.length) / results.length).toFixed(0)} %)`,
    `median generations ${gens.length ? median(gens) : '-'}`,
    `max generations ${gens.length ? Math.max(...gens) : '-'}`,
    `mean standing at the end ${meanStanding.toFixed(2)}/${results[0]?.populationSize ?? 0}`,
    `mean evaluations ${evals.toFixed(0)}`,
  ].join(' | ');
}

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), SETTINGS, EXTRA);
  const seeds = parseSeeds(args.values.get('seeds') ?? '1..20');
  const replaceRaw = args.values.get('replace') ?? 'both';
  const replaceSpec = SETTING_SPECS.find((s) => s.key === 'replace')!;
  const rules: RunSettings['replace'][] =
    replaceRaw === 'both'
      ? ['all', 1]
      : [(() => {
          try {
            return replaceSpec.parse(replaceRaw) as RunSettings['replace'];
          } catch (e) {
            throw new UsageError(`--${errorMessage(e)}`);
          }
        })()];
  const strategy = args.values.get('strategy') ?? 'paper';
  if (!['paper', 'random', 'compare'].includes(strategy)) throw new UsageError(`--strategy: expected one of paper, random, compare, got "${strategy}"`);
  for (const replace of rules) {
    const base: RunSettings = { ...args.settings, replace, strategy: strategy === 'random' ? 'random' : 'paper' };
    const { evaluator, close } = await createCliEvaluator(parseWorkers(args.values.get('workers'), defaultWorkerCount()), {
      burst: burstForSettings(base),
      propagation: base.propagation,
    });
    console.log(`\nstrategy ${strategy}, replace ${replace}, ${base.populationSize} skeletons, up to ${base.maxGenerations} generations`);
    console.log(
      strategy === 'compare'
        ? 'seed | paper: solved | generations | standing | evaluations | random search: standing | evaluations'
        : 'seed | solved | generations | first standing | standing | evaluations | seconds',
    );
    const results: RunResult[] = [];
    const randomResults: RunResult[] = [];
    for (const seed of seeds) {
      const started = performance.now();
      const r = await runEvolution({ ...base, seed }, evaluator, {
        maxEvaluations: strategy === 'random' ? base.populationSize * base.maxGenerations : undefined,
      });
      results.push(r);
      const last = r.history[r.history.length - 1]!;
      if (strategy === 'compare') {
        const rs = await runEvolution({ ...base, seed, strategy: 'random', maxGenerations: 100000 }, evaluator, { maxEvaluations: r.evaluations });
        randomResults.push(rs);
        const lastRandom = rs.history[rs.history.length - 1]!;
        console.log([seed, r.solved ? 'yes' : 'no', r.generations, `${last.standing}/${r.populationSize}`, r.evaluations, `${lastRandom.standing}/${rs.populationSize}`, rs.evaluations].join(' | '));
        continue;
      }
      console.log(
        [seed, r.solved ? 'yes' : 'no', r.generations, r.firstStandingGeneration ?? '-', `${last.standing}/${r.populationSize}`, r.evaluations, ((performance.now() - started) / 1000).toFixed(1)].join(' | '),
      );
    }
    console.log(`${strategy === 'compare' ? 'paper: ' : ''}${summarize(results)}`);
    if (strategy === 'compare') console.log(`random search, same evaluations: ${summarize(randomResults)}`);
    close();
  }
});
