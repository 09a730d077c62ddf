/**
 * Saved runs: the JSON written by `npm run evolve -- --out` (and the page's save), validated
 * against its schema and version before anything uses it. Errors name what is wrong.
 */
import type { GeneBounds, Genome, GenerationRecord, Json } from '../search';
import { SchemaError, arr, bool, fail, int, num, obj, parseStrategyState, rank } from '../search';
import type { BoneName, BurstSettings, MotionIntervals } from '../body';
import { BODY_BONES, geneBounds, genomeLength } from '../body';
import type { Task } from '../task';
import { DEFAULT_TASK, FLOOR_SIT, isTaskName, parseTask, taskByName } from '../task';
import type { EvaluationOutcome, EvaluationStatus, RunResult } from './loop';
import { EVALUATION_STATUSES } from './loop';
import type { RunSettings } from './settings';
import { SETTING_SPECS, parseSetting, validateSettings } from './settings';
import { errorMessage } from './errors';
import type { EngineBuild } from './engine';
import { ENGINE_BUILDS, LEGACY_ENGINE, isEngineBuild } from './engine';

export const RUN_FORMAT_VERSION: RunResult['formatVersion'] = 9;

/**
 * Format 8 is format 9 without the task: its runs are all the paper's (`floor-sit`), bursts on
 * Table 1's active bones. It is read as that, and saved again as format 9.
 */
const TASKLESS_FORMAT = 8;

/**
 * Why files of earlier formats are refused rather than converted. Format 1 holds the impulses of
 * Eq. 1 alone, evaluated under the one fixed get-up script of earlier versions: no choice of
 * motion genes replays it, and its muscles did not weaken with speed. Format 2 holds a stance of
 * one hip flexion and one width for both legs and a rise without an order (src/core/body/motion.ts
 * now places each foot and evolves the order): its genomes could be mapped onto the new genes,
 * but the checkpoint of an evolution strategy (CMA-ES's covariance over every gene) could not,
 * and a run that cannot be continued as it was is not the same run. Format 3's genes are today's,
 * but its stances could stand with the weight over the toes, which the stance now moves the feet
 * under (STANCE_COM_REACH in motion.ts): about a fifth of random genomes (214 of 1000) decode
 * to other stances, so neither its standers nor its checkpoint mean what they meant. Formats 4
 * and 5 lack four genes (the rise's lean and its order of the legs, the stance's chest and neck;
 * src/core/body/motion.ts): a genome of theirs with those at 0 moves as it did, but a strategy's
 * checkpoint (its population, CMA-ES's mean and covariance) knows nothing of them, so the run
 * could not be continued as it was. Format 6 drew the stance's chest, neck and width from narrower
 * intervals: its genomes decode as they did, but the paper's mutation scales σ by each gene's
 * interval (Table 2), so its mutants, and with them the run, would not go on as they went.
 * Format 7's stances could stand with the weight over the heels, which the stance now moves the
 * feet back under (STANCE_COM_BEHIND in motion.ts: about one random genome in twelve, 81 of 1000), and its
 * cloning started every generation's turn among tied bests from the first of them (cloneParents
 * in paper.ts): neither its standers nor its run's continuation mean what they meant.
 */
function refusalOfFormat5(version: number): string {
  return (
    `version ${version} holds genomes without the four genes this version adds (the rise's lean and order of the legs, ` +
    "the stance's chest and neck), and its strategy's state knows nothing of them, so it cannot be continued as it was: " +
    'start a new run with the same settings'
  );
}

const EARLIER_FORMAT_REFUSALS: Readonly<Record<number, string>> = {
  1:
    'version 1 holds impulse-only genomes from before the motion genes (key poses, stance, timings); ' +
    'this version evolves the motion too and cannot replay or continue it: start a new run with the same settings',
  2:
    'version 2 holds genomes whose stance has one hip flexion and one width for both legs and whose rise has no order; ' +
    'this version places each foot and orders the rise, and cannot continue it as it was: start a new run with the same settings',
  3:
    'version 3 holds stances that could stand with the weight over the toes; this version moves such feet forward, ' +
    'so about a fifth of random genomes now decode to other stances and it cannot be replayed or continued as it was: start a new run with the same settings',
  4: refusalOfFormat5(4),
  5: refusalOfFormat5(5),
  6:
    "version 6 drew the stance's chest, neck and width from narrower intervals; this version mutates them on wider ones, " +
    'so the run would not go on as it went: start a new run with the same settings',
  7:
    'version 7 holds stances that could stand with the weight over the heels; this version moves such feet back, ' +
    'so about one random genome in twelve (81 of 1000) now decodes to another stance, and its clones of tied bests are taken in another turn, ' +
    'so it cannot be replayed or continued as it was: start a new run with the same settings',
};

/** A run file that does not fit the schema (or is not JSON); the message names the field. */
export { SchemaError as RunFileError };

function settingsOf(v: Json, version: number): RunSettings {
  const given = obj(v, 'settings');
  const o = version === TASKLESS_FORMAT ? { ...given, task: given.task ?? DEFAULT_TASK, strength: given.strength ?? 1 } : given;
  const out: Record<string, unknown> = {};
  for (const spec of SETTING_SPECS) {
    const raw = o[spec.key];
    if (raw === undefined) fail(`settings.${spec.key}`, 'missing');
    if (spec.value.kind === 'switch') {
      out[spec.key] = bool(raw, `settings.${spec.key}`);
      continue;
    }
    // A task is named here and given as data in the file's `task` (taskOf checks the two agree).
    if (spec.key === 'task') {
      if (typeof raw !== 'string' || raw === '') fail('settings.task', `expected a task's name, got ${JSON.stringify(raw)}`);
      out.task = raw;
      continue;
    }
    try {
      out[spec.key] = parseSetting(spec, String(raw));
    } catch (e) {
      fail(`settings.${spec.key}`, errorMessage(e));
    }
  }
  try {
    return validateSettings(out as unknown as RunSettings);
  } catch (e) {
    fail('settings', errorMessage(e));
  }
}

/**
 * The file's task, as data: a task file's, or a shipped task's, which must be as this version
 * ships it (another version's chair would not replay the run). Format 8 runs are the floor-sit's.
 */
function taskOf(v: Json, version: number, name: string): Task {
  if (version === TASKLESS_FORMAT) return FLOOR_SIT;
  if (v === undefined) fail('task', 'missing');
  let task: Task;
  try {
    task = parseTask(v);
  } catch (e) {
    // parseTask names the field within the task ("seat.height: ..."); here it is within the file.
    const message = errorMessage(e);
    throw new SchemaError(message.startsWith('task:') ? message : `task.${message}`);
  }
  if (task.name !== name) fail('task.name', `"${task.name}" differs from settings.task "${name}"`);
  if (isTaskName(name) && JSON.stringify(task) !== JSON.stringify(taskByName(name))) {
    fail('task', `differs from the shipped task ${name} of this version: the run cannot be replayed or continued as it was`);
  }
  return isTaskName(name) ? taskByName(name) : task;
}

/** The burst's sites, which are its task's: the genome's impulse genes are laid out by them. */
function sitesOf(v: Json, task: Task): readonly BoneName[] {
  const sites = arr(v, 'burst.sites').map((x, i) => {
    if (typeof x !== 'string') fail(`burst.sites[${i}]`, `expected a bone name, got ${JSON.stringify(x)}`);
    return x;
  });
  const expected = task.burstSites;
  if (sites.length !== expected.length || sites.some((name, i) => name !== expected[i])) {
    fail('burst.sites', `${JSON.stringify(sites)} are not the sites of task ${task.name} (${JSON.stringify(expected)})`);
  }
  return expected;
}

/** The burst's motion-gene intervals, which are its task's (absent when the task has none of its own). */
function motionIntervalsOf(v: Json, task: Task): { motionIntervals?: MotionIntervals } {
  const expected = task.motionIntervals;
  const own = Object.keys(expected).length > 0;
  if (v === undefined) {
    if (own) fail('burst.motionIntervals', `missing: task ${task.name} has its own motion-gene intervals`);
    return {};
  }
  if (JSON.stringify(v) !== JSON.stringify(expected))
    fail('burst.motionIntervals', `are not the motion-gene intervals of task ${task.name} (${JSON.stringify(expected)})`);
  return own ? { motionIntervals: expected } : {};
}

/** A genome whose every gene lies in its feasible interval [α_j, β_j] (of the file's burst). */
function genomeOf(v: Json, path: string, bounds: GeneBounds): Genome {
  return arr(v, path, bounds.min.length).map((x, i) => {
    const gene = num(x, `${path}[${i}]`);
    const lo = bounds.min[i]!;
    const hi = bounds.max[i]!;
    if (gene < lo || gene > hi) fail(`${path}[${i}]`, `${gene} is outside its interval [${lo}, ${hi}]`);
    return gene;
  });
}

/**
 * Checks that a Table 2 row agrees with its own Ψ: `standing` counts the Ψ = 0, `best` is the
 * first and `worst` the last of the ranking every strategy uses (`rank`: Ψ ascending, ties to
 * the lower index first).
 */
function checkRecordAgreesWithFitness(r: GenerationRecord, path: string): void {
  const psi = (skeleton: number) => r.fitness[skeleton - 1]!;
  const standing = r.fitness.filter((f) => f === 0).length;
  if (r.standing !== standing) fail(`${path}.standing`, `${r.standing} differs from the fitness, in which ${standing} stand`);
  const ranking = rank(r.fitness).map((i) => i + 1);
  const first = ranking[0]!;
  if (r.best !== first) {
    const why =
      psi(first) === psi(r.best)
        ? `has the same Ψ ${psi(first)} and the lower index, which ranks first`
        : `has Ψ ${psi(first)} < ${psi(r.best)}`;
    fail(`${path}.best`, `skeleton ${r.best} is not the best (skeleton ${first} ${why})`);
  }
  const last = ranking[ranking.length - 1]!;
  if (r.worst !== last) {
    const why =
      psi(last) === psi(r.worst)
        ? `has the same Ψ ${psi(last)} and the higher index, which ranks last`
        : `has Ψ ${psi(last)} > ${psi(r.worst)}`;
    fail(`${path}.worst`, `skeleton ${r.worst} is not the worst (skeleton ${last} ${why})`);
  }
}

function outcomeOf(v: Json, path: string): EvaluationOutcome {
  const o = obj(v, path);
  const status = o.status as EvaluationStatus;
  if (!EVALUATION_STATUSES.includes(status)) fail(`${path}.status`, `unknown status ${JSON.stringify(status)}`);
  return {
    fitness: num(o.fitness, `${path}.fitness`),
    status,
    seconds: num(o.seconds, `${path}.seconds`),
    bodies: arr(o.bodies, `${path}.bodies`, BODY_BONES.length).map((b, k) => {
      const body = obj(b, `${path}.bodies[${k}]`);
      const p = arr(body.position, `${path}.bodies[${k}].position`, 3).map((x, i) => num(x, `${path}.bodies[${k}].position[${i}]`));
      const r = arr(body.rotation, `${path}.bodies[${k}].rotation`, 4).map((x, i) => num(x, `${path}.bodies[${k}].rotation[${i}]`));
      return { position: [p[0]!, p[1]!, p[2]!] as const, rotation: [r[0]!, r[1]!, r[2]!, r[3]!] as const };
    }),
  };
}

function engineOf(v: Json): EngineBuild {
  if (!isEngineBuild(v)) fail('engine', `unknown engine build ${JSON.stringify(v)}; this program has ${ENGINE_BUILDS.join(' and ')}`);
  return v;
}

/** Checks a parsed run file and returns it typed; throws a RunFileError naming the field. */
export function validateRunFile(value: Json): RunResult {
  const o = obj(value, 'file');
  if (o.formatVersion === undefined) fail('formatVersion', 'missing: this is not a stand-up run file');
  const version = num(o.formatVersion, 'formatVersion');
  if (version > RUN_FORMAT_VERSION) fail('formatVersion', `version ${version} is newer than this program reads (${RUN_FORMAT_VERSION})`);
  const refusal = EARLIER_FORMAT_REFUSALS[version];
  if (refusal) fail('formatVersion', refusal);
  if (version !== RUN_FORMAT_VERSION && version !== TASKLESS_FORMAT) fail('formatVersion', `unknown version ${version}`);
  // Absent in files saved before the build was recorded: they were all made with LEGACY_ENGINE.
  const engine: EngineBuild = o.engine === undefined ? LEGACY_ENGINE : engineOf(o.engine);
  const settings = settingsOf(o.settings, version);
  const n = settings.populationSize;
  if (int(o.seed, 'seed', 0, 0xffffffff) !== settings.seed) fail('seed', 'differs from settings.seed');
  if (int(o.populationSize, 'populationSize', 2, 1000) !== n) fail('populationSize', 'differs from settings.populationSize');
  const task = taskOf(o.task, version, settings.task);
  const b = obj(o.burst, 'burst');
  const burst: BurstSettings = {
    count: int(b.count, 'burst.count', 1, 1000),
    interval: num(b.interval, 'burst.interval'),
    maxStart: num(b.maxStart, 'burst.maxStart'),
    impulseScale: num(b.impulseScale, 'burst.impulseScale'),
    sites: version === TASKLESS_FORMAT ? FLOOR_SIT.burstSites : sitesOf(b.sites, task),
    ...(version === TASKLESS_FORMAT ? {} : motionIntervalsOf(b.motionIntervals, task)),
  };
  const length = genomeLength(burst);
  // Zero-forces runs have intervals of width 0: every gene is 0.
  const bounds = geneBounds(burst);
  const history: GenerationRecord[] = arr(o.history, 'history').map((h, g) => {
    const path = `history[${g}]`;
    const r = obj(h, path);
    const indices = (key: string) => arr(r[key], `${path}.${key}`).map((x, i) => int(x, `${path}.${key}[${i}]`, 1, n));
    const record: GenerationRecord = {
      generation: int(r.generation, `${path}.generation`, g + 1, g + 1),
      best: int(r.best, `${path}.best`, 1, n),
      worst: int(r.worst, `${path}.worst`, 1, n),
      replaced: indices('replaced'),
      passed: indices('passed'),
      fitness: arr(r.fitness, `${path}.fitness`, n).map((x, i) => num(x, `${path}.fitness[${i}]`)),
      standing: int(r.standing, `${path}.standing`, 0, n),
      ...(r.sigma === undefined ? {} : { sigma: num(r.sigma, `${path}.sigma`) }),
    };
    checkRecordAgreesWithFitness(record, path);
    return record;
  });
  if (!history.length) fail('history', 'no generation in the run');
  const genomes = arr(o.genomes, 'genomes', history.length).map((gen, g) =>
    arr(gen, `genomes[${g}]`, n).map((x, i) => genomeOf(x, `genomes[${g}][${i}]`, bounds)),
  );
  const c = obj(o.checkpoint, 'checkpoint');
  const strategy = parseStrategyState(obj(c.strategy, 'checkpoint.strategy'), 'checkpoint.strategy', settings.strategy, {
    populationSize: n,
    genes: length,
    generations: history.length,
  });
  const outcomes = arr(c.outcomes, 'checkpoint.outcomes', n).map((x, i) => outcomeOf(x, `checkpoint.outcomes[${i}]`));
  const first = o.firstStandingGeneration === null ? null : int(o.firstStandingGeneration, 'firstStandingGeneration', 1, history.length);
  const evaluations = int(o.evaluations, 'evaluations', 0, 1e12);
  // Absent in files saved before it was recorded.
  const firstEvaluations =
    o.firstStandingEvaluations === undefined || o.firstStandingEvaluations === null
      ? null
      : int(o.firstStandingEvaluations, 'firstStandingEvaluations', 1, evaluations);
  if (firstEvaluations !== null && first === null) fail('firstStandingEvaluations', 'set although firstStandingGeneration is null');
  return {
    formatVersion: RUN_FORMAT_VERSION,
    engine,
    seed: settings.seed,
    populationSize: n,
    settings,
    task,
    burst,
    solved: bool(o.solved, 'solved'),
    generations: int(o.generations, 'generations', history.length, history.length),
    firstStandingGeneration: first,
    firstStandingEvaluations: firstEvaluations,
    evaluations,
    history,
    genomes,
    final: arr(o.final, 'final', n) as RunResult['final'],
    checkpoint: { strategy, outcomes },
  };
}

/** Parses and validates the text of a run file. */
export function parseRunFile(text: string): RunResult {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new SchemaError(`file: not valid JSON (${errorMessage(e)}); is it truncated?`);
  }
  return validateRunFile(value);
}
