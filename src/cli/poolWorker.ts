/** A worker thread of the command line's evaluator pool: the shared worker side on its parent port. */
import { getHeapStatistics } from 'node:v8';
import { parentPort } from 'node:worker_threads';
import type { ToWorker } from '../worker/protocol';
import { serveEvaluations } from '../worker/serve';

const port = parentPort!;

serveEvaluations({
  post: (message, transfer) => port.postMessage(message, transfer),
  listen: (handler) => port.on('message', (message: ToWorker) => handler(message)),
  heapBytes: () => {
    // After a full collection when node runs with --expose-gc (the bench does), so the figure is live memory.
    (globalThis as { gc?: () => void }).gc?.();
    return getHeapStatistics().used_heap_size;
  },
});
