/**
 * The command line's evaluators: the evaluator pool (src/worker/pool.ts) on Node worker
 * threads, each with its own Rapier instance, or, for one worker, an in-process evaluator.
 */
import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import { burstForSettings, checkEngineRuns, engineForChoice, errorMessage, wasmSimdSupported } from '../core/run';
import type { BurstSettings } from '../core/body';
import type { Task } from '../core/task';
import { taskByName } from '../core/task';
import type { EngineBuild, EngineChoice, Evaluator, Propagation, RunSettings } from '../core/run';
import { InProcessEvaluator } from '../physics/inProcessEvaluator';
import type { WorkerPort } from '../worker/pool';
import { EvaluatorPool } from '../worker/pool';
import type { FromWorker } from '../worker/protocol';
import type { MotionRecorder } from '../worker/recordMotion';

export interface PoolSetup {
  /** The engine build to simulate with (engineFor picks it). */
  readonly engine: EngineBuild;
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  readonly task: Task;
  /** The body's strength (RunSettings.strength). */
  readonly strength: number;
}

/** What a run of `settings` simulates with on `engine`: its burst, propagation, task and strength. */
export function poolSetup(engine: EngineBuild, settings: RunSettings, task: Task = taskByName(settings.task)): PoolSetup {
  return {
    engine,
    burst: burstForSettings(settings, undefined, task),
    propagation: settings.propagation,
    task,
    strength: settings.strength,
  };
}

/**
 * Test hook, an environment variable: `STANDUP_TEST_ENGINE_FAILURES=N` makes the first N pool
 * workers of a command report an engine-start failure (N of 3 or more: the command fails).
 */
export const TEST_ENGINE_FAILURES_VARIABLE = 'STANDUP_TEST_ENGINE_FAILURES';

/**
 * Test hook, an environment variable: `STANDUP_TEST_NO_SIMD=1` makes a command act as a runtime
 * without WebAssembly SIMD (Node has no switch that turns it off), to exercise the scalar
 * fallback and the refusal of a SIMD run.
 */
export const TEST_NO_SIMD_VARIABLE = 'STANDUP_TEST_NO_SIMD';

/** Whether this process has WebAssembly SIMD: the probe module validates and the test hook is off. */
export function runtimeHasSimd(): boolean {
  return process.env[TEST_NO_SIMD_VARIABLE] !== '1' && wasmSimdSupported();
}

/** The build a new run of this process uses for an --engine choice (simd without SIMD: EngineUnavailableError). */
export function engineFor(choice: EngineChoice): EngineBuild {
  return engineForChoice(choice, runtimeHasSimd());
}

export function defaultWorkerCount(): number {
  return availableParallelism();
}

/** A `worker_threads` worker running src/cli/poolWorker.ts, as a pool's port. */
export function nodeWorkerPort(): WorkerPort {
  // The worker is TypeScript: its entry registers tsx's loader first, as the CLI itself runs under tsx.
  const worker = new Worker(new URL('./poolWorkerBoot.mjs', import.meta.url));
  let ended = false;
  const port: WorkerPort = {
    postMessage: (message, transfer) => worker.postMessage(message, transfer),
    onmessage: null,
    ondeath: null,
    terminate: () => {
      ended = true;
      void worker.terminate();
    },
  };
  const died = (reason: string) => {
    if (ended) return;
    ended = true;
    port.ondeath?.(reason);
  };
  worker.on('message', (message: FromWorker) => port.onmessage?.(message));
  // An uncaught error ends the thread: 'error' comes first, then 'exit'; one report is enough.
  worker.on('error', (e) => died(`a physics worker thread crashed (${errorMessage(e)})`));
  worker.on('exit', (code) => died(`a physics worker thread exited with code ${code}`));
  return port;
}

/** An evaluator pool of `size` worker threads. */
export function createNodePool(size: number, setup: PoolSetup): EvaluatorPool {
  const raw = process.env[TEST_ENGINE_FAILURES_VARIABLE];
  const simulatedEngineFailures = raw === undefined ? 0 : Number(raw);
  if (!Number.isInteger(simulatedEngineFailures) || simulatedEngineFailures < 0) {
    throw new Error(`${TEST_ENGINE_FAILURES_VARIABLE}: expected a count of 0 or more, got "${raw}"`);
  }
  // Refused here, before any worker loads anything: a SIMD build where there is no SIMD.
  checkEngineRuns(setup.engine, runtimeHasSimd());
  const pool = new EvaluatorPool(nodeWorkerPort, { size, ...setup, simd: runtimeHasSimd(), simulatedEngineFailures });
  pool.onWorkerLost = (reason, jobRunAgain) =>
    process.stderr.write(`warning: ${reason}; a new worker was started${jobRunAgain ? ' and its skeleton is simulated again' : ''}\n`);
  return pool;
}

/** An evaluator simulating `setup` in this thread (one worker, or a coordinator's own reference evaluations). */
export function inProcessEvaluator(setup: PoolSetup): Promise<InProcessEvaluator> {
  return InProcessEvaluator.create(setup.engine, setup.burst, setup.propagation, runtimeHasSimd(), setup.task, setup.strength);
}

/** What the command line simulates with: evaluations, recordings for the exports, physics-audit probes and a step count. */
export type CliEvaluator = Evaluator & MotionRecorder & Pick<EvaluatorPool, 'probe' | 'steps'>;

/**
 * The evaluator the CLI uses: in-process for one worker, a pool otherwise. `threads` keeps even
 * one worker off the main thread (runs side by side each need their own thread).
 */
export async function createCliEvaluator(
  workers: number,
  setup: PoolSetup,
  options: { readonly threads?: boolean } = {},
): Promise<{ evaluator: CliEvaluator; close: () => void }> {
  if (workers <= 1 && !options.threads) {
    const evaluator = await inProcessEvaluator(setup);
    return { evaluator, close: () => {} };
  }
  const pool = createNodePool(workers, setup);
  return { evaluator: pool, close: () => pool.close() };
}
