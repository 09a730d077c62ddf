/**
 * One run on the page, from its start (or the saved run it continues) to its end or its
 * abandonment: its Table 2 records, its genomes and final poses, the intro and the playback of
 * its generations, the generation being simulated, pause and step, its replays and the skeleton
 * picked in it. A reset, a load or a change of run settings drops the session (dispose) and
 * starts a new one: nothing of a run outlives it, and every wait of a dropped session ends in
 * RunDropped (see `live`), so its late continuations do nothing.
 */
import type { EvaluationOutcome, EvaluationRequest, Evaluator, GenerationEvent, RunResult, RunSettings } from '../core/run';
import { burstForSettings, errorMessage, runEvolution } from '../core/run';
import type { GenerationRecord } from '../core/search';
import { cloneMakeupOf, rank } from '../core/search';
import type { BodyPose, Genome, PackedFrames } from '../core/body';
import { INTRO_SECONDS, STEP_SECONDS, introPose } from '../core/body';
import type { Task } from '../core/task';
import { FLOOR_SIT, taskByName } from '../core/task';
import type { EvaluatorPool } from '../worker/pool';
import type { StartInfo } from '../worker/protocol';
import type { AutosaveStore } from './autosaveStore';
import type { FrameContent } from './frameLoop';
import type { PageSettings } from './pageSettings';
import type { Activity } from './pageState';
import type { StillPart } from './playbackClock';
import { STILLNESS_CHECK_SPEED, Timeline } from './playbackClock';
import { FRAME_STRIDE, ReplayPlayer, drawMotionsAt, replayedWhat, stillPartOf } from './replay';
import { GenerationRecordings } from './recordings';
import type { RunFacts, StatusLine } from './statusLine';
import type { StandupUi } from './ui';
import type { StandupView } from './view';

const FRAME_SECONDS = FRAME_STRIDE * STEP_SECONDS;
/**
 * Fastest a replay plays (simulated s per wall s): a replay is asked for to be watched, so it
 * plays in real time even when the run plays faster or skips to its results.
 */
const FASTEST_REPLAY_SPEED = 1;
/** "Skip to result" chosen while a generation plays: what is left of it plays at this speed (skipPlaying ends it at once). */
const SKIP_SPEED = 16;

/** A stretch of simulated time the frame loop plays, and what to do at its end. */
interface Playing {
  readonly timeline: Timeline;
  readonly done: () => void;
}

/** What a wait of a dropped session ends in: nothing after the wait happens. */
class RunDropped extends Error {
  constructor() {
    super('the run was dropped');
  }
}

/** What a session uses of the page; the page outlives every session. */
export interface SessionDependencies {
  readonly ui: StandupUi;
  readonly view: StandupView;
  readonly evaluator: EvaluatorPool;
  readonly autosave: AutosaveStore;
  readonly status: StatusLine;
  /** The page's settings: their run settings are the session's (read once); the speed applies live. */
  readonly settings: () => PageSettings;
  /** The settled seated start (the engine started once for the page). */
  readonly startInfo: (task: Task, strength: number) => Promise<StartInfo>;
  /** A generation was autosaved; its run took this long (ms) to serialise on the main thread. */
  readonly autosaved: (serializeMs: number) => void;
}

export class RunSession implements RunFacts, FrameContent {
  readonly settings: RunSettings;
  private disposed = false;
  private isPaused = false;
  private stepping = false;
  private resumeWaiters: (() => void)[] = [];
  /** The packed frames of each skeleton's last evaluation, by index (none at skip speed). */
  private readonly motions = new Map<number, PackedFrames>();
  /** The generation being played back, with its motions. */
  private playback: (Playing & { readonly generation: number; readonly motions: ReadonlyMap<number, PackedFrames> }) | null = null;
  /** Resolves when the playback in progress (if any) has ended. */
  private playbackEnded: Promise<void> = Promise.resolve();
  /** The generation being simulated, while another may still be playing back. */
  private simulation: Activity | null = null;
  /** The generation the next evaluation simulates. */
  private nextGeneration = 1;
  /** Generations simulated so far (the last may not be shown yet: for automation). */
  simulatedGenerations = 0;
  private intro: Playing | null = null;
  /** The task of the run on screen (set when it starts). */
  private task: Task = FLOOR_SIT;
  private shownGenerations = 0;
  private readonly history: GenerationRecord[] = [];
  private isFinished = false;
  /** Final body transforms of every skeleton's last evaluation (drawn after playback). */
  private finals: (readonly BodyPose[] | null)[] = [];
  /** Ψ of every skeleton's last evaluation, by index: the generation simulated last. */
  private lastFitness: number[] = [];
  /**
   * Whether every skeleton's last evaluation ended at rest, by index: its recording (the pool
   * keeps an unchanged skeleton's from the generation that simulated it) ends in the 5 s
   * stillness check.
   */
  private rested: boolean[] = [];
  /**
   * Ψ of every skeleton in the run's generation on screen (the one played back, else the last
   * shown), or null before the first: what the balloons mark whenever no replay is playing.
   */
  private fitnessOnScreen: readonly number[] | null = null;
  /** The genomes of the last generation, by skeleton index (what an export re-simulates). */
  private genomes: readonly Genome[] = [];
  /** Skeleton picked for replay and export (0-based), or null for the best. */
  private picked: number | null = null;
  /** The run so far, as a saved run. */
  private current: (() => RunResult) | null = null;
  /** The run's own banner ("All 10 skeletons stand…"), or null; a replay's banner takes its place while it plays. */
  private runBanner: string | null = null;
  private replayBanner: string | null = null;
  readonly replays: ReplayPlayer;
  /** The recordings of the generations played, for replays that start at once (bounded). */
  readonly recordings = new GenerationRecordings();
  private readonly playbackTime = document.querySelector('#playback-time') as HTMLElement;
  /** The label over the scene that says when most of the row are mutated copies of one best. */
  private readonly clonesLabel = document.querySelector('#clones-label') as HTMLElement;

  constructor(private readonly deps: SessionDependencies) {
    this.settings = deps.settings().run;
    this.replays = new ReplayPlayer({
      evaluator: deps.evaluator,
      view: deps.view,
      setActivity: (a) => deps.status.set(a),
      frameSeconds: FRAME_SECONDS,
      live: (wait) => this.live(wait),
    });
  }

  get paused(): boolean {
    return this.isPaused;
  }

  get finished(): boolean {
    return this.isFinished;
  }

  get generation(): number {
    return this.shownGenerations;
  }

  get standing(): number {
    return this.history.at(-1)?.standing ?? 0;
  }

  get drawnStanding(): number {
    return this.deps.view.drawnStanding();
  }

  /** Table 2 so far: one record per generation shown. */
  get records(): readonly GenerationRecord[] {
    return this.history;
  }

  /** The run so far as a saved run, or null before its first generation. */
  result(): RunResult | null {
    return this.current?.() ?? null;
  }

  /**
   * Drops the session: its waits end in RunDropped, what it plays ends, its replay is taken
   * down and it no longer hears the pool's progress.
   */
  dispose(): void {
    this.disposed = true;
    this.deps.evaluator.onProgress = () => {};
    this.playback?.done();
    this.intro?.done();
    this.replays.stop();
    // The labels belong to the page: the next run's session starts with them hidden.
    this.showStillnessLabel(null, 1);
    this.showClonesLabel(null);
  }

  /**
   * Waits for `wait`, then goes on only if the session still runs: the one place a dropped
   * session's continuations stop (they throw RunDropped, which `run` and `replay` end on).
   */
  private async live<T>(wait: Promise<T>): Promise<T> {
    const value = await wait;
    if (this.disposed) throw new RunDropped();
    return value;
  }

  /** Runs evolution from generation 1, or continues `resume`, to its end. */
  async run(resume?: RunResult): Promise<void> {
    const { ui, view, evaluator, status } = this.deps;
    const run = this.settings;
    evaluator.invalidate();
    // A loaded run carries its task's data (a task file's, made on the command line); a new run's is a shipped one.
    const task = resume?.task ?? taskByName(run.task);
    this.task = task;
    evaluator.burst = burstForSettings(run, undefined, task);
    evaluator.propagation = run.propagation;
    evaluator.task = task;
    evaluator.strength = run.strength;
    ui.setIntroAvailable(task.start.intro);
    this.motions.clear();
    ui.pauseButton.textContent = 'Pause';
    ui.reset(run.populationSize, run.strategy);
    this.setPicked(null);
    view.setBalloons(-1, -1);
    status.set({ kind: 'loading' });
    try {
      const start = await this.live(this.deps.startInfo(task, run.strength));
      const n = run.populationSize;
      this.finals = new Array(n).fill(start.startBodies);
      view.setPopulation(n, start.boxes, start.seat);
      if (resume) {
        // Continue a saved run: its Table 2, its last poses, then the next generation.
        for (const record of resume.history) {
          this.history.push(record);
          ui.addGeneration(record);
        }
        this.shownGenerations = resume.history.length;
        this.nextGeneration = this.shownGenerations + 1;
        this.genomes = resume.genomes[resume.genomes.length - 1]!;
        this.current = () => resume;
        resume.checkpoint.outcomes.forEach((o, i) => {
          this.finals[i] = o.bodies;
          this.lastFitness[i] = o.fitness;
          view.setPose(i, o.bodies);
        });
        this.showRunGeneration(resume.history[resume.history.length - 1]!.fitness);
        this.showGenes();
      } else {
        // The stored intro ends in the floor-sit's pose; another task starts where it settled.
        if (this.deps.settings().speed !== 'skip' && task.start.intro) {
          status.set({ kind: 'intro' });
          await this.live(this.playIntro());
        }
        this.intro = null;
        for (let i = 0; i < n; i++) view.setPose(i, start.startBodies);
      }
      const result = await this.live(
        runEvolution(run, this.pacedEvaluator(), {
          resume,
          shouldStop: () => this.disposed,
          onGeneration: (event) => this.onGeneration(event),
        }),
      );
      // The last generation plays to its end and is shown before the run's end is.
      await this.live(this.playbackEnded);
      this.isFinished = true;
      if (result.solved) {
        this.runBanner = `All ${n} skeletons stand after ${result.generations} generations!`;
        this.showBanner();
        status.setRun({ kind: 'solved' });
      } else {
        ui.showMessage(`Generation limit reached: ${this.standing}/${n} standing.`);
        this.isPaused = true;
        status.setRun({ kind: 'limit' });
      }
    } catch (e) {
      if (this.disposed) return;
      this.isFinished = true;
      ui.showMessage(`The run stopped: ${errorMessage(e)}`, 'error');
      status.set({ kind: 'error' });
    }
  }

  /**
   * Wraps the pool: waits while paused, simulates a generation and starts playing it back.
   * Generations overlap: while generation g plays, the loop asks for g + 1 and the pool
   * simulates it, so the wall time of a generation is the longer of its simulation and its
   * playback, not their sum. Its playback starts once g's has ended, and what the page shows of
   * g (Table 2, the chart, the balloons) waits for the end of g's playback (onGeneration).
   */
  private pacedEvaluator(): Evaluator {
    return { engine: this.deps.evaluator.engine, evaluate: (requests) => this.evaluatePaced(requests) };
  }

  private async evaluatePaced(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    const { evaluator, status } = this.deps;
    await this.live(this.whenRunning());
    const generation = this.nextGeneration++;
    const total = requests.length;
    const unchanged = this.settings.populationSize - total;
    const simulating: Activity = { kind: 'simulating', generation, done: 0, total, unchanged };
    this.simulation = simulating;
    if (!this.playback) status.set(simulating);
    evaluator.onProgress = (done) => {
      this.simulation = { kind: 'simulating', generation, done, total, unchanged };
      if (status.activity.kind === 'simulating') status.set(this.simulation);
    };
    // Read per generation: playback speed applies live, "skip" records no frames.
    const speed = this.deps.settings().speed;
    const results = await this.live(evaluator.evaluateRecorded(requests, speed === 'skip' ? 0 : FRAME_STRIDE));
    const outcomes = results.map((r) => r.outcome);
    // A skeleton not simulated again keeps its last motion, as it keeps its result.
    requests.forEach((r, k) => {
      this.motions.set(r.index, results[k]!.motion);
    });
    this.simulation = null;
    this.simulatedGenerations = generation;
    // One playback at a time: the previous generation plays to its end first.
    await this.live(this.playbackEnded);
    // Paused (or stepped) on the previous generation's result: this one starts to play only
    // once the run goes on, so that the scene and the status stay on that result.
    await this.live(this.whenRunning());
    requests.forEach((r, k) => {
      this.finals[r.index] = outcomes[k]!.bodies;
      this.lastFitness[r.index] = outcomes[k]!.fitness;
      this.rested[r.index] = outcomes[k]!.status === 'rest';
    });
    let frames = 0;
    for (const m of this.motions.values()) frames = Math.max(frames, m.frameCount);
    const playSpeed = this.deps.settings().speed;
    if (playSpeed !== 'skip' && frames > 0) {
      // A copy: the next generation's results overwrite this.motions while this one plays.
      const motions = new Map(this.motions);
      this.recordings.add(generation, { motions, rested: [...this.rested] });
      const still = stillPartOf(motions, (i) => this.rested[i] === true, FRAME_SECONDS);
      this.playbackEnded = this.playGeneration(generation, frames * FRAME_SECONDS, still, motions);
      // Its balloons from its first frame on: its Ψ are known (Table 2's row follows at its end).
      this.showRunGeneration([...this.lastFitness]);
      status.set({ kind: 'playing', generation, speed: playSpeed });
    }
    return outcomes;
  }

  private whenRunning(): Promise<void> {
    return this.isPaused ? new Promise((resolve) => this.resumeWaiters.push(resolve)) : Promise.resolve();
  }

  /** Plays the intro through the frame loop; resolves at its end. */
  private playIntro(): Promise<void> {
    return new Promise<void>((done) => (this.intro = { timeline: new Timeline(INTRO_SECONDS), done }));
  }

  /** Plays recorded motions through the frame loop; resolves at their end. */
  private playGeneration(
    generation: number,
    duration: number,
    still: StillPart | null,
    motions: ReadonlyMap<number, PackedFrames>,
  ): Promise<void> {
    this.showClonesLabel(generation);
    return new Promise<void>((done) => {
      this.playback = {
        generation,
        timeline: new Timeline(duration, still),
        motions,
        done: () => {
          this.showClonesLabel(null);
          done();
        },
      };
    });
  }

  /** The generation being played back (held or not), or null (for automation). */
  get playbackGeneration(): number | null {
    return this.playback?.generation ?? null;
  }

  /**
   * Where the run is paused: in a generation's playback (held half-way), else on the result of
   * its last generation shown (a step ends here: the scene shows its final poses).
   */
  get pausedAt(): { result: number } | { playback: number } | null {
    if (!this.isPaused || this.intro) return null;
    if (this.playback) return { playback: this.playback.generation };
    return this.shownGenerations > 0 ? { result: this.shownGenerations } : null;
  }

  /**
   * A generation is done: it is autosaved at once (no work is lost), and shown (Table 2, the
   * chart, the balloons, its final poses) once its playback has ended.
   */
  private onGeneration(event: GenerationEvent): void {
    // runEvolution calls this once its wait for the generation has returned: the run may have
    // been dropped in between.
    if (this.disposed) return;
    const started = performance.now();
    this.deps.autosave.save(JSON.stringify(event.result()));
    this.deps.autosaved(performance.now() - started);
    // Without a playback (skip to result) it is shown at once, before the next generation starts.
    if (this.playback) void this.live(this.playbackEnded).then(() => this.showGeneration(event), endIfDropped);
    else this.showGeneration(event);
  }

  private showGeneration(event: GenerationEvent): void {
    const { ui, view, status } = this.deps;
    this.shownGenerations = event.record.generation;
    this.history.push(event.record);
    this.genomes = event.genomes;
    this.current = event.result;
    ui.addGeneration(event.record);
    this.showGenes();
    this.showRunGeneration(event.record.fitness);
    event.outcomes.forEach((o, i) => {
      view.setPose(i, o.bodies);
    });
    if (this.stepping) {
      this.stepping = false;
      this.pause();
    }
    // The next generation may already be simulating in the background.
    status.set(this.simulation && status.activity.kind === 'playing' ? this.simulation : status.activity);
  }

  /** The run's generation on screen is the one of these Ψ: its balloons, unless a replay plays. */
  private showRunGeneration(fitness: readonly number[]): void {
    this.fitnessOnScreen = fitness;
    if (!this.replays.playing) this.showBalloons(fitness);
  }

  /**
   * Balloons over the best and the worst of a generation's Ψ (by skeleton index), as Table 2
   * ranks them (every strategy's best and worst are the ends of `rank`); no worst once all
   * stand or all score the same; none before the first generation.
   */
  private showBalloons(fitness: readonly number[] | null): void {
    if (!fitness?.length) {
      this.deps.view.setBalloons(-1, -1);
      return;
    }
    const ranking = rank(fitness);
    const best = ranking[0]!;
    const allEqual = fitness.every((f) => f === fitness[best]);
    const allStand = fitness.every((f) => f === 0);
    this.deps.view.setBalloons(best, allStand || allEqual ? -1 : ranking[ranking.length - 1]!);
  }

  pause(): void {
    if (this.isFinished) return;
    this.isPaused = true;
    this.deps.ui.pauseButton.textContent = 'Resume';
    this.deps.status.refresh();
  }

  resume(): void {
    if (this.replays.playing) this.endReplay();
    this.isPaused = false;
    this.deps.ui.pauseButton.textContent = 'Pause';
    this.deps.status.set(this.deps.status.runActivity);
    const waiters = this.resumeWaiters;
    this.resumeWaiters = [];
    for (const w of waiters) w();
  }

  togglePause(): void {
    if (this.isPaused) this.resume();
    else this.pause();
  }

  /** Runs until the next generation has been shown, then pauses. */
  step(): void {
    this.stepping = true;
    this.resume();
  }

  /** A new playback speed: the status of the generation playing says it. */
  speedChanged(speed: string): void {
    const status = this.deps.status;
    if (status.activity.kind === 'playing') status.set({ ...status.activity, speed });
  }

  /** "Skip to result" chosen: what plays now ends at once, too. */
  skipPlaying(): void {
    if (this.intro) this.intro.timeline.time = this.intro.timeline.duration;
    if (this.playback) this.playback.timeline.time = this.playback.timeline.duration;
  }

  private endReplay(): void {
    this.replays.stop();
    this.afterReplay();
    this.showStillnessLabel(null, 1);
  }

  /** A replay has ended: the run's poses, balloons and banner come back. */
  private afterReplay(): void {
    this.showClonesLabel(this.playback?.generation ?? null);
    this.drawFinals();
    this.showBalloons(this.fitnessOnScreen);
    this.replayBanner = null;
    this.showBanner();
  }

  /**
   * The banner over the scene: a replay's while one is on (the run's "all stand" would speak
   * over crouching skeletons), else the run's own, else none.
   */
  private showBanner(): void {
    const banner = this.deps.ui.banner;
    const text = this.replayBanner ?? this.runBanner;
    banner.hidden = text === null;
    if (text !== null && banner.textContent !== text) banner.textContent = text;
  }

  /**
   * Says over the scene, while generation g plays (null: nothing plays), when most of its row are
   * mutated clones of the generation before's best: from the first stand on σ is small, and the
   * row rises nearly as one, which is the paper's elitism at work (Help says so too).
   */
  private showClonesLabel(g: number | null): void {
    const made = g === null ? null : cloneMakeupOf(this.settings.strategy, this.history, g);
    const n = this.settings.populationSize;
    let text: string | null = null;
    if (made && made.clones >= n / 2) {
      const k = made.parents.length;
      const of = k === 1 ? 'best' : made.parentsStand ? `${k} standing skeletons` : `${k} tied best`;
      const sigma = made.sigma === undefined ? '' : ` (σ ${Number(made.sigma.toPrecision(2))})`;
      text = `${made.clones} of ${n} are mutated copies of generation ${made.parentGeneration}'s ${of}${sigma}`;
    }
    this.clonesLabel.hidden = text === null;
    if (text !== null && this.clonesLabel.textContent !== text) this.clonesLabel.textContent = text;
  }

  /** How generation g (or its skeleton `only`) ended, as Table 2 has it, or undefined before its row is shown. */
  private endOf(g: number, only: number | null): string | undefined {
    const record = this.history[g - 1];
    if (!record) return undefined;
    if (only !== null) return record.fitness[only] === 0 ? 'standing at its end' : 'not standing at its end';
    return `${record.standing} of ${this.settings.populationSize} standing at its end`;
  }

  /** The reader stopped the replay: the run's own view (and status) come back, the run stays paused. */
  stopReplay(): void {
    if (!this.replays.playing) return;
    this.endReplay();
    this.deps.status.set(this.deps.status.runActivity);
  }

  private drawFinals(): void {
    for (let i = 0; i < this.finals.length; i++) {
      const final = this.finals[i];
      if (final) this.deps.view.setPose(i, final);
    }
  }

  /** Replays generation g (every skeleton, or only skeleton `only`, 0-based); the run pauses meanwhile. */
  async replay(g: number, only: number | null = null): Promise<void> {
    const genomes = this.current?.().genomes[g - 1];
    if (!genomes || (only !== null && !genomes[only])) return;
    this.pause();
    this.replays.stop();
    const end = this.endOf(g, only);
    const what = replayedWhat(g, only);
    this.replayBanner = end === undefined ? `Replaying ${what}` : `Replaying ${what} (${end})`;
    this.showBanner();
    try {
      const recording = this.recordings.get(g);
      const fitness = this.history[g - 1]?.fitness;
      await this.replays.start(genomes, g, only, end, recording && fitness ? { recording, fitness } : undefined);
      this.showClonesLabel(only === null ? g : null);
      // The replayed generation is on screen: its balloons, as its Table 2 row ranks it.
      this.showBalloons(this.history[g - 1]?.fitness ?? null);
    } catch (e) {
      if (!this.disposed) throw e;
    }
  }

  /** Replays the picked skeleton (else the best) of the generation last replayed, else the latest. */
  replayPicked(): void {
    const g = this.replays.last?.generation ?? this.history.length;
    const record = this.history[g - 1];
    if (!record) {
      this.deps.ui.showMessage('Replay: no generation has finished yet.');
      return;
    }
    void this.replay(g, this.picked ?? record.best - 1);
  }

  /** What an export writes: the picked skeleton (else the best) of the last generation, or null. */
  exportTarget(): { seed: number; generation: number; skeleton: number; genome: Genome } | null {
    const last = this.history.at(-1);
    if (!last) {
      this.deps.ui.showMessage('Export: no generation has finished yet.');
      return null;
    }
    const skeleton = this.picked ?? last.best - 1;
    const genome = this.genomes[skeleton];
    return genome ? { seed: this.settings.seed, generation: last.generation, skeleton, genome } : null;
  }

  /** The gene panel: the picked skeleton (else the best) of the last generation shown. */
  private showGenes(): void {
    const last = this.history.at(-1);
    if (!last) return;
    const skeleton = this.picked ?? last.best - 1;
    const genome = this.genomes[skeleton];
    if (genome)
      this.deps.ui.genes.show(
        last.generation,
        skeleton,
        this.picked !== null,
        genome,
        burstForSettings(this.settings, undefined, this.task),
        this.task,
      );
  }

  setPicked(index: number | null): void {
    this.picked = index;
    this.showGenes();
    this.deps.view.setHighlight(index);
    this.deps.ui.picker.value = index === null ? '' : String(index + 1);
    document.querySelector('#export-target')!.textContent =
      index === null
        ? 'Skeleton: the best (pick one here or click it in the scene)'
        : `Skeleton ${index + 1} (picked; pick another here or in the scene)`;
  }

  /** The run's playback speed (simulated s per wall s); "skip" plays what is left at once. */
  private speedFactor(): number {
    const speed = this.deps.settings().speed;
    return speed === 'skip' ? SKIP_SPEED : Number(speed);
  }

  /** A replay's speed: the run's, but never faster than real time (see FASTEST_REPLAY_SPEED). */
  private replaySpeed(): number {
    return Math.min(this.speedFactor(), FASTEST_REPLAY_SPEED);
  }

  /** The label over the scene while a stillness check is fast-forwarded: shown or not, written only when it changes. */
  private readonly stillnessLabel = document.querySelector('#stillness-label') as HTMLElement;
  private stillnessShown: StillPart | null = null;

  /**
   * Shows the stillness-check label while `timeline` (played at `speed`) is in its still part
   * and "Skip the still part" fast-forwards it; hides it otherwise (null: nothing plays).
   */
  private showStillnessLabel(timeline: Timeline | null, speed: number): void {
    const fast = timeline !== null && this.deps.settings().skipStill && speed < STILLNESS_CHECK_SPEED && timeline.inStillPart;
    const still = fast ? timeline.still : null;
    if (still === this.stillnessShown) return;
    this.stillnessShown = still;
    this.stillnessLabel.hidden = still === null;
    if (still) {
      this.stillnessLabel.textContent = `${Math.round(still.until - still.from)} s stillness check ▸▸ ${STILLNESS_CHECK_SPEED}×`;
      document.body.dataset.stillnessCheck = 'true';
    } else delete document.body.dataset.stillnessCheck;
  }

  /** One animation frame of the run: the intro, a replay or the playback, `wallSeconds` after the last. */
  drawFrame(wallSeconds: number): void {
    const view = this.deps.view;
    const n = this.settings.populationSize;
    if (this.intro) {
      const finished = this.intro.timeline.advance(wallSeconds, 1);
      const pose = introPose(this.intro.timeline.time);
      for (let i = 0; i < n; i++) view.setPose(i, pose);
      if (finished) this.intro.done();
    } else if (this.replays.playing) {
      const speed = this.replaySpeed();
      const timeline = this.replays.timeline;
      const recorded = this.replays.recordedSeconds;
      const ended = this.replays.advance(wallSeconds, speed, this.deps.settings().skipStill, n, this.finals);
      this.showReplayTime(timeline, recorded);
      if (ended) {
        this.afterReplay();
        this.deps.status.set(this.deps.status.runActivity);
      }
      this.showStillnessLabel(this.replays.timeline, speed);
    } else if (this.playback) {
      const timeline = this.playback.timeline;
      const speed = this.speedFactor();
      if (!this.isPaused) timeline.advance(wallSeconds, speed, this.deps.settings().skipStill);
      drawMotionsAt(view, n, timeline.time, this.playback.motions, this.finals, FRAME_SECONDS);
      this.showPlaybackTime(timeline, this.playback.generation);
      this.showStillnessLabel(timeline, speed);
      if (timeline.finished) {
        const done = this.playback.done;
        this.playback = null;
        this.showStillnessLabel(null, speed);
        done();
      }
    }
  }

  /**
   * The replay's simulated time in the playback time readout (its hold at the end shown as its
   * end), and for automation in the dataset, its generation given as `replay:g` (`replay:g:i` for
   * skeleton i alone), so that it is never taken for the run's own playback.
   */
  private showReplayTime(timeline: Timeline | null, end: number): void {
    if (!timeline) return;
    const time = Math.min(timeline.time, end);
    const text = `replay ${time.toFixed(1)} of ${end.toFixed(1)} s`;
    if (this.playbackTime.textContent !== text) this.playbackTime.textContent = text;
    const data = document.body.dataset;
    data.playbackTime = time.toFixed(2);
    const replayed = this.replays.last;
    if (replayed) data.playbackGeneration = `replay:${replayed.generation}${replayed.skeleton === null ? '' : `:${replayed.skeleton + 1}`}`;
    // The run's playback is written again when it goes on.
    this.shownTimeline = null;
  }

  /** The timeline and simulated time (s) showPlaybackTime last wrote: a held playback writes nothing again. */
  private shownTimeline: Timeline | null = null;
  private shownPlaybackTime = -1;

  /**
   * The playback's simulated time, outside the status live region (it changes every frame); for
   * automation also in the dataset, with the generation it belongs to (a playback at 16× may
   * begin and end within one frame, the activity never showing it).
   */
  private showPlaybackTime(timeline: Timeline, generation: number): void {
    if (timeline === this.shownTimeline && timeline.time === this.shownPlaybackTime) return;
    this.shownTimeline = timeline;
    this.shownPlaybackTime = timeline.time;
    const text = `${timeline.time.toFixed(1)} of ${timeline.duration.toFixed(1)} s`;
    if (this.playbackTime.textContent !== text) this.playbackTime.textContent = text;
    document.body.dataset.playbackTime = timeline.time.toFixed(2);
    document.body.dataset.playbackGeneration = String(generation);
  }
}

/** The end of a dropped session's wait: nothing more to do; anything else is an error. */
function endIfDropped(e: unknown): void {
  if (!(e instanceof RunDropped)) throw e;
}
