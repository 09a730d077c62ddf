/**
 * `npm run bench [-- --json] [-- --skip-run] [-- --memory-generations N] [-- --engine auto|scalar|simd] [-- --queue URL]`
 * Skeleton-steps per second of the project's evaluator on each engine build side by side, and of
 * a bare Rapier loop stepping the same skeleton world, their ratio, the pool speedup, the median
 * wall time of the default run and, on request, the live-memory growth of a long run.
 */
import { startEngine } from '../physics/engine';
import type { Engine } from '../physics/engine';
import { evaluateGenome } from '../physics/evaluate';
import { SkeletonWorld } from '../physics/skeletonWorld';
import type { SolverPrecision } from '../physics/skeletonWorld';
import { DEFAULT_BURST, randomGenome } from '../core/body';
import { FLOOR_SIT } from '../core/task';
import type { Genome } from '../core/body';
import { Rng } from '../core/search';
import { DEFAULT_SETTINGS, ENGINE_BUILDS, runEvolution } from '../core/run';
import type { EngineBuild } from '../core/run';
import { InProcessEvaluator } from '../physics/inProcessEvaluator';
import { createCliEvaluator, createNodePool, defaultWorkerCount, engineFor, runtimeHasSimd, poolSetup } from './nodePool';
import type { EvaluationRequest } from '../core/run';
import type { OptionSpec } from './args';
import { ENGINE_OPTION, describeOptions, parseArgs, parseCount, parseEngineOption, parseWorkers, runMain } from './args';
import { benchQueue } from './queueBench';
import { KEEP_COMPLETED, parseQueueUrl } from './queueJobs';

const EXTRA: OptionSpec[] = [
  { name: 'json', kind: 'switch', description: 'print the figures as one JSON object' },
  { name: 'skip-run', kind: 'switch', description: 'skip the default evolution run (defaultRunSeconds is null)' },
  { name: 'evaluations', kind: 'value', value: 'integer', default: '8', description: 'evaluations timed for the steps-per-second figures' },
  { ...ENGINE_OPTION, description: `${ENGINE_OPTION.description}: the build of every figure but engines` },
  { name: 'skip-pool', kind: 'switch', description: 'skip the pool speedup (poolSpeedup is null)' },
  {
    name: 'pool-skeletons',
    kind: 'value',
    value: 'integer',
    default: '100',
    description: 'skeletons in the generation timed for the pool speedup',
  },
  {
    name: 'workers',
    kind: 'value',
    value: 'integer 1..64',
    default: 'the number of cores',
    description: 'pool size for the speedup, the default run and the memory run',
  },
  {
    name: 'queue',
    kind: 'value',
    value: 'redis://HOST:PORT[/DB]',
    description:
      'measure only the queue: a generation of --pool-skeletons through the queue with --workers local worker processes against the local pool of as many, and the dispatch capacity (jobs/s with a stand-in evaluator)',
  },
  {
    name: 'dispatch-jobs',
    kind: 'value',
    value: 'integer',
    default: '3000',
    description: 'jobs timed for the dispatch capacity (with --queue)',
  },
  {
    name: 'memory-generations',
    kind: 'value',
    value: 'integer above 10',
    default: '0: skipped',
    description:
      'also run this many generations of the long-run workload (2 skeletons, one replaced a generation, σ 0.01, seed 5) on the pool and report the live-memory growth from generation 10',
  },
];
/** The default run is timed this many times; the median is reported. */
const DEFAULT_RUN_REPEATS = 5;
/**
 * The long-run workload, the same as `npm run bench:page -- --memory-generations`: 2 skeletons,
 * the worse replaced by a mutated clone of the better every generation (one evaluation a
 * generation), σ 0.01, and a seed whose pair does not stand within 1,000 generations
 * (`npm run evolve -- --seed 5 --population 2 --replace 1 --sigma 0.01 --max-generations 1000`).
 */
const MEMORY_RUN = { populationSize: 2, replace: 1 as const, sigma: 0.01, seed: 5 };

const USAGE = `usage: npm run bench -- [options]\n${describeOptions([], EXTRA)}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), [], EXTRA);
  const evaluations = Number(args.values.get('evaluations') ?? 8);
  const engine = engineFor(parseEngineOption(args.values.get('engine')));
  const queueUrl = args.values.get('queue');
  if (queueUrl !== undefined) {
    const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
    const count = parseCount(args.values.get('pool-skeletons'), 'pool-skeletons', 100, 1, 10000);
    const dispatchJobs = parseCount(args.values.get('dispatch-jobs'), 'dispatch-jobs', 3000, 1, 1_000_000);
    const address = parseQueueUrl(queueUrl);
    const q = await benchQueue(address, queueUrl, engine, workers, count, dispatchJobs);
    if (args.switches.has('json')) {
      console.log(JSON.stringify({ engine, queue: q }));
      return;
    }
    console.log(
      `one generation of ${q.evaluations} skeletons on ${engine}: queue with ${q.workers} local worker processes ${q.queueEvaluationsPerSecond} evaluations/s, ` +
        `local ${q.workers}-worker pool ${q.poolEvaluationsPerSecond} evaluations/s (queue / pool ${q.ratio}; the same results)`,
    );
    console.log(
      `dispatch capacity, coordinator and one stand-in worker answering at once: ${q.dispatchJobsPerSecond} jobs/s (${q.dispatchJobs} jobs)`,
    );
    const m = q.redisUsedMB;
    console.log(
      `Redis used_memory: ${m.before} MB before, ${m.afterGeneration} after the generation, ${m.afterDispatch} after the dispatch (the last ${KEEP_COMPLETED.count} of its jobs kept), ${m.afterCleanUp} once its queue is emptied`,
    );
    return;
  }
  const started = await startEngine(engine, runtimeHasSimd());
  const { rapier } = started;
  const start = started.startFor(FLOOR_SIT);
  const rng = new Rng(12345);
  const genomes = Array.from({ length: evaluations }, () => randomGenome(rng, DEFAULT_BURST));
  const engines = await timeEngines(genomes, engine);

  // Evaluator: the full evaluation (world restore, bursts, muscle model, solver precision, rest
  // rule, scoring). It also counts the steps it took at each solver precision.
  let steps = 0;
  const stepsAt = new Map<SolverPrecision, number>();
  const countSteps = (sw: SkeletonWorld) => {
    for (const [p, n] of sw.stepsAt) stepsAt.set(p, (stepsAt.get(p) ?? 0) + n);
  };
  let t0 = performance.now();
  for (const g of genomes)
    steps += evaluateGenome(rapier, start, g, { burst: DEFAULT_BURST, propagation: 'subtree', atEnd: countSteps }).steps;
  const evaluatorSeconds = (performance.now() - t0) / 1000;
  const evaluatorStepsPerSecond = steps / evaluatorSeconds;

  // Bare loop: the same skeleton world, restored the same way, stepped as many times at each
  // solver precision as the evaluator did, with nothing else (no muscles, no rest rule).
  const perEvaluation = Math.ceil(steps / evaluations);
  t0 = performance.now();
  let bareSteps = 0;
  for (const [precision, count] of stepsAt) {
    // A fresh seated start for every evaluation's worth of steps, as the evaluator restores one.
    for (let done = 0; done < count; done += perEvaluation) {
      const sw = SkeletonWorld.restore(rapier, start.snapshot);
      for (let s = done; s < Math.min(count, done + perEvaluation); s++) sw.stepEngine(precision);
      bareSteps += Math.min(count, done + perEvaluation) - done;
      sw.free();
    }
  }
  const bareSeconds = (performance.now() - t0) / 1000;
  const bareStepsPerSecond = bareSteps / bareSeconds;

  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const setup = poolSetup(engine, DEFAULT_SETTINGS);

  // Pool speedup: one generation of many skeletons, in-process against the pool.
  let poolSpeedup: number | null = null;
  if (!args.switches.has('skip-pool')) {
    const count = Number(args.values.get('pool-skeletons') ?? 100);
    const requests: EvaluationRequest[] = Array.from({ length: count }, (_, index) => ({
      index,
      genome: randomGenome(rng, DEFAULT_BURST),
    }));
    const single = await InProcessEvaluator.create(engine, setup.burst, setup.propagation, runtimeHasSimd());
    t0 = performance.now();
    const a = await single.evaluate(requests);
    const singleSeconds = (performance.now() - t0) / 1000;
    const pool = createNodePool(workers, setup);
    await pool.evaluate(requests.slice(0, workers)); // start-up (loading Rapier) is not timed
    t0 = performance.now();
    const b = await pool.evaluate(requests);
    const poolSeconds = (performance.now() - t0) / 1000;
    pool.close();
    if (JSON.stringify(a) !== JSON.stringify(b)) throw new Error('the pool gave different results from one thread');
    poolSpeedup = singleSeconds / poolSeconds;
  }

  // The default run, timed DEFAULT_RUN_REPEATS times on the pool; the median is the figure.
  let defaultRunSeconds: number | null = null;
  let defaultRunGenerations: number | null = null;
  const defaultRunTimes: number[] = [];
  if (!args.switches.has('skip-run')) {
    const { evaluator, close } = await createCliEvaluator(workers, setup);
    await evaluator.evaluate([]);
    for (let k = 0; k < DEFAULT_RUN_REPEATS; k++) {
      t0 = performance.now();
      const result = await runEvolution(DEFAULT_SETTINGS, evaluator);
      defaultRunTimes.push((performance.now() - t0) / 1000);
      defaultRunGenerations = result.generations;
    }
    close();
    defaultRunSeconds = median(defaultRunTimes);
  }

  const memoryGenerations = Number(args.values.get('memory-generations') ?? 0);
  const memory = memoryGenerations > 10 ? await longRunMemory(memoryGenerations, workers, engine) : null;
  const figures = {
    engine,
    engines,
    evaluatorStepsPerSecond: Math.round(evaluatorStepsPerSecond),
    bareStepsPerSecond: Math.round(bareStepsPerSecond),
    ratio: Number((evaluatorStepsPerSecond / bareStepsPerSecond).toFixed(3)),
    defaultRunSeconds: defaultRunSeconds === null ? null : Number(defaultRunSeconds.toFixed(1)),
    defaultRunGenerations,
    workers,
    poolSpeedup: poolSpeedup === null ? null : Number(poolSpeedup.toFixed(2)),
    defaultRunTimes: defaultRunTimes.map((t) => Number(t.toFixed(2))),
    memoryGrowthMB: memory === null ? null : Number(memory.growthMB.toFixed(2)),
    memoryGenerations: memory === null ? null : memoryGenerations,
    memory,
  };
  if (args.switches.has('json')) {
    console.log(JSON.stringify(figures));
    return;
  }
  for (const e of engines) {
    console.log(
      `evaluator on ${e.build}${e.inUse ? ' (in use)' : ''}: ${e.stepsPerSecond} skeleton-steps/s, ${e.cpuStepsPerSecond} per CPU second ` +
        `(rounds ${e.rounds.join(', ')}; ${e.steps} steps a round)`,
    );
  }
  console.log(`evaluator: ${figures.evaluatorStepsPerSecond} skeleton-steps/s on ${engine} (${steps} steps, ${evaluations} evaluations)`);
  console.log(`bare Rapier loop, same world: ${figures.bareStepsPerSecond} skeleton-steps/s`);
  console.log(`ratio evaluator / bare: ${figures.ratio}`);
  if (memory !== null) {
    console.log(
      `memory after ${memoryGenerations} generations against after 10 (live: V8 heaps of the main thread and ${workers} worker(s) + their Rapier WASM heaps): ` +
        `${figures.memoryGrowthMB} MB (${memory.atTenMB.toFixed(1)} -> ${memory.atEndMB.toFixed(1)} MB; WASM heaps ${memory.engineAtTenMB.toFixed(1)} -> ${memory.engineAtEndMB.toFixed(1)} MB)`,
    );
    console.log(
      `  process resident set: ${memory.rssAtTenMB.toFixed(1)} MB at 10, ${memory.rssAtHundredMB.toFixed(1)} at 100, ${memory.rssAtEndMB.toFixed(1)} at ${memoryGenerations} (for reference: it also holds JIT code and allocator caches)`,
    );
  }
  if (poolSpeedup !== null) console.log(`pool speedup, ${workers} workers against 1, one generation: ${figures.poolSpeedup}`);
  if (defaultRunSeconds !== null) {
    console.log(
      `default run (seed ${DEFAULT_SETTINGS.seed}, ${DEFAULT_SETTINGS.populationSize} skeletons, ${workers} worker(s)): median ${figures.defaultRunSeconds} s ` +
        `of ${DEFAULT_RUN_REPEATS} runs (${figures.defaultRunTimes.join(', ')}), ${defaultRunGenerations} generations`,
    );
  }
});

/** One build's evaluator speed: `evaluate` of the same genomes, in two rounds. */
interface EngineFigures {
  readonly build: EngineBuild;
  /** The build the other figures (and new runs) use. */
  readonly inUse: boolean;
  /** Skeleton-steps per wall-clock second over both rounds. */
  readonly stepsPerSecond: number;
  /** Skeleton-steps per second of this process's CPU time (user + system) over both rounds: steadier on a shared machine. */
  readonly cpuStepsPerSecond: number;
  /** Skeleton-steps per wall-clock second of each round. */
  readonly rounds: number[];
  /** Steps of one round (the builds differ: their evaluations end at other steps). */
  readonly steps: number;
}

/**
 * Times the evaluator on every build this runtime can run, side by side in one process: two
 * rounds in the order A B B A, so that a machine growing busier or quieter meanwhile weighs on
 * both builds alike. A build that cannot run here (SIMD without SIMD) is left out.
 */
async function timeEngines(genomes: readonly Genome[], inUse: EngineBuild): Promise<EngineFigures[]> {
  const simd = runtimeHasSimd();
  const started: Engine[] = [];
  for (const build of ENGINE_BUILDS) {
    try {
      started.push(await startEngine(build, simd));
    } catch {
      // Not available here: the other build's figures stand alone.
    }
  }
  const timed = new Map<EngineBuild, { wall: number; cpu: number; steps: number; rounds: number[] }>();
  const order = [...started, ...[...started].reverse()];
  for (const engine of order) {
    const t0 = performance.now();
    const c0 = process.cpuUsage();
    let steps = 0;
    for (const g of genomes) {
      steps += evaluateGenome(engine.rapier, engine.startFor(FLOOR_SIT), g, { burst: DEFAULT_BURST, propagation: 'subtree' }).steps;
    }
    const cpu = process.cpuUsage(c0);
    const wall = (performance.now() - t0) / 1000;
    const sum = timed.get(engine.build) ?? { wall: 0, cpu: 0, steps: 0, rounds: [] };
    const cpuSeconds = (cpu.user + cpu.system) / 1e6;
    timed.set(engine.build, { wall: sum.wall + wall, cpu: sum.cpu + cpuSeconds, steps, rounds: [...sum.rounds, Math.round(steps / wall)] });
  }
  return started.map(({ build }) => {
    const t = timed.get(build)!;
    return {
      build,
      inUse: build === inUse,
      stepsPerSecond: Math.round((2 * t.steps) / t.wall),
      cpuStepsPerSecond: Math.round((2 * t.steps) / t.cpu),
      rounds: t.rounds,
      steps: t.steps,
    };
  });
}

function median(values: readonly number[]): number {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[mid]! : (sorted[mid - 1]! + sorted[mid]!) / 2;
}

interface MemorySample {
  /** Main-thread V8 heap + every worker's V8 heap + every worker's Rapier WASM heap (MB). */
  readonly liveMB: number;
  readonly engineMB: number;
  readonly rssMB: number;
}

/**
 * Runs MEMORY_RUN for `generations` generations on a pool of `workers` threads and samples the
 * live memory (after garbage collection when node runs with --expose-gc) after generations 10
 * and 100 and at the end.
 */
async function longRunMemory(generations: number, workers: number, build: EngineBuild) {
  const settings = { ...DEFAULT_SETTINGS, ...MEMORY_RUN, maxGenerations: generations };
  const setup = poolSetup(build, settings);
  const pool = createNodePool(Math.max(1, workers), setup);
  const sample = async (): Promise<MemorySample> => {
    (globalThis as { gc?: () => void }).gc?.();
    const own = process.memoryUsage();
    const threads = await pool.memory();
    const engine = threads.reduce((sum, t) => sum + (t.engineBytes ?? 0), 0);
    const heaps = threads.reduce((sum, t) => sum + (t.heapBytes ?? 0), 0);
    return { liveMB: (own.heapUsed + heaps + engine) / 1048576, engineMB: engine / 1048576, rssMB: own.rss / 1048576 };
  };
  const samples = new Map<number, MemorySample>();
  let evaluated = 0;
  const result = await runEvolution(settings, {
    engine: build,
    evaluate: async (requests) => {
      // Called once per generation: `evaluated` generations are complete.
      if (evaluated === 10 || evaluated === 100) samples.set(evaluated, await sample());
      evaluated++;
      return pool.evaluate(requests);
    },
  });
  const end = await sample();
  pool.close();
  if (result.generations !== generations) {
    throw new Error(`the memory run stood after ${result.generations} generations: choose another MEMORY_RUN seed for ${generations}`);
  }
  const ten = samples.get(10)!;
  return {
    growthMB: end.liveMB - ten.liveMB,
    atTenMB: ten.liveMB,
    atEndMB: end.liveMB,
    engineAtTenMB: ten.engineMB,
    engineAtEndMB: end.engineMB,
    rssAtTenMB: ten.rssMB,
    rssAtHundredMB: (samples.get(100) ?? end).rssMB,
    rssAtEndMB: end.rssMB,
  };
}
