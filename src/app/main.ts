/**
 * The live demo: the paper's Fig. 4, alive. The evolution loop (src/core/run, the same code
 * `npm run evolve` runs) drives the physics worker pool; three.js draws the row of skeletons.
 * This file is the page: it lives as long as the page and wires the parts, each in its own
 * file: the run on screen (runSession.ts, a new one for every run), the frame loop
 * (frameLoop.ts), the view (view.ts), the controls (controls.ts), the status (statusLine.ts),
 * exports (exports.ts), saved runs (runFiles.ts), the autosave (autosaveStore.ts) and the
 * automation hooks (automation.ts).
 */
import type { EngineBuild, RunResult, RunSettings } from '../core/run';
import {
  SCALAR_ENGINE,
  burstForSettings,
  checkEngineRuns,
  engineForChoice,
  errorMessage,
  parseRunFile,
  sameSettings,
  wasmSimdSupported,
} from '../core/run';
import type { Task } from '../core/task';
import { taskByName } from '../core/task';
import { EvaluatorPool } from '../worker/pool';
import type { StartInfo } from '../worker/protocol';
import { StandupView, softwareRendering } from './view';
import { StandupUi } from './ui';
import type { PageSettings } from './pageSettings';
import { changedRunSettings, parsePageSettings, parseSpeed, readPanelRunSettings, settingsToQuery } from './pageSettings';
import { browserWorkerPort } from './browserWorker';
import { AutosaveStore } from './autosaveStore';
import { ExportPanel } from './exports';
import { readRunFile, saveRunFile } from './runFiles';
import { confirmNewRun } from './dialogs';
import { exposeForAutomation } from './automation';
import { bindControls } from './controls';
import { FrameLoop } from './frameLoop';
import { RunSession } from './runSession';
import { StatusLine } from './statusLine';

class StandupApp {
  private readonly ui = new StandupUi();
  private readonly view: StandupView;
  private settings: PageSettings;
  private readonly evaluator: EvaluatorPool;
  /** This browser has WebAssembly SIMD (the probe module validates; the `test-no-simd` hook says no). */
  private readonly simd: boolean;
  /** The engine build of new runs (the page's `engine` setting, resolved for this browser). */
  private readonly newRunEngine: EngineBuild;
  /** The settled start of the task on screen (null: not known yet, or another build's). */
  private start: { readonly task: Task; readonly strength: number; readonly info: StartInfo } | null = null;
  private readonly status = new StatusLine(this.ui, () => this.session);
  /** The run on screen; replaced, never reset, by a new run. */
  private session: RunSession;
  private autosaveFailed = false;
  /** The run autosaved after every generation (IndexedDB). */
  private readonly autosave = new AutosaveStore();
  /** Main-thread time (ms) of serialising the run for the last autosave. */
  private autosaveSerializeMs = 0;

  constructor() {
    const parsed = parsePageSettings((name) => new URLSearchParams(location.search).get(name));
    this.settings = parsed.settings;
    for (const e of parsed.errors) this.ui.showMessage(e);
    const antialias = this.settings.antialias;
    this.view = new StandupView(document.querySelector('#scene')!, antialias === 'auto' ? !softwareRendering() : antialias === 'on');
    this.simd = !parsed.testNoSimd && wasmSimdSupported();
    let engine: EngineBuild = SCALAR_ENGINE;
    try {
      engine = engineForChoice(this.settings.engine, this.simd);
    } catch (e) {
      this.ui.showMessage(`engine: ${errorMessage(e)}; using ${SCALAR_ENGINE}`);
    }
    this.newRunEngine = engine;
    this.evaluator = new EvaluatorPool(browserWorkerPort, {
      size: this.settings.workers,
      engine,
      simd: this.simd,
      burst: burstForSettings(this.settings.run),
      task: taskByName(this.settings.run.task),
      strength: this.settings.run.strength,
      propagation: this.settings.run.propagation,
      simulatedEngineFailures: parsed.testEngineFailures,
    });
    this.evaluator.onWorkerLost = (reason, jobRunAgain) =>
      this.ui.showMessage(`${reason}; a new worker was started${jobRunAgain ? ' and its skeleton is simulated again' : ''}.`, 'error');
    // Idle until the autosave has been read (restart): the controls and the frames have a run to act on.
    this.session = this.newSession();
    this.ui.fillRunForm(this.settings.run);
    this.ui.speed.value = this.settings.speed;
    this.ui.skipStill.checked = this.settings.skipStill;
    bindControls(this.ui, this.view, {
      applyRunSettings: () => void this.applyRunSettings(),
      setSpeed: (raw) => this.setSpeed(raw),
      setSkipStill: (on) => {
        // A view setting: applies from the next frame on; the run and its autosave go on.
        this.settings = { ...this.settings, skipStill: on };
        this.writeUrl();
      },
      togglePause: () => this.session.togglePause(),
      step: () => this.session.step(),
      reset: () => {
        void this.autosave.clear();
        this.restart();
      },
      save: () => {
        const result = this.session.result();
        if (result) saveRunFile(result);
        else this.ui.showMessage('Save: no generation has finished yet.');
      },
      load: (file) => void this.loadRun(file),
      replayGeneration: (g) => void this.session.replay(g),
      pick: (index) => this.session.setPicked(index),
      replayPicked: () => this.session.replayPicked(),
      stopReplay: () => this.session.stopReplay(),
    });
    new ExportPanel({
      evaluator: this.evaluator,
      start: () => this.start?.info ?? null,
      target: () => this.session.exportTarget(),
      showError: (text) => this.ui.showMessage(text, 'error'),
    });
    exposeForAutomation({
      evaluator: this.evaluator,
      view: this.view,
      autosave: this.autosave,
      records: () => this.session.records,
      populationSize: () => this.settings.run.populationSize,
      autosaveSerializeMs: () => this.autosaveSerializeMs,
      pick: (index) => this.session.setPicked(index),
      lastReplay: () => this.session.replays.last,
      activityLog: () => this.status.log,
      playbackGeneration: () => this.session.playbackGeneration,
      simulatedGeneration: () => this.session.simulatedGenerations,
      recordings: () => ({ generations: this.session.recordings.generations, bytes: this.session.recordings.bytes }),
      forgetRecordings: () => this.session.recordings.clear(),
    });
    // A short screen (a laptop): the export and gene sections start closed, so that the chart
    // and Table 2 are in view beside the scene; on a phone (the panel under the scene) they would
    // push the chart more than a scroll down.
    if (window.innerHeight < 820 || window.innerWidth < 760) {
      for (const id of ['#skeleton-section', '#genes-section']) (document.querySelector(id) as HTMLDetailsElement).open = false;
    }
    this.status.set({ kind: 'loading' });
    new FrameLoop(this.view, () => this.session).start();
    this.autosave.onError = (message) => {
      if (!this.autosaveFailed) this.ui.showMessage(`Autosave failed (${message}); save the run by hand.`);
      this.autosaveFailed = true;
    };
    void this.autosaved().then((saved) => this.restart(saved));
  }

  private newSession(): RunSession {
    return new RunSession({
      ui: this.ui,
      view: this.view,
      evaluator: this.evaluator,
      autosave: this.autosave,
      status: this.status,
      settings: () => this.settings,
      startInfo: async (task, strength) => {
        // Each task and strength settles its own start; a run shows one at a time.
        if (this.start?.task !== task || this.start.strength !== strength) {
          this.start = { task, strength, info: await this.evaluator.startInfo(task, strength) };
        }
        return this.start.info;
      },
      autosaved: (ms) => (this.autosaveSerializeMs = ms),
    });
  }

  /** Drops the run on screen and starts a new one with the current settings (continuing `resume`). */
  private restart(resume?: RunResult): void {
    this.session.dispose();
    // A saved run continues on the build that made it; a new run takes the page's.
    const engine = resume?.engine ?? this.newRunEngine;
    if (engine !== this.evaluator.engine) {
      this.evaluator.useEngine(engine);
      // Each build settles its own seated start.
      this.start = null;
    }
    document.body.dataset.engine = engine;
    this.session = this.newSession();
    void this.session.run(resume);
  }

  /** The autosaved run, if it is a valid run with the settings this page was opened with. */
  private async autosaved(): Promise<RunResult | undefined> {
    let text: string | null = null;
    try {
      text = await this.autosave.load();
    } catch (e) {
      this.ui.showMessage(`The autosaved run could not be read: ${errorMessage(e)}`);
      return undefined;
    }
    if (!text) return undefined;
    try {
      const saved = parseRunFile(text);
      if (!sameSettings(saved.settings, this.settings.run)) return undefined;
      // A forced build is asked for a run on it; `auto` goes on with the run in progress, on its
      // own build (an earlier version's autosave is the scalar build's).
      if (this.settings.engine !== 'auto' && saved.engine !== this.newRunEngine) return undefined;
      checkEngineRuns(saved.engine, this.simd);
      this.ui.showMessage(`Resumed the autosaved run at generation ${saved.history.length} (Reset starts afresh).`);
      return saved;
    } catch (e) {
      this.ui.showMessage(`The autosaved run was not resumed: ${errorMessage(e)}`);
      return undefined;
    }
  }

  private async loadRun(file: File): Promise<void> {
    let saved: RunResult;
    try {
      saved = await readRunFile(file);
      // Said before anything is simulated: a SIMD run cannot replay on a browser without SIMD.
      checkEngineRuns(saved.engine, this.simd);
    } catch (e) {
      // The current run goes on untouched.
      this.ui.showMessage(`${file.name} was not loaded: ${errorMessage(e)}`, 'error');
      return;
    }
    this.ui.clearMessages();
    this.setRunSettings(saved.settings);
    const generations = saved.history.length;
    // A solved run has nothing to continue: it is shown as it ended.
    this.ui.showMessage(
      saved.solved
        ? `Loaded ${file.name}: all ${saved.settings.populationSize} stand after ${generations} generation${generations === 1 ? '' : 's'} (solved).`
        : `Loaded ${file.name}: generation ${generations}, continuing.`,
    );
    this.restart(saved);
  }

  private setRunSettings(run: RunSettings): void {
    this.settings = { ...this.settings, run };
    this.writeUrl();
    this.ui.fillRunForm(run);
  }

  private writeUrl(): void {
    history.replaceState(null, '', `${location.pathname}${settingsToQuery(this.settings)}`);
  }

  /**
   * The panel's run settings: bad values are marked and refused (what was typed stays, the run
   * goes on); a valid change asks before the current run and its autosave are dropped.
   */
  private async applyRunSettings(): Promise<void> {
    const reading = readPanelRunSettings((name) => this.ui.formValue(name), this.settings.run);
    if (reading.problems) {
      this.ui.showProblems(reading.problems);
      return;
    }
    this.ui.showProblems([]);
    const changed = changedRunSettings(this.settings.run, reading.run);
    if (!changed.length) {
      this.ui.fillRunForm(this.settings.run);
      this.ui.showMessage('The run settings are those of the current run: nothing to change.');
      return;
    }
    const generations = this.session.records.length;
    const confirmed = await confirmNewRun(
      `Changing ${changed.join(', ')} starts a new run from generation 1. The current run` +
        `${generations ? ` (${generations} generation${generations === 1 ? '' : 's'} so far)` : ''} and its autosave are dropped; save it first if you want to keep it.`,
    );
    if (!confirmed) return;
    this.ui.clearMessages();
    this.setRunSettings(reading.run);
    void this.autosave.clear();
    this.restart();
  }

  /** Playback speed applies at once: the run, its autosave and its generation go on. */
  private setSpeed(raw: string): void {
    const speed = parseSpeed(raw);
    if (!speed) return;
    this.settings = { ...this.settings, speed };
    this.writeUrl();
    this.session.speedChanged(speed);
    // Skip what is playing now, too.
    if (speed === 'skip') this.session.skipPlaying();
  }
}

new StandupApp();
