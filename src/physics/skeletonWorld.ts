/**
 * One skeleton in its own Rapier world (the only module besides rapier.ts that touches the
 * engine). Builds the 16-body impulse-joint ragdoll from the data in src/core/skeleton.ts,
 * runs the muscle model (joint friction, then postural tone) and applies upward impulses.
 */
import type RAPIER_NS from '@dimforge/rapier3d-compat';
import type { Rapier } from './rapier';
import { PHYSICS } from '../core/physicsModel';
import type { BodyPose, BoneName, JointDef, PoseSpec } from '../core/skeleton';
import {
  ARTICULATED_JOINTS,
  BODY_BONES,
  BONES,
  bodyOrigin,
  bone,
  boneWorldPoint,
  SQUAT_POSE,
  poseOnGround,
  soleCorners,
} from '../core/skeleton';
import { sub } from '../core/math';
import type { Quat, Vec3 } from '../core/math';
import { jointAxisAngles, quatConjugate, quatMultiply } from '../core/math';

type World = RAPIER_NS.World;
type RigidBody = RAPIER_NS.RigidBody;

/** Collision groups: skeleton parts touch the ground only (self-collision off, see README). */
const GROUP_GROUND = 0x0001;
const GROUP_SKELETON = 0x0002;
const groups = (membership: number, filter: number) => ((membership << 16) | filter) >>> 0;

const SOLES = { L: soleCorners('L'), R: soleCorners('R') };
const ZERO3: Vec3 = [0, 0, 0];
const REQUIRE_CONTACT = process.env.CONTACT === '1';
const TONE_K = Number(process.env.TONE_K ?? 1);
const TONE_MAX = Number(process.env.TONE_MAX ?? 1);
const ANG_AXES = [3, 4, 5] as const; // RawJointAxis.AngX, AngY, AngZ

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
}

/** Phases of the muscle model: passive friction, then the get-up reflex (tuck, then rise). */
export type MuscleMode = 'friction' | 'tuck' | 'rise';

export class SkeletonWorld {
  readonly world: World;
  readonly bodies: ReadonlyMap<BoneName, RigidBody>;
  private readonly joints: JointRuntime[];
  private readonly rapier: Rapier;
  private mode: MuscleMode = 'friction';
  private phaseStartStep = 0;
  /** Steps taken since creation. */
  stepCount = 0;

  private constructor(rapier: Rapier, world: World, bodies: Map<BoneName, RigidBody>, joints: JointRuntime[]) {
    this.rapier = rapier;
    this.world = world;
    this.bodies = bodies;
    this.joints = joints;
  }

  /**
   * Builds the ground and a skeleton, at rest, either in a pose given as data (its lowest point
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
          // rule below decides when a skeleton is static.
          .setCanSleep(false),
      );
      bodies.set(name, body);
    }
    for (const b of BONES) {
      const body = bodies.get(b.body)!;
      const origin = bodyOrigin(b.body);
      const s = b.shape;
      let desc: RAPIER_NS.ColliderDesc;
      if (s.kind === 'capsule') {
        const axis = sub(s.to, s.from);
        const half = Math.hypot(axis[0], axis[1], axis[2]) / 2;
        const mid: Vec3 = [(s.from[0] + s.to[0]) / 2, (s.from[1] + s.to[1]) / 2, (s.from[2] + s.to[2]) / 2];
        desc = rapier.ColliderDesc.capsule(half, s.radius)
          .setTranslation(mid[0] - origin[0], mid[1] - origin[1], mid[2] - origin[2])
          .setRotation(rotationFromYTo(axis));
      } else if (s.kind === 'sphere') {
        desc = rapier.ColliderDesc.ball(s.radius).setTranslation(
          s.center[0] - origin[0],
          s.center[1] - origin[1],
          s.center[2] - origin[2],
        );
      } else {
        desc = rapier.ColliderDesc.cuboid(s.halfExtents[0], s.halfExtents[1], s.halfExtents[2]).setTranslation(
          s.center[0] - origin[0],
          s.center[1] - origin[1],
          s.center[2] - origin[2],
        );
      }
      world.createCollider(
        desc
          .setMass(b.mass)
          .setFriction(PHYSICS.boneFriction)
          .setCollisionGroups(groups(GROUP_SKELETON, GROUP_GROUND)),
        body,
      );
    }

    const joints: JointRuntime[] = [];
    for (const def of ARTICULATED_JOINTS) {
      const parent = bodies.get(def.parentBody!)!;
      const child = bodies.get(def.child)!;
      const a1 = sub(def.anchor, bodyOrigin(def.parentBody!));
      const a2 = sub(def.anchor, bodyOrigin(def.child));
      const v1 = { x: a1[0], y: a1[1], z: a1[2] };
      const v2 = { x: a2[0], y: a2[1], z: a2[2] };
      const data =
        def.kind === 'hinge'
          ? rapier.JointData.revolute(v1, v2, { x: 1, y: 0, z: 0 })
          : rapier.JointData.spherical(v1, v2);
      const joint = world.createImpulseJoint(data, parent, child, true);
      joint.setContactsEnabled(false);
      const raw = world.impulseJoints.raw;
      const axisCount = def.kind === 'hinge' ? 1 : 3;
      const axes: MuscleAxis[] = [];
      for (let a = 0; a < axisCount; a++) {
        const [min, max] = def.limits[a]!;
        raw.jointSetLimits(joint.handle, ANG_AXES[a]!, min, max);
        raw.jointConfigureMotorModel(joint.handle, ANG_AXES[a]!, rapier.MotorModel.ForceBased);
        axes.push({ axis: a as 0 | 1 | 2, anchor: 0 });
      }
      joints.push({ def, handle: joint.handle, parent, child, axes });
    }

    const sw = new SkeletonWorld(rapier, world, bodies, joints);
    sw.resetFrictionAnchors();
    return sw;
  }

  get muscleMode(): MuscleMode {
    return this.mode;
  }

  /** Relative rotation angles (rad) of a joint, as the engine's limits and motors measure them. */
  jointAngles(j: JointRuntime): Vec3 {
    const qp = toQuat(j.parent.rotation());
    const qc = toQuat(j.child.rotation());
    return jointAxisAngles(quatMultiply(quatConjugate(qp), qc));
  }

  /** Anchors every joint's friction at its current angle (a joint at rest stays where it is). */
  resetFrictionAnchors(): void {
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
    raw.jointConfigureMotorPosition(
      j.handle,
      ANG_AXES[ax.axis]!,
      ax.anchor,
      stiffness,
      stiffness * PHYSICS.frictionDampingRatio,
    );
    raw.jointSetMotorMaxForce(j.handle, ANG_AXES[ax.axis]!, j.def.friction);
  }

  /**
   * Drives every joint axis with postural tone towards `target` (rad per joint axis), with the
   * joint's tone stiffness and torque cap.
   */
  private setToneTargets(blend: number): void {
    const raw = this.world.impulseJoints.raw;
    for (const j of this.joints) {
      const squat = SQUAT_POSE.joints[j.def.name] ?? ZERO3;
      for (const ax of j.axes) {
        const k = j.def.tone.stiffness * TONE_K;
        const target = squat[ax.axis] * (1 - blend);
        raw.jointConfigureMotorPosition(j.handle, ANG_AXES[ax.axis]!, target, k, k * PHYSICS.toneDampingRatio);
        raw.jointSetMotorMaxForce(j.handle, ANG_AXES[ax.axis]!, j.def.tone.maxTorque * TONE_MAX);
      }
    }
  }

  /** Starts the get-up reflex at its tuck phase. */
  engageTone(): void {
    if (this.mode !== 'friction') return;
    this.mode = 'tuck';
    this.phaseStartStep = this.stepCount;
    this.setToneTargets(0);
  }

  /** Standing placement: tone holds the standing pose from the first step. */
  holdStanding(): void {
    this.mode = 'rise';
    this.phaseStartStep = this.stepCount - Math.ceil(PHYSICS.riseSeconds / PHYSICS.dt);
    this.setToneTargets(1);
  }

  private feetOnGround(): boolean {
    for (const side of ['L', 'R'] as const) {
      const name: BoneName = `${side}-Foot`;
      const feetOnly = new Map<BoneName, BodyPose>([[name, this.bodyPose(name)]]);
      for (const c of SOLES[side]) {
        if (boneWorldPoint(name, feetOnly, c)[1] > PHYSICS.toneFootContactHeight) return false;
      }
    }
    return true;
  }

  private updateReflex(): void {
    const elapsed = (this.stepCount - this.phaseStartStep) * PHYSICS.dt;
    if (this.mode === 'tuck') {
      if (elapsed >= PHYSICS.tuckMinSeconds && this.feetOnGround() && this.hipCenterHeight() > PHYSICS.riseMinHipHeight) {
        this.mode = 'rise';
        this.phaseStartStep = this.stepCount;
      }
    } else if (this.mode === 'rise' && elapsed <= PHYSICS.riseSeconds) {
      const x = Math.min(1, elapsed / PHYSICS.riseSeconds);
      this.setToneTargets(x * x * (3 - 2 * x));
    }
  }

  /** Drags friction anchors that the joint has slipped past (the stiction spring's memory). */
  private updateFriction(): void {
    for (const j of this.joints) {
      const slip = 1 / PHYSICS.frictionStiffnessPerNm; // T / stiffness, in rad
      const angles = this.jointAngles(j);
      for (const ax of j.axes) {
        const d = angles[ax.axis] - ax.anchor;
        if (d > slip) {
          ax.anchor = angles[ax.axis] - slip;
          this.configureFriction(j, ax);
        } else if (d < -slip) {
          ax.anchor = angles[ax.axis] + slip;
          this.configureFriction(j, ax);
        }
      }
    }
  }

  /**
   * The get-up reflex trigger: both feet on the ground, the hip centre lifted off it and
   * horizontally over the feet (within PHYSICS.toneSupportRadius of the mid-ankle point).
   */
  weightOverFeet(): boolean {
    const pelvis = this.bodyPose('Spine1');
    const poses = new Map<BoneName, BodyPose>([['Spine1', pelvis]]);
    const l = boneWorldPoint('L-Hip', poses);
    const r = boneWorldPoint('R-Hip', poses);
    const hip: Vec3 = [(l[0] + r[0]) / 2, (l[1] + r[1]) / 2, (l[2] + r[2]) / 2];
    if (hip[1] < PHYSICS.toneEngageHipHeight) return false;
    let ax = 0;
    let az = 0;
    for (const side of ['L', 'R'] as const) {
      const foot = this.bodyPose(`${side}-Foot`);
      const feetOnly = new Map<BoneName, BodyPose>([[`${side}-Foot`, foot]]);
      if (REQUIRE_CONTACT) for (const c of SOLES[side]) {
        if (boneWorldPoint(`${side}-Foot`, feetOnly, c)[1] > PHYSICS.toneFootContactHeight) return false;
      }
      ax += foot.position[0] / 2;
      az += foot.position[2] / 2;
    }
    return Math.hypot(hip[0] - ax, hip[2] - az) < PHYSICS.toneSupportRadius;
  }

  /** Height (m) of the centre of the two hip bones. */
  hipCenterHeight(): number {
    const pelvis = this.bodyPose('Spine1');
    const poses = new Map([['Spine1' as BoneName, pelvis]]);
    const l = boneWorldPoint('L-Hip', poses);
    const r = boneWorldPoint('R-Hip', poses);
    return (l[1] + r[1]) / 2;
  }

  /** Advances one fixed step, running the muscle model first. */
  step(): void {
    if (this.mode === 'friction') {
      this.updateFriction();
      if (this.weightOverFeet()) this.engageTone();
    } else {
      this.updateReflex();
    }
    this.world.step();
    this.stepCount++;
  }

  /**
   * Applies an upward impulse (N s) at a reference-pose point carried by `boneName`'s body.
   * wakeUp is always true: an impulse on a sleeping body would be held back (design notes).
   */
  applyUpwardImpulse(boneName: BoneName, impulse: number, referencePoint?: Vec3): void {
    const b = bone(boneName);
    const body = this.bodies.get(b.body)!;
    const point = boneWorldPoint(boneName, new Map([[b.body, this.bodyPose(b.body)]]), referencePoint);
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

function toQuat(r: { x: number; y: number; z: number; w: number }): Quat {
  return [r.x, r.y, r.z, r.w];
}

/** Rotation taking +y onto `dir` (capsules in Rapier are along their local y axis). */
function rotationFromYTo(dir: Vec3): { x: number; y: number; z: number; w: number } {
  const n = Math.hypot(dir[0], dir[1], dir[2]);
  const d: Vec3 = [dir[0] / n, dir[1] / n, dir[2] / n];
  // q = normalize(1 + y·d, y × d)
  const w = 1 + d[1];
  if (w < 1e-9) return { x: 1, y: 0, z: 0, w: 0 };
  const x = d[2];
  const z = -d[0];
  const len = Math.hypot(x, 0, z, w);
  return { x: x / len, y: 0, z: z / len, w: w / len };
}
