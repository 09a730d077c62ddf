/**
 * Node evaluator pool: a generation's skeletons are evaluated across worker_threads, each with
 * its own Rapier instance. Jobs go to whichever worker is free; results are keyed by skeleton
 * index, and every evaluation is deterministic, so the run is the same whatever the number of
 * workers.
 */
import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import type { EvaluationOutcome, EvaluationRequest, Evaluator } from '../core/run';
import type { BurstSettings, Genome } from '../core/genome';
import type { Propagation } from '../core/settings';
import { InProcessEvaluator } from '../physics/inProcessEvaluator';

export interface PoolSetup {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
}

export interface PoolJob {
  readonly type: 'evaluate';
  readonly id: number;
  readonly index: number;
  readonly genome: Genome;
}

export interface PoolReply {
  readonly type: 'result';
  readonly id: number;
  readonly index: number;
  readonly steps: number;
  readonly outcome: EvaluationOutcome;
}

/** Asks a worker for its memory figures (after a garbage collection when node runs with --expose-gc). */
export interface PoolMemoryRequest {
  readonly type: 'memory';
}

/** A worker thread's own memory: its V8 heap in use and its Rapier WASM heap (bytes). */
export interface WorkerMemory {
  readonly type: 'memory';
  readonly heapBytes: number;
  readonly engineBytes: number;
}

export type ToPoolWorker = PoolJob | PoolMemoryRequest;
export type FromPoolWorker = PoolReply | WorkerMemory;

export function defaultWorkerCount(): number {
  return availableParallelism();
}

export class NodePoolEvaluator implements Evaluator {
  private readonly workers: Worker[];
  private readonly ready: Promise<void>;
  steps = 0;

  private constructor(workers: Worker[], ready: Promise<void>) {
    this.workers = workers;
    this.ready = ready;
  }

  static create(count: number, setup: PoolSetup): NodePoolEvaluator {
    const workers: Worker[] = [];
    const readies: Promise<void>[] = [];
    for (let i = 0; i < count; i++) {
      // The worker is TypeScript: its entry registers tsx's loader first, as the CLI itself runs under tsx.
      const w = new Worker(new URL('./poolWorkerBoot.mjs', import.meta.url), { workerData: setup });
      readies.push(
        new Promise<void>((resolve, reject) => {
          const onMessage = (m: unknown) => {
            if (m === 'ready') {
              w.off('message', onMessage);
              resolve();
            }
          };
          w.on('message', onMessage);
          w.once('error', reject);
        }),
      );
      workers.push(w);
    }
    return new NodePoolEvaluator(workers, Promise.all(readies).then(() => undefined));
  }

  async evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    await this.ready;
    const results = new Map<number, EvaluationOutcome>();
    let next = 0;
    await Promise.all(
      this.workers.map(
        (w) =>
          new Promise<void>((resolve, reject) => {
            const send = () => {
              if (next >= requests.length) {
                w.off('message', onReply);
                w.off('error', reject);
                resolve();
                return;
              }
              const r = requests[next]!;
              const job: PoolJob = { type: 'evaluate', id: next++, index: r.index, genome: [...r.genome] };
              w.postMessage(job);
            };
            const onReply = (reply: FromPoolWorker) => {
              if (reply.type !== 'result') return;
              results.set(reply.id, reply.outcome);
              this.steps += reply.steps;
              send();
            };
            w.on('message', onReply);
            w.once('error', reject);
            send();
          }),
      ),
    );
    return requests.map((_, k) => results.get(k)!);
  }

  /** Every worker's memory figures, in worker order (call between generations). */
  memory(): Promise<WorkerMemory[]> {
    return Promise.all(
      this.workers.map(
        (w) =>
          new Promise<WorkerMemory>((resolve) => {
            const onReply = (reply: FromPoolWorker) => {
              if (reply.type !== 'memory') return;
              w.off('message', onReply);
              resolve(reply);
            };
            w.on('message', onReply);
            w.postMessage({ type: 'memory' } satisfies ToPoolWorker);
          }),
      ),
    );
  }

  async close(): Promise<void> {
    await Promise.all(this.workers.map((w) => w.terminate()));
  }
}

/** The evaluator the CLI uses: in-process for one worker, a pool otherwise. */
export async function createCliEvaluator(
  workers: number,
  setup: PoolSetup,
): Promise<{ evaluator: Evaluator & { steps: number }; close: () => Promise<void> }> {
  if (workers <= 1) {
    const evaluator = await InProcessEvaluator.create(setup.burst, setup.propagation);
    return { evaluator, close: async () => {} };
  }
  const pool = NodePoolEvaluator.create(workers, setup);
  return { evaluator: pool, close: () => pool.close() };
}
