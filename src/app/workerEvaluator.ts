/**
 * The page's evaluator: a pool of physics workers (one per core by default). A generation's
 * skeletons go, one job at a time, to whichever worker is free; results and pose frames come
 * back keyed by skeleton index, so the run is the same whatever the pool size. If a worker dies
 * (an error escapes it, or it is terminated), a new one takes its place and its job is sent
 * again: no generation is lost.
 */
import type { EvaluationOutcome, EvaluationRequest, Evaluator } from '../core/run';
import type { BurstSettings } from '../core/genome';
import type { Propagation } from '../core/settings';
import type { FitnessBoxes } from '../core/fitness';
import type { BodyPose } from '../core/skeleton';
import type { EvaluateRequest, FromWorker, ToWorker } from '../worker/protocol';

export interface RecordedMotion {
  /** frameCount × 16 bodies × 7 floats, one frame per `frameStride` physics steps. */
  readonly frames: Float32Array;
  readonly frameCount: number;
}

export interface StartInfo {
  readonly startBodies: readonly BodyPose[];
  readonly boxes: FitnessBoxes;
}

interface Job {
  readonly index: number;
  readonly genome: readonly number[];
}

interface Batch {
  readonly queue: Job[];
  readonly results: Map<number, EvaluationOutcome>;
  readonly expected: number;
  readonly resolve: () => void;
  readonly reject: (e: Error) => void;
}

interface Slot {
  worker: Worker;
  ready: Promise<StartInfo>;
  /** The job this worker is simulating and the request id it was sent with. */
  job: { job: Job; request: number } | null;
  /** The worker's Rapier WASM heap (bytes) as of its last finished request. */
  engineBytes: number | null;
}

export class WorkerEvaluator implements Evaluator {
  private slots: Slot[] = [];
  private token = 1;
  private nextRequest = 1;
  private batch: Batch | null = null;
  /** Times a worker was replaced after dying. */
  restarts = 0;
  /** Frames of the last evaluation of each skeleton index. */
  readonly motions = new Map<number, RecordedMotion>();
  burst: BurstSettings;
  propagation: Propagation;
  frameStride = 1;
  readonly size: number;
  onWorkerLost: (reason: string) => void = () => {};

  constructor(burst: BurstSettings, propagation: Propagation, size: number) {
    this.burst = burst;
    this.propagation = propagation;
    this.size = Math.max(1, size);
  }

  private spawn(): Slot {
    const worker = new Worker(new URL('../worker/physics.worker.ts', import.meta.url), { type: 'module' });
    let resolveReady!: (s: StartInfo) => void;
    const slot: Slot = { worker, ready: new Promise<StartInfo>((r) => (resolveReady = r)), job: null, engineBytes: null };
    worker.onmessage = (event: MessageEvent<FromWorker>) => {
      const msg = event.data;
      if (msg.type === 'ready') resolveReady({ startBodies: msg.startBodies, boxes: msg.boxes });
      else this.handle(slot, msg);
    };
    worker.onerror = (event) => {
      event.preventDefault();
      this.workerDied(slot, `a physics worker crashed (${event.message || 'error'})`);
    };
    worker.onmessageerror = () => this.workerDied(slot, 'a physics worker sent an unreadable message');
    return slot;
  }

  /** Starts the pool (if needed) and resolves with the seated start state. */
  start(): Promise<StartInfo> {
    while (this.slots.length < this.size) this.slots.push(this.spawn());
    return this.slots[0]!.ready;
  }

  private handle(slot: Slot, msg: FromWorker): void {
    switch (msg.type) {
      case 'ready':
        return;
      case 'result': {
        const b = this.batch;
        if (msg.token !== this.token || !b || slot.job?.request !== msg.request) return; // stale reply
        this.motions.set(msg.index, { frames: msg.frames, frameCount: msg.frameCount });
        b.results.set(msg.index, msg.outcome);
        return;
      }
      case 'done': {
        slot.engineBytes = msg.engineBytes;
        if (msg.token !== this.token || slot.job?.request !== msg.request) return;
        slot.job = null;
        this.dispatch();
        return;
      }
      case 'error': {
        const b = this.batch;
        if (msg.token !== this.token || !b) return;
        this.batch = null;
        b.reject(new Error(msg.message));
        return;
      }
      default: {
        const never: never = msg;
        throw new Error(`unknown worker message ${JSON.stringify(never)}`);
      }
    }
  }

  /** Gives every idle, ready worker the next queued job; resolves the batch when all are back. */
  private dispatch(): void {
    const b = this.batch;
    if (!b) return;
    if (b.results.size === b.expected) {
      this.batch = null;
      b.resolve();
      return;
    }
    for (const slot of this.slots) {
      if (slot.job || !b.queue.length) continue;
      const job = b.queue.shift()!;
      const request = this.nextRequest++;
      slot.job = { job, request };
      void slot.ready.then(() => {
        if (this.slots.includes(slot) && slot.job?.request === request) slot.worker.postMessage(this.message(job, request));
      });
    }
  }

  private message(job: Job, request: number): EvaluateRequest {
    return {
      type: 'evaluate',
      token: this.token,
      request,
      burst: this.burst,
      propagation: this.propagation,
      jobs: [{ index: job.index, genome: [...job.genome] }],
      frameStride: this.frameStride,
    };
  }

  /** Replaces a dead worker and queues again the job it was working on. */
  private workerDied(slot: Slot, reason: string): void {
    const i = this.slots.indexOf(slot);
    if (i < 0) return;
    slot.worker.terminate();
    this.restarts++;
    this.slots[i] = this.spawn();
    if (slot.job && this.batch) this.batch.queue.unshift(slot.job.job);
    this.onWorkerLost(reason);
    this.dispatch();
  }

  /** Each worker's Rapier WASM heap in bytes (null until it has finished a request). */
  engineHeapBytes(): (number | null)[] {
    return this.slots.map((s) => s.engineBytes);
  }

  /** Test hook: terminate a worker as if it had been killed. */
  kill(): void {
    const slot = this.slots.find((s) => s.job) ?? this.slots[0];
    if (slot) this.workerDied(slot, 'a physics worker was terminated');
  }

  /** Test hook: make a worker throw inside its handler (like a WASM trap). */
  crash(): void {
    (this.slots.find((s) => s.job) ?? this.slots[0])?.worker.postMessage({ type: 'crash' } satisfies ToWorker);
  }

  /** Drops every reply still on its way (after a reset). */
  invalidate(): void {
    this.token++;
    for (const s of this.slots) s.job = null;
    const b = this.batch;
    this.batch = null;
    b?.reject(new Error('cancelled'));
  }

  /** Batches run one after another: the run's generations and the page's export recordings. */
  private queue: Promise<unknown> = Promise.resolve();

  evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    const run = this.queue.then(() => this.evaluateNow(requests));
    this.queue = run.catch(() => undefined);
    return run;
  }

  /** Simulates one genome again with frames at `stride` steps, for export (index -1 is private). */
  async record(genome: readonly number[], stride: number): Promise<{ outcome: EvaluationOutcome; motion: RecordedMotion }> {
    const run = this.queue.then(async () => {
      const saved = this.frameStride;
      this.frameStride = stride;
      try {
        const [outcome] = await this.evaluateNow([{ index: -1, genome }]);
        const motion = this.motions.get(-1)!;
        this.motions.delete(-1);
        return { outcome: outcome!, motion };
      } finally {
        this.frameStride = saved;
      }
    });
    this.queue = run.catch(() => undefined);
    return run;
  }

  private async evaluateNow(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    if (!requests.length) return [];
    await this.start();
    const results = new Map<number, EvaluationOutcome>();
    await new Promise<void>((resolve, reject) => {
      this.batch = {
        queue: requests.map((r) => ({ index: r.index, genome: r.genome })),
        results,
        expected: requests.length,
        resolve,
        reject,
      };
      this.dispatch();
    });
    return requests.map((r) => results.get(r.index)!);
  }
}
