/**
 * The paper's task (sections 3-4): from sitting on the floor, where its stored lying-to-seated
 * motion ends, with bursts of upward impulses on the trunk and the arms (Table 1's bones 1-7 and
 * 12-15), to standing in the boxes of Fig. 4.
 */
import { ACTIVE_BONES, BOX_LAYOUT, SEATED_POSE } from '../body';
import type { Task } from './task';

export const FLOOR_SIT: Task = {
  name: 'floor-sit',
  label: 'From sitting on the floor (the paper)',
  description: "the paper's get-up: from sitting on the floor, lifted by bursts of upward impulses on the trunk and arms",
  start: { pose: SEATED_POSE, intro: true },
  seat: null,
  burstSites: ACTIVE_BONES,
  boxes: BOX_LAYOUT,
  motionIntervals: {},
  keyPoseLabels: { gather: 'gather (while the bursts lift)', crouch: 'crouch (on the feet)', stance: 'stance (standing)' },
};
