/**
 * A skeleton's motion for the exports (BVH, glTF), made the same way on the page and on the
 * command line: recorded by the one recorder (src/physics/record.ts) in a pool worker or in
 * process, packed at the engine's full precision, and prefixed with the seated start (and, if
 * asked, the stored intro). So the two exports of one skeleton are the same file.
 */
import type { BodyPose, Genome, Motion } from '../core/body';
import { STEP_SECONDS, decodeFrames, motionFromStart, poseMap } from '../core/body';
import type { RecordExtras, RecordedOutcome } from './pool';
import type { Task } from '../core/task';

/** What can record a genome again: the evaluator pool, or the command line's in-process evaluator. */
export interface MotionRecorder {
  record(genome: Genome, stride: number, options?: RecordExtras): Promise<RecordedOutcome>;
  /** The settled start every evaluation begins from, in BODY_BONES order. */
  startBodies(): Promise<readonly BodyPose[]>;
  /** The task the recordings get up from. */
  readonly task: Task;
}

export interface ExportMotionOptions {
  readonly fps: 30 | 60;
  /** Start with the lying-to-seated intro (section 3). */
  readonly withIntro: boolean;
  /** Seconds simulated on past the end of the evaluation, with no new impulse. */
  readonly holdSeconds: number;
}

/** Physics steps per exported frame at `fps` frames per second. */
export function exportStride(fps: 30 | 60): number {
  return Math.round(1 / (fps * STEP_SECONDS));
}

/** Simulates `genome` again and returns its motion as the exports write it. */
export async function recordExportMotion(recorder: MotionRecorder, genome: Genome, options: ExportMotionOptions): Promise<Motion> {
  // The stored intro ends in the floor-sit's pose: another task's start would follow it with a jump.
  if (options.withIntro && !recorder.task.start.intro)
    throw new Error(`task ${recorder.task.name} has no stored intro to start the motion with`);
  const stride = exportStride(options.fps);
  const { motion } = await recorder.record(genome, stride, { holdSeconds: options.holdSeconds, exact: true });
  return motionFromStart(stride * STEP_SECONDS, poseMap(await recorder.startBodies()), decodeFrames(motion), options.withIntro);
}
