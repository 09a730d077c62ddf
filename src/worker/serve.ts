/**
 * The worker side of the protocol (protocol.ts), one implementation for the page's web worker
 * (physics.worker.ts) and the command line's worker threads (src/cli/poolWorker.ts): it starts
 * the engine build it is told to (src/physics/engine.ts, loaded on demand), simulates the jobs
 * it is sent (each in its own Rapier world, restored from the settled seated start) and answers
 * with the outcomes and their packed pose frames.
 */
import { engineHeapBytes } from '../physics/rapier';
import type { Engine } from '../physics/engine';
import { startEngine } from '../physics/engine';
import { toOutcome } from '../physics/evaluate';
import { recordEvaluation } from '../physics/record';
import { runProbe } from '../physics/audit';
import { errorMessage } from '../core/run';
import { encodeFrames, poseList } from '../core/body';
import { FLOOR_SIT } from '../core/task';
import type { EvaluateRequest, FromWorker, StartInfo, ToWorker } from './protocol';
import type { Task } from '../core/task';

/** What a host gives the worker side: its message channel to the pool and its heap figure. */
export interface WorkerEndpoint {
  /** Sends a message to the pool, moving (not copying) the listed buffers. */
  post(message: FromWorker, transfer?: ArrayBuffer[]): void;
  /** Calls `handler` with every message from the pool. */
  listen(handler: (message: ToWorker) => void): void;
  /** The host's JS heap in use (bytes, after a garbage collection where the host allows one), or null. */
  heapBytes(): number | null;
}

/** Answers the pool's messages on `endpoint` until the worker ends. */
export function serveEvaluations(endpoint: WorkerEndpoint): void {
  let engine: Engine | null = null;
  let starting = false;
  endpoint.listen((message) => {
    switch (message.type) {
      case 'start':
        if (starting) return;
        starting = true;
        (message.simulateEngineFailure
          ? Promise.reject(new Error('engine start failure simulated by a test hook'))
          : startEngine(message.engine, message.simd)
        ).then(
          (started) => {
            engine = started;
            endpoint.post({ type: 'ready', engine: started.build, ...startInfo(started, FLOOR_SIT) });
          },
          (e: unknown) => endpoint.post({ type: 'engine-error', message: errorMessage(e) }),
        );
        return;
      case 'evaluate':
        try {
          if (!engine) throw new Error('the physics engine has not started');
          evaluate(endpoint, message, engine);
        } catch (e) {
          endpoint.post({ type: 'evaluation-error', token: message.token, request: message.request, message: errorMessage(e) });
        }
        return;
      case 'start-info':
        if (!engine) throw new Error('the physics engine has not started');
        endpoint.post({ type: 'start-info', ...startInfo(engine, message.task, message.strength) });
        return;
      case 'memory':
        endpoint.post({ type: 'memory', heapBytes: endpoint.heapBytes(), engineBytes: engine ? engineHeapBytes(engine.build) : null });
        return;
      case 'crash':
        // An exception escapes the handler, as from a WASM trap: the host reports the worker dead.
        throw new Error('crash requested by the pool (test hook)');
      default: {
        const never: never = message;
        throw new Error(`unknown message ${JSON.stringify(never)}`);
      }
    }
  });
}

function startInfo(engine: Engine, task: Task, strength = 1): StartInfo {
  const start = engine.startFor(task, strength);
  return { startBodies: poseList(start.bodies), boxes: start.boxes, seat: start.seat };
}

function evaluate(endpoint: WorkerEndpoint, request: EvaluateRequest, engine: Engine): void {
  const options = { burst: request.burst, propagation: request.propagation };
  const start = engine.startFor(request.task, request.strength);
  for (const job of request.jobs) {
    const probed = job.probe ? runProbe(engine.rapier, start, job.genome, options, job.probe) : null;
    const recorded = probed ? null : recordEvaluation(engine.rapier, start, job.genome, { ...options, ...job.recording });
    const result = probed?.result ?? recorded!.result;
    const { frames, frameCount } = encodeFrames(recorded?.poses ?? [], job.recording.exact);
    endpoint.post(
      {
        type: 'result',
        token: request.token,
        request: request.request,
        id: job.id,
        outcome: toOutcome(result),
        steps: result.steps,
        ...(probed ? { report: probed.report } : {}),
        frames,
        frameCount,
      },
      [frames.buffer],
    );
  }
  endpoint.post({ type: 'done', token: request.token, request: request.request, engineBytes: engineHeapBytes(engine.build) });
}
