/**
 * What the coordinator (queueEvaluator.ts) and the queue workers (queueWorker.ts) agree on: the
 * Redis address and its connection options, the BullMQ queue and its settings, what a job
 * carries and returns, and the checks that keep a worker that would compute differently from
 * serving (the model's fingerprint, the reference genome's outcome hash).
 *
 * Numbers travel exactly: JSON keeps every finite double bit for bit, and the few values it
 * cannot write (-0, NaN, ±Infinity) are written as tagged strings, so an outcome read back from
 * Redis is the outcome the worker computed, and a run through the queue is the local run.
 */
import { createHash } from 'node:crypto';
import { Redis } from 'ioredis';
import { BONES, IMPULSE_INTERVALS, JOINTS, MOTION_GENES, geneBounds, genomeLength } from '../core/body';
import type { BurstSettings, Genome } from '../core/body';
import { ENGINE_BUILDS, errorMessage, isEngineBuild } from '../core/run';
import type { Task } from '../core/task';
import { parseTask } from '../core/task';
import type { EngineBuild, EvaluationOutcome, Propagation, RunSettings } from '../core/run';
import { PHYSICS } from '../physics/model';
import { UsageError } from './args';

/** The BullMQ queue every evaluation goes through. */
export const QUEUE_NAME = 'standup-evaluations';
/** The Redis hash where coordinators publish their reference outcome hashes: field `build fingerprint`. */
export const REFERENCE_KEY = 'standup:references';
/** Redis hash of the evaluations each worker served, by worker name (for `npm run queue -- status`). */
export const SERVED_KEY = 'standup:served';
/** Version of the job payload: a worker refuses a job of another. */
export const JOB_FORMAT = 2;
/** Environment variable with the Redis password, when the URL has none (so it is never on a command line). */
export const PASSWORD_VARIABLE = 'STANDUP_REDIS_PASSWORD';

/**
 * Lock and stalled-check periods (ms). An evaluation takes 0.3 s to a few seconds of wall time;
 * the lock is renewed every half period while the job runs (the physics is in a worker thread,
 * so the renewal is never starved), and a worker that dies leaves its job locked at most this
 * long before another takes it. Tests shorten them through the environment.
 */
export const LOCK_VARIABLE = 'STANDUP_QUEUE_LOCK_MS';
export const STALLED_VARIABLE = 'STANDUP_QUEUE_STALLED_MS';
const DEFAULT_LOCK_MS = 60_000;
const DEFAULT_STALLED_MS = 30_000;
/** How often a job may stall (its worker gone) and return to the queue before it fails. */
export const MAX_STALLED = 5;
/**
 * Finished jobs kept in Redis, so its memory stays bounded over any number of evaluations. A
 * completed job holds its genome and outcome twice (payload and result, some 6.5 KB of text);
 * with its events and Redis's own overheads it costs about 28 KB of used_memory: over the
 * 5,896-evaluation optimiser table, keeping 500 (and 1,000 events) held Redis 14 MB above its
 * empty state, over the 10 MB the table may leave. 200 hold the last generation of 20 runs of 10
 * (16 run at once) for a resumed coordinator, in some 6 MB.
 */
export const KEEP_COMPLETED = { count: 200, age: 24 * 3600 } as const;
/**
 * Events kept in the queue's event stream (BullMQ's default is 10,000, each completion carrying
 * its 3 KB result: 30 MB; 400 are some 1.2 MB, two generations of 16 runs of 10 and more). The
 * coordinator reads the stream as it comes and also looks at its jobs themselves every few
 * seconds, so an event trimmed before it was read costs only that wait.
 */
export const EVENTS_KEPT = 400;
export const KEEP_FAILED = { count: 1000, age: 7 * 24 * 3600 } as const;

/** A positive integer of milliseconds from the environment, or the default. */
export function periodFromEnv(variable: string, fallback: number): number {
  const raw = process.env[variable];
  if (raw === undefined) return fallback;
  if (!/^\d+$/.test(raw) || Number(raw) < 100) throw new UsageError(`${variable}: expected milliseconds, 100 or more, got "${raw}"`);
  return Number(raw);
}

export function lockMs(): number {
  return periodFromEnv(LOCK_VARIABLE, DEFAULT_LOCK_MS);
}

export function stalledMs(): number {
  return periodFromEnv(STALLED_VARIABLE, DEFAULT_STALLED_MS);
}

// Redis address ---------------------------------------------------------------------------------

/** A parsed --queue URL: what ioredis connects with, and the URL as it may be printed. */
export interface QueueAddress {
  readonly host: string;
  readonly port: number;
  readonly db: number;
  readonly username?: string;
  readonly password?: string;
  readonly tls: boolean;
  /** The URL with any password replaced by `***`: the only form ever printed. */
  readonly shown: string;
}

/**
 * Parses `redis://[[user]:password@]host[:port][/db]` or `rediss://…` (TLS). A password comes
 * from the URL or, if it has none, from STANDUP_REDIS_PASSWORD. Bad input is a UsageError
 * naming what is wrong (and never the password).
 */
export function parseQueueUrl(raw: string | undefined, option = 'queue'): QueueAddress {
  if (raw === undefined) throw new UsageError(`--${option} needs a Redis URL (redis://HOST:PORT[/DB])`);
  let url: URL;
  try {
    url = new URL(raw);
  } catch {
    throw new UsageError(`--${option}: expected redis://HOST:PORT[/DB] or rediss://…, got "${raw.replace(/:[^:@/]*@/, ':***@')}"`);
  }
  const shownUrl = new URL(url.href);
  if (shownUrl.password) shownUrl.password = '***';
  const shown = shownUrl.href.replace(/\/$/, '');
  if (url.protocol !== 'redis:' && url.protocol !== 'rediss:') {
    throw new UsageError(`--${option}: expected a redis:// or rediss:// URL, got ${shown}`);
  }
  if (!url.hostname) throw new UsageError(`--${option}: ${shown} names no host`);
  const port = url.port === '' ? 6379 : Number(url.port);
  const path = url.pathname.replace(/^\//, '');
  if (path !== '' && !/^\d+$/.test(path)) throw new UsageError(`--${option}: the database of ${shown} must be a number, got "${path}"`);
  const password = url.password ? decodeURIComponent(url.password) : process.env[PASSWORD_VARIABLE] || undefined;
  return {
    host: url.hostname.replace(/^\[|\]$/g, ''),
    port,
    db: path === '' ? 0 : Number(path),
    ...(url.username ? { username: decodeURIComponent(url.username) } : {}),
    ...(password !== undefined ? { password } : {}),
    tls: url.protocol === 'rediss:',
    shown,
  };
}

/** ioredis options for an address (BullMQ's workers need `maxRetriesPerRequest: null`: they retry for ever). */
export function connectionOptions(address: QueueAddress) {
  return {
    host: address.host,
    port: address.port,
    db: address.db,
    ...(address.username !== undefined ? { username: address.username } : {}),
    ...(address.password !== undefined ? { password: address.password } : {}),
    // Node checks the server's certificate against the host (its name or its IP address).
    ...(address.tls ? { tls: {} } : {}),
    maxRetriesPerRequest: null,
  };
}

/** A plain Redis connection for the project's own keys (the references, the served counts). */
export function commandConnection(address: QueueAddress): Redis {
  const redis = new Redis(connectionOptions(address));
  // ioredis reconnects on its own; an error event without a listener would end the process.
  redis.on('error', () => {});
  return redis;
}

// Exact numbers ---------------------------------------------------------------------------------

const NUMBER_TAG = '~number';

/** JSON that keeps every number, -0, NaN and the infinities included. */
export function encodeExact(value: unknown): string {
  return JSON.stringify(value, (_key, v: unknown) => {
    if (typeof v !== 'number' || (Number.isFinite(v) && !Object.is(v, -0))) return v;
    return { [NUMBER_TAG]: Object.is(v, -0) ? '-0' : String(v) };
  });
}

export function decodeExact(text: string): unknown {
  return JSON.parse(text, (_key, v: unknown) => {
    if (v !== null && typeof v === 'object' && !Array.isArray(v)) {
      const keys = Object.keys(v);
      const tagged = (v as Record<string, unknown>)[NUMBER_TAG];
      if (keys.length === 1 && typeof tagged === 'string') return Number(tagged);
    }
    return v;
  });
}

/** SHA-256 of a genome's 64-bit genes, hex: a result names the genome it evaluated. */
export function genomeHash(genome: readonly number[]): string {
  return createHash('sha256')
    .update(new Uint8Array(Float64Array.from(genome).buffer))
    .digest('hex');
}

function sha256(text: string): string {
  return createHash('sha256').update(text).digest('hex');
}

// The model and the reference -------------------------------------------------------------------

/**
 * Fingerprint of everything besides the engine build that decides an evaluation's numbers: the
 * physical constants (src/physics/model.ts), the skeleton's bones and joints, the gene table and
 * its bounds, the task (its start, seat, sites and boxes), the body's strength, the burst settings and the propagation. Two processes with the
 * same fingerprint and build run the same physics, unless their platform's arithmetic differs
 * (which the reference genome catches).
 */
export function modelFingerprint(burst: BurstSettings, propagation: Propagation, task: Task, strength: number): string {
  return sha256(
    JSON.stringify({
      physics: PHYSICS,
      bones: BONES,
      joints: JOINTS,
      motionGenes: MOTION_GENES,
      impulseIntervals: IMPULSE_INTERVALS,
      task,
      strength,
      bounds: geneBounds(burst),
      burst,
      propagation,
    }),
  ).slice(0, 16);
}

/** The genome every worker and coordinator evaluates to compare results: every gene in the middle of its interval. */
export function referenceGenome(burst: BurstSettings): number[] {
  const { min, max } = geneBounds(burst);
  return min.map((lo, i) => (lo + max[i]!) / 2);
}

/** Hash of an outcome's exact numbers: two evaluations agree bit for bit when their hashes do. */
export function outcomeHash(outcome: EvaluationOutcome): string {
  return sha256(encodeExact(outcome)).slice(0, 16);
}

/** The field of REFERENCE_KEY under which a reference is published. */
export function referenceField(build: EngineBuild, fingerprint: string): string {
  return `${build} ${fingerprint}`;
}

// Jobs ------------------------------------------------------------------------------------------

/** What a job carries: one skeleton of one generation of one run, and what it must be simulated with. */
export interface EvaluationJobData {
  readonly format: number;
  /** The run's key (runKey), for messages and the job id. */
  readonly run: string;
  readonly generation: number;
  /** 0-based skeleton index. */
  readonly index: number;
  readonly build: string;
  readonly fingerprint: string;
  /** The coordinator's reference outcome hash for this build and fingerprint. */
  readonly reference: string;
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  /** The task, as data (parseTask checks it). */
  readonly task: Task;
  /** The body's strength (0.4 to 1). */
  readonly strength: number;
  /** The genome, in encodeExact's JSON. */
  readonly genome: string;
}

/** What a job returns (in encodeExact's JSON). */
export interface EvaluationJobResult {
  readonly genomeHash: string;
  readonly outcome: EvaluationOutcome;
  readonly steps: number;
}

/**
 * A run's key: its seed and a hash of its settings, build and fingerprint. With the generation
 * and skeleton it makes the job id, so a job sent twice (a coordinator resumed) is one job. The
 * generation limit is left out: a run resumed with a higher one is the same run (and should a
 * limit ever change a generation's genomes, the genome hash of the result would say so).
 */
export function runKey(settings: RunSettings, build: EngineBuild, fingerprint: string): string {
  const { maxGenerations: _limit, ...rest } = settings;
  // In a fixed order: a resumed run's settings, read back from its file, list their keys in another.
  const run = Object.fromEntries(Object.entries(rest).sort(([a], [b]) => (a < b ? -1 : 1)));
  return `seed${settings.seed}-${sha256(JSON.stringify({ run, build, fingerprint })).slice(0, 12)}`;
}

/** BullMQ job id of one evaluation (BullMQ forbids `:` in custom ids). */
export function jobId(run: string, generation: number, index: number): string {
  return `${run}.g${generation}.s${index + 1}`;
}

/** A job that can never succeed (a malformed payload): the worker fails it at once, with this message. */
export class MalformedJobError extends Error {
  override readonly name = 'MalformedJobError';
}

const PROPAGATIONS: readonly Propagation[] = ['subtree', 'bone'];
const BURST_FIELDS = ['count', 'interval', 'maxStart', 'impulseScale'] as const;

/** A job's build, checked: an unknown one is a MalformedJobError naming it. */
export function jobBuild(data: EvaluationJobData): EngineBuild {
  if (!isEngineBuild(data.build)) {
    throw new MalformedJobError(`unknown engine build "${String(data.build)}" (this worker knows ${ENGINE_BUILDS.join(', ')})`);
  }
  return data.build;
}

/**
 * Checks a job's payload before anything is simulated and returns its genome: the format, the
 * burst settings and propagation, then the genome's length and every gene (finite, inside its
 * interval). Anything wrong is a MalformedJobError saying what.
 */
export function validateJob(data: EvaluationJobData): Genome {
  if (data === null || typeof data !== 'object') throw new MalformedJobError('the job carries no data');
  if (data.format !== JOB_FORMAT) throw new MalformedJobError(`job format ${String(data.format)}; this worker reads format ${JOB_FORMAT}`);
  jobBuild(data);
  const burst = data.burst as unknown as Record<string, unknown> | null;
  if (burst === null || typeof burst !== 'object') throw new MalformedJobError('the job has no burst settings');
  for (const field of BURST_FIELDS) {
    const v = burst[field];
    if (typeof v !== 'number' || !Number.isFinite(v) || v < 0)
      throw new MalformedJobError(`burst ${field} must be a finite number ≥ 0, got ${String(v)}`);
  }
  // Runs use 10 impulses a burst; the bound keeps a hostile payload from asking for a huge genome.
  if (!Number.isInteger(burst.count) || (burst.count as number) < 1 || (burst.count as number) > 100) {
    throw new MalformedJobError(`burst count must be an integer from 1 to 100, got ${String(burst.count)}`);
  }
  if (!PROPAGATIONS.includes(data.propagation)) throw new MalformedJobError(`unknown propagation "${String(data.propagation)}"`);
  let task: Task;
  try {
    task = parseTask(data.task);
  } catch (e) {
    throw new MalformedJobError(`the job's task: ${errorMessage(e)}`);
  }
  const sites = burst.sites;
  if (!Array.isArray(sites) || sites.length !== task.burstSites.length || sites.some((s, i) => s !== task.burstSites[i])) {
    throw new MalformedJobError(`burst sites ${JSON.stringify(sites)} are not the sites of the job's task ${task.name}`);
  }
  if (typeof data.strength !== 'number' || !(data.strength >= 0.4 && data.strength <= 1)) {
    throw new MalformedJobError(`strength must be a number from 0.4 to 1, got ${String(data.strength)}`);
  }
  if (JSON.stringify(burst.motionIntervals ?? {}) !== JSON.stringify(task.motionIntervals)) {
    throw new MalformedJobError(`the burst's motion-gene intervals are not those of the job's task ${task.name}`);
  }
  let genome: unknown;
  try {
    genome = typeof data.genome === 'string' ? decodeExact(data.genome) : null;
  } catch {
    genome = null;
  }
  if (!Array.isArray(genome)) throw new MalformedJobError('the genome is not a list of numbers');
  const expected = genomeLength(data.burst);
  if (genome.length !== expected) throw new MalformedJobError(`the genome has ${genome.length} genes; expected ${expected}`);
  const { min, max } = geneBounds(data.burst);
  genome.forEach((gene: unknown, i) => {
    if (typeof gene !== 'number' || !Number.isFinite(gene))
      throw new MalformedJobError(`gene ${i + 1} is not a finite number (${String(gene)})`);
    if (gene < min[i]! || gene > max[i]!)
      throw new MalformedJobError(`gene ${i + 1} is ${gene}, outside its interval [${min[i]}, ${max[i]}]`);
  });
  return genome as Genome;
}
