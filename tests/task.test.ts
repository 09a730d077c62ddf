/**
 * Tasks as data (src/core/task): the shipped ones read back from their JSON unchanged, a task that
 * is wrong is refused naming the field, and a task decides the genome (its burst sites, its own
 * motion-gene intervals) and where its seat stands.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_BURST, MOTION_GENES, fitnessPoints, geneBounds, genomeLength, impulseGeneCount } from '../src/core/body';
import { SchemaError } from '../src/core/search';
import { DEFAULT_SETTINGS, burstForSettings, parseSetting, specByName } from '../src/core/run';
import {
  CHAIR,
  FLOOR_SIT,
  SEAT_THICKNESS,
  TASKS,
  TASK_NAMES,
  parseTask,
  parseTaskFile,
  placedStart,
  seatBox,
  taskByName,
} from '../src/core/task';

/** A task's JSON, edited field by field. */
type Json = Record<string, any>;

/** The chair task as JSON, with `edit` applied. */
const chairWith = (edit: (o: Json) => void) => {
  const o = JSON.parse(JSON.stringify(CHAIR));
  edit(o);
  return o;
};

describe('tasks', () => {
  it.each(TASK_NAMES)('%s reads back from its own JSON as it is, and is registered under its name', (name) => {
    const task = TASKS[name];
    expect(task.name).toBe(name);
    expect(parseTask(JSON.parse(JSON.stringify(task)))).toEqual(JSON.parse(JSON.stringify(task)));
    expect(taskByName(name)).toBe(task);
  });

  it('names the known tasks when asked for another, on the command line and in the registry', () => {
    expect(() => taskByName('trampoline')).toThrowError('unknown task "trampoline"; this program has floor-sit, chair');
    expect(() => parseSetting(specByName('task')!, 'trampoline')).toThrowError('task: expected one of floor-sit, chair, got "trampoline"');
    expect(parseSetting(specByName('task')!, 'chair')).toBe('chair');
    expect(DEFAULT_SETTINGS.task).toBe('floor-sit');
    expect(() => parseSetting(specByName('strength')!, '0.3')).toThrowError('strength: must be between 0.4 and 1, got 0.3');
    expect(parseSetting(specByName('strength')!, '0.6')).toBe(0.6);
    expect(DEFAULT_SETTINGS.strength).toBe(1);
  });

  it.each([
    ['no name', (o: Json) => delete o.name, /^name: expected a non-empty text/],
    ['a name with spaces', (o: Json) => (o.name = 'low stool'), /^name: expected lower-case words joined by hyphens/],
    ['a seat 3 m high', (o: Json) => (o.seat.height = 3), /^seat\.height: expected a number from 0\.2 to 1, got 3/],
    ['no seat field', (o: Json) => delete o.seat, /^seat: missing \(null for none\)/],
    ['no caption for the crouch', (o: Json) => delete o.keyPoseLabels.crouch, /^keyPoseLabels\.crouch: expected a non-empty text/],
    ['an unknown joint', (o: Json) => (o.start.pose.joints['L-Tail'] = [0, 0, 0]), /^start\.pose\.joints\.L-Tail: no such joint/],
    [
      'a knee bent backwards',
      (o: Json) => (o.start.pose.joints['L-Knee'] = [-1, 0, 0]),
      /^start\.pose\.joints\.L-Knee\[0\]: -1 rad is outside the joint's range/,
    ],
    [
      'an angle that is text',
      (o: Json) => (o.start.pose.rootRotation = [0, '1', 0]),
      /^start\.pose\.rootRotation\[1\]: expected a finite number/,
    ],
    ['the intro from a chair', (o: Json) => (o.start.intro = true), /^start\.intro: the stored intro ends in the floor-sit pose/],
    ['bursts on a foot', (o: Json) => (o.burstSites = ['L-Foot']), /^burstSites\[0\]: "L-Foot" is not a bone the bursts can act on/],
    ['a burst site twice', (o: Json) => (o.burstSites = ['Spine1', 'Spine1']), /^burstSites\[1\]: Spine1 is listed twice/],
    [
      'a box of no size',
      (o: Json) => (o.boxes.hipsHalf = [0.25, 0, 0.4]),
      /^boxes\.hipsHalf\[1\]: expected a number from 0\.001 to 3, got 0/,
    ],
    [
      'an interval of no gene',
      (o: Json) => (o.motionIntervals['rise.wings'] = [0, 1]),
      /^motionIntervals\.rise\.wings: no such motion gene/,
    ],
    [
      'an interval upside down',
      (o: Json) => (o.motionIntervals['rise.seconds'] = [2, 1]),
      /^motionIntervals\.rise\.seconds: the minimum 2 is above the maximum 1/,
    ],
    [
      'a key pose past the joint',
      (o: Json) => (o.motionIntervals['gather.L-Hip.x'] = [-3, -2]),
      /^motionIntervals\.gather\.L-Hip\.x: \[-3, -2\] rad reaches outside the joint's range/,
    ],
  ] as [string, (o: Json) => unknown, RegExp][])('refuses a task with %s, naming the field', (_what, edit, message) => {
    expect(() => parseTask(chairWith(edit))).toThrowError(SchemaError);
    expect(() => parseTask(chairWith(edit))).toThrowError(message);
  });

  it('refuses a task file that is not JSON, saying so', () => {
    expect(() => parseTaskFile('{"name": "stool",')).toThrowError(/^task: not valid JSON/);
  });

  it("decides the genome: the paper's bursts and intervals for floor-sit, no impulse gene and its own intervals for the chair", () => {
    expect(burstForSettings(DEFAULT_SETTINGS)).toBe(DEFAULT_BURST);
    const chair = burstForSettings({ ...DEFAULT_SETTINGS, task: 'chair' });
    expect(chair.sites).toEqual([]);
    expect(impulseGeneCount(chair)).toBe(0);
    expect(genomeLength(chair)).toBe(MOTION_GENES.length);
    const bounds = geneBounds(chair);
    const paper = geneBounds(DEFAULT_BURST);
    const offset = impulseGeneCount(DEFAULT_BURST);
    MOTION_GENES.forEach((gene, i) => {
      const own = CHAIR.motionIntervals[gene.name];
      expect([bounds.min[i], bounds.max[i]]).toEqual(own ? [...own] : [paper.min[offset + i], paper.max[offset + i]]);
    });
    expect(Object.keys(CHAIR.motionIntervals).length).toBeGreaterThan(0);
    // Zero forces pin the impulses only: the chair's motion keeps its intervals.
    expect(geneBounds(burstForSettings({ ...DEFAULT_SETTINGS, task: 'chair', zeroForces: true }))).toEqual(bounds);
  });

  it('puts the seat under the start: its top at its height, its front edge ahead of the hips, a slab open beneath', () => {
    expect(seatBox(FLOOR_SIT)).toBeNull();
    const seat = seatBox(CHAIR)!;
    const hip = fitnessPoints(placedStart(CHAIR)).hipCenter;
    expect(seat.max[1]).toBe(CHAIR.seat!.height);
    expect(seat.max[1] - seat.min[1]).toBeCloseTo(SEAT_THICKNESS, 12);
    expect(seat.max[2]).toBeCloseTo(hip[2] + CHAIR.seat!.frontAhead, 12);
    expect(seat.max[2] - seat.min[2]).toBeCloseTo(CHAIR.seat!.depth, 12);
    expect((seat.min[0] + seat.max[0]) / 2).toBeCloseTo(hip[0], 12);
    // The placed start's hip centre is over the seat, above its top.
    expect(hip[2]).toBeGreaterThan(seat.min[2]);
    expect(hip[2]).toBeLessThan(seat.max[2]);
    expect(hip[1]).toBeGreaterThan(seat.max[1]);
  });
});
