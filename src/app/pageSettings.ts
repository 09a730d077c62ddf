/**
 * The page's settings: the core run settings plus playback speed, read from and written to the
 * URL (?seed=…&population=…). A bad value gets a message naming the setting and falls back to
 * its default; the others still apply.
 */
import type { RunSettings } from '../core/settings';
import { DEFAULT_SETTINGS, SETTING_SPECS, SettingError, validateSettings } from '../core/settings';
import { errorMessage } from '../core/errors';

/** Skeletons the page draws at most. */
export const PAGE_MAX_POPULATION = 100;

export const SPEEDS = ['1', '2', '4', '8', '16', 'skip'] as const;
export type Speed = (typeof SPEEDS)[number];

export interface PageSettings {
  readonly run: RunSettings;
  readonly speed: Speed;
  /** Physics workers in the pool (URL `workers`, 1 to 16; default: the number of cores). */
  readonly workers: number;
}

const cores = typeof navigator !== 'undefined' ? Math.min(16, Math.max(1, navigator.hardwareConcurrency || 2)) : 2;

export const DEFAULT_PAGE_SETTINGS: PageSettings = { run: DEFAULT_SETTINGS, speed: '1', workers: cores };

/** URL parameters the page reads, with their setting spec names. */
const URL_SETTINGS = ['seed', 'population', 'max-generations', 'sigma', 'replace', 'propagation'] as const;

export interface ParsedPageSettings {
  readonly settings: PageSettings;
  /**
   * Test hook, URL `test-engine-failures=N` (not a setting: the panel neither shows nor writes
   * it): the first N physics workers the page starts report an engine-start failure, which
   * exercises the pool's recovery (N of 3 or more: the run stops with the error). Default 0.
   */
  readonly testEngineFailures: number;
  /** One message per rejected value, naming the setting. */
  readonly errors: string[];
}

/** Reads settings from `key → raw value` pairs (URL parameters or the panel's fields). */
export function parsePageSettings(get: (name: string) => string | null): ParsedPageSettings {
  const errors: string[] = [];
  let run: RunSettings = { ...DEFAULT_SETTINGS };
  for (const name of URL_SETTINGS) {
    const raw = get(name);
    if (raw === null) continue;
    const spec = SETTING_SPECS.find((s) => s.name === name)!;
    try {
      const value = spec.parse(raw);
      if (name === 'population' && (value as number) > PAGE_MAX_POPULATION) {
        throw new SettingError('population', `the page draws at most ${PAGE_MAX_POPULATION} skeletons, got ${value}`);
      }
      run = { ...run, [spec.key]: value };
    } catch (e) {
      errors.push(`${errorMessage(e)}; using the default ${String(DEFAULT_SETTINGS[spec.key])}`);
    }
  }
  try {
    validateSettings(run);
  } catch (e) {
    errors.push(`${errorMessage(e)}; using the default ${String(DEFAULT_SETTINGS.replace)}`);
    run = { ...run, replace: DEFAULT_SETTINGS.replace };
  }
  let speed: Speed = DEFAULT_PAGE_SETTINGS.speed;
  const rawSpeed = get('speed');
  if (rawSpeed !== null) {
    if ((SPEEDS as readonly string[]).includes(rawSpeed)) speed = rawSpeed as Speed;
    else errors.push(`speed: expected one of ${SPEEDS.join(', ')}, got "${rawSpeed}"; using the default 1`);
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
  return { settings: { run, speed, workers }, testEngineFailures, errors };
}

/** The URL query for a page's settings (only values that differ from the defaults). */
export function settingsToQuery(s: PageSettings): string {
  const params = new URLSearchParams();
  const d = DEFAULT_SETTINGS;
  if (s.run.seed !== d.seed) params.set('seed', String(s.run.seed));
  if (s.run.populationSize !== d.populationSize) params.set('population', String(s.run.populationSize));
  if (s.run.maxGenerations !== d.maxGenerations) params.set('max-generations', String(s.run.maxGenerations));
  if (s.run.sigma !== d.sigma) params.set('sigma', String(s.run.sigma));
  if (s.run.replace !== d.replace) params.set('replace', String(s.run.replace));
  if (s.run.propagation !== d.propagation) params.set('propagation', s.run.propagation);
  if (s.speed !== DEFAULT_PAGE_SETTINGS.speed) params.set('speed', s.speed);
  if (s.workers !== DEFAULT_PAGE_SETTINGS.workers) params.set('workers', String(s.workers));
  const q = params.toString();
  return q ? `?${q}` : '';
}
