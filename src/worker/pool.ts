/**
 * The evaluator pool, one for the page and the command line: physics workers behind a small
 * port (a browser Worker or a Node worker thread, see WorkerPort), spoken to in the protocol of
 * protocol.ts. A generation's skeletons go, one job at a time, to whichever worker is free;
 * results and pose frames come back keyed by skeleton index, and an evaluation is
 * deterministic, so the run is the same whatever the pool size.
 *
 * Recovery, the same everywhere: a worker that dies (an error escapes it, it exits, it is
 * terminated) or fails to start its engine is replaced by a new one, and the job it had is run
 * again, so no generation is lost. Two bounds keep a broken engine from looping for ever: after
 * MAX_ENGINE_START_FAILURES failed starts in a row the pool gives up and the evaluation fails
 * with an EngineStartError naming the cause (the next evaluation tries afresh), and a job that
 * has killed MAX_JOB_ATTEMPTS workers fails the evaluation with an EvaluationError.
 */
import { EngineStartError, EvaluationError } from '../core/run';
import type { BodyPose, BurstSettings, Genome, PackedFrames } from '../core/body';
import type { Task } from '../core/task';
import type { EngineBuild, EvaluationOutcome, EvaluationRequest, Evaluator, Propagation } from '../core/run';
import type { EvaluationJob, FromWorker, MemoryReply, StartInfo, ToWorker } from './protocol';
import type { Probe, ProbeReport } from '../physics/audit';

/** A physics-audit probe: a genome and what to measure around its evaluation. */
export interface ProbeJob {
  readonly genome: Genome;
  readonly probe: Probe;
}

/** A worker as the pool sees it; the page wraps a `Worker`, the command line a `worker_threads` Worker. */
export interface WorkerPort {
  /** Sends a message to the worker, moving (not copying) the listed buffers. */
  postMessage(message: ToWorker, transfer?: ArrayBuffer[]): void;
  /** Set by the pool: called with every message from the worker. */
  onmessage: ((message: FromWorker) => void) | null;
  /** Set by the pool: called once when the worker dies on its own, `reason` saying how. */
  ondeath: ((reason: string) => void) | null;
  /** Ends the worker; no `ondeath` follows. */
  terminate(): void;
}

/** Makes a new worker (it starts its engine when the pool sends `start`). */
export type SpawnWorker = () => WorkerPort;

/** Failed engine starts in a row (no worker became ready in between) after which the pool gives up. */
export const MAX_ENGINE_START_FAILURES = 3;
/** Workers one job may kill before its evaluation fails. */
export const MAX_JOB_ATTEMPTS = 3;

export interface PoolOptions {
  /** Workers in the pool (1 or more). */
  readonly size: number;
  /** The engine build every worker loads. */
  readonly engine: EngineBuild;
  /** Whether the runtime has WebAssembly SIMD (src/core/run/engine.ts), passed on to the workers. */
  readonly simd: boolean;
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  /** What the bodies get up from (its sites are the burst's). */
  readonly task: Task;
  /** The body's strength (1: full). */
  readonly strength: number;
  /** Test hook: the first N workers the pool starts report an engine-start failure. */
  readonly simulatedEngineFailures?: number;
}

/** What a worker's memory request answers (null figures: the worker died or could not tell). */
export type WorkerMemory = Omit<MemoryReply, 'type'>;

/** What a job is for: a skeleton of the run's generation (its frames kept by index), a recording of one genome again, or a probe. */
type Purpose =
  | { readonly kind: 'skeleton'; readonly index: number; readonly stride: number }
  | { readonly kind: 'record'; readonly recording: EvaluationJob['recording'] }
  | { readonly kind: 'probe'; readonly probe: Probe };

interface Job {
  /** Unique within the pool: results come back under it. */
  readonly id: number;
  readonly genome: Genome;
  readonly purpose: Purpose;
  /** Workers that died while simulating this job. */
  deaths: number;
}

/** An evaluation with the pose frames it recorded (none at stride 0). */
export interface RecordedOutcome {
  readonly outcome: EvaluationOutcome;
  readonly motion: PackedFrames;
}

/** What came back for one job. */
interface JobResult extends RecordedOutcome {
  readonly report?: ProbeReport;
}

interface Batch {
  readonly queue: Job[];
  readonly results: Map<number, JobResult>;
  readonly expected: number;
  readonly resolve: () => void;
  readonly reject: (e: Error) => void;
}

interface Slot {
  readonly port: WorkerPort;
  /** The worker's engine has started. */
  ready: boolean;
  /** The job this worker is simulating for the current batch, with the request id it was sent as. */
  job: { readonly job: Job; readonly request: number } | null;
  /** The worker's Rapier WASM heap (bytes) as of its last finished request. */
  engineBytes: number | null;
  /** Memory requests waiting for their reply, oldest first. */
  readonly memoryWaiters: ((reply: WorkerMemory) => void)[];
  /** Start-info requests waiting for their reply, oldest first (null: the worker died first). */
  readonly startWaiters: ((reply: StartInfo | null) => void)[];
}

/** A promise with its resolve and reject, marked handled (a rejection nobody waits for is no unhandled rejection). */
export interface Deferred<T> {
  readonly promise: Promise<T>;
  readonly resolve: (value: T) => void;
  readonly reject: (error: Error) => void;
}

export function deferred<T>(): Deferred<T> {
  let resolve!: (value: T) => void;
  let reject!: (error: Error) => void;
  const promise = new Promise<T>((res, rej) => {
    resolve = res;
    reject = rej;
  });
  // Marked handled: a failed start nobody waits for is not an unhandled rejection.
  promise.catch(() => undefined);
  return { promise, resolve, reject };
}

/** A job in words, for error messages: `skeleton 3`, `the recording of a skeleton`, `a physics-audit probe`. */
function describe(job: Job): string {
  const p = job.purpose;
  return p.kind === 'skeleton' ? `skeleton ${p.index + 1}` : p.kind === 'record' ? 'the recording of a skeleton' : 'a physics-audit probe';
}

/** Options of a recording beyond its stride. */
export interface RecordExtras {
  /** Seconds simulated on past the end of the evaluation, with no new impulse (default 0). */
  readonly holdSeconds?: number;
  /** Pack the frames at 64 bits, the engine's precision (exports), instead of 32 (playback). Default false. */
  readonly exact?: boolean;
}

const NO_MEMORY: WorkerMemory = { heapBytes: null, engineBytes: null };

export class EvaluatorPool implements Evaluator {
  readonly size: number;
  /** The engine build the workers run (useEngine changes it). */
  engine: EngineBuild;
  private readonly simd: boolean;
  /** Burst, propagation and task of the next evaluations (the page changes them on restart). */
  burst: BurstSettings;
  propagation: Propagation;
  task: Task;
  strength: number;
  /** Workers replaced so far (after dying or failing to start their engine). */
  restarts = 0;
  /** Physics steps simulated so far (for benchmarks). */
  steps = 0;
  /** Called when a worker was replaced: why, and whether its job is simulated again. */
  onWorkerLost: (reason: string, jobRunAgain: boolean) => void = () => {};
  /** Called whenever a result of the batch in progress arrives: results so far, and the batch's size. */
  onProgress: (done: number, total: number) => void = () => {};

  private readonly spawnPort: SpawnWorker;
  private slots: Slot[] = [];
  /** The run token: replies carrying an older one belong to an abandoned batch. */
  private token = 1;
  private nextRequest = 1;
  private nextJob = 1;
  private batch: Batch | null = null;
  private started: Deferred<StartInfo> | null = null;
  private startFailuresInARow = 0;
  private simulatedEngineFailures: number;
  /** Batches run one after another: the run's generations and the page's recordings. */
  private queue: Promise<unknown> = Promise.resolve();

  constructor(spawn: SpawnWorker, options: PoolOptions) {
    if (!Number.isInteger(options.size) || options.size < 1)
      throw new Error(`pool size: expected an integer of 1 or more, got ${options.size}`);
    this.spawnPort = spawn;
    this.size = options.size;
    this.engine = options.engine;
    this.simd = options.simd;
    this.burst = options.burst;
    this.propagation = options.propagation;
    this.task = options.task;
    this.strength = options.strength;
    this.simulatedEngineFailures = options.simulatedEngineFailures ?? 0;
  }

  /**
   * Starts the workers (if they are not running) and resolves with the settled seated start as
   * soon as one is ready; rejects with an EngineStartError if the engine cannot start.
   */
  start(): Promise<StartInfo> {
    if (!this.started) {
      this.started = deferred();
      this.startFailuresInARow = 0;
      while (this.slots.length < this.size) this.slots.push(this.spawn());
    }
    return this.started.promise;
  }

  /**
   * The settled start of `task` for a body of `strength` (the pool's by default), its boxes and its seat, starting
   * the workers if needed; a worker that dies before it answers is asked again of another.
   */
  async startInfo(task: Task = this.task, strength = this.strength): Promise<StartInfo> {
    for (;;) {
      await this.start();
      const slot = this.slots.find((s) => s.ready);
      if (!slot) {
        // The ready worker died since the start resolved: its replacement is starting.
        await new Promise((resolve) => setTimeout(resolve, 50));
        continue;
      }
      const reply = await new Promise<StartInfo | null>((resolve) => {
        slot.startWaiters.push(resolve);
        slot.port.postMessage({ type: 'start-info', task, strength });
      });
      if (reply) return reply;
    }
  }

  /** The settled start's bodies of the pool's task, in BODY_BONES order (starting the workers if needed). */
  async startBodies(): Promise<readonly BodyPose[]> {
    return (await this.startInfo()).startBodies;
  }

  /** Simulates the requests (after any batch already queued); outcomes in request order. */
  evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    return this.enqueue(async () => (await this.evaluateNow(requests, 0)).map((r) => r.outcome));
  }

  /**
   * The same, each evaluation with a pose frame every `stride` physics steps (the page's
   * playback of a generation): outcomes and their frames in request order.
   */
  evaluateRecorded(requests: readonly EvaluationRequest[], stride: number): Promise<RecordedOutcome[]> {
    return this.enqueue(() => this.evaluateNow(requests, stride));
  }

  /**
   * Simulates one genome again with a frame every `stride` steps (for a replay or an export),
   * queued like a batch; `options.exact` packs the frames at 64 bits (exports), and
   * `options.holdSeconds` goes on past the end of the evaluation.
   */
  record(genome: Genome, stride: number, options: RecordExtras = {}): Promise<RecordedOutcome> {
    return this.enqueue(async () => {
      const recording = { stride, holdSeconds: options.holdSeconds ?? 0, exact: options.exact ?? false };
      const [result] = await this.run([this.job(genome, { kind: 'record', recording })]);
      return { outcome: result!.outcome, motion: result!.motion };
    });
  }

  /**
   * Runs physics-audit probes (src/physics/audit.ts), each an evaluation of its genome with
   * something measured or done around it, queued like a batch; reports in job order.
   */
  probe(jobs: readonly ProbeJob[]): Promise<ProbeReport[]> {
    return this.enqueue(async () => {
      const results = await this.run(jobs.map((j) => this.job(j.genome, { kind: 'probe', probe: j.probe })));
      return results.map((r) => r.report!);
    });
  }

  /** Every worker's memory figures, in worker order (call between generations). */
  memory(): Promise<WorkerMemory[]> {
    return Promise.all(
      this.slots.map(
        (slot) =>
          new Promise<WorkerMemory>((resolve) => {
            if (!slot.ready) return resolve(NO_MEMORY);
            slot.memoryWaiters.push(resolve);
            slot.port.postMessage({ type: 'memory' });
          }),
      ),
    );
  }

  /** Each worker's Rapier WASM heap in bytes (null until it has finished a request). */
  engineHeapBytes(): (number | null)[] {
    return this.slots.map((s) => s.engineBytes);
  }

  /**
   * Runs `build` from now on: if it is another build, every worker ends (the batch in progress
   * fails) and the next start or evaluation starts new workers on it, settling its own seated
   * start (each build settles its own: call `start` again).
   */
  useEngine(build: EngineBuild): void {
    if (build === this.engine) return;
    this.close();
    this.engine = build;
  }

  /** Drops the batch in progress and every reply still on its way (the page's reset). */
  invalidate(): void {
    this.abandonBatch(new Error('cancelled'));
  }

  /** Test hook: terminate a busy worker (else the first) as if it had been killed. */
  kill(): void {
    const slot = this.slots.find((s) => s.job) ?? this.slots[0];
    if (slot) this.workerDied(slot, 'a physics worker was terminated');
  }

  /** Test hook: make a busy worker (else the first) throw inside its handler, like a WASM trap. */
  crash(): void {
    (this.slots.find((s) => s.job) ?? this.slots[0])?.port.postMessage({ type: 'crash' });
  }

  /** Ends every worker. */
  close(): void {
    this.abandonBatch(new Error('the pool was closed'));
    for (const slot of this.slots) this.retire(slot);
    this.slots = [];
    this.started?.reject(new Error('the pool was closed'));
    this.started = null;
  }

  private enqueue<T>(task: () => Promise<T>): Promise<T> {
    const run = this.queue.then(task);
    this.queue = run.catch(() => undefined);
    return run;
  }

  private async evaluateNow(requests: readonly EvaluationRequest[], stride: number): Promise<RecordedOutcome[]> {
    const jobs = requests.map((r) => this.job(r.genome, { kind: 'skeleton', index: r.index, stride }));
    const results = await this.run(jobs);
    return results.map((result) => ({ outcome: result.outcome, motion: result.motion }));
  }

  private job(genome: Genome, purpose: Purpose): Job {
    return { id: this.nextJob++, genome, purpose, deaths: 0 };
  }

  /** Runs one batch of jobs to completion; results in job order. */
  private async run(jobs: readonly Job[]): Promise<JobResult[]> {
    const results = new Map<number, JobResult>();
    if (!jobs.length) return [];
    await this.start();
    await new Promise<void>((resolve, reject) => {
      this.batch = { queue: [...jobs], results, expected: jobs.length, resolve, reject };
      this.dispatch();
    });
    return jobs.map((j) => results.get(j.id)!);
  }

  private spawn(): Slot {
    const port = this.spawnPort();
    const slot: Slot = { port, ready: false, job: null, engineBytes: null, memoryWaiters: [], startWaiters: [] };
    port.onmessage = (message) => this.handle(slot, message);
    port.ondeath = (reason) => this.workerDied(slot, reason);
    const simulateEngineFailure = this.simulatedEngineFailures > 0;
    if (simulateEngineFailure) this.simulatedEngineFailures--;
    port.postMessage({ type: 'start', engine: this.engine, simd: this.simd, simulateEngineFailure });
    return slot;
  }

  private handle(slot: Slot, message: FromWorker): void {
    if (!this.slots.includes(slot)) return;
    switch (message.type) {
      case 'ready':
        slot.ready = true;
        this.startFailuresInARow = 0;
        this.started?.resolve({ startBodies: message.startBodies, boxes: message.boxes, seat: message.seat });
        this.dispatch();
        return;
      case 'start-info':
        slot.startWaiters.shift()?.({ startBodies: message.startBodies, boxes: message.boxes, seat: message.seat });
        return;
      case 'engine-error':
        this.workerDied(slot, `a physics worker could not start its engine: ${message.message}`);
        return;
      case 'result': {
        const batch = this.batch;
        if (message.token !== this.token || !batch || slot.job?.request !== message.request) return; // stale
        const motion = { frames: message.frames, frameCount: message.frameCount };
        batch.results.set(message.id, { outcome: message.outcome, motion, ...(message.report ? { report: message.report } : {}) });
        this.steps += message.steps;
        this.onProgress(batch.results.size, batch.expected);
        return;
      }
      case 'done':
        slot.engineBytes = message.engineBytes;
        if (message.token !== this.token || slot.job?.request !== message.request) return; // stale
        slot.job = null;
        this.dispatch();
        return;
      case 'evaluation-error': {
        if (message.token !== this.token || slot.job?.request !== message.request) return; // stale
        this.abandonBatch(new EvaluationError(`the evaluation of ${describe(slot.job.job)} failed: ${message.message}`));
        return;
      }
      case 'memory':
        slot.memoryWaiters.shift()?.({ heapBytes: message.heapBytes, engineBytes: message.engineBytes });
        return;
      default: {
        const never: never = message;
        throw new Error(`unknown worker message ${JSON.stringify(never)}`);
      }
    }
  }

  /** Gives every idle, ready worker the next queued job; resolves the batch when all are back. */
  private dispatch(): void {
    const batch = this.batch;
    if (!batch) return;
    if (batch.results.size === batch.expected) {
      this.batch = null;
      batch.resolve();
      return;
    }
    for (const slot of this.slots) {
      if (!slot.ready || slot.job || !batch.queue.length) continue;
      const job = batch.queue.shift()!;
      const request = this.nextRequest++;
      slot.job = { job, request };
      slot.port.postMessage({
        type: 'evaluate',
        token: this.token,
        request,
        burst: this.burst,
        propagation: this.propagation,
        task: this.task,
        strength: this.strength,
        jobs: [
          {
            id: job.id,
            genome: [...job.genome],
            ...(job.purpose.kind === 'probe' ? { probe: job.purpose.probe } : {}),
            recording:
              job.purpose.kind === 'record'
                ? job.purpose.recording
                : { stride: job.purpose.kind === 'skeleton' ? job.purpose.stride : 0, holdSeconds: 0, exact: false },
          },
        ],
      });
    }
  }

  /** Replaces a worker that died or failed to start, and queues its job again (within the bounds). */
  private workerDied(slot: Slot, reason: string): void {
    const i = this.slots.indexOf(slot);
    if (i < 0) return; // already replaced
    this.retire(slot);
    if (!slot.ready && ++this.startFailuresInARow >= MAX_ENGINE_START_FAILURES) {
      this.giveUp(
        new EngineStartError(`the physics engine could not start in ${MAX_ENGINE_START_FAILURES} workers in a row (last: ${reason})`),
      );
      return;
    }
    this.restarts++;
    this.slots[i] = this.spawn();
    const lost = slot.job?.job;
    const batch = this.batch;
    let runAgain = false;
    if (lost && batch) {
      if (++lost.deaths >= MAX_JOB_ATTEMPTS) {
        this.abandonBatch(new EvaluationError(`${describe(lost)} was lost with ${lost.deaths} physics workers in a row (last: ${reason})`));
      } else {
        batch.queue.unshift(lost);
        runAgain = true;
      }
    }
    this.onWorkerLost(reason, runAgain);
    this.dispatch();
  }

  /** Ends a worker and answers its pending memory requests with no figures. */
  private retire(slot: Slot): void {
    slot.port.onmessage = null;
    slot.port.ondeath = null;
    slot.port.terminate();
    for (const waiter of slot.memoryWaiters.splice(0)) waiter(NO_MEMORY);
    for (const waiter of slot.startWaiters.splice(0)) waiter(null);
  }

  /** The engine cannot start: every worker ends, and the start and the batch fail with `error`. */
  private giveUp(error: EngineStartError): void {
    for (const slot of this.slots) this.retire(slot);
    this.slots = [];
    const started = this.started;
    this.started = null;
    started?.reject(error);
    this.abandonBatch(error);
  }

  /**
   * Fails the batch in progress. The token changes and every worker counts as idle, so replies
   * to the abandoned jobs (still on their way) are dropped; a worker still busy with one simply
   * takes its next job after it.
   */
  private abandonBatch(error: Error): void {
    this.token++;
    for (const slot of this.slots) slot.job = null;
    const batch = this.batch;
    this.batch = null;
    batch?.reject(error);
  }
}
