/**
 * Records a skeleton's motion by simulating its genome again (an evaluation is deterministic,
 * so the recording is the motion the run saw): from the seated start until it rests.
 */
import type { Rapier } from './rapier';
import type { StartState } from './evaluate';
import { evaluateGenome } from './evaluate';
import type { BurstSettings, Genome } from '../core/genome';
import type { Propagation } from '../core/settings';
import type { Motion } from '../core/bvh';
import { PHYSICS } from '../core/physicsModel';
import { INTRO_SECONDS, introPose } from '../core/intro';
import type { BodyPose, BoneName } from '../core/skeleton';

export interface RecordOptions {
  readonly burst: BurstSettings;
  readonly propagation: Propagation;
  /** 30 or 60 frames per second. */
  readonly fps: 30 | 60;
  /** Prepend the stored lying-to-seated motion. */
  readonly withIntro: boolean;
}

export function recordMotion(rapier: Rapier, start: StartState, genome: Genome, options: RecordOptions): Motion {
  const stride = Math.round(1 / (options.fps * PHYSICS.dt));
  const frameTime = stride * PHYSICS.dt;
  const frames: ReadonlyMap<BoneName, BodyPose>[] = [];
  if (options.withIntro) {
    for (let t = 0; t < INTRO_SECONDS; t += frameTime) frames.push(introPose(t));
  }
  frames.push(start.bodies);
  evaluateGenome(rapier, start, genome, {
    burst: options.burst,
    propagation: options.propagation,
    observer: (step, sw) => {
      if (step % stride === 0) frames.push(sw.readPose());
    },
  });
  return { frameTime, frames };
}
