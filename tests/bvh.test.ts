/**
 * BVH export: the Z Y X decomposition and its continuity, and a real evolved motion (the first
 * random genome of seed 1 that stands, through the real engine) written with continuous curves
 * on every channel and knees as one flexion angle; three's BVHLoader reads the files back with
 * every bone within 1 cm of the simulation; the motion genes reach the file; trimming the still tail.
 */
import { FLOOR_SIT } from '../src/core/task';
import { beforeAll, describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import type { StartState } from '../src/physics/evaluate';
import { evaluateGenome } from '../src/physics/evaluate';
import { startEngine } from '../src/physics/engine';
import { TEST_ENGINE } from './testEngine';
import { firstRandomStander, motionGeneAt } from './standers';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';
import { recordExportMotion } from '../src/worker/recordMotion';
import { BVH_ROTATION_CHANNELS, BVH_UNITS_PER_METRE, jointPositions, nearestZyx, quatToZyx, writeBvh } from '../src/export/bvh';
import { DEFAULT_KEEP_STILL_SECONDS, STILL_ANGULAR, STILL_LINEAR, trimStillTail } from '../src/export/trim';
import type { BodyPose, BoneName, Motion, Quat, Vec3 } from '../src/core/body';
import {
  ACTIVE_BONES,
  BONE_NAMES,
  DEFAULT_BURST,
  INTRO_SECONDS,
  MOTION_GENES,
  SEATED_POSE,
  genesPerBone,
  quatAngleBetween,
  quatFromAxisAngle,
  quatMultiply,
  noImpulseGenome,
} from '../src/core/body';
import type { Rapier } from '../src/physics/rapier';

let rapier: Rapier;
let start: StartState;
let motion: Motion;
/** The motion of a real stander: the first random genome of seed 1 that stands, with the intro. */
let standerMotion: Motion;
/** Records the exports, in process, as the command line does. */
let evaluator: InProcessEvaluator;

/** A BVH file's channels ("bone Zrotation", …) and its frames' values, as a reader sees them. */
function readChannels(text: string): { names: string[]; frames: number[][] } {
  const [head, body] = text.split('MOTION\n') as [string, string];
  const names: string[] = [];
  let current = '';
  for (const line of head.split('\n')) {
    const joint = /^\s*(?:ROOT|JOINT) (\S+)/.exec(line);
    if (joint) current = joint[1]!;
    const channels = /CHANNELS \d+ (.*)$/.exec(line);
    if (channels) for (const c of channels[1]!.trim().split(' ')) names.push(`${current} ${c}`);
  }
  const frames = body
    .trim()
    .split('\n')
    .slice(2)
    .map((l) => l.trim().split(/\s+/).map(Number));
  return { names, frames };
}

/** Largest distance (m) between the bones read back by three's BVHLoader and the recorded simulation, over sampled frames. */
function roundTripError(m: Motion): number {
  const result = new BVHLoader().parse(writeBvh(m));
  const bones = new Map(result.skeleton.bones.map((b) => [b.name, b]));
  for (const name of BONE_NAMES) expect(bones.has(name)).toBe(true);
  const root = result.skeleton.bones[0]!;
  const mixer = new THREE.AnimationMixer(root);
  // Play once and hold the last frame: a looping clip wraps its last frame back to the first.
  const action = mixer.clipAction(result.clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const sampled = Array.from({ length: 12 }, (_, k) => Math.round((k * (m.frames.length - 1)) / 11));
  let worst = 0;
  const v = new THREE.Vector3();
  for (const f of sampled) {
    mixer.setTime(f * m.frameTime);
    root.updateMatrixWorld(true);
    const expected = jointPositions(m.frames[f]!);
    for (const name of BONE_NAMES) {
      bones.get(name)!.getWorldPosition(v).divideScalar(BVH_UNITS_PER_METRE);
      const e = expected.get(name)!;
      worst = Math.max(worst, Math.hypot(v.x - e[0], v.y - e[1], v.z - e[2]));
    }
  }
  return worst;
}

const composeZyx = ([z, y, x]: Vec3): Quat =>
  quatMultiply(quatFromAxisAngle([0, 0, 1], z), quatMultiply(quatFromAxisAngle([0, 1, 0], y), quatFromAxisAngle([1, 0, 0], x)));
const DEG = 180 / Math.PI;

beforeAll(async () => {
  const engine = await startEngine(TEST_ENGINE);
  rapier = engine.rapier;
  start = engine.startFor(FLOOR_SIT);
  const genome = noImpulseGenome(DEFAULT_BURST);
  const j = ACTIVE_BONES.indexOf('Spine2');
  for (let k = 1; k <= DEFAULT_BURST.count; k++) genome[j * genesPerBone(DEFAULT_BURST) + k] = 70;
  evaluator = await InProcessEvaluator.create(TEST_ENGINE, DEFAULT_BURST, 'subtree');
  const options = { fps: 30 as const, withIntro: true, holdSeconds: 0 };
  motion = await recordExportMotion(evaluator, genome, options);
  standerMotion = await recordExportMotion(evaluator, firstRandomStander(rapier, start), options);
});

describe('BVH export', () => {
  it('decomposes rotations in the Z Y X channel order', () => {
    const [z, y, x] = quatToZyx(composeZyx([0.3, -0.7, 1.1]));
    expect(z).toBeCloseTo(0.3, 10);
    expect(y).toBeCloseTo(-0.7, 10);
    expect(x).toBeCloseTo(1.1, 10);
    // A hinge flexed beyond 90° about x is one angle, the others zero: the seated knee.
    const knee = quatToZyx(quatFromAxisAngle([1, 0, 0], 1.9));
    expect(knee[0]).toBeCloseTo(0, 12);
    expect(knee[1]).toBeCloseTo(0, 12);
    expect(knee[2]).toBeCloseTo(1.9, 12);
    // Gimbal lock (y = ±90°): z is the one given, x makes up the rest.
    for (const sign of [1, -1]) {
      const locked = quatToZyx(composeZyx([0.4, (sign * Math.PI) / 2, -0.2]), 0.4);
      expect(quatAngleBetween(composeZyx(locked), composeZyx([0.4, (sign * Math.PI) / 2, -0.2]))).toBeLessThan(1e-6);
      expect(locked[0]).toBe(0.4);
      expect(locked[2]).toBeCloseTo(-0.2, 6);
    }
  });

  it('picks the Euler solution nearest the previous frame: no whole-turn wraps, no branch flips', () => {
    // A first frame takes the solution of the smallest total rotation: the principal one, wrapped.
    expect(nearestZyx(composeZyx([0.2, 0.1, -0.3]), null).map((a) => a.toFixed(9))).toEqual(['0.200000000', '0.100000000', '-0.300000000']);
    // Turning about z through 180°, about x through 360°, and y through 90° (where the principal
    // solution flips branch): every step is the motion's own 0.05 rad, never a jump.
    const paths: ((t: number) => Vec3)[] = [(t) => [2.9 + t, 0.2, 0.1], (t) => [0.1, -0.2, t * 2.5], (t) => [0.3, 1.2 + t * 0.6, -0.4]];
    for (const path of paths) {
      let previous: Vec3 | null = null;
      const steps = 50;
      for (let k = 0; k <= steps; k++) {
        const truth = path(k / steps);
        const angles = nearestZyx(composeZyx(truth), previous);
        expect(quatAngleBetween(composeZyx(angles), composeZyx(truth))).toBeLessThan(1e-6);
        if (previous) {
          for (let i = 0; i < 3; i++) expect(Math.abs(angles[i]! - previous[i]!)).toBeLessThan(0.1);
        }
        previous = angles;
      }
    }
  });

  it('writes the Table 1 hierarchy, the root with 6 channels, one line per frame', () => {
    const text = writeBvh(motion);
    expect(text.startsWith('HIERARCHY\nROOT Spine1')).toBe(true);
    for (const name of BONE_NAMES) expect(text).toMatch(new RegExp(`(ROOT|JOINT) ${name}\\n`));
    expect(text).toContain(`CHANNELS 6 Xposition Yposition Zposition ${BVH_ROTATION_CHANNELS}`);
    expect(text.match(new RegExp(`CHANNELS 3 ${BVH_ROTATION_CHANNELS}`, 'g'))).toHaveLength(19);
    expect(text).toContain(`Frames: ${motion.frames.length}`);
    const frameLines = text.split('MOTION\n')[1]!.trim().split('\n').slice(2);
    expect(frameLines).toHaveLength(motion.frames.length);
    expect(frameLines[0]!.split(' ')).toHaveLength(6 + 19 * 3);
  });

  it("reads back in three's BVHLoader with every bone within 1 cm of the simulation", () => {
    const lift = roundTripError(motion);
    const stander = roundTripError(standerMotion);
    expect(lift).toBeLessThan(0.01);
    expect(stander).toBeLessThan(0.01);
    console.log(
      `BVH round trip: largest bone error ${(lift * 1000).toFixed(3)} mm (a lift), ${(stander * 1000).toFixed(3)} mm (a stander) over 12 frames`,
    );
  });

  it('writes a real stander with continuous curves on every channel and each knee as one flexion angle', () => {
    const { names, frames } = readChannels(writeBvh(standerMotion));
    let largestStep = 0;
    let largestStepAt = '';
    for (let c = 0; c < names.length; c++) {
      if (!names[c]!.includes('rotation')) continue;
      for (let f = 1; f < frames.length; f++) {
        const step = Math.abs(frames[f]![c]! - frames[f - 1]![c]!);
        if (step > largestStep) [largestStep, largestStepAt] = [step, `${names[c]} at frame ${f}`];
      }
    }
    // At 30 fps a 90° step would be 2700°/s; the skeleton's fastest joint turns far slower.
    expect(largestStep).toBeLessThan(90);
    // The seated start follows the intro (motionFromStart puts the start's own poses there).
    let seatedFrame = 0;
    for (let t = 0; t < INTRO_SECONDS; t += standerMotion.frameTime) seatedFrame++;
    expect(seatedFrame).toBeGreaterThan(0);
    let offAxis = 0;
    for (const knee of ['L-LowerLeg', 'R-LowerLeg']) {
      const column = (axis: string) => names.indexOf(`${knee} ${axis}rotation`);
      for (const row of frames) offAxis = Math.max(offAxis, Math.abs(row[column('Z')]!), Math.abs(row[column('Y')]!));
      const flexion = frames.map((row) => row[column('X')]!);
      // The seated start (the first frame after the intro) has the knees at SEATED_POSE's 109°.
      expect(Math.abs(flexion[seatedFrame]! - SEATED_POSE.joints[knee === 'L-LowerLeg' ? 'L-Knee' : 'R-Knee']![0] * DEG)).toBeLessThan(5);
      // Standing at the end: knees near straight.
      expect(Math.abs(flexion[flexion.length - 1]!)).toBeLessThan(20);
    }
    expect(offAxis).toBeLessThan(2);
    console.log(
      `real stander: ${frames.length} frames, largest step ${largestStep.toFixed(1)}° (${largestStepAt}), knees off their hinge axis by at most ${offAxis.toFixed(3)}°`,
    );
  });

  it("carries the genome's motion genes: the stance's lean and knees changed end in another pose, the one its evaluation ends in", async () => {
    const stander = firstRandomStander(rapier, start);
    const bent = [...stander];
    // Each gene set to the far end of its interval from the stander's own value.
    for (const name of ['stance.lean', 'stance.knee']) {
      const { min, max } = MOTION_GENES.find((g) => g.name === name)!;
      const own = stander[motionGeneAt(name)]!;
      bent[motionGeneAt(name)] = own - min > max - own ? min : max;
    }
    const exported = await recordExportMotion(evaluator, bent, { fps: 30, withIntro: false, holdSeconds: 0 });
    let evaluatedEnd: ReadonlyMap<BoneName, BodyPose> | undefined;
    evaluateGenome(rapier, start, bent, { burst: DEFAULT_BURST, propagation: 'subtree', atEnd: (sw) => (evaluatedEnd = sw.readPose()) });
    const largestGap = (a: ReadonlyMap<BoneName, BodyPose>, b: ReadonlyMap<BoneName, BodyPose>) =>
      Math.max(...[...a].map(([name, pose]) => Math.hypot(...pose.position.map((x, i) => x - b.get(name)!.position[i]!))));
    const standerEnd = standerMotion.frames.at(-1)!;
    const bentEnd = exported.frames.at(-1)!;
    // The last frame is taken up to a stride before the evaluation's last step, at rest.
    const fromEvaluation = largestGap(bentEnd, evaluatedEnd!);
    const fromStander = largestGap(bentEnd, standerEnd);
    expect(fromEvaluation).toBeLessThan(0.001);
    expect(fromStander).toBeGreaterThan(0.03);
    console.log(
      `stance genes changed: last frame ${(fromEvaluation * 1000).toFixed(3)} mm from its evaluation's end, ${(fromStander * 100).toFixed(1)} cm from the stander's`,
    );
  });

  it('trims the still tail: keeps the movement and 0.5 s after it, every dropped frame still', () => {
    const trimmed = trimStillTail(standerMotion);
    const rest = standerMotion.frames[standerMotion.frames.length - 1]!;
    const moved = (frame: ReadonlyMap<BoneName, BodyPose>) =>
      [...frame].some(([name, pose]) => {
        const r = rest.get(name)!;
        const d = Math.hypot(pose.position[0] - r.position[0], pose.position[1] - r.position[1], pose.position[2] - r.position[2]);
        return d > STILL_LINEAR || quatAngleBetween(pose.rotation, r.rotation) > STILL_ANGULAR;
      });
    let lastMoving = standerMotion.frames.length - 1;
    while (!moved(standerMotion.frames[lastMoving]!)) lastMoving--;
    const keptStill = Math.round(DEFAULT_KEEP_STILL_SECONDS / standerMotion.frameTime);
    expect(trimmed.frames).toHaveLength(lastMoving + 1 + keptStill);
    expect(trimmed.frames).toEqual(standerMotion.frames.slice(0, lastMoving + 1 + keptStill));
    // The rest rule waits 5 s of stillness: at least that much goes, less the 0.5 s kept.
    const droppedSeconds = (standerMotion.frames.length - trimmed.frames.length) * standerMotion.frameTime;
    expect(droppedSeconds).toBeGreaterThan(5 - DEFAULT_KEEP_STILL_SECONDS - 0.1);
    expect(readChannels(writeBvh(trimmed)).frames).toHaveLength(trimmed.frames.length);
    console.log(
      `trim: ${standerMotion.frames.length} frames to ${trimmed.frames.length} (${droppedSeconds.toFixed(2)} s of stillness dropped)`,
    );
  });
});
