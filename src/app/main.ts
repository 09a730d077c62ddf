/**
 * The live demo: the paper's Fig. 4, alive. The evolution loop (src/core/run.ts, the same code
 * `npm run evolve` runs) drives a physics worker; three.js draws the row of skeletons.
 */
import type { EvaluationOutcome, EvaluationRequest, Evaluator, GenerationEvent } from '../core/run';
import { burstForSettings, runEvolution } from '../core/run';
import type { GenerationRecord } from '../core/evolution';
import type { BodyPose } from '../core/skeleton';
import { BODY_BONES } from '../core/skeleton';
import { INTRO_SECONDS, introPose } from '../core/intro';
import type { PackedFrames } from '../core/frames';
import { decodeFrames, interpolateFrame, motionFromStart } from '../core/frames';
import { PHYSICS } from '../core/physicsModel';
import { StandupView } from './view';
import { StandupUi } from './ui';
import type { PageSettings } from './pageSettings';
import { parsePageSettings, settingsToQuery } from './pageSettings';
import { EvaluatorPool } from '../worker/pool';
import type { StartInfo } from '../worker/protocol';
import { browserWorkerPort } from './browserWorker';
import type { Genome } from '../core/genome';
import { writeBvh } from '../core/bvh';
import { writeGlb } from '../export/glb';
import type { RunResult } from '../core/run';
import { parseRunFile } from '../core/runFile';
import { errorMessage } from '../core/errors';
import { sameSettings } from '../core/settings';
import { AutosaveStore } from './autosaveStore';


type PageState = 'intro' | 'running' | 'paused' | 'solved' | 'error';

/** Physics steps per recorded frame: 30 frames per simulated second, interpolated when drawn. */
const FRAME_STRIDE = 2;
const FRAME_SECONDS = FRAME_STRIDE * PHYSICS.dt;

interface Playback {
  /** Simulated seconds shown so far. */
  time: number;
  readonly duration: number;
  readonly done: () => void;
}

class StandupApp {
  private readonly ui = new StandupUi();
  private readonly view = new StandupView(document.querySelector('#scene')!);
  private settings: PageSettings;
  private readonly evaluator: EvaluatorPool;
  private start: StartInfo | null = null;
  private runId = 0;
  private state: PageState = 'intro';
  private paused = false;
  private stepping = false;
  private resumeWaiters: (() => void)[] = [];
  private playback: Playback | null = null;
  private intro: { time: number; done: () => void } | null = null;
  private generation = 0;
  private records: GenerationRecord[] = [];
  private lastFrameTime = performance.now();
  /** The run ended (all stand, the generation limit, or an error). */
  private finished = false;
  /** Final body transforms of every skeleton's last evaluation (drawn after playback). */
  private finals: (readonly BodyPose[] | null)[] = [];
  /** The genomes of the last generation, by skeleton index (what an export re-simulates). */
  private genomes: readonly Genome[] = [];
  /** Skeleton picked for export (0-based), or null for the best. */
  private picked: number | null = null;
  /** The run so far, as a saved run. */
  private current: (() => RunResult) | null = null;
  private autosaveFailed = false;
  /** The run autosaved after every generation (IndexedDB). */
  private readonly autosave = new AutosaveStore();
  /** Main-thread time (ms) of serialising the run for the last autosave. */
  private autosaveSerializeMs = 0;
  /** A replay of an earlier generation: its own motions and clock (the run stays paused). */
  private replaying: { motions: Map<number, PackedFrames>; time: number; duration: number } | null = null;
  /** The last replay: which generation and skeleton, and the Ψ each re-simulation gave (automation). */
  private lastReplay: { generation: number; skeleton: number | null; fitness: Record<number, number> } | null = null;

  constructor() {
    const parsed = parsePageSettings((name) => new URLSearchParams(location.search).get(name));
    this.settings = parsed.settings;
    for (const e of parsed.errors) this.ui.showMessage(e);
    const badFromUrl = parsed.errors.map((e) => e.split(':')[0]!);
    this.evaluator = new EvaluatorPool(browserWorkerPort, {
      size: this.settings.workers,
      burst: burstForSettings(this.settings.run),
      propagation: this.settings.run.propagation,
      simulatedEngineFailures: parsed.testEngineFailures,
    });
    this.evaluator.onWorkerLost = (reason, jobRunAgain) =>
      this.ui.showMessage(`${reason}; a new worker was started${jobRunAgain ? ' and its skeleton is simulated again' : ''}.`, 'error');
    this.ui.fillForm(this.settings);
    this.ui.markInvalid(badFromUrl);
    this.bindControls();
    this.exposeForAutomation();
    requestAnimationFrame((t) => this.frame(t));
    this.autosave.onError = (message) => {
      if (!this.autosaveFailed) this.ui.showMessage(`Autosave failed (${message}); save the run by hand.`);
      this.autosaveFailed = true;
    };
    void this.autosaved().then((saved) => this.restart(saved));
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
      this.ui.showMessage(`Resumed the autosaved run at generation ${saved.history.length} (Reset starts afresh).`);
      return saved;
    } catch (e) {
      this.ui.showMessage(`The autosaved run was not resumed: ${errorMessage(e)}`);
      return undefined;
    }
  }

  private clearAutosave(): void {
    void this.autosave.clear();
  }

  private saveRun(): void {
    if (!this.current) {
      this.ui.showMessage('Save: no generation has finished yet.');
      return;
    }
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([JSON.stringify(this.current())], { type: 'application/json' }));
    a.download = `standup-seed${this.settings.run.seed}-g${this.generation}.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
  }

  private async loadRun(file: File): Promise<void> {
    let saved: RunResult;
    try {
      saved = parseRunFile(await file.text());
    } catch (e) {
      // The current run goes on untouched.
      this.ui.showMessage(`${file.name} was not loaded: ${errorMessage(e)}`, 'error');
      return;
    }
    this.ui.clearMessages();
    this.settings = { ...this.settings, run: saved.settings };
    history.replaceState(null, '', `${location.pathname}${settingsToQuery(this.settings)}`);
    this.ui.fillForm(this.settings);
    this.ui.showMessage(`Loaded ${file.name}: generation ${saved.history.length}, continuing.`);
    void this.restart(saved);
  }

  private setState(state: PageState): void {
    this.state = state;
    document.body.dataset.state = state;
    const over = state === 'solved' || state === 'error' || (state === 'paused' && this.finished);
    this.ui.pauseButton.disabled = over;
    this.ui.stepButton.disabled = over;
    this.updateStatus();
  }

  private updateStatus(): void {
    const n = this.settings.run.populationSize;
    const last = this.records[this.records.length - 1];
    const standing = last?.standing ?? 0;
    document.body.dataset.generation = String(this.generation);
    document.body.dataset.standing = String(standing);
    const words: Record<PageState, string> = {
      intro: 'lying down, sitting up…',
      running: this.playback ? `showing generation ${this.generation + 1}` : `simulating generation ${this.generation + 1}…`,
      paused: 'paused',
      solved: 'all skeletons stand',
      error: 'stopped by an error',
    };
    this.ui.status.textContent = `Generation ${this.generation} done · ${standing}/${n} standing · seed ${this.settings.run.seed} · ${words[this.state]}`;
  }

  private bindControls(): void {
    this.ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      const url = new URLSearchParams(location.search);
      const parsed = parsePageSettings((name) => this.ui.formValue(name) ?? url.get(name));
      this.ui.clearMessages();
      for (const e of parsed.errors) this.ui.showMessage(e);
      const bad = parsed.errors.map((e) => e.split(':')[0]!);
      this.settings = parsed.settings;
      history.replaceState(null, '', `${location.pathname}${settingsToQuery(this.settings)}`);
      this.ui.fillForm(this.settings);
      this.ui.markInvalid(bad);
      this.clearAutosave();
      void this.restart();
    });
    this.ui.pauseButton.addEventListener('click', () => (this.paused ? this.resume() : this.pause()));
    this.ui.stepButton.addEventListener('click', () => {
      this.stepping = true;
      this.resume();
    });
    this.ui.resetButton.addEventListener('click', () => {
      this.clearAutosave();
      void this.restart();
    });
    document.querySelector('#save-run')!.addEventListener('click', () => this.saveRun());
    document.querySelector('#table2 tbody')!.addEventListener('click', (e) => {
      const row = (e.target as HTMLElement).closest('tr');
      if (row?.dataset.generation) void this.replay(Number(row.dataset.generation));
    });
    const loader = document.querySelector('#load-run') as HTMLInputElement;
    loader.addEventListener('change', () => {
      const file = loader.files?.[0];
      loader.value = '';
      if (file) void this.loadRun(file);
    });
    const canvas = this.view.renderer.domElement;
    let down: { x: number; y: number } | null = null;
    canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
    canvas.addEventListener('pointerup', (e) => {
      // A click, not an orbit drag, picks the skeleton to export.
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 5) {
        const index = this.view.pick(e.clientX, e.clientY);
        if (index !== null) this.setPicked(index);
      }
      down = null;
    });
    document.querySelector('#replay-skeleton')!.addEventListener('click', () => this.replayPicked());
    document.querySelector('#download-bvh')!.addEventListener('click', () => void this.download('bvh'));
    document.querySelector('#download-glb')!.addEventListener('click', () => void this.download('glb'));
  }

  /**
   * Replays generation g exactly: the genomes of that generation (every skeleton's, or only
   * skeleton `only`, 0-based, shown alone) are simulated again, an evaluation being
   * deterministic, and played back; the run pauses meanwhile.
   */
  private async replay(g: number, only: number | null = null): Promise<void> {
    const result = this.current?.();
    const genomes = result?.genomes[g - 1];
    if (!genomes || (only !== null && !genomes[only])) return;
    this.pause();
    const runId = this.runId;
    const what = only === null ? `generation ${g}` : `skeleton ${only + 1} of generation ${g}`;
    this.ui.status.textContent = `Simulating ${what} again for its replay…`;
    const motions = new Map<number, PackedFrames>();
    const fitness: Record<number, number> = {};
    for (const i of only === null ? genomes.map((_, k) => k) : [only]) {
      const { outcome, motion } = await this.evaluator.record(genomes[i]!, FRAME_STRIDE);
      if (runId !== this.runId) return;
      motions.set(i, motion);
      fitness[i + 1] = outcome.fitness;
    }
    let frames = 0;
    for (const m of motions.values()) frames = Math.max(frames, m.frameCount);
    this.view.setSolo(only);
    this.replaying = { motions, time: 0, duration: frames * FRAME_SECONDS };
    this.lastReplay = { generation: g, skeleton: only, fitness };
    document.body.dataset.replay = only === null ? String(g) : `${g}:${only + 1}`;
    this.ui.status.textContent = `Replaying ${what}${only === null ? '' : ' alone'} (paused run: Resume to go on)`;
  }

  /** Replays the picked skeleton (else the best) of the generation last replayed, else the latest. */
  private replayPicked(): void {
    const g = this.lastReplay?.generation ?? this.records.length;
    const record = this.records[g - 1];
    if (!record) {
      this.ui.showMessage('Replay: no generation has finished yet.');
      return;
    }
    void this.replay(g, this.picked ?? record.best - 1);
  }

  /** Ends a replay: every skeleton shown again at its pose in the run. */
  private endReplay(): void {
    this.replaying = null;
    this.view.setSolo(null);
    delete document.body.dataset.replay;
  }

  private setPicked(index: number | null): void {
    this.picked = index;
    this.view.setHighlight(index);
    document.querySelector('#export-target')!.textContent =
      index === null ? 'Skeleton: the best (click a skeleton to pick another)' : `Skeleton ${index + 1} (picked; click another to change)`;
  }

  /** Re-simulates the chosen skeleton with frames and downloads its motion. */
  private async download(format: 'bvh' | 'glb'): Promise<void> {
    const last = this.records[this.records.length - 1];
    if (!last) {
      this.ui.showMessage('Export: no generation has finished yet.');
      return;
    }
    const index = this.picked ?? last.best - 1;
    const genome = this.genomes[index];
    if (!genome) return;
    const fps = (document.querySelector('#export-fps') as HTMLSelectElement).value === '60' ? 60 : 30;
    const withIntro = (document.querySelector('#export-intro') as HTMLInputElement).checked;
    try {
      const { motion } = await this.evaluator.record(genome, fps === 60 ? 1 : 2);
      const start = new Map(BODY_BONES.map((name, k) => [name, this.start!.startBodies[k]!]));
      const m = motionFromStart(fps === 60 ? PHYSICS.dt : 2 * PHYSICS.dt, start, decodeFrames(motion), withIntro);
      const name = `standup-seed${this.settings.run.seed}-g${last.generation}-skeleton${index + 1}`;
      const blob =
        format === 'bvh' ? new Blob([writeBvh(m)], { type: 'text/plain' }) : new Blob([await writeGlb(m)], { type: 'model/gltf-binary' });
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = `${name}.${format}`;
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
    } catch (e) {
      this.ui.showMessage(`Export failed: ${errorMessage(e)}`, 'error');
    }
  }

  private pause(): void {
    if (this.state === 'solved' || this.state === 'error') return;
    this.paused = true;
    this.ui.pauseButton.textContent = 'Resume';
    if (this.state === 'running') this.setState('paused');
  }

  private resume(): void {
    this.paused = false;
    this.ui.pauseButton.textContent = 'Pause';
    if (this.state === 'paused') this.setState('running');
    const waiters = this.resumeWaiters;
    this.resumeWaiters = [];
    for (const w of waiters) w();
  }

  private whenRunning(): Promise<void> {
    return this.paused ? new Promise((resolve) => this.resumeWaiters.push(resolve)) : Promise.resolve();
  }

  private async restart(resume?: RunResult): Promise<void> {
    const runId = ++this.runId;
    this.evaluator.invalidate();
    this.evaluator.burst = burstForSettings(this.settings.run);
    this.evaluator.propagation = this.settings.run.propagation;
    this.evaluator.frameStride = this.settings.speed === 'skip' ? 0 : FRAME_STRIDE;
    this.evaluator.motions.clear();
    this.playback?.done();
    this.playback = null;
    this.intro?.done();
    this.intro = null;
    this.generation = 0;
    this.records = [];
    this.genomes = [];
    this.current = null;
    this.endReplay();
    this.lastReplay = null;
    this.setPicked(null);
    this.paused = false;
    this.stepping = false;
    this.ui.pauseButton.textContent = 'Pause';
    this.ui.reset(this.settings.run.populationSize);
    this.view.setBalloons(-1, -1);
    this.finished = false;
    this.setState('intro');
    try {
      this.start ??= await this.evaluator.start();
      if (runId !== this.runId) return;
      const n = this.settings.run.populationSize;
      this.finals = new Array(n).fill(this.start.startBodies);
      this.view.setPopulation(n, this.start.boxes);
      if (resume) {
        // Continue a saved run: its Table 2, its last poses, then the next generation.
        for (const record of resume.history) {
          this.records.push(record);
          this.ui.addGeneration(record);
        }
        this.generation = resume.history.length;
        this.genomes = resume.genomes[resume.genomes.length - 1]!;
        this.current = () => resume;
        const last = resume.history[resume.history.length - 1]!;
        this.view.setBalloons(last.best - 1, last.worst - 1);
        resume.checkpoint.outcomes.forEach((o, i) => {
          this.finals[i] = o.bodies;
          this.view.setPose(i, o.bodies);
        });
      } else {
        if (this.settings.speed !== 'skip') await new Promise<void>((done) => (this.intro = { time: 0, done }));
        this.intro = null;
        if (runId !== this.runId) return;
        for (let i = 0; i < n; i++) this.view.setPose(i, this.start.startBodies);
      }
      this.setState('running');
      const result = await runEvolution(this.settings.run, this.pacedEvaluator(runId), {
        resume,
        shouldStop: () => runId !== this.runId,
        onGeneration: (event) => this.onGeneration(event, runId),
      });
      if (runId !== this.runId) return;
      this.finished = true;
      if (result.solved) {
        this.ui.banner.hidden = false;
        this.ui.banner.textContent = `All ${n} skeletons stand after ${result.generations} generations!`;
        this.setState('solved');
      } else {
        this.ui.showMessage(`Generation limit reached: ${this.records.at(-1)?.standing ?? 0}/${n} standing.`);
        this.paused = true;
        this.setState('paused');
      }
    } catch (e) {
      if (runId !== this.runId) return;
      this.finished = true;
      this.ui.showMessage(`The run stopped: ${errorMessage(e)}`, 'error');
      this.setState('error');
    }
  }

  /** Wraps the worker: waits while paused, then plays the generation back before scoring it. */
  private pacedEvaluator(runId: number): Evaluator {
    return {
      evaluate: async (requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> => {
        await this.whenRunning();
        this.updateStatus();
        const outcomes = await this.evaluator.evaluate(requests);
        if (runId !== this.runId) return outcomes;
        requests.forEach((r, k) => (this.finals[r.index] = outcomes[k]!.bodies));
        if (this.settings.speed !== 'skip') {
          let frames = 0;
          for (const m of this.evaluator.motions.values()) frames = Math.max(frames, m.frameCount);
          await new Promise<void>((done) => {
            this.playback = { time: 0, duration: frames * FRAME_SECONDS, done };
            this.updateStatus();
          });
          this.playback = null;
        }
        return outcomes;
      },
    };
  }

  private onGeneration(event: GenerationEvent, runId: number): void {
    if (runId !== this.runId) return;
    this.generation = event.record.generation;
    this.records.push(event.record);
    this.genomes = event.genomes;
    this.current = event.result;
    const started = performance.now();
    this.autosave.save(JSON.stringify(event.result()));
    this.autosaveSerializeMs = performance.now() - started;
    this.ui.addGeneration(event.record);
    this.view.setBalloons(event.record.best - 1, event.record.worst - 1);
    event.outcomes.forEach((o, i) => this.view.setPose(i, o.bodies));
    if (this.stepping) {
      this.stepping = false;
      this.pause();
    }
    this.updateStatus();
  }

  private speedFactor(): number {
    return this.settings.speed === 'skip' ? 1 : Number(this.settings.speed);
  }

  private frame(now: number): void {
    const dt = Math.min(0.1, (now - this.lastFrameTime) / 1000);
    this.lastFrameTime = now;
    if (this.intro) {
      this.intro.time += dt;
      const pose = introPose(Math.min(this.intro.time, INTRO_SECONDS));
      for (let i = 0; i < this.settings.run.populationSize; i++) this.view.setPose(i, pose);
      if (this.intro.time >= INTRO_SECONDS) this.intro.done();
    } else if (this.replaying) {
      const r = this.replaying;
      // "Skip to result" has no real-time pace: its replays play at 16×.
      r.time += dt * (this.settings.speed === 'skip' ? 16 : this.speedFactor());
      this.drawPlayback(Math.min(r.time, r.duration), r.motions);
      if (r.time >= r.duration + 1) {
        this.endReplay();
        this.finals.forEach((f, i) => f && this.view.setPose(i, f));
        this.updateStatus();
      }
    } else if (this.playback) {
      if (!this.paused) this.playback.time += dt * this.speedFactor();
      this.drawPlayback(this.playback.time);
      if (this.playback.time >= this.playback.duration) {
        const done = this.playback.done;
        this.playback = null;
        done();
      }
    }
    this.view.render();
    requestAnimationFrame((t) => this.frame(t));
  }

  /** Every skeleton at simulated time t of its last motion, interpolated between frames. */
  private drawPlayback(t: number, motions: ReadonlyMap<number, PackedFrames> = this.evaluator.motions): void {
    for (let i = 0; i < this.settings.run.populationSize; i++) {
      const motion = motions.get(i);
      if (!motion || motion.frameCount === 0) {
        const final = this.finals[i];
        if (final) this.view.setPose(i, final);
        continue;
      }
      this.view.setPose(i, interpolateFrame(motion, t / FRAME_SECONDS));
    }
  }

  /** State for automation (tests, the frame benchmark). */
  private exposeForAutomation(): void {
    (window as unknown as { standup: unknown }).standup = {
      rows: () => this.records.map((r) => ({ generation: r.generation, best: r.best, worst: r.worst, replaced: r.replaced, passed: r.passed })),
      balloons: () => ({ best: this.view.balloonPosition('best')?.toArray() ?? null, worst: this.view.balloonPosition('worst')?.toArray() ?? null }),
      heads: () => this.view.heads.map((h) => h.toArray()),
      killWorker: () => this.evaluator.kill(),
      crashWorker: () => this.evaluator.crash(),
      workerRestarts: () => this.evaluator.restarts,
      workers: () => this.evaluator.size,
      autosave: async () => {
        await this.autosave.flushed();
        return { ...this.autosave.stats, serializeMs: this.autosaveSerializeMs };
      },
      pick: (index: number | null) => this.setPicked(index),
      lastReplay: () => this.lastReplay,
      shown: () => Array.from({ length: this.settings.run.populationSize }, (_, i) => this.view.isShown(i)),
      engineHeapBytes: () => this.evaluator.engineHeapBytes(),
      renderInfo: () => ({ calls: this.view.renderer.info.render.calls, triangles: this.view.renderer.info.render.triangles }),
    };
  }
}

new StandupApp();
