/**
 * Where a task's things stand in the world: the start pose on the ground and its seat.
 */
import type { BodyPose, Box, BoneName } from '../body';
import { fitnessPoints, poseOnGround } from '../body';
import type { Task } from './task';

/** The task's start pose with its lowest point on the ground (before it settles). */
export function placedStart(task: Task): Map<BoneName, BodyPose> {
  return poseOnGround(task.start.pose);
}

/**
 * How thick (m) a seat is: a slab, open beneath as a chair's seat is, so that the feet can be
 * drawn back under it (a seat solid to the ground stopped the shanks: the feet moved back 5 cm
 * at most, against the 20-30 cm people draw them back before they rise).
 */
export const SEAT_THICKNESS = 0.04;

/**
 * The task's seat as a box in the world (m), or null: a slab SEAT_THICKNESS thick, its top at
 * the seat's height, its front edge `frontAhead` ahead of the placed start's hip centre, centred
 * on it side to side.
 */
export function seatBox(task: Task): Box | null {
  const seat = task.seat;
  if (!seat) return null;
  const hip = fitnessPoints(placedStart(task)).hipCenter;
  const front = hip[2] + seat.frontAhead;
  return {
    min: [hip[0] - seat.width / 2, seat.height - SEAT_THICKNESS, front - seat.depth],
    max: [hip[0] + seat.width / 2, seat.height, front],
  };
}
