/**
 * The first uniform random genome of a seed that stands, through the real engine: the physics
 * tests' evolved-free stander. Since the rise's lean and order of the legs are genes, about 1
 * random genome in 70 stands (seed 1's first is its 148th, seed 2's its 54th, measured), so the
 * default is seed 7, whose 8th stands: 60 tries keep the tests' cost a few evaluations.
 */
import type { Rapier } from '../src/physics/rapier';
import type { StartState } from '../src/physics/evaluate';
import { evaluateGenome } from '../src/physics/evaluate';
import type { Genome } from '../src/core/body';
import { DEFAULT_BURST, MOTION_GENES, impulseGeneCount, randomGenome } from '../src/core/body';
import { Rng } from '../src/core/search';

export const RANDOM_STANDER_TRIES = 60;

export function firstRandomStander(rapier: Rapier, start: StartState, seed = 7): Genome {
  const rng = new Rng(seed);
  for (let k = 0; k < RANDOM_STANDER_TRIES; k++) {
    const genome = randomGenome(rng, DEFAULT_BURST);
    if (evaluateGenome(rapier, start, genome, { burst: DEFAULT_BURST, propagation: 'subtree' }).fitness === 0) return genome;
  }
  throw new Error(`none of the first ${RANDOM_STANDER_TRIES} random genomes of seed ${seed} stands`);
}

/** Where the motion gene `name` sits in a genome of the default burst (after the impulse genes of Eq. 1). */
export function motionGeneAt(name: string): number {
  return impulseGeneCount(DEFAULT_BURST) + MOTION_GENES.findIndex((g) => g.name === name);
}
