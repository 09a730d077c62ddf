/**
 * `npm run bench [-- --json] [-- --skip-run]`
 * Skeleton-steps per second of the project's evaluator and of a bare Rapier loop stepping the
 * same skeleton world, their ratio, and the wall time of one default evolution run.
 */
import { loadRapier } from '../physics/rapier';
import { evaluateGenome, settleSeatedStart } from '../physics/evaluate';
import { SkeletonWorld } from '../physics/skeletonWorld';
import { DEFAULT_BURST, randomGenome } from '../core/genome';
import { Rng } from '../core/rng';
import { DEFAULT_SETTINGS } from '../core/settings';
import { burstForSettings, runEvolution } from '../core/run';
import { InProcessEvaluator } from '../physics/inProcessEvaluator';
import { NodePoolEvaluator, createCliEvaluator, defaultWorkerCount } from './nodePool';
import type { EvaluationRequest } from '../core/run';
import type { OptionSpec } from './args';
import { describeOptions, parseArgs, parseWorkers, runMain } from './args';

const EXTRA: OptionSpec[] = [
  { name: 'json', kind: 'switch', description: 'print the figures as one JSON object' },
  { name: 'skip-run', kind: 'switch', description: 'skip the default evolution run (defaultRunSeconds is null)' },
  { name: 'evaluations', kind: 'value', description: 'evaluations timed for the steps-per-second figures (default 8)' },
  { name: 'skip-pool', kind: 'switch', description: 'skip the pool speedup (poolSpeedup is null)' },
  { name: 'pool-skeletons', kind: 'value', description: 'skeletons in the generation timed for the pool speedup (default 100)' },
  { name: 'workers', kind: 'value', description: 'pool size for the speedup and the default run (default: the number of cores)' },
  {
    name: 'memory-generations',
    kind: 'value',
    description: 'also run this many generations (2 skeletons, one replaced a generation, in-process) and report the memory growth from generation 10 (default 0: skipped)',
  },
];
const USAGE = `usage: npm run bench -- [options]\n${describeOptions([], EXTRA)}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), [], EXTRA);
  const evaluations = Number(args.values.get('evaluations') ?? 8);
  const rapier = await loadRapier();
  const start = settleSeatedStart(rapier);
  const rng = new Rng(12345);
  const genomes = Array.from({ length: evaluations }, () => randomGenome(rng, DEFAULT_BURST));

  // Evaluator: the full evaluation (world build, bursts, muscle model, rest rule, scoring).
  let steps = 0;
  let t0 = performance.now();
  for (const g of genomes) steps += evaluateGenome(rapier, start, g, { burst: DEFAULT_BURST, propagation: 'subtree' }).steps;
  const evaluatorSeconds = (performance.now() - t0) / 1000;
  const evaluatorStepsPerSecond = steps / evaluatorSeconds;

  // Bare loop: the same skeleton world, built the same way, stepped the same number of times.
  const perWorld = Math.ceil(steps / evaluations);
  t0 = performance.now();
  for (let i = 0; i < evaluations; i++) {
    const sw = SkeletonWorld.create(rapier, start.bodies);
    for (let s = 0; s < perWorld; s++) sw.world.step();
    sw.free();
  }
  const bareSeconds = (performance.now() - t0) / 1000;
  const bareStepsPerSecond = (perWorld * evaluations) / bareSeconds;

  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const setup = { burst: burstForSettings(DEFAULT_SETTINGS), propagation: DEFAULT_SETTINGS.propagation };

  // Pool speedup: one generation of many skeletons, in-process against the pool.
  let poolSpeedup: number | null = null;
  if (!args.switches.has('skip-pool')) {
    const count = Number(args.values.get('pool-skeletons') ?? 100);
    const requests: EvaluationRequest[] = Array.from({ length: count }, (_, index) => ({ index, genome: randomGenome(rng, DEFAULT_BURST) }));
    const single = await InProcessEvaluator.create(setup.burst, setup.propagation);
    t0 = performance.now();
    const a = await single.evaluate(requests);
    const singleSeconds = (performance.now() - t0) / 1000;
    const pool = NodePoolEvaluator.create(workers, setup);
    await pool.evaluate(requests.slice(0, workers)); // start-up (loading Rapier) is not timed
    t0 = performance.now();
    const b = await pool.evaluate(requests);
    const poolSeconds = (performance.now() - t0) / 1000;
    await pool.close();
    if (JSON.stringify(a) !== JSON.stringify(b)) throw new Error('the pool gave different results from one thread');
    poolSpeedup = singleSeconds / poolSeconds;
  }

  let defaultRunSeconds: number | null = null;
  let defaultRunGenerations: number | null = null;
  if (!args.switches.has('skip-run')) {
    const { evaluator, close } = await createCliEvaluator(workers, setup);
    await evaluator.evaluate([]);
    t0 = performance.now();
    const result = await runEvolution(DEFAULT_SETTINGS, evaluator);
    defaultRunSeconds = (performance.now() - t0) / 1000;
    defaultRunGenerations = result.generations;
    await close();
  }
  // Long-run memory: resident memory at generation 10 against the last generation.
  let memoryGrowthMB: number | null = null;
  const memoryGenerations = Number(args.values.get('memory-generations') ?? 0);
  if (memoryGenerations > 10) {
    const settings = { ...DEFAULT_SETTINGS, populationSize: 2, replace: 1 as const, maxGenerations: memoryGenerations, seed: 8 };
    const evaluator = await InProcessEvaluator.create(burstForSettings(settings), settings.propagation);
    const rss = () => {
      (globalThis as { gc?: () => void }).gc?.();
      return process.memoryUsage().rss / 1048576;
    };
    let atTen = 0;
    // A standing pair would end the run early: keep replacing by scoring standing as not quite 0.
    const result = await runEvolution(settings, {
      evaluate: async (requests) => (await evaluator.evaluate(requests)).map((o) => ({ ...o, fitness: o.fitness === 0 ? 1e-9 : o.fitness })),
    }, {
      onGeneration: ({ record }) => {
        if (record.generation === 10) atTen = rss();
      },
    });
    memoryGrowthMB = rss() - atTen;
    if (result.generations !== memoryGenerations) throw new Error('the memory run stopped early');
  }

  const figures = {
    evaluatorStepsPerSecond: Math.round(evaluatorStepsPerSecond),
    bareStepsPerSecond: Math.round(bareStepsPerSecond),
    ratio: Number((evaluatorStepsPerSecond / bareStepsPerSecond).toFixed(3)),
    defaultRunSeconds: defaultRunSeconds === null ? null : Number(defaultRunSeconds.toFixed(1)),
    defaultRunGenerations,
    workers,
    poolSpeedup: poolSpeedup === null ? null : Number(poolSpeedup.toFixed(2)),
    memoryGrowthMB: memoryGrowthMB === null ? null : Number(memoryGrowthMB.toFixed(1)),
    memoryGenerations: memoryGrowthMB === null ? null : memoryGenerations,
  };
  if (args.switches.has('json')) {
    console.log(JSON.stringify(figures));
    return;
  }
  console.log(`evaluator: ${figures.evaluatorStepsPerSecond} skeleton-steps/s (${steps} steps, ${evaluations} evaluations)`);
  console.log(`bare Rapier loop, same world: ${figures.bareStepsPerSecond} skeleton-steps/s`);
  console.log(`ratio evaluator / bare: ${figures.ratio}`);
  if (memoryGrowthMB !== null) console.log(`memory after ${memoryGenerations} generations against after 10: ${figures.memoryGrowthMB} MB`);
  if (poolSpeedup !== null) console.log(`pool speedup, ${workers} workers against 1, one generation: ${figures.poolSpeedup}`);
  if (defaultRunSeconds !== null) {
    console.log(
      `default run (seed ${DEFAULT_SETTINGS.seed}, ${DEFAULT_SETTINGS.populationSize} skeletons, ${workers} worker(s)): ${figures.defaultRunSeconds} s, ${defaultRunGenerations} generations`,
    );
  }
});
