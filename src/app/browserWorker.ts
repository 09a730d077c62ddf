/** The page's physics worker (src/worker/physics.worker.ts, a module web worker) as a pool's port. */
import type { WorkerPort } from '../worker/pool';
import type { FromWorker } from '../worker/protocol';

export function browserWorkerPort(): WorkerPort {
  // Vite bundles the worker from this exact `new Worker(new URL(…), { type: 'module' })` form.
  const worker = new Worker(new URL('../worker/physics.worker.ts', import.meta.url), { type: 'module' });
  const port: WorkerPort = {
    postMessage: (message, transfer = []) => worker.postMessage(message, transfer),
    onmessage: null,
    ondeath: null,
    terminate: () => worker.terminate(),
  };
  worker.onmessage = (event: MessageEvent<FromWorker>) => port.onmessage?.(event.data);
  worker.onerror = (event) => {
    // Handled here: the pool replaces the worker, and the page says so.
    event.preventDefault();
    port.ondeath?.(`a physics worker crashed (${event.message || 'error'})`);
  };
  worker.onmessageerror = () => port.ondeath?.('a physics worker sent an unreadable message');
  return port;
}
