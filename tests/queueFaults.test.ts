/**
 * The queue tier's faults and connections, each on a redis-server of its own: a queue with no
 * worker is said, not waited on in silence; a worker that would compute otherwise refuses to
 * serve; an unreachable Redis is one line; passwords and TLS; Redis restarted mid-run.
 */
import { FLOOR_SIT } from '../src/core/task';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import type { AddressInfo } from 'node:net';
import { createServer } from 'node:net';
import { join } from 'node:path';
import { Queue, QueueEvents, Worker } from 'bullmq';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { DEFAULT_BURST } from '../src/core/body';
import { SCALAR_ENGINE, SIMD_ENGINE } from '../src/core/run';
import { TEST_NO_SIMD_VARIABLE } from '../src/cli/nodePool';
import type { EvaluationJobData } from '../src/cli/queueJobs';
import {
  JOB_FORMAT,
  PASSWORD_VARIABLE,
  QUEUE_NAME,
  REFERENCE_KEY,
  encodeExact,
  genomeHash,
  modelFingerprint,
  referenceField,
  referenceGenome,
} from '../src/cli/queueJobs';
import type { RedisServer } from './redisServer';
import { command, freePort, runCommand, startRedis, startWorker, stopWorker } from './redisServer';

const FINGERPRINT = modelFingerprint(DEFAULT_BURST, 'subtree', FLOOR_SIT, 1);

describe('a queue nobody serves, and one nobody can reach', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis();
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('with no worker connected the coordinator says it is waiting, and goes on when one comes', async () => {
    const coordinator = command('evolve', ['--seed', '7', '--population', '4', '--max-generations', '1', '--queue', redis.url]);
    await coordinator.line(/^waiting for workers \(0 connected\)$/);
    const worker = startWorker(redis.url);
    try {
      await coordinator.line(/^1 worker connected$/);
      expect(await coordinator.exited(), coordinator.stderr()).toBe(0);
      expect(coordinator.stdout()).toMatch(/^g {3}1 \| best/m);
    } finally {
      await stopWorker(worker);
    }
  });

  it('a worker that cannot load a job’s build fails it naming the build, and goes on serving', async () => {
    const worker = startWorker(redis.url, { [TEST_NO_SIMD_VARIABLE]: '1' });
    const queue = new Queue(QUEUE_NAME, { connection: { host: '127.0.0.1', port: redis.port } });
    const events = new QueueEvents(QUEUE_NAME, { connection: { host: '127.0.0.1', port: redis.port } });
    try {
      await worker.line(new RegExp(`^worker .*: serving .* on ${SCALAR_ENGINE.replace(/[.@/]/g, '\\$&')}; `));
      await events.waitUntilReady();
      const data: EvaluationJobData = {
        format: JOB_FORMAT,
        run: 'no-simd-here',
        generation: 1,
        index: 0,
        build: SIMD_ENGINE,
        fingerprint: FINGERPRINT,
        reference: 'not-looked-at',
        burst: DEFAULT_BURST,
        propagation: 'subtree',
        task: FLOOR_SIT,
        strength: 1,
        genome: encodeExact(referenceGenome(DEFAULT_BURST)),
      };
      const job = await queue.add('evaluate', data, { jobId: 'no-simd-here' });
      const failure = await job.waitUntilFinished(events).then(
        () => 'completed',
        (e: Error) => e.message,
      );
      expect(failure).toBe(
        `this worker cannot load engine build ${SIMD_ENGINE} (it serves ${SCALAR_ENGINE}; this runtime has no WebAssembly SIMD)`,
      );
      expect(worker.child.exitCode).toBeNull();
    } finally {
      await events.close();
      await queue.close();
      await stopWorker(worker);
    }
    expect(worker.child.exitCode).toBe(0);
  });

  it('a worker handed a job of another model hands it back untouched and stops, saying why', async () => {
    const worker = startWorker(redis.url);
    await worker.line(/^worker .*: serving /);
    const queue = new Queue(QUEUE_NAME, { connection: { host: '127.0.0.1', port: redis.port } });
    try {
      // The fingerprint is checked first: the reference is not looked at.
      const reference = 'not-looked-at';
      const data: EvaluationJobData = {
        format: JOB_FORMAT,
        run: 'other-version',
        generation: 1,
        index: 0,
        build: SIMD_ENGINE,
        fingerprint: '0123456789abcdef',
        reference,
        burst: DEFAULT_BURST,
        propagation: 'subtree',
        task: FLOOR_SIT,
        strength: 1,
        genome: encodeExact(referenceGenome(DEFAULT_BURST)),
      };
      const job = await queue.add('evaluate', data, { jobId: 'other-version' });
      expect(await worker.exited()).toBe(1);
      expect(worker.stderr()).toMatch(
        new RegExp(
          `^error: refusing to serve: the coordinator's model fingerprint is 0123456789abcdef, this worker's ${FINGERPRINT} \\(another version of the project\\)$`,
          'm',
        ),
      );
      // Back in the queue for a worker of the right version, no attempt spent.
      const back = (await queue.getJob(job.id!))!;
      expect(['waiting', 'delayed']).toContain(await back.getState());
      expect(back.attemptsMade).toBe(0);
      expect(worker.stdout()).not.toMatch(/^started other-version$/m);
      await back.remove();
    } finally {
      await queue.close();
      await stopWorker(worker);
    }
  });

  it('a worker whose reference outcome differs from the coordinator’s refuses to serve, saying why', async () => {
    await redis.client.hset(REFERENCE_KEY, referenceField(SIMD_ENGINE, FINGERPRINT), 'from-elsewhere');
    const worker = startWorker(redis.url);
    expect(await worker.exited()).toBe(1);
    expect(worker.stderr()).toMatch(
      /^error: refusing to serve: the reference genome on @dimforge\/rapier3d-simd-compat@0\.20\.0 gives outcome hash [0-9a-f]{16} here, from-elsewhere on the coordinator \(another platform's arithmetic or another version of the project\)$/m,
    );
    expect(worker.stdout()).not.toMatch(/serving/);
  });

  it('Redis unreachable at the start: one line naming the URL, exit code 2', async () => {
    const url = `redis://:topsecret@127.0.0.1:${await freePort()}`;
    for (const [entry, args] of [
      ['evolve', ['--population', '4', '--max-generations', '1', '--queue', url]],
      ['queueWorker', ['--queue', url]],
      ['queue', ['status', '--queue', url]],
    ] as const) {
      const { code, stderr } = await runCommand(entry, args);
      expect(code, entry).toBe(2);
      expect(stderr).toMatch(
        /^error: --queue: cannot reach Redis at redis:\/\/:\*\*\*@127\.0\.0\.1:\d+ \(connect ECONNREFUSED 127\.0\.0\.1:\d+\) \(run with --help for the options\)\n$/,
      );
      expect(stderr).not.toContain('topsecret');
    }
  });

  it('a server that answers but not as Redis is said so, exit code 2', async () => {
    const http = createServer((socket) => socket.once('data', () => socket.end('HTTP/1.1 400 Bad Request\r\n\r\n')));
    await new Promise<void>((resolve) => http.listen(0, '127.0.0.1', resolve));
    try {
      const port = (http.address() as AddressInfo).port;
      const { code, stderr } = await runCommand('queue', ['status', '--queue', `redis://127.0.0.1:${port}`]);
      expect(code).toBe(2);
      expect(stderr).toMatch(
        new RegExp(`^error: --queue: cannot reach Redis at redis://127\\.0\\.0\\.1:${port} \\(what answers there does not speak Redis: `),
      );
      expect(stderr.split('\n')).toHaveLength(2);
    } finally {
      await new Promise((resolve) => http.close(resolve));
    }
  });
});

describe('a Redis with a password', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis({ password: 'lab-s3cret' });
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('takes the password from the URL or the environment and never prints it', async () => {
    const inUrl = await runCommand('queue', ['status', '--queue', `redis://:lab-s3cret@127.0.0.1:${redis.port}`]);
    expect(inUrl.code, inUrl.stderr).toBe(0);
    expect(inUrl.stdout).toContain(`queue standup-evaluations at redis://:***@127.0.0.1:${redis.port}\n`);
    expect(inUrl.stdout).toMatch(/^workers connected: 0$/m);
    const fromEnv = await runCommand('queue', ['status', '--queue', redis.url], { [PASSWORD_VARIABLE]: 'lab-s3cret' });
    expect(fromEnv.code, fromEnv.stderr).toBe(0);
    expect(fromEnv.stdout).toContain(`queue standup-evaluations at ${redis.url}\n`);
    const wrong = await runCommand('queue', ['status', '--queue', `redis://:guess@127.0.0.1:${redis.port}`]);
    expect(wrong.code).toBe(2);
    expect(wrong.stderr).toMatch(
      new RegExp(`^error: --queue: cannot reach Redis at redis://:\\*\\*\\*@127\\.0\\.0\\.1:${redis.port} \\(WRONGPASS`),
    );
    for (const r of [inUrl, fromEnv, wrong]) expect(r.stdout + r.stderr).not.toMatch(/lab-s3cret|guess/);
  });
});

describe('Redis restarted in the middle of a run', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis({ appendonly: true });
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('coordinator and worker reconnect and the run file is the undisturbed run’s', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'standup-restart-'));
    try {
      const settings = ['--seed', '8', '--population', '4', '--max-generations', '1', '--quiet'];
      const local = join(dir, 'pool.json');
      const queued = join(dir, 'queue.json');
      const pool = await runCommand('evolve', [...settings, '--workers', '2', '--out', local]);
      expect(pool.code, pool.stderr).toBe(0);
      const worker = startWorker(redis.url);
      try {
        await worker.line(/^worker .*: serving /);
        const coordinator = command('evolve', [...settings, '--queue', redis.url, '--out', queued]);
        await worker.line(/^finished seed8-\S+\.g1\./);
        await redis.restart();
        expect(await coordinator.exited(), coordinator.stderr()).toBe(0);
        expect(readFileSync(queued).equals(readFileSync(local))).toBe(true);
        expect(worker.child.exitCode).toBeNull();
      } finally {
        await stopWorker(worker);
      }
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});

describe('a Redis that speaks TLS only', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis({ tls: true });
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('rediss:// connects with TLS; redis:// to it is refused at the start', async () => {
    const trusted = { NODE_EXTRA_CA_CERTS: redis.certificate };
    const status = await runCommand('queue', ['status', '--queue', redis.url], trusted);
    expect(status.code, status.stderr).toBe(0);
    expect(status.stdout).toContain(`queue standup-evaluations at rediss://127.0.0.1:${redis.port}\n`);
    const untrusted = await runCommand('queue', ['status', '--queue', redis.url]);
    expect(untrusted.code).toBe(2);
    expect(untrusted.stderr).toMatch(/^error: --queue: cannot reach Redis at rediss:\/\/127\.0\.0\.1:\d+ \(self[- ]signed certificate/);
    const plain = await runCommand('queue', ['status', '--queue', `redis://127.0.0.1:${redis.port}`], trusted);
    expect(plain.code).toBe(2);
    expect(plain.stderr).toMatch(/^error: --queue: cannot reach Redis at redis:\/\/127\.0\.0\.1:\d+ \(/);
  });
});

describe('a worker that answers for another genome', () => {
  let redis: RedisServer;

  beforeAll(async () => {
    redis = await startRedis();
  });

  afterAll(async () => {
    await redis?.stop();
  });

  it('the coordinator checks the genome hash of every result and stops, naming the job', async () => {
    // A worker of the test's own that answers every job at once, for a genome it was not sent.
    const impostor = new Worker<EvaluationJobData, string>(
      QUEUE_NAME,
      async () =>
        encodeExact({ genomeHash: genomeHash([1, 2, 3]), outcome: { fitness: 0, status: 'rest', seconds: 1, bodies: [] }, steps: 0 }),
      { connection: { host: '127.0.0.1', port: redis.port, maxRetriesPerRequest: null }, concurrency: 4 },
    );
    try {
      const { code, stderr } = await runCommand('evolve', [
        '--seed',
        '9',
        '--population',
        '4',
        '--max-generations',
        '1',
        '--queue',
        redis.url,
      ]);
      expect(code).toBe(1);
      const errors = stderr.split('\n').filter((l) => l.startsWith('error:'));
      expect(errors).toHaveLength(1);
      expect(errors[0]).toMatch(
        new RegExp(
          `^error: run seed 9 \\(paper, (seed9-[0-9a-f]{12})\\), generation 1, skeleton \\d: the result of job \\1\\.g1\\.s\\d is for another genome \\(${genomeHash([1, 2, 3])}\\)$`,
        ),
      );
    } finally {
      await impostor.close();
    }
  });
});
