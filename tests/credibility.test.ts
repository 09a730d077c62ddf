/**
 * Physical credibility of the model through the real Rapier engine (issue 9): standing that lasts
 * a minute, pushes, the seated start at rest, impacts that keep energy, joints, limits and the
 * ground honest, bursts that lift rather than throw, a reflex that needs the ground, strength by
 * direction, and the rest rule and solver precision that the rest relies on. `npm run
 * physics-audit` measures the same over many genomes; these are the checks that must never fail.
 */
import { FLOOR_SIT } from '../src/core/task';
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import type { Rapier } from '../src/physics/rapier';
import type { StartState } from '../src/physics/evaluate';
import { RestWindow, evaluateGenome } from '../src/physics/evaluate';
import { startEngine } from '../src/physics/engine';
import { TEST_ENGINE } from './testEngine';
import { firstRandomStander, motionGeneAt } from './standers';
import type { HoldReport, InvariantsReport, PushDirection, PushReport, SeatedReport } from '../src/physics/audit';
import { LIMIT_TURN_LARGE, PUSH_DIRECTIONS, largestJointSeparation, largestLimitOvershoot, runProbe } from '../src/physics/audit';
import { probeFreeJointLimits } from '../src/physics/limitProbe';
import { SkeletonWorld } from '../src/physics/skeletonWorld';
import type { WorldSnapshot } from '../src/physics/skeletonWorld';
import type { MuscleSnapshot } from '../src/physics/muscles';
import { forceVelocityFactor } from '../src/physics/muscles';
import {
  ARTICULATED_JOINTS,
  BODY_BONES,
  BURST_CEILING,
  DEFAULT_BURST,
  POSE_FLOATS,
  SQUAT_POSE,
  STANCE_COM_REACH,
  STANDING_POSE,
  decodeMotion,
  fitness,
  fitnessPoints,
  motionPlan,
  stanceComAhead,
  referenceMotionGenes,
  jointAxisAngles,
  lowestPoint,
  poseOnGround,
  quatConjugate,
  quatMultiply,
  quatFromJointAngles,
  engineLimits,
  randomGenome,
  strongestGenome,
  noImpulseGenome,
} from '../src/core/body';
import type { BodyPose, BoneName, Genome } from '../src/core/body';
import { Rng } from '../src/core/search';
import { PHYSICS } from '../src/physics/model';
import { layoutRow } from '../src/app/rowLayout';

let rapier: Rapier;
let start: StartState;
/** The first of the random genomes of seed 1 that stands. */
let stander: Genome;
const options = { burst: DEFAULT_BURST, propagation: 'subtree' as const };

beforeAll(async () => {
  const engine = await startEngine(TEST_ENGINE);
  rapier = engine.rapier;
  start = engine.startFor(FLOOR_SIT);
  stander = firstRandomStander(rapier, start);
});

describe('standing lasts', () => {
  it('a stander simulated on for 60 s with no new impulse still stands, its feet within 1 cm, resting on the ground', () => {
    const { result, report } = runProbe(rapier, start, stander, options, { kind: 'hold', seconds: 60 });
    const hold = report as HoldReport;
    expect(result.fitness).toBe(0);
    expect(hold.fitness).toBe(0);
    expect(hold.footDriftM).toBeLessThan(0.01);
    // On the ground, not in it: the soles are within 3 mm of y = 0.
    expect(Math.abs(hold.soleDepthM)).toBeLessThan(0.003);
  });

  it('a staggered stance whose back foot crept before feet were planted holds 60 s, its feet within 1 cm', () => {
    // Unplanted, its back foot slid 0.16 mm/s under 620 N, 11 mm in the first minute (the solver's:
    // the same with the feet's friction at 3); planted, 0.1 mm in 30 s (measured).
    const { genome } = JSON.parse(readFileSync(new URL('./fixtures/creeping-stance.json', import.meta.url), 'utf8')) as { genome: Genome };
    const { result, report } = runProbe(rapier, start, genome, options, { kind: 'hold', seconds: 60 });
    const hold = report as HoldReport;
    expect(result.fitness).toBe(0);
    expect(hold.fitness).toBe(0);
    expect(hold.footDriftM).toBeLessThan(0.01);
    expect(hold.footDriftPastHeldAtS).toBeNull();
  });

  it('the feet of a quiet stander are planted; a push lets them go, and they are planted again once it is still', () => {
    const seen: string[] = [];
    evaluateGenome(rapier, start, stander, {
      ...options,
      atEnd: (sw) => {
        const planted = () => `${sw.isPlanted('L-Foot')} ${sw.isPlanted('R-Foot')}`;
        seen.push(planted());
        sw.applyImpulse('Spine3', 0, 0, 20);
        seen.push(planted());
        let moved = false;
        for (let s = 0; s < 600; s++) {
          sw.step();
          if (!sw.isPlanted('L-Foot') && !sw.isPlanted('R-Foot') && sw.state.fastestSpeed() > PHYSICS.solver.standingSpeed) moved = true;
        }
        seen.push(String(moved), planted(), String(fitness(sw.readPose(), start.boxes).total));
      },
    });
    expect(seen).toEqual(['true true', 'false false', 'true', 'true true', '0']);
  });

  it.each(Object.keys(PUSH_DIRECTIONS) as PushDirection[])(
    'a stander survives a 20 N s push on the chest, %s, 3 s after its evaluation',
    (direction) => {
      const { report } = runProbe(rapier, start, stander, options, { kind: 'push', impulse: 20, direction, settle: 3, after: 10 });
      expect((report as PushReport).fitnessBefore).toBe(0);
      expect((report as PushReport).fitness).toBe(0);
    },
  );

  // No stepping is modelled (README, "Physical credibility"): a hard shove must fell it, or the
  // 20 N s cases would pass just as well for a body that nothing can move. 50 N s: this stander's
  // wide stance takes 40 N s from its right (measured; some evolved standers take 40 N s sideways too).
  it.each(Object.keys(PUSH_DIRECTIONS) as PushDirection[])(
    'a stander pushed with 50 N s on the chest, %s, 3 s after its evaluation, falls',
    (direction) => {
      const { report } = runProbe(rapier, start, stander, options, { kind: 'push', impulse: 50, direction, settle: 3, after: 10 });
      expect((report as PushReport).fitnessBefore).toBe(0);
      // Fallen, not wobbling at the edge of a box: Ψ above 1, as for the seated start (about 3 measured).
      expect((report as PushReport).fitness).toBeGreaterThan(1);
    },
  );

  it('a stance whose genes put the weight over the toes stands on feet moved under it and survives a 20 N s push from behind', () => {
    // The first random stander of seed 2 stands with its centre of mass behind the soles' middle;
    // its stance genes are set to both feet 15 cm behind the hips and the trunk 20° forward.
    const leaning = [...firstRandomStander(rapier, start, 2)];
    leaning[motionGeneAt('stance.L-foot')] = -0.15;
    leaning[motionGeneAt('stance.R-foot')] = -0.15;
    leaning[motionGeneAt('stance.lean')] = 0.35;
    const plan = motionPlan(leaning, DEFAULT_BURST);
    expect(plan.stanceFootShift).toBeGreaterThan(0.05);
    expect(stanceComAhead(plan.poses.stance)).toBeCloseTo(STANCE_COM_REACH, 4);
    const { report } = runProbe(rapier, start, leaning, options, { kind: 'push', impulse: 20, direction: 'forward', settle: 3, after: 10 });
    expect((report as PushReport).fitnessBefore).toBe(0);
    expect((report as PushReport).fitness).toBe(0);
  });
});

describe('the seated start rests', () => {
  it('with no impulse for 60 s no body moves more than 5 mm and the potential energy does not rise by 0.05 J', () => {
    const { report } = runProbe(rapier, start, noImpulseGenome(DEFAULT_BURST), options, { kind: 'seated', seconds: 60 });
    const seated = report as SeatedReport;
    expect(seated.driftM).toBeLessThan(0.005);
    expect(seated.energyGainJ).toBeLessThan(0.05);
  });
});

describe('impacts behave and bursts lift rather than throw', () => {
  it("over random genomes and the strongest burst: no energy gain over 100 J in a step after the last impulse, joints within 5 cm, limits within 5°, no bone 2 cm in the ground, hips below 2.5 m, every part below the view's top", () => {
    const rng = new Rng(2026);
    const genomes = Array.from({ length: 6 }, () => randomGenome(rng, DEFAULT_BURST));
    genomes.push(strongestGenome(DEFAULT_BURST));
    // The page's rows (a phone's grid): a body that falls stays clear of the boxes of the rows
    // in front and behind (the audit checks the longest fall of 100 random genomes).
    const rows = layoutRow(20, 0.5, start.boxes);
    const boxFront = Math.max(start.boxes.feet.max[2], start.boxes.head.max[2]);
    const boxBack = Math.min(start.boxes.feet.min[2], start.boxes.head.min[2]);
    for (const genome of genomes) {
      const r = runProbe(rapier, start, genome, options, { kind: 'invariants' }).report as InvariantsReport;
      expect(rows.rows).toBeGreaterThan(1);
      expect(r.reachM.back).toBeLessThan(rows.depth - boxFront);
      expect(r.reachM.front).toBeLessThan(rows.depth + boxBack);
      expect(r.status).toBe('rest');
      expect(r.maxEnergyGainJ).toBeLessThan(100);
      expect(r.maxJointSeparationM).toBeLessThan(0.05);
      expect((r.maxLimitOvershootRad * 180) / Math.PI).toBeLessThan(5);
      expect(r.maxPenetrationM).toBeLessThan(0.02);
      expect(r.peakHipHeightM).toBeLessThan(2.5);
      // The page frames the view up to BURST_CEILING: no skeleton leaves it.
      expect(r.peakHeightM).toBeLessThan(BURST_CEILING);
      if (r.reflexStartedAirborne !== null) expect(r.reflexStartedAirborne).toBe(false);
    }
  });

  it('a body that falls 1.5 m onto its chest keeps its joints within 2.5 cm (fast steps taken in halves)', () => {
    // Tilted 69° forward, one arm raised: the chest reaches the ground at about 5 m/s. Taken in
    // one step each, such a landing stopped the chest while the limbs went on (40 mm here).
    const placed = poseOnGround({ rootRotation: [1.2, 0, 0], joints: { 'L-Shoulder': [-1.5, 0, 0], 'R-Shoulder': [-0.5, 0, -0.3] } });
    const lifted = new Map<BoneName, BodyPose>();
    for (const [name, p] of placed)
      lifted.set(name, { position: [p.position[0], p.position[1] + 1.5, p.position[2]], rotation: p.rotation });
    const sw = SkeletonWorld.create(rapier, lifted);
    let fastest = 0;
    let worst = 0;
    for (let s = 0; s < 120; s++) {
      sw.step();
      fastest = Math.max(fastest, sw.state.fastestSpeed());
      worst = Math.max(worst, largestJointSeparation(sw.readPose()).m);
    }
    const halved = (sw.stepsAt.get(PHYSICS.solver.contactImpact) ?? 0) + (sw.stepsAt.get(PHYSICS.solver.balancingImpact) ?? 0);
    sw.free();
    expect(fastest).toBeGreaterThan(5);
    expect(halved).toBeGreaterThan(0);
    expect(worst).toBeLessThan(0.025);
  });

  it('the joint-separation measure sees a joint pulled apart (it can fail)', () => {
    const pose = new Map(start.bodies);
    const head = pose.get('Head')!;
    pose.set('Head', { position: [head.position[0], head.position[1] + 0.03, head.position[2]], rotation: head.rotation });
    expect(largestJointSeparation(start.bodies).m).toBeLessThan(1e-6);
    const separated = largestJointSeparation(pose);
    expect(separated.m).toBeCloseTo(0.03, 6);
    expect(separated.joint).toBe('Neck');
  });

  it('the limit overshoot names the joint axis and the end it passed', () => {
    const knee = ARTICULATED_JOINTS.find((j) => j.name === 'L-Knee')!;
    const hip = ARTICULATED_JOINTS.find((j) => j.name === 'R-Hip')!;
    expect(largestLimitOvershoot(poseOnGround(STANDING_POSE)).rad).toBe(0);
    const bent = poseOnGround({
      rootRotation: [0, 0, 0],
      joints: { 'L-Knee': [knee.limits[0]![0] - 0.05, 0, 0], 'R-Hip': [0, 0, hip.limits[2]![1] + 0.1] },
    });
    const worst = largestLimitOvershoot(bent);
    expect(worst).toMatchObject({ joint: 'R-Hip', axis: 'z', end: 'max' });
    expect(worst.rad).toBeCloseTo(0.1, 6);
    expect(worst.turnedRad).toBeCloseTo(hip.limits[2]![1] + 0.1, 6);
  });

  it('measures a joint with a frame from it, against the limits the engine enforces there', () => {
    const shoulder = ARTICULATED_JOINTS.find((j) => j.name === 'R-Shoulder')!;
    const frame = shoulder.frame!;
    // Turned from the frame 0.1 rad past the shifted box's x end, about the frame's own x axis.
    const beyond = quatMultiply(quatFromJointAngles(frame), quatFromJointAngles([engineLimits(shoulder)[0][0] - 0.1, 0, 0]));
    const placed = poseOnGround(STANDING_POSE);
    const chest = placed.get('Spine3')!;
    // The whole arm turned as one (the elbow and wrist straight, as standing).
    for (const name of ['R-UpperArm', 'R-LowerArm', 'R-Hand'] as const)
      placed.set(name, { ...placed.get(name)!, rotation: quatMultiply(chest.rotation, beyond) });
    const worst = largestLimitOvershoot(placed);
    expect(worst).toMatchObject({ joint: 'R-Shoulder', axis: 'x', end: 'min' });
    expect(worst.rad).toBeCloseTo(0.1, 6);
    // The hanging arm is inside the shoulder's range, measured so.
    expect(largestLimitOvershoot(poseOnGround(STANDING_POSE)).rad).toBe(0);
  });

  it('the overshoot of joints turned less than a bound leaves out the ones turned further', () => {
    const hip = ARTICULATED_JOINTS.find((j) => j.name === 'R-Hip')!;
    const knee = ARTICULATED_JOINTS.find((j) => j.name === 'L-Knee')!;
    // The thigh flexed 6° past its limit (turned 146°), the knee 3° past straight (turned 3°).
    const bent = poseOnGround({
      rootRotation: [0, 0, 0],
      joints: { 'R-Hip': [hip.limits[0]![0] - 0.1, 0, 0], 'L-Knee': [knee.limits[0]![0] - 0.05, 0, 0] },
    });
    const all = largestLimitOvershoot(bent);
    expect(all).toMatchObject({ joint: 'R-Hip', axis: 'x', end: 'min' });
    expect(all.rad).toBeCloseTo(0.1, 6);
    expect(all.turnedRad).toBeGreaterThan(LIMIT_TURN_LARGE);
    const turnedLess = largestLimitOvershoot(bent, LIMIT_TURN_LARGE);
    expect(turnedLess).toMatchObject({ joint: 'L-Knee', axis: 'x', end: 'min' });
    expect(turnedLess.rad).toBeCloseTo(0.05, 6);
  });
});

describe("the engine's per-axis limits on two free bodies (src/physics/limitProbe.ts)", () => {
  it('measured from the zero pose, hold every spin from the hanging arm and let the raised one, turned past 120°, through', () => {
    const probe = probeFreeJointLimits(rapier);
    expect(probe.fromHangingDeg).toBeLessThan(0.5);
    // If this fails, the engine holds its limits near half a turn: the audit's split at
    // LIMIT_TURN_LARGE and docs/model.md, "Joint limits near half a turn", are then out of date.
    expect(probe.fromRaisedDeg).toBeGreaterThan(5);
    expect(probe.raisedRotationDeg).toBeGreaterThan(120);
    // Measured from its frame, the middle of its range, as the model has it, the raised arm is far
    // from half a turn: it passes by no more than a step's travel.
    expect(probe.inItsFrame.fromHangingDeg).toBeLessThan(0.5);
    expect(probe.inItsFrame.fromRaisedDeg).toBeLessThan(probe.fromRaisedDeg / 2);
  });
});

describe('the get-up reflex needs the ground', () => {
  it('a body dropped upright from 0.3 m, its weight over its feet, starts the reflex only once a foot is down', () => {
    const placed = new Map<BoneName, BodyPose>(
      [...poseOnGround(STANDING_POSE)].map(([n, p]) => [
        n,
        { position: [p.position[0], p.position[1] + 0.3, p.position[2]], rotation: p.rotation },
      ]),
    );
    const sw = SkeletonWorld.create(rapier, placed);
    sw.perform(decodeMotion(referenceMotionGenes(), 0));
    let startedWithSoleAt: number | null = null;
    for (let i = 0; i < 120 && startedWithSoleAt === null; i++) {
      const lowestSole = Math.min(...fitnessPoints(sw.readPose()).feet.map((p) => p[1]));
      sw.step();
      if (sw.muscles.reflexStarted) startedWithSoleAt = lowestSole;
    }
    sw.free();
    expect(startedWithSoleAt).not.toBeNull();
    expect(startedWithSoleAt!).toBeLessThan(PHYSICS.footContactHeight);
  });
});

describe('muscles', () => {
  it('cap a torque by the strength of the direction it acts in', () => {
    // From a squat (knees bent 1.6 rad, hips flexed 1.5 rad) towards standing: the knees
    // extend (x < 0), the hips extend (x > 0).
    const sw = SkeletonWorld.create(rapier, SQUAT_POSE);
    const raw = sw.world.impulseJoints.raw as unknown as { jointSetMotorMaxForce: (h: number, axis: number, f: number) => void };
    const handles = (sw as unknown as { jointHandles: number[] }).jointHandles;
    const sent = new Map<number, number>();
    const original = raw.jointSetMotorMaxForce.bind(raw);
    raw.jointSetMotorMaxForce = (h, axis, f) => {
      if (axis === 3) sent.set(h, f);
      original(h, axis, f);
    };
    sw.holdStanding();
    sw.free();
    const capOf = (name: string) => sent.get(handles[ARTICULATED_JOINTS.findIndex((j) => j.name === name)]!);
    const knee = ARTICULATED_JOINTS.find((j) => j.name === 'L-Knee')!;
    const hip = ARTICULATED_JOINTS.find((j) => j.name === 'L-Hip')!;
    expect(capOf('L-Knee')).toBe(knee.strength[0][0] + knee.passiveFriction);
    expect(capOf('L-Hip')).toBe(hip.strength[0][1] + hip.passiveFriction);
  });

  it("weaken with speed on Hill's hyperbola: full strength held or lengthening, none at ω_max, most power near 0.3 ω_max", () => {
    const k = PHYSICS.muscle.hillCurvature;
    const maxSpeed = PHYSICS.muscle.maxSpeed.knee;
    expect(forceVelocityFactor(0, maxSpeed)).toBe(1);
    expect(forceVelocityFactor(-3, maxSpeed)).toBe(1);
    expect(forceVelocityFactor(maxSpeed, maxSpeed)).toBe(0);
    expect(forceVelocityFactor(2 * maxSpeed, maxSpeed)).toBe(0);
    let previous = 1;
    let bestPower = 0;
    let bestAt = 0;
    for (let i = 1; i < 100; i++) {
      const v = i / 100;
      const f = forceVelocityFactor(v * maxSpeed, maxSpeed);
      expect(f).toBeLessThan(previous);
      // Hill (1938): (F + a)(v + b) = (F0 + a) b, with a = k F0 and b = k v_max; normalised by F0 and v_max.
      expect((f + k) * (v + k)).toBeCloseTo((1 + k) * k, 12);
      if (f * v > bestPower) [bestPower, bestAt] = [f * v, v];
      previous = f;
    }
    expect(bestAt).toBeGreaterThan(0.25);
    expect(bestAt).toBeLessThan(0.35);
  });

  it('read the bodies once per step into buffers equal to what the engine reports', () => {
    const sw = SkeletonWorld.restore(rapier, start.snapshot);
    for (let i = 0; i < 30; i++) sw.step();
    BODY_BONES.forEach((name, i) => {
      const body = sw.bodies.get(name)!;
      const t = body.translation();
      const r = body.rotation();
      const o = i * POSE_FLOATS;
      expect([...sw.state.pose.subarray(o, o + POSE_FLOATS)]).toEqual([t.x, t.y, t.z, r.x, r.y, r.z, r.w]);
      const v = body.linvel();
      const w = body.angvel();
      expect([...sw.state.velocity.subarray(i * 6, i * 6 + 6)]).toEqual([v.x, v.y, v.z, w.x, w.y, w.z]);
    });
    const angles = new Float64Array(3);
    const pose = sw.readPose();
    for (const j of ARTICULATED_JOINTS) {
      sw.state.jointAngles(BODY_BONES.indexOf(j.parentBody!), BODY_BONES.indexOf(j.child), angles, 0);
      const expected = jointAxisAngles(quatMultiply(quatConjugate(pose.get(j.parentBody!)!.rotation), pose.get(j.child)!.rotation));
      for (let a = 0; a < 3; a++) expect(angles[a]).toBeCloseTo(expected[a]!, 12);
    }
    expect(sw.state.lowestPoint()).toBeCloseTo(lowestPoint(pose), 12);
    sw.free();
  });
});

describe('a get-up saved part way', () => {
  it('resumes as the run went on, and paused there keeps its phase while the reflex balances', () => {
    let saved: { world: WorldSnapshot; muscles: MuscleSnapshot; step: number } | null = null;
    const later = new Map<number, Float64Array>();
    let pausedHip = 0;
    evaluateGenome(rapier, start, stander, {
      ...options,
      observer: (step, sw) => {
        if (saved === null && sw.musclePhase === 'rise') {
          saved = { world: sw.snapshot(), muscles: sw.muscles.save(), step };
          pausedHip = sw.hipCenterHeight();
        }
        if (saved !== null && step === saved.step + 60) later.set(60, Float64Array.from(sw.state.pose));
      },
    });
    expect(saved).not.toBeNull();
    const point = saved!;
    const resumed = SkeletonWorld.restoreFrozen(rapier, point.world);
    resumed.muscles.resume(point.muscles, false);
    const paused = SkeletonWorld.restorePaused(rapier, point.world, point.muscles);
    for (let s = 0; s < 60; s++) {
      resumed.step();
      paused.step();
    }
    // The same motion, but not bit for bit: a restored world's floats part from the running one's in
    // their last bit 7 steps on (measured; the muscle model's state is all carried over), and a
    // rise amplifies that: 1 s on, 0.01 mm for one stander, 0.11 mm for another (measured). The
    // bound is far below anything the eye or the rest rule (1 cm) sees; a rise resumed without
    // its muscle state is 28 cm off by then (measured).
    const original = later.get(60)!;
    const apart = Math.max(...Array.from(original, (v, k) => Math.abs(v - resumed.state.pose[k]!)));
    expect(apart).toBeLessThan(1e-3);
    // Three seconds on, the rise (at most 3 s long) has ended unless it is paused.
    for (let s = 60; s < 180; s++) {
      resumed.step();
      paused.step();
    }
    expect(resumed.musclePhase).toBe('stand');
    expect(paused.musclePhase).toBe('rise');
    // Paused at the rise's start, the reflex holds the crouch: at rest, its hips where they were.
    expect(paused.state.fastestSpeed()).toBeLessThan(0.01);
    expect(Math.abs(paused.hipCenterHeight() - pausedHip)).toBeLessThan(0.1);
    resumed.free();
    paused.free();
  });
});

describe('a stance saved with its feet planted', () => {
  it('resumes with them planted and goes on as the run did', () => {
    let saved: { world: WorldSnapshot; muscles: MuscleSnapshot } | null = null;
    let after: Float64Array | null = null;
    evaluateGenome(rapier, start, stander, {
      ...options,
      atEnd: (sw) => {
        saved = { world: sw.snapshot(), muscles: sw.muscles.save() };
        for (let s = 0; s < 60; s++) sw.step();
        after = Float64Array.from(sw.state.pose);
      },
    });
    const point = saved!;
    expect(point.world.plantedHandles.every((h) => h !== null)).toBe(true);
    const resumed = SkeletonWorld.restoreFrozen(rapier, point.world);
    resumed.muscles.resume(point.muscles, false);
    expect(resumed.isPlanted('L-Foot') && resumed.isPlanted('R-Foot')).toBe(true);
    for (let s = 0; s < 60; s++) resumed.step();
    // As a resumed rise (above): the same motion, apart by far less than the rest rule sees.
    const apart = Math.max(...Array.from(after!, (v, k) => Math.abs(v - resumed.state.pose[k]!)));
    expect(apart).toBeLessThan(1e-3);
    expect(resumed.isPlanted('L-Foot') && resumed.isPlanted('R-Foot')).toBe(true);
    resumed.free();
  });
});

describe('the solver spends precision where it is needed', () => {
  it('few iterations in flight, many on the ground', () => {
    const lifted = new Map<BoneName, BodyPose>(
      [...poseOnGround(STANDING_POSE)].map(([n, p]) => [
        n,
        { position: [p.position[0], p.position[1] + 1, p.position[2]], rotation: p.rotation },
      ]),
    );
    const sw = SkeletonWorld.create(rapier, lifted);
    sw.step();
    expect(sw.world.numInternalPgsIterations).toBe(PHYSICS.solver.airborne.pgsIterations);
    sw.free();
    const grounded = SkeletonWorld.restore(rapier, start.snapshot);
    grounded.step();
    expect(grounded.world.numInternalPgsIterations).toBe(PHYSICS.solver.contact.pgsIterations);
    grounded.free();
  });

  it('few substeps of many iterations for a body standing on its stance', () => {
    const standing = SkeletonWorld.create(rapier, STANDING_POSE);
    standing.holdStanding();
    standing.step();
    expect(standing.musclePhase).toBe('stand');
    expect(standing.world.numSolverIterations).toBe(PHYSICS.solver.standing.iterations);
    expect(standing.world.numInternalPgsIterations).toBe(PHYSICS.solver.standing.pgsIterations);
    standing.free();
  });
});

describe("the rest rule (section 3: fully static for 5 s) measures from the window's start", () => {
  const pose = (x: number) => {
    const p = new Float64Array(BODY_BONES.length * POSE_FLOATS);
    for (let o = 0; o < p.length; o += POSE_FLOATS) {
      p[o] = x;
      p[o + 6] = 1;
    }
    return p;
  };

  it('slow creep that no single step shows breaks the window once it adds up to the limit', () => {
    const window = new RestWindow(pose(0));
    // 1 mm per step: far below the limit step by step, 1 cm after 10 steps.
    let broke = -1;
    for (let step = 1; step <= 30 && broke < 0; step++) if (!window.holds(pose(step * 0.001))) broke = step;
    expect(broke).toBe(Math.floor(PHYSICS.restLinear / 0.001) + 1);
  });

  it('a turn beyond the angle limit breaks it, a smaller one does not', () => {
    const window = new RestWindow(pose(0));
    const turned = (angle: number) => {
      const p = pose(0);
      for (let o = 0; o < p.length; o += POSE_FLOATS) {
        p[o + 4] = Math.sin(angle / 2);
        p[o + 6] = Math.cos(angle / 2);
      }
      return p;
    };
    expect(window.holds(turned(PHYSICS.restAngular * 0.9))).toBe(true);
    expect(window.holds(turned(PHYSICS.restAngular * 1.1))).toBe(false);
  });
});
