/**
 * The one way an engine is started, for the page's worker, the command line's worker threads
 * and the in-process evaluator alike: check the build runs here, load it, settle the paper's start
 * (other tasks' starts settle when first asked for).
 */
import type { EngineBuild } from '../core/run';
import { EngineStartError, checkEngineRuns, errorMessage, wasmSimdSupported } from '../core/run';
import type { Rapier } from './rapier';
import { loadRapier } from './rapier';
import type { StartState } from './evaluate';
import { settleStart } from './evaluate';
import type { Task } from '../core/task';
import { FLOOR_SIT } from '../core/task';

/** A started engine: its build, its API and each task's settled start, which every evaluation of the task restores. */
export interface Engine {
  readonly build: EngineBuild;
  readonly rapier: Rapier;
  /** The task's settled start for a body of `strength` (1: full), settled the first time it is asked for and kept. */
  startFor(task: Task, strength?: number): StartState;
}

/** Tasks are told apart by their whole data: a task file may reuse a shipped task's name with other values. */
const taskKey = (task: Task) => JSON.stringify(task);

/**
 * Loads `build` (once per thread) and settles the paper's start. A build this runtime cannot run
 * is refused before anything is loaded; an engine that cannot start is an EngineStartError.
 */
export async function startEngine(build: EngineBuild, simd: boolean = wasmSimdSupported()): Promise<Engine> {
  checkEngineRuns(build, simd);
  let rapier: Rapier;
  try {
    rapier = await loadRapier(build);
  } catch (e) {
    throw new EngineStartError(`the physics engine ${build} could not start: ${errorMessage(e)}`);
  }
  const starts = new Map<string, StartState>();
  const startFor = (task: Task, strength = 1) => {
    const key = `${strength} ${taskKey(task)}`;
    let start = starts.get(key);
    if (!start) {
      start = settleStart(rapier, task, strength);
      starts.set(key, start);
    }
    return start;
  };
  // The paper's start is settled at once: an engine whose start cannot settle fails here, where the start is reported.
  startFor(FLOOR_SIT);
  return { build, rapier, startFor };
}
