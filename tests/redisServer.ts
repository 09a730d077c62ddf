/**
 * Test helpers of the queue tier: a redis-server of the test's own (Debian's binary, a free
 * loopback port, a temporary directory, nothing saved), and the project's commands as child
 * processes whose output can be waited on line by line. Nothing waits a fixed time: a server is
 * ready when it says so and answers PING, a process when it prints what is awaited.
 */
import type { ChildProcess } from 'node:child_process';
import { execFileSync, spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Redis } from 'ioredis';
import { LOCK_VARIABLE, STALLED_VARIABLE } from '../src/cli/queueJobs';

export const REDIS_SERVER = process.env.REDIS_SERVER_PATH ?? '/usr/bin/redis-server';

/** A port nothing listens on right now (the OS picks it). */
export function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

/** Everything a child process printed so far, and a way to wait for a line. */
export interface Watched {
  readonly child: ChildProcess;
  stdout(): string;
  stderr(): string;
  /** Resolves with the first line (stdout or stderr) matching `pattern`; rejects if the process exits first. */
  line(pattern: RegExp): Promise<string>;
  /** Resolves with the exit code (or the signal's name) once the process has ended. */
  exited(): Promise<number | string>;
}

export function watch(child: ChildProcess): Watched {
  let out = '';
  let err = '';
  const waiters: { pattern: RegExp; resolve: (line: string) => void; reject: (e: Error) => void }[] = [];
  let ended: number | string | null = null;
  const exitWaiters: ((code: number | string) => void)[] = [];
  const check = () => {
    const lines = `${out}\n${err}`.split('\n');
    for (const w of [...waiters]) {
      const found = lines.find((l) => w.pattern.test(l));
      if (found !== undefined) {
        waiters.splice(waiters.indexOf(w), 1);
        w.resolve(found);
      }
    }
  };
  child.stdout?.on('data', (d: Buffer) => {
    out += d.toString();
    check();
  });
  child.stderr?.on('data', (d: Buffer) => {
    err += d.toString();
    check();
  });
  // A program that cannot be started (redis-server not installed) fails the test at once, saying so.
  child.on('error', (e) => {
    ended ??= -1;
    for (const w of waiters.splice(0)) w.reject(new Error(`cannot run ${child.spawnfile}: ${e.message}`));
    for (const resolve of exitWaiters.splice(0)) resolve(ended);
  });
  child.on('exit', (code, signal) => {
    ended = code ?? signal ?? -1;
    check();
    for (const w of waiters.splice(0)) w.reject(new Error(`process exited (${ended}) before printing ${w.pattern}:\n${out}\n${err}`));
    for (const resolve of exitWaiters.splice(0)) resolve(ended);
  });
  return {
    child,
    stdout: () => out,
    stderr: () => err,
    line: (pattern) =>
      new Promise((resolve, reject) => {
        waiters.push({ pattern, resolve, reject });
        check();
        if (ended !== null && waiters.some((w) => w.pattern === pattern)) {
          waiters.splice(
            waiters.findIndex((w) => w.pattern === pattern),
            1,
          );
          reject(new Error(`process had exited (${ended}) without printing ${pattern}:\n${out}\n${err}`));
        }
      }),
    exited: () => (ended !== null ? Promise.resolve(ended) : new Promise((resolve) => exitWaiters.push(resolve))),
  };
}

/** Runs a project command (`src/cli/<entry>.ts`) in Node with tsx's loader: one process, so a signal reaches the command itself. */
export function command(entry: string, args: readonly string[], env: NodeJS.ProcessEnv = {}): Watched {
  return watch(spawn(process.execPath, ['--import', 'tsx', `src/cli/${entry}.ts`, ...args], { env: { ...process.env, ...env } }));
}

/** Runs a command to its end: exit code and output. */
export async function runCommand(
  entry: string,
  args: readonly string[],
  env: NodeJS.ProcessEnv = {},
): Promise<{ code: number | string; stdout: string; stderr: string }> {
  const w = command(entry, args, env);
  const code = await w.exited();
  return { code, stdout: w.stdout(), stderr: w.stderr() };
}

export interface RedisServer {
  readonly port: number;
  /** redis:// (rediss:// for a TLS server). */
  readonly url: string;
  /** The TLS server's certificate, which clients must trust (NODE_EXTRA_CA_CERTS for a command). */
  readonly certificate: string;
  /** A client of the server (closed by stop). */
  readonly client: Redis;
  /** Stops the server (it writes its append-only file, if it keeps one) and starts it again on the same port and directory. */
  restart(): Promise<void>;
  stop(): Promise<void>;
}

/** Starts a redis-server of the test's own (with `password`, if given, required; with `appendonly`, an append-only file) and resolves once it answers PING. */
export async function startRedis(
  options: { readonly password?: string; readonly appendonly?: boolean; readonly tls?: boolean } = {},
): Promise<RedisServer> {
  const dir = mkdtempSync(join(tmpdir(), 'standup-redis-'));
  const port = await freePort();
  // TLS only (no plain port), with a certificate for 127.0.0.1 that the server also names as its CA.
  const certificate = join(dir, 'cert.pem');
  if (options.tls) {
    execFileSync(
      'openssl',
      [
        ...['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '1', '-subj', '/CN=127.0.0.1'],
        ...['-addext', 'subjectAltName=IP:127.0.0.1', '-keyout', join(dir, 'key.pem'), '-out', certificate],
      ],
      { stdio: 'ignore' },
    );
  }
  const listen = options.tls
    ? ['--port', '0', '--tls-port', String(port), '--tls-cert-file', certificate, '--tls-key-file', join(dir, 'key.pem')]
    : ['--port', String(port)];
  const tlsListen = options.tls ? ['--tls-ca-cert-file', certificate, '--tls-auth-clients', 'no'] : [];
  const launch = async () => {
    const server = watch(
      spawn(
        REDIS_SERVER,
        [
          ...listen,
          ...tlsListen,
          ...['--bind', '127.0.0.1', '--save', '', '--dir', dir],
          ...['--appendonly', options.appendonly ? 'yes' : 'no'],
          ...(options.password !== undefined ? ['--requirepass', options.password] : []),
        ],
        { stdio: ['ignore', 'pipe', 'pipe'] },
      ),
    );
    await server.line(/Ready to accept connections/);
    return server;
  };
  let server = await launch();
  const client = new Redis({
    host: '127.0.0.1',
    port,
    maxRetriesPerRequest: null,
    ...(options.password !== undefined ? { password: options.password } : {}),
    ...(options.tls ? { tls: { ca: readFileSync(certificate) } } : {}),
  });
  client.on('error', () => {});
  if ((await client.ping()) !== 'PONG') throw new Error(`redis-server on port ${port} does not answer PING`);
  const halt = async () => {
    server.child.kill('SIGTERM');
    await server.exited();
  };
  return {
    port,
    url: `${options.tls ? 'rediss' : 'redis'}://127.0.0.1:${port}`,
    certificate,
    client,
    restart: async () => {
      await halt();
      server = await launch();
      if ((await client.ping()) !== 'PONG') throw new Error(`redis-server on port ${port} does not answer PING after its restart`);
    },
    stop: async () => {
      client.disconnect();
      await halt();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

/** Short locks and stalled checks, so a killed worker's job returns within seconds. */
export const FAST_RECOVERY = { [LOCK_VARIABLE]: '3000', [STALLED_VARIABLE]: '1000' };
/** A run small enough for the tier: 4 skeletons, 2 generations. */
export const TINY = ['--population', '4', '--max-generations', '2', '--quiet'];

/** An `npm run worker` of one evaluation at once that logs its jobs, with FAST_RECOVERY (and `env`). */
export function startWorker(url: string, env: NodeJS.ProcessEnv = {}): Watched {
  return command('queueWorker', ['--queue', url, '--concurrency', '1', '--log-jobs'], { ...FAST_RECOVERY, ...env });
}

/** Stops a worker with SIGTERM (if it still runs) and waits for its end. */
export async function stopWorker(worker: Watched): Promise<void> {
  if (worker.child.exitCode === null && worker.child.signalCode === null) worker.child.kill('SIGTERM');
  await worker.exited();
}
