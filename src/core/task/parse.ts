/**
 * A task read from JSON (a task file, a job's payload), checked field by field before anything
 * is built from it: a task that is wrong is refused with a SchemaError naming the field
 * (`seat.height: expected a number from 0.2 to 1, got 3`).
 */
import type { BoneName, BoxLayout, JointName, KeyPoseName, MotionIntervals, PoseSpec, Vec3 } from '../body';
import { ARTICULATED_JOINTS, IMPULSE_INTERVALS, KEY_POSES, MOTION_GENES, SEATED_POSE } from '../body';
import type { Json } from '../search';
import { arr, bool, fail, num, obj } from '../search';
import type { SeatProp, Task } from './task';

const NAME = /^[a-z][a-z0-9]*(-[a-z0-9]+)*$/;

function text(v: Json, path: string, max: number): string {
  if (typeof v !== 'string' || v.trim() === '') fail(path, `expected a non-empty text, got ${JSON.stringify(v)}`);
  if (v.length > max) fail(path, `expected at most ${max} characters, got ${v.length}`);
  return v;
}

function within(v: Json, path: string, min: number, max: number): number {
  const x = num(v, path);
  if (x < min || x > max) fail(path, `expected a number from ${min} to ${max}, got ${x}`);
  return x;
}

function vec3(v: Json, path: string, min: number, max: number): Vec3 {
  const [x, y, z] = arr(v, path, 3).map((c, i) => within(c, `${path}[${i}]`, min, max));
  return [x!, y!, z!];
}

/** A pose's joint angles, each inside its joint's range of motion (joints.ts). */
function poseOf(v: Json, path: string): PoseSpec {
  const o = obj(v, path);
  const rootRotation = vec3(o.rootRotation, `${path}.rootRotation`, -Math.PI, Math.PI);
  const joints: Partial<Record<JointName, Vec3>> = {};
  const given = obj(o.joints, `${path}.joints`);
  for (const [name, angles] of Object.entries(given)) {
    const def = ARTICULATED_JOINTS.find((j) => j.name === name);
    const at = `${path}.joints.${name}`;
    if (!def) fail(at, `no such joint; the joints are ${ARTICULATED_JOINTS.map((j) => j.name).join(', ')}`);
    const value = vec3(angles, at, -Math.PI, Math.PI);
    value.forEach((angle, axis) => {
      const [low, high] = def.limits[axis]!;
      if (angle < low - 1e-9 || angle > high + 1e-9)
        fail(`${at}[${axis}]`, `${angle} rad is outside the joint's range [${low.toFixed(3)}, ${high.toFixed(3)}]`);
    });
    joints[name as JointName] = value;
  }
  return { rootRotation, joints };
}

function seatOf(v: Json): SeatProp | null {
  if (v === null) return null;
  const o = obj(v, 'seat');
  return {
    height: within(o.height, 'seat.height', 0.2, 1),
    depth: within(o.depth, 'seat.depth', 0.2, 1),
    width: within(o.width, 'seat.width', 0.2, 1.5),
    frontAhead: within(o.frontAhead, 'seat.frontAhead', -0.5, 0.8),
  };
}

function sitesOf(v: Json): BoneName[] {
  const seen = new Set<string>();
  return arr(v, 'burstSites').map((name, i) => {
    const at = `burstSites[${i}]`;
    if (typeof name !== 'string' || !IMPULSE_INTERVALS[name as BoneName]) {
      fail(at, `${JSON.stringify(name)} is not a bone the bursts can act on (${Object.keys(IMPULSE_INTERVALS).join(', ')})`);
    }
    if (seen.has(name)) fail(at, `${name} is listed twice`);
    seen.add(name);
    return name as BoneName;
  });
}

function boxesOf(v: Json): BoxLayout {
  const o = obj(v, 'boxes');
  const centre = (key: string) => vec3(o[key], `boxes.${key}`, -3, 3);
  const half = (key: string) => vec3(o[key], `boxes.${key}`, 0.001, 3);
  return {
    feetCenter: centre('feetCenter'),
    feetHalf: half('feetHalf'),
    hipsCenter: centre('hipsCenter'),
    hipsHalf: half('hipsHalf'),
    headCenter: centre('headCenter'),
    headHalf: half('headHalf'),
  };
}

/**
 * The task's own motion-gene intervals: each names a motion gene (motion.ts) and gives
 * [min, max] with min ≤ max; a joint-axis gene's stays inside the joint's range of motion.
 */
function intervalsOf(v: Json): MotionIntervals {
  const o = obj(v, 'motionIntervals');
  const out: Record<string, readonly [number, number]> = {};
  for (const [name, range] of Object.entries(o)) {
    const at = `motionIntervals.${name}`;
    const gene = MOTION_GENES.find((g) => g.name === name);
    if (!gene) fail(at, 'no such motion gene (docs/model.md, "Motion genes", lists them)');
    const [min, max] = arr(range, at, 2).map((x, i) => num(x, `${at}[${i}]`)) as [number, number];
    if (min > max) fail(at, `the minimum ${min} is above the maximum ${max}`);
    const [, jointName, axis] = name.split('.');
    const joint = axis === undefined ? undefined : ARTICULATED_JOINTS.find((j) => j.name === jointName);
    if (joint && gene.unit === 'rad') {
      const [low, high] = joint.limits['xyz'.indexOf(axis!)]!;
      if (min < low - 1e-9 || max > high + 1e-9)
        fail(at, `[${min}, ${max}] rad reaches outside the joint's range [${low.toFixed(3)}, ${high.toFixed(3)}]`);
    }
    out[name] = [min, max];
  }
  return out;
}

/** A caption for each key pose (KEY_POSES). */
function keyPoseLabelsOf(v: Json): Record<KeyPoseName, string> {
  const o = obj(v, 'keyPoseLabels');
  return Object.fromEntries(KEY_POSES.map((name) => [name, text(o[name], `keyPoseLabels.${name}`, 60)])) as Record<KeyPoseName, string>;
}

/** Whether two poses are the same joint angles (missing joints are 0). */
function samePose(a: PoseSpec, b: PoseSpec): boolean {
  const angles = (p: PoseSpec, name: JointName) => p.joints[name] ?? [0, 0, 0];
  const same = (x: Vec3, y: Vec3) => x.every((c, i) => c === y[i]);
  return same(a.rootRotation, b.rootRotation) && ARTICULATED_JOINTS.every((j) => same(angles(a, j.name), angles(b, j.name)));
}

/** Checks a task given as JSON and returns it typed; throws a SchemaError naming the field. */
export function parseTask(value: Json): Task {
  const o = obj(value, 'task');
  const name = text(o.name, 'name', 40);
  if (!NAME.test(name)) fail('name', `expected lower-case words joined by hyphens (e.g. "low-stool"), got "${name}"`);
  const start = obj(o.start, 'start');
  const pose = poseOf(start.pose, 'start.pose');
  const intro = bool(start.intro, 'start.intro');
  // The stored intro ends in the paper's seated pose: from any other start it would jump.
  if (intro && !samePose(pose, SEATED_POSE))
    fail('start.intro', 'the stored intro ends in the floor-sit pose; another start cannot have it');
  if (!('seat' in o)) fail('seat', 'missing (null for none)');
  return {
    name,
    label: text(o.label, 'label', 80),
    description: text(o.description, 'description', 300),
    start: { pose, intro },
    seat: seatOf(o.seat),
    burstSites: sitesOf(o.burstSites),
    boxes: boxesOf(o.boxes),
    motionIntervals: intervalsOf(o.motionIntervals),
    keyPoseLabels: keyPoseLabelsOf(o.keyPoseLabels),
  };
}

/** Parses the text of a task file (`--task FILE.json`). */
export function parseTaskFile(text: string): Task {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    fail('task', `not valid JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  return parseTask(value);
}
