/**
 * The page's evaluator: sends a generation's skeletons to the physics worker and collects
 * results and pose frames. If the worker dies (an error escapes it, or it is terminated), a new
 * worker is started and the same request is sent again, so no generation is lost.
 */
import type { EvaluationOutcome, EvaluationRequest, Evaluator } from '../core/run';
import type { BurstSettings } from '../core/genome';
import type { Propagation } from '../core/settings';
import type { FitnessBoxes } from '../core/fitness';
import type { BodyPose } from '../core/skeleton';
import type { FromWorker, ToWorker } from '../worker/protocol';

export interface RecordedMotion {
  /** frameCount × 16 bodies × 7 floats, one frame per `frameStride` physics steps. */
  readonly frames: Float32Array;
  readonly frameCount: number;
}

export interface StartInfo {
  readonly startBodies: readonly BodyPose[];
  readonly boxes: FitnessBoxes;
}

interface Pending {
  readonly request: number;
  readonly message: ToWorker;
  readonly expected: number;
  readonly results: Map<number, EvaluationOutcome>;
  readonly resolve: (r: Map<number, EvaluationOutcome>) => void;
  readonly reject: (e: Error) => void;
}

export class WorkerEvaluator implements Evaluator {
  private worker: Worker | null = null;
  private ready: Promise<StartInfo> | null = null;
  private token = 1;
  private nextRequest = 1;
  private pending: Pending | null = null;
  /** Times the worker was replaced after dying. */
  restarts = 0;
  /** Frames of the last evaluation of each skeleton index. */
  readonly motions = new Map<number, RecordedMotion>();
  burst: BurstSettings;
  propagation: Propagation;
  frameStride = 1;
  onWorkerLost: (reason: string) => void = () => {};
  onResult: (index: number, outcome: EvaluationOutcome) => void = () => {};

  constructor(burst: BurstSettings, propagation: Propagation) {
    this.burst = burst;
    this.propagation = propagation;
  }

  /** Starts the worker (if needed) and resolves with the seated start state. */
  start(): Promise<StartInfo> {
    if (this.ready) return this.ready;
    const worker = new Worker(new URL('../worker/physics.worker.ts', import.meta.url), { type: 'module' });
    this.worker = worker;
    this.ready = new Promise<StartInfo>((resolve) => {
      worker.onmessage = (event: MessageEvent<FromWorker>) => {
        const msg = event.data;
        if (msg.type === 'ready') resolve({ startBodies: msg.startBodies, boxes: msg.boxes });
        else this.handle(msg);
      };
    });
    worker.onerror = (event) => {
      event.preventDefault();
      this.workerDied(`the physics worker crashed (${event.message || 'error'})`);
    };
    worker.onmessageerror = () => this.workerDied('the physics worker sent an unreadable message');
    return this.ready;
  }

  private handle(msg: FromWorker): void {
    switch (msg.type) {
      case 'ready':
        return;
      case 'result': {
        const p = this.pending;
        if (msg.token !== this.token || !p || msg.request !== p.request) return; // stale reply
        this.motions.set(msg.index, { frames: msg.frames, frameCount: msg.frameCount });
        p.results.set(msg.index, msg.outcome);
        this.onResult(msg.index, msg.outcome);
        return;
      }
      case 'done': {
        const p = this.pending;
        if (msg.token !== this.token || !p || msg.request !== p.request) return;
        this.pending = null;
        p.resolve(p.results);
        return;
      }
      case 'error': {
        const p = this.pending;
        if (msg.token !== this.token || !p) return;
        this.pending = null;
        p.reject(new Error(msg.message));
        return;
      }
      default: {
        const never: never = msg;
        throw new Error(`unknown worker message ${JSON.stringify(never)}`);
      }
    }
  }

  /** Replaces a dead worker and re-sends the request it was working on. */
  private workerDied(reason: string): void {
    this.worker?.terminate();
    this.worker = null;
    this.ready = null;
    this.restarts++;
    this.onWorkerLost(reason);
    const p = this.pending;
    void this.start().then(() => {
      if (p && this.pending === p) {
        p.results.clear();
        this.worker!.postMessage(p.message);
      }
    });
  }

  /** Test hook: terminate the worker as if it had been killed. */
  kill(): void {
    this.workerDied('the physics worker was terminated');
  }

  /** Test hook: make the worker throw inside its handler (like a WASM trap). */
  crash(): void {
    this.worker?.postMessage({ type: 'crash' } satisfies ToWorker);
  }

  /** Drops every reply still on its way (after a reset). */
  invalidate(): void {
    this.token++;
    const p = this.pending;
    this.pending = null;
    p?.reject(new Error('cancelled'));
  }

  async evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    if (!requests.length) return [];
    await this.start();
    const request = this.nextRequest++;
    const message: ToWorker = {
      type: 'evaluate',
      token: this.token,
      request,
      burst: this.burst,
      propagation: this.propagation,
      jobs: requests.map((r) => ({ index: r.index, genome: [...r.genome] })),
      frameStride: this.frameStride,
    };
    const results = await new Promise<Map<number, EvaluationOutcome>>((resolve, reject) => {
      this.pending = { request, message, expected: requests.length, results: new Map(), resolve, reject };
      this.worker!.postMessage(message);
    });
    return requests.map((r) => results.get(r.index)!);
  }

  dispose(): void {
    this.invalidate();
    this.worker?.terminate();
    this.worker = null;
    this.ready = null;
  }
}
