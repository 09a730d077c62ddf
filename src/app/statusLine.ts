/**
 * The status line and `document.body.dataset`: what the page is doing (pageState.ts words it)
 * and the run's facts after it. Lives as long as the page; the facts come from the run shown.
 */
import type { RunSettings } from '../core/run';
import type { Activity } from './pageState';
import { describeActivity, describeProgress, describeStanding, stateOf } from './pageState';
import type { StandupUi } from './ui';

/** What the status says of the run on the page. */
export interface RunFacts {
  readonly paused: boolean;
  /** The run ended (all stand, the generation limit, or an error). */
  readonly finished: boolean;
  /** Generations shown so far. */
  readonly generation: number;
  /** Skeletons standing in the last generation shown. */
  readonly standing: number;
  /** Skeletons drawn standing now (all three boxes green), whatever is drawn. */
  readonly drawnStanding: number;
  /**
   * Where the run is paused: on the result of its last generation shown (its final poses on
   * screen, as after a step), in the playback of a generation (its number), or null (not paused,
   * or neither).
   */
  readonly pausedAt: { readonly result: number } | { readonly playback: number } | null;
  readonly settings: RunSettings;
}

/** Activities of a replay: they take the status over from the run's own. */
function isReplay(activity: Activity): boolean {
  return activity.kind === 'replaying' || activity.kind === 'replay-simulating';
}

export class StatusLine {
  private current: Activity = { kind: 'loading' };
  /** What the run itself does (the activity before a replay took over the status). */
  private ofRun: Activity = { kind: 'loading' };
  /** The kinds of activity so far, in order (for automation: a short one may pass between two polls). */
  readonly log: Activity['kind'][] = [];

  constructor(
    private readonly ui: StandupUi,
    private readonly facts: () => RunFacts,
  ) {}

  get activity(): Activity {
    return this.current;
  }

  get runActivity(): Activity {
    return this.ofRun;
  }

  /** Says what the page is doing: the status line and `document.body.dataset`. */
  set(activity: Activity): void {
    this.current = activity;
    if (this.log.at(-1) !== activity.kind && this.log.length < 1000) this.log.push(activity.kind);
    if (!isReplay(activity)) this.ofRun = activity;
    const facts = this.facts();
    const run = facts.settings;
    const state = stateOf(activity, facts.paused);
    const shown: Activity =
      state === 'paused' && !isReplay(activity) && activity.kind !== 'limit'
        ? { kind: 'paused', at: facts.pausedAt ?? undefined }
        : activity;
    const body = document.body.dataset;
    body.state = state;
    // What the scene does: a playback held by Pause is paused, whatever the run's activity was.
    body.activity = shown.kind;
    body.generation = String(facts.generation);
    body.standing = String(facts.standing);
    const over = state === 'solved' || state === 'error' || (state === 'paused' && facts.finished);
    this.ui.pauseButton.disabled = over;
    this.ui.stepButton.disabled = over;
    const standing = describeStanding(shown, facts.standing, facts.drawnStanding, run.populationSize);
    const text = `${describeActivity(shown, !over)} · ${describeProgress(facts.generation, run.maxGenerations, standing, run.seed)}`;
    if (this.ui.status.textContent !== text) this.ui.status.textContent = text;
  }

  /**
   * Says what the run does, unless a replay has the status: then the replay goes on saying what
   * it does, and the run's activity is said when it ends (a run that ends meanwhile does not cut
   * its replay's status short).
   */
  setRun(activity: Activity): void {
    if (isReplay(this.current)) this.ofRun = activity;
    else this.set(activity);
  }

  /** Says the current activity again (after a pause, a resume or a new generation shown). */
  refresh(): void {
    this.set(this.current);
  }
}
