import { execFile, spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { HELP_HINT, UsageError, checkOutputPath, describeOutputFailure, parseArgs, writeOutput } from '../src/cli/args';
import { formatFitness, formatSummary } from '../src/cli/format';
import { EvaluationRate, estimateRemainingSeconds, formatDuration, formatExperimentProgress } from '../src/cli/progress';
import { WRITE_INTERVAL_VARIABLE, readProgressFile } from '../src/cli/experimentProgress';
import { command, runCommand } from './redisServer';
import { TEST_ENGINE_FAILURES_VARIABLE, TEST_NO_SIMD_VARIABLE } from '../src/cli/nodePool';
import { SCALAR_ENGINE, SIMD_ENGINE, parseRunFile } from '../src/core/run';
import { BONE_NAMES } from '../src/core/body';
import { CHAIR } from '../src/core/task';

const run = promisify(execFile);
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

describe('command-line parsing', () => {
  it('reads every documented option', () => {
    const a = parseArgs(
      [
        '--seed',
        '7',
        '--population=4',
        '--max-generations',
        '3',
        '--sigma',
        '0.05',
        '--replace',
        '2',
        '--propagation',
        'bone',
        '--zero-forces',
        '--out',
        'x.json',
      ],
      SETTINGS,
      [{ name: 'out', kind: 'value', description: '' }],
    );
    expect(a.settings).toMatchObject({
      seed: 7,
      populationSize: 4,
      maxGenerations: 3,
      sigma: 0.05,
      replace: 2,
      propagation: 'bone',
      zeroForces: true,
    });
    expect(a.values.get('out')).toBe('x.json');
    expect(parseArgs(['--replace', 'all'], SETTINGS, []).settings.replace).toBe('all');
    for (const strategy of ['paper', 'paper-strict', 'random', 'es', 'cmaes', 'sep-cmaes'])
      expect(parseArgs(['--strategy', strategy], SETTINGS, []).settings.strategy).toBe(strategy);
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
    [['--strategy', 'bfgs'], /--strategy: expected one of paper, paper-strict, random, es, cmaes, sep-cmaes, got "bfgs"/],
    [
      ['--strategy', 'cmaes', '--replace', '2'],
      /--replace: strategy cmaes resamples every skeleton each generation; only "all" applies, got 2/,
    ],
    [['--strategy', 'es', '--sigma', '0'], /--sigma: the initial step size of strategy es must be above 0, got 0/],
    [['--task', 'bed'], /--task: expected one of floor-sit, chair, got "bed"/],
    [['--strength', '1.5'], /--strength: must be between 0\.4 and 1, got 1\.5/],
  ])('rejects %j naming the option', (argv, message) => {
    expect(() => parseArgs(argv, SETTINGS, [])).toThrowError(UsageError);
    expect(() => parseArgs(argv, SETTINGS, [])).toThrowError(message);
  });
});

describe('command-line output', () => {
  it('leaves skeletons that never came to rest out of the mean Ψ and says how many there were', () => {
    expect(formatFitness([0.2, 0.4, 1000])).toBe('best Ψ 0.200 m | mean Ψ 0.300 m over 2 at rest; 1 never came to rest');
    expect(formatFitness([0.5])).toBe('best Ψ 0.500 m | mean Ψ 0.500 m over 1 at rest');
    expect(formatFitness([1000, 1000])).toBe('no skeleton came to rest (2)');
  });

  it('says "no skeleton stood" rather than "first standing at never"', () => {
    const record = { generation: 1, best: 1, worst: 2, replaced: [2], passed: [], fitness: [0.3, 1000], standing: 0 };
    const result = { solved: false, populationSize: 2, generations: 1, firstStandingGeneration: null, evaluations: 2, history: [record] };
    const line = formatSummary(result as unknown as Parameters<typeof formatSummary>[0], 1.5);
    expect(line).toBe(
      'not solved: 0/2 standing after 1 generation(s); no skeleton stood; last generation: best Ψ 0.300 m | mean Ψ 0.300 m over 1 at rest; 1 never came to rest; 2 evaluations; 1.5 s',
    );
  });

  it("estimates what remains of an experiment from each strategy's own measured cost", () => {
    expect(formatDuration(59)).toBe('59s');
    expect(formatDuration(125)).toBe('2m05s');
    expect(formatDuration(3720)).toBe('1h02m');
    const line = { runsDone: 1, runs: 4, seed: 2, generation: 25, maxGenerations: 50, elapsedSeconds: 90 };
    expect(formatExperimentProgress({ ...line, remainingSeconds: 150 })).toBe(
      'run 2 of 4 (seed 2), generation 25/50, 1m30s elapsed, about 2m30s left',
    );
    expect(formatExperimentProgress({ ...line, runsDone: 0, seed: 1, generation: 0, elapsedSeconds: 0, remainingSeconds: null })).toBe(
      'run 1 of 4 (seed 1), generation 0/50, 0s elapsed',
    );
    // The issue's case: 4 seeds, limit 100. paper solved each in 20 evaluations at 0.4 s each (8 s
    // a run); cmaes has finished one run of 100 evaluations at 0.45 s (45 s). Three cmaes runs
    // remain: 3 × 100 × 0.45 = 135 s. Counting runs alone gave (4 × 8 + 45) / 5 × 3 = 46 s.
    const paper = { runs: 4, runsDone: 4, evaluations: 80, seconds: 32, evaluationsInProgress: 0 };
    const cmaes = { runs: 4, runsDone: 1, evaluations: 100, seconds: 45, evaluationsInProgress: 0 };
    expect(estimateRemainingSeconds([paper, cmaes], 100)).toBeCloseTo(135, 9);
    // Half-way through its second run (50 evaluations in 22.5 s): 150 evaluations left at its rate.
    const cmaesRunning = { runs: 4, runsDone: 1, evaluations: 150, seconds: 67.5, evaluationsInProgress: 50 };
    expect(estimateRemainingSeconds([paper, cmaesRunning], 100)).toBeCloseTo(250 * 0.45, 9);
    // A strategy not started: every run at the limit, at the mean measured rate (112 s / 180 evaluations).
    const fresh = { runs: 4, runsDone: 0, evaluations: 0, seconds: 0, evaluationsInProgress: 0 };
    expect(estimateRemainingSeconds([paper, cmaes, fresh], 100)).toBeCloseTo(135 + 400 * (77 / 180), 9);
    expect(estimateRemainingSeconds([fresh], 100)).toBeNull();
  });

  it('shows the workers and the evaluations per second of the last 30 s, and says when it waits for workers', () => {
    const line = { runsDone: 3, runs: 20, seed: 4, generation: 2, maxGenerations: 10, elapsedSeconds: 75, remainingSeconds: 300 };
    expect(formatExperimentProgress({ ...line, workers: 3, evaluationsPerSecond: 6.25 })).toBe(
      'run 4 of 20 (seed 4), generation 2/10, 3 workers, 6.3 evaluations/s, 1m15s elapsed, about 5m00s left',
    );
    expect(formatExperimentProgress({ ...line, workers: 0, evaluationsPerSecond: 0 })).toBe(
      'run 4 of 20 (seed 4), generation 2/10, waiting for workers (0 connected), 0.0 evaluations/s, 1m15s elapsed, about 5m00s left',
    );
    // Several runs at once: the runs done, and the run last heard from.
    expect(formatExperimentProgress({ ...line, workers: 3, evaluationsPerSecond: 12, concurrentRuns: 16 })).toBe(
      '3 of 20 runs done, seed 4 at generation 2/10, 3 workers, 12.0 evaluations/s, 1m15s elapsed, about 5m00s left',
    );
    const rate = new EvaluationRate(30);
    expect(rate.perSecond(5)).toBeNull();
    rate.add(10, 5);
    // Since the start (0 s) while it is younger than the window.
    expect(rate.perSecond(10)).toBeCloseTo(1, 12);
    rate.add(20, 40);
    // The window (10 s to 40 s) holds only the 20 of 40 s: a worker lost shows within 30 s.
    expect(rate.perSecond(40)).toBeCloseTo(20 / 30, 12);
    expect(rate.perSecond(75)).toBe(0);
  });
});

describe("an experiment's progress file", () => {
  const write = (value: unknown) => {
    const file = join(mkdtempSync(join(tmpdir(), 'progress-')), 'progress.json');
    writeFileSync(file, typeof value === 'string' ? value : JSON.stringify(value));
    return file;
  };
  const header = { kind: 'standup-experiment-progress', formatVersion: 1, arguments: ['--seeds', '1..2'], engine: SIMD_ENGINE, model: 'm' };
  const outcome = {
    seed: 1,
    solved: false,
    evaluationsToAllStanding: null,
    evaluationsToFirstStander: 4,
    evaluations: 9,
    generations: 4,
    standingAtEnd: 1,
  };

  it.each([
    ['{"kind": "standup-exp', /is not JSON \(.*\): it is not an experiment's progress file, or it was cut short/],
    [{ ...header, kind: 'run' }, /kind: expected "standup-experiment-progress"/],
    [{ ...header, engine: 'rapier-9', finished: [], inProgress: [] }, /engine: unknown engine build "rapier-9"/],
    [
      {
        ...header,
        finished: [{ label: 'paper', seed: 1, outcome: { ...outcome, evaluations: -1 }, seconds: 1, motion: null }],
        inProgress: [],
      },
      /finished\[0\]\.outcome\.evaluations: expected an integer from 0/,
    ],
    [
      { ...header, finished: [{ label: 'paper', seed: 2, outcome, seconds: 1, motion: null }], inProgress: [] },
      /finished\[0\]\.outcome\.seed: differs from the run's seed 2/,
    ],
    [
      { ...header, finished: [], inProgress: [{ label: 'paper', seed: 1, seconds: 1, run: { formatVersion: 8 } }] },
      /inProgress\[0\]\.run\.settings: expected an object/,
    ],
  ])('refuses %j naming what is wrong', (value, message) => {
    const file = write(value);
    expect(() => readProgressFile(file)).toThrowError(message);
    expect(() => readProgressFile(file)).toThrowError(new RegExp(`^${file.replace(/[.]/g, '\\.')}`));
  });
});

describe('output files', () => {
  it('proves a path writable by creating it: /proc refuses, though its permission bits say yes to root', () => {
    const dir = mkdtempSync(join(tmpdir(), 'check-'));
    expect(() => checkOutputPath('out', '/proc/x.json')).toThrowError(/^--out: cannot write \/proc\/x\.json \(/);
    // A new file is created and removed again; an existing one is left as it was.
    checkOutputPath('out', join(dir, 'new.json'));
    expect(existsSync(join(dir, 'new.json'))).toBe(false);
    writeFileSync(join(dir, 'old.json'), 'kept');
    checkOutputPath('out', join(dir, 'old.json'));
    expect(readFileSync(join(dir, 'old.json'), 'utf8')).toBe('kept');
  });

  it('refuses an extension the option does not write, naming the option', () => {
    expect(() => checkOutputPath('plot', join(tmpdir(), 'p.png'), '.svg')).toThrowError(UsageError);
    expect(() => checkOutputPath('plot', join(tmpdir(), 'p.png'), '.svg')).toThrowError(
      '--plot: writes .svg files only; the file name must end in .svg, got p.png',
    );
    expect(() => checkOutputPath('plot', join(tmpdir(), 'P.SVG'), '.svg')).not.toThrow();
  });

  it('writes a file that fails at the end next to it, else in the temp directory, and says where', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rescue-'));
    // The path became a directory: the content goes next to it.
    mkdirSync(join(dir, 'run.json'));
    const beside = writeOutput(join(dir, 'run.json'), '{"run":1}');
    expect(beside.path).toBe(join(dir, `run.rescued-${process.pid}.json`));
    expect(readFileSync(beside.path!, 'utf8')).toBe('{"run":1}');
    expect(describeOutputFailure('out', join(dir, 'run.json'), beside, 'the run')).toMatch(
      new RegExp(`^--out: could not write ${join(dir, 'run.json')} \\(EISDIR.*\\); wrote the run to ${beside.path} instead$`),
    );
    // Its directory went away: the content goes to the temp directory.
    const gone = writeOutput(join(dir, 'gone', 'run2.json'), '{"run":2}');
    expect(gone.path).toBe(join(tmpdir(), `run2.rescued-${process.pid}.json`));
    expect(readFileSync(gone.path!, 'utf8')).toBe('{"run":2}');
    rmSync(gone.path!);
    expect(writeOutput(join(dir, 'fine.json'), 'x')).toEqual({ path: join(dir, 'fine.json') });
  });
});

describe('npm run evolve', () => {
  it('a bad option: one line naming it and pointing at --help, exit code 2', async () => {
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '1']).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toBe(`error: --population: must be between 2 and 1000, got 1 ${HELP_HINT}\n`);
  });

  it('--help prints each option with its value type and default, and exits 0 without running', async () => {
    const { stdout } = await run('npx', ['tsx', 'src/cli/evolve.ts', '--help']);
    expect(stdout).toMatch(/^usage: npm run evolve/);
    expect(stdout).toMatch(/--seed <integer 0\.\.4294967295> +seed of the random generator .*\(default: 1\)/);
    expect(stdout).toMatch(/--sigma <number 0\.\.1> .*\(default: 0\.3\)/);
    expect(stdout).toMatch(/--out <file> +write the run as JSON/);
    expect(stdout).toMatch(/--fps <30\|60> .*\(default: 30\)/);
    expect(stdout).toMatch(/--trim +end the exported motion 0\.5 s after the last movement/);
    expect(stdout).toMatch(/^Slow strategies: es, cmaes and sep-cmaes .* go on to the limit/m);
    expect(stdout).not.toMatch(/standing after/);
  });

  it('checks output paths before simulating anything: a missing directory or a directory as the file exits 2', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'outputs-'));
    const missing = join(dir, 'no-such-dir', 'run.json');
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--max-generations', '50', '--out', missing]).catch(
      (e) => e,
    );
    expect(err.code).toBe(2);
    expect(err.stderr).toBe(`error: --out: directory ${join(dir, 'no-such-dir')} does not exist ${HELP_HINT}\n`);
    expect(err.stdout).not.toMatch(/g +1 \|/);
    const asDirectory = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--bvh', dir]).catch((e) => e);
    expect(asDirectory.code).toBe(2);
    expect(asDirectory.stderr).toMatch(/^error: --bvh: .* is a directory, not a file/);
    expect(asDirectory.stdout).toBe('');
  });

  it('--out /proc/x.json and --bvh x.txt exit 2 before simulating anything', async () => {
    const proc = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--out', '/proc/x.json']).catch((e) => e);
    expect(proc.code).toBe(2);
    expect(proc.stderr).toMatch(/^error: --out: cannot write \/proc\/x\.json \(.*\) \(run with --help for the options\)\n$/);
    expect(proc.stdout).toBe('');
    const txt = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--bvh', join(tmpdir(), 'x.txt')]).catch((e) => e);
    expect(txt.code).toBe(2);
    expect(txt.stderr).toMatch(/^error: --bvh: writes \.bvh files only; the file name must end in \.bvh, got x\.txt/);
  });

  it('a run whose --out fails at the end is written elsewhere: the message says where, exit 1, no stack trace', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'lost-'));
    const out = join(dir, 'sub', 'run.json');
    mkdirSync(join(dir, 'sub'));
    // The directory passes the check at the start and is gone by the end (removed after generation 1).
    const child = spawn('npx', [
      'tsx',
      'src/cli/evolve.ts',
      '--seed',
      '2',
      '--population',
      '2',
      '--max-generations',
      '3',
      '--workers',
      '1',
      '--out',
      out,
    ]);
    let stdout = '';
    let stderr = '';
    child.stderr.on('data', (d: Buffer) => (stderr += d));
    child.stdout.on('data', (d: Buffer) => {
      stdout += d;
      if (/g +1 \|/.test(stdout)) rmSync(join(dir, 'sub'), { recursive: true, force: true });
    });
    const code = await new Promise<number | null>((resolve) => child.on('close', resolve));
    expect(stdout).toMatch(/g +1 \|/);
    expect(code).toBe(1);
    // Next to it is gone too, so the run went to the temp directory, under the command's process id.
    const said = new RegExp(
      `^error: --out: could not write ${out} \\(ENOENT: no such file or directory, open '${out}'\\); wrote the run to (\\S+) instead\n$`,
    ).exec(stderr);
    expect(said, stderr).not.toBeNull();
    const rescued = said![1]!;
    expect(rescued).toMatch(new RegExp(`^${tmpdir()}/run\\.rescued-\\d+\\.json$`));
    expect(JSON.parse(readFileSync(rescued, 'utf8')).seed).toBe(2);
    rmSync(rescued);
  });

  it('an engine that cannot start exits with code 1 and a one-line message naming the cause', async () => {
    const env = { ...process.env, [TEST_ENGINE_FAILURES_VARIABLE]: '3' };
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--population', '2', '--max-generations', '1', '--workers', '2'], {
      env,
    }).catch((e) => e);
    expect(err.code).toBe(1);
    const errors = (err.stderr as string).split('\n').filter((line) => line.startsWith('error:'));
    expect(errors).toEqual([
      'error: the physics engine could not start in 3 workers in a row (last: a physics worker could not start its engine: engine start failure simulated by a test hook)',
    ]);
    expect(err.stderr).not.toMatch(/^\s+at /m);
  });

  it('--engine takes auto, scalar or simd and names them otherwise, exit code 2', async () => {
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--engine', 'fast']).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toBe(`error: --engine: expected one of auto, scalar, simd, got "fast" ${HELP_HINT}\n`);
    const { stdout } = await run('npx', ['tsx', 'src/cli/evolve.ts', '--help']);
    expect(stdout).toMatch(
      /--engine <auto\|scalar\|simd> +physics engine build: auto is @dimforge\/rapier3d-simd-compat@0\.20\.0 where .*\(default: auto\)/,
    );
  });

  it('records the build it ran on; a SIMD run is refused where there is no SIMD, and a resume keeps its build', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'engine-'));
    const tiny = ['tsx', 'src/cli/evolve.ts', '--seed', '4', '--population', '2', '--max-generations', '1', '--workers', '1'];
    const noSimd = { env: { ...process.env, [TEST_NO_SIMD_VARIABLE]: '1' } };
    await run('npx', [...tiny, '--engine', 'simd', '--quiet', '--out', join(dir, 'simd.json')]);
    const auto = await run('npx', [...tiny, '--out', join(dir, 'auto.json')], noSimd);
    expect(auto.stdout).toMatch(`engine ${SCALAR_ENGINE}`);
    expect(JSON.parse(readFileSync(join(dir, 'simd.json'), 'utf8')).engine).toBe(SIMD_ENGINE);
    // auto without SIMD falls back to the scalar build.
    expect(JSON.parse(readFileSync(join(dir, 'auto.json'), 'utf8')).engine).toBe(SCALAR_ENGINE);
    const forced = await run('npx', [...tiny, '--engine', 'simd'], noSimd).catch((e) => e);
    expect(forced.code).toBe(1);
    expect(forced.stderr).toMatch(
      /^error: the SIMD engine \(@dimforge\/rapier3d-simd-compat@0\.20\.0\) needs WebAssembly SIMD, which this runtime lacks$/m,
    );
    const resume = ['tsx', 'src/cli/evolve.ts', '--resume', join(dir, 'simd.json'), '--max-generations', '2', '--workers', '1'];
    const refused = await run('npx', resume, noSimd).catch((e) => e);
    expect(refused.code).toBe(1);
    expect(refused.stderr).toMatch(
      /^error: this run was made with @dimforge\/rapier3d-simd-compat@0\.20\.0, which needs WebAssembly SIMD, and this runtime has none/m,
    );
    expect(refused.stdout).not.toMatch(/g +2 \|/);
    const otherBuild = await run('npx', [...resume, '--engine', 'scalar']).catch((e) => e);
    expect(otherBuild.code).toBe(2);
    expect(otherBuild.stderr).toMatch(
      /--engine: .*simd\.json was made with @dimforge\/rapier3d-simd-compat@0\.20\.0; a resumed run keeps its build/,
    );
  });

  it('prints Table 2 rows and writes the run as JSON', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'evolve-')), 'run.json');
    const { stdout } = await run('npx', [
      'tsx',
      'src/cli/evolve.ts',
      '--seed',
      '2',
      '--population',
      '2',
      '--max-generations',
      '2',
      '--out',
      out,
    ]);
    expect(stdout).toMatch(/g +1 \| best +\d/);
    expect(stdout).toMatch(/mean Ψ \d+\.\d{3} m over \d at rest|no skeleton came to rest/);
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

describe('npm run experiment', () => {
  it.each([
    [
      ['--strategy', 'paper,bfgs'],
      /--strategy: expected a comma list of paper, paper-strict, random, es, cmaes, sep-cmaes, each optionally with its own σ as name:σ \(or "compare"\), got "bfgs"/,
    ],
    [['--strategy', 'cmaes:2'], /--strategy: cmaes:2: sigma: must be between 0 and 1, got 2/],
    [['--strategy', 'paper,es:0'], /--strategy es: sigma: the initial step size of strategy es must be above 0, got 0/],
    [['--max-evaluations', '5'], /--max-evaluations: must be from the population \(10/],
    [['--max-evaluations', 'many'], /--max-evaluations: expected an integer, got "many"/],
    [['--plot-x', 'square'], /--plot-x: expected linear or log, got "square"/],
    [['--plot', '/nonexistent-folder/ecdf.svg'], /--plot: directory \/nonexistent-folder does not exist/],
    [['--plot', '/tmp'], /--plot: \/tmp is a directory, not a file/],
    [['--plot', '/tmp/ecdf'], /--plot: writes \.svg files only; the file name must end in \.svg, got ecdf/],
    [['--plot', '/tmp/ecdf.png'], /--plot: writes \.svg files only; the file name must end in \.svg, got ecdf\.png/],
    [['--plot', '/proc/ecdf.svg'], /--plot: cannot write \/proc\/ecdf\.svg/],
  ])('rejects %j before simulating, naming the option', async (argv, message) => {
    const err = await run('npx', ['tsx', 'src/cli/experiment.ts', '--seeds', '1', ...argv]).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toMatch(message);
    expect(err.stdout).not.toMatch(/seed \| solved/);
  });

  it('runs every strategy on the same seeds within the evaluation limit, prints the summary, writes the ECDF plot and the JSON report', async () => {
    const plot = join(mkdtempSync(join(tmpdir(), 'experiment-')), 'ecdf.svg');
    const { stdout, stderr } = await run('npx', [
      'tsx',
      'src/cli/experiment.ts',
      ...[
        '--seeds',
        '1..2',
        '--population',
        '2',
        '--max-evaluations',
        '2',
        '--strategy',
        'paper,cmaes:0.1',
        '--workers',
        '1',
        '--plot',
        plot,
        '--json',
      ],
    ]);
    expect(stderr).toMatch(/^strategy \| seed \| solved/m);
    expect(stderr).toMatch(/^CMA-ES σ 0\.1 \| 2 \| (yes|no) \|/m);
    expect(stderr).toMatch(/^strategy \| success \[95 % CI\]/m);
    // Success rates with their exact interval: of 2 runs, 0 gives [0, 84 %], 1 [1.3 %, 98.7 %], 2 [16 %, 100 %].
    expect(stderr).toMatch(/^paper \| (0\/2 0 % \[0 %, 84 %\]|1\/2 50 % \[1\.3 %, 98\.7 %\]|2\/2 100 % \[16 %, 100 %\]) \|/m);
    expect(stderr).toMatch(/Intervals: success rate exact \(Clopper-Pearson\)/);
    const report = JSON.parse(stdout);
    expect(report.seeds).toEqual([1, 2]);
    expect(report.maxEvaluations).toBe(2);
    expect(report.strategies.map((s: { strategy: string; sigma: number }) => [s.strategy, s.sigma])).toEqual([
      ['paper', 0.3],
      ['cmaes', 0.1],
    ]);
    for (const s of report.strategies) {
      expect(s.runs.map((r: { seed: number }) => r.seed)).toEqual([1, 2]);
      for (const r of s.runs) expect(r.evaluations).toBe(2);
      expect(s.summary.runs).toBe(2);
      expect(s.summary.successRate.value).toBe(s.runs.filter((r: { solved: boolean }) => r.solved).length / 2);
    }
    const svg = readFileSync(plot, 'utf8');
    expect(svg.match(/<polyline /g)).toHaveLength(2);
    expect(svg).toMatch(/>CMA-ES σ 0\.1 \([012]\/2\)<\/text>/);
  });

  const args = [
    'src/cli/experiment.ts',
    '--seeds',
    '1..2',
    '--population',
    '2',
    '--max-generations',
    '1',
    '--replace',
    'all',
    '--workers',
    '1',
  ];

  it('shows its progress on a terminal: run k of n, the generation, elapsed time and what remains', async () => {
    // `script` gives the command a terminal; its output is the terminal's.
    const { stdout } = await run('script', ['-qec', `npx tsx ${args.join(' ')}`, '/dev/null']);
    expect(stdout).toMatch(/run 1 of 2 \(seed 1\), generation 0\/1, 1 worker, \d+s elapsed/);
    expect(stdout).toMatch(/run 2 of 2 \(seed 2\), generation 1\/1, 1 worker, \d+\.\d evaluations\/s, \d+s elapsed, about \d+s left/);
    expect(stdout).toMatch(/^paper \| \d\/2 /m);
  });

  it('stays quiet when piped, and with --quiet on a terminal', async () => {
    const piped = await run('npx', ['tsx', ...args]);
    expect(piped.stderr).toBe('');
    expect(piped.stdout).toMatch(/^paper \| \d\/2 /m);
    const quiet = await run('script', ['-qec', `npx tsx ${args.join(' ')} --quiet`, '/dev/null']);
    expect(quiet.stdout).not.toMatch(/elapsed/);
    expect(quiet.stdout).toMatch(/^paper \| \d\/2 /m);
  });

  it('gives the same run files, table, JSON and plot whatever --concurrent-runs is', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'concurrent-'));
    const runsDir = (k: number) => join(dir, `runs-${k}`);
    const experiment = (k: number) => {
      mkdirSync(runsDir(k));
      return run('npx', [
        'tsx',
        'src/cli/experiment.ts',
        ...['--seeds', '1..2', '--population', '3', '--max-evaluations', '6', '--strategy', 'paper,random'],
        ...['--workers', '2', '--json', '--concurrent-runs', String(k), '--plot', join(dir, `ecdf-${k}.svg`), '--runs-dir', runsDir(k)],
      ]);
    };
    const [one, three] = [await experiment(1), await experiment(3)];
    expect(three.stderr).toMatch(/, 3 runs at once$/m);
    // Everything but the wall times: the per-run lines (in run order), the tables and the JSON.
    const untimed = (stderr: string) =>
      stderr
        .split('\n')
        .filter((line) => !/^wall time per evaluation|^wrote /.test(line))
        .map((line) => line.replace(/, \d+ runs at once$/, '').replace(/ \| [\d.]+$/, ''));
    expect(untimed(three.stderr)).toEqual(untimed(one.stderr));
    expect(untimed(one.stderr).filter((line) => /^(paper|random search) \| [12] \| (yes|no) \|/.test(line))).toHaveLength(4);
    const report = (stdout: string) => {
      const r = JSON.parse(stdout);
      for (const s of r.strategies) delete s.wallSeconds;
      return r;
    };
    expect(report(three.stdout)).toEqual(report(one.stdout));
    expect(readFileSync(join(dir, 'ecdf-3.svg'), 'utf8')).toBe(readFileSync(join(dir, 'ecdf-1.svg'), 'utf8'));
    const files = readdirSync(runsDir(1)).sort();
    expect(files).toEqual(['paper-seed-1.json', 'paper-seed-2.json', 'random-search-seed-1.json', 'random-search-seed-2.json']);
    expect(readdirSync(runsDir(3)).sort()).toEqual(files);
    for (const file of files) {
      const text = readFileSync(join(runsDir(3), file), 'utf8');
      expect(text).toBe(readFileSync(join(runsDir(1), file), 'utf8'));
      const saved = parseRunFile(text);
      const reported = report(one.stdout).strategies.find((s: { strategy: string }) =>
        file.startsWith(s.strategy === 'paper' ? 'paper' : 'random'),
      );
      expect(reported.runs.find((r: { seed: number }) => r.seed === saved.seed).evaluations).toBe(saved.evaluations);
    }
  });

  it('a killed experiment goes on from its progress file: nothing done is evaluated again, the tables are the uninterrupted ones', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'resume-'));
    const options = ['--seeds', '1..3', '--population', '2', '--max-evaluations', '6', '--strategy', 'paper', '--json'];
    const machine = ['--workers', '2', '--concurrent-runs', '1', '--quiet'];
    const whole = await runCommand('experiment', [...options, ...machine]);
    expect(whole.code, whole.stderr).toBe(0);
    const file = join(dir, 'progress.json');
    const killed = command('experiment', [...options, ...machine, '--progress', file], { [WRITE_INTERVAL_VARIABLE]: '0' });
    let ended = false;
    const exited = killed.exited().then((code) => {
      ended = true;
      return code;
    });
    // Killed once a run has finished and another has a generation saved (waiting on the file, not on time).
    let saved: {
      finished: { outcome: { evaluations: number } }[];
      inProgress: { run: { evaluations: number; generations: number } }[];
    } | null = null;
    while (!ended) {
      try {
        const state = JSON.parse(readFileSync(file, 'utf8'));
        if (state.finished.length >= 1 && state.inProgress.length >= 1) {
          killed.child.kill('SIGKILL');
          saved = state;
          break;
        }
      } catch {
        // Not written yet.
      }
      await new Promise((resolve) => setTimeout(resolve, 10));
    }
    expect(saved, 'the experiment ended before it could be killed').not.toBeNull();
    expect(await exited).toBe('SIGKILL');
    // The file read is the last one written (a write is a rename: a kill leaves the old or the new).
    saved = JSON.parse(readFileSync(file, 'utf8'));
    const doneBefore =
      saved!.finished.reduce((sum, f) => sum + f.outcome.evaluations, 0) + saved!.inProgress.reduce((sum, r) => sum + r.run.evaluations, 0);
    const resumed = await runCommand('experiment', ['--resume', file, ...machine]);
    expect(resumed.code, resumed.stderr).toBe(0);
    expect(resumed.stderr).toContain(
      `resuming ${file}: ${saved!.finished.length} of 3 runs finished, ${saved!.inProgress.length} to continue from their last generation`,
    );
    const report = (stdout: string) => {
      const r = JSON.parse(stdout);
      for (const s of r.strategies) delete s.wallSeconds;
      return r;
    };
    expect(report(resumed.stdout)).toEqual(report(whole.stdout));
    // Only what was not done was simulated: every run's evaluations, less those saved.
    const total = report(whole.stdout)
      .strategies.flatMap((s: { runs: { evaluations: number }[] }) => s.runs)
      .reduce((sum: number, r: { evaluations: number }) => sum + r.evaluations, 0);
    expect(resumed.stderr).toMatch(
      new RegExp(`^wall time per evaluation: [\\d.]+ s overall \\(${total - doneBefore} evaluations in `, 'm'),
    );
    // A resumed experiment is the one its file began: its own options cannot be given again.
    const again = await runCommand('experiment', ['--resume', file, '--seeds', '1..5']);
    expect(again.code).toBe(2);
    expect(again.stderr).toContain(
      `error: --seeds: a resumed experiment keeps the options it began with (those in ${file}); only --workers, --concurrent-runs, --queue, --quiet may be given beside --resume`,
    );
    // And a progress file is never overwritten by another experiment.
    const other = await runCommand('experiment', [...options, '--progress', file]);
    expect(other.code).toBe(2);
    expect(other.stderr).toContain(`error: --progress: ${file} exists; continue its experiment with --resume ${file}, or give a new file`);
    expect(readProgressFile(file).finished).toHaveLength(3);
  });

  it('runs a task from a task file, writes its data into the run and resumes it from there; a bad task file is named', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'task-file-'));
    const file = join(dir, 'low-stool.json');
    const stool = { ...CHAIR, name: 'low-stool', label: 'From a low stool', seat: { ...CHAIR.seat, height: 0.4 } };
    writeFileSync(file, JSON.stringify(stool));
    const out = join(dir, 'run.json');
    await run('npx', ['tsx', 'src/cli/evolve.ts', '--task', file, '--population', '3', '--max-generations', '1', '--quiet', '--out', out]);
    const saved = parseRunFile(readFileSync(out, 'utf8'));
    expect(saved.settings.task).toBe('low-stool');
    expect(saved.task).toEqual(JSON.parse(JSON.stringify(stool)));
    expect(saved.burst.sites).toEqual([]);
    const more = join(dir, 'more.json');
    await run('npx', ['tsx', 'src/cli/evolve.ts', '--resume', out, '--max-generations', '2', '--quiet', '--out', more]);
    const resumed = parseRunFile(readFileSync(more, 'utf8'));
    expect(resumed.task).toEqual(saved.task);
    expect(resumed.history.slice(0, 1)).toEqual(saved.history);
    writeFileSync(file, JSON.stringify({ ...stool, seat: { ...stool.seat, height: 3 } }));
    const bad = await run('npx', ['tsx', 'src/cli/evolve.ts', '--task', file]).catch((e) => e);
    expect(bad.code).toBe(2);
    expect(bad.stderr).toMatch(/--task: .*low-stool\.json is not a usable task: seat\.height: expected a number from 0\.2 to 1, got 3/);
    writeFileSync(file, JSON.stringify({ ...stool, name: 'chair' }));
    const clash = await run('npx', ['tsx', 'src/cli/evolve.ts', '--task', file]).catch((e) => e);
    expect(clash.stderr).toMatch(/--task: .*names its task "chair", a shipped task's name; give it a name of its own/);
  });

  it('refuses an export with the stored intro for a task that has none, before simulating', async () => {
    const err = await run('npx', ['tsx', 'src/cli/evolve.ts', '--task', 'chair', '--with-intro', '--bvh', join(tmpdir(), 'x.bvh')]).catch(
      (e) => e,
    );
    expect(err.code).toBe(2);
    expect(err.stderr).toBe(`error: --with-intro: task chair has no stored intro (it ends in the floor-sit's seated pose) ${HELP_HINT}\n`);
  });

  it('a bad option prints one line and exits 2', async () => {
    const err = await run('npx', ['tsx', 'src/cli/experiment.ts', '--seeds', '5..1']).catch((e) => e);
    expect(err.code).toBe(2);
    expect(err.stderr).toBe(`error: --seeds: the range 5..1 is empty ${HELP_HINT}\n`);
  });
});
