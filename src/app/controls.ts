/**
 * The page's controls: the toolbar (pause, step, reset, speed, save, load), the run settings
 * form, Table 2's rows (a click or Enter replays a generation), the skeleton picker and the
 * canvas (a click picks a skeleton), the camera buttons and the help. Each calls the page's
 * action; the run the action applies to is the page's business.
 */
import { bindHelp } from './dialogs';
import { bindFileButton } from './runFiles';
import type { StandupUi } from './ui';
import type { StandupView } from './view';

/** What the controls ask the page to do. */
export interface ControlActions {
  /** The run settings form was submitted. */
  readonly applyRunSettings: () => void;
  readonly setSpeed: (raw: string) => void;
  /** "Skip the still part" was ticked (true) or cleared. */
  readonly setSkipStill: (on: boolean) => void;
  readonly togglePause: () => void;
  readonly step: () => void;
  readonly reset: () => void;
  readonly save: () => void;
  readonly load: (file: File) => void;
  /** Replays generation g (1-based), every skeleton. */
  readonly replayGeneration: (g: number) => void;
  /** Picks skeleton `index` (0-based) for replay and export; null: the best. */
  readonly pick: (index: number | null) => void;
  readonly replayPicked: () => void;
  /** The scene's "Stop the replay" button. */
  readonly stopReplay: () => void;
}

/** A click that moves less than this (px) between press and release picks; more is an orbit drag. */
const CLICK_SLOP_PX = 5;

export function bindControls(ui: StandupUi, view: StandupView, actions: ControlActions): void {
  ui.form.addEventListener('submit', (event) => {
    event.preventDefault();
    actions.applyRunSettings();
  });
  ui.speed.addEventListener('change', () => actions.setSpeed(ui.speed.value));
  ui.skipStill.addEventListener('change', () => actions.setSkipStill(ui.skipStill.checked));
  document.querySelector('#stop-replay')!.addEventListener('click', () => actions.stopReplay());
  ui.pauseButton.addEventListener('click', () => actions.togglePause());
  ui.stepButton.addEventListener('click', () => actions.step());
  ui.resetButton.addEventListener('click', () => actions.reset());
  document.querySelector('#save-run')!.addEventListener('click', () => actions.save());
  bindFileButton(document.querySelector('#load-run-button')!, document.querySelector('#load-run')!, (file) => actions.load(file));
  bindTable2(ui, actions);
  ui.picker.addEventListener('change', () => actions.pick(ui.picker.value === '' ? null : Number(ui.picker.value) - 1));
  bindCanvasPick(view, actions);
  document.querySelector('#replay-skeleton')!.addEventListener('click', () => actions.replayPicked());
  bindCamera(view);
  bindHelp();
}

/** Table 2: a click on a row, or Enter or Space on it, replays its generation. */
function bindTable2(ui: StandupUi, actions: ControlActions): void {
  const rowGeneration = (target: EventTarget | null) => Number((target as HTMLElement).closest('tr')?.dataset.generation ?? NaN);
  ui.tbody.addEventListener('click', (e) => {
    const g = rowGeneration(e.target);
    if (g) actions.replayGeneration(g);
  });
  ui.tbody.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter' && e.key !== ' ') return;
    const g = rowGeneration(e.target);
    if (!g) return;
    e.preventDefault();
    actions.replayGeneration(g);
  });
}

/** A click, not an orbit drag, on a skeleton picks it. */
function bindCanvasPick(view: StandupView, actions: ControlActions): void {
  const canvas = view.renderer.domElement;
  let down: { x: number; y: number } | null = null;
  canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
  canvas.addEventListener('pointerup', (e) => {
    if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < CLICK_SLOP_PX) {
      const index = view.pick(e.clientX, e.clientY);
      if (index !== null) actions.pick(index);
    }
    down = null;
  });
}

/** Frame all, follow the best (a toggle), reset the view. */
function bindCamera(view: StandupView): void {
  const follow = document.querySelector('#camera-follow') as HTMLButtonElement;
  const setFollow = (on: boolean) => {
    view.setFollowing(on);
    follow.setAttribute('aria-pressed', String(on));
  };
  document.querySelector('#camera-frame')!.addEventListener('click', () => {
    setFollow(false);
    view.frameAll();
  });
  follow.addEventListener('click', () => setFollow(!view.isFollowing));
  document.querySelector('#camera-reset')!.addEventListener('click', () => {
    setFollow(false);
    view.resetView();
  });
}
