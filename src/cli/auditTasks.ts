/**
 * The tasks of `npm run physics-audit` as data, so that they can run in worker threads: each is
 * one evaluation of a genome, optionally followed by a hold or a push, or the seated start at rest.
 */
import { Worker } from 'node:worker_threads';
import type { Rapier } from '../physics/rapier';
import type { StartState } from '../physics/evaluate';
import type { EvaluationInvariants, HoldResult, PushDirection } from '../physics/audit';
import { auditEvaluation, holdAfterEvaluation, pushAfterEvaluation, seatedRest } from '../physics/audit';
import type { BurstSettings, Genome } from '../core/genome';
import type { Propagation } from '../core/settings';

interface Common {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
}

export type AuditTask =
  | (Common & { readonly kind: 'evaluate'; readonly genome: Genome })
  | (Common & { readonly kind: 'hold'; readonly genome: Genome; readonly seconds: number })
  | (Common & {
      readonly kind: 'push';
      readonly genome: Genome;
      readonly impulse: number;
      readonly direction: PushDirection;
      readonly settle: number;
      readonly after: number;
    })
  | { readonly kind: 'seated'; readonly seconds: number };

export type AuditTaskResult = EvaluationInvariants | HoldResult | boolean | { driftM: number; energyGainJ: number };

export function runAuditTask(rapier: Rapier, start: StartState, task: AuditTask): AuditTaskResult {
  switch (task.kind) {
    case 'evaluate':
      return auditEvaluation(rapier, start, task.genome, task);
    case 'hold':
      return holdAfterEvaluation(rapier, start, task.genome, task, task.seconds);
    case 'push':
      return pushAfterEvaluation(rapier, start, task.genome, task, task);
    case 'seated':
      return seatedRest(rapier, start, task.seconds);
    default: {
      const never: never = task;
      throw new Error(`unknown audit task ${JSON.stringify(never)}`);
    }
  }
}

/** Runs tasks on `count` worker threads, results in task order; `onDone` counts progress. */
export async function runAuditTasks(tasks: readonly AuditTask[], count: number, onDone?: (done: number) => void): Promise<AuditTaskResult[]> {
  const results: AuditTaskResult[] = new Array(tasks.length);
  let next = 0;
  let done = 0;
  const workers = Array.from(
    { length: Math.max(1, Math.min(count, tasks.length)) },
    () => new Worker(new URL('./threadBoot.mjs', import.meta.url), { workerData: { entry: new URL('./auditWorker.ts', import.meta.url).href } }),
  );
  try {
    await Promise.all(
      workers.map(
        (w) =>
          new Promise<void>((resolve, reject) => {
            const send = () => {
              if (next >= tasks.length) return resolve();
              const id = next++;
              w.postMessage({ id, task: tasks[id] });
            };
            w.on('message', (m: { ready?: true; id?: number; result?: AuditTaskResult }) => {
              if (m.ready) return send();
              results[m.id!] = m.result!;
              onDone?.(++done);
              send();
            });
            w.once('error', reject);
            w.once('exit', (code) => code !== 0 && reject(new Error(`an audit worker exited with code ${code}`)));
          }),
      ),
    );
  } finally {
    await Promise.all(workers.map((w) => w.terminate()));
  }
  return results;
}
