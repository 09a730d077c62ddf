/**
 * The queue tier: evaluations through BullMQ on a redis-server of the test's own, served by real
 * `npm run worker` processes. A run through the queue writes the local pool's run file byte for
 * byte; a run sent again is not simulated again; a worker killed mid-evaluation loses nothing;
 * malformed jobs are refused with a message (tests/queueFaults.test.ts has the rest).
 */
import { FLOOR_SIT } from '../src/core/task';
import { mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Queue, QueueEvents, Worker } from 'bullmq';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { DEFAULT_BURST, genomeLength } from '../src/core/body';
import { SIMD_ENGINE } from '../src/core/run';
import type { EvaluationJobData, EvaluationJobResult } from '../src/cli/queueJobs';
import {
  JOB_FORMAT,
  MalformedJobError,
  PASSWORD_VARIABLE,
  QUEUE_NAME,
  REFERENCE_KEY,
  decodeExact,
  encodeExact,
  genomeHash,
  modelFingerprint,
  outcomeHash,
  parseQueueUrl,
  referenceField,
  referenceGenome,
  validateJob,
} from '../src/cli/queueJobs';
import { UsageError } from '../src/cli/args';
import { QueueEvaluator, TEST_CORRUPT_JOB_VARIABLE } from '../src/cli/queueEvaluator';
import type { RedisServer, Watched } from './redisServer';
import { TINY, command, runCommand, startRedis, startWorker, stopWorker } from './redisServer';

const FINGERPRINT = modelFingerprint(DEFAULT_BURST, 'subtree', FLOOR_SIT, 1);

describe('job payloads', () => {
  it('numbers travel exactly, -0, NaN and the infinities included', () => {
    const value = { a: [-0, 0, Number.NaN, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY, 0.1 + 0.2, 5e-324] };
    const back = decodeExact(encodeExact(value)) as typeof value;
    expect(Object.is(back.a[0], -0)).toBe(true);
    expect(Object.is(back.a[1], 0)).toBe(true);
    expect(back.a.slice(2)).toEqual(value.a.slice(2));
    expect(genomeHash([-0])).not.toBe(genomeHash([0]));
  });

  it('reads redis:// and rediss:// URLs and never shows the password', () => {
    const a = parseQueueUrl('redis://:s3cret@10.0.0.5:6380/2');
    expect(a).toMatchObject({ host: '10.0.0.5', port: 6380, db: 2, password: 's3cret', tls: false });
    expect(a.shown).toBe('redis://:***@10.0.0.5:6380/2');
    expect(parseQueueUrl('rediss://cache.example').tls).toBe(true);
    expect(parseQueueUrl('rediss://cache.example').port).toBe(6379);
    process.env[PASSWORD_VARIABLE] = 'fromenv';
    try {
      expect(parseQueueUrl('redis://127.0.0.1:7000').password).toBe('fromenv');
      expect(parseQueueUrl('redis://127.0.0.1:7000').shown).toBe('redis://127.0.0.1:7000');
    } finally {
      delete process.env[PASSWORD_VARIABLE];
    }
    expect(() => parseQueueUrl('http://x:1')).toThrowError(/expected a redis:\/\/ or rediss:\/\/ URL, got http:\/\/x:1/);
    expect(() => parseQueueUrl('redis://:pw@host/abc')).toThrowError(UsageError);
    expect(() => parseQueueUrl('redis://:pw@host/abc')).toThrowError('the database of redis://:***@host/abc must be a number, got "abc"');
  });

  const base: EvaluationJobData = {
    format: JOB_FORMAT,
    run: 'test',
    generation: 1,
    index: 0,
    build: SIMD_ENGINE,
    fingerprint: FINGERPRINT,
    reference: 'none',
    burst: DEFAULT_BURST,
    propagation: 'subtree',
    task: FLOOR_SIT,
    strength: 1,
    genome: encodeExact(referenceGenome(DEFAULT_BURST)),
  };
  const withGene = (i: number, v: number) => {
    const g = referenceGenome(DEFAULT_BURST);
    g[i] = v;
    return { ...base, genome: encodeExact(g) };
  };

  it.each([
    ['a short genome', { ...base, genome: encodeExact([1, 2, 3]) }, `the genome has 3 genes; expected ${genomeLength(DEFAULT_BURST)}`],
    ['a NaN gene', withGene(4, Number.NaN), 'gene 5 is not a finite number (NaN)'],
    ['an infinite gene', withGene(0, Number.POSITIVE_INFINITY), 'gene 1 is not a finite number (Infinity)'],
    ['a gene outside its interval', withGene(0, 99), 'gene 1 is 99, outside its interval [0, 0.3]'],
    ['an unknown build', { ...base, build: 'rapier-9.9' }, 'unknown engine build "rapier-9.9"'],
    ['an unknown propagation', { ...base, propagation: 'sideways' as never }, 'unknown propagation "sideways"'],
  ])('refuses %s, saying what is wrong', (_what, data, message) => {
    expect(() => validateJob(data)).toThrowError(MalformedJobError);
    expect(() => validateJob(data)).toThrowError(message);
  });

  it('the queue commands name a bad option in one line, exit code 2', async () => {
    const cases: [string, string[], string][] = [
      ['evolve', ['--queue', 'redis://127.0.0.1:1', '--workers', '2'], '--workers: the local pool is not used with --queue'],
      ['queueWorker', [], '--queue needs a Redis URL (redis://HOST:PORT[/DB])'],
      ['queueWorker', ['--queue', 'redis://127.0.0.1:1', '--concurrency', '0'], '--concurrency: expected an integer from 1 to 64, got "0"'],
      ['queue', [], 'expected a command (status), got none'],
    ];
    for (const [entry, args, message] of cases) {
      const { code, stderr } = await runCommand(entry, args);
      expect(code, entry).toBe(2);
      expect(stderr.split('\n'), stderr).toHaveLength(2);
      expect(stderr.startsWith(`error: ${message}`), stderr).toBe(true);
      expect(stderr.endsWith(' (run with --help for the options)\n'), stderr).toBe(true);
    }
  });

  it('accepts a well-formed job and gives back its genome', () => {
    expect(validateJob(base)).toEqual(referenceGenome(DEFAULT_BURST));
  });
});

describe('runs through the queue with two worker processes', () => {
  let redis: RedisServer;
  let workers: Watched[];
  let dir: string;

  beforeAll(async () => {
    redis = await startRedis();
    dir = mkdtempSync(join(tmpdir(), 'standup-queue-'));
    workers = [startWorker(redis.url), startWorker(redis.url)];
    await Promise.all(workers.map((w) => w.line(/^worker .*: serving /)));
  });

  afterAll(async () => {
    await Promise.all((workers ?? []).map(stopWorker));
    await redis?.stop();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  it.each([
    ['paper', 1],
    ['paper', 2],
    ['cmaes', 1],
    ['cmaes', 2],
  ])('strategy %s, seed %i: the run file is the local pool’s, byte for byte', async (strategy, seed) => {
    const settings = ['--strategy', strategy, '--seed', String(seed), ...TINY];
    const local = join(dir, `${strategy}-${seed}-pool.json`);
    const queued = join(dir, `${strategy}-${seed}-queue.json`);
    const pool = await runCommand('evolve', [...settings, '--workers', '2', '--out', local]);
    expect(pool.code, pool.stderr).toBe(0);
    const queue = await runCommand('evolve', [...settings, '--queue', redis.url, '--out', queued]);
    expect(queue.code, queue.stderr).toBe(0);
    expect(readFileSync(queued).equals(readFileSync(local))).toBe(true);
    // Both workers served this run's jobs: ids named after the run's seed, generation and skeleton.
    const runJobs = new RegExp(`^finished seed${seed}-[0-9a-f]{12}\\.g[12]\\.s[1-4]$`, 'm');
    for (const w of workers) expect(w.stdout()).toMatch(/^finished seed\d+-/m);
    expect(workers.some((w) => runJobs.test(w.stdout()))).toBe(true);
  });

  it("an experiment through the queue, several runs at once, gives the local pool's run files, table and JSON", async () => {
    const args = ['--seeds', '1..2', '--strategy', 'paper,cmaes', '--population', '3', '--max-evaluations', '6', '--json', '--quiet'];
    const runs = (where: string) => {
      const runsDir = join(dir, `experiment-${where}`);
      mkdirSync(runsDir);
      return runsDir;
    };
    const [poolDir, queueDir] = [runs('pool'), runs('queue')];
    const pool = await runCommand('experiment', [...args, '--workers', '2', '--runs-dir', poolDir]);
    expect(pool.code, pool.stderr).toBe(0);
    const queue = await runCommand('experiment', [...args, '--queue', redis.url, '--concurrent-runs', '4', '--runs-dir', queueDir]);
    expect(queue.code, queue.stderr).toBe(0);
    expect(queue.stderr).toMatch(/4 runs at once, through the queue at redis:\/\/127\.0\.0\.1:\d+/);
    const report = (stdout: string) => {
      const r = JSON.parse(stdout);
      for (const strategy of r.strategies) delete strategy.wallSeconds;
      return r;
    };
    expect(report(queue.stdout)).toEqual(report(pool.stdout));
    const files = readdirSync(poolDir).sort();
    expect(files).toHaveLength(4);
    for (const file of files) expect(readFileSync(join(queueDir, file)).equals(readFileSync(join(poolDir, file))), file).toBe(true);
  });

  it('a run sent again is the same jobs: nothing is simulated again, the same run file', async () => {
    const again = join(dir, 'paper-1-again.json');
    const startedBefore = workers.map((w) => w.stdout().match(/^started /gm)?.length ?? 0);
    const queue = await runCommand('evolve', ['--strategy', 'paper', '--seed', '1', ...TINY, '--queue', redis.url, '--out', again]);
    expect(queue.code, queue.stderr).toBe(0);
    expect(readFileSync(again).equals(readFileSync(join(dir, 'paper-1-pool.json')))).toBe(true);
    expect(workers.map((w) => w.stdout().match(/^started /gm)?.length ?? 0)).toEqual(startedBefore);
  });

  it('a run stopped and resumed through the queue finds its generations done: the same run', async () => {
    const first = join(dir, 'paper-1-first.json');
    const resumed = join(dir, 'paper-1-resumed.json');
    const startedBefore = workers.map((w) => w.stdout().match(/^started /gm)?.length ?? 0);
    const settings = ['--strategy', 'paper', '--seed', '1', '--population', '4', '--quiet', '--queue', redis.url];
    const one = await runCommand('evolve', [...settings, '--max-generations', '1', '--out', first]);
    expect(one.code, one.stderr).toBe(0);
    const two = await runCommand('evolve', [...settings, '--resume', first, '--max-generations', '2', '--out', resumed]);
    expect(two.code, two.stderr).toBe(0);
    // The same run as the uninterrupted one; a resumed file lists its settings in another order
    // (parseRunFile's, on the local pool as well), so the runs are compared as data.
    const read = (file: string) => JSON.parse(readFileSync(file, 'utf8'));
    expect(read(resumed)).toEqual(read(join(dir, 'paper-1-pool.json')));
    expect(workers.map((w) => w.stdout().match(/^started /gm)?.length ?? 0)).toEqual(startedBefore);
  });

  it('queue status counts the jobs and names the two workers with what each served', async () => {
    const { code, stdout } = await runCommand('queue', ['status', '--queue', redis.url]);
    expect(code).toBe(0);
    expect(stdout).toMatch(/^jobs: 0 waiting, 0 active, \d+ completed \(kept\), 0 failed \(kept\), 0 delayed$/m);
    expect(stdout).toMatch(/^workers connected: 2$/m);
    const served = [...stdout.matchAll(/, (\d+) evaluations served$/gm)].map((m) => Number(m[1]));
    expect(served).toHaveLength(2);
    for (const n of served) expect(n).toBeGreaterThan(0);
    const completed = Number(/(\d+) completed/.exec(stdout)![1]);
    expect(served[0]! + served[1]!).toBe(completed);
    const reference = await redis.client.hget(REFERENCE_KEY, referenceField(SIMD_ENGINE, FINGERPRINT));
    expect(stdout).toMatch(/^references published: 1$/m);
    expect(stdout).toContain(`  ${SIMD_ENGINE}, model ${FINGERPRINT}: outcome hash ${reference}\n`);
  });

  it('a worker fails a malformed job with a message and goes on serving', async () => {
    const queue = new Queue(QUEUE_NAME, { connection: { host: '127.0.0.1', port: redis.port } });
    const events = new QueueEvents(QUEUE_NAME, { connection: { host: '127.0.0.1', port: redis.port } });
    try {
      await events.waitUntilReady();
      const reference = (await redis.client.hget(REFERENCE_KEY, referenceField(SIMD_ENGINE, FINGERPRINT)))!;
      expect(reference).toMatch(/^[0-9a-f]{16}$/);
      const genome = referenceGenome(DEFAULT_BURST);
      const valid: EvaluationJobData = {
        format: JOB_FORMAT,
        run: 'malformed-test',
        generation: 1,
        index: 0,
        build: SIMD_ENGINE,
        fingerprint: FINGERPRINT,
        reference,
        burst: DEFAULT_BURST,
        propagation: 'subtree',
        task: FLOOR_SIT,
        strength: 1,
        genome: encodeExact(genome),
      };
      const bad: [EvaluationJobData, string][] = [
        [{ ...valid, genome: encodeExact(genome.slice(1)) }, `the genome has ${genome.length - 1} genes; expected ${genome.length}`],
        [{ ...valid, genome: encodeExact([Number.NaN, ...genome.slice(1)]) }, 'gene 1 is not a finite number (NaN)'],
        [{ ...valid, genome: encodeExact([-1, ...genome.slice(1)]) }, 'gene 1 is -1, outside its interval [0, 0.3]'],
        [{ ...valid, build: 'rapier-9.9' }, 'unknown engine build "rapier-9.9"'],
      ];
      const failures = await Promise.all(
        bad.map(async ([data], i) => {
          const job = await queue.add('evaluate', data, { jobId: `malformed-${i}` });
          return job.waitUntilFinished(events).then(
            () => 'completed',
            (e: Error) => e.message,
          );
        }),
      );
      failures.forEach((message, i) => expect(message).toContain(bad[i]![1]));
      // Still serving: a good job after the bad ones gives the coordinator's reference outcome.
      const job = await queue.add('evaluate', valid, { jobId: 'malformed-then-valid' });
      const result = decodeExact(String(await job.waitUntilFinished(events))) as EvaluationJobResult;
      expect(result.genomeHash).toBe(genomeHash(genome));
      expect(outcomeHash(result.outcome)).toBe(reference);
      for (const w of workers) expect(w.child.exitCode).toBeNull();
    } finally {
      await events.close();
      await queue.close();
    }
  });

  it('a coordinator whose job is refused names the run and skeleton, saves the run so far and stops; --resume finishes it', async () => {
    const settings = ['--strategy', 'cmaes', '--seed', '5', ...TINY];
    const local = join(dir, 'refused-pool.json');
    const saved = join(dir, 'refused-queue.json');
    const resumed = join(dir, 'refused-resumed.json');
    const pool = await runCommand('evolve', [...settings, '--workers', '2', '--out', local]);
    expect(pool.code, pool.stderr).toBe(0);
    const { code, stderr } = await runCommand('evolve', [...settings, '--queue', redis.url, '--out', saved], {
      [TEST_CORRUPT_JOB_VARIABLE]: '2:2',
    });
    expect(code).toBe(1);
    const errors = stderr.split('\n').filter((l) => l.startsWith('error:'));
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatch(
      /^error: run seed 5 \(cmaes, seed5-[0-9a-f]{12}\), generation 2, skeleton 2: the job failed on a worker: gene 1 is not a finite number \(NaN\)$/,
    );
    expect(stderr).toContain(`wrote the run up to generation 1 to ${saved} (continue it with --resume)\n`);
    expect(JSON.parse(readFileSync(saved, 'utf8')).generations).toBe(1);
    for (const w of workers) expect(w.child.exitCode).toBeNull();
    // Resumed, the refused job is sent anew (the failed one is not its answer): the undisturbed run.
    const again = await runCommand('evolve', [
      '--resume',
      saved,
      '--max-generations',
      '2',
      '--quiet',
      '--queue',
      redis.url,
      '--out',
      resumed,
    ]);
    expect(again.code, again.stderr).toBe(0);
    const read = (file: string) => JSON.parse(readFileSync(file, 'utf8'));
    expect(read(resumed)).toEqual(read(local));
  });

  it('an experiment whose job is refused stops that run with its state saved, the others go on; --resume finishes it as the local pool', async () => {
    const options = ['--seeds', '3..4', '--strategy', 'paper', '--population', '3', '--max-evaluations', '6', '--json', '--quiet'];
    const pool = await runCommand('experiment', [...options, '--workers', '2']);
    expect(pool.code, pool.stderr).toBe(0);
    const file = join(dir, 'refused-experiment.json');
    const refused = await runCommand('experiment', [...options, '--queue', redis.url, '--concurrent-runs', '2', '--progress', file], {
      // Skeleton 3 is among the replaced of both seeds' generation 2: the first run to send it fails.
      [TEST_CORRUPT_JOB_VARIABLE]: '2:3',
    });
    expect(refused.code, refused.stderr).toBe(1);
    const errors = refused.stderr.split('\n').filter((l) => l.startsWith('error:'));
    expect(errors).toHaveLength(2);
    const [, seed] =
      /^error: run seed (\d) \(paper, seed\d-[0-9a-f]{12}\), generation 2, skeleton 3: the job failed on a worker: gene 1 is not a finite number \(NaN\)$/.exec(
        errors[0]!,
      )!;
    const other = seed === '3' ? '4' : '3';
    expect(refused.stderr).toContain(`paper seed ${seed} stopped after generation 1, saved in ${file}; the other runs go on`);
    expect(refused.stderr).toMatch(new RegExp(`^paper \\| ${seed} \\| failed \\| 1 \\| - \\| - \\| 3 \\|`, 'm'));
    expect(refused.stderr).toMatch(new RegExp(`^paper \\| ${other} \\| (yes|no) \\|`, 'm'));
    expect(refused.stderr).toContain(`incomplete: 1 of 2 runs failed (paper seed ${seed}); the tables count the 1 that finished`);
    expect(errors[1]).toBe(
      `error: 1 of 2 runs failed (the errors above); their runs so far are in ${file}: once the cause is fixed, npm run experiment -- --resume ${file} finishes them without running the others again`,
    );
    expect(JSON.parse(refused.stdout).failedRuns).toEqual([expect.objectContaining({ label: 'paper', seed: Number(seed) })]);
    for (const w of workers) expect(w.child.exitCode).toBeNull();
    // Resumed, the refused job is sent anew: the local pool's report.
    const resumed = await runCommand('experiment', ['--resume', file, '--queue', redis.url, '--quiet']);
    expect(resumed.code, resumed.stderr).toBe(0);
    expect(resumed.stderr).toContain(`resuming ${file}: 1 of 2 runs finished, 1 to continue from their last generation, 0 to begin`);
    const report = (stdout: string) => {
      const r = JSON.parse(stdout);
      for (const strategy of r.strategies) delete strategy.wallSeconds;
      return r;
    };
    expect(report(resumed.stdout)).toEqual(report(pool.stdout));
  });

  it('a worker killed mid-evaluation loses nothing: its job returns, the other completes it, the same run file', async () => {
    const settings = ['--seed', '6', ...TINY];
    const local = join(dir, 'killed-pool.json');
    const queued = join(dir, 'killed-queue.json');
    const pool = await runCommand('evolve', [...settings, '--workers', '2', '--out', local]);
    expect(pool.code, pool.stderr).toBe(0);
    const [victim, survivor] = workers as [Watched, Watched];
    const coordinator = command('evolve', [...settings, '--queue', redis.url, '--out', queued]);
    const started = await victim.line(/^started seed6-/);
    victim.child.kill('SIGKILL');
    expect(await victim.exited()).toBe('SIGKILL');
    expect(await coordinator.exited(), coordinator.stderr()).toBe(0);
    expect(readFileSync(queued).equals(readFileSync(local))).toBe(true);
    const killedJob = started.slice('started '.length);
    // The job the victim never finished was finished by the survivor.
    expect(victim.stdout()).not.toContain(`finished ${killedJob}\n`);
    expect(survivor.stdout()).toContain(`finished ${killedJob}\n`);
    // And the coordinator said so as it happened: the worker gone, then its job back in the queue.
    expect(coordinator.stderr()).toMatch(
      /^1 worker connected \(fewer: a job a lost worker held goes back to the queue when its lock expires\)$/m,
    );
    expect(coordinator.stderr()).toContain(
      `warning: job ${killedJob} lost its worker (its lock expired); it is back in the queue for another\n`,
    );
  });
});

describe('the order of results', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis();
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('results come back in request order whatever order the jobs finish in', async () => {
    const queueName = 'standup-order-test';
    const count = 4;
    // A stand-in worker that takes all the jobs at once, then finishes them last first, each
    // answering with its skeleton index as the fitness.
    const arrived: { index: number; finish: () => void; done: Promise<void> }[] = [];
    const finishedOrder: number[] = [];
    const standIn = new Worker<EvaluationJobData, string>(
      queueName,
      async (job) => {
        let finish!: () => void;
        const done = new Promise<void>((resolve) => {
          finish = resolve;
        });
        arrived.push({ index: job.data.index, finish, done });
        if (arrived.length === count) {
          const lastFirst = [...arrived].sort((a, b) => b.index - a.index);
          void (async () => {
            for (const a of lastFirst) {
              a.finish();
              await new Promise((resolve) => setImmediate(resolve));
            }
          })();
        }
        await done;
        finishedOrder.push(job.data.index);
        const genome = decodeExact(job.data.genome) as number[];
        return encodeExact({
          genomeHash: genomeHash(genome),
          outcome: { fitness: job.data.index, status: 'rest', seconds: 1, bodies: [] },
          steps: 0,
        });
      },
      { connection: { host: '127.0.0.1', port: redis.port, maxRetriesPerRequest: null }, concurrency: count },
    );
    const evaluator = await QueueEvaluator.connect(
      parseQueueUrl(redis.url),
      { engine: SIMD_ENGINE, burst: DEFAULT_BURST, propagation: 'subtree', task: FLOOR_SIT, strength: 1 },
      queueName,
    );
    try {
      evaluator.onWorkers = () => {};
      const genome = referenceGenome(DEFAULT_BURST);
      const outcomes = await evaluator.evaluate(Array.from({ length: count }, (_, index) => ({ index, genome })));
      expect(finishedOrder).toEqual([3, 2, 1, 0]);
      expect(outcomes.map((o) => o.fitness)).toEqual([0, 1, 2, 3]);
    } finally {
      await evaluator.close();
      await standIn.close();
    }
  });
});
