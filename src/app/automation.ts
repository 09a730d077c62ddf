/**
 * `window.standup`: the page's state for automation (the browser tests, `npm run bench:page`).
 * Read-only views and test hooks; the page works the same without them.
 */
import type { GenerationRecord } from '../core/search';
import type { EvaluatorPool } from '../worker/pool';
import type { AutosaveStore } from './autosaveStore';
import type { ReplayInfo } from './replay';
import type { StandupView } from './view';

/** What the hooks read from the page. */
export interface AutomationSource {
  readonly evaluator: EvaluatorPool;
  readonly view: StandupView;
  readonly autosave: AutosaveStore;
  readonly records: () => readonly GenerationRecord[];
  readonly populationSize: () => number;
  readonly autosaveSerializeMs: () => number;
  readonly pick: (index: number | null) => void;
  readonly lastReplay: () => ReplayInfo | null;
  readonly activityLog: () => readonly string[];
  /** The generation being played back, held or not, or null. */
  readonly playbackGeneration: () => number | null;
  /** Generations simulated so far (one may be waiting to be played). */
  readonly simulatedGeneration: () => number;
  /** The recordings kept for replays: the generations and their bytes; and a hook that drops them (the next replay is simulated again). */
  readonly recordings: () => { readonly generations: readonly number[]; readonly bytes: number };
  readonly forgetRecordings: () => void;
}

export function exposeForAutomation(source: AutomationSource): void {
  const { evaluator, view, autosave } = source;
  (window as unknown as { standup: unknown }).standup = {
    rows: () =>
      source.records().map((r) => ({
        generation: r.generation,
        best: r.best,
        worst: r.worst,
        replaced: r.replaced,
        passed: r.passed,
        standing: r.standing,
        fitness: r.fitness,
      })),
    balloons: () => ({ best: view.balloonPosition('best')?.toArray() ?? null, worst: view.balloonPosition('worst')?.toArray() ?? null }),
    /** The skeletons (1-based) the balloons are set over, null for none (hidden ones included). */
    balloonSkeletons: () => {
      const { best, worst } = view.balloonSkeletons();
      return { best: best < 0 ? null : best + 1, worst: worst < 0 ? null : worst + 1 };
    },
    playbackGeneration: () => source.playbackGeneration(),
    simulatedGeneration: () => source.simulatedGeneration(),
    recordings: () => source.recordings(),
    forgetRecordings: () => source.forgetRecordings(),
    heads: () => view.heads.map((h) => h.toArray()),
    killWorker: () => evaluator.kill(),
    crashWorker: () => evaluator.crash(),
    workerRestarts: () => evaluator.restarts,
    workers: () => evaluator.size,
    autosave: async () => {
      await autosave.flushed();
      return { ...autosave.stats, serializeMs: source.autosaveSerializeMs() };
    },
    pick: (index: number | null) => source.pick(index),
    lastReplay: () => source.lastReplay(),
    activityLog: () => source.activityLog(),
    shown: () => Array.from({ length: source.populationSize() }, (_, i) => view.isShown(i)),
    boxesDrawn: () => Array.from({ length: source.populationSize() }, (_, i) => view.boxesDrawn(i)),
    seats: () => view.seats(),
    /** How many of the task's seats (the props the bodies sit on) are drawn: one per skeleton, or none. */
    seatProps: () => view.seatPropsDrawn(),
    engineHeapBytes: () => evaluator.engineHeapBytes(),
    /** Where (client px) skeleton `index`'s second trunk body hangs from the first, as last drawn. */
    spineOnScreen: (index: number) => view.bodyOnScreen(index, 1),
    /** The skeleton (0-based) a click at client (x, y) would pick, or null: the canvas's own raycast. */
    skeletonAt: (x: number, y: number) => view.pick(x, y),
    renderInfo: () => ({
      calls: view.renderer.info.render.calls,
      triangles: view.renderer.info.render.triangles,
      skeletonsPerDetailLevel: view.drawnPerLevel(),
      antialias: view.renderer.getContextAttributes()?.antialias ?? false,
      /** Frames drawn since the page opened (the view draws only when something in the picture changed). */
      framesDrawn: view.renderer.info.render.frame,
    }),
    /** Draws every frame, changed or not (for `npm run bench:page`: the frames of a paused playback). */
    drawEveryFrame: (on: boolean) => view.setDrawEveryFrame(on),
    camera: () => ({ position: view.camera.position.toArray(), target: view.controls.target.toArray(), fov: view.camera.fov }),
    cameraSettled: () => view.cameraSettled,
    seatAndTopInView: () => view.seatAndTopInView(),
    rowExtentsInView: () => view.rowExtentsInView(),
    heightsInView: () => view.heightsInView(),
    standingHeightsInView: () => view.standingHeightsInView(),
    /** How many skeletons are drawn standing (all three of their boxes green). */
    drawnStanding: () => view.drawnStanding(),
  };
}
