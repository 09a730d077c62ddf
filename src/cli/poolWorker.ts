/** A worker_threads worker of the Node evaluator pool: evaluates the genomes it is sent. */
import { getHeapStatistics } from 'node:v8';
import { parentPort, workerData } from 'node:worker_threads';
import { engineHeapBytes, loadRapier } from '../physics/rapier';
import { evaluateGenome, settleSeatedStart, toOutcome } from '../physics/evaluate';
import type { FromPoolWorker, PoolSetup, ToPoolWorker } from './nodePool';

const setup = workerData as PoolSetup;
const port = parentPort!;
const reply = (message: FromPoolWorker) => port.postMessage(message);

loadRapier().then((rapier) => {
  const start = settleSeatedStart(rapier);
  port.on('message', (message: ToPoolWorker) => {
    switch (message.type) {
      case 'evaluate': {
        const r = evaluateGenome(rapier, start, message.genome, { burst: setup.burst, propagation: setup.propagation });
        reply({ type: 'result', id: message.id, index: message.index, steps: r.steps, outcome: toOutcome(r) });
        return;
      }
      case 'memory':
        (globalThis as { gc?: () => void }).gc?.();
        reply({ type: 'memory', heapBytes: getHeapStatistics().used_heap_size, engineBytes: engineHeapBytes() ?? 0 });
        return;
      default: {
        const never: never = message;
        throw new Error(`unknown pool message ${JSON.stringify(never)}`);
      }
    }
  });
  port.postMessage('ready');
});
