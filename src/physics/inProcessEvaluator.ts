/** Evaluator that simulates every skeleton in this thread, one Rapier world at a time. */
import type { EvaluationOutcome, EvaluationRequest, Evaluator, Propagation } from '../core/run';
import type { BodyPose, BurstSettings, Genome, PackedFrames } from '../core/body';
import type { Probe, ProbeReport } from './audit';
import { runProbe } from './audit';
import type { EngineBuild } from '../core/run';
import type { Rapier } from './rapier';
import type { StartState } from './evaluate';
import { evaluateGenome, toOutcome } from './evaluate';
import type { Engine } from './engine';
import { startEngine } from './engine';
import { recordEvaluation } from './record';
import { encodeFrames, poseList } from '../core/body';
import type { Task } from '../core/task';
import { FLOOR_SIT } from '../core/task';

export class InProcessEvaluator implements Evaluator {
  readonly engine: EngineBuild;
  private readonly rapier: Rapier;
  readonly start: StartState;
  private readonly burst: BurstSettings;
  private readonly propagation: Propagation;
  /** Physics steps simulated so far (for benchmarks). */
  steps = 0;

  private constructor(engine: Engine, burst: BurstSettings, propagation: Propagation, task: Task, strength: number) {
    this.engine = engine.build;
    this.rapier = engine.rapier;
    this.start = engine.startFor(task, strength);
    this.burst = burst;
    this.propagation = propagation;
  }

  /**
   * Starts the engine `build` (src/physics/engine.ts): one this runtime cannot run is an
   * EngineUnavailableError, one that cannot start an EngineStartError.
   */
  static async create(
    build: EngineBuild,
    burst: BurstSettings,
    propagation: Propagation,
    simd?: boolean,
    task: Task = FLOOR_SIT,
    strength = 1,
  ): Promise<InProcessEvaluator> {
    return new InProcessEvaluator(await startEngine(build, simd), burst, propagation, task, strength);
  }

  /** Runs physics-audit probes in this thread (as the pool's `probe` does in its workers). */
  async probe(jobs: readonly { readonly genome: Genome; readonly probe: Probe }[]): Promise<ProbeReport[]> {
    return jobs.map((j) => {
      const { result, report } = runProbe(this.rapier, this.start, j.genome, { burst: this.burst, propagation: this.propagation }, j.probe);
      this.steps += result.steps;
      return report;
    });
  }

  /** The task the evaluations get up from. */
  get task(): Task {
    return this.start.task;
  }

  /** The task's settled start's bodies, in BODY_BONES order. */
  async startBodies(): Promise<readonly BodyPose[]> {
    return poseList(this.start.bodies);
  }

  /** Simulates one genome again with a frame every `stride` steps, as the pool's `record` does (the same recorder). */
  async record(
    genome: Genome,
    stride: number,
    options: { readonly holdSeconds?: number; readonly exact?: boolean } = {},
  ): Promise<{ outcome: EvaluationOutcome; motion: PackedFrames }> {
    const { result, poses } = recordEvaluation(this.rapier, this.start, genome, {
      burst: this.burst,
      propagation: this.propagation,
      stride,
      holdSeconds: options.holdSeconds ?? 0,
    });
    this.steps += result.steps;
    return { outcome: toOutcome(result), motion: encodeFrames(poses, options.exact ?? false) };
  }

  async evaluate(requests: readonly EvaluationRequest[]): Promise<EvaluationOutcome[]> {
    return requests.map((r) => {
      const result = evaluateGenome(this.rapier, this.start, r.genome, { burst: this.burst, propagation: this.propagation });
      this.steps += result.steps;
      return toOutcome(result);
    });
  }
}
