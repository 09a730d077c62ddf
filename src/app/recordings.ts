/**
 * The recordings of the generations the page played back, kept so that a Table 2 replay of a
 * recent generation starts at once instead of simulating it again (an evaluation is
 * deterministic: the recording is what the re-simulation would give). Bounded by a byte budget:
 * the oldest generations go first. A skeleton that did not change shares its recording with the
 * generation that simulated it (the pool keeps it), so it is counted once.
 *
 * What it costs: a recording is 30 frames per simulated second of every body's position and
 * rotation (FLOATS_PER_FRAME 32-bit floats a frame), about 17 KB a second, some 0.15 to 0.2 MB
 * for an evaluation of 9 to 12 s. A generation of 10 is 1.5 to 2 MB when all are new (less when
 * the paper's operators keep some), so 100 generations of 10 would be 150 to 200 MB and of 100
 * skeletons 1.5 to 2 GB: DEFAULT_BUDGET_BYTES keeps the last 30 or so generations of 10, and the
 * last 3 of 100.
 */
import type { PackedFrames } from '../core/body';

/** Bytes of recordings kept (see the module's comment for what that holds). */
export const DEFAULT_BUDGET_BYTES = 64 * 1024 * 1024;

/** A generation as played: every skeleton's recording and whether its evaluation ended at rest. */
export interface GenerationRecording {
  readonly motions: ReadonlyMap<number, PackedFrames>;
  readonly rested: readonly boolean[];
}

export class GenerationRecordings {
  private readonly kept = new Map<number, GenerationRecording>();
  /** How many kept generations use each recording (a shared one is counted once in `bytes`). */
  private readonly uses = new Map<PackedFrames, number>();
  private held = 0;

  constructor(private readonly budgetBytes = DEFAULT_BUDGET_BYTES) {}

  /** Bytes the kept recordings take. */
  get bytes(): number {
    return this.held;
  }

  /** The generations kept, oldest first. */
  get generations(): number[] {
    return [...this.kept.keys()];
  }

  /** Keeps generation g's recordings, then lets the oldest go until they fit the budget (g itself stays). */
  add(g: number, recording: GenerationRecording): void {
    this.remove(g);
    this.kept.set(g, recording);
    for (const motion of recording.motions.values()) {
      const n = this.uses.get(motion) ?? 0;
      if (n === 0) this.held += motion.frames.byteLength;
      this.uses.set(motion, n + 1);
    }
    for (const old of this.kept.keys()) {
      if (this.held <= this.budgetBytes || old === g) break;
      this.remove(old);
    }
  }

  get(g: number): GenerationRecording | undefined {
    return this.kept.get(g);
  }

  clear(): void {
    this.kept.clear();
    this.uses.clear();
    this.held = 0;
  }

  private remove(g: number): void {
    const recording = this.kept.get(g);
    if (!recording) return;
    this.kept.delete(g);
    for (const motion of recording.motions.values()) {
      const n = this.uses.get(motion)! - 1;
      if (n > 0) this.uses.set(motion, n);
      else {
        this.uses.delete(motion);
        this.held -= motion.frames.byteLength;
      }
    }
  }
}
