/**
 * Sit-to-stand from a chair, with the muscles alone (no bursts): the motion a physiotherapy class
 * practises. People rise from a 45 cm seat in 1.3 to 2.3 s, the trunk flexing forward 35-60° at
 * its peak (Schenkman et al. 1990, "Whole-body movements during rising to standing from
 * sitting", Phys. Ther. 70:638-648); docs/tasks.md compares the evolved rises with these figures.
 */
import type { MotionIntervals, Vec3 } from '../body';
import { BOX_LAYOUT, add } from '../body';
import type { Task } from './task';

/**
 * The seated start on a 45 cm seat: thighs almost level (hips flexed 86°), shanks upright (knees
 * 83°), feet flat under the knees, trunk upright, hands resting on the thighs. Placed with its
 * soles on the ground, the thighs lie 3-5 mm above the seat's top at its front edge, 20 cm ahead
 * of the hip centre (measured with poseOnGround), and settle onto it.
 */
const CHAIR_POSE = {
  rootRotation: [0, 0, 0],
  joints: {
    'Neck': [0.1, 0, 0],
    'L-Hip': [-1.57, 0, 0.05],
    'R-Hip': [-1.57, 0, -0.05],
    'L-Knee': [1.57, 0, 0],
    'R-Knee': [1.57, 0, 0],
    'L-Ankle': [0, 0, -0.03],
    'R-Ankle': [0, 0, 0.03],
    'L-Shoulder': [-0.3, 0, 0.15],
    'R-Shoulder': [-0.3, 0, -0.15],
    'L-Elbow': [-0.9, 0, 0],
    'R-Elbow': [-0.9, 0, 0],
  },
} as const;

/**
 * The key poses of a rise from a seat (docs/tasks.md, "chair"), where the paper's start needs
 * others: the gather is the lean forward that carries the weight over the feet (the waist 6-29°
 * and the chest 6-23° forward on top of hips flexed 120-140°, the feet drawn back by knees of
 * 92-132°); the crouch is the seat-off, the weight on the feet with the thighs still about level:
 * knees 80-109°, the shanks upright to 20° forward (a squat's 20-32° lifts the heels while the
 * thighs rest on the seat, and the rise waits for flat feet), the trunk at most 17° and 11° more
 * forward, the pelvis tilted 6-29°, held 0.05-0.3 s (people go on from seat-off into the rise
 * without a pause). With the paper's intervals no random genome of 60 left its seat standing.
 */
const CHAIR_MOTION: MotionIntervals = {
  'gather.Spine2.x': [0.1, 0.5],
  'gather.Spine3.x': [0.1, 0.4],
  'gather.L-Hip.x': [-2.45, -2.1],
  'gather.R-Hip.x': [-2.45, -2.1],
  'crouch.Spine2.x': [0, 0.3],
  'crouch.Spine3.x': [0, 0.2],
  'crouch.L-Knee.x': [1.4, 1.9],
  'crouch.R-Knee.x': [1.4, 1.9],
  'crouch.L-Ankle.x': [-0.35, 0],
  'crouch.R-Ankle.x': [-0.35, 0],
  'crouch.pelvisTilt': [0.1, 0.5],
  'crouch.hold': [0.05, 0.3],
};

/** How far (m) the chair's boxes stand ahead of the paper's. */
const BOXES_FORWARD: Vec3 = [0, 0, 0.25];

export const CHAIR: Task = {
  name: 'chair',
  label: 'From a chair (muscles alone)',
  description: 'sit-to-stand from a 45 cm seat with the muscles alone, no bursts',
  start: { pose: CHAIR_POSE, intro: false },
  seat: { height: 0.435, depth: 0.5, width: 0.5, frontAhead: 0.3 },
  burstSites: [],
  // The body stands up in front of its seat, its feet about where they were seated (36-61 cm
  // ahead of the seated hip centre): the paper's boxes, moved 25 cm forward.
  boxes: {
    ...BOX_LAYOUT,
    feetCenter: add(BOX_LAYOUT.feetCenter, BOXES_FORWARD),
    hipsCenter: add(BOX_LAYOUT.hipsCenter, BOXES_FORWARD),
    headCenter: add(BOX_LAYOUT.headCenter, BOXES_FORWARD),
  },
  motionIntervals: CHAIR_MOTION,
  keyPoseLabels: { gather: 'gather (leaning forward)', crouch: 'crouch (seat-off)', stance: 'stance (standing)' },
};
