/**
 * `npm run evolve -- --seed N --population N --max-generations N [--sigma X] [--replace N|all]
 *  [--propagation subtree|bone] [--zero-forces] [--out run.json]`
 * Runs the paper's evolution headless and prints one Table 2 row per generation.
 */
import { writeFileSync } from 'node:fs';
import { burstForSettings, runEvolution } from '../core/run';
import { createCliEvaluator, defaultWorkerCount } from './nodePool';
import { parseWorkers } from './args';
import { formatGenerationRow } from './format';
import type { OptionSpec } from './args';
import { describeOptions, parseArgs, runMain } from './args';

const SETTINGS = ['seed', 'population', 'max-generations', 'sigma', 'replace', 'propagation', 'strategy', 'zero-forces'];
const EXTRA: OptionSpec[] = [
  { name: 'out', kind: 'value', description: 'write the run as JSON to this file' },
  { name: 'quiet', kind: 'switch', description: 'print only the final summary' },
  { name: 'workers', kind: 'value', description: 'physics worker threads (default: the number of cores; 1 = in-process)' },
];
const USAGE = `usage: npm run evolve -- [options]\n${describeOptions(SETTINGS, EXTRA)}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), SETTINGS, EXTRA);
  const s = args.settings;
  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const { evaluator, close } = await createCliEvaluator(workers, { burst: burstForSettings(s), propagation: s.propagation });
  const quiet = args.switches.has('quiet');
  const started = performance.now();
  if (!quiet) {
    console.log(
      `seed ${s.seed}, ${s.populationSize} skeletons, up to ${s.maxGenerations} generations, σ ${s.sigma}, ` +
        `replace ${s.replace}, propagation ${s.propagation}, strategy ${s.strategy}${s.zeroForces ? ', zero forces' : ''}`,
    );
  }
  const result = await runEvolution(s, evaluator, {
    onGeneration: ({ record }) => {
      if (!quiet) console.log(formatGenerationRow(record, s.populationSize));
    },
  });
  await close();
  const seconds = (performance.now() - started) / 1000;
  const last = result.history[result.history.length - 1]!;
  console.log(
    `${result.solved ? 'solved' : 'not solved'}: ${last.standing}/${s.populationSize} standing after ${result.generations} ` +
      `generation(s); first standing at ${result.firstStandingGeneration ?? 'never'}; ` +
      `${result.evaluations} evaluations; ${seconds.toFixed(1)} s`,
  );
  const out = args.values.get('out');
  if (out) {
    writeFileSync(out, `${JSON.stringify(result, null, 1)}\n`);
    console.log(`wrote ${out}`);
  }
});
