/** A worker_threads worker of the Node evaluator pool: evaluates the genomes it is sent. */
import { parentPort, workerData } from 'node:worker_threads';
import { loadRapier } from '../physics/rapier';
import { evaluateGenome, settleSeatedStart, toOutcome } from '../physics/evaluate';
import type { PoolJob, PoolReply, PoolSetup } from './nodePool';

const setup = workerData as PoolSetup;
const port = parentPort!;

loadRapier().then((rapier) => {
  const start = settleSeatedStart(rapier);
  port.on('message', (job: PoolJob) => {
    const r = evaluateGenome(rapier, start, job.genome, { burst: setup.burst, propagation: setup.propagation });
    const reply: PoolReply = {
      id: job.id,
      index: job.index,
      steps: r.steps,
      outcome: toOutcome(r),
    };
    port.postMessage(reply);
  });
  port.postMessage('ready');
});
