import { describe, expect, it } from 'vitest';
import type { KeyPoseStep, MotionTiming, PhaseSense, PhaseThresholds } from '../src/core/body';
import { GET_UP_STEPS, PhaseController, createPhaseAim, riseBlends, smoothstep } from '../src/core/body';

const THRESHOLDS: PhaseThresholds = {
  dt: 0.01,
  reflexHipHeight: 0.2,
  reflexSupportRadius: 0.25,
  footContactHeight: 0.03,
  riseMinHipHeight: 0.3,
  fallenHipHeight: 0.25,
};

const TIMING: MotionTiming = {
  gatherStart: 0.5,
  gatherSeconds: 0.4,
  gatherEffort: 0.6,
  crouchSeconds: 0.2,
  crouchHold: 0.3,
  crouchEffort: 0.7,
  riseSeconds: 1,
  riseEffort: 0.8,
  riseTrunkLag: 0.2,
  riseLean: 0.3,
  riseLegLag: 0.1,
};

/** A body whose sensed state the test sets. */
class FakeBody implements PhaseSense {
  hip = 0.15;
  footDown = true;
  flat = false;
  support = 0.5;
  hipHeight(): number {
    return this.hip;
  }
  footOnGround(): boolean {
    return this.footDown;
  }
  feetFlat(): boolean {
    return this.flat;
  }
  supportDistance(): number {
    return this.support;
  }
}

/** Advances `steps` steps, as the muscle model does; the changes each gave. */
function run(controller: PhaseController, body: PhaseSense, steps: number): string[] {
  const changes: string[] = [];
  for (let i = 0; i < steps; i++) {
    const change = controller.advance(body);
    if (change !== 'none') changes.push(`${change}@${i}`);
    controller.tick();
  }
  return changes;
}

describe('the phase controller', () => {
  it('braces until the gather time, gathers, crouches once the weight is over a foot, rises after the hold, then stands', () => {
    const c = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    const body = new FakeBody();
    c.perform(TIMING);
    expect(c.phase).toBe('brace');
    expect(c.bracing).toBe(true);
    // The gather starts at 0.5 s: step 50.
    expect(run(c, body, 50)).toEqual([]);
    expect(c.phase).toBe('brace');
    expect(run(c, body, 1)).toEqual(['approach@0']);
    expect(c.phase).toBe('gather');
    expect(c.reflexStarted).toBe(false);
    const aim = c.aim(createPhaseAim());
    expect([aim.from, aim.to, aim.effort, aim.balance, aim.rise]).toEqual([-1, 0, 0.6, false, null]);
    // Hips lifted and the weight over the feet: the crouch.
    body.hip = 0.5;
    body.support = 0.1;
    expect(run(c, body, 1)).toEqual(['approach@0']);
    expect(c.phase).toBe('crouch');
    expect(c.reflexStarted).toBe(true);
    run(c, body, 10);
    const crouching = c.aim(createPhaseAim());
    expect(crouching.to).toBe(1);
    expect(crouching.balance).toBe(true);
    expect(crouching.blend).toBe(smoothstep((11 * 0.01) / 0.2));
    // Held 0.3 s, but the feet are not flat: no rise until they are.
    run(c, body, 40);
    expect(c.phase).toBe('crouch');
    body.flat = true;
    run(c, body, 1);
    expect(c.phase).toBe('rise');
    expect(c.riseProgress).toBeCloseTo(0.01, 12);
    const rising = c.aim(createPhaseAim());
    expect([rising.from, rising.to, rising.effort, rising.riseLean]).toEqual([1, 2, 0.8, 0.3]);
    expect(rising.rise).toEqual(riseBlends(c.riseProgress, 0.2, 0.1));
    // The rise takes 1 s: 100 steps in all.
    run(c, body, 98);
    expect(c.phase).toBe('rise');
    run(c, body, 1);
    expect(c.phase).toBe('stand');
    expect(c.standing).toBe(true);
    const standing = c.aim(createPhaseAim());
    expect([standing.from, standing.to, standing.blend, standing.effort]).toEqual([1, 2, 1, 1]);
  });

  it('crouches straight from the brace when the weight is over a foot before the gather time', () => {
    const c = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    const body = new FakeBody();
    c.perform(TIMING);
    body.hip = 0.5;
    body.support = 0.1;
    expect(run(c, body, 1)).toEqual(['approach@0']);
    expect(c.phase).toBe('crouch');
  });

  it('gives up once fallen after the reflex started, not before; with no motion it only braces', () => {
    const c = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    const body = new FakeBody();
    c.perform(TIMING);
    // Hips at 0.15 m, under the fallen height, in the brace and the gather: not fallen.
    run(c, body, 60);
    expect(c.phase).toBe('gather');
    body.hip = 0.5;
    body.support = 0.1;
    run(c, body, 1);
    body.hip = 0.2;
    expect(run(c, body, 1)).toEqual(['fallen@0']);
    expect(c.phase).toBe('fallen');
    expect(c.bracing).toBe(true);
    body.hip = 0.9;
    body.flat = true;
    run(c, body, 200);
    expect(c.phase).toBe('fallen');
    const still = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    run(still, body, 500);
    expect(still.phase).toBe('brace');
  });

  it('continues from a saved state exactly as it would have gone on', () => {
    const body = new FakeBody();
    const a = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    a.perform(TIMING);
    body.hip = 0.5;
    body.support = 0.1;
    body.flat = true;
    run(a, body, 45);
    const saved = a.save();
    expect(saved.mode).toBe('rise');
    const b = new PhaseController(GET_UP_STEPS, THRESHOLDS);
    b.restore(saved);
    run(a, body, 30);
    run(b, body, 30);
    expect(b.save()).toEqual(a.save());
    expect(b.aim(createPhaseAim())).toEqual(a.aim(createPhaseAim()));
  });

  it('runs a list of any length: two timed approaches before the reflex', () => {
    const steps: KeyPoseStep[] = [
      { ...GET_UP_STEPS[0], timing: { start: 'gatherStart', seconds: 'gatherSeconds', effort: 'gatherEffort' } },
      {
        ...GET_UP_STEPS[0],
        phase: 'second',
        trigger: 'time',
        timing: { start: 'riseSeconds', seconds: 'gatherSeconds', effort: 'riseEffort' },
      },
      GET_UP_STEPS[1],
      GET_UP_STEPS[2],
    ];
    const c = new PhaseController(steps, THRESHOLDS);
    const body = new FakeBody();
    c.perform(TIMING);
    // The first at 0.5 s, the second at 1 s (riseSeconds, as this list says), both approaches.
    expect(run(c, body, 101)).toEqual(['approach@50', 'approach@100']);
    expect(c.phase as string).toBe('second');
    expect(c.aim(createPhaseAim()).effort).toBe(0.8);
    body.hip = 0.5;
    body.support = 0.1;
    run(c, body, 1);
    expect(c.stepIndex).toBe(2);
    expect(c.phase).toBe('crouch');
  });
});
