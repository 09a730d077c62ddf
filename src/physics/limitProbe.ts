/**
 * How well the engine holds a ball joint's per-axis limits by itself: two free bodies in zero
 * gravity, joined as the right shoulder joins the chest and the upper arm (its limits, the two
 * bones' masses), no contact, no motor, no other joint. The arm is spun from the hanging and from
 * a raised pose, as a fall flings it, and the largest excursion past a limit is measured the way
 * the physics audit measures it (2·asin of each imaginary component of the joint's relative
 * rotation, as the engine limits it). What this shows (docs/model.md, "Joint limits near half a
 * turn"): measured from the zero pose, every spin from the hanging arm stops at the limits, but
 * from the raised arm, the joint turned 150° and more, the engine lets it through by 10° and more,
 * at any step length or substeps; measured from the middle of the range, as the model's shoulder
 * is (JointDef.frame), the raised arm is far from half a turn and passes by a step's travel.
 */
import type { Rapier } from './rapier';
import { ARTICULATED_JOINTS, bone, quatFromJointAngles } from '../core/body';
import type { JointDef, Vec3 } from '../core/body';
import { jointLimitOvershoot } from './audit';
import { PHYSICS } from './model';
import { setJointRange } from './skeletonWorld';

/** Where the arm starts: hanging (the zero pose), and raised forward 120°, a little abducted (rad, per axis as the engine measures). */
export const LIMIT_PROBE_STARTS: { readonly hanging: Vec3; readonly raised: Vec3 } = { hanging: [0, 0, 0], raised: [-2.1, 0.2, 0.1] };
/** The spins given to the arm (rad/s, world axes): about each axis both ways, then two compound ones. */
export const LIMIT_PROBE_SPINS: readonly Vec3[] = [
  [10, 0, 0],
  [-10, 0, 0],
  [0, 10, 0],
  [0, -10, 0],
  [0, 0, 10],
  [0, 0, -10],
  [8, 5, 5],
  [0, 5, 10],
];
/** How long each spin is simulated (s). */
export const LIMIT_PROBE_SECONDS = 2;

export interface LimitProbeReport {
  readonly joint: string;
  /** Largest excursion past a limit (degrees) over the spins from the hanging arm, and from the raised one. */
  readonly fromHangingDeg: number;
  readonly fromRaisedDeg: number;
  /** The relative rotation's angle (degrees) where the raised arm's largest excursion happened. */
  readonly raisedRotationDeg: number;
  /** The same two figures with the joint as the model has it, measured from its frame (JointDef.frame, the middle of its range). */
  readonly inItsFrame: { readonly fromHangingDeg: number; readonly fromRaisedDeg: number };
}

/** The free-joint probe of the joint named `jointName` (a ball joint), at the model's step and substeps. */
export function probeFreeJointLimits(rapier: Rapier, jointName = 'R-Shoulder'): LimitProbeReport {
  const def = ARTICULATED_JOINTS.find((j) => j.name === jointName);
  if (def?.kind !== 'ball') throw new Error(`${jointName} is not a ball joint`);
  // The joint measured as `measured` has it: from the zero pose, or from its frame.
  const worstOf = (start: Vec3, spin: Vec3, measured: JointDef): { deg: number; rotationDeg: number } => {
    const world = new rapier.World({ x: 0, y: 0, z: 0 });
    world.timestep = PHYSICS.dt;
    world.numSolverIterations = PHYSICS.solver.contact.iterations;
    try {
      const parent = world.createRigidBody(rapier.RigidBodyDesc.dynamic());
      world.createCollider(rapier.ColliderDesc.cuboid(0.15, 0.1, 0.1).setMass(bone(def.parentBody!).mass), parent);
      const q = quatFromJointAngles(start);
      const child = world.createRigidBody(rapier.RigidBodyDesc.dynamic().setRotation({ x: q[0], y: q[1], z: q[2], w: q[3] }));
      world.createCollider(rapier.ColliderDesc.capsule(0.13, 0.04).setTranslation(0, -0.17, 0).setMass(bone(def.child).mass), child);
      const joint = world.createImpulseJoint(rapier.JointData.spherical({ x: 0, y: 0, z: 0 }, { x: 0, y: 0, z: 0 }), parent, child, true);
      setJointRange(rapier, world.impulseJoints.raw, joint.handle, measured);
      child.setAngvel({ x: spin[0], y: spin[1], z: spin[2] }, true);
      let worst = 0;
      let rotation = 0;
      for (let s = 0; s < Math.round(LIMIT_PROBE_SECONDS / PHYSICS.dt); s++) {
        world.step();
        const p = parent.rotation();
        const c = child.rotation();
        const overshoot = jointLimitOvershoot(measured, [p.x, p.y, p.z, p.w], [c.x, c.y, c.z, c.w]);
        if (overshoot.rad > worst) {
          worst = overshoot.rad;
          rotation = overshoot.turnedRad;
        }
      }
      return { deg: (worst * 180) / Math.PI, rotationDeg: (rotation * 180) / Math.PI };
    } finally {
      world.free();
    }
  };
  const fromZeroPose: JointDef = { ...def, frame: undefined };
  const worstFrom = (start: Vec3, measured: JointDef = fromZeroPose) =>
    LIMIT_PROBE_SPINS.map((spin) => worstOf(start, spin, measured)).reduce((w, r) => (r.deg > w.deg ? r : w), { deg: 0, rotationDeg: 0 });
  const raised = worstFrom(LIMIT_PROBE_STARTS.raised);
  return {
    joint: jointName,
    fromHangingDeg: worstFrom(LIMIT_PROBE_STARTS.hanging).deg,
    fromRaisedDeg: raised.deg,
    raisedRotationDeg: raised.rotationDeg,
    inItsFrame: {
      fromHangingDeg: worstFrom(LIMIT_PROBE_STARTS.hanging, def).deg,
      fromRaisedDeg: worstFrom(LIMIT_PROBE_STARTS.raised, def).deg,
    },
  };
}
