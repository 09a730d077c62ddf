import { describe, expect, it } from 'vitest';
import {
  ACTIVE_BONES,
  DEFAULT_BURST,
  IMPULSE_INTERVALS,
  MOTION_GENES,
  burstSchedule,
  geneBounds,
  genesPerBone,
  genomeLength,
  impulseGeneCount,
  randomGenome,
  totalImpulse,
  noImpulseGenome,
} from '../src/core/body';
import { Rng } from '../src/core/search';

describe('burst genome (Eq. 1)', () => {
  const burst = DEFAULT_BURST;

  it('has a start time and χ impulses per active bone', () => {
    expect(genesPerBone(burst)).toBe(1 + burst.count);
    expect(impulseGeneCount(burst)).toBe(ACTIVE_BONES.length * (1 + burst.count));
    expect(genomeLength(burst)).toBe(impulseGeneCount(burst) + MOTION_GENES.length);
  });

  it('draws initial genomes uniformly inside [α_j, β_j]', () => {
    const { min, max } = geneBounds(burst);
    const rng = new Rng(3);
    for (let n = 0; n < 50; n++) {
      const g = randomGenome(rng, burst);
      g.forEach((v, i) => {
        expect(v).toBeGreaterThanOrEqual(min[i]!);
        expect(v).toBeLessThanOrEqual(max[i]!);
      });
    }
    // Every active bone has an upward-only interval from the table.
    for (const name of ACTIVE_BONES) expect(IMPULSE_INTERVALS[name]![0]).toBeGreaterThanOrEqual(0);
  });

  it('schedules impulse κ of bone j at τ_j + κΔt, sorted by time', () => {
    const g = noImpulseGenome(burst);
    const per = genesPerBone(burst);
    const spine2 = ACTIVE_BONES.indexOf('Spine2');
    g[spine2 * per] = 0.2;
    g[spine2 * per + 1] = 5;
    g[spine2 * per + 3] = 7;
    g[0] = 0.05; // Spine1 τ
    g[2] = 11; // Spine1 κ = 2
    const s = burstSchedule(g, burst);
    expect(s).toEqual([
      { time: 0.05 + 2 * burst.interval, bone: 'Spine1', impulse: 11 },
      { time: 0.2 + burst.interval, bone: 'Spine2', impulse: 5 },
      { time: 0.2 + 3 * burst.interval, bone: 'Spine2', impulse: 7 },
    ]);
    expect(totalImpulse(g, burst)).toBe(23);
  });

  it('zero forces pin every impulse gene to 0', () => {
    const zero = { ...burst, impulseScale: 0, maxStart: 0 };
    expect(
      randomGenome(new Rng(1), zero)
        .slice(0, impulseGeneCount(zero))
        .every((v) => v === 0),
    ).toBe(true);
    expect(burstSchedule(randomGenome(new Rng(2), zero), zero)).toEqual([]);
  });
});
