/**
 * One skeleton in its own Rapier world (with rapier.ts, the only code that touches the engine):
 * builds the 16-body impulse-joint ragdoll from the data in src/core/body, or restores a
 * saved world; steps it with the muscle model (muscles.ts) driving its joints; applies upward
 * impulses; plants a quiet stance's feet. The solver's precision follows what the body is doing
 * (docs/model.md, "Solver").
 */
import type RAPIER_NS from '@dimforge/rapier3d-compat';
import type { Rapier } from './rapier';
import { ANG_AXES } from './rapier';
import { PHYSICS } from './model';
import type { BodyPose, BoneDef, BoneName, Box, JointDef, MotionPlan, PoseSpec, Vec3 } from '../core/body';
import {
  ARTICULATED_JOINTS,
  BODY_BONES,
  BONES,
  add,
  bodyOrigin,
  bone,
  engineLimits,
  jointFrameRotation,
  localPoint,
  poseOnGround,
  scale,
  sub,
} from '../core/body';
import { BodyState, bodyIndex } from './bodyState';
import type { MusclePhase, MuscleSnapshot } from './muscles';
import { MuscleModel } from './muscles';
import { BodySense, FOOT_BONES } from './bodySense';

type World = RAPIER_NS.World;
type RigidBody = RAPIER_NS.RigidBody;

/** Collision groups: skeleton parts touch the ground only (self-collision off, see docs/model.md, "Skeleton"). */
const GROUP_GROUND = 0x0001;
const GROUP_SKELETON = 0x0002;
const groups = (membership: number, filter: number) => ((membership << 16) | filter) >>> 0;

/**
 * Sets the range of motion of the created joint `handle` as the engine enforces it: a joint
 * measured from the middle of its range (JointDef.frame) has its frame on the parent turned
 * there and its limits shifted by as much (engineLimits). Limits given in JointData are ignored
 * by Rapier 0.21: they are set on the created joint.
 */
export function setJointRange(rapier: Rapier, raw: RAPIER_NS.ImpulseJointSet['raw'], handle: number, def: JointDef): void {
  const frame = jointFrameRotation(def);
  if (frame) raw.jointSetFrameX1(handle, rapier.RotationOps.intoRaw({ x: frame[0], y: frame[1], z: frame[2], w: frame[3] }));
  const limits = engineLimits(def);
  for (let a = 0; a < (def.kind === 'hinge' ? 1 : 3); a++) raw.jointSetLimits(handle, ANG_AXES[a]!, limits[a]![0], limits[a]![1]);
}

/** JointAxesMask.LinX | JointAxesMask.LinZ: a planted foot's lock holds it on the ground plane only. */
const LOCK_GROUND_PLANE = 1 | 4;

/**
 * A whole world saved as bytes (Rapier's serialisation) with the handles that find the
 * skeleton's bodies (BODY_BONES order) and joints (ARTICULATED_JOINTS order) in it again.
 */
export interface WorldSnapshot {
  readonly bytes: Uint8Array;
  readonly bodyHandles: readonly number[];
  readonly jointHandles: readonly number[];
  /** The ground's body, and each foot's planted lock (FOOT_BONES order; null: not planted). */
  readonly groundHandle: number;
  readonly plantedHandles: readonly (number | null)[];
  /** The body's strength (a share of every joint's and of the power peak, see MuscleModel). */
  readonly strength: number;
}

/**
 * One deserialisation pipeline per engine, reused by every restore: `World.restoreSnapshot`
 * makes a new one per call and never frees it (docs/model.md, "Why the model is built this way").
 */
let restorePipeline: { rapier: Rapier; pipeline: RAPIER_NS.SerializationPipeline } | null = null;

export type { MusclePhase };

/** The solver settings of a step (docs/model.md, "Solver"). */
export interface SolverPrecision {
  /** Substeps of each engine step (Rapier's numSolverIterations). */
  readonly iterations: number;
  /** Iterations of each substep (Rapier's numInternalPgsIterations). */
  readonly pgsIterations: number;
  /** Engine steps the fixed step is taken in (1, or 2 half steps each with its own collision detection). */
  readonly halfSteps: number;
}

export class SkeletonWorld {
  readonly world: World;
  readonly bodies: ReadonlyMap<BoneName, RigidBody>;
  /** The bodies' state after the last step (read once per step). */
  readonly state: BodyState;
  /** What the body senses of itself: the muscle model's and the planted feet's one copy. */
  private readonly sense: BodySense;
  readonly muscles: MuscleModel;
  /** Steps taken since creation. */
  stepCount = 0;
  private precision: SolverPrecision | null = null;
  /** Steps taken at each solver precision (for the benchmark's like-for-like bare loop). */
  readonly stepsAt = new Map<SolverPrecision, number>();
  private readonly impulseVector = { x: 0, y: 0, z: 0 };
  private readonly impulsePoint = { x: 0, y: 0, z: 0 };
  private readonly scratch = new Float64Array(3);

  /** Handles of the articulated joints, ARTICULATED_JOINTS order. */
  private readonly jointHandles: readonly number[];
  private readonly ground: RigidBody;
  /**
   * Each foot's planted lock (FOOT_BONES order), or null: while the body stands quietly, a foot flat on
   * the ground is held where it stands on the ground plane (PHYSICS.plantedFoot).
   */
  private readonly planted: (RAPIER_NS.ImpulseJoint | null)[];
  /** An impulse was applied since the last step: no foot is planted on the next one. */
  private impulseSinceStep = false;

  private constructor(
    private readonly rapier: Rapier,
    world: World,
    bodies: Map<BoneName, RigidBody>,
    jointHandles: readonly number[],
    ground: RigidBody,
    planted: (RAPIER_NS.ImpulseJoint | null)[],
    configureMuscles: boolean,
    readonly strength: number,
  ) {
    this.world = world;
    this.bodies = bodies;
    this.jointHandles = jointHandles;
    this.ground = ground;
    this.planted = planted;
    this.state = new BodyState(BODY_BONES.map((n) => bodies.get(n)!));
    this.sense = new BodySense(this.state);
    this.muscles = new MuscleModel(world.impulseJoints.raw, jointHandles, this.state, this.sense, configureMuscles, strength);
  }

  /**
   * Builds the ground, the seat (a fixed box, as hard and rough as the ground; none when null) and
   * a skeleton at rest, either in a pose given as data (its lowest point resting on the ground) or
   * with explicit body transforms (a settled start state).
   */
  static create(rapier: Rapier, pose: PoseSpec | ReadonlyMap<BoneName, BodyPose>, seat: Box | null = null, strength = 1): SkeletonWorld {
    const world = new rapier.World({ x: 0, y: PHYSICS.gravity, z: 0 });
    world.timestep = PHYSICS.dt;
    world.numSolverIterations = PHYSICS.solver.contact.iterations;
    world.numInternalPgsIterations = PHYSICS.solver.contact.pgsIterations;
    world.integrationParameters.normalizedPredictionDistance = PHYSICS.predictionDistance;

    const ground = world.createRigidBody(rapier.RigidBodyDesc.fixed().setTranslation(0, -0.5, 0));
    world.createCollider(
      rapier.ColliderDesc.cuboid(50, 0.5, 50).setFriction(PHYSICS.groundFriction).setCollisionGroups(groups(GROUP_GROUND, 0xffff)),
      ground,
    );
    if (seat) {
      const half = scale(sub(seat.max, seat.min), 0.5);
      const centre = add(seat.min, half);
      const prop = world.createRigidBody(rapier.RigidBodyDesc.fixed().setTranslation(centre[0], centre[1], centre[2]));
      world.createCollider(
        rapier.ColliderDesc.cuboid(half[0], half[1], half[2])
          .setFriction(PHYSICS.groundFriction)
          .setCollisionGroups(groups(GROUP_GROUND, 0xffff)),
        prop,
      );
    }

    const placed = pose instanceof Map ? pose : poseOnGround(pose as PoseSpec);
    const bodies = new Map<BoneName, RigidBody>();
    for (const name of BODY_BONES) {
      const p = placed.get(name)!;
      const desc = rapier.RigidBodyDesc.dynamic()
        .setTranslation(p.position[0], p.position[1], p.position[2])
        .setRotation({ x: p.rotation[0], y: p.rotation[1], z: p.rotation[2], w: p.rotation[3] })
        // Sleeping is off: the solver leaves small noise on still bodies, and the rest rule
        // decides when a skeleton is static.
        .setCanSleep(false);
      const armature = bone(name).armature;
      if (armature)
        desc.setAdditionalMassProperties(0, { x: 0, y: 0, z: 0 }, { x: armature, y: armature, z: armature }, { x: 0, y: 0, z: 0, w: 1 });
      bodies.set(name, world.createRigidBody(desc));
    }
    for (const b of BONES) {
      world.createCollider(
        colliderFor(rapier, b.shape, bodyOrigin(b.body))
          .setMass(b.mass)
          .setFriction(PHYSICS.boneFriction)
          .setCollisionGroups(groups(GROUP_SKELETON, GROUP_GROUND)),
        bodies.get(b.body)!,
      );
    }

    // Limits and motors go through the raw joint set, axis by axis: a spherical joint comes back
    // without motor methods (docs/model.md, "Why the model is built this way").
    const raw = world.impulseJoints.raw;
    const handles: number[] = [];
    for (const def of ARTICULATED_JOINTS) {
      const parent = bodies.get(def.parentBody!)!;
      const child = bodies.get(def.child)!;
      const a1 = localPoint(def.parentBody!, def.anchor);
      const a2 = localPoint(def.child, def.anchor);
      const v1 = { x: a1[0], y: a1[1], z: a1[2] };
      const v2 = { x: a2[0], y: a2[1], z: a2[2] };
      // Both local frames are the identity: the joint's zero angle is the standing pose.
      const data = def.kind === 'hinge' ? rapier.JointData.revolute(v1, v2, { x: 1, y: 0, z: 0 }) : rapier.JointData.spherical(v1, v2);
      const joint = world.createImpulseJoint(data, parent, child, true);
      joint.setContactsEnabled(false);
      setJointRange(rapier, raw, joint.handle, def);
      for (let a = 0; a < (def.kind === 'hinge' ? 1 : 3); a++) {
        raw.jointConfigureMotorModel(joint.handle, ANG_AXES[a]!, rapier.MotorModel.ForceBased as number);
      }
      handles.push(joint.handle);
    }
    return new SkeletonWorld(rapier, world, bodies, handles, ground, [null, null], true, strength);
  }

  /**
   * A world identical to the one the snapshot was taken of (bodies, velocities, contacts and
   * solver warm start included), its muscles bracing the current pose.
   */
  static restore(rapier: Rapier, snapshot: WorldSnapshot): SkeletonWorld {
    return SkeletonWorld.restoreWorld(rapier, snapshot, true);
  }

  /**
   * A world identical to the one the snapshot was taken of, motors included: stepped with
   * stepFrozen, its muscle targets stay as they were when the snapshot was taken (the static
   * stability check, after Tao et al. 2022, "Learning to Get Up").
   */
  static restoreFrozen(rapier: Rapier, snapshot: WorldSnapshot): SkeletonWorld {
    return SkeletonWorld.restoreWorld(rapier, snapshot, false);
  }

  /**
   * A world identical to the one the snapshot was taken of, its muscles continuing the motion
   * saved at the same step, paused: stepped with step, the key-pose blends stay where they were
   * and the muscles go on as in that phase, the balance reflex from the crouch on (the paused-motion check, docs/model.md, "Motion genes").
   */
  static restorePaused(rapier: Rapier, snapshot: WorldSnapshot, muscles: MuscleSnapshot): SkeletonWorld {
    const sw = SkeletonWorld.restoreWorld(rapier, snapshot, false);
    sw.muscles.resume(muscles, true);
    return sw;
  }

  private static restoreWorld(rapier: Rapier, snapshot: WorldSnapshot, configureMuscles: boolean): SkeletonWorld {
    if (restorePipeline?.rapier !== rapier) restorePipeline = { rapier, pipeline: new rapier.SerializationPipeline() };
    const raw = restorePipeline.pipeline.raw.deserializeAll(snapshot.bytes);
    if (!raw) throw new Error('the world snapshot could not be deserialised');
    const world = rapier.World.fromRaw(raw);
    // fromRaw takes the parts out of the deserialised world but leaves its shell allocated.
    raw.free();
    const bodies = new Map<BoneName, RigidBody>();
    BODY_BONES.forEach((name, k) => {
      bodies.set(name, world.getRigidBody(snapshot.bodyHandles[k]!));
    });
    const planted = snapshot.plantedHandles.map((h) => (h === null ? null : world.getImpulseJoint(h)));
    return new SkeletonWorld(
      rapier,
      world,
      bodies,
      snapshot.jointHandles,
      world.getRigidBody(snapshot.groundHandle),
      planted,
      configureMuscles,
      snapshot.strength,
    );
  }

  /** The whole world as bytes, to be restored any number of times. */
  snapshot(): WorldSnapshot {
    return {
      bytes: this.world.takeSnapshot(),
      bodyHandles: BODY_BONES.map((name) => this.bodies.get(name)!.handle),
      jointHandles: this.jointHandles,
      groundHandle: this.ground.handle,
      plantedHandles: this.planted.map((j) => j?.handle ?? null),
      strength: this.strength,
    };
  }

  get musclePhase(): MusclePhase {
    return this.muscles.phase;
  }

  /** The motion the muscles perform from now on (a genome's motion genes, decoded), from a seat if `seated`. */
  perform(plan: MotionPlan, seated = false): void {
    this.muscles.perform(plan, seated);
  }

  /** Standing placement: the reflex holds the standing pose from the first step. */
  holdStanding(): void {
    this.muscles.holdStanding();
  }

  /** Height (m) of the centre of the two hip bones. */
  hipCenterHeight(): number {
    return this.sense.hipHeight();
  }

  /** Advances one fixed step: the muscle model, the solver's precision, the feet planted or not, the engine, the new state. */
  step(): void {
    this.muscles.update();
    const precision = this.solverPrecision();
    // The state is of the last step: after an impulse it does not show the motion yet.
    this.plantFeet(precision === PHYSICS.solver.standing && !this.impulseSinceStep);
    this.impulseSinceStep = false;
    this.advance(precision);
  }

  /** The foot is planted now (locked on the ground plane). */
  isPlanted(foot: 'L-Foot' | 'R-Foot'): boolean {
    return this.planted[FOOT_BONES.indexOf(foot)] !== null;
  }

  /**
   * Static friction that the solver does not hold (docs/model.md, "Solver"): while the body stands
   * quietly (`quiet`: the stand phase, every body slower than the standing speed), each foot with
   * every sole corner within PHYSICS.plantedFoot.soleHeight of the ground is locked where it is on
   * the ground plane (free to lift, tilt and turn); the lock goes the step the body moves or the
   * foot lifts.
   */
  private plantFeet(quiet: boolean): void {
    for (let f = 0; f < FOOT_BONES.length; f++) {
      const flat = quiet && this.sense.soleWithin(f, PHYSICS.plantedFoot.soleHeight);
      const lock = this.planted[f]!;
      if (!flat && lock) {
        this.world.removeImpulseJoint(lock, true);
        this.planted[f] = null;
      } else if (flat && !lock) {
        const foot = this.bodies.get(FOOT_BONES[f]!)!;
        const at = foot.translation();
        const g = this.ground.translation();
        const data = this.rapier.JointData.generic(
          { x: at.x - g.x, y: at.y - g.y, z: at.z - g.z },
          { x: 0, y: 0, z: 0 },
          { x: 1, y: 0, z: 0 },
          LOCK_GROUND_PLANE,
        );
        this.planted[f] = this.world.createImpulseJoint(data, this.ground, foot, true);
      }
    }
  }

  /** Advances one fixed step with the motors as they are (no muscle update), at the balancing precision. */
  stepFrozen(): void {
    this.advance(PHYSICS.solver.balancing);
  }

  private advance(precision: SolverPrecision): void {
    this.stepEngine(precision);
    this.state.read();
    this.stepCount++;
  }

  /** The engine alone, one fixed step at `precision` (the benchmark's bare loop calls it without the rest). */
  stepEngine(precision: SolverPrecision): void {
    this.setPrecision(precision);
    if (precision.halfSteps === 1) {
      this.world.step();
      return;
    }
    this.world.timestep = PHYSICS.dt / precision.halfSteps;
    try {
      for (let h = 0; h < precision.halfSteps; h++) this.world.step();
    } finally {
      this.world.timestep = PHYSICS.dt;
    }
  }

  /**
   * In flight the joints need few iterations; on the ground the contacts need more; crouching
   * and rising need many substeps; standing still needs many iterations in few substeps, or the
   * feet creep; a fast body on the ground needs two collision detections per step, or a part that
   * hits the ground stops while the parts joined to it go on (docs/model.md, "Solver").
   */
  private solverPrecision(): SolverPrecision {
    const solver = PHYSICS.solver;
    // Few substeps hold a quiet stance; a body that stumbles or falls from it needs many.
    const speed = this.state.fastestSpeed();
    if (this.muscles.phase === 'stand' && speed < solver.standingSpeed) return solver.standing;
    const impact = speed > solver.impactSpeed;
    // The reflex's tone drives every joint hard: even a body that hops keeps the full precision.
    if (this.muscles.reflexStarted) return impact ? solver.balancingImpact : solver.balancing;
    if (this.state.lowestPoint() > solver.airborneClearance) return solver.airborne;
    return impact ? solver.contactImpact : solver.contact;
  }

  private setPrecision(p: SolverPrecision): void {
    this.stepsAt.set(p, (this.stepsAt.get(p) ?? 0) + 1);
    if (p === this.precision) return;
    this.world.numSolverIterations = p.iterations;
    this.world.numInternalPgsIterations = p.pgsIterations;
    this.precision = p;
  }

  /**
   * Applies an upward impulse (N s) at a bone's reported point, on the body that carries it.
   * wakeUp is always true: an impulse on a sleeping body would be held back (docs/model.md, "Why the model is built this way").
   */
  applyUpwardImpulse(boneName: BoneName, impulse: number): void {
    this.applyImpulse(boneName, 0, impulse, 0);
  }

  /** Applies an impulse (N s, world axes) at a bone's reported point (tests and pushes); a planted foot is let go. */
  applyImpulse(boneName: BoneName, x: number, y: number, z: number): void {
    this.plantFeet(false);
    this.impulseSinceStep = true;
    const b = bone(boneName);
    const local = localPoint(b.body, b.center);
    this.state.pointOf(bodyIndex(b.body), local[0], local[1], local[2], this.scratch);
    const v = this.impulseVector;
    const p = this.impulsePoint;
    v.x = x;
    v.y = y;
    v.z = z;
    p.x = this.scratch[0]!;
    p.y = this.scratch[1]!;
    p.z = this.scratch[2]!;
    this.bodies.get(b.body)!.applyImpulseAtPoint(v, p, true);
  }

  bodyPose(name: BoneName): BodyPose {
    return this.state.bodyPose(bodyIndex(name));
  }

  readPose(): Map<BoneName, BodyPose> {
    const out = new Map<BoneName, BodyPose>();
    BODY_BONES.forEach((name, i) => {
      out.set(name, this.state.bodyPose(i));
    });
    return out;
  }

  free(): void {
    this.world.free();
  }
}

function colliderFor(rapier: Rapier, s: BoneDef['shape'], origin: Vec3): RAPIER_NS.ColliderDesc {
  if (s.kind === 'capsule') {
    const axis = sub(s.to, s.from);
    const half = Math.hypot(axis[0], axis[1], axis[2]) / 2;
    return rapier.ColliderDesc.capsule(half, s.radius)
      .setTranslation((s.from[0] + s.to[0]) / 2 - origin[0], (s.from[1] + s.to[1]) / 2 - origin[1], (s.from[2] + s.to[2]) / 2 - origin[2])
      .setRotation(rotationFromYTo(axis));
  }
  if (s.kind === 'sphere') {
    return rapier.ColliderDesc.ball(s.radius).setTranslation(s.center[0] - origin[0], s.center[1] - origin[1], s.center[2] - origin[2]);
  }
  return rapier.ColliderDesc.cuboid(s.halfExtents[0], s.halfExtents[1], s.halfExtents[2]).setTranslation(
    s.center[0] - origin[0],
    s.center[1] - origin[1],
    s.center[2] - origin[2],
  );
}

/** Rotation taking +y onto `dir` (Rapier capsules lie along their local y axis). */
function rotationFromYTo(dir: Vec3): { x: number; y: number; z: number; w: number } {
  const n = Math.hypot(dir[0], dir[1], dir[2]);
  const d: Vec3 = [dir[0] / n, dir[1] / n, dir[2] / n];
  // q = normalize(1 + y·d, y × d), with y × d = (d.z, 0, -d.x)
  const w = 1 + d[1];
  if (w < 1e-9) return { x: 1, y: 0, z: 0, w: 0 };
  const len = Math.hypot(d[2], d[0], w);
  return { x: d[2] / len, y: 0, z: -d[0] / len, w: w / len };
}
