/**
 * What the body senses of itself, read from its state once a step (bodyState.ts): where its
 * soles are, whether its feet touch the ground or stand flat, the middle of its support, the
 * height of its hips. One copy of the feet's and the soles' geometry for the two that sense:
 * the muscle model's triggers and balance (muscles.ts) and the planted feet (skeletonWorld.ts).
 * The tables are Table 1's body's, at module level; a body as data (issue 30) makes them a
 * BodySense's own.
 */
import type { BoneName, Vec3 } from '../core/body';
import { bone, localPoint, soleCorners } from '../core/body';
import type { BodyState } from './bodyState';
import { bodyIndex } from './bodyState';

/** The feet, left then right: the order of every per-foot table here and of the planted locks. */
export const FOOT_BONES = ['L-Foot', 'R-Foot'] as const satisfies readonly BoneName[];
const FEET = FOOT_BONES.map(bodyIndex);
export const PELVIS = bodyIndex('Spine1');

/** The centre of the two hip bones (Ψ2's point, Eq. 3) in the pelvis body's frame. */
const HIP_CENTRE: Vec3 = localPoint('Spine1', [
  (bone('L-Hip').center[0] + bone('R-Hip').center[0]) / 2,
  (bone('L-Hip').center[1] + bone('R-Hip').center[1]) / 2,
  (bone('L-Hip').center[2] + bone('R-Hip').center[2]) / 2,
]);
/** Sole corners of each foot in its body's frame (Ψ1's points, Eq. 2). */
export const SOLES = [soleCorners('L').map((c) => localPoint('L-Foot', c)), soleCorners('R').map((c) => localPoint('R-Foot', c))] as const;
/** Middle of each sole in its foot body's frame: what balance keeps the centre of mass over. */
const SOLE_MIDDLES = SOLES.map((corners) => corners.reduce<Vec3>((m, c) => [m[0] + c[0] / 4, m[1] + c[1] / 4, m[2] + c[2] / 4], [0, 0, 0]));

export class BodySense {
  constructor(private readonly state: BodyState) {}

  /** Height (m) of the centre of the two hip bones. */
  hipHeight(): number {
    return this.state.heightOf(PELVIS, HIP_CENTRE[0], HIP_CENTRE[1], HIP_CENTRE[2]);
  }

  /** The lowest (or, `lowest` false, the highest) sole corner of foot f (0 left, 1 right) above the ground (m). */
  soleHeight(f: number, lowest: boolean): number {
    let h = lowest ? Infinity : -Infinity;
    for (const c of SOLES[f]!) {
      const y = this.state.heightOf(FEET[f]!, c[0], c[1], c[2]);
      h = lowest ? Math.min(h, y) : Math.max(h, y);
    }
    return h;
  }

  /** Every sole corner of foot f within `height` (m) of the ground. */
  soleWithin(f: number, height: number): boolean {
    for (const c of SOLES[f]!) if (this.state.heightOf(FEET[f]!, c[0], c[1], c[2]) > height) return false;
    return true;
  }

  /** At least one foot touches the ground: its lowest sole corner within `contactHeight` (m). */
  footOnGround(contactHeight: number): boolean {
    return this.soleHeight(0, true) < contactHeight || this.soleHeight(1, true) < contactHeight;
  }

  /** Both feet flat on the ground: every sole corner within `contactHeight` (m). */
  feetFlat(contactHeight: number): boolean {
    return this.soleHeight(0, false) < contactHeight && this.soleHeight(1, false) < contactHeight;
  }

  /** The middle of the two soles, x and z (m), into out[0] and out[2] (out[1] is left as scratch). */
  supportCentre(out: Float64Array): void {
    let x = 0;
    let z = 0;
    for (let f = 0; f < 2; f++) {
      const m = SOLE_MIDDLES[f]!;
      this.state.pointOf(FEET[f]!, m[0], m[1], m[2], out);
      x += out[0]! / 2;
      z += out[2]! / 2;
    }
    out[0] = x;
    out[2] = z;
  }
}
