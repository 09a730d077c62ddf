/**
 * Command-line parsing shared by the CLI entry points: `--name value` pairs and boolean
 * switches, validated through the core's setting specs. Errors name the option.
 */
import { closeSync, openSync, readFileSync, statSync, unlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, extname, join, resolve } from 'node:path';
import type { EngineChoice, RunSettings } from '../core/run';
import type { Task } from '../core/task';
import { isTaskName, parseTaskFile, taskByName } from '../core/task';
import {
  DEFAULT_SETTINGS,
  ENGINE_CHOICES,
  EngineStartError,
  EngineUnavailableError,
  EvaluationError,
  SCALAR_ENGINE,
  SIMD_ENGINE,
  SettingError,
  errorMessage,
  parseEngineChoice,
  parseSetting,
  settingValueHelp,
  specByName,
  validateSettings,
} from '../core/run';

/** Bad command-line input: printed as one line, exit code 2. */
export class UsageError extends Error {}

/**
 * A file the command was asked to write could not be written at the end (what it holds was
 * written elsewhere where possible, and the message says where): printed as one line, exit code 1.
 */
export class OutputError extends Error {}

/** A command-specific option. */
export interface OptionSpec {
  readonly name: string;
  readonly kind: 'value' | 'switch';
  readonly description: string;
  /** What the value is, for --help (`file`, `integer 1..64`, …); values only. */
  readonly value?: string;
  /** The default, for --help, when there is one. */
  readonly default?: string;
}

/**
 * Which strategies are slow, for --help: docs/optimisers.md ("Which optimiser?") measured (20 seeds, 10
 * skeletons, limit 100 evaluations) that `paper` solves in a median of 22 evaluations and
 * `random` in 38, while `es`, `cmaes` and `sep-cmaes` solved 0 to 4 of 20 and so spend the whole
 * limit: each of their runs costs about 100 evaluations at 0.28 s (docs/figures.md, "Cost": wall time per
 * evaluation on the 2-worker pool), some 4 times a `paper` run.
 */
export const SLOW_STRATEGIES =
  'Slow strategies: es, cmaes and sep-cmaes seldom bring a whole generation to standing, so their runs go on to the limit ' +
  '(about 4 times as many evaluations as paper, 2.5 times as many as random at 100 evaluations; docs/optimisers.md); ' +
  'an evaluation takes about 0.3 s of wall time on a 2-worker pool.';

/** The line after every usage error. */
export const HELP_HINT = '(run with --help for the options)';

export interface ParsedArgs {
  readonly settings: RunSettings;
  /** The task settings.task names: a shipped one, or the one `--task FILE.json` read. */
  readonly task: Task;
  readonly values: ReadonlyMap<string, string>;
  readonly switches: ReadonlySet<string>;
}

/**
 * A task file (`--task FILE.json`): its JSON checked field by field (docs/tasks.md); a file that
 * cannot be read, is not a task or takes a shipped task's name is a UsageError saying so.
 */
export function readTaskFile(path: string): Task {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new UsageError(`--task: cannot read ${path} (${errorMessage(e)})`);
  }
  let task: Task;
  try {
    task = parseTaskFile(text);
  } catch (e) {
    throw new UsageError(`--task: ${path} is not a usable task: ${errorMessage(e)}`);
  }
  if (isTaskName(task.name)) {
    throw new UsageError(`--task: ${path} names its task "${task.name}", a shipped task's name; give it a name of its own`);
  }
  return task;
}

/**
 * Parses argv. `settingNames` are the core settings this command accepts (flag names as in
 * SETTING_SPECS); `extra` are command-specific options.
 */
export function parseArgs(
  argv: readonly string[],
  settingNames: readonly string[],
  extra: readonly OptionSpec[],
  defaults: Partial<RunSettings> = {},
): ParsedArgs {
  let settings: RunSettings = { ...DEFAULT_SETTINGS, ...defaults };
  let fileTask: Task | null = null;
  const values = new Map<string, string>();
  const switches = new Set<string>();
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i]!;
    if (!arg.startsWith('--')) throw new UsageError(`unexpected argument "${arg}" (options start with --)`);
    const eq = arg.indexOf('=');
    const name = arg.slice(2, eq >= 0 ? eq : undefined);
    const inline = eq >= 0 ? arg.slice(eq + 1) : undefined;
    const takeValue = (): string => {
      if (inline !== undefined) return inline;
      const next = argv[i + 1];
      if (next === undefined || next.startsWith('--')) throw new UsageError(`--${name} needs a value`);
      i++;
      return next;
    };
    const spec = settingNames.includes(name) ? specByName(name) : undefined;
    if (spec?.key === 'task' && /\.json$/i.test(inline ?? argv[i + 1] ?? '')) {
      fileTask = readTaskFile(takeValue());
      settings = { ...settings, task: fileTask.name };
      continue;
    }
    if (spec?.value.kind === 'switch') {
      settings = { ...settings, [spec.key]: true };
      continue;
    }
    if (spec) {
      try {
        settings = { ...settings, [spec.key]: parseSetting(spec, takeValue()) };
      } catch (e) {
        if (e instanceof SettingError) throw new UsageError(`--${e.message}`);
        throw e;
      }
      continue;
    }
    const option = extra.find((o) => o.name === name);
    if (!option) throw new UsageError(`unknown option --${name}`);
    if (option.kind === 'switch') switches.add(name);
    else values.set(name, takeValue());
  }
  try {
    validateSettings(settings);
  } catch (e) {
    if (e instanceof SettingError) throw new UsageError(`--${e.message}`);
    throw e;
  }
  return { settings, task: fileTask ?? taskByName(settings.task), values, switches };
}

/**
 * Runs a CLI main: a usage error prints its one-line message and a pointer to --help and exits
 * with code 2; an engine that cannot start or an evaluation that fails prints its one-line
 * message and exits with code 1, and so does an output that could not be written (OutputError);
 * anything else (a bug) prints its stack and exits with code 1.
 */
export function runMain(usage: string, main: () => Promise<void>): void {
  const argv = process.argv.slice(2);
  if (argv.includes('--help') || argv.includes('-h')) {
    process.stdout.write(`${usage}\n`);
    return;
  }
  main().catch((e: unknown) => {
    if (e instanceof UsageError) {
      process.stderr.write(`error: ${e.message} ${HELP_HINT}\n`);
      process.exit(2);
    }
    const expected =
      e instanceof EngineStartError || e instanceof EngineUnavailableError || e instanceof EvaluationError || e instanceof OutputError;
    process.stderr.write(`error: ${!expected && e instanceof Error && e.stack ? e.stack : errorMessage(e)}\n`);
    process.exit(1);
  });
}

/**
 * Usage text for settings and extra options, one per line: the option with its value type,
 * what it does, and its default. `defaults` overrides the core defaults a command starts from.
 */
export function describeOptions(
  settingNames: readonly string[],
  extra: readonly OptionSpec[],
  defaults: Partial<RunSettings> = {},
): string {
  const options: OptionSpec[] = [];
  for (const name of settingNames) {
    const spec = specByName(name);
    if (!spec) throw new Error(`describeOptions: no setting named ${name}`);
    if (spec.value.kind === 'switch') {
      options.push({ name, kind: 'switch', description: spec.description });
      continue;
    }
    const value = { ...DEFAULT_SETTINGS, ...defaults }[spec.key];
    options.push({ name, kind: 'value', description: spec.description, value: settingValueHelp(spec), default: String(value) });
  }
  options.push(...extra, { name: 'help, -h', kind: 'switch', description: 'print this help and exit' });
  const heads = options.map((o) => (o.kind === 'value' ? `--${o.name} <${o.value ?? 'value'}>` : `--${o.name}`));
  const width = Math.max(...heads.map((h) => h.length)) + 2;
  return options
    .map((o, i) => `  ${heads[i]!.padEnd(width)}${o.description}${o.default !== undefined ? ` (default: ${o.default})` : ''}`)
    .join('\n');
}

/**
 * Checks, before anything is simulated, that `path` can be written: its directory exists and is
 * a directory, the path is not a directory, its name ends in `extension` when one is given (a
 * command must not write SVG into a .png), and the file can really be opened for writing: it is
 * created (and removed again, so an interrupted run leaves nothing behind) or, if it exists,
 * opened for appending without changing it. Permission bits alone are not proof: /proc passes
 * them for root and still refuses every new file. A problem is a UsageError naming the option.
 */
export function checkOutputPath(option: string, path: string, extension?: string): void {
  const full = resolve(path);
  const dir = dirname(full);
  let dirStat: ReturnType<typeof statSync>;
  try {
    dirStat = statSync(dir);
  } catch {
    throw new UsageError(`--${option}: directory ${dir} does not exist`);
  }
  if (!dirStat.isDirectory()) throw new UsageError(`--${option}: ${dir} is not a directory`);
  let existed = true;
  try {
    if (statSync(full).isDirectory()) throw new UsageError(`--${option}: ${full} is a directory, not a file`);
  } catch (e) {
    if (e instanceof UsageError) throw e;
    existed = false;
  }
  if (extension !== undefined && extname(full).toLowerCase() !== extension) {
    throw new UsageError(`--${option}: writes ${extension} files only; the file name must end in ${extension}, got ${basename(full)}`);
  }
  try {
    closeSync(openSync(full, existed ? 'a' : 'wx'));
  } catch (e) {
    throw new UsageError(`--${option}: cannot write ${full} (${errorMessage(e)})`);
  }
  if (!existed) unlinkSync(full);
}

/** Where `writeOutput` put a file: the path asked for, or the fallback it used and why. */
export interface WrittenOutput {
  /** The file written, or null when no place could be written. */
  readonly path: string | null;
  /** Why the path asked for failed, when it did. */
  readonly failure?: string;
}

/**
 * Writes a file the command promised. If the path fails (checked at the start, but the disk may
 * fill or the directory go in the meantime), the same content goes next to it as
 * `name.rescued-PID.ext`, else into the OS temp directory under that name, so that a finished
 * run is never lost; `failure` then says why and `path` where it went (null if nowhere).
 */
export function writeOutput(path: string, data: string | Uint8Array): WrittenOutput {
  try {
    writeFileSync(path, data);
    return { path };
  } catch (e) {
    const failure = errorMessage(e);
    const ext = extname(path);
    const rescued = `${basename(path, ext)}.rescued-${process.pid}${ext}`;
    for (const fallback of [join(dirname(resolve(path)), rescued), join(tmpdir(), rescued)]) {
      try {
        writeFileSync(fallback, data, { flag: 'wx' });
        return { path: fallback, failure };
      } catch {
        // Try the next place.
      }
    }
    return { path: null, failure };
  }
}

/** One line about an output that could not be written where asked: what failed and where its content went. */
export function describeOutputFailure(option: string, asked: string, written: WrittenOutput, what: string): string {
  return written.path
    ? `--${option}: could not write ${asked} (${written.failure}); wrote ${what} to ${written.path} instead`
    : `--${option}: could not write ${asked} (${written.failure}), nor next to it or in ${tmpdir()}: ${what} is lost`;
}

/** Parses --workers: an integer from 1 to 64, or the default when absent. */
export function parseWorkers(raw: string | undefined, fallback: number): number {
  if (raw === undefined) return fallback;
  if (!/^\d+$/.test(raw) || Number(raw) < 1 || Number(raw) > 64) {
    throw new UsageError(`--workers: expected an integer from 1 to 64, got "${raw}"`);
  }
  return Number(raw);
}

/** The --engine option of every command that simulates. */
export const ENGINE_OPTION: OptionSpec = {
  name: 'engine',
  kind: 'value',
  value: ENGINE_CHOICES.join('|'),
  default: 'auto',
  description:
    `physics engine build: auto is ${SIMD_ENGINE} where WebAssembly SIMD validates, ` + `else ${SCALAR_ENGINE}; scalar or simd forces one`,
};

/** Parses --engine: auto (the default, when absent), scalar or simd. */
export function parseEngineOption(raw: string | undefined): EngineChoice {
  if (raw === undefined) return 'auto';
  try {
    return parseEngineChoice(raw);
  } catch (e) {
    throw new UsageError(`--engine: ${errorMessage(e)}`);
  }
}

/** Parses --seeds: a range A..B (inclusive) or a single seed. */
export function parseSeeds(raw: string): number[] {
  const m = /^(\d+)(?:\.\.(\d+))?$/.exec(raw.trim());
  if (!m) throw new UsageError(`--seeds: expected A..B or a single seed, got "${raw}"`);
  const a = Number(m[1]);
  const b = m[2] === undefined ? a : Number(m[2]);
  if (b < a) throw new UsageError(`--seeds: the range ${raw} is empty`);
  if (b - a >= 10000) throw new UsageError(`--seeds: at most 10000 seeds, got ${b - a + 1}`);
  return Array.from({ length: b - a + 1 }, (_, i) => a + i);
}

/** Parses an integer option from `min` to `max`, or the default when absent. */
export function parseCount(raw: string | undefined, name: string, fallback: number, min: number, max: number): number {
  if (raw === undefined) return fallback;
  if (!/^\d+$/.test(raw) || Number(raw) < min || Number(raw) > max) {
    throw new UsageError(`--${name}: expected an integer from ${min} to ${max}, got "${raw}"`);
  }
  return Number(raw);
}
