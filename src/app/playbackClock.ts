/**
 * The page's playback clock: simulated seconds follow wall-clock seconds (times the playback
 * speed), whatever the frame rate, so a generation at 1x plays for its simulated time even where
 * frames are slow (software WebGL draws a few frames a second); the view interpolates between
 * recorded frames or skips them. Only a gap is not played: a hidden tab (or a page frozen by the
 * browser) resumes where it stopped instead of jumping to the end. Pure: the time source is
 * injected, so the clock is tested in Node.
 */

/** Wall-clock gaps longer than this (s) between two frames are treated as a pause, not played. */
export const MAX_PLAYED_GAP_SECONDS = 2;

/** Wall-clock seconds between frames, with hidden-tab gaps left out. */
export class WallClock {
  private last: number | null = null;

  /** `now` gives milliseconds (performance.now in the page). */
  constructor(private readonly now: () => number) {}

  /**
   * Seconds of wall time to play since the previous tick: 0 on the first tick, after
   * `suspend()`, and for a gap longer than MAX_PLAYED_GAP_SECONDS (a frozen or hidden page
   * whose visibility event was missed).
   */
  tick(): number {
    const now = this.now();
    const last = this.last;
    this.last = now;
    if (last === null) return 0;
    const seconds = (now - last) / 1000;
    return seconds > 0 && seconds <= MAX_PLAYED_GAP_SECONDS ? seconds : 0;
  }

  /** The page was hidden: the next tick starts afresh (the hidden time is not played). */
  suspend(): void {
    this.last = null;
  }
}

/**
 * Simulated seconds per wall second of the fast-forward through a stillness check: its 5 s pass
 * in about 0.6 s of wall time.
 */
export const STILLNESS_CHECK_SPEED = 8;

/**
 * The part of a timeline in which nothing moves: every skeleton has come to rest and the rest
 * rule's 5 s of stillness (section 3) run out before the fitness is taken.
 */
export interface StillPart {
  /** Simulated second from which every skeleton is still. */
  readonly from: number;
  /** Simulated second at which the stillness check ends (the recordings' end). */
  readonly until: number;
}

/** A stretch of simulated time being played: a generation's playback, a replay or the intro. */
export class Timeline {
  /** Simulated seconds shown so far. */
  time = 0;

  constructor(
    /** Simulated seconds to play. */
    readonly duration: number,
    /** Where nothing moves, if anywhere: played fast when asked (`advance`'s `fastStill`). */
    readonly still: StillPart | null = null,
  ) {}

  /**
   * Plays `wallSeconds` at `speed` simulated seconds per wall second; with `fastStill`, the
   * still part plays at STILLNESS_CHECK_SPEED (when that is faster). The frame that reaches the
   * still part stops at its start, so that the part's first pose (and its label) is drawn once
   * however slow the frames are. True once the end is reached.
   */
  advance(wallSeconds: number, speed: number, fastStill = false): boolean {
    const still = this.still;
    const fast = fastStill && still !== null && speed < STILLNESS_CHECK_SPEED;
    if (!fast || this.time >= still.until) {
      this.time = Math.min(this.duration, this.time + wallSeconds * speed);
      return this.finished;
    }
    if (this.time < still.from) {
      this.time = Math.min(still.from, this.time + wallSeconds * speed);
      return this.finished;
    }
    this.time = Math.min(still.until, this.time + wallSeconds * STILLNESS_CHECK_SPEED);
    return this.finished;
  }

  /** The time shown is in the still part, before its end (what plays fast with `fastStill`). */
  get inStillPart(): boolean {
    return this.still !== null && this.time >= this.still.from && this.time < this.still.until;
  }

  get finished(): boolean {
    return this.time >= this.duration;
  }

  /** Fraction played, 0 to 1 (1 for an empty timeline). */
  get progress(): number {
    return this.duration > 0 ? this.time / this.duration : 1;
  }
}
