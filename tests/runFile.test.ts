import { beforeAll, describe, expect, it } from 'vitest';
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import type { RunResult } from '../src/core/run';
import { DEFAULT_SETTINGS, RunFileError, burstForSettings, parseRunFile, runEvolution, sameSettings } from '../src/core/run';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';
import { MALFORMED_RUN_FILES, editRunFile } from './malformedRunFiles';
import { TEST_ENGINE } from './testEngine';
import { TargetEvaluator } from './targetEvaluator';

const run = promisify(execFile);
const settings = { ...DEFAULT_SETTINGS, seed: 9, populationSize: 3, maxGenerations: 4 };
let evaluator: InProcessEvaluator;
let full: RunResult;
let partText: string;

beforeAll(async () => {
  evaluator = await InProcessEvaluator.create(TEST_ENGINE, burstForSettings(settings), settings.propagation);
  full = await runEvolution(settings, evaluator);
  const part = await runEvolution({ ...settings, maxGenerations: 2 }, evaluator);
  partText = JSON.stringify(part);
});

describe('saved runs', () => {
  it('a run resumed from its saved file equals the uninterrupted run', async () => {
    const saved = parseRunFile(partText);
    // Count what the resumed run simulates: it must go on from generation 3, not start again
    // (a fresh run would give the same result too, the loop being deterministic).
    let simulated = 0;
    const counting = {
      engine: evaluator.engine,
      evaluate: (requests: Parameters<InProcessEvaluator['evaluate']>[0]) => {
        simulated += requests.length;
        return evaluator.evaluate(requests);
      },
    };
    const resumed = await runEvolution({ ...saved.settings, maxGenerations: 4 }, counting, { resume: saved });
    expect(JSON.parse(JSON.stringify({ ...resumed, settings: null }))).toEqual(JSON.parse(JSON.stringify({ ...full, settings: null })));
    expect(saved.evaluations).toBeGreaterThan(0);
    expect(simulated).toBe(full.evaluations - saved.evaluations);
  });

  it('a parsed file has the same settings as the run it came from, whatever its key order', () => {
    const saved = parseRunFile(partText);
    expect(sameSettings(saved.settings, { ...settings, maxGenerations: 2 })).toBe(true);
    expect(sameSettings(saved.settings, { ...settings, maxGenerations: 3 })).toBe(false);
    const reordered = Object.fromEntries(Object.entries(saved.settings).reverse()) as typeof saved.settings;
    expect(sameSettings(reordered, saved.settings)).toBe(true);
  });

  it('reads a file of format 8, from before tasks, as the floor-sit task, and saves it as format 9', () => {
    const format8 = editRunFile((o) => {
      o.formatVersion = 8;
      delete o.settings.task;
      delete o.settings.strength;
      delete o.burst.sites;
    })(partText);
    const saved = parseRunFile(format8);
    expect(saved.formatVersion).toBe(9);
    expect(saved.settings.task).toBe('floor-sit');
    expect(saved.settings.strength).toBe(1);
    expect(saved.burst.sites).toEqual(burstForSettings(settings).sites);
    expect(JSON.parse(JSON.stringify(saved))).toEqual(JSON.parse(partText));
  });

  it('has at least ten malformed files to try', () => expect(MALFORMED_RUN_FILES.length).toBeGreaterThanOrEqual(10));
  it.each(MALFORMED_RUN_FILES)('rejects $name with a message naming what is wrong', ({ make, message }) => {
    expect(() => parseRunFile(make(partText))).toThrowError(RunFileError);
    expect(() => parseRunFile(make(partText))).toThrowError(message);
  });

  it('a file written by npm run evolve -- --out loads as written', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'written-')), 'run.json');
    await run('npx', ['tsx', 'src/cli/evolve.ts', '--seed', '2', '--population', '3', '--max-generations', '2', '--quiet', '--out', out]);
    const text = readFileSync(out, 'utf8');
    expect(parseRunFile(text)).toEqual(JSON.parse(text));
  });

  it('a zero-forces run, every impulse gene in an interval of width 0, loads; an impulse gene off 0 is refused', async () => {
    const zero = await runEvolution(
      { ...DEFAULT_SETTINGS, seed: 3, populationSize: 4, zeroForces: true, maxGenerations: 2 },
      new TargetEvaluator(),
    );
    const text = JSON.stringify(zero);
    const saved = parseRunFile(text);
    expect(saved).toEqual(JSON.parse(text));
    const offZero = (g: number, i: number, k: number, v: number) => () => parseRunFile(editRunFile((o) => (o.genomes[g][i][k] = v))(text));
    expect(offZero(1, 3, 1, 0.1)).toThrowError(/genomes\[1\]\[3\]\[1\]: 0\.1 is outside its interval \[0, 0\]/);
    expect(offZero(0, 0, 0, 0.2)).toThrowError(/genomes\[0\]\[0\]\[0\]: 0\.2 is outside its interval \[0, 0\]/);
  });

  it('npm run evolve -- --resume names the problem of a bad file and exits 2, writing nothing', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'resume-'));
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, editRunFile((o) => (o.formatVersion = 10))(partText));
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--resume', bad, '--out', join(dir, 'out.json')]).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toMatch(/--resume: .*bad\.json is not a usable run: formatVersion: version 10 is newer/);
  });
});
