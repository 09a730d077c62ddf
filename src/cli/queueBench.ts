/**
 * The queue's figures for `npm run bench -- --queue URL`: one generation's evaluations through
 * the queue with N local worker processes against the local N-worker pool, side by side on the
 * same genomes (and the same results, checked), and the dispatch capacity: jobs per second
 * through the coordinator and one worker whose stand-in evaluator answers at once, which bounds
 * how many cores one coordinator can keep busy.
 */
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { Queue, Worker } from 'bullmq';
import { DEFAULT_BURST, randomGenome } from '../core/body';
import { DEFAULT_SETTINGS } from '../core/run';
import type { EngineBuild, EvaluationOutcome, EvaluationRequest } from '../core/run';
import { Rng } from '../core/search';
import { createNodePool, poolSetup } from './nodePool';
import type { PoolSetup } from './nodePool';
import { QueueEvaluator } from './queueEvaluator';
import type { EvaluationJobData, QueueAddress } from './queueJobs';
import { commandConnection, connectionOptions, decodeExact, encodeExact, genomeHash } from './queueJobs';

/** The stand-in worker's own queue, so real workers never see its jobs. */
const DISPATCH_QUEUE = 'standup-dispatch-bench';
/** Jobs at once on the stand-in worker: enough that the coordinator, not the worker, is the bound. */
const STAND_IN_CONCURRENCY = 200;

export interface QueueFigures {
  readonly workers: number;
  readonly evaluations: number;
  readonly poolEvaluationsPerSecond: number;
  readonly queueEvaluationsPerSecond: number;
  /** Queue against pool (1: as fast). */
  readonly ratio: number;
  readonly dispatchJobs: number;
  readonly dispatchJobsPerSecond: number;
  /**
   * Redis's used_memory (MB) before the figures, after the queued generation, after the dispatch
   * (its queue keeping the last KEEP_COMPLETED of its jobs, as any queue does) and once the bench
   * has emptied the dispatch queue.
   */
  readonly redisUsedMB: {
    readonly before: number;
    readonly afterGeneration: number;
    readonly afterDispatch: number;
    readonly afterCleanUp: number;
  };
}

/** Redis's own figure of the memory it holds (INFO memory, used_memory), MB. */
async function redisUsedMB(address: QueueAddress): Promise<number> {
  const redis = commandConnection(address);
  try {
    const info = await redis.info('memory');
    return Number((Number(/^used_memory:(\d+)/m.exec(info)?.[1]) / 1e6).toFixed(2));
  } finally {
    redis.disconnect();
  }
}

function seconds(since: number): number {
  return (performance.now() - since) / 1000;
}

/** Starts `count` worker processes of one evaluation each on the queue and resolves once all serve. */
async function startLocalWorkers(address: QueueAddress, url: string, count: number) {
  const entry = fileURLToPath(new URL('./queueWorker.ts', import.meta.url));
  const children = Array.from({ length: count }, () =>
    spawn(process.execPath, ['--import', 'tsx', entry, '--queue', url, '--concurrency', '1'], { stdio: ['ignore', 'pipe', 'inherit'] }),
  );
  await Promise.all(
    children.map(
      (child) =>
        new Promise<void>((resolve, reject) => {
          let out = '';
          child.stdout.on('data', (d: Buffer) => {
            out += d.toString();
            if (/: serving /.test(out)) resolve();
          });
          child.once('exit', (code) => reject(new Error(`a worker on ${address.shown} exited with code ${code} before serving`)));
        }),
    ),
  );
  return {
    stop: () =>
      Promise.all(
        children.map(
          (child) =>
            new Promise<void>((resolve) => {
              child.once('exit', () => resolve());
              child.kill('SIGTERM');
            }),
        ),
      ),
  };
}

export async function benchQueue(
  address: QueueAddress,
  url: string,
  engine: EngineBuild,
  workers: number,
  count: number,
  dispatchJobs: number,
) {
  const setup: PoolSetup = poolSetup(engine, DEFAULT_SETTINGS);
  const rng = new Rng(777);
  const requests: EvaluationRequest[] = Array.from({ length: count }, (_, index) => ({ index, genome: randomGenome(rng, DEFAULT_BURST) }));

  const pool = createNodePool(workers, setup);
  await pool.evaluate(requests.slice(0, workers)); // start-up (loading Rapier) is not timed
  let t0 = performance.now();
  const byPool = await pool.evaluate(requests);
  const poolSeconds = seconds(t0);
  pool.close();

  const memoryBefore = await redisUsedMB(address);
  const local = await startLocalWorkers(address, url, workers);
  const queue = await QueueEvaluator.connect(address, setup);
  let byQueue: EvaluationOutcome[];
  let queueSeconds: number;
  try {
    queue.onWorkers = () => {};
    queue.onStalled = () => {};
    await queue.evaluate(requests.slice(0, workers)); // each worker's first job also checks its reference
    t0 = performance.now();
    byQueue = await queue.evaluate(requests);
    queueSeconds = seconds(t0);
  } finally {
    await queue.close();
    await local.stop();
  }
  if (encodeExact(byQueue) !== encodeExact(byPool)) throw new Error('the queue gave different results from the pool');
  const memoryAfterGeneration = await redisUsedMB(address);

  // Dispatch: a stand-in that answers at once, in this process, on a queue of its own.
  const answer = encodeExact(byPool[0]);
  const standIn = new Worker<EvaluationJobData, string>(
    DISPATCH_QUEUE,
    async (job) => `{"genomeHash":"${genomeHash(decodeExact(job.data.genome) as number[])}","steps":0,"outcome":${answer}}`,
    { connection: connectionOptions(address), concurrency: STAND_IN_CONCURRENCY },
  );
  const dispatcher = await QueueEvaluator.connect(address, setup, DISPATCH_QUEUE);
  let dispatchSeconds: number;
  let memoryAfterDispatch: number;
  try {
    dispatcher.onWorkers = () => {};
    const batch = requests.slice(0, Math.min(count, 100));
    await dispatcher.evaluate(batch);
    t0 = performance.now();
    for (let sent = 0; sent < dispatchJobs; sent += batch.length) await dispatcher.evaluate(batch);
    dispatchSeconds = seconds(t0);
    memoryAfterDispatch = await redisUsedMB(address);
  } finally {
    await dispatcher.close();
    await standIn.close();
    // The stand-in's jobs are of no use to anyone: the bench leaves no trace of them in Redis.
    const leftovers = new Queue(DISPATCH_QUEUE, { connection: connectionOptions(address) });
    await leftovers.obliterate({ force: true });
    await leftovers.close();
  }
  const sentJobs = Math.ceil(dispatchJobs / Math.min(count, 100)) * Math.min(count, 100);
  return {
    workers,
    evaluations: count,
    poolEvaluationsPerSecond: Number((count / poolSeconds).toFixed(2)),
    queueEvaluationsPerSecond: Number((count / queueSeconds).toFixed(2)),
    ratio: Number((poolSeconds / queueSeconds).toFixed(3)),
    dispatchJobs: sentJobs,
    dispatchJobsPerSecond: Math.round(sentJobs / dispatchSeconds),
    redisUsedMB: {
      before: memoryBefore,
      afterGeneration: memoryAfterGeneration,
      afterDispatch: memoryAfterDispatch,
      afterCleanUp: await redisUsedMB(address),
    },
  } satisfies QueueFigures;
}
