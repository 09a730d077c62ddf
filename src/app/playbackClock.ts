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

/** A stretch of simulated time being played: a generation's playback, a replay or the intro. */
export class Timeline {
  /** Simulated seconds shown so far. */
  time = 0;

  constructor(
    /** Simulated seconds to play. */
    readonly duration: number,
  ) {}

  /** Plays `wallSeconds` at `speed` simulated seconds per wall second; true once the end is reached. */
  advance(wallSeconds: number, speed: number): boolean {
    this.time = Math.min(this.duration, this.time + wallSeconds * speed);
    return this.finished;
  }

  get finished(): boolean {
    return this.time >= this.duration;
  }

  /** Fraction played, 0 to 1 (1 for an empty timeline). */
  get progress(): number {
    return this.duration > 0 ? this.time / this.duration : 1;
  }
}
