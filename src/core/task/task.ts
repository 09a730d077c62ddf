/**
 * A task as data: where a get-up starts, what stands around the body, where the bursts of Eq. 1
 * act and where the three boxes of Ψ (Eqs. 2-4) lie. The paper's is one task (floor-sit.ts); the
 * paper's closing claim, that the method extends "to other interesting motions with little
 * modification", is that another task is another value of this type (docs/tasks.md).
 *
 * The stand criterion stays the paper's for every task: Ψ = 0 over the task's boxes after the
 * paper's rest rule (5 s static, section 3).
 */
import type { BoneName, BoxLayout, KeyPoseName, MotionIntervals, PoseSpec } from '../body';

/** A seat: a fixed box the body sits on at the start (m; the skeleton faces +z, its left is +x). */
export interface SeatProp {
  /** Height of the seat's top above the ground. */
  readonly height: number;
  /** Front to back. */
  readonly depth: number;
  /** Side to side. */
  readonly width: number;
  /** How far the seat's front edge stands ahead of the start pose's hip centre (placed on the ground). */
  readonly frontAhead: number;
}

/** How the start is reached. */
export interface TaskStart {
  /** Joint angles of the start (placed with its lowest point on the ground, then settled braced for PHYSICS.settleSeconds). */
  readonly pose: PoseSpec;
  /**
   * Whether the page plays the paper's stored lying-to-seated motion (intro.ts) before the
   * start; it ends in the floor-sit's pose, so only a task starting there may have it.
   */
  readonly intro: boolean;
}

export interface Task {
  /** Lower-case words joined by hyphens: the `--task` value, the URL's and the run file's. */
  readonly name: string;
  /** What the page's settings and the help call it. */
  readonly label: string;
  /** One sentence for the help: what the body does. */
  readonly description: string;
  readonly start: TaskStart;
  /** The seat the body starts on, or null (the floor alone). */
  readonly seat: SeatProp | null;
  /** A_B: the bones the bursts of Eq. 1 act on, in Table 1 order; none: the muscles alone. */
  readonly burstSites: readonly BoneName[];
  /** B1-B3, relative to the point on the ground under the settled start's hip centre (fitness.ts). */
  readonly boxes: BoxLayout;
  /**
   * The task's own intervals of motion genes where they differ from MOTION_GENES' (motion.ts),
   * by gene name: the key poses a get-up from this start can use.
   */
  readonly motionIntervals: MotionIntervals;
  /** What each key pose is in this get-up, as the page's "What evolution decided" captions it. */
  readonly keyPoseLabels: Readonly<Record<KeyPoseName, string>>;
}
