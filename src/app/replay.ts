/**
 * Replays: a generation of the run (every skeleton, or one alone) simulated again, an evaluation
 * being deterministic, and played back on its own clock while the run is paused. Also the one
 * function that draws recorded motions at a simulated time, for replays and for the run's own
 * playback.
 */
import type { BodyPose, Genome, PackedFrames } from '../core/body';
import { createPoseFrame, interpolateFrameInto } from '../core/body';
import type { EvaluatorPool } from '../worker/pool';
import type { Activity } from './pageState';
import type { StillPart } from './playbackClock';
import { Timeline } from './playbackClock';
import type { StandupView } from './view';
import type { GenerationRecording } from './recordings';

/** Physics steps per recorded frame: 30 frames per simulated second, interpolated when drawn. */
export const FRAME_STRIDE = 2;

/** Seconds a replay holds its last pose before the run's poses come back. */
const REPLAY_HOLD_SECONDS = 1;

/**
 * Seconds every body is still before an evaluation ends: the rest rule's restDuration
 * (src/physics/model.ts, which the page may not import). The last this many seconds of a
 * recording that ended at rest are its stillness check.
 */
export const STILLNESS_SECONDS = 5;

/** A still part shorter than this (s) is not worth a fast-forward (nor its label). */
const SHORTEST_STILL_PART = 0.5;

/**
 * The part of a playback of these recordings in which nothing moves: from the moment the last
 * skeleton came to rest (its recording's end minus the STILLNESS_SECONDS it was still; a
 * recording that ended still moving, at the time cap, has no still tail) to the end of the
 * longest recording. Null when there is no such part.
 */
export function stillPartOf(
  motions: ReadonlyMap<number, PackedFrames>,
  rested: (index: number) => boolean,
  frameSeconds: number,
): StillPart | null {
  let from = 0;
  let until = 0;
  for (const [index, motion] of motions) {
    const end = motion.frameCount * frameSeconds;
    until = Math.max(until, end);
    from = Math.max(from, rested(index) ? end - STILLNESS_SECONDS : end);
  }
  return until - from >= SHORTEST_STILL_PART ? { from, until } : null;
}

/** The pose being drawn (module level: drawing motions allocates nothing). */
const _pose = createPoseFrame();

/**
 * Draws every skeleton at simulated time `t` (s) of its recorded motion, interpolated between
 * frames; a skeleton without one is drawn in its final pose. Allocates nothing.
 */
export function drawMotionsAt(
  view: StandupView,
  count: number,
  t: number,
  motions: ReadonlyMap<number, PackedFrames>,
  finals: readonly (readonly BodyPose[] | null)[],
  frameSeconds: number,
): void {
  for (let i = 0; i < count; i++) {
    const motion = motions.get(i);
    if (!motion || motion.frameCount === 0) {
      const final = finals[i];
      if (final) view.setPose(i, final);
      continue;
    }
    view.setPoseFrame(i, interpolateFrameInto(motion, t / frameSeconds, _pose));
  }
}

/** What a replay of generation g (or of its skeleton `only`, 0-based) replays, as the page says it. */
export function replayedWhat(g: number, only: number | null): string {
  return only === null ? `generation ${g}` : `skeleton ${only + 1} of generation ${g}`;
}

/** The last replay: which generation and skeleton (0-based, or null for all) and the Ψ each re-simulation gave (1-based keys). */
export interface ReplayInfo {
  readonly generation: number;
  readonly skeleton: number | null;
  readonly fitness: Record<number, number>;
}

export interface ReplayDependencies {
  readonly evaluator: EvaluatorPool;
  readonly view: StandupView;
  readonly setActivity: (activity: Activity) => void;
  readonly frameSeconds: number;
  /**
   * Wraps every wait of a replay: rejects once the run the replay belongs to has been dropped
   * (a reset abandons its replay), so what follows the wait does not happen.
   */
  readonly live: <T>(wait: Promise<T>) => Promise<T>;
}

/** The replays of one run (runSession.ts makes one per run): the one playing and the last one started. */
export class ReplayPlayer {
  /** The replay being played, with its own motions and clock. */
  private active: { motions: Map<number, PackedFrames>; timeline: Timeline } | null = null;
  /** The last replay started (automation, and "replay it alone" acts on its generation). */
  last: ReplayInfo | null = null;
  /** The scene's "Stop the replay" button: shown while a replay plays. */
  private readonly stopButton = document.querySelector('#stop-replay') as HTMLButtonElement;
  /** The progress bar over the scene while a replay is simulated again (a recent generation's plays at once). */
  private readonly progress = document.querySelector('#replay-progress') as HTMLElement;
  private readonly progressBar = document.querySelector('#replay-progress-bar') as HTMLProgressElement;
  private readonly progressLabel = document.querySelector('#replay-progress-label') as HTMLElement;

  constructor(private readonly deps: ReplayDependencies) {}

  get playing(): boolean {
    return this.active !== null;
  }

  /**
   * Simulates generation `g` again (its `genomes`; only skeleton `only` when given) and starts
   * playing it (`end`: how it ended, for the status); rejects as `live` does when the run is
   * dropped meanwhile. With `recorded` (its recordings as the run played it, and its Ψ from
   * Table 2) it plays at once, simulating nothing: the re-simulation would give the same.
   */
  async start(
    genomes: readonly Genome[],
    g: number,
    only: number | null,
    end?: string,
    recorded?: { readonly recording: GenerationRecording; readonly fitness: readonly number[] },
  ): Promise<void> {
    const what = replayedWhat(g, only);
    const indices = only === null ? genomes.map((_, k) => k) : [only];
    const motions = new Map<number, PackedFrames>();
    const fitness: Record<number, number> = {};
    const rested = new Set<number>();
    for (const [k, i] of indices.entries()) {
      const kept = recorded?.recording.motions.get(i);
      if (recorded && kept) {
        motions.set(i, kept);
        fitness[i + 1] = recorded.fitness[i]!;
        if (recorded.recording.rested[i]) rested.add(i);
        continue;
      }
      this.deps.setActivity({ kind: 'replay-simulating', what, done: k, total: indices.length });
      this.showProgress(`Simulating ${what} again for its replay: ${k} of ${indices.length}`, k / indices.length);
      let recordedNow: Awaited<ReturnType<EvaluatorPool['record']>>;
      try {
        recordedNow = await this.deps.live(this.deps.evaluator.record(genomes[i]!, FRAME_STRIDE));
      } finally {
        this.showProgress(null, 0);
      }
      const { outcome, motion } = recordedNow;
      motions.set(i, motion);
      fitness[i + 1] = outcome.fitness;
      if (outcome.status === 'rest') rested.add(i);
    }
    let frames = 0;
    for (const m of motions.values()) frames = Math.max(frames, m.frameCount);
    this.deps.view.setSolo(only);
    this.deps.view.bringIntoView();
    const still = stillPartOf(motions, (i) => rested.has(i), this.deps.frameSeconds);
    this.active = { motions, timeline: new Timeline(frames * this.deps.frameSeconds + REPLAY_HOLD_SECONDS, still) };
    this.stopButton.hidden = false;
    this.last = { generation: g, skeleton: only, fitness };
    document.body.dataset.replay = only === null ? String(g) : `${g}:${only + 1}`;
    this.deps.setActivity({ kind: 'replaying', what: only === null ? what : `${what} alone`, end });
  }

  /** The progress bar over the scene: shown with its label and share done, or hidden (null). */
  private showProgress(label: string | null, done: number): void {
    this.progress.hidden = label === null;
    if (label === null) return;
    this.progressLabel.textContent = label;
    this.progressBar.value = done;
  }

  /** Simulated seconds the replay's recordings last (its timeline adds a hold of its last pose). */
  get recordedSeconds(): number {
    return this.active ? this.active.timeline.duration - REPLAY_HOLD_SECONDS : 0;
  }

  /** The replay's timeline, or null when none plays. */
  get timeline(): Timeline | null {
    return this.active?.timeline ?? null;
  }

  /**
   * Plays `wallSeconds` at `speed` (the still part fast with `fastStill`); true when the replay
   * has ended (and was taken down).
   */
  advance(wallSeconds: number, speed: number, fastStill: boolean, count: number, finals: readonly (readonly BodyPose[] | null)[]): boolean {
    const r = this.active;
    if (!r) return false;
    r.timeline.advance(wallSeconds, speed, fastStill);
    drawMotionsAt(this.deps.view, count, r.timeline.time, r.motions, finals, this.deps.frameSeconds);
    if (!r.timeline.finished) return false;
    this.stop();
    return true;
  }

  /** Ends the replay: every skeleton shown again. */
  stop(): void {
    this.active = null;
    this.stopButton.hidden = true;
    this.deps.view.setSolo(null);
    delete document.body.dataset.replay;
  }
}
