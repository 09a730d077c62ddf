/**
 * The first uniform random genome of a seed that stands, through the real engine: the physics
 * tests' evolved-free stander (about 1 random genome in 12 stands, so 60 tries find one but
 * for a chance of about 1 in 100; seed 1's is found well before that).
 */
import type { Rapier } from '../src/physics/rapier';
import type { StartState } from '../src/physics/evaluate';
import { evaluateGenome } from '../src/physics/evaluate';
import type { Genome } from '../src/core/body';
import { DEFAULT_BURST, MOTION_GENES, impulseGeneCount, randomGenome } from '../src/core/body';
import { Rng } from '../src/core/search';

export const RANDOM_STANDER_TRIES = 60;

export function firstRandomStander(rapier: Rapier, start: StartState, seed = 1): Genome {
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
