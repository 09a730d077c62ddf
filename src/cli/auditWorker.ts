/** A worker thread of `npm run physics-audit`: runs the audit tasks it is sent, one at a time. */
import { parentPort } from 'node:worker_threads';
import { loadRapier } from '../physics/rapier';
import { settleSeatedStart } from '../physics/evaluate';
import { runAuditTask } from './auditTasks';
import type { AuditTask } from './auditTasks';

const port = parentPort!;
const rapier = await loadRapier();
const start = settleSeatedStart(rapier);
port.on('message', (message: { id: number; task: AuditTask }) => {
  port.postMessage({ id: message.id, result: runAuditTask(rapier, start, message.task) });
});
port.postMessage({ ready: true });
