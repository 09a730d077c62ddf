/**
 * The queue evaluator: one more Evaluator beside the worker pool and the in-process one, for
 * runs that outgrow a machine. Each evaluation is a BullMQ job on Redis, served by any number of
 * `npm run worker` processes on any machines; BullMQ's locks and stalled-job checks return the
 * job of a worker that dies to the queue. Results come back in request order whatever order the
 * jobs finish in, each checked against the genome it was sent for, so a run through the queue is
 * the run on the local pool, bit for bit.
 *
 * The coordinator also keeps an in-process evaluator: it computes the reference genome's outcome
 * that every worker must reproduce before it serves (published in Redis, carried by every job),
 * and it records the skeleton an export asks for and runs physics-audit probes, one evaluation
 * each, locally (they need pose frames, which the queue does not carry).
 */
import { hostname } from 'node:os';
import { Queue, QueueEvents } from 'bullmq';
import { Redis } from 'ioredis';
import type { BodyPose, Genome } from '../core/body';
import type { Task } from '../core/task';
import { EvaluationError, errorMessage } from '../core/run';
import type { EngineBuild, EvaluationOutcome, EvaluationRequest, Evaluator, RunSettings } from '../core/run';
import type { Probe, ProbeReport } from '../physics/audit';
import type { InProcessEvaluator } from '../physics/inProcessEvaluator';
import type { Deferred, RecordExtras, RecordedOutcome } from '../worker/pool';
import { deferred } from '../worker/pool';
import { UsageError } from './args';
import type { CliEvaluator, PoolSetup } from './nodePool';
import { inProcessEvaluator } from './nodePool';
import type { EvaluationJobData, EvaluationJobResult, QueueAddress } from './queueJobs';
import {
  EVENTS_KEPT,
  JOB_FORMAT,
  KEEP_COMPLETED,
  KEEP_FAILED,
  QUEUE_NAME,
  REFERENCE_KEY,
  commandConnection,
  connectionOptions,
  decodeExact,
  encodeExact,
  genomeHash,
  jobId,
  modelFingerprint,
  outcomeHash,
  parseQueueUrl,
  referenceField,
  referenceGenome,
  runKey,
} from './queueJobs';

/**
 * Test hook, an environment variable: `STANDUP_TEST_CORRUPT_JOB=G:S` makes the coordinator send
 * the job of generation G, skeleton S (the first it sends) with its first gene NaN: a malformed
 * payload a worker must refuse.
 */
export const TEST_CORRUPT_JOB_VARIABLE = 'STANDUP_TEST_CORRUPT_JOB';

/** How often the coordinator looks for connected workers while a generation is out (ms). */
const WORKER_WATCH_MS = 2000;
/** Time to reach Redis at the start before the command gives up (ms). */
const CONNECT_TIMEOUT_MS = 5000;

/**
 * Connects once to the address with no retry, to tell a person at once when Redis cannot be
 * reached (BullMQ's own connections retry for ever, which is right mid-run, not at the start).
 * Unreachable or refusing: a UsageError naming the URL (never the password).
 */
export async function checkReachable(address: QueueAddress, option = 'queue'): Promise<void> {
  const probe = new Redis({
    ...connectionOptions(address),
    lazyConnect: true,
    connectTimeout: CONNECT_TIMEOUT_MS,
    maxRetriesPerRequest: 0,
    enableOfflineQueue: false,
    retryStrategy: () => null,
  });
  // The socket's error says why (ECONNREFUSED, a timeout, a refused password); connect's rejection only that it closed.
  let cause: unknown = null;
  probe.on('error', (e) => {
    cause ??= e;
  });
  try {
    await probe.connect();
    await probe.ping();
  } catch (e) {
    const why = errorMessage(cause ?? e);
    // ioredis's words for a server that answers, but not in Redis's protocol (an HTTP server, a proxy).
    const notRedis = /Unknown RESP type/.test(why) ? 'what answers there does not speak Redis: ' : '';
    throw new UsageError(`--${option}: cannot reach Redis at ${address.shown} (${notRedis}${why})`);
  } finally {
    probe.disconnect();
  }
}

/** What a run's jobs are sent under: its key and a description for messages. */
interface RunIdentity {
  readonly key: string;
  readonly label: string;
}

/** What a person is told when the connected workers change: 0 means nothing is being evaluated. */
export function workersLine(connected: number, before: number | null): string {
  const lost =
    before !== null && connected < before ? ' (fewer: a job a lost worker held goes back to the queue when its lock expires)' : '';
  return connected === 0 ? `waiting for workers (0 connected)${lost}` : `${connected} worker${connected === 1 ? '' : 's'} connected${lost}`;
}

/** What a person is told when a job lost its worker. */
export function stalledLine(jobId: string): string {
  return `warning: job ${jobId} lost its worker (its lock expired); it is back in the queue for another`;
}

export class QueueEvaluator implements CliEvaluator {
  readonly engine: EngineBuild;
  /** Physics steps the workers simulated for this coordinator (for benchmarks). */
  steps = 0;
  /** Called when the connected-worker count seen while waiting changes: 0 means nothing is being evaluated. */
  onWorkers: (connected: number, before: number | null) => void = (connected, before) =>
    process.stderr.write(`${workersLine(connected, before)}\n`);

  /** Called when a job of this coordinator's lost its worker (its lock expired) and went back to the queue. */
  onStalled: (jobId: string) => void = (jobId) => process.stderr.write(`${stalledLine(jobId)}\n`);

  private readonly address: QueueAddress;
  private readonly setup: PoolSetup;
  private readonly local: InProcessEvaluator;
  private readonly queue: Queue;
  private readonly events: QueueEvents;
  private readonly commands: Redis;
  private readonly fingerprint: string;
  private readonly reference: string;
  /** Evaluations sent outside any run (`evaluate` called directly): numbered by this coordinator. */
  private readonly session: RunIdentity;
  private sessionBatches = 0;
  private lastWorkerCount: number | null = null;
  /** The jobs sent and not yet back, by id: settled by the queue's completed and failed events. */
  private readonly pending = new Map<string, Deferred<string>>();
  /** The test hook's job, `generation:skeleton`, until it is sent. */
  private corruptJob: string | null;

  private constructor(address: QueueAddress, setup: PoolSetup, local: InProcessEvaluator, reference: string, queueName: string) {
    this.address = address;
    this.setup = setup;
    this.engine = setup.engine;
    this.local = local;
    this.fingerprint = modelFingerprint(setup.burst, setup.propagation, setup.task, setup.strength);
    this.reference = reference;
    const connection = connectionOptions(address);
    this.queue = new Queue(queueName, {
      connection,
      defaultJobOptions: { attempts: 1, removeOnComplete: KEEP_COMPLETED, removeOnFail: KEEP_FAILED },
      streams: { events: { maxLen: EVENTS_KEPT } },
    });
    this.events = new QueueEvents(queueName, { connection });
    this.commands = commandConnection(address);
    // ioredis reconnects on its own (an error event without a listener would end the process):
    // a person is told once per change of cause, not at every attempt.
    let lastWarning = '';
    const warn = (e: Error) => {
      const warning = `warning: Redis at ${address.shown}: ${errorMessage(e)}\n`;
      if (warning !== lastWarning) process.stderr.write(warning);
      lastWarning = warning;
    };
    this.queue.on('error', warn);
    this.events.on('error', warn);
    this.events.on('completed', ({ jobId, returnvalue }) => this.settle(jobId, { value: String(returnvalue) }));
    this.events.on('failed', ({ jobId, failedReason }) => this.settle(jobId, { error: failedReason }));
    this.events.on('stalled', ({ jobId }) => {
      if (this.pending.has(jobId)) this.onStalled(jobId);
    });
    this.session = { key: `session-${hostname()}-${process.pid}-${Date.now()}`, label: 'evaluations outside a run' };
    const raw = process.env[TEST_CORRUPT_JOB_VARIABLE];
    if (raw !== undefined && !/^\d+:\d+$/.test(raw))
      throw new Error(`${TEST_CORRUPT_JOB_VARIABLE}: expected GENERATION:SKELETON, got "${raw}"`);
    this.corruptJob = raw ?? null;
  }

  /**
   * Reaches Redis (a UsageError naming the URL if it cannot), starts the local engine, computes
   * the reference genome's outcome and publishes its hash for the workers. `queueName` is
   * another queue than the workers' (the bench's stand-in worker serves one of its own).
   */
  static async connect(address: QueueAddress, setup: PoolSetup, queueName = QUEUE_NAME): Promise<QueueEvaluator> {
    await checkReachable(address);
    const local = await inProcessEvaluator(setup);
    const [outcome] = await local.evaluate([{ index: 0, genome: referenceGenome(setup.burst) }]);
    const reference = outcomeHash(outcome!);
    const evaluator = new QueueEvaluator(address, setup, local, reference, queueName);
    await evaluator.commands.hset(REFERENCE_KEY, referenceField(setup.engine, evaluator.fingerprint), reference);
    await evaluator.events.waitUntilReady();
    return evaluator;
  }

  /**
   * An evaluator for one run: its jobs are named after the run's seed and settings and the
   * generation (counted from `completedGenerations`, the generations a resumed run already has),
   * so a generation sent again (a coordinator that was stopped and resumed) is the same jobs.
   */
  forRun(settings: RunSettings, completedGenerations = 0): Evaluator {
    const key = runKey(settings, this.engine, this.fingerprint);
    const run: RunIdentity = { key, label: `run seed ${settings.seed} (${settings.strategy}, ${key})` };
    let generation = completedGenerations;
    return { engine: this.engine, evaluate: (requests) => this.evaluateAs(run, ++generation, requests) };
  }

  evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    return this.evaluateAs(this.session, ++this.sessionBatches, requests);
  }

  /** Connected workers, as BullMQ sees them. */
  workerCount(): Promise<number> {
    return this.queue.getWorkersCount();
  }

  private async evaluateAs(run: RunIdentity, generation: number, requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    if (!requests.length) return [];
    const ids = requests.map((r) => jobId(run.key, generation, r.index));
    // Waiting before sending: no completion can come before its waiter.
    const results = ids.map((id) => this.waitFor(id));
    const watch = this.watchWorkers(() => this.settleFinished(ids.filter((id) => this.pending.has(id))).then(() => {}));
    try {
      // A job sent before under the same id that failed (a malformed payload, fixed since) is
      // sent again; one that completed is its result, and the queue ignores it being added again.
      for (const id of await this.settleFinished(ids, true)) await this.queue.remove(id);
      await this.queue.addBulk(
        requests.map((r, k) => ({ name: 'evaluate', data: this.jobData(run, generation, r), opts: { jobId: ids[k]! } })),
      );
      return await Promise.all(
        results.map(async (returned, k) => {
          const request = requests[k]!;
          const where = `${run.label}, generation ${generation}, skeleton ${request.index + 1}`;
          let text: string;
          try {
            text = await returned;
          } catch (e) {
            throw new EvaluationError(`${where}: the job failed on a worker: ${errorMessage(e)}`);
          }
          const result = decodeExact(text) as EvaluationJobResult;
          if (result.genomeHash !== genomeHash(request.genome)) {
            throw new EvaluationError(`${where}: the result of job ${ids[k]} is for another genome (${result.genomeHash})`);
          }
          this.steps += result.steps;
          return result.outcome;
        }),
      );
    } finally {
      watch.stop();
      for (const id of ids) this.pending.delete(id);
    }
  }

  private waitFor(id: string): Promise<string> {
    // Marked handled: when one job of a generation fails, nobody waits for the others.
    const waiter = deferred<string>();
    this.pending.set(id, waiter);
    return waiter.promise;
  }

  private settle(id: string, outcome: { readonly value: string } | { readonly error: string }): void {
    const waiter = this.pending.get(id);
    if (!waiter) return;
    this.pending.delete(id);
    if ('value' in outcome) waiter.resolve(outcome.value);
    else waiter.reject(new Error(outcome.error));
  }

  /**
   * Settles the jobs that have finished without an event this coordinator read: before they are
   * sent, the jobs of a generation sent before (a resumed coordinator's); while they are out,
   * those whose event was trimmed from the stream unread. One look at each job's hash, in one
   * round trip. Before sending (`failedAsNew`), a failed job is not settled but its id returned,
   * to be sent anew; otherwise its failure is the result.
   */
  private async settleFinished(ids: readonly string[], failedAsNew = false): Promise<string[]> {
    const replies = await this.commands
      .pipeline(ids.map((id) => ['hmget', this.queue.toKey(id), 'finishedOn', 'returnvalue', 'failedReason']))
      .exec();
    const failed: string[] = [];
    replies?.forEach(([error, fields], k) => {
      const [finishedOn, returnvalue, failedReason] = (error ? [] : fields) as (string | null)[];
      if (finishedOn === null || finishedOn === undefined) return;
      if (returnvalue !== null && returnvalue !== undefined) this.settle(ids[k]!, { value: String(JSON.parse(returnvalue)) });
      else if (failedAsNew) failed.push(ids[k]!);
      else this.settle(ids[k]!, { error: failedReason ?? 'the job failed' });
    });
    return failed;
  }

  private jobData(run: RunIdentity, generation: number, request: EvaluationRequest): EvaluationJobData {
    let genome: readonly number[] = request.genome;
    if (this.corruptJob === `${generation}:${request.index + 1}`) {
      this.corruptJob = null;
      genome = [Number.NaN, ...genome.slice(1)];
    }
    return {
      format: JOB_FORMAT,
      run: run.key,
      generation,
      index: request.index,
      build: this.engine,
      fingerprint: this.fingerprint,
      reference: this.reference,
      burst: this.setup.burst,
      propagation: this.setup.propagation,
      task: this.setup.task,
      strength: this.setup.strength,
      genome: encodeExact(genome),
    };
  }

  /**
   * While a generation is out, looks at once and then every WORKER_WATCH_MS for connected
   * workers and reports a change of their number, so a coordinator with no worker says so
   * instead of waiting silently; at every look after the first, `lookAtJobs` settles the jobs
   * whose events were missed.
   */
  private watchWorkers(lookAtJobs: () => Promise<void>): { stop: () => void } {
    let stopped = false;
    const look = () =>
      this.workerCount().then(
        (connected) => {
          if (stopped || connected === this.lastWorkerCount) return;
          const before = this.lastWorkerCount;
          this.lastWorkerCount = connected;
          this.onWorkers(connected, before);
        },
        () => {},
      );
    void look();
    const timer = setInterval(() => {
      void look();
      lookAtJobs().catch(() => {});
    }, WORKER_WATCH_MS);
    return {
      stop: () => {
        stopped = true;
        clearInterval(timer);
      },
    };
  }

  /** Records a genome again in this process (exports need its pose frames). */
  record(genome: Genome, stride: number, options?: RecordExtras): Promise<RecordedOutcome> {
    return this.local.record(genome, stride, options);
  }

  startBodies(): Promise<readonly BodyPose[]> {
    return this.local.startBodies();
  }

  get task(): Task {
    return this.local.task;
  }

  /** Runs physics-audit probes in this process. */
  probe(jobs: readonly { readonly genome: Genome; readonly probe: Probe }[]): Promise<ProbeReport[]> {
    return this.local.probe(jobs);
  }

  /** Closes the connections (jobs already sent stay in the queue). */
  async close(): Promise<void> {
    await Promise.allSettled([this.events.close(), this.queue.close(), this.commands.quit()]);
  }

  /** The URL as it may be printed. */
  get shownAddress(): string {
    return this.address.shown;
  }
}

/**
 * The queue evaluator for a --queue URL, shaped like createCliEvaluator's answer: `evaluator` for
 * runEvolution (or `evaluator.forRun(settings)` to name the run's jobs after it), `close` to end.
 */
export async function createQueueEvaluator(
  url: string,
  setup: PoolSetup,
): Promise<{ evaluator: QueueEvaluator; close: () => Promise<void> }> {
  const evaluator = await QueueEvaluator.connect(parseQueueUrl(url), setup);
  return { evaluator, close: () => evaluator.close() };
}
