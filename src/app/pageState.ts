/**
 * What the page is doing, for the reader (the status line) and for automation
 * (`document.body.dataset`). `state` keeps its coarse values (intro, running, paused, solved,
 * error) that tests and scripts wait on; `activity` says more, from the first frame on.
 */

/** The coarse state in `dataset.state`. */
export type PageState = 'intro' | 'running' | 'paused' | 'solved' | 'error';

/** What the page is doing right now (`dataset.activity`). */
export type Activity =
  | { readonly kind: 'loading' }
  | { readonly kind: 'intro' }
  | { readonly kind: 'simulating'; readonly generation: number; readonly done: number; readonly total: number; readonly unchanged: number }
  | { readonly kind: 'playing'; readonly generation: number; readonly speed: string }
  | { readonly kind: 'replay-simulating'; readonly what: string; readonly done: number; readonly total: number }
  /** `end`: how the replayed generation (or skeleton) ended, e.g. "3 of 10 standing at its end". */
  | { readonly kind: 'replaying'; readonly what: string; readonly end?: string }
  /**
   * Paused; `at`: on the result of a generation (its final poses on screen, nothing half-played)
   * or in the playback of one.
   */
  | { readonly kind: 'paused'; readonly at?: { readonly result: number } | { readonly playback: number } }
  | { readonly kind: 'limit' }
  | { readonly kind: 'solved' }
  | { readonly kind: 'error' };

/** The coarse state an activity belongs to. */
export function stateOf(activity: Activity, paused: boolean): PageState {
  switch (activity.kind) {
    case 'loading':
    case 'intro':
      return 'intro';
    case 'solved':
      return 'solved';
    case 'error':
      return 'error';
    case 'paused':
    case 'limit':
    case 'replay-simulating':
    case 'replaying':
      return 'paused';
    default:
      return paused ? 'paused' : 'running';
  }
}

/**
 * The sentence that says what is happening; `canResume` false (the run has ended: Resume is
 * disabled) leaves out what Resume would do.
 */
export function describeActivity(a: Activity, canResume = true): string {
  switch (a.kind) {
    case 'loading':
      return 'Starting the physics engine…';
    case 'intro':
      return 'Intro: every skeleton lies down, then sits up; evolution starts from the seated pose';
    case 'simulating': {
      const rest = a.unchanged > 0 ? ` (${a.unchanged} unchanged, not simulated again)` : '';
      return `Simulating generation ${a.generation}: ${a.done} of ${a.total} skeletons done${rest}…`;
    }
    case 'playing':
      return `Playing generation ${a.generation} back ${a.speed === '1' ? 'in real time' : a.speed === 'skip' ? '(skipping to its result)' : `at ${a.speed}×`}`;
    case 'replay-simulating':
      return `Simulating ${a.what} again for its replay: ${a.done} of ${a.total} done…`;
    case 'replaying':
      return canResume ? `Replaying ${a.what} (the run is paused: Resume goes on)` : `Replaying ${a.what}`;
    case 'paused':
      if (a.at && 'result' in a.at) return `Paused on the result of generation ${a.at.result}`;
      if (a.at) return `Paused in the playback of generation ${a.at.playback}`;
      return 'Paused';
    case 'limit':
      return 'Stopped at the generation limit';
    case 'solved':
      return 'All skeletons stand';
    case 'error':
      return 'Stopped by an error (see the message above)';
    default: {
      const never: never = a;
      return String(never);
    }
  }
}

/**
 * The facts after the activity: generations done, how many stand, the seed. `standing` says
 * how many stand in what the scene shows: the last generation's result, the pose drawn when paused
 * in a playback, or a replayed generation's end.
 */
export function describeProgress(generationsDone: number, maxGenerations: number, standing: string, seed: number): string {
  return `${generationsDone} of at most ${maxGenerations} generations done · ${standing} · seed ${seed}`;
}

/**
 * How many stand, said of what the scene shows: in a replay the replayed generation's end; paused
 * in a playback the pose drawn (all three boxes green: the rule Ψ = 0 of a generation's result);
 * otherwise the last generation shown.
 */
export function describeStanding(shown: Activity, standing: number, drawnStanding: number, population: number): string {
  if (shown.kind === 'replaying' && shown.end !== undefined) return shown.end;
  if (shown.kind === 'paused' && shown.at && 'playback' in shown.at) return `${drawnStanding}/${population} standing as drawn`;
  return `${standing}/${population} standing`;
}
