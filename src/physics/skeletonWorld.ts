/**
 * One skeleton in its own Rapier world (with rapier.ts, the only code that touches the engine).
 * Builds the 16-body impulse-joint ragdoll from the data in src/core/skeleton.ts, runs the
 * muscle model (joint friction, then the get-up reflex) and applies upward impulses.
 *
 * Muscle model, per joint axis, one force-based motor at a time:
 * - friction: a stiction spring that holds the current pose against loads below the joint's
 *   friction torque (the seated start, the body in flight, a fallen body);
 * - tuck: once the body's weight is over its feet, tone pulls every joint towards a squat;
 * - rise: with both feet down, the tone targets blend from the squat to the standing pose over
 *   2 s, the ankles correcting the balance of the centre of mass over the feet;
 * - fallen: if the hips drop to the ground after the reflex started, friction takes over again.
 */
import type RAPIER_NS from '@dimforge/rapier3d-compat';
import type { Rapier } from './rapier';
import { PHYSICS } from '../core/physicsModel';
import type { BodyPose, BoneDef, BoneName, JointDef, PoseSpec } from '../core/skeleton';
import {
  ARTICULATED_JOINTS,
  BODY_BONES,
  BONES,
  SQUAT_POSE,
  bodyOrigin,
  bone,
  boneWorldPoint,
  poseOnGround,
  soleCorners,
} from '../core/skeleton';
import type { Quat, Vec3 } from '../core/math';
import { jointAxisAngles, quatConjugate, quatMultiply, sub } from '../core/math';

type World = RAPIER_NS.World;
type RigidBody = RAPIER_NS.RigidBody;

/** Collision groups: skeleton parts touch the ground only (self-collision off, see README). */
const GROUP_GROUND = 0x0001;
const GROUP_SKELETON = 0x0002;
const groups = (membership: number, filter: number) => ((membership << 16) | filter) >>> 0;

/** RawJointAxis.AngX, AngY, AngZ. */
const ANG_AXES = [3, 4, 5] as const;
const ZERO3: Vec3 = [0, 0, 0];
const SOLES = { L: soleCorners('L'), R: soleCorners('R') };

interface MuscleAxis {
  /** Index 0..2 of the joint axis (x, y, z). */
  readonly axis: 0 | 1 | 2;
  /** Friction anchor angle (rad). */
  anchor: number;
}

interface JointRuntime {
  readonly def: JointDef;
  readonly handle: number;
  readonly parent: RigidBody;
  readonly child: RigidBody;
  readonly axes: MuscleAxis[];
  readonly isAnkle: boolean;
}

/**
 * A whole world saved as bytes (Rapier's serialisation) with the handles that find the
 * skeleton's bodies (BODY_BONES order) and joints (ARTICULATED_JOINTS order) in it again.
 */
export interface WorldSnapshot {
  readonly bytes: Uint8Array;
  readonly bodyHandles: readonly number[];
  readonly jointHandles: readonly number[];
}

/**
 * One deserialisation pipeline per engine, reused by every restore: `World.restoreSnapshot`
 * makes a new one per call and never frees it (README, "Why the model is built this way").
 */
let restorePipeline: { rapier: Rapier; pipeline: RAPIER_NS.SerializationPipeline } | null = null;

/** Phases of the muscle model: passive friction, the get-up reflex (tuck, rise), fallen. */
export type MuscleMode = 'friction' | 'tuck' | 'rise' | 'fallen';

export class SkeletonWorld {
  readonly world: World;
  readonly bodies: ReadonlyMap<BoneName, RigidBody>;
  private readonly joints: JointRuntime[];
  private mode: MuscleMode = 'friction';
  private phaseStartStep = 0;
  /** Progress of the rise, 0 (squat) to 1 (standing). */
  private riseProgress = 0;
  /** Steps taken since creation. */
  stepCount = 0;

  private constructor(world: World, bodies: Map<BoneName, RigidBody>, joints: JointRuntime[]) {
    this.world = world;
    this.bodies = bodies;
    this.joints = joints;
  }

  /**
   * Builds the ground and a skeleton at rest, either in a pose given as data (its lowest point
   * resting on the ground) or with explicit body transforms (a settled start state).
   */
  static create(rapier: Rapier, pose: PoseSpec | ReadonlyMap<BoneName, BodyPose>): SkeletonWorld {
    const world = new rapier.World({ x: 0, y: PHYSICS.gravity, z: 0 });
    world.timestep = PHYSICS.dt;
    world.numSolverIterations = PHYSICS.solverIterations;
    world.numInternalPgsIterations = PHYSICS.internalPgsIterations;

    const ground = world.createRigidBody(rapier.RigidBodyDesc.fixed().setTranslation(0, -0.5, 0));
    world.createCollider(
      rapier.ColliderDesc.cuboid(50, 0.5, 50)
        .setFriction(PHYSICS.groundFriction)
        .setCollisionGroups(groups(GROUP_GROUND, 0xffff)),
      ground,
    );

    const placed = pose instanceof Map ? pose : poseOnGround(pose as PoseSpec);
    const bodies = new Map<BoneName, RigidBody>();
    for (const name of BODY_BONES) {
      const p = placed.get(name)!;
      const body = world.createRigidBody(
        rapier.RigidBodyDesc.dynamic()
          .setTranslation(p.position[0], p.position[1], p.position[2])
          .setRotation({ x: p.rotation[0], y: p.rotation[1], z: p.rotation[2], w: p.rotation[3] })
          // Sleeping is off: the solver leaves ~0.01 rad/s of noise on still bodies, and the rest
          // rule decides when a skeleton is static.
          .setCanSleep(false),
      );
      bodies.set(name, body);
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
    // without motor methods (README, "Why the model is built this way").
    const raw = world.impulseJoints.raw;
    const handles: number[] = [];
    for (const def of ARTICULATED_JOINTS) {
      const parent = bodies.get(def.parentBody!)!;
      const child = bodies.get(def.child)!;
      const a1 = sub(def.anchor, bodyOrigin(def.parentBody!));
      const a2 = sub(def.anchor, bodyOrigin(def.child));
      const v1 = { x: a1[0], y: a1[1], z: a1[2] };
      const v2 = { x: a2[0], y: a2[1], z: a2[2] };
      // Both local frames are the identity: the joint's zero angle is the standing pose.
      const data =
        def.kind === 'hinge' ? rapier.JointData.revolute(v1, v2, { x: 1, y: 0, z: 0 }) : rapier.JointData.spherical(v1, v2);
      const joint = world.createImpulseJoint(data, parent, child, true);
      joint.setContactsEnabled(false);
      for (let a = 0; a < axisCount(def); a++) {
        const [min, max] = def.limits[a]!;
        // Limits given in JointData are ignored by Rapier 0.21: set them on the created joint.
        raw.jointSetLimits(joint.handle, ANG_AXES[a]!, min, max);
        raw.jointConfigureMotorModel(joint.handle, ANG_AXES[a]!, rapier.MotorModel.ForceBased as number);
      }
      handles.push(joint.handle);
    }
    return SkeletonWorld.assemble(world, bodies, handles);
  }

  /**
   * A world identical to the one the snapshot was taken of (bodies, velocities, contacts and
   * solver warm start included), its muscles back to friction anchored at the current pose.
   */
  static restore(rapier: Rapier, snapshot: WorldSnapshot): SkeletonWorld {
    if (restorePipeline?.rapier !== rapier) restorePipeline = { rapier, pipeline: new rapier.SerializationPipeline() };
    const raw = restorePipeline.pipeline.raw.deserializeAll(snapshot.bytes);
    if (!raw) throw new Error('the world snapshot could not be deserialised');
    const world = rapier.World.fromRaw(raw);
    // fromRaw takes the parts out of the deserialised world but leaves its shell allocated.
    raw.free();
    const bodies = new Map<BoneName, RigidBody>();
    BODY_BONES.forEach((name, k) => bodies.set(name, world.getRigidBody(snapshot.bodyHandles[k]!)));
    return SkeletonWorld.assemble(world, bodies, snapshot.jointHandles);
  }

  private static assemble(world: World, bodies: Map<BoneName, RigidBody>, jointHandles: readonly number[]): SkeletonWorld {
    const joints = ARTICULATED_JOINTS.map((def, k): JointRuntime => ({
      def,
      handle: jointHandles[k]!,
      parent: bodies.get(def.parentBody!)!,
      child: bodies.get(def.child)!,
      axes: Array.from({ length: axisCount(def) }, (_, a) => ({ axis: a as 0 | 1 | 2, anchor: 0 })),
      isAnkle: def.name.endsWith('Ankle'),
    }));
    const sw = new SkeletonWorld(world, bodies, joints);
    sw.resetFrictionAnchors();
    return sw;
  }

  /** The whole world as bytes, to be restored any number of times. */
  snapshot(): WorldSnapshot {
    return {
      bytes: this.world.takeSnapshot(),
      bodyHandles: BODY_BONES.map((name) => this.bodies.get(name)!.handle),
      jointHandles: this.joints.map((j) => j.handle),
    };
  }

  get muscleMode(): MuscleMode {
    return this.mode;
  }

  /** Relative rotation angles (rad) of a joint, as the engine's limits and motors measure them. */
  private jointAngles(j: JointRuntime): Vec3 {
    const qp = toQuat(j.parent.rotation());
    const qc = toQuat(j.child.rotation());
    return jointAxisAngles(quatMultiply(quatConjugate(qp), qc));
  }

  /** Anchors every joint's friction at its current angle (a joint at rest stays where it is). */
  private resetFrictionAnchors(): void {
    for (const j of this.joints) {
      const angles = this.jointAngles(j);
      for (const ax of j.axes) {
        ax.anchor = angles[ax.axis];
        this.configureFriction(j, ax);
      }
    }
  }

  private configureFriction(j: JointRuntime, ax: MuscleAxis): void {
    const raw = this.world.impulseJoints.raw;
    const stiffness = PHYSICS.frictionStiffnessPerNm * j.def.friction;
    raw.jointConfigureMotorPosition(j.handle, ANG_AXES[ax.axis]!, ax.anchor, stiffness, stiffness * PHYSICS.frictionDampingRatio);
    raw.jointSetMotorMaxForce(j.handle, ANG_AXES[ax.axis]!, j.def.friction);
  }

  /** Drags friction anchors that the joint has slipped past (the stiction spring's memory). */
  private updateFriction(): void {
    const slip = 1 / PHYSICS.frictionStiffnessPerNm; // T / stiffness, in rad
    for (const j of this.joints) {
      const angles = this.jointAngles(j);
      for (const ax of j.axes) {
        const d = angles[ax.axis] - ax.anchor;
        if (d > slip || d < -slip) {
          ax.anchor = angles[ax.axis] - Math.sign(d) * slip;
          this.configureFriction(j, ax);
        }
      }
    }
  }

  /**
   * Drives every joint axis with postural tone towards the squat blended into the standing pose
   * (blend 0 to 1); `sagittal` and `lateral` balance errors (m) move the ankle targets.
   */
  private setToneTargets(blend: number, sagittal = 0, lateral = 0): void {
    const raw = this.world.impulseJoints.raw;
    for (const j of this.joints) {
      const squat = SQUAT_POSE.joints[j.def.name] ?? ZERO3;
      for (const ax of j.axes) {
        const k = j.def.tone.stiffness;
        let target = squat[ax.axis] * (1 - blend);
        if (j.isAnkle) {
          // Centre of mass ahead: plantar flex (x > 0); to the +x side: tilt the shank back (z < 0).
          if (ax.axis === 0) target += PHYSICS.balanceAnkleGain * sagittal;
          if (ax.axis === 2) target -= PHYSICS.balanceAnkleGain * lateral;
        }
        raw.jointConfigureMotorPosition(j.handle, ANG_AXES[ax.axis]!, target, k, k * PHYSICS.toneDampingRatio);
        raw.jointSetMotorMaxForce(j.handle, ANG_AXES[ax.axis]!, j.def.tone.maxTorque);
      }
    }
  }

  /** Standing placement: the reflex holds the standing pose from the first step. */
  holdStanding(): void {
    this.mode = 'rise';
    this.riseProgress = 1;
    this.setToneTargets(1);
  }

  /**
   * Horizontal offset (m) of the centre of mass from the middle of the two feet, [z, x]
   * (sagittal, lateral), optionally led by its velocity times PHYSICS.balanceVelocityLead.
   */
  private balanceError(withVelocity: boolean): [number, number] {
    const poses = this.readPose();
    let mass = 0;
    let x = 0;
    let z = 0;
    for (const b of BONES) {
      const p = boneWorldPoint(b.name, poses);
      mass += b.mass;
      x += b.mass * p[0];
      z += b.mass * p[2];
    }
    let vx = 0;
    let vz = 0;
    let bodyMass = 0;
    if (withVelocity) {
      for (const body of this.bodies.values()) {
        const m = body.mass();
        const v = body.linvel();
        bodyMass += m;
        vx += m * v.x;
        vz += m * v.z;
      }
    }
    const lead = withVelocity ? PHYSICS.balanceVelocityLead / bodyMass : 0;
    const l = boneWorldPoint('L-Foot', poses);
    const r = boneWorldPoint('R-Foot', poses);
    return [z / mass - (l[2] + r[2]) / 2 + lead * vz, x / mass - (l[0] + r[0]) / 2 + lead * vx];
  }

  /** The reflex trigger: hips lifted and the centre of mass over the feet. */
  private weightOverFeet(): boolean {
    if (this.hipCenterHeight() < PHYSICS.reflexHipHeight) return false;
    const [sagittal, lateral] = this.balanceError(false);
    return Math.hypot(sagittal, lateral) < PHYSICS.reflexSupportRadius;
  }

  private feetOnGround(): boolean {
    for (const side of ['L', 'R'] as const) {
      const name: BoneName = `${side}-Foot`;
      const foot = new Map<BoneName, BodyPose>([[name, this.bodyPose(name)]]);
      for (const c of SOLES[side]) if (boneWorldPoint(name, foot, c)[1] > PHYSICS.footContactHeight) return false;
    }
    return true;
  }

  /** Height (m) of the centre of the two hip bones. */
  hipCenterHeight(): number {
    const pelvis = new Map<BoneName, BodyPose>([['Spine1', this.bodyPose('Spine1')]]);
    return (boneWorldPoint('L-Hip', pelvis)[1] + boneWorldPoint('R-Hip', pelvis)[1]) / 2;
  }

  private updateReflex(): void {
    if (this.hipCenterHeight() < PHYSICS.fallenHipHeight) {
      // A fallen body gives up: the reflex ends and joint friction holds the pose it lies in.
      this.mode = 'fallen';
      this.resetFrictionAnchors();
      return;
    }
    if (this.mode === 'tuck') {
      const elapsed = (this.stepCount - this.phaseStartStep) * PHYSICS.dt;
      if (elapsed >= PHYSICS.tuckMinSeconds && this.feetOnGround() && this.hipCenterHeight() > PHYSICS.riseMinHipHeight) {
        this.mode = 'rise';
        this.phaseStartStep = this.stepCount;
      }
      return;
    }
    this.riseProgress = Math.min(1, this.riseProgress + PHYSICS.dt / PHYSICS.riseSeconds);
    const x = this.riseProgress;
    const [sagittal, lateral] = this.balanceError(true);
    this.setToneTargets(x * x * (3 - 2 * x), sagittal, lateral);
  }

  /** Advances one fixed step, running the muscle model first. */
  step(): void {
    if (this.mode === 'friction' || this.mode === 'fallen') {
      this.updateFriction();
      if (this.mode === 'friction' && this.weightOverFeet()) {
        this.mode = 'tuck';
        this.phaseStartStep = this.stepCount;
        this.setToneTargets(0);
      }
    } else {
      this.updateReflex();
    }
    this.world.step();
    this.stepCount++;
  }

  /**
   * Applies an upward impulse (N s) at a bone's reported point, on the body that carries it.
   * wakeUp is always true: an impulse on a sleeping body would be held back (README, "Why the
   * model is built this way").
   */
  applyUpwardImpulse(boneName: BoneName, impulse: number): void {
    const b = bone(boneName);
    const body = this.bodies.get(b.body)!;
    const point = boneWorldPoint(boneName, new Map([[b.body, this.bodyPose(b.body)]]));
    body.applyImpulseAtPoint({ x: 0, y: impulse, z: 0 }, { x: point[0], y: point[1], z: point[2] }, true);
  }

  bodyPose(name: BoneName): BodyPose {
    const body = this.bodies.get(name)!;
    const t = body.translation();
    return { position: [t.x, t.y, t.z], rotation: toQuat(body.rotation()) };
  }

  readPose(): Map<BoneName, BodyPose> {
    const out = new Map<BoneName, BodyPose>();
    for (const name of BODY_BONES) out.set(name, this.bodyPose(name));
    return out;
  }

  free(): void {
    this.world.free();
  }
}

function axisCount(def: JointDef): number {
  return def.kind === 'hinge' ? 1 : 3;
}

function toQuat(r: { x: number; y: number; z: number; w: number }): Quat {
  return [r.x, r.y, r.z, r.w];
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
