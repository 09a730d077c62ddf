/**
 * The muscles' phase controller (docs/model.md, "Muscles"): which key pose the muscles aim at in
 * each step, how far the blend towards it has come and with what share of their strength, from
 * the motion's timings (the genes, decoded: motion.ts) and what the body senses. Pure: the muscle
 * model (src/physics/muscles.ts) senses the body and drives the motors; this decides what they
 * aim at.
 *
 * A motion is a list of steps, one per key pose in the order the motion reaches it, each with
 * the trigger that starts the move to it, how its targets blend, and whether the get-up reflex
 * (the balance reflex, the fall check) is on from there. Before the first step the body braces
 * (holds the pose it is in); after the last one has blended in it stands; a body that falls once
 * the reflex is on gives up and braces the pose it lies in.
 */
import type { KeyPoseName, MotionTiming, RiseBlends } from './motion';
import { KEY_POSES, riseBlends, smoothstep } from './motion';

/** What starts the move to a key pose. */
export type PhaseTrigger =
  /** The step's start time (s from the evaluation's start) has come; from the phase right before it only. */
  | 'time'
  /**
   * The weight is over a foot on the ground: the hips above `reflexHipHeight`, a sole within
   * `footContactHeight` of the ground and the centre of mass within `reflexSupportRadius` of the
   * soles' middle; from any phase before the reflex.
   */
  | 'weightOverFoot'
  /**
   * The phase right before it has lasted its hold time, both feet stand flat and the hips are
   * above `riseMinHipHeight`; from the phase right before it only.
   */
  | 'heldOnFlatFeet';

/**
 * How a step's targets blend in: `approach`, from the joints' angles when it starts to the key
 * pose, a smoothstep over its seconds; `rise`, from the key pose before it to this one, each group
 * of joints in the order the genes give (riseBlends, motion.ts) as the rise progresses over its
 * seconds. The last step, once a rise has blended in, is the stance held.
 */
export type PhaseBlend = 'approach' | 'rise';

/** Which numbers of MotionTiming a step takes its start, its time, its effort and its hold from. */
export interface StepTiming {
  readonly start?: keyof MotionTiming;
  readonly seconds: keyof MotionTiming;
  readonly effort: keyof MotionTiming;
  /** How long the phase lasts at least before a `heldOnFlatFeet` step after it may start. */
  readonly hold?: keyof MotionTiming;
}

export interface KeyPoseStep {
  /** The key pose the step moves to. */
  readonly pose: KeyPoseName;
  /** The phase's name while the step moves to it. */
  readonly phase: string;
  readonly trigger: PhaseTrigger;
  readonly blend: PhaseBlend;
  /** From this step on the get-up reflex is on: balance, and the fall check. */
  readonly reflex: boolean;
  readonly timing: StepTiming;
}

/**
 * The get-up of the paper's skeleton (docs/model.md, "Motion genes"): gather while the bursts act
 * (from a time the genes give), crouch once the weight is over a foot, rise to the stance once
 * the crouch has been held on flat feet.
 */
export const GET_UP_STEPS = [
  {
    pose: 'gather',
    phase: 'gather',
    trigger: 'time',
    blend: 'approach',
    reflex: false,
    timing: { start: 'gatherStart', seconds: 'gatherSeconds', effort: 'gatherEffort' },
  },
  {
    pose: 'crouch',
    phase: 'crouch',
    trigger: 'weightOverFoot',
    blend: 'approach',
    reflex: true,
    timing: { seconds: 'crouchSeconds', effort: 'crouchEffort', hold: 'crouchHold' },
  },
  {
    pose: 'stance',
    phase: 'rise',
    trigger: 'heldOnFlatFeet',
    blend: 'rise',
    reflex: true,
    timing: { seconds: 'riseSeconds', effort: 'riseEffort' },
  },
] as const satisfies readonly KeyPoseStep[];

if (GET_UP_STEPS.some((s, i) => s.pose !== KEY_POSES[i])) throw new Error('GET_UP_STEPS must list the key poses in KEY_POSES order');

/** The muscles' phase: braced, moving to one of the steps' key poses, standing, or fallen. */
export type MusclePhase = 'brace' | (typeof GET_UP_STEPS)[number]['phase'] | 'stand' | 'fallen';

/** What the triggers read of the body, in the step they are checked (src/physics/bodySense.ts). */
export interface PhaseSense {
  /** Height (m) of the centre of the two hip bones. */
  hipHeight(): number;
  /** A sole within `contactHeight` (m) of the ground. */
  footOnGround(contactHeight: number): boolean;
  /** Every sole corner of both feet within `contactHeight` (m) of the ground. */
  feetFlat(contactHeight: number): boolean;
  /** Horizontal distance (m) of the centre of mass from the middle of the soles. */
  supportDistance(): number;
}

/** The triggers' thresholds (m) and the step's length (s): src/physics/model.ts's PHYSICS. */
export interface PhaseThresholds {
  readonly dt: number;
  readonly reflexHipHeight: number;
  readonly reflexSupportRadius: number;
  readonly footContactHeight: number;
  readonly riseMinHipHeight: number;
  readonly fallenHipHeight: number;
}

/** What an advance changed that the muscles must act on: an approach began (its blend starts from the angles now), or the body fell (its holds anchor where it lies). */
export type PhaseChange = 'none' | 'approach' | 'fallen';

/** A controller's state at one step, to continue it (see PhaseController.restore). */
export interface PhaseState {
  readonly mode: MusclePhase;
  readonly phaseStartStep: number;
  readonly step: number;
  readonly riseProgress: number;
  readonly timing: MotionTiming | null;
}

export class PhaseController {
  /** Index of the step moved to; −1: the brace; steps.length: the stance held. */
  private current = -1;
  private fell = false;
  private phaseStartStep = 0;
  private stepCount = 0;
  /** Progress of a rise, 0 (the key pose before) to 1 (its own). */
  private progress = 0;
  /** The motion's timings; null: no motion (the seated start settling, tests): brace only. */
  private timing: MotionTiming | null = null;

  constructor(
    private readonly steps: readonly KeyPoseStep[],
    private readonly thresholds: PhaseThresholds,
  ) {}

  get phase(): MusclePhase {
    if (this.fell) return 'fallen';
    if (this.current < 0) return 'brace';
    if (this.current >= this.steps.length) return 'stand';
    return this.steps[this.current]!.phase as MusclePhase;
  }

  /** Whether the get-up reflex is on: a reflex step reached (or the stance held) and the body not fallen. */
  get reflexStarted(): boolean {
    if (this.fell || this.current < 0) return false;
    return this.current >= this.steps.length || this.steps[this.current]!.reflex;
  }

  /** Whether the body braces (holds the pose it is in): before the first step, or fallen. */
  get bracing(): boolean {
    return this.fell || this.current < 0;
  }

  /** The stance is reached and held. */
  get standing(): boolean {
    return !this.fell && this.current >= this.steps.length;
  }

  /** Index of the step whose key pose the muscles move to (−1: none; steps.length: the stance held). */
  get stepIndex(): number {
    return this.current;
  }

  get riseProgress(): number {
    return this.progress;
  }

  /** The motion's timings from now on (null: brace only). */
  perform(timing: MotionTiming | null): void {
    this.timing = timing;
  }

  /** Standing placement (tests): the stance held from the first step, with no motion. */
  holdStanding(): void {
    this.current = this.steps.length;
    this.phaseStartStep = this.stepCount;
    this.progress = 1;
  }

  save(): PhaseState {
    return {
      mode: this.phase,
      phaseStartStep: this.phaseStartStep,
      step: this.stepCount,
      riseProgress: this.progress,
      timing: this.timing,
    };
  }

  restore(state: PhaseState): void {
    this.fell = state.mode === 'fallen';
    this.current =
      state.mode === 'brace' || state.mode === 'fallen'
        ? -1
        : state.mode === 'stand'
          ? this.steps.length
          : this.steps.findIndex((s) => s.phase === state.mode);
    this.phaseStartStep = state.phaseStartStep;
    this.stepCount = state.step;
    this.progress = state.riseProgress;
    this.timing = state.timing;
  }

  /** Seconds (s) since the phase began. */
  private inPhase(): number {
    return (this.stepCount - this.phaseStartStep) * this.thresholds.dt;
  }

  /** The phase's triggers and a rise's progress, from what the body senses in this step. */
  advance(sense: PhaseSense): PhaseChange {
    if (this.fell) return 'none';
    const t = this.thresholds;
    const hip = sense.hipHeight();
    const inPhase = this.inPhase();
    if (this.reflexStarted && hip < t.fallenHipHeight) {
      this.fell = true;
      this.phaseStartStep = this.stepCount;
      return 'fallen';
    }
    let change: PhaseChange = 'none';
    const timing = this.timing;
    if (timing) {
      // The furthest step whose trigger fires from here (the crouch's reflex may skip the gather).
      for (let j = this.steps.length - 1; j > this.current; j--) {
        if (this.fires(j, sense, hip, inPhase, timing)) {
          change = this.enter(j);
          break;
        }
      }
    }
    const step = this.steps[this.current];
    if (step?.blend === 'rise') {
      this.progress = Math.min(1, this.progress + t.dt / timing![step.timing.seconds]);
      if (this.progress === 1 && this.current === this.steps.length - 1) this.enter(this.steps.length);
    }
    return change;
  }

  /** Whether step j's trigger fires in this step, from the phase the body is in. */
  private fires(j: number, sense: PhaseSense, hip: number, inPhase: number, timing: MotionTiming): boolean {
    const t = this.thresholds;
    const step = this.steps[j]!;
    const next = j === this.current + 1;
    switch (step.trigger) {
      case 'time':
        return next && this.stepCount * t.dt >= timing[step.timing.start!];
      case 'weightOverFoot':
        return (
          !this.reflexStarted &&
          hip > t.reflexHipHeight &&
          sense.footOnGround(t.footContactHeight) &&
          sense.supportDistance() < t.reflexSupportRadius
        );
      case 'heldOnFlatFeet': {
        const before = this.steps[this.current];
        return (
          next &&
          before?.timing.hold !== undefined &&
          inPhase >= timing[before.timing.hold] &&
          sense.feetFlat(t.footContactHeight) &&
          hip > t.riseMinHipHeight
        );
      }
    }
  }

  private enter(j: number): PhaseChange {
    this.current = j;
    this.phaseStartStep = this.stepCount;
    const step = this.steps[j];
    if (step?.blend === 'rise') this.progress = 0;
    return step?.blend === 'approach' ? 'approach' : 'none';
  }

  /** One step done (not while the motion is paused). */
  tick(): void {
    this.stepCount++;
  }

  /**
   * What the muscles aim at in this step (the brace excepted): the step's key pose, blended from
   * `from` (−1: the angles where its approach began; else a step's key pose) by `blend`, or by
   * `rise` per group of joints, with `effort` of their strength; `balance` whether the balance
   * reflex acts. Written into `aim` (reused: nothing allocates).
   */
  aim(out: PhaseAim): PhaseAim {
    const timing = this.timing;
    const n = this.steps.length;
    out.rise = null;
    out.riseLean = 0;
    if (this.current >= n) {
      // The stance held: the last key pose, all of it, at full strength.
      out.to = n - 1;
      out.from = n > 1 ? n - 2 : -1;
      out.blend = 1;
      out.effort = 1;
      out.balance = true;
      return out;
    }
    const step = this.steps[this.current]!;
    out.to = this.current;
    out.effort = timing![step.timing.effort];
    out.balance = step.reflex;
    if (step.blend === 'approach') {
      out.from = -1;
      out.blend = smoothstep(this.inPhase() / timing![step.timing.seconds]);
    } else {
      out.from = this.current - 1;
      out.blend = 1;
      // The legs and the trunk blend in the order the genes give, the arms over the whole rise.
      out.rise = riseBlends(this.progress, timing!.riseTrunkLag, timing!.riseLegLag);
      out.riseLean = timing!.riseLean;
    }
    return out;
  }
}

/** What the muscles aim at in one step (PhaseController.aim). */
export interface PhaseAim {
  /** Step whose key pose is blended from (−1: the angles where the approach began). */
  from: number;
  /** Step whose key pose is the target. */
  to: number;
  blend: number;
  /** The rise's blends per group of joints, or null: `blend` for all. */
  rise: RiseBlends | null;
  /** How much further (rad) the hips flex at the rise's middle (MotionTiming.riseLean; 0 but in a rise). */
  riseLean: number;
  /** Share of the joints' strength (0-1). */
  effort: number;
  /** Whether the balance reflex acts. */
  balance: boolean;
}

/** A PhaseAim to reuse. */
export function createPhaseAim(): PhaseAim {
  return { from: -1, to: 0, blend: 0, rise: null, riseLean: 0, effort: 1, balance: false };
}
