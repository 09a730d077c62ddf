/**
 * `npm run queue -- status --queue redis://HOST:PORT[/DB]`
 * What the evaluation queue holds and who serves it: jobs waiting, active, completed and failed
 * (finished jobs are kept up to a count and an age, src/cli/queueJobs.ts), and the workers
 * connected (BullMQ's getWorkers) with the evaluations each has served.
 */
import { Queue } from 'bullmq';
import { UsageError, describeOptions, parseArgs, runMain } from './args';
import { checkReachable } from './queueEvaluator';
import { QUEUE_NAME, REFERENCE_KEY, SERVED_KEY, commandConnection, connectionOptions, parseQueueUrl } from './queueJobs';

const OPTIONS = [{ name: 'queue', kind: 'value', value: 'redis://HOST:PORT[/DB]', description: 'the Redis of the queue' }] as const;
const USAGE = `usage: npm run queue -- status --queue URL\n${describeOptions([], OPTIONS)}`;

runMain(USAGE, async () => {
  const [command, ...rest] = process.argv.slice(2);
  if (command !== 'status') throw new UsageError(`expected a command (status), got ${command === undefined ? 'none' : `"${command}"`}`);
  const args = parseArgs(rest, [], OPTIONS);
  const address = parseQueueUrl(args.values.get('queue'));
  await checkReachable(address);
  const queue = new Queue(QUEUE_NAME, { connection: connectionOptions(address) });
  const commands = commandConnection(address);
  try {
    const counts = await queue.getJobCounts('waiting', 'active', 'completed', 'failed', 'delayed');
    const workers = await queue.getWorkers();
    const served = await commands.hgetall(SERVED_KEY);
    const references = await commands.hgetall(REFERENCE_KEY);
    console.log(`queue ${QUEUE_NAME} at ${address.shown}`);
    console.log(
      `jobs: ${counts.waiting ?? 0} waiting, ${counts.active ?? 0} active, ${counts.completed ?? 0} completed (kept), ` +
        `${counts.failed ?? 0} failed (kept), ${counts.delayed ?? 0} delayed`,
    );
    console.log(`workers connected: ${workers.length}`);
    for (const w of workers) {
      // BullMQ names a worker's connection `<prefix>:<queue>:w:<worker name>`.
      const name = /:w:(.*)$/.exec(w.rawname ?? '')?.[1] ?? '(unnamed)';
      console.log(`  ${name} at ${w.addr ?? '?'}, connected ${w.age ?? '?'} s, ${served[name] ?? 0} evaluations served`);
    }
    // What workers compare themselves with: a coordinator's reference outcome per build and model.
    console.log(`references published: ${Object.keys(references).length}`);
    for (const [field, hash] of Object.entries(references).sort()) {
      const [build, fingerprint] = field.split(' ');
      console.log(`  ${build}, model ${fingerprint}: outcome hash ${hash}`);
    }
  } finally {
    await queue.close();
    commands.disconnect();
  }
});
