/**
 * Physical credibility through the real Rapier engine (issue 2): seated rest, standing still,
 * zero impulses never standing, real standing (feet-only contact, still standing 5 s later),
 * impulses conserving momentum, determinism and the worst fitness for blow-ups.
 */
import { FLOOR_SIT } from '../src/core/task';
import { beforeAll, describe, expect, it } from 'vitest';
import type { Rapier } from '../src/physics/rapier';
import { engineHeapBytes } from '../src/physics/rapier';
import type { StartState } from '../src/physics/evaluate';
import { applySharedImpulse, evaluateGenome, impulseShares } from '../src/physics/evaluate';
import { startEngine } from '../src/physics/engine';
import { TEST_ENGINE } from './testEngine';
import { firstRandomStander, motionGeneAt } from './standers';
import { SkeletonWorld } from '../src/physics/skeletonWorld';
import {
  ACTIVE_BONES,
  BODY_BONES,
  BONES,
  BONE_NAMES,
  DEFAULT_BURST,
  STANDING_POSE,
  TOTAL_MASS,
  WORST_FITNESS,
  ancestors,
  bone,
  descendants,
  fitness,
  fitnessPoints,
  genesPerBone,
  impulseGeneCount,
  randomGenome,
  poseMap,
  quatAngleBetween,
  noImpulseGenome,
  POSTURE_JOINTS,
  postureOf,
} from '../src/core/body';
import type { BodyPose, BoneName, Posture } from '../src/core/body';
import { PHYSICS } from '../src/physics/model';
import { Rng } from '../src/core/search';

let rapier: Rapier;
let start: StartState;

beforeAll(async () => {
  const engine = await startEngine(TEST_ENGINE);
  rapier = engine.rapier;
  start = engine.startFor(FLOOR_SIT);
});

const burst = DEFAULT_BURST;
const bodyMap = poseMap;

/** A hand-made lift: Spine2 pulled up with the same impulse ten times (N s). */
function spine2Lift(perImpulse: number) {
  const g = noImpulseGenome(burst);
  const j = ACTIVE_BONES.indexOf('Spine2');
  for (let k = 1; k <= burst.count; k++) g[j * genesPerBone(burst) + k] = perImpulse;
  return g;
}

function maxMotion(a: ReadonlyMap<BoneName, BodyPose>, b: ReadonlyMap<BoneName, BodyPose>) {
  let linear = 0;
  let angular = 0;
  for (const [name, pa] of a) {
    const pb = b.get(name)!;
    linear = Math.max(
      linear,
      Math.hypot(pa.position[0] - pb.position[0], pa.position[1] - pb.position[1], pa.position[2] - pb.position[2]),
    );
    angular = Math.max(angular, quatAngleBetween(pa.rotation, pb.rotation));
  }
  return { linear, angular };
}

/** Colliders of the skeleton touching the ground, by the bone that owns them. */
function bonesTouchingGround(sw: SkeletonWorld): Set<string> {
  const touching = new Set<string>();
  const ground = sw.world.getCollider(0);
  sw.world.contactPairsWith(ground, (other) => {
    let inContact = false;
    // Predictive contacts reach ahead of the shapes (PHYSICS.predictionDistance): only those
    // within 2 mm of touching count.
    sw.world.contactPair(ground, other, (manifold) => {
      for (let k = 0; k < manifold.numContacts(); k++) if (manifold.contactDist(k) < 0.002) inContact = true;
    });
    if (!inContact) return;
    const body = other.parent();
    for (const [name, b] of sw.bodies) if (b.handle === body?.handle) touching.add(name);
  });
  return touching;
}

describe('the ragdoll', () => {
  it('is 16 dynamic bodies of 70 kg joined by 15 impulse joints, nothing kinematic or fixed', () => {
    const sw = SkeletonWorld.create(rapier, STANDING_POSE);
    const bodies = [...sw.bodies.values()];
    expect(bodies).toHaveLength(16);
    for (const b of bodies) expect(b.isDynamic()).toBe(true);
    expect(bodies.reduce((m, b) => m + b.mass(), 0)).toBeCloseTo(TOTAL_MASS, 3);
    expect(sw.world.impulseJoints.len()).toBe(15);
    sw.free();
  });

  it('1. rests seated with zero forces and bracing muscles, and stays seated', () => {
    const result = evaluateGenome(rapier, start, noImpulseGenome(burst), { burst, propagation: 'subtree', motion: false });
    expect(result.status).toBe('rest');
    // Rest needs 5 s of stillness; the seated start settles its feet within a few seconds.
    expect(result.seconds).toBeLessThan(PHYSICS.restDuration + 10);
    const end = bodyMap(result.bodies);
    // The feet may still turn a little on the ground; every other body stays where it sat.
    const withoutFeet = (m: Map<BoneName, BodyPose> | ReadonlyMap<BoneName, BodyPose>) =>
      new Map([...m].filter(([n]) => !n.endsWith('Foot')));
    const { linear, angular } = maxMotion(withoutFeet(start.bodies), withoutFeet(end));
    expect(linear).toBeLessThan(0.03);
    expect(angular).toBeLessThan(0.06);
    const pts = fitnessPoints(end);
    const startPts = fitnessPoints(start.bodies);
    expect(Math.hypot(...pts.hipCenter.map((v, i) => v - startPts.hipCenter[i]!))).toBeLessThan(0.02);
    expect(Math.hypot(...pts.headCenter.map((v, i) => v - startPts.headCenter[i]!))).toBeLessThan(0.03);
    expect(pts.hipCenter[1]).toBeLessThan(0.15);
    expect(pts.headCenter[1]).toBeGreaterThan(0.6);
  });

  it('2. placed standing, is still standing and at rest after 20 simulated seconds', () => {
    const sw = SkeletonWorld.create(rapier, STANDING_POSE);
    sw.holdStanding();
    const steps = Math.round(20 / PHYSICS.dt);
    let before = sw.readPose();
    for (let i = 0; i < steps; i++) {
      if (i === steps - Math.round(1 / PHYSICS.dt)) before = sw.readPose();
      sw.step();
    }
    const after = sw.readPose();
    const pts = fitnessPoints(after);
    expect(pts.hipCenter[1]).toBeGreaterThan(0.85);
    expect(pts.headCenter[1]).toBeGreaterThan(1.55);
    // At rest: over the last second every body moved less than 4 rest windows' allowance.
    const { linear, angular } = maxMotion(before, after);
    expect(linear).toBeLessThan(4 * PHYSICS.restLinear);
    expect(angular).toBeLessThan(4 * PHYSICS.restAngular);
    expect(bonesTouchingGround(sw)).toEqual(new Set(['L-Foot', 'R-Foot']));
    sw.free();
  });

  it('3. with all impulses zero, never reaches fitness 0 (either propagation), whatever the muscles do', () => {
    // The reference motion and random motions: muscles alone do not lift a seated body onto its feet.
    const rng = new Rng(16);
    const zero = impulseGeneCount(burst);
    const genomes = [noImpulseGenome(burst), ...Array.from({ length: 4 }, () => randomGenome(rng, burst).fill(0, 0, zero))];
    for (const propagation of ['subtree', 'bone'] as const) {
      for (const genome of genomes) expect(evaluateGenome(rapier, start, genome, { burst, propagation }).fitness).toBeGreaterThan(1);
    }
    expect(start.seatedFitness).toBeGreaterThan(1);
  });

  it('an impulse is shared over the forward sequence φ of its bone in proportion to mass (section 2, subtree)', () => {
    // φ(b) from the Fig. 2 tree read upwards: every bone that has b on its way to the root.
    const forward = (target: BoneName) => BONE_NAMES.filter((b) => b === target || ancestors(b).includes(target));
    expect(forward('L-UpperArm')).toEqual(['L-UpperArm', 'L-LowerArm', 'L-Hand']);
    expect(forward('Spine1')).toEqual([...BONE_NAMES]);
    for (const target of BONE_NAMES) {
      const shares = impulseShares(target, 'subtree');
      const bones = shares.map((s) => s.bone);
      expect(bones).toEqual(descendants(target));
      expect([...bones].sort()).toEqual([...forward(target)].sort());
      const mass = bones.reduce((sum, b) => sum + bone(b).mass, 0);
      for (const s of shares) expect(s.fraction).toBeCloseTo(bone(s.bone).mass / mass, 14);
      expect(shares.reduce((sum, s) => sum + s.fraction, 0)).toBeCloseTo(1, 14);
    }
    // The chest's forward sequence: the upper body, not the pelvis or the legs.
    expect(new Set(impulseShares('Spine2', 'subtree').map((s) => s.bone))).toEqual(
      new Set([
        'Spine2',
        'Spine3',
        'Head',
        'L-Clavicle',
        'L-UpperArm',
        'L-LowerArm',
        'L-Hand',
        'R-Clavicle',
        'R-UpperArm',
        'R-LowerArm',
        'R-Hand',
      ]),
    );
  });

  it('with bone propagation all of an impulse acts on its bone', () => {
    for (const target of BONE_NAMES) expect(impulseShares(target, 'bone')).toEqual([{ bone: target, fraction: 1 }]);
  });

  it("a shared impulse changes the total momentum by exactly its size, each body by its bones' shares (Eq. 1)", () => {
    for (const propagation of ['subtree', 'bone'] as const) {
      for (const target of ['Spine1', 'Spine2', 'L-Clavicle', 'R-UpperArm'] as const) {
        const sw = SkeletonWorld.create(rapier, STANDING_POSE);
        const momenta = () => new Map([...sw.bodies].map(([name, b]) => [name, b.mass() * b.linvel().y]));
        const before = momenta();
        const shares = impulseShares(target, propagation);
        applySharedImpulse(sw, shares, 10);
        const after = momenta();
        // Rapier stores masses and velocities in 32-bit floats: 10 N s is exact to about 1e-6.
        let total = 0;
        for (const name of BODY_BONES) {
          // A clavicle or hip bone is a collider of the chest or pelvis body: its share lands there.
          const expected = shares.filter((s) => bone(s.bone).body === name).reduce((sum, s) => sum + 10 * s.fraction, 0);
          expect(after.get(name)! - before.get(name)!).toBeCloseTo(expected, 5);
          total += after.get(name)! - before.get(name)!;
        }
        expect(total).toBeCloseTo(10, 5);
        sw.free();
      }
    }
  });
});

describe('the settled start as a world snapshot', () => {
  it('restores exactly the world that building one in the settled pose gives, bit for bit, step after step', () => {
    const restored = SkeletonWorld.restore(rapier, start.snapshot);
    expect(restored.readPose()).toEqual(start.bodies);
    const built = SkeletonWorld.create(rapier, start.bodies);
    for (let i = 0; i < 120; i++) {
      // The same upward impulses (N s) on both, so the comparison covers motion, joints and contacts.
      if (i % 6 === 0 && i < 60) for (const w of [restored, built]) w.applyUpwardImpulse('Spine2', 40);
      restored.step();
      built.step();
    }
    expect(restored.readPose()).toEqual(built.readPose());
    expect(maxMotion(start.bodies, restored.readPose()).linear).toBeGreaterThan(0.05);
    restored.free();
    built.free();
  });

  it('restores without growing the WASM heap (the restore leak of World.restoreSnapshot is avoided)', () => {
    for (let i = 0; i < 20; i++) SkeletonWorld.restore(rapier, start.snapshot).free();
    const before = engineHeapBytes(TEST_ENGINE);
    for (let i = 0; i < 300; i++) SkeletonWorld.restore(rapier, start.snapshot).free();
    expect(before).toBeGreaterThan(0);
    expect(engineHeapBytes(TEST_ENGINE)).toBe(before);
  });
});

describe('standing is real', () => {
  it('a lift that stands reaches Ψ = 0 touching the ground with its feet only, and keeps Ψ = 0 for 5 more seconds', () => {
    const genome = firstRandomStander(rapier, start);
    let checkedEnd = false;
    const r = evaluateGenome(rapier, start, genome, {
      burst,
      propagation: 'subtree',
      atEnd: (sw) => {
        checkedEnd = true;
        expect(bonesTouchingGround(sw)).toEqual(new Set(['L-Foot', 'R-Foot']));
        for (let i = 0; i < Math.round(5 / PHYSICS.dt); i++) sw.step();
        expect(fitness(sw.readPose(), start.boxes).total).toBe(0);
      },
    });
    expect(r.status).toBe('rest');
    expect(r.fitness).toBe(0);
    expect(checkedEnd).toBe(true);
  });

  it('gives bit-identical results for the same genome', () => {
    const a = evaluateGenome(rapier, start, spine2Lift(40), { burst, propagation: 'subtree' });
    const b = evaluateGenome(rapier, start, spine2Lift(40), { burst, propagation: 'subtree' });
    expect(b).toEqual(a);
  });

  it('the propagation rule matters: the same burst on that bone only moves the body differently', () => {
    const a = evaluateGenome(rapier, start, spine2Lift(40), { burst, propagation: 'subtree' });
    const b = evaluateGenome(rapier, start, spine2Lift(40), { burst, propagation: 'bone' });
    expect(b.bodies).not.toEqual(a.bodies);
  });

  it('a skeleton that never comes to rest gets the worst fitness and the run goes on', () => {
    // 2000 N s on the chest ten times: the skeleton flies off at the engine's speed cap.
    const r = evaluateGenome(rapier, start, spine2Lift(2000), { burst, propagation: 'subtree' });
    expect(r.status).not.toBe('rest');
    expect(r.fitness).toBe(WORST_FITNESS);
    expect(BONES).toHaveLength(20);
  });
});

describe("the rise's lean and order of the legs decide the motion, through the engine", () => {
  /** Postures every step of the rise (the muscles' phase `rise`) of a stander with some genes set. */
  function riseOf(genes: Readonly<Record<string, number>>) {
    const genome = [...firstRandomStander(rapier, start)];
    for (const [name, value] of Object.entries(genes)) genome[motionGeneAt(name)] = value;
    const postures: Posture[] = [];
    const { fitness: psi } = evaluateGenome(rapier, start, genome, {
      burst,
      propagation: 'subtree',
      observer: (_step, sw) => {
        if (sw.musclePhase === 'rise') postures.push(postureOf(sw.readPose()));
      },
    });
    return Object.assign(postures, { psi });
  }
  const point = (p: Posture, joint: string) => {
    const i = joint === 'head' ? POSTURE_JOINTS.length : POSTURE_JOINTS.findIndex((j) => j.name === joint);
    return [p[3 * i]!, p[3 * i + 1]!, p[3 * i + 2]!] as const;
  };
  /** Hip to ankle (m) of one leg: it lengthens as the knee extends. */
  const legLength = (p: Posture, side: 'L' | 'R') => {
    const hip = point(p, `${side}-Hip`);
    const ankle = point(p, `${side}-Ankle`);
    return Math.hypot(hip[0] - ankle[0], hip[1] - ankle[1], hip[2] - ankle[2]);
  };

  it('a lean of 29° carries the head further forward and lower during the rise than none', () => {
    const upright = riseOf({ 'rise.lean': 0, 'rise.trunkLag': 0.3 });
    const leaning = riseOf({ 'rise.lean': 0.5, 'rise.trunkLag': 0.3 });
    expect(upright.length).toBeGreaterThan(10);
    // Both rise to standing: the lean is a way up, not a fall.
    expect([upright.psi, leaning.psi]).toEqual([0, 0]);
    // Step by step over the rise, how much further forward (z) and lower (y) the leaning head is.
    const steps = Math.min(upright.length, leaning.length);
    let forward = 0;
    let lower = 0;
    for (let i = 0; i < steps; i++) {
      forward = Math.max(forward, point(leaning[i]!, 'head')[2] - point(upright[i]!, 'head')[2]);
      lower = Math.max(lower, point(upright[i]!, 'head')[1] - point(leaning[i]!, 'head')[1]);
    }
    console.log(`rise lean 29°: the head at most ${(forward * 100).toFixed(1)} cm further forward, ${(lower * 100).toFixed(1)} cm lower`);
    expect(forward).toBeGreaterThan(0.03);
    expect(lower).toBeGreaterThan(0.03);
  });

  it('the leg the genes put first straightens first, and the other catches up', () => {
    // The larger of the two legs' lead of the left over the right (m), and the smaller, over the rise.
    const lead = (postures: readonly Posture[]) => postures.map((p) => legLength(p, 'L') - legLength(p, 'R'));
    const leftFirst = lead(riseOf({ 'rise.legLag': 0.3, 'rise.lean': 0 }));
    const rightFirst = lead(riseOf({ 'rise.legLag': -0.3, 'rise.lean': 0 }));
    const together = lead(riseOf({ 'rise.legLag': 0, 'rise.lean': 0 }));
    const spread = (d: readonly number[]) => Math.max(...d) - Math.min(...d);
    expect(Math.max(...leftFirst) - Math.max(...together)).toBeGreaterThan(0.02);
    expect(Math.min(...together) - Math.min(...rightFirst)).toBeGreaterThan(0.02);
    expect(spread(leftFirst)).toBeGreaterThan(spread(together));
  });
});
