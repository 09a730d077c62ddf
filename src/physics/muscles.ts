/**
 * The muscle model: one force-based motor per joint axis of the 15 articulated joints, driven
 * once per step from the bodies' state (read once into reused buffers, see bodyState.ts), along
 * the motion the genome's motion genes decide (src/core/body/motion.ts).
 *
 * Phases (docs/model.md, "Muscles"; which one, and what it aims at, the phase controller decides:
 * src/core/body/phases.ts, over the steps of GET_UP_STEPS):
 * - brace: the seated start, until the gather begins. The muscles hold the pose the body is in,
 *   isometrically, with a fraction of their strength: a "stiction spring" towards an anchor
 *   angle that is dragged along once the load exceeds the hold (a velocity motor has no memory of
 *   the pose and lets a loaded joint creep).
 * - gather: from the time the genes give, tone draws the joints from where they are to the
 *   gather key pose, with the gather's effort.
 * - crouch: the get-up reflex. Once the hips are lifted, the centre of mass is over the feet and
 *   a foot is on the ground, tone takes every joint to the crouch key pose.
 * - rise: once the crouch has been held long enough and both feet are flat, the tone targets
 *   blend from the crouch to the stance, with the balance reflex (ankle and hip strategies,
 *   sagittal and lateral) on top: the one part of the motion that is not evolved.
 * - stand: the rise is complete; tone holds the stance and balance goes on.
 * - fallen: the body fell after the reflex started; it gives up rising and braces the pose it
 *   lies in, as in the brace.
 * Every torque is capped by the joint's strength in the direction it acts (flexion, extension,
 * ...; JOINT_STRENGTH in src/core/body/joints.ts) plus its passive friction (PASSIVE_FRICTION),
 * scaled by the phase's effort and by the muscles' force-velocity relation (forceVelocityFactor),
 * and the body's mechanical power is governed to a person's (PHYSICS.muscle.peakPowerW).
 * What the triggers and the balance read of the body (its soles, support and hips) is sensed by
 * bodySense.ts.
 */
import type RAPIER_NS from '@dimforge/rapier3d-compat';
import { PHYSICS } from './model';
import type { JointDef, MotionPlan, MusclePhase, PhaseSense, PhaseState, PhaseThresholds, Quat, RiseBlends } from '../core/body';
import {
  ARTICULATED_JOINTS,
  GET_UP_STEPS,
  POSE_FLOATS,
  PhaseController,
  createPhaseAim,
  engineLimits,
  engineStrength,
  jointFrameRotation,
  toJointFrame,
} from '../core/body';
import type { BodyState } from './bodyState';
import { bodyIndex } from './bodyState';
import { ANG_AXES } from './rapier';
import type { BodySense } from './bodySense';
import { PELVIS } from './bodySense';
export type { MusclePhase };

/** Which balance term moves an axis's target (docs/model.md, "Muscles", Balance). */
enum BalanceRole {
  None,
  AnkleSagittal,
  AnkleLateral,
  HipSagittal,
  HipLateral,
}

/** The joints the rise's order moves together (riseBlends). */
enum RiseGroup {
  Rest,
  LeftLeg,
  RightLeg,
  Trunk,
}

function axisCount(def: JointDef): number {
  return def.kind === 'hinge' ? 1 : 3;
}

/**
 * Hill's force-velocity relation (Hill 1938), at the joint: the torque a muscle group makes
 * while shortening at `speed` (rad/s, ≥ 0) is T0 (1 − v) / (1 + v / k) with v = speed / maxSpeed
 * and k = a / F0 (PHYSICS.muscle). At v = 1 it makes none. Lengthening (the joint moving against
 * the torque) keeps T0: no eccentric gain is modelled, which errs on the weak side.
 */
export function forceVelocityFactor(speed: number, maxSpeed: number): number {
  if (speed <= 0) return 1;
  const v = speed / maxSpeed;
  if (v >= 1) return 0;
  return (1 - v) / (1 + v / PHYSICS.muscle.hillCurvature);
}

/** Which muscle group's ω_max an axis of a joint uses (PHYSICS.muscle.maxSpeed). */
function jointGroup(def: JointDef): keyof typeof PHYSICS.muscle.maxSpeed {
  const name = def.name.replace(/^[LR]-/, '');
  if (name === 'Spine2' || name === 'Spine3') return 'trunk';
  return name.toLowerCase() as keyof typeof PHYSICS.muscle.maxSpeed;
}

/** A muscle model's motion state at one step, to continue it in a restored world (see MuscleModel.resume). */
export interface MuscleSnapshot extends PhaseState {
  /** Whether the motion rises from a seat (MuscleModel.perform). */
  readonly seated: boolean;
  /** The gather, crouch and stance targets, the blend's start and the holds' anchors, axis by axis. */
  readonly targets: Float64Array;
  /** The joint angles the last update read (the next one's previous angles, for the joints' rates). */
  readonly angles: Float64Array;
  /** The motor settings last sent to the engine (what a snapshot of this step's world holds). */
  readonly configured: Float64Array;
}

export class MuscleModel {
  /**
   * Paused: the phases and the key-pose blends stay where they are, while the muscles go on as in
   * that phase: the balance reflex from the crouch on, the holds in the brace (the paused-motion
   * check, docs/model.md, "Motion genes").
   */
  private paused = false;
  /** Which key pose the muscles aim at, step by step (src/core/body/phases.ts). */
  private readonly controller = new PhaseController(GET_UP_STEPS, PHYSICS satisfies PhaseThresholds);
  /** What the controller's triggers read of the body. */
  private readonly phaseSense: PhaseSense;
  private readonly aim = createPhaseAim();
  private readonly raw: RAPIER_NS.ImpulseJointSet['raw'];
  private readonly state: BodyState;
  private readonly sense: BodySense;
  /**
   * Whether the crouch rises from a seat (a task with one, src/core/task): the hip strategy then
   * waits for the rise. Seated, the hips cannot move back, so the strategy, which flexes them to
   * move them back under a centre of mass ahead, only pitched the trunk forward off the seat
   * (and back over it, with the weight behind the feet): of 60 random genomes of the chair task,
   * none stood with it in the crouch, 2 without it (measured).
   */
  private seated = false;

  // One entry per joint axis (39), struct of arrays.
  /** Engine joint handles: Rapier's handles are the raw bits of a u64 read as an f64 (tiny denormals), so they need a Float64Array. */
  private readonly handle: Float64Array;
  private readonly rawAxis: Uint8Array;
  /** Index into the joint-angle buffer (3 per joint). */
  private readonly angleIndex: Uint16Array;
  private readonly capNegative: Float64Array;
  /** The power peak the governor holds the motors to (W): a person's (PHYSICS.muscle.peakPowerW) times the body's strength. */
  private readonly peakPowerW: number;
  private readonly capPositive: Float64Array;
  private readonly passive: Float64Array;
  private readonly stiffness: Float64Array;
  /** ω_max of the axis's muscles (rad/s), see forceVelocityFactor. */
  private readonly maxSpeed: Float64Array;
  /** The axis's range of motion (rad): no target lies beyond it. */
  private readonly limitLow: Float64Array;
  private readonly limitHigh: Float64Array;
  /** Each step's key-pose targets (rad, GET_UP_STEPS order) and the angles an approach starts from. */
  private readonly keyPoses: Float64Array[];
  private readonly blendFrom: Float64Array;
  /** Joint name and axis of each motor axis, to read key poses into. */
  private readonly axisJoints: readonly { readonly name: JointDef['name']; readonly axis: number }[];
  private readonly role: Uint8Array;
  /** Which of the rise's blends an axis follows (RiseGroup, see riseBlends). */
  private readonly riseGroup: Uint8Array;
  /** How an axis's target moves with the rise's lean (MotionTiming.riseLean): −1 at the hips' flexion axes (flexion is negative), else 0. */
  private readonly leanSign: Float64Array;
  private readonly anchor: Float64Array;
  /** This step's motor settings before the power governor: target, stiffness, damping, cap (N m). */
  private readonly pending: Float64Array;
  /** This step's shortening speed of each axis's acting muscles (rad/s, 0 when lengthening). */
  private readonly shortening: Float64Array;
  private readonly configured: Float64Array;

  private readonly jointParents: Uint8Array;
  private readonly jointChildren: Uint8Array;
  /** Each joint's frame (JointDef.frame; null: the zero pose), and the index of its first motor axis. */
  private readonly jointFrames: readonly (Quat | null)[];
  private readonly firstAxis: readonly number[];
  private readonly angles: Float64Array;
  private readonly previousAngles: Float64Array;
  /** One joint's angles after the step (momentAfterStep). */
  private readonly momentAngles = new Float64Array(3);
  private readonly com = new Float64Array(6);
  private readonly point = new Float64Array(3);
  /** Balance error [forward, left] (m), see balanceError. */
  private readonly error = new Float64Array(2);
  /**
   * Largest power (W) the motors could have delivered in any step: the sum over the axes of
   * cap × shortening speed, after the governor. The motors' real work is at most this.
   */
  peakPowerBoundW = 0;

  /**
   * `configure` false leaves the motors as the engine has them (a restored world whose muscle
   * targets are to stay frozen, see SkeletonWorld.restoreFrozen); true braces the current pose.
   * `strength` scales every joint's strength and the power peak (0.4 to 1, a weaker body's, as
   * Learning to Get Up's weak character, Tao et al. 2022).
   */
  constructor(
    raw: RAPIER_NS.ImpulseJointSet['raw'],
    jointHandles: readonly number[],
    state: BodyState,
    sense: BodySense,
    configure = true,
    strength = 1,
  ) {
    this.raw = raw;
    this.state = state;
    this.sense = sense;
    const axes: { joint: number; def: JointDef; axis: number }[] = [];
    ARTICULATED_JOINTS.forEach((def, joint) => {
      for (let axis = 0; axis < axisCount(def); axis++) axes.push({ joint, def, axis });
    });
    const n = axes.length;
    this.handle = Float64Array.from(axes, (a) => jointHandles[a.joint]!);
    this.rawAxis = Uint8Array.from(axes, (a) => ANG_AXES[a.axis]!);
    this.angleIndex = Uint16Array.from(axes, (a) => a.joint * 3 + a.axis);
    const strengths = ARTICULATED_JOINTS.map(engineStrength);
    const limits = ARTICULATED_JOINTS.map(engineLimits);
    this.capNegative = Float64Array.from(axes, (a) => strength * strengths[a.joint]![a.axis]![0]);
    this.capPositive = Float64Array.from(axes, (a) => strength * strengths[a.joint]![a.axis]![1]);
    this.peakPowerW = strength * PHYSICS.muscle.peakPowerW;
    this.passive = Float64Array.from(axes, (a) => a.def.passiveFriction);
    this.stiffness = Float64Array.from(axes, (a) => a.def.toneStiffness);
    this.maxSpeed = Float64Array.from(axes, (a) => PHYSICS.muscle.maxSpeed[jointGroup(a.def)]);
    this.limitLow = Float64Array.from(axes, (a) => limits[a.joint]![a.axis]![0]);
    this.limitHigh = Float64Array.from(axes, (a) => limits[a.joint]![a.axis]![1]);
    this.keyPoses = GET_UP_STEPS.map(() => new Float64Array(n));
    this.blendFrom = new Float64Array(n);
    this.axisJoints = axes.map((a) => ({ name: a.def.name, axis: a.axis }));
    this.role = Uint8Array.from(axes, (a) => {
      const ankle = a.def.name.endsWith('Ankle');
      const hip = a.def.name.endsWith('Hip');
      if (a.axis === 0) return ankle ? BalanceRole.AnkleSagittal : hip ? BalanceRole.HipSagittal : BalanceRole.None;
      if (a.axis === 2) return ankle ? BalanceRole.AnkleLateral : hip ? BalanceRole.HipLateral : BalanceRole.None;
      return BalanceRole.None;
    });
    this.riseGroup = Uint8Array.from(axes, (a) => {
      if (/Knee|Ankle/.test(a.def.name)) return a.def.name.startsWith('L-') ? RiseGroup.LeftLeg : RiseGroup.RightLeg;
      return /Hip|Spine|Neck/.test(a.def.name) ? RiseGroup.Trunk : RiseGroup.Rest;
    });
    this.leanSign = Float64Array.from(axes, (a) => (a.axis === 0 && a.def.name.endsWith('Hip') ? -1 : 0));
    this.anchor = new Float64Array(n);
    this.pending = new Float64Array(n * 4);
    this.shortening = new Float64Array(n);
    // target, stiffness, damping, cap as last sent to the engine (NaN: never)
    this.configured = new Float64Array(n * 4).fill(NaN);
    this.jointParents = Uint8Array.from(ARTICULATED_JOINTS, (d) => bodyIndex(d.parentBody!));
    this.jointChildren = Uint8Array.from(ARTICULATED_JOINTS, (d) => bodyIndex(d.child));
    this.jointFrames = ARTICULATED_JOINTS.map(jointFrameRotation);
    this.firstAxis = ARTICULATED_JOINTS.map((_, j) => axes.findIndex((a) => a.joint === j));
    for (const targets of this.keyPoses) this.toJointFrames(targets);
    this.angles = new Float64Array(ARTICULATED_JOINTS.length * 3);
    this.previousAngles = new Float64Array(ARTICULATED_JOINTS.length * 3);
    this.readAngles();
    this.previousAngles.set(this.angles);
    this.resetAnchors();
    this.phaseSense = {
      hipHeight: () => sense.hipHeight(),
      footOnGround: (height) => sense.footOnGround(height),
      feetFlat: (height) => sense.feetFlat(height),
      supportDistance: () => this.supportDistance(),
    };
    if (configure) this.hold();
  }

  get phase(): MusclePhase {
    return this.controller.phase;
  }

  /** Whether the get-up reflex has started (the crouch's trigger fired and the body has not fallen). */
  get reflexStarted(): boolean {
    return this.controller.reflexStarted;
  }

  /** The motion to perform from now on (the genome's motion genes, decoded), from a seat if `seated`. */
  perform(plan: MotionPlan, seated = false): void {
    this.controller.perform(plan.timing);
    this.seated = seated;
    GET_UP_STEPS.forEach((step, k) => {
      const targets = this.keyPoses[k]!;
      const pose = plan.poses[step.pose];
      this.axisJoints.forEach(({ name, axis }, a) => {
        targets[a] = pose[name]?.[axis] ?? 0;
      });
      this.toJointFrames(targets);
    });
  }

  /** A key pose's targets (per axis, the zero pose's angles) read in the joints' frames, where a joint has one (JointDef.frame). */
  private toJointFrames(targets: Float64Array): void {
    this.jointFrames.forEach((frame, j) => {
      if (!frame) return;
      const a = this.firstAxis[j]!;
      const t = toJointFrame(frame, [targets[a]!, targets[a + 1]!, targets[a + 2]!]);
      targets[a] = t[0];
      targets[a + 1] = t[1];
      targets[a + 2] = t[2];
    });
  }

  /** Standing placement (tests): the reflex holds the stance (the zero pose without a plan) from the first step. */
  holdStanding(): void {
    this.controller.holdStanding();
    this.drive();
  }

  /** This model's motion state now (the restored world of a snapshot taken at this step can resume it). */
  save(): MuscleSnapshot {
    const n = this.anchor.length;
    const targets = new Float64Array(n * 5);
    this.motionTargets().forEach((a, k) => {
      targets.set(a, k * n);
    });
    return {
      ...this.controller.save(),
      seated: this.seated,
      targets,
      angles: Float64Array.from(this.angles),
      configured: Float64Array.from(this.configured),
    };
  }

  /**
   * Continues the motion saved in `saved` (in the world restored from a snapshot of the same step),
   * paused there if `paused`: no phase ends and no blend moves on, the muscles go on as in that
   * phase (from the crouch on, the balance reflex balancing).
   */
  resume(saved: MuscleSnapshot, paused: boolean): void {
    this.controller.restore(saved);
    this.seated = saved.seated;
    const n = this.anchor.length;
    this.motionTargets().forEach((a, k) => {
      a.set(saved.targets.subarray(k * n, (k + 1) * n));
    });
    this.angles.set(saved.angles);
    // The restored engine's motors are the snapshot's, i.e. what was last sent: the cache carries over.
    this.configured.set(saved.configured);
    this.paused = paused;
  }

  /** The per-axis arrays a MuscleSnapshot's `targets` holds, in its order. */
  private motionTargets(): Float64Array[] {
    return [...this.keyPoses, this.blendFrom, this.anchor];
  }

  /** The index of motor axis `axis` of the joint named `name` (see momentAfterStep). */
  axisIndex(name: JointDef['name'], axis: number): number {
    const a = this.axisJoints.findIndex((j) => j.name === name && j.axis === axis);
    if (a < 0) throw new Error(`no motor axis ${axis} on joint ${name}`);
    return a;
  }

  /**
   * The moment (N m, in the joint's frame, positive turning the axis's angle up) that motor axis
   * `a` applied over the step just taken, from the state read after it. Rapier's position motor
   * is an implicit spring-damper: its torque is k (target − θ) − d θ̇ with θ at the step's end and
   * θ̇ over the step, clamped at the cap last sent, which the engine applies both ways. It is what
   * the muscles (and the passive friction within the cap) exert; a joint's limit is a constraint
   * of its own and not in it. For the joint moments of the experiment's sit-to-stand figures.
   */
  momentAfterStep(a: number): number {
    const i = this.angleIndex[a]!;
    const joint = Math.floor(i / 3);
    this.state.jointAngles(this.jointParents[joint]!, this.jointChildren[joint]!, this.momentAngles, 0, this.jointFrames[joint]);
    const angle = this.momentAngles[i - joint * 3]!;
    const c = a * 4;
    const cfg = this.configured;
    const torque = cfg[c + 1]! * (cfg[c]! - angle) - (cfg[c + 2]! * (angle - this.angles[i]!)) / PHYSICS.dt;
    const cap = cfg[c + 3]!;
    return torque > cap ? cap : torque < -cap ? -cap : torque;
  }

  /** Runs the model for the coming step from the state read after the last one. */
  update(): void {
    this.previousAngles.set(this.angles);
    this.readAngles();
    this.state.centreOfMass(this.com);
    // Paused, the phase and its blends stay where they are; the muscles go on as in that phase.
    if (!this.paused) {
      const change = this.controller.advance(this.phaseSense);
      // A key pose is approached from where the joints are, not from where the last target was.
      if (change === 'approach') {
        for (let a = 0; a < this.blendFrom.length; a++) this.blendFrom[a] = this.angles[this.angleIndex[a]!]!;
      } else if (change === 'fallen') {
        // A fallen body gives up rising and braces the pose it fell in.
        this.resetAnchors();
      }
    }
    if (this.controller.bracing) this.hold();
    else this.drive();
    if (!this.paused) this.controller.tick();
  }

  private readAngles(): void {
    for (let j = 0; j < this.jointParents.length; j++)
      this.state.jointAngles(this.jointParents[j]!, this.jointChildren[j]!, this.angles, j * 3, this.jointFrames[j]);
  }

  /** Anchors every joint's hold at its current angle (a joint at rest stays where it is). */
  resetAnchors(): void {
    for (let a = 0; a < this.anchor.length; a++) this.anchor[a] = this.angles[this.angleIndex[a]!]!;
  }

  /**
   * Brace (and fallen): the stiction spring of every axis, capped by braceFraction of the joint's
   * strength plus its passive friction.
   */
  private hold(): void {
    const fraction = PHYSICS.braceFraction;
    for (let a = 0; a < this.anchor.length; a++) {
      const negative = fraction * this.capNegative[a]! + this.passive[a]!;
      const positive = fraction * this.capPositive[a]! + this.passive[a]!;
      const k = (PHYSICS.holdStiffnessPerNm * (negative + positive)) / 2;
      const angle = this.angles[this.angleIndex[a]!]!;
      // The anchor follows once the joint has slipped further than the hold can pull it back.
      if (angle - this.anchor[a]! > negative / k) this.anchor[a] = angle - negative / k;
      else if (this.anchor[a]! - angle > positive / k) this.anchor[a] = angle + positive / k;
      this.motor(a, this.anchor[a]!, k, k * PHYSICS.holdDampingRatio, negative, positive);
    }
    this.applyMotors();
  }

  /** Gather, crouch, rise and stand: tone towards the phase's key pose, plus balance from the crouch on. */
  private drive(): void {
    // The phase's share of strength, and how far its targets have blended from `from` to `to`.
    const aim = this.controller.aim(this.aim);
    const effort = aim.effort;
    const blend = aim.blend;
    const from = aim.from < 0 ? this.blendFrom : this.keyPoses[aim.from]!;
    const to = this.keyPoses[aim.to]!;
    const rise = aim.rise;
    const riseLean = aim.riseLean;
    if (aim.balance) this.balanceError();
    else this.error.fill(0);
    const sagittal = this.error[0]!;
    const lateral = this.error[1]!;
    const b = PHYSICS.balance;
    // Centre of mass ahead: plantar flex (x > 0) to push it back; standing, not so far that the
    // body tips onto its toes (PHYSICS.balance.ankleSagittalMax). One correction for both ankles.
    const standing = this.controller.standing;
    const ankleSagittal = standing
      ? Math.max(-b.ankleSagittalMax, Math.min(b.ankleSagittalMax, b.ankleSagittal * sagittal))
      : b.ankleSagittal * sagittal;
    // Seated, the hip strategy waits for the rise (see `seated`): in the crouch, a balanced approach.
    const hipsWait = this.seated && aim.balance && rise === null && !standing;
    for (let a = 0; a < this.anchor.length; a++) {
      let target: number;
      if (rise === null) target = from[a]! * (1 - blend) + to[a]! * blend;
      else {
        const w = this.riseWeight(rise, this.riseGroup[a] as RiseGroup);
        target = from[a]! * (1 - w) + to[a]! * w + this.leanSign[a]! * riseLean * rise.lean;
      }
      switch (this.role[a] as BalanceRole) {
        case BalanceRole.AnkleSagittal:
          target += ankleSagittal;
          break;
        case BalanceRole.AnkleLateral:
          // Centre of mass to the left (+x): tilt the shanks back to the right (z < 0).
          target -= b.ankleLateral * lateral;
          break;
        case BalanceRole.HipLateral:
          // The hips turn the other way, so that the legs tilt as a parallelogram under a level pelvis.
          target += b.hipLateral * lateral;
          break;
        case BalanceRole.HipSagittal:
          if (!hipsWait) target += b.hipSagittal * sagittal;
          break;
        case BalanceRole.None:
          break;
      }
      const k = this.stiffness[a]!;
      this.motor(
        a,
        target,
        k,
        k * PHYSICS.toneDampingRatio,
        effort * this.capNegative[a]! + this.passive[a]!,
        effort * this.capPositive[a]! + this.passive[a]!,
      );
    }
    this.applyMotors();
  }

  /** The blend of the rise's group `group` (riseBlends). */
  private riseWeight(rise: RiseBlends, group: RiseGroup): number {
    switch (group) {
      case RiseGroup.LeftLeg:
        return rise.leftLeg;
      case RiseGroup.RightLeg:
        return rise.rightLeg;
      case RiseGroup.Trunk:
        return rise.trunk;
      default:
        return rise.rest;
    }
  }

  /**
   * Prepares axis a's position motor: torque k (target - angle) - d · rate, capped by the
   * strength of the direction it acts in (predicted from the current angle and rate) times the
   * force-velocity factor of the speed at which that direction's muscles shorten.
   */
  private motor(a: number, aim: number, k: number, d: number, capNegative: number, capPositive: number): void {
    // Balance's corrections can carry a key pose's target past the range of motion: a muscle
    // pulling into the limit drives the joint through it when the body lands (measured: 6.6°).
    const low = this.limitLow[a]!;
    const high = this.limitHigh[a]!;
    const target = aim < low ? low : aim > high ? high : aim;
    const i = this.angleIndex[a]!;
    const rate = (this.angles[i]! - this.previousAngles[i]!) / PHYSICS.dt;
    const torque = k * (target - this.angles[i]!) - d * rate;
    const shortening = torque >= 0 ? rate : -rate;
    const speed = shortening > 0 ? shortening : 0;
    const p = a * 4;
    this.pending[p] = target;
    this.pending[p + 1] = k;
    this.pending[p + 2] = d;
    this.pending[p + 3] = (torque >= 0 ? capPositive : capNegative) * forceVelocityFactor(speed, this.maxSpeed[a]!);
    this.shortening[a] = speed;
  }

  /**
   * The power governor, then the engine: if the motors at their caps would deliver more power
   * (Σ cap × shortening speed) than a person's peak (PHYSICS.muscle.peakPowerW), every
   * shortening axis's cap is scaled down to it. The engine is only called when something changed.
   */
  private applyMotors(): void {
    const n = this.shortening.length;
    let power = 0;
    for (let a = 0; a < n; a++) power += this.pending[a * 4 + 3]! * this.shortening[a]!;
    const limit = this.peakPowerW;
    const scale = power > limit ? limit / power : 1;
    if (power * scale > this.peakPowerBoundW) this.peakPowerBoundW = power * scale;
    const cfg = this.configured;
    for (let a = 0; a < n; a++) {
      const c = a * 4;
      const target = this.pending[c]!;
      const k = this.pending[c + 1]!;
      const d = this.pending[c + 2]!;
      const cap = this.shortening[a]! > 0 ? this.pending[c + 3]! * scale : this.pending[c + 3]!;
      if (cfg[c] !== target || cfg[c + 1] !== k || cfg[c + 2] !== d) {
        this.raw.jointConfigureMotorPosition(this.handle[a]!, this.rawAxis[a]!, target, k, d);
        cfg[c] = target;
        cfg[c + 1] = k;
        cfg[c + 2] = d;
      }
      if (cfg[c + 3] !== cap) {
        this.raw.jointSetMotorMaxForce(this.handle[a]!, this.rawAxis[a]!, cap);
        cfg[c + 3] = cap;
      }
    }
  }

  /** Horizontal distance (m) of the centre of mass from the middle of the soles. */
  private supportDistance(): number {
    this.sense.supportCentre(this.point);
    return Math.hypot(this.com[0]! - this.point[0]!, this.com[2]! - this.point[2]!);
  }

  /**
   * Balance error (m) into this.error: the centre of mass led by its velocity minus the middle
   * of the soles, in the pelvis's heading frame: [forward, left].
   */
  private balanceError(): void {
    this.sense.supportCentre(this.point);
    const com = this.com;
    const lead = PHYSICS.balance.velocityLead;
    const ex = com[0]! + lead * com[3]! - this.point[0]!;
    const ez = com[2]! + lead * com[5]! - this.point[2]!;
    // Heading: the pelvis's forward axis (+z of its frame) on the ground plane.
    this.state.pointOf(PELVIS, 0, 0, 1, this.point);
    const o = PELVIS * POSE_FLOATS;
    let fx = this.point[0]! - this.state.pose[o]!;
    let fz = this.point[2]! - this.state.pose[o + 2]!;
    const len = Math.hypot(fx, fz) || 1;
    fx /= len;
    fz /= len;
    // left = up × forward
    this.error[0] = ex * fx + ez * fz;
    this.error[1] = ex * fz - ez * fx;
  }
}
