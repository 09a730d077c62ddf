// Entry of a Node pool worker thread: registers tsx's loader in this thread, then runs the
// TypeScript worker (worker threads do not inherit the CLI's loader).
import { register } from 'tsx/esm/api';

register();
await import('./poolWorker.ts');
