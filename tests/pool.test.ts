/**
 * The evaluator pool (src/worker/pool.ts): its dispatch and recovery against scripted workers
 * (fast, and every interleaving under the test's control), then on real Node worker threads.
 */
import { CHAIR, FLOOR_SIT } from '../src/core/task';
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_SETTINGS,
  EngineStartError,
  EvaluationError,
  SCALAR_ENGINE,
  SIMD_ENGINE,
  burstForSettings,
  runEvolution,
} from '../src/core/run';
import { FLOATS_PER_FRAME, INTRO_SECONDS } from '../src/core/body';
import { writeBvh } from '../src/export/bvh';
import { writeGlb } from '../src/export/glb';
import { recordExportMotion } from '../src/worker/recordMotion';
import type { EvaluationOutcome, EvaluationRequest } from '../src/core/run';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';
import { TEST_ENGINE } from './testEngine';
import { createNodePool, nodeWorkerPort } from '../src/cli/nodePool';
import type { WorkerPort } from '../src/worker/pool';
import { EvaluatorPool, MAX_ENGINE_START_FAILURES, MAX_JOB_ATTEMPTS } from '../src/worker/pool';
import type { FromWorker, StartInfo, ToWorker } from '../src/worker/protocol';

const SETUP = {
  engine: TEST_ENGINE,
  burst: burstForSettings(DEFAULT_SETTINGS),
  propagation: DEFAULT_SETTINGS.propagation,
  task: FLOOR_SIT,
  strength: 1,
};
/** A genome whose first gene is this makes a scripted worker reply with an evaluation error. */
const THROWS = -1;
/** A genome whose first gene is this kills the scripted worker that evaluates it. */
const KILLS = -2;

/** The outcome a scripted worker gives a genome: Ψ is the sum of its genes. */
const fakeOutcome = (genome: readonly number[]): EvaluationOutcome => ({
  fitness: genome.reduce((a, b) => a + b, 0),
  status: 'rest',
  seconds: 1,
  bodies: [],
});

/**
 * A scripted worker: it answers each message on a later task, like a real one, unless held
 * (then it keeps its messages until released). Results carry one packed frame filled with the genome's first gene.
 */
class ScriptedWorker implements WorkerPort {
  onmessage: ((message: FromWorker) => void) | null = null;
  ondeath: ((reason: string) => void) | null = null;
  terminated = false;
  held = false;
  readonly received: ToWorker[] = [];
  private readonly inbox: ToWorker[] = [];
  private started = false;

  constructor(private readonly options: { startFails?: boolean } = {}) {}

  postMessage(message: ToWorker): void {
    if (this.terminated) return;
    this.received.push(message);
    this.inbox.push(message);
    if (!this.held) setTimeout(() => this.work(), 0);
  }

  terminate(): void {
    this.terminated = true;
  }

  release(): void {
    this.held = false;
    for (let k = 0; k < this.inbox.length; k++) setTimeout(() => this.work(), 0);
  }

  /** Dies on its own, as a crashed worker does. */
  die(reason: string): void {
    this.terminated = true;
    this.ondeath?.(reason);
  }

  private reply(message: FromWorker): void {
    if (!this.terminated) this.onmessage?.(message);
  }

  /** Answers the oldest message: one per task, as a worker busy with one message at a time. */
  private work(): void {
    if (this.held || this.terminated || !this.inbox.length) return;
    const message = this.inbox.shift()!;
    switch (message.type) {
      case 'start':
        if (this.started) return;
        this.started = true;
        if (message.simulateEngineFailure || this.options.startFails) this.reply({ type: 'engine-error', message: 'no WebAssembly here' });
        else this.reply({ type: 'ready', engine: message.engine, startBodies: [], boxes: {} as StartInfo['boxes'], seat: null });
        return;
      case 'start-info':
        this.reply({ type: 'start-info', startBodies: [], boxes: {} as StartInfo['boxes'], seat: null });
        return;
      case 'evaluate':
        for (const job of message.jobs) {
          if (job.genome[0] === KILLS) return this.die('killed by its genome');
          if (job.genome[0] === THROWS) {
            this.reply({ type: 'evaluation-error', token: message.token, request: message.request, message: 'the world blew up' });
            return;
          }
          const frames = new Float32Array(FLOATS_PER_FRAME).fill(job.genome[0]!);
          this.reply({
            type: 'result',
            token: message.token,
            request: message.request,
            id: job.id,
            outcome: fakeOutcome(job.genome),
            steps: 10,
            frames,
            frameCount: 1,
          });
        }
        this.reply({ type: 'done', token: message.token, request: message.request, engineBytes: 1234 });
        return;
      case 'memory':
        this.reply({ type: 'memory', heapBytes: 5, engineBytes: 1234 });
        return;
      case 'crash':
        return this.die('crashed on request');
    }
  }
}

/** A pool of scripted workers, keeping every worker it made (replacements included). */
function scriptedPool(size: number, options: { startFails?: (n: number) => boolean; simulatedEngineFailures?: number } = {}) {
  const made: ScriptedWorker[] = [];
  const lost: { reason: string; jobRunAgain: boolean }[] = [];
  const pool = new EvaluatorPool(
    () => {
      const worker = new ScriptedWorker({ startFails: options.startFails?.(made.length) ?? false });
      made.push(worker);
      return worker;
    },
    { size, ...SETUP, simd: true, simulatedEngineFailures: options.simulatedEngineFailures ?? 0 },
  );
  pool.onWorkerLost = (reason, jobRunAgain) => lost.push({ reason, jobRunAgain });
  return { pool, made, lost };
}

const requests = (genomes: number[][]): EvaluationRequest[] => genomes.map((genome, index) => ({ index, genome }));
const evaluations = (worker: ScriptedWorker) => worker.received.filter((m) => m.type === 'evaluate');
/** Lets every message already posted be answered (scripted workers answer on the next task). */
const settle = () => new Promise((resolve) => setTimeout(resolve, 0));

/** A started pool whose first worker has taken a job of `genomes` and holds on to it. */
async function poolWithHeldJob(size: number, genomes: number[][]) {
  const scripted = scriptedPool(size);
  await scripted.pool.start();
  scripted.made[0]!.held = true;
  const running = scripted.pool.evaluate(requests(genomes));
  await settle();
  return { ...scripted, running };
}

describe('the evaluator pool, against scripted workers', () => {
  const genomes = [[1, 2], [3], [4, 4], [0.5], [7], [2, 2, 2]];

  it('gives every outcome in request order, keyed by skeleton index, for any pool size, spreading jobs over free workers', async () => {
    for (const size of [1, 2, 4]) {
      const { pool, made } = scriptedPool(size);
      expect(await pool.evaluate(requests(genomes))).toEqual(genomes.map(fakeOutcome));
      expect(made).toHaveLength(size);
      for (const worker of made) expect(evaluations(worker).length).toBeGreaterThan(0);
      expect(pool.steps).toBe(10 * genomes.length);
      // Recorded: each outcome with its frames, in request order, the stride sent to the workers.
      const recorded = await pool.evaluateRecorded(requests(genomes), 3);
      expect(recorded.map((r) => r.outcome)).toEqual(genomes.map(fakeOutcome));
      expect(recorded[4]!.motion.frames[0]).toBe(7);
      expect(made.flatMap(evaluations).every((m) => m.jobs[0]!.recording.stride === 3 || m.jobs[0]!.recording.stride === 0)).toBe(true);
      expect(made.flatMap(evaluations).filter((m) => m.jobs[0]!.recording.stride === 3)).toHaveLength(genomes.length);
      expect(pool.engineHeapBytes()).toEqual(made.map(() => 1234));
      pool.close();
    }
  });

  it('names its engine build in every start message; another build ends the workers and starts new ones on it', async () => {
    const { pool, made } = scriptedPool(2);
    const other = TEST_ENGINE === SCALAR_ENGINE ? SIMD_ENGINE : SCALAR_ENGINE;
    await pool.evaluate(requests(genomes));
    const starts = () =>
      made.flatMap((w) => w.received.filter((m) => m.type === 'start').map((m) => (m.type === 'start' ? m.engine : null)));
    expect(starts()).toEqual([TEST_ENGINE, TEST_ENGINE]);
    pool.useEngine(TEST_ENGINE);
    expect(made.every((w) => !w.terminated)).toBe(true);
    pool.useEngine(other);
    expect(made.every((w) => w.terminated)).toBe(true);
    expect(pool.engine).toBe(other);
    expect(await pool.evaluate(requests(genomes))).toEqual(genomes.map(fakeOutcome));
    expect(starts()).toEqual([TEST_ENGINE, TEST_ENGINE, other, other]);
    pool.close();
  });

  it('replaces a worker that dies in the middle of a job and simulates that job again', async () => {
    const { pool, made, lost, running } = await poolWithHeldJob(2, genomes);
    const dying = evaluations(made[0]!);
    expect(dying).toHaveLength(1);
    made[0]!.die('a WASM trap');
    expect(await running).toEqual(genomes.map(fakeOutcome));
    expect(made).toHaveLength(3);
    expect(pool.restarts).toBe(1);
    expect(lost).toEqual([{ reason: 'a WASM trap', jobRunAgain: true }]);
    // The lost job went to another worker.
    const lostId = dying[0]!.type === 'evaluate' ? dying[0]!.jobs[0]!.id : -1;
    expect([...made[1]!.received, ...made[2]!.received].some((m) => m.type === 'evaluate' && m.jobs[0]!.id === lostId)).toBe(true);
    pool.close();
  });

  it("asks a worker for a task's settled start, and asks another if it dies first; evaluations carry the task and strength", async () => {
    const { pool, made } = scriptedPool(1);
    await pool.start();
    made[0]!.held = true;
    const asked = pool.startInfo(CHAIR, 0.6);
    await new Promise((resolve) => setTimeout(resolve, 10));
    made[0]!.die('a WASM trap');
    expect(await asked).toEqual({ startBodies: [], boxes: {}, seat: null });
    expect(made).toHaveLength(2);
    const startInfos = made[1]!.received.filter((m) => m.type === 'start-info');
    expect(startInfos).toEqual([{ type: 'start-info', task: CHAIR, strength: 0.6 }]);
    await pool.evaluate(requests([[1]]));
    const sent = evaluations(made[1]!)[0]!;
    expect(sent.type === 'evaluate' && [sent.task, sent.strength]).toEqual([FLOOR_SIT, 1]);
    pool.close();
  });

  it('the kill and crash test hooks end a busy worker, which is replaced', async () => {
    const { pool, made, lost, running: killed } = await poolWithHeldJob(1, genomes);
    pool.kill();
    expect(made[0]!.terminated).toBe(true);
    made[1]!.held = true;
    await settle();
    pool.crash();
    made[1]!.release();
    expect(await killed).toEqual(genomes.map(fakeOutcome));
    expect(pool.restarts).toBe(2);
    expect(lost.map((l) => l.reason)).toEqual(['a physics worker was terminated', 'crashed on request']);
    pool.close();
  });

  it('replaces a worker whose engine fails to start; the run goes on', async () => {
    const { pool, made, lost } = scriptedPool(1, { simulatedEngineFailures: MAX_ENGINE_START_FAILURES - 1 });
    expect(await pool.evaluate(requests(genomes))).toEqual(genomes.map(fakeOutcome));
    expect(made).toHaveLength(MAX_ENGINE_START_FAILURES);
    expect(made.map((w) => w.received[0])).toEqual([
      { type: 'start', engine: TEST_ENGINE, simd: true, simulateEngineFailure: true },
      { type: 'start', engine: TEST_ENGINE, simd: true, simulateEngineFailure: true },
      { type: 'start', engine: TEST_ENGINE, simd: true, simulateEngineFailure: false },
    ]);
    expect(lost[0]).toEqual({ reason: 'a physics worker could not start its engine: no WebAssembly here', jobRunAgain: false });
    pool.close();
  });

  it('an engine that cannot start reaches the caller as an EngineStartError naming the cause; the next evaluation tries again', async () => {
    const { pool, made } = scriptedPool(2, { startFails: (n) => n < MAX_ENGINE_START_FAILURES });
    const failed = await pool.evaluate(requests(genomes)).catch((e: unknown) => e);
    expect(failed).toBeInstanceOf(EngineStartError);
    expect((failed as Error).message).toBe(
      `the physics engine could not start in ${MAX_ENGINE_START_FAILURES} workers in a row (last: a physics worker could not start its engine: no WebAssembly here)`,
    );
    expect(made.every((w) => w.terminated)).toBe(true);
    // Workers made from now on start: the pool recovers on the next evaluation.
    expect(await pool.evaluate(requests(genomes))).toEqual(genomes.map(fakeOutcome));
    pool.close();
  });

  it('a worker that dies before its engine is ready counts as a failed start', async () => {
    const { pool, made } = scriptedPool(1);
    const start = pool.start();
    for (let k = 0; k < MAX_ENGINE_START_FAILURES; k++) {
      // The newest worker, replacing the one before: it dies before it has answered `start`.
      const worker = made.at(-1)!;
      worker.held = true;
      worker.die('the module did not load');
    }
    expect(made).toHaveLength(MAX_ENGINE_START_FAILURES);
    await expect(start).rejects.toThrow(/could not start in 3 workers in a row \(last: the module did not load\)/);
    pool.close();
  });

  it('drops the replies of an abandoned run: after invalidate, a late result of the old run is not taken', async () => {
    const { pool, made, running: old } = await poolWithHeldJob(1, [[5]]);
    pool.invalidate();
    await expect(old).rejects.toThrow('cancelled');
    const fresh = pool.evaluateRecorded(requests([[9]]), 1);
    await settle();
    // The worker answers the old request first, then the new one.
    expect(evaluations(made[0]!)).toHaveLength(2);
    made[0]!.release();
    const [result] = await fresh;
    expect(result!.outcome).toEqual(fakeOutcome([9]));
    expect(result!.motion.frames[0]).toBe(9);
    expect(pool.steps).toBe(10);
    pool.close();
  });

  it('an evaluation that throws reaches the caller as an EvaluationError naming the skeleton', async () => {
    const { pool } = scriptedPool(2);
    await expect(pool.evaluate(requests([[1], [THROWS], [2]]))).rejects.toThrow(
      new EvaluationError('the evaluation of skeleton 2 failed: the world blew up'),
    );
    // The pool goes on with the next batch.
    expect(await pool.evaluate(requests([[1], [2]]))).toEqual([fakeOutcome([1]), fakeOutcome([2])]);
    pool.close();
  });

  it(`a job that kills ${MAX_JOB_ATTEMPTS} workers fails the evaluation instead of looping`, async () => {
    const { pool, made } = scriptedPool(1);
    const failed = await pool.evaluate(requests([[KILLS]])).catch((e: unknown) => e);
    expect(failed).toBeInstanceOf(EvaluationError);
    expect((failed as Error).message).toBe(
      `skeleton 1 was lost with ${MAX_JOB_ATTEMPTS} physics workers in a row (last: killed by its genome)`,
    );
    expect(made).toHaveLength(MAX_JOB_ATTEMPTS + 1);
    pool.close();
  });

  it('reports every worker’s memory figures', async () => {
    const { pool } = scriptedPool(3);
    await pool.evaluate(requests(genomes));
    expect(await pool.memory()).toEqual([0, 1, 2].map(() => ({ heapBytes: 5, engineBytes: 1234 })));
    pool.close();
  });
});

describe('the evaluator pool on Node worker threads', () => {
  const settings = { ...DEFAULT_SETTINGS, seed: 6, populationSize: 4, maxGenerations: 2 };

  it('gives the same run, bit for bit, in-process and with 3 workers', async () => {
    const single = await runEvolution(settings, await InProcessEvaluator.create(SETUP.engine, SETUP.burst, SETUP.propagation));
    const pool = createNodePool(3, SETUP);
    try {
      expect(await runEvolution(settings, pool)).toEqual(single);
      expect((await pool.memory()).every((m) => m.heapBytes! > 0 && m.engineBytes! > 0)).toBe(true);
    } finally {
      pool.close();
    }
  });

  it("records a skeleton's export the same in a worker thread and in process: the BVH and glTF are byte-identical", async () => {
    const run = await runEvolution(
      { ...settings, maxGenerations: 1 },
      await InProcessEvaluator.create(SETUP.engine, SETUP.burst, SETUP.propagation),
    );
    const genome = run.genomes[0]![run.history[0]!.best - 1]!;
    const options = { fps: 30 as const, withIntro: true, holdSeconds: 1 };
    const inProcess = await recordExportMotion(
      await InProcessEvaluator.create(SETUP.engine, SETUP.burst, SETUP.propagation),
      genome,
      options,
    );
    const pool = createNodePool(2, SETUP);
    try {
      const pooled = await recordExportMotion(pool, genome, options);
      // Longer than the evaluation alone: the hold was recorded too.
      expect(pooled.frames.length).toBeGreaterThan(Math.round(INTRO_SECONDS * 30) + 30);
      expect(writeBvh(pooled)).toBe(writeBvh(inProcess));
      expect(Buffer.from(await writeGlb(pooled)).equals(Buffer.from(await writeGlb(inProcess)))).toBe(true);
      // The playback's 32-bit frames are what an export must not use: they differ.
      const { motion: playback } = await pool.record(genome, 2);
      expect(playback.frames).toBeInstanceOf(Float32Array);
    } finally {
      pool.close();
    }
  });

  it('replaces a thread killed in the middle of a job and still gives the same run; a failed engine start is replaced too', async () => {
    const short = { ...settings, maxGenerations: 1 };
    const single = await runEvolution(short, await InProcessEvaluator.create(SETUP.engine, SETUP.burst, SETUP.propagation));
    const pool = new EvaluatorPool(nodeWorkerPort, { size: 2, ...SETUP, simd: true, simulatedEngineFailures: 1 });
    const lost: boolean[] = [];
    pool.onWorkerLost = (_, jobRunAgain) => lost.push(jobRunAgain);
    try {
      await pool.start();
      const result = runEvolution(short, {
        engine: pool.engine,
        evaluate: async (batch) => {
          const outcomes = pool.evaluate(batch);
          // One task later the jobs are out (an evaluation takes far longer): kill a busy thread.
          await settle();
          pool.kill();
          return outcomes;
        },
      });
      expect(await result).toEqual(single);
      expect(lost).toContain(true);
      expect(pool.restarts).toBeGreaterThanOrEqual(2);
    } finally {
      pool.close();
    }
  });

  it('an engine that cannot start in any thread makes the run fail with an EngineStartError', async () => {
    const pool = new EvaluatorPool(nodeWorkerPort, { size: 2, ...SETUP, simd: true, simulatedEngineFailures: MAX_ENGINE_START_FAILURES });
    try {
      await expect(runEvolution(settings, pool)).rejects.toThrow(
        /^the physics engine could not start in 3 workers in a row \(last: .*simulated by a test hook\)$/,
      );
    } finally {
      pool.close();
    }
  });
});
