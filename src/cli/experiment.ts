/**
 * `npm run experiment -- --seeds A..B [--strategy paper,random,es,cmaes,sep-cmaes]
 *  [--max-evaluations N] [--replace N|all|both] [--plot FILE.svg] [--plot-x linear|log] [--json] …`
 * Runs every strategy on the same seeds with the same evaluation limit and prints, per strategy,
 * the success rate with its exact (Clopper-Pearson) 95 % interval and the median and maximum
 * evaluations to all standing and to the first stander, with bootstrap 95 % intervals (marked
 * when fewer than 5 runs got there); optionally writes the ECDF of evaluations to
 * all standing as SVG and everything as one JSON object.
 *
 * With --progress FILE it keeps its progress in FILE as it goes, and `--resume FILE` continues a
 * stopped or killed experiment without evaluating a finished run or generation again. A run whose
 * evaluation fails (a job a worker refuses) stops with its state saved; the other runs go on.
 */
import {
  DEFAULT_BOOTSTRAP,
  MIN_BOOTSTRAP_SAMPLE,
  EvaluationError,
  SCALAR_ENGINE,
  burstForSettings,
  errorMessage,
  motionDiversity,
  motionDiversityByBlock,
  parseSetting,
  runEvolution,
  specByName,
  summarizeGenerations,
  summarizeOutcomes,
  validateSettings,
} from '../core/run';
import type {
  BlockDiversity,
  Estimate,
  Evaluator,
  GenerationSummary,
  ExperimentSummary,
  MotionDiversity,
  RunOutcome,
  RunResult,
  RunSettings,
  SampleEstimate,
  StanderMotion,
} from '../core/run';
import type { MotionReport } from '../physics/audit';
import type { StrategyName } from '../core/search';
import { STRATEGY_DESCRIPTIONS, STRATEGY_NAMES, resamplesEveryone } from '../core/search';
import type { CliEvaluator } from './nodePool';
import { QueueEvaluator, createQueueEvaluator, stalledLine, workersLine } from './queueEvaluator';
import { createCliEvaluator, defaultWorkerCount, engineFor, poolSetup } from './nodePool';
import { modelFingerprint } from './queueJobs';
import type { ExperimentProgressFile, FinishedRun, RunKey } from './experimentProgress';
import { ProgressFileError, ProgressWriter, readProgressFile, runKeyText } from './experimentProgress';
import type { OptionSpec } from './args';
import {
  ENGINE_OPTION,
  OutputError,
  SLOW_STRATEGIES,
  UsageError,
  checkOutputPath,
  describeOptions,
  describeOutputFailure,
  parseArgs,
  parseEngineOption,
  parseSeeds,
  parseWorkers,
  runMain,
  writeOutput,
} from './args';
import { ecdfSvg } from './ecdfPlot';
import { existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { ArmProgress } from './progress';
import { EvaluationRate, ProgressLine, estimateRemainingSeconds, formatExperimentProgress } from './progress';

/**
 * Runs at once through the queue unless --concurrent-runs says: a run's generation is about nine
 * evaluations, so 16 runs keep about 140 evaluations in flight, enough for every core of a few
 * machines (docs/command-line.md, "Running across machines").
 */
const QUEUE_CONCURRENT_RUNS = 16;
const SETTINGS = ['population', 'max-generations', 'sigma', 'propagation', 'task', 'strength', 'zero-forces'];
const EXTRA: OptionSpec[] = [
  {
    name: 'strategy',
    kind: 'value',
    value: 'list',
    default: 'paper',
    description: `comma list of ${STRATEGY_NAMES.join(', ')}, each optionally with its own σ as name:σ, e.g. paper,cmaes:0.1; "compare" is paper,random (both get the same evaluation limit)`,
  },
  { name: 'seeds', kind: 'value', value: 'A..B|seed', default: '1..20', description: 'seed range (inclusive) or a single seed' },
  {
    name: 'max-evaluations',
    kind: 'value',
    value: 'integer',
    default: 'population × max-generations',
    description: 'evaluation limit of every run, the same for every strategy',
  },
  {
    name: 'replace',
    kind: 'value',
    value: 'integer|all|both',
    default: 'all',
    description: 'replacement rule of paper and random: a count, "all", or "both" (all and 1, reported apart)',
  },
  ENGINE_OPTION,
  {
    name: 'plot',
    kind: 'value',
    value: 'file.svg',
    description: 'write the ECDF of evaluations to all standing, one line per strategy, as SVG to this file (it must end in .svg)',
  },
  { name: 'plot-x', kind: 'value', value: 'linear|log', default: 'linear', description: 'x axis of the plot' },
  {
    name: 'runs-dir',
    kind: 'value',
    value: 'directory',
    description: 'write every run as a run file (what evolve --out writes) to this existing directory, as <strategy>-seed-<seed>.json',
  },
  { name: 'json', kind: 'switch', description: 'print the runs and the summary as one JSON object (the per-run lines go to stderr)' },
  {
    name: 'workers',
    kind: 'value',
    value: 'integer 1..64',
    default: 'the number of cores',
    description: 'physics worker threads (1 = in-process)',
  },
  {
    name: 'concurrent-runs',
    kind: 'value',
    value: 'integer 1..64',
    default: `the workers; with --queue ${QUEUE_CONCURRENT_RUNS}`,
    description: 'runs simulated at once, the workers shared out between them (the table is the same whatever it is)',
  },
  {
    name: 'queue',
    kind: 'value',
    value: 'redis://HOST:PORT[/DB]',
    description:
      'send each evaluation as a job to Redis, served by `npm run worker` processes on any machine, instead of the local pool (--workers)',
  },
  {
    name: 'progress',
    kind: 'value',
    value: 'file.json',
    description:
      "keep the experiment's progress in this new file as it goes (runs finished, and every run in progress after its last generation), so that --resume can continue it",
  },
  {
    name: 'resume',
    kind: 'value',
    value: 'file.json',
    description: `continue the experiment of this progress file with its own options (only ${'--workers, --concurrent-runs, --queue, --quiet'} may be given beside it); what was done is not evaluated again, and the tables are the uninterrupted experiment's`,
  },
  { name: 'quiet', kind: 'switch', description: 'no progress line on stderr (there is none when stderr is not a terminal either)' },
];
/** The options that say where and how the experiment runs, not what it computes: the ones --resume takes anew. */
const MACHINE_OPTIONS = ['workers', 'concurrent-runs', 'queue', 'quiet'];
/** Options that are not the experiment's own (not kept in its progress file). */
const SESSION_OPTIONS = [...MACHINE_OPTIONS, 'progress', 'resume'];
const USAGE = `usage: npm run experiment -- [options]\n${describeOptions(SETTINGS, EXTRA)}\n\n${SLOW_STRATEGIES}`;

/** The paper's claim is of runs "successful in less than 50 iterations": the generation count the report checks. */
const PAPER_GENERATIONS = 50;
/** Seeds per block of the motion diversity per block. */
const DIVERSITY_BLOCK = 10;

/** Generation limit of the experiment's runs: the evaluation limit is what ends them. */
const NO_GENERATION_LIMIT = 100000;

/** A strategy of --strategy, with its own σ when given as `name:σ`. */
interface StrategyChoice {
  readonly strategy: StrategyName;
  readonly sigma?: number;
}

/** The strategies of --strategy, in the order given, each once. */
function parseStrategies(raw: string): StrategyChoice[] {
  const items = raw === 'compare' ? ['paper', 'random'] : raw.split(',').map((s) => s.trim());
  const sigmaSpec = specByName('sigma')!;
  const choices = items.map((item): StrategyChoice => {
    const [name, sigma, extra] = item.split(':');
    if (!(STRATEGY_NAMES as readonly string[]).includes(name!) || extra !== undefined) {
      throw new UsageError(
        `--strategy: expected a comma list of ${STRATEGY_NAMES.join(', ')}, each optionally with its own σ as name:σ (or "compare"), got "${item}"`,
      );
    }
    if (sigma === undefined) return { strategy: name as StrategyName };
    try {
      return { strategy: name as StrategyName, sigma: parseSetting(sigmaSpec, sigma) as number };
    } catch (e) {
      throw new UsageError(`--strategy: ${item}: ${errorMessage(e)}`);
    }
  });
  const seen = new Set<string>();
  return choices.filter((c) => !seen.has(`${c.strategy}:${c.sigma}`) && seen.add(`${c.strategy}:${c.sigma}`));
}

function parseReplaceRules(raw: string): RunSettings['replace'][] {
  if (raw === 'both') return ['all', 1];
  try {
    return [parseSetting(specByName('replace')!, raw) as RunSettings['replace']];
  } catch (e) {
    throw new UsageError(`--${errorMessage(e)}`);
  }
}

function parseMaxEvaluations(raw: string | undefined, settings: RunSettings): number {
  if (raw === undefined) return settings.populationSize * settings.maxGenerations;
  if (!/^\d+$/.test(raw.trim())) throw new UsageError(`--max-evaluations: expected an integer, got "${raw}"`);
  const n = Number(raw);
  if (n < settings.populationSize || n > 1e9) {
    throw new UsageError(
      `--max-evaluations: must be from the population (${settings.populationSize}, the first generation evaluates every skeleton) to 1000000000, got ${n}`,
    );
  }
  return n;
}

/** One line of the report: a strategy, with the replacement rule where it applies. */
interface Arm {
  readonly label: string;
  readonly strategy: StrategyName;
  readonly replace: RunSettings['replace'];
  readonly sigma: number;
}

/** The runs' settings per arm (checked here, so that a bad combination fails before anything is simulated). */
function armsOf(choices: readonly StrategyChoice[], rules: readonly RunSettings['replace'][], base: RunSettings): Arm[] {
  const arms = choices.flatMap(({ strategy, sigma = base.sigma }) => {
    const name = `${STRATEGY_DESCRIPTIONS[strategy].label}${sigma === base.sigma ? '' : ` σ ${sigma}`}`;
    if (resamplesEveryone(strategy)) return [{ label: name, strategy, replace: 'all' as const, sigma }];
    return rules.map((replace) => ({ label: rules.length > 1 ? `${name} (replace ${replace})` : name, strategy, replace, sigma }));
  });
  for (const arm of arms) {
    try {
      validateSettings({ ...base, strategy: arm.strategy, replace: arm.replace, sigma: arm.sigma });
    } catch (e) {
      throw new UsageError(`--strategy ${arm.strategy}: ${errorMessage(e)}`);
    }
  }
  return arms;
}

function outcomeOf(r: RunResult): RunOutcome {
  return {
    seed: r.seed,
    solved: r.solved,
    evaluationsToAllStanding: r.solved ? r.evaluations : null,
    evaluationsToFirstStander: r.firstStandingEvaluations,
    evaluations: r.evaluations,
    generations: r.generations,
    standingAtEnd: r.history[r.history.length - 1]!.standing,
  };
}

function formatRun(arm: Arm, r: RunOutcome, populationSize: number, seconds: number): string {
  return [
    arm.label,
    r.seed,
    r.solved ? 'yes' : 'no',
    r.generations,
    r.evaluationsToFirstStander ?? '-',
    `${r.standingAtEnd}/${populationSize}`,
    r.evaluations,
    seconds.toFixed(1),
  ].join(' | ');
}

const round = (v: number) => String(Math.round(v));
const withInterval = (e: Estimate | null, show: (v: number) => string = round) =>
  e ? `${show(e.value)} [${show(e.interval.low)}, ${show(e.interval.high)}]` : '-';
/** A bootstrap estimate, marked `*` when too few runs made it (the table's note says what that means). */
const withBootstrapInterval = (e: SampleEstimate | null) => (e ? `${withInterval(e)}${e.fewValues ? '*' : ''}` : '-');
/** Percent to one decimal below 10 % and above 90 % (where an exact interval's ends sit, e.g. 0.1 % for 1 of 20), else whole. */
const percent = (v: number) => {
  const p = 100 * v;
  return `${(p > 0 && p < 10) || (p > 90 && p < 100) ? p.toFixed(1) : Math.round(p)} %`;
};

/** The summary table: one row per strategy. */
function formatSummary(rows: readonly { readonly arm: Arm; readonly summary: ExperimentSummary }[], maxEvaluations: number): string {
  const header =
    'strategy | success [95 % CI] | all standing: median [95 % CI] | max [95 % CI] | first stander: median [95 % CI] | max [95 % CI]';
  const lines = rows.map(({ arm, summary: s }) =>
    [
      arm.label,
      `${s.allStanding.reached}/${s.runs} ${withInterval(s.successRate, percent)}`,
      withBootstrapInterval(s.allStanding.median),
      withBootstrapInterval(s.allStanding.max),
      withBootstrapInterval(s.firstStander.median),
      withBootstrapInterval(s.firstStander.max),
    ].join(' | '),
  );
  const few = rows.some(({ summary: s }) => [s.allStanding.median, s.firstStander.median].some((e) => e?.fewValues));
  const note =
    `Evaluations to all standing (every skeleton of a generation stands) and to the first standing skeleton, over the runs that got there ` +
    `within ${maxEvaluations} evaluations; an unsolved run counts in the success rate only (in the ECDF it is censored at the limit). ` +
    `Intervals: success rate exact (Clopper-Pearson); medians and maxima percentile bootstrap, ${DEFAULT_BOOTSTRAP.resamples} resamples ` +
    `(a maximum's interval bounds it from below only).` +
    (few
      ? ` * fewer than ${MIN_BOOTSTRAP_SAMPLE} runs got there: n too small for the bootstrap interval to mean much ` +
        `(resampling so few values only recombines them, so the interval comes out too narrow).`
      : '');
  return [header, ...lines, note].join('\n');
}

const inCentimetres = (v: number | null) => (v === null ? '-' : `${(100 * v).toFixed(1)} cm`);
const inSeconds = (v: number | null) => (v === null ? '-' : `${v.toFixed(2)} s`);

/**
 * Motion diversity and naturalness over each strategy's best standers (one per seed whose last
 * generation has one): how far apart their final postures and rises are, how long their rises
 * take, how long they are in the air and what impulse they receive, and how much of their get-up
 * is statically stable, frozen and paused (docs/model.md, "Motion genes").
 */
function formatMotionDiversity(rows: readonly { readonly arm: Arm; readonly motion: MotionDiversity }[]): string {
  const header =
    'strategy | standers | final pose: median [max] | rise: median | lift: median | rise takes: min-max (span) | seat-off to upright: median | peak trunk flexion: median | hip + knee extension moments: medians | airborne: median | impulse: median | statically stable: frozen, paused | motor power bound: max';
  const lines = rows.map(({ arm, motion: m }) =>
    [
      arm.label,
      m.standers,
      `${inCentimetres(m.finalPoseMedianM)} [${inCentimetres(m.finalPoseMaxM)}]`,
      inCentimetres(m.riseMedianM),
      inCentimetres(m.liftMedianM),
      m.riseSecondsSpan === null ? '-' : `${inSeconds(m.riseSecondsMin)}-${inSeconds(m.riseSecondsMax)} (${inSeconds(m.riseSecondsSpan)})`,
      inSeconds(m.seatOffToUprightMedianSeconds),
      m.peakTrunkFlexionMedianRad === null ? '-' : `${((m.peakTrunkFlexionMedianRad * 180) / Math.PI).toFixed(0)}°`,
      m.peakHipPlusKneeMedianNmPerKg === null
        ? '-'
        : `${m.peakHipExtensionMedianNmPerKg!.toFixed(2)} + ${m.peakKneeExtensionMedianNmPerKg!.toFixed(2)} (${m.peakHipPlusKneeMedianNmPerKg.toFixed(2)} together) N m/kg`,
      inSeconds(m.airborneMedianSeconds),
      m.impulseMedianNs === null ? '-' : `${m.impulseMedianNs.toFixed(0)} N s`,
      m.staticStabilityShare === null ? '-' : `${percent(m.staticStabilityShare)}, ${percent(m.pausedStabilityShare!)}`,
      m.peakMotorPowerBoundW === null ? '-' : `${(m.peakMotorPowerBoundW / 1000).toFixed(2)} kW`,
    ].join(' | '),
  );
  const note =
    'Motion diversity over the best stander of each seed: pairwise RMS distance of the trunk, head and leg joints relative to the pelvis ' +
    '(heading frame, arms left out) at the end, over 1.5 s of the rise from where the muscles begin it (the crouch held, both feet flat), ' +
    'and over 1.5 s of the lift from where the hip centre first passes 0.5 m (the bursts lifting the body, then the crouch); rise takes: ' +
    'from that first pass to the hips at their final height; seat-off to upright: from the hip centre first 2 cm above its start ' +
    '(from a chair, the thighs leaving the seat) to the hips at their final height; peak trunk flexion: the largest angle from the ' +
    'vertical of the line from the hip centre to the base of the neck; hip + knee extension moments: from seat-off to upright, the ' +
    "larger leg's peak hip and knee extension moments of the muscles' motors and the peak of the two in one leg at once (together), " +
    'per kg of body mass; ' +
    'airborne: time with no part touching the ground; statically stable: share of the points every 0.25 s of the get-up at which ' +
    'frozen muscle targets hold the body still for 3 s (frozen), and at which the motion paused there (its key poses held, from the ' +
    'crouch on the balance reflex balancing) comes to rest within 3 s, its hips less than 10 cm lower (paused).';
  return [header, ...lines, note].join('\n');
}

/**
 * Wall time per physics evaluation: the whole experiment's (its elapsed time over every evaluation,
 * the figure that tells how long a table takes) and, per strategy, its runs' seconds over its
 * evaluations, divided by the runs at once (which share the workers), so that it reads the same
 * whatever --concurrent-runs is. It moves with the machine's load: compare runs made side by side.
 */
function formatWallTime(
  rows: readonly { readonly arm: Arm; readonly outcomes: readonly RunOutcome[]; readonly wallSeconds: number }[],
  elapsedSeconds: number,
  concurrentRuns: number,
  sessionEvaluations: number,
): string {
  const evaluationsOf = (outcomes: readonly RunOutcome[]) => outcomes.reduce((sum, o) => sum + o.evaluations, 0);
  const parts = rows.map(({ arm, outcomes, wallSeconds }) => {
    const evaluations = evaluationsOf(outcomes);
    const perEvaluation = evaluations > 0 ? `${(wallSeconds / concurrentRuns / evaluations).toFixed(3)} s` : '-';
    return `${arm.label} ${perEvaluation} (${evaluations} evaluations)`;
  });
  const overall = sessionEvaluations > 0 ? `${(elapsedSeconds / sessionEvaluations).toFixed(3)} s` : '-';
  return (
    `wall time per evaluation: ${overall} overall (${sessionEvaluations} evaluations in ${elapsedSeconds.toFixed(1)} s` +
    `${concurrentRuns > 1 ? `, ${concurrentRuns} runs at once` : ''}); ${parts.join('; ')}`
  );
}

/** Generations to all standing per strategy: how many runs got there within the paper's 50, the median, 95th percentile and maximum, and a histogram. */
function formatGenerations(rows: readonly { readonly arm: Arm; readonly generations: GenerationSummary }[]): string {
  const header = `strategy | solved | within ${PAPER_GENERATIONS} generations | generations: median | 95th percentile | max | histogram (solved runs per ${rows[0]?.generations.binWidth ?? 5} generations)`;
  const show = (v: number | null) => (v === null ? '-' : String(Math.round(v * 10) / 10));
  const lines = rows.map(({ arm, generations: g }) => {
    const bins = g.histogram.map((count, k) => `${k * g.binWidth + 1}-${(k + 1) * g.binWidth}: ${count}`).join(', ');
    return [
      arm.label,
      `${g.solved}/${g.runs}`,
      `${g.solvedWithinLimit}/${g.runs}`,
      show(g.median),
      show(g.p95),
      show(g.max),
      bins || '-',
    ].join(' | ');
  });
  return [
    header,
    ...lines,
    `The paper: "several executions for this problem, all successful in less than ${PAPER_GENERATIONS} iterations".`,
  ].join('\n');
}

/** Motion diversity per block of DIVERSITY_BLOCK seeds: the floors must hold on every block, not only over all seeds. */
function formatBlocks(rows: readonly { readonly arm: Arm; readonly blocks: readonly BlockDiversity[] }[]): string {
  const header = `strategy | seeds | standers | final pose: median | rise: median | lift: median`;
  const lines = rows.flatMap(({ arm, blocks }) =>
    blocks.map((b) =>
      [
        arm.label,
        `${b.firstSeed}..${b.lastSeed}`,
        b.standers,
        inCentimetres(b.finalPoseMedianM),
        inCentimetres(b.riseMedianM),
        inCentimetres(b.liftMedianM),
      ].join(' | '),
    ),
  );
  return [header, ...lines].join('\n');
}

/** How many runs at once: an integer from 1, or by default the workers (each run on its own worker). */
function parseConcurrentRuns(raw: string | undefined, workers: number): number {
  if (raw === undefined) return workers;
  if (!/^\d+$/.test(raw.trim()) || Number(raw) < 1 || Number(raw) > 64) {
    throw new UsageError(`--concurrent-runs: expected an integer from 1 to 64, got "${raw}"`);
  }
  return Number(raw);
}

/** The command line cut into options, each with its tokens (`--name value`, `--name=value` or a switch). */
function optionTokens(argv: readonly string[]): { readonly name: string; readonly tokens: readonly string[] }[] {
  const options: { name: string; tokens: string[] }[] = [];
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i]!;
    const eq = arg.indexOf('=');
    const name = arg.slice(2, eq >= 0 ? eq : undefined);
    const isSwitch = specByName(name)?.value.kind === 'switch' || EXTRA.some((o) => o.name === name && o.kind === 'switch');
    const tokens = [arg];
    if (eq < 0 && !isSwitch && argv[i + 1] !== undefined && !argv[i + 1]!.startsWith('--')) tokens.push(argv[++i]!);
    options.push({ name, tokens });
  }
  return options;
}

/**
 * The command line to run: as given, or with --resume the progress file's options and the
 * machine options given now. Anything else given beside --resume is refused: the resumed
 * experiment is the one the file began.
 */
function commandLine(argv: readonly string[]): {
  readonly argv: readonly string[];
  readonly resumed: ExperimentProgressFile | null;
  readonly resumePath: string | null;
} {
  const options = optionTokens(argv);
  const resumeOption = options.find((o) => o.name === 'resume');
  if (resumeOption === undefined) return { argv, resumed: null, resumePath: null };
  const path = parseArgs(resumeOption.tokens, [], EXTRA).values.get('resume')!;
  const other = options.find((o) => !MACHINE_OPTIONS.includes(o.name) && o.name !== 'resume');
  if (other !== undefined) {
    throw new UsageError(
      `--${other.name}: a resumed experiment keeps the options it began with (those in ${path}); only --${MACHINE_OPTIONS.join(', --')} may be given beside --resume`,
    );
  }
  let resumed: ExperimentProgressFile;
  try {
    resumed = readProgressFile(path);
  } catch (e) {
    if (e instanceof ProgressFileError) throw new UsageError(`--resume: ${e.message}`);
    throw e;
  }
  return { argv: [...resumed.arguments, ...options.flatMap((o) => (o.name === 'resume' ? [] : o.tokens))], resumed, resumePath: path };
}

runMain(USAGE, async () => {
  const { argv, resumed, resumePath } = commandLine(process.argv.slice(2));
  const args = parseArgs(argv, SETTINGS, EXTRA);
  const seeds = parseSeeds(args.values.get('seeds') ?? '1..20');
  const base = args.settings;
  const arms = armsOf(
    parseStrategies(args.values.get('strategy') ?? 'paper'),
    parseReplaceRules(args.values.get('replace') ?? 'all'),
    base,
  );
  const maxEvaluations = parseMaxEvaluations(args.values.get('max-evaluations'), args.settings);
  const plotX = args.values.get('plot-x') ?? 'linear';
  if (plotX !== 'linear' && plotX !== 'log') throw new UsageError(`--plot-x: expected linear or log, got "${plotX}"`);
  const plot = args.values.get('plot');
  if (plot !== undefined) checkOutputPath('plot', plot, '.svg');
  const runsDir = args.values.get('runs-dir');
  const runFileName = (arm: Arm, seed: number) =>
    join(runsDir!, `${arm.label.toLowerCase().replace(/[^a-z0-9.]+/g, '-')}-seed-${seed}.json`);
  // Checked before anything is simulated, as every output is: the directory must take a new file.
  if (runsDir !== undefined) checkOutputPath('runs-dir', runFileName(arms[0]!, seeds[0]!), '.json');
  const progressPath = args.values.get('progress');
  if (progressPath !== undefined) {
    if (existsSync(progressPath)) {
      throw new UsageError(`--progress: ${progressPath} exists; continue its experiment with --resume ${progressPath}, or give a new file`);
    }
    checkOutputPath('progress', progressPath, '.json');
  }
  const json = args.switches.has('json');
  const progress = new ProgressLine(process.stderr.isTTY === true && !args.switches.has('quiet'));
  const print = (line: string) => {
    progress.clear();
    if (json) process.stderr.write(`${line}\n`);
    else console.log(line);
  };
  const engine = engineFor(parseEngineOption(args.values.get('engine')));
  const model = modelFingerprint(burstForSettings(base, undefined, args.task), base.propagation, args.task, base.strength);
  if (resumed && resumed.model !== model) {
    throw new UsageError(
      `--resume: ${resumePath} was made by a version of this project with another model (fingerprint ${resumed.model}, this one's ${model}): its runs would not continue as they began`,
    );
  }
  // The experiment's own options, the build made explicit (auto could choose another elsewhere).
  const experimentArguments = [
    ...optionTokens(argv).flatMap((o) => (SESSION_OPTIONS.includes(o.name) || o.name === 'engine' ? [] : o.tokens)),
    '--engine',
    engine === SCALAR_ENGINE ? 'scalar' : 'simd',
  ];
  const saved = new ProgressWriter(
    resumePath ?? progressPath ?? null,
    { arguments: experimentArguments, engine, model },
    resumed ?? undefined,
  );
  const queueUrl = args.values.get('queue');
  if (queueUrl !== undefined && args.values.has('workers'))
    throw new UsageError('--workers: the local pool is not used with --queue (the workers say how many evaluations they run at once)');
  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const runs = arms.length * seeds.length;
  const concurrentRuns = Math.min(
    runs,
    parseConcurrentRuns(args.values.get('concurrent-runs'), queueUrl === undefined ? workers : QUEUE_CONCURRENT_RUNS),
  );
  const setup = poolSetup(engine, base, args.task);
  // Through the queue every run sends its jobs, named after it, to the one queue. Locally each run at
  // once gets its own evaluator, the workers shared out between them: a run's generation waits for
  // its slowest skeleton, so runs side by side keep every worker busy.
  const queue = queueUrl === undefined ? null : await createQueueEvaluator(queueUrl, setup);
  const slots: { evaluator: CliEvaluator; close: () => void }[] = queue
    ? Array.from({ length: concurrentRuns }, () => ({ evaluator: queue.evaluator, close: () => {} }))
    : await Promise.all(
        Array.from({ length: concurrentRuns }, () =>
          createCliEvaluator(concurrentRuns === 1 ? workers : Math.max(1, Math.floor(workers / concurrentRuns)), setup, {
            threads: concurrentRuns > 1,
          }),
        ),
      );
  const close = async () => {
    for (const slot of slots) slot.close();
    await queue?.close();
  };
  print(
    `${arms.map((a) => a.label).join(', ')}: seeds ${seeds[0]}..${seeds[seeds.length - 1]}, task ${base.task}, strength ${base.strength}, ${base.populationSize} skeletons, at most ${maxEvaluations} evaluations per run, engine ${engine}` +
      (concurrentRuns > 1 ? `, ${concurrentRuns} runs at once` : '') +
      (queue ? `, through the queue at ${queue.evaluator.shownAddress}` : ''),
  );
  print('strategy | seed | solved | generations | first stander (evaluations) | standing | evaluations | seconds');
  // Lines for a person on stderr (whatever --json says): they are not part of the report.
  const note = (line: string) => {
    progress.clear();
    process.stderr.write(`${line}\n`);
  };
  // Workers serving: the local pool's threads, or those BullMQ sees connected to the queue.
  let connectedWorkers: number | null = queue ? null : workers;
  if (queue) {
    queue.evaluator.onWorkers = (connected, before) => {
      connectedWorkers = connected;
      note(workersLine(connected, before));
      showProgress(null, null);
    };
    queue.evaluator.onStalled = (jobId) => note(stalledLine(jobId));
  }
  const began = performance.now();
  const rate = new EvaluationRate();
  let runsDone = 0;
  // Evaluations simulated by this session (a resumed experiment's earlier ones are in its file).
  let sessionEvaluations = 0;
  // The progress line counts a run's generations against the generations its evaluation limit allows.
  const generationsAllowed = Math.ceil(maxEvaluations / base.populationSize);
  // Each strategy's measured cost so far (finished runs plus the runs in progress), for the estimate.
  const costs: ArmProgress[] = arms.map(() => ({ runs: seeds.length, runsDone: 0, evaluations: 0, seconds: 0, evaluationsInProgress: 0 }));
  // The line shows the run and generation last reported; a change of workers redraws it as it was.
  let shown = { seed: seeds[0]!, generation: 0 };
  const showProgress = (seed: number | null, generation: number | null) => {
    if (seed !== null && generation !== null) shown = { seed, generation };
    const remaining = estimateRemainingSeconds(costs, maxEvaluations);
    const now = (performance.now() - began) / 1000;
    progress.show(
      formatExperimentProgress({
        runsDone,
        runs,
        seed: shown.seed,
        generation: shown.generation,
        maxGenerations: generationsAllowed,
        elapsedSeconds: now,
        // Runs side by side share the wall time the estimate adds up run by run.
        remainingSeconds: remaining === null ? null : remaining / concurrentRuns,
        workers: connectedWorkers,
        evaluationsPerSecond: rate.perSecond(now),
        concurrentRuns,
      }),
    );
  };
  type Finished = Omit<FinishedRun, 'label' | 'seed'>;
  /** A run stopped by an evaluation that failed: the error, and the generations it has (kept in the progress file). */
  interface Failed {
    readonly error: string;
    readonly generations: number;
    readonly evaluations: number;
    readonly seconds: number;
  }
  const tasks = arms.flatMap((arm, a) => seeds.map((seed) => ({ arm, a, seed, key: { label: arm.label, seed } as RunKey })));
  const finished: (Finished | null)[] = tasks.map(() => null);
  const failed: (Failed | null)[] = tasks.map(() => null);
  // What a resumed experiment had done: its finished runs are not run again, its runs in progress go on.
  const resumedFinished = new Map(resumed?.finished.map((f) => [runKeyText(f), f]));
  const resumedInProgress = new Map(resumed?.inProgress.map((r) => [runKeyText(r), r]));
  tasks.forEach((task, t) => {
    const done = resumedFinished.get(runKeyText(task.key));
    if (!done) return;
    finished[t] = done;
    runsDone++;
    const c = costs[task.a]!;
    costs[task.a] = {
      ...c,
      runsDone: c.runsDone + 1,
      evaluations: c.evaluations + done.outcome.evaluations,
      seconds: c.seconds + done.seconds,
    };
  });
  if (resumed) {
    const continuing = tasks.filter((task) => resumedInProgress.has(runKeyText(task.key))).length;
    note(
      `resuming ${resumePath}: ${runsDone} of ${runs} runs finished, ${continuing} to continue from their last generation, ${runs - runsDone - continuing} to begin`,
    );
  }
  let printed = 0;
  const printInOrder = () => {
    // The per-run lines come in the order of the runs, whichever finishes first.
    while (printed < tasks.length && (finished[printed] || failed[printed])) {
      const { arm, seed } = tasks[printed]!;
      const done = finished[printed];
      const stopped = failed[printed];
      if (done) print(formatRun(arm, done.outcome, base.populationSize, done.seconds));
      else if (stopped)
        print([arm.label, seed, 'failed', stopped.generations, '-', '-', stopped.evaluations, stopped.seconds.toFixed(1)].join(' | '));
      printed++;
    }
  };
  printInOrder();
  const runTask = async (t: number, evaluator: CliEvaluator) => {
    const { arm, a, seed, key } = tasks[t]!;
    if (finished[t]) return;
    const started = performance.now();
    const settings: RunSettings = {
      ...base,
      seed,
      strategy: arm.strategy,
      replace: arm.replace,
      sigma: arm.sigma,
      maxGenerations: NO_GENERATION_LIMIT,
    };
    const before = resumedInProgress.get(runKeyText(key));
    const secondsBefore = before?.seconds ?? 0;
    // Evaluations this run has spent (a resumed run's earlier ones included), for the estimate.
    let spent = before?.run.evaluations ?? 0;
    let generations = before?.run.history.length ?? 0;
    if (spent > 0) {
      const c = costs[a]!;
      costs[a] = { ...c, evaluations: c.evaluations + spent, evaluationsInProgress: c.evaluationsInProgress + spent };
    }
    showProgress(seed, generations);
    // Through the queue, the run's jobs are named after it and its generation (a resumed run counts on from its last).
    const runEvaluator: Evaluator = evaluator instanceof QueueEvaluator ? evaluator.forRun(settings, generations) : evaluator;
    let run: RunResult;
    try {
      run = await runEvolution(settings, runEvaluator, {
        task: args.task,
        maxEvaluations,
        resume: before?.run,
        onGeneration: ({ record, evaluated, result }) => {
          spent += evaluated.length;
          sessionEvaluations += evaluated.length;
          generations = record.generation;
          const now = (performance.now() - began) / 1000;
          rate.add(evaluated.length, now);
          saved.generation({ ...key, seconds: secondsBefore + (performance.now() - started) / 1000 }, result());
          const c = costs[a]!;
          costs[a] = {
            ...c,
            evaluations: c.evaluations + evaluated.length,
            evaluationsInProgress: c.evaluationsInProgress + evaluated.length,
          };
          showProgress(seed, Math.min(record.generation, generationsAllowed));
        },
      });
    } catch (e) {
      // A job refused or answered wrongly stops this run only: its last generation stays saved.
      if (!(e instanceof EvaluationError)) throw e;
      const seconds = secondsBefore + (performance.now() - started) / 1000;
      failed[t] = { error: e.message, generations, evaluations: spent, seconds };
      const c = costs[a]!;
      costs[a] = { ...c, runs: c.runs - 1, evaluations: c.evaluations - spent, evaluationsInProgress: c.evaluationsInProgress - spent };
      if (saved.file === null) saved.saveTo(join(tmpdir(), `standup-experiment-${process.pid}.json`));
      else saved.failed();
      note(`error: ${e.message}`);
      note(
        `${runKeyText(key)} stopped after generation ${generations}, saved in ${saved.file}; the other runs go on (--resume ${saved.file} continues it once the cause is fixed)`,
      );
      printInOrder();
      return;
    }
    const outcome = outcomeOf(run);
    const seconds = secondsBefore + (performance.now() - started) / 1000;
    if (runsDir !== undefined) {
      const path = runFileName(arm, seed);
      const written = writeOutput(path, `${JSON.stringify(run, null, 1)}\n`);
      if (written.failure !== undefined) print(`warning: ${describeOutputFailure('runs-dir', path, written, 'the run')}`);
    }
    runsDone++;
    const c = costs[a]!;
    costs[a] = {
      ...c,
      runsDone: c.runsDone + 1,
      seconds: c.seconds + seconds,
      evaluations: c.evaluations - spent + outcome.evaluations,
      evaluationsInProgress: c.evaluationsInProgress - spent,
    };
    // The run's best stander (not timed: the probe is the experiment's, not the strategy's, cost).
    const last = run.history[run.history.length - 1]!;
    let motion: StanderMotion | null = null;
    if (last.fitness[last.best - 1] === 0) {
      const genome = run.genomes[run.genomes.length - 1]![last.best - 1]!;
      const [report] = (await evaluator.probe([{ genome, probe: { kind: 'motion' } }])) as MotionReport[];
      motion = { seed, ...report! };
    }
    finished[t] = { outcome, seconds, motion };
    saved.finish({ ...key, outcome, seconds, motion });
    if (saved.writeFailure !== null) note(`warning: --progress: could not write ${saved.file} (${saved.writeFailure})`);
    printInOrder();
  };
  // Ctrl-C or a kill: what is pending is written, and the file continues the experiment.
  const stopOn = (signal: NodeJS.Signals) =>
    process.once(signal, () => {
      saved.close();
      note(`stopped (${signal})${saved.file === null ? '' : `; continue with npm run experiment -- --resume ${saved.file}`}`);
      process.exit(130);
    });
  stopOn('SIGINT');
  stopOn('SIGTERM');
  let next = 0;
  await Promise.all(
    slots.map(async ({ evaluator }) => {
      while (next < tasks.length) await runTask(next++, evaluator);
    }),
  );
  saved.close();
  const failures = tasks.flatMap((task, t) => (failed[t] ? [{ ...task.key, error: failed[t]!.error }] : []));
  const rows = arms.map((arm, a) => {
    const mine = finished.filter((f, t) => f !== null && tasks[t]!.a === a) as Finished[];
    const outcomes = mine.map((f) => f.outcome);
    const motions = mine.flatMap((f) => (f.motion ? [f.motion] : []));
    return {
      arm,
      outcomes,
      summary: summarizeOutcomes(outcomes),
      generations: summarizeGenerations(outcomes, PAPER_GENERATIONS),
      wallSeconds: mine.reduce((sum, f) => sum + f.seconds, 0),
      motions,
      motion: motionDiversity(motions),
      blocks: seeds.length > DIVERSITY_BLOCK ? motionDiversityByBlock(motions, seeds, DIVERSITY_BLOCK) : [],
    };
  });
  await close();
  print('');
  if (failures.length) {
    print(
      `incomplete: ${failures.length} of ${runs} runs failed (${failures.map(runKeyText).join(', ')}); the tables count the ${runs - failures.length} that finished`,
    );
  }
  print(formatSummary(rows, maxEvaluations));
  print(formatWallTime(rows, (performance.now() - began) / 1000, concurrentRuns, sessionEvaluations));
  print('');
  print(formatGenerations(rows));
  print('');
  print(formatMotionDiversity(rows));
  if (rows.some((r) => r.blocks.length)) {
    print('');
    print(formatBlocks(rows));
  }
  let plotFailure: string | null = null;
  if (plot !== undefined) {
    const series = rows.map(({ arm, summary }) => ({
      label: `${arm.label} (${summary.allStanding.reached}/${summary.runs})`,
      points: summary.allStanding.ecdf,
    }));
    const title = `Evaluations to all standing: ${seeds.length} seeds, ${base.populationSize} skeletons`;
    const written = writeOutput(plot, ecdfSvg(series, { limit: maxEvaluations, scale: plotX, title, xLabel: 'physics evaluations' }));
    if (written.failure === undefined) print(`wrote ${plot}`);
    else plotFailure = describeOutputFailure('plot', plot, written, 'the plot');
  }
  if (json) {
    const settings = {
      populationSize: base.populationSize,
      sigma: base.sigma,
      propagation: base.propagation,
      zeroForces: base.zeroForces,
      task: base.task,
      strength: base.strength,
    };
    const report = {
      seeds,
      maxEvaluations,
      engine,
      settings,
      bootstrap: DEFAULT_BOOTSTRAP,
      ...(failures.length ? { failedRuns: failures } : {}),
      strategies: rows.map(({ arm, outcomes, summary, generations, wallSeconds, motions, motion, blocks }) => ({
        ...arm,
        summary,
        generations,
        wallSeconds,
        runs: outcomes,
        motionDiversity: motion,
        motionDiversityByBlock: blocks,
        standerMotions: motions.map(({ finalPosture: _f, risePostures: _r, liftPostures: _l, ...figures }) => figures),
      })),
    };
    console.log(JSON.stringify(report, null, 1));
  }
  if (plotFailure !== null) throw new OutputError(plotFailure);
  if (failures.length) {
    throw new EvaluationError(
      `${failures.length} of ${runs} runs failed (the errors above); their runs so far are in ${saved.file}: once the cause is fixed, npm run experiment -- --resume ${saved.file} finishes them without running the others again`,
    );
  }
});
