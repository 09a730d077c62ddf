/**
 * The paper's evolutionary method (section 3; the full reference is in the README), in the
 * order the paper gives it: the evaluated skeletons are ranked into the list L (`rank`, in
 * strategy.ts); selection ⊙ keeps the best (elitism) and every skeleton that stands; cloning ⋈
 * copies the best over the worst of the rest; mutation ⊗ perturbs the clones with additive
 * Gaussian noise, whose σ narrows once a skeleton stands (this implementation's schedule; the
 * paper gives no σ). Last, the operators as an ask/tell strategy with explicit state, which the
 * evolution loop drives, and its registry entry. Random search (random.ts) is the same strategy
 * with fresh genomes instead of mutated clones. Skeleton indices in the Table 2 log are
 * 1-based, as in the paper.
 */
import type { GeneBounds } from './box';
import { uniformInBounds } from './box';
import type { JsonObject } from './json';
import { arr, bool, int, num, numbers, rngState } from './json';
import { Rng } from './rng';
import type {
  CloneMakeup,
  Genome,
  GenerationRecord,
  ReplaceCount,
  StateShape,
  Strategy,
  StrategyDescription,
  StrategyEntry,
  StrategySettings,
} from './strategy';
import { rank } from './strategy';

// ---------------------------------------------------------------------------------------------
// Selection ⊙

/** What selection decides for one generation; 0-based indices. */
export interface Selection {
  /** The ranked list L. */
  readonly ranking: readonly number[];
  /** S*, the best: passed on unchanged (elitism). */
  readonly best: number;
  /** S_*, the worst. */
  readonly worst: number;
  /** To be replaced by mutated clones of the best, worst first. */
  readonly replaced: readonly number[];
  /** Passed on unchanged (the best excluded, as in Table 2), in index order. */
  readonly passed: readonly number[];
  /** How many skeletons stand (Ψ = 0). */
  readonly standing: number;
}

/**
 * Selection ⊙ with elitism: the best and every standing skeleton pass on unchanged; of the
 * rest, the worst `replace` (or all of them) are to be replaced, the others pass on too.
 */
export function select(fitness: readonly number[], replace: ReplaceCount): Selection {
  const ranking = rank(fitness);
  const best = ranking[0]!;
  const worst = ranking[ranking.length - 1]!;
  const candidates = ranking.filter((i) => i !== best && fitness[i] !== 0).reverse(); // worst first
  const replaced = candidates.slice(0, replace === 'all' ? candidates.length : Math.min(replace, candidates.length));
  const replacedSet = new Set(replaced);
  const passed = ranking.filter((i) => i !== best && !replacedSet.has(i)).sort((a, b) => a - b);
  return { ranking, best, worst, replaced, passed, standing: fitness.filter((f) => f === 0).length };
}

// ---------------------------------------------------------------------------------------------
// Cloning ⋈

/**
 * Cloning ⋈: the parent of each replaced skeleton, in the order of `selection.replaced`, for the
 * generation `generation` (1-based) being told. The paper clones the best; when several tie as
 * best (as standing skeletons do, Ψ = 0), the clones are taken from them in turn, and the turn
 * goes on from one generation to the next (generation g starts at the tied g·r-th, r the number
 * replaced), so that one fragile solution does not father every clone. Starting each generation
 * from the first of them did just that: seed 116 stood 9 of 10 from generation 24, and for 164
 * generations its one replaced skeleton was always a clone of the same stander, which stood only
 * at its exact genome (0 of 10 of its mutants stood at σ 0.0005 of each interval).
 */
export function cloneParents(selection: Selection, fitness: readonly number[], generation: number): number[] {
  return parentsInTurn(selection.ranking, fitness, selection.best, generation, selection.replaced.length);
}

/** The parents of `count` replaced skeletons in generation `generation`'s turn among those tied with `best` (cloneParents). */
function parentsInTurn(ranking: readonly number[], fitness: readonly number[], best: number, generation: number, count: number): number[] {
  const bests = ranking.filter((i) => i === best || fitness[i] === fitness[best]);
  const turn = generation * count;
  return Array.from({ length: count }, (_, k) => bests[(turn + k) % bests.length]!);
}

// ---------------------------------------------------------------------------------------------
// Mutation ⊗

/**
 * Gaussian additive mutation ⊗: every gene gets N(0, (σ·range)²) noise, σ being a fraction of
 * the gene's feasible range [α_j, β_j], and the result is clipped back into the range.
 */
export function mutate(genome: Genome, rng: Rng, sigma: number, bounds: GeneBounds): number[] {
  const { min, max } = bounds;
  return genome.map((g, i) => {
    const lo = min[i]!;
    const hi = max[i]!;
    const v = g + rng.gaussian() * sigma * (hi - lo);
    return v < lo ? lo : v > hi ? hi : v;
  });
}

// ---------------------------------------------------------------------------------------------
// The σ schedule

/** How σ narrows once a skeleton stands: found solutions are fragile. */
export interface SigmaSchedule {
  /** σ is multiplied by this once any skeleton stands (fine search around a found solution). */
  readonly standingFactor: number;
  /**
   * After the first stand, every generation that adds no standing skeleton multiplies σ by
   * this once more, for good (down to stallFloor): a fragile solution is searched ever more
   * closely, until its clones stand. 1 switches the narrowing off.
   */
  readonly stallFactor: number;
  /** The smallest multiplier the narrowing reaches. */
  readonly stallFloor: number;
}

/**
 * The schedule every run uses. Noise of 1, 3 and 10 % of each gene's range kept 16, 7 and 4 of
 * 20 perturbed copies of a standing genome standing (docs/model.md, "Why the model is built this way"):
 * with σ 0.3, the cut to 15 % gives 4.5 %, and the narrowing goes on towards 1 % and below.
 */
export const SIGMA_SCHEDULE: SigmaSchedule = { standingFactor: 0.15, stallFactor: 0.7, stallFloor: 0.01 };

/** Where the schedule stands: whether any skeleton has stood, and for how long nothing new has. */
export interface ScheduleProgress {
  readonly anyStood: boolean;
  /** Generations since the first stand in which the number standing did not grow. */
  readonly stall: number;
  /** How many stood in the last generation told. */
  readonly lastStanding: number;
  /** The best Ψ told so far (null before the first generation), for the rescue's stagnation. */
  readonly bestSoFar: number | null;
  /** Generations in a row in which the best Ψ fell by less than the rescue's `improvement`. */
  readonly stagnation: number;
}

/** Where a new run's schedule starts. */
export const NEW_PROGRESS: ScheduleProgress = { anyStood: false, stall: 0, lastStanding: 0, bestSoFar: null, stagnation: 0 };

/**
 * The progress after a generation in which `standing` skeletons stand. The narrowing only
 * grows: widening σ again after a stall would throw the next clones off the found solution.
 */
export function advanceSchedule(progress: ScheduleProgress, standing: number, best: number, improvement: number): ScheduleProgress {
  const anyStood = progress.anyStood || standing > 0;
  const stall = anyStood && standing <= progress.lastStanding ? progress.stall + 1 : progress.stall;
  const improved = progress.bestSoFar === null || best <= progress.bestSoFar - improvement;
  const bestSoFar = progress.bestSoFar === null ? best : Math.min(best, progress.bestSoFar);
  return { anyStood, stall, lastStanding: standing, bestSoFar, stagnation: improved ? 0 : progress.stagnation + 1 };
}

/** The σ of the mutations made at this point of the schedule (fraction of each gene's range). */
export function mutationSigma(sigma: number, schedule: SigmaSchedule, progress: ScheduleProgress): number {
  const narrowing = Math.max(schedule.stallFloor, schedule.stallFactor ** progress.stall);
  return sigma * (progress.anyStood ? schedule.standingFactor * narrowing : 1);
}

// ---------------------------------------------------------------------------------------------
// Before the first stand: out of the seated trap (this project's addition; the paper says nothing)

/**
 * What the operators do while no skeleton has stood yet. The paper's elitism keeps a best that
 * sits back on its seat (Ψ about 1.5, better than any fall), and every clone of it sits or falls:
 * some seeds never leave that seat (docs/model.md, "The seated trap"). Each part is off at its
 * neutral value; all of them stop at the first stand, after which the operators are the paper's.
 * `paper` uses the immigrants alone (PAPER_RESCUE); the restart and the widening were measured
 * against them and lost, and stay so that the comparison can be run again (a `paperEntry` with
 * them, as the docs' measurement did).
 */
export interface SeatedTrapRescue {
  /** Share (0 to 1) of the replaced skeletons, taken in replacement order, that get a fresh genome uniform in [α_j, β_j] (random immigrants) instead of a mutated clone. */
  readonly immigrantShare: number;
  /** After this many generations in a row without the best Ψ improving by `improvement`, every replaced skeleton gets a fresh genome once (a restart of the non-elite); 0: never. */
  readonly restartAfter: number;
  /** σ is multiplied by this for each generation in a row without improvement (the σ schedule widening), up to `widenMax`; 1: off. */
  readonly widening: number;
  readonly widenMax: number;
  /** The least fall of the best Ψ (m) that counts as an improvement. */
  readonly improvement: number;
}

/** Every part off: the operators exactly as the paper gives them (strategy `paper-strict`). */
export const NO_RESCUE: SeatedTrapRescue = { immigrantShare: 0, restartAfter: 0, widening: 1, widenMax: 1, improvement: 0.01 };

/**
 * The rescue strategy `paper` runs: until the first stand, half the replaced skeletons (the worst
 * half) are random immigrants. Measured over seeds 1..40 to the first stander (docs/model.md, "The
 * seated trap and the rescue"): strict, 4 seeds had none within 20 generations; with immigrants at
 * a share of 0.5 or 1, none, the first stander after a median of 15 or 13 evaluations (the two
 * shares better on 9 and 8 seeds each, a tie: 0.5 keeps the paper's cloning and mutation working
 * beside them); a restart after 3 stagnant generations and σ widening did worse. 200 mutants at
 * σ 0.3 of each of two trapped bests: 1 of the 400 stood, where about 5 % of random genomes do.
 */
export const PAPER_RESCUE: SeatedTrapRescue = { ...NO_RESCUE, immigrantShare: 0.5 };

/** How many of `replaced` skeletons get fresh genomes this generation, and the σ multiplier of the rest. */
export function rescueOf(
  rescue: SeatedTrapRescue,
  progress: ScheduleProgress,
): { fresh: (replaced: number) => number; sigmaFactor: number } {
  if (progress.anyStood) return { fresh: () => 0, sigmaFactor: 1 };
  const restart = rescue.restartAfter > 0 && progress.stagnation > 0 && progress.stagnation % rescue.restartAfter === 0;
  return {
    fresh: (replaced) => (restart ? replaced : Math.round(rescue.immigrantShare * replaced)),
    sigmaFactor: Math.min(rescue.widenMax, rescue.widening ** progress.stagnation),
  };
}

// ---------------------------------------------------------------------------------------------
// The strategy: ask for genomes, tell their fitness

/** The paper's strategy settings: the common ones, the σ schedule (SIGMA_SCHEDULE unless given) and the rescue before the first stand (NO_RESCUE unless given). */
export interface PaperSettings extends StrategySettings {
  readonly schedule?: SigmaSchedule;
  readonly rescue?: SeatedTrapRescue;
}

/** How the replaced skeletons get their new genome: a mutated clone of the best (the paper) or a fresh uniform one (random search). */
export type PaperKind = 'paper' | 'paper-strict' | 'random';

/** Everything the paper's (or the random) strategy needs to continue exactly where it stopped (saved in run files). */
export interface PaperState extends ScheduleProgress {
  /** Which of the two strategies this state belongs to (a saved state without it is the paper's: registry.ts). */
  readonly kind: PaperKind;
  /** The genomes to evaluate next, by skeleton index. */
  readonly population: Genome[];
  /** Generations told so far. */
  readonly generation: number;
  readonly rng: ReturnType<Rng['state']>;
}

/** The paper's operators (strategy `paper`) and random search (strategy `random`, fresh genomes instead of mutated clones). */
export class PaperStrategy implements Strategy<PaperState> {
  readonly settings: PaperSettings;
  readonly kind: PaperKind;
  private readonly schedule: SigmaSchedule;
  private readonly rescue: SeatedTrapRescue;
  private readonly rng: Rng;
  private population: Genome[];
  private generation: number;
  private progress: ScheduleProgress;

  private constructor(
    settings: PaperSettings,
    kind: PaperKind,
    rng: Rng,
    population: Genome[],
    generation: number,
    progress: ScheduleProgress,
  ) {
    this.settings = settings;
    this.kind = kind;
    this.schedule = settings.schedule ?? SIGMA_SCHEDULE;
    this.rescue = settings.rescue ?? NO_RESCUE;
    this.rng = rng;
    this.population = population;
    this.generation = generation;
    this.progress = progress;
  }

  /** A new run: the initial genomes uniform in [α_j, β_j] (section 4), from the run's seed. */
  static create(settings: PaperSettings, seed: number, kind: PaperKind = 'paper'): PaperStrategy {
    const rng = new Rng(seed);
    const population = Array.from({ length: settings.populationSize }, () => uniformInBounds(rng, settings.bounds));
    return new PaperStrategy(settings, kind, rng, population, 0, NEW_PROGRESS);
  }

  /** Continues a run from a saved state (`state()`), exactly as if it had never stopped. */
  static fromState(settings: PaperSettings, state: PaperState): PaperStrategy {
    if (state.population.length !== settings.populationSize) {
      throw new Error(`fromState: the state has ${state.population.length} genomes, the settings ${settings.populationSize} skeletons`);
    }
    const { anyStood, stall, lastStanding, bestSoFar, stagnation } = state;
    return new PaperStrategy(
      settings,
      state.kind,
      Rng.fromState(state.rng),
      state.population.map((g) => [...g]),
      state.generation,
      {
        anyStood,
        stall,
        lastStanding,
        bestSoFar,
        stagnation,
      },
    );
  }

  ask(): readonly Genome[] {
    return this.population;
  }

  /**
   * Ranks the evaluated population, logs the Table 2 row and builds the next population:
   * selection ⊙ keeps the best and every standing skeleton, and the worst of the rest are
   * replaced by clones ⋈ of the best mutated by ⊗ (or, for the random strategy, by fresh genomes).
   */
  tell(fitness: readonly number[]): GenerationRecord {
    const n = this.population.length;
    if (fitness.length !== n) throw new Error(`tell: expected ${n} fitness values, got ${fitness.length}`);
    this.generation++;
    const random = this.kind === 'random';
    const selection = select(fitness, this.settings.replace);
    this.progress = advanceSchedule(this.progress, selection.standing, fitness[selection.best]!, this.rescue.improvement);
    const rescue = rescueOf(this.rescue, this.progress);
    const sigma = mutationSigma(this.settings.sigma, this.schedule, this.progress) * rescue.sigmaFactor;
    const parents = cloneParents(selection, fitness, this.generation).map((i) => this.population[i]!);
    const fresh = random ? selection.replaced.length : rescue.fresh(selection.replaced.length);
    selection.replaced.forEach((i, k) => {
      this.population[i] =
        k < fresh ? uniformInBounds(this.rng, this.settings.bounds) : mutate(parents[k]!, this.rng, sigma, this.settings.bounds);
    });
    return {
      generation: this.generation,
      best: selection.best + 1,
      worst: selection.worst + 1,
      replaced: selection.replaced.map((i) => i + 1),
      passed: selection.passed.map((i) => i + 1),
      fitness: [...fitness],
      standing: selection.standing,
      ...(random ? {} : { sigma }),
    };
  }

  state(): PaperState {
    return {
      kind: this.kind,
      population: this.population.map((g) => [...g]),
      generation: this.generation,
      anyStood: this.progress.anyStood,
      stall: this.progress.stall,
      lastStanding: this.progress.lastStanding,
      bestSoFar: this.progress.bestSoFar,
      stagnation: this.progress.stagnation,
      rng: this.rng.state(),
    };
  }
}

/** A saved state of `paper` or `random` (a state saved without `kind` is read as one of these too). */
export function parsePaperState(s: JsonObject, path: string, shape: StateShape, kind: PaperKind): PaperState {
  const { populationSize: n, genes, generations } = shape;
  return {
    kind,
    population: arr(s.population, `${path}.population`, n).map((x, i) => numbers(x, `${path}.population[${i}]`, genes)),
    generation: int(s.generation, `${path}.generation`, generations, generations),
    anyStood: bool(s.anyStood, `${path}.anyStood`),
    stall: int(s.stall, `${path}.stall`, 0, 1e9),
    lastStanding: int(s.lastStanding, `${path}.lastStanding`, 0, n),
    // States saved before the rescue existed have neither: they start its stagnation afresh (their runs are strict).
    bestSoFar: s.bestSoFar === undefined || s.bestSoFar === null ? null : num(s.bestSoFar, `${path}.bestSoFar`),
    stagnation: s.stagnation === undefined ? 0 : int(s.stagnation, `${path}.stagnation`, 0, 1e9),
    rng: rngState(s.rng, `${path}.rng`),
  };
}

/** The description both entries of the paper's operators share, and their Table 2. */
const PAPER_TABLE2 =
  'Replaced: the skeletons given a mutated clone of the best (⋈ then ⊗), worst first; passed: those kept unchanged (⊙), the best excluded; a standing skeleton is never replaced.';

/**
 * What generation g (from 2) of a run of the paper's operators with this rescue is made of, read
 * from Table 2 as `tell` built it: the generation before's replaced got fresh genomes (the first
 * `fresh` of them, before any skeleton stood) or mutated clones of the skeletons tied as best, in
 * turn (cloneParents). Null for generation 1 or when generation g − 1 is not in the history (the
 * page asks while g plays, before its own row is shown). Only the immigrants are
 * read back (a restart needs the stagnation, which Table 2 does not hold: null then).
 */
export function cloneMakeup(rescue: SeatedTrapRescue, history: readonly GenerationRecord[], g: number): CloneMakeup | null {
  const before = history[g - 2];
  if (g < 2 || !before || rescue.restartAfter > 0) return null;
  const anyStood = history.slice(0, g - 1).some((r) => r.standing > 0);
  const replaced = before.replaced.length;
  const fresh = anyStood ? 0 : Math.round(rescue.immigrantShare * replaced);
  const best = before.best - 1;
  const inTurn = parentsInTurn(rank(before.fitness), before.fitness, best, before.generation, replaced);
  const parents = new Set(inTurn.slice(fresh).map((i) => i + 1));
  return {
    clones: replaced - fresh,
    immigrants: fresh,
    parentGeneration: g - 1,
    parents: [...parents].sort((a, b) => a - b),
    parentsStand: before.fitness[best] === 0,
    ...(before.sigma === undefined ? {} : { sigma: before.sigma }),
  };
}

/** A registry entry of the paper's operators with a given rescue before the first stand. */
export function paperEntry(
  kind: PaperKind,
  rescue: SeatedTrapRescue,
  description: Omit<StrategyDescription, 'table2'>,
): StrategyEntry<PaperState> {
  const share = rescue.immigrantShare === 0.5 ? 'half' : `${Math.round(100 * rescue.immigrantShare)} %`;
  const immigrants =
    rescue.immigrantShare > 0 ? ` Until a skeleton first stands, the worse ${share} of the replaced get fresh random genomes instead.` : '';
  return {
    description: { ...description, table2: `${PAPER_TABLE2}${immigrants}` },
    resamplesEveryone: false,
    create: (settings, seed) => PaperStrategy.create({ ...settings, rescue }, seed, kind),
    fromState: (settings, state) => PaperStrategy.fromState({ ...settings, rescue }, state),
    parseState: (state, path, shape) => parsePaperState(state, path, shape, kind),
    makeup: kind === 'random' ? undefined : (history, g) => cloneMakeup(rescue, history, g),
  };
}

/** The operators exactly as the paper gives them (with this project's σ schedule, since the paper gives no σ). */
export const PAPER_STRICT: StrategyEntry<PaperState> = paperEntry('paper-strict', NO_RESCUE, {
  label: 'paper-strict',
  choice: "the paper's operators, strict",
  summary:
    "The paper's operators exactly (section 3): the best and every standing skeleton pass on unchanged (⊙), the worst of the rest are replaced by clones of the best (⋈) mutated with Gaussian noise (⊗); a run can stay on its seat for good.",
  sigma: 'the mutation σ before any skeleton stands (it narrows after the first stand)',
});

/** The paper's operators in the registry, with the rescue before the first stand (PAPER_RESCUE). */
export const PAPER: StrategyEntry<PaperState> = paperEntry('paper', PAPER_RESCUE, {
  label: 'paper',
  choice: "the paper's operators",
  summary:
    "The paper's operators (section 3): the best and every standing skeleton pass on unchanged (⊙), the worst of the rest are replaced by clones of the best (⋈) mutated with Gaussian noise (⊗); until a skeleton first stands, the worse half of the replaced get fresh random genomes instead (random immigrants: this project's rescue from the seat).",
  sigma: 'the mutation σ before any skeleton stands (it narrows after the first stand)',
});
