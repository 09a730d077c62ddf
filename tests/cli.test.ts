import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { parseArgs, UsageError } from '../src/cli/args';
import { TEST_ENGINE_FAILURES_VARIABLE } from '../src/cli/nodePool';
import { BONE_NAMES } from '../src/core/skeleton';

const run = promisify(execFile);
const SETTINGS = ['seed', 'population', 'max-generations', 'sigma', 'replace', 'propagation', 'strategy', 'zero-forces'];

describe('command-line parsing', () => {
  it('reads every documented option', () => {
    const a = parseArgs(
      ['--seed', '7', '--population=4', '--max-generations', '3', '--sigma', '0.05', '--replace', '2', '--propagation', 'bone', '--zero-forces', '--out', 'x.json'],
      SETTINGS,
      [{ name: 'out', kind: 'value', description: '' }],
    );
    expect(a.settings).toMatchObject({ seed: 7, populationSize: 4, maxGenerations: 3, sigma: 0.05, replace: 2, propagation: 'bone', zeroForces: true });
    expect(a.values.get('out')).toBe('x.json');
    expect(parseArgs(['--replace', 'all'], SETTINGS, []).settings.replace).toBe('all');
  });

  it.each([
    [['--bogus'], /unknown option --bogus/],
    [['--seed', 'abc'], /--seed: expected an integer/],
    [['--population', '1'], /--population: must be between 2/],
    [['--sigma', '-0.1'], /--sigma: must be between 0/],
    [['--sigma', 'x'], /--sigma: expected a number/],
    [['--replace', '0'], /--replace: must be between 1/],
    [['--replace', '10'], /--replace: must be below the population/],
    [['--propagation', 'up'], /--propagation: expected one of subtree, bone/],
    [['--seed'], /--seed needs a value/],
  ])('rejects %j naming the option', (argv, message) => {
    expect(() => parseArgs(argv, SETTINGS, [])).toThrowError(UsageError);
    expect(() => parseArgs(argv, SETTINGS, [])).toThrowError(message);
  });
});

describe('npm run evolve', () => {
  it('exits non-zero with a message naming a bad option', async () => {
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '1']).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toMatch(/--population/);
  });

  it('--help prints the options and exits 0 without running', async () => {
    const { stdout } = await run('npx', ['tsx', 'src/cli/evolve.ts', '--help']);
    expect(stdout).toMatch(/^usage: npm run evolve/);
    expect(stdout).toMatch(/--seed X/);
    expect(stdout).not.toMatch(/standing after/);
  });

  it('an engine that cannot start exits with code 1 and a one-line message naming the cause', async () => {
    const env = { ...process.env, [TEST_ENGINE_FAILURES_VARIABLE]: '3' };
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--max-generations', '1', '--workers', '2'], { env }).catch((e) => e);
    expect(err.code).toBe(1);
    const errors = (err.stderr as string).split('\n').filter((line) => line.startsWith('error:'));
    expect(errors).toEqual(['error: the physics engine could not start in 3 workers in a row (last: a physics worker could not start its engine: engine start failure simulated by a test hook)']);
    expect(err.stderr).not.toMatch(/^\s+at /m);
  });

  it('prints Table 2 rows and writes the run as JSON', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'evolve-')), 'run.json');
    const { stdout } = await run('npx', ['tsx', 'src/cli/evolve.ts', '--seed', '2', '--population', '2', '--max-generations', '2', '--out', out]);
    expect(stdout).toMatch(/g +1 \| best +\d/);
    const json = JSON.parse(readFileSync(out, 'utf8'));
    expect(json.seed).toBe(2);
    expect(json.populationSize).toBe(2);
    expect(typeof json.solved).toBe('boolean');
    expect(json.generations).toBe(json.history.length);
    expect(json.history[0]).toMatchObject({ generation: 1 });
    for (const key of ['best', 'replaced', 'passed', 'fitness']) expect(json.history[0]).toHaveProperty(key);
    expect(json.final).toHaveLength(2);
    expect(Object.keys(json.final[0].bones).sort()).toEqual([...BONE_NAMES].sort());
    for (const p of Object.values(json.final[0].bones) as number[][]) expect(p).toHaveLength(3);
  });

  it('--hold S goes on S seconds past the end of the evaluation in the exported motion', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'hold-'));
    const args = ['tsx', 'src/cli/evolve.ts', '--seed', '2', '--population', '2', '--max-generations', '1', '--quiet', '--workers', '1'];
    await run('npx', [...args, '--bvh', join(dir, 'plain.bvh')]);
    await run('npx', [...args, '--bvh', join(dir, 'held.bvh'), '--hold', '2']);
    const frames = (file: string) => Number(/Frames: (\d+)/.exec(readFileSync(join(dir, file), 'utf8'))![1]);
    // 30 frames per second by default: 2 s more is 60 frames more.
    expect(frames('held.bvh') - frames('plain.bvh')).toBe(60);
  });
});
