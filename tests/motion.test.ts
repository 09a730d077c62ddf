import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_BURST,
  JOINTS,
  KEY_POSES,
  MOTION_GENES,
  REFERENCE_MOTION,
  SQUAT_POSE,
  STANCE_COM_BEHIND,
  STANCE_COM_REACH,
  STANDING_POSE,
  bodyOrigin,
  decodeMotion,
  geneBounds,
  genomeLength,
  impulseGeneCount,
  motionPlan,
  noImpulseGenome,
  poseBodies,
  postureDistance,
  postureOf,
  randomGenome,
  referenceMotionGenes,
  riseBlends,
  smoothstep,
  soleCorners,
  stanceComAhead,
  transformPoint,
} from '../src/core/body';
import type { JointName, JointTargets } from '../src/core/body';
import { Rng } from '../src/core/search';
import type { StanderMotion } from '../src/core/run';
import { motionDiversity, motionDiversityByBlock } from '../src/core/run';

const limitsOf = (name: JointName) => JOINTS.find((j) => j.name === name)!.limits;

function everyTarget(targets: JointTargets, visit: (joint: JointName, axis: number, value: number) => void): void {
  for (const [joint, v] of Object.entries(targets)) v!.forEach((value, axis) => visit(joint as JointName, axis, value));
}

describe('motion genes', () => {
  it('follow the impulses of Eq. 1 in the genome, with an interval each', () => {
    expect(genomeLength(DEFAULT_BURST)).toBe(impulseGeneCount(DEFAULT_BURST) + MOTION_GENES.length);
    const { min, max } = geneBounds(DEFAULT_BURST);
    const offset = impulseGeneCount(DEFAULT_BURST);
    MOTION_GENES.forEach((g, i) => {
      expect(g.min, g.name).toBeLessThan(g.max);
      expect([min[offset + i], max[offset + i]]).toEqual([g.min, g.max]);
    });
    expect(new Set(MOTION_GENES.map((g) => g.name)).size).toBe(MOTION_GENES.length);
  });

  it('cover two key poses and the stance over spine, hips, knees, ankles, shoulders and elbows, left and right apart', () => {
    for (const pose of ['gather', 'crouch']) {
      for (const joint of ['Spine2', 'L-Knee', 'R-Knee', 'L-Ankle', 'R-Ankle', 'L-Shoulder', 'R-Shoulder', 'L-Elbow', 'R-Elbow']) {
        expect(MOTION_GENES.some((g) => g.name.startsWith(`${pose}.${joint}.`))).toBe(true);
      }
    }
    // The crouch's hips follow from the knees, ankles and the pelvis tilt; the gather's are genes.
    expect(MOTION_GENES.some((g) => g.name === 'gather.L-Hip.x')).toBe(true);
    expect(MOTION_GENES.some((g) => g.name === 'crouch.pelvisTilt')).toBe(true);
    for (const name of [
      'stance.L-width',
      'stance.R-width',
      'stance.L-foot',
      'stance.R-foot',
      'stance.knee',
      'stance.lean',
      'rise.trunkLag',
      'rise.lean',
      'rise.legLag',
      'stance.Spine3.x',
      'stance.Neck.x',
      'rise.seconds',
      'rise.effort',
      'gather.start',
    ]) {
      expect(MOTION_GENES.some((g) => g.name === name)).toBe(true);
    }
  });

  it('decode to targets inside every joint limit for random genomes', () => {
    const rng = new Rng(5);
    for (let n = 0; n < 200; n++) {
      const plan = motionPlan(randomGenome(rng, DEFAULT_BURST), DEFAULT_BURST);
      for (const pose of Object.values(plan.poses)) {
        everyTarget(pose, (joint, axis, value) => {
          const [lo, hi] = limitsOf(joint)[axis]!;
          expect(value, `${joint} ${axis}`).toBeGreaterThanOrEqual(lo);
          expect(value, `${joint} ${axis}`).toBeLessThanOrEqual(hi);
        });
      }
      expect(plan.timing.riseSeconds).toBeGreaterThan(0);
      expect(plan.timing.crouchSeconds).toBeGreaterThan(0);
    }
  });

  it('give the reference motion the script of earlier versions: the squat and the zero stance', () => {
    for (const g of MOTION_GENES) {
      const v = REFERENCE_MOTION[g.name] ?? 0;
      expect(v, g.name).toBeGreaterThanOrEqual(g.min);
      expect(v, g.name).toBeLessThanOrEqual(g.max);
    }
    const plan = decodeMotion(referenceMotionGenes(), 0);
    everyTarget(SQUAT_POSE.joints, (joint, axis, value) => expect(plan.poses.crouch[joint]?.[axis] ?? 0).toBeCloseTo(value, 12));
    everyTarget(plan.poses.stance, (_joint, _axis, value) => expect(value).toBe(0));
    expect(plan.timing).toMatchObject({ riseSeconds: 2, riseEffort: 0.6 });
    expect(
      noImpulseGenome(DEFAULT_BURST)
        .slice(0, impulseGeneCount(DEFAULT_BURST))
        .every((v) => v === 0),
    ).toBe(true);
  });

  it('let left and right differ and derive the stance legs from width, knee flexion and the feet', () => {
    const genes = referenceMotionGenes();
    const at = (name: string) => MOTION_GENES.findIndex((g) => g.name === name);
    genes[at('crouch.L-Knee.x')] = 2.0;
    genes[at('crouch.R-Knee.x')] = 1.6;
    genes[at('stance.L-width')] = 0.1;
    genes[at('stance.R-width')] = 0.05;
    genes[at('stance.knee')] = 0.3;
    const plan = decodeMotion(genes, 0);
    expect(plan.poses.crouch['L-Knee']![0]).toBe(2.0);
    expect(plan.poses.crouch['R-Knee']![0]).toBe(1.6);
    // Hip flexion = knee flexion − dorsiflexion + pelvis tilt (negative angles flex the hip).
    expect(plan.poses.crouch['L-Hip']![0]).toBeCloseTo(-(2.0 - 0.5 + 0.4), 12);
    // Ankles under the hips: the more abducted leg flexes its knee by the gene, the other as
    // much more as brings its ankle to the same height; the thighs tilt forward by about half
    // the knee's flexion (thigh and shank are nearly as long), the ankles dorsiflex by the shank's tilt.
    const stance = plan.poses.stance;
    expect(stance['L-Knee']![0]).toBeCloseTo(0.3, 12);
    expect(stance['R-Knee']![0]).toBeGreaterThan(0.3);
    for (const side of ['L', 'R'] as const) {
      expect(stance[`${side}-Hip`]![0]).toBeCloseTo(-stance[`${side}-Knee`]![0] / 2, 1);
      expect(stance[`${side}-Ankle`]![0]).toBeCloseTo(-stance[`${side}-Hip`]![0] - stance[`${side}-Knee`]![0], 12);
    }
    expect(plan.poses.stance['L-Hip']![2]).toBe(0.1);
    expect(plan.poses.stance['R-Hip']![2]).toBe(-0.05);
    expect(plan.poses.stance['R-Ankle']![2]).toBeCloseTo(0.05, 12);
  });

  it('place each foot where its genes say, both ankles at one height and both soles flat', () => {
    const at = (name: string) => MOTION_GENES.findIndex((g) => g.name === name);
    const place = (bodies: ReturnType<typeof poseBodies>, joint: JointName) => {
      const j = JOINTS.find((d) => d.name === joint)!;
      return transformPoint(bodies.get(j.parentBody!)!, bodyOrigin(j.parentBody!), j.anchor);
    };
    for (const [left, right, knee, leftWidth, rightWidth] of [
      [-0.12, 0.08, 0.05, 0, 0.1],
      [0.08, -0.12, 0.35, 0.1, 0],
      [0, -0.05, 0.2, 0.05, 0.05],
      [0.05, 0.05, 0.1, 0, 0],
    ] as const) {
      const genes = referenceMotionGenes();
      genes[at('stance.L-foot')] = left;
      genes[at('stance.R-foot')] = right;
      genes[at('stance.knee')] = knee;
      genes[at('stance.L-width')] = leftWidth;
      genes[at('stance.R-width')] = rightWidth;
      const plan = decodeMotion(genes, 0);
      const bodies = poseBodies({ rootRotation: [0, 0, 0], joints: plan.poses.stance }, [0, 1, 0]);
      const label = `feet ${left}, ${right}, knee ${knee}`;
      const ankles = (['L', 'R'] as const).map((side) => place(bodies, `${side}-Ankle`));
      const hips = (['L', 'R'] as const).map((side) => place(bodies, `${side}-Hip`));
      expect(Math.abs(ankles[0]![1] - ankles[1]![1]), label).toBeLessThan(1e-9);
      expect(ankles[0]![2] - hips[0]![2], label).toBeCloseTo(left + plan.stanceFootShift, 9);
      expect(ankles[1]![2] - hips[1]![2], label).toBeCloseTo(right + plan.stanceFootShift, 9);
      // Flat within a millimetre (abduction and flexion do not quite commute at the ankle).
      const soles = (['L', 'R'] as const).flatMap((side) =>
        soleCorners(side).map((c) => transformPoint(bodies.get(`${side}-Foot`)!, bodyOrigin(`${side}-Foot`), c)[1]),
      );
      expect(Math.max(...soles) - Math.min(...soles), label).toBeLessThan(0.001);
      // The straighter leg flexes its knee by the gene, the other more.
      const knees = [plan.poses.stance['L-Knee']![0], plan.poses.stance['R-Knee']![0]];
      expect(Math.min(...knees), label).toBeCloseTo(knee, 12);
    }
  });

  it('move both feet under a centre of mass the stance genes put over the toes or the heels, and only then', () => {
    const at = (name: string) => MOTION_GENES.findIndex((g) => g.name === name);
    const stanceWith = (feet: number, lean: number) => {
      const genes = referenceMotionGenes();
      genes[at('stance.L-foot')] = feet;
      genes[at('stance.R-foot')] = feet;
      genes[at('stance.lean')] = lean;
      return decodeMotion(genes, 0);
    };
    // Feet 15 cm behind the hips, the trunk 20° forward: the weight over the toes, the feet move forward.
    const forward = stanceWith(-0.15, 0.35);
    expect(forward.stanceFootShift).toBeGreaterThan(0.05);
    expect(stanceComAhead(forward.poses.stance)).toBeCloseTo(STANCE_COM_REACH, 4);
    // Feet 10 cm ahead of the hips, the trunk 6° back: the weight over the heels, the feet move back.
    const back = stanceWith(0.1, -0.1);
    expect(back.stanceFootShift).toBeLessThan(-0.05);
    expect(stanceComAhead(back.poses.stance)).toBeCloseTo(-STANCE_COM_BEHIND, 4);
    // Feet 5 cm behind the hips, upright or 6° forward; 3 cm behind, 6° forward: nothing moves.
    for (const [feet, lean] of [
      [-0.05, 0],
      [-0.05, 0.1],
      [-0.03, 0.1],
    ] as const) {
      const plan = stanceWith(feet, lean);
      expect(plan.stanceFootShift).toBe(0);
      expect(Math.abs(stanceComAhead(plan.poses.stance))).toBeLessThan(STANCE_COM_BEHIND);
    }
    const rng = new Rng(11);
    let ahead = 0;
    let behind = 0;
    for (let n = 0; n < 200; n++) {
      const plan = motionPlan(randomGenome(rng, DEFAULT_BURST), DEFAULT_BURST);
      if (plan.stanceFootShift > 0) ahead++;
      if (plan.stanceFootShift < 0) behind++;
      const com = stanceComAhead(plan.poses.stance);
      expect(com).toBeLessThan(STANCE_COM_REACH + 1e-4);
      expect(com).toBeGreaterThan(-STANCE_COM_BEHIND - 1e-4);
    }
    // Each bound moves some random stances, together not most of them.
    expect(ahead).toBeGreaterThan(0);
    expect(behind).toBeGreaterThan(0);
    expect(ahead + behind).toBeLessThan(100);
  });

  it('order the rise: the trunk follows the legs by the lag, or leads them, and both arrive together', () => {
    expect(riseBlends(0.5, 0)).toEqual({ leftLeg: 0.5, rightLeg: 0.5, trunk: 0.5, rest: 0.5, lean: 1 });
    const legsFirst = riseBlends(0.3, 0.4);
    expect(legsFirst.trunk).toBe(0);
    expect(legsFirst.leftLeg).toBeCloseTo(smoothstep(0.5), 12);
    expect(legsFirst.rightLeg).toBe(legsFirst.leftLeg);
    const trunkFirst = riseBlends(0.3, -0.4);
    expect(trunkFirst.leftLeg).toBe(0);
    expect(trunkFirst.trunk).toBeCloseTo(smoothstep(0.5), 12);
    for (const lag of [-0.4, 0.25, 0.4]) {
      for (const legLag of [-0.3, 0, 0.2])
        expect(riseBlends(1, lag, legLag)).toEqual({ leftLeg: 1, rightLeg: 1, trunk: 1, rest: 1, lean: 0 });
    }
  });

  it('order the legs within their part of the rise, and lean the trunk most at its middle', () => {
    // The legs lead (lag 0.4: they blend over the first 60 %); the right follows the left by 25 % of that.
    const rightLater = riseBlends(0.15, 0.4, 0.25);
    expect(rightLater.rightLeg).toBe(0);
    expect(rightLater.leftLeg).toBeCloseTo(smoothstep(0.15 / 0.45), 12);
    expect(riseBlends(0.45, 0.4, 0.25).leftLeg).toBe(1);
    expect(riseBlends(0.45, 0.4, 0.25).rightLeg).toBeCloseTo(smoothstep(0.3 / 0.45), 12);
    const leftLater = riseBlends(0.15, 0.4, -0.25);
    expect(leftLater.leftLeg).toBe(0);
    expect(leftLater.rightLeg).toBe(rightLater.leftLeg);
    // The lean follows the trunk's blend w as 4 w (1 - w): none before the trunk moves, all of it halfway.
    expect(riseBlends(0.3, 0.4).lean).toBe(0);
    expect(riseBlends(0.7, 0.4).lean).toBeCloseTo(1, 12);
    expect(riseBlends(0.2, 0).lean).toBeCloseTo(4 * smoothstep(0.2) * (1 - smoothstep(0.2)), 12);
  });

  it("are what the page's help says they are: every key pose and every group of genes named, balance the one thing not evolved", () => {
    const html = readFileSync(new URL('../src/index.html', import.meta.url), 'utf8');
    const section = /<h3>The genes<\/h3>([\s\S]*?)<h3>/.exec(html)?.[1];
    expect(section).toBeDefined();
    const help = section!.replace(/<[^>]+>/g, ' ').replace(/\s+/g, ' ');
    for (const pose of KEY_POSES) expect(help).toContain(pose);
    // A group is a gene name's first part: gather, crouch, stance, rise.
    const groups = new Set(MOTION_GENES.map((g) => g.name.split('.')[0]!));
    expect(groups.size).toBeGreaterThanOrEqual(4);
    for (const group of groups) expect(help).toContain(group);
    expect(help).toMatch(/Only balance \([^)]*\) is not evolved/);
  });
});

describe('posture distance', () => {
  const standing = postureOf(poseBodies(STANDING_POSE, [0, 0.9, 0]));

  it('is zero for the same posture wherever the body stands and whichever way it faces', () => {
    const elsewhere = poseBodies({ rootRotation: [0, 1.2, 0], joints: {} }, [3, 0.9, -2]);
    expect(postureDistance(standing, postureOf(elsewhere))).toBeCloseTo(0, 9);
  });

  it('grows with how far the joints move, ignoring the arms', () => {
    const armsUp = postureOf(
      poseBodies({ rootRotation: [0, 0, 0], joints: { 'L-Shoulder': [-2, 0, 0], 'R-Elbow': [-1.5, 0, 0] } }, [0, 0.9, 0]),
    );
    expect(postureDistance(standing, armsUp)).toBeCloseTo(0, 9);
    const bent = postureOf(poseBodies({ rootRotation: [0, 0, 0], joints: { 'L-Knee': [1, 0, 0], 'R-Knee': [1, 0, 0] } }, [0, 0.9, 0]));
    const moreBent = postureOf(poseBodies({ rootRotation: [0, 0, 0], joints: { 'L-Knee': [2, 0, 0], 'R-Knee': [2, 0, 0] } }, [0, 0.9, 0]));
    expect(postureDistance(standing, bent)).toBeGreaterThan(0.02);
    expect(postureDistance(standing, moreBent)).toBeGreaterThan(postureDistance(standing, bent));
  });
});

describe('motion diversity', () => {
  const standing = postureOf(poseBodies(STANDING_POSE, [0, 0.9, 0]));
  const bent = postureOf(poseBodies({ rootRotation: [0, 0, 0], joints: { 'L-Knee': [1, 0, 0], 'R-Knee': [1, 0, 0] } }, [0, 0.9, 0]));
  const stander = (seed: number, final: typeof standing, riseSeconds: number | null, lift = standing): StanderMotion => ({
    seed,
    airborneSeconds: seed / 10,
    totalImpulseNs: 600 + seed,
    riseSeconds,
    seatOffToUprightSeconds: riseSeconds,
    peakTrunkFlexionRad: seed / 100,
    // Seed 3's moments were not measured (it never got up in this made-up set).
    peakHipExtensionNmPerKg: seed === 3 ? null : seed / 2,
    peakKneeExtensionNmPerKg: seed === 3 ? null : seed / 4,
    peakHipPlusKneeNmPerKg: seed === 3 ? null : seed,
    finalPosture: final,
    risePostures: [final, final],
    liftPostures: [lift, lift],
    stabilityPoints: 4,
    stablePoints: seed,
    pausedStablePoints: seed + 1,
    peakMotorPowerBoundW: 1000 * seed,
  });

  it('takes the median of the pairwise distances, the span of the rise times and the shares over all standers', () => {
    const d = motionDiversity([stander(1, standing, 1.2), stander(2, standing, 2.5), stander(3, bent, null)]);
    const apart = postureDistance(standing, bent);
    // Pairs: (1,2) 0, (1,3) apart, (2,3) apart; the lifts all stand alike.
    expect(d.liftMedianM).toBe(0);
    expect(d.finalPoseMedianM).toBeCloseTo(apart, 12);
    expect(d.finalPoseMaxM).toBeCloseTo(apart, 12);
    expect(d.riseMedianM).toBeCloseTo(apart, 12);
    expect(d.riseSecondsSpan).toBeCloseTo(1.3, 12);
    expect(d.airborneMedianSeconds).toBeCloseTo(0.2, 12);
    expect(d.staticStabilityShare).toBeCloseTo(6 / 12, 12);
    expect(d.pausedStabilityShare).toBeCloseTo(9 / 12, 12);
    expect(d.peakMotorPowerBoundW).toBe(3000);
    // The moments' medians leave out the stander that has none: seeds 1 and 2.
    expect(d.peakHipExtensionMedianNmPerKg).toBeCloseTo(0.75, 12);
    expect(d.peakKneeExtensionMedianNmPerKg).toBeCloseTo(0.375, 12);
    expect(d.peakHipPlusKneeMedianNmPerKg).toBeCloseTo(1.5, 12);
  });

  it('per block of ten seeds: each block compares only its own seeds, in the order the seeds ran', () => {
    // Seeds 1..25: block 1..10 has standers that all stand the same way, block 11..20 two that differ, 21..25 none.
    const standers = [
      stander(1, standing, 1),
      stander(4, standing, 1),
      stander(12, standing, 1),
      stander(17, bent, 1),
      stander(40, bent, 1),
    ];
    const seeds = Array.from({ length: 25 }, (_, i) => i + 1);
    const blocks = motionDiversityByBlock(standers, seeds, 10);
    expect(blocks.map((b) => [b.firstSeed, b.lastSeed, b.standers])).toEqual([
      [1, 10, 2],
      [11, 20, 2],
      [21, 25, 0],
    ]);
    expect(blocks[0]!.finalPoseMedianM).toBeCloseTo(0, 12);
    expect(blocks[1]!.finalPoseMedianM).toBeCloseTo(postureDistance(standing, bent), 12);
    expect(blocks[2]!.finalPoseMedianM).toBeNull();
    // Over all the seeds the median hides that block 1's two stand alike.
    expect(motionDiversity(standers.slice(0, 4)).finalPoseMedianM).toBeGreaterThan(0);
  });

  it('says nothing rather than zero when there is nothing to compare', () => {
    const d = motionDiversity([]);
    expect(d.standers).toBe(0);
    expect(d.finalPoseMedianM).toBeNull();
    expect(d.riseSecondsSpan).toBeNull();
    expect(d.staticStabilityShare).toBeNull();
    expect(d.pausedStabilityShare).toBeNull();
  });
});
