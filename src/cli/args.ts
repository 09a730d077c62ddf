/**
 * Command-line parsing shared by the CLI entry points: `--name value` pairs and boolean
 * switches, validated through the core's setting specs. Errors name the option.
 */
import type { RunSettings } from '../core/settings';
import { DEFAULT_SETTINGS, SettingError, specByName, validateSettings } from '../core/settings';
import { EngineStartError, EvaluationError, errorMessage } from '../core/errors';

export class UsageError extends Error {}

export interface OptionSpec {
  readonly name: string;
  readonly kind: 'value' | 'switch';
  readonly description: string;
}

export interface ParsedArgs {
  readonly settings: RunSettings;
  readonly values: ReadonlyMap<string, string>;
  readonly switches: ReadonlySet<string>;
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
    if (name === 'zero-forces' && settingNames.includes('zero-forces')) {
      settings = { ...settings, zeroForces: true };
      continue;
    }
    const spec = settingNames.includes(name) ? specByName(name) : undefined;
    if (spec) {
      try {
        settings = { ...settings, [spec.key]: spec.parse(takeValue()) };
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
  return { settings, values, switches };
}

/**
 * Runs a CLI main: a usage error prints its message and the usage and exits with code 2; an
 * engine that cannot start or an evaluation that fails prints its one-line message and exits
 * with code 1; anything else (a bug) prints its stack and exits with code 1.
 */
export function runMain(usage: string, main: () => Promise<void>): void {
  const argv = process.argv.slice(2);
  if (argv.includes('--help') || argv.includes('-h')) {
    process.stdout.write(`${usage}\n`);
    return;
  }
  main().catch((e: unknown) => {
    if (e instanceof UsageError) {
      process.stderr.write(`error: ${e.message}\n\n${usage}\n`);
      process.exit(2);
    }
    const expected = e instanceof EngineStartError || e instanceof EvaluationError;
    process.stderr.write(`error: ${!expected && e instanceof Error && e.stack ? e.stack : errorMessage(e)}\n`);
    process.exit(1);
  });
}

/** Usage text for settings and extra options, one per line. */
export function describeOptions(settingNames: readonly string[], extra: readonly OptionSpec[]): string {
  const lines: string[] = [];
  for (const name of settingNames) {
    if (name === 'zero-forces') {
      lines.push('  --zero-forces            every impulse is zero (a control: nothing may stand)');
      continue;
    }
    const spec = specByName(name);
    if (spec) lines.push(`  --${`${name} X`.padEnd(22)} ${spec.description}`);
  }
  for (const o of extra) lines.push(`  --${(o.kind === 'value' ? `${o.name} X` : o.name).padEnd(22)} ${o.description}`);
  lines.push(`  --${'help, -h'.padEnd(22)} print this help and exit`);
  return lines.join('\n');
}

/** Parses --workers: an integer from 1 to 64, or the default when absent. */
export function parseWorkers(raw: string | undefined, fallback: number): number {
  if (raw === undefined) return fallback;
  if (!/^\d+$/.test(raw) || Number(raw) < 1 || Number(raw) > 64) {
    throw new UsageError(`--workers: expected an integer from 1 to 64, got "${raw}"`);
  }
  return Number(raw);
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
