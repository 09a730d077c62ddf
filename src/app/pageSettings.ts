/**
 * The page's settings: the core run settings plus playback speed, read from and written to the
 * URL (?seed=…&population=…) and the settings panel. Two kinds: run settings (they change the
 * run: a new value means a new run) and view settings (playback speed: applied live). A bad
 * value in the URL gets a message naming the setting and falls back to its default; a bad value
 * in the panel is refused, naming the setting, and nothing changes.
 */
import type { EngineChoice, RunSettings } from '../core/run';
import {
  DEFAULT_SETTINGS,
  PAGE_SETTING_SPECS,
  SettingError,
  errorMessage,
  parseEngineChoice,
  parseSetting,
  specByName,
  validateSettings,
} from '../core/run';

/** Playback speeds, simulated seconds per wall second (0.25 and 0.5: slow motion to talk over), or skip. */
export const SPEEDS = ['0.25', '0.5', '1', '2', '4', '8', '16', 'skip'] as const;
export type Speed = (typeof SPEEDS)[number];

export interface PageSettings {
  readonly run: RunSettings;
  readonly speed: Speed;
  /**
   * "Skip the still part" (URL `skip-still`, 1 or 0; default 1): each evaluation's 5 s
   * stillness check, the end of a playback or replay where every skeleton has come to rest,
   * plays at STILLNESS_CHECK_SPEED (8×) when the playback is slower than that.
   */
  readonly skipStill: boolean;
  /** Physics workers in the pool (URL `workers`, 1 to 16; default: the number of cores). */
  readonly workers: number;
  /**
   * The engine build of new runs (URL `engine`): `auto`, the default, is the SIMD build where the
   * browser has WebAssembly SIMD, the scalar build otherwise; `scalar` or `simd` forces one. A
   * loaded run, and under `auto` the autosaved one, runs on the build that made it; a forced
   * build resumes only an autosave made on it.
   */
  readonly engine: EngineChoice;
  /**
   * Smoothed edges (URL `antialias`): `auto`, the default, multisamples (MSAA) unless the browser
   * draws WebGL in software (SwiftShader, llvmpipe: no GPU), where multisampling took half of
   * each frame at 100 skeletons; `on` or `off` forces it. Read when the page opens.
   */
  readonly antialias: AntialiasChoice;
}

export const ANTIALIAS_CHOICES = ['auto', 'on', 'off'] as const;
export type AntialiasChoice = (typeof ANTIALIAS_CHOICES)[number];

const cores = typeof navigator !== 'undefined' ? Math.min(16, Math.max(1, navigator.hardwareConcurrency || 2)) : 2;

export const DEFAULT_PAGE_SETTINGS: PageSettings = {
  run: DEFAULT_SETTINGS,
  speed: '1',
  skipStill: true,
  workers: cores,
  engine: 'auto',
  antialias: 'auto',
};

/**
 * The run settings the page reads, by URL parameter and panel field name: the core's setting
 * specs that have a page label (PAGE_SETTING_SPECS). The panel's fields are built from the same
 * specs (ui.ts), so a new run setting is one more spec in src/core/run/settings.ts.
 */
export const RUN_SETTING_NAMES: readonly string[] = PAGE_SETTING_SPECS.map((spec) => spec.name);

/** A rejected value: the setting's name and what is wrong with it. */
export interface SettingProblem {
  readonly name: string;
  readonly message: string;
}

/** Parses the run settings present in `get` over `base`; every bad value is one problem, named as `source` names it. */
function parseRunSettings(
  get: (name: string) => string | null,
  base: RunSettings,
  source: 'url' | 'panel',
): { run: RunSettings; problems: SettingProblem[] } {
  const problems: SettingProblem[] = [];
  let run: RunSettings = { ...base };
  for (const spec of PAGE_SETTING_SPECS) {
    const raw = get(spec.name);
    if (raw === null) continue;
    try {
      run = { ...run, [spec.key]: parseSetting(spec, raw, source) };
    } catch (e) {
      problems.push({ name: spec.name, message: errorMessage(e) });
    }
  }
  if (!problems.length) {
    try {
      validateSettings(run, source);
    } catch (e) {
      problems.push({ name: e instanceof SettingError ? e.setting : 'replace', message: errorMessage(e) });
    }
  }
  return { run, problems };
}

export interface ParsedPageSettings {
  readonly settings: PageSettings;
  /**
   * Test hook, URL `test-engine-failures=N` (not a setting: the panel neither shows nor writes
   * it): the first N physics workers the page starts report an engine-start failure, which
   * exercises the pool's recovery (N of 3 or more: the run stops with the error). Default 0.
   */
  readonly testEngineFailures: number;
  /**
   * Test hook, URL `test-no-simd=1` (not a setting): the page acts as a browser without
   * WebAssembly SIMD (new runs take the scalar build, a SIMD run is refused). Default false.
   */
  readonly testNoSimd: boolean;
  /** One message per rejected value, naming the setting and the default used instead. */
  readonly errors: string[];
}

/** Reads the page's settings from URL parameters; a bad value falls back to its default. */
export function parsePageSettings(get: (name: string) => string | null): ParsedPageSettings {
  const errors: string[] = [];
  const parsed = parseRunSettings(get, DEFAULT_SETTINGS, 'url');
  let run = parsed.run;
  for (const p of parsed.problems) {
    const spec = specByName(p.name)!;
    errors.push(`${p.message}; using the default ${String(DEFAULT_SETTINGS[spec.key])}`);
  }
  // A bad value is left out (its default stays); a replace count that only conflicts with
  // another setting falls back too.
  try {
    validateSettings(run);
  } catch (e) {
    if (!parsed.problems.some((p) => p.name === 'replace'))
      errors.push(`${errorMessage(e)}; using the default ${String(DEFAULT_SETTINGS.replace)}`);
    run = { ...run, replace: DEFAULT_SETTINGS.replace };
  }
  let speed: Speed = DEFAULT_PAGE_SETTINGS.speed;
  const rawSpeed = get('speed');
  if (rawSpeed !== null) {
    const checked = parseSpeed(rawSpeed);
    if (checked) speed = checked;
    else errors.push(`speed: expected one of ${SPEEDS.join(', ')}, got "${rawSpeed}"; using the default 1`);
  }
  let skipStill = DEFAULT_PAGE_SETTINGS.skipStill;
  const rawSkipStill = get('skip-still');
  if (rawSkipStill !== null) {
    if (rawSkipStill === '0' || rawSkipStill === '1') skipStill = rawSkipStill === '1';
    else errors.push(`skip-still: expected 1 or 0, got "${rawSkipStill}"; using the default 1`);
  }
  let workers = DEFAULT_PAGE_SETTINGS.workers;
  const rawWorkers = get('workers');
  if (rawWorkers !== null) {
    if (/^\d+$/.test(rawWorkers) && Number(rawWorkers) >= 1 && Number(rawWorkers) <= 16) workers = Number(rawWorkers);
    else errors.push(`workers: expected an integer from 1 to 16, got "${rawWorkers}"; using the default ${workers}`);
  }
  let testEngineFailures = 0;
  const rawFailures = get('test-engine-failures');
  if (rawFailures !== null) {
    if (/^\d+$/.test(rawFailures) && Number(rawFailures) <= 1000) testEngineFailures = Number(rawFailures);
    else errors.push(`test-engine-failures: expected an integer from 0 to 1000, got "${rawFailures}"; using 0`);
  }
  let engine: EngineChoice = DEFAULT_PAGE_SETTINGS.engine;
  const rawEngine = get('engine');
  if (rawEngine !== null) {
    try {
      engine = parseEngineChoice(rawEngine);
    } catch (e) {
      errors.push(`engine: ${errorMessage(e)}; using the default ${engine}`);
    }
  }
  let antialias: AntialiasChoice = DEFAULT_PAGE_SETTINGS.antialias;
  const rawAntialias = get('antialias');
  if (rawAntialias !== null) {
    if ((ANTIALIAS_CHOICES as readonly string[]).includes(rawAntialias)) antialias = rawAntialias as AntialiasChoice;
    else errors.push(`antialias: expected one of ${ANTIALIAS_CHOICES.join(', ')}, got "${rawAntialias}"; using the default ${antialias}`);
  }
  const testNoSimd = get('test-no-simd') === '1';
  return { settings: { run, speed, skipStill, workers, engine, antialias }, testEngineFailures, testNoSimd, errors };
}

/** A playback speed, or null for anything else. */
export function parseSpeed(raw: string): Speed | null {
  return (SPEEDS as readonly string[]).includes(raw) ? (raw as Speed) : null;
}

/** What the panel's run settings say: the new run settings, or the problems (nothing applies then). */
export type PanelReading =
  { readonly run: RunSettings; readonly problems?: undefined } | { readonly run?: undefined; readonly problems: SettingProblem[] };

/**
 * Reads the panel's run settings over the current run's (settings the panel does not show, such
 * as the strategy, are kept). Any bad value refuses the whole change.
 */
export function readPanelRunSettings(get: (name: string) => string | null, current: RunSettings): PanelReading {
  const { run, problems } = parseRunSettings(get, current, 'panel');
  return problems.length ? { problems } : { run };
}

/** The run settings (by name) in which two runs differ; none means the same run. */
export function changedRunSettings(a: RunSettings, b: RunSettings): string[] {
  return PAGE_SETTING_SPECS.filter((spec) => a[spec.key] !== b[spec.key]).map((spec) => spec.name);
}

/** The URL query for a page's settings (only values that differ from the defaults). */
export function settingsToQuery(s: PageSettings): string {
  const params = new URLSearchParams();
  for (const spec of PAGE_SETTING_SPECS) {
    if (s.run[spec.key] !== DEFAULT_SETTINGS[spec.key]) params.set(spec.name, String(s.run[spec.key]));
  }
  if (s.speed !== DEFAULT_PAGE_SETTINGS.speed) params.set('speed', s.speed);
  if (s.skipStill !== DEFAULT_PAGE_SETTINGS.skipStill) params.set('skip-still', s.skipStill ? '1' : '0');
  if (s.workers !== DEFAULT_PAGE_SETTINGS.workers) params.set('workers', String(s.workers));
  if (s.engine !== DEFAULT_PAGE_SETTINGS.engine) params.set('engine', s.engine);
  if (s.antialias !== DEFAULT_PAGE_SETTINGS.antialias) params.set('antialias', s.antialias);
  const q = params.toString();
  return q ? `?${q}` : '';
}
