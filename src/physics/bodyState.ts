/**
 * The state of a skeleton's bodies, read from the engine once per step into reused buffers (no
 * objects built per step), and the quantities the muscle model and the rest rule derive from it:
 * points carried by a body, joint angles, the centre of mass and its velocity.
 */
import type RAPIER_NS from '@dimforge/rapier3d-compat';
import { BODY_BONES, POSE_FLOATS, SHAPE_POINTS, bodyOrigin } from '../core/body';
import type { BodyPose, BoneName, Quat } from '../core/body';
import { PHYSICS } from './model';

type RigidBody = RAPIER_NS.RigidBody;

/** Floats per body in {@link BodyState.velocity}: linear vx, vy, vz (of the centre of mass), angular wx, wy, wz. */
export const VELOCITY_FLOATS = 6;

/** Index of a body in BODY_BONES order. */
export function bodyIndex(name: BoneName): number {
  const i = BODY_BONES.indexOf(name);
  if (i < 0) throw new Error(`${name} carries no body`);
  return i;
}

export class BodyState {
  /** BODY_BONES order, POSE_FLOATS per body (m, unit quaternion). */
  readonly pose = new Float64Array(BODY_BONES.length * POSE_FLOATS);
  /** BODY_BONES order, VELOCITY_FLOATS per body (m/s, rad/s). */
  readonly velocity = new Float64Array(BODY_BONES.length * VELOCITY_FLOATS);
  /** kg, BODY_BONES order. */
  readonly mass: Float64Array;
  /** Each body's centre of mass in its own frame (m), 3 per body. */
  private readonly localCom: Float64Array;
  readonly totalMass: number;
  private readonly bodies: readonly RigidBody[];
  private readonly vector = { x: 0, y: 0, z: 0 };
  private readonly rotation = { x: 0, y: 0, z: 0, w: 1 };

  /** SHAPE_POINTS in the bodies' frames, as (body index, x, y, z, radius) rows. */
  private readonly shapePoints: Float64Array;

  constructor(bodies: readonly RigidBody[]) {
    this.bodies = bodies;
    this.mass = Float64Array.from(bodies, (b) => b.mass());
    this.localCom = new Float64Array(bodies.length * 3);
    bodies.forEach((b, i) => {
      const c = b.localCom();
      this.localCom.set([c.x, c.y, c.z], i * 3);
    });
    this.totalMass = this.mass.reduce((a, b) => a + b, 0);
    const rows: number[] = [];
    for (const { body, point, radius } of SHAPE_POINTS) {
      const o = bodyOrigin(body);
      rows.push(BODY_BONES.indexOf(body), point[0] - o[0], point[1] - o[1], point[2] - o[2], radius);
    }
    this.shapePoints = Float64Array.from(rows);
    this.read();
  }

  /** Reads every body's pose and velocity from the engine. */
  read(): void {
    const v = this.vector;
    const r = this.rotation;
    for (let i = 0; i < this.bodies.length; i++) {
      const body = this.bodies[i]!;
      const p = i * POSE_FLOATS;
      body.translation(v as RAPIER_NS.Vector);
      this.pose[p] = v.x;
      this.pose[p + 1] = v.y;
      this.pose[p + 2] = v.z;
      body.rotation(r as RAPIER_NS.Rotation);
      this.pose[p + 3] = r.x;
      this.pose[p + 4] = r.y;
      this.pose[p + 5] = r.z;
      this.pose[p + 6] = r.w;
      const q = i * VELOCITY_FLOATS;
      body.linvel(v as RAPIER_NS.Vector);
      this.storeVelocity(q, v);
      body.angvel(v as RAPIER_NS.Vector);
      this.storeVelocity(q + 3, v);
    }
  }

  private storeVelocity(at: number, v: { x: number; y: number; z: number }): void {
    this.velocity[at] = v.x;
    this.velocity[at + 1] = v.y;
    this.velocity[at + 2] = v.z;
  }

  /** Writes into `out` (from `offset`) the world position of the point (vx, vy, vz) of body i's frame (m). */
  pointOf(i: number, vx: number, vy: number, vz: number, out: Float64Array, offset = 0): void {
    const p = this.pose;
    const o = i * POSE_FLOATS;
    const qx = p[o + 3]!;
    const qy = p[o + 4]!;
    const qz = p[o + 5]!;
    const qw = p[o + 6]!;
    // v' = v + w t + q.xyz × t, t = 2 (q.xyz × v)
    const tx = 2 * (qy * vz - qz * vy);
    const ty = 2 * (qz * vx - qx * vz);
    const tz = 2 * (qx * vy - qy * vx);
    out[offset] = p[o]! + vx + qw * tx + (qy * tz - qz * ty);
    out[offset + 1] = p[o + 1]! + vy + qw * ty + (qz * tx - qx * tz);
    out[offset + 2] = p[o + 2]! + vz + qw * tz + (qx * ty - qy * tx);
  }

  /** Height (m) of the point (vx, vy, vz) of body i's frame. */
  heightOf(i: number, vx: number, vy: number, vz: number): number {
    this.pointOf(i, vx, vy, vz, this.point);
    return this.point[1]!;
  }

  /** Height (m) of the lowest point of every collision shape: below 0 means inside the ground. */
  lowestPoint(): number {
    return this.extremeShapeHeight(-1);
  }

  /** Largest linear speed (m/s) of any body's centre of mass. */
  fastestSpeed(): number {
    const v = this.velocity;
    let fastest = 0;
    for (let o = 0; o < v.length; o += VELOCITY_FLOATS) {
      const squared = v[o]! * v[o]! + v[o + 1]! * v[o + 1]! + v[o + 2]! * v[o + 2]!;
      if (squared > fastest) fastest = squared;
    }
    return Math.sqrt(fastest);
  }

  /** Height (m) of the highest point of every collision shape. */
  highestPoint(): number {
    return this.extremeShapeHeight(1);
  }

  /** The lowest (side −1) or highest (side +1) height of any collision shape's surface (m). */
  private extremeShapeHeight(side: 1 | -1): number {
    const s = this.shapePoints;
    let extreme = -Infinity;
    for (let r = 0; r < s.length; r += 5) {
      const y = side * this.heightOf(s[r]!, s[r + 1]!, s[r + 2]!, s[r + 3]!) + s[r + 4]!;
      if (y > extreme) extreme = y;
    }
    return side * extreme;
  }

  /**
   * Centre of mass and its velocity: writes x, y, z, vx, vy, vz into `out` (m, m/s).
   */
  centreOfMass(out: Float64Array): void {
    let x = 0;
    let y = 0;
    let z = 0;
    let vx = 0;
    let vy = 0;
    let vz = 0;
    const com = this.scratch;
    for (let i = 0; i < this.bodies.length; i++) {
      const m = this.mass[i]!;
      this.pointOf(i, this.localCom[i * 3]!, this.localCom[i * 3 + 1]!, this.localCom[i * 3 + 2]!, com);
      x += m * com[0]!;
      y += m * com[1]!;
      z += m * com[2]!;
      const q = i * VELOCITY_FLOATS;
      vx += m * this.velocity[q]!;
      vy += m * this.velocity[q + 1]!;
      vz += m * this.velocity[q + 2]!;
    }
    const M = this.totalMass;
    out[0] = x / M;
    out[1] = y / M;
    out[2] = z / M;
    out[3] = vx / M;
    out[4] = vy / M;
    out[5] = vz / M;
  }

  private readonly scratch = new Float64Array(3);
  private readonly point = new Float64Array(3);
  private readonly comScratch = new Float64Array(6);

  /** Potential energy of the bodies (J), from y = 0. */
  potentialEnergy(): number {
    this.centreOfMass(this.comScratch);
    return -this.totalMass * PHYSICS.gravity * this.comScratch[1]!;
  }

  /**
   * Per-axis angles (rad) of the rotation of body `child` relative to body `parent`, as the
   * engine's joint limits and motors measure them (see jointAxisAngles in src/core/math.ts),
   * written into `out` from `offset`; measured from `frame` (a rotation in the parent's body,
   * JointDef.frame) when given.
   */
  jointAngles(parent: number, child: number, out: Float64Array, offset: number, frame: Quat | null = null): void {
    const p = this.pose;
    const a = parent * POSE_FLOATS + 3;
    const b = child * POSE_FLOATS + 3;
    // r = conj(qa f) * qb, f the frame (the identity when null)
    let ax = p[a]!;
    let ay = p[a + 1]!;
    let az = p[a + 2]!;
    let aw = p[a + 3]!;
    if (frame) {
      const [fx, fy, fz, fw] = frame;
      const x = aw * fx + ax * fw + ay * fz - az * fy;
      const y = aw * fy - ax * fz + ay * fw + az * fx;
      const z = aw * fz + ax * fy - ay * fx + az * fw;
      aw = aw * fw - ax * fx - ay * fy - az * fz;
      ax = x;
      ay = y;
      az = z;
    }
    ax = -ax;
    ay = -ay;
    az = -az;
    const bx = p[b]!;
    const by = p[b + 1]!;
    const bz = p[b + 2]!;
    const bw = p[b + 3]!;
    const rx = aw * bx + ax * bw + ay * bz - az * by;
    const ry = aw * by - ax * bz + ay * bw + az * bx;
    const rz = aw * bz + ax * by - ay * bx + az * bw;
    const rw = aw * bw - ax * bx - ay * by - az * bz;
    const sign = rw < 0 ? -1 : 1;
    out[offset] = 2 * Math.asin(clampUnit(sign * rx));
    out[offset + 1] = 2 * Math.asin(clampUnit(sign * ry));
    out[offset + 2] = 2 * Math.asin(clampUnit(sign * rz));
  }

  /** Body i's transform as core data (for exports, fitness and the rest of the core). */
  bodyPose(i: number): BodyPose {
    const p = this.pose;
    const o = i * POSE_FLOATS;
    return { position: [p[o]!, p[o + 1]!, p[o + 2]!], rotation: [p[o + 3]!, p[o + 4]!, p[o + 5]!, p[o + 6]!] };
  }
}

function clampUnit(v: number): number {
  return v < -1 ? -1 : v > 1 ? 1 : v;
}
