/// <reference lib="webworker" />
/** Physics worker: one Rapier world per skeleton evaluation, results and frames back to the page. */
import { engineHeapBytes, loadRapier } from '../physics/rapier';
import type { StartState } from '../physics/evaluate';
import { evaluateGenome, settleSeatedStart, toOutcome } from '../physics/evaluate';
import type { Rapier } from '../physics/rapier';
import { BODY_BONES } from '../core/skeleton';
import type { EvaluateRequest, FromWorker, ToWorker } from './protocol';
import { FLOATS_PER_BODY } from './protocol';

const scope = self as unknown as DedicatedWorkerGlobalScope;
let engine: { rapier: Rapier; start: StartState } | null = null;

function post(message: FromWorker, transfer: Transferable[] = []): void {
  scope.postMessage(message, transfer);
}

function evaluate(req: EvaluateRequest, rapier: Rapier, start: StartState): void {
  const frameFloats = BODY_BONES.length * FLOATS_PER_BODY;
  for (const job of req.jobs) {
    const chunks: Float32Array[] = [];
    let frameCount = 0;
    const outcome = evaluateGenome(rapier, start, job.genome, {
      burst: req.burst,
      propagation: req.propagation,
      observer:
        req.frameStride > 0
          ? (step, sw) => {
              if (step % req.frameStride !== 0) return;
              const frame = new Float32Array(frameFloats);
              let o = 0;
              for (const name of BODY_BONES) {
                const body = sw.bodies.get(name)!;
                const t = body.translation();
                const r = body.rotation();
                frame[o++] = t.x;
                frame[o++] = t.y;
                frame[o++] = t.z;
                frame[o++] = r.x;
                frame[o++] = r.y;
                frame[o++] = r.z;
                frame[o++] = r.w;
              }
              chunks.push(frame);
              frameCount++;
            }
          : undefined,
    });
    const frames = new Float32Array(frameCount * frameFloats);
    chunks.forEach((c, i) => frames.set(c, i * frameFloats));
    post(
      {
        type: 'result',
        token: req.token,
        request: req.request,
        index: job.index,
        outcome: toOutcome(outcome),
        frames,
        frameCount,
      },
      [frames.buffer],
    );
  }
  post({ type: 'done', token: req.token, request: req.request, engineBytes: engineHeapBytes() });
}

scope.onmessage = (event: MessageEvent<ToWorker>) => {
  const msg = event.data;
  switch (msg.type) {
    case 'evaluate': {
      if (!engine) throw new Error('physics engine not ready');
      try {
        evaluate(msg, engine.rapier, engine.start);
      } catch (e) {
        post({ type: 'error', token: msg.token, message: e instanceof Error ? e.message : String(e) });
      }
      return;
    }
    case 'crash':
      // Simulates a WASM trap: an exception escapes the handler and the page sees onerror.
      throw new Error('crash requested by the page (test hook)');
    default: {
      const never: never = msg;
      throw new Error(`unknown message ${JSON.stringify(never)}`);
    }
  }
};

loadRapier().then((rapier) => {
  const start = settleSeatedStart(rapier);
  engine = { rapier, start };
  post({ type: 'ready', startBodies: BODY_BONES.map((n) => start.bodies.get(n)!), boxes: start.boxes });
});
