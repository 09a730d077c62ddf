/**
 * The typed message protocol between the page and the physics worker: one message map per
 * direction on the `type` discriminant. Every request carries a run token; replies echo it so
 * the page drops replies from a run it has since reset. Pose frames travel as transferred
 * Float32Arrays: per frame, BODY_BONES order, 7 floats per body (x, y, z, qx, qy, qz, qw).
 */
import type { BurstSettings } from '../core/genome';
import type { EvaluationOutcome } from '../core/run';
import type { Propagation } from '../core/settings';
import type { BodyPose } from '../core/skeleton';
import type { FitnessBoxes } from '../core/fitness';

export const FLOATS_PER_BODY = 7;

export interface EvaluateRequest {
  readonly type: 'evaluate';
  readonly token: number;
  /** Request id within the run (a generation number, or a replay id). */
  readonly request: number;
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  /** Skeleton indices (0-based) and their genomes. */
  readonly jobs: readonly { readonly index: number; readonly genome: readonly number[] }[];
  /** Record every `frameStride`-th physics step as a pose frame (0: record nothing). */
  readonly frameStride: number;
}

export interface CrashRequest {
  /** Test hook: makes the worker throw inside its message handler, as a WASM trap would. */
  readonly type: 'crash';
}

export type ToWorker = EvaluateRequest | CrashRequest;

export interface ReadyReply {
  readonly type: 'ready';
  /** The settled seated start every evaluation begins from, and its fitness boxes. */
  readonly startBodies: readonly BodyPose[];
  readonly boxes: FitnessBoxes;
}

export interface ResultReply {
  readonly type: 'result';
  readonly token: number;
  readonly request: number;
  readonly index: number;
  readonly outcome: EvaluationOutcome;
  /** Recorded frames, frameCount × 16 bodies × 7 floats (transferred). */
  readonly frames: Float32Array;
  readonly frameCount: number;
}

export interface DoneReply {
  readonly type: 'done';
  readonly token: number;
  readonly request: number;
  /** Size (bytes) of the worker's Rapier WASM heap after the request (watches for growth). */
  readonly engineBytes: number | null;
}

export interface ErrorReply {
  readonly type: 'error';
  readonly token: number;
  readonly message: string;
}

export type FromWorker = ReadyReply | ResultReply | DoneReply | ErrorReply;
