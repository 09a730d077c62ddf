/**
 * `npm run worker -- --queue redis://HOST:PORT[/DB] [--concurrency N] [--engine auto|scalar|simd] [--log-jobs]`
 * Serves the evaluations of coordinators (`evolve --queue …`) from Redis through BullMQ, N at
 * once, each in a worker thread of its own (a pool of one, src/worker/pool.ts), so the physics
 * never holds up the main thread, which renews the jobs' locks.
 *
 * Before serving, a worker evaluates the reference genome and compares its outcome's hash with
 * the one the coordinator published: on a mismatch (another platform's arithmetic, another
 * version of the project) it refuses to serve and says why. Every job is checked before it is
 * simulated: a malformed one (wrong genome length, a gene not finite or outside its interval,
 * an unknown build) fails with a message, and the worker goes on serving.
 */
import { hostname } from 'node:os';
import type { Job } from 'bullmq';
import { DelayedError, UnrecoverableError, Worker } from 'bullmq';
import { DEFAULT_BURST } from '../core/body';
import type { Task } from '../core/task';
import { FLOOR_SIT } from '../core/task';
import type { BurstSettings } from '../core/body';
import { DEFAULT_SETTINGS, ENGINE_BUILDS, EngineUnavailableError, errorMessage, needsSimd } from '../core/run';
import type { EngineBuild, Propagation } from '../core/run';
import type { EvaluatorPool } from '../worker/pool';
import { ENGINE_OPTION, describeOptions, parseArgs, parseCount, parseEngineOption, runMain } from './args';
import { createNodePool, defaultWorkerCount, engineFor, runtimeHasSimd, poolSetup } from './nodePool';
import { checkReachable } from './queueEvaluator';
import type { EvaluationJobData } from './queueJobs';
import {
  MAX_STALLED,
  MalformedJobError,
  QUEUE_NAME,
  REFERENCE_KEY,
  SERVED_KEY,
  commandConnection,
  connectionOptions,
  encodeExact,
  genomeHash,
  jobBuild,
  lockMs,
  modelFingerprint,
  outcomeHash,
  parseQueueUrl,
  referenceField,
  referenceGenome,
  stalledMs,
  validateJob,
} from './queueJobs';

const OPTIONS = [
  { name: 'queue', kind: 'value', value: 'redis://HOST:PORT[/DB]', description: 'the Redis the coordinators send their jobs to' },
  { name: 'concurrency', kind: 'value', value: 'integer 1..64', default: 'the number of cores', description: 'evaluations at once' },
  {
    ...ENGINE_OPTION,
    description: 'engine builds served: auto serves every build this runtime can load; scalar or simd only that one',
  },
  { name: 'log-jobs', kind: 'switch', description: 'print a line as each job starts and ends' },
] as const;
const USAGE = `usage: npm run worker -- --queue URL [options]\n${describeOptions([], OPTIONS)}`;

/** Physics threads of one engine build: `concurrency` pools of one worker thread, each serving one job at a time. */
interface BuildPools {
  readonly free: EvaluatorPool[];
  readonly all: EvaluatorPool[];
  readonly waiting: ((pool: EvaluatorPool) => void)[];
}

/** How often a worker that served something says how much (ms). */
const REPORT_MS = 60_000;

/** A reason a worker must not serve: it would compute otherwise than the coordinator. */
class RefusalError extends EngineUnavailableError {}

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), [], OPTIONS);
  const address = parseQueueUrl(args.values.get('queue'));
  const concurrency = parseCount(args.values.get('concurrency'), 'concurrency', defaultWorkerCount(), 1, 64);
  const choice = parseEngineOption(args.values.get('engine'));
  const logJobs = args.switches.has('log-jobs');
  const simd = runtimeHasSimd();
  const defaultBuild = engineFor(choice);
  const served: readonly EngineBuild[] = choice === 'auto' ? ENGINE_BUILDS.filter((b) => simd || !needsSimd(b)) : [defaultBuild];
  await checkReachable(address);

  const pools = new Map<EngineBuild, BuildPools>();
  const poolsOf = (build: EngineBuild): BuildPools => {
    let set = pools.get(build);
    if (!set) {
      const all = Array.from({ length: concurrency }, () => createNodePool(1, poolSetup(build, DEFAULT_SETTINGS)));
      set = { free: [...all], all, waiting: [] };
      pools.set(build, set);
    }
    return set;
  };
  const acquire = (build: EngineBuild): Promise<EvaluatorPool> => {
    const set = poolsOf(build);
    const pool = set.free.pop();
    return pool ? Promise.resolve(pool) : new Promise((resolve) => set.waiting.push(resolve));
  };
  const release = (build: EngineBuild, pool: EvaluatorPool) => {
    const set = poolsOf(build);
    const next = set.waiting.shift();
    if (next) next(pool);
    else set.free.push(pool);
  };
  const simulate = async (
    build: EngineBuild,
    burst: BurstSettings,
    propagation: Propagation,
    task: Task,
    strength: number,
    genome: readonly number[],
  ) => {
    const pool = await acquire(build);
    try {
      pool.burst = burst;
      pool.propagation = propagation;
      pool.task = task;
      pool.strength = strength;
      const before = pool.steps;
      const [outcome] = await pool.evaluate([{ index: 0, genome }]);
      return { outcome: outcome!, steps: pool.steps - before };
    } finally {
      release(build, pool);
    }
  };
  // This worker's reference outcome hash per build and model, computed once each.
  const references = new Map<string, Promise<string>>();
  const referenceOf = (
    build: EngineBuild,
    burst: BurstSettings,
    propagation: Propagation,
    task: Task,
    strength: number,
  ): Promise<string> => {
    const field = referenceField(build, modelFingerprint(burst, propagation, task, strength));
    let hash = references.get(field);
    if (!hash) {
      hash = simulate(build, burst, propagation, task, strength, referenceGenome(burst)).then((r) => outcomeHash(r.outcome));
      references.set(field, hash);
    }
    return hash;
  };

  // The start-up check, for the default run settings on the default build.
  const defaultPropagation = DEFAULT_SETTINGS.propagation;
  const fingerprint = modelFingerprint(DEFAULT_BURST, defaultPropagation, FLOOR_SIT, 1);
  const mine = await referenceOf(defaultBuild, DEFAULT_BURST, defaultPropagation, FLOOR_SIT, 1);
  const connection = connectionOptions(address);
  const name = `${hostname()}-${process.pid}`;
  const worker = new Worker<EvaluationJobData, string>(QUEUE_NAME, (job, token) => serve(job, token), {
    connection,
    name,
    concurrency,
    lockDuration: lockMs(),
    stalledInterval: stalledMs(),
    maxStalledCount: MAX_STALLED,
    autorun: false,
  });
  // While Redis is away every reconnection attempt fails alike: one line per change, not per attempt.
  let lastWarning = '';
  worker.on('error', (e) => {
    const warning = `warning: ${errorMessage(e)}\n`;
    if (warning !== lastWarning) process.stderr.write(warning);
    lastWarning = warning;
  });
  const client = commandConnection(address);
  let stopping = false;
  /** Evaluations this worker has served. */
  let evaluations = 0;
  const published = await client.hget(REFERENCE_KEY, referenceField(defaultBuild, fingerprint));
  if (published !== null && published !== mine) {
    await shutDown();
    throw new RefusalError(`refusing to serve: ${refusal(defaultBuild, mine, published)}`);
  }

  async function shutDown(): Promise<void> {
    stopping = true;
    await worker.close();
    client.disconnect();
    for (const set of pools.values()) for (const pool of set.all) pool.close();
  }
  /** Hands the job back untouched (it counts no attempt) and stops this worker, saying why. */
  async function refuse(job: Job<EvaluationJobData, string>, token: string | undefined, reason: string): Promise<never> {
    await job.moveToDelayed(Date.now(), token);
    if (!stopping) {
      process.stderr.write(`error: refusing to serve: ${reason}\n`);
      void shutDown().then(() => process.exit(1));
    }
    throw new DelayedError();
  }

  async function serve(job: Job<EvaluationJobData, string>, token: string | undefined): Promise<string> {
    const data = job.data;
    let genome: readonly number[];
    let build: EngineBuild;
    try {
      genome = validateJob(data);
      build = jobBuild(data);
      if (!served.includes(build)) {
        throw new MalformedJobError(
          `this worker cannot load engine build ${build} (it serves ${served.join(', ')}${simd ? '' : '; this runtime has no WebAssembly SIMD'})`,
        );
      }
    } catch (e) {
      if (!(e instanceof MalformedJobError)) throw e;
      process.stderr.write(`refused job ${job.id}: ${e.message}\n`);
      throw new UnrecoverableError(e.message);
    }
    const localFingerprint = modelFingerprint(data.burst, data.propagation, data.task, data.strength);
    if (data.fingerprint !== localFingerprint) {
      return refuse(
        job,
        token,
        `the coordinator's model fingerprint is ${data.fingerprint}, this worker's ${localFingerprint} (another version of the project)`,
      );
    }
    const reference = await referenceOf(build, data.burst, data.propagation, data.task, data.strength);
    if (reference !== data.reference) return refuse(job, token, refusal(build, reference, data.reference));
    if (logJobs) process.stdout.write(`started ${job.id}\n`);
    const { outcome, steps } = await simulate(build, data.burst, data.propagation, data.task, data.strength, genome);
    void client.hincrby(SERVED_KEY, name, 1).catch(() => {});
    evaluations++;
    if (logJobs) process.stdout.write(`finished ${job.id}\n`);
    return encodeExact({ genomeHash: genomeHash(genome), outcome, steps });
  }

  for (const signal of ['SIGINT', 'SIGTERM'] as const) {
    process.once(signal, () => {
      process.stderr.write(`${signal}: finishing the jobs in progress, then stopping\n`);
      void shutDown().then(() => process.exit(0));
    });
  }
  console.log(
    `worker ${name}: serving ${address.shown} (queue ${QUEUE_NAME}), ${concurrency} evaluations at once on ${served.join(', ')}; ` +
      (published === null
        ? `no coordinator has published a reference for ${defaultBuild} yet: each job's is checked before it is served`
        : `the reference outcome on ${defaultBuild} agrees with the coordinator's (${mine})`),
  );
  // A line a minute for whoever watches this machine's terminal, while it has work.
  let reported = 0;
  setInterval(() => {
    if (evaluations === reported) return;
    const rate = (evaluations - reported) / (REPORT_MS / 1000);
    console.log(`served ${evaluations - reported} evaluations in the last minute (${rate.toFixed(2)}/s), ${evaluations} in all`);
    reported = evaluations;
  }, REPORT_MS).unref();
  void worker.run();
});

function refusal(build: EngineBuild, mine: string, theirs: string): string {
  return (
    `the reference genome on ${build} gives outcome hash ${mine} here, ${theirs} on the coordinator ` +
    "(another platform's arithmetic or another version of the project)"
  );
}
