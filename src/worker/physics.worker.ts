/// <reference lib="webworker" />
/** The page's physics worker (a module web worker): the shared worker side on the worker's own port. */
import type { ToWorker } from './protocol';
import { serveEvaluations } from './serve';

const scope = self as unknown as DedicatedWorkerGlobalScope;

serveEvaluations({
  post: (message, transfer = []) => scope.postMessage(message, transfer),
  listen: (handler) => {
    scope.onmessage = (event: MessageEvent<ToWorker>) => handler(event.data);
  },
  // Browsers do not tell a worker its own heap.
  heapBytes: () => null,
});
