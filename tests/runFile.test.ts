import { beforeAll, describe, expect, it } from 'vitest';
import { execFile } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import type { RunResult } from '../src/core/run';
import { burstForSettings, runEvolution } from '../src/core/run';
import { RunFileError, parseRunFile } from '../src/core/runFile';
import { DEFAULT_SETTINGS } from '../src/core/settings';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';

const run = promisify(execFile);
const settings = { ...DEFAULT_SETTINGS, seed: 9, populationSize: 3, maxGenerations: 4 };
let evaluator: InProcessEvaluator;
let full: RunResult;
let partText: string;

beforeAll(async () => {
  evaluator = await InProcessEvaluator.create(burstForSettings(settings), settings.propagation);
  full = await runEvolution(settings, evaluator);
  const part = await runEvolution({ ...settings, maxGenerations: 2 }, evaluator);
  partText = JSON.stringify(part);
});

describe('saved runs', () => {
  it('a run resumed from its saved file equals the uninterrupted run', async () => {
    const saved = parseRunFile(partText);
    const resumed = await runEvolution({ ...saved.settings, maxGenerations: 4 }, evaluator, { resume: saved });
    expect(JSON.parse(JSON.stringify({ ...resumed, settings: null }))).toEqual(JSON.parse(JSON.stringify({ ...full, settings: null })));
  });

  const mutate = (f: (o: Record<string, any>) => void) => {
    const o = JSON.parse(partText);
    f(o);
    return JSON.stringify(o);
  };
  const cases: [string, () => string, RegExp][] = [
    ['not JSON', () => 'hello', /not valid JSON/],
    ['truncated', () => partText.slice(0, partText.length / 2), /not valid JSON.*truncated/],
    ['an array', () => '[1,2,3]', /file: expected an object/],
    ['a foreign JSON file', () => JSON.stringify({ name: 'standup-evolution', version: '0.1.0' }), /formatVersion: missing: this is not a stand-up run file/],
    ['a future version', () => mutate((o) => (o.formatVersion = 2)), /formatVersion: version 2 is newer/],
    ['a negative σ', () => mutate((o) => (o.settings.sigma = -1)), /settings\.sigma: sigma: must be between 0 and 1/],
    ['a population that disagrees with its fitness arrays', () => mutate((o) => (o.history[0].fitness = [1, 2])), /history\[0\]\.fitness: expected 3 entries/],
    ['a gap in the generations', () => mutate((o) => (o.history[1].generation = 5)), /history\[1\]\.generation: expected an integer from 2 to 2/],
    ['a genome of the wrong length', () => mutate((o) => o.genomes[0][1].pop()), /genomes\[0\]\[1\]: expected \d+ entries/],
    ['a text where a gene belongs', () => mutate((o) => (o.checkpoint.strategy.population[0][3] = 'x')), /checkpoint\.strategy\.population\[0\]\[3\]: expected a finite number/],
    ['a missing checkpoint', () => mutate((o) => delete o.checkpoint), /checkpoint: expected an object/],
    ['a body without rotation', () => mutate((o) => delete o.checkpoint.outcomes[2].bodies[4].rotation), /checkpoint\.outcomes\[2\]\.bodies\[4\]\.rotation: expected an array/],
    ['an unknown status', () => mutate((o) => (o.checkpoint.outcomes[0].status = 'asleep')), /checkpoint\.outcomes\[0\]\.status: unknown status/],
    ['a seed that differs from its settings', () => mutate((o) => (o.seed = 10)), /seed: differs from settings\.seed/],
  ];
  it.each(cases)('rejects %s with a message naming what is wrong', (_, make, message) => {
    expect(() => parseRunFile(make())).toThrowError(RunFileError);
    expect(() => parseRunFile(make())).toThrowError(message);
  });

  it('npm run evolve -- --resume names the problem of a bad file and exits 2, writing nothing', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'resume-'));
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, mutate((o) => (o.formatVersion = 7)));
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--resume', bad, '--out', join(dir, 'out.json')]).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toMatch(/--resume: .*bad\.json is not a usable run: formatVersion: version 7 is newer/);
  });
});
