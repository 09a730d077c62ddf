/**
 * Tasks through the real engine: the chair's start sits on its seat with the feet flat, a stored
 * chair stander stands and holds a minute, the zero-effort control stays seated, and a fifth task,
 * one JSON file, settles on its own seat and is simulated like the shipped ones.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import type { Genome } from '../src/core/body';
import { DEFAULT_BURST, fitnessPoints, genomeLength } from '../src/core/body';
import { DEFAULT_SETTINGS, burstForSettings } from '../src/core/run';
import { CHAIR, FLOOR_SIT, parseTaskFile } from '../src/core/task';
import type { HoldReport } from '../src/physics/audit';
import { runProbe } from '../src/physics/audit';
import type { Engine } from '../src/physics/engine';
import { startEngine } from '../src/physics/engine';
import { evaluateGenome } from '../src/physics/evaluate';
import { PHYSICS } from '../src/physics/model';
import { TEST_ENGINE } from './testEngine';

const chairBurst = burstForSettings({ ...DEFAULT_SETTINGS, task: 'chair' });
const options = { burst: chairBurst, propagation: 'subtree' as const };
const { genome: chairStander } = JSON.parse(readFileSync(new URL('./fixtures/chair-stander.json', import.meta.url), 'utf8')) as {
  genome: Genome;
};
let engine: Engine;

beforeAll(async () => {
  engine = await startEngine(TEST_ENGINE);
});

describe('the chair task', () => {
  it('starts seated on its seat: the hips on it, both feet flat on the ground, every body at rest', () => {
    const start = engine.startFor(CHAIR);
    const points = fitnessPoints(start.bodies);
    const seat = start.seat!;
    expect(points.hipCenter[2]).toBeGreaterThan(seat.min[2]);
    expect(points.hipCenter[2]).toBeLessThan(seat.max[2]);
    // The hip centre is a thigh's half-thickness and a little above the seat's top, not fallen off it.
    expect(points.hipCenter[1] - seat.max[1]).toBeGreaterThan(0.05);
    expect(points.hipCenter[1] - seat.max[1]).toBeLessThan(0.15);
    for (const corner of points.feet) expect(Math.abs(corner[1])).toBeLessThan(0.005);
    // Seated, it is not standing: Ψ is the distance from the boxes of a seated body.
    expect(start.seatedFitness).toBeGreaterThan(0.3);
  });

  it('a stored chair stander stands with no impulse at all, and still stands after 60 s more, its feet within 1 cm', () => {
    const start = engine.startFor(CHAIR);
    expect(chairStander).toHaveLength(genomeLength(chairBurst));
    const { result, report } = runProbe(engine.rapier, start, chairStander, options, { kind: 'hold', seconds: 60 });
    const hold = report as HoldReport;
    expect(result.status).toBe('rest');
    expect(result.fitness).toBe(0);
    expect(hold.fitness).toBe(0);
    expect(hold.footDriftM).toBeLessThan(0.01);
    expect(Math.abs(hold.soleDepthM)).toBeLessThan(0.003);
  });

  it('the zero-effort control (no burst, the muscles only bracing the seated pose) stays on its seat and never stands', () => {
    const start = engine.startFor(CHAIR);
    const control = evaluateGenome(engine.rapier, start, chairStander, { ...options, motion: false });
    expect(control.status).toBe('rest');
    expect(control.fitness).toBeGreaterThan(0.3);
    expect(control.fitness).toBeCloseTo(start.seatedFitness, 2);
  });

  it("refuses a genome laid out for another task's bursts", () => {
    expect(() =>
      evaluateGenome(engine.rapier, engine.startFor(CHAIR), chairStander, { burst: DEFAULT_BURST, propagation: 'subtree' }),
    ).toThrowError(/the burst's sites \(Spine1, .*\) are not those of task chair \(none\)/);
  });
});

describe('a weaker body', () => {
  it("caps every motor and the power peak at its strength: the chair stander at 0.4 stays within 0.4 of a person's peak and moves otherwise", () => {
    const powerAt = (strength: number) => {
      let bound = 0;
      const result = evaluateGenome(engine.rapier, engine.startFor(CHAIR, strength), chairStander, {
        ...options,
        atEnd: (sw) => {
          bound = sw.muscles.peakPowerBoundW;
        },
      });
      return { bound, result };
    };
    const full = powerAt(1);
    const weak = powerAt(0.4);
    expect(full.bound).toBeGreaterThan(0);
    expect(weak.bound).toBeLessThanOrEqual(0.4 * PHYSICS.muscle.peakPowerW * (1 + 1e-9));
    expect(weak.result.bodies).not.toEqual(full.result.bodies);
    // Each strength settles its own start (the brace holds with a share of the strength).
    expect(engine.startFor(CHAIR, 0.4)).not.toBe(engine.startFor(CHAIR, 1));
    expect(engine.startFor(CHAIR, 0.4).snapshot.strength).toBe(0.4);
  });
});

describe('a fifth task', () => {
  it('is one JSON file: a low stool settles on its own 38 cm seat, lower than the chair, and is simulated', () => {
    const stool = parseTaskFile(
      JSON.stringify({
        ...CHAIR,
        name: 'low-stool',
        label: 'From a low stool',
        description: 'sit-to-stand from a 38 cm stool',
        seat: { ...CHAIR.seat, height: 0.38 },
        start: {
          intro: false,
          pose: {
            rootRotation: [0, 0, 0],
            joints: { 'L-Hip': [-1.75, 0, 0.05], 'R-Hip': [-1.75, 0, -0.05], 'L-Knee': [1.9, 0, 0], 'R-Knee': [1.9, 0, 0] },
          },
        },
      }),
    );
    const start = engine.startFor(stool);
    const chair = engine.startFor(CHAIR);
    expect(start.seat!.max[1]).toBe(0.38);
    expect(fitnessPoints(start.bodies).hipCenter[1]).toBeLessThan(fitnessPoints(chair.bodies).hipCenter[1] - 0.03);
    expect(engine.startFor(stool)).toBe(start);
    const result = evaluateGenome(engine.rapier, start, chairStander, options);
    expect(['rest', 'timeout']).toContain(result.status);
    expect(result.steps).toBeGreaterThan(0);
    // The floor-sit start is another: no seat.
    expect(engine.startFor(FLOOR_SIT).seat).toBeNull();
  });
});
