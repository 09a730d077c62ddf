/**
 * `npm run evolve -- --seed N --population N --max-generations N [--sigma X] [--replace N|all]
 *  [--propagation subtree|bone] [--zero-forces] [--engine auto|scalar|simd] [--out run.json] [--bvh F] [--glb F] [--trim] …`
 * Runs the paper's evolution headless and prints one Table 2 row per generation.
 */
import { readFileSync } from 'node:fs';
import { EvaluationError, RunFileError, checkEngineRuns, errorMessage, parseRunFile, runEvolution } from '../core/run';
import type { EngineBuild, Evaluator, RunResult } from '../core/run';
import { createCliEvaluator, defaultWorkerCount, engineFor, runtimeHasSimd, poolSetup } from './nodePool';
import { QueueEvaluator, createQueueEvaluator } from './queueEvaluator';
import {
  ENGINE_OPTION,
  OutputError,
  SLOW_STRATEGIES,
  UsageError,
  checkOutputPath,
  describeOptions,
  describeOutputFailure,
  parseArgs,
  parseCount,
  parseEngineOption,
  parseWorkers,
  runMain,
  writeOutput,
} from './args';
import { formatGenerationRow, formatSummary } from './format';
import type { OptionSpec } from './args';
import { recordExportMotion } from '../worker/recordMotion';
import { writeBvh } from '../export/bvh';
import { writeGlb } from '../export/glb';
import { DEFAULT_KEEP_STILL_SECONDS, trimStillTail } from '../export/trim';

const SETTINGS = [
  'seed',
  'population',
  'max-generations',
  'sigma',
  'replace',
  'propagation',
  'strategy',
  'task',
  'strength',
  'zero-forces',
];
const EXTRA: OptionSpec[] = [
  { name: 'out', kind: 'value', value: 'file', description: 'write the run as JSON to this file' },
  {
    name: 'resume',
    kind: 'value',
    value: 'file',
    description: 'continue a run saved with --out (its settings; --max-generations may raise the limit)',
  },
  {
    name: 'queue',
    kind: 'value',
    value: 'redis://HOST:PORT[/DB]',
    description: 'send each evaluation as a job to Redis, served by `npm run worker` processes, instead of the local pool (--workers)',
  },
  { ...ENGINE_OPTION, description: `${ENGINE_OPTION.description}; --resume uses the build the run was made with` },
  { name: 'quiet', kind: 'switch', description: 'print only the final summary' },
  {
    name: 'workers',
    kind: 'value',
    value: 'integer 1..64',
    default: 'the number of cores',
    description: 'physics worker threads (1 = in-process)',
  },
  {
    name: 'bvh',
    kind: 'value',
    value: 'file.bvh',
    description: "write the chosen skeleton's motion (seated start to rest) as BVH to this file (rotations Z Y X, continuous curves)",
  },
  { name: 'glb', kind: 'value', value: 'file.glb', description: "write the chosen skeleton's motion as binary glTF to this file" },
  {
    name: 'export-skeleton',
    kind: 'value',
    value: 'integer 1..population',
    default: 'the best of the last generation',
    description: 'skeleton whose motion --bvh/--glb write',
  },
  { name: 'fps', kind: 'value', value: '30|60', default: '30', description: 'frames per second of the exported motion' },
  { name: 'with-intro', kind: 'switch', description: 'start the exported motion with the lying-to-seated intro' },
  {
    name: 'trim',
    kind: 'switch',
    description: `end the exported motion ${DEFAULT_KEEP_STILL_SECONDS} s after the last movement (drops the still tail the rest rule waits through)`,
  },
  {
    name: 'hold',
    kind: 'value',
    value: 'seconds',
    default: '0',
    description: 'the exported motion goes on this long past the end of the evaluation, simulated on with no new impulse',
  },
];
/** Options that name a file the command writes, with the extension it must have (if any): checked before anything is simulated. */
const OUTPUTS: readonly (readonly [string, string | undefined])[] = [
  ['out', undefined],
  ['bvh', '.bvh'],
  ['glb', '.glb'],
];
const USAGE = `usage: npm run evolve -- [options]\n${describeOptions(SETTINGS, EXTRA)}\n\n${SLOW_STRATEGIES}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), SETTINGS, EXTRA);
  let s = args.settings;
  let resume: RunResult | undefined;
  const resumePath = args.values.get('resume');
  if (resumePath) {
    let text: string;
    try {
      text = readFileSync(resumePath, 'utf8');
    } catch (e) {
      throw new UsageError(`--resume: cannot read ${resumePath} (${errorMessage(e)})`);
    }
    try {
      resume = parseRunFile(text);
    } catch (e) {
      if (e instanceof RunFileError) throw new UsageError(`--resume: ${resumePath} is not a usable run: ${e.message}`);
      throw e;
    }
    // A run replays bit for bit only on its own build: refused here, before anything is simulated.
    if (args.values.has('engine') && engineFor(parseEngineOption(args.values.get('engine'))) !== resume.engine) {
      throw new UsageError(`--engine: ${resumePath} was made with ${resume.engine}; a resumed run keeps its build (leave --engine out)`);
    }
    checkEngineRuns(resume.engine, runtimeHasSimd());
    const limit = process.argv.some((a) => a.startsWith('--max-generations')) ? s.maxGenerations : resume.settings.maxGenerations;
    s = { ...resume.settings, maxGenerations: limit };
  }
  // The stored intro ends in the floor-sit's pose: another task's start would follow it with a jump.
  const task = resume?.task ?? args.task;
  if (args.switches.has('with-intro') && !task.start.intro) {
    throw new UsageError(`--with-intro: task ${s.task} has no stored intro (it ends in the floor-sit's seated pose)`);
  }
  const engine: EngineBuild = resume?.engine ?? engineFor(parseEngineOption(args.values.get('engine')));
  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const fpsRaw = args.values.get('fps') ?? '30';
  if (fpsRaw !== '30' && fpsRaw !== '60') throw new UsageError(`--fps: expected 30 or 60, got "${fpsRaw}"`);
  const exportRaw = args.values.get('export-skeleton');
  if (exportRaw !== undefined && (!/^\d+$/.test(exportRaw) || Number(exportRaw) < 1 || Number(exportRaw) > s.populationSize)) {
    throw new UsageError(`--export-skeleton: expected a skeleton from 1 to ${s.populationSize}, got "${exportRaw}"`);
  }
  for (const [option, extension] of OUTPUTS) {
    const path = args.values.get(option);
    if (path !== undefined) checkOutputPath(option, path, extension);
  }
  const holdSeconds = parseCount(args.values.get('hold'), 'hold', 0, 0, 3600);
  const setup = poolSetup(engine, s, task);
  const queueUrl = args.values.get('queue');
  if (queueUrl !== undefined && args.values.has('workers'))
    throw new UsageError('--workers: the local pool is not used with --queue (the workers say how many evaluations they run at once)');
  const { evaluator, close } =
    queueUrl !== undefined ? await createQueueEvaluator(queueUrl, setup) : await createCliEvaluator(workers, setup);
  // Through the queue, the run's jobs are named after it and its generation (a resumed run counts on from its last).
  const runEvaluator: Evaluator = evaluator instanceof QueueEvaluator ? evaluator.forRun(s, resume?.history.length ?? 0) : evaluator;
  const quiet = args.switches.has('quiet');
  const started = performance.now();
  if (!quiet) {
    console.log(
      `seed ${s.seed}, ${s.populationSize} skeletons, up to ${s.maxGenerations} generations, σ ${s.sigma}, ` +
        `task ${s.task}${s.strength === 1 ? '' : `, strength ${s.strength}`}, replace ${s.replace}, propagation ${s.propagation}, strategy ${s.strategy}${s.zeroForces ? ', zero forces' : ''}, engine ${engine}` +
        (evaluator instanceof QueueEvaluator ? `, through the queue at ${evaluator.shownAddress}` : ''),
    );
  }
  if (resume && !quiet) {
    for (const record of resume.history) console.log(formatGenerationRow(record, s.populationSize));
  }
  // The run as of its last finished generation: what --out gets if an evaluation fails.
  const soFar: { last: { readonly generation: number; readonly result: () => RunResult } | null } = { last: null };
  let result: RunResult;
  try {
    result = await runEvolution(s, runEvaluator, {
      task,
      resume,
      onGeneration: ({ record, result: snapshot }) => {
        soFar.last = { generation: record.generation, result: snapshot };
        if (!quiet) console.log(formatGenerationRow(record, s.populationSize));
      },
    });
  } catch (e) {
    const out = args.values.get('out');
    if (e instanceof EvaluationError && out !== undefined && soFar.last !== null) {
      // Saved so that the run goes on with --resume once the cause is fixed; the error stays the command's answer.
      const { generation, result: snapshot } = soFar.last;
      const written = writeOutput(out, `${JSON.stringify(snapshot(), null, 1)}\n`);
      process.stderr.write(
        written.path
          ? `wrote the run up to generation ${generation} to ${written.path} (continue it with --resume)\n`
          : `${describeOutputFailure('out', out, written, 'the run so far')}\n`,
      );
    }
    throw e;
  }
  const seconds = (performance.now() - started) / 1000;
  console.log(formatSummary(result, seconds));
  // The run first: it is what took the time. A file that cannot be written where asked goes
  // next to it or to the temp directory, and the command says so and exits 1 at the end.
  const failures: string[] = [];
  const save = (option: string, path: string, data: string | Uint8Array, what: string, note = '') => {
    const written = writeOutput(path, data);
    if (written.failure === undefined) console.log(`wrote ${path}${note}`);
    else failures.push(describeOutputFailure(option, path, written, what));
  };
  const out = args.values.get('out');
  if (out) save('out', out, `${JSON.stringify(result, null, 1)}\n`, 'the run');
  const bvh = args.values.get('bvh');
  const glb = args.values.get('glb');
  if (bvh || glb) {
    const last = result.history[result.history.length - 1]!;
    const which = exportRaw !== undefined ? Number(exportRaw) : last.best;
    const genome = result.genomes[result.genomes.length - 1]![which - 1]!;
    const fps = Number(fpsRaw) as 30 | 60;
    const recorded = await recordExportMotion(evaluator, genome, { fps, withIntro: args.switches.has('with-intro'), holdSeconds });
    const motion = args.switches.has('trim') ? trimStillTail(recorded) : recorded;
    const trimmed = recorded.frames.length - motion.frames.length;
    const what =
      `skeleton ${which}, ${motion.frames.length} frames at ${fpsRaw} fps${holdSeconds ? `, held ${holdSeconds} s past the evaluation` : ''}` +
      (args.switches.has('trim') ? `, ${trimmed} still frames trimmed` : '');
    if (bvh) save('bvh', bvh, writeBvh(motion), 'the BVH', `: ${what} (offsets in centimetres)`);
    if (glb) save('glb', glb, new Uint8Array(await writeGlb(motion)), 'the glTF', `: ${what} (metres)`);
  }
  await close();
  if (failures.length) throw new OutputError(failures.join('; '));
});
