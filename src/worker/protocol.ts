/**
 * The one message protocol between an evaluator pool (pool.ts) and its physics workers
 * (serve.ts), the same for the page's web workers and the command line's worker threads: one
 * message map per direction on the `type` discriminant.
 *
 * A worker starts the engine build it is told to (`start`), then says `ready` with the settled seated
 * start, or `engine-error` if the engine cannot start. Every evaluation request carries the
 * pool's run token and a request id; replies echo both, so that the pool drops replies to a run
 * it has since reset (the token) or to a job it has since given to another worker (the id). Pose
 * frames travel as transferred Float32Arrays packed by src/core/frames.ts.
 */
import type { BodyPose, Box, BurstSettings, FitnessBoxes, PackedFrames } from '../core/body';
import type { EngineBuild, EvaluationOutcome, Propagation } from '../core/run';
import type { Task } from '../core/task';
import type { Probe, ProbeReport } from '../physics/audit';
import type { Recording } from '../physics/record';

// Pool → worker ---------------------------------------------------------------------------------

/** Starts the worker's engine and settles the seated start; sent once, right after the worker is made. */
export interface StartRequest {
  readonly type: 'start';
  /** The engine build to load (every worker of a pool runs the same one). */
  readonly engine: EngineBuild;
  /**
   * Whether the runtime has WebAssembly SIMD, as the pool's host found (or a test hook says):
   * a SIMD build where there is none is refused before it is loaded.
   */
  readonly simd: boolean;
  /**
   * Test hook: report an engine-start failure instead of loading the engine (how the tests and
   * the page's `test-engine-failures` parameter exercise the pool's recovery; false otherwise).
   */
  readonly simulateEngineFailure: boolean;
}

/**
 * One genome to simulate, under an id unique within the pool: a skeleton of the run's generation,
 * a recording of one genome again (a replay or an export), or a physics-audit probe (`probe`: what
 * to run around the evaluation). The pool knows which job an id is; the worker needs only what
 * to simulate and how to record it.
 */
export interface EvaluationJob {
  readonly id: number;
  readonly genome: readonly number[];
  readonly probe?: Probe;
  /** Record a pose every `stride` steps (0: none), go on `holdSeconds` past the end, packed at 64 bits when `exact` (exports), else 32. */
  readonly recording: Recording & { readonly exact: boolean };
}

export interface EvaluateRequest {
  readonly type: 'evaluate';
  /** The pool's run token: it changes when the run is reset. */
  readonly token: number;
  /** Request id, unique within the pool. */
  readonly request: number;
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  /** The task the jobs get up from, as data: the worker settles its start the first time it sees it. */
  readonly task: Task;
  /** The body's strength (1: full; RunSettings.strength). */
  readonly strength: number;
  readonly jobs: readonly EvaluationJob[];
}

/** Asks for a task's settled start (the worker settles it the first time it is asked). */
export interface StartInfoRequest {
  readonly type: 'start-info';
  readonly task: Task;
  readonly strength: number;
}

/** Asks for the worker's memory figures (between generations). */
export interface MemoryRequest {
  readonly type: 'memory';
}

/** Test hook: makes the worker throw inside its message handler, as a WASM trap would. */
export interface CrashRequest {
  readonly type: 'crash';
}

export type ToWorker = StartRequest | EvaluateRequest | StartInfoRequest | MemoryRequest | CrashRequest;

// Worker → pool ---------------------------------------------------------------------------------

/** A task's settled start, its fitness boxes and its seat (the ready reply's: the paper's, floor-sit). */
export interface StartInfo {
  /** Body transforms in BODY_BONES order. */
  readonly startBodies: readonly BodyPose[];
  readonly boxes: FitnessBoxes;
  /** The seat in the world (m), or null. */
  readonly seat: Box | null;
}

export interface StartInfoReply extends StartInfo {
  readonly type: 'start-info';
}

export interface ReadyReply extends StartInfo {
  readonly type: 'ready';
  /** The build the worker started (the one the start request named). */
  readonly engine: EngineBuild;
}

/** The engine could not start (its WebAssembly did not load or initialise, or the start did not settle). */
export interface EngineErrorReply {
  readonly type: 'engine-error';
  readonly message: string;
}

export interface ResultReply {
  readonly type: 'result';
  readonly token: number;
  readonly request: number;
  /** The job's id (EvaluationJob.id). */
  readonly id: number;
  readonly outcome: EvaluationOutcome;
  /** Physics steps the evaluation took. */
  readonly steps: number;
  /** What the job's probe measured (probe jobs only). */
  readonly report?: ProbeReport;
  /** Recorded frames, packed (src/core/body/frames.ts); transferred, not copied. */
  readonly frames: PackedFrames['frames'];
  readonly frameCount: number;
}

/** Every job of the request has its result. */
export interface DoneReply {
  readonly type: 'done';
  readonly token: number;
  readonly request: number;
  /** Size (bytes) of the worker's Rapier WASM heap after the request (watches for growth). */
  readonly engineBytes: number | null;
}

/** An evaluation threw: deterministic, so running it again would throw again. */
export interface EvaluationErrorReply {
  readonly type: 'evaluation-error';
  readonly token: number;
  readonly request: number;
  readonly message: string;
}

/** A worker's own memory: its JS heap in use (where the host can tell) and its Rapier WASM heap, bytes. */
export interface MemoryReply {
  readonly type: 'memory';
  readonly heapBytes: number | null;
  readonly engineBytes: number | null;
}

export type FromWorker = ReadyReply | EngineErrorReply | ResultReply | DoneReply | EvaluationErrorReply | StartInfoReply | MemoryReply;
