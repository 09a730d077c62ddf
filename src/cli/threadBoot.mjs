// Entry of a Node worker thread running TypeScript: registers tsx's loader in this thread (worker
// threads do not inherit the CLI's loader), then imports the module named in workerData.entry.
import { workerData } from 'node:worker_threads';
import { register } from 'tsx/esm/api';

register();
await import(workerData.entry);
